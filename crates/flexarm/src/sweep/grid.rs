//! The grid of a sweep: the cartesian product of the `--vary` values (the first key varies
//! slowest), its checks against each other and against `--set`, the check of every
//! point's scenario before any run starts, and grid order for sorting rows.

use std::cmp::Ordering;
use std::collections::HashSet;
use std::path::Path;

use rayon::prelude::*;

use super::spec::Vary;
use crate::error::CliError;
use crate::run::prepare;
use crate::scenario::{self, Loaded, KEYS};

/// Most points a sweep may have.
pub const MAX_POINTS: usize = 100_000;

/// The swept keys and their values.
#[derive(Clone, Debug)]
pub struct Grid {
    /// One entry per `--vary`, in command-line order.
    pub varies: Vec<Vary>,
}

/// One point of the grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Position in grid order (0-based).
    pub index: usize,
    /// Canonical value of each swept key (the key columns of its row).
    pub values: Vec<String>,
    /// The `--set` list of its scenario: the command's `--set`s, then one per swept key.
    pub sets: Vec<String>,
}

/// The key of a `--set KEY=VALUE` (the text before `=`, trimmed).
fn set_key(s: &str) -> &str {
    s.split_once('=').map_or(s, |(k, _)| k).trim()
}

/// Whether `a` and `b` name the same key or one is a table holding the other.
fn overlaps(a: &str, b: &str) -> bool {
    let within = |x: &str, y: &str| x.strip_prefix(y).is_some_and(|r| r.starts_with('.'));
    a == b || within(a, b) || within(b, a)
}

/// Checks that `key` is a key or a table of the scenario schema.
fn check_key(v: &Vary) -> Result<(), CliError> {
    let key = v.key.as_str();
    let known = KEYS
        .iter()
        .any(|k| k.path == key || k.path.strip_prefix(key).is_some_and(|r| r.starts_with('.')));
    if known {
        return Ok(());
    }
    let section = key.split('.').next().unwrap_or(key);
    let mut near: Vec<&str> = KEYS
        .iter()
        .filter(|k| k.path.split('.').next() == Some(section))
        .map(|k| k.path)
        .collect();
    if near.is_empty() {
        near = KEYS.iter().map(|k| k.path).collect();
    }
    Err(CliError::input(format!(
        "--vary {}: unknown key {key} (allowed: {}; see docs/scenarios.md)",
        v.arg,
        near.join(", ")
    )))
}

impl Grid {
    /// Checks the `--vary` list against itself and against `sets` (bad input, exit 2):
    /// at least one, known keys, no key twice or inside another, none also given by
    /// `--set`, at most [`MAX_POINTS`] points.
    pub fn new(varies: Vec<Vary>, sets: &[String]) -> Result<Self, CliError> {
        if varies.is_empty() {
            return Err(CliError::input(
                "flexarm sweep: give at least one --vary KEY=SPEC, e.g. --vary payload.mass=1,3,5",
            ));
        }
        for (i, v) in varies.iter().enumerate() {
            check_key(v)?;
            if let Some(w) = varies[..i].iter().find(|w| overlaps(&w.key, &v.key)) {
                return Err(CliError::input(format!(
                    "--vary {}: key {} is already swept by --vary {}; each key may be varied once",
                    v.arg, v.key, w.arg
                )));
            }
            if let Some(s) = sets.iter().find(|s| overlaps(set_key(s), &v.key)) {
                return Err(CliError::input(format!(
                    "--vary {}: key {} is also given by --set {s}; a swept key cannot be set \
                     (drop one of them)",
                    v.arg, v.key
                )));
            }
        }
        let mut n: usize = 1;
        for v in &varies {
            n = n.saturating_mul(v.values.len());
        }
        if n > MAX_POINTS {
            let sizes: Vec<String> = varies.iter().map(|v| v.values.len().to_string()).collect();
            return Err(CliError::input(format!(
                "--vary: the grid has {} points; at most {MAX_POINTS} are allowed",
                if n == usize::MAX {
                    "too many".to_string()
                } else {
                    format!("{n} ({})", sizes.join(" x "))
                }
            )));
        }
        Ok(Self { varies })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.varies.iter().map(|v| v.values.len()).product()
    }

    /// The swept key paths, in order.
    pub fn keys(&self) -> Vec<String> {
        self.varies.iter().map(|v| v.key.clone()).collect()
    }

