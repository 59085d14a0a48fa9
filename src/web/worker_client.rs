//! The app's side of the worker: spawns it, keeps at most one run in flight and one queued (the
//! newest edit wins), and restarts the worker when it crashes.
//!
//! A raw `web_sys::Worker` is used rather than gloo-worker: both gloo-worker 0.5 and 0.6 load a
//! `no-modules` worker with `wasm_bindgen("…_bg.wasm")`, which wasm-bindgen 0.2.130 reports as a
//! deprecated initialisation on the console, and neither exposes the worker's `error` event that
//! crash recovery needs. The loader here passes `{ module_or_path }` and listens for `error`.

use super::dom;
use super::protocol::{EarlyStages, Reply, Request, WireKind, WireResults};
use crate::results::Results;
use crate::scenario::Scenario;
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{ErrorEvent, MessageEvent, Worker};

/// What the client tells the app.
pub enum Event {
    Reply(Reply),
    /// The worker died (a panic, an uncaught exception, or it failed to load) and was restarted.
    Crashed(String),
}

type Handler = Rc<dyn Fn(Event)>;

struct Inner {
    worker: Option<Worker>,
    ready: bool,
    in_flight: Option<u64>,
    queued: Option<(u64, String)>,
    /// The request sent before the worker said `Ready`: queued again if that worker fails to start.
    unconfirmed: Option<(u64, String)>,
    /// The id of the default scenario's run index.html asked the adopted worker for, until the
    /// app asks for its first run.
    prestarted: Option<u64>,
    /// The scenarios of the runs asked for, to put back into their results (newest last).
    scenarios: Vec<(u64, Scenario)>,
    /// The early (stage 0–2) results of the run in flight, completed by its `Rest` message.
    early: Option<(u64, Results)>,
    /// The outputs of stages 0–2 the worker sent last, put back where it leaves them out.
    sent: EarlyStages,
    on_event: Handler,
    /// When the worker crashed recently [ms]; three crashes within [`CRASH_WINDOW_MS`] stop the
    /// automatic restarts (a worker that cannot even start would otherwise loop).
    crashes: Vec<f64>,
    _closures: Vec<Closure<dyn FnMut(JsValue)>>,
}

const CRASH_WINDOW_MS: f64 = 10_000.0;

/// Handle on the worker; cheap to clone.
#[derive(Clone)]
pub struct WorkerClient(Rc<RefCell<Inner>>);

/// A file served beside the page (`./name`), resolved against the page's address: the worker's
/// wasm, and its loader `worker-loader.js` (wasm-bindgen's glue, then the module from the page's
/// message `{ module_or_path }`, see [`send_module`]; requests that come before the wasm listens
/// are kept for it, so the app sends its first run without waiting for `Ready`).
fn beside_page(name: &str) -> Result<String, String> {
    web_sys::Url::new_with_base(&format!("./{name}"), &dom::href()).map(|u| u.href()).map_err(|_| format!("cannot resolve ./{name}"))
}

/// The worker index.html started with the page (`window.crossvibEarlyWorker`: the worker, its
/// module already sent, the events it sent before the app listened, and the id of the default
/// scenario's run asked for where the address has no fragment), taken once.
fn take_early_worker() -> Option<(Worker, js_sys::Array, Option<u64>)> {
    let global = js_sys::global();
    let early = js_sys::Reflect::get(&global, &"crossvibEarlyWorker".into()).ok().filter(|e| e.is_object())?;
    let _ = js_sys::Reflect::set(&global, &"crossvibEarlyWorker".into(), &JsValue::UNDEFINED);
    let worker = js_sys::Reflect::get(&early, &"worker".into()).ok()?.dyn_into::<Worker>().ok()?;
    let events = js_sys::Reflect::get(&early, &"events".into()).ok()?.dyn_into::<js_sys::Array>().ok()?;
    let run = js_sys::Reflect::get(&early, &"run".into()).ok().and_then(|r| r.as_f64()).filter(|r| *r >= 1.0 && r.fract() == 0.0).map(|r| r as u64);
    Some((worker, events, run))
}

