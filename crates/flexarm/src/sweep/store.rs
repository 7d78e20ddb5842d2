//! `DIR/results.csv`, written so that a kill at any moment loses at most the runs in
//! flight and never damages a finished row.
//!
//! - The file is opened once and locked (an advisory lock: a second sweep into the same
//!   folder is refused while one runs).
//! - Each finished run is appended as one `write_all` of its whole line, then `sync_data`,
//!   under a mutex, so rows never interleave and a row on disk is complete.
//! - On start, a trailing record without its final newline (a write cut by a kill or a
//!   full disk) is discarded by truncating the file to the end of the last complete record.
//! - At the end, the file is rewritten sorted in grid order into a temporary file that is
//!   renamed over it, so it is always either the old or the new complete file.

use std::fs::{self, File, OpenOptions};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::csv;
use crate::error::CliError;

/// Name of the results file in the sweep folder.
pub const RESULTS: &str = "results.csv";

/// Prefix of temporary files in the sweep folder (left only by a killed process).
const TMP_PREFIX: &str = ".tmp-";

/// An existing `results.csv`, opened, locked and checked; nothing has been written.
#[derive(Debug)]
pub struct Existing {
    file: File,
    /// The data rows (header excluded), each with the header's number of fields.
    rows: Vec<Vec<String>>,
    /// Bytes of complete records; the rest of the file is a cut record.
    complete_len: u64,
    /// File length.
    len: u64,
    /// False when the file is empty or holds only part of the header line.
    has_header: bool,
}

/// The open `results.csv` of a running sweep.
#[derive(Debug)]
pub struct Results {
    file: Mutex<File>,
    path: PathBuf,
}

/// What [`open`] found and did.
#[derive(Debug)]
pub struct Opened {
    /// The file, ready for [`Results::append`].
    pub results: Results,
    /// The rows already present (from earlier invocations).
    pub rows: Vec<Vec<String>>,
    /// Bytes of a cut last record that were discarded (0 when none).
    pub repaired_bytes: u64,
}

fn shown(dir: &Path) -> String {
    format!("--out {}: {RESULTS}", dir.display())
}

fn lock(file: &File, dir: &Path) -> Result<(), CliError> {
    match file.try_lock() {
        Ok(()) => Ok(()),
        Err(fs::TryLockError::WouldBlock) => Err(CliError::input(format!(
            "{} is in use by another flexarm sweep; wait for it to finish or choose another --out",
            shown(dir)
        ))),
        // A file system without locks: go on unlocked.
        Err(fs::TryLockError::Error(_)) => Ok(()),
    }
}

/// The swept keys of a header: the columns before `status`.
fn keys_of(header: &[String]) -> String {
    let n = header.iter().position(|h| h == "status").unwrap_or(0);
    format!("[{}]", header[..n].join(", "))
}

/// Locks `file` and checks its content against `header`.
fn check(mut file: File, dir: &Path, header: &[String]) -> Result<Existing, CliError> {
    lock(&file, dir)?;
    let mut bytes = Vec::new();
    file.read_to_end(&mut bytes)
        .map_err(|e| CliError::input(format!("{}: cannot read: {e}", shown(dir))))?;
    let text = String::from_utf8(bytes).map_err(|_| {
        CliError::input(format!(
            "{} is not UTF-8 text: not a flexarm results file; choose another --out",
            shown(dir)
        ))
    })?;
    let parsed = csv::parse(&text);
    let len = text.len() as u64;
    let mut records = parsed.records.into_iter();
    let Some(first) = records.next() else {
        // Empty, or a header line cut short: it may only be a prefix of ours.
        if !csv::line(header).starts_with(&text) {
            return Err(CliError::input(format!(
                "{} does not start with the header of a flexarm sweep; choose another --out",
                shown(dir)
            )));
        }
        return Ok(Existing {
            file,
            rows: Vec::new(),
            complete_len: 0,
            len,
            has_header: false,
        });
    };
    if first.fields != header {
        let (old, new) = (keys_of(&first.fields), keys_of(header));
        let why = if old != new {
            format!(
                "it holds a sweep over {old}, this command varies {new} (different --vary keys)"
            )
        } else {
            "its result columns differ from this flexarm's (written by another version?)".into()
        };
        return Err(CliError::input(format!(
            "{}: {why}; use another --out, or rerun the command that made it",
            shown(dir)
        )));
    }
    let mut rows = Vec::new();
    for r in records {
        if r.fields.len() != header.len() {
            return Err(CliError::input(format!(
                "{}, line {}: {} fields, expected {}: the file was edited or damaged; \
                 fix or delete that line to resume",
                shown(dir),
                r.line,
                r.fields.len(),
                header.len()
            )));
        }
        rows.push(r.fields);
    }
    Ok(Existing {
        file,
        rows,
        complete_len: parsed.complete_len as u64,
        len,
        has_header: true,
    })
}

