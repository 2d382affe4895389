//! Saving keeps the user's file: only the values that changed are rewritten, in place; every
//! comment, blank line, key order, quoting and untouched number stays byte for byte; inserted
//! and deleted stations follow the surrounding style; the result always reads back to the
//! edited model.

use std::path::Path;

use proptest::prelude::*;

use wingmodes::Model;
use wingmodes::model::{
    AnalysisDefaults, EditKind, Expect, Fuselage, Layout, OriginalText, PointMass, RewriteReason,
    SaveOutcome, Station, StationField, deserialize_model, load_for_edit, save, save_text,
};

fn shipped() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "yaml") {
            let text = std::fs::read_to_string(&path).unwrap();
            out.push((
                path.file_name().unwrap().to_string_lossy().into_owned(),
                text,
            ));
        }
    }
    out.sort();
    assert!(out.len() >= 4);
    out
}

/// The lines that differ between two texts: what was removed and what was added, after the
/// common leading and trailing lines (every edit here is in one place).
fn diff<'a>(a: &'a str, b: &'a str) -> (Vec<&'a str>, Vec<&'a str>) {
    let a: Vec<&str> = a.split_inclusive('\n').collect();
    let b: Vec<&str> = b.split_inclusive('\n').collect();
    let mut pre = 0;
    while pre < a.len() && pre < b.len() && a[pre] == b[pre] {
        pre += 1;
    }
    let mut suf = 0;
    while suf < a.len() - pre && suf < b.len() - pre && a[a.len() - 1 - suf] == b[b.len() - 1 - suf]
    {
        suf += 1;
    }
    (
        a[pre..a.len() - suf].to_vec(),
        b[pre..b.len() - suf].to_vec(),
    )
}

fn parse(text: &str) -> Model {
    Model::from_yaml_str(text, "test").unwrap_or_else(|e| panic!("{e}"))
}

/// Save `new` over `text` (holding `old`), check the layout was kept and the text reads back.
#[track_caller]
fn patched(text: &str, old: &Model, new: &Model) -> String {
    let out = save_text(Some(&OriginalText::from(text)), old, new).unwrap();
    assert_eq!(out.layout, Layout::Preserved, "layout kept");
    assert_eq!(&deserialize_model(&out.text, "t").unwrap(), new);
    out.text.into_string()
}

fn comment_lines(text: &str) -> usize {
    text.lines().filter(|l| l.contains('#')).count()
}

fn midpoint(m: &Model, i: usize) -> Station {
    m.stations[i].lerp(&m.stations[i + 1], 0.5)
}

#[test]
fn editing_one_value_changes_exactly_one_line_in_every_shipped_model() {
    for (name, text) in shipped() {
        let old = parse(&text);
        for field in StationField::ALL {
            for row in [0, old.stations.len() - 1] {
                let mut new = old.clone();
                // (chord and ea are added where a station has none: one line still)
                let v = new.stations[row].get(field).unwrap_or(0.0);
                new.stations[row].set(field, if v == 0.0 { 0.125 } else { v * 1.5 });
                // keep x at the ends (the schema wants 0 and 1), but the patcher does not care
                let out = patched(&text, &old, &new);
                let (removed, added) = diff(&text, &out);
                assert_eq!((removed.len(), added.len()), (1, 1), "{name} {field:?}");
                assert_eq!(comment_lines(&out), comment_lines(&text), "{name}");
            }
        }
        for edit in ["semispan", "sweep_deg", "name", "bending_modes", "case"] {
            let mut new = old.clone();
            match edit {
                "semispan" => new.semispan *= 2.0,
                "sweep_deg" => new.sweep_deg = 12.5,
                "name" => new.name = "renamed wing".into(),
                "bending_modes" => new.analysis.bending_modes = Some(7),
                _ => {
                    new.analysis.case = Some(wingmodes::Case::Antisymmetric);
                }
            }
            if edit == "sweep_deg" && !text.contains("sweep_deg:") {
                continue; // added, not changed: tested below
            }
            let out = patched(&text, &old, &new);
            let (removed, added) = diff(&text, &out);
            assert_eq!((removed.len(), added.len()), (1, 1), "{name} {edit}");
        }
        if !old.fuselage.is_zero() {
            let mut new = old.clone();
            new.fuselage.mass += 1.0;
            let out = patched(&text, &old, &new);
            let (removed, added) = diff(&text, &out);
            assert_eq!((removed.len(), added.len()), (1, 1), "{name} fuselage");
            // the trailing comment on that line is kept
            if removed[0].contains('#') {
                let c = &removed[0][removed[0].find('#').unwrap()..];
                assert!(added[0].ends_with(c), "{name}: {added:?}");
            }
        }
    }
}

