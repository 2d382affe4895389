//! `wingmodes solve`: the frequency table, or one JSON object. Each elastic mode carries an
//! estimate of its relative error against the converged finite-element reference
//! (`wingmodes::estimate`).

use std::fmt::Write;

use serde_json::json;
use wingmodes::estimate::{self, Estimates, Pairing};
use wingmodes::sensitivity::{self, Sensitivities};
use wingmodes::shapes;
use wingmodes::units::hz;

use super::{Failure, Loaded, Unreferenced, emit, header, load, sig};
use crate::SolveArgs;

/// The estimates, or the one-line reason there are none.
pub type Estimated = Result<Estimates, Unreferenced>;

/// Estimate every elastic mode of a solution.
pub fn estimates(l: &Loaded, sol: &wingmodes::Solution) -> Estimated {
    estimate::estimate(&l.model, sol).map_err(Unreferenced::Estimate)
}

/// The estimate of mode `i` as a table cell: `2.1e-6`, `<=3.0e-1` for a bound above the
/// reference, `4.0e-5!` where the shapes disagree, `-` for a rigid mode or none.
pub fn estimate_cell(est: &Estimated, i: usize) -> String {
    let Ok(e) = est else {
        return "-".into();
    };
    match e.modes.get(i).copied().flatten() {
        Some(m) => match (m.error, m.pairing) {
            (Some(v), Pairing::AboveReference) => format!("<={v:.1e}"),
            (Some(v), Pairing::ShapeMismatch { .. }) => format!("{v:.1e}!"),
            (Some(v), _) => format!("{v:.1e}"),
            (None, _) => "-".into(),
        },
        None => "-".into(),
    }
}

/// What the estimate column and its notes say under a table.
pub fn estimate_notes(est: &Estimated) -> Vec<String> {
    match est {
        Err(e) => vec![e.to_string()],
        Ok(e) => e.notes.iter().map(|n| n.to_string()).collect(),
    }
}

pub fn run(args: &SolveArgs) -> Result<(), Failure> {
    let l = load(&args.analysis)?;
    let sol = super::solve(&l)?;
    let est = estimates(&l, &sol);
    if args.json {
        return emit(&format!(
            "{}\n",
            to_json(&l, &sol, &est, args.shapes, args.sensitivities)
        ));
    }
    if args.csv {
        if args.shapes {
            return emit(&wingmodes::spreadsheet::shapes_csv(&l.model, &sol));
        }
        return emit(&modes_csv(&sol, &est));
    }
    let mut out = String::new();
    writeln!(out, "{}", header(&l, Some(&sol))).ok();
    if sol.infinite_roots() > 0 {
        writeln!(
            out,
            "note: the mass matrix is singular ({} massless directions condensed out; their roots are infinite)",
            sol.infinite_roots()
        )
        .ok();
    }
    let head = format!(
        "{:>5} {:>12} {:>12}  {:<8} {:<14} {:>9}{}",
        "mode",
        "Hz",
        "rad/s",
        "kind",
        "content",
        "est.error",
        if args.shapes {
            "  nodes y | nodes phi (x/L)"
        } else {
            ""
        }
    );
    writeln!(out, "{}", head.trim_end()).ok();
    for (i, m) in sol.modes().iter().enumerate() {
        let kind = if m.rigid { "rigid" } else { "elastic" };
        let content = format!(
            "{} {:.0}%",
            m.content(),
            100.0 * m.bending_fraction.max(1.0 - m.bending_fraction)
        );
        let mut line = format!(
            "{:>5} {:>12} {:>12}  {:<8} {:<14} {:>9}",
            m.n,
            sig(m.hz(), 6),
            sig(m.omega, 6),
            kind,
            content,
            estimate_cell(&est, i)
        );
        if args.shapes {
            let s = sol.shape(i, 201);
            let list = |v: Vec<f64>| {
                if v.is_empty() {
                    "-".to_string()
                } else {
                    v.iter()
                        .map(|x| format!("{x:.3}"))
                        .collect::<Vec<_>>()
                        .join(" ")
                }
            };
            line.push_str(&format!(
                "  {} | {}",
                list(shapes::nodes(&s.x, &s.y)),
                list(shapes::nodes(&s.x, &s.phi))
            ));
        }
        writeln!(out, "{}", line.trim_end()).ok();
    }
    writeln!(
        out,
        "est.error: relative error of the frequency against the converged finite-element reference, plus the reference's own uncertainty"
    )
    .ok();
    for n in estimate_notes(&est) {
        writeln!(out, "note: {n}").ok();
    }
    out.push_str(&mass_text(&l.model));
    if args.sensitivities {
        for (i, m) in sol.modes().iter().enumerate() {
            if let Some(s) = sensitivity::of_mode(&l.model, &sol, i) {
                out.push_str(&sensitivity_table(&l.model, m, &s));
            }
        }
    }
    emit(&out)
}

