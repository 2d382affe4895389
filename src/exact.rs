//! Exact references for uniform wings (paper appendix C, and beyond it).
//!
//! * Closed forms for uniform cantilever and free-free beams in bending and torsion
//!   (REFERENCE_CASES.md §1).
//! * The **boundary determinant** of a uniform wing on a rigid half fuselage, for every case
//!   and coupling: the differential equations
//!   `EI y'''' = ω²(m y + me φ)`, `GJ φ'' = −ω²(me y + Im φ)` have six fundamental solutions
//!   `(y, φ) = (c_y, c_φ) f(x)` with `f'' = μ f`. For `me = 0` they are the paper's
//!   `y = C1 sinh px + C2 cosh px + C3 sin px + C4 cos px`, `φ = C5 sin qx + C6 cos qx`
//!   (`p⁴ = mω²/EI`, `q² = Im ω²/GJ`); for `me ≠ 0`, `μ` solves the cubic
//!   `EI GJ μ³ + EI Im ω² μ² − m GJ ω² μ − (m Im − me²) ω⁴ = 0`, which always has one positive
//!   root and two negative ones (one in `(−q², 0)`, one below `−q²`), with
//!   `(c_y, c_φ) = (GJ μ + Im ω², −me ω²)`.
//!   The free tip gives `y'' = y''' = φ' = 0`. At the root, the geometric constraints of the
//!   case (from [`crate::boundary::root_constraints`]) hold, and for every admissible root motion
//!   the virtual work of the root shear, moment and torque balances the fuselage inertia:
//!   for `δy(0)`: `EI y''' − ω²(mF h + mF eF θ)`, for `δy'(0)`: `−EI y'' − ω²(−sinΛ T_θ + cosΛ T_Φ)`,
//!   for `δφ(0)`: `−GJ φ' − ω²(cosΛ T_θ + sinΛ T_Φ)`, with `T_θ = mF eF h + IFP θ`,
//!   `T_Φ = IFR Φ`. This reproduces the root conditions of METHOD.md for every case (symmetric:
//!   `EI y'''(0) − ω² mF (y(0) + eF θ) = 0` and `EI y''(0) sinΛ − GJ φ'(0) cosΛ − ω²(mF eF y(0) + IFP θ) = 0`;
//!   antisymmetric: `EI y''(0) cosΛ + GJ φ'(0) sinΛ + ω² IFR Φ = 0`).
//!
//! Growing solutions are written as `e^{s(x−L)}` and `e^{−sx}` and each row is scaled by its
//! largest entry, so the determinant stays finite and keeps its sign; its zeros are bracketed on
//! a grid, refined by Brent's method, and a bracket whose "root" does not drive the determinant to
//! zero (a pole or jump) is rejected.

use std::f64::consts::PI;

use nalgebra::{DMatrix, SymmetricEigen};

use crate::basis::cantilever_beta;
use crate::boundary::root_constraints;
use crate::determinant::{SignedLog, brent, lu_determinant};
use crate::model::{Case, Coupling, Fuselage, Model};

/// ω_n of a uniform cantilever in bending: `β_n² √(EI/(m L⁴))`.
pub fn cantilever_bending(n: usize, ei: f64, m: f64, l: f64) -> f64 {
    cantilever_beta(n).powi(2) * (ei / (m * l.powi(4))).sqrt()
}

/// ω_n of a uniform cantilever in torsion: `(2n−1)π/2 · √(GJ/(Im L²))`.
pub fn cantilever_torsion(n: usize, gj: f64, im: f64, l: f64) -> f64 {
    (2.0 * n as f64 - 1.0) * PI / 2.0 * (gj / (im * l * l)).sqrt()
}

/// Root λ_k of `cos λ cosh λ = 1` (k = 1, 2, …; free-free beam).
pub fn free_free_lambda(k: usize) -> f64 {
    let mut b = (2.0 * k as f64 + 1.0) * PI / 2.0;
    for _ in 0..60 {
        let g = b.cos() - 1.0 / b.cosh();
        let dg = -b.sin() + b.tanh() / b.cosh();
        let step = g / dg;
        b -= step;
        if step.abs() < 1e-15 * b {
            break;
        }
    }
    b
}

