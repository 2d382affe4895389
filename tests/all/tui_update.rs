//! `update`: key sequences → model and cursor changes, undo/redo, refusal of invalid edits,
//! the unsaved-changes guard on quit, and saving through the Save effect.

#![cfg(feature = "tui")]

use wingmodes::Model;
use wingmodes::tui::app::MAX_PROMPT_CHARS;
use wingmodes::tui::app::{InputMode, Panel};
use wingmodes::tui::input;
use wingmodes::tui::{App, Effect, action_for, paste, update};

fn app() -> App {
    App::new(Model::embedded_example(), None, "paper.yaml".into())
}

/// Press keys; return the effects that were asked for.
fn press(app: &mut App, k: &str) -> Vec<Effect> {
    let mut effects = Vec::new();
    for key in input::parse(k).unwrap() {
        if let Some(a) = action_for(app, key) {
            let e = update(app, a);
            if e != Effect::None {
                effects.push(e);
            }
        }
    }
    effects
}

fn hz(app: &App) -> Vec<f64> {
    app.solution().unwrap().elastic().map(|m| m.hz()).collect()
}

#[test]
fn starts_on_the_first_elastic_mode_of_the_paper_airplane() {
    let a = app();
    assert_eq!(a.selected(), 2, "two rigid modes first");
    assert!((hz(&a)[0] - 8.64871).abs() < 1e-4);
    assert!(!a.modified());
}

#[test]
fn cursor_moves_and_panels_cycle() {
    let mut a = app();
    press(&mut a, "jjj");
    assert_eq!(a.row(), 1, "clamped at the tip");
    press(&mut a, "lllllll");
    assert_eq!(a.col(), 5);
    press(&mut a, "<Left>h");
    assert_eq!(a.col(), 3);
    press(&mut a, "<Tab>");
    assert_eq!(a.focus(), Panel::Airplane);
    press(&mut a, "<Tab>");
    assert_eq!(a.focus(), Panel::Modes);
    press(&mut a, "jj");
    assert_eq!(a.selected(), 4);
    press(&mut a, "<S-Tab><S-Tab>");
    assert_eq!(a.focus(), Panel::Stations);
    press(&mut a, "5");
    assert_eq!(a.selected(), 4, "digits select mode n");
}

#[test]
fn an_edit_changes_the_model_and_the_frequencies() {
    let mut a = app();
    let before = hz(&a);
    // Root and tip EI to 1.2e10.
    press(&mut a, "lll<Enter><C-a>");
    press(&mut a, "<Esc>");
    press(&mut a, "<Enter>");
    for _ in 0..10 {
        press(&mut a, "<BS>");
    }
    press(&mut a, "1.2e10<Enter>j<Enter>");
    for _ in 0..10 {
        press(&mut a, "<BS>");
    }
    press(&mut a, "1.2e10<Enter>");
    assert_eq!(a.model().stations[0].ei, 1.2e10);
    assert_eq!(a.model().stations[1].ei, 1.2e10);
    assert!(a.modified());
    let after = hz(&a);
    // Bending frequencies scale with sqrt(EI) on a cantilever-like wing; they must rise.
    assert!(after[0] > before[0] * 1.05, "{} -> {}", before[0], after[0]);
    // +/- scale by 1.05
    let ei = a.model().stations[1].ei;
    press(&mut a, "+");
    assert!((a.model().stations[1].ei - ei * 1.05).abs() < 1.0);
    press(&mut a, "-");
    assert!((a.model().stations[1].ei - ei).abs() < 1e-3);
}

#[test]
fn invalid_edits_are_refused_and_the_old_value_kept() {
    let mut a = app();
    press(&mut a, "lll<Enter>");
    for _ in 0..10 {
        press(&mut a, "<BS>");
    }
    press(&mut a, "-5<Enter>");
    assert_eq!(a.model().stations[0].ei, 8.0e9);
    let m = a.message().cloned().unwrap();
    assert!(m.error && m.text.contains("stations[0].EI"), "{m:?}");
    assert!(matches!(a.mode(), InputMode::Normal));
    // Text that is not a number.
    press(&mut a, "<Enter><BS><BS><BS><BS><BS>abc<Enter>");
    assert!(a.message().unwrap().text.contains("not a number"));
    assert_eq!(a.model().stations[0].ei, 8.0e9);
    // x out of order, NaN.
    press(&mut a, "hhhh<Enter><BS><BS><BS>0.5<Enter>");
    assert_eq!(a.model().stations[0].x, 0.0);
    press(&mut a, "lll<Enter><BS><BS><BS><BS><BS><BS>NaN<Enter>");
    assert_eq!(a.model().stations[0].ei, 8.0e9);
    assert!(!a.can_undo(), "refused edits leave no history");
    assert!(!a.modified());
}

