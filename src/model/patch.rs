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
//! derived from the old tree by shifting positions when a save only replaced values, and
//! otherwise computed for the next save while serde_yaml checks this one.

use std::collections::HashSet;
use std::fmt;

use saphyr_parser::ScalarStyle;

use super::load::deserialize_model;
use super::locate::{Entry, Kind, LocateError, NodeId, Tree};
use super::original::OriginalText;
use super::schema::{
    Aero, AnalysisDefaults, Condition, Fuselage, Model, PointMass, Station, StructuralDamping,
    Suspension,
};
use super::yaml::num;
use crate::error::SaveTextError;

/// The text to save for an edited model.
#[derive(Debug, Clone, PartialEq)]
pub struct SaveText {
    /// The text to write; after the save, the original of the next one (already located
    /// for it).
    pub text: OriginalText,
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
    Unlocatable(String),
    /// An edit falls in a layout the patcher does not handle.
    Unsupported(String),
    /// The patched text did not read back to the edited model.
    ReadBackDiffers,
}

impl fmt::Display for RewriteReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RewriteReason::NoOriginal => f.write_str("there was no original file text"),
            RewriteReason::Unlocatable(m) => write!(f, "the file could not be located: {m}"),
            RewriteReason::Unsupported(m) => write!(f, "{m}"),
            RewriteReason::ReadBackDiffers => {
                f.write_str("patching the file in place did not read back to the edited model")
            }
        }
    }
}

/// One change, by path: `stations[3].EI`, `fuselage`, `point_masses[0]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Edit {
    pub path: String,
    pub kind: EditKind,
}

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

fn reads_back(text: &str, model: &Model) -> Result<(), String> {
    match deserialize_model(text, "saved text") {
        Ok(back) if back == *model => Ok(()),
        Ok(_) => Err("it reads back to different values".into()),
        Err(e) => Err(e.to_string()),
    }
}

/// Patch `original` (which holds `old`) to hold `new`, without the read-back check.
pub(crate) fn patch(
    original: &OriginalText,
    old: &Model,
    new: &Model,
) -> Result<(String, Vec<Edit>, Option<Tree>), RewriteReason> {
    let tree = original.tree().as_ref().map_err(|e| match e {
        LocateError::Parse(m) => RewriteReason::Unlocatable(m.clone()),
        LocateError::Unsupported(m) => RewriteReason::Unlocatable(format!("it has {m}")),
    })?;
    let mut p = Planner::new(original, tree);
    p.model(old, new)
        .map_err(|u| RewriteReason::Unsupported(u.0))?;
    let edits = std::mem::take(&mut p.edits);
    let (text, tree) = p.apply().map_err(|u| RewriteReason::Unsupported(u.0))?;
    Ok((text, edits, tree))
}

/// The style a rendered scalar is written in.
fn style_of(text: &str) -> ScalarStyle {
    match text.as_bytes().first() {
        Some(b'\'') => ScalarStyle::SingleQuoted,
        Some(b'"') => ScalarStyle::DoubleQuoted,
        _ => ScalarStyle::Plain,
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

/// A layout the patcher does not handle, and where.
#[derive(Debug)]
struct Unsupported(String);

type Plan<T> = Result<T, Unsupported>;

fn unsupported<T>(path: &str, what: &str) -> Plan<T> {
    Err(Unsupported(format!("{path}: {what}")))
}

#[derive(Debug)]
struct Patch {
    start: usize,
    end: usize,
    text: String,
    order: usize,
}

/// A value to write.
#[derive(Debug, Clone, Copy)]
enum Value<'v> {
    Num(f64),
    Int(usize),
    Word(&'static str),
    Str(&'v str),
    /// A list of numbers, written as a flow sequence.
    List(&'v [f64]),
}

impl PartialEq for Value<'_> {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Value::Num(a), Value::Num(b)) => a == b,
            (Value::Int(a), Value::Int(b)) => a == b,
            (Value::Word(a), Value::Word(b)) => a == b,
            (Value::Str(a), Value::Str(b)) => a == b,
            (Value::List(a), Value::List(b)) => a == b,
            _ => false,
        }
    }
}

impl Value<'_> {
    fn render(&self, style: Option<ScalarStyle>) -> String {
        match *self {
            Value::Num(v) => num(v),
            Value::Int(n) => n.to_string(),
            Value::Word(w) => w.to_string(),
            Value::Str(s) => render_string(s, style),
            Value::List(v) => format!(
                "[{}]",
                v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ")
            ),
        }
    }
}

/// A string scalar in `style` where the value allows it, else plain where that reads back as
/// the same string, else double-quoted.
fn render_string(s: &str, style: Option<ScalarStyle>) -> String {
    let controls = s.chars().any(char::is_control);
    match style {
        Some(ScalarStyle::SingleQuoted) if !controls => format!("'{}'", s.replace('\'', "''")),
        Some(ScalarStyle::DoubleQuoted) => double_quoted(s),
        _ if plain_ok(s) => s.to_string(),
        _ => double_quoted(s),
    }
}

fn double_quoted(s: &str) -> String {
    // JSON's double-quoted string is valid YAML.
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}

/// Whether `s` can be written as a plain scalar anywhere (block or flow) and read back as the
/// same string.
fn plain_ok(s: &str) -> bool {
    let Some(first) = s.chars().next() else {
        return false;
    };
    if s.trim() != s
        || "-?:,[]{}#&*!|>'\"%@`".contains(first)
        || s.contains(": ")
        || s.contains(" #")
        || s.ends_with(':')
        || s.chars()
            .any(|c| c.is_control() || matches!(c, ',' | '[' | ']' | '{' | '}'))
    {
        return false;
    }
    matches!(serde_yaml::from_str::<serde_yaml::Value>(s), Ok(serde_yaml::Value::String(v)) if v == s)
}

