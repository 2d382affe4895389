//! The command line end to end: the real binary, its JSON parsed and checked, its CSV parsed,
//! and its errors.

#![cfg(all(feature = "tui", unix))]

use std::io::Write;
use std::process::{Command, Output, Stdio};

use crate::common::*;
use wingmodes::{Case, Coupling};

/// The binary under test: this build's, or `WINGMODES_TEST_BIN` (to show that a test fails on
/// an older build).
fn binary() -> std::path::PathBuf {
    std::env::var_os("WINGMODES_TEST_BIN")
        .map(Into::into)
        .unwrap_or_else(|| env!("CARGO_BIN_EXE_wingmodes").into())
}

fn wingmodes(args: &[&str]) -> Output {
    Command::new(binary())
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run wingmodes")
}

fn with_stdin(args: &[&str], input: &str) -> Output {
    let mut child = Command::new(binary())
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

fn stdout(o: &Output) -> String {
    assert!(
        o.status.success(),
        "failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout.clone()).unwrap()
}

/// A failure: non-zero exit, nothing on stdout, one line on stderr containing `parts`.
#[track_caller]
fn fails(o: &Output, parts: &[&str]) {
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert!(err.starts_with("wingmodes: "), "{err}");
    for p in parts {
        assert!(err.contains(p), "{err:?} should contain {p:?}");
    }
    assert!(o.stdout.is_empty());
}

fn hz_of(v: &serde_json::Value) -> Vec<(f64, bool)> {
    v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| {
            (
                m["frequency_hz"].as_f64().unwrap(),
                m["rigid"].as_bool().unwrap(),
            )
        })
        .collect()
}

#[test]
fn solve_json_reproduces_reference_section_2() {
    let out = stdout(&wingmodes(&[
        "solve",
        "models/naca_tn1747_swept.yaml",
        "--json",
    ]));
    let v: serde_json::Value = serde_json::from_str(out.trim()).expect("exactly one JSON object");
    assert_eq!(v["model"], "NACA TN 1747 swept-wing example");
    assert_eq!(v["units"], "in-lb-s");
    assert_eq!(v["case"], "symmetric");
    assert_eq!(v["coupling"], "coupled");
    assert_eq!(v["bending_modes"], 12);
    assert_eq!(v["torsion_modes"], 12);
    let modes = hz_of(&v);
    assert_eq!(modes.len(), 26, "every eigenvalue");
    assert!(modes.windows(2).all(|w| w[0].0 <= w[1].0), "ascending");
    assert_eq!(modes.iter().filter(|m| m.1).count(), 2);
    assert!(modes[..2].iter().all(|m| m.1 && m.0 == 0.0));
    let elastic: Vec<f64> = modes.iter().filter(|m| !m.1).map(|m| m.0).collect();
    assert_row(
        &elastic,
        &[8.64871, 25.0489, 51.1264, 75.0164],
        1e-5,
        "symmetric exact",
    );
    for (i, m) in v["modes"].as_array().unwrap().iter().enumerate() {
        assert_eq!(m["n"], i + 1);
        let w = m["omega_rad_s"].as_f64().unwrap();
        assert_rel(
            w / (2.0 * std::f64::consts::PI) + 1e-300,
            m["frequency_hz"].as_f64().unwrap() + 1e-300,
            1e-12,
            "Hz",
        );
    }

    let out = stdout(&wingmodes(&[
        "solve",
        "models/naca_tn1747_swept.yaml",
        "--json",
        "--case",
        "antisymmetric",
        "--bending-modes",
        "2",
        "--torsion-modes",
        "1",
    ]));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let elastic: Vec<f64> = hz_of(&v).iter().filter(|m| !m.1).map(|m| m.0).collect();
    assert_row(
        &elastic,
        &[14.6493, 26.8316, 51.7482],
        1e-5,
        "antisymmetric (ā0,a1,a2,b1)",
    );
}

#[test]
fn solve_shapes_adds_101_points_per_mode() {
    let out = stdout(&wingmodes(&[
        "solve",
        "models/naca_tn1747_swept.yaml",
        "--json",
        "--shapes",
        "--case",
        "cantilever",
        "--bending-modes",
        "4",
        "--torsion-modes",
        "4",
    ]));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for m in v["modes"].as_array().unwrap() {
        let s = &m["shape"];
        for k in ["x", "y", "phi"] {
            assert_eq!(s[k].as_array().unwrap().len(), 101);
        }
        // Clamped root.
        assert!(s["y"][0].as_f64().unwrap().abs() < 1e-12);
        assert!(s["phi"][0].as_f64().unwrap().abs() < 1e-12);
    }
    // The first cantilever mode is bending with no node; the second is torsion, tip twist > 0.
    let m1 = &v["modes"][0]["shape"];
    assert!(m1["y"][100].as_f64().unwrap() > 0.0);
    let m2 = &v["modes"][1]["shape"];
    assert!(m2["phi"][100].as_f64().unwrap() > 0.0);
}

#[test]
fn solve_table_has_one_row_per_mode() {
    let rows = |extra: &[&str]| {
        let mut args = vec!["solve", "models/transport_wing.yaml"];
        args.extend(extra);
        let out = stdout(&wingmodes(&args));
        assert!(out.contains("generic transport wing with engine"));
        out.lines()
            .filter(|l| {
                l.split_whitespace()
                    .next()
                    .is_some_and(|w| w.parse::<usize>().is_ok())
            })
            .count()
    };
    // symmetric: a0, a1..a10, b0, b1..b8
    assert_eq!(rows(&["--basis", "cantilever"]), 1 + 10 + 1 + 8);
    // enriched (the default, for the engine): a force at the engine and at the nine interior
    // stations where the slope of EI changes; a torque at the engine and nine distributed
    // torques at the kinks of GJ.
    assert_eq!(rows(&[]), 1 + 10 + 10 + 1 + 8 + 10);
}

#[test]
fn sweep_csv_changes_sign_at_the_frequencies() {
    let json = stdout(&wingmodes(&[
        "solve",
        "models/transport_wing.yaml",
        "--json",
    ]));
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let elastic: Vec<f64> = hz_of(&v).iter().filter(|m| !m.1).map(|m| m.0).collect();
    for method in ["tridiagonal", "lu"] {
        let o = wingmodes(&[
            "sweep",
            "models/transport_wing.yaml",
            "--omega-max",
            "120",
            "--points",
            "600",
            "--method",
            method,
        ]);
        let csv = stdout(&o);
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some("omega_rad_s,frequency_hz,det"));
        let rows: Vec<(f64, f64, f64)> = lines
            .map(|l| {
                let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
                (f[0], f[1], f[2])
            })
            .collect();
        assert_eq!(rows.len(), 600);
        assert_rel(rows.last().unwrap().0, 120.0, 1e-12, "omega_max");
        let changes: Vec<(f64, f64)> = rows
            .windows(2)
            .filter(|w| w[0].2.signum() != w[1].2.signum())
            .map(|w| (w[0].1, w[1].1))
            .collect();
        let inside: Vec<f64> = elastic
            .iter()
            .cloned()
            .filter(|&f| f < 120.0 / (2.0 * std::f64::consts::PI))
            .collect();
        assert_eq!(changes.len(), inside.len(), "{method}");
        for ((a, b), f) in changes.iter().zip(&inside) {
            assert!(a < f && f <= b, "{method}: {f} Hz not in ({a}, {b}]");
        }
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(&format!("{} roots", inside.len())), "{err}");
    }
}

