//! [`Traced`] as a scalar of the generic physics: operators, num-traits and num-dual's
//! [`DualNum`] (and so `model::scalar::Real`). Every method records operations on the tape
//! (see the module [`trace`](mod@super::trace) for what comparisons mean).

use std::cmp::Ordering;
use std::fmt;
use std::iter::{Product, Sum};
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

use num_dual::{DualNum, DualStruct, Mappable};
use num_traits::{FromPrimitive, Inv, Num, One, Signed, Zero};

use super::op::{Binary, Unary};
use super::trace::Traced;

macro_rules! binary_ops {
    ($($tr:ident $f:ident $atr:ident $af:ident => $how:expr;)*) => {$(
        impl $tr for Traced {
            type Output = Traced;
            #[inline]
            fn $f(self, b: Traced) -> Traced {
                let how: fn(Traced, Traced) -> Traced = $how;
                how(self, b)
            }
        }
        impl $tr<&Traced> for Traced {
            type Output = Traced;
            #[inline]
            fn $f(self, b: &Traced) -> Traced {
                <Traced as $tr>::$f(self, *b)
            }
        }
        impl $tr<f64> for Traced {
            type Output = Traced;
            #[inline]
            fn $f(self, b: f64) -> Traced {
                <Traced as $tr>::$f(self, Traced::constant(b))
            }
        }
        impl $atr for Traced {
            #[inline]
            fn $af(&mut self, b: Traced) {
                *self = <Traced as $tr>::$f(*self, b);
            }
        }
        impl $atr<f64> for Traced {
            #[inline]
            fn $af(&mut self, b: f64) {
                *self = <Traced as $tr<f64>>::$f(*self, b);
            }
        }
    )*};
}

binary_ops! {
    Add add AddAssign add_assign => Traced::plus;
    Sub sub SubAssign sub_assign => Traced::minus;
    Mul mul MulAssign mul_assign => Traced::times;
    Div div DivAssign div_assign => Traced::divide;
    Rem rem RemAssign rem_assign => |a, b| a.binary(Binary::Rem, b);
}

impl Neg for Traced {
    type Output = Traced;
    #[inline]
    fn neg(self) -> Traced {
        Traced::negate(self)
    }
}

impl PartialEq for Traced {
    /// Compares the values at the trace point.
    fn eq(&self, other: &Self) -> bool {
        self.value() == other.value()
    }
}

impl PartialEq<f64> for Traced {
    fn eq(&self, other: &f64) -> bool {
        self.value() == *other
    }
}

impl PartialOrd for Traced {
    /// Compares the values at the trace point.
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        self.value().partial_cmp(&other.value())
    }
}

impl PartialOrd<f64> for Traced {
    fn partial_cmp(&self, other: &f64) -> Option<Ordering> {
        self.value().partial_cmp(other)
    }
}

impl fmt::Display for Traced {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.node() {
            Some(n) => write!(f, "{} (node {n})", self.value()),
            None => write!(f, "{}", self.value()),
        }
    }
}

impl From<f64> for Traced {
    fn from(x: f64) -> Self {
        Traced::constant(x)
    }
}

impl Zero for Traced {
    fn zero() -> Self {
        Traced::constant(0.0)
    }
    /// True only for the constant zero: a recorded value is not known to be zero for
    /// every input, whatever its value at the trace point.
    fn is_zero(&self) -> bool {
        self.is_constant() && self.value() == 0.0
    }
}

impl One for Traced {
    fn one() -> Self {
        Traced::constant(1.0)
    }
}

impl Num for Traced {
    type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;
    fn from_str_radix(s: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        f64::from_str_radix(s, radix).map(Traced::constant)
    }
}

impl Signed for Traced {
    fn abs(&self) -> Self {
        self.unary(Unary::Abs)
    }
    /// `max(self - other, 0)`, decided at the trace point.
    fn abs_sub(&self, other: &Self) -> Self {
        if self.value() <= other.value() {
            Self::zero()
        } else {
            *self - *other
        }
    }
    fn signum(&self) -> Self {
        self.unary(Unary::Signum)
    }
    fn is_positive(&self) -> bool {
        self.value().is_sign_positive()
    }
    fn is_negative(&self) -> bool {
        self.value().is_sign_negative()
    }
}

impl Inv for Traced {
    type Output = Traced;
    fn inv(self) -> Traced {
        Traced::constant(1.0) / self
    }
}

impl FromPrimitive for Traced {
    fn from_i64(n: i64) -> Option<Self> {
        f64::from_i64(n).map(Traced::constant)
    }
    fn from_u64(n: u64) -> Option<Self> {
        f64::from_u64(n).map(Traced::constant)
    }
    fn from_f64(n: f64) -> Option<Self> {
        Some(Traced::constant(n))
    }
}

