//! The field registry: which model fields the Stations and Airplane panels show, in which
//! order, and under which labels. Values are read and written through [`Model::value`] and
//! [`Model::set_value`], so a field added to the schema needs a line here to appear in the
//! workbench and nothing else.

use crate::model::{
    AeroField, ConditionField, Field, FuselageField, Model, PointMassField, StationField,
    StructuralDamping, SuspensionField,
};

/// The columns of the Stations table: every beam quantity of the schema, in order (the
/// aerodynamic section data is not shown yet).
pub const STATION_COLUMNS: [StationField; StationField::BEAM.len()] = StationField::BEAM;

/// The station quantity of a Stations column (the last one past the end). Past the beam
/// quantities come the aerodynamic ones, chord and ea: columns the flutter sensitivities reach
/// ([`station_columns`]).
pub fn station_column(col: usize) -> StationField {
    if col < STATION_COLUMNS.len() {
        return STATION_COLUMNS[col];
    }
    StationField::AERO[(col - STATION_COLUMNS.len()).min(StationField::AERO.len() - 1)]
}

/// How many Stations columns the cursor reaches: the beam quantities, and chord and ea while
/// the flutter speed's sensitivities are shown.
pub fn station_columns(app: &crate::tui::app::App) -> usize {
    if app.flutter_sensitivity_shown() {
        STATION_COLUMNS.len() + StationField::AERO.len()
    } else {
        STATION_COLUMNS.len()
    }
}

/// The rows of the Airplane panel for a model: geometry, fuselage, spring, four rows per
/// point mass, then the `aero` block's settings when the model has one.
pub fn airplane_fields(model: &Model) -> Vec<Field> {
    let mut v = vec![Field::Semispan, Field::SweepDeg];
    v.extend(FuselageField::ALL.map(Field::Fuselage));
    v.extend(SuspensionField::ALL.map(Field::Suspension));
    for i in 0..model.point_masses.len() {
        v.extend(PointMassField::ALL.map(|q| Field::PointMass(i, q)));
    }
    if let Some(a) = &model.aero {
        for q in AeroField::ALL {
            match (q, &a.structural_damping) {
                // A per-mode list: a row per entry in place of the single value.
                (AeroField::StructuralDamping, Some(StructuralDamping::PerMode(list))) => {
                    v.extend((0..list.len()).map(|i| Field::Aero(AeroField::ModeDamping(i))));
                }
                _ => v.push(Field::Aero(q)),
            }
        }
        for (i, c) in a.conditions.iter().enumerate() {
            for q in ConditionField::ALL {
                let present = match q {
                    ConditionField::Altitude => c.altitude.is_some(),
                    ConditionField::Density => c.density.is_some(),
                    ConditionField::SpeedOfSound => c.speed_of_sound.is_some(),
                };
                if present {
                    v.push(Field::Aero(AeroField::Condition(i, q)));
                }
            }
        }
    }
    v
}

/// Whether a field holds a whole number (`+`/`-` step it by at least 1; a typed fraction is
/// refused).
pub fn is_count(field: Field) -> bool {
    matches!(field, Field::Aero(q) if q.is_count())
}

/// The label of an Airplane row (13 characters, or a point mass's name and its quantity).
pub fn label(field: Field, model: &Model) -> String {
    match field {
        Field::Semispan => "L semispan".into(),
        Field::SweepDeg => "sweep deg".into(),
        Field::Fuselage(FuselageField::Mass) => "mF fus. mass".into(),
        Field::Fuselage(FuselageField::E) => "eF fus. c.g.".into(),
        Field::Fuselage(FuselageField::PitchInertia) => "IFP pitch".into(),
        Field::Fuselage(FuselageField::RollInertia) => "IFR roll".into(),
        Field::Suspension(SuspensionField::Stiffness) => "spring k".into(),
        Field::Suspension(SuspensionField::E) => "spring e".into(),
        Field::PointMass(i, q) => {
            // in full: the panel cuts it where it has no room
            let name = point_mass_name(model, i);
            let what = match q {
                PointMassField::X => "x/L",
                q => q.name(),
            };
            format!("{name} {what}")
        }
        Field::Aero(AeroField::Density) => "air density".into(),
        Field::Aero(AeroField::SpeedMax) => "V max".into(),
        Field::Aero(AeroField::SpeedPoints) => "V points".into(),
        Field::Aero(AeroField::LiftSlope) => "lift slope".into(),
        Field::Aero(AeroField::Modes) => "flutter modes".into(),
        Field::Aero(AeroField::StructuralDamping) => "struct. g".into(),
        Field::Aero(AeroField::ModeDamping(i)) => format!("g mode {}", i + 1),
        Field::Aero(AeroField::SpeedOfSound) => "sound speed".into(),
        Field::Aero(AeroField::Condition(i, q)) => match q {
            ConditionField::Altitude => format!("cond {} alt", i + 1),
            ConditionField::Density => format!("cond {} rho", i + 1),
            ConditionField::SpeedOfSound => format!("cond {} sound", i + 1),
        },
        other => other.to_string(),
    }
}

/// A point mass's name, or `pm1`, `pm2`, … for one without (by its place in the list).
pub fn point_mass_name(model: &Model, i: usize) -> String {
    match model.point_masses.get(i).map(|p| p.name.as_str()) {
        Some("") | None => format!("pm{}", i + 1),
        Some(n) => n.to_string(),
    }
}

/// How an edited field is named in messages: a station by its schema path
/// (`stations[0].EI`), an Airplane row by its label.
pub fn describe(field: Field, model: &Model) -> String {
    match field {
        Field::Station(..) => field.to_string(),
        _ => label(field, model),
    }
}
