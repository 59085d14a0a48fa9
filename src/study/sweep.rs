//! One field of a scenario over a list of values, run through one chain so that the stages a value
//! does not touch come from the cache (the seed's Fig. 3 and Fig. 4 are such studies). The app's
//! study panel and its worker use this; the CLI's `sweep` is the same idea with full results.

use crate::chain::Chain;
use crate::results::KeyNumbers;
use crate::scenario::Scenario;
use serde::{Deserialize, Serialize};

/// A field the app offers for studies: its path, label, display unit and factor from SI, and a
/// default range in display units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudyParameter {
    pub path: &'static str,
    pub label: &'static str,
    pub unit: &'static str,
    /// display value = SI value × factor.
    pub factor: f64,
    pub from: f64,
    pub to: f64,
}

/// The fields of the app's study panel.
pub const PARAMETERS: [StudyParameter; 7] = [
    StudyParameter { path: "speed", label: "Train speed", unit: "km/h", factor: 3.6, from: 40.0, to: 160.0 },
    StudyParameter { path: "receiver.distance", label: "Receiver distance", unit: "m", factor: 1.0, from: 4.0, to: 64.0 },
    StudyParameter { path: "track.vi_rail.ballast_stiffness", label: "Ballast stiffness (stage 1)", unit: "MN/m", factor: 1e-6, from: 195.0, to: 780.0 },
    StudyParameter { path: "crossing.geometry.nose_tip_lowering", label: "Nose-tip lowering", unit: "mm", factor: 1e3, from: 2.0, to: 10.0 },
    StudyParameter { path: "crossing.geometry.angle_n", label: "Crossing angle 1:N", unit: "N", factor: 1.0, from: 7.0, to: 20.0 },
    StudyParameter { path: "soil[0].shear_wave_speed", label: "Top-layer shear wave speed", unit: "m/s", factor: 1.0, from: 100.0, to: 250.0 },
    StudyParameter { path: "soil[0].thickness", label: "Top-layer thickness", unit: "m", factor: 1.0, from: 0.5, to: 5.0 },
];

/// The study parameter at `path`.
pub fn parameter(path: &str) -> Option<StudyParameter> {
    PARAMETERS.iter().copied().find(|p| p.path == path)
}

/// `n` values evenly spaced from `from` to `to` (both included; one value for `n` = 1).
pub use crate::ground::map::linear as values;

/// The scenarios of `crossvib sweep --set PATH=V1,V2,..`: `base` with `path` set to each value
/// (text as in scenario files), labelled `PATH=V`; every value is checked before any runs, the
/// refusals as `PATH=V: path: reason` lines.
pub fn sweep_scenarios(base: &Scenario, path: &str, values: &[String]) -> Result<Vec<(String, Scenario)>, Vec<String>> {
    let mut runs = Vec::new();
    let mut problems = Vec::new();
    for v in values {
        match base.with_field(path, v) {
            Ok(s) => runs.push((format!("{path}={v}"), s)),
            Err(e) => problems.extend(e.iter().map(|e| format!("{path}={v}: {e}"))),
        }
    }
    if values.is_empty() {
        problems.push(format!("{path}: no values"));
    }
    if problems.is_empty() {
        Ok(runs)
    } else {
        Err(problems)
    }
}

/// One run of a study: the value [SI] and the key numbers, or why the run was refused.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyPoint {
    pub value: f64,
    pub key: Option<KeyNumbers>,
    /// Reference velocity of the levels [m/s].
    pub level_reference_m_per_s: f64,
    pub error: Option<String>,
}

/// Runs `base` with the field `path` set to `value` [SI].
pub fn run_point(chain: &mut Chain, base: &Scenario, path: &str, value: f64) -> StudyPoint {
    let failed = |error: String| StudyPoint { value, key: None, level_reference_m_per_s: 0.0, error: Some(error) };
    let s = match base.with_field(path, &format!("{value:?}")) {
        Ok(s) => s,
        Err(e) => return failed(e.iter().map(ToString::to_string).collect::<Vec<_>>().join("; ")),
    };
    match chain.run(&s, &mut |_| {}) {
        Ok(r) => {
            let level_reference_m_per_s = r.ground.as_ref().map_or(0.0, |g| g.reference_m_per_s);
            StudyPoint { value, key: Some(r.key_numbers()), level_reference_m_per_s, error: None }
        }
        Err(e) => failed(e.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_evenly_spaced_and_include_both_ends() {
        assert_eq!(values(1.0, 3.0, 3), vec![1.0, 2.0, 3.0]);
        assert_eq!(values(5.0, 9.0, 1), vec![5.0]);
        assert!(values(0.0, 1.0, 0).is_empty());
    }

    #[test]
    fn every_parameter_is_a_field_of_the_default_scenario_and_its_range_is_valid() {
        let s = Scenario::default();
        for p in PARAMETERS {
            for v in [p.from, p.to] {
                assert!(s.with_field(p.path, &format!("{:?}", v / p.factor)).is_ok(), "{} = {v} {}", p.path, p.unit);
            }
        }
    }

    /// A receiver-distance study: stages 0–2 are shared, further is quieter, and a refused value
    /// is a point with its reason, not a failed study.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn a_distance_study_shares_the_force_and_decays_with_distance() {
        let mut chain = Chain::default();
        let base = Scenario::default();
        let points: Vec<StudyPoint> = [8.0, 16.0, 32.0, -1.0].iter().map(|&d| run_point(&mut chain, &base, "receiver.distance", d)).collect();
        let overall: Vec<f64> = points[..3].iter().map(|p| p.key.as_ref().and_then(|k| k.overall_level_db).unwrap()).collect();
        assert!(overall[0] > overall[1] && overall[1] > overall[2], "{overall:?}");
        let peak = |p: &StudyPoint| p.key.as_ref().and_then(|k| k.peak_force_n);
        assert_eq!(peak(&points[0]), peak(&points[2]));
        assert!(points[1].level_reference_m_per_s > 0.0);
        assert!(points[3].key.is_none() && points[3].error.as_deref().is_some_and(|e| e.contains("receiver.distance")), "{:?}", points[3].error);
        let json = serde_json::to_string(&points).unwrap();
        assert_eq!(serde_json::from_str::<Vec<StudyPoint>>(&json).unwrap(), points);
    }
}
