//! Dispatch: a key becomes an action through the key table, and [`update`] carries the action
//! out on the state. Pure apart from the returned [`Effect`].

use tui_input::Input;

use super::expr::{self, EditExpr};
use super::fields;
use super::state::App;
use super::types::{Change, Effect, InputMode, MAX_PROMPT_CHARS, Panel};
use crate::model::{Field, MAX_MODES, PointMassField, StationField, num};
use crate::solver::Analysis;
use crate::tui::action::{Action, Dir, InputRequest};
use crate::tui::input::Key;
use crate::tui::keymap;

/// The action a key means in the app's current mode (None: the key means nothing here).
pub fn action_for(app: &App, key: Key) -> Option<Action> {
    keymap::action_for(app.mode().keymap_mode(), key)
}

/// A key press, start to end: look it up, carry it out, return what the caller must do. A key
/// that means nothing in normal mode still ends the last action's message (it is about that
/// action, not this key).
pub fn handle_key(app: &mut App, key: Key) -> Effect {
    match action_for(app, key) {
        Some(action) => update(app, action),
        None => {
            if matches!(app.view.mode, InputMode::Normal) {
                app.view.message = None;
            }
            Effect::None
        }
    }
}

/// How long an export waits at most for the error estimates of the solution on screen
/// (without them it is written with the column empty and `error_estimates: pending`).
pub const EXPORT_WAIT: std::time::Duration = std::time::Duration::from_secs(3);

/// Apply one action. Pure apart from the returned effect. The status message is about the
/// last action: every action clears it first (and may set its own).
pub fn update(app: &mut App, action: Action) -> Effect {
    app.view.message = None;
    let effect = act(app, action);
    app.refresh_derived();
    effect
}

fn act(app: &mut App, action: Action) -> Effect {
    match action {
        Action::Move(d) => move_cursor(app, d),
        Action::NextPanel => {
            app.view.visual = None;
            app.view.focus = app.view.focus.next()
        }
        Action::PrevPanel => {
            app.view.visual = None;
            app.view.focus = app.view.focus.prev()
        }
        Action::Edit => open_edit(app),
        Action::Scale(f) => scale(app, f),
        Action::Insert => match app.view.focus {
            Panel::Stations => insert_station(app),
            Panel::Airplane => add_point_mass(app),
            Panel::Modes => app.info("i and d add and delete rows in Stations and Airplane (Tab)"),
        },
        Action::Delete => match app.view.focus {
            Panel::Stations => delete_station(app),
            Panel::Airplane => delete_point_mass(app),
            Panel::Modes => app.info("i and d add and delete rows in Stations and Airplane (Tab)"),
        },
        Action::Visual => visual(app),
        Action::Split => split_station(app),
        Action::Rename => rename(app),
        Action::Export => {
            // The error estimates of what is on screen are part of the export: give the
            // background worker (about 30 ms) the time to finish them.
            app.wait_background(EXPORT_WAIT);
            match super::export::export(app) {
                Some(e) => return Effect::Export(e),
                None => app.error("nothing to export: the model has no solution yet"),
            }
        }
        Action::Scroll(d) => {
            if let InputMode::Help { scroll } = &mut app.view.mode {
                let last = crate::tui::keymap::help_lines().len().saturating_sub(1) as i32;
                *scroll = (*scroll as i32 + d as i32).clamp(0, last) as u16;
            }
        }
        Action::CycleCase => cycle(app, |a| a.case = a.case.next(), "case"),
        Action::CycleCoupling => cycle(app, |a| a.coupling = a.coupling.next(), "coupling"),
        Action::CycleBasis => {
            let mut a = app.doc.analysis;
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
            app.view.show_sensitivity = !app.view.show_sensitivity;
            app.info(match (app.view.show_sensitivity, app.flutter_shown()) {
                (true, true) => {
                    "sensitivities: (p/V)(dV/dp) of the flutter speed, for the column under the cursor and on the Airplane rows"
                }
                (true, false) => {
                    "sensitivities: (p/f)(df/dp) of the selected mode, for the column under the cursor"
                }
                (false, _) => "sensitivities hidden",
            });
            app.request_flutter_extras();
            app.view.col = app.view.col.min(fields::station_columns(app) - 1);
        }
        Action::Undo => travel(app, true),
        Action::Redo => travel(app, false),
        Action::Save => return save(app),
        Action::SaveAs => {
            let start = app
                .doc
                .path
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_else(|| "wing.yaml".into());
            app.view.mode = InputMode::SaveAs {
                input: Input::new(start),
                replace: true,
            };
        }
        Action::Quit => {
            if app.modified() {
                app.view.mode = InputMode::ConfirmQuit;
            } else {
                return Effect::Quit;
            }
        }
        Action::QuitNow => return Effect::Quit,
        Action::SaveAndQuit => {
            app.view.mode = InputMode::Normal;
            app.doc.quit_after_save = true;
            return save(app);
        }
        Action::Help => app.view.mode = InputMode::Help { scroll: 0 },
        Action::ToggleUnits => app.view.show_rad = !app.view.show_rad,
        Action::ToggleFlutter => {
            app.toggle_flutter();
            app.request_flutter_extras();
            app.view.col = app.view.col.min(fields::station_columns(app) - 1);
        }
        Action::ToggleBoundary => app.toggle_boundary(),
        Action::Input(req) => input(app, req),
        Action::Accept => return accept(app),
        Action::Cancel => cancel(app),
        Action::Overwrite => {
            if let InputMode::Overwrite { path } | InputMode::ChangedOnDisk { path, .. } =
                std::mem::replace(&mut app.view.mode, InputMode::Normal)
            {
                return Effect::Overwrite(path);
            }
        }
        Action::Reload => {
            if let InputMode::ChangedOnDisk { path, .. } = &app.view.mode {
                app.view.mode = InputMode::ConfirmReload { path: path.clone() };
            }
        }
        Action::ConfirmReload => {
            if let InputMode::ConfirmReload { path } =
                std::mem::replace(&mut app.view.mode, InputMode::Normal)
            {
                return Effect::Reload(path);
            }
        }
        Action::Recover => app.recover(),
        Action::Compare => {
            app.view.mode = InputMode::Compare {
                lines: app.compare_lines(),
            }
        }
        Action::DiscardRecovery => return Effect::DiscardRecovery,
    }
    Effect::None
}

