//! `wingmodes converge`: the first elastic frequencies as terms are added, with the change from
//! the previous row, each with its error estimate against the converged finite-element
//! reference, and the exact values when the model has them. By default N = M grows together;
//! `--bending-modes N` holds N and steps M, `--torsion-modes M` holds M and steps N.

use std::fmt::Write;

use serde_json::json;
use wingmodes::convergence::{MAX_TERMS, Row, Vary, study_against, term_counts};
use wingmodes::estimate;
use wingmodes::exact::UniformWing;
use wingmodes::units::hz;

use super::{Failure, Loaded, Unreferenced, emit, load, sig, usage};
use crate::ConvergeArgs;

/// Points of the exact root search grid for the exact row.
const EXACT_GRID: usize = 4000;
/// Margin above the highest Ritz frequency of the study up to which exact roots are sought.
const EXACT_MARGIN: f64 = 1.02;

/// What the study varies, from which term-count flags were given.
fn vary_of(args: &ConvergeArgs) -> Result<Vary, Failure> {
    match (args.analysis.bending_modes, args.analysis.torsion_modes) {
        (None, None) => Ok(Vary::Both),
        (Some(_), None) => Ok(Vary::Torsion),
        (None, Some(_)) => Ok(Vary::Bending),
        (Some(_), Some(_)) => Err(usage(
            "--bending-modes and --torsion-modes together leave nothing to vary: give at most one (it holds that count while the other grows)",
        )),
    }
}

/// The schema names of the term counts that vary.
fn varied_names(vary: Vary) -> Vec<&'static str> {
    match vary {
        Vary::Both => vec!["bending_modes", "torsion_modes"],
        Vary::Bending => vec!["bending_modes"],
        Vary::Torsion => vec!["torsion_modes"],
    }
}

pub fn run(args: &ConvergeArgs) -> Result<(), Failure> {
    if !(2..=MAX_TERMS).contains(&args.max_terms) {
        return Err(usage(format!(
            "--max-terms: must be between 2 and {MAX_TERMS} (got {})",
            args.max_terms
        )));
    }
    if args.modes == 0 {
        return Err(usage("--modes: must be at least 1"));
    }
    let vary = vary_of(args)?;
    let l = load(&args.analysis)?;
    let terms = term_counts(args.max_terms);
    let reference =
        estimate::reference_for(&l.model, l.analysis.case, l.analysis.coupling, args.modes);
    let rows = study_against(
        &l.model,
        &l.analysis,
        vary,
        &terms,
        args.modes,
        reference.as_ref().ok(),
    )
    .map_err(|e| format!("{}: {e}", l.model.name))?;
    let reference = reference.map_err(Unreferenced::Estimate);
    let n_modes = rows.iter().map(|r| r.omega.len()).max().unwrap_or(0);
    let exact: Option<Vec<f64>> = UniformWing::from_model(&l.model).ok().and_then(|w| {
        let top = rows.last()?.omega.last().copied()?;
        let low = rows.last()?.omega.first().copied()?;
        w.frequencies_from(
            l.analysis.case,
            l.analysis.coupling,
            1e-3 * low,
            EXACT_MARGIN * top,
            EXACT_GRID,
        )
        .ok()
        .map(|r| r.into_iter().take(n_modes).collect())
    });
    let reference_hz: Result<Vec<f64>, Unreferenced> = reference
        .as_ref()
        .map(|r| r.omega.iter().take(n_modes).map(|w| hz(*w)).collect())
        .map_err(|e| e.clone());
    if args.json {
        return emit(&format!(
            "{}\n",
            to_json(&l, vary, &rows, exact.as_deref(), &reference_hz)
        ));
    }
    emit(&table(
        &l,
        vary,
        &terms,
        &rows,
        n_modes,
        exact.as_deref(),
        &reference_hz,
        args.max_terms,
    ))
}

