//! Compiling a [`Tape`] to machine code with Cranelift, in process.
//!
//! The tape becomes one function `extern "C" fn(inputs: *const f64, outputs: *mut f64)`:
//! a load per input, the arithmetic as native `f64` instructions (`+ - * /`, negation,
//! square root and absolute value, which are exactly rounded like Rust's), and a call of an
//! `extern "C"` wrapper of Rust's own `f64` method for every other function (sin, cos, ...),
//! so a compiled tape gives the same bits as [`Tape::eval`] and as the generic code on `f64`.
//! The sine and the cosine of one value (the tapes of the arm hold six such pairs) are one
//! call of Rust's `f64::sin_cos`, which the compiler makes one `sincos` of the C library, as
//! it does where the generic code takes both; `tests/kernel.rs` and a test of `codegen/tests.rs`
//! check that the bits are those of `sin` and `cos` apart.
//!
//! This file holds all the `unsafe` of the module: turning the finalized code address into a
//! function pointer, calling it, and freeing the code memory when the function is dropped.

use std::fmt;

use rustc_hash::FxHashMap as HashMap;

use cranelift_codegen::ir::{
    types, AbiParam, InstBuilder, MemFlagsData, StackSlotData, StackSlotKind, Value,
};
use cranelift_codegen::settings::{self, Configurable};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{default_libcall_names, FuncId, Linkage, Module};

use super::op::{Binary, Op, Unary};
use super::tape::Tape;

/// Cranelift's optimization level. A tape is already folded, shared and pruned, which is
/// what the `speed` level's e-graph pass would add; `none` keeps instruction selection and
/// register allocation and costs less time to compile (measured in docs/integrators.md).
const OPT_LEVEL: &str = "none";

/// The signature of a compiled tape.
type RawFn = unsafe extern "C" fn(*const f64, *mut f64);

/// A tape compiled to machine code (see the module doc).
pub struct Compiled {
    module: Option<JITModule>,
    code: RawFn,
    inputs: usize,
    outputs: usize,
}

// SAFETY: after `finalize_definitions` the module's code is immutable executable memory
// that nothing writes again; the compiled function only reads its input array, writes its
// output array and calls pure Rust functions, so it may be called from any thread at once.
// The module itself is only touched again in `drop`, which has exclusive access.
unsafe impl Send for Compiled {}
// SAFETY: see `Send`: `call` takes `&self` and shares nothing mutable.
unsafe impl Sync for Compiled {}

impl fmt::Debug for Compiled {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Compiled")
            .field("inputs", &self.inputs)
            .field("outputs", &self.outputs)
            .finish_non_exhaustive()
    }
}

impl Drop for Compiled {
    fn drop(&mut self) {
        if let Some(m) = self.module.take() {
            // SAFETY: `code` points into this module's memory and is only reachable through
            // `self`, which is being dropped: nothing can call it afterwards.
            unsafe { m.free_memory() };
        }
    }
}

/// Why a tape could not be compiled (e.g. a host Cranelift does not support).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct JitError(pub String);

impl fmt::Display for JitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot compile the tape: {}", self.0)
    }
}

impl std::error::Error for JitError {}

fn err(e: impl fmt::Display) -> JitError {
    JitError(e.to_string())
}

/// How registers are allocated: the trade between compile time and the code's speed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Allocation {
    /// Cranelift's backtracking allocator: the faster code, for a tape that is called often
    /// (the terms: every right-hand side; the derivatives once they have served many
    /// Jacobians).
    Thorough,
    /// Cranelift's single-pass allocator: 2 to 4 x less compile time (measured on the model's
    /// tapes, docs/integrators.md), more spills (the derivatives' code takes about 1.4 x the
    /// time); for a large tape that is called rarely (the derivatives: one call per Jacobian).
    Fast,
}

impl Compiled {
    /// Compiles `tape` for the host with the thorough register allocation.
    pub fn new(tape: &Tape) -> Result<Self, JitError> {
        Self::with_allocation(tape, Allocation::Thorough)
    }

    /// Compiles `tape` for the host with the given register allocation.
    ///
    /// Cranelift's IR verifier is off: it checks the function this module builds, which is
    /// the same for every tape up to its length, and it cost 15 to 20 % of a terms compile
    /// and over 40 % of a derivatives compile (docs/integrators.md). [`verified`](Self::verified)
    /// turns it on; the tests compile the model's tapes that way.
    pub fn with_allocation(tape: &Tape, allocation: Allocation) -> Result<Self, JitError> {
        Self::compile(tape, allocation, false)
    }

