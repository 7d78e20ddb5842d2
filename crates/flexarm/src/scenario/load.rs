//! Reading a scenario: preset, then the file, then each `--set`, giving a complete
//! [`Scenario`] (not yet checked; see [`super::build()`]).

use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::{Table, Value};

use super::merge::{merge, parse_set};
use super::Scenario;
use crate::error::CliError;
use flexarm_core::params::presets;

/// A scenario read from a file (or the built-in default) with its `--set`s applied.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The complete scenario.
    pub scenario: Scenario,
    /// How errors name the source: the file as given, or `default scenario`.
    pub label: String,
    /// Key paths given by `--set`, in order.
    pub set_keys: Vec<String>,
}

impl Loaded {
    /// The label of `key`: `--set` when a `--set` gave it, else the file.
    pub fn source_of(&self, key: &str) -> String {
        if self.set_keys.iter().any(|k| k == key) {
            format!("{} (--set)", self.label)
        } else {
            self.label.clone()
        }
    }
}

fn bad(label: &str, msg: impl std::fmt::Display) -> CliError {
    CliError::input(format!("{label}: {msg}"))
}

/// Reads `file` (or the built-in default scenario) and applies `sets` (`KEY=VALUE`).
///
/// Errors are bad input (exit code 2) naming the file, the key path and the value.
pub fn load(file: Option<&Path>, sets: &[String]) -> Result<Loaded, CliError> {
    let label = file.map_or("default scenario".to_string(), |f| f.display().to_string());
    let user: Table = match file {
        None => Table::new(),
        Some(f) => {
            let text = std::fs::read_to_string(f)
                .map_err(|e| bad(&label, format!("cannot read the scenario file: {e}")))?;
            parse_text(&text, &label)?
        }
    };
    let dir = file
        .and_then(Path::parent)
        .filter(|d| !d.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    load_table(&user, label, &dir, sets)
}

/// Parses scenario text (TOML) into a table; `label` names the source in the error.
pub fn parse_text(text: &str, label: &str) -> Result<Table, CliError> {
    toml::from_str(text)
        .map_err(|e| bad(label, format!("malformed TOML: {}", e.to_string().trim())))
}

/// Longest simulated time (s) for which `outputs.animation` is on by default.
pub const ANIMATION_DEFAULT_MAX_S: f64 = 20.0;

/// [`load`] of a scenario already read as a table `user` (the keys of a scenario file):
/// `label` names it in errors, a relative `control.torque_table` is taken from `dir`.
pub fn load_table(
    user: &Table,
    label: String,
    dir: &Path,
    sets: &[String],
) -> Result<Loaded, CliError> {
    let mut overlays = Vec::with_capacity(sets.len());
    let mut set_keys = Vec::with_capacity(sets.len());
    for s in sets {
        let (key, t) = parse_set(s).map_err(CliError::input)?;
        set_keys.push(key);
        overlays.push((s, t));
    }
    let preset_of = |t: &Table, who: &str| -> Result<Option<String>, CliError> {
        match t.get("preset") {
            None => Ok(None),
            Some(Value::String(p)) => Ok(Some(p.clone())),
            Some(v) => Err(bad(who, format!("preset = {v}: must be a string"))),
        }
    };
    let mut preset = preset_of(user, &label)?.unwrap_or_else(|| "thesis".into());
    for (s, t) in &overlays {
        if let Some(p) = preset_of(t, &format!("--set {s}"))? {
            preset = p;
        }
    }
    let base = Scenario::preset(&preset).ok_or_else(|| {
        bad(
            &label,
            format!(
                "preset = \"{preset}\": allowed are {}",
                presets::NAMES.join(", ")
            ),
        )
    })?;
    let mut table =
        Table::try_from(&base).map_err(|e| CliError::failure(format!("preset table: {e}")))?;
    if let Some(Value::Table(init)) = table.get_mut("initial") {
        init.remove("joints_deg");
    }
    if let Some(Value::Table(out)) = table.get_mut("outputs") {
        out.remove("animation"); // its default depends on the run's length, below
    }
    merge(&mut table, user, "").map_err(|e| bad(&label, e))?;
    for (s, t) in &overlays {
        merge(&mut table, t, "").map_err(|e| bad(&format!("--set {s}"), e))?;
    }
    let start = table
        .get("trajectory")
        .and_then(|t| t.get("start_deg"))
        .cloned();
    if let (Some(Value::Table(init)), Some(start)) = (table.get_mut("initial"), start) {
        init.entry("joints_deg").or_insert(start);
    }
    let end_time = table
        .get("simulation")
        .and_then(|t| t.get("end_time"))
        .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)));
    if let (Some(Value::Table(out)), Some(end)) = (table.get_mut("outputs"), end_time) {
        out.entry("animation")
            .or_insert(Value::Boolean(end <= ANIMATION_DEFAULT_MAX_S));
    }
    let mut scenario = Scenario::deserialize(Value::Table(table))
        .map_err(|e| bad(&label, e.to_string().trim()))?;
    let tt = &mut scenario.control.torque_table;
    if !tt.is_empty() {
        let p = PathBuf::from(&*tt);
        let joined = if p.is_relative() && !set_keys.iter().any(|k| k == "control.torque_table") {
            dir.join(p)
        } else {
            p
        };
        let abs = std::path::absolute(&joined).unwrap_or(joined);
        *tt = abs.display().to_string();
    }
    Ok(Loaded {
        scenario,
        label,
        set_keys,
    })
}

#[cfg(test)]
mod tests {
    use super::{load, ANIMATION_DEFAULT_MAX_S};

    fn animation(sets: &[&str]) -> bool {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        load(None, &sets).unwrap().scenario.outputs.animation
    }

    #[test]
    fn the_animation_is_on_by_default_only_for_runs_up_to_20_s() {
        assert_eq!(ANIMATION_DEFAULT_MAX_S, 20.0);
        assert!(animation(&[]), "the 4 s default job animates");
        assert!(animation(&["simulation.end_time=20"]));
        assert!(!animation(&["simulation.end_time=20.5"]));
        assert!(
            !animation(&["simulation.end_time=30"]),
            "an integer end time counts too"
        );
        assert!(animation(&[
            "simulation.end_time=30",
            "outputs.animation=true"
        ]));
        assert!(!animation(&["outputs.animation=false"]));
    }
}
