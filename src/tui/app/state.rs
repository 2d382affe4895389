//! The workbench state ([`App`]) and what it knows how to do to itself: solve, edit the model
//! with validation, remember what each edit changed, take the outcome of a save or a reload.
//! Nothing here touches the terminal or the disk; keys become actions in `keymap.rs`, actions
//! become changes in `update.rs`, and the disk side (`tui::session`) carries out the
//! [`Effect`]s and reports back through the `report_*` methods.

use std::path::{Path, PathBuf};

use super::fields;
use super::history::{History, UNDO_DEPTH};
use super::types::{Change, Effect, InputMode, Message, Panel, RecoveryOffer};
use crate::determinant::{Method, Sweep};
use crate::error::{FieldError, Rule, SolveError, Value};
use crate::estimate::Estimates;
use crate::flutter::FlutterAnalysis;
use crate::flutter::sensitivity::FlutterSensitivities;
use crate::flutter::{Air, ConditionResult};
use crate::model::{
    ChangedOnDisk, EMBEDDED_EXAMPLE, EMBEDDED_NAME, Field, FileIdentity, Layout, LoadedModel,
    Model, OriginalText, SaveText, Saved, StationField, num,
};
use crate::sensitivity::{self, Sensitivities};
use crate::solver::{Analysis, DEFAULT_SWEEP_POINTS, Solution, Solver, sweep_points};
use crate::tracking::{Baseline, Tracking};
use crate::tui::background::{Background, FlutterExtras, Outcome, Request};
use crate::tui::event::Waker;
use crate::tui::format::short_duration;

/// The whole workbench state. The fields are private to the `app` module; the views and
/// callers read them through the accessors below.
pub struct App {
    pub(super) model: Model,
    pub(super) analysis: Analysis,
    /// Where `s` saves; `None` for the embedded example and standard input.
    pub(super) path: Option<PathBuf>,
    /// Shown in the status bar.
    pub(super) name: String,
    /// The model exactly as the original text holds it (what was loaded, or last saved): the
    /// old model of the next save's patch, and what [`App::modified`] compares with.
    pub(super) saved: Model,
    /// The text `saved` came from, which a save patches; `None`: a save writes the whole model.
    pub(super) original: Option<OriginalText>,
    /// The file as loaded or last saved (size, time, hash): a save first checks it is still so.
    pub(super) identity: Option<FileIdentity>,
    /// Counts every change of the document (edits, undo, redo, reload, recover, save).
    pub(super) revision: u64,
    /// The document differs from `saved` (kept current by [`App::changed`]).
    pub(super) modified: bool,
    pub(super) focus: Panel,
    /// Stations cursor: row and column (a [`fields::STATION_COLUMNS`] index).
    pub(super) row: usize,
    pub(super) col: usize,
    /// Airplane cursor (an [`fields::airplane_fields`] index).
    pub(super) air_row: usize,
    /// The other end of the selection of station rows (the cursor row is one end), while
    /// one is being made.
    pub(super) visual: Option<usize>,
    /// Index of the selected mode in the solution.
    pub(super) selected: usize,
    /// The baseline (`b`): its modes sampled for tracking, and its frequencies.
    pub(super) baseline: Option<Baseline>,
    /// The current solution's modes matched to the baseline's (kept current by every solve).
    pub(super) tracking: Option<Tracking>,
    /// The Stations panel shows the selected mode's sensitivities (`S`).
    pub(super) show_sensitivity: bool,
    /// The sensitivities of the selected mode, and the (generation, mode) they belong to.
    pub(super) sensitivities: Option<((u64, usize), Option<Sensitivities>)>,
    pub(super) history: History<Change>,
    /// The last good solution and its determinant sweep.
    pub(super) solution: Option<Solution>,
    pub(super) sweep: Option<Sweep>,
    /// Why the current model could not be solved (the last good solution stays on screen).
    pub(super) solve_error: Option<SolveError>,
    pub(super) message: Option<Message>,
    pub(super) mode: InputMode,
    /// Axis labels in rad/s instead of Hz.
    pub(super) show_rad: bool,
    pub(super) ascii: bool,
    pub(super) color: bool,
    /// Quit once the pending save succeeds.
    pub(super) quit_after_save: bool,
    /// Unsaved edits of an earlier session, offered at start.
    pub(super) offer: Option<RecoveryOffer>,
    /// Wakes the terminal loop from another thread (a background job's result).
    pub(super) waker: Option<Waker>,
    solver: Solver,
    /// Off-key-path work (the error estimates), and the generation of the model and analysis
    /// now on screen: every successful solve is a new one.
    background: Background,
    generation: u64,
    /// The newest estimates received and the generation they belong to.
    estimates: Option<(u64, Result<Estimates, String>)>,
    /// The flutter panel is drawn in place of the determinant chart (`f`; only while the
    /// model has aero data).
    pub(super) flutter_panel: bool,
    /// The newest flutter analysis received and the generation it belongs to.
    flutter: Option<(u64, Result<Box<FlutterAnalysis>, String>)>,
    /// The flutter panel shows the flutter boundary (`F`) in place of V-g, V-f.
    pub(super) flutter_boundary: bool,
    /// The newest flutter-speed sensitivities and boundary received, with their generations.
    flutter_sensitivities: Option<(u64, Result<Box<FlutterSensitivities>, String>)>,
    boundary: Option<(u64, Result<Vec<ConditionResult>, String>)>,
    /// The baseline's generation and, once its analysis is in, its flutter speed (`None`
    /// inside: none in range, or no analysis).
    baseline_flutter: Option<(u64, Option<Option<f64>>)>,
}

