//! Dispatch: a key becomes an action through the key table, and [`update`] carries the action
//! out on the state. Pure apart from the returned [`Effect`].

use tui_input::Input;

use super::fields::{self, STATION_COLUMNS};
use super::state::{App, Change, Effect, InputMode, MAX_PROMPT_CHARS, Panel};
use crate::model::{MAX_MODES, num};
use crate::solver::Analysis;
use crate::tui::action::{Action, Dir, InputRequest};
use crate::tui::input::Key;
use crate::tui::keymap;

/// The action a key means in the app's current mode (None: the key means nothing here).
pub fn action_for(app: &App, key: Key) -> Option<Action> {
    keymap::action_for(app.mode().keymap_mode(), key)
}

/// A key press, start to end: look it up, carry it out, return what the caller must do.
pub fn handle_key(app: &mut App, key: Key) -> Effect {
    match action_for(app, key) {
        Some(action) => update(app, action),
        None => Effect::None,
    }
}

/// Apply one action. Pure apart from the returned effect.
pub fn update(app: &mut App, action: Action) -> Effect {
    let effect = act(app, action);
    app.refresh_derived();
    effect
}

fn act(app: &mut App, action: Action) -> Effect {
    match action {
        Action::Move(d) => move_cursor(app, d),
        Action::NextPanel => app.focus = app.focus.next(),
        Action::PrevPanel => app.focus = app.focus.prev(),
        Action::Edit => open_edit(app),
        Action::Scale(f) => scale(app, f),
        Action::InsertStation => insert_station(app),
        Action::DeleteStation => delete_station(app),
        Action::CycleCase => cycle(app, |a| a.case = a.case.next(), "case"),
        Action::CycleCoupling => cycle(app, |a| a.coupling = a.coupling.next(), "coupling"),
        Action::CycleBasis => {
            let mut a = app.analysis;
            a.basis = a.basis.next();
            match app.set_analysis(a) {
                Ok(()) => app.info(format!("basis: {}", a.basis)),
                Err(e) => app.error(format!("refused: {e}")),
            }
        }
        Action::BendingModes(d) => change_terms(app, d, true),
        Action::TorsionModes(d) => change_terms(app, d, false),
        Action::SelectMode(n) => select_mode(app, n),
        Action::Baseline => {
            if app.set_baseline() {
                app.info(
                    "baseline set: each mode is matched to the baseline's by shape (MAC) for the change column",
                );
            }
            app.set_flutter_baseline();
        }
        Action::ToggleSensitivity => {
            app.show_sensitivity = !app.show_sensitivity;
            app.info(if app.show_sensitivity {
                "sensitivities: (p/f)(df/dp) of the selected mode, for the column under the cursor"
            } else {
                "sensitivities hidden"
            });
        }
        Action::Undo => travel(app, true),
        Action::Redo => travel(app, false),
        Action::Save => return save(app),
        Action::SaveAs => {
            let start = app
                .path
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_else(|| "wing.yaml".into());
            app.mode = InputMode::SaveAs {
                input: Input::new(start),
            };
        }
        Action::Quit => {
            if app.modified() {
                app.mode = InputMode::ConfirmQuit;
            } else {
                return Effect::Quit;
            }
        }
        Action::QuitNow => return Effect::Quit,
        Action::SaveAndQuit => {
            app.mode = InputMode::Normal;
            app.quit_after_save = true;
            return save(app);
        }
        Action::Help => app.mode = InputMode::Help,
        Action::ToggleUnits => app.show_rad = !app.show_rad,
        Action::ToggleFlutter => app.toggle_flutter(),
        Action::Input(req) => input(app, req),
        Action::Accept => return accept(app),
        Action::Cancel => cancel(app),
        Action::Overwrite => {
            if let InputMode::Overwrite { path } | InputMode::ChangedOnDisk { path, .. } =
                std::mem::replace(&mut app.mode, InputMode::Normal)
            {
                return Effect::Overwrite(path);
            }
        }
        Action::Reload => {
            if let InputMode::ChangedOnDisk { path, .. } = &app.mode {
                app.mode = InputMode::ConfirmReload { path: path.clone() };
            }
        }
        Action::ConfirmReload => {
            if let InputMode::ConfirmReload { path } =
                std::mem::replace(&mut app.mode, InputMode::Normal)
            {
                return Effect::Reload(path);
            }
        }
        Action::Recover => app.recover(),
        Action::Compare => {
            app.mode = InputMode::Compare {
                lines: app.compare_lines(),
            }
        }
        Action::DiscardRecovery => return Effect::DiscardRecovery,
    }
    Effect::None
}

