//! The flutter analysis on random valid wings with random aerodynamic data (seeded,
//! deterministic; `docs/reference-cases.md` §"Flutter checks"): the flutter point does not
//! depend on the highest speed of the sweep, a branch that is unstable anywhere in the table
//! is an instability reported at or below that speed, and p-k and the k-method agree or say
//! that they do not.

use crate::common::*;
use crate::properties::{Rng, random_wing};

use wingmodes::flutter::{self, FlutterWarning, ModalAero, Options};
use wingmodes::model::Aero;
use wingmodes::{Analysis, Case, Coupling, Model, Solution, solve};

/// The p-k analysis with the k-method cross-check, without the error estimate.
const CHECKED: Options = Options {
    k_method: true,
    error_estimate: false,
    conditions: false,
};

/// Random wings analysed.
const WINGS: u64 = 12;

/// A random wing with a chord of 5 % to 30 % of its semispan (tapered or not), the elastic
/// axis at 25 % to 50 % of it, and air giving a mass ratio m/(πρb²) of 5 to 100; the sweep
/// runs to the speed at which the lowest mode has k = 0.05, and the basis is N = M = 6 with
/// 6 flutter modes.
fn random_aero_wing(seed: u64) -> (Model, Solution) {
    let mut m = random_wing(seed);
    let mut r = Rng(seed ^ 0xF1u64.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    r.next();
    let l = m.semispan;
    let (c0, c1) = (l * r.uniform(0.05, 0.3), l * r.uniform(0.05, 0.3));
    let (e0, e1) = (r.uniform(0.25, 0.5), r.uniform(0.25, 0.5));
    for s in &mut m.stations {
        s.chord = Some(c0 + (c1 - c0) * s.x);
        s.ea = Some(e0 + (e1 - e0) * s.x);
    }
    let b = 0.5 * c0.max(c1);
    let m_mean = m.stations.iter().map(|s| s.m).sum::<f64>() / m.stations.len() as f64;
    let density = m_mean / (std::f64::consts::PI * b * b * r.log(5.0, 100.0));
    let case = Case::ALL[(seed % 3) as usize];
    let a = Analysis {
        case,
        coupling: Coupling::Coupled,
        bending_modes: 6,
        torsion_modes: 6,
        basis: wingmodes::solver::default_basis(&m),
    };
    let s = solve(&m, &a).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
    let w = s.elastic().next().map_or(1.0, |x| x.omega);
    m.aero = Some(Aero {
        density,
        speed_max: w * b / 0.05,
        speed_points: Some(100),
        lift_slope: None,
        modes: Some(6),
        structural_damping: None,
        speed_of_sound: None,
        conditions: Vec::new(),
    });
    m.validate().unwrap_or_else(|e| panic!("seed {seed}: {e}"));
    (m, s)
}

#[test]
fn random_wings_flutter_where_their_branches_say_and_nowhere_else() {
    let mut fluttered = 0;
    for seed in 0..WINGS {
        let (m, s) = random_aero_wing(seed);
        let r =
            flutter::analyze_with(&m, &s, &CHECKED).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let modal = ModalAero::new(&m, &s).unwrap();
        let tol = 1e-9 * modal.omega_scale();
        // Unstable anywhere in the table: an instability at or below that speed.
        for b in &r.branches {
            if let Some(j) = b.sigma.iter().position(|&x| x > tol) {
                let v = r.speeds[j];
                assert!(
                    r.instabilities.iter().any(|i| i.speed <= v * (1.0 + 1e-12)),
                    "seed {seed}: branch {} unstable at {v} (σ {}), instabilities {:?}",
                    b.branch,
                    b.sigma[j],
                    r.instabilities
                );
            }
        }
        // The same flutter point with a sweep three times as fast on another grid.
        let far = {
            let mut x = m.clone();
            let a = x.aero.as_mut().unwrap();
            a.speed_max *= 3.0;
            a.speed_points = Some(37);
            flutter::analyze(&x, &s).unwrap_or_else(|e| panic!("seed {seed}: {e}"))
        };
        match (r.flutter, far.flutter) {
            (Some(a), Some(b)) => {
                assert_rel(
                    b.speed,
                    a.speed,
                    1e-7,
                    &format!("seed {seed}: flutter speed"),
                );
                assert_eq!(a.branch, b.branch, "seed {seed}");
                fluttered += 1;
            }
            (Some(a), None) => panic!("seed {seed}: {a:?} lost with a faster sweep"),
            (None, Some(b)) => assert!(
                b.speed > m.aero.as_ref().unwrap().speed_max,
                "seed {seed}: {b:?} found only with a faster sweep"
            ),
            (None, None) => {}
        }
        // The cross-check speaks: where both methods apply and differ, there is a warning.
        if let Some(k) = r.k_method {
            let differ = match (r.flutter, k.flutter) {
                (Some(a), Some(b)) => ((a.speed - b.speed) / a.speed).abs() > 1e-6,
                (None, None) => false,
                (Some(a), None) => !a.unstable_from_rest,
                (None, Some(_)) => true,
            };
            let warned = r
                .warnings
                .iter()
                .any(|w| matches!(w, FlutterWarning::MethodsDisagree { .. }));
            assert_eq!(
                differ, warned,
                "seed {seed}: {:?} {:?}",
                r.flutter, k.flutter
            );
        }
    }
    assert!(fluttered >= 4, "only {fluttered} random wings flutter");
}
