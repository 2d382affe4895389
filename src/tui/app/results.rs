//! What the workbench computed from the document ([`Results`]): the last good solution and
//! its determinant sweep, or why the current model cannot be solved; the error estimates and
//! the flutter analysis (with its sensitivities and boundary) that the background worker sends
//! back, each tagged with the generation it belongs to; the baseline and the tracking of the
//! current modes against it; the selected mode's sensitivities. Every successful solve is a new
//! generation, and an outcome of an older one never replaces a newer one.

use crate::determinant::{Method, Sweep};
use crate::estimate::Estimates;
use crate::flutter::FlutterAnalysis;
use crate::flutter::sensitivity::FlutterSensitivities;
use crate::flutter::{Air, ConditionResult};
use crate::model::Model;
use crate::sensitivity::{self, Sensitivities};
use crate::solver::SolveError;
use crate::solver::{Analysis, DEFAULT_SWEEP_POINTS, Solution, Solver, sweep_points};
use crate::tracking::{Baseline, Tracking};
use crate::tui::background::{Background, FlutterExtras, JobResult, Outcome, Request};
use crate::tui::event::Waker;

/// The results of the document, current or on their way.
pub struct Results {
    solver: Solver,
    /// Off-key-path work (the error estimates, the flutter analysis).
    background: Background,
    /// The generation of the model and analysis now on screen: every successful solve is a
    /// new one.
    pub(super) generation: u64,
    /// The last good solution and its determinant sweep.
    pub(super) solution: Option<Solution>,
    pub(super) sweep: Option<Sweep>,
    /// Why the current model could not be solved (the last good solution stays on screen).
    pub(super) solve_error: Option<SolveError>,
    /// The baseline (`b`): its modes sampled for tracking, and its frequencies.
    pub(super) baseline: Option<Baseline>,
    /// The current solution's modes matched to the baseline's (kept current by every solve).
    pub(super) tracking: Option<Tracking>,
    /// The sensitivities of the selected mode, and the (generation, mode) they belong to.
    sensitivities: Option<((u64, usize), Option<Sensitivities>)>,
    /// The newest estimates received and the generation they belong to.
    estimates: Option<(u64, JobResult<Estimates>)>,
    /// The newest flutter analysis received and the generation it belongs to.
    flutter: Option<(u64, JobResult<Box<FlutterAnalysis>>)>,
    /// The newest flutter-speed sensitivities and boundary received, with their generations.
    flutter_sensitivities: Option<(u64, JobResult<Box<FlutterSensitivities>>)>,
    boundary: Option<(u64, JobResult<Vec<ConditionResult>>)>,
    /// The baseline's generation and, once its analysis is in, its flutter speed (`None`
    /// inside: none in range, or no analysis).
    baseline_flutter: Option<(u64, Option<Option<f64>>)>,
    /// Wakes the terminal loop from another thread (a background job's result).
    pub(super) waker: Option<Waker>,
}

impl Results {
    /// Nothing computed yet; the background worker started.
    pub(super) fn new() -> Results {
        Results {
            solver: Solver::new(),
            background: Background::new(),
            generation: 0,
            solution: None,
            sweep: None,
            solve_error: None,
            baseline: None,
            tracking: None,
            sensitivities: None,
            estimates: None,
            flutter: None,
            flutter_sensitivities: None,
            boundary: None,
            baseline_flutter: None,
            waker: None,
        }
    }

    /// Solve `model` with `analysis`; on success a new generation, whose estimates (and flutter
    /// analysis, with `extras`, when the model has aero data) are asked of the background
    /// worker. On failure the last good solution stays and the error is kept.
    pub(super) fn solve(
        &mut self,
        model: &Model,
        analysis: &Analysis,
        extras: impl FnOnce() -> FlutterExtras,
    ) -> Result<(), SolveError> {
        let solved = self.solver.solve(model, analysis).and_then(|sol| {
            // The model's own sweep settings were validated when it was loaded or edited.
            let wmax = sol
                .omega_max(model, None)
                .unwrap_or_else(|_| sol.auto_omega_max());
            let points = sweep_points(model, None).unwrap_or(DEFAULT_SWEEP_POINTS);
            let sweep = sol.sweep(wmax, points, Method::Tridiagonal)?;
            Ok((sol, sweep))
        });
        match solved {
            Ok((sol, sweep)) => {
                self.generation += 1;
                self.background.submit(Request::Estimate {
                    generation: self.generation,
                    model: Box::new(model.clone()),
                    analysis: *analysis,
                });
                if model.aero.is_some() {
                    self.background.submit(Request::Flutter {
                        generation: self.generation,
                        model: Box::new(model.clone()),
                        solution: Box::new(sol.clone()),
                        extras: extras(),
                    });
                }
                self.sweep = Some(sweep);
                self.tracking = self.baseline.as_ref().map(|b| b.track(model, &sol));
                self.solution = Some(sol);
                self.solve_error = None;
                Ok(())
            }
            Err(e) => {
                self.solve_error = Some(e.clone());
                Err(e)
            }
        }
    }

