//! Saving that keeps the user's file: only the values that changed are rewritten, in place.
//!
//! Given the text a model was loaded from, the model as loaded and the model as edited,
//! [`save_text`] computes the edits (values changed by path, `stations[3].EI`,
//! `fuselage.mass`, `analysis.bending_modes`; stations and point masses inserted or deleted;
//! keys and blocks that did not exist before) and applies them as text patches. Every comment,
//! blank line, key order, quoting style and untouched number's spelling stays byte for byte:
//!
//! - a changed value replaces exactly the bytes of the old scalar (an anchor or tag before it
//!   stays), in the shortest form that reads back exactly ([`num`]); a string keeps its quoting
//!   style where the new value allows it;
//! - an inserted station or point mass is a copy of its neighbour's line(s) (one-line flow
//!   map or block layout alike) with the values substituted and its comments and anchors left
//!   out; a deleted one removes its own line(s) and nothing else;
//! - a key that did not exist goes after the key that precedes it in the schema's order, in
//!   the layout [`Model::to_yaml`] uses (a block for `analysis:` and `fuselage:`, one flow map
//!   per point mass), indented like the rest of the file; line endings follow the file (CRLF
//!   stays CRLF);
//! - an anchored value that changes keeps its anchor; the aliases that still mean the old value
//!   are written out as it.
//!
//! The result is then parsed again (the same pre-scan and serde_yaml as a load) and must
//! deserialize to exactly the edited model. When it does not, or when the layout is one the
//! patcher does not handle (a flow sequence of stations that gains a row, a value inside a
//! block scalar, an edit through an alias of a collection, a document that the event parser
//! refuses), the whole model is written by [`Model::to_yaml`] instead and the result says so
//! ([`Layout::Rewritten`]), so the user can be told that the layout was rewritten. A text
//! that does not read back to the edited model is never returned.
//!
//! # The lossless layer: saphyr-parser's event spans
//!
//! The edits are located with the spans of [saphyr-parser](https://crates.io/crates/saphyr-parser)
//! (0.3), the event parser of the maintained saphyr project (the successor of yaml-rust2):
//! pure Rust, YAML 1.2, two small dependencies (`arraydeque`, `thiserror`). The tree built
//! from its events (module `locate`) takes each node's start from the parser and finds its
//! end itself, because the parser's ends are not exact everywhere.
//!
//! Rejected: `yaml-edit` (0.3.6, maintained, a concrete syntax tree on `rowan` 0.16, which
//! brings `countme`, `hashbrown`, `rustc-hash` and `text-size`; `base64` by default). It is
//! lossless on every shipped model, one-line flow maps included, and replaces one scalar inside
//! a flow map in place; but it is too slow for the models this tool must handle: on a
//! 100,000-station file (9.4 MB) parsing took 0.94–1.06 s and one `set` plus printing the
//! document 0.46–0.55 s, before serde_yaml's parse for the read-back check; and handed an
//! `f64` it writes `25000000000.0` for `2.5e10`. Also rejected: `yaml-rust2` (0.13), whose events
//! carry only a start marker, not a span.
//!
//! saphyr-parser's pass over the same file takes about 0.3 s, as long as serde_yaml's, so a
//! save would cost both in turn. The located tree is therefore kept with the text
//! ([`OriginalText`]): computed while serde_yaml parses the file ([`super::load_for_edit`]),

use std::fmt;

use super::error::{ReadBackError, SaveTextError};
use super::load::deserialize_model;
use super::registry::block::{AERO, ANALYSIS, FUSELAGE, POINT_MASSES, STATIONS, SUSPENSION};
use super::registry::{self, CONDITIONS, FieldSpec, TOP_KEYS};
use super::schema::{Aero, AnalysisDefaults, Condition, Fuselage, Model, PointMass, Suspension};
use super::yaml::align::{Op, PlaceKey, align};
use super::yaml::edit::{Editor, FieldChanges, ItemFields, Place, Plan, unsupported};
use super::yaml::locate::{Kind, NodeId, Tree};
use super::yaml::write::{block_entries, block_items, flow_map};
use super::yaml::{Edit, EditKind, LocateError, Obstacle, OriginalText, Unsupported, Value};

