//! Speed of the flutter analysis (medians on the 2-core reference machine): the Goland wing,
//! 8 modes and 200 speeds, the adaptive p-k march with every crossing refined, divergence,
//! ≤ 30 ms; a 10-condition altitude sweep of it ≤ 150 ms; its flutter-speed sensitivities
//! ≤ 50 ms. Also: the full command-line analysis (k-method cross-check, error estimate), the
//! modal aerodynamics alone, and the transport wing (tapered, swept, with an engine, on its
//! half fuselage) with generic aerodynamic data.
//!
//! Each measures one call from a solved model, as the workbench's flutter panel will make it
//! after an edit (the structural solve is not included; it is `benches/solver.rs`).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use wingmodes::flutter::{self, Air, ModalAero, Options};
use wingmodes::model::{Aero, Model};
use wingmodes::units::UnitSystem;
use wingmodes::{Analysis, Case, solve};

fn goland() -> Model {
    Model::from_yaml_str(
        include_str!("../models/goland_wing.yaml"),
        "goland_wing.yaml",
    )
    .expect("shipped model")
}

/// The transport wing with the generic aerodynamic data of the tests: chord
/// 300 (1 − 0.72 ξ) in, elastic axis at 38 % chord, sea level, speeds to 12,000 in/s.
fn transport() -> Model {
    let mut m = Model::from_yaml_str(
        include_str!("../models/transport_wing.yaml"),
        "transport_wing.yaml",
    )
    .expect("shipped model");
    for s in &mut m.stations {
        s.chord = Some(300.0 * (1.0 - 0.72 * s.x));
        s.ea = Some(0.38);
    }
    m.aero = Some(Aero {
        density: 1.146e-7,
        speed_max: 12_000.0,
        speed_points: None,
        lift_slope: None,
        modes: None,
        structural_damping: None,
        speed_of_sound: None,
        conditions: Vec::new(),
    });
    m.validate().expect("valid");
    m
}

fn benches(c: &mut Criterion) {
    let g = goland();
    let gs = solve(&g, &Analysis::from_model(&g)).unwrap();
    c.bench_function("f_goland_flutter_8_modes_200_speeds", |b| {
        b.iter(|| flutter::analyze(black_box(&g), &gs).unwrap())
    });
    c.bench_function("f_goland_flutter_full", |b| {
        b.iter(|| flutter::analyze_with(black_box(&g), &gs, &Options::FULL).unwrap())
    });
    c.bench_function("f_goland_modal_aero", |b| {
        b.iter(|| ModalAero::new(black_box(&g), &gs).unwrap())
    });
    // Issue 18: a 10-condition altitude sweep (ISA, 0 to 18 km every 2 km): the strip
    // integrals once, a p-k march and the divergence problem per condition.
    let airs: Vec<Air> = (0..10)
        .map(|i| {
            let h = 2000.0 * i as f64;
            let (density, _) = wingmodes::atmosphere::isa_in(h, UnitSystem::Si);
            Air {
                altitude_m: Some(h),
                density,
                speed_of_sound: None,
            }
        })
        .collect();
    c.bench_function("f_goland_altitude_sweep_10", |b| {
        b.iter(|| {
            let m = ModalAero::new(black_box(&g), &gs).unwrap();
            flutter::analyze_conditions(&m, &airs).unwrap()
        })
    });
    // Issue 18: the flutter speed's sensitivities to every value of the model.
    let fp = flutter::analyze(&g, &gs).unwrap().flutter.unwrap();
    c.bench_function("f_goland_sensitivities", |b| {
        b.iter(|| flutter::sensitivity::flutter_sensitivities(black_box(&g), &gs, &fp).unwrap())
    });

    let t = transport();
    let ts = solve(&t, &Analysis::from_model(&t)).unwrap();
    c.bench_function("f_transport_symmetric_flutter", |b| {
        b.iter(|| flutter::analyze(black_box(&t), &ts).unwrap())
    });
    let tp = flutter::analyze(&t, &ts).unwrap().flutter.unwrap();
    c.bench_function("f_transport_sensitivities", |b| {
        b.iter(|| flutter::sensitivity::flutter_sensitivities(black_box(&t), &ts, &tp).unwrap())
    });
    // What the workbench's key path pays to hand an analysis to the worker: a copy of the
    // model and of the solution.
    c.bench_function("f_transport_request_copy", |b| {
        b.iter(|| {
            (
                Box::new(black_box(&t).clone()),
                Box::new(black_box(&ts).clone()),
            )
        })
    });
    let mut a = Analysis::from_model(&t);
    a.case = Case::Cantilever;
    let tc = solve(&t, &a).unwrap();
    c.bench_function("f_transport_cantilever_flutter", |b| {
        b.iter(|| flutter::analyze(black_box(&t), &tc).unwrap())
    });
}

criterion_group! {
    name = flutter_benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3))
        .sample_size(30);
    targets = benches
}
criterion_main!(flutter_benches);
