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
use common::min_ms;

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
    // Threads: a 16-run geometry study, fresh chains per thread.
    let geo16 = study("wheel.lateral_offset=uniform:-0.005:0.005", 16);
    let d16 = geo16.design().expect("design");
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let one = min_ms(2, || run_parallel(&base, &geo16, &d16, 0..16, 1, &|_| {}));
    println!("{:<52} min {one:8.1} ms", "16-sample geometry study, 1 thread");
    for t in [2, 4].into_iter().filter(|&t| t <= cores.max(2)) {
        let m = min_ms(2, || run_parallel(&base, &geo16, &d16, 0..16, t, &|_| {}));
        println!("{:<52} min {m:8.1} ms   speed-up {:.2} ({cores} cores available)", format!("16-sample geometry study, {t} threads"), one / m);
    }
}
