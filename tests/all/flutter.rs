//! Flutter and divergence against published and closed-form values
//! (`docs/reference-cases.md` §"Goland wing" and §"Flutter checks"): Theodorsen's function, the
//! Goland wing (strip theory with Theodorsen aerodynamics), the closed-form divergence of a
//! uniform wing, the zero-density and low-speed limits (the latter against the structure with
//! the closed-form apparent mass of the air added), the p-k / k-method agreement, sweep, the
//! free cases (body-freedom flutter) and the errors.

use crate::common::*;

use nalgebra::{Complex, DMatrix};
use wingmodes::flutter::divergence::divergence_pressure;
use wingmodes::flutter::kmethod::DEFAULT_K_POINTS;
use wingmodes::flutter::{
    self, FlutterAnalysis, FlutterError, FlutterPoint, ModalAero, Options, k_method, p_k,
    theodorsen,
};
use wingmodes::model::{Aero, AeroField, Field};
use wingmodes::{Analysis, Case, Coupling, Model, Solution, solve};

const GOLAND_CHORD: f64 = 1.8288;
const GOLAND_EA: f64 = 0.33;
const GOLAND_SEMISPAN: f64 = 6.096;
const GOLAND_GJ: f64 = 0.99e6;
const SEA_LEVEL: f64 = 1.225;

fn goland() -> (Model, Solution) {
    let model = model("goland_wing.yaml");
    let s = solve(&model, &Analysis::from_model(&model)).unwrap();
    (model, s)
}

/// The model with its `aero` block changed by `edit`.
fn with_aero(model: &Model, edit: impl Fn(&mut Aero)) -> Model {
    let mut m = model.clone();
    edit(m.aero.as_mut().expect("an aero block"));
    m
}

fn analysis(model: &Model, case: Case, coupling: Coupling) -> Solution {
    run(model, case, coupling, 8, 8)
}

/// The whole analysis, with the k-method cross-check.
fn analyze(model: &Model, s: &Solution) -> FlutterAnalysis {
    flutter::analyze_with(model, s, &Options::FULL).unwrap_or_else(|e| panic!("{e}"))
}

fn flutter_of(r: &FlutterAnalysis) -> FlutterPoint {
    r.flutter.expect("a flutter point in range")
}

/// The strip-theory divergence dynamic pressure of a uniform unswept cantilever,
/// `(π/2L)² GJ / (a₀ c e)`, with `e = (ea − ¼) c` the distance from the quarter chord aft to
/// the elastic axis.
fn closed_form_divergence(lift_slope: f64) -> f64 {
    let e = (GOLAND_EA - 0.25) * GOLAND_CHORD;
    (std::f64::consts::PI / (2.0 * GOLAND_SEMISPAN)).powi(2) * GOLAND_GJ
        / (lift_slope * GOLAND_CHORD * e)
}

/// The smallest singular value of `K − ω²(I + A(k))` relative to its largest: zero (to
/// rounding) when (V, ω) is a neutral point of the flutter equation.
fn harmonic_residual(modal: &ModalAero, fp: &FlutterPoint) -> f64 {
    let n = modal.n();
    let a = modal.matrix(fp.reduced_frequency).to_complex();
    let k = modal.stiffness();
    let w2 = fp.omega * fp.omega;
    let f = DMatrix::from_fn(n, n, |i, j| {
        let m = if i == j { 1.0 } else { 0.0 };
        Complex::new(k[(i, j)], 0.0) - (a[(i, j)] + m) * w2
    });
    let sv = f.singular_values();
    sv.min() / sv.max()
}

#[test]
fn theodorsen_function_matches_published_values() {
    for (k, re, im) in [
        (0.05, 0.90901, -0.13064),
        (0.1, 0.83192, -0.17230),
        (0.5, 0.59794, -0.15071),
        (1.0, 0.53943, -0.10027),
    ] {
        let c = theodorsen(k);
        assert!((c.re - re).abs() < 1e-5, "F({k}) = {}", c.re);
        assert!((c.im - im).abs() < 1e-5, "G({k}) = {}", c.im);
    }
    // The limits: steady flow and infinitely fast oscillation.
    assert_eq!(theodorsen(0.0), Complex::new(1.0, 0.0));
    assert!((theodorsen(1e6) - Complex::new(0.5, 0.0)).norm() < 1e-6);
}

