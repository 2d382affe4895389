//! # wingmodes
//!
//! Natural vibration of aircraft wings by the method of NACA Technical Note 1747 (1948):
//! deflection and twist are expanded in uniform-cantilever modes plus rigid-body terms, the
//! Rayleigh–Ritz energy equations are built from spanwise station properties, the symmetric,
//! antisymmetric or cantilever root conditions of a swept wing on a rigid fuselage are applied,
//! and the frequencies are the zeros of the characteristic determinant. The formulation is in
//! `docs/method.md`; each formula in the code names its section there.
//!
//! ## Using the library
//!
//! The terminal workbench is the default feature `tui`; a program that only computes depends
//! on the library without it, and gets no terminal dependencies at all:
//!
//! ```toml
//! [dependencies]
//! wingmodes = { path = "…/wingmodes", default-features = false }
//! ```
//!
//! Load a model (YAML, validated) and solve it:
//!
//! ```
//! use wingmodes::{Analysis, Model, solve};
//!
//! let yaml = "
//! name: uniform cantilever
//! semispan: 1.0
//! stations:
//!   - { x: 0.0, m: 1.0, me: 0.0, Im: 1.0, EI: 1.0, GJ: 1.0 }
//!   - { x: 1.0, m: 1.0, me: 0.0, Im: 1.0, EI: 1.0, GJ: 1.0 }
//! analysis: { case: cantilever, coupling: bending, bending_modes: 6 }
//! ";
//! let model = Model::from_yaml_str(yaml, "example")?;
//! let solution = solve(&model, &Analysis::from_model(&model))?;
//! let first = solution.elastic().next().expect("an elastic mode");
//! // The first bending mode of a uniform cantilever: β₁² √(EI/(m L⁴)) = 3.51602 rad/s.
//! assert!((first.omega - 3.516_015).abs() < 1e-5);
//! assert!((first.hz() - 0.559_591).abs() < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! `examples/sweep_study.rs` studies a parameter this way (`cargo run --release --example
//! sweep_study --no-default-features`).
//!
//! ## Modules
//!
//! | module | job |
//! | --- | --- |
//! | [`model`] | the YAML schema, field paths, validation; bounded loading, saves that keep the user's file, atomic save-through |
//! | [`error`] | what errors of several modules name (a rigid motion, a quantity); each error type lives beside its code |
//! | [`basis`] | cantilever bending and torsion functions (stable to N = 40) |
//! | [`quadrature`] | Gauss–Legendre rules sized to the highest wavenumber |
//! | [`assembly`] | full `M`, `K` over `(a0, ā0, a1..aN, b0, b1..bM)` |
//! | [`atmosphere`] | the standard atmosphere (ISA 1976) to 20 km, in the model's units |
//! | [`assignment`] | the optimal one-to-one assignment (Kuhn–Munkres) for mode tracking and flutter branches |
//! | [`boundary`] | the maps `q = T r` for each case and coupling |
//! | [`eigen`] | the generalized symmetric eigenproblem |
//! | [`linalg`] | the signed log-determinant by LU, and by Cholesky where symmetric positive definite |
//! | [`determinant`] | `D(ω)` by LU and by the tridiagonal/Sturm route; sweeps and roots |
//! | [`roots`] | Brent, bisection and Newton for scalar roots |
//! | [`shapes`] | mode shapes and nodes |
//! | [`tracking`] | which mode is which across edits: mass-weighted MAC and an optimal assignment |
//! | [`sensitivity`] | the logarithmic sensitivity of a frequency to every mass and stiffness value |
//! | [`solver`] | one call from a model to its modes |
//! | [`exact`] | closed-form references (uniform beams, appendix C, mass-coupled cantilever) |
//! | [`reference`] | the finite-element reference for any wing (Richardson-extrapolated) |
//! | [`estimate`] | error estimates of the Ritz frequencies against that reference |
//! | [`convergence`] | frequencies as terms are added |
//! | [`flutter`] | strip-theory flutter (p-k, k-method) and divergence on the modes |
//! | [`units`] | rad/s ↔ Hz, in one place |
//! | [`report`] | numbers and notes as text for people |
//! | `tui` | the workbench (feature `tui`, on by default) |

pub mod assembly;
pub mod assignment;
pub mod atmosphere;
pub mod basis;
pub mod boundary;
pub mod convergence;
pub mod determinant;
pub mod eigen;
pub mod error;
pub mod estimate;
pub mod exact;
pub mod flutter;
pub mod linalg;
pub mod mac;
pub mod mass;
pub mod model;
pub mod nastran;
pub mod quadrature;
pub mod reference;
pub mod report;
pub mod roots;
pub mod sensitivity;
pub mod shapes;
pub mod solve_error;
pub mod solver;
pub mod spreadsheet;
pub mod tracking;
#[cfg(feature = "tui")]
pub mod tui;
pub mod units;

pub use model::{Case, Coupling, Model};
pub use model::{FieldError, LoadError};
pub use solver::SolveError;
pub use solver::{Analysis, Mode, Solution, Solver, solve};
