//! `crossvib._crossvib`: the native half of the Python package `crossvib` (crates/python/crossvib/
//! is the other half). Scenarios and outputs cross as JSON text, the library's own serialisation,
//! so that every output is byte for byte what the CLI writes; a run's [`Results`] stays in Rust
//! until Python asks for a part of it. The interpreter lock is released while the chain runs.

use crossvib::chain::Chain;
use crossvib::error::{ChainError, FieldError};
use crossvib::results::Results;
use crossvib::scenario::{presets as catalogue, Scenario};
use crossvib::study::sensitivity::Method;
use crossvib::study::uncertainty::{self as unc, Input, Sample, Study};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

create_exception!(_crossvib, ScenarioError, PyValueError, "A refused input: its args[0] is the list of `path: reason` lines.");

fn refused(lines: Vec<String>) -> PyErr {
    ScenarioError::new_err((lines,))
}

fn lines(errors: &[FieldError]) -> Vec<String> {
    errors.iter().map(ToString::to_string).collect()
}

fn chain_error(e: ChainError) -> PyErr {
    match e {
        ChainError::Invalid(e) => refused(lines(&e)),
        e => PyRuntimeError::new_err(e.to_string()),
    }
}

fn json<T: serde::Serialize>(value: &T) -> PyResult<String> {
    serde_json::to_string(value).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// A scenario's JSON text, validated as `crossvib validate` validates a file.
fn scenario(text: &str) -> PyResult<Scenario> {
    Scenario::parse_valid(text).map_err(|e| refused(lines(&e)))
}

/// The default scenario (the seed paper's reference case) as JSON.
#[pyfunction]
fn defaults() -> PyResult<String> {
    json(&Scenario::default())
}

/// The preset ids.
#[pyfunction]
fn presets() -> Vec<String> {
    catalogue::all().iter().map(|p| p.id.clone()).collect()
}

/// The building presets (`receiver.building`, the CLI's `--building KEY`) as (key, description, building JSON).
#[pyfunction]
fn building_presets() -> PyResult<Vec<(String, String, String)>> {
    crossvib::building::presets::BUILDING_PRESETS.iter().map(|p| Ok((p.key.to_string(), p.description.to_string(), json(&(p.building)())?))).collect()
}

/// A preset's scenario as JSON; an unknown id is refused as `preset: reason`.
#[pyfunction]
fn preset(id: &str) -> PyResult<String> {
    match catalogue::find(id) {
        Some(p) => json(&p.scenario()),
        None => Err(refused(vec![catalogue::unknown(id)])),
    }
}

/// Every problem of a scenario's JSON text as `path: reason` lines (empty: valid).
#[pyfunction]
fn validate(text: &str) -> Vec<String> {
    Scenario::parse_valid(text).err().map(|e| lines(&e)).unwrap_or_default()
}

/// The output of one run of the chain.
#[pyclass(module = "crossvib._crossvib", name = "Results", frozen)]
struct PyResults(Results);

#[pymethods]
impl PyResults {
    /// The whole Results JSON (what `crossvib run` writes).
    fn to_json(&self) -> PyResult<String> {
        json(&self.0)
    }

    /// One top-level part of the Results JSON (e.g. `ground`), `null` when absent.
    fn section_json(&self, name: &str) -> PyResult<String> {
        let r = &self.0;
        match name {
            "schema" => json(&r.schema),
            "scenario" => json(&r.scenario),
            "geometry" => json(&r.geometry),
            "contact" => json(&r.contact),
            "receptance" => json(&r.receptance),
            "roughness" => json(&r.roughness),
            "ground" => json(&r.ground),
            "assessment" => json(&r.assessment),
            "timing_ms" => json(&r.timing_ms),
            "cached" => json(&r.cached),
            "warnings" => json(&r.warnings),
            "key_numbers" => json(&r.key_numbers()),
            _ => Err(PyValueError::new_err(format!("{name}: not a part of the Results"))),
        }
    }

    /// A Results JSON text back into Results (pickling, files from `crossvib run -o`).
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        serde_json::from_str(text).map(PyResults).map_err(|e| PyValueError::new_err(format!("not a readable Results JSON: {e}")))
    }

    /// The assessment of this run's receiver time history, as `crossvib assess --json` gives it.
    fn assess_json(&self) -> PyResult<String> {
        let r = &self.0;
        let fields = r.scenario.field_errors();
        if !fields.is_empty() {
            return Err(refused(fields.iter().map(|e| format!("scenario.{e}")).collect()));
        }
        let Some(history) = r.ground.as_ref().and_then(|g| g.time_history.as_ref()) else {
            return Err(refused(vec!["ground.time_history: is null: no receiver time history to assess".into()]));
        };
        let a = crossvib::assessment::assess(history, &r.scenario.assessment).map_err(|e| refused(vec![format!("ground.time_history: {e}")]))?;
        json(&a)
    }
}

