//! `DIR/plots/<metric>.png`: each numeric metric of `results.csv` against the first swept
//! key, drawn from every complete row of the file (earlier invocations included; failed
//! runs are left out).
//!
//! One line with point markers per value of the second swept key (legend `key = value`),
//! per combination of the other keys when there are more than two. A first key whose
//! values are not all numbers is plotted against the value's index, and the title lists
//! the values by index. A metric without any finite value gets no plot (a stale one is
//! removed). Each PNG is drawn under a temporary name and renamed, so a kill never leaves
//! a half-written plot.

use std::collections::{BTreeMap, HashMap};
use std::fs;
use std::path::Path;

use rayon::prelude::*;

use super::columns::{columns, Column};
use super::grid::Grid;
use crate::error::CliError;
use crate::plot::{line_charts, Chart, Series};
use crate::scenario::KEYS;

/// Sub-folder of the sweep folder holding the plots.
pub const PLOTS: &str = "plots";

/// Pixel size of each plot (width, height).
const SIZE: (u32, u32) = (1400, 900);

/// Most first-key values listed in the x-axis label of a non-numeric key.
const MAX_LISTED: usize = 12;

/// Colours in the cycle of [`Series::color`]; further series are dashed.
const PALETTE: usize = 10;

/// Prefix of a plot being drawn (renamed when complete).
const TMP_PREFIX: &str = ".tmp-";

/// The unit of a scenario key from its documentation (`payload mass M (kg, >= 0)` -> `kg`),
/// if it reads like one.
pub fn key_unit(key: &str) -> Option<&'static str> {
    let doc = KEYS.iter().find(|k| k.path == key)?.doc;
    let open = doc.find('(')?;
    let inside = &doc[open + 1..];
    let inside = &inside[..inside.find(')')?];
    let unit = inside.split([',', ';']).next()?.trim();
    let looks = !unit.is_empty()
        && unit.len() <= 16
        && !unit.starts_with(|c: char| c.is_ascii_digit())
        && !unit.contains(['<', '>', '=', ':', ' ']);
    looks.then_some(unit)
}

/// The x axis: a coordinate per first-key value, the axis label, and for a non-numeric
/// key the list of values by index (for the title).
struct XAxis {
    coord: HashMap<String, f64>,
    label: String,
    legend: Option<String>,
}

