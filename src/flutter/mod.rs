//! Flutter and divergence of the wing on its own coupled modes: strip theory with Theodorsen's
//! unsteady aerodynamics, the p-k method (with the k-method as a cross-check) and the static
//! divergence problem (`docs/method.md` §"Aerodynamic model" to §"Divergence"; the modal
//! basis and the branches are `docs/method.md` §"Flutter equation").
//!
//! The structural model is half the airplane, so the strip forces are integrated over one
//! semispan, along the elastic axis from the centre line (ξ = 0) to the tip. The rigid
//! fuselage carries no aerodynamic force: it contributes only its inertia, through the modes.
//! Strip theory has no tip loss, no spanwise induction and no compressibility; see
//! [`strips`] for the section forces and what is kept of the sweep terms.
//!
//! | module | job |
//! | --- | --- |
//! | [`theodorsen`](mod@theodorsen) | Bessel functions and Theodorsen's C(k) |
//! | [`strips`] | section forces on the modes: the generalized aerodynamic matrix A(k) |
//! | [`pk`] | the p-k method, branch tracking, the flutter point |
//! | [`kmethod`] | the k-method (V-g) cross-check, cantilever case |
//! | [`divergence`](mod@divergence) | the static aeroelastic problem, cantilever case |
//! | [`track`] | small dense linear algebra: MAC, assignment, complex solves, eigenvalues |
//!
//! Entry point: [`analyze`], one call from a model and its solved modes (the solution's case
//! is the case analysed) to a [`FlutterAnalysis`]: p-k branches over the speed sweep, the
//! flutter point and, in the cantilever case, divergence; [`analyze_with`] and
//! [`Options::FULL`] add the k-method cross-check. [`ModalAero`], [`p_k`],
//! [`kmethod::k_method`] and [`divergence::divergence`] are the steps, callable on their own.

pub mod conditions;
pub mod divergence;
pub mod kmethod;
pub mod pk;
pub mod sensitivity;
pub mod strips;
pub mod theodorsen;
pub mod track;

use serde::Serialize;
use thiserror::Error;

use crate::model::FieldError;
use crate::model::{Case, Coupling, Model};
use crate::solver::Solution;
use crate::solver::SolveError;

pub use conditions::{Air, ConditionResult, air_of, analyze_conditions};
pub use divergence::{Divergence, divergence};
pub use kmethod::{KBranch, KMethod, k_method};
pub use pk::{
    Branch, FlutterPoint, Instability, InstabilityKind, PkResult, PkStats, PkWarning, p_k,
};
pub use strips::{ModalAero, ModeKind};
pub use theodorsen::theodorsen;

/// The name of the method that gives the branches and the flutter point, as reported.
pub const METHOD: &str = "p-k";

/// What goes wrong in a flutter analysis. Every message is one line naming the field or the
/// step.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FlutterError {
    /// The model has no aerodynamic data (no `aero` block).
    #[error("no aero data: add an aero: block and chord/ea on every station to run flutter")]
    NoAero,
    /// A field of the model, or a setting passed directly, breaks a rule of the schema.
    #[error(transparent)]
    Field(#[from] FieldError),
    /// The speeds given to [`p_k`] directly are not finite, positive and increasing.
    #[error("the p-k speeds must be finite, positive and increasing")]
    Speeds,
    /// The structural solution behind the analysis failed.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// The k-method and divergence need a nonsingular stiffness: the cantilever case, no
    /// rigid-body modes.
    #[error(
        "{what} needs the cantilever case (no rigid-body modes, nonsingular stiffness); the {case} case has {rigid} rigid-body mode(s)"
    )]
    NeedsCantilever {
        what: &'static str,
        case: Case,
        rigid: usize,
    },
    /// A dense eigenvalue computation did not converge.
    #[error("{what}: the eigenvalue iteration did not converge")]
    Eigen { what: &'static str },
    /// A computed quantity came out non-finite (never passed on to callers).
    #[error("{what} is not a finite number")]
    NonFinite { what: &'static str },
    /// The speed range reaches where the lowest mode's reduced frequency is below
    /// [`strips::MIN_REDUCED_FREQUENCY`].
    #[error(
        "aero.speed_max: {} is beyond the speeds the p-k march goes to: above {limit:.2e} the lowest mode's reduced frequency is below 1e-8; give a speed_max up to that",
        crate::model::num(*speed_max)
    )]
    SpeedBeyondAero { speed_max: f64, limit: f64 },
    /// The p-k march could not advance (its step shrank without end).
    #[error("the p-k march could not advance beyond the speed {speed}")]
    March { speed: f64 },
}

