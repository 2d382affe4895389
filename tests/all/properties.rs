//! Properties over random valid wings (seeded, deterministic): the scaling laws of the beam
//! (every stiffness × s scales every elastic frequency by √s, every mass × s by 1/√s) and the
//! rigid count's independence of scale for s from 1e-12 to 1e12; the roots of both determinant
//! routes equal the eigenvalues; frequencies never rise as terms are added; and every error
//! estimate is honest against an independent finite-element discretization.

use crate::common::*;
use crate::convergence::rounding;
use wingmodes::determinant::Method;
use wingmodes::estimate;
use wingmodes::model::{BasisKind, Fuselage, PointMass, Station, Suspension};
use wingmodes::reference::{self, Options, fem::Order};
use wingmodes::{Analysis, Case, Coupling, Model, Solution, solve};

/// A small linear congruential generator: the same wings on every run.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[a, b)`.
    pub(crate) fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }

    /// Log-uniform in `[a, b)`.
    pub(crate) fn log(&mut self, a: f64, b: f64) -> f64 {
        (a.ln() + (b.ln() - a.ln()) * self.next()).exp()
    }

    fn chance(&mut self, p: f64) -> bool {
        self.next() < p
    }
}

/// A random valid wing: 1 to 4 station intervals (sometimes a step), every station with mass
/// and polar inertia (so the rigid motions always carry mass), stiffness varying by up to 10×
/// between stations, up to two point masses, usually a fuselage, sometimes a spring.
pub(crate) fn random_wing(seed: u64) -> Model {
    let mut r = Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0x5DEE_CE66);
    r.next();
    let l = r.log(0.5, 50.0);
    let sweep_deg = if r.chance(0.3) {
        0.0
    } else {
        r.uniform(-40.0, 40.0)
    };
    let (m0, ei0, gj0) = (r.log(1e-2, 1e2), r.log(1e-1, 1e6), r.log(1e-1, 1e6));
    let mut xs = vec![0.0, 1.0];
    for _ in 0..(r.next() * 4.0) as usize {
        xs.push(r.uniform(0.05, 0.95));
    }
    xs.sort_by(f64::total_cmp);
    let mut stations: Vec<Station> = xs
        .iter()
        .map(|&x| {
            let m = m0 * r.uniform(0.3, 1.0);
            let e = l * r.uniform(-0.05, 0.05);
            let k = l * r.uniform(0.02, 0.1);
            Station {
                x,
                m,
                me: m * e,
                im: m * (k * k + e * e),
                ei: ei0 * r.log(0.1, 1.0),
                gj: gj0 * r.log(0.1, 1.0),
                chord: None,
                ea: None,
            }
        })
        .collect();
    if r.chance(0.3) && stations.len() > 2 {
        // A step: the interior station doubled, with other stiffness outboard.
        let i = 1 + (r.next() * (stations.len() - 2) as f64) as usize;
        let mut s = stations[i];
        s.ei *= r.log(0.1, 10.0);
        s.gj *= r.log(0.1, 10.0);
        stations.insert(i + 1, s);
    }
    let wing_mass = m0 * l;
    let point_masses = (0..(r.next() * 3.0) as usize)
        .map(|i| {
            let mass = wing_mass * r.log(0.01, 1.0);
            let e = l * r.uniform(-0.05, 0.05);
            let k = l * r.uniform(0.0, 0.05);
            PointMass {
                name: format!("p{i}"),
                x: r.uniform(0.1, 1.0),
                mass,
                me: mass * e,
                im: mass * (k * k + e * e),
            }
        })
        .collect();
    let fuselage = if r.chance(0.7) {
        let mass = wing_mass * r.log(0.1, 10.0);
        let e = l * r.uniform(-0.3, 0.3);
        Fuselage {
            mass,
            e,
            pitch_inertia: mass * (e * e + (l * r.uniform(0.05, 0.5)).powi(2)),
            roll_inertia: mass * (l * r.uniform(0.02, 0.2)).powi(2),
        }
    } else {
        Fuselage::default()
    };
    let suspension = if r.chance(0.2) {
        Suspension {
            stiffness: ei0 / l.powi(3) * r.log(1e-3, 1.0),
            e: l * r.uniform(-0.1, 0.1),
        }
    } else {
        Suspension::default()
    };
    let m = Model {
        name: format!("random wing {seed}"),
        units: String::new(),
        semispan: l,
        sweep_deg,
        stations,
        fuselage,
        point_masses,
        suspension,
        analysis: Default::default(),
        aero: None,
    };
    m.validate()
        .unwrap_or_else(|e| panic!("seed {seed}: invalid random wing: {e}"));
    m
}

/// Wings in the random set.
const WINGS: u64 = 300;

fn case_of(seed: u64) -> Case {
    Case::ALL[(seed % 3) as usize]
}

