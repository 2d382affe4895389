//! The recovery file: the workbench's unsaved edits, written where the next session on the same
//! model finds them (like an editor's swap file).
//!
//! Where: beside the model as `.NAME.wingmodes-recovery` (the model's real file, with symbolic
//! links resolved, so a link and its target share one); when that folder cannot be written,
//! and for the embedded example and standard input, in the user's state directory
//! (`$XDG_STATE_HOME/wingmodes/`, else `~/.local/state/wingmodes/`, created 0700) as
//! `NAME.HASH.wingmodes-recovery` (`HASH` of the model's full path), `embedded.wingmodes-recovery`
//! or `stdin.wingmodes-recovery`.
//!
//! What: two comment lines (whose edits, which process) and the model in the model format
//! ([`Model::to_yaml`]), so the loader reads it like any model and validates it. Written
//! atomically: a temporary file created exclusively with an unpredictable name beside it, mode
//! 0600, fsync, rename over the recovery path (a symbolic link planted there is replaced, never
//! followed), fsync of the folder. Read back only if it is a regular file of this user (opened
//! with `O_NOFOLLOW`), through the same bounded input path as a model.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use thiserror::Error;

use crate::model::{FieldError, LoadError, LoadProblem};
use crate::model::{Follow, MAX_FILE_BYTES, Model, read_regular_file};

/// An I/O error that can be cloned and compared (by its kind and message).
#[derive(Debug, Clone)]
pub struct IoFailure(pub Arc<std::io::Error>);

impl PartialEq for IoFailure {
    fn eq(&self, other: &IoFailure) -> bool {
        self.0.kind() == other.0.kind() && self.0.to_string() == other.0.to_string()
    }
}

impl std::fmt::Display for IoFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

/// Why a recovery file could not be written, removed or read back. One line, naming the file.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RecoveryError {
    /// Writing or removing this file failed.
    #[error("{}: {reason}", .path.display())]
    Io { path: PathBuf, reason: IoFailure },
    /// Every place for the file failed, each for its reason.
    #[error("{}", .0.iter().map(|e| e.to_string()).collect::<Vec<_>>().join("; "))]
    Everywhere(Vec<RecoveryError>),
    /// There is no place to write the file.
    #[error("no place to write it (HOME is not set)")]
    NoPlace,
    /// The document breaks a rule of the schema, so its text would not read back.
    #[error("the document is not valid ({0})")]
    Invalid(FieldError),
    /// The recovery file found could not be read.
    #[error("{name}: {problem}")]
    Unreadable { name: String, problem: LoadProblem },
    /// The recovery file found does not hold a valid model.
    #[error("{0}")]
    NotAModel(LoadError),
}

impl RecoveryError {
    fn io(path: &Path, e: std::io::Error) -> RecoveryError {
        RecoveryError::Io {
            path: path.to_path_buf(),
            reason: IoFailure(Arc::new(e)),
        }
    }
}

/// The end of every recovery file's name.
pub const SUFFIX: &str = ".wingmodes-recovery";

/// Whose edits a recovery file holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Subject {
    /// A model file, by the path it was opened with.
    File(PathBuf),
    /// The embedded example.
    Embedded,
    /// A model read from standard input (never offered again: the next input is another).
    Stdin,
}

/// The places a subject's recovery file may be, in order of preference.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecoveryFile {
    /// Beside the model (files only).
    beside: Option<PathBuf>,
    /// In the state directory.
    state: Option<PathBuf>,
    /// How the header names the subject.
    about: String,
    /// Offered at the next start (not for standard input).
    offered: bool,
}

/// A recovery file found at start.
#[derive(Debug, Clone)]
pub struct Found {
    pub path: PathBuf,
    /// The document it holds, validated; or why it cannot be used.
    pub model: Result<Model, RecoveryError>,
    /// "written 3 min ago by process 1234 (still running)".
    pub about: String,
}

/// The user's state directory for wingmodes: `$XDG_STATE_HOME/wingmodes` (an absolute
/// `XDG_STATE_HOME`), else `$HOME/.local/state/wingmodes`.
pub fn state_dir() -> Option<PathBuf> {
    if let Some(x) = std::env::var_os("XDG_STATE_HOME") {
        let p = PathBuf::from(x);
        if p.is_absolute() {
            return Some(p.join("wingmodes"));
        }
    }
    let home = std::env::var_os("HOME").filter(|h| !h.is_empty())?;
    Some(PathBuf::from(home).join(".local/state/wingmodes"))
}

