//! One input path for every model source: a regular file, or `-` for standard input.
//!
//! A path is looked at (`stat`) before it is opened, and anything that is not a regular file
//! is refused without opening it: a FIFO with no writer cannot block, `/dev/zero` cannot feed
//! an endless stream, a directory is named as one. Every source is read through a bound of
//! [`MAX_FILE_BYTES`]. The text then passes the [pre-scan](super::prescan()) (nesting depth,
//! anchors, aliases) before serde_yaml parses it, and the model is validated. Every error is one
//! [`LoadError`] line that names the source; numbers in it are printed in short form (the
//! schema's own messages print them with [`num`] where they are made; serde_yaml's are
//! shortened by [`short_numbers`]).
//!
//! serde_yaml is deprecated upstream: all YAML parsing is here, in the pre-scan and in the
//! patcher's locator, and all YAML writing is in the writer and the patcher, so replacing it
//! touches this module only.

use std::io::Read;
use std::path::{Path, PathBuf};

use super::error::{IoReason, LoadError, LoadProblem};
use super::field::{AeroField, Field};
use super::identity::{FileIdentity, FileKind};
use super::prescan::{Limits, prescan};
use super::registry::block::{AERO, ANALYSIS, FUSELAGE, POINT_MASSES, STATIONS, SUSPENSION};
use super::schema::Model;
use super::yaml::locate::{Kind, NodeId, locate};
use super::yaml::{OriginalText, num};

/// Largest model text accepted from any source (file or standard input), in bytes: 16 MiB.
///
/// A station line is about 70 bytes (`  - { x: 0.31, m: 0.0437, me: -0.693, Im: 126.3, EI:
/// 2.499e10, GJ: 1.749e10 }`), so a 100,000-station model is about 7 MB. The cap leaves room
/// for more than twice that: every number at full precision (about 150 bytes a line), or block
/// layout (a key per line), plus comments. It still bounds what one file can cost: serde_yaml
/// holds every event of a document in memory (a few hundred bytes each), which is a few hundred
/// MB at the cap.
pub const MAX_FILE_BYTES: usize = 16 << 20;

/// The paper's airplane (`docs/reference-cases.md` §"Swept wing on a rigid fuselage"),
/// embedded as the default model.
pub const EMBEDDED_EXAMPLE: &str = include_str!("../../models/naca_tn1747_swept.yaml");
/// The name shown for the embedded model.
pub const EMBEDDED_NAME: &str = "naca_tn1747_swept.yaml (embedded)";
/// The origin named in errors for a model read from standard input.
pub const STDIN_NAME: &str = "<stdin>";

/// Where a model's text came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    /// A file, by the path it was opened with (not resolved: a save writes through it).
    File(PathBuf),
    /// Standard input (`-`).
    Stdin,
}

impl Origin {
    /// The origin for a command-line argument: `-` is standard input.
    pub fn from_arg(path: &Path) -> Origin {
        if path.as_os_str() == "-" {
            Origin::Stdin
        } else {
            Origin::File(path.to_path_buf())
        }
    }

    /// How messages name it.
    pub fn name(&self) -> String {
        match self {
            Origin::File(p) => p.display().to_string(),
            Origin::Stdin => STDIN_NAME.into(),
        }
    }
}

/// The text of a model source, and what the file was when it was read.
#[derive(Debug, Clone)]
pub struct SourceText {
    pub origin: Origin,
    pub text: OriginalText,
    /// For a file: size, modification time and hash at the moment it was read. `None` for
    /// standard input.
    pub identity: Option<FileIdentity>,
}

/// A parsed and validated model with the text it came from (which a save patches).
#[derive(Debug, Clone)]
pub struct LoadedModel {
    pub model: Model,
    pub source: SourceText,
}

impl Model {
    /// Pre-scan, parse and validate YAML text. `origin` names the source in error messages.
    pub fn from_yaml_str(text: &str, origin: &str) -> Result<Model, LoadError> {
        let model = deserialize_model(text, origin)?;
        model.validate().map_err(|e| {
            let problem = match field_position(text, e.path) {
                Some((line, column)) => LoadProblem::InvalidAt {
                    error: e,
                    line,
                    column,
                },
                None => LoadProblem::Invalid(e),
            };
            LoadError::new(origin, problem)
        })?;
        Ok(model)
    }