fn analysis(case: Case, n: usize, basis: BasisKind) -> Analysis {
    Analysis {
        case,
        coupling: Coupling::Coupled,
        bending_modes: n,
        torsion_modes: n,
        basis,
    }
}

fn scaled(m: &Model, stiffness: f64, mass: f64) -> Model {
    let mut m = m.clone();
    for s in &mut m.stations {
        s.ei *= stiffness;
        s.gj *= stiffness;
        s.m *= mass;
        s.me *= mass;
        s.im *= mass;
    }
    for p in &mut m.point_masses {
        p.mass *= mass;
        p.me *= mass;
        p.im *= mass;
    }
    let f = &mut m.fuselage;
    f.mass *= mass;
    f.pitch_inertia *= mass;
    f.roll_inertia *= mass;
    m.suspension.stiffness *= stiffness;
    m
}

/// `a` is `b` scaled by `factor`, mode by mode, within the rounding of each.
#[track_caller]
fn assert_scaled(a: &Solution, b: &Solution, factor: f64, what: &str) {
    assert_eq!(a.rigid_count(), b.rigid_count(), "{what}: rigid count");
    assert_eq!(a.modes().len(), b.modes().len(), "{what}: modes");
    for (k, (x, y)) in a.modes().iter().zip(b.modes()).enumerate() {
        if y.rigid {
            assert!(x.rigid && x.omega == 0.0, "{what}: mode {} rigid", k + 1);
            continue;
        }
        let tol = 2.0 * rounding(b, k);
        assert_rel(
            x.omega,
            y.omega * factor,
            tol,
            &format!("{what}, mode {}", k + 1),
        );
    }
}

#[test]
fn scaling_laws_and_rigid_counts_hold_for_every_scale() {
    for seed in 0..WINGS {
        let m = random_wing(seed);
        let case = case_of(seed);
        let basis = BasisKind::ALL[(seed / 3 % 2) as usize];
        let a = analysis(case, 4, basis);
        let base = solve(&m, &a).unwrap_or_else(|e| panic!("seed {seed} {case}: {e}"));
        // Two of the scales per wing, the extremes for every sixth.
        let scales: Vec<f64> = match seed % 6 {
            0 => vec![1e-12, 1e12],
            k => vec![10f64.powi(-(k as i32) * 2), 10f64.powi(k as i32 * 2)],
        };
        for s in scales {
            let stiff = solve(&scaled(&m, s, 1.0), &a).unwrap();
            assert_scaled(
                &stiff,
                &base,
                s.sqrt(),
                &format!("seed {seed} {case} EI, GJ × {s:e}"),
            );
            let heavy = solve(&scaled(&m, 1.0, s), &a).unwrap();
            assert_scaled(
                &heavy,
                &base,
                1.0 / s.sqrt(),
                &format!("seed {seed} {case} mass × {s:e}"),
            );
        }
    }
}

#[test]
fn solve_and_sweep_agree_on_every_root_by_both_methods() {
    for seed in 0..WINGS {
        let m = random_wing(seed);
        let case = case_of(seed);
        let s = solve(&m, &analysis(case, 5, BasisKind::ALL[(seed % 2) as usize])).unwrap();
        let wmax = s.auto_omega_max();
        let eig: Vec<f64> = s
            .elastic()
            .map(|m| m.omega)
            .filter(|&w| w <= wmax)
            .collect();
        for method in [Method::Tridiagonal, Method::Lu] {
            let sw = s.sweep(wmax, 200, method).unwrap();
            assert_eq!(sw.rigid, s.rigid_count(), "seed {seed} {method:?}: rigid");
            assert_eq!(
                sw.expected,
                eig.len(),
                "seed {seed} {method:?}: Sturm count"
            );
            assert_eq!(
                sw.roots.len(),
                eig.len(),
                "seed {seed} {case} {method:?}: {:?}",
                sw.notes
            );
            for (r, e) in sw.roots.iter().zip(&eig) {
                assert_rel(*r, *e, 1e-8, &format!("seed {seed} {case} {method:?} root"));
            }
        }
        // The LU determinant of an ill-conditioned pencil can vanish off the true root: on
        // seed 91 (antisymmetric) the grid ω_max·(i/n) instead of ω_max·i/n, a change of one
        // rounding in some points, gave a root 2e-3 off. Roots are checked against the Sturm
        // counts on either side (`determinant::certified`), so no grid may move one; these
        // grids are a sample, the seed-91 grid itself cannot be asked for through the API.
        for (points, shift) in [
            (137, 0.0),
            (263, 0.0),
            (200, 1e-15),
            (200, 3e-15),
            (200, 1e-9),
        ] {
            let sw = s.sweep(wmax * (1.0 + shift), points, Method::Lu).unwrap();
            assert_eq!(sw.roots.len(), eig.len(), "seed {seed} {points} points");
            for (r, e) in sw.roots.iter().zip(&eig) {
                assert_rel(*r, *e, 1e-8, &format!("seed {seed} {case} {points} points"));
            }
        }
    }
}

