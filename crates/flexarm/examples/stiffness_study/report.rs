//! Reports of the stiffness study: CSV, markdown table and the PNG plot of its rows.

use std::path::Path;

use super::plot::{self, Chart, Scale, Series};
use super::{Row, StudyConfig, RTOL};

/// The table's columns of one row: (CSV header with unit, cell text).
fn cells(r: &Row) -> Vec<(&'static str, String)> {
    let s = &r.stats;
    vec![
        ("damping_ratio", r.damping.to_string()),
        ("factor", r.factor.to_string()),
        ("omega_max_rad_s", format!("{:.1}", r.omega_max)),
        ("lambda_max_1_s", format!("{:.1}", r.lambda_max)),
        ("method", r.method.to_string()),
        ("rtol", format!("{RTOL:.0e}")),
        ("atol", format!("{:.0e}", r.atol)),
        ("steps", s.steps.to_string()),
        ("rejected", s.rejected_steps.to_string()),
        ("rhs_evals", s.rhs_evals.to_string()),
        ("jacobian_evals", s.jacobian_evals.to_string()),
        ("lu_factorizations", s.lu_factorizations.to_string()),
        ("wall_time_ms", format!("{:.2}", s.wall_time_s * 1e3)),
        ("theta1_final_deg", format!("{:.5}", r.theta_deg[0])),
        ("theta2_final_deg", format!("{:.5}", r.theta_deg[1])),
        ("dev_theta_rad", format!("{:.1e}", r.dev_theta)),
        ("dev_state_max", format!("{:.1e}", r.dev_state)),
        ("status", r.status.replace([',', '|'], ";")),
    ]
}

/// The table: a header line, (markdown only) a rule, then one line per row; cells
/// separated by `sep` ("," for CSV, " | " for markdown).
fn table(rows: &[Row], sep: &str, md: bool) -> String {
    let (open, close) = if md { ("| ", " |") } else { ("", "") };
    let line = |v: Vec<String>| format!("{open}{}{close}\n", v.join(sep));
    let mut s = match rows.first() {
        Some(r) => line(cells(r).into_iter().map(|c| c.0.to_string()).collect()),
        None => return String::new(),
    };
    if md {
        s += &format!("|{}\n", "---|".repeat(cells(&rows[0]).len()));
    }
    for r in rows {
        s += &line(cells(r).into_iter().map(|c| c.1).collect());
    }
    s
}

/// CSV text, header first, one line per row.
pub fn csv(rows: &[Row]) -> String {
    table(rows, ",", false)
}

/// Markdown report: what was run, then the table (same columns as the CSV).
pub fn markdown(rows: &[Row], cfg: &StudyConfig) -> String {
    format!(
        "# Stiffness study\n\nRun: {}. Both links' EI and GJ scaled by `factor` (mass \
         unchanged). omega_max: highest locked-joint natural frequency; lambda_max: largest \
         |eigenvalue| of the state Jacobian, both at the initial state. dev_theta: max |final \
         joint angle - reference| (rad); dev_state_max: the same over the whole state (SI); \
         reference `rk` at rtol 1e-10, atol 1e-12.\n\n{}",
        cfg.describe(),
        table(rows, " | ", true)
    )
}

/// The plot: per damping ratio, steps and RHS evaluations, and wall time, against
/// omega_max (log-log, atol = `cfg.atols[0]`).
pub fn draw(rows: &[Row], cfg: &StudyConfig, path: &Path) -> Result<(), plot::PlotError> {
    let atol = cfg.atols[0];
    let x_label = "highest locked natural frequency omega_max (rad/s)";
    let mut charts = Vec::new();
    for &zeta in &cfg.dampings {
        let tag = format!("damping ratio {zeta}, rtol {RTOL:.0e}, atol {atol:.0e}");
        let log_log = |c: Chart| c.x_scale(Scale::Log).y_scale(Scale::Log);
        let mut work = log_log(Chart::new(
            format!("Work ({tag})"),
            x_label,
            "count (steps: solid, RHS evals: dashed)",
        ));
        let mut wall = log_log(Chart::new(
            format!("Wall time ({tag})"),
            x_label,
            "wall time (ms)",
        ));
        for (i, &m) in cfg.methods.iter().enumerate() {
            let sel: Vec<&Row> = rows
                .iter()
                .filter(|r| r.damping == zeta && r.atol == atol && r.method == m)
                .collect();
            let pts = |f: &dyn Fn(&Row) -> f64| sel.iter().map(|r| (r.omega_max, f(r))).collect();
            work = work
                .with(Series::new(format!("{m} steps"), pts(&|r| r.stats.steps as f64)).color(i))
                .with(
                    Series::new(format!("{m} RHS evals"), pts(&|r| r.stats.rhs_evals as f64))
                        .color(i)
                        .dashed(true),
                );
            wall = wall.with(Series::new(m.name(), pts(&|r| r.stats.wall_time_s * 1e3)).color(i));
        }
        charts.extend([work, wall]);
    }
    let height = 760 * cfg.dampings.len() as u32 + 60;
    let what = ["open-loop move", "passive release"][cfg.passive as usize];
    let title = format!(
        "TFTFEL stiffness study ({what}, {} s): EI and GJ of both links scaled",
        cfg.end_time
    );
    plot::line_charts(path, (1800, height), &title, &charts, 2)
}