#[test]
fn goland_wind_off_frequencies() {
    let (_, s) = goland();
    let w: Vec<f64> = s.modes().iter().map(|m| m.omega).collect();
    // Quoted with the benchmark: 48.2 / 95.8 / 244 rad/s.
    assert_rel(w[0], 48.2, 2e-3, "first bending");
    assert_rel(w[1], 95.8, 2e-3, "first torsion");
    assert_rel(w[2], 244.0, 2e-3, "third mode");
}

#[test]
fn goland_flutter_speed_and_frequency() {
    let (model, s) = goland();
    let r = analyze(&model, &s);
    let fp = flutter_of(&r);
    // Published (strip theory, Theodorsen, sea level): 137.2 m/s at about 70 rad/s.
    assert_rel(fp.speed, 137.2, 0.01, "flutter speed");
    assert_rel(fp.omega, 70.0, 0.015, "flutter frequency");
    assert_rel(
        fp.frequency_hz,
        fp.omega / (2.0 * std::f64::consts::PI),
        1e-14,
        "Hz",
    );
    // k = ωb/V with b the semichord at 0.75 of the semispan (the wing is uniform: c/2).
    assert_eq!(r.reference_semichord, GOLAND_CHORD / 2.0);
    assert_rel(
        fp.reduced_frequency,
        fp.omega * 0.9144 / fp.speed,
        1e-12,
        "k = ωb/V",
    );
    // The torsion branch (wind-off mode 2, 95.8 rad/s) goes unstable.
    assert_eq!((fp.index, fp.branch), (1, 2));
    assert_eq!(r.branches[1].branch, 2);
    assert_rel(
        fp.wind_off_omega,
        s.modes()[1].omega,
        1e-15,
        "wind-off frequency",
    );
    // A neutral point of the harmonic equation, and a clean tracking.
    let modal = ModalAero::new(&model, &s).unwrap();
    assert!(harmonic_residual(&modal, &fp) < 1e-9);
    assert_eq!(r.stats.unverified, 0, "{:?}", r.stats);
    // Below the flutter speed every branch is damped; above it the torsion branch is not.
    for (j, &v) in r.speeds.iter().enumerate() {
        let s1 = r.branches[1].sigma[j];
        if v < fp.speed {
            assert!(r.branches.iter().all(|b| b.sigma[j] < 0.0), "V = {v}");
        } else {
            assert!(s1 > 0.0, "V = {v}: σ = {s1}");
        }
    }
    // The defaults: 8 elastic modes, 200 speeds up to speed_max.
    assert_eq!(r.branches.len(), 8);
    assert_eq!(r.speeds.len(), 200);
    assert_eq!(r.speeds[199], 300.0);
    assert_rel(r.lift_slope, 2.0 * std::f64::consts::PI, 1e-15, "a₀");
}

#[test]
fn goland_divergence() {
    let (model, s) = goland();
    let r = analyze(&model, &s);
    let d = r.divergence.expect("divergence in range");
    // Closed form (π/2L)² GJ / (a₀ c e), e = (0.33 − 0.25) c: 252.66 m/s ("about 253").
    assert_rel(
        d.dynamic_pressure,
        closed_form_divergence(2.0 * std::f64::consts::PI),
        1e-4,
        "divergence q, 8 modes",
    );
    assert_rel(d.speed, 253.0, 3e-3, "divergence speed");
    assert_rel(
        0.5 * SEA_LEVEL * d.speed * d.speed,
        d.dynamic_pressure,
        1e-12,
        "q = ½ρV²",
    );
    // The p-k sweep sees the same thing: a real root crossing zero between the grid speeds
    // that bracket the divergence speed (det(E) = det(K − qA₀) there, exactly).
    let b = &r.branches[0];
    let j = (1..r.speeds.len())
        .find(|&j| b.omega[j] == 0.0 && b.sigma[j - 1] < 0.0 && b.sigma[j] > 0.0)
        .expect("a real root crossing zero");
    assert!(b.omega[j - 1] == 0.0);
    assert!(r.speeds[j - 1] < d.speed && d.speed <= r.speeds[j]);
    // Frequencies that vanish have no damping value, never a non-finite one.
    assert_eq!(b.damping[j], None);
    assert_eq!(b.frequency_hz[j], 0.0);
}

