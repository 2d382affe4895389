//! Field paths: where a number lives in a model (`stations[2].EI`, `fuselage.mass`,
//! `analysis.omega_max`). One type names every field for validation messages, for the
//! workbench's editing and for the command line's flags, so a field added to the schema gets
//! its name, its value access and its messages in one place.

use std::fmt;

use super::registry;
use super::registry::block::{AERO, ANALYSIS, FUSELAGE, POINT_MASSES, STATIONS, SUSPENSION};
use super::schema::{Model, Station, StructuralDamping};

/// A quantity of a station row, in schema order: the beam's six, then the aerodynamic two.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StationField {
    X,
    M,
    Me,
    Im,
    Ei,
    Gj,
    /// Chord normal to the elastic axis (optional; required with an `aero` block).
    Chord,
    /// Elastic-axis position as a fraction of the chord (optional like `Chord`).
    Ea,
}

impl StationField {
    /// The beam quantities every station has, in the order of the schema and the Stations
    /// table.
    pub const BEAM: [StationField; 6] = [
        StationField::X,
        StationField::M,
        StationField::Me,
        StationField::Im,
        StationField::Ei,
        StationField::Gj,
    ];

    /// The aerodynamic section data (optional; required on every station once the model has
    /// an `aero` block).
    pub const AERO: [StationField; 2] = [StationField::Chord, StationField::Ea];

    /// Every station quantity, in schema order.
    pub const ALL: [StationField; 8] = [
        StationField::X,
        StationField::M,
        StationField::Me,
        StationField::Im,
        StationField::Ei,
        StationField::Gj,
        StationField::Chord,
        StationField::Ea,
    ];

    /// The schema name (the registry's key: the variants are in its order).
    pub fn name(self) -> &'static str {
        registry::STATION[self as usize].key
    }
}

/// A quantity of a point mass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PointMassField {
    X,
    Mass,
    Me,
    Im,
}

impl PointMassField {
    pub const ALL: [PointMassField; 4] = [
        PointMassField::X,
        PointMassField::Mass,
        PointMassField::Me,
        PointMassField::Im,
    ];

    /// The schema name (the registry's key: the variants are in its order, after `name`).
    pub fn name(self) -> &'static str {
        registry::POINT_MASS[1 + self as usize].key
    }
}

/// A quantity of the half fuselage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FuselageField {
    Mass,
    E,
    PitchInertia,
    RollInertia,
}

impl FuselageField {
    pub const ALL: [FuselageField; 4] = [
        FuselageField::Mass,
        FuselageField::E,
        FuselageField::PitchInertia,
        FuselageField::RollInertia,
    ];

    /// The schema name (the registry's key: the variants are in its order).
    pub fn name(self) -> &'static str {
        registry::FUSELAGE[self as usize].key
    }
}

/// A quantity of the suspension spring.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SuspensionField {
    Stiffness,
    E,
}

impl SuspensionField {
    pub const ALL: [SuspensionField; 2] = [SuspensionField::Stiffness, SuspensionField::E];

    /// The schema name (the registry's key: the variants are in its order).
    pub fn name(self) -> &'static str {
        registry::SUSPENSION[self as usize].key
    }
}

/// An analysis setting: stored in a model's `analysis` block, or given directly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Setting {
    BendingModes,
    TorsionModes,
    OmegaMax,
    SweepPoints,
}

impl Setting {
    pub const ALL: [Setting; 4] = [
        Setting::BendingModes,
        Setting::TorsionModes,
        Setting::OmegaMax,
        Setting::SweepPoints,
    ];

    /// The schema name (the registry's key: the variants are in its order, after the three
    /// names of enums).
    pub fn name(self) -> &'static str {
        registry::ANALYSIS[3 + self as usize].key
    }
}

/// A quantity of one flight condition (`aero.conditions[i]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ConditionField {
    Altitude,
    Density,
    SpeedOfSound,
}

impl ConditionField {
    pub const ALL: [ConditionField; 3] = [
        ConditionField::Altitude,
        ConditionField::Density,
        ConditionField::SpeedOfSound,
    ];

    /// The schema name (the registry's key: the variants are in its order).
    pub fn name(self) -> &'static str {
        registry::CONDITION[self as usize].key
    }
}

/// A quantity of the `aero` block.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AeroField {
    Density,
    SpeedMax,
    SpeedPoints,
    LiftSlope,
    Modes,
    /// `structural_damping` as one value for every mode.
    StructuralDamping,
    /// `structural_damping[i]`: one entry of a per-mode list.
    ModeDamping(usize),
    SpeedOfSound,
    /// `conditions[i].NAME`.
    Condition(usize, ConditionField),
}

impl AeroField {
    /// The block's single-valued settings, in schema order.
    pub const ALL: [AeroField; 7] = [
        AeroField::Density,
        AeroField::SpeedMax,
        AeroField::SpeedPoints,
        AeroField::LiftSlope,
        AeroField::Modes,
        AeroField::StructuralDamping,
        AeroField::SpeedOfSound,
    ];

