//! Error types of the library. Each carries what went wrong as data — which field, which rule,
//! which value; which case, coupling and term counts — and its `Display` is the one-line message
//! people read. The command line and the workbench show them at their edge (the command line
//! renames setting fields to its flags, see `src/cli/mod.rs`).

use std::fmt;
use std::path::PathBuf;

use thiserror::Error;

use crate::model::{BasisKind, Case, Coupling, Field, FileKind, num};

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

/// Why the pre-scan refused a text, and where (1-based line and column, in characters).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("line {line}, column {column}: {kind}")]
pub struct PreScanError {
    pub line: usize,
    pub column: usize,
    pub kind: PreScanErrorKind,
}

/// The limit of the pre-scan ([`crate::model::Limits`]) a text broke.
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

/// Even the full writer's text does not read back to the model (a value YAML cannot carry,
/// such as a non-finite number).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("the model cannot be saved: its YAML does not read back to it ({0})")]
pub struct SaveTextError(pub String);

/// A valid model that cannot be solved with the chosen analysis settings.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolveError {
    /// A setting out of range (a term count above the basis limit).
    #[error("{0}")]
    Settings(FieldError),
    /// Torsion alone in a case where, on a swept wing, twist moves the root slope.
    #[error(
        "torsion-only {case} analysis needs sweep_deg = 0: on a swept wing the root twist b0 moves the root slope (a0bar = -L tan(sweep) b0), so twist cannot be separated from bending"
    )]
    NeedsUnswept { case: Case, coupling: Coupling },
    /// The case, coupling and term counts leave no generalized coordinate.
    #[error(
        "the {case} {coupling} analysis with {bending} bending and {torsion} torsion functions leaves no coordinate: keep at least one cantilever function"
    )]
    NoCoordinate {
        case: Case,
        coupling: Coupling,
        bending: usize,
        torsion: usize,
    },
    /// No mass acts on any kept coordinate.
    #[error("no mass acts on the kept coordinates: the mass matrix is zero")]
    NoMass,
    /// A rigid-body motion carries no mass (no wing, point or fuselage inertia moves with it),
    /// so its frequency is undefined.
    #[error(
        "{motion} is a rigid-body motion without mass (no wing, point-mass or fuselage inertia moves with it): give it inertia, or choose the cantilever case"
    )]
    MasslessRigidMotion { motion: RigidMotion },
    /// The elastic coordinates' stiffness is not positive definite: some combination of the
    /// functions strains nothing (they are dependent to rounding).
    #[error(
        "the {basis} basis with {bending} bending and {torsion} torsion functions is dependent to rounding (a combination strains nothing): keep fewer cantilever functions (--bending-modes, --torsion-modes; [ ] and {{ }} in the workbench) or change the basis (--basis; e in the workbench)"
    )]
    DependentFunctions {
        basis: BasisKind,
        bending: usize,
        torsion: usize,
    },
    /// A number the solution needs is not finite (an overflow or a NaN from the model's
    /// magnitudes).
    #[error(
        "{0} is not finite in double precision: the model's magnitudes (units, semispan) overflow it"
    )]
    NotFinite(Quantity),
    /// The symmetric eigensolver did not converge (a numerical failure).
    #[error("the symmetric eigensolver did not converge")]
    NoConvergence,
}

/// A rigid-body motion of the airplane, as an error names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RigidMotion {
    /// Vertical translation (`a0`).
    Heave,
    /// Pitch of the fuselage with the root twist (`b0`, and the root slope it moves).
    Pitch,
    /// Roll of the fuselage with the root slope (`ā0`, and the root twist it moves).
    Roll,
    /// A combination of heave and pitch.
    HeaveAndPitch,
    /// The combination of heave and pitch the suspension spring does not restrain.
    FreeOfSpring,
}

impl fmt::Display for RigidMotion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            RigidMotion::Heave => "heave",
            RigidMotion::Pitch => "pitch",
            RigidMotion::Roll => "roll",
            RigidMotion::HeaveAndPitch => "a combination of heave and pitch",
            RigidMotion::FreeOfSpring => {
                "the combination of heave and pitch that the suspension spring leaves free"
            }
        })
    }
}

/// A computed quantity, as an error names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    MassMatrix,
    StiffnessMatrix,
    /// The elastic pencil in flexibility form.
    Flexibility,
    Frequency,
    ModeShape,
    Determinant,
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Quantity::MassMatrix => "the mass matrix",
            Quantity::StiffnessMatrix => "the stiffness matrix",
            Quantity::Flexibility => "the flexibility matrix",
            Quantity::Frequency => "a natural frequency",
            Quantity::ModeShape => "a mode shape",
            Quantity::Determinant => "the determinant D(omega)",
        })
    }
}

