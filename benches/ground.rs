//! Stage 3 timings on the default scenario: a full run (empty cache) and a run where only the
//! forces changed (transfer functions cached). Stage 2 is replaced by a synthetic dip roughness.
//! `cargo bench --bench ground`

use crossvib::chain::native_clock_ms;
use crossvib::ground::probes::dip_roughness;
use crossvib::ground::{ground_response, DynamicInput, GroundCache};
use crossvib::scenario::Scenario;

fn main() {
    let s = Scenario::default();
    let r1 = dip_roughness(1e-3, 0.3, s.speed, 0.25, 315.0);
    let r2 = dip_roughness(2e-3, 0.2, s.speed, 0.25, 315.0);
    let reps = 5;
    let (mut full, mut cached) = (Vec::new(), Vec::new());
    for _ in 0..reps {
        let mut cache = GroundCache::default();
        let t0 = native_clock_ms();
        let run = ground_response(&s, Some(DynamicInput { roughness: &r1, contact_stiffness: 1.11e9 }), &mut cache, native_clock_ms);
        full.push(native_clock_ms() - t0);
        if let Err(e) = run {
            eprintln!("{e}");
            return;
        }
        let t0 = native_clock_ms();
        let run = ground_response(&s, Some(DynamicInput { roughness: &r2, contact_stiffness: 1.11e9 }), &mut cache, native_clock_ms);
        cached.push(native_clock_ms() - t0);
        if let Ok(run) = run {
            println!("sub-stages (forces changed): {:?}, cached: {:?}", run.timing_ms, run.cached);
        }
    }
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    println!("ground full run:      median {:.1} ms over {reps}", med(&mut full));
    println!("ground forces only:   median {:.1} ms over {reps}", med(&mut cached));
}
