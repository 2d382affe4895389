//! Edits to the items of a block list: an item deleted with its lines, an item inserted as a
//! copy of its neighbour's lines with the values substituted, a list emptied or an empty one
//! filled. Nothing here knows the schema.

use saphyr_parser::ScalarStyle;

use super::edit::{EditKind, Editor, ItemFields, Obstacle, Place, Plan, unsupported};
use super::locate::{Kind, NodeId};

impl Editor<'_> {
    /// Every item of the top-level list `path` deleted: it becomes `[]`.
    pub(crate) fn empty_list(&mut self, seq: NodeId, path: &str, old_len: usize) -> Plan<()> {
        let n = &self.tree.nodes[seq];
        if self.is_flow(seq) {
            self.patched.insert(seq);
            self.replace(n.start(), n.end(), "[]".into());
        } else {
            let Some((_, e)) = self.entry(self.tree.root, path) else {
                return unsupported(path, Obstacle::NotFound);
            };
            let colon = match self.text[e.key_end()..].find(':') {
                Some(i) => e.key_end() + i,
                None => return unsupported(path, Obstacle::NoColon),
            };
            if self.line_end(colon) >= n.props_start() {
                return unsupported(path, Obstacle::ListOnKeyLine);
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

    /// The empty top-level list `path` (`point_masses: []`) gains `items` (one line each,
    /// flow maps): they go on their own lines after the key, their `-` indented `dash` columns
    /// further than the key.
    pub(crate) fn fill_empty_list(
        &mut self,
        seq: NodeId,
        path: &str,
        dash: usize,
        items: &[String],
    ) -> Plan<()> {
        let n = &self.tree.nodes[seq];
        if !self.is_flow(seq) || self.items(seq).is_some_and(|i| !i.is_empty()) {
            return unsupported(path, Obstacle::NotAnEmptyFlowList);
        }
        let Some((_, e)) = self.entry(self.tree.root, path) else {
            return unsupported(path, Obstacle::NotFound);
        };
        if !self.only_spaces_before(e.key_start()) {
            return unsupported(path, Obstacle::KeyNotAtLineStart);
        }
        let colon = match self.text[e.key_end()..n.props_start()].find(':') {
            Some(i) => e.key_end() + i,
            None => return unsupported(path, Obstacle::NoColon),
        };
        // `point_masses: []   # none yet` becomes `point_masses:   # none yet`.
        self.patched.insert(seq);
        self.replace(colon + 1, n.end(), String::new());
        let dash = " ".repeat(self.col(e.key_start()) + dash);
        let nl = self.nl;
        let lines: String = items.iter().map(|i| format!("{dash}- {i}{nl}")).collect();
        let at = self.after_line(n.end());
        self.insert_lines(at, lines);
        for i in 0..items.len() {
            self.edit(format!("{path}[{i}]"), EditKind::Inserted);
        }
        Ok(())
    }

    /// The `-` of a block list item, and check that the item has its lines to itself.
    pub(crate) fn item_lines(&self, seq: NodeId, index: usize, path: &str) -> Plan<(usize, usize)> {
        let Some(items) = self.items(seq) else {
            return unsupported(path, Obstacle::NotAList);
        };
        if self.is_flow(seq) {
            return unsupported(path, Obstacle::FlowList);
        }
        let n = &self.tree.nodes[items[index]];
        let mut i = n.props_start();
        while i > 0 && matches!(self.b[i - 1], b' ' | b'\t' | b'\n' | b'\r') {
            i -= 1;
        }
        if i == 0 || self.b[i - 1] != b'-' || !self.only_spaces_before(i - 1) {
            return unsupported(path, Obstacle::ItemWithoutDash);
        }
        let dash = i - 1;
        let rest = &self.text[n.end()..self.line_end(n.end())];
        let rest = rest.trim_start_matches([' ', '\t']);
        if !(rest.is_empty() || rest.starts_with('#')) {
            return unsupported(path, Obstacle::ItemSharesLastLine);
        }
        Ok((self.line_start(dash), self.after_line(n.end())))
    }

    pub(crate) fn delete_item(&mut self, seq: NodeId, index: usize, path: &str) -> Plan<()> {
        let p = format!("{path}[{index}]");
        let (start, end) = self.item_lines(seq, index, &p)?;
        // Anchored values inside: their aliases elsewhere get the value written out.
        let item = self.items(seq).map(|i| i[index]);
        if let Some(item) = item {
            if self.tree.nodes[item].anchor() != 0 && self.is_aliased(item) {
                return unsupported(&p, Obstacle::AliasedDeletedItem);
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
    pub(crate) fn insert_item(
        &mut self,
        seq: NodeId,
        place: Place,
        fields: &ItemFields,
        path: &str,
    ) -> Plan<()> {
        let items = self.items(seq).unwrap_or(&[]);
        let neighbour = match place {
            Place::After(o) | Place::Before(o) => o,
        };
        let (start, end) = self.item_lines(seq, neighbour, path)?;
        let item = items[neighbour];
        if self.entries(item).is_none() {
            return unsupported(path, Obstacle::NeighbourNotAMapping);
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

    pub(crate) fn copy_item(
        &self,
        item: NodeId,
        start: usize,
        end: usize,
        fields: &ItemFields,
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
                return unsupported(path, Obstacle::NeighbourHoldsCollection);
            }
        }
        let mut last_end = entries.last().map(|e| self.tree.nodes[e.value()].end());
        for (key, value, optional) in fields {
            let found = entries.iter().find(|e| e.key(self.text) == *key);
            let value = match (found, value) {
                (None, None) => continue,
                (Some(_), None) => {
                    return unsupported(path, Obstacle::NeighbourHasExtraKey);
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
                        return unsupported(path, Obstacle::NeighbourHoldsBlockScalar);
                    }
                    if v.props_start() < v.start() {
                        local.push((v.props_start(), v.start(), String::new()));
                    }
                    local.push((v.start(), v.end(), value.render(style)));
                }
                None if *optional && value.is_default() => {}
                None => {
                    let text = value.render(None);
                    if flow {
                        let at = last_end.unwrap_or(node.start() + 1);
                        local.push((at, at, format!(", {key}: {text}")));
                        last_end = Some(at);
                    } else {
                        let Some(first) = entries.first() else {
                            return unsupported(path, Obstacle::EmptyNeighbour);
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
                return unsupported(path, Obstacle::OverlapInCopy);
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
