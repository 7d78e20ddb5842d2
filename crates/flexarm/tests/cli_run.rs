//! `flexarm run` and the default job, on the real binary, each in its own temporary folder.

use std::fs;
use std::path::Path;

use assert_cmd::Command;
use tempfile::TempDir;

fn flexarm(dir: &Path) -> Command {
    let mut c = Command::cargo_bin("flexarm").unwrap();
    c.current_dir(dir);
    c
}

/// Names of the entries of `dir`, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Runs `flexarm run ARGS --out out` in a fresh tempdir, expecting exit code 2 with a
/// message containing every one of `needles`, no panic, and nothing created in the tempdir
/// except the given `keep` files.
fn bad_input(args: &[&str], needles: &[&str], keep: &[(&str, &str)]) {
    let dir = TempDir::new().unwrap();
    for (name, text) in keep {
        fs::write(dir.path().join(name), text).unwrap();
    }
    let out = flexarm(dir.path())
        .arg("run")
        .args(args)
        .args(["--out", "out/run"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: stderr {stderr}");
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    for n in needles {
        assert!(stderr.contains(n), "{args:?}: stderr lacks {n:?}: {stderr}");
    }
    let mut expected: Vec<String> = keep.iter().map(|(n, _)| n.to_string()).collect();
    expected.sort();
    assert_eq!(entries(dir.path()), expected, "{args:?} left files behind");
}

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(path).unwrap()).unwrap()
}

const TABLE: &str = "t,tau1,tau2\n# ramp\n0,0,0\n0.1,2,-1\n0.2,0,0\n";

