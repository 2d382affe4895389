//! Ritz frequencies paired with exact roots, mode by mode.
//!
//! The exact roots are counted ([`UniformWing::count_below`]), so the one a Ritz frequency
//! approximates is found by its index: Ritz values are upper bounds, and a converged Ritz
//! frequency lies just above the exact root it converges to, so its partner is the highest
//! exact root not above it. Exact roots below the highest Ritz frequency that no Ritz mode
//! approximates are roots the basis has no function for (a family with too few terms), and are
//! reported, never paired with the wrong Ritz mode.

use super::UniformWing;
use crate::exact::NoExact;
use crate::model::{Case, Coupling};

/// Ritz against exact, mode by mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Exact ω (rad/s) paired with each compared Ritz elastic mode, in order; empty when the
    /// roots could not be counted and the scan's were not enough (see `unpaired`).
    pub exact: Vec<f64>,
    /// Exact roots (rad/s) below the highest compared Ritz frequency that no Ritz mode
    /// approximates: the first few (at most [`MISSING_LISTED`]), and how many there are.
    pub missing: Vec<f64>,
    pub missing_count: usize,
    /// Why no roots were paired, when that happened.
    pub unpaired: Option<Unpaired>,
}

/// The exact root search (the scan of the determinant's sign, where the roots could not be
/// counted) bracketed fewer roots than there are Ritz frequencies to pair. Formatted for people
/// in [`crate::report`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unpaired {
    pub found: usize,
    pub wanted: usize,
    /// Upper end of the search, rad/s.
    pub omega_max: f64,
    /// Points of the last grid tried.
    pub grid: usize,
}

/// Margin above the highest Ritz frequency up to which the scan searches.
const SEARCH_MARGIN: f64 = 1.02;
/// A Ritz frequency within this (relative) above an exact root is that root, to rounding.
const AT_ROOT: f64 = 1e-9;
/// Missing roots listed by value.
pub const MISSING_LISTED: usize = 3;

/// Pair the given Ritz elastic frequencies (ascending, rad/s) with exact roots (see the module
/// documentation). Where the roots cannot be counted, the scan's roots are paired by position,
/// on a grid refined (×4) up to `refinements` times while roots are missing, and if some are
/// still missing nothing is paired and `unpaired` says so.
pub fn compare(
    wing: &UniformWing,
    case: Case,
    coupling: Coupling,
    ritz: &[f64],
    grid: usize,
    refinements: usize,
) -> Result<Comparison, NoExact> {
    wing.supports(case, coupling)?;
    let Some(&top) = ritz.last() else {
        return Err(NoExact::NoElasticMode);
    };
    let rigid = wing.rigid_count(case, coupling);
    let index = |w: f64| {
        wing.count_below(w * (1.0 + AT_ROOT), case, coupling)
            .map(|c| c.saturating_sub(rigid))
    };
    if let Some(below_top) = index(top) {
        let mut used: Vec<usize> = Vec::with_capacity(ritz.len());
        let mut exact = Vec::with_capacity(ritz.len());
        let mut counted = true;
        for &r in ritz {
            // The highest exact root not above r (1-based), after the previous partner.
            let Some(j) = index(r) else {
                counted = false;
                break;
            };
            let j = j.max(used.last().map_or(1, |&p| p + 1));
            match wing.nth_root(case, coupling, j, r.max(top)) {
                Some(w) => {
                    used.push(j);
                    exact.push(w);
                }
                None => {
                    counted = false;
                    break;
                }
            }
        }
        if counted {
            let missing_idx: Vec<usize> = (1..=below_top).filter(|k| !used.contains(k)).collect();
            let missing = missing_idx
                .iter()
                .take(MISSING_LISTED)
                .filter_map(|&k| wing.nth_root(case, coupling, k, top))
                .collect();
            return Ok(Comparison {
                exact,
                missing,
                missing_count: missing_idx.len(),
                unpaired: None,
            });
        }
    }
    // The scan, paired by position.
    let omega_max = SEARCH_MARGIN * top;
    let mut grid = grid;
    let mut roots = wing.frequencies(case, coupling, omega_max, grid)?;
    for _ in 0..refinements {
        if roots.len() >= ritz.len() {
            break;
        }
        grid *= 4;
        roots = wing.frequencies(case, coupling, omega_max, grid)?;
    }
    if roots.len() < ritz.len() {
        return Ok(Comparison {
            exact: Vec::new(),
            missing: Vec::new(),
            missing_count: 0,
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
        missing: Vec::new(),
        missing_count: 0,
        unpaired: None,
    })
}