#[test]
fn the_changed_value_is_all_that_changes_on_its_line() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models/transport_wing.yaml"),
    )
    .unwrap();
    let old = parse(&text);
    let mut new = old.clone();
    new.stations[3].ei = 2.5e10;
    new.stations[5].me = -0.5;
    let out = save_text(Some(&OriginalText::from(text.as_str())), &old, &new).unwrap();
    assert_eq!(out.layout, Layout::Preserved);
    let paths: Vec<String> = out.edits.iter().map(|e| e.to_string()).collect();
    assert_eq!(paths, ["stations[3].EI set", "stations[5].me set"]);
    let expected = text
        .replace(
            "{ x: 0.3, m: 0.04373, me: -0.6927, Im: 126.3, EI: 2.499e10, GJ: 1.749e10 }",
            "{ x: 0.3, m: 0.04373, me: -0.6927, Im: 126.3, EI: 2.5e10, GJ: 1.749e10 }",
        )
        .replace(
            "{ x: 0.5, m: 0.03359, me: -0.4837, Im: 76.81,",
            "{ x: 0.5, m: 0.03359, me: -0.5, Im: 76.81,",
        );
    assert_eq!(out.text, expected);
    // the spelling of every untouched number stays: `0`, `1`, `6e10`, `1.26e10`
    assert!(
        out.text
            .contains("{ x: 0, m: 0.06, me: -1.08, Im: 235.4, EI: 6e10, GJ: 4e10 }")
    );
    assert!(out.text.contains("mass: 86.0               # half of 30 t"));
}

#[test]
fn inserting_a_station_adds_exactly_one_line_in_every_shipped_model() {
    for (name, text) in shipped() {
        let old = parse(&text);
        for at in [0, old.stations.len() - 2] {
            let mut new = old.clone();
            let s = midpoint(&old, at);
            new.stations.insert(at + 1, s);
            let out = patched(&text, &old, &new);
            let (removed, added) = diff(&text, &out);
            assert!(removed.is_empty(), "{name}: {removed:?}");
            assert_eq!(added.len(), 1, "{name}: {added:?}");
            // in the neighbour's layout: the same keys, spacing and indentation
            let line = added[0];
            assert!(line.starts_with("  - { x: "), "{name}: {line}");
            assert!(
                !line.contains('#'),
                "the neighbour's comment is not copied: {line}"
            );
            assert_eq!(comment_lines(&out), comment_lines(&text), "{name}");

            // and deleting it again removes exactly that line
            let back = patched(&out, &new, &old);
            assert_eq!(back, text, "{name}: insert then delete is the original");
        }
    }
}

#[test]
fn deleting_a_station_removes_exactly_its_line() {
    for (name, text) in shipped() {
        let old = parse(&text);
        if old.stations.len() < 3 {
            continue;
        }
        let mut new = old.clone();
        new.stations.remove(1);
        let out = patched(&text, &old, &new);
        let (removed, added) = diff(&text, &out);
        assert_eq!((removed.len(), added.len()), (1, 0), "{name}");
        let x = format!("x: {},", wingmodes::model::num(old.stations[1].x));
        assert!(
            removed[0].contains(&x),
            "{name}: {} should hold {x}",
            removed[0]
        );
    }
}

#[test]
fn several_edits_at_once() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models/transport_wing.yaml"),
    )
    .unwrap();
    let old = parse(&text);
    // every EI scaled, a station inserted, another deleted, the engine moved
    let mut new = old.clone();
    for s in &mut new.stations {
        s.ei *= 2.0;
    }
    let mid = new.stations[7].lerp(&new.stations[8], 0.5);
    new.stations.insert(8, mid);
    new.stations.remove(2);
    new.point_masses[0].x = 0.35;
    let out = patched(&text, &old, &new);
    assert_eq!(comment_lines(&out), comment_lines(&text));
    assert_eq!(out.lines().count(), text.lines().count());
    // the header is untouched
    let header: String = text.lines().take(16).collect();
    assert_eq!(out.lines().take(16).collect::<String>(), header);
}

