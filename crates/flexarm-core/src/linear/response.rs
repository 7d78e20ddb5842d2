//! Frequency response `G(j w) = C (j w I - A)^-1 B + D` of a linear model.

use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix};

use super::LinearModel;

/// Frequency response of one input to one output on a grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Response {
    /// Frequencies (Hz).
    pub frequency_hz: Vec<f64>,
    /// Complex gain at each frequency (output unit per input unit).
    pub gain: Vec<Complex<f64>>,
}

impl Response {
    /// Magnitudes `|G|` (output unit per input unit).
    pub fn magnitude(&self) -> Vec<f64> {
        self.gain.iter().map(|g| g.norm()).collect()
    }

    /// Magnitudes in dB, `20 log10 |G|`.
    pub fn magnitude_db(&self) -> Vec<f64> {
        self.gain.iter().map(|g| 20.0 * g.norm().log10()).collect()
    }

    /// Phases (deg), unwrapped along the grid so that neighbours differ by less than 180.
    pub fn phase_deg(&self) -> Vec<f64> {
        let mut out: Vec<f64> = Vec::with_capacity(self.gain.len());
        for g in &self.gain {
            let mut p = g.arg().to_degrees();
            if let Some(prev) = out.last() {
                while p - prev > 180.0 {
                    p -= 360.0;
                }
                while p - prev < -180.0 {
                    p += 360.0;
                }
            }
            out.push(p);
        }
        out
    }
}

/// `points` frequencies (Hz) spaced evenly in log between `f_min` and `f_max` (> 0).
pub fn log_grid(f_min: f64, f_max: f64, points: usize) -> Vec<f64> {
    if points < 2 {
        return vec![f_min];
    }
    let (a, b) = (f_min.ln(), f_max.ln());
    (0..points)
        .map(|k| (a + (b - a) * k as f64 / (points - 1) as f64).exp())
        .collect()
}

/// `G(j 2 pi f)` from input `input` to output `output` at each frequency (Hz). A
/// frequency at an undamped pole gives an infinite gain.
pub fn frequency_response(
    lin: &LinearModel,
    input: usize,
    output: usize,
    frequency_hz: &[f64],
) -> Response {
    let n = lin.order();
    let ac: DMatrix<Complex<f64>> = lin.a.map(|x| Complex::new(-x, 0.0));
    let b = lin.b.column(input).map(|x| Complex::new(x, 0.0));
    let c = lin.c.row(output).map(|x| Complex::new(x, 0.0));
    let d = lin.d[(output, input)];
    let gain = frequency_hz
        .iter()
        .map(|&f| {
            let mut m = ac.clone();
            for i in 0..n {
                m[(i, i)] += Complex::new(0.0, 2.0 * PI * f);
            }
            match m.lu().solve(&b) {
                Some(x) => (&c * x)[(0, 0)] + Complex::new(d, 0.0),
                None => Complex::new(f64::INFINITY, 0.0),
            }
        })
        .collect();
    Response {
        frequency_hz: frequency_hz.to_vec(),
        gain,
    }
}
