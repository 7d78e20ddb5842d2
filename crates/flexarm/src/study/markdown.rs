//! A markdown document built up in order: headings, paragraphs, tables, figures.

use std::fmt::Write as _;

/// A markdown document being written.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Markdown {
    text: String,
}

impl Markdown {
    /// An empty document.
    pub fn new() -> Self {
        Self::default()
    }

    /// A heading of `level` (1 = `#`).
    pub fn heading(&mut self, level: usize, title: &str) {
        let _ = writeln!(self.text, "{} {title}\n", "#".repeat(level.max(1)));
    }

    /// A paragraph (blank line after).
    pub fn para(&mut self, text: &str) {
        let _ = writeln!(self.text, "{}\n", text.trim_end());
    }

    /// A bullet list.
    pub fn bullets<S: AsRef<str>>(&mut self, items: &[S]) {
        for i in items {
            let _ = writeln!(self.text, "- {}", i.as_ref());
        }
        self.text.push('\n');
    }

    /// A table with `header` and `rows` (cells are written as given; `|` is escaped).
    pub fn table<S: AsRef<str>>(&mut self, header: &[&str], rows: &[Vec<S>]) {
        let esc = |s: &str| s.replace('|', "\\|");
        let _ = writeln!(self.text, "| {} |", header.join(" | "));
        let _ = writeln!(
            self.text,
            "|{}|",
            header.iter().map(|_| "---").collect::<Vec<_>>().join("|")
        );
        for r in rows {
            let cells: Vec<String> = r.iter().map(|c| esc(c.as_ref())).collect();
            let _ = writeln!(self.text, "| {} |", cells.join(" | "));
        }
        self.text.push('\n');
    }

    /// An embedded image `file` (relative path) with alt text `alt`, then its caption.
    pub fn figure(&mut self, file: &str, alt: &str, caption: &str) {
        let _ = writeln!(self.text, "![{alt}]({file})\n");
        self.para(caption);
    }

    /// The document so far.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// This document followed by `rest`.
    pub fn then(mut self, rest: Markdown) -> Self {
        self.text.push_str(&rest.text);
        self
    }
}

/// `x` with `digits` significant digits, or `n/a` for None / non-finite values.
pub fn num(x: Option<f64>, digits: usize) -> String {
    match x {
        Some(v) if v.is_finite() => {
            if v == 0.0 {
                return "0".into();
            }
            let mag = v.abs().log10().floor() as i32;
            let dec = (digits as i32 - 1 - mag).max(0) as usize;
            if !(-4..6).contains(&mag) {
                format!("{v:.prec$e}", prec = digits.saturating_sub(1))
            } else {
                format!("{v:.dec$}")
            }
        }
        _ => "n/a".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_the_requested_significant_digits() {
        assert_eq!(num(Some(0.012345), 3), "0.0123");
        assert_eq!(num(Some(123.456), 3), "123");
        assert_eq!(num(Some(1.5e-6), 2), "1.5e-6");
        assert_eq!(num(Some(0.0), 3), "0");
        assert_eq!(num(None, 3), "n/a");
        assert_eq!(num(Some(f64::NAN), 3), "n/a");
    }

    #[test]
    fn tables_and_figures_are_markdown() {
        let mut m = Markdown::new();
        m.heading(2, "A");
        m.table(&["x", "y"], &[vec!["1", "a|b"]]);
        m.figure("f.png", "alt", "Caption.");
        assert_eq!(
            m.as_str(),
            "## A\n\n| x | y |\n|---|---|\n| 1 | a\\|b |\n\n![alt](f.png)\n\nCaption.\n\n"
        );
    }
}
