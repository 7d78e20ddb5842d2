//! The stiffness study in `--quick` mode (factors 1, 10, 100; bdf, esdirk34, rk), run in
//! process: the example's study logic is included with `#[path]`, so the test needs no
//! second cargo invocation and sees the rows themselves.
//!
//! Asserts the thesis's chapter-4 finding: the explicit method's RHS evaluations grow with
//! the highest natural frequency omega_max (rad/s), the best stiff method's do not; and
//! that the CSV, markdown and PNG outputs are written.

#[allow(dead_code)]
#[path = "../examples/stiffness_study.rs"]
mod study;

use flexarm_core::integrate::Method;
use study::{Row, StudyConfig};

fn rhs(rows: &[Row], method: Method, factor: f64) -> (usize, f64) {
    let r = rows
        .iter()
        .find(|r| r.method == method && r.factor == factor)
        .unwrap_or_else(|| panic!("no row for {method} at factor {factor}"));
    assert_eq!(r.status, "complete", "{method} at factor {factor}");
    (r.stats.rhs_evals, r.omega_max)
}

#[test]
fn quick_study_shows_stiffness_and_writes_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = StudyConfig::quick();
    let rows = study::study(&cfg, dir.path()).unwrap();
    assert_eq!(rows.len(), cfg.factors.len() * cfg.methods.len());

    // omega_max grows like sqrt(factor), and the Jacobian's spectral radius matches it.
    let (_, w1) = rhs(&rows, Method::Tsit45, 1.0);
    let (_, w100) = rhs(&rows, Method::Tsit45, 100.0);
    assert!(
        (w100 / w1 - 10.0).abs() < 0.5,
        "omega_max {w1:.0} -> {w100:.0} rad/s: expected a 10x rise for 100x stiffness"
    );
    for r in &rows {
        let rel = (r.lambda_max - r.omega_max).abs() / r.omega_max;
        assert!(
            rel < 0.05,
            "factor {}: |lambda|max {:.0} vs omega_max {:.0}",
            r.factor,
            r.lambda_max,
            r.omega_max
        );
    }

    // The explicit method crawls: at 100x at least 3x its RHS count at 1x.
    let (rk1, _) = rhs(&rows, Method::Tsit45, 1.0);
    let (rk100, _) = rhs(&rows, Method::Tsit45, 100.0);
    assert!(
        rk100 >= 3 * rk1,
        "rk RHS evals {rk1} at 1x (omega_max {w1:.0} rad/s) -> {rk100} at 100x ({w100:.0} rad/s): \
         expected at least 3x"
    );

    // The best stiff method keeps its cost: at no factor more than 3x its count at 1x.
    let stiff = [Method::Bdf, Method::Esdirk34, Method::TrBdf2];
    let growth = |m: Method| {
        let v: Vec<usize> = cfg.factors.iter().map(|&f| rhs(&rows, m, f).0).collect();
        (*v.iter().max().unwrap() as f64 / v[0] as f64, v)
    };
    let (best, (ratio, counts)) = stiff
        .into_iter()
        .filter(|m| cfg.methods.contains(m))
        .map(|m| (m, growth(m)))
        .min_by(|a, b| a.1 .0.total_cmp(&b.1 .0))
        .expect("a stiff method in the quick study");
    assert!(
        ratio <= 3.0,
        "best stiff method {best}: RHS evals {counts:?} over factors {:?} grow {ratio:.2}x (> 3x)",
        cfg.factors
    );
    let (best100, _) = rhs(&rows, best, 100.0);
    assert!(
        best100 * 3 < rk100,
        "at 100x the stiff method {best} ({best100} RHS evals) should beat rk ({rk100}) by 3x"
    );

    // Every method agrees with the reference at the end.
    for r in &rows {
        assert!(
            r.dev_theta < 1e-4,
            "{} at {}x: final joint angles off by {:.1e} rad",
            r.method,
            r.factor,
            r.dev_theta
        );
    }

    for name in [
        "stiffness_study.csv",
        "stiffness_study.md",
        "stiffness_study.png",
    ] {
        let p = dir.path().join(name);
        let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
        assert!(len > 100, "{} has {len} bytes", p.display());
    }
    let csv = std::fs::read_to_string(dir.path().join("stiffness_study.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        rows.len() + 1,
        "CSV: header plus one line per run"
    );
    let png = std::fs::read(dir.path().join("stiffness_study.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG", "PNG signature");
}
