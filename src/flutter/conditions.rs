//! Flight conditions: the flutter analysis of one model at several densities or altitudes
//! (`docs/method.md` §"Flight conditions"). The strip integrals and the modes are the same for
//! every condition; only the air changes, so each condition costs one p-k march (and the
//! static divergence problem, already solved once for all densities).

use serde::Serialize;

use super::FlutterError;
use super::divergence::{Divergence, divergence};
use super::pk::{FlutterPoint, Instability, InstabilityKind, p_k};
use super::strips::ModalAero;
use crate::atmosphere;
use crate::model::{Condition, Model};
use crate::units::UnitSystem;

/// The air of one condition, in the model's units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Air {
    /// The standard atmosphere's altitude it comes from, metres (`None`: a density given).
    pub altitude_m: Option<f64>,
    pub density: f64,
    /// `None`: incompressible.
    pub speed_of_sound: Option<f64>,
}

/// The analysis at one condition. Serialized as an entry of `conditions` in
/// `wingmodes flutter --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConditionResult {
    pub altitude_m: Option<f64>,
    pub density: f64,
    pub speed_of_sound: Option<f64>,
    /// The lowest flutter instability (with its Mach number where compressible).
    pub flutter: Option<FlutterPoint>,
    /// The static divergence (cantilever case).
    pub divergence: Option<Divergence>,
    /// Every instability up to `speed_max`.
    pub instabilities: Vec<Instability>,
}

/// The air of each condition of the model (`aero.conditions`): an altitude gives ISA's
/// density and, where the model is compressible (it has a `speed_of_sound`), ISA's speed of
/// sound, both in the model's units; a density gives itself and its own speed of sound, or
/// the model's.
pub fn air_of(model: &Model) -> Vec<Air> {
    let Some(a) = &model.aero else {
        return Vec::new();
    };
    let system = UnitSystem::of(&model.units);
    a.conditions
        .iter()
        .map(|c| condition_air(c, a.speed_of_sound, system))
        .collect()
}

fn condition_air(c: &Condition, model_sound: Option<f64>, system: Option<UnitSystem>) -> Air {
    match (c.altitude, system) {
        (Some(h), Some(s)) => {
            let (density, sound) = atmosphere::isa_in(h, s);
            Air {
                altitude_m: Some(h),
                density,
                speed_of_sound: model_sound.map(|_| sound),
            }
        }
        _ => Air {
            altitude_m: None,
            density: c.density.unwrap_or(0.0),
            speed_of_sound: c.speed_of_sound.or(model_sound),
        },
    }
}

/// The flutter point, divergence and instabilities of `modal`'s model at each of `airs`.
pub fn analyze_conditions(
    modal: &ModalAero,
    airs: &[Air],
) -> Result<Vec<ConditionResult>, FlutterError> {
    airs.iter()
        .map(|air| {
            let mut m = modal.clone();
            m.density = air.density;
            m.speed_of_sound = air.speed_of_sound;
            let pk = p_k(&m, &[m.speed_max])?;
            let divergence = if m.rigid_count() == 0 {
                divergence(&m, m.speed_max)?
            } else {
                None
            };
            Ok(ConditionResult {
                altitude_m: air.altitude_m,
                density: air.density,
                speed_of_sound: air.speed_of_sound,
                flutter: pk
                    .instabilities
                    .iter()
                    .find(|i| i.kind == InstabilityKind::Flutter)
                    .map(|i| i.point(&m)),
                divergence,
                instabilities: pk.instabilities,
            })
        })
        .collect()
}