impl App {
    /// A workbench on `model`; `path` is where saves go (None: save-as asks). Without the
    /// model's text a save writes the whole model ([`Model::to_yaml`]); [`App::from_loaded`]
    /// keeps the file's text and identity.
    pub fn new(model: Model, path: Option<PathBuf>, name: String) -> App {
        let analysis = Analysis::from_model(&model);
        let mut app = App {
            saved: model.clone(),
            model,
            analysis,
            path,
            name,
            original: None,
            identity: None,
            revision: 0,
            modified: false,
            focus: Panel::Stations,
            row: 0,
            col: 1,
            air_row: 0,
            visual: None,
            selected: 0,
            baseline: None,
            tracking: None,
            show_sensitivity: false,
            sensitivities: None,
            history: History::new(UNDO_DEPTH),
            solution: None,
            sweep: None,
            solve_error: None,
            message: None,
            mode: InputMode::Normal,
            show_rad: false,
            ascii: false,
            color: true,
            quit_after_save: false,
            offer: None,
            waker: None,
            solver: Solver::new(),
            background: Background::new(),
            generation: 0,
            estimates: None,
            flutter_panel: false,
            flutter: None,
            flutter_boundary: false,
            flutter_sensitivities: None,
            boundary: None,
            baseline_flutter: None,
        };
        if app.resolve().is_ok() {
            app.selected = app.first_elastic();
        }
        app
    }

    /// A workbench on a loaded model: saves patch its text and check its identity; a file is
    /// saved through the path it was opened with, standard input only by save-as.
    pub fn from_loaded(loaded: LoadedModel, name: String) -> App {
        let path = match &loaded.source.origin {
            crate::model::Origin::File(p) => Some(p.clone()),
            crate::model::Origin::Stdin => None,
        };
        let mut app = App::new(loaded.model, path, name);
        app.original = Some(loaded.source.text);
        app.identity = loaded.source.identity;
        app
    }

    /// The embedded paper airplane, with its text (a save-as keeps its comments).
    pub fn embedded() -> App {
        let mut app = App::new(Model::embedded_example(), None, EMBEDDED_NAME.to_string());
        app.original = Some(OriginalText::new(EMBEDDED_EXAMPLE));
        app
    }

    // Reading the state.

    pub fn model(&self) -> &Model {
        &self.model
    }

    pub fn analysis(&self) -> &Analysis {
        &self.analysis
    }

    /// Where `s` saves (`None` for the embedded example and standard input).
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// The name shown in the status bar.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The model as the file holds it (as loaded, or as last saved).
    pub fn saved_model(&self) -> &Model {
        &self.saved
    }

    /// The text of the file as loaded or last saved, if known.
    pub fn original(&self) -> Option<&OriginalText> {
        self.original.as_ref()
    }

    /// The file's identity as loaded or last saved, if known.
    pub fn identity(&self) -> Option<&FileIdentity> {
        self.identity.as_ref()
    }