#[test]
fn edits_inside_one_line_flow_maps() {
    let text = "name: t\nsemispan: 2.0\nstations:\n  - {x: 0.0,m: 1.0,  me: 0.0 ,Im: 1.0, EI: 1.0, GJ: 1.0}   # root\n  - { x: 1.0, m: 1.0, me: 0.0, Im: 1.0, EI: 1.0, GJ: 1.0 }\n";
    let old = parse(text);
    let mut new = old.clone();
    new.stations[0].me = 0.5;
    new.stations[0].im = 2.0;
    new.stations[0].gj = 3.25e9;
    let out = patched(text, &old, &new);
    assert_eq!(
        out.lines().nth(3).unwrap(),
        "  - {x: 0.0,m: 1.0,  me: 0.5 ,Im: 2, EI: 1.0, GJ: 3.25e9}   # root"
    );
    // inserting after the odd one copies its odd spacing, without its comment
    let mut new2 = old.clone();
    new2.stations.insert(1, midpoint(&old, 0));
    let out = patched(text, &old, &new2);
    assert_eq!(
        out.lines().nth(4).unwrap(),
        "  - {x: 0.5,m: 1,  me: 0 ,Im: 1, EI: 1, GJ: 1}"
    );
}

const BLOCK: &str = "# block layout\nname: block wing\nsemispan: 10.0\nstations:\n  - x: 0.0      # root\n    m: 1.0\n    me: 0.0\n    Im: 1.0\n    EI: 1.0e6\n    GJ: 1.0e6\n\n  - x: 0.5\n    m: 0.75\n    # a comment inside\n    me: 0.0\n    Im: 0.75\n    EI: 5.0e5\n    GJ: 5.0e5\n  - x: 1.0\n    m: 0.5\n    me: 0.0\n    Im: 0.5\n    EI: 1.0e5\n    GJ: 1.0e5\nfuselage:\n  mass: 3.0\n";

#[test]
fn block_style_stations() {
    let old = parse(BLOCK);
    let mut new = old.clone();
    new.stations[2].ei = 2.0e5;
    let out = patched(BLOCK, &old, &new);
    let (removed, added) = diff(BLOCK, &out);
    assert_eq!(removed, ["    EI: 1.0e5\n"]);
    assert_eq!(added, ["    EI: 2e5\n"]);

    // an inserted station copies the block layout (six lines), not the comments
    let mut new = old.clone();
    new.stations.insert(1, midpoint(&old, 0));
    let out = patched(BLOCK, &old, &new);
    let (removed, added) = diff(BLOCK, &out);
    assert!(removed.is_empty());
    assert_eq!(
        added.concat(),
        "  - x: 0.25\n    m: 0.875\n    me: 0\n    Im: 0.875\n    EI: 7.5e5\n    GJ: 7.5e5\n"
    );
    let mut new = old.clone();
    new.stations.insert(2, midpoint(&old, 1));
    let out = patched(BLOCK, &old, &new);
    let (_, added) = diff(BLOCK, &out);
    assert_eq!(
        added.len(),
        6,
        "the comment line inside is left out: {added:?}"
    );

    // deleting one removes its lines (seven, with the comment inside) and nothing else
    let mut new = old.clone();
    new.stations.remove(1);
    let out = patched(BLOCK, &old, &new);
    let (removed, added) = diff(BLOCK, &out);
    assert!(added.is_empty());
    assert_eq!(removed.len(), 7);
    assert!(removed[0].starts_with("  - x: 0.5"));
    assert!(
        out.contains("GJ: 1.0e6\n\n  - x: 1.0\n"),
        "the blank line stays: {out}"
    );
}

#[test]
fn quoted_strings_keep_their_quotes() {
    let text = "name: 'the ''best'' wing'   # single\nunits: \"in-lb-s\"\nsemispan: 1\nstations:\n  - { x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n  - { x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\npoint_masses:\n  - { name: \"tip tank\", x: 1, mass: 0.5 }\n";
    let old = parse(text);
    let mut new = old.clone();
    new.name = "Bob's wing".into();
    new.units = "SI".into();
    new.point_masses[0].name = "tank: left".into();
    let out = patched(text, &old, &new);
    assert!(
        out.starts_with("name: 'Bob''s wing'   # single\nunits: \"SI\"\n"),
        "{out}"
    );
    assert!(
        out.contains("- { name: \"tank: left\", x: 1, mass: 0.5 }"),
        "{out}"
    );
    // a plain name that needs quoting gets double quotes
    let text2 = text.replace("'the ''best'' wing'", "plain");
    let old2 = parse(&text2);
    let mut new2 = old2.clone();
    new2.name = "true".into();
    let out = patched(&text2, &old2, &new2);
    assert!(out.starts_with("name: \"true\"   # single\n"), "{out}");
    new2.name = "still plain".into();
    let out = patched(&text2, &old2, &new2);
    assert!(out.starts_with("name: still plain   # single\n"), "{out}");
}

