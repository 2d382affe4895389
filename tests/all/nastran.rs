//! Nastran stick models in and out (`docs/method.md` §"Nastran stick models"): hand-written
//! decks of the shipped stick model in the three field formats against the YAML's
//! frequencies, the export → import round trip on every shipped model, the physics of the
//! mapping against hand computations, and the located errors.

use std::path::{Path, PathBuf};

use wingmodes::model::{Case, Model};
use wingmodes::{Analysis, nastran, solve};

use crate::common::{model, model_path};

fn deck_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/all/decks")
        .join(name)
}

fn frequencies(m: &Model) -> Vec<f64> {
    let sol = solve(m, &Analysis::from_model(m)).unwrap_or_else(|e| panic!("{}: {e}", m.name));
    sol.modes().iter().map(|m| m.omega).collect()
}

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

/// Every number of two models, pairwise, and the largest relative difference; the structure
/// (counts, names, settings) must be equal.
fn model_difference(a: &Model, b: &Model) -> f64 {
    assert_eq!(a.name, b.name);
    assert_eq!(a.units, b.units);
    assert_eq!(a.stations.len(), b.stations.len(), "{}", a.name);
    assert_eq!(a.point_masses.len(), b.point_masses.len());
    assert_eq!(a.analysis, b.analysis, "{}", a.name);
    assert_eq!(a.aero, b.aero, "{}", a.name);
    let mut worst: f64 = 0.0;
    let mut d = |x: f64, y: f64| worst = worst.max(rel(x, y));
    d(a.semispan, b.semispan);
    d(a.sweep_deg, b.sweep_deg);
    for (s, t) in a.stations.iter().zip(&b.stations) {
        for (x, y) in [
            (s.x, t.x),
            (s.m, t.m),
            (s.me, t.me),
            (s.im, t.im),
            (s.ei, t.ei),
            (s.gj, t.gj),
        ] {
            d(x, y);
        }
        assert_eq!(s.chord.is_some(), t.chord.is_some());
        d(s.chord.unwrap_or(0.0), t.chord.unwrap_or(0.0));
        d(s.ea.unwrap_or(0.0), t.ea.unwrap_or(0.0));
    }
    for (p, q) in a.point_masses.iter().zip(&b.point_masses) {
        assert_eq!(p.name, q.name);
        for (x, y) in [(p.x, q.x), (p.mass, q.mass), (p.me, q.me), (p.im, q.im)] {
            d(x, y);
        }
    }
    let (f, g) = (&a.fuselage, &b.fuselage);
    for (x, y) in [
        (f.mass, g.mass),
        (f.e, g.e),
        (f.pitch_inertia, g.pitch_inertia),
        (f.roll_inertia, g.roll_inertia),
    ] {
        d(x, y);
    }
    worst
}

#[test]
fn hand_written_decks_of_the_stick_model_give_its_frequencies_in_every_field_format() {
    let yaml = model("stick_model.yaml");
    let want = frequencies(&yaml);
    assert!(want.len() >= 10);
    for deck in ["stick_small.bdf", "stick_free.bdf", "stick_large.bdf"] {
        let imported =
            nastran::import(&deck_path(deck), "in-lb-s").unwrap_or_else(|e| panic!("{e}"));
        let m = &imported.model;
        // the geometry and the case, as the deck states them
        assert!(rel(m.semispan, 500.0) < 1e-14, "{deck}: {}", m.semispan);
        assert!(rel(m.sweep_deg, 30.0) < 1e-14, "{deck}: {}", m.sweep_deg);
        assert_eq!(m.analysis.case, Some(Case::Symmetric), "{deck}");
        // the bays: bay 3's vertical inertia is I2 (its orientation vector is chordwise)
        assert_eq!(m.stations.len(), yaml.stations.len(), "{deck}");
        for (s, t) in m.stations.iter().zip(&yaml.stations) {
            assert!(
                rel(s.x, t.x) < 1e-14 && rel(s.ei, t.ei) < 1e-14 && rel(s.gj, t.gj) < 1e-14,
                "{deck}: {s:?} {t:?}"
            );
            assert_eq!((s.m, s.me, s.im), (0.0, 0.0, 0.0));
        }
        // node 3 comes as two lumps: six point masses, the same inertia at each station
        assert_eq!(m.point_masses.len(), 6, "{deck}");
        for p in &yaml.point_masses {
            let here: Vec<_> = m
                .point_masses
                .iter()
                .filter(|q| rel(q.x, p.x) < 1e-12)
                .collect();
            let sum =
                |f: fn(&wingmodes::model::PointMass) -> f64| here.iter().map(|q| f(q)).sum::<f64>();
            assert!(rel(sum(|q| q.mass), p.mass) < 1e-13, "{deck}: {}", p.name);
            assert!(
                rel(sum(|q| q.me), p.me) < 1e-13,
                "{deck}: {} me {}",
                p.name,
                sum(|q| q.me)
            );
            assert!(
                rel(sum(|q| q.im), p.im) < 1e-13,
                "{deck}: {} Im {}",
                p.name,
                sum(|q| q.im)
            );
        }
        let f = &m.fuselage;
        assert!(
            rel(f.mass, 60.0) < 1e-14 && rel(f.e, -40.0) < 1e-14,
            "{deck}: {f:?}"
        );
        assert!(
            rel(f.pitch_inertia, 9e6) < 1e-14 && rel(f.roll_inertia, 3e5) < 1e-14,
            "{deck}: {f:?}"
        );
        // the frequencies
        let got = frequencies(m);
        assert_eq!(got.len(), want.len(), "{deck}");
        for (g, w) in got.iter().zip(&want) {
            assert!(
                (g - w).abs() <= 1e-10 * w.abs().max(1e-300) || (*w == 0.0 && g.abs() < 1e-6),
                "{deck}: {g} against the YAML's {w}"
            );
        }
        // what it ignored is said: the in-plane bending, grid 99 (the G0 of one bar), the AERO card
        let said = imported.ignored.join("; ");
        for part in ["in-plane bending", "1 grid neither on the axis", "AERO"] {
            assert!(said.contains(part), "{deck}: {said}");
        }
    }
}

