//! Every kind of bad input gets a one-line error that names the source, the field and what is
//! wrong; none panics, none gives a number.

use wingmodes::{Analysis, Case, Coupling, Model, solve};

const GOOD_STATIONS: &str = "stations:
  - { x: 0.0, m: 0.025, me: 0.0, Im: 16.0, EI: 8.0e9, GJ: 6.4e9 }
  - { x: 1.0, m: 0.025, me: 0.0, Im: 16.0, EI: 8.0e9, GJ: 6.4e9 }
";

fn with(stations: &str, extra: &str) -> String {
    format!("name: t\nsemispan: 200.0\nsweep_deg: 45.0\nstations:\n{stations}{extra}")
}

fn row(x: &str, m: &str, me: &str, im: &str, ei: &str, gj: &str) -> String {
    format!("  - {{ x: {x}, m: {m}, me: {me}, Im: {im}, EI: {ei}, GJ: {gj} }}\n")
}

fn ok_rows() -> String {
    row("0", "1", "0", "1", "1", "1") + &row("1", "1", "0", "1", "1", "1")
}

#[track_caller]
fn refused(text: &str, must_contain: &[&str]) -> String {
    let err = Model::from_yaml_str(text, "wing.yaml").expect_err("must be refused");
    let msg = err.to_string();
    assert!(!msg.contains('\n'), "one line: {msg}");
    assert!(msg.starts_with("wing.yaml: "), "names the file: {msg}");
    for s in must_contain {
        assert!(msg.contains(s), "{msg:?} should contain {s:?}");
    }
    msg
}

#[test]
fn the_good_base_is_accepted() {
    Model::from_yaml_str(&with(&ok_rows(), ""), "wing.yaml").unwrap();
    Model::from_yaml_str(&format!("name: t\nsemispan: 1\n{GOOD_STATIONS}"), "w").unwrap();
}

#[test]
fn malformed_yaml_names_line_and_column() {
    refused("name: [unclosed\nsemispan: 1\n", &["line"]);
    refused("name: t\n  semispan: : 1\n", &["line"]);
}

#[test]
fn unknown_and_missing_fields() {
    let msg = refused(
        &with(
            &(ok_rows() + "  - { x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1, foo: 2 }\n"),
            "",
        ),
        &["stations[2]", "unknown field `foo`", "line"],
    );
    assert!(msg.contains("expected one of"), "{msg}");
    refused(
        &with(&ok_rows(), "wingspan: 3\n"),
        &["unknown field `wingspan`"],
    );
    refused(
        &with("  - { x: 0, m: 1, me: 0, Im: 1, EI: 1 }\n", ""),
        &["stations[0]", "missing field `GJ`"],
    );
    refused("name: t\nstations: []\n", &["missing field `semispan`"]);
    refused(
        &with(&ok_rows(), "fuselage: { mass: 1, ee: 2 }\n"),
        &["fuselage", "unknown field `ee`"],
    );
}

#[test]
fn station_table_rules() {
    refused(
        &with(&row("0", "1", "0", "1", "1", "1"), ""),
        &["stations", "at least 2 rows"],
    );
    refused(&with("", ""), &["stations"]);
    let three = row("0", "1", "0", "1", "1", "1")
        + &row("0.5", "1", "0", "1", "1", "1")
        + &row("0.4", "1", "0", "1", "1", "1")
        + &row("1", "1", "0", "1", "1", "1");
    refused(&with(&three, ""), &["stations[2].x", "must not decrease"]);
    let triple = row("0", "1", "0", "1", "1", "1")
        + &row("0.5", "1", "0", "1", "1", "1")
        + &row("0.5", "2", "0", "1", "1", "1")
        + &row("0.5", "3", "0", "1", "1", "1")
        + &row("1", "1", "0", "1", "1", "1");
    refused(&with(&triple, ""), &["stations[3].x", "at most two rows"]);
    let start = row("0.1", "1", "0", "1", "1", "1") + &row("1", "1", "0", "1", "1", "1");
    refused(&with(&start, ""), &["stations[0].x", "x = 0"]);
    let end = row("0", "1", "0", "1", "1", "1") + &row("0.9", "1", "0", "1", "1", "1");
    refused(&with(&end, ""), &["stations[1].x", "x = 1"]);
}

#[test]
fn property_signs() {
    let r = |m, me, im, ei, gj| row("0", m, me, im, ei, gj) + &row("1", "1", "0", "1", "1", "1");
    refused(
        &with(&r("-1", "0", "1", "1", "1"), ""),
        &["stations[0].m", ">= 0"],
    );
    refused(
        &with(&r("1", "0", "-1", "1", "1"), ""),
        &["stations[0].Im", ">= 0"],
    );
    refused(
        &with(&r("1", "0", "1", "0", "1"), ""),
        &["stations[0].EI", "> 0"],
    );
    refused(
        &with(&r("1", "0", "1", "1", "-3"), ""),
        &["stations[0].GJ", "> 0"],
    );
    refused(
        &with(&r("1", "2", "1", "1", "1"), ""),
        &["stations[0].Im", "me^2/m"],
    );
    refused(
        &with(&r("0", "0.5", "0", "1", "1"), ""),
        &["stations[0].me", "where m = 0"],
    );
    refused(
        &with(&r("0", "0", "0.5", "1", "1"), ""),
        &["stations[0].Im", "where m = 0"],
    );
}

