//! The workbench's own key type, and the vim-style notation that writes keys as text.
//!
//! A [`Key`] is what the state machine understands: the terminal edge (`terminal.rs`) converts
//! crossterm's events into it, and `render --keys` parses it from text with [`parse`], so
//! nothing below the edge depends on the terminal library.
//!
//! Notation: each plain character is one key press; special keys are written in angle
//! brackets (see [`SPECIAL`]): `<Enter>`, `<Esc>`, `<Tab>`, `<S-Tab>`, `<Up>`, `<Down>`,
//! `<Left>`, `<Right>`, `<Home>`, `<End>`, `<BS>`, `<Del>`, `<Space>`, `<C-x>` for Ctrl-x, and
//! `<lt>` for a literal `<`.

use std::fmt;

use thiserror::Error;

/// A key, without modifiers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum KeyCode {
    /// A character as typed (upper case for shifted letters).
    Char(char),
    Enter,
    Esc,
    Tab,
    /// Shift-Tab.
    BackTab,
    Backspace,
    Delete,
    Up,
    Down,
    Left,
    Right,
    Home,
    End,
}

/// A key press: a code with the Ctrl and Alt modifiers (Shift is in the character itself).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Key {
    pub code: KeyCode,
    pub ctrl: bool,
    pub alt: bool,
}

impl Key {
    /// A key without modifiers.
    pub const fn plain(code: KeyCode) -> Key {
        Key {
            code,
            ctrl: false,
            alt: false,
        }
    }

    /// A character key.
    pub const fn ch(c: char) -> Key {
        Key::plain(KeyCode::Char(c))
    }

    /// Ctrl with a key.
    pub const fn ctrl(code: KeyCode) -> Key {
        Key {
            code,
            ctrl: true,
            alt: false,
        }
    }

    /// Alt with a key.
    pub const fn alt(code: KeyCode) -> Key {
        Key {
            code,
            ctrl: false,
            alt: true,
        }
    }
}

impl fmt::Display for KeyCode {
    /// The name shown in the help and the key table of `docs/workbench.md`: `Enter`, `S-Tab`, `Space`, `q`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KeyCode::Char(' ') => f.write_str("Space"),
            KeyCode::Char(c) => write!(f, "{c}"),
            KeyCode::Enter => f.write_str("Enter"),
            KeyCode::Esc => f.write_str("Esc"),
            KeyCode::Tab => f.write_str("Tab"),
            KeyCode::BackTab => f.write_str("S-Tab"),
            KeyCode::Backspace => f.write_str("Backspace"),
            KeyCode::Delete => f.write_str("Delete"),
            KeyCode::Up => f.write_str("Up"),
            KeyCode::Down => f.write_str("Down"),
            KeyCode::Left => f.write_str("Left"),
            KeyCode::Right => f.write_str("Right"),
            KeyCode::Home => f.write_str("Home"),
            KeyCode::End => f.write_str("End"),
        }
    }
}

impl fmt::Display for Key {
    /// `Ctrl-r`, `Alt-b`, `Enter`, `K`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.ctrl {
            f.write_str("Ctrl-")?;
        }
        if self.alt {
            f.write_str("Alt-")?;
        }
        write!(f, "{}", self.code)
    }
}

/// The special keys of the notation, by name.
pub const SPECIAL: &[(&str, KeyCode)] = &[
    ("Enter", KeyCode::Enter),
    ("CR", KeyCode::Enter),
    ("Esc", KeyCode::Esc),
    ("Tab", KeyCode::Tab),
    ("S-Tab", KeyCode::BackTab),
    ("Up", KeyCode::Up),
    ("Down", KeyCode::Down),
    ("Left", KeyCode::Left),
    ("Right", KeyCode::Right),
    ("Home", KeyCode::Home),
    ("End", KeyCode::End),
    ("BS", KeyCode::Backspace),
    ("Del", KeyCode::Delete),
    ("Space", KeyCode::Char(' ')),
    ("lt", KeyCode::Char('<')),
];

/// A name in angle brackets that is not a key of the notation.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown key <{name}> (known: {})", known_names())]
pub struct NotationError {
    pub name: String,
}

fn known_names() -> String {
    let mut names: Vec<String> = SPECIAL
        .iter()
        .filter(|(n, _)| *n != "CR")
        .map(|(n, _)| format!("<{n}>"))
        .collect();
    names.push("<C-x>".into());
    names.join(" ")
}

/// Parse a key string, or say which part is not understood.
pub fn parse(keys: &str) -> Result<Vec<Key>, NotationError> {
    let mut out = Vec::new();
    let mut rest = keys;
    while let Some(c) = rest.chars().next() {
        if c == '<'
            && let Some(end) = rest.find('>')
        {
            let name = &rest[1..end];
            out.push(special(name).ok_or_else(|| NotationError {
                name: name.to_string(),
            })?);
            rest = &rest[end + 1..];
            continue;
        }
        out.push(Key::ch(c));
        rest = &rest[c.len_utf8()..];
    }
    Ok(out)
}

fn special(name: &str) -> Option<Key> {
    if let Some(&(_, code)) = SPECIAL.iter().find(|(n, _)| *n == name) {
        return Some(Key::plain(code));
    }
    let c = name.strip_prefix("C-")?;
    let mut chars = c.chars();
    let ch = chars.next()?;
    if chars.next().is_some() {
        return None;
    }
    Some(Key::ctrl(KeyCode::Char(ch)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_documented_example() {
        let k = parse("jj<Enter>1.2e10<Enter>c<lt><C-r><S-Tab>").unwrap();
        assert_eq!(k.len(), 2 + 1 + 6 + 1 + 1 + 1 + 1 + 1);
        assert_eq!(k[2].code, KeyCode::Enter);
        assert_eq!(k[11].code, KeyCode::Char('<'));
        assert_eq!(k[12], Key::ctrl(KeyCode::Char('r')));
        assert_eq!(k[13].code, KeyCode::BackTab);
        assert!(parse("<Nope>").unwrap_err().to_string().contains("<Nope>"));
        // An unmatched '<' is a plain key.
        assert_eq!(parse("<").unwrap().len(), 1);
    }

    #[test]
    fn names_for_people() {
        assert_eq!(Key::ctrl(KeyCode::Char('r')).to_string(), "Ctrl-r");
        assert_eq!(Key::plain(KeyCode::BackTab).to_string(), "S-Tab");
        assert_eq!(Key::alt(KeyCode::Backspace).to_string(), "Alt-Backspace");
        assert_eq!(Key::ch(' ').to_string(), "Space");
    }
}
