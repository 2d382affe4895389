//! A linear pre-scan of YAML text that bounds what the real parser will be asked to do.
//!
//! serde_yaml (libyaml underneath) takes time quadratic in the nesting depth: a 200 KB file of
//! `name: [[[[…` nested 100,000 deep takes 40–49 s to be refused. And a YAML document can
//! name a node once (`&a`) and repeat it by reference (`*a`), so a few kilobytes of text can
//! stand for gigabytes ("billion laughs"). This scan reads the text once, byte by byte, before
//! the parser sees it, and refuses
//!
//! - nesting deeper than [`Limits::max_depth`] levels, counting flow collections (`[` `{`)
//!   and block collections (the indentation of `-` entries and `key:` lines, including compact
//!   forms such as `- - - x`) together;
//! - more than [`Limits::max_anchors`] anchors or [`Limits::max_aliases`] aliases;
//! - aliases that together stand for more than [`Limits::max_alias_expansion`] bytes of text,
//!   counted recursively (an alias inside an anchored node repeats what that node's own aliases
//!   stand for), which is the exponential case.
//!
//! The scan knows just enough YAML to tell structure from content: comments, single- and
//! double-quoted scalars (which may span lines), plain scalars and their continuation lines,
//! block scalars (`|`, `>`) and their more-indented content, document markers and directives.
//! Brackets and quotes inside content are not structure. Where it is unsure it errs towards
//! counting, so it can refuse a strange but valid file, never let a deep one through; the
//! limits are far above what a wing model needs (its deepest node is three levels down).
//!
//! Each refusal is a [`PreScanError`] naming the line and column (1-based, in characters).

use std::collections::HashMap;

use thiserror::Error;

/// Why the pre-scan refused a text, and where (1-based line and column, in characters).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("line {line}, column {column}: {kind}")]
pub struct PreScanError {
    pub line: usize,
    pub column: usize,
    pub kind: PreScanErrorKind,
}

/// The limit of the pre-scan ([`Limits`]) a text broke.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum PreScanErrorKind {
    /// Collections nested deeper than the limit.
    #[error("nesting deeper than {limit} levels")]
    TooDeep { limit: usize },
    /// More anchors than the limit.
    #[error("more than {limit} anchors (&name)")]
    TooManyAnchors { limit: usize },
    /// More aliases than the limit.
    #[error("more than {limit} aliases (*name)")]
    TooManyAliases { limit: usize },
    /// The aliases stand for more text than the limit.
    #[error("aliases stand for more than {} MiB of text (nested aliases multiply)", .limit >> 20)]
    AliasExpansion { limit: u64 },
}

/// What the pre-scan lets through.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Deepest nesting of collections, flow and block together. A model needs 3.
    pub max_depth: usize,
    /// Most anchors (`&name`) in one document.
    pub max_anchors: usize,
    /// Most aliases (`*name`) in one document.
    pub max_aliases: usize,
    /// Most bytes of text that all aliases together may stand for, counted recursively.
    pub max_alias_expansion: u64,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits::MODEL
    }
}

impl Limits {
    /// The limits used for model files.
    ///
    /// - depth 64: a model's deepest value (`stations[i].x`) is 3 levels down; serde_yaml itself
    ///   gives up at 128, but only after its quadratic scan.
    /// - 10,000 anchors and 10,000 aliases: room for a user who names every root value and
    ///   refers to it from thousands of stations, far below anything that could matter for time.
    /// - 16 MiB of alias expansion: aliases may at most double a model of the largest size
    ///   accepted, instead of multiplying it.
    pub const MODEL: Limits = Limits {
        max_depth: 64,
        max_anchors: 10_000,
        max_aliases: 10_000,
        max_alias_expansion: 16 << 20,
    };
}

