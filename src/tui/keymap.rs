//! The key table: every key binding of the workbench, in one `const` table. The dispatcher
//! ([`action_for`]), the `?` help overlay, the status bar's hints and prompts, and the
//! key table of `docs/workbench.md` ([`markdown_table`]; a test compares the two) are all read from
//! [`KEYMAP`], so they cannot disagree. A new key is one row here.

use super::action::{Action, Dir, InputRequest, SCALE_STEP};
use super::input::{Key, KeyCode};

/// What the keyboard means at the moment: one per kind of input the workbench can be in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Moving around and editing with single keys.
    Normal,
    /// The prompt that edits one value.
    Edit,
    /// The prompt that asks for a file name.
    SaveAs,
    /// The "unsaved changes" question on quit.
    ConfirmQuit,
    /// The `?` overlay.
    Help,
    /// Save-as onto a file that exists.
    Overwrite,
    /// A save found the file changed by another program.
    ChangedOnDisk,
    /// Reload, discarding the edits?
    ConfirmReload,
    /// A recovery file with unsaved edits was found at start.
    Recover,
    /// The list of what the recovery file changes.
    Compare,
}

impl Mode {
    pub const ALL: [Mode; 10] = [
        Mode::Normal,
        Mode::Edit,
        Mode::SaveAs,
        Mode::ConfirmQuit,
        Mode::Help,
        Mode::Overwrite,
        Mode::ChangedOnDisk,
        Mode::ConfirmReload,
        Mode::Recover,
        Mode::Compare,
    ];

    /// A question that only its listed keys answer (every other key does nothing).
    pub fn is_question(self) -> bool {
        matches!(
            self,
            Mode::ConfirmQuit
                | Mode::Overwrite
                | Mode::ChangedOnDisk
                | Mode::ConfirmReload
                | Mode::Recover
        )
    }

    /// How the key table of `docs/workbench.md` names the mode.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Normal => "normal",
            Mode::Edit => "edit prompt",
            Mode::SaveAs => "save-as prompt",
            Mode::ConfirmQuit => "quit prompt",
            Mode::Help => "help",
            Mode::Overwrite => "file-exists question",
            Mode::ChangedOnDisk => "changed-on-disk question",
            Mode::ConfirmReload => "reload question",
            Mode::Recover => "recovery question",
            Mode::Compare => "recovery compare",
        }
    }
}

/// The keys of a binding.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Keys {
    /// These keys, each with its action.
    Each(&'static [(Key, Action)]),
    /// Any character typed into the prompt (plain, shifted, or with Ctrl and Alt together, as
    /// AltGr arrives on some systems), inserted at the cursor.
    Typed,
    /// Any key the mode binds nowhere else.
    Any(Action),
}

/// One row of the key table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Binding {
    /// The modes the keys mean this in.
    pub modes: &'static [Mode],
    pub keys: Keys,
    /// What the keys do, for the help overlay and `docs/workbench.md`.
    pub what: &'static str,
    /// For the hint line and the prompts: how many of the first keys to show, a short label
    /// (`Tab panel`, `Enter accept`) and a rank: when the hint line does not fit the width,
    /// the hints of the highest rank are left out first (0: kept longest). Rows without a
    /// hint are in the help only.
    pub hint: Option<(usize, &'static str, u8)>,
}

const NORMAL: &[Mode] = &[Mode::Normal];
/// Lines `Space` scrolls the help by.
pub const HELP_PAGE: i16 = 10;
const PROMPTS: &[Mode] = &[Mode::Edit, Mode::SaveAs];

const fn ch(c: char) -> Key {
    Key::ch(c)
}

const fn key(code: KeyCode) -> Key {
    Key::plain(code)
}

const fn ctrl(c: char) -> Key {
    Key::ctrl(KeyCode::Char(c))
}

const fn edit(r: InputRequest) -> Action {
    Action::Input(r)
}

