//! Work that must not block a key: one worker thread, fed requests and answering with
//! outcomes over channels, each tagged with the generation of the model and analysis it was
//! computed for. This is the workbench's one home for off-key-path work; a new kind of job is a
//! variant of [`Request`] and of [`Outcome`] and an arm of [`compute`].
//!
//! In the terminal the outcome wakes the loop through the app's [`Waker`] (`tui::event`): the
//! closure it hands over takes the outcomes on the loop's thread, and the loop redraws (so the
//! loop itself still blocks, with no CPU while idle). Headless (`render`, tests, benchmarks)
//! there is no waker, and whoever needs the outcome waits for it ([`Background::wait`];
//! `render` does, so its frames are deterministic).
//!
//! The worker waits until no new request has come for [`QUIET`] and then takes the newest,
//! dropping the older ones (only the current model matters): a burst of keys costs one
//! computation, after it, not one per key, and the keys of the burst do not share the
//! processor with it. The app keeps showing the previous outcome, marked as updating, until
//! the current generation's arrives.

use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender, TryRecvError, channel};
use std::sync::{Arc, Mutex};

/// How long the requests must stop before the worker starts on the newest.
pub const QUIET: Duration = Duration::from_millis(80);
use std::thread;
use std::time::{Duration, Instant};

use crate::estimate::{self, Estimates};

/// The workbench computes the reference for the first this many elastic modes (about what the
/// Modes panel shows; 30 ms instead of 100-300 ms for 24); the modes above are bounded from
/// them.
pub const ESTIMATED_MODES: usize = 12;
use crate::model::Model;
use crate::solver::{Analysis, Solver};
use crate::tui::app::Effect;
use crate::tui::event::Waker;

/// A job for the worker.
#[derive(Debug, Clone)]
pub enum Request {
    /// The error estimates of the model's solution against the finite-element reference.
    Estimate {
        generation: u64,
        model: Box<Model>,
        analysis: Analysis,
    },
}

impl Request {
    fn generation(&self) -> u64 {
        match self {
            Request::Estimate { generation, .. } => *generation,
        }
    }
}

/// What a job produced.
#[derive(Debug, Clone)]
pub enum Outcome {
    /// The estimates, or the one-line reason there are none.
    Estimate {
        generation: u64,
        result: Result<Estimates, String>,
    },
}

impl Outcome {
    pub fn generation(&self) -> u64 {
        match self {
            Outcome::Estimate { generation, .. } => *generation,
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
                .map_err(|e| e.to_string())
                .and_then(|sol| {
                    estimate::estimate_first(&model, &sol, ESTIMATED_MODES)
                        .map_err(|e| format!("no error estimate: {e}"))
                });
            Outcome::Estimate { generation, result }
        }
    }
}

/// The worker and the channels to it.
pub struct Background {
    to_worker: Sender<Request>,
    from_worker: Receiver<Outcome>,
    /// The newest generation submitted and not yet answered.
    pending: Option<u64>,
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
        thread::spawn(move || {
            while let Ok(mut req) = requests.recv() {
                // Only the newest request matters, once the requests have stopped.
                loop {
                    match requests.recv_timeout(QUIET) {
                        Ok(newer) => req = newer,
                        Err(RecvTimeoutError::Timeout) => break,
                        Err(RecvTimeoutError::Disconnected) => return,
                    }
                }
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
                    w.wake(|app| {
                        app.receive_background();
                        Effect::None
                    });
                }
            }
        });
        Background {
            to_worker,
            from_worker,
            pending: None,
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
        let generation = req.generation();
        if self.to_worker.send(req).is_ok() {
            self.pending = Some(generation);
        }
    }

    /// Whether a submitted job has not answered yet.
    pub fn pending(&self) -> bool {
        self.pending.is_some()
    }

    fn received(&mut self, o: &Outcome) {
        if self.pending == Some(o.generation()) {
            self.pending = None;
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
                    self.pending = None;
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
        while self.pending.is_some() {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.from_worker.recv_timeout(left) {
                Ok(o) => {
                    self.received(&o);
                    out.push(o);
                }
                Err(RecvTimeoutError::Timeout) => break,
                Err(RecvTimeoutError::Disconnected) => {
                    self.pending = None;
                    break;
                }
            }
        }
        out
    }
}
