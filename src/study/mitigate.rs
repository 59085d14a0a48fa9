//! Mitigation (issue 23): a baseline and measures, each a named set of scenario edits, run through one
//! chain → the insertion loss per band at the receiver, IL = L_baseline − L_measure (positive = the
//! measure helps; DIN 45672-2 / DIN 45673 convention), the change of every assessment metric, every
//! criterion's margin and verdict before and after, and a ranking by a metric.
//!
//! Two modes for a measure that edits only the track (`track.…`):
//! * `fast`: the baseline's equivalent roughness and contact stiffness through stage 3 with the
//!   measure's track (the seed's hybrid premise, §4.2): one stage-3 run per measure. It reports how
//!   much the contact force per unit roughness changes (stage 2's F0 with and without the measure):
//!   where that moves, stage 1's force would move with it only if the contact stays linear;
//! * `full`: every stage rerun with the measure.
//!
//! Crossing, speed and vehicle measures change the equivalent roughness itself: they always run full.

use crate::chain::Chain;
use crate::error::ChainError;
use crate::results::Results;
use crate::scenario::Scenario;
use crate::signal::Band;
use serde::{Deserialize, Serialize};

/// A measure: a name and its scenario edits `path = value` (values as text, as `with_field` takes them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Measure {
    pub name: String,
    pub edits: Vec<(String, String)>,
}

/// A measure preset with typical parameters (docs/model.md "Track measures and mitigation").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasurePreset {
    pub key: &'static str,
    pub label: &'static str,
    /// What it is and where its values come from.
    pub description: &'static str,
    pub edits: &'static [(&'static str, &'static str)],
}

/// The measure presets.
pub const PRESETS: [MeasurePreset; 6] = [
    MeasurePreset {
        key: "soft_usp",
        label: "Soft under-sleeper pads",
        description: "bedding modulus 0.10 N/mm³ (soft class of 0.05–0.30) on a B70-type sleeper base of 0.66 m²: 66 kN/mm per sleeper, η = 0.15",
        edits: &[("track.measures.under_sleeper_pad.stiffness_n_per_m", "66e6"), ("track.measures.under_sleeper_pad.loss_factor", "0.15")],
    },
    MeasurePreset {
        key: "ubm",
        label: "Under-ballast mat",
        description: "bedding modulus 0.02 N/mm³ (range 0.01–0.10) over the ballast–ground width, η = 0.15",
        edits: &[("track.measures.under_ballast_mat.stiffness_n_per_m3", "2e7"), ("track.measures.under_ballast_mat.loss_factor", "0.15")],
    },
    MeasurePreset {
        key: "soft_rail_pads",
        label: "Soft rail pads",
        description: "100 kN/mm per rail seat (soft 60–150, the track's own ≈ 320 at 0.6 m), η = 0.2",
        edits: &[("track.measures.rail_pad.stiffness_n_per_m", "100e6"), ("track.measures.rail_pad.loss_factor", "0.2")],
    },
    MeasurePreset {
        key: "moveable_point",
        label: "Moveable-point crossing",
        description: "swing nose closed against the wing rail: a continuous running surface, no wing→nose transfer",
        edits: &[("crossing.moveable_point", "true")],
    },
    MeasurePreset { key: "speed_limit", label: "Speed limit 40 km/h", description: "the train at 40 km/h (11.1 m/s)", edits: &[("speed", "11.111111111111111")] },
    MeasurePreset {
        key: "lighter_unsprung",
        label: "Lighter unsprung mass",
        description: "wheelset mass 1450 kg (−20 % of the default 1813 kg), e.g. smaller wheels or hollow axles",
        edits: &[("vehicle.wheelset_mass", "1450")],
    },
];

impl MeasurePreset {
    pub fn measure(&self) -> Measure {
        Measure { name: self.key.to_string(), edits: self.edits.iter().map(|(p, v)| (p.to_string(), v.to_string())).collect() }
    }
}

/// The preset named `key`.
pub fn preset(key: &str) -> Option<&'static MeasurePreset> {
    PRESETS.iter().find(|p| p.key == key)
}

