//! Structural damping, compressibility and flight conditions
//! (`docs/reference-cases.md` §"Flutter checks"): damping raises the flutter speed
//! monotonically, to where the undamped V-g curve reaches it; a density list reproduces single runs exactly; the standard
//! atmosphere's published densities; a compressible flutter speed is its own fixed point; the
//! new keys are validated with located one-line errors and saved as one changed line.

use crate::common::*;

use nalgebra::{Complex, DMatrix};
use wingmodes::atmosphere::isa;
use wingmodes::flutter::{self, FlutterWarning, ModalAero, Options, air_of, analyze_conditions};
use wingmodes::model::{
    AeroField, Condition, ConditionField, Field, OriginalText, StructuralDamping, save_text,
};
use wingmodes::{Analysis, Model, Solution, solve};

fn goland() -> (Model, Solution) {
    let m = model("goland_wing.yaml");
    let s = solve(&m, &Analysis::from_model(&m)).unwrap();
    (m, s)
}

fn with(m: &Model, edit: impl Fn(&mut wingmodes::model::Aero)) -> Model {
    let mut m = m.clone();
    edit(m.aero.as_mut().unwrap());
    m.validate().unwrap_or_else(|e| panic!("{e}"));
    m
}

fn vf(m: &Model, s: &Solution) -> f64 {
    flutter::analyze(m, s)
        .unwrap()
        .flutter
        .expect("flutter")
        .speed
}

/// The artificial damping g(k) = Im Z / Re Z of the undamped k-method eigenvalue `Z` of
/// `K^{-1/2}(I + A(k))K^{-1/2}` nearest in eigenvector to `like` (computed here from the modal
/// matrices, not by the crate's k-method), with its ω and V. Without `like`, the eigenvalue
/// whose frequency is nearest `omega`.
fn vg_point(
    modal: &ModalAero,
    k: f64,
    omega: f64,
    like: &mut Option<nalgebra::DVector<Complex<f64>>>,
) -> (f64, f64, f64) {
    let n = modal.n();
    let a = modal.matrix(k).to_complex();
    let s: Vec<f64> = modal.omega.iter().map(|w| 1.0 / w).collect();
    let g = DMatrix::from_fn(n, n, |i, j| {
        let m = if i == j { 1.0 } else { 0.0 };
        (a[(i, j)] + Complex::new(m, 0.0)) * (s[i] * s[j])
    });
    let eig = g
        .clone()
        .eigenvalues()
        .unwrap_or_else(|| nalgebra::Schur::new(g.clone()).eigenvalues().unwrap());
    // The eigenvector of each eigenvalue by a null vector of G − Z.
    let mut best: Option<(f64, Complex<f64>, nalgebra::DVector<Complex<f64>>)> = None;
    for z in eig.iter() {
        let m = &g - DMatrix::identity(n, n) * *z;
        let svd = m.svd(true, true);
        let v = svd.v_t.unwrap();
        let (imin, _) = svd
            .singular_values
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .unwrap();
        let x = v.row(imin).transpose().map(|c| c.conj());
        let score = match like {
            Some(l) => l.dotc(&x).norm() / (l.norm() * x.norm()),
            None => -(1.0 / z.re.sqrt() - omega).abs(),
        };
        if best.as_ref().is_none_or(|b| score > b.0) {
            best = Some((score, *z, x));
        }
    }
    let (_, z, x) = best.unwrap();
    *like = Some(x);
    let omega = 1.0 / z.re.sqrt();
    (z.im / z.re, omega, omega * modal.b_ref / k)
}