/// Something about a flutter analysis its reader must know (the command line prints each as
/// a `warning:` line and lists it in the JSON's `warnings`).
#[derive(Debug, Clone, PartialEq)]
pub enum FlutterWarning {
    /// From the p-k solution itself.
    Pk(PkWarning),
    /// The p-k method and the k-method, which solve for the same neutral point, disagree
    /// (by more than 1e-6 relative in speed, or one finds flutter and the other none).
    MethodsDisagree {
        p_k: Option<f64>,
        k_method: Option<f64>,
    },
    /// The divergence of the p-k march and the static problem's disagree.
    DivergenceDisagrees {
        p_k: Option<f64>,
        static_problem: f64,
    },
    /// The flutter point lies where the Prandtl–Glauert correction degrades (its Mach number
    /// normal to the elastic axis above [`MACH_WARNING`]).
    HighMach { speed: f64, normal_mach: f64 },
}

/// The normal Mach number of a flutter point above which the compressibility correction is
/// warned about (`docs/method.md` §"Compressibility").
pub const MACH_WARNING: f64 = 0.7;

impl std::fmt::Display for FlutterWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let speed = |v: &Option<f64>| match v {
            Some(v) => crate::units::sig(*v, 7),
            None => "none".to_string(),
        };
        match self {
            FlutterWarning::Pk(w) => write!(f, "{w}"),
            FlutterWarning::MethodsDisagree { p_k, k_method } => write!(
                f,
                "the p-k and k-method flutter speeds disagree: {} and {}",
                speed(p_k),
                speed(k_method)
            ),
            FlutterWarning::DivergenceDisagrees {
                p_k,
                static_problem,
            } => write!(
                f,
                "the divergence speeds of the p-k march and of the static problem disagree: {} and {}",
                speed(p_k),
                crate::units::sig(*static_problem, 7)
            ),
            FlutterWarning::HighMach { speed, normal_mach } => write!(
                f,
                "the flutter point at {} is at Mach {normal_mach:.3} normal to the elastic axis, above {MACH_WARNING}: the Prandtl-Glauert correction of strip theory degrades there",
                crate::units::sig(*speed, 7)
            ),
        }
    }
}

/// Relative difference above which two solutions of one neutral point disagree.
pub const AGREEMENT: f64 = 1e-6;

/// The k-method's cross-check of the flutter point (cantilever case).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct KCheck {
    /// The lowest-speed neutral point the k-method finds at or below `speed_max`, if any.
    pub flutter: Option<FlutterPoint>,
}