/// Opens, locks and checks `DIR/results.csv` if it exists (bad input, exit 2, when it
/// belongs to another sweep or is damaged). Writes nothing.
pub fn inspect(dir: &Path, header: &[String]) -> Result<Option<Existing>, CliError> {
    let path = dir.join(RESULTS);
    if fs::symlink_metadata(&path).is_err() {
        return Ok(None);
    }
    let file = OpenOptions::new()
        .read(true)
        .append(true)
        .open(&path)
        .map_err(|e| CliError::input(format!("{}: cannot open: {e}", shown(dir))))?;
    check(file, dir, header).map(Some)
}

/// Writes `bytes` to `path` atomically: into a temporary sibling, synced, then renamed
/// over `path` (exit code 1 on failure).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("file");
    let tmp = dir.join(format!("{TMP_PREFIX}{}-{name}", std::process::id()));
    let io = |e: std::io::Error| CliError::failure(format!("cannot write {}: {e}", path.display()));
    let mut f = File::create(&tmp).map_err(io)?;
    f.write_all(bytes).map_err(io)?;
    f.sync_all().map_err(io)?;
    drop(f);
    fs::rename(&tmp, path).map_err(|e| {
        let _ = fs::remove_file(&tmp);
        io(e)
    })?;
    // Make the rename itself durable (best effort).
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// Removes temporary files a killed sweep left in `dir`.
pub fn remove_stale_temps(dir: &Path) {
    if let Ok(entries) = fs::read_dir(dir) {
        for e in entries.flatten() {
            if e.file_name().to_string_lossy().starts_with(TMP_PREFIX) {
                let _ = fs::remove_file(e.path());
            }
        }
    }
}

/// Creates the sweep folder and `results.csv` if needed, writes `sweep_json` as
/// `sweep.json` (atomically, when it differs), writes the header or discards a cut last
/// record, and returns the file ready for appending with the rows already present.
///
/// Called only after every check passed; `existing` is what [`inspect`] returned.
pub fn open(
    dir: &Path,
    existing: Option<Existing>,
    header: &[String],
    sweep_json: (&str, &str),
) -> Result<Opened, CliError> {
    let out =
        |e: std::io::Error| CliError::input(format!("--out {}: not writable: {e}", dir.display()));
    let mut ex = match existing {
        Some(ex) => ex,
        None => {
            fs::create_dir_all(dir).map_err(out)?;
            let file = OpenOptions::new()
                .read(true)
                .append(true)
                .create(true)
                .open(dir.join(RESULTS))
                .map_err(out)?;
            check(file, dir, header)?
        }
    };
    remove_stale_temps(dir);
    let io = |e: std::io::Error| {
        CliError::failure(format!("cannot write {}: {e}", dir.join(RESULTS).display()))
    };
    let (json_name, json) = sweep_json;
    let json_path = dir.join(json_name);
    if fs::read_to_string(&json_path).ok().as_deref() != Some(json) {
        write_atomic(&json_path, json.as_bytes())?;
    }
    let mut repaired_bytes = 0;
    if !ex.has_header {
        ex.file.set_len(0).map_err(io)?;
        ex.file
            .write_all(csv::line(header).as_bytes())
            .map_err(io)?;
        ex.file.sync_data().map_err(io)?;
    } else if ex.complete_len < ex.len {
        repaired_bytes = ex.len - ex.complete_len;
        ex.file.set_len(ex.complete_len).map_err(io)?;
        ex.file.sync_data().map_err(io)?;
    }
    Ok(Opened {
        results: Results {
            file: Mutex::new(ex.file),
            path: dir.join(RESULTS),
        },
        rows: ex.rows,
        repaired_bytes,
    })
}

