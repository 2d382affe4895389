//! Every rule of the schema, as named checks; the first violation is returned with its field,
//! its rule and the offending value ([`FieldError`]).

use super::error::{FieldError, Rule, Value};
use super::field::{
    AeroField, ConditionField, Field, FuselageField, PointMassField, Setting, StationField,
    SuspensionField,
};
use super::schema::{Aero, Model, PointMass, Station, StructuralDamping};
use crate::units::UnitSystem;

/// Largest number of cantilever functions per field the basis supports: the functions stay
/// accurate to rounding up to n = 40 (`docs/method.md` §"Ritz expansion").
pub const MAX_MODES: usize = 40;
/// Sweep point counts accepted: two points make a line; a million is far beyond any chart.
pub const SWEEP_POINTS: std::ops::RangeInclusive<usize> = 2..=1_000_000;
/// Flutter sweep speed counts accepted: two speeds make a line; each speed costs a p-k solve
/// of every branch, so twenty thousand is already minutes of work.
pub const SPEED_POINTS: std::ops::RangeInclusive<usize> = 2..=20_000;
/// Elastic modes a flutter basis may retain: at most every mode of the largest analysis
/// (N = M = [`MAX_MODES`]).
pub const FLUTTER_MODES: std::ops::RangeInclusive<usize> = 1..=2 * MAX_MODES;
/// Relative slack in the inertia bounds (`Im ≥ me²/m` and the like), so that a value written
/// as exactly the bound is not refused for a rounding error in the product.
const INERTIA_SLACK: f64 = 1e-12;

impl Model {
    /// Check every rule of the schema; the first violation names its field.
    pub fn validate(&self) -> Result<(), FieldError> {
        check_geometry(self)?;
        check_stations(&self.stations)?;
        check_fuselage(self)?;
        for (i, p) in self.point_masses.iter().enumerate() {
            check_point_mass(i, p)?;
        }
        check_suspension(self)?;
        check_analysis(self)?;
        check_aero(self)?;
        if self.total_mass() <= 0.0 {
            return Err(FieldError::new(Field::Stations, Rule::SomeMass, None));
        }
        Ok(())
    }
}

/// Check a count of cantilever functions (0..=[`MAX_MODES`]).
pub fn check_mode_count(field: Field, n: usize) -> Result<(), FieldError> {
    if n > MAX_MODES {
        return Err(FieldError::new(
            field,
            Rule::AtMost(MAX_MODES),
            Some(Value::Count(n)),
        ));
    }
    Ok(())
}

/// Check a sweep point count ([`SWEEP_POINTS`]).
pub fn check_sweep_points(field: Field, p: usize) -> Result<(), FieldError> {
    if !SWEEP_POINTS.contains(&p) {
        return Err(FieldError::new(
            field,
            Rule::Between(*SWEEP_POINTS.start(), *SWEEP_POINTS.end()),
            Some(Value::Count(p)),
        ));
    }
    Ok(())
}

fn fail(field: Field, rule: Rule, v: f64) -> Result<(), FieldError> {
    Err(FieldError::new(field, rule, Some(Value::Real(v))))
}

fn finite(field: Field, v: f64) -> Result<(), FieldError> {
    if !v.is_finite() {
        fail(field, Rule::Finite, v)
    } else if v != 0.0 && !v.is_normal() {
        // A subnormal double (below 2.2e-308) has lost its precision, and ratios against it
        // underflow to zero (a grading loop that doubled that zero never ended).
        fail(field, Rule::Subnormal, v)
    } else {
        Ok(())
    }
}

fn non_negative(field: Field, v: f64) -> Result<(), FieldError> {
    if v < 0.0 {
        fail(field, Rule::NonNegative, v)
    } else {
        Ok(())
    }
}

fn positive(field: Field, v: f64) -> Result<(), FieldError> {
    if v <= 0.0 {
        fail(field, Rule::Positive, v)
    } else {
        Ok(())
    }
}

/// `v ≥ min`, up to [`INERTIA_SLACK`].
fn at_least(field: Field, v: f64, min: f64, rule: Rule) -> Result<(), FieldError> {
    if v < min * (1.0 - INERTIA_SLACK) {
        fail(field, rule, v)
    } else {
        Ok(())
    }
}

fn check_geometry(m: &Model) -> Result<(), FieldError> {
    finite(Field::Semispan, m.semispan)?;
    positive(Field::Semispan, m.semispan)?;
    finite(Field::SweepDeg, m.sweep_deg)?;
    if m.sweep_deg.abs() >= 90.0 {
        return fail(Field::SweepDeg, Rule::SweepBelow90, m.sweep_deg);
    }
    Ok(())
}

