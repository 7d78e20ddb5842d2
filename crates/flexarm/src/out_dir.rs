//! The file-system side of output folders: sibling names, locks, atomic replacement and
//! recovery of what an interrupted run left.
//!
//! A run into `DIR` writes into `DIR.tmp-<pid>`, which it holds an exclusive `flock` on
//! for its whole life (the lock goes with the process, even on SIGKILL). So a sibling
//! `DIR.tmp-*`, `DIR.new-*` or `DIR.old-*` whose lock can be taken is a leftover of a
//! process that is gone; one whose lock cannot be taken belongs to a live run.
//!
//! Replacing `DIR` is one `renameat2(RENAME_EXCHANGE)` on Linux: at every moment `DIR` is
//! either the old or the new complete result. Where the file system cannot exchange
//! (the call fails with EINVAL, ENOSYS or EOPNOTSUPP) or off Linux, the fallback is
//! three renames, `tmp -> DIR.new-<pid>` (now known complete), `DIR -> DIR.old-<pid>`,
//! `DIR.new-<pid> -> DIR`; a run killed in between leaves `DIR.new-*` and the next run
//! finishes the replacement ([`recover`]): the last complete result ends up at `DIR`.
//!
//! Two runs into one `DIR` at once: the parent folder's lock is taken while leftovers are
//! inspected, the temporary folder created, and while committing; a run that finds a live
//! sibling refuses to start (exit 2, naming the other process), so one wins and the other
//! writes nothing.

use std::fs::{self, File};
use std::path::{Path, PathBuf};

use crate::error::CliError;

/// The file that marks a folder as a flexarm output (an existing folder without it is
/// never replaced).
pub const MARKER: &str = "summary.json";

/// The three kinds of sibling a run may leave beside `DIR`.
pub const KINDS: [&str; 3] = ["tmp", "new", "old"];

/// `DIR.<kind>-<pid>` beside `DIR`.
pub fn sibling(parent: &Path, name: &str, kind: &str, pid: u32) -> PathBuf {
    parent.join(format!("{name}.{kind}-{pid}"))
}

/// The kind and pid of a sibling's file name, if it is one of `name`.
pub fn parse_sibling(name: &str, file: &str) -> Option<(&'static str, u32)> {
    let rest = file.strip_prefix(name)?.strip_prefix('.')?;
    KINDS.iter().find_map(|k| {
        let pid = rest.strip_prefix(k)?.strip_prefix('-')?;
        (!pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()))
            .then(|| pid.parse().ok())
            .flatten()
            .map(|p| (*k, p))
    })
}

/// An exclusive lock on a folder (released when dropped or when the process ends).
#[derive(Debug)]
pub struct DirLock {
    _file: File,
}

impl DirLock {
    /// Waits for the lock on `dir`.
    pub fn wait(dir: &Path) -> std::io::Result<Self> {
        let f = File::open(dir)?;
        f.lock()?;
        Ok(Self { _file: f })
    }

    /// The lock on `dir` if no other process holds it; `Ok(None)` if one does.
    pub fn try_take(dir: &Path) -> std::io::Result<Option<Self>> {
        let f = File::open(dir)?;
        match f.try_lock() {
            Ok(()) => Ok(Some(Self { _file: f })),
            Err(fs::TryLockError::WouldBlock) => Ok(None),
            Err(fs::TryLockError::Error(e)) => Err(e),
        }
    }
}

/// Files only flexarm's outputs hold.
const OURS: [&str; 4] = [
    "summary.json",
    "timeseries.csv",
    "scenario.toml",
    "report.md",
];

/// Whether a sibling is a flexarm folder (so a user's `DIR.old-2023` backup is never
/// touched): a complete one (`new`, `old`) holds `summary.json`; an unfinished one (`tmp`)
/// is empty or holds one of the files only flexarm writes.
fn looks_like_ours(path: &Path, kind: &str) -> bool {
    if kind != "tmp" {
        return path.join(MARKER).is_file();
    }
    let Ok(mut d) = fs::read_dir(path) else {
        return false;
    };
    let mut empty = true;
    let ours = d.any(|e| {
        empty = false;
        e.is_ok_and(|e| OURS.iter().any(|f| e.file_name() == *f))
    });
    ours || empty
}

