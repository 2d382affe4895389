//! The finite-element reference against closed forms, published values and the exact
//! boundary determinant; its rigid-body counts, scaling laws and order of convergence; and the
//! Ritz solver against it on the transport wing.

#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;

use crate::common::*;
use nalgebra::{Cholesky, DMatrix, SymmetricEigen};
use wingmodes::exact::UniformWing;
use wingmodes::model::{PointMass, Station, Suspension};
use wingmodes::reference::fem::Order;
use wingmodes::reference::{self, FemError, MeshSpec, Options, Reference};
use wingmodes::{Case, Coupling, Model};

fn fe(m: &Model, case: Case, coupling: Coupling, modes: usize) -> Reference {
    reference::solve(m, case, coupling, modes).unwrap_or_else(|e| panic!("{case} {coupling}: {e}"))
}

/// Every frequency within `tol` of `want`, and within its own uncertainty of it.
#[track_caller]
fn assert_fe(r: &Reference, want: &[f64], tol: f64, what: &str) {
    assert!(
        r.omega.len() >= want.len(),
        "{what}: {} modes",
        r.omega.len()
    );
    assert_eq!(
        r.finest().unpolished,
        0,
        "{what}: a Rayleigh quotient failed its check"
    );
    for (i, w) in want.iter().enumerate() {
        let err = ((r.omega[i] - w) / w).abs();
        assert!(
            err <= tol,
            "{what}, mode {}: {} vs {w} (relative error {err:.2e} > {tol:.0e})",
            i + 1,
            r.omega[i]
        );
        assert!(
            err <= r.uncertainty[i] + 1e-14,
            "{what}, mode {}: error {err:.2e} beyond the stated uncertainty {:.2e}",
            i + 1,
            r.uncertainty[i]
        );
    }
}

/// A root of `f` near `x` by Newton's method with a numerical derivative.
fn newton(f: impl Fn(f64) -> f64, mut x: f64) -> f64 {
    for _ in 0..100 {
        let h = 1e-7 * x.abs().max(1.0);
        let step = f(x) * 2.0 * h / (f(x + h) - f(x - h));
        x -= step;
        if step.abs() < 1e-15 * x.abs() {
            break;
        }
    }
    x
}

/// β_n of a cantilever: cos β cosh β = −1.
fn cantilever_beta(n: usize) -> f64 {
    newton(|b| b.cos() + 1.0 / b.cosh(), (2 * n - 1) as f64 * PI / 2.0)
}

/// λ_k of a free-free beam: cos λ cosh λ = 1.
fn free_free_lambda(k: usize) -> f64 {
    newton(|b| b.cos() - 1.0 / b.cosh(), (2 * k + 1) as f64 * PI / 2.0)
}

fn uniform(l: f64, m: f64, me: f64, im: f64, ei: f64, gj: f64) -> Model {
    let st = |x| station(x, m, me, im, ei, gj);
    let model = bare_wing("uniform", l, vec![st(0.0), st(1.0)]);
    if m > 0.0 {
        model.validate().unwrap();
    }
    model
}

#[test]
fn closed_form_roots_are_the_published_ones() {
    for (n, b) in [1.875104, 4.694091, 7.854757, 10.995541].iter().enumerate() {
        assert_rel(cantilever_beta(n + 1), *b, 1e-6, "cantilever β");
    }
    for (k, l) in [4.730041, 7.853205, 10.995608, 14.137165, 17.278760]
        .iter()
        .enumerate()
    {
        assert_rel(free_free_lambda(k + 1), *l, 1e-6, "free-free λ");
    }
}

#[test]
fn uniform_cantilever_bending_and_torsion() {
    let (l, m, im, ei, gj) = (2.5, 3.0, 0.7, 40.0, 9.0);
    let w = uniform(l, m, 0.0, im, ei, gj);
    let r = fe(&w, Case::Cantilever, Coupling::Bending, 5);
    assert_eq!(r.rigid, 0);
    let want: Vec<f64> = (1..=4)
        .map(|n| cantilever_beta(n).powi(2) * (ei / (m * l.powi(4))).sqrt())
        .collect();
    assert_fe(&r, &want, 1e-10, "cantilever bending");
    let r = fe(&w, Case::Cantilever, Coupling::Torsion, 5);
    assert_eq!(r.rigid, 0);
    let want: Vec<f64> = (1..=5)
        .map(|n| (2 * n - 1) as f64 * PI / 2.0 * (gj / (im * l * l)).sqrt())
        .collect();
    assert_fe(&r, &want, 1e-10, "cantilever torsion");
}

#[test]
fn free_free_beam_of_length_2l() {
    let beam = model("free_free_beam.yaml");
    let w = |k: usize| (free_free_lambda(k) / 2.0).powi(2);
    let sym = fe(&beam, Case::Symmetric, Coupling::Bending, 3);
    assert_eq!(sym.rigid, 1, "heave");
    assert_fe(&sym, &[w(1), w(3), w(5)], 1e-10, "free-free symmetric");
    let anti = fe(&beam, Case::Antisymmetric, Coupling::Bending, 2);
    assert_eq!(anti.rigid, 1, "roll");
    assert_fe(&anti, &[w(2), w(4)], 1e-10, "free-free antisymmetric");
}

