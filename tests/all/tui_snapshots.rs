//! Snapshots of rendered frames (ratatui `TestBackend`, text only), committed under
//! `tests/snapshots/`, plus style checks where text cannot show the difference.

#![cfg(feature = "tui")]

use ratatui::style::Modifier;
use wingmodes::Model;
use wingmodes::tui::App;
use wingmodes::tui::input;
use wingmodes::tui::render::{buffer_text, frame, replay};

fn app_with(keys_: &str) -> App {
    let mut a = App::new(
        Model::embedded_example(),
        None,
        "naca_tn1747_swept.yaml".into(),
    );
    a.set_color(false);
    replay(&mut a, &input::parse(keys_).unwrap());
    a
}

fn text(a: &App, w: u16, h: u16) -> String {
    buffer_text(&frame(a, w, h))
}

#[test]
fn default_view_120x40() {
    let t = text(&app_with(""), 120, 40);
    assert!(t.contains("8.649"));
    insta::assert_snapshot!("default_120x40", t);
}

#[test]
fn default_view_80x24() {
    let t = text(&app_with(""), 80, 24);
    assert!(t.contains("8.649"));
    insta::assert_snapshot!("default_80x24", t);
}

#[test]
fn help_overlay() {
    insta::assert_snapshot!("help_120x40", text(&app_with("?"), 120, 40));
}

#[test]
fn after_an_edit_the_frequencies_and_chart_change() {
    let before = text(&app_with(""), 120, 40);
    // GJ of both stations up by 5 % three times.
    let t = text(&app_with("lllll+++j+++"), 120, 40);
    assert_ne!(before, t);
    assert!(t.contains("[+] modified"));
    insta::assert_snapshot!("after_gj_edit_120x40", t);
}

#[test]
fn antisymmetric_case() {
    let t = text(&app_with("c"), 120, 40);
    assert!(t.contains("14.65"));
    insta::assert_snapshot!("antisymmetric_120x40", t);
}

#[test]
fn torsion_only_unswept() {
    // Tab to Airplane, down to sweep, type 0, then cycle coupling twice: coupled → bending → torsion.
    let t = text(
        &app_with("<Tab>j<Enter><BS><BS><BS><BS>0<Enter>KK"),
        120,
        40,
    );
    assert!(t.contains("symmetric torsion"));
    insta::assert_snapshot!("torsion_only_120x40", t);
}

#[test]
fn too_small_terminal() {
    let t = text(&app_with(""), 70, 20);
    assert!(t.contains("terminal too small: 70x20"));
    insta::assert_snapshot!("too_small_70x20", t);
}

#[test]
fn error_in_the_status_bar() {
    let t = text(
        &app_with("lll<Enter><BS><BS><BS><BS><BS>-1<Enter>"),
        120,
        40,
    );
    assert!(t.contains("! refused: stations[0].EI: must be > 0 (got -1)"));
    insta::assert_snapshot!("refused_edit_120x40", t);
}

#[test]
fn ascii_mode_uses_ascii_only() {
    let mut a = app_with("");
    a.set_ascii(true);
    let t = text(&a, 120, 40);
    assert!(t.is_ascii(), "non-ASCII glyph in --ascii frame");
    insta::assert_snapshot!("ascii_120x40", t);
}

#[test]
fn the_selected_cell_is_drawn_in_reverse_video() {
    let a = app_with("l");
    let buf = frame(&a, 120, 40);
    // Stations row 0 ("0.0000 ...") is on screen row 3, under the names and the units
    // (in-lb-s); the me column starts at x = 19.
    let rev: Vec<u16> = (0..58)
        .filter(|&x| buf[(x, 3)].modifier.contains(Modifier::REVERSED))
        .collect();
    assert!(!rev.is_empty(), "a reversed cell");
    let cell_text: String = rev.iter().map(|&x| buf[(x, 3)].symbol()).collect();
    assert_eq!(
        cell_text.trim(),
        "0",
        "the cursor is on me of the root station"
    );
}