/// A measure from text: a preset key, or `path=value[,path=value…]` (named by the text itself).
pub fn parse_measure(text: &str) -> Result<Measure, String> {
    let text = text.trim();
    if let Some(p) = preset(text) {
        return Ok(p.measure());
    }
    let mut edits = Vec::new();
    for part in text.split(',') {
        let (path, value) = part
            .split_once('=')
            .ok_or_else(|| format!("`{part}` is neither a preset ({}) nor path=value", PRESETS.map(|p| p.key).join(", ")))?;
        edits.push((path.trim().to_string(), value.trim().to_string()));
    }
    Ok(Measure { name: text.to_string(), edits })
}

/// `fast` or `full` (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    #[default]
    Fast,
    Full,
}

impl Measure {
    /// Only `track.…` edits: the fast mode applies.
    pub fn is_track_only(&self) -> bool {
        !self.edits.is_empty() && self.edits.iter().all(|(p, _)| p.starts_with("track."))
    }

    /// `base` with the edits; a field inside an absent measure (`track.measures.rail_pad.…`) creates it.
    pub fn apply(&self, base: &Scenario) -> Result<Scenario, String> {
        let mut root = serde_json::to_value(base).map_err(|e| e.to_string())?;
        for (path, value) in &self.edits {
            set_creating(&mut root, path, value)?;
        }
        let s = Scenario::parse_valid(&root.to_string()).map_err(|e| e.iter().map(ToString::to_string).collect::<Vec<_>>().join("; "))?;
        Ok(s)
    }
}

/// Sets `path` (dotted object fields, no list indices: measures and scalars) to `value`, creating
/// absent objects on the way; the value is JSON where it parses as such (numbers, booleans), else text.
fn set_creating(root: &mut serde_json::Value, path: &str, value: &str) -> Result<(), String> {
    use serde_json::{Map, Value};
    if path.trim().is_empty() || path.contains('[') {
        // Lists go through the scenario's own editor.
        return Err(format!("{path}: a measure edits named fields (use a scenario file for list entries)"));
    }
    let mut at = root;
    let parts: Vec<&str> = path.split('.').collect();
    for (i, name) in parts.iter().enumerate() {
        if at.is_null() {
            *at = Value::Object(Map::new());
        }
        let Value::Object(map) = at else { return Err(format!("{path}: `{}` has no fields", parts[..i].join("."))) };
        at = map.entry(name.to_string()).or_insert(Value::Null);
    }
    let v: Value = serde_json::from_str(value.trim()).unwrap_or_else(|_| Value::String(value.trim().to_string()));
    if !(v.is_number() || v.is_boolean() || v.is_string()) {
        return Err(format!("{path}: `{value}` is not one value"));
    }
    *at = v;
    Ok(())
}

/// A metric before and after.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricChange {
    pub key: String,
    pub name: String,
    pub unit: String,
    pub before: f64,
    pub after: f64,
    /// after − before [unit].
    pub change: f64,
}

/// A criterion before and after.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CriterionChange {
    pub standard: String,
    /// What is checked before and after: a standard may check another way after (DIN 4150-2 stops
    /// at KB_Fmax ≤ A_u, without KB_FTr).
    pub check: String,
    pub check_after: String,
    pub metric: String,
    pub metric_after: String,
    pub limit: f64,
    pub limit_after: f64,
    pub unit: String,
    pub value_before: f64,
    pub value_after: f64,
    /// dB (limit − value) or ratio (limit / value), as the assessment gives them.
    pub margin_before: Option<f64>,
    pub margin_after: Option<f64>,
    pub margin_unit: String,
    pub met_before: bool,
    pub met_after: bool,
    pub verdict_before: String,
    pub verdict_after: String,
}

/// What the fast mode's premise rests on, per ground band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PremiseCheck {
    /// Band centres [Hz] (the ground's).
    pub band_hz: Vec<f64>,
    /// 20 lg of the band-RMS contact force per unit roughness, with over without the measure (stage
    /// 2's F0 on rail 1) [dB]: how far the track change moves the force the baseline's roughness drives.
    pub force_per_roughness_change_db: Vec<f64>,
    /// Largest |change| over the bands [dB] and its band [Hz].
    pub max_change_db: f64,
    pub max_change_band_hz: f64,
}

