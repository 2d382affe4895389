//! Error estimates of the Ritz frequencies against the converged finite-element reference
//! (`docs/method.md` §"Error estimate").
//!
//! Both lists are complete (every Ritz eigenvalue; the reference's Sturm counts prove it has no
//! gap), and both count the rigid modes from the structure, so the k-th elastic Ritz frequency
//! is paired with the k-th reference one. Its estimate is
//! `|ω_Ritz − ω_ref|/ω_ref + u_ref` (the reference's own relative uncertainty): the true error
//! `|ω_Ritz − ω|/ω` is at most that, up to second order, as long as `u_ref` bounds the
//! reference's error. A pair whose shapes disagree (MAC < 0.9 on `y` and `φ`, mass-weighted) is
//! flagged, and its estimate widened to cover the neighbouring reference modes; modes above the
//! ones the reference was computed for are bounded from the highest of those (Ritz values are
//! upper bounds, and the true frequencies ascend).

use crate::mac::MassGrid;
use crate::model::{Case, Coupling, Model};
use crate::reference::FemError;
use crate::reference::{self, Reference};
use crate::solver::Solution;

/// The reference is computed for at most this many elastic modes (its cost grows with the
/// square of their number; a mode above it gets the bound of [`Pairing::AboveReference`]).
pub const REFERENCE_MODES: usize = 24;
/// Shapes that agree less than this (modal assurance criterion) do not pair.
pub const MAC_THRESHOLD: f64 = 0.9;

/// How a Ritz mode was paired with the reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pairing {
    /// With the reference mode at its position, whose shape agrees (`mac ≥ 0.9`).
    Paired { mac: f64 },
    /// With the reference mode at its position, but the shapes disagree (`mac < 0.9`): the
    /// estimate also covers the neighbouring reference modes.
    ShapeMismatch { mac: f64 },
    /// Above the modes the reference was computed for: bounded from the highest of them,
    /// `(ω_Ritz − ω_K (1 − u_K)) / (ω_K (1 − u_K))`.
    AboveReference,
    /// The reference has no finite mode at this position (fewer finite modes than the Ritz
    /// solution): no estimate.
    NoCounterpart,
}

/// The estimate of one elastic mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeEstimate {
    /// The estimated relative error of the Ritz frequency (`None` without a counterpart).
    pub error: Option<f64>,
    /// The reference frequency paired with it (rad/s) and its relative uncertainty.
    pub reference: Option<(f64, f64)>,
    pub pairing: Pairing,
}

/// Something the pairing had to say (formatted for people in [`crate::report`]).
#[derive(Debug, Clone, PartialEq)]
pub enum EstimateNote {
    /// The two rigid counts differ (both come from the structure; this would be a defect):
    /// nothing is paired.
    RigidCountsDiffer { ritz: usize, reference: usize },
    /// These modes (1-based, as in the solution) pair with reference modes whose shapes
    /// disagree.
    ShapesDisagree { modes: Vec<usize> },
    /// The reference has fewer finite modes than the Ritz solution: the modes above have no
    /// counterpart.
    FewerReferenceModes { reference: usize, ritz: usize },
    /// The reference was computed for the first `computed` elastic modes; the ones above are
    /// bounded from the highest.
    AboveReference { computed: usize },
}

/// The estimates of a solution's modes.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimates {
    /// One per mode of the solution, `None` for a rigid mode.
    pub modes: Vec<Option<ModeEstimate>>,
    pub notes: Vec<EstimateNote>,
}

impl Estimates {
    /// The estimate of mode `i` (0-based, as in the solution), when it has one.
    pub fn error(&self, i: usize) -> Option<f64> {
        self.modes.get(i).copied().flatten().and_then(|m| m.error)
    }
}

/// The converged reference for the first `modes` elastic modes of a case and coupling (at
/// most [`REFERENCE_MODES`]).
pub fn reference_for(
    model: &Model,
    case: Case,
    coupling: Coupling,
    modes: usize,
) -> Result<Reference, FemError> {
    reference::solve(model, case, coupling, modes.clamp(1, REFERENCE_MODES))
}

/// Compute the reference for every elastic mode (up to [`REFERENCE_MODES`]) and estimate.
pub fn estimate(model: &Model, solution: &Solution) -> Result<Estimates, FemError> {
    estimate_first(model, solution, REFERENCE_MODES)
}

