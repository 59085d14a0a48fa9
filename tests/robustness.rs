//! Valid-but-odd and invalid scenarios must never panic anywhere in the chain: they either run or
//! come back with field errors.

use crossvib::chain::Chain;
use crossvib::error::ChainError;
use crossvib::scenario::Scenario;
use crossvib::study::sampling::Rng;
use serde_json::Value;


/// Multiplies every number of the scenario JSON by a random factor in [1/spread, spread], with
/// probability `p` per number.
fn perturb(v: &mut Value, rng: &mut Rng, p: f64, spread: f64) {
    match v {
        Value::Number(n) if rng.uniform() < p => {
            if let Some(x) = n.as_f64() {
                let f = spread.powf(2.0 * rng.uniform() - 1.0);
                let y = if n.is_u64() { (x * f).round() } else { x * f };
                if let Some(m) = serde_json::Number::from_f64(y) {
                    *n = m;
                }
            }
        }
        Value::Array(a) => a.iter_mut().for_each(|x| perturb(x, rng, p, spread)),
        Value::Object(o) => o.values_mut().for_each(|x| perturb(x, rng, p, spread)),
        _ => {}
    }
}

#[test]
fn perturbed_scenarios_run_or_name_their_fields() {
    let base = serde_json::to_value(Scenario::default()).unwrap();
    let mut rng = Rng::new(42);
    let mut chain = Chain::default();
    let (mut ran, mut rejected) = (0, 0);
    for case in 0..40 {
        let mut v = base.clone();
        perturb(&mut v, &mut rng, 0.15, 3.0);
        let text = v.to_string();
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| match Scenario::parse_valid(&text) {
            Ok(s) => chain.run(&s, &mut |_| {}).map(|_| ()),
            Err(e) => Err(ChainError::Invalid(e)),
        }));
        match outcome {
            Err(_) => panic!("case {case} panicked on {text}"),
            Ok(Ok(())) => ran += 1,
            Ok(Err(ChainError::Invalid(e))) => {
                assert!(!e.is_empty() && e.iter().all(|e| !e.path.is_empty() && !e.reason.is_empty()), "case {case}: {e:?}");
                rejected += 1;
            }
            Ok(Err(ChainError::Stage { stage, message })) => {
                assert!(!message.is_empty(), "case {case}: stage {stage} failed without a message");
                ran += 1;
            }
        }
    }
    assert!(ran > 0 && rejected > 0, "ran {ran}, rejected {rejected}: the perturbation is not exercising both paths");
}
