//! `flexarm sweep` on the real binary, each test in its own temporary folder: resuming
//! after a real kill, repairing a cut last line, agreement with `flexarm run`, bad input,
//! failed runs, refusing to mix sweeps, and the plots.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

use assert_cmd::Command;
use tempfile::TempDir;

const BIN: &str = env!("CARGO_BIN_EXE_flexarm");

fn flexarm(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Runs `flexarm sweep ARGS` and checks its exit code.
fn sweep(dir: &Path, args: &[&str], code: i32) -> Output {
    let mut all = vec!["sweep"];
    all.extend_from_slice(args);
    let out = flexarm(dir, &all);
    assert_eq!(
        out.status.code(),
        Some(code),
        "{args:?}\nstdout {}\nstderr {}",
        text(&out.stdout),
        text(&out.stderr)
    );
    assert!(
        !text(&out.stderr).contains("panicked"),
        "{}",
        text(&out.stderr)
    );
    out
}

/// Splits a results.csv into lines; checks it ends with a newline. (No field of these
/// tests holds a newline, so physical lines are records.)
fn lines(path: &Path) -> Vec<String> {
    let t = fs::read_to_string(path).unwrap();
    assert!(
        t.ends_with('\n'),
        "{} does not end with a newline",
        path.display()
    );
    t.lines().map(String::from).collect()
}

/// Splits a line at commas outside double quotes (RFC 4180, no embedded newlines).
fn fields(line: &str) -> Vec<String> {
    let (mut out, mut cur, mut q) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if q && chars.peek() == Some(&'"') => {
                chars.next();
                cur.push('"');
            }
            '"' => q = !q,
            ',' if !q => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    out.push(cur);
    out
}

/// The rows of a results.csv as field vectors, header first.
fn table(path: &Path) -> Vec<Vec<String>> {
    lines(path).iter().map(|l| fields(l)).collect()
}

/// The table with the wall-time column blanked (the only field that may differ).
fn without_wall_time(t: &[Vec<String>]) -> Vec<Vec<String>> {
    let i = t[0].iter().position(|h| h == "stats.wall_time_s").unwrap();
    t.iter()
        .map(|r| {
            let mut r = r.clone();
            r[i].clear();
            r
        })
        .collect()
}

/// The number before " skipped" in the summary line.
fn skipped(stdout: &str) -> usize {
    let i = stdout.find(" skipped").expect(stdout);
    let head = &stdout[..i];
    let start = head.rfind(' ').map_or(0, |j| j + 1);
    head[start..].parse().expect(stdout)
}

const MASS_SWEEP: [&str; 10] = [
    "--vary",
    "payload.mass=0.5:5.5:0.5",
    "--set",
    "simulation.end_time=0.6",
    "--set",
    "outputs.plots=false",
    "--jobs",
    "2",
    "--out",
    "sw",
];

#[test]
fn resumes_after_a_kill_and_matches_an_uninterrupted_sweep() {
    let dir = TempDir::new().unwrap();
    let csv = dir.path().join("sw/results.csv");
    let mut child = std::process::Command::new(BIN)
        .current_dir(dir.path())
        .arg("sweep")
        .args(MASS_SWEEP)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    loop {
        let rows = fs::read_to_string(&csv).map_or(0, |t| t.lines().count().saturating_sub(1));
        if rows >= 2 {
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(30), "no rows appeared");
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before the kill"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let before = fs::read_to_string(&csv).unwrap();
    let done_before = before.lines().count() - 1;
    assert!(done_before < 11, "the sweep finished before it was killed");

    let out = sweep(dir.path(), &MASS_SWEEP, 0);
    let stdout = text(&out.stdout);
    assert!(skipped(&stdout) >= 2, "{stdout}");
    assert!(stdout.contains("11 points"), "{stdout}");
    let t = table(&csv);
    assert_eq!(t[0][0], "payload.mass");
    let masses: Vec<&str> = t[1..].iter().map(|r| r[0].as_str()).collect();
    assert_eq!(
        masses,
        ["0.5", "1", "1.5", "2", "2.5", "3", "3.5", "4", "4.5", "5", "5.5"]
    );
    assert!(t.iter().all(|r| r.len() == t[0].len()));
    assert!(t[1..].iter().all(|r| r[1] == "complete"), "{t:?}");
    // The rows present before the kill were kept as they were.
    for l in before.lines().skip(1) {
        assert!(lines(&csv).iter().any(|x| x == l), "row lost: {l}");
    }

    // Same content (but wall times) as one uninterrupted sweep with another job count.
    let mut fresh: Vec<&str> = MASS_SWEEP.to_vec();
    fresh[7] = "1";
    fresh[9] = "fresh";
    sweep(dir.path(), &fresh, 0);
    let f = table(&dir.path().join("fresh/results.csv"));
    assert_eq!(without_wall_time(&t), without_wall_time(&f));
}

fn small(out: &str) -> Vec<String> {
    [
        "--vary",
        "payload.mass=1,2,3",
        "--set",
        "model.kind=rr",
        "--set",
        "simulation.end_time=0.3",
        "--set",
        "outputs.plots=false",
        "--jobs",
        "2",
        "--out",
        out,
    ]
    .map(String::from)
    .to_vec()
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn a_cut_last_line_is_repaired_on_rerun() {
    let dir = TempDir::new().unwrap();
    let args = small("sw");
    sweep(dir.path(), &strs(&args), 0);
    let csv = dir.path().join("sw/results.csv");
    let full = lines(&csv);
    assert_eq!(full.len(), 4);
    // Drop the last row and leave half of it without a newline, as a kill mid-write would.
    let mut cut = full[..3].join("\n") + "\n";
    cut += &full[3][..full[3].len() / 2];
    fs::write(&csv, &cut).unwrap();
    let out = sweep(dir.path(), &strs(&args), 0);
    let stdout = text(&out.stdout);
    assert_eq!(skipped(&stdout), 2, "{stdout}");
    assert!(stdout.contains("discarded a cut last line"), "{stdout}");
    let t = table(&csv);
    assert_eq!(t.len(), 4);
    assert_eq!(without_wall_time(&t), without_wall_time(&table_of(&full)));
    // Nothing left to do: a rerun skips all and changes nothing but nothing.
    let out = sweep(dir.path(), &strs(&args), 0);
    assert_eq!(skipped(&text(&out.stdout)), 3);
    assert_eq!(table(&csv), t);
}

fn table_of(lines: &[String]) -> Vec<Vec<String>> {
    lines.iter().map(|l| fields(l)).collect()
}

/// summary.json's value at a column's path, as the CSV writes it: integers as written,
/// other numbers by Rust's `{}` of their f64 (read exactly: serde_json's
/// `float_roundtrip` feature is on), strings as they are.
fn expected_cell(summary: &serde_json::Value, column: &str) -> String {
    let ptr = match column {
        "status" => "/status".to_string(),
        "failure_time_s" => "/failure/time_s".into(),
        "failure_reason" => "/failure/reason".into(),
        "method" => "/solver/method".into(),
        "samples_written" => "/simulation/samples_written".into(),
        "scenario_sha256" => "/scenario_sha256".into(),
        c => {
            let (group, field) = c.split_once('.').unwrap_or_else(|| panic!("column {c}"));
            match group {
                "stats" | "energy" | "energy_drift" => format!("/{group}/{field}"),
                "end_effector" => format!("/metrics/end_effector/{field}"),
                g if g.starts_with("joint") => {
                    let j: usize = g["joint".len()..].parse().unwrap();
                    format!("/metrics/joints/{}/{field}", j - 1)
                }
                g if g.starts_with("actuator") => {
                    let j: usize = g["actuator".len()..].parse().unwrap();
                    format!("/metrics/actuators/{}/{field}", j - 1)
                }
                _ => panic!("unexpected column {c}"),
            }
        }
    };
    use serde_json::Value;
    match summary.pointer(&ptr) {
        None | Some(Value::Null) => String::new(),
        Some(Value::String(t)) => t.clone(),
        Some(Value::Number(n)) if n.is_u64() => n.to_string(),
        Some(Value::Number(n)) => format!("{}", n.as_f64().unwrap()),
        Some(v) => panic!("{column}: unexpected {v:?}"),
    }
}

#[test]
fn rows_agree_with_flexarm_run() {
    let dir = TempDir::new().unwrap();
    let base = ["simulation.end_time=0.3", "outputs.plots=false"];
    let mut args = vec!["--vary", "model.kind=rr,ttel", "--vary", "payload.mass=1,3"];
    for s in base {
        args.extend(["--set", s]);
    }
    args.extend(["--out", "sw"]);
    sweep(dir.path(), &args, 0);
    let t = table(&dir.path().join("sw/results.csv"));
    assert_eq!(t.len(), 5);
    let header = &t[0];
    assert_eq!(header[..2], ["model.kind", "payload.mass"]);
    let mut compared = 0;
    for (i, row) in t[1..].iter().enumerate() {
        let out = format!("run{i}");
        let kind = format!("model.kind={}", row[0]);
        let mass = format!("payload.mass={}", row[1]);
        let mut run = vec!["run", "--quiet", "--out", &out];
        for s in base.iter().chain([&kind.as_str(), &mass.as_str()]) {
            run.extend(["--set", s]);
        }
        let o = flexarm(dir.path(), &run);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        let json = fs::read_to_string(dir.path().join(&out).join("summary.json")).unwrap();
        let s: serde_json::Value = serde_json::from_str(&json).unwrap();
        for (c, cell) in header.iter().zip(row).skip(2) {
            if c == "stats.wall_time_s" {
                continue;
            }
            assert_eq!(cell, &expected_cell(&s, c), "{c} of {kind}, {mass}");
            compared += usize::from(!cell.is_empty());
        }
    }
    // Most cells hold a value (not just matching empties).
    assert!(compared > 4 * 30, "{compared}");
    assert_eq!(t[1][..2], ["rr", "1"]);
    assert_eq!(t[4][..2], ["ttel", "3"]);
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["--vary", "payload.mas=1,2"],
            &["--vary payload.mas=1,2", "unknown key"],
        ),
        (
            &["--vary", "payload.mass=1:5:0"],
            &["payload.mass=1:5:0", "STEP = 0", "nonzero"],
        ),
        (
            &["--vary", "payload.mass=5:1:0.5"],
            &["payload.mass=5:1:0.5", "must be < 0"],
        ),
        (
            &["--vary", "payload.mass=1:x:1"],
            &["STOP = x", "not a number"],
        ),
        (
            &["--vary", "payload.mass=1,2", "--vary", "payload.mass=3"],
            &["payload.mass", "once"],
        ),
        (
            &["--vary", "payload.mass=1,2", "--set", "payload.mass=3"],
            &["--set payload.mass=3", "cannot be set"],
        ),
        (
            &["--vary", "payload.mass=1", "--jobs", "0"],
            &["--jobs 0", "1 to"],
        ),
        (
            &["--vary", "link1.length=1,-1"],
            &["--vary link1.length=1,-1", "value -1", "must be > 0"],
        ),
        (
            &["--vary", "payload.mass=1,heavy"],
            &["value heavy", "number"],
        ),
        (&["--vary", "payload.mass=1,1.0"], &["listed twice"]),
        (&[], &["at least one --vary"]),
    ];
    for (args, needles) in cases {
        let dir = TempDir::new().unwrap();
        let mut all = args.to_vec();
        all.extend(["--out", "out/sw"]);
        let out = sweep(dir.path(), &all, 2);
        let stderr = text(&out.stderr);
        for n in *needles {
            assert!(stderr.contains(n), "{args:?}: stderr lacks {n:?}: {stderr}");
        }
        assert_eq!(
            fs::read_dir(dir.path()).unwrap().count(),
            0,
            "{args:?} wrote files"
        );
    }
}

fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut v: Vec<(PathBuf, Vec<u8>)> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| (p.clone(), fs::read(&p).unwrap()))
        .collect();
    v.sort();
    v
}

