//! The real terminal: raw mode, the alternate screen and bracketed paste, restored on every
//! exit path (quit, a signal, a lost terminal, an error, a panic). This is the only module that
//! sees crossterm: its events become the workbench's own [`Input`]s here ([`key_of`]).
//!
//! # The loop
//!
//! One channel of [`LoopEvent`]s wakes the loop, fed by
//!
//! - the input thread: it blocks in crossterm's `read`, then takes everything else the
//!   terminal has ready (`poll(0)` until empty) and sends it as one batch, so a paste of any
//!   length (one bracketed-paste event) or a burst of keys is handled at once before one
//!   redraw. crossterm is built with `use-dev-tty`, whose reader polls the terminal
//!   level-triggered: the default reader's edge-triggered poll left the rest of a read of more
//!   than 1 KB waiting for the next key press;
//! - the signal thread (signal-hook's iterator: the handler itself only writes to a pipe):
//!   SIGHUP, SIGTERM, SIGINT, SIGQUIT end the session with the edits kept;
//! - background jobs, through the app's [`Waker`] ([`LoopEvent::Background`]: the one place a
//!   job says its result is ready, see `tui::event`);
//! - and a timer that is the channel's own timeout: while edits are unsaved and not yet in the
//!   recovery file, the loop waits at most until [`RECOVERY_DELAY`] after the last edit (and at
//!   most [`RECOVERY_MAX_DELAY`] after the first unwritten one), then writes it. With nothing
//!   pending it blocks without a timeout: no CPU while idle.
//!
//! It redraws after inputs, a resize and background results only.

use std::io::{self, Stdout, Write};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use ratatui::Terminal;
use ratatui::backend::CrosstermBackend;
use ratatui::crossterm::event::{DisableBracketedPaste, EnableBracketedPaste};
use ratatui::crossterm::terminal::{
    EnterAlternateScreen, LeaveAlternateScreen, disable_raw_mode, enable_raw_mode,
};
use ratatui::crossterm::{cursor, execute};
use ratatui::layout::Rect;
use ratatui::{TerminalOptions, Viewport};

use crate::tui::app::{App, Effect, handle_key, paste};
use crate::tui::decode::Decoder;
use crate::tui::event::{Input, LoopEvent, Waker};
use crate::tui::session::{self, Exit, Kept, Session};
use crate::tui::view;

/// How long after the last edit the recovery file is written.
pub const RECOVERY_DELAY: Duration = Duration::from_secs(2);
/// The longest unsaved edits wait for the recovery file while editing goes on.
pub const RECOVERY_MAX_DELAY: Duration = Duration::from_secs(10);

/// The signals that end a session with its edits kept.
const SIGNALS: [i32; 4] = [
    signal_hook::consts::SIGHUP,
    signal_hook::consts::SIGTERM,
    signal_hook::consts::SIGINT,
    signal_hook::consts::SIGQUIT,
];

/// The name of a signal, for the exit message.
pub fn signal_name(sig: i32) -> &'static str {
    match sig {
        signal_hook::consts::SIGHUP => "SIGHUP (the terminal hung up)",
        signal_hook::consts::SIGTERM => "SIGTERM",
        signal_hook::consts::SIGINT => "SIGINT",
        signal_hook::consts::SIGQUIT => "SIGQUIT",
        _ => "a signal",
    }
}

type Term = Terminal<CrosstermBackend<Stdout>>;

