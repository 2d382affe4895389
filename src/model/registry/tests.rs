//! Tests generated from the registry: every key of every block, edited alone on every shipped
//! model, is patched in place and compared.

use std::path::Path;

use super::*;
use crate::model::{
    AeroField, ConditionField, FuselageField, Layout, OriginalText, PointMassField, Setting,
    StationField, SuspensionField, changes, deserialize_model, save_text,
};

fn shipped() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut out: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read_to_string(&p).unwrap())
        })
        .collect();
    out.sort();
    assert!(out.len() >= 7);
    out
}

/// A value the test owns, to hand to a [`FieldSpec::set`].
#[derive(Debug)]
enum Owned {
    Num(f64),
    Int(usize),
    Word(&'static str),
    Str(String),
    List(Vec<f64>),
}

impl Owned {
    fn value(&self) -> Value<'_> {
        match self {
            Owned::Num(x) => Value::Num(*x),
            Owned::Int(n) => Value::Int(*n),
            Owned::Word(w) => Value::Word(w),
            Owned::Str(s) => Value::Str(s),
            Owned::List(v) => Value::List(v),
        }
    }
}

/// A value of `kind` that differs from `old`.
fn edited(kind: Kind, old: Option<Value>) -> Owned {
    match (kind, old) {
        (Kind::Num, Some(Value::Num(x))) if x != 0.0 => Owned::Num(x * 1.5),
        (Kind::Num, _) => Owned::Num(0.125),
        (Kind::Int, Some(Value::Int(n))) => Owned::Int(n + 1),
        (Kind::Int, _) => Owned::Int(3),
        (Kind::Word(names), Some(Value::Word(w))) => {
            let i = names.iter().position(|n| *n == w).unwrap();
            Owned::Word(names[(i + 1) % names.len()])
        }
        (Kind::Word(names), _) => Owned::Word(names[0]),
        (Kind::Str, Some(Value::Str(s))) if !s.is_empty() => Owned::Str(format!("{s} b")),
        (Kind::Str, _) => Owned::Str("SI".into()),
        (Kind::NumOrList, Some(Value::List(v))) => {
            Owned::List(v.iter().map(|g| g + 0.01).collect())
        }
        (Kind::NumOrList, Some(Value::Num(g))) => Owned::Num(g + 0.01),
        (Kind::NumOrList, _) => Owned::Num(0.02),
    }
}

/// The lines that differ between two texts, after the common leading and trailing lines.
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

fn comment_lines(text: &str) -> usize {
    text.lines().filter(|l| l.contains('#')).count()
}

/// Whether the text has this top-level key (the shipped models start their keys at column 0).
fn has_top(text: &str, key: &str) -> bool {
    text.lines().any(|l| l.starts_with(&format!("{key}:")))
}

/// Edit every key of `specs` alone on the block `at` reaches (named `path` in messages and
/// changes), and check the save. `present`: the block is in the file, so one line changes or
/// one is inserted; otherwise the block is added, and lines are only inserted.
fn every_key<T>(
    name: &str,
    text: &str,
    old: &Model,
    path: &str,
    present: bool,
    specs: &'static [FieldSpec<T>],
    at: impl Fn(&mut Model) -> &mut T,
) -> usize {
    let original = OriginalText::from(text);
    for spec in specs {
        let mut new = old.clone();
        let block = at(&mut new);
        let value = edited(spec.kind, (spec.get)(block));
        assert!(
            (spec.set)(block, Some(value.value())),
            "{name} {path} {}",
            spec.key
        );
        let key = if path.is_empty() {
            spec.key.to_string()
        } else {
            format!("{path}.{}", spec.key)
        };
        let out = save_text(Some(&original), old, &new).unwrap();
        assert_eq!(out.layout, Layout::Preserved, "{name} {key}");
        assert_eq!(
            deserialize_model(&out.text, "t").unwrap(),
            new,
            "{name} {key}"
        );
        let (removed, added) = diff(text, &out.text);
        if present {
            match (removed.len(), added.len()) {
                (1, 1) => {
                    if let Some(c) = removed[0].find(" #") {
                        let comment = &removed[0][c..];
                        assert!(added[0].ends_with(comment), "{name} {key}: {added:?}");
                    }
                }
                (0, 1) => assert!(spec.optional(), "{name} {key}: a required key inserted"),
                d => panic!("{name} {key}: {d:?} lines changed:\n{}", out.text),
            }
        } else {
            assert!(removed.is_empty() && !added.is_empty(), "{name} {key}");
        }
        assert_eq!(
            comment_lines(&out.text),
            comment_lines(text),
            "{name} {key}"
        );
        let ch = changes(old, &new);
        assert_eq!(ch.len(), 1, "{name} {key}: {ch:?}");
        assert_eq!(ch[0].path, key, "{name}");
    }
    specs.len()
}

