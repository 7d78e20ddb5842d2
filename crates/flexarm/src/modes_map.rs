//! `flexarm modes --map`: the lowest modes' frequencies and damping ratios across poses
//! and payloads (or any numeric scenario key), as CSV and a plot.
//!
//! An axis is `KEY=START:STOP:STEP` (inclusive) or `KEY=V1,V2,...`. `theta1_deg` and
//! `theta2_deg` move the pose at which the model is linearized (the other joint stays at
//! the scenario's initial angle); any other key is a scenario key set on each point
//! (`payload.mass=1:14:1`), which rebuilds the model. At most two axes: with two, the
//! plot draws one line per value of the second axis against the first.

use std::path::{Path, PathBuf};

use flexarm_core::linear::{self, LoopKind};

use crate::error::CliError;
use crate::linear_cmd::{linearize, loop_kind, write_atomic};
use crate::plot::{line_charts, Chart, Series};
use crate::scenario;

/// One point of a map: the first axis's value, the second's (if any), and the
/// (frequency in Hz, damping ratio) of each mode.
type MapRow = (f64, Option<f64>, Vec<(f64, f64)>);

/// Most points of a map.
const MAX_POINTS: usize = 20_000;

/// One axis of the map.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Key: `theta1_deg`, `theta2_deg` or a scenario key.
    pub key: String,
    /// Values.
    pub values: Vec<f64>,
}

/// Parses `KEY=START:STOP:STEP` or `KEY=V1,V2,...`.
pub fn parse_axis(arg: &str) -> Result<Axis, CliError> {
    let bad = |why: &str| {
        CliError::input(format!(
            "--map {arg}: {why}; expected KEY=START:STOP:STEP or KEY=V1,V2,..., e.g. theta2_deg=0:180:5"
        ))
    };
    let (key, spec) = arg.split_once('=').ok_or_else(|| bad("no '='"))?;
    let num = |s: &str| s.trim().parse::<f64>().ok().filter(|x| x.is_finite());
    let values = if spec.contains(':') {
        let p: Vec<Option<f64>> = spec.split(':').map(num).collect();
        let [Some(a), Some(b), Some(h)] = p.as_slice() else {
            return Err(bad("a range needs three finite numbers"));
        };
        if *h <= 0.0 || b < a {
            return Err(bad("a range needs STEP > 0 and STOP >= START"));
        }
        let n = ((b - a) / h + 1e-9).floor() as usize + 1;
        if n > MAX_POINTS {
            return Err(bad(&format!("more than {MAX_POINTS} values")));
        }
        (0..n).map(|k| a + k as f64 * h).collect()
    } else {
        spec.split(',')
            .map(num)
            .collect::<Option<Vec<f64>>>()
            .ok_or_else(|| bad("values must be finite numbers"))?
    };
    Ok(Axis {
        key: key.trim().to_string(),
        values,
    })
}

/// What to map.
pub struct MapRequest<'a> {
    /// Scenario file.
    pub file: Option<&'a Path>,
    /// `--set` overrides.
    pub sets: &'a [String],
    /// The `--map` arguments.
    pub maps: &'a [String],
    /// `--loop`.
    pub loop_kind: &'a str,
    /// How many modes per point.
    pub modes: usize,
    /// Output folder.
    pub out: PathBuf,
}

fn is_pose(key: &str) -> bool {
    key == "theta1_deg" || key == "theta2_deg"
}

/// The `modes` lowest oscillatory modes at one point: (frequency Hz, damping ratio).
fn point(
    sets: &[String],
    file: Option<&Path>,
    pose: &[(String, f64)],
    kind: LoopKind,
    modes: usize,
) -> Result<Vec<(f64, f64)>, CliError> {
    let l = scenario::load(file, sets)?;
    let model = scenario::build_model(&l)?;
    let mut joints = l.scenario.initial.joints_deg;
    for (k, v) in pose {
        joints[if k == "theta1_deg" { 0 } else { 1 }] = *v;
    }
    let lin = linearize(&l, &model, joints.map(f64::to_radians), kind)?;
    let all = linear::modes(&lin);
    Ok(all
        .iter()
        .filter(|m| m.oscillatory)
        .take(modes)
        .map(|m| (m.frequency_hz, m.damping_ratio))
        .collect())
}