/// The text to save for an edited model.
#[derive(Debug, Clone, PartialEq)]
pub struct SaveText {
    /// The text to write; after the save, the original of the next one (already located
    /// for it).
    pub text: OriginalText,
    /// Whether the original's layout was kept.
    pub layout: Layout,
    /// What changed, by path (empty when the layout was rewritten).
    pub edits: Vec<Edit>,
}

/// Whether the user's layout was kept.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Layout {
    /// Only the changed values were rewritten; everything else is byte for byte the original.
    Preserved,
    /// The whole model was written by [`Model::to_yaml`]: comments and layout are lost.
    Rewritten(RewriteReason),
}

/// Why the layout could not be kept.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RewriteReason {
    /// There was no original text (a new model, the embedded example, standard input).
    NoOriginal,
    /// The original text could not be located (the event parser refused it).
    Unlocatable(LocateError),
    /// An edit falls in a layout the patcher does not handle.
    Unsupported(Unsupported),
    /// The patched text did not read back to the edited model.
    ReadBackDiffers,
}

impl fmt::Display for RewriteReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RewriteReason::NoOriginal => f.write_str("there was no original file text"),
            RewriteReason::Unlocatable(e) => write!(f, "the file could not be located: {e}"),
            RewriteReason::Unsupported(u) => write!(f, "{u}"),
            RewriteReason::ReadBackDiffers => {
                f.write_str("patching the file in place did not read back to the edited model")
            }
        }
    }
}

/// The text to save `new`, which was `old` when it was read from `original`.
///
/// With an original, only the changed values are patched into it ([`Layout::Preserved`]);
/// without one, or when patching is not possible, the whole model is written by
/// [`Model::to_yaml`] ([`Layout::Rewritten`]). Either way the text is checked to read back to
/// exactly `new`.
pub fn save_text(
    original: Option<&OriginalText>,
    old: &Model,
    new: &Model,
) -> Result<SaveText, SaveTextError> {
    let reason = match original {
        None => RewriteReason::NoOriginal,
        Some(original) => match patch(original, old, new) {
            Ok((text, edits, tree)) => {
                let text = match tree {
                    Some(tree) => OriginalText::located(text, tree),
                    None => OriginalText::new(text),
                };
                if text.alongside(|| reads_back(&text, new)).is_ok() {
                    return Ok(SaveText {
                        text,
                        layout: Layout::Preserved,
                        edits,
                    });
                }
                RewriteReason::ReadBackDiffers
            }
            Err(reason) => reason,
        },
    };
    let text = OriginalText::new(new.to_yaml());
    text.alongside(|| reads_back(&text, new))
        .map_err(SaveTextError)?;
    Ok(SaveText {
        text,
        layout: Layout::Rewritten(reason),
        edits: Vec::new(),
    })
}

/// Whether `text` reads back to exactly `model`.
fn reads_back(text: &str, model: &Model) -> Result<(), ReadBackError> {
    match deserialize_model(text, "saved text") {
        Ok(back) if back == *model => Ok(()),
        Ok(_) => Err(ReadBackError::Differs),
        Err(e) => Err(ReadBackError::Load(e)),
    }
}

/// Patch `original` (which holds `old`) to hold `new`, without the read-back check.
pub(crate) fn patch(
    original: &OriginalText,
    old: &Model,
    new: &Model,
) -> Result<(String, Vec<Edit>, Option<Tree>), RewriteReason> {
    let tree = original
        .tree()
        .as_ref()
        .map_err(|e| RewriteReason::Unlocatable(e.clone()))?;
    let mut p = Planner {
        ed: Editor::new(original, tree),
    };
    p.model(old, new).map_err(RewriteReason::Unsupported)?;
    let edits = std::mem::take(&mut p.ed.edits);
    let (text, tree) = p.ed.apply().map_err(RewriteReason::Unsupported)?;
    Ok((text, edits, tree))
}

/// A list item's fields as the editor copies them into a neighbour's layout.
fn item_fields<'v, T>(specs: &'static [FieldSpec<T>], t: &'v T) -> ItemFields<'v> {
    specs
        .iter()
        .map(|s| (s.key, (s.get)(t), s.optional()))
        .collect()
}

/// A block's fields from their old values to their new ones.
fn field_changes<'v, T>(
    specs: &'static [FieldSpec<T>],
    old: &'v T,
    new: &'v T,
) -> Vec<(&'static str, Option<Value<'v>>, Option<Value<'v>>)> {
    specs
        .iter()
        .map(|s| (s.key, (s.get)(old), (s.get)(new)))
        .collect()
}