#[test]
fn insert_and_delete_stations() {
    let mut a = app();
    press(&mut a, "i");
    assert_eq!(a.model().stations.len(), 3);
    assert_eq!(a.model().stations[1].x, 0.5);
    assert_eq!(a.row(), 1);
    let f3 = hz(&a);
    press(&mut a, "d");
    assert_eq!(a.model().stations.len(), 2);
    // A uniform wing split in two is the same wing.
    assert!((hz(&a)[0] - f3[0]).abs() < 1e-9);
    press(&mut a, "kd");
    assert_eq!(a.model().stations.len(), 2, "never the root");
    assert!(a.message().unwrap().error);
}

#[test]
fn case_coupling_and_term_counts() {
    let mut a = app();
    press(&mut a, "c");
    assert_eq!(a.analysis().case.as_str(), "antisymmetric");
    assert!((hz(&a)[0] - 14.6464).abs() < 1e-3);
    press(&mut a, "c");
    assert_eq!(a.analysis().case.as_str(), "cantilever");
    press(&mut a, "c");
    assert_eq!(a.analysis().case.as_str(), "symmetric");
    press(&mut a, "K");
    assert_eq!(a.analysis().coupling.as_str(), "bending");
    // torsion-only symmetric is impossible with sweep: skipped, with the reason.
    press(&mut a, "K");
    assert_eq!(a.analysis().coupling.as_str(), "coupled");
    assert!(a.message().unwrap().text.contains("skipped"));
    press(&mut a, "[[[");
    assert_eq!(a.analysis().bending_modes, 9);
    press(&mut a, "}}");
    assert_eq!(a.analysis().torsion_modes, 14);
    for _ in 0..35 {
        press(&mut a, "]");
    }
    assert_eq!(a.analysis().bending_modes, 40, "stops at 40");
}

#[test]
fn undo_and_redo_every_edit() {
    let mut a = app();
    let start = a.model().clone();
    press(&mut a, "+i");
    press(&mut a, "c");
    assert_eq!(a.model().stations.len(), 3);
    press(&mut a, "u");
    assert_eq!(a.analysis().case.as_str(), "symmetric");
    press(&mut a, "u");
    assert_eq!(a.model().stations.len(), 2);
    press(&mut a, "u");
    assert_eq!(a.model(), &start);
    assert!(!a.modified());
    press(&mut a, "<C-r><C-r>");
    assert_eq!(a.model().stations.len(), 3);
    press(&mut a, "<C-r>");
    assert_eq!(a.analysis().case.as_str(), "antisymmetric");
    press(&mut a, "<C-r>");
    assert!(a.message().unwrap().text.contains("nothing to redo"));
}

#[test]
fn baseline_shows_the_change() {
    let mut a = app();
    press(&mut a, "b");
    let base = a.baseline().unwrap().to_vec();
    press(&mut a, "llll++++");
    let now = hz(&a);
    assert!(now[0] > base[2], "EI up, first bending frequency up");
}

#[test]
fn quit_asks_first_when_there_are_unsaved_changes() {
    let mut a = app();
    assert_eq!(press(&mut a, "q"), vec![Effect::Quit], "nothing to lose");
    let mut a = app();
    press(&mut a, "+");
    assert!(press(&mut a, "q").is_empty());
    assert!(matches!(a.mode(), InputMode::ConfirmQuit));
    press(&mut a, "n");
    assert!(matches!(a.mode(), InputMode::Normal));
    press(&mut a, "q<Esc>");
    assert!(matches!(a.mode(), InputMode::Normal), "Esc stays too");
    assert!(press(&mut a, "<C-c>").is_empty());
    assert_eq!(press(&mut a, "y"), vec![Effect::Quit]);
}

#[test]
fn the_quit_prompt_takes_only_its_listed_answers() {
    // On main, `q q` and `q <C-c>` quit without saving: the second key meant "quit now".
    let mut a = app();
    press(&mut a, "+q");
    for k in ["q", "<C-c>", "x", "Q", "<Enter>", " ", "u"] {
        assert!(press(&mut a, k).is_empty(), "{k} quit");
        assert!(
            matches!(a.mode(), InputMode::ConfirmQuit),
            "{k} left the prompt"
        );
    }
    assert!(a.modified(), "the edit is still there");
    let line = wingmodes::tui::view::status::question(&a).unwrap();
    assert!(
        line.contains("y quit without saving")
            && line.contains("s save and quit")
            && line.contains("n Esc stay")
            && line.contains("only these keys answer"),
        "{line}"
    );
}

