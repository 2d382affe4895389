//! What differs between two models, field by field: for people (the workbench's "compare" of
//! a recovery file with the file on disk), one change per line.

use std::fmt;

use super::patch::{Op, align};
use super::schema::{Condition, Model, PointMass, Station, StructuralDamping};
use super::yaml::num;

/// One difference: a value changed (`stations[2].EI: 8e9 -> 1.2e10`), a row inserted or
/// deleted (`stations[3]: inserted { x: 0.5, ... }`), a key that only one side has.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Change {
    /// Where, as in the schema: `stations[2].EI`, `analysis.case`, `point_masses[0]`.
    pub path: String,
    /// The value before, as text; `None` where the old model has none (an inserted row).
    pub old: Option<String>,
    /// The value after; `None` where the new model has none (a deleted row).
    pub new: Option<String>,
}

impl fmt::Display for Change {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.old, &self.new) {
            (Some(o), Some(n)) => write!(f, "{}: {o} -> {n}", self.path),
            (None, Some(n)) => write!(f, "{}: inserted {n}", self.path),
            (Some(o), None) => write!(f, "{}: deleted {o}", self.path),
            (None, None) => write!(f, "{}", self.path),
        }
    }
}

/// An optional number as it is shown: the number, or `(none)`.
fn opt_num(v: Option<f64>) -> String {
    v.map_or_else(|| "(none)".to_string(), num)
}

fn station_text(s: &Station) -> String {
    let mut t = format!(
        "{{ x: {}, m: {}, me: {}, Im: {}, EI: {}, GJ: {}",
        num(s.x),
        num(s.m),
        num(s.me),
        num(s.im),
        num(s.ei),
        num(s.gj)
    );
    if let Some(c) = s.chord {
        t.push_str(&format!(", chord: {}", num(c)));
    }
    if let Some(e) = s.ea {
        t.push_str(&format!(", ea: {}", num(e)));
    }
    t.push_str(" }");
    t
}

