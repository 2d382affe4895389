//! Defects an independent hostile test found after issues 8 and 9, each as it was reported:
//! a 1e17 stiffness contrast that sent the finite-element reference into an endless loop
//! (memory until the process was killed), an "exact" reference that was wrong by 1e4 for a
//! section whose mass lies on one line, and a reference that spent a minute on a model with
//! thousands of stations before failing.

use crate::common::*;
use wingmodes::exact::NoExact;
use wingmodes::exact::UniformWing;
use wingmodes::model::{BasisKind, Station};
use wingmodes::reference::FemError;
use wingmodes::{Analysis, Case, Coupling, Model, estimate, reference, solve};

fn wing(stations: Vec<Station>) -> Model {
    let model = bare_wing("hostile", 1.0, stations);
    model.validate().unwrap();
    model
}

fn cantilever(n: usize) -> Analysis {
    Analysis {
        case: Case::Cantilever,
        coupling: Coupling::Coupled,
        bending_modes: n,
        torsion_modes: n,
        basis: BasisKind::Cantilever,
    }
}

#[test]
fn interpolation_keeps_the_soft_end_of_a_huge_contrast() {
    // The difference form a + (b − a)·t gave exactly 0 at t = 1 for a = 1, b = 1e-17.
    let a = station(0.0, 1.0, 0.0, 1.0, 1.0, 1.0);
    let b = station(1.0, 1.0, 0.0, 1.0, 1.0, 1e-17);
    assert_eq!(a.lerp(&b, 1.0).gj, 1e-17);
    assert_eq!(a.lerp(&b, 0.0).gj, 1.0);
    for k in 0..=1000 {
        let t = k as f64 / 1000.0;
        assert!(a.lerp(&b, t).gj > 0.0, "t = {t}");
    }
}

#[test]
fn a_1e17_stiffness_contrast_gets_its_reference_and_estimates() {
    // GJ from 1e17 at the root to 1 at the tip, EI = m = 1, me = 0: bending is a uniform
    // cantilever, ω₁ = 1.8751040687² rad/s (closed form), untouched by the twist.
    let model = wing(vec![
        station(0.0, 1.0, 0.0, 1.0, 1.0, 1e17),
        station(1.0, 1.0, 0.0, 1.0, 1.0, 1.0),
    ]);
    let r = reference::solve(&model, Case::Cantilever, Coupling::Coupled, 4).unwrap();
    let beta: f64 = 1.875_104_068_711_961;
    assert_rel(r.omega[0], beta * beta, 1e-9, "first bending frequency");
    let s = solve(&model, &cantilever(8)).unwrap();
    let e = estimate::estimate(&model, &s).unwrap();
    for i in 0..4 {
        let err = e.error(i).unwrap();
        assert!(err.is_finite() && err < 1e-8, "mode {}: {err}", i + 1);
    }
}

#[test]
fn a_section_with_its_mass_on_one_line_has_no_exact_solution_but_a_reference() {
    // m·Im = me² (m 1, me 0.1, Im 0.01): the cubic of the exact solution has the root μ = 0,
    // which its sines and exponentials cannot represent; it gave 0.00068 Hz for 0.547 Hz.
    let model = wing(vec![
        station(0.0, 1.0, 0.1, 0.01, 1.0, 1.0),
        station(1.0, 1.0, 0.1, 0.01, 1.0, 1.0),
    ]);
    let u = UniformWing::from_model(&model).unwrap();
    assert!(matches!(
        u.supports(Case::Cantilever, Coupling::Coupled),
        Err(NoExact::SingularSectionMass)
    ));
    // Uncoupled analyses do not see the product and keep their exact solutions.
    assert!(u.supports(Case::Cantilever, Coupling::Bending).is_ok());
    // Ritz and the finite-element reference, two independent methods, agree.
    // (At N = M = 8 the first mode is within 5e-9, the next two 2e-6 and 2e-5, from above.)
    let s = solve(&model, &cantilever(8)).unwrap();
    let r = reference::solve(&model, Case::Cantilever, Coupling::Coupled, 3).unwrap();
    for (i, (w, tol)) in r.omega.iter().zip([1e-8, 1e-5, 1e-4]).enumerate() {
        let ritz = elastic_rad(&s)[i];
        assert_rel(ritz, *w, tol, "mode against the reference");
        assert!(ritz >= *w * (1.0 - 1e-12), "Ritz is an upper bound");
    }
    // Just off the singular line the exact solution applies again.
    let off = wing(vec![
        station(0.0, 1.0, 0.1, 0.0101, 1.0, 1.0),
        station(1.0, 1.0, 0.1, 0.0101, 1.0, 1.0),
    ]);
    assert!(
        UniformWing::from_model(&off)
            .unwrap()
            .supports(Case::Cantilever, Coupling::Coupled)
            .is_ok()
    );
}

#[test]
fn too_many_stations_for_the_reference_is_a_refusal_at_once() {
    let n = reference::MAX_STATIONS + 1;
    let stations = (0..n)
        .map(|i| {
            let x = i as f64 / (n - 1) as f64;
            station(x, 1.0 - 0.5 * x, 0.0, 1.0, 1.0 - 0.5 * x, 1.0 - 0.5 * x)
        })
        .collect();
    let model = wing(stations);
    match reference::solve(&model, Case::Cantilever, Coupling::Coupled, 4) {
        Err(FemError::TooManyStations { stations, max }) => {
            assert_eq!((stations, max), (n, reference::MAX_STATIONS));
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
    // The solution itself is unaffected.
    let s = solve(&model, &cantilever(8)).unwrap();
    assert!(elastic_hz(&s).iter().all(|f| f.is_finite() && *f > 0.0));
}

#[test]
fn a_subnormal_value_is_refused_by_validation() {
    // GJ = 1e-320 at one station: the enriched quadrature's grading ratio underflowed to 0
    // and its loop never ended (an abort at 4 GB, the workbench's terminal left raw). Now the
    // model is refused with the field named; zero and normal values stay valid.
    let mut model = wing(vec![
        station(0.0, 1.0, 0.0, 1.0, 1.0, 1.0),
        station(1.0, 1.0, 0.0, 1.0, 1.0, 1.0),
    ]);
    model.stations[0].gj = 1e-320;
    let e = model.validate().unwrap_err();
    assert_eq!(e.path.to_string(), "stations[0].GJ");
    assert!(e.to_string().contains("at least 2.2e-308"), "{e}");
    model.stations[0].gj = 1e-300;
    assert!(model.validate().is_ok());
    model.stations[0].me = 0.0;
    assert!(model.validate().is_ok());
}
