//! `wingmodes flutter` end to end: the JSON contract (every key, no non-finite number), the
//! CSV, the table's first lines, and the one-line error for a model without aero data.

#![cfg(feature = "tui")]

use std::process::{Command, Output};

use crate::common::*;

fn wingmodes(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wingmodes"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run wingmodes")
}

fn stdout(o: &Output) -> String {
    assert!(
        o.status.success(),
        "failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout.clone()).unwrap()
}

/// Every number anywhere in `v` is finite (serde_json cannot hold anything else, so this
/// also checks that the text parsed as numbers, never as strings like "NaN").
fn all_numbers_finite(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        serde_json::Value::Array(a) => a.iter().all(all_numbers_finite),
        serde_json::Value::Object(o) => o.values().all(all_numbers_finite),
        serde_json::Value::String(s) => !s.contains("NaN") && !s.contains("inf"),
        _ => true,
    }
}

fn keys(v: &serde_json::Value) -> Vec<&str> {
    v.as_object()
        .expect("an object")
        .keys()
        .map(String::as_str)
        .collect()
}

#[test]
fn json_follows_the_contract() {
    let out = stdout(&wingmodes(&[
        "flutter",
        "models/goland_wing.yaml",
        "--json",
    ]));
    assert_eq!(out.lines().count(), 1, "one JSON object on one line");
    let v: serde_json::Value = serde_json::from_str(out.trim()).expect("exactly one JSON object");
    assert!(all_numbers_finite(&v));
    // The contract's keys, in its order, then the documented extras.
    assert_eq!(
        keys(&v),
        [
            "model",
            "units",
            "case",
            "method",
            "density",
            "flutter",
            "divergence",
            "speeds",
            "branches",
            "coupling",
            "bending_modes",
            "torsion_modes",
            "lift_slope",
            "reference_semichord",
            "k_method",
            "stats",
            "instabilities",
            "basis",
            "warnings"
        ]
    );
    assert_eq!(v["model"], "Goland wing");
    assert_eq!(v["units"], "SI (m, kg, s)");
    assert_eq!(v["case"], "cantilever");
    assert_eq!(v["method"], "p-k");
    assert_eq!(v["density"], 1.225);
    let f = &v["flutter"];
    assert_eq!(
        keys(f),
        [
            "speed",
            "omega_rad_s",
            "frequency_hz",
            "reduced_frequency",
            "branch",
            "unstable_from_rest"
        ]
    );
    // `docs/reference-cases.md` §"Goland wing", through the command line.
    assert_rel(f["speed"].as_f64().unwrap(), 137.2, 0.01, "flutter speed");
    assert_rel(f["omega_rad_s"].as_f64().unwrap(), 70.0, 0.015, "flutter ω");
    assert_eq!(f["branch"], 2);
    assert_eq!(keys(&v["divergence"]), ["speed", "dynamic_pressure"]);
    assert_rel(
        v["divergence"]["speed"].as_f64().unwrap(),
        253.0,
        3e-3,
        "divergence",
    );
    let k = &v["k_method"]["flutter"];
    assert_rel(
        k["speed"].as_f64().unwrap(),
        f["speed"].as_f64().unwrap(),
        1e-4,
        "k-method",
    );
    let speeds = v["speeds"].as_array().unwrap();
    assert_eq!(speeds.len(), 200);
    assert_eq!(speeds[199], 300.0);
    let branches = v["branches"].as_array().unwrap();
    assert_eq!(branches.len(), 8);
    for (i, b) in branches.iter().enumerate() {
        assert_eq!(
            keys(b),
            [
                "branch",
                "frequency_hz",
                "sigma",
                "damping",
                "converged",
                "rigid",
                "wind_off_hz",
                "name",
                "mode",
                "structural_damping"
            ]
        );
        assert_eq!(b["branch"], i + 1);
        let (f, s, g) = (
            b["frequency_hz"].as_array().unwrap(),
            b["sigma"].as_array().unwrap(),
            b["damping"].as_array().unwrap(),
        );
        assert_eq!((f.len(), s.len(), g.len()), (200, 200, 200));
        for j in 0..200 {
            let hz = f[j].as_f64().unwrap();
            let sigma = s[j].as_f64().unwrap();
            if hz == 0.0 {
                assert!(
                    g[j].is_null(),
                    "branch {i} speed {j}: no g without a frequency"
                );
            } else {
                // g = 2σ/ω.
                let want = 2.0 * sigma / (2.0 * std::f64::consts::PI * hz);
                assert!((g[j].as_f64().unwrap() - want).abs() <= 1e-12 * want.abs().max(1e-300));
            }
        }
    }
    // Branch 1 (bending) becomes a real root on its way to divergence: null g there.
    assert!(branches[0]["damping"][199].is_null());
    assert_eq!(branches[0]["name"], "1 B 7.664 Hz");
    assert_eq!(branches[1]["name"], "2 T 15.25 Hz");
    assert_eq!(branches[1]["mode"], "torsion");
    // Every instability: flutter on the torsion branch, then divergence of the bending one,
    // the first of each also as `flutter` and `divergence`.
    let inst = v["instabilities"].as_array().unwrap();
    assert_eq!(inst.len(), 2, "{inst:?}");
    assert_eq!(
        keys(&inst[0]),
        [
            "kind",
            "speed",
            "omega_rad_s",
            "branch",
            "branch_name",
            "mode",
            "frequency_hz",
            "reduced_frequency",
            "dynamic_pressure",
            "unstable_from_rest",
            "stable_again"
        ]
    );
    assert_eq!(inst[0]["kind"], "flutter");
    assert_eq!(inst[0]["speed"], f["speed"]);
    assert_eq!(inst[0]["branch"], 2);
    assert_eq!(inst[1]["kind"], "divergence");
    assert_eq!(inst[1]["branch"], 1);
    assert!(inst[1]["reduced_frequency"].is_null());
    assert_rel(
        inst[1]["speed"].as_f64().unwrap(),
        v["divergence"]["speed"].as_f64().unwrap(),
        1e-9,
        "divergence of the march and of the static problem",
    );
    assert_eq!(v["warnings"].as_array().unwrap().len(), 0);
}