/// FNV-1a, 64 bits: a hash that stays the same across builds and versions (names on disk).
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// The model's real path: symbolic links resolved (when it exists), absolute.
fn real_path(p: &Path) -> PathBuf {
    if let Ok(c) = fs::canonicalize(p) {
        return c;
    }
    match std::env::current_dir() {
        Ok(d) if p.is_relative() => d.join(p),
        _ => p.to_path_buf(),
    }
}

impl RecoveryFile {
    /// Where the recovery file of `subject` goes ([`state_dir`] as the state directory).
    pub fn of(subject: &Subject) -> RecoveryFile {
        RecoveryFile::of_in(subject, state_dir())
    }

    /// Where the recovery file of `subject` goes, with `state` as the state directory.
    pub fn of_in(subject: &Subject, state: Option<PathBuf>) -> RecoveryFile {
        match subject {
            Subject::File(p) => {
                let real = real_path(p);
                let name = real
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "model".into());
                let beside = real.parent().map(|d| d.join(format!(".{name}{SUFFIX}")));
                let hash = {
                    #[cfg(unix)]
                    {
                        use std::os::unix::ffi::OsStrExt;
                        fnv1a(real.as_os_str().as_bytes())
                    }
                    #[cfg(not(unix))]
                    {
                        fnv1a(real.to_string_lossy().as_bytes())
                    }
                };
                RecoveryFile {
                    beside,
                    state: state.map(|d| d.join(format!("{name}.{hash:016x}{SUFFIX}"))),
                    about: real.display().to_string(),
                    offered: true,
                }
            }
            Subject::Embedded => RecoveryFile {
                beside: None,
                state: state.map(|d| d.join(format!("embedded{SUFFIX}"))),
                about: "the embedded example".into(),
                offered: true,
            },
            Subject::Stdin => RecoveryFile {
                beside: None,
                state: state.map(|d| d.join(format!("stdin{SUFFIX}"))),
                about: "a model read from standard input".into(),
                offered: false,
            },
        }
    }

    /// Every place it may be, preferred first.
    pub fn places(&self) -> impl Iterator<Item = &Path> {
        self.beside
            .iter()
            .chain(self.state.iter())
            .map(|p| p.as_path())
    }

    /// A recovery file left by an earlier session, if one is there (the newest).
    pub fn find(&self) -> Option<Found> {
        self.find_all().into_iter().next()
    }

    /// Every recovery file of this subject, newest first: in each place, the usual name and
    /// the names with a process id after it (`….wingmodes-recovery.4242`, written by a second
    /// session on the model while the first held the usual one). Links, other users' files,
    /// and anything not a regular file are not offered.
    pub fn find_all(&self) -> Vec<Found> {
        if !self.offered {
            return Vec::new();
        }
        let mut all: Vec<(std::time::SystemTime, PathBuf)> = Vec::new();
        for p in self.places() {
            for path in named_like(p) {
                let Ok(meta) = fs::symlink_metadata(&path) else {
                    continue;
                };
                if !meta.file_type().is_file() || !owned_by_me(&meta) {
                    continue;
                }
                if all.iter().any(|(_, q)| *q == path) {
                    continue;
                }
                all.push((meta.modified().unwrap_or(std::time::UNIX_EPOCH), path));
            }
        }
        all.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
        all.into_iter().map(|(_, p)| read(&p)).collect()
    }

    /// Remove one recovery file (a link there is removed itself), unless another running
    /// workbench wrote it.
    pub fn remove_file(&self, path: &Path) -> Result<(), RecoveryError> {
        if held_by_another(path).is_some() {
            return Ok(());
        }
        match fs::remove_file(path) {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
            Err(e) => Err(RecoveryError::io(path, e)),
        }
    }

    /// Write the document's recovery text: beside the model, or in the state directory when
    /// that fails. A place whose file another running workbench wrote (two sessions on one
    /// model) is left to it; when both are, the text goes to this process's own name beside
    /// the first place (`….wingmodes-recovery.PID`), which reopening does not offer but the
    /// exit line names. Returns where it went.
    pub fn write(&self, model: &Model) -> Result<PathBuf, RecoveryError> {
        let text = self.text(model);
        let mut errors = Vec::new();
        let mut held = Vec::new();
        for place in self.places() {
            if let Some(pid) = held_by_another(place) {
                held.push(pid);
                continue;
            }
            match write_atomically(place, &text) {
                Ok(()) => return Ok(place.to_path_buf()),
                Err(e) => errors.push(RecoveryError::io(place, e)),
            }
        }
        if !held.is_empty()
            && let Some(own) = self.own_place()
        {
            match write_atomically(&own, &text) {
                Ok(()) => return Ok(own),
                Err(e) => errors.push(RecoveryError::io(&own, e)),
            }
        }
        if errors.is_empty() {
            return Err(RecoveryError::NoPlace);
        }
        Err(RecoveryError::Everywhere(errors))
    }

    /// This process's own name for the recovery file, used when another running workbench
    /// holds the usual places.
    fn own_place(&self) -> Option<PathBuf> {
        let first = self.places().next()?;
        let mut name = first.file_name()?.to_os_string();
        name.push(format!(".{}", std::process::id()));
        Some(first.with_file_name(name))
    }

    /// Remove this subject's recovery files (in every place; a link there is removed itself),
    /// except one that another running workbench wrote.
    pub fn remove(&self) -> Result<(), RecoveryError> {
        let mut errors = Vec::new();
        for p in self.places().map(Path::to_path_buf).chain(self.own_place()) {
            if held_by_another(&p).is_some() {
                continue;
            }
            match fs::remove_file(&p) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => errors.push(RecoveryError::io(&p, e)),
            }
        }
        if errors.is_empty() {
            Ok(())
        } else {
            Err(RecoveryError::Everywhere(errors))
        }
    }

    /// The file's text: a header, then the model.
    fn text(&self, model: &Model) -> String {
        let about = self.about.replace(['\n', '\r'], " ");
        format!(
            "# wingmodes recovery file: unsaved edits of {about} (pid {}).\n# Open the model in wingmodes to recover, compare or discard them. It is a model file.\n{}",
            std::process::id(),
            model.to_yaml()
        )
    }
}

