//! Saving through the path the user opened, atomically.
//!
//! [`save`] resolves symbolic links and writes the file they lead to (the link stays a link);
//! refuses anything that is not a regular file (a device, a FIFO, a directory) and a read-only
//! file, each with one line; compares the file with the identity recorded when it was loaded,
//! so that a change made by another program is reported ([`SaveOutcome::ChangedOnDisk`])
//! instead of overwritten; then writes a temporary file created exclusively, with an
//! unpredictable name, in the target's directory (`tempfile`: `O_CREAT|O_EXCL`, so a symlink
//! planted at any name is never followed), fsyncs it, gives it the target's permissions (and
//! owner and group where the process may), renames it over the target and fsyncs the
//! directory. A failure at any step leaves the old file as it was and no temporary file behind.
//!
//! Not kept: extended attributes and ACLs, and hard links (the other names of a hard-linked
//! file keep the old content, as with every editor that saves by rename).
//!
//! Save-as: [`expand_tilde`] expands `~` and `~/…` from `$HOME`, and [`save_as_target`] says
//! whether the chosen path already exists, so that the caller can ask before overwriting it
//! ([`Expect::New`] makes the save itself refuse to replace a file that appeared meanwhile).

use std::fs::{self, Metadata};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use super::error::{IoReason, LoadError, SaveError};
use super::identity::{FileIdentity, FileKind};
use super::load::{Follow, MAX_FILE_BYTES, read_regular_file};

/// What the caller expects to find at the path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Expect<'a> {
    /// The file as it was loaded: if it has changed since, nothing is written and the
    /// outcome is [`SaveOutcome::ChangedOnDisk`].
    Unchanged(&'a FileIdentity),
    /// Whatever is there (the user chose to overwrite).
    Overwrite,
    /// Nothing: a file that exists is not replaced, the outcome is [`SaveOutcome::Exists`].
    New,
}

/// What a save did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SaveOutcome {
    /// Written.
    Saved(Saved),
    /// Not written: the file is not what was loaded.
    ChangedOnDisk(ChangedOnDisk),
    /// Not written: [`Expect::New`] and the path exists.
    Exists(PathBuf),
}

/// A completed save.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Saved {
    /// The file written: the path with its symbolic links resolved.
    pub target: PathBuf,
    /// The new file's identity: expect it at the next save.
    pub identity: FileIdentity,
}

/// The file changed (or went away) after it was loaded.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChangedOnDisk {
    /// The path as given.
    pub path: PathBuf,
    /// What was loaded.
    pub expected: FileIdentity,
    /// What is there now; `None` when the file no longer exists.
    pub now: Option<DiskState>,
}

/// Size and modification time of a file on disk.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DiskState {
    pub len: u64,
    pub modified: Option<SystemTime>,
}

fn io(path: &Path, op: &'static str, e: &std::io::Error) -> SaveError {
    SaveError::Io {
        path: path.to_path_buf(),
        op,
        reason: IoReason::of(e),
    }
}

/// The file a save writes.
struct Target {
    /// The path with its symbolic links resolved.
    path: PathBuf,
    dir: PathBuf,
    file_name: String,
    /// Its metadata, when it exists.
    existing: Option<Metadata>,
}

/// Resolve `path` to the file a save would write, refusing what cannot be written.
fn resolve(path: &Path) -> Result<Target, SaveError> {
    match fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            // A new file, in an existing directory.
            let Some(name) = path.file_name() else {
                return Err(SaveError::NoFileName {
                    path: path.to_path_buf(),
                });
            };
            let parent = match path.parent() {
                Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
                _ => PathBuf::from("."),
            };
            let dir = fs::canonicalize(&parent).map_err(|_| SaveError::NoDirectory {
                path: path.to_path_buf(),
                dir: parent.clone(),
            })?;
            if !dir.is_dir() {
                return Err(SaveError::NoDirectory {
                    path: path.to_path_buf(),
                    dir: parent,
                });
            }
            Ok(Target {
                path: dir.join(name),
                dir,
                file_name: name.to_string_lossy().into_owned(),
                existing: None,
            })
        }
        Err(e) => Err(io(path, "cannot look at it", &e)),
        Ok(lmeta) => {
            let resolved = match fs::canonicalize(path) {
                Ok(p) => p,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound && lmeta.is_symlink() => {
                    return Err(SaveError::DanglingSymlink {
                        path: path.to_path_buf(),
                        target: fs::read_link(path).unwrap_or_default(),
                    });
                }
                Err(e) => return Err(io(path, "cannot resolve it", &e)),
            };
            let meta = fs::metadata(&resolved).map_err(|e| io(path, "cannot look at it", &e))?;
            if !meta.is_file() {
                return Err(SaveError::NotRegular {
                    path: path.to_path_buf(),
                    kind: FileKind::of(meta.file_type()),
                });
            }
            let (Some(dir), Some(name)) = (resolved.parent(), resolved.file_name()) else {
                return Err(SaveError::NoFileName {
                    path: path.to_path_buf(),
                });
            };
            Ok(Target {
                dir: dir.to_path_buf(),
                file_name: name.to_string_lossy().into_owned(),
                path: resolved.clone(),
                existing: Some(meta),
            })
        }
    }
}