/// Close a prompt or question: nothing changes (the compare view goes back to its question).
fn cancel(app: &mut App) {
    let was = std::mem::replace(&mut app.mode, InputMode::Normal);
    match was {
        InputMode::Compare { .. } => app.mode = InputMode::Recover,
        InputMode::Overwrite { .. }
        | InputMode::ChangedOnDisk { .. }
        | InputMode::ConfirmReload { .. } => {
            app.quit_after_save = false;
            app.info("not saved (the edits stay; w saves them under another name)");
        }
        _ => app.quit_after_save = false,
    }
}

/// Text pasted into the terminal (a bracketed paste: one event however long): typed into the
/// open prompt at its cursor, line breaks and other control characters dropped, at most
/// [`MAX_PROMPT_CHARS`] in all; in normal mode it means nothing, and the status bar says so
/// (a paste is never read as keys).
pub fn paste(app: &mut App, text: &str) {
    let (InputMode::Edit { input, .. } | InputMode::SaveAs { input }) = &mut app.mode else {
        let n = text.chars().count();
        app.error(format!(
            "ignored a paste of {n} characters: paste into a prompt (Enter edits a value, w saves as)"
        ));
        return;
    };
    let value = input.value();
    let cursor = input.cursor();
    let before: String = value.chars().take(cursor).collect();
    let after: String = value.chars().skip(cursor).collect();
    let room = MAX_PROMPT_CHARS.saturating_sub(before.chars().count() + after.chars().count());
    let clean: String = text
        .chars()
        .map(|c| if c == '\t' { ' ' } else { c })
        .filter(|c| !c.is_control())
        .collect();
    let n = clean.chars().count();
    let taken: String = clean.chars().take(room).collect();
    let at = cursor + taken.chars().count();
    *input = Input::new(format!("{before}{taken}{after}")).with_cursor(at);
    if n > room {
        app.error(format!(
            "the paste was cut to {room} of its {n} characters (a prompt holds {MAX_PROMPT_CHARS})"
        ));
    }
}

fn open_edit(app: &mut App) {
    match app.current_target() {
        Some(t) => {
            let text = num(app.value_of(t));
            app.mode = InputMode::Edit {
                target: t,
                input: Input::new(text),
            };
        }
        None => app.info("select a value in Stations or Airplane to edit (Tab)"),
    }
}

fn scale(app: &mut App, f: f64) {
    match app.current_target() {
        Some(t) => {
            let v = app.value_of(t);
            if v == 0.0 {
                app.error("the value is 0: scaling keeps it 0 (Enter to type a value)");
            } else if fields::is_count(t) {
                // A count: the nearest whole number, and at least one step.
                let n = (v * f).round();
                let n = match (n == v, f > 1.0) {
                    (false, _) => n,
                    (true, true) => v + 1.0,
                    (true, false) => v - 1.0,
                };
                app.set_value(t, n);
            } else {
                app.set_value(t, v * f);
            }
        }
        None => app.info("+/- scale the value under the cursor in Stations or Airplane"),
    }
}

fn select_mode(app: &mut App, n: usize) {
    let count = app.solution.as_ref().map_or(0, |s| s.modes().len());
    if n >= 1 && n <= count {
        app.selected = n - 1;
    } else {
        app.error(format!("there is no mode {n} ({count} modes)"));
    }
}

fn save(app: &mut App) -> Effect {
    match app.path.clone() {
        Some(p) => Effect::Save(p),
        None => {
            app.mode = InputMode::SaveAs {
                input: Input::new("wing.yaml".into()),
            };
            app.info("this model has no file yet: save as…");
            Effect::None
        }
    }
}

/// Undo (`back`) or redo one change.
fn travel(app: &mut App, back: bool) {
    let text = match (app.travel(back), back) {
        (true, true) => "undone",
        (true, false) => "redone",
        (false, true) => "nothing to undo",
        (false, false) => "nothing to redo",
    };
    app.info(text);
}

