//! Bad input on the real binary: every case exits 2 with a message naming the file, the
//! key path and the value, never panics, and leaves nothing behind but its input files.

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

/// Writes `files` into a fresh tempdir, runs `flexarm run ARGS --out out/run` there and
/// checks exit code 2, no panic, every needle in stderr and no new files.
fn bad(files: &[(&str, &str)], args: &[&str], needles: &[&str]) {
    let dir = TempDir::new().unwrap();
    for (name, text) in files {
        fs::write(dir.path().join(name), text).unwrap();
    }
    let out = Command::cargo_bin("flexarm")
        .unwrap()
        .current_dir(dir.path())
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
    let mut expected: Vec<String> = files.iter().map(|(n, _)| n.to_string()).collect();
    expected.sort();
    assert_eq!(entries(dir.path()), expected, "{args:?} left files behind");
}

/// A scenario file `s.toml` with `text`, run as `flexarm run s.toml`.
fn bad_file(text: &str, needles: &[&str]) {
    bad(&[("s.toml", text)], &["s.toml"], needles);
}

#[test]
fn malformed_toml() {
    bad_file(
        "[model\nkind = 'rr'\n",
        &["s.toml", "malformed TOML", "line 1"],
    );
}

#[test]
fn unknown_key() {
    bad_file(
        "[payload]\nmas = 3\n",
        &["s.toml", "payload.mas", "unknown key", "mass"],
    );
    bad_file("[paylod]\nmass = 3\n", &["s.toml", "paylod", "unknown key"]);
}

#[test]
fn wrong_type() {
    bad_file(
        "[payload]\nmass = \"heavy\"\n",
        &["s.toml", "payload.mass", "must be a number"],
    );
    bad_file(
        "[model]\nbending_modes = 1.5\n",
        &["model.bending_modes", "integer"],
    );
}

#[test]
fn negative_length() {
    bad_file(
        "[link1]\nlength = -0.5\n",
        &["s.toml: link1.length = -0.5: must be > 0 (m)"],
    );
}

#[test]
fn zero_length() {
    bad_file(
        "[link2]\nlength = 0\n",
        &["s.toml: link2.length = 0: must be > 0 (m)"],
    );
}

#[test]
fn negative_mass() {
    bad_file(
        "[payload]\nmass = -1\n",
        &["s.toml: payload.mass = -1: must be >= 0 (kg)"],
    );
}

#[test]
fn nan_value() {
    bad_file(
        "[link1]\nyoungs_modulus = nan\n",
        &["link1.youngs_modulus = NaN", "finite"],
    );
    bad_file(
        "[trajectory]\nstart_deg = [nan, 0]\n",
        &["start_deg", "finite"],
    );
}

#[test]
fn infinite_value() {
    bad_file("[hub]\nmass2 = inf\n", &["hub.mass2 = inf", "finite"]);
    bad_file("[model]\ngravity = -inf\n", &["model.gravity = -inf"]);
}

#[test]
fn modes_out_of_range() {
    bad_file(
        "[model]\nbending_modes = -1\n",
        &["model.bending_modes = -1", "0 (field off) to 6"],
    );
    bad_file(
        "[model]\ntorsion_modes = 7\n",
        &["model.torsion_modes = 7", "0 (field off) to 6"],
    );
    bad_file(
        "[model]\nbending_modes = 5\ngeometric_stiffening = true\n",
        &[
            "model.bending_modes = 5",
            "at most 4",
            "geometric_stiffening",
        ],
    );
    bad_file("[model]\nlinks = 3\n", &["model.links = 3", "1 or 2"]);
}

#[test]
fn spin_up_settings_out_of_range() {
    bad_file(
        "[control]\nkind = \"prescribed\"\n[trajectory]\nprofile = \"spin-up\"\nspin_rate = 0.0\n",
        &["trajectory.spin_rate = 0", "> 0 (rad/s)"],
    );
    bad_file(
        "[trajectory]\nprofile = \"spin-up\"\nspin_up_time = -1.0\n",
        &["trajectory.spin_up_time = -1", "> 0 (s)"],
    );
    bad_file(
        "[trajectory]\nprofile = \"spin\"\n",
        &["trajectory.profile = \"spin\"", "spin-up"],
    );
}

