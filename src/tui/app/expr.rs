//! What the edit prompt accepts: a number, which is the new value (signed or not: `-70`
//! sets −70), or one of four changes relative to the current value, `*x`, `/x`, `+x%` and
//! `-x%`. Anything else is refused with a one-line reason; nothing is evaluated beyond that
//! (`3.5e9*1.1` is refused, so a typo can never be read as arithmetic).

use std::fmt;

use thiserror::Error;

/// A parsed edit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EditExpr {
    /// The new value.
    Set(f64),
    /// `*x`: the value times x.
    Times(f64),
    /// `/x`: the value divided by x.
    Divide(f64),
    /// `+x%` or `-x%`: the value times (1 + p/100), p signed.
    Percent(f64),
    /// The `+` and `-` keys: the value times (or divided by) x, to 15 significant figures, so
    /// that `-` takes back `+` exactly and a step writes a decimal the user would have typed
    /// (`0.02625`, not `0.026250000000000002`). `up`: times, else divided.
    Step { x: f64, up: bool },
}

/// `v` to 15 significant figures (every such decimal has a double of its own).
fn significant_15(v: f64) -> f64 {
    format!("{v:.14e}").parse().unwrap_or(v)
}

impl EditExpr {
    /// Whether the result depends on the current value.
    pub fn is_relative(self) -> bool {
        !matches!(self, EditExpr::Set(_))
    }

    /// The new value for the current value `v`: `*1.1` gives `v * 1.1`, `/4` gives `v / 4`,
    /// `+10%` gives `v * (1 + 10/100)`, each stored as the shortest decimal that rounds to the
    /// product at 15 significant figures (`+10%` on 5.846e9 is 6430600000, not the
    /// 6430600000.000001 of the binary product): a relative edit means a decimal, and the
    /// file then says the decimal. A number typed is kept as typed.
    pub fn apply(self, v: f64) -> f64 {
        match self {
            EditExpr::Set(x) => x,
            EditExpr::Times(x) => significant_15(v * x),
            EditExpr::Divide(x) => significant_15(v / x),
            EditExpr::Percent(p) => significant_15(v * (1.0 + p / 100.0)),
            EditExpr::Step { x, up: true } => significant_15(v * x),
            EditExpr::Step { x, up: false } => significant_15(v / x),
        }
    }
}

impl fmt::Display for EditExpr {
    /// As typed, in the shortest form: `*1.1`, `/2`, `+10%`, `-5%`, `8e9`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use crate::model::num;
        match *self {
            EditExpr::Set(x) => f.write_str(&num(x)),
            EditExpr::Times(x) => write!(f, "*{}", num(x)),
            EditExpr::Divide(x) => write!(f, "/{}", num(x)),
            EditExpr::Percent(p) if p < 0.0 => write!(f, "-{}%", num(-p)),
            EditExpr::Percent(p) => write!(f, "+{}%", num(p)),
            EditExpr::Step { x, up: true } => write!(f, "*{}", num(x)),
            EditExpr::Step { x, up: false } => write!(f, "/{}", num(x)),
        }
    }
}

/// How to write an edit, for refusals and the prompt.
pub const SYNTAX: &str = "a number sets the value; *x, /x, +x% and -x% change it";

