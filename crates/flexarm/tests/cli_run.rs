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
    assert_eq!(
        entries(&d),
        [
            "plots",
            "scenario.toml",
            "summary.json",
            "timeseries.csv",
            "view.html"
        ]
    );
    assert_eq!(
        entries(&d.join("plots")),
        [
            "arm.gif",
            "drives.png",
            "end_effector.png",
            "joints.png",
            "tips.png"
        ]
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
            "--set",
            "model.kind=rr",
            "--set",
            "control.kind=ijc",
            "--set",
            "trajectory.goal_deg=[45, 45]",
        ])
        .args(["--set", "simulation.end_time=4", "--out", "rr"])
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
        .args([
            "run",
            "--set",
            "model.kind=rr",
            "--set",
            "control.kind=open-loop",
        ])
        .args(["--set", "control.torque_table=\"tau.csv\""])
        .args([
            "--set",
            "simulation.end_time=0.2",
            "--set",
            "simulation.output_dt=0.01",
        ])
        .args(["--out", "res"])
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
            .args([
                "run",
                "--set",
                "model.kind=rr",
                "--set",
                "simulation.end_time=0.2",
            ])
            .args([
                "--set",
                "control.kind=none",
                "--set",
                "trajectory.goal_deg=[15, 15]",
            ])
            .args(["--out", "o"])
            .args(extra)
            .output()
            .unwrap()
    };
    let first = run(&["--quiet", "--set", "simulation.method=esdirk34"]);
    assert_eq!(first.status.code(), Some(0));
    assert!(first.stdout.is_empty(), "--quiet printed something");
    let second = run(&[
        "--set",
        "simulation.output_dt=0.1",
        "--set",
        "initial.flex=undeformed",
    ]);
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
        .args([
            "run",
            "--set",
            "model.kind=ttel",
            "--set",
            "simulation.max_steps=3",
        ])
        .args(["--out", "f"])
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
        .args([
            "run",
            "--set",
            "model.kind=rr",
            "--set",
            "simulation.end_time=0.1",
        ])
        .args(["--out", "mine"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--out = mine"));
    assert_eq!(entries(&dir.path().join("mine")), ["notes.txt"]);
    assert_eq!(entries(dir.path()), ["mine"]);
}

#[test]
fn modes_subcommand_still_works() {
    let dir = TempDir::new().unwrap();
    let out = flexarm(dir.path())
        .args(["modes", "--set", "model.kind=ttel", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["model"], "ttel");
    assert!(entries(dir.path()).is_empty());
}

#[test]
fn modes_with_a_preset_reports_the_checked_keys() {
    let dir = TempDir::new().unwrap();
    let out = flexarm(dir.path())
        .args(["modes", "--preset", "thesis-original", "--json"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let links = v["links"].as_array().unwrap();
    assert_eq!(links.len(), 2);
    assert_eq!(
        links[0]["length"], 1.0,
        "thesis-original has the 1 m link 1"
    );
    for l in links {
        for key in ["rhoA", "EI", "GJ", "rhoIp"] {
            assert!(l[key].as_f64().is_some_and(|x| x > 0.0), "{key}");
        }
        for key in ["mass", "bending_inertia", "torsion_inertia"] {
            assert!(l["tip_body"][key].as_f64().is_some(), "tip_body.{key}");
        }
        for field in ["bending", "torsion"] {
            assert!(!l[field]["eigenvalues"].as_array().unwrap().is_empty());
            assert!(!l[field]["omega_rad_s"].as_array().unwrap().is_empty());
        }
    }
    assert!(!v["arm_locked"]["omega_rad_s"]
        .as_array()
        .unwrap()
        .is_empty());
    let bad = flexarm(dir.path())
        .args(["modes", "--preset", "bogus"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn svg_plots_are_written_when_asked() {
    let dir = TempDir::new().unwrap();
    let out = flexarm(dir.path())
        .args([
            "run",
            "--set",
            "outputs.svg=true",
            "--set",
            "simulation.end_time=0.3",
            "--out",
            "s",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let plots = dir.path().join("s/plots");
    for name in ["joints", "tips", "end_effector", "drives"] {
        let svg = fs::read_to_string(plots.join(format!("{name}.svg"))).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("time t (s)"),
            "{name}.svg"
        );
        assert!(plots.join(format!("{name}.png")).exists());
    }
    let s = read_json(&dir.path().join("s/summary.json"));
    assert!(s["files"]
        .as_array()
        .unwrap()
        .iter()
        .any(|f| f == "plots/joints.svg"));
}

/// The differential-equations methods run the default job by name, and the summary names them;
/// the state after 0.1 s agrees with esdirk34's to well inside the tolerances' reach.
#[test]
fn default_job_runs_with_vern9_and_radau5() {
    let dir = TempDir::new().unwrap();
    let last_row = |method: &str| {
        let out = flexarm(dir.path())
            .args(["run", "--quiet", "--out", method])
            .args(["--set", "simulation.end_time=0.1"])
            .args(["--set", &format!("simulation.method={method}")])
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(0),
            "{method}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let d = dir.path().join(method);
        let s = read_json(&d.join("summary.json"));
        assert_eq!(s["solver"]["method"], method);
        let csv = fs::read_to_string(d.join("timeseries.csv")).unwrap();
        let last = csv
            .lines()
            .rfind(|l| !l.starts_with('#'))
            .unwrap()
            .to_string();
        last.split(',')
            .map(|v| v.parse::<f64>().unwrap_or(f64::NAN))
            .collect::<Vec<f64>>()
    };
    let reference = last_row("esdirk34");
    for method in ["vern9", "radau5"] {
        let row = last_row(method);
        assert_eq!(row.len(), reference.len());
        // t, theta1, theta2 (rad): the joints agree to 1e-5 rad at rtol 1e-6
        for k in 0..3 {
            let d = (row[k] - reference[k]).abs();
            assert!(d < 1e-5, "{method}: column {k} differs by {d:e}");
        }
    }
}
