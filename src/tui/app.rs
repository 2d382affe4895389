//! Workbench state and its one update function. Nothing here touches the terminal or the disk:
//! saving and quitting come back from [`update`] as an [`Effect`] for the caller to carry out.

use std::path::PathBuf;

use ratatui::crossterm::event::{Event, KeyEvent};
use tui_input::Input;
use tui_input::backend::crossterm::EventHandler;

use crate::determinant::{Method, Sweep};
use crate::model::{MAX_MODES, Model, Station};
use crate::solver::{Analysis, DEFAULT_SWEEP_POINTS, Solution, Solver, sweep_points};
use crate::tui::action::{Action, Dir};

/// The panel that has the keyboard.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Panel {
    Stations,
    Airplane,
    Modes,
}

impl Panel {
    fn next(self) -> Panel {
        match self {
            Panel::Stations => Panel::Airplane,
            Panel::Airplane => Panel::Modes,
            Panel::Modes => Panel::Stations,
        }
    }

    fn prev(self) -> Panel {
        match self {
            Panel::Stations => Panel::Modes,
            Panel::Airplane => Panel::Stations,
            Panel::Modes => Panel::Airplane,
        }
    }
}

/// A quantity of a point mass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointField {
    X,
    Mass,
    Me,
    Im,
}

/// An editable quantity of the Airplane panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AirField {
    Semispan,
    Sweep,
    FuselageMass,
    FuselageE,
    PitchInertia,
    RollInertia,
    SpringStiffness,
    SpringE,
    Point(usize, PointField),
}

impl AirField {
    /// The fields of a model, in panel order.
    pub fn all(model: &Model) -> Vec<AirField> {
        let mut v = vec![
            AirField::Semispan,
            AirField::Sweep,
            AirField::FuselageMass,
            AirField::FuselageE,
            AirField::PitchInertia,
            AirField::RollInertia,
            AirField::SpringStiffness,
            AirField::SpringE,
        ];
        for i in 0..model.point_masses.len() {
            for f in [
                PointField::X,
                PointField::Mass,
                PointField::Me,
                PointField::Im,
            ] {
                v.push(AirField::Point(i, f));
            }
        }
        v
    }

    /// Short label and schema field.
    pub fn label(self, model: &Model) -> String {
        match self {
            AirField::Semispan => "L semispan".into(),
            AirField::Sweep => "sweep deg".into(),
            AirField::FuselageMass => "mF fus. mass".into(),
            AirField::FuselageE => "eF fus. c.g.".into(),
            AirField::PitchInertia => "IFP pitch".into(),
            AirField::RollInertia => "IFR roll".into(),
            AirField::SpringStiffness => "spring k".into(),
            AirField::SpringE => "spring e".into(),
            AirField::Point(i, f) => {
                let name = match model.point_masses.get(i).map(|p| p.name.as_str()) {
                    Some("") | None => format!("pm{}", i + 1),
                    Some(n) => n.chars().take(7).collect(),
                };
                let what = match f {
                    PointField::X => "x/L",
                    PointField::Mass => "mass",
                    PointField::Me => "me",
                    PointField::Im => "Im",
                };
                format!("{name} {what}")
            }
        }
    }

    pub fn get(self, m: &Model) -> f64 {
        match self {
            AirField::Semispan => m.semispan,
            AirField::Sweep => m.sweep_deg,
            AirField::FuselageMass => m.fuselage.mass,
            AirField::FuselageE => m.fuselage.e,
            AirField::PitchInertia => m.fuselage.pitch_inertia,
            AirField::RollInertia => m.fuselage.roll_inertia,
            AirField::SpringStiffness => m.suspension.stiffness,
            AirField::SpringE => m.suspension.e,
            AirField::Point(i, f) => m.point_masses.get(i).map_or(0.0, |p| match f {
                PointField::X => p.x,
                PointField::Mass => p.mass,
                PointField::Me => p.me,
                PointField::Im => p.im,
            }),
        }
    }

    fn set(self, m: &mut Model, v: f64) {
        match self {
            AirField::Semispan => m.semispan = v,
            AirField::Sweep => m.sweep_deg = v,
            AirField::FuselageMass => m.fuselage.mass = v,
            AirField::FuselageE => m.fuselage.e = v,
            AirField::PitchInertia => m.fuselage.pitch_inertia = v,
            AirField::RollInertia => m.fuselage.roll_inertia = v,
            AirField::SpringStiffness => m.suspension.stiffness = v,
            AirField::SpringE => m.suspension.e = v,
            AirField::Point(i, f) => {
                if let Some(p) = m.point_masses.get_mut(i) {
                    match f {
                        PointField::X => p.x = v,
                        PointField::Mass => p.mass = v,
                        PointField::Me => p.me = v,
                        PointField::Im => p.im = v,
                    }
                }
            }
        }
    }
}

