//! What wakes the terminal loop: one channel that every source feeds (the input thread, the
//! signal thread, background jobs), so the loop blocks in one place and uses no CPU while
//! nothing happens. Nothing here depends on the terminal library: the input thread converts
//! crossterm's events to [`Input`]s before sending them.
//!
//! # Waking the loop from a background job
//!
//! Work that must not block a key (a long computation) runs on the background worker
//! (`tui::background`), which keeps its outcomes until the app takes them. The loop
//! (`terminal.rs`) hands the app a [`Waker`] before it starts (`App::set_waker`); the worker
//! calls [`Waker::wake`] once an outcome is ready, and the loop, woken on its own thread
//! ([`LoopEvent::Background`]), has the app take the outcomes (`App::receive_background`) and
//! redraws. Headless (`render`, tests) there is no waker: whoever needs an outcome waits for
//! it. Nothing here knows the app, so the app and the worker can both hold a waker.

use std::sync::mpsc::Sender;

use crate::tui::input::Key;

/// An input of the terminal, in the workbench's terms.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Input {
    Key(Key),
    /// A bracketed paste: the whole text in one event.
    Paste(String),
    /// The terminal changed size (or anything else that needs a redraw).
    Redraw,
}

/// One thing the loop wakes up for.
pub enum LoopEvent {
    /// Inputs read together (everything the terminal had ready).
    Input(Vec<Input>),
    /// The terminal can no longer be read (closed, hung up): the reason.
    InputEnded(String),
    /// SIGHUP, SIGTERM, SIGINT or SIGQUIT (the number).
    Signal(i32),
    /// A background job's outcome is ready for the app to take.
    Background,
}

/// Wakes the terminal loop from another thread. Cheap to clone.
#[derive(Clone)]
pub struct Waker(Sender<LoopEvent>);

impl Waker {
    /// A loop's waker: it sends to the loop's channel.
    pub fn new(tx: Sender<LoopEvent>) -> Waker {
        Waker(tx)
    }

    /// Have the loop take the background outcomes on its own thread, then redraw. False when
    /// the loop has ended.
    pub fn wake(&self) -> bool {
        self.0.send(LoopEvent::Background).is_ok()
    }
}

impl std::fmt::Debug for Waker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Waker")
    }
}
