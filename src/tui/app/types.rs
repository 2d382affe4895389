//! The types the app's files share: what a panel, a prompt and a status message are, what an
//! update asks the caller to do ([`Effect`], with the files of an [`Export`]), what one edit
//! changed ([`Change`], for undo), and the recovery file offered at start. Plain data: this file
//! depends on no other file of the app (but the key table, for [`InputMode::keymap_mode`]), so
//! that `state`, `export` and `update` can all use it without depending on each other.

use std::path::{Path, PathBuf};

use thiserror::Error;
use tui_input::Input;

use crate::model::{Field, Model, PointMass, Station};
use crate::model::{IoReason, SaveError};
use crate::solver::Analysis;
use crate::tui::keymap;

/// Longest text a prompt holds, in characters: far more than any number or path needs; a
/// longer paste is cut there (and the status bar says so).
pub const MAX_PROMPT_CHARS: usize = 4096;

/// The panel that has the keyboard.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Panel {
    Stations,
    Airplane,
    Modes,
}

impl Panel {
    pub(super) fn next(self) -> Panel {
        match self {
            Panel::Stations => Panel::Airplane,
            Panel::Airplane => Panel::Modes,
            Panel::Modes => Panel::Stations,
        }
    }

    pub(super) fn prev(self) -> Panel {
        match self {
            Panel::Stations => Panel::Modes,
            Panel::Airplane => Panel::Stations,
            Panel::Modes => Panel::Airplane,
        }
    }
}

/// The keyboard's current meaning, with what the open prompt holds.
#[derive(Debug, Clone)]
pub enum InputMode {
    Normal,
    /// Editing the value of a model field (in every selected row).
    Edit {
        /// The field under the cursor: its value is the prefilled text.
        target: Field,
        input: Input,
        /// The prefilled text is selected: the first typed character replaces it (a movement
        /// key keeps it for editing).
        replace: bool,
        /// The selected station rows, first and last, when the edit applies to the column of
        /// `target` in each of them.
        rows: Option<(usize, usize)>,
    },
    /// Renaming point mass `index` (the edit prompt's keys).
    Rename {
        index: usize,
        input: Input,
        replace: bool,
    },
    SaveAs {
        input: Input,
        /// The prefilled name is selected: the first typed character replaces it, as in the
        /// edit prompt (a movement key keeps it for editing).
        replace: bool,
    },
    ConfirmQuit,
    /// The `?` overlay, scrolled down by this many lines.
    Help {
        scroll: u16,
    },
    /// Save-as onto a file that exists: replace it?
    Overwrite {
        path: PathBuf,
    },
    /// The file changed on disk since it was loaded (or last saved): overwrite, reload, cancel?
    ChangedOnDisk {
        path: PathBuf,
        /// What the save found, for the question.
        what: String,
    },
    /// Reload the file, discarding the workbench's edits?
    ConfirmReload {
        path: PathBuf,
    },
    /// A recovery file with unsaved edits of this model was found at start: recover, compare,
    /// discard, or quit?
    Recover,
    /// What the recovery file would change, one field per line (any key goes back).
    Compare {
        lines: Vec<String>,
    },
}

impl InputMode {
    /// The key table's mode for this input mode.
    pub fn keymap_mode(&self) -> keymap::Mode {
        match self {
            InputMode::Normal => keymap::Mode::Normal,
            InputMode::Edit { .. } | InputMode::Rename { .. } => keymap::Mode::Edit,
            InputMode::SaveAs { .. } => keymap::Mode::SaveAs,
            InputMode::ConfirmQuit => keymap::Mode::ConfirmQuit,
            InputMode::Help { .. } => keymap::Mode::Help,
            InputMode::Overwrite { .. } => keymap::Mode::Overwrite,
            InputMode::ChangedOnDisk { .. } => keymap::Mode::ChangedOnDisk,
            InputMode::ConfirmReload { .. } => keymap::Mode::ConfirmReload,
            InputMode::Recover => keymap::Mode::Recover,
            InputMode::Compare { .. } => keymap::Mode::Compare,
        }
    }
}

/// The line in the status bar.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Message {
    pub text: String,
    pub error: bool,
}