/// The mass summary under the table (`docs/method.md` §"Mass properties").
pub fn mass_text(model: &wingmodes::Model) -> String {
    let p = wingmodes::mass::mass_properties(model);
    // six significant figures, no trailing zeros
    let g = |v: f64| {
        if v == 0.0 || !v.is_finite() {
            return wingmodes::model::num(v);
        }
        wingmodes::model::num(format!("{v:.5e}").parse().unwrap_or(v))
    };
    format!(
        "mass properties (one semispan and the half fuselage; X forward of the root point, Y outboard):\n  mass: wing {} ({} distributed, {} in point masses), fuselage {}, total {}\n  wing c.g.: {} along the elastic axis (x/L {}), {} forward of it; c.g. of the total: X {}, Y {}\n  inertia about the root point: pitch (about Y) {}, roll (about X) {}\n",
        g(p.wing),
        g(p.wing_distributed),
        g(p.wing_point_masses),
        g(p.fuselage),
        g(p.total),
        g(p.wing_cg_span),
        g(p.wing_cg_xi),
        g(p.wing_cg_forward),
        g(p.cg_x),
        g(p.cg_y),
        g(p.pitch_inertia),
        g(p.roll_inertia),
    )
}

/// The mass summary as JSON.
pub fn mass_json(model: &wingmodes::Model) -> serde_json::Value {
    serde_json::to_value(wingmodes::mass::mass_properties(model)).unwrap_or_default()
}

/// The sensitivities of one mode as a table: a row per station, then the point masses, the
/// fuselage, the spring and the sums.
fn sensitivity_table(model: &wingmodes::Model, m: &wingmodes::Mode, s: &Sensitivities) -> String {
    let mut out = String::new();
    let v = |x: f64| format!("{x:+.4}");
    writeln!(
        out,
        "sensitivities (p/f)(df/dp) of mode {} ({} Hz):",
        m.n,
        sig(m.hz(), 6)
    )
    .ok();
    writeln!(
        out,
        "{:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}",
        "station", "x/L", "m", "me", "Im", "EI", "GJ"
    )
    .ok();
    for (i, (x, st)) in s.stations.iter().zip(&model.stations).enumerate() {
        writeln!(
            out,
            "{:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}",
            i,
            format!("{:.4}", st.x),
            v(x.m),
            v(x.me),
            v(x.im),
            v(x.ei),
            v(x.gj)
        )
        .ok();
    }
    for (x, p) in s.point_masses.iter().zip(&model.point_masses) {
        writeln!(
            out,
            "  point mass {}: mass {}, me {}, Im {}",
            wingmodes::report::printable(&p.name),
            v(x.mass),
            v(x.me),
            v(x.im)
        )
        .ok();
    }
    writeln!(
        out,
        "  fuselage: mass {}, pitch inertia {}, roll inertia {}; spring {}; sums: stiffness {}, mass {}",
        v(s.fuselage_mass),
        v(s.fuselage_pitch_inertia),
        v(s.fuselage_roll_inertia),
        v(s.suspension_stiffness),
        v(s.stiffness_sum()),
        v(s.mass_sum())
    )
    .ok();
    out
}