#[test]
fn crlf_line_endings_stay() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models/transport_wing.yaml"),
    )
    .unwrap()
    .replace('\n', "\r\n");
    let old = parse(&text);
    let mut new = old.clone();
    new.stations[2].m = 0.05;
    new.stations.insert(5, midpoint(&old, 4));
    new.analysis = AnalysisDefaults::default();
    new.analysis.omega_max = Some(400.0);
    new.suspension.stiffness = 10.0;
    new.point_masses.push(PointMass {
        name: "tip".into(),
        x: 1.0,
        mass: 0.5,
        me: 0.0,
        im: 0.0,
    });
    let out = patched(&text, &old, &new);
    assert!(
        !out.replace("\r\n", "").contains('\n'),
        "no bare LF:\n{out}"
    );
    assert!(!out.replace("\r\n", "").contains('\r'), "no bare CR");
    assert_eq!(comment_lines(&out), comment_lines(&text));
}

#[test]
fn anchors_and_aliases() {
    let text = "name: anchored\nsemispan: 1\nstations:\n  - &root { x: 0, m: 1, me: 0, Im: 1, EI: &ei 8.0e9, GJ: 1 }\n  - { x: 0.5, m: 1, me: 0, Im: 1, EI: *ei, GJ: 1 }\n  - { x: 1, m: 1, me: 0, Im: 1, EI: *ei, GJ: 1 }\n";
    let old = parse(text);
    assert_eq!(old.stations[2].ei, 8.0e9);
    // an unrelated edit keeps every anchor and alias
    let mut new = old.clone();
    new.stations[1].m = 2.0;
    let out = patched(text, &old, &new);
    let (removed, added) = diff(text, &out);
    assert_eq!(
        removed,
        ["  - { x: 0.5, m: 1, me: 0, Im: 1, EI: *ei, GJ: 1 }\n"]
    );
    assert_eq!(
        added,
        ["  - { x: 0.5, m: 2, me: 0, Im: 1, EI: *ei, GJ: 1 }\n"]
    );
    // the anchored value changes alone: the aliases keep meaning the old value
    let mut new = old.clone();
    new.stations[0].ei = 9.0e9;
    let out = patched(text, &old, &new);
    assert!(out.contains("EI: &ei 9e9"), "{out}");
    assert_eq!(out.matches("EI: 8.0e9").count(), 2, "{out}");
    // an alias changes alone: it becomes the value
    let mut new = old.clone();
    new.stations[2].ei = 1.0e9;
    let out = patched(text, &old, &new);
    assert!(
        out.contains("x: 1, m: 1, me: 0, Im: 1, EI: 1e9, GJ: 1 }"),
        "{out}"
    );
    assert!(
        out.contains("x: 0.5, m: 1, me: 0, Im: 1, EI: *ei, GJ: 1 }"),
        "{out}"
    );
    // all three change together
    let mut new = old.clone();
    for s in &mut new.stations {
        s.ei = 7.0e9;
    }
    patched(text, &old, &new);
    // a station inserted after the anchored one copies it without the anchors
    let mut new = old.clone();
    new.stations.insert(1, midpoint(&old, 0));
    let out = patched(text, &old, &new);
    let (_, added) = diff(text, &out);
    assert_eq!(
        added,
        ["  - { x: 0.25, m: 1, me: 0, Im: 1, EI: 8e9, GJ: 1 }\n"]
    );
    // deleting the anchored station writes out what its aliases meant
    let mut new = old.clone();
    new.stations.remove(0);
    let out = patched(text, &old, &new);
    assert!(!out.contains('&') && !out.contains('*'), "{out}");
    assert_eq!(out.matches("EI: 8.0e9").count(), 2, "{out}");
}