impl Sum for Traced {
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::zero(), |a, b| a + b)
    }
}

impl Product for Traced {
    fn product<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::one(), |a, b| a * b)
    }
}

impl DualStruct for Traced {
    type Real = f64;
    type Inner = f64;
    /// The value at the trace point.
    fn re(&self) -> f64 {
        self.value()
    }
    fn from_inner(inner: &f64) -> Self {
        Traced::constant(*inner)
    }
}

impl Mappable<Traced> for Traced {
    type Output<O> = O;
    fn map_dual<M: Fn(Traced) -> O, O>(self, f: M) -> O {
        f(self)
    }
}

impl DualNum for Traced {
    type Primitive = f64;
    const NDERIV: usize = 0;
    type InnerDual = f64;

    fn from_re(re: f64) -> Self {
        Traced::constant(re)
    }
    fn scale(self, factor: &f64) -> Self {
        self * *factor
    }
    fn mul_add(&self, a: Self, b: Self) -> Self {
        Traced::mul_add(*self, a, b)
    }
    fn recip(&self) -> Self {
        Traced::constant(1.0) / *self
    }
    fn powi(&self, n: i32) -> Self {
        self.unary(Unary::Powi(n))
    }
    fn powf(&self, n: f64) -> Self {
        self.binary(Binary::Powf, Traced::constant(n))
    }
    fn powd(&self, n: Self) -> Self {
        self.binary(Binary::Powf, n)
    }
    fn sqrt(&self) -> Self {
        self.unary(Unary::Sqrt)
    }
    fn cbrt(&self) -> Self {
        self.unary(Unary::Cbrt)
    }
    fn exp(&self) -> Self {
        self.unary(Unary::Exp)
    }
    fn exp2(&self) -> Self {
        self.unary(Unary::Exp2)
    }
    fn exp_m1(&self) -> Self {
        self.unary(Unary::ExpM1)
    }
    fn ln(&self) -> Self {
        self.unary(Unary::Ln)
    }
    fn log(&self, base: f64) -> Self {
        self.binary(Binary::Log, Traced::constant(base))
    }
    fn log2(&self) -> Self {
        self.unary(Unary::Log2)
    }
    fn log10(&self) -> Self {
        self.unary(Unary::Log10)
    }
    fn ln_1p(&self) -> Self {
        self.unary(Unary::Ln1p)
    }
    fn sin(&self) -> Self {
        self.unary(Unary::Sin)
    }
    fn cos(&self) -> Self {
        self.unary(Unary::Cos)
    }
    fn tan(&self) -> Self {
        self.unary(Unary::Tan)
    }
    /// Two nodes, as `f64::sin_cos` is `(sin, cos)`.
    fn sin_cos(&self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
    fn asin(&self) -> Self {
        self.unary(Unary::Asin)
    }
    fn acos(&self) -> Self {
        self.unary(Unary::Acos)
    }
    fn atan(&self) -> Self {
        self.unary(Unary::Atan)
    }
    fn atan2(&self, other: Self) -> Self {
        self.binary(Binary::Atan2, other)
    }
    fn sinh(&self) -> Self {
        self.unary(Unary::Sinh)
    }
    fn cosh(&self) -> Self {
        self.unary(Unary::Cosh)
    }
    fn tanh(&self) -> Self {
        self.unary(Unary::Tanh)
    }
    fn asinh(&self) -> Self {
        self.unary(Unary::Asinh)
    }
    fn acosh(&self) -> Self {
        self.unary(Unary::Acosh)
    }
    fn atanh(&self) -> Self {
        self.unary(Unary::Atanh)
    }
    /// num-dual's formula for `f64`; the small-argument branch is decided at the trace point.
    fn sph_j0(&self) -> Self {
        let x = *self;
        if x.value().abs() < f64::EPSILON {
            Traced::constant(1.0) - x * x / 6.0
        } else {
            x.sin() / x
        }
    }
    /// num-dual's formula for `f64`; the small-argument branch is decided at the trace point.
    fn sph_j1(&self) -> Self {
        let x = *self;
        if x.value().abs() < f64::EPSILON {
            x / 3.0
        } else {
            let (s, c) = x.sin_cos();
            let rec = x.recip();
            (s * rec - c) * rec
        }
    }
    /// num-dual's formula for `f64`; the small-argument branch is decided at the trace point.
    fn sph_j2(&self) -> Self {
        let x = *self;
        if x.value().abs() < f64::EPSILON {
            x * x / 15.0
        } else {
            let (s, c) = x.sin_cos();
            let s2 = x * x;
            ((Traced::constant(3.0) - s2) * s - Traced::constant(3.0) * x * c) / (x * s2)
        }
    }
}
