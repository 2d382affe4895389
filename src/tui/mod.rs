//! The workbench: a keyboard-driven terminal UI over the library.
//!
//! * [`app`]: the pure state ([`App`]) and `update(&mut App, Action) -> Effect`;
//! * [`action`]: key events mapped to [`Action`]s, per input mode;
//! * [`keys`]: vim-style key notation for headless replay (`render --keys`);
//! * [`view`]: functions that only draw the state, one file per panel;
//! * [`terminal`]: the real terminal loop (raw mode, alternate screen, restore on every exit);
//! * [`render`]: a frame drawn into a test backend, as plain text.

pub mod action;
pub mod app;
pub mod format;
pub mod keys;
pub mod render;
pub mod terminal;
pub mod view;

pub use action::{Action, action_for};
pub use app::{App, Effect, update};
