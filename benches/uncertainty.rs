//! Benchmarks of uncertainty studies (`cargo bench --bench uncertainty`): the cost of one sample
//! that changes only the geometry (wheelset lateral offset, on a warm chain) against a full run
//! (fresh chain), with the target ratio ≤ 0.35 (issue 13), and the speed-up of a study on several
//! threads. Minimum wall times are the figures to compare on a shared machine.

use crossvib::chain::Chain;
use crossvib::scenario::Scenario;
use crossvib::study::sensitivity::Method;
use crossvib::study::uncertainty::{run_parallel, run_sample, Input, Study};
use std::hint::black_box;
use std::time::Instant;

mod common;
use common::{cpu_ms, min_ms, thread_cpu_ms};

fn main() {
    let base = Scenario::default();
    let study = |path: &str, n: usize| Study { inputs: vec![Input::parse(path).expect("input")], samples: n, seed: 1, method: Method::Lhs };
    let full = min_ms(5, || Chain::default().run(&base, &mut |_| {}));
    println!("{:<52} min {full:8.2} ms", "full run (fresh chain)");
    // Geometry only: the warm chain keeps stage 2's receptances and stage 3's transfer functions.
    let geo = study("wheel.lateral_offset=uniform:-0.005:0.005", 24);
    let design = geo.design().expect("design");
    let mut chain = Chain::default();
    let _ = run_sample(&mut chain, &base, &geo, &design, 0);
    let mut times: Vec<f64> = (1..design.runs())
        .map(|i| {
            let t = Instant::now();
            let s = black_box(run_sample(&mut chain, &base, &geo, &design, i));
            assert!(s.cached.iter().any(|c| c == "ground_transfer"), "{:?}", s.cached);
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let (median, min) = (times[times.len() / 2], times[0]);
    println!("{:<52} min {min:8.2} ms   median {median:8.2} ms   ({} samples)", "geometry-only sample (lateral offset, warm chain)", times.len());
    println!("{:<52} {:8.3} (min / min), {:.3} (median / full); target <= 0.35", "geometry-only / full", min / full, median / full);
    let speed = study("speed=uniform:20:24.4", 24);
    let sd = speed.design().expect("design");
    let mut chain = Chain::default();
    let _ = run_sample(&mut chain, &base, &speed, &sd, 0);
    let s_min = (1..sd.runs()).map(|i| {
        let t = Instant::now();
        black_box(run_sample(&mut chain, &base, &speed, &sd, i));
        t.elapsed().as_secs_f64() * 1e3
    }).fold(f64::INFINITY, f64::min);
    println!("{:<52} min {s_min:8.2} ms   ({:.3} of a full run)", "speed-only sample (±10 %, warm chain)", s_min / full);
    // Threads: a 16-run geometry study. Beside the wall clock (which a shared machine spoils), what
    // the load hardly changes: the CPU time of the whole study (the process's, in 10 ms ticks), of
    // each pool thread (read in `done`, on the thread that ran the sample, in ns), and of the
    // first, cold run before the others. The busiest thread's CPU time is a lower bound of the wall
    // time on an idle machine (waiting is not in it), so 1-thread CPU / busiest is an upper bound
    // of the speed-up there.
    let geo16 = study("wheel.lateral_offset=uniform:-0.005:0.005", 16);
    let d16 = geo16.design().expect("design");
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let mut one_cpu = f64::NAN;
    let mut one = f64::NAN;
    for t in [1, 2, 4].into_iter().filter(|&t| t <= cores.max(2)) {
        let mut best: Option<Threads> = None;
        for _ in 0..3 {
            let r = study_on_threads(&base, &geo16, &d16, t);
            if best.as_ref().is_none_or(|b| r.wall_ms < b.wall_ms) {
                best = Some(r);
            }
        }
        let Some(r) = best else { return };
        if t == 1 {
            (one, one_cpu) = (r.wall_ms, r.cpu_ms);
        }
        let busiest = r.per_thread_ms.iter().copied().fold(0.0, f64::max);
        let mean = r.per_thread_ms.iter().sum::<f64>() / r.per_thread_ms.len().max(1) as f64;
        let per: Vec<String> = r.per_thread_ms.iter().map(|c| format!("{c:.0}")).collect();
        println!(
            "{:<52} min {:8.1} ms   speed-up {:.2} ({cores} cores available)",
            format!("16-sample geometry study, {t} thread(s)"),
            r.wall_ms,
            one / r.wall_ms
        );
        println!(
            "    CPU {:.0} ms (1 thread {one_cpu:.0}); per pool thread [{}] ms, busiest / mean {:.2}; first (cold) run {:.0} ms wall, {:.0} ms CPU; \
             speed-up bound (1-thread CPU / busiest thread) {:.2}",
            r.cpu_ms,
            per.join(", "),
            busiest / mean.max(1e-9),
            r.first_wall_ms,
            r.first_cpu_ms,
            one_cpu / busiest.max(1e-9)
        );
    }
}

/// One study on `t` threads: wall and CPU [ms], each pool thread's CPU [ms], and the wall and
/// process CPU when the first sample was done.
struct Threads {
    wall_ms: f64,
    cpu_ms: f64,
    per_thread_ms: Vec<f64>,
    first_wall_ms: f64,
    first_cpu_ms: f64,
}

fn study_on_threads(base: &Scenario, study: &Study, design: &crossvib::study::sensitivity::Design, t: usize) -> Threads {
    use std::collections::BTreeMap;
    use std::sync::Mutex;
    let per = Mutex::new(BTreeMap::<String, f64>::new());
    let first = Mutex::new((f64::NAN, f64::NAN));
    let (t0, c0) = (Instant::now(), cpu_ms());
    let done = |n: usize| {
        let name = format!("{:?}", std::thread::current().id());
        per.lock().unwrap_or_else(|e| e.into_inner()).insert(name, thread_cpu_ms());
        if n == 1 {
            *first.lock().unwrap_or_else(|e| e.into_inner()) = (t0.elapsed().as_secs_f64() * 1e3, cpu_ms() - c0);
        }
    };
    black_box(run_parallel(base, study, design, 0..16, t, &done).expect("study"));
    let (wall_ms, cpu) = (t0.elapsed().as_secs_f64() * 1e3, cpu_ms() - c0);
    let per_thread_ms = per.into_inner().unwrap_or_default().into_values().collect();
    let (first_wall_ms, first_cpu_ms) = first.into_inner().unwrap_or((f64::NAN, f64::NAN));
    Threads { wall_ms, cpu_ms: cpu, per_thread_ms, first_wall_ms, first_cpu_ms }
}
