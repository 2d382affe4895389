//! Errors of reading a Nastran deck: where in the deck, and what is wrong there.

use std::fmt;

use thiserror::Error;

use crate::model::{FieldError, LoadProblem};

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
        "grid {grid} is {along} along the elastic axis from the root grid {root}, inboard of the grid before it in the chain ({previous}): the axis folds back on itself; the beam model needs it to run from the root to the tip"
    )]
    FoldsBack {
        grid: i64,
        along: String,
        previous: String,
        root: i64,
    },
    #[error(
        "grid {grid} lies {distance} from the root grid {root}, beyond the range of double precision the beam model can work in (at most 1e150)"
    )]
    OutOfRange {
        grid: i64,
        distance: String,
        root: i64,
    },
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
