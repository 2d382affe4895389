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

mod crossing;
mod march;
mod solver;

use nalgebra::DMatrix;
use serde::Serialize;

use super::FlutterError;
use super::strips::{ModalAero, ModeKind};
use super::track::{C64, CMatrix, CVector};
use crate::units;
use crate::units::sig;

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