#[test]
fn refuses_to_mix_sweeps_in_one_folder() {
    let dir = TempDir::new().unwrap();
    let args = small("sw");
    sweep(dir.path(), &strs(&args), 0);
    let sw = dir.path().join("sw");
    let before = snapshot(&sw);
    let mut other_set = args.clone();
    other_set[5] = "simulation.end_time=0.2".into();
    let mut other_key = args.clone();
    other_key[1] = "payload.offset=[0,0,0]".into();
    fs::write(
        dir.path().join("other.toml"),
        "[payload]\noffset = [0, 0, 0]\n",
    )
    .unwrap();
    let mut other_file = vec!["other.toml".to_string()];
    other_file.extend(args.iter().cloned());
    for (a, needle) in [
        (&other_set, "--set"),
        (&other_key, "varies [payload.offset]"),
        (&other_file, "another base scenario"),
    ] {
        let out = sweep(dir.path(), &strs(a), 2);
        let stderr = text(&out.stderr);
        assert!(stderr.contains(needle), "{stderr}");
        assert!(stderr.contains("--out sw"), "{stderr}");
        assert_eq!(snapshot(&sw), before, "{a:?} changed the folder");
    }
    // A folder that is not a sweep is not touched.
    fs::create_dir(dir.path().join("notes")).unwrap();
    fs::write(dir.path().join("notes/todo.txt"), "x").unwrap();
    let out = sweep(dir.path(), &strs(&small("notes")), 2);
    assert!(text(&out.stderr).contains("not a flexarm sweep"));
    assert_eq!(fs::read_dir(dir.path().join("notes")).unwrap().count(), 1);
}