    /// Like [`with_allocation`](Self::with_allocation) with Cranelift's IR verifier on: a
    /// malformed function is an error instead of undefined machine code.
    pub fn verified(tape: &Tape, allocation: Allocation) -> Result<Self, JitError> {
        Self::compile(tape, allocation, true)
    }

    fn compile(tape: &Tape, allocation: Allocation, verify: bool) -> Result<Self, JitError> {
        let mut flags = settings::builder();
        flags.set("use_colocated_libcalls", "false").map_err(err)?;
        flags.set("is_pic", "false").map_err(err)?;
        flags.set("opt_level", OPT_LEVEL).map_err(err)?;
        let regalloc = match allocation {
            Allocation::Thorough => "backtracking",
            Allocation::Fast => "single_pass",
        };
        flags.set("regalloc_algorithm", regalloc).map_err(err)?;
        flags
            .set("enable_verifier", if verify { "true" } else { "false" })
            .map_err(err)?;
        let isa = cranelift_native::builder()
            .map_err(err)?
            .finish(settings::Flags::new(flags))
            .map_err(err)?;
        let mut jb = JITBuilder::with_isa(isa, default_libcall_names());
        for (name, ptr) in wrappers::SYMBOLS {
            jb.symbol(name, ptr);
        }
        let mut module = JITModule::new(jb);
        let id = build(&mut module, tape)?;
        module.finalize_definitions().map_err(err)?;
        let ptr = module.get_finalized_function(id);
        // SAFETY: `ptr` is the entry of the function just defined with the signature
        // (pointer, pointer) -> () of `RawFn`, in the host's default calling convention.
        let code = unsafe { std::mem::transmute::<*const u8, RawFn>(ptr) };
        Ok(Self {
            module: Some(module),
            code,
            inputs: tape.inputs(),
            outputs: tape.outputs().len(),
        })
    }

    /// Number of inputs.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// Evaluates the function at `x` into `out`.
    ///
    /// # Panics
    /// If `x` or `out` is shorter than the function's inputs or outputs.
    #[inline]
    pub fn call(&self, x: &[f64], out: &mut [f64]) {
        assert!(x.len() >= self.inputs && out.len() >= self.outputs);
        // SAFETY: the code reads `inputs` values from `x` and writes `outputs` values to
        // `out` (checked above) and nothing else.
        unsafe { (self.code)(x.as_ptr(), out.as_mut_ptr()) }
    }
}

