//! Regenerates the benchmark table of `docs/integrators.md` (between the
//! `integrator-table` markers): every case of `flexarm_core::benchmark::cases` with every
//! method and with `auto`, against a tight reference run of the same case.
//! `cargo run --release -p flexarm-core --example integrator_table [-- --quick] [--print]`
//! (`--print` and `--quick` write the table to stdout only; `--quick` runs the quick subset).
use std::fmt::Write as _;

use flexarm_core::benchmark::cases::{cases, Case};
use flexarm_core::integrate::{Method, SolverOptions};
use flexarm_core::sim::{run_kernel, simulate, MethodChoice, SimOptions, SimResult};

const BEGIN: &str = "<!-- integrator-table:begin -->";
const END: &str = "<!-- integrator-table:end -->";
const REPEATS: usize = 3;

fn run(c: &Case, method: MethodChoice, solver: Option<SolverOptions>) -> SimResult {
    let opts = SimOptions {
        method,
        solver: solver.unwrap_or_else(|| c.options.solver.clone()),
        ..c.options.clone()
    };
    simulate(&c.model, c.controller.as_ref(), &c.init, &opts).expect("valid options")
}

/// The tight reference: `rk` (Tsitouras 5(4)) at rtol 1e-13, atol 1e-15, or ESDIRK34 at
/// rtol 1e-10 where the explicit method would need more than 5 million steps.
fn reference(c: &Case) -> (SimResult, &'static str) {
    let tight = |rtol: f64, atol: f64| SolverOptions {
        max_steps: 5_000_000,
        ..SolverOptions::with_tolerances(rtol, atol)
    };
    let r = run(
        c,
        MethodChoice::Fixed(Method::Tsit45),
        Some(tight(1e-13, 1e-15)),
    );
    if r.status.is_complete() {
        return (r, "rk 1e-13");
    }
    let r = run(
        c,
        MethodChoice::Fixed(Method::Esdirk34),
        Some(tight(1e-10, 1e-12)),
    );
    (r, "esdirk34 1e-10")
}

/// Largest joint-angle difference (rad) and largest tip-deflection difference relative to the
/// reference's largest tip deflection, over the common samples.
fn errors(r: &SimResult, reference: &SimResult) -> (f64, f64) {
    let w_scale = reference.samples.iter().fold(0.0_f64, |a, s| {
        a.max(s.w_tip[0].abs()).max(s.w_tip[1].abs())
    });
    r.samples
        .iter()
        .zip(&reference.samples)
        .fold((0.0_f64, 0.0_f64), |(e, w), (s, t)| {
            (
                e.max((s.theta[0] - t.theta[0]).abs())
                    .max((s.theta[1] - t.theta[1]).abs()),
                w.max((s.w_tip[0] - t.w_tip[0]).abs() / w_scale)
                    .max((s.w_tip[1] - t.w_tip[1]).abs() / w_scale),
            )
        })
}

