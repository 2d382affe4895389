//! Lumped-mass stick models: all inertia in point masses, zero distributed mass. `M_r` is
//! singular once more functions are kept than there are mass degrees of freedom; the solver
//! condenses the massless directions and returns the finite roots, which converge from above
//! to the closed-form flexibility solution of a massless uniform cantilever carrying the masses.

use nalgebra::{DMatrix, SymmetricEigen};
use wingmodes::model::{PointMass, Station};
use wingmodes::{Analysis, Case, Coupling, Model, solve};

const XS: [f64; 3] = [0.3, 0.7, 1.0];
const MASS: [f64; 3] = [2.0, 1.5, 1.0];
const IM: [f64; 3] = [0.2, 0.1, 0.05];

fn stick() -> Model {
    let st = |x| Station {
        x,
        m: 0.0,
        me: 0.0,
        im: 0.0,
        ei: 3.0,
        gj: 2.0,
        chord: None,
        ea: None,
    };
    let m = Model {
        name: "stick".into(),
        units: String::new(),
        semispan: 1.0,
        sweep_deg: 0.0,
        stations: vec![st(0.0), st(1.0)],
        fuselage: Default::default(),
        point_masses: (0..3)
            .map(|i| PointMass {
                name: format!("m{i}"),
                x: XS[i],
                mass: MASS[i],
                me: 0.0,
                im: IM[i],
            })
            .collect(),
        suspension: Default::default(),
        analysis: Default::default(),
        aero: None,
    };
    m.validate().unwrap();
    m
}

/// ω of a massless cantilever with lumped masses: eigenvalues μ = 1/ω² of F·M, with bending
/// flexibility `F_ij = x_i²(3x_j − x_i)/(6EI)` (x_i ≤ x_j) and torsion `F_ij = min(x_i, x_j)/GJ`.
fn flexibility_frequencies(bending: bool) -> Vec<f64> {
    let f = DMatrix::from_fn(3, 3, |i, j| {
        let (a, b) = if XS[i] <= XS[j] {
            (XS[i], XS[j])
        } else {
            (XS[j], XS[i])
        };
        if bending {
            a * a * (3.0 * b - a) / 18.0
        } else {
            a / 2.0
        }
    });
    let m = if bending { MASS } else { IM };
    // Symmetric form M^½ F M^½.
    let s = DMatrix::from_fn(3, 3, |i, j| m[i].sqrt() * f[(i, j)] * m[j].sqrt());
    let mut w: Vec<f64> = SymmetricEigen::new(s)
        .eigenvalues
        .iter()
        .map(|mu| 1.0 / mu.sqrt())
        .collect();
    w.sort_by(f64::total_cmp);
    w
}

#[test]
fn singular_mass_matrix_is_condensed_and_converges_to_the_flexibility_solution() {
    let model = stick();
    let want_b = flexibility_frequencies(true);
    let want_t = flexibility_frequencies(false);
    let mut prev: Option<Vec<f64>> = None;
    for n in [4, 8, 16, 24] {
        let a = Analysis {
            case: Case::Cantilever,
            coupling: Coupling::Coupled,
            bending_modes: n,
            torsion_modes: n,
            basis: wingmodes::model::BasisKind::Cantilever,
        };
        let s = solve(&model, &a).unwrap();
        // 3 masses × (deflection, twist) = 6 mass degrees of freedom.
        assert_eq!(s.modes().len(), 6, "N = M = {n}");
        assert_eq!(s.infinite_roots(), 2 * n - 6);
        let mut b: Vec<f64> = s
            .modes()
            .iter()
            .filter(|m| m.content() == "bending")
            .map(|m| m.omega)
            .collect();
        let mut t: Vec<f64> = s
            .modes()
            .iter()
            .filter(|m| m.content() == "torsion")
            .map(|m| m.omega)
            .collect();
        b.sort_by(f64::total_cmp);
        t.sort_by(f64::total_cmp);
        for (got, want) in b.iter().zip(&want_b).chain(t.iter().zip(&want_t)) {
            assert!(
                *got >= want * (1.0 - 1e-9),
                "Ritz is an upper bound: {got} < {want}"
            );
        }
        if n == 24 {
            // Deflection under point loads is piecewise cubic: the cantilever functions follow it
            // closely. Twist is piecewise linear with a kink at every mass, which smooth sines
            // follow only as O(1/M): 1.3 % high at M = 24 for the second torsion mode.
            for (got, want) in b.iter().zip(&want_b) {
                assert!(
                    (got - want).abs() < 1e-4 * want,
                    "bending, N = 24: {got} vs {want}"
                );
            }
            for (got, want) in t.iter().zip(&want_t) {
                assert!(
                    (got - want).abs() < 3e-2 * want,
                    "torsion, M = 24: {got} vs {want}"
                );
            }
        }
        let all: Vec<f64> = s.modes().iter().map(|m| m.omega).collect();
        if let Some(p) = &prev {
            for (a, b) in all.iter().zip(p) {
                assert!(*a <= b * (1.0 + 1e-9), "monotone: {a} > {b}");
            }
        }
        prev = Some(all);
        // The determinant of the condensed pencil has its zeros at the same roots.
        let sw = s
            .sweep(
                1.1 * s.modes().last().unwrap().omega,
                300,
                Default::default(),
            )
            .unwrap();
        assert_eq!(sw.roots.len(), 6);
    }
}

