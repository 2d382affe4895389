//! `wingmodes [MODEL]`: open the workbench. The model is loaded (and a bad one refused with
//! its one-line error) before the terminal is switched to raw mode. When the session ends by a
//! signal, a lost terminal or a panic, the terminal is restored, the unsaved edits are in the
//! recovery file, and the exit status says how it ended (128 + the signal's number; 1; 101).

use std::path::Path;

use wingmodes::tui::session::{self, Exit, Kept};
use wingmodes::tui::terminal;

use super::{EXIT_INPUT, Failure};

/// Exit status after a panic (the same as an uncaught Rust panic).
pub const EXIT_PANIC: u8 = 101;

pub fn run(path: Option<&Path>, ascii: bool) -> Result<(), Failure> {
    let (mut app, session) = session::open(path, true).map_err(|e| e.to_string())?;
    let from_stdin = path.is_some_and(|p| p.as_os_str() == "-");
    // Without a terminal to draw on, the setup would write its escape codes into a file or a
    // pipe before failing: say so at once instead. (Keys come from the controlling terminal,
    // so standard input may be the model, `wingmodes - < wing.yaml`.)
    use std::io::IsTerminal;
    if !std::io::stdout().is_terminal() {
        return Err(
            "the workbench needs a terminal, and standard output is not one (wingmodes render MODEL prints frames without one)"
                .to_string()
                .into(),
        );
    }
    app.set_ascii(ascii);
    app.set_color(std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty()));
    let (exit, kept) = terminal::run(app, session).map_err(|e| {
        format!("cannot run the workbench in this terminal: {e} (wingmodes render MODEL prints frames without one)")
    })?;
    let kept = match kept {
        Kept::Nothing => "there were no unsaved edits".to_string(),
        // A model read from standard input has no file to open again: its recovery file is
        // only named, never offered (the next such session writes over it).
        Kept::Written(p) if from_stdin => format!(
            "the unsaved edits are in {} (a model file: open or copy it; a session on standard input is not offered it, and the next one writes over it)",
            p.display()
        ),
        Kept::Written(p) => format!(
            "the unsaved edits are in {} (opening the model again offers them; it is a model file too)",
            p.display()
        ),
        Kept::Failed(e) => format!("the unsaved edits could not be kept: {e}"),
    };
    let (code, what) = match exit {
        Exit::Quit => return Ok(()),
        Exit::Signal(sig) => (
            (128 + sig).clamp(0, 255) as u8,
            format!("ended by {}", terminal::signal_name(sig)),
        ),
        Exit::TerminalLost(why) => (EXIT_INPUT, format!("the terminal went away ({why})")),
        Exit::Panic => (
            EXIT_PANIC,
            "internal error (a bug; see the message above)".into(),
        ),
    };
    Err(Failure {
        code,
        message: format!("{what}: {kept}"),
    })
}