#[test]
fn a_failed_run_is_recorded_and_the_sweep_goes_on() {
    let dir = TempDir::new().unwrap();
    let args = [
        "--vary",
        "simulation.max_steps=5,100000",
        "--vary",
        "payload.mass=1,3",
        "--set",
        "model.kind=rr",
        "--set",
        "simulation.end_time=0.3",
        "--set",
        "outputs.plots=false",
        "--out",
        "sw",
    ];
    let out = sweep(dir.path(), &args, 1);
    let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
    assert!(stdout.contains("2 failed"), "{stdout}");
    assert!(
        stderr.contains("simulation.max_steps = 5, payload.mass = 1"),
        "{stderr}"
    );
    let t = table(&dir.path().join("sw/results.csv"));
    let col = |n: &str| t[0].iter().position(|h| h == n).unwrap();
    let (status, reason, time) = (col("status"), col("failure_reason"), col("failure_time_s"));
    assert_eq!(t.len(), 5);
    for r in &t[1..] {
        if r[0] == "5" {
            assert_eq!(r[status], "failed");
            assert!(r[reason].contains("maximum number of steps"), "{r:?}");
            assert!(r[time].parse::<f64>().unwrap() < 0.3);
        } else {
            assert_eq!(r[status], "complete", "{r:?}");
            assert_eq!(r[reason], "");
            assert_eq!(r[col("samples_written")], "151");
        }
    }
    // A rerun does not run failed points again, and still reports them.
    let out = sweep(dir.path(), &args, 1);
    assert_eq!(skipped(&text(&out.stdout)), 4);
}