impl Results {
    /// Appends one row: a single `write_all` of the whole line, then `sync_data`, under
    /// the file's mutex. The error names the file.
    pub fn append(&self, fields: &[String]) -> Result<(), String> {
        let line = csv::line(fields);
        let mut f = self.file.lock().unwrap_or_else(|p| p.into_inner());
        f.write_all(line.as_bytes())
            .and_then(|()| f.flush())
            .and_then(|()| f.sync_data())
            .map_err(|e| format!("cannot append to {}: {e}", self.path.display()))
    }

    /// Rewrites the file as `header` then `rows`, atomically (temporary file + rename).
    pub fn rewrite(&self, header: &[String], rows: &[Vec<String>]) -> Result<(), CliError> {
        let _guard = self.file.lock().unwrap_or_else(|p| p.into_inner());
        let mut text = csv::line(header);
        for r in rows {
            text += &csv::line(r);
        }
        write_atomic(&self.path, text.as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header() -> Vec<String> {
        ["payload.mass", "status", "failure_reason"]
            .map(String::from)
            .to_vec()
    }

    #[test]
    fn a_cut_last_record_is_truncated_on_open() {
        let dir = tempfile::TempDir::new().unwrap();
        let path = dir.path().join(RESULTS);
        let good = "payload.mass,status,failure_reason\n1,complete,\n2,failed,\"a, b\"\n";
        fs::write(&path, format!("{good}3,comp")).unwrap();
        let ex = inspect(dir.path(), &header()).unwrap();
        assert!(ex.is_some());
        // Checking wrote nothing.
        assert!(fs::read_to_string(&path).unwrap().ends_with("3,comp"));
        let o = open(dir.path(), ex, &header(), ("sweep.json", "{}\n")).unwrap();
        assert_eq!(o.repaired_bytes, 6);
        assert_eq!(o.rows.len(), 2);
        assert_eq!(o.rows[1], ["2", "failed", "a, b"]);
        assert_eq!(fs::read_to_string(&path).unwrap(), good);
        o.results
            .append(&["3".into(), "complete".into(), String::new()])
            .unwrap();
        assert!(fs::read_to_string(&path)
            .unwrap()
            .ends_with("\n3,complete,\n"));
        assert_eq!(
            fs::read_to_string(dir.path().join("sweep.json")).unwrap(),
            "{}\n"
        );
    }

    #[test]
    fn a_cut_header_is_rewritten_and_a_foreign_file_refused() {
        let dir = tempfile::TempDir::new().unwrap();
        let path = dir.path().join(RESULTS);
        fs::write(&path, "payload.mass,sta").unwrap();
        let ex = inspect(dir.path(), &header()).unwrap();
        let o = open(dir.path(), ex, &header(), ("sweep.json", "{}\n")).unwrap();
        assert!(o.rows.is_empty());
        drop(o);
        assert_eq!(fs::read_to_string(&path).unwrap(), csv::line(&header()));
        fs::write(&path, "hello").unwrap();
        let e = inspect(dir.path(), &header()).unwrap_err();
        assert_eq!(e.code, 2);
        assert!(e.message.contains("does not start with the header"), "{e}");
    }

    #[test]
    fn other_keys_and_damaged_rows_are_refused() {
        let dir = tempfile::TempDir::new().unwrap();
        let path = dir.path().join(RESULTS);
        fs::write(&path, "model.kind,status,failure_reason\nrr,complete,\n").unwrap();
        let e = inspect(dir.path(), &header()).unwrap_err();
        assert!(e.message.contains("different --vary keys"), "{e}");
        assert!(e.message.contains("[model.kind]"), "{e}");
        fs::write(&path, "payload.mass,status,failure_reason\n1,complete\n").unwrap();
        let e = inspect(dir.path(), &header()).unwrap_err();
        assert!(e.message.contains("line 2: 2 fields, expected 3"), "{e}");
    }

    #[test]
    fn rewrite_replaces_the_file_and_leaves_no_temporary() {
        let dir = tempfile::TempDir::new().unwrap();
        let o = open(dir.path(), None, &header(), ("sweep.json", "{}\n")).unwrap();
        let rows = vec![["1", "complete", ""].map(String::from).to_vec()];
        o.results.rewrite(&header(), &rows).unwrap();
        let text = fs::read_to_string(dir.path().join(RESULTS)).unwrap();
        assert_eq!(text, "payload.mass,status,failure_reason\n1,complete,\n");
        let names: Vec<String> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(
            names.iter().all(|n| !n.starts_with(TMP_PREFIX)),
            "{names:?}"
        );
    }
}