#[test]
fn model_from_standard_input() {
    let text = std::fs::read_to_string(model_path("uniform_cantilever.yaml")).unwrap();
    let out = stdout(&with_stdin(
        &["solve", "-", "--json", "--coupling", "bending"],
        &text,
    ));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_rel(
        v["modes"][0]["omega_rad_s"].as_f64().unwrap(),
        3.51602,
        1e-5,
        "stdin model",
    );
    fails(
        &with_stdin(&["solve", "-"], "name: [oops"),
        &["<stdin>", "line"],
    );
}

#[test]
fn errors_are_one_line_and_non_zero() {
    fails(
        &wingmodes(&["solve", "no/such/model.yaml"]),
        &["no/such/model.yaml", "no such file"],
    );
    fails(
        &wingmodes(&[
            "solve",
            "models/naca_tn1747_swept.yaml",
            "--bending-modes",
            "41",
        ]),
        &["--bending-modes", "at most 40"],
    );
    fails(
        &wingmodes(&[
            "solve",
            "models/naca_tn1747_swept.yaml",
            "--coupling",
            "torsion",
        ]),
        &["sweep_deg = 0"],
    );
    fails(
        &wingmodes(&[
            "sweep",
            "models/naca_tn1747_swept.yaml",
            "--omega-max",
            "-3",
        ]),
        &["--omega-max"],
    );
    fails(
        &wingmodes(&["sweep", "models/naca_tn1747_swept.yaml", "--points", "1"]),
        &["--points"],
    );
    fails(&wingmodes(&["solve", "models"]), &["models", "directory"]);
}