#[test]
fn export_then_import_gives_every_shipped_model_back() {
    let dir = model_path("");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".yaml"))
        .collect();
    names.sort();
    assert!(names.len() >= 7);
    for n in names {
        let m = model(&n);
        let deck = nastran::export(&m, &n);
        let units = if m.units.is_empty() { "none" } else { &m.units };
        let mut back = nastran::import_text(&deck, &n, units)
            .unwrap_or_else(|e| panic!("{n}: {e}"))
            .model;
        if m.units.is_empty() {
            back.units.clear();
        }
        let d = model_difference(&m, &back);
        assert!(d <= 1e-12, "{n}: largest relative difference {d:e}");
        // and so the frequencies
        for (a, b) in frequencies(&m).iter().zip(&frequencies(&back)) {
            assert!(
                rel(*a, *b) < 1e-10 || (a.abs() < 1e-6 && b.abs() < 1e-6),
                "{n}: {a} {b}"
            );
        }
    }
}

/// A swept, unswept-looking deck built in basic axes: one CBEAM from the root, the mass of
/// a CONM2 hung off it by a rigid bar, inertia given in a rotated system.
fn basic_deck(extra: &str) -> String {
    format!(
        "BEGIN BULK\n\
GRID,1,,0.,0.,0.\n\
GRID,2,,30.,40.,0.\n\
MAT1,1,2.+6,,.25,3.\n\
PBAR,7,1,2.,5.,9.,4.,.5\n\
CBAR,10,7,1,2,0.,0.,1.\n\
{extra}ENDDATA\n"
    )
}