    /// A number that changes whenever the document does.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    pub fn focus(&self) -> Panel {
        self.focus
    }

    /// The Stations cursor's row.
    pub fn row(&self) -> usize {
        self.row
    }

    /// The Stations cursor's column.
    pub fn col(&self) -> usize {
        self.col
    }

    /// The Airplane cursor's row.
    pub fn air_row(&self) -> usize {
        self.air_row
    }

    /// The selected station rows, first and last (inclusive), while a selection is made.
    pub fn selection(&self) -> Option<(usize, usize)> {
        self.visual.map(|v| (v.min(self.row), v.max(self.row)))
    }

    /// Index of the selected mode in the solution.
    pub fn selected(&self) -> usize {
        self.selected
    }

    /// Frequencies (Hz) of the baseline, by mode index.
    pub fn baseline(&self) -> Option<&[f64]> {
        self.baseline.as_ref().map(|b| b.hz())
    }

    /// The current modes matched to the baseline's (`None` without a baseline): per mode its
    /// baseline match, Δ%, MAC and swap mark ([`crate::tracking::Tracked`]), or the reason
    /// nothing is compared (another case or coupling). Kept current by every solve.
    pub fn tracking(&self) -> Option<&Tracking> {
        self.tracking.as_ref()
    }

    /// Whether the Stations panel shows the sensitivity column (`S`).
    pub fn show_sensitivity(&self) -> bool {
        self.show_sensitivity
    }

    /// The logarithmic sensitivities `(p/f)(∂f/∂p)` of the selected mode's frequency to every
    /// value of the model (`None` for a rigid mode, or before the first solve). Computed once
    /// per solve and selection, while the column is shown.
    pub fn sensitivities(&self) -> Option<&Sensitivities> {
        match &self.sensitivities {
            Some((key, s)) if *key == (self.generation, self.selected) => s.as_ref(),
            _ => None,
        }
    }

    /// The last good solution.
    pub fn solution(&self) -> Option<&Solution> {
        self.solution.as_ref()
    }

    /// The determinant sweep of the last good solution.
    pub fn sweep(&self) -> Option<&Sweep> {
        self.sweep.as_ref()
    }

    /// Why the current model cannot be solved, if it cannot.
    pub fn solve_error(&self) -> Option<&SolveError> {
        self.solve_error.as_ref()
    }

    /// The newest error estimates received, and whether they belong to the solution on screen
    /// (else they are the previous one's, and the current ones are being computed).
    pub fn estimates(&self) -> Option<(&Result<Estimates, String>, bool)> {
        self.estimates
            .as_ref()
            .map(|(g, e)| (e, *g == self.generation))
    }

    /// Whether the model has aero data (a flutter analysis).
    pub fn has_aero(&self) -> bool {
        self.model.aero.is_some()
    }

    /// Whether the flutter panel is drawn in place of the determinant chart.
    pub fn flutter_shown(&self) -> bool {
        self.flutter_panel && self.has_aero()
    }

    /// The newest flutter analysis received, and whether it belongs to the solution on screen
    /// (else it is the previous one's, and the current one is being computed). `None` without
    /// aero data, or before the first analysis has arrived.
    pub fn flutter(&self) -> Option<(&Result<Box<FlutterAnalysis>, String>, bool)> {
        if !self.has_aero() {
            return None;
        }
        self.flutter
            .as_ref()
            .map(|(g, r)| (r, *g == self.generation))
    }

    /// The baseline's flutter speed: `None` without a baseline (or while its analysis is
    /// still being computed, or when the baseline is of another case or coupling, which is
    /// not compared, as in the Modes panel), `Some(None)` when the baseline has no flutter
    /// point in range.
    pub fn baseline_flutter(&self) -> Option<Option<f64>> {
        if self
            .tracking
            .as_ref()
            .is_some_and(|t| t.not_compared.is_some())
        {
            return None;
        }
        self.baseline_flutter.and_then(|(_, s)| s)
    }

    /// `b`: the current model's flutter speed becomes the baseline's (now, or when the
    /// current analysis arrives).
    pub(super) fn set_flutter_baseline(&mut self) {
        if !self.has_aero() {
            self.baseline_flutter = None;
            return;
        }
        let known = match &self.flutter {
            Some((g, r)) if *g == self.generation => Some(flutter_speed(r)),
            _ => None,
        };
        self.baseline_flutter = Some((self.generation, known));
        // Still being computed: the edits after `b` would drop that request (only the newest
        // counts), so the baseline gets its own.
        if known.is_none()
            && self.solve_error.is_none()
            && let Some(sol) = &self.solution
        {
            self.background.submit(Request::FlutterBaseline {
                generation: self.generation,
                model: Box::new(self.model.clone()),
                solution: Box::new(sol.clone()),
            });
        }
    }

    /// `f`: the flutter panel in place of the determinant chart, or back; without aero data
    /// the status bar says what is missing.
    pub(super) fn toggle_flutter(&mut self) {
        if !self.has_aero() {
            self.flutter_panel = false;
            self.info(
                "no flutter panel: the model has no aero: block (and chord, ea on every station)",
            );
            return;
        }
        self.flutter_panel = !self.flutter_panel;
        self.info(if self.flutter_panel {
            "flutter panel: damping g and frequency vs speed (f: determinant chart)"
        } else {
            "determinant chart (f: flutter panel)"
        });
    }

    /// `F`: the flutter boundary (flutter and divergence speeds against altitude or density)
    /// in the flutter panel, or back to V-g, V-f; the flutter panel is shown if it was not.
    pub(super) fn toggle_boundary(&mut self) {
        if !self.has_aero() {
            return self.toggle_flutter();
        }
        if !self.flutter_panel {
            self.flutter_panel = true;
            self.flutter_boundary = true;
        } else {
            self.flutter_boundary = !self.flutter_boundary;
        }
        self.info(if self.flutter_boundary {
            "flutter boundary: flutter and divergence speeds vs altitude (F: V-g, V-f)"
        } else {
            "flutter panel: damping g and frequency vs speed (F: flutter boundary)"
        });
        self.request_flutter_extras();
    }

    /// Whether the flutter panel shows the boundary.
    pub fn boundary_shown(&self) -> bool {
        self.flutter_shown() && self.flutter_boundary
    }

    /// Whether the Stations and Airplane panels show the flutter speed's sensitivities (`S`
    /// with the flutter panel shown).
    pub fn flutter_sensitivity_shown(&self) -> bool {
        self.show_sensitivity && self.flutter_shown()
    }

    /// The newest flutter-speed sensitivities received, and whether they belong to the
    /// solution on screen.
    pub fn flutter_sensitivities(
        &self,
    ) -> Option<(&Result<Box<FlutterSensitivities>, String>, bool)> {
        self.flutter_sensitivities
            .as_ref()
            .map(|(g, r)| (r, *g == self.generation))
    }

    /// The newest flutter boundary received, and whether it belongs to the solution on screen.
    pub fn boundary(&self) -> Option<(&Result<Vec<ConditionResult>, String>, bool)> {
        self.boundary
            .as_ref()
            .map(|(g, r)| (r, *g == self.generation))
    }

    /// What the next flutter job computes besides the analysis, for the panels shown.
    fn flutter_extras(&self) -> FlutterExtras {
        FlutterExtras {
            sensitivities: self.flutter_sensitivity_shown(),
            boundary: self.boundary_shown().then(|| boundary_airs(&self.model)),
        }
    }

    /// After `S` or `F`: the current generation's flutter job again, with the extras now shown,
    /// where they are missing.
    pub(super) fn request_flutter_extras(&mut self) {
        let extras = self.flutter_extras();
        let have = |g: Option<u64>| g == Some(self.generation);
        let missing = (extras.sensitivities
            && !have(self.flutter_sensitivities.as_ref().map(|(g, _)| *g)))
            || (extras.boundary.is_some() && !have(self.boundary.as_ref().map(|(g, _)| *g)));
        if !missing || self.solve_error.is_some() {
            return;
        }
        if let Some(sol) = &self.solution {
            self.background.submit(Request::Flutter {
                generation: self.generation,
                model: Box::new(self.model.clone()),
                solution: Box::new(sol.clone()),
                extras,
            });
        }
    }

    /// Whether a background job (the current estimates) has not answered yet.
    pub fn background_pending(&self) -> bool {
        self.background.pending()
    }

    /// Take the background outcomes that have arrived, without waiting; whether any did (the
    /// screen then needs a redraw).
    pub fn receive_background(&mut self) -> bool {
        let got = self.background.poll();
        let any = !got.is_empty();
        self.store(got);
        any
    }

    /// Wait (at most `timeout`) for the pending background job and take its outcome: headless
    /// frames are drawn after it, so they do not depend on timing.
    pub fn wait_background(&mut self, timeout: std::time::Duration) {
        let got = self.background.wait(timeout);
        self.store(got);
    }

    fn store(&mut self, outcomes: Vec<Outcome>) {
        for o in outcomes {
            match o {
                Outcome::Estimate { generation, result } => {
                    if self
                        .estimates
                        .as_ref()
                        .is_none_or(|(g, _)| generation >= *g)
                    {
                        self.estimates = Some((generation, result));
                    }
                }
                Outcome::Flutter {
                    generation,
                    result,
                    extras,
                    ..
                } => {
                    if let Some(x) = extras.sensitivities
                        && self
                            .flutter_sensitivities
                            .as_ref()
                            .is_none_or(|(g, _)| generation >= *g)
                    {
                        self.flutter_sensitivities = Some((generation, x));
                    }
                    if let Some(x) = extras.boundary
                        && self.boundary.as_ref().is_none_or(|(g, _)| generation >= *g)
                    {
                        self.boundary = Some((generation, x));
                    }
                    if let Some((g, known @ None)) = &mut self.baseline_flutter
                        && *g == generation
                    {
                        *known = Some(flutter_speed(&result));
                    }
                    // An older generation's analysis never replaces a newer one.
                    if self.flutter.as_ref().is_none_or(|(g, _)| generation >= *g) {
                        self.flutter = Some((generation, result));
                    }
                }
            }
        }
    }

    pub fn message(&self) -> Option<&Message> {
        self.message.as_ref()
    }

    pub fn mode(&self) -> &InputMode {
        &self.mode
    }

    /// Frequency axes in rad/s instead of Hz.
    pub fn show_rad(&self) -> bool {
        self.show_rad
    }

    pub fn ascii(&self) -> bool {
        self.ascii
    }

    pub fn color(&self) -> bool {
        self.color
    }

    /// The recovery file offered at start, until it is recovered or discarded.
    pub fn recovery_offer(&self) -> Option<&RecoveryOffer> {
        self.offer.as_ref()
    }

    /// Undo and redo depth: how many changes each holds.
    pub fn history_len(&self) -> (usize, usize) {
        self.history.len()
    }

    /// Draw with ASCII only.
    pub fn set_ascii(&mut self, ascii: bool) {
        self.ascii = ascii;
    }

    /// Draw with colour (off for `NO_COLOR` and for text frames).
    pub fn set_color(&mut self, color: bool) {
        self.color = color;
    }

    /// The handle that wakes the terminal loop (set by the loop; `None` headless). A
    /// background job takes a clone and sends its result through it, see [`Waker`].
    pub fn waker(&self) -> Option<&Waker> {
        self.waker.as_ref()
    }

    /// Set the terminal loop's waker: the background worker wakes the loop through it when an
    /// outcome is ready (the estimates); an outcome that arrived before is taken now.
    pub fn set_waker(&mut self, waker: Option<Waker>) {
        self.background.set_waker(waker.clone());
        self.waker = waker;
        self.receive_background();
    }

    /// The model as it would be saved: with the current analysis settings as its stored
    /// defaults where they differ from what the file says (so a file that leaves a setting
    /// to its default keeps doing so while it is not changed).
    pub fn document(&self) -> Model {
        let mut m = self.model.clone();
        self.document_analysis(&mut m.analysis);
        m
    }

    fn document_analysis(&self, a: &mut crate::model::AnalysisDefaults) {
        let file = Analysis::from_model(&self.model);
        let now = self.analysis;
        if now.case != file.case {
            a.case = Some(now.case);
        }
        if now.coupling != file.coupling {
            a.coupling = Some(now.coupling);
        }
        if now.bending_modes != file.bending_modes {
            a.bending_modes = Some(now.bending_modes);
        }
        if now.torsion_modes != file.torsion_modes {
            a.torsion_modes = Some(now.torsion_modes);
        }
        if now.basis != file.basis {
            a.basis = Some(now.basis);
        }
    }

    /// Unsaved changes?
    pub fn modified(&self) -> bool {
        self.modified
    }

    pub fn can_undo(&self) -> bool {
        self.history.can_undo()
    }

    /// The field under the cursor, if the focused panel has one.
    pub fn current_target(&self) -> Option<Field> {
        match self.focus {
            Panel::Stations => Some(Field::Station(self.row, fields::station_column(self.col))),
            Panel::Airplane => fields::airplane_fields(&self.model)
                .get(self.air_row)
                .copied(),
            Panel::Modes => None,
        }
    }

    /// The value of a field of the current model (0 where it has none).
    pub fn value_of(&self, field: Field) -> f64 {
        self.model.value(field).unwrap_or(0.0)
    }

    /// Put a message in the status bar.
    pub fn note(&mut self, text: impl Into<String>) {
        self.info(text);
    }

    /// Put an error in the status bar.
    pub fn note_error(&mut self, text: impl Into<String>) {
        self.error(text);
    }

    // The disk side reports here (`tui::session`).

    /// A save wrote `text` to `saved.target` (through `path`): the document is the file now.
    /// Returns [`Effect::Quit`] when the save was "save, then quit".
    pub fn report_saved(&mut self, path: PathBuf, saved: Saved, text: SaveText) -> Effect {
        let doc = self.document();
        self.model.analysis = doc.analysis;
        self.saved = doc;
        self.original = Some(text.text);
        self.identity = Some(saved.identity);
        let target = saved.target.display().to_string();
        // Save-as onto another file writes it anew, even when no value changed.
        let elsewhere = self.path.as_ref() != Some(&path);
        let how = match &text.layout {
            Layout::Preserved if text.edits.is_empty() && elsewhere => {
                "the model as it was loaded, comments and layout included".to_string()
            }
            Layout::Preserved if text.edits.is_empty() => {
                "nothing changed; the file is as it was".to_string()
            }
            Layout::Preserved => {
                format!("{}, the rest of the file kept", describe_edits(&text.edits))
            }
            Layout::Rewritten(why) => {
                format!("the whole file was rewritten ({why}): comments and layout are not kept")
            }
        };
        self.info(format!("saved to {target}: {how}"));
        self.name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| path.display().to_string());
        self.path = Some(path);
        self.mode = InputMode::Normal;
        self.changed();
        if self.quit_after_save {
            return Effect::Quit;
        }
        Effect::None
    }

    /// An export wrote `paths` (or failed, why): say where.
    pub fn report_exported(&mut self, result: Result<Vec<PathBuf>, String>) {
        match result {
            Ok(paths) => {
                let dir = paths
                    .first()
                    .and_then(|p| p.parent())
                    .map(|d| d.display().to_string())
                    .unwrap_or_default();
                let names: Vec<String> = paths
                    .iter()
                    .filter_map(|p| p.file_name())
                    .map(|n| n.to_string_lossy().into_owned())
                    .collect();
                self.info(format!("exported to {dir}/: {}", names.join(", ")));
            }
            Err(why) => self.error(format!("not exported: {why}")),
        }
    }

    /// A save could not be done; the edits stay.
    pub fn report_save_failed(&mut self, why: impl std::fmt::Display) {
        self.quit_after_save = false;
        self.mode = InputMode::Normal;
        self.error(format!("not saved: {why} (edits kept)"));
    }

    /// Save-as found a file at `path`: ask before replacing it.
    pub fn ask_overwrite(&mut self, path: PathBuf) {
        self.mode = InputMode::Overwrite { path };
    }

    /// The save found the file changed on disk: ask what to do.
    pub fn ask_changed_on_disk(&mut self, c: &ChangedOnDisk) {
        let what = match &c.now {
            None => "was deleted or moved since it was loaded".to_string(),
            Some(now) => {
                let ago = now
                    .modified
                    .and_then(|t| t.elapsed().ok())
                    .map(|d| format!(", modified {} ago", short_duration(d.as_secs())))
                    .unwrap_or_default();
                format!(
                    "was changed by another program since it was loaded (now {} bytes{ago})",
                    now.len
                )
            }
        };
        self.mode = InputMode::ChangedOnDisk {
            path: c.path.clone(),
            what,
        };
    }

    /// The file was read again: it replaces the document; undo starts afresh.
    pub fn report_reloaded(&mut self, loaded: LoadedModel) {
        self.saved = loaded.model.clone();
        self.replace_document(loaded.model);
        self.original = Some(loaded.source.text);
        self.identity = loaded.source.identity;
        self.mode = InputMode::Normal;
        self.quit_after_save = false;
        self.info("reloaded from disk: the workbench's edits were discarded");
    }

    /// Offer the unsaved edits of an earlier session (at start).
    pub fn offer_recovery(&mut self, offer: RecoveryOffer) {
        self.offer = Some(offer);
        self.mode = InputMode::Recover;
    }

    /// The recovery file was removed (discarded, or never offered again).
    pub fn report_recovery_discarded(&mut self, result: Result<(), String>) {
        let file = self.offer.take().map(|o| o.file);
        self.mode = InputMode::Normal;
        match (result, file) {
            (Ok(()), Some(f)) => self.info(format!("discarded the recovery file {}", f.display())),
            (Ok(()), None) => {}
            (Err(e), _) => self.error(format!("could not remove the recovery file: {e}")),
        }
    }

    // Changing the state (for `update`).

    /// The recovery offer's document becomes the workbench's (the file on disk stays what
    /// `saved` is, so the workbench shows it modified and a save patches the file).
    pub(super) fn recover(&mut self) {
        let Some(offer) = self.offer.take() else {
            self.mode = InputMode::Normal;
            return;
        };
        self.replace_document(offer.model);
        self.mode = InputMode::Normal;
        let more = match offer.others.len() {
            0 => String::new(),
            1 => "; 1 more recovery file of this model stays, offered at the next start".into(),
            n => format!("; {n} more recovery files of this model stay, offered at the next start"),
        };
        self.info(format!(
            "recovered the unsaved edits from {} (s saves them; u cannot go back past this){more}",
            offer.file.display()
        ));
    }

    /// Replace the document (reload, recover); undo starts afresh.
    fn replace_document(&mut self, model: Model) {
        self.model = model;
        self.analysis = Analysis::from_model(&self.model);
        self.history.clear();
        self.clamp_cursors();
        let _ = self.resolve();
        self.changed();
    }

    /// The lines of the compare view: what the recovery file changes, one field per line.
    pub(super) fn compare_lines(&self) -> Vec<String> {
        match &self.offer {
            Some(o) => {
                let changes = crate::model::changes(&self.saved, &o.model);
                if changes.is_empty() {
                    vec!["the recovery file holds the same model as the file".to_string()]
                } else {
                    changes.iter().map(|c| c.to_string()).collect()
                }
            }
            None => Vec::new(),
        }
    }

    /// The document changed: count it and update the modified flag (one comparison with the
    /// saved model, no copy).
    pub(super) fn changed(&mut self) {
        self.revision += 1;
        self.modified =
            self.model != self.saved || self.analysis != Analysis::from_model(&self.model);
    }

    /// Set the baseline to the current solution (`b`).
    pub(super) fn set_baseline(&mut self) -> bool {
        let Some(sol) = &self.solution else {
            return false;
        };
        let b = Baseline::of(&self.model, sol);
        self.tracking = Some(b.track(&self.model, sol));
        self.baseline = Some(b);
        true
    }

    /// Bring what is derived from the solution and the selection up to date: the selected
    /// mode's sensitivities while their column is shown (O(quadrature points), once per solve
    /// and selection).
    pub(super) fn refresh_derived(&mut self) {
        if !self.show_sensitivity {
            return;
        }
        let key = (self.generation, self.selected);
        if self.sensitivities.as_ref().is_some_and(|(k, _)| *k == key) {
            return;
        }
        let s = self
            .solution
            .as_ref()
            .and_then(|sol| sensitivity::of_mode(&self.model, sol, self.selected));
        self.sensitivities = Some((key, s));
    }

    pub(super) fn first_elastic(&self) -> usize {
        self.solution
            .as_ref()
            .and_then(|s| s.modes().iter().position(|m| !m.rigid))
            .unwrap_or(0)
    }

    /// Solve the current model; on failure keep the last good solution and say why.
    pub(super) fn resolve(&mut self) -> Result<(), SolveError> {
        let solved = self
            .solver
            .solve(&self.model, &self.analysis)
            .and_then(|sol| {
                // The model's own sweep settings were validated when it was loaded or edited.
                let wmax = sol
                    .omega_max(&self.model, None)
                    .unwrap_or_else(|_| sol.auto_omega_max());
                let points = sweep_points(&self.model, None).unwrap_or(DEFAULT_SWEEP_POINTS);
                let sweep = sol.sweep(wmax, points, Method::Tridiagonal)?;
                Ok((sol, sweep))
            });
        match solved {
            Ok((sol, sweep)) => {
                self.generation += 1;
                self.background.submit(Request::Estimate {
                    generation: self.generation,
                    model: Box::new(self.model.clone()),
                    analysis: self.analysis,
                });
                if self.model.aero.is_some() {
                    self.background.submit(Request::Flutter {
                        generation: self.generation,
                        model: Box::new(self.model.clone()),
                        solution: Box::new(sol.clone()),
                        extras: self.flutter_extras(),
                    });
                }
                self.sweep = Some(sweep);
                self.selected = self.selected.min(sol.modes().len().saturating_sub(1));
                self.tracking = self.baseline.as_ref().map(|b| b.track(&self.model, &sol));
                self.solution = Some(sol);
                self.solve_error = None;
                self.refresh_derived();
                Ok(())
            }
            Err(e) => {
                self.solve_error = Some(e.clone());
                Err(e)
            }
        }
    }

    pub(super) fn info(&mut self, text: impl Into<String>) {
        self.message = Some(Message {
            text: text.into(),
            error: false,
        });
    }

    pub(super) fn error(&mut self, text: impl Into<String>) {
        self.message = Some(Message {
            text: text.into(),
            error: true,
        });
    }

    /// Apply a change to the model and analysis (`forward`), or take it back.
    fn apply(&mut self, c: &Change, forward: bool) {
        match (c, forward) {
            (&Change::Value { field, new, .. }, true) => {
                self.model.set_value(field, new);
            }
            (&Change::Value { field, old, .. }, false) => {
                self.model.set_value(field, old);
            }
            (Change::Values(cells), true) => {
                for &(field, _, new) in cells {
                    self.model.set_value(field, new);
                }
            }
            (Change::Values(cells), false) => {
                for &(field, old, _) in cells.iter().rev() {
                    self.model.set_value(field, old);
                }
            }
            (&Change::InsertStation { index, row }, true)
            | (&Change::DeleteStation { index, row }, false) => {
                self.model.insert_station(index, row);
            }
            (&Change::InsertStation { index, .. }, false)
            | (&Change::DeleteStation { index, .. }, true) => {
                self.model.remove_station(index);
            }
            (Change::InsertPointMass { index, mass }, true)
            | (Change::DeletePointMass { index, mass }, false) => {
                self.model.insert_point_mass(*index, mass.clone());
            }
            (Change::InsertPointMass { index, .. }, false)
            | (Change::DeletePointMass { index, .. }, true) => {
                self.model.remove_point_mass(*index);
            }
            (&Change::Analysis { new, .. }, true) => self.analysis = new,
            (&Change::Analysis { old, .. }, false) => self.analysis = old,
            (Change::Rename { index, old, new }, forward) => {
                self.model
                    .rename_point_mass(*index, if forward { new } else { old });
            }
            (Change::Stations { old, new }, forward) => {
                self.model.stations = if forward { new.clone() } else { old.clone() };
            }
        }
    }

    /// Make an edit of the model: applied in place, validated, and taken back if it breaks
    /// the model (the reason shown, naming the edited field). No copy of the model is made.
    /// Returns whether the model changed.
    pub(super) fn edit(&mut self, what: &str, change: Change) -> bool {
        let change = match change {
            Change::Value { old, new, .. } if old == new => return false,
            Change::Values(cells) => {
                let cells: Vec<_> = cells.into_iter().filter(|c| c.1 != c.2).collect();
                if cells.is_empty() {
                    return false;
                }
                Change::Values(cells)
            }
            c => c,
        };
        let basis_before = self.analysis.basis;
        let follows = self.follows_default_basis(&change);
        // A refused edit restores this copy rather than applying the change backwards: taking
        // back an edit of an optional key the file lacks would set its default (2π for
        // `lift_slope`), and the next save would add the key.
        let before = self.model.clone();
        self.apply(&change, true);
        if let Err(mut e) = self.model.validate() {
            // An x edit that puts the row out of order is refused as that row's, not as the
            // neighbour's the table check stops at.
            if let Change::Value {
                field: field @ Field::Station(i, crate::model::StationField::X),
                ..
            } = change
                && e.path != field
                && let Err(local) = crate::model::check_station_x(&self.model.stations, i)
            {
                e = local;
            }
            self.model = before;
            let e = blame_edited(e, &change, &self.model);
            self.error(format!("refused: {e}"));
            return false;
        }
        // An edit that leaves a solvable model unsolvable is refused too: keeping it would
        // leave the panels showing the results of a model that no longer exists. (A model
        // that could not be solved when it was opened takes any valid edit, so that it can be
        // repaired one value at a time.)
        if follows {
            self.analysis.basis = Analysis::from_model(&self.model).basis;
        }
        if let Err(e) = self.resolve() {
            if self.solution.is_some() {
                self.model = before;
                self.analysis.basis = basis_before;
                self.solve_error = None;
                self.error(format!("refused: {what}: cannot solve: {e}"));
                return false;
            }
            self.history.record(change);
            self.changed();
            self.error(format!("{what}; cannot solve: {e}"));
            return true;
        }
        self.history.record(change);
        self.changed();
        self.info(what.to_string());
        true
    }

    /// Change the analysis; settings that cannot be solved are refused.
    pub(super) fn set_analysis(&mut self, a: Analysis) -> Result<(), SolveError> {
        a.check().map_err(SolveError::Settings)?;
        let old = self.analysis;
        self.analysis = a;
        if let Err(e) = self.resolve() {
            self.analysis = old;
            self.solve_error = None;
            return Err(e);
        }
        self.history.record(Change::Analysis { old, new: a });
        self.changed();
        Ok(())
    }

    /// Undo (`back`) or redo one change. Returns false when there was none.
    pub(super) fn travel(&mut self, back: bool) -> bool {
        let c = if back {
            self.history.undo()
        } else {
            self.history.redo()
        };
        let Some(c) = c else {
            return false;
        };
        let follows = self.follows_default_basis(&c);
        self.apply(&c, !back);
        if follows {
            self.analysis.basis = Analysis::from_model(&self.model).basis;
        }
        self.clamp_cursors();
        let _ = self.resolve();
        self.changed();
        true
    }

    /// Whether the session's basis is the model's default and follows it through `change`:
    /// the default is the enriched basis wherever the model has point masses or steps, so
    /// adding the first point mass switches to it (and deleting the last one back), unless
    /// the user chose a basis (`e`), which stays. Pinning the old basis in the file instead
    /// made the first point mass a rewrite of the whole file.
    fn follows_default_basis(&self, change: &Change) -> bool {
        !matches!(change, Change::Analysis { .. })
            && self.analysis.basis == Analysis::from_model(&self.model).basis
    }

    /// Keep the cursors on rows that exist.
    fn clamp_cursors(&mut self) {
        self.row = self.row.min(self.model.stations.len().saturating_sub(1));
        let last = self.model.stations.len().saturating_sub(1);
        self.visual = self.visual.map(|v| v.min(last));
        self.air_row = self
            .air_row
            .min(fields::airplane_fields(&self.model).len().saturating_sub(1));
    }

    /// Set one field to `v` (validated, with history).
    pub(super) fn set_value(&mut self, t: Field, v: f64) -> bool {
        let Some(old) = self.model.value(t) else {
            return false;
        };
        if fields::is_count(t) && !(v.is_finite() && v >= 0.0 && v.fract() == 0.0) {
            self.error(format!(
                "refused: {}: must be a whole number (got {})",
                fields::describe(t, &self.model),
                num(v)
            ));
            return false;
        }
        let what = format!("{} = {}", fields::describe(t, &self.model), num(v));
        self.edit(
            &what,
            Change::Value {
                field: t,
                old,
                new: v,
            },
        )
    }
}

