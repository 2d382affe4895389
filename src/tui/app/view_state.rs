//! How the workbench is looked at ([`ViewState`]): which panel has the keyboard, the cursors
//! and the selection of station rows, the selected mode, the open prompt or question, the
//! status message, and what the panels show (units, sensitivities, the flutter panel, how
//! frames are drawn). None of it is saved, and none of it changes the results.

use super::types::{InputMode, Message, Panel};

/// The view state of the workbench.
#[derive(Debug)]
pub struct ViewState {
    pub(super) focus: Panel,
    /// Stations cursor: row and column (a [`super::fields::STATION_COLUMNS`] index).
    pub(super) row: usize,
    pub(super) col: usize,
    /// Airplane cursor (an [`super::fields::airplane_fields`] index).
    pub(super) air_row: usize,
    /// The other end of the selection of station rows (the cursor row is one end), while
    /// one is being made.
    pub(super) visual: Option<usize>,
    /// Index of the selected mode in the solution.
    pub(super) selected: usize,
    /// The Stations panel shows the selected mode's sensitivities (`S`).
    pub(super) show_sensitivity: bool,
    pub(super) message: Option<Message>,
    pub(super) mode: InputMode,
    /// Axis labels in rad/s instead of Hz.
    pub(super) show_rad: bool,
    pub(super) ascii: bool,
    pub(super) color: bool,
    /// The flutter panel is drawn in place of the determinant chart (`f`; only while the
    /// model has aero data).
    pub(super) flutter_panel: bool,
    /// The flutter panel shows the flutter boundary (`F`) in place of V-g, V-f.
    pub(super) flutter_boundary: bool,
}

impl ViewState {
    /// Stations focused, the cursor on the first row's first value, no prompt.
    pub(super) fn new() -> ViewState {
        ViewState {
            focus: Panel::Stations,
            row: 0,
            col: 1,
            air_row: 0,
            visual: None,
            selected: 0,
            show_sensitivity: false,
            message: None,
            mode: InputMode::Normal,
            show_rad: false,
            ascii: false,
            color: true,
            flutter_panel: false,
            flutter_boundary: false,
        }
    }

    /// The selected station rows, first and last (inclusive), while a selection is made.
    pub(super) fn selection(&self) -> Option<(usize, usize)> {
        self.visual.map(|v| (v.min(self.row), v.max(self.row)))
    }

    /// Put `text` in the status bar, as information.
    pub(super) fn info(&mut self, text: impl Into<String>) {
        self.message = Some(Message {
            text: text.into(),
            error: false,
        });
    }

    /// Put `text` in the status bar, as an error.
    pub(super) fn error(&mut self, text: impl Into<String>) {
        self.message = Some(Message {
            text: text.into(),
            error: true,
        });
    }

    /// Keep the cursors on rows that exist: `stations` rows, `airplane` Airplane rows.
    pub(super) fn clamp(&mut self, stations: usize, airplane: usize) {
        let last = stations.saturating_sub(1);
        self.row = self.row.min(last);
        self.visual = self.visual.map(|v| v.min(last));
        self.air_row = self.air_row.min(airplane.saturating_sub(1));
    }
}
