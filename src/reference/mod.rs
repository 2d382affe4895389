//! An independent reference for any wing: a finite-element model of the same beam
//! (`docs/method.md` §"Finite-element reference model").
//!
//! The Ritz solver expands the wing in a few smooth global functions; this module discretizes
//! the same energies with local elements instead, so the two share nothing but the model and
//! can check each other on wings that have no closed-form solution (tapered wings, engines,
//! steps, lumped stick models).
//!
//! * [`fem`]: the refinement with Richardson extrapolation; [`fem::solve`] is the entry point;
//! * `scaled`: the model in scaled form, with the free root coordinates of a case;
//! * `plan`: where the nodes go (stations, point masses) and the element degrees;
//! * `element`: one element's shapes, stiffness and mass;
//! * `mesh`: the degrees of freedom of one mesh and its assembled matrices;
//! * `eigen`: the lowest eigenvalues by Sturm counts, and their vectors;
//! * [`banded`]: banded symmetric LDLᵀ with a small dense border, for the Sturm counts.
//!
//! Errors are the typed [`FemError`] (in `error.rs` here); no input that passes
//! [`crate::Model::validate`] makes it panic or return a number that is not finite.

#![allow(clippy::needless_range_loop)]

mod error;
pub use error::FemError;

// Dense and banded linear algebra reads best with index loops over several arrays at once.

pub mod banded;
mod eigen;
mod element;
pub mod fem;
mod mesh;
mod plan;
mod scaled;

pub use fem::{
    LevelSummary, MAX_STATIONS, MeshSolution, MeshSpec, ModeShape, Options, Reference, solve,
    solve_mesh, solve_with,
};
