//! Line charts to PNG: one or more panels, each with title, axis labels (with units),
//! linear or logarithmic axes and a legend.
//!
//! Text is drawn with plotters' `ab_glyph` renderer and the DejaVu Sans font shipped by
//! the `dejavu` crate (registered once, on first use), so no system font or font
//! configuration is needed.
//!
//! ```ignore
//! let chart = Chart::new("Decay", "time t (s)", "amplitude (m)")
//!     .y_scale(Scale::Log)
//!     .with(Series::new("x(t)", vec![(0.0, 1.0), (1.0, 0.37), (2.0, 0.14)]));
//! plot::line_charts("decay.png", (1200, 800), "", &[chart], 1)?;
//! ```

#![allow(dead_code)]

use std::fmt;
use std::ops::Range;
use std::path::Path;
use std::sync::Once;

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

mod polyline;
use polyline::{columns, dashes, thin};

/// Series with more points than this are drawn without point markers.
const MAX_MARKED_POINTS: usize = 60;

/// Font family name under which DejaVu Sans is registered.
pub(crate) const FONT: &str = "sans-serif";

/// Line colours, cycled by [`Series::color`].
const COLORS: [RGBColor; 10] = [
    RGBColor(0, 90, 200),
    RGBColor(220, 50, 32),
    RGBColor(0, 150, 60),
    RGBColor(150, 60, 180),
    RGBColor(230, 140, 0),
    RGBColor(0, 160, 170),
    RGBColor(120, 80, 40),
    RGBColor(90, 90, 90),
    RGBColor(200, 0, 120),
    RGBColor(120, 140, 0),
];

/// Axis scale.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Linear axis.
    Linear,
    /// Base-10 logarithmic axis (non-positive values are dropped).
    Log,
}

/// One line of a chart: points `(x, y)` in the axes' units.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Points in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Index into the colour cycle.
    pub color: usize,
    /// Dashed instead of solid line (hollow instead of filled markers).
    pub dashed: bool,
}

impl Series {
    /// A solid series with colour 0.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            color: 0,
            dashed: false,
        }
    }

    /// Same series with colour index `c` (cycled).
    pub fn color(mut self, c: usize) -> Self {
        self.color = c;
        self
    }

    /// Same series drawn dashed.
    pub fn dashed(mut self, dashed: bool) -> Self {
        self.dashed = dashed;
        self
    }
}

/// One panel: title, axis labels (put the unit in them, e.g. `"time t (s)"`), scales, series.
#[derive(Clone, Debug, PartialEq)]
pub struct Chart {
    /// Panel title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// x-axis scale.
    pub x_scale: Scale,
    /// y-axis scale.
    pub y_scale: Scale,
    /// The lines.
    pub series: Vec<Series>,
}

impl Chart {
    /// An empty linear-linear chart.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            series: Vec::new(),
        }
    }

    /// Same chart with x scale `s`.
    pub fn x_scale(mut self, s: Scale) -> Self {
        self.x_scale = s;
        self
    }

    /// Same chart with y scale `s`.
    pub fn y_scale(mut self, s: Scale) -> Self {
        self.y_scale = s;
        self
    }

    /// Same chart with one more series.
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
}

/// Why a chart could not be drawn.
#[derive(Debug)]
pub struct PlotError(pub String);

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "plot: {}", self.0)
    }
}

impl std::error::Error for PlotError {}

fn err(e: impl fmt::Display) -> PlotError {
    PlotError(e.to_string())
}

pub(crate) fn ensure_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // DejaVu Sans is a valid TrueType font: registration cannot fail.
        let _ = register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
        let _ = register_font(FONT, FontStyle::Bold, dejavu::sans::bold());
    });
}

/// Draws `charts` into a PNG (or, for a `.svg` path, an SVG) of `size` = (width, height) pixels at `path`, laid out in
/// `columns` columns (rows as needed), under an overall `title` (empty for none).
pub fn line_charts(
    path: impl AsRef<Path>,
    size: (u32, u32),
    title: &str,
    charts: &[Chart],
    columns: usize,
) -> Result<(), PlotError> {
    if charts.is_empty() {
        return Err(PlotError("no chart to draw".into()));
    }
    ensure_font();
    let path = path.as_ref();
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"))
    {
        draw_all(
            SVGBackend::new(path, size).into_drawing_area(),
            title,
            charts,
            columns,
        )
    } else {
        draw_all(
            BitMapBackend::new(path, size).into_drawing_area(),
            title,
            charts,
            columns,
        )
    }
}

/// Draws the charts on any plotters backend (PNG bitmap or SVG).
fn draw_all<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    charts: &[Chart],
    columns: usize,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let body = if title.is_empty() {
        root.clone()
    } else {
        root.margin(10, 0, 0, 0)
            .titled(title, (FONT, 30).into_font().style(FontStyle::Bold))
            .map_err(err)?
    };
    let columns = columns.clamp(1, charts.len());
    let rows = charts.len().div_ceil(columns);
    for (area, chart) in body.split_evenly((rows, columns)).iter().zip(charts) {
        draw_chart(area, chart)?;
    }
    root.present().map_err(err)
}

