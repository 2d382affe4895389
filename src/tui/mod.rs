//! The workbench: a keyboard-driven terminal UI over the library.
//!
//! | module | job |
//! | --- | --- |
//! | [`input`] | the workbench's own [`Key`] type and the vim-style key notation (`render --keys`) |
//! | [`decode`] | the terminal's bytes to keys and pastes; unknown sequences dropped, unfinished ones ended by a timeout |
//! | [`action`] | what a key can ask for ([`Action`]) |
//! | [`keymap`] | the key table: dispatch, help, hints and the key table of `docs/workbench.md` all come from it |
//! | [`app`] | the state ([`App`]), its field registry, undo history and `update` |
//! | [`background`] | the worker thread for work off the key path (the error estimates, the flutter analysis) |
//! | [`event`] | what wakes the terminal loop (inputs, signals, background results) and the [`Waker`] |
//! | [`session`] | the disk side: opening (with the recovery offer), saving, reloading, the recovery guard |
//! | [`recovery`] | the recovery file: where it goes, atomic writes, reading it back |
//! | [`view`] | functions that only draw the state, one file per panel |
//! | [`format`](mod@format) | compact number formats for the panels |
//! | [`terminal`] | the real terminal loop; the only module that sees crossterm |
//! | [`render`] | frames drawn into a test backend, as plain text |
//!
//! Dependencies point one way: `terminal`/`render` → `session` → `recovery`, `app` → `keymap`
//! → `action`, `input`; `app` → `background` → `event` (the waker knows no app); `view` reads
//! `app`; only `session` and `recovery` touch the disk, only
//! `terminal` the terminal.

pub mod action;
pub mod app;
pub mod background;
pub mod decode;
pub mod event;
pub mod format;
pub mod input;
pub mod keymap;
pub mod recovery;
pub mod render;
pub mod session;
pub mod terminal;
pub mod view;

pub use action::Action;
pub use app::{App, Effect, action_for, handle_key, paste, update};
pub use event::{Input, LoopEvent, Waker};
pub use input::Key;