/// One measure's outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeasureOutcome {
    pub name: String,
    pub edits: Vec<(String, String)>,
    /// The mode it ran in (crossing, speed and vehicle measures always `full`).
    pub mode: Mode,
    /// Ground band centres [Hz].
    pub band_hz: Vec<f64>,
    /// Total level with the measure [dB re the ground's reference].
    pub total_db: Vec<f64>,
    /// IL per band = baseline − measure [dB], positive where the measure helps.
    pub insertion_loss_db: Vec<f64>,
    /// IL of the energy sum over the bands [dB].
    pub overall_insertion_loss_db: f64,
    pub metrics: Vec<MetricChange>,
    pub criteria: Vec<CriterionChange>,
    /// Fast mode only.
    pub premise: Option<PremiseCheck>,
    pub warnings: Vec<String>,
}

/// The study's output (CLI `crossvib mitigate`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MitigationOutput {
    pub band_hz: Vec<f64>,
    /// Baseline total level [dB re `reference_m_per_s`].
    pub baseline_total_db: Vec<f64>,
    pub reference_m_per_s: f64,
    pub measures: Vec<MeasureOutcome>,
    /// The metric ranked by (`overall_insertion_loss` or an assessment metric key).
    pub rank_by: String,
    /// Measure names, best first: largest reduction of `rank_by` (after − before most negative, or
    /// the largest overall IL).
    pub ranking: Vec<RankEntry>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RankEntry {
    pub name: String,
    /// The reduction of `rank_by`: before − after (or the overall IL) [its unit].
    pub reduction: f64,
    pub unit: String,
}

/// A fast-mode warning threshold on the premise check [dB].
pub const PREMISE_WARNING_DB: f64 = 3.0;

/// Runs the baseline (or takes `baseline` already run) and every measure.
pub fn run(chain: &mut Chain, base: &Scenario, measures: &[Measure], mode: Mode, rank_by: &str) -> Result<MitigationOutput, ChainError> {
    let baseline = chain.run(base, &mut |_| {})?;
    run_against(chain, &baseline, measures, mode, rank_by)
}

/// [`run`] against a baseline's results (e.g. a pinned run).
pub fn run_against(chain: &mut Chain, baseline: &Results, measures: &[Measure], mode: Mode, rank_by: &str) -> Result<MitigationOutput, ChainError> {
    let base = &baseline.scenario;
    let g = baseline.ground.as_ref().ok_or_else(|| ChainError::stage("mitigation", "the baseline has no ground levels"))?;
    if rank_by != "overall_insertion_loss" && !baseline.assessment.as_ref().is_some_and(|a| a.metrics.iter().any(|m| m.key == rank_by)) {
        let known: Vec<String> = baseline.assessment.iter().flat_map(|a| a.metrics.iter().map(|m| m.key.clone())).collect();
        return Err(ChainError::stage("mitigation", format!("rank_by: `{rank_by}` is neither overall_insertion_loss nor a metric ({})", known.join(", "))));
    }
    let mut outcomes = Vec::with_capacity(measures.len());
    for m in measures {
        let s = m.apply(base).map_err(|e| ChainError::stage("mitigation", format!("measure `{}`: {e}", m.name)))?;
        let fast = mode == Mode::Fast && m.is_track_only();
        let r = if fast { chain.run_ground_from(&s, baseline)? } else { chain.run(&s, &mut |_| {})? };
        let premise = if fast { premise_check(baseline, &s, &g.band_hz) } else { None };
        outcomes.push(outcome(m, if fast { Mode::Fast } else { Mode::Full }, baseline, &r, premise));
    }
    let ranking = rank(&outcomes, rank_by);
    Ok(MitigationOutput {
        band_hz: g.band_hz.clone(),
        baseline_total_db: g.total_db.clone(),
        reference_m_per_s: g.reference_m_per_s,
        measures: outcomes,
        rank_by: rank_by.to_string(),
        ranking,
    })
}