/// What the caller must do after an update: everything that touches the disk or ends the
/// session. The terminal loop hands these to `tui::session`; `render` carries none out.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Effect {
    None,
    /// Save the document through this path (the file it was loaded from or last saved to),
    /// checking first that nobody changed it since.
    Save(PathBuf),
    /// Save-as to the name typed (`~` not expanded yet): ask before replacing a file.
    SaveAs(String),
    /// Save to this path, replacing whatever is there: the user said so.
    Overwrite(PathBuf),
    /// Read the file again, discarding the edits: the user said so.
    Reload(PathBuf),
    /// Remove the recovery file offered at start: the user discarded it.
    DiscardRecovery,
    /// Write the modes table and the selected mode's shape (names chosen so that nothing is
    /// overwritten).
    Export(Export),
    Quit,
}

/// What one edit changed: enough to undo and redo it, and no copy of the model.
#[derive(Debug, Clone, PartialEq)]
pub enum Change {
    /// A number of the model.
    Value { field: Field, old: f64, new: f64 },
    /// Several numbers changed in one step (a column of selected rows): field, old, new.
    Values(Vec<(Field, f64, f64)>),
    /// A station row inserted at `index`.
    InsertStation { index: usize, row: Station },
    /// The station row that was at `index`, deleted.
    DeleteStation { index: usize, row: Station },
    /// A point mass added at `index` of the list.
    InsertPointMass { index: usize, mass: PointMass },
    /// The point mass that was at `index`, deleted.
    DeletePointMass { index: usize, mass: PointMass },
    /// The analysis settings (case, coupling, N, M).
    Analysis { old: Analysis, new: Analysis },
    /// A point mass renamed.
    Rename {
        index: usize,
        old: String,
        new: String,
    },
    /// The station table replaced as a whole (a block of rows pasted): the old and the new
    /// table (the stations only, not the model).
    Stations {
        old: Vec<Station>,
        new: Vec<Station>,
    },
}

/// Unsaved edits found in a recovery file when the model was opened.
#[derive(Debug, Clone)]
pub struct RecoveryOffer {
    /// The recovery file.
    pub file: PathBuf,
    /// The document it holds (validated).
    pub model: Model,
    /// When and by whom it was written, for the question ("written 3 min ago").
    pub about: String,
    /// The model's other recovery files (other sessions'), with what is known of each: the
    /// question lists them, and each is offered in turn after this one is discarded.
    pub others: Vec<(PathBuf, String)>,
}

/// One exported file: its name after the model's (`modes.csv`: `NAME.modes.csv`) and text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExportFile {
    pub suffix: String,
    pub text: String,
}

/// What an export writes, and where.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Export {
    /// The folder: the model's, or the current one.
    pub dir: PathBuf,
    /// The model file's name without its extension.
    pub stem: String,
    pub files: Vec<ExportFile>,
}

impl Export {
    /// The paths of the set numbered `k` (1: `NAME.…`, k > 1: `NAME-k.…`).
    pub fn paths(&self, k: usize) -> Vec<PathBuf> {
        let stem = if k <= 1 {
            self.stem.clone()
        } else {
            format!("{}-{k}", self.stem)
        };
        self.files
            .iter()
            .map(|f| self.dir.join(format!("{stem}.{}", f.suffix)))
            .collect()
    }

    /// The first set of paths none of which exists (by `exists`).
    pub fn free_paths(&self, exists: impl Fn(&Path) -> bool) -> Vec<PathBuf> {
        (1..)
            .map(|k| self.paths(k))
            .find(|ps| !ps.iter().any(|p| exists(p)))
            .unwrap_or_default()
    }
}

/// Why an export was not written (the disk side raises it, the status bar shows it).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ExportError {
    /// The folder to export into cannot be reached.
    #[error("{}: {reason}", .dir.display())]
    Folder { dir: PathBuf, reason: IoReason },
    /// A file of the chosen names was created by someone else while the export ran.
    #[error("{} appeared meanwhile (not replaced)", .0.display())]
    Appeared(PathBuf),
    /// A file could not be written.
    #[error("{0}")]
    Save(#[from] SaveError),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_export_error_names_the_file_or_folder() {
        let folder = ExportError::Folder {
            dir: PathBuf::from("/gone"),
            reason: IoReason::NotFound,
        };
        assert_eq!(folder.to_string(), format!("/gone: {}", IoReason::NotFound));
        assert_eq!(
            ExportError::Appeared(PathBuf::from("/d/w.modes.csv")).to_string(),
            "/d/w.modes.csv appeared meanwhile (not replaced)"
        );
    }
}