/// The whole chain on a scenario's JSON text; the lock is released while it runs.
#[pyfunction]
fn run(py: Python<'_>, text: &str) -> PyResult<PyResults> {
    let s = scenario(text)?;
    py.allow_threads(|| Chain::default().run(&s, &mut |_| {})).map(PyResults).map_err(chain_error)
}

/// One run per value of a field, through one chain (unchanged stages come from its cache). Every
/// value is checked before anything runs (`PATH=V: path: reason`).
#[pyfunction]
fn sweep(py: Python<'_>, text: &str, path: &str, values: Vec<String>) -> PyResult<Vec<PyResults>> {
    let base = scenario(text)?;
    let runs = crossvib::study::sweep_scenarios(&base, path, &values).map_err(refused)?;
    let ran = py.allow_threads(|| {
        let mut chain = Chain::default();
        runs.iter().map(|(_, s)| chain.run(s, &mut |_| {})).collect::<Result<Vec<_>, _>>()
    });
    Ok(ran.map_err(chain_error)?.into_iter().map(PyResults).collect())
}

/// Several scenarios' JSON texts on `threads` threads, in order (a refused one is refused whole
/// before anything runs, its lines prefixed `[i]`).
#[pyfunction]
fn run_many(py: Python<'_>, texts: Vec<String>, threads: usize) -> PyResult<Vec<PyResults>> {
    let mut problems = Vec::new();
    let mut scenarios = Vec::new();
    for (i, t) in texts.iter().enumerate() {
        match Scenario::parse_valid(t) {
            Ok(s) => scenarios.push(s),
            Err(e) => problems.extend(e.iter().map(|e| format!("[{i}].{e}"))),
        }
    }
    if !problems.is_empty() {
        return Err(refused(problems));
    }
    let ran = py.allow_threads(|| run_each(&scenarios, threads.max(1)));
    ran.into_iter().map(|r| r.map(PyResults).map_err(chain_error)).collect()
}

/// Every scenario through the chain on `threads` threads (one chain each, taking the next scenario
/// when done), the results in the scenarios' order.
fn run_each(scenarios: &[Scenario], threads: usize) -> Vec<Result<Results, ChainError>> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Mutex;
    let next = AtomicUsize::new(0);
    let out: Vec<Mutex<Option<Result<Results, ChainError>>>> = scenarios.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        for _ in 0..threads.min(scenarios.len()) {
            scope.spawn(|| {
                let mut chain = Chain::default();
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(s) = scenarios.get(i) else { break };
                    let r = chain.run(s, &mut |_| {});
                    *out[i].lock().unwrap_or_else(|e| e.into_inner()) = Some(r);
                }
            });
        }
    });
    out.into_iter()
        .map(|m| m.into_inner().unwrap_or_else(|e| e.into_inner()).unwrap_or_else(|| Err(ChainError::Stage { stage: "run".into(), message: "not run".into() })))
        .collect()
}