/// Every binding. Within a mode, a key may appear once (a test checks it); [`Keys::Typed`]
/// and [`Keys::Any`] apply to keys no other row of the mode binds.
pub const KEYMAP: &[Binding] = &[
    // Normal mode, in the order of the help overlay.
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[
            (key(KeyCode::Left), Action::Move(Dir::Left)),
            (key(KeyCode::Down), Action::Move(Dir::Down)),
            (key(KeyCode::Up), Action::Move(Dir::Up)),
            (key(KeyCode::Right), Action::Move(Dir::Right)),
            (ch('h'), Action::Move(Dir::Left)),
            (ch('j'), Action::Move(Dir::Down)),
            (ch('k'), Action::Move(Dir::Up)),
            (ch('l'), Action::Move(Dir::Right)),
        ]),
        what: "move the cursor (in Modes: select the mode drawn; with a selection: extend it)",
        hint: None,
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[
            (key(KeyCode::Tab), Action::NextPanel),
            (key(KeyCode::BackTab), Action::PrevPanel),
        ]),
        what: "next / previous panel",
        hint: Some((1, "panel", 4)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(key(KeyCode::Enter), Action::Edit)]),
        what: "edit the value under the cursor (in every selected row): typing replaces it; a number sets it, *x /x +x% -x% change it",
        hint: Some((1, "edit", 3)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[
            (ch('+'), Action::Scale(SCALE_STEP)),
            (ch('-'), Action::Scale(1.0 / SCALE_STEP)),
            (ch('='), Action::Scale(SCALE_STEP)),
        ]),
        what: "multiply / divide the value (in every selected row) by 1.05 (= is +)",
        hint: Some((2, "scale", 5)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[
            (ch('V'), Action::Visual),
            (key(KeyCode::Esc), Action::Cancel),
        ]),
        what: "select station rows: V starts, moving extends, V or Esc ends",
        hint: Some((1, "select", 7)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('i'), Action::Insert), (ch('d'), Action::Delete)]),
        what: "in Stations: insert a station (interpolated) / delete one; in Airplane: add a point mass / delete the one under the cursor",
        hint: Some((2, "add/del", 14)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('N'), Action::Rename)]),
        what: "in Airplane: rename the point mass under the cursor (typing replaces the name)",
        hint: None,
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('t'), Action::Split)]),
        what: "split the station under the cursor into a step (two rows at one x; edit the outboard one)",
        hint: Some((1, "step", 11)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('c'), Action::CycleCase)]),
        what: "case: symmetric > antisymmetric > cantilever",
        hint: Some((1, "case", 9)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('K'), Action::CycleCoupling)]),
        what: "coupling: coupled > bending > torsion",
        hint: Some((1, "coupling", 10)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('e'), Action::CycleBasis)]),
        what: "basis: cantilever > enriched (static responses at masses, steps, kinks)",
        hint: None,
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[
            (ch('['), Action::BendingModes(-1)),
            (ch(']'), Action::BendingModes(1)),
        ]),
        what: "fewer / more bending functions N",
        hint: Some((2, "N", 12)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[
            (ch('{'), Action::TorsionModes(-1)),
            (ch('}'), Action::TorsionModes(1)),
        ]),
        what: "fewer / more torsion functions M",
        hint: Some((2, "M", 13)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[
            (ch('1'), Action::SelectMode(1)),
            (ch('2'), Action::SelectMode(2)),
            (ch('3'), Action::SelectMode(3)),
            (ch('4'), Action::SelectMode(4)),
            (ch('5'), Action::SelectMode(5)),
            (ch('6'), Action::SelectMode(6)),
            (ch('7'), Action::SelectMode(7)),
            (ch('8'), Action::SelectMode(8)),
            (ch('9'), Action::SelectMode(9)),
        ]),
        what: "select mode n for the shape chart",
        hint: None,
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('b'), Action::Baseline)]),
        what: "set the baseline: modes matched to it by shape (MAC) for the change column, and the flutter speed",
        hint: Some((1, "baseline", 6)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('S'), Action::ToggleSensitivity)]),
        what: "sensitivities (p/f)(df/dp) of the selected mode, for the column under the cursor; with the flutter panel, (p/V)(dV/dp) of the flutter speed, also on the Airplane rows",
        hint: None,
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('u'), Action::Undo), (ctrl('r'), Action::Redo)]),
        what: "undo / redo (every edit, case, coupling, N, M)",
        hint: Some((1, "undo", 2)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('r'), Action::ToggleUnits)]),
        what: "frequency axis in Hz / rad/s",
        hint: None,
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('f'), Action::ToggleFlutter)]),
        what: "flutter panel: V-g, V-f in place of the determinant chart (aero data)",
        hint: Some((1, "flutter", 8)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('F'), Action::ToggleBoundary)]),
        what: "flutter boundary: flutter and divergence speeds vs altitude (or density) of the model as edited, in the flutter panel",
        hint: None,
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('x'), Action::Export)]),
        what: "export the modes table and the selected mode's shape (CSV and JSON, beside the model)",
        hint: Some((1, "export", 8)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('s'), Action::Save), (ch('w'), Action::SaveAs)]),
        what: "save / save as",
        hint: Some((1, "save", 1)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('q'), Action::Quit), (ctrl('c'), Action::Quit)]),
        what: "quit (asks if there are unsaved changes)",
        hint: Some((1, "quit", 0)),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('?'), Action::Help)]),
        what: "this help",
        hint: Some((1, "help", 0)),
    },
    Binding {
        modes: &[Mode::Help],
        keys: Keys::Each(&[
            (key(KeyCode::Down), Action::Scroll(1)),
            (key(KeyCode::Up), Action::Scroll(-1)),
            (ch('j'), Action::Scroll(1)),
            (ch('k'), Action::Scroll(-1)),
            (ch(' '), Action::Scroll(HELP_PAGE)),
        ]),
        what: "scroll this help (Space: a page)",
        hint: None,
    },
    Binding {
        modes: &[Mode::Help],
        keys: Keys::Any(Action::Cancel),
        what: "close this help",
        hint: None,
    },
    // The prompts.
    Binding {
        modes: &[Mode::Edit],
        keys: Keys::Each(&[(key(KeyCode::Enter), Action::Accept)]),
        what: "accept the value (a refused one keeps the old value and says why)",
        hint: Some((1, "accept", 0)),
    },
    Binding {
        modes: &[Mode::SaveAs],
        keys: Keys::Each(&[(key(KeyCode::Enter), Action::Accept)]),
        what: "save to the file named",
        hint: Some((1, "save", 0)),
    },
    Binding {
        modes: PROMPTS,
        keys: Keys::Each(&[
            (key(KeyCode::Esc), Action::Cancel),
            (ctrl('c'), Action::Cancel),
        ]),
        what: "cancel (nothing changes)",
        hint: Some((1, "cancel", 0)),
    },
    Binding {
        modes: PROMPTS,
        keys: Keys::Typed,
        what: "type the text at the cursor",
        hint: None,
    },
    Binding {
        modes: PROMPTS,
        keys: Keys::Each(&[
            (key(KeyCode::Left), edit(InputRequest::GoToPrevChar)),
            (key(KeyCode::Right), edit(InputRequest::GoToNextChar)),
            (ctrl('b'), edit(InputRequest::GoToPrevChar)),
            (ctrl('f'), edit(InputRequest::GoToNextChar)),
        ]),
        what: "cursor one character left / right",
        hint: None,
    },
    Binding {
        modes: PROMPTS,
        keys: Keys::Each(&[
            (Key::ctrl(KeyCode::Left), edit(InputRequest::GoToPrevWord)),
            (Key::ctrl(KeyCode::Right), edit(InputRequest::GoToNextWord)),
            (
                Key::alt(KeyCode::Char('b')),
                edit(InputRequest::GoToPrevWord),
            ),
            (
                Key::alt(KeyCode::Char('f')),
                edit(InputRequest::GoToNextWord),
            ),
        ]),
        what: "cursor one word left / right",
        hint: None,
    },
    Binding {
        modes: PROMPTS,
        keys: Keys::Each(&[
            (key(KeyCode::Home), edit(InputRequest::GoToStart)),
            (key(KeyCode::End), edit(InputRequest::GoToEnd)),
            (ctrl('a'), edit(InputRequest::GoToStart)),
            (ctrl('e'), edit(InputRequest::GoToEnd)),
        ]),
        what: "cursor to the start / end",
        hint: None,
    },
    Binding {
        modes: PROMPTS,
        keys: Keys::Each(&[
            (key(KeyCode::Backspace), edit(InputRequest::DeletePrevChar)),
            (key(KeyCode::Delete), edit(InputRequest::DeleteNextChar)),
            (ctrl('h'), edit(InputRequest::DeletePrevChar)),
        ]),
        what: "delete the character before / under the cursor",
        hint: None,
    },
    Binding {
        modes: PROMPTS,
        keys: Keys::Each(&[
            (ctrl('w'), edit(InputRequest::DeletePrevWord)),
            (
                Key::alt(KeyCode::Backspace),
                edit(InputRequest::DeletePrevWord),
            ),
        ]),
        what: "delete the word before the cursor",
        hint: None,
    },
    Binding {
        modes: PROMPTS,
        keys: Keys::Each(&[(
            Key::ctrl(KeyCode::Delete),
            edit(InputRequest::DeleteNextWord),
        )]),
        what: "delete the word after the cursor",
        hint: None,
    },
    Binding {
        modes: PROMPTS,
        keys: Keys::Each(&[
            (ctrl('u'), edit(InputRequest::DeleteLine)),
            (ctrl('k'), edit(InputRequest::DeleteTillEnd)),
        ]),
        what: "clear the field / delete to its end",
        hint: None,
    },
    Binding {
        modes: PROMPTS,
        keys: Keys::Each(&[(ctrl('y'), edit(InputRequest::Yank))]),
        what: "paste the text the last deletion removed",
        hint: None,
    },
    // The questions: only the keys listed answer them (q and Ctrl-c do nothing there).
    Binding {
        modes: &[Mode::ConfirmQuit],
        keys: Keys::Each(&[(ch('y'), Action::QuitNow)]),
        what: "quit without saving (the edits are lost)",
        hint: Some((1, "quit without saving", 0)),
    },
    Binding {
        modes: &[Mode::ConfirmQuit],
        keys: Keys::Each(&[(ch('s'), Action::SaveAndQuit)]),
        what: "save, then quit",
        hint: Some((1, "save and quit", 0)),
    },
    Binding {
        modes: &[Mode::ConfirmQuit],
        keys: Keys::Each(&[
            (ch('n'), Action::Cancel),
            (key(KeyCode::Esc), Action::Cancel),
        ]),
        what: "stay in the workbench",
        hint: Some((2, "stay", 0)),
    },
    Binding {
        modes: &[Mode::Overwrite],
        keys: Keys::Each(&[(ch('y'), Action::Overwrite)]),
        what: "replace the existing file",
        hint: Some((1, "replace it", 0)),
    },
    Binding {
        modes: &[Mode::Overwrite],
        keys: Keys::Each(&[
            (ch('n'), Action::Cancel),
            (key(KeyCode::Esc), Action::Cancel),
        ]),
        what: "do not save",
        hint: Some((2, "cancel", 0)),
    },
    Binding {
        modes: &[Mode::ChangedOnDisk],
        keys: Keys::Each(&[(ch('o'), Action::Overwrite)]),
        what: "save over it (the other program's changes are lost)",
        hint: Some((1, "overwrite", 0)),
    },
    Binding {
        modes: &[Mode::ChangedOnDisk],
        keys: Keys::Each(&[(ch('r'), Action::Reload)]),
        what: "read the file again, discarding the workbench's edits (asks first)",
        hint: Some((1, "reload", 0)),
    },
    Binding {
        modes: &[Mode::ChangedOnDisk],
        keys: Keys::Each(&[
            (ch('c'), Action::Cancel),
            (key(KeyCode::Esc), Action::Cancel),
        ]),
        what: "do not save (the edits stay; save-as remains)",
        hint: Some((2, "cancel", 0)),
    },
    Binding {
        modes: &[Mode::ConfirmReload],
        keys: Keys::Each(&[(ch('y'), Action::ConfirmReload)]),
        what: "discard the workbench's edits and reload",
        hint: Some((1, "discard edits and reload", 0)),
    },
    Binding {
        modes: &[Mode::ConfirmReload],
        keys: Keys::Each(&[
            (ch('n'), Action::Cancel),
            (key(KeyCode::Esc), Action::Cancel),
        ]),
        what: "keep the edits (nothing is saved)",
        hint: Some((2, "keep the edits", 0)),
    },
    Binding {
        modes: &[Mode::Recover],
        keys: Keys::Each(&[(ch('r'), Action::Recover)]),
        what: "recover the unsaved edits (the file changes only when saved)",
        hint: Some((1, "recover", 0)),
    },
    Binding {
        modes: &[Mode::Recover],
        keys: Keys::Each(&[(ch('c'), Action::Compare)]),
        what: "compare: what the recovery file changes, one field per line",
        hint: Some((1, "compare", 0)),
    },
    Binding {
        modes: &[Mode::Recover],
        keys: Keys::Each(&[(ch('d'), Action::DiscardRecovery)]),
        what: "discard this recovery file (the model's next one is offered, if any)",
        hint: Some((1, "discard", 0)),
    },
    Binding {
        modes: &[Mode::Recover],
        keys: Keys::Each(&[(ch('q'), Action::QuitNow)]),
        what: "quit, leaving the file and the recovery file as they are",
        hint: Some((1, "quit", 0)),
    },
    Binding {
        modes: &[Mode::Compare],
        keys: Keys::Any(Action::Cancel),
        what: "back to the recovery question",
        hint: None,
    },
];