#[test]
fn saving_without_a_file_asks_for_a_name() {
    let mut a = app();
    // The embedded model has no file: s asks for a name.
    assert!(press(&mut a, "s").is_empty());
    assert!(matches!(a.mode(), InputMode::SaveAs { .. }));
    press(&mut a, "<C-u>w.yaml");
    assert_eq!(
        press(&mut a, "<Enter>"),
        vec![Effect::SaveAs("w.yaml".into())]
    );
}

#[test]
fn a_paste_lands_in_the_open_prompt_at_once() {
    let mut a = app();
    press(&mut a, "lll<Enter><C-u>");
    let long = format!("12000000000.{}", "0".repeat(9988));
    assert_eq!(long.len(), 10_000);
    paste(&mut a, &long);
    assert!(
        matches!(a.mode(), InputMode::Edit { input, .. } if input.value() == long.chars().take(MAX_PROMPT_CHARS).collect::<String>()),
        "a prompt holds at most {MAX_PROMPT_CHARS} characters"
    );
    assert!(
        a.message().unwrap().text.contains("cut"),
        "{:?}",
        a.message()
    );
    press(&mut a, "<Enter>");
    assert_eq!(a.model().stations[0].ei, 1.2e10);
    // Line breaks and control characters are not typed; the text goes in at the cursor.
    press(&mut a, "<Enter><C-u>1.5e10<Home>");
    paste(&mut a, "\n");
    press(&mut a, "<End>");
    paste(&mut a, "\r\n");
    press(&mut a, "<Enter>");
    assert_eq!(a.model().stations[0].ei, 1.5e10);
    // In normal mode a paste is never read as keys: on Stations it is a table of rows, which
    // this is not (refused, the model kept); elsewhere it means nothing and says so.
    let before = a.model().clone();
    paste(&mut a, "q+++d");
    assert_eq!(a.model(), &before);
    assert!(
        a.message().unwrap().text.contains("refused the paste"),
        "{:?}",
        a.message()
    );
    press(&mut a, "<Tab><Tab>");
    paste(&mut a, "q+++d");
    assert_eq!(a.model(), &before);
    assert!(a.message().unwrap().text.contains("ignored a paste"));
}

#[test]
fn undo_stores_the_change_not_the_model() {
    use wingmodes::model::Station;
    use wingmodes::tui::app::Change;
    // A change is a path and two numbers, or one row, or two analysis settings: never a model.
    assert!(std::mem::size_of::<Change>() <= 2 * std::mem::size_of::<Station>());
    let mut m = Model::embedded_example();
    let row = m.stations[0];
    m.stations = (0..=2000)
        .map(|i| Station {
            x: i as f64 / 2000.0,
            ..row
        })
        .collect();
    let mut a = App::new(m, None, "big".into());
    press(&mut a, "j");
    for _ in 0..50 {
        press(&mut a, "+");
    }
    press(&mut a, "i");
    assert_eq!(a.history_len(), (51, 0));
    for _ in 0..51 {
        press(&mut a, "u");
    }
    assert_eq!(a.model().stations.len(), 2001);
    assert_eq!(a.model().stations[1].m, row.m);
    assert!(!a.modified());
    assert_eq!(a.history_len(), (0, 51));
}

#[test]
fn an_edit_that_makes_the_model_unsolvable_is_refused() {
    let mut a = app();
    // Cantilever, torsion only: only the Im column carries mass for the kept coordinates.
    press(&mut a, "ccKK");
    assert_eq!(a.analysis().coupling.as_str(), "torsion");
    press(&mut a, "ll<Enter><BS><BS><BS><BS>0<Enter>");
    assert_eq!(a.model().stations[0].im, 0.0);
    assert!(a.solve_error().is_none(), "the tip still has twist inertia");
    let good = hz(&a);
    let tip_im = a.model().stations[1].im;
    // Im = 0 at the tip as well: a valid model (the wing still has mass m) that has no twist
    // inertia at all, so nothing can be solved for the torsion-only analysis. Before, the
    // value was kept while every panel went on showing the previous model's results (and `b`
    // took a baseline from them); now it is refused like any edit that breaks the model.
    press(&mut a, "j<Enter><C-u>0<Enter>");
    assert_eq!(a.model().stations[1].im, tip_im, "the old value is kept");
    assert!(a.solve_error().is_none());
    let msg = a.message().unwrap();
    assert!(msg.error);
    assert!(
        msg.text.starts_with("refused") && msg.text.contains("no mass"),
        "{}",
        msg.text
    );
    assert_eq!(hz(&a), good, "the results are the model's own");
    // A stiffness that overflows the mass matrix (the tester's m = 1e308) likewise.
    let mut a = app();
    let m0 = a.model().stations[0].m;
    press(&mut a, "<Enter><C-u>1e308<Enter>");
    assert_eq!(a.model().stations[0].m, m0);
    assert!(a.message().unwrap().text.starts_with("refused"));
    assert!(!a.modified());
}

