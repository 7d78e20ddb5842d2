//! Measures the weights of `auto`'s counted work (`sim::auto_probe_costs`) on the benchmark
//! set, in units of one right-hand-side evaluation, and prints them ready to paste.
//!
//! * RHS and Jacobian: timed directly on the run's own states (the states of an `rk` run at
//!   its output times, at most `STATES` of them), each pass over the states timed, median
//!   of `K` passes, with the compiled kernel the runs use.
//! * LU setup: `I - h J` formed from the Jacobian at those states and LU-factorised with
//!   nalgebra (diffsol's setup; CVODE's dense setup is counted alike), timed the same way.
//! * Per accepted step, the integrator's own work: each candidate's whole run (the run's
//!   output times, a sink that keeps nothing, as a probe run) timed, median of `K` runs;
//!   what is left of the CPU time after its RHS, Jacobians and LU setups at the weights
//!   fitted above, per accepted step, in RHS units of the case. One constant per method,
//!   fitted by least squares over the cases on relative residuals (every case weighs alike).
//! * The Jacobian weight is fitted as `a + b n` and the LU weight as `l0 + (2n)^3 / c` over
//!   the cases' sizes `n` (least squares on relative residuals).
//!
//! Every time is the thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`), so that the waits of a
//! loaded machine are left out (the load is printed); the weights are ratios of times taken
//! in the same process, a minute apart at most.
//! `cargo run --release -p flexarm-core --features cvode-vendored --example probe_weights
//! [-- --quick] [--repeats K]` (without the feature, `adams` is left out).
use std::hint::black_box;
use std::ops::ControlFlow;

use flexarm_core::benchmark::cases::{cases, Case};
use flexarm_core::integrate::{integrate, integrate_with, Method, OdeSystem, SolverStats};
use flexarm_core::sim::{auto_probe_costs, run_kernel, ArmSystem, AUTO_CANDIDATES};
use nalgebra::DMatrix;

/// At most this many states per case for the direct timings.
const STATES: usize = 400;

/// CPU time (s) of the calling thread: unlike wall time, it does not count the time the
/// thread waits for a core on a loaded machine.
fn cpu_time() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid output location; the clock id is a constant of the platform.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

