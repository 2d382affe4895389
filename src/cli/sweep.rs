//! `wingmodes sweep`: `omega_rad_s,frequency_hz,det` CSV of D(ω)/det(M_r). What the root search
//! had to resolve goes to standard error, so standard output stays pure CSV.

use wingmodes::report::sci;
use wingmodes::solver::sweep_points;
use wingmodes::units::hz;

use super::{Failure, field_message, load, usage};
use crate::SweepArgs;

pub fn run(args: &SweepArgs) -> Result<(), Failure> {
    let l = load(&args.analysis)?;
    let sol = super::solve(&l)?;
    // The model's own sweep settings were validated with it: what fails here came from a flag.
    let points = sweep_points(&l.model, args.points).map_err(|e| usage(field_message(&e)))?;
    let omega_max = sol
        .omega_max(&l.model, args.omega_max)
        .map_err(|e| usage(field_message(&e)))?;
    let sw = sol
        .sweep(omega_max, points, args.method)
        .map_err(|e| format!("{}: {e}", l.model.name))?;
    let mut text = String::with_capacity(40 * points);
    text.push_str("omega_rad_s,frequency_hz,det\n");
    for (w, d) in sw.omega.iter().zip(&sw.det) {
        text.push_str(&format!("{w},{},{}\n", hz(*w), sci(*d, 9)));
    }
    super::emit(&text)?;
    let roots: Vec<String> = sw.roots.iter().map(|w| format!("{:.6}", hz(*w))).collect();
    let mut note = format!(
        "# {} roots below {:.6} Hz (Sturm count {}, {} rigid; {}): {} Hz",
        sw.roots.len(),
        hz(omega_max),
        sw.expected,
        sw.rigid,
        super::basis_text(l.analysis.basis, Some(&sol)),
        roots.join(", ")
    );
    for n in &sw.notes {
        note.push_str(&format!("\n# note: {n}"));
    }
    super::note(&note);
    Ok(())
}
