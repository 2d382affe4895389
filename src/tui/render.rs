//! Frames drawn into a test backend, as plain text: for `wingmodes render`, docs and snapshot
//! tests. Replaying keys here never saves and never touches the terminal.

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;

use crate::tui::app::{App, Effect, handle_key};
use crate::tui::input::Key;
use crate::tui::view;

/// Draw the app into a `width × height` buffer.
pub fn frame(app: &App, width: u16, height: u16) -> Buffer {
    let mut terminal = match Terminal::new(TestBackend::new(width, height)) {
        Ok(t) => t,
        Err(e) => match e {},
    };
    // Drawing into a test backend cannot fail.
    let _ = terminal.draw(|f| view::draw(f, app));
    terminal.backend().buffer().clone()
}

/// The buffer's text, one line per row, trailing blanks trimmed.
pub fn buffer_text(buf: &Buffer) -> String {
    let area = buf.area;
    let mut out = String::new();
    for y in area.top()..area.bottom() {
        let mut line = String::new();
        for x in area.left()..area.right() {
            line.push_str(buf[(x, y)].symbol());
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// How long a headless replay waits at most for the pending background job (the error
/// estimates, the flutter analysis) before the frame is drawn without it.
pub const BACKGROUND_WAIT: std::time::Duration = std::time::Duration::from_secs(60);

/// Apply keys as a user would, then wait for the pending background job, so that the frame
/// drawn next is the same on every run. Nothing that touches the disk is carried out (the
/// status bar says what would have been); a quit ends the replay. Returns whether the replay
/// reached a quit.
pub fn replay(app: &mut App, keys: &[Key]) -> bool {
    let mut quit = false;
    for &key in keys {
        let not_done = match handle_key(app, key) {
            Effect::None => continue,
            Effect::Quit => {
                quit = true;
                break;
            }
            Effect::Save(path) | Effect::Overwrite(path) => {
                format!("not saved to {}", path.display())
            }
            Effect::SaveAs(name) => format!("not saved as {name}"),
            Effect::Reload(path) => format!("not reloaded from {}", path.display()),
            Effect::DiscardRecovery => "the recovery file was not removed".to_string(),
            Effect::Export(e) => {
                let names: Vec<String> = e
                    .free_paths(|p| p.symlink_metadata().is_ok())
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect();
                format!("not exported (would write {})", names.join(", "))
            }
        };
        app.note(format!("render never writes files: {not_done}"));
    }
    app.wait_background(BACKGROUND_WAIT);
    quit
}
