//! The lowest elastic eigenvalues of `K x = λ M x` by Sturm counts, and their vectors
//! (`docs/method.md` §"Finite-element reference model", Eigenvalues).
//!
//! The number of negative pivots of `K − σM = L D Lᵀ` is the number of eigenvalues below σ
//! (Sylvester's law of inertia). That holds when `M` is only semidefinite (massless unknowns
//! have infinite eigenvalues and are never counted), and a count cannot skip a mode. The
//! rigid-body eigenvalues (zero) are counted for every σ > 0 and subtracted by number, known
//! from the structure of the root conditions.
//!
//! Each eigenvalue is first isolated by bisection in log σ (an interval whose counts differ by
//! exactly one), then refined by the Illinois variant of regula falsi on the determinant, whose
//! sign on either side is fixed by the count, so every step stays bracketed.

use super::FemError;
use super::banded::Factor;
use super::mesh::System;
use crate::roots;

/// Relative width at which a Sturm bracket is final (the Rayleigh quotient takes over).
const REL_TOL: f64 = 1e-11;
/// Eigenvalues closer than this (relative) are polished together, by Rayleigh–Ritz.
const CLUSTER: f64 = 1e-3;
/// No eigenvalue is sought above this (scaled units): only massless unknowns lie beyond.
const SIGMA_MAX: f64 = 1e250;
/// Nor below this: a suspension spring of 1e-300 holds a motion with an eigenvalue that small.
const SIGMA_MIN: f64 = 1e-307;

/// A Sturm evaluation: elastic count below σ and `ln |det(K − σM)|`.
#[derive(Debug, Clone, Copy)]
struct Probe {
    sigma: f64,
    count: usize,
    log_det: f64,
}

pub struct Sturm<'a> {
    sys: &'a System,
    f: Factor,
    pub evaluations: usize,
}