#[test]
fn tolerances_out_of_range() {
    bad_file("[simulation]\nrtol = 2\n", &["simulation.rtol = 2", "< 1"]);
    bad_file(
        "[simulation]\natol = -1e-8\n",
        &["simulation.atol = -0.00000001", "> 0"],
    );
}

#[test]
fn zero_or_negative_move_duration() {
    bad_file(
        "[trajectory]\nduration = 0\n",
        &["trajectory.duration = 0", "> 0 (s)"],
    );
    bad_file(
        "[trajectory]\nduration = -1\n",
        &["trajectory.duration = -1"],
    );
}

#[test]
fn output_step_larger_than_end_time() {
    bad_file(
        "[simulation]\nend_time = 0.1\noutput_dt = 0.5\n",
        &["simulation.output_dt = 0.5", "simulation.end_time"],
    );
}

#[test]
fn unknown_model_or_method() {
    bad_file(
        "[model]\nkind = \"rrr\"\n",
        &["model.kind = \"rrr\"", "tftfel"],
    );
    bad_file(
        "[simulation]\nmethod = \"euler\"\n",
        &["simulation.method = \"euler\"", "esdirk34"],
    ); // the CVODE method in a build without the `cvode` feature: named, with how to enable it
       // (the binary's core is the one these tests link, features unified)
    if !flexarm_core::integrate::Method::NAMES.contains(&"adams") {
        bad_file(
            "[simulation]\nmethod = \"adams\"\n",
            &[
                "simulation.method = \"adams\"",
                "lacks the `cvode` feature",
                "--features cvode",
                "esdirk34",
            ],
        );
    }
}

#[test]
fn torque_table_missing() {
    bad_file(
        "[control]\nkind = \"open-loop\"\ntorque_table = \"nope.csv\"\n",
        &["control.torque_table", "nope.csv", "cannot read"],
    );
    bad_file(
        "[control]\nkind = \"open-loop\"\n",
        &["open-loop", "needs control.torque_table"],
    );
}

#[test]
fn torque_table_empty() {
    let s = "[control]\nkind = \"open-loop\"\ntorque_table = \"e.csv\"\n";
    bad(
        &[("s.toml", s), ("e.csv", "t,tau1,tau2\n")],
        &["s.toml"],
        &["e.csv", "no rows"],
    );
}

#[test]
fn torque_table_unsorted() {
    let s = "[control]\nkind = \"open-loop\"\ntorque_table = \"u.csv\"\n";
    let t = "t,tau1,tau2\n0,0,0\n1,1,1\n0.5,0,0\n";
    bad(
        &[("s.toml", s), ("u.csv", t)],
        &["s.toml"],
        &["u.csv", "line 4", "increase"],
    );
}

#[test]
fn torque_table_bad_line() {
    let s = "[control]\nkind = \"open-loop\"\ntorque_table = \"b.csv\"\n";
    let t = "t,tau1,tau2\n0,0,0\n1,x,0\n";
    bad(
        &[("s.toml", s), ("b.csv", t)],
        &["s.toml"],
        &["b.csv", "line 3", "`x`"],
    );
}