#[test]
fn goland_divergence_out_of_range_is_none() {
    let (model, s) = goland();
    let m = with_aero(&model, |a| a.speed_max = 250.0);
    let r = analyze(&m, &s);
    assert!(r.divergence.is_none());
    assert!(r.flutter.is_some());
}

#[test]
fn k_method_agrees_with_p_k_on_goland() {
    let (model, s) = goland();
    let modal = ModalAero::new(&model, &s).unwrap();
    let pk = p_k(&modal, &modal.speeds()).unwrap();
    let km = k_method(&modal, modal.speed_max, DEFAULT_K_POINTS).unwrap();
    let (a, b) = (pk.flutter.unwrap(), km.flutter.unwrap());
    // Both solve for the same neutral point; the requirement is 1e-4, they agree far closer.
    assert_rel(b.speed, a.speed, 1e-6, "k-method flutter speed");
    assert_rel(b.omega, a.omega, 1e-6, "k-method flutter frequency");
    assert_rel(b.reduced_frequency, a.reduced_frequency, 1e-6, "k-method k");
    assert_eq!(b.branch, a.branch);
    assert!(harmonic_residual(&modal, &b) < 1e-9);
    // The k-method's own V-g data: finite wherever defined, g < 0 on every branch at low speed.
    for br in &km.branches {
        assert!(br.damping[0].is_some_and(|g| g < 0.0 && g.is_finite()));
    }
    // The full analysis reports the same cross-check; the default one (what a live view
    // calls) leaves it out and is otherwise the same.
    let full = analyze(&model, &s);
    let check = full.k_method.expect("a cross-check in the cantilever case");
    assert_eq!(check.flutter, Some(b));
    let r = flutter::analyze(&model, &s).unwrap();
    assert!(r.k_method.is_none());
    assert_eq!(r.flutter, Some(a));
    assert!(full.flutter.unwrap().error_estimate.is_some());
    assert_eq!(
        FlutterAnalysis {
            k_method: None,
            flutter: Some(a),
            ..full
        },
        r
    );
}

#[test]
fn coarse_speed_grid_finds_the_same_flutter_point() {
    let (model, s) = goland();
    let fine = analyze(&model, &s);
    for points in [2, 7, 1000] {
        let m = with_aero(&model, |a| a.speed_points = Some(points));
        let r = flutter::analyze(&m, &s).unwrap();
        assert_eq!(r.speeds.len(), points);
        let (a, b) = (flutter_of(&fine), flutter_of(&r));
        assert_rel(b.speed, a.speed, 1e-9, &format!("{points} speeds"));
        assert_eq!(b.branch, a.branch, "{points} speeds");
    }
}

#[test]
fn zero_density_gives_the_wind_off_modes_on_every_branch() {
    let (model, s) = goland();
    let vacuum = with_aero(&model, |a| a.density = 0.0);
    let r = analyze(&vacuum, &s);
    assert!(r.flutter.is_none());
    assert!(r.divergence.is_none());
    assert!(r.k_method.is_some_and(|k| k.flutter.is_none()));
    assert_eq!(r.branches.len(), 8);
    for (b, m) in r.branches.iter().zip(s.modes()) {
        assert_eq!(b.wind_off_omega, m.omega);
        assert!(b.omega.iter().all(|&w| w == m.omega), "mode {}", b.branch);
        assert!(b.sigma.iter().all(|&x| x == 0.0), "mode {}", b.branch);
        assert!(b.damping.iter().all(|&g| g == Some(0.0)));
    }
    // The same in a free case, rigid modes included (zero frequency, no damping value).
    let s = analysis(&vacuum, Case::Symmetric, Coupling::Coupled);
    let r = analyze(&vacuum, &s);
    assert!(r.flutter.is_none());
    let rigid: Vec<_> = r.branches.iter().filter(|b| b.rigid).collect();
    assert_eq!(rigid.len(), 2);
    for b in &rigid {
        assert!(b.omega.iter().all(|&w| w == 0.0));
        assert!(b.damping.iter().all(|g| g.is_none()));
    }
}

