//! The errors of the model: a field that breaks a rule of the schema ([`FieldError`]), a
//! source that cannot be loaded ([`LoadError`]), a text the pre-scan refuses
//! (its [`PreScanError`] is beside the pre-scan), a save that cannot be done ([`SaveError`],
//! [`SaveTextError`]). Each carries what went wrong as data,
//! and its `Display` is the one-line message people read.

use std::fmt;
use std::path::PathBuf;

use thiserror::Error;

use super::field::Field;
use super::identity::FileKind;
use super::prescan::PreScanError;
use super::yaml::num;

/// The value that broke a rule, as it is shown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A quantity of the model (shortest round-trip form, [`num`]).
    Real(f64),
    /// A count (rows, functions, points).
    Count(usize),
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(v) => f.write_str(&num(*v)),
            Value::Count(n) => write!(f, "{n}"),
        }
    }
}

/// A rule of the schema (or of the analysis settings).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// Not NaN, not infinite.
    Finite,
    /// Zero, or a normal double (not below 2.2e-308 in magnitude).
    Subnormal,
    /// Greater than zero.
    Positive,
    /// Zero or more.
    NonNegative,
    /// A finite number greater than zero.
    FinitePositive,
    /// A frequency whose square is a normal double (the determinant is evaluated at ω²).
    SquareInRange,
    /// |Λ| below 90 degrees.
    SweepBelow90,
    /// In 0..=1 (a spanwise position ξ).
    UnitInterval,
    /// Strictly between 0 and 1 (a position along the chord, as a fraction of it).
    OpenUnitInterval,
    /// Aerodynamic section data that every station needs once the model has an `aero` block.
    NeededWithAero,
    /// At most this many.
    AtMost(usize),
    /// Between these two, inclusive.
    Between(usize, usize),
    /// The station table has a root row and a tip row.
    TwoRows,
    /// The first station is at the root.
    RootAtZero,
    /// The last station is at the tip.
    TipAtOne,
    /// Not below the previous row's value.
    NotDecreasing { previous: f64 },
    /// Not above the next row's value (an edit of one row's x, named as that row).
    NotAboveNext { next: f64 },
    /// At most two rows (a step) at one x.
    AtMostTwoAtOneX,
    /// me and Im of a station without mass.
    ZeroWhereMassless,
    /// A point mass of zero mass has no me or Im either.
    MasslessPointMass,
    /// Station `Im ≥ me²/m`.
    StationInertia { min: f64 },
    /// Point mass `Im ≥ me²/mass`.
    PointMassInertia { min: f64 },
    /// Fuselage `IFP ≥ mass·e²`.
    PitchInertia { min: f64 },
    /// The model has some mass somewhere.
    SomeMass,
    /// A structural damping `g` between 0 and 1.
    DampingRange,
    /// A list that needs at least one value.
    NonEmpty,
    /// A flight condition gives an altitude or a density, one of them.
    AltitudeOrDensity,
    /// An altitude of the standard atmosphere as tabulated here: 0 to 20 km.
    AltitudeRange,
    /// An altitude needs a model in a known unit system (to give ISA's density in it).
    AltitudeNeedsUnits,
    /// A speed of sound belongs to a condition given by its density.
    SoundWithDensity,
    /// The highest speed is beyond the Mach number where the compressibility correction is
    /// refused.
    MachLimit {
        mach: f64,
        limit: f64,
        speed_of_sound: f64,
        max_speed: f64,
    },
}

/// A field that breaks a rule of the schema: `stations[2].x: x must not decrease (got 0.4
/// after 0.5)`.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{path}: {}", self.reason())]
pub struct FieldError {
    pub path: Field,
    pub rule: Rule,
    /// The offending value, where the rule has one.
    pub value: Option<Value>,
}

impl FieldError {
    pub fn new(path: Field, rule: Rule, value: Option<Value>) -> FieldError {
        FieldError { path, rule, value }
    }

    /// What is wrong, without the field's path (for a caller that names the field its own
    /// way, such as the command line with its flags).
    pub fn reason(&self) -> Reason<'_> {
        Reason(self)
    }
}

/// The message of a [`FieldError`] without its path.
pub struct Reason<'a>(&'a FieldError);