/// Refuse a file that this process may not write. A file with no write permission bit at all
/// is refused even for root, who could write it: write protection is the user's word.
fn check_writable(path: &Path, target: &Path, meta: &Metadata) -> Result<(), SaveError> {
    let read_only = SaveError::ReadOnly {
        path: path.to_path_buf(),
    };
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        use std::os::unix::fs::PermissionsExt;
        if meta.permissions().mode() & 0o222 == 0 {
            return Err(read_only);
        }
        let c = std::ffi::CString::new(target.as_os_str().as_bytes()).map_err(|_| {
            SaveError::NoFileName {
                path: path.to_path_buf(),
            }
        })?;
        // SAFETY: `c` is a valid NUL-terminated path that outlives the call.
        if unsafe { libc::access(c.as_ptr(), libc::W_OK) } != 0 {
            let e = std::io::Error::last_os_error();
            return Err(match e.kind() {
                std::io::ErrorKind::PermissionDenied => read_only,
                _ if e.raw_os_error() == Some(libc::EROFS) => read_only,
                _ => io(path, "cannot write it", &e),
            });
        }
    }
    #[cfg(not(unix))]
    {
        let _ = target;
        if meta.permissions().readonly() {
            return Err(read_only);
        }
    }
    Ok(())
}

/// What is on disk at `target` now, and whether it is the content `expected` describes.
fn compare(
    path: &Path,
    target: &Path,
    meta: &Metadata,
    expected: &FileIdentity,
) -> Result<Option<DiskState>, SaveError> {
    let state = DiskState {
        len: meta.len(),
        modified: meta.modified().ok(),
    };
    if meta.len() != expected.len || meta.len() > MAX_FILE_BYTES as u64 {
        return Ok(Some(state));
    }
    let (bytes, modified) = read_regular_file(target, Follow::Yes)
        .map_err(|p| SaveError::Read(LoadError::new(path.display().to_string(), p)))?;
    let now = FileIdentity::of(&bytes, modified);
    if now.same_content(expected) {
        Ok(None)
    } else {
        Ok(Some(DiskState {
            len: now.len,
            modified: now.modified,
        }))
    }
}

/// Write `text` to `path` atomically, through symbolic links, keeping the file's permissions
/// and (where allowed) its owner and group. See the module documentation for every step.
pub fn save(path: &Path, text: &str, expect: Expect) -> Result<SaveOutcome, SaveError> {
    let target = resolve(path)?;
    match (&expect, &target.existing) {
        (Expect::New, Some(_)) => return Ok(SaveOutcome::Exists(path.to_path_buf())),
        (Expect::Unchanged(expected), None) => {
            return Ok(SaveOutcome::ChangedOnDisk(ChangedOnDisk {
                path: path.to_path_buf(),
                expected: **expected,
                now: None,
            }));
        }
        (Expect::Unchanged(expected), Some(meta)) => {
            if let Some(now) = compare(path, &target.path, meta, expected)? {
                return Ok(SaveOutcome::ChangedOnDisk(ChangedOnDisk {
                    path: path.to_path_buf(),
                    expected: **expected,
                    now: Some(now),
                }));
            }
        }
        _ => {}
    }
    if let Some(meta) = &target.existing {
        check_writable(path, &target.path, meta)?;
    }
    write_atomically(path, &target, text, expect == Expect::New)
}

