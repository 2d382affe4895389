//! Edits to a located YAML text, as byte patches: a scalar replaced, an entry added to a map
//! or removed from it, whole lines inserted. Every byte that no edit touches stays as it was.
//! Nothing here knows the schema: callers name the keys and give the values, and say by which
//! path an edit is reported.

use std::collections::HashSet;
use std::fmt;

use saphyr_parser::ScalarStyle;
use thiserror::Error;

use super::locate::{Entry, Kind, NodeId, Tree};
use super::scalar::{Value, style_of};

/// A layout the editor does not handle, and where.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum Unsupported {
    /// At the value named by `path`.
    #[error("{path}: {obstacle}")]
    At { path: String, obstacle: Obstacle },
    /// Two edits would change the same bytes.
    #[error("two edits overlap at byte {at}")]
    Overlap { at: usize },
}

/// What in a text's layout keeps an edit from being made in place.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum Obstacle {
    #[error("the text and the model disagree on the number of items")]
    ItemCountDiffers,
    #[error("the text and the model disagree")]
    TextAndModelDisagree,
    #[error("missing")]
    Missing,
    #[error("not a mapping")]
    NotAMapping,
    #[error("a deleted item that aliases repeat")]
    AliasedDeletedItem,
    #[error("inserting into a flow list")]
    InsertIntoFlowList,
    #[error("inserting into an empty list")]
    InsertIntoEmptyList,
    #[error("the item is an alias")]
    ItemIsAlias,
    #[error("an empty document")]
    EmptyDocument,
    #[error("the document is one flow mapping")]
    FlowDocument,
    #[error("the value is an alias")]
    ValueIsAlias,
    #[error("a block list whose shape changes")]
    BlockListChangesShape,
    #[error("a collection where a value was expected")]
    CollectionForValue,
    #[error("a flow list")]
    FlowList,
    #[error("an anchored list that aliases repeat")]
    AliasedList,
    #[error("an anchored mapping that aliases repeat")]
    AliasedMapping,
    #[error("an anchored value whose shape changes")]
    AnchoredValueChangesShape,
    #[error("an empty block mapping")]
    EmptyBlockMapping,
    #[error("an empty list that gains items")]
    EmptyListGainsItems,
    #[error("an empty neighbouring item")]
    EmptyNeighbour,
    #[error("an item that does not start its own line with `-`")]
    ItemWithoutDash,
    #[error("an item that shares its last line")]
    ItemSharesLastLine,
    #[error("no colon after the key")]
    NoColon,
    #[error("not a list")]
    NotAList,
    #[error("not an empty flow list")]
    NotAnEmptyFlowList,
    #[error("not found")]
    NotFound,
    #[error("overlapping edits in the copied item")]
    OverlapInCopy,
    #[error("the key does not start its line")]
    KeyNotAtLineStart,
    #[error("the key shares its line with a list item's `-`")]
    KeySharesDashLine,
    #[error("the list starts on its key's line")]
    ListOnKeyLine,
    #[error("the neighbouring item has a key the new one lacks")]
    NeighbourHasExtraKey,
    #[error("the neighbouring item holds a block scalar")]
    NeighbourHoldsBlockScalar,
    #[error("the neighbouring item holds a collection")]
    NeighbourHoldsCollection,
    #[error("the neighbouring item is not a mapping")]
    NeighbourNotAMapping,
    #[error("the value is a block scalar")]
    BlockScalar,
}

/// One change, by path: `stations[3].EI`, `fuselage`, `point_masses[0]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Edit {
    /// Where, as the schema writes it.
    pub path: String,
    /// What was done there.
    pub kind: EditKind,
}

/// What an edit did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EditKind {
    /// A value replaced in place.
    Set,
    /// A key that did not exist (a value, or a whole block).
    Added,
    /// A key removed (an analysis default cleared).
    Removed,
    /// A list item inserted.
    Inserted,
    /// A list item deleted.
    Deleted,
}

impl fmt::Display for Edit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match self.kind {
            EditKind::Set => "set",
            EditKind::Added => "added",
            EditKind::Removed => "removed",
            EditKind::Inserted => "inserted",
            EditKind::Deleted => "deleted",
        };
        write!(f, "{} {what}", self.path)
    }
}
/// The tree of a text patched only by replacing whole scalars: the old tree with every
/// position moved by the patches before it, and the replaced scalars restyled. `patches` are
/// sorted and do not overlap; no position lies strictly inside one (a replaced scalar has no
/// children, and its anchor or tag lies before it).
fn derive_tree(tree: &Tree, patches: &[Patch], restyled: &[(NodeId, ScalarStyle)]) -> Tree {
    let mut cum = Vec::with_capacity(patches.len() + 1);
    let mut delta = 0isize;
    cum.push(0isize);
    for p in patches {
        delta += p.text.len() as isize - (p.end - p.start) as isize;
        cum.push(delta);
    }
    let shift = |pos: usize| -> usize {
        let k = patches.partition_point(|p| p.end <= pos);
        (pos as isize + cum[k]) as usize
    };
    let mut t = tree.clone();
    t.shift(shift);
    for &(node, style) in restyled {
        t.nodes[node].kind = Kind::Scalar { style };
    }
    t
}

