//! Messages on the real binary: every refused value is named with its key, its value and
//! what is allowed; non-physical results never pass silently.

use std::fs;
use std::path::Path;

use assert_cmd::Command;
use tempfile::TempDir;

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Runs `flexarm ARGS` in a fresh folder; returns the exit code, stderr, stdout and the
/// folder's entries afterwards.
fn run(args: &[&str]) -> (Option<i32>, String, String, Vec<String>) {
    let dir = TempDir::new().unwrap();
    let out = Command::cargo_bin("flexarm")
        .unwrap()
        .current_dir(dir.path())
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    (
        out.status.code(),
        stderr,
        String::from_utf8_lossy(&out.stdout).into_owned(),
        entries(dir.path()),
    )
}

/// `flexarm run --set SET --out o`: exit 2, nothing written, every needle in stderr.
fn refused(set: &str, needles: &[&str]) {
    let (code, stderr, _, left) = run(&["run", "--set", set, "--out", "o"]);
    assert_eq!(code, Some(2), "{set:?}: {stderr}");
    for n in needles {
        assert!(stderr.contains(n), "{set:?}: stderr lacks {n:?}: {stderr}");
    }
    assert!(left.is_empty(), "{set:?} left {left:?}");
    assert!(stderr.len() < 800, "{set:?}: message too long: {stderr}");
}

#[test]
fn a_value_of_several_lines_is_refused() {
    refused(
        "payload.mass=3\nmodel.kind=\"rr\"",
        &["payload.mass", "several lines"],
    );
    refused(
        "payload.mass=3\r\nmodel.kind=\"rr\"",
        &["payload.mass", "several lines"],
    );
    refused(
        "payload.mass=3 model.kind=2",
        &["payload.mass", "not a TOML value"],
    );
}