/// Declares and defines the function of `tape` in `module`.
fn build(module: &mut JITModule, tape: &Tape) -> Result<FuncId, JitError> {
    let ptr = module.target_config().pointer_type();
    let mut ctx = module.make_context();
    ctx.func.signature.params.push(AbiParam::new(ptr));
    ctx.func.signature.params.push(AbiParam::new(ptr));
    let mut sigs = Signatures::new(module);
    let mut fctx = FunctionBuilderContext::new();
    let mut b = FunctionBuilder::new(&mut ctx.func, &mut fctx);
    let block = b.create_block();
    b.append_block_params_for_function_params(block);
    b.switch_to_block(block);
    b.seal_block(block);
    let (x, out) = (b.block_params(block)[0], b.block_params(block)[1]);
    let flags = MemFlagsData::trusted();
    let paired = sin_cos_pairs(tape);
    // The second value of a pair, made with the first.
    let mut made: HashMap<usize, Value> = HashMap::default();
    let slot = (!paired.is_empty())
        .then(|| b.create_sized_stack_slot(StackSlotData::new(StackSlotKind::ExplicitSlot, 16, 3)));
    let mut v: Vec<Value> = Vec::with_capacity(tape.len());
    for (node, op) in tape.ops().iter().enumerate() {
        let g = |i: u32| v[i as usize];
        if let Some(&val) = made.get(&node) {
            v.push(val);
            continue;
        }
        if let (Some(&other), Op::Unary(u, a), Some(slot)) = (paired.get(&node), op, slot) {
            // sin and cos of `a` by one call writing both into the stack slot.
            let f = sigs.func(module, &mut b, Callee::SinCos)?;
            let at = b.ins().stack_addr(ptr, slot, 0);
            b.ins().call(f, &[g(*a), at]);
            let sin = b.ins().load(types::F64, flags, at, 0);
            let cos = b.ins().load(types::F64, flags, at, 8);
            let (this, that) = if *u == Unary::Sin {
                (sin, cos)
            } else {
                (cos, sin)
            };
            made.insert(other, that);
            v.push(this);
            continue;
        }
        let val = match *op {
            Op::Input(i) => b.ins().load(types::F64, flags, x, offset(i)?),
            Op::Const(bits) => b.ins().f64const(f64::from_bits(bits)),
            Op::Neg(a) => b.ins().fneg(g(a)),
            Op::Add(a, c) => b.ins().fadd(g(a), g(c)),
            Op::Sub(a, c) => b.ins().fsub(g(a), g(c)),
            Op::Mul(a, c) => b.ins().fmul(g(a), g(c)),
            Op::Div(a, c) => b.ins().fdiv(g(a), g(c)),
            Op::Unary(Unary::Sqrt, a) => b.ins().sqrt(g(a)),
            Op::Unary(Unary::Abs, a) => b.ins().fabs(g(a)),
            Op::Unary(Unary::Powi(n), a) => {
                let f = sigs.func(module, &mut b, Callee::Powi)?;
                let n = b.ins().iconst(types::I32, i64::from(n));
                let call = b.ins().call(f, &[g(a), n]);
                b.inst_results(call)[0]
            }
            Op::Unary(u, a) => {
                let f = sigs.func(module, &mut b, Callee::Unary(u))?;
                let call = b.ins().call(f, &[g(a)]);
                b.inst_results(call)[0]
            }
            Op::Binary(k, a, c) => {
                let f = sigs.func(module, &mut b, Callee::Binary(k))?;
                let call = b.ins().call(f, &[g(a), g(c)]);
                b.inst_results(call)[0]
            }
            Op::MulAdd(a, c, d) => {
                let f = sigs.func(module, &mut b, Callee::MulAdd)?;
                let call = b.ins().call(f, &[g(a), g(c), g(d)]);
                b.inst_results(call)[0]
            }
        };
        v.push(val);
    }
    for (k, &node) in tape.outputs().iter().enumerate() {
        b.ins()
            .store(flags, v[node as usize], out, offset(k as u32)?);
    }
    b.ins().return_(&[]);
    b.finalize(module.target_config());
    let id = module
        .declare_function("tape", Linkage::Local, &ctx.func.signature)
        .map_err(err)?;
    module.define_function(id, &mut ctx).map_err(err)?;
    module.clear_context(&mut ctx);
    Ok(id)
}

/// The nodes `sin(a)` and `cos(a)` of one argument `a`, each mapped to the other.
pub(super) fn sin_cos_pairs(tape: &Tape) -> HashMap<usize, usize> {
    let (mut sin, mut cos) = (HashMap::default(), HashMap::default());
    for (node, op) in tape.ops().iter().enumerate() {
        match *op {
            Op::Unary(Unary::Sin, a) => sin.insert(a, node),
            Op::Unary(Unary::Cos, a) => cos.insert(a, node),
            _ => None,
        };
    }
    let mut pairs = HashMap::default();
    for (a, &s) in &sin {
        if let Some(&c) = cos.get(a) {
            pairs.insert(s, c);
            pairs.insert(c, s);
        }
    }
    pairs
}

/// The byte offset of element `i` of an `f64` array.
fn offset(i: u32) -> Result<i32, JitError> {
    i32::try_from(u64::from(i) * 8).map_err(|_| JitError(format!("element {i} out of reach")))
}

/// A function the compiled code calls.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum Callee {
    Unary(Unary),
    Powi,
    Binary(Binary),
    MulAdd,
    /// `(x, out)`: writes `sin x` and `cos x` to `out[0]` and `out[1]`.
    SinCos,
}

/// The imported functions of one compiled function, declared once each.
struct Signatures {
    declared: Vec<(Callee, cranelift_codegen::ir::FuncRef)>,
}

impl Signatures {
    fn new(_module: &JITModule) -> Self {
        Self {
            declared: Vec::new(),
        }
    }

    fn func(
        &mut self,
        module: &mut JITModule,
        b: &mut FunctionBuilder,
        callee: Callee,
    ) -> Result<cranelift_codegen::ir::FuncRef, JitError> {
        if let Some((_, f)) = self.declared.iter().find(|(c, _)| *c == callee) {
            return Ok(*f);
        }
        let mut sig = module.make_signature();
        let ptr = module.target_config().pointer_type();
        let (name, args) = match callee {
            Callee::Unary(u) => (wrappers::unary_name(u), vec![types::F64]),
            Callee::Powi => ("flexarm_powi", vec![types::F64, types::I32]),
            Callee::Binary(k) => (wrappers::binary_name(k), vec![types::F64; 2]),
            Callee::MulAdd => ("flexarm_mul_add", vec![types::F64; 3]),
            Callee::SinCos => ("flexarm_sin_cos", vec![types::F64, ptr]),
        };
        for t in args {
            sig.params.push(AbiParam::new(t));
        }
        if callee != Callee::SinCos {
            sig.returns.push(AbiParam::new(types::F64));
        }
        let id = module
            .declare_function(name, Linkage::Import, &sig)
            .map_err(err)?;
        let f = module.declare_func_in_func(id, b.func);
        self.declared.push((callee, f));
        Ok(f)
    }
}

