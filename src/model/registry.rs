//! The schema's keys, declared once: one table per block of a model file, each key with its
//! kind, whether the file may leave it out, and how to read and write it on the model.
//!
//! Everything that walks the schema key by key goes through these tables: the patcher
//! (`patch.rs`), the comparison of two models ([`super::changes`], which the workbench's
//! recovery view shows) and the full writer ([`Model::to_yaml`]). The field paths of
//! `field.rs` take their names from them, and through those the sensitivities' names
//! (`crate::sensitivity`, the command line's JSON). A key added here is patched, compared and
//! written everywhere; the tests edit every key of every shipped model alone and check all
//! three, and check that serde's keys of the schema types are the tables' keys.

use std::str::FromStr;

use super::schema::{
    Aero, AnalysisDefaults, BasisKind, Case, Condition, Coupling, Fuselage, Model, PointMass,
    Station, StructuralDamping, Suspension,
};
use super::yaml::Value;

/// What a key holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    /// A real.
    Num,
    /// A count.
    Int,
    /// One of these names.
    Word(&'static [&'static str]),
    /// A string.
    Str,
    /// One real, or a list of reals.
    NumOrList,
}

/// Whether a file may leave a key out, and what that means.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Presence {
    /// The key is always there.
    Required,
    /// The key may be left out; the value is then its default (0, the empty string). The full
    /// writer writes the default (`written`) or leaves the key out.
    Defaulted { written: bool },
    /// The key may be left out; the value is then absent.
    Optional,
}

/// One key of a block whose values live in a `T`.
pub(crate) struct FieldSpec<T: 'static> {
    /// The key, as the file spells it.
    pub key: &'static str,
    /// What the key holds (the tests edit every key by it).
    #[cfg_attr(not(test), expect(dead_code, reason = "read by the tests"))]
    pub kind: Kind,
    pub presence: Presence,
    /// The value; `None` only for an [`Presence::Optional`] key that is absent.
    pub get: for<'v> fn(&'v T) -> Option<Value<'v>>,
    /// Set the value (`None`: make an optional key absent); false, and no change, for a value
    /// of another kind, a name that is not one of the kind's, or `None` for a key that cannot
    /// be absent.
    #[cfg_attr(not(test), expect(dead_code, reason = "read by the tests"))]
    pub set: fn(&mut T, Option<Value<'_>>) -> bool,
}

impl<T> FieldSpec<T> {
    /// Whether the file may leave the key out.
    pub fn optional(&self) -> bool {
        self.presence != Presence::Required
    }

    /// Whether the full writer leaves this value out.
    pub fn left_out(&self, v: &Value) -> bool {
        self.presence == (Presence::Defaulted { written: false }) && v.is_default()
    }
}

/// The keys of the top level's lists and blocks.
pub(crate) mod block {
    /// The station table.
    pub const STATIONS: &str = "stations";
    /// The half fuselage ([`super::FUSELAGE`]).
    pub const FUSELAGE: &str = "fuselage";
    /// The point masses ([`super::POINT_MASS`]).
    pub const POINT_MASSES: &str = "point_masses";
    /// The suspension spring ([`super::SUSPENSION`]).
    pub const SUSPENSION: &str = "suspension";
    /// The analysis defaults ([`super::ANALYSIS`]).
    pub const ANALYSIS: &str = "analysis";
    /// The aerodynamic data ([`super::AERO`]).
    pub const AERO: &str = "aero";
}

/// The top-level keys in the order the schema (and [`Model::to_yaml`]) has them: the scalars
/// of [`TOP`], then the lists and blocks.
pub(crate) const TOP_KEYS: [&str; 10] = [
    "name",
    "units",
    "semispan",
    "sweep_deg",
    block::STATIONS,
    block::FUSELAGE,
    block::POINT_MASSES,
    block::SUSPENSION,
    block::ANALYSIS,
    block::AERO,
];

fn num(slot: &mut f64, v: Option<Value>) -> bool {
    match v {
        Some(Value::Num(x)) => *slot = x,
        _ => return false,
    }
    true
}

fn opt_num(slot: &mut Option<f64>, v: Option<Value>) -> bool {
    match v {
        Some(Value::Num(x)) => *slot = Some(x),
        None => *slot = None,
        _ => return false,
    }
    true
}

fn opt_int(slot: &mut Option<usize>, v: Option<Value>) -> bool {
    match v {
        Some(Value::Int(n)) => *slot = Some(n),
        None => *slot = None,
        _ => return false,
    }
    true
}

fn opt_word<W: FromStr>(slot: &mut Option<W>, v: Option<Value>) -> bool {
    match v {
        Some(Value::Word(w)) => match w.parse() {
            Ok(w) => *slot = Some(w),
            Err(_) => return false,
        },
        None => *slot = None,
        _ => return false,
    }
    true
}

fn string(slot: &mut String, v: Option<Value>) -> bool {
    match v {
        Some(Value::Str(s)) => *slot = s.to_string(),
        _ => return false,
    }
    true
}