/// Scan `text` once and refuse it if it breaks one of `limits`.
pub fn prescan(text: &str, limits: &Limits) -> Result<(), PreScanError> {
    Scanner::new(text, limits).run()
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum BlockKind {
    Seq,
    Map,
}

/// Where an anchored node ends, as far as the scan can tell.
#[derive(Debug, Clone, Copy)]
enum RegionEnd {
    /// A block node: ends at the first content line indented at most this much.
    Block { owner: i64 },
    /// A flow collection: ends when the flow depth drops below this.
    FlowCollection { depth: usize },
    /// A scalar or alias inside a flow collection: ends at a `,` at this depth, or when the
    /// depth drops below it.
    FlowItem { depth: usize },
}

#[derive(Debug)]
struct Region {
    name: Vec<u8>,
    start: usize,
    end: RegionEnd,
    /// Bytes the aliases inside this region stand for.
    extra: u64,
}

struct Scanner<'a> {
    b: &'a [u8],
    text: &'a str,
    limits: &'a Limits,
    i: usize,
    line: usize,
    line_start: usize,
    flow_depth: usize,
    block: Vec<(usize, BlockKind)>,
    /// Inside a plain scalar.
    in_plain: bool,
    /// Column where the current or last token on this line started (for implicit keys).
    token_col: usize,
    /// A block plain scalar ended at the end of the last line: lines indented more than this
    /// continue it.
    plain_cont: Option<i64>,
    /// Inside a block scalar: lines indented more than this (and blank lines) are content.
    block_scalar: Option<i64>,
    /// Column of the innermost block indicator (`-`, `?`, `key:`) seen on this line.
    line_owner: Option<usize>,
    /// An anchor waiting for the node it names.
    pending_anchor: Option<(Vec<u8>, usize)>,
    regions: Vec<Region>,
    weights: HashMap<Vec<u8>, u64>,
    anchors: usize,
    aliases: usize,
    expansion: u64,
}

fn is_ws(c: u8) -> bool {
    c == b' ' || c == b'\t'
}

fn is_break(c: u8) -> bool {
    c == b'\n' || c == b'\r'
}

fn is_flow_indicator(c: u8) -> bool {
    matches!(c, b',' | b'[' | b']' | b'{' | b'}')
}

