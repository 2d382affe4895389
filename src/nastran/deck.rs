//! Reading a deck into cards: free field (commas), small field (8 characters) and large field
//! (16 characters, a `*` after the name, continuation lines starting with `*`), continuation
//! lines (`+`, `*`, a blank first field, or a free-field line past its ninth field), `$`
//! comments, tabs, `INCLUDE 'file'` (relative to the including file), and the sections: the
//! Executive and Case Control above `BEGIN BULK` are skipped except for `SPC = n`, and
//! `ENDDATA` ends the bulk data. A file without `BEGIN BULK` is all bulk data (an include file).
//!
//! Every field keeps its file, line and field number, so every later error points at it.

use std::path::{Path, PathBuf};
use std::rc::Rc;

use super::number::{parse_int, parse_real};
use crate::model::{Follow, read_regular_file};
use crate::nastran::{DeckError, DeckLocation, DeckProblem};

/// How deep `INCLUDE`s may nest.
pub const MAX_INCLUDE_DEPTH: usize = 20;

/// One bulk-data entry: its name and its data fields (field 2 onwards, continuation lines
/// appended; each line contributes exactly 8 fields, blanks included, so a field's index is
/// 8 × line + position).
#[derive(Debug, Clone)]
pub struct Card {
    /// Upper case, without the large-field `*`.
    pub name: String,
    pub fields: Vec<String>,
    file: Rc<str>,
    /// The physical line and its field number (2..=9) of each field.
    at: Vec<(usize, u8)>,
    line: usize,
}

impl Card {
    /// The field at `i` (0 = Nastran field 2), trimmed; blank past the end.
    pub fn text(&self, i: usize) -> &str {
        self.fields.get(i).map_or("", |s| s.as_str())
    }

    pub fn is_blank(&self, i: usize) -> bool {
        self.text(i).is_empty()
    }

    /// `CBAR 12`.
    pub fn label(&self) -> String {
        format!("{} {}", self.name, self.text(0))
    }

    /// Where the card is (its first line).
    pub fn location(&self) -> DeckLocation {
        DeckLocation {
            file: self.file.to_string(),
            line: Some(self.line),
            card: Some(self.label()),
            field: None,
        }
    }

    /// Where field `i` is.
    pub fn field_location(&self, i: usize, what: &'static str) -> DeckLocation {
        let (line, n) = match self.at.get(i) {
            Some(&(l, n)) => (l, n as usize),
            None => (
                self.at.last().map_or(self.line, |a| a.0),
                i % 8 + 2 + 10 * (i / 8),
            ),
        };
        DeckLocation {
            file: self.file.to_string(),
            line: Some(line),
            card: Some(self.label()),
            field: Some((n, what)),
        }
    }

    /// An error at the card.
    pub fn error(&self, problem: DeckProblem) -> DeckError {
        DeckError {
            at: self.location(),
            problem,
        }
    }

    /// An error at field `i`.
    pub fn field_error(&self, i: usize, what: &'static str, problem: DeckProblem) -> DeckError {
        DeckError {
            at: self.field_location(i, what),
            problem,
        }
    }

    /// An integer field, `None` when blank.
    pub fn int(&self, i: usize, what: &'static str) -> Result<Option<i64>, DeckError> {
        let t = self.text(i);
        if t.is_empty() {
            return Ok(None);
        }
        parse_int(t).map(Some).ok_or_else(|| {
            self.field_error(
                i,
                what,
                DeckProblem::BadNumber {
                    text: t.into(),
                    expected: "an integer",
                },
            )
        })
    }

    /// An integer field that must be given.
    pub fn req_int(&self, i: usize, what: &'static str) -> Result<i64, DeckError> {
        self.int(i, what)?
            .ok_or_else(|| self.field_error(i, what, DeckProblem::Missing))
    }

    /// A real field, `None` when blank.
    pub fn real(&self, i: usize, what: &'static str) -> Result<Option<f64>, DeckError> {
        let t = self.text(i);
        if t.is_empty() {
            return Ok(None);
        }
        parse_real(t).map(Some).ok_or_else(|| {
            self.field_error(
                i,
                what,
                DeckProblem::BadNumber {
                    text: t.into(),
                    expected: "a real number",
                },
            )
        })
    }

