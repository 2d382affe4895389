//! Where every node of a YAML document lies in its text, from the spans of saphyr-parser's
//! events.
//!
//! The parser's event spans are exact at their start (a scalar's first byte, or the anchor or
//! tag before it; a flow collection's bracket) but not always at their end (a double-quoted
//! scalar's span can run on over a trailing comment, a block collection ends where the next
//! token begins). So the tree below takes each start from the parser and finds each end itself:
//! a plain scalar's end from its value, a quoted one's by scanning to the closing quote, an
//! alias's by its name, a flow collection's at its closing bracket, a block collection's at the
//! end of its last child. Block scalars (`|`, `>`) are kept but marked: nothing is patched
//! inside them.
//!
//! Positions are byte offsets into the text (the parser counts characters; they are converted
//! on the way).

use std::collections::HashMap;

use saphyr_parser::{Event, Parser, ScalarStyle, ScanError, Span};
use thiserror::Error;

use crate::model::prescan::PreScanError;

pub(crate) type NodeId = usize;

/// A node. Positions are kept as `u32` (a model is at most 16 MiB) to keep the tree of a
/// 100,000-station model small.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Node {
    pub kind: Kind,
    props_start: u32,
    start: u32,
    end: u32,
    anchor: u32,
}

impl Node {
    /// First byte of the node's properties (anchor, tag), or of the node when it has none.
    pub fn props_start(&self) -> usize {
        self.props_start as usize
    }
    /// First byte of the node itself.
    pub fn start(&self) -> usize {
        self.start as usize
    }
    /// One past its last byte.
    pub fn end(&self) -> usize {
        self.end as usize
    }
    /// Anchor id (0: none).
    pub fn anchor(&self) -> usize {
        self.anchor as usize
    }
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Kind {
    Scalar { style: ScalarStyle },
    Alias,
    Map { flow: bool, entries: Vec<Entry> },
    Seq { flow: bool, items: Vec<NodeId> },
}

/// A mapping entry: a scalar key and its value.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Entry {
    key_start: u32,
    key_end: u32,
    value: u32,
    /// The key's value when it is not its text (a quoted or multi-line key).
    key_owned: Option<Box<str>>,
}

impl Entry {
    pub fn key_start(&self) -> usize {
        self.key_start as usize
    }
    pub fn key_end(&self) -> usize {
        self.key_end as usize
    }
    pub fn value(&self) -> NodeId {
        self.value as usize
    }
    /// The key's value (`text` is the located text).
    pub fn key<'t>(&'t self, text: &'t str) -> &'t str {
        match &self.key_owned {
            Some(k) => k,
            None => &text[self.key_start()..self.key_end()],
        }
    }
}

/// The located document.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Tree {
    pub nodes: Vec<Node>,
    pub root: NodeId,
    /// The alias nodes that refer to each anchor id.
    pub aliases: HashMap<usize, Vec<NodeId>>,
}

impl Tree {
    /// Move every position by `f` (which must keep their order).
    pub fn shift(&mut self, f: impl Fn(usize) -> usize) {
        let g = |p: u32| f(p as usize) as u32;
        for n in &mut self.nodes {
            n.props_start = g(n.props_start);
            n.start = g(n.start);
            n.end = g(n.end);
            if let Kind::Map { entries, .. } = &mut n.kind {
                for e in entries {
                    e.key_start = g(e.key_start);
                    e.key_end = g(e.key_end);
                }
            }
        }
    }
}

/// Why a text could not be located.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum LocateError {
    /// The event parser refused the text.
    #[error("{0}")]
    Parse(ScanError),
    /// The pre-scan refused the text (the loader would refuse it too).
    #[error("{0}")]
    PreScan(PreScanError),
    /// The events do not make a document (a collection closed that was not open).
    #[error("unbalanced collection")]
    Unbalanced,
    /// A mapping ended between a key and its value.
    #[error("a key without a value")]
    KeyWithoutValue,
    /// A construct the locator does not handle.
    #[error("it has {0}")]
    Unsupported(&'static str),
}

/// Converts the parser's character indices to byte offsets, walking from the last answer
/// (the parser reports positions almost in order, so this is linear overall).
struct CharToByte<'a> {
    text: &'a str,
    ascii: bool,
    chars: usize,
    bytes: usize,
}