/// The bindings of one mode, in table order.
pub fn bindings(mode: Mode) -> impl Iterator<Item = &'static Binding> {
    KEYMAP.iter().filter(move |b| b.modes.contains(&mode))
}

/// The action a key means in a mode, if any: an exact binding first, then a typed character
/// (in a prompt), then the mode's catch-all.
pub fn action_for(mode: Mode, key: Key) -> Option<Action> {
    let exact = bindings(mode).find_map(|b| match b.keys {
        Keys::Each(keys) => keys.iter().find(|(k, _)| *k == key).map(|&(_, a)| a),
        _ => None,
    });
    if exact.is_some() {
        return exact;
    }
    for b in bindings(mode) {
        match b.keys {
            Keys::Typed => {
                if let KeyCode::Char(c) = key.code
                    && key.ctrl == key.alt
                {
                    return Some(Action::Input(InputRequest::InsertChar(c)));
                }
            }
            Keys::Any(a) => return Some(a),
            Keys::Each(_) => {}
        }
    }
    None
}

/// The keys of a binding as people read them: names separated by spaces, the four arrow keys
/// as `arrows` and the digits 1 to 9 as `1-9`.
pub fn key_label(b: &Binding) -> String {
    label_parts(b).join(" ")
}

/// The parts of [`key_label`], one per key or group.
fn label_parts(b: &Binding) -> Vec<String> {
    match b.keys {
        Keys::Typed => vec!["(characters)".into()],
        Keys::Any(_) => vec!["(any key)".into()],
        Keys::Each(keys) => {
            let ks: Vec<Key> = keys.iter().map(|&(k, _)| k).collect();
            let arrows = [KeyCode::Up, KeyCode::Down, KeyCode::Left, KeyCode::Right];
            let has_arrows = arrows.iter().all(|&a| ks.contains(&Key::plain(a)));
            let digits: Vec<Key> = ('1'..='9').map(Key::ch).collect();
            let has_digits = digits.iter().all(|d| ks.contains(d));
            let mut out = Vec::new();
            for k in ks {
                let arrow = has_arrows && arrows.iter().any(|&a| k == Key::plain(a));
                let digit = has_digits && digits.contains(&k);
                match (arrow, digit) {
                    (true, _) if !out.iter().any(|p| p == "arrows") => out.push("arrows".into()),
                    (false, true) if !out.iter().any(|p| p == "1-9") => out.push("1-9".into()),
                    (true, _) | (_, true) => {}
                    (false, false) => out.push(k.to_string()),
                }
            }
            out
        }
    }
}