#[test]
fn estimates_arrive_from_the_background_and_are_marked_while_stale() {
    use std::time::Duration;
    use wingmodes::tui::render::{buffer_text, frame};
    let wait = Duration::from_secs(60);
    let mut a = app();
    a.set_color(false);
    a.wait_background(wait);
    assert!(!a.background_pending());
    let (est, current) = a.estimates().expect("estimates after the first solve");
    assert!(current);
    let first = est
        .as_ref()
        .unwrap()
        .error(2)
        .expect("mode 3 has an estimate");
    assert!(
        first > 0.0 && first < 1e-7,
        "N = M = 12 on the paper airplane: {first:e}"
    );
    // An edit: the previous estimates stay on screen, marked, until the new ones arrive.
    press(&mut a, "lllll+");
    let (_, current) = a.estimates().unwrap();
    if a.background_pending() {
        assert!(!current);
        let text = buffer_text(&frame(&a, 120, 40));
        assert!(text.contains("~"), "{text}");
    }
    a.wait_background(wait);
    let (est, current) = a.estimates().unwrap();
    assert!(current && est.is_ok());
    assert!(!buffer_text(&frame(&a, 120, 40)).contains('~'));
    // The basis key: the transport wing defaults to enriched; e switches, and back.
    let mut t = App::new(
        Model::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/models/transport_wing.yaml"
        )))
        .unwrap(),
        None,
        "transport_wing.yaml".into(),
    );
    assert_eq!(t.analysis().basis, wingmodes::model::BasisKind::Enriched);
    press(&mut t, "e");
    assert_eq!(t.analysis().basis, wingmodes::model::BasisKind::Cantilever);
    assert!(t.modified(), "a changed basis is saved with the analysis");
    press(&mut t, "u");
    assert_eq!(t.analysis().basis, wingmodes::model::BasisKind::Enriched);
    assert!(!t.modified());
}

/// The Goland wing in the workbench, its first analyses in.
fn goland() -> App {
    let mut a = App::new(
        crate::common::model("goland_wing.yaml"),
        None,
        "goland_wing.yaml".into(),
    );
    a.set_color(false);
    a.wait_background(std::time::Duration::from_secs(60));
    a
}

/// The flutter speed the workbench shows, and whether it is the current model's.
fn shown_flutter(a: &App) -> (f64, bool) {
    let (r, current) = a.flutter().expect("a flutter analysis");
    let p = r.as_ref().unwrap().flutter.expect("a flutter point");
    (p.speed, current)
}