fn x_axis(key: &str, values: &[String]) -> XAxis {
    let numbers: Option<Vec<f64>> = values
        .iter()
        .map(|v| v.parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect();
    match numbers {
        Some(xs) => XAxis {
            coord: values.iter().cloned().zip(xs).collect(),
            label: match key_unit(key) {
                Some(u) => format!("{key} ({u})"),
                None => key.to_string(),
            },
            legend: None,
        },
        None => {
            let mut listed: Vec<String> = values
                .iter()
                .take(MAX_LISTED)
                .enumerate()
                .map(|(i, v)| format!("{i} = {v}"))
                .collect();
            if values.len() > MAX_LISTED {
                listed.push("...".into());
            }
            XAxis {
                coord: values
                    .iter()
                    .enumerate()
                    .map(|(i, v)| (v.clone(), i as f64))
                    .collect(),
                label: format!("{key} (value index)"),
                legend: Some(listed.join(", ")),
            }
        }
    }
}

/// One line of a chart: its legend text and points (x, y).
type Line = (String, Vec<(f64, f64)>);

/// The chart of one metric column, or None when it has no finite value.
fn chart(
    grid: &Grid,
    col: &Column,
    ci: usize,
    rows: &[&Vec<String>],
    x: &XAxis,
    orders: &[HashMap<&str, usize>],
) -> Option<Chart> {
    let nk = grid.varies.len();
    // Series keyed by the grid positions of the other keys' values (grid order).
    let mut series: BTreeMap<Vec<usize>, Line> = BTreeMap::new();
    for r in rows {
        let Some(y) = r[ci].parse::<f64>().ok().filter(|y| y.is_finite()) else {
            continue;
        };
        let Some(&xv) = x.coord.get(&r[0]) else {
            continue;
        };
        let pos: Vec<usize> = (1..nk)
            .map(|k| orders[k].get(r[k].as_str()).copied().unwrap_or(usize::MAX))
            .collect();
        let entry = series.entry(pos).or_insert_with(|| {
            let label = if nk == 1 {
                col.name.clone()
            } else {
                (1..nk)
                    .map(|k| format!("{} = {}", grid.varies[k].key, r[k]))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            (label, Vec::new())
        });
        entry.1.push((xv, y));
    }
    if series.is_empty() {
        return None;
    }
    let mut title = format!("{} ({}) vs {}", col.name, col.unit, grid.varies[0].key);
    if let Some(values) = &x.legend {
        title += &format!(": {values}");
    }
    let mut c = Chart::new(
        title,
        x.label.clone(),
        format!("{} ({})", col.what, col.unit),
    );
    for (i, (_, (label, mut pts))) in series.into_iter().enumerate() {
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        c = c.with(
            Series::new(label, pts)
                .color(i)
                .dashed((i / PALETTE) % 2 == 1),
        );
    }
    Some(c)
}

/// Draws `chart` to `dir/<name>.png` through a temporary file.
fn draw(dir: &Path, name: &str, chart: &Chart) -> Result<(), CliError> {
    let target = dir.join(format!("{name}.png"));
    let tmp = dir.join(format!("{TMP_PREFIX}{}-{name}.png", std::process::id()));
    let fail = |e: String| CliError::failure(format!("{}: {e}", target.display()));
    line_charts(&tmp, SIZE, "", std::slice::from_ref(chart), 1).map_err(|e| {
        let _ = fs::remove_file(&tmp);
        fail(e.to_string())
    })?;
    fs::rename(&tmp, &target).map_err(|e| fail(e.to_string()))
}

/// Writes one plot per numeric metric column of `rows` (the full results, header order
/// `header`) into `dir/plots/`, in the current rayon pool; returns how many were drawn.
pub fn write_plots(
    dir: &Path,
    grid: &Grid,
    header: &[String],
    rows: &[Vec<String>],
) -> Result<usize, CliError> {
    let nk = grid.varies.len();
    let status = header.iter().position(|h| h == "status").unwrap_or(nk);
    let complete: Vec<&Vec<String>> = rows
        .iter()
        .filter(|r| r.get(status).map(String::as_str) == Some("complete"))
        .collect();
    let owned: Vec<Vec<String>> = complete.iter().map(|r| (*r).clone()).collect();
    let values: Vec<Vec<String>> = (0..nk).map(|k| grid.values_in(k, &owned)).collect();
    let orders: Vec<HashMap<&str, usize>> = values
        .iter()
        .map(|v| v.iter().enumerate().map(|(i, s)| (s.as_str(), i)).collect())
        .collect();
    let x = x_axis(&grid.varies[0].key, &values[0]);
    let plots = dir.join(PLOTS);
    fs::create_dir_all(&plots)
        .map_err(|e| CliError::failure(format!("cannot create {}: {e}", plots.display())))?;
    super::store::remove_stale_temps(&plots);
    let cols = columns();
    let jobs: Vec<(String, Option<Chart>)> = cols
        .iter()
        .enumerate()
        .filter(|(_, c)| c.plot)
        .map(|(i, c)| {
            (
                c.name.clone(),
                chart(grid, c, nk + i, &complete, &x, &orders),
            )
        })
        .collect();
    let drawn: Vec<Result<bool, CliError>> = jobs
        .par_iter()
        .map(|(name, c)| match c {
            Some(c) => draw(&plots, name, c).map(|()| true),
            None => {
                let _ = fs::remove_file(plots.join(format!("{name}.png")));
                Ok(false)
            }
        })
        .collect();
    let mut n = 0;
    for d in drawn {
        n += usize::from(d?);
    }
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_of_keys() {
        assert_eq!(key_unit("payload.mass"), Some("kg"));
        assert_eq!(key_unit("link1.length"), Some("m"));
        assert_eq!(key_unit("simulation.end_time"), Some("s"));
        assert_eq!(key_unit("model.damping_ratio"), Some("dimensionless"));
        assert_eq!(key_unit("simulation.rtol"), None);
        assert_eq!(key_unit("model.kind"), None);
        assert_eq!(key_unit("no.such"), None);
    }

    #[test]
    fn non_numeric_axis_lists_values() {
        let x = x_axis("model.kind", &["rr".into(), "ttel".into()]);
        assert_eq!(x.label, "model.kind (value index)");
        assert_eq!(x.legend.as_deref(), Some("0 = rr, 1 = ttel"));
        assert_eq!(x.coord["ttel"], 1.0);
        let x = x_axis("payload.mass", &["0.5".into(), "1".into()]);
        assert_eq!(x.label, "payload.mass (kg)");
        assert_eq!(x.legend, None);
        assert_eq!(x.coord["0.5"], 0.5);
    }
}
