//! The receiver map against single runs (issue 12 item 4). Each round times, one after the other
//! on the same machine state, a whole-chain single run with an empty cache, the 21 × 15 map alone
//! (`Chain::map_only`, what the app's map worker computes: stages 0–2 and the map, no single run's
//! stage 3) and the same map with its own single run (`Chain::run_map_metric`, what `crossvib map`
//! computes); the ratios are of the minima over the rounds, so a busy moment of a shared machine
//! does not land on one side only. Then the default 21 × 31 map, the 21 × 15 map on one thread (its
//! CPU time), and the 21 × 15 map with one assessment metric (FTA L_V: a time history synthesized
//! and assessed at every point); and the 21 × 15 map alone with the plain line's roughness against
//! it without (interleaved), and a wheel flat's map against the crossing's (interleaved) and the
//! flat's single run. Reports wall time, the ratio to the single run and the process CPU
//! time. Then, for the map alone, the CPU time of its phases (all threads, from
//! /proc/self/task/*/schedstat, marked by the map's progress reports): stages 0–2 with the span's
//! transfer functions beside them, the fields with the train's transfer and the quasi-static
//! kernels, and the per-point sums; the load hardly changes these, unlike the wall clock.
//! Then the map alone with a metric "as if this building stood here" (issue 22: at most +20 %), the
//! apartment preset by a table method and by the physical one, against the same map without.
//! `cargo bench --bench map`; `MAP_PROFILE=1` runs only the map alone, six times (for `perf record`);
//! `MAP_BUILDING=1` only the maps with a building.

use crossvib::chain::{native_clock_ms, Chain};
use crossvib::ground::map::{both_sides, linear, logarithmic, MapGrid};
use crossvib::scenario::Scenario;

mod common;
use common::{cpu_ms, tasks_cpu_ms};

fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

/// Wall and CPU time [ms] of `f`, or its error.
fn timed<T, E: std::fmt::Display>(f: impl FnOnce() -> Result<T, E>) -> Option<(f64, f64)> {
    let (t0, c0) = (native_clock_ms(), cpu_ms());
    let r = f();
    let out = (native_clock_ms() - t0, cpu_ms() - c0);
    match r {
        Ok(_) => Some(out),
        Err(e) => {
            eprintln!("{e}");
            None
        }
    }
}

