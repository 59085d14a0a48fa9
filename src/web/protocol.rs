//! Messages between the app (main thread) and the worker, as JSON text. Every run carries the
//! version (edit id) it was asked for, so the app can drop replies that an edit has overtaken.

use crate::assessment::Assessment;
use crate::dynamics::ContactOutput;
use crate::error::ChainError;
use crate::geometry::GeometryOutput;
use crate::ground::GroundOutput;
use crate::results::{Results, Warning};
use crate::roughness::{ReceptanceOutput, RoughnessOutput};
use crate::scenario::Scenario;
use crate::study::sampling::Drawn;
use crate::study::uncertainty::Sample;
use crate::study::StudyPoint;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// App → worker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Request {
    /// Run the chain on `scenario`; `id` is the app's scenario version. Without a scenario the
    /// default one runs (index.html asks for it with the page, before the app has loaded).
    Run {
        id: u64,
        #[serde(default, deserialize_with = "scenario_of_json", serialize_with = "scenario_as_value")]
        scenario: Box<Scenario>,
    },
    /// A parameter study: `base` with the field `path` set to each of `values` [SI] in turn.
    Study {
        id: u64,
        #[serde(deserialize_with = "scenario_of_json", serialize_with = "scenario_as_value")]
        base: Box<Scenario>,
        path: String,
        values: Vec<f64>,
    },
    /// Runs of an uncertainty study: `base` with each run's drawn values (index in the study's
    /// design, then (field path, value) in the order of the study's inputs) set on it, through the
    /// worker's cached chain. The main thread draws the values (`crate::study::uncertainty`), so a
    /// pool of workers runs exactly the CLI's samples.
    UncertaintyRuns {
        id: u64,
        #[serde(deserialize_with = "scenario_of_json", serialize_with = "scenario_as_value")]
        base: Box<Scenario>,
        runs: Vec<(usize, Vec<(String, Drawn)>)>,
    },
    /// A vibration map of `scenario` on each of `grids` in turn (coarse first: each answer is a
    /// [`Reply::Map`]; the chain's cache makes the later grids cost the map only), with the
    /// assessment metric of key `metric` on every point too when given.
    Map {
        id: u64,
        #[serde(deserialize_with = "scenario_of_json", serialize_with = "scenario_as_value")]
        scenario: Box<Scenario>,
        grids: Vec<crate::ground::map::MapGrid>,
        #[serde(default)]
        metric: Option<String>,
        /// A `blob:` URL the page revokes when it stops this map: the worker checks it between its
        /// progress reports and leaves the map at once (a terminated worker busy in WebAssembly
        /// otherwise ran on for 1–2 s in Chromium, beside the edit that stopped it).
        #[serde(default)]
        stop_url: Option<String>,
    },
    /// Benchmark hook (`scripts/bench-web.mjs`): run the whole chain on the default scenario (with
    /// `vehicles` vehicles when not 0) `runs` times (at most [`MAX_BENCH_RUNS`]), each on a fresh
    /// chain (no cache), as `cargo bench --bench chain` does natively; with `plain_line`, on the
    /// plain-line-iso3095 preset (the default with ISO 3095 limit roughness: the plain line's share);
    /// with `building`, with the apartment block by that method at the receiver.
    Bench {
        id: u64,
        runs: usize,
        #[serde(default)]
        vehicles: u32,
        #[serde(default)]
        plain_line: bool,
        /// The apartment block preset at the receiver by this method (the building's share).
        #[serde(default)]
        building: Option<crate::scenario::BuildingMethod>,
    },
    /// A mitigation study (`study::mitigate::run`): `base` and each of `measures` in `mode`,
    /// ranked by `rank_by`; answered by one [`Reply::Mitigation`] or [`Reply::Failed`].
    Mitigate {
        id: u64,
        #[serde(deserialize_with = "scenario_of_json", serialize_with = "scenario_as_value")]
        base: Box<Scenario>,
        measures: Vec<crate::study::mitigate::Measure>,
        mode: crate::study::mitigate::Mode,
        rank_by: String,
    },
    /// Test hook: make the worker fail the way a bug would (a panic), to exercise recovery.
    Crash,
}