impl<'a> Scanner<'a> {
    fn new(text: &'a str, limits: &'a Limits) -> Scanner<'a> {
        Scanner {
            b: text.as_bytes(),
            text,
            limits,
            i: 0,
            line: 1,
            line_start: 0,
            flow_depth: 0,
            block: Vec::new(),
            in_plain: false,
            token_col: 0,
            plain_cont: None,
            block_scalar: None,
            line_owner: None,
            pending_anchor: None,
            regions: Vec::new(),
            weights: HashMap::new(),
            anchors: 0,
            aliases: 0,
            expansion: 0,
        }
    }

    fn at(&self, i: usize) -> u8 {
        self.b.get(i).copied().unwrap_or(b'\n')
    }

    fn eof(&self) -> bool {
        self.i >= self.b.len()
    }

    fn col(&self) -> usize {
        self.i - self.line_start
    }

    fn error_at(&self, pos: usize, kind: PreScanErrorKind) -> PreScanError {
        // Line of `pos`: count the breaks before it from the current line backwards (errors are
        // raised at or just before the current position, so this is short).
        let mut line = self.line;
        let mut line_start = self.line_start;
        while pos < line_start && line > 1 {
            line -= 1;
            line_start = self.text[..line_start - 1]
                .rfind('\n')
                .map(|p| p + 1)
                .unwrap_or(0);
        }
        let pos = pos.min(self.text.len());
        let mut start = line_start.min(pos);
        while !self.text.is_char_boundary(start) {
            start -= 1;
        }
        let mut end = pos;
        while !self.text.is_char_boundary(end) {
            end -= 1;
        }
        PreScanError {
            line,
            column: self.text[start..end].chars().count() + 1,
            kind,
        }
    }

    fn depth(&self) -> usize {
        self.flow_depth + self.block.len()
    }

    fn check_depth(&self, pos: usize) -> Result<(), PreScanError> {
        if self.depth() > self.limits.max_depth {
            return Err(self.error_at(
                pos,
                PreScanErrorKind::TooDeep {
                    limit: self.limits.max_depth,
                },
            ));
        }
        Ok(())
    }

    fn innermost_block(&self) -> i64 {
        self.block.last().map_or(-1, |&(c, _)| c as i64)
    }

    /// A `-` entry at `col`.
    fn block_seq_entry(&mut self, col: usize) -> Result<(), PreScanError> {
        while matches!(self.block.last(), Some(&(c, _)) if c > col) {
            self.block.pop();
        }
        if self.block.last() != Some(&(col, BlockKind::Seq)) {
            self.block.push((col, BlockKind::Seq));
        }
        self.line_owner = Some(col);
        self.check_depth(self.line_start + col)
    }

    /// A mapping key (implicit `key:` or explicit `?`) starting at `col`.
    fn block_map_key(&mut self, col: usize) -> Result<(), PreScanError> {
        while matches!(self.block.last(), Some(&(c, k)) if c > col || (c == col && k == BlockKind::Seq))
        {
            self.block.pop();
        }
        if self.block.last() != Some(&(col, BlockKind::Map)) {
            self.block.push((col, BlockKind::Map));
        }
        self.line_owner = Some(col);
        self.check_depth(self.line_start + col)
    }

    fn read_name(&mut self) -> &'a [u8] {
        let start = self.i;
        while !self.eof() {
            let c = self.b[self.i];
            if is_ws(c) || is_break(c) || is_flow_indicator(c) {
                break;
            }
            self.i += 1;
        }
        &self.b[start..self.i]
    }

    /// A flow node starts here: attach a waiting anchor to it.
    fn open_region(&mut self, end: RegionEnd) {
        if let Some((name, start)) = self.pending_anchor.take() {
            self.regions.push(Region {
                name,
                start,
                end,
                extra: 0,
            });
        }
    }

    /// A flow scalar or alias starts here.
    fn open_item_region(&mut self) {
        if self.pending_anchor.is_some() {
            self.open_region(RegionEnd::FlowItem {
                depth: self.flow_depth,
            });
        }
    }

    fn close_region(&mut self, end_pos: usize) {
        if let Some(r) = self.regions.pop() {
            let weight = (end_pos.saturating_sub(r.start)) as u64 + r.extra;
            if let Some(parent) = self.regions.last_mut() {
                parent.extra = parent.extra.saturating_add(r.extra);
            }
            self.weights.insert(r.name, weight);
        }
    }

    /// Close the block regions that a content line at `indent` ends.
    fn close_block_regions(&mut self, indent: usize, pos: usize) {
        while let Some(r) = self.regions.last() {
            match r.end {
                RegionEnd::Block { owner } if indent as i64 <= owner => self.close_region(pos),
                _ => break,
            }
        }
    }

    /// Close the flow regions that end when the depth drops to `depth`, or at a comma.
    fn close_flow_regions(&mut self, comma: bool, pos: usize) {
        while let Some(r) = self.regions.last() {
            let close = match r.end {
                RegionEnd::FlowCollection { depth } => self.flow_depth < depth,
                RegionEnd::FlowItem { depth } => {
                    self.flow_depth < depth || (comma && self.flow_depth == depth)
                }
                RegionEnd::Block { .. } => false,
            };
            if !close {
                break;
            }
            self.close_region(pos);
        }
    }

    fn alias(&mut self, pos: usize) -> Result<(), PreScanError> {
        self.aliases += 1;
        if self.aliases > self.limits.max_aliases {
            return Err(self.error_at(
                pos,
                PreScanErrorKind::TooManyAliases {
                    limit: self.limits.max_aliases,
                },
            ));
        }
        self.i += 1;
        let name = self.read_name();
        let w = self.weights.get(name).copied().unwrap_or(0);
        self.expansion = self.expansion.saturating_add(w);
        if let Some(r) = self.regions.last_mut() {
            r.extra = r.extra.saturating_add(w);
        }
        if self.expansion > self.limits.max_alias_expansion {
            return Err(self.error_at(
                pos,
                PreScanErrorKind::AliasExpansion {
                    limit: self.limits.max_alias_expansion,
                },
            ));
        }
        Ok(())
    }

    fn anchor(&mut self, pos: usize) -> Result<(), PreScanError> {
        self.anchors += 1;
        if self.anchors > self.limits.max_anchors {
            return Err(self.error_at(
                pos,
                PreScanErrorKind::TooManyAnchors {
                    limit: self.limits.max_anchors,
                },
            ));
        }
        self.i += 1;
        let name = self.read_name().to_vec();
        if self.flow_depth > 0 {
            // Its node is the next token: a collection or an item.
            self.pending_anchor = Some((name, pos));
        } else {
            // A block node ends at the first content line indented at most as much as the
            // innermost indicator before the anchor on its line (or less than the anchor, when
            // it starts the line). Whatever the node is, it lies within that.
            let owner = match self.line_owner {
                Some(c) => c as i64,
                None => (pos - self.line_start) as i64 - 1,
            };
            self.regions.push(Region {
                name,
                start: pos,
                end: RegionEnd::Block { owner },
                extra: 0,
            });
        }
        Ok(())
    }

    /// Skip a quoted scalar starting at the current quote.
    fn skip_quoted(&mut self) {
        let q = self.b[self.i];
        self.i += 1;
        while !self.eof() {
            let c = self.b[self.i];
            if q == b'"' && c == b'\\' {
                self.i += 2;
                continue;
            }
            if c == b'\n' {
                self.i += 1;
                self.line += 1;
                self.line_start = self.i;
                continue;
            }
            if c == q {
                if q == b'\'' && self.at(self.i + 1) == b'\'' {
                    self.i += 2;
                    continue;
                }
                self.i += 1;
                return;
            }
            self.i += 1;
        }
    }

    fn skip_to_eol(&mut self) {
        while !self.eof() && self.b[self.i] != b'\n' {
            self.i += 1;
        }
    }

    fn run(mut self) -> Result<(), PreScanError> {
        while !self.eof() {
            self.line_start_step()?;
            self.line_body()?;
            // At a line break (or the end).
            if self.flow_depth == 0 {
                if self.in_plain {
                    self.in_plain = false;
                    self.plain_cont = Some(self.innermost_block());
                } else {
                    self.plain_cont = None;
                }
            }
            if !self.eof() {
                self.i += 1; // the '\n'
                self.line += 1;
                self.line_start = self.i;
            }
        }
        while !self.regions.is_empty() {
            self.close_region(self.b.len());
        }
        Ok(())
    }

    /// The start of a line: indentation, blank and comment lines, block-scalar content,
    /// continuation lines, document markers.
    fn line_start_step(&mut self) -> Result<(), PreScanError> {
        self.line_owner = None;
        if self.flow_depth > 0 {
            return Ok(());
        }
        let mut j = self.i;
        while j < self.b.len() && self.b[j] == b' ' {
            j += 1;
        }
        let indent = j - self.i;
        let first = self.at(j);
        let blank = is_break(first) || (is_ws(first) && self.rest_is_blank(j));
        if let Some(n) = self.block_scalar {
            if blank || indent as i64 > n {
                self.skip_to_eol();
                return Ok(());
            }
            self.block_scalar = None;
        }
        if blank {
            self.skip_to_eol();
            return Ok(());
        }
        if first == b'#' {
            self.plain_cont = None;
            self.skip_to_eol();
            return Ok(());
        }
        if let Some(n) = self.plain_cont
            && indent as i64 > n
        {
            // A continuation line of a plain scalar: content up to a comment.
            self.i = j;
            self.in_plain = true;
            return Ok(());
        }
        self.plain_cont = None;
        if indent == 0 {
            let rest = &self.b[j..];
            let marker = (rest.starts_with(b"---") || rest.starts_with(b"..."))
                && rest.get(3).is_none_or(|&c| is_ws(c) || is_break(c));
            if marker {
                self.close_block_regions(0, j);
                while !self.regions.is_empty() {
                    self.close_region(j);
                }
                self.block.clear();
                self.pending_anchor = None;
                self.i = j + 3;
                return Ok(());
            }
            if first == b'%' {
                self.skip_to_eol();
                return Ok(());
            }
        }
        self.close_block_regions(indent, j);
        while matches!(self.block.last(), Some(&(c, _)) if c > indent) {
            self.block.pop();
        }
        self.i = j;
        Ok(())
    }

    fn rest_is_blank(&self, mut j: usize) -> bool {
        while j < self.b.len() && is_ws(self.b[j]) {
            j += 1;
        }
        j >= self.b.len() || is_break(self.b[j])
    }

    /// Tokens up to the end of the line (or further, through multi-line quoted scalars).
    fn line_body(&mut self) -> Result<(), PreScanError> {
        while !self.eof() {
            let c = self.b[self.i];
            if c == b'\n' {
                return Ok(());
            }
            let prev_ws = self.i == self.line_start || is_ws(self.b[self.i - 1]);
            if is_ws(c) || c == b'\r' {
                self.i += 1;
                continue;
            }
            if c == b'#' && prev_ws {
                if self.in_plain && self.flow_depth == 0 {
                    self.in_plain = false;
                }
                self.plain_cont = None;
                self.skip_to_eol();
                // A comment ends a block plain scalar: no continuation.
                if self.flow_depth == 0 {
                    self.in_plain = false;
                }
                return Ok(());
            }
            let next = self.at(self.i + 1);
            let next_ends = is_ws(next) || is_break(next);
            if self.in_plain {
                if self.flow_depth == 0 {
                    if c == b':' && next_ends {
                        self.in_plain = false;
                        self.block_map_key(self.token_col)?;
                        self.i += 1;
                        continue;
                    }
                    self.i += 1;
                    continue;
                }
                // Flow context: flow indicators and `: ` end the scalar.
                if c == b':' && (next_ends || is_flow_indicator(next)) {
                    self.in_plain = false;
                    self.i += 1;
                    continue;
                }
                if is_flow_indicator(c) {
                    self.in_plain = false;
                    // handled below as an indicator
                } else {
                    self.i += 1;
                    continue;
                }
            }
            let pos = self.i;
            match c {
                b'[' | b'{' => {
                    if self.flow_depth == 0 {
                        self.token_col = self.col();
                    }
                    self.flow_depth += 1;
                    self.check_depth(pos)?;
                    self.open_region(RegionEnd::FlowCollection {
                        depth: self.flow_depth,
                    });
                    self.i += 1;
                }
                b']' | b'}' => {
                    self.flow_depth = self.flow_depth.saturating_sub(1);
                    self.i += 1;
                    self.close_flow_regions(false, self.i);
                }
                b',' => {
                    self.close_flow_regions(true, pos);
                    self.i += 1;
                }
                b'"' | b'\'' => {
                    if self.flow_depth == 0 {
                        self.token_col = self.col();
                    }
                    self.open_item_region();
                    self.skip_quoted();
                    // A quoted scalar ends its own flow-item region at the next comma; a block
                    // one at the next line that is not more indented.
                }
                b'&' => self.anchor(pos)?,
                b'*' => {
                    if self.flow_depth == 0 {
                        self.token_col = self.col();
                    }
                    self.alias(pos)?;
                }
                b'!' => {
                    self.i += 1;
                    let _ = self.read_name();
                }
                b'-' if next_ends && self.flow_depth == 0 => {
                    self.block_seq_entry(self.col())?;
                    self.i += 1;
                }
                b'?' if next_ends => {
                    if self.flow_depth == 0 {
                        self.block_map_key(self.col())?;
                    }
                    self.i += 1;
                }
                b':' if next_ends || self.flow_depth > 0 => {
                    if self.flow_depth == 0 {
                        self.block_map_key(self.token_col)?;
                    }
                    self.i += 1;
                }
                b'|' | b'>' if self.flow_depth == 0 => {
                    self.block_scalar = Some(self.innermost_block());
                    self.skip_to_eol();
                    return Ok(());
                }
                _ => {
                    // A plain scalar starts.
                    if self.flow_depth == 0 {
                        self.token_col = self.col();
                    }
                    self.open_item_region();
                    self.in_plain = true;
                    self.i += 1;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scan(text: &str) -> Result<(), PreScanError> {
        prescan(text, &Limits::MODEL)
    }

    fn small(depth: usize) -> Limits {
        Limits {
            max_depth: depth,
            ..Limits::MODEL
        }
    }

    #[test]
    fn shipped_models_pass() {
        for name in [
            "free_free_beam",
            "naca_tn1747_swept",
            "transport_wing",
            "uniform_cantilever",
        ] {
            let path = format!("{}/models/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
            let text = std::fs::read_to_string(path).unwrap();
            scan(&text).unwrap();
            // A model is 3 levels deep: root map, stations, a station.
            prescan(&text, &small(3)).unwrap();
            assert!(prescan(&text, &small(2)).is_err(), "{name}");
        }
    }

    #[test]
    fn deep_flow_is_refused_with_its_position() {
        let text = format!("name: {}", "[".repeat(100));
        let e = scan(&text).unwrap_err();
        assert_eq!(e.kind, PreScanErrorKind::TooDeep { limit: 64 });
        assert_eq!((e.line, e.column), (1, 7 + 63));
        let e = scan(&format!("a: 1\nb:\n  c: {}", "{x: ".repeat(80))).unwrap_err();
        assert_eq!(e.line, 3);
    }

    #[test]
    fn depth_counts_block_and_flow_together() {
        assert!(prescan("a:\n  b:\n    c: [1]\n", &small(4)).is_ok());
        assert!(prescan("a:\n  b:\n    c: [[1]]\n", &small(4)).is_err());
        assert!(prescan("a:\n- b:\n  - c\n", &small(4)).is_ok());
        assert!(prescan("a:\n- b:\n  - c\n", &small(3)).is_err());
        // siblings do not add up
        assert!(prescan("a: 1\nb: 2\nc:\n  d: [1]\ne: [2]\n", &small(3)).is_ok());
    }

    #[test]
    fn compact_block_nesting_is_counted() {
        let text = format!("{}x\n", "- ".repeat(100));
        let e = scan(&text).unwrap_err();
        assert_eq!(e.kind, PreScanErrorKind::TooDeep { limit: 64 });
        let text = format!("{}x\n", "- ".repeat(60));
        scan(&text).unwrap();
    }

    #[test]
    fn brackets_in_content_are_not_structure() {
        let deep = "[".repeat(100);
        for text in [
            format!("name: \"{deep}\"\n"),
            format!("name: '{deep}'\n"),
            format!("name: a{deep}\n"),
            format!("name: x # {deep}\n"),
            format!("# {deep}\nname: x\n"),
            format!("name: |\n  {deep}\n  'quote\nunits: x\n"),
            format!("name: >-\n  {deep}\n\n  more\nunits: x\n"),
            format!("name: a\n  b {deep}\nunits: x\n"),
            format!("name: \"multi\n  line {deep}\"\nunits: x\n"),
            format!("name: 'it''s {deep}'\n"),
            format!("name: \"esc \\\" {deep}\"\n"),
            format!("list: [a'b, \"{deep}\", 'c{deep}']\n"),
        ] {
            scan(&text).unwrap_or_else(|e| panic!("{text:?}: {e}"));
        }
    }

    #[test]
    fn quotes_in_content_do_not_hide_structure() {
        let deep = "[".repeat(100);
        for text in [
            // a quote inside a plain scalar, its continuation or a block scalar opens nothing
            format!("k: it's\nj: {deep}\n"),
            format!("k: a\n  'x\nj: {deep}\n"),
            format!("k: |\n  'x\nj: {deep}\n"),
            format!("k: [it's, 1]\nj: {deep}\n"),
            format!("k: a \"b\nj: {deep} # \"\n"),
        ] {
            assert!(scan(&text).is_err(), "{text:?} must be refused");
        }
    }

    #[test]
    fn hundred_thousand_deep_is_refused_fast() {
        let text = format!("name: {}{}\n", "[".repeat(100_000), "]".repeat(100_000));
        let t = std::time::Instant::now();
        assert!(scan(&text).is_err());
        // generous: the scan stops at the 64th bracket
        assert!(t.elapsed().as_secs() < 5);
    }

    #[test]
    fn anchor_and_alias_counts() {
        let mut text = String::from("a: &x 1\nb: [");
        for _ in 0..10_001 {
            text.push_str("*x, ");
        }
        text.push_str("]\n");
        let e = scan(&text).unwrap_err();
        assert_eq!(e.kind, PreScanErrorKind::TooManyAliases { limit: 10_000 });
        let mut text = String::from("a: [");
        for i in 0..10_001 {
            text.push_str(&format!("&a{i} 1, "));
        }
        text.push_str("]\n");
        let e = scan(&text).unwrap_err();
        assert_eq!(e.kind, PreScanErrorKind::TooManyAnchors { limit: 10_000 });
    }

    #[test]
    fn billion_laughs_is_refused() {
        let mut text = String::from(
            "a: &a [\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\"]\n",
        );
        let names = ["a", "b", "c", "d", "e", "f", "g", "h", "i"];
        for w in names.windows(2) {
            text.push_str(&format!(
                "{}: &{} [*{p},*{p},*{p},*{p},*{p},*{p},*{p},*{p},*{p}]\n",
                w[1],
                w[1],
                p = w[0]
            ));
        }
        let e = scan(&text).unwrap_err();
        assert!(
            matches!(e.kind, PreScanErrorKind::AliasExpansion { .. }),
            "{e}"
        );
        // The same with block collections.
        let mut text = String::from("a: &a\n  - lol lol lol lol lol lol lol lol lol lol\n");
        for w in names.windows(2) {
            text.push_str(&format!("{}: &{}\n", w[1], w[1]));
            for _ in 0..10 {
                text.push_str(&format!("  - *{}\n", w[0]));
            }
        }
        let e = scan(&text).unwrap_err();
        assert!(
            matches!(e.kind, PreScanErrorKind::AliasExpansion { .. }),
            "{e}"
        );
    }

    #[test]
    fn ordinary_anchors_pass() {
        let text = "base: &b { x: 0.0, m: 1.0 }\nei: &ei 8.0e9\nstations:\n  - *b\n  - { x: 1, EI: *ei }\n  - &s\n    x: 1\n  - *s\n";
        scan(text).unwrap();
    }

    #[test]
    fn columns_count_characters() {
        let text = format!("näme: {}", "[".repeat(70));
        let e = scan(&text).unwrap_err();
        assert_eq!((e.line, e.column), (1, 7 + 63));
    }

    #[test]
    fn crlf_lines() {
        let text = "a: 1\r\nb:\r\n  - x\r\n  - y # c\r\n";
        prescan(text, &small(2)).unwrap();
        assert!(prescan(text, &small(1)).is_err());
    }
}
