//! Benchmarks of geometry, stages 1–2, the whole chain and the assessment (`cargo bench --bench chain`; stage 3 is
//! in `benches/ground.rs`). Each case is warmed up, then repeated, and the median and minimum wall
//! times are printed. The minimum is the figure to compare with targets on a shared machine; the
//! median shows the noise.
//!
//! Geometry is the contact search over the default crossing. Stage 1 runs over its result (the
//! parametric UK-like crossing) and, for comparison, over the synthetic UK-like dip of
//! `dynamics::synthetic`.

mod common;
use crossvib::chain::Chain;
use crossvib::dynamics::{self, plain_hertz_constant, synthetic};
use crossvib::geometry;
use crossvib::roughness::{self, ForceRecord};
use crossvib::scenario::Scenario;
use std::hint::black_box;
use std::time::Instant;

/// Runs `f` `warmup` times, then `reps` times; prints and returns (median, min) [ms].
fn bench<T>(name: &str, warmup: usize, reps: usize, mut f: impl FnMut() -> T) -> (f64, f64) {
    for _ in 0..warmup {
        black_box(f());
    }
    let mut times: Vec<f64> = (0..reps.max(1))
        .map(|_| {
            let t = Instant::now();
            black_box(f());
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let (median, min) = (times[times.len() / 2], times[0]);
    println!("{name:<44} median {median:8.3} ms   min {min:8.3} ms   ({} runs)", times.len());
    (median, min)
}

fn main() {
    let s = Scenario::default();
    let g = match geometry::contact_search(&s) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("geometry failed: {e}");
            return;
        }
    };
    bench("geometry: contact search (default crossing)", 2, 11, || geometry::contact_search(&s));
    let (c_h, _) = plain_hertz_constant(&s, Some(&g));
    let contact = match dynamics::run(&s, &g) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("stage 1 failed: {e}");
            return;
        }
    };
    println!("stage 1: {} steps of {:.2} µs", contact.t_s.len(), contact.time_step_s * 1e6);
    bench("stage 1 dynamics (default scenario)", 3, 21, || dynamics::run(&s, &g));
    let fast = Scenario { speed: 160.0 / 3.6, ..Scenario::default() };
    bench("stage 1 dynamics (160 km/h)", 3, 21, || dynamics::run(&fast, &g));
    let dip = synthetic::uk_like_dip();
    bench("stage 1 dynamics (synthetic UK-like dip)", 3, 21, || dynamics::run(&s, &dip));
    let rec = match roughness::receptances(&s, c_h) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("receptances failed: {e}");
            return;
        }
    };
    let (_, r_min) = bench("stage 2a receptances (1260 frequencies)", 3, 21, || roughness::receptances(&s, c_h));
    let force = match ForceRecord::from_contact(&contact) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("force record failed: {e}");
            return;
        }
    };
    let (_, u_min) = bench("stage 2b equivalent roughness", 3, 21, || roughness::equivalent_roughness(&s, &force, &rec));
    println!("{:<44} min {:8.3} ms", "stage 2 total (2a + 2b)", r_min + u_min);
    // With the stages of the same runs (the chain's `timing_ms`, minima): the figures
    // `scripts/bench-web.mjs` prints for the worker, for a side-by-side comparison.
    let mut stages: std::collections::BTreeMap<String, f64> = Default::default();
    let (_, chain_min) = bench("chain, all stages, no cache", 1, 7, || {
        let r = Chain::default().run(&s, &mut |_| {});
        for (k, &ms) in r.iter().flat_map(|r| &r.timing_ms) {
            let e = stages.entry(k.clone()).or_insert(f64::INFINITY);
            *e = e.min(ms);
        }
        r
    });
    println!("  stages (min ms): {}", stages.iter().map(|(k, v)| format!("{k} {v:.1}")).collect::<Vec<_>>().join(", "));
    // The assessment on a record like a passage's: the chain's own time history when stage 3
    // synthesizes one, else a synthetic 20 s record at 1 kHz (issue 11 target: time history +
    // metrics ≤ 20 % of a full run).
    let history = Chain::default().run(&s, &mut |_| {}).ok().and_then(|r| r.ground.and_then(|g| g.time_history));
    let (history, what) = match history {
        Some(h) => (h, "chain's time history"),
        None => (synthetic_passage(20.0), "synthetic 20 s at 1 kHz"),
    };
    let (_, a_min) = bench(&format!("assessment ({what}, {} samples)", history.t_s.len()), 2, 11, || {
        crossvib::assessment::assess(&history, &s.assessment)
    });
    println!("{:<44} {:6.1} % of the full run", "assessment / chain (min)", 100.0 * a_min / chain_min);
    // The building (issue 22: ≤ 10 % of a run): the transfer on the chain's ground output plus the
    // second (indoor) assessment it brings, for each building preset, with the weighting tables
    // the free field's assessment made (as the chain shares them).
    if let Ok(r) = Chain::default().run(&s, &mut |_| {}) {
        let responses = crossvib::assessment::weighting::Responses::default();
        let _ = crossvib::assessment::assess_with(&history, &s.assessment, &responses);
        for p in &crossvib::building::presets::BUILDING_PRESETS {
            let mut housed = s.clone();
            housed.receiver.building = Some((p.building)());
            let Some(ground) = r.ground.as_ref() else { break };
            let (_, b_min) = bench(&format!("building {} + indoor assessment", p.key), 2, 11, || {
                let run = crossvib::building::transfer(&housed, ground);
                run.and_then(|b| b.output.floor_time_history).map(|h| crossvib::assessment::assess_with(&h, &s.assessment, &responses))
            });
            println!("{:<44} {:6.1} % of the full run", format!("  {}", p.key), 100.0 * b_min / chain_min);
        }
    }
    // The whole run with a building against the same run without, CPU time interleaved (empty
    // cache): the apartment block by each method (the physical one with its footprint average).
    {
        use crossvib::scenario::BuildingMethod;
        let reps = 7;
        let apartment = crossvib::building::presets::BUILDING_PRESETS.iter().find(|p| p.key == "apartment_block_concrete").map(|p| (p.building)()).unwrap_or_default();
        let housed: Vec<(BuildingMethod, Scenario)> = [BuildingMethod::Din45672_3, BuildingMethod::Fta, BuildingMethod::Physical]
            .into_iter()
            .map(|m| {
                let mut h = s.clone();
                h.receiver.building = Some(crossvib::scenario::Building { method: m, ..apartment.clone() });
                (m, h)
            })
            .collect();
        let mut cpu = vec![0.0; housed.len() + 1];
        let mut wall = vec![f64::INFINITY; housed.len() + 1];
        for _ in 0..reps {
            for (i, sc) in std::iter::once(&s).chain(housed.iter().map(|h| &h.1)).enumerate() {
                let (c0, w0) = (common::tasks_cpu_ms(), std::time::Instant::now());
                let _ = black_box(Chain::default().run(sc, &mut |_| {}));
                wall[i] = wall[i].min(w0.elapsed().as_secs_f64() * 1e3);
                cpu[i] += (common::tasks_cpu_ms() - c0) / reps as f64;
            }
        }
        for (i, (m, _)) in housed.iter().enumerate() {
            let key = crossvib::building::method_key(*m);
            println!("{:<44} {:+6.1} % ({:.1} → {:.1} ms, min of {reps} interleaved)", format!("  building adds, {key} (wall time)"), 100.0 * (wall[i + 1] / wall[0] - 1.0), wall[0], wall[i + 1]);
            println!("{:<44} {:+6.1} % ({:.1} → {:.1} ms CPU, mean of {reps} interleaved)", format!("  building adds, {key} (CPU time)"), 100.0 * (cpu[i + 1] / cpu[0] - 1.0), cpu[0], cpu[i + 1]);
        }
    }
    // The physical method's footprint average (issue 22): the transfer functions solved with the
    // footprint band's mean kernel (from the same look-ups of G) against without, per building
    // preset's footprint, then A from them.
    {
        use crossvib::ground::GroundTransfer;
        let (_, plain_min) = bench("transfer functions", 1, 5, || GroundTransfer::compute(&s));
        for p in &crossvib::building::presets::BUILDING_PRESETS {
            let mut b = (p.building)();
            b.method = crossvib::scenario::BuildingMethod::Physical;
            let fp = b.footprint.clone();
            let mut housed = s.clone();
            housed.receiver.building = Some(b);
            let (_, band_min) = bench(&format!("transfer functions with the {} m band", fp.width_m), 1, 5, || GroundTransfer::compute(&housed));
            println!("{:<44} {:+6.1} % of the transfer functions, {:.1} % of the full run", format!("  {}", p.key), 100.0 * (band_min / plain_min - 1.0), 100.0 * (band_min - plain_min) / chain_min);
            if let Ok(t) = GroundTransfer::compute(&housed) {
                let (_, f_min) = bench(&format!("footprint average {} m × {} m", fp.length_m, fp.width_m), 1, 5, || crossvib::ground::footprint::average(&t, &housed, &fp));
                println!("{:<44} {:6.1} % of the full run", format!("  {}", p.key), 100.0 * f_min / chain_min);
            }
        }
    }
    // Plain-line roughness (issue 25: at most +20 % on a run): the same run with the ISO 3095 limit.
    for vehicles in [1u32, 20] {
        let mut base = Scenario::default();
        base.vehicle.vehicles = vehicles;
        let mut rough = base.clone();
        rough.excitation.roughness = Some(crossvib::scenario::Roughness::Iso3095Limit { level_offset_db: 0.0, wheel_offset_db: None, long_wavelength: Default::default() });
        let reps = if vehicles == 1 { 7 } else { 3 };
        let (_, b_min) = bench(&format!("chain, {vehicles} vehicle(s), crossing only"), 1, reps, || Chain::default().run(&base, &mut |_| {}));
        let (_, p_min) = bench(&format!("chain, {vehicles} vehicle(s), with plain line"), 1, reps, || Chain::default().run(&rough, &mut |_| {}));
        println!("{:<44} {:+6.1} % of the run", "  plain line adds", 100.0 * (p_min / b_min - 1.0));
        // CPU time, the two runs interleaved (a shared machine's load hits both alike).
        let (mut cb, mut cp) = (0.0, 0.0);
        for _ in 0..reps {
            for (s, acc) in [(&base, &mut cb), (&rough, &mut cp)] {
                let c0 = common::tasks_cpu_ms();
                let _ = black_box(Chain::default().run(s, &mut |_| {}));
                *acc += (common::tasks_cpu_ms() - c0) / reps as f64;
            }
        }
        println!("{:<44} {:+6.1} % ({cb:.1} → {cp:.1} ms CPU, mean of {reps} interleaved)", "  plain line adds (CPU time)", 100.0 * (cp / cb - 1.0));
    }
    // Long trains (issue 14): the dynamic loads' vehicle–track system is banded (ground::banded).
    for (vehicles, reps) in [(1u32, 3), (4, 3), (20, 3)] {
        let mut long = Scenario::default();
        long.vehicle.vehicles = vehicles;
        let (_, min) = bench(&format!("chain, {vehicles} vehicle(s), no cache"), 0, reps, || Chain::default().run(&long, &mut |_| {}));
        println!("{:<44} ×{:.2} of one vehicle", format!("  {vehicles} vehicle(s)"), min / chain_min);
    }
}

/// A tapered multi-tone velocity record of `t` seconds at 1 kHz.
fn synthetic_passage(t: f64) -> crossvib::ground::TimeHistory {
    use std::f64::consts::PI;
    let n = (t * 1e3) as usize;
    let t_s: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
    let v: Vec<f64> = t_s.iter().map(|&x| 1e-4 * (PI * x / t).sin().powi(2) * ((2.0 * PI * 12.5 * x).sin() + (2.0 * PI * 40.0 * x).sin())).collect();
    crossvib::ground::TimeHistory { t_s, velocity_m_per_s: v.clone(), quasi_static_m_per_s: vec![0.0; n], dynamic_m_per_s: v, ..Default::default() }
}