/// The place itself and the files beside it named like it with a process id after it.
fn named_like(place: &Path) -> Vec<PathBuf> {
    let mut out = vec![place.to_path_buf()];
    let (Some(dir), Some(name)) = (place.parent(), place.file_name()) else {
        return out;
    };
    let prefix = format!("{}.", name.to_string_lossy());
    if let Ok(entries) = fs::read_dir(dir) {
        for e in entries.flatten() {
            let n = e.file_name().to_string_lossy().into_owned();
            if let Some(pid) = n.strip_prefix(&prefix)
                && !pid.is_empty()
                && pid.bytes().all(|b| b.is_ascii_digit())
            {
                out.push(e.path());
            }
        }
    }
    out
}

#[cfg(unix)]
fn owned_by_me(meta: &fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    // SAFETY: geteuid has no preconditions and cannot fail.
    meta.uid() == unsafe { libc::geteuid() }
}

#[cfg(not(unix))]
fn owned_by_me(_: &fs::Metadata) -> bool {
    true
}

/// Read a recovery file (not through a link), validate it, and describe it.
pub fn read(path: &Path) -> Found {
    let name = path.display().to_string();
    let (model, about) = match read_regular_file(path, Follow::No) {
        Err(problem) => (
            Err(RecoveryError::Unreadable { name, problem }),
            String::new(),
        ),
        Ok((bytes, modified)) => {
            let text = String::from_utf8_lossy(&bytes);
            let about = describe(&text, modified);
            (
                Model::from_yaml_str(&text, &name).map_err(RecoveryError::NotAModel),
                about,
            )
        }
    };
    Found {
        path: path.to_path_buf(),
        model,
        about,
    }
}

/// The process id in a recovery file's header (its first line), read without following a
/// link and without reading more than the line.
fn header_pid(path: &Path) -> Option<u32> {
    use std::io::Read;
    let meta = fs::symlink_metadata(path).ok()?;
    if !meta.file_type().is_file() {
        return None;
    }
    let mut head = Vec::with_capacity(512);
    fs::File::open(path)
        .ok()?
        .take(512)
        .read_to_end(&mut head)
        .ok()?;
    pid_of_header(&String::from_utf8_lossy(&head))
}

