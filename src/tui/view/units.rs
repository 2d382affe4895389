//! Units for the column headers, from the model's `units` label when it names a system this
//! knows: `in-lb-s`, `ft-slug-s`, `SI` (also `N-m-kg`, `m-kg-s`, and `SI (m, kg, s)` as the
//! Goland wing writes it). Any other label (`nondimensional`, none) shows no units: the
//! inputs are only required to be consistent, so a unit would be a guess.

use crate::model::{
    AeroField, ConditionField, Field, FuselageField, PointMassField, StationField, SuspensionField,
};

pub use crate::units::UnitSystem as System;

impl System {
    /// (length, force, mass, mass per length, mass·length, mass·length², force·length²,
    /// force per length)
    fn names(self) -> [&'static str; 8] {
        match self {
            System::InLbS => [
                "in",
                "lb",
                "lb·s²/in",
                "lb·s²/in²",
                "lb·s²",
                "lb·s²·in",
                "lb·in²",
                "lb/in",
            ],
            System::FtSlugS => [
                "ft",
                "lb",
                "slug",
                "slug/ft",
                "slug·ft",
                "slug·ft²",
                "lb·ft²",
                "lb/ft",
            ],
            System::Si => ["m", "N", "kg", "kg/m", "kg·m", "kg·m²", "N·m²", "N/m"],
        }
    }

    /// The unit of a station quantity (`None` for x/L, which has none).
    pub fn station(self, q: StationField) -> Option<&'static str> {
        let n = self.names();
        match q {
            StationField::X | StationField::Ea => None,
            StationField::M => Some(n[3]),
            StationField::Me => Some(n[2]),
            StationField::Im => Some(n[4]),
            StationField::Ei | StationField::Gj => Some(n[6]),
            StationField::Chord => Some(n[0]),
        }
    }

    /// The unit of an Airplane field.
    pub fn field(self, f: Field) -> Option<&'static str> {
        let n = self.names();
        match f {
            Field::Semispan => Some(n[0]),
            Field::SweepDeg => Some("deg"),
            Field::Station(_, q) => self.station(q),
            Field::Fuselage(FuselageField::Mass) => Some(n[2]),
            Field::Fuselage(FuselageField::E) => Some(n[0]),
            Field::Fuselage(FuselageField::PitchInertia | FuselageField::RollInertia) => Some(n[5]),
            Field::Suspension(SuspensionField::Stiffness) => Some(n[7]),
            Field::Suspension(SuspensionField::E) => Some(n[0]),
            Field::PointMass(_, PointMassField::X) => None,
            Field::PointMass(_, PointMassField::Mass) => Some(n[2]),
            Field::PointMass(_, PointMassField::Me) => Some(n[4]),
            Field::PointMass(_, PointMassField::Im) => Some(n[5]),
            Field::Aero(AeroField::Density)
            | Field::Aero(AeroField::Condition(_, ConditionField::Density)) => Some(self.density()),
            Field::Aero(AeroField::SpeedMax)
            | Field::Aero(AeroField::SpeedOfSound)
            | Field::Aero(AeroField::Condition(_, ConditionField::SpeedOfSound)) => {
                Some(self.speed())
            }
            Field::Aero(AeroField::Condition(_, ConditionField::Altitude)) => Some("m"),
            _ => None,
        }
    }
}

/// A unit as ASCII (`lb.s2/in2`) for `--ascii`, or as it is.
pub fn spelled(unit: &str, ascii: bool) -> String {
    if ascii {
        unit.replace('·', ".")
            .replace('²', "2")
            .replace('³', "3")
            .replace('⁴', "4")
    } else {
        unit.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_labels_only() {
        assert_eq!(System::of("in-lb-s"), Some(System::InLbS));
        assert_eq!(System::of("SI (m, kg, s)"), Some(System::Si));
        assert_eq!(System::of("N-m-kg"), Some(System::Si));
        assert_eq!(System::of("ft-slug-s"), Some(System::FtSlugS));
        assert_eq!(System::of("nondimensional"), None);
        assert_eq!(System::of(""), None);
        let s = System::InLbS;
        assert_eq!(s.station(StationField::M), Some("lb·s²/in²"));
        assert_eq!(s.station(StationField::Ei), Some("lb·in²"));
        assert_eq!(s.station(StationField::X), None);
        assert_eq!(spelled("lb·s²/in²", true), "lb.s2/in2");
    }
}
