//! The p-k method (Hassig 1971): the roots of the p-k equation at one speed, their
//! continuation in speed by an adaptive march, the output table sampled from that march, and
//! every instability on it refined by a bracketing root finder (`docs/method.md` §"p-k method",
//! `docs/method.md` §"Adaptive march", `docs/method.md` §"Instabilities").
//!
//! At speed `V` each branch is a root `p = σ + iω` of
//!
//! ```text
//! p² x + p D(ω) x + E(ω) x = 0,    D = −A_I/ω,  E = K(1 + ig) − A_R,  ω² A(k) = A_R + i A_I,
//! ```
//!
//! with `k = ω b_ref / V` taken from the root's own frequency: the p-k consistency
//! condition (`g` the structural damping of each mode, 0 unless the model gives one). It is
//! solved for `(p, x)` together by Newton's method on the bordered system
//! `[F(p) F'(p)x; cᴴ 0]`, re-evaluating `A(k)` at the current `ω = Im p` on every step. A root
//! with zero frequency is real; it is solved with the quasi-steady (k → 0, C = 1) matrices,
//! where nothing is divided by ω. The free airplane's altitude and flight-path roots form a
//! defective double root at exactly zero; it is recognised as such (the quasi-steady
//! stiffness is singular) and reported as exactly 0.
//!
//! The march. The branches start at `V → 0⁺` from the modes of the wing in still air (the
//! wind-off modes with the air's apparent mass, each named by the wind-off mode it matches
//! best) and are continued in speed steps chosen by the physics alone: a step is accepted
//! when every root moved by less than a quarter of its size, its eigenvector kept a MAC of at
//! least 0.9 with its own one step before (and the optimal MAC assignment of new roots to old
//! ones is the identity), and the quadratic predictor missed the converged root by less than
//! 5 %; otherwise it is halved. The next step grows toward a predictor error of 0.2 %, by at
//! most ×2 and to at most 1.5 times the speed. Neither `speed_max` nor `speed_points` enters
//! the step: the march below a speed is the same whatever the sweep, so the branches and
//! their crossings are too, and the number of steps grows only with the logarithm of
//! `speed_max`. The output grid is sampled afterwards from the march (Newton from the
//! interpolated roots, or a short march from the state below where that fails).
//!
//! Heavily damped, low-frequency roots (a free airplane's short period, a wing branch on its
//! way to divergence) can lose their p-k fixed point altogether on the way to the real axis:
//! the method approximates the true damping only for lightly damped roots. Such a branch is
//! then given the matching root of the quasi-steady (k → 0) problem and flagged as not
//! converged ([`Branch::converged`]) until it has a consistent root again. A branch on the
//! real axis stands for a pair of real roots and follows the less stable one; after every step
//! in which a real root exists, each real root in the right half plane is checked to be on a
//! branch (the real branch whose eigenvector it matches best takes it otherwise), so no static
//! instability falls out of view.
//!
//! Instabilities: every sign change of every branch's σ along the march is refined by Brent's
//! method on σ(V) of that branch to 1e-12 relative in speed ([`crate::roots::brent_bracketed`]).
//! An oscillating branch that goes unstable is flutter; a real root that does is divergence (an
//! elastic branch) or a static instability (a rigid-body branch: the pitch divergence of an
//! airplane whose mass centre lies aft of its aerodynamic centre). A branch already unstable at
//! the first speed of the march is followed toward zero speed; if it is unstable there too it
//! is reported as unstable from rest. A branch that is damped again further on says where.

use nalgebra::{Complex, DMatrix};
use serde::Serialize;

use super::FlutterError;
use super::strips::{ModalAero, ModeKind};
use super::track::{
    C64, CMatrix, CVector, assign, eigenvalues_complex, eigenvalues_real, mac, null_vector, solve,
};
use crate::report::sig;
use crate::roots::{self, Stop};
use crate::units;