    /// The index of the first elastic mode of the solution (0 without one).
    pub(super) fn first_elastic(&self) -> usize {
        self.solution
            .as_ref()
            .and_then(|s| s.modes().iter().position(|m| !m.rigid))
            .unwrap_or(0)
    }

    /// How many modes the solution has (0 before the first solve).
    pub(super) fn mode_count(&self) -> usize {
        self.solution.as_ref().map_or(0, |s| s.modes().len())
    }

    /// The sensitivities of mode `selected` of the solution on screen, if computed.
    pub(super) fn sensitivities(&self, selected: usize) -> Option<&Sensitivities> {
        match &self.sensitivities {
            Some((key, s)) if *key == (self.generation, selected) => s.as_ref(),
            _ => None,
        }
    }

    /// Compute the sensitivities of mode `selected` unless they are those of this solve and
    /// mode already (O(quadrature points)).
    pub(super) fn refresh_sensitivities(&mut self, model: &Model, selected: usize) {
        let key = (self.generation, selected);
        if self.sensitivities.as_ref().is_some_and(|(k, _)| *k == key) {
            return;
        }
        let s = self
            .solution
            .as_ref()
            .and_then(|sol| sensitivity::of_mode(model, sol, selected));
        self.sensitivities = Some((key, s));
    }

    /// The newest estimates received, and whether they belong to the solution on screen.
    pub(super) fn estimates(&self) -> Option<(&JobResult<Estimates>, bool)> {
        self.estimates
            .as_ref()
            .map(|(g, e)| (e, *g == self.generation))
    }

    /// The newest flutter analysis received, and whether it belongs to the solution on screen.
    pub(super) fn flutter(&self) -> Option<(&JobResult<Box<FlutterAnalysis>>, bool)> {
        self.flutter
            .as_ref()
            .map(|(g, r)| (r, *g == self.generation))
    }

    /// The newest flutter-speed sensitivities received, and whether they are current.
    pub(super) fn flutter_sensitivities(
        &self,
    ) -> Option<(&JobResult<Box<FlutterSensitivities>>, bool)> {
        self.flutter_sensitivities
            .as_ref()
            .map(|(g, r)| (r, *g == self.generation))
    }

    /// The newest flutter boundary received, and whether it is current.
    pub(super) fn boundary(&self) -> Option<(&JobResult<Vec<ConditionResult>>, bool)> {
        self.boundary
            .as_ref()
            .map(|(g, r)| (r, *g == self.generation))
    }

    /// The baseline's flutter speed, see [`super::App::baseline_flutter`].
    pub(super) fn baseline_flutter(&self) -> Option<Option<f64>> {
        if self
            .tracking
            .as_ref()
            .is_some_and(|t| t.not_compared.is_some())
        {
            return None;
        }
        self.baseline_flutter.and_then(|(_, s)| s)
    }

    /// The solution on screen becomes the baseline; false before the first solve.
    pub(super) fn set_baseline(&mut self, model: &Model) -> bool {
        let Some(sol) = &self.solution else {
            return false;
        };
        let b = Baseline::of(model, sol);
        self.tracking = Some(b.track(model, sol));
        self.baseline = Some(b);
        true
    }

    /// The current flutter speed becomes the baseline's (now, or when the current analysis
    /// arrives); `None` without aero data.
    pub(super) fn set_flutter_baseline(&mut self, model: &Model) {
        if model.aero.is_none() {
            self.baseline_flutter = None;
            return;
        }
        let known = match &self.flutter {
            Some((g, r)) if *g == self.generation => Some(flutter_speed(r)),
            _ => None,
        };
        self.baseline_flutter = Some((self.generation, known));
        // Still being computed: the edits after `b` would drop that request (only the newest
        // counts), so the baseline gets its own.
        if known.is_none()
            && self.solve_error.is_none()
            && let Some(sol) = &self.solution
        {
            self.background.submit(Request::FlutterBaseline {
                generation: self.generation,
                model: Box::new(model.clone()),
                solution: Box::new(sol.clone()),
            });
        }
    }

    /// The current generation's flutter job again, with `extras`, where what they ask for is
    /// missing.
    pub(super) fn request_flutter_extras(&mut self, model: &Model, extras: FlutterExtras) {
        let have = |g: Option<u64>| g == Some(self.generation);
        let missing = (extras.sensitivities
            && !have(self.flutter_sensitivities.as_ref().map(|(g, _)| *g)))
            || (extras.boundary.is_some() && !have(self.boundary.as_ref().map(|(g, _)| *g)));
        if !missing || self.solve_error.is_some() {
            return;
        }
        if let Some(sol) = &self.solution {
            self.background.submit(Request::Flutter {
                generation: self.generation,
                model: Box::new(model.clone()),
                solution: Box::new(sol.clone()),
                extras,
            });
        }
    }