/// Hands the worker its wasm: the module index.html started compiling with the page
/// (`window.crossvibWorkerModule`, compiled once for every worker the app starts), or its URL when
/// there is none or it cannot be sent (the worker then fetches and compiles it itself).
fn send_module(worker: Worker) {
    let Ok(url) = beside_page("worker_bg.wasm") else { return };
    let pending = js_sys::Reflect::get(&js_sys::global(), &"crossvibWorkerModule".into()).ok().and_then(|p| p.dyn_into::<js_sys::Promise>().ok());
    leptos::task::spawn_local(async move {
        let module = match pending {
            Some(p) => wasm_bindgen_futures::JsFuture::from(p).await.ok().filter(|m| m.is_instance_of::<js_sys::WebAssembly::Module>()),
            None => None,
        };
        let message = |m: &JsValue| {
            let o = js_sys::Object::new();
            js_sys::Reflect::set(&o, &"module_or_path".into(), m).map(|_| o)
        };
        if module.and_then(|m| message(&m).ok()).is_none_or(|o| worker.post_message(&o).is_err()) {
            if let Ok(o) = message(&JsValue::from_str(&url)) {
                let _ = worker.post_message(&o);
            }
        }
    });
}

impl WorkerClient {
    /// Spawns the worker; `on_event` receives every reply and crash.
    pub fn new(on_event: impl Fn(Event) + 'static) -> Self {
        Self::with(on_event, false)
    }

    /// [`WorkerClient::new`] on the worker index.html started with the page, where there is one
    /// (the chain's: its wasm is ready by the time the app asks for the first run, issue 27).
    pub fn adopting(on_event: impl Fn(Event) + 'static) -> Self {
        Self::with(on_event, true)
    }

    fn with(on_event: impl Fn(Event) + 'static, adopt: bool) -> Self {
        let client = WorkerClient(Rc::new(RefCell::new(Inner {
            worker: None,
            ready: false,
            in_flight: None,
            queued: None,
            unconfirmed: None,
            prestarted: None,
            scenarios: vec![],
            early: None,
            sent: EarlyStages::default(),
            on_event: Rc::new(on_event),
            crashes: vec![],
            _closures: vec![],
        })));
        match adopt.then(take_early_worker).flatten() {
            Some((worker, events, run)) => {
                client.attach(worker, Some(events));
                client.0.borrow_mut().prestarted = run;
            }
            None => client.spawn(),
        }
        client
    }

    fn spawn(&self) {
        let url = match beside_page("worker-loader.js") {
            Ok(u) => u,
            Err(e) => {
                let h = self.0.borrow().on_event.clone();
                h(Event::Crashed(e));
                return;
            }
        };
        let worker = match Worker::new(&url) {
            Ok(w) => w,
            Err(_) => {
                let h = self.0.borrow().on_event.clone();
                h(Event::Crashed("the browser refused to start the worker".into()));
                return;
            }
        };
        send_module(worker.clone());
        self.attach(worker, None);
    }