const PNG: &[u8] = b"\x89PNG\r\n\x1a\n";

/// Columns that are not plotted whatever their content.
const NOT_PLOTTED: [&str; 6] = [
    "status",
    "failure_time_s",
    "failure_reason",
    "method",
    "samples_written",
    "scenario_sha256",
];

/// The plot files expected from a results.csv: one per metric column with a finite value
/// in a complete row.
fn expected_plots(t: &[Vec<String>], keys: usize) -> BTreeSet<String> {
    let status = t[0].iter().position(|h| h == "status").unwrap();
    (keys..t[0].len())
        .filter(|&c| !NOT_PLOTTED.contains(&t[0][c].as_str()))
        .filter(|&c| {
            t[1..]
                .iter()
                .any(|r| r[status] == "complete" && r[c].parse::<f64>().is_ok_and(f64::is_finite))
        })
        .map(|c| format!("{}.png", t[0][c]))
        .collect()
}

fn check_plots(sw: &Path, keys: usize) {
    let t = table(&sw.join("results.csv"));
    let expected = expected_plots(&t, keys);
    let found: BTreeSet<String> = fs::read_dir(sw.join("plots"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(found, expected);
    for m in [
        "joint1.overshoot_percent.png",
        "end_effector.max_deviation_m.png",
        "actuator2.peak_voltage_v.png",
        "stats.steps.png",
    ] {
        assert!(found.contains(m), "{m} missing: {found:?}");
    }
    for f in &found {
        let bytes = fs::read(sw.join("plots").join(f)).unwrap();
        assert!(
            bytes.len() > 10_000 && bytes.starts_with(PNG),
            "{f} is not a PNG"
        );
    }
}

#[test]
fn plots_one_valid_png_per_metric() {
    let dir = TempDir::new().unwrap();
    // Numeric first key, one line per model.
    let args = [
        "--vary",
        "payload.mass=1,3",
        "--vary",
        "model.kind=rr,tt",
        "--set",
        "simulation.end_time=0.3",
        "--out",
        "num",
    ];
    let out = sweep(dir.path(), &args, 0);
    assert!(text(&out.stdout).contains("plots: num/plots"));
    check_plots(&dir.path().join("num"), 2);
    // Array values (a non-numeric first key): quoted in the CSV, plotted by index.
    let args = [
        "--vary",
        "trajectory.goal_deg=[30,30],[45, 45]",
        "--set",
        "model.kind=rr",
        "--set",
        "simulation.end_time=0.3",
        "--out",
        "arr",
    ];
    sweep(dir.path(), &args, 0);
    let raw = fs::read_to_string(dir.path().join("arr/results.csv")).unwrap();
    assert!(raw.contains("\n\"[30, 30]\",complete,"), "{raw}");
    assert!(raw.contains("\n\"[45, 45]\",complete,"), "{raw}");
    check_plots(&dir.path().join("arr"), 1);
}