/// [`estimate`] with the reference computed for at most `modes` elastic modes (those above are
/// bounded from the highest of them).
pub fn estimate_first(
    model: &Model,
    solution: &Solution,
    modes: usize,
) -> Result<Estimates, FemError> {
    let n = solution.elastic().count().min(modes.max(1));
    if n == 0 {
        return Ok(Estimates {
            modes: vec![None; solution.modes().len()],
            notes: Vec::new(),
        });
    }
    let a = solution.analysis();
    let asked = n.min(REFERENCE_MODES);
    let r = reference_for(model, a.case, a.coupling, asked)?;
    Ok(against(model, solution, &r, asked))
}

/// The modal assurance criterion between mode `i` of the solution and elastic mode `k` of the
/// reference, on the comparison grid of [`crate::mac::MassGrid`], mass-weighted.
pub fn mac(model: &Model, solution: &Solution, i: usize, r: &Reference, k: usize) -> f64 {
    let grid = MassGrid::of(model);
    let s = solution.shape_at(i, grid.x());
    match r.shape(k, grid.x()) {
        Ok(f) => grid.mac((&s.y, &s.phi), (&f.y, &f.phi)),
        Err(_) => 0.0,
    }
}

/// Pair the solution's elastic modes with the reference's by position and estimate each; the
/// reference was asked for its first `asked` elastic modes (fewer come back only when the
/// model has no more finite modes).
pub fn against(model: &Model, solution: &Solution, r: &Reference, asked: usize) -> Estimates {
    let modes = solution.modes();
    let mut out = Estimates {
        modes: vec![None; modes.len()],
        notes: Vec::new(),
    };
    let rigid = solution.rigid_count();
    if rigid != r.rigid {
        out.notes.push(EstimateNote::RigidCountsDiffer {
            ritz: rigid,
            reference: r.rigid,
        });
        return out;
    }
    let grid = MassGrid::of(model);
    let elastic: Vec<usize> = (0..modes.len()).filter(|&i| !modes[i].rigid).collect();
    let computed = r.omega.len();
    let asked = asked.min(elastic.len());
    let mut mismatched = Vec::new();
    for (k, &i) in elastic.iter().enumerate() {
        let w = modes[i].omega;
        let pos = |j: usize| (w - r.omega[j]).abs() / r.omega[j] + r.uncertainty[j];
        let est = if k < computed {
            let s = solution.shape_at(i, grid.x());
            let mac = r
                .shape(k, grid.x())
                .map_or(0.0, |f| grid.mac((&s.y, &s.phi), (&f.y, &f.phi)));
            if mac >= MAC_THRESHOLD {
                ModeEstimate {
                    error: Some(pos(k)),
                    reference: Some((r.omega[k], r.uncertainty[k])),
                    pairing: Pairing::Paired { mac },
                }
            } else {
                mismatched.push(i + 1);
                let lo = k.saturating_sub(1);
                let hi = (k + 1).min(computed - 1);
                let widest = (lo..=hi).map(pos).fold(0.0, f64::max);
                ModeEstimate {
                    error: Some(widest),
                    reference: Some((r.omega[k], r.uncertainty[k])),
                    pairing: Pairing::ShapeMismatch { mac },
                }
            }
        } else if computed < asked || computed == 0 {
            ModeEstimate {
                error: None,
                reference: None,
                pairing: Pairing::NoCounterpart,
            }
        } else {
            let lo = r.omega[computed - 1] * (1.0 - r.uncertainty[computed - 1]);
            ModeEstimate {
                error: Some(((w - lo) / lo).max(0.0)),
                reference: None,
                pairing: Pairing::AboveReference,
            }
        };
        out.modes[i] = Some(est);
    }
    if !mismatched.is_empty() {
        out.notes
            .push(EstimateNote::ShapesDisagree { modes: mismatched });
    }
    if computed < asked {
        out.notes.push(EstimateNote::FewerReferenceModes {
            reference: computed,
            ritz: elastic.len(),
        });
    } else if elastic.len() > computed {
        out.notes.push(EstimateNote::AboveReference { computed });
    }
    out
}
