//! Field values of bulk-data entries: integer, real (with Nastran's exponent shorthand), blank,
//! character. Source: MSC Nastran Quick Reference Guide, "Format of Bulk Data Entries".

use std::fmt;

/// The value of one field, classified as Nastran does when it reads the entry.
#[derive(Debug, Clone, PartialEq)]
pub enum Field {
    /// Nothing but blanks.
    Blank,
    /// Digits with an optional sign: `12`, `-3`, `+5`.
    Int(i64),
    /// A number with a decimal point and optional exponent: `1.5`, `.5-3`, `7.00+10`, `1.0D+3`.
    Real(f64),
    /// Anything else, upper-cased (Nastran is case-insensitive): `THRU`, `WR01`, `AIL-LFT`.
    Text(String),
}

impl Field {
    /// Classifies a field as written (surrounding blanks are ignored).
    pub fn parse(raw: &str) -> Field {
        let s = raw.trim();
        if s.is_empty() {
            return Field::Blank;
        }
        if let Some(i) = parse_int(s) {
            return Field::Int(i);
        }
        if let Some(x) = parse_real(s) {
            return Field::Real(x);
        }
        Field::Text(s.to_uppercase())
    }

    /// True for a blank field.
    pub fn is_blank(&self) -> bool {
        matches!(self, Field::Blank)
    }

    /// What kind of value this is, for error messages: "blank", "an integer", …
    pub fn kind(&self) -> &'static str {
        match self {
            Field::Blank => "blank",
            Field::Int(_) => "an integer",
            Field::Real(_) => "a real number",
            Field::Text(_) => "a character string",
        }
    }
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Field::Blank => Ok(()),
            Field::Int(i) => write!(f, "{i}"),
            Field::Real(x) => write!(f, "{x:?}"),
            Field::Text(s) => f.write_str(s),
        }
    }
}

/// Parses a Nastran integer: an optional sign and decimal digits only (no decimal point).
pub fn parse_int(s: &str) -> Option<i64> {
    let s = s.trim();
    let digits = s.strip_prefix(['+', '-']).unwrap_or(s);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    s.parse().ok()
}

/// Parses a Nastran real: an optional sign, digits with a decimal point (required, as the QRG
/// says), then an optional exponent written `E±n`, `D±n` or the shorthand `±n` (`7.00+10`).
/// Values that overflow to infinity are refused.
pub fn parse_real(s: &str) -> Option<f64> {
    let b = s.trim().as_bytes();
    let mut out = String::with_capacity(b.len() + 2);
    let mut i = 0;
    if let Some(&c @ (b'+' | b'-')) = b.first() {
        if c == b'-' {
            out.push('-');
        }
        i = 1;
    }
    let (mut digits, mut point) = (0usize, false);
    while let Some(&c) = b.get(i) {
        match c {
            b'0'..=b'9' => digits += 1,
            b'.' if !point => point = true,
            _ => break,
        }
        out.push(char::from(c));
        i += 1;
    }
    if digits == 0 || !point {
        return None;
    }
    if let Some(&c) = b.get(i) {
        match c {
            b'E' | b'e' | b'D' | b'd' => i += 1,
            b'+' | b'-' => {}
            _ => return None,
        }
        out.push('e');
        if let Some(&s @ (b'+' | b'-')) = b.get(i) {
            out.push(char::from(s));
            i += 1;
        }
        let start = i;
        while let Some(&c) = b.get(i) {
            if !c.is_ascii_digit() {
                return None;
            }
            out.push(char::from(c));
            i += 1;
        }
        if i == start {
            return None;
        }
    }
    let x: f64 = out.parse().ok()?;
    x.is_finite().then_some(x)
}