/// An oscillatory root whose frequency falls below this fraction of the frequency scale is a
/// real root.
const OMEGA_MIN: f64 = 1e-7;
/// Newton stops after a step that moved the root by less than this fraction of the frequency
/// scale: on the march and the table, and (tighter) while refining a crossing.
const GRID_TOL: f64 = 1e-9;
/// Or, for the table's speeds, after a step below this fraction that is also below 1 % of the
/// step before it: the iteration is then converging quadratically from a close start, and the
/// error left is of the order of the square of the step (about 1e-10 of the scale).
const QUADRATIC_TOL: f64 = 1e-5;
const REFINE_TOL: f64 = 1e-12;
const NEWTON_MAX_ITERATIONS: usize = 60;
/// Lowest MAC between a branch's eigenvector and its own at the previous speed for the
/// one-to-one assignment of a step.
const MAC_FLOOR: f64 = 0.5;
/// Lowest MAC of a converged branch with itself over one accepted step.
const MAC_STEP: f64 = 0.9;
/// Largest move of a root in one step, as a fraction of its size (or of the frequency floor).
const DP_MAX: f64 = 0.25;
/// The predictor error the step size aims at, and the one at which a step is halved.
const ERR_TARGET: f64 = 2e-3;
const ERR_REJECT: f64 = 0.05;
/// The first speed of the march puts the lowest elastic mode at this reduced frequency.
const K_START: f64 = 1e3;
/// A step is at most this multiple of the speed it starts from.
const MAX_RELATIVE_STEP: f64 = 1.5;
/// Halvings of one step before it is accepted unverified.
const MAX_HALVINGS: usize = 40;
/// Steps of one march before it gives up (never reached in practice: the step only shrinks
/// where the roots change fast, and grows back by ×2).
const MAX_STEPS: usize = 100_000;
/// |σ| below this fraction of the frequency scale is neutral (neither stable nor unstable).
const SIGMA_TOL: f64 = 1e-9;
/// Crossings are refined to this relative tolerance in speed.
const SPEED_TOL: f64 = 1e-12;
/// A branch unstable at the first speed is followed this many decades further down.
const REST_DECADES: i32 = 3;
/// The frequency floor of relative sizes: this fraction of the lowest elastic frequency.
const FLOOR: f64 = 0.05;

/// One root of the p-k problem with its eigenvector (modal coordinates, unit norm).
#[derive(Debug, Clone)]
pub(crate) struct Root {
    pub(crate) p: C64,
    pub(crate) x: CVector,
    pub(crate) real: bool,
    /// A consistent p-k root (Newton converged); `false` for the quasi-steady estimate of a
    /// branch that has none at this speed.
    pub(crate) converged: bool,
}

/// The roots of every branch at one speed of the march.
#[derive(Debug, Clone)]
pub(crate) struct State {
    pub(crate) v: f64,
    pub(crate) roots: Vec<Root>,
    /// Branches that were moved onto an unstable real root no branch followed.
    reseated: Vec<bool>,
}

/// One p-k branch over the speed sweep. Serialized as in `wingmodes flutter --json`:
/// `branch`, `frequency_hz`, `sigma`, `damping`, `converged`, `rigid`, `wind_off_hz`, then
/// `name`, `mode` and `structural_damping`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Branch {
    /// The branch's number: the wind-off mode it starts from (`Mode::n`, 1-based, the mode
    /// numbers of `wingmodes solve`).
    pub branch: usize,
    /// Frequency at each speed, Hz (0 where the root is real).
    pub frequency_hz: Vec<f64>,
    /// σ = Re p at each speed, 1/s (negative: damped).
    pub sigma: Vec<f64>,
    /// Damping `g = 2σ/ω` at each speed; `None` where the frequency is zero.
    pub damping: Vec<Option<f64>>,
    /// Whether the root at each speed is a consistent p-k root. `false` marks a speed where
    /// the branch's frequency iteration has no fixed point (a heavily damped low-frequency root
    /// on its way to the real axis): the value shown is the quasi-steady (k → 0) estimate.
    pub converged: Vec<bool>,
    pub rigid: bool,
    /// The wind-off frequency of its mode, Hz (0 for a rigid-body mode).
    pub wind_off_hz: f64,
    /// The branch's name, kept along the march: its number, what its mode is and its
    /// wind-off frequency (`2 T 15.25 Hz`, `1 heave`).
    pub name: String,
    /// What its wind-off mode is.
    pub mode: ModeKind,
    /// The structural damping `g` of its mode (0 for a rigid-body mode).
    pub structural_damping: f64,
    /// The same, rad/s.
    #[serde(skip)]
    pub wind_off_omega: f64,
    /// Frequency ω = Im p at each speed, rad/s (0 where the root is real).
    #[serde(skip)]
    pub omega: Vec<f64>,
}

