//! The boundary determinant of a uniform wing on a rigid half fuselage, for every case and
//! coupling (`docs/method.md` §"Boundary determinant").
//!
//! The differential equations `EI y'''' = ω²(m y + me φ)`, `GJ φ'' = −ω²(me y + Im φ)` have six
//! fundamental solutions `(y, φ) = (c_y, c_φ) f(x)` with `f'' = μ f`. For `me = 0` they are the
//! paper's `y = C1 sinh px + C2 cosh px + C3 sin px + C4 cos px`, `φ = C5 sin qx + C6 cos qx`
//! (`p⁴ = mω²/EI`, `q² = Im ω²/GJ`); for `me ≠ 0`, `μ` solves the cubic
//! `EI GJ μ³ + EI Im ω² μ² − m GJ ω² μ − (m Im − me²) ω⁴ = 0`, which always has one positive
//! root and two negative ones (one in `(−q², 0)`, one below `−q²`), with
//! `(c_y, c_φ) = (GJ μ + Im ω², −me ω²)`.
//!
//! The free tip gives `y'' = y''' = φ' = 0`. At the root, the geometric constraints of the case
//! (from [`crate::boundary::root_constraints`]) hold, and for every admissible root motion the
//! virtual work of the root shear, moment and torque balances the fuselage inertia: for `δy(0)`:
//! `EI y''' − ω²(mF h + mF eF θ)`, for `δy'(0)`: `−EI y'' − ω²(−sinΛ T_θ + cosΛ T_Φ)`, for
//! `δφ(0)`: `−GJ φ' − ω²(cosΛ T_θ + sinΛ T_Φ)`, with `T_θ = mF eF h + IFP θ`, `T_Φ = IFR Φ`.
//! This reproduces the root conditions of `docs/method.md` §"Root conditions" for every case
//! (symmetric: `EI y'''(0) − ω² mF (y(0) + eF θ) = 0` and
//! `EI y''(0) sinΛ − GJ φ'(0) cosΛ − ω²(mF eF y(0) + IFP θ) = 0`; antisymmetric:
//! `EI y''(0) cosΛ + GJ φ'(0) sinΛ + ω² IFR Φ = 0`).
//!
//! Growing solutions are written as `e^{s(x−L)}` and `e^{−sx}` and each row is scaled by its
//! largest entry, so the determinant stays finite and keeps its sign; its zeros are bracketed on
//! a grid, refined by Brent's method, and a bracket whose "root" does not drive the determinant
//! to zero (a pole or jump) is rejected.

use nalgebra::{DMatrix, SymmetricEigen};

use crate::boundary::root_constraints;
use crate::determinant::{SignedLog, brent, lu_determinant};
use crate::exact::NoExact;

/// Below this fraction of `m Im`, `m Im − me²` counts as zero for the exact solution (see
/// [`UniformWing::supports`]).
const SINGULAR_MASS: f64 = 1e-6;
use crate::model::{Case, Coupling, Fuselage, Model};
use crate::roots::bisect;

/// Relative difference below which two station values count as equal (uniform).
const UNIFORM_TOLERANCE: f64 = 1e-12;
/// Eigenvalues of the constraint Gram matrix below this fraction of the largest are free
/// directions of the root motion (the Gram matrix of unit-norm rows has eigenvalues 0 or O(1)).
const CONSTRAINT_RANK: f64 = 1e-12;
/// A bracketed sign change is a root when the determinant there falls at least this many
/// decades below its values at the bracket's ends; a pole or a jump does not.
const ROOT_DROP_DECADES: f64 = 6.0;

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
    /// The suspension spring `(α, eα)`: it acts in the symmetric case only, where the exact
    /// solutions do not cover it.
    pub spring: (f64, f64),
}

/// `(y, y', y'', y''', φ, φ')` of a fundamental solution at one point.
pub(super) type State = [f64; 6];

/// One fundamental solution `(y, φ) = (c_y, c_φ) f(x)`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Fundamental {
    /// `f'' = μ f`, `s = √|μ|`.
    s: f64,
    shape: Shape,
    cy: f64,
    cp: f64,
}

/// The function `f` of a fundamental solution.
#[derive(Debug, Clone, Copy)]
enum Shape {
    /// `e^{s(x−L)}` (μ > 0), scaled to 1 at the tip.
    Growing { l: f64 },
    /// `e^{−sx}` (μ > 0).
    Decaying,
    /// `sin sx` (μ ≤ 0).
    Sine,
    /// `cos sx` (μ ≤ 0).
    Cosine,
}

