//! An independent reference for any wing: a finite-element model of the same beam.
//!
//! The Ritz solver expands the wing in a few smooth global functions; this module discretizes
//! the same energies with local elements instead, so the two share nothing but the model and
//! can check each other on wings that have no closed-form solution (tapered wings, engines,
//! steps, lumped stick models).
//!
//! * [`fem`]: the mesh, the element matrices, the root conditions and the refinement with
//!   Richardson extrapolation; [`fem::solve`] is the entry point.
//! * [`banded`]: banded symmetric LDLᵀ with a small dense border, for the Sturm counts.
//!
//! Errors are the typed [`FemError`]; no input that passes [`crate::Model::validate`] makes
//! it panic or return a number that is not finite.

// Dense and banded linear algebra reads best with index loops over several arrays at once.
#![allow(clippy::needless_range_loop)]

pub mod banded;
mod eigen;
mod element;
pub mod fem;
mod mesh;

pub use fem::{
    LevelSummary, MeshSolution, MeshSpec, ModeShape, Options, Reference, solve, solve_mesh,
    solve_with,
};

use thiserror::Error;

/// Why the finite-element reference could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FemError {
    /// The model breaks a rule that [`crate::Model::validate`] enforces.
    #[error("invalid model: {field} {reason}")]
    InvalidModel { field: String, reason: &'static str },
    /// Torsion only, symmetric case, swept wing: the root twist would move the root slope,
    /// which the torsion-only variant has no coordinate for.
    #[error(
        "torsion-only symmetric analysis needs sweep_deg = 0: on a swept wing the root twist moves the root slope, so twist cannot be separated from bending"
    )]
    SweptSymmetricTorsion,
    /// A free rigid-body motion carries no mass, so its frequency is undefined.
    #[error(
        "the rigid-body motion {motion} has no mass (no wing, point or fuselage inertia moves with it)"
    )]
    MasslessRigidMotion { motion: &'static str },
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
}
