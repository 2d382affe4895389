//! The workbench state ([`App`]): the document, its results and the view state, each its own
//! type ([`Document`], [`Results`], [`ViewState`]), and what the app knows how to do with them:
//! solve, edit the model with validation, remember what each edit changed, take the outcome of
//! a save or a reload. Nothing here touches the terminal or the disk; keys become actions in
//! `keymap.rs`, actions become changes in `update.rs`, and the disk side (`tui::session`)
//! carries out the [`Effect`]s and reports back through the `report_*` methods.

use std::path::{Path, PathBuf};

use super::document::{Document, describe_edits};
use super::fields;
use super::results::{Results, boundary_airs};
use super::types::{Change, Effect, ExportError, InputMode, Message, Panel, RecoveryOffer};
use super::view_state::ViewState;
use crate::determinant::Sweep;
use crate::estimate::Estimates;
use crate::flutter::ConditionResult;
use crate::flutter::FlutterAnalysis;
use crate::flutter::sensitivity::FlutterSensitivities;
use crate::model::FieldError;
use crate::model::{
    ChangedOnDisk, EMBEDDED_EXAMPLE, EMBEDDED_NAME, Field, FileIdentity, Layout, LoadedModel,
    Model, OriginalText, SaveText, Saved, StationField, num,
};
use crate::sensitivity::Sensitivities;
use crate::solver::SolveError;
use crate::solver::{Analysis, Solution};
use crate::tracking::Tracking;
use crate::tui::background::{FlutterExtras, JobResult};
use crate::tui::event::Waker;
use crate::tui::format::short_duration;
use crate::tui::recovery::RecoveryError;

/// The whole workbench state: the document, what was computed from it, and how it is looked
/// at. The parts are private to the `app` module; the views and callers read them through the
/// accessors below.
pub struct App {
    pub(super) doc: Document,
    pub(super) results: Results,
    pub(super) view: ViewState,
}