    /// Read a model from a path, or from standard input when the path is `-`: regular files
    /// only (anything else is refused unopened), through the size cap, pre-scanned, parsed and
    /// validated.
    pub fn load(path: &Path) -> Result<Model, LoadError> {
        let source = read_source(path)?;
        Model::from_yaml_str(&source.text, &source.origin.name())
    }

    /// The embedded paper airplane.
    pub fn embedded_example() -> Model {
        // The embedded text is part of the binary and covered by tests; it always parses.
        match Model::from_yaml_str(EMBEDDED_EXAMPLE, EMBEDDED_NAME) {
            Ok(m) => m,
            Err(e) => unreachable!("embedded example model is invalid: {e}"),
        }
    }
}

/// Read, pre-scan, parse and validate a model, keeping the text it came from (for a save that
/// patches it, [`super::save_text`]) and the file's identity (for a save that checks nobody
/// else changed it, [`super::save()`]). The text is also located for the patcher (on a second
/// thread while serde_yaml parses it, for a large file), so that the first save does not pay
/// for it; the located structure is kept with the text (about 50 MB for 100,000 stations).
pub fn load_for_edit(path: &Path) -> Result<LoadedModel, LoadError> {
    let source = read_source(path)?;
    let name = source.origin.name();
    let model = source
        .text
        .alongside(|| Model::from_yaml_str(&source.text, &name))?;
    Ok(LoadedModel { model, source })
}

/// Read a model source's text: a regular file (refused, unopened, if it is anything else) or
/// standard input for `-`, through the size cap.
pub fn read_source(path: &Path) -> Result<SourceText, LoadError> {
    let origin = Origin::from_arg(path);
    let name = origin.name();
    let err = |p| LoadError::new(&name, p);
    match &origin {
        Origin::Stdin => {
            let bytes = read_bounded(std::io::stdin().lock(), None).map_err(err)?;
            let text = into_text(bytes).map_err(err)?;
            Ok(SourceText {
                origin,
                text: OriginalText::new(text),
                identity: None,
            })
        }
        Origin::File(p) => {
            let (bytes, modified) = read_regular_file(p, Follow::Yes).map_err(err)?;
            let identity = FileIdentity::of(&bytes, modified);
            let text = into_text(bytes).map_err(err)?;
            Ok(SourceText {
                origin,
                text: OriginalText::new(text),
                identity: Some(identity),
            })
        }
    }
}

/// Whether [`read_regular_file`] follows a symbolic link at the path itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Follow {
    Yes,
    /// A link at the path is refused (`O_NOFOLLOW`): for files the program writes itself,
    /// where a link would have been planted.
    No,
}

/// Read a regular file through the cap: `stat` first and refuse anything else unopened; open
/// without blocking (should it have been replaced by a FIFO since) and check again on the open
/// file. Returns the bytes and the modification time.
pub fn read_regular_file(
    path: &Path,
    follow: Follow,
) -> Result<(Vec<u8>, Option<std::time::SystemTime>), LoadProblem> {
    let meta = match follow {
        Follow::Yes => std::fs::metadata(path),
        Follow::No => std::fs::symlink_metadata(path),
    }
    .map_err(|e| LoadProblem::CannotOpen(IoReason::of(&e)))?;
    check_regular(&meta)?;
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        let nofollow = match follow {
            Follow::Yes => 0,
            Follow::No => libc::O_NOFOLLOW,
        };
        options.custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY | nofollow);
    }
    let file = options
        .open(path)
        .map_err(|e| LoadProblem::CannotOpen(IoReason::of(&e)))?;
    let meta = file
        .metadata()
        .map_err(|e| LoadProblem::CannotRead(IoReason::of(&e)))?;
    check_regular(&meta)?;
    let modified = meta.modified().ok();
    let bytes = read_bounded(file, Some(meta.len()))?;
    Ok((bytes, modified))
}

fn check_regular(meta: &std::fs::Metadata) -> Result<(), LoadProblem> {
    if !meta.is_file() {
        return Err(LoadProblem::NotRegular(FileKind::of(meta.file_type())));
    }
    if meta.len() > MAX_FILE_BYTES as u64 {
        return Err(LoadProblem::TooLarge {
            bytes: Some(meta.len()),
            limit: MAX_FILE_BYTES,
        });
    }
    Ok(())
}