#[test]
fn paper_airplane_published_frequencies() {
    let hz = |r: &Reference| r.hz();
    let table = [
        (
            45.0,
            Case::Symmetric,
            vec![8.64871, 25.0489, 51.1264, 75.0164],
        ),
        (45.0, Case::Antisymmetric, vec![14.6464, 26.8259, 51.7121]),
        (
            45.0,
            Case::Cantilever,
            vec![7.91382, 25.0000, 49.5950, 75.0000, 125.000],
        ),
        (0.0, Case::Symmetric, vec![8.72443, 25.0964, 51.3304]),
        (0.0, Case::Antisymmetric, vec![19.8212, 25.0000, 53.9794]),
    ];
    for (sweep, case, want) in table {
        let a = paper_airplane(sweep);
        let r = fe(&a, case, Coupling::Coupled, want.len());
        assert_row(&hz(&r), &want, 6e-6, &format!("sweep {sweep} {case}"));
    }
}

/// The first five elastic frequencies against the exact boundary determinant, to 1e-7.
#[track_caller]
fn against_exact(m: &Model, case: Case, coupling: Coupling, what: &str) -> f64 {
    let r = fe(m, case, coupling, 5);
    let top = 1.02 * r.omega[4];
    let exact = UniformWing::from_model(m)
        .unwrap()
        .frequencies(case, coupling, top, 6000)
        .unwrap();
    assert!(exact.len() >= 5, "{what}: {} exact roots", exact.len());
    assert_fe(&r, &exact[..5], 1e-7, what);
    r.omega
        .iter()
        .zip(&exact)
        .map(|(a, b)| ((a - b) / b).abs())
        .fold(0.0, f64::max)
}

#[test]
fn uniform_wings_match_the_exact_determinant_in_every_case() {
    let mut coupled = paper_airplane(45.0);
    for s in &mut coupled.stations {
        s.me = 0.25;
    }
    let mut worst = 0.0f64;
    for (name, m) in [
        ("airplane 45", paper_airplane(45.0)),
        ("airplane 0", paper_airplane(0.0)),
        ("airplane 30, me = 0.25", {
            let mut c = coupled.clone();
            c.sweep_deg = 30.0;
            c
        }),
        ("airplane 45, me = 0.25", coupled.clone()),
        ("free-free beam", model("free_free_beam.yaml")),
    ] {
        let swept = m.sweep_deg != 0.0;
        for case in Case::ALL {
            for coupling in [Coupling::Coupled, Coupling::Bending, Coupling::Torsion] {
                if swept && case == Case::Symmetric && coupling == Coupling::Torsion {
                    continue;
                }
                let what = format!("{name}: {case} {coupling}");
                let d = against_exact(&m, case, coupling, &what);
                println!("{what}: {d:.1e}");
                worst = worst.max(d);
            }
        }
    }
    println!("worst relative difference from the exact determinant: {worst:.2e}");
}

#[test]
fn issue_repros_have_every_mode() {
    // Stiff bending, soft twist: the torsion modes 0.25, 0.75, 1.25 Hz, and no rigid mode.
    let c = uniform(1.0, 1.0, 0.0, 1.0, 1.0e6, 1.0);
    let r = fe(&c, Case::Cantilever, Coupling::Coupled, 3);
    assert_eq!(r.rigid, 0);
    assert_row(&r.hz(), &[0.25, 0.75, 1.25], 1e-10, "0.25 Hz cantilever");
    // The paper airplane with EI × 1e7: the torsion modes stay where they were.
    let mut stiff = paper_airplane(45.0);
    for s in &mut stiff.stations {
        s.ei *= 1e7;
    }
    let r = fe(&stiff, Case::Cantilever, Coupling::Coupled, 3);
    assert_row(&r.hz(), &[25.0, 75.0, 125.0], 1e-9, "stiff airplane");
    // Wing mass × 1e-5 on the fuselage: every mode is kept.
    let mut light = paper_airplane(45.0);
    for s in &mut light.stations {
        s.m *= 1e-5;
        s.im *= 1e-5;
    }
    let r = fe(&light, Case::Symmetric, Coupling::Coupled, 8);
    assert_eq!((r.rigid, r.omega.len()), (2, 8));
    assert!(r.omega.windows(2).all(|w| w[0] <= w[1]));
}

/// A massless uniform cantilever carrying point masses: the frequencies from the flexibility
/// matrix, `K = F⁻¹` over the deflections and twists at the masses.
fn stick(ei: f64, gj: f64, l: f64, masses: &[(f64, f64, f64, f64)]) -> (Model, Vec<f64>) {
    let mut model = uniform(l, 0.0, 0.0, 0.0, ei, gj);
    model.point_masses = masses
        .iter()
        .map(|&(x, mass, me, im)| PointMass {
            name: String::new(),
            x,
            mass,
            me,
            im,
        })
        .collect();
    model.validate().unwrap();
    let n = masses.len();
    let mut f = DMatrix::zeros(2 * n, 2 * n);
    let mut mm = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        for j in 0..n {
            let (a, b) = (masses[i].0 * l, masses[j].0 * l);
            let (a, b) = (a.min(b), a.max(b));
            f[(i, j)] = a * a * (3.0 * b - a) / (6.0 * ei);
            f[(n + i, n + j)] = a / gj;
        }
        let (_, mass, me, im) = masses[i];
        mm[(i, i)] = mass;
        mm[(i, n + i)] = me;
        mm[(n + i, i)] = me;
        mm[(n + i, n + i)] = im;
    }
    // F M v = v/ω²; with M = C Cᵀ, the symmetric Cᵀ F C has the same eigenvalues.
    let c = Cholesky::new(mm).unwrap().l();
    let s = c.transpose() * f * &c;
    let mut w: Vec<f64> = SymmetricEigen::new(s)
        .eigenvalues
        .iter()
        .map(|mu| 1.0 / mu.sqrt())
        .collect();
    w.sort_by(f64::total_cmp);
    (model, w)
}

