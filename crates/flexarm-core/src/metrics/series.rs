//! Operations on a sampled signal taken as linear in time between samples.
//!
//! `t` (s) is finite and strictly increasing (checked by the callers); `y`
//! has its length.

/// `y` at time `x` (s), interpolated linearly between samples and held at the
/// first or last sample outside the record.
pub fn interpolate(t: &[f64], y: &[f64], x: f64) -> f64 {
    let n = t.len();
    if x <= t[0] {
        return y[0];
    }
    if x >= t[n - 1] {
        return y[n - 1];
    }
    let k = t.partition_point(|&tk| tk <= x); // t[k-1] <= x < t[k]
    let f = (x - t[k - 1]) / (t[k] - t[k - 1]);
    y[k - 1] + f * (y[k] - y[k - 1])
}

/// [`interpolate`] for queries that mostly come in increasing order (a shifted copy
/// of the time axis): the same values, with the interval found by walking on from
/// the previous query's instead of a binary search (any order stays correct: a
/// query before the current interval starts a new search).
pub struct Forward<'a> {
    t: &'a [f64],
    y: &'a [f64],
    /// First index with `t[k] > x` for the last interior query `x` (0 before any).
    k: usize,
}

impl<'a> Forward<'a> {
    /// Interpolation of `y` sampled at `t` (s).
    pub fn new(t: &'a [f64], y: &'a [f64]) -> Self {
        Self { t, y, k: 0 }
    }

    /// `interpolate(t, y, x)`.
    pub fn at(&mut self, x: f64) -> f64 {
        let (t, y) = (self.t, self.y);
        let n = t.len();
        if x <= t[0] {
            return y[0];
        }
        if x >= t[n - 1] {
            return y[n - 1];
        }
        if self.k == 0 || t[self.k - 1] > x {
            self.k = t.partition_point(|&tk| tk <= x);
        }
        while t[self.k] <= x {
            self.k += 1;
        }
        let k = self.k;
        let f = (x - t[k - 1]) / (t[k] - t[k - 1]);
        y[k - 1] + f * (y[k] - y[k - 1])
    }
}

/// Time average of `y` over `[a, b]` ∩ `[t[0], t[last]]` (units of `y`):
/// `(1/(b' - a')) * integral of the piecewise-linear y`, with `y`
/// interpolated at the window ends. `None` when the intersection has zero
/// length (then there is no average to take).
pub fn time_mean(t: &[f64], y: &[f64], a: f64, b: f64) -> Option<f64> {
    let a = a.max(t[0]);
    let b = b.min(t[t.len() - 1]);
    if b <= a {
        return None;
    }
    let mut integral = 0.0;
    let (mut t_prev, mut y_prev) = (a, interpolate(t, y, a));
    for (&tk, &yk) in t.iter().zip(y) {
        if tk <= a {
            continue;
        }
        if tk >= b {
            break;
        }
        integral += 0.5 * (yk + y_prev) * (tk - t_prev);
        (t_prev, y_prev) = (tk, yk);
    }
    let yb = interpolate(t, y, b);
    integral += 0.5 * (yb + y_prev) * (b - t_prev);
    Some(integral / (b - a))
}

/// Index of the first sample at or after `t_from` (s), `None` if there is none.
pub fn first_at_or_after(t: &[f64], t_from: f64) -> Option<usize> {
    let k = t.partition_point(|&tk| tk < t_from);
    (k < t.len()).then_some(k)
}

/// Time (s) after which `|e|` stays `<= band` until the end of the record,
/// looking only at samples at or after `t_from` (s).
///
/// Let `k` be the last such sample with `|e[k]| > band`. If there is none,
/// the signal is inside the band from the first sample at or after `t_from`,
/// and that sample's time is returned. If `k` is the last sample, the signal
/// never settles within the record: `None`. Otherwise the answer is where the
/// linear interpolant between samples `k` and `k + 1` enters the band
/// (crosses `+band` or `-band`, whichever side `e[k]` is on). `None` also
/// when no sample lies at or after `t_from`.
pub fn settle_time(t: &[f64], e: &[f64], band: f64, t_from: f64) -> Option<f64> {
    let first = first_at_or_after(t, t_from)?;
    let last_out = (first..t.len()).rev().find(|&k| e[k].abs() > band);
    match last_out {
        None => Some(t[first]),
        Some(k) if k + 1 == t.len() => None,
        Some(k) => {
            let (e0, e1) = (e[k], e[k + 1]);
            let edge = if e0 > band { band } else { -band };
            let f = (edge - e0) / (e1 - e0);
            Some(t[k] + f * (t[k + 1] - t[k]))
        }
    }
}

/// First time (s) at or after `t_from` (s) at which `y` reaches `level`
/// going up: the first sample `k` with `y[k] >= level`, interpolated linearly
/// with the sample before it (if that sample is also at or after `t_from`;
/// otherwise `t[k]`). `None` if `y` never reaches `level`.
pub fn first_upward_crossing(t: &[f64], y: &[f64], level: f64, t_from: f64) -> Option<f64> {
    let first = first_at_or_after(t, t_from)?;
    let k = (first..t.len()).find(|&k| y[k] >= level)?;
    if k == first {
        return Some(t[k]);
    }
    let f = (level - y[k - 1]) / (y[k] - y[k - 1]);
    Some(t[k - 1] + f * (t[k] - t[k - 1]))
}