#[test]
fn out_of_range_numbers_say_so() {
    refused(
        "payload.mass=1e400",
        &["payload.mass = 1e400", "out of range", "finite"],
    );
    refused(
        "model.bending_modes=99999999999999999999",
        &[
            "model.bending_modes = 99999999999999999999",
            "out of range",
            "integers",
        ],
    );
    let dir = TempDir::new().unwrap();
    fs::write(dir.path().join("s.toml"), "[payload]\nmass = 1e400\n").unwrap();
    let out = Command::cargo_bin("flexarm")
        .unwrap()
        .current_dir(dir.path())
        .args(["run", "s.toml", "--out", "o"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr.contains("s.toml") && stderr.contains("overflowed"),
        "{stderr}"
    );
}

#[test]
fn wrong_array_lengths_give_the_documented_form() {
    refused(
        "trajectory.goal_deg=[30,60,90]",
        &[
            "--set",
            "trajectory.goal_deg = [30, 60, 90]",
            "must be 2 numbers (deg)",
        ],
    );
    refused(
        "payload.offset=[0,1]",
        &["payload.offset", "must be 3 numbers (m)"],
    );
    refused(
        "payload.inertia=[[1,0,0],[0,1,0],[0,0]]",
        &["payload.inertia", "3 rows of 3 numbers"],
    );
    refused("control.kp=5", &["control.kp = 5", "must be 2 numbers"]);
}

#[test]
fn very_small_values_use_exponent_notation() {
    refused(
        "payload.mass=-1e-300",
        &["payload.mass = -1e-300", "must be >= 0 (kg)"],
    );
    refused(
        "simulation.rtol=1e-300",
        &["simulation.rtol = 1e-300", "must be >="],
    );
}

#[test]
fn mode_shape_failures_name_the_key_and_value() {
    refused(
        "link2.density=1e-300",
        &["link2.density = 1e-300", "preset has 2800"],
    );
    refused(
        "link2.length=1e-300",
        &["link2.length = 1e-300", "mode shapes"],
    );
}

#[test]
fn a_law_that_does_not_apply_to_the_model_says_so() {
    let (code, stderr, _, left) = run(&[
        "run",
        "--set",
        "model.kind=rr",
        "--set",
        "control.kind=ffc",
        "--out",
        "o",
    ]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("control.kind = \"ffc\"")
            && stderr.contains("does not apply to model.kind = \"rr\"")
            && !stderr.contains("needs 0 numbers"),
        "{stderr}"
    );
    assert!(left.is_empty());
}

#[test]
fn a_non_ascii_bare_word_is_a_string() {
    refused(
        "model.kind=tftfél",
        &[
            "model.kind = \"tftfél\"",
            "allowed are rr, tt, ttel, ttfel, tftfel",
        ],
    );
}

#[test]
fn study_jobs_are_bounded_like_sweep_jobs() {
    for n in ["0", "3000"] {
        let (code, stderr, _, left) = run(&["study", "thesis", "--quick", "--jobs", n]);
        assert_eq!(code, Some(2), "{stderr}");
        assert!(
            stderr.contains(&format!("--jobs {n}")) && stderr.contains("1 to 1024"),
            "{stderr}"
        );
        assert!(left.is_empty());
    }
}

#[test]
fn an_unconverged_or_too_soft_static_state_is_refused_with_the_key() {
    let (code, stderr, _, left) = run(&[
        "run",
        "--set",
        "link1.youngs_modulus=1",
        "--set",
        "link2.youngs_modulus=1",
        "--out",
        "o",
    ]);
    assert_eq!(code, Some(2), "{stderr}");
    for n in [
        "youngs_modulus = 1",
        "residual",
        "small-deflection bound of 10 %",
        "not converged",
    ] {
        assert!(stderr.contains(n), "lacks {n:?}: {stderr}");
    }
    assert!(left.is_empty());
}

#[test]
fn a_run_that_leaves_the_small_deflection_range_fails_partial() {
    let (code, stderr, _, left) = run(&[
        "run",
        "--quiet",
        "--set",
        "initial.flex=undeformed",
        "--set",
        "control.kind=none",
        "--set",
        "link2.youngs_modulus=1e7",
        "--set",
        "simulation.end_time=0.5",
        "--set",
        "outputs.plots=false",
        "--out",
        "o",
    ]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains("tip deflection of link 2")
            && stderr.contains("not physical")
            && stderr.contains("likely key: link2.youngs_modulus = 10000000"),
        "{stderr}"
    );
    assert_eq!(left, vec!["o"]);
}

#[test]
fn an_integration_failure_names_the_likely_key() {
    let (code, stderr, _, _) = run(&[
        "run",
        "--quiet",
        "--set",
        "control.sample_rate=1e9",
        "--set",
        "simulation.end_time=0.1",
        "--set",
        "outputs.plots=false",
        "--out",
        "o",
    ]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains("likely key: control.sample_rate = 1000000000 Hz"),
        "{stderr}"
    );
}

#[test]
fn an_enormous_damping_ratio_is_named_when_the_integration_fails() {
    let (code, stderr, _, _) = run(&[
        "run",
        "--quiet",
        "--set",
        "model.damping_ratio=1e12",
        "--set",
        "simulation.method=rk",
        "--set",
        "simulation.max_steps=2000",
        "--set",
        "simulation.end_time=0.1",
        "--set",
        "outputs.plots=false",
        "--out",
        "o",
    ]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains("likely key: model.damping_ratio = 1000000000000"),
        "{stderr}"
    );
}

#[test]
fn modes_says_when_the_pose_is_unstable() {
    let soft = [
        "modes",
        "--set",
        "trajectory.start_deg=[90,0]",
        "--set",
        "link1.youngs_modulus=1e7",
        "--set",
        "link2.youngs_modulus=1e7",
    ];
    let (code, _, text, _) = run(&soft);
    assert_eq!(code, Some(0));
    assert!(text.contains("UNSTABLE: the pose is unstable"), "{text}");
    let mut json = soft.to_vec();
    json.push("--json");
    let (_, _, j, _) = run(&json);
    let v: serde_json::Value = serde_json::from_str(&j).unwrap();
    let locked = &v["arm_locked"];
    assert_eq!(locked["stable"], false);
    assert_eq!(locked["unstable_modes"], 1);
    assert!(locked["omega_rad_s"][0].as_f64().unwrap() < 0.0);
    // The default pose is stable and says nothing.
    let (_, _, j, _) = run(&["modes", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&j).unwrap();
    assert_eq!(v["arm_locked"]["stable"], true);
    assert!(v["arm_locked"]["warning"].is_null());
}

/// Every kind of refused value keeps naming its key, the value and what is allowed.
#[test]
fn messages_name_key_value_and_what_is_allowed() {
    let allowed = ["allowed", "must", "expected"];
    for (set, key, value) in [
        ("payload.mass=-1", "payload.mass", "-1"),
        ("payload.mass=\"heavy\"", "payload.mass", "heavy"),
        ("link1.length=0", "link1.length", "0"),
        ("model.kind=xyz", "model.kind", "xyz"),
        ("model.bending_modes=9", "model.bending_modes", "9"),
        ("model.damping_ratio=-0.1", "model.damping_ratio", "-0.1"),
        ("simulation.method=euler", "simulation.method", "euler"),
        ("simulation.output_dt=10", "simulation.output_dt", "10"),
        ("control.pole=-5", "control.pole", "-5"),
        ("control.kind=pid", "control.kind", "pid"),
        ("trajectory.goal_deg=[1]", "trajectory.goal_deg", "[1]"),
        ("trajectory.duration=0", "trajectory.duration", "0"),
        ("initial.flex=bent", "initial.flex", "bent"),
        ("motor1.gear_ratio=0", "motor1.gear_ratio", "0"),
        ("payload.mass=1e400", "payload.mass", "1e400"),
        ("link2.density=1e-300", "link2.density", "1e-300"),
        ("link2.youngs_modulus=1", "link2.youngs_modulus", "1"),
        ("outputs.format=xls", "outputs.format", "xls"),
    ] {
        let (code, stderr, _, left) = run(&["run", "--set", set, "--out", "o"]);
        assert_eq!(code, Some(2), "{set}: {stderr}");
        assert!(stderr.contains(key), "{set}: no key: {stderr}");
        assert!(stderr.contains(value), "{set}: no value: {stderr}");
        assert!(
            allowed.iter().any(|a| stderr.contains(a)),
            "{set}: does not say what is allowed: {stderr}"
        );
        assert!(left.is_empty(), "{set}: left {left:?}");
    }
}
