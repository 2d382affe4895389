//! What a key can ask the workbench to do. Actions are the workbench's own vocabulary: the key
//! table (`keymap.rs`) maps keys to them, and `app::update` carries them out.

pub use tui_input::InputRequest;

/// A cursor direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dir {
    Up,
    Down,
    Left,
    Right,
}

/// Everything a key can ask for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    Move(Dir),
    NextPanel,
    PrevPanel,
    /// Open the edit prompt on the value under the cursor.
    Edit,
    /// Multiply the value under the cursor.
    Scale(f64),
    /// Insert a row in the focused panel: a station (Stations), a point mass (Airplane).
    Insert,
    /// Delete the row under the cursor of the focused panel (a station, a point mass).
    Delete,
    /// Start or end a selection of station rows.
    Visual,
    /// Split the station under the cursor into a step (two rows at one x).
    Split,
    /// Rename the point mass under the cursor (Airplane).
    Rename,
    /// Write the modes table and the selected mode's shape to files.
    Export,
    /// Scroll the help by this many lines.
    Scroll(i16),
    CycleCase,
    CycleCoupling,
    /// Switch between the cantilever and the enriched basis.
    CycleBasis,
    BendingModes(i8),
    TorsionModes(i8),
    /// Select mode n (1-based, as numbered in the Modes list).
    SelectMode(usize),
    Baseline,
    /// Show or hide the selected mode's sensitivities in the Stations panel.
    ToggleSensitivity,
    Undo,
    Redo,
    Save,
    SaveAs,
    /// Quit, asking first when there are unsaved changes.
    Quit,
    /// Quit without saving (the edits are discarded).
    QuitNow,
    SaveAndQuit,
    /// Replace the file at the path asked about (save-as onto an existing file; a file
    /// changed on disk).
    Overwrite,
    /// Read the file that changed on disk again (asks first: the edits are discarded).
    Reload,
    /// Yes, reload and discard the edits.
    ConfirmReload,
    /// Take the unsaved edits of the recovery file found at start.
    Recover,
    /// Show what the recovery file would change.
    Compare,
    /// Remove the recovery file found at start.
    DiscardRecovery,
    Help,
    ToggleUnits,
    /// The flutter panel (V-g, V-f) in place of the determinant chart, or back.
    ToggleFlutter,
    /// The flutter boundary in the flutter panel (`F`).
    ToggleBoundary,
    /// Line editing in the open text prompt.
    Input(InputRequest),
    Accept,
    /// Close the prompt or question (nothing changes).
    Cancel,
}

/// The scale step of `+` and `-`.
pub const SCALE_STEP: f64 = 1.05;