impl fmt::Display for Reason<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = self.0;
        let got = match &e.value {
            Some(v) => v.to_string(),
            None => String::new(),
        };
        match e.rule {
            Rule::Finite => write!(f, "must be a finite number (got {got})"),
            Rule::Positive => write!(f, "must be > 0 (got {got})"),
            Rule::NonNegative => write!(f, "must be >= 0 (got {got})"),
            Rule::FinitePositive => write!(f, "must be a finite number > 0 (got {got})"),
            Rule::Subnormal => write!(
                f,
                "must be 0 or at least 2.2e-308 in magnitude, where doubles keep their precision (got {got})"
            ),
            Rule::SquareInRange => write!(
                f,
                "must lie between 1e-150 and 1e150, where its square is still a double (got {got})"
            ),
            Rule::SweepBelow90 => write!(f, "|sweep| must be below 90 degrees (got {got})"),
            Rule::UnitInterval => write!(f, "must lie in 0..1 (got {got})"),
            Rule::OpenUnitInterval => write!(
                f,
                "must lie strictly between 0 and 1 (a fraction of the chord from the leading edge; got {got})"
            ),
            Rule::NeededWithAero => write!(
                f,
                "is needed on every station once the model has an aero block (chord and ea give the strip aerodynamics)"
            ),
            Rule::AtMost(max) => write!(f, "must be at most {max} (got {got})"),
            Rule::Between(lo, hi) => write!(f, "must be between {lo} and {hi} (got {got})"),
            Rule::TwoRows => write!(
                f,
                "need at least 2 rows (root x = 0 and tip x = 1), got {got}"
            ),
            Rule::RootAtZero => write!(f, "the first station must be at x = 0 (got {got})"),
            Rule::TipAtOne => write!(f, "the last station must be at x = 1 (got {got})"),
            Rule::NotDecreasing { previous } => {
                write!(f, "x must not decrease (got {got} after {})", num(previous))
            }
            Rule::NotAboveNext { next } => {
                write!(
                    f,
                    "x must not pass the next station (got {got} before {})",
                    num(next)
                )
            }
            Rule::AtMostTwoAtOneX => write!(
                f,
                "at most two rows may share one x (a step); three are at x = {got}"
            ),
            Rule::ZeroWhereMassless => write!(f, "must be 0 where m = 0 (got {got})"),
            Rule::MasslessPointMass => write!(f, "is 0, so me and Im must be 0 too"),
            Rule::StationInertia { min } => write!(
                f,
                "must be at least me^2/m = {} (the mass centre lies outside its own inertia; got {got})",
                num(min)
            ),
            Rule::PointMassInertia { min } => write!(
                f,
                "must be at least me^2/mass = {} (Im is about the EA and contains mass*e^2; got {got})",
                num(min)
            ),
            Rule::PitchInertia { min } => write!(
                f,
                "must be at least mass*e^2 = {} (inertia about the root point contains the offset of the mass centre; got {got})",
                num(min)
            ),
            Rule::SomeMass => write!(
                f,
                "the model has no mass at all: give the stations m > 0, or add point masses or a fuselage mass"
            ),
            Rule::DampingRange => write!(
                f,
                "must lie between 0 and 1 (g = 2 x the damping ratio; got {got})"
            ),
            Rule::NonEmpty => write!(f, "needs at least one value"),
            Rule::AltitudeOrDensity => write!(
                f,
                "gives either an altitude (m, ISA) or a density, exactly one of them"
            ),
            Rule::AltitudeRange => write!(
                f,
                "must lie between 0 and 20000 m, the standard atmosphere as tabulated here (got {got})"
            ),
            Rule::AltitudeNeedsUnits => write!(
                f,
                "needs the model's units to be SI, in-lb-s or ft-slug-s, to give the standard atmosphere in them"
            ),
            Rule::SoundWithDensity => write!(
                f,
                "goes with a condition's density (an altitude has its own speed of sound)"
            ),
            Rule::MachLimit {
                mach,
                limit,
                speed_of_sound,
                max_speed,
            } => write!(
                f,
                "reaches Mach {mach:.3} normal to the elastic axis at the speed of sound {}, beyond {limit}, where the Prandtl-Glauert correction is refused: at most {} (got {got})",
                num(speed_of_sound),
                num(max_speed)
            ),
        }
    }
}

/// Why a file or a stream could not be opened, read or written, as far as a user can act on it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum IoReason {
    NotFound,
    PermissionDenied,
    /// Anything else, as the system describes it (without std's `(os error N)`).
    Other(String),
}

impl IoReason {
    pub fn of(e: &std::io::Error) -> IoReason {
        match e.kind() {
            std::io::ErrorKind::NotFound => IoReason::NotFound,
            std::io::ErrorKind::PermissionDenied => IoReason::PermissionDenied,
            _ => {
                let s = e.to_string();
                IoReason::Other(match s.rfind(" (os error") {
                    Some(i) => s[..i].to_string(),
                    None => s,
                })
            }
        }
    }
}

