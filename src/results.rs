//! The output of the chain: every stage's result, timings and warnings (schema `crossvib-results/1`).
//! Key names are part of the public interface: extend, don't rename.

use crate::dynamics::ContactOutput;
use crate::geometry::GeometryOutput;
use crate::ground::GroundOutput;
use crate::roughness::{ReceptanceOutput, RoughnessOutput};
use crate::scenario::Scenario;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub const RESULTS_SCHEMA: &str = "crossvib-results/1";

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Results {
    pub schema: String,
    /// The validated input, echoed.
    pub scenario: Scenario,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub geometry: Option<GeometryOutput>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact: Option<ContactOutput>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub receptance: Option<ReceptanceOutput>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roughness: Option<RoughnessOutput>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ground: Option<GroundOutput>,
    /// Wall time per stage and `total` [ms]; a stage served from the cache shows 0 and is listed in `cached`.
    pub timing_ms: BTreeMap<String, f64>,
    /// Stages whose output came from the cache in this run.
    #[serde(default)]
    pub cached: Vec<String>,
    /// Numerical caveats, in plain words; never silent.
    pub warnings: Vec<Warning>,
}

/// A numerical caveat attached to a result.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Warning {
    /// The stage that raised it.
    pub stage: String,
    /// What is uncertain and why, for a user.
    pub message: String,
}

impl Results {
    pub fn new(scenario: Scenario) -> Self {
        Self {
            schema: RESULTS_SCHEMA.to_string(),
            scenario,
            geometry: None,
            contact: None,
            receptance: None,
            roughness: None,
            ground: None,
            timing_ms: BTreeMap::new(),
            cached: Vec::new(),
            warnings: Vec::new(),
        }
    }

    pub fn warn(&mut self, stage: &str, message: impl Into<String>) {
        self.warnings.push(Warning { stage: stage.to_string(), message: message.into() });
    }
}