/// What an edit prompt is editing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EditTarget {
    Station { row: usize, col: usize },
    Air(AirField),
}

/// The keyboard's current meaning.
#[derive(Debug, Clone)]
pub enum InputMode {
    Normal,
    Edit { target: EditTarget, input: Input },
    SaveAs { input: Input },
    ConfirmQuit,
    Help,
}

/// The line in the status bar.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Message {
    pub text: String,
    pub error: bool,
}

/// What the caller must do after an update.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Effect {
    None,
    /// Write [`App::document`] to this path, then report with [`App::saved`].
    Save(PathBuf),
    Quit,
}

#[derive(Debug, Clone, PartialEq)]
struct Snapshot {
    model: Model,
    analysis: Analysis,
}

/// How many edits undo remembers.
const UNDO_DEPTH: usize = 1000;

/// The whole workbench state.
pub struct App {
    pub model: Model,
    pub analysis: Analysis,
    /// Where `s` saves; `None` for the embedded example.
    pub path: Option<PathBuf>,
    /// Shown in the status bar.
    pub name: String,
    /// The document as last saved (or loaded).
    saved: Model,
    pub focus: Panel,
    /// Stations cursor.
    pub row: usize,
    pub col: usize,
    /// Airplane cursor.
    pub air_row: usize,
    /// Index of the selected mode in the solution.
    pub selected: usize,
    /// Frequencies (Hz) of the baseline, by mode index.
    pub baseline: Option<Vec<f64>>,
    undo: Vec<Snapshot>,
    redo: Vec<Snapshot>,
    /// The last good solution and its determinant sweep.
    pub solution: Option<Solution>,
    pub sweep: Option<Sweep>,
    /// Why the current model could not be solved (the last good solution stays on screen).
    pub solve_error: Option<String>,
    pub message: Option<Message>,
    pub mode: InputMode,
    /// Axis labels in rad/s instead of Hz.
    pub show_rad: bool,
    pub ascii: bool,
    pub color: bool,
    /// Quit once the pending save succeeds.
    quit_after_save: bool,
    solver: Solver,
}

impl App {
    /// A workbench on `model`; `path` is where saves go (None: the embedded example).
    pub fn new(model: Model, path: Option<PathBuf>, name: String) -> App {
        let analysis = Analysis::from_model(&model);
        let mut app = App {
            saved: Model::clone(&model),
            model,
            analysis,
            path,
            name,
            focus: Panel::Stations,
            row: 0,
            col: 1,
            air_row: 0,
            selected: 0,
            baseline: None,
            undo: Vec::new(),
            redo: Vec::new(),
            solution: None,
            sweep: None,
            solve_error: None,
            message: None,
            mode: InputMode::Normal,
            show_rad: false,
            ascii: false,
            color: true,
            quit_after_save: false,
            solver: Solver::new(),
        };
        app.saved = app.document();
        if app.resolve().is_ok() {
            app.selected = app.first_elastic();
        }
        app
    }

    /// The model as it would be saved: with the current analysis as its stored defaults.
    pub fn document(&self) -> Model {
        let mut m = self.model.clone();
        let a = &mut m.analysis;
        a.case = Some(self.analysis.case);
        a.coupling = Some(self.analysis.coupling);
        a.bending_modes = Some(self.analysis.bending_modes);
        a.torsion_modes = Some(self.analysis.torsion_modes);
        m
    }