#[test]
fn json_in_a_free_case_has_no_divergence_and_no_k_method() {
    let out = stdout(&wingmodes(&[
        "flutter",
        "models/goland_wing.yaml",
        "--case",
        "symmetric",
        "--json",
    ]));
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert!(all_numbers_finite(&v));
    assert_eq!(v["case"], "symmetric");
    assert!(v["divergence"].is_null());
    assert!(v["k_method"].is_null());
    let branches = v["branches"].as_array().unwrap();
    // Two rigid-body modes (heave, pitch) take part, then the 8 elastic ones.
    assert_eq!(branches.len(), 10);
    assert_eq!(branches[0]["rigid"], true);
    assert_eq!(branches[1]["rigid"], true);
    assert_eq!(branches[2]["rigid"], false);
}

#[test]
fn csv_has_a_row_per_speed_and_branch() {
    let out = stdout(&wingmodes(&["flutter", "models/goland_wing.yaml", "--csv"]));
    let mut lines = out.lines();
    assert_eq!(
        lines.next(),
        Some("speed,branch,frequency_hz,sigma,damping,converged")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 200 * 8);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), 6);
        let speed: f64 = r[0].parse().unwrap();
        assert_eq!(speed, 300.0 * (i / 8 + 1) as f64 / 200.0);
        assert_eq!(r[1].parse::<usize>().unwrap(), i % 8 + 1);
        let hz: f64 = r[2].parse().unwrap();
        let sigma: f64 = r[3].parse().unwrap();
        assert!(hz.is_finite() && sigma.is_finite());
        assert_eq!(r[4].is_empty(), hz == 0.0, "row {i}");
        if !r[4].is_empty() {
            assert!(r[4].parse::<f64>().unwrap().is_finite());
        }
        assert!(r[5] == "true" || r[5] == "false");
    }
}

#[test]
fn table_lists_the_flutter_and_divergence_points_first() {
    let out = stdout(&wingmodes(&["flutter", "models/goland_wing.yaml"]));
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[0].starts_with("model: Goland wing"));
    assert!(lines[3].starts_with("flutter (p-k): 137.2"), "{}", lines[3]);
    assert!(lines[3].contains("branch 2"), "{}", lines[3]);
    assert!(lines[4].starts_with("k-method:      137.2"), "{}", lines[4]);
    assert!(lines[5].starts_with("divergence:    252.6"), "{}", lines[5]);
    assert!(lines[7].trim_start().starts_with("speed |"));
    // Then a row per speed, each with every branch's frequency and damping.
    let rows: Vec<&&str> = lines[8..].iter().take_while(|l| l.contains('|')).collect();
    assert_eq!(rows.len(), 200);
    assert!(rows.iter().all(|r| r.matches('|').count() == 8));
    let free = stdout(&wingmodes(&[
        "flutter",
        "models/goland_wing.yaml",
        "--case",
        "antisymmetric",
    ]));
    assert!(
        free.contains("divergence:    not computed: 1 rigid-body mode(s)"),
        "{free}"
    );
    assert!(!free.contains("k-method:"));
}

#[test]
fn a_model_without_aero_data_is_a_one_line_error() {
    let o = wingmodes(&["flutter", "models/naca_tn1747_swept.yaml"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(o.stdout.is_empty());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(
        err,
        "wingmodes: models/naca_tn1747_swept.yaml: no aero data: add an aero: block and chord/ea on every station to run flutter\n"
    );
    // An aero block without the section data is refused when the model is read, naming the
    // first station that lacks it.
    let text = std::fs::read_to_string(model_path("naca_tn1747_swept.yaml")).unwrap()
        + "aero: { density: 1.146e-7, speed_max: 12000 }\n";
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("wing.yaml");
    std::fs::write(&path, text).unwrap();
    let o = wingmodes(&["flutter", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("wing.yaml: stations[0].chord: is needed on every station"),
        "{err}"
    );
}

#[test]
fn json_and_csv_together_are_a_usage_error() {
    let o = wingmodes(&["flutter", "models/goland_wing.yaml", "--json", "--csv"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
}