#[test]
fn lumped_stick_models_match_their_flexibility_solutions() {
    // One tip mass with tip inertia: ω² = 3EI/(m L³) and GJ/(J L).
    let (ei, gj, l, mc, jc) = (3.0e4, 2.0e4, 2.0, 5.0, 0.8);
    let (model, _) = stick(ei, gj, l, &[(1.0, mc, 0.0, jc)]);
    let r = fe(&model, Case::Cantilever, Coupling::Coupled, 10);
    assert_eq!(r.omega.len(), 2, "a tip mass has two finite modes");
    let mut want = vec![(3.0 * ei / (mc * l.powi(3))).sqrt(), (gj / (jc * l)).sqrt()];
    want.sort_by(f64::total_cmp);
    assert_fe(&r, &want, 1e-10, "tip mass");
    // Three masses with mass coupling, part way along the span.
    let masses = [
        (0.3, 2.0, 0.4, 0.5),
        (0.62, 1.5, -0.3, 0.2),
        (1.0, 1.0, 0.1, 0.05),
    ];
    let (model, want) = stick(3.0, 2.0, 1.0, &masses);
    let r = fe(&model, Case::Cantilever, Coupling::Coupled, 10);
    assert_eq!(r.omega.len(), 6);
    assert_fe(&r, &want, 1e-10, "three coupled masses");
}

#[test]
fn rigid_mode_counts_follow_the_root_conditions() {
    use Case::*;
    use Coupling::*;
    let swept = paper_airplane(45.0);
    let straight = paper_airplane(0.0);
    let table = [
        (&swept, Symmetric, Coupled, 2),
        (&swept, Antisymmetric, Coupled, 1),
        (&swept, Cantilever, Coupled, 0),
        (&swept, Symmetric, Bending, 1),
        (&swept, Antisymmetric, Bending, 0),
        (&swept, Cantilever, Bending, 0),
        (&swept, Antisymmetric, Torsion, 0),
        (&swept, Cantilever, Torsion, 0),
        (&straight, Symmetric, Coupled, 2),
        (&straight, Antisymmetric, Coupled, 1),
        (&straight, Symmetric, Bending, 1),
        (&straight, Antisymmetric, Bending, 1),
        (&straight, Symmetric, Torsion, 1),
        (&straight, Antisymmetric, Torsion, 0),
    ];
    for (m, case, coupling, rigid) in table {
        let r = fe(m, case, coupling, 2);
        assert_eq!(r.rigid, rigid, "sweep {} {case} {coupling}", m.sweep_deg);
        assert!(!r.spring_used);
    }
    assert_eq!(
        reference::solve(&swept, Symmetric, Torsion, 2).unwrap_err(),
        FemError::SweptSymmetricTorsion
    );
    // A suspension spring holds one rigid motion, in the symmetric case only.
    for (base, coupling, rigid) in [
        (&swept, Coupled, 1),
        (&swept, Bending, 0),
        (&straight, Torsion, 0),
    ] {
        let mut m = base.clone();
        m.suspension = Suspension {
            stiffness: 1.0e4,
            e: 30.0,
        };
        let r = fe(&m, Symmetric, coupling, 2);
        assert_eq!(r.rigid, rigid, "spring, {coupling}");
        assert!(r.spring_used);
        let r = fe(&m, Antisymmetric, coupling, 2);
        assert!(!r.spring_used, "no spring in the antisymmetric case");
    }
    // A spring on the elastic axis does not see the root twist.
    let mut m = straight.clone();
    m.suspension = Suspension {
        stiffness: 1.0e4,
        e: 0.0,
    };
    assert_eq!(fe(&m, Symmetric, Torsion, 2).rigid, 1);
}

#[test]
fn a_rigid_motion_without_mass_is_refused() {
    // No twist inertia anywhere and no fuselage: the unswept airplane's pitch is massless.
    let mut m = paper_airplane(0.0);
    m.fuselage = Default::default();
    for s in &mut m.stations {
        s.im = 0.0;
    }
    m.validate().unwrap();
    assert!(matches!(
        reference::solve(&m, Case::Symmetric, Coupling::Coupled, 3),
        Err(FemError::MasslessRigidMotion { .. })
    ));
    assert!(matches!(
        reference::solve(&m, Case::Symmetric, Coupling::Torsion, 3),
        Err(FemError::MasslessRigidMotion { .. })
    ));
    // Clamped, the same wing is fine (its bending modes are all it has).
    let r = fe(&m, Case::Cantilever, Coupling::Coupled, 3);
    assert_eq!(r.omega.len(), 3);
}