/// The station table: enough rows, each row valid, the ends at 0 and 1, x in order.
fn check_stations(st: &[Station]) -> Result<(), FieldError> {
    if st.len() < 2 {
        return Err(FieldError::new(
            Field::Stations,
            Rule::TwoRows,
            Some(Value::Count(st.len())),
        ));
    }
    for (i, s) in st.iter().enumerate() {
        check_station_values(i, s)?;
        check_station_inertia(i, s)?;
    }
    check_station_ends(st)?;
    check_station_order(st)
}

/// Every quantity finite; masses and inertias not negative; stiffnesses positive.
fn check_station_values(i: usize, s: &Station) -> Result<(), FieldError> {
    let f = |q| Field::Station(i, q);
    for q in StationField::ALL {
        if let Some(v) = s.get(q) {
            finite(f(q), v)?;
        }
    }
    non_negative(f(StationField::M), s.m)?;
    non_negative(f(StationField::Im), s.im)?;
    positive(f(StationField::Ei), s.ei)?;
    positive(f(StationField::Gj), s.gj)
}

/// A massless station has no unbalance or inertia; otherwise `Im ≥ me²/m`.
fn check_station_inertia(i: usize, s: &Station) -> Result<(), FieldError> {
    let f = |q| Field::Station(i, q);
    if s.m == 0.0 {
        if s.me != 0.0 {
            return fail(f(StationField::Me), Rule::ZeroWhereMassless, s.me);
        }
        if s.im != 0.0 {
            return fail(f(StationField::Im), Rule::ZeroWhereMassless, s.im);
        }
        return Ok(());
    }
    // me·(me/m): the square of a large me would overflow before the division.
    let min = s.me * (s.me / s.m);
    at_least(f(StationField::Im), s.im, min, Rule::StationInertia { min })
}

fn check_station_ends(st: &[Station]) -> Result<(), FieldError> {
    if st[0].x != 0.0 {
        return fail(
            Field::Station(0, StationField::X),
            Rule::RootAtZero,
            st[0].x,
        );
    }
    let last = st.len() - 1;
    if st[last].x != 1.0 {
        return fail(
            Field::Station(last, StationField::X),
            Rule::TipAtOne,
            st[last].x,
        );
    }
    Ok(())
}

/// The order of the stations around row `i` after an edit of its x, blaming row `i` itself:
/// not below the previous row, not above the next, and not a third row at one x. The whole
/// table's check ([`Model::validate`]) would name the neighbour that is now out of order.
pub fn check_station_x(st: &[Station], i: usize) -> Result<(), FieldError> {
    let Some(s) = st.get(i) else {
        return Ok(());
    };
    let field = Field::Station(i, StationField::X);
    if i > 0 && s.x < st[i - 1].x {
        return fail(
            field,
            Rule::NotDecreasing {
                previous: st[i - 1].x,
            },
            s.x,
        );
    }
    if let Some(next) = st.get(i + 1)
        && s.x > next.x
    {
        return fail(field, Rule::NotAboveNext { next: next.x }, s.x);
    }
    let same = st[i.saturating_sub(2)..(i + 3).min(st.len())]
        .windows(3)
        .any(|w| w[0].x == w[1].x && w[1].x == w[2].x);
    if same {
        return fail(field, Rule::AtMostTwoAtOneX, s.x);
    }
    Ok(())
}

/// x never decreases, and at most two rows (a step) share one x.
fn check_station_order(st: &[Station]) -> Result<(), FieldError> {
    for i in 1..st.len() {
        let field = Field::Station(i, StationField::X);
        if st[i].x < st[i - 1].x {
            return fail(
                field,
                Rule::NotDecreasing {
                    previous: st[i - 1].x,
                },
                st[i].x,
            );
        }
        if i >= 2 && st[i].x == st[i - 1].x && st[i].x == st[i - 2].x {
            return fail(field, Rule::AtMostTwoAtOneX, st[i].x);
        }
    }
    Ok(())
}

fn check_fuselage(m: &Model) -> Result<(), FieldError> {
    let f = &m.fuselage;
    for q in FuselageField::ALL {
        let v = m.value(Field::Fuselage(q)).unwrap_or(0.0);
        finite(Field::Fuselage(q), v)?;
        // eF is a signed distance; the mass and the inertias are not negative.
        if q != FuselageField::E {
            non_negative(Field::Fuselage(q), v)?;
        }
    }
    let min = f.mass * f.e * f.e;
    at_least(
        Field::Fuselage(FuselageField::PitchInertia),
        f.pitch_inertia,
        min,
        Rule::PitchInertia { min },
    )
}

