//! The `$wingmodes: key = value` comments an export writes, so that what a Nastran deck has no
//! card for comes back on import: the model's name, its analysis settings (but the case, which
//! the root's SPC set says), its aerodynamic data and the point masses' names. Nastran reads
//! them as comments. Values are JSON (a string, a number); keys are model paths:
//! `name`, `units`, `analysis.bending_modes`, `aero.density`, `stations[3].chord`,
//! `point_masses[0].name`.

use serde_json::{Map, Value};

use super::deck::Deck;
use crate::model::{Aero, AnalysisDefaults, Model};
use crate::nastran::{DeckError, DeckProblem};

/// JSON text with every character outside ASCII written as a `\\uXXXX` escape (a surrogate
/// pair above U+FFFF): the same JSON value, on a line that is plain ASCII, so that no
/// right-to-left override or other invisible mark in a name reaches the deck as itself.
fn ascii_json(json: &str) -> String {
    let mut out = String::with_capacity(json.len());
    for c in json.chars() {
        if c.is_ascii() {
            out.push(c);
        } else {
            let mut units = [0u16; 2];
            for u in c.encode_utf16(&mut units) {
                out.push_str(&format!("\\u{:04x}", u));
            }
        }
    }
    out
}

/// The annotation lines of a model (without the `$`), in the order the importer reads them.
pub fn lines(model: &Model) -> Vec<String> {
    let mut out = Vec::new();
    let s = |v: &str| ascii_json(&Value::String(v.to_string()).to_string());
    out.push(format!("wingmodes: name = {}", s(&model.name)));
    if !model.units.is_empty() {
        out.push(format!("wingmodes: units = {}", s(&model.units)));
    }
    if let Ok(Value::Object(m)) = serde_json::to_value(model.analysis) {
        for (k, v) in m {
            out.push(format!("wingmodes: analysis.{k} = {v}"));
        }
    }
    if let Some(a) = &model.aero
        && let Ok(Value::Object(m)) = serde_json::to_value(a)
    {
        for (k, v) in m {
            out.push(format!("wingmodes: aero.{k} = {v}"));
        }
    }
    for (i, st) in model.stations.iter().enumerate() {
        if let Some(c) = st.chord {
            out.push(format!(
                "wingmodes: stations[{i}].chord = {}",
                Value::from(c)
            ));
        }
        if let Some(e) = st.ea {
            out.push(format!("wingmodes: stations[{i}].ea = {}", Value::from(e)));
        }
    }
    for (i, p) in model.point_masses.iter().enumerate() {
        out.push(format!(
            "wingmodes: point_masses[{i}].name = {}",
            s(&p.name)
        ));
    }
    out
}

/// `stations[3].chord` → (`stations`, 3, `chord`).
fn indexed(key: &str) -> Option<(&str, usize, &str)> {
    let (head, rest) = key.split_once('[')?;
    let (i, field) = rest.split_once("].")?;
    Some((head, i.parse().ok()?, field))
}

/// Apply a deck's annotations to the model mapped from it. Notes what was not used.
pub fn apply(deck: &Deck, model: &mut Model, ignored: &mut Vec<String>) -> Result<(), DeckError> {
    let mut analysis = Map::new();
    let mut aero = Map::new();
    let mut unused = 0usize;
    let mut stale = 0usize;
    for a in &deck.annotations {
        let bad = || DeckError {
            at: a.at.clone(),
            problem: DeckProblem::BadNumber {
                text: a.value.clone(),
                expected: "a JSON value (a wingmodes comment)",
            },
        };
        let v: Value = serde_json::from_str(&a.value).map_err(|_| bad())?;
        let key = a.key.as_str();
        match key {
            "name" => model.name = v.as_str().ok_or_else(bad)?.to_string(),
            "units" => {
                let deck_units = v.as_str().ok_or_else(bad)?;
                if deck_units != model.units {
                    return Err(DeckError {
                        at: a.at.clone(),
                        problem: DeckProblem::UnitsDiffer {
                            deck: deck_units.to_string(),
                            given: model.units.clone(),
                        },
                    });
                }
            }
            _ => {
                if let Some(k) = key.strip_prefix("analysis.") {
                    analysis.insert(k.to_string(), v);
                } else if let Some(k) = key.strip_prefix("aero.") {
                    aero.insert(k.to_string(), v);
                } else if let Some((list, i, field)) = indexed(key) {
                    match (list, field) {
                        ("stations", "chord" | "ea") => {
                            let x = v.as_f64().ok_or_else(bad)?;
                            match model.stations.get_mut(i) {
                                Some(s) if field == "chord" => s.chord = Some(x),
                                Some(s) => s.ea = Some(x),
                                None => stale += 1,
                            }
                        }
                        ("point_masses", "name") => {
                            let n = v.as_str().ok_or_else(bad)?;
                            match model.point_masses.get_mut(i) {
                                Some(p) => p.name = n.to_string(),
                                None => stale += 1,
                            }
                        }
                        _ => unused += 1,
                    }
                } else {
                    unused += 1;
                }
            }
        }
    }
    let ours = deck.annotations.iter().any(|a| a.key == "name");
    if ours || !analysis.is_empty() {
        let case = model.analysis.case;
        let mut a: AnalysisDefaults =
            serde_json::from_value(Value::Object(analysis)).map_err(|e| DeckError {
                at: deck.annotations[0].at.clone(),
                problem: DeckProblem::BadNumber {
                    text: e.to_string(),
                    expected: "the analysis settings of a wingmodes comment",
                },
            })?;
        // the root's SPC set says the case; the comment keeps whether it was written
        let written = a.case.unwrap_or_default();
        if Some(written) == case {
            // keep the comment's (possibly unwritten) case
        } else {
            a.case = case;
        }
        model.analysis = a;
    }
    if !aero.is_empty() {
        let a: Aero = serde_json::from_value(Value::Object(aero)).map_err(|e| DeckError {
            at: deck.annotations[0].at.clone(),
            problem: DeckProblem::BadNumber {
                text: e.to_string(),
                expected: "the aero settings of a wingmodes comment",
            },
        })?;
        model.aero = Some(a);
    }
    if stale > 0 {
        ignored.push(format!(
            "{stale} wingmodes comments about stations or point masses the deck no longer has"
        ));
    }
    if unused > 0 {
        ignored.push(format!("{unused} wingmodes comments not understood"));
    }
    Ok(())
}