    /// Listens to `worker` (its module sent). The `early` events it sent before (an adopted
    /// worker's) are handled first, in order, after the current task: the app's state is complete
    /// by then, and no newer event can come between them.
    fn attach(&self, worker: Worker, early: Option<js_sys::Array>) {
        let me = self.clone();
        let on_message = Closure::<dyn FnMut(JsValue)>::new(move |ev: JsValue| {
            let Ok(ev) = ev.dyn_into::<MessageEvent>() else { return };
            let data = ev.data();
            let reply = if let Some(text) = data.as_string() {
                Reply::from_json(&text)
            } else if let Some(bytes) = data.dyn_ref::<js_sys::Uint8Array>() {
                me.results_reply(&bytes.to_vec())
            } else {
                Err("a reply of an unknown kind".into())
            };
            me.handle(reply.unwrap_or_else(|e| Reply::BadRequest { message: format!("unreadable reply: {e}") }));
        });
        let me = self.clone();
        let on_error = Closure::<dyn FnMut(JsValue)>::new(move |ev: JsValue| {
            let msg = ev
                .dyn_ref::<ErrorEvent>()
                .map(|e| e.message())
                .filter(|m| !m.is_empty())
                .unwrap_or_else(|| "the worker stopped with an error".into());
            if let Some(e) = ev.dyn_ref::<web_sys::Event>() {
                e.prevent_default();
            }
            me.crash(msg);
        });
        match early {
            None => {
                worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
                worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
            }
            Some(events) => {
                let (w, me) = (worker.clone(), self.clone());
                let (message, error) = (on_message.as_ref().clone(), on_error.as_ref().clone());
                leptos::task::spawn_local(async move {
                    // Stopped or restarted meanwhile: this worker is gone.
                    if me.0.borrow().worker.as_ref() != Some(&w) {
                        return;
                    }
                    w.set_onmessage(Some(message.unchecked_ref()));
                    w.set_onerror(Some(error.unchecked_ref()));
                    for ev in events.iter() {
                        let f = if ev.is_instance_of::<MessageEvent>() { &message } else { &error };
                        let _ = f.unchecked_ref::<js_sys::Function>().call1(&JsValue::NULL, &ev);
                        if me.0.borrow().worker.as_ref() != Some(&w) {
                            return;
                        }
                    }
                });
            }
        }
        let mut inner = self.0.borrow_mut();
        inner.worker = Some(worker);
        inner.ready = false;
        inner.in_flight = None;
        inner.early = None;
        inner.sent = EarlyStages::default();
        inner._closures = vec![on_message, on_error];
    }

    /// Results bytes from the worker, with the scenario of that request put back; the early
    /// results of a run are kept until its `Rest` completes them.
    fn results_reply(&self, bytes: &[u8]) -> Result<Reply, String> {
        let (id, kind, mut wire) = WireResults::decode(bytes)?;
        let mut inner = self.0.borrow_mut();
        // Every message with stages 0–2, also one for a request overtaken since, as the worker counts.
        if kind != WireKind::Rest {
            inner.sent.put_back(&mut wire)?;
        }
        let pos = inner.scenarios.iter().position(|(i, _)| *i == id).ok_or_else(|| format!("results for an unknown request {id}"))?;
        let scenario = inner.scenarios[pos].1.clone();
        match kind {
            WireKind::Partial => {
                let early = wire.join(scenario);
                inner.early = Some((id, early.clone()));
                Ok(Reply::Partial { id, results: Box::new(early) })
            }
            WireKind::Complete => {
                inner.scenarios.drain(..=pos);
                inner.early = None;
                Ok(Reply::Done { id, results: Box::new(wire.join(scenario)) })
            }
            WireKind::Rest => {
                inner.scenarios.drain(..=pos);
                match inner.early.take() {
                    Some((i, early)) if i == id => Ok(Reply::Done { id, results: Box::new(wire.complete(early)) }),
                    _ => Err(format!("the results of request {id} came without their stages 0–2")),
                }
            }
        }
    }

    fn handle(&self, reply: Reply) {
        match &reply {
            Reply::Ready => {
                let mut inner = self.0.borrow_mut();
                inner.ready = true;
                inner.unconfirmed = None;
                drop(inner);
                self.flush();
                return;
            }
            Reply::Panic { message } => {
                self.crash(message.clone());
                return;
            }
            Reply::Done { .. } | Reply::Failed { .. } | Reply::BadRequest { .. } | Reply::StudyDone { .. } | Reply::UncertaintyRunsDone { .. } | Reply::Bench { .. } | Reply::Mitigation { .. } => {
                let mut inner = self.0.borrow_mut();
                inner.in_flight = None;
                inner.early = None;
            }
            Reply::Map { index, total, .. } if index + 1 >= *total => {
                let mut inner = self.0.borrow_mut();
                inner.in_flight = None;
                inner.early = None;
            }
            Reply::Progress { .. } | Reply::Partial { .. } | Reply::StudyPoint { .. } | Reply::UncertaintySample { .. } | Reply::Map { .. } => {}
        }
        let h = self.0.borrow().on_event.clone();
        h(Event::Reply(reply));
        self.flush();
    }

    /// Terminates and respawns the worker; a queued request survives and runs on the new one.
    /// After three crashes in a short time the worker is left stopped until the next request.
    fn crash(&self, message: String) {
        self.stop(message, true);
    }