/// Why a model has no exact reference (`docs/method.md` §"Exact references").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum NoExact {
    #[error("the properties are not uniform (station {station} differs from the root)")]
    NotUniform { station: usize },
    #[error("the wing carries point masses")]
    PointMasses,
    #[error("the airplane hangs on a suspension spring (it acts in the symmetric case)")]
    Spring,
    #[error("the wing has no distributed mass")]
    NoDistributedMass,
    #[error("the wing has no torsional inertia (Im = 0)")]
    NoTorsionalInertia,
    #[error(
        "the section's mass lies on one line (m·Im = me² to within 1e-6), where the exact solution degenerates"
    )]
    SingularSectionMass,
    #[error("torsion-only {case} analysis needs sweep_deg = 0")]
    NeedsUnswept { case: Case, coupling: Coupling },
    #[error("the Ritz solution has no elastic mode to compare")]
    NoElasticMode,
}

/// Shape functions that break the basis contract (`docs/method.md` §"Ritz expansion").
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum BasisError {
    #[error("bending function {0} must have y(0) = y'(0) = 0")]
    BendingRoot(String),
    #[error("torsion function {0} must have phi(0) = 0")]
    TorsionRoot(String),
}

/// Why the finite-element reference (`docs/method.md` §"Finite-element reference model") could
/// not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FemError {
    /// The model breaks a rule of the schema.
    #[error("{0}")]
    InvalidModel(FieldError),
    /// Torsion only, symmetric case, swept wing: the root twist would move the root slope,
    /// which the torsion-only variant has no coordinate for.
    #[error(
        "torsion-only symmetric analysis needs sweep_deg = 0: on a swept wing the root twist moves the root slope, so twist cannot be separated from bending"
    )]
    SweptSymmetricTorsion,
    /// A free rigid-body motion carries no mass, so its frequency is undefined.
    #[error(
        "{motion} is a rigid-body motion without mass (no wing, point-mass or fuselage inertia moves with it)"
    )]
    MasslessRigidMotion { motion: RigidMotion },
    /// A quantity of the model, scaled for the computation, or a result does not fit in a
    /// double (overflow, or a nonzero input that underflows to zero).
    #[error("{what} is outside the range of double precision for this model")]
    OutOfRange { what: &'static str },
    /// A numerical step failed its own consistency check.
    #[error("finite-element reference: {what}")]
    Numerical { what: &'static str },
    /// A mode index past the modes that were computed.
    #[error("mode {index} requested, only {available} elastic modes were computed")]
    NoSuchMode { index: usize, available: usize },
    /// A station of a sampling grid that is not a finite number in 0..=1.
    #[error("grid point {value} is not a station in 0..=1")]
    BadGrid { value: f64 },
    /// More stations than the reference's meshes can take in reasonable time (every station
    /// is a node of every mesh).
    #[error(
        "the finite-element reference takes at most {max} stations (this model has {stations}: every station is a node of every mesh)"
    )]
    TooManyStations { stations: usize, max: usize },
    /// A table whose stiffness changes so steeply, and between so many neighbouring rows, that
    /// the graded quadrature of every mesh would take seconds (see
    /// [`crate::reference::fem::MAX_GRADED_PIECES`]).
    #[error(
        "the finite-element reference is not computed for this table: {field} changes by a factor of {ratio:.0e} between stations[{row}] and stations[{next}] (and steeply elsewhere), which needs {pieces} graded quadrature pieces per mesh (at most {max})",
        next = row + 1
    )]
    SteepTable {
        pieces: usize,
        max: usize,
        field: &'static str,
        row: usize,
        ratio: f64,
    },
}

/// A name that is not one of an enum's (`--case sideways`).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown {what} '{got}' (expected {expected})")]
pub struct ParseNameError {
    pub what: &'static str,
    pub got: String,
    pub expected: &'static str,
}

/// Where in a Nastran deck something is: the file, the line, the card and the field
/// (`wing.bdf:34: CBAR 12, field 4 (GB)`). Parts that are not known are left out.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct DeckLocation {
    pub file: String,
    pub line: Option<usize>,
    /// The card's name and id: `CBAR 12`.
    pub card: Option<String>,
    /// The field number on the card (1 = the name, continuation lines counted on: field 12
    /// is the second field of the first continuation) and what the field is.
    pub field: Option<(usize, &'static str)>,
}

impl fmt::Display for DeckLocation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.file)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        if let Some(c) = &self.card {
            write!(f, ": {c}")?;
            if let Some((n, what)) = self.field {
                write!(f, ", field {n} ({what})")?;
            }
        }
        Ok(())
    }
}

