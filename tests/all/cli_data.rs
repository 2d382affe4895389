//! The data commands and the messages of issue 19 on the real binary: `import` (decks and
//! tables), `export` (bdf, csv), `solve --csv`, `--shapes --csv`, `--sensitivities` as a
//! table, the mass summary, clap's suggestions, rule errors with their line and column, and
//! `compare` across unit systems.

#![cfg(all(feature = "tui", unix))]

use std::process::{Command, Output};

use crate::common::model;

fn binary() -> std::path::PathBuf {
    std::env::var_os("WINGMODES_TEST_BIN")
        .map(Into::into)
        .unwrap_or_else(|| env!("CARGO_BIN_EXE_wingmodes").into())
}

fn run(args: &[&str]) -> Output {
    Command::new(binary())
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run wingmodes")
}

fn ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout.clone()).unwrap()
}

/// One line on standard error, the exit status, the parts.
#[track_caller]
fn refused(o: &Output, code: i32, parts: &[&str]) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(code), "{err}");
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    for p in parts {
        assert!(err.contains(p), "{err:?} should contain {p:?}");
    }
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("wingmodes-cli-data-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn clap_suggests_the_subcommand_and_the_flag() {
    refused(
        &run(&["slove", "models/stick_model.yaml"]),
        2,
        &[
            "unknown subcommand 'slove'",
            "a similar subcommand exists: 'solve'",
        ],
    );
    refused(
        &run(&["solve", "models/stick_model.yaml", "--jsn"]),
        2,
        &[
            "unexpected argument '--jsn'",
            "a similar argument exists: '--json'",
        ],
    );
    // a word near no subcommand is still the workbench's model, which does not exist
    refused(&run(&["zzzzzz"]), 1, &["zzzzzz: cannot open: no such file"]);
}

#[test]
fn rule_errors_carry_the_line_and_column() {
    let p = tmp("bad.yaml");
    std::fs::write(
        &p,
        "name: t\nsemispan: 1\nstations:\n  - { x: 0, m: 1, me: 0, Im: 1, EI: -1, GJ: 1 }\n  - { x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n",
    )
    .unwrap();
    refused(
        &run(&["solve", p.to_str().unwrap()]),
        1,
        &["stations[0].EI: must be > 0 (got -1) at line 4 column 37"],
    );
}