/// `crossvib map`'s JSON: the levels on a plan-view grid of receivers (`None`: the CLI's
/// defaults), a band [Hz], a limit [dB] and a metric's key as its options take them.
#[pyfunction]
#[pyo3(signature = (text, x_m=None, y_m=None, band_hz=None, limit_db=None, metric=None))]
fn map(py: Python<'_>, text: &str, x_m: Option<Vec<f64>>, y_m: Option<Vec<f64>>, band_hz: Option<f64>, limit_db: Option<f64>, metric: Option<String>) -> PyResult<String> {
    use crossvib::study::map::{report, MapError, MapRequest};
    let s = scenario(text)?;
    // What the CLI's number parsing refuses before the grid is made (a NaN would drop out of it).
    let mut problems = Vec::new();
    for (path, values) in [("map.x", &x_m), ("map.y", &y_m)] {
        if let Some(v) = values.iter().flatten().find(|v| !v.is_finite()) {
            problems.push(format!("{path}: {v} is not a finite number"));
        }
    }
    for (flag, value) in [("--band", band_hz), ("--limit", limit_db)] {
        if let Some(v) = value.filter(|v| !v.is_finite()) {
            problems.push(format!("{flag}: `{v}` is not a number"));
        }
    }
    if !problems.is_empty() {
        return Err(refused(problems));
    }
    let request = MapRequest { x_m, y_m, band_hz, limit_db, metric };
    let (out, _) = py.allow_threads(|| report(&mut Chain::default(), &s, &request)).map_err(|e| match e {
        MapError::Chain(e) => chain_error(e),
        MapError::Band(why) => refused(vec![format!("--band: {why}")]),
    })?;
    json(&out)
}

/// A study's inputs (`PATH=DIST` each), budget, seed and method checked on the base scenario as
/// `crossvib uncertainty` checks its arguments: (study JSON, plan JSON, runs of its design).
#[pyfunction]
fn study(text: &str, vary: Vec<String>, samples: usize, seed: u64, method: &str) -> PyResult<(String, String, usize)> {
    let base = scenario(text)?;
    let mut problems = Vec::new();
    let mut inputs = Vec::new();
    for v in &vary {
        match Input::parse(v) {
            Ok(input) => inputs.push(input),
            Err(e) => problems.push(format!("--vary: {e}")),
        }
    }
    let method = Method::parse(method).unwrap_or_else(|e| {
        problems.push(format!("--method: {e}"));
        Method::Auto
    });
    if inputs.is_empty() && problems.is_empty() {
        problems.push("--vary: at least one PATH=DIST is required (e.g. {\"wheel.lateral_offset\": \"uniform:-0.005:0.005\"})".into());
    }
    if !problems.is_empty() {
        return Err(refused(problems));
    }
    let study = Study { inputs, samples, seed, method };
    let problems = study.check(&base);
    if !problems.is_empty() {
        return Err(refused(problems));
    }
    let plan = study.plan().map_err(|e| refused(vec![format!("--samples: {e}")]))?;
    let design = study.design().map_err(|e| refused(vec![format!("--samples: {e}")]))?;
    Ok((json(&study)?, json(&plan)?, design.runs()))
}

fn parse_study(text: &str, study: &str) -> PyResult<(Scenario, Study)> {
    let study: Study = serde_json::from_str(study).map_err(|e| PyValueError::new_err(format!("study: {e}")))?;
    Ok((scenario(text)?, study))
}

/// Runs `start..stop` of a study's design on `threads` threads: each sample's JSON line (as a
/// shard file holds it), in index order. The lock is released while they run.
#[pyfunction]
fn study_samples(py: Python<'_>, text: &str, study: &str, start: usize, stop: usize, threads: usize) -> PyResult<Vec<String>> {
    let (base, study) = parse_study(text, study)?;
    let design = study.design().map_err(|e| refused(vec![format!("--samples: {e}")]))?;
    if start > stop || stop > design.runs() {
        return Err(PyValueError::new_err(format!("runs {start}..{stop} are not in the design ({} runs)", design.runs())));
    }
    let ran = py.allow_threads(|| unc::run_parallel(&base, &study, &design, start..stop, threads, &|_| {})).map_err(PyRuntimeError::new_err)?;
    ran.iter().map(json).collect()
}

