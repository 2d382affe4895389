//! The workbench's tracking and sensitivity state: after `b` and an edit the Modes list matches
//! modes by shape (as `wingmodes compare` does), a case change compares nothing, and `S` shows
//! the selected mode's sensitivities.

#![cfg(feature = "tui")]

use wingmodes::tracking::NotCompared;
use wingmodes::tui::{App, action_for, input, render, update};

use crate::common::*;

fn app(name: &str) -> App {
    App::new(model(name), None, name.into())
}

fn press(app: &mut App, k: &str) {
    for key in input::parse(k).unwrap() {
        if let Some(a) = action_for(app, key) {
            update(app, a);
        }
    }
}

/// Tab to Airplane, down to the engine's Im (row 11), and type Im × 12.
const ENGINE_IM_X12: &str = "<Tab>jjjjjjjjjjj<Enter><C-u>1226400<Enter>";

#[test]
fn baseline_then_heavy_engine_edit_tracks_like_compare() {
    let mut a = app("transport_wing.yaml");
    press(&mut a, "b");
    press(&mut a, ENGINE_IM_X12);
    assert_eq!(a.model().point_masses[0].im, 1_226_400.0);
    let t = a.tracking().unwrap();
    assert!(t.not_compared.is_none());
    let torsion = t.get(2).unwrap();
    assert_eq!(torsion.baseline_n, Some(4));
    assert!(torsion.swapped);
    assert!((torsion.delta_pct.unwrap() + 63.42).abs() < 0.05);
    let bending = t.get(3).unwrap();
    assert_eq!(bending.baseline_n, Some(3));
    assert!((bending.delta_pct.unwrap() - 0.158).abs() < 0.01);
    let frame = render::buffer_text(&render::frame(&a, 120, 40));
    let row3 = frame.lines().find(|l| l.contains(" 3   1.615")).unwrap();
    assert!(
        row3.contains("4*") && row3.contains("-63.42%") && row3.contains(".58"),
        "{row3}"
    );
    let row4 = frame.lines().find(|l| l.contains(" 4   2.006")).unwrap();
    assert!(row4.contains("3*") && row4.contains("+0.16%"), "{row4}");
}

#[test]
fn a_case_change_shows_no_cross_case_change() {
    let mut a = app("transport_wing.yaml");
    press(&mut a, "bc");
    let t = a.tracking().unwrap();
    assert!(matches!(t.not_compared, Some(NotCompared::Case { .. })));
    assert!(t.modes.is_empty());
    let frame = render::buffer_text(&render::frame(&a, 120, 40));
    assert!(frame.contains("no Δ: baseline symmetric"), "{frame}");
    let text = &a.message().unwrap().text;
    assert!(
        text.contains("baseline is symmetric, now antisymmetric: not compared"),
        "{text}"
    );
    // The change column (the last of the Modes panel) is empty on every row.
    for l in frame
        .lines()
        .filter(|l| l.contains("   2.951") || l.contains("   5.583"))
    {
        let modes = l.trim_end().trim_end_matches('│').trim_end();
        assert!(!modes.ends_with('%'), "{l}");
    }
    // Back to the baseline's case: compared again.
    press(&mut a, "cc");
    assert!(a.tracking().unwrap().not_compared.is_none());
}

#[test]
fn sensitivity_toggle_follows_the_selected_mode() {
    let mut a = app("transport_wing.yaml");
    assert!(a.sensitivities().is_none(), "off until S");
    press(&mut a, "S");
    assert!(a.show_sensitivity());
    let s = a.sensitivities().unwrap().clone();
    assert!((s.stiffness_sum() - 0.5).abs() < 1e-12);
    press(&mut a, "4");
    let s4 = a.sensitivities().unwrap();
    assert_ne!(&s, s4, "mode 4 has its own");
    press(&mut a, "1");
    assert!(a.sensitivities().is_none(), "a rigid mode has none");
    press(&mut a, "3lll");
    let frame = render::buffer_text(&render::frame(&a, 120, 40));
    assert!(frame.contains("(p/f)(df/dp) of mode 3, EI"), "{frame}");
    assert!(frame.contains('█'));
    a.set_ascii(true);
    let frame = render::buffer_text(&render::frame(&a, 120, 40));
    assert!(frame.contains('#') && !frame.contains('█'));
    press(&mut a, "S");
    assert!(!a.show_sensitivity());
}