/// ω_k of a uniform free-free beam of total length 2L in bending: `(λ_k/2)² √(EI/(m L⁴))`.
/// Odd k are symmetric about the centre, even k antisymmetric.
pub fn free_free_bending(k: usize, ei: f64, m: f64, l: f64) -> f64 {
    (free_free_lambda(k) / 2.0).powi(2) * (ei / (m * l.powi(4))).sqrt()
}

/// ω_k of a uniform free-free shaft of total length 2L in torsion: `kπ/(2L) √(GJ/Im)`.
/// Even k are symmetric about the centre, odd k antisymmetric.
pub fn free_free_torsion(k: usize, gj: f64, im: f64, l: f64) -> f64 {
    k as f64 * PI / (2.0 * l) * (gj / im).sqrt()
}

/// A uniform wing: the family the boundary determinant applies to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformWing {
    pub l: f64,
    pub sweep: f64,
    pub m: f64,
    pub me: f64,
    pub im: f64,
    pub ei: f64,
    pub gj: f64,
    pub fuselage: Fuselage,
}

impl UniformWing {
    /// The model as a uniform wing, or the reason it is not one.
    pub fn from_model(model: &Model) -> Result<UniformWing, String> {
        let s0 = model.stations[0];
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
        for (i, s) in model.stations.iter().enumerate() {
            if !(same(s.m, s0.m)
                && same(s.me, s0.me)
                && same(s.im, s0.im)
                && same(s.ei, s0.ei)
                && same(s.gj, s0.gj))
            {
                return Err(format!(
                    "the properties are not uniform (station {i} differs from the root)"
                ));
            }
        }
        if !model.point_masses.is_empty() {
            return Err("the wing carries point masses".into());
        }
        if model.suspension.stiffness != 0.0 {
            return Err("the airplane hangs on a suspension spring".into());
        }
        if s0.m <= 0.0 {
            return Err("the wing has no distributed mass".into());
        }
        Ok(UniformWing {
            l: model.semispan,
            sweep: model.sweep(),
            m: s0.m,
            me: s0.me,
            im: s0.im,
            ei: s0.ei,
            gj: s0.gj,
            fuselage: model.fuselage,
        })
    }

    /// Whether an exact solution applies to this case and coupling, or why not.
    pub fn supports(&self, _case: Case, coupling: Coupling) -> Result<(), String> {
        if coupling.has_torsion() && self.im <= 0.0 {
            return Err("the wing has no torsional inertia (Im = 0)".into());
        }
        Ok(())
    }

    /// The families `(μ, c_y, c_φ)` of fundamental solutions at ω (see the module docs).
    fn families(&self, omega: f64, coupling: Coupling) -> Vec<(f64, f64, f64)> {
        let w2 = omega * omega;
        let p2 = (self.m * w2 / self.ei).sqrt();
        let q2 = self.im * w2 / self.gj;
        match coupling {
            Coupling::Bending => vec![(p2, 1.0, 0.0), (-p2, 1.0, 0.0)],
            Coupling::Torsion => vec![(-q2, 0.0, 1.0)],
            Coupling::Coupled if self.me == 0.0 => {
                vec![(p2, 1.0, 0.0), (-p2, 1.0, 0.0), (-q2, 0.0, 1.0)]
            }
            Coupling::Coupled => {
                let (ei, gj, m, me, im) = (self.ei, self.gj, self.m, self.me, self.im);
                let f = |mu: f64| {
                    ei * gj * mu.powi(3) + ei * im * w2 * mu * mu
                        - m * gj * w2 * mu
                        - (m * im - me * me) * w2 * w2
                };
                let root = |mut a: f64, mut b: f64| {
                    // f(a) and f(b) have opposite signs: bisection to full precision.
                    let fa = f(a);
                    for _ in 0..200 {
                        let mid = 0.5 * (a + b);
                        if mid == a || mid == b {
                            break;
                        }
                        if (f(mid) > 0.0) == (fa > 0.0) {
                            a = mid;
                        } else {
                            b = mid;
                        }
                    }
                    0.5 * (a + b)
                };
                // f(0) < 0, f(−q²) = me² ω⁴ > 0, f(±∞) = ±∞.
                let mut hi = p2.max(q2).max(1e-300);
                while f(hi) <= 0.0 {
                    hi *= 2.0;
                }
                let mut lo = -2.0 * q2.max(p2).max(1e-300);
                while f(lo) >= 0.0 {
                    lo *= 2.0;
                }
                let mus = [root(0.0, hi), root(-q2, 0.0), root(lo, -q2)];
                mus.iter()
                    .map(|&mu| (mu, gj * mu + im * w2, -me * w2))
                    .collect()
            }
        }
    }

