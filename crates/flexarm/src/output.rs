//! Atomic output folders: everything is written into a temporary sibling `DIR.tmp-<pid>`
//! and renamed over `DIR` only when complete, so `DIR` never holds a half-written run.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::CliError;

/// The file that marks a folder as a flexarm output (an existing folder without it is
/// never replaced).
pub const MARKER: &str = "summary.json";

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
}

impl OutputFolder {
    /// Checks `target` (the `--out` folder) and creates its temporary sibling.
    ///
    /// Every error here is bad input (exit code 2) and leaves nothing behind except
    /// missing parent folders that could be created.
    pub fn prepare(target: &Path) -> Result<Self, CliError> {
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
        }
        fs::create_dir_all(&parent).map_err(|e| {
            CliError::input(format!(
                "--out = {shown}: cannot create the parent folder {}: {e}",
                parent.display()
            ))
        })?;
        let tmp = parent.join(format!("{name}.tmp-{}", std::process::id()));
        if fs::symlink_metadata(&tmp).is_ok() {
            // A leftover of an earlier process with the same id.
            let _ = fs::remove_dir_all(&tmp);
        }
        fs::create_dir(&tmp).map_err(|e| {
            CliError::input(format!(
                "--out = {shown}: output folder not writable: cannot create {}: {e}",
                tmp.display()
            ))
        })?;
        Ok(Self {
            target: target.to_path_buf(),
            tmp,
            parent,
            name,
            done: false,
        })
    }

    /// The temporary folder the outputs are written into before [`commit`](Self::commit).
    pub fn staging(&self) -> &Path {
        &self.tmp
    }

    /// The final folder.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Writes one file into the temporary folder (exit code 1 on failure).
    pub fn write(&self, file: &str, bytes: &[u8]) -> Result<(), CliError> {
        let path = self.tmp.join(file);
        let io =
            |e: std::io::Error| CliError::failure(format!("cannot write {}: {e}", path.display()));
        let mut f = fs::File::create(&path).map_err(io)?;
        f.write_all(bytes).map_err(io)?;
        f.sync_all().map_err(io)?;
        Ok(())
    }

    /// Moves the complete temporary folder to the target, replacing an existing target
    /// only now (exit code 1 on failure; the temporary folder is then kept and named).
    pub fn commit(mut self) -> Result<(), CliError> {
        self.done = true;
        let keep = |what: String| {
            CliError::failure(format!(
                "{what}; the complete outputs are in {}",
                self.tmp.display()
            ))
        };
        if fs::symlink_metadata(&self.target).is_ok() {
            let old = self
                .parent
                .join(format!("{}.old-{}", self.name, std::process::id()));
            let _ = fs::remove_dir_all(&old);
            fs::rename(&self.target, &old).map_err(|e| {
                keep(format!(
                    "cannot move the previous {} aside: {e}",
                    self.target.display()
                ))
            })?;
            if let Err(e) = fs::rename(&self.tmp, &self.target) {
                let _ = fs::rename(&old, &self.target);
                return Err(keep(format!(
                    "cannot rename {} to {}: {e}",
                    self.tmp.display(),
                    self.target.display()
                )));
            }
            if let Err(e) = fs::remove_dir_all(&old) {
                eprintln!(
                    "flexarm: warning: could not remove the previous outputs {}: {e}",
                    old.display()
                );
            }
        } else {
            fs::rename(&self.tmp, &self.target).map_err(|e| {
                keep(format!(
                    "cannot rename {} to {}: {e}",
                    self.tmp.display(),
                    self.target.display()
                ))
            })?;
        }
        Ok(())
    }
}

impl Drop for OutputFolder {
    fn drop(&mut self) {
        if !self.done {
            let _ = fs::remove_dir_all(&self.tmp);
        }
    }
}