/// One hint of the hint line or a prompt: its keys as shown (`+ -`), its label and its rank
/// (see [`Binding::hint`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Hint {
    pub keys: String,
    pub label: &'static str,
    pub rank: u8,
}

impl Hint {
    fn of(b: &Binding) -> Option<Hint> {
        let (n, label, rank) = b.hint?;
        let Keys::Each(keys) = b.keys else {
            return None;
        };
        let shown: Vec<String> = keys.iter().take(n).map(|(k, _)| k.to_string()).collect();
        Some(Hint {
            keys: shown.join(" "),
            label,
            rank,
        })
    }
}

impl std::fmt::Display for Hint {
    /// `Tab panel`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {}", self.keys, self.label)
    }
}

/// The hints of a mode, in table order, e.g. `Tab panel`.
pub fn hints(mode: Mode) -> Vec<Hint> {
    bindings(mode).filter_map(Hint::of).collect()
}

/// The hint of the binding that asks for `action` in `mode`, e.g. `? help`.
pub fn hint_for(mode: Mode, action: Action) -> Option<String> {
    bindings(mode)
        .find(|b| matches!(b.keys, Keys::Each(keys) if keys.iter().any(|&(_, a)| a == action)))
        .and_then(Hint::of)
        .map(|h| h.to_string())
}