#[test]
fn stiffness_scaling_scales_every_frequency() {
    let mut wing = model("transport_wing.yaml");
    wing.suspension = Suspension {
        stiffness: 2.0e5,
        e: 40.0,
    };
    for case in Case::ALL {
        let base = fe(&wing, case, Coupling::Coupled, 6);
        for s in [1e-12, 1e-6, 1e6, 1e12] {
            let mut m = wing.clone();
            for st in &mut m.stations {
                st.ei *= s;
                st.gj *= s;
            }
            m.suspension.stiffness *= s;
            let r = fe(&m, case, Coupling::Coupled, 6);
            assert_eq!(r.rigid, base.rigid, "{case}, s = {s}");
            let want: Vec<f64> = base.omega.iter().map(|w| w * s.sqrt()).collect();
            assert_row(&r.omega, &want, 1e-10, &format!("{case}, stiffness × {s}"));
        }
        // And mass scaling divides them by √s.
        let mut m = wing.clone();
        let s = 1e-8;
        for st in &mut m.stations {
            st.m *= s;
            st.me *= s;
            st.im *= s;
        }
        for p in &mut m.point_masses {
            p.mass *= s;
            p.me *= s;
            p.im *= s;
        }
        m.fuselage.mass *= s;
        m.fuselage.pitch_inertia *= s;
        m.fuselage.roll_inertia *= s;
        let r = fe(&m, case, Coupling::Coupled, 6);
        let want: Vec<f64> = base.omega.iter().map(|w| w / s.sqrt()).collect();
        assert_row(&r.omega, &want, 1e-10, &format!("{case}, mass × {s}"));
    }
}

#[test]
fn single_meshes_converge_at_the_order_of_the_elements() {
    let a = paper_airplane(45.0);
    let exact = UniformWing::from_model(&a)
        .unwrap()
        .frequencies(Case::Symmetric, Coupling::Coupled, 2.0 * PI * 80.0, 4000)
        .unwrap();
    for (order, elements) in [(Order::H4, 4), (Order::H6, 2), (Order::H8, 2)] {
        let p = order.exponent();
        let err: Vec<Vec<f64>> = (0..3)
            .map(|level| {
                let s = reference::solve_mesh(
                    &a,
                    Case::Symmetric,
                    Coupling::Coupled,
                    4,
                    MeshSpec {
                        elements,
                        level,
                        order,
                    },
                )
                .unwrap();
                // A finite-element frequency is an upper bound.
                s.omega
                    .iter()
                    .zip(&exact)
                    .map(|(w, e)| {
                        assert!(*w >= e * (1.0 - 1e-13), "{order:?}: below exact");
                        (w - e) / e
                    })
                    .collect()
            })
            .collect();
        for mode in 0..4 {
            let ratio = err[1][mode] / err[2][mode];
            let observed = ratio.log2();
            println!("{order:?} mode {}: observed order {observed:.2}", mode + 1);
            assert!(
                (observed - p as f64).abs() < 0.6,
                "{order:?} mode {}: errors {:.2e} {:.2e} {:.2e}, order {observed:.2}",
                mode + 1,
                err[0][mode],
                err[1][mode],
                err[2][mode]
            );
        }
    }
}

#[test]
fn mode_shapes_match_the_closed_form() {
    let w = uniform(1.0, 1.0, 0.0, 1.0, 1.0, 1.0);
    let grid: Vec<f64> = (0..=20).map(|i| i as f64 / 20.0).collect();
    let r = fe(&w, Case::Cantilever, Coupling::Bending, 3);
    for n in 1..=3 {
        let b = cantilever_beta(n);
        let sig = (b.cosh() + b.cos()) / (b.sinh() + b.sin());
        let f = |x: f64| (b * x).cosh() - (b * x).cos() - sig * ((b * x).sinh() - (b * x).sin());
        // Unit modal mass: ∫ f² = f(1)²/4.
        let scale = 2.0 / f(1.0).abs();
        let s = r.shape(n - 1, &grid).unwrap();
        let sign = s.y[20].signum() * f(1.0).signum();
        for (i, &x) in grid.iter().enumerate() {
            assert!(
                (s.y[i] - sign * scale * f(x)).abs() < 1e-8,
                "bending {n} at {x}"
            );
        }
    }
    let r = fe(&w, Case::Cantilever, Coupling::Torsion, 3);
    for n in 1..=3 {
        let k = (2 * n - 1) as f64 * PI / 2.0;
        let s = r.shape(n - 1, &grid).unwrap();
        let sign = s.phi[20].signum() * k.sin().signum();
        for (i, &x) in grid.iter().enumerate() {
            let want = sign * 2f64.sqrt() * (k * x).sin();
            assert!(
                (s.phi[i] - want).abs() < 1e-8,
                "torsion {n} at {x}: {} vs {want}",
                s.phi[i]
            );
        }
    }
    assert!(matches!(
        r.shape(7, &grid),
        Err(FemError::NoSuchMode { .. })
    ));
    assert!(matches!(
        r.shape(0, &[0.5, 1.5]),
        Err(FemError::BadGrid { .. })
    ));
}

