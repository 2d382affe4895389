//! The march in speed: matching roots to branches, step control with a predictor, the
//! unstable real roots, and the branches sampled at the table's speeds.

use super::super::FlutterError;
use super::super::track::{C64, assign, eigenvalues_real, mac, null_vector};
use super::{
    DP_MAX, ERR_REJECT, ERR_TARGET, MAC_FLOOR, MAC_STEP, MAX_HALVINGS, MAX_RELATIVE_STEP,
    MAX_STEPS, Root, SIGMA_TOL, Solver, State, Step,
};

impl<'a> Solver<'a> {
    /// Whether two roots are the same root.
    pub(super) fn same(&self, a: &Root, b: &Root) -> bool {
        (a.p - b.p).norm() <= 1e-6 * self.scale && mac(&a.x, &b.x) > 0.99
    }

    /// Roots at `v` assigned to the branches from the full eigenvalue set (one decomposition per
    /// branch, at that branch's predicted frequency; the optimal MAC assignment there), then
    /// polished by Newton. Where two branches land on one root, the one that correlates better
    /// with its previous eigenvector keeps it. A branch left without a consistent root (its p-k
    /// frequency iteration has no fixed point at this speed, as happens to heavily damped
    /// low-frequency roots) takes, one-to-one, a free root of the quasi-steady (k → 0) problem:
    /// a real one is a consistent p-k root; a complex one is kept as an estimate, marked
    /// unconverged.
    pub(super) fn reassign(
        &mut self,
        v: f64,
        prev: &[Root],
        pred: &[Root],
        keep: Vec<Option<Root>>,
    ) -> Result<Vec<Root>, FlutterError> {
        self.stats.reassignments += 1;
        let n = prev.len();
        let kept: Vec<bool> = keep.iter().map(Option::is_some).collect();
        let mut out: Vec<Option<Root>> = keep;
        let open: Vec<usize> = (0..n).filter(|&b| !kept[b]).collect();
        for &b in &open {
            if !prev[b].converged {
                // An estimate already: it has no consistent root at its own frequency to be
                // found there; the quasi-steady roots below give it its next one.
                continue;
            }
            let omega = if pred[b].real { 0.0 } else { pred[b].p.im };
            // The roots no kept branch holds, assigned to the branches without one.
            let cands: Vec<Root> = self
                .candidates(v, omega)?
                .into_iter()
                .filter(|c| !out.iter().flatten().any(|r| self.same(r, c)))
                .collect();
            if cands.len() < open.len() {
                continue;
            }
            let cost: Vec<Vec<f64>> = open
                .iter()
                .map(|&r| cands.iter().map(|c| 1.0 - mac(&prev[r].x, &c.x)).collect())
                .collect();
            let a = assign(&cost);
            let row = open.iter().position(|&r| r == b).unwrap_or(0);
            let mut pick = a[row];
            if cands[pick].real {
                // Of two real roots with nearly the same eigenvector (the pair a branch splits
                // into at zero frequency), follow the less stable one.
                let best = 1.0 - cost[row][pick];
                for (c, cand) in cands.iter().enumerate() {
                    if cand.real
                        && !a.contains(&c)
                        && 1.0 - cost[row][c] >= 0.9 * best
                        && cand.p.re > cands[pick].p.re
                    {
                        pick = c;
                    }
                }
            }
            // A root that changes kind (oscillatory/real) and loses its eigenvector is another
            // branch's root: this branch has collapsed onto the real axis without a consistent
            // root of its own here.
            let polished = self
                .newton(v, &cands[pick])
                .filter(|r| r.real == prev[b].real || mac(&prev[b].x, &r.x) >= MAC_FLOOR);
            out[b] = polished;
        }
        // One root, one branch: a kept root stays; otherwise the better continuation does.
        for a in 0..n {
            for b in a + 1..n {
                if let (Some(ra), Some(rb)) = (&out[a], &out[b])
                    && self.same(ra, rb)
                {
                    let a_wins =
                        kept[a] || (!kept[b] && mac(&prev[a].x, &ra.x) >= mac(&prev[b].x, &rb.x));
                    if a_wins {
                        out[b] = None;
                    } else {
                        out[a] = None;
                    }
                }
            }
        }
        let missing: Vec<usize> = (0..n).filter(|&b| out[b].is_none()).collect();
        if !missing.is_empty() {
            let free: Vec<Root> = self
                .candidates(v, 0.0)?
                .into_iter()
                .filter(|c| !out.iter().flatten().any(|r| self.same(r, c)))
                .collect();
            let cost: Vec<Vec<f64>> = missing
                .iter()
                .map(|&b| free.iter().map(|c| 1.0 - mac(&prev[b].x, &c.x)).collect())
                .collect();
            let a = if free.len() >= missing.len() {
                assign(&cost)
            } else {
                Vec::new()
            };
            for (i, &b) in missing.iter().enumerate() {
                let est = match a.get(i) {
                    Some(&c) => free[c].clone(),
                    // Not expected (the quasi-steady problem has at least n roots with
                    // Im p ≥ 0): keep the previous root rather than fail.
                    None => Root {
                        converged: false,
                        ..prev[b].clone()
                    },
                };
                let polished = self.newton(v, &est).filter(|r| {
                    mac(&prev[b].x, &r.x) >= MAC_FLOOR
                        && !out.iter().flatten().any(|o| self.same(o, r))
                });
                out[b] = Some(polished.unwrap_or(est));
            }
        }
        Ok(out.into_iter().flatten().collect())
    }