fn outcome(m: &Measure, mode: Mode, baseline: &Results, r: &Results, premise: Option<PremiseCheck>) -> MeasureOutcome {
    let (gb, gm) = (baseline.ground.as_ref(), r.ground.as_ref());
    let band_hz = gb.map(|g| g.band_hz.clone()).unwrap_or_default();
    let total_db = gm.map(|g| g.total_db.clone()).unwrap_or_default();
    let before = gb.map(|g| g.total_db.as_slice()).unwrap_or_default();
    let insertion_loss_db: Vec<f64> = before.iter().zip(&total_db).map(|(b, a)| b - a).collect();
    let overall = |l: &[f64]| 10.0 * l.iter().map(|v| 10f64.powf(v / 10.0)).sum::<f64>().log10();
    let overall_insertion_loss_db = overall(before) - overall(&total_db);
    let (mut metrics, mut criteria) = (Vec::new(), Vec::new());
    if let (Some(a), Some(b)) = (baseline.assessment.as_ref(), r.assessment.as_ref()) {
        for x in &a.metrics {
            if let Some(y) = b.metrics.iter().find(|y| y.key == x.key) {
                metrics.push(MetricChange { key: x.key.clone(), name: x.name.clone(), unit: x.unit.clone(), before: x.value, after: y.value, change: y.value - x.value });
            }
        }
        // The i-th criterion of a standard before against its i-th after (day, night, …).
        let nth = |list: &[crate::assessment::Criterion], i: usize| {
            let x = &list[i];
            list[..i].iter().filter(|c| c.standard == x.standard).count()
        };
        for (i, x) in a.criteria.iter().enumerate() {
            let k = nth(&a.criteria, i);
            if let Some(y) = b.criteria.iter().filter(|y| y.standard == x.standard).nth(k) {
                criteria.push(CriterionChange {
                    standard: x.standard.clone(),
                    check: x.check.clone(),
                    check_after: y.check.clone(),
                    metric: x.metric.clone(),
                    metric_after: y.metric.clone(),
                    limit: x.limit,
                    limit_after: y.limit,
                    unit: x.unit.clone(),
                    value_before: x.value,
                    value_after: y.value,
                    margin_before: x.margin,
                    margin_after: y.margin,
                    margin_unit: x.margin_unit.clone(),
                    met_before: x.met,
                    met_after: y.met,
                    verdict_before: x.verdict.clone(),
                    verdict_after: y.verdict.clone(),
                });
            }
        }
    }
    let mut warnings: Vec<String> = r.warnings.iter().map(|w| format!("{}: {}", w.stage, w.message)).collect();
    let lost = baseline.contact.as_ref().map_or(0, |c| c.loss_of_contact.len());
    if let Some(p) = premise.as_ref().filter(|p| lost > 0 && p.max_change_db.abs() > PREMISE_WARNING_DB) {
        let bands: Vec<String> = p
            .band_hz
            .iter()
            .zip(&p.force_per_roughness_change_db)
            .filter(|(_, d)| d.abs() > PREMISE_WARNING_DB)
            .map(|(f, _)| Band::containing(*f).label())
            .collect();
        warnings.push(format!(
            "fast mode: the baseline's wheel lost contact, so its equivalent roughness depends on the track, and the measure changes the contact force per unit roughness by more than {PREMISE_WARNING_DB} dB in the {} Hz band(s) (at most {:.1} dB at {} Hz): the hybrid premise is in doubt there — check with the full mode",
            bands.join(", "),
            p.max_change_db,
            Band::containing(p.max_change_band_hz).label()
        ));
    }
    if m.edits.iter().any(|(p, v)| p == "crossing.moveable_point" && v.trim() == "true") {
        warnings.push("moveable-point crossing: the model's only dynamic excitation is the crossing's geometry, which the continuous running surface removes; what remains is the quasi-static part, so this insertion loss is an upper bound (the plain line's rail and wheel roughness are not modelled)".into());
    }
    MeasureOutcome { name: m.name.clone(), edits: m.edits.clone(), mode, band_hz, total_db, insertion_loss_db, overall_insertion_loss_db, metrics, criteria, premise, warnings }
}