impl<'a> CharToByte<'a> {
    fn new(text: &'a str) -> CharToByte<'a> {
        CharToByte {
            text,
            ascii: text.is_ascii(),
            chars: 0,
            bytes: 0,
        }
    }

    fn byte(&mut self, chars: usize) -> usize {
        if self.ascii {
            return chars.min(self.text.len());
        }
        let b = self.text.as_bytes();
        while self.chars < chars && self.bytes < b.len() {
            self.bytes += 1;
            while self.bytes < b.len() && (b[self.bytes] & 0xC0) == 0x80 {
                self.bytes += 1;
            }
            self.chars += 1;
        }
        while self.chars > chars {
            self.bytes -= 1;
            while self.bytes > 0 && (b[self.bytes] & 0xC0) == 0x80 {
                self.bytes -= 1;
            }
            self.chars -= 1;
        }
        self.bytes
    }
}

enum Open {
    Map {
        id: NodeId,
        pending_key: Option<(Option<Box<str>>, u32, u32)>,
    },
    Seq {
        id: NodeId,
    },
}

/// Locate every node of the first document in `text`.
pub(crate) fn locate(text: &str) -> Result<Tree, LocateError> {
    if text.len() >= u32::MAX as usize {
        return Err(LocateError::Unsupported("more than 4 GiB of text"));
    }
    let b = text.as_bytes();
    let mut conv = CharToByte::new(text);
    let mut parser = Parser::new_from_str(text);
    let mut nodes: Vec<Node> = Vec::new();
    let mut stack: Vec<Open> = Vec::new();
    let mut root: Option<NodeId> = None;
    let mut aliases: HashMap<usize, Vec<NodeId>> = HashMap::new();

    while let Some(ev) = parser.next_event() {
        let (event, span): (Event, Span) = ev.map_err(LocateError::Parse)?;
        match event {
            Event::StreamStart | Event::DocumentStart(_) | Event::Nothing => {}
            Event::DocumentEnd | Event::StreamEnd => break,
            Event::Scalar(value, style, anchor, _tag) => {
                let props_start = conv.byte(span.start.index());
                let start = skip_props(b, props_start);
                let end = match style {
                    ScalarStyle::Plain => {
                        if text[start..].starts_with(value.as_ref()) {
                            start + value.len()
                        } else {
                            // A multi-line plain scalar: its value folds the line breaks.
                            conv.byte(span.end.index()).max(start)
                        }
                    }
                    ScalarStyle::SingleQuoted | ScalarStyle::DoubleQuoted => quoted_end(b, start)
                        .ok_or(
                        LocateError::Unsupported("a quoted scalar whose end cannot be found"),
                    )?,
                    ScalarStyle::Literal | ScalarStyle::Folded => {
                        conv.byte(span.end.index()).max(start)
                    }
                };
                let is_key = matches!(
                    stack.last(),
                    Some(Open::Map {
                        pending_key: None,
                        ..
                    })
                );
                if is_key {
                    if anchor != 0 {
                        return Err(LocateError::Unsupported("an anchored mapping key"));
                    }
                    let owned = (text[start..end] != *value).then(|| value.into());
                    if let Some(Open::Map { pending_key, .. }) = stack.last_mut() {
                        *pending_key = Some((owned, start as u32, end as u32));
                    }
                    continue;
                }
                let id = nodes.len();
                nodes.push(Node {
                    kind: Kind::Scalar { style },
                    props_start: props_start as u32,
                    start: start as u32,
                    end: end as u32,
                    anchor: anchor as u32,
                });
                attach(&mut nodes, &mut stack, &mut root, id)?;
            }
            Event::Alias(anchor) => {
                if matches!(
                    stack.last(),
                    Some(Open::Map {
                        pending_key: None,
                        ..
                    })
                ) {
                    return Err(LocateError::Unsupported("an alias as a mapping key"));
                }
                let start = conv.byte(span.start.index());
                let mut end = start + 1;
                while end < b.len() && !is_name_end(b[end]) {
                    end += 1;
                }
                let id = nodes.len();
                nodes.push(Node {
                    kind: Kind::Alias,
                    props_start: start as u32,
                    start: start as u32,
                    end: end as u32,
                    anchor: 0,
                });
                aliases.entry(anchor).or_default().push(id);
                attach(&mut nodes, &mut stack, &mut root, id)?;
            }
            Event::MappingStart(anchor, _) | Event::SequenceStart(anchor, _) => {
                let is_map = matches!(event, Event::MappingStart(..));
                if matches!(
                    stack.last(),
                    Some(Open::Map {
                        pending_key: None,
                        ..
                    })
                ) {
                    return Err(LocateError::Unsupported("a collection as a mapping key"));
                }
                let props_start = conv.byte(span.start.index());
                let start = skip_props(b, props_start);
                let flow = b.get(start) == Some(if is_map { &b'{' } else { &b'[' });
                let id = nodes.len();
                nodes.push(Node {
                    kind: if is_map {
                        Kind::Map {
                            flow,
                            entries: Vec::new(),
                        }
                    } else {
                        Kind::Seq {
                            flow,
                            items: Vec::new(),
                        }
                    },
                    props_start: props_start as u32,
                    // A block collection starts at its first child (or its first `-`); set
                    // below when the children arrive.
                    start: start as u32,
                    end: start as u32,
                    anchor: anchor as u32,
                });
                stack.push(if is_map {
                    Open::Map {
                        id,
                        pending_key: None,
                    }
                } else {
                    Open::Seq { id }
                });
            }
            Event::MappingEnd | Event::SequenceEnd => {
                let Some(open) = stack.pop() else {
                    return Err(LocateError::Unbalanced);
                };
                let id = match open {
                    Open::Map { id, pending_key } => {
                        if pending_key.is_some() {
                            return Err(LocateError::KeyWithoutValue);
                        }
                        id
                    }
                    Open::Seq { id } => id,
                };
                let flow = match &nodes[id].kind {
                    Kind::Map { flow, .. } | Kind::Seq { flow, .. } => *flow,
                    _ => false,
                };
                if flow {
                    let close = conv.byte(span.start.index());
                    if !matches!(b.get(close), Some(b']') | Some(b'}')) {
                        return Err(LocateError::Unsupported(
                            "a flow collection whose end cannot be found",
                        ));
                    }
                    nodes[id].end = close as u32 + 1;
                } else {
                    let last_end = match &nodes[id].kind {
                        Kind::Map { entries, .. } => entries.last().map(|e| nodes[e.value()].end),
                        Kind::Seq { items, .. } => items.last().map(|&i| nodes[i].end),
                        _ => None,
                    };
                    nodes[id].end = last_end.unwrap_or(nodes[id].start);
                }
                attach(&mut nodes, &mut stack, &mut root, id)?;
            }
        }
    }
    let root = root.ok_or(LocateError::Unsupported("no document"))?;
    Ok(Tree {
        nodes,
        root,
        aliases,
    })
}

/// Put a finished node into its parent (or make it the root).
fn attach(
    nodes: &mut [Node],
    stack: &mut [Open],
    root: &mut Option<NodeId>,
    id: NodeId,
) -> Result<(), LocateError> {
    let child_start = nodes[id].props_start;
    match stack.last_mut() {
        None => {
            *root = Some(id);
        }
        Some(Open::Map {
            id: map,
            pending_key,
        }) => {
            let Some((key_owned, key_start, key_end)) = pending_key.take() else {
                return Err(LocateError::Unsupported("a complex mapping key"));
            };
            let Node { kind, start, .. } = &mut nodes[*map];
            if let Kind::Map { flow, entries } = kind {
                if !*flow && entries.is_empty() {
                    *start = key_start;
                }
                entries.push(Entry {
                    key_start,
                    key_end,
                    value: id as u32,
                    key_owned,
                });
            }
        }
        Some(Open::Seq { id: seq }) => {
            let seq = *seq;
            if let Kind::Seq { flow, items } = &mut nodes[seq].kind {
                let first = items.is_empty() && !*flow;
                items.push(id);
                if first {
                    // The parser places a block sequence at its first `-`; keep that when it
                    // is one, else start at the child.
                    let s = nodes[seq].start;
                    if s > child_start {
                        nodes[seq].start = child_start;
                    }
                }
            }
        }
    }
    Ok(())
}

fn is_name_end(c: u8) -> bool {
    matches!(
        c,
        b' ' | b'\t' | b'\n' | b'\r' | b',' | b'[' | b']' | b'{' | b'}'
    )
}

/// Skip the anchor and tag properties (and the white space and line breaks after them).
fn skip_props(b: &[u8], mut i: usize) -> usize {
    loop {
        match b.get(i) {
            Some(b'&') | Some(b'!') => {
                i += 1;
                while i < b.len() && !is_name_end(b[i]) {
                    i += 1;
                }
                // A verbatim tag `!<...>` may contain anything but white space: covered above.
                while i < b.len() && matches!(b[i], b' ' | b'\t' | b'\n' | b'\r') {
                    i += 1;
                }
                // A comment between the properties and the node.
                if b.get(i) == Some(&b'#') {
                    while i < b.len() && b[i] != b'\n' {
                        i += 1;
                    }
                    continue;
                }
            }
            _ => return i,
        }
    }
}

/// One past the closing quote of the quoted scalar starting at `start`.
fn quoted_end(b: &[u8], start: usize) -> Option<usize> {
    let q = *b.get(start)?;
    if q != b'"' && q != b'\'' {
        return None;
    }
    let mut i = start + 1;
    while i < b.len() {
        let c = b[i];
        if q == b'"' && c == b'\\' {
            i += 2;
            continue;
        }
        if c == q {
            if q == b'\'' && b.get(i + 1) == Some(&b'\'') {
                i += 2;
                continue;
            }
            return Some(i + 1);
        }
        i += 1;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slice<'a>(text: &'a str, t: &Tree, id: NodeId) -> &'a str {
        &text[t.nodes[id].start()..t.nodes[id].end()]
    }