    /// Unsaved changes?
    pub fn modified(&self) -> bool {
        self.document() != self.saved
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    fn first_elastic(&self) -> usize {
        self.solution
            .as_ref()
            .and_then(|s| s.modes.iter().position(|m| !m.rigid))
            .unwrap_or(0)
    }

    /// Solve the current model; on failure keep the last good solution and say why.
    fn resolve(&mut self) -> Result<(), String> {
        match self.solver.solve(&self.model, &self.analysis) {
            Ok(sol) => {
                // The model's own sweep settings were validated when it was loaded or edited.
                let wmax = sol
                    .omega_max(&self.model, None)
                    .unwrap_or_else(|_| sol.auto_omega_max());
                let points = sweep_points(&self.model, None).unwrap_or(DEFAULT_SWEEP_POINTS);
                self.sweep = Some(sol.sweep(wmax, points, Method::Tridiagonal));
                self.selected = self.selected.min(sol.modes.len().saturating_sub(1));
                self.solution = Some(sol);
                self.solve_error = None;
                Ok(())
            }
            Err(e) => {
                let text = e.to_string();
                self.solve_error = Some(text.clone());
                Err(text)
            }
        }
    }

    /// Put a message in the status bar.
    pub fn note(&mut self, text: impl Into<String>) {
        self.info(text);
    }

    fn info(&mut self, text: impl Into<String>) {
        self.message = Some(Message {
            text: text.into(),
            error: false,
        });
    }

    fn error(&mut self, text: impl Into<String>) {
        self.message = Some(Message {
            text: text.into(),
            error: true,
        });
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            model: self.model.clone(),
            analysis: self.analysis,
        }
    }

