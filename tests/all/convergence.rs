//! Ritz frequencies are upper bounds that decrease monotonically as functions are added
//! (nested bases: Cauchy interlacing), for every mode of every case.

use crate::common::*;
use wingmodes::{Case, Coupling, Solution};

/// How far rounding may move mode `k`'s frequency, relative: the flexibility form's
/// eigenvalues `μ = 1/ω²` carry errors of about `ε κ μ_max` (κ the condition number of the
/// scaled elastic stiffness), so `ω_k` moves by about `½ ε κ (ω_k/ω_1)²`; a factor 8 covers the
/// rounding of assembly and of the eigensolver, and 1e-10 the quadrature, whose panels change
/// with the number of terms. The enriched basis is nearly dependent (κ up to about 1e7 on the
/// shipped models), so its highest modes need the most room; its lowest need 1e-10.
pub fn rounding(s: &Solution, k: usize) -> f64 {
    let el: Vec<f64> = s.elastic().map(|m| m.omega).collect();
    let (Some(&w1), Some(&wk)) = (el.first(), s.modes().get(k).map(|m| &m.omega)) else {
        return 1e-10;
    };
    let kappa = s.pencil().stiffness_condition();
    1e-10 + 4.0 * f64::EPSILON * kappa * (wk / w1).powi(2)
}

#[track_caller]
fn monotone(model: &wingmodes::Model, case: Case, coupling: Coupling, max: usize) {
    let mut prev: Option<Solution> = None;
    for n in 1..=max {
        for (nb, nt) in [(n, n.saturating_sub(1).max(1)), (n, n)] {
            let s = run(model, case, coupling, nb, nt);
            if let Some(p) = &prev {
                for (k, (a, b)) in s.modes().iter().zip(p.modes()).enumerate() {
                    let (a, b) = (a.omega, b.omega);
                    let tol = rounding(&s, k).max(rounding(p, k));
                    assert!(
                        a <= b * (1.0 + tol) + 1e-9,
                        "{case} {coupling} N={nb} M={nt}: mode {} rose from {b} to {a} (tolerance {tol:.1e})",
                        k + 1
                    );
                }
            }
            prev = Some(s);
        }
    }
}

#[test]
fn paper_airplane_converges_from_above() {
    for case in [Case::Symmetric, Case::Antisymmetric, Case::Cantilever] {
        monotone(&paper_airplane(45.0), case, Coupling::Coupled, 14);
    }
}

#[test]
fn transport_wing_converges_from_above() {
    for case in [Case::Symmetric, Case::Antisymmetric, Case::Cantilever] {
        monotone(&model("transport_wing.yaml"), case, Coupling::Coupled, 12);
    }
}

#[test]
fn uncoupled_variants_converge_from_above() {
    let beam = model("free_free_beam.yaml");
    monotone(&beam, Case::Symmetric, Coupling::Bending, 12);
    monotone(&beam, Case::Antisymmetric, Coupling::Bending, 12);
    monotone(
        &model("transport_wing.yaml"),
        Case::Cantilever,
        Coupling::Torsion,
        12,
    );
}

#[test]
fn a_study_can_hold_one_count_and_step_the_other() {
    use wingmodes::convergence::{Vary, study_varying};
    let m = paper_airplane(45.0);
    let base = wingmodes::Analysis {
        case: Case::Antisymmetric,
        coupling: Coupling::Coupled,
        bending_modes: 5,
        torsion_modes: 2,
        basis: wingmodes::model::BasisKind::Cantilever,
    };
    let terms = [1, 3, 6];
    for (vary, n_of, m_of) in [
        (
            Vary::Torsion,
            (|_| 5) as fn(usize) -> usize,
            (|t| t) as fn(usize) -> usize,
        ),
        (Vary::Bending, |t| t, |_| 2),
        (Vary::Both, |t| t, |t| t),
    ] {
        let rows = study_varying(&m, &base, vary, &terms, 3).unwrap();
        for (r, &t) in rows.iter().zip(&terms) {
            let want = elastic_rad(&run(&m, base.case, base.coupling, n_of(t), m_of(t)));
            assert_eq!(r.terms, t);
            assert_row(
                &r.omega,
                &want[..r.omega.len()],
                1e-12,
                &format!("{vary:?} {t}"),
            );
        }
    }
}
