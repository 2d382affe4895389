//! What a model file was when it was read, to tell before a save whether another program has
//! changed it since; and what kind of thing a path names ([`FileKind`]).

use std::fmt;
use std::hash::Hasher;
use std::time::SystemTime;

/// A file's size, modification time and a hash of its content.
///
/// Two identities are the same file content when [`FileIdentity::same_content`] holds (size and
/// hash agree); the modification time is kept to show the user, and is not by itself a change:
/// a program that rewrites the same bytes (a `touch`, a checkout of the same revision) has not
/// changed the model, and overwriting it loses nothing.
///
/// The hash is std's SipHash with fixed keys ([`std::hash::DefaultHasher`]): fast, stable
/// within one build of the program, not cryptographic (a change made elsewhere is an accident
/// to catch, not an adversary to defeat). Do not store it across program versions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FileIdentity {
    /// Size in bytes.
    pub len: u64,
    /// Modification time, where the platform reports one.
    pub modified: Option<SystemTime>,
    /// Hash of the content (SipHash with fixed keys, see the type's documentation).
    pub hash: u64,
}

impl FileIdentity {
    /// The identity of `content` with the given modification time.
    pub fn of(content: &[u8], modified: Option<SystemTime>) -> FileIdentity {
        FileIdentity {
            len: content.len() as u64,
            modified,
            hash: content_hash(content),
        }
    }

    /// Whether `self` and `other` describe the same bytes.
    pub fn same_content(&self, other: &FileIdentity) -> bool {
        self.len == other.len && self.hash == other.hash
    }
}

/// A fast, non-cryptographic hash of a file's bytes.
pub fn content_hash(content: &[u8]) -> u64 {
    let mut h = std::hash::DefaultHasher::new();
    h.write(content);
    h.finish()
}

/// What kind of thing a path names, for the message that refuses it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    Regular,
    Directory,
    Symlink,
    Fifo,
    CharDevice,
    BlockDevice,
    Socket,
    Other,
}

impl FileKind {
    /// The kind of a file type (as `stat` or `lstat` reports it).
    pub fn of(t: std::fs::FileType) -> FileKind {
        #[cfg(unix)]
        {
            use std::os::unix::fs::FileTypeExt;
            if t.is_fifo() {
                return FileKind::Fifo;
            }
            if t.is_char_device() {
                return FileKind::CharDevice;
            }
            if t.is_block_device() {
                return FileKind::BlockDevice;
            }
            if t.is_socket() {
                return FileKind::Socket;
            }
        }
        if t.is_file() {
            FileKind::Regular
        } else if t.is_dir() {
            FileKind::Directory
        } else if t.is_symlink() {
            FileKind::Symlink
        } else {
            FileKind::Other
        }
    }
}

impl fmt::Display for FileKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FileKind::Regular => "a regular file",
            FileKind::Directory => "a directory",
            FileKind::Symlink => "a symbolic link",
            FileKind::Fifo => "a FIFO (named pipe)",
            FileKind::CharDevice => "a character device",
            FileKind::BlockDevice => "a block device",
            FileKind::Socket => "a socket",
            FileKind::Other => "not a regular file",
        })
    }
}
