//! Work that must not block a key: one worker thread, fed requests and answering with
//! outcomes over channels, each tagged with the generation of the model and analysis it was
//! computed for. This is the workbench's one home for off-key-path work; a new kind of job is a
//! variant of [`Request`] and of [`Outcome`] and an arm of [`compute`].
//!
//! In the terminal the outcome wakes the loop through the app's [`Waker`] (`tui::event`): the
//! loop has the app take the outcomes on the loop's thread, and redraws (so the
//! loop itself still blocks, with no CPU while idle). Headless (`render`, tests, benchmarks)
//! there is no waker, and whoever needs the outcome waits for it ([`Background::wait`];
//! `render` does, so its frames are deterministic).
//!
//! The worker keeps the newest request of each kind and starts on one once no request of its
//! kind has come for that kind's quiet time ([`Kind::quiet`]), dropping the older ones (only
//! the current model matters): a burst of keys costs one computation of each kind, after it,
//! not one per key, and the keys of the burst do not share the processor with it. The kinds
//! are independent: a new flutter request does not drop the pending estimate, and the
//! flutter analysis (short, and what the status line shows) goes first when both are due. The
//! app keeps showing the previous outcome, marked as updating, until the current generation's
//! arrives.

use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender, TryRecvError, channel};
use std::sync::{Arc, Mutex};

/// How long the requests for the error estimates must stop before the worker starts on the
/// newest.
pub const QUIET: Duration = Duration::from_millis(80);
/// The same for the flutter analysis: shorter, so that the flutter panel is current within
/// 100 ms of an edit (quiet time + solve + 10-40 ms of analysis), and still longer than a
/// held key's repeat interval (about 30 ms), so a held key does not start one per repeat.
pub const FLUTTER_QUIET: Duration = Duration::from_millis(40);
use std::thread;
use std::time::{Duration, Instant};

use thiserror::Error;

use crate::estimate::{self, Estimates};
use crate::flutter::sensitivity::FlutterSensitivities;
use crate::flutter::{self, Air, ConditionResult, FlutterAnalysis, FlutterError};
use crate::reference::FemError;
use crate::solver::SolveError;

/// The workbench computes the reference for the first this many elastic modes (about what the
/// Modes panel shows; 30 ms instead of 100-300 ms for 24); the modes above are bounded from
/// them.
pub const ESTIMATED_MODES: usize = 12;
use crate::model::Model;
use crate::solver::{Analysis, Solution, Solver};
use crate::tui::event::Waker;

/// Why a background job has no result: one line, shown where the result would be.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum JobError {
    /// The model could not be solved for the error estimates.
    #[error("{0}")]
    Solve(#[from] SolveError),
    /// The finite-element reference behind the error estimates could not be computed.
    #[error("no error estimate: {0}")]
    Estimate(#[from] FemError),
    /// The flutter analysis, its sensitivities or its boundary could not be computed.
    #[error("{0}")]
    Flutter(#[from] FlutterError),
    /// The flutter-speed sensitivities need a flutter point that is not unstable from rest.
    #[error("no flutter point to differentiate")]
    NoFlutterPoint,
}

/// A background job's result, or why there is none.
pub type JobResult<T> = Result<T, JobError>;

/// A job for the worker.
#[derive(Debug, Clone)]
pub enum Request {
    /// The error estimates of the model's solution against the finite-element reference.
    Estimate {
        generation: u64,
        model: Box<Model>,
        analysis: Analysis,
    },
    /// The flutter analysis of the model on its solved modes (the solution on screen), with
    /// what the panels showing it need besides.
    Flutter {
        generation: u64,
        model: Box<Model>,
        solution: Box<Solution>,
        extras: FlutterExtras,
    },
    /// The same for the baseline (`b` while the current analysis was still pending): its own
    /// slot, so that the edits after it do not drop it, and no quiet time.
    FlutterBaseline {
        generation: u64,
        model: Box<Model>,
        solution: Box<Solution>,
    },
}

/// What a flutter job computes beyond the analysis.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FlutterExtras {
    /// The flutter speed's sensitivities (`S` with the flutter panel shown).
    pub sensitivities: bool,
    /// The flutter boundary at these conditions (`F`).
    pub boundary: Option<Vec<Air>>,
}

/// What the extras of a flutter job gave (`None` where they were not asked for).
#[derive(Debug, Clone, Default)]
pub struct FlutterExtrasOutcome {
    pub sensitivities: Option<JobResult<Box<FlutterSensitivities>>>,
    pub boundary: Option<JobResult<Vec<ConditionResult>>>,
}

/// The kinds of job: each has its own newest request, quiet time and pending generation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Estimate,
    Flutter,
    FlutterBaseline,
}

impl Kind {
    /// Every kind, in the order the worker takes due jobs (the quick one first).
    pub const ALL: [Kind; 3] = [Kind::FlutterBaseline, Kind::Flutter, Kind::Estimate];

    fn index(self) -> usize {
        match self {
            Kind::Estimate => 0,
            Kind::Flutter => 1,
            Kind::FlutterBaseline => 2,
        }
    }