    /// Whether `new` continues `prev`: finite, one root per branch, and the optimal MAC
    /// assignment of the converged roots to the previous ones the identity with every MAC at
    /// least ½. Unconverged estimates are exempt (they have no consistent root to continue),
    /// and so, from rest, are the rigid-body modes: a degenerate set at zero frequency whose
    /// basis is arbitrary.
    pub(super) fn continues(&self, prev: &[Root], new: &[Root], from_rest: bool) -> bool {
        let n = prev.len();
        if new.len() != n {
            return false;
        }
        for (a, ra) in new.iter().enumerate() {
            if !(ra.p.re.is_finite() && ra.p.im.is_finite()) {
                return false;
            }
            if new[a + 1..].iter().any(|rb| self.same(ra, rb)) {
                return false;
            }
        }
        let checked: Vec<usize> = (0..n)
            .filter(|&b| new[b].converged && !(from_rest && self.modal.rigid[b]))
            .collect();
        let cost: Vec<Vec<f64>> = checked
            .iter()
            .map(|&r| {
                checked
                    .iter()
                    .map(|&c| 1.0 - mac(&prev[r].x, &new[c].x))
                    .collect()
            })
            .collect();
        let a = assign(&cost);
        // Where two roots meet their eigenvectors do too, and the optimal assignment may be
        // another by rounding: the identity stands if it is as good to 1e-9.
        let identity: f64 = (0..cost.len()).map(|i| cost[i][i]).sum();
        let optimal: f64 = a.iter().enumerate().map(|(i, &c)| cost[i][c]).sum();
        let ok = a.iter().enumerate().all(|(i, &c)| i == c) || identity <= optimal + 1e-9;
        ok && cost
            .iter()
            .enumerate()
            .all(|(i, row)| 1.0 - row[i] >= MAC_FLOOR)
    }

    /// The size a root's move is measured against.
    pub(super) fn size(&self, a: &Root, b: &Root) -> f64 {
        a.p.norm().max(b.p.norm()).max(self.floor)
    }

    /// One step from the last state of `hist` to `v1`: accepted with its predictor error, or
    /// rejected (with the roots found, for a forced acceptance).
    pub(super) fn try_step(&mut self, hist: &[&State], v1: f64) -> Result<Step, FlutterError> {
        let last = &hist[hist.len() - 1];
        let (v0, prev) = (last.v, last.roots.as_slice());
        let from_rest = v0 == 0.0;
        // No extrapolation from rest: at V → 0 the roots tend to those of still air.
        let pred = if from_rest || hist.len() < 2 {
            prev.to_vec()
        } else {
            let from = hist.len().saturating_sub(3);
            let h: Vec<(f64, &[Root])> = hist[from..]
                .iter()
                .map(|s| (s.v, s.roots.as_slice()))
                .collect();
            predict(&h, v1, self.omega_min)
        };
        // Newton from the prediction; a branch keeps its root if it continues its own (a MAC of
        // at least 0.9, or ½ for a branch coming from an unconverged estimate) and no other
        // branch holds it. Only the others are re-assigned.
        let n = prev.len();
        let mut keep: Vec<Option<Root>> = (0..n)
            .map(|b| {
                let floor = if prev[b].converged && !(from_rest && self.modal.rigid[b]) {
                    MAC_STEP
                } else {
                    MAC_FLOOR
                };
                self.newton(v1, &pred[b])
                    .filter(|r| mac(&prev[b].x, &r.x) >= floor)
            })
            .collect();
        // Two branches on one root: it stays with the one it is nearer the prediction of.
        for a in 0..n {
            for b in a + 1..n {
                if let (Some(ra), Some(rb)) = (&keep[a], &keep[b])
                    && self.same(ra, rb)
                {
                    let miss =
                        |i: usize, r: &Root| (r.p - pred[i].p).norm() / self.size(&prev[i], r);
                    if miss(a, ra) <= miss(b, rb) {
                        keep[b] = None;
                    } else {
                        keep[a] = None;
                    }
                }
            }
        }
        let new: Vec<Root> = if keep.iter().all(Option::is_some) {
            keep.into_iter().flatten().collect()
        } else {
            self.reassign(v1, prev, &pred, keep)?
        };
        if !self.continues(prev, &new, from_rest) {
            return Ok(Step::Reject(Some(new)));
        }
        let mut err = 0.0f64;
        let mut moved = 0.0f64;
        for b in 0..new.len() {
            let (o, r) = (&prev[b], &new[b]);
            if !r.converged || !o.converged || (from_rest && self.modal.rigid[b]) {
                continue;
            }
            let size = self.size(o, r);
            moved = moved.max((r.p - o.p).norm() / (DP_MAX * size));
            if mac(&o.x, &r.x) < MAC_STEP || (r.p - o.p).norm() > DP_MAX * size {
                return Ok(Step::Reject(Some(new)));
            }
            if !from_rest && pred[b].real == r.real {
                err = err.max((r.p - pred[b].p).norm() / size);
            }
        }
        if err > ERR_REJECT {
            return Ok(Step::Reject(Some(new)));
        }
        Ok(Step::Accept(new, err, moved))
    }