/// A required real.
const fn required<T>(
    key: &'static str,
    get: for<'v> fn(&'v T) -> Option<Value<'v>>,
    set: fn(&mut T, Option<Value<'_>>) -> bool,
) -> FieldSpec<T> {
    FieldSpec {
        key,
        kind: Kind::Num,
        presence: Presence::Required,
        get,
        set,
    }
}

/// A real that reads as 0 where the file leaves it out (and is written all the same).
const fn defaulted<T>(
    key: &'static str,
    get: for<'v> fn(&'v T) -> Option<Value<'v>>,
    set: fn(&mut T, Option<Value<'_>>) -> bool,
) -> FieldSpec<T> {
    FieldSpec {
        key,
        kind: Kind::Num,
        presence: Presence::Defaulted { written: true },
        get,
        set,
    }
}

/// An optional value of `kind`.
const fn optional<T>(
    key: &'static str,
    kind: Kind,
    get: for<'v> fn(&'v T) -> Option<Value<'v>>,
    set: fn(&mut T, Option<Value<'_>>) -> bool,
) -> FieldSpec<T> {
    FieldSpec {
        key,
        kind,
        presence: Presence::Optional,
        get,
        set,
    }
}

/// The names of an enum, from its `ALL` and `as_str`.
macro_rules! names {
    ($t:ty, $n:literal) => {{
        const NAMES: [&str; $n] = {
            let mut out = [""; $n];
            let mut i = 0;
            while i < $n {
                out[i] = <$t>::ALL[i].as_str();
                i += 1;
            }
            out
        };
        &NAMES
    }};
}

/// The top level's scalars.
pub(crate) const TOP: &[FieldSpec<Model>] = &[
    FieldSpec {
        key: "name",
        kind: Kind::Str,
        presence: Presence::Required,
        get: |m| Some(Value::Str(&m.name)),
        set: |m, v| string(&mut m.name, v),
    },
    FieldSpec {
        key: "units",
        kind: Kind::Str,
        presence: Presence::Defaulted { written: false },
        get: |m| Some(Value::Str(&m.units)),
        set: |m, v| string(&mut m.units, v),
    },
    required(
        "semispan",
        |m| Some(Value::Num(m.semispan)),
        |m, v| num(&mut m.semispan, v),
    ),
    defaulted(
        "sweep_deg",
        |m| Some(Value::Num(m.sweep_deg)),
        |m, v| num(&mut m.sweep_deg, v),
    ),
];

/// A station row (`stations[i]`).
pub(crate) const STATION: &[FieldSpec<Station>] = &[
    required("x", |s| Some(Value::Num(s.x)), |s, v| num(&mut s.x, v)),
    required("m", |s| Some(Value::Num(s.m)), |s, v| num(&mut s.m, v)),
    required("me", |s| Some(Value::Num(s.me)), |s, v| num(&mut s.me, v)),
    required("Im", |s| Some(Value::Num(s.im)), |s, v| num(&mut s.im, v)),
    required("EI", |s| Some(Value::Num(s.ei)), |s, v| num(&mut s.ei, v)),
    required("GJ", |s| Some(Value::Num(s.gj)), |s, v| num(&mut s.gj, v)),
    optional(
        "chord",
        Kind::Num,
        |s| s.chord.map(Value::Num),
        |s, v| opt_num(&mut s.chord, v),
    ),
    optional(
        "ea",
        Kind::Num,
        |s| s.ea.map(Value::Num),
        |s, v| opt_num(&mut s.ea, v),
    ),
];

/// A point mass (`point_masses[i]`).
pub(crate) const POINT_MASS: &[FieldSpec<PointMass>] = &[
    FieldSpec {
        key: "name",
        kind: Kind::Str,
        presence: Presence::Defaulted { written: true },
        get: |p| Some(Value::Str(&p.name)),
        set: |p, v| string(&mut p.name, v),
    },
    required("x", |p| Some(Value::Num(p.x)), |p, v| num(&mut p.x, v)),
    required(
        "mass",
        |p| Some(Value::Num(p.mass)),
        |p, v| num(&mut p.mass, v),
    ),
    defaulted("me", |p| Some(Value::Num(p.me)), |p, v| num(&mut p.me, v)),
    defaulted("Im", |p| Some(Value::Num(p.im)), |p, v| num(&mut p.im, v)),
];

/// The half fuselage (`fuselage`).
pub(crate) const FUSELAGE: &[FieldSpec<Fuselage>] = &[
    defaulted(
        "mass",
        |f| Some(Value::Num(f.mass)),
        |f, v| num(&mut f.mass, v),
    ),
    defaulted("e", |f| Some(Value::Num(f.e)), |f, v| num(&mut f.e, v)),
    defaulted(
        "pitch_inertia",
        |f| Some(Value::Num(f.pitch_inertia)),
        |f, v| num(&mut f.pitch_inertia, v),
    ),
    defaulted(
        "roll_inertia",
        |f| Some(Value::Num(f.roll_inertia)),
        |f, v| num(&mut f.roll_inertia, v),
    ),
];

