//! Values as YAML text: numbers in their shortest exact form, strings in the quoting style
//! they had where the new value allows it. Nothing here knows the schema.

use std::fmt::Write;

use saphyr_parser::ScalarStyle;

/// A value to write: what a key of the text holds, whatever the schema calls it.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Value<'v> {
    /// A real, written by [`num`].
    Num(f64),
    /// A count.
    Int(usize),
    /// A name of an enum (a plain word).
    Word(&'static str),
    /// A string.
    Str(&'v str),
    /// A list of numbers, written as a flow sequence.
    List(&'v [f64]),
}

impl PartialEq for Value<'_> {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Value::Num(a), Value::Num(b)) => a == b,
            (Value::Int(a), Value::Int(b)) => a == b,
            (Value::Word(a), Value::Word(b)) => a == b,
            (Value::Str(a), Value::Str(b)) => a == b,
            (Value::List(a), Value::List(b)) => a == b,
            _ => false,
        }
    }
}

impl Value<'_> {
    /// The value in place of a scalar of `style` (`None`: a new scalar).
    pub fn render(&self, style: Option<ScalarStyle>) -> String {
        match *self {
            Value::Str(s) => render_string(s, style),
            _ => self.written(),
        }
    }

    /// The value as the full writer writes it: strings always double-quoted.
    pub fn written(&self) -> String {
        match *self {
            Value::Num(v) => num(v),
            Value::Int(n) => n.to_string(),
            Value::Word(w) => w.to_string(),
            Value::Str(s) => quoted(s),
            Value::List(v) => list(v),
        }
    }

    /// The value as a message shows it (strings as Rust writes them, in double quotes).
    pub fn shown(&self) -> String {
        match *self {
            Value::Str(s) => format!("{s:?}"),
            _ => self.written(),
        }
    }

    /// Whether the value is its kind's default (0, the empty string); a name or a list never
    /// is.
    pub fn is_default(&self) -> bool {
        match self {
            Value::Num(x) => *x == 0.0,
            Value::Int(n) => *n == 0,
            Value::Str(s) => s.is_empty(),
            Value::Word(_) | Value::List(_) => false,
        }
    }
}

/// A list of numbers as a flow sequence: `[0.02, 0.03]`.
fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| num(*x)).collect();
    format!("[{}]", items.join(", "))
}

/// The shortest decimal text that parses back to exactly `v`.
pub fn num(v: f64) -> String {
    let plain = format!("{v}");
    let exp = format!("{v:e}");
    if exp.len() < plain.len() { exp } else { plain }
}

/// A YAML double-quoted scalar (the escapes are JSON's, which YAML shares).
pub(crate) fn quoted(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            // Control characters are not printable YAML; write them as escapes.
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The style a rendered scalar is written in.
pub(crate) fn style_of(text: &str) -> ScalarStyle {
    match text.as_bytes().first() {
        Some(b'\'') => ScalarStyle::SingleQuoted,
        Some(b'"') => ScalarStyle::DoubleQuoted,
        _ => ScalarStyle::Plain,
    }
}

/// A string scalar in `style` where the value allows it, else plain where that reads back as
/// the same string, else double-quoted.
pub(crate) fn render_string(s: &str, style: Option<ScalarStyle>) -> String {
    let controls = s.chars().any(char::is_control);
    match style {
        Some(ScalarStyle::SingleQuoted) if !controls => format!("'{}'", s.replace('\'', "''")),
        Some(ScalarStyle::DoubleQuoted) => double_quoted(s),
        _ if plain_ok(s) => s.to_string(),
        _ => double_quoted(s),
    }
}

fn double_quoted(s: &str) -> String {
    // JSON's double-quoted string is valid YAML.
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}

/// Whether `s` can be written as a plain scalar anywhere (block or flow) and read back as the
/// same string.
fn plain_ok(s: &str) -> bool {
    let Some(first) = s.chars().next() else {
        return false;
    };
    if s.trim() != s
        || "-?:,[]{}#&*!|>'\"%@`".contains(first)
        || s.contains(": ")
        || s.contains(" #")
        || s.ends_with(':')
        || s.chars()
            .any(|c| c.is_control() || matches!(c, ',' | '[' | ']' | '{' | '}'))
    {
        return false;
    }
    matches!(serde_yaml::from_str::<serde_yaml::Value>(s), Ok(serde_yaml::Value::String(v)) if v == s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strings_keep_their_style() {
        assert_eq!(render_string("wing", Some(ScalarStyle::Plain)), "wing");
        assert_eq!(render_string("a: b", Some(ScalarStyle::Plain)), "\"a: b\"");
        assert_eq!(render_string("true", Some(ScalarStyle::Plain)), "\"true\"");
        assert_eq!(render_string("12", None), "\"12\"");
        assert_eq!(
            render_string("it's", Some(ScalarStyle::SingleQuoted)),
            "'it''s'"
        );
        assert_eq!(render_string("x", Some(ScalarStyle::DoubleQuoted)), "\"x\"");
        assert_eq!(render_string("", None), "\"\"");
        assert_eq!(render_string("tip tank", None), "tip tank");
        assert_eq!(render_string("a, b", None), "\"a, b\"");
    }
}
