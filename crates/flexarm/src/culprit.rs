//! The scenario key most likely responsible for a failure that the failing code cannot
//! name itself (a mode shape that cannot be built, an integration that cannot proceed):
//! the candidate key whose value lies the most decades away from the preset's.
//!
//! A key whose preset value is 0 (a damping ratio, a sample rate) is measured against a
//! typical scale instead. Keys within half a decade of the preset are never named.

use toml::{Table, Value};

use crate::scenario::{Loaded, Scenario};
use crate::show::num;

/// A named key and its value.
#[derive(Clone, Debug, PartialEq)]
pub struct Culprit {
    /// Dotted key path.
    pub key: String,
    /// Its value in the scenario.
    pub value: f64,
    /// The preset's value.
    pub preset: f64,
}

impl std::fmt::Display for Culprit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "likely key: {} = {} (the preset has {})",
            self.key,
            num(self.value),
            num(self.preset)
        )
    }
}

/// Typical scales of keys whose preset value is 0.
const SCALES: &[(&str, f64)] = &[
    ("model.damping_ratio", 0.02),
    ("control.sample_rate", 1000.0),
];

fn table(s: &Scenario) -> Option<Table> {
    Table::try_from(s).ok()
}

fn leaf<'a>(t: &'a Table, path: &str) -> Option<&'a Value> {
    let mut parts = path.split('.');
    let mut v = t.get(parts.next()?)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    Some(v)
}

fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Float(x) => Some(*x),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// The numeric value of `key` in the scenario, as a message shows it.
pub fn value_of(l: &Loaded, key: &str) -> Option<String> {
    let t = table(&l.scenario)?;
    leaf(&t, key).and_then(number).map(num)
}

/// Every numeric leaf under the tables `prefixes` (e.g. `link2`), as dotted paths.
fn leaves(t: &Table, prefixes: &[&str]) -> Vec<String> {
    fn walk(v: &Value, path: String, out: &mut Vec<String>) {
        match v {
            Value::Table(t) => {
                for (k, v) in t {
                    walk(v, format!("{path}.{k}"), out);
                }
            }
            v if number(v).is_some() => out.push(path),
            _ => {}
        }
    }
    let mut out = Vec::new();
    for p in prefixes {
        if let Some(v) = leaf(t, p) {
            walk(v, (*p).to_string(), &mut out);
        }
    }
    out
}

/// Among the numeric keys under `prefixes` and the keys `extra`, the one furthest (in
/// decades) from the preset, if any is more than half a decade away.
pub fn most_deviant(l: &Loaded, prefixes: &[&str], extra: &[&str]) -> Option<Culprit> {
    let t = table(&l.scenario)?;
    let p = table(&Scenario::preset(&l.scenario.preset)?)?;
    let mut keys = leaves(&t, prefixes);
    keys.extend(extra.iter().map(|k| k.to_string()));
    let mut best: Option<(f64, Culprit)> = None;
    for key in keys {
        let (Some(v), Some(pv)) = (
            leaf(&t, &key).and_then(number),
            leaf(&p, &key).and_then(number),
        ) else {
            continue;
        };
        if v == pv || !v.is_finite() || !pv.is_finite() {
            continue;
        }
        let decades = if pv != 0.0 {
            (v.abs() / pv.abs()).log10().abs()
        } else if let Some((_, scale)) = SCALES.iter().find(|(k, _)| *k == key) {
            (1.0 + v.abs() / scale).log10()
        } else {
            continue;
        };
        let decades = if decades.is_nan() {
            f64::INFINITY
        } else {
            decades
        };
        if decades > 0.5 && best.as_ref().is_none_or(|(d, _)| decades > *d) {
            best = Some((
                decades,
                Culprit {
                    key,
                    value: v,
                    preset: pv,
                },
            ));
        }
    }
    best.map(|(_, c)| c)
}

/// The arm's keys, where a model that cannot be built usually went wrong.
pub const ARM: &[&str] = &["link1", "link2", "payload", "hub"];

/// Keys that make an integration fail at once, besides the arm's.
pub const INTEGRATION: &[&str] = &[
    "model.damping_ratio",
    "model.gravity",
    "control.sample_rate",
    "control.pole",
    "simulation.rtol",
    "simulation.atol",
    "simulation.max_step",
];

/// The key most likely responsible for an integration that failed: a step budget that
/// the sample rate exhausts by itself (one step per sample at least), else the most deviant key.
pub fn integration(l: &Loaded) -> Option<String> {
    let s = &l.scenario;
    let budget = s.simulation.max_steps as f64;
    let end = s.simulation.end_time;
    if s.control.sample_rate > 0.0 && end * s.control.sample_rate > budget {
        return Some(format!(
            "likely key: control.sample_rate = {} Hz (a step per sample needs {} steps over {} s; \
             simulation.max_steps = {})",
            num(s.control.sample_rate),
            num((end * s.control.sample_rate).ceil()),
            num(end),
            s.simulation.max_steps
        ));
    }
    most_deviant(l, ARM, INTEGRATION).map(|c| c.to_string())
}