fn move_cursor(app: &mut App, d: Dir) {
    let step = |v: usize, up: bool, len: usize| {
        if up {
            v.saturating_sub(1)
        } else {
            (v + 1).min(len.saturating_sub(1))
        }
    };
    match app.focus {
        Panel::Stations => match d {
            Dir::Up | Dir::Down => app.row = step(app.row, d == Dir::Up, app.model.stations.len()),
            Dir::Left | Dir::Right => {
                app.col = step(app.col, d == Dir::Left, STATION_COLUMNS.len())
            }
        },
        Panel::Airplane => {
            if matches!(d, Dir::Up | Dir::Down) {
                let len = fields::airplane_fields(&app.model).len();
                app.air_row = step(app.air_row, d == Dir::Up, len);
            }
        }
        Panel::Modes => {
            if matches!(d, Dir::Up | Dir::Down) {
                let len = app.solution.as_ref().map_or(0, |s| s.modes().len());
                app.selected = step(app.selected, d == Dir::Up, len);
            }
        }
    }
}

fn insert_station(app: &mut App) {
    let st = &app.model.stations;
    let r = app.row.min(st.len() - 1);
    // Split the interval after the cursor, or before it at the tip; never a step (zero length).
    let pair = if r + 1 < st.len() && st[r + 1].x > st[r].x {
        Some((r, r + 1))
    } else if r >= 1 && st[r].x > st[r - 1].x {
        Some((r - 1, r))
    } else {
        None
    };
    let Some((a, b)) = pair else {
        app.error("no interval to split here (a step: two rows at one x)");
        return;
    };
    let row = st[a].lerp(&st[b], 0.5);
    let what = format!("inserted station at x/L = {:.4}", row.x);
    if app.edit(&what, Change::InsertStation { index: b, row }) {
        app.row = b;
    }
}

fn delete_station(app: &mut App) {
    let n = app.model.stations.len();
    let r = app.row;
    if r == 0 || r + 1 >= n {
        app.error("the root and tip stations cannot be deleted");
        return;
    }
    let row = app.model.stations[r];
    let what = format!("deleted station at x/L = {:.4}", row.x);
    if app.edit(&what, Change::DeleteStation { index: r, row }) {
        app.row = r.min(app.model.stations.len() - 1);
    }
}

/// Step the case or coupling forward, skipping settings that cannot be solved (with the reason).
fn cycle(app: &mut App, step: impl Fn(&mut Analysis), what: &str) {
    let mut a = app.analysis;
    let mut skipped = Vec::new();
    for _ in 0..2 {
        step(&mut a);
        match app.set_analysis(a) {
            Ok(()) => {
                let mut text = format!("{what}: {} {}", a.case, a.coupling);
                if let Some(why) = app.tracking().and_then(|t| t.not_compared) {
                    text.push_str(&format!(" ({why})"));
                }
                if skipped.is_empty() {
                    app.info(text);
                } else {
                    app.info(format!("{text} (skipped {})", skipped.join("; ")));
                }
                return;
            }
            Err(e) => skipped.push(format!("{} {}: {e}", a.case, a.coupling)),
        }
    }
    app.error(format!(
        "no other {what} can be solved: {}",
        skipped.join("; ")
    ));
}

fn change_terms(app: &mut App, delta: i8, bending: bool) {
    let mut a = app.analysis;
    let v = if bending {
        &mut a.bending_modes
    } else {
        &mut a.torsion_modes
    };
    let new = *v as i64 + delta as i64;
    if new < 0 || new > MAX_MODES as i64 {
        app.error(format!(
            "{} stays within 0..{MAX_MODES}",
            if bending { "N" } else { "M" }
        ));
        return;
    }
    *v = new as usize;
    match app.set_analysis(a) {
        Ok(()) => app.info(format!("N = {}, M = {}", a.bending_modes, a.torsion_modes)),
        Err(e) => app.error(format!("refused: {e}")),
    }
}

fn input(app: &mut App, req: InputRequest) {
    if let InputMode::Edit { input, .. } | InputMode::SaveAs { input } = &mut app.mode {
        input.handle(req);
    }
}

fn accept(app: &mut App) -> Effect {
    match std::mem::replace(&mut app.mode, InputMode::Normal) {
        InputMode::Edit { target, input } => {
            // A refused edit closes the prompt; the old value stays and the status bar says why.
            let text = input.value().trim().to_string();
            match text.parse::<f64>() {
                Ok(v) => {
                    app.set_value(target, v);
                }
                Err(_) => app.error(format!(
                    "refused: {}: '{text}' is not a number",
                    fields::describe(target, &app.model)
                )),
            }
        }
        InputMode::SaveAs { input } => {
            let text = input.value().trim().to_string();
            if text.is_empty() {
                app.error("give a file name");
                app.mode = InputMode::SaveAs { input };
            } else {
                return Effect::SaveAs(text);
            }
        }
        other => app.mode = other,
    }
    Effect::None
}