/// The study's output JSON (what `crossvib uncertainty` writes) from every sample's JSON line, in
/// any order; each run of the design must be there exactly once.
#[pyfunction]
fn study_summarise(py: Python<'_>, text: &str, study: &str, samples: Vec<String>) -> PyResult<String> {
    let (base, study) = parse_study(text, study)?;
    let runs = study.design().map_err(|e| refused(vec![format!("--samples: {e}")]))?.runs();
    let mut parsed: Vec<Sample> = samples.iter().map(|l| serde_json::from_str(l)).collect::<Result<_, _>>().map_err(|e| PyValueError::new_err(format!("not a sample: {e}")))?;
    parsed.sort_by_key(|s| s.index);
    let indices: Vec<usize> = parsed.iter().map(|s| s.index).collect();
    if indices != (0..runs).collect::<Vec<_>>() {
        return Err(PyValueError::new_err(format!("{} samples for a design of {runs} runs: each run must be there once", parsed.len())));
    }
    let out = py.allow_threads(|| unc::summarise(&base, &study, parsed)).map_err(PyRuntimeError::new_err)?;
    json(&out)
}

/// The measure presets (`crossvib mitigate --list`) as (key, label, description).
#[pyfunction]
fn measure_presets() -> Vec<(String, String, String)> {
    crossvib::study::mitigate::PRESETS.iter().map(|p| (p.key.to_string(), p.label.to_string(), p.description.to_string())).collect()
}

/// `crossvib mitigate`'s JSON: each measure (a preset key or `path=value[,path=value..]`) against
/// the scenario as baseline, in `mode` (`fast` or `full`), ranked by `rank_by`. Every measure is
/// checked before anything runs, as the CLI checks its `--measure` arguments.
#[pyfunction]
#[pyo3(signature = (text, measures, mode="fast", rank_by="fta_lv_max_vdb"))]
fn mitigate(py: Python<'_>, text: &str, measures: Vec<String>, mode: &str, rank_by: &str) -> PyResult<String> {
    use crossvib::study::mitigate::{self as mit, Mode};
    let base = scenario(text)?;
    let mut problems = Vec::new();
    let mode = match mode {
        "fast" => Mode::Fast,
        "full" => Mode::Full,
        other => {
            problems.push(format!("--mode: `{other}` is neither fast nor full"));
            Mode::Fast
        }
    };
    if measures.is_empty() {
        problems.push("--measure: name at least one measure (crossvib.measure_presets() lists the presets)".into());
    }
    let mut parsed = Vec::new();
    for m in &measures {
        match mit::parse_measure(m).and_then(|x| x.apply(&base).map(|_| x)) {
            Ok(x) => parsed.push(x),
            Err(e) => problems.push(format!("--measure {}: {e}", m.trim())),
        }
    }
    if !problems.is_empty() {
        return Err(refused(problems));
    }
    let out = py.allow_threads(|| mit::run(&mut Chain::default(), &base, &parsed, mode, rank_by)).map_err(|e| match e {
        ChainError::Stage { stage, message } if stage == "mitigation" && message.starts_with("rank_by") => refused(vec![format!("--rank-by: {}", message.trim_start_matches("rank_by: "))]),
        e => chain_error(e),
    })?;
    json(&out)
}

#[pymodule]
fn _crossvib(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add_class::<PyResults>()?;
    m.add_function(wrap_pyfunction!(defaults, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(building_presets, m)?)?;
    m.add_function(wrap_pyfunction!(preset, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(run_many, m)?)?;
    m.add_function(wrap_pyfunction!(map, m)?)?;
    m.add_function(wrap_pyfunction!(measure_presets, m)?)?;
    m.add_function(wrap_pyfunction!(mitigate, m)?)?;
    m.add_function(wrap_pyfunction!(study, m)?)?;
    m.add_function(wrap_pyfunction!(study_samples, m)?)?;
    m.add_function(wrap_pyfunction!(study_summarise, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