fn check_point_mass(i: usize, p: &PointMass) -> Result<(), FieldError> {
    let f = |q| Field::PointMass(i, q);
    for (q, v) in [
        (PointMassField::X, p.x),
        (PointMassField::Mass, p.mass),
        (PointMassField::Me, p.me),
        (PointMassField::Im, p.im),
    ] {
        finite(f(q), v)?;
    }
    if !(0.0..=1.0).contains(&p.x) {
        return fail(f(PointMassField::X), Rule::UnitInterval, p.x);
    }
    non_negative(f(PointMassField::Mass), p.mass)?;
    non_negative(f(PointMassField::Im), p.im)?;
    if p.mass == 0.0 {
        if p.me != 0.0 || p.im != 0.0 {
            return Err(FieldError::new(
                f(PointMassField::Mass),
                Rule::MasslessPointMass,
                None,
            ));
        }
        return Ok(());
    }
    let min = p.me * p.me / p.mass;
    at_least(
        f(PointMassField::Im),
        p.im,
        min,
        Rule::PointMassInertia { min },
    )
}

fn check_suspension(m: &Model) -> Result<(), FieldError> {
    let stiffness = Field::Suspension(SuspensionField::Stiffness);
    finite(stiffness, m.suspension.stiffness)?;
    finite(Field::Suspension(SuspensionField::E), m.suspension.e)?;
    non_negative(stiffness, m.suspension.stiffness)
}

fn check_analysis(m: &Model) -> Result<(), FieldError> {
    let a = &m.analysis;
    for (s, v) in [
        (Setting::BendingModes, a.bending_modes),
        (Setting::TorsionModes, a.torsion_modes),
    ] {
        if let Some(n) = v {
            check_mode_count(Field::Analysis(s), n)?;
        }
    }
    if let Some(w) = a.omega_max {
        let field = Field::Analysis(Setting::OmegaMax);
        finite(field, w)?;
        positive(field, w)?;
        if !(1e-150..=1e150).contains(&w) {
            return Err(FieldError::new(
                field,
                Rule::SquareInRange,
                Some(Value::Real(w)),
            ));
        }
    }
    if let Some(p) = a.sweep_points {
        check_sweep_points(Field::Analysis(Setting::SweepPoints), p)?;
    }
    Ok(())
}

/// The aerodynamic data: a station's chord and elastic axis wherever given (whether or not
/// the model has an `aero` block), on every station when it has one, and the block's
/// settings.
fn check_aero(m: &Model) -> Result<(), FieldError> {
    for (i, s) in m.stations.iter().enumerate() {
        let f = |q| Field::Station(i, q);
        if let Some(c) = s.chord {
            positive(f(StationField::Chord), c)?;
        }
        if let Some(e) = s.ea
            && !(e > 0.0 && e < 1.0)
        {
            return fail(f(StationField::Ea), Rule::OpenUnitInterval, e);
        }
    }
    let Some(a) = &m.aero else {
        return Ok(());
    };
    for (i, s) in m.stations.iter().enumerate() {
        for (q, v) in [(StationField::Chord, s.chord), (StationField::Ea, s.ea)] {
            if v.is_none() {
                return Err(FieldError::new(
                    Field::Station(i, q),
                    Rule::NeededWithAero,
                    None,
                ));
            }
        }
    }
    check_aero_block(a)?;
    check_damping(a)?;
    check_conditions(m, a)?;
    check_mach(m, a)
}

/// The largest Mach number (of the flow normal to the elastic axis) of a compressible
/// analysis: beyond it the Prandtl–Glauert correction is refused
/// (`docs/method.md` §"Compressibility").
pub const MACH_LIMIT: f64 = 0.9;

fn check_damping(a: &Aero) -> Result<(), FieldError> {
    let one = |field: Field, g: f64| {
        finite(field, g)?;
        if !(0.0..=1.0).contains(&g) {
            return fail(field, Rule::DampingRange, g);
        }
        Ok(())
    };
    match &a.structural_damping {
        None => Ok(()),
        Some(StructuralDamping::All(g)) => one(Field::Aero(AeroField::StructuralDamping), *g),
        Some(StructuralDamping::PerMode(v)) => {
            if v.is_empty() {
                return Err(FieldError::new(
                    Field::Aero(AeroField::StructuralDamping),
                    Rule::NonEmpty,
                    None,
                ));
            }
            for (i, &g) in v.iter().enumerate() {
                one(Field::Aero(AeroField::ModeDamping(i)), g)?;
            }
            Ok(())
        }
    }
}