impl<'a> Sturm<'a> {
    pub fn new(sys: &'a System) -> Sturm<'a> {
        Sturm {
            sys,
            f: Factor::default(),
            evaluations: 0,
        }
    }

    fn probe(&mut self, sigma: f64) -> Result<Probe, FemError> {
        self.f.shifted(&self.sys.k, &self.sys.m, sigma);
        self.evaluations += 1;
        let neg = self.f.negative;
        if neg < self.sys.rigid || !self.f.log_det.is_finite() {
            return Err(FemError::Numerical {
                what: "a Sturm count lost a rigid-body mode",
            });
        }
        Ok(Probe {
            sigma,
            count: neg - self.sys.rigid,
            log_det: self.f.log_det,
        })
    }

    /// Brackets `(lo, hi)` of the lowest `want` elastic eigenvalues (fewer when the model has
    /// fewer finite ones), each of relative width about `REL_TOL`. `seeds` are trial shifts
    /// (for example the eigenvalues of a coarser mesh, which bound these from above) that
    /// speed up the isolation.
    pub fn lowest(&mut self, want: usize, seeds: &[f64]) -> Result<Vec<(f64, f64)>, FemError> {
        if want == 0 {
            return Ok(Vec::new());
        }
        // Upper end: a shift with at least `want` eigenvalues below it.
        let mut probes: Vec<Probe> = Vec::new();
        for &s in seeds {
            if s.is_finite() && s > SIGMA_MIN && s < SIGMA_MAX {
                probes.push(self.probe(s)?);
            }
        }
        let start = self.start();
        let mut hi = match probes
            .iter()
            .filter(|p| p.count >= want)
            .min_by(|a, b| a.sigma.total_cmp(&b.sigma))
        {
            Some(p) => *p,
            None => {
                let from = probes.iter().map(|p| p.sigma).fold(start, f64::max);
                let mut p = self.probe(from)?;
                while p.count < want && p.sigma < SIGMA_MAX {
                    p = self.probe(p.sigma * 16.0)?;
                }
                probes.push(p);
                p
            }
        };
        let want = want.min(hi.count);
        if want == 0 {
            return Ok(Vec::new());
        }
        // Keep hi as tight as the probes allow.
        if let Some(p) = probes
            .iter()
            .filter(|p| p.count >= want)
            .min_by(|a, b| a.sigma.total_cmp(&b.sigma))
        {
            hi = *p;
        }
        // Lower end: a shift with no elastic eigenvalue below it.
        let mut lo = match probes
            .iter()
            .filter(|p| p.count == 0)
            .max_by(|a, b| a.sigma.total_cmp(&b.sigma))
        {
            Some(p) => *p,
            None => {
                let from = probes.iter().map(|p| p.sigma).fold(hi.sigma, f64::min);
                let mut p = self.probe(from / 4.0)?;
                while p.count > 0 {
                    if p.sigma < SIGMA_MIN {
                        return Err(FemError::Numerical {
                            what: "no shift lies below the first elastic eigenvalue",
                        });
                    }
                    p = self.probe(p.sigma / 16.0)?;
                }
                probes.push(p);
                p
            }
        };
        if lo.sigma >= hi.sigma {
            lo = self.probe(hi.sigma / 4.0)?;
        }
        // Interval list between all useful probes, sorted.
        probes.push(lo);
        probes.push(hi);
        probes.retain(|p| p.sigma >= lo.sigma && p.sigma <= hi.sigma);
        probes.sort_by(|a, b| a.sigma.total_cmp(&b.sigma));
        // A count must not decrease with σ; if rounding made it, trust bisection alone.
        if probes.windows(2).any(|w| w[1].count < w[0].count) {
            probes = vec![lo, hi];
        }
        let mut out = vec![(f64::NAN, f64::NAN); want];
        let mut stack: Vec<(Probe, Probe)> = probes
            .windows(2)
            .filter(|w| w[1].count > w[0].count && w[0].count < want)
            .map(|w| (w[0], w[1]))
            .collect();
        while let Some((a, b)) = stack.pop() {
            let n = b.count - a.count;
            if n == 1 && b.sigma / a.sigma < 1.5 {
                out[a.count] = self.refine(a, b)?;
                continue;
            }
            if b.sigma / a.sigma - 1.0 <= REL_TOL {
                // A multiple eigenvalue (to the bracket width).
                for slot in out.iter_mut().take(b.count.min(want)).skip(a.count) {
                    *slot = (a.sigma, b.sigma);
                }
                continue;
            }
            // The geometric mean, without the product (which underflows for a spring-held
            // motion's eigenvalue far below the elastic ones).
            let mid = self.probe(a.sigma.sqrt() * b.sigma.sqrt())?;
            let mid = Probe {
                count: mid.count.clamp(a.count, b.count),
                ..mid
            };
            if mid.count > a.count {
                stack.push((a, mid));
            }
            if b.count > mid.count && mid.count < want {
                stack.push((mid, b));
            }
        }
        if out.iter().any(|v| !(v.0.is_finite() && v.1.is_finite())) {
            return Err(FemError::Numerical {
                what: "the eigenvalue search left a mode unresolved",
            });
        }
        // Beyond about 1/ε times the first elastic eigenvalue, K is rounding next to σM and a
        // count there means nothing: such "eigenvalues" are the infinite ones of massless
        // unknowns. The reference is the first eigenvalue or, when that belongs to a motion held
        // by a tiny suspension spring, the lowest stiffness-to-mass ratio of the nodal unknowns.
        if let Some(&(first, _)) = out.first() {
            let reference = first.max(self.start_nodal().min(out.last().map_or(first, |b| b.0)));
            out.retain(|b| b.0 <= reference / (64.0 * f64::EPSILON));
        }
        Ok(out)
    }

    /// A starting shift: the smallest stiffness-to-mass ratio on the diagonal, a Rayleigh
    /// quotient and so an upper bound of the first eigenvalue.
    fn start(&self) -> f64 {
        let (k, m) = (&self.sys.k, &self.sys.m);
        let mut best = f64::INFINITY;
        for i in 0..k.order() {
            let (kd, md) = (k.diag(i), m.diag(i));
            if md > 0.0 && kd > 0.0 {
                best = best.min(kd / md);
            }
        }
        if best.is_finite() { best } else { 1.0 }
    }

    /// The smallest stiffness-to-mass ratio on the diagonal of the nodal (band) unknowns: a
    /// Rayleigh quotient of the elastic part, free of the root coordinates' spring.
    fn start_nodal(&self) -> f64 {
        let (k, m) = (&self.sys.k, &self.sys.m);
        let mut best = f64::INFINITY;
        for i in 0..k.n {
            let (kd, md) = (k.diag(i), m.diag(i));
            if md > 0.0 && kd > 0.0 {
                best = best.min(kd / md);
            }
        }
        if best.is_finite() { best } else { 0.0 }
    }

    /// A narrow bracket of the one eigenvalue in `(a, b]`: the Illinois iteration
    /// ([`roots::illinois`]) on `± |det| / |det(a)|`, whose sign comes from the Sturm count
    /// (negative below the eigenvalue, positive above) and whose size from the log-determinant
    /// of the same factorization.
    fn refine(&mut self, a: Probe, b: Probe) -> Result<(f64, f64), FemError> {
        let k = b.count;
        let ref_log = a.log_det.max(b.log_det);
        let val = |p: &Probe| -> f64 {
            let mag = (p.log_det - ref_log).clamp(-700.0, 700.0).exp();
            if p.count >= k { mag } else { -mag }
        };
        let lo = roots::End {
            x: a.sigma,
            f: val(&a),
            state: (),
        };
        let hi = roots::End {
            x: b.sigma,
            f: val(&b),
            state: (),
        };
        let found = roots::illinois(
            |x, _, _| {
                let p = self.probe(x)?;
                Ok(Some((val(&p), ())))
            },
            lo,
            hi,
            REL_TOL,
            200,
        )?;
        if found.stop == roots::Stop::Zero {
            // An exact zero of the determinant: the eigenvalue itself.
            return Ok((found.last.x, found.last.x));
        }
        Ok((found.lo.x, found.hi.x))
    }

    /// Eigenvalues and `M`-normalized eigenvectors from the Sturm brackets: inverse
    /// iteration at each bracket, then the Rayleigh quotient with the strain energy evaluated
    /// from the element strains (accurate to about ε/h² where the factorization of `K − σM`
    /// is only accurate to about ε λ_max/λ), or Rayleigh–Ritz over a cluster of close
    /// eigenvalues. A value that leaves its bracket by more than the rounding of the Sturm
    /// count allows is replaced by the bracket's midpoint.
    pub fn polish(&mut self, brackets: &[(f64, f64)]) -> Result<Polished, FemError> {
        let sys = self.sys;
        let n = sys.k.order();
        let mut vectors: Vec<Vec<f64>> = Vec::with_capacity(brackets.len());
        // The shifts: the upper ends (a tight bracket's end, or a coarser mesh's eigenvalue,
        // which bounds this one from above and lies close to it).
        let mid: Vec<f64> = brackets.iter().map(|b| b.1).collect();
        let mut mx = vec![0.0; n];
        for (k, &sigma) in mid.iter().enumerate() {
            self.f.shifted(&sys.k, &sys.m, sigma);
            self.evaluations += 1;
            let near: Vec<usize> = (0..k)
                .filter(|&j| (mid[j] - sigma).abs() <= CLUSTER * sigma)
                .collect();
            let mut x: Vec<f64> = (0..n)
                .map(|i| 1.0 + 0.5 * ((i as f64 + 1.0) * (0.754_877_666 + 0.1 * k as f64)).fract())
                .collect();
            for _ in 0..3 {
                for &j in &near {
                    m_orthogonalize(sys, &mut x, &vectors[j], &mut mx);
                }
                sys.m.mul(&x, &mut mx);
                x.copy_from_slice(&mx);
                self.f.solve(&mut x);
                let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                if !(scale.is_finite() && scale > 0.0) {
                    return Err(FemError::Numerical {
                        what: "inverse iteration broke down",
                    });
                }
                x.iter_mut().for_each(|v| *v /= scale);
            }
            for &j in &near {
                m_orthogonalize(sys, &mut x, &vectors[j], &mut mx);
            }
            normalize(sys, &mut x, &mut mx)?;
            vectors.push(x);
        }
        // Clusters of consecutive close eigenvalues.
        let mut values = vec![0.0; brackets.len()];
        let mut start = 0;
        while start < brackets.len() {
            let mut end = start + 1;
            while end < brackets.len() && (mid[end] - mid[end - 1]).abs() <= CLUSTER * mid[end] {
                end += 1;
            }
            ritz(sys, &mut vectors[start..end], &mut values[start..end])?;
            start = end;
        }
        // Keep each value inside its bracket, widened by the Sturm count's rounding.
        let lmax = self.diagonal_ratio();
        let mut fallback = vec![false; brackets.len()];
        for (k, v) in values.iter_mut().enumerate() {
            let (lo, hi) = brackets[k];
            // A polish that went to another mode lands a gap away; rounding of the count moves
            // the bracket by about ε λ_max (and a little more where pivot blocks were needed).
            let slack = (1e3 * f64::EPSILON * lmax).max(1e-7 * hi);
            if !(v.is_finite() && *v >= lo - slack && *v <= hi + slack) {
                *v = (lo * hi).sqrt();
                fallback[k] = true;
            }
        }
        Ok(Polished {
            values,
            vectors,
            fallback,
        })
    }

    /// Whether `values` (ascending) are exactly the lowest elastic eigenvalues, one for one:
    /// just below each run of values (closer than `tau`, relative) the count must be the run's
    /// first index, just above it the run's last index plus one.
    pub fn certify(&mut self, values: &[f64], tau: f64) -> Result<bool, FemError> {
        let n = values.len();
        let mut k0 = 0;
        while k0 < n {
            let mut k1 = k0;
            while k1 + 1 < n && values[k1 + 1] * (1.0 - tau) <= values[k1] * (1.0 + tau) {
                k1 += 1;
            }
            if !(values[k0] > 0.0 && values[k1].is_finite()) {
                return Ok(false);
            }
            let lo = self.probe(values[k0] * (1.0 - tau))?;
            let hi = self.probe(values[k1] * (1.0 + tau))?;
            if lo.count != k0 || hi.count != k1 + 1 {
                return Ok(false);
            }
            k0 = k1 + 1;
        }
        Ok(true)
    }

    /// The largest stiffness-to-mass ratio on the diagonal: a lower bound of the largest
    /// eigenvalue, and its order of magnitude.
    pub fn diagonal_ratio(&self) -> f64 {
        let (k, m) = (&self.sys.k, &self.sys.m);
        (0..k.order())
            .filter(|&i| m.diag(i) > 0.0)
            .map(|i| k.diag(i) / m.diag(i))
            .fold(0.0, f64::max)
    }
}

/// Polished eigenvalues with their vectors (scaled unknowns, `xᵀ M x = 1`).
#[derive(Debug, Clone)]
pub struct Polished {
    pub values: Vec<f64>,
    pub vectors: Vec<Vec<f64>>,
    /// Whether the value is the Sturm bracket's midpoint (the polish failed its check).
    pub fallback: Vec<bool>,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Remove from `x` its `M`-component along the M-normalized `v`.
fn m_orthogonalize(sys: &System, x: &mut [f64], v: &[f64], mx: &mut [f64]) {
    sys.m.mul(v, mx);
    let c = dot(x, mx);
    for (xi, vi) in x.iter_mut().zip(v) {
        *xi -= c * vi;
    }
}

fn normalize(sys: &System, x: &mut [f64], mx: &mut [f64]) -> Result<(), FemError> {
    sys.m.mul(x, mx);
    let mass = dot(x, mx);
    if !(mass.is_finite() && mass > 0.0) {
        return Err(FemError::Numerical {
            what: "a mode shape has no kinetic energy",
        });
    }
    let s = 1.0 / mass.sqrt();
    x.iter_mut().for_each(|v| *v *= s);
    Ok(())
}

/// Rayleigh–Ritz on the span of `vectors`: replace them by the Ritz vectors (M-normalized,
/// ascending) and write the Ritz values.
fn ritz(sys: &System, vectors: &mut [Vec<f64>], values: &mut [f64]) -> Result<(), FemError> {
    use nalgebra::{DMatrix, SymmetricEigen};
    let c = vectors.len();
    let n = sys.k.order();
    let mut mv = vec![vec![0.0; n]; c];
    for (v, out) in vectors.iter().zip(mv.iter_mut()) {
        sys.m.mul(v, out);
    }
    if c == 1 {
        values[0] = sys.strain(&vectors[0], &vectors[0]) / dot(&vectors[0], &mv[0]);
        return Ok(());
    }
    let kc = DMatrix::from_fn(c, c, |i, j| sys.strain(&vectors[i], &vectors[j]));
    let mc = DMatrix::from_fn(c, c, |i, j| {
        0.5 * (dot(&vectors[i], &mv[j]) + dot(&vectors[j], &mv[i]))
    });
    let chol = nalgebra::Cholesky::new(mc).ok_or(FemError::Numerical {
        what: "a cluster of modes is linearly dependent",
    })?;
    let l = chol.l();
    let linv = l.clone().try_inverse().ok_or(FemError::Numerical {
        what: "a cluster of modes is linearly dependent",
    })?;
    let a = &linv * kc * linv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..c).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    // Ritz vector j = Σ_i vectors_i (L⁻ᵀ z_j)_i.
    let coef = linv.transpose() * &eig.eigenvectors;
    let old: Vec<Vec<f64>> = vectors.to_vec();
    for (slot, &j) in order.iter().enumerate() {
        values[slot] = eig.eigenvalues[j];
        let v = &mut vectors[slot];
        v.iter_mut().for_each(|x| *x = 0.0);
        for (i, o) in old.iter().enumerate() {
            let f = coef[(i, j)];
            for (x, y) in v.iter_mut().zip(o) {
                *x += f * y;
            }
        }
    }
    Ok(())
}