#[test]
fn the_mapping_is_the_beam_model_by_hand() {
    // axis from (0,0,0) to (30,40,0): L = 50, swept back by atan(30/40) = 36.87 deg
    // G = E/(2(1+nu)) = 8e5; m = rho A + NSM = 6.5; Im = rho (I1 + I2) = 42
    let i = nastran::import_text(&basic_deck(""), "t.bdf", "SI").unwrap();
    let m = &i.model;
    assert!(rel(m.semispan, 50.0) < 1e-15);
    assert!(rel(m.sweep_deg, (30.0f64).atan2(40.0).to_degrees()) < 1e-12);
    let s = &m.stations[0];
    assert_eq!(m.stations.len(), 2);
    assert!(
        rel(s.ei, 2e6 * 5.0) < 1e-15 && rel(s.gj, 8e5 * 4.0) < 1e-15,
        "{s:?}"
    );
    assert!(
        rel(s.m, 6.5) < 1e-15 && rel(s.im, 3.0 * 14.0) < 1e-15 && s.me == 0.0,
        "{s:?}"
    );
    // chordwise orientation vector: the vertical inertia is I2
    let deck = basic_deck("").replace("CBAR,10,7,1,2,0.,0.,1.", "CBAR,10,7,1,2,-4.,3.,0.");
    let s = nastran::import_text(&deck, "t.bdf", "SI")
        .unwrap()
        .model
        .stations[0];
    assert!(rel(s.ei, 2e6 * 9.0) < 1e-15, "{s:?}");
    // a mass 2 units ahead of the axis at grid 2 (forward is -x normal to the axis: (-0.8, 0.6)),
    // 1 unit below it, with an inertia about basic z of 5 and about basic y of 7:
    // me = 3 * 2; Im = about the axis (0.6, 0.8, 0): 7 * 0.64 + 3 * (2^2 + 1^2)
    let mass =
        "GRID,3,,28.4,41.2,-1.\nRBE2,20,2,123456,3\nCONM2,30,3,,3.,,,,,+\n+,0.,0.,7.,0.,0.,5.\n";
    let m = nastran::import_text(&basic_deck(mass), "t.bdf", "SI")
        .unwrap()
        .model;
    let p = &m.point_masses[0];
    assert!(rel(p.x, 1.0) < 1e-15 && rel(p.mass, 3.0) < 1e-15, "{p:?}");
    assert!(rel(p.me, 6.0) < 1e-12, "{p:?}");
    assert!(rel(p.im, 7.0 * 0.64 + 3.0 * 5.0) < 1e-12, "{p:?}");
    // the same mass by a CONM2 offset in a system turned 90 deg about z (its x is basic y)
    let turned = "CORD2R,4,,0.,0.,0.,0.,0.,1.,+\n+,0.,1.,0.\nCONM2,30,2,4,3.,1.2,1.6,-1.,,+\n+,7.,0.,0.,0.,0.,5.\n";
    let m = nastran::import_text(&basic_deck(turned), "t.bdf", "SI")
        .unwrap()
        .model;
    let q = &m.point_masses[0];
    assert!(rel(q.me, 6.0) < 1e-12 && rel(q.im, p.im) < 1e-12, "{q:?}");
    // PARAM WTMASS scales every mass
    let m2 = nastran::import_text(
        &basic_deck(&format!("PARAM,WTMASS,.5\n{mass}")),
        "t.bdf",
        "SI",
    )
    .unwrap()
    .model;
    assert!(rel(m2.stations[0].m, 3.25) < 1e-15 && rel(m2.point_masses[0].im, p.im / 2.0) < 1e-12);
    // masses at the root grid are the fuselage: forward is -x; pitch about y, roll about x
    let fus = "CONM2,40,1,,10.,-2.,0.,1.,,+\n+,3.,0.,4.,0.,0.,0.\n";
    let f = nastran::import_text(&basic_deck(fus), "t.bdf", "SI")
        .unwrap()
        .model
        .fuselage;
    assert!(rel(f.mass, 10.0) < 1e-15 && rel(f.e, 2.0) < 1e-15, "{f:?}");
    assert!(rel(f.pitch_inertia, 4.0 + 10.0 * 5.0) < 1e-15, "{f:?}");
    assert!(rel(f.roll_inertia, 3.0 + 10.0 * 1.0) < 1e-15, "{f:?}");
}

#[test]
fn the_root_constraints_choose_the_case() {
    for (c, case) in [
        ("4", Some(Case::Symmetric)),
        ("1246", Some(Case::Symmetric)),
        ("35", Some(Case::Antisymmetric)),
        ("345", Some(Case::Cantilever)),
        ("123456", Some(Case::Cantilever)),
    ] {
        let d = basic_deck(&format!("SPC1,1,{c},1\n"));
        // a swept axis: roll and pitch are about basic x and y, not the axis
        let m = nastran::import_text(&d, "t.bdf", "SI").unwrap().model;
        assert_eq!(m.analysis.case, case, "SPC1 {c}");
    }
    let e = nastran::import_text(&basic_deck("SPC1,1,3,1\n"), "t.bdf", "SI").unwrap_err();
    assert!(e.to_string().contains("fix heave"), "{e}");
    let e = nastran::import_text(&basic_deck("SPC1,1,3,2\n"), "t.bdf", "SI").unwrap_err();
    assert!(
        e.to_string()
            .starts_with("t.bdf:7: SPC1 1: constrains grid 2"),
        "{e}"
    );
    let e =
        nastran::import_text(&basic_deck("SPC1,1,4,1\nSPC1,2,345,1\n"), "t.bdf", "SI").unwrap_err();
    assert!(e.to_string().contains("SPC sets 1, 2"), "{e}");
}

