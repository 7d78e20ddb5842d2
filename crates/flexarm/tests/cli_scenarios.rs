//! Scenario files on the real binary: every example runs, the resolved scenario
//! reproduces a run bit for bit, `--set` does what it says, `flexarm scenario` prints a
//! file that runs, Parquet output, and every key is documented.

use std::fs;
use std::path::{Path, PathBuf};

use assert_cmd::Command;
use tempfile::TempDir;

fn flexarm(dir: &Path) -> Command {
    let mut c = Command::cargo_bin("flexarm").unwrap();
    c.current_dir(dir);
    c
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn ok(out: &std::process::Output) {
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn every_example_scenario_runs() {
    let dir = TempDir::new().unwrap();
    let mut names = Vec::new();
    for e in fs::read_dir(repo().join("scenarios")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            names.push(p);
        }
    }
    names.sort();
    assert!(names.len() >= 10, "{names:?}");
    for p in &names {
        let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
        let out = flexarm(dir.path())
            .arg("run")
            .arg(p)
            .args(["--set", "simulation.end_time=0.3", "--quiet"])
            .args(["--set", "outputs.plots=false", "--out", &stem])
            .output()
            .unwrap();
        ok(&out);
        let s = read_json(&dir.path().join(&stem).join("summary.json"));
        assert_eq!(s["status"], "complete", "{stem}");
        assert_eq!(s["simulation"]["end_time_s"], 0.3, "{stem}");
    }
}

#[test]
fn resolved_scenario_reproduces_the_run_bit_for_bit() {
    let dir = TempDir::new().unwrap();
    let bb = repo().join("scenarios/bang_bang.toml");
    let first = flexarm(dir.path())
        .arg("run")
        .arg(&bb)
        .args([
            "--set",
            "simulation.end_time=0.5",
            "--set",
            "payload.mass=2",
        ])
        .args(["--quiet", "--out", "a"])
        .output()
        .unwrap();
    ok(&first);
    let again = flexarm(dir.path())
        .args(["run", "a/scenario.toml", "--quiet", "--out", "b"])
        .output()
        .unwrap();
    ok(&again);
    let ta = fs::read(dir.path().join("a/timeseries.csv")).unwrap();
    let tb = fs::read(dir.path().join("b/timeseries.csv")).unwrap();
    assert!(ta == tb, "timeseries differ");
    let (sa, sb) = (
        read_json(&dir.path().join("a/summary.json")),
        read_json(&dir.path().join("b/summary.json")),
    );
    assert_eq!(sa["payload"]["mass_kg"], 2.0);
    let h = sa["scenario_sha256"].as_str().unwrap();
    assert_eq!(h.len(), 64);
    // The rerun resolves to the same text, hence the same hash.
    assert_eq!(
        fs::read_to_string(dir.path().join("a/scenario.toml")).unwrap(),
        fs::read_to_string(dir.path().join("b/scenario.toml")).unwrap()
    );
    assert_eq!(sa["scenario_sha256"], sb["scenario_sha256"]);
}

#[test]
fn set_changes_what_it_says() {
    let dir = TempDir::new().unwrap();
    let out = flexarm(dir.path())
        .args(["run", "--quiet", "--out", "s"])
        .args([
            "--set",
            "model.kind=ttfel",
            "--set",
            "simulation.end_time=0.2",
        ])
        .args([
            "--set",
            "simulation.output_dt=0.01",
            "--set",
            "trajectory.goal_deg=[30, 50]",
        ])
        .args(["--set", "control.pole=80", "--set", "outputs.plots=false"])
        .output()
        .unwrap();
    ok(&out);
    let d = dir.path().join("s");
    let s = read_json(&d.join("summary.json"));
    assert_eq!(s["model"]["kind"], "ttfel");
    assert_eq!(s["controller"]["pole_rad_s"], 80.0);
    assert_eq!(s["controller"]["reference"]["goal_deg"][1], 50.0);
    assert_eq!(
        fs::read_to_string(d.join("timeseries.csv"))
            .unwrap()
            .lines()
            .count(),
        22
    );
    let text = fs::read_to_string(d.join("scenario.toml")).unwrap();
    assert!(text.contains("kind = \"ttfel\""), "{text}");
    assert!(text.contains("goal_deg = [30.0, 50.0]"), "{text}");
    assert!(!d.join("plots").exists());
}

#[test]
fn printed_default_scenario_parses_and_runs() {
    let dir = TempDir::new().unwrap();
    let out = flexarm(dir.path()).arg("scenario").output().unwrap();
    ok(&out);
    let text = String::from_utf8(out.stdout).unwrap();
    let _: toml::Table = toml::from_str(&text).unwrap();
    fs::write(dir.path().join("mine.toml"), &text).unwrap();
    let run = flexarm(dir.path())
        .args([
            "run",
            "mine.toml",
            "--quiet",
            "--set",
            "simulation.end_time=0.2",
        ])
        .args(["--out", "m"])
        .output()
        .unwrap();
    ok(&run);
    // Same as the built-in default with the same change.
    let def = flexarm(dir.path())
        .args([
            "run",
            "--quiet",
            "--set",
            "simulation.end_time=0.2",
            "--out",
            "d",
        ])
        .output()
        .unwrap();
    ok(&def);
    assert!(
        fs::read(dir.path().join("m/timeseries.csv")).unwrap()
            == fs::read(dir.path().join("d/timeseries.csv")).unwrap()
    );
}

#[test]
fn every_key_is_documented() {
    let doc = fs::read_to_string(repo().join("docs/scenarios.md")).unwrap();
    let dir = TempDir::new().unwrap();
    let out = flexarm(dir.path()).arg("scenario").output().unwrap();
    let t: toml::Table = toml::from_str(&String::from_utf8(out.stdout).unwrap()).unwrap();
    fn walk(t: &toml::Table, prefix: &str, keys: &mut Vec<String>) {
        for (k, v) in t {
            let p = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                toml::Value::Table(s) => walk(s, &p, keys),
                _ => keys.push(p),
            }
        }
    }
    let mut keys = Vec::new();
    walk(&t, "", &mut keys);
    assert!(keys.len() > 60, "{keys:?}");
    for k in &keys {
        assert!(
            doc.contains(&format!("`{k}`")),
            "docs/scenarios.md lacks `{k}`"
        );
    }
}

