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
            "speed_of_sound",
            "conditions",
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
            "unstable_from_rest",
            "mach",
            "error_estimate"
        ]
    );
    // Never flattering against a converged run (N = M = 24, 40 modes: 137.2571395 m/s).
    let e = f["error_estimate"].as_f64().unwrap();
    let converged = 137.257_139_5;
    let err = (f["speed"].as_f64().unwrap() - converged).abs() / converged;
    assert!(e >= err && e < 1e-5, "estimate {e:e}, error {err:e}");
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

/// The first line starting with `prefix`.
fn line<'a>(text: &'a str, prefix: &str) -> &'a str {
    text.lines()
        .find(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no line {prefix:?} in\n{text}"))
}

#[test]
fn table_lists_the_instabilities_first_with_units() {
    let out = stdout(&wingmodes(&["flutter", "models/goland_wing.yaml"]));
    assert!(out.starts_with("model: Goland wing"));
    let f = line(&out, "flutter (p-k):");
    // `docs/reference-cases.md` §"Goland wing", with its unit and its error estimate.
    assert!(f.starts_with("flutter (p-k): 137.2573 m/s ± "), "{f}");
    assert!(
        f.contains("at 70.0728 rad/s (11.1524 Hz), k = 0.46682"),
        "{f}"
    );
    assert!(
        out.contains("               branch 2 T 15.25 Hz\n"),
        "{out}"
    );
    assert!(line(&out, "k-method:").starts_with("k-method:      137.2573 m/s"));
    assert_eq!(
        line(&out, "divergence:"),
        "divergence:    252.665 m/s (dynamic pressure 39101.7 Pa)"
    );
    assert!(line(&out, "aero:").contains("density 1.225 kg/m³"));
    assert!(out.contains("\ninstabilities:\n  flutter     137.2573 m/s at 70.0728 rad/s"));
    assert!(out.contains("\n  divergence  252.6648 m/s, q = 39101.7 Pa, branch 1 B 7.664 Hz\n"));
    // The V-g table in blocks of three branches, a row per speed in each.
    let blocks: Vec<&str> = out.split("\nV-g, branches ").skip(1).collect();
    assert_eq!(blocks.len(), 3);
    for (i, b) in blocks.iter().enumerate() {
        let rows: Vec<&str> = b.lines().skip(3).take_while(|l| l.contains('|')).collect();
        assert_eq!(rows.len(), 200, "block {i}");
        let cols = if i < 2 { 3 } else { 2 };
        assert!(rows.iter().all(|r| r.matches('|').count() == cols));
    }
    assert!(blocks[0].starts_with("1-3 of 8:"));
    assert!(out.contains("speed in m/s"));
    let free = stdout(&wingmodes(&[
        "flutter",
        "models/goland_wing.yaml",
        "--case",
        "antisymmetric",
    ]));
    assert!(
        line(&free, "divergence:").contains("1 rigid-body mode(s)"),
        "{free}"
    );
    assert!(!free.contains("k-method:"));
    assert!(free.contains("1 roll"));
}

#[test]
fn every_line_fits_80_columns_in_every_case_and_unit_system() {
    let dir = tempfile::tempdir().unwrap();
    // The transport wing with aero data, in in-lb-s.
    let mut t = transport_with_aero();
    t.aero.as_mut().unwrap().speed_points = Some(20);
    let tp = dir.path().join("transport.yaml");
    std::fs::write(&tp, t.to_yaml()).unwrap();
    for (path, units) in [
        (model_path("goland_wing.yaml"), ["m/s", "kg/m³"]),
        (tp, ["in/s", "lb·s²/in⁴"]),
    ] {
        for case in ["cantilever", "symmetric", "antisymmetric"] {
            let out = stdout(&wingmodes(&[
                "flutter",
                path.to_str().unwrap(),
                "--case",
                case,
            ]));
            for l in out.lines() {
                assert!(
                    l.chars().count() <= 80,
                    "{case}: {} columns: {l}",
                    l.chars().count()
                );
            }
            for u in units {
                assert!(out.contains(u), "{case}: no {u}");
            }
        }
    }
}

#[test]
fn unstable_from_rest_is_never_none() {
    let text = std::fs::read_to_string(model_path("goland_wing.yaml"))
        .unwrap()
        .replace("sweep_deg: 0", "sweep_deg: -80");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("forward.yaml");
    std::fs::write(&path, text).unwrap();
    let out = stdout(&wingmodes(&["flutter", path.to_str().unwrap()]));
    let f = line(&out, "flutter (p-k):");
    assert!(f.contains("unstable from rest, branch 1 B 7.664 Hz"), "{f}");
    assert!(!f.contains("none"), "{f}");
    let free = stdout(&wingmodes(&[
        "flutter",
        "models/goland_wing.yaml",
        "--case",
        "symmetric",
        "--json",
    ]));
    let v: serde_json::Value = serde_json::from_str(free.trim()).unwrap();
    let first = &v["instabilities"][0];
    assert_eq!(first["kind"], "static");
    assert_eq!(first["mode"], "pitch");
    assert_eq!(first["unstable_from_rest"], true);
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