impl Fundamental {
    /// `f, f', f'', f'''` at x.
    fn derivatives(&self, x: f64) -> [f64; 4] {
        let s = self.s;
        match self.shape {
            Shape::Growing { l } => {
                let e = (s * (x - l)).exp();
                [e, s * e, s * s * e, s * s * s * e]
            }
            Shape::Decaying => {
                let e = (-s * x).exp();
                [e, -s * e, s * s * e, -s * s * s * e]
            }
            Shape::Sine => {
                let (sn, cs) = (s * x).sin_cos();
                [sn, s * cs, -s * s * sn, -s * s * s * cs]
            }
            Shape::Cosine => {
                let (sn, cs) = (s * x).sin_cos();
                [cs, -s * sn, -s * s * cs, s * s * s * sn]
            }
        }
    }

    pub(super) fn state(&self, x: f64) -> State {
        let f = self.derivatives(x);
        let (cy, cp) = (self.cy, self.cp);
        [
            cy * f[0],
            cy * f[1],
            cy * f[2],
            cy * f[3],
            cp * f[0],
            cp * f[1],
        ]
    }
}

impl UniformWing {
    /// The model as a uniform wing, or the reason it is not one.
    pub fn from_model(model: &Model) -> Result<UniformWing, NoExact> {
        let s0 = model.stations[0];
        let same = |a: f64, b: f64| (a - b).abs() <= UNIFORM_TOLERANCE * a.abs().max(b.abs());
        for (i, s) in model.stations.iter().enumerate() {
            if !(same(s.m, s0.m)
                && same(s.me, s0.me)
                && same(s.im, s0.im)
                && same(s.ei, s0.ei)
                && same(s.gj, s0.gj))
            {
                return Err(NoExact::NotUniform { station: i });
            }
        }
        if !model.point_masses.is_empty() {
            return Err(NoExact::PointMasses);
        }
        if s0.m <= 0.0 {
            return Err(NoExact::NoDistributedMass);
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
            spring: (model.suspension.stiffness, model.suspension.e),
        })
    }

    /// Whether an exact solution applies to this case and coupling, or why not.
    pub fn supports(&self, case: Case, coupling: Coupling) -> Result<(), NoExact> {
        if coupling.has_torsion() && self.im <= 0.0 {
            return Err(NoExact::NoTorsionalInertia);
        }
        // With `m Im = me²` (all the section's mass on one line) the cubic has the root μ = 0,
        // whose solutions are polynomials, not the sines and exponentials used here; close to
        // it that root is lost to cancellation. A relative margin of 1e-6 keeps the constant
        // term `m Im − me²` good to about 1e-10 (the rounding of `m Im` is 1e-16 of it).
        if coupling == Coupling::Coupled
            && self.me != 0.0
            && 1.0 - (self.me / self.m) * (self.me / self.im) <= SINGULAR_MASS
        {
            return Err(NoExact::SingularSectionMass);
        }
        if case == Case::Symmetric && coupling == Coupling::Torsion && self.sweep.sin() != 0.0 {
            return Err(NoExact::NeedsUnswept { case, coupling });
        }
        // The spring acts in the symmetric case, unless the analysis moves nothing it holds
        // (torsion only with the spring on the elastic axis).
        let (alpha, e) = self.spring;
        if case == Case::Symmetric && alpha > 0.0 && (coupling.has_bending() || e != 0.0) {
            return Err(NoExact::Spring);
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
            Coupling::Coupled => self
                .coupled_mus(w2, p2, q2)
                .iter()
                .map(|&mu| (mu, self.gj * mu + self.im * w2, -self.me * w2))
                .collect(),
        }
    }

    /// The three roots μ of the cubic of the mass-coupled equations, each to full precision.
    fn coupled_mus(&self, w2: f64, p2: f64, q2: f64) -> [f64; 3] {
        let (ei, gj, m, me, im) = (self.ei, self.gj, self.m, self.me, self.im);
        let f = |mu: f64| {
            ei * gj * mu.powi(3) + ei * im * w2 * mu * mu
                - m * gj * w2 * mu
                - (m * im - me * me) * w2 * w2
        };
        // f(0) < 0, f(−q²) = me² ω⁴ > 0, f(±∞) = ±∞: each bracket holds one sign change, so
        // bisection cannot fail; a failure (non-finite data) gives NaN, which the determinant
        // then carries to its caller.
        let mut hi = p2.max(q2).max(1e-300);
        while f(hi) <= 0.0 {
            hi *= 2.0;
        }
        let mut lo = -2.0 * q2.max(p2).max(1e-300);
        while f(lo) >= 0.0 {
            lo *= 2.0;
        }
        let root = |a: f64, b: f64| bisect(f, a, b).unwrap_or(f64::NAN);
        [root(0.0, hi), root(-q2, 0.0), root(lo, -q2)]
    }

    /// The six (or fewer, uncoupled) fundamental solutions at ω.
    pub(super) fn fundamentals(&self, omega: f64, coupling: Coupling) -> Vec<Fundamental> {
        let mut out = Vec::with_capacity(6);
        for (mu, cy, cp) in self.families(omega, coupling) {
            let s = mu.abs().sqrt();
            let shapes = if mu > 0.0 {
                [Shape::Growing { l: self.l }, Shape::Decaying]
            } else {
                [Shape::Sine, Shape::Cosine]
            };
            out.extend(shapes.map(|shape| Fundamental { s, shape, cy, cp }));
        }
        out
    }

    /// The boundary matrix at ω: rows are conditions, columns fundamental solutions.
    pub fn boundary_matrix(&self, omega: f64, case: Case, coupling: Coupling) -> DMatrix<f64> {
        let sols = self.fundamentals(omega, coupling);
        let root: Vec<State> = sols.iter().map(|f| f.state(0.0)).collect();
        let tip: Vec<State> = sols.iter().map(|f| f.state(self.l)).collect();
        let mut rows = tip_rows(&tip, coupling);
        rows.extend(self.root_rows(&root, omega, case, coupling));
        scaled(&rows, sols.len())
    }

    /// The generalized root forces `(δy(0), δy'(0), δφ(0))` of a state at ω: structural root
    /// shear, moment and torque less the fuselage inertia.
    fn generalized_force(&self, s: &State, w2: f64) -> [f64; 3] {
        let (sn, cs) = self.sweep.sin_cos();
        let f = &self.fuselage;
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
    }

    /// Root rows: for each direction of the active root motion, either a geometric constraint
    /// (`vᵀu = 0`) or, where the motion is free, the natural condition (`vᵀF = 0`).
    fn root_rows(
        &self,
        root: &[State],
        omega: f64,
        case: Case,
        coupling: Coupling,
    ) -> Vec<Vec<f64>> {
        let w2 = omega * omega;
        let active = active_root_dofs(coupling);
        root_directions(case, coupling, self.sweep)
            .into_iter()
            .map(|(v, constrained)| {
                root.iter()
                    .map(|s| {
                        let along = |x: [f64; 3]| -> f64 {
                            active.iter().zip(&v).map(|(&i, vi)| vi * x[i]).sum()
                        };
                        if constrained {
                            along([s[0], s[1], s[4]])
                        } else {
                            along(self.generalized_force(s, w2))
                        }
                    })
                    .collect()
            })
            .collect()
    }

    /// The scaled boundary determinant at ω.
    pub fn determinant(&self, omega: f64, case: Case, coupling: Coupling) -> SignedLog {
        lu_determinant(self.boundary_matrix(omega, case, coupling))
    }

    /// Exact elastic frequencies (rad/s) in `(0, omega_max]`, ascending, every one of them
    /// (see [`Self::roots`]); `grid` is the fallback scan's when they cannot be counted.
    pub fn frequencies(
        &self,
        case: Case,
        coupling: Coupling,
        omega_max: f64,
        grid: usize,
    ) -> Result<Vec<f64>, NoExact> {
        Ok(self.roots(case, coupling, omega_max, grid)?.omega)
    }

    /// Exact elastic frequencies (rad/s) in `(omega_min, omega_max]`, ascending.
    pub fn frequencies_from(
        &self,
        case: Case,
        coupling: Coupling,
        omega_min: f64,
        omega_max: f64,
        grid: usize,
    ) -> Result<Vec<f64>, NoExact> {
        let mut r = self.roots(case, coupling, omega_max, grid)?.omega;
        if omega_min.is_finite() {
            r.retain(|&w| w > omega_min);
        }
        Ok(r)
    }

    /// Every elastic root in `(0, omega_max]`: counted below `omega_max` exactly
    /// ([`Self::count_below`], Wittrick–Williams), isolated by bisection on the count (so two
    /// roots however close are two brackets), and refined by Brent's method on the boundary
    /// determinant where it changes sign across the bracket, by bisection on the count to
    /// 1e-14 where it does not. A repeated root appears as many times as its multiplicity.
    /// When the count is out of reach (more than [`super::MAX_MEMBERS`] members), the roots
    /// come from a scan of the determinant's sign on `grid` points and are marked uncertified.
    pub fn roots(
        &self,
        case: Case,
        coupling: Coupling,
        omega_max: f64,
        grid: usize,
    ) -> Result<ExactRoots, NoExact> {
        self.supports(case, coupling)?;
        let rigid = self.rigid_count(case, coupling);
        let count = |w: f64| self.count_below(w, case, coupling);
        let Some(total) = count(omega_max) else {
            return Ok(ExactRoots {
                omega: self.scan(case, coupling, omega_max, grid),
                certified: false,
            });
        };
        let elastic = total.saturating_sub(rigid);
        if elastic == 0 {
            return Ok(ExactRoots {
                omega: Vec::new(),
                certified: true,
            });
        }
        // A lower end with no elastic root below it.
        let mut lo = omega_max;
        let mut c_lo = total;
        for _ in 0..MAX_HALVINGS {
            if c_lo <= rigid {
                break;
            }
            lo *= 0.5;
            c_lo = count(lo).unwrap_or(total);
        }
        if c_lo > rigid {
            return Ok(ExactRoots {
                omega: self.scan(case, coupling, omega_max, grid),
                certified: false,
            });
        }
        let det = |w: f64| self.determinant(w, case, coupling);
        let mut roots = Vec::with_capacity(elastic);
        // Brackets (a, b] with their counts, isolated by bisection.
        let mut stack = vec![(lo, c_lo, omega_max, total)];
        let mut certified = true;
        while let Some((a, ca, b, cb)) = stack.pop() {
            if cb <= ca {
                continue;
            }
            if b - a <= ISOLATED * b {
                // Coincident to the bracket's width: a repeated root.
                roots.extend(std::iter::repeat_n(0.5 * (a + b), cb - ca));
                continue;
            }
            if cb - ca == 1 {
                roots.push(self.refine(&det, &count, a, ca, b));
                continue;
            }
            let mid = 0.5 * (a + b);
            match count(mid) {
                Some(cm) => {
                    let cm = cm.clamp(ca, cb);
                    stack.push((a, ca, mid, cm));
                    stack.push((mid, cm, b, cb));
                }
                None => {
                    certified = false;
                    roots.extend(std::iter::repeat_n(mid, cb - ca));
                }
            }
        }
        roots.sort_by(f64::total_cmp);
        Ok(ExactRoots {
            omega: roots,
            certified,
        })
    }

    /// The `k`-th elastic root (1-based, ascending), found by bisection on the count from
    /// `hint` (any frequency; the bracket grows from it), `None` when it cannot be counted.
    pub fn nth_root(&self, case: Case, coupling: Coupling, k: usize, hint: f64) -> Option<f64> {
        let rigid = self.rigid_count(case, coupling);
        let want = rigid + k;
        let count = |w: f64| self.count_below(w, case, coupling);
        let mut hi = hint.max(f64::MIN_POSITIVE);
        let mut c_hi = count(hi)?;
        for _ in 0..MAX_HALVINGS {
            if c_hi >= want {
                break;
            }
            hi *= 2.0;
            c_hi = count(hi)?;
        }
        if c_hi < want {
            return None;
        }
        let mut lo = hi;
        let mut c_lo = c_hi;
        for _ in 0..MAX_HALVINGS {
            if c_lo < want {
                break;
            }
            lo *= 0.5;
            c_lo = count(lo)?;
        }
        if c_lo >= want {
            return None;
        }
        // Narrow to a bracket holding that root alone, or to a repeated one.
        let (mut a, mut ca, mut b, mut cb) = (lo, c_lo, hi, c_hi);
        while !(ca + 1 == want && cb == want) {
            if b - a <= ISOLATED * b {
                return Some(0.5 * (a + b));
            }
            let mid = 0.5 * (a + b);
            let cm = count(mid)?;
            if cm >= want {
                (b, cb) = (mid, cm);
            } else {
                (a, ca) = (mid, cm);
            }
        }
        let det = |w: f64| self.determinant(w, case, coupling);
        Some(self.refine(&det, &count, a, ca, b))
    }

    /// The one root in `(a, b]` (counts `ca`, `ca + 1`).
    fn refine(
        &self,
        det: &dyn Fn(f64) -> SignedLog,
        count: &dyn Fn(f64) -> Option<usize>,
        mut a: f64,
        ca: usize,
        mut b: f64,
    ) -> f64 {
        let (da, db) = (det(a), det(b));
        if da.sign * db.sign < 0.0
            && let Ok(r) = brent(det, a, b)
            && r > a
            && r <= b
        {
            return r;
        }
        // No usable sign change (a pole of the scaled determinant in the bracket, or a root
        // at its end): bisection on the count.
        for _ in 0..200 {
            if b - a <= 1e-14 * b {
                break;
            }
            let mid = 0.5 * (a + b);
            match count(mid) {
                Some(c) if c > ca => b = mid,
                Some(_) => a = mid,
                None => break,
            }
        }
        0.5 * (a + b)
    }

    /// The roots a scan of the determinant's sign finds on an equally spaced grid (the
    /// fallback where the count is out of reach; two roots within one step are missed).
    fn scan(&self, case: Case, coupling: Coupling, omega_max: f64, grid: usize) -> Vec<f64> {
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
            } else if prev.sign * d.sign < 0.0
                && let Ok(r) = brent(&det, prev_w, w)
            {
                let at = det(r);
                // A root drives the scaled determinant to rounding level; a pole or jump does not.
                if at.sign == 0.0 || at.log10 < prev.log10.max(d.log10) - ROOT_DROP_DECADES {
                    roots.push(r);
                }
            }
            prev_w = w;
            prev = d;
        }
        roots
    }
}

