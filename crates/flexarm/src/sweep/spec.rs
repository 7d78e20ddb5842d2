//! `--vary KEY=SPEC`: the values of one swept key.
//!
//! SPEC is either a comma-separated list of TOML values (`1,3,5`; bare words are strings:
//! `rk,bdf`; commas inside brackets, braces or quotes do not split: `[45,45],[60,60]`) or
//! an inclusive numeric range `START:STOP:STEP` (`1:14:1`). Range values are computed as
//! `START + k * STEP` (never by accumulation), rounded to the most decimals written in
//! START, STOP or STEP, and STOP is included when it is reached within 1e-9 (relative).
//!
//! Every value has a canonical text (see [`canonical`]): the CSV cell of the key and the
//! identity by which a resumed sweep recognises the rows it already has.

use toml::{Table, Value};

use super::csv::float_text;

/// Most values one `--vary` may expand to.
pub const MAX_VALUES: usize = 10_000;

/// STOP is included when the nearest grid value is this close to it (relative to the
/// largest of |START|, |STOP|, |STEP|).
const STOP_TOL: f64 = 1e-9;

/// Most decimals a range is rounded to (beyond, values are left as computed).
const MAX_DECIMALS: i32 = 15;

/// One value of a swept key.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepValue {
    /// The value as TOML text, given to the scenario as `--set KEY=TEXT`.
    pub toml: String,
    /// Canonical text: the CSV cell and the identity of the value (see [`canonical`]).
    pub canonical: String,
}

/// A parsed `--vary KEY=SPEC`.
#[derive(Clone, Debug, PartialEq)]
pub struct Vary {
    /// The whole argument as given, `KEY=SPEC`, for messages.
    pub arg: String,
    /// Dotted key path, e.g. `payload.mass`.
    pub key: String,
    /// SPEC as given.
    pub spec: String,
    /// The values, in SPEC order (distinct canonical texts).
    pub values: Vec<SweepValue>,
}

/// Canonical text of a value: strings as they are (no quotes), integers in decimal,
/// floats in shortest round-trip form (`1` for 1.0, see [`float_text`]), booleans
/// `true` / `false`, arrays `[a, b]` and tables `{k = v}` with quoted strings inside.
pub fn canonical(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => inner(other),
    }
}

fn inner(v: &Value) -> String {
    match v {
        Value::String(s) => Value::String(s.clone()).to_string(),
        Value::Integer(i) => i.to_string(),
        Value::Float(f) => float_text(*f),
        Value::Boolean(b) => b.to_string(),
        Value::Datetime(d) => d.to_string(),
        Value::Array(a) => {
            let items: Vec<String> = a.iter().map(inner).collect();
            format!("[{}]", items.join(", "))
        }
        Value::Table(t) => {
            let items: Vec<String> = t
                .iter()
                .map(|(k, v)| format!("{k} = {}", inner(v)))
                .collect();
            format!("{{{}}}", items.join(", "))
        }
    }
}

/// Splits `s` at `sep` where it is outside brackets, braces, parentheses and quotes.
pub fn split_top(s: &str, sep: char) -> Vec<&str> {
    let mut parts = Vec::new();
    let (mut depth, mut start) = (0i32, 0);
    let mut quote: Option<char> = None;
    let mut escaped = false;
    for (i, c) in s.char_indices() {
        if let Some(q) = quote {
            if escaped {
                escaped = false;
            } else if c == '\\' && q == '"' {
                escaped = true;
            } else if c == q {
                quote = None;
            }
            continue;
        }
        match c {
            '"' | '\'' => quote = Some(c),
            '[' | '{' | '(' => depth += 1,
            ']' | '}' | ')' => depth -= 1,
            c if c == sep && depth == 0 => {
                parts.push(&s[start..i]);
                start = i + c.len_utf8();
            }
            _ => {}
        }
    }
    parts.push(&s[start..]);
    parts
}

