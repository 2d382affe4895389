//! The p-k problem at one speed: the solver's set-up, the roots at rest, Newton's method on
//! one root, and the candidate roots from the eigenvalues of the quasi-steady pencil.

use nalgebra::{Complex, DMatrix};

use super::super::FlutterError;
use super::super::strips::ModalAero;
use super::super::track::{
    C64, CMatrix, CVector, assign, eigenvalues_complex, eigenvalues_real, mac, null_vector, solve,
};
use super::{
    FLOOR, GRID_TOL, K_START, MAC_FLOOR, NEWTON_MAX_ITERATIONS, OMEGA_MIN, PkStats, QUADRATIC_TOL,
    Root, Solver,
};

impl<'a> Solver<'a> {
    pub(crate) fn new(modal: &'a ModalAero) -> Solver<'a> {
        let scale = modal.omega_scale();
        let n = modal.n();
        let lowest = modal
            .omega
            .iter()
            .zip(&modal.rigid)
            .filter(|(_, r)| !**r)
            .map(|(w, _)| *w)
            .fold(f64::INFINITY, f64::min);
        let lowest = if lowest.is_finite() && lowest > 0.0 {
            lowest
        } else {
            scale
        };
        let g: Vec<f64> = (0..n)
            .map(|i| modal.structural_damping[i] * modal.omega[i] * modal.omega[i])
            .collect();
        Solver {
            modal,
            scale,
            omega_min: OMEGA_MIN * scale,
            tol: GRID_TOL * scale,
            floor: FLOOR * lowest,
            damped: g.iter().any(|&x| x != 0.0),
            sampling: false,
            g,
            stats: PkStats::default(),
            warnings: Vec::new(),
            d: DMatrix::zeros(n, n),
            e: DMatrix::zeros(n, n),
            j: CMatrix::zeros(n + 1, n + 1),
            r: CVector::zeros(n + 1),
        }
    }

    /// The first speed of the march: the lowest elastic mode at reduced frequency
    /// [`K_START`].
    pub(super) fn first_speed(&self) -> f64 {
        self.floor / FLOOR * self.modal.b_ref / K_START
    }

    /// The roots as `V → 0⁺`: the circulatory forces vanish with V and the air's apparent
    /// mass stays, so the elastic branches start from the modes of `K x = ω² (I + ρN₀) x`,
    /// each given to the wind-off mode it matches best (optimal MAC assignment); the rigid
    /// ones from zero, along their own modes. In vacuum these are the wind-off modes exactly.
    pub(super) fn rest(&self) -> Vec<Root> {
        let modal = self.modal;
        let n = modal.n();
        let unit = |b: usize| CVector::from_fn(n, |i, _| C64::new(f64::from(i == b), 0.0));
        let wind_off = |b: usize| {
            let real = modal.rigid[b] || modal.omega[b] <= self.omega_min;
            Root {
                p: if real {
                    C64::new(0.0, 0.0)
                } else {
                    Complex::new(0.0, modal.omega[b])
                },
                x: unit(b),
                real,
                converged: true,
            }
        };
        let mut rest: Vec<Root> = (0..n).map(wind_off).collect();
        let Some(air) = modal.still_air_modes() else {
            return rest;
        };
        let elastic: Vec<usize> = (0..n).filter(|&b| !rest[b].real).collect();
        // The rigid-body modes keep zero frequency in still air: the elastic modes are the
        // highest ones.
        let mut air = air;
        air.sort_by(|a, b| b.0.total_cmp(&a.0));
        let found: Vec<(f64, CVector)> = air
            .into_iter()
            .take(elastic.len())
            .map(|(w, x)| (w, x.map(|v| C64::new(v, 0.0))))
            .collect();
        if found.len() < elastic.len() || found.iter().any(|(w, _)| *w <= self.omega_min) {
            return rest;
        }
        let cost: Vec<Vec<f64>> = elastic
            .iter()
            .map(|&b| {
                found
                    .iter()
                    .map(|(_, x)| 1.0 - mac(&rest[b].x, x))
                    .collect()
            })
            .collect();
        for (i, c) in assign(&cost).into_iter().enumerate() {
            let (w, x) = &found[c];
            let b = elastic[i];
            let norm = x.norm();
            rest[b] = Root {
                p: C64::new(0.0, *w),
                x: x / C64::new(norm, 0.0),
                real: false,
                converged: true,
            };
        }
        rest
    }

    /// Newton's method for one root at speed `v` from `start`; `None` when it does not
    /// converge, leaves the real/oscillatory kind of the start, or goes non-finite.
    pub(super) fn newton(&mut self, v: f64, start: &Root) -> Option<Root> {
        self.newton_to(v, start, self.tol)
    }

    /// [`Self::newton`] with the step tolerance `tol` (absolute, on p).
    pub(super) fn newton_to(&mut self, v: f64, start: &Root, tol: f64) -> Option<Root> {
        let n = self.modal.n();
        let real = start.real;
        if real && start.p == C64::new(0.0, 0.0) {
            // A root at exactly zero: the free airplane's altitude root, which the flight-path
            // root (pitch with the sink rate that leaves the upwash unchanged) joins as a
            // defective double root, where Newton converges only linearly. It is exact when
            // the quasi-steady stiffness is singular, with its null vector as eigenvector.
            self.modal.pk_into(v, 0.0, &mut self.d, &mut self.e);
            let e = CMatrix::from_fn(n, n, |i, j| C64::new(self.e[(i, j)], 0.0));
            if let Some(x) = null_vector(&e) {
                let residual = (&e * &x).norm();
                if residual <= 1e-11 * e.norm() && mac(&start.x, &x) >= MAC_FLOOR {
                    return Some(Root {
                        p: C64::new(0.0, 0.0),
                        x,
                        real,
                        converged: true,
                    });
                }
            }
        }
        let mut p = start.p;
        if real {
            p.im = 0.0;
        }
        let mut x = start.x.clone();
        let norm = x.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        x /= C64::new(norm, 0.0);
        let c = x.clone();
        let one = C64::new(1.0, 0.0);
        let mut last = f64::INFINITY;
        // For the table's speeds (started from the march's own roots, interpolated) and the
        // march's oscillating roots; not for the march's real roots (near-defective pairs
        // converge linearly) nor while refining (near a coalescence of roots the square of the
        // step is no bound).
        let quadratic = if self.sampling || (!real && tol >= self.tol) {
            QUADRATIC_TOL * self.scale
        } else {
            tol
        };
        for _ in 0..NEWTON_MAX_ITERATIONS {
            let omega = if real { 0.0 } else { p.im };
            if !real && omega < self.omega_min {
                return None;
            }
            self.modal.pk_into(v, omega, &mut self.d, &mut self.e);
            self.stats.newton_steps += 1;
            let (d, e, j, r) = (&self.d, &self.e, &mut self.j, &mut self.r);
            let p2 = p * p;
            for col in 0..n {
                for row in 0..n {
                    j[(row, col)] = p * d[(row, col)] + e[(row, col)];
                }
                j[(col, col)] += p2;
                if !real {
                    // The structural damping: K(1 + ig) on an oscillating root.
                    j[(col, col)] += C64::new(0.0, self.g[col]);
                }
            }
            for row in 0..n {
                let mut fx = C64::new(0.0, 0.0);
                let mut dx = C64::new(0.0, 0.0);
                for col in 0..n {
                    fx += j[(row, col)] * x[col];
                    dx += x[col] * d[(row, col)];
                }
                r[row] = -fx;
                j[(row, n)] = p * x[row] * 2.0 + dx;
            }
            for col in 0..n {
                j[(n, col)] = c[col].conj();
            }
            j[(n, n)] = C64::new(0.0, 0.0);
            r[n] = one - c.dotc(&x);
            if !solve(j, r) {
                return None;
            }
            let dp = r[n];
            for i in 0..n {
                x[i] += r[i];
            }
            p += dp;
            if real {
                p.im = 0.0;
            }
            if !(p.re.is_finite() && p.im.is_finite()) {
                return None;
            }
            let step = dp.norm();
            let done = step <= tol || (step <= quadratic && step <= 1e-2 * last);
            last = step;
            if done {
                let norm = x.norm();
                if !(norm > 0.0 && norm.is_finite()) {
                    return None;
                }
                x /= C64::new(norm, 0.0);
                if !real && p.im < self.omega_min {
                    return None;
                }
                return Some(Root {
                    p,
                    x,
                    real,
                    converged: true,
                });
            }
        }
        None
    }

    /// `p² I + p D + E` at the matrices `d`, `e`, with the structural damping unless
    /// `undamped`.
    pub(super) fn pencil(
        &self,
        d: &DMatrix<f64>,
        e: &DMatrix<f64>,
        p: C64,
        undamped: bool,
    ) -> CMatrix {
        let n = self.modal.n();
        CMatrix::from_fn(n, n, |i, j| {
            let mut z = p * d[(i, j)] + e[(i, j)];
            if i == j {
                z += p * p;
                if !undamped {
                    z += C64::new(0.0, self.g[i]);
                }
            }
            z
        })
    }

    /// The undamped state-space matrix of `p² + D p + E` in `p̂ = p/s`: `[0 I; −E/s² −D/s]`,
    /// whose entries are of order one.
    pub(super) fn state_space(&self, d: &DMatrix<f64>, e: &DMatrix<f64>) -> DMatrix<f64> {
        let n = self.modal.n();
        let s = self.scale;
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -e[(i, j)] / (s * s);
                a[(n + i, n + j)] = -d[(i, j)] / s;
            }
        }
        a
    }

    /// Every root with Im p ≥ 0 of the state-space matrix at speed `v` with the aerodynamics
    /// taken at frequency `omega`, each with its eigenvector.
    pub(super) fn candidates(&self, v: f64, omega: f64) -> Result<Vec<Root>, FlutterError> {
        let n = self.modal.n();
        let s = self.scale;
        let (d, e) = self.modal.pk_matrices(v, omega);
        let damped = self.damped && omega > 0.0;
        // p = s·p̂: [0 I; −E/s² −D/s] keeps the entries of order one.
        let eig = if damped {
            let mut a = CMatrix::zeros(2 * n, 2 * n);
            for i in 0..n {
                a[(i, n + i)] = C64::new(1.0, 0.0);
                for j in 0..n {
                    let g = if i == j { self.g[i] } else { 0.0 };
                    a[(n + i, j)] = -C64::new(e[(i, j)], g) / (s * s);
                    a[(n + i, n + j)] = C64::new(-d[(i, j)] / s, 0.0);
                }
            }
            eigenvalues_complex(a, "p-k state-space matrix")?
        } else {
            eigenvalues_real(self.state_space(&d, &e), "p-k state-space matrix")?
        };
        let mut out = Vec::new();
        for l in eig {
            let mut p = l * s;
            if p.im < -self.omega_min {
                continue;
            }
            let real = p.im.abs() <= self.omega_min;
            if real {
                if damped {
                    // Structural damping acts on oscillating roots only: a real root is a
                    // root of the undamped quasi-steady problem, found there.
                    continue;
                }
                p.im = 0.0;
            }
            let f = self.pencil(&d, &e, p, !damped);
            let x = null_vector(&f).ok_or(FlutterError::NonFinite {
                what: "a p-k eigenvector",
            })?;
            out.push(Root {
                p,
                x,
                real,
                converged: false,
            });
        }
        if damped {
            out.extend(self.candidates(v, 0.0)?.into_iter().filter(|r| r.real));
        }
        Ok(out)
    }
}