fn write_atomically(
    path: &Path,
    target: &Target,
    text: &str,
    no_clobber: bool,
) -> Result<SaveOutcome, SaveError> {
    let mut builder = tempfile::Builder::new();
    let prefix = format!(".{}.", target.file_name);
    builder.prefix(&prefix).suffix(".tmp").rand_bytes(12);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // A new file gets the usual 0666 less the umask (the kernel applies it at creation);
        // an existing file's mode is set exactly below.
        if target.existing.is_none() {
            builder.permissions(fs::Permissions::from_mode(0o666));
        }
    }
    let mut tmp = builder
        .tempfile_in(&target.dir)
        .map_err(|e| io(path, "cannot create a temporary file beside it", &e))?;
    if let Some(meta) = &target.existing {
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            let file = tmp.as_file();
            let tmeta = file
                .metadata()
                .map_err(|e| io(path, "cannot look at the temporary file", &e))?;
            if tmeta.uid() != meta.uid() || tmeta.gid() != meta.gid() {
                // Allowed for root, and for a group the user belongs to; otherwise the file
                // becomes the user's, as with any editor.
                match std::os::unix::fs::fchown(file, Some(meta.uid()), Some(meta.gid())) {
                    Ok(()) => {}
                    Err(_) => {
                        let _ = std::os::unix::fs::fchown(file, None, Some(meta.gid()));
                    }
                }
            }
        }
        // After chown, which may clear the set-id bits.
        tmp.as_file()
            .set_permissions(meta.permissions())
            .map_err(|e| io(path, "cannot set the permissions", &e))?;
    }
    tmp.write_all(text.as_bytes())
        .map_err(|e| io(path, "cannot write", &e))?;
    tmp.as_file()
        .sync_all()
        .map_err(|e| io(path, "cannot flush to disk", &e))?;
    let persisted = if no_clobber {
        tmp.persist_noclobber(&target.path)
    } else {
        tmp.persist(&target.path)
    };
    let file = match persisted {
        Ok(f) => f,
        Err(e) if no_clobber && e.error.kind() == std::io::ErrorKind::AlreadyExists => {
            return Ok(SaveOutcome::Exists(path.to_path_buf()));
        }
        Err(e) => return Err(io(path, "cannot replace it", &e.error)),
    };
    // The rename is durable once the directory is. Some file systems cannot fsync a
    // directory; the file is saved all the same.
    if let Ok(d) = fs::File::open(&target.dir) {
        let _ = d.sync_all();
    }
    let modified = file.metadata().ok().and_then(|m| m.modified().ok());
    Ok(SaveOutcome::Saved(Saved {
        target: target.path.clone(),
        identity: FileIdentity::of(text.as_bytes(), modified),
    }))
}

/// Expand a leading `~` or `~/` from `$HOME`; any other path is returned as it is.
pub fn expand_tilde(input: &str) -> Result<PathBuf, SaveError> {
    let Some(rest) = input.strip_prefix('~') else {
        return Ok(PathBuf::from(input));
    };
    if !(rest.is_empty() || rest.starts_with('/')) {
        return Err(SaveError::TildeUser {
            input: input.to_string(),
        });
    }
    let home = match std::env::var_os("HOME") {
        Some(h) if !h.is_empty() => PathBuf::from(h),
        _ => {
            return Err(SaveError::NoHome {
                input: input.to_string(),
            });
        }
    };
    let rest = rest.trim_start_matches('/');
    Ok(if rest.is_empty() {
        home
    } else {
        home.join(rest)
    })
}

/// A save-as destination, with `~` expanded.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SaveAsTarget {
    pub path: PathBuf,
    /// A regular file (or a link to one) is there already: ask before overwriting it, then
    /// save with [`Expect::Overwrite`]; otherwise save with [`Expect::New`].
    pub exists: bool,
}

/// Where a save-as would write `input`, refusing what it could not write (a directory, a
/// device, a link to nowhere, a missing folder).
pub fn save_as_target(input: &str) -> Result<SaveAsTarget, SaveError> {
    let path = expand_tilde(input)?;
    let target = resolve(&path)?;
    Ok(SaveAsTarget {
        exists: target.existing.is_some(),
        path,
    })
}