/// A request's scenario: read as a JSON value, then through [`Scenario::from_json`], so that the
/// scenario has one deserializer in the wasm (not one more for the buffered content of an internally
/// tagged enum) and a bad field is named the same way as in an upload.
fn scenario_of_json<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Box<Scenario>, D::Error> {
    let v = serde_json::Value::deserialize(d)?;
    Scenario::from_json(&v.to_string()).map(Box::new).map_err(serde::de::Error::custom)
}

/// A request's scenario written through a JSON value: the scenario's serializer the app links
/// anyway (share links, forms), not one more for the request's compact text.
#[allow(clippy::borrowed_box)] // serde hands the field as it is
fn scenario_as_value<S: serde::Serializer>(s: &Box<Scenario>, ser: S) -> Result<S::Ok, S::Error> {
    serde_json::to_value(s).map_err(serde::ser::Error::custom)?.serialize(ser)
}

/// Most runs of one [`Request::Bench`].
pub const MAX_BENCH_RUNS: usize = 50;

/// Worker → app.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Reply {
    /// The worker has loaded and listens.
    Ready,
    /// The stage now running for request `id`, the fraction of the chain done and the fraction of
    /// that stage done (both following the work, see `chain::Progress`).
    Progress { id: u64, stage: String, fraction: f64, stage_fraction: f64 },
    /// Results of request `id`. Results travel as bytes ([`WireResults`]), never as JSON: skipped,
    /// so neither side links a JSON codec of the results for it (issue 27's download sizes).
    #[serde(skip)]
    Done { id: u64, results: Box<Results> },
    /// The results of stages 0–2 of request `id` (no ground yet): stage 3 is being computed. As
    /// bytes, like `Done`.
    #[serde(skip)]
    Partial { id: u64, results: Box<Results> },
    /// Run `index` of the `total` runs of study `id`.
    StudyPoint { id: u64, index: usize, total: usize, point: Box<StudyPoint> },
    /// Study `id` has run every value.
    StudyDone { id: u64 },
    /// One run of uncertainty study `id`; `cached` names the stages the worker's cache served
    /// and `ms` is the run's wall time in the worker.
    UncertaintySample { id: u64, sample: Box<Sample>, cached: Vec<String>, ms: f64 },
    /// The worker has run every run of the last `UncertaintyRuns` request of study `id`.
    UncertaintyRunsDone { id: u64 },
    /// The map on grid `index` of the `total` grids of map request `id`.
    Map { id: u64, index: usize, total: usize, map: Box<crate::ground::map::VibrationMap> },
    /// The wall time of each run of benchmark `id` and each stage's share of it (the chain's
    /// `timing_ms` keys) [ms].
    Bench { id: u64, total_ms: Vec<f64>, stages_ms: BTreeMap<String, Vec<f64>> },
    /// The outcome of mitigation study `id`.
    Mitigation { id: u64, output: Box<crate::study::mitigate::MitigationOutput> },
    /// The chain refused or failed on request `id` (an invalid field, a numerical breakdown).
    Failed { id: u64, error: ChainError },
    /// The worker could not read a request.
    BadRequest { message: String },
    /// The worker hit a bug (a panic); it must be restarted.
    Panic { message: String },
}

/// What a results message from the worker holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum WireKind {
    /// Complete results.
    Complete,
    /// Stages 0–2 only, sent before stage 3 runs.
    Partial,
    /// The complete results less the outputs of stages 0–2, which are those of the `Partial`
    /// message of the same request (sent once, not twice).
    Rest,
}

/// Swaps the outputs after stages 0–2 of `a` and `b`: stage 3's ground, the building, the assessments
/// and where they apply. The one list of them: what a `Rest` message brings, and what the early
/// results of a newer run keep of the last complete ones until it arrives.
pub fn swap_later_stages(a: &mut Results, b: &mut Results) {
    std::mem::swap(&mut a.ground, &mut b.ground);
    std::mem::swap(&mut a.building, &mut b.building);
    std::mem::swap(&mut a.assessment, &mut b.assessment);
    std::mem::swap(&mut a.assessment_free_field, &mut b.assessment_free_field);
    std::mem::swap(&mut a.assessment_at, &mut b.assessment_at);
    std::mem::swap(&mut a.plain_line, &mut b.plain_line);
}

