//! A YAML text layer that knows no schema: where every node of a text lies (`locate`), the
//! text kept with its located structure (`original`), values as text (`scalar`), byte-exact
//! edits of maps and lists (`edit`, `items`), the alignment of an old and a new list
//! (`align`) and the layouts of new text (`write`). The patcher (`super::patch`) drives it
//! with the schema's keys from `super::registry`.

pub(crate) mod align;
pub(crate) mod edit;
mod items;
pub(crate) mod locate;
pub(crate) mod original;
pub(crate) mod scalar;
pub(crate) mod write;

pub use edit::{Edit, EditKind, Obstacle, Unsupported};
pub use locate::LocateError;
pub use original::OriginalText;
pub(crate) use scalar::Value;
pub use scalar::num;