/// Read at most the cap and one byte more; more than the cap is an error.
fn read_bounded(r: impl Read, size_hint: Option<u64>) -> Result<Vec<u8>, LoadProblem> {
    let hint = size_hint.map_or(0, |s| (s as usize).min(MAX_FILE_BYTES) + 1);
    let mut bytes = Vec::with_capacity(hint);
    r.take(MAX_FILE_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| LoadProblem::CannotRead(IoReason::of(&e)))?;
    if bytes.len() > MAX_FILE_BYTES {
        return Err(LoadProblem::TooLarge {
            bytes: None,
            limit: MAX_FILE_BYTES,
        });
    }
    Ok(bytes)
}

fn into_text(bytes: Vec<u8>) -> Result<String, LoadProblem> {
    String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        // `good` is valid UTF-8 by construction.
        let good = std::str::from_utf8(good).unwrap_or_default();
        let line = good.matches('\n').count() + 1;
        let column = good.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        LoadProblem::NotUtf8 { line, column }
    })
}

/// Pre-scan and deserialize, without the schema's value rules (a save checks with this that
/// the text it writes reads back to the model it was given).
pub fn deserialize_model(text: &str, origin: &str) -> Result<Model, LoadError> {
    if text.len() > MAX_FILE_BYTES {
        return Err(LoadError::new(
            origin,
            LoadProblem::TooLarge {
                bytes: Some(text.len() as u64),
                limit: MAX_FILE_BYTES,
            },
        ));
    }
    // A byte-order mark (Windows editors write one) is not part of the document.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let blank = text
        .lines()
        .all(|l| l.trim().is_empty() || l.trim_start().starts_with('#'));
    if blank {
        return Err(LoadError::new(origin, LoadProblem::Empty));
    }
    prescan(text, &Limits::MODEL).map_err(|e| LoadError::new(origin, LoadProblem::PreScan(e)))?;
    serde_yaml::from_str::<Model>(text).map_err(|e| {
        let location = e.location();
        LoadError::new(
            origin,
            LoadProblem::Syntax {
                message: short_numbers(&one_line(&e.to_string())),
                line: location.as_ref().map(|l| l.line()),
                column: location.as_ref().map(|l| l.column()),
            },
        )
    })
}

/// Collapse a multi-line message onto one line.
fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Longest number printed as it stands in a message; longer ones are shortened.
const LONG_NUMBER: usize = 24;

/// Rewrite every long decimal number in a message in the shortest form that reads back to the
/// same value (`1e300` rather than 301 digits); a number too long even for that (beyond the
/// range of f64) keeps its first digits and says how many there were. For messages made
/// elsewhere (serde_yaml's, which print a float in full); the library's own print numbers
/// with [`num`] where they are made.
pub fn short_numbers(msg: &str) -> String {
    let b = msg.as_bytes();
    let mut out = String::with_capacity(msg.len());
    let mut i = 0;
    let mut copied = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit))
            || (b[i] == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        let after_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if !starts || after_word {
            i += 1;
            continue;
        }
        let start = i;
        if b[i] == b'-' {
            i += 1;
        }
        while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
            i += 1;
        }
        if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
            let mut j = i + 1;
            if j < b.len() && (b[j] == b'-' || b[j] == b'+') {
                j += 1;
            }
            if j < b.len() && b[j].is_ascii_digit() {
                while j < b.len() && b[j].is_ascii_digit() {
                    j += 1;
                }
                i = j;
            }
        }
        let token = &msg[start..i];
        if token.len() > LONG_NUMBER {
            out.push_str(&msg[copied..start]);
            match token.parse::<f64>() {
                Ok(v) if v.is_finite() => out.push_str(&num(v)),
                _ => {
                    let digits = token.bytes().filter(u8::is_ascii_digit).count();
                    out.push_str(&token[..12]);
                    out.push_str(&format!("…({digits} digits)"));
                }
            }
            copied = i;
        }
    }
    out.push_str(&msg[copied..]);
    out
}

