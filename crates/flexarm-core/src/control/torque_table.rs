//! Open-loop joint torques from a table `t, tau1, tau2` (s, N m, N m).

use std::fmt;

/// A torque history, linearly interpolated between rows and zero outside them.
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueTable {
    times: Vec<f64>,
    torques: Vec<[f64; 2]>,
}

/// A malformed table; `line` is 1-based (0 when the whole table is at fault).
#[derive(Clone, Debug, PartialEq)]
pub struct TableError {
    /// Line number in the text (1-based), 0 for the table as a whole.
    pub line: usize,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl fmt::Display for TableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "torque table: {}", self.message)
        } else {
            write!(f, "torque table line {}: {}", self.line, self.message)
        }
    }
}

impl std::error::Error for TableError {}

impl TorqueTable {
    /// A table from rows `(t, [tau1, tau2])`; times must be finite and strictly increasing.
    pub fn new(rows: Vec<(f64, [f64; 2])>) -> Result<Self, TableError> {
        if rows.is_empty() {
            return Err(TableError {
                line: 0,
                message: "no rows: at least one `t,tau1,tau2` row is needed".into(),
            });
        }
        let mut times = Vec::with_capacity(rows.len());
        let mut torques = Vec::with_capacity(rows.len());
        for (i, (t, tau)) in rows.into_iter().enumerate() {
            if !(t.is_finite() && tau.iter().all(|x| x.is_finite())) {
                return Err(TableError {
                    line: i + 1,
                    message: "values must be finite numbers".into(),
                });
            }
            if let Some(prev) = times.last() {
                if t <= *prev {
                    return Err(TableError {
                        line: i + 1,
                        message: format!("time {t} s is not after the previous row's {prev} s: times must increase strictly"),
                    });
                }
            }
            times.push(t);
            torques.push(tau);
        }
        Ok(Self { times, torques })
    }

    /// Parses CSV text: an optional header `t,tau1,tau2`, then rows of three numbers;
    /// blank lines and lines starting with `#` are skipped. Errors name the line.
    pub fn parse(text: &str) -> Result<Self, TableError> {
        let mut rows = Vec::new();
        let mut lines = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if rows.is_empty() && fields.first().is_some_and(|f| f.eq_ignore_ascii_case("t")) {
                if fields.len() != 3
                    || !fields[1].eq_ignore_ascii_case("tau1")
                    || !fields[2].eq_ignore_ascii_case("tau2")
                {
                    return Err(TableError {
                        line: i + 1,
                        message: format!("header `{line}`: expected `t,tau1,tau2`"),
                    });
                }
                continue;
            }
            if fields.len() != 3 {
                return Err(TableError {
                    line: i + 1,
                    message: format!(
                        "`{line}` has {} fields: expected 3 numbers `t,tau1,tau2` (s, N m, N m)",
                        fields.len()
                    ),
                });
            }
            let mut v = [0.0; 3];
            for (k, f) in fields.iter().enumerate() {
                v[k] = f.parse().map_err(|_| TableError {
                    line: i + 1,
                    message: format!("`{f}` is not a number"),
                })?;
            }
            rows.push((v[0], [v[1], v[2]]));
            lines.push(i + 1);
        }
        Self::new(rows).map_err(|mut e| {
            if e.line > 0 {
                e.line = lines[e.line - 1];
            }
            e
        })
    }

    /// Joint torques at time t (N m): linear between rows, zero before the first and after the last.
    pub fn at(&self, t: f64) -> [f64; 2] {
        let (first, last) = (self.times[0], self.times[self.times.len() - 1]);
        if !(t >= first && t <= last) {
            return [0.0; 2];
        }
        let k = self
            .times
            .partition_point(|x| *x <= t)
            .clamp(1, self.times.len());
        if k == self.times.len() {
            return self.torques[k - 1];
        }
        let (t0, t1) = (self.times[k - 1], self.times[k]);
        let s = (t - t0) / (t1 - t0);
        let (a, b) = (self.torques[k - 1], self.torques[k]);
        [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_is_zero_outside() {
        let t = TorqueTable::parse("t,tau1,tau2\n0,0,0\n1,2,-4\n# comment\n2,2,0\n").unwrap();
        assert_eq!(t.at(-0.1), [0.0, 0.0]);
        assert_eq!(t.at(0.5), [1.0, -2.0]);
        assert_eq!(t.at(1.5), [2.0, -2.0]);
        assert_eq!(t.at(2.0), [2.0, 0.0]);
        assert_eq!(t.at(2.01), [0.0, 0.0]);
    }

    #[test]
    fn errors_name_the_line() {
        let e = TorqueTable::parse("t,tau1,tau2\n0,0,0\n1,x,0\n").unwrap_err();
        assert_eq!(e.line, 3);
        let e = TorqueTable::parse("0,0,0\n\n0,1,1\n").unwrap_err();
        assert_eq!(e.line, 3, "{e}");
        assert!(e.message.contains("increase"));
        assert_eq!(TorqueTable::parse("0,1\n").unwrap_err().line, 1);
        assert_eq!(TorqueTable::parse("").unwrap_err().line, 0);
        assert_eq!(TorqueTable::parse("t,a,b\n").unwrap_err().line, 1);
        assert_eq!(TorqueTable::parse("0,nan,0\n").unwrap_err().line, 1);
    }
}
