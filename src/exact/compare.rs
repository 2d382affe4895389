//! Ritz frequencies paired with exact roots, mode by mode.

use super::UniformWing;
use crate::error::NoExact;
use crate::model::{Case, Coupling};

/// Ritz against exact, mode by mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Exact ω (rad/s) for each compared Ritz elastic mode, in order; empty when the search did
    /// not bracket every root (see `unpaired`).
    pub exact: Vec<f64>,
    /// Why no roots were paired, when that happened.
    pub unpaired: Option<Unpaired>,
}

/// The exact root search bracketed fewer roots than there are Ritz frequencies to pair
/// (roots closer than the grid step, or repeated). Formatted for people in
/// [`crate::report`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unpaired {
    pub found: usize,
    pub wanted: usize,
    /// Upper end of the search, rad/s.
    pub omega_max: f64,
    /// Points of the last grid tried.
    pub grid: usize,
}

/// Margin above the highest Ritz frequency up to which exact roots are searched.
const SEARCH_MARGIN: f64 = 1.02;
/// The search starts at this fraction of the lowest Ritz frequency.
const LOWEST_FRACTION: f64 = 1e-3;

/// Pair the given Ritz elastic frequencies (ascending, rad/s) with exact roots. Ritz
/// frequencies are upper bounds, so the first K exact roots lie below the K-th Ritz one: the
/// search runs up to just above it, on a grid refined (×4) up to `refinements` times while
/// roots are missing. If some are still missing, nothing is paired (a shifted pairing would
/// print wrong numbers) and `unpaired` says so.
pub fn compare(
    wing: &UniformWing,
    case: Case,
    coupling: Coupling,
    ritz: &[f64],
    grid: usize,
    refinements: usize,
) -> Result<Comparison, NoExact> {
    let Some(&top) = ritz.last() else {
        return Err(NoExact::NoElasticMode);
    };
    let omega_max = SEARCH_MARGIN * top;
    // Ritz values are upper bounds: the first exact root lies below the first Ritz one, and not
    // a thousand times below it unless the basis is useless for it.
    let omega_min = LOWEST_FRACTION * ritz[0];
    let mut grid = grid;
    let mut roots = wing.frequencies_from(case, coupling, omega_min, omega_max, grid)?;
    for _ in 0..refinements {
        if roots.len() >= ritz.len() {
            break;
        }
        grid *= 4;
        roots = wing.frequencies_from(case, coupling, omega_min, omega_max, grid)?;
    }
    if roots.len() < ritz.len() {
        return Ok(Comparison {
            exact: Vec::new(),
            unpaired: Some(Unpaired {
                found: roots.len(),
                wanted: ritz.len(),
                omega_max,
                grid,
            }),
        });
    }
    roots.truncate(ritz.len());
    Ok(Comparison {
        exact: roots,
        unpaired: None,
    })
}