/// A leftover sibling of `DIR`.
#[derive(Debug)]
struct Leftover {
    path: PathBuf,
    kind: &'static str,
    _lock: DirLock,
}

/// Siblings of `name` in `parent` left by processes that are gone; an error (exit 2) if a
/// live process is writing one.
fn leftovers(parent: &Path, name: &str) -> Result<Vec<Leftover>, CliError> {
    let mut found = Vec::new();
    let Ok(dir) = fs::read_dir(parent) else {
        return Ok(found);
    };
    for e in dir.flatten() {
        let file = e.file_name();
        let Some((kind, pid)) = file.to_str().and_then(|f| parse_sibling(name, f)) else {
            continue;
        };
        let path = e.path();
        if !e.file_type().is_ok_and(|t| t.is_dir()) || !looks_like_ours(&path, kind) {
            continue;
        }
        match DirLock::try_take(&path) {
            Ok(Some(lock)) => found.push(Leftover {
                path,
                kind,
                _lock: lock,
            }),
            Ok(None) => {
                return Err(CliError::input(format!(
                    "--out = {}: another flexarm process (pid {pid}) is writing it ({}); \
                     not starting a second run into the same folder: wait for it or choose \
                     another --out",
                    parent.join(name).display(),
                    path.display()
                )))
            }
            Err(_) => {}
        }
    }
    found.sort_by(|a, b| a.path.cmp(&b.path));
    Ok(found)
}

/// Removes `dir`, treating "already gone" as done.
pub fn remove(dir: &Path) -> std::io::Result<()> {
    match fs::remove_dir_all(dir) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(e),
        _ => Ok(()),
    }
}

/// Cleans up after interrupted runs into `target` (`parent/name`) and returns what was
/// done, one line each, for stderr. The caller holds the parent's lock.
///
/// * a leftover `DIR.new-*` is a complete result whose replacement was cut short: it
///   becomes `DIR` (the previous `DIR`, if any, is removed);
/// * without one, when `DIR` is missing, a leftover `DIR.old-*` (the previous complete
///   result) is put back;
/// * every other leftover (`DIR.tmp-*`: unfinished; `DIR.old-*` once `DIR` exists) is
///   removed.
///
/// Fails (exit 2) when a live process writes a sibling.
pub fn recover(parent: &Path, name: &str, target: &Path) -> Result<Vec<String>, CliError> {
    let mut said = Vec::new();
    let mut rest = leftovers(parent, name)?;
    let pick = |rest: &mut Vec<Leftover>, kind: &str| {
        rest.iter()
            .rposition(|l| l.kind == kind)
            .map(|i| rest.remove(i))
    };
    let restore = pick(&mut rest, "new").or_else(|| {
        if fs::symlink_metadata(target).is_err() {
            pick(&mut rest, "old")
        } else {
            None
        }
    });
    if let Some(l) = restore {
        let shown = l.path.display().to_string();
        match replace(&l.path, target, parent, name) {
            Ok(()) => said.push(format!(
                "restored {} from {shown}, the last complete result of an interrupted run",
                target.display()
            )),
            Err(e) => said.push(format!(
                "could not restore {} from {shown}: {e}",
                target.display()
            )),
        }
    }
    for l in rest {
        let what = if l.kind == "tmp" {
            "an unfinished output folder"
        } else {
            "a superseded output folder"
        };
        match remove(&l.path) {
            Ok(()) => said.push(format!(
                "removed {}, {what} left by an interrupted run",
                l.path.display()
            )),
            Err(e) => said.push(format!(
                "could not remove {}, {what} left by an interrupted run: {e}",
                l.path.display()
            )),
        }
    }
    Ok(said)
}

/// Whether the exchange is not available here (so the fallback is used).
#[cfg(target_os = "linux")]
fn unsupported(e: &rustix::io::Errno) -> bool {
    use rustix::io::Errno;
    [Errno::INVAL, Errno::NOSYS, Errno::OPNOTSUPP].contains(e)
}

