//! `wingmodes compare BASE NEW`: the modes of NEW matched to those of BASE by the
//! mass-weighted modal assurance criterion and an optimal one-to-one assignment
//! (`wingmodes::tracking`, `docs/method.md` §"Mode tracking"), with the change of each matched
//! frequency.

use std::fmt::Write;

use serde_json::json;
use wingmodes::tracking::{Baseline, MIN_MAC, Tracking};

use super::{Failure, Loaded, emit, header, load, sig, usage};
use crate::CompareArgs;

pub fn run(args: &CompareArgs) -> Result<(), Failure> {
    if args.baseline.as_os_str() == "-" && args.analysis.model.as_os_str() == "-" {
        return Err(usage(
            "BASE and NEW are both - : standard input holds one model; give the other as a file",
        ));
    }
    let mut base_args = args.analysis.clone();
    base_args.model = args.baseline.clone();
    let base = load(&base_args)?;
    let new = load(&args.analysis)?;
    check_units(&base, &new)?;
    let base_sol = super::solve(&base)?;
    let new_sol = super::solve(&new)?;
    let tracking = Baseline::of(&base.model, &base_sol).track(&new.model, &new_sol);
    let warnings = mismatch_warnings(&base, &base_sol, &new, &new_sol, &tracking);
    for w in &warnings {
        super::note(&format!("wingmodes: warning: {w}"));
    }
    if args.json {
        let mut v = to_json(&base, &new, &new_sol, &tracking);
        v["warnings"] = serde_json::json!(warnings);
        return emit(&format!("{v}\n"));
    }
    let mut out = String::new();
    writeln!(out, "baseline {}", header(&base, Some(&base_sol))).ok();
    writeln!(out, "{}", header(&new, Some(&new_sol))).ok();
    if let Some(why) = tracking.not_compared {
        writeln!(out, "{why}").ok();
        return emit(&out);
    }
    writeln!(
        out,
        "{:>5} {:>12}  {:<12} {:>5} {:>12} {:>9} {:>6}",
        "mode", "Hz", "content", "base", "base Hz", "change", "MAC"
    )
    .ok();
    for (m, t) in new_sol.modes().iter().zip(&tracking.modes) {
        let content = if m.rigid {
            "rigid".to_string()
        } else {
            format!(
                "{} {:.0}%",
                m.content(),
                100.0 * m.bending_fraction.max(1.0 - m.bending_fraction)
            )
        };
        let (bn, bhz) = match (t.baseline_n, t.baseline_hz) {
            (Some(n), Some(h)) => (
                format!("{n}{}", if t.swapped { "*" } else { "" }),
                sig(h, 6),
            ),
            _ => ("-".into(), "-".into()),
        };
        let delta = t.delta_pct.map_or("-".to_string(), |d| format!("{d:+.2}%"));
        let mac = t.mac.map_or("-".to_string(), |v| format!("{v:.3}"));
        writeln!(
            out,
            "{:>5} {:>12}  {:<12} {:>5} {:>12} {:>9} {:>6}",
            m.n,
            sig(m.hz(), 6),
            content,
            bn,
            bhz,
            delta,
            mac
        )
        .ok();
    }
    writeln!(
        out,
        "base: the baseline mode matched (mass-weighted MAC, one to one; * = the modes changed order; - = no match above MAC {MIN_MAC})"
    )
    .ok();
    emit(&out)
}

/// Two models in different unit systems are not compared: a frequency's change across them
/// would be a change of units as much as of the wing. Known systems are compared as systems
/// (`SI` and `SI (m, kg, s)` are one), other labels as written; a model without a label is
/// not checked.
fn check_units(base: &Loaded, new: &Loaded) -> Result<(), Failure> {
    use wingmodes::tui::view::units::System;
    let (a, b) = (base.model.units.trim(), new.model.units.trim());
    if a.is_empty() || b.is_empty() {
        return Ok(());
    }
    let same = match (System::of(a), System::of(b)) {
        (Some(x), Some(y)) => x == y,
        _ => a.eq_ignore_ascii_case(b),
    };
    if same {
        return Ok(());
    }
    Err(format!(
        "the baseline is in {}, the model in {}: compare refuses models in different unit systems (convert one, or export both to the same units first)",
        super::printable(a),
        super::printable(b)
    )
    .into())
}

/// A warning for each matched pair whose frequency's error estimate is flagged `!` (the
/// Ritz shape disagrees with the reference's): its change may belong to the discretization.
fn mismatch_warnings(
    base: &Loaded,
    base_sol: &wingmodes::Solution,
    new: &Loaded,
    new_sol: &wingmodes::Solution,
    t: &Tracking,
) -> Vec<String> {
    use wingmodes::estimate::Pairing;
    let flagged = |l: &Loaded, sol: &wingmodes::Solution| -> Vec<bool> {
        match super::solve::estimates(l, sol) {
            Ok(e) => e
                .modes
                .iter()
                .map(|m| matches!(m.map(|m| m.pairing), Some(Pairing::ShapeMismatch { .. })))
                .collect(),
            Err(_) => Vec::new(),
        }
    };
    let (fb, fn_) = (flagged(base, base_sol), flagged(new, new_sol));
    let mut modes = Vec::new();
    for (i, (m, tr)) in new_sol.modes().iter().zip(&t.modes).enumerate() {
        let Some(bn) = tr.baseline_n else { continue };
        let bi = base_sol.modes().iter().position(|b| b.n == bn);
        let here = fn_.get(i).copied().unwrap_or(false);
        let there = bi.and_then(|k| fb.get(k).copied()).unwrap_or(false);
        if here || there {
            modes.push(m.n.to_string());
        }
    }
    if modes.is_empty() {
        return Vec::new();
    }
    vec![format!(
        "mode{} {} matched, and the error estimate of the mode or of its baseline mode is flagged ! (the Ritz shape disagrees with the reference's): the change may be the discretization's; add functions (--bending-modes, --torsion-modes)",
        if modes.len() == 1 { "" } else { "s" },
        modes.join(", ") + if modes.len() == 1 { " is" } else { " are" }
    )]
}

fn to_json(
    base: &Loaded,
    new: &Loaded,
    sol: &wingmodes::Solution,
    t: &Tracking,
) -> serde_json::Value {
    let modes: Vec<serde_json::Value> = sol
        .modes()
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let tr = t.get(i);
            json!({
                "n": m.n,
                "frequency_hz": m.hz(),
                "rigid": m.rigid,
                "content": m.content(),
                "baseline_n": tr.and_then(|x| x.baseline_n),
                "baseline_frequency_hz": tr.and_then(|x| x.baseline_hz),
                "delta_pct": tr.and_then(|x| x.delta_pct),
                "mac": tr.and_then(|x| x.mac),
                "swapped": tr.is_some_and(|x| x.swapped),
            })
        })
        .collect();
    json!({
        "baseline": base.model.name,
        "model": new.model.name,
        "case": new.analysis.case.as_str(),
        "coupling": new.analysis.coupling.as_str(),
        "compared": t.not_compared.is_none(),
        "not_compared": t.not_compared.map(|w| w.to_string()),
        "min_mac": MIN_MAC,
        "modes": modes,
    })
}