    /// A real field with a default for blank.
    pub fn real_or(&self, i: usize, what: &'static str, default: f64) -> Result<f64, DeckError> {
        Ok(self.real(i, what)?.unwrap_or(default))
    }

    /// The number of fields (trailing blanks included).
    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> usize {
        self.fields.len()
    }
}

/// A `$wingmodes: key = value` comment: what an export writes about the model beyond the
/// structure (its name, analysis settings, aerodynamic data, point-mass names).
#[derive(Debug, Clone)]
pub struct Annotation {
    pub key: String,
    pub value: String,
    pub at: DeckLocation,
}

/// A deck read into cards.
#[derive(Debug, Clone, Default)]
pub struct Deck {
    pub cards: Vec<Card>,
    /// `SPC = n` of the case control (the first one).
    pub spc_set: Option<i64>,
    pub annotations: Vec<Annotation>,
    /// The name of the first file, for messages about the deck as a whole.
    pub name: String,
}

/// Read a deck from a file (and the files it includes).
pub fn read(path: &Path) -> Result<Deck, DeckError> {
    let mut r = Reader::default();
    r.deck.name = path.display().to_string();
    r.file(path, 0, true)?;
    r.flush();
    Ok(r.deck)
}

/// Read a deck from text (`INCLUDE`s relative to `dir`, or refused without one).
pub fn parse(text: &str, name: &str, dir: Option<&Path>) -> Result<Deck, DeckError> {
    let mut r = Reader::default();
    r.deck.name = name.to_string();
    r.text(text, name, dir.map(Path::to_path_buf), 0, true)?;
    r.flush();
    Ok(r.deck)
}

#[derive(Default)]
struct Reader {
    deck: Deck,
    current: Option<Card>,
    ended: bool,
}

/// One physical line, split: the first field (name or continuation marker), the data fields
/// with their field numbers, and whether it is large field.
struct Line {
    first: String,
    data: Vec<(String, u8)>,
}

impl Reader {
    fn file(&mut self, path: &Path, depth: usize, top: bool) -> Result<(), DeckError> {
        let name = path.display().to_string();
        let (bytes, _) = read_regular_file(path, Follow::Yes).map_err(|p| DeckError {
            at: DeckLocation {
                file: name.clone(),
                ..DeckLocation::default()
            },
            problem: DeckProblem::Read(p),
        })?;
        // Decks are ASCII; anything else in a comment is kept as it can be.
        let text = String::from_utf8_lossy(&bytes);
        let dir = path.parent().map(Path::to_path_buf);
        self.text(&text, &name, dir, depth, top)
    }

