//! `wingmodes verify`: Ritz frequencies against a reference of the same beam model: the exact
//! solution where one exists (uniform wings), the converged finite-element reference
//! everywhere else, side by side with their relative difference.

use std::fmt::Write;

use serde_json::json;
use wingmodes::estimate::{self, MAC_THRESHOLD};
use wingmodes::exact::NoExact;
use wingmodes::exact::{self, UniformWing, Unpaired};
use wingmodes::units::hz;
use wingmodes::{Solution, model::Case};

use super::{Failure, Loaded, Unreferenced, emit, header, load, sig};
use crate::VerifyArgs;

/// Elastic modes compared with the reference.
const COMPARED: usize = 8;

/// Points of the first exact root search grid, and how often it is refined (×4) while roots
/// are missing.
const GRID: usize = 1000;
const REFINEMENTS: usize = 3;

/// Which reference the modes were compared with.
enum Kind {
    Exact,
    FiniteElement,
}

/// The reference per Ritz mode: `Some(0)` for rigid modes, `None` where nothing was paired;
/// for the finite-element reference also its uncertainty and the shapes' agreement (MAC).
struct Paired {
    kind: Kind,
    reference: Vec<Option<f64>>,
    uncertainty: Vec<Option<f64>>,
    mac: Vec<Option<f64>>,
    unpaired: Option<Unpaired>,
    /// Exact roots no Ritz mode approximates (the first few, rad/s) and how many.
    missing: Vec<f64>,
    missing_count: usize,
    /// Why there is no exact solution, when the finite-element reference stands in.
    no_exact: Option<NoExact>,
}

fn exact_compare(l: &Loaded, sol: &Solution) -> Result<Paired, NoExact> {
    let wing = UniformWing::from_model(&l.model)?;
    let ritz: Vec<f64> = sol.elastic().take(COMPARED).map(|m| m.omega).collect();
    let c = exact::compare(
        &wing,
        l.analysis.case,
        l.analysis.coupling,
        &ritz,
        GRID,
        REFINEMENTS,
    )?;
    let mut it = c.exact.into_iter();
    let reference: Vec<Option<f64>> = sol
        .modes()
        .iter()
        .map(|m| if m.rigid { Some(0.0) } else { it.next() })
        .collect();
    let n = reference.len();
    Ok(Paired {
        kind: Kind::Exact,
        reference,
        uncertainty: vec![None; n],
        mac: vec![None; n],
        unpaired: c.unpaired,
        missing: c.missing,
        missing_count: c.missing_count,
        no_exact: None,
    })
}

fn fe_compare(l: &Loaded, sol: &Solution, why: NoExact) -> Result<Paired, Unreferenced> {
    let n_el = sol.elastic().count().min(COMPARED);
    let r = estimate::reference_for(&l.model, l.analysis.case, l.analysis.coupling, n_el)
        .map_err(Unreferenced::Comparison)?;
    let n = sol.modes().len();
    let mut p = Paired {
        kind: Kind::FiniteElement,
        reference: vec![None; n],
        uncertainty: vec![None; n],
        mac: vec![None; n],
        unpaired: None,
        missing: Vec::new(),
        missing_count: 0,
        no_exact: Some(why),
    };
    let mut k = 0;
    for (i, m) in sol.modes().iter().enumerate() {
        if m.rigid {
            p.reference[i] = Some(0.0);
            continue;
        }
        if k < r.omega.len() && k < COMPARED {
            p.reference[i] = Some(r.omega[k]);
            p.uncertainty[i] = Some(r.uncertainty[k]);
            p.mac[i] = Some(estimate::mac(&l.model, sol, i, &r, k));
        }
        k += 1;
    }
    Ok(p)
}

/// What the exact reference is, in words.
fn describe(l: &Loaded) -> &'static str {
    let me = l.model.stations[0].me;
    match (l.analysis.case, me != 0.0) {
        (Case::Cantilever, true) => {
            "uniform cantilever with mass coupling: six exponential solutions of the coupled equations, clamped root"
        }
        (Case::Cantilever, false) => {
            "uniform cantilever: boundary determinant of paper appendix C with the root clamped"
        }
        (_, true) => {
            "uniform wing with mass coupling on a rigid fuselage: six exponential solutions, boundary determinant"
        }
        (_, false) => "uniform wing on a rigid fuselage: boundary determinant of paper appendix C",
    }
}

pub fn run(args: &VerifyArgs) -> Result<(), Failure> {
    let l = load(&args.analysis)?;
    let sol = super::solve(&l)?;
    let cmp = match exact_compare(&l, &sol) {
        Ok(p) => Ok(p),
        Err(NoExact::NoElasticMode) => Err(Unreferenced::NoElasticMode),
        Err(why) => fe_compare(&l, &sol, why),
    };
    if args.json {
        return emit(&format!("{}\n", to_json(&l, &sol, &cmp)));
    }
    let mut out = String::new();
    writeln!(out, "{}", header(&l, Some(&sol))).ok();
    match &cmp {
        Err(reason) => {
            writeln!(out, "{reason}").ok();
        }
        Ok(c) => {
            match (&c.kind, c.no_exact) {
                (Kind::Exact, _) => writeln!(out, "reference: exact, {}", describe(&l)),
                (Kind::FiniteElement, why) => writeln!(
                    out,
                    "reference: finite element, converged and extrapolated (no exact solution: {})",
                    why.map(|w| w.to_string()).unwrap_or_default()
                ),
            }
            .ok();
            table(&mut out, &sol, c);
        }
    }
    emit(&out)
}

