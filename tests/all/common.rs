//! Helpers shared by the integration tests.

use std::path::{Path, PathBuf};

use wingmodes::model::Station;
use wingmodes::{Analysis, Case, Coupling, Model, Solution, solve};

pub fn model_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models")
        .join(name)
}

pub fn model(name: &str) -> Model {
    Model::load(&model_path(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// Solve with the model's default basis (enriched where it has point masses or steps).
pub fn run(model: &Model, case: Case, coupling: Coupling, n: usize, m: usize) -> Solution {
    run_with(
        model,
        case,
        coupling,
        n,
        m,
        wingmodes::solver::default_basis(model),
    )
}

/// Solve with the given basis.
pub fn run_with(
    model: &Model,
    case: Case,
    coupling: Coupling,
    n: usize,
    m: usize,
    basis: wingmodes::model::BasisKind,
) -> Solution {
    let a = Analysis {
        case,
        coupling,
        bending_modes: n,
        torsion_modes: m,
        basis,
    };
    solve(model, &a).unwrap_or_else(|e| panic!("{e}"))
}

/// Elastic frequencies in Hz.
pub fn elastic_hz(s: &Solution) -> Vec<f64> {
    s.elastic().map(|m| m.hz()).collect()
}

/// Elastic circular frequencies, rad/s.
pub fn elastic_rad(s: &Solution) -> Vec<f64> {
    s.elastic().map(|m| m.omega).collect()
}

#[track_caller]
pub fn assert_rel(got: f64, want: f64, tol: f64, what: &str) {
    let rel = ((got - want) / want).abs();
    assert!(
        rel <= tol,
        "{what}: got {got}, want {want} (relative error {rel:.3e} > {tol:.1e})"
    );
}

/// Compare the leading values to a reference row.
#[track_caller]
pub fn assert_row(got: &[f64], want: &[f64], tol: f64, what: &str) {
    assert!(
        got.len() >= want.len(),
        "{what}: {} values, need {}",
        got.len(),
        want.len()
    );
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert_rel(*g, *w, tol, &format!("{what}, mode {}", i + 1));
    }
}

/// The paper's airplane with another sweep angle.
pub fn paper_airplane(sweep_deg: f64) -> Model {
    let mut m = model("naca_tn1747_swept.yaml");
    m.sweep_deg = sweep_deg;
    m
}

/// The transport wing with generic aerodynamic data (not in its model file): chord
/// 300 (1 − 0.72 ξ) in, the taper of its comments, elastic axis at 38 % chord, sea-level air
/// (1.146e-7 lb·s²/in⁴) and speeds to 12,000 in/s.
pub fn transport_with_aero() -> Model {
    let mut m = model("transport_wing.yaml");
    for s in &mut m.stations {
        s.chord = Some(300.0 * (1.0 - 0.72 * s.x));
        s.ea = Some(0.38);
    }
    m.aero = Some(wingmodes::model::Aero {
        density: 1.146e-7,
        speed_max: 12_000.0,
        speed_points: None,
        lift_slope: None,
        modes: None,
        structural_damping: None,
        speed_of_sound: None,
        conditions: Vec::new(),
    });
    m.validate().unwrap_or_else(|e| panic!("{e}"));
    m
}

/// A station without aerodynamic data.
pub fn station(x: f64, m: f64, me: f64, im: f64, ei: f64, gj: f64) -> Station {
    Station {
        x,
        m,
        me,
        im,
        ei,
        gj,
        chord: None,
        ea: None,
    }
}

/// An unswept wing of the given stations on a rigid root, nothing else (not validated).
pub fn bare_wing(name: &str, semispan: f64, stations: Vec<Station>) -> Model {
    Model {
        name: name.into(),
        units: String::new(),
        semispan,
        sweep_deg: 0.0,
        stations,
        fuselage: Default::default(),
        point_masses: Vec::new(),
        suspension: Default::default(),
        analysis: Default::default(),
        aero: None,
    }
}
