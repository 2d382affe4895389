//! # wingmodes
//!
//! Natural vibration of aircraft wings by the method of NACA Technical Note 1747 (1948):
//! deflection and twist are expanded in uniform-cantilever modes plus rigid-body terms, the
//! Rayleigh–Ritz energy equations are built from spanwise station properties, the symmetric,
//! antisymmetric or cantilever root conditions of a swept wing on a rigid fuselage are applied,
//! and the frequencies are the zeros of the characteristic determinant.
//!
//! The library has no terminal dependencies; the command line and the workbench are thin layers
//! over it. Module map (each formula names its section of `METHOD.md`):
//!
//! | module | job |
//! | --- | --- |
//! | [`model`] | the YAML schema, validation, atomic saving |
//! | [`basis`] | cantilever bending and torsion functions (stable to N = 40) |
//! | [`quadrature`] | Gauss–Legendre rules sized to the highest wavenumber |
//! | [`assembly`] | full `M`, `K` over `(a0, ā0, a1..aN, b0, b1..bM)` |
//! | [`boundary`] | the maps `q = T r` for each case and coupling |
//! | [`eigen`] | the generalized symmetric eigenproblem |
//! | [`determinant`] | `D(ω)` by LU and by the tridiagonal/Sturm route; sweeps and roots |
//! | [`shapes`] | mode shapes and nodes |
//! | [`solver`] | one call from a model to its modes |
//! | [`exact`] | closed-form references (uniform beams, appendix C, mass-coupled cantilever) |
//! | [`convergence`] | frequencies as terms are added |
//! | `tui` | the workbench (feature `tui`, on by default) |

pub mod assembly;
pub mod basis;
pub mod boundary;
pub mod convergence;
pub mod determinant;
pub mod eigen;
pub mod error;
pub mod exact;
pub mod model;
pub mod quadrature;
pub mod reference;
pub mod shapes;
pub mod solver;
#[cfg(feature = "tui")]
pub mod tui;

pub use error::{FieldError, LoadError, SolveError};
pub use model::{Case, Coupling, Model};
pub use solver::{Analysis, Mode, Solution, Solver, solve};
