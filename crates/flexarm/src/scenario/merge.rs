//! Overlaying TOML tables: a scenario file or a `--set` over the preset's complete table,
//! with unknown keys and wrong types rejected by key path.

use toml::{Table, Value};

use super::keys::{array_form, known};

fn join(prefix: &str, k: &str) -> String {
    if prefix.is_empty() {
        k.to_string()
    } else {
        format!("{prefix}.{k}")
    }
}

fn type_name(v: &Value) -> &'static str {
    match v {
        Value::Float(_) => "a number",
        Value::Integer(_) => "an integer",
        Value::String(_) => "a string",
        Value::Boolean(_) => "true or false",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
        Value::Datetime(_) => "a date",
    }
}

/// Integers become floats wherever numbers are expected (everything but counts).
fn floats(v: &Value) -> Value {
    match v {
        Value::Integer(i) => Value::Float(*i as f64),
        Value::Array(a) => Value::Array(a.iter().map(floats).collect()),
        Value::Table(t) => Value::Table(t.iter().map(|(k, v)| (k.clone(), floats(v))).collect()),
        other => other.clone(),
    }
}

/// `v` converted to the type of `base`, or an error naming `path`.
fn coerce(base: &Value, v: &Value, path: &str) -> Result<Value, String> {
    if let Some(form) = array_form(path) {
        if !form.fits(v) {
            return Err(format!("{path} = {v}: must be {}", form.text));
        }
    }
    coerce_inner(base, v, path)
}

fn coerce_inner(base: &Value, v: &Value, path: &str) -> Result<Value, String> {
    match (base, v) {
        (Value::Float(_), Value::Integer(i)) => Ok(Value::Float(*i as f64)),
        (Value::Array(b), Value::Array(a)) => match b.first() {
            Some(t) => a
                .iter()
                .map(|x| coerce_inner(t, x, path))
                .collect::<Result<Vec<_>, _>>()
                .map(Value::Array),
            None => Ok(floats(v)),
        },
        (b, v) if std::mem::discriminant(b) == std::mem::discriminant(v) => Ok(v.clone()),
        (b, v) => Err(format!("{path} = {v}: must be {}", type_name(b))),
    }
}

/// The schema's keys directly under `prefix`, for error messages.
fn children(prefix: &str) -> String {
    let mut v: Vec<&str> = super::KEYS
        .iter()
        .filter_map(|k| {
            let rest = if prefix.is_empty() {
                Some(k.path)
            } else {
                k.path
                    .strip_prefix(prefix)
                    .and_then(|r| r.strip_prefix('.'))
            }?;
            Some(rest.split('.').next().unwrap_or(rest))
        })
        .collect();
    // first occurrence of each name, in schema order
    let mut seen = std::collections::HashSet::new();
    v.retain(|name| seen.insert(*name));
    v.join(", ")
}

/// Overlays `over` on `base` (keys under `prefix`); errors are `key = value: allowed`.
pub fn merge(base: &mut Table, over: &Table, prefix: &str) -> Result<(), String> {
    for (k, v) in over {
        let path = join(prefix, k);
        if !known(&path) {
            let here = if prefix.is_empty() {
                "top level"
            } else {
                prefix
            };
            return Err(format!(
                "{path}: unknown key (allowed in {here}: {})",
                children(prefix)
            ));
        }
        match base.get_mut(k) {
            Some(Value::Table(bt)) => {
                let Value::Table(vt) = v else {
                    return Err(format!("{path} = {v}: must be a table"));
                };
                let new_shape = vt.get("shape").filter(|s| Some(*s) != bt.get("shape"));
                if k == "section" && new_shape.is_some() {
                    for sub in vt.keys() {
                        let p = join(&path, sub);
                        if !known(&p) {
                            return Err(format!("{p}: unknown key"));
                        }
                    }
                    *bt = match floats(v) {
                        Value::Table(t) => t,
                        _ => unreachable!("floats keeps tables"),
                    };
                } else {
                    merge(bt, vt, &path)?;
                }
            }
            Some(bv) => {
                if let Value::Table(_) = v {
                    return Err(format!("{path}: must be {}, not a table", type_name(bv)));
                }
                let nv = coerce(bv, v, &path)?;
                *bv = nv;
            }
            None => {
                base.insert(k.clone(), floats(v));
            }
        }
    }
    Ok(())
}

/// Why a number-looking `val` cannot be a value: beyond the range of 64-bit floats
/// (`1e400`) or of 64-bit integers (an integer literal with too many digits).
fn out_of_range(val: &str) -> Option<String> {
    let t = val.replace('_', "");
    let digits = t.strip_prefix(['+', '-']).unwrap_or(&t);
    if digits.is_empty() || !digits.starts_with(|c: char| c.is_ascii_digit() || c == '.') {
        return None;
    }
    if digits.bytes().all(|b| b.is_ascii_digit()) {
        return t.parse::<i64>().is_err().then(|| {
            format!(
                "out of range: integers must lie within {} to {} (write {val}.0 for a number)",
                i64::MIN,
                i64::MAX
            )
        });
    }
    let x: f64 = t.parse().ok()?;
    x.is_infinite().then(|| {
        format!(
            "out of range: numbers must be finite, at most {:e} in magnitude (write inf for infinity where allowed)",
            f64::MAX
        )
    })
}

/// Parses `KEY=VALUE` into a one-key nested table; VALUE is a TOML value, or a bare word
/// taken as a string (`model.kind=rr`).
pub fn parse_set(s: &str) -> Result<(String, Table), String> {
    let (key, val) = s
        .split_once('=')
        .ok_or_else(|| format!("--set {s}: expected KEY=VALUE, e.g. payload.mass=3"))?;
    let key = key.trim();
    let val = val.trim();
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(format!(
            "--set {s}: KEY must be a dotted path like payload.mass"
        ));
    }
    if val.contains(['\n', '\r']) {
        return Err(format!(
            "--set {}: VALUE spans several lines: give one value per --set \
             (--set KEY=VALUE --set KEY2=VALUE2)",
            s.escape_debug()
        ));
    }
    if let Some(why) = out_of_range(val) {
        return Err(format!("--set {s}: {key} = {val}: {why}"));
    }
    let value = match toml::from_str::<Table>(&format!("v = {val}")) {
        Ok(mut t) if t.len() == 1 => t.remove("v").unwrap_or(Value::String(val.into())),
        Ok(_) => {
            return Err(format!(
                "--set {s}: VALUE must be one TOML value (give each key its own --set)"
            ))
        }
        Err(e) => {
            let bare = !val.is_empty()
                && val
                    .chars()
                    .all(|c| c.is_alphanumeric() || "-_./".contains(c));
            if bare {
                Value::String(val.into())
            } else {
                return Err(format!(
                    "--set {s}: VALUE is not a TOML value: {}",
                    e.message()
                ));
            }
        }
    };
    let mut parts: Vec<&str> = key.split('.').collect();
    let last = parts.pop().unwrap_or(key);
    let mut t = Table::new();
    t.insert(last.to_string(), value);
    for p in parts.into_iter().rev() {
        let mut outer = Table::new();
        outer.insert(p.to_string(), Value::Table(t));
        t = outer;
    }
    Ok((key.to_string(), t))
}