/// Swaps `a` and `b` atomically; `Ok(false)` when the platform cannot.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path, allowed: bool) -> std::io::Result<bool> {
    use rustix::fs::{renameat_with, RenameFlags, CWD};
    if !allowed || std::env::var_os(FALLBACK_ENV).is_some() {
        return Ok(false);
    }
    match renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE) {
        Ok(()) => Ok(true),
        Err(e) if unsupported(&e) => Ok(false),
        Err(e) => Err(e.into()),
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(_: &Path, _: &Path, _: bool) -> std::io::Result<bool> {
    Ok(false)
}

/// Set (to anything) to use the three-rename fallback even where the exchange works:
/// how the tests exercise the fallback and its recovery.
pub const FALLBACK_ENV: &str = "FLEXARM_OUT_NO_EXCHANGE";

/// Puts the complete folder `src` at `target` (`parent/name`), replacing what is there,
/// such that `target` is always the old or the new result (see the module docs). The
/// previous result is removed; failing that, a warning is printed and the next run
/// removes it. The caller holds the parent's lock.
pub fn replace(src: &Path, target: &Path, parent: &Path, name: &str) -> std::io::Result<()> {
    replace_with(src, target, parent, name, true)
}

/// [`replace`], with the exchange allowed or not (the fallback).
fn replace_with(
    src: &Path,
    target: &Path,
    parent: &Path,
    name: &str,
    allow_exchange: bool,
) -> std::io::Result<()> {
    if fs::symlink_metadata(target).is_err() {
        return fs::rename(src, target);
    }
    let pid = std::process::id();
    let old = if exchange(src, target, allow_exchange)? {
        src.to_path_buf()
    } else {
        let new = sibling(parent, name, "new", pid);
        let old = sibling(parent, name, "old", pid);
        if src != new {
            fs::rename(src, &new)?;
        }
        fs::rename(target, &old)?;
        if let Err(e) = fs::rename(&new, target) {
            let _ = fs::rename(&old, target);
            return Err(e);
        }
        old
    };
    if let Err(e) = remove(&old) {
        eprintln!(
            "flexarm: warning: could not remove the previous outputs, now at {}: {e}; \
             the next run into {} removes them",
            old.display(),
            target.display()
        );
    }
    Ok(())
}

/// The first read-only entry (folder or file) of the output folder `dir`, if any: such a
/// folder is not replaced (its owner marked it so; removing it would fail half-way).
pub fn read_only_entry(dir: &Path) -> Option<PathBuf> {
    let meta = fs::symlink_metadata(dir).ok()?;
    if meta.permissions().readonly() {
        return Some(dir.to_path_buf());
    }
    if !meta.is_dir() {
        return None;
    }
    fs::read_dir(dir)
        .ok()?
        .flatten()
        .find_map(|e| read_only_entry(&e.path()))
}

/// Whether `inner` lies inside `dir` (both resolved through symlinks; false when either
/// does not exist).
pub fn is_inside(inner: &Path, dir: &Path) -> bool {
    match (fs::canonicalize(inner), fs::canonicalize(dir)) {
        (Ok(i), Ok(d)) => i.starts_with(d),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sibling_names_round_trip_and_others_are_ignored() {
        let p = sibling(Path::new("x"), "run", "tmp", 42);
        let f = p.file_name().unwrap().to_str().unwrap();
        assert_eq!(parse_sibling("run", f), Some(("tmp", 42)));
        assert_eq!(parse_sibling("run", "run.old-7"), Some(("old", 7)));
        assert_eq!(parse_sibling("run", "run.new-7"), Some(("new", 7)));
        for other in [
            "run",
            "run.tmp-",
            "run.tmp-4x",
            "runs.tmp-4",
            "run.bak-4",
            "run2.tmp-1",
        ] {
            assert_eq!(parse_sibling("run", other), None, "{other}");
        }
    }

    #[test]
    fn replace_keeps_target_whole_with_and_without_exchange() {
        let d = tempfile::TempDir::new().unwrap();
        let (parent, target) = (d.path(), d.path().join("out"));
        for round in 0..3 {
            let src = parent.join(format!("src{round}"));
            fs::create_dir(&src).unwrap();
            fs::write(src.join("v"), round.to_string()).unwrap();
            replace(&src, &target, parent, "out").unwrap();
            assert_eq!(
                fs::read_to_string(target.join("v")).unwrap(),
                round.to_string()
            );
            let mut names: Vec<_> = fs::read_dir(parent)
                .unwrap()
                .map(|e| e.unwrap().file_name())
                .collect();
            names.sort();
            assert_eq!(names, vec!["out"], "round {round}");
        }
    }

    /// Replaces `out` `rounds` times while another thread polls `out/v`; returns how
    /// many polls found it missing.
    fn missing_while_replacing(allow_exchange: bool, rounds: usize) -> usize {
        use std::sync::atomic::{AtomicBool, Ordering};
        let d = tempfile::TempDir::new().unwrap();
        let (parent, target) = (d.path().to_path_buf(), d.path().join("out"));
        fs::create_dir(&target).unwrap();
        fs::write(target.join("v"), "0").unwrap();
        let stop = std::sync::Arc::new(AtomicBool::new(false));
        let watch = {
            let (stop, v) = (stop.clone(), target.join("v"));
            std::thread::spawn(move || {
                let mut missing = 0;
                while !stop.load(Ordering::Relaxed) {
                    missing += usize::from(fs::metadata(&v).is_err());
                }
                missing
            })
        };
        for round in 0..rounds {
            let src = parent.join("src");
            fs::create_dir(&src).unwrap();
            fs::write(src.join("v"), round.to_string()).unwrap();
            replace_with(&src, &target, &parent, "out", allow_exchange).unwrap();
            if round % 64 == 0 {
                // Give the watcher a time slice on a busy machine.
                std::thread::yield_now();
            }
        }
        stop.store(true, Ordering::Relaxed);
        watch.join().unwrap()
    }

    #[test]
    #[cfg(target_os = "linux")]
    fn the_exchange_never_leaves_the_target_missing_unlike_two_renames() {
        assert_eq!(missing_while_replacing(true, 400), 0);
        // The check can fail: with plain renames the gap is seen (tried until it is).
        let seen = (0..20).any(|_| missing_while_replacing(false, 200) > 0);
        assert!(seen, "the watcher never saw the fallback's gap");
    }

    #[test]
    fn recovery_finishes_a_cut_fallback_replacement() {
        let d = tempfile::TempDir::new().unwrap();
        let (parent, target) = (d.path(), d.path().join("out"));
        // Killed after `out -> out.old-1`, before `out.new-1 -> out`.
        for (kind, v) in [("old", "previous"), ("new", "latest"), ("tmp", "half")] {
            let p = sibling(parent, "out", kind, 1);
            fs::create_dir(&p).unwrap();
            fs::write(p.join("summary.json"), v).unwrap();
        }
        // A user's folder that merely has such a name is left alone.
        let mine = parent.join("out.old-2023");
        fs::create_dir(&mine).unwrap();
        fs::write(mine.join("notes.txt"), "keep").unwrap();
        let said = recover(parent, "out", &target).unwrap();
        assert_eq!(
            fs::read_to_string(target.join("summary.json")).unwrap(),
            "latest"
        );
        assert_eq!(said.len(), 3, "{said:?}");
        assert_eq!(fs::read_dir(parent).unwrap().count(), 2, "{said:?}");
        assert!(mine.join("notes.txt").is_file());
        // Only the previous result survived: it is put back.
        let p = sibling(parent, "out", "old", 2);
        fs::remove_dir_all(&target).unwrap();
        fs::create_dir(&p).unwrap();
        fs::write(p.join("summary.json"), "previous").unwrap();
        recover(parent, "out", &target).unwrap();
        assert!(target.is_dir() && !p.exists());
    }

    #[test]
    fn a_locked_sibling_is_a_live_run() {
        let d = tempfile::TempDir::new().unwrap();
        let p = sibling(d.path(), "out", "tmp", 1);
        fs::create_dir(&p).unwrap();
        // A lock held through another open file description counts as another process's.
        let _held = DirLock::wait(&p).unwrap();
        let e = recover(d.path(), "out", &d.path().join("out")).unwrap_err();
        assert_eq!(e.code, 2);
        assert!(e.message.contains("pid 1"), "{}", e.message);
        assert!(p.exists());
    }
}
