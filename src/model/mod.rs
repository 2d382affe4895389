//! The wing model: the YAML schema (a public contract) and everything about it, one concern
//! per file:
//!
//! | file | job |
//! | --- | --- |
//! | `error.rs` | the model's errors: validation ([`FieldError`]), loading ([`LoadError`]), the pre-scan, saving ([`SaveError`], [`SaveTextError`]) |
//! | `schema.rs` | the types a model file is made of: [`Model`], [`Station`], [`Case`], ... |
//! | `field.rs` | field paths ([`Field`]): names for messages, value access for editing |
//! | `validate.rs` | every rule of the schema, as named checks |
//! | `load.rs` | the one input path: regular files and `-` only, a size cap, pre-scan, parse, validate ([`Model::load`], [`load_for_edit`]) |
//! | `prescan.rs` | a linear scan that bounds nesting depth and alias expansion before serde_yaml parses ([`prescan()`]) |
//! | `registry.rs` | every key of the schema, once: kind, presence, value access (drives the three below) |
//! | `writer.rs` | the full YAML writer ([`Model::to_yaml`]) |
//! | `patch.rs` | the text to save: only the changed values rewritten, in place ([`save_text`]) |
//! | `diff.rs` | what differs between two models, field by field ([`changes`]) |
//! | `edit.rs` | where a new, split or deleted station or a new point mass goes, as methods of [`Model`] ([`RowEditError`]) |
//! | `yaml/` | a YAML text layer that knows no schema: where every node lies (`locate`), the text a model came from, located once ([`OriginalText`]), values as text and the number format ([`num`]), byte-exact edits (`edit`, `items`), list alignment (`align`), new layouts (`write`) |
//! | `save.rs` | atomic saves through the path that was opened; changes made elsewhere detected ([`save()`]) |
//! | `identity.rs` | size, modification time and hash of a file as loaded ([`FileIdentity`]) |
//! | `table.rs` | properties at any point of the span, one interpolation for every consumer ([`StationTable`]) |
//!
//! A workbench session uses them like this:
//!
//! ```no_run
//! use std::path::Path;
//! use wingmodes::model::{Expect, Layout, SaveOutcome, load_for_edit, save, save_text};
//!
//! let path = Path::new("wing.yaml");
//! let loaded = load_for_edit(path)?;              // one line on any error
//! let mut edited = loaded.model.clone();
//! edited.stations[1].ei *= 1.1;
//! let out = save_text(Some(&loaded.source.text), &loaded.model, &edited)?;
//! if let Layout::Rewritten(why) = &out.layout {
//!     eprintln!("the file's layout was rewritten: {why}");
//! }
//! let expect = match &loaded.source.identity {
//!     Some(id) => Expect::Unchanged(id),
//!     None => Expect::New,
//! };
//! match save(path, &out.text, expect)? {
//!     SaveOutcome::Saved(saved) => { /* keep `saved.identity` and `out.text` for the next save */ }
//!     SaveOutcome::ChangedOnDisk(c) => { /* ask: overwrite (Expect::Overwrite), reload, cancel */ }
//!     SaveOutcome::Exists(p) => { /* ask before overwriting */ }
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! After a save, the text just written and the edited model are the original and the old model
//! of the next one.
//!
//! `docs/method.md` §"Physical model" says what every quantity means.

mod diff;
mod edit;
pub mod error;
mod field;
mod identity;
mod load;
mod patch;
mod prescan;
mod registry;
mod save;
mod schema;
pub mod table;
mod validate;
mod writer;
mod yaml;

pub use diff::{Change, changes};
pub use edit::{MergedRows, NEW_POINT_MASS_SHARE, NEW_POINT_MASS_X, RowEditError};
pub use error::{
    FieldError, IoReason, LoadError, LoadProblem, ReadBackError, Reason, Rule, SaveError,
    SaveTextError, Value,
};
pub use field::{
    AeroField, ConditionField, Field, FuselageField, PointMassField, Setting, StationField,
    SuspensionField,
};
pub use identity::{FileIdentity, FileKind};
pub use load::{
    EMBEDDED_EXAMPLE, EMBEDDED_NAME, Follow, LoadedModel, MAX_FILE_BYTES, Origin, STDIN_NAME,
    SourceText, deserialize_model, load_for_edit, read_regular_file, read_source, short_numbers,
};
pub use patch::{Layout, RewriteReason, SaveText, save_text};
pub use prescan::{Limits, PreScanError, PreScanErrorKind, prescan};
pub use save::{
    ChangedOnDisk, DiskState, Expect, SaveAsTarget, SaveOutcome, Saved, expand_tilde, save,
    save_as_target,
};
pub use schema::{
    Aero, AnalysisDefaults, BasisKind, Case, Condition, Coupling, DEFAULT_FLUTTER_MODES,
    DEFAULT_LIFT_SLOPE, DEFAULT_SPEED_POINTS, Fuselage, Model, ParseNameError, PointMass, Station,
    StructuralDamping, Suspension,
};
pub use table::{Side, StationTable};
pub use validate::{
    FLUTTER_MODES, MACH_LIMIT, MAX_MODES, SPEED_POINTS, SWEEP_POINTS, check_mode_count,
    check_station_x, check_sweep_points, speeds_of_sound,
};
pub use yaml::{Edit, EditKind, LocateError, Obstacle, OriginalText, Unsupported, num};