/// The validation error of an edit, naming a field the edit changed where the rule that broke
/// is about the order of the stations: moving `stations[1].x` past `stations[2].x` is
/// reported on `stations[1].x` (validation, which reads the rows in order, finds it at
/// `stations[2]`). `model` is the model before the edit.
fn blame_edited(e: FieldError, change: &Change, model: &Model) -> FieldError {
    let edited: Vec<(usize, f64)> = match change {
        &Change::Value {
            field: Field::Station(i, StationField::X),
            new,
            ..
        } => vec![(i, new)],
        Change::Values(cells) => cells
            .iter()
            .filter_map(|c| match c.0 {
                Field::Station(i, StationField::X) => Some((i, c.2)),
                _ => None,
            })
            .collect(),
        _ => return e,
    };
    let Field::Station(j, StationField::X) = e.path else {
        return e;
    };
    if edited.iter().any(|&(i, _)| i == j) {
        return e;
    }
    let x_of = |k: usize| {
        edited
            .iter()
            .find(|&&(i, _)| i == k)
            .map(|&(_, x)| x)
            .or_else(|| model.stations.get(k).map(|s| s.x))
    };
    match e.rule {
        // Row j is below row j - 1, which the edit moved past it.
        Rule::NotDecreasing { .. } if j >= 1 && edited.iter().any(|&(i, _)| i == j - 1) => {
            let (Some(x), Some(next)) = (x_of(j - 1), x_of(j)) else {
                return e;
            };
            FieldError::new(
                Field::Station(j - 1, StationField::X),
                Rule::NotAboveNext { next },
                Some(Value::Real(x)),
            )
        }
        // Three rows at one x: name the first of them the edit moved there.
        Rule::AtMostTwoAtOneX => match edited
            .iter()
            .map(|&(i, _)| i)
            .filter(|&i| i + 2 >= j && i < j)
            .min()
        {
            Some(i) => FieldError::new(Field::Station(i, StationField::X), e.rule, e.value),
            None => e,
        },
        _ => e,
    }
}