/// The modes as CSV: one row per mode.
fn modes_csv(sol: &wingmodes::Solution, est: &Estimated) -> String {
    let mut out =
        String::from("n,frequency_hz,omega_rad_s,rigid,content,bending_fraction,error_estimate\n");
    for (i, m) in sol.modes().iter().enumerate() {
        let e = est
            .as_ref()
            .ok()
            .and_then(|e| e.modes.get(i).copied().flatten())
            .and_then(|e| e.error)
            .map(|e| e.to_string())
            .unwrap_or_default();
        writeln!(
            out,
            "{},{},{},{},{},{},{}",
            m.n,
            m.hz(),
            m.omega,
            m.rigid,
            if m.rigid { "rigid" } else { m.content() },
            m.bending_fraction,
            e
        )
        .ok();
    }
    out
}

fn pairing_name(p: Pairing) -> &'static str {
    match p {
        Pairing::Paired { .. } => "paired",
        Pairing::ShapeMismatch { .. } => "shape-mismatch",
        Pairing::AboveReference => "above-reference",
        Pairing::NoCounterpart => "no-counterpart",
    }
}

fn to_json(
    l: &Loaded,
    sol: &wingmodes::Solution,
    est: &Estimated,
    with_shapes: bool,
    with_sensitivities: bool,
) -> serde_json::Value {
    let modes: Vec<serde_json::Value> = sol
        .modes()
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let e = est
                .as_ref()
                .ok()
                .and_then(|e| e.modes.get(i).copied().flatten());
            let mac = e.and_then(|e| match e.pairing {
                Pairing::Paired { mac } | Pairing::ShapeMismatch { mac } => Some(mac),
                _ => None,
            });
            let mut v = json!({
                "n": m.n,
                "omega_rad_s": m.omega,
                "frequency_hz": m.hz(),
                "rigid": m.rigid,
                "content": m.content(),
                "bending_fraction": m.bending_fraction,
                "error_estimate": e.and_then(|e| e.error),
                "estimate": e.map(|e| pairing_name(e.pairing)),
                "reference_hz": e.and_then(|e| e.reference).map(|r| hz(r.0)),
                "mac": mac,
            });
            if with_shapes {
                let s = sol.shape(i, 101);
                v["shape"] = json!({ "x": s.x, "y": s.y, "phi": s.phi });
            }
            if with_sensitivities && let Some(s) = sensitivity::of_mode(&l.model, sol, i) {
                sensitivities_json(&l.model, &s, &mut v);
            }
            v
        })
        .collect();
    let mut warnings = super::warnings_json(sol);
    warnings.extend(estimate_notes(est));
    json!({
        "model": l.model.name,
        "units": l.model.units,
        "case": l.analysis.case.as_str(),
        "coupling": l.analysis.coupling.as_str(),
        "bending_modes": l.analysis.bending_modes,
        "torsion_modes": l.analysis.torsion_modes,
        "basis": l.analysis.basis.as_str(),
        "rigid_modes": sol.rigid_count(),
        "infinite_roots": sol.infinite_roots(),
        "warnings": warnings,
        "mass_properties": mass_json(&l.model),
        "modes": modes,
    })
}

/// The sensitivities of one mode, added to its JSON object: per station (0-based, as in
/// messages), per point mass, the fuselage and the suspension spring, each value under its
/// schema name.
fn sensitivities_json(model: &wingmodes::Model, s: &Sensitivities, v: &mut serde_json::Value) {
    let named = |mut o: serde_json::Value, pairs: &[(&str, f64)]| {
        for (k, x) in pairs {
            o[*k] = json!(x);
        }
        o
    };
    v["sensitivities"] = s
        .stations
        .iter()
        .enumerate()
        .map(|(i, x)| named(json!({ "station": i }), &x.by_name()))
        .collect();
    v["point_masses"] = s
        .point_masses
        .iter()
        .zip(&model.point_masses)
        .map(|(x, p)| named(json!({ "name": p.name }), &x.by_name()))
        .collect();
    v["fuselage"] = named(json!({}), &s.fuselage_by_name());
    v["suspension"] = named(json!({}), &s.suspension_by_name());
    v["sensitivity_sums"] = json!({ "stiffness": s.stiffness_sum(), "mass": s.mass_sum() });
}