#[test]
fn default_job_writes_both_files() {
    let dir = TempDir::new().unwrap();
    let out = flexarm(dir.path()).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("flexarm-out/default"), "{stdout}");
    let d = dir.path().join("flexarm-out/default");
    assert_eq!(entries(&d), ["plots", "summary.json", "timeseries.csv"]);
    assert_eq!(
        entries(&d.join("plots")),
        ["drives.png", "end_effector.png", "joints.png", "tips.png"]
    );
    assert_eq!(entries(&dir.path().join("flexarm-out")), ["default"]);
    let csv = fs::read_to_string(d.join("timeseries.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2001);
    let s = read_json(&d.join("summary.json"));
    assert_eq!(s["status"], "complete");
    assert_eq!(s["partial"], false);
    assert_eq!(s["model"]["kind"], "tftfel");
    assert_eq!(s["preset"], "thesis");
    assert_eq!(s["payload"]["mass_kg"], 1.0);
    assert_eq!(s["initial"]["flex"], "static");
    assert_eq!(s["initial"]["theta1_deg"], 15.0);
    assert_eq!(s["simulation"]["end_time_s"], 4.0);
    assert_eq!(s["solver"]["method_requested"], "auto");
    // The thesis case: ijc, ramp from 15/15 to 45/45 deg in 1 s; every metric finite.
    assert_eq!(s["controller"]["kind"], "ijc");
    assert_eq!(s["controller"]["reference"]["profile"], "ramp");
    assert_eq!(s["controller"]["reference"]["goal_deg"][0], 45.0);
    let m = &s["metrics"];
    for j in 0..2 {
        for key in [
            "overshoot_percent",
            "settling_time_s",
            "rise_time_s",
            "lag_s",
            "max_tracking_error_rad",
        ] {
            let v = m["joints"][j][key].as_f64();
            assert!(
                v.is_some_and(f64::is_finite),
                "joint {j} {key}: {:?}",
                m["joints"][j][key]
            );
        }
        for key in [
            "peak_motor_torque_nm",
            "peak_voltage_v",
            "time_in_saturation_s",
        ] {
            assert!(
                m["actuators"][j][key].as_f64().is_some_and(f64::is_finite),
                "actuator {j} {key}"
            );
        }
    }
    for key in [
        "max_deviation_m",
        "rms_deviation_m",
        "mean_dynamic_error_m",
        "residual_amplitude_m",
    ] {
        assert!(
            m["end_effector"][key].as_f64().is_some_and(f64::is_finite),
            "end effector {key}"
        );
    }
    println!("default job metrics: {m}");
}

#[test]
fn rigid_version_of_the_default_move_reaches_the_goal_and_settles() {
    let dir = TempDir::new().unwrap();
    let out = flexarm(dir.path())
        .args([
            "run",
            "--model",
            "rr",
            "--controller",
            "ijc",
            "--goal-deg",
            "45",
            "45",
        ])
        .args(["--end-time", "4", "--out", "rr"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = read_json(&dir.path().join("rr/summary.json"));
    let csv = fs::read_to_string(dir.path().join("rr/timeseries.csv")).unwrap();
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    let goal = 45f64.to_radians();
    let size = goal - 15f64.to_radians();
    for j in 0..2 {
        let err = (last[1 + j] - goal).abs();
        assert!(
            err < 0.02 * size,
            "joint {j}: final error {err} rad, 2 % band {}",
            0.02 * size
        );
        let settle = s["metrics"]["joints"][j]["settling_time_s"].as_f64();
        println!("RR joint {j}: final error {err:.2e} rad, settling {settle:?} s");
        assert!(
            settle.is_some_and(|t| t < 4.0),
            "joint {j} does not settle: {settle:?}"
        );
    }
}

#[test]
fn rr_with_torque_table_writes_rows_and_summary() {
    let dir = TempDir::new().unwrap();
    fs::write(dir.path().join("tau.csv"), TABLE).unwrap();
    let out = flexarm(dir.path())
        .args(["run", "--model", "rr", "--torque-table", "tau.csv"])
        .args(["--end-time", "0.2", "--output-dt", "0.01", "--out", "res"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = fs::read_to_string(dir.path().join("res/timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,theta1,theta2,dtheta1,dtheta2,w1_tip,w2_tip,eta1_tip,eta2_tip,ee_x,ee_y,ee_z,ee_dev,tau1,tau2,energy,\
theta1_ref,theta2_ref,dtheta1_ref,dtheta2_ref,v1,v2,motor_torque1,motor_torque2,saturated1,saturated2"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 21); // 0.2 / 0.01 + 1
    assert!(rows.iter().all(|r| r.len() == 26));
    assert_eq!(rows[20][0], 0.2);
    // torques follow the table: tau1 = 2 N m at t = 0.1 s
    assert!((rows[10][13] - 2.0).abs() < 1e-12, "{:?}", rows[10]);
    assert!((rows[5][14] + 0.5).abs() < 1e-12, "{:?}", rows[5]);

    let s = read_json(&dir.path().join("res/summary.json"));
    for key in [
        "flexarm_version",
        "status",
        "partial",
        "failure",
        "preset",
        "model",
        "payload",
        "initial",
        "controller",
        "simulation",
        "solver",
        "stats",
        "energy",
        "energy_drift",
        "columns",
    ] {
        assert!(s.get(key).is_some(), "summary.json lacks {key}");
    }
    for key in [
        "steps",
        "rejected_steps",
        "error_test_failures",
        "nonlinear_failures",
        "newton_iterations",
        "rhs_evals",
        "jacobian_evals",
        "lu_factorizations",
        "wall_time_s",
    ] {
        assert!(s["stats"][key].is_number(), "stats lacks {key}");
    }
    for key in [
        "kind",
        "bending_modes",
        "torsion_modes",
        "mode_family",
        "damping_ratio",
    ] {
        assert!(s["model"].get(key).is_some(), "model lacks {key}");
    }
    assert_eq!(
        s["model"]["coordinates"],
        serde_json::json!(["theta1", "theta2"])
    );
    assert!(s["payload"]["offset_m"].is_array());
    assert_eq!(s["controller"]["kind"], "open-loop");
    assert_eq!(s["solver"]["method"], "rk"); // auto on a rigid arm
    assert_eq!(s["solver"]["rtol"], 1e-6);
    assert_eq!(s["columns"][15]["name"], "energy");
    assert_eq!(s["columns"][15]["unit"], "J");
    assert!(s["energy"]["initial_J"].is_number());
    assert!(s["energy"]["final_J"].is_number());
    assert!(s["energy_drift"].is_null(), "torques: not conservative");
    assert!(s["initial"]["static_residual"].is_number());
}

#[test]
fn conservative_rr_reports_drift_and_replaces_old_output() {
    let dir = TempDir::new().unwrap();
    let run = |extra: &[&str]| {
        flexarm(dir.path())
            .args(["run", "--model", "rr", "--end-time", "0.2", "--out", "o"])
            .args(extra)
            .output()
            .unwrap()
    };
    let first = run(&["--quiet", "--method", "esdirk34"]);
    assert_eq!(first.status.code(), Some(0));
    assert!(first.stdout.is_empty(), "--quiet printed something");
    let second = run(&["--output-dt", "0.1", "--initial", "undeformed"]);
    assert_eq!(second.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&second.stdout).contains("energy drift"));
    assert_eq!(entries(dir.path()), ["o"]);
    let s = read_json(&dir.path().join("o/summary.json"));
    assert_eq!(s["simulation"]["output_dt_s"], 0.1);
    assert!(s["initial"]["static_residual"].is_null());
    let d = &s["energy_drift"];
    assert!(d["initial_J"].is_number() && d["final_J"].is_number());
    assert!(d["max_relative_deviation"].as_f64().unwrap() < 1e-5);
    let csv = fs::read_to_string(dir.path().join("o/timeseries.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 3);
}

#[test]
fn numerical_failure_writes_partial_outputs_and_exits_1() {
    let dir = TempDir::new().unwrap();
    let out = flexarm(dir.path())
        .args(["run", "--model", "ttel", "--max-steps", "3", "--out", "f"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(!stderr.contains("panicked"));
    assert!(stderr.contains("failed at t ="), "{stderr}");
    assert!(stderr.contains("maximum number of steps"), "{stderr}");
    let s = read_json(&dir.path().join("f/summary.json"));
    assert_eq!(s["status"], "failed");
    assert_eq!(s["partial"], true);
    assert!(s["failure"]["time_s"].is_number());
    assert!(s["failure"]["reason"].is_string());
    assert!(dir.path().join("f/timeseries.csv").is_file());
    assert_eq!(entries(dir.path()), ["f"]);
}

#[test]
fn refuses_to_replace_a_folder_that_is_not_an_output() {
    let dir = TempDir::new().unwrap();
    fs::create_dir(dir.path().join("mine")).unwrap();
    fs::write(dir.path().join("mine/notes.txt"), "keep").unwrap();
    let out = flexarm(dir.path())
        .args(["run", "--model", "rr", "--end-time", "0.1", "--out", "mine"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--out = mine"));
    assert_eq!(entries(&dir.path().join("mine")), ["notes.txt"]);
    assert_eq!(entries(dir.path()), ["mine"]);
}

#[test]
fn unknown_model() {
    bad_input(&["--model", "rrr"], &["--model", "rrr"], &[]);
}

#[test]
fn unknown_method() {
    bad_input(
        &["--method", "euler"],
        &["--method = euler", "esdirk34"],
        &[],
    );
}

#[test]
fn negative_end_time() {
    bad_input(&["--end-time", "-1"], &["--end-time = -1", "> 0"], &[]);
}

#[test]
fn output_dt_larger_than_end_time() {
    bad_input(
        &["--end-time", "0.1", "--output-dt", "0.5"],
        &["--output-dt = 0.5", "--end-time"],
        &[],
    );
}

#[test]
fn rtol_out_of_range() {
    bad_input(&["--rtol", "2"], &["--rtol = 2", "< 1"], &[]);
    bad_input(&["--rtol", "0"], &["--rtol = 0"], &[]);
}

#[test]
fn zero_modes() {
    bad_input(
        &["--bending-modes", "0"],
        &["--bending-modes = 0", "1 to 6"],
        &[],
    );
}

#[test]
fn seven_modes() {
    bad_input(
        &["--torsion-modes", "7"],
        &["--torsion-modes = 7", "1 to 6"],
        &[],
    );
}

#[test]
fn negative_payload_mass() {
    bad_input(
        &["--payload-mass", "-1"],
        &["--payload-mass = -1", ">= 0"],
        &[],
    );
}

#[test]
fn nan_joint_angle() {
    bad_input(&["--joints-deg", "nan", "0"], &["--joints-deg", "NaN"], &[]);
}

#[test]
fn unknown_initial() {
    bad_input(&["--initial", "bent"], &["--initial = bent", "static"], &[]);
}

#[test]
fn missing_torque_table() {
    bad_input(
        &["--torque-table", "nope.csv"],
        &["--torque-table = nope.csv", "cannot read"],
        &[],
    );
}

#[test]
fn empty_torque_table() {
    bad_input(
        &["--torque-table", "empty.csv"],
        &["empty.csv", "no rows"],
        &[("empty.csv", "t,tau1,tau2\n")],
    );
}

#[test]
fn unsorted_torque_table() {
    bad_input(
        &["--torque-table", "u.csv"],
        &["u.csv", "line 4", "increase"],
        &[("u.csv", "t,tau1,tau2\n0,0,0\n1,1,1\n0.5,0,0\n")],
    );
}

#[test]
fn torque_table_with_a_bad_line() {
    bad_input(
        &["--torque-table", "b.csv"],
        &["b.csv", "line 3", "`x`"],
        &[("b.csv", "t,tau1,tau2\n0,0,0\n1,x,0\n")],
    );
}

#[test]
fn unwritable_output_folder() {
    let dir = TempDir::new().unwrap();
    let out = flexarm(dir.path())
        .args(["run", "--model", "rr", "--end-time", "0.1"])
        .args(["--out", "/proc/flexarm-x"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"));
    assert!(stderr.contains("/proc/flexarm-x"), "{stderr}");
    assert!(entries(dir.path()).is_empty());
    assert!(!Path::new("/proc/flexarm-x").exists());
}

#[test]
fn unknown_preset() {
    bad_input(&["--preset", "hinds"], &["--preset = hinds", "thesis"], &[]);
}

#[test]
fn unknown_family() {
    bad_input(
        &["--family", "pinned"],
        &["--family = pinned", "clamped-free"],
        &[],
    );
}

#[test]
fn bad_numbers_and_flags_are_usage_errors() {
    bad_input(&["--end-time", "abc"], &["--end-time"], &[]);
    bad_input(&["--no-such-flag"], &["--no-such-flag"], &[]);
    bad_input(&["--atol", "-1"], &["--atol = -1"], &[]);
    bad_input(&["--max-step", "0"], &["--max-step = 0"], &[]);
    bad_input(
        &["--damping-ratio", "-0.1"],
        &["--damping-ratio = -0.1"],
        &[],
    );
}

#[test]
fn modes_subcommand_still_works() {
    let dir = TempDir::new().unwrap();
    let out = flexarm(dir.path())
        .args(["modes", "--model", "ttel", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["model"], "ttel");
    assert!(entries(dir.path()).is_empty());
}
