//! The YAML writer: the model as text in the schema it was read with, key by key from the
//! registry. Written by hand rather than through serde_yaml, which only emits block style (a
//! long station table would become unreadable) and whose errors would have nowhere to go:
//! every value here is a number, a name of an enum or a string, so writing cannot fail.

use super::registry::block::{AERO, ANALYSIS, FUSELAGE, POINT_MASSES, STATIONS, SUSPENSION};
use super::registry::{self, FieldSpec};
use super::schema::Model;
use super::yaml::write::flow_map;

/// The values of `t` that the writer writes, as the writer writes them.
fn written<'v, T>(
    specs: &'static [FieldSpec<T>],
    t: &'v T,
) -> impl Iterator<Item = (&'static str, String)> + 'v {
    specs.iter().filter_map(move |s| {
        let v = (s.get)(t)?;
        (!s.left_out(&v)).then(|| (s.key, v.written()))
    })
}

/// A block mapping's entries, one per line, indented by `indent`.
fn block<T>(out: &mut String, indent: &str, specs: &'static [FieldSpec<T>], t: &T) {
    for (k, v) in written(specs, t) {
        out.push_str(&format!("{indent}{k}: {v}\n"));
    }
}

/// A list of flow maps, one per line.
fn list<T>(out: &mut String, indent: &str, specs: &'static [FieldSpec<T>], items: &[T]) {
    for t in items {
        out.push_str(indent);
        out.push_str("- ");
        out.push_str(&flow_map(written(specs, t)));
        out.push('\n');
    }
}

impl Model {
    /// The model as YAML text. Stations and point masses are written one per line as flow
    /// mappings; every number in the shortest form that reads back exactly
    /// ([`num`](super::num)).
    pub fn to_yaml(&self) -> String {
        let mut out = String::new();
        for (k, v) in written(registry::TOP, self) {
            out.push_str(&format!("{k}: {v}\n"));
        }
        out.push_str(&format!("{STATIONS}:\n"));
        list(&mut out, "  ", registry::STATION, &self.stations);
        if !self.fuselage.is_zero() {
            out.push_str(&format!("{FUSELAGE}:\n"));
            block(&mut out, "  ", registry::FUSELAGE, &self.fuselage);
        }
        if !self.point_masses.is_empty() {
            out.push_str(&format!("{POINT_MASSES}:\n"));
            list(&mut out, "  ", registry::POINT_MASS, &self.point_masses);
        }
        if !self.suspension.is_zero() {
            let map = flow_map(written(registry::SUSPENSION, &self.suspension));
            out.push_str(&format!("{SUSPENSION}: {map}\n"));
        }
        if !self.analysis.is_empty() {
            out.push_str(&format!("{ANALYSIS}:\n"));
            block(&mut out, "  ", registry::ANALYSIS, &self.analysis);
        }
        if let Some(a) = &self.aero {
            out.push_str(&format!("{AERO}:\n"));
            block(&mut out, "  ", registry::AERO, a);
            if !a.conditions.is_empty() {
                out.push_str(&format!("  {}:\n", registry::CONDITIONS));
                list(&mut out, "    ", registry::CONDITION, &a.conditions);
            }
        }
        out
    }
}