/// The first key that asks for `action` in `mode`, as people read it (`i`, `Ctrl-r`).
pub fn key_for(mode: Mode, action: Action) -> Option<String> {
    bindings(mode).find_map(|b| match b.keys {
        Keys::Each(keys) => keys
            .iter()
            .find(|&&(_, a)| a == action)
            .map(|(k, _)| k.to_string()),
        _ => None,
    })
}

/// `hints` joined by `sep` in table order, leaving out the highest ranks until the text is at
/// most `width` characters (the hints of rank 0 stay, whatever the width).
pub fn fit_hints(hints: &[Hint], sep: &str, width: usize) -> String {
    let mut max_rank = hints.iter().map(|h| h.rank).max().unwrap_or(0);
    loop {
        let text = hints
            .iter()
            .filter(|h| h.rank <= max_rank)
            .map(|h| h.to_string())
            .collect::<Vec<_>>()
            .join(sep);
        if text.chars().count() <= width || max_rank == 0 {
            return text;
        }
        max_rank -= 1;
    }
}

/// A line of the `?` help.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum HelpLine {
    /// Keys and what they do.
    Keys(String, &'static str),
    /// A sentence.
    Text(&'static str),
    Blank,
}

/// How the edit prompt reads what is typed (the help says it; the prompt's refusals too).
pub const EDIT_SYNTAX: &str = "In the edit prompt a number sets the value (-70 too); *1.1, /2, +10% and -5% change it. The prefilled value is selected: typing replaces it, a movement key keeps it for editing.";

/// The `?` help: the keys of normal mode, then those of the prompts (the line editing the
/// prompts really support), then the help's own, all from the key table.
pub fn help_lines() -> Vec<HelpLine> {
    let keys = |mode: Mode| {
        bindings(mode)
            .filter(|b| b.modes.contains(&mode))
            .map(|b| HelpLine::Keys(key_label(b), b.what))
            .collect::<Vec<_>>()
    };
    let mut out = keys(Mode::Normal);
    out.push(HelpLine::Blank);
    out.push(HelpLine::Text(EDIT_SYNTAX));
    out.extend(
        KEYMAP
            .iter()
            .filter(|b| b.modes.contains(&Mode::Edit))
            .map(|b| HelpLine::Keys(key_label(b), b.what)),
    );
    out.push(HelpLine::Blank);
    out.extend(keys(Mode::Help));
    out.push(HelpLine::Blank);
    out.push(HelpLine::Text(
        "Zeros of D are numbered by mode; [n] is the selected one.",
    ));
    out
}

/// The key table as the markdown table of `docs/workbench.md`: one row per binding, modes in table order.
pub fn markdown_table() -> String {
    let mut out = String::from("| mode | keys | action |\n| --- | --- | --- |\n");
    for b in KEYMAP {
        let modes: Vec<&str> = b.modes.iter().map(|m| m.name()).collect();
        let keys: Vec<String> = label_parts(b)
            .into_iter()
            .map(|p| match p.as_str() {
                "arrows" | "(characters)" | "(any key)" => p.trim_matches(['(', ')']).to_string(),
                "1-9" => "`1`–`9`".to_string(),
                _ => format!("`{p}`"),
            })
            .collect();
        out.push_str(&format!(
            "| {} | {} | {} |\n",
            modes.join(", "),
            keys.join(" "),
            b.what
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_key_is_bound_twice_in_a_mode() {
        for mode in Mode::ALL {
            let mut seen: Vec<Key> = Vec::new();
            let mut catch_all = 0;
            for b in bindings(mode) {
                match b.keys {
                    Keys::Each(keys) => {
                        for &(k, _) in keys {
                            assert!(!seen.contains(&k), "{k} twice in {mode:?}");
                            seen.push(k);
                        }
                    }
                    Keys::Any(_) => catch_all += 1,
                    Keys::Typed => {}
                }
            }
            assert!(catch_all <= 1, "{mode:?} has two catch-all rows");
        }
    }

    #[test]
    fn labels_collapse_arrows_and_digits() {
        assert_eq!(key_label(&KEYMAP[0]), "arrows h j k l");
        let digits = KEYMAP
            .iter()
            .find(|b| matches!(b.keys, Keys::Each(k) if k[0].1 == Action::SelectMode(1)))
            .unwrap();
        assert_eq!(key_label(digits), "1-9");
    }

    #[test]
    fn lookup_follows_the_table() {
        assert_eq!(
            action_for(Mode::Normal, Key::ch('K')),
            Some(Action::CycleCoupling)
        );
        assert_eq!(action_for(Mode::Normal, Key::ch('Z')), None);
        assert_eq!(action_for(Mode::Help, Key::ch('x')), Some(Action::Cancel));
        assert_eq!(
            action_for(Mode::Edit, Key::ch('x')),
            Some(Action::Input(InputRequest::InsertChar('x')))
        );
        assert_eq!(
            action_for(Mode::Edit, Key::ctrl(KeyCode::Char('a'))),
            Some(Action::Input(InputRequest::GoToStart))
        );
        // Ctrl with an unbound letter types nothing; Tab does nothing in a prompt.
        assert_eq!(action_for(Mode::Edit, Key::ctrl(KeyCode::Char('z'))), None);
        assert_eq!(action_for(Mode::SaveAs, Key::plain(KeyCode::Tab)), None);
        assert_eq!(
            hint_for(Mode::Normal, Action::Help).as_deref(),
            Some("? help")
        );
    }
}