impl App {
    /// A workbench on `model`; `path` is where saves go (None: save-as asks). Without the
    /// model's text a save writes the whole model ([`Model::to_yaml`]); [`App::from_loaded`]
    /// keeps the file's text and identity.
    pub fn new(model: Model, path: Option<PathBuf>, name: String) -> App {
        let mut app = App {
            doc: Document::new(model, path, name),
            results: Results::new(),
            view: ViewState::new(),
        };
        if app.resolve().is_ok() {
            app.view.selected = app.results.first_elastic();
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
        app.doc.original = Some(loaded.source.text);
        app.doc.identity = loaded.source.identity;
        app
    }

    /// The embedded paper airplane, with its text (a save-as keeps its comments).
    pub fn embedded() -> App {
        let mut app = App::new(Model::embedded_example(), None, EMBEDDED_NAME.to_string());
        app.doc.original = Some(OriginalText::new(EMBEDDED_EXAMPLE));
        app
    }

    // Reading the state.

    /// The model being edited.
    pub fn model(&self) -> &Model {
        &self.doc.model
    }

    /// The analysis settings of the session.
    pub fn analysis(&self) -> &Analysis {
        &self.doc.analysis
    }

    /// Where `s` saves (`None` for the embedded example and standard input).
    pub fn path(&self) -> Option<&Path> {
        self.doc.path.as_deref()
    }

    /// The name shown in the status bar.
    pub fn name(&self) -> &str {
        &self.doc.name
    }

    /// The model as the file holds it (as loaded, or as last saved).
    pub fn saved_model(&self) -> &Model {
        &self.doc.saved
    }

    /// The text of the file as loaded or last saved, if known.
    pub fn original(&self) -> Option<&OriginalText> {
        self.doc.original.as_ref()
    }

    /// The file's identity as loaded or last saved, if known.
    pub fn identity(&self) -> Option<&FileIdentity> {
        self.doc.identity.as_ref()
    }

    /// A number that changes whenever the document does.
    pub fn revision(&self) -> u64 {
        self.doc.revision
    }

    /// The panel that has the keyboard.
    pub fn focus(&self) -> Panel {
        self.view.focus
    }

    /// The Stations cursor's row.
    pub fn row(&self) -> usize {
        self.view.row
    }

    /// The Stations cursor's column.
    pub fn col(&self) -> usize {
        self.view.col
    }

    /// The Airplane cursor's row.
    pub fn air_row(&self) -> usize {
        self.view.air_row
    }

    /// The selected station rows, first and last (inclusive), while a selection is made.
    pub fn selection(&self) -> Option<(usize, usize)> {
        self.view.selection()
    }

    /// Index of the selected mode in the solution.
    pub fn selected(&self) -> usize {
        self.view.selected
    }

    /// Frequencies (Hz) of the baseline, by mode index.
    pub fn baseline(&self) -> Option<&[f64]> {
        self.results.baseline.as_ref().map(|b| b.hz())
    }

    /// The current modes matched to the baseline's (`None` without a baseline): per mode its
    /// baseline match, Δ%, MAC and swap mark ([`crate::tracking::Tracked`]), or the reason
    /// nothing is compared (another case or coupling). Kept current by every solve.
    pub fn tracking(&self) -> Option<&Tracking> {
        self.results.tracking.as_ref()
    }

    /// Whether the Stations panel shows the sensitivity column (`S`).
    pub fn show_sensitivity(&self) -> bool {
        self.view.show_sensitivity
    }

    /// The logarithmic sensitivities `(p/f)(∂f/∂p)` of the selected mode's frequency to every
    /// value of the model (`None` for a rigid mode, or before the first solve). Computed once
    /// per solve and selection, while the column is shown.
    pub fn sensitivities(&self) -> Option<&Sensitivities> {
        self.results.sensitivities(self.view.selected)
    }

    /// The last good solution.
    pub fn solution(&self) -> Option<&Solution> {
        self.results.solution.as_ref()
    }

    /// The determinant sweep of the last good solution.
    pub fn sweep(&self) -> Option<&Sweep> {
        self.results.sweep.as_ref()
    }

    /// Why the current model cannot be solved, if it cannot.
    pub fn solve_error(&self) -> Option<&SolveError> {
        self.results.solve_error.as_ref()
    }

    /// The newest error estimates received, and whether they belong to the solution on screen
    /// (else they are the previous one's, and the current ones are being computed).
    pub fn estimates(&self) -> Option<(&JobResult<Estimates>, bool)> {
        self.results.estimates()
    }

    /// Whether the model has aero data (a flutter analysis).
    pub fn has_aero(&self) -> bool {
        self.doc.model.aero.is_some()
    }

    /// Whether the flutter panel is drawn in place of the determinant chart.
    pub fn flutter_shown(&self) -> bool {
        self.view.flutter_panel && self.has_aero()
    }

    /// The newest flutter analysis received, and whether it belongs to the solution on screen
    /// (else it is the previous one's, and the current one is being computed). `None` without
    /// aero data, or before the first analysis has arrived.
    pub fn flutter(&self) -> Option<(&JobResult<Box<FlutterAnalysis>>, bool)> {
        if !self.has_aero() {
            return None;
        }
        self.results.flutter()
    }

    /// The baseline's flutter speed: `None` without a baseline (or while its analysis is
    /// still being computed, or when the baseline is of another case or coupling, which is
    /// not compared, as in the Modes panel), `Some(None)` when the baseline has no flutter
    /// point in range.
    pub fn baseline_flutter(&self) -> Option<Option<f64>> {
        self.results.baseline_flutter()
    }

    /// `b`: the current model's flutter speed becomes the baseline's (now, or when the
    /// current analysis arrives).
    pub(super) fn set_flutter_baseline(&mut self) {
        self.results.set_flutter_baseline(&self.doc.model);
    }

    /// `f`: the flutter panel in place of the determinant chart, or back; without aero data
    /// the status bar says what is missing.
    pub(super) fn toggle_flutter(&mut self) {
        if !self.has_aero() {
            self.view.flutter_panel = false;
            self.info(
                "no flutter panel: the model has no aero: block (and chord, ea on every station)",
            );
            return;
        }
        self.view.flutter_panel = !self.view.flutter_panel;
        self.info(if self.view.flutter_panel {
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
        if !self.view.flutter_panel {
            self.view.flutter_panel = true;
            self.view.flutter_boundary = true;
        } else {
            self.view.flutter_boundary = !self.view.flutter_boundary;
        }
        self.info(if self.view.flutter_boundary {
            "flutter boundary: flutter and divergence speeds vs altitude (F: V-g, V-f)"
        } else {
            "flutter panel: damping g and frequency vs speed (F: flutter boundary)"
        });
        self.request_flutter_extras();
    }

    /// Whether the flutter panel shows the boundary.
    pub fn boundary_shown(&self) -> bool {
        self.flutter_shown() && self.view.flutter_boundary
    }

    /// Whether the Stations and Airplane panels show the flutter speed's sensitivities (`S`
    /// with the flutter panel shown).
    pub fn flutter_sensitivity_shown(&self) -> bool {
        self.view.show_sensitivity && self.flutter_shown()
    }

    /// The newest flutter-speed sensitivities received, and whether they belong to the
    /// solution on screen.
    pub fn flutter_sensitivities(&self) -> Option<(&JobResult<Box<FlutterSensitivities>>, bool)> {
        self.results.flutter_sensitivities()
    }

    /// The newest flutter boundary received, and whether it belongs to the solution on screen.
    pub fn boundary(&self) -> Option<(&JobResult<Vec<ConditionResult>>, bool)> {
        self.results.boundary()
    }

    /// What the next flutter job computes besides the analysis, for the panels shown.
    fn flutter_extras(&self) -> FlutterExtras {
        flutter_extras(&self.view, &self.doc.model)
    }

    /// After `S` or `F`: the current generation's flutter job again, with the extras now shown,
    /// where they are missing.
    pub(super) fn request_flutter_extras(&mut self) {
        let extras = self.flutter_extras();
        self.results.request_flutter_extras(&self.doc.model, extras);
    }

    /// Whether a background job (the current estimates) has not answered yet.
    pub fn background_pending(&self) -> bool {
        self.results.background_pending()
    }

    /// Take the background outcomes that have arrived, without waiting; whether any did (the
    /// screen then needs a redraw).
    pub fn receive_background(&mut self) -> bool {
        self.results.receive()
    }

    /// Wait (at most `timeout`) for the pending background job and take its outcome: headless
    /// frames are drawn after it, so they do not depend on timing.
    pub fn wait_background(&mut self, timeout: std::time::Duration) {
        self.results.wait(timeout);
    }

    /// The status bar's message, if any.
    pub fn message(&self) -> Option<&Message> {
        self.view.message.as_ref()
    }

    /// The keyboard's current meaning, with the open prompt.
    pub fn mode(&self) -> &InputMode {
        &self.view.mode
    }

    /// Frequency axes in rad/s instead of Hz.
    pub fn show_rad(&self) -> bool {
        self.view.show_rad
    }

    /// Whether frames are drawn with ASCII only.
    pub fn ascii(&self) -> bool {
        self.view.ascii
    }

    /// Whether frames are drawn with colour.
    pub fn color(&self) -> bool {
        self.view.color
    }

    /// The recovery file offered at start, until it is recovered or discarded.
    pub fn recovery_offer(&self) -> Option<&RecoveryOffer> {
        self.doc.offer.as_ref()
    }

    /// Undo and redo depth: how many changes each holds.
    pub fn history_len(&self) -> (usize, usize) {
        self.doc.history.len()
    }

    /// Draw with ASCII only.
    pub fn set_ascii(&mut self, ascii: bool) {
        self.view.ascii = ascii;
    }

    /// Draw with colour (off for `NO_COLOR` and for text frames).
    pub fn set_color(&mut self, color: bool) {
        self.view.color = color;
    }

    /// The handle that wakes the terminal loop (set by the loop; `None` headless). A
    /// background job takes a clone and sends its result through it, see [`Waker`].
    pub fn waker(&self) -> Option<&Waker> {
        self.results.waker.as_ref()
    }

    /// Set the terminal loop's waker: the background worker wakes the loop through it when an
    /// outcome is ready (the estimates); an outcome that arrived before is taken now.
    pub fn set_waker(&mut self, waker: Option<Waker>) {
        self.results.set_waker(waker);
    }

    /// The model as it would be saved: with the current analysis settings as its stored
    /// defaults where they differ from what the file says (so a file that leaves a setting
    /// to its default keeps doing so while it is not changed).
    pub fn document(&self) -> Model {
        self.doc.to_save()
    }

    /// Unsaved changes?
    pub fn modified(&self) -> bool {
        self.doc.modified
    }

    /// Whether there is a change to undo.
    pub fn can_undo(&self) -> bool {
        self.doc.history.can_undo()
    }

    /// The field under the cursor, if the focused panel has one.
    pub fn current_target(&self) -> Option<Field> {
        match self.view.focus {
            Panel::Stations => Some(Field::Station(
                self.view.row,
                fields::station_column(self.view.col),
            )),
            Panel::Airplane => fields::airplane_fields(&self.doc.model)
                .get(self.view.air_row)
                .copied(),
            Panel::Modes => None,
        }
    }

    /// The value of a field of the current model (0 where it has none).
    pub fn value_of(&self, field: Field) -> f64 {
        self.doc.model.value(field).unwrap_or(0.0)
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
        let doc = self.doc.to_save();
        self.doc.model.analysis = doc.analysis;
        self.doc.saved = doc;
        self.doc.original = Some(text.text);
        self.doc.identity = Some(saved.identity);
        let target = saved.target.display().to_string();
        // Save-as onto another file writes it anew, even when no value changed.
        let elsewhere = self.doc.path.as_ref() != Some(&path);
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
        self.doc.name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| path.display().to_string());
        self.doc.path = Some(path);
        self.view.mode = InputMode::Normal;
        self.doc.changed();
        if self.doc.quit_after_save {
            return Effect::Quit;
        }
        Effect::None
    }

    /// An export wrote `paths` (or failed, why): say where.
    pub fn report_exported(&mut self, result: Result<Vec<PathBuf>, ExportError>) {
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
        self.doc.quit_after_save = false;
        self.view.mode = InputMode::Normal;
        self.error(format!("not saved: {why} (edits kept)"));
    }

    /// Save-as found a file at `path`: ask before replacing it.
    pub fn ask_overwrite(&mut self, path: PathBuf) {
        self.view.mode = InputMode::Overwrite { path };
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
        self.view.mode = InputMode::ChangedOnDisk {
            path: c.path.clone(),
            what,
        };
    }

    /// The file was read again: it replaces the document; undo starts afresh.
    pub fn report_reloaded(&mut self, loaded: LoadedModel) {
        self.doc.saved = loaded.model.clone();
        self.replace_document(loaded.model);
        self.doc.original = Some(loaded.source.text);
        self.doc.identity = loaded.source.identity;
        self.view.mode = InputMode::Normal;
        self.doc.quit_after_save = false;
        self.info("reloaded from disk: the workbench's edits were discarded");
    }

    /// Offer the unsaved edits of an earlier session (at start).
    pub fn offer_recovery(&mut self, offer: RecoveryOffer) {
        self.doc.offer = Some(offer);
        self.view.mode = InputMode::Recover;
    }

    /// The recovery file was removed (discarded, or never offered again).
    pub fn report_recovery_discarded(&mut self, result: Result<(), RecoveryError>) {
        let file = self.doc.offer.take().map(|o| o.file);
        self.view.mode = InputMode::Normal;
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
        let Some(offer) = self.doc.offer.take() else {
            self.view.mode = InputMode::Normal;
            return;
        };
        self.replace_document(offer.model);
        self.view.mode = InputMode::Normal;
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
        self.doc.replace(model);
        self.clamp_cursors();
        let _ = self.resolve();
        self.doc.changed();
    }

    /// The lines of the compare view: what the recovery file changes, one field per line.
    pub(super) fn compare_lines(&self) -> Vec<String> {
        self.doc.compare_lines()
    }

    /// Set the baseline to the current solution (`b`).
    pub(super) fn set_baseline(&mut self) -> bool {
        self.results.set_baseline(&self.doc.model)
    }

    /// Bring what is derived from the solution and the selection up to date: the selected
    /// mode's sensitivities while their column is shown (O(quadrature points), once per solve
    /// and selection).
    pub(super) fn refresh_derived(&mut self) {
        if self.view.show_sensitivity {
            self.results
                .refresh_sensitivities(&self.doc.model, self.view.selected);
        }
    }

    /// Solve the current model; on failure keep the last good solution and say why.
    pub(super) fn resolve(&mut self) -> Result<(), SolveError> {
        let (view, doc) = (&self.view, &self.doc);
        self.results.solve(&doc.model, &doc.analysis, || {
            flutter_extras(view, &doc.model)
        })?;
        let count = self.results.mode_count();
        self.view.selected = self.view.selected.min(count.saturating_sub(1));
        self.refresh_derived();
        Ok(())
    }

    pub(super) fn info(&mut self, text: impl Into<String>) {
        self.view.info(text);
    }

    pub(super) fn error(&mut self, text: impl Into<String>) {
        self.view.error(text);
    }

    /// Make an edit of the model: applied in place, validated, and taken back if it breaks
    /// the model (the reason shown, naming the edited field). The model before the edit is
    /// kept while it is checked (see below), and the undo history records only the change.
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
        let basis_before = self.doc.analysis.basis;
        let follows = self.doc.follows_default_basis(&change);
        // A refused edit restores this copy rather than applying the change backwards: taking
        // back an edit of an optional key the file lacks would set its default (2π for
        // `lift_slope`), and the next save would add the key.
        let before = self.doc.model.clone();
        self.doc.apply(&change, true);
        if let Err(mut e) = self.doc.model.validate() {
            // An x edit that puts the row out of order is refused as that row's, not as the
            // neighbour's the table check stops at.
            if let Change::Value {
                field: field @ Field::Station(i, crate::model::StationField::X),
                ..
            } = change
                && e.path != field
                && let Err(local) = crate::model::check_station_x(&self.doc.model.stations, i)
            {
                e = local;
            }
            self.doc.model = before;
            let e = blame_edited(e, &change, &self.doc.model);
            self.error(format!("refused: {e}"));
            return false;
        }
        // An edit that leaves a solvable model unsolvable is refused too: keeping it would
        // leave the panels showing the results of a model that no longer exists. (A model
        // that could not be solved when it was opened takes any valid edit, so that it can be
        // repaired one value at a time.)
        if follows {
            self.doc.follow_default_basis();
        }
        if let Err(e) = self.resolve() {
            if self.results.solution.is_some() {
                self.doc.model = before;
                self.doc.analysis.basis = basis_before;
                self.results.solve_error = None;
                self.error(format!("refused: {what}: cannot solve: {e}"));
                return false;
            }
            self.doc.history.record(change);
            self.doc.changed();
            self.error(format!("{what}; cannot solve: {e}"));
            return true;
        }
        self.doc.history.record(change);
        self.doc.changed();
        self.info(what.to_string());
        true
    }

    /// Change the analysis; settings that cannot be solved are refused.
    pub(super) fn set_analysis(&mut self, a: Analysis) -> Result<(), SolveError> {
        a.check().map_err(SolveError::Settings)?;
        let old = self.doc.analysis;
        self.doc.analysis = a;
        if let Err(e) = self.resolve() {
            self.doc.analysis = old;
            self.results.solve_error = None;
            return Err(e);
        }
        self.doc.history.record(Change::Analysis { old, new: a });
        self.doc.changed();
        Ok(())
    }

    /// Undo (`back`) or redo one change. Returns false when there was none.
    pub(super) fn travel(&mut self, back: bool) -> bool {
        let c = if back {
            self.doc.history.undo()
        } else {
            self.doc.history.redo()
        };
        let Some(c) = c else {
            return false;
        };
        let follows = self.doc.follows_default_basis(&c);
        self.doc.apply(&c, !back);
        if follows {
            self.doc.follow_default_basis();
        }
        self.clamp_cursors();
        let _ = self.resolve();
        self.doc.changed();
        true
    }

    /// Keep the cursors on rows that exist.
    fn clamp_cursors(&mut self) {
        let airplane = fields::airplane_fields(&self.doc.model).len();
        self.view.clamp(self.doc.model.stations.len(), airplane);
    }

    /// Set one field to `v` (validated, with history).
    pub(super) fn set_value(&mut self, t: Field, v: f64) -> bool {
        let Some(old) = self.doc.model.value(t) else {
            return false;
        };
        if fields::is_count(t) && !(v.is_finite() && v >= 0.0 && v.fract() == 0.0) {
            self.error(format!(
                "refused: {}: must be a whole number (got {})",
                fields::describe(t, &self.doc.model),
                num(v)
            ));
            return false;
        }
        let what = format!("{} = {}", fields::describe(t, &self.doc.model), num(v));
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

/// The validation error of an edit, blamed on a station the edit moved where the rule that
/// broke is about the order of the stations ([`Model::blame_moved_stations`]). `model` is the
/// model before the edit.
fn blame_edited(e: FieldError, change: &Change, model: &Model) -> FieldError {
    let moved: Vec<(usize, f64)> = match change {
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
    model.blame_moved_stations(e, &moved)
}

/// What a flutter job computes besides the analysis, for the panels `view` shows.
fn flutter_extras(view: &ViewState, model: &Model) -> FlutterExtras {
    let shown = view.flutter_panel && model.aero.is_some();
    FlutterExtras {
        sensitivities: view.show_sensitivity && shown,
        boundary: (shown && view.flutter_boundary).then(|| boundary_airs(model)),
    }
}
