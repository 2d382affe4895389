//! Nastran stick models in and out (`docs/method.md` §"Nastran stick models"), one job per
//! file:
//!
//! | file | job |
//! | --- | --- |
//! | `number.rs` | the numbers of bulk-data fields, read (`1.5-3`, `7.+4`, `1.5D-3`) and written in a field width |
//! | `deck.rs` | a deck into cards: free, small and large field, continuations, `INCLUDE`, sections, comments |
//! | `bulk.rs` | the cards a stick model is made of, typed; cards with stiffness or mass the beam model cannot take are refused |
//! | `map.rs` | the typed bulk data onto a [`Model`]: axis, sweep, stations, point masses, fuselage, case |
//! | `annotate.rs` | the `$wingmodes:` comments that carry what no card does (name, analysis, aero data) |
//! | `write.rs` | a model as a SOL 103 deck that imports back to the same model |
//!
//! ```
//! use wingmodes::{Model, nastran};
//!
//! let model = Model::embedded_example();
//! let deck = nastran::export(&model, "example");
//! let back = nastran::import_text(&deck, "example.bdf", "in-lb-s")?;
//! assert_eq!(back.model.stations.len(), model.stations.len());
//! assert!((back.model.sweep_deg - model.sweep_deg).abs() < 1e-12);
//! # Ok::<(), wingmodes::nastran::DeckError>(())
//! ```

#![allow(clippy::result_large_err)]

mod error;
pub use error::{DeckError, DeckLocation, DeckProblem};

// A deck error carries its location (file, line, card, field): larger than clippy likes in a
// `Result`, and only ever on the way out.

mod annotate;
mod bulk;
mod deck;
mod map;
mod number;
mod write;

use std::path::Path;

use crate::model::Model;

pub use deck::MAX_INCLUDE_DEPTH;
pub use map::{COLLINEAR, Imported, ORIENTATION_TOLERANCE, STRAIGHTNESS};
pub use number::{format_real, parse_real};
pub use write::EIGRL_MODES;

/// The model's name for a deck: its file name without the extension.
fn stem(name: &str) -> String {
    Path::new(name)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| name.to_string())
}

fn check_units(units: &str, name: &str) -> Result<(), DeckError> {
    if units.trim().is_empty() {
        return Err(DeckError {
            at: DeckLocation {
                file: name.to_string(),
                ..DeckLocation::default()
            },
            problem: DeckProblem::NoUnits,
        });
    }
    Ok(())
}

/// Import a deck from a file (and its `INCLUDE`s). `units` labels the model's consistent
/// system: a deck does not say which it is, so it is never guessed.
pub fn import(path: &Path, units: &str) -> Result<Imported, DeckError> {
    let name = path.display().to_string();
    check_units(units, &name)?;
    let deck = deck::read(path)?;
    let bulk = bulk::Bulk::of(&deck)?;
    map::map(&deck, &bulk, &stem(&name), units)
}

/// Import a deck from text (named `name` in messages; an `INCLUDE` is read relative to the
/// current directory).
pub fn import_text(text: &str, name: &str, units: &str) -> Result<Imported, DeckError> {
    check_units(units, name)?;
    let deck = deck::parse(text, name, Some(Path::new(".")))?;
    let bulk = bulk::Bulk::of(&deck)?;
    map::map(&deck, &bulk, &stem(name), units)
}

/// The model as a SOL 103 deck (see `write.rs`); `source` is named in its comments.
pub fn export(model: &Model, source: &str) -> String {
    write::deck(model, source)
}