/// Stage 2's contact force per unit roughness with and without the measure, per ground band.
fn premise_check(baseline: &Results, s: &Scenario, band_hz: &[f64]) -> Option<PremiseCheck> {
    let rb = baseline.receptance.as_ref()?;
    let rm = crate::roughness::receptances(s, rb.hertz_constant).ok()?;
    let band_rms = |r: &crate::roughness::ReceptanceOutput, band: &Band| {
        let (sum, n) = r
            .f_hz
            .iter()
            .zip(&r.unit_roughness_force_n_per_m)
            .filter(|(f, _)| **f >= band.lower && **f < band.upper)
            .fold((0.0, 0usize), |(s, n), (_, p)| (s + p[0].norm_sqr(), n + 1));
        (n > 0).then(|| sum / n as f64)
    };
    let mut change = Vec::with_capacity(band_hz.len());
    for &fc in band_hz {
        let band = Band::containing(fc);
        change.push(match (band_rms(rb, &band), band_rms(&rm, &band)) {
            (Some(b), Some(m)) if b > 0.0 && m > 0.0 => 10.0 * (m / b).log10(),
            _ => 0.0,
        });
    }
    let (i, max) = change.iter().enumerate().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).map(|(i, v)| (i, *v))?;
    Some(PremiseCheck { band_hz: band_hz.to_vec(), force_per_roughness_change_db: change, max_change_db: max, max_change_band_hz: band_hz[i] })
}

fn rank(outcomes: &[MeasureOutcome], rank_by: &str) -> Vec<RankEntry> {
    let mut r: Vec<RankEntry> = outcomes
        .iter()
        .map(|o| match rank_by {
            "overall_insertion_loss" => RankEntry { name: o.name.clone(), reduction: o.overall_insertion_loss_db, unit: "dB".into() },
            key => {
                let m = o.metrics.iter().find(|m| m.key == key);
                RankEntry { name: o.name.clone(), reduction: m.map_or(f64::NAN, |m| -m.change), unit: m.map_or(String::new(), |m| m.unit.clone()) }
            }
        })
        .collect();
    // NaN (the metric is missing for a measure) last.
    r.sort_by(|a, b| b.reduction.is_nan().cmp(&a.reduction.is_nan()).reverse().then(b.reduction.total_cmp(&a.reduction)));
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_applies_to_the_default_scenario_and_text_parses() {
        let base = Scenario::default();
        for p in &PRESETS {
            let s = p.measure().apply(&base).unwrap_or_else(|e| panic!("{}: {e}", p.key));
            assert_ne!(s, base, "{}", p.key);
        }
        let m = parse_measure("track.measures.rail_pad.stiffness_n_per_m=8e7, track.measures.rail_pad.loss_factor=0.2").unwrap();
        assert!(m.is_track_only());
        let s = m.apply(&base).unwrap();
        assert_eq!(s.track.measures.rail_pad.unwrap().stiffness_n_per_m, 8e7);
        assert!(!parse_measure("speed_limit").unwrap().is_track_only());
        // A bad value is refused with its path; a half-given element names what is missing.
        let e = parse_measure("track.measures.rail_pad.stiffness_n_per_m=1e3,track.measures.rail_pad.loss_factor=0.2").unwrap().apply(&base).unwrap_err();
        assert!(e.contains("track.measures.rail_pad.stiffness_n_per_m"), "{e}");
        assert!(parse_measure("track.measures.rail_pad.loss_factor=0.2").unwrap().apply(&base).is_err());
        assert!(parse_measure("nonsense").is_err());
    }

    #[test]
    fn ranking_puts_the_largest_reduction_first_and_missing_last() {
        let o = |name: &str, il: f64| MeasureOutcome {
            name: name.into(),
            edits: vec![],
            mode: Mode::Fast,
            band_hz: vec![],
            total_db: vec![],
            insertion_loss_db: vec![],
            overall_insertion_loss_db: il,
            metrics: vec![],
            criteria: vec![],
            premise: None,
            warnings: vec![],
        };
        let r = rank(&[o("a", 2.0), o("b", f64::NAN), o("c", 7.0), o("d", -1.0)], "overall_insertion_loss");
        assert_eq!(r.iter().map(|e| e.name.as_str()).collect::<Vec<_>>(), ["c", "a", "d", "b"]);
    }
}
