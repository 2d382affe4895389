//! Convergence study: the first elastic frequencies as N = M grows (METHOD.md, "Frequencies,
//! determinant, modes", convergence). Ritz frequencies converge from above, so each row's change
//! from the previous one bounds how much more there is to gain.

use crate::error::SolveError;
use crate::model::Model;
use crate::solver::{Analysis, Solver};

/// Largest number of terms a study may use.
pub const MAX_TERMS: usize = crate::model::MAX_MODES;

/// One row: the elastic frequencies (rad/s) with `terms` functions per field.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub terms: usize,
    pub omega: Vec<f64>,
}

impl Row {
    /// Relative change of each frequency from `previous`.
    pub fn change_from(&self, previous: &Row) -> Vec<f64> {
        self.omega
            .iter()
            .zip(&previous.omega)
            .map(|(a, b)| (a - b) / b)
            .collect()
    }
}

/// The term counts of a study up to `max_terms`: 2, 4, …, and `max_terms` itself.
pub fn term_counts(max_terms: usize) -> Vec<usize> {
    let mut t: Vec<usize> = (1..=max_terms / 2).map(|k| 2 * k).collect();
    if max_terms % 2 == 1 {
        t.push(max_terms);
    }
    t
}

/// Solve with N = M = `terms` for every entry of `terms`, keeping the first `modes` elastic
/// frequencies of each.
pub fn study(
    model: &Model,
    base: &Analysis,
    terms: &[usize],
    modes: usize,
) -> Result<Vec<Row>, SolveError> {
    let mut solver = Solver::new();
    terms
        .iter()
        .map(|&t| {
            let a = Analysis {
                bending_modes: t,
                torsion_modes: t,
                ..*base
            };
            let s = solver.solve(model, &a)?;
            Ok(Row {
                terms: t,
                omega: s.elastic().take(modes).map(|m| m.omega).collect(),
            })
        })
        .collect()
}
