//! Where a branch changes stability: the bracket on the march, the refined crossing speed,
//! and the instabilities (flutter, divergence) with the branch that has them.

use super::super::FlutterError;
use super::super::track::{CVector, mac};

use super::march::interpolate;
use super::{
    Instability, InstabilityKind, MAC_FLOOR, PkWarning, REFINE_TOL, REST_DECADES, Root, SIGMA_TOL,
    SPEED_TOL, Solver, State, branch_name,
};
use crate::roots::{self, Stop};
use crate::units;

impl<'a> Solver<'a> {
    /// σ of branch `b` at `v`, continuing `lo` (and toward `hi`) with its kind: Newton from the
    /// interpolated root, to the refinement tolerance; a short march from `lo` where that
    /// fails.
    pub(super) fn sigma_on(
        &mut self,
        b: usize,
        lo: &State,
        hi: &State,
        hist: &[State],
        v: f64,
    ) -> Option<Root> {
        let (ra, rb) = (&lo.roots[b], &hi.roots[b]);
        let t = (v - lo.v) / (hi.v - lo.v);
        let start = interpolate(ra, rb, t);
        let tol = REFINE_TOL * self.scale;
        let ok = |r: &Root| r.real == ra.real && mac(&start.x, &r.x) >= MAC_FLOOR;
        if let Some(r) = self
            .newton_to(v, &start, tol)
            .filter(ok)
            .or_else(|| self.newton_to(v, ra, tol).filter(ok))
            .or_else(|| self.newton_to(v, rb, tol).filter(ok))
        {
            return Some(r);
        }
        let mut h: Vec<State> = hist.to_vec();
        h.push(lo.clone());
        let states = self.march_from(&h, v, v - lo.v).ok()?;
        let r = states.last()?.roots[b].clone();
        (r.real == ra.real && r.converged)
            .then(|| self.newton_to(v, &r, tol))
            .flatten()
    }

    /// The speed between the states `lo` and `hi` (of one kind on branch `b`, σ of opposite
    /// signs) where σ of branch `b` is zero, and the root there.
    pub(super) fn refine(
        &mut self,
        b: usize,
        lo: &State,
        hi: &State,
        hist: &[State],
    ) -> (f64, Root) {
        self.stats.refinements += 1;
        let (fa, fb) = (lo.roots[b].p.re, hi.roots[b].p.re);
        let mut best: Option<(f64, Root)> = None;
        let mut evaluations = 0;
        let found = roots::brent_bracketed(
            |v| {
                evaluations += 1;
                let r = self.sigma_on(b, lo, hi, hist, v)?;
                let s = r.p.re;
                if best.as_ref().is_none_or(|(_, x)| s.abs() < x.p.re.abs()) {
                    best = Some((v, r));
                }
                Some(s)
            },
            (lo.v, fa),
            (hi.v, fb),
            SPEED_TOL,
        );
        self.stats.refinement_evaluations += evaluations;
        let v = match &found {
            Ok(r) => r.root,
            Err(_) => 0.5 * (lo.v + hi.v),
        };
        if let Ok(r) = &found
            && matches!(r.stop, Stop::Converged | Stop::Zero)
        {
            if let Some(pair) = best.filter(|(bv, _)| *bv == v) {
                return pair;
            }
            if let Some(root) = self.sigma_on(b, lo, hi, hist, v) {
                return (v, root);
            }
        }
        self.warnings.push(PkWarning::RefinementIncomplete {
            branch: self.modal.mode_numbers[b],
            speed: v,
        });
        let t = ((v - lo.v) / (hi.v - lo.v)).clamp(0.0, 1.0);
        (v, interpolate(&lo.roots[b], &hi.roots[b], t))
    }

