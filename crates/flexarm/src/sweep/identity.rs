//! `DIR/sweep.json`: what a sweep folder holds results of (the base scenario, the `--set`
//! list, the swept keys and their SPECs), and the checks that keep a rerun from mixing
//! results of different sweeps in one folder.
//!
//! The base scenario is identified by the SHA-256 of its resolved text without any swept
//! value (`Prepared::hash` of the point-free scenario, the same hash `flexarm run` writes
//! as `scenario_sha256`). A rerun must have the same hash, the same `--set`s (in any
//! order) and the same swept keys; its SPECs may differ (a grid may be extended or
//! refined), and `sweep.json` then records the latest SPECs.

use std::fs;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::grid::Grid;
use super::store::RESULTS;
use crate::error::CliError;
use crate::run::{prepare, sha256_hex};
use crate::scenario::{self, Loaded};

/// Name of the identity file in the sweep folder.
pub const SWEEP_JSON: &str = "sweep.json";

/// One swept key as recorded.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct VaryRecord {
    /// Dotted key path.
    pub key: String,
    /// SPEC as given.
    pub spec: String,
    /// Canonical values the SPEC expands to, in order.
    pub values: Vec<String>,
}

/// Contents of `sweep.json`.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct Identity {
    /// flexarm version that wrote the file.
    pub flexarm_version: String,
    /// The scenario file as given, or `default scenario`.
    pub scenario: String,
    /// SHA-256 (hex) of the resolved base scenario text (no swept value applied).
    pub base_scenario_sha256: String,
    /// False when the base scenario alone is not valid (only with the swept values): the
    /// hash is then that of its unchecked TOML form.
    pub base_valid: bool,
    /// The `--set KEY=VALUE` list, as given.
    pub sets: Vec<String>,
    /// The swept keys, slowest first.
    pub vary: Vec<VaryRecord>,
    /// Number of points of the grid.
    pub points: usize,
}

/// The base scenario of a sweep, loaded and (if possible) prepared.
pub struct Base {
    /// The loaded base scenario.
    pub loaded: Loaded,
    /// SHA-256 of its resolved text (see [`Identity::base_scenario_sha256`]).
    pub hash: String,
    /// The error of preparing it alone, if it is not valid without the swept values.
    pub error: Option<String>,
}

/// Loads the point-free base (errors are bad input) and hashes it.
pub fn base(file: Option<&Path>, sets: &[String]) -> Result<Base, CliError> {
    let loaded = scenario::load(file, sets)?;
    Ok(match prepare(loaded.clone()) {
        Ok(p) => Base {
            loaded,
            hash: p.hash,
            error: None,
        },
        Err(e) => {
            let text = toml::to_string(&loaded.scenario).unwrap_or_default();
            Base {
                hash: sha256_hex(&text),
                loaded,
                error: Some(e.message),
            }
        }
    })
}

impl Identity {
    /// The identity of a sweep of `grid` over `base` with `sets`.
    pub fn new(base: &Base, sets: &[String], grid: &Grid) -> Self {
        Self {
            flexarm_version: env!("CARGO_PKG_VERSION").into(),
            scenario: base.loaded.label.clone(),
            base_scenario_sha256: base.hash.clone(),
            base_valid: base.error.is_none(),
            sets: sets.to_vec(),
            vary: grid
                .varies
                .iter()
                .map(|v| VaryRecord {
                    key: v.key.clone(),
                    spec: v.spec.clone(),
                    values: v.values.iter().map(|x| x.canonical.clone()).collect(),
                })
                .collect(),
            points: grid.len(),
        }
    }

