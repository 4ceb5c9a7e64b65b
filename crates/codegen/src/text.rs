//! Float literals and sanitised text shared by the emitters.
//!
//! A finite f64 v is written as the shortest decimal string s with parse(s) = v exactly
//! (the round-trip property), in the common subset of Rust, Python 3 and C99 float
//! literal syntax: `-?D+(.D+)?(e-?D+)?` with a `.` or an `e` always present, so that the
//! literal is a float in every language. Free text (plant names, reasons, dates) is cut
//! down to printable ASCII without `*`, `\`, `"` or `??`, which cannot end or escape a
//! C block comment, a Rust line comment or a Python docstring.
//!
//! # References
//! - Rust `core::fmt` documentation: `Debug` for f64 prints the shortest representation
//!   that round-trips (Steele–White / Grisu / Ryu family).
//! - ISO/IEC 9899:1999 §6.4.4.2 (floating constants), §5.2.1.1 (trigraphs), §6.4.9
//!   (comments); Python Language Reference §2.4.6 (floating point literals).

/// The exact float literal of a finite `v`, or `None` for NaN and ±∞.
///
/// ```
/// use s2c_codegen::float_literal;
/// assert_eq!(float_literal(0.1).as_deref(), Some("0.1"));
/// assert_eq!(float_literal(-0.0).as_deref(), Some("-0.0"));
/// assert_eq!(float_literal(1e300).as_deref(), Some("1e300"));
/// assert_eq!(float_literal(5e-324).as_deref(), Some("5e-324"));
/// assert_eq!(float_literal(f64::NAN), None);
/// ```
pub fn float_literal(v: f64) -> Option<String> {
    if !v.is_finite() {
        return None;
    }
    let mut s = format!("{v:?}");
    // Debug already writes `1.0` or `1e16`; guard anyway so an integer never appears
    // (an integer literal is a type error in a Rust f64 array).
    if !s.contains(['.', 'e']) {
        s.push_str(".0");
    }
    Some(s)
}

/// A number for the documentation: the exact literal when finite, else `inf`, `-inf`, `NaN`.
pub(crate) fn doc_number(v: f64) -> String {
    match float_literal(v) {
        Some(s) => s,
        None if v.is_nan() => "NaN".to_string(),
        None if v > 0.0 => "inf".to_string(),
        None => "-inf".to_string(),
    }
}

/// Printable ASCII for comments and docstrings: common maths symbols are spelt out,
/// characters that could close or escape a comment or string become `_`, controls and
/// line breaks become spaces, anything else non-ASCII becomes `?` (never two in a row,
/// which could start a C trigraph).
pub(crate) fn comment_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    // The norm subscript reads as in the rest of the text: ‖T‖∞ -> ||T||_inf.
    let s = s.replace("‖∞", "||_inf");
    for c in s.chars() {
        let piece: &str = match c {
            'γ' => "gamma",
            'α' => "alpha",
            'ρ' => "rho",
            'λ' => "lambda",
            'ε' => "eps",
            'ψ' | 'Ψ' => "Psi",
            '∞' => "inf",
            '≤' => "<=",
            '≥' => ">=",
            '≠' => "!=",
            '‖' => "||",
            '−' | '–' | '—' => "-",
            '×' => "x",
            '·' => ".",
            '*' | '\\' | '"' => "_",
            c if c.is_ascii_control() || c == '\u{2028}' || c == '\u{2029}' => " ",
            c if c.is_ascii() => {
                out.push(c);
                continue;
            }
            _ => "?",
        };
        out.push_str(piece);
    }
    // No `??` (C99 trigraph introducer): keep the first `?`, the next becomes `_`.
    while out.contains("??") {
        out = out.replace("??", "?_");
    }
    out
}

/// Plant name for text: [`comment_text`], trimmed and cut to 80 characters.
pub(crate) fn clean_name(s: &str) -> String {
    let t = comment_text(s);
    t.trim().chars().take(80).collect()
}

/// A lowercase identifier stem `[a-z0-9_]+` not starting with a digit, from a plant name.
pub(crate) fn ident_stem(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    // One `_` per run of other characters, none at the ends.
    while s.contains("__") {
        s = s.replace("__", "_");
    }
    let mut s = s.trim_matches('_').to_string();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, 'p');
    }
    s.chars().take(64).collect()
}

/// Greedy word wrap of one paragraph to lines of at most `width` characters (longer words
/// stay whole).
pub(crate) fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.len() + 1 + word.len() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comment_text_removes_terminators() {
        let s = comment_text("a*/b\"\"\"c\\\nd??/e /* f ρ");
        assert!(!s.contains("*/") && !s.contains("/*"));
        assert!(!s.contains('"') && !s.contains('\\') && !s.contains('\n'));
        assert!(!s.contains("??"));
        assert!(s.ends_with("rho"));
        assert!(s.is_ascii());
    }

    #[test]
    fn ident_stem_is_an_identifier() {
        assert_eq!(ident_stem("NN1"), "nn1");
        assert_eq!(ident_stem("9x-y"), "p9x_y");
        assert_eq!(ident_stem("a */ b__"), "a_b");
        assert_eq!(ident_stem(""), "p");
    }

    #[test]
    fn wrap_respects_width() {
        let lines = wrap("aa bb cc dd ee", 5);
        assert_eq!(lines, vec!["aa bb", "cc dd", "ee"]);
    }
}