#[test]
fn extreme_scales_give_numbers_or_a_typed_error() {
    for l in [1e-300, 1e-150, 1e-30, 1e30, 1e150, 1e300] {
        let mut m = paper_airplane(45.0);
        m.semispan = l;
        for case in Case::ALL {
            match reference::solve(&m, case, Coupling::Coupled, 4) {
                Ok(r) => assert!(
                    r.omega.iter().chain(&r.uncertainty).all(|v| v.is_finite()),
                    "L = {l}"
                ),
                Err(e) => assert!(
                    matches!(e, FemError::OutOfRange { .. }),
                    "L = {l}, {case}: {e}"
                ),
            }
        }
    }
    let mut m = paper_airplane(45.0);
    m.stations[0].ei = f64::NAN;
    assert!(matches!(
        reference::solve(&m, Case::Symmetric, Coupling::Coupled, 4),
        Err(FemError::InvalidModel { .. })
    ));
}

#[test]
fn coincident_breakpoints_do_not_cost_digits() {
    // A point mass a hair away from a station, and a near-step: the same frequencies as with
    // the mass on the station, to the size of the shift.
    let base = model("transport_wing.yaml");
    let r0 = fe(&base, Case::Symmetric, Coupling::Coupled, 6);
    for gap in [1e-4, 1e-7, 1e-10] {
        let mut m = base.clone();
        m.point_masses[0].x = 0.3 + gap;
        let mut on = base.clone();
        on.point_masses[0].x = 0.3;
        let r = fe(&m, Case::Symmetric, Coupling::Coupled, 6);
        let ro = fe(&on, Case::Symmetric, Coupling::Coupled, 6);
        for (a, b) in r.omega.iter().zip(&ro.omega) {
            assert!(
                ((a - b) / b).abs() < 50.0 * gap + 1e-11,
                "gap {gap}: {a} vs {b}"
            );
        }
        assert!(r.uncertainty.iter().all(|&u| u < 1e-9), "gap {gap}");
    }
    assert_eq!(r0.omega.len(), 6);
}

#[test]
fn ritz_against_the_reference_on_the_transport_wing() {
    let wing = model("transport_wing.yaml");
    println!("transport wing: (Ritz − FE)/FE for the first five elastic modes");
    for case in Case::ALL {
        let r = fe(&wing, case, Coupling::Coupled, 5);
        print!("{case:>13} FE Hz   ");
        for f in r.hz() {
            print!(" {f:>10.5}");
        }
        println!();
        for (n, m) in [(10, 8), (24, 24)] {
            let s = run(&wing, case, Coupling::Coupled, n, m);
            let ritz = elastic_rad(&s);
            print!("{case:>13} N={n:<2} M={m:<2}");
            for (w, e) in ritz.iter().zip(&r.omega) {
                let d = (w - e) / e;
                print!(" {d:>10.2e}");
                // Ritz is an upper bound of the exact frequency.
                assert!(d > -1e-9, "{case} N={n} M={m}: Ritz below the reference");
                assert!(d < 5e-2, "{case} N={n} M={m}: {d}");
            }
            println!();
        }
    }
}

/// A deterministic generator of valid, deliberately awkward wings: stations at random
/// positions (steps, near-coincident ones), EI and GJ jumping by up to 1e4 from station to
/// station, point masses on and off stations, stick models, fuselages, springs, sweep.
fn random_wing(seed: u64) -> Model {
    let mut state = seed.wrapping_mul(2_654_435_761).wrapping_add(12_345);
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..5 {
        next();
    }
    let log = |lo: f64, hi: f64, u: f64| (lo.ln() + (hi / lo).ln() * u).exp();
    let ns = 2 + (next() * 10.0) as usize;
    let mut xs: Vec<f64> = (0..ns - 2).map(|_| next()).collect();
    xs.push(0.0);
    xs.push(1.0);
    xs.sort_by(f64::total_cmp);
    if ns > 3 && next() < 0.3 {
        let k = 1 + (next() * (ns - 3) as f64) as usize;
        xs[k + 1] = xs[k];
    }
    let stick = next() < 0.2;
    let stations = xs
        .iter()
        .map(|&x| {
            let m = if stick { 0.0 } else { log(0.01, 10.0, next()) };
            let e = 2.0 * (next() - 0.5);
            let k2 = log(0.01, 1.0, next());
            Station {
                x,
                m,
                me: m * e,
                im: m * (e * e + k2),
                ei: log(1.0, 1e4, next()),
                gj: log(1.0, 1e4, next()),
                chord: None,
                ea: None,
            }
        })
        .collect();
    let np = if stick {
        1 + (next() * 4.0) as usize
    } else {
        (next() * 3.0) as usize
    };
    let point_masses = (0..np)
        .map(|i| {
            let x = if next() < 0.3 {
                xs[(next() * ns as f64) as usize % ns]
            } else {
                next()
            };
            let mass = log(0.01, 10.0, next());
            let e = next() - 0.5;
            PointMass {
                name: format!("p{i}"),
                x,
                mass,
                me: mass * e,
                im: mass * (e * e + log(0.001, 1.0, next())),
            }
        })
        .collect();
    let fuselage = if next() < 0.7 {
        let mass = log(0.1, 100.0, next());
        let e = next() - 0.5;
        wingmodes::model::Fuselage {
            mass,
            e,
            pitch_inertia: mass * (e * e + log(0.01, 1.0, next())),
            roll_inertia: log(0.01, 10.0, next()),
        }
    } else {
        Default::default()
    };
    let suspension = if next() < 0.3 {
        Suspension {
            stiffness: log(0.1, 1e3, next()),
            e: next() - 0.5,
        }
    } else {
        Default::default()
    };
    Model {
        name: format!("random {seed}"),
        units: String::new(),
        semispan: log(0.5, 50.0, next()),
        sweep_deg: (next() - 0.5) * 100.0,
        stations,
        fuselage,
        point_masses,
        suspension,
        analysis: Default::default(),
        aero: None,
    }
}