/// The structure with the air's apparent mass added, in closed form: per unit span a flat
/// plate of semichord `b` in fluid of density ρ carries `πρb²` of mass at mid-chord, which lies
/// `a·b` forward of the elastic axis (a = 2·ea − 1, so `me += πρb²·ab`), and `πρb⁴/8` of
/// rotary inertia about mid-chord (so `Im += πρb⁴(⅛ + a²)` about the elastic axis).
fn with_apparent_mass(model: &Model, density: f64) -> Model {
    let mut m = model.clone();
    m.aero = None;
    for st in &mut m.stations {
        let b = 0.5 * st.chord.unwrap();
        let a = 2.0 * st.ea.unwrap() - 1.0;
        let mu = std::f64::consts::PI * density * b * b;
        st.m += mu;
        st.me += mu * a * b;
        st.im += mu * b * b * (0.125 + a * a);
    }
    m
}

#[test]
fn as_speed_goes_to_zero_branches_tend_to_the_natural_frequencies_in_air() {
    // As V → 0 the reduced frequency k = ωb/V grows without bound: the circulatory forces
    // vanish with V and the apparent mass of the air stays. So the branches start from the
    // natural frequencies of the wing *with the air's apparent mass*, which are the wind-off
    // ones only in vacuum (ρ → 0). With every mode of the analysis retained (N = M = 8: 16
    // modes span the whole Ritz space), they are the structural frequencies of the model
    // with the closed-form apparent mass added, to rounding.
    let (model, s) = goland();
    for density in [SEA_LEVEL, 1e-9] {
        let m = with_aero(&model, |a| {
            a.density = density;
            a.speed_max = 1e-3;
            a.speed_points = Some(4);
            a.modes = Some(16);
        });
        let heavier = with_apparent_mass(&m, density);
        let in_air = solve(&heavier, &Analysis::from_model(&heavier)).unwrap();
        let r = analyze(&m, &s);
        assert_eq!(r.branches.len(), 16);
        for (b, mode) in r.branches.iter().zip(in_air.modes()) {
            let w = b.omega[0];
            assert_rel(
                w,
                mode.omega,
                1e-8,
                &format!("ρ = {density}, mode {}", b.branch),
            );
            assert!(
                b.sigma[0] < 0.0 && -b.sigma[0] < 1e-4 * w,
                "damping vanishes with V"
            );
            let shift = 1.0 - w / b.wind_off_omega;
            if density == SEA_LEVEL {
                // Sea-level air is heavy enough to matter for this wing (mass ratio about 11:
                // m/(πρb²) = 35.71/3.22): 1 % to 6 % below the wind-off frequencies.
                assert!(shift > 0.01 && shift < 0.06, "mode {}: {shift}", b.branch);
            } else {
                assert!(shift.abs() < 1e-8, "mode {}: {shift}", b.branch);
            }
        }
    }
    // With the default 8 modes the limit is the same to the truncation of the modal basis.
    let m = with_aero(&model, |a| {
        a.speed_max = 1e-3;
        a.speed_points = Some(4);
    });
    let heavier = with_apparent_mass(&m, SEA_LEVEL);
    let in_air = solve(&heavier, &Analysis::from_model(&heavier)).unwrap();
    let r = analyze(&m, &s);
    for (b, mode) in r.branches.iter().zip(in_air.modes()).take(3) {
        assert_rel(b.omega[0], mode.omega, 1e-3, "8 modes");
    }
}

#[test]
fn divergence_tends_to_the_closed_form_as_modes_are_added() {
    let (model, s) = goland();
    let closed = closed_form_divergence(2.0 * std::f64::consts::PI);
    let mut last = f64::MAX;
    for modes in [2, 4, 8, 12, 16] {
        let m = with_aero(&model, |a| a.modes = Some(modes));
        let modal = ModalAero::new(&m, &s).unwrap();
        let q = divergence_pressure(&modal).unwrap().unwrap();
        let err = (q - closed) / closed;
        // Ritz: from above, monotonically.
        assert!(err > -1e-12 && err < last, "{modes} modes: {err:e}");
        last = err;
    }
    // With every coupled mode (N = M = 8) the basis holds the exact first torsion mode and the
    // torsion block decouples statically: the closed form to rounding.
    assert!(last < 1e-10, "{last:e}");
    // With the mass centre on the elastic axis the first torsion mode alone is exact.
    let mut uncoupled = with_aero(&model, |a| a.modes = Some(2));
    for st in &mut uncoupled.stations {
        st.me = 0.0;
    }
    let s = analysis(&uncoupled, Case::Cantilever, Coupling::Coupled);
    let modal = ModalAero::new(&uncoupled, &s).unwrap();
    assert_rel(
        divergence_pressure(&modal).unwrap().unwrap(),
        closed,
        1e-10,
        "uncoupled",
    );
    // And it scales as 1/a₀.
    let half_slope = with_aero(&uncoupled, |a| a.lift_slope = Some(std::f64::consts::PI));
    let modal = ModalAero::new(&half_slope, &s).unwrap();
    assert_rel(
        divergence_pressure(&modal).unwrap().unwrap(),
        closed_form_divergence(std::f64::consts::PI),
        1e-10,
        "a₀ = π",
    );
}

