//! `wingmodes flutter`: the instabilities (flutter, divergence, static), then the p-k branches
//! over the speed sweep, as a table of 80-column blocks, one JSON object or CSV. Every number
//! carries its unit where the model's `units` label names a system.

use std::fmt::Write;

use wingmodes::flutter::{
    self, Branch, FlutterAnalysis, FlutterError, Instability, InstabilityKind, Options,
};
use wingmodes::model::{AeroField, Condition, Field};
use wingmodes::units::UnitSystem;

use super::{Failure, emit, header, load, sig};
use crate::FlutterArgs;

/// The table's width, and the width of one branch's columns: frequency and damping.
const WIDTH: usize = 80;
const SPEED_WIDTH: usize = 10;
const FREQ_WIDTH: usize = 9;
const DAMPING_WIDTH: usize = 10;

pub fn run(args: &FlutterArgs) -> Result<(), Failure> {
    let mut l = load(&args.analysis)?;
    conditions_from_flags(args, &mut l.model)?;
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
        let sensitivities = if args.sensitivities {
            sensitivities_json(&l, &sol, &r)?
        } else {
            None
        };
        if let Some(o) = v.as_object_mut() {
            if let Some(s) = sensitivities {
                o.insert("sensitivities".into(), s);
            }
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
    for line in header(&l, Some(&sol)).lines() {
        out.push_str(&wrap(line, 10));
    }
    out.push_str(&table(&r));
    emit(&out)
}

/// `--sensitivities`: those of the flutter point's speed (null, with a warning, where there is
/// none to differentiate: no flutter, or unstable from rest).
fn sensitivities_json(
    l: &super::Loaded,
    sol: &wingmodes::Solution,
    r: &FlutterAnalysis,
) -> Result<Option<serde_json::Value>, Failure> {
    let value = match r.flutter {
        Some(p) if !p.unstable_from_rest => {
            let s = flutter::sensitivity::flutter_sensitivities(&l.model, sol, &p)
                .map_err(|e| format!("{}: {e}", l.model.name))?;
            serde_json::to_value(&s).map_err(|e| format!("cannot write JSON: {e}"))?
        }
        _ => {
            super::note(
                "wingmodes: warning: no flutter point with a speed to differentiate: sensitivities null",
            );
            serde_json::Value::Null
        }
    };
    Ok(Some(value))
}

/// `--density` or `--altitude`: the model's conditions replaced by the list, then the model
/// checked again (an altitude out of range, a unit system without ISA, a Mach number beyond
/// the limit), an error naming the flag and the value.
fn conditions_from_flags(args: &FlutterArgs, model: &mut wingmodes::Model) -> Result<(), Failure> {
    let (flag, list) = if !args.altitude.is_empty() {
        ("--altitude", &args.altitude)
    } else if !args.density.is_empty() {
        ("--density", &args.density)
    } else {
        return Ok(());
    };
    let Some(aero) = model.aero.as_mut() else {
        return Ok(());
    };
    aero.conditions = list
        .iter()
        .map(|&v| Condition {
            altitude: (flag == "--altitude").then_some(v),
            density: (flag == "--density").then_some(v),
            speed_of_sound: None,
        })
        .collect();
    model.validate().map_err(|e| match e.path {
        Field::Aero(AeroField::Condition(i, _)) => super::usage(format!(
            "{flag}: value {} ({}): {}",
            i + 1,
            wingmodes::model::num(list[i]),
            e.reason()
        )),
        _ => super::usage(format!("{flag}: {e}")),
    })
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

/// The unit names of the output: the model's system's, or the dimensions where the label
/// names none.
struct Units {
    speed: &'static str,
    length: &'static str,
    density: &'static str,
    pressure: &'static str,
    known: bool,
}

impl Units {
    fn of(label: &str) -> Units {
        match UnitSystem::of(label) {
            Some(s) => Units {
                speed: s.speed(),
                length: s.length(),
                density: s.density(),
                pressure: s.pressure(),
                known: true,
            },
            None => Units {
                speed: "L/s",
                length: "L",
                density: "M/L³",
                pressure: "F/L²",
                known: false,
            },
        }
    }
}

/// `v` to `digits` significant figures without trailing zeros (`1.225`, `300`, `1.146e-7`).
fn short(v: f64, digits: usize) -> String {
    let s = sig(v, digits);
    let (mantissa, exponent) = match s.find('e') {
        Some(i) => s.split_at(i),
        None => (s.as_str(), ""),
    };
    if mantissa.contains('.') {
        format!(
            "{}{exponent}",
            mantissa.trim_end_matches('0').trim_end_matches('.')
        )
    } else {
        s
    }
}

/// An estimated relative error as `± 2e-6`.
fn plus_minus(e: f64) -> String {
    format!("± {:.0e}", e)
}

/// One instability as a line of the list.
fn instability(i: &Instability, u: &Units) -> String {
    let what = format!("{:<12}", i.kind.as_str());
    let at = if i.unstable_from_rest {
        format!(
            "unstable from rest (at every speed down to {} {})",
            short(i.speed, 3),
            u.speed
        )
    } else {
        let mut s = format!("{} {}", short(i.speed, 7), u.speed);
        match i.kind {
            InstabilityKind::Flutter => write!(
                s,
                " at {} rad/s ({} Hz)",
                short(i.omega, 6),
                short(i.frequency_hz, 5)
            ),
            _ => write!(s, ", q = {} {}", short(i.dynamic_pressure, 6), u.pressure),
        }
        .ok();
        s
    };
    let mut line = format!("  {what}{at}, branch {}", i.branch_name);
    if let Some(v) = i.stable_again {
        write!(line, ", damped again at {} {}", short(v, 6), u.speed).ok();
    }
    line
}

/// Wrap `text` at `WIDTH` columns between words (runs of spaces kept), continuation lines
/// indented by `indent`.
fn wrap(text: &str, indent: usize) -> String {
    let mut out = String::new();
    let mut line = String::new();
    for (i, word) in text.split(' ').enumerate() {
        let add = if i == 0 {
            word.to_string()
        } else {
            format!(" {word}")
        };
        let full = line.chars().count() + add.chars().count() > WIDTH;
        if full && !word.is_empty() && !line.trim().is_empty() {
            out.push_str(line.trim_end());
            out.push('\n');
            line = " ".repeat(indent) + word;
        } else {
            line.push_str(&add);
        }
    }
    out.push_str(&line);
    out.push('\n');
    out
}

/// The summary lines, the instabilities, then the V-g table in blocks of as many branches as
/// fit 80 columns: a row per speed with each branch's frequency (Hz) and damping g.
fn table(r: &FlutterAnalysis) -> String {
    let u = Units::of(&r.units);
    let mut out = String::new();
    let vmax = r.speeds.last().copied().unwrap_or(0.0);
    out.push_str(&wrap(
        &format!(
            "aero: density {} {}, lift slope {}/rad, b = {} {} (semichord at 0.75 semispan), {} branches, {} speeds to {} {}",
            short(r.density, 6),
            u.density,
            short(r.lift_slope, 5),
            short(r.reference_semichord, 6),
            u.length,
            r.branches.len(),
            r.speeds.len(),
            short(vmax, 6),
            u.speed,
        ),
        6,
    ));
    if !u.known {
        out.push_str("units: the model's consistent units (length L, mass M, force F)\n");
    }
    match &r.flutter {
        Some(p) if p.unstable_from_rest => {
            out.push_str(&wrap(
                &format!(
                    "flutter (p-k): unstable from rest, branch {} (at every speed down to {} {})",
                    r.branches[p.index].name,
                    short(p.speed, 3),
                    u.speed
                ),
                15,
            ));
            Ok(())
        }
        Some(p) => {
            let estimate = p
                .error_estimate
                .map(|e| format!(" {}", plus_minus(e)))
                .unwrap_or_default();
            out.push_str(&wrap(
                &format!(
                    "flutter (p-k): {} {}{estimate} at {} rad/s ({} Hz), k = {}, branch {}",
                    short(p.speed, 7),
                    u.speed,
                    short(p.omega, 6),
                    short(p.frequency_hz, 6),
                    short(p.reduced_frequency, 5),
                    r.branches[p.index].name
                ),
                15,
            ));
            Ok(())
        }
        None => writeln!(
            out,
            "flutter (p-k): none up to {} {}",
            short(vmax, 6),
            u.speed
        ),
    }
    .ok();
    if let Some(check) = &r.k_method {
        match (&check.flutter, &r.flutter) {
            (Some(k), Some(p)) => writeln!(
                out,
                "k-method:      {} {} (relative difference {:.1e})",
                short(k.speed, 7),
                u.speed,
                ((k.speed - p.speed) / p.speed).abs()
            ),
            (Some(k), None) => writeln!(
                out,
                "k-method:      {} {} at {} rad/s, branch {}",
                short(k.speed, 7),
                u.speed,
                short(k.omega, 6),
                k.branch
            ),
            (None, _) => writeln!(
                out,
                "k-method:      no flutter up to {} {}",
                short(vmax, 6),
                u.speed
            ),
        }
        .ok();
    }
    let rigid = r.branches.iter().filter(|b| b.rigid).count();
    if rigid == 0 {
        match &r.divergence {
            Some(d) => writeln!(
                out,
                "divergence:    {} {} (dynamic pressure {} {})",
                short(d.speed, 6),
                u.speed,
                short(d.dynamic_pressure, 6),
                u.pressure
            ),
            None => writeln!(
                out,
                "divergence:    none up to {} {}",
                short(vmax, 6),
                u.speed
            ),
        }
        .ok();
    } else {
        out.push_str(&wrap(
            &format!(
                "divergence:    no static problem with {rigid} rigid-body mode(s) in the {} case, no k-method either: see the instabilities",
                r.case
            ),
            15,
        ));
    }
    conditions_table(r, &u, &mut out);
    if r.instabilities.is_empty() {
        writeln!(
            out,
            "instabilities: none up to {} {}",
            short(vmax, 6),
            u.speed
        )
        .ok();
    } else {
        writeln!(out, "instabilities:").ok();
        for i in &r.instabilities {
            out.push_str(&wrap(&instability(i, &u), 14));
        }
    }
    vg_blocks(r, &mut out);
    out
}

/// The flight conditions: a row each with what gives it (altitude or density), the flutter
/// speed, frequency, reduced frequency and Mach number, and divergence.
fn conditions_table(r: &FlutterAnalysis, u: &Units, out: &mut String) {
    if r.conditions.is_empty() {
        return;
    }
    let vmax = r.speeds.last().copied().unwrap_or(0.0);
    writeln!(
        out,
        "conditions (density in {}, speeds in {} up to {}):",
        u.density,
        u.speed,
        short(vmax, 6)
    )
    .ok();
    writeln!(
        out,
        "{:>9} {:>10} {:>11} {:>9} {:>7} {:>6} {:>11}",
        "alt. m", "density", "flutter", "rad/s", "k", "Mach", "divergence"
    )
    .ok();
    let dash = |x: Option<String>| x.unwrap_or_else(|| "-".to_string());
    for c in &r.conditions {
        let f = c.flutter.as_ref();
        let flutter = match f {
            Some(p) if p.unstable_from_rest => "from rest".to_string(),
            Some(p) => short(p.speed, 6),
            None => "none".to_string(),
        };
        let divergence = match (&c.divergence, r.branches.iter().any(|b| b.rigid)) {
            (_, true) => "-".to_string(),
            (Some(d), false) => short(d.speed, 6),
            (None, false) => "none".to_string(),
        };
        writeln!(
            out,
            "{:>9} {:>10} {:>11} {:>9} {:>7} {:>6} {:>11}",
            dash(c.altitude_m.map(|h| short(h, 6))),
            short(c.density, 4),
            flutter,
            dash(f.map(|p| short(p.omega, 5))),
            dash(f.map(|p| short(p.reduced_frequency, 4))),
            dash(f.and_then(|p| p.mach).map(|m| format!("{m:.3}"))),
            divergence,
        )
        .ok();
    }
}

/// The V-g table in blocks of branches that fit [`WIDTH`].
fn vg_blocks(r: &FlutterAnalysis, out: &mut String) {
    let cell = FREQ_WIDTH + DAMPING_WIDTH + 3;
    let per = ((WIDTH - SPEED_WIDTH) / cell).max(1);
    let mut estimates = false;
    let n = r.branches.len();
    for (k, block) in r.branches.chunks(per).enumerate() {
        let first = k * per + 1;
        writeln!(
            out,
            "\nV-g, branches {first}-{} of {n}:",
            first + block.len() - 1
        )
        .ok();
        let mut head1 = format!("{:>SPEED_WIDTH$}", "");
        let mut head2 = format!("{:>SPEED_WIDTH$}", "speed");
        for b in block {
            let name = format!("{:.w$}", b.name, w = cell - 2);
            write!(head1, " |{name:>w$}", w = cell - 2).ok();
            write!(head2, " |{:>FREQ_WIDTH$} {:>DAMPING_WIDTH$}", "Hz", "g").ok();
        }
        writeln!(out, "{head1}\n{head2}").ok();
        for (j, v) in r.speeds.iter().enumerate() {
            let mut row = format!("{:>SPEED_WIDTH$}", short(*v, 6));
            for b in block {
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
    }
    let u = Units::of(&r.units);
    writeln!(
        out,
        "\nspeed in {}; Hz and g of each branch at each speed",
        u.speed
    )
    .ok();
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
        out.push_str(&wrap(
            "* quasi-steady estimate: the p-k iteration of this heavily damped root has no fixed point at that speed",
            2,
        ));
    }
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
