//! Runs the stages in order, reports progress, and caches each stage's output so that an edit
//! re-runs only what it invalidates (a wheel-wear edit must not recompute the ground).
//!
//! Each stage is a pure function of a part of the scenario plus the outputs of earlier stages. Its
//! cache key is the JSON of exactly that part, so a stage re-runs when, and only when, an input it
//! reads has changed (earlier stages' outputs are covered by their own keys, which are folded in).

use crate::error::ChainError;
use crate::results::Results;
use crate::scenario::Scenario;

/// Progress of a run: the stage now running and the fraction of the whole chain done (0..1).
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    pub stage: &'static str,
    pub fraction: f64,
}

/// A cached stage output with the key of the inputs it was computed from.
struct Slot<T> {
    key: String,
    value: T,
}

/// One cache slot per stage.
#[derive(Default)]
struct Cache {
    /// Stage 3 keeps its own sub-stage caches (transfer functions, train geometry).
    ground: crate::ground::GroundCache,
}

/// Runs the chain; keep one per session to benefit from its cache.
pub struct Chain {
    cache: Cache,
    clock: fn() -> f64,
}

/// Milliseconds from an arbitrary origin, from the platform's monotonic clock.
#[cfg(not(target_arch = "wasm32"))]
pub fn native_clock_ms() -> f64 {
    use std::sync::OnceLock;
    use std::time::Instant;
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64() * 1e3
}

impl Default for Chain {
    fn default() -> Self {
        #[cfg(not(target_arch = "wasm32"))]
        let clock: fn() -> f64 = native_clock_ms;
        // No monotonic clock without the browser's; the worker passes `performance.now`.
        #[cfg(target_arch = "wasm32")]
        let clock: fn() -> f64 = || 0.0;
        Self::with_clock(clock)
    }
}

impl Chain {
    /// A chain with an empty cache and the given clock [ms].
    pub fn with_clock(clock: fn() -> f64) -> Self {
        Self { cache: Cache::default(), clock }
    }

    /// Validates the scenario and runs every stage that exists; a stage not implemented yet is absent
    /// from the results, never faked.
    pub fn run(&mut self, scenario: &Scenario, progress: &mut dyn FnMut(Progress)) -> Result<Results, ChainError> {
        let errors = scenario.validate();
        if !errors.is_empty() {
            return Err(ChainError::Invalid(errors));
        }
        let t0 = (self.clock)();
        let mut results = Results::new(scenario.clone());
        self.run_ground(scenario, &mut results, progress)?;
        progress(Progress { stage: "done", fraction: 1.0 });
        results.timing_ms.insert("total".into(), (self.clock)() - t0);
        Ok(results)
    }
}

impl Chain {
    /// Stage 3, with the dynamic part when stages 1–2 produced an equivalent roughness and a contact
    /// stiffness, and the quasi-static part alone otherwise.
    fn run_ground(&mut self, scenario: &Scenario, results: &mut Results, progress: &mut dyn FnMut(Progress)) -> Result<(), ChainError> {
        progress(Progress { stage: "ground", fraction: 0.8 });
        let dynamic = match (&results.roughness, &results.contact) {
            (Some(r), Some(c)) => Some(crate::ground::DynamicInput { roughness: r, contact_stiffness: c.linear_stiffness_n_per_m }),
            _ => None,
        };
        let run = crate::ground::ground_response(scenario, dynamic, &mut self.cache.ground, self.clock)?;
        let mut total = 0.0;
        for (name, ms) in &run.timing_ms {
            results.timing_ms.insert(name.clone(), *ms);
            total += ms;
        }
        results.timing_ms.insert("ground".into(), total);
        results.cached.extend(run.cached);
        for w in run.warnings {
            results.warn("ground", w);
        }
        results.ground = Some(run.output);
        Ok(())
    }
}

/// Runs `compute` unless `slot` already holds the output for `key`; records the time under `name`.
#[allow(dead_code)]
fn cached<T: Clone>(
    slot: &mut Option<Slot<T>>,
    key: String,
    name: &str,
    results: &mut Results,
    clock: fn() -> f64,
    compute: impl FnOnce() -> Result<T, ChainError>,
) -> Result<T, ChainError> {
    if let Some(s) = slot.as_ref().filter(|s| s.key == key) {
        results.timing_ms.insert(name.to_string(), 0.0);
        results.cached.push(name.to_string());
        return Ok(s.value.clone());
    }
    let t = clock();
    let value = compute()?;
    results.timing_ms.insert(name.to_string(), clock() - t);
    *slot = Some(Slot { key, value: value.clone() });
    Ok(value)
}

/// The cache key of a set of serialisable inputs.
#[allow(dead_code)]
fn key_of<T: serde::Serialize + ?Sized>(parts: &T) -> String {
    serde_json::to_string(parts).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_scenario_runs_nothing() {
        let mut s = Scenario::default();
        s.speed = f64::NAN;
        let mut chain = Chain::default();
        let mut calls = 0;
        let r = chain.run(&s, &mut |_| calls += 1);
        assert!(matches!(r, Err(ChainError::Invalid(ref e)) if e[0].path == "speed"));
        assert_eq!(calls, 0);
    }

    #[test]
    fn valid_scenario_echoes_itself() {
        let mut chain = Chain::default();
        let r = chain.run(&Scenario::default(), &mut |_| {}).unwrap();
        assert_eq!(r.scenario, Scenario::default());
        assert!(r.timing_ms.contains_key("total"));
    }
}