    /// The schema key (of the list, for an entry of one), from the registry: the single
    /// settings are [`AeroField::ALL`], in its order.
    pub fn name(self) -> &'static str {
        let i = match self {
            AeroField::Density => 0,
            AeroField::SpeedMax => 1,
            AeroField::SpeedPoints => 2,
            AeroField::LiftSlope => 3,
            AeroField::Modes => 4,
            AeroField::StructuralDamping | AeroField::ModeDamping(_) => 5,
            AeroField::SpeedOfSound => 6,
            AeroField::Condition(..) => return registry::CONDITIONS,
        };
        registry::AERO[i].key
    }

    /// Whether the quantity is a count (a whole number) rather than a real.
    pub fn is_count(self) -> bool {
        matches!(self, AeroField::SpeedPoints | AeroField::Modes)
    }
}

impl fmt::Display for AeroField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            AeroField::ModeDamping(i) => write!(f, "structural_damping[{i}]"),
            AeroField::Condition(i, q) => write!(f, "conditions[{i}].{}", q.name()),
            q => f.write_str(q.name()),
        }
    }
}

/// The path of a field, written as in the YAML schema.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Field {
    Semispan,
    SweepDeg,
    /// The station table as a whole (too few rows; no mass anywhere).
    Stations,
    /// `stations[i].NAME` (0-based row).
    Station(usize, StationField),
    /// `point_masses[i].NAME`.
    PointMass(usize, PointMassField),
    /// `fuselage.NAME`.
    Fuselage(FuselageField),
    /// `suspension.NAME`.
    Suspension(SuspensionField),
    /// `analysis.NAME`: a default stored in a model file.
    Analysis(Setting),
    /// `aero.NAME`.
    Aero(AeroField),
    /// `NAME`: a setting given to the library directly (the command line maps these to its
    /// flags).
    Setting(Setting),
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Field::Semispan => f.write_str("semispan"),
            Field::SweepDeg => f.write_str("sweep_deg"),
            Field::Stations => f.write_str(STATIONS),
            Field::Station(i, s) => write!(f, "{STATIONS}[{i}].{}", s.name()),
            Field::PointMass(i, p) => write!(f, "{POINT_MASSES}[{i}].{}", p.name()),
            Field::Fuselage(q) => write!(f, "{FUSELAGE}.{}", q.name()),
            Field::Suspension(q) => write!(f, "{SUSPENSION}.{}", q.name()),
            Field::Analysis(s) => write!(f, "{ANALYSIS}.{}", s.name()),
            Field::Aero(q) => write!(f, "{AERO}.{q}"),
            Field::Setting(s) => f.write_str(s.name()),
        }
    }
}

impl Station {
    /// The quantity `field`; `None` only for aerodynamic data the station does not have.
    pub fn get(&self, field: StationField) -> Option<f64> {
        Some(match field {
            StationField::X => self.x,
            StationField::M => self.m,
            StationField::Me => self.me,
            StationField::Im => self.im,
            StationField::Ei => self.ei,
            StationField::Gj => self.gj,
            StationField::Chord => return self.chord,
            StationField::Ea => return self.ea,
        })
    }

    /// Set the quantity `field` (the aerodynamic data becomes present).
    pub fn set(&mut self, field: StationField, value: f64) {
        match field {
            StationField::X => self.x = value,
            StationField::M => self.m = value,
            StationField::Me => self.me = value,
            StationField::Im => self.im = value,
            StationField::Ei => self.ei = value,
            StationField::Gj => self.gj = value,
            StationField::Chord => self.chord = Some(value),
            StationField::Ea => self.ea = Some(value),
        }
    }
}

/// The largest count a real given to [`Model::set_value`] may stand for (beyond it a count is
/// refused by validation anyway, and the conversion would lose the value).
const MAX_COUNT_VALUE: f64 = 1e15;

/// A real that stands for a count: finite, whole and not negative.
fn as_count(v: f64) -> Option<usize> {
    (v.is_finite() && v >= 0.0 && v.fract() == 0.0 && v <= MAX_COUNT_VALUE).then_some(v as usize)
}

