//! The defects of issue 8, each as it was reported, now giving the right answer or a clear
//! refusal: real modes reported as rigid (a stiff or badly scaled model), massless directions
//! invented for a light wing, sweep roots its own Sturm count does not have, NaN with exit 0,
//! and solve and sweep disagreeing on the rigid count.

use crate::common::*;
use wingmodes::determinant::Method;
use wingmodes::error::Quantity;
use wingmodes::model::BasisKind;
use wingmodes::solver::SolveError;
use wingmodes::{Analysis, Case, Coupling, Model, solve};

fn uniform(l: f64, m: f64, im: f64, ei: f64, gj: f64) -> Model {
    let st = |x| station(x, m, 0.0, im, ei, gj);
    let model = bare_wing("uniform", l, vec![st(0.0), st(1.0)]);
    model.validate().unwrap();
    model
}

fn analysis(case: Case, n: usize, m: usize) -> Analysis {
    Analysis {
        case,
        coupling: Coupling::Coupled,
        bending_modes: n,
        torsion_modes: m,
        basis: BasisKind::Cantilever,
    }
}

#[test]
fn a_soft_torsion_cantilever_has_every_mode_and_no_rigid_one() {
    // EI = 1e6, GJ = 1: the torsion frequencies (2m − 1)/4 Hz lie 1e3–1e6 times below the
    // bending ones; the old eigenvalue threshold called the first of them rigid.
    let model = uniform(1.0, 1.0, 1.0, 1.0e6, 1.0);
    for n in [4, 8, 16, 40] {
        let s = solve(&model, &analysis(Case::Cantilever, n, n)).unwrap();
        assert_eq!(s.rigid_count(), 0, "N = M = {n}");
        assert!(s.modes().iter().all(|m| !m.rigid));
        assert_row(
            &elastic_hz(&s),
            &[0.25, 0.75, 1.25],
            1e-6,
            "0.25 Hz cantilever",
        );
        // Every root on the sweep, none rigid.
        for method in [Method::Tridiagonal, Method::Lu] {
            let sw = s.sweep(2.0 * std::f64::consts::TAU, 100, method).unwrap();
            assert_eq!(sw.rigid, 0);
            assert_eq!(sw.roots.len(), 4, "{method:?}: 0.25, 0.75, 1.25, 1.75 Hz");
            for (r, e) in sw.roots.iter().zip(elastic_rad(&s)) {
                assert_rel(*r, e, 1e-8, "sweep root");
            }
        }
    }
}

#[test]
fn the_stiff_paper_airplane_keeps_its_torsion_modes() {
    // EI × 1e7: the cantilever torsion modes 25, 75, 125 Hz (GJ and Im unchanged) come first,
    // the bending ones 3162 times higher.
    let mut stiff = paper_airplane(45.0);
    for s in &mut stiff.stations {
        s.ei *= 1e7;
    }
    let s = solve(&stiff, &analysis(Case::Cantilever, 12, 12)).unwrap();
    assert_eq!(s.rigid_count(), 0);
    assert_row(
        &elastic_hz(&s),
        &[25.0, 75.0, 125.0],
        1e-5,
        "stiff airplane",
    );
    // On the fuselage too: two rigid modes, then the same torsion modes (the wing is the stiff
    // part; the free-free torsion frequencies of this airplane move a little with the root).
    let free = solve(&stiff, &analysis(Case::Symmetric, 12, 12)).unwrap();
    assert_eq!(free.rigid_count(), 2);
    assert!(free.modes()[2].omega > 0.0 && !free.modes()[2].rigid);
}

#[test]
fn a_light_wing_keeps_every_mode_and_condenses_nothing() {
    // Wing mass × 1e-5 under a full fuselage: every station still has m > 0 and Im > 0, so
    // nothing is massless, and the wing's frequencies scale by √1e5.
    let paper = paper_airplane(45.0);
    let mut light = paper.clone();
    for s in &mut light.stations {
        s.m *= 1e-5;
        s.im *= 1e-5;
    }
    let a = analysis(Case::Symmetric, 12, 12);
    let (s, l) = (solve(&paper, &a).unwrap(), solve(&light, &a).unwrap());
    assert_eq!(l.infinite_roots(), 0);
    assert_eq!(l.modes().len(), l.reduction().len(), "every mode kept");
    assert_eq!(l.rigid_count(), 2);
    // Cantilever: exactly √1e5 times the paper airplane's.
    let a = analysis(Case::Cantilever, 12, 12);
    let (s0, l0) = (solve(&paper, &a).unwrap(), solve(&light, &a).unwrap());
    for (w, w0) in elastic_rad(&l0).iter().zip(elastic_rad(&s0)) {
        assert_rel(*w, w0 * 1e5f64.sqrt(), 1e-9, "light cantilever");
    }
    assert!(s.modes().len() == l.modes().len());
}

