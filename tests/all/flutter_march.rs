//! The p-k march and the instabilities on it (`docs/reference-cases.md` §"Flutter checks"):
//! the flutter point does not depend on the speed grid (highest speed from 1.05 to 10⁴ times
//! the flutter speed, 2 to 5,000 speeds), the cost stays bounded, every sign change of a
//! branch's damping is an instability refined where σ = 0, a free airplane's divergent pitch
//! root and a wing unstable from rest are reported, and swept wings agree with the k-method.

use crate::common::*;

use wingmodes::flutter::{
    self, FlutterAnalysis, InstabilityKind, ModalAero, ModeKind, Options, p_k,
};
use wingmodes::model::Aero;
use wingmodes::{Analysis, Case, Coupling, Model, Solution, solve};

/// The p-k analysis with the k-method cross-check, without the error estimate.
const CHECKED: Options = Options {
    k_method: true,
    error_estimate: false,
    conditions: false,
};

/// `docs/reference-cases.md` §"Goland wing": the computed flutter point of the default model.
const GOLAND_VF: f64 = 137.2573;
const GOLAND_WF: f64 = 70.0728;

fn goland() -> (Model, Solution) {
    let model = model("goland_wing.yaml");
    let s = solve(&model, &Analysis::from_model(&model)).unwrap();
    (model, s)
}

fn with_aero(model: &Model, edit: impl Fn(&mut Aero)) -> Model {
    let mut m = model.clone();
    edit(m.aero.as_mut().expect("an aero block"));
    m
}