#[test]
fn random_wings_agree_across_discretizations_and_bound_ritz_from_below() {
    let mut solved = 0;
    for seed in 0..24u64 {
        let m = random_wing(seed);
        if m.validate().is_err() {
            continue;
        }
        for case in Case::ALL {
            let a = match reference::solve(&m, case, Coupling::Coupled, 5) {
                Ok(a) => a,
                Err(FemError::MasslessRigidMotion { .. }) => continue,
                Err(e) => panic!("seed {seed} {case}: {e}"),
            };
            solved += 1;
            assert!(
                a.omega.iter().chain(&a.uncertainty).all(|v| v.is_finite()),
                "seed {seed} {case}"
            );
            // Another discretization (h⁶ elements, another mesh) within the two uncertainties.
            let opt = Options {
                order: Order::H6,
                elements: Some(24),
                min_levels: 4,
                ..Options::default()
            };
            let b = reference::solve_with(&m, case, Coupling::Coupled, 5, &opt).unwrap();
            assert_eq!(
                (a.rigid, a.omega.len()),
                (b.rigid, b.omega.len()),
                "seed {seed}"
            );
            for i in 0..a.omega.len() {
                let d = ((a.omega[i] - b.omega[i]) / b.omega[i]).abs();
                let tol = 2.0 * (a.uncertainty[i] + b.uncertainty[i]) + 1e-10;
                assert!(
                    d <= tol,
                    "seed {seed} {case} mode {}: {d:.2e} > {tol:.2e}",
                    i + 1
                );
            }
            // The Ritz solution is an upper bound of the exact frequencies.
            let an = wingmodes::Analysis {
                case,
                coupling: Coupling::Coupled,
                bending_modes: 16,
                torsion_modes: 16,
                basis: wingmodes::solver::default_basis(&m),
            };
            if let Ok(s) = wingmodes::solve(&m, &an) {
                // Both count the rigid modes from the structure of the root conditions.
                assert_eq!(s.rigid_count(), a.rigid, "seed {seed} {case}: rigid count");
                for (w, (f, u)) in elastic_rad(&s)
                    .iter()
                    .zip(a.omega.iter().zip(&a.uncertainty))
                {
                    assert!(
                        *w >= f * (1.0 - u - 1e-9),
                        "seed {seed} {case}: Ritz {w} below the reference {f} (±{u:.1e})"
                    );
                }
            }
        }
    }
    assert!(solved > 40, "{solved} solved");
}