/// The name of the branch of retained mode `index`: `2 T 15.25 Hz`, `1 heave`.
pub fn branch_name(modal: &ModalAero, index: usize) -> String {
    let kind = modal.kinds[index];
    let n = modal.mode_numbers[index];
    if kind.is_rigid() {
        format!("{n} {}", kind.short())
    } else {
        format!(
            "{n} {} {} Hz",
            kind.short(),
            sig(units::hz(modal.omega[index]), 4)
        )
    }
}

impl Branch {
    fn new(modal: &ModalAero, index: usize, states: &[Vec<Root>]) -> Branch {
        let omega: Vec<f64> = states
            .iter()
            .map(|s| if s[index].real { 0.0 } else { s[index].p.im })
            .collect();
        let sigma: Vec<f64> = states.iter().map(|s| s[index].p.re).collect();
        let damping = omega
            .iter()
            .zip(&sigma)
            .map(|(&w, &s)| (w > 0.0).then(|| 2.0 * s / w))
            .collect();
        Branch {
            branch: modal.mode_numbers[index],
            frequency_hz: omega.iter().map(|&w| units::hz(w)).collect(),
            sigma,
            damping,
            converged: states.iter().map(|s| s[index].converged).collect(),
            rigid: modal.rigid[index],
            wind_off_hz: units::hz(modal.omega[index]),
            name: branch_name(modal, index),
            mode: modal.kinds[index],
            structural_damping: modal.structural_damping[index],
            wind_off_omega: modal.omega[index],
            omega,
        }
    }
}

/// The flutter point. Serialized as in `wingmodes flutter --json`: `speed`, `omega_rad_s`,
/// `frequency_hz`, `reduced_frequency`, `branch`, then `unstable_from_rest`, `mach` and
/// `error_estimate`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlutterPoint {
    pub speed: f64,
    /// rad/s.
    #[serde(rename = "omega_rad_s")]
    pub omega: f64,
    pub frequency_hz: f64,
    /// `k = ω b_ref / V`.
    pub reduced_frequency: f64,
    /// The branch it comes from, by number: its wind-off mode (`Mode::n`, 1-based).
    pub branch: usize,
    /// The branch is unstable at every speed down to `speed`, the lowest one examined: it is
    /// unstable from rest, and `speed` is not a crossing.
    pub unstable_from_rest: bool,
    /// The free-stream Mach number `V/a` at the flutter point (`None`: incompressible).
    pub mach: Option<f64>,
    /// The estimated relative error of `speed` from the truncation of the modal basis and of
    /// the Ritz terms (`docs/method.md` §"Flutter error estimate"); `None` where it was not
    /// computed (the default analysis) or cannot be (no flutter point with more modes).
    pub error_estimate: Option<f64>,
    /// The position of that branch in [`PkResult::branches`] (0-based).
    #[serde(skip)]
    pub index: usize,
    /// That mode's wind-off frequency, rad/s.
    #[serde(skip)]
    pub wind_off_omega: f64,
}

impl FlutterPoint {
    /// The point on branch `index` (0-based) of `modal` at `speed` and frequency `omega`.
    pub(crate) fn new(modal: &ModalAero, index: usize, speed: f64, omega: f64) -> FlutterPoint {
        FlutterPoint {
            speed,
            omega,
            frequency_hz: units::hz(omega),
            reduced_frequency: omega * modal.b_ref / speed,
            branch: modal.mode_numbers[index],
            unstable_from_rest: false,
            mach: modal.mach(speed),
            error_estimate: None,
            index,
            wind_off_omega: modal.omega[index],
        }
    }
}

/// What goes unstable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum InstabilityKind {
    /// An oscillating root crosses into the right half plane.
    Flutter,
    /// A real root of an elastic branch does: the wing diverges.
    Divergence,
    /// A real root of a rigid-body branch does: the free airplane is statically unstable
    /// (in pitch, or in roll).
    Static,
}

impl InstabilityKind {
    pub fn as_str(self) -> &'static str {
        match self {
            InstabilityKind::Flutter => "flutter",
            InstabilityKind::Divergence => "divergence",
            InstabilityKind::Static => "static",
        }
    }
}