    /// How long the requests of this kind must stop before the worker starts on the newest.
    pub fn quiet(self) -> Duration {
        match self {
            Kind::Estimate => QUIET,
            Kind::Flutter => FLUTTER_QUIET,
            Kind::FlutterBaseline => Duration::ZERO,
        }
    }
}

impl Request {
    fn generation(&self) -> u64 {
        match self {
            Request::Estimate { generation, .. }
            | Request::Flutter { generation, .. }
            | Request::FlutterBaseline { generation, .. } => *generation,
        }
    }

    pub fn kind(&self) -> Kind {
        match self {
            Request::Estimate { .. } => Kind::Estimate,
            Request::Flutter { .. } => Kind::Flutter,
            Request::FlutterBaseline { .. } => Kind::FlutterBaseline,
        }
    }
}

/// What a job produced.
#[derive(Debug, Clone)]
pub enum Outcome {
    /// The estimates, or the one-line reason there are none.
    Estimate {
        generation: u64,
        result: JobResult<Estimates>,
    },
    /// The flutter analysis, or the one-line reason there is none (`baseline`: the answer to
    /// a [`Request::FlutterBaseline`]), and its extras.
    Flutter {
        generation: u64,
        baseline: bool,
        result: JobResult<Box<FlutterAnalysis>>,
        extras: FlutterExtrasOutcome,
    },
}

impl Outcome {
    pub fn generation(&self) -> u64 {
        match self {
            Outcome::Estimate { generation, .. } | Outcome::Flutter { generation, .. } => {
                *generation
            }
        }
    }

    pub fn kind(&self) -> Kind {
        match self {
            Outcome::Estimate { .. } => Kind::Estimate,
            Outcome::Flutter {
                baseline: false, ..
            } => Kind::Flutter,
            Outcome::Flutter { baseline: true, .. } => Kind::FlutterBaseline,
        }
    }
}

/// Carry out one request (on the worker thread).
fn compute(req: Request) -> Outcome {
    match req {
        Request::Estimate {
            generation,
            model,
            analysis,
        } => {
            let result = Solver::new()
                .solve(&model, &analysis)
                .map_err(JobError::from)
                .and_then(|sol| {
                    estimate::estimate_first(&model, &sol, ESTIMATED_MODES).map_err(JobError::from)
                });
            Outcome::Estimate { generation, result }
        }
        Request::Flutter {
            generation,
            model,
            solution,
            extras,
        } => {
            let result = analyze(&model, &solution);
            let extras = match &result {
                Ok(a) => compute_extras(&model, &solution, a, &extras),
                Err(_) => FlutterExtrasOutcome::default(),
            };
            Outcome::Flutter {
                generation,
                baseline: false,
                result,
                extras,
            }
        }
        Request::FlutterBaseline {
            generation,
            model,
            solution,
        } => Outcome::Flutter {
            generation,
            baseline: true,
            result: analyze(&model, &solution),
            extras: FlutterExtrasOutcome::default(),
        },
    }
}

/// The sensitivities of the flutter point (none without one, or unstable from rest) and the
/// boundary.
fn compute_extras(
    model: &Model,
    solution: &Solution,
    a: &FlutterAnalysis,
    extras: &FlutterExtras,
) -> FlutterExtrasOutcome {
    let sensitivities = extras.sensitivities.then(|| match a.flutter {
        Some(p) if !p.unstable_from_rest => {
            flutter::sensitivity::flutter_sensitivities(model, solution, &p)
                .map(Box::new)
                .map_err(JobError::from)
        }
        _ => Err(JobError::NoFlutterPoint),
    });
    let boundary = extras.boundary.as_ref().map(|airs| {
        flutter::ModalAero::new(model, solution)
            .and_then(|m| flutter::analyze_conditions(&m, airs))
            .map_err(JobError::from)
    });
    FlutterExtrasOutcome {
        sensitivities,
        boundary,
    }
}

fn analyze(model: &Model, solution: &Solution) -> JobResult<Box<FlutterAnalysis>> {
    flutter::analyze(model, solution)
        .map(Box::new)
        .map_err(JobError::from)
}