#[test]
fn frequencies_never_rise_as_terms_are_added() {
    for seed in 0..WINGS {
        let m = random_wing(seed);
        let case = case_of(seed);
        let basis = BasisKind::ALL[(seed % 2) as usize];
        let mut prev: Option<Solution> = None;
        for n in [2, 4, 7] {
            let s = solve(&m, &analysis(case, n, basis)).unwrap();
            if let Some(p) = &prev {
                assert_eq!(s.rigid_count(), p.rigid_count());
                for (k, (a, b)) in s.modes().iter().zip(p.modes()).enumerate() {
                    let tol = rounding(&s, k).max(rounding(p, k));
                    assert!(
                        a.omega <= b.omega * (1.0 + tol) + 1e-12,
                        "seed {seed} {case} {basis} N = M = {n}: mode {} rose from {} to {}",
                        k + 1,
                        b.omega,
                        a.omega
                    );
                }
            }
            prev = Some(s);
        }
    }
}

#[test]
fn every_error_estimate_is_honest_against_an_independent_reference() {
    // The estimate comes from the default reference; the truth from another discretization
    // (twice the elements, quadratic moments: no mesh in common). Ritz at N = M = 3, so that
    // the errors are large enough to mean something.
    let truth_options = Options {
        elements: Some(36),
        order: Order::H6,
        ..Options::default()
    };
    let mut checked = 0;
    for seed in (0..WINGS).step_by(3) {
        let m = random_wing(seed);
        let case = case_of(seed);
        let s = solve(&m, &analysis(case, 3, BasisKind::ALL[(seed % 2) as usize])).unwrap();
        let modes = s.elastic().count().min(4);
        let r = estimate::reference_for(&m, case, Coupling::Coupled, modes).unwrap();
        let est = estimate::against(&m, &s, &r, modes);
        let truth = reference::solve_with(&m, case, Coupling::Coupled, modes, &truth_options)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        assert_eq!(truth.rigid, s.rigid_count(), "seed {seed}");
        let elastic: Vec<usize> = (0..s.modes().len())
            .filter(|&i| !s.modes()[i].rigid)
            .collect();
        for (k, &i) in elastic.iter().enumerate().take(truth.omega.len()) {
            let e = est
                .error(i)
                .unwrap_or_else(|| panic!("seed {seed} mode {i}: no estimate"));
            let w = s.modes()[i].omega;
            let t = truth.omega[k];
            let true_error = (w - t).abs() / t;
            assert!(
                true_error <= 2.0 * e + 1e-9 + truth.uncertainty[k],
                "seed {seed} {case} mode {}: true error {true_error:.3e} > 2 × {e:.3e}",
                i + 1
            );
            checked += 1;
        }
    }
    assert!(checked > 300, "{checked} estimates checked");
}

#[test]
fn error_estimates_are_honest_against_the_exact_solutions_of_uniform_wings() {
    // Uniform random wings (no point masses, no spring): the boundary determinant is the truth.
    let mut checked = 0;
    for seed in 0..60 {
        let mut m = random_wing(1000 + seed);
        let s0 = m.stations[0];
        m.stations = vec![s0, Station { x: 1.0, ..s0 }];
        m.point_masses.clear();
        m.suspension = Suspension::default();
        m.validate().unwrap();
        let case = case_of(seed);
        let s = solve(&m, &analysis(case, 3, BasisKind::Cantilever)).unwrap();
        let est = estimate::estimate(&m, &s).unwrap();
        let el: Vec<usize> = (0..s.modes().len())
            .filter(|&i| !s.modes()[i].rigid)
            .take(5)
            .collect();
        let ritz: Vec<f64> = el.iter().map(|&i| s.modes()[i].omega).collect();
        let wing = wingmodes::exact::UniformWing::from_model(&m).unwrap();
        // The exact roots up to just above the fifth Ritz one, the grid refined until none is
        // missing (as verify pairs them).
        let c = wingmodes::exact::compare(&wing, case, Coupling::Coupled, &ritz, 1000, 4).unwrap();
        assert!(c.unpaired.is_none(), "seed {seed}: {:?}", c.unpaired);
        let exact = c.exact;
        for (k, &i) in el.iter().enumerate() {
            let t = exact[k];
            let true_error = (s.modes()[i].omega - t).abs() / t;
            let e = est.error(i).unwrap();
            assert!(
                true_error <= 2.0 * e + 1e-9,
                "seed {seed} {case} mode {}: true {true_error:.3e} > 2 × {e:.3e}",
                i + 1
            );
            checked += 1;
        }
    }
    assert!(checked > 200, "{checked}");
}
