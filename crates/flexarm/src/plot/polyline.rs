//! Pixel polylines as the charts draw them: a dense series reduced to one band per pixel
//! column, thinned to points a few pixels apart, and cut into dashes measured along the line.

/// Per pixel column of a polyline sampled more densely than two points per column and
/// in increasing x: `(x, lowest y, highest y, mean y)`; `None` otherwise.
pub(super) fn columns(pts: &[(i32, i32)]) -> Option<Vec<(i32, i32, i32, i32)>> {
    let (first, last) = (pts.first()?, pts.last()?);
    let span = (last.0 - first.0).max(0) as usize + 1;
    if pts.len() < 2 * span || pts.windows(2).any(|w| w[1].0 < w[0].0) {
        return None;
    }
    let mut out: Vec<(i32, i32, i32, i32)> = Vec::with_capacity(span);
    let (mut sum, mut n) = (0i64, 0i64);
    for &(x, y) in pts {
        match out.last_mut() {
            Some(c) if c.0 == x => {
                c.1 = c.1.min(y);
                c.2 = c.2.max(y);
            }
            _ => {
                out.push((x, y, y, y));
                (sum, n) = (0, 0);
            }
        }
        sum += i64::from(y);
        n += 1;
        if let Some(c) = out.last_mut() {
            c.3 = (sum as f64 / n as f64).round() as i32;
        }
    }
    Some(out)
}

/// The points of the polyline `pts` (pixels) at least `min` pixels from the previous
/// point kept; the last point is always kept.
pub(super) fn thin(pts: &[(i32, i32)], min: f64) -> Vec<(i32, i32)> {
    let mut out: Vec<(i32, i32)> = Vec::with_capacity(pts.len());
    for (i, &p) in pts.iter().enumerate() {
        let far = out.last().is_none_or(|&q: &(i32, i32)| {
            ((((p.0 - q.0).pow(2) + (p.1 - q.1).pow(2)) as f64).sqrt()) >= min
        });
        if (far || i + 1 == pts.len()) && out.last() != Some(&p) {
            out.push(p);
        }
    }
    out
}

/// Splits the polyline `pts` (pixels) into dashes `on` pixels long separated by gaps of
/// `off` pixels, measured along the line, so the pattern does not depend on how densely
/// the line is sampled.
pub(super) fn dashes(pts: &[(i32, i32)], on: f64, off: f64) -> Vec<Vec<(i32, i32)>> {
    let mut out: Vec<Vec<(i32, i32)>> = Vec::new();
    let mut cur: Vec<(i32, i32)> = Vec::new();
    // Position within the current on + off period (pixels).
    let mut phase = 0.0;
    let lerp = |a: (i32, i32), b: (i32, i32), u: f64| {
        (
            (a.0 as f64 + u * (b.0 - a.0) as f64).round() as i32,
            (a.1 as f64 + u * (b.1 - a.1) as f64).round() as i32,
        )
    };
    if let Some(&p) = pts.first() {
        cur.push(p);
    }
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (((b.0 - a.0).pow(2) + (b.1 - a.1).pow(2)) as f64).sqrt();
        let mut at = 0.0;
        while at < len {
            let drawing = phase < on;
            let left = if drawing {
                on - phase
            } else {
                on + off - phase
            };
            let step = left.min(len - at);
            at += step;
            phase += step;
            let p = lerp(a, b, if len > 0.0 { at / len } else { 1.0 });
            if drawing {
                cur.push(p);
            }
            if phase >= on + off {
                phase = 0.0;
                cur.push(p);
            } else if drawing && phase >= on && cur.len() > 1 {
                out.push(std::mem::take(&mut cur));
            }
        }
        if len == 0.0 && phase < on {
            cur.push(b);
        }
    }
    if cur.len() > 1 {
        out.push(cur);
    }
    out.retain(|d| d.len() > 1);
    for d in &mut out {
        d.dedup();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dense_series_reduce_to_column_bands_and_means() {
        // Four points per column alternating 0 and 10: band 0..10, mean 5.
        let pts: Vec<(i32, i32)> = (0..12).map(|k| (k / 4, 10 * (k % 2))).collect();
        assert_eq!(
            columns(&pts),
            Some(vec![(0, 0, 10, 5), (1, 0, 10, 5), (2, 0, 10, 5)])
        );
        // Sparse or backwards: drawn as given.
        assert_eq!(columns(&[(0, 0), (5, 1)]), None);
        assert_eq!(columns(&[(3, 0), (2, 0), (2, 1), (2, 2), (1, 1)]), None);
    }

    #[test]
    fn thinning_keeps_points_three_pixels_apart_and_the_ends() {
        let dense: Vec<(i32, i32)> = (0..=10).map(|x| (x, 0)).collect();
        assert_eq!(
            thin(&dense, 3.0),
            vec![(0, 0), (3, 0), (6, 0), (9, 0), (10, 0)]
        );
        assert_eq!(thin(&[(1, 1), (1, 1)], 3.0), vec![(1, 1)]);
    }

    #[test]
    fn dashes_follow_the_length_not_the_samples() {
        // A straight line of 100 pixels sampled every pixel: 14 on, 8 off.
        let dense: Vec<(i32, i32)> = (0..=100).map(|x| (x, 5)).collect();
        let sparse = vec![(0, 5), (100, 5)];
        let (a, b) = (dashes(&dense, 14.0, 8.0), dashes(&sparse, 14.0, 8.0));
        let ends = |d: &Vec<Vec<(i32, i32)>>| -> Vec<(i32, i32)> {
            d.iter().map(|s| (s[0].0, s[s.len() - 1].0)).collect()
        };
        assert_eq!(ends(&a), ends(&b));
        assert_eq!(
            ends(&a),
            vec![(0, 14), (22, 36), (44, 58), (66, 80), (88, 100)]
        );
    }
}