#[test]
fn a_sweep_below_every_root_finds_none() {
    // --omega-max 1e-4 on the paper's model: the Sturm count is 0, so is the number of roots.
    let s = run(
        &paper_airplane(45.0),
        Case::Symmetric,
        Coupling::Coupled,
        12,
        12,
    );
    for method in [Method::Tridiagonal, Method::Lu] {
        let sw = s.sweep(1e-4, 800, method).unwrap();
        assert_eq!(
            (sw.roots.len(), sw.expected, sw.rigid),
            (0, 0, 2),
            "{method:?}"
        );
        assert!(sw.notes.is_empty(), "{:?}", sw.notes);
        assert!(sw.det.iter().all(|d| d.log10.is_finite()));
    }
}

#[test]
fn a_massless_wing_on_a_fuselage_has_the_same_rigid_count_in_solve_and_sweep() {
    let mut m = paper_airplane(45.0);
    for s in &mut m.stations {
        s.m = 0.0;
        s.im = 0.0;
    }
    m.validate().unwrap();
    for basis in BasisKind::ALL {
        let a = Analysis {
            basis,
            ..analysis(Case::Symmetric, 12, 12)
        };
        let s = solve(&m, &a).unwrap();
        assert_eq!(
            s.rigid_count(),
            2,
            "{basis}: heave and pitch of the fuselage"
        );
        // The wing carries no mass: every elastic coordinate is massless.
        assert_eq!(s.modes().len(), 2);
        assert_eq!(s.infinite_roots(), s.reduction().len() - 2);
        for method in [Method::Tridiagonal, Method::Lu] {
            let sw = s.sweep(1000.0, 100, method).unwrap();
            assert_eq!((sw.rigid, sw.expected, sw.roots.len()), (2, 0, 0));
        }
    }
    // Clamped, nothing moves any mass: refused.
    let e = solve(&m, &analysis(Case::Cantilever, 4, 4)).unwrap_err();
    assert_eq!(e, SolveError::NoMass);
}

#[test]
fn a_semispan_of_1e_minus_300_is_refused_not_nan() {
    let mut m = paper_airplane(45.0);
    m.semispan = 1e-300;
    m.validate().unwrap();
    for case in Case::ALL {
        let e = solve(&m, &analysis(case, 8, 8)).unwrap_err();
        assert!(
            matches!(
                e,
                SolveError::NotFinite(Quantity::MassMatrix | Quantity::StiffnessMatrix)
            ),
            "{case}: {e}"
        );
        assert!(e.to_string().contains("not finite"), "{e}");
    }
}

#[test]
fn steps_of_1e8_in_stiffness_and_1e10_in_mass_keep_their_modes() {
    // A stepped cantilever (EI 1 inboard, 1e8 outboard) and a 1e10 step in m: the lowest modes
    // against the finite-element reference, and no mode lost to a threshold.
    let mut stepped = uniform(1.0, 1.0, 1.0, 1.0, 1.0);
    let mut outboard = stepped.stations[1];
    outboard.x = 0.5;
    let mut inboard = stepped.stations[0];
    inboard.x = 0.5;
    outboard.ei = 1e8;
    stepped.stations[1].ei = 1e8;
    stepped.stations = vec![stepped.stations[0], inboard, outboard, stepped.stations[1]];
    stepped.validate().unwrap();
    let mut heavy = uniform(1.0, 1.0, 1.0, 1.0, 1.0);
    let (mut a, mut b) = (heavy.stations[0], heavy.stations[1]);
    a.x = 0.5;
    b.x = 0.5;
    b.m = 1e10;
    b.im = 1e10;
    let mut tip = heavy.stations[1];
    tip.m = 1e10;
    tip.im = 1e10;
    heavy.stations = vec![heavy.stations[0], a, b, tip];
    heavy.validate().unwrap();
    for (name, model) in [("EI step 1e8", stepped), ("m step 1e10", heavy)] {
        let r =
            wingmodes::reference::solve(&model, Case::Cantilever, Coupling::Coupled, 4).unwrap();
        let s = run(&model, Case::Cantilever, Coupling::Coupled, 16, 16);
        assert_eq!(s.rigid_count(), 0, "{name}");
        // Every mode is kept but those beyond double precision next to the first, which are
        // left out and said to be.
        let trimmed = s
            .warnings()
            .iter()
            .map(|w| match w {
                wingmodes::solver::Warning::Trimmed { modes } => *modes,
                _ => 0,
            })
            .sum::<usize>();
        assert!(trimmed <= 4, "{name}: {trimmed} trimmed");
        assert_eq!(
            s.modes().len() + trimmed,
            s.reduction().len(),
            "{name}: every mode kept or said to be left out"
        );
        for (k, (w, f)) in elastic_rad(&s).iter().zip(&r.omega).enumerate() {
            // Ritz is an upper bound, and close (the enriched basis has the step).
            assert!(*w >= f * (1.0 - 1e-9), "{name} mode {}: {w} < {f}", k + 1);
            assert_rel(*w, *f, 2e-3, &format!("{name} mode {}", k + 1));
        }
    }
}
