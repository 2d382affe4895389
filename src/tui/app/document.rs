//! The document the workbench edits ([`Document`]): the model and the analysis settings, where
//! it is saved and what the file holds (the saved model, its text and identity), the undo
//! history of what each edit changed, and the state of saving (a pending "save, then quit", the
//! recovery file offered at start). Applying a change and telling whether the document is
//! modified are here; validating and solving are the app's.

use std::path::PathBuf;

use super::history::{History, UNDO_DEPTH};
use super::types::{Change, RecoveryOffer};
use crate::model::{AnalysisDefaults, FileIdentity, Model, OriginalText};
use crate::solver::Analysis;

/// The document: the model being edited and everything about its file.
pub struct Document {
    pub(super) model: Model,
    pub(super) analysis: Analysis,
    /// Where `s` saves; `None` for the embedded example and standard input.
    pub(super) path: Option<PathBuf>,
    /// Shown in the status bar.
    pub(super) name: String,
    /// The model exactly as the original text holds it (what was loaded, or last saved): the
    /// old model of the next save's patch, and what [`Document::changed`] compares with.
    pub(super) saved: Model,
    /// The text `saved` came from, which a save patches; `None`: a save writes the whole model.
    pub(super) original: Option<OriginalText>,
    /// The file as loaded or last saved (size, time, hash): a save first checks it is still so.
    pub(super) identity: Option<FileIdentity>,
    /// Counts every change of the document (edits, undo, redo, reload, recover, save).
    pub(super) revision: u64,
    /// The document differs from `saved` (kept current by [`Document::changed`]).
    pub(super) modified: bool,
    pub(super) history: History<Change>,
    /// Quit once the pending save succeeds.
    pub(super) quit_after_save: bool,
    /// Unsaved edits of an earlier session, offered at start.
    pub(super) offer: Option<RecoveryOffer>,
}

impl Document {
    /// A document on `model`, saved through `path`, as the file holds it.
    pub(super) fn new(model: Model, path: Option<PathBuf>, name: String) -> Document {
        Document {
            analysis: Analysis::from_model(&model),
            saved: model.clone(),
            model,
            path,
            name,
            original: None,
            identity: None,
            revision: 0,
            modified: false,
            history: History::new(UNDO_DEPTH),
            quit_after_save: false,
            offer: None,
        }
    }

    /// The model as it would be saved, see [`super::App::document`].
    pub(super) fn to_save(&self) -> Model {
        let mut m = self.model.clone();
        self.saved_analysis(&mut m.analysis);
        m
    }

    /// The current analysis settings as stored defaults, where they differ from the file's.
    fn saved_analysis(&self, a: &mut AnalysisDefaults) {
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

    /// The document changed: count it and update the modified flag (one comparison with the
    /// saved model, no copy).
    pub(super) fn changed(&mut self) {
        self.revision += 1;
        self.modified =
            self.model != self.saved || self.analysis != Analysis::from_model(&self.model);
    }

    /// Replace the model (reload, recover): the analysis is the new model's, undo starts
    /// afresh.
    pub(super) fn replace(&mut self, model: Model) {
        self.model = model;
        self.analysis = Analysis::from_model(&self.model);
        self.history.clear();
    }

    /// Apply a change to the model and analysis (`forward`), or take it back.
    pub(super) fn apply(&mut self, c: &Change, forward: bool) {
        let model = &mut self.model;
        match (c, forward) {
            (&Change::Value { field, new, .. }, true) => {
                model.set_value(field, new);
            }
            (&Change::Value { field, old, .. }, false) => {
                model.set_value(field, old);
            }
            (Change::Values(cells), true) => {
                for &(field, _, new) in cells {
                    model.set_value(field, new);
                }
            }
            (Change::Values(cells), false) => {
                for &(field, old, _) in cells.iter().rev() {
                    model.set_value(field, old);
                }
            }
            (&Change::InsertStation { index, row }, true)
            | (&Change::DeleteStation { index, row }, false) => {
                model.insert_station(index, row);
            }
            (&Change::InsertStation { index, .. }, false)
            | (&Change::DeleteStation { index, .. }, true) => {
                model.remove_station(index);
            }
            (Change::InsertPointMass { index, mass }, true)
            | (Change::DeletePointMass { index, mass }, false) => {
                model.insert_point_mass(*index, mass.clone());
            }
            (Change::InsertPointMass { index, .. }, false)
            | (Change::DeletePointMass { index, .. }, true) => {
                model.remove_point_mass(*index);
            }
            (&Change::Analysis { new, .. }, true) => self.analysis = new,
            (&Change::Analysis { old, .. }, false) => self.analysis = old,
            (Change::Rename { index, old, new }, forward) => {
                model.rename_point_mass(*index, if forward { new } else { old });
            }
            (Change::Stations { old, new }, forward) => {
                model.stations = if forward { new.clone() } else { old.clone() };
            }
        }
    }

    /// Whether the session's basis is the model's default and follows it through `change`:
    /// the default is the enriched basis wherever the model has point masses or steps, so
    /// adding the first point mass switches to it (and deleting the last one back), unless
    /// the user chose a basis (`e`), which stays. Pinning the old basis in the file instead
    /// made the first point mass a rewrite of the whole file.
    pub(super) fn follows_default_basis(&self, change: &Change) -> bool {
        !matches!(change, Change::Analysis { .. })
            && self.analysis.basis == Analysis::from_model(&self.model).basis
    }

    /// The basis follows the model's default again (after a change it followed through).
    pub(super) fn follow_default_basis(&mut self) {
        self.analysis.basis = Analysis::from_model(&self.model).basis;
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
}

/// "1 value rewritten in place, 1 entry inserted": what a layout-keeping save changed.
pub(super) fn describe_edits(edits: &[crate::model::Edit]) -> String {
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
