//! Mode tracking: the mass-weighted MAC and the one-to-one assignment
//! (`docs/method.md` §"Mode tracking"), in the library and through `wingmodes compare`.

use wingmodes::tracking::{Baseline, NotCompared};
use wingmodes::{Analysis, Case, Coupling, Model, solve};

use crate::common::*;

fn solved(m: &Model) -> wingmodes::Solution {
    solve(m, &Analysis::from_model(m)).unwrap()
}

/// The heavy-engine wing is the transport wing with the engine's Im × 12 and nothing else.
#[test]
fn heavy_engine_model_is_the_transport_wing_with_im_times_12() {
    let a = model("transport_wing.yaml");
    let b = model("transport_wing_heavy_engine.yaml");
    assert_eq!(a.stations, b.stations);
    assert_eq!(a.fuselage, b.fuselage);
    assert_eq!(a.point_masses.len(), 1);
    let (pa, pb) = (&a.point_masses[0], &b.point_masses[0]);
    assert_eq!((pa.x, pa.mass, pa.me), (pb.x, pb.mass, pb.me));
    assert_eq!(pb.im, 12.0 * pa.im);
}

/// The engine-pitch mode falls below first bending: tracking matches bending to bending and
/// torsion to torsion, across the change of order.
#[test]
fn heavy_engine_torsion_falls_below_bending_and_is_tracked() {
    let (a, b) = (
        model("transport_wing.yaml"),
        model("transport_wing_heavy_engine.yaml"),
    );
    let (sa, sb) = (solved(&a), solved(&b));
    let ha = elastic_hz(&sa);
    let hb = elastic_hz(&sb);
    // Before: bending 2.003 Hz, engine pitch (torsion) 4.416 Hz; after: torsion 1.615 Hz first.
    assert_rel(ha[0], 2.00323, 1e-4, "first bending before");
    assert_rel(ha[1], 4.41609, 1e-4, "torsion before");
    assert_rel(hb[0], 1.61541, 1e-4, "torsion after");
    assert_rel(hb[1], 2.00639, 1e-4, "first bending after");
    assert!(sb.modes()[2].bending_fraction < 0.5 && sb.modes()[3].bending_fraction > 0.5);
    let t = Baseline::of(&a, &sa).track(&b, &sb);
    assert!(t.not_compared.is_none());
    // Modes 1, 2 rigid; 3 is now torsion (was 4), 4 bending (was 3).
    let torsion = t.get(2).unwrap();
    assert_eq!(torsion.baseline_n, Some(4));
    assert!(torsion.swapped);
    let d = torsion.delta_pct.unwrap();
    assert!((d - -63.42).abs() < 0.05, "torsion change {d}");
    assert!(torsion.mac.unwrap() > 0.5);
    let bending = t.get(3).unwrap();
    assert_eq!(bending.baseline_n, Some(3));
    assert!(bending.swapped);
    let d = bending.delta_pct.unwrap();
    assert!((d - 0.158).abs() < 0.01, "bending change {d}");
    assert!(bending.mac.unwrap() > 0.99);
    for r in &t.modes[..2] {
        assert!(r.rigid && r.baseline_n.is_some() && r.delta_pct.is_none());
        assert!(!r.swapped);
    }
}

/// A solution against itself: every mode matches itself with MAC 1 and no change.
#[test]
fn a_solution_matches_itself() {
    for name in [
        "transport_wing.yaml",
        "stick_model.yaml",
        "goland_wing.yaml",
    ] {
        let m = model(name);
        for case in Case::ALL {
            let mut a = Analysis::from_model(&m);
            a.case = case;
            let s = solve(&m, &a).unwrap();
            let t = Baseline::of(&m, &s).track(&m, &s);
            for (i, r) in t.modes.iter().enumerate().take(8) {
                assert_eq!(r.baseline_n, Some(i + 1), "{name} {case} mode {}", i + 1);
                assert!(
                    r.mac.unwrap() > 1.0 - 1e-9,
                    "{name} {case} {}",
                    r.mac.unwrap()
                );
                assert!(!r.swapped);
                if !r.rigid {
                    assert!(r.delta_pct.unwrap().abs() < 1e-9);
                }
            }
        }
    }
}

