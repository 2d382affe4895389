//! The text a model was read from (or last saved as), with its located structure.
//!
//! Locating a text (one pass of the event parser, `locate`) costs about as much as
//! parsing it with serde_yaml: some 0.35 s each for a 100,000-station model on the reference
//! machine. A save needs both, one after the other (locate the old text, patch, parse the new
//! text to check it), which would be close to a second. So the located structure is kept with
//! the text and computed while something else runs: [`crate::model::load_for_edit`] locates the file
//! while serde_yaml parses it, and [`crate::model::save_text`] locates the text it returns (the
//! original of the next save) while serde_yaml checks it. Each runs on a second thread, only
//! for texts large enough to be worth one.

use std::fmt;
use std::ops::Deref;
use std::sync::OnceLock;

use super::locate::{LocateError, Tree, locate};
use crate::model::prescan::{Limits, prescan};

/// Texts smaller than this are located when first needed, on the calling thread: a thread
/// costs more than their parse.
const PARALLEL_MIN_BYTES: usize = 256 << 10;

/// Model text, with its located structure computed at most once.
pub struct OriginalText {
    text: String,
    located: OnceLock<Result<Tree, LocateError>>,
}

impl OriginalText {
    pub fn new(text: impl Into<String>) -> OriginalText {
        OriginalText {
            text: text.into(),
            located: OnceLock::new(),
        }
    }

    /// A text with its tree already known (derived from the text it was patched from).
    pub(crate) fn located(text: String, tree: Tree) -> OriginalText {
        OriginalText {
            text,
            located: OnceLock::from(Ok(tree)),
        }
    }

    pub fn as_str(&self) -> &str {
        &self.text
    }

    pub fn into_string(self) -> String {
        self.text
    }

    /// Locate the text now, if that has not been done (safe to call from another thread; a
    /// concurrent save waits for it instead of doing it twice).
    pub fn prepare(&self) {
        let _ = self.tree();
    }

    /// Whether the text has been located.
    pub fn is_prepared(&self) -> bool {
        self.located.get().is_some()
    }

    /// The located structure. The text passes the pre-scan first: the event parser is never
    /// given a text the loader would refuse.
    pub(crate) fn tree(&self) -> &Result<Tree, LocateError> {
        self.located.get_or_init(|| {
            prescan(&self.text, &Limits::MODEL).map_err(LocateError::PreScan)?;
            locate(&self.text)
        })
    }

    /// Run `f`, locating this text on a second thread meanwhile when it is large (and a thread
    /// can be had); `f`'s result is returned once both are done.
    pub(crate) fn alongside<T>(&self, f: impl FnOnce() -> T) -> T {
        if self.text.len() < PARALLEL_MIN_BYTES || self.is_prepared() {
            return f();
        }
        std::thread::scope(|s| {
            let helper = std::thread::Builder::new()
                .name("wingmodes-locate".into())
                .spawn_scoped(s, || self.prepare());
            let out = f();
            if let Ok(h) = helper {
                // A panic in the helper leaves the text unlocated: a save locates it then.
                let _ = h.join();
            }
            out
        })
    }
}

impl Deref for OriginalText {
    type Target = str;
    fn deref(&self) -> &str {
        &self.text
    }
}

impl AsRef<str> for OriginalText {
    fn as_ref(&self) -> &str {
        &self.text
    }
}

impl AsRef<[u8]> for OriginalText {
    fn as_ref(&self) -> &[u8] {
        self.text.as_bytes()
    }
}

impl Clone for OriginalText {
    /// The text only: the copy is located again when it needs to be.
    fn clone(&self) -> OriginalText {
        OriginalText::new(self.text.clone())
    }
}

impl fmt::Debug for OriginalText {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("OriginalText")
            .field("bytes", &self.text.len())
            .field("prepared", &self.is_prepared())
            .finish()
    }
}

impl fmt::Display for OriginalText {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl PartialEq for OriginalText {
    fn eq(&self, other: &OriginalText) -> bool {
        self.text == other.text
    }
}

impl PartialEq<str> for OriginalText {
    fn eq(&self, other: &str) -> bool {
        self.text == other
    }
}

impl PartialEq<&str> for OriginalText {
    fn eq(&self, other: &&str) -> bool {
        self.text == *other
    }
}

impl PartialEq<String> for OriginalText {
    fn eq(&self, other: &String) -> bool {
        &self.text == other
    }
}

impl From<String> for OriginalText {
    fn from(text: String) -> OriginalText {
        OriginalText::new(text)
    }
}

impl From<&str> for OriginalText {
    fn from(text: &str) -> OriginalText {
        OriginalText::new(text)
    }
}