#[test]
fn the_status_line_shows_the_flutter_speed_and_its_change_from_the_baseline() {
    use std::time::Duration;
    use wingmodes::tui::view::flutter::status_text;
    let wait = Duration::from_secs(60);
    let mut a = goland();
    let (base, current) = shown_flutter(&a);
    assert!(current);
    // The library's value for the shipped model (`docs/reference-cases.md`: 137.2573 m/s).
    assert!((base - 137.2573).abs() < 1e-3, "{base}");
    assert_eq!(status_text(&a).as_deref(), Some("flutter 137.3 m/s"));
    press(&mut a, "b");
    assert_eq!(a.baseline_flutter(), Some(Some(base)));
    // GJ × 1.2 on both stations (0.99e6 → 1.188e6), typed into the edit prompt.
    press(
        &mut a,
        "llll<Enter><C-u>1188000<Enter>j<Enter><C-u>1188000<Enter>",
    );
    assert_eq!(a.model().stations[1].gj, 1.188e6);
    // Until the new analysis arrives the previous one stays, marked as updating.
    if a.background_pending() && !a.flutter().unwrap().1 {
        assert!(status_text(&a).unwrap().ends_with(" ~"));
    }
    a.wait_background(wait);
    let (got, current) = shown_flutter(&a);
    assert!(current);
    // The same edit made to the model directly, solved and analysed by the library.
    let mut m = crate::common::model("goland_wing.yaml");
    for s in &mut m.stations {
        s.gj *= 1.2;
    }
    let sol = wingmodes::Solver::new()
        .solve(&m, &wingmodes::Analysis::from_model(&m))
        .unwrap();
    let want = wingmodes::flutter::analyze(&m, &sol)
        .unwrap()
        .flutter
        .unwrap()
        .speed;
    assert!((got - want).abs() <= 1e-9 * want, "{got} vs {want}");
    assert!(
        got > base * 1.02,
        "stiffer in torsion, later flutter: {got}"
    );
    let delta = (want - base) / base * 100.0;
    assert_eq!(
        status_text(&a).unwrap(),
        format!("flutter {want:.1} m/s ({delta:+.1}%)")
    );
    // Undo: back to the baseline's speed, +0.0 %.
    press(&mut a, "uu");
    a.wait_background(wait);
    assert!((shown_flutter(&a).0 - base).abs() <= 1e-9 * base);
    assert_eq!(
        status_text(&a).as_deref(),
        Some("flutter 137.3 m/s (+0.0%)")
    );
}

#[test]
fn f_toggles_the_flutter_panel_and_says_what_is_missing_without_aero_data() {
    let mut a = goland();
    assert!(!a.flutter_shown());
    press(&mut a, "f");
    assert!(a.flutter_shown());
    press(&mut a, "f");
    assert!(!a.flutter_shown());
    // The paper airplane has no aero block.
    let mut p = app();
    press(&mut p, "f");
    assert!(!p.flutter_shown());
    let m = p.message().unwrap();
    assert!(!m.text.contains('\n'));
    assert!(m.text.contains("no aero: block"), "{}", m.text);
    assert!(p.flutter().is_none());
    assert_eq!(wingmodes::tui::view::flutter::status_text(&p), None);
}

#[test]
fn a_burst_of_edits_costs_one_flutter_analysis() {
    use std::time::Duration;
    use wingmodes::tui::background::{Background, Outcome, Request};
    let m = crate::common::model("goland_wing.yaml");
    let sol = wingmodes::Solver::new()
        .solve(&m, &wingmodes::Analysis::from_model(&m))
        .unwrap();
    let mut bg = Background::new();
    for generation in 1..=5 {
        bg.submit(Request::Flutter {
            generation,
            model: Box::new(m.clone()),
            solution: Box::new(sol.clone()),
            extras: Default::default(),
        });
    }
    assert!(bg.pending());
    let got = bg.wait(Duration::from_secs(60));
    assert!(!bg.pending());
    // Submitted within microseconds of each other, well inside the quiet time: only the
    // newest is computed (an older one only if the test thread stalled for the whole quiet
    // time between two submits; never all of them), and the outcomes come in order.
    let gens: Vec<u64> = got.iter().map(Outcome::generation).collect();
    assert_eq!(gens.last(), Some(&5), "{gens:?}");
    assert!(gens.len() < 5 && gens.is_sorted(), "{gens:?}");
    let Some(Outcome::Flutter { result, .. }) = got.last() else {
        panic!("a flutter outcome");
    };
    assert!(result.as_ref().unwrap().flutter.is_some());
}

#[test]
fn undo_and_redo_keep_the_flutter_analysis_current() {
    use std::time::Duration;
    let wait = Duration::from_secs(60);
    let mut a = goland();
    let (base, _) = shown_flutter(&a);
    press(&mut a, "llll+++++");
    a.wait_background(wait);
    let (up, current) = shown_flutter(&a);
    assert!(current && up > base);
    press(&mut a, "uuuuu");
    a.wait_background(wait);
    let (back, current) = shown_flutter(&a);
    assert!(current && (back - base).abs() <= 1e-9 * base);
    press(&mut a, "<C-r><C-r><C-r><C-r><C-r>");
    a.wait_background(wait);
    let (again, current) = shown_flutter(&a);
    assert!(current);
    assert!((again - up).abs() <= 1e-9 * up);
}