fn check_conditions(m: &Model, a: &Aero) -> Result<(), FieldError> {
    if let Some(c) = a.speed_of_sound {
        let f = Field::Aero(AeroField::SpeedOfSound);
        finite(f, c)?;
        positive(f, c)?;
    }
    for (i, c) in a.conditions.iter().enumerate() {
        let f = |q| Field::Aero(AeroField::Condition(i, q));
        match (c.altitude, c.density) {
            (Some(h), None) => {
                finite(f(ConditionField::Altitude), h)?;
                if !(0.0..=crate::atmosphere::MAX_ALTITUDE).contains(&h) {
                    return fail(f(ConditionField::Altitude), Rule::AltitudeRange, h);
                }
                if UnitSystem::of(&m.units).is_none() {
                    return Err(FieldError::new(
                        f(ConditionField::Altitude),
                        Rule::AltitudeNeedsUnits,
                        None,
                    ));
                }
                if c.speed_of_sound.is_some() {
                    return Err(FieldError::new(
                        f(ConditionField::SpeedOfSound),
                        Rule::SoundWithDensity,
                        None,
                    ));
                }
            }
            (None, Some(rho)) => {
                finite(f(ConditionField::Density), rho)?;
                non_negative(f(ConditionField::Density), rho)?;
                if let Some(s) = c.speed_of_sound {
                    finite(f(ConditionField::SpeedOfSound), s)?;
                    positive(f(ConditionField::SpeedOfSound), s)?;
                }
            }
            _ => {
                return Err(FieldError::new(
                    Field::Aero(AeroField::Condition(i, ConditionField::Altitude)),
                    Rule::AltitudeOrDensity,
                    None,
                ));
            }
        }
    }
    Ok(())
}

/// The speeds of sound of a model's compressible conditions: its own, and each condition's
/// (an altitude's from the standard atmosphere, a density's its own or the model's). Empty for
/// an incompressible model.
pub fn speeds_of_sound(m: &Model, a: &Aero) -> Vec<f64> {
    let Some(base) = a.speed_of_sound else {
        return Vec::new();
    };
    let system = UnitSystem::of(&m.units);
    let mut out = vec![base];
    for c in &a.conditions {
        match (c.altitude, system) {
            (Some(h), Some(s)) => out.push(crate::atmosphere::isa_in(h, s).1),
            _ => out.push(c.speed_of_sound.unwrap_or(base)),
        }
    }
    out
}

/// `speed_max` within the compressibility limit at every speed of sound of the model.
fn check_mach(m: &Model, a: &Aero) -> Result<(), FieldError> {
    let normal = a.speed_max * m.sweep().cos().abs();
    for c in speeds_of_sound(m, a) {
        let mach = normal / c;
        if mach > MACH_LIMIT {
            return Err(FieldError::new(
                Field::Aero(AeroField::SpeedMax),
                Rule::MachLimit {
                    mach,
                    limit: MACH_LIMIT,
                    speed_of_sound: c,
                    max_speed: MACH_LIMIT * c / m.sweep().cos().abs(),
                },
                Some(Value::Real(a.speed_max)),
            ));
        }
    }
    Ok(())
}

fn check_aero_block(a: &Aero) -> Result<(), FieldError> {
    let f = Field::Aero;
    finite(f(AeroField::Density), a.density)?;
    non_negative(f(AeroField::Density), a.density)?;
    finite(f(AeroField::SpeedMax), a.speed_max)?;
    positive(f(AeroField::SpeedMax), a.speed_max)?;
    if let Some(p) = a.speed_points
        && !SPEED_POINTS.contains(&p)
    {
        return Err(FieldError::new(
            f(AeroField::SpeedPoints),
            Rule::Between(*SPEED_POINTS.start(), *SPEED_POINTS.end()),
            Some(Value::Count(p)),
        ));
    }
    if let Some(s) = a.lift_slope {
        finite(f(AeroField::LiftSlope), s)?;
        positive(f(AeroField::LiftSlope), s)?;
    }
    if let Some(n) = a.modes
        && !FLUTTER_MODES.contains(&n)
    {
        return Err(FieldError::new(
            f(AeroField::Modes),
            Rule::Between(*FLUTTER_MODES.start(), *FLUTTER_MODES.end()),
            Some(Value::Count(n)),
        ));
    }
    Ok(())
}
