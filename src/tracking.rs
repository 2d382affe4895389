//! Mode tracking: which mode of a new solution is which mode of a baseline
//! (`docs/method.md` §"Mode tracking").
//!
//! Every mode is sampled on a fixed grid of ξ (the baseline's [`crate::mac::MassGrid`]) together with its root motion `(h, θ, Φ)`, and two modes are compared
//! by the modal assurance criterion in the *baseline's* kinetic-energy inner product: the
//! distributed `m`, `me`, `Im` (trapezoidal on the grid), the point masses at their stations
//! and the fuselage through the root motion. That makes the comparison independent of the
//! basis, the term counts and even the model (a stick model with no distributed mass still has
//! its point masses and fuselage). The modes are then assigned one to one, maximizing the sum
//! of MACs (Kuhn–Munkres), rigid modes among rigid modes only; a pair below [`MIN_MAC`] is no
//! match.

use std::sync::{Arc, Mutex};

use nalgebra::DMatrix;

use crate::assembly::root_functionals;
use crate::basis::{Basis, Jet};
use crate::mac::{MassGrid as Grid, mac_of};
use crate::model::{Case, Coupling, Model};
use crate::solver::Solution;

/// A pair whose MAC is not above this is no match. The baseline's modes are orthogonal in its
/// mass, so by Bessel's inequality the MACs of one mode with all of them sum to at most 1
/// (up to the sampling): above ½, at most one baseline mode can claim it, and it is more like
/// that mode than unlike. At or below ½ the mode is a mixture with no majority partner, and a
/// Δ% would compare different things.
pub const MIN_MAC: f64 = 0.5;

/// Below this MAC a match is shown with its MAC (the shapes changed noticeably).
pub const SHOW_MAC_BELOW: f64 = 0.9;

/// The modes of a solution sampled on a grid: one column per mode, `[y(ξ_0..); φ(ξ_0..); h, θ,
/// Φ]` (deflection, twist, and the fuselage's heave, pitch and roll at the root).
pub type Samples = DMatrix<f64>;

/// The basis functions evaluated on a grid, kept between solves: all of them while the basis is
/// the same, its cantilever functions while its kind and counts are (an edit of EI or GJ
/// reshapes only the enrichment, whose columns alone are evaluated again).
#[derive(Debug, Clone, Default)]
pub struct GridRows {
    basis: Option<Arc<Basis>>,
    y: DMatrix<f64>,
    phi: DMatrix<f64>,
}

impl GridRows {
    fn update(&mut self, basis: &Arc<Basis>, x: &[f64]) {
        if let Some(b) = &self.basis
            && Arc::ptr_eq(b, basis)
            && self.y.nrows() == x.len()
        {
            return;
        }
        let (nd, nt) = (basis.n_bending() + 2, basis.n_torsion() + 1);
        let (n, m) = basis.cantilever_counts();
        let np = x.len();
        let reuse = self.basis.as_ref().is_some_and(|b| {
            b.kind() == basis.kind() && b.cantilever_counts() == (n, m) && self.y.nrows() == np
        });
        // Columns kept from the previous basis: its cantilever functions and rigid terms.
        let (keep_d, keep_t) = if reuse { (n + 2, m + 1) } else { (0, 0) };
        let mut y = DMatrix::zeros(np, nd);
        let mut phi = DMatrix::zeros(np, nt);
        if reuse {
            y.columns_mut(0, keep_d)
                .copy_from(&self.y.columns(0, keep_d));
            phi.columns_mut(0, keep_t)
                .copy_from(&self.phi.columns(0, keep_t));
        }
        let mut yr = vec![Jet::default(); nd - keep_d];
        let mut pr = vec![Jet::default(); nt - keep_t];
        for (p, &xi) in x.iter().enumerate() {
            if reuse {
                basis.added_rows(xi, &mut yr, &mut pr);
            } else {
                basis.deflection_row(xi, &mut yr);
                basis.twist_row(xi, &mut pr);
            }
            for (i, j) in yr.iter().enumerate() {
                y[(p, keep_d + i)] = j.v;
            }
            for (i, j) in pr.iter().enumerate() {
                phi[(p, keep_t + i)] = j.v;
            }
        }
        self.y = y;
        self.phi = phi;
        self.basis = Some(basis.clone());
    }
}

