//! Text for people. The numerical modules return numbers (ω in rad/s, determinants as
//! [`SignedLog`]) and typed notes; this module is where the library turns them into words,
//! in Hz, for the command line, the workbench and anyone else who prints them.

use std::fmt;

use crate::determinant::{SignedLog, SweepNote};
use crate::estimate::EstimateNote;
use crate::exact::Unpaired;
use crate::solver::Warning;
use crate::units::hz;

pub use crate::units::sig;

/// Text that is safe to print on one terminal line: control characters (an escape sequence in
/// a model's name, a newline in a file name) are shown as `\u{1b}`-style escapes instead of
/// acting on the terminal.
pub fn printable(s: &str) -> std::borrow::Cow<'_, str> {
    if !s.chars().any(char::is_control) {
        return std::borrow::Cow::Borrowed(s);
    }
    std::borrow::Cow::Owned(
        s.chars()
            .map(|c| {
                if c.is_control() {
                    c.escape_unicode().to_string()
                } else {
                    c.to_string()
                }
            })
            .collect(),
    )
}

/// Scientific notation from a signed logarithm, with `digits` decimals in the mantissa. It
/// never overflows: a determinant of 10^450 is printed as `1.234e+450`.
pub fn sci(d: SignedLog, digits: usize) -> String {
    if d.sign == 0.0 {
        return format!("{:.*e}", digits, 0.0);
    }
    let mut e = d.log10.floor();
    let mut mant = 10f64.powf(d.log10 - e);
    let rounded = format!("{:.*}", digits, mant);
    if rounded.starts_with("10") {
        mant /= 10.0;
        e += 1.0;
    }
    let sign = if d.sign < 0.0 { "-" } else { "" };
    format!("{sign}{:.*}e{:+03}", digits, mant, e as i64)
}

impl fmt::Display for SweepNote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            SweepNote::Separated {
                roots,
                from,
                to,
                sign_changes,
            } => write!(
                f,
                "{roots} roots between {} and {} Hz (one sweep step; {sign_changes} sign change(s) seen): separated by Sturm bisection",
                sig(hz(from), 7),
                sig(hz(to), 7),
            ),
            SweepNote::CountMismatch {
                found,
                expected,
                omega_max,
            } => write!(
                f,
                "found {found} roots but the Sturm count is {expected} below {} Hz",
                sig(hz(omega_max), 7)
            ),
        }
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::SpringUnused { case } => write!(
                f,
                "the suspension spring acts in the symmetric case only: it is not used in the {case} case"
            ),
            Warning::SpringNotMoved { coupling } => write!(
                f,
                "the suspension spring sits on the elastic axis (e = 0), so the {coupling}-only analysis, which has no heave, does not move it: it is not used"
            ),
            Warning::Trimmed { modes } => write!(
                f,
                "{modes} mode{} at the top of the spectrum lie beyond what double precision resolves next to the first (over about 1e6 times its frequency) and {} left out; fewer functions (N, M) show fewer",
                if *modes == 1 { "" } else { "s" },
                if *modes == 1 { "is" } else { "are" }
            ),
            Warning::DependentDropped { functions } => write!(
                f,
                "{functions} function{} of the basis {} a combination of the others to within 1e-5 and {} left out",
                if *functions == 1 { "" } else { "s" },
                if *functions == 1 { "is" } else { "are" },
                if *functions == 1 { "was" } else { "were" }
            ),
            Warning::UnenrichedMasses { count } => write!(
                f,
                "{count} point mass{} beyond the {} heaviest {} in the mass matrix but {} no functions of {} own: convergence near {} is slower",
                if *count == 1 { "" } else { "es" },
                crate::basis::enrichment::MAX_ENRICHED_MASSES,
                if *count == 1 { "is" } else { "are" },
                if *count == 1 { "has" } else { "have" },
                if *count == 1 { "its" } else { "their" },
                if *count == 1 { "it" } else { "them" }
            ),
        }
    }
}

impl fmt::Display for EstimateNote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EstimateNote::RigidCountsDiffer { ritz, reference } => write!(
                f,
                "the Ritz solution has {ritz} rigid modes and the finite-element reference {reference}: nothing is paired, no error estimate"
            ),
            EstimateNote::ShapesDisagree { modes } => {
                let list: Vec<String> = modes.iter().map(|m| m.to_string()).collect();
                write!(
                    f,
                    "mode{} {}: the shape disagrees with the reference mode at the same position (MAC < {}); the estimate covers the neighbouring reference modes",
                    if modes.len() == 1 { "" } else { "s" },
                    list.join(", "),
                    crate::estimate::MAC_THRESHOLD
                )
            }
            EstimateNote::FewerReferenceModes { reference, ritz } => write!(
                f,
                "the finite-element reference has {reference} finite modes, the Ritz solution {ritz}: the modes above {reference} have no counterpart and no estimate"
            ),
            EstimateNote::AboveReference { computed } => write!(
                f,
                "the reference was computed for the first {computed} elastic modes; the estimates above are bounds from the highest of them"
            ),
        }
    }
}

impl fmt::Display for Unpaired {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the exact root search bracketed only {} of the {} roots below {} Hz on a {}-point grid \
             (roots closer than the grid step, or repeated): no exact values are paired",
            self.found,
            self.wanted,
            sig(hz(self.omega_max), 7),
            self.grid
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sci_notation_beyond_f64_range() {
        let v = SignedLog {
            sign: -1.0,
            log10: 450.0 + 1.234f64.log10(),
        };
        assert_eq!(sci(v, 3), "-1.234e+450");
        let v = SignedLog {
            sign: 1.0,
            log10: -2.0,
        };
        assert_eq!(sci(v, 2), "1.00e-02");
    }
}
