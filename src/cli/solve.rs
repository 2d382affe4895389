//! `wingmodes solve`: the frequency table, or one JSON object.

use std::fmt::Write;

use serde_json::json;
use wingmodes::shapes;

use super::{Failure, Loaded, emit, header, load, sig};
use crate::SolveArgs;

pub fn run(args: &SolveArgs) -> Result<(), Failure> {
    let l = load(&args.analysis)?;
    let sol = super::solve(&l)?;
    if args.json {
        return emit(&format!("{}\n", to_json(&l, &sol, args.shapes)));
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
        "{:>5} {:>12} {:>12}  {:<8} {:<16}{}",
        "mode",
        "Hz",
        "rad/s",
        "kind",
        "content",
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
            "{:>5} {:>12} {:>12}  {:<8} {:<16}",
            m.n,
            sig(m.hz(), 6),
            sig(m.omega, 6),
            kind,
            content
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
    emit(&out)
}

fn to_json(l: &Loaded, sol: &wingmodes::Solution, with_shapes: bool) -> serde_json::Value {
    let modes: Vec<serde_json::Value> = sol
        .modes()
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let mut v = json!({
                "n": m.n,
                "omega_rad_s": m.omega,
                "frequency_hz": m.hz(),
                "rigid": m.rigid,
                "content": m.content(),
                "bending_fraction": m.bending_fraction,
            });
            if with_shapes {
                let s = sol.shape(i, 101);
                v["shape"] = json!({ "x": s.x, "y": s.y, "phi": s.phi });
            }
            v
        })
        .collect();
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
        "warnings": super::warnings_json(sol),
        "modes": modes,
    })
}