/// Everything a flutter analysis of one solved model gives, owned (it can be sent to another
/// thread and kept), and serializable: `serde_json::to_value` of it is the JSON of
/// `wingmodes flutter --json` (`docs/cli.md` lists the keys).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlutterAnalysis {
    /// The model's name and units label.
    pub model: String,
    pub units: String,
    pub case: Case,
    /// Always [`METHOD`], "p-k": the method of `branches` and `flutter`.
    pub method: &'static str,
    /// Air density used.
    pub density: f64,
    /// The flutter point: the lowest speed at which a branch's damping crosses zero from
    /// stable to unstable (`None`: none at or below `speed_max`).
    pub flutter: Option<FlutterPoint>,
    /// The divergence speed, cantilever case only (`None` in the free cases, or when it lies
    /// beyond `speed_max`, or the wing has none).
    pub divergence: Option<Divergence>,
    /// The speeds of the sweep, `0 < V ≤ speed_max`.
    pub speeds: Vec<f64>,
    /// One branch per retained mode (rigid first), named by the mode it starts from.
    pub branches: Vec<Branch>,
    /// The structural analysis the modes come from.
    pub coupling: Coupling,
    pub bending_modes: usize,
    pub torsion_modes: usize,
    /// The section lift-curve slope used, per radian.
    pub lift_slope: f64,
    /// `b` of the reduced frequency `k = ωb/V`: the semichord at ξ = 0.75.
    pub reference_semichord: f64,
    /// The k-method cross-check (cantilever case, when asked for with [`Options::FULL`];
    /// `None` otherwise).
    pub k_method: Option<KCheck>,
    /// Work counters and tracking diagnostics of the p-k sweep.
    pub stats: PkStats,
    /// Every instability at or below `speed_max`, by speed: flutter, divergence and the
    /// static instabilities of a free airplane (the first flutter one is also `flutter`).
    pub instabilities: Vec<Instability>,
    /// The speed of sound of the compressibility correction (`None`: incompressible).
    pub speed_of_sound: Option<f64>,
    /// The flight conditions of `aero.conditions` (when asked for with
    /// [`Options::conditions`]): one result each.
    pub conditions: Vec<ConditionResult>,
    /// What the reader must know (printed by the command line on standard error).
    #[serde(skip)]
    pub warnings: Vec<FlutterWarning>,
}

/// What [`analyze_with`] computes beyond the p-k sweep, the flutter point and divergence.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Options {
    /// Cross-check the flutter point by the k-method (only where no rigid-body mode takes
    /// part, the cantilever case). It is a verification, not needed to follow edits, and
    /// costs more than the p-k sweep itself.
    pub k_method: bool,
    /// Estimate the error of the flutter speed ([`error_estimate`]): two more p-k marches and
    /// one more structural solve.
    pub error_estimate: bool,
    /// Analyse the model's flight conditions (`aero.conditions`): one p-k march each.
    pub conditions: bool,
}

impl Options {
    /// Everything: the p-k sweep, the k-method cross-check and the error estimate (what
    /// `wingmodes flutter` runs).
    pub const FULL: Options = Options {
        k_method: true,
        error_estimate: true,
        conditions: true,
    };
}

/// Terms and modes added for the error estimate.
const MORE: usize = 4;

/// The estimated relative error of the flutter speed `speed` of `model` on `solution`
/// (`docs/method.md` §"Flutter error estimate"): twice the sum of its changes with four more
/// retained modes and with four more Ritz terms in each field, `2 (|ΔV_modes| + |ΔV_terms|)/V`.
/// `None` when either run has no flutter point below `speed_max` (the flutter point is then not
/// converged at all).
pub fn error_estimate(
    model: &Model,
    solution: &Solution,
    speed: f64,
) -> Result<Option<f64>, FlutterError> {
    let first_flutter = |m: &Model, s: &Solution| -> Result<Option<f64>, FlutterError> {
        let modal = ModalAero::new(m, s)?;
        Ok(p_k(&modal, &[modal.speed_max])?.flutter.map(|f| f.speed))
    };
    let mut more_modes = model.clone();
    if let Some(a) = more_modes.aero.as_mut() {
        a.modes = Some((a.modes() + MORE).min(*crate::model::FLUTTER_MODES.end()));
    }
    let a = solution.analysis();
    let max = crate::model::MAX_MODES;
    let more_terms = crate::solver::Analysis {
        bending_modes: (a.bending_modes + MORE).min(max),
        torsion_modes: (a.torsion_modes + MORE).min(max),
        ..*a
    };
    let finer = crate::solver::solve(model, &more_terms)?;
    let (Some(va), Some(vb)) = (
        first_flutter(&more_modes, solution)?,
        first_flutter(model, &finer)?,
    ) else {
        return Ok(None);
    };
    Ok(Some(
        2.0 * ((va - speed).abs() + (vb - speed).abs()) / speed,
    ))
}

