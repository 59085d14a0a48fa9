//! The output of the chain: every stage's result, timings and warnings (schema `crossvib-results/1`).
//! Key names are part of the public interface: extend, don't rename.

use crate::assessment::Assessment;
use crate::building::BuildingOutput;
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
    /// Metrics of the standards and verdicts, from `ground.time_history` (absent without one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub assessment: Option<Assessment>,
    /// The building at the receiver: the path free field → foundation → floor → room per band, the
    /// floor's time history and the room's ground-borne noise (absent without `receiver.building`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub building: Option<BuildingOutput>,
    /// With a building, `assessment` is the floor's (indoors) and this is the free field's beside it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub assessment_free_field: Option<Assessment>,
    /// Plain-line roughness beside the crossing (with `excitation.roughness`): plain line, crossing
    /// only, both and the crossing's excess per band.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plain_line: Option<crate::ground::plain_line::PlainLineOutput>,
    /// Where `assessment` applies, in words: `free field`, or `indoors (…)` naming the floor.
    #[serde(default = "free_field")]
    pub assessment_at: String,
    /// Wall time per stage and `total` [ms]; a stage served from the cache shows 0 and is listed in `cached`.
    pub timing_ms: BTreeMap<String, f64>,
    /// Stages whose output came from the cache in this run.
    #[serde(default)]
    pub cached: Vec<String>,
    /// Numerical caveats, in plain words; never silent.
    pub warnings: Vec<Warning>,
}

fn free_field() -> String {
    "free field".to_string()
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
            assessment: None,
            building: None,
            assessment_free_field: None,
            plain_line: None,
            assessment_at: free_field(),
            timing_ms: BTreeMap::new(),
            cached: Vec::new(),
            warnings: Vec::new(),
        }
    }

    pub fn warn(&mut self, stage: &str, message: impl Into<String>) {
        self.warnings.push(Warning { stage: stage.to_string(), message: message.into() });
    }
}

/// The key numbers of a result: the app's summary line and the CLI's sweep and batch tables. A
/// number is `None` when its stage did not run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct KeyNumbers {
    /// Kinematic dip depth of the wheel path [m].
    pub dip_depth_m: Option<f64>,
    /// Where the contact moves from the wing rail to the nose [m].
    pub transfer_x_m: Option<f64>,
    /// Total dip angle of the kinematic path [rad].
    pub total_dip_angle_rad: Option<f64>,
    /// Peak vertical contact force on the crossing rail [N].
    pub peak_force_n: Option<f64>,
    /// Peak force over the static wheel load [-].
    pub peak_to_static: Option<f64>,
    /// Number of loss-of-contact intervals and their total duration [s].
    pub loss_of_contact_count: usize,
    pub loss_of_contact_s: f64,
    /// Energy sum of the total ground velocity levels over the bands, dB re the ground output's
    /// reference velocity.
    pub overall_level_db: Option<f64>,
    /// Centre frequency [Hz] and level [dB] of the highest band.
    pub highest_band: Option<(f64, f64)>,
    /// FTA maximum 1 s running RMS velocity level [VdB re 1 µin/s].
    #[serde(default)]
    pub fta_lv_max_vdb: Option<f64>,
    /// ISO 2631-2 MTVV of the Wm-weighted acceleration [m/s²].
    #[serde(default)]
    pub mtvv_m_per_s2: Option<f64>,
    /// BS 6472-1 VDV over the 16 h day [m/s^1.75].
    #[serde(default)]
    pub vdv_day_m_per_s175: Option<f64>,
    /// DIN 4150-2 KB_Fmax [mm/s].
    #[serde(default)]
    pub kb_fmax: Option<f64>,
    /// With `excitation.roughness`: FTA L_V of the plain line alone [VdB re 1 µin/s] and the
    /// crossing's excess over it [dB] (`plain_line.metrics`).
    #[serde(default)]
    pub plain_line_lv_vdb: Option<f64>,
    #[serde(default)]
    pub crossing_excess_lv_db: Option<f64>,
}

impl Results {
    pub fn key_numbers(&self) -> KeyNumbers {
        let mut k = KeyNumbers::default();
        if let Some(d) = self.geometry.as_ref().and_then(|g| g.dip.as_ref()) {
            k.dip_depth_m = Some(d.dip_depth_m);
            k.transfer_x_m = Some(d.transfer_x_m);
            k.total_dip_angle_rad = Some(d.total_dip_angle_rad);
        }
        if let Some(c) = &self.contact {
            k.peak_force_n = Some(c.peak_force_n);
            k.peak_to_static = (c.static_wheel_load_n > 0.0).then(|| c.peak_force_n / c.static_wheel_load_n);
            k.loss_of_contact_count = c.loss_of_contact.len();
            k.loss_of_contact_s = c.loss_of_contact.iter().map(|i| (i[1] - i[0]).max(0.0)).sum();
        }
        if let Some(g) = &self.ground {
            let finite: Vec<f64> = g.total_db.iter().copied().filter(|l| l.is_finite()).collect();
            k.overall_level_db = (!finite.is_empty()).then(|| crate::signal::energy_sum_db(&finite));
            k.highest_band = g.band_hz.iter().zip(&g.total_db).filter(|(_, l)| l.is_finite()).max_by(|a, b| a.1.total_cmp(b.1)).map(|(f, l)| (*f, *l));
        }
        if let Some(a) = &self.assessment {
            k.fta_lv_max_vdb = a.value("fta_lv_max_vdb");
            k.mtvv_m_per_s2 = a.value("iso2631_mtvv_m_per_s2");
            k.vdv_day_m_per_s175 = a.value("bs6472_vdv_day_m_per_s175");
            k.kb_fmax = a.value("din4150_kb_fmax");
        }
        if let Some(m) = self.plain_line.as_ref().and_then(|p| p.metrics.iter().find(|m| m.key == "fta_lv_max_vdb")) {
            k.plain_line_lv_vdb = Some(m.plain_line);
            k.crossing_excess_lv_db = m.excess_db;
        }
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::GroundOutput;

    #[test]
    fn key_numbers_sum_band_energies_and_are_none_for_stages_that_did_not_run() {
        let mut r = Results::new(Scenario::default());
        assert_eq!(r.key_numbers(), KeyNumbers::default());
        r.ground = Some(GroundOutput { band_hz: vec![50.0, 63.0, 80.0], total_db: vec![80.0, 80.0, f64::NAN], ..Default::default() });
        let k = r.key_numbers();
        // Two equal bands add 10 log10 2 = 3.01 dB; the NaN band is left out.
        assert!((k.overall_level_db.unwrap() - (80.0 + 10.0 * 2f64.log10())).abs() < 1e-12);
        assert_eq!(k.highest_band.map(|b| b.1), Some(80.0));
        assert!(k.peak_force_n.is_none() && k.dip_depth_m.is_none());
    }
}