#[test]
fn a_model_without_analysis_gains_one() {
    let text = "# no analysis here\nname: bare\nsemispan: 1.0\nstations:\n- {x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1}\n- {x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1}\n# trailing comment\n";
    let old = parse(text);
    let mut new = old.clone();
    new.analysis.bending_modes = Some(5);
    new.analysis.coupling = Some(wingmodes::Coupling::Bending);
    let out = save_text(Some(&OriginalText::from(text)), &old, &new).unwrap();
    assert_eq!(out.layout, Layout::Preserved);
    assert_eq!(
        out.text,
        "# no analysis here\nname: bare\nsemispan: 1.0\nstations:\n- {x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1}\n- {x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1}\nanalysis:\n  coupling: bending\n  bending_modes: 5\n# trailing comment\n"
    );
    assert_eq!(out.edits[0].kind, EditKind::Added);
    // clearing one default removes its line; clearing all removes the block
    let mut cleared = new.clone();
    cleared.analysis.coupling = None;
    let out2 = patched(&out.text, &new, &cleared);
    assert!(!out2.contains("coupling"));
    assert!(out2.contains("analysis:\n  bending_modes: 5\n"));
    let out3 = patched(&out.text, &new, &old);
    assert_eq!(out3, text);
    // a sweep angle and units that were not there go after the keys they follow
    let mut new = old.clone();
    new.sweep_deg = 30.0;
    new.units = "SI".into();
    let out = patched(text, &old, &new);
    assert!(
        out.contains("name: bare\nunits: SI\nsemispan: 1.0\nsweep_deg: 30\nstations:"),
        "{out}"
    );
    // and a fuselage
    let mut new = old.clone();
    new.fuselage = Fuselage {
        mass: 2.0,
        e: -0.5,
        pitch_inertia: 1.0,
        roll_inertia: 0.25,
    };
    let out = patched(text, &old, &new);
    assert!(out.contains("GJ: 1}\nfuselage:\n  mass: 2\n  e: -0.5\n  pitch_inertia: 1\n  roll_inertia: 0.25\n# trailing"), "{out}");
}

#[test]
fn empty_values_are_filled_in() {
    let text = "name: t\nsemispan: 1\nstations:\n  - { x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n  - { x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\nanalysis:\n  case:\n  coupling: ~   # none\n  bending_modes: 4\n";
    let old = parse(text);
    assert_eq!(old.analysis.case, None);
    let mut new = old.clone();
    new.analysis.case = Some(wingmodes::Case::Cantilever);
    new.analysis.coupling = Some(wingmodes::Coupling::Torsion);
    let out = patched(text, &old, &new);
    assert!(
        out.ends_with(
            "analysis:\n  case: cantilever\n  coupling: torsion   # none\n  bending_modes: 4\n"
        ),
        "{out}"
    );
}

#[test]
fn a_file_without_a_final_line_break() {
    let text = "name: t\nsemispan: 1\nstations:\n  - { x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n  - { x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }";
    let old = parse(text);
    let mut new = old.clone();
    new.stations.push(Station {
        x: 1.0,
        m: 0.5,
        me: 0.0,
        im: 0.5,
        ei: 1.0,
        gj: 1.0,
        chord: None,
        ea: None,
    });
    let out = patched(text, &old, &new);
    assert!(
        out.ends_with("GJ: 1 }\n  - { x: 1, m: 0.5, me: 0, Im: 0.5, EI: 1, GJ: 1 }"),
        "{out:?}"
    );
    let mut new = old.clone();
    new.analysis.torsion_modes = Some(4);
    let out = patched(text, &old, &new);
    assert!(
        out.ends_with("GJ: 1 }\nanalysis:\n  torsion_modes: 4"),
        "{out:?}"
    );
}

