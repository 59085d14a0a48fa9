//! Mitigation (issue 23): a baseline and measures, each a named set of scenario edits, run through one
//! chain → the insertion loss per band at the receiver, IL = L_baseline − L_measure (positive = the
//! measure helps; DIN 45672-2 / DIN 45673 convention), the change of every assessment metric, every
//! criterion's margin and verdict before and after, and a ranking by a metric.
//!
//! Two modes for a measure that edits only the track (`track.…`):
//! * `fast`: the baseline's equivalent roughness and contact stiffness through stage 3 with the
//!   measure's track (the seed's hybrid premise, §4.2): one stage-3 run per measure. It checks the
//!   premise by rerunning stages 1–2 (not 3) with the measure: how far the equivalent roughness moves
//!   per band, which is what the fast insertion loss is off by, and warns past
//!   [`PREMISE_TOLERANCE_DB`] in the bands that carry the level;
//! * `full`: every stage rerun with the measure.
//!
//! Crossing, speed and vehicle measures change the equivalent roughness itself: they always run full.

use crate::chain::Chain;
use crate::error::ChainError;
use crate::results::Results;
use crate::scenario::Scenario;
use crate::signal::{band_energy_sampled, energy_sum_db, Band};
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
pub const PRESETS: [MeasurePreset; 8] = [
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
        key: "resilient_baseplate",
        label: "Resilient baseplates",
        description: "a 15 kg plate per rail seat between a stiff upper pad (500 kN/mm) and a soft lower pad (20 kN/mm), η = 0.15 (replaces the rail pad)",
        edits: &[
            ("track.measures.resilient_baseplate.mass_kg", "15"),
            ("track.measures.resilient_baseplate.upper_pad_stiffness_n_per_m", "500e6"),
            ("track.measures.resilient_baseplate.lower_pad_stiffness_n_per_m", "20e6"),
            ("track.measures.resilient_baseplate.loss_factor", "0.15"),
        ],
    },
    MeasurePreset {
        key: "floating_slab",
        label: "Floating slab (mass–spring system)",
        description: "a 3.4 t/m slab (EI 200 MN m²) on bearings of 6.3 MN/m² per metre, η = 0.1: f0 = 6.5 Hz with the rails, as the Cologne-Mülheim tram system; stage 3 only (stage 1 keeps the sleepers)",
        edits: &[
            ("track.measures.floating_slab.mass_kg_per_m", "3400"),
            ("track.measures.floating_slab.bending_stiffness_n_m2", "2e8"),
            ("track.measures.floating_slab.bearing_stiffness_n_per_m2", "6.3e6"),
            ("track.measures.floating_slab.loss_factor", "0.1"),
        ],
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

/// The fast mode's premise checked, per ground band: stages 1–2 rerun with the measure (no stage 3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PremiseCheck {
    /// Band centres [Hz] (the ground's).
    pub band_hz: Vec<f64>,
    /// 20 lg of the band-RMS equivalent roughness u1 with over without the measure [dB], weighted by
    /// the measure's |F0,1|² (= the contact force stage 1 gives with the measure over the one the
    /// fast mode assumes): how far the premise is off. The fast mode's IL exceeds the full mode's by
    /// about this much.
    #[serde(default)]
    pub roughness_change_db: Vec<f64>,
    /// 20 lg of the band-RMS contact force per unit roughness F0 (stage 2, rail 1) with over without
    /// the measure [dB]: the measure's own effect at the contact, which the fast mode carries — not
    /// a premise error.
    pub force_per_roughness_change_db: Vec<f64>,
    /// Whether the band carries the level: the baseline's total within [`PREMISE_RANGE_DB`] of its
    /// highest band.
    #[serde(default)]
    pub carries_level: Vec<bool>,
    /// Largest |roughness change| over the bands that carry the level [dB] and its band [Hz].
    pub max_change_db: f64,
    pub max_change_band_hz: f64,
    /// The tolerance the warning uses [dB] ([`PREMISE_TOLERANCE_DB`]).
    #[serde(default)]
    pub tolerance_db: f64,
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

/// The fast mode warns where the measure moves the equivalent roughness by more than this [dB]
/// (the fast-vs-full tolerance of the validation check `mitigation-fast-vs-full`).
pub const PREMISE_TOLERANCE_DB: f64 = 1.5;
/// Bands within this of the baseline's highest band carry the level (and every metric) [dB].
pub const PREMISE_RANGE_DB: f64 = 20.0;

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
        let premise = if fast { premise_check(chain, baseline, &s, g)? } else { None };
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
    let overall_insertion_loss_db = energy_sum_db(before) - energy_sum_db(&total_db);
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
    if let Some(p) = premise.as_ref().filter(|p| p.max_change_db.abs() > p.tolerance_db) {
        let bands: Vec<String> = p
            .band_hz
            .iter()
            .zip(p.roughness_change_db.iter().zip(&p.carries_level))
            .filter(|(_, (d, carries))| **carries && d.abs() > p.tolerance_db)
            .map(|(f, (d, _))| format!("{} Hz {:+.1} dB", Band::containing(*f).label(), d))
            .collect();
        warnings.push(format!(
            "fast mode: with the measure, stages 1–2 give an equivalent roughness that differs from the baseline's by more than {} dB in band(s) that carry the level ({}; at most {:+.1} dB at {} Hz): the hybrid premise does not hold there, and the fast insertion loss is off by about that much (too high where the change is positive) — use the full mode",
            p.tolerance_db,
            bands.join(", "),
            p.max_change_db,
            Band::containing(p.max_change_band_hz).label()
        ));
    }
    if m.edits.iter().any(|(p, _)| p.starts_with("track.measures.floating_slab.")) {
        warnings.push(format!(
            "floating slab: stage 1's moving track (one sleeper on ballast per wheelset) cannot carry a continuous slab, so stages 1–2 keep the sleepers and the slab acts in stage 3 only: the fast mode is its only mode{}",
            if mode == Mode::Full { " (this full run reran stages 1–2 without it)" } else { "" }
        ));
    }
    if m.edits.iter().any(|(p, v)| p == "crossing.moveable_point" && v.trim() == "true") {
        warnings.push("moveable-point crossing: the model's only dynamic excitation is the crossing's geometry, which the continuous running surface removes; what remains is the quasi-static part, so this insertion loss is an upper bound (the plain line's rail and wheel roughness are not modelled)".into());
    }
    MeasureOutcome { name: m.name.clone(), edits: m.edits.clone(), mode, band_hz, total_db, insertion_loss_db, overall_insertion_loss_db, metrics, criteria, premise, warnings }
}