#[test]
fn every_key_edited_alone_is_patched_in_place_and_compared() {
    let mut checked = 0;
    for (name, text) in shipped() {
        let name = name.as_str();
        let text = text.as_str();
        let old: Model = deserialize_model(text, name).unwrap();
        checked += every_key(name, text, &old, "", true, TOP, |m| m);
        for i in [0, old.stations.len() - 1] {
            let path = format!("stations[{i}]");
            checked += every_key(name, text, &old, &path, true, STATION, |m| {
                &mut m.stations[i]
            });
        }
        for i in 0..old.point_masses.len() {
            let path = format!("point_masses[{i}]");
            checked += every_key(name, text, &old, &path, true, POINT_MASS, |m| {
                &mut m.point_masses[i]
            });
        }
        let present = has_top(text, "fuselage");
        checked += every_key(name, text, &old, "fuselage", present, FUSELAGE, |m| {
            &mut m.fuselage
        });
        let present = has_top(text, "suspension");
        checked += every_key(name, text, &old, "suspension", present, SUSPENSION, |m| {
            &mut m.suspension
        });
        let present = has_top(text, "analysis");
        checked += every_key(name, text, &old, "analysis", present, ANALYSIS, |m| {
            &mut m.analysis
        });
        if let Some(a) = &old.aero {
            checked += every_key(name, text, &old, "aero", true, AERO, |m| {
                m.aero.as_mut().unwrap()
            });
            for i in 0..a.conditions.len() {
                let path = format!("aero.{CONDITIONS}[{i}]");
                checked += every_key(name, text, &old, &path, true, CONDITION, |m| {
                    &mut m.aero.as_mut().unwrap().conditions[i]
                });
            }
        }
    }
    assert!(checked > 150, "{checked} edits");
}

/// Every optional key absent from a block that the file has is added as one line.
#[test]
fn an_absent_optional_key_is_one_inserted_line() {
    let text = include_str!("../../../models/goland_wing.yaml");
    let old: Model = deserialize_model(text, "goland").unwrap();
    let original = OriginalText::from(text);
    let mut seen = 0;
    for spec in ANALYSIS {
        if (spec.get)(&old.analysis).is_some() {
            continue;
        }
        let mut new = old.clone();
        let v = edited(spec.kind, None);
        assert!((spec.set)(&mut new.analysis, Some(v.value())));
        let out = save_text(Some(&original), &old, &new).unwrap();
        let (removed, added) = diff(text, &out.text);
        assert_eq!((removed.len(), added.len()), (0, 1), "{}", spec.key);
        assert!(added[0].trim_start().starts_with(spec.key), "{added:?}");
        seen += 1;
    }
    assert!(seen >= 2, "{seen}");
}

#[test]
fn set_refuses_what_the_key_cannot_hold() {
    let mut a = AnalysisDefaults::default();
    let case = &ANALYSIS[0];
    assert!(!(case.set)(&mut a, Some(Value::Word("sideways"))));
    assert!(!(case.set)(&mut a, Some(Value::Num(1.0))));
    assert!((case.set)(&mut a, Some(Value::Word("cantilever"))));
    assert_eq!(a.case, Some(Case::Cantilever));
    assert!((case.set)(&mut a, None));
    assert_eq!(a.case, None);
    let mut s = Station {
        x: 0.0,
        m: 1.0,
        me: 0.0,
        im: 1.0,
        ei: 1.0,
        gj: 1.0,
        chord: None,
        ea: None,
    };
    assert!(!(STATION[0].set)(&mut s, None), "x cannot be absent");
}

fn keys<T>(specs: &[FieldSpec<T>]) -> Vec<&'static str> {
    specs.iter().map(|s| s.key).collect()
}

