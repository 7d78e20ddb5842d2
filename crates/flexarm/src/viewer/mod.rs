//! `view.html`: one self-contained page (no network, opens from the file system) with
//! the arm in 3-D (play / pause, time slider, speed, exaggeration, orbit and zoom with
//! the mouse) beside the time plots, whose cursor follows the animation; clicking a plot
//! jumps there.
//!
//! The page's script is the project's own `assets/viewer.js` (a perspective projection
//! of a few tubes onto a canvas, and line plots), its style `assets/viewer.css`; both are
//! inlined with `include_str!`. The data is inlined as JSON: the [`Scene`] at its frame
//! rate (rigid link axes, elastic displacements in micrometres, twists in microradians)
//! and the plotted series thinned to at most [`PLOT_POINTS`] points.

use std::fmt::Write as _;
use std::path::Path;

use flexarm_core::sim::Sample;

use crate::animation::scene::{Scene, NODES};
use crate::error::CliError;

/// Name of the viewer in a run folder.
pub const VIEWER: &str = "view.html";

/// Most points per plotted series.
pub const PLOT_POINTS: usize = 800;

/// The page's script (written in the project).
pub const SCRIPT: &str = include_str!("../../assets/viewer.js");
/// The page's style sheet.
pub const STYLE: &str = include_str!("../../assets/viewer.css");