/// Runs `flexarm modes --map`: writes `modes_map.csv` and `modes_map.png` into `out`.
pub fn run(r: &MapRequest) -> Result<(), CliError> {
    let axes: Vec<Axis> = r
        .maps
        .iter()
        .map(|m| parse_axis(m))
        .collect::<Result<_, _>>()?;
    if axes.len() > 2 {
        return Err(CliError::input(format!(
            "--map given {} times: at most two axes",
            axes.len()
        )));
    }
    if axes.len() == 2 && axes[0].key == axes[1].key {
        return Err(CliError::input(format!(
            "--map {}: the same axis twice",
            axes[0].key
        )));
    }
    if !(1..=12).contains(&r.modes) {
        return Err(CliError::input(format!(
            "--map-modes = {}: allowed 1 to 12",
            r.modes
        )));
    }
    let kind = loop_kind(r.loop_kind, "torque")?;
    let second: Vec<Option<f64>> = match axes.get(1) {
        Some(a) => a.values.iter().copied().map(Some).collect(),
        None => vec![None],
    };
    if axes[0].values.len() * second.len() > MAX_POINTS {
        return Err(CliError::input(format!(
            "--map: more than {MAX_POINTS} points"
        )));
    }
    let mut rows: Vec<MapRow> = Vec::new();
    for &v2 in &second {
        for &v1 in &axes[0].values {
            let mut sets = r.sets.to_vec();
            let mut pose = Vec::new();
            for (a, v) in axes.iter().zip([Some(v1), v2]) {
                let v = v.unwrap_or(f64::NAN);
                if is_pose(&a.key) {
                    pose.push((a.key.clone(), v));
                } else {
                    sets.push(format!("{}={v:?}", a.key));
                }
            }
            rows.push((v1, v2, point(&sets, r.file, &pose, kind, r.modes)?));
        }
    }
    let mut csv = axes[0].key.clone();
    if let Some(a) = axes.get(1) {
        csv += &format!(",{}", a.key);
    }
    for k in 1..=r.modes {
        csv += &format!(",f{k}_hz,zeta{k}");
    }
    csv.push('\n');
    for (v1, v2, m) in &rows {
        csv += &format!("{v1}");
        if let Some(v) = v2 {
            csv += &format!(",{v}");
        }
        for k in 0..r.modes {
            match m.get(k) {
                Some((f, z)) => csv += &format!(",{f},{z}"),
                None => csv += ",,",
            }
        }
        csv.push('\n');
    }
    write_atomic(&r.out.join("modes_map.csv"), csv.as_bytes())?;
    let mut charts = Vec::new();
    for k in 0..r.modes.min(3) {
        let mut c = Chart::new(
            format!("mode {} ({} loop)", k + 1, kind.name()),
            axes[0].key.clone(),
            "natural frequency (Hz)",
        );
        for (i, &v2) in second.iter().enumerate() {
            let pts = rows
                .iter()
                .filter(|row| row.1 == v2)
                .filter_map(|row| row.2.get(k).map(|m| (row.0, m.0)))
                .collect();
            let label = match (v2, axes.get(1)) {
                (Some(v), Some(a)) => format!("{} = {v}", a.key),
                _ => format!("f{}", k + 1),
            };
            c = c.with(Series::new(label, pts).color(i));
        }
        charts.push(c);
    }
    let png = r.out.join("modes_map.png");
    let tmp = r.out.join("modes_map.partial.png");
    line_charts(&tmp, (1400, 500), "frequency map", &charts, charts.len())
        .map_err(|e| CliError::failure(format!("plot: {e}")))?;
    std::fs::rename(&tmp, &png)
        .map_err(|e| CliError::failure(format!("cannot write {}: {e}", png.display())))?;
    println!(
        "flexarm modes --map: {} points, {}",
        rows.len(),
        r.out.join("modes_map.csv").display()
    );
    Ok(())
}