/// Where an inserted list item goes, relative to the original items.
#[derive(Debug, Clone, Copy)]
enum Place {
    After(usize),
    Before(usize),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Op {
    Modify(usize, usize),
    Delete(usize),
    /// Insert new item `.0` after (`Place`) an old item.
    Insert(usize, PlaceKey),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum PlaceKey {
    After(usize),
    Before(usize),
    Empty,
}

/// The schema's top-level keys in the order [`Model::to_yaml`] writes them.
const TOP_KEYS: [&str; 10] = [
    "name",
    "units",
    "semispan",
    "sweep_deg",
    "stations",
    "fuselage",
    "point_masses",
    "suspension",
    "analysis",
    "aero",
];

/// A list item's fields: key, value, and whether the key may be absent when the value is its
/// default.
type Fields<'v> = Vec<(&'static str, Option<Value<'v>>, bool)>;

fn station_fields(s: &Station) -> Fields<'_> {
    vec![
        ("x", Some(Value::Num(s.x)), false),
        ("m", Some(Value::Num(s.m)), false),
        ("me", Some(Value::Num(s.me)), false),
        ("Im", Some(Value::Num(s.im)), false),
        ("EI", Some(Value::Num(s.ei)), false),
        ("GJ", Some(Value::Num(s.gj)), false),
        ("chord", s.chord.map(Value::Num), true),
        ("ea", s.ea.map(Value::Num), true),
    ]
}

fn point_mass_fields(p: &PointMass) -> Fields<'_> {
    vec![
        ("name", Some(Value::Str(&p.name)), true),
        ("x", Some(Value::Num(p.x)), false),
        ("mass", Some(Value::Num(p.mass)), false),
        ("me", Some(Value::Num(p.me)), true),
        ("Im", Some(Value::Num(p.im)), true),
    ]
}

fn is_default(v: &Value) -> bool {
    match v {
        Value::Num(x) => *x == 0.0,
        Value::Int(n) => *n == 0,
        Value::Str(s) => s.is_empty(),
        Value::Word(_) | Value::List(_) => false,
    }
}

fn fuselage_fields(f: &Fuselage) -> [(&'static str, f64); 4] {
    [
        ("mass", f.mass),
        ("e", f.e),
        ("pitch_inertia", f.pitch_inertia),
        ("roll_inertia", f.roll_inertia),
    ]
}

fn suspension_fields(s: &Suspension) -> [(&'static str, f64); 2] {
    [("stiffness", s.stiffness), ("e", s.e)]
}

/// The `aero` block's settings but its conditions (a list of maps, patched as a list).
fn aero_fields(a: &Aero) -> [(&'static str, Option<Value<'_>>); 7] {
    [
        ("density", Some(Value::Num(a.density))),
        ("speed_max", Some(Value::Num(a.speed_max))),
        ("speed_points", a.speed_points.map(Value::Int)),
        ("lift_slope", a.lift_slope.map(Value::Num)),
        ("modes", a.modes.map(Value::Int)),
        (
            "structural_damping",
            a.structural_damping.as_ref().map(|d| match d {
                StructuralDamping::All(g) => Value::Num(*g),
                StructuralDamping::PerMode(v) => Value::List(v),
            }),
        ),
        ("speed_of_sound", a.speed_of_sound.map(Value::Num)),
    ]
}

fn condition_fields(c: &Condition) -> Fields<'_> {
    vec![
        ("altitude", c.altitude.map(Value::Num), true),
        ("density", c.density.map(Value::Num), true),
        ("speed_of_sound", c.speed_of_sound.map(Value::Num), true),
    ]
}

/// The conditions as one flow sequence of flow maps (for a key that did not exist).
fn fresh_conditions(conditions: &[Condition]) -> String {
    let items: Vec<String> = conditions
        .iter()
        .map(|c| fresh_flow_map(&condition_fields(c)))
        .collect();
    format!("[{}]", items.join(", "))
}

fn analysis_fields(a: &AnalysisDefaults) -> [(&'static str, Option<Value<'static>>); 7] {
    [
        ("case", a.case.map(|c| Value::Word(c.as_str()))),
        ("coupling", a.coupling.map(|c| Value::Word(c.as_str()))),
        ("basis", a.basis.map(|c| Value::Word(c.as_str()))),
        ("bending_modes", a.bending_modes.map(Value::Int)),
        ("torsion_modes", a.torsion_modes.map(Value::Int)),
        ("omega_max", a.omega_max.map(Value::Num)),
        ("sweep_points", a.sweep_points.map(Value::Int)),
    ]
}

struct Planner<'a> {
    text: &'a str,
    b: &'a [u8],
    tree: &'a Tree,
    nl: &'static str,
    patches: Vec<Patch>,
    edits: Vec<Edit>,
    /// Nodes whose text was replaced.
    patched: HashSet<NodeId>,
    /// Anchored scalars whose value changed or that were deleted: the aliases that still mean
    /// the old value are written out as it.
    changed_anchors: Vec<NodeId>,
    /// Byte ranges removed.
    removed: Vec<(usize, usize)>,
    /// Every patch so far replaces a whole scalar with another (no anchor involved), so the
    /// result's tree is this one with positions shifted: [`Planner::apply`] derives it
    /// instead of locating the new text again.
    scalars_only: bool,
    /// The scalars replaced, with their new style.
    restyled: Vec<(NodeId, ScalarStyle)>,
}