#[test]
fn damping_raises_the_flutter_speed_to_where_the_undamped_v_g_curve_reaches_it() {
    let (m, s) = goland();
    let mut last = 0.0;
    for g in [0.0, 0.01, 0.02, 0.03] {
        let mg = with(&m, |a| {
            a.structural_damping = Some(StructuralDamping::All(g))
        });
        let r = flutter::analyze_with(&mg, &s, &Options::FULL).unwrap();
        let f = r.flutter.expect("flutter");
        assert!(f.speed > last, "g = {g}: {} after {last}", f.speed);
        last = f.speed;
        // The damped k-method finds the same neutral point.
        let k = r.k_method.unwrap().flutter.unwrap();
        assert_rel(k.speed, f.speed, 1e-9, &format!("g = {g}: k-method"));
        // The undamped V-g curve of the flutter branch reaches g at that speed: bisect its
        // g(k) = g by the eigenvalues computed here, started from the undamped flutter point.
        let modal = ModalAero::new(&m, &s).unwrap();
        let mut like = None;
        let (mut lo, mut hi) = (0.5 * f.reduced_frequency, 1.5 * f.reduced_frequency);
        let f0 = flutter::analyze(&m, &s).unwrap().flutter.unwrap();
        vg_point(&modal, f0.reduced_frequency, f0.omega, &mut like);
        let base = like.clone();
        let gv = |k: f64| {
            let mut l = base.clone();
            vg_point(&modal, k, 0.0, &mut l)
        };
        // g rises as k falls (speed rises) on the flutter branch.
        assert!(gv(lo).0 > g && gv(hi).0 < g, "bracket");
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if gv(mid).0 > g {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let (_, omega, speed) = gv(0.5 * (lo + hi));
        assert_rel(speed, f.speed, 1e-7, &format!("g = {g}: undamped V-g at g"));
        assert_rel(omega, f.omega, 1e-7, &format!("g = {g}: its frequency"));
    }
    // Per mode: the modes beyond the list take its last value.
    let list = with(&m, |a| {
        a.structural_damping = Some(StructuralDamping::PerMode(vec![0.02, 0.03]))
    });
    let r = flutter::analyze(&list, &s).unwrap();
    let g: Vec<f64> = r.branches.iter().map(|b| b.structural_damping).collect();
    assert_eq!(g, [0.02, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03]);
}

#[test]
fn a_density_list_reproduces_single_runs_exactly() {
    let (m, s) = goland();
    let densities = [1.225, 0.9, 0.5, 0.2];
    let listed = with(&m, |a| {
        a.conditions = densities
            .iter()
            .map(|&d| Condition {
                density: Some(d),
                ..Condition::default()
            })
            .collect()
    });
    let r = flutter::analyze_with(&listed, &s, &Options::FULL).unwrap();
    assert_eq!(r.conditions.len(), 4);
    for (c, &d) in r.conditions.iter().zip(&densities) {
        let single = flutter::analyze(&with(&m, |a| a.density = d), &s).unwrap();
        assert_eq!(c.density, d);
        assert_eq!(
            c.flutter.map(|f| f.speed),
            single.flutter.map(|f| f.speed),
            "ρ = {d}"
        );
        assert_eq!(
            c.flutter.map(|f| f.omega),
            single.flutter.map(|f| f.omega),
            "ρ = {d}"
        );
        assert_eq!(c.divergence, single.divergence, "ρ = {d}");
        assert_eq!(c.instabilities, single.instabilities, "ρ = {d}");
    }
    // Lighter air, later flutter.
    let speeds: Vec<f64> = r
        .conditions
        .iter()
        .map(|c| c.flutter.unwrap().speed)
        .collect();
    assert!(speeds.windows(2).all(|w| w[1] > w[0]), "{speeds:?}");
}

#[test]
fn isa_densities_at_0_5_11_20_km() {
    // U.S. Standard Atmosphere 1976, Table I: 1.2250, 0.73612, 0.36392, 0.088035 kg/m³; speed of
    // sound 340.294, 320.545, 295.069, 295.069 m/s.
    for (h, rho, a) in [
        (0.0, 1.2250, 340.294),
        (5000.0, 0.73612, 320.545),
        (11000.0, 0.36392, 295.069),
        (20000.0, 0.088035, 295.069),
    ] {
        let air = isa(h);
        assert_rel(air.density, rho, 1e-4, &format!("ρ at {h} m"));
        assert_rel(air.speed_of_sound, a, 1e-4, &format!("a at {h} m"));
    }
    // In the model's units: the transport wing's sea-level air in lb·s²/in⁴.
    let mut t = transport_with_aero();
    let aero = t.aero.as_mut().unwrap();
    aero.conditions = vec![Condition {
        altitude: Some(0.0),
        ..Condition::default()
    }];
    let air = air_of(&t);
    assert_rel(air[0].density, 1.1462e-7, 1e-4, "sea level, in-lb-s");
    assert_eq!(air[0].speed_of_sound, None, "incompressible model");
}

#[test]
fn a_compressible_flutter_speed_is_its_own_fixed_point() {
    // With a speed of sound the lift slope differs at every speed; frozen at the flutter
    // point's Mach number it gives the same flutter speed.
    let (m, s) = goland();
    let c = with(&m, |a| a.speed_of_sound = Some(340.3));
    let r = flutter::analyze(&c, &s).unwrap();
    let f = r.flutter.unwrap();
    let mach = f.mach.expect("a Mach number");
    assert_rel(mach, f.speed / 340.3, 1e-15, "Mach");
    let slope = 2.0 * std::f64::consts::PI / (1.0 - mach * mach).sqrt();
    let frozen = with(&m, |a| a.lift_slope = Some(slope));
    assert_rel(vf(&frozen, &s), f.speed, 1e-9, "frozen lift slope");
    assert!(
        f.speed < vf(&m, &s),
        "compressibility lowers this wing's flutter speed"
    );
    // Without it, nothing changes; an altitude of a compressible model is a matched point.
    assert!(vf(&m, &s) == flutter::analyze(&m, &s).unwrap().flutter.unwrap().speed);
    let alt = with(&c, |a| {
        // Within Mach 0.9 at 5 km's speed of sound.
        a.speed_max = 280.0;
        a.conditions = vec![Condition {
            altitude: Some(5000.0),
            ..Condition::default()
        }]
    });
    let air = air_of(&alt);
    assert_rel(
        air[0].speed_of_sound.unwrap(),
        320.545,
        1e-4,
        "ISA a at 5 km",
    );
    let modal = ModalAero::new(&alt, &s).unwrap();
    let res = analyze_conditions(&modal, &air).unwrap();
    let fa = res[0].flutter.unwrap();
    assert_rel(
        fa.mach.unwrap(),
        fa.speed / air[0].speed_of_sound.unwrap(),
        1e-15,
        "5 km",
    );
}

#[test]
fn the_mach_limit_is_refused_and_the_warning_given() {
    let (m, s) = goland();
    let mut bad = m.clone();
    bad.aero.as_mut().unwrap().speed_of_sound = Some(320.0);
    let e = bad.validate().unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.starts_with("aero.speed_max: reaches Mach 0.938"),
        "{msg}"
    );
    assert!(msg.contains("at most 288") && !msg.contains('\n'), "{msg}");
    // A flutter point above Mach 0.7 carries a warning; one below does not.
    for (a, warn) in [(140.0, true), (340.3, false)] {
        let fast = with(&m, |x| {
            x.speed_of_sound = Some(a);
            x.speed_max = 0.9 * a.min(300.0 / 0.9);
        });
        let r = flutter::analyze(&fast, &s).unwrap();
        let f = r.flutter.unwrap();
        let warned = r
            .warnings
            .iter()
            .any(|w| matches!(w, FlutterWarning::HighMach { .. }));
        assert_eq!(
            warned, warn,
            "a = {a}: {:?} at Mach {:?}",
            r.warnings, f.mach
        );
        assert_eq!(warned, f.mach.unwrap() > 0.7);
    }
}

