//! Speed of the numerical core (issue targets, medians on the 2-core reference machine):
//! (a) assemble + solve the paper's airplane at N = M = 8 ≤ 50 µs; (b) a 41-station non-uniform
//! wing at N = M = 16 ≤ 300 µs; (c) a 1000-point determinant sweep of (b) by LU at every point
//! ≤ 5 ms and (d) by the tridiagonal route ≤ 0.2 ms; (e) `verify` on the paper's airplane.
//!
//! "cold" builds the basis and its quadrature samples from scratch; "warm" reuses them, as the
//! workbench does when an edit leaves the station positions and term counts alone.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use wingmodes::determinant::{self, Method};
use wingmodes::exact::{self, UniformWing};
use wingmodes::model::{Model, Station};
use wingmodes::{Analysis, Case, Coupling, Solver};

/// 41 stations of a tapered, swept transport wing (the shape of `models/transport_wing.yaml`).
fn wing_41() -> Model {
    let mut m = Model::from_yaml_str(
        include_str!("../models/transport_wing.yaml"),
        "transport_wing.yaml",
    )
    .expect("shipped model");
    m.stations = (0..41)
        .map(|i| {
            let x = i as f64 / 40.0;
            let c = 1.0 - 0.72 * x;
            let mass = 0.060 * c.powf(1.3);
            let e = -(8.0 + 10.0 * c);
            let k = 20.0 + 40.0 * c;
            Station {
                x,
                m: mass,
                me: mass * e,
                im: mass * (k * k + e * e),
                ei: 6.0e10 * c.powf(3.6),
                gj: 4.0e10 * c.powf(3.4),
                chord: None,
                ea: None,
            }
        })
        .collect();
    m.validate().expect("valid");
    m
}

fn analysis(n: usize) -> Analysis {
    Analysis {
        case: Case::Symmetric,
        coupling: Coupling::Coupled,
        bending_modes: n,
        torsion_modes: n,
        basis: wingmodes::model::BasisKind::Cantilever,
    }
}

fn benches(c: &mut Criterion) {
    let paper = Model::embedded_example();
    let wing = wing_41();

    c.bench_function("a_paper_airplane_n8_cold", |b| {
        b.iter(|| {
            Solver::new()
                .solve(black_box(&paper), &analysis(8))
                .unwrap()
        })
    });
    let mut warm = Solver::new();
    c.bench_function("a_paper_airplane_n8_warm", |b| {
        b.iter(|| warm.solve(black_box(&paper), &analysis(8)).unwrap())
    });
    c.bench_function("b_wing41_n16_cold", |b| {
        b.iter(|| {
            Solver::new()
                .solve(black_box(&wing), &analysis(16))
                .unwrap()
        })
    });
    let mut warm = Solver::new();
    c.bench_function("b_wing41_n16_warm", |b| {
        b.iter(|| warm.solve(black_box(&wing), &analysis(16)).unwrap())
    });

    let sol = Solver::new().solve(&wing, &analysis(16)).unwrap();
    let wmax = sol.auto_omega_max();
    c.bench_function("c_wing41_n16_sweep1000_lu", |b| {
        b.iter(|| determinant::sweep(black_box(sol.pencil()), wmax, 1000, Method::Lu))
    });
    c.bench_function("d_wing41_n16_sweep1000_tridiagonal", |b| {
        b.iter(|| determinant::sweep(black_box(sol.pencil()), wmax, 1000, Method::Tridiagonal))
    });

    // The enriched basis: the transport wing (engine, kinks at every station) at N = M = 16 and
    // the stick model at its own N = M = 8. "cold" builds and samples the basis, as after an
    // edit of EI or GJ (which reshapes every static response); "warm" reuses it.
    for (name, file, n) in [
        ("f_transport_enriched_n16", "transport_wing.yaml", 16),
        ("g_stick_enriched_n8", "stick_model.yaml", 8),
    ] {
        let m = Model::load(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../models")
                .join(file),
        )
        .expect("shipped model");
        let a = Analysis {
            basis: wingmodes::model::BasisKind::Enriched,
            ..analysis(n)
        };
        c.bench_function(&format!("{name}_cold"), |b| {
            b.iter(|| Solver::new().solve(black_box(&m), &a).unwrap())
        });
        let mut warm = Solver::new();
        c.bench_function(&format!("{name}_warm"), |b| {
            b.iter(|| warm.solve(black_box(&m), &a).unwrap())
        });
    }

    let a = Analysis::from_model(&paper);
    c.bench_function("e_verify_paper_airplane", |b| {
        b.iter(|| {
            let s = Solver::new().solve(black_box(&paper), &a).unwrap();
            let ritz: Vec<f64> = s.elastic().take(8).map(|m| m.omega).collect();
            let w = UniformWing::from_model(&paper).unwrap();
            exact::compare(&w, a.case, a.coupling, &ritz, 1000, 3).unwrap()
        })
    });
}

criterion_group! {
    name = solver;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30);
    targets = benches
}
criterion_main!(solver);
