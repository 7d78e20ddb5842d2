//! Recording generic code into a tape: the [`Traced`] scalar and [`trace`].
//!
//! A [`Traced`] is a handle (a node of the thread's open recording) together with the value
//! that node has at the trace point. Running code that is generic over the scalar with
//! `Traced` inputs records every arithmetic operation. While recording:
//!
//! * identical operations on identical operands are one node (hash-consing; the operands of
//!   `+` and `*` are put in a canonical order first), so subexpressions are shared;
//! * an operation on constants is computed at once (constant folding) and never recorded;
//!   a constant is a `Traced` that is not on the tape at all;
//! * the exact identities `x * 0 = 0`, `x * 1 = x`, `x * -1 = -x`, `x + 0 = x`, `x - 0 = x`,
//!   `0 - x = -x`, `0 / x = 0`, `x / 1 = x` and `-(-x) = x` are applied. They hold for every
//!   finite nonzero x (up to the sign of a zero result), which is what the model meets;
//!   nothing that changes rounding is done (no reassociation, no fused multiply-add);
//! * at the end only the nodes the outputs depend on are kept (dead-code elimination).
//!
//! **Validity.** A comparison (`PartialOrd`, `PartialEq`, [`num_dual::DualStruct::re`]) sees
//! the value at the trace point, so a branch taken on it is frozen into the tape. The tape is
//! therefore the traced function only for code whose branches do not depend on the inputs.
//! The model's kernels are checked against the generic code at states far from the trace
//! point (`tests/kernel.rs`), which is what guards this.

use rustc_hash::FxHashMap as HashMap;
use std::cell::RefCell;

use super::op::{Binary, Op, Unary};
use super::tape::Tape;

/// The node index of a constant that is not on the tape.
const CONSTANT: u32 = u32::MAX;

/// A scalar that records the operations done on it (see the module doc).
#[derive(Clone, Copy, Debug)]
pub struct Traced {
    id: u32,
    val: f64,
}

/// The open recording of this thread.
struct Recorder {
    ops: Vec<Op>,
    index: HashMap<Op, u32>,
}

thread_local! {
    static RECORDER: RefCell<Option<Recorder>> = const { RefCell::new(None) };
}

impl Recorder {
    fn intern(&mut self, op: Op) -> u32 {
        if let Some(&id) = self.index.get(&op) {
            return id;
        }
        let id = u32::try_from(self.ops.len()).expect("tape longer than u32::MAX nodes");
        self.ops.push(op);
        self.index.insert(op, id);
        id
    }

    /// The node of `x` (a constant is put on the tape now).
    fn node(&mut self, x: Traced) -> u32 {
        if x.id == CONSTANT {
            self.intern(Op::Const(x.val.to_bits()))
        } else {
            x.id
        }
    }
}

/// Runs `f` on the open recording. Arithmetic on a non-constant `Traced` outside [`trace`] is
/// a programming error (there is no tape to record it on) and panics.
fn with_recorder<R>(f: impl FnOnce(&mut Recorder) -> R) -> R {
    RECORDER.with(|r| {
        let mut r = r.borrow_mut();
        let rec = r
            .as_mut()
            .expect("a traced value is used outside codegen::trace");
        f(rec)
    })
}

/// Puts the previous recording back when a trace ends, also when it unwinds.
struct Restore(Option<Recorder>);

impl Drop for Restore {
    fn drop(&mut self) {
        let prev = self.0.take();
        RECORDER.with(|r| *r.borrow_mut() = prev);
    }
}

/// Records `f` at the trace point `at` (one input per entry) and returns the tape of its
/// outputs, folded, shared and pruned. `f` gets the inputs and pushes its outputs.
pub fn trace(at: &[f64], f: impl FnOnce(&[Traced], &mut Vec<Traced>)) -> Tape {
    let fresh = Recorder {
        ops: Vec::new(),
        index: HashMap::default(),
    };
    let prev = RECORDER.with(|r| r.borrow_mut().replace(fresh));
    let restore = Restore(prev);
    let inputs: Vec<Traced> = at
        .iter()
        .enumerate()
        .map(|(i, &val)| {
            let i = u32::try_from(i).expect("more than u32::MAX inputs");
            let id = with_recorder(|r| r.intern(Op::Input(i)));
            Traced { id, val }
        })
        .collect();
    let mut outputs = Vec::new();
    f(&inputs, &mut outputs);
    let (ops, outs) = with_recorder(|r| {
        let outs: Vec<u32> = outputs.iter().map(|&x| r.node(x)).collect();
        (std::mem::take(&mut r.ops), outs)
    });
    drop(restore);
    Tape::pruned(ops, at.len(), &outs)
}