    fn push_undo(&mut self, s: Snapshot) {
        self.undo.push(s);
        if self.undo.len() > UNDO_DEPTH {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Change the model through `f`; an edit that breaks the model is refused, the old value
    /// kept and the reason shown.
    fn edit_model(&mut self, what: &str, f: impl FnOnce(&mut Model)) -> bool {
        let mut m = self.model.clone();
        f(&mut m);
        if let Err(e) = m.validate() {
            self.error(format!("refused: {e}"));
            return false;
        }
        if m == self.model {
            return false;
        }
        let before = self.snapshot();
        self.model = m;
        self.push_undo(before);
        match self.resolve() {
            Ok(()) => self.info(what.to_string()),
            Err(e) => self.error(format!("{what}; cannot solve: {e}")),
        }
        true
    }

    /// Change the analysis; settings that cannot be solved are refused.
    fn set_analysis(&mut self, a: Analysis) -> Result<(), String> {
        if let Err(e) = a.check() {
            return Err(e.to_string());
        }
        let before = self.snapshot();
        let old = self.analysis;
        self.analysis = a;
        if let Err(e) = self.resolve() {
            self.analysis = old;
            self.solve_error = None;
            return Err(e);
        }
        self.push_undo(before);
        Ok(())
    }

    fn restore(&mut self, s: Snapshot) {
        self.model = s.model;
        self.analysis = s.analysis;
        self.row = self.row.min(self.model.stations.len() - 1);
        self.air_row = self
            .air_row
            .min(AirField::all(&self.model).len().saturating_sub(1));
        let _ = self.resolve();
    }

    /// Report the outcome of a save the caller carried out.
    pub fn saved(&mut self, path: PathBuf, result: std::io::Result<()>) -> Effect {
        match result {
            Ok(()) => {
                self.saved = self.document();
                self.name = path.display().to_string();
                self.info(format!("saved {}", path.display()));
                self.path = Some(path);
                if self.quit_after_save {
                    return Effect::Quit;
                }
            }
            Err(e) => {
                self.quit_after_save = false;
                self.error(format!(
                    "save failed: {}: {e} (edits kept in memory)",
                    path.display()
                ));
            }
        }
        Effect::None
    }

    /// The value under the cursor, if the focused panel has one.
    pub fn current_target(&self) -> Option<EditTarget> {
        match self.focus {
            Panel::Stations => Some(EditTarget::Station {
                row: self.row,
                col: self.col,
            }),
            Panel::Airplane => AirField::all(&self.model)
                .get(self.air_row)
                .map(|&f| EditTarget::Air(f)),
            Panel::Modes => None,
        }
    }

    pub fn value_of(&self, t: EditTarget) -> f64 {
        match t {
            EditTarget::Station { row, col } => self.model.stations[row].get(col),
            EditTarget::Air(f) => f.get(&self.model),
        }
    }

    fn describe(&self, t: EditTarget) -> String {
        match t {
            EditTarget::Station { row, col } => {
                format!("stations[{row}].{}", Station::FIELDS[col])
            }
            EditTarget::Air(f) => f.label(&self.model),
        }
    }

    fn set_value(&mut self, t: EditTarget, v: f64) -> bool {
        let what = format!("{} = {}", self.describe(t), crate::model::num(v));
        self.edit_model(&what, |m| match t {
            EditTarget::Station { row, col } => m.stations[row].set(col, v),
            EditTarget::Air(f) => f.set(m, v),
        })
    }
}

/// Apply one action. Pure apart from the returned effect.
pub fn update(app: &mut App, action: Action) -> Effect {
    match action {
        Action::Move(d) => move_cursor(app, d),
        Action::NextPanel => app.focus = app.focus.next(),
        Action::PrevPanel => app.focus = app.focus.prev(),
        Action::Edit => match app.current_target() {
            Some(t) => {
                let text = crate::model::num(app.value_of(t));
                app.mode = InputMode::Edit {
                    target: t,
                    input: Input::new(text),
                };
            }
            None => app.info("select a value in Stations or Airplane to edit (Tab)"),
        },
        Action::Scale(f) => match app.current_target() {
            Some(t) => {
                let v = app.value_of(t);
                if v == 0.0 {
                    app.error("the value is 0: scaling keeps it 0 (Enter to type a value)");
                } else {
                    app.set_value(t, v * f);
                }
            }
            None => app.info("+/- scale the value under the cursor in Stations or Airplane"),
        },
        Action::InsertStation => insert_station(app),
        Action::DeleteStation => delete_station(app),
        Action::CycleCase => cycle(app, |a| a.case = a.case.next(), "case"),
        Action::CycleCoupling => cycle(app, |a| a.coupling = a.coupling.next(), "coupling"),
        Action::BendingModes(d) => change_terms(app, d, true),
        Action::TorsionModes(d) => change_terms(app, d, false),
        Action::SelectMode(n) => {
            let count = app.solution.as_ref().map_or(0, |s| s.modes.len());
            if n >= 1 && n <= count {
                app.selected = n - 1;
            } else {
                app.error(format!("there is no mode {n} ({count} modes)"));
            }
        }
        Action::Baseline => {
            if let Some(s) = &app.solution {
                app.baseline = Some(s.modes.iter().map(|m| m.hz()).collect());
                app.info("baseline set: the Modes list now shows the change from it");
            }
        }
        Action::Undo => travel(app, true),
        Action::Redo => travel(app, false),
        Action::Save => match app.path.clone() {
            Some(p) => return Effect::Save(p),
            None => {
                app.mode = InputMode::SaveAs {
                    input: Input::new("wing.yaml".into()),
                };
                app.info("the embedded example has no file yet: save as…");
            }
        },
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
            return update(app, Action::Save);
        }
        Action::Help => app.mode = InputMode::Help,
        Action::ToggleUnits => app.show_rad = !app.show_rad,
        Action::Input(key) => input_key(app, key),
        Action::Accept => return accept(app),
        Action::Cancel => {
            app.mode = InputMode::Normal;
            app.quit_after_save = false;
        }
    }
    Effect::None
}

/// Undo (`back`) or redo: move one snapshot between the two history stacks.
fn travel(app: &mut App, back: bool) {
    let popped = if back { app.undo.pop() } else { app.redo.pop() };
    let Some(s) = popped else {
        app.info(if back {
            "nothing to undo"
        } else {
            "nothing to redo"
        });
        return;
    };
    let now = app.snapshot();
    if back {
        app.redo.push(now);
    } else {
        app.undo.push(now);
    }
    app.restore(s);
    app.info(if back { "undone" } else { "redone" });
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
            Dir::Left | Dir::Right => app.col = step(app.col, d == Dir::Left, 6),
        },
        Panel::Airplane => {
            if matches!(d, Dir::Up | Dir::Down) {
                let len = AirField::all(&app.model).len();
                app.air_row = step(app.air_row, d == Dir::Up, len);
            }
        }
        Panel::Modes => {
            if matches!(d, Dir::Up | Dir::Down) {
                let len = app.solution.as_ref().map_or(0, |s| s.modes.len());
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
    let new = st[a].lerp(&st[b], 0.5);
    let x = new.x;
    if app.edit_model(&format!("inserted station at x/L = {x:.4}"), |m| {
        m.stations.insert(b, new)
    }) {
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
    let x = app.model.stations[r].x;
    if app.edit_model(&format!("deleted station at x/L = {x:.4}"), |m| {
        m.stations.remove(r);
    }) {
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
                let text = format!("{what}: {} {}", a.case, a.coupling);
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

fn input_key(app: &mut App, key: KeyEvent) {
    if let InputMode::Edit { input, .. } | InputMode::SaveAs { input } = &mut app.mode {
        input.handle_event(&Event::Key(key));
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
                    app.describe(target)
                )),
            }
        }
        InputMode::SaveAs { input } => {
            let text = input.value().trim().to_string();
            if text.is_empty() {
                app.error("give a file name");
                app.mode = InputMode::SaveAs { input };
            } else {
                return Effect::Save(PathBuf::from(text));
            }
        }
        other => app.mode = other,
    }
    Effect::None
}