    fn text(
        &mut self,
        text: &str,
        name: &str,
        dir: Option<PathBuf>,
        depth: usize,
        top: bool,
    ) -> Result<(), DeckError> {
        let file: Rc<str> = Rc::from(name);
        let has_bulk = text.lines().any(is_begin_bulk);
        let mut in_bulk = !(top && has_bulk);
        for (i, raw) in text.lines().enumerate() {
            if self.ended {
                return Ok(());
            }
            let lineno = i + 1;
            let raw = raw.trim_end_matches('\r');
            let (data, comment) = match raw.find('$') {
                Some(p) => (&raw[..p], Some(&raw[p + 1..])),
                None => (raw, None),
            };
            if let Some(c) = comment
                && let Some(rest) = c.trim_start().strip_prefix("wingmodes:")
                && let Some((k, v)) = rest.split_once('=')
            {
                self.deck.annotations.push(Annotation {
                    key: k.trim().to_string(),
                    value: v.trim().to_string(),
                    at: DeckLocation {
                        file: name.to_string(),
                        line: Some(lineno),
                        card: None,
                        field: None,
                    },
                });
            }
            let line = expand_tabs(data);
            if line.trim().is_empty() {
                continue;
            }
            let upper = line.trim().to_ascii_uppercase();
            if !in_bulk {
                if is_begin_bulk(&upper) {
                    in_bulk = true;
                } else if let Some(set) = case_spc(&upper)
                    && self.deck.spc_set.is_none()
                {
                    self.deck.spc_set = Some(set);
                }
                continue;
            }
            if upper.starts_with("ENDDATA") {
                self.flush();
                self.ended = true;
                return Ok(());
            }
            if is_begin_bulk(&upper) {
                continue;
            }
            if upper.starts_with("INCLUDE") {
                self.flush();
                let at = DeckLocation {
                    file: name.to_string(),
                    line: Some(lineno),
                    card: Some("INCLUDE".into()),
                    field: None,
                };
                let target = include_name(line.trim()).ok_or(DeckError {
                    at: at.clone(),
                    problem: DeckProblem::IncludeName,
                })?;
                if depth + 1 > MAX_INCLUDE_DEPTH {
                    return Err(DeckError {
                        at,
                        problem: DeckProblem::IncludeDepth(MAX_INCLUDE_DEPTH),
                    });
                }
                let p = PathBuf::from(&target);
                let p = match (&dir, p.is_relative()) {
                    (Some(d), true) => d.join(p),
                    _ => p,
                };
                self.file(&p, depth + 1, false).map_err(|mut e| {
                    if e.at.line.is_none() {
                        // the file itself cannot be read: say where it was included
                        e.at = DeckLocation {
                            file: format!("{} (included at {at})", e.at.file),
                            ..DeckLocation::default()
                        };
                    }
                    e
                })?;
                continue;
            }
            let parsed = split_line(&line);
            let c0 = line.chars().next().unwrap_or(' ');
            let continues = matches!(c0, '+' | '*' | ',' | ' ');
            if continues {
                match self.current.as_mut() {
                    Some(card) => {
                        for l in parsed {
                            push_line(card, l, lineno);
                        }
                    }
                    None => {
                        // A continuation with no card before it (a deck cut in the middle):
                        // nothing to continue; the line is skipped.
                    }
                }
                continue;
            }
            self.flush();
            let mut it = parsed.into_iter();
            let Some(first) = it.next() else { continue };
            let name_text = first
                .first
                .trim()
                .trim_end_matches('*')
                .to_ascii_uppercase();
            let mut card = Card {
                name: name_text,
                fields: Vec::new(),
                file: file.clone(),
                at: Vec::new(),
                line: lineno,
            };
            push_line(&mut card, first, lineno);
            for l in it {
                push_line(&mut card, l, lineno);
            }
            self.current = Some(card);
        }
        Ok(())
    }

    fn flush(&mut self) {
        if let Some(mut c) = self.current.take() {
            while c.fields.last().is_some_and(|f| f.is_empty()) {
                c.fields.pop();
                c.at.pop();
            }
            self.deck.cards.push(c);
        }
    }
}

fn push_line(card: &mut Card, l: Line, lineno: usize) {
    for (text, n) in l.data {
        card.fields.push(text);
        card.at.push((lineno, n));
    }
}

fn is_begin_bulk(line: &str) -> bool {
    let u = line.trim().to_ascii_uppercase();
    let mut w = u.split_whitespace();
    w.next() == Some("BEGIN") && w.next().is_some_and(|b| b.starts_with("BULK"))
}

/// `SPC = 101` in the case control.
fn case_spc(upper: &str) -> Option<i64> {
    let (k, v) = upper.split_once('=')?;
    if k.trim() != "SPC" {
        return None;
    }
    v.trim().parse().ok()
}

/// The file name of `INCLUDE 'name'` (single or double quotes).
fn include_name(line: &str) -> Option<String> {
    let rest = line.get(7..)?.trim();
    let q = rest.chars().next()?;
    if q != '\'' && q != '"' {
        return (!rest.is_empty()).then(|| rest.to_string());
    }
    let inner = &rest[1..];
    let end = inner.find(q)?;
    Some(inner[..end].to_string())
}

/// Tabs to the next multiple of 8 columns, as Nastran reads them.
fn expand_tabs(s: &str) -> String {
    if !s.contains('\t') {
        return s.to_string();
    }
    let mut out = String::with_capacity(s.len() + 16);
    let mut col = 0;
    for c in s.chars() {
        if c == '\t' {
            let n = 8 - col % 8;
            out.extend(std::iter::repeat_n(' ', n));
            col += n;
        } else {
            out.push(c);
            col += 1;
        }
    }
    out
}

