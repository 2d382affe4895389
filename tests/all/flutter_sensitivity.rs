//! Flutter-speed sensitivities against central differences
//! (`docs/reference-cases.md` §"Flutter checks"): the exact derivative of the discretised p-k flutter point, with the Ritz
//! basis held fixed, agrees with `(V(p + h) − V(p − h)) / 2h` of the whole analysis to 1e-4 of
//! the largest sensitivity, on the Goland wing and on the transport wing with its engine.

use crate::common::*;

use wingmodes::flutter::{self, sensitivity::flutter_sensitivities};
use wingmodes::model::{Field, FuselageField, PointMassField, StationField};
use wingmodes::{Analysis, Model, Solver};

/// The flutter speed of `model` solved by `solver` (frozen: the basis of its first solve).
fn speed(model: &Model, solver: &mut Solver, a: &Analysis) -> f64 {
    let s = solver.solve(model, a).unwrap_or_else(|e| panic!("{e}"));
    flutter::analyze(model, &s)
        .unwrap_or_else(|e| panic!("{e}"))
        .flutter
        .expect("flutter")
        .speed
}

/// `(p/V) dV/dp` by central differences of relative step `h`.
fn central(model: &Model, a: &Analysis, field: Field, h: f64) -> f64 {
    let p = model.value(field).unwrap();
    let mut solver = Solver::new();
    solver.set_frozen(true);
    let v0 = speed(model, &mut solver, a);
    let at = |x: f64, solver: &mut Solver| {
        let mut m = model.clone();
        assert!(m.set_value(field, x));
        speed(&m, solver, a)
    };
    let (up, down) = (
        at(p * (1.0 + h), &mut solver),
        at(p * (1.0 - h), &mut solver),
    );
    (up - down) / (2.0 * h * v0)
}

fn check(model: &Model, a: &Analysis, fields: &[(Field, f64)], what: &str) {
    let s = wingmodes::solve(model, a).unwrap();
    let r = flutter::analyze(model, &s).unwrap();
    let fp = r.flutter.expect("flutter");
    let sens = flutter_sensitivities(model, &s, &fp).unwrap();
    let scale = sens
        .stations
        .iter()
        .flat_map(|x| [x.m, x.me, x.im, x.ei, x.gj, x.chord, x.ea])
        .fold(0.0f64, |m, x| m.max(x.abs()));
    for &(field, exact) in fields {
        // A point mass sits on a break of the enriched basis (the twist under a torque there
        // has a kink): V is only piecewise smooth in its position, and a central difference
        // is off by O(h), not O(h²), so that step is smaller.
        let h = if matches!(field, Field::PointMass(_, PointMassField::X)) {
            1e-6
        } else {
            1e-4
        };
        let fd = central(model, a, field, h);
        eprintln!("{what} {field}: exact {exact:.8e} fd {fd:.8e}");
        assert!(
            (exact - fd).abs() <= 1e-4 * scale,
            "{what} {field}: exact {exact:e}, central differences {fd:e} (scale {scale:e})"
        );
    }
}

#[test]
fn goland_flutter_speed_sensitivities_match_central_differences() {
    let m = model("goland_wing.yaml");
    let a = Analysis::from_model(&m);
    let s = wingmodes::solve(&m, &a).unwrap();
    let fp = flutter::analyze(&m, &s).unwrap().flutter.unwrap();
    let sens = flutter_sensitivities(&m, &s, &fp).unwrap();
    let st = |i: usize, q| Field::Station(i, q);
    let mut fields = Vec::new();
    for i in 0..2 {
        let x = &sens.stations[i];
        for (q, v) in [
            (StationField::M, x.m),
            (StationField::Me, x.me),
            (StationField::Im, x.im),
            (StationField::Ei, x.ei),
            (StationField::Gj, x.gj),
            (StationField::Chord, x.chord),
            (StationField::Ea, x.ea),
        ] {
            fields.push((st(i, q), v));
        }
    }
    check(&m, &a, &fields, "Goland");
}

/// Every kind of value of the model (station, point mass, fuselage) at a few places.
fn fields_of(m: &Model, stations: &[usize]) -> Vec<Field> {
    let mut out = Vec::new();
    for &i in stations {
        for q in StationField::ALL.into_iter().skip(1) {
            if m.value(Field::Station(i, q)).is_some_and(|v| v != 0.0) {
                out.push(Field::Station(i, q));
            }
        }
    }
    for i in 0..m.point_masses.len() {
        for q in PointMassField::ALL {
            out.push(Field::PointMass(i, q));
        }
    }
    if m.fuselage.mass > 0.0 {
        for q in FuselageField::ALL {
            out.push(Field::Fuselage(q));
        }
    }
    out
}