/// The worker: the newest request of each kind and when it came; runs each once its kind has
/// been quiet long enough, until the request channel closes.
fn work(requests: Receiver<Request>, outcomes: Sender<Outcome>, shared: Arc<Mutex<Option<Waker>>>) {
    let mut newest: [Option<(Request, Instant)>; 3] = [None, None, None];
    loop {
        // Whatever came meanwhile (during a job) replaces the older requests first.
        loop {
            match requests.try_recv() {
                Ok(r) => {
                    let k = r.kind().index();
                    newest[k] = Some((r, Instant::now()));
                }
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => return,
            }
        }
        // The first job due, if any is.
        let now = Instant::now();
        let due = Kind::ALL.into_iter().find(|k| {
            newest[k.index()]
                .as_ref()
                .is_some_and(|(_, at)| now >= *at + k.quiet())
        });
        if let Some(k) = due {
            let Some((req, _)) = newest[k.index()].take() else {
                continue;
            };
            if outcomes.send(compute(req)).is_err() {
                return;
            }
            // After the send: a waker set meanwhile either sees it here, or the app takes
            // the outcome when it sets the waker (`App::set_waker` polls).
            let wake = shared
                .lock()
                .map(|w| w.clone())
                .unwrap_or_else(|e| e.into_inner().clone());
            if let Some(w) = wake {
                // The loop takes the outcome on its own thread and redraws.
                w.wake();
            }
            continue;
        }
        // Wait for a request, until the next job falls due (forever when none is waiting).
        let next_due = Kind::ALL
            .into_iter()
            .filter_map(|k| newest[k.index()].as_ref().map(|(_, at)| *at + k.quiet()))
            .min();
        let got = match next_due {
            Some(t) => match requests.recv_timeout(t.saturating_duration_since(now)) {
                Ok(r) => Some(r),
                Err(RecvTimeoutError::Timeout) => None,
                Err(RecvTimeoutError::Disconnected) => return,
            },
            None => match requests.recv() {
                Ok(r) => Some(r),
                Err(_) => return,
            },
        };
        // Only the newest request of a kind matters, once its requests have stopped.
        if let Some(r) = got {
            let k = r.kind().index();
            newest[k] = Some((r, Instant::now()));
        }
    }
}

/// The worker and the channels to it.
pub struct Background {
    to_worker: Sender<Request>,
    from_worker: Receiver<Outcome>,
    /// Per kind, the newest generation submitted and not yet answered.
    pending: [Option<u64>; 3],
    /// The terminal loop's waker, read by the worker when an outcome is ready.
    waker: Arc<Mutex<Option<Waker>>>,
}

impl std::fmt::Debug for Background {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Background")
            .field("pending", &self.pending)
            .finish()
    }
}

impl Default for Background {
    fn default() -> Background {
        Background::new()
    }
}

impl Background {
    /// Start the worker. It ends when the `Background` is dropped (its request channel
    /// closes); a job in progress finishes first and its outcome is discarded.
    pub fn new() -> Background {
        let (to_worker, requests) = channel::<Request>();
        let (outcomes, from_worker) = channel::<Outcome>();
        let waker: Arc<Mutex<Option<Waker>>> = Arc::default();
        let shared = waker.clone();
        thread::spawn(move || work(requests, outcomes, shared));
        Background {
            to_worker,
            from_worker,
            pending: [None, None, None],
            waker,
        }
    }

    /// Wake the terminal loop through `waker` whenever an outcome is ready (`None`: headless).
    pub fn set_waker(&self, waker: Option<Waker>) {
        match self.waker.lock() {
            Ok(mut w) => *w = waker,
            Err(e) => *e.into_inner() = waker,
        }
    }

    /// Queue a job.
    pub fn submit(&mut self, req: Request) {
        let (generation, kind) = (req.generation(), req.kind());
        if self.to_worker.send(req).is_ok() {
            self.pending[kind.index()] = Some(generation);
        }
    }

    /// Whether a submitted job (of any kind) has not answered yet.
    pub fn pending(&self) -> bool {
        self.pending.iter().any(Option::is_some)
    }

    /// Whether a submitted job of this kind has not answered yet.
    pub fn pending_kind(&self, kind: Kind) -> bool {
        self.pending[kind.index()].is_some()
    }

    fn received(&mut self, o: &Outcome) {
        let slot = &mut self.pending[o.kind().index()];
        if *slot == Some(o.generation()) {
            *slot = None;
        }
    }

    /// The outcomes that have arrived, without waiting.
    pub fn poll(&mut self) -> Vec<Outcome> {
        let mut out = Vec::new();
        loop {
            match self.from_worker.try_recv() {
                Ok(o) => {
                    self.received(&o);
                    out.push(o);
                }
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => {
                    self.pending = [None, None, None];
                    break;
                }
            }
        }
        out
    }

    /// The outcomes up to the pending job's, waiting for it at most `timeout`.
    pub fn wait(&mut self, timeout: Duration) -> Vec<Outcome> {
        let deadline = Instant::now() + timeout;
        let mut out = self.poll();
        while self.pending() {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.from_worker.recv_timeout(left) {
                Ok(o) => {
                    self.received(&o);
                    out.push(o);
                }
                Err(RecvTimeoutError::Timeout) => break,
                Err(RecvTimeoutError::Disconnected) => {
                    self.pending = [None, None, None];
                    break;
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_job_error_reads_as_the_error_behind_it() {
        let fem = FemError::InvalidModel(crate::model::FieldError::new(
            crate::model::Field::Semispan,
            crate::model::Rule::Positive,
            None,
        ));
        assert_eq!(
            JobError::from(fem.clone()).to_string(),
            format!("no error estimate: {fem}")
        );
        let flutter = FlutterError::NoAero;
        assert_eq!(
            JobError::from(flutter.clone()).to_string(),
            flutter.to_string()
        );
        assert_eq!(
            JobError::NoFlutterPoint.to_string(),
            "no flutter point to differentiate"
        );
    }
}