#[test]
fn the_field_paths_name_registry_keys() {
    let station: Vec<&str> = StationField::ALL.iter().map(|f| f.name()).collect();
    assert_eq!(station, keys(STATION));
    let fuselage: Vec<&str> = FuselageField::ALL.iter().map(|f| f.name()).collect();
    assert_eq!(fuselage, keys(FUSELAGE));
    let suspension: Vec<&str> = SuspensionField::ALL.iter().map(|f| f.name()).collect();
    assert_eq!(suspension, keys(SUSPENSION));
    let aero: Vec<&str> = AeroField::ALL.iter().map(|f| f.name()).collect();
    assert_eq!(aero, keys(AERO));
    let condition: Vec<&str> = ConditionField::ALL.iter().map(|f| f.name()).collect();
    assert_eq!(condition, keys(CONDITION));
    for f in PointMassField::ALL {
        assert!(keys(POINT_MASS).contains(&f.name()), "{f:?}");
    }
    for s in Setting::ALL {
        assert!(keys(ANALYSIS).contains(&s.name()), "{s:?}");
    }
    // The names the field paths index out of the tables, spelled out once more here so that
    // a table reordered under them fails.
    let names: Vec<&str> = PointMassField::ALL.iter().map(|f| f.name()).collect();
    assert_eq!(names, ["x", "mass", "me", "Im"]);
    let names: Vec<&str> = Setting::ALL.iter().map(|f| f.name()).collect();
    assert_eq!(
        names,
        [
            "bending_modes",
            "torsion_modes",
            "omega_max",
            "sweep_points"
        ]
    );
    assert_eq!(station, ["x", "m", "me", "Im", "EI", "GJ", "chord", "ea"]);
    assert_eq!(AeroField::ModeDamping(1).name(), "structural_damping");
    assert_eq!(
        AeroField::Condition(0, ConditionField::Density).name(),
        "conditions"
    );
    // The top-level scalars come first, in order, among the top-level keys.
    assert_eq!(keys(TOP), TOP_KEYS[..TOP.len()]);
}

/// The keys serde writes for a value with every optional part present.
fn serde_keys<T: serde::Serialize>(t: &T) -> Vec<String> {
    match serde_yaml::to_value(t).unwrap() {
        serde_yaml::Value::Mapping(m) => {
            m.keys().map(|k| k.as_str().unwrap().to_string()).collect()
        }
        v => panic!("not a mapping: {v:?}"),
    }
}

/// A key the schema's types have but the registry lacks would be neither patched, compared
/// nor written: every key serde knows is in a table.
#[test]
fn the_registry_has_every_key_of_the_schema() {
    let mut model: Model = deserialize_model(
        include_str!("../../../models/transport_wing.yaml"),
        "transport",
    )
    .unwrap();
    model.units = "in-lb-s".into();
    model.suspension = Suspension {
        stiffness: 1.0,
        e: 1.0,
    };
    model.analysis = AnalysisDefaults {
        case: Some(Case::Cantilever),
        coupling: Some(Coupling::Bending),
        basis: Some(BasisKind::Enriched),
        bending_modes: Some(1),
        torsion_modes: Some(1),
        omega_max: Some(1.0),
        sweep_points: Some(1),
    };
    let condition = Condition {
        altitude: Some(1.0),
        density: Some(1.0),
        speed_of_sound: Some(1.0),
    };
    model.aero = Some(Aero {
        speed_points: Some(1),
        lift_slope: Some(1.0),
        modes: Some(1),
        structural_damping: Some(StructuralDamping::All(0.0)),
        speed_of_sound: Some(1.0),
        conditions: vec![condition],
        ..Aero::new(1.0, 1.0)
    });
    model.stations[0].chord = Some(1.0);
    model.stations[0].ea = Some(0.5);
    let a = model.aero.as_ref().unwrap();
    let mut top = keys(TOP);
    top.extend(TOP_KEYS[TOP.len()..].iter());
    let mut aero = keys(AERO);
    aero.push(CONDITIONS);
    for (serde, registry) in [
        (serde_keys(&model), top),
        (serde_keys(&model.stations[0]), keys(STATION)),
        (serde_keys(&model.point_masses[0]), keys(POINT_MASS)),
        (serde_keys(&model.fuselage), keys(FUSELAGE)),
        (serde_keys(&model.suspension), keys(SUSPENSION)),
        (serde_keys(&model.analysis), keys(ANALYSIS)),
        (serde_keys(a), aero),
        (serde_keys(&a.conditions[0]), keys(CONDITION)),
    ] {
        assert_eq!(serde, registry);
    }
    // And the writer, driven by the tables, writes what serde reads back.
    assert_eq!(deserialize_model(&model.to_yaml(), "t").unwrap(), model);
}