/// Data range of one axis, padded (by a factor on log axes, by 5 % on linear ones).
fn axis_range(values: impl Iterator<Item = f64>, scale: Scale) -> Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && (scale == Scale::Linear || *v > 0.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return if scale == Scale::Log {
            1.0..10.0
        } else {
            0.0..1.0
        };
    }
    match scale {
        Scale::Log => {
            let (lo, hi) = if hi / lo < 10.0 {
                (lo / 3.0, hi * 3.0)
            } else {
                (lo, hi)
            };
            lo / 1.5..hi * 1.5
        }
        Scale::Linear => {
            let pad = if hi > lo {
                0.05 * (hi - lo)
            } else {
                0.5 * lo.abs().max(1.0)
            };
            lo - pad..hi + pad
        }
    }
}

fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
) -> Result<(), PlotError> {
    let pts = || chart.series.iter().flat_map(|s| s.points.iter());
    let xr = axis_range(pts().map(|p| p.0), chart.x_scale);
    let yr = axis_range(pts().map(|p| p.1), chart.y_scale);
    // Linear axes only: a log axis has no round-off zero.
    let span = |r: &Range<f64>, s: Scale| {
        if s == Scale::Linear {
            r.end - r.start
        } else {
            0.0
        }
    };
    let spans = (span(&xr, chart.x_scale), span(&yr, chart.y_scale));
    use Scale::{Linear, Log};
    match (chart.x_scale, chart.y_scale) {
        (Linear, Linear) => draw_in(area, chart, xr, yr, spans),
        (Linear, Log) => draw_in(area, chart, xr, yr.log_scale(), spans),
        (Log, Linear) => draw_in(area, chart, xr.log_scale(), yr, spans),
        (Log, Log) => draw_in(area, chart, xr.log_scale(), yr.log_scale(), spans),
    }
}

fn draw_in<DB: DrawingBackend, X, Y>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
    xr: X,
    yr: Y,
    spans: (f64, f64),
) -> Result<(), PlotError>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let mut ctx = ChartBuilder::on(area)
        .caption(&chart.title, (FONT, 26))
        .margin(18)
        .x_label_area_size(60)
        .y_label_area_size(95)
        .build_cartesian_2d(xr, yr)
        .map_err(err)?;
    ctx.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .axis_desc_style((FONT, 22))
        .label_style((FONT, 18))
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|v| tick(*v, spans.0))
        .y_label_formatter(&|v| tick(*v, spans.1))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(200, 200, 200))
        .draw()
        .map_err(err)?;
    let keep = |p: &&(f64, f64)| {
        p.0.is_finite()
            && p.1.is_finite()
            && (chart.x_scale == Scale::Linear || p.0 > 0.0)
            && (chart.y_scale == Scale::Linear || p.1 > 0.0)
    };
    for s in &chart.series {
        let color = COLORS[s.color % COLORS.len()];
        let pts: Vec<(f64, f64)> = s.points.iter().filter(keep).copied().collect();
        let line = color.stroke_width(3);
        // Lines are drawn in pixels: thinned to points at least 3 pixels apart (plotters
        // draws each segment of a thick line with its own corners, so sub-pixel segments
        // of a densely sampled series came out as crosses and fuzz), dashes laid out
        // along the drawn length (plotters' dashed series restarts its pattern at every
        // data point).
        let spec = ctx.as_coord_spec();
        let pixels: Vec<(i32, i32)> = pts.iter().map(|p| spec.translate(p)).collect();
        let area = ctx.plotting_area().strip_coord_spec();
        let base = area.get_base_pixel();
        let rel = |d: &[(i32, i32)]| {
            d.iter()
                .map(|&(x, y)| (x - base.0, y - base.1))
                .collect::<Vec<_>>()
        };
        // A series denser than its pixel columns (a time series at 2 ms) is drawn as the
        // band between each column's lowest and highest value, lightly, and the line of
        // the column means: fast oscillation shows as a band of its true amplitude and
        // no longer hides the slow motion.
        let pixels = match columns(&pixels) {
            Some(cols) => {
                let mut band: Vec<(i32, i32)> = cols.iter().map(|c| (c.0, c.1)).collect();
                band.extend(cols.iter().rev().map(|c| (c.0, c.2)));
                if cols.iter().any(|c| c.2 - c.1 > 3) {
                    area.draw(&Polygon::new(rel(&band), color.mix(0.3).filled()))
                        .map_err(err)?;
                }
                thin(&cols.iter().map(|c| (c.0, c.3)).collect::<Vec<_>>(), 3.0)
            }
            None => thin(&pixels, 3.0),
        };
        if s.dashed {
            for dash in dashes(&pixels, 14.0, 8.0) {
                area.draw(&PathElement::new(rel(&dash), line))
                    .map_err(err)?;
            }
        } else if pixels.len() > 1 {
            area.draw(&PathElement::new(rel(&pixels), line))
                .map_err(err)?;
        }
        let anno = ctx
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
            .map_err(err)?;
        let gap = color.mix(if s.dashed { 0.0 } else { 1.0 }).stroke_width(3);
        anno.label(&s.label).legend(move |(x, y)| {
            let seg = |a: i32, b: i32, st: ShapeStyle| PathElement::new(vec![(a, 0), (b, 0)], st);
            EmptyElement::at((x, y)) + seg(0, 12, line) + seg(12, 20, gap) + seg(20, 32, line)
        });
        let marker = if s.dashed {
            color.stroke_width(2)
        } else {
            color.filled()
        };
        // Markers show the data points of sparse series (studies); dense time series
        // are drawn as lines only.
        if pts.len() <= MAX_MARKED_POINTS {
            ctx.draw_series(pts.iter().map(|p| Circle::new(*p, 5, marker)))
                .map_err(err)?;
        }
    }
    ctx.configure_series_labels()
        .position(legend_corner(chart))
        .label_font((FONT, 18))
        .legend_area_size(45)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)
}

