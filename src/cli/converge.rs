//! `wingmodes converge`: the first elastic frequencies as N = M grows, with the change from the
//! previous row, and the exact values when the model has them.

use std::f64::consts::PI;
use std::fmt::Write;

use serde_json::json;
use wingmodes::convergence::{MAX_TERMS, study, term_counts};
use wingmodes::exact::UniformWing;

use super::{emit, load, sig};
use crate::ConvergeArgs;

pub fn run(args: &ConvergeArgs) -> Result<(), String> {
    if !(2..=MAX_TERMS).contains(&args.max_terms) {
        return Err(format!(
            "--max-terms: must be between 2 and {MAX_TERMS} (got {})",
            args.max_terms
        ));
    }
    if args.modes == 0 {
        return Err("--modes: must be at least 1".into());
    }
    let l = load(&args.analysis)?;
    let terms = term_counts(args.max_terms);
    let rows = study(&l.model, &l.analysis, &terms, args.modes)
        .map_err(|e| format!("{}: {e}", l.model.name))?;
    let n_modes = rows.iter().map(|r| r.omega.len()).max().unwrap_or(0);
    let exact: Option<Vec<f64>> = UniformWing::from_model(&l.model).ok().and_then(|w| {
        let top = rows.last()?.omega.last().copied()?;
        w.frequencies(l.analysis.case, l.analysis.coupling, 1.02 * top, 4000)
            .ok()
            .map(|r| r.into_iter().take(n_modes).collect())
    });
    let hz = |w: f64| w / (2.0 * PI);
    if args.json {
        let js: Vec<_> = rows
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let change = (i > 0).then(|| r.change_from(&rows[i - 1]));
                json!({"terms": r.terms, "hz": r.omega.iter().map(|w| hz(*w)).collect::<Vec<_>>(), "change": change})
            })
            .collect();
        let v = json!({
            "model": l.model.name, "case": l.analysis.case.as_str(),
            "coupling": l.analysis.coupling.as_str(), "rows": js,
            "exact_hz": exact.as_ref().map(|e| e.iter().map(|w| hz(*w)).collect::<Vec<_>>()),
        });
        return emit(&format!("{v}\n"));
    }
    let mut out = String::new();
    writeln!(
        out,
        "model: {}\nanalysis: {}, {}, N = M = {}..{}, sweep {} deg\nelastic frequencies in Hz; (relative change from the row above)",
        l.model.name,
        l.analysis.case,
        l.analysis.coupling,
        terms[0],
        args.max_terms,
        l.model.sweep_deg
    )
    .ok();
    let mut head = format!("{:>5}", "N=M");
    for k in 0..n_modes {
        head.push_str(&format!(" {:>12} {:>10}", format!("mode {}", k + 1), ""));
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
            line.push_str(&format!(" {:>12} {:>10}", sig(hz(*w), 8), c));
        }
        writeln!(out, "{}", line.trim_end()).ok();
    }
    match exact {
        Some(e) => {
            let mut line = format!("{:>5}", "exact");
            for w in &e {
                line.push_str(&format!(" {:>12} {:>10}", sig(hz(*w), 8), ""));
            }
            writeln!(out, "{}", line.trim_end()).ok();
        }
        None => {
            writeln!(
                out,
                "(no exact solution for this model: the rows above are the evidence)"
            )
            .ok();
        }
    }
    emit(&out)
}