/// A plain decimal number: digits with an optional sign, point and exponent (what `f64`'s
/// parser takes, less `inf`, `NaN` and the like).
fn number(t: &str) -> Option<f64> {
    let t = t.trim();
    let body = t.strip_prefix(['+', '-']).unwrap_or(t);
    let starts_ok = body.starts_with(|c: char| c.is_ascii_digit() || c == '.');
    let chars_ok = body
        .chars()
        .all(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-'));
    if !starts_ok || !chars_ok {
        return None;
    }
    t.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Why what was typed is not an edit (each message quotes it).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum ExprError {
    /// Only blanks.
    #[error("nothing typed ({SYNTAX})")]
    Empty,
    /// Not a number, nor one of the four relative forms of one.
    #[error("'{0}' is not a number ({SYNTAX})")]
    NotANumber(String),
    /// `/0`.
    #[error("'{0}' divides by zero")]
    DividesByZero(String),
    /// `x%` without its sign.
    #[error("'{0}': a percentage needs its sign, +x% or -x% (a plain number sets the value)")]
    UnsignedPercent(String),
}

/// What was typed, as a message quotes it: in full up to 32 characters, else its first 24 and
/// how long it was, so that the reason after it stays on the status line.
fn quoted(t: &str) -> String {
    let n = t.chars().count();
    if n <= 32 {
        t.to_string()
    } else {
        format!(
            "{}… ({n} characters)",
            t.chars().take(24).collect::<String>()
        )
    }
}

/// Parse what was typed (surrounding blanks ignored).
pub fn parse(text: &str) -> Result<EditExpr, ExprError> {
    let t = text.trim();
    if t.is_empty() {
        return Err(ExprError::Empty);
    }
    let not_a_number = || ExprError::NotANumber(quoted(t));
    if let Some(rest) = t.strip_prefix('*') {
        let x = number(rest).ok_or_else(not_a_number)?;
        return Ok(EditExpr::Times(x));
    }
    if let Some(rest) = t.strip_prefix('/') {
        let x = number(rest).ok_or_else(not_a_number)?;
        if x == 0.0 {
            return Err(ExprError::DividesByZero(quoted(t)));
        }
        return Ok(EditExpr::Divide(x));
    }
    if let Some(rest) = t.strip_suffix('%') {
        let sign = match rest.chars().next() {
            Some('+') => 1.0,
            Some('-') => -1.0,
            _ => {
                return Err(ExprError::UnsignedPercent(quoted(t)));
            }
        };
        let p = number(&rest[1..]).ok_or_else(not_a_number)?;
        if rest[1..].trim_start().starts_with(['+', '-']) {
            return Err(not_a_number());
        }
        return Ok(EditExpr::Percent(sign * p));
    }
    number(t).map(EditExpr::Set).ok_or_else(not_a_number)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A refusal of a long paste quotes its start and its length, and the reason still fits
    /// on a status line.
    #[test]
    fn a_long_entry_is_quoted_short() {
        let long = "9".repeat(5000);
        let e = parse(&long).unwrap_err().to_string();
        assert!(
            e.starts_with(&format!(
                "'{}… (5000 characters)' is not a number",
                "9".repeat(24)
            )),
            "{e}"
        );
        assert!(e.chars().count() < 120, "{e}");
        assert_eq!(
            parse("abc").unwrap_err().to_string(),
            format!("'abc' is not a number ({SYNTAX})")
        );
    }

    #[test]
    fn plain_numbers_are_absolute() {
        assert_eq!(parse("9"), Ok(EditExpr::Set(9.0)));
        assert_eq!(parse(" -70 "), Ok(EditExpr::Set(-70.0)));
        assert_eq!(parse("+5"), Ok(EditExpr::Set(5.0)));
        assert_eq!(parse("1.2e10"), Ok(EditExpr::Set(1.2e10)));
        assert_eq!(parse(".5"), Ok(EditExpr::Set(0.5)));
        assert_eq!(parse("-1e-3"), Ok(EditExpr::Set(-1e-3)));
    }

    #[test]
    fn four_relative_forms() {
        // the products to 15 significant figures: the decimals a user means
        let v = 3.569e9;
        assert_eq!(parse("*1.1").unwrap().apply(v), 3.9259e9);
        assert_eq!(parse("/4").unwrap().apply(v), v / 4.0);
        assert_eq!(parse("+10%").unwrap().apply(v), 3.9259e9);
        assert_eq!(parse("-10%").unwrap().apply(v), 3.2121e9);
        assert_eq!(parse("+10%").unwrap().apply(5.846e9), 6.4306e9);
        assert_eq!(parse("* 2").unwrap().apply(v), 2.0 * v);
        assert!(parse("-10%").unwrap().is_relative());
        assert!(!parse("-10").unwrap().is_relative());
        assert_eq!(parse("+2.5%").unwrap().to_string(), "+2.5%");
        assert_eq!(parse("-5%").unwrap().to_string(), "-5%");
    }

    #[test]
    fn everything_else_is_refused_with_a_reason() {
        for t in [
            "",
            "abc",
            "3.569e9*1.1",
            "8e99x",
            "NaN",
            "inf",
            "*",
            "*x",
            "10%",
            "+-5%",
            "1,5",
            "--3",
            "*inf",
            "e5",
        ] {
            let e = parse(t).unwrap_err().to_string();
            assert!(!e.contains('\n'), "{t}: {e}");
        }
        assert!(
            parse("/0")
                .unwrap_err()
                .to_string()
                .contains("divides by zero")
        );
        assert!(parse("10%").unwrap_err().to_string().contains("+x%"));
        assert!(parse("abc").unwrap_err().to_string().contains("*x"));
    }
}