impl<'a> Planner<'a> {
    fn new(text: &'a str, tree: &'a Tree) -> Planner<'a> {
        Planner {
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

    // ---- text geometry ----

    fn line_start(&self, pos: usize) -> usize {
        self.text[..pos].rfind('\n').map_or(0, |i| i + 1)
    }

    /// The end of `pos`'s line, before its line break.
    fn line_end(&self, pos: usize) -> usize {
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
    fn after_line(&self, pos: usize) -> usize {
        match self.text[pos..].find('\n') {
            Some(i) => pos + i + 1,
            None => self.text.len(),
        }
    }

    fn col(&self, pos: usize) -> usize {
        pos - self.line_start(pos)
    }

    fn only_spaces_before(&self, pos: usize) -> bool {
        self.b[self.line_start(pos)..pos].iter().all(|&c| c == b' ')
    }

    // ---- the tree ----

    fn entries(&self, map: NodeId) -> Option<&'a [Entry]> {
        match &self.tree.nodes[map].kind {
            Kind::Map { entries, .. } => Some(entries),
            _ => None,
        }
    }

    fn entry(&self, map: NodeId, key: &str) -> Option<(usize, &'a Entry)> {
        self.entries(map)?
            .iter()
            .enumerate()
            .find(|(_, e)| e.key(self.text) == key)
    }

    fn is_flow(&self, node: NodeId) -> bool {
        matches!(
            self.tree.nodes[node].kind,
            Kind::Map { flow: true, .. } | Kind::Seq { flow: true, .. }
        )
    }

    fn is_aliased(&self, node: NodeId) -> bool {
        let a = self.tree.nodes[node].anchor();
        a != 0 && self.tree.aliases.get(&a).is_some_and(|v| !v.is_empty())
    }

    fn items(&self, seq: NodeId) -> Option<&'a [NodeId]> {
        match &self.tree.nodes[seq].kind {
            Kind::Seq { items, .. } => Some(items),
            _ => None,
        }
    }

    // ---- patches ----

    fn replace(&mut self, start: usize, end: usize, text: String) {
        self.scalars_only = false;
        self.push_patch(start, end, text);
    }

    fn push_patch(&mut self, start: usize, end: usize, text: String) {
        let order = self.patches.len();
        self.patches.push(Patch {
            start,
            end,
            text,
            order,
        });
    }

    fn remove(&mut self, start: usize, end: usize) {
        self.removed.push((start, end));
        self.replace(start, end, String::new());
    }

    fn edit(&mut self, path: impl Into<String>, kind: EditKind) {
        self.edits.push(Edit {
            path: path.into(),
            kind,
        });
    }

    /// Insert whole lines (`lines` ends with a line break) at the start of a line, or at the
    /// end of the text.
    fn insert_lines(&mut self, at: usize, lines: String) {
        if at == self.text.len() && !self.text.is_empty() && !self.text.ends_with('\n') {
            let body = lines.strip_suffix(self.nl).unwrap_or(&lines).to_string();
            self.replace(at, at, format!("{}{body}", self.nl));
        } else {
            self.replace(at, at, lines);
        }
    }