fn station_values(s: &Station) -> [(&'static str, String); 8] {
    [
        ("x", num(s.x)),
        ("m", num(s.m)),
        ("me", num(s.me)),
        ("Im", num(s.im)),
        ("EI", num(s.ei)),
        ("GJ", num(s.gj)),
        ("chord", opt_num(s.chord)),
        ("ea", opt_num(s.ea)),
    ]
}

fn point_mass_text(p: &PointMass) -> String {
    format!(
        "{{ name: {:?}, x: {}, mass: {}, me: {}, Im: {} }}",
        p.name,
        num(p.x),
        num(p.mass),
        num(p.me),
        num(p.im)
    )
}

fn point_mass_values(p: &PointMass) -> [(&'static str, String); 5] {
    [
        ("name", format!("{:?}", p.name)),
        ("x", num(p.x)),
        ("mass", num(p.mass)),
        ("me", num(p.me)),
        ("Im", num(p.im)),
    ]
}

/// A list of numbers as a flow sequence: `[0.02, 0.03]`.
fn list_text(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| num(*x)).collect();
    format!("[{}]", items.join(", "))
}

fn condition_values(c: &Condition) -> [(&'static str, String); 3] {
    [
        ("altitude", opt_num(c.altitude)),
        ("density", opt_num(c.density)),
        ("speed_of_sound", opt_num(c.speed_of_sound)),
    ]
}

fn condition_text(c: &Condition) -> String {
    let parts: Vec<String> = condition_values(c)
        .into_iter()
        .filter(|(_, v)| v != "(none)")
        .map(|(k, v)| format!("{k}: {v}"))
        .collect();
    format!("{{ {} }}", parts.join(", "))
}

struct Diff {
    out: Vec<Change>,
}

impl Diff {
    fn value(&mut self, path: impl Into<String>, old: String, new: String) {
        if old != new {
            self.out.push(Change {
                path: path.into(),
                old: Some(old),
                new: Some(new),
            });
        }
    }

    fn opt(&mut self, path: &str, old: Option<String>, new: Option<String>) {
        if old != new {
            self.out.push(Change {
                path: path.into(),
                old,
                new,
            });
        }
    }

    fn list<T: PartialEq, const N: usize>(
        &mut self,
        path: &str,
        old: &[T],
        new: &[T],
        text: fn(&T) -> String,
        values: fn(&T) -> [(&'static str, String); N],
    ) {
        if old == new {
            return;
        }
        for op in align(old, new) {
            match op {
                Op::Modify(o, n) => {
                    for ((k, a), (_, b)) in values(&old[o]).into_iter().zip(values(&new[n])) {
                        self.value(format!("{path}[{n}].{k}"), a, b);
                    }
                }
                Op::Delete(o) => self.out.push(Change {
                    path: format!("{path}[{o}]"),
                    old: Some(text(&old[o])),
                    new: None,
                }),
                Op::Insert(n, _) => self.out.push(Change {
                    path: format!("{path}[{n}]"),
                    old: None,
                    new: Some(text(&new[n])),
                }),
            }
        }
    }
}

/// Every difference between `old` and `new`, in schema order: top-level values, stations
/// (rows lined up, so an inserted row is one change, not a shift of all that follow), the
/// fuselage, point masses, the suspension and the analysis defaults.
pub fn changes(old: &Model, new: &Model) -> Vec<Change> {
    let mut d = Diff { out: Vec::new() };
    d.value("name", format!("{:?}", old.name), format!("{:?}", new.name));
    d.value(
        "units",
        format!("{:?}", old.units),
        format!("{:?}", new.units),
    );
    d.value("semispan", num(old.semispan), num(new.semispan));
    d.value("sweep_deg", num(old.sweep_deg), num(new.sweep_deg));
    d.list(
        "stations",
        &old.stations,
        &new.stations,
        station_text,
        station_values,
    );
    let (fo, fnew) = (&old.fuselage, &new.fuselage);
    d.value("fuselage.mass", num(fo.mass), num(fnew.mass));
    d.value("fuselage.e", num(fo.e), num(fnew.e));
    d.value(
        "fuselage.pitch_inertia",
        num(fo.pitch_inertia),
        num(fnew.pitch_inertia),
    );
    d.value(
        "fuselage.roll_inertia",
        num(fo.roll_inertia),
        num(fnew.roll_inertia),
    );
    d.list(
        "point_masses",
        &old.point_masses,
        &new.point_masses,
        point_mass_text,
        point_mass_values,
    );
    d.value(
        "suspension.stiffness",
        num(old.suspension.stiffness),
        num(new.suspension.stiffness),
    );
    d.value("suspension.e", num(old.suspension.e), num(new.suspension.e));
    let (a, b) = (&old.analysis, &new.analysis);
    d.opt(
        "analysis.case",
        a.case.map(|c| c.to_string()),
        b.case.map(|c| c.to_string()),
    );
    d.opt(
        "analysis.coupling",
        a.coupling.map(|c| c.to_string()),
        b.coupling.map(|c| c.to_string()),
    );
    d.opt(
        "analysis.basis",
        a.basis.map(|c| c.to_string()),
        b.basis.map(|c| c.to_string()),
    );
    d.opt(
        "analysis.bending_modes",
        a.bending_modes.map(|n| n.to_string()),
        b.bending_modes.map(|n| n.to_string()),
    );
    d.opt(
        "analysis.torsion_modes",
        a.torsion_modes.map(|n| n.to_string()),
        b.torsion_modes.map(|n| n.to_string()),
    );
    d.opt(
        "analysis.omega_max",
        a.omega_max.map(num),
        b.omega_max.map(num),
    );
    d.opt(
        "analysis.sweep_points",
        a.sweep_points.map(|n| n.to_string()),
        b.sweep_points.map(|n| n.to_string()),
    );
    let (a, b) = (old.aero.as_ref(), new.aero.as_ref());
    d.opt(
        "aero.density",
        a.map(|x| num(x.density)),
        b.map(|x| num(x.density)),
    );
    d.opt(
        "aero.speed_max",
        a.map(|x| num(x.speed_max)),
        b.map(|x| num(x.speed_max)),
    );
    d.opt(
        "aero.speed_points",
        a.and_then(|x| x.speed_points).map(|n| n.to_string()),
        b.and_then(|x| x.speed_points).map(|n| n.to_string()),
    );
    d.opt(
        "aero.lift_slope",
        a.and_then(|x| x.lift_slope).map(num),
        b.and_then(|x| x.lift_slope).map(num),
    );
    d.opt(
        "aero.modes",
        a.and_then(|x| x.modes).map(|n| n.to_string()),
        b.and_then(|x| x.modes).map(|n| n.to_string()),
    );
    let damping = |x: &crate::model::Aero| {
        x.structural_damping.as_ref().map(|d| match d {
            StructuralDamping::All(g) => num(*g),
            StructuralDamping::PerMode(v) => list_text(v),
        })
    };
    d.opt(
        "aero.structural_damping",
        a.and_then(damping),
        b.and_then(damping),
    );
    d.opt(
        "aero.speed_of_sound",
        a.and_then(|x| x.speed_of_sound).map(num),
        b.and_then(|x| x.speed_of_sound).map(num),
    );
    let none: Vec<Condition> = Vec::new();
    d.list(
        "aero.conditions",
        a.map_or(&none, |x| &x.conditions),
        b.map_or(&none, |x| &x.conditions),
        condition_text,
        condition_values,
    );
    d.out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_change_per_line() {
        let old = Model::embedded_example();
        assert!(changes(&old, &old).is_empty());
        let mut new = old.clone();
        new.stations[0].ei = 1.2e10;
        let mid = new.stations[0].lerp(&new.stations[1], 0.5);
        new.stations.insert(1, mid);
        new.analysis.case = Some(crate::model::Case::Cantilever);
        let lines: Vec<String> = changes(&old, &new).iter().map(|c| c.to_string()).collect();
        assert_eq!(
            lines,
            [
                "stations[0].EI: 8e9 -> 1.2e10",
                "stations[1]: inserted { x: 0.5, m: 0.025, me: 0, Im: 16, EI: 1e10, GJ: 6.4e9 }",
                "analysis.case: symmetric -> cantilever",
            ]
        );
        let lines: Vec<String> = changes(&new, &old).iter().map(|c| c.to_string()).collect();
        assert_eq!(
            lines[1],
            "stations[1]: deleted { x: 0.5, m: 0.025, me: 0, Im: 16, EI: 1e10, GJ: 6.4e9 }"
        );
    }
}