#[test]
fn compare_warns_when_matched_modes_are_flagged() {
    // the transport wing's modes above 15 have shapes the reference does not confirm (!)
    let o = run(&[
        "compare",
        "models/transport_wing.yaml",
        "models/transport_wing_heavy_engine.yaml",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&ok(&o)).unwrap();
    let w = v["warnings"][0].as_str().unwrap_or_default();
    assert!(w.contains("are matched") && w.contains("flagged !"), "{v}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
}

#[test]
fn compare_refuses_other_units() {
    refused(
        &run(&[
            "compare",
            "models/goland_wing.yaml",
            "models/naca_tn1747_swept.yaml",
        ]),
        1,
        &[
            "the baseline is in SI (m, kg, s), the model in in-lb-s",
            "different unit systems",
        ],
    );
}

#[test]
fn compare_takes_standard_input_for_one_model_only() {
    refused(
        &run(&["compare", "-", "-"]),
        2,
        &["both -", "standard input holds one model"],
    );
}

#[test]
fn import_needs_units_and_reads_decks_and_tables() {
    refused(
        &run(&["import", "tests/all/decks/stick_small.bdf"]),
        2,
        &["import needs --units", "none is guessed"],
    );
    let o = run(&[
        "import",
        "tests/all/decks/stick_small.bdf",
        "--units",
        "in-lb-s",
    ]);
    let yaml = ok(&o);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("imported tests/all/decks/stick_small.bdf: semispan 500, sweep 30 deg, 10 stations, 6 point masses, fuselage, symmetric case"), "{err}");
    assert!(err.contains("ignored: in-plane bending"), "{err}");
    let m = wingmodes::Model::from_yaml_str(&yaml, "out").unwrap();
    assert_eq!(m.units, "in-lb-s");
    // the transport wing's table, columns shuffled, as CSV: the YAML's stations
    let t = model("transport_wing.yaml");
    let csv = ok(&run(&[
        "export",
        "models/transport_wing.yaml",
        "--format",
        "csv",
    ]));
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let order = [5, 3, 0, 4, 1, 2];
    let mut shuffled = order.iter().map(|&k| head[k]).collect::<Vec<_>>().join(",");
    shuffled.push('\n');
    for l in lines {
        let c: Vec<&str> = l.split(',').collect();
        shuffled.push_str(&order.iter().map(|&k| c[k]).collect::<Vec<_>>().join(","));
        shuffled.push('\n');
    }
    let p = tmp("transport.csv");
    std::fs::write(&p, &shuffled).unwrap();
    let yaml = ok(&run(&[
        "import",
        p.to_str().unwrap(),
        "--units",
        "in-lb-s",
        "--semispan",
        "600",
        "--sweep",
        "25",
    ]));
    let m = wingmodes::Model::from_yaml_str(&yaml, "out").unwrap();
    assert_eq!(m.stations, t.stations);
    assert_eq!((m.semispan, m.sweep_deg), (600.0, 25.0));
    // as TSV, too
    let p = tmp("transport.tsv");
    std::fs::write(&p, shuffled.replace(',', "\t")).unwrap();
    let yaml = ok(&run(&[
        "import",
        p.to_str().unwrap(),
        "--units",
        "in-lb-s",
        "--semispan",
        "600",
    ]));
    assert_eq!(
        wingmodes::Model::from_yaml_str(&yaml, "out")
            .unwrap()
            .stations,
        t.stations
    );
    // an unknown column by name, a table without --semispan
    let p = tmp("bad.csv");
    std::fs::write(&p, "x,m,me,Im,EI,GJ,Iy\n0,1,0,1,1,1,2\n1,1,0,1,1,1,2\n").unwrap();
    refused(
        &run(&[
            "import",
            p.to_str().unwrap(),
            "--units",
            "SI",
            "--semispan",
            "1",
        ]),
        1,
        &["bad.csv:1: column 7 'Iy' is not a station quantity"],
    );
    refused(
        &run(&["import", p.to_str().unwrap(), "--units", "SI"]),
        2,
        &["a table needs --semispan"],
    );
    // a deck on standard input
    let deck = std::fs::read_to_string("tests/all/decks/stick_free.bdf").unwrap();
    let mut child = Command::new(binary())
        .args(["import", "-", "--units", "in-lb-s"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write as _;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(deck.as_bytes())
        .unwrap();
    let o = child.wait_with_output().unwrap();
    let m = wingmodes::Model::from_yaml_str(&ok(&o), "out").unwrap();
    assert_eq!(m.point_masses.len(), 6);
    // -o never replaces a file without --force
    let out = tmp("out.yaml");
    let _ = std::fs::remove_file(&out);
    let args = [
        "import",
        "tests/all/decks/stick_free.bdf",
        "--units",
        "in-lb-s",
        "-o",
        out.to_str().unwrap(),
    ];
    let o = run(&args);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("imported") && err.contains("ignored:") && err.contains("wrote"),
        "{err}"
    );
    refused(&run(&args), 1, &["exists", "--force"]);
    // Not even with --force over the file the command reads; `-o -` is standard output.
    let model = tmp("self.yaml");
    std::fs::copy("models/goland_wing.yaml", &model).unwrap();
    let m = model.to_str().unwrap();
    let table = tmp("self.csv");
    let t = table.to_str().unwrap();
    ok(&run(&["export", m, "--format", "csv", "-o", t, "--force"]));
    let csv_before = std::fs::read_to_string(&table).unwrap();
    for args in [
        vec!["export", m, "--format", "csv", "-o", m, "--force"],
        vec![
            "import",
            t,
            "--units",
            "SI",
            "--semispan",
            "6",
            "-o",
            t,
            "--force",
        ],
    ] {
        refused(&run(&args), 1, &["is the file this command reads"]);
    }
    assert_eq!(std::fs::read_to_string(&table).unwrap(), csv_before);
    assert_eq!(
        std::fs::read_to_string(&model).unwrap(),
        std::fs::read_to_string("models/goland_wing.yaml").unwrap()
    );
    let csv = ok(&run(&["export", m, "--format", "csv", "-o", "-"]));
    assert!(csv.starts_with("x,m,me,Im,EI,GJ,chord,ea\n"), "{csv}");
}

#[test]
fn solve_prints_the_mass_summary_shapes_as_csv_and_sensitivity_tables() {
    let text = ok(&run(&["solve", "models/naca_tn1747_swept.yaml"]));
    // the paper's airplane: wing m L = 5, fuselage 15; pitch = IFP + m L^3/3 sin^2 + Im L cos^2
    assert!(
        text.contains("mass: wing 5 (5 distributed, 0 in point masses), fuselage 15, total 20"),
        "{text}"
    );
    let l: f64 = 200.0;
    let pitch = 4e5 + 0.025 * l.powi(3) / 3.0 * 0.5 + 16.0 * l * 0.5;
    assert!(
        text.contains(&format!(
            "pitch (about Y) {}",
            wingmodes::report::sig(pitch, 6)
        )),
        "{pitch} {text}"
    );
    let json: serde_json::Value = serde_json::from_str(&ok(&run(&[
        "solve",
        "models/naca_tn1747_swept.yaml",
        "--json",
    ])))
    .unwrap();
    assert!(
        (json["mass_properties"]["pitch_inertia"].as_f64().unwrap() - pitch).abs() < 1e-9 * pitch
    );
    // every mode at every station position (the stick model: 6 positions, steps counted once)
    let csv = ok(&run(&[
        "solve",
        "models/stick_model.yaml",
        "--shapes",
        "--csv",
    ]));
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows[0], "mode,frequency_hz,rigid,xi,y,phi");
    let modes = ok(&run(&["solve", "models/stick_model.yaml", "--csv"]))
        .lines()
        .count()
        - 1;
    assert_eq!(rows.len() - 1, modes * 6);
    // the root of a symmetric free airplane moves; the cantilever root does not
    let c = ok(&run(&[
        "solve",
        "models/uniform_cantilever.yaml",
        "--shapes",
        "--csv",
    ]));
    for r in c
        .lines()
        .skip(1)
        .filter(|r| r.split(',').nth(3) == Some("0"))
    {
        let v: Vec<f64> = r.split(',').skip(4).map(|x| x.parse().unwrap()).collect();
        assert!(v.iter().all(|x| x.abs() < 1e-12), "{r}");
    }
    // sensitivities without --json: a table per elastic mode whose sums are +1/2 and -1/2
    let t = ok(&run(&[
        "solve",
        "models/transport_wing.yaml",
        "--sensitivities",
    ]));
    assert!(
        t.contains("sensitivities (p/f)(df/dp) of mode 3 (2.00323 Hz):"),
        "{t}"
    );
    assert!(t.contains("sums: stiffness +0.5000, mass -0.5000"), "{t}");
    refused(
        &run(&["solve", "models/stick_model.yaml", "--json", "--csv"]),
        2,
        &["cannot be used with"],
    );
}

#[test]
fn exported_decks_and_tables_import_back() {
    for name in ["stick_model.yaml", "goland_wing.yaml"] {
        let m = model(name);
        let deck = tmp(&format!("{name}.bdf"));
        let src = format!("models/{name}");
        assert!(
            run(&[
                "export",
                &src,
                "--format",
                "bdf",
                "-o",
                deck.to_str().unwrap(),
                "--force"
            ])
            .status
            .success()
        );
        let yaml = ok(&run(&[
            "import",
            deck.to_str().unwrap(),
            "--units",
            &m.units,
        ]));
        let back = wingmodes::Model::from_yaml_str(&yaml, "back").unwrap();
        assert_eq!(back.stations.len(), m.stations.len());
        assert_eq!(back.name, m.name);
    }
}