/// The premise checked: stages 1–2 rerun with the measure (no stage 3, a fraction of a run), the
/// equivalent roughness u1 and the force per unit roughness F0 per ground band against the
/// baseline's. None when the baseline's force is imported (measured on its own track: the premise
/// cannot be checked) or lacks stage 2.
fn premise_check(chain: &mut Chain, baseline: &Results, s: &Scenario, g: &crate::ground::GroundOutput) -> Result<Option<PremiseCheck>, ChainError> {
    let (Some(rb), Some(ub)) = (baseline.receptance.as_ref(), baseline.roughness.as_ref()) else { return Ok(None) };
    if s.imported_force.is_some() {
        return Ok(None);
    }
    let with = chain.run_to_roughness(s)?;
    let (Some(rm), Some(um)) = (with.receptance.as_ref(), with.roughness.as_ref()) else { return Ok(None) };
    let power = |f: &[f64], y: Vec<f64>, band: &Band| band_energy_sampled(f, &y, band);
    let f0 = |r: &crate::roughness::ReceptanceOutput| r.unit_roughness_force_n_per_m.iter().map(|p| p[0].norm_sqr()).collect::<Vec<_>>();
    // |u1|² weighted by the measure's |F0,1|² = |F_N,1/u1|² on the same grid: the band power of the
    // contact force the fast mode drives stage 3 with (u1 of the baseline) and of the measure's own.
    let weight: Vec<f64> = um.force_spectrum_n_s.iter().zip(&um.u1_m).map(|(f, u)| if u.norm_sqr() > 0.0 { f.norm_sqr() / u.norm_sqr() } else { 0.0 }).collect();
    let same_grid = ub.f_hz == um.f_hz && weight.len() == um.f_hz.len();
    let u1 = |r: &crate::roughness::RoughnessOutput| r.u1_m.iter().enumerate().map(|(k, u)| u.norm_sqr() * if same_grid { weight[k] } else { 1.0 }).collect::<Vec<_>>();
    let ratio_db = |a: f64, b: f64| if a > 0.0 && b > 0.0 { 10.0 * (b / a).log10() } else { 0.0 };
    let top = g.total_db.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (mut rough, mut force, mut carries) = (Vec::new(), Vec::new(), Vec::new());
    for (&fc, &level) in g.band_hz.iter().zip(&g.total_db) {
        let band = Band::containing(fc);
        rough.push(ratio_db(power(&ub.f_hz, u1(ub), &band), power(&um.f_hz, u1(um), &band)));
        force.push(ratio_db(power(&rb.f_hz, f0(rb), &band), power(&rm.f_hz, f0(rm), &band)));
        carries.push(level >= top - PREMISE_RANGE_DB);
    }
    let (i, max) = rough
        .iter()
        .zip(&carries)
        .enumerate()
        .filter(|(_, (_, c))| **c)
        .max_by(|a, b| a.1 .0.abs().total_cmp(&b.1 .0.abs()))
        .map_or((0, 0.0), |(i, (v, _))| (i, *v));
    Ok(Some(PremiseCheck {
        band_hz: g.band_hz.clone(),
        roughness_change_db: rough,
        force_per_roughness_change_db: force,
        carries_level: carries,
        max_change_db: max,
        max_change_band_hz: g.band_hz.get(i).copied().unwrap_or(0.0),
        tolerance_db: PREMISE_TOLERANCE_DB,
    }))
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

    /// The premise check predicts the fast mode's error: IL_fast − IL_full per band equals the
    /// equivalent roughness's change (stage 3 is linear in it) up to how the energy spreads inside a
    /// band and the ground model's own coupling (0.93 dB at most here, 100 Hz of the stiff pads);
    /// the warning stays silent for a preset (changes ≤ 1.1 dB) and fires for rail pads of
    /// 2000 kN/mm, which move the roughness by 2 dB at 160 Hz.
    #[test]
    fn premise_check_predicts_the_fast_modes_error_and_warns_only_past_its_tolerance() {
        let mut chain = Chain::default();
        let base = Scenario::default();
        let baseline = chain.run(&base, &mut |_| {}).unwrap();
        let stiff = parse_measure("track.measures.rail_pad.stiffness_n_per_m=2e9,track.measures.rail_pad.loss_factor=0.1").unwrap();
        let measures = [preset("soft_rail_pads").unwrap().measure(), stiff];
        let fast = run_against(&mut chain, &baseline, &measures, Mode::Fast, "overall_insertion_loss").unwrap();
        let full = run_against(&mut chain, &baseline, &measures, Mode::Full, "overall_insertion_loss").unwrap();
        let warned: Vec<bool> = fast.measures.iter().map(|m| m.warnings.iter().any(|w| w.starts_with("fast mode"))).collect();
        assert_eq!(warned, [false, true]);
        for (a, b) in fast.measures.iter().zip(&full.measures) {
            let p = a.premise.as_ref().unwrap();
            assert!(b.premise.is_none());
            for (i, d) in p.roughness_change_db.iter().enumerate().filter(|(i, _)| p.carries_level[*i]) {
                let err = a.insertion_loss_db[i] - b.insertion_loss_db[i];
                assert!((err - d).abs() < 1.0, "{} at {} Hz: fast − full {err:.2} dB, roughness change {d:.2} dB", a.name, p.band_hz[i]);
            }
        }
    }

    /// With a building the fast mode's measure is assessed indoors too, as its baseline and the
    /// full mode are: its metrics' "after" are the floor's (they were the free field's against an
    /// indoor "before"), within the fast mode's premise tolerance of the full mode's, by a table
    /// method and by the physical one (its footprint average computed for the measure's track).
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn with_a_building_the_fast_mode_compares_indoors() {
        let mut chain = Chain::default();
        for method in [crate::scenario::BuildingMethod::Din45672_3, crate::scenario::BuildingMethod::Physical] {
            let mut base = Scenario::default();
            let mut b = crate::building::presets::BUILDING_PRESETS.iter().find(|p| p.key == "apartment_block_concrete").map(|p| (p.building)()).unwrap();
            b.method = method;
            base.receiver.building = Some(b);
            let baseline = chain.run(&base, &mut |_| {}).unwrap();
            let measures = [preset("soft_usp").unwrap().measure()];
            let fast = run_against(&mut chain, &baseline, &measures, Mode::Fast, "fta_lv_max_vdb").unwrap();
            let full = run_against(&mut chain, &baseline, &measures, Mode::Full, "fta_lv_max_vdb").unwrap();
            let after = chain.run_ground_from(&measures[0].apply(&base).unwrap(), &baseline).unwrap();
            assert!(after.building.is_some() && after.assessment_at.starts_with("indoors"), "{method:?}: {}", after.assessment_at);
            for key in ["fta_lv_max_vdb", "din4150_kb_fmax"] {
                let m = |o: &MitigationOutput| o.measures[0].metrics.iter().find(|x| x.key == key).map(|x| x.after).unwrap();
                let e = crate::assessment::metric_error_db(if key == "din4150_kb_fmax" { "mm/s" } else { "VdB" }, m(&fast), m(&full));
                assert!(e < PREMISE_TOLERANCE_DB, "{method:?} {key}: fast {} against full {} ({e} dB)", m(&fast), m(&full));
            }
        }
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
