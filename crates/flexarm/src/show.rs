//! How numbers appear in messages: a value such as 1e-300 is shown as `1e-300`, not as
//! the three hundred digits of Rust's plain `Display`.

/// Longest plain decimal a message keeps as it is (characters, sign and point included).
const MAX_PLAIN: usize = 16;
/// Longest integer a message keeps as it is (64-bit integers and their neighbours stay).
const MAX_INTEGER: usize = 24;

/// `x` for a message: plain decimal when short, exponent notation otherwise.
pub fn num(x: f64) -> String {
    let plain = x.to_string();
    if plain.len() <= MAX_PLAIN || !x.is_finite() {
        plain
    } else {
        format!("{x:e}")
    }
}

/// `text` with every long plain number (a decimal of more than `MAX_PLAIN` (16) characters
/// or an integer of more than `MAX_INTEGER` (24) digits, not part of a word such as a hash
/// or a file name) rewritten in exponent notation.
pub fn tidy_numbers(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    while i < b.len() {
        let starts = (b[i].is_ascii_digit()
            || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit)))
            && (i == 0 || !(word(b[i - 1]) || b"./-".contains(&b[i - 1])));
        if !starts {
            let ch = text[i..].chars().next().unwrap_or(' ');
            out.push(ch);
            i += ch.len_utf8();
            continue;
        }
        let mut j = i + 1;
        let mut dot = false;
        while j < b.len()
            && (b[j].is_ascii_digit()
                || (b[j] == b'.' && !dot && b.get(j + 1).is_some_and(u8::is_ascii_digit)))
        {
            dot |= b[j] == b'.';
            j += 1;
        }
        let token = &text[i..j];
        let free = j == b.len() || !word(b[j]);
        match token.parse::<f64>() {
            Ok(x)
                if free
                    && x.is_finite()
                    && token.len() > if dot { MAX_PLAIN } else { MAX_INTEGER } =>
            {
                // Only where the exponent form is clearly shorter (runs of zeros).
                let e = format!("{x:e}");
                if e.len() + 4 < token.len() {
                    out += &e;
                } else {
                    out += token;
                }
            }
            _ => out += token,
        }
        i = j;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiny_and_huge_values_use_exponents() {
        assert_eq!(num(1e-300), "1e-300");
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(-2.5e20), "-2.5e20");
        let plain = format!("link2.density = {}: must be > 0 (kg/m^3)", 1e-300_f64);
        assert!(plain.len() > 300);
        assert_eq!(
            tidy_numbers(&plain),
            "link2.density = 1e-300: must be > 0 (kg/m^3)"
        );
        assert_eq!(
            tidy_numbers(&format!("[{}, 3]", -1e-200_f64)),
            "[-1e-200, 3]"
        );
        assert_eq!(tidy_numbers(&format!("E = {}", 2e300_f64)), "E = 2e300");
        let ints =
            "integers within -9223372036854775808 to 9223372036854775807, not 99999999999999999999";
        assert_eq!(tidy_numbers(ints), ints);
    }

    #[test]
    fn short_numbers_words_and_hashes_are_left_alone() {
        for s in [
            "payload.mass = -1: must be >= 0 (kg)",
            "out.tmp-12345678901234567890/x",
            "sha 0123456789012345678901234567890abc",
            "version 0.1.0, t = 0.000123 s",
            "at t = 0.34600000000000003 s",
        ] {
            assert_eq!(tidy_numbers(s), s);
        }
    }
}