/// Maximum of `y` over samples at or after `t_from` (s) and the time (s) of
/// the first sample attaining it; `None` if there are no such samples.
pub fn max_from(t: &[f64], y: &[f64], t_from: f64) -> Option<(f64, f64)> {
    let first = first_at_or_after(t, t_from)?;
    let mut best = (y[first], t[first]);
    for k in first + 1..t.len() {
        if y[k] > best.0 {
            best = (y[k], t[k]);
        }
    }
    Some(best)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_linear_and_held_outside() {
        let t = [0.0, 1.0, 3.0];
        let y = [0.0, 2.0, -2.0];
        assert_eq!(interpolate(&t, &y, -1.0), 0.0);
        assert_eq!(interpolate(&t, &y, 0.5), 1.0);
        assert_eq!(interpolate(&t, &y, 1.0), 2.0);
        assert_eq!(interpolate(&t, &y, 2.0), 0.0);
        assert_eq!(interpolate(&t, &y, 9.0), -2.0);
    }

    #[test]
    fn forward_interpolation_equals_interpolate_in_any_order() {
        let t: Vec<f64> = (0..40)
            .map(|k| 0.1 * k as f64 + 0.003 * (k % 7) as f64)
            .collect();
        let y: Vec<f64> = t.iter().map(|x| (3.0 * x).sin()).collect();
        let up: Vec<f64> = (0..500).map(|i| -0.3 + 0.0091 * i as f64).collect();
        let mut queries = up.clone();
        queries.extend(up.iter().rev());
        queries.extend(t.iter().copied());
        queries.extend([2.0, 0.5, 3.5, 0.05, 9.0, -1.0, 1.7]);
        let mut f = Forward::new(&t, &y);
        for x in queries {
            assert_eq!(
                f.at(x).to_bits(),
                interpolate(&t, &y, x).to_bits(),
                "x = {x}"
            );
        }
    }

    #[test]
    fn time_mean_integrates_the_interpolant() {
        let t = [0.0, 1.0, 3.0];
        let y = [0.0, 2.0, -2.0];
        // over [0, 3]: (1 + 0) / 3
        assert!((time_mean(&t, &y, 0.0, 3.0).unwrap() - 1.0 / 3.0).abs() < 1e-15);
        // window inside one interval: y = 2x on [0.25, 0.75] averages 1
        assert!((time_mean(&t, &y, 0.25, 0.75).unwrap() - 1.0).abs() < 1e-15);
        // window clipped to the record
        assert!((time_mean(&t, &y, -5.0, 1.0).unwrap() - 1.0).abs() < 1e-15);
        assert_eq!(time_mean(&t, &y, 4.0, 5.0), None);
        // non-uniform samples of a line give its exact mean
        let t2 = [0.0, 0.1, 0.15, 0.7, 1.0];
        let y2: Vec<f64> = t2.iter().map(|x| 3.0 * x + 1.0).collect();
        assert!((time_mean(&t2, &y2, 0.05, 0.9).unwrap() - (3.0 * 0.475 + 1.0)).abs() < 1e-14);
    }

    #[test]
    fn settle_time_finds_the_last_entry_into_the_band() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let e = [1.0, -0.5, 0.3, 0.05, 0.0];
        // last outside of band 0.1 is k = 2 (0.3), enters at 0.1 between 2 and 3
        let s = settle_time(&t, &e, 0.1, 0.0).unwrap();
        assert!((s - (2.0 + 0.2 / 0.25)).abs() < 1e-15);
        // entering from below
        let e = [1.0, -0.5, -0.3, 0.05, 0.0];
        let s = settle_time(&t, &e, 0.1, 0.0).unwrap();
        assert!((s - (2.0 + 0.2 / 0.35)).abs() < 1e-15);
        // never settles
        assert_eq!(settle_time(&t, &[1.0, 0.0, 0.0, 0.0, 0.2], 0.1, 0.0), None);
        // always inside from t_from on
        assert_eq!(
            settle_time(&t, &[1.0, 0.0, 0.0, 0.0, 0.0], 0.1, 1.0),
            Some(1.0)
        );
        assert_eq!(settle_time(&t, &e, 0.1, 10.0), None);
    }

    #[test]
    fn crossings_and_maxima() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let y = [0.0, 0.5, 1.5, 1.0];
        assert!((first_upward_crossing(&t, &y, 1.0, 0.0).unwrap() - 1.5).abs() < 1e-15);
        assert_eq!(first_upward_crossing(&t, &y, 0.4, 1.0), Some(1.0));
        assert_eq!(first_upward_crossing(&t, &y, 2.0, 0.0), None);
        assert_eq!(max_from(&t, &y, 0.0), Some((1.5, 2.0)));
        assert_eq!(max_from(&t, &y, 2.5), Some((1.0, 3.0)));
        assert_eq!(max_from(&t, &y, 3.5), None);
        assert_eq!(first_at_or_after(&t, 1.0), Some(1));
    }
}