    /// As pretty JSON with a final newline.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default() + "\n"
    }

    /// Checks that a sweep recorded as `old` in `dir` may be resumed by this one.
    fn check_against(&self, old: &Identity, dir: &Path) -> Result<(), CliError> {
        let refuse = |what: String| {
            CliError::input(format!(
                "--out {}: {what}; not mixing results: use another --out, or rerun the \
                 original command",
                dir.display()
            ))
        };
        let sorted = |v: &[String]| {
            let mut v = v.to_vec();
            v.sort();
            v
        };
        if sorted(&old.sets) != sorted(&self.sets) {
            return Err(refuse(format!(
                "{SWEEP_JSON} records the sweep with --set [{}], this command has --set [{}]",
                old.sets.join(", "),
                self.sets.join(", ")
            )));
        }
        let keys = |i: &Identity| i.vary.iter().map(|v| v.key.clone()).collect::<Vec<_>>();
        if keys(old) != keys(self) {
            return Err(refuse(format!(
                "{SWEEP_JSON} records a sweep over [{}], this command varies [{}]",
                keys(old).join(", "),
                keys(self).join(", ")
            )));
        }
        if old.base_scenario_sha256 != self.base_scenario_sha256 {
            return Err(refuse(format!(
                "{SWEEP_JSON} records a sweep of another base scenario ({}, sha256 {}), \
                 this command's is {} (sha256 {})",
                old.scenario,
                short(&old.base_scenario_sha256),
                self.scenario,
                short(&self.base_scenario_sha256)
            )));
        }
        Ok(())
    }
}

fn short(hash: &str) -> &str {
    hash.get(..12).unwrap_or(hash)
}

/// Checks the `--out` folder before anything is written: it is absent, empty, or a sweep
/// folder (holds `results.csv` or `sweep.json`), and a recorded `sweep.json` matches `id`.
pub fn check_folder(dir: &Path, id: &Identity) -> Result<(), CliError> {
    let shown = dir.display();
    let Ok(meta) = fs::metadata(dir) else {
        return Ok(());
    };
    if !meta.is_dir() {
        return Err(CliError::input(format!(
            "--out {shown}: exists and is not a folder"
        )));
    }
    let empty = fs::read_dir(dir)
        .map(|mut d| d.next().is_none())
        .map_err(|e| CliError::input(format!("--out {shown}: cannot read the folder: {e}")))?;
    let json = dir.join(SWEEP_JSON);
    if !empty && !json.exists() && !dir.join(RESULTS).exists() {
        return Err(CliError::input(format!(
            "--out {shown}: folder exists and is not a flexarm sweep (no {RESULTS} or \
             {SWEEP_JSON}); choose another folder or empty it"
        )));
    }
    if !json.exists() {
        return Ok(());
    }
    let text = fs::read_to_string(&json)
        .map_err(|e| CliError::input(format!("--out {shown}: cannot read {SWEEP_JSON}: {e}")))?;
    let old: Identity = serde_json::from_str(&text).map_err(|e| {
        CliError::input(format!(
            "--out {shown}: {SWEEP_JSON} is not a flexarm sweep record ({e}); \
             choose another --out"
        ))
    })?;
    id.check_against(&old, dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn id(hash: &str, sets: &[&str], keys: &[&str]) -> Identity {
        Identity {
            flexarm_version: "0".into(),
            scenario: "default scenario".into(),
            base_scenario_sha256: hash.into(),
            base_valid: true,
            sets: sets.iter().map(|s| s.to_string()).collect(),
            vary: keys
                .iter()
                .map(|k| VaryRecord {
                    key: k.to_string(),
                    spec: "1,2".into(),
                    values: vec!["1".into(), "2".into()],
                })
                .collect(),
            points: 2,
        }
    }

    #[test]
    fn reruns_must_match_base_sets_and_keys() {
        let dir = Path::new("sw");
        let old = id("aa", &["a.b=1", "c.d=2"], &["payload.mass"]);
        let mut same = id("aa", &["c.d=2", "a.b=1"], &["payload.mass"]);
        same.vary[0].spec = "1:3:1".into();
        assert!(same.check_against(&old, dir).is_ok());
        let e = id("bb", &["a.b=1", "c.d=2"], &["payload.mass"])
            .check_against(&old, dir)
            .unwrap_err();
        assert!(e.message.contains("another base scenario"), "{e}");
        assert_eq!(e.code, 2);
        let e = id("aa", &["a.b=1"], &["payload.mass"])
            .check_against(&old, dir)
            .unwrap_err();
        assert!(e.message.contains("--set [a.b=1, c.d=2]"), "{e}");
        let e = id("aa", &["a.b=1", "c.d=2"], &["model.kind"])
            .check_against(&old, dir)
            .unwrap_err();
        assert!(e.message.contains("varies [model.kind]"), "{e}");
    }

    #[test]
    fn round_trips_through_json() {
        let a = id("aa", &["a.b=1"], &["payload.mass", "model.kind"]);
        let b: Identity = serde_json::from_str(&a.to_json()).unwrap();
        assert_eq!(a, b);
    }
}