#[test]
fn what_cannot_be_mapped_is_a_located_error() {
    let cases: &[(&str, &str)] = &[
        // a third element at grid 2: the axis branches
        (
            "GRID,4,,30.,80.,5.\nCBAR,11,7,2,4,0.,0.,1.\nGRID,5,,0.,90.,0.\nCBAR,12,7,2,5,0.,0.,1.\n",
            "t.bdf:3: GRID 2: grid 2 joins 3 beam elements (CBAR 10, CBAR 11, CBAR 12)",
        ),
        // a kink
        (
            "GRID,4,,60.,70.,0.\nCBAR,11,7,2,4,0.,0.,1.\n",
            "t.bdf:3: GRID 2: grid 2 lies",
        ),
        // shell elements carry stiffness
        (
            "CQUAD4,50,1,1,2,3,4\n",
            "t.bdf:7: CQUAD4 50: CQUAD4 carries shell stiffness and mass",
        ),
        // an oblique orientation vector
        ("", ""),
        // a mass on a grid that nothing ties to the axis
        (
            "GRID,3,,0.,0.,5.\nCONM2,30,3,,1.\n",
            "t.bdf:8: CONM2 30: the mass at grid 3 is neither on the elastic axis",
        ),
        // an RBE2 that carries only the vertical translation
        (
            "GRID,3,,0.,10.,5.\nRBE2,20,1,3,3\nCONM2,30,3,,1.\n",
            "t.bdf:8: RBE2 20: carries grid 3 in components 3 only",
        ),
        // a bad number, named by its field
        ("", ""),
        // the axis runs out to grid 4 and back to grid 3: it folds back
        (
            "GRID,4,,60.,80.,0.\nCBAR,11,7,2,4,0.,0.,1.\nGRID,3,,45.,60.,0.\nCBAR,12,7,4,3,0.,0.,1.\n",
            "t.bdf:9: GRID 3: grid 3 is 75 along the elastic axis from the root grid 1, inboard of the grid before it in the chain (100): the axis folds back",
        ),
        // a grid beyond double precision's range (squares of lengths would overflow)
        (
            "GRID,4,,1.+300,80.,0.\nCBAR,11,7,2,4,0.,0.,1.\n",
            "t.bdf:7: GRID 4: grid 4 lies 1e300 from the root grid 1, beyond the range",
        ),
    ];
    for (extra, want) in cases {
        if extra.is_empty() {
            continue;
        }
        let e = nastran::import_text(&basic_deck(extra), "t.bdf", "SI").unwrap_err();
        assert!(e.to_string().starts_with(want), "{e}\nwanted {want}");
    }
    let d = basic_deck("").replace("0.,0.,1.", "0.,.3,1.");
    let e = nastran::import_text(&d, "t.bdf", "SI").unwrap_err();
    assert!(
        e.to_string()
            .starts_with("t.bdf:6: CBAR 10: the orientation vector sets the element's planes"),
        "{e}"
    );
    let d = basic_deck("").replace("PBAR,7,1,2.,5.", "PBAR,7,1,2.,5.x");
    let e = nastran::import_text(&d, "t.bdf", "SI").unwrap_err();
    assert_eq!(
        e.to_string(),
        "t.bdf:5: PBAR 7, field 5 (I1): '5.x' is not a real number"
    );
    let e = nastran::import_text(&basic_deck(""), "t.bdf", " ").unwrap_err();
    assert!(e.to_string().contains("--units"), "{e}");
    let d = basic_deck("").replace("CBAR,10,7,1,2", "CBAR,10,7,1,9");
    let e = nastran::import_text(&d, "t.bdf", "SI").unwrap_err();
    assert_eq!(
        e.to_string(),
        "t.bdf:6: CBAR 10, field 5 (GB): grid 9 is not defined in the deck"
    );
}

#[test]
fn an_exported_deck_says_its_units_and_refuses_others() {
    let m = model("goland_wing.yaml");
    let deck = nastran::export(&m, "goland_wing.yaml");
    let e = nastran::import_text(&deck, "g.bdf", "in-lb-s").unwrap_err();
    assert!(e.to_string().contains("written in SI (m, kg, s)"), "{e}");
    // the deck is a SOL 103 deck with the cards Nastran needs
    for part in [
        "SOL 103",
        "EIGRL*",
        "CBEAM*",
        "PBEAM*",
        "MAT1*",
        "SPC1*",
        "ENDDATA",
        "from goland_wing.yaml",
    ] {
        assert!(deck.contains(part), "{part}");
    }
    for line in deck.lines().filter(|l| !l.starts_with('$')) {
        assert!(line.len() <= 80, "longer than 80 columns: {line}");
    }
}