fn to_json(
    l: &Loaded,
    vary: Vary,
    rows: &[Row],
    exact: Option<&[f64]>,
    reference_hz: &Result<Vec<f64>, Unreferenced>,
) -> serde_json::Value {
    let js: Vec<_> = rows
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let change = (i > 0).then(|| r.change_from(&rows[i - 1]));
            json!({"terms": r.terms, "hz": r.omega.iter().map(|w| hz(*w)).collect::<Vec<_>>(), "change": change, "error_estimate": r.estimate})
        })
        .collect();
    let fixed = match vary {
        Vary::Both => json!({}),
        Vary::Bending => json!({"torsion_modes": l.analysis.torsion_modes}),
        Vary::Torsion => json!({"bending_modes": l.analysis.bending_modes}),
    };
    json!({
        "model": l.model.name, "case": l.analysis.case.as_str(),
        "coupling": l.analysis.coupling.as_str(),
        "basis": l.analysis.basis.as_str(),
        "varied": varied_names(vary), "fixed": fixed, "rows": js,
        "exact_hz": exact.map(|e| e.iter().map(|w| hz(*w)).collect::<Vec<_>>()),
        "reference_hz": reference_hz.as_ref().ok(),
        "warnings": reference_hz.as_ref().err().map(|e| vec![e.to_string()]).unwrap_or_default(),
    })
}

#[allow(clippy::too_many_arguments)]
fn table(
    l: &Loaded,
    vary: Vary,
    terms: &[usize],
    rows: &[Row],
    n_modes: usize,
    exact: Option<&[f64]>,
    reference_hz: &Result<Vec<f64>, Unreferenced>,
    max_terms: usize,
) -> String {
    let range = format!("{}..{}", terms[0], max_terms);
    let (counts, column) = match vary {
        Vary::Both => (format!("N = M = {range}"), "N=M"),
        Vary::Bending => (
            format!("N = {range}, M = {}", l.analysis.torsion_modes),
            "N",
        ),
        Vary::Torsion => (
            format!("N = {}, M = {range}", l.analysis.bending_modes),
            "M",
        ),
    };
    let mut out = String::new();
    writeln!(
        out,
        "model: {}\nanalysis: {}, {}, {counts}, {} basis, sweep {} deg\nelastic frequencies in Hz, (relative change from the row above) and [estimated relative error]",
        l.model.name, l.analysis.case, l.analysis.coupling, l.analysis.basis, l.model.sweep_deg
    )
    .ok();
    let mut head = format!("{column:>5}");
    for k in 0..n_modes {
        head.push_str(&format!(
            " {:>12} {:>10} {:>9}",
            format!("mode {}", k + 1),
            "",
            ""
        ));
    }
    writeln!(out, "{}", head.trim_end()).ok();
    for (i, r) in rows.iter().enumerate() {
        let mut line = format!("{:>5}", r.terms);
        let change = (i > 0).then(|| r.change_from(&rows[i - 1]));
        for (k, w) in r.omega.iter().enumerate() {
            let c = change
                .as_ref()
                .and_then(|c| c.get(k))
                .map(|c| format!("({c:+.1e})"))
                .unwrap_or_default();
            let e = r
                .estimate
                .get(k)
                .copied()
                .flatten()
                .map(|e| format!("[{e:.1e}]"))
                .unwrap_or_default();
            line.push_str(&format!(" {:>12} {:>10} {:>9}", sig(hz(*w), 8), c, e));
        }
        writeln!(out, "{}", line.trim_end()).ok();
    }
    let reference_row = |out: &mut String, name: &str, v: &[f64]| {
        let mut line = format!("{name:>5}");
        for w in v {
            line.push_str(&format!(" {:>12} {:>10} {:>9}", sig(*w, 8), "", ""));
        }
        writeln!(out, "{}", line.trim_end()).ok();
    };
    if let Ok(r) = reference_hz {
        reference_row(&mut out, "FE", r);
    }
    if let Some(e) = exact {
        let e: Vec<f64> = e.iter().map(|w| hz(*w)).collect();
        reference_row(&mut out, "exact", &e);
    }
    match reference_hz {
        Ok(_) => writeln!(
            out,
            "FE: the finite-element reference, converged and extrapolated; [..]: |Ritz - FE|/FE plus its uncertainty"
        ),
        Err(e) => writeln!(out, "{e}"),
    }
    .ok();
    out
}