#[test]
fn unwritable_output_folder() {
    let dir = TempDir::new().unwrap();
    let out = Command::cargo_bin("flexarm")
        .unwrap()
        .current_dir(dir.path())
        .args([
            "run",
            "--set",
            "simulation.end_time=0.1",
            "--out",
            "/proc/flexarm-y",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"));
    assert!(stderr.contains("/proc/flexarm-y"), "{stderr}");
    assert!(entries(dir.path()).is_empty());
}

#[test]
fn set_path_that_does_not_exist() {
    bad(
        &[],
        &["--set", "link1.lenght=1"],
        &["link1.lenght", "unknown key"],
    );
    bad(&[], &["--set", "nothing=1"], &["nothing", "unknown key"]);
    bad(&[], &["--set", "payload.mass"], &["KEY=VALUE"]);
}

#[test]
fn set_values_are_checked_like_file_values() {
    bad(
        &[],
        &["--set", "payload.mass=-1"],
        &["--set", "payload.mass = -1: must be >= 0 (kg)"],
    );
    bad(&[], &["--set", "payload.mass=[1,"], &["not a TOML value"]);
}

#[test]
fn unknown_preset_family_shape_and_missing_file() {
    bad_file(
        "preset = \"hinds\"\n",
        &["preset = \"hinds\"", "thesis-original"],
    );
    bad_file(
        "[model]\nmode_family = \"pinned\"\n",
        &["model.mode_family", "clamped-free"],
    );
    bad_file(
        "[link1.section]\nshape = \"rectangle\"\nwidth = 0.01\n",
        &["height"],
    );
    bad_file("[link1.section]\nwidth = 0.01\n", &["width"]);
    bad(&[], &["missing.toml"], &["missing.toml", "cannot read"]);
}

#[test]
fn bad_section_and_payload_inertia() {
    bad_file(
        "[link1.section]\nwall = 0.06\n",
        &["link1.section.wall = 0.06"],
    );
    bad_file(
        "[payload]\ninertia = [[1, 2, 0], [0, 1, 0], [0, 0, 1]]\n",
        &["payload.inertia", "symmetric"],
    );
    bad_file("[payload]\noffset = [0, 0]\n", &["s.toml"]);
}

#[test]
fn bad_controller_settings() {
    bad_file(
        "[control]\nkind = \"pid\"\n",
        &["control.kind = \"pid\"", "ijc"],
    );
    bad_file(
        "[control]\nactuator = \"hydraulic\"\n",
        &["control.actuator = \"hydraulic\""],
    );
    bad_file("[control]\npole = -5\n", &["control.pole = -5"]);
    bad_file("[control]\nkind = \"ffc\"\n", &["control.ffc_gains"]);
    bad_file(
        "[initial]\nflex = \"bent\"\n",
        &["initial.flex = \"bent\"", "static"],
    );
    bad_file(
        "[outputs]\nformat = \"xlsx\"\n",
        &["outputs.format = \"xlsx\""],
    );
    bad_file(
        "[simulation]\nmax_steps = 0\n",
        &["simulation.max_steps = 0"],
    );
}

#[test]
fn former_flag_cases_as_keys() {
    bad(
        &[],
        &["--set", "simulation.end_time=-1"],
        &["simulation.end_time = -1", "> 0"],
    );
    bad(
        &[],
        &["--set", "initial.joints_deg=[nan, 0]"],
        &["initial.joints_deg", "NaN"],
    );
    bad(
        &[],
        &["--set", "simulation.max_step=0"],
        &["simulation.max_step = 0"],
    );
    bad(
        &[],
        &["--set", "model.damping_ratio=-0.1"],
        &["model.damping_ratio = -0.1"],
    );
    bad(&[], &["--no-such-flag"], &["--no-such-flag"]);
}

#[test]
fn given_initial_state_names_the_expected_coordinates() {
    let tt = "[model]\nkind = \"tt\"\n[initial]\nflex = \"given\"\n";
    bad_file(
        &format!("{tt}elastic = [0.01]\n"),
        &[
            "initial.elastic = [0.01]",
            "2 numbers",
            "a1_1, a2_1",
            "model.kind = \"tt\"",
        ],
    );
    bad_file(
        &format!("{tt}elastic = [0.0, nan]\n"),
        &["initial.elastic = [0.0, NaN]", "finite", "a1_1, a2_1"],
    );
    bad_file(
        &format!("{tt}elastic = [0.0, 0.01]\nelastic_rates = [1.0, 2.0, 3.0]\n"),
        &[
            "initial.elastic_rates = [1.0, 2.0, 3.0]",
            "2 numbers",
            "or [] for all zero",
        ],
    );
    bad_file(
        "[initial]\nelastic = [0.1]\n",
        &["initial.elastic = [0.1]", "initial.flex = \"given\""],
    );
    bad_file(
        "[initial]\nflex = \"explicit\"\n",
        &["initial.flex = \"explicit\"", "static, undeformed, given"],
    );
    bad_file(
        "[hub]\ninertia2_transverse = -0.1\n",
        &["hub.inertia2_transverse = -0.1", ">= 0"],
    );
}