#[test]
fn non_finite_numbers() {
    let r = |ei: &str| row("0", "1", "0", "1", ei, "1") + &row("1", "1", "0", "1", "1", "1");
    refused(&with(&r(".nan"), ""), &["stations[0].EI", "finite"]);
    refused(&with(&r(".inf"), ""), &["stations[0].EI", "finite"]);
    refused(
        &format!("name: t\nsemispan: .inf\n{GOOD_STATIONS}"),
        &["semispan", "finite"],
    );
    refused(
        &with(&ok_rows(), "fuselage: { mass: .nan }\n"),
        &["fuselage.mass", "finite"],
    );
}

#[test]
fn sweep_and_geometry() {
    for bad in ["90", "-90", "120"] {
        refused(
            &format!("name: t\nsemispan: 1\nsweep_deg: {bad}\n{GOOD_STATIONS}"),
            &["sweep_deg", "below 90"],
        );
    }
    refused(
        &format!("name: t\nsemispan: 0\n{GOOD_STATIONS}"),
        &["semispan", "> 0"],
    );
}

#[test]
fn masses() {
    let zero = row("0", "0", "0", "0", "1", "1") + &row("1", "0", "0", "0", "1", "1");
    refused(&with(&zero, ""), &["no mass at all"]);
    refused(
        &with(
            &ok_rows(),
            "point_masses:\n  - { name: tank, x: 1.2, mass: 1 }\n",
        ),
        &["point_masses[0].x", "0..1"],
    );
    refused(
        &with(
            &ok_rows(),
            "point_masses:\n  - { x: 0.5, mass: 2, me: 3, Im: 1 }\n",
        ),
        &["point_masses[0].Im", "me^2/mass"],
    );
    refused(
        &with(
            &ok_rows(),
            "fuselage: { mass: 15, e: -70, pitch_inertia: 1000 }\n",
        ),
        &["fuselage.pitch_inertia", "mass*e^2"],
    );
    refused(
        &with(&ok_rows(), "suspension: { stiffness: -1 }\n"),
        &["suspension.stiffness"],
    );
}

#[test]
fn analysis_block() {
    refused(
        &with(&ok_rows(), "analysis: { bending_modes: 41 }\n"),
        &["analysis.bending_modes", "at most 40"],
    );
    refused(
        &with(&ok_rows(), "analysis: { torsion_modes: -2 }\n"),
        &["analysis.torsion_modes"],
    );
    refused(
        &with(&ok_rows(), "analysis: { case: sideways }\n"),
        &["unknown variant `sideways`"],
    );
    refused(
        &with(&ok_rows(), "analysis: { omega_max: -5 }\n"),
        &["analysis.omega_max"],
    );
}

#[test]
fn a_yaml_alias_bomb_is_refused_quickly() {
    let mut text =
        String::from("name: bomb\nsemispan: 1\nstations:\n  - &a0 [x, x, x, x, x, x, x, x, x]\n");
    for i in 1..10 {
        let p = format!("*a{}", i - 1);
        text.push_str(&format!("  - &a{i} [{}]\n", vec![p; 9].join(", ")));
    }
    // The pre-scan counts what the aliases stand for before serde_yaml sees the text.
    refused(&text, &["line 10", "aliases stand for more than 16 MiB"]);
    // Inside a mapping too.
    let mut text = String::from("a0: &a0 [x, x, x, x, x, x, x, x, x]\n");
    for i in 1..10 {
        let p = format!("*a{}", i - 1);
        text.push_str(&format!("a{i}: &a{i} [{}]\n", vec![p; 9].join(", ")));
    }
    refused(&text, &["aliases stand for more than"]);
}

#[test]
fn settings_that_leave_no_coordinate_are_refused_with_the_reason() {
    let model = Model::from_yaml_str(&with(&ok_rows(), ""), "wing.yaml").unwrap();
    let a = |case, coupling, n, m| Analysis {
        case,
        coupling,
        bending_modes: n,
        torsion_modes: m,
        basis: wingmodes::model::BasisKind::Cantilever,
    };
    let e = solve(&model, &a(Case::Symmetric, Coupling::Torsion, 4, 4)).unwrap_err();
    assert!(e.to_string().contains("sweep_deg = 0"), "{e}");
    let e = solve(&model, &a(Case::Cantilever, Coupling::Bending, 0, 4)).unwrap_err();
    assert!(e.to_string().contains("leaves no coordinate"), "{e}");
    let e = solve(&model, &a(Case::Cantilever, Coupling::Coupled, 41, 4)).unwrap_err();
    assert!(e.to_string().contains("at most 40"), "{e}");
}