fn main() {
    let s = Scenario::default();
    // `cargo bench` passes --bench; `cargo test --all-targets` runs one round, quickly, as a smoke test.
    let full = std::env::args().any(|a| a == "--bench");
    let rounds = if full { 5 } else { 1 };
    let small = MapGrid::with_receiver(linear(-40.0, 40.0, 21), both_sides(&logarithmic(4.0, 100.0, 7)), &s);
    if std::env::var_os("MAP_PROFILE").is_some() {
        for _ in 0..6 {
            let _ = Chain::default().map_only(&s, &small, None, &mut |_| {});
        }
        return;
    }
    let threads = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    if std::env::var_os("MAP_BUILDING").is_some() {
        building(&s, &small, rounds, threads);
        return;
    }
    let name = "21 x 15 (7 distances per side + receiver)";
    let points = small.x_m.len() * small.y_m.len();
    let (mut single, mut alone, mut with_run) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..rounds {
        let Some(a) = timed(|| Chain::default().run(&s, &mut |_| {})) else { return };
        let Some(b) = timed(|| Chain::default().map_only(&s, &small, None, &mut |_| {})) else { return };
        let Some(c) = timed(|| Chain::default().run_map_metric(&s, &small, None, &mut |_| {})) else { return };
        single.push(a);
        alone.push(b);
        with_run.push(c);
    }
    let wall = |v: &[(f64, f64)]| min(&v.iter().map(|p| p.0).collect::<Vec<_>>());
    let cpu = |v: &[(f64, f64)]| min(&v.iter().map(|p| p.1).collect::<Vec<_>>());
    let one = wall(&single);
    println!("single run, whole chain, empty cache, {threads} thread(s): {one:.0} ms (min of {rounds} rounds; CPU {:.0} ms)", cpu(&single));
    println!(
        "map alone (stages 0–2 and the map) {name} = {points} points, {threads} thread(s): {:.0} ms = {:.2} single runs (CPU {:.0} ms)",
        wall(&alone),
        wall(&alone) / one,
        cpu(&alone)
    );
    println!(
        "map with its own single run {name} = {points} points, {threads} thread(s): {:.0} ms = {:.2} single runs (CPU {:.0} ms)",
        wall(&with_run),
        wall(&with_run) / one,
        cpu(&with_run)
    );
    // The plain line (ISO 3095 preset) against the same map without it, interleaved (issue 25).
    let plain = crossvib::scenario::presets::find("plain-line-iso3095").map(|p| p.scenario()).unwrap_or_default();
    let plain_grid = MapGrid::with_receiver(small.x_m.clone(), small.y_m.clone(), &plain);
    let (mut bare, mut with_plain) = (Vec::new(), Vec::new());
    for _ in 0..rounds {
        let Some(a) = timed(|| Chain::default().map_only(&s, &small, None, &mut |_| {})) else { return };
        let Some(b) = timed(|| Chain::default().map_only(&plain, &plain_grid, None, &mut |_| {})) else { return };
        bare.push(a);
        with_plain.push(b);
    }
    println!(
        "map alone {name} with the plain line (ISO 3095 preset), {threads} thread(s): {:.0} ms against {:.0} ms without = +{:.0} % (CPU {:.0} against {:.0} ms)",
        wall(&with_plain),
        wall(&bare),
        100.0 * (wall(&with_plain) / wall(&bare) - 1.0),
        cpu(&with_plain),
        cpu(&bare)
    );
    building(&s, &small, rounds, threads);
    // A wheel flat (its preset) against the crossing's map, interleaved, and in the flat's single
    // runs: every point sums its impacts (issue 25).
    let flat = crossvib::scenario::presets::find("wheel-flat-50mm-80kmh").map(|p| p.scenario()).unwrap_or_default();
    let flat_grid = MapGrid::with_receiver(small.x_m.clone(), small.y_m.clone(), &flat);
    let (mut bare, mut with_flat, mut flat_single) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..rounds {
        let Some(a) = timed(|| Chain::default().map_only(&s, &small, None, &mut |_| {})) else { return };
        let Some(b) = timed(|| Chain::default().map_only(&flat, &flat_grid, None, &mut |_| {})) else { return };
        let Some(c) = timed(|| Chain::default().run(&flat, &mut |_| {})) else { return };
        bare.push(a);
        with_flat.push(b);
        flat_single.push(c);
    }
    println!(
        "map alone {name} with a wheel flat (its preset), {threads} thread(s): {:.0} ms = {:.2} of the flat's single runs ({:.0} ms) and {:.2} times the crossing's map ({:.0} ms) (CPU {:.0} against {:.0} ms)",
        wall(&with_flat),
        wall(&with_flat) / wall(&flat_single),
        wall(&flat_single),
        wall(&with_flat) / wall(&bare),
        wall(&bare),
        cpu(&with_flat),
        cpu(&bare)
    );
    phases(&s, &small, rounds);
    if !full {
        return;
    }
    let default = MapGrid::default_for(&s);
    let cases: [(&str, &MapGrid, Option<&str>, usize); 3] = [
        ("default 21 x 31", &default, None, threads),
        (name, &small, None, 1),
        (name, &small, Some("fta_lv_max_vdb"), threads),
    ];
    for (name, grid, metric, t) in cases {
        let Ok(pool) = rayon::ThreadPoolBuilder::new().num_threads(t).build() else { return };
        let mut times = Vec::new();
        for _ in 0..3 {
            let Some(r) = timed(|| pool.install(|| Chain::default().run_map_metric(&s, grid, metric, &mut |_| {}))) else { return };
            times.push(r);
        }
        let points = grid.x_m.len() * grid.y_m.len();
        let name = metric.map_or(name.to_string(), |k| format!("{name} with {k}"));
        println!(
            "map with its own single run {name} = {points} points, {t} thread(s): {:.0} ms = {:.2} single runs (CPU {:.0} ms)",
            wall(&times),
            wall(&times) / one,
            cpu(&times)
        );
    }
}