/// `v` with at most `dec` decimals, trailing zeros dropped.
fn num(v: f64, dec: usize) -> String {
    if !v.is_finite() {
        return "null".into();
    }
    let s = format!("{v:.dec$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

fn list(out: &mut String, vals: impl IntoIterator<Item = f64>, dec: usize) {
    out.push('[');
    for (i, v) in vals.into_iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push_str(&num(v, dec));
    }
    out.push(']');
}

fn json_str(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}

/// One plotted series: panel index, label, colour index, dashed, value of a sample.
type SeriesDef = (usize, &'static str, usize, bool, fn(&Sample) -> f64);

const DEG: f64 = 180.0 / std::f64::consts::PI;

fn series_defs(has_ref: bool) -> Vec<SeriesDef> {
    let mut d: Vec<SeriesDef> = vec![
        (0, "theta1", 0, false, |s| DEG * s.theta[0]),
        (0, "theta2", 1, false, |s| DEG * s.theta[1]),
    ];
    if has_ref {
        d.push((0, "theta1 reference", 0, true, |s| DEG * s.theta_ref[0]));
        d.push((0, "theta2 reference", 1, true, |s| DEG * s.theta_ref[1]));
    }
    d.extend([
        (
            1,
            "w1(l1)",
            0,
            false,
            (|s| 1e3 * s.w_tip[0]) as fn(&Sample) -> f64,
        ),
        (1, "w2(l2)", 1, false, |s| 1e3 * s.w_tip[1]),
        (2, "eta1(l1)", 2, false, |s| 1e3 * s.eta_tip[0]),
        (2, "eta2(l2)", 3, false, |s| 1e3 * s.eta_tip[1]),
        (3, "|pc - pc_rigid|", 0, false, |s| 1e3 * s.ee_dev),
    ]);
    d
}

/// The page's data as JSON: `title`, the scene and the plots.
pub fn data_json(title: &str, scene: &Scene, samples: &[Sample]) -> String {
    let mut o = String::with_capacity(64 * 1024);
    let _ = write!(
        o,
        "{{\"title\":{},\"exaggeration\":{},\"fps\":{},\"nodes\":{NODES},\"lengths\":",
        json_str(title),
        num(scene.exaggeration, 6),
        num(scene.fps, 9)
    );
    list(&mut o, scene.lengths, 6);
    o += ",\"half\":";
    list(&mut o, scene.payload_half, 5);
    o += ",\"t\":";
    list(&mut o, scene.frames.iter().map(|f| f.t), 4);
    o += ",\"ee_dev_um\":";
    list(&mut o, scene.frames.iter().map(|f| 1e6 * f.ee_dev), 2);
    // Per frame: per link the rigid origin o and unit axis g (m), the rigid frame's x and
    // z axes, the elastic displacement of each node (um) and its twist (urad); then the
    // payload: rigid centre (m), elastic displacement (um), R3's columns.
    o += ",\"frames\":[";
    for (k, f) in scene.frames.iter().enumerate() {
        if k > 0 {
            o.push(',');
        }
        let mut v: Vec<(f64, usize)> = Vec::with_capacity(128);
        for (i, l) in f.links.iter().enumerate() {
            let (a, b) = (l.rigid[0], l.rigid[NODES - 1]);
            let g = [0, 1, 2].map(|j| (b[j] - a[j]) / scene.lengths[i]);
            v.extend(a.iter().map(|&x| (x, 5)));
            v.extend(g.iter().chain(&l.x_axis).chain(&l.z_axis).map(|&x| (x, 5)));
            v.extend(l.elastic.iter().flatten().map(|&x| (1e6 * x, 1)));
            v.extend(l.twist.iter().map(|&x| (1e6 * x, 1)));
        }
        v.extend(f.payload_rigid.iter().map(|&x| (x, 5)));
        v.extend(f.payload_elastic.iter().map(|&x| (1e6 * x, 1)));
        v.extend(f.payload_axes.iter().flatten().map(|&x| (x, 5)));
        o.push('[');
        for (j, (x, d)) in v.iter().enumerate() {
            if j > 0 {
                o.push(',');
            }
            o.push_str(&num(*x, *d));
        }
        o.push(']');
    }
    o += "],\"panels\":[\"Joint angles (deg)\",\"Tip deflections (mm)\",\"Tip twists (mrad)\",\"End-effector deviation (mm)\"]";
    let stride = samples.len().div_ceil(PLOT_POINTS).max(1);
    let picked: Vec<&Sample> = samples.iter().step_by(stride).collect();
    o += ",\"plot_t\":";
    list(&mut o, picked.iter().map(|s| s.t), 4);
    o += ",\"series\":[";
    let has_ref = samples.first().is_some_and(|s| s.theta_ref[0].is_finite());
    for (i, (panel, label, color, dashed, f)) in series_defs(has_ref).into_iter().enumerate() {
        if i > 0 {
            o.push(',');
        }
        let _ = write!(
            o,
            "{{\"panel\":{panel},\"label\":{},\"color\":{color},\"dashed\":{dashed},\"y\":",
            json_str(label)
        );
        list(&mut o, picked.iter().map(|s| f(s)), 5);
        o.push('}');
    }
    o += "]}";
    o
}

/// The viewer as an HTML fragment (a `div` with its data, style and script), for a page
/// of its own or embedded in a report.
pub fn fragment(data: &str) -> String {
    // `</` cannot appear inside the inlined JSON or script.
    let data = data.replace("</", "<\\/");
    format!(
        "<div class=\"flexarm-viewer\">\n<script type=\"application/json\" class=\"flexarm-data\">{data}</script>\n</div>\n"
    )
}

/// Style and script the fragments of a page need, once per page.
pub fn head() -> String {
    format!("<style>\n{STYLE}</style>\n")
}

/// The script, once per page, after the fragments.
pub fn script() -> String {
    format!(
        "<script>\n{}</script>\n",
        SCRIPT.replace("</script", "<\\/script")
    )
}

/// A whole page around one viewer.
pub fn page(title: &str, data: &str) -> String {
    let esc = title.replace('&', "&amp;").replace('<', "&lt;");
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{esc}</title>\n{}</head>\n<body>\n<h1>{esc}</h1>\n{}{}</body>\n</html>\n",
        head(),
        fragment(data),
        script()
    )
}

/// Writes `dir/view.html` for `scene` and `samples`.
pub fn write_viewer(
    dir: &Path,
    title: &str,
    scene: &Scene,
    samples: &[Sample],
) -> Result<(), CliError> {
    let path = dir.join(VIEWER);
    let html = page(title, &data_json(title, scene, samples));
    std::fs::write(&path, html).map_err(|e| CliError::failure(format!("{}: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_valid_json() {
        assert_eq!(num(1.2300, 4), "1.23");
        assert_eq!(num(-0.00001, 2), "0");
        assert_eq!(num(12.0, 3), "12");
        assert_eq!(num(f64::NAN, 3), "null");
        let mut s = String::new();
        list(&mut s, [1.0, -2.5, f64::INFINITY], 3);
        let v: serde_json::Value = serde_json::from_str(&s).unwrap();
        assert_eq!(v, serde_json::json!([1, -2.5, null]));
    }
}
