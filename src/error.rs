//! Error types of the library (the model's own are in `crate::model::error`). Each carries
//! what went wrong as data — which field, which rule, which value; which case, coupling and
//! term counts — and its `Display` is the one-line message people read. The command line and the workbench show them at their edge (the command line
//! renames setting fields to its flags, see `src/cli/mod.rs`).

use std::fmt;

use thiserror::Error;

use crate::model::{BasisKind, Case, Coupling};

// The model's errors live beside the code that raises them (`crate::model::error`); they are
// named here too, where the rest of the crate has always found them.
pub use crate::model::error::{
    FieldError, IoReason, LoadError, LoadProblem, ReadBackError, Reason, Rule, SaveError,
    SaveTextError, Value,
};
pub use crate::model::{ParseNameError, PreScanError, PreScanErrorKind};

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
