//! The International Standard Atmosphere (ISA 1976, U.S. Standard Atmosphere) from sea level to
//! 20 km geopotential altitude (`docs/method.md` §"Flight conditions"): the troposphere with its
//! lapse rate, then the isothermal lower stratosphere. Density and speed of sound in SI, and in
//! the unit system a model's label names.

use crate::units::UnitSystem;

/// Sea-level temperature (K) and pressure (Pa), the troposphere's lapse rate (K/m).
const T0: f64 = 288.15;
const P0: f64 = 101_325.0;
const LAPSE: f64 = 0.0065;
/// The tropopause: its altitude (m), temperature (K) and pressure (Pa).
const H11: f64 = 11_000.0;
const T11: f64 = 216.65;
const P11: f64 = 22_632.06;
/// g₀ M / (R* L) of the troposphere's pressure law, and R* T₁₁ / (g₀ M) (m) of the
/// stratosphere's scale height.
const EXPONENT: f64 = 5.255_88;
const SCALE_HEIGHT: f64 = 6_341.62;
/// The specific gas constant of air (J/(kg K)) and its ratio of specific heats.
const R_AIR: f64 = 287.052_87;
const GAMMA: f64 = 1.4;
/// The highest altitude tabulated here (m).
pub const MAX_ALTITUDE: f64 = 20_000.0;

/// The air at one altitude, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Air {
    /// K.
    pub temperature: f64,
    /// Pa.
    pub pressure: f64,
    /// kg/m³.
    pub density: f64,
    /// m/s.
    pub speed_of_sound: f64,
}

/// The standard atmosphere at geopotential altitude `h` (m), `0 ≤ h ≤ 20 000` (clamped to it).
pub fn isa(h: f64) -> Air {
    let h = h.clamp(0.0, MAX_ALTITUDE);
    let (temperature, pressure) = if h <= H11 {
        let t = T0 - LAPSE * h;
        (t, P0 * (t / T0).powf(EXPONENT))
    } else {
        (T11, P11 * (-(h - H11) / SCALE_HEIGHT).exp())
    };
    Air {
        temperature,
        pressure,
        density: pressure / (R_AIR * temperature),
        speed_of_sound: (GAMMA * R_AIR * temperature).sqrt(),
    }
}

/// The density and speed of sound of the standard atmosphere at `h` (m) in `system`'s units.
pub fn isa_in(h: f64, system: UnitSystem) -> (f64, f64) {
    let air = isa(h);
    (
        system.density_from_si(air.density),
        system.length_from_si(air.speed_of_sound),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sea_level_and_the_tropopause() {
        let a = isa(0.0);
        assert!((a.density - 1.225).abs() < 1e-4);
        assert!((a.speed_of_sound - 340.294).abs() < 1e-3);
        // Continuous at 11 km, to the rounding of the published constants (0.02 Pa in 22632).
        let (below, above) = (isa(H11 - 1e-6), isa(H11 + 1e-6));
        assert!((below.pressure - above.pressure).abs() < 0.05);
        assert!((below.temperature - above.temperature).abs() < 1e-6);
    }
}