/// The conditions of the flutter boundary: the model's own (`aero.conditions`), or else 0 to
/// 20 km every 2 km of the standard atmosphere in a known unit system (without the altitudes
/// where `speed_max` would pass the compressibility limit), or else the model's density times
/// 1 down to 0.1.
pub fn boundary_airs(model: &Model) -> Vec<Air> {
    let own = crate::flutter::air_of(model);
    if !own.is_empty() {
        return own;
    }
    let Some(aero) = &model.aero else {
        return Vec::new();
    };
    match crate::units::UnitSystem::of(&model.units) {
        Some(system) => (0..=10)
            .map(|i| 2000.0 * i as f64)
            .map(|h| {
                let (density, sound) = crate::atmosphere::isa_in(h, system);
                Air {
                    altitude_m: Some(h),
                    density,
                    speed_of_sound: aero.speed_of_sound.map(|_| sound),
                }
            })
            .filter(|a| {
                a.speed_of_sound.is_none_or(|c| {
                    aero.speed_max * model.sweep().cos().abs() / c <= crate::model::MACH_LIMIT
                })
            })
            .collect(),
        None => (0..10)
            .map(|i| Air {
                altitude_m: None,
                density: aero.density * (1.0 - 0.1 * i as f64),
                speed_of_sound: aero.speed_of_sound,
            })
            .collect(),
    }
}