/// Every mode of a solution sampled on `x` ([`Samples`]), the basis rows taken from (and kept
/// in) `rows`: one matrix product per field.
pub fn sample(model: &Model, sol: &Solution, x: &[f64], rows: &mut GridRows) -> Samples {
    rows.update(sol.basis_arc(), x);
    let layout = sol.layout();
    let (nd, nt) = (layout.n_deflection(), layout.n_twist());
    let g = x.len();
    let modes = sol.modes();
    let qd = DMatrix::from_fn(nd, modes.len(), |i, k| modes[k].q[i]);
    let qt = DMatrix::from_fn(nt, modes.len(), |i, k| modes[k].q[nd + i]);
    let mut out = DMatrix::zeros(2 * g + 3, modes.len());
    out.rows_mut(0, g).copy_from(&(&rows.y * qd));
    out.rows_mut(g, g).copy_from(&(&rows.phi * qt));
    let root = root_functionals(model, layout);
    for (k, m) in modes.iter().enumerate() {
        for (r, sp) in root.iter().enumerate() {
            out[(2 * g + r, k)] = sp.iter().map(|&(i, v)| v * m.q[i]).sum::<f64>();
        }
    }
    out
}

/// Why a solution is not compared with the baseline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NotCompared {
    /// The baseline was solved for another root case.
    Case { baseline: Case, now: Case },
    /// The baseline was solved with another coupling.
    Coupling { baseline: Coupling, now: Coupling },
}

impl std::fmt::Display for NotCompared {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NotCompared::Case { baseline, now } => {
                write!(f, "baseline is {baseline}, now {now}: not compared")
            }
            NotCompared::Coupling { baseline, now } => {
                write!(f, "baseline is {baseline}, now {now}: not compared")
            }
        }
    }
}

/// A baseline: its modes sampled on its grid, with its frequencies and case.
#[derive(Debug)]
pub struct Baseline {
    case: Case,
    coupling: Coupling,
    grid: Grid,
    /// `W S` of the baseline's samples, and their norms `sᵀ W s`.
    weighted: Samples,
    norms: Vec<f64>,
    hz: Vec<f64>,
    rigid: Vec<bool>,
    /// The basis rows on the grid of the last solution tracked (kept between solves).
    rows: Mutex<GridRows>,
}

impl Clone for Baseline {
    fn clone(&self) -> Baseline {
        Baseline {
            case: self.case,
            coupling: self.coupling,
            grid: self.grid.clone(),
            weighted: self.weighted.clone(),
            norms: self.norms.clone(),
            hz: self.hz.clone(),
            rigid: self.rigid.clone(),
            rows: Mutex::new(GridRows::default()),
        }
    }
}

/// The match of one mode of the new solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracked {
    /// The mode's own number (1-based, as in the solution).
    pub n: usize,
    /// Its frequency, Hz.
    pub hz: f64,
    pub rigid: bool,
    /// The baseline mode it matches (1-based), when one does (MAC above [`MIN_MAC`]).
    pub baseline_n: Option<usize>,
    pub baseline_hz: Option<f64>,
    /// `100 (f − f_base)/f_base` for a matched elastic mode.
    pub delta_pct: Option<f64>,
    /// The MAC of the match.
    pub mac: Option<f64>,
    /// Matched to a baseline mode of another number (the modes changed order).
    pub swapped: bool,
}

/// A new solution's modes against a baseline.
#[derive(Debug, Clone, PartialEq)]
pub struct Tracking {
    /// One per mode of the new solution, in its order (empty when not compared).
    pub modes: Vec<Tracked>,
    /// Why nothing was compared, if so.
    pub not_compared: Option<NotCompared>,
}

impl Tracking {
    /// The match of mode `i` (0-based), if compared.
    pub fn get(&self, i: usize) -> Option<&Tracked> {
        self.modes.get(i)
    }
}

impl Baseline {
    /// The baseline of a solution of `model`.
    pub fn of(model: &Model, sol: &Solution) -> Baseline {
        let grid = Grid::of(model);
        let mut rows = GridRows::default();
        let samples = sample(model, sol, grid.x(), &mut rows);
        let weighted = grid.apply(&samples);
        let norms = (0..samples.ncols())
            .map(|k| samples.column(k).dot(&weighted.column(k)))
            .collect();
        let a = sol.analysis();
        Baseline {
            case: a.case,
            coupling: a.coupling,
            grid,
            weighted,
            norms,
            hz: sol.modes().iter().map(|m| m.hz()).collect(),
            rigid: sol.modes().iter().map(|m| m.rigid).collect(),
            rows: Mutex::new(rows),
        }
    }