/// The CPU time [ms] of the map alone's phases, the minimum of each over `rounds` maps: the map's
/// progress marks them (its fraction 0 when stages 0–2 and the span are done, 0.9 when the fields
/// and kernels are, 1 at the end).
fn phases(s: &Scenario, grid: &MapGrid, rounds: usize) {
    let names = ["stages 0–2 with the span beside", "fields, train, quasi-static kernels", "per-point sums"];
    let mut best = [f64::INFINITY; 3];
    for _ in 0..rounds.max(1) {
        let c0 = tasks_cpu_ms();
        let mut marks = [f64::NAN; 2];
        let r = Chain::default().map_only(s, grid, None, &mut |p| {
            if p.stage == "map" && marks[0].is_nan() {
                marks[0] = tasks_cpu_ms();
            }
            if p.stage == "map" && p.stage_fraction >= 0.9 && marks[1].is_nan() {
                marks[1] = tasks_cpu_ms();
            }
        });
        let end = tasks_cpu_ms();
        if let Err(e) = r {
            eprintln!("{e}");
            return;
        }
        for (b, v) in best.iter_mut().zip([marks[0] - c0, marks[1] - marks[0], end - marks[1]]) {
            *b = b.min(v);
        }
    }
    let total: f64 = best.iter().sum();
    let parts: Vec<String> = names.iter().zip(best).map(|(n, v)| format!("{n} {v:.0} ms ({:.0} %)", 100.0 * v / total)).collect();
    println!("map alone, CPU by phase (all threads, min of {rounds}): {}; sum {total:.0} ms", parts.join(", "));
}

/// The 21 × 15 map alone with a metric (KB_Fmax and FTA L_V) through the apartment block preset by
/// E DIN 45672-3 and by the physical method, against the same map without a building,
/// interleaved (wall and process CPU time, minima over the rounds).
fn building(s: &Scenario, grid: &MapGrid, rounds: usize, threads: usize) {
    use crossvib::scenario::BuildingMethod;
    let housed = |m: BuildingMethod| {
        let mut h = s.clone();
        let mut b = crossvib::building::presets::BUILDING_PRESETS.iter().find(|p| p.key == "apartment_block_concrete").map_or_else(Default::default, |p| (p.building)());
        b.method = m;
        h.receiver.building = Some(b);
        h
    };
    let cases = [("E DIN 45672-3", housed(BuildingMethod::Din45672_3)), ("physical", housed(BuildingMethod::Physical))];
    for key in ["din4150_kb_fmax", "fta_lv_max_vdb"] {
        let mut t: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 3];
        for _ in 0..rounds {
            let Some(a) = timed(|| Chain::default().map_only(s, grid, Some(key), &mut |_| {})) else { return };
            t[0].push(a);
            for (i, (_, h)) in cases.iter().enumerate() {
                let Some(b) = timed(|| Chain::default().map_only(h, grid, Some(key), &mut |_| {})) else { return };
                t[i + 1].push(b);
            }
        }
        let wall = |v: &[(f64, f64)]| min(&v.iter().map(|p| p.0).collect::<Vec<_>>());
        let cpu = |v: &[(f64, f64)]| min(&v.iter().map(|p| p.1).collect::<Vec<_>>());
        for (i, (name, _)) in cases.iter().enumerate() {
            println!(
                "map alone 21 x 15 with {key} and a building (apartment block, {name}), {threads} thread(s): {:.0} ms against {:.0} ms without = {:+.0} % (CPU {:.0} against {:.0} ms = {:+.0} %)",
                wall(&t[i + 1]),
                wall(&t[0]),
                100.0 * (wall(&t[i + 1]) / wall(&t[0]) - 1.0),
                cpu(&t[i + 1]),
                cpu(&t[0]),
                100.0 * (cpu(&t[i + 1]) / cpu(&t[0]) - 1.0)
            );
        }
    }
}
