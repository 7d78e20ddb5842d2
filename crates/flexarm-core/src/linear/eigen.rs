//! Modes of a linear model: eigenvalues as frequencies and damping ratios, with shapes.
//!
//! The eigenvalues of A come from nalgebra's real Schur decomposition; each one's
//! eigenvector from two steps of inverse iteration in complex arithmetic (the shift
//! perturbed by a relative 1e-10 so that `A - s I` is invertible). For an eigenvalue
//! `lambda = sigma + j omega_d`: natural frequency `|lambda| / (2 pi)` (Hz), damping
//! ratio `-sigma / |lambda|`, damped frequency `omega_d / (2 pi)`. A real eigenvalue is
//! a non-oscillating mode with damping ratio +1 (decaying) or -1 (growing); a zero
//! eigenvalue has frequency 0 and damping ratio 0.
//!
//! The shape of a mode is the magnitude of each state's component of its eigenvector,
//! scaled so that the largest over the configuration coordinates is 1 (coordinates mix
//! units, rad and m, so compare a coordinate with itself across modes), and the
//! outputs' magnitudes `|C v|` on the same scale.

use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix, DVector};

use super::LinearModel;

/// One mode (one eigenvalue of a conjugate pair, the one with `imag >= 0`).
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// Real part of the eigenvalue (1/s).
    pub real: f64,
    /// Imaginary part (rad/s, >= 0).
    pub imag: f64,
    /// Natural frequency `|lambda| / 2 pi` (Hz).
    pub frequency_hz: f64,
    /// Damped frequency `imag / 2 pi` (Hz).
    pub damped_hz: f64,
    /// Damping ratio `-real / |lambda|` (0 for a zero eigenvalue).
    pub damping_ratio: f64,
    /// Whether the eigenvalue is complex (an oscillation).
    pub oscillatory: bool,
    /// `|v_i|` per configuration coordinate (the first half of the state), largest 1.
    pub shape: Vec<f64>,
    /// `|C v|` per output, on the scale of `shape`.
    pub output_shape: Vec<f64>,
}

/// Relative size below which an imaginary part counts as zero.
const REAL_TOL: f64 = 1e-9;

/// Eigenvector of A for eigenvalue `s` by inverse iteration.
fn eigenvector(a: &DMatrix<f64>, s: Complex<f64>) -> DVector<Complex<f64>> {
    let n = a.nrows();
    let shift = s + Complex::new(1e-10 * (1.0 + s.norm()), 1e-10 * (1.0 + s.norm()));
    let mut m: DMatrix<Complex<f64>> = a.map(|x| Complex::new(x, 0.0));
    for i in 0..n {
        m[(i, i)] -= shift;
    }
    inverse_iteration(m)
}

/// The eigenvalue near `s` refined by the two-sided Rayleigh quotient
/// `u^T A v / u^T v` (u, v left and right eigenvectors by inverse iteration), whose
/// error is quadratic in the eigenvectors' (Schur's eigenvalues of a badly scaled A,
/// soft joints against stiff torsion, lose digits at the low modes), and its right
/// eigenvector.
fn refine(a: &DMatrix<f64>, s: Complex<f64>) -> (Complex<f64>, DVector<Complex<f64>>) {
    let ac: DMatrix<Complex<f64>> = a.map(|x| Complex::new(x, 0.0));
    let mut s = s;
    let mut v = eigenvector(a, s);
    for _ in 0..2 {
        let u = eigenvector(&a.transpose(), s);
        let num = (u.transpose() * &ac * &v)[(0, 0)];
        let den = (u.transpose() * &v)[(0, 0)];
        let t = num / den;
        if !(t.re.is_finite() && t.im.is_finite()) {
            break;
        }
        s = t;
        v = eigenvector(a, s);
    }
    (s, v)
}

