//! The key table: every key binding of the workbench, in one `const` table. The dispatcher
//! ([`action_for`]), the `?` help overlay, the status bar's hints and prompts, and the README's
//! key table ([`markdown_table`]; a test compares it with the README) are all read from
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

    /// How the README names the mode.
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
    /// What the keys do, for the help overlay and the README.
    pub what: &'static str,
    /// For the hint line and the prompts: how many of the first keys to show, and a short
    /// label (`Tab panel`, `Enter accept`). Rows without a hint are in the help only.
    pub hint: Option<(usize, &'static str)>,
}

const NORMAL: &[Mode] = &[Mode::Normal];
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
        what: "move the cursor (in Modes: select the mode drawn)",
        hint: None,
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[
            (key(KeyCode::Tab), Action::NextPanel),
            (key(KeyCode::BackTab), Action::PrevPanel),
        ]),
        what: "next / previous panel",
        hint: Some((1, "panel")),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(key(KeyCode::Enter), Action::Edit)]),
        what: "edit the value under the cursor (type a number)",
        hint: Some((1, "edit")),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[
            (ch('+'), Action::Scale(SCALE_STEP)),
            (ch('-'), Action::Scale(1.0 / SCALE_STEP)),
            (ch('='), Action::Scale(SCALE_STEP)),
        ]),
        what: "multiply / divide the value by 1.05 (= is +)",
        hint: Some((2, "scale")),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[
            (ch('i'), Action::InsertStation),
            (ch('d'), Action::DeleteStation),
        ]),
        what: "insert a station (interpolated) / delete one",
        hint: None,
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('c'), Action::CycleCase)]),
        what: "case: symmetric > antisymmetric > cantilever",
        hint: Some((1, "case")),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('K'), Action::CycleCoupling)]),
        what: "coupling: coupled > bending > torsion",
        hint: Some((1, "coupling")),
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
        hint: Some((2, "N")),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[
            (ch('{'), Action::TorsionModes(-1)),
            (ch('}'), Action::TorsionModes(1)),
        ]),
        what: "fewer / more torsion functions M",
        hint: Some((2, "M")),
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
        hint: Some((1, "baseline")),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('S'), Action::ToggleSensitivity)]),
        what: "sensitivities (p/f)(df/dp) of the selected mode, for the column under the cursor",
        hint: None,
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('u'), Action::Undo), (ctrl('r'), Action::Redo)]),
        what: "undo / redo (every edit, case, coupling, N, M)",
        hint: Some((1, "undo")),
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
        hint: Some((1, "flutter")),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('s'), Action::Save), (ch('w'), Action::SaveAs)]),
        what: "save / save as",
        hint: Some((1, "save")),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('q'), Action::Quit), (ctrl('c'), Action::Quit)]),
        what: "quit (asks if there are unsaved changes)",
        hint: Some((1, "quit")),
    },
    Binding {
        modes: NORMAL,
        keys: Keys::Each(&[(ch('?'), Action::Help)]),
        what: "this help",
        hint: Some((1, "help")),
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
        hint: Some((1, "accept")),
    },
    Binding {
        modes: &[Mode::SaveAs],
        keys: Keys::Each(&[(key(KeyCode::Enter), Action::Accept)]),
        what: "save to the file named",
        hint: Some((1, "save")),
    },
    Binding {
        modes: PROMPTS,
        keys: Keys::Each(&[
            (key(KeyCode::Esc), Action::Cancel),
            (ctrl('c'), Action::Cancel),
        ]),
        what: "cancel (nothing changes)",
        hint: Some((1, "cancel")),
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
        hint: Some((1, "quit without saving")),
    },
    Binding {
        modes: &[Mode::ConfirmQuit],
        keys: Keys::Each(&[(ch('s'), Action::SaveAndQuit)]),
        what: "save, then quit",
        hint: Some((1, "save and quit")),
    },
    Binding {
        modes: &[Mode::ConfirmQuit],
        keys: Keys::Each(&[
            (ch('n'), Action::Cancel),
            (key(KeyCode::Esc), Action::Cancel),
        ]),
        what: "stay in the workbench",
        hint: Some((2, "stay")),
    },
    Binding {
        modes: &[Mode::Overwrite],
        keys: Keys::Each(&[(ch('y'), Action::Overwrite)]),
        what: "replace the existing file",
        hint: Some((1, "replace it")),
    },
    Binding {
        modes: &[Mode::Overwrite],
        keys: Keys::Each(&[
            (ch('n'), Action::Cancel),
            (key(KeyCode::Esc), Action::Cancel),
        ]),
        what: "do not save",
        hint: Some((2, "cancel")),
    },
    Binding {
        modes: &[Mode::ChangedOnDisk],
        keys: Keys::Each(&[(ch('o'), Action::Overwrite)]),
        what: "save over it (the other program's changes are lost)",
        hint: Some((1, "overwrite")),
    },
    Binding {
        modes: &[Mode::ChangedOnDisk],
        keys: Keys::Each(&[(ch('r'), Action::Reload)]),
        what: "read the file again, discarding the workbench's edits (asks first)",
        hint: Some((1, "reload")),
    },
    Binding {
        modes: &[Mode::ChangedOnDisk],
        keys: Keys::Each(&[
            (ch('c'), Action::Cancel),
            (key(KeyCode::Esc), Action::Cancel),
        ]),
        what: "do not save (the edits stay; save-as remains)",
        hint: Some((2, "cancel")),
    },
    Binding {
        modes: &[Mode::ConfirmReload],
        keys: Keys::Each(&[(ch('y'), Action::ConfirmReload)]),
        what: "discard the workbench's edits and reload",
        hint: Some((1, "discard edits and reload")),
    },
    Binding {
        modes: &[Mode::ConfirmReload],
        keys: Keys::Each(&[
            (ch('n'), Action::Cancel),
            (key(KeyCode::Esc), Action::Cancel),
        ]),
        what: "keep the edits (nothing is saved)",
        hint: Some((2, "keep the edits")),
    },
    Binding {
        modes: &[Mode::Recover],
        keys: Keys::Each(&[(ch('r'), Action::Recover)]),
        what: "recover the unsaved edits (the file changes only when saved)",
        hint: Some((1, "recover")),
    },
    Binding {
        modes: &[Mode::Recover],
        keys: Keys::Each(&[(ch('c'), Action::Compare)]),
        what: "compare: what the recovery file changes, one field per line",
        hint: Some((1, "compare")),
    },
    Binding {
        modes: &[Mode::Recover],
        keys: Keys::Each(&[(ch('d'), Action::DiscardRecovery)]),
        what: "discard the recovery file and edit the file as it is",
        hint: Some((1, "discard")),
    },
    Binding {
        modes: &[Mode::Recover],
        keys: Keys::Each(&[(ch('q'), Action::QuitNow)]),
        what: "quit, leaving the file and the recovery file as they are",
        hint: Some((1, "quit")),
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

/// The hints of a mode, in table order: `(keys, label)`, e.g. `("Tab", "panel")`.
pub fn hints(mode: Mode) -> Vec<(String, &'static str)> {
    bindings(mode)
        .filter_map(|b| {
            let (n, label) = b.hint?;
            let Keys::Each(keys) = b.keys else {
                return None;
            };
            let shown: Vec<String> = keys.iter().take(n).map(|(k, _)| k.to_string()).collect();
            Some((shown.join(" "), label))
        })
        .collect()
}

/// The hint of the binding that asks for `action` in `mode`, e.g. `? help`.
pub fn hint_for(mode: Mode, action: Action) -> Option<String> {
    bindings(mode)
        .find(|b| matches!(b.keys, Keys::Each(keys) if keys.iter().any(|&(_, a)| a == action)))
        .and_then(|b| {
            let (n, label) = b.hint?;
            let Keys::Each(keys) = b.keys else {
                return None;
            };
            let shown: Vec<String> = keys.iter().take(n).map(|(k, _)| k.to_string()).collect();
            Some(format!("{} {label}", shown.join(" ")))
        })
}

/// The key table as the README's markdown table: one row per binding, modes in table order.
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
        assert_eq!(action_for(Mode::Normal, Key::ch('x')), None);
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