#[test]
fn parquet_output_has_the_csv_columns() {
    let dir = TempDir::new().unwrap();
    let out = flexarm(dir.path())
        .args(["run", "--quiet", "--format", "parquet", "--out", "p"])
        .args([
            "--set",
            "simulation.end_time=0.1",
            "--set",
            "simulation.output_dt=0.01",
        ])
        .output()
        .unwrap();
    ok(&out);
    let bytes = fs::read(dir.path().join("p/timeseries.parquet")).unwrap();
    assert_eq!(&bytes[..4], b"PAR1");
    assert_eq!(&bytes[bytes.len() - 4..], b"PAR1");
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::RowAccessor;
    let r =
        SerializedFileReader::try_from(dir.path().join("p/timeseries.parquet").as_path()).unwrap();
    let csv = fs::read_to_string(dir.path().join("p/timeseries.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let schema = r.metadata().file_metadata().schema_descr();
    let names: Vec<&str> = schema.columns().iter().map(|c| c.name()).collect();
    assert_eq!(names, header);
    assert_eq!(r.metadata().file_metadata().num_rows(), 11);
    let rows: Vec<parquet::record::Row> =
        r.get_row_iter(None).unwrap().map(|x| x.unwrap()).collect();
    for (row, line) in rows.iter().zip(csv.lines().skip(1)) {
        let vals: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        for (i, v) in vals.iter().enumerate() {
            let p = row.get_double(i).unwrap();
            assert!(
                p == *v || (p.is_nan() && v.is_nan()),
                "column {i}: {p} vs {v}"
            );
        }
    }
    let s = read_json(&dir.path().join("p/summary.json"));
    assert!(s["files"]
        .as_array()
        .unwrap()
        .iter()
        .any(|f| f == "timeseries.parquet"));
}

#[test]
fn help_of_every_subcommand_has_an_example() {
    let dir = TempDir::new().unwrap();
    for sub in ["run", "modes", "scenario"] {
        let out = flexarm(dir.path()).args([sub, "--help"]).output().unwrap();
        ok(&out);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains("Example"), "{sub}: {text}");
    }
}