/// Three steps of inverse iteration with `m = A - shift I`.
fn inverse_iteration(m: DMatrix<Complex<f64>>) -> DVector<Complex<f64>> {
    let n = m.nrows();
    let lu = m.lu();
    let mut v = DVector::from_fn(n, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.3));
    for _ in 0..3 {
        if let Some(w) = lu.solve(&v) {
            let norm = w.norm();
            if norm.is_finite() && norm > 0.0 {
                v = w / Complex::new(norm, 0.0);
            }
        }
    }
    v
}

/// Diagonal similarity `D^-1 A D` with powers of two that equalize each row's and
/// column's off-diagonal norms (Parlett and Reinsch 1969): the joints' soft and the
/// torsion fields' stiff rows differ by ten orders of magnitude, and without balancing
/// the low eigenvalues lose half their digits. Returns the balanced matrix and D.
fn balance(a: &DMatrix<f64>) -> (DMatrix<f64>, Vec<f64>) {
    let n = a.nrows();
    let mut b = a.clone();
    let mut d = vec![1.0; n];
    for _ in 0..100 {
        let mut done = true;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&j| j != i).map(|j| b[(j, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&j| j != i).map(|j| b[(i, j)].abs()).sum();
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / 2.0 {
                f *= 2.0;
                cc *= 2.0;
                rr /= 2.0;
            }
            while cc > rr * 2.0 {
                f /= 2.0;
                cc /= 2.0;
                rr *= 2.0;
            }
            if (cc + rr) < 0.95 * (c + r) {
                done = false;
                d[i] *= f;
                for j in 0..n {
                    b[(i, j)] /= f;
                    b[(j, i)] *= f;
                }
            }
        }
        if done {
            break;
        }
    }
    (b, d)
}

/// Modes of the linear model, by natural frequency ascending (ties: by real part).
pub fn modes(lin: &LinearModel) -> Vec<Mode> {
    let n = lin.a.nrows();
    if n == 0 {
        return vec![];
    }
    let (a, scale) = balance(&lin.a);
    let a = &a;
    let eig = a.complex_eigenvalues();
    let mut out = Vec::new();
    for s in eig.iter() {
        let mag = s.norm();
        let oscillatory = s.im.abs() > REAL_TOL * (1.0 + mag);
        if oscillatory && s.im < 0.0 {
            continue;
        }
        let s = if oscillatory {
            *s
        } else {
            Complex::new(s.re, 0.0)
        };
        let (s, vb) = refine(a, s);
        let v = DVector::from_fn(n, |i, _| vb[i] * scale[i]);
        let s = if oscillatory {
            Complex::new(s.re, s.im.abs())
        } else {
            Complex::new(s.re, 0.0)
        };
        let half = n / 2;
        let cv = lin.c.map(|x| Complex::new(x, 0.0)) * &v;
        let scale = (0..half).map(|i| v[i].norm()).fold(0.0, f64::max);
        let scale = if scale > 0.0 { scale } else { 1.0 };
        out.push(Mode {
            real: s.re,
            imag: s.im.abs(),
            frequency_hz: mag / (2.0 * PI),
            damped_hz: s.im.abs() / (2.0 * PI),
            damping_ratio: if mag > 0.0 { -s.re / mag } else { 0.0 },
            oscillatory,
            shape: (0..half).map(|i| v[i].norm() / scale).collect(),
            output_shape: cv.iter().map(|x| x.norm() / scale).collect(),
        });
    }
    out.sort_by(|x, y| {
        x.frequency_hz
            .total_cmp(&y.frequency_hz)
            .then(x.real.total_cmp(&y.real))
    });
    out
}

/// The `count` lowest oscillatory modes with damping ratio in `[0, max_damping)`.
pub fn lightly_damped(modes: &[Mode], count: usize, max_damping: f64) -> Vec<Mode> {
    modes
        .iter()
        .filter(|m| m.oscillatory && m.damping_ratio >= 0.0 && m.damping_ratio < max_damping)
        .take(count)
        .cloned()
        .collect()
}
