//! A pool of Web Workers for the runs of an uncertainty study: one [`WorkerClient`] per worker,
//! each with its own cached chain for the page's lifetime (a geometry-only study computes the
//! ground transfer once per worker, then serves it from that worker's cache). Runs go out in small
//! batches to whichever worker is free, so a slow run does not hold up the others; a cancelled
//! job stops handing out runs at once, and what the workers still finish is dropped by its id.

use super::protocol::{Reply, Request};
use super::worker_client::{Event, WorkerClient};
use crate::scenario::Scenario;
use crate::study::sampling::Drawn;
use crate::study::uncertainty::Sample;
use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::Rc;

/// The most workers a pool starts (each holds a chain and its cache: ~100 MB).
pub const MAX_WORKERS: usize = 4;

/// The workers to use by default: one per logical core, 1 to [`MAX_WORKERS`].
pub fn default_workers() -> usize {
    let n = web_sys::window().map(|w| w.navigator().hardware_concurrency()).unwrap_or(1.0);
    (n as usize).clamp(1, MAX_WORKERS)
}

/// The id of [`Pool::warm`]'s runs (no job's: their samples are not reported).
const WARM_ID: u64 = u64::MAX;

/// One run of a job: (part, index in that part's design, drawn values).
type Run = (usize, usize, Vec<(String, Drawn)>);

/// What the pool reports.
pub enum PoolEvent {
    /// A run of part `part` of job `id` came back (or failed: `sample.error`) from `worker`.
    Sample { id: u64, part: usize, worker: usize, sample: Sample, cached: Vec<String>, ms: f64 },
}

struct Slot {
    client: WorkerClient,
    /// The runs sent to this worker and not yet answered: (job id, runs).
    busy: Option<(u64, Vec<(usize, usize)>)>,
}

struct Job {
    id: u64,
    bases: Vec<Scenario>,
    pending: VecDeque<Run>,
    workers: usize,
}

struct Inner {
    slots: Vec<Slot>,
    job: Option<Job>,
    on_event: Rc<dyn Fn(PoolEvent)>,
}

/// Handle on the pool; cheap to clone.
#[derive(Clone)]
pub struct Pool(Rc<RefCell<Inner>>);

impl Pool {
    pub fn new(on_event: impl Fn(PoolEvent) + 'static) -> Self {
        Pool(Rc::new(RefCell::new(Inner { slots: vec![], job: None, on_event: Rc::new(on_event) })))
    }

    /// Starts job `id`: each run of `runs` is `bases[part]` with its drawn values; on `workers`
    /// workers (started as needed, kept afterwards with their caches). Replaces a running job.
    pub fn start(&self, id: u64, bases: Vec<Scenario>, runs: Vec<Run>, workers: usize) {
        self.ensure(workers);
        self.0.borrow_mut().job = Some(Job { id, bases, pending: runs.into(), workers: workers.clamp(1, MAX_WORKERS) });
        self.dispatch();
    }

    /// Starts `workers` workers (as needed) and runs `base` once in each that is free, before any
    /// study: a fresh worker's first run is a cold chain in code V8 has not optimized yet (5–8× a
    /// warm run, issue 27), which would otherwise open every worker's share of the first study.
    pub fn warm(&self, base: &Scenario, workers: usize) {
        self.ensure(workers);
        let mut sends = vec![];
        for slot in self.0.borrow_mut().slots.iter_mut().take(workers) {
            if slot.busy.is_none() {
                slot.busy = Some((WARM_ID, vec![]));
                sends.push(slot.client.clone());
            }
        }
        let request = Request::UncertaintyRuns { id: WARM_ID, base: Box::new(base.clone()), runs: vec![(0, vec![])] };
        for client in sends {
            client.request(WARM_ID, &request);
        }
    }

    /// At least `workers` workers (1 to [`MAX_WORKERS`]).
    fn ensure(&self, workers: usize) {
        let workers = workers.clamp(1, MAX_WORKERS);
        while self.0.borrow().slots.len() < workers {
            let k = self.0.borrow().slots.len();
            let me = self.clone();
            let client = WorkerClient::new(move |ev| me.on_worker(k, ev));
            self.0.borrow_mut().slots.push(Slot { client, busy: None });
        }
    }

    /// Stops handing out the runs of the current job.
    pub fn cancel(&self) {
        self.0.borrow_mut().job = None;
    }

    /// Sends a batch to every free worker the job may use.
    fn dispatch(&self) {
        let mut sends = vec![];
        {
            let mut inner = self.0.borrow_mut();
            let Inner { slots, job, .. } = &mut *inner;
            let Some(job) = job else { return };
            for slot in slots.iter_mut().take(job.workers) {
                if slot.busy.is_some() || job.pending.is_empty() {
                    continue;
                }
                // Small batches (one or two runs): the workers finish together, and Cancel leaves
                // at most two runs to finish in each.
                let batch = (job.pending.len() / (4 * job.workers)).clamp(1, 2);
                let part = job.pending[0].0;
                let mut runs = vec![];
                while runs.len() < batch && job.pending.front().is_some_and(|r| r.0 == part) {
                    if let Some((_, index, drawn)) = job.pending.pop_front() {
                        runs.push((index, drawn));
                    }
                }
                slot.busy = Some((job.id, runs.iter().map(|r| (part, r.0)).collect()));
                let request = Request::UncertaintyRuns { id: job.id, base: Box::new(job.bases[part].clone()), runs };
                sends.push((slot.client.clone(), job.id, request));
            }
        }
        for (client, id, request) in sends {
            client.request(id, &request);
        }
    }

    fn on_worker(&self, k: usize, ev: Event) {
        let emit = self.0.borrow().on_event.clone();
        match ev {
            Event::Reply(Reply::UncertaintySample { id, sample, cached, ms }) => {
                let part = {
                    let mut inner = self.0.borrow_mut();
                    let Some(slot) = inner.slots.get_mut(k) else { return };
                    match &mut slot.busy {
                        Some((job, runs)) if *job == id => {
                            let pos = runs.iter().position(|r| r.1 == sample.index);
                            pos.map(|p| runs.remove(p).0)
                        }
                        _ => None,
                    }
                };
                if let Some(part) = part {
                    emit(PoolEvent::Sample { id, part, worker: k, sample: *sample, cached, ms });
                }
            }
            Event::Reply(Reply::UncertaintyRunsDone { .. }) => {
                self.fail_busy(k, "the worker skipped it");
                self.dispatch();
            }
            Event::Reply(Reply::BadRequest { message }) => {
                self.fail_busy(k, &format!("the worker refused it: {message}"));
                self.dispatch();
            }
            Event::Crashed(message) => {
                self.fail_busy(k, &format!("the worker stopped: {message}"));
                self.dispatch();
            }
            Event::Reply(_) => {}
        }
    }

    /// The runs worker `k` still owed, reported as failed with `why`; the worker is free again.
    fn fail_busy(&self, k: usize, why: &str) {
        let owed = self.0.borrow_mut().slots.get_mut(k).and_then(|s| s.busy.take());
        let emit = self.0.borrow().on_event.clone();
        if let Some((id, runs)) = owed {
            for (part, index) in runs {
                let sample = Sample { index, error: Some(format!("run {index}: {why}")), ..Sample::default() };
                emit(PoolEvent::Sample { id, part, worker: k, sample, cached: vec![], ms: 0.0 });
            }
        }
    }
}
