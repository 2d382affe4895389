//! The status bar: file, modified marker, analysis, the last message (or the open prompt),
//! and the help hint. Every key it mentions comes from the key table.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Position, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use super::Theme;
use crate::tui::action::Action;
use crate::tui::app::{App, InputMode, fields};
use crate::tui::keymap::{self, Mode};

/// The hint line of normal mode: `Tab panel  Enter edit  ...` (the help key has its own place).
pub fn hint_line() -> String {
    let help = keymap::hint_for(Mode::Normal, Action::Help);
    let parts: Vec<String> = keymap::hints(Mode::Normal)
        .into_iter()
        .map(|(k, label)| format!("{k} {label}"))
        .filter(|h| Some(h) != help.as_ref())
        .collect();
    format!(" {}", parts.join("  "))
}

/// The keys of a prompt: `Enter accept, Esc cancel`.
fn prompt_keys(mode: Mode) -> String {
    keymap::hints(mode)
        .into_iter()
        .map(|(k, label)| format!("{k} {label}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Two lines: the message (or open prompt) across the full width, then file, analysis and the
/// help hint.
pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let [msg, bar] = Layout::vertical([Constraint::Length(1), Constraint::Length(1)]).areas(area);
    let a = app.analysis();
    let left = format!(
        " {}{} | {} {} N={} M={} {}",
        app.name(),
        if app.modified() { " [+] modified" } else { "" },
        a.case,
        a.coupling,
        a.bending_modes,
        a.torsion_modes,
        a.basis
    );
    let hint = format!(
        " {} ",
        keymap::hint_for(Mode::Normal, Action::Help).unwrap_or_default()
    );
    // The flutter speed (models with aero data) keeps its place; the left part is cut first.
    let flutter = super::flutter::status_text(app)
        .map(|t| format!(" | {t}"))
        .unwrap_or_default();
    let [l, fl, r] = Layout::horizontal([
        Constraint::Min(1),
        Constraint::Length(flutter.chars().count() as u16),
        Constraint::Length(hint.len() as u16),
    ])
    .areas(bar);
    f.render_widget(Paragraph::new(left).style(theme.header()), l);
    f.render_widget(Paragraph::new(flutter).style(theme.header()), fl);
    f.render_widget(Paragraph::new(hint).style(theme.cursor()), r);
    match app.mode() {
        InputMode::Edit { target, input } => {
            let label = format!(" edit {} = ", fields::describe(*target, app.model()));
            let tail = format!("   ({})", prompt_keys(Mode::Edit));
            prompt(f, msg, &label, input, &tail);
        }
        InputMode::SaveAs { input } => {
            let tail = format!("   ({})", prompt_keys(Mode::SaveAs));
            prompt(f, msg, " save as: ", input, &tail);
        }
        InputMode::ConfirmQuit
        | InputMode::Overwrite { .. }
        | InputMode::ChangedOnDisk { .. }
        | InputMode::ConfirmReload { .. }
        | InputMode::Recover => {
            let t = question(app).unwrap_or_default();
            f.render_widget(Paragraph::new(t).style(theme.error()), msg);
        }
        _ => {
            let (text, style) = match (app.message(), app.solve_error()) {
                (Some(m), _) if m.error => (format!(" ! {}", m.text), theme.error()),
                (_, Some(e)) => (
                    format!(" ! cannot solve: {e} (showing the last good solution)"),
                    theme.error(),
                ),
                (Some(m), None) => (format!(" {}", m.text), Default::default()),
                (None, None) => (hint_line(), theme.dim()),
            };
            f.render_widget(Paragraph::new(text).style(style), msg);
        }
    }
}

/// The line of an open question: what it asks, its answers from the key table, and that no
/// other key answers it.
pub fn question(app: &App) -> Option<String> {
    let mode = app.mode().keymap_mode();
    let ask = match app.mode() {
        InputMode::ConfirmQuit => "unsaved changes".to_string(),
        InputMode::Overwrite { path } => format!("{} exists", path.display()),
        InputMode::ChangedOnDisk { path, what } => format!("{} {what}", path.display()),
        InputMode::ConfirmReload { path } => {
            format!("reload {} and lose the workbench's edits?", path.display())
        }
        InputMode::Recover => "unsaved edits of this model from an earlier session".to_string(),
        _ => return None,
    };
    Some(format!(
        " {ask}: {} (only these keys answer)",
        prompt_keys(mode)
    ))
}

fn prompt(f: &mut Frame, area: Rect, label: &str, input: &tui_input::Input, tail: &str) {
    let width = area.width.saturating_sub(label.chars().count() as u16 + 1) as usize;
    let scroll = input.visual_scroll(width);
    let line = Line::from(vec![
        Span::raw(label.to_string()),
        Span::raw(input.value().chars().skip(scroll).collect::<String>()),
        Span::raw(tail.to_string()),
    ]);
    f.render_widget(Paragraph::new(line), area);
    let x = area.x + label.chars().count() as u16 + (input.visual_cursor() - scroll) as u16;
    f.set_cursor_position(Position::new(
        x.min(area.x + area.width.saturating_sub(1)),
        area.y,
    ));
}
