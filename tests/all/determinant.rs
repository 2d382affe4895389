//! The characteristic determinant: LU = eigenvalue product form = tridiagonal recurrence,
//! Sturm counts, and the zeros on it equal the eigenvalues — including close and repeated roots.

use crate::common::*;
use wingmodes::determinant::{LuRoute, Method, TridiagonalRoute, product_form};
use wingmodes::{Case, Coupling};

fn omega2(s: &wingmodes::Solution) -> Vec<f64> {
    s.modes().iter().map(|m| m.omega * m.omega).collect()
}

#[test]
fn lu_and_tridiagonal_equal_the_product_form() {
    for (case, n, m) in [
        (Case::Symmetric, 6, 6),
        (Case::Antisymmetric, 8, 5),
        (Case::Cantilever, 16, 16),
    ] {
        let s = run(&paper_airplane(45.0), case, Coupling::Coupled, n, m);
        let lu = LuRoute::new(s.pencil());
        let tri = TridiagonalRoute::new(s.pencil());
        let w2 = omega2(&s);
        for k in 1..200 {
            let w = 3.7 * k as f64; // rad/s, up to ~740
            let p = product_form(&w2, w);
            let a = lu.normalized(w);
            let (t, count) = tri.evaluate(w);
            assert_eq!(a.sign, p.sign, "{case} LU sign at {w}");
            assert_eq!(t.sign, p.sign, "{case} tridiagonal sign at {w}");
            assert!(
                (a.log10 - p.log10).abs() < 1e-8 * p.log10.abs().max(1.0),
                "{case} LU at {w}"
            );
            assert!(
                (t.log10 - p.log10).abs() < 1e-8 * p.log10.abs().max(1.0),
                "{case} tri at {w}"
            );
            // Sturm: number of ω_i below ω.
            let below = s.modes().iter().filter(|md| md.omega < w).count();
            assert_eq!(count, below, "{case} Sturm count at {w}");
        }
    }
}

#[test]
fn roots_on_the_determinant_are_the_eigenvalues() {
    for method in [Method::Tridiagonal, Method::Lu] {
        for case in [Case::Symmetric, Case::Antisymmetric, Case::Cantilever] {
            let s = run(
                &model("transport_wing.yaml"),
                case,
                Coupling::Coupled,
                10,
                8,
            );
            let wmax = s.auto_omega_max();
            let sw = s.sweep(wmax, 400, method).unwrap();
            let eig: Vec<f64> = s
                .elastic()
                .map(|m| m.omega)
                .filter(|&w| w <= wmax)
                .collect();
            assert_eq!(
                sw.roots.len(),
                eig.len(),
                "{case} {method:?}: {:?}",
                sw.notes
            );
            assert_eq!(sw.expected, eig.len());
            for (r, e) in sw.roots.iter().zip(&eig) {
                assert_rel(*r, *e, 1e-9, &format!("{case} {method:?} root"));
            }
            assert_eq!(sw.rigid, s.modes().iter().filter(|m| m.rigid).count());
        }
    }
}

/// A uniform cantilever whose first torsion frequency is `ratio` times its first bending one.
fn close_pair(ratio: f64) -> wingmodes::Model {
    let mut m = model("uniform_cantilever.yaml");
    let wb = 1.875_104_068_711_961f64.powi(2);
    let gj = (wb * ratio / std::f64::consts::FRAC_PI_2).powi(2);
    for s in &mut m.stations {
        s.gj = gj;
    }
    m
}

#[test]
fn close_roots_between_two_sweep_points_are_found_and_reported() {
    let model = close_pair(1.01);
    let s = run(&model, Case::Cantilever, Coupling::Coupled, 4, 4);
    let eig: Vec<f64> = s.elastic().map(|m| m.omega).collect();
    // 20 points up to 30 rad/s: both roots (3.516, 3.551) fall in one step, no sign change.
    for method in [Method::Tridiagonal, Method::Lu] {
        let sw = s.sweep(30.0, 20, method).unwrap();
        let want: Vec<f64> = eig.iter().cloned().filter(|&w| w <= 30.0).collect();
        assert_eq!(sw.roots.len(), want.len(), "{method:?}");
        for (r, e) in sw.roots.iter().zip(&want) {
            assert_rel(*r, *e, 1e-9, "close root");
        }
        assert!(
            sw.notes.iter().any(|n| {
                let n = n.to_string();
                n.contains("2 roots") && n.contains("Sturm bisection")
            }),
            "the hidden pair is reported: {:?}",
            sw.notes
        );
    }
}

#[test]
fn a_repeated_root_touches_zero_and_is_counted_twice() {
    let model = close_pair(1.0);
    let s = run(&model, Case::Cantilever, Coupling::Coupled, 3, 3);
    let sw = s.sweep(10.0, 50, Method::Tridiagonal).unwrap();
    let near: Vec<f64> = sw
        .roots
        .iter()
        .cloned()
        .filter(|w| (w - 3.516).abs() < 0.01)
        .collect();
    assert_eq!(near.len(), 2, "{:?} {:?}", sw.roots, sw.notes);
    for r in near {
        assert_rel(r, 3.516_015_2, 1e-6, "double root");
    }
}