/// The 1-based line and column (in characters) of the node a field path names in a model's
/// text, or of the nearest enclosing node the text has (a field left out of a station is
/// located at its station). `None` when the text does not locate (it then did not parse).
fn field_position(text: &str, field: Field) -> Option<(usize, usize)> {
    let tree = locate(text).ok()?;
    let get = |map: NodeId, key: &str| -> Option<NodeId> {
        match &tree.nodes.get(map)?.kind {
            Kind::Map { entries, .. } => entries
                .iter()
                .find(|e| e.key(text) == key)
                .map(|e| e.value()),
            _ => None,
        }
    };
    let item = |seq: NodeId, i: usize| -> Option<NodeId> {
        match &tree.nodes.get(seq)?.kind {
            Kind::Seq { items, .. } => items.get(i).copied(),
            _ => None,
        }
    };
    let root = tree.root;
    let path: (&str, Option<usize>, Option<&str>) = match field {
        Field::Semispan => ("semispan", None, None),
        Field::SweepDeg => ("sweep_deg", None, None),
        Field::Stations => (STATIONS, None, None),
        Field::Station(i, q) => (STATIONS, Some(i), Some(q.name())),
        Field::PointMass(i, q) => (POINT_MASSES, Some(i), Some(q.name())),
        Field::Fuselage(q) => (FUSELAGE, None, Some(q.name())),
        Field::Suspension(q) => (SUSPENSION, None, Some(q.name())),
        Field::Analysis(q) | Field::Setting(q) => (ANALYSIS, None, Some(q.name())),
        Field::Aero(q) => {
            // A list's entry: the item, or the key of the item.
            let aero = get(root, AERO)?;
            let list = get(aero, q.name());
            let node = match (q, list) {
                (AeroField::ModeDamping(i), Some(l)) => item(l, i).unwrap_or(l),
                (AeroField::Condition(i, c), Some(l)) => {
                    let it = item(l, i).unwrap_or(l);
                    get(it, c.name()).unwrap_or(it)
                }
                (_, Some(l)) => l,
                (_, None) => aero,
            };
            let start = tree.nodes.get(node)?.start().min(text.len());
            let before = text.get(..start)?;
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            return Some((line, column));
        }
    };
    let mut node = get(root, path.0)?;
    if let Some(i) = path.1 {
        node = item(node, i).unwrap_or(node);
    }
    if let Some(k) = path.2 {
        node = get(node, k).unwrap_or(node);
    }
    let start = tree.nodes.get(node)?.start().min(text.len());
    let before = text.get(..start)?;
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Some((line, column))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serde_messages_are_short() {
        let base = "name: t\nsemispan: 1\nstations:\n  - { x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n  - { x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n";
        for extra in [
            "analysis:\n  bending_modes: 1e300\n",
            "analysis:\n  bending_modes: 100000000000000000000000000000000000000000000\n",
            "analysis:\n  sweep_points: -5\n",
            "analysis:\n  omega_max: -1e300\n",
            "fuselage:\n  mass: -1e-300\n",
        ] {
            let e = Model::from_yaml_str(&format!("{base}{extra}"), "w.yaml").unwrap_err();
            let msg = e.to_string();
            assert!(msg.len() < 160 && !msg.contains('\n'), "{msg}");
        }
    }

    #[test]
    fn an_endless_source_is_cut_at_the_cap() {
        // what `-` does with `< /dev/zero`
        let e = read_bounded(std::io::repeat(b'a'), None).unwrap_err();
        assert_eq!(e.to_string(), "is more than the 16 MiB a model may have");
        let ok = read_bounded(&b"name: t\n"[..], None).unwrap();
        assert_eq!(ok, b"name: t\n");
    }

    #[test]
    fn long_numbers_are_shortened() {
        let long = format!("{}", 1e300_f64);
        assert!(long.len() > 300);
        let msg = format!("x must not decrease (got {long} after 2.5)");
        assert_eq!(
            short_numbers(&msg),
            "x must not decrease (got 1e300 after 2.5)"
        );
        let tiny = format!("{}", -1.5e-200_f64);
        assert_eq!(short_numbers(&format!("got {tiny}")), "got -1.5e-200");
        // short numbers, names with digits, line numbers stay
        let msg = "stations[12].EI: must be > 0 (got -3.25) at line 3 column 40";
        assert_eq!(short_numbers(msg), msg);
        let huge = "9".repeat(400);
        let s = short_numbers(&format!("value {huge} is too big"));
        assert!(s.len() < 60, "{s}");
        assert!(s.contains("400 digits"), "{s}");
    }
}
