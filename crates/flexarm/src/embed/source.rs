//! Where a scenario comes from: the built-in default, a file, TOML text or a TOML table
//! held in memory (the keys of a scenario file), and overrides given as key and value.

use std::path::{Path, PathBuf};

use toml::{Table, Value};

use crate::error::CliError;
use crate::scenario::{self, Loaded};

/// How errors name a scenario given as TOML text.
pub const TEXT_LABEL: &str = "scenario text";
/// How errors name a scenario given as a table.
pub const TABLE_LABEL: &str = "scenario table";

/// A scenario's source.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// The built-in default scenario (`flexarm scenario`).
    Default,
    /// A scenario file, as `flexarm run FILE` reads it.
    File(PathBuf),
    /// The text of a scenario file (TOML); a relative `control.torque_table` is taken from
    /// the current folder.
    Text(String),
    /// The keys of a scenario file as a table; torque tables as for [`Source::Text`].
    Table(Table),
}

/// Loads `source` with `sets` (`KEY=VALUE`, as `--set` takes them) applied in order.
///
/// Errors are bad input (exit code 2) and read exactly as the command line's.
pub fn load(source: &Source, sets: &[String]) -> Result<Loaded, CliError> {
    match source {
        Source::Default => scenario::load(None, sets),
        Source::File(f) => scenario::load(Some(f), sets),
        Source::Text(text) => {
            let t = scenario::parse_text(text, TEXT_LABEL)?;
            scenario::load_table(&t, TEXT_LABEL.into(), Path::new("."), sets)
        }
        Source::Table(t) => scenario::load_table(t, TABLE_LABEL.into(), Path::new("."), sets),
    }
}

/// One override as `--set` takes it: `KEY=VALUE` with the value written as TOML.
pub fn set_text(key: &str, value: &Value) -> String {
    format!("{key}={value}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::prepare;

    #[test]
    fn text_table_and_file_resolve_alike() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/bang_bang.toml"
        );
        let text = std::fs::read_to_string(path).unwrap();
        let table: Table = toml::from_str(&text).unwrap();
        let sets = [set_text("simulation.end_time", &Value::Float(0.5))];
        let hash = |s: &Source| prepare(load(s, &sets).unwrap()).unwrap().hash;
        let h = hash(&Source::File(path.into()));
        assert_eq!(hash(&Source::Text(text)), h);
        assert_eq!(hash(&Source::Table(table)), h);
        assert_ne!(hash(&Source::Default), h);
    }

    #[test]
    fn errors_name_the_source_and_key() {
        let e = load(&Source::Text("[payload]\nmas = 1".into()), &[]).unwrap_err();
        assert_eq!(e.code, 2);
        assert!(
            e.message.starts_with("scenario text: payload.mas"),
            "{}",
            e.message
        );
        let e = load(&Source::Text("[payload".into()), &[]).unwrap_err();
        assert!(e.message.contains("malformed TOML"), "{}", e.message);
        let sets = [set_text("payload.mass", &Value::String("heavy".into()))];
        let e = load(&Source::Default, &sets).unwrap_err();
        assert!(e.message.contains("payload.mass"), "{}", e.message);
    }
}
