//! [`Method`]: which integration method to use, with its user-facing names.

use std::fmt;
use std::str::FromStr;

/// The integration methods: four from diffsol 0.19, two high-order explicit pairs and Radau
/// IIA from differential-equations 0.7.
///
/// | name       | solver                | order        | stability                     |
/// |------------|-----------------------|--------------|-------------------------------|
/// | `bdf`      | variable-order BDF    | 1-5          | A-stable only at orders 1-2   |
/// | `esdirk34` | ESDIRK 3(4)           | 3 (emb. 4)   | L-stable                      |
/// | `trbdf2`   | TR-BDF2               | 2 (emb. 3)   | L-stable                      |
/// | `rk`       | Tsitouras 5(4) (ERK)  | 5 (emb. 4)   | explicit: not for stiff modes |
/// | `vern8`    | Verner 8(7), 13 stages| 8 (emb. 7)   | explicit                      |
/// | `vern9`    | Verner 9(8), 16 stages| 9 (emb. 8)   | explicit                      |
/// | `radau5`   | Radau IIA, 3 stages   | 5 (emb. 3)   | L-stable                      |
/// | `adams`    | CVODE Adams-Moulton   | 1-12         | small stability region        |
///
/// `adams` exists only in builds with the `cvode` feature (SUNDIALS CVODE, see
/// `docs/integrators.md`); [`Method::CVODE_NAMES`] lists its name in every build, so that a
/// build without the feature can say why it refuses it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Variable-order (1-5), variable-step backward differentiation formulae (NDF-style, as in
    /// diffsol's `Bdf`). Cheap per step; orders 3-5 are not A-stable and damp or destabilise
    /// lightly damped modes whose `h * lambda` lies near the imaginary axis.
    Bdf,
    /// Explicit-first-stage singly diagonally implicit Runge-Kutta, order 3 with an order-4
    /// embedded estimate (Jørgensen, Kristensen & Thomsen 2018, gamma = 0.4359). L-stable: safe for stiff oscillatory modes.
    Esdirk34,
    /// TR-BDF2 (trapezoidal stage then BDF2 stage), order 2, L-stable.
    TrBdf2,
    /// Tsitouras 5(4) explicit Runge-Kutta (name `rk`). No Jacobian, no linear solves; the
    /// step is limited by stability to about `3.5 / |lambda_max|` on stiff problems.
    Tsit45,
    /// Verner's 8(7) pair with 13 stages and an order-8 continuous extension (8 more stages
    /// per accepted step). From the `differential-equations` crate (`rkv878e`). Its weights
    /// reach 1.5e4, so in double precision its order conditions 2 and 3 are off by 1.1e-10 and
    /// 1.8e-11: below `h * omega` of about 0.3 it behaves as a second-order method, and at
    /// `rtol` below about 1e-8 it needs far more steps than its order promises (use `vern9`).
    Vern8,
    /// Verner's 9(8) pair with 16 stages and an order-8 continuous extension (5 more stages per
    /// accepted step). From the `differential-equations` crate (`rkv988e`); weights below 1 in
    /// size, order conditions met to 1e-16.
    Vern9,
    /// Radau IIA of order 5 (3-stage collocation), Hairer and Wanner's RADAU5 algorithm as
    /// ported by the `differential-equations` crate: simplified Newton with the exact Jacobian
    /// ([`super::OdeSystem::jacobian`]), one real and one complex LU per factorization,
    /// dense output from the collocation polynomial. L-stable, stiffly accurate.
    Radau5,
    /// Variable-order (1-12), variable-step Adams-Moulton of SUNDIALS CVODE (`CV_ADAMS`), with
    /// Newton iteration on the dense linear solver and the system's own
    /// [`OdeSystem::jacobian`](super::OdeSystem::jacobian). Needs the `cvode` feature.
    #[cfg(feature = "cvode")]
    Adams,
}

impl Method {
    /// All methods of this build, in the order of [`Method::NAMES`].
    pub const ALL: [Method; 7 + CVODE_COUNT] = [
        Method::Bdf,
        Method::Esdirk34,
        Method::TrBdf2,
        Method::Tsit45,
        Method::Vern8,
        Method::Vern9,
        Method::Radau5,
        #[cfg(feature = "cvode")]
        Method::Adams,
    ];