    /// March from the last state of `hist` to `v_end`, first trying the step `h`: the states
    /// after it, the last at `v_end`.
    pub(super) fn march_from(
        &mut self,
        hist: &[State],
        v_end: f64,
        h: f64,
    ) -> Result<Vec<State>, FlutterError> {
        let mut out: Vec<State> = Vec::new();
        let mut h = h;
        let mut halvings = 0;
        let mut first_v1 = f64::NAN;
        let mut steps = 0usize;
        loop {
            let v0 = out.last().map_or(hist[hist.len() - 1].v, |s| s.v);
            if v0 >= v_end {
                return Ok(out);
            }
            steps += 1;
            if steps > MAX_STEPS {
                return Err(FlutterError::March { speed: v0 });
            }
            if v0 > 0.0 {
                h = h.min(MAX_RELATIVE_STEP * v0);
            }
            let v1 = if v0 + h >= v_end * (1.0 - 1e-14) {
                v_end
            } else {
                v0 + h
            };
            if halvings == 0 {
                first_v1 = v1;
            }
            // The history the step predicts from: the march so far, then this one's states.
            let step = {
                let mut tail: Vec<&State> = out.iter().rev().take(3).collect();
                tail.extend(hist.iter().rev().take(3 - tail.len()));
                tail.reverse();
                self.try_step(&tail, v1)?
            };
            let accepted = match step {
                Step::Accept(new, err, moved) => {
                    let mut grow = if err > 0.0 {
                        (0.9 * (ERR_TARGET / err).cbrt()).clamp(0.5, 2.0)
                    } else {
                        2.0
                    };
                    if moved > 0.0 {
                        grow = grow.min((0.9 / moved).max(0.5));
                    }
                    h = (v1 - v0) * grow;
                    Some((v1, new))
                }
                Step::Reject(_) => {
                    // A step is not halved below what the speed itself resolves.
                    if halvings < MAX_HALVINGS && 0.5 * (v1 - v0) > 1e-12 * v1 {
                        halvings += 1;
                        self.stats.halvings += 1;
                        h = 0.5 * (v1 - v0);
                        None
                    } else {
                        // Give up verifying this step (a point where roots meet, at which no
                        // step is small enough): jump a little past it and accept what is
                        // found there, the branches whose continuity fails marked as
                        // estimates.
                        self.stats.unverified += 1;
                        let jump = (v0 + (1e-6 * v0).max((first_v1 - v0) / 1024.0)).min(v_end);
                        let prev = out.last().map_or(&hist[hist.len() - 1].roots, |s| &s.roots);
                        let prev = prev.clone();
                        let tail: Vec<&State> = {
                            let mut t: Vec<&State> = out.iter().rev().take(3).collect();
                            t.extend(hist.iter().rev().take(3 - t.len()));
                            t.reverse();
                            t
                        };
                        let found = match self.try_step(&tail, jump)? {
                            Step::Accept(new, ..) => Some(new),
                            Step::Reject(found) => found,
                        };
                        let mut new = found.unwrap_or_else(|| prev.clone());
                        for (b, r) in new.iter_mut().enumerate() {
                            if mac(&prev[b].x, &r.x) < MAC_FLOOR {
                                r.converged = false;
                            }
                        }
                        h = jump - v0;
                        Some((jump, new))
                    }
                }
            };
            if let Some((v1, mut roots)) = accepted {
                halvings = 0;
                let reseated = self.claim_unstable_real_roots(v1, &mut roots)?;
                out.push(State {
                    v: v1,
                    roots,
                    reseated,
                });
            }
        }
    }