#[test]
fn torsion_divergence_scales_with_the_normal_velocity() {
    // Torsion only: sweep acts through V cosΛ alone, so q_D(Λ) cos²Λ = q_D(0).
    let base = model("goland_wing.yaml");
    let q_at = |sweep: f64| {
        let mut m = base.clone();
        m.sweep_deg = sweep;
        let s = analysis(&m, Case::Cantilever, Coupling::Torsion);
        let modal = ModalAero::new(&m, &s).unwrap();
        divergence_pressure(&modal).unwrap().unwrap()
    };
    let q0 = q_at(0.0);
    for sweep in [-30.0f64, -15.0, 15.0, 45.0] {
        assert_rel(
            q_at(sweep) * sweep.to_radians().cos().powi(2),
            q0,
            1e-10,
            "cos²Λ",
        );
    }
}

#[test]
fn sweep_back_raises_divergence_and_sweep_forward_lowers_it() {
    // The bending-slope term: upward bending washes out a swept-back wing.
    let base = model("goland_wing.yaml");
    let speed = |sweep: f64| {
        let mut m = base.clone();
        m.sweep_deg = sweep;
        let s = analysis(&m, Case::Cantilever, Coupling::Coupled);
        let modal = ModalAero::new(&m, &s).unwrap();
        divergence_pressure(&modal)
            .unwrap()
            .map_or(f64::INFINITY, |q| (2.0 * q / SEA_LEVEL).sqrt())
    };
    let v: Vec<f64> = [-30.0, -15.0, 0.0, 15.0, 30.0]
        .iter()
        .map(|&l| speed(l))
        .collect();
    assert!(v.windows(2).all(|w| w[0] < w[1]), "{v:?}");
    // Sweep back also raises the flutter speed of this wing, and p-k and k agree when swept.
    let mut m = base.clone();
    m.sweep_deg = 30.0;
    let s = analysis(&m, Case::Cantilever, Coupling::Coupled);
    let r = analyze(&m, &s);
    let (a, b) = (flutter_of(&r), r.k_method.unwrap().flutter.unwrap());
    assert!(a.speed > 140.0, "{}", a.speed);
    assert_rel(b.speed, a.speed, 1e-6, "swept k-method");
    let modal = ModalAero::new(&m, &s).unwrap();
    assert!(harmonic_residual(&modal, &a) < 1e-9);
}

#[test]
fn unswept_and_sweep_zero_written_out_are_identical() {
    // The writer always writes the sweep; the same text without that line is unswept by
    // default.
    let written = model("goland_wing.yaml").to_yaml();
    assert!(written.contains("\nsweep_deg: 0\n"), "{written}");
    let without = written.replace("\nsweep_deg: 0\n", "\n");
    let run = |t: &str| {
        let m = Model::from_yaml_str(t, "test").unwrap();
        let s = solve(&m, &Analysis::from_model(&m)).unwrap();
        analyze(&m, &s)
    };
    assert_eq!(run(&without), run(&written));
}