/// The corner for the legend: the one whose box (35 % of each axis) covers the fewest
/// data points, upper corners first on ties (log axes measured in decades).
fn legend_corner(chart: &Chart) -> SeriesLabelPosition {
    let scaled = |v: f64, s: Scale| match s {
        Scale::Linear => Some(v),
        Scale::Log => (v > 0.0).then(|| v.log10()),
    };
    let pts: Vec<(f64, f64)> = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter_map(|p| Some((scaled(p.0, chart.x_scale)?, scaled(p.1, chart.y_scale)?)))
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    let range = |f: fn(&(f64, f64)) -> f64| {
        let lo = pts.iter().map(f).fold(f64::INFINITY, f64::min);
        let hi = pts.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
        (lo, (hi - lo).max(f64::MIN_POSITIVE))
    };
    let ((x0, dx), (y0, dy)) = (range(|p| p.0), range(|p| p.1));
    let count = |left: bool, upper: bool| {
        pts.iter()
            .filter(|p| {
                let (u, v) = ((p.0 - x0) / dx, (p.1 - y0) / dy);
                (if left { u <= 0.35 } else { u >= 0.65 })
                    && (if upper { v >= 0.65 } else { v <= 0.35 })
            })
            .count()
    };
    use SeriesLabelPosition::*;
    [
        (UpperLeft, true, true),
        (UpperRight, false, true),
        (LowerLeft, true, false),
        (LowerRight, false, false),
    ]
    .into_iter()
    .min_by_key(|&(_, left, upper)| count(left, upper))
    .map_or(UpperLeft, |c| c.0)
}

/// Compact tick label: plain for 0.01..1e4, otherwise `1e-3` style; a tick within
/// round-off of zero on an axis spanning `span` (a linear axis's -5.6e-17) is `0`.
fn tick(v: f64, span: f64) -> String {
    let a = v.abs();
    if a == 0.0 || a < 1e-9 * span.abs() {
        "0".into()
    } else if (1e-2..1e4).contains(&a) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        let e = a.log10().floor();
        let m = v / 10f64.powf(e);
        if (m.abs() - 1.0).abs() < 1e-9 {
            format!("{}1e{}", if v < 0.0 { "-" } else { "" }, e as i32)
        } else {
            format!("{m:.1}e{}", e as i32)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart(points: Vec<(f64, f64)>) -> Chart {
        Chart::new("t", "x", "y").with(Series::new("s", points))
    }

    #[test]
    fn the_legend_avoids_the_data() {
        // A falling line fills the upper-left and lower-right corners.
        let falling = chart((0..=10).map(|k| (k as f64, 10.0 - k as f64)).collect());
        assert!(matches!(
            legend_corner(&falling),
            SeriesLabelPosition::UpperRight
        ));
        // A rising line leaves the upper-left corner free.
        let rising = chart((0..=10).map(|k| (k as f64, k as f64)).collect());
        assert!(matches!(
            legend_corner(&rising),
            SeriesLabelPosition::UpperLeft
        ));
        // No data: the default corner.
        assert!(matches!(
            legend_corner(&chart(vec![])),
            SeriesLabelPosition::UpperLeft
        ));
    }

    #[test]
    fn ticks_at_round_off_of_zero_read_zero() {
        assert_eq!(tick(-5.6e-17, 0.6), "0");
        assert_eq!(tick(0.25, 0.6), "0.25");
        assert_eq!(tick(1e-6, 0.0), "1e-6");
        assert_eq!(tick(2.5e-3, 0.01), "2.5e-3");
    }
}
