//! Helpers shared by the workbench tests that drive the app with its disk side.

#![cfg(feature = "tui")]

use wingmodes::tui::session::{self, Session};
use wingmodes::tui::{App, Effect, action_for, input, update};

/// Press keys as the terminal loop does: each effect is carried out on the disk at once.
/// Returns whether the keys quit.
pub fn press_session(app: &mut App, s: &mut Session, keys: &str) -> bool {
    for key in input::parse(keys).unwrap() {
        let Some(a) = action_for(app, key) else {
            continue;
        };
        let mut e = update(app, a);
        loop {
            match e {
                Effect::None => break,
                Effect::Quit => return true,
                other => e = session::perform(app, s, other),
            }
        }
    }
    false
}

/// The status bar's message (empty when there is none).
pub fn message(app: &App) -> String {
    app.message().map(|m| m.text.clone()).unwrap_or_default()
}

/// The lines that differ: removed and added, between the common first and last lines.
pub fn line_diff(a: &str, b: &str) -> (Vec<String>, Vec<String>) {
    let a: Vec<&str> = a.lines().collect();
    let b: Vec<&str> = b.lines().collect();
    let mut pre = 0;
    while pre < a.len() && pre < b.len() && a[pre] == b[pre] {
        pre += 1;
    }
    let mut suf = 0;
    while suf < a.len() - pre && suf < b.len() - pre && a[a.len() - 1 - suf] == b[b.len() - 1 - suf]
    {
        suf += 1;
    }
    let own = |v: &[&str]| v.iter().map(|s| s.to_string()).collect();
    (own(&a[pre..a.len() - suf]), own(&b[pre..b.len() - suf]))
}