    fn get(text: &str, t: &Tree, map: NodeId, key: &str) -> NodeId {
        match &t.nodes[map].kind {
            Kind::Map { entries, .. } => {
                entries.iter().find(|e| e.key(text) == key).unwrap().value()
            }
            k => panic!("not a map: {k:?}"),
        }
    }

    fn item(t: &Tree, seq: NodeId, i: usize) -> NodeId {
        match &t.nodes[seq].kind {
            Kind::Seq { items, .. } => items[i],
            k => panic!("not a seq: {k:?}"),
        }
    }

    #[test]
    fn spans_are_exact() {
        let text = "# c\nname: \"quoted \\\" x\"   # trail\nunits: 'it''s'\nstations:\n  - { x: 0.0, m: 1.0 }   # c2\n  - x: 1.0\n    m: 2e3\n  - &a { x: 1, m: 2 }\n  - *a\nfuselage:\n  mass: &m 86.0   # half\nk: café\nanalysis: {case: symmetric}\npoint_masses: []\nlit: |\n  text\nend: 1\n";
        let t = locate(text).unwrap();
        let r = t.root;
        assert_eq!(
            slice(text, &t, get(text, &t, r, "name")),
            "\"quoted \\\" x\""
        );
        assert_eq!(slice(text, &t, get(text, &t, r, "units")), "'it''s'");
        let st = get(text, &t, r, "stations");
        assert_eq!(slice(text, &t, item(&t, st, 0)), "{ x: 0.0, m: 1.0 }");
        let s1 = item(&t, st, 1);
        assert_eq!(slice(text, &t, s1), "x: 1.0\n    m: 2e3");
        assert_eq!(slice(text, &t, get(text, &t, s1, "m")), "2e3");
        let s2 = item(&t, st, 2);
        assert_eq!(slice(text, &t, s2), "{ x: 1, m: 2 }");
        assert_eq!(&text[t.nodes[s2].props_start()..t.nodes[s2].start()], "&a ");
        assert_eq!(slice(text, &t, item(&t, st, 3)), "*a");
        assert_eq!(t.aliases[&t.nodes[s2].anchor()], vec![item(&t, st, 3)]);
        assert!(slice(text, &t, st).starts_with("- { x: 0.0"));
        assert!(slice(text, &t, st).ends_with("*a"));
        let f = get(text, &t, r, "fuselage");
        assert_eq!(slice(text, &t, get(text, &t, f, "mass")), "86.0");
        assert_eq!(slice(text, &t, get(text, &t, r, "k")), "café");
        assert_eq!(
            slice(text, &t, get(text, &t, r, "analysis")),
            "{case: symmetric}"
        );
        assert_eq!(slice(text, &t, get(text, &t, r, "point_masses")), "[]");
        assert_eq!(slice(text, &t, get(text, &t, r, "end")), "1");
    }

    #[test]
    fn non_ascii_offsets() {
        let text = "name: \"ünï\"\nunits: é\nx: [ä, 1.5]\n";
        let t = locate(text).unwrap();
        assert_eq!(slice(text, &t, get(text, &t, t.root, "units")), "é");
        let x = get(text, &t, t.root, "x");
        assert_eq!(slice(text, &t, x), "[ä, 1.5]");
        assert_eq!(slice(text, &t, item(&t, x, 1)), "1.5");
    }

    #[test]
    fn crlf() {
        let text = "a: 1\r\nb:\r\n  c: \"x\"\r\n  d: 2\r\n";
        let t = locate(text).unwrap();
        let b = get(text, &t, t.root, "b");
        assert_eq!(slice(text, &t, get(text, &t, b, "c")), "\"x\"");
        assert_eq!(slice(text, &t, get(text, &t, b, "d")), "2");
    }
}