/// Run the workbench until the session ends; the terminal is restored before this returns,
/// and the edits are in the recovery file unless the user quit.
pub fn run(mut app: App, mut session: Session) -> io::Result<(Exit, Kept)> {
    let (tx, rx) = mpsc::channel();
    // Signals first: one that arrives while the terminal is set up waits in the channel.
    let mut signals = signal_hook::iterator::Signals::new(
        SIGNALS.iter().chain(&[signal_hook::consts::SIGWINCH]),
    )?;
    let stx = tx.clone();
    std::thread::Builder::new()
        .name("wingmodes-signals".into())
        .spawn(move || {
            for sig in signals.forever() {
                // a resize redraws; the others end the session
                let ev = if sig == signal_hook::consts::SIGWINCH {
                    LoopEvent::Input(vec![Input::Redraw])
                } else {
                    LoopEvent::Signal(sig)
                };
                if stx.send(ev).is_err() {
                    break;
                }
            }
        })?;
    install_panic_hook();
    let mut terminal = match enter() {
        Ok(t) => t,
        Err(e) => {
            leave();
            return Err(e);
        }
    };
    let itx = tx.clone();
    std::thread::Builder::new()
        .name("wingmodes-input".into())
        .spawn(move || {
            // Should the reader ever panic, the loop hears of it (the app holds a sender, so
            // the channel would never close by itself) and ends the session with the edits kept.
            let done = itx.clone();
            if std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| read_inputs(itx))).is_err()
            {
                let _ = done.send(LoopEvent::InputEnded("the input reader failed".into()));
            }
        })?;
    app.set_waker(Some(Waker::new(tx)));
    let out = session::guard(&mut app, &mut session, |app, session| {
        event_loop(&mut terminal, app, session, &rx)
    });
    leave();
    Ok(out)
}

/// Raw mode, the alternate screen, bracketed paste; a terminal that reports no size (a
/// pseudo-terminal nobody sized) is drawn at 80×24.
fn enter() -> io::Result<Term> {
    enable_raw_mode()?;
    execute!(io::stdout(), EnterAlternateScreen, EnableBracketedPaste)?;
    let backend = CrosstermBackend::new(io::stdout());
    let terminal = Terminal::new(backend)?;
    if terminal
        .size()
        .map_or(true, |s| s.width == 0 || s.height == 0)
    {
        return Terminal::with_options(
            CrosstermBackend::new(io::stdout()),
            TerminalOptions {
                viewport: Viewport::Fixed(Rect::new(0, 0, 80, 24)),
            },
        );
    }
    Ok(terminal)
}

/// Undo [`enter`], each step whatever the others do (on a hung-up terminal they all fail).
fn leave() {
    let mut out = io::stdout();
    let _ = execute!(out, DisableBracketedPaste);
    let _ = execute!(out, LeaveAlternateScreen);
    let _ = execute!(out, cursor::Show);
    let _ = out.flush();
    let _ = disable_raw_mode();
}

/// A panic on the loop's thread restores the terminal before the message is printed (the
/// session's guard then writes the recovery file); one on another thread only prints.
fn install_panic_hook() {
    let loop_thread = std::thread::current().id();
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if std::thread::current().id() == loop_thread {
            leave();
        }
        previous(info);
    }));
}

/// The input thread: the terminal's bytes, decoded by [`Decoder`] (which drops what it does
/// not know and ends unfinished sequences after a quiet time), everything ready sent as one
/// batch. It reads the controlling terminal (`/dev/tty`, as crossterm's `use-dev-tty` reader
/// did; standard input if there is none), polling it level-triggered.
fn read_inputs(tx: mpsc::Sender<LoopEvent>) {
    use std::os::fd::AsRawFd;
    let tty = std::fs::OpenOptions::new().read(true).open("/dev/tty");
    let fd = match &tty {
        Ok(f) => f.as_raw_fd(),
        Err(_) => libc::STDIN_FILENO,
    };
    let mut decoder = Decoder::new();
    let mut buf = [0u8; 8192];
    loop {
        let timeout = decoder
            .pending()
            .map_or(-1, |d| d.as_millis().min(i32::MAX as u128) as i32);
        let mut p = libc::pollfd {
            fd,
            events: libc::POLLIN,
            revents: 0,
        };
        // SAFETY: one valid pollfd for the duration of the call.
        let r = unsafe { libc::poll(&mut p, 1, timeout) };
        let mut batch = Vec::new();
        if r < 0 {
            let e = io::Error::last_os_error();
            if e.kind() == io::ErrorKind::Interrupted {
                continue;
            }
            let _ = tx.send(LoopEvent::InputEnded(e.to_string()));
            return;
        }
        if r == 0 {
            decoder.timeout(&mut batch);
        } else {
            // SAFETY: reads at most buf.len() bytes into buf.
            let n = unsafe { libc::read(fd, buf.as_mut_ptr().cast(), buf.len()) };
            if n < 0 {
                let e = io::Error::last_os_error();
                if matches!(
                    e.kind(),
                    io::ErrorKind::Interrupted | io::ErrorKind::WouldBlock
                ) {
                    continue;
                }
                let _ = tx.send(LoopEvent::InputEnded(e.to_string()));
                return;
            }
            if n == 0 {
                let _ = tx.send(LoopEvent::InputEnded("the terminal closed".into()));
                return;
            }
            decoder.feed(&buf[..n as usize], Instant::now(), &mut batch);
        }
        if !batch.is_empty() && tx.send(LoopEvent::Input(batch)).is_err() {
            return;
        }
    }
}