#[test]
fn a_mangled_deck_is_an_error_never_a_panic() {
    // every byte of the hand-written deck deleted, doubled or replaced in turn (a fixed
    // pseudo-random walk): the import says what is wrong or maps what is left
    let text = std::fs::read_to_string(deck_path("stick_free.bdf")).unwrap();
    let bytes = text.as_bytes();
    let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let alphabet = b",.+-*$ \t\n0123456789EDTHRUGRIDCBAR";
    let (mut ok, mut refused) = (0, 0);
    for _ in 0..3000 {
        let mut b = bytes.to_vec();
        for _ in 0..(1 + next() % 4) {
            let at = (next() % b.len() as u64) as usize;
            match next() % 3 {
                0 => {
                    b.remove(at);
                }
                1 => b.insert(at, b[at]),
                _ => b[at] = alphabet[(next() % alphabet.len() as u64) as usize],
            }
        }
        let t = String::from_utf8_lossy(&b);
        match nastran::import_text(&t, "m.bdf", "in-lb-s") {
            Ok(i) => {
                i.model.validate().unwrap();
                ok += 1;
            }
            Err(e) => {
                assert!(!e.to_string().contains('\n'), "{e}");
                refused += 1;
            }
        }
    }
    assert!(ok > 100 && refused > 100, "{ok} {refused}");
}

#[test]
fn a_uniform_cantilever_meshed_with_twenty_beams_is_one_interval() {
    // models/uniform_cantilever.yaml (L = 1, m = Im = EI = GJ = 1, clamped) as twenty CBEAMs
    // on one PBEAM (NSM = 1, NSI = 1, no structural mass), clamped by SPC1 123456 at the root
    // (K1, K2 blank: Nastran's shear flexibility, which the import says it leaves out)
    let mut d =
        String::from("BEGIN BULK\nMAT1,1,1.,1.\nPBEAM,1,1,1.,1.,1.,,1.,1.,+\n+,,,,,1.,1.\n");
    for i in 0..=20 {
        d.push_str(&format!("GRID,{},,0.,{},0.\n", i + 1, i as f64 / 20.0));
    }
    for i in 1..=20 {
        d.push_str(&format!("CBEAM,{i},1,{i},{},0.,0.,1.\n", i + 1));
    }
    d.push_str("SPC1,1,123456,1\nENDDATA\n");
    let i = nastran::import_text(&d, "u.bdf", "nondimensional").unwrap_or_else(|e| panic!("{e}"));
    let m = &i.model;
    assert_eq!(m.stations.len(), 2, "{:?}", m.stations);
    assert_eq!(m.analysis.case, Some(Case::Cantilever));
    assert!(
        i.ignored.join("; ").contains("shear flexibility"),
        "{:?}",
        i.ignored
    );
    let yaml = model("uniform_cantilever.yaml");
    for (a, b) in frequencies(m).iter().zip(&frequencies(&yaml)) {
        assert!(rel(*a, *b) < 1e-12, "{a} {b}");
    }
}

/// A model's name and a point mass's name with escape sequences, a bell, a NUL, a line break
/// and a right-to-left override (and one of 100,000 characters) reach the deck as printable
/// text on short lines: the deck does not act on a terminal that shows it, and it still reads
/// back to the same frequencies.
#[test]
fn hostile_names_reach_the_deck_as_printable_short_lines() {
    let mut m = model("stick_model.yaml");
    m.name = "\u{1b}[2J\u{1b}[31mred\u{7}\r\nX\u{202e}\u{0}zz".into();
    m.point_masses[0].name = "a\u{1b}]0;title\u{7}b".into();
    let deck = nastran::export(&m, "wing\u{1b}[H.yaml");
    for (i, line) in deck.lines().enumerate() {
        assert!(
            !line
                .chars()
                .any(|c| c.is_control() || ('\u{202a}'..='\u{202e}').contains(&c)),
            "line {}: {line:?}",
            i + 1
        );
    }
    assert!(
        deck.contains("TITLE = ?[2J?[31mred???X??zz"),
        "{}",
        &deck[..400]
    );
    let back = nastran::import_text(&deck, "t.bdf", "in-lb-s").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(back.model.stations.len(), m.stations.len());
    // The annotations bring the names back exactly.
    assert_eq!(back.model.name, m.name);
    assert_eq!(back.model.point_masses[0].name, m.point_masses[0].name);

    m.name = "n".repeat(100_000);
    let deck = nastran::export(&m, "wing.yaml");
    // Only the annotation that brings the name back is as long as the name.
    let longest = deck
        .lines()
        .filter(|l| !l.starts_with("$wingmodes: name ="))
        .map(|l| l.chars().count())
        .max()
        .unwrap();
    assert!(longest < 300, "{longest}");
}