/// What is wrong with a Nastran deck, or why it does not map onto a beam model
/// (`docs/method.md` §"Nastran stick models").
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DeckProblem {
    #[error("{0}")]
    Read(LoadProblem),
    #[error("INCLUDE nested deeper than {0} files (does a file include itself?)")]
    IncludeDepth(usize),
    #[error("INCLUDE without a quoted file name")]
    IncludeName,
    #[error("'{text}' is not {expected}")]
    BadNumber {
        text: String,
        expected: &'static str,
    },
    #[error("is blank, and the card needs it")]
    Missing,
    #[error("{what} {id} is not defined in the deck")]
    Undefined { what: &'static str, id: i64 },
    #[error("{what} {id} is defined twice (also at {other})")]
    Duplicate {
        what: &'static str,
        id: i64,
        other: String,
    },
    #[error("coordinate systems refer to each other in a loop")]
    CoordinateLoop,
    #[error("the points A, B and C of the coordinate system are on one line")]
    DegenerateCoordinates,
    #[error(
        "{card} carries {what}, which the beam model cannot take: model the wing with CBAR/CBEAM, CONM2 and rigid links"
    )]
    Unmapped { card: String, what: &'static str },
    #[error("the deck has no CBAR or CBEAM: there is no elastic axis")]
    NoAxis,
    #[error(
        "grid {grid} joins {count} beam elements ({elements}): the elastic axis branches; the beam model needs one straight chain from the root"
    )]
    Branched {
        grid: i64,
        count: usize,
        elements: String,
    },
    #[error(
        "grid {grid} lies {distance} off the line from the root grid {root} to the tip grid {tip}: the elastic axis is curved or kinked; the beam model needs it straight"
    )]
    Curved {
        grid: i64,
        distance: String,
        root: i64,
        tip: i64,
    },
    #[error(
        "is not connected to the elastic axis that starts at grid {root} (a second beam: fin, tail, pylon?)"
    )]
    Disconnected { root: i64 },
    #[error("the beam elements form a closed loop: there is no root and tip")]
    Loop,
    #[error("has zero length (grids {a} and {b} coincide)")]
    ZeroLength { a: i64, b: i64 },
    #[error(
        "the orientation vector sets the element's planes {angle} deg from the wing's vertical: vertical and in-plane bending couple, which the beam model cannot take (use a v in the vertical or the chordwise direction)"
    )]
    Oblique { angle: String },
    #[error("the orientation vector is parallel to the element's axis")]
    OrientationAlongAxis,
    #[error(
        "I12 = {value}: the section's axes are not principal, so vertical and in-plane bending couple"
    )]
    ProductOfInertia { value: String },
    #[error(
        "{what} are set: the elastic axis must run through the grids (no offsets, no pin flags)"
    )]
    Offsets { what: &'static str },
    #[error("{0}")]
    Property(&'static str),
    #[error(
        "MAT1 {mid}: G and NU are blank, so Nastran takes G = 0: the torsion stiffness would be zero"
    )]
    NoShearModulus { mid: i64 },
    #[error(
        "the mass at grid {grid} is neither on the elastic axis nor tied to it by an RBE2 or RBAR that carries components 123"
    )]
    MassOffAxis { grid: i64 },
    #[error(
        "carries grid {grid} in components {components} only: a mass hung from the axis needs at least 123"
    )]
    RigidComponents { grid: i64, components: String },
    #[error(
        "constrains grid {grid}, which is not the root grid {root}: the beam model has constraints at the root only"
    )]
    ConstraintOffRoot { grid: i64, root: i64 },
    #[error(
        "the root constraints fix {what}: the beam model's root is free (symmetric), roll fixed (symmetric), heave and pitch fixed (antisymmetric) or clamped (cantilever)"
    )]
    RootConstraint { what: String },
    #[error("the deck has SPC sets {sets} and no SPC = in its case control: say which one applies")]
    SpcSets { sets: String },
    #[error("the case control selects SPC = {0}, which no SPC1 or SPCADD defines")]
    NoSpcSet(i64),
    #[error(
        "no units given: Nastran decks do not say which consistent system they use; name it with --units (SI, in-lb-s, ft-slug-s, ...)"
    )]
    NoUnits,
    #[error("the deck was written in {deck} (its wingmodes comment), but --units says {given}")]
    UnitsDiffer { deck: String, given: String },
    #[error("a mass of zero carries an inertia or an offset")]
    MasslessInertia,
    #[error("the imported model is not valid: {0}")]
    Invalid(FieldError),
}

/// A Nastran deck that cannot be read, or cannot be mapped onto the beam model: one line, with
/// where it is (`wing.bdf:34: CBAR 12, field 4 (GB): grid 7 is not defined in the deck`).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{at}: {problem}")]
pub struct DeckError {
    pub at: DeckLocation,
    pub problem: DeckProblem,
}
