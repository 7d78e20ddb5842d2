//! Interrupts: SIGINT, SIGTERM and SIGHUP stop a run, remove its unfinished output folder
//! and exit with 128 + the signal number (130, 143, 129), saying what was removed.
//!
//! The handler is a thread of its own, fed by `signal-hook` (a maintained crate that
//! installs the async-signal-safe part and hands signal numbers to ordinary code), so the
//! clean-up runs as normal Rust. Two locks keep it from racing the writer:
//!
//! * the folders to remove are [`register`]ed while they exist;
//! * [`writing`] is held from the first file written into a folder until it is committed
//!   or dropped; the handler waits for it, so it never removes a folder that another
//!   thread is filling, and never interrupts the final renames. A signal that arrives
//!   while outputs are being written therefore takes effect once they are (seconds at
//!   most).
//!
//! A SIGKILL cannot be caught: its leftovers are removed by the next run into the same
//! place (see [`crate::out_dir`]).

use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, Once};

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};

/// Unfinished folders to remove on an interrupt.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// Held while outputs are written and committed.
static WRITING: Mutex<()> = Mutex::new(());
static INSTALL: Once = Once::new();

/// Name of a signal the handler catches.
pub fn signal_name(sig: i32) -> &'static str {
    match sig {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        SIGHUP => "SIGHUP",
        _ => "a signal",
    }
}

fn lock<T>(m: &'static Mutex<T>) -> MutexGuard<'static, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// Installs the handler (once per process; later calls do nothing). If it cannot be
/// installed the default behaviour stays (the process dies; the next run cleans up).
pub fn install() {
    INSTALL.call_once(|| {
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
        else {
            return;
        };
        let spawned = std::thread::Builder::new()
            .name("flexarm-signals".into())
            .spawn(move || {
                if let Some(sig) = signals.forever().next() {
                    stop(sig);
                }
            });
        if spawned.is_err() {
            eprintln!("flexarm: warning: cannot watch for interrupts; Ctrl-C may leave a *.tmp-* folder, removed by the next run");
        }
    });
}

/// Removes every registered folder, says so and exits with `128 + sig`.
fn stop(sig: i32) -> ! {
    let _writing = lock(&WRITING);
    let pending = lock(&PENDING);
    let name = signal_name(sig);
    if pending.is_empty() {
        eprintln!("flexarm: interrupted by {name}; no unfinished output to remove");
    }
    for dir in pending.iter() {
        match std::fs::remove_dir_all(dir) {
            Ok(()) => eprintln!(
                "flexarm: interrupted by {name}: removed the unfinished output folder {}; \
                 the previous outputs (if any) are unchanged",
                dir.display()
            ),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => eprintln!(
                "flexarm: interrupted by {name}: could not remove {}: {e}; the next run \
                 into the same folder removes it",
                dir.display()
            ),
        }
    }
    std::process::exit(128 + sig)
}

/// Registers `dir` for removal on an interrupt.
pub fn register(dir: &Path) {
    lock(&PENDING).push(dir.to_path_buf());
}

/// Forgets `dir` (committed, or removed by its owner).
pub fn unregister(dir: &Path) {
    lock(&PENDING).retain(|d| d != dir);
}

/// Holds off interrupts while outputs are being written (until the guard is dropped).
pub fn writing() -> MutexGuard<'static, ()> {
    lock(&WRITING)
}