impl fmt::Display for IoReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IoReason::NotFound => f.write_str("no such file"),
            IoReason::PermissionDenied => f.write_str("permission denied"),
            IoReason::Other(s) => f.write_str(s),
        }
    }
}

/// What is wrong with a model source.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LoadProblem {
    /// `stat` or `open` failed.
    #[error("cannot open: {0}")]
    CannotOpen(IoReason),
    /// Not a regular file (a directory, a FIFO, a device); it was not opened.
    #[error("is {0}, not a model file")]
    NotRegular(FileKind),
    /// Larger than [`MAX_FILE_BYTES`](crate::model::MAX_FILE_BYTES). `bytes` is known for
    /// files, not for standard input.
    #[error("{}", too_large(*.bytes, *.limit))]
    TooLarge { bytes: Option<u64>, limit: usize },
    /// Reading failed.
    #[error("cannot read: {0}")]
    CannotRead(IoReason),
    /// Nothing but white space and comments (an empty file, or standard input that was
    /// closed or never written).
    #[error("is empty: no model in it")]
    Empty,
    /// Not UTF-8 text.
    #[error("is not UTF-8 text (invalid byte at line {line}, column {column})")]
    NotUtf8 { line: usize, column: usize },
    /// Refused by the pre-scan (nesting depth, anchors, aliases), before the parser saw it.
    #[error("{0}")]
    PreScan(PreScanError),
    /// Not YAML of the schema: the parser's own message on one line, long numbers shortened
    /// (it names the field, the line and the column where it knows them).
    #[error("{message}")]
    Syntax {
        message: String,
        line: Option<usize>,
        column: Option<usize>,
    },
    /// YAML of the schema that breaks one of its rules.
    #[error("{0}")]
    Invalid(FieldError),
    /// The same, with where the field is in the text (1-based line and column), as the
    /// parser's own messages say it.
    #[error("{error} at line {line} column {column}")]
    InvalidAt {
        error: FieldError,
        line: usize,
        column: usize,
    },
}

fn too_large(bytes: Option<u64>, limit: usize) -> String {
    match bytes {
        Some(b) => format!(
            "is {b} bytes, more than the {} MiB a model may have",
            limit >> 20
        ),
        None => format!("is more than the {} MiB a model may have", limit >> 20),
    }
}

/// A model source that cannot be used: `wing.yaml: stations[2].x: x must not decrease ...`.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{origin}: {problem}")]
pub struct LoadError {
    /// The file name, or `<stdin>`.
    pub origin: String,
    pub problem: LoadProblem,
}

impl LoadError {
    pub fn new(origin: impl Into<String>, problem: LoadProblem) -> LoadError {
        LoadError {
            origin: origin.into(),
            problem,
        }
    }
}

/// A save that cannot be done. Displays as one line naming the path.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SaveError {
    #[error("{}: is {kind}, not a regular file: save to another name", .path.display())]
    NotRegular { path: PathBuf, kind: FileKind },
    #[error("{}: is read-only: save to another name, or make it writable", .path.display())]
    ReadOnly { path: PathBuf },
    #[error("{}: is a symbolic link to {}, which does not exist", .path.display(), .target.display())]
    DanglingSymlink { path: PathBuf, target: PathBuf },
    #[error("{}: the folder {} does not exist", .path.display(), .dir.display())]
    NoDirectory { path: PathBuf, dir: PathBuf },
    #[error("{}: names no file", .path.display())]
    NoFileName { path: PathBuf },
    #[error("{input}: ~ cannot be expanded: HOME is not set")]
    NoHome { input: String },
    #[error("{input}: ~user is not supported: write the full path")]
    TildeUser { input: String },
    /// The file could not be read to compare it with what was loaded.
    #[error("{0}")]
    Read(LoadError),
    #[error("{}: {op}: {reason}", .path.display())]
    Io {
        path: PathBuf,
        op: &'static str,
        reason: IoReason,
    },
}

/// Why a text does not read back to the model it was written for.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ReadBackError {
    /// It parses, to other values.
    #[error("it reads back to different values")]
    Differs,
    /// It does not load.
    #[error("{0}")]
    Load(LoadError),
}

/// Even the full writer's text does not read back to the model (a value YAML cannot carry,
/// such as a non-finite number).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("the model cannot be saved: its YAML does not read back to it ({0})")]
pub struct SaveTextError(pub ReadBackError);