    /// The boundary matrix at ω: rows are conditions, columns fundamental solutions.
    pub fn boundary_matrix(&self, omega: f64, case: Case, coupling: Coupling) -> DMatrix<f64> {
        let l = self.l;
        let w2 = omega * omega;
        // State (y, y', y'', y''', φ, φ') of every solution at the root and the tip.
        let mut root_states = Vec::new();
        let mut tip_states = Vec::new();
        for (mu, cy, cp) in self.families(omega, coupling) {
            let s = mu.abs().sqrt();
            let derivs: [Box<dyn Fn(f64) -> [f64; 4]>; 2] = if mu > 0.0 {
                [
                    Box::new(move |x: f64| {
                        let e = (s * (x - l)).exp();
                        [e, s * e, s * s * e, s * s * s * e]
                    }),
                    Box::new(move |x: f64| {
                        let e = (-s * x).exp();
                        [e, -s * e, s * s * e, -s * s * s * e]
                    }),
                ]
            } else {
                [
                    Box::new(move |x: f64| {
                        let (sn, cs) = (s * x).sin_cos();
                        [sn, s * cs, -s * s * sn, -s * s * s * cs]
                    }),
                    Box::new(move |x: f64| {
                        let (sn, cs) = (s * x).sin_cos();
                        [cs, -s * sn, -s * s * cs, s * s * s * sn]
                    }),
                ]
            };
            for d in &derivs {
                let st = |x: f64| {
                    let f = d(x);
                    [
                        cy * f[0],
                        cy * f[1],
                        cy * f[2],
                        cy * f[3],
                        cp * f[0],
                        cp * f[1],
                    ]
                };
                root_states.push(st(0.0));
                tip_states.push(st(l));
            }
        }
        let ncol = root_states.len();
        let mut rows: Vec<Vec<f64>> = Vec::new();
        if coupling.has_bending() {
            rows.push(tip_states.iter().map(|s| s[2]).collect());
            rows.push(tip_states.iter().map(|s| s[3]).collect());
        }
        if coupling.has_torsion() {
            rows.push(tip_states.iter().map(|s| s[5]).collect());
        }
        // Root: active degrees of freedom among (y(0), y'(0), φ(0)).
        let active: Vec<usize> = match coupling {
            Coupling::Coupled => vec![0, 1, 2],
            Coupling::Bending => vec![0, 1],
            Coupling::Torsion => vec![2],
        };
        let (sn, cs) = self.sweep.sin_cos();
        let f = &self.fuselage;
        let generalized_force = |s: &[f64; 6]| -> [f64; 3] {
            let (y0, y1, phi0) = (s[0], s[1], s[4]);
            let theta = phi0 * cs - y1 * sn;
            let roll = phi0 * sn + y1 * cs;
            let t_h = f.mass * y0 + f.mass * f.e * theta;
            let t_theta = f.mass * f.e * y0 + f.pitch_inertia * theta;
            let t_roll = f.roll_inertia * roll;
            [
                self.ei * s[3] - w2 * t_h,
                -self.ei * s[2] - w2 * (-sn * t_theta + cs * t_roll),
                -self.gj * s[5] - w2 * (cs * t_theta + sn * t_roll),
            ]
        };
        // Constraints restricted to the active DOFs; split into range (constraints) and null
        // space (free variations, whose virtual work must vanish).
        let g_rows = root_constraints(case, self.sweep);
        let na = active.len();
        let mut gtg = DMatrix::<f64>::zeros(na, na);
        for r in &g_rows {
            for (a, &i) in active.iter().enumerate() {
                for (b, &j) in active.iter().enumerate() {
                    gtg[(a, b)] += r[i] * r[j];
                }
            }
        }
        let eig = SymmetricEigen::new(gtg);
        let scale = eig.eigenvalues.iter().cloned().fold(0.0, f64::max);
        for k in 0..na {
            let v: Vec<f64> = (0..na).map(|a| eig.eigenvectors[(a, k)]).collect();
            if scale > 0.0 && eig.eigenvalues[k] > 1e-12 * scale {
                // Constraint: vᵀ u = 0.
                rows.push(
                    root_states
                        .iter()
                        .map(|s| {
                            let u = [s[0], s[1], s[4]];
                            active.iter().zip(&v).map(|(&i, vi)| vi * u[i]).sum()
                        })
                        .collect(),
                );
            } else {
                // Natural condition: vᵀ F = 0.
                rows.push(
                    root_states
                        .iter()
                        .map(|s| {
                            let fo = generalized_force(s);
                            active.iter().zip(&v).map(|(&i, vi)| vi * fo[i]).sum()
                        })
                        .collect(),
                );
            }
        }
        let mut b = DMatrix::zeros(rows.len(), ncol);
        for (i, r) in rows.iter().enumerate() {
            let max = r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let max = if max > 0.0 { max } else { 1.0 };
            for (j, v) in r.iter().enumerate() {
                b[(i, j)] = v / max;
            }
        }
        b
    }