    /// The patched text, and its tree when it can be derived from this one.
    fn apply(mut self) -> Plan<(String, Option<Tree>)> {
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
                return Err(Unsupported(format!(
                    "two edits overlap at byte {}",
                    w[1].start
                )));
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
    fn set_value(&mut self, node: NodeId, value: &Value, path: &str) -> Plan<()> {
        let n = &self.tree.nodes[node];
        match n.kind {
            Kind::Scalar { style } => {
                if matches!(style, ScalarStyle::Literal | ScalarStyle::Folded) {
                    return unsupported(path, "the value is a block scalar");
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
            _ => return unsupported(path, "a collection where a value was expected"),
        }
        self.edit(path, EditKind::Set);
        Ok(())
    }

    /// [`Self::set_value`] for any value: a list of numbers of the same length is set item by
    /// item; a value whose shape changes (one number to a list, a list of another length)
    /// replaces the old one's text where that is one scalar or one flow sequence.
    fn set_any(&mut self, node: NodeId, old: Option<&Value>, new: &Value, path: &str) -> Plan<()> {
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
                    return unsupported(path, "a block list whose shape changes");
                }
                let (start, end) = (self.tree.nodes[node].start(), self.tree.nodes[node].end());
                if self.tree.nodes[node].anchor() != 0 {
                    return unsupported(path, "an anchored value whose shape changes");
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
    fn add_entry(&mut self, map: NodeId, key: &str, value: &str, path: &str) -> Plan<()> {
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
                return unsupported(path, "an empty block mapping");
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

    fn remove_entry(&mut self, map: NodeId, index: usize, path: &str) -> Plan<()> {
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
                return unsupported(path, "the key shares its line with a list item's `-`");
            }
            self.remove(self.line_start(e.key_start()), self.after_line(end));
        }
        self.edit(path, EditKind::Removed);
        Ok(())
    }

    /// Set, add or keep each field of a struct-like map.
    fn map_fields(
        &mut self,
        map: NodeId,
        path: &str,
        fields: &[(&'static str, Option<Value>, Option<Value>)],
    ) -> Plan<()> {
        if self.entries(map).is_none() {
            return unsupported(path, "not a mapping");
        }
        if self.is_aliased(map) {
            return unsupported(path, "an anchored mapping that aliases repeat");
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

    /// The value node of a top-level key, refusing an alias (an edit would change its anchor).
    fn top_value(&self, key: &str) -> Plan<Option<NodeId>> {
        match self.entry(self.tree.root, key) {
            None => Ok(None),
            Some((_, e)) => match self.tree.nodes[e.value()].kind {
                Kind::Alias => unsupported(key, "the value is an alias"),
                _ => Ok(Some(e.value())),
            },
        }
    }

    fn root_col(&self) -> usize {
        self.col(self.tree.nodes[self.tree.root].start())
    }

    /// The file's indentation step: how far a nested block is indented.
    fn indent_unit(&self) -> usize {
        let root = self.root_col();
        for key in ["fuselage", "analysis", "suspension"] {
            if let Some((_, e)) = self.entry(self.tree.root, key)
                && !self.is_flow(e.value())
                && let Some(first) = self.entries(e.value()).and_then(|es| es.first())
            {
                let c = self.col(first.key_start());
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
        for key in ["stations", "point_masses"] {
            if let Some((_, e)) = self.entry(self.tree.root, key)
                && !self.is_flow(e.value())
                && self.items(e.value()).is_some_and(|i| !i.is_empty())
            {
                return self
                    .col(self.tree.nodes[e.value()].start())
                    .saturating_sub(root);
            }
        }
        self.indent_unit()
    }

    /// Add a top-level key after the key that precedes it in the schema's order. `value` is
    /// what follows the colon (` 1.5`, or a line break and an indented block).
    fn add_top(&mut self, key: &str, value: String) -> Plan<()> {
        let root = self.tree.root;
        if self.is_flow(root) {
            return unsupported(key, "the document is one flow mapping");
        }
        let entries = self.entries(root).unwrap_or(&[]);
        let pos = TOP_KEYS.iter().position(|k| *k == key).unwrap_or(0);
        let before = TOP_KEYS[..pos]
            .iter()
            .rev()
            .find_map(|k| entries.iter().find(|e| e.key(self.text) == *k))
            .or(entries.last());
        let Some(before) = before else {
            return unsupported(key, "an empty document");
        };
        let at = self.after_line(self.tree.nodes[before.value()].end());
        let indent = " ".repeat(self.root_col());
        let nl = self.nl;
        self.insert_lines(at, format!("{indent}{key}:{value}{nl}"));
        self.edit(key, EditKind::Added);
        Ok(())
    }

    fn remove_top(&mut self, key: &str) -> Plan<()> {
        let root = self.tree.root;
        if let Some((i, _)) = self.entry(root, key) {
            self.remove_entry(root, i, key)?;
        }
        Ok(())
    }

    // ---- the model ----

    fn model(&mut self, old: &Model, new: &Model) -> Plan<()> {
        let root = self.tree.root;
        if self.entries(root).is_none() {
            return unsupported("the document", "not a mapping");
        }
        self.top_scalar("name", Value::Str(&old.name), Value::Str(&new.name))?;
        self.top_scalar("units", Value::Str(&old.units), Value::Str(&new.units))?;
        self.top_scalar(
            "semispan",
            Value::Num(old.semispan),
            Value::Num(new.semispan),
        )?;
        self.top_scalar(
            "sweep_deg",
            Value::Num(old.sweep_deg),
            Value::Num(new.sweep_deg),
        )?;
        match self.top_value("stations")? {
            Some(seq) => self.list(
                seq,
                "stations",
                &old.stations,
                &new.stations,
                station_fields,
            )?,
            None => return unsupported("stations", "missing"),
        }
        self.fuselage(&old.fuselage, &new.fuselage)?;
        self.point_masses(&old.point_masses, &new.point_masses)?;
        self.suspension(&old.suspension, &new.suspension)?;
        self.analysis(&old.analysis, &new.analysis)?;
        self.aero(old.aero.as_ref(), new.aero.as_ref())
    }

    fn aero(&mut self, old: Option<&Aero>, new: Option<&Aero>) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        let existing = self.top_value("aero")?;
        let Some(new) = new else {
            return self.remove_top("aero");
        };
        match (existing, old) {
            (Some(map), Some(old)) => {
                let fields: Vec<_> = aero_fields(old)
                    .iter()
                    .zip(aero_fields(new))
                    .map(|(&(k, o), (_, n))| (k, o, n))
                    .collect();
                self.map_fields(map, "aero", &fields)?;
                self.conditions(map, &old.conditions, &new.conditions)
            }
            (Some(_), None) => unsupported("aero", "the text and the model disagree"),
            (None, _) => {
                let unit = " ".repeat(self.root_col() + self.indent_unit());
                let nl = self.nl;
                let mut body: String = aero_fields(new)
                    .iter()
                    .filter_map(|(k, v)| v.map(|v| format!("{nl}{unit}{k}: {}", v.render(None))))
                    .collect();
                if !new.conditions.is_empty() {
                    body.push_str(&format!(
                        "{nl}{unit}conditions: {}",
                        fresh_conditions(&new.conditions)
                    ));
                }
                self.add_top("aero", body)
            }
        }
    }

    /// `aero.conditions`: patched as a list of maps, added as one flow list, removed whole.
    fn conditions(&mut self, map: NodeId, old: &[Condition], new: &[Condition]) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        let path = "aero.conditions";
        match self.entry(map, "conditions") {
            Some((i, _)) if new.is_empty() => self.remove_entry(map, i, path),
            Some((_, e)) => {
                let seq = e.value();
                if old.is_empty() {
                    return unsupported(path, "an empty list that gains items");
                }
                self.list(seq, path, old, new, condition_fields)
            }
            None => self.add_entry(map, "conditions", &fresh_conditions(new), path),
        }
    }

    fn top_scalar(&mut self, key: &'static str, old: Value, new: Value) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        match self.top_value(key)? {
            Some(node) => self.set_value(node, &new, key),
            None => self.add_top(key, format!(" {}", new.render(None))),
        }
    }

    fn fuselage(&mut self, old: &Fuselage, new: &Fuselage) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        let fields: Vec<_> = fuselage_fields(old)
            .iter()
            .zip(fuselage_fields(new))
            .map(|(&(k, o), (_, n))| (k, Some(Value::Num(o)), Some(Value::Num(n))))
            .collect();
        match self.top_value("fuselage")? {
            Some(map) => self.map_fields(map, "fuselage", &fields),
            None => {
                let unit = " ".repeat(self.root_col() + self.indent_unit());
                let nl = self.nl;
                let body: String = fuselage_fields(new)
                    .iter()
                    .map(|(k, v)| format!("{nl}{unit}{k}: {}", num(*v)))
                    .collect();
                self.add_top("fuselage", body)
            }
        }
    }

    fn suspension(&mut self, old: &Suspension, new: &Suspension) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        let fields: Vec<_> = suspension_fields(old)
            .iter()
            .zip(suspension_fields(new))
            .map(|(&(k, o), (_, n))| (k, Some(Value::Num(o)), Some(Value::Num(n))))
            .collect();
        match self.top_value("suspension")? {
            Some(map) => self.map_fields(map, "suspension", &fields),
            None => {
                let body = suspension_fields(new)
                    .iter()
                    .map(|(k, v)| format!("{k}: {}", num(*v)))
                    .collect::<Vec<_>>()
                    .join(", ");
                self.add_top("suspension", format!(" {{ {body} }}"))
            }
        }
    }

    fn analysis(&mut self, old: &AnalysisDefaults, new: &AnalysisDefaults) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        let existing = self.top_value("analysis")?;
        if new.is_empty() {
            return self.remove_top("analysis");
        }
        let fields: Vec<_> = analysis_fields(old)
            .iter()
            .zip(analysis_fields(new))
            .map(|(&(k, o), (_, n))| (k, o, n))
            .collect();
        match existing {
            Some(map) => self.map_fields(map, "analysis", &fields),
            None => {
                let unit = " ".repeat(self.root_col() + self.indent_unit());
                let nl = self.nl;
                let body: String = analysis_fields(new)
                    .iter()
                    .filter_map(|(k, v)| v.map(|v| format!("{nl}{unit}{k}: {}", v.render(None))))
                    .collect();
                self.add_top("analysis", body)
            }
        }
    }

    fn point_masses(&mut self, old: &[PointMass], new: &[PointMass]) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        let existing = self.top_value("point_masses")?;
        match existing {
            Some(seq) => {
                if new.is_empty() {
                    return self.empty_list(seq, "point_masses", old.len());
                }
                if old.is_empty() {
                    return self.fill_empty_list(seq, "point_masses", new);
                }
                self.list(seq, "point_masses", old, new, point_mass_fields)
            }
            None => {
                let dash = " ".repeat(self.root_col() + self.dash_indent());
                let nl = self.nl;
                let body: String = new
                    .iter()
                    .map(|p| format!("{nl}{dash}- {}", fresh_flow_map(&point_mass_fields(p))))
                    .collect();
                for i in 0..new.len() {
                    self.edit(format!("point_masses[{i}]"), EditKind::Inserted);
                }
                self.add_top("point_masses", body)
            }
        }
    }

    /// Every item of a list deleted: it becomes `[]`.
    fn empty_list(&mut self, seq: NodeId, path: &str, old_len: usize) -> Plan<()> {
        let n = &self.tree.nodes[seq];
        if self.is_flow(seq) {
            self.patched.insert(seq);
            self.replace(n.start(), n.end(), "[]".into());
        } else {
            let Some((_, e)) = self.entry(self.tree.root, path) else {
                return unsupported(path, "not found");
            };
            let colon = match self.text[e.key_end()..].find(':') {
                Some(i) => e.key_end() + i,
                None => return unsupported(path, "no colon after the key"),
            };
            if self.line_end(colon) >= n.props_start() {
                return unsupported(path, "the list starts on its key's line");
            }
            self.replace(colon + 1, colon + 1, " []".into());
            for i in 0..old_len {
                self.delete_item(seq, i, path)?;
            }
            return Ok(());
        }
        for i in 0..old_len {
            self.edit(format!("{path}[{i}]"), EditKind::Deleted);
        }
        Ok(())
    }

    /// An empty list (`point_masses: []`) gains items: they go on their own lines after the
    /// key, in [`Model::to_yaml`]'s style.
    fn fill_empty_list(&mut self, seq: NodeId, path: &str, new: &[PointMass]) -> Plan<()> {
        let n = &self.tree.nodes[seq];
        if !self.is_flow(seq) || self.items(seq).is_some_and(|i| !i.is_empty()) {
            return unsupported(path, "not an empty flow list");
        }
        let Some((_, e)) = self.entry(self.tree.root, path) else {
            return unsupported(path, "not found");
        };
        if !self.only_spaces_before(e.key_start()) {
            return unsupported(path, "the key does not start its line");
        }
        let colon = match self.text[e.key_end()..n.props_start()].find(':') {
            Some(i) => e.key_end() + i,
            None => return unsupported(path, "no colon after the key"),
        };
        // `point_masses: []   # none yet` becomes `point_masses:   # none yet`.
        self.patched.insert(seq);
        self.replace(colon + 1, n.end(), String::new());
        let dash = " ".repeat(self.col(e.key_start()) + self.dash_indent());
        let nl = self.nl;
        let lines: String = new
            .iter()
            .map(|p| format!("{dash}- {}{nl}", fresh_flow_map(&point_mass_fields(p))))
            .collect();
        let at = self.after_line(n.end());
        self.insert_lines(at, lines);
        for i in 0..new.len() {
            self.edit(format!("{path}[{i}]"), EditKind::Inserted);
        }
        Ok(())
    }

    // ---- lists ----

    fn list<T: PartialEq>(
        &mut self,
        seq: NodeId,
        path: &str,
        old: &[T],
        new: &[T],
        fields: for<'v> fn(&'v T) -> Fields<'v>,
    ) -> Plan<()> {
        if old == new {
            return Ok(());
        }
        let Some(items) = self.items(seq) else {
            return unsupported(path, "not a list");
        };
        if items.len() != old.len() {
            return unsupported(
                path,
                "the text and the model disagree on the number of items",
            );
        }
        if self.is_aliased(seq) {
            return unsupported(path, "an anchored list that aliases repeat");
        }
        for op in align(old, new) {
            match op {
                Op::Modify(o, n) => {
                    let item = items[o];
                    let p = format!("{path}[{o}]");
                    if matches!(self.tree.nodes[item].kind, Kind::Alias) {
                        return unsupported(&p, "the item is an alias");
                    }
                    let changes: Vec<_> = fields(&old[o])
                        .into_iter()
                        .zip(fields(&new[n]))
                        .map(|((k, ov, _), (_, nv, _))| (k, ov, nv))
                        .collect();
                    self.map_fields(item, &p, &changes)?;
                }
                Op::Delete(o) => {
                    self.delete_item(seq, o, path)?;
                }
                Op::Insert(n, place) => {
                    let p = format!("{path}[{n}]");
                    if self.is_flow(seq) {
                        return unsupported(&p, "inserting into a flow list");
                    }
                    let place = match place {
                        PlaceKey::After(o) => Place::After(o),
                        PlaceKey::Before(o) => Place::Before(o),
                        PlaceKey::Empty => return unsupported(&p, "inserting into an empty list"),
                    };
                    self.insert_item(seq, place, &fields(&new[n]), &p)?;
                }
            }
        }
        Ok(())
    }

    /// The `-` of a block list item, and check that the item has its lines to itself.
    fn item_lines(&self, seq: NodeId, index: usize, path: &str) -> Plan<(usize, usize)> {
        let Some(items) = self.items(seq) else {
            return unsupported(path, "not a list");
        };
        if self.is_flow(seq) {
            return unsupported(path, "a flow list");
        }
        let n = &self.tree.nodes[items[index]];
        let mut i = n.props_start();
        while i > 0 && matches!(self.b[i - 1], b' ' | b'\t' | b'\n' | b'\r') {
            i -= 1;
        }
        if i == 0 || self.b[i - 1] != b'-' || !self.only_spaces_before(i - 1) {
            return unsupported(path, "an item that does not start its own line with `-`");
        }
        let dash = i - 1;
        let rest = &self.text[n.end()..self.line_end(n.end())];
        let rest = rest.trim_start_matches([' ', '\t']);
        if !(rest.is_empty() || rest.starts_with('#')) {
            return unsupported(path, "an item that shares its last line");
        }
        Ok((self.line_start(dash), self.after_line(n.end())))
    }

    fn delete_item(&mut self, seq: NodeId, index: usize, path: &str) -> Plan<()> {
        let p = format!("{path}[{index}]");
        let (start, end) = self.item_lines(seq, index, &p)?;
        // Anchored values inside: their aliases elsewhere get the value written out.
        let item = self.items(seq).map(|i| i[index]);
        if let Some(item) = item {
            if self.tree.nodes[item].anchor() != 0 && self.is_aliased(item) {
                return unsupported(&p, "a deleted item that aliases repeat");
            }
            for e in self.entries(item).unwrap_or(&[]) {
                let v = &self.tree.nodes[e.value()];
                if v.anchor() != 0 && matches!(v.kind, Kind::Scalar { .. }) {
                    self.changed_anchors.push(e.value());
                }
            }
        }
        self.remove(start, end);
        self.edit(p, EditKind::Deleted);
        Ok(())
    }

    /// Insert an item: a copy of its neighbour's lines with the values substituted, its
    /// comments and anchors left out.
    fn insert_item(&mut self, seq: NodeId, place: Place, fields: &Fields, path: &str) -> Plan<()> {
        let items = self.items(seq).unwrap_or(&[]);
        let neighbour = match place {
            Place::After(o) | Place::Before(o) => o,
        };
        let (start, end) = self.item_lines(seq, neighbour, path)?;
        let item = items[neighbour];
        if self.entries(item).is_none() {
            return unsupported(path, "the neighbouring item is not a mapping");
        }
        let copy = self.copy_item(item, start, end, fields, path)?;
        let at = match place {
            Place::After(_) => end,
            Place::Before(_) => start,
        };
        self.insert_lines(at, copy);
        self.edit(path, EditKind::Inserted);
        Ok(())
    }

    fn copy_item(
        &self,
        item: NodeId,
        start: usize,
        end: usize,
        fields: &Fields,
        path: &str,
    ) -> Plan<String> {
        let entries = self.entries(item).unwrap_or(&[]);
        let flow = self.is_flow(item);
        let mut local: Vec<(usize, usize, String)> = Vec::new();
        let mut spans: Vec<(usize, usize)> = Vec::new();
        let node = &self.tree.nodes[item];
        if node.props_start() < node.start() {
            local.push((node.props_start(), node.start(), String::new()));
        }
        for e in entries {
            spans.push((e.key_start(), e.key_end()));
            let v = &self.tree.nodes[e.value()];
            spans.push((v.props_start(), v.end()));
            if !matches!(v.kind, Kind::Scalar { .. } | Kind::Alias) {
                return unsupported(path, "the neighbouring item holds a collection");
            }
        }
        let mut last_end = entries.last().map(|e| self.tree.nodes[e.value()].end());
        for (key, value, optional) in fields {
            let found = entries.iter().find(|e| e.key(self.text) == *key);
            let value = match (found, value) {
                (None, None) => continue,
                (Some(_), None) => {
                    return unsupported(path, "the neighbouring item has a key the new one lacks");
                }
                (_, Some(v)) => v,
            };
            match found {
                Some(e) => {
                    let v = &self.tree.nodes[e.value()];
                    let style = match v.kind {
                        Kind::Scalar { style } => Some(style),
                        _ => None,
                    };
                    if matches!(style, Some(ScalarStyle::Literal | ScalarStyle::Folded)) {
                        return unsupported(path, "the neighbouring item holds a block scalar");
                    }
                    if v.props_start() < v.start() {
                        local.push((v.props_start(), v.start(), String::new()));
                    }
                    local.push((v.start(), v.end(), value.render(style)));
                }
                None if *optional && is_default(value) => {}
                None => {
                    let text = value.render(None);
                    if flow {
                        let at = last_end.unwrap_or(node.start() + 1);
                        local.push((at, at, format!(", {key}: {text}")));
                        last_end = Some(at);
                    } else {
                        let Some(first) = entries.first() else {
                            return unsupported(path, "an empty neighbouring item");
                        };
                        let indent = " ".repeat(self.col(first.key_start()));
                        let nl = self.nl;
                        local.push((end, end, format!("{indent}{key}: {text}{nl}")));
                    }
                }
            }
        }
        // Comments: anything from a `#` after white space to the end of its line, outside the
        // item's scalars.
        spans.sort_unstable();
        let mut i = start;
        let mut s = 0;
        while i < end {
            while s < spans.len() && spans[s].1 <= i {
                s += 1;
            }
            if s < spans.len() && spans[s].0 <= i {
                i = spans[s].1;
                continue;
            }
            if self.b[i] == b'#' && (i == start || matches!(self.b[i - 1], b' ' | b'\t' | b'\n')) {
                let ls = self.line_start(i);
                let le = self.line_end(i);
                let mut ws = i;
                while ws > ls && matches!(self.b[ws - 1], b' ' | b'\t') {
                    ws -= 1;
                }
                if ws == ls {
                    local.push((ls, self.after_line(i).min(end), String::new()));
                } else {
                    local.push((ws, le, String::new()));
                }
                i = le;
                continue;
            }
            i += 1;
        }
        local.sort_by_key(|p| (p.0, p.1));
        let mut out = String::new();
        let mut at = start;
        for (s, e, t) in &local {
            if *s < at {
                return unsupported(path, "overlapping edits in the copied item");
            }
            out.push_str(&self.text[at..*s]);
            out.push_str(t);
            at = *e;
        }
        out.push_str(&self.text[at..end]);
        if !out.ends_with('\n') {
            out.push_str(self.nl);
        }
        Ok(out)
    }
}

/// A flow map in [`Model::to_yaml`]'s style, every field written.
fn fresh_flow_map(fields: &Fields) -> String {
    let body = fields
        .iter()
        .filter_map(|(k, v, _)| v.map(|v| format!("{k}: {}", v.render(None))))
        .collect::<Vec<_>>()
        .join(", ");
    format!("{{ {body} }}")
}

/// Most edit operations the list alignment searches for before it pairs the items up by
/// position instead (still correct, only less minimal).
const MAX_ALIGN_EDITS: usize = 64;

/// Line up an old and a new list: kept items, modified ones, deletions and insertions, in
/// order. Equal runs at both ends are kept; the middle is aligned by the longest common
/// subsequence (Myers, bounded), and each stretch between kept items pairs its old and new
/// items up as modifications, the rest being deletions or insertions.
pub(super) fn align<T: PartialEq>(old: &[T], new: &[T]) -> Vec<Op> {
    let mut pre = 0;
    while pre < old.len() && pre < new.len() && old[pre] == new[pre] {
        pre += 1;
    }
    let mut suf = 0;
    while suf < old.len() - pre
        && suf < new.len() - pre
        && old[old.len() - 1 - suf] == new[new.len() - 1 - suf]
    {
        suf += 1;
    }
    let a = &old[pre..old.len() - suf];
    let b = &new[pre..new.len() - suf];
    // Too many differences (every value scaled, say): pair up by position.
    let matches: Vec<(usize, usize)> = lcs(a, b, MAX_ALIGN_EDITS).unwrap_or_default();
    let mut ops = Vec::new();
    let (mut o, mut n) = (0, 0);
    let stretch = |o0: usize, o1: usize, n0: usize, n1: usize, ops: &mut Vec<Op>| {
        let paired = (o1 - o0).min(n1 - n0);
        for k in 0..paired {
            if a[o0 + k] != b[n0 + k] {
                ops.push(Op::Modify(pre + o0 + k, pre + n0 + k));
            }
        }
        for k in paired..(o1 - o0) {
            ops.push(Op::Delete(pre + o0 + k));
        }
        let place = if paired > 0 {
            PlaceKey::After(pre + o0 + paired - 1)
        } else if pre + o0 > 0 {
            PlaceKey::After(pre + o0 - 1)
        } else if !old.is_empty() {
            PlaceKey::Before(0)
        } else {
            PlaceKey::Empty
        };
        for k in paired..(n1 - n0) {
            ops.push(Op::Insert(pre + n0 + k, place));
        }
    };
    for &(mo, mn) in &matches {
        stretch(o, mo, n, mn, &mut ops);
        o = mo + 1;
        n = mn + 1;
    }
    stretch(o, a.len(), n, b.len(), &mut ops);
    ops
}

/// The matched index pairs of a longest common subsequence of `a` and `b`, by Myers' O(ND)
/// algorithm; `None` when more than `max_d` insertions and deletions are needed.
fn lcs<T: PartialEq>(a: &[T], b: &[T], max_d: usize) -> Option<Vec<(usize, usize)>> {
    let n = a.len() as isize;
    let m = b.len() as isize;
    let max_d = max_d.min((n + m) as usize) as isize;
    let off = max_d + 1;
    let size = (2 * max_d + 3) as usize;
    let mut v = vec![0isize; size];
    let mut trace: Vec<Vec<isize>> = Vec::new();
    let idx = |k: isize| (k + off) as usize;
    for d in 0..=max_d {
        trace.push(v.clone());
        let mut k = -d;
        while k <= d {
            let mut x = if k == -d || (k != d && v[idx(k - 1)] < v[idx(k + 1)]) {
                v[idx(k + 1)]
            } else {
                v[idx(k - 1)] + 1
            };
            let mut y = x - k;
            while x < n && y < m && a[x as usize] == b[y as usize] {
                x += 1;
                y += 1;
            }
            v[idx(k)] = x;
            if x >= n && y >= m {
                // Walk back through the trace.
                let mut pairs = Vec::new();
                let (mut x, mut y) = (n, m);
                for d in (0..=d).rev() {
                    let v = &trace[d as usize];
                    let k = x - y;
                    let prev_k = if k == -d || (k != d && v[idx(k - 1)] < v[idx(k + 1)]) {
                        k + 1
                    } else {
                        k - 1
                    };
                    let prev_x = v[idx(prev_k)];
                    let prev_y = prev_x - prev_k;
                    while x > prev_x && y > prev_y {
                        x -= 1;
                        y -= 1;
                        pairs.push((x as usize, y as usize));
                    }
                    if d > 0 {
                        x = prev_x;
                        y = prev_y;
                    }
                }
                pairs.reverse();
                return Some(pairs);
            }
            k += 2;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lcs_finds_the_kept_items() {
        let a = [1, 2, 3, 4, 5];
        let b = [1, 3, 4, 9, 5];
        assert_eq!(
            lcs(&a, &b, 10).unwrap(),
            vec![(0, 0), (2, 1), (3, 2), (4, 4)]
        );
        assert!(lcs(&[1, 2, 3], &[4, 5, 6], 2).is_none());
        assert_eq!(lcs::<i32>(&[], &[], 4).unwrap(), vec![]);
        assert_eq!(lcs(&[1], &[], 4).unwrap(), vec![]);
    }

    #[test]
    fn alignment() {
        // one modified
        assert_eq!(align(&[1, 2, 3], &[1, 7, 3]), vec![Op::Modify(1, 1)]);
        // one inserted after the first
        assert_eq!(
            align(&[1, 2, 3], &[1, 5, 2, 3]),
            vec![Op::Insert(1, PlaceKey::After(0))]
        );
        // at the front, at the back
        assert_eq!(
            align(&[1, 2], &[0, 1, 2]),
            vec![Op::Insert(0, PlaceKey::Before(0))]
        );
        assert_eq!(
            align(&[1, 2], &[1, 2, 3]),
            vec![Op::Insert(2, PlaceKey::After(1))]
        );
        // deleted
        assert_eq!(align(&[1, 2, 3], &[1, 3]), vec![Op::Delete(1)]);
        // modified and inserted next to it
        assert_eq!(
            align(&[1, 2, 3], &[1, 8, 9, 3]),
            vec![Op::Modify(1, 1), Op::Insert(2, PlaceKey::After(1))]
        );
        // far apart
        let old: Vec<i32> = (0..1000).collect();
        let mut new = old.clone();
        new.remove(900);
        new.insert(10, -1);
        new[500] = -5;
        let ops = align(&old, &new);
        assert_eq!(
            ops,
            vec![
                Op::Insert(10, PlaceKey::After(9)),
                Op::Modify(499, 500),
                Op::Delete(900)
            ]
        );
        // everything changed and one more: paired by position
        let old: Vec<i32> = (0..500).collect();
        let new: Vec<i32> = (1000..1501).collect();
        let ops = align(&old, &new);
        assert_eq!(ops.len(), 501);
        assert_eq!(ops[500], Op::Insert(500, PlaceKey::After(499)));
    }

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
            let tree = crate::model::locate::locate(&text).unwrap();
            let mut p = Planner::new(&text, &tree);
            p.model(&old, &new).unwrap();
            assert!(p.scalars_only);
            let (out, derived) = p.apply().unwrap();
            let located = crate::model::locate::locate(&out).unwrap();
            assert_eq!(derived.unwrap(), located, "{out}");
        }
    }

    #[test]
    fn strings_keep_their_style() {
        assert_eq!(render_string("wing", Some(ScalarStyle::Plain)), "wing");
        assert_eq!(render_string("a: b", Some(ScalarStyle::Plain)), "\"a: b\"");
        assert_eq!(render_string("true", Some(ScalarStyle::Plain)), "\"true\"");
        assert_eq!(render_string("12", None), "\"12\"");
        assert_eq!(
            render_string("it's", Some(ScalarStyle::SingleQuoted)),
            "'it''s'"
        );
        assert_eq!(render_string("x", Some(ScalarStyle::DoubleQuoted)), "\"x\"");
        assert_eq!(render_string("", None), "\"\"");
        assert_eq!(render_string("tip tank", None), "tip tank");
        assert_eq!(render_string("a, b", None), "\"a, b\"");
    }
}