    /// The baseline's frequencies, Hz, by mode index.
    pub fn hz(&self) -> &[f64] {
        &self.hz
    }

    pub fn case(&self) -> Case {
        self.case
    }

    pub fn coupling(&self) -> Coupling {
        self.coupling
    }

    /// Match the modes of `sol` (a solution of `model`) to the baseline's.
    pub fn track(&self, model: &Model, sol: &Solution) -> Tracking {
        let a = sol.analysis();
        let not = if a.case != self.case {
            Some(NotCompared::Case {
                baseline: self.case,
                now: a.case,
            })
        } else if a.coupling != self.coupling {
            Some(NotCompared::Coupling {
                baseline: self.coupling,
                now: a.coupling,
            })
        } else {
            None
        };
        if let Some(why) = not {
            return Tracking {
                modes: Vec::new(),
                not_compared: Some(why),
            };
        }
        let now = {
            let mut rows = self.rows.lock().unwrap_or_else(|p| p.into_inner());
            sample(model, sol, self.grid.x(), &mut rows)
        };
        // ⟨a, b⟩ for every pair, and ⟨a, a⟩: the MAC matrix from two products.
        let cross = now.transpose() * &self.weighted;
        let wnow = self.grid.apply(&now);
        let norms: Vec<f64> = (0..now.ncols())
            .map(|k| now.column(k).dot(&wnow.column(k)))
            .collect();
        let mac = |i: usize, j: usize| mac_of(cross[(i, j)], norms[i], self.norms[j]);
        let modes = sol.modes();
        let mut out: Vec<Tracked> = modes
            .iter()
            .map(|m| Tracked {
                n: m.n,
                hz: m.hz(),
                rigid: m.rigid,
                baseline_n: None,
                baseline_hz: None,
                delta_pct: None,
                mac: None,
                swapped: false,
            })
            .collect();
        for rigid in [true, false] {
            let mine: Vec<usize> = (0..modes.len())
                .filter(|&i| modes[i].rigid == rigid)
                .collect();
            let theirs: Vec<usize> = (0..self.hz.len())
                .filter(|&j| self.rigid[j] == rigid)
                .collect();
            if mine.is_empty() || theirs.is_empty() {
                continue;
            }
            let macs = DMatrix::from_fn(mine.len(), theirs.len(), |r, c| mac(mine[r], theirs[c]));
            for (r, c) in assign(&macs) {
                let mac = macs[(r, c)];
                if mac.is_nan() || mac <= MIN_MAC {
                    continue;
                }
                let (i, j) = (mine[r], theirs[c]);
                let t = &mut out[i];
                let b = self.hz[j];
                t.baseline_n = Some(j + 1);
                t.baseline_hz = Some(b);
                t.mac = Some(mac);
                t.swapped = j != i;
                t.delta_pct = (!rigid && b > 0.0)
                    .then(|| 100.0 * (t.hz - b) / b)
                    .filter(|d| d.is_finite());
            }
        }
        Tracking {
            modes: out,
            not_compared: None,
        }
    }
}

pub use crate::assignment::maximize as assign;

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(score: &DMatrix<f64>) -> f64 {
        fn go(s: &DMatrix<f64>, i: usize, used: &mut Vec<bool>) -> f64 {
            if i == s.nrows() {
                return 0.0;
            }
            let mut best = f64::NEG_INFINITY;
            for j in 0..s.ncols() {
                if !used[j] {
                    used[j] = true;
                    best = best.max(s[(i, j)] + go(s, i + 1, used));
                    used[j] = false;
                }
            }
            best
        }
        go(score, 0, &mut vec![false; score.ncols()])
    }

    #[test]
    fn assignment_is_optimal_against_brute_force() {
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for n in 1..=5 {
            for m in n..=6 {
                for _ in 0..20 {
                    let s = DMatrix::from_fn(n, m, |_, _| rnd());
                    let a = assign(&s);
                    assert_eq!(a.len(), n);
                    let got: f64 = a.iter().map(|&(i, j)| s[(i, j)]).sum();
                    assert!((got - brute(&s)).abs() < 1e-12, "{n}x{m}");
                    let t = s.transpose();
                    let at = assign(&t);
                    assert_eq!(at.len(), n);
                    let got_t: f64 = at.iter().map(|&(i, j)| t[(i, j)]).sum();
                    assert!((got_t - got).abs() < 1e-12);
                }
            }
        }
    }
}