    /// The scaled boundary determinant at ω.
    pub fn determinant(&self, omega: f64, case: Case, coupling: Coupling) -> SignedLog {
        lu_determinant(self.boundary_matrix(omega, case, coupling))
    }

    /// Exact elastic frequencies (rad/s) in `(omega_max/grid, omega_max]`, ascending.
    pub fn frequencies(
        &self,
        case: Case,
        coupling: Coupling,
        omega_max: f64,
        grid: usize,
    ) -> Result<Vec<f64>, String> {
        self.supports(case, coupling)?;
        if case == Case::Symmetric && coupling == Coupling::Torsion && self.sweep.sin() != 0.0 {
            return Err("torsion-only symmetric analysis needs sweep_deg = 0".into());
        }
        let grid = grid.max(10);
        let det = |w: f64| self.determinant(w, case, coupling);
        let mut roots = Vec::new();
        let mut prev_w = omega_max / grid as f64;
        let mut prev = det(prev_w);
        for i in 2..=grid {
            let w = omega_max * i as f64 / grid as f64;
            let d = det(w);
            if d.sign == 0.0 {
                roots.push(w);
            } else if prev.sign * d.sign < 0.0 {
                let r = brent(&det, prev_w, w);
                let at = det(r);
                // A root drives the scaled determinant to rounding level; a pole or jump does not.
                if at.sign == 0.0 || at.log10 < prev.log10.max(d.log10) - 6.0 {
                    roots.push(r);
                }
            }
            prev_w = w;
            prev = d;
        }
        Ok(roots)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_free_lambdas() {
        let want = [
            4.730_040_745,
            7.853_204_624,
            10.995_607_838,
            14.137_165_491,
            17.278_759_657,
        ];
        for (k, w) in want.iter().enumerate() {
            assert!((free_free_lambda(k + 1) - w).abs() < 1e-8);
        }
    }
}

/// Ritz against exact, mode by mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Exact ω (rad/s) for each compared Ritz elastic mode, in order; empty when the search did
    /// not bracket every root (see `note`).
    pub exact: Vec<f64>,
    /// Why some roots could not be paired, when that happened.
    pub note: Option<String>,
}

/// Pair the given Ritz elastic frequencies (ascending, rad/s) with exact roots. Ritz
/// frequencies are upper bounds, so the first K exact roots lie below the K-th Ritz one: the
/// search runs up to just above it, on a grid refined up to `refinements` times while roots are
/// missing. If some are still missing, nothing is paired (a shifted pairing would print wrong
/// numbers) and the note says so.
pub fn compare(
    wing: &UniformWing,
    case: Case,
    coupling: Coupling,
    ritz: &[f64],
    grid: usize,
    refinements: usize,
) -> Result<Comparison, String> {
    let Some(&top) = ritz.last() else {
        return Err("the Ritz solution has no elastic mode to compare".into());
    };
    let omega_max = 1.02 * top;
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
            note: Some(format!(
                "the exact root search bracketed only {} of the {} roots below {:.6} Hz on a {grid}-point grid \
                 (roots closer than the grid step, or repeated): no exact values are paired",
                roots.len(),
                ritz.len(),
                omega_max / (2.0 * PI)
            )),
        });
    }
    roots.truncate(ritz.len());
    Ok(Comparison {
        exact: roots,
        note: None,
    })
}