    /// Every real root in the right half plane is on a branch: a root no branch holds goes to
    /// the real branch (one that sits on a less unstable real root) whose eigenvector it
    /// matches best. Returns which branches moved.
    pub(super) fn claim_unstable_real_roots(
        &mut self,
        v: f64,
        roots: &mut [Root],
    ) -> Result<Vec<bool>, FlutterError> {
        let n = roots.len();
        let mut moved = vec![false; n];
        if !roots.iter().any(|r| r.real) {
            return Ok(moved);
        }
        let tol = SIGMA_TOL * self.scale;
        let unstable = self.unstable_real_eigenvalues(v)?;
        for p in unstable {
            // Held already (by value alone: the eigenvector is only computed for a root that
            // may be free).
            if roots
                .iter()
                .any(|r| r.real && (r.p.re - p).abs() <= 1e-6 * p + 1e-12 * self.scale)
            {
                continue;
            }
            let (d, e) = self.modal.pk_matrices(v, 0.0);
            let Some(x) = null_vector(&self.pencil(&d, &e, C64::new(p, 0.0), true)) else {
                continue;
            };
            let c = Root {
                p: C64::new(p, 0.0),
                x,
                real: true,
                converged: false,
            };
            // A branch on exactly zero holds the free airplane's altitude root, which stays
            // where it is: the root goes to the other member of a split pair first.
            let key = |b: usize| (roots[b].p.re != 0.0, mac(&roots[b].x, &c.x));
            let best = (0..n)
                .filter(|&b| roots[b].real && roots[b].p.re < c.p.re - tol && !moved[b])
                .max_by(|&a, &b| {
                    let (ka, kb) = (key(a), key(b));
                    ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
                });
            if let Some(b) = best {
                let root = self.newton(v, &c).unwrap_or(Root {
                    converged: true,
                    ..c
                });
                roots[b] = root;
                moved[b] = true;
                self.stats.reseated += 1;
            }
        }
        Ok(moved)
    }

    /// The real eigenvalues above the neutral band of the quasi-steady state-space matrix at
    /// `v`: the unstable real roots.
    pub(super) fn unstable_real_eigenvalues(&self, v: f64) -> Result<Vec<f64>, FlutterError> {
        let s = self.scale;
        let (d, e) = self.modal.pk_matrices(v, 0.0);
        let tol = SIGMA_TOL * s;
        Ok(
            eigenvalues_real(self.state_space(&d, &e), "p-k state-space matrix")?
                .into_iter()
                .map(|l| l * s)
                .filter(|p| p.im.abs() <= self.omega_min && p.re > tol)
                .map(|p| p.re)
                .collect(),
        )
    }