/// One instability found on the p-k branches. Serialized as in `wingmodes flutter --json`
/// (`instabilities`): `kind`, `speed`, `omega_rad_s`, `branch`, then `branch_name`, `mode`,
/// `frequency_hz`, `reduced_frequency` (null for a real root), `dynamic_pressure`,
/// `unstable_from_rest`, `stable_again`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Instability {
    pub kind: InstabilityKind,
    /// Where the branch's σ crosses zero from below (refined), or, unstable from rest, the
    /// lowest speed examined.
    pub speed: f64,
    #[serde(rename = "omega_rad_s")]
    pub omega: f64,
    pub branch: usize,
    pub branch_name: String,
    pub mode: ModeKind,
    pub frequency_hz: f64,
    /// `k = ω b_ref / V` (None for a real root).
    pub reduced_frequency: Option<f64>,
    /// `½ρV²` at `speed`.
    pub dynamic_pressure: f64,
    pub unstable_from_rest: bool,
    /// Where the branch is damped again, if it is below the highest speed.
    pub stable_again: Option<f64>,
    /// The position of the branch in [`PkResult::branches`].
    #[serde(skip)]
    pub index: usize,
}

impl Instability {
    /// The flutter point of a flutter instability.
    pub fn point(&self, modal: &ModalAero) -> FlutterPoint {
        FlutterPoint {
            unstable_from_rest: self.unstable_from_rest,
            ..FlutterPoint::new(modal, self.index, self.speed, self.omega)
        }
    }
}

/// What the p-k solution says about itself that its reader must know.
#[derive(Debug, Clone, PartialEq)]
pub enum PkWarning {
    /// Refining the crossing of one branch landed on a root that correlates better with
    /// another branch's.
    BranchChanged {
        branch: usize,
        to: usize,
        speed: f64,
    },
    /// A refinement stopped before its tolerance (the root was lost); the crossing is
    /// interpolated.
    RefinementIncomplete { branch: usize, speed: f64 },
    /// Steps accepted although the continuity check still failed after every halving.
    Unverified { steps: usize },
}

impl std::fmt::Display for PkWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PkWarning::BranchChanged { branch, to, speed } => write!(
                f,
                "p-k: refining the crossing of branch {branch} at {} landed on a root closer to branch {to}",
                sig(*speed, 7)
            ),
            PkWarning::RefinementIncomplete { branch, speed } => write!(
                f,
                "p-k: the crossing of branch {branch} near {} could not be refined to tolerance (interpolated)",
                sig(*speed, 7)
            ),
            PkWarning::Unverified { steps } => write!(
                f,
                "p-k: {steps} speed step(s) accepted without eigenvector continuity (branches may have swapped there)"
            ),
        }
    }
}

/// Work counters and tracking diagnostics of a p-k solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct PkStats {
    /// Newton steps in all (each one `A(k)` evaluation and one bordered solve).
    pub newton_steps: usize,
    /// Speeds at which the roots were re-assigned from the full state-space eigenvalues.
    pub reassignments: usize,
    /// Speed steps halved.
    pub halvings: usize,
    /// Steps accepted although the continuity check still failed after all halvings (0 in a
    /// clean march; the branches may have swapped there).
    pub unverified: usize,
    /// Branch values that are quasi-steady estimates, not consistent roots (see
    /// [`Branch::converged`]).
    pub unconverged: usize,
    /// Accepted steps of the march.
    pub march_steps: usize,
    /// Output speeds solved from the march directly, and by a short march of their own.
    pub samples_direct: usize,
    pub samples_marched: usize,
    /// Crossings refined, and the evaluations of σ they took.
    pub refinements: usize,
    pub refinement_evaluations: usize,
    /// Branches moved onto an unstable real root that no branch followed.
    pub reseated: usize,
}

/// The p-k solution.
#[derive(Debug, Clone)]
pub struct PkResult {
    pub speeds: Vec<f64>,
    /// One per retained mode, in the order of [`ModalAero::modes`].
    pub branches: Vec<Branch>,
    /// The lowest-speed flutter instability.
    pub flutter: Option<FlutterPoint>,
    /// Every instability at or below the highest speed, by speed.
    pub instabilities: Vec<Instability>,
    /// The reference semichord of the reduced frequencies.
    pub b_ref: f64,
    pub stats: PkStats,
    pub warnings: Vec<PkWarning>,
}