#[test]
fn a_missing_file_is_named() {
    let e = Model::load(std::path::Path::new("/no/such/wing.yaml")).unwrap_err();
    assert_eq!(
        e.to_string(),
        "/no/such/wing.yaml: cannot open: no such file"
    );
}

/// A station row with aerodynamic data.
fn aero_row(x: &str, chord: &str, ea: &str) -> String {
    format!("  - {{ x: {x}, m: 1, me: 0, Im: 1, EI: 1, GJ: 1, chord: {chord}, ea: {ea} }}\n")
}

const AERO: &str = "aero: { density: 1.225, speed_max: 300 }\n";

#[test]
fn aero_section_data() {
    let ok = aero_row("0", "2", "0.4") + &aero_row("1", "1", "0.4");
    Model::from_yaml_str(&with(&ok, AERO), "wing.yaml").unwrap();
    let bad = |chord: &str, ea: &str| aero_row("0", "2", "0.4") + &aero_row("1", chord, ea);
    for chord in ["0", "-1"] {
        refused(
            &with(&bad(chord, "0.4"), AERO),
            &["stations[1].chord", "> 0"],
        );
    }
    refused(
        &with(&bad(".nan", "0.4"), AERO),
        &["stations[1].chord", "finite"],
    );
    for ea in ["0", "1", "1.5", "-0.2"] {
        refused(
            &with(&bad("1", ea), AERO),
            &["stations[1].ea", "strictly between 0 and 1"],
        );
    }
    refused(
        &with(&bad("1", ".inf"), AERO),
        &["stations[1].ea", "finite"],
    );
    // Without an aero block the section data is optional, but what is given must be valid.
    let partial = aero_row("0", "2", "0.4") + &row("1", "1", "0", "1", "1", "1");
    Model::from_yaml_str(&with(&partial, ""), "wing.yaml").unwrap();
    refused(&with(&bad("0", "0.4"), ""), &["stations[1].chord", "> 0"]);
    // With one, every station needs both.
    refused(
        &with(&partial, AERO),
        &["stations[1].chord", "needed on every station", "aero block"],
    );
    let no_ea =
        aero_row("0", "2", "0.4") + "  - { x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1, chord: 1 }\n";
    refused(
        &with(&no_ea, AERO),
        &["stations[1].ea", "needed on every station"],
    );
    refused(
        &with(&ok_rows(), AERO),
        &["stations[0].chord", "needed on every station"],
    );
}

#[test]
fn aero_block() {
    let ok = aero_row("0", "2", "0.4") + &aero_row("1", "1", "0.4");
    let block = |fields: &str| with(&ok, &format!("aero: {{ {fields} }}\n"));
    Model::from_yaml_str(
        &block("density: 0, speed_max: 1, speed_points: 2, lift_slope: 5.7, modes: 1"),
        "wing.yaml",
    )
    .unwrap();
    for (fields, parts) in [
        ("density: -1, speed_max: 300", &["aero.density", ">= 0"][..]),
        ("density: .nan, speed_max: 300", &["aero.density", "finite"]),
        ("density: 1, speed_max: 0", &["aero.speed_max", "> 0"]),
        ("density: 1, speed_max: -5", &["aero.speed_max", "> 0"]),
        ("density: 1, speed_max: .inf", &["aero.speed_max", "finite"]),
        (
            "density: 1, speed_max: 1, speed_points: 1",
            &["aero.speed_points", "between 2 and 20000", "got 1"],
        ),
        (
            "density: 1, speed_max: 1, speed_points: 20001",
            &["aero.speed_points", "between 2 and 20000"],
        ),
        (
            "density: 1, speed_max: 1, speed_points: -3",
            &["aero.speed_points"],
        ),
        (
            "density: 1, speed_max: 1, lift_slope: 0",
            &["aero.lift_slope", "> 0"],
        ),
        (
            "density: 1, speed_max: 1, lift_slope: -6",
            &["aero.lift_slope", "> 0"],
        ),
        (
            "density: 1, speed_max: 1, modes: 0",
            &["aero.modes", "between 1 and 80", "got 0"],
        ),
        (
            "density: 1, speed_max: 1, modes: 81",
            &["aero.modes", "between 1 and 80"],
        ),
        ("speed_max: 300", &["aero", "missing field `density`"]),
        ("density: 1", &["aero", "missing field `speed_max`"]),
        (
            "density: 1, speed_max: 1, mach: 0.8",
            &["aero", "unknown field `mach`"],
        ),
    ] {
        refused(&block(fields), parts);
    }
}
