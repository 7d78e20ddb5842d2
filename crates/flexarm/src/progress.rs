//! Progress on stderr: for one long run a spinner with the elapsed time, drawn from a
//! thread; for sweeps and studies a bar of runs done ([`runs_bar`]).
//!
//! The integrator reports no progress, so this is honest about what it knows: it appears
//! only after [`DELAY`] and shows the elapsed wall time. It is silent with `--quiet` and
//! when stderr is not a terminal (indicatif hides itself then).

use std::io::IsTerminal;
use std::sync::mpsc::{self, RecvTimeoutError, Sender};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A bar of `total` runs on stderr (runs done / total, a message, elapsed time and ETA),
/// for sweeps and studies; hidden with `quiet` or when stderr is not a terminal.
pub fn runs_bar(total: usize, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(
        "{bar:30} {pos}/{len} runs, {msg} [{elapsed_precise} elapsed, ETA {eta}]",
    ) {
        bar.set_style(style);
    }
    bar.enable_steady_tick(Duration::from_millis(250));
    bar
}

/// The spinner appears only for runs longer than this.
pub const DELAY: Duration = Duration::from_millis(1500);

/// A running spinner (or nothing); call [`Progress::finish`] when the run ends.
pub struct Progress {
    stop: Option<(Sender<()>, JoinHandle<()>)>,
}

impl Progress {
    /// Starts the spinner thread unless `quiet` or stderr is not a terminal.
    pub fn start(quiet: bool) -> Self {
        if quiet || !std::io::stderr().is_terminal() {
            return Self { stop: None };
        }
        let (tx, rx) = mpsc::channel::<()>();
        let started = Instant::now();
        let handle = std::thread::spawn(move || {
            if rx.recv_timeout(DELAY) != Err(RecvTimeoutError::Timeout) {
                return;
            }
            let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr())
                .with_elapsed(started.elapsed());
            if let Ok(style) = ProgressStyle::with_template("{spinner} simulating... {elapsed}") {
                bar.set_style(style);
            }
            bar.enable_steady_tick(Duration::from_millis(100));
            let _ = rx.recv();
            bar.finish_and_clear();
        });
        Self {
            stop: Some((tx, handle)),
        }
    }

    /// Stops and clears the spinner.
    pub fn finish(self) {
        if let Some((tx, handle)) = self.stop {
            let _ = tx.send(());
            let _ = handle.join();
        }
    }
}