#[test]
fn point_masses_added_and_removed_round_trip_through_save_and_load() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in shipped() {
        let path = dir.path().join(&name);
        std::fs::write(&path, &text).unwrap();
        let loaded = load_for_edit(&path).unwrap();
        let old = loaded.model.clone();
        // add one (or a second)
        let mut new = old.clone();
        new.point_masses.push(PointMass {
            name: "tip tank".into(),
            x: 1.0,
            mass: 0.125,
            me: 0.0,
            im: 0.0,
        });
        let out = save_text(Some(&loaded.source.text), &old, &new).unwrap();
        assert_eq!(out.layout, Layout::Preserved, "{name}");
        let (removed, added) = diff(&text, &out.text);
        assert!(removed.is_empty(), "{name}");
        let expect_lines = if old.point_masses.is_empty() { 2 } else { 1 };
        assert_eq!(added.len(), expect_lines, "{name}: {added:?}");
        let id = loaded.source.identity.unwrap();
        let SaveOutcome::Saved(saved) = save(&path, &out.text, Expect::Unchanged(&id)).unwrap()
        else {
            panic!("not saved")
        };
        let again = load_for_edit(&path).unwrap();
        assert_eq!(again.model, new, "{name}");
        assert_eq!(again.source.identity.unwrap().hash, saved.identity.hash);
        // remove them all again
        let mut none = new.clone();
        none.point_masses.clear();
        let out2 = save_text(Some(&again.source.text), &new, &none).unwrap();
        assert_eq!(out2.layout, Layout::Preserved, "{name}");
        save(&path, &out2.text, Expect::Unchanged(&saved.identity)).unwrap();
        let back = load_for_edit(&path).unwrap();
        assert_eq!(back.model, none, "{name}");
        assert_eq!(
            comment_lines(&back.source.text),
            comment_lines(&text),
            "{name}"
        );
        // `point_masses: []` gaining one again
        if old.point_masses.is_empty() {
            let out3 = save_text(Some(&back.source.text), &none, &new).unwrap();
            assert_eq!(out3.layout, Layout::Preserved, "{name}");
            assert_eq!(deserialize_model(&out3.text, "t").unwrap(), new);
        }
    }
}

#[test]
fn unsupported_layouts_fall_back_to_the_full_writer() {
    // a flow sequence of stations gaining a row
    let text = "name: t  # c\nsemispan: 1\nstations: [{ x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }, { x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }]\n";
    let old = parse(text);
    // editing a value inside it still works in place
    let mut new = old.clone();
    new.stations[1].ei = 2.0;
    patched(text, &old, &new);
    let mut new = old.clone();
    new.stations.insert(1, midpoint(&old, 0));
    let out = save_text(Some(&OriginalText::from(text)), &old, &new).unwrap();
    assert!(
        matches!(out.layout, Layout::Rewritten(RewriteReason::Unsupported(_))),
        "{:?}",
        out.layout
    );
    assert_eq!(deserialize_model(&out.text, "t").unwrap(), new);
    assert_eq!(out.text, new.to_yaml());
    // a name in a block scalar
    let text = "name: |-\n  block name\nsemispan: 1\nstations:\n  - { x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n  - { x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n";
    let old = parse(text);
    let mut new = old.clone();
    new.name = "other".into();
    let out = save_text(Some(&OriginalText::from(text)), &old, &new).unwrap();
    assert!(matches!(out.layout, Layout::Rewritten(_)));
    assert_eq!(deserialize_model(&out.text, "t").unwrap(), new);
    // but an edit elsewhere in that file keeps it
    let mut new = old.clone();
    new.semispan = 3.0;
    patched(text, &old, &new);
    // no original at all
    let out = save_text(None, &old, &new).unwrap();
    assert_eq!(out.layout, Layout::Rewritten(RewriteReason::NoOriginal));
}

#[test]
fn a_hundred_thousand_stations() {
    let n = 100_000;
    let mut text = String::from("# generated\nname: big\nsemispan: 100.0\nstations:\n");
    for i in 0..n {
        let x = i as f64 / (n - 1) as f64;
        text.push_str(&format!(
            "  - {{ x: {x}, m: 0.0544, me: -0.94, Im: 193.9, EI: 4.58e10, GJ: 3.1e10 }}\n"
        ));
    }
    text.push_str("fuselage:\n  mass: 86.0   # half\n");
    let old = parse(&text);
    assert_eq!(old.stations.len(), n);
    let mut new = old.clone();
    new.stations[n / 2].ei = 1.0e9;
    new.stations.insert(10, midpoint(&old, 9));
    new.stations.remove(n - 10);
    let out = patched(&text, &old, &new);
    assert_eq!(out.lines().count(), text.lines().count());
    let (removed, added) = diff(&text, &out);
    // from the insertion near the top to the deletion near the bottom, every line shifted by
    // one: compare line sets instead
    assert!(removed.len() > 1 && added.len() > 1);
    let old_lines: std::collections::HashSet<&str> = text.lines().collect();
    let new_only: Vec<&str> = out.lines().filter(|l| !old_lines.contains(l)).collect();
    assert_eq!(new_only.len(), 2, "{new_only:?}");
}