/// Close a prompt or question: nothing changes (the compare view goes back to its question).
fn cancel(app: &mut App) {
    let was = std::mem::replace(&mut app.view.mode, InputMode::Normal);
    match was {
        InputMode::Compare { .. } => app.view.mode = InputMode::Recover,
        InputMode::Normal if app.view.visual.is_some() => {
            app.view.visual = None;
            app.info("selection ended");
        }
        InputMode::Overwrite { .. }
        | InputMode::ChangedOnDisk { .. }
        | InputMode::ConfirmReload { .. } => {
            app.doc.quit_after_save = false;
            app.info("not saved (the edits stay; w saves them under another name)");
        }
        _ => app.doc.quit_after_save = false,
    }
}

/// Text pasted into the terminal (a bracketed paste: one event however long): typed into the
/// open prompt at its cursor, line breaks and other control characters dropped, at most
/// [`MAX_PROMPT_CHARS`] in all; in normal mode it means nothing, and the status bar says so
/// (a paste is never read as keys).
pub fn paste(app: &mut App, text: &str) {
    if let InputMode::Edit { input, replace, .. } | InputMode::SaveAs { input, replace } =
        &mut app.view.mode
        && *replace
    {
        // The prefilled value is selected: a paste replaces it.
        *replace = false;
        input.handle(InputRequest::DeleteLine);
    }
    if let InputMode::Rename { input, replace, .. } = &mut app.view.mode
        && *replace
    {
        *replace = false;
        input.handle(InputRequest::DeleteLine);
    }
    if matches!(app.view.mode, InputMode::Normal) && app.view.focus == Panel::Stations {
        paste_rows(app, text);
        return;
    }
    let (InputMode::Edit { input, .. }
    | InputMode::SaveAs { input, .. }
    | InputMode::Rename { input, .. }) = &mut app.view.mode
    else {
        let n = text.chars().count();
        app.error(format!(
            "ignored a paste of {n} characters: paste into a prompt (Enter edits a value, w saves as), or a table of rows onto Stations"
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

/// The selected station rows, when the focus is on Stations and a selection is being made.
fn selected_rows(app: &App) -> Option<(usize, usize)> {
    (app.view.focus == Panel::Stations)
        .then(|| app.selection())
        .flatten()
}

/// `stations[5..=10].GJ` (or `stations[5].GJ` for one row).
fn rows_name(first: usize, last: usize, q: StationField) -> String {
    if first == last {
        Field::Station(first, q).to_string()
    } else {
        format!("stations[{first}..={last}].{}", q.name())
    }
}

fn open_edit(app: &mut App) {
    match app.current_target() {
        Some(t) => {
            let text = num(app.value_of(t));
            app.view.mode = InputMode::Edit {
                target: t,
                input: Input::new(text),
                replace: true,
                rows: selected_rows(app),
            };
        }
        None => app.info("select a value in Stations or Airplane to edit (Tab)"),
    }
}

/// Apply an edit to the field under the cursor, or to its column in every selected row (one
/// undo step; refused as a whole when any cell would break the model).
fn apply_edit(app: &mut App, target: Field, rows: Option<(usize, usize)>, e: EditExpr) {
    match (target, rows) {
        (Field::Station(_, q), Some((first, last))) => {
            let cells: Vec<(Field, f64, f64)> = (first..=last)
                .map(|r| {
                    let f = Field::Station(r, q);
                    let old = app.value_of(f);
                    (f, old, e.apply(old))
                })
                .collect();
            let n = cells.len();
            let name = rows_name(first, last, q);
            let what = if e.is_relative() {
                format!("{name} {e} ({n} rows)")
            } else {
                format!("{name} = {e} ({n} rows)")
            };
            if !app.edit(&what, Change::Values(cells)) && app.view.message.is_none() {
                app.info(format!(
                    "{name}: nothing changed (every value stays as it is)"
                ));
            }
        }
        _ => {
            let old = app.value_of(target);
            let name = fields::describe(target, &app.doc.model);
            if e.is_relative() && old == 0.0 {
                app.error(format!(
                    "{name} is 0, so {e} keeps it 0 (type a number to set it)"
                ));
                return;
            }
            let new = e.apply(old);
            if fields::is_count(target) {
                // A count: whole numbers only (a fraction is refused there, with the reason).
                app.set_value(target, new);
                return;
            }
            let what = if e.is_relative() {
                format!("{name} = {} ({e})", num(new))
            } else {
                format!("{name} = {}", num(new))
            };
            if !app.edit(
                &what,
                Change::Value {
                    field: target,
                    old,
                    new,
                },
            ) && app.view.message.is_none()
            {
                app.info(format!("{name} = {}: nothing changed", num(old)));
            }
        }
    }
}

fn scale(app: &mut App, f: f64) {
    let Some(t) = app.current_target() else {
        app.info("+/- scale the value under the cursor in Stations or Airplane");
        return;
    };
    let rows = selected_rows(app);
    let e = if f >= 1.0 {
        EditExpr::Step { x: f, up: true }
    } else {
        // 1/(1/1.05) need not be 1.05 to the last bit; the key means 1.05.
        EditExpr::Step {
            x: format!("{:.14e}", 1.0 / f).parse().unwrap_or(1.0 / f),
            up: false,
        }
    };
    let v = app.value_of(t);
    if rows.is_none() && v == 0.0 {
        app.error("the value is 0: scaling keeps it 0 (Enter to type a value)");
        return;
    }
    if fields::is_count(t) {
        // A count: the nearest whole number, and at least one step.
        let n = (v * f).round();
        let n = match (n == v, f > 1.0) {
            (false, _) => n,
            (true, true) => v + 1.0,
            (true, false) => v - 1.0,
        };
        app.set_value(t, n);
        return;
    }
    apply_edit(app, t, rows, e);
}

fn select_mode(app: &mut App, n: usize) {
    let count = app.results.solution.as_ref().map_or(0, |s| s.modes().len());
    if n >= 1 && n <= count {
        app.view.selected = n - 1;
    } else {
        app.error(format!("there is no mode {n} ({count} modes)"));
    }
}

fn save(app: &mut App) -> Effect {
    match app.doc.path.clone() {
        Some(p) => Effect::Save(p),
        None => {
            app.view.mode = InputMode::SaveAs {
                input: Input::new("wing.yaml".into()),
                replace: true,
            };
            app.info("this model has no file yet: save as…");
            Effect::None
        }
    }
}

/// Undo (`back`) or redo one change (a selection ends: the rows may have moved).
fn travel(app: &mut App, back: bool) {
    app.view.visual = None;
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
    match app.view.focus {
        Panel::Stations => match d {
            Dir::Up | Dir::Down => {
                app.view.row = step(app.view.row, d == Dir::Up, app.doc.model.stations.len())
            }
            Dir::Left | Dir::Right => {
                app.view.col = step(app.view.col, d == Dir::Left, fields::station_columns(app))
            }
        },
        Panel::Airplane => {
            if matches!(d, Dir::Up | Dir::Down) {
                let len = fields::airplane_fields(&app.doc.model).len();
                app.view.air_row = step(app.view.air_row, d == Dir::Up, len);
            }
        }
        Panel::Modes => {
            if matches!(d, Dir::Up | Dir::Down) {
                let len = app.results.solution.as_ref().map_or(0, |s| s.modes().len());
                app.view.selected = step(app.view.selected, d == Dir::Up, len);
            }
        }
    }
}

/// `V`: start a selection of station rows at the cursor, or end the one being made.
fn visual(app: &mut App) {
    if app.view.focus != Panel::Stations {
        app.info("V selects station rows: Tab to Stations first");
        return;
    }
    if app.view.visual.take().is_some() {
        app.info("selection ended");
        return;
    }
    app.view.visual = Some(app.view.row);
    let q = fields::station_column(app.view.col);
    app.info(format!(
        "selecting stations from row {}: move to extend; Enter, + and - act on the {} column of every selected row; V or Esc ends",
        app.view.row,
        q.name()
    ));
}

/// `t`: split the station under the cursor into a step, two rows at its x with its values;
/// the cursor goes to the outboard one, which describes the wing from there out.
fn split_station(app: &mut App) {
    if app.view.focus != Panel::Stations {
        app.info("t splits a station into a step: Tab to Stations first");
        return;
    }
    app.view.visual = None;
    let (index, row) = match app.doc.model.step_station(app.view.row) {
        Ok(step) => step,
        Err(e) => {
            app.error(format!("refused: {e}"));
            return;
        }
    };
    let r = index - 1;
    let what = format!(
        "split stations[{r}] into a step at x/L = {}: row {r} ends the inboard part, row {index} (the cursor) starts the outboard one",
        num(row.x),
    );
    if app.edit(&what, Change::InsertStation { index, row }) {
        app.view.row = index;
    }
}

/// `i` in Airplane: add a small point mass at mid-span ([`crate::model::Model::new_point_mass`]).
fn add_point_mass(app: &mut App) {
    let pm = app.doc.model.new_point_mass();
    let index = app.doc.model.point_masses.len();
    let what = format!(
        "added point mass {} at x/L = {} with mass {} (1 % of the wing's), me = Im = 0: edit its rows",
        pm.name,
        num(pm.x),
        num(pm.mass)
    );
    if app.edit(&what, Change::InsertPointMass { index, mass: pm }) {
        let field = Field::PointMass(index, PointMassField::Mass);
        if let Some(row) = fields::airplane_fields(&app.doc.model)
            .iter()
            .position(|&f| f == field)
        {
            app.view.air_row = row;
        }
    }
}

/// `N` in Airplane: rename the point mass under the cursor (the edit prompt, prefilled with
/// the name, selected).
fn rename(app: &mut App) {
    let target = if app.view.focus == Panel::Airplane {
        app.current_target()
    } else {
        None
    };
    let Some(Field::PointMass(index, _)) = target else {
        app.error("N renames the point mass under the cursor in Airplane (Tab to it, then a row of the mass)");
        return;
    };
    let name = match app.doc.model.point_mass(index) {
        Ok(p) => p.name.clone(),
        Err(e) => {
            app.error(format!("refused: {e}"));
            return;
        }
    };
    app.view.mode = InputMode::Rename {
        index,
        input: Input::new(name),
        replace: true,
    };
}

/// A block of rows pasted onto the Stations panel (from a spreadsheet: TSV, CSV, or columns
/// separated by spaces), as one undo step. With a header (names of station quantities, in
/// any order) the rows name their columns; without, they are x, m, me, Im, EI, GJ. A row at
/// the x of an existing station replaces the columns it gives there (rows at a step in
/// order); a row at a new x is inserted, and needs every beam column (its chord and ea come
/// from the table there). A paste that would break the model is refused, the table kept.
fn paste_rows(app: &mut App, text: &str) {
    let table = match crate::spreadsheet::parse_block(text, &fields::STATION_COLUMNS, "paste") {
        Ok(t) => t,
        Err(e) => {
            app.error(format!("refused the paste: {e}"));
            return;
        }
    };
    let merged = match app
        .doc
        .model
        .merge_station_rows(&table.columns, &table.rows)
    {
        Ok(m) => m,
        Err(e) => {
            app.error(format!("refused the paste: {e}"));
            return;
        }
    };
    let what = format!(
        "pasted {} rows: {} replaced, {} inserted (u undoes the paste)",
        table.rows.len(),
        merged.replaced,
        merged.inserted
    );
    let old = app.doc.model.stations.clone();
    app.edit(
        &what,
        Change::Stations {
            old,
            new: merged.stations,
        },
    );
}

/// `d` in Airplane: delete the point mass under the cursor.
fn delete_point_mass(app: &mut App) {
    let Some(Field::PointMass(i, _)) = app.current_target() else {
        app.error(
            "d deletes the point mass under the cursor; the geometry, fuselage and spring stay (set a value to 0 to remove it)",
        );
        return;
    };
    let mass = match app.doc.model.point_mass(i) {
        Ok(p) => p.clone(),
        Err(e) => {
            app.error(format!("refused: {e}"));
            return;
        }
    };
    let what = format!(
        "deleted point mass {} at x/L = {} (u brings it back)",
        fields::point_mass_name(&app.doc.model, i),
        num(mass.x)
    );
    if app.edit(&what, Change::DeletePointMass { index: i, mass }) {
        let len = fields::airplane_fields(&app.doc.model).len();
        app.view.air_row = app.view.air_row.min(len.saturating_sub(1));
    }
}

fn insert_station(app: &mut App) {
    app.view.visual = None;
    let (index, row) = match app.doc.model.midpoint_station(app.view.row) {
        Ok(new) => new,
        Err(e) => {
            app.error(e.to_string());
            return;
        }
    };
    let what = format!("inserted station at x/L = {:.4}", row.x);
    if app.edit(&what, Change::InsertStation { index, row }) {
        app.view.row = index;
    }
}

fn delete_station(app: &mut App) {
    app.view.visual = None;
    let r = app.view.row;
    let row = match app.doc.model.deletable_station(r) {
        Ok(row) => row,
        Err(e) => {
            app.error(e.to_string());
            return;
        }
    };
    let what = format!("deleted station at x/L = {:.4}", row.x);
    if app.edit(&what, Change::DeleteStation { index: r, row }) {
        app.view.row = r.min(app.doc.model.stations.len().saturating_sub(1));
    }
}

/// Step the case or coupling forward, skipping settings that cannot be solved (with the reason).
fn cycle(app: &mut App, step: impl Fn(&mut Analysis), what: &str) {
    let mut a = app.doc.analysis;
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
    let mut a = app.doc.analysis;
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

/// Line editing in the open prompt. While the edit prompt's prefilled value is selected, a
/// typed character replaces it, a deletion clears it (`Ctrl-y` brings it back), and a
/// movement keeps it for editing.
fn input(app: &mut App, req: InputRequest) {
    match &mut app.view.mode {
        InputMode::Edit { input, replace, .. }
        | InputMode::SaveAs { input, replace }
        | InputMode::Rename { input, replace, .. } => {
            if std::mem::take(replace) {
                match req {
                    InputRequest::InsertChar(_) => {
                        input.handle(InputRequest::DeleteLine);
                        input.handle(req);
                    }
                    InputRequest::DeletePrevChar
                    | InputRequest::DeleteNextChar
                    | InputRequest::DeletePrevWord
                    | InputRequest::DeleteNextWord
                    | InputRequest::DeleteLine
                    | InputRequest::DeleteTillEnd
                    | InputRequest::DeleteFromStart => {
                        input.handle(InputRequest::DeleteLine);
                    }
                    _ => {
                        input.handle(req);
                    }
                }
            } else {
                input.handle(req);
            }
        }
        _ => {}
    }
}

fn accept(app: &mut App) -> Effect {
    match std::mem::replace(&mut app.view.mode, InputMode::Normal) {
        InputMode::Edit {
            target,
            input,
            rows,
            ..
        } => {
            // A refused edit closes the prompt; the old value stays and the status bar says why.
            match expr::parse(input.value()) {
                Ok(e) => apply_edit(app, target, rows, e),
                Err(why) => {
                    let name = match (target, rows) {
                        (Field::Station(_, q), Some((a, b))) => rows_name(a, b, q),
                        _ => fields::describe(target, &app.doc.model),
                    };
                    app.error(format!("refused: {name}: {why}"))
                }
            }
        }
        InputMode::Rename { index, input, .. } => {
            let new = input.value().trim().to_string();
            let Some(old) = app
                .doc
                .model
                .point_masses
                .get(index)
                .map(|p| p.name.clone())
            else {
                return Effect::None;
            };
            let what = format!(
                "point mass {} renamed {new:?}",
                fields::point_mass_name(&app.doc.model, index)
            );
            if old == new {
                app.info("the name is unchanged");
            } else {
                app.edit(&what, Change::Rename { index, old, new });
            }
        }
        InputMode::SaveAs { input, .. } => {
            let text = input.value().trim().to_string();
            if text.is_empty() {
                app.error("give a file name");
                app.view.mode = InputMode::SaveAs {
                    input,
                    replace: false,
                };
            } else {
                return Effect::SaveAs(text);
            }
        }
        other => app.view.mode = other,
    }
    Effect::None
}