/// Results on the wire from the worker: bincode bytes, prefixed by the request id and the kind. Bincode is an
/// order of magnitude faster than JSON or JS objects for the ~100 000 numbers of a result and keeps
/// non-finite values; it cannot carry the scenario (internally tagged enums), so the scenario stays
/// behind and the app puts back the one it asked for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WireResults {
    pub schema: String,
    pub geometry: Option<GeometryOutput>,
    pub contact: Option<ContactOutput>,
    pub receptance: Option<ReceptanceOutput>,
    pub roughness: Option<RoughnessOutput>,
    pub ground: Option<GroundOutput>,
    pub assessment: Option<Assessment>,
    pub building: Option<crate::building::BuildingOutput>,
    pub assessment_free_field: Option<Assessment>,
    pub plain_line: Option<crate::ground::plain_line::PlainLineOutput>,
    pub assessment_at: String,
    pub timing_ms: BTreeMap<String, f64>,
    pub cached: Vec<String>,
    pub warnings: Vec<Warning>,
    /// The outputs of stages 0–2 left out (`"geometry"`, `"contact"`, `"receptance"`,
    /// `"roughness"`) because they equal the last ones sent: the page puts them back
    /// ([`EarlyStages`]). A soil edit so sends none of them again (1.1 MB of the default scenario's).
    pub unchanged: Vec<String>,
}

/// The outputs of stages 0–2 of the last results message, kept alike by the worker and the page: an
/// output equal to the last one sent is left out of the next message and put back on arrival. Both
/// sides update it on every message that carries stages 0–2 (`Partial`, `Complete`), in order; a new
/// worker and its page start empty.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EarlyStages {
    geometry: Option<GeometryOutput>,
    contact: Option<ContactOutput>,
    receptance: Option<ReceptanceOutput>,
    roughness: Option<RoughnessOutput>,
}

impl EarlyStages {
    /// The worker's side: leaves out of `wire` each output of stages 0–2 equal to the one last sent
    /// (compared by value: a NaN is never equal, so it is sent) and keeps the others.
    pub fn leave_out_unchanged(&mut self, wire: &mut WireResults) {
        let u = &mut wire.unchanged;
        leave_out(&mut self.geometry, &mut wire.geometry, "geometry", u);
        leave_out(&mut self.contact, &mut wire.contact, "contact", u);
        leave_out(&mut self.receptance, &mut wire.receptance, "receptance", u);
        leave_out(&mut self.roughness, &mut wire.roughness, "roughness", u);
    }

    /// The page's side: puts back the outputs `wire` left out and keeps the ones it brings; an output
    /// left out that this side does not hold is an error (the two sides differ: a bug).
    pub fn put_back(&mut self, wire: &mut WireResults) -> Result<(), String> {
        let u = std::mem::take(&mut wire.unchanged);
        put_back(&mut self.geometry, &mut wire.geometry, "geometry", &u)?;
        put_back(&mut self.contact, &mut wire.contact, "contact", &u)?;
        put_back(&mut self.receptance, &mut wire.receptance, "receptance", &u)?;
        put_back(&mut self.roughness, &mut wire.roughness, "roughness", &u)
    }
}

fn leave_out<T: Clone + PartialEq>(last: &mut Option<T>, now: &mut Option<T>, name: &str, unchanged: &mut Vec<String>) {
    if now.is_some() && *now == *last {
        *now = None;
        unchanged.push(name.to_string());
    } else {
        last.clone_from(now);
    }
}

fn put_back<T: Clone>(last: &mut Option<T>, now: &mut Option<T>, name: &str, unchanged: &[String]) -> Result<(), String> {
    if unchanged.iter().any(|n| n == name) {
        *now = Some(last.clone().ok_or_else(|| format!("the worker left out the {name} output, which the page does not hold"))?);
    } else {
        last.clone_from(now);
    }
    Ok(())
}

