//! Figures of a study: PNG files drawn with [`crate::plot`] into the report's `figures/`
//! folder, and helpers that turn case results into plot series.
//!
//! Colours: series take the colour of their payload index (see [`payload_color`]), so one
//! payload mass has the same colour in every figure; comparison runs (rigid RR, damped,
//! other laws) are drawn dashed in the colour of the run they are compared with.

use std::path::{Path, PathBuf};

use flexarm_core::sim::Sample;

use super::runner::CaseResult;
use crate::error::CliError;
use crate::plot::{line_charts, Chart, Series};
use crate::plots_out::series;

/// Folder of the figures, relative to the report.
pub const FIGURES: &str = "figures";

/// Pixel size of a figure with `rows` rows of panels.
fn size(rows: usize) -> (u32, u32) {
    (1400, 150 + 450 * rows.max(1) as u32)
}

/// Colour index of reference runs (rigid arm, centred payload): grey.
pub const REFERENCE_COLOR: usize = 7;

/// Colour index of payload number `i` (0-based) of a study: the same in every figure,
/// never the grey of [`REFERENCE_COLOR`] (nine distinct colours, then cycled).
pub fn payload_color(i: usize) -> usize {
    const PAYLOAD: [usize; 9] = [0, 1, 2, 3, 4, 5, 6, 8, 9];
    PAYLOAD[i % PAYLOAD.len()]
}

/// The figures written so far, in the order they were drawn.
#[derive(Debug)]
pub struct FigureSet {
    dir: PathBuf,
    files: Vec<String>,
}

impl FigureSet {
    /// Figures go into `root/figures/` (created).
    pub fn new(root: &Path) -> Result<Self, CliError> {
        let dir = root.join(FIGURES);
        std::fs::create_dir_all(&dir)
            .map_err(|e| CliError::failure(format!("cannot create {}: {e}", dir.display())))?;
        Ok(Self {
            dir,
            files: Vec::new(),
        })
    }

    /// Draws `charts` in `columns` columns under `title` into `figures/<name>.png`;
    /// returns the path relative to the report.
    pub fn draw(
        &mut self,
        name: &str,
        title: &str,
        charts: &[Chart],
        columns: usize,
    ) -> Result<String, CliError> {
        let file = format!("{name}.png");
        let rows = charts.len().div_ceil(columns.max(1));
        line_charts(self.dir.join(&file), size(rows), title, charts, columns)
            .map_err(|e| CliError::failure(format!("figure {file}: {e}")))?;
        let rel = format!("{FIGURES}/{file}");
        self.files.push(rel.clone());
        Ok(rel)
    }

    /// Relative paths of the figures drawn.
    pub fn files(&self) -> &[String] {
        &self.files
    }
}

/// The series `(t, scale * f(sample))` of a run from time `from` (s), non-finite values
/// left out.
pub fn over_time(
    r: &CaseResult,
    label: &str,
    from: f64,
    scale: f64,
    f: impl Fn(&Sample) -> f64,
) -> Series {
    let start = r.samples.partition_point(|s| s.t < from);
    series(&r.samples[start..], label, scale, f)
}

/// The end-effector vibration `v(t)` of a run (mm) from time `from` (s).
pub fn vibration_mm(r: &CaseResult, label: &str, from: f64) -> Series {
    Series::new(
        label,
        r.samples
            .iter()
            .zip(&r.vibration)
            .filter(|(s, _)| s.t >= from)
            .map(|(s, v)| (s.t, 1e3 * v))
            .collect(),
    )
}

/// `scale * (f(a) - f(b))` sample by sample over the common time grid of two runs
/// (runs of one study share their output times).
pub fn difference(
    a: &CaseResult,
    b: &CaseResult,
    label: &str,
    scale: f64,
    f: impl Fn(&Sample) -> f64,
) -> Series {
    Series::new(
        label,
        a.samples
            .iter()
            .zip(&b.samples)
            .filter(|(x, y)| x.t == y.t)
            .map(|(x, y)| (x.t, scale * (f(x) - f(y))))
            .filter(|p| p.1.is_finite())
            .collect(),
    )
}

/// Points `(x, y)` with the non-finite `y` (a metric that does not exist) left out.
pub fn points(xy: impl IntoIterator<Item = (f64, Option<f64>)>) -> Vec<(f64, f64)> {
    xy.into_iter()
        .filter_map(|(x, y)| y.filter(|v| v.is_finite()).map(|v| (x, v)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_drop_missing_values() {
        let p = points([(1.0, Some(2.0)), (2.0, None), (3.0, Some(f64::NAN))]);
        assert_eq!(p, vec![(1.0, 2.0)]);
    }
}