/// The exact sensitivity to `field` from the result.
fn exact_of(s: &flutter::sensitivity::FlutterSensitivities, field: Field) -> f64 {
    match field {
        Field::Station(i, q) => {
            let x = &s.stations[i];
            match q {
                StationField::M => x.m,
                StationField::Me => x.me,
                StationField::Im => x.im,
                StationField::Ei => x.ei,
                StationField::Gj => x.gj,
                StationField::Chord => x.chord,
                StationField::Ea => x.ea,
                StationField::X => f64::NAN,
            }
        }
        Field::PointMass(i, q) => {
            let x = &s.point_masses[i];
            match q {
                PointMassField::Mass => x.mass,
                PointMassField::Me => x.me,
                PointMassField::Im => x.im,
                PointMassField::X => x.x,
            }
        }
        Field::Fuselage(q) => match q {
            FuselageField::Mass => s.fuselage.mass,
            FuselageField::E => s.fuselage.e,
            FuselageField::PitchInertia => s.fuselage.pitch_inertia,
            FuselageField::RollInertia => s.fuselage.roll_inertia,
        },
        _ => f64::NAN,
    }
}

fn check_all(m: &Model, a: &Analysis, stations: &[usize], what: &str) {
    let s = wingmodes::solve(m, a).unwrap();
    let fp = flutter::analyze(m, &s).unwrap().flutter.unwrap();
    let sens = flutter_sensitivities(m, &s, &fp).unwrap();
    let fields: Vec<(Field, f64)> = fields_of(m, stations)
        .into_iter()
        .map(|f| (f, exact_of(&sens, f)))
        .collect();
    check(m, a, &fields, what);
}

#[test]
fn transport_flutter_speed_sensitivities_match_central_differences() {
    // Symmetric, on its fuselage, with the engine and the enriched basis (held fixed).
    let m = transport_with_aero();
    let a = Analysis::from_model(&m);
    check_all(&m, &a, &[0, 3, 10], "transport");
}

#[test]
fn damped_compressible_sensitivities_match_central_differences() {
    // Goland with a structural damping per mode (the in-span rotation of the modes matters)
    // and a speed of sound.
    let mut m = model("goland_wing.yaml");
    let aero = m.aero.as_mut().unwrap();
    aero.structural_damping = Some(wingmodes::model::StructuralDamping::PerMode(vec![
        0.02, 0.04, 0.01,
    ]));
    aero.speed_of_sound = Some(340.0);
    let a = Analysis::from_model(&m);
    check_all(&m, &a, &[0, 1], "damped compressible Goland");
}

/// The scaling of the flutter equation: all stiffnesses × s give V × √s, all masses and the
/// density × s give V / √s, so by Euler's theorem the stiffness sensitivities sum to +½ and
/// the mass sensitivities with the density's to −½.
#[test]
fn the_sensitivities_sum_as_the_scaling_laws_say() {
    for (m, a) in [
        (model("goland_wing.yaml"), None),
        (transport_with_aero(), None),
        (transport_with_aero(), Some(wingmodes::Case::Cantilever)),
    ] {
        let mut an = Analysis::from_model(&m);
        if let Some(c) = a {
            an.case = c;
        }
        let s = wingmodes::solve(&m, &an).unwrap();
        let fp = flutter::analyze(&m, &s).unwrap().flutter.unwrap();
        let x = flutter_sensitivities(&m, &s, &fp).unwrap();
        let stiffness: f64 =
            x.stations.iter().map(|s| s.ei + s.gj).sum::<f64>() + x.fuselage.suspension_stiffness;
        let mass: f64 = x.stations.iter().map(|s| s.m + s.me + s.im).sum::<f64>()
            + x.point_masses
                .iter()
                .map(|p| p.mass + p.me + p.im)
                .sum::<f64>()
            + x.fuselage.mass
            + x.fuselage.pitch_inertia
            + x.fuselage.roll_inertia;
        assert!((stiffness - 0.5).abs() < 1e-10, "{}: {stiffness}", m.name);
        assert!(
            (mass + x.density + 0.5).abs() < 1e-10,
            "{}: {mass} + {}",
            m.name,
            x.density
        );
    }
}