#[test]
fn verify_compares_ritz_with_exact() {
    let out = stdout(&wingmodes(&[
        "verify",
        "models/naca_tn1747_swept.yaml",
        "--json",
    ]));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["reference"], "exact");
    assert_eq!(v["basis"], "cantilever");
    let modes = v["modes"].as_array().unwrap();
    let elastic: Vec<&serde_json::Value> = modes.iter().filter(|m| m["rigid"] == false).collect();
    let exact: Vec<f64> = elastic
        .iter()
        .take(4)
        .map(|m| m["reference_hz"].as_f64().unwrap())
        .collect();
    assert_row(
        &exact,
        &[8.64871, 25.0489, 51.1264, 75.0164],
        1e-5,
        "verify reference_hz",
    );
    for m in elastic.iter().take(4) {
        let e = m["rel_error"].as_f64().unwrap();
        assert!((0.0..1e-6).contains(&e), "N = M = 12 error {e}");
    }
    let table = stdout(&wingmodes(&[
        "verify",
        "models/naca_tn1747_swept.yaml",
        "--case",
        "cantilever",
    ]));
    assert!(table.contains("boundary determinant"), "{table}");
    assert!(table.contains("7.91381"), "{table}");
    // A cantilever is not "a uniform wing on a rigid fuselage".
    assert!(table.contains("uniform cantilever"), "{table}");
    assert!(!table.contains("fuselage"), "{table}");
}

#[test]
fn verify_outside_exact_families_uses_the_finite_element_reference() {
    let o = wingmodes(&["verify", "models/transport_wing.yaml"]);
    let out = stdout(&o);
    assert!(out.contains("reference: finite element"), "{out}");
    assert!(out.contains("not uniform"), "{out}");
    for col in ["Ritz Hz", "reference Hz", "rel diff", "MAC"] {
        assert!(out.contains(col), "{col}: {out}");
    }
    let v: serde_json::Value = serde_json::from_str(&stdout(&wingmodes(&[
        "verify",
        "models/transport_wing.yaml",
        "--json",
    ])))
    .unwrap();
    assert_eq!(v["reference"], "finite-element");
    assert_eq!(v["basis"], "enriched");
    assert!(
        v["no_exact_because"]
            .as_str()
            .unwrap()
            .contains("not uniform")
    );
    let elastic: Vec<&serde_json::Value> = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| m["rigid"] == false)
        .collect();
    // The first eight are compared: Ritz lies above the reference, within 1e-4 for the first
    // four at N = 10, M = 8 (enriched), and the shapes agree.
    for (k, m) in elastic.iter().take(8).enumerate() {
        let rel = m["rel_error"].as_f64().unwrap();
        let ritz = m["frequency_hz"].as_f64().unwrap();
        let reference = m["reference_hz"].as_f64().unwrap();
        assert_rel(
            ritz,
            reference * (1.0 + rel),
            1e-12,
            "rel_error is (Ritz - ref)/ref",
        );
        assert!(
            rel > -1e-10,
            "mode {}: Ritz below the reference ({rel})",
            k + 1
        );
        if k < 4 {
            assert!(rel < 1e-4, "mode {}: {rel}", k + 1);
        }
        assert_eq!(m["shapes_agree"], true, "mode {}", k + 1);
    }
    assert!(elastic[8]["reference_hz"].is_null());
}