/// An edit's outcome: done, or not possible in this layout.
pub(crate) type Plan<T> = Result<T, Unsupported>;

/// Refuse an edit at `path`.
pub(crate) fn unsupported<T>(path: &str, obstacle: Obstacle) -> Plan<T> {
    Err(Unsupported::At {
        path: path.to_string(),
        obstacle,
    })
}

#[derive(Debug)]
struct Patch {
    start: usize,
    end: usize,
    text: String,
    order: usize,
}
/// Where an inserted list item goes, relative to the original items.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Place {
    After(usize),
    Before(usize),
}
/// A list item's fields, for copying a neighbour: key, value (`None`: absent), and whether
/// the key may be left out when the value is its default.
pub(crate) type ItemFields<'v> = Vec<(&'static str, Option<Value<'v>>, bool)>;

/// A map's fields to bring from their old values to their new ones: key, old, new (`None`:
/// absent).
pub(crate) type FieldChanges<'v> = [(&'static str, Option<Value<'v>>, Option<Value<'v>>)];

/// The edits planned on one located text.
pub(crate) struct Editor<'a> {
    pub text: &'a str,
    pub(super) b: &'a [u8],
    pub tree: &'a Tree,
    /// The text's line break (`\r\n` where it has one).
    pub nl: &'static str,
    patches: Vec<Patch>,
    /// What changed, by path.
    pub edits: Vec<Edit>,
    /// Nodes whose text was replaced.
    pub(super) patched: HashSet<NodeId>,
    /// Anchored scalars whose value changed or that were deleted: the aliases that still mean
    /// the old value are written out as it.
    pub(super) changed_anchors: Vec<NodeId>,
    /// Byte ranges removed.
    pub(super) removed: Vec<(usize, usize)>,
    /// Every patch so far replaces a whole scalar with another (no anchor involved), so the
    /// result's tree is this one with positions shifted: [`Editor::apply`] derives it
    /// instead of locating the new text again.
    pub(super) scalars_only: bool,
    /// The scalars replaced, with their new style.
    pub(super) restyled: Vec<(NodeId, ScalarStyle)>,
}