/// One edit of a random session. Indices are reduced modulo the list's length when the edit
/// is applied (proptest shrinks them towards 0).
#[derive(Debug, Clone)]
enum Step {
    /// A beam quantity of a station (m, me, Im, EI or GJ) scaled and shifted.
    Scale { station: usize, field: usize },
    /// A station inserted midway after one.
    Insert(usize),
    /// An inner station deleted.
    Delete(usize),
    /// A point mass appended.
    AddMass,
    /// A point mass deleted.
    RemoveMass(usize),
    /// An analysis default set or cleared.
    Analysis(usize),
    /// The fuselage mass increased.
    Fuselage,
}

fn step() -> impl Strategy<Value = Step> {
    prop_oneof![
        3 => (0..64usize, 1..6usize).prop_map(|(station, field)| Step::Scale { station, field }),
        1 => (0..64usize).prop_map(Step::Insert),
        1 => (0..64usize).prop_map(Step::Delete),
        1 => Just(Step::AddMass),
        1 => (0..64usize).prop_map(Step::RemoveMass),
        1 => (0..4usize).prop_map(Step::Analysis),
        1 => Just(Step::Fuselage),
    ]
}

/// Apply `step` (the `n`th of its session) to `m`; the most lines of the text it may change
/// (removed plus added), an item of the file's lists spanning at most `item_lines` lines.
fn apply(m: &mut Model, step: &Step, n: usize, item_lines: usize) -> usize {
    match *step {
        Step::Scale { station, field } => {
            let i = station % m.stations.len();
            let f = StationField::ALL[field];
            let v = m.stations[i].get(f).unwrap_or(0.0);
            m.stations[i].set(f, v * 1.25 + 0.5);
            // its line; or, where the alignment pairs this item with an inserted or deleted
            // neighbour, every line of that pair
            2 * item_lines
        }
        Step::Insert(i) => {
            let i = i % (m.stations.len() - 1);
            let s = m.stations[i].lerp(&m.stations[i + 1], 0.5);
            m.stations.insert(i + 1, s);
            item_lines
        }
        Step::Delete(i) if m.stations.len() > 2 => {
            m.stations.remove(1 + i % (m.stations.len() - 2));
            item_lines
        }
        Step::AddMass => {
            m.point_masses.push(PointMass {
                name: format!("mass {n}"),
                x: 0.5,
                mass: 1.0 + n as f64,
                me: 0.0,
                im: 0.0,
            });
            // the item, and the list's key line where the list was empty or absent
            item_lines + 2
        }
        Step::RemoveMass(i) if !m.point_masses.is_empty() => {
            m.point_masses.remove(i % m.point_masses.len());
            item_lines + 2
        }
        Step::Analysis(k) => {
            let a = &mut m.analysis;
            match k {
                0 => a.bending_modes = a.bending_modes.map_or(Some(3), |_| None),
                1 => a.omega_max = a.omega_max.map_or(Some(123.5), |_| None),
                2 => a.sweep_points = Some(100 + n),
                _ => a.case = Some(wingmodes::Case::Cantilever),
            }
            // the key's line, and the block's key line where the block comes or goes
            4
        }
        Step::Fuselage => {
            m.fuselage.mass += 1.0;
            // one line, or a new block of five
            6
        }
        Step::Delete(_) | Step::RemoveMass(_) => 0,
    }
}

/// How many lines differ between two texts: removed plus added, by a longest common
/// subsequence of lines.
fn changed_lines(a: &str, b: &str) -> usize {
    let a: Vec<&str> = a.lines().collect();
    let b: Vec<&str> = b.lines().collect();
    let mut len = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for i in (0..a.len()).rev() {
        for j in (0..b.len()).rev() {
            len[i][j] = if a[i] == b[j] {
                len[i + 1][j + 1] + 1
            } else {
                len[i + 1][j].max(len[i][j + 1])
            };
        }
    }
    a.len() + b.len() - 2 * len[0][0]
}