/// Carry out an effect (and what follows from it) on the disk; `Some` when the session ends.
fn carry_out(app: &mut App, session: &mut Session, mut effect: Effect) -> Option<Exit> {
    loop {
        match effect {
            Effect::None => return None,
            Effect::Quit => return Some(Exit::Quit),
            other => effect = session::perform(app, session, other),
        }
    }
}

fn event_loop(
    terminal: &mut Term,
    app: &mut App,
    session: &mut Session,
    rx: &Receiver<LoopEvent>,
) -> io::Result<Exit> {
    terminal.draw(|f| view::draw(f, app))?;
    let mut seen = app.revision();
    // (first unwritten edit, last edit) while the recovery file is behind the document.
    let mut pending: Option<(Instant, Instant)> = None;
    loop {
        let deadline =
            pending.map(|(first, last)| (last + RECOVERY_DELAY).min(first + RECOVERY_MAX_DELAY));
        let first = match deadline {
            None => rx
                .recv()
                .map_err(|_| io::Error::other("the event channel closed"))?,
            Some(d) => match rx.recv_timeout(d.saturating_duration_since(Instant::now())) {
                Ok(ev) => ev,
                Err(RecvTimeoutError::Timeout) => {
                    pending = None;
                    if let Kept::Failed(e) = session.update_recovery(app) {
                        app.note_error(format!("could not write the recovery file: {e}"));
                        terminal.draw(|f| view::draw(f, app))?;
                    }
                    continue;
                }
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(io::Error::other("the event channel closed"));
                }
            },
        };
        let mut redraw = false;
        let mut next = Some(first);
        while let Some(ev) = next.take().or_else(|| rx.try_recv().ok()) {
            match ev {
                LoopEvent::Input(batch) => {
                    redraw = true;
                    for input in batch {
                        let effect = match input {
                            Input::Key(k) => handle_key(app, k),
                            Input::Paste(text) => {
                                paste(app, &text);
                                Effect::None
                            }
                            Input::Redraw => Effect::None,
                        };
                        if let Some(exit) = carry_out(app, session, effect) {
                            return Ok(exit);
                        }
                    }
                }
                LoopEvent::Background => {
                    redraw = true;
                    app.receive_background();
                }
                LoopEvent::Signal(sig) => return Ok(Exit::Signal(sig)),
                LoopEvent::InputEnded(why) => return Ok(lost(rx, why)),
            }
        }
        if app.revision() != seen {
            seen = app.revision();
            let now = Instant::now();
            pending = Some(match pending {
                Some((first, _)) => (first, now),
                None => (now, now),
            });
        }
        if redraw {
            terminal.draw(|f| view::draw(f, app))?;
        }
    }
}

/// The terminal can no longer be read. On a hang-up the SIGHUP is usually on its way: wait a
/// moment for it, so the exit names it.
fn lost(rx: &Receiver<LoopEvent>, why: String) -> Exit {
    let until = Instant::now() + Duration::from_millis(300);
    while let Ok(ev) = rx.recv_timeout(until.saturating_duration_since(Instant::now())) {
        if let LoopEvent::Signal(sig) = ev {
            return Exit::Signal(sig);
        }
    }
    Exit::TerminalLost(why)
}