#[test]
fn the_new_keys_are_validated_with_located_one_line_errors() {
    let base = std::fs::read_to_string(model_path("goland_wing.yaml")).unwrap();
    for (extra, field, says) in [
        (
            "  structural_damping: -0.01\n",
            "aero.structural_damping",
            "between 0 and 1",
        ),
        (
            "  structural_damping: [0.02, 1.5]\n",
            "aero.structural_damping[1]",
            "between 0 and 1",
        ),
        (
            "  structural_damping: []\n",
            "aero.structural_damping",
            "at least one",
        ),
        ("  speed_of_sound: 0\n", "aero.speed_of_sound", "> 0"),
        (
            "  conditions: [{ altitude: 30000 }]\n",
            "aero.conditions[0].altitude",
            "20000",
        ),
        (
            "  conditions: [{ density: -1 }]\n",
            "aero.conditions[0].density",
            ">= 0",
        ),
        (
            "  conditions: [{ altitude: 0, density: 1 }]\n",
            "aero.conditions[0].altitude",
            "exactly one",
        ),
        (
            "  conditions: [{ altitude: 0, speed_of_sound: 300 }]\n",
            "aero.conditions[0].speed_of_sound",
            "density",
        ),
    ] {
        let text = format!("{base}{extra}");
        let e = Model::from_yaml_str(&text, "g.yaml")
            .unwrap_err()
            .to_string();
        assert!(e.contains(field) && e.contains(says), "{extra}: {e}");
        assert!(!e.contains('\n'), "{e}");
        assert!(e.contains(" at line 3"), "located: {e}");
    }
    // An altitude needs a unit system the standard atmosphere can be given in.
    let text = base.replace("units: SI (m, kg, s)", "units: nondimensional")
        + "  conditions: [{ altitude: 1000 }]\n";
    let e = Model::from_yaml_str(&text, "g.yaml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("aero.conditions[0].altitude") && e.contains("units"),
        "{e}"
    );
}