/// The texts the sessions edit: the shipped models and three layouts of their own, with the
/// most lines one list item spans and whether comments can be counted (deleting a block
/// station deletes the comment inside it).
fn session_texts() -> Vec<(String, String, usize, bool)> {
    let mut texts: Vec<(String, String, usize, bool)> = shipped()
        .into_iter()
        .map(|(n, t)| (n, t, 1, true))
        .collect();
    texts.push(("block".into(), BLOCK.to_string(), 8, false));
    texts.push((
        "anchors".into(),
        "name: anchored\nsemispan: 1\nstations:\n  - &root { x: 0, m: 1, me: 0, Im: 1, EI: &ei 8.0e9, GJ: 1 }\n  - { x: 0.5, m: 1, me: 0, Im: 1, EI: *ei, GJ: 1 }\n  - { x: 1, m: 1, me: 0, Im: 1, EI: *ei, GJ: 1 }\npoint_masses:\n  - name: a\n    x: 0.5\n    mass: 1\n".into(),
        3,
        true,
    ));
    texts.push((
        "no final line break".into(),
        "name: t\nsemispan: 1\nstations:\n  - {x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1}\n  - {x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1}".into(),
        1,
        true,
    ));
    texts
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Random edit sessions (one to three edits per save, each save's text the original of
    /// the next) keep the layout: only the edited lines change, and every saved text reads
    /// back to the edited model.
    #[test]
    fn random_edit_sessions_keep_the_layout(
        which in 0..11usize,
        crlf in any::<bool>(),
        session in prop::collection::vec(prop::collection::vec(step(), 1..=3), 1..30),
    ) {
        let texts = session_texts();
        let (name, text, item_lines, count_comments) = &texts[which % texts.len()];
        let text = if crlf { text.replace('\n', "\r\n") } else { text.clone() };
        let mut original = OriginalText::from(text.as_str());
        let mut model = parse(&text);
        let comments = comment_lines(&text);
        for (n, steps) in session.iter().enumerate() {
            let mut new = model.clone();
            let budget: usize = steps.iter().map(|s| apply(&mut new, s, n, *item_lines)).sum();
            let out = save_text(Some(&original), &model, &new).unwrap();
            prop_assert_eq!(&out.layout, &Layout::Preserved, "{} step {}: {:?}", name, n, out.edits);
            prop_assert_eq!(&deserialize_model(&out.text, "t").unwrap(), &new);
            let changed = changed_lines(&original, &out.text);
            prop_assert!(changed <= budget, "{} step {}: {} lines changed, at most {} expected:\n{}", name, n, changed, budget, out.text.as_str());
            if *count_comments {
                prop_assert_eq!(comment_lines(&out.text), comments, "{} step {}", name, n);
            }
            model = new;
            original = out.text;
        }
    }
}

#[test]
fn the_aero_block_and_station_chords_are_patched_in_place() {
    let (_, text) = shipped()
        .into_iter()
        .find(|(n, _)| n == "goland_wing.yaml")
        .expect("the Goland wing is shipped");
    let old = parse(&text);
    let aero = old.aero.clone().expect("it has an aero block");
    // A value of the block: one line.
    let mut new = old.clone();
    new.aero = Some(wingmodes::model::Aero {
        density: aero.density * 0.5,
        ..aero.clone()
    });
    let out = patched(&text, &old, &new);
    assert_eq!(diff(&text, &out).1.len(), 1);
    // An optional setting it did not have: one line added.
    new.aero = Some(wingmodes::model::Aero {
        lift_slope: Some(5.7),
        modes: Some(4),
        ..aero
    });
    let out = patched(&text, &old, &new);
    assert_eq!(comment_lines(&out), comment_lines(&text));
    // A chord: one line.
    let mut new = old.clone();
    new.stations[0].chord = Some(new.stations[0].chord.unwrap() * 1.1);
    let out = patched(&text, &old, &new);
    let (removed, added) = diff(&text, &out);
    assert_eq!((removed.len(), added.len()), (1, 1));
    // The block removed, and added to a model without one.
    let mut none = old.clone();
    none.aero = None;
    let out = patched(&text, &old, &none);
    let again = patched(&out, &none, &old);
    assert_eq!(parse(&again), old);
}

#[test]
fn a_file_with_a_byte_order_mark_loads_and_keeps_it_when_saved() {
    // Windows editors write a UTF-8 byte-order mark; it gave "missing field `semispan`".
    let text = "\u{feff}name: t\nsemispan: 1.0 # m\nstations:\n  - { x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n  - { x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n";
    let old = parse(text);
    assert_eq!(old.semispan, 1.0);
    let mut new = old.clone();
    new.stations[1].gj = 2.0;
    let out = save_text(Some(&OriginalText::from(text)), &old, &new).unwrap();
    let (gone, came) = diff(text, out.text.as_str());
    assert_eq!(gone.len(), 1, "{}", out.text.as_str());
    assert_eq!(came.len(), 1);
    assert!(
        out.text.as_str().starts_with('\u{feff}'),
        "the mark is kept"
    );
    assert_eq!(&deserialize_model(out.text.as_str(), "t").unwrap(), &new);
}