/// A run meets the tolerance when it completed and its joint angles are within
/// `ACCURACY_FACTOR * rtol` rad of the reference.
const ACCURACY_FACTOR: f64 = 100.0;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let quick = args.iter().any(|a| a == "--quick");
    let print_only = args.iter().any(|a| a == "--print");
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let mut table = String::new();
    writeln!(
        table,
        "| case (rtol, atol; reference) | method | wall time (ms) | steps | RHS | Jacobians | LUs | joint error (rad) | tip error (% of max) |\n|---|---|---|---|---|---|---|---|---|"
    )
    .unwrap();
    let mut summary = String::new();
    for c in cases(quick) {
        // Every run times the compiled kernel, derivatives included, as in a long run or a
        // study (a single run compiles them only after the Jacobians that pay for them).
        if let Some(k) = run_kernel(&c.model) {
            k.compile_derivatives().expect("the derivatives compile");
        }
        let (reference, ref_name) = reference(&c);
        let mut rows = Vec::new();
        let choices: Vec<MethodChoice> = Method::ALL
            .iter()
            .map(|&m| MethodChoice::Fixed(m))
            .chain([MethodChoice::Auto])
            .collect();
        for choice in choices {
            let mut walls = Vec::new();
            let mut last = None;
            for _ in 0..REPEATS {
                let r = run(&c, choice, None);
                walls.push(r.stats.wall_time_s);
                let slow = r.stats.wall_time_s > 2.0;
                last = Some(r);
                if slow {
                    break;
                }
            }
            walls.sort_by(f64::total_cmp);
            let r = last.unwrap();
            let label = match choice {
                MethodChoice::Auto => format!("auto -> {}", r.method),
                MethodChoice::Fixed(m) => m.to_string(),
            };
            let (e_theta, e_tip) = errors(&r, &reference);
            let ok = r.status.is_complete() && e_theta <= ACCURACY_FACTOR * c.options.solver.rtol;
            eprintln!(
                "{} {label}: {:.1} ms {} err {e_theta:.1e} rad {:.2e} %",
                c.name,
                walls[walls.len() / 2] * 1e3,
                r.stats.counts_line(),
                e_tip * 100.0
            );
            rows.push((label, walls[walls.len() / 2] * 1e3, r, e_theta, e_tip, ok));
        }
        let best = rows
            .iter()
            .filter(|(l, .., ok)| !l.starts_with("auto") && *ok)
            .map(|(_, w, ..)| *w)
            .fold(f64::INFINITY, f64::min);
        for (label, wall, r, e_theta, e_tip, ok) in &rows {
            let s = &r.stats;
            let is_auto = label.starts_with("auto");
            let wall_txt = if !r.status.is_complete() {
                "failed".to_string()
            } else if is_auto {
                // the chosen method's own run, without the probe
                let own = rows
                    .iter()
                    .find(|(l, ..)| *l == r.method.to_string())
                    .map_or(f64::NAN, |(_, w, ..)| *w);
                writeln!(
                    summary,
                    "| {} | {} | {:.2} | {:.2} | {:.1} |",
                    c.name,
                    r.method,
                    own / best,
                    wall / best,
                    wall - own
                )
                .unwrap();
                format!("{wall:.1} ({:.2} x fastest)", wall / best)
            } else if *wall == best {
                format!("**{wall:.1}**")
            } else if !ok {
                format!("{wall:.1} (inaccurate)")
            } else {
                format!("{wall:.1}")
            };
            let err_txt = if r.status.is_complete() {
                format!("{e_theta:.1e} | {:.1e}", e_tip * 100.0)
            } else {
                "- | -".to_string()
            };
            writeln!(
                table,
                "| {} ({:.0e}, {:.0e}; {ref_name}) | {label} | {wall_txt} | {} | {} | {} | {} | {err_txt} |",
                c.name,
                c.options.solver.rtol,
                c.options.solver.atol,
                s.steps,
                s.rhs_evals,
                s.jacobian_evals,
                s.lu_factorizations
            )
            .unwrap();
        }
    }
    let table =
        format!(
        "{table}\n`auto`'s pick per case: the wall time of the chosen method's own run and of the \
         whole `auto` run (probe included) relative to the fastest method that meets the \
         tolerance (joint angles within {ACCURACY_FACTOR} x rtol rad of the reference), and the \
         difference of the two (about the probe's cost; wall times are noisy under load):\n\n\
         | case | auto -> | pick x fastest | auto x fastest | auto - pick (ms) |\n|---|---|---|---|---|\n{summary}\n\
         Generated with load average {} (1, 5, 15 min) at the start.\n",
        load.split_whitespace().take(3).collect::<Vec<_>>().join(", ")
    );
    print!("{table}");
    if print_only || quick {
        return;
    }
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/integrators.md");
    let doc = std::fs::read_to_string(path).expect("docs/integrators.md");
    let (Some(a), Some(b)) = (doc.find(BEGIN), doc.find(END)) else {
        panic!("docs/integrators.md has no {BEGIN} ... {END} markers");
    };
    let new = format!("{}{BEGIN}\n{table}{}", &doc[..a], &doc[b..]);
    let tmp = format!("{path}.tmp");
    std::fs::write(&tmp, new).expect("write");
    std::fs::rename(&tmp, path).expect("rename");
    eprintln!("table written to docs/integrators.md");
}
