//! Stage 3 timings on the default scenario: a full run (empty cache), a run where only the
//! forces changed (transfer functions cached), speed edits (what the app's benchmark edits), and
//! the receiver time history's share (`ground_history`).
//! Stage 2 is replaced by a synthetic dip roughness.
//! Wall time, and the process CPU time from /proc (Linux) since the machine may be shared.
//! `cargo bench --bench ground`

use crossvib::chain::native_clock_ms;
use crossvib::ground::probes::dip_roughness;
use crossvib::ground::{ground_response, DynamicInput, GroundCache};
use crossvib::scenario::Scenario;

mod common;
use common::cpu_ms;

fn main() {
    let s = Scenario::default();
    let r1 = dip_roughness(1e-3, 0.3, s.speed, 0.25, 315.0);
    let r2 = dip_roughness(2e-3, 0.2, s.speed, 0.25, 315.0);
    let reps = 5;
    let (mut full, mut cached, mut cpu_full, mut cpu_cached) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..reps {
        let mut cache = GroundCache::default();
        let (t0, c0) = (native_clock_ms(), cpu_ms());
        let run = ground_response(&s, Some(DynamicInput { roughness: &r1, contact_stiffness: 1.11e9, crossing_time_s: 0.0 }), &mut cache, native_clock_ms);
        full.push(native_clock_ms() - t0);
        cpu_full.push(cpu_ms() - c0);
        match run {
            Ok(run) => println!("sub-stages (full): {:?}", run.timing_ms),
            Err(e) => {
                eprintln!("{e}");
                return;
            }
        }
        let n = 10;
        let (t0, c0) = (native_clock_ms(), cpu_ms());
        for _ in 0..n {
            let _ = ground_response(&s, Some(DynamicInput { roughness: &r2, contact_stiffness: 1.11e9, crossing_time_s: 0.0 }), &mut cache, native_clock_ms);
        }
        cached.push((native_clock_ms() - t0) / n as f64);
        cpu_cached.push((cpu_ms() - c0) / n as f64);
    }
    // A speed edit (the common edit in the app): the transfer functions, the train layout and the
    // vehicle receptances come from the cache; the moving-load receptances and the quasi-static
    // response are recomputed for each new speed.
    let (mut speed_edit, mut cpu_speed) = (Vec::new(), Vec::new());
    let mut cache = GroundCache::default();
    let _ = ground_response(&s, Some(DynamicInput { roughness: &r1, contact_stiffness: 1.11e9, crossing_time_s: 0.0 }), &mut cache, native_clock_ms);
    for rep in 0..reps {
        for kmh in [100.0, 120.0, 90.0] {
            let sc = Scenario { speed: kmh / 3.6 + 1e-3 * rep as f64, ..s.clone() };
            let r = dip_roughness(1e-3, 0.3, sc.speed, 0.25, 315.0);
            let (t0, c0) = (native_clock_ms(), cpu_ms());
            let run = ground_response(&sc, Some(DynamicInput { roughness: &r, contact_stiffness: 1.11e9, crossing_time_s: 0.0 }), &mut cache, native_clock_ms);
            speed_edit.push(native_clock_ms() - t0);
            cpu_speed.push(cpu_ms() - c0);
            if let (Ok(run), 0) = (run, rep) {
                println!("sub-stages (speed edit to {kmh} km/h): {:?}", run.timing_ms);
            }
        }
    }
    // The receiver time history alone (sub-stage `ground_history` of a forces-only run).
    let mut history = Vec::new();
    let mut cache = GroundCache::default();
    let _ = ground_response(&s, Some(DynamicInput { roughness: &r1, contact_stiffness: 1.11e9, crossing_time_s: 0.0 }), &mut cache, native_clock_ms);
    for _ in 0..5 * reps {
        if let Ok(run) = ground_response(&s, Some(DynamicInput { roughness: &r2, contact_stiffness: 1.11e9, crossing_time_s: 0.0 }), &mut cache, native_clock_ms) {
            history.extend(run.timing_ms.iter().filter(|(n, _)| n == "ground_history").map(|(_, ms)| *ms));
        }
    }
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    println!("ground full run:    median {:.1} ms wall, {:.0} ms CPU over {reps}", med(&mut full), med(&mut cpu_full));
    println!("ground forces only: median {:.1} ms wall, {:.1} ms CPU (transfer cached)", med(&mut cached), med(&mut cpu_cached));
    println!("ground time history: median {:.2} ms wall (part of every run above)", med(&mut history));
    println!("ground speed edit:  median {:.1} ms wall, {:.0} ms CPU (transfer, train layout and vehicle cached)", med(&mut speed_edit), med(&mut cpu_speed));
}