#[test]
fn a_long_station_table_scrolls_to_the_cursor() {
    // Only the rows that fit are drawn; the cursor row is one of them.
    let mut m = Model::embedded_example();
    let row = m.stations[0];
    m.stations = (0..=40)
        .map(|i| wingmodes::model::Station {
            x: i as f64 / 40.0,
            ..row
        })
        .collect();
    let mut a = App::new(m, None, "long".into());
    a.set_color(false);
    replay(&mut a, &input::parse(&"j".repeat(30)).unwrap());
    let t = text(&a, 120, 40);
    assert!(
        t.contains("0.7500"),
        "row 30 (x/L = 0.75) is on screen:\n{t}"
    );
    assert!(!t.contains("│0.0000"), "the first rows scrolled away:\n{t}");
    let buf = frame(&a, 120, 40);
    let y = (0..40)
        .find(|&y| {
            (0..8)
                .map(|x| buf[(x, y)].symbol().to_string())
                .collect::<String>()
                .contains("0.7500")
        })
        .unwrap();
    assert!(
        (0..58).any(|x| buf[(x, y)].modifier.contains(Modifier::REVERSED)),
        "the cursor is on row 30"
    );
}

/// The Goland wing (aero data) after `keys`.
fn goland_with(keys_: &str) -> App {
    let mut a = App::new(
        crate::common::model("goland_wing.yaml"),
        None,
        "goland_wing.yaml".into(),
    );
    a.set_color(false);
    replay(&mut a, &input::parse(keys_).unwrap());
    a
}

#[test]
fn flutter_panel_80x24() {
    let t = text(&goland_with("f"), 80, 24);
    assert!(t.contains("Flutter V-g V-f"), "{t}");
    assert!(t.contains("F 137.3"), "the flutter point, marked:\n{t}");
    assert!(t.contains("flutter 137.3 m/s"), "the status line:\n{t}");
    assert!(
        !t.contains("Determinant"),
        "in place of the determinant chart"
    );
    assert!(!t.contains("(updating)"), "render waits for the analysis");
    insta::assert_snapshot!("flutter_80x24", t);
}

#[test]
fn flutter_panel_120x40() {
    let t = text(&goland_with("f"), 120, 40);
    assert!(t.contains("D 252.7"), "divergence, marked:\n{t}");
    assert!(
        t.contains("300.0 m/s"),
        "the speed axis with its unit:\n{t}"
    );
    insta::assert_snapshot!("flutter_120x40", t);
}

#[test]
fn flutter_sensitivities_with_s_120x40() {
    // `S` with the flutter panel: the flutter speed's sensitivities to the column under the
    // cursor (here GJ: torsional stiffness raises it, most at the root) and, on the
    // transport wing, on the Airplane rows (the engine, the fuselage).
    // From the x/L column (h at the first column stays there): five to GJ, seven to ea.
    let t = text(&goland_with("fShhhhhhhhlllll"), 120, 40);
    assert!(t.contains("(p/V)(dV/dp) of flutter, GJ"), "{t}");
    assert!(t.contains("501.0e-3"), "GJ at the root, +0.501:\n{t}");
    assert!(t.contains("raises V"), "{t}");
    insta::assert_snapshot!("flutter_sensitivities_goland_120x40", t);
    // The cursor reaches chord and ea.
    let t = text(&goland_with("fShhhhhhhhlllllll"), 120, 40);
    assert!(t.contains("of flutter, ea"), "{t}");
    assert!(t.contains("-476.7e-3"), "ea at the tip:\n{t}");
    let mut tr = App::new(
        crate::common::transport_with_aero(),
        None,
        "transport_wing.yaml".into(),
    );
    tr.set_color(false);
    replay(&mut tr, &input::parse("fS<Tab>").unwrap());
    let t = text(&tr, 140, 40);
    assert!(t.contains("engine mass"), "{t}");
    insta::assert_snapshot!("flutter_sensitivities_transport_140x40", t);
}

#[test]
fn flutter_boundary_with_f_100x30() {
    let t = text(&goland_with("F"), 100, 30);
    assert!(t.contains("Flutter boundary vs altitude"), "{t}");
    assert!(t.contains("F 137.3 m/s at 0 km, 277.3 m/s at 14 km"), "{t}");
    insta::assert_snapshot!("flutter_boundary_100x30", t);
    // Back to V-g, V-f.
    let t = text(&goland_with("FF"), 100, 30);
    assert!(t.contains("Flutter V-g V-f"), "{t}");
}

#[test]
fn flutter_panel_after_baseline_and_edit_120x40() {
    // Baseline, then GJ of both stations up by 5 % three times: later flutter, its change.
    let t = text(&goland_with("fbllll+++j+++"), 120, 40);
    assert!(t.contains("flutter 152.6 m/s (+11.2%)"), "{t}");
    insta::assert_snapshot!("flutter_after_gj_edit_120x40", t);
}