/// The suspension spring (`suspension`).
pub(crate) const SUSPENSION: &[FieldSpec<Suspension>] = &[
    defaulted(
        "stiffness",
        |s| Some(Value::Num(s.stiffness)),
        |s, v| num(&mut s.stiffness, v),
    ),
    defaulted("e", |s| Some(Value::Num(s.e)), |s, v| num(&mut s.e, v)),
];

/// The analysis defaults (`analysis`).
pub(crate) const ANALYSIS: &[FieldSpec<AnalysisDefaults>] = &[
    optional(
        "case",
        Kind::Word(names!(Case, 3)),
        |a| a.case.map(|c| Value::Word(c.as_str())),
        |a, v| opt_word(&mut a.case, v),
    ),
    optional(
        "coupling",
        Kind::Word(names!(Coupling, 3)),
        |a| a.coupling.map(|c| Value::Word(c.as_str())),
        |a, v| opt_word(&mut a.coupling, v),
    ),
    optional(
        "basis",
        Kind::Word(names!(BasisKind, 2)),
        |a| a.basis.map(|c| Value::Word(c.as_str())),
        |a, v| opt_word(&mut a.basis, v),
    ),
    optional(
        "bending_modes",
        Kind::Int,
        |a| a.bending_modes.map(Value::Int),
        |a, v| opt_int(&mut a.bending_modes, v),
    ),
    optional(
        "torsion_modes",
        Kind::Int,
        |a| a.torsion_modes.map(Value::Int),
        |a, v| opt_int(&mut a.torsion_modes, v),
    ),
    optional(
        "omega_max",
        Kind::Num,
        |a| a.omega_max.map(Value::Num),
        |a, v| opt_num(&mut a.omega_max, v),
    ),
    optional(
        "sweep_points",
        Kind::Int,
        |a| a.sweep_points.map(Value::Int),
        |a, v| opt_int(&mut a.sweep_points, v),
    ),
];

/// The `aero` block's settings but its conditions (a list of maps: [`CONDITION`]).
pub(crate) const AERO: &[FieldSpec<Aero>] = &[
    required(
        "density",
        |a| Some(Value::Num(a.density)),
        |a, v| num(&mut a.density, v),
    ),
    required(
        "speed_max",
        |a| Some(Value::Num(a.speed_max)),
        |a, v| num(&mut a.speed_max, v),
    ),
    optional(
        "speed_points",
        Kind::Int,
        |a| a.speed_points.map(Value::Int),
        |a, v| opt_int(&mut a.speed_points, v),
    ),
    optional(
        "lift_slope",
        Kind::Num,
        |a| a.lift_slope.map(Value::Num),
        |a, v| opt_num(&mut a.lift_slope, v),
    ),
    optional(
        "modes",
        Kind::Int,
        |a| a.modes.map(Value::Int),
        |a, v| opt_int(&mut a.modes, v),
    ),
    optional(
        "structural_damping",
        Kind::NumOrList,
        |a| {
            a.structural_damping.as_ref().map(|d| match d {
                StructuralDamping::All(g) => Value::Num(*g),
                StructuralDamping::PerMode(v) => Value::List(v),
            })
        },
        |a, v| {
            a.structural_damping = match v {
                Some(Value::Num(g)) => Some(StructuralDamping::All(g)),
                Some(Value::List(l)) => Some(StructuralDamping::PerMode(l.to_vec())),
                None => None,
                Some(_) => return false,
            };
            true
        },
    ),
    optional(
        "speed_of_sound",
        Kind::Num,
        |a| a.speed_of_sound.map(Value::Num),
        |a, v| opt_num(&mut a.speed_of_sound, v),
    ),
];

/// The key of the `aero` block's list of flight conditions.
pub(crate) const CONDITIONS: &str = "conditions";

/// A flight condition (`aero.conditions[i]`).
pub(crate) const CONDITION: &[FieldSpec<Condition>] = &[
    optional(
        "altitude",
        Kind::Num,
        |c| c.altitude.map(Value::Num),
        |c, v| opt_num(&mut c.altitude, v),
    ),
    optional(
        "density",
        Kind::Num,
        |c| c.density.map(Value::Num),
        |c, v| opt_num(&mut c.density, v),
    ),
    optional(
        "speed_of_sound",
        Kind::Num,
        |c| c.speed_of_sound.map(Value::Num),
        |c, v| opt_num(&mut c.speed_of_sound, v),
    ),
];

/// The values of `t`, key by key, where it has them.
pub(crate) fn values<'v, T>(
    specs: &'static [FieldSpec<T>],
    t: &'v T,
) -> impl Iterator<Item = (&'static str, Value<'v>)> + 'v {
    specs
        .iter()
        .filter_map(move |s| (s.get)(t).map(|v| (s.key, v)))
}

#[cfg(test)]
mod tests;