impl WireResults {
    /// Splits results into what travels and the scenario (which does not).
    pub fn split(r: Results) -> (Self, Scenario) {
        // Exhaustive on purpose: a new field of `Results` must be added here too.
        let Results { schema, scenario, geometry, contact, receptance, roughness, ground, assessment, building, assessment_free_field, plain_line, assessment_at, timing_ms, cached, warnings } = r;
        (WireResults { schema, geometry, contact, receptance, roughness, ground, assessment, building, assessment_free_field, plain_line, assessment_at, timing_ms, cached, warnings, unchanged: Vec::new() }, scenario)
    }

    /// The results again, with the scenario they were computed for.
    pub fn join(self, scenario: Scenario) -> Results {
        // `unchanged` is empty once the page has put the outputs back (EarlyStages::put_back).
        let WireResults { schema, geometry, contact, receptance, roughness, ground, assessment, building, assessment_free_field, plain_line, assessment_at, timing_ms, cached, warnings, unchanged: _ } = self;
        Results { schema, scenario, geometry, contact, receptance, roughness, ground, assessment, building, assessment_free_field, plain_line, assessment_at, timing_ms, cached, warnings }
    }

    /// These results without the outputs of stages 0–2 (for a [`WireKind::Rest`] message).
    pub fn without_early_stages(self) -> Self {
        WireResults { geometry: None, contact: None, receptance: None, roughness: None, ..self }
    }

    /// The complete results from the early results (`Partial`, joined) and this `Rest`: stages 0–2
    /// from the early ones; the ground, the building, the assessments and where they apply, timings,
    /// cache hits and warnings from the rest.
    pub fn complete(self, mut early: Results) -> Results {
        let mut rest = self.join(Scenario::default());
        swap_later_stages(&mut early, &mut rest);
        Results { schema: rest.schema, timing_ms: rest.timing_ms, cached: rest.cached, warnings: rest.warnings, ..early }
    }

    /// `(id, kind, results)` as bytes.
    #[cfg(any(test, target_arch = "wasm32"))]
    pub fn encode(id: u64, kind: WireKind, results: &WireResults) -> Result<Vec<u8>, String> {
        bincode::serialize(&(id, kind, results)).map_err(|e| e.to_string())
    }

    /// The `(id, kind, results)` of bytes from [`WireResults::encode`].
    #[cfg(any(test, target_arch = "wasm32"))]
    pub fn decode(bytes: &[u8]) -> Result<(u64, WireKind, WireResults), String> {
        bincode::deserialize(bytes).map_err(|e| e.to_string())
    }
}

impl Request {
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    pub fn from_json(text: &str) -> Result<Self, String> {
        serde_json::from_str(text).map_err(|e| e.to_string())
    }
}