impl Traced {
    /// The constant `x` (not recorded until it meets a recorded value).
    pub const fn constant(x: f64) -> Self {
        Self {
            id: CONSTANT,
            val: x,
        }
    }

    /// The value at the trace point.
    pub fn value(self) -> f64 {
        self.val
    }

    /// Whether this is a constant (known without any input).
    pub fn is_constant(self) -> bool {
        self.id == CONSTANT
    }

    /// The tape node of a recorded value (`None` for a constant).
    pub fn node(self) -> Option<u32> {
        (!self.is_constant()).then_some(self.id)
    }

    fn is(self, c: f64) -> bool {
        self.is_constant() && self.val == c
    }

    fn record(op: impl FnOnce(&mut Recorder) -> Op, val: f64) -> Self {
        let id = with_recorder(|r| {
            let op = op(r);
            r.intern(op)
        });
        Self { id, val }
    }

    /// `-self`, with `-(-x) = x`.
    pub fn negate(self) -> Self {
        if self.is_constant() {
            return Self::constant(-self.val);
        }
        let inner = with_recorder(|r| match r.ops[self.id as usize] {
            Op::Neg(a) => Some(a),
            _ => None,
        });
        match inner {
            Some(a) => Self {
                id: a,
                val: -self.val,
            },
            None => Self::record(|_| Op::Neg(self.id), -self.val),
        }
    }

    /// `self + b`.
    pub fn plus(self, b: Self) -> Self {
        let val = self.val + b.val;
        if self.is_constant() && b.is_constant() {
            return Self::constant(val);
        }
        if self.is(0.0) {
            return b;
        }
        if b.is(0.0) {
            return self;
        }
        Self::record(|r| commutative(r, self, b, Op::Add), val)
    }

    /// `self - b`.
    pub fn minus(self, b: Self) -> Self {
        let val = self.val - b.val;
        if self.is_constant() && b.is_constant() {
            return Self::constant(val);
        }
        if b.is(0.0) {
            return self;
        }
        if self.is(0.0) {
            return b.negate();
        }
        Self::record(|r| Op::Sub(r.node(self), r.node(b)), val)
    }

    /// `self * b`.
    pub fn times(self, b: Self) -> Self {
        let val = self.val * b.val;
        if self.is_constant() && b.is_constant() {
            return Self::constant(val);
        }
        if self.is(0.0) || b.is(0.0) {
            return Self::constant(0.0);
        }
        for (one, other) in [(self, b), (b, self)] {
            if one.is(1.0) {
                return other;
            }
            if one.is(-1.0) {
                return other.negate();
            }
        }
        Self::record(|r| commutative(r, self, b, Op::Mul), val)
    }

    /// `self / b`.
    pub fn divide(self, b: Self) -> Self {
        let val = self.val / b.val;
        if self.is_constant() && b.is_constant() {
            return Self::constant(val);
        }
        if self.is(0.0) {
            return Self::constant(0.0);
        }
        if b.is(1.0) {
            return self;
        }
        if b.is(-1.0) {
            return self.negate();
        }
        Self::record(|r| Op::Div(r.node(self), r.node(b)), val)
    }

    /// A function of one argument.
    pub fn unary(self, u: Unary) -> Self {
        let val = u.apply(self.val);
        if self.is_constant() {
            return Self::constant(val);
        }
        Self::record(|_| Op::Unary(u, self.id), val)
    }

    /// A function of two arguments.
    pub fn binary(self, k: Binary, b: Self) -> Self {
        let val = k.apply(self.val, b.val);
        if self.is_constant() && b.is_constant() {
            return Self::constant(val);
        }
        Self::record(|r| Op::Binary(k, r.node(self), r.node(b)), val)
    }

    /// `self * a + b` with one rounding, as `f64::mul_add`.
    pub fn mul_add(self, a: Self, b: Self) -> Self {
        let val = self.val.mul_add(a.val, b.val);
        if self.is_constant() && a.is_constant() && b.is_constant() {
            return Self::constant(val);
        }
        Self::record(
            |r| {
                let (x, y) = ordered(r.node(self), r.node(a));
                Op::MulAdd(x, y, r.node(b))
            },
            val,
        )
    }
}

fn ordered(a: u32, b: u32) -> (u32, u32) {
    if a <= b {
        (a, b)
    } else {
        (b, a)
    }
}

/// The operation `make` on `a` and `b` in canonical operand order.
fn commutative(r: &mut Recorder, a: Traced, b: Traced, make: fn(u32, u32) -> Op) -> Op {
    let (x, y) = ordered(r.node(a), r.node(b));
    make(x, y)
}
