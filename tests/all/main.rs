//! The integration tests, as one test binary (one link instead of thirteen): each module is
//! one subject. Modules that need the workbench or the binary say so with `#![cfg(feature =
//! "tui")]` at their top, so `cargo test --no-default-features` tests the library alone.

// Helpers are shared by many modules; not every build uses every one.
#[allow(dead_code)]
mod common;

mod basis;
mod basis_open;
mod citations;
mod cli;
mod cli_data;
mod convergence;
mod determinant;
mod enrichment;
mod exact;
mod flutter;
mod flutter_cli;
mod flutter_design;
mod flutter_fuzz;
mod flutter_march;
mod flutter_sensitivity;
mod flutter_taper;
mod hostile;
mod incremental;
mod input_errors;
mod lumped;
mod mass;
mod model_input;
mod model_io;
mod model_patch;
mod model_save;
mod nastran;
mod properties;
mod readme;
mod reference_cases;
mod reference_fem;
mod repros;
mod sensitivity;
mod tables;
mod tracking;
mod tui_common;
mod tui_editing;
mod tui_pty;
mod tui_recovery;
mod tui_saving;
mod tui_snapshots;
mod tui_tracking;
mod tui_update;