fn rel(ritz: f64, reference: f64) -> f64 {
    if reference > 0.0 {
        (ritz - reference) / reference
    } else {
        0.0
    }
}

fn to_json(l: &Loaded, sol: &Solution, cmp: &Result<Paired, Unreferenced>) -> serde_json::Value {
    let n = sol.modes().len();
    let (missing, missing_count) = match cmp {
        Ok(c) => (c.missing.iter().map(|w| hz(*w)).collect(), c.missing_count),
        Err(_) => (Vec::new(), 0),
    };
    let (reference, uncertainty, mac, kind, note, reason) = match cmp {
        Ok(c) => (
            c.reference.clone(),
            c.uncertainty.clone(),
            c.mac.clone(),
            Some(match c.kind {
                Kind::Exact => "exact",
                Kind::FiniteElement => "finite-element",
            }),
            c.unpaired.map(|u| u.to_string()),
            c.no_exact.map(|w| w.to_string()),
        ),
        Err(r) => (
            vec![None; n],
            vec![None; n],
            vec![None; n],
            None,
            None,
            Some(r.to_string()),
        ),
    };
    let modes: Vec<_> = sol
        .modes()
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let r = reference[i];
            json!({
                "n": m.n, "omega_rad_s": m.omega, "frequency_hz": m.hz(), "rigid": m.rigid,
                "reference_hz": r.map(hz), "rel_error": r.map(|w| rel(m.omega, w)),
                "reference_uncertainty": uncertainty[i], "mac": mac[i],
                "shapes_agree": mac[i].map(|v| v >= MAC_THRESHOLD),
            })
        })
        .collect();
    json!({
        "model": l.model.name, "units": l.model.units,
        "case": l.analysis.case.as_str(), "coupling": l.analysis.coupling.as_str(),
        "bending_modes": l.analysis.bending_modes, "torsion_modes": l.analysis.torsion_modes,
        "basis": l.analysis.basis.as_str(),
        "reference": kind, "no_exact_because": reason, "note": note,
        "missing_exact_hz": missing, "missing_exact_count": missing_count,
        "warnings": super::warnings_json(sol), "modes": modes,
    })
}

/// Ritz against the reference, one row per mode that has a partner.
fn table(out: &mut String, sol: &Solution, c: &Paired) {
    let fe = matches!(c.kind, Kind::FiniteElement);
    let mut head = format!(
        "{:>5} {:>14} {:>14} {:>10}",
        "mode", "Ritz Hz", "reference Hz", "rel diff"
    );
    if fe {
        head.push_str(&format!(" {:>9} {:>6}", "ref unc", "MAC"));
    }
    writeln!(out, "{head}").ok();
    let mut mismatched = Vec::new();
    for (i, (m, e)) in sol.modes().iter().zip(&c.reference).enumerate() {
        match (m.rigid, e) {
            (true, _) => {
                writeln!(
                    out,
                    "{:>5} {:>14} {:>14} {:>10}",
                    m.n, "0 (rigid)", "0", "-"
                )
                .ok();
            }
            (false, Some(w)) => {
                let mut line = format!(
                    "{:>5} {:>14} {:>14} {:>10.1e}",
                    m.n,
                    sig(m.hz(), 9),
                    sig(hz(*w), 9),
                    rel(m.omega, *w)
                );
                if fe {
                    let mac = c.mac[i].unwrap_or(0.0);
                    let flag = if mac < MAC_THRESHOLD {
                        mismatched.push(m.n);
                        " shapes differ"
                    } else {
                        ""
                    };
                    line.push_str(&format!(
                        " {:>9.1e} {:>6.3}{flag}",
                        c.uncertainty[i].unwrap_or(0.0),
                        mac
                    ));
                }
                writeln!(out, "{line}").ok();
            }
            (false, None) => {}
        }
    }
    if let Some(n) = c.unpaired {
        writeln!(out, "note: {n}").ok();
    }
    if c.missing_count > 0 {
        let list: Vec<String> = c.missing.iter().map(|w| sig(hz(*w), 7)).collect();
        writeln!(
            out,
            "note: {} exact root{} below the highest mode compared {} no Ritz mode (the basis has too few functions of that family: raise N or M){}: {} Hz",
            c.missing_count,
            if c.missing_count == 1 { "" } else { "s" },
            if c.missing_count == 1 { "has" } else { "have" },
            if c.missing_count > list.len() { ", the first" } else { "" },
            list.join(", ")
        )
        .ok();
    }
    if !mismatched.is_empty() {
        let list: Vec<String> = mismatched.iter().map(|m| m.to_string()).collect();
        writeln!(
            out,
            "note: mode {} pairs by position with a reference mode whose shape differs (MAC < {MAC_THRESHOLD}): close modes in another order, or a mode the Ritz basis misses",
            list.join(", ")
        )
        .ok();
    }
}