#[test]
fn a_rigid_motion_without_mass_is_refused_by_name() {
    // Symmetric, no fuselage, point masses without polar inertia on an unswept massless wing:
    // heave has mass, but the rigid pitch (the root twist b0) moves no inertia at all. The
    // massless twist functions alone would be condensed; a massless rigid motion has no
    // frequency and is refused, naming it.
    let mut model = stick();
    for p in &mut model.point_masses {
        p.im = 0.0;
    }
    let a = Analysis {
        case: Case::Symmetric,
        coupling: Coupling::Coupled,
        bending_modes: 4,
        torsion_modes: 2,
        basis: wingmodes::model::BasisKind::Cantilever,
    };
    let e = solve(&model, &a).unwrap_err();
    assert_eq!(
        e,
        wingmodes::SolveError::MasslessRigidMotion {
            motion: wingmodes::error::RigidMotion::Pitch
        }
    );
    assert!(
        e.to_string()
            .starts_with("pitch is a rigid-body motion without mass"),
        "{e}"
    );
    // Both bases, and the cantilever case (no rigid motion) solves: the twist functions are
    // all massless and condensed, the three bending modes remain.
    for basis in wingmodes::model::BasisKind::ALL {
        let s = solve(
            &model,
            &Analysis {
                case: Case::Cantilever,
                basis,
                ..a
            },
        )
        .unwrap();
        assert_eq!(s.modes().len(), 3, "{basis}");
        assert!(s.modes().iter().all(|m| m.content() == "bending"));
    }
}

#[test]
fn the_enriched_basis_gives_the_flexibility_solution_exactly() {
    // All the mass is in the three lumps: the static responses at them span the exact modes.
    let model = stick();
    let (want_b, want_t) = (
        flexibility_frequencies(true),
        flexibility_frequencies(false),
    );
    for n in [1, 4, 12] {
        let a = Analysis {
            case: Case::Cantilever,
            coupling: Coupling::Coupled,
            bending_modes: n,
            torsion_modes: n,
            basis: wingmodes::model::BasisKind::Enriched,
        };
        let s = solve(&model, &a).unwrap();
        assert_eq!(s.modes().len(), 6, "N = M = {n}");
        let mut b: Vec<f64> = s
            .modes()
            .iter()
            .filter(|m| m.content() == "bending")
            .map(|m| m.omega)
            .collect();
        let mut t: Vec<f64> = s
            .modes()
            .iter()
            .filter(|m| m.content() == "torsion")
            .map(|m| m.omega)
            .collect();
        b.sort_by(f64::total_cmp);
        t.sort_by(f64::total_cmp);
        for (got, want) in b.iter().zip(&want_b).chain(t.iter().zip(&want_t)) {
            assert!(
                (got - want).abs() <= 1e-10 * want,
                "N = M = {n}: {got} vs {want}"
            );
        }
    }
}
