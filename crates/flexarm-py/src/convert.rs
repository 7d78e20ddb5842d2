//! Python values to TOML values (scenario tables, `set=` values, sweep grids), and the
//! scenario source an argument names.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use toml::{Table, Value};

use crate::bridge::{set_text, Source};
use crate::errors::ScenarioError;

/// `obj` as a TOML value; `path` (the dotted key) names it in the error.
pub fn to_toml(obj: &Bound<'_, PyAny>, path: &str) -> PyResult<Value> {
    if obj.is_instance_of::<PyBool>() {
        return Ok(Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        return Ok(Value::Integer(obj.extract()?));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(Value::Float(obj.extract()?));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(Value::String(obj.extract()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        return Ok(Value::Table(to_table(d, path)?));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() || obj.hasattr("tolist")? {
        let items = if obj.hasattr("tolist")? {
            obj.call_method0("tolist")?
        } else {
            obj.clone()
        };
        if !(items.is_instance_of::<PyList>() || items.is_instance_of::<PyTuple>()) {
            // A numpy scalar: tolist() gives the Python number.
            return to_toml(&items, path);
        }
        let mut v = Vec::new();
        for (i, x) in items.try_iter()?.enumerate() {
            v.push(to_toml(&x?, &format!("{path}[{i}]"))?);
        }
        return Ok(Value::Array(v));
    }
    Err(ScenarioError::new_err(format!(
        "{path} = {}: must be a number, string, boolean, list or dict (a TOML value)",
        obj.repr()?
    )))
}

/// A dict of scenario keys as a TOML table.
pub fn to_table(d: &Bound<'_, PyDict>, prefix: &str) -> PyResult<Table> {
    let mut t = Table::new();
    for (k, v) in d.iter() {
        let key: String = k.extract().map_err(|_| {
            ScenarioError::new_err(format!("{prefix}: key {}: keys must be strings", k))
        })?;
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        t.insert(key, to_toml(&v, &path)?);
    }
    Ok(t)
}

/// The source `scenario` names: None the default, a dict the keys of a file, a str TOML
/// text, an `os.PathLike` a file.
pub fn source(scenario: Option<&Bound<'_, PyAny>>) -> PyResult<Source> {
    let Some(s) = scenario.filter(|s| !s.is_none()) else {
        return Ok(Source::Default);
    };
    if let Ok(d) = s.cast::<PyDict>() {
        return Ok(Source::Table(to_table(d, "")?));
    }
    if s.is_instance_of::<PyString>() {
        return Ok(Source::Text(s.extract()?));
    }
    let os = s.py().import("os")?;
    if s.is_instance(&os.getattr("PathLike")?)? {
        let p: std::path::PathBuf = os.call_method1("fspath", (s,))?.extract()?;
        return Ok(Source::File(p));
    }
    Err(ScenarioError::new_err(format!(
        "scenario = {}: must be None, a path, TOML text or a dict of scenario keys",
        s.repr()?
    )))
}

/// `set=` (dotted key to value) as `--set KEY=VALUE` texts, in order.
pub fn sets(set: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<String>> {
    let mut out = Vec::new();
    if let Some(d) = set {
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                ScenarioError::new_err(format!("set: key {k}: keys must be dotted strings"))
            })?;
            out.push(set_text(&key, &to_toml(&v, &key)?));
        }
    }
    Ok(out)
}
