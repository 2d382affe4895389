//! Why a valid model cannot be solved with the chosen settings: raised by the root conditions,
//! the eigen solver, the determinant and the solver, and named [`crate::solver::SolveError`]
//! where users meet it.

use thiserror::Error;

use crate::error::{Quantity, RigidMotion};
use crate::model::{BasisKind, Case, Coupling, FieldError};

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