    /// Terminates the worker and, unless it keeps failing, starts a new one.
    fn stop(&self, message: String, count: bool) {
        let give_up = {
            let mut inner = self.0.borrow_mut();
            if let Some(w) = inner.worker.take() {
                w.set_onmessage(None);
                w.set_onerror(None);
                w.terminate();
            }
            inner.in_flight = None;
            inner.early = None;
            inner.ready = false;
            // A request the failed worker never confirmed to have started for runs on the next one.
            if let Some(u) = inner.unconfirmed.take() {
                inner.queued.get_or_insert(u);
            }
            let now = dom::now_ms();
            inner.crashes.retain(|t| now - t < CRASH_WINDOW_MS);
            if count {
                inner.crashes.push(now);
            }
            inner.crashes.len() >= 3
        };
        let h = self.0.borrow().on_event.clone();
        if give_up {
            h(Event::Crashed(format!("{message}; it failed three times in a row, so it is stopped until you run again")));
        } else {
            h(Event::Crashed(message));
            self.spawn();
        }
    }

    /// Sends the queued request if the worker is free (also while it loads: its loader keeps it).
    fn flush(&self) {
        let mut inner = self.0.borrow_mut();
        if inner.in_flight.is_some() {
            return;
        }
        let Some((id, text)) = inner.queued.take() else { return };
        if let Some(w) = &inner.worker {
            if w.post_message(&JsValue::from_str(&text)).is_ok() {
                inner.in_flight = Some(id);
                if !inner.ready {
                    inner.unconfirmed = Some((id, text));
                }
            }
        }
    }

    /// Asks for a run; replaces any request still waiting (only the newest edit matters). A
    /// stopped worker is started again.
    pub fn request(&self, id: u64, request: &Request) {
        let stopped = self.0.borrow().worker.is_none();
        if stopped {
            self.0.borrow_mut().crashes.clear();
            self.spawn();
        }
        {
            let mut inner = self.0.borrow_mut();
            // The default scenario's run index.html asked for with the page: this first request,
            // when it is that run, is in flight already; any other waits for it.
            if let Some(p) = inner.prestarted.take() {
                let same = matches!(request, Request::Run { id: i, scenario } if *i == p && **scenario == Scenario::default());
                inner.scenarios.push((p, Scenario::default()));
                inner.in_flight = Some(p);
                if same {
                    if !inner.ready {
                        inner.unconfirmed = Some((id, request.to_json()));
                    }
                    return;
                }
            }
            if let Request::Run { scenario, .. } = request {
                inner.scenarios.push((id, (**scenario).clone()));
                let n = inner.scenarios.len();
                if n > 8 {
                    inner.scenarios.drain(..n - 8);
                }
            }
            inner.queued = Some((id, request.to_json()));
        }
        self.flush();
    }

    /// Test hook and "cancel": make the worker fail now.
    pub fn send_crash(&self) {
        let inner = self.0.borrow();
        if let Some(w) = &inner.worker {
            let _ = w.post_message(&JsValue::from_str(&Request::Crash.to_json()));
        }
    }

    /// Whether the worker has loaded and listens.
    pub fn is_ready(&self) -> bool {
        self.0.borrow().ready
    }

    /// Stops the worker and its run without starting another: the next [`request`](Self::request)
    /// starts one. Unlike [`cancel`](Self::cancel), stopping costs the page nothing now (a new
    /// worker's start took a core from the edit that stopped a map, issue 27); nothing is reported.
    pub fn shut_down(&self) {
        let mut inner = self.0.borrow_mut();
        inner.queued = None;
        inner.unconfirmed = None;
        inner.in_flight = None;
        inner.early = None;
        inner.ready = false;
        if let Some(w) = inner.worker.take() {
            w.set_onmessage(None);
            w.set_onerror(None);
            w.terminate();
        }
    }

    /// Stops the current run by restarting the worker (its stage cache is lost).
    pub fn cancel(&self) {
        let mut inner = self.0.borrow_mut();
        inner.queued = None;
        inner.unconfirmed = None;
        drop(inner);
        self.stop("cancelled".into(), false);
    }
}
