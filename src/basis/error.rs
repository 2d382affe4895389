//! Shape functions that break the basis contract.

use thiserror::Error;

/// Shape functions that break the basis contract (`docs/method.md` §"Ritz expansion").
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum BasisError {
    #[error("bending function {0} must have y(0) = y'(0) = 0")]
    BendingRoot(String),
    #[error("torsion function {0} must have phi(0) = 0")]
    TorsionRoot(String),
}
