//! The worker side: one [`Chain`] kept for the worker's lifetime (so its stage cache survives
//! edits), fed by [`Request`]s, answering with progress, results or an error. The results of
//! stages 0–2 go out as soon as they exist (a `Partial` message), so that the app draws them while
//! stage 3 runs; the complete results then carry only what the partial one did not (`Rest`). A bug (a panic)
//! is reported to the app as [`Reply::Panic`] before the worker stops, so the app can restart it.

use crate::chain::Chain;
use crate::web::protocol::{EarlyStages, Reply, Request, WireKind, WireResults};
use std::cell::RefCell;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{DedicatedWorkerGlobalScope, MessageEvent};

fn scope() -> Option<DedicatedWorkerGlobalScope> {
    js_sys::global().dyn_into::<DedicatedWorkerGlobalScope>().ok()
}

thread_local! {
    /// The outputs of stages 0–2 the page holds (the last sent), left out of the next message when
    /// unchanged (`EarlyStages`).
    static SENT: RefCell<EarlyStages> = RefCell::new(EarlyStages::default());
}

/// Posts a small reply as JSON text.
fn post(reply: &Reply) {
    if let Some(s) = scope() {
        let _ = s.post_message(&JsValue::from_str(&reply.to_json()));
    }
}

/// Posts results as bincode bytes in a transferred buffer (no copy); falls back to a JSON reply.
/// Whether they were sent.
fn post_results(id: u64, kind: WireKind, results: crate::results::Results) -> bool {
    let Some(s) = scope() else { return false };
    let (wire, _scenario) = WireResults::split(results);
    let mut wire = if kind == WireKind::Rest { wire.without_early_stages() } else { wire };
    if kind != WireKind::Rest {
        SENT.with_borrow_mut(|sent| sent.leave_out_unchanged(&mut wire));
    }
    let sent = WireResults::encode(id, kind, &wire).map_err(|e| format!("cannot encode the results: {e}")).and_then(|bytes| {
        let array = js_sys::Uint8Array::from(bytes.as_slice());
        let transfer = js_sys::Array::of1(&array.buffer());
        s.post_message_with_transfer(&array, &transfer).map_err(|_| "cannot send the results".to_string())
    });
    match sent {
        Ok(()) => true,
        Err(message) => {
            // The page did not get these outputs: send every one in full next time.
            SENT.with_borrow_mut(|sent| *sent = EarlyStages::default());
            post(&Reply::BadRequest { message });
            false
        }
    }
}

/// `performance.now()` of the worker [ms], the chain's clock.
fn now_ms() -> f64 {
    scope().and_then(|s| s.performance()).map(|p| p.now()).unwrap_or(0.0)
}

/// The shortest interval between two progress messages of one stage [ms]. The chain reports every
/// few time steps and frequencies (some 80 reports a run); each message makes the page parse it and
/// update its progress bars, which on an edit of 50 ms took the main thread's time from drawing the
/// results (issue 27). A new stage is always reported, so the chips stay exact; a long run's bars
/// still move 20 times a second.
const PROGRESS_EVERY_MS: f64 = 50.0;
/// What a map the page stopped throws to leave its computation.
const MAP_STOPPED: &str = "crossvib: map stopped by the page";
/// How often a map checks whether the page has stopped it [ms].
const STOP_CHECK_MS: f64 = 25.0;

/// Whether `url` (a `blob:` URL of the page) can still be read, by a synchronous request (allowed
/// in workers); false once the page has revoked it.
fn reachable(url: &str) -> bool {
    thread_local! {
        static PROBE: js_sys::Function = js_sys::Function::new_with_args(
            "u",
            "try { var x = new XMLHttpRequest(); x.open('GET', u, false); x.send(); return x.status === 200; } catch (e) { return false; }",
        );
    }
    PROBE.with(|f| f.call1(&JsValue::NULL, &JsValue::from_str(url)).ok().and_then(|v| v.as_bool()).unwrap_or(false))
}