    /// Point `index` (0-based, grid order: the last key varies fastest).
    pub fn point(&self, index: usize, base_sets: &[String]) -> Point {
        let mut rest = index;
        let mut picks = vec![0; self.varies.len()];
        for (i, v) in self.varies.iter().enumerate().rev() {
            picks[i] = rest % v.values.len();
            rest /= v.values.len();
        }
        let mut sets = base_sets.to_vec();
        let mut values = Vec::with_capacity(picks.len());
        for (v, &p) in self.varies.iter().zip(&picks) {
            let val = &v.values[p];
            sets.push(format!("{}={}", v.key, val.toml));
            values.push(val.canonical.clone());
        }
        Point {
            index,
            values,
            sets,
        }
    }

    /// `key = value, ...` of a row's key values, for messages and legends.
    pub fn label(&self, values: &[String]) -> String {
        self.varies
            .iter()
            .zip(values)
            .map(|(v, x)| format!("{} = {x}", v.key))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Compares two rows (their leading key cells) in grid order. Values not in the
    /// current SPECs (rows of an earlier invocation) come after the grid's, numbers by
    /// value and other texts alphabetically.
    pub fn compare(&self, a: &[String], b: &[String]) -> Ordering {
        for (k, v) in self.varies.iter().enumerate() {
            let pos = |x: &str| v.values.iter().position(|s| s.canonical == x);
            let (x, y) = (&a[k], &b[k]);
            let o = match (pos(x), pos(y)) {
                (Some(i), Some(j)) => i.cmp(&j),
                (Some(_), None) => Ordering::Less,
                (None, Some(_)) => Ordering::Greater,
                (None, None) => match (x.parse::<f64>(), y.parse::<f64>()) {
                    (Ok(p), Ok(q)) => p.total_cmp(&q).then_with(|| x.cmp(y)),
                    _ => x.cmp(y),
                },
            };
            if o != Ordering::Equal {
                return o;
            }
        }
        Ordering::Equal
    }

    /// Sorts rows in grid order and keeps the first of rows with the same key values.
    pub fn sort_rows(&self, rows: &mut Vec<Vec<String>>) {
        let nk = self.varies.len();
        let mut seen = HashSet::new();
        rows.retain(|r| seen.insert(r[..nk].to_vec()));
        rows.sort_by(|a, b| self.compare(a, b));
    }

    /// The distinct values of key `k` among `rows`, in grid order.
    pub fn values_in(&self, k: usize, rows: &[Vec<String>]) -> Vec<String> {
        let mut seen = HashSet::new();
        let mut vals: Vec<String> = rows
            .iter()
            .filter(|r| seen.insert(r[k].as_str()))
            .map(|r| r[k].clone())
            .collect();
        let probe = |x: &String| {
            let mut row = vec![String::new(); self.varies.len()];
            row[k] = x.clone();
            row
        };
        vals.sort_by(|x, y| self.compare(&probe(x), &probe(y)));
        vals
    }
}

/// Loads and checks point `p`; an error names the swept value that is not allowed.
fn check_point(
    grid: &Grid,
    load: &Loader,
    p: &Point,
    base: (&str, Option<&str>),
) -> Result<(), CliError> {
    let (label, base_error) = base;
    let e = match load(&p.sets).and_then(prepare) {
        Ok(_) => return Ok(()),
        Err(e) => e,
    };
    if base_error == Some(e.message.as_str()) {
        return Err(e);
    }
    // The scenario layer names the source `--set KEY=VALUE`; say which --vary it was.
    let nb = p.sets.len() - grid.varies.len();
    let mut msg = e.message.clone();
    for s in &p.sets[nb..] {
        if let Some(rest) = msg.strip_prefix(&format!("--set {s}: ")) {
            msg = rest.to_string();
        }
    }
    // `LABEL (--set): KEY = VALUE: ...`: the value came from --vary, not from the file.
    if let Some(rest) = msg.strip_prefix(&format!("{label} (--set): ")) {
        msg = rest.to_string();
    }
    let named: Vec<usize> = (0..grid.varies.len())
        .filter(|&k| msg.contains(&grid.varies[k].key))
        .collect();
    let at = grid.label(&p.values);
    let text = match named.as_slice() {
        [k] => {
            let v = &grid.varies[*k];
            let also = if grid.varies.len() > 1 {
                format!(" (at {at})")
            } else {
                String::new()
            };
            format!(
                "--vary {}: value {}{also} is not allowed: {msg}",
                v.arg, p.values[*k]
            )
        }
        _ => format!("--vary: the point {at} is not a valid scenario: {msg}"),
    };
    Err(CliError {
        code: e.code,
        message: text,
    })
}

/// Loads and prepares every point of `grid` (in the current rayon pool) and returns the
/// first error in grid order. `base` is the label of the scenario (file name or `default
/// scenario`) and the error of the point-free base scenario, if any, reported as it is
/// when a point fails the same way.
pub fn check_points(
    grid: &Grid,
    file: Option<&Path>,
    sets: &[String],
    base: (&str, Option<&str>),
) -> Result<(), CliError> {
    check_points_with(grid, &|s: &[String]| scenario::load(file, s), sets, base)
}

/// Loads a scenario with a point's `--set` list applied.
pub type Loader<'a> = dyn Fn(&[String]) -> Result<Loaded, CliError> + Sync + 'a;

/// [`check_points`] with each point's scenario loaded by `load` (given the point's `--set`
/// list) instead of from a file.
pub fn check_points_with(
    grid: &Grid,
    load: &Loader,
    sets: &[String],
    base: (&str, Option<&str>),
) -> Result<(), CliError> {
    let errors: Vec<(usize, CliError)> = (0..grid.len())
        .into_par_iter()
        .filter_map(|i| {
            check_point(grid, load, &grid.point(i, sets), base)
                .err()
                .map(|e| (i, e))
        })
        .collect();
    match errors.into_iter().min_by_key(|(i, _)| *i) {
        Some((_, e)) => Err(e),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::super::spec::parse_vary;
    use super::*;

    fn grid(args: &[&str], sets: &[&str]) -> Result<Grid, CliError> {
        let v = args.iter().map(|a| parse_vary(a).unwrap()).collect();
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        Grid::new(v, &sets)
    }

    #[test]
    fn product_in_grid_order() {
        let g = grid(&["model.kind=rr,ttel", "payload.mass=1,3,5"], &[]).unwrap();
        assert_eq!(g.len(), 6);
        let p = g.point(4, &["simulation.end_time=1".into()]);
        assert_eq!(p.values, ["ttel", "3"]);
        assert_eq!(
            p.sets,
            ["simulation.end_time=1", "model.kind=ttel", "payload.mass=3"]
        );
        let mut rows: Vec<Vec<String>> = (0..6).rev().map(|i| g.point(i, &[]).values).collect();
        rows.push(vec!["rr".into(), "9".into()]);
        rows.push(vec!["rr".into(), "10".into()]);
        rows.push(vec!["rr".into(), "1".into()]);
        g.sort_rows(&mut rows);
        let flat: Vec<String> = rows.iter().map(|r| r.join("/")).collect();
        assert_eq!(
            flat,
            ["rr/1", "rr/3", "rr/5", "rr/9", "rr/10", "ttel/1", "ttel/3", "ttel/5"]
        );
        assert_eq!(g.values_in(1, &rows), ["1", "3", "5", "9", "10"]);
        assert_eq!(g.label(&rows[0]), "model.kind = rr, payload.mass = 1");
    }

    #[test]
    fn bad_grids() {
        let msg = |r: Result<Grid, CliError>| r.err().map(|e| e.message).unwrap_or_default();
        assert!(msg(grid(&[], &[])).contains("at least one --vary"));
        assert!(msg(grid(&["payload.mas=1,2"], &[])).contains("unknown key payload.mas"));
        assert!(msg(grid(&["payload.mas=1,2"], &[])).contains("payload.mass"));
        assert!(msg(grid(&["a=1,2"], &[])).contains("unknown key a"));
        assert!(msg(grid(&["payload.mass=1,2", "payload.mass=3"], &[])).contains("once"));
        assert!(msg(grid(&["link1.section=1", "link1.section.wall=1"], &[])).contains("once"));
        assert!(msg(grid(&["payload.mass=1,2"], &["payload.mass=3"])).contains("--set"));
        assert!(msg(grid(&["link1.section.wall=1"], &["link1.section={}"])).contains("--set"));
        let keys = [
            "payload.mass=1:100:1",
            "link1.length=1:100:1",
            "link2.length=1:100:1",
        ];
        assert!(msg(grid(&keys, &[])).contains("at most"));
        assert!(grid(&["link1.section.shape=tube"], &["payload.mass=2"]).is_ok());
    }
}
