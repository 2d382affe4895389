//! The `?` overlay: every key.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::widgets::{Clear, Paragraph};

use super::{Theme, centered};

pub const KEYS: &[(&str, &str)] = &[
    ("arrows hjkl", "move the cursor"),
    ("Tab S-Tab", "next / previous panel"),
    ("Enter", "edit the value (Enter accepts, Esc cancels)"),
    ("+ -", "scale the value by 1.05 / divide by 1.05"),
    ("i d", "insert a station (interpolated) / delete one"),
    ("c", "case: symmetric > antisymmetric > cantilever"),
    ("K", "coupling: coupled > bending > torsion"),
    ("[ ]", "fewer / more bending functions N"),
    ("{ }", "fewer / more torsion functions M"),
    ("1-9", "select mode n (or Up/Down in Modes)"),
    ("b", "set the baseline for the change column"),
    ("u Ctrl-r", "undo / redo (every edit)"),
    ("r", "frequency axis in Hz / rad/s"),
    ("s w", "save / save as"),
    ("q Ctrl-c", "quit (asks if there are unsaved changes)"),
    ("?", "this help (any key closes it)"),
];

pub fn draw(f: &mut Frame, area: Rect, theme: &Theme) {
    let rect = centered(area, 62, KEYS.len() as u16 + 4);
    let mut text = String::new();
    for (k, what) in KEYS {
        text.push_str(&format!(" {k:<11} {what}\n"));
    }
    text.push_str("\n zeros of D are numbered by mode; [n] is the selected one");
    f.render_widget(Clear, rect);
    f.render_widget(Paragraph::new(text).block(theme.block("Keys", true)), rect);
}