#[test]
fn body_freedom_flutter_is_found_in_the_free_case() {
    // The Goland wing with its mass centre on the elastic axis does not flutter as a
    // cantilever, but on a light, statically stable half fuselage the rigid pitch-plunge (short
    // period) couples with the first wing bending: body-freedom flutter.
    let mut m = with_aero(&model("goland_wing.yaml"), |a| a.speed_max = 400.0);
    for st in &mut m.stations {
        st.me = 0.0;
    }
    m.fuselage.mass = 300.0;
    m.fuselage.e = 0.8;
    m.fuselage.pitch_inertia = 250.0;
    m.fuselage.roll_inertia = 50.0;
    let cantilever = analysis(&m, Case::Cantilever, Coupling::Coupled);
    let r = analyze(&m, &cantilever);
    assert!(r.flutter.is_none(), "{:?}", r.flutter);

    let free = analysis(&m, Case::Symmetric, Coupling::Coupled);
    let r = analyze(&m, &free);
    assert!(r.divergence.is_none(), "no divergence in the free case");
    assert!(r.k_method.is_none(), "no k-method in the free case");
    let fp = flutter_of(&r);
    let modal = ModalAero::new(&m, &free).unwrap();
    assert_eq!(modal.rigid_count(), 2);
    assert!(harmonic_residual(&modal, &fp) < 1e-9);
    // It grows out of the first elastic (bending) branch, below its wind-off frequency, which
    // the short period rises to meet.
    assert!(!modal.rigid[fp.index]);
    assert_eq!(fp.branch, 3, "{fp:?}");
    assert!(fp.speed > 100.0 && fp.speed < 170.0, "{fp:?}");
    assert!(fp.omega < fp.wind_off_omega);
    let short_period = &r.branches[1];
    assert!(short_period.rigid);
    let j = r.speeds.iter().position(|&v| v >= 100.0).unwrap();
    assert!(short_period.omega[j] > 15.0, "{}", short_period.omega[j]);
    assert_eq!(r.stats.unverified, 0, "{:?}", r.stats);
}

#[test]
fn free_rigid_modes_stay_neutral_and_never_flutter() {
    let m = model("goland_wing.yaml");
    for case in [Case::Symmetric, Case::Antisymmetric] {
        let s = analysis(&m, case, Coupling::Coupled);
        let r = analyze(&m, &s);
        assert_eq!(r.case, case);
        if let Some(fp) = r.flutter {
            assert!(!r.branches[fp.index].rigid, "{case}");
        }
        // Free heave (symmetric) or free roll (antisymmetric) is a zero root at every speed.
        let neutral = r.branches.iter().any(|b| {
            b.rigid && b.omega.iter().all(|&w| w == 0.0) && b.sigma.iter().all(|s| s.abs() < 1e-8)
        });
        assert!(neutral, "{case}");
        for b in &r.branches {
            for (w, g) in b.omega.iter().zip(&b.damping) {
                assert_eq!(*w == 0.0, g.is_none());
                assert!(g.is_none_or(f64::is_finite));
            }
        }
        // The k-method and divergence need a restrained wing.
        let modal = ModalAero::new(&m, &s).unwrap();
        assert!(matches!(
            k_method(&modal, 300.0, 50),
            Err(FlutterError::NeedsCantilever { .. })
        ));
        assert!(matches!(
            divergence_pressure(&modal),
            Err(FlutterError::NeedsCantilever { .. })
        ));
    }
}

#[test]
fn tapered_swept_wing_in_every_case_is_finite_and_tracked() {
    let m = transport_with_aero();
    for case in Case::ALL {
        let s = analysis(&m, case, Coupling::Coupled);
        let r = analyze(&m, &s);
        assert_eq!(r.stats.unverified, 0, "{case}: {:?}", r.stats);
        for b in &r.branches {
            assert!(b.omega.iter().chain(&b.sigma).all(|v| v.is_finite()));
        }
        if case == Case::Cantilever {
            let (a, b) = (flutter_of(&r), r.k_method.unwrap().flutter.unwrap());
            assert_rel(b.speed, a.speed, 1e-6, "tapered k-method");
        }
    }
}

#[test]
fn retained_modes() {
    let (model, s) = goland();
    let n = |m: &Model, s: &Solution| ModalAero::new(m, s).unwrap().n();
    assert_eq!(n(&model, &s), 8);
    assert_eq!(n(&with_aero(&model, |a| a.modes = Some(16)), &s), 16);
    // More than the analysis has: all of them.
    assert_eq!(n(&with_aero(&model, |a| a.modes = Some(80)), &s), 16);
    let one = with_aero(&model, |a| a.modes = Some(1));
    let r = analyze(&one, &s);
    assert!(r.flutter.is_none(), "bending alone does not flutter");
    // Rigid modes come in addition to the elastic ones.
    let free = analysis(&model, Case::Symmetric, Coupling::Coupled);
    let three = with_aero(&model, |a| a.modes = Some(3));
    let modal = ModalAero::new(&three, &free).unwrap();
    assert_eq!((modal.n(), modal.rigid_count()), (5, 2));
    assert_eq!(modal.mode_numbers, vec![1, 2, 3, 4, 5]);
}

