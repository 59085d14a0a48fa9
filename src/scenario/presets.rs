//! Presets, kept as data (`presets.json`): each is a patch over the reference case, with a title and
//! a short explanation for teaching.

use super::Scenario;
use serde::Deserialize;
use std::sync::OnceLock;

/// One preset: a named patch over the default scenario.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Preset {
    pub id: String,
    pub title: String,
    pub group: String,
    pub description: String,
    patch: serde_json::Value,
    /// The scenario, made once (the app asks on every edit which preset the scenario is).
    #[serde(skip)]
    made: OnceLock<Scenario>,
}

impl Preset {
    /// The full scenario of this preset.
    pub fn scenario(&self) -> Scenario {
        self.scenario_ref().clone()
    }

    fn scenario_ref(&self) -> &Scenario {
        self.made.get_or_init(|| {
            let mut base = default_value();
            merge(&mut base, &self.patch);
            // The shipped presets are tested to deserialize and validate (tests below). Through
            // `Scenario::from_json`, the one deserializer of a scenario (one copy of its serde code
            // in the wasm, issue 27).
            Scenario::from_json(&base.to_string()).unwrap_or_default()
        })
    }
}

/// The preset whose scenario `s` is, if any.
pub fn matching(s: &Scenario) -> Option<&'static Preset> {
    all().iter().find(|p| p.scenario_ref() == s)
}

fn default_value() -> serde_json::Value {
    serde_json::to_value(Scenario::default()).unwrap_or(serde_json::Value::Null)
}

/// Applies `patch` onto `base`: objects merge key by key, everything else is replaced.
pub(crate) fn merge(base: &mut serde_json::Value, patch: &serde_json::Value) {
    match (base, patch) {
        (serde_json::Value::Object(b), serde_json::Value::Object(p)) => {
            for (k, v) in p {
                match b.get_mut(k) {
                    Some(slot) => merge(slot, v),
                    None => {
                        b.insert(k.clone(), v.clone());
                    }
                }
            }
        }
        (b, p) => *b = p.clone(),
    }
}

/// All presets, in menu order.
pub fn all() -> &'static [Preset] {
    static PRESETS: OnceLock<Vec<Preset>> = OnceLock::new();
    PRESETS.get_or_init(|| serde_json::from_str(include_str!("presets.json")).unwrap_or_default())
}

/// The preset with this id.
pub fn find(id: &str) -> Option<&'static Preset> {
    all().iter().find(|p| p.id == id)
}

/// The refusal of an id that is no preset's, naming the known ones (`crossvib preset`, the Python
/// package's `preset`).
pub fn unknown(id: &str) -> String {
    format!("preset: unknown id \"{id}\" (known: {})", all().iter().map(|p| p.id.as_str()).collect::<Vec<_>>().join(", "))
}

/// Identifier of the preset equal to the default scenario.
pub const REFERENCE: &str = "reference";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scenario_matches_the_preset_it_is() {
        // Distinct presets (ids of identical scenarios would make the first one win).
        for p in all() {
            let m = matching(&p.scenario()).map(|m| m.id.as_str());
            assert!(m.is_some_and(|id| find(id).is_some_and(|q| q.scenario() == p.scenario())), "{}: matched {m:?}", p.id);
        }
        assert_eq!(matching(&Scenario::default()).map(|p| p.id.as_str()), Some(REFERENCE));
        let mut edited = Scenario::default();
        edited.speed *= 1.01;
        assert!(matching(&edited).is_none());
    }

    #[test]
    fn presets_parse_and_are_valid() {
        let presets = all();
        assert!(presets.len() >= 10, "presets.json did not parse: {}", presets.len());
        for p in presets {
            let mut base = default_value();
            merge(&mut base, &p.patch);
            let s: Scenario = serde_json::from_value(base).unwrap_or_else(|e| panic!("{}: {e}", p.id));
            assert_eq!(s.validate(), vec![], "{}", p.id);
        }
    }

    #[test]
    fn reference_is_the_default() {
        assert_eq!(find(REFERENCE).unwrap().scenario(), Scenario::default());
    }

    #[test]
    fn ids_are_unique_and_url_safe() {
        let mut ids: Vec<&str> = all().iter().map(|p| p.id.as_str()).collect();
        assert!(ids.iter().all(|id| id.chars().all(|c| c.is_ascii_alphanumeric() || c == '-')));
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), all().len());
    }

    #[test]
    fn seed_comparisons_change_what_they_say() {
        let r = Scenario::default();
        assert!((find("speed-160").unwrap().scenario().speed * 3.6 - 160.0).abs() < 1e-9);
        let half = find("ballast-half").unwrap().scenario();
        assert_eq!(half.track.vi_rail.ballast_stiffness, 0.5 * r.track.vi_rail.ballast_stiffness);
        let double = find("ballast-double").unwrap().scenario();
        assert_eq!(double.track.vi_rail.ballast_stiffness, 2.0 * r.track.vi_rail.ballast_stiffness);
    }
}
