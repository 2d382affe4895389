//! Why the finite-element reference could not be computed.

use thiserror::Error;

use crate::error::RigidMotion;
use crate::model::FieldError;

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