/// Posts the chain's progress, at most every [`PROGRESS_EVERY_MS`] within a stage.
fn progress_poster(id: u64) -> impl FnMut(crate::chain::Progress) {
    let mut last: Option<(&'static str, f64)> = None;
    move |p| {
        let now = now_ms();
        if last.is_some_and(|(stage, at)| stage == p.stage && now - at < PROGRESS_EVERY_MS) {
            return;
        }
        last = Some((p.stage, now));
        post(&Reply::Progress { id, stage: p.stage.to_string(), fraction: p.fraction, stage_fraction: p.stage_fraction });
    }
}

/// Entry point of the worker binary.
pub fn run() {
    std::panic::set_hook(Box::new(|info| {
        console_error_panic_hook::hook(info);
        post(&Reply::Panic { message: info.to_string() });
    }));
    let Some(scope) = scope() else {
        web_sys::console::error_1(&"crossvib worker: not running in a dedicated worker".into());
        return;
    };
    // A map left because the page stopped it (`reachable` below) is no error of the page's:
    // handled here, it does not reach the page (whose handlers are gone by then anyway).
    let _ = js_sys::Function::new_no_args(&format!(
        "self.addEventListener('error', function (e) {{ if (String(e.message).indexOf('{MAP_STOPPED}') >= 0) e.preventDefault(); }});"
    ))
    .call0(&JsValue::NULL);
    let chain = RefCell::new(Chain::with_clock(now_ms));
    let handler = Closure::<dyn FnMut(MessageEvent)>::new(move |ev: MessageEvent| {
        let Some(text) = ev.data().as_string() else {
            post(&Reply::BadRequest { message: "the request is not text".into() });
            return;
        };
        match Request::from_json(&text) {
            Ok(Request::Run { id, scenario }) => {
                let Ok(mut chain) = chain.try_borrow_mut() else {
                    post(&Reply::BadRequest { message: "the worker is busy".into() });
                    return;
                };
                let mut early_sent = false;
                let outcome = chain.run_with(
                    &scenario,
                    &mut progress_poster(id),
                    &mut |early| early_sent = post_results(id, WireKind::Partial, early.clone()),
                );
                match outcome {
                    Ok(results) => {
                        let _ = post_results(id, if early_sent { WireKind::Rest } else { WireKind::Complete }, results);
                    }
                    Err(error) => post(&Reply::Failed { id, error }),
                }
            }
            Ok(Request::Study { id, base, path, values }) => {
                let Ok(mut chain) = chain.try_borrow_mut() else {
                    post(&Reply::BadRequest { message: "the worker is busy".into() });
                    return;
                };
                let total = values.len();
                for (index, &v) in values.iter().enumerate() {
                    let point = crate::study::run_point(&mut chain, &base, &path, v);
                    post(&Reply::StudyPoint { id, index, total, point: Box::new(point) });
                }
                post(&Reply::StudyDone { id });
            }
            Ok(Request::UncertaintyRuns { id, base, runs }) => {
                let Ok(mut chain) = chain.try_borrow_mut() else {
                    post(&Reply::BadRequest { message: "the worker is busy".into() });
                    return;
                };
                for (index, drawn) in &runs {
                    let t0 = now_ms();
                    let mut sample = crate::study::uncertainty::run_drawn(&mut chain, &base, *index, drawn);
                    let cached = std::mem::take(&mut sample.cached);
                    post(&Reply::UncertaintySample { id, sample: Box::new(sample), cached, ms: now_ms() - t0 });
                }
                post(&Reply::UncertaintyRunsDone { id });
            }
            Ok(Request::Map { id, scenario, grids, metric, stop_url }) => {
                let Ok(mut chain) = chain.try_borrow_mut() else {
                    post(&Reply::BadRequest { message: "the worker is busy".into() });
                    return;
                };
                let total = grids.len();
                // Checked only where it can be read now (a browser without synchronous requests
                // to blob: URLs maps on as before).
                let stop_url = stop_url.filter(|u| reachable(u));
                let mut report = progress_poster(id);
                let mut checked = now_ms();
                let mut progress = move |p: crate::chain::Progress| {
                    report(p);
                    let now = now_ms();
                    if now - checked >= STOP_CHECK_MS {
                        checked = now;
                        if stop_url.as_deref().is_some_and(|u| !reachable(u)) {
                            // The page stopped this map and is terminating this worker: leave the
                            // computation now (the worker's state no longer matters).
                            wasm_bindgen::throw_str(MAP_STOPPED);
                        }
                    }
                };
                for (index, grid) in grids.iter().enumerate() {
                    match chain.map_only(&scenario, grid, metric.as_deref(), &mut progress) {
                        Ok((_, map)) => post(&Reply::Map { id, index, total, map: Box::new(map) }),
                        Err(error) => {
                            post(&Reply::Failed { id, error });
                            break;
                        }
                    }
                }
            }
            Ok(Request::Bench { id, runs, vehicles, plain_line, building }) => {
                let (mut total_ms, mut stages_ms) = (Vec::new(), std::collections::BTreeMap::<String, Vec<f64>>::new());
                let preset = plain_line.then(|| crate::scenario::presets::find("plain-line-iso3095")).flatten();
                let mut scenario = preset.map(|p| p.scenario()).unwrap_or_default();
                if vehicles > 0 {
                    scenario.vehicle.vehicles = vehicles;
                }
                if let Some(method) = building {
                    let apartment = crate::building::presets::BUILDING_PRESETS.iter().find(|p| p.key == "apartment_block_concrete").map(|p| (p.building)());
                    scenario.receiver.building = apartment.map(|b| crate::scenario::Building { method, ..b });
                }
                for _ in 0..runs.min(crate::web::protocol::MAX_BENCH_RUNS) {
                    let t0 = now_ms();
                    match Chain::with_clock(now_ms).run(&scenario, &mut |_| {}) {
                        Ok(r) => {
                            total_ms.push(now_ms() - t0);
                            for (k, ms) in r.timing_ms {
                                stages_ms.entry(k).or_default().push(ms);
                            }
                        }
                        Err(error) => {
                            post(&Reply::Failed { id, error });
                            return;
                        }
                    }
                }
                post(&Reply::Bench { id, total_ms, stages_ms });
            }
            Ok(Request::Mitigate { id, base, measures, mode, rank_by }) => {
                let Ok(mut chain) = chain.try_borrow_mut() else {
                    post(&Reply::BadRequest { message: "the worker is busy".into() });
                    return;
                };
                match crate::study::mitigate::run(&mut chain, &base, &measures, mode, &rank_by) {
                    Ok(output) => post(&Reply::Mitigation { id, output: Box::new(output) }),
                    Err(error) => post(&Reply::Failed { id, error }),
                }
            }
            Ok(Request::Crash) => {
                // Test hook: fail like a bug in a stage would. Throwing a JS exception out of the
                // handler raises the worker's `error` event in the app, which restarts the worker.
                wasm_bindgen::throw_str("crossvib worker: crash requested by the test hook");
            }
            Err(e) => post(&Reply::BadRequest { message: format!("cannot read the request: {e}") }),
        }
    });
    scope.set_onmessage(Some(handler.as_ref().unchecked_ref()));
    handler.forget();
    post(&Reply::Ready);
}