#[test]
fn flutter_panel_ascii_80x24() {
    let mut a = goland_with("f");
    a.set_ascii(true);
    let t = text(&a, 80, 24);
    assert!(t.is_ascii(), "non-ASCII glyph in --ascii frame:\n{t}");
    assert!(t.contains("F 137.3"), "{t}");
    insta::assert_snapshot!("flutter_ascii_80x24", t);
}

#[test]
fn flutter_key_without_aero_data_80x24() {
    let t = text(&app_with("f"), 80, 24);
    assert!(t.contains("no flutter panel"), "{t}");
    // (At 80 columns its title is the short form, `D/det(M_r), signed log, vs Hz`.)
    assert!(
        t.contains("D/det(M_r)"),
        "the determinant chart stays:\n{t}"
    );
    insta::assert_snapshot!("flutter_without_aero_80x24", t);
}

#[test]
fn aero_settings_in_the_airplane_panel_80x24() {
    // At 80 columns the Airplane panel takes the Stations panel's place while it has the
    // focus; it scrolls to the aero rows below the spring.
    let t = text(&goland_with("f<Tab>jjjjjjjjj"), 80, 24);
    assert!(t.contains("V max"), "{t}");
    assert!(t.contains("Flutter V-g V-f"), "{t}");
    insta::assert_snapshot!("flutter_airplane_aero_80x24", t);
}

#[test]
fn the_flutter_panel_draws_at_every_size_and_in_every_case() {
    // No panic and no hang at any size, with colour, ASCII, rad/s, the free cases (rigid
    // branches, no divergence) and zero density (no flutter, the wind-off frequencies).
    for keys in ["f", "fc", "fcc", "fr", "f<Tab>jjjjjjjj<Enter><C-u>0<Enter>"] {
        let mut a = goland_with(keys);
        for ascii in [false, true] {
            a.set_ascii(ascii);
            a.set_color(!ascii);
            for (w, h) in [
                (80, 24),
                (81, 25),
                (100, 30),
                (120, 40),
                (200, 60),
                (80, 60),
            ] {
                let t = text(&a, w, h);
                assert!(t.contains("Flutter"), "{keys} {w}x{h}:\n{t}");
                if ascii {
                    assert!(t.is_ascii(), "{keys} {w}x{h}:\n{t}");
                }
            }
        }
    }
    let t = text(&goland_with("f<Tab>jjjjjjjj<Enter><C-u>0<Enter>"), 120, 40);
    assert!(t.contains("no flutter below 300.0 m/s"), "density 0:\n{t}");
}

/// The transport wing (in-lb-s, an engine as a point mass) after `keys`.
fn transport_with(keys_: &str) -> App {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/transport_wing.yaml");
    let mut a = App::new(
        Model::load(std::path::Path::new(path)).unwrap(),
        None,
        "transport_wing.yaml".into(),
    );
    a.set_color(false);
    replay(&mut a, &input::parse(keys_).unwrap());
    a
}

/// The text without its blanks and line breaks (a word longer than a line is wrapped inside).
fn squeezed(t: &str) -> String {
    t.split_whitespace().collect()
}

#[test]
fn units_and_point_masses_120x40() {
    // The Airplane panel focused: the engine's rows, units in the headers, the mass marker.
    let t = text(&transport_with("<Tab>"), 120, 40);
    for want in [
        "lb·s²/in²",
        "lb·in²",
        "engine mass",
        "Airplane (1 mass)",
        "▲",
        "T 72%",
    ] {
        assert!(t.contains(want), "{want}:\n{t}");
    }
    insta::assert_snapshot!("transport_units_masses_120x40", t);
}

#[test]
fn transport_wing_80x24_keeps_the_content_column() {
    let t = text(&transport_with(""), 80, 24);
    assert!(t.contains("B100%") && t.contains("T 72%"), "{t}");
    assert!(t.contains("q quit") && t.contains("? help"), "{t}");
    insta::assert_snapshot!("transport_80x24", t);
}

#[test]
fn transport_wing_ascii_80x24() {
    let mut a = transport_with("");
    a.set_ascii(true);
    let t = text(&a, 80, 24);
    assert!(t.is_ascii(), "non-ASCII glyph in --ascii frame");
    // Curve, zero line and markers each have their own character.
    assert!(
        t.contains("*y ") && t.contains('^') && t.contains("---"),
        "{t}"
    );
    insta::assert_snapshot!("transport_ascii_80x24", t);
}