/// The exact roots of a uniform wing in a range, and whether every one is certified by the
/// count (none missed, none counted twice).
#[derive(Debug, Clone, PartialEq)]
pub struct ExactRoots {
    /// Elastic circular frequencies, rad/s, ascending.
    pub omega: Vec<f64>,
    /// Whether the count certified them; `false` for the scan's roots.
    pub certified: bool,
}

/// Halvings at most of the search's lower end while elastic roots lie below it.
const MAX_HALVINGS: usize = 1100;
/// Brackets narrower than this (relative) hold a repeated root.
const ISOLATED: f64 = 1e-13;

/// The free tip: `y'' = y''' = 0` where there is bending, `φ' = 0` where there is twist.
fn tip_rows(tip: &[State], coupling: Coupling) -> Vec<Vec<f64>> {
    let row = |k: usize| tip.iter().map(|s| s[k]).collect::<Vec<f64>>();
    let mut rows = Vec::with_capacity(3);
    if coupling.has_bending() {
        rows.push(row(2));
        rows.push(row(3));
    }
    if coupling.has_torsion() {
        rows.push(row(5));
    }
    rows
}

/// The root degrees of freedom among `(y(0), y'(0), φ(0))` a coupling keeps.
pub(super) fn active_root_dofs(coupling: Coupling) -> Vec<usize> {
    match coupling {
        Coupling::Coupled => vec![0, 1, 2],
        Coupling::Bending => vec![0, 1],
        Coupling::Torsion => vec![2],
    }
}

/// An orthonormal basis of the active root motion, each direction marked constrained (in the
/// range of the case's constraints) or free (in their null space).
pub(super) fn root_directions(case: Case, coupling: Coupling, sweep: f64) -> Vec<(Vec<f64>, bool)> {
    let active = active_root_dofs(coupling);
    let na = active.len();
    let mut gtg = DMatrix::<f64>::zeros(na, na);
    for r in &root_constraints(case, sweep) {
        for (a, &i) in active.iter().enumerate() {
            for (b, &j) in active.iter().enumerate() {
                gtg[(a, b)] += r[i] * r[j];
            }
        }
    }
    let eig = SymmetricEigen::new(gtg);
    let scale = eig.eigenvalues.iter().cloned().fold(0.0, f64::max);
    (0..na)
        .map(|k| {
            let v: Vec<f64> = (0..na).map(|a| eig.eigenvectors[(a, k)]).collect();
            (
                v,
                scale > 0.0 && eig.eigenvalues[k] > CONSTRAINT_RANK * scale,
            )
        })
        .collect()
}

/// The rows as a matrix, each scaled by its largest entry.
fn scaled(rows: &[Vec<f64>], ncol: usize) -> DMatrix<f64> {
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