/// Across bases and term counts the low modes still find themselves (the grid and the mass
/// are the baseline's, not the basis's).
#[test]
fn tracking_works_across_bases_and_term_counts() {
    let m = model("transport_wing.yaml");
    let base = solved(&m);
    let mut a = Analysis::from_model(&m);
    a.basis = wingmodes::model::BasisKind::Cantilever;
    a.bending_modes = 14;
    a.torsion_modes = 12;
    let other = solve(&m, &a).unwrap();
    let t = Baseline::of(&m, &base).track(&m, &other);
    for (i, r) in t.modes.iter().enumerate().take(6) {
        assert_eq!(r.baseline_n, Some(i + 1));
        assert!(
            r.mac.unwrap() > 0.95,
            "mode {} mac {}",
            i + 1,
            r.mac.unwrap()
        );
    }
}

/// Another case or coupling is not compared.
#[test]
fn another_case_or_coupling_is_not_compared() {
    let m = model("transport_wing.yaml");
    let base = solved(&m);
    let mut a = Analysis::from_model(&m);
    a.case = Case::Antisymmetric;
    let t = Baseline::of(&m, &base).track(&m, &solve(&m, &a).unwrap());
    assert!(t.modes.is_empty());
    assert_eq!(
        t.not_compared,
        Some(NotCompared::Case {
            baseline: Case::Symmetric,
            now: Case::Antisymmetric
        })
    );
    let mut a = Analysis::from_model(&m);
    a.coupling = Coupling::Bending;
    let t = Baseline::of(&m, &base).track(&m, &solve(&m, &a).unwrap());
    assert!(matches!(t.not_compared, Some(NotCompared::Coupling { .. })));
}

#[cfg(all(feature = "tui", unix))]
mod cli {
    use std::process::Command;

    fn wingmodes(args: &[&str]) -> std::process::Output {
        Command::new(env!("CARGO_BIN_EXE_wingmodes"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("run wingmodes")
    }

    #[test]
    fn compare_json_matches_bending_to_bending_and_torsion_to_torsion() {
        let out = wingmodes(&[
            "compare",
            "models/transport_wing.yaml",
            "models/transport_wing_heavy_engine.yaml",
            "--json",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let modes = v["modes"].as_array().unwrap();
        let m3 = &modes[2];
        assert_eq!(m3["n"], 3);
        assert_eq!(m3["baseline_n"], 4);
        assert!((m3["delta_pct"].as_f64().unwrap() + 63.42).abs() < 0.05);
        let m4 = &modes[3];
        assert_eq!(m4["baseline_n"], 3);
        assert!((m4["delta_pct"].as_f64().unwrap() - 0.158).abs() < 0.01);
        assert!(m4["mac"].as_f64().unwrap() > 0.99);
        for m in modes {
            for k in [
                "n",
                "frequency_hz",
                "baseline_n",
                "baseline_frequency_hz",
                "delta_pct",
                "mac",
            ] {
                assert!(m.get(k).is_some(), "{k} missing");
            }
        }
        assert!(modes[0]["delta_pct"].is_null());
    }

    #[test]
    fn compare_table_and_case_flag() {
        let out = wingmodes(&[
            "compare",
            "models/transport_wing.yaml",
            "models/transport_wing_heavy_engine.yaml",
        ]);
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(text.contains("-63.42%"), "{text}");
        assert!(text.contains("+0.16%"), "{text}");
        // The flags apply to both models: the same case on both sides is compared.
        let out = wingmodes(&[
            "compare",
            "models/transport_wing.yaml",
            "models/transport_wing_heavy_engine.yaml",
            "--case",
            "cantilever",
            "--json",
        ]);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["compared"], true);
    }

    #[test]
    fn compare_refuses_a_missing_file() {
        let out = wingmodes(&["compare", "models/nope.yaml", "models/transport_wing.yaml"]);
        assert_eq!(out.status.code(), Some(1));
    }
}