/// The outcome of one attempted step.
enum Step {
    /// Accepted, with its predictor error and its largest move as a fraction of the largest
    /// allowed.
    Accept(Vec<Root>, f64, f64),
    /// Rejected; the roots found, if any, for a forced acceptance.
    Reject(Option<Vec<Root>>),
}

pub(crate) struct Solver<'a> {
    modal: &'a ModalAero,
    scale: f64,
    omega_min: f64,
    tol: f64,
    /// The frequency floor of relative sizes.
    floor: f64,
    /// `g_j ω_j²`: the imaginary part of the structural stiffness of each mode.
    g: Vec<f64>,
    damped: bool,
    /// Solving the table's speeds ([`Self::sample`]).
    sampling: bool,
    stats: PkStats,
    warnings: Vec<PkWarning>,
    // Workspace of the Newton iteration.
    d: DMatrix<f64>,
    e: DMatrix<f64>,
    j: CMatrix,
    r: CVector,
}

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
    fn first_speed(&self) -> f64 {
        self.floor / FLOOR * self.modal.b_ref / K_START
    }

    /// The roots as `V → 0⁺`: the circulatory forces vanish with V and the air's apparent
    /// mass stays, so the elastic branches start from the modes of `K x = ω² (I + ρN₀) x`,
    /// each given to the wind-off mode it matches best (optimal MAC assignment); the rigid
    /// ones from zero, along their own modes. In vacuum these are the wind-off modes exactly.
    fn rest(&self) -> Vec<Root> {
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
    fn newton(&mut self, v: f64, start: &Root) -> Option<Root> {
        self.newton_to(v, start, self.tol)
    }

    /// [`Self::newton`] with the step tolerance `tol` (absolute, on p).
    fn newton_to(&mut self, v: f64, start: &Root, tol: f64) -> Option<Root> {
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
    fn pencil(&self, d: &DMatrix<f64>, e: &DMatrix<f64>, p: C64, undamped: bool) -> CMatrix {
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

    /// Every root with Im p ≥ 0 of the state-space matrix at speed `v` with the aerodynamics
    /// taken at frequency `omega`, each with its eigenvector.
    fn candidates(&self, v: f64, omega: f64) -> Result<Vec<Root>, FlutterError> {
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
            let mut a = DMatrix::zeros(2 * n, 2 * n);
            for i in 0..n {
                a[(i, n + i)] = 1.0;
                for j in 0..n {
                    a[(n + i, j)] = -e[(i, j)] / (s * s);
                    a[(n + i, n + j)] = -d[(i, j)] / s;
                }
            }
            eigenvalues_real(a, "p-k state-space matrix")?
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

    /// Whether two roots are the same root.
    fn same(&self, a: &Root, b: &Root) -> bool {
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
    fn reassign(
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
    fn continues(&self, prev: &[Root], new: &[Root], from_rest: bool) -> bool {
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
    fn size(&self, a: &Root, b: &Root) -> f64 {
        a.p.norm().max(b.p.norm()).max(self.floor)
    }

    /// One step from the last state of `hist` to `v1`: accepted with its predictor error, or
    /// rejected (with the roots found, for a forced acceptance).
    fn try_step(&mut self, hist: &[&State], v1: f64) -> Result<Step, FlutterError> {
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
    fn march_from(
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
    fn claim_unstable_real_roots(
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
    fn unstable_real_eigenvalues(&self, v: f64) -> Result<Vec<f64>, FlutterError> {
        let n = self.modal.n();
        let s = self.scale;
        let (d, e) = self.modal.pk_matrices(v, 0.0);
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -e[(i, j)] / (s * s);
                a[(n + i, n + j)] = -d[(i, j)] / s;
            }
        }
        let tol = SIGMA_TOL * s;
        Ok(eigenvalues_real(a, "p-k state-space matrix")?
            .into_iter()
            .map(|l| l * s)
            .filter(|p| p.im.abs() <= self.omega_min && p.re > tol)
            .map(|p| p.re)
            .collect())
    }

    /// The roots at `v` from the march `trace` (which reaches at least `v`): Newton from the
    /// roots interpolated between the march states around `v`, or, where that does not give
    /// every branch a continuing root, a short march from the state below.
    fn sample(&mut self, trace: &[State], v: f64) -> Result<Vec<Root>, FlutterError> {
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

    /// σ of branch `b` at `v`, continuing `lo` (and toward `hi`) with its kind: Newton from the
    /// interpolated root, to the refinement tolerance; a short march from `lo` where that
    /// fails.
    fn sigma_on(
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
    fn refine(&mut self, b: usize, lo: &State, hi: &State, hist: &[State]) -> (f64, Root) {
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
    fn same_kind_bracket(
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
    fn closest_branch(&self, lo: &State, hi: &State, v: f64, x: &CVector) -> usize {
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
    fn crossing(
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
    fn toward_rest(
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
    fn instabilities(&mut self, trace: &[State]) -> Result<Vec<Instability>, FlutterError> {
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

    fn instability(&self, b: usize, v: f64, root: &Root, from_rest: bool) -> Instability {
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

/// `(1−t) a + t b` for the root and for the eigenvector (with `b`'s phase aligned to `a`'s).
fn interpolate(a: &Root, b: &Root, t: f64) -> Root {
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
fn lagrange(pts: &[(f64, &Root)], v: f64, fallback: C64) -> C64 {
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
fn predict(hist: &[(f64, &[Root])], v: f64, omega_min: f64) -> Vec<Root> {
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

/// Run the p-k method on the modal system and sample it at `speeds` (finite, positive,
/// increasing): the march to the highest of them, the branches at each, and every
/// instability up to the highest.
pub fn p_k(modal: &ModalAero, speeds: &[f64]) -> Result<PkResult, FlutterError> {
    if speeds.is_empty()
        || speeds.iter().any(|v| !(v.is_finite() && *v > 0.0))
        || speeds.windows(2).any(|w| w[1] <= w[0])
    {
        return Err(FlutterError::Speeds);
    }
    let n = modal.n();
    let mut solver = Solver::new(modal);
    let v_end = speeds[speeds.len() - 1];
    let rest = solver.rest();
    if modal.density == 0.0 && !solver.damped {
        // In vacuum nothing depends on the speed: every branch is its wind-off mode.
        let states: Vec<Vec<Root>> = vec![rest; speeds.len()];
        let branches = (0..n).map(|b| Branch::new(modal, b, &states)).collect();
        return Ok(PkResult {
            speeds: speeds.to_vec(),
            branches,
            flutter: None,
            instabilities: Vec::new(),
            b_ref: modal.b_ref,
            stats: solver.stats,
            warnings: Vec::new(),
        });
    }
    let start = State {
        v: 0.0,
        roots: rest,
        reseated: vec![false; n],
    };
    let mut trace = vec![start];
    let first = solver.first_speed().min(v_end);
    let states = solver.march_from(&trace, v_end, first)?;
    trace.extend(states);
    solver.stats.march_steps = trace.len() - 1;

    let mut samples: Vec<Vec<Root>> = Vec::with_capacity(speeds.len());
    for &v in speeds {
        samples.push(solver.sample(&trace, v)?);
    }
    let instabilities = solver.instabilities(&trace)?;
    let flutter = instabilities
        .iter()
        .find(|i| i.kind == InstabilityKind::Flutter)
        .map(|i| i.point(modal));

    let branches: Vec<Branch> = (0..n).map(|b| Branch::new(modal, b, &samples)).collect();
    solver.stats.unconverged = branches
        .iter()
        .map(|br| br.converged.iter().filter(|&&c| !c).count())
        .sum();
    let finite = branches
        .iter()
        .all(|br| br.omega.iter().chain(&br.sigma).all(|v| v.is_finite()))
        && instabilities
            .iter()
            .all(|i| [i.speed, i.omega].iter().all(|v| v.is_finite()));
    if !finite {
        return Err(FlutterError::NonFinite { what: "a p-k root" });
    }
    let mut warnings = std::mem::take(&mut solver.warnings);
    if solver.stats.unverified > 0 {
        warnings.push(PkWarning::Unverified {
            steps: solver.stats.unverified,
        });
    }
    Ok(PkResult {
        speeds: speeds.to_vec(),
        branches,
        flutter,
        instabilities,
        b_ref: modal.b_ref,
        stats: solver.stats,
        warnings,
    })
}