/// A TOML value, or a bare word (letters, digits, `-_./`) taken as a string, the same
/// rule as `--set`.
fn parse_value(text: &str) -> Result<Value, String> {
    match toml::from_str::<Table>(&format!("v = {text}")) {
        Ok(t) if t.len() == 1 => t
            .get("v")
            .cloned()
            .ok_or_else(|| "not a TOML value".to_string()),
        Ok(_) => Err("not a single TOML value".into()),
        Err(e) => {
            let bare = !text.is_empty()
                && text
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_./".contains(c));
            if bare {
                Ok(Value::String(text.into()))
            } else {
                Err(format!("not a TOML value ({})", e.message().trim()))
            }
        }
    }
}

/// Parses one `--vary KEY=SPEC` argument; errors name the argument and what is allowed.
pub fn parse_vary(arg: &str) -> Result<Vary, String> {
    let head = format!("--vary {arg}");
    let (key, spec) = arg.split_once('=').ok_or_else(|| {
        format!("{head}: expected KEY=SPEC, e.g. payload.mass=1,3,5 or payload.mass=0.5:5:0.5")
    })?;
    let (key, spec) = (key.trim(), spec.trim());
    if key.is_empty() || key.split('.').any(|p| p.trim().is_empty()) {
        return Err(format!(
            "{head}: KEY must be a dotted path like payload.mass"
        ));
    }
    if spec.is_empty() {
        return Err(format!(
            "{head}: SPEC is empty; give a list (1,3,5) or a range START:STOP:STEP"
        ));
    }
    let items = split_top(spec, ',');
    let values = if items.len() == 1 && split_top(spec, ':').len() > 1 {
        range(spec).map_err(|e| format!("{head}: {e}"))?
    } else {
        list(&items).map_err(|e| format!("{head}: {e}"))?
    };
    let mut seen = std::collections::HashSet::new();
    for v in &values {
        if !seen.insert(v.canonical.as_str()) {
            return Err(format!(
                "{head}: value {} is listed twice; every value must be distinct",
                v.canonical
            ));
        }
    }
    Ok(Vary {
        arg: arg.to_string(),
        key: key.to_string(),
        spec: spec.to_string(),
        values,
    })
}

fn list(items: &[&str]) -> Result<Vec<SweepValue>, String> {
    if items.len() > MAX_VALUES {
        return Err(format!(
            "{} values; at most {MAX_VALUES} are allowed",
            items.len()
        ));
    }
    items
        .iter()
        .enumerate()
        .map(|(i, raw)| {
            let text = raw.trim();
            if text.is_empty() {
                return Err(format!(
                    "value {} of the list is empty; values are separated by single commas",
                    i + 1
                ));
            }
            let v = parse_value(text).map_err(|e| {
                let hint = if text.contains(':') {
                    "; a range START:STOP:STEP cannot be mixed with a list"
                } else {
                    "; quote strings with spaces or symbols"
                };
                format!("value {text}: {e}{hint}")
            })?;
            Ok(SweepValue {
                toml: text.to_string(),
                canonical: canonical(&v),
            })
        })
        .collect()
}

/// A range bound or step: the integer if it is written as one, and its value.
fn number(what: &str, text: &str) -> Result<(Option<i64>, f64), String> {
    let bad = || {
        format!(
            "{what} = {text} is not a number; a range is START:STOP:STEP with numbers, \
             e.g. 0.5:5:0.5"
        )
    };
    match parse_value(text.trim()).map_err(|_| bad())? {
        Value::Integer(i) => Ok((Some(i), i as f64)),
        Value::Float(f) if f.is_finite() => Ok((None, f)),
        Value::Float(_) => Err(format!("{what} = {text} must be finite")),
        _ => Err(bad()),
    }
}

/// Decimals written in a number's text: fraction digits minus the exponent (`0.25` -> 2,
/// `5e-3` -> 3, `1.5e2` -> 0).
fn decimals(text: &str) -> i32 {
    let t = text.trim().replace('_', "");
    let t = t.trim_start_matches(['+', '-']);
    let (mantissa, exp) = match t.find(['e', 'E']) {
        Some(i) => (&t[..i], t[i + 1..].parse::<i32>().unwrap_or(0)),
        None => (t, 0),
    };
    let frac = mantissa.split_once('.').map_or(0, |(_, f)| f.len() as i32);
    (frac - exp).max(0)
}