#[test]
fn converge_shows_monotone_rows_and_refuses_bad_term_counts() {
    let out = stdout(&wingmodes(&[
        "converge",
        "models/naca_tn1747_swept.yaml",
        "--max-terms",
        "8",
        "--json",
    ]));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(
        rows.iter()
            .map(|r| r["terms"].as_u64().unwrap())
            .collect::<Vec<_>>(),
        [2, 4, 6, 8]
    );
    for w in rows.windows(2) {
        let (a, b) = (
            w[0]["hz"].as_array().unwrap(),
            w[1]["hz"].as_array().unwrap(),
        );
        assert_eq!(a.len(), 4);
        for (x, y) in a.iter().zip(b) {
            assert!(y.as_f64().unwrap() <= x.as_f64().unwrap());
        }
    }
    assert_rel(
        v["exact_hz"][0].as_f64().unwrap(),
        8.64871,
        1e-5,
        "exact row",
    );
    fails(
        &wingmodes(&[
            "converge",
            "models/naca_tn1747_swept.yaml",
            "--max-terms",
            "41",
        ]),
        &["--max-terms", "between 2 and 40"],
    );
    fails(
        &wingmodes(&[
            "converge",
            "models/naca_tn1747_swept.yaml",
            "--max-terms",
            "1",
        ]),
        &["--max-terms"],
    );
}

