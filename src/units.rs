//! Units. The library computes circular frequencies ω in rad/s everywhere; cycles per second
//! are for people, and this is the one place that converts. And the unit systems a model's
//! `units` label can name: their unit names, and the conversion of SI quantities (the standard
//! atmosphere's) into them.

use std::f64::consts::TAU;

/// Hz of a circular frequency ω (rad/s).
pub fn hz(omega: f64) -> f64 {
    omega / TAU
}

/// Circular frequency ω (rad/s) of a frequency in Hz.
pub fn omega(hz: f64) -> f64 {
    hz * TAU
}

/// A consistent system of units that a model's `units` label names
/// (`docs/method.md` §"Units"): `in-lb-s`, `ft-slug-s`, or SI (also `N-m-kg`, `m-kg-s`, and `SI (m, kg, s)` as
/// the Goland wing writes it). Any other label (`nondimensional`, none) names no system: the
/// inputs are only required to be consistent, and a unit would be a guess.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnitSystem {
    /// Inch, pound (force), second: mass in lb·s²/in.
    InLbS,
    /// Foot, slug, second: force in lb.
    FtSlugS,
    /// Metre, kilogram, second: force in N.
    Si,
}

/// One pound force in newtons, and the inch and foot in metres (exact by definition).
const LBF: f64 = 4.448_221_615_260_5;
const INCH: f64 = 0.0254;
const FOOT: f64 = 0.3048;

impl UnitSystem {
    /// The system a `units` label names, if it is one of the known ones.
    pub fn of(label: &str) -> Option<UnitSystem> {
        let l = label.trim().to_ascii_lowercase();
        let first = l
            .split(|c: char| c.is_whitespace() || c == '(' || c == ',')
            .next()
            .unwrap_or("");
        match first {
            "in-lb-s" | "in-lbf-s" => Some(UnitSystem::InLbS),
            "ft-slug-s" | "ft-lb-s" | "ft-lbf-s" => Some(UnitSystem::FtSlugS),
            "si" | "n-m-kg" | "m-kg-s" | "n-m-kg-s" | "m-n-kg" => Some(UnitSystem::Si),
            _ => None,
        }
    }

    /// The length unit: `in`, `ft`, `m`.
    pub fn length(self) -> &'static str {
        match self {
            UnitSystem::InLbS => "in",
            UnitSystem::FtSlugS => "ft",
            UnitSystem::Si => "m",
        }
    }

    /// The speed unit: `in/s`, `ft/s`, `m/s`.
    pub fn speed(self) -> &'static str {
        match self {
            UnitSystem::InLbS => "in/s",
            UnitSystem::FtSlugS => "ft/s",
            UnitSystem::Si => "m/s",
        }
    }

    /// The density unit: `lb·s²/in⁴`, `slug/ft³`, `kg/m³`.
    pub fn density(self) -> &'static str {
        match self {
            UnitSystem::InLbS => "lb·s²/in⁴",
            UnitSystem::FtSlugS => "slug/ft³",
            UnitSystem::Si => "kg/m³",
        }
    }

    /// The pressure unit: `lb/in²`, `lb/ft²`, `Pa`.
    pub fn pressure(self) -> &'static str {
        match self {
            UnitSystem::InLbS => "lb/in²",
            UnitSystem::FtSlugS => "lb/ft²",
            UnitSystem::Si => "Pa",
        }
    }

    /// A length in metres in this system.
    pub fn length_from_si(self, metres: f64) -> f64 {
        match self {
            UnitSystem::InLbS => metres / INCH,
            UnitSystem::FtSlugS => metres / FOOT,
            UnitSystem::Si => metres,
        }
    }

    /// A density in kg/m³ in this system (the mass unit is the force unit per
    /// length/s²: lb·s²/in, the slug).
    pub fn density_from_si(self, kg_per_m3: f64) -> f64 {
        let (mass, length) = match self {
            UnitSystem::InLbS => (LBF / INCH, INCH),
            UnitSystem::FtSlugS => (LBF / FOOT, FOOT),
            UnitSystem::Si => (1.0, 1.0),
        };
        kg_per_m3 * length.powi(3) / mass
    }
}

/// `v` with `digits` significant figures, plain notation for everyday magnitudes (1e-4 up to
/// 1e9) and scientific notation outside them, so no magnitude prints hundreds of digits.
pub fn sig(v: f64, digits: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-4..9).contains(&mag) {
        return format!("{:.*e}", digits.saturating_sub(1), v);
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sea_level_air_in_every_system() {
        // 1.225 kg/m³ is 0.0023769 slug/ft³ and 1.1462e-7 lb·s²/in⁴ (the standard values).
        let rho = 1.225;
        assert!((UnitSystem::FtSlugS.density_from_si(rho) - 2.3769e-3).abs() < 1e-7);
        assert!((UnitSystem::InLbS.density_from_si(rho) / 1.1462e-7 - 1.0).abs() < 1e-4);
        assert_eq!(UnitSystem::Si.density_from_si(rho), rho);
        assert!((UnitSystem::InLbS.length_from_si(1.0) - 39.370_078_740_157_48).abs() < 1e-12);
        assert_eq!(UnitSystem::of("SI (m, kg, s)"), Some(UnitSystem::Si));
        assert_eq!(UnitSystem::of("in-lb-s"), Some(UnitSystem::InLbS));
        assert_eq!(UnitSystem::of("nondimensional"), None);
    }
}