fn range(spec: &str) -> Result<Vec<SweepValue>, String> {
    let parts = split_top(spec, ':');
    let [a, b, c] = parts.as_slice() else {
        return Err(format!(
            "a range has three parts START:STOP:STEP, got {}",
            parts.len()
        ));
    };
    let (start, x0) = number("START", a)?;
    let (stop, x1) = number("STOP", b)?;
    let (step, h) = number("STEP", c)?;
    if h == 0.0 {
        return Err(format!("STEP = {} must be nonzero", c.trim()));
    }
    if (x1 - x0) * h < 0.0 {
        let dir = if x1 > x0 {
            "> 0 (STOP > START)"
        } else {
            "< 0 (STOP < START)"
        };
        return Err(format!("STEP = {} must be {dir}", c.trim()));
    }
    let too_many = |n: f64| {
        format!("gives {n:.0} values; at most {MAX_VALUES} are allowed (use a larger STEP)")
    };
    if let (Some(s), Some(e), Some(k)) = (start, stop, step) {
        let n = (i128::from(e) - i128::from(s)) / i128::from(k) + 1;
        if n > MAX_VALUES as i128 {
            return Err(too_many(n as f64));
        }
        return Ok((0..n)
            .map(|j| {
                let v = (i128::from(s) + j * i128::from(k)) as i64;
                SweepValue {
                    toml: v.to_string(),
                    canonical: v.to_string(),
                }
            })
            .collect());
    }
    let r = (x1 - x0) / h;
    if !r.is_finite() || r > 1e12 {
        return Err(too_many(r.floor() + 1.0));
    }
    let tol = STOP_TOL * x0.abs().max(x1.abs()).max(h.abs());
    let nearest = r.round();
    let reaches = (x0 + nearest * h - x1).abs() <= tol;
    let last = if reaches { nearest } else { r.floor() } as usize;
    if last >= MAX_VALUES {
        return Err(too_many(last as f64 + 1.0));
    }
    let d = decimals(a).max(decimals(b)).max(decimals(c));
    Ok((0..=last)
        .map(|k| {
            let mut v = if k == last && reaches {
                x1
            } else {
                x0 + k as f64 * h
            };
            if d <= MAX_DECIMALS {
                v = format!("{v:.*}", d as usize).parse().unwrap_or(v);
            }
            if v == 0.0 {
                v = 0.0; // no -0
            }
            SweepValue {
                toml: format!("{v:?}"),
                canonical: float_text(v),
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn canon(arg: &str) -> Vec<String> {
        parse_vary(arg)
            .unwrap_or_else(|e| panic!("{arg}: {e}"))
            .values
            .into_iter()
            .map(|v| v.canonical)
            .collect()
    }

    fn err(arg: &str) -> String {
        parse_vary(arg).expect_err(arg)
    }

    #[test]
    fn lists_of_numbers_words_and_arrays() {
        assert_eq!(canon("payload.mass=1,3,5"), ["1", "3", "5"]);
        assert_eq!(canon("payload.mass= 0.50 , 1e1"), ["0.5", "10"]);
        assert_eq!(canon("simulation.method=rk,bdf"), ["rk", "bdf"]);
        assert_eq!(canon("model.kind=\"rr\",ttel"), ["rr", "ttel"]);
        assert_eq!(
            canon("trajectory.goal_deg=[45,45],[60, 60.5]"),
            ["[45, 45]", "[60, 60.5]"]
        );
        assert_eq!(canon("x.y=\"a,b\",'c,d'"), ["a,b", "c,d"]);
        assert_eq!(canon("outputs.plots=true,false"), ["true", "false"]);
        assert_eq!(canon("x.y=[\"a\",\"b\"]"), ["[\"a\", \"b\"]"]);
        assert_eq!(canon("x.y={a=1,b=2}"), ["{a = 1, b = 2}"]);
        let v = parse_vary("payload.mass=0.50,rk").unwrap();
        assert_eq!(v.values[0].toml, "0.50");
        assert_eq!(v.key, "payload.mass");
        assert_eq!(v.spec, "0.50,rk");
    }

    #[test]
    fn integer_ranges() {
        assert_eq!(canon("a.b=1:5:1"), ["1", "2", "3", "4", "5"]);
        assert_eq!(canon("a.b=1:14:1").len(), 14);
        assert_eq!(canon("a.b=5:1:-2"), ["5", "3", "1"]);
        assert_eq!(canon("a.b=0:10:4"), ["0", "4", "8"]);
        assert_eq!(canon("a.b=3:3:1"), ["3"]);
    }

    #[test]
    fn float_ranges_do_not_accumulate() {
        assert_eq!(
            canon("a.b=0:1:0.1"),
            ["0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9", "1"]
        );
        assert_eq!(canon("payload.mass=0.5:5.5:0.5").len(), 11);
        assert_eq!(
            canon("a.b=-0.3:0.3:0.1"),
            ["-0.3", "-0.2", "-0.1", "0", "0.1", "0.2", "0.3"]
        );
        assert_eq!(canon("a.b=1:2:0.3"), ["1", "1.3", "1.6", "1.9"]);
        assert_eq!(canon("a.b=1e-3:3e-3:1e-3"), ["0.001", "0.002", "0.003"]);
        assert_eq!(canon("a.b=1:0:-0.25"), ["1", "0.75", "0.5", "0.25", "0"]);
        // STOP within 1e-9 relative is included and exact.
        assert_eq!(
            canon("a.b=0:0.9999999999999:0.1").last().unwrap(),
            "0.9999999999999"
        );
        let v = parse_vary("a.b=1:2:0.5").unwrap();
        assert_eq!(v.values[0].toml, "1.0");
    }

    #[test]
    fn range_errors_name_the_part() {
        assert!(err("a.b=1:5:0").contains("STEP = 0 must be nonzero"));
        assert!(err("a.b=1:5:0.0").contains("nonzero"));
        assert!(err("a.b=5:1:1").contains("STEP = 1 must be < 0"));
        assert!(err("a.b=1:5:-1").contains("must be > 0"));
        assert!(err("a.b=x:5:1").contains("START = x is not a number"));
        assert!(err("a.b=1:[2]:1").contains("STOP = [2] is not a number"));
        assert!(err("a.b=1:5").contains("three parts"));
        assert!(err("a.b=1:5:1:2").contains("three parts"));
        assert!(err("a.b=0:1e9:1").contains("at most"));
        assert!(err("a.b=0:1:1e-9").contains("at most"));
        assert!(err("a.b=0:1:1e-300").contains("at most"));
        assert_eq!(canon("a.b=0:0.9999:0.0001").len(), MAX_VALUES);
        assert!(err("a.b=0:1:0.0001").contains("gives 10001 values"));
        assert!(err("a.b=0:inf:1").contains("finite"));
        assert!(err("a.b=1:5:0").starts_with("--vary a.b=1:5:0: "));
    }

    #[test]
    fn list_errors() {
        assert!(err("payload.mass").contains("expected KEY=SPEC"));
        assert!(err("=1,2").contains("dotted path"));
        assert!(err("a..b=1").contains("dotted path"));
        assert!(err("a.b=").contains("SPEC is empty"));
        assert!(err("a.b=1,,2").contains("value 2 of the list is empty"));
        assert!(err("a.b=1,2,").contains("empty"));
        assert!(err("a.b=1,2:3").contains("cannot be mixed"));
        assert!(err("a.b=hello world").contains("not a TOML value"));
        assert!(err("a.b=1,1.0").contains("listed twice"));
        assert!(err("a.b=[1,2").contains("not a TOML value"));
    }

    #[test]
    fn split_respects_nesting_and_quotes() {
        assert_eq!(
            split_top("[1,2],{a=1,b=[3,4]},\"x,\\\"y\",z", ','),
            ["[1,2]", "{a=1,b=[3,4]}", "\"x,\\\"y\"", "z"]
        );
        assert_eq!(split_top("a", ','), ["a"]);
        assert_eq!(split_top("", ','), [""]);
    }

    #[test]
    fn decimals_of_texts() {
        assert_eq!(decimals("0.25"), 2);
        assert_eq!(decimals("-1.5"), 1);
        assert_eq!(decimals("5e-3"), 3);
        assert_eq!(decimals("1.5E2"), 0);
        assert_eq!(decimals("1_000.125"), 3);
        assert_eq!(decimals("7"), 0);
    }
}