    /// The roots at `v` from the march `trace` (which reaches at least `v`): Newton from the
    /// roots interpolated between the march states around `v`, or, where that does not give
    /// every branch a continuing root, a short march from the state below.
    pub(super) fn sample(&mut self, trace: &[State], v: f64) -> Result<Vec<Root>, FlutterError> {
        let j = trace.partition_point(|s| s.v <= v).saturating_sub(1);
        if trace[j].v == v {
            return Ok(trace[j].roots.clone());
        }
        if j + 1 < trace.len() && j > 0 {
            let (a, b) = (&trace[j], &trace[j + 1]);
            let t = (v - a.v) / (b.v - a.v);
            let n = a.roots.len();
            let mut starts: Vec<Root> = Vec::with_capacity(n);
            let mut keep: Vec<Option<Root>> = Vec::with_capacity(n);
            for br in 0..n {
                let (ra, rb) = (&a.roots[br], &b.roots[br]);
                let mut start = if ra.real == rb.real {
                    interpolate(ra, rb, t)
                } else {
                    ra.clone()
                };
                let same_kind = ra.real == rb.real && ra.converged && rb.converged;
                if same_kind {
                    let pts: Vec<(f64, &Root)> = trace[j.saturating_sub(1).max(1)..=j + 1]
                        .iter()
                        .map(|s| (s.v, &s.roots[br]))
                        .filter(|(_, r)| r.real == ra.real && r.converged)
                        .collect();
                    start.p = lagrange(&pts, v, start.p);
                }
                if ra.real {
                    start.p.im = 0.0;
                }
                let root = if same_kind && !b.reseated[br] {
                    self.sampling = true;
                    let r = self.newton(v, &start);
                    self.sampling = false;
                    r.filter(|r| r.real == ra.real && mac(&start.x, &r.x) >= MAC_STEP)
                } else {
                    None
                };
                keep.push(root);
                starts.push(start);
            }
            for x in 0..n {
                for y in x + 1..n {
                    if let (Some(rx), Some(ry)) = (&keep[x], &keep[y])
                        && self.same(rx, ry)
                    {
                        keep[x] = None;
                        keep[y] = None;
                    }
                }
            }
            // The branches without a continuing root (estimates, a change of kind) are
            // re-assigned as a step of the march would.
            let mut roots = if keep.iter().all(Option::is_some) {
                keep.into_iter().flatten().collect()
            } else {
                self.reassign(v, &a.roots, &starts, keep)?
            };
            if self.continues(&a.roots, &roots, false) {
                // Between two states whose unstable real roots are on branches, the
                // interpolated roots are too; where the march moved a branch onto one, check.
                if b.reseated.iter().any(|&x| x) {
                    self.claim_unstable_real_roots(v, &mut roots)?;
                }
                self.stats.samples_direct += 1;
                return Ok(roots);
            }
        }
        self.stats.samples_marched += 1;
        let states = self.march_from(&trace[..=j], v, v - trace[j].v)?;
        Ok(states
            .last()
            .map_or_else(|| trace[j].roots.clone(), |s| s.roots.clone()))
    }
}

/// `(1−t) a + t b` for the root and for the eigenvector (with `b`'s phase aligned to `a`'s).
pub(super) fn interpolate(a: &Root, b: &Root, t: f64) -> Root {
    let ab = a.x.dotc(&b.x);
    let phase = if ab.norm() > 0.0 {
        (ab / ab.norm()).conj()
    } else {
        C64::new(1.0, 0.0)
    };
    let x = &a.x * C64::new(1.0 - t, 0.0) + &b.x * (phase * t);
    Root {
        p: a.p * (1.0 - t) + b.p * t,
        x,
        real: a.real && b.real,
        converged: false,
    }
}

/// The Lagrange polynomial through the roots `pts` at `v` (`fallback` with fewer than two).
pub(super) fn lagrange(pts: &[(f64, &Root)], v: f64, fallback: C64) -> C64 {
    let distinct = (0..pts.len()).all(|i| (i + 1..pts.len()).all(|j| pts[i].0 != pts[j].0));
    if pts.len() < 2 || !distinct {
        return fallback;
    }
    let mut p = C64::new(0.0, 0.0);
    for (i, (ui, ri)) in pts.iter().enumerate() {
        let mut l = 1.0;
        for (j, (uj, _)) in pts.iter().enumerate() {
            if i != j {
                l *= (v - uj) / (ui - uj);
            }
        }
        p += ri.p * l;
    }
    p
}

/// Predict the roots at `v` from the latest marching states `hist` (oldest first, at least
/// one): the root extrapolated by the quadratic (or line) through up to three latest consistent
/// roots of the same kind, the eigenvector along the line through the last two.
pub(super) fn predict(hist: &[(f64, &[Root])], v: f64, omega_min: f64) -> Vec<Root> {
    let (v1, r1) = hist[hist.len() - 1];
    (0..r1.len())
        .map(|b| {
            let cur = &r1[b];
            let pts: Vec<(f64, &Root)> = hist
                .iter()
                .rev()
                .take(3)
                .filter(|(u, _)| *u > 0.0)
                .map(|(u, r)| (*u, &r[b]))
                .take_while(|(_, r)| r.real == cur.real && r.converged)
                .collect();
            let mut p = lagrange(&pts, v, cur.p);
            if cur.real {
                p.im = 0.0;
            } else if p.im < omega_min {
                p = cur.p;
            }
            let x = match pts.get(1) {
                Some((v0, r0)) if v1 > *v0 => {
                    let s = (v - v1) / (v1 - v0);
                    let ab = cur.x.dotc(&r0.x);
                    let phase = if ab.norm_sqr() > 0.0 {
                        (ab / ab.norm()).conj()
                    } else {
                        C64::new(1.0, 0.0)
                    };
                    &cur.x * C64::new(1.0 + s, 0.0) - &r0.x * (phase * s)
                }
                _ => cur.x.clone(),
            };
            Root {
                p,
                x,
                real: cur.real,
                converged: false,
            }
        })
        .collect()
}
