//! `wingmodes flutter`: the flutter and divergence points, then the p-k branches over the
//! speed sweep, as a table, one JSON object or CSV.

use std::fmt::Write;

use wingmodes::flutter::{self, Branch, FlutterAnalysis, FlutterError, FlutterPoint, Options};

use super::{Failure, emit, header, load, sig};
use crate::FlutterArgs;

/// Width of one branch's columns in the table: frequency and damping.
const FREQ_WIDTH: usize = 9;
const DAMPING_WIDTH: usize = 10;

pub fn run(args: &FlutterArgs) -> Result<(), Failure> {
    let l = load(&args.analysis)?;
    let sol = super::solve(&l)?;
    let r = flutter::analyze_with(&l.model, &sol, &Options::FULL).map_err(|e| match e {
        // What the file lacks: named by the file, as the load errors are.
        FlutterError::NoAero => format!("{}: {e}", args.analysis.model.display()),
        e => format!("{}: {e}", l.model.name),
    })?;
    for w in &r.warnings {
        super::note(&format!("wingmodes: warning: {w}"));
    }
    if args.json {
        let mut v = serde_json::to_value(&r).map_err(|e| format!("cannot write JSON: {e}"))?;
        if let Some(o) = v.as_object_mut() {
            o.insert("basis".into(), l.analysis.basis.as_str().into());
            let mut warnings = super::warnings_json(&sol);
            warnings.extend(r.warnings.iter().map(|w| w.to_string()));
            o.insert("warnings".into(), warnings.into());
        }
        return emit(&format!("{v}\n"));
    }
    if args.csv {
        return emit(&csv(&r));
    }
    let mut out = String::new();
    writeln!(out, "{}", header(&l, Some(&sol))).ok();
    out.push_str(&table(&r));
    emit(&out)
}

/// `speed,branch,frequency_hz,sigma,damping,converged`, one row per speed and branch; an
/// empty damping where the branch's frequency is zero.
fn csv(r: &FlutterAnalysis) -> String {
    let mut out = String::with_capacity(64 * r.speeds.len() * r.branches.len() + 64);
    out.push_str("speed,branch,frequency_hz,sigma,damping,converged\n");
    for (j, v) in r.speeds.iter().enumerate() {
        for b in &r.branches {
            let g = b.damping[j].map(|g| g.to_string()).unwrap_or_default();
            writeln!(
                out,
                "{v},{},{},{},{g},{}",
                b.branch, b.frequency_hz[j], b.sigma[j], b.converged[j]
            )
            .ok();
        }
    }
    out
}

fn point(p: &FlutterPoint) -> String {
    format!(
        "{} at {} rad/s ({} Hz), k = {}, branch {}",
        short(p.speed, 7),
        short(p.omega, 6),
        short(p.frequency_hz, 6),
        short(p.reduced_frequency, 5),
        p.branch
    )
}

/// The summary lines, then a row per speed with each branch's frequency (Hz) and damping g.
fn table(r: &FlutterAnalysis) -> String {
    let mut out = String::new();
    writeln!(
        out,
        "aero: density {}, lift slope {}/rad, {} branches, {} speeds to {}, b = {} (semichord at 0.75 semispan)",
        short(r.density, 6),
        short(r.lift_slope, 5),
        r.branches.len(),
        r.speeds.len(),
        short(*r.speeds.last().unwrap_or(&0.0), 6),
        short(r.reference_semichord, 6),
    )
    .ok();
    match &r.flutter {
        Some(p) => writeln!(out, "flutter (p-k): {}", point(p)),
        None => writeln!(out, "flutter (p-k): none up to the highest speed"),
    }
    .ok();
    if let Some(check) = &r.k_method {
        match (&check.flutter, &r.flutter) {
            (Some(k), Some(p)) => writeln!(
                out,
                "k-method:      {} (relative difference {:.1e})",
                short(k.speed, 7),
                ((k.speed - p.speed) / p.speed).abs()
            ),
            (Some(k), None) => writeln!(out, "k-method:      {}", point(k)),
            (None, _) => writeln!(out, "k-method:      no flutter up to the highest speed"),
        }
        .ok();
    }
    let rigid = r.branches.iter().filter(|b| b.rigid).count();
    if rigid == 0 {
        match &r.divergence {
            Some(d) => writeln!(
                out,
                "divergence:    {} (dynamic pressure {})",
                short(d.speed, 6),
                short(d.dynamic_pressure, 6)
            ),
            None => writeln!(out, "divergence:    none up to the highest speed"),
        }
        .ok();
    } else {
        writeln!(
            out,
            "divergence:    not computed: {rigid} rigid-body mode(s) take part in the {} case (the k-method is not run either)",
            r.case
        )
        .ok();
    }
    // Column heads: the branch (its wind-off mode) and its wind-off frequency.
    let cell = FREQ_WIDTH + DAMPING_WIDTH + 1;
    let mut head1 = format!("{:>9}", "");
    let mut head2 = format!("{:>9}", "speed");
    for b in &r.branches {
        let name = format!("branch {} ({} Hz)", b.branch, sig(b.wind_off_hz, 4));
        write!(head1, " |{name:>cell$}").ok();
        write!(head2, " |{:>FREQ_WIDTH$} {:>DAMPING_WIDTH$}", "Hz", "g").ok();
    }
    writeln!(out, "{head1}\n{head2}").ok();
    let mut estimates = false;
    for (j, v) in r.speeds.iter().enumerate() {
        let mut row = format!("{:>9}", short(*v, 6));
        for b in &r.branches {
            let mark = if b.converged[j] {
                ""
            } else {
                estimates = true;
                "*"
            };
            write!(
                row,
                " |{:>FREQ_WIDTH$} {:>DAMPING_WIDTH$}",
                sig(b.frequency_hz[j], 5),
                damping(b, j, mark)
            )
            .ok();
        }
        writeln!(out, "{row}").ok();
    }
    if r.branches
        .iter()
        .any(|b| b.damping.iter().any(Option::is_none))
    {
        writeln!(
            out,
            "Ns: a real (non-oscillating) root, no g; N is its sigma in 1/s (> 0: diverging)"
        )
        .ok();
    }
    if estimates {
        writeln!(
            out,
            "* quasi-steady estimate: the p-k iteration of this heavily damped root has no fixed point at that speed"
        )
        .ok();
    }
    out
}

/// The damping g of branch `b` at speed `j`, with `mark` appended; for a real root (no
/// frequency, so no g) its σ, marked `s`.
fn damping(b: &Branch, j: usize, mark: &str) -> String {
    match b.damping[j] {
        Some(0.0) => format!("0{mark}"),
        Some(g) => format!("{}{mark}", sig(g, 4)),
        None => format!("{}s{mark}", short(b.sigma[j], 3)),
    }
}

/// `v` to `digits` significant figures without trailing zeros (`1.225`, `300`).
fn short(v: f64, digits: usize) -> String {
    let s = sig(v, digits);
    if s.contains('.') && !s.contains('e') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}
