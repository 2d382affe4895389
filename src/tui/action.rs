//! Key events → actions, according to the input mode.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use crate::tui::app::{App, InputMode};

/// A cursor direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dir {
    Up,
    Down,
    Left,
    Right,
}

/// Everything a key can ask for.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    Move(Dir),
    NextPanel,
    PrevPanel,
    /// Open the edit prompt on the value under the cursor.
    Edit,
    /// Multiply the value under the cursor.
    Scale(f64),
    InsertStation,
    DeleteStation,
    CycleCase,
    CycleCoupling,
    BendingModes(i8),
    TorsionModes(i8),
    /// Select mode n (1-based, as numbered in the Modes list).
    SelectMode(usize),
    Baseline,
    Undo,
    Redo,
    Save,
    SaveAs,
    /// Quit, asking first when there are unsaved changes.
    Quit,
    QuitNow,
    SaveAndQuit,
    Help,
    ToggleUnits,
    /// A key for the open text prompt.
    Input(KeyEvent),
    Accept,
    Cancel,
}

/// The scale step of `+` and `-`.
pub const SCALE_STEP: f64 = 1.05;

/// The action for a key in the app's current mode (None: the key means nothing here).
pub fn action_for(app: &App, key: KeyEvent) -> Option<Action> {
    if key.kind != KeyEventKind::Press {
        return None;
    }
    let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
    match &app.mode {
        InputMode::Edit { .. } | InputMode::SaveAs { .. } => Some(match key.code {
            KeyCode::Enter => Action::Accept,
            KeyCode::Esc => Action::Cancel,
            KeyCode::Char('c') if ctrl => Action::Cancel,
            _ => Action::Input(key),
        }),
        InputMode::ConfirmQuit => match key.code {
            KeyCode::Char('y') | KeyCode::Char('q') => Some(Action::QuitNow),
            KeyCode::Char('c') if ctrl => Some(Action::QuitNow),
            KeyCode::Char('s') => Some(Action::SaveAndQuit),
            KeyCode::Char('n') | KeyCode::Esc => Some(Action::Cancel),
            _ => None,
        },
        // Any key closes the help overlay.
        InputMode::Help => Some(Action::Cancel),
        InputMode::Normal => normal(key, ctrl),
    }
}

fn normal(key: KeyEvent, ctrl: bool) -> Option<Action> {
    use Action::*;
    Some(match key.code {
        KeyCode::Char('c') if ctrl => Quit,
        KeyCode::Char('r') if ctrl => Redo,
        _ if ctrl => return None,
        KeyCode::Up | KeyCode::Char('k') => Move(Dir::Up),
        KeyCode::Down | KeyCode::Char('j') => Move(Dir::Down),
        KeyCode::Left | KeyCode::Char('h') => Move(Dir::Left),
        KeyCode::Right | KeyCode::Char('l') => Move(Dir::Right),
        KeyCode::Tab => NextPanel,
        KeyCode::BackTab => PrevPanel,
        KeyCode::Enter => Edit,
        KeyCode::Char('+') | KeyCode::Char('=') => Scale(SCALE_STEP),
        KeyCode::Char('-') => Scale(1.0 / SCALE_STEP),
        KeyCode::Char('i') => InsertStation,
        KeyCode::Char('d') => DeleteStation,
        KeyCode::Char('c') => CycleCase,
        // `k` moves up (hjkl), so the coupling cycles on Shift-k.
        KeyCode::Char('K') => CycleCoupling,
        KeyCode::Char('[') => BendingModes(-1),
        KeyCode::Char(']') => BendingModes(1),
        KeyCode::Char('{') => TorsionModes(-1),
        KeyCode::Char('}') => TorsionModes(1),
        KeyCode::Char(c @ '1'..='9') => SelectMode(c as usize - '0' as usize),
        KeyCode::Char('b') => Baseline,
        KeyCode::Char('u') => Undo,
        KeyCode::Char('s') => Save,
        KeyCode::Char('w') => SaveAs,
        KeyCode::Char('q') => Quit,
        KeyCode::Char('?') => Help,
        KeyCode::Char('r') => ToggleUnits,
        _ => return None,
    })
}