/// The flutter analysis of one solved model (`solution` solved from `model`; its case is the
/// case analysed): p-k over the model's speed sweep, the flutter point, and where no
/// rigid-body mode takes part (the cantilever case) the divergence speed. This is the one
/// call a live view makes after an edit: Goland (8 branches, 200 speeds) about 9 ms, the
/// transport wing on its fuselage (10 branches) about 40 ms on the build machine (`docs/development.md`,
/// "Performance").
/// Errors: [`FlutterError::NoAero`] without aerodynamic data, [`FlutterError::Field`] for a
/// model that breaks a rule of the schema.
pub fn analyze(model: &Model, solution: &Solution) -> Result<FlutterAnalysis, FlutterError> {
    analyze_with(model, solution, &Options::default())
}

/// [`analyze`] with a choice of the extra computations.
pub fn analyze_with(
    model: &Model,
    solution: &Solution,
    options: &Options,
) -> Result<FlutterAnalysis, FlutterError> {
    let modal = ModalAero::new(model, solution)?;
    let pk = p_k(&modal, &modal.speeds())?;
    let cantilever = modal.rigid_count() == 0;
    let divergence = if cantilever {
        divergence(&modal, modal.speed_max)?
    } else {
        None
    };
    let mut warnings: Vec<FlutterWarning> = pk
        .warnings
        .iter()
        .cloned()
        .map(FlutterWarning::Pk)
        .collect();
    let k_method = if cantilever && options.k_method {
        // A compressible analysis is cross-checked at the p-k flutter point's Mach number.
        let frozen = match pk.flutter {
            Some(f) if modal.speed_of_sound.is_some() => modal.frozen_at(f.speed),
            _ => modal.clone(),
        };
        let km = kmethod::k_method_around(
            &frozen,
            modal.speed_max,
            kmethod::DEFAULT_K_POINTS,
            pk.flutter.map(|f| f.reduced_frequency),
        )?;
        let (a, b) = (pk.flutter.map(|f| f.speed), km.flutter.map(|f| f.speed));
        let agree = match (a, b) {
            (Some(a), Some(b)) => ((a - b) / a).abs() <= AGREEMENT,
            (None, None) => true,
            _ => false,
        };
        // A p-k flutter point unstable from rest is no neutral point the k-method can see.
        if !agree && !pk.flutter.is_some_and(|f| f.unstable_from_rest) {
            warnings.push(FlutterWarning::MethodsDisagree {
                p_k: a,
                k_method: b,
            });
        }
        Some(KCheck {
            flutter: km.flutter,
        })
    } else {
        None
    };
    if let Some(d) = &divergence {
        let marched = pk
            .instabilities
            .iter()
            .find(|i| i.kind == InstabilityKind::Divergence)
            .map(|i| i.speed);
        if marched.is_none_or(|v| ((v - d.speed) / d.speed).abs() > AGREEMENT) {
            warnings.push(FlutterWarning::DivergenceDisagrees {
                p_k: marched,
                static_problem: d.speed,
            });
        }
    }
    if let Some(f) = pk.flutter
        && let Some(m) = modal.normal_mach(f.speed)
        && m > MACH_WARNING
    {
        warnings.push(FlutterWarning::HighMach {
            speed: f.speed,
            normal_mach: m,
        });
    }
    let mut flutter = pk.flutter;
    if options.error_estimate
        && let Some(f) = flutter.as_mut()
        && !f.unstable_from_rest
    {
        f.error_estimate = error_estimate(model, solution, f.speed)?;
    }
    let conditions = if options.conditions {
        analyze_conditions(&modal, &air_of(model))?
    } else {
        Vec::new()
    };
    let analysis = solution.analysis();
    Ok(FlutterAnalysis {
        model: model.name.clone(),
        units: model.units.clone(),
        case: analysis.case,
        method: METHOD,
        density: modal.density,
        flutter,
        divergence,
        speeds: pk.speeds,
        branches: pk.branches,
        coupling: analysis.coupling,
        bending_modes: analysis.bending_modes,
        torsion_modes: analysis.torsion_modes,
        lift_slope: modal.lift_slope,
        reference_semichord: modal.b_ref,
        k_method,
        stats: pk.stats,
        instabilities: pk.instabilities,
        speed_of_sound: modal.speed_of_sound,
        conditions,
        warnings,
    })
}