    /// Whether a background job has not answered yet.
    pub(super) fn background_pending(&self) -> bool {
        self.background.pending()
    }

    /// Take the outcomes that have arrived, without waiting; whether any did.
    pub(super) fn receive(&mut self) -> bool {
        let got = self.background.poll();
        let any = !got.is_empty();
        self.store(got);
        any
    }

    /// Wait (at most `timeout`) for the pending jobs and take their outcomes.
    pub(super) fn wait(&mut self, timeout: std::time::Duration) {
        let got = self.background.wait(timeout);
        self.store(got);
    }

    /// Set the terminal loop's waker, and take an outcome that arrived before.
    pub(super) fn set_waker(&mut self, waker: Option<Waker>) {
        self.background.set_waker(waker.clone());
        self.waker = waker;
        self.receive();
    }

    fn store(&mut self, outcomes: Vec<Outcome>) {
        for o in outcomes {
            match o {
                Outcome::Estimate { generation, result } => {
                    if self
                        .estimates
                        .as_ref()
                        .is_none_or(|(g, _)| generation >= *g)
                    {
                        self.estimates = Some((generation, result));
                    }
                }
                Outcome::Flutter {
                    generation,
                    result,
                    extras,
                    ..
                } => {
                    if let Some(x) = extras.sensitivities
                        && self
                            .flutter_sensitivities
                            .as_ref()
                            .is_none_or(|(g, _)| generation >= *g)
                    {
                        self.flutter_sensitivities = Some((generation, x));
                    }
                    if let Some(x) = extras.boundary
                        && self.boundary.as_ref().is_none_or(|(g, _)| generation >= *g)
                    {
                        self.boundary = Some((generation, x));
                    }
                    if let Some((g, known @ None)) = &mut self.baseline_flutter
                        && *g == generation
                    {
                        *known = Some(flutter_speed(&result));
                    }
                    // An older generation's analysis never replaces a newer one.
                    if self.flutter.as_ref().is_none_or(|(g, _)| generation >= *g) {
                        self.flutter = Some((generation, result));
                    }
                }
            }
        }
    }
}

/// The conditions of the flutter boundary: the model's own (`aero.conditions`), or else 0 to
/// 20 km every 2 km of the standard atmosphere in a known unit system (without the altitudes
/// where `speed_max` would pass the compressibility limit), or else the model's density times
/// 1 down to 0.1.
pub fn boundary_airs(model: &Model) -> Vec<Air> {
    let own = crate::flutter::air_of(model);
    if !own.is_empty() {
        return own;
    }
    let Some(aero) = &model.aero else {
        return Vec::new();
    };
    match crate::units::UnitSystem::of(&model.units) {
        Some(system) => (0..=10)
            .map(|i| 2000.0 * i as f64)
            .map(|h| {
                let (density, sound) = crate::atmosphere::isa_in(h, system);
                Air {
                    altitude_m: Some(h),
                    density,
                    speed_of_sound: aero.speed_of_sound.map(|_| sound),
                }
            })
            .filter(|a| {
                a.speed_of_sound.is_none_or(|c| {
                    aero.speed_max * model.sweep().cos().abs() / c <= crate::model::MACH_LIMIT
                })
            })
            .collect(),
        None => (0..10)
            .map(|i| Air {
                altitude_m: None,
                density: aero.density * (1.0 - 0.1 * i as f64),
                speed_of_sound: aero.speed_of_sound,
            })
            .collect(),
    }
}

/// The flutter speed of an analysis (`None`: no flutter point in range, or no analysis).
fn flutter_speed(r: &JobResult<Box<FlutterAnalysis>>) -> Option<f64> {
    r.as_ref().ok().and_then(|a| a.flutter).map(|p| p.speed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::background::JobError;

    #[test]
    fn an_older_flutter_analysis_never_replaces_a_newer_one() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/goland_wing.yaml");
        let model = Model::load(std::path::Path::new(path)).unwrap();
        let mut r = Results::new();
        r.solve(
            &model,
            &Analysis::from_model(&model),
            FlutterExtras::default,
        )
        .unwrap();
        r.wait(std::time::Duration::from_secs(60));
        let g = r.generation;
        let outcome = |generation, what: JobError| Outcome::Flutter {
            generation,
            baseline: false,
            result: Err(what),
            extras: Default::default(),
        };
        let current = JobError::NoFlutterPoint;
        let stale = JobError::Flutter(crate::flutter::FlutterError::NoAero);
        r.store(vec![outcome(g, current.clone()), outcome(g - 1, stale)]);
        let (got, is_current) = r.flutter().unwrap();
        assert!(is_current);
        assert_eq!(got.as_ref().unwrap_err(), &current);
    }
}
