//! Why a model has no exact solution.

use thiserror::Error;

use crate::model::{Case, Coupling};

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
