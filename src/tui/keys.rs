//! Vim-style key notation for replaying keys headlessly: each plain character is one key press;
//! special keys are written in angle brackets: `<Enter>`, `<Esc>`, `<Tab>`, `<S-Tab>`, `<Up>`,
//! `<Down>`, `<Left>`, `<Right>`, `<BS>`, `<Space>`, `<C-r>`, `<C-c>`, and `<lt>` for a literal `<`.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// Parse a key string, or say which part is not understood.
pub fn parse(keys: &str) -> Result<Vec<KeyEvent>, String> {
    let mut out = Vec::new();
    let mut rest = keys;
    while let Some(c) = rest.chars().next() {
        if c == '<'
            && let Some(end) = rest.find('>')
        {
            let name = &rest[1..end];
            out.push(special(name).ok_or_else(|| {
                format!("--keys: unknown key <{name}> (known: <Enter> <Esc> <Tab> <S-Tab> <Up> <Down> <Left> <Right> <BS> <Space> <C-x> <lt>)")
            })?);
            rest = &rest[end + 1..];
            continue;
        }
        out.push(KeyEvent::new(KeyCode::Char(c), shift_for(c)));
        rest = &rest[c.len_utf8()..];
    }
    Ok(out)
}

fn shift_for(c: char) -> KeyModifiers {
    if c.is_ascii_uppercase() {
        KeyModifiers::SHIFT
    } else {
        KeyModifiers::NONE
    }
}

fn special(name: &str) -> Option<KeyEvent> {
    let k = |code| KeyEvent::new(code, KeyModifiers::NONE);
    Some(match name {
        "Enter" | "CR" => k(KeyCode::Enter),
        "Esc" => k(KeyCode::Esc),
        "Tab" => k(KeyCode::Tab),
        "S-Tab" => KeyEvent::new(KeyCode::BackTab, KeyModifiers::SHIFT),
        "Up" => k(KeyCode::Up),
        "Down" => k(KeyCode::Down),
        "Left" => k(KeyCode::Left),
        "Right" => k(KeyCode::Right),
        "BS" => k(KeyCode::Backspace),
        "Del" => k(KeyCode::Delete),
        "Space" => k(KeyCode::Char(' ')),
        "lt" => k(KeyCode::Char('<')),
        _ => {
            let c = name.strip_prefix("C-")?;
            let mut chars = c.chars();
            let ch = chars.next()?;
            if chars.next().is_some() {
                return None;
            }
            KeyEvent::new(KeyCode::Char(ch), KeyModifiers::CONTROL)
        }
    })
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
        assert_eq!(
            k[12],
            KeyEvent::new(KeyCode::Char('r'), KeyModifiers::CONTROL)
        );
        assert_eq!(k[13].code, KeyCode::BackTab);
        assert!(parse("<Nope>").unwrap_err().contains("<Nope>"));
        // An unmatched '<' is a plain key.
        assert_eq!(parse("<").unwrap().len(), 1);
    }
}