#[test]
fn stick_model_with_tapered_and_stepped_stiffness_is_exact() {
    // Massless wing, EI and GJ linear between stations with a step at ξ = 0.5, three masses.
    // Cantilever flexibilities: F_ij = ∫₀^min (x_i − s)(x_j − s)/EI ds in bending and
    // ∫₀^min ds/GJ in torsion, integrated here by a fine composite Gauss rule per interval.
    let l = 2.0;
    let st = |x: f64, ei: f64, gj: f64| Station {
        x,
        m: 0.0,
        me: 0.0,
        im: 0.0,
        ei,
        gj,
        chord: None,
        ea: None,
    };
    let stations = vec![
        st(0.0, 9.0, 5.0),
        st(0.5, 4.0, 2.0),
        st(0.5, 1.5, 1.2),
        st(1.0, 0.3, 0.4),
    ];
    let masses = [
        (0.3, 2.0, 0.0, 0.3),
        (0.7, 1.0, 0.0, 0.2),
        (1.0, 0.5, 0.0, 0.1),
    ];
    let mut model = uniform(l, 0.0, 0.0, 0.0, 1.0, 1.0);
    model.stations = stations.clone();
    model.point_masses = masses
        .iter()
        .map(|&(x, mass, me, im)| PointMass {
            name: String::new(),
            x,
            mass,
            me,
            im,
        })
        .collect();
    model.validate().unwrap();
    let prop = |x: f64, f: &dyn Fn(&Station) -> f64| -> f64 {
        // Station interval containing x (inboard side of the step at 0.5 for x < 0.5).
        let (a, b) = if x < 0.5 {
            (&stations[0], &stations[1])
        } else {
            (&stations[2], &stations[3])
        };
        let t = (x - a.x) / (b.x - a.x);
        f(a) + (f(b) - f(a)) * t
    };
    let integrate = |upto: f64, g: &dyn Fn(f64) -> f64| -> f64 {
        // Gauss–Legendre, 5 points, on 400 pieces of each side of the step (in ξ).
        let nodes = [
            (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
            (-0.538_469_310_105_683, 0.478_628_670_499_366_5),
            (0.0, 0.568_888_888_888_888_9),
            (0.538_469_310_105_683, 0.478_628_670_499_366_5),
            (0.906_179_845_938_664, 0.236_926_885_056_189_1),
        ];
        let mut sum = 0.0;
        for (lo, hi) in [(0.0, upto.min(0.5)), (0.5, upto.max(0.5))] {
            let n = 400;
            let h = (hi - lo) / n as f64;
            for k in 0..n {
                let c = lo + (k as f64 + 0.5) * h;
                for (u, w) in nodes {
                    sum += 0.5 * h * w * g(c + 0.5 * h * u);
                }
            }
        }
        sum
    };
    let n = masses.len();
    let mut f = DMatrix::zeros(2 * n, 2 * n);
    let mut mm = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        for j in 0..n {
            let (xi, xj) = (masses[i].0, masses[j].0);
            let upto = xi.min(xj);
            // In ξ: x = L ξ, ds = L dξ.
            f[(i, j)] = integrate(upto, &|s| {
                l * l * (xi - s) * (xj - s) * l / prop(s, &|p| p.ei)
            });
            f[(n + i, n + j)] = integrate(upto, &|s| l / prop(s, &|p| p.gj));
        }
        let (_, mass, me, im) = masses[i];
        mm[(i, i)] = mass;
        mm[(i, n + i)] = me;
        mm[(n + i, i)] = me;
        mm[(n + i, n + i)] = im;
    }
    let c = Cholesky::new(mm).unwrap().l();
    let s = c.transpose() * f * &c;
    let mut want: Vec<f64> = SymmetricEigen::new(s)
        .eigenvalues
        .iter()
        .map(|mu| 1.0 / mu.sqrt())
        .collect();
    want.sort_by(f64::total_cmp);
    let r = fe(&model, Case::Cantilever, Coupling::Coupled, 10);
    assert_eq!(r.omega.len(), 6);
    assert_fe(&r, &want, 1e-10, "tapered, stepped stick model");
    // Every mesh gives the same answer: the element space holds the static solutions.
    for level in 0..3 {
        let s = reference::solve_mesh(
            &model,
            Case::Cantilever,
            Coupling::Coupled,
            6,
            MeshSpec {
                elements: 1,
                level,
                order: Order::H4,
            },
        )
        .unwrap();
        assert_row(
            &s.omega,
            &want,
            1e-10,
            &format!("one element per interval, level {level}"),
        );
    }
}

#[test]
fn a_double_eigenvalue_is_found_twice() {
    // Uniform cantilever, no mass coupling: the first bending and the first torsion
    // frequency made equal, β₁² √(EI/(m L⁴)) = (π/2) √(GJ/(Im L²)).
    let (l, m, im, ei) = (1.0f64, 1.0, 1.0, 1.0);
    let w = cantilever_beta(1).powi(2) * (ei / (m * l.powi(4))).sqrt();
    let gj = (2.0 * w / PI).powi(2) * im * l * l;
    let model = uniform(l, m, 0.0, im, ei, gj);
    let r = fe(&model, Case::Cantilever, Coupling::Coupled, 3);
    assert_fe(&r, &[w, w], 1e-10, "double eigenvalue");
    let n = 400;
    let grid: Vec<f64> = (0..=n).map(|i| i as f64 / n as f64).collect();
    let (a, b) = (r.shape(0, &grid).unwrap(), r.shape(1, &grid).unwrap());
    // Two shapes of unit modal mass and M-orthogonal: ∫(m y y' + Im φ φ') dx by trapezoids.
    let form = |p: &wingmodes::reference::ModeShape, q: &wingmodes::reference::ModeShape| {
        (0..=n)
            .map(|i| {
                let w = if i == 0 || i == n { 0.5 } else { 1.0 };
                w * (m * p.y[i] * q.y[i] + im * p.phi[i] * q.phi[i])
            })
            .sum::<f64>()
            * l
            / n as f64
    };
    assert!(
        (form(&a, &a) - 1.0).abs() < 1e-4,
        "modal mass {}",
        form(&a, &a)
    );
    assert!(
        (form(&b, &b) - 1.0).abs() < 1e-4,
        "modal mass {}",
        form(&b, &b)
    );
    assert!(
        form(&a, &b).abs() < 1e-4,
        "not M-orthogonal: {}",
        form(&a, &b)
    );
}