#[test]
fn a_long_message_wraps_and_is_never_cut() {
    // A save-as to a long name: render says it did not save, naming the file, in more than
    // 120 columns.
    let name = format!(
        "{}/wing_with_a_stiffer_tip.yaml",
        "what-if/gj-plus-10-percent".repeat(4)
    );
    for (w, h) in [(80, 24), (120, 40)] {
        let a = transport_with(&format!("w{name}<Enter>"));
        let msg = a.message().unwrap().text.clone();
        assert!(msg.chars().count() > 130 && msg.contains(&name), "{msg}");
        let t = text(&a, w, h);
        assert!(
            squeezed(&t).contains(&squeezed(&msg)),
            "{w}x{h}: {msg}\n{t}"
        );
        insta::assert_snapshot!(format!("long_message_{w}x{h}"), t);
    }
}

#[test]
fn the_shape_axis_keeps_0_0_5_and_1_beside_a_mass_marker() {
    // A point mass added at mid-span: its marker stands where 0.5 was; the label moves aside.
    for (w, h) in [(80, 24), (120, 40)] {
        let t = text(&transport_with("<Tab>i"), w, h);
        let axis = t
            .lines()
            .find(|l| l.contains("Hz││0"))
            .unwrap_or_else(|| panic!("{t}"));
        let shape_axis = &axis[axis.find("││").unwrap()..];
        assert_eq!(shape_axis.matches('▲').count(), 2, "{shape_axis}");
        for tick in ["0", "0.5", "1"] {
            assert!(
                shape_axis.split([' ', '│', '▲']).any(|s| s == tick),
                "{w}x{h}: {tick} in {shape_axis}"
            );
        }
    }
}

#[test]
fn a_selection_says_its_rows_and_how_it_ends() {
    let a = transport_with("jjjjjVjjjjj");
    assert!(text(&a, 80, 24).contains("rows 5-10 selected, V ends"));
    assert!(text(&a, 120, 40).contains("rows 5-10 selected, V or Esc ends"));
}

#[test]
fn modes_against_a_baseline_keep_the_match_at_80x24() {
    // the transport wing, b, then the engine's Im x 12: the engine-pitch mode falls below
    // first bending, and at 80x24 the row still says which baseline mode it was
    let t = text(
        &transport_with("b<Tab>jjjjjjjjjjj<Enter>*12<Enter><Tab>"),
        80,
        24,
    );
    assert!(
        t.contains("was") && t.contains("4* -63.42%") && t.contains("3*  +0.16%"),
        "{t}"
    );
    insta::assert_snapshot!("transport_baseline_80x24", t);
}

#[test]
fn point_mass_names_in_full_and_the_mass_summary_80x24() {
    let mut a = App::new(
        Model::load(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models/stick_model.yaml"),
        )
        .unwrap(),
        None,
        "stick_model.yaml".into(),
    );
    a.set_color(false);
    replay(&mut a, &input::parse("<Tab>jjjjjjjjjjjjj").unwrap());
    let t = text(&a, 80, 24);
    assert!(
        t.contains("node 2 (engine) x/L") && t.contains("total 78.40"),
        "{t}"
    );
    insta::assert_snapshot!("stick_airplane_names_80x24", t);
}

#[test]
fn the_recovery_question_lists_every_recovery_file_80x24() {
    use wingmodes::tui::app::RecoveryOffer;
    let mut a = App::new(Model::embedded_example(), None, "wing.yaml".into());
    a.set_color(false);
    let mut edited = Model::embedded_example();
    edited.stations[0].ei = 1.2e10;
    a.offer_recovery(RecoveryOffer {
        file: "/data/.wing.yaml.wingmodes-recovery.4242".into(),
        model: edited,
        about: "written 2 min ago by process 4242".into(),
        others: vec![(
            "/data/.wing.yaml.wingmodes-recovery".into(),
            "written 5 min ago by process 4100".into(),
        )],
    });
    let t = text(&a, 80, 24);
    assert!(
        t.contains("1 more recovery file of this model") && t.contains("process 4100"),
        "{t}"
    );
    insta::assert_snapshot!("recovery_two_files_80x24", t);
}