/// `extern "C"` wrappers of Rust's `f64` functions, by name.
mod wrappers {
    use super::super::op::{Binary, Unary};

    macro_rules! unary {
        ($($kind:ident $name:ident $method:ident;)*) => {
            $(extern "C" fn $name(x: f64) -> f64 { x.$method() })*
            /// The wrapper's symbol name of a function of one argument.
            pub(super) fn unary_name(u: Unary) -> &'static str {
                match u {
                    $(Unary::$kind => stringify!($name),)*
                    Unary::Sqrt => "flexarm_sqrt",
                    Unary::Abs => "flexarm_abs",
                    Unary::Powi(_) => "flexarm_powi",
                }
            }
            /// Every wrapper with its address.
            pub(super) const SYMBOLS: [(&str, *const u8); 30] = [
                $((stringify!($name), $name as *const u8),)*
                ("flexarm_sqrt", sqrt as *const u8),
                ("flexarm_abs", abs as *const u8),
                ("flexarm_powi", powi as *const u8),
                ("flexarm_powf", powf as *const u8),
                ("flexarm_atan2", atan2 as *const u8),
                ("flexarm_log", log as *const u8),
                ("flexarm_rem", rem as *const u8),
                ("flexarm_mul_add", mul_add as *const u8),
                ("flexarm_sin_cos", sin_cos as *const u8),
            ];
        };
    }

    unary! {
        Sin flexarm_sin sin;
        Cos flexarm_cos cos;
        Tan flexarm_tan tan;
        Asin flexarm_asin asin;
        Acos flexarm_acos acos;
        Atan flexarm_atan atan;
        Sinh flexarm_sinh sinh;
        Cosh flexarm_cosh cosh;
        Tanh flexarm_tanh tanh;
        Asinh flexarm_asinh asinh;
        Acosh flexarm_acosh acosh;
        Atanh flexarm_atanh atanh;
        Exp flexarm_exp exp;
        Exp2 flexarm_exp2 exp2;
        ExpM1 flexarm_exp_m1 exp_m1;
        Ln flexarm_ln ln;
        Log2 flexarm_log2 log2;
        Log10 flexarm_log10 log10;
        Ln1p flexarm_ln_1p ln_1p;
        Cbrt flexarm_cbrt cbrt;
        Signum flexarm_signum signum;
    }

    // Compiled natively; the wrappers keep the symbol table complete.
    extern "C" fn sqrt(x: f64) -> f64 {
        x.sqrt()
    }
    extern "C" fn abs(x: f64) -> f64 {
        x.abs()
    }
    extern "C" fn powi(x: f64, n: i32) -> f64 {
        x.powi(n)
    }
    extern "C" fn powf(x: f64, y: f64) -> f64 {
        Binary::Powf.apply(x, y)
    }
    extern "C" fn atan2(x: f64, y: f64) -> f64 {
        Binary::Atan2.apply(x, y)
    }
    extern "C" fn log(x: f64, y: f64) -> f64 {
        Binary::Log.apply(x, y)
    }
    extern "C" fn rem(x: f64, y: f64) -> f64 {
        Binary::Rem.apply(x, y)
    }
    extern "C" fn mul_add(x: f64, y: f64, z: f64) -> f64 {
        x.mul_add(y, z)
    }
    /// # Safety
    /// `out` points to two writable `f64` (the compiled code's stack slot).
    unsafe extern "C" fn sin_cos(x: f64, out: *mut f64) {
        let (s, c) = x.sin_cos();
        // SAFETY: the caller's contract above.
        unsafe {
            *out = s;
            *out.add(1) = c;
        }
    }

    /// The wrapper's symbol name of a function of two arguments.
    pub(super) fn binary_name(k: Binary) -> &'static str {
        match k {
            Binary::Powf => "flexarm_powf",
            Binary::Atan2 => "flexarm_atan2",
            Binary::Log => "flexarm_log",
            Binary::Rem => "flexarm_rem",
        }
    }
}