/// Split a physical line into one or more lines of fields. A free-field line with more
/// fields than one line holds goes on as if its field 10 (the continuation marker) started a
/// new line.
fn split_line(line: &str) -> Vec<Line> {
    if line.contains(',') {
        let tokens: Vec<String> = line.split(',').map(|t| t.trim().to_string()).collect();
        let large = tokens[0].ends_with('*');
        let per = if large { 4 } else { 8 };
        let mut out = Vec::new();
        let mut first = tokens[0].clone();
        let mut rest = &tokens[1..];
        loop {
            let take = rest.len().min(per);
            let data = (0..per)
                .map(|k| {
                    let t = if k < take {
                        rest[k].clone()
                    } else {
                        String::new()
                    };
                    (t, field_number(large, out.len(), k))
                })
                .collect();
            out.push(Line { first, data });
            if rest.len() <= per + 1 {
                break;
            }
            first = rest[per].clone();
            rest = &rest[per + 1..];
        }
        return out;
    }
    let chars: Vec<char> = line.chars().collect();
    let col = |a: usize, b: usize| -> String {
        chars
            .get(a.min(chars.len())..b.min(chars.len()))
            .map(|s| s.iter().collect::<String>())
            .unwrap_or_default()
            .trim()
            .to_string()
    };
    let first = col(0, 8);
    let large = first.ends_with('*') || chars.first() == Some(&'*');
    let data = if large {
        (0..4)
            .map(|k| (col(8 + 16 * k, 24 + 16 * k), field_number(true, 0, k)))
            .collect()
    } else {
        (0..8)
            .map(|k| (col(8 + 8 * k, 16 + 8 * k), field_number(false, 0, k)))
            .collect()
    };
    vec![Line { first, data }]
}

/// The field number people count on a physical line: 2..=9 in small field, 2..=5 in large.
fn field_number(_large: bool, _line: usize, k: usize) -> u8 {
    (k + 2) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_three_formats_give_the_same_fields() {
        let small = "BEGIN BULK\nGRID           1       0     0.0   2.286     0.0\nCBAR          10       1       1       2      0.      0.      1.\nENDDATA\n";
        let free = "GRID,1,0,0.0,2.286,0.0\nCBAR,10,1,1,2,0.,0.,1.\n";
        let large = "GRID*                  1               0             0.0           2.286\n*                    0.0\nCBAR          10       1       1       2      0.      0.      1.\n";
        for t in [small, free, large] {
            let d = parse(t, "t.bdf", None).unwrap();
            assert_eq!(d.cards.len(), 2, "{t}");
            assert_eq!(d.cards[0].name, "GRID");
            assert_eq!(d.cards[0].text(0), "1");
            assert_eq!(d.cards[0].real(3, "X2").unwrap(), Some(2.286));
            assert_eq!(d.cards[0].real(4, "X3").unwrap(), Some(0.0));
            assert_eq!(d.cards[1].real(6, "X3").unwrap(), Some(1.0));
        }
    }

    #[test]
    fn continuations_comments_and_case_control() {
        let t = "SOL 103\nCEND\nSPC = 7\nBEGIN BULK\n$ a comment\nCONM2,1,3,,2.0,,,,,+\n+,1.,,2.,,,3.\nCONM2          2       3            2.0\n+             1.              2.\nENDDATA\nGRID,99\n";
        let d = parse(t, "t.bdf", None).unwrap();
        assert_eq!(d.spc_set, Some(7));
        assert_eq!(d.cards.len(), 2);
        for c in &d.cards {
            assert_eq!(c.real(8, "I11").unwrap(), Some(1.0));
            assert_eq!(c.real(10, "I22").unwrap(), Some(2.0));
        }
        assert_eq!(d.cards[0].real(13, "I33").unwrap(), Some(3.0));
        let loc = d.cards[1].field_location(10, "I22").to_string();
        assert_eq!(loc, "t.bdf:9: CONM2 2, field 4 (I22)");
    }
}
