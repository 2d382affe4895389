//! The real terminal: raw mode and the alternate screen, restored on every exit path (normal
//! quit, Ctrl-c, error, and panic through ratatui's hook). The loop blocks on input — no timer,
//! zero CPU while idle — and redraws only after an event or a resize.

use std::io;

use ratatui::crossterm::event::{self, Event};
use ratatui::layout::Rect;
use ratatui::{DefaultTerminal, TerminalOptions, Viewport};

use crate::tui::action::action_for;
use crate::tui::app::{App, Effect, update};
use crate::tui::view;

/// Run the workbench until the user quits.
pub fn run(mut app: App) -> io::Result<()> {
    let mut terminal = match ratatui::try_init() {
        Ok(t) => t,
        Err(e) => {
            // Raw mode may be on even though the alternate screen failed.
            let _ = ratatui::try_restore();
            return Err(e);
        }
    };
    // A pseudo-terminal with no size reports 0×0: fall back to 80×24.
    if terminal
        .size()
        .map_or(true, |s| s.width == 0 || s.height == 0)
    {
        ratatui::try_restore()?;
        terminal = ratatui::try_init_with_options(TerminalOptions {
            viewport: Viewport::Fixed(Rect::new(0, 0, 80, 24)),
        })?;
    }
    let result = event_loop(&mut terminal, &mut app);
    let restored = ratatui::try_restore();
    result.and(restored)
}

fn event_loop(terminal: &mut DefaultTerminal, app: &mut App) -> io::Result<()> {
    terminal.draw(|f| view::draw(f, app))?;
    loop {
        match event::read()? {
            Event::Key(key) => {
                let Some(action) = action_for(app, key) else {
                    continue;
                };
                let mut effect = update(app, action);
                loop {
                    match effect {
                        Effect::None => break,
                        Effect::Quit => return Ok(()),
                        Effect::Save(path) => {
                            let result = app.document().save(&path);
                            effect = app.saved(path, result);
                        }
                    }
                }
            }
            Event::Resize(..) => {}
            _ => continue,
        }
        terminal.draw(|f| view::draw(f, app))?;
    }
}