#[test]
fn mode_shapes_agree_with_the_ritz_solution() {
    // The paper's airplane: the Ritz solution at 24 terms is converged to about 1e-6, and the
    // shapes of both methods must be the same modes (MAC near 1 in the mass-weighted sense).
    let a = paper_airplane(45.0);
    let n = 200;
    let grid: Vec<f64> = (0..=n).map(|i| i as f64 / n as f64).collect();
    let (m, im) = (a.stations[0].m, a.stations[0].im);
    for case in Case::ALL {
        let r = fe(&a, case, Coupling::Coupled, 5);
        let s = run(&a, case, Coupling::Coupled, 24, 24);
        let elastic: Vec<usize> = (0..s.modes().len())
            .filter(|&i| !s.modes()[i].rigid)
            .collect();
        for k in 0..5 {
            let f = r.shape(k, &grid).unwrap();
            let z = s.shape(elastic[k], n + 1);
            let form = |y1: &[f64], p1: &[f64], y2: &[f64], p2: &[f64]| {
                (0..=n)
                    .map(|i| {
                        let w = if i == 0 || i == n { 0.5 } else { 1.0 };
                        w * (m * y1[i] * y2[i] + im * p1[i] * p2[i])
                    })
                    .sum::<f64>()
            };
            let mac = form(&f.y, &f.phi, &z.y, &z.phi).powi(2)
                / (form(&f.y, &f.phi, &f.y, &f.phi) * form(&z.y, &z.phi, &z.y, &z.phi));
            assert!(mac > 0.9999, "{case} mode {}: MAC {mac}", k + 1);
        }
    }
}

#[test]
fn a_stiffness_step_of_1e8_keeps_every_digit() {
    // The issue's stepped cantilever: EI 1 inboard, 1e8 outboard. The stiff half is measured
    // from an anchor, so the soft half's small effective stiffness is not lost in rounding:
    // two different discretizations agree to their (small) uncertainties.
    let st = |x, ei| Station {
        x,
        m: 1.0,
        me: 0.0,
        im: 1.0,
        ei,
        gj: 1.0,
        chord: None,
        ea: None,
    };
    let mut c = model("uniform_cantilever.yaml");
    c.stations = vec![st(0.0, 1.0), st(0.5, 1.0), st(0.5, 1e8), st(1.0, 1e8)];
    c.validate().unwrap();
    let a = fe(&c, Case::Cantilever, Coupling::Bending, 5);
    let opt = Options {
        order: Order::H4,
        elements: Some(30),
        ..Options::default()
    };
    let b = reference::solve_with(&c, Case::Cantilever, Coupling::Bending, 5, &opt).unwrap();
    for i in 0..5 {
        assert!(
            a.uncertainty[i] < 1e-10,
            "mode {}: {:.1e}",
            i + 1,
            a.uncertainty[i]
        );
        let d = ((a.omega[i] - b.omega[i]) / a.omega[i]).abs();
        assert!(
            d < a.uncertainty[i] + b.uncertainty[i] + 1e-12,
            "mode {}: {d:.1e}",
            i + 1
        );
    }
    let s = run(&c, Case::Cantilever, Coupling::Bending, 24, 1);
    for (w, f) in elastic_rad(&s).iter().zip(&a.omega) {
        assert!(*w >= f * (1.0 - 1e-10), "Ritz {w} below the reference {f}");
    }
}

/// A table whose EI and GJ alternate between 1e-3 and 1e12 from row to row would need 20,000
/// graded quadrature pieces on every mesh (seconds of work on every pause of the workbench):
/// the reference refuses it at once, naming the steepest interval, while a wing whose tip
/// interval alone falls by twelve decades is still computed, and every shipped model is far
/// below the cap.
#[test]
fn a_table_of_alternating_stiffness_is_refused_and_a_steep_tip_is_not() {
    let mut m = uniform(100.0, 1.0, 0.0, 1.0, 1.0, 1.0);
    m.stations = (0..201)
        .map(|i| {
            let (ei, gj) = if i % 2 == 1 {
                (1e-3, 1e12)
            } else {
                (1e12, 1e-3)
            };
            Station {
                x: i as f64 / 200.0,
                m: 0.02,
                me: 0.0,
                im: 4.0,
                ei,
                gj,
                chord: None,
                ea: None,
            }
        })
        .collect();
    m.validate().unwrap();
    let (pieces, steepest) = reference::fem::graded_pieces(&m);
    assert!(pieces > reference::fem::MAX_GRADED_PIECES, "{pieces}");
    assert_eq!(steepest.map(|s| (s.0, s.1)), Some(("EI", 0)));
    let e = reference::solve(&m, Case::Cantilever, Coupling::Coupled, 12).unwrap_err();
    assert!(matches!(e, FemError::SteepTable { .. }), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("EI changes by a factor of 1e15 between stations[0] and stations[1]"),
        "{text}"
    );

    // One steep interval at the tip: a few dozen pieces, computed.
    let mut tip = uniform(100.0, 1.0, 0.0, 1.0, 1e9, 1e9);
    tip.stations.insert(
        1,
        Station {
            x: 0.9,
            ..tip.stations[0]
        },
    );
    tip.stations[2].ei = 1e-3;
    tip.validate().unwrap();
    let (pieces, _) = reference::fem::graded_pieces(&tip);
    assert!((35..=45).contains(&pieces), "{pieces}");
    let r = fe(&tip, Case::Cantilever, Coupling::Coupled, 4);
    assert!(r.omega.iter().all(|w| w.is_finite() && *w > 0.0));

    for e in std::fs::read_dir(model_path("")).unwrap().flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        let (pieces, _) = reference::fem::graded_pieces(&model(&name));
        assert!(pieces < 100, "{name}: {pieces}");
    }
}
