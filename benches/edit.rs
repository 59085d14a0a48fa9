//! What an edit costs the worker, in load-independent terms (`cargo bench --bench edit`): for each
//! edit kind of `scripts/bench-web.mjs` (speed, crossing geometry, soil; the same values), the stages
//! the cached chain recomputes and those its cache serves, each stage's CPU time (all threads, from
//! /proc/self/task/*/schedstat: the machine's load hardly changes it), and the bytes the worker sends
//! the page for it (the `Partial` and the `Rest` results message, bincode, as `WireResults::encode`,
//! less the outputs of stages 0–2 the page already holds: `EarlyStages`) and the request's JSON.
//! The CPU clock advances in scheduler ticks (4 ms here), so a stage's figure is good to ±4 ms. The first run of the default scenario is timed the same way.

mod common;
use crossvib::chain::Chain;
use crossvib::results::Results;
use crossvib::scenario::Scenario;
use crossvib::web::protocol::{EarlyStages, Request, WireKind, WireResults};


/// The edits of `scripts/bench-web.mjs`: (kind, scenario path, values in SI).
const EDITS: [(&str, &str, [f64; 3]); 3] = [
    ("speed", "speed", [100.0 / 3.6, 120.0 / 3.6, 90.0 / 3.6]),
    ("geometry", "crossing.geometry.nose_tip_lowering", [0.004, 0.008, 0.006]),
    ("soil", "soil[0].shear_wave_speed", [170.0, 210.0, 180.0]),
];

/// Bytes of one results message `(id, kind, results)` as the worker sends it.
fn message_bytes(kind: WireKind, wire: &WireResults) -> usize {
    bincode::serialize(&(1u64, kind, wire)).map(|b| b.len()).unwrap_or(0)
}

/// Stage names (the chain's `timing_ms` keys that are stages, not sums) computed, and those cached.
fn stages(r: &Results) -> (Vec<String>, Vec<String>) {
    let sums = ["total", "ground"];
    let computed = r.timing_ms.keys().filter(|k| !sums.contains(&k.as_str()) && !r.cached.contains(k)).cloned().collect();
    (computed, r.cached.clone())
}

fn report(label: &str, chain: &mut Chain, sent: &mut EarlyStages, s: &Scenario) {
    let mut partial = None;
    let cpu0 = common::tasks_cpu_ms();
    let wall = std::time::Instant::now();
    let r = match chain.run_with(s, &mut |_| {}, &mut |p| partial = Some(p.clone())) {
        Ok(r) => r,
        Err(e) => {
            println!("{label}: failed: {e}");
            return;
        }
    };
    let (cpu, wall) = (common::tasks_cpu_ms() - cpu0, wall.elapsed().as_secs_f64() * 1e3);
    let (computed, cached) = stages(&r);
    let (early, early_full) = partial
        .map(|p| {
            let mut wire = WireResults::split(p).0;
            let full = message_bytes(WireKind::Partial, &wire);
            sent.leave_out_unchanged(&mut wire);
            (message_bytes(WireKind::Partial, &wire), full)
        })
        .unwrap_or((0, 0));
    let rest = message_bytes(WireKind::Rest, &WireResults::split(r.clone()).0.without_early_stages());
    let request = Request::Run { id: 1, scenario: Box::new(s.clone()) }.to_json().len();
    let ms: Vec<String> = computed.iter().map(|k| format!("{k} {:.1}", r.timing_ms[k])).collect();
    println!("{label}: CPU {cpu:.0} ms (wall {wall:.0} ms); recomputed {} stages [{}]; cached [{}]", computed.len(), ms.join(", "), cached.join(", "));
    println!("{label}: sent: request {request} B JSON, partial {early} B (in full {early_full} B), rest {rest} B (bincode)");
}

/// Bincode bytes of each output of the results (what each part of a message weighs).
fn parts(r: &Results) -> String {
    let b = |v: &dyn erased::Part| v.bytes();
    let list: [(&str, usize); 9] = [
        ("geometry", b(&r.geometry)),
        ("contact", b(&r.contact)),
        ("receptance", b(&r.receptance)),
        ("roughness", b(&r.roughness)),
        ("ground", b(&r.ground)),
        ("building", b(&r.building)),
        ("assessment", b(&r.assessment)),
        ("assessment_free_field", b(&r.assessment_free_field)),
        ("plain_line", b(&r.plain_line)),
    ];
    list.iter().map(|(k, n)| format!("{k} {n}")).collect::<Vec<_>>().join(", ")
}

mod erased {
    /// A part of the results whose bincode size can be taken.
    pub trait Part {
        fn bytes(&self) -> usize;
    }
    impl<T: serde::Serialize> Part for T {
        fn bytes(&self) -> usize {
            bincode::serialized_size(self).unwrap_or(0) as usize
        }
    }
}

fn main() {
    if let Ok(r) = Chain::default().run(&Scenario::default(), &mut |_| {}) {
        println!("bytes per output (bincode, default scenario): {}", parts(&r));
    }
    let base = Scenario::default();
    // Stage times in CPU ms of all threads (stage 3's frequencies run on rayon threads natively).
    let mut chain = Chain::with_clock(common::tasks_cpu_ms);
    // What the page holds of the last message (the worker leaves out what it would send again).
    let sent = &mut EarlyStages::default();
    report("first run (default scenario)", &mut chain, sent, &base);
    report("same scenario again", &mut chain, sent, &base);
    // One after the other on the same page, as bench-web.mjs commits them.
    let mut s = base.clone();
    for (kind, path, values) in EDITS {
        for v in values {
            s = match s.with_field(path, &v.to_string()) {
                Ok(s) => s,
                Err(e) => {
                    println!("{kind}: {path} = {v} refused: {e:?}");
                    break;
                }
            };
            report(&format!("edit {kind} {path} = {v:.4}"), &mut chain, sent, &s);
        }
    }
}
