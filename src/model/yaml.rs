//! The YAML writer: the model as text in the schema it was read with. Written by hand rather
//! than through serde_yaml, which only emits block style (a long station table would become
//! unreadable) and whose errors would have nowhere to go: every value here is a number, a
//! name of an enum or a string, so writing cannot fail.

use std::fmt::Write;

use super::schema::{Aero, AnalysisDefaults, Model, StructuralDamping};

impl Model {
    /// The model as YAML text. Stations and point masses are written one per line as flow
    /// mappings; every number in the shortest form that reads back exactly ([`num`]).
    pub fn to_yaml(&self) -> String {
        let mut out = String::new();
        // `write!` into a String cannot fail.
        let _ = writeln!(out, "name: {}", quoted(&self.name));
        if !self.units.is_empty() {
            let _ = writeln!(out, "units: {}", quoted(&self.units));
        }
        let _ = writeln!(out, "semispan: {}", num(self.semispan));
        let _ = writeln!(out, "sweep_deg: {}", num(self.sweep_deg));
        out.push_str("stations:\n");
        for s in &self.stations {
            let _ = write!(
                out,
                "  - {{ x: {}, m: {}, me: {}, Im: {}, EI: {}, GJ: {}",
                num(s.x),
                num(s.m),
                num(s.me),
                num(s.im),
                num(s.ei),
                num(s.gj)
            );
            if let Some(c) = s.chord {
                let _ = write!(out, ", chord: {}", num(c));
            }
            if let Some(e) = s.ea {
                let _ = write!(out, ", ea: {}", num(e));
            }
            out.push_str(" }\n");
        }
        if !self.fuselage.is_zero() {
            let f = &self.fuselage;
            let _ = write!(
                out,
                "fuselage:\n  mass: {}\n  e: {}\n  pitch_inertia: {}\n  roll_inertia: {}\n",
                num(f.mass),
                num(f.e),
                num(f.pitch_inertia),
                num(f.roll_inertia)
            );
        }
        if !self.point_masses.is_empty() {
            out.push_str("point_masses:\n");
            for p in &self.point_masses {
                let _ = writeln!(
                    out,
                    "  - {{ name: {}, x: {}, mass: {}, me: {}, Im: {} }}",
                    quoted(&p.name),
                    num(p.x),
                    num(p.mass),
                    num(p.me),
                    num(p.im)
                );
            }
        }
        if !self.suspension.is_zero() {
            let _ = writeln!(
                out,
                "suspension: {{ stiffness: {}, e: {} }}",
                num(self.suspension.stiffness),
                num(self.suspension.e)
            );
        }
        if !self.analysis.is_empty() {
            out.push_str("analysis:\n");
            write_analysis(&mut out, &self.analysis);
        }
        if let Some(a) = &self.aero {
            out.push_str("aero:\n");
            write_aero(&mut out, a);
        }
        out
    }
}

/// The `aero` block as a block mapping, the optional settings only where they are set.
fn write_aero(out: &mut String, a: &Aero) {
    let _ = writeln!(out, "  density: {}", num(a.density));
    let _ = writeln!(out, "  speed_max: {}", num(a.speed_max));
    if let Some(p) = a.speed_points {
        let _ = writeln!(out, "  speed_points: {p}");
    }
    if let Some(s) = a.lift_slope {
        let _ = writeln!(out, "  lift_slope: {}", num(s));
    }
    if let Some(n) = a.modes {
        let _ = writeln!(out, "  modes: {n}");
    }
    match &a.structural_damping {
        Some(StructuralDamping::All(g)) => {
            let _ = writeln!(out, "  structural_damping: {}", num(*g));
        }
        Some(StructuralDamping::PerMode(v)) => {
            let list: Vec<String> = v.iter().map(|g| num(*g)).collect();
            let _ = writeln!(out, "  structural_damping: [{}]", list.join(", "));
        }
        None => {}
    }
    if let Some(c) = a.speed_of_sound {
        let _ = writeln!(out, "  speed_of_sound: {}", num(c));
    }
    if !a.conditions.is_empty() {
        out.push_str("  conditions:\n");
        for c in &a.conditions {
            let parts: Vec<String> = [
                ("altitude", c.altitude),
                ("density", c.density),
                ("speed_of_sound", c.speed_of_sound),
            ]
            .iter()
            .filter_map(|(k, v)| v.map(|v| format!("{k}: {}", num(v))))
            .collect();
            let _ = writeln!(out, "    - {{ {} }}", parts.join(", "));
        }
    }
}

/// The `analysis` block as a block mapping, the settings that are set, in schema order.
fn write_analysis(out: &mut String, a: &AnalysisDefaults) {
    if let Some(c) = a.case {
        let _ = writeln!(out, "  case: {c}");
    }
    if let Some(c) = a.coupling {
        let _ = writeln!(out, "  coupling: {c}");
    }
    if let Some(b) = a.basis {
        let _ = writeln!(out, "  basis: {b}");
    }
    if let Some(n) = a.bending_modes {
        let _ = writeln!(out, "  bending_modes: {n}");
    }
    if let Some(n) = a.torsion_modes {
        let _ = writeln!(out, "  torsion_modes: {n}");
    }
    if let Some(w) = a.omega_max {
        let _ = writeln!(out, "  omega_max: {}", num(w));
    }
    if let Some(p) = a.sweep_points {
        let _ = writeln!(out, "  sweep_points: {p}");
    }
}

/// The shortest decimal text that parses back to exactly `v`.
pub fn num(v: f64) -> String {
    let plain = format!("{v}");
    let exp = format!("{v:e}");
    if exp.len() < plain.len() { exp } else { plain }
}

/// A YAML double-quoted scalar (the escapes are JSON's, which YAML shares).
fn quoted(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            // Control characters are not printable YAML; write them as escapes.
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