fn pid_of_header(text: &str) -> Option<u32> {
    text.lines()
        .next()
        .and_then(|l| l.rsplit_once("(pid "))
        .and_then(|(_, r)| r.split(')').next())
        .and_then(|p| p.parse::<u32>().ok())
}

/// The process id of another running workbench whose recovery file is at `path`.
fn held_by_another(path: &Path) -> Option<u32> {
    header_pid(path).filter(|&pid| pid != std::process::id() && alive(pid))
}

/// Whether the recovery file at `path` was written by this process.
pub fn is_mine(path: &Path) -> bool {
    header_pid(path) == Some(std::process::id())
}

/// "written 3 min ago by process 1234, which is still running".
fn describe(text: &str, modified: Option<std::time::SystemTime>) -> String {
    let ago = modified
        .and_then(|t| t.elapsed().ok())
        .map(|d| {
            format!(
                "written {} ago",
                crate::tui::format::short_duration(d.as_secs())
            )
        })
        .unwrap_or_else(|| "written at an unknown time".into());
    match pid_of_header(text) {
        Some(pid) if pid != std::process::id() && alive(pid) => {
            format!("{ago} by process {pid}, which is still running (another workbench?)")
        }
        Some(pid) => format!("{ago} by process {pid}"),
        None => ago,
    }
}

#[cfg(unix)]
fn alive(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else {
        return false;
    };
    // SAFETY: kill with signal 0 only checks whether the process exists.
    unsafe { libc::kill(pid, 0) == 0 }
}

#[cfg(not(unix))]
fn alive(_: u32) -> bool {
    false
}

/// Write `text` to `path` atomically without following anything planted at `path`.
fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    if text.len() > MAX_FILE_BYTES {
        return Err(std::io::Error::other(
            "the model is larger than a model file may be",
        ));
    }
    let (Some(dir), Some(name)) = (path.parent(), path.file_name()) else {
        return Err(std::io::Error::other("not a file path"));
    };
    if !dir.is_dir() {
        let mut b = fs::DirBuilder::new();
        b.recursive(true);
        #[cfg(unix)]
        {
            use std::os::unix::fs::DirBuilderExt;
            b.mode(0o700);
        }
        b.create(dir)?;
    }
    let prefix = format!("{}.", name.to_string_lossy());
    // tempfile creates the file with O_CREAT | O_EXCL, mode 0600, under a random name.
    let mut tmp = tempfile::Builder::new()
        .prefix(&prefix)
        .suffix(".tmp")
        .rand_bytes(12)
        .tempfile_in(dir)?;
    tmp.write_all(text.as_bytes())?;
    tmp.as_file().sync_all()?;
    // rename(2) replaces whatever name is at `path` (a planted link included) and follows
    // nothing.
    tmp.persist(path).map_err(|e| e.error)?;
    if let Ok(d) = fs::File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_recovery_error_is_one_line_naming_each_place() {
        let denied = |p: &str| {
            RecoveryError::io(
                Path::new(p),
                std::io::Error::new(std::io::ErrorKind::PermissionDenied, "permission denied"),
            )
        };
        assert_eq!(
            denied("/a/.w.yaml").to_string(),
            "/a/.w.yaml: permission denied"
        );
        let both = RecoveryError::Everywhere(vec![denied("/a/x"), denied("/s/y")]);
        assert_eq!(
            both.to_string(),
            "/a/x: permission denied; /s/y: permission denied"
        );
        assert_eq!(
            RecoveryError::NoPlace.to_string(),
            "no place to write it (HOME is not set)"
        );
        // Compared by kind and message: a clone is equal, another reason is not.
        assert_eq!(both.clone(), both);
        assert_ne!(denied("/a/x"), RecoveryError::NoPlace);
        let other = RecoveryError::io(Path::new("/a/x"), std::io::Error::other("disk full"));
        assert_ne!(denied("/a/x"), other);
    }

    #[test]
    fn the_hash_is_stable() {
        // FNV-1a test vectors.
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn the_pid_of_the_header_is_read() {
        let s = describe(
            "# wingmodes recovery file: unsaved edits of x (pid 1).\n",
            None,
        );
        assert!(s.contains("process 1"), "{s}");
    }
}