    /// Narrow `[lo, hi]` (σ of branch `b` of opposite signs) by marching to its midpoint
    /// until branch `b` has the same kind, converged, at both ends.
    pub(super) fn same_kind_bracket(
        &mut self,
        b: usize,
        lo: State,
        hi: State,
        hist: &[State],
    ) -> Result<(State, State), FlutterError> {
        let (mut lo, mut hi) = (lo, hi);
        let tol = SIGMA_TOL * self.scale;
        if hi.reseated[b] {
            // The branch was moved onto a real root no branch followed: continue that root
            // back to the lower speed, where it is still damped if it crossed in this step.
            let r = &hi.roots[b];
            if let Some(back) = self.newton(lo.v, r)
                && back.real
                && back.p.re < 0.0
                && mac(&back.x, &r.x) >= MAC_FLOOR
            {
                lo.roots[b] = back;
                hi.reseated[b] = false;
            }
        }
        for _ in 0..60 {
            let (ra, rb) = (&lo.roots[b], &hi.roots[b]);
            if ra.real == rb.real && ra.converged && rb.converged && !hi.reseated[b] {
                break;
            }
            if hi.v - lo.v <= 1e-12 * hi.v {
                break;
            }
            let vm = 0.5 * (lo.v + hi.v);
            let mut h: Vec<State> = hist.to_vec();
            h.push(lo.clone());
            let states = self.march_from(&h, vm, vm - lo.v)?;
            let Some(mid) = states.last().cloned() else {
                break;
            };
            let sm = mid.roots[b].p.re;
            let below = lo.roots[b].p.re < 0.0;
            if (sm < -tol) == below || (sm.abs() <= tol && !below) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok((lo, hi))
    }

    /// The branch whose root at `v` (interpolated between `lo` and `hi`) the eigenvector `x`
    /// matches best.
    pub(super) fn closest_branch(&self, lo: &State, hi: &State, v: f64, x: &CVector) -> usize {
        let t = ((v - lo.v) / (hi.v - lo.v)).clamp(0.0, 1.0);
        (0..lo.roots.len())
            .max_by(|&a, &b| {
                let xa = interpolate(&lo.roots[a], &hi.roots[a], t).x;
                let xb = interpolate(&lo.roots[b], &hi.roots[b], t).x;
                mac(&xa, x).total_cmp(&mac(&xb, x))
            })
            .unwrap_or(0)
    }

    /// The instability (or re-stabilization) of branch `b` between march states `i` and `j`.
    pub(super) fn crossing(
        &mut self,
        b: usize,
        trace: &[State],
        i: usize,
        j: usize,
    ) -> Result<(f64, Root), FlutterError> {
        let (lo, hi) =
            self.same_kind_bracket(b, trace[i].clone(), trace[j].clone(), &trace[..i])?;
        let (v, root) = self.refine(b, &lo, &hi, &trace[..i]);
        let other = self.closest_branch(&lo, &hi, v, &root.x);
        if other != b {
            self.warnings.push(PkWarning::BranchChanged {
                branch: self.modal.mode_numbers[b],
                to: self.modal.mode_numbers[other],
                speed: v,
            });
        }
        Ok((v, root))
    }

    /// A branch unstable at the first speed of the march, followed toward zero speed: the
    /// crossing if it is stable somewhere below, else the lowest speed examined.
    pub(super) fn toward_rest(
        &mut self,
        b: usize,
        trace: &[State],
    ) -> Result<(f64, Root, bool), FlutterError> {
        let first = trace[1].clone();
        let mut upper = first.clone();
        for d in 1..=REST_DECADES {
            let v = first.v * 10f64.powi(-d);
            let states = self.march_from(&trace[..1], v, v)?;
            let Some(low) = states.last().cloned() else {
                break;
            };
            let r = &low.roots[b];
            if r.p.re < 0.0 && r.converged && r.real == upper.roots[b].real {
                let (v, root) = self.refine(b, &low, &upper, &trace[..1]);
                return Ok((v, root, false));
            }
            upper = low;
        }
        let r = upper.roots[b].clone();
        Ok((upper.v, r, true))
    }

    /// Every instability on the march, by speed.
    pub(super) fn instabilities(
        &mut self,
        trace: &[State],
    ) -> Result<Vec<Instability>, FlutterError> {
        let modal = self.modal;
        let tol = SIGMA_TOL * self.scale;
        let mut out: Vec<Instability> = Vec::new();
        if trace.len() < 2 {
            return Ok(out);
        }
        for b in 0..modal.n() {
            let class = |s: &State| {
                let x = s.roots[b].p.re;
                if x < -tol {
                    -1
                } else if x > tol {
                    1
                } else {
                    0
                }
            };
            let mut last_neg: Option<usize> = None;
            let mut last_pos: Option<usize> = None;
            let mut open: Option<usize> = None;
            for j in 1..trace.len() {
                match class(&trace[j]) {
                    -1 => {
                        if let (Some(k), Some(p)) = (open.take(), last_pos) {
                            let (v, _) = self.crossing(b, trace, p, j)?;
                            out[k].stable_again = Some(v);
                        }
                        last_neg = Some(j);
                    }
                    1 => {
                        if open.is_none() {
                            let (v, root, from_rest) = match last_neg {
                                Some(i) => {
                                    let (v, r) = self.crossing(b, trace, i, j)?;
                                    (v, r, false)
                                }
                                None if j == 1 => self.toward_rest(b, trace)?,
                                // Unstable after a stretch of neutral states from the start
                                // (a rigid branch at zero): the crossing is at the first
                                // speed it is unstable.
                                None => (trace[j].v, trace[j].roots[b].clone(), false),
                            };
                            out.push(self.instability(b, v, &root, from_rest));
                            open = Some(out.len() - 1);
                        }
                        last_pos = Some(j);
                    }
                    _ => {}
                }
            }
        }
        out.sort_by(|a, b| a.speed.total_cmp(&b.speed));
        Ok(out)
    }

    pub(super) fn instability(
        &self,
        b: usize,
        v: f64,
        root: &Root,
        from_rest: bool,
    ) -> Instability {
        let modal = self.modal;
        let kind = match (root.real, modal.rigid[b]) {
            (false, _) => InstabilityKind::Flutter,
            (true, false) => InstabilityKind::Divergence,
            (true, true) => InstabilityKind::Static,
        };
        let omega = if root.real { 0.0 } else { root.p.im };
        Instability {
            kind,
            speed: v,
            omega,
            branch: modal.mode_numbers[b],
            branch_name: branch_name(modal, b),
            mode: modal.kinds[b],
            frequency_hz: units::hz(omega),
            reduced_frequency: (!root.real).then(|| omega * modal.b_ref / v),
            dynamic_pressure: 0.5 * modal.density * v * v,
            unstable_from_rest: from_rest,
            stable_again: None,
            index: b,
        }
    }
}
