//! Convergence study: the first elastic frequencies as terms are added
//! (`docs/method.md` §"Convergence"). Ritz frequencies converge from above when the basis
//! only grows, so each row's change from the previous one shows how much is still being
//! gained.

use crate::estimate;
use crate::model::Model;
use crate::reference::Reference;
use crate::solver::SolveError;
use crate::solver::{Analysis, Solver};

/// Largest number of terms a study may use.
pub const MAX_TERMS: usize = crate::model::MAX_MODES;

/// Which term counts a study steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Vary {
    /// N = M = t in every row.
    #[default]
    Both,
    /// N = t in every row; M stays the base analysis's.
    Bending,
    /// M = t in every row; N stays the base analysis's.
    Torsion,
}

impl Vary {
    /// The analysis of one row with `terms` functions in the varied field(s).
    pub fn analysis(self, base: &Analysis, terms: usize) -> Analysis {
        let (n, m) = match self {
            Vary::Both => (terms, terms),
            Vary::Bending => (terms, base.torsion_modes),
            Vary::Torsion => (base.bending_modes, terms),
        };
        Analysis {
            bending_modes: n,
            torsion_modes: m,
            ..*base
        }
    }
}

/// One row: the elastic frequencies (rad/s) with `terms` functions in the varied field(s),
/// and, in a study against a reference, the estimate of each one's relative error
/// (`docs/method.md` §"Error estimate").
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub terms: usize,
    pub omega: Vec<f64>,
    pub estimate: Vec<Option<f64>>,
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
    study_varying(model, base, Vary::Both, terms, modes)
}

/// [`study`] with the term count of one field only, or both, stepped through `terms`.
pub fn study_varying(
    model: &Model,
    base: &Analysis,
    vary: Vary,
    terms: &[usize],
    modes: usize,
) -> Result<Vec<Row>, SolveError> {
    study_against(model, base, vary, terms, modes, None)
}

/// [`study_varying`], each row's frequencies with their error estimates against `reference`
/// (the converged finite-element reference of the same case and coupling).
pub fn study_against(
    model: &Model,
    base: &Analysis,
    vary: Vary,
    terms: &[usize],
    modes: usize,
    reference: Option<&Reference>,
) -> Result<Vec<Row>, SolveError> {
    let mut solver = Solver::new();
    terms
        .iter()
        .map(|&t| {
            let s = solver.solve(model, &vary.analysis(base, t))?;
            let elastic: Vec<usize> = (0..s.modes().len())
                .filter(|&i| !s.modes()[i].rigid)
                .take(modes)
                .collect();
            let estimate = match reference {
                Some(r) => {
                    let e = estimate::against(model, &s, r, modes);
                    elastic.iter().map(|&i| e.error(i)).collect()
                }
                None => vec![None; elastic.len()],
            };
            Ok(Row {
                terms: t,
                omega: elastic.iter().map(|&i| s.modes()[i].omega).collect(),
                estimate,
            })
        })
        .collect()
}