#[test]
fn a_reader_that_goes_away_early_is_not_a_crash() {
    // `wingmodes sweep ... | head -1`: the pipe closes after the first line.
    let mut child = Command::new(binary())
        .args(["sweep", "models/transport_wing.yaml", "--points", "100000"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut out = child.stdout.take().unwrap();
    let mut first = [0u8; 16];
    std::io::Read::read_exact(&mut out, &mut first).unwrap();
    assert_eq!(&first, b"omega_rad_s,freq");
    drop(out);
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn converge_holds_the_count_it_is_given_and_steps_the_other() {
    let model = paper_airplane(45.0);
    for (flag, held, varied) in [
        ("--bending-modes", "bending_modes", "torsion_modes"),
        ("--torsion-modes", "torsion_modes", "bending_modes"),
    ] {
        let out = stdout(&wingmodes(&[
            "converge",
            "models/naca_tn1747_swept.yaml",
            flag,
            "3",
            "--max-terms",
            "6",
            "--json",
        ]));
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["varied"], serde_json::json!([varied]), "{flag}");
        assert_eq!(v["fixed"][held], 3, "{flag}");
        let rows = v["rows"].as_array().unwrap();
        let terms: Vec<u64> = rows.iter().map(|r| r["terms"].as_u64().unwrap()).collect();
        assert_eq!(terms, [2, 4, 6]);
        for r in rows {
            let t = r["terms"].as_u64().unwrap() as usize;
            let (n, m) = if held == "bending_modes" {
                (3, t)
            } else {
                (t, 3)
            };
            let want = elastic_hz(&run(&model, Case::Symmetric, Coupling::Coupled, n, m));
            let got: Vec<f64> = r["hz"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            assert_row(
                &got,
                &want[..got.len()],
                1e-12,
                &format!("{flag} N={n} M={m}"),
            );
        }
    }
    let table = stdout(&wingmodes(&[
        "converge",
        "models/naca_tn1747_swept.yaml",
        "--bending-modes",
        "3",
        "--max-terms",
        "6",
    ]));
    assert!(table.contains("N = 3, M = 2..6"), "{table}");
    assert!(
        table.lines().any(|l| l.trim_start().starts_with("M ")),
        "{table}"
    );
    let both = stdout(&wingmodes(&[
        "converge",
        "models/naca_tn1747_swept.yaml",
        "--max-terms",
        "4",
        "--json",
    ]));
    let v: serde_json::Value = serde_json::from_str(&both).unwrap();
    assert_eq!(
        v["varied"],
        serde_json::json!(["bending_modes", "torsion_modes"])
    );
}

#[test]
fn converge_with_both_counts_given_says_nothing_would_vary() {
    fails(
        &wingmodes(&[
            "converge",
            "models/naca_tn1747_swept.yaml",
            "--bending-modes",
            "4",
            "--torsion-modes",
            "4",
        ]),
        &["--bending-modes", "--torsion-modes", "nothing to vary"],
    );
}

#[test]
fn setting_errors_name_the_flag_they_came_from() {
    fails(
        &wingmodes(&[
            "solve",
            "models/naca_tn1747_swept.yaml",
            "--torsion-modes",
            "41",
        ]),
        &["--torsion-modes: must be at most 40 (got 41)"],
    );
    fails(
        &wingmodes(&["sweep", "models/naca_tn1747_swept.yaml", "--points", "1"]),
        &["--points: must be between 2 and 1000000 (got 1)"],
    );
    fails(
        &wingmodes(&[
            "sweep",
            "models/naca_tn1747_swept.yaml",
            "--omega-max",
            "-3",
        ]),
        &["--omega-max: must be a finite number > 0 (got -3)"],
    );
}

/// Run with a generous limit: a hang fails the test (this is not a measurement).
fn within(secs: u64, mut cmd: Command) -> Output {
    let mut child = cmd
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(secs);
    while child.try_wait().unwrap().is_none() {
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            panic!("still running after {secs} s: it hangs");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// A usage error: exit status 2, one line that points to --help.
#[track_caller]
fn usage(o: &Output, parts: &[&str]) {
    fails(o, parts);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    assert!(
        String::from_utf8_lossy(&o.stderr)
            .trim_end()
            .ends_with("(see wingmodes --help)"),
        "{o:?}"
    );
}

#[test]
fn usage_errors_are_one_line_with_exit_status_2() {
    let m = "models/naca_tn1747_swept.yaml";
    // On main these were 3 to 7 lines of clap's usage text.
    usage(
        &wingmodes(&["solve", m, "--bending-modes", "-1"]),
        &["unexpected argument '-1'"],
    );
    usage(
        &wingmodes(&["sweep", m, "--points", "1e9"]),
        &["invalid value '1e9' for '--points"],
    );
    usage(&wingmodes(&["solve"]), &["required", "<MODEL>"]);
    usage(
        &wingmodes(&["solve", m, "--no-such-flag"]),
        &["--no-such-flag"],
    );
    usage(
        &wingmodes(&["solve", m, "--case", "sideways"]),
        &["sideways"],
    );
    // Values out of range are usage errors too.
    usage(
        &wingmodes(&["solve", m, "--torsion-modes", "41"]),
        &["--torsion-modes: must be at most 40"],
    );
    usage(&wingmodes(&["render", m, "--size", "0x0"]), &["--size"]);
    usage(
        &wingmodes(&["converge", m, "--max-terms", "99"]),
        &["--max-terms"],
    );
    // Bad input is 1.
    let o = wingmodes(&["solve", "no/such.yaml"]);
    fails(&o, &["no such file"]);
    assert_eq!(o.status.code(), Some(1));
    // Help and version are not errors.
    let o = wingmodes(&["--help"]);
    assert!(o.status.success());
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(
        help.contains("Exit status:") && help.contains("129 SIGHUP"),
        "{help}"
    );
}

#[test]
fn the_issue_repros_on_the_command_line() {
    // A sweep below every root: no roots, exit 0, no NaN.
    let o = wingmodes(&[
        "sweep",
        "models/naca_tn1747_swept.yaml",
        "--omega-max",
        "1e-4",
    ]);
    let csv = stdout(&o);
    assert!(
        !csv.to_lowercase().contains("nan") && !csv.contains("inf"),
        "{csv}"
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.starts_with("# 0 roots"), "{err}");
    assert!(err.contains("Sturm count 0, 2 rigid"), "{err}");
    // A semispan of 1e-300: one line, exit 1, for every command.
    let text = std::fs::read_to_string(model_path("naca_tn1747_swept.yaml"))
        .unwrap()
        .replace("semispan: 200.0", "semispan: 1.0e-300");
    for cmd in ["solve", "sweep", "verify", "converge"] {
        fails(
            &with_stdin(&[cmd, "-"], &text),
            &["not finite in double precision"],
        );
    }
    // The soft torsion cantilever: 0.25 Hz first, not "rigid".
    let soft = "name: soft\nsemispan: 1\nstations:\n  - { x: 0, m: 1, me: 0, Im: 1, EI: 1.0e6, GJ: 1 }\n  - { x: 1, m: 1, me: 0, Im: 1, EI: 1.0e6, GJ: 1 }\nanalysis: { case: cantilever }\n";
    let v: serde_json::Value =
        serde_json::from_str(&stdout(&with_stdin(&["solve", "-", "--json"], soft))).unwrap();
    assert_eq!(v["rigid_modes"], 0);
    let hz: Vec<f64> = hz_of(&v).iter().map(|m| m.0).collect();
    assert_row(&hz, &[0.25, 0.75, 1.25], 1e-6, "soft cantilever");
}

#[test]
fn an_unused_spring_is_a_warning_and_verify_does_not_describe_it() {
    let text = std::fs::read_to_string(model_path("naca_tn1747_swept.yaml"))
        .unwrap()
        .replace(
            "analysis:",
            "suspension: { stiffness: 1.0e3, e: 0.0 }\nanalysis:",
        );
    // Symmetric: the spring acts, one rigid mode fewer, no warning.
    let o = with_stdin(&["solve", "-", "--json"], &text);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["rigid_modes"], 1);
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // Antisymmetric: not used, said on stderr and in the JSON.
    let o = with_stdin(&["solve", "-", "--json", "--case", "antisymmetric"], &text);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("warning: the suspension spring acts in the symmetric case only"),
        "{err}"
    );
    let w = v["warnings"].as_array().unwrap();
    assert!(w.iter().any(|w| {
        w.as_str()
            .unwrap()
            .contains("not used in the antisymmetric case")
    }));
    // verify antisymmetric: the spring is not used, so the exact solution applies and the
    // spring is not described.
    let o = with_stdin(&["verify", "-", "--case", "antisymmetric"], &text);
    let out = stdout(&o);
    assert!(out.contains("reference: exact"), "{out}");
    assert!(!out.contains("spring"), "{out}");
    // verify symmetric: the spring acts, no exact solution: the finite-element reference says
    // why.
    let out = stdout(&with_stdin(&["verify", "-"], &text));
    assert!(out.contains("reference: finite element"), "{out}");
    assert!(
        out.contains("suspension spring (it acts in the symmetric case)"),
        "{out}"
    );
}

#[test]
fn keys_may_start_with_a_hyphen() {
    let out = stdout(&wingmodes(&[
        "render",
        "models/naca_tn1747_swept.yaml",
        "--keys",
        "-j",
    ]));
    // `-` divided the root's m by 1.05 (0.025 → 0.02381); `j` moved on (and cleared the message).
    assert!(out.contains("23.81e-3"), "{out}");
}

#[test]
fn a_closed_standard_output_is_an_error() {
    // `solve … 1>&-`: on main the output was lost and the exit status 0.
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg("exec \"$0\" solve models/naca_tn1747_swept.yaml 1>&-")
        .arg(binary());
    let o = within(60, cmd);
    assert_eq!(o.status.code(), Some(1), "{o:?}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("standard output is closed"), "{err}");
    // Standard output to /dev/null (write-only) is fine.
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg("exec \"$0\" solve models/naca_tn1747_swept.yaml >/dev/null")
        .arg(binary());
    assert!(within(60, cmd).status.success());
}

#[test]
fn special_files_and_deep_nesting_fail_at_once_with_one_line() {
    // On main: /dev/zero grew past 4 GB, a FIFO without a writer blocked for ever, and the
    // 100,000-deep file took 40-49 s. The time measured now is in `docs/cli.md`; here a hang
    // fails after a generous minute.
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo.yaml");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
    let deep = dir.path().join("deep.yaml");
    std::fs::write(
        &deep,
        format!("name: {}{}\n", "[".repeat(100_000), "]".repeat(100_000)),
    )
    .unwrap();
    for (path, what) in [
        (
            "/dev/zero".to_string(),
            "is a character device, not a model file",
        ),
        (
            fifo.display().to_string(),
            "is a FIFO (named pipe), not a model file",
        ),
        (deep.display().to_string(), "nesting deeper than 64 levels"),
    ] {
        let mut cmd = Command::new(binary());
        cmd.args(["solve", &path]);
        let o = within(60, cmd);
        fails(&o, &[&path, what]);
        assert_eq!(o.status.code(), Some(1));
    }
    // Standard input is bounded too: an endless stream stops at the cap.
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg("exec \"$0\" solve - < /dev/zero")
        .arg(binary());
    let o = within(60, cmd);
    fails(&o, &["<stdin>", "more than the 16 MiB"]);
}

#[test]
fn every_output_names_its_basis_and_solve_estimates_each_mode() {
    for (model, basis) in [
        ("models/naca_tn1747_swept.yaml", "cantilever"),
        ("models/transport_wing.yaml", "enriched"),
        ("models/stick_model.yaml", "enriched"),
    ] {
        let table = stdout(&wingmodes(&["solve", model]));
        assert!(table.contains(&format!("{basis} basis")), "{table}");
        assert!(table.contains("est.error"), "{table}");
        let v: serde_json::Value =
            serde_json::from_str(&stdout(&wingmodes(&["solve", model, "--json"]))).unwrap();
        assert_eq!(v["basis"], basis);
        for m in v["modes"].as_array().unwrap() {
            let e = &m["error_estimate"];
            if m["rigid"] == true {
                assert!(e.is_null());
            } else {
                let e = e.as_f64().unwrap_or_else(|| panic!("{model}: {m}"));
                assert!(e >= 0.0 && e.is_finite());
            }
        }
        for cmd in ["verify", "converge"] {
            let v: serde_json::Value =
                serde_json::from_str(&stdout(&wingmodes(&[cmd, model, "--json"]))).unwrap();
            assert_eq!(v["basis"], basis, "{cmd} {model}");
        }
        let err = String::from_utf8_lossy(&wingmodes(&["sweep", model]).stderr).to_string();
        assert!(err.contains(&format!("{basis} basis")), "{err}");
    }
    // --basis overrides the default.
    let v: serde_json::Value = serde_json::from_str(&stdout(&wingmodes(&[
        "solve",
        "models/transport_wing.yaml",
        "--json",
        "--basis",
        "cantilever",
    ])))
    .unwrap();
    assert_eq!(v["basis"], "cantilever");
    let o = wingmodes(&["solve", "models/transport_wing.yaml", "--basis", "spline"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("expected cantilever or enriched"));
}

#[test]
fn sweep_output_is_short_and_finite_at_any_magnitude() {
    let m = "models/naca_tn1747_swept.yaml";
    // Roots of a very soft wing: significant figures, not "0.000000".
    let soft = "name: soft\nsemispan: 1\nstations:\n  - { x: 0, m: 1, me: 0, Im: 1, EI: 1.0e-14, GJ: 1.0e-14 }\n  - { x: 1, m: 1, me: 0, Im: 1, EI: 1.0e-14, GJ: 1.0e-14 }\nanalysis: { case: cantilever }\n";
    let o = with_stdin(
        &["sweep", "-", "--omega-max", "1e-6", "--points", "50"],
        soft,
    );
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(err.contains(": 2.500000e-8, "), "{err}");
    // No roots: no empty list.
    let o = wingmodes(&["sweep", m, "--omega-max", "1e-4"]);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(err.trim_end().ends_with("cantilever basis)"), "{err}");
    // A range whose square overflows (or underflows) is refused, never printed as inf.
    for w in ["1e308", "1e-320"] {
        let o = wingmodes(&["sweep", m, "--omega-max", w]);
        assert_eq!(o.status.code(), Some(2), "{o:?}");
        assert!(String::from_utf8_lossy(&o.stderr).contains("--omega-max: must lie between"));
    }
    // Every number of the CSV is short (shortest round trip), even near the top of the range.
    let csv = stdout(&wingmodes(&[
        "sweep",
        m,
        "--omega-max",
        "1e150",
        "--points",
        "5",
    ]));
    for line in csv.lines() {
        assert!(line.len() < 80 && !line.contains("inf"), "{line}");
    }
}

#[test]
fn control_characters_in_names_never_reach_the_terminal() {
    let text = "name: \"a\\u001b[2Jb\"\nsemispan: 1\nstations:\n  - { x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n  - { x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n";
    let out = stdout(&with_stdin(&["solve", "-"], text));
    assert!(!out.contains('\u{1b}'), "{out:?}");
    assert!(out.contains("model: a\\u{1b}[2Jb"), "{out}");
    // A file name with a newline: still one line.
    let o = wingmodes(&["solve", "no such\nfile.yaml"]);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(err.lines().count(), 1, "{err:?}");
}

#[test]
fn empty_input_and_a_workbench_without_a_terminal_say_so() {
    // An empty stream (or a closed standard input, which reads as empty) was "missing field
    // `name`".
    fails(
        &with_stdin(&["solve", "-"], "# only a comment\n\n"),
        &["<stdin>: is empty: no model in it"],
    );
    // The workbench with its output in a file: one line, exit 1, and no escape codes in the
    // file (they were written before the error).
    let o = wingmodes(&["models/naca_tn1747_swept.yaml"]);
    fails(&o, &["the workbench needs a terminal"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        o.stdout.is_empty(),
        "{:?}",
        String::from_utf8_lossy(&o.stdout)
    );
}

#[test]
fn a_model_that_never_solved_does_not_claim_a_last_good_solution() {
    // Pitch without inertia: the first solve fails, so there is no earlier solution to show.
    let text = "name: no pitch inertia\nsemispan: 1\nstations:\n  - { x: 0, m: 1, me: 0, Im: 0, EI: 1, GJ: 1 }\n  - { x: 1, m: 1, me: 0, Im: 0, EI: 1, GJ: 1 }\n";
    let out = stdout(&with_stdin(&["render", "-", "--size", "80x24"], text));
    assert!(out.contains("cannot solve"), "{out}");
    assert!(!out.contains("last good solution"), "{out}");
    assert!(out.contains("no solution to show"), "{out}");
}
