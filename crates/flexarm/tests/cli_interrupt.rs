//! Interruptions and replaced output folders, on the real binary with real signals:
//! SIGINT / SIGTERM remove the unfinished folder (exit 130 / 143), a SIGKILL's leftover is
//! removed by the next run, replacing `--out` never leaves it missing, a cut fallback
//! replacement is finished by the next run, two runs into one folder: the second is
//! refused while the first writes.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command as Std, Stdio};
use std::time::{Duration, Instant};

use assert_cmd::cargo::CommandCargoExt;
use tempfile::TempDir;

fn flexarm(dir: &Path) -> Std {
    let mut c = Std::cargo_bin("flexarm").unwrap();
    c.current_dir(dir);
    c
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A short complete run into `dir/out`.
fn short_run(dir: &Path, extra: &[&str]) -> std::process::Output {
    flexarm(dir)
        .args(["run", "--quiet", "--out", "out"])
        .args([
            "--set",
            "simulation.end_time=0.05",
            "--set",
            "outputs.plots=false",
        ])
        .args(extra)
        .output()
        .unwrap()
}

/// A run into `dir/out` long enough to be interrupted (stopped by the test).
fn long_run(dir: &Path) -> Child {
    flexarm(dir)
        .args(["run", "--quiet", "--out", "out"])
        .args([
            "--set",
            "simulation.end_time=2000",
            "--set",
            "simulation.output_dt=0.01",
        ])
        .args(["--set", "simulation.max_steps=1000000000"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits until the child's temporary folder exists (the run is simulating).
fn wait_for_tmp(dir: &Path, child: &mut Child) -> PathBuf {
    let tmp = dir.join(format!("out.tmp-{}", child.id()));
    let start = Instant::now();
    while !tmp.is_dir() {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the run ended ({status}) before its folder appeared");
        }
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no {tmp:?} after 60 s"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    // Past the folder's creation, into the simulation.
    std::thread::sleep(Duration::from_millis(300));
    tmp
}

fn send(child: &Child, sig: &str) {
    let ok = Std::new("kill")
        .args(["-s", sig, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

#[test]
fn sigint_and_sigterm_remove_the_temporary_folder_and_keep_the_previous_output() {
    let dir = TempDir::new().unwrap();
    let first = short_run(dir.path(), &[]);
    assert_eq!(first.status.code(), Some(0));
    let before = fs::read(dir.path().join("out/summary.json")).unwrap();
    for (sig, code) in [("INT", 130), ("TERM", 143)] {
        let mut child = long_run(dir.path());
        let tmp = wait_for_tmp(dir.path(), &mut child);
        send(&child, sig);
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "SIG{sig}: {stderr}");
        assert!(
            stderr.contains(&format!("interrupted by SIG{sig}"))
                && stderr.contains("removed the unfinished output folder"),
            "{stderr}"
        );
        assert!(!tmp.exists());
        assert_eq!(entries(dir.path()), vec!["out"], "SIG{sig}");
        assert_eq!(
            fs::read(dir.path().join("out/summary.json")).unwrap(),
            before
        );
    }
}

#[test]
fn a_sigkill_leftover_is_removed_by_the_next_run_which_says_so() {
    let dir = TempDir::new().unwrap();
    let mut child = long_run(dir.path());
    let tmp = wait_for_tmp(dir.path(), &mut child);
    send(&child, "KILL");
    child.wait().unwrap();
    assert!(tmp.is_dir(), "SIGKILL cannot be caught: the folder stays");
    let out = short_run(dir.path(), &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let name = tmp.file_name().unwrap().to_string_lossy().into_owned();
    assert!(
        stderr.contains("removed") && stderr.contains(&name),
        "{stderr}"
    );
    assert_eq!(entries(dir.path()), vec!["out"]);
}

#[test]
fn a_second_run_into_the_same_folder_is_refused_while_the_first_writes() {
    let dir = TempDir::new().unwrap();
    assert_eq!(short_run(dir.path(), &[]).status.code(), Some(0));
    let before = fs::read(dir.path().join("out/summary.json")).unwrap();
    let mut first = long_run(dir.path());
    let tmp = wait_for_tmp(dir.path(), &mut first);
    let second = short_run(dir.path(), &[]);
    let stderr = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("another flexarm process") && stderr.contains(&first.id().to_string()),
        "{stderr}"
    );
    assert!(tmp.is_dir(), "the first run's folder is left alone");
    assert_eq!(
        fs::read(dir.path().join("out/summary.json")).unwrap(),
        before
    );
    send(&first, "TERM");
    assert_eq!(first.wait_with_output().unwrap().status.code(), Some(143));
    // Once the first is gone, a run goes through.
    assert_eq!(short_run(dir.path(), &[]).status.code(), Some(0));
    assert_eq!(entries(dir.path()), vec!["out"]);
}

#[test]
fn replacing_the_output_never_leaves_it_missing() {
    let dir = TempDir::new().unwrap();
    assert_eq!(short_run(dir.path(), &[]).status.code(), Some(0));
    let summary = dir.path().join("out/summary.json");
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let watcher = {
        let (stop, summary) = (stop.clone(), summary.clone());
        std::thread::spawn(move || {
            let (mut polls, mut missing) = (0u64, 0u64);
            while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                polls += 1;
                if fs::metadata(&summary).is_err() {
                    missing += 1;
                }
            }
            (polls, missing)
        })
    };
    for m in ["2", "3", "4"] {
        let out = short_run(dir.path(), &["--set", &format!("payload.mass={m}")]);
        assert_eq!(out.status.code(), Some(0));
    }
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    let (polls, missing) = watcher.join().unwrap();
    assert!(polls > 100, "{polls}");
    assert_eq!(
        missing, 0,
        "out/summary.json was missing in {missing} of {polls} polls"
    );
    let s = fs::read_to_string(&summary).unwrap();
    assert!(s.contains("\"mass_kg\": 4.0"), "{s}");
    assert_eq!(entries(dir.path()), vec!["out"]);
}

#[test]
fn the_rename_fallback_replaces_and_its_cut_replacement_is_finished_by_the_next_run() {
    let dir = TempDir::new().unwrap();
    let fallback = ["--set", "payload.mass=2"];
    for _ in 0..2 {
        let out = flexarm(dir.path())
            .env("FLEXARM_OUT_NO_EXCHANGE", "1")
            .args(["run", "--quiet", "--out", "out"])
            .args([
                "--set",
                "simulation.end_time=0.05",
                "--set",
                "outputs.plots=false",
            ])
            .args(fallback)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0));
        assert_eq!(entries(dir.path()), vec!["out"]);
    }
    // A run killed between `out -> out.old-N` and `out.new-N -> out`: no `out` at all.
    let p = dir.path();
    fs::rename(p.join("out"), p.join("out.new-4000000")).unwrap();
    fs::create_dir(p.join("out.old-4000000")).unwrap();
    fs::write(p.join("out.old-4000000/summary.json"), "{}").unwrap();
    let out = flexarm(p)
        .args([
            "run",
            "--quiet",
            "--out",
            "out",
            "--set",
            "simulation.end_time=-1",
        ])
        .output()
        .unwrap();
    // Bad input is refused before the folder is looked at: nothing changes.
    assert_eq!(out.status.code(), Some(2));
    assert!(!p.join("out").exists());
    // A valid run first finishes the replacement (the latest complete result), then
    // replaces it in turn.
    let out = short_run(p, &["--set", "payload.mass=5"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.contains("restored") && stderr.contains("out.new-4000000"),
        "{stderr}"
    );
    assert!(
        stderr.contains("removed") && stderr.contains("out.old-4000000"),
        "{stderr}"
    );
    assert_eq!(entries(p), vec!["out"]);
}

#[test]
fn a_read_only_output_is_not_replaced() {
    let dir = TempDir::new().unwrap();
    assert_eq!(
        short_run(dir.path(), &["--set", "outputs.plots=true"])
            .status
            .code(),
        Some(0)
    );
    let plots = dir.path().join("out/plots");
    let mut perm = fs::metadata(&plots).unwrap().permissions();
    perm.set_readonly(true);
    fs::set_permissions(&plots, perm.clone()).unwrap();
    let before = fs::read(dir.path().join("out/summary.json")).unwrap();
    let out = short_run(dir.path(), &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("read-only") && stderr.contains("plots"),
        "{stderr}"
    );
    assert_eq!(
        fs::read(dir.path().join("out/summary.json")).unwrap(),
        before
    );
    assert_eq!(entries(dir.path()), vec!["out"]);
    #[allow(clippy::permissions_set_readonly_false)]
    perm.set_readonly(false);
    fs::set_permissions(&plots, perm).unwrap();
}

#[test]
fn an_input_inside_the_replaced_folder_is_refused() {
    let dir = TempDir::new().unwrap();
    assert_eq!(short_run(dir.path(), &[]).status.code(), Some(0));
    let table = dir.path().join("out/table.csv");
    fs::write(&table, "t,tau1,tau2\n0,0,0\n1,0,0\n").unwrap();
    let out = short_run(
        dir.path(),
        &[
            "--set",
            "model.kind=rr",
            "--set",
            "control.kind=open-loop",
            "--set",
            "control.torque_table=\"out/table.csv\"",
        ],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("control.torque_table")
            && stderr.contains("table.csv")
            && stderr.contains("inside --out"),
        "{stderr}"
    );
    assert!(table.is_file(), "the input was kept");
    assert_eq!(entries(dir.path()), vec!["out"]);
}

#[test]
fn sigint_during_a_study_removes_its_temporary_folder() {
    let dir = TempDir::new().unwrap();
    let mut child = flexarm(dir.path())
        .args([
            "study", "thesis", "--quick", "--quiet", "--jobs", "1", "--out", "out",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let tmp = wait_for_tmp(dir.path(), &mut child);
    send(&child, "INT");
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(
        stderr.contains("removed the unfinished output folder"),
        "{stderr}"
    );
    assert!(!tmp.exists());
    assert!(entries(dir.path()).is_empty());
}
