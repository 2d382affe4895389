//! The workbench's state machine, one concern per file:
//!
//! | file | job |
//! | --- | --- |
//! | `state.rs` | [`App`]: the document, its results and the view state together; solving and validated editing |
//! | `document.rs` | the document: the model, the analysis, its file (path, saved model, text, identity), undo history, saving |
//! | `results.rs` | what was computed: the solution, the background's estimates and flutter analysis, the baseline and tracking |
//! | `view_state.rs` | how it is looked at: the focused panel, cursors, selection, the open prompt, the status message |
//! | `types.rs` | the types the others share: panels, prompts, messages, effects, changes, the recovery offer, exports |
//! | `fields.rs` | the field registry: which model fields the panels show, in which order, with which labels |
//! | `history.rs` | undo and redo |
//! | `expr.rs` | what the edit prompt accepts: a number, or `*x`, `/x`, `+x%`, `-x%` |
//! | `export.rs` | the files `x` writes: the modes table and the selected mode's shape |
//! | `update.rs` | dispatch: key → action (through the key table) → change, returning an [`Effect`] |
//!
//! Nothing here touches the terminal or the disk: saving, reloading and quitting come back from
//! [`update`] as an [`Effect`] for the caller to carry out (`tui::session`), which reports back
//! ([`App::report_saved`] and the like). Work that must not block a key (a slow computation)
//! runs on its own thread and hands its result back through the app's
//! [`Waker`](crate::tui::event::Waker).

mod document;
pub mod export;
pub mod expr;
pub mod fields;
pub mod history;
mod results;
mod state;
mod types;
mod update;
mod view_state;

pub use crate::tui::format::short_duration;
pub use state::App;
pub use types::{Change, Effect, InputMode, MAX_PROMPT_CHARS, Message, Panel, RecoveryOffer};
pub use update::{action_for, handle_key, paste, update};
