//! The operations of a recorded tape and their `f64` meaning.
//!
//! Every operation is evaluated with Rust's own `f64` arithmetic and functions, so a tape
//! (interpreted or compiled) gives the same bits as the generic code run on `f64`.

/// A function of one argument. The transcendental ones call Rust's `f64` methods.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Unary {
    /// `sin x`.
    Sin,
    /// `cos x`.
    Cos,
    /// `tan x`.
    Tan,
    /// `asin x`.
    Asin,
    /// `acos x`.
    Acos,
    /// `atan x`.
    Atan,
    /// `sinh x`.
    Sinh,
    /// `cosh x`.
    Cosh,
    /// `tanh x`.
    Tanh,
    /// `asinh x`.
    Asinh,
    /// `acosh x`.
    Acosh,
    /// `atanh x`.
    Atanh,
    /// `e^x`.
    Exp,
    /// `2^x`.
    Exp2,
    /// `e^x - 1`.
    ExpM1,
    /// `ln x`.
    Ln,
    /// `log2 x`.
    Log2,
    /// `log10 x`.
    Log10,
    /// `ln(1 + x)`.
    Ln1p,
    /// Square root (correctly rounded, native in compiled code).
    Sqrt,
    /// Cube root.
    Cbrt,
    /// `|x|` (native in compiled code).
    Abs,
    /// `f64::signum`.
    Signum,
    /// `x^n` for an integer n (`f64::powi`).
    Powi(i32),
}

impl Unary {
    /// Every kind (with one representative exponent for `Powi`), for tests and tables.
    pub const ALL: [Unary; 24] = [
        Unary::Sin,
        Unary::Cos,
        Unary::Tan,
        Unary::Asin,
        Unary::Acos,
        Unary::Atan,
        Unary::Sinh,
        Unary::Cosh,
        Unary::Tanh,
        Unary::Asinh,
        Unary::Acosh,
        Unary::Atanh,
        Unary::Exp,
        Unary::Exp2,
        Unary::ExpM1,
        Unary::Ln,
        Unary::Log2,
        Unary::Log10,
        Unary::Ln1p,
        Unary::Sqrt,
        Unary::Cbrt,
        Unary::Abs,
        Unary::Signum,
        Unary::Powi(3),
    ];

    /// The value at `x`, by Rust's `f64` method of the same name.
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Unary::Sin => x.sin(),
            Unary::Cos => x.cos(),
            Unary::Tan => x.tan(),
            Unary::Asin => x.asin(),
            Unary::Acos => x.acos(),
            Unary::Atan => x.atan(),
            Unary::Sinh => x.sinh(),
            Unary::Cosh => x.cosh(),
            Unary::Tanh => x.tanh(),
            Unary::Asinh => x.asinh(),
            Unary::Acosh => x.acosh(),
            Unary::Atanh => x.atanh(),
            Unary::Exp => x.exp(),
            Unary::Exp2 => x.exp2(),
            Unary::ExpM1 => x.exp_m1(),
            Unary::Ln => x.ln(),
            Unary::Log2 => x.log2(),
            Unary::Log10 => x.log10(),
            Unary::Ln1p => x.ln_1p(),
            Unary::Sqrt => x.sqrt(),
            Unary::Cbrt => x.cbrt(),
            Unary::Abs => x.abs(),
            Unary::Signum => x.signum(),
            Unary::Powi(n) => x.powi(n),
        }
    }
}

/// A function of two arguments.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Binary {
    /// `x^y` (`f64::powf`).
    Powf,
    /// `atan2(x, y)` (`f64::atan2`, x the ordinate).
    Atan2,
    /// Logarithm of x to base y (`f64::log`).
    Log,
    /// Remainder `x % y`.
    Rem,
}

impl Binary {
    /// Every kind.
    pub const ALL: [Binary; 4] = [Binary::Powf, Binary::Atan2, Binary::Log, Binary::Rem];

    /// The value at `(x, y)`.
    pub fn apply(self, x: f64, y: f64) -> f64 {
        match self {
            Binary::Powf => x.powf(y),
            Binary::Atan2 => x.atan2(y),
            Binary::Log => x.log(y),
            Binary::Rem => x % y,
        }
    }
}

/// One node of a tape; operands are indices of earlier nodes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Op {
    /// Input number `i` of the traced function.
    Input(u32),
    /// A constant, by its bits (so that it can be hashed; `-0.0` and `0.0` differ).
    Const(u64),
    /// `-a`.
    Neg(u32),
    /// `a + b`.
    Add(u32, u32),
    /// `a - b`.
    Sub(u32, u32),
    /// `a * b`.
    Mul(u32, u32),
    /// `a / b`.
    Div(u32, u32),
    /// A function of one argument.
    Unary(Unary, u32),
    /// A function of two arguments.
    Binary(Binary, u32, u32),
    /// `a * b + c` with one rounding (`f64::mul_add`), only where the traced code asks for it.
    MulAdd(u32, u32, u32),
}

impl Op {
    /// The operands, in order.
    pub fn operands(&self) -> impl Iterator<Item = u32> {
        let (n, a) = match *self {
            Op::Input(_) | Op::Const(_) => (0, [0; 3]),
            Op::Neg(a) | Op::Unary(_, a) => (1, [a, 0, 0]),
            Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => (2, [a, b, 0]),
            Op::Binary(_, a, b) => (2, [a, b, 0]),
            Op::MulAdd(a, b, c) => (3, [a, b, c]),
        };
        a.into_iter().take(n)
    }

    /// The same operation with every operand mapped by `f`.
    pub fn map(self, f: impl Fn(u32) -> u32) -> Op {
        match self {
            Op::Input(_) | Op::Const(_) => self,
            Op::Neg(a) => Op::Neg(f(a)),
            Op::Add(a, b) => Op::Add(f(a), f(b)),
            Op::Sub(a, b) => Op::Sub(f(a), f(b)),
            Op::Mul(a, b) => Op::Mul(f(a), f(b)),
            Op::Div(a, b) => Op::Div(f(a), f(b)),
            Op::Unary(u, a) => Op::Unary(u, f(a)),
            Op::Binary(k, a, b) => Op::Binary(k, f(a), f(b)),
            Op::MulAdd(a, b, c) => Op::MulAdd(f(a), f(b), f(c)),
        }
    }

    /// The value of this node given the values `v` of the earlier ones and the inputs `x`.
    #[inline]
    pub fn eval(&self, v: &[f64], x: &[f64]) -> f64 {
        let g = |i: u32| v[i as usize];
        match *self {
            Op::Input(i) => x[i as usize],
            Op::Const(bits) => f64::from_bits(bits),
            Op::Neg(a) => -g(a),
            Op::Add(a, b) => g(a) + g(b),
            Op::Sub(a, b) => g(a) - g(b),
            Op::Mul(a, b) => g(a) * g(b),
            Op::Div(a, b) => g(a) / g(b),
            Op::Unary(u, a) => u.apply(g(a)),
            Op::Binary(k, a, b) => k.apply(g(a), g(b)),
            Op::MulAdd(a, b, c) => g(a).mul_add(g(b), g(c)),
        }
    }
}