#[test]
fn the_aero_block_is_edited_in_the_airplane_panel() {
    use std::time::Duration;
    use wingmodes::model::{AeroField, Field};
    use wingmodes::tui::view::flutter::status_text;
    let wait = Duration::from_secs(60);
    let mut a = goland();
    // Below the geometry, fuselage and spring rows: density, V max, V points, lift slope, modes.
    press(&mut a, "<Tab>jjjjjjjjj");
    assert_eq!(a.current_target(), Some(Field::Aero(AeroField::SpeedMax)));
    press(&mut a, "<Enter><C-u>100<Enter>");
    assert_eq!(a.model().aero.as_ref().unwrap().speed_max, 100.0);
    a.wait_background(wait);
    assert_eq!(
        status_text(&a).as_deref(),
        Some("no flutter below 100.0 m/s")
    );
    press(&mut a, "u");
    a.wait_background(wait);
    assert_eq!(status_text(&a).as_deref(), Some("flutter 137.3 m/s"));
    // The flutter modes are a count: - steps down by one, a fraction is refused.
    press(&mut a, "jjj");
    assert_eq!(a.current_target(), Some(Field::Aero(AeroField::Modes)));
    let before = a.value_of(Field::Aero(AeroField::Modes));
    press(&mut a, "-");
    assert_eq!(a.value_of(Field::Aero(AeroField::Modes)), before - 1.0);
    press(&mut a, "<Enter><C-u>2.5<Enter>");
    assert_eq!(a.value_of(Field::Aero(AeroField::Modes)), before - 1.0);
    assert!(a.message().unwrap().error);
    assert!(
        a.message().unwrap().text.contains("whole number"),
        "{}",
        a.message().unwrap().text
    );
    a.wait_background(wait);
    let (r, current) = a.flutter().unwrap();
    assert!(current);
    assert_eq!(r.as_ref().unwrap().branches.len(), before as usize - 1);
}

#[test]
fn an_x_edit_out_of_order_is_refused_as_the_edited_row() {
    // On main, moving stations[1] past stations[2] blamed stations[2].
    let mut a = App::new(
        Model::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/models/transport_wing.yaml"
        )))
        .unwrap(),
        None,
        "t.yaml".into(),
    );
    press(&mut a, "jh<Enter><C-u>0.5<Enter>");
    let m = a.message().unwrap();
    assert!(m.error);
    assert!(m.text.contains("stations[1].x"), "{}", m.text);
    assert!(!m.text.contains("stations[2]"), "{}", m.text);
    assert_eq!(a.model().stations[1].x, 0.1, "kept");
    press(&mut a, "j<Enter><C-u>0.05<Enter>");
    assert!(a.message().unwrap().text.contains("stations[2].x"));
    // A step (two rows at one x) is still accepted.
    press(&mut a, "<Enter><C-u>0.1<Enter>");
    assert_eq!(a.model().stations[2].x, 0.1);
}

#[test]
fn minus_takes_back_plus_exactly() {
    // Five `+` then five `-` left 0.049019999999999994 (marked modified, and saved so); one `+`
    // on 0.025 gave 0.026250000000000002. Steps now land on 15-figure decimals.
    let mut a = app();
    let m0 = a.model().stations[0].m;
    press(&mut a, "+++++-----");
    assert_eq!(a.model().stations[0].m, m0);
    press(&mut a, "+");
    let up = a.model().stations[0].m;
    assert_eq!(up, format!("{:.14e}", m0 * 1.05).parse::<f64>().unwrap());
    assert!(
        crate_num(up).len() <= 17,
        "{} is a short decimal",
        crate_num(up)
    );
    press(&mut a, "-");
    assert_eq!(a.model().stations[0].m, m0);
}

fn crate_num(v: f64) -> String {
    wingmodes::model::num(v)
}

#[test]
fn the_flutter_change_is_not_shown_against_another_case() {
    // After `b` in the cantilever case and `c` (symmetric), the Modes panel said "not
    // compared" while the status line showed "flutter 295.2 m/s (+115.1%)".
    use wingmodes::tui::view::flutter::status_text;
    let mut a = goland();
    press(&mut a, "b");
    assert!(a.baseline_flutter().is_some());
    press(&mut a, "c");
    a.wait_background(std::time::Duration::from_secs(60));
    assert_eq!(a.baseline_flutter(), None);
    let text = status_text(&a).unwrap();
    assert!(!text.contains('%'), "{text}");
    // Back in the baseline's case the change is shown again.
    press(&mut a, "cc");
    a.wait_background(std::time::Duration::from_secs(60));
    assert!(a.baseline_flutter().is_some());
    assert!(status_text(&a).unwrap().contains("(+0.0%)"));
}
