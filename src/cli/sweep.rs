//! `wingmodes sweep`: `omega_rad_s,frequency_hz,det` CSV of D(ω)/det(M_r). What the root search
//! had to resolve goes to standard error, so standard output stays pure CSV.

use wingmodes::model::num;
use wingmodes::report::{sci, sig};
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
        // Shortest text that reads back exactly, in exponent form where that is shorter
        // (so 1e300 is not 301 digits).
        text.push_str(&format!("{},{},{}\n", num(*w), num(hz(*w)), sci(*d, 9)));
    }
    super::emit(&text)?;
    let roots: Vec<String> = sw.roots.iter().map(|w| sig(hz(*w), 7)).collect();
    let list = if roots.is_empty() {
        String::new()
    } else {
        format!(": {} Hz", roots.join(", "))
    };
    let mut note = format!(
        "# {} roots below {} Hz (Sturm count {}, {} rigid; {}){list}",
        sw.roots.len(),
        sig(hz(omega_max), 7),
        sw.expected,
        sw.rigid,
        super::basis_text(l.analysis.basis, Some(&sol)),
    );
    for n in &sw.notes {
        note.push_str(&format!("\n# note: {n}"));
    }
    super::note(&note);
    Ok(())
}
