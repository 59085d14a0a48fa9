//! What a run will take in the browser, before it starts: the cost model's estimate
//! (scenario/cost.rs) scaled to the worker, shown beside the Cancel button of a long run.

use crate::scenario::Scenario;

/// How much slower the worker runs a long chain than the native build on the same machine, from
/// `make bench-side` (fresh chains, minima, 2-core machine): 20 vehicles 2.80 s in the worker against
/// 2.16 s natively (1.30×), the default 330 ms against 230 ms (1.43×). A first run in a fresh worker
/// is slower (692 ms, 3.0×: V8 runs new WebAssembly in its baseline tier first), hence the margin.
pub const WORKER_SLOWDOWN: f64 = 1.6;
/// Runs estimated longer than this [s, in the browser] show their estimate while they run.
pub const LONG_RUN_S: f64 = 2.0;

/// What a run will take in the browser, from the cost model (scenario/cost.rs), when it is long.
#[derive(Debug, Clone, PartialEq)]
pub struct RunEstimate {
    /// Estimated wall time in the worker [s] (without the stage cache: an upper estimate).
    pub seconds: f64,
    /// The stage that costs the most, and why ("stage 3's dynamic loads: 80 coupled wheelsets at …").
    pub heaviest: String,
}

/// The estimate of a run of `s` in the worker, when it exceeds [`LONG_RUN_S`].
pub fn run_estimate(s: &Scenario) -> Option<RunEstimate> {
    let cost = crate::scenario::cost::estimate(s);
    let seconds = cost.work_s() * WORKER_SLOWDOWN;
    if !(seconds > LONG_RUN_S) {
        return None;
    }
    let heaviest = cost
        .heaviest()
        .map(|h| {
            let stage = match h.stage {
                "geometry" => "the geometry",
                "dynamics" => "stage 1",
                "roughness" => "stage 2",
                "ground_transfer" => "stage 3's transfer functions",
                "ground_train" => "stage 3's train transfer",
                "ground_loads" => "stage 3's dynamic loads",
                other => other,
            };
            format!("{stage}: {}", h.detail)
        })
        .unwrap_or_default();
    Some(RunEstimate { seconds, heaviest })
}

/// A duration in words, rounded as an estimate deserves: "about 12 s", "about 1.5 min".
pub fn about(seconds: f64) -> String {
    if seconds < 10.0 {
        format!("about {} s", seconds.round().max(1.0))
    } else if seconds < 90.0 {
        format!("about {} s", (seconds / 5.0).round() * 5.0)
    } else {
        format!("about {} min", (seconds / 30.0).round() / 2.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_estimates() {
        assert_eq!(about(0.3), "about 1 s");
        assert_eq!(about(5.6), "about 6 s");
        assert_eq!(about(23.0), "about 25 s");
        assert_eq!(about(200.0), "about 3.5 min");
    }

    /// The default is short (no estimate shown); 20 vehicles are long and say why.
    #[test]
    fn long_runs_are_estimated_and_short_ones_are_not() {
        assert_eq!(run_estimate(&Scenario::default()), None);
        let mut s = Scenario::default();
        s.vehicle.vehicles = 20;
        let e = run_estimate(&s).expect("20 vehicles are a long run");
        let native = crate::scenario::cost::estimate(&s).work_s();
        assert!((e.seconds - WORKER_SLOWDOWN * native).abs() < 1e-9 && e.seconds > LONG_RUN_S);
        assert!(e.heaviest.starts_with("stage 3's dynamic loads: 80 coupled wheelsets"), "{}", e.heaviest);
    }
}