#[test]
fn without_aero_data_the_error_says_what_is_missing() {
    let m = model("naca_tn1747_swept.yaml");
    let s = solve(&m, &Analysis::from_model(&m)).unwrap();
    let e = flutter::analyze(&m, &s).unwrap_err();
    assert_eq!(e, FlutterError::NoAero);
    let msg = e.to_string();
    assert!(!msg.contains('\n'));
    assert!(msg.contains("aero:") && msg.contains("chord/ea"), "{msg}");
}

/// A model changed in memory is validated before it reaches the solvers: every rule names
/// its field, in one line.
#[test]
fn invalid_aero_data_in_memory_names_its_field() {
    let (model, s) = goland();
    let check = |m: &Model, field: &str| {
        let e = flutter::analyze(m, &s).unwrap_err();
        assert!(matches!(e, FlutterError::Field(_)), "{field}: {e}");
        let msg = e.to_string();
        assert!(msg.starts_with(field) && !msg.contains('\n'), "{msg}");
    };
    let mut m = model.clone();
    m.stations[1].chord = Some(0.0);
    check(&m, "stations[1].chord");
    let mut m = model.clone();
    m.stations[0].ea = None;
    check(&m, "stations[0].ea");
    let mut m = model.clone();
    assert!(m.set_value(Field::Aero(AeroField::Density), -1.0));
    check(&m, "aero.density");
    // The p-k entry point checks its speeds too.
    let modal = ModalAero::new(&model, &s).unwrap();
    for bad in [vec![], vec![0.0, 1.0], vec![2.0, 1.0], vec![1.0, f64::NAN]] {
        assert_eq!(p_k(&modal, &bad).unwrap_err(), FlutterError::Speeds);
    }
}

#[test]
fn the_result_serializes_without_a_non_finite_number() {
    let (model, s) = goland();
    let r = analyze(&model, &s);
    let v = serde_json::to_value(&r).unwrap();
    assert_eq!(v["method"], "p-k");
    assert_eq!(v["case"], "cantilever");
    assert_eq!(v["flutter"]["branch"], 2);
    let text = serde_json::to_string(&r).unwrap();
    assert!(!text.contains("NaN") && !text.contains("inf"));
}

/// The flutter equation takes the solver's modes as they are documented (`Mode::q`):
/// mass-normalized and orthogonal, so the generalized mass is I and the stiffness
/// diag(ω²), with exactly zero stiffness for the rigid-body modes. If the structural solver
/// ever changes that contract, this fails before any flutter result goes wrong.
#[test]
fn the_modal_basis_is_what_the_flutter_equation_assumes() {
    let goland = model("goland_wing.yaml");
    let transport = transport_with_aero();
    for (m, case) in [
        (&goland, Case::Cantilever),
        (&goland, Case::Symmetric),
        (&transport, Case::Symmetric),
        (&transport, Case::Antisymmetric),
    ] {
        let s = run(m, case, Coupling::Coupled, 8, 8);
        let modal = ModalAero::new(m, &s).unwrap();
        let (mm, kk) = (s.system().m(), s.system().k());
        let w_max = modal.omega_scale();
        for (a, &i) in modal.modes.iter().enumerate() {
            for (b, &j) in modal.modes.iter().enumerate() {
                let (qi, qj) = (&s.modes()[i].q, &s.modes()[j].q);
                let mass = qi.dot(&(mm * qj));
                let stiff = qi.dot(&(kk * qj));
                let (want_m, want_k) = if a == b {
                    (1.0, modal.omega[a].powi(2))
                } else {
                    (0.0, 0.0)
                };
                assert!((mass - want_m).abs() < 1e-9, "{case}: M[{a},{b}] = {mass}");
                assert!(
                    (stiff - want_k).abs() < 1e-9 * w_max * w_max,
                    "{case}: K[{a},{b}] = {stiff}"
                );
            }
            assert_eq!(modal.rigid[a], s.modes()[i].rigid);
            if modal.rigid[a] {
                assert_eq!(modal.stiffness()[(a, a)], 0.0);
            }
        }
    }
}

#[test]
fn the_result_can_be_sent_to_another_thread() {
    fn owned<T: Send + Sync + Clone + 'static>(_: &T) {}
    let (model, s) = goland();
    let r = flutter::analyze(&model, &s).unwrap();
    owned(&r);
    let back = std::thread::spawn(move || r.flutter.map(|f| f.branch))
        .join()
        .unwrap();
    assert_eq!(back, Some(2));
}
