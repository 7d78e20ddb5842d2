//! The CSV dialect of `results.csv` (RFC 4180): quoting of fields, numbers in shortest
//! round-trip form, and a parser that tells complete records from a record cut short by a
//! kill, so that the cut tail can be discarded before a sweep resumes.
//!
//! Records end with `\n` (a `\r\n` read back is accepted). A field is quoted when it holds a
//! comma, a double quote, a carriage return or a newline; quotes inside are doubled.

use std::borrow::Cow;

/// A field as it is written: quoted (RFC 4180) when it holds `,`, `"`, `\r` or `\n`.
pub fn quote(field: &str) -> Cow<'_, str> {
    if field.contains([',', '"', '\n', '\r']) {
        Cow::Owned(format!("\"{}\"", field.replace('"', "\"\"")))
    } else {
        Cow::Borrowed(field)
    }
}

/// One record as a line: the fields quoted as needed, joined by commas, ending in `\n`.
pub fn line<S: AsRef<str>>(fields: &[S]) -> String {
    let mut s = String::with_capacity(fields.iter().map(|f| f.as_ref().len() + 1).sum());
    for (i, f) in fields.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        s += &quote(f.as_ref());
    }
    s.push('\n');
    s
}

/// A float in shortest round-trip form, as Rust's `{}` writes it (no exponent; `1` for
/// 1.0, `-0` for -0.0); non-finite values as TOML spells them: `inf`, `-inf`, `nan`.
pub fn float_text(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{v}")
    }
}

/// One complete record read back.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Record {
    /// Line number (1-based) where the record starts.
    pub line: usize,
    /// Its fields, unquoted.
    pub fields: Vec<String>,
}

/// The complete records of a text and where they end.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Parsed {
    /// Every record terminated by a newline outside quotes, in order.
    pub records: Vec<Record>,
    /// Byte length of the text up to and including the last complete record's newline;
    /// anything after it is a record cut short (no final newline, or an open quote).
    pub complete_len: usize,
}

/// Parses `text` into records. Never fails: an unterminated last record (a write cut by
/// a kill) is left out and reported through [`Parsed::complete_len`]; stray quotes inside
/// an unquoted field are kept as text.
pub fn parse(text: &str) -> Parsed {
    let mut records = Vec::new();
    let mut fields = Vec::new();
    let mut field = String::new();
    let mut in_quotes = false;
    let mut quoted = false;
    let (mut line, mut start_line, mut complete_len) = (1, 1, 0);
    let mut chars = text.char_indices().peekable();
    while let Some((i, c)) = chars.next() {
        if in_quotes {
            match c {
                '"' if chars.peek().is_some_and(|(_, n)| *n == '"') => {
                    chars.next();
                    field.push('"');
                }
                '"' => in_quotes = false,
                '\n' => {
                    line += 1;
                    field.push(c);
                }
                _ => field.push(c),
            }
            continue;
        }
        match c {
            '"' if field.is_empty() && !quoted => {
                in_quotes = true;
                quoted = true;
            }
            ',' => {
                fields.push(std::mem::take(&mut field));
                quoted = false;
            }
            '\r' if chars.peek().is_some_and(|(_, n)| *n == '\n') => {}
            '\n' => {
                fields.push(std::mem::take(&mut field));
                records.push(Record {
                    line: start_line,
                    fields: std::mem::take(&mut fields),
                });
                quoted = false;
                line += 1;
                start_line = line;
                complete_len = i + 1;
            }
            _ => field.push(c),
        }
    }
    Parsed {
        records,
        complete_len,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_fields_are_not_quoted() {
        assert_eq!(line(&["a", "1.5", "", "rk"]), "a,1.5,,rk\n");
    }

    #[test]
    fn commas_quotes_and_newlines_are_quoted() {
        assert_eq!(quote("[45, 45]"), "\"[45, 45]\"");
        assert_eq!(quote("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(quote("two\nlines"), "\"two\nlines\"");
        assert_eq!(quote("cr\r"), "\"cr\r\"");
        let fields = ["[45, 45]", "a \"b\", c", "x\ny", "", "plain"];
        let text = line(&fields);
        let p = parse(&text);
        assert_eq!(p.complete_len, text.len());
        assert_eq!(p.records.len(), 1);
        assert_eq!(p.records[0].fields, fields);
    }

    #[test]
    fn floats_are_shortest_round_trip() {
        for v in [
            0.1,
            1.0 / 3.0,
            6.383388082332085e-6,
            1e300,
            -0.0,
            25.0,
            5e-324,
        ] {
            let t = float_text(v);
            assert_eq!(t.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{t}");
        }
        assert_eq!(float_text(1.0), "1");
        assert_eq!(float_text(0.5), "0.5");
        assert_eq!(float_text(-0.0), "-0");
        assert_eq!(float_text(f64::INFINITY), "inf");
        assert_eq!(float_text(f64::NEG_INFINITY), "-inf");
        assert_eq!(float_text(f64::NAN), "nan");
    }

    #[test]
    fn cut_last_line_is_left_out() {
        let text = "k,status\n1,complete\n2,compl";
        let p = parse(text);
        assert_eq!(p.records.len(), 2);
        assert_eq!(p.complete_len, "k,status\n1,complete\n".len());
        assert_eq!(p.records[1].fields, ["1", "complete"]);
    }

    #[test]
    fn cut_inside_a_quoted_newline_is_left_out() {
        // The cut falls right after a newline that belongs to a quoted field.
        let text = "k,reason\n1,ok\n2,\"first line\n";
        let p = parse(text);
        assert_eq!(p.records.len(), 2);
        assert_eq!(p.complete_len, "k,reason\n1,ok\n".len());
    }

    #[test]
    fn empty_text_and_header_only() {
        assert_eq!(
            parse(""),
            Parsed {
                records: vec![],
                complete_len: 0
            }
        );
        let p = parse("a,b\n");
        assert_eq!(p.records.len(), 1);
        assert_eq!(p.complete_len, 4);
    }

    #[test]
    fn crlf_and_line_numbers() {
        let p = parse("a,b\r\n1,\"x\ny\"\r\n3,4\r\n");
        assert_eq!(p.records.len(), 3);
        assert_eq!(p.records[1].fields, ["1", "x\ny"]);
        assert_eq!(p.records[2].line, 4);
        assert_eq!(p.records[2].fields, ["3", "4"]);
    }

    #[test]
    fn empty_fields_and_trailing_comma() {
        let p = parse(",,\n\"\",x,\n");
        assert_eq!(p.records[0].fields, ["", "", ""]);
        assert_eq!(p.records[1].fields, ["", "x", ""]);
    }

    #[test]
    fn stray_quote_in_unquoted_field_is_text() {
        let p = parse("ab\"c,d\n");
        assert_eq!(p.records[0].fields, ["ab\"c", "d"]);
    }
}
