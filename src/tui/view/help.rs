//! The `?` overlay: every key of normal mode and of the prompts, from the key table, wrapped
//! to the terminal and scrolled with `j`/`k` when it is taller than the screen.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::widgets::{Clear, Paragraph};

use super::{Theme, centered};
use crate::tui::format::wrap;
use crate::tui::keymap::{self, HelpLine};

/// The widest the keys column gets (longer key lists wrap in it).
const KEYS_MAX: usize = 24;

/// The overlay's lines for a text width of `width` characters: each binding's keys in a
/// column, its description beside them (continued under itself when it wraps).
pub fn lines(width: usize) -> Vec<String> {
    let help = keymap::help_lines();
    let key_w = help
        .iter()
        .filter_map(|l| match l {
            HelpLine::Keys(k, _) => Some(k.chars().count()),
            _ => None,
        })
        .max()
        .unwrap_or(0)
        .min(KEYS_MAX)
        .min(width / 3);
    let mut out = Vec::new();
    for l in help {
        match l {
            HelpLine::Keys(k, what) => {
                let text_w = width.saturating_sub(key_w + 2).max(10);
                let mut keys = wrap(&k, key_w.max(1)).into_iter();
                for (j, part) in wrap(what, text_w).into_iter().enumerate() {
                    let k = keys.next().unwrap_or_default();
                    let _ = j;
                    out.push(format!(" {k:<key_w$} {part}"));
                }
                for k in keys {
                    out.push(format!(" {k}"));
                }
            }
            HelpLine::Text(t) => out.extend(
                wrap(t, width.saturating_sub(1))
                    .into_iter()
                    .map(|l| format!(" {l}")),
            ),
            HelpLine::Blank => out.push(String::new()),
        }
    }
    out
}

pub fn draw(f: &mut Frame, area: Rect, scroll: u16, theme: &Theme) {
    // As wide as the longest line needs, within the screen (borders and a margin: 3).
    let natural = lines(usize::MAX / 4)
        .iter()
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(0);
    let w = (natural + 3).min(area.width as usize) as u16;
    let text = lines(w.saturating_sub(3) as usize);
    let h = (text.len() as u16 + 2).min(area.height);
    let rect = centered(area, w, h);
    let visible = h.saturating_sub(2) as usize;
    let last_top = text.len().saturating_sub(visible);
    let top = (scroll as usize).min(last_top);
    let title = if text.len() > visible {
        format!(
            "Keys (lines {}-{} of {}: j k scroll)",
            top + 1,
            top + visible,
            text.len()
        )
    } else {
        "Keys".to_string()
    };
    f.render_widget(Clear, rect);
    f.render_widget(
        Paragraph::new(text[top..].join("\n")).block(theme.block(title, true)),
        rect,
    );
}
