//! What differs between two models, field by field: for people (the workbench's "compare" of
//! a recovery file with the file on disk), one change per line.

use std::fmt;

use super::registry::block::{AERO, ANALYSIS, FUSELAGE, POINT_MASSES, STATIONS, SUSPENSION};
use super::registry::{self, FieldSpec};
use super::schema::{Condition, Model};
use super::yaml::align::{Op, align};
use super::yaml::write::flow_map;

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

/// An item's values, key by key, as they are shown (`(none)` for an absent one).
fn item_values<T>(specs: &'static [FieldSpec<T>], t: &T) -> Vec<(&'static str, String)> {
    specs
        .iter()
        .map(|s| {
            let v = (s.get)(t).map_or_else(|| "(none)".to_string(), |v| v.shown());
            (s.key, v)
        })
        .collect()
}

/// An item as one flow map of the values it has.
fn item_text<T>(specs: &'static [FieldSpec<T>], t: &T) -> String {
    flow_map(registry::values(specs, t).map(|(k, v)| (k, v.shown())))
}

struct Diff {
    out: Vec<Change>,
}

impl Diff {
    fn opt(&mut self, path: String, old: Option<String>, new: Option<String>) {
        if old != new {
            self.out.push(Change { path, old, new });
        }
    }

    /// Every key of a block (`prefix.key`; the key alone at the top level), where one side
    /// may not have the block at all.
    fn block<T>(
        &mut self,
        prefix: &str,
        specs: &'static [FieldSpec<T>],
        old: Option<&T>,
        new: Option<&T>,
    ) {
        for s in specs {
            let path = if prefix.is_empty() {
                s.key.to_string()
            } else {
                format!("{prefix}.{}", s.key)
            };
            let shown = |t: Option<&T>| t.and_then(|t| (s.get)(t)).map(|v| v.shown());
            self.opt(path, shown(old), shown(new));
        }
    }

    fn list<T: PartialEq>(
        &mut self,
        path: &str,
        old: &[T],
        new: &[T],
        specs: &'static [FieldSpec<T>],
    ) {
        if old == new {
            return;
        }
        for op in align(old, new) {
            match op {
                Op::Modify(o, n) => {
                    let pairs = item_values(specs, &old[o])
                        .into_iter()
                        .zip(item_values(specs, &new[n]));
                    for ((k, a), (_, b)) in pairs {
                        self.opt(format!("{path}[{n}].{k}"), Some(a), Some(b));
                    }
                }
                Op::Delete(o) => self.out.push(Change {
                    path: format!("{path}[{o}]"),
                    old: Some(item_text(specs, &old[o])),
                    new: None,
                }),
                Op::Insert(n, _) => self.out.push(Change {
                    path: format!("{path}[{n}]"),
                    old: None,
                    new: Some(item_text(specs, &new[n])),
                }),
            }
        }
    }
}

/// Every difference between `old` and `new`, in schema order: top-level values, stations
/// (rows lined up, so an inserted row is one change, not a shift of all that follow), the
/// fuselage, point masses, the suspension, the analysis defaults and the aerodynamic data.
pub fn changes(old: &Model, new: &Model) -> Vec<Change> {
    let mut d = Diff { out: Vec::new() };
    d.block("", registry::TOP, Some(old), Some(new));
    d.list(STATIONS, &old.stations, &new.stations, registry::STATION);
    d.block(
        FUSELAGE,
        registry::FUSELAGE,
        Some(&old.fuselage),
        Some(&new.fuselage),
    );
    d.list(
        POINT_MASSES,
        &old.point_masses,
        &new.point_masses,
        registry::POINT_MASS,
    );
    d.block(
        SUSPENSION,
        registry::SUSPENSION,
        Some(&old.suspension),
        Some(&new.suspension),
    );
    d.block(
        ANALYSIS,
        registry::ANALYSIS,
        Some(&old.analysis),
        Some(&new.analysis),
    );
    let (a, b) = (old.aero.as_ref(), new.aero.as_ref());
    d.block(AERO, registry::AERO, a, b);
    let none: Vec<Condition> = Vec::new();
    d.list(
        &format!("{AERO}.{}", registry::CONDITIONS),
        a.map_or(&none, |x| &x.conditions),
        b.map_or(&none, |x| &x.conditions),
        registry::CONDITION,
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
