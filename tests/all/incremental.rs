//! Incremental assembly (`docs/method.md` §"Incremental assembly"): after a long random sequence
//! of station edits, the matrices updated in place agree with a full assembly to rounding.

use wingmodes::model::{BasisKind, Field, StationField};
use wingmodes::solver::Solver;
use wingmodes::{Analysis, solve};

use crate::common::*;

fn max_abs(a: &nalgebra::DMatrix<f64>) -> f64 {
    a.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn check(name: &str, basis: BasisKind, fields: &[StationField], edits: usize) {
    let mut m = model(name);
    let mut a = Analysis::from_model(&m);
    a.basis = basis;
    let mut solver = Solver::new();
    solver.solve(&m, &a).unwrap();
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let n = m.stations.len();
    let mut incremental = 0;
    for step in 0..edits {
        let i = ((rnd() * n as f64) as usize).min(n - 1);
        let q = fields[((rnd() * fields.len() as f64) as usize).min(fields.len() - 1)];
        let f = Field::Station(i, q);
        let v = m.value(f).unwrap();
        m.set_value(f, v * (0.8 + 0.4 * rnd()));
        // Keep Im ≥ me²/m, as a valid model has it.
        let s = &mut m.stations[i];
        s.im = s.im.max(1.01 * s.me * s.me / s.m.max(1e-300));
        let inc = solver.solve(&m, &a).unwrap();
        incremental += usize::from(solver.last_incremental());
        if step % 37 == 0 || step + 1 == edits {
            let full = solve(&m, &a).unwrap();
            for (x, y, what) in [
                (inc.system().m(), full.system().m(), "M"),
                (inc.system().k(), full.system().k(), "K"),
            ] {
                let d = max_abs(&(x - y));
                assert!(
                    d <= 1e-12 * max_abs(y),
                    "{name} step {step}: {what} differs by {d:e}"
                );
            }
            for (p, q) in inc
                .modes()
                .iter()
                .zip(full.modes())
                .filter(|(p, _)| !p.rigid)
                .take(6)
            {
                assert!(
                    (p.omega - q.omega).abs() <= 1e-10 * q.omega,
                    "{name} step {step}"
                );
            }
        }
    }
    // Nearly all were in place (the periodic full assemblies, and with the enriched basis the
    // solves whose quadrature plan changed, are not).
    assert!(
        10 * incremental >= 9 * edits,
        "{name}: {incremental} of {edits}"
    );
}

#[test]
fn incremental_and_full_assembly_agree_after_random_edits() {
    use StationField::*;
    // Every field, the cantilever basis (its samples never change).
    check(
        "transport_wing.yaml",
        BasisKind::Cantilever,
        &[M, Me, Im, Ei, Gj],
        600,
    );
    // Mass edits keep the enriched basis (which depends on EI and GJ only).
    check(
        "transport_wing.yaml",
        BasisKind::Enriched,
        &[M, Me, Im],
        300,
    );
    check(
        "goland_wing.yaml",
        BasisKind::Cantilever,
        &[M, Me, Im, Ei, Gj],
        300,
    );
}