impl Reply {
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| {
            format!(r#"{{"kind":"bad_request","message":"cannot serialise the reply: {}"}}"#, e.to_string().replace('"', "'"))
        })
    }

    pub fn from_json(text: &str) -> Result<Self, String> {
        serde_json::from_str(text).map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_without_a_scenario_is_the_default_one() {
        // index.html's first request (`{"kind":"run","id":1}`), sent before the app has loaded.
        assert_eq!(Request::from_json(r#"{"kind":"run","id":1}"#).unwrap(), Request::Run { id: 1, scenario: Box::new(Scenario::default()) });
        let mut fast = Scenario::default();
        fast.speed = 30.0;
        let text = Request::Run { id: 2, scenario: Box::new(fast.clone()) }.to_json();
        assert_eq!(Request::from_json(&text).unwrap(), Request::Run { id: 2, scenario: Box::new(fast) });
    }

    #[test]
    fn messages_round_trip() {
        let r = Request::Run { id: 7, scenario: Box::new(Scenario::default()) };
        assert_eq!(Request::from_json(&r.to_json()).unwrap(), r);
        let study = Request::Study { id: 8, base: Box::new(Scenario::default()), path: "speed".into(), values: vec![20.0, 30.0] };
        assert_eq!(Request::from_json(&study.to_json()).unwrap(), study);
        let measures = ["soft_usp", "speed_limit"].map(|k| crate::study::mitigate::parse_measure(k).unwrap()).to_vec();
        let mitigate = Request::Mitigate { id: 11, base: Box::new(Scenario::default()), measures, mode: crate::study::mitigate::Mode::Full, rank_by: "overall_insertion_loss".into() };
        assert_eq!(Request::from_json(&mitigate.to_json()).unwrap(), mitigate);
        let point = crate::study::StudyPoint { value: 20.0, key: Some(Default::default()), level_reference_m_per_s: 1e-9, error: None };
        let mut res = Results::new(Scenario::default());
        res.timing_ms.insert("total".into(), 1.5);
        for m in [
            Reply::Ready,
            Reply::Progress { id: 3, stage: "geometry".into(), fraction: 0.25, stage_fraction: 0.5 },
            Reply::Failed { id: 4, error: ChainError::stage("ground", "diverged") },
            Reply::Panic { message: "boom".into() },
            Reply::StudyPoint { id: 8, index: 0, total: 2, point: Box::new(point) },
            Reply::StudyDone { id: 8 },
            Reply::UncertaintySample {
                id: 9,
                sample: Box::new(Sample {
                    index: 3,
                    inputs: [("speed".to_string(), Drawn::Number(0.1 + 0.2)), ("wheel.profile.kind".to_string(), Drawn::Text("s1002".into()))].into_iter().collect(),
                    key: Some(Default::default()),
                    band_hz: vec![1.0, 1.25],
                    band_db: vec![Some(std::f64::consts::PI), None],
                    level_reference_m_per_s: 1e-9,
                    force_band_hz: vec![2.5],
                    force_band_db: vec![Some(80.5)],
                    roughness_band_m: vec![2.0, 1.6],
                    roughness_band_db: vec![None, Some(-3.25)],
                    roughness_flagged: vec![1],
                    metrics: [("ppv_mm_per_s".to_string(), Some(0.25)), ("din4150_kb_fmax".to_string(), None)].into_iter().collect(),
                    criteria: vec![crate::study::uncertainty::Verdict { standard: "DIN 4150-3".into(), check: "PPV".into(), met: true }],
                    error: None,
                    cached: vec![],
                }),
                cached: vec!["ground_transfer".into()],
                ms: 12.5,
            },
            Reply::UncertaintyRunsDone { id: 9 },
            Reply::Mitigation {
                id: 11,
                output: Box::new(crate::study::mitigate::MitigationOutput {
                    band_hz: vec![10.0, 12.5],
                    baseline_total_db: vec![70.25, 71.5],
                    reference_m_per_s: 1e-9,
                    measures: vec![],
                    rank_by: "fta_lv_max_vdb".into(),
                    ranking: vec![crate::study::mitigate::RankEntry { name: "ubm".into(), reduction: 0.1 + 0.2, unit: "VdB".into() }],
                }),
            },
            Reply::Map { id: 9, index: 0, total: 2, map: Box::default() },
            Reply::Bench { id: 10, total_ms: vec![250.5], stages_ms: [("total".to_string(), vec![249.0])].into_iter().collect() },
        ] {
            assert_eq!(Reply::from_json(&m.to_json()).unwrap(), m);
        }
        // Results travel as bytes only: as JSON they are refused, not half-written.
        for m in [Reply::Partial { id: 3, results: Box::new(res.clone()) }, Reply::Done { id: 3, results: Box::new(res) }] {
            assert!(m.to_json().starts_with(r#"{"kind":"bad_request""#), "{}", m.to_json());
        }
        assert!(Reply::from_json(r#"{"kind":"done","id":3,"results":{}}"#).is_err());
        assert!(Request::from_json("{").is_err());
        // A request's bad scenario is named by its field, as an upload's is.
        let e = Request::from_json(r#"{"kind":"run","id":1,"scenario":{"speed":"fast"}}"#).unwrap_err();
        assert!(e.starts_with("speed: "), "{e}");
        // Drawn values travel exactly (the worker must run the CLI's values to the last bit).
        let runs = Request::UncertaintyRuns { id: 9, base: Box::new(Scenario::default()), runs: vec![(0, vec![("speed".into(), Drawn::Number(22.222222222222225)), ("x".into(), Drawn::Number(1e-300 / 3.0))])] };
        assert_eq!(Request::from_json(&runs.to_json()).unwrap(), runs);
        let grid = crate::ground::map::MapGrid::default_for(&Scenario::default());
        let map = Request::Map { id: 9, scenario: Box::new(Scenario::default()), grids: vec![grid], metric: Some("ppv_mm_per_s".into()), stop_url: Some("blob:http://localhost/1".into()) };
        assert_eq!(Request::from_json(&map.to_json()).unwrap(), map);
        let bench = Request::Bench { id: 10, runs: 7, vehicles: 20, plain_line: true, building: Some(crate::scenario::BuildingMethod::Physical) };
        assert_eq!(Request::from_json(&bench.to_json()).unwrap(), bench);
        // What scripts/bench-web.mjs sends.
        assert_eq!(Request::from_json(r#"{"kind":"bench","id":10,"runs":7}"#).unwrap(), Request::Bench { id: 10, runs: 7, vehicles: 0, plain_line: false, building: None });
        assert_eq!(Request::from_json(r#"{"kind":"bench","id":10,"runs":7,"vehicles":20}"#).unwrap(), Request::Bench { id: 10, runs: 7, vehicles: 20, plain_line: false, building: None });
    }

    /// A real map travels as JSON unchanged (its levels are finite: JSON has no NaN).
    #[test]
    fn a_map_travels_as_json() {
        let s = Scenario::default();
        let grid = crate::ground::map::MapGrid::with_receiver(vec![-10.0, 10.0], vec![-30.0, 8.0], &s);
        let (_, map) = crate::chain::Chain::default().run_map_metric(&s, &grid, Some("iso2631_mtvv_m_per_s2"), &mut |_| {}).unwrap();
        assert!(map.metric.as_ref().is_some_and(|m| m.values.iter().flatten().all(|v| v.is_finite())));
        assert!(map.levels_db.iter().flatten().chain(map.band_levels_db.iter().flatten().flatten()).all(|v| v.is_finite()));
        let reply = Reply::Map { id: 1, index: 0, total: 1, map: Box::new(map) };
        assert_eq!(Reply::from_json(&reply.to_json()).unwrap(), reply);
    }

    #[test]
    fn results_travel_as_bytes_with_non_finite_values() {
        let mut r = crate::plots::tests::synthetic(1.0);
        if let Some(g) = r.ground.as_mut() {
            g.total_db[0] = f64::NAN;
            g.dynamic_db[1] = f64::NEG_INFINITY;
        }
        r.warn("ground", "a caveat");
        r.timing_ms.insert("total".into(), 3.0);
        let (wire, scenario) = WireResults::split(r.clone());
        let bytes = WireResults::encode(42, WireKind::Complete, &wire).unwrap();
        let (id, kind, back) = WireResults::decode(&bytes).unwrap();
        assert_eq!((id, kind), (42, WireKind::Complete));
        let back = back.join(scenario);
        let g = back.ground.as_ref().unwrap();
        assert!(g.total_db[0].is_nan() && g.dynamic_db[1] == f64::NEG_INFINITY);
        assert_eq!(back.contact, r.contact);
        assert_eq!(back.warnings, r.warnings);
        assert!(WireResults::decode(&bytes[..bytes.len() / 2]).is_err());
    }

    #[test]
    fn the_chains_own_results_travel_as_bytes() {
        let r = crate::chain::Chain::default().run(&Scenario::default(), &mut |_| {}).unwrap();
        let (wire, scenario) = WireResults::split(r.clone());
        let (_, _, back) = WireResults::decode(&WireResults::encode(1, WireKind::Complete, &wire).unwrap()).unwrap();
        let back = back.join(scenario);
        // Compare through JSON so that NaN == NaN.
        assert_eq!(serde_json::to_string(&back).unwrap(), serde_json::to_string(&r).unwrap());
    }

    /// What the worker sends for a run with early results — Partial (stages 0–2), then Rest (the
    /// ground, the building and the bookkeeping) — joins into exactly the complete results, with
    /// and without a building at the receiver.
    #[test]
    fn partial_then_rest_joins_into_the_complete_results() {
        let house = |mut s: Scenario| {
            s.receiver.building = Some((crate::building::presets::BUILDING_PRESETS[1].building)());
            s
        };
        let preset = |k: &str| crate::scenario::presets::find(k).unwrap_or_else(|| panic!("preset {k}")).scenario();
        // The plain line's table indoors and at the ground (`metrics_free_field`) crosses too.
        let plain = preset("plain-line-iso3095");
        for s in [Scenario::default(), house(Scenario::default()), plain.clone(), house(plain), preset("wheel-flat-50mm-80kmh")] {
            partial_then_rest(&s);
        }
    }

    fn partial_then_rest(s: &Scenario) {
        let mut partial = None;
        let r = crate::chain::Chain::default().run_with(s, &mut |_| {}, &mut |p| partial = Some(p.clone())).unwrap();
        assert_eq!(r.building.is_some(), s.receiver.building.is_some());
        let (early, scenario) = WireResults::split(partial.unwrap());
        let (id, kind, early) = WireResults::decode(&WireResults::encode(5, WireKind::Partial, &early).unwrap()).unwrap();
        assert_eq!((id, kind), (5, WireKind::Partial));
        let early = early.join(scenario.clone());
        assert!(early.ground.is_none() && early.roughness.is_some());
        let (rest, _) = WireResults::split(r.clone());
        let rest_bytes = WireResults::encode(5, WireKind::Rest, &rest.clone().without_early_stages()).unwrap();
        // The floor's history (with a building) makes the rest larger, never the whole.
        let factor = if s.receiver.building.is_some() { 1 } else { 2 };
        assert!(rest_bytes.len() * factor < WireResults::encode(5, WireKind::Complete, &rest).unwrap().len(), "the rest is the smaller part");
        let (_, kind, rest) = WireResults::decode(&rest_bytes).unwrap();
        assert_eq!(kind, WireKind::Rest);
        let back = rest.complete(early);
        assert_eq!(serde_json::to_string(&back).unwrap(), serde_json::to_string(&r).unwrap());
    }

    /// Edits through the two sides' [`EarlyStages`]: each message, with the outputs of stages 0–2
    /// that equal the last ones left out, joins into exactly the chain's results; a soil edit leaves
    /// out all four, a speed edit the geometry and the receptance.
    #[test]
    fn unchanged_early_stages_are_left_out_and_put_back() {
        let (mut worker, mut page) = (EarlyStages::default(), EarlyStages::default());
        let mut chain = crate::chain::Chain::default();
        let base = Scenario::default();
        let speed = base.with_field("speed", "30").unwrap();
        let soil = speed.with_field("soil[0].shear_wave_speed", "170").unwrap();
        let expect: [&[&str]; 4] = [&[], &["geometry", "receptance"], &["geometry", "contact", "receptance", "roughness"], &["geometry", "contact", "receptance", "roughness"]];
        for (s, left_out) in [&base, &speed, &soil, &soil].into_iter().zip(expect) {
            let mut early = None;
            let r = chain.run_with(s, &mut |_| {}, &mut |p| early = Some(p.clone())).unwrap();
            let (mut wire, scenario) = WireResults::split(early.unwrap());
            let full = WireResults::encode(1, WireKind::Partial, &wire).unwrap().len();
            worker.leave_out_unchanged(&mut wire);
            assert_eq!(wire.unchanged, left_out);
            let bytes = WireResults::encode(1, WireKind::Partial, &wire).unwrap();
            assert!(left_out.is_empty() == (bytes.len() == full), "{} of {full} bytes", bytes.len());
            let (_, _, mut back) = WireResults::decode(&bytes).unwrap();
            page.put_back(&mut back).unwrap();
            assert_eq!(page, worker);
            let (rest, _) = WireResults::split(r.clone());
            let joined = rest.without_early_stages().complete(back.join(scenario));
            assert_eq!(serde_json::to_string(&joined).unwrap(), serde_json::to_string(&r).unwrap());
        }
        // A page that does not hold what the worker left out says so.
        let (mut wire, _) = WireResults::split(Results::new(Scenario::default()));
        wire.unchanged = vec!["contact".into()];
        assert!(EarlyStages::default().put_back(&mut wire).unwrap_err().contains("contact"));
    }
}