/// Median of `k` timings (s of thread CPU time) of `f`.
fn median_time(k: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..k)
        .map(|_| {
            let s = cpu_time();
            f();
            cpu_time() - s
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

/// Least squares of `y = p + q x` on relative residuals (`(y - p - q x) / y`); with one
/// distinct `x`, `q = 0`.
fn fit_line(pts: &[(f64, f64)]) -> (f64, f64) {
    let w = |y: f64| 1.0 / (y * y);
    let (mut s, mut sx, mut sxx, mut sy, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &(x, y) in pts {
        let wi = w(y);
        s += wi;
        sx += wi * x;
        sxx += wi * x * x;
        sy += wi * y;
        sxy += wi * x * y;
    }
    let det = s * sxx - sx * sx;
    if det.abs() <= 1e-12 * s * sxx {
        return (sy / s, 0.0);
    }
    ((sxx * sy - sx * sxy) / det, (s * sxy - sx * sy) / det)
}

/// The per-case direct timings (s per call).
struct Unit {
    n: usize,
    rhs: f64,
    jac: f64,
    lu: f64,
}

fn unit_times(c: &Case, k: usize) -> Unit {
    // The weights are those of the compiled derivatives, which a run with many Jacobians
    // compiles (`model::kernel`); the later whole runs of this process share them.
    let kernel = run_kernel(&c.model);
    if let Some(k) = &kernel {
        k.compile_derivatives().expect("the derivatives compile");
    }
    let system = ArmSystem::new(&c.model.dynamics, c.controller.as_ref())
        .with_link1_torsion(c.model.link1_torsion.as_ref())
        .with_kernel(kernel);
    let x0: Vec<f64> = c.init.q.iter().chain(&c.init.qd).copied().collect();
    let t_out = c.options.output_times();
    c.controller.reset();
    let run = integrate(&system, Method::Tsit45, &x0, &t_out, &c.options.solver).unwrap();
    let every = run.states.len().div_ceil(STATES).max(1);
    let states: Vec<(f64, &Vec<f64>)> = run
        .times
        .iter()
        .copied()
        .zip(&run.states)
        .step_by(every)
        .collect();
    let dim = x0.len();
    let mut dx = vec![0.0; dim];
    let mut jac = DMatrix::zeros(dim, dim);
    let per = |t: f64| t / states.len() as f64;
    c.controller.reset();
    let rhs = per(median_time(k, || {
        for &(t, x) in &states {
            system.rhs(t, x, &mut dx);
            black_box(&dx);
        }
    }));
    let jac_t = per(median_time(k, || {
        for &(t, x) in &states {
            system.jacobian(t, x, &mut jac);
            black_box(&jac);
        }
    }));
    let jacs: Vec<DMatrix<f64>> = states
        .iter()
        .map(|&(t, x)| {
            let mut j = DMatrix::zeros(dim, dim);
            system.jacobian(t, x, &mut j);
            j
        })
        .collect();
    c.controller.reset();
    let lu = median_time(k, || {
        for j in &jacs {
            let m = DMatrix::identity(dim, dim) - j * 1e-4;
            black_box(m.lu());
        }
    }) / jacs.len() as f64;
    Unit {
        n: c.model.dof(),
        rhs,
        jac: jac_t,
        lu,
    }
}

/// One candidate's whole run on a case: median CPU time (s) and its counts.
fn run_time(c: &Case, m: Method, k: usize) -> Option<(f64, SolverStats)> {
    let system = ArmSystem::new(&c.model.dynamics, c.controller.as_ref())
        .with_link1_torsion(c.model.link1_torsion.as_ref())
        .with_kernel(run_kernel(&c.model));
    let x0: Vec<f64> = c.init.q.iter().chain(&c.init.qd).copied().collect();
    let t_out = c.options.output_times();
    let mut stats = None;
    let mut walls = Vec::new();
    for i in 0..k {
        c.controller.reset();
        let start = cpu_time();
        let r = integrate_with(&system, m, &x0, &t_out, &c.options.solver, |_, x| {
            black_box(x);
            ControlFlow::Continue(())
        })
        .ok()?;
        walls.push(cpu_time() - start);
        if !r.status.is_complete() {
            return None;
        }
        stats = Some(r.stats);
        // long runs: three are enough for a median
        if i == 2 && walls[0] > 0.5 {
            break;
        }
    }
    walls.sort_by(f64::total_cmp);
    Some((walls[walls.len() / 2], stats?))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let quick = args.iter().any(|a| a == "--quick");
    let k = args
        .iter()
        .position(|a| a == "--repeats")
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(5_usize)
        .max(1);
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!("load average at the start: {}", load.trim());
    let mut units = Vec::new();
    let mut runs: Vec<(usize, Method, f64, SolverStats)> = Vec::new();
    let set = cases(quick);
    for (i, c) in set.iter().enumerate() {
        let u = unit_times(c, k);
        println!(
            "{}: n {}, RHS {:.3} us, Jacobian {:.2} us ({:.2} RHS), LU setup {:.3} us ({:.3} RHS)",
            c.name,
            u.n,
            1e6 * u.rhs,
            1e6 * u.jac,
            u.jac / u.rhs,
            1e6 * u.lu,
            u.lu / u.rhs
        );
        for &m in &AUTO_CANDIDATES {
            match run_time(c, m, k) {
                Some((wall, s)) => {
                    println!(
                        "    {:9} {:9.2} ms = {:9.0} RHS; {}",
                        m.name(),
                        1e3 * wall,
                        wall / u.rhs,
                        s.counts_line()
                    );
                    runs.push((i, m, wall, s));
                }
                None => println!("    {:9} failed", m.name()),
            }
        }
        units.push(u);
    }
    let (ja, jb) = fit_line(
        &units
            .iter()
            .map(|u| (u.n as f64, u.jac / u.rhs))
            .collect::<Vec<_>>(),
    );
    let cube = |n: usize| (2.0 * n as f64).powi(3);
    let (l0, l3) = fit_line(
        &units
            .iter()
            .map(|u| (cube(u.n), u.lu / u.rhs))
            .collect::<Vec<_>>(),
    );
    let jac_w = |n: usize| ja + jb * n as f64;
    let lu_w = |n: usize| l0 + l3 * cube(n);
    // per method: least squares of the work left per step, on relative residuals
    let mut steps = Vec::new();
    for &m in &AUTO_CANDIDATES {
        let (mut num, mut den) = (0.0, 0.0);
        let mut per_case = Vec::new();
        for (i, _, wall, s) in runs.iter().filter(|r| r.1 == m) {
            let u = &units[*i];
            let total = wall / u.rhs;
            let model = s.rhs_evals as f64
                + jac_w(u.n) * s.jacobian_evals as f64
                + lu_w(u.n) * s.lu_factorizations as f64;
            let st = s.steps as f64;
            num += (total - model) * st / (total * total);
            den += st * st / (total * total);
            per_case.push((total - model) / st);
        }
        let w = if den > 0.0 { num / den } else { f64::NAN };
        per_case.sort_by(f64::total_cmp);
        println!(
            "{}: own work per step {w:.3} RHS (per case {:.3} to {:.3}, median {:.3})",
            m.name(),
            per_case.first().copied().unwrap_or(f64::NAN),
            per_case.last().copied().unwrap_or(f64::NAN),
            per_case
                .get(per_case.len() / 2)
                .copied()
                .unwrap_or(f64::NAN)
        );
        steps.push((m, w));
    }
    let step = |m: Method| steps.iter().find(|s| s.0 == m).map_or(f64::NAN, |s| s.1);
    // how well the fitted weights predict each run's wall time, and the current weights'
    let mut worst = (0.0_f64, 0.0_f64);
    for (i, m, wall, s) in &runs {
        let u = &units[*i];
        let fitted = s.rhs_evals as f64
            + jac_w(u.n) * s.jacobian_evals as f64
            + lu_w(u.n) * s.lu_factorizations as f64
            + step(*m) * s.steps as f64;
        let current = auto_probe_costs(u.n).work(*m, s);
        let total = wall / u.rhs;
        worst.0 = worst.0.max((fitted / total).ln().abs());
        worst.1 = worst.1.max((current / total).ln().abs());
    }
    println!(
        "counted work over measured wall time (RHS units): within {:.2} x with the fitted \
         weights, {:.2} x with the current ones",
        worst.0.exp(),
        worst.1.exp()
    );
    println!("\nfitted weights, ready to paste into `auto_probe_costs` (m = 2n):");
    println!("        jacobian: {ja:.2} + {jb:.3} * n as f64,");
    if l3 > 0.0 {
        println!("        lu: {l0:.3} + m * m * m / {:.0}.0,", 1.0 / l3);
    } else {
        println!("        lu: {l0:.3}, // (no growth with n measured: {l3:.3e} per (2n)^3)");
    }
    println!("        step_bdf: {:.2},", step(Method::Bdf));
    println!("        step_sdirk: {:.2},", step(Method::Esdirk34));
    println!("        step_explicit: {:.2},", step(Method::Tsit45));
    match AUTO_CANDIDATES.iter().find(|m| m.is_cvode()) {
        Some(&m) => println!("        step_adams: {:.2},", step(m)),
        None => println!("        // step_adams: not measured (a build without CVODE)"),
    }
}