fn full(model: &Model, s: &Solution) -> FlutterAnalysis {
    flutter::analyze_with(model, s, &CHECKED).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn goland_flutter_point_does_not_depend_on_the_speed_grid() {
    let (model, s) = goland();
    let base = full(&model, &s);
    let f0 = base.flutter.expect("flutter");
    assert_rel(f0.speed, GOLAND_VF, 1e-6, "flutter speed");
    assert_rel(f0.omega, GOLAND_WF, 1e-5, "flutter frequency");
    // The branch is the wing's first torsion mode.
    assert_eq!(f0.branch, 2);
    assert_eq!(base.branches[f0.index].mode, ModeKind::Torsion);
    let grids: Vec<(f64, usize)> = [1.05 * f0.speed, 300.0, 1e4, 1e5, 1e6, 1e4 * f0.speed]
        .iter()
        .map(|&v| (v, 200))
        .chain([(300.0, 2), (300.0, 7), (300.0, 5000), (1e6, 2), (1e6, 5000)])
        .collect();
    for (vmax, points) in grids {
        let m = with_aero(&model, |a| {
            a.speed_max = vmax;
            a.speed_points = Some(points);
        });
        let r = full(&m, &s);
        let what = format!("speed_max {vmax}, {points} speeds");
        let f = r.flutter.unwrap_or_else(|| panic!("{what}: no flutter"));
        assert_rel(f.speed, f0.speed, 1e-7, &format!("{what}: speed"));
        assert_rel(f.omega, f0.omega, 1e-7, &format!("{what}: frequency"));
        assert_eq!(f.branch, f0.branch, "{what}");
        // The k-method's range comes from the modes, so it finds the same point too.
        let k = r
            .k_method
            .and_then(|k| k.flutter)
            .expect("k-method flutter");
        assert_rel(k.speed, f.speed, 1e-6, &format!("{what}: k-method"));
        assert!(r.warnings.is_empty(), "{what}: {:?}", r.warnings);
        assert_eq!(r.speeds.len(), points);
        assert_eq!(r.stats.unverified, 0, "{what}");
    }
}

#[test]
fn the_cost_is_bounded_whatever_the_sweep() {
    let (model, s) = goland();
    let steps = |vmax: f64, points: usize| {
        let m = with_aero(&model, |a| {
            a.speed_max = vmax;
            a.speed_points = Some(points);
        });
        let r = flutter::analyze(&m, &s).unwrap_or_else(|e| panic!("{vmax}: {e}"));
        assert_rel(r.flutter.unwrap().speed, GOLAND_VF, 1e-6, "flutter speed");
        r.stats
    };
    let (a, b, c) = (steps(300.0, 2), steps(1e6, 2), steps(1e9, 2));
    // The march grows with the logarithm of the highest speed only.
    assert!(a.march_steps < 150, "{a:?}");
    assert!(b.march_steps < 700, "{b:?}");
    assert!(c.march_steps < 900, "{c:?}");
    // The table's speeds cost a few Newton steps per branch each.
    let d = steps(300.0, 5000);
    assert_eq!(d.march_steps, a.march_steps);
    let per_speed = (d.newton_steps - a.newton_steps) as f64 / 4998.0;
    assert!(per_speed < 8.0 * 5.0, "{per_speed} Newton steps per speed");
}

/// Every sign change of a branch's σ between two speeds of the table is an instability (or
/// its end) found on the march, refined to where σ changes sign.
#[test]
fn every_sign_change_in_the_table_is_a_refined_instability() {
    let (model, s) = goland();
    let m = with_aero(&model, |a| {
        a.speed_max = 3000.0;
        a.speed_points = Some(600);
    });
    let r = flutter::analyze(&m, &s).unwrap();
    let modal = ModalAero::new(&m, &s).unwrap();
    let tol = 1e-9 * modal.omega_scale();
    let mut found = 0;
    for (bi, b) in r.branches.iter().enumerate() {
        for j in 1..r.speeds.len() {
            let (s0, s1) = (b.sigma[j - 1], b.sigma[j]);
            let (v0, v1) = (r.speeds[j - 1], r.speeds[j]);
            let up = s0 < -tol && s1 > tol;
            let down = s0 > tol && s1 < -tol;
            if !(up || down) {
                continue;
            }
            found += 1;
            let hit = r.instabilities.iter().any(|i| {
                i.index == bi
                    && if up {
                        i.speed > v0 && i.speed <= v1
                    } else {
                        i.stable_again.is_some_and(|v| v > v0 && v <= v1)
                    }
            });
            assert!(
                hit,
                "branch {}: σ {s0} → {s1} between {v0} and {v1}",
                b.branch
            );
        }
    }
    assert!(found >= 3, "{found} sign changes");
    // Each onset is where σ of its branch changes sign: just below it is damped, just above
    // it is not.
    for i in &r.instabilities {
        let delta = 1e-7 * i.speed;
        let pk = p_k(&modal, &[i.speed - delta, i.speed + delta]).unwrap();
        let b = &pk.branches[i.index];
        assert!(
            b.sigma[0] < 0.0 && b.sigma[1] > 0.0,
            "{:?} at {}: σ {:?}",
            i.kind,
            i.speed,
            b.sigma
        );
    }
}

#[test]
fn a_free_wing_with_its_mass_centre_aft_of_the_aerodynamic_centre_diverges_in_pitch() {
    // The Goland wing as a free half airplane without fuselage (symmetric case): its mass
    // centre at 43 % chord lies aft of the quarter chord, so the airplane has no static
    // stability in pitch. The pitch root is real and positive from the lowest speeds.
    let m = model("goland_wing.yaml");
    let free = run(&m, Case::Symmetric, Coupling::Coupled, 8, 8);
    let r = full(&m, &free);
    assert_eq!(r.branches[0].mode, ModeKind::Heave);
    assert_eq!(r.branches[1].mode, ModeKind::Pitch);
    let first = &r.instabilities[0];
    assert_eq!(first.kind, InstabilityKind::Static, "{first:?}");
    assert_eq!(first.mode, ModeKind::Pitch);
    assert!(first.unstable_from_rest, "{first:?}");
    let pitch = &r.branches[1];
    // 1.5 m/s, the first speed of the table: σ ≈ +0.55 1/s, a real root.
    assert_eq!(pitch.omega[0], 0.0);
    assert!(
        pitch.sigma[0] > 0.5 && pitch.sigma[0] < 0.6,
        "{}",
        pitch.sigma[0]
    );
    // Quasi-steady and rigid at low speed, the root grows in proportion to the speed.
    assert_rel(pitch.sigma[1] / pitch.sigma[0], 2.0, 1e-2, "σ ∝ V");
    // The free heave keeps its exact zero root.
    assert!(r.branches[0].sigma.iter().all(|&x| x == 0.0));
    // Flutter of the wing is reported after it, as before.
    assert!(
        r.flutter
            .is_some_and(|f| f.speed > 290.0 && !f.unstable_from_rest)
    );

    // With the mass centre ahead of the quarter chord (20 % chord: me = +m·0.13c), the
    // airplane is statically stable and no static instability is left.
    let mut fwd = m.clone();
    for st in &mut fwd.stations {
        st.me = 35.71 * 0.13 * 1.8288;
        st.im = 8.64 - 35.71 * (0.18288f64).powi(2) + 35.71 * (0.13 * 1.8288f64).powi(2);
    }
    fwd.validate().unwrap();
    let s = run(&fwd, Case::Symmetric, Coupling::Coupled, 8, 8);
    let r = flutter::analyze(&fwd, &s).unwrap();
    assert!(
        r.instabilities
            .iter()
            .all(|i| i.kind != InstabilityKind::Static),
        "{:?}",
        r.instabilities
    );
}

#[test]
fn a_branch_unstable_from_rest_is_reported_never_none() {
    // Swept forward 80°, the Goland wing's bending branch has negative damping from the
    // lowest speeds (the spanwise-flow terms): unstable from rest.
    let mut m = model("goland_wing.yaml");
    m.sweep_deg = -80.0;
    let s = run(&m, Case::Cantilever, Coupling::Coupled, 8, 8);
    let r = flutter::analyze(&m, &s).unwrap();
    let f = r.flutter.expect("an instability, not none");
    assert!(f.unstable_from_rest, "{f:?}");
    assert_eq!(f.branch, 1);
    assert!(r.branches[0].damping[0].is_some_and(|g| g > 0.0));
    let i = &r.instabilities[0];
    assert!(i.unstable_from_rest && i.kind == InstabilityKind::Flutter);
    // Examined down to three decades below the march's first speed (k = 1000 on mode 1).
    assert!(i.speed < 1e-4, "{}", i.speed);
}

#[test]
fn swept_cantilevers_agree_with_the_k_method_and_not_with_the_grid() {
    let base = model("goland_wing.yaml");
    for sweep in [-30.0, 30.0] {
        let mut m = base.clone();
        m.sweep_deg = sweep;
        let s = run(&m, Case::Cantilever, Coupling::Coupled, 8, 8);
        let a = full(&m, &s);
        let fa = a.flutter.expect("flutter");
        let k = a.k_method.and_then(|k| k.flutter).expect("k-method");
        assert_rel(k.speed, fa.speed, 1e-6, &format!("{sweep}°: k-method"));
        assert!(a.warnings.is_empty(), "{sweep}°: {:?}", a.warnings);
        let far = with_aero(&m, |x| x.speed_max = 1e5);
        let b = flutter::analyze(&far, &s).unwrap();
        let fb = b.flutter.unwrap();
        assert_rel(
            fb.speed,
            fa.speed,
            1e-7,
            &format!("{sweep}°: speed_max 1e5"),
        );
        assert_eq!(fb.branch, fa.branch);
    }
}

#[test]
fn body_freedom_flutter_and_the_rigid_branches_are_named() {
    // `flutter.rs`'s body-freedom case: the Goland wing with its mass centre on the elastic
    // axis on a light, statically stable half fuselage.
    let mut m = with_aero(&model("goland_wing.yaml"), |a| a.speed_max = 400.0);
    for st in &mut m.stations {
        st.me = 0.0;
    }
    m.fuselage.mass = 300.0;
    m.fuselage.e = 0.8;
    m.fuselage.pitch_inertia = 250.0;
    m.fuselage.roll_inertia = 50.0;
    let free = run(&m, Case::Symmetric, Coupling::Coupled, 8, 8);
    let r = flutter::analyze(&m, &free).unwrap();
    assert_eq!(r.branches[0].name, "1 heave");
    assert_eq!(r.branches[1].name, "2 pitch");
    let first = &r.instabilities[0];
    assert_eq!(first.kind, InstabilityKind::Flutter);
    assert_eq!(first.branch, 3);
    assert!(!first.unstable_from_rest);
    // Independent of the highest speed.
    let far = with_aero(&m, |a| a.speed_max = 2e4);
    let rf = flutter::analyze(&far, &free).unwrap();
    assert_rel(rf.flutter.unwrap().speed, first.speed, 1e-7, "body freedom");
    assert_eq!(rf.flutter.unwrap().branch, 3);
}

/// A `speed_max` far beyond any aerodynamics (1e12 m/s on the Goland wing, where the march
/// took two minutes and then failed) is refused at once, naming the field and the speed it
/// may go to; just below that limit the flutter point is the same.
#[test]
fn a_speed_max_beyond_the_aerodynamics_is_refused_at_once() {
    let (model, s) = goland();
    let far = with_aero(&model, |a| a.speed_max = 1e12);
    let e = flutter::analyze(&far, &s).unwrap_err();
    let text = e.to_string();
    assert!(
        text.starts_with("aero.speed_max: 1e12 is beyond the speeds the p-k march goes to"),
        "{text}"
    );
    let limit = match e {
        flutter::FlutterError::SpeedBeyondAero { limit, .. } => limit,
        other => panic!("{other}"),
    };
    // ω₁ b_ref / 1e-8 for the Goland wing: 48.157 rad/s × 0.9144 m.
    assert_rel(limit, 48.157 * 0.9144 / 1e-8, 1e-3, "limit");
    let near = with_aero(&model, |a| a.speed_max = 0.9 * limit);
    let r = flutter::analyze(&near, &s).unwrap_or_else(|e| panic!("{e}"));
    assert_rel(r.flutter.unwrap().speed, GOLAND_VF, 1e-6, "flutter speed");
}
