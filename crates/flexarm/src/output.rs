//! Atomic output folders: everything is written into a temporary sibling `DIR.tmp-<pid>`
//! and put at `DIR` only when complete, so `DIR` never holds a half-written run and is
//! never missing while it is replaced ([`crate::out_dir`] has the renames, the locks and
//! the recovery of what an interrupted run left; [`crate::signals`] removes the temporary
//! folder on Ctrl-C or SIGTERM).

use std::cell::OnceCell;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::MutexGuard;

use crate::error::CliError;
use crate::out_dir::{self, DirLock};
use crate::signals;

pub use crate::out_dir::MARKER;

/// A run's output folder being written.
///
/// Dropping it without [`OutputFolder::commit`] removes the temporary folder.
#[derive(Debug)]
pub struct OutputFolder {
    target: PathBuf,
    tmp: PathBuf,
    parent: PathBuf,
    name: String,
    done: bool,
    /// The lock on the temporary folder: held while this process lives, it tells other
    /// runs the folder is not a leftover.
    _lock: DirLock,
    /// Interrupts wait while this is held: from the first file written until commit.
    writing: OnceCell<MutexGuard<'static, ()>>,
}

impl OutputFolder {
    /// Checks `target` (the `--out` folder) and creates its temporary sibling.
    ///
    /// Every error here is bad input (exit code 2) and leaves nothing behind except
    /// missing parent folders that could be created.
    ///
    /// Under the parent folder's lock it first cleans up what interrupted runs into the
    /// same `target` left (saying so on stderr, see [`out_dir::recover`]) and refuses
    /// (exit 2) while another live process writes into it.
    pub fn prepare(target: &Path) -> Result<Self, CliError> {
        signals::install();
        let shown = target.display();
        let name = target
            .file_name()
            .and_then(|n| n.to_str())
            .filter(|n| !n.is_empty() && *n != "." && *n != "..")
            .ok_or_else(|| {
                CliError::input(format!(
                    "--out = {shown}: must name a folder (not '.', '..' or a root), in UTF-8"
                ))
            })?
            .to_string();
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let parent_lock = DirLock::wait(&parent).ok();
        if parent_lock.is_some() {
            for line in out_dir::recover(&parent, &name, target)? {
                eprintln!("flexarm: {line}");
            }
        }
        if let Ok(meta) = fs::symlink_metadata(target) {
            if !meta.is_dir() {
                return Err(CliError::input(format!(
                    "--out = {shown}: exists and is not a folder (files and symlinks are not replaced)"
                )));
            }
            let empty = fs::read_dir(target)
                .map(|mut d| d.next().is_none())
                .map_err(|e| {
                    CliError::input(format!("--out = {shown}: cannot read the folder: {e}"))
                })?;
            if !empty && !target.join(MARKER).is_file() {
                return Err(CliError::input(format!(
                    "--out = {shown}: folder exists and is not a flexarm output (no {MARKER}); \
                     not replacing it: choose another folder or remove it"
                )));
            }
            if let Some(ro) = out_dir::read_only_entry(target) {
                return Err(CliError::input(format!(
                    "--out = {shown}: the existing output is marked read-only ({}): not \
                     replacing it: make it writable or choose another folder",
                    ro.display()
                )));
            }
        }
        fs::create_dir_all(&parent).map_err(|e| {
            CliError::input(format!(
                "--out = {shown}: cannot create the parent folder {}: {e}",
                parent.display()
            ))
        })?;
        // Created only now, so the parent's lock is taken here when it did not exist.
        let _parent_lock = match parent_lock {
            Some(l) => Some(l),
            None => DirLock::wait(&parent).ok(),
        };
        let tmp = out_dir::sibling(&parent, &name, "tmp", std::process::id());
        let not_writable = |e: std::io::Error| {
            CliError::input(format!(
                "--out = {shown}: output folder not writable: cannot create {}: {e}",
                tmp.display()
            ))
        };
        // A leftover of an earlier process with the same id (recovery removed it unless
        // the parent could not be locked).
        let _ = out_dir::remove(&tmp);
        fs::create_dir(&tmp).map_err(not_writable)?;
        signals::register(&tmp);
        let lock = match DirLock::try_take(&tmp) {
            Ok(Some(l)) => l,
            other => {
                let _ = fs::remove_dir_all(&tmp);
                signals::unregister(&tmp);
                return Err(not_writable(match other {
                    Err(e) => e,
                    _ => std::io::Error::other("locked by another process"),
                }));
            }
        };
        Ok(Self {
            target: target.to_path_buf(),
            tmp,
            parent,
            name,
            done: false,
            _lock: lock,
            writing: OnceCell::new(),
        })
    }

    /// The temporary folder the outputs are written into before [`commit`](Self::commit).
    ///
    /// From the first call on, an interrupt waits until the folder is committed or
    /// dropped (so it never removes a folder being filled); call it when the writing
    /// starts, not before a long computation.
    pub fn staging(&self) -> &Path {
        self.writing.get_or_init(signals::writing);
        &self.tmp
    }

    /// The final folder.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Writes one file into the temporary folder (exit code 1 on failure).
    pub fn write(&self, file: &str, bytes: &[u8]) -> Result<(), CliError> {
        write_synced(self.staging(), file, bytes)
    }

    /// Moves the complete temporary folder to the target, replacing an existing target
    /// only now and atomically where the platform allows ([`out_dir::replace`]); exit
    /// code 1 on failure, the temporary folder then kept and named.
    pub fn commit(mut self) -> Result<(), CliError> {
        let _writing = self.writing.take().unwrap_or_else(signals::writing);
        let _parent = DirLock::wait(&self.parent).ok();
        self.done = true;
        let r = out_dir::replace(&self.tmp, &self.target, &self.parent, &self.name);
        signals::unregister(&self.tmp);
        r.map_err(|e| {
            CliError::failure(format!(
                "cannot move {} to {}: {e}; the complete outputs are in {}",
                self.tmp.display(),
                self.target.display(),
                self.tmp.display()
            ))
        })
    }
}

impl Drop for OutputFolder {
    fn drop(&mut self) {
        if !self.done {
            let _ = fs::remove_dir_all(&self.tmp);
            signals::unregister(&self.tmp);
        }
    }
}

/// Writes `bytes` to `dir/file` and waits until they are on disk (exit code 1 on
/// failure): what [`OutputFolder::write`] does, for threads that only hold the staging
/// folder's path (the folder itself stays with the thread that commits it).
pub fn write_synced(dir: &Path, file: &str, bytes: &[u8]) -> Result<(), CliError> {
    let path = dir.join(file);
    let io = |e: std::io::Error| CliError::failure(format!("cannot write {}: {e}", path.display()));
    let mut f = fs::File::create(&path).map_err(io)?;
    f.write_all(bytes).map_err(io)?;
    f.sync_all().map_err(io)?;
    Ok(())
}