/// The flutter speed of an analysis (`None`: no flutter point in range, or no analysis).
fn flutter_speed(r: &Result<Box<FlutterAnalysis>, String>) -> Option<f64> {
    r.as_ref().ok().and_then(|a| a.flutter).map(|p| p.speed)
}

/// "1 value rewritten in place, 1 entry inserted": what a layout-keeping save changed.
fn describe_edits(edits: &[crate::model::Edit]) -> String {
    use crate::model::EditKind;
    let count = |k: EditKind| edits.iter().filter(|e| e.kind == k).count();
    let plural = |n: usize, one: &str, many: &str| {
        if n == 1 {
            format!("1 {one}")
        } else {
            format!("{n} {many}")
        }
    };
    [
        (
            count(EditKind::Set),
            "value rewritten in place",
            "values rewritten in place",
        ),
        (
            count(EditKind::Inserted),
            "entry inserted",
            "entries inserted",
        ),
        (count(EditKind::Deleted), "entry deleted", "entries deleted"),
        (count(EditKind::Added), "key added", "keys added"),
        (count(EditKind::Removed), "key removed", "keys removed"),
    ]
    .into_iter()
    .filter(|(n, ..)| *n > 0)
    .map(|(n, one, many)| plural(n, one, many))
    .collect::<Vec<_>>()
    .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_older_flutter_analysis_never_replaces_a_newer_one() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/goland_wing.yaml");
        let mut a = App::new(Model::load(Path::new(path)).unwrap(), None, "g".into());
        a.wait_background(std::time::Duration::from_secs(60));
        let g = a.generation;
        let outcome = |generation, what: &str| Outcome::Flutter {
            generation,
            baseline: false,
            result: Err(what.to_string()),
            extras: Default::default(),
        };
        a.store(vec![outcome(g, "current"), outcome(g - 1, "stale")]);
        let (r, current) = a.flutter().unwrap();
        assert!(current);
        assert_eq!(r.as_ref().unwrap_err(), "current");
    }
}