impl<'a> Editor<'a> {
    /// No edits yet to `text`, located as `tree`.
    pub fn new(text: &'a str, tree: &'a Tree) -> Editor<'a> {
        Editor {
            text,
            b: text.as_bytes(),
            tree,
            nl: if text.contains("\r\n") { "\r\n" } else { "\n" },
            patches: Vec::new(),
            edits: Vec::new(),
            patched: HashSet::new(),
            changed_anchors: Vec::new(),
            removed: Vec::new(),
            scalars_only: true,
            restyled: Vec::new(),
        }
    }

    /// Whether every edit so far replaced whole scalars only (the patched text's tree is then
    /// derived from this one by [`Editor::apply`]).
    #[cfg(test)]
    pub(crate) fn scalars_only(&self) -> bool {
        self.scalars_only
    }

    // ---- text geometry ----

    pub(crate) fn line_start(&self, pos: usize) -> usize {
        self.text[..pos].rfind('\n').map_or(0, |i| i + 1)
    }

    /// The end of `pos`'s line, before its line break.
    pub(crate) fn line_end(&self, pos: usize) -> usize {
        match self.text[pos..].find('\n') {
            Some(i) => {
                let e = pos + i;
                if e > 0 && self.b[e - 1] == b'\r' {
                    e - 1
                } else {
                    e
                }
            }
            None => self.text.len(),
        }
    }

    /// The start of the line after `pos`'s (or the end of the text).
    pub(crate) fn after_line(&self, pos: usize) -> usize {
        match self.text[pos..].find('\n') {
            Some(i) => pos + i + 1,
            None => self.text.len(),
        }
    }

    pub(crate) fn col(&self, pos: usize) -> usize {
        pos - self.line_start(pos)
    }

    pub(crate) fn only_spaces_before(&self, pos: usize) -> bool {
        self.b[self.line_start(pos)..pos].iter().all(|&c| c == b' ')
    }

    // ---- the tree ----

    pub(crate) fn entries(&self, map: NodeId) -> Option<&'a [Entry]> {
        match &self.tree.nodes[map].kind {
            Kind::Map { entries, .. } => Some(entries),
            _ => None,
        }
    }

    pub(crate) fn entry(&self, map: NodeId, key: &str) -> Option<(usize, &'a Entry)> {
        self.entries(map)?
            .iter()
            .enumerate()
            .find(|(_, e)| e.key(self.text) == key)
    }

    pub(crate) fn is_flow(&self, node: NodeId) -> bool {
        matches!(
            self.tree.nodes[node].kind,
            Kind::Map { flow: true, .. } | Kind::Seq { flow: true, .. }
        )
    }

    pub(crate) fn is_aliased(&self, node: NodeId) -> bool {
        let a = self.tree.nodes[node].anchor();
        a != 0 && self.tree.aliases.get(&a).is_some_and(|v| !v.is_empty())
    }

    pub(crate) fn items(&self, seq: NodeId) -> Option<&'a [NodeId]> {
        match &self.tree.nodes[seq].kind {
            Kind::Seq { items, .. } => Some(items),
            _ => None,
        }
    }

    // ---- patches ----

    pub(crate) fn replace(&mut self, start: usize, end: usize, text: String) {
        self.scalars_only = false;
        self.push_patch(start, end, text);
    }

    pub(crate) fn push_patch(&mut self, start: usize, end: usize, text: String) {
        let order = self.patches.len();
        self.patches.push(Patch {
            start,
            end,
            text,
            order,
        });
    }

    pub(crate) fn remove(&mut self, start: usize, end: usize) {
        self.removed.push((start, end));
        self.replace(start, end, String::new());
    }

    pub(crate) fn edit(&mut self, path: impl Into<String>, kind: EditKind) {
        self.edits.push(Edit {
            path: path.into(),
            kind,
        });
    }

    /// Insert whole lines (`lines` ends with a line break) at the start of a line, or at the
    /// end of the text.
    pub(crate) fn insert_lines(&mut self, at: usize, lines: String) {
        if at == self.text.len() && !self.text.is_empty() && !self.text.ends_with('\n') {
            let body = lines.strip_suffix(self.nl).unwrap_or(&lines).to_string();
            self.replace(at, at, format!("{}{body}", self.nl));
        } else {
            self.replace(at, at, lines);
        }
    }

    /// The patched text, and its tree when it can be derived from this one.
    pub(crate) fn apply(mut self) -> Plan<(String, Option<Tree>)> {
        // Aliases that still mean an old value get it written out.
        for node in std::mem::take(&mut self.changed_anchors) {
            let n = &self.tree.nodes[node];
            let literal = self.text[n.start()..n.end()].to_string();
            let aliases = self
                .tree
                .aliases
                .get(&n.anchor())
                .cloned()
                .unwrap_or_default();
            for alias in aliases {
                let a = &self.tree.nodes[alias];
                let inside_removed = self
                    .removed
                    .iter()
                    .any(|&(s, e)| s <= a.start() && a.end() <= e);
                if !self.patched.contains(&alias) && !inside_removed {
                    self.patched.insert(alias);
                    self.replace(a.start(), a.end(), literal.clone());
                }
            }
        }
        let mut patches = self.patches;
        patches.sort_by_key(|p| (p.start, p.end, p.order));
        for w in patches.windows(2) {
            if w[0].end > w[1].start {
                return Err(Unsupported::Overlap { at: w[1].start });
            }
        }
        let added: usize = patches.iter().map(|p| p.text.len()).sum();
        let mut out = String::with_capacity(self.text.len() + added);
        let mut at = 0;
        for p in &patches {
            out.push_str(&self.text[at..p.start]);
            out.push_str(&p.text);
            at = p.end;
        }
        out.push_str(&self.text[at..]);
        let tree = self
            .scalars_only
            .then(|| derive_tree(self.tree, &patches, &self.restyled));
        Ok((out, tree))
    }

    // ---- values ----

    /// Replace a scalar (or alias) with a new value.
    pub(crate) fn set_value(&mut self, node: NodeId, value: &Value, path: &str) -> Plan<()> {
        let n = &self.tree.nodes[node];
        match n.kind {
            Kind::Scalar { style } => {
                if matches!(style, ScalarStyle::Literal | ScalarStyle::Folded) {
                    return unsupported(path, Obstacle::BlockScalar);
                }
                let text = value.render(Some(style));
                let (start, end) = (n.start(), n.end());
                if start == end && self.b.get(start) == Some(&b':') {
                    // An empty value (`case:`): the parser places it at the colon.
                    self.patched.insert(node);
                    self.replace(start + 1, start + 1, format!(" {text}"));
                    self.edit(path, EditKind::Set);
                    return Ok(());
                }
                if n.anchor() != 0 {
                    self.changed_anchors.push(node);
                    self.scalars_only = false;
                }
                self.patched.insert(node);
                self.restyled.push((node, style_of(&text)));
                self.push_patch(start, end, text);
            }
            Kind::Alias => {
                self.patched.insert(node);
                self.replace(n.start(), n.end(), value.render(None));
            }
            _ => return unsupported(path, Obstacle::CollectionForValue),
        }
        self.edit(path, EditKind::Set);
        Ok(())
    }

    /// [`Self::set_value`] for any value: a list of numbers of the same length is set item by
    /// item; a value whose shape changes (one number to a list, a list of another length)
    /// replaces the old one's text where that is one scalar or one flow sequence.
    pub(crate) fn set_any(
        &mut self,
        node: NodeId,
        old: Option<&Value>,
        new: &Value,
        path: &str,
    ) -> Plan<()> {
        let seq_items = self.items(node).map(<[NodeId]>::to_vec);
        match (new, old, seq_items) {
            (Value::List(nv), Some(Value::List(ov)), Some(items))
                if items.len() == nv.len() && ov.len() == nv.len() && !self.is_aliased(node) =>
            {
                for (i, (&o, &n)) in ov.iter().zip(nv.iter()).enumerate() {
                    if o != n {
                        self.set_value(items[i], &Value::Num(n), &format!("{path}[{i}]"))?;
                    }
                }
                Ok(())
            }
            (Value::List(_), _, _) | (_, _, Some(_)) => {
                let scalar = matches!(self.tree.nodes[node].kind, Kind::Scalar { .. });
                if !(scalar || self.is_flow(node)) || self.is_aliased(node) {
                    return unsupported(path, Obstacle::BlockListChangesShape);
                }
                let (start, end) = (self.tree.nodes[node].start(), self.tree.nodes[node].end());
                if self.tree.nodes[node].anchor() != 0 {
                    return unsupported(path, Obstacle::AnchoredValueChangesShape);
                }
                self.patched.insert(node);
                self.replace(start, end, new.render(None));
                self.edit(path, EditKind::Set);
                Ok(())
            }
            _ => self.set_value(node, new, path),
        }
    }

    /// Where a new entry goes in a map, and the text that introduces it.
    pub(crate) fn add_entry(
        &mut self,
        map: NodeId,
        key: &str,
        value: &str,
        path: &str,
    ) -> Plan<()> {
        let entries = self.entries(map).unwrap_or(&[]);
        let n = &self.tree.nodes[map];
        if self.is_flow(map) {
            match entries.last() {
                Some(last) => {
                    let at = self.tree.nodes[last.value()].end();
                    self.replace(at, at, format!(", {key}: {value}"));
                }
                None => {
                    // `{}` or `{ }`: after the brace.
                    self.replace(n.start() + 1, n.start() + 1, format!(" {key}: {value} "));
                }
            }
        } else {
            let Some(first) = entries.first() else {
                return unsupported(path, Obstacle::EmptyBlockMapping);
            };
            let last = entries.last().unwrap_or(first);
            let indent = " ".repeat(self.col(first.key_start()));
            let at = self.after_line(self.tree.nodes[last.value()].end());
            let nl = self.nl;
            self.insert_lines(at, format!("{indent}{key}: {value}{nl}"));
        }
        self.edit(path, EditKind::Added);
        Ok(())
    }

    pub(crate) fn remove_entry(&mut self, map: NodeId, index: usize, path: &str) -> Plan<()> {
        let entries = self.entries(map).unwrap_or(&[]);
        let e = &entries[index];
        let end = self.tree.nodes[e.value()].end();
        if self.is_flow(map) {
            if index + 1 < entries.len() {
                self.remove(e.key_start(), entries[index + 1].key_start());
            } else if index > 0 {
                let prev_end = self.tree.nodes[entries[index - 1].value()].end();
                self.remove(prev_end, end);
            } else {
                self.remove(e.key_start(), end);
            }
        } else {
            if !self.only_spaces_before(e.key_start()) {
                return unsupported(path, Obstacle::KeySharesDashLine);
            }
            self.remove(self.line_start(e.key_start()), self.after_line(end));
        }
        self.edit(path, EditKind::Removed);
        Ok(())
    }

    /// Set, add or keep each field of a struct-like map.
    pub(crate) fn map_fields(
        &mut self,
        map: NodeId,
        path: &str,
        fields: &FieldChanges,
    ) -> Plan<()> {
        if self.entries(map).is_none() {
            return unsupported(path, Obstacle::NotAMapping);
        }
        if self.is_aliased(map) {
            return unsupported(path, Obstacle::AliasedMapping);
        }
        for (key, old, new) in fields {
            if old == new {
                continue;
            }
            let p = format!("{path}.{key}");
            match (self.entry(map, key), new) {
                (Some((_, e)), Some(v)) => self.set_any(e.value(), old.as_ref(), v, &p)?,
                (None, Some(v)) => self.add_entry(map, key, &v.render(None), &p)?,
                (Some((i, _)), None) => self.remove_entry(map, i, &p)?,
                (None, None) => {}
            }
        }
        Ok(())
    }
}