impl Model {
    /// The number at `field`, if it is a number of this model (a station or point mass that
    /// does not exist, aerodynamic data the model does not have, the station table as a whole
    /// and the analysis settings are not). An `aero` setting left out of the file has its
    /// default value; its counts come as whole reals.
    pub fn value(&self, field: Field) -> Option<f64> {
        Some(match field {
            Field::Semispan => self.semispan,
            Field::SweepDeg => self.sweep_deg,
            Field::Station(i, s) => return self.stations.get(i)?.get(s),
            Field::Aero(q) => {
                let a = self.aero.as_ref()?;
                match q {
                    AeroField::Density => a.density,
                    AeroField::SpeedMax => a.speed_max,
                    AeroField::SpeedPoints => a.speed_points() as f64,
                    AeroField::LiftSlope => a.lift_slope(),
                    AeroField::Modes => a.modes() as f64,
                    AeroField::StructuralDamping => match &a.structural_damping {
                        None => 0.0,
                        Some(StructuralDamping::All(g)) => *g,
                        Some(StructuralDamping::PerMode(_)) => return None,
                    },
                    AeroField::ModeDamping(i) => match &a.structural_damping {
                        Some(StructuralDamping::PerMode(v)) => *v.get(i)?,
                        _ => return None,
                    },
                    // 0 stands for "incompressible" (no speed of sound).
                    AeroField::SpeedOfSound => a.speed_of_sound.unwrap_or(0.0),
                    AeroField::Condition(i, c) => {
                        let cond = a.conditions.get(i)?;
                        match c {
                            ConditionField::Altitude => cond.altitude?,
                            ConditionField::Density => cond.density?,
                            ConditionField::SpeedOfSound => cond.speed_of_sound?,
                        }
                    }
                }
            }
            Field::PointMass(i, q) => {
                let p = self.point_masses.get(i)?;
                match q {
                    PointMassField::X => p.x,
                    PointMassField::Mass => p.mass,
                    PointMassField::Me => p.me,
                    PointMassField::Im => p.im,
                }
            }
            Field::Fuselage(q) => {
                let f = &self.fuselage;
                match q {
                    FuselageField::Mass => f.mass,
                    FuselageField::E => f.e,
                    FuselageField::PitchInertia => f.pitch_inertia,
                    FuselageField::RollInertia => f.roll_inertia,
                }
            }
            Field::Suspension(q) => match q {
                SuspensionField::Stiffness => self.suspension.stiffness,
                SuspensionField::E => self.suspension.e,
            },
            Field::Stations | Field::Analysis(_) | Field::Setting(_) => return None,
        })
    }

    /// Set the number at `field`; false (and no change) where [`Model::value`] has none, and
    /// for an `aero` count given a value that is not a whole number ≥ 0. A station's
    /// aerodynamic data can be set where it was absent; the `aero` block itself is not
    /// created here. The model is not validated here.
    pub fn set_value(&mut self, field: Field, v: f64) -> bool {
        let slot: &mut f64 = match field {
            Field::Semispan => &mut self.semispan,
            Field::SweepDeg => &mut self.sweep_deg,
            Field::Aero(q) => {
                let Some(a) = self.aero.as_mut() else {
                    return false;
                };
                match q {
                    AeroField::Density => &mut a.density,
                    AeroField::SpeedMax => &mut a.speed_max,
                    AeroField::LiftSlope => {
                        a.lift_slope = Some(v);
                        return true;
                    }
                    AeroField::StructuralDamping => {
                        if matches!(a.structural_damping, Some(StructuralDamping::PerMode(_))) {
                            return false;
                        }
                        a.structural_damping = Some(StructuralDamping::All(v));
                        return true;
                    }
                    AeroField::ModeDamping(i) => match &mut a.structural_damping {
                        Some(StructuralDamping::PerMode(list)) if i < list.len() => &mut list[i],
                        _ => return false,
                    },
                    AeroField::SpeedOfSound => {
                        // 0 makes the flow incompressible: the key goes.
                        a.speed_of_sound = (v != 0.0).then_some(v);
                        return true;
                    }
                    AeroField::Condition(i, c) => {
                        let Some(cond) = a.conditions.get_mut(i) else {
                            return false;
                        };
                        let slot = match c {
                            ConditionField::Altitude => &mut cond.altitude,
                            ConditionField::Density => &mut cond.density,
                            ConditionField::SpeedOfSound => &mut cond.speed_of_sound,
                        };
                        if slot.is_none() {
                            return false;
                        }
                        *slot = Some(v);
                        return true;
                    }
                    AeroField::SpeedPoints | AeroField::Modes => {
                        let Some(n) = as_count(v) else {
                            return false;
                        };
                        if q == AeroField::SpeedPoints {
                            a.speed_points = Some(n);
                        } else {
                            a.modes = Some(n);
                        }
                        return true;
                    }
                }
            }
            Field::Station(i, s) => match self.stations.get_mut(i) {
                Some(st) => {
                    st.set(s, v);
                    return true;
                }
                None => return false,
            },
            Field::PointMass(i, q) => match self.point_masses.get_mut(i) {
                Some(p) => match q {
                    PointMassField::X => &mut p.x,
                    PointMassField::Mass => &mut p.mass,
                    PointMassField::Me => &mut p.me,
                    PointMassField::Im => &mut p.im,
                },
                None => return false,
            },
            Field::Fuselage(q) => match q {
                FuselageField::Mass => &mut self.fuselage.mass,
                FuselageField::E => &mut self.fuselage.e,
                FuselageField::PitchInertia => &mut self.fuselage.pitch_inertia,
                FuselageField::RollInertia => &mut self.fuselage.roll_inertia,
            },
            Field::Suspension(q) => match q {
                SuspensionField::Stiffness => &mut self.suspension.stiffness,
                SuspensionField::E => &mut self.suspension.e,
            },
            Field::Stations | Field::Analysis(_) | Field::Setting(_) => return false,
        };
        *slot = v;
        true
    }
}