/// A new item of a list: a flow map of the values it has.
fn fresh_item<T>(specs: &'static [FieldSpec<T>], t: &T) -> String {
    flow_map(registry::values(specs, t).map(|(k, v)| (k, v.render(None))))
}

/// The conditions as one flow sequence of flow maps (for a key that did not exist).
fn fresh_conditions(conditions: &[Condition]) -> String {
    let items: Vec<String> = conditions
        .iter()
        .map(|c| fresh_item(registry::CONDITION, c))
        .collect();
    format!("[{}]", items.join(", "))
}

/// The schema's walk over a located text: which keys and items changed, and the editor's
/// operations that bring the text from the old model to the new one.
struct Planner<'a> {
    ed: Editor<'a>,
}

impl Planner<'_> {
    /// The value node of a top-level key, refusing an alias (an edit would change its anchor).
    fn top_value(&self, key: &str) -> Plan<Option<NodeId>> {
        match self.ed.entry(self.ed.tree.root, key) {
            None => Ok(None),
            Some((_, e)) => match self.ed.tree.nodes[e.value()].kind {
                Kind::Alias => unsupported(key, Obstacle::ValueIsAlias),
                _ => Ok(Some(e.value())),
            },
        }
    }

    fn root_col(&self) -> usize {
        self.ed.col(self.ed.tree.nodes[self.ed.tree.root].start())
    }

    /// The file's indentation step: how far a nested block is indented.
    fn indent_unit(&self) -> usize {
        let root = self.root_col();
        for key in [FUSELAGE, ANALYSIS, SUSPENSION] {
            if let Some((_, e)) = self.ed.entry(self.ed.tree.root, key)
                && !self.ed.is_flow(e.value())
                && let Some(first) = self.ed.entries(e.value()).and_then(|es| es.first())
            {
                let c = self.ed.col(first.key_start());
                if c > root {
                    return c - root;
                }
            }
        }
        2
    }

    /// How far the `-` of a top-level list is indented, relative to the top-level keys.
    fn dash_indent(&self) -> usize {
        let root = self.root_col();
        for key in [STATIONS, POINT_MASSES] {
            if let Some((_, e)) = self.ed.entry(self.ed.tree.root, key)
                && !self.ed.is_flow(e.value())
                && self.ed.items(e.value()).is_some_and(|i| !i.is_empty())
            {
                return self
                    .ed
                    .col(self.ed.tree.nodes[e.value()].start())
                    .saturating_sub(root);
            }
        }
        self.indent_unit()
    }

    /// The indentation of a new block's entries.
    fn block_indent(&self) -> String {
        " ".repeat(self.root_col() + self.indent_unit())
    }

    /// Add a top-level key after the key that precedes it in the schema's order. `value` is
    /// what follows the colon (` 1.5`, or a line break and an indented block).
    fn add_top(&mut self, key: &str, value: String) -> Plan<()> {
        let root = self.ed.tree.root;
        if self.ed.is_flow(root) {
            return unsupported(key, Obstacle::FlowDocument);
        }
        let entries = self.ed.entries(root).unwrap_or(&[]);
        let pos = TOP_KEYS.iter().position(|k| *k == key).unwrap_or(0);
        let before = TOP_KEYS[..pos]
            .iter()
            .rev()
            .find_map(|k| entries.iter().find(|e| e.key(self.ed.text) == *k))
            .or(entries.last());
        let Some(before) = before else {
            return unsupported(key, Obstacle::EmptyDocument);
        };
        let at = self.ed.after_line(self.ed.tree.nodes[before.value()].end());
        let indent = " ".repeat(self.root_col());
        let nl = self.ed.nl;
        self.ed
            .insert_lines(at, format!("{indent}{key}:{value}{nl}"));
        self.ed.edit(key, EditKind::Added);
        Ok(())
    }

    fn remove_top(&mut self, key: &str) -> Plan<()> {
        let root = self.ed.tree.root;
        if let Some((i, _)) = self.ed.entry(root, key) {
            self.ed.remove_entry(root, i, key)?;
        }
        Ok(())
    }

    // ---- the model ----

    fn model(&mut self, old: &Model, new: &Model) -> Plan<()> {
        let root = self.ed.tree.root;
        if self.ed.entries(root).is_none() {
            return unsupported("the document", Obstacle::NotAMapping);
        }
        for spec in registry::TOP {
            if let (Some(o), Some(n)) = ((spec.get)(old), (spec.get)(new)) {
                self.top_scalar(spec.key, o, n)?;
            }
        }
        match self.top_value(STATIONS)? {
            Some(seq) => self.list(
                seq,
                STATIONS,
                &old.stations,
                &new.stations,
                registry::STATION,
            )?,
            None => return unsupported(STATIONS, Obstacle::Missing),
        }
        self.fuselage(&old.fuselage, &new.fuselage)?;
        self.point_masses(&old.point_masses, &new.point_masses)?;
        self.suspension(&old.suspension, &new.suspension)?;
        self.analysis(&old.analysis, &new.analysis)?;
        self.aero(old.aero.as_ref(), new.aero.as_ref())
    }

    fn top_scalar(&mut self, key: &'static str, old: Value, new: Value) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        match self.top_value(key)? {
            Some(node) => self.ed.set_value(node, &new, key),
            None => self.add_top(key, format!(" {}", new.render(None))),
        }
    }

    /// A new block of `specs`'s values, as it follows its key's colon.
    fn fresh_block<T>(&self, specs: &'static [FieldSpec<T>], t: &T) -> String {
        let pairs = registry::values(specs, t).map(|(k, v)| (k, v.render(None)));
        block_entries(&self.block_indent(), self.ed.nl, pairs)
    }

    fn aero(&mut self, old: Option<&Aero>, new: Option<&Aero>) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        let existing = self.top_value(AERO)?;
        let Some(new) = new else {
            return self.remove_top(AERO);
        };
        match (existing, old) {
            (Some(map), Some(old)) => {
                let fields = field_changes(registry::AERO, old, new);
                self.ed.map_fields(map, AERO, &fields)?;
                self.conditions(map, &old.conditions, &new.conditions)
            }
            (Some(_), None) => unsupported(AERO, Obstacle::TextAndModelDisagree),
            (None, _) => {
                let mut body = self.fresh_block(registry::AERO, new);
                if !new.conditions.is_empty() {
                    let list = fresh_conditions(&new.conditions);
                    let pair = [(CONDITIONS, list)];
                    body.push_str(&block_entries(&self.block_indent(), self.ed.nl, pair));
                }
                self.add_top(AERO, body)
            }
        }
    }

    /// `aero.conditions`: patched as a list of maps, added as one flow list, removed whole.
    fn conditions(&mut self, map: NodeId, old: &[Condition], new: &[Condition]) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        let path = &format!("{AERO}.{CONDITIONS}");
        match self.ed.entry(map, CONDITIONS) {
            Some((i, _)) if new.is_empty() => self.ed.remove_entry(map, i, path),
            Some((_, e)) => {
                let seq = e.value();
                if old.is_empty() {
                    return unsupported(path, Obstacle::EmptyListGainsItems);
                }
                self.list(seq, path, old, new, registry::CONDITION)
            }
            None => {
                let list = fresh_conditions(new);
                self.ed.add_entry(map, CONDITIONS, &list, path)
            }
        }
    }

    fn fuselage(&mut self, old: &Fuselage, new: &Fuselage) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        match self.top_value(FUSELAGE)? {
            Some(map) => {
                let fields = field_changes(registry::FUSELAGE, old, new);
                self.ed.map_fields(map, FUSELAGE, &fields)
            }
            None => {
                let body = self.fresh_block(registry::FUSELAGE, new);
                self.add_top(FUSELAGE, body)
            }
        }
    }

    fn suspension(&mut self, old: &Suspension, new: &Suspension) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        match self.top_value(SUSPENSION)? {
            Some(map) => {
                let fields = field_changes(registry::SUSPENSION, old, new);
                self.ed.map_fields(map, SUSPENSION, &fields)
            }
            None => {
                let body = fresh_item(registry::SUSPENSION, new);
                self.add_top(SUSPENSION, format!(" {body}"))
            }
        }
    }

    fn analysis(&mut self, old: &AnalysisDefaults, new: &AnalysisDefaults) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        let existing = self.top_value(ANALYSIS)?;
        if new.is_empty() {
            return self.remove_top(ANALYSIS);
        }
        match existing {
            Some(map) => {
                let fields = field_changes(registry::ANALYSIS, old, new);
                self.ed.map_fields(map, ANALYSIS, &fields)
            }
            None => {
                let body = self.fresh_block(registry::ANALYSIS, new);
                self.add_top(ANALYSIS, body)
            }
        }
    }

    fn point_masses(&mut self, old: &[PointMass], new: &[PointMass]) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        let path = POINT_MASSES;
        let items: Vec<String> = new
            .iter()
            .map(|p| fresh_item(registry::POINT_MASS, p))
            .collect();
        match self.top_value(path)? {
            Some(seq) => {
                if new.is_empty() {
                    return self.ed.empty_list(seq, path, old.len());
                }
                if old.is_empty() {
                    let dash = self.dash_indent();
                    return self.ed.fill_empty_list(seq, path, dash, &items);
                }
                self.list(seq, path, old, new, registry::POINT_MASS)
            }
            None => {
                let dash = " ".repeat(self.root_col() + self.dash_indent());
                let body = block_items(&dash, self.ed.nl, items);
                for i in 0..new.len() {
                    self.ed.edit(format!("{path}[{i}]"), EditKind::Inserted);
                }
                self.add_top(path, body)
            }
        }
    }

    /// A list of maps, item by item: the items lined up, each modified one patched field by
    /// field, deleted ones removed with their lines, inserted ones copied from a neighbour.
    fn list<T: PartialEq>(
        &mut self,
        seq: NodeId,
        path: &str,
        old: &[T],
        new: &[T],
        specs: &'static [FieldSpec<T>],
    ) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        let Some(items) = self.ed.items(seq) else {
            return unsupported(path, Obstacle::NotAList);
        };
        if items.len() != old.len() {
            return unsupported(path, Obstacle::ItemCountDiffers);
        }
        if self.ed.is_aliased(seq) {
            return unsupported(path, Obstacle::AliasedList);
        }
        for op in align(old, new) {
            match op {
                Op::Modify(o, n) => {
                    let item = items[o];
                    let p = format!("{path}[{o}]");
                    if matches!(self.ed.tree.nodes[item].kind, Kind::Alias) {
                        return unsupported(&p, Obstacle::ItemIsAlias);
                    }
                    let changes: &FieldChanges = &field_changes(specs, &old[o], &new[n]);
                    self.ed.map_fields(item, &p, changes)?;
                }
                Op::Delete(o) => {
                    self.ed.delete_item(seq, o, path)?;
                }
                Op::Insert(n, place) => {
                    let p = format!("{path}[{n}]");
                    if self.ed.is_flow(seq) {
                        return unsupported(&p, Obstacle::InsertIntoFlowList);
                    }
                    let place = match place {
                        PlaceKey::After(o) => Place::After(o),
                        PlaceKey::Before(o) => Place::Before(o),
                        PlaceKey::Empty => {
                            return unsupported(&p, Obstacle::InsertIntoEmptyList);
                        }
                    };
                    let fields = item_fields(specs, &new[n]);
                    self.ed.insert_item(seq, place, &fields, &p)?;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::yaml::locate::locate;

    #[test]
    fn a_derived_tree_is_the_located_tree() {
        let texts = [
            include_str!("../../models/transport_wing.yaml").to_string(),
            include_str!("../../models/naca_tn1747_swept.yaml").replace('\n', "\r\n"),
            "name: 'it''s'\nunits: \"x\"\nsemispan: 1\nstations:\n- x: 0\n  m: 1\n  me: 0\n  Im: 1\n  EI: !!float 1\n  GJ: 1\n- {x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1}\n".to_string(),
        ];
        for text in texts {
            let old: Model = serde_yaml::from_str(&text).unwrap();
            let mut new = old.clone();
            new.name = "a much longer name: with a colon".into();
            new.units = "ü".into();
            new.semispan = 0.1 + 0.2;
            for s in &mut new.stations {
                s.ei *= 3.0;
                s.x /= 3.0;
            }
            new.fuselage.mass *= 1.5;
            let tree = locate(&text).unwrap();
            let mut p = Planner {
                ed: Editor::new(&text, &tree),
            };
            p.model(&old, &new).unwrap();
            assert!(p.ed.scalars_only());
            let (out, derived) = p.ed.apply().unwrap();
            let located = locate(&out).unwrap();
            assert_eq!(derived.unwrap(), located, "{out}");
        }
    }
}