#[test]
fn an_edited_new_key_saves_as_one_changed_line() {
    let base = std::fs::read_to_string(model_path("goland_wing.yaml")).unwrap()
        + "  structural_damping: [0.02, 0.03]\n  speed_of_sound: 340.3\n  conditions:\n    - { altitude: 0 }\n    - { density: 0.5, speed_of_sound: 350 }\n";
    let model = Model::from_yaml_str(&base, "g.yaml").unwrap();
    let original = OriginalText::from(base.as_str());
    let changed = |edit: &dyn Fn(&mut Model)| -> Vec<String> {
        let mut m = model.clone();
        edit(&mut m);
        m.validate().unwrap();
        let saved = save_text(Some(&original), &model, &m).unwrap();
        assert_eq!(saved.layout, wingmodes::model::Layout::Preserved);
        let text: &str = &saved.text;
        let old: Vec<&str> = base.lines().collect();
        let new: Vec<&str> = text.lines().collect();
        assert_eq!(old.len(), new.len(), "{text}");
        old.iter()
            .zip(&new)
            .filter(|(a, b)| a != b)
            .map(|(_, b)| b.to_string())
            .collect()
    };
    let f = |q| Field::Aero(q);
    for (field, value, line) in [
        (
            f(AeroField::ModeDamping(1)),
            0.04,
            "  structural_damping: [0.02, 0.04]",
        ),
        (f(AeroField::SpeedOfSound), 345.0, "  speed_of_sound: 345"),
        (
            f(AeroField::Condition(0, ConditionField::Altitude)),
            1000.0,
            "    - { altitude: 1e3 }",
        ),
        (
            f(AeroField::Condition(1, ConditionField::SpeedOfSound)),
            360.0,
            "    - { density: 0.5, speed_of_sound: 360 }",
        ),
    ] {
        let lines = changed(&|m: &mut Model| assert!(m.set_value(field, value)));
        assert_eq!(lines, [line], "{field}");
    }
    // One value for all modes in place of the list: the same line.
    let lines = changed(&|m: &mut Model| {
        m.aero.as_mut().unwrap().structural_damping = Some(StructuralDamping::All(0.025))
    });
    assert_eq!(lines, ["  structural_damping: 0.025"]);
    // The differences for people name them too.
    let mut m = model.clone();
    assert!(m.set_value(f(AeroField::Condition(0, ConditionField::Altitude)), 1000.0));
    let diff: Vec<String> = wingmodes::model::changes(&model, &m)
        .iter()
        .map(|c| c.to_string())
        .collect();
    assert_eq!(diff, ["aero.conditions[0].altitude: 0 -> 1e3"]);
}
