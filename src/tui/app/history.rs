//! Undo and redo: two stacks of changes. Generic over what a change is; the workbench stores
//! what each edit changed ([`super::types::Change`]: a path with the old and new value, an
//! inserted or deleted row, the old and new analysis settings), never a copy of the model, so
//! a thousand edits cost a few tens of kilobytes however many stations the model has.

use std::collections::VecDeque;

/// How many edits undo remembers by default.
pub const UNDO_DEPTH: usize = 1000;

/// The changes made (undo) and those undone (redo), oldest first.
#[derive(Debug, Clone)]
pub struct History<T> {
    undo: VecDeque<T>,
    redo: Vec<T>,
    depth: usize,
}

impl<T: Clone> History<T> {
    /// A history that forgets the oldest change past `depth` changes.
    pub fn new(depth: usize) -> History<T> {
        History {
            undo: VecDeque::new(),
            redo: Vec::new(),
            depth,
        }
    }

    /// A change was made. What was undone can no longer be redone.
    pub fn record(&mut self, change: T) {
        self.undo.push_back(change);
        if self.undo.len() > self.depth {
            self.undo.pop_front();
        }
        self.redo.clear();
    }

    /// Step back: the change to revert (it moves to the redo stack); `None` when there is
    /// nothing to undo.
    pub fn undo(&mut self) -> Option<T> {
        let back = self.undo.pop_back()?;
        self.redo.push(back.clone());
        Some(back)
    }

    /// Step forward again: the change undone last, to apply again.
    pub fn redo(&mut self) -> Option<T> {
        let forward = self.redo.pop()?;
        self.undo.push_back(forward.clone());
        Some(forward)
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// How many changes undo and redo hold.
    pub fn len(&self) -> (usize, usize) {
        (self.undo.len(), self.redo.len())
    }

    /// Forget everything (the document was replaced: reloaded or recovered).
    pub fn clear(&mut self) {
        self.undo.clear();
        self.redo.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undo_redo_and_depth() {
        let mut h = History::new(2);
        h.record(1);
        h.record(2);
        h.record(3);
        assert_eq!(h.undo(), Some(3));
        assert_eq!(h.undo(), Some(2));
        assert_eq!(h.undo(), None, "the oldest was forgotten");
        assert_eq!(h.redo(), Some(2));
        h.record(4);
        assert_eq!(h.redo(), None, "a new edit clears redo");
        assert_eq!(h.len(), (2, 0));
        h.clear();
        assert!(!h.can_undo());
    }
}