    /// The accepted names, in the order of [`Method::ALL`].
    pub const NAMES: [&'static str; 7 + CVODE_COUNT] = [
        "bdf",
        "esdirk34",
        "trbdf2",
        "rk",
        "vern8",
        "vern9",
        "radau5",
        #[cfg(feature = "cvode")]
        "adams",
    ];

    /// The names of the CVODE methods, in every build (they are in [`Method::NAMES`] only
    /// with the `cvode` feature).
    pub const CVODE_NAMES: [&'static str; 1] = ["adams"];

    /// True for the methods run by SUNDIALS CVODE (`cvode` feature).
    pub fn is_cvode(self) -> bool {
        Method::CVODE_NAMES.contains(&self.name())
    }

    /// The name used by [`FromStr`] and [`fmt::Display`].
    pub fn name(self) -> &'static str {
        match self {
            Method::Bdf => "bdf",
            Method::Esdirk34 => "esdirk34",
            Method::TrBdf2 => "trbdf2",
            Method::Tsit45 => "rk",
            Method::Vern8 => "vern8",
            Method::Vern9 => "vern9",
            Method::Radau5 => "radau5",
            #[cfg(feature = "cvode")]
            Method::Adams => "adams",
        }
    }

    /// True for the methods that solve a nonlinear system per step and use the Jacobian.
    pub fn is_implicit(self) -> bool {
        !matches!(self, Method::Tsit45 | Method::Vern8 | Method::Vern9)
    }

    /// Classical order of the propagated solution (the maximum order for BDF).
    pub fn order(self) -> usize {
        match self {
            Method::Bdf => 5,
            Method::Esdirk34 => 3,
            Method::TrBdf2 => 2,
            Method::Tsit45 => 5,
            Method::Vern8 => 8,
            Method::Vern9 => 9,
            Method::Radau5 => 5,
            #[cfg(feature = "cvode")]
            Method::Adams => 12,
        }
    }
}

/// Number of CVODE methods in this build (0 without the `cvode` feature).
const CVODE_COUNT: usize = if cfg!(feature = "cvode") { 1 } else { 0 };

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Error of parsing a [`Method`] from an unknown name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseMethodError {
    /// The rejected input.
    pub input: String,
}

impl ParseMethodError {
    /// True if the input names a CVODE method and this build lacks the `cvode` feature.
    pub fn needs_cvode_feature(&self) -> bool {
        needs_cvode_feature(&self.input)
    }
}

/// True if `name` is a CVODE method's name and this build lacks the `cvode` feature.
pub(crate) fn needs_cvode_feature(name: &str) -> bool {
    !cfg!(feature = "cvode")
        && Method::CVODE_NAMES.contains(&name.trim().to_ascii_lowercase().as_str())
}

/// Why a CVODE name is refused by a build without the `cvode` feature (with how to enable it).
pub const CVODE_MISSING: &str = "this build lacks the `cvode` feature (SUNDIALS CVODE); \
    rebuild with `--features cvode-vendored` (the bundled SUNDIALS; needs CMake and \
    libclang-dev) or `--features cvode` (the Debian packages libsundials-dev and libclang-dev; \
    docs/integrators.md)";

impl fmt::Display for ParseMethodError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.needs_cvode_feature() {
            write!(
                f,
                "integration method '{}' is not available: {CVODE_MISSING}; ",
                self.input
            )?;
        } else {
            write!(f, "unknown integration method '{}': ", self.input)?;
        }
        write!(f, "allowed names are {}", Method::NAMES.join(", "))
    }
}

impl std::error::Error for ParseMethodError {}

#[cfg(feature = "serde")]
crate::names::serde_by_name!(Method, &Method::NAMES);

impl FromStr for Method {
    type Err = ParseMethodError;

    /// Parses one of [`Method::NAMES`] (ASCII case-insensitive, surrounding whitespace
    /// ignored).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let key = s.trim().to_ascii_lowercase();
        Method::ALL
            .into_iter()
            .find(|m| m.name() == key)
            .ok_or_else(|| ParseMethodError {
                input: s.to_string(),
            })
    }
}
