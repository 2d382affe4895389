//! The same wing written differently gives the same flutter answer
//! (`docs/reference-cases.md` §"Flutter checks"): one linear taper of the chord, or of the elastic axis, described by 2,
//! 3, 11 or 21 stations gives the same flutter and divergence speeds to 1e-9. The structure is
//! uniform (the same in every description), so only the aerodynamic data varies between the
//! rows, and the strips must read it through the station table as the structure does.

use crate::common::*;

use wingmodes::flutter::{self, FlutterAnalysis};
use wingmodes::model::Station;
use wingmodes::{Analysis, Model, solve};

/// The Goland wing with `rows` equally spaced stations on which `chord(ξ)` and `ea(ξ)` are
/// sampled (the structure is the uniform Goland one on every row).
fn goland_rows(rows: usize, chord: impl Fn(f64) -> f64, ea: impl Fn(f64) -> f64) -> Model {
    let mut m = model("goland_wing.yaml");
    let s0 = m.stations[0];
    m.stations = (0..rows)
        .map(|i| {
            let x = i as f64 / (rows - 1) as f64;
            Station {
                x,
                chord: Some(chord(x)),
                ea: Some(ea(x)),
                ..s0
            }
        })
        .collect();
    // Far enough for the divergence of the tapered wing (about 300 m/s).
    m.aero.as_mut().unwrap().speed_max = 500.0;
    m.validate().unwrap_or_else(|e| panic!("{e}"));
    m
}

fn analyze(m: &Model) -> FlutterAnalysis {
    let s = solve(m, &Analysis::from_model(m)).unwrap();
    flutter::analyze(m, &s).unwrap_or_else(|e| panic!("{e}"))
}

/// Flutter and divergence speeds of each description, against the two-station one.
fn same_answer(chord: impl Fn(f64) -> f64 + Copy, ea: impl Fn(f64) -> f64 + Copy, what: &str) {
    let base = analyze(&goland_rows(2, chord, ea));
    let vf = base.flutter.expect("flutter").speed;
    let vd = base.divergence.expect("divergence").speed;
    for rows in [3, 11, 21] {
        let r = analyze(&goland_rows(rows, chord, ea));
        assert_rel(
            r.flutter.expect("flutter").speed,
            vf,
            1e-9,
            &format!("{what}: flutter, {rows} stations"),
        );
        assert_rel(
            r.divergence.expect("divergence").speed,
            vd,
            1e-9,
            &format!("{what}: divergence, {rows} stations"),
        );
        assert_eq!(r.flutter.unwrap().branch, base.flutter.unwrap().branch);
    }
}

#[test]
fn a_chord_taper_written_with_2_3_11_21_stations_flutters_at_one_speed() {
    // Goland's chord at the root, half of it at the tip.
    same_answer(|x| 1.8288 * (1.0 - 0.5 * x), |_| 0.33, "chord taper");
}

#[test]
fn an_elastic_axis_taper_written_with_2_3_11_21_stations_flutters_at_one_speed() {
    // The elastic axis moves from 33 % to 40 % of the chord.
    same_answer(|_| 1.8288, |x| 0.33 + 0.07 * x, "ea taper");
}

#[test]
fn a_row_inserted_on_the_line_changes_nothing() {
    // The tapered transport wing with an extra row in the middle of an interval, on the
    // linear interpolation of every property (chord and ea included).
    let m = transport_with_aero();
    let mut more = m.clone();
    let mid = m.table().at(0.55, wingmodes::model::Side::Outboard);
    let at = more.stations.iter().position(|s| s.x > 0.55).unwrap();
    more.stations.insert(at, mid);
    more.validate().unwrap();
    let (a, b) = (analyze(&m), analyze(&more));
    let (fa, fb) = (a.flutter.unwrap(), b.flutter.unwrap());
    // The structure differs only by the quadrature of the extra interval.
    assert_rel(fb.speed, fa.speed, 1e-8, "transport flutter speed");
    assert_eq!(fa.branch, fb.branch);
}
