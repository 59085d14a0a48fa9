//! Uncertainty studies: several scenario fields drawn from distributions, the chain run on each
//! draw, and the spread of the results as percentiles with a ranking of the inputs.
//!
//! A [`Study`] names the inputs (a field path as in `Scenario::with_field` and a [`Distribution`]),
//! the number of runs, the seed and the [`Method`]. Its [`Design`] gives the points in probability
//! space; run `i` of the design is [`Study::scenario`] `i`, computed by [`run_sample`] through a
//! cached chain (a sample that changes only the geometry reuses stage 2's receptances and stage 3's
//! transfer functions). [`summarise`] turns every run's [`Sample`] into the [`UncertaintyOutput`]:
//! per-band, per-key-number and per-assessment-metric P5, P50, P95 and mean (type-7 percentiles,
//! [`super::sampling::quantile_type7`]) with their standard errors, for each criterion of the
//! assessment the probability that it is not met with a Wilson interval ([`Exceedance`]), and the
//! sensitivity indices with their intervals. What a study will run is known before it runs
//! ([`Study::plan`]). Samples are independent, so
//! they can run on threads ([`run_parallel`]), in a pool of Web Workers, or in shards on several
//! machines, and [`summarise`] gives the same output from any such split.

use super::sampling::{quantile_type7, Distribution, Drawn};
use super::sensitivity::{Design, Indices, InputIndex, Method, Plan};
use crate::chain::Chain;
use crate::results::{KeyNumbers, Results};
use crate::scenario::Scenario;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub const SCHEMA: &str = "crossvib-uncertainty/1";
pub const SHARD_SCHEMA: &str = "crossvib-uncertainty-shard/1";
/// The most runs one study may ask for (at ~0.2 s a full run, about an hour on one core).
pub const MAX_SAMPLES: usize = 20_000;
/// The most inputs one study may vary.
pub const MAX_INPUTS: usize = 16;
/// The percentiles reported.
pub const PERCENTILES: [f64; 3] = [0.05, 0.5, 0.95];
pub const PERCENTILE_ESTIMATOR: &str =
    "type 7 (Hyndman & Fan 1996): linear interpolation between order statistics at h = (n − 1) p, as R and NumPy by default";

/// One varied input: a field path (as `crossvib sweep` takes it) and its distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Input {
    pub path: String,
    pub distribution: Distribution,
}

impl Input {
    /// `PATH=DIST`, e.g. `wheel.lateral_offset=uniform:-0.005:0.005`.
    pub fn parse(text: &str) -> Result<Input, String> {
        let (path, dist) = text.split_once('=').ok_or("expected PATH=DIST (e.g. speed=normal:22.2:1)")?;
        let path = path.trim();
        if path.is_empty() {
            return Err("no field path before `=`".into());
        }
        Ok(Input { path: path.to_string(), distribution: Distribution::parse(dist).map_err(|e| format!("{path}: {e}"))? })
    }
}

/// What to vary, how many runs, from which seed, and how to sample and rank.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Study {
    pub inputs: Vec<Input>,
    /// The run budget; the design uses at most this many (Sobol: a multiple of k + 2).
    pub samples: usize,
    pub seed: u64,
    pub method: Method,
}

impl Study {
    /// Every problem of the study on `base`, as `path: reason` lines (empty when it can run): the
    /// budget, the inputs, and each input's central and extreme values set on the base scenario.
    pub fn check(&self, base: &Scenario) -> Vec<String> {
        let mut problems = Vec::new();
        if self.inputs.is_empty() {
            problems.push("--vary: no inputs to vary".to_string());
        }
        if self.inputs.len() > MAX_INPUTS {
            problems.push(format!("--vary: at most {MAX_INPUTS} inputs ({} given)", self.inputs.len()));
        }
        if self.samples == 0 || self.samples > MAX_SAMPLES {
            problems.push(format!("--samples: {} is outside 1..={MAX_SAMPLES}", self.samples));
        }
        for (i, input) in self.inputs.iter().enumerate() {
            if self.inputs[..i].iter().any(|o| o.path == input.path) {
                problems.push(format!("{}: varied twice", input.path));
                continue;
            }
            if let Err(e) = input.distribution.check() {
                problems.push(format!("{}: {e}", input.path));
                continue;
            }
            let probes: Vec<Drawn> = match &input.distribution {
                Distribution::Uniform { low, high } => vec![Drawn::Number(*low), Drawn::Number(*high)],
                Distribution::Normal { mean, .. } => vec![Drawn::Number(*mean)],
                Distribution::Lognormal { median, .. } => vec![Drawn::Number(*median)],
                Distribution::Choice { values } => values.iter().map(|v| Drawn::Text(v.clone())).collect(),
            };
            for v in probes {
                if let Err(e) = base.with_field(&input.path, &v.field_text()) {
                    problems.extend(e.iter().map(|e| format!("{e} (value {} of {})", v.field_text(), input.distribution)));
                    break;
                }
            }
        }
        if problems.is_empty() {
            if let Err(e) = self.design() {
                problems.push(format!("--samples: {e}"));
            }
        }
        problems
    }

    /// What the study will run (method, base rows, runs, and why), without drawing the design.
    pub fn plan(&self) -> Result<Plan, String> {
        if self.samples > MAX_SAMPLES {
            return Err(format!("at most {MAX_SAMPLES} samples"));
        }
        super::sensitivity::plan(self.method, self.samples, self.inputs.len())
    }

    /// The sampling design (the same for the same study, on every platform).
    pub fn design(&self) -> Result<Design, String> {
        if self.samples > MAX_SAMPLES {
            return Err(format!("at most {MAX_SAMPLES} samples"));
        }
        Design::new(self.method, self.samples, self.inputs.len(), self.seed)
    }

    /// The values drawn for run `index` of `design`, in the order of the inputs.
    pub fn drawn(&self, design: &Design, index: usize) -> Result<Vec<(String, Drawn)>, String> {
        let u = design.points.get(index).ok_or_else(|| format!("run {index} is not in the design ({} runs)", design.runs()))?;
        Ok(self.inputs.iter().zip(u).map(|(input, &p)| (input.path.clone(), input.distribution.quantile(p))).collect())
    }

    /// The drawn values and the scenario of run `index` of `design`.
    pub fn scenario(&self, base: &Scenario, design: &Design, index: usize) -> Result<(BTreeMap<String, Drawn>, Scenario), String> {
        let drawn = self.drawn(design, index)?;
        let s = apply(base, &drawn)?;
        Ok((drawn.into_iter().collect(), s))
    }
}

/// `base` with each drawn value set on its field, in order (what every run of a study runs, on
/// whichever thread, worker or machine).
pub fn apply(base: &Scenario, drawn: &[(String, Drawn)]) -> Result<Scenario, String> {
    let mut s = base.clone();
    for (path, v) in drawn {
        s = s.with_field(path, &v.field_text()).map_err(|e| e.iter().map(ToString::to_string).collect::<Vec<_>>().join("; "))?;
    }
    Ok(s)
}

/// One run of a study: what was drawn and what came out (or why it did not run).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Sample {
    pub index: usize,
    pub inputs: BTreeMap<String, Drawn>,
    pub key: Option<KeyNumbers>,
    /// Centre frequencies [Hz] and total ground velocity levels [dB re `level_reference_m_per_s`]
    /// (`null` where a band has no finite level).
    pub band_hz: Vec<f64>,
    pub band_db: Vec<Option<f64>>,
    pub level_reference_m_per_s: f64,
    /// The dynamic contact force on the crossing rail per one-third-octave band ([`force_bands`]):
    /// centres [Hz] and levels [dB re 1 N].
    #[serde(default)]
    pub force_band_hz: Vec<f64>,
    #[serde(default)]
    pub force_band_db: Vec<Option<f64>>,
    /// The equivalent roughness per one-third-octave wavelength band ([`roughness_bands`]):
    /// centres [m] (long wavelengths first), levels [dB re 1 µm], and the places in these lists
    /// of the bands stage 2 flagged as unreliable.
    #[serde(default)]
    pub roughness_band_m: Vec<f64>,
    #[serde(default)]
    pub roughness_band_db: Vec<Option<f64>>,
    #[serde(default)]
    pub roughness_flagged: Vec<usize>,
    /// The assessment's metrics (key as in `crate::assessment::METRICS` → value in its unit;
    /// `null` where not finite), empty when the run has no assessment.
    #[serde(default)]
    pub metrics: BTreeMap<String, Option<f64>>,
    /// The assessment's criteria, in its order: met or not.
    #[serde(default)]
    pub criteria: Vec<Verdict>,
    pub error: Option<String>,
    /// The stages this run served from its chain's cache (depends on which runs shared the chain,
    /// so it is not part of the study's output).
    #[serde(skip)]
    pub cached: Vec<String>,
}

/// One criterion of one run's assessment (`crate::assessment::Criterion`): which, and whether met.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    pub standard: String,
    pub check: String,
    pub met: bool,
}

/// Runs sample `index` of the study through `chain`.
pub fn run_sample(chain: &mut Chain, base: &Scenario, study: &Study, design: &Design, index: usize) -> Sample {
    match study.drawn(design, index) {
        Ok(drawn) => run_drawn(chain, base, index, &drawn),
        Err(e) => Sample { error: Some(e), ..Sample::empty(index) },
    }
}

impl Sample {
    fn empty(index: usize) -> Sample {
        Sample { index, ..Sample::default() }
    }
}

/// The one-third-octave bands of the dynamic contact force F_N,1 on the crossing rail (stage 2's
/// force spectrum): centres [Hz] and levels L_F = 10 log10(E_band / (T · (1 N)²)) [dB re 1 N] with
/// E_band = 2 ∫_band |F_N,1|² df and T stage 2's averaging time (`null` for a band without energy).
/// The bands are those lying whole between `numerics.roughness.min_frequency` (and 1.5 Δf) and the
/// top of the spectrum: the frequencies of the equivalent-roughness bands. Empty without stage 2.
pub fn force_bands(r: &Results) -> (Vec<f64>, Vec<Option<f64>>) {
    use crate::signal::levels::{band_energy, level_db, FORCE_REFERENCE};
    let Some(rough) = r.roughness.as_ref().filter(|g| g.force_spectrum_n_s.len() >= 2 && g.f_hz.len() == g.force_spectrum_n_s.len()) else {
        return (vec![], vec![]);
    };
    let spec = crate::signal::fft::Spectrum { df: rough.f_hz[1] - rough.f_hz[0], values: rough.force_spectrum_n_s.clone() };
    let top = (spec.values.len() - 1) as f64 * spec.df;
    let low = r.scenario.numerics.roughness.min_frequency.max(1.5 * spec.df);
    if !(spec.df > 0.0 && rough.averaging_time_s > 0.0 && top > low) {
        return (vec![], vec![]);
    }
    crate::signal::third_octave_bands(low, top)
        .into_iter()
        .filter(|b| b.lower >= low * (1.0 - 1e-9) && b.upper <= top * (1.0 + 1e-9))
        .map(|b| {
            let l = level_db(band_energy(&spec, &b), rough.averaging_time_s, FORCE_REFERENCE);
            (b.centre, l.is_finite().then_some(l))
        })
        .unzip()
}

/// Stage 2's equivalent roughness per one-third-octave wavelength band: centres [m] (long
/// wavelengths first), levels [dB re 1 µm] (`null` at the floor, a band without energy), and the
/// places of the flagged bands. Empty without stage 2.
pub fn roughness_bands(r: &Results) -> (Vec<f64>, Vec<Option<f64>>, Vec<usize>) {
    let Some(rough) = &r.roughness else { return (vec![], vec![], vec![]) };
    let floor = crate::roughness::LEVEL_FLOOR_DB + 1.0;
    let levels = rough.band_level_db_re_1um.iter().map(|&l| (l.is_finite() && l > floor).then_some(l)).collect();
    let flagged = rough.band_flagged.iter().enumerate().filter(|(_, f)| **f).map(|(k, _)| k).collect();
    (rough.band_wavelength_m.clone(), levels, flagged)
}

/// Runs sample `index`, whose inputs were drawn as `drawn` ([`Study::drawn`]), through `chain`:
/// what a worker of the app's pool does with the values the main thread drew.
pub fn run_drawn(chain: &mut Chain, base: &Scenario, index: usize, drawn: &[(String, Drawn)]) -> Sample {
    let mut sample = Sample { inputs: drawn.iter().cloned().collect(), ..Sample::empty(index) };
    let s = match apply(base, drawn) {
        Ok(s) => s,
        Err(e) => {
            sample.error = Some(e);
            return sample;
        }
    };
    match chain.run(&s, &mut |_| {}) {
        Ok(r) => {
            sample.key = Some(r.key_numbers());
            if let Some(g) = &r.ground {
                sample.band_hz = g.band_hz.clone();
                sample.band_db = g.total_db.iter().map(|l| l.is_finite().then_some(*l)).collect();
                sample.level_reference_m_per_s = g.reference_m_per_s;
            }
            (sample.force_band_hz, sample.force_band_db) = force_bands(&r);
            (sample.roughness_band_m, sample.roughness_band_db, sample.roughness_flagged) = roughness_bands(&r);
            if let Some(a) = &r.assessment {
                sample.metrics = a.metrics.iter().map(|m| (m.key.clone(), m.value.is_finite().then_some(m.value))).collect();
                sample.criteria = a.criteria.iter().map(|c| Verdict { standard: c.standard.clone(), check: c.check.clone(), met: c.met }).collect();
            }
            // With plain-line roughness: the plain line alone and the crossing's excess per metric.
            for m in r.plain_line.iter().flat_map(|p| &p.metrics) {
                sample.metrics.insert(format!("plain_line.{}", m.key), m.plain_line.is_finite().then_some(m.plain_line));
                sample.metrics.insert(format!("crossing_excess_db.{}", m.key), m.excess_db.filter(|e| e.is_finite()));
            }
            sample.cached = r.cached;
        }
        Err(e) => sample.error = Some(e.to_string()),
    }
    sample
}

/// Runs the samples `indices` on `threads` threads. The first sample warms one chain (its stages'
/// own parallel loops use every thread); the others run on copies of that chain, taken from a
/// shared stock, so no thread pays a cold chain's full run again (that was the serial part of a
/// study on several threads). `done` is called after each sample with the count so far. The
/// samples come back in index order.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_parallel(
    base: &Scenario,
    study: &Study,
    design: &Design,
    indices: std::ops::Range<usize>,
    threads: usize,
    done: &(dyn Fn(usize) + Sync),
) -> Result<Vec<Sample>, String> {
    use rayon::prelude::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Mutex;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads.max(1)).build().map_err(|e| e.to_string())?;
    let count = AtomicUsize::new(0);
    let run = |chain: &mut Chain, i: usize| {
        let s = run_sample(chain, base, study, design, i);
        done(count.fetch_add(1, Ordering::Relaxed) + 1);
        s
    };
    Ok(pool.install(|| {
        let mut indices = indices.into_iter();
        let Some(first) = indices.next() else { return Vec::new() };
        let mut warm = Chain::default();
        let mut out = vec![run(&mut warm, first)];
        // Idle chains: a sample takes one, or a copy of the warm one when none is idle (a thread
        // that takes up another sample while its own waits inside a stage's parallel loop gets a
        // chain of its own, never one in use).
        let idle = Mutex::new(Vec::<Chain>::new());
        let take = || idle.lock().unwrap_or_else(|e| e.into_inner()).pop().unwrap_or_else(|| warm.clone());
        let rest: Vec<usize> = indices.collect();
        out.par_extend(rest.into_par_iter().with_min_len(1).map(|i| {
            let mut chain = take();
            let s = run(&mut chain, i);
            idle.lock().unwrap_or_else(|e| e.into_inner()).push(chain);
            s
        }));
        out
    }))
}

/// The runs of shard `shard` (0-based) of `shards`: a contiguous block, the blocks covering
/// `0..runs` in order.
pub fn shard_range(runs: usize, shard: usize, shards: usize) -> std::ops::Range<usize> {
    let shards = shards.max(1);
    (runs * shard / shards)..(runs * (shard + 1) / shards)
}

/// The first line of a shard file: the study it belongs to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardHeader {
    pub schema: String,
    pub scenario: Scenario,
    pub study: Study,
    /// This shard (0-based) and the number of shards.
    pub shard: usize,
    pub shards: usize,
    /// Runs of the whole design.
    pub runs: usize,
}

/// P5, P50, P95 and mean of one quantity over the runs where it has a finite value, with their
/// standard errors (what the sample supports: [`quantile_standard_error`], s/√n for the mean).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Spread {
    pub p5: Option<f64>,
    pub p50: Option<f64>,
    pub p95: Option<f64>,
    pub mean: Option<f64>,
    /// Runs with a finite value.
    pub count: usize,
    #[serde(default)]
    pub p5_se: Option<f64>,
    #[serde(default)]
    pub p50_se: Option<f64>,
    #[serde(default)]
    pub p95_se: Option<f64>,
    #[serde(default)]
    pub mean_se: Option<f64>,
}

impl Spread {
    pub fn of(values: impl IntoIterator<Item = f64>) -> Spread {
        let mut v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let q = |p: f64| (n > 0).then(|| quantile_type7(&v, p));
        let se = |p: f64| quantile_standard_error(&v, p);
        let mean = (n > 0).then(|| v.iter().sum::<f64>() / n as f64);
        let mean_se = mean.filter(|_| n > 1).map(|m| (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / ((n - 1) * n) as f64).sqrt());
        let [a, b, c] = PERCENTILES;
        Spread { p5: q(a), p50: q(b), p95: q(c), mean, count: n, p5_se: se(a), p50_se: se(b), p95_se: se(c), mean_se }
    }
}

/// z = Φ⁻¹(0.975), the normal quantile of two-sided 95 % intervals.
pub const Z95: f64 = 1.959963984540054;

/// The standard error of the sample p-quantile of `sorted` (ascending, finite), distribution-free:
/// the order statistics x_(j), x_(k) with ranks j = ⌊np − z√(np(1 − p))⌋, k = ⌈np + z√(np(1 − p))⌉
/// (clamped to 1…n) bound a 95 % interval of the p-quantile (Conover 1999, *Practical
/// Nonparametric Statistics* §3.2, the binomial's normal approximation), and the standard error is
/// its half-width over z. `None` below two values. For a normal sample it tends to
/// σ√(p(1 − p)/n)/φ(z_p).
pub fn quantile_standard_error(sorted: &[f64], p: f64) -> Option<f64> {
    let n = sorted.len();
    if n < 2 || !(0.0..=1.0).contains(&p) {
        return None;
    }
    let (c, h) = (n as f64 * p, Z95 * (n as f64 * p * (1.0 - p)).sqrt());
    let rank = |r: f64| (r as usize).clamp(1, n) - 1;
    let (j, k) = (rank((c - h).floor().max(1.0)), rank((c + h).ceil()));
    Some((sorted[k] - sorted[j]) / (2.0 * Z95))
}

/// The Wilson score interval of a binomial proportion from `x` of `n` trials at the normal quantile
/// `z` (Wilson 1927; Newcombe 1998, *Stat. Med.* 17:857, method 3):
/// (p̂ + z²/2n ± z√(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n). `x` and `n` may be effective counts.
/// `None` for n ≤ 0.
pub fn wilson_interval(x: f64, n: f64, z: f64) -> Option<[f64; 2]> {
    if !(n > 0.0) || !(0.0..=n).contains(&x) {
        return None;
    }
    let p = x / n;
    let d = 1.0 + z * z / n;
    let centre = (p + z * z / (2.0 * n)) / d;
    let half = z / d * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    Some([(centre - half).max(0.0), (centre + half).min(1.0)])
}

/// `x` rounded to the decimal place of the leading digit of its standard error `se`: the
/// precision the sample supports (83.457 with se 0.73 → "83.5"; 1234.5 with se 37 → "1230"). With
/// no standard error (one run, or every run equal) four significant figures.
pub fn to_precision(x: f64, se: Option<f64>) -> String {
    if !x.is_finite() {
        return "–".into();
    }
    let step_exp = match se.filter(|s| s.is_finite() && *s > 0.0) {
        Some(s) => s.log10().floor() as i32,
        None if x == 0.0 => return "0".into(),
        None => x.abs().log10().floor() as i32 - 3,
    };
    let step = 10f64.powi(step_exp);
    let r = (x / step).round() * step;
    let decimals = (-step_exp).max(0) as usize;
    let text = format!("{r:.decimals$}");
    if text.starts_with('-') && text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        text[1..].to_string()
    } else {
        text
    }
}

/// The same per band, as lists over the bands.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BandSpread {
    pub p5: Vec<Option<f64>>,
    pub p50: Vec<Option<f64>>,
    pub p95: Vec<Option<f64>>,
    /// Arithmetic mean of the levels [dB] (not an energy mean).
    pub mean: Vec<Option<f64>>,
    /// Runs with a finite level in the band.
    #[serde(default)]
    pub count: Vec<usize>,
    /// Standard errors of P5, P50, P95 per band [dB] ([`quantile_standard_error`]).
    #[serde(default)]
    pub p5_se: Vec<Option<f64>>,
    #[serde(default)]
    pub p50_se: Vec<Option<f64>>,
    #[serde(default)]
    pub p95_se: Vec<Option<f64>>,
}

impl BandSpread {
    fn push(&mut self, sp: Spread) {
        self.p5.push(sp.p5);
        self.p50.push(sp.p50);
        self.p95.push(sp.p95);
        self.mean.push(sp.mean);
        self.count.push(sp.count);
        self.p5_se.push(sp.p5_se);
        self.p50_se.push(sp.p50_se);
        self.p95_se.push(sp.p95_se);
    }
}

/// One assessment metric over the runs: its key, symbol, name, unit and standard
/// (`crate::assessment::METRICS`) and its spread.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricSpread {
    pub key: String,
    pub symbol: String,
    pub name: String,
    pub unit: String,
    pub standard: String,
    #[serde(flatten)]
    pub spread: Spread,
}

/// One criterion of the assessment over the runs: how often it was not met, and how sure that
/// estimate is. Criteria are matched by their place in the assessment's list (the same standards
/// in every run); DIN 4150-2's check depends on KB_Fmax, so the checks made are counted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Exceedance {
    pub standard: String,
    /// The checks the runs made here, with the number of runs of each.
    pub checks: BTreeMap<String, usize>,
    /// Runs that assessed this criterion, and those where it was not met.
    pub runs: usize,
    pub not_met: usize,
    /// P(not met), estimated by not_met / runs.
    pub p_not_met: Option<f64>,
    /// Its standard error √(p(1 − p)/n) with n the independent runs.
    pub p_not_met_se: Option<f64>,
    /// The Wilson score 95 % interval ([`wilson_interval`]) with n the independent runs.
    pub interval_95: Option<[f64; 2]>,
    /// The number of runs the interval counts as independent draws (see
    /// `UncertaintyOutput::exceedance_interval`).
    pub independent_runs: f64,
}

/// One input's indices for one output, named, with why not to rely on them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ranked {
    pub input: String,
    #[serde(flatten)]
    pub indices: Indices,
    /// Why these indices should not be relied on ([`Indices::flags`], a budget below the rule).
    #[serde(default)]
    pub flags: Vec<String>,
}

impl std::ops::Deref for Ranked {
    type Target = Indices;
    fn deref(&self) -> &Indices {
        &self.indices
    }
}

/// The ranking of the inputs for one output, most influential first; or why there is none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ranking {
    pub inputs: Vec<Ranked>,
    pub note: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensitivityOutput {
    /// `sobol`, `morris` or `none`.
    pub method: String,
    /// The estimators, in words.
    pub estimators: String,
    pub note: Option<String>,
    /// Per key number (as named in `key_numbers`).
    pub outputs: BTreeMap<String, Ranking>,
}

/// The output of `crossvib uncertainty` and `crossvib merge` (schema `crossvib-uncertainty/1`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UncertaintyOutput {
    pub schema: String,
    pub scenario: Scenario,
    pub study: Study,
    /// The design actually used: the method (`auto` resolved), rows of A, and the runs.
    pub method: Method,
    pub base: usize,
    pub runs: usize,
    pub failed: usize,
    pub percentile_estimator: String,
    pub band_hz: Vec<f64>,
    pub level_reference_m_per_s: f64,
    /// Total ground velocity level per band over the runs.
    pub ground_bands: BandSpread,
    /// The dynamic contact force on the crossing rail per one-third-octave band over the runs:
    /// centres [Hz] and levels [dB re 1 N] ([`force_bands`]).
    #[serde(default)]
    pub force_band_hz: Vec<f64>,
    #[serde(default)]
    pub force_bands: BandSpread,
    /// The equivalent roughness per one-third-octave wavelength band over the runs: centres [m]
    /// (long wavelengths first; every band of any run), levels [dB re 1 µm]
    /// ([`roughness_bands`]), and per band the runs in which stage 2 flagged it as unreliable.
    #[serde(default)]
    pub roughness_band_m: Vec<f64>,
    #[serde(default)]
    pub roughness_bands: BandSpread,
    #[serde(default)]
    pub roughness_flagged_runs: Vec<usize>,
    /// Each key number over the runs (named as in the results' key numbers; `highest_band[1]` is
    /// the second element of `highest_band`).
    pub key_numbers: BTreeMap<String, Spread>,
    /// What the design ran and why (known before the runs: [`Study::plan`]).
    #[serde(default)]
    pub plan: Plan,
    /// Every assessment metric over the runs, in the assessment's order.
    #[serde(default)]
    pub metrics: Vec<MetricSpread>,
    /// Per criterion of the assessment, the probability that it is not met.
    #[serde(default)]
    pub criteria: Vec<Exceedance>,
    /// What the criteria's intervals assume, in words.
    #[serde(default)]
    pub exceedance_interval: String,
    pub sensitivity: SensitivityOutput,
    pub samples: Vec<Sample>,
}

/// The key numbers as named scalars: every number in their JSON, arrays indexed (`highest_band[0]`)
/// and nested groups dotted, so new key numbers take part without being listed here.
pub fn named_scalars(k: &KeyNumbers) -> BTreeMap<String, Option<f64>> {
    fn walk(prefix: &str, v: &serde_json::Value, out: &mut BTreeMap<String, Option<f64>>) {
        match v {
            serde_json::Value::Number(n) => {
                out.insert(prefix.to_string(), n.as_f64());
            }
            serde_json::Value::Null => {
                out.insert(prefix.to_string(), None);
            }
            serde_json::Value::Array(items) => {
                for (i, x) in items.iter().enumerate() {
                    walk(&format!("{prefix}[{i}]"), x, out);
                }
            }
            serde_json::Value::Object(map) => {
                for (name, x) in map {
                    walk(&if prefix.is_empty() { name.clone() } else { format!("{prefix}.{name}") }, x, out);
                }
            }
            _ => {}
        }
    }
    let mut out = BTreeMap::new();
    if let Ok(v) = serde_json::to_value(k) {
        walk("", &v, &mut out);
    }
    out
}

/// The band centres [Hz], the level reference [m/s] and the P5/P50/P95/mean per band of the
/// total ground velocity level over `ok` (the runs that worked, in any order): the bands of the
/// study's output, and of the samples so far while a study runs. Runs with other bands or another
/// level reference are refused (a study must not vary what sets them).
pub fn ground_spread(ok: &[&Sample]) -> Result<(Vec<f64>, f64, BandSpread), String> {
    let with_ground = ok.iter().find(|s| !s.band_hz.is_empty());
    let band_hz = with_ground.map(|s| s.band_hz.clone()).unwrap_or_default();
    let level_reference_m_per_s = with_ground.map_or(0.0, |s| s.level_reference_m_per_s);
    if let Some(s) = ok.iter().find(|s| !s.band_hz.is_empty() && (s.band_hz != band_hz || s.level_reference_m_per_s != level_reference_m_per_s)) {
        return Err(format!("run {} has other bands or another level reference than run {}: vary nothing that changes them", s.index, with_ground.map_or(0, |w| w.index)));
    }
    let mut ground_bands = BandSpread::default();
    for b in 0..band_hz.len() {
        ground_bands.push(Spread::of(ok.iter().filter_map(|s| s.band_db.get(b).copied().flatten())));
    }
    Ok((band_hz, level_reference_m_per_s, ground_bands))
}

/// One-third-octave bands whose set may differ between runs (the wavelength bands of the
/// equivalent roughness move with the speed), matched by band number n = round(10 log10 centre):
/// every band of any run in `ok`, in the order of the runs' lists (n ascending, or descending when
/// not `ascending`), as (n, centre as the first run that has it gives it, P5/P50/P95/mean over the
/// runs that have a level there). `bands` gives a run's centres and levels.
fn matched_spread<'a>(ok: &[&'a Sample], ascending: bool, bands: impl Fn(&'a Sample) -> (&'a [f64], &'a [Option<f64>])) -> (Vec<i32>, Vec<f64>, BandSpread) {
    let number = |x: f64| (x.is_finite() && x > 0.0).then(|| crate::signal::Band::containing(x).index);
    let mut centres: BTreeMap<i32, f64> = BTreeMap::new();
    for s in ok {
        for &x in bands(s).0 {
            if let Some(n) = number(x) {
                centres.entry(n).or_insert(x);
            }
        }
    }
    let mut numbers: Vec<i32> = centres.keys().copied().collect();
    if !ascending {
        numbers.reverse();
    }
    let mut spread = BandSpread::default();
    for &n in &numbers {
        spread.push(Spread::of(ok.iter().filter_map(|s| {
            let (c, l) = bands(s);
            c.iter().position(|&x| number(x) == Some(n)).and_then(|k| l.get(k).copied().flatten())
        })));
    }
    let centres = numbers.iter().map(|n| centres[n]).collect();
    (numbers, centres, spread)
}

/// The band centres [Hz] and P5/P50/P95/mean per band of the dynamic crossing-rail force level
/// [dB re 1 N] ([`force_bands`]) over `ok`.
pub fn force_spread(ok: &[&Sample]) -> (Vec<f64>, BandSpread) {
    let (_, hz, spread) = matched_spread(ok, true, |s| (&s.force_band_hz, &s.force_band_db));
    (hz, spread)
}

/// The wavelength band centres [m] (long first), P5/P50/P95/mean per band of the equivalent
/// roughness level [dB re 1 µm] ([`roughness_bands`]) over `ok`, and per band the runs in which
/// stage 2 flagged it as unreliable. A band missing from some runs (another speed moves it out of
/// stage 2's frequency range) has the percentiles of the runs that have it (`count`).
pub fn roughness_spread(ok: &[&Sample]) -> (Vec<f64>, BandSpread, Vec<usize>) {
    let (numbers, m, spread) = matched_spread(ok, false, |s| (&s.roughness_band_m, &s.roughness_band_db));
    let flagged = numbers
        .iter()
        .map(|&n| {
            ok.iter()
                .filter(|s| s.roughness_flagged.iter().any(|&k| s.roughness_band_m.get(k).is_some_and(|&x| x > 0.0 && crate::signal::Band::containing(x).index == n)))
                .count()
        })
        .collect();
    (m, spread, flagged)
}

/// The bands with centres in `lo`–`hi` [Hz] that both studies have, and among them those where
/// their P5–P95 intervals do not overlap (the difference is larger than the sampled uncertainty):
/// (centres apart, centres compared).
pub fn separated_bands(a: &UncertaintyOutput, b: &UncertaintyOutput, lo: f64, hi: f64) -> (Vec<f64>, usize) {
    let (mut apart, mut compared) = (vec![], 0);
    for (i, f) in a.band_hz.iter().enumerate() {
        if *f < lo || *f > hi {
            continue;
        }
        let Some(j) = b.band_hz.iter().position(|g| g == f) else { continue };
        compared += 1;
        let at = |v: &[Option<f64>], k: usize| v.get(k).copied().flatten();
        if let (Some(a5), Some(a95), Some(b5), Some(b95)) = (at(&a.ground_bands.p5, i), at(&a.ground_bands.p95, i), at(&b.ground_bands.p5, j), at(&b.ground_bands.p95, j)) {
            if a5 > b95 || b5 > a95 {
                apart.push(*f);
            }
        }
    }
    (apart, compared)
}

/// The output of a study from all its samples (in any order; each run exactly once).
pub fn summarise(base: &Scenario, study: &Study, mut samples: Vec<Sample>) -> Result<UncertaintyOutput, String> {
    let design = study.design()?;
    samples.sort_by_key(|s| s.index);
    let indices: Vec<usize> = samples.iter().map(|s| s.index).collect();
    if indices != (0..design.runs()).collect::<Vec<_>>() {
        let missing = (0..design.runs()).filter(|i| indices.binary_search(i).is_err()).count();
        return Err(format!("the samples do not cover the design's {} runs once each ({} given, {missing} missing)", design.runs(), samples.len()));
    }
    let ok: Vec<&Sample> = samples.iter().filter(|s| s.error.is_none() && s.key.is_some()).collect();
    let failed = samples.len() - ok.len();
    let (band_hz, level_reference_m_per_s, ground_bands) = ground_spread(&ok)?;
    let (force_band_hz, force_bands) = force_spread(&ok);
    let (roughness_band_m, roughness_bands, roughness_flagged_runs) = roughness_spread(&ok);
    // Every run's key numbers as named scalars (failed runs: none).
    let scalars: Vec<BTreeMap<String, Option<f64>>> = samples.iter().map(|s| s.key.as_ref().filter(|_| s.error.is_none()).map(named_scalars).unwrap_or_default()).collect();
    // The names the runs gave (a key number absent from a run, e.g. `highest_band` without a
    // ground result, is named by itself there); the defaults' names when no run worked.
    let mut names: Vec<String> = scalars.iter().flat_map(|m| m.keys().cloned()).collect::<std::collections::BTreeSet<_>>().into_iter().collect();
    if names.is_empty() {
        names = named_scalars(&KeyNumbers::default()).into_keys().collect();
    }
    let all = names.clone();
    names.retain(|n| !all.iter().any(|o| o.len() > n.len() && o.starts_with(n.as_str()) && o[n.len()..].starts_with('[')));
    let key_numbers: BTreeMap<String, Spread> =
        names.iter().map(|n| (n.clone(), Spread::of(scalars.iter().filter_map(|m| m.get(n).copied().flatten())))).collect();
    let plan = study.plan()?;
    let (metrics, metric_values) = metric_spreads(&samples);
    let (criteria, exceedance_interval) = exceedances(&ok, &plan, study.inputs.len());
    let mut ranked = names.clone();
    ranked.extend(metrics.iter().map(|m| m.key.clone()));
    let all_scalars: Vec<BTreeMap<String, Option<f64>>> = scalars.into_iter().zip(metric_values).map(|(mut k, m)| { k.extend(m); k }).collect();
    let sensitivity = rank(study, &design, &plan, &ranked, &all_scalars, failed);
    Ok(UncertaintyOutput {
        schema: SCHEMA.into(),
        scenario: base.clone(),
        study: study.clone(),
        method: design.method,
        base: design.base,
        runs: design.runs(),
        failed,
        percentile_estimator: PERCENTILE_ESTIMATOR.into(),
        band_hz,
        level_reference_m_per_s,
        ground_bands,
        force_band_hz,
        force_bands,
        roughness_band_m,
        roughness_bands,
        roughness_flagged_runs,
        key_numbers,
        plan,
        metrics,
        criteria,
        exceedance_interval,
        sensitivity,
        samples,
    })
}

/// Every assessment metric over the runs that worked (in `crate::assessment::METRICS`' order, then
/// any other key the runs gave), and per run (failed: none) its metrics for the ranking.
fn metric_spreads(samples: &[Sample]) -> (Vec<MetricSpread>, Vec<BTreeMap<String, Option<f64>>>) {
    let values: Vec<BTreeMap<String, Option<f64>>> = samples.iter().map(|s| if s.error.is_none() { s.metrics.clone() } else { BTreeMap::new() }).collect();
    let mut keys: Vec<String> = crate::assessment::METRICS.iter().map(|m| m.0.to_string()).filter(|k| values.iter().any(|v| v.contains_key(k))).collect();
    for v in &values {
        keys.extend(v.keys().filter(|k| !keys.contains(k)).cloned().collect::<Vec<_>>());
    }
    let spreads = keys
        .into_iter()
        .map(|key| {
            let info = crate::assessment::METRICS.iter().find(|m| m.0 == key);
            let spread = Spread::of(values.iter().filter_map(|v| v.get(&key).copied().flatten()));
            let &(_, symbol, name, unit, standard) = info.unwrap_or(&("", "", "", "", ""));
            MetricSpread { symbol: symbol.into(), name: name.into(), unit: unit.into(), standard: standard.into(), key, spread }
        })
        .collect();
    (spreads, values)
}

/// Per criterion (by its place in the assessment's list) the probability over the runs `ok` that
/// it is not met, with a Wilson interval, and what the interval assumes for the design of `plan`.
/// The runs of a Sobol or Morris design are not independent draws (A_B^(i) shares all but one
/// column with a row of A), so the interval counts only the independent rows among them.
fn exceedances(ok: &[&Sample], plan: &Plan, k: usize) -> (Vec<Exceedance>, String) {
    let (share, assumes) = match plan.method {
        Method::Sobol => (
            2.0 / (k + 2) as f64,
            "Wilson score 95 % interval (Newcombe 1998, method 3). The runs of A_B^(i) repeat all but one column of a row of A, so only A and B (2/(k + 2) of the runs) count as independent draws: the interval is conservative",
        ),
        Method::Morris => (
            1.0 / (k + 1) as f64,
            "Wilson score 95 % interval (Newcombe 1998, method 3). The runs of A_B^(i) repeat all but one column of a row of A, so only A (1/(k + 1) of the runs) counts as independent draws: the interval is conservative",
        ),
        _ => (
            1.0,
            "Wilson score 95 % interval (Newcombe 1998, method 3) for independent runs. A Latin hypercube's estimate of a probability has a variance no larger than n/(n − 1) times that of independent draws (Owen 1997, Ann. Stat. 25:1541), so the interval holds up to that factor",
        ),
    };
    let places = ok.iter().map(|s| s.criteria.len()).max().unwrap_or(0);
    let out = (0..places)
        .filter_map(|i| {
            let standard = ok.iter().find_map(|s| s.criteria.get(i))?.standard.clone();
            let here: Vec<&Verdict> = ok.iter().filter_map(|s| s.criteria.get(i)).filter(|v| v.standard == standard).collect();
            let mut checks = BTreeMap::new();
            for v in &here {
                *checks.entry(v.check.clone()).or_insert(0) += 1;
            }
            let (runs, not_met) = (here.len(), here.iter().filter(|v| !v.met).count());
            let p = (runs > 0).then(|| not_met as f64 / runs as f64);
            let n_eff = runs as f64 * share;
            let p_not_met_se = p.filter(|_| n_eff > 0.0).map(|p| (p * (1.0 - p) / n_eff).sqrt());
            let interval_95 = p.and_then(|p| wilson_interval(p * n_eff, n_eff, Z95));
            Some(Exceedance { standard, checks, runs, not_met, p_not_met: p, p_not_met_se, interval_95, independent_runs: n_eff })
        })
        .collect();
    (out, assumes.to_string())
}

/// A case with a known answer for the criteria's probabilities: one input x ~ N(0, 1) on the
/// design of `method` within `samples` runs (seed 11), and per run a criterion "x ≤ `threshold`"
/// (metric `ppv_mm_per_s` = x), whose probability of not being met is 1 − Φ(threshold).
pub fn normal_threshold_study(method: Method, samples: usize, threshold: f64) -> Result<UncertaintyOutput, String> {
    let st = Study { inputs: vec![Input::parse("x=normal:0:1")?], samples, seed: 11, method };
    let d = st.design()?;
    let runs = (0..d.runs())
        .map(|i| {
            let x = match &st.drawn(&d, i)?[0].1 {
                Drawn::Number(x) => *x,
                Drawn::Text(t) => return Err(format!("drew `{t}`")),
            };
            Ok(Sample {
                index: i,
                key: Some(KeyNumbers::default()),
                metrics: [("ppv_mm_per_s".to_string(), Some(x))].into_iter().collect(),
                criteria: vec![Verdict { standard: "x ≤ threshold".into(), check: format!("x ≤ {threshold}"), met: x <= threshold }],
                ..Sample::default()
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    summarise(&Scenario::default(), &st, runs)
}

fn rank(study: &Study, design: &Design, plan: &Plan, names: &[String], scalars: &[BTreeMap<String, Option<f64>>], failed: usize) -> SensitivityOutput {
    let (method, estimators) = match design.method {
        Method::Sobol => ("sobol", "Saltelli's scheme (A, B, A_B^(i)); first-order S_i by Saltelli et al. 2010, total S_Ti by Jansen 1999; V over A ∪ B; 95 % intervals by bootstrap over the base rows (300 resamples, seeded)"),
        Method::Morris => ("morris", "radial one-at-a-time design (Campolongo et al. 2011): μ* = mean |elementary effect|, σ their standard deviation, per unit of probability; se(μ*) = s(|EE|)/√r"),
        _ => ("none", "a plain Latin hypercube gives percentiles only; --method sobol or morris (or auto with a larger budget) ranks the inputs"),
    };
    let mut out = SensitivityOutput { method: method.into(), estimators: estimators.into(), note: plan.warning.clone(), outputs: BTreeMap::new() };
    if design.method == Method::Lhs {
        return out;
    }
    if failed > 0 {
        out.note = Some(format!("{failed} run(s) failed: the design needs every run, so the inputs are not ranked"));
        return out;
    }
    for name in names {
        let y: Vec<f64> = scalars.iter().map(|m| m.get(name).copied().flatten().unwrap_or(f64::NAN)).collect();
        let ranking = match design.analyse(&y) {
            Some(Ok(idx)) => {
                let mut inputs: Vec<Ranked> = idx.iter().map(|i: &InputIndex| named(study, i, plan)).collect();
                let score = |r: &Ranked| r.total.or(r.mu_star).unwrap_or(f64::NEG_INFINITY);
                inputs.sort_by(|a, b| score(b).total_cmp(&score(a)));
                let constant = inputs.iter().all(|r| r.total.is_none() && r.mu_star.is_none_or(|m| m == 0.0));
                Ranking { inputs, note: constant.then(|| "does not vary over the runs".to_string()) }
            }
            Some(Err(e)) => Ranking { inputs: vec![], note: Some(e) },
            None => continue,
        };
        out.outputs.insert(name.clone(), ranking);
    }
    out
}

fn named(study: &Study, i: &InputIndex, plan: &Plan) -> Ranked {
    let mut flags = i.flags();
    if plan.warning.is_some() {
        flags.insert(0, format!("budget below the rule ({} base rows)", plan.base));
    }
    Ranked {
        input: study.inputs.get(i.input).map_or_else(|| format!("input {}", i.input), |x| x.path.clone()),
        indices: i.indices.clone(),
        flags,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::sampling::Rng;

    fn study(inputs: &[&str], samples: usize, method: Method) -> Study {
        Study { inputs: inputs.iter().map(|t| Input::parse(t).unwrap()).collect(), samples, seed: 11, method }
    }

    #[test]
    fn inputs_and_studies_are_checked_against_the_scenario() {
        let s = Scenario::default();
        assert!(study(&["speed=uniform:20:24"], 4, Method::Lhs).check(&s).is_empty());
        assert!(Input::parse("speed").is_err() && Input::parse("=uniform:0:1").is_err() && Input::parse("speed=uniform:2:1").is_err());
        let bad = study(&["speed=uniform:-5:24", "receiver.distanse=normal:16:1", "crossing.running_direction=choice:facing,sideways"], 4, Method::Lhs).check(&s);
        assert_eq!(bad.len(), 3, "{bad:?}");
        assert!(bad[0].starts_with("speed: ") && bad[1].starts_with("receiver.distanse: ") && bad[2].starts_with("crossing.running_direction: "), "{bad:?}");
        assert!(study(&["speed=uniform:20:24", "speed=uniform:20:24"], 4, Method::Lhs).check(&s).iter().any(|e| e.contains("varied twice")));
        assert!(study(&["speed=uniform:20:24"], MAX_SAMPLES + 1, Method::Lhs).check(&s)[0].starts_with("--samples:"));
        assert!(study(&["speed=uniform:20:24"], 3, Method::Sobol).check(&s)[0].starts_with("--samples:"));
    }

    /// Percentiles of a known distribution pushed through a linear stand-in of the chain:
    /// y = 2 x1 + 3 x2 with x1 ~ N(1, 0.5), x2 ~ N(0, 0.2) is N(2, √(1 + 0.36)); LHS, N = 2000.
    #[test]
    fn percentiles_of_a_linear_stand_in_match_the_closed_form() {
        let s = study(&["a=normal:1:0.5", "b=normal:0:0.2"], 2000, Method::Lhs);
        let (err, sd) = linear_stand_in_error(&s);
        // Tolerance: the standard error of a P95 from N independent draws, σ √(p(1 − p)/N) / φ(z95)
        // = 0.055 here (achieved 0.032; a Latin hypercube does no worse than independent draws).
        let tol = p95_standard_error(sd, 2000);
        assert!(err < tol, "{err} vs {tol}");
    }

    /// The largest error of P5, P50, P95 and the mean of y = 2 x1 + 3 x2 over the design of `s`
    /// (inputs two normals), against the normal closed form, and the closed-form σ.
    pub(crate) fn linear_stand_in_error(s: &Study) -> (f64, f64) {
        let d = s.design().unwrap();
        let draw = |i: usize, p: f64| match s.inputs[i].distribution.quantile(p) {
            Drawn::Number(v) => v,
            Drawn::Text(_) => f64::NAN,
        };
        let y: Vec<f64> = d.points.iter().map(|u| 2.0 * draw(0, u[0]) + 3.0 * draw(1, u[1])).collect();
        let sp = Spread::of(y);
        let (Distribution::Normal { mean: m1, sd: s1 }, Distribution::Normal { mean: m2, sd: s2 }) = (&s.inputs[0].distribution, &s.inputs[1].distribution) else {
            panic!("two normals")
        };
        let (mu, sd) = (2.0 * m1 + 3.0 * m2, ((2.0 * s1).powi(2) + (3.0 * s2).powi(2)).sqrt());
        let z = super::super::sampling::normal_quantile(0.95);
        let err = [(sp.p5, mu - z * sd), (sp.p50, mu), (sp.p95, mu + z * sd), (sp.mean, mu)].iter().map(|(a, b)| (a.unwrap() - b).abs()).fold(0.0, f64::max);
        (err, sd)
    }

    /// σ √(p(1 − p)/N) / φ(z) at p = 0.95 for a normal output of standard deviation σ.
    pub(crate) fn p95_standard_error(sd: f64, n: usize) -> f64 {
        let z: f64 = super::super::sampling::normal_quantile(0.95);
        let density = (-z * z / 2.0).exp() / (2.0 * std::f64::consts::PI).sqrt();
        sd * (0.95 * 0.05 / n as f64).sqrt() / density
    }

    /// The Wilson interval against Newcombe (1998) Table I (method 3) and SciPy 1.18.1
    /// (`scipy.stats.binomtest(k, n).proportion_ci(0.95, method="wilson")`, computed once):
    /// 81/263, 15/148, 0/20, 1/29 and 29/29.
    #[test]
    fn the_wilson_interval_matches_newcombe_and_scipy() {
        for (x, n, lo, hi) in [
            (81.0, 263.0, 0.2552885198782742, 0.36620957698280004),
            (15.0, 148.0, 0.06238639953073629, 0.16048724172330803),
            (0.0, 20.0, 0.0, 0.16112515805281935),
            (1.0, 29.0, 0.006113214292762667, 0.17175521879320282),
            (29.0, 29.0, 0.8830302015002592, 1.0),
        ] {
            let [a, b] = wilson_interval(x, n, Z95).unwrap();
            assert!((a - lo).abs() < 1e-12 && (b - hi).abs() < 1e-12, "{x}/{n}: [{a}, {b}] vs [{lo}, {hi}]");
        }
        // Newcombe's four-decimal rounding of the same.
        let [a, b] = wilson_interval(81.0, 263.0, Z95).unwrap();
        assert_eq!((format!("{a:.4}"), format!("{b:.4}")), ("0.2553".into(), "0.3662".into()));
        assert!(wilson_interval(1.0, 0.0, Z95).is_none() && wilson_interval(3.0, 2.0, Z95).is_none());
    }

    /// The distribution-free standard error of a quantile tends to the asymptotic σ√(p(1 − p)/n)/φ(z_p)
    /// for a normal sample (n = 200 000: within 15 %, three times the relative SD 1/√m ≈ 5 % of a
    /// spacing of m ≈ 380 order statistics at P5), and ±1.96 SE holds the true quantile in 400
    /// samples of 60 about as often as a 95 % interval should: achieved 0.90 (P5), 0.97 (P50), 0.92
    /// (P95), binomial SD ±0.011; the tails' shortfall is the type-7 estimator's bias at n p = 3.
    #[test]
    fn quantile_standard_errors_match_the_asymptotic_form_and_cover() {
        use crate::study::sampling::normal_quantile;
        let mut rng = Rng::new(8);
        let mut draw = |n: usize| {
            let mut v: Vec<f64> = (0..n).map(|_| normal_quantile(rng.uniform().max(1e-300))).collect();
            v.sort_by(f64::total_cmp);
            v
        };
        let big = draw(200_000);
        for p in PERCENTILES {
            let z = normal_quantile(p);
            let want = (p * (1.0 - p) / 200_000.0).sqrt() / ((-z * z / 2.0).exp() / (2.0 * std::f64::consts::PI).sqrt());
            let got = quantile_standard_error(&big, p).unwrap();
            eprintln!("P{}: se {got} vs asymptotic {want}", p * 100.0);
            assert!((got / want - 1.0).abs() < 0.15, "P{}: {got} vs {want}", p * 100.0);
        }
        for p in PERCENTILES {
            let truth = normal_quantile(p);
            let held = (0..400)
                .filter(|_| {
                    let v = draw(60);
                    (quantile_type7(&v, p) - truth).abs() <= Z95 * quantile_standard_error(&v, p).unwrap()
                })
                .count();
            eprintln!("P{}: {held}/400 held", p * 100.0);
            assert!((0.85..=0.99).contains(&(held as f64 / 400.0)), "P{}: {held}/400", p * 100.0);
        }
        assert!(quantile_standard_error(&[1.0], 0.5).is_none());
        let sp = Spread::of([1.0, 2.0, 3.0, 4.0]);
        // s = √(5/3), s/√4.
        assert!((sp.mean_se.unwrap() - (5.0f64 / 3.0).sqrt() / 2.0).abs() < 1e-15);
    }

    #[test]
    fn figures_are_rounded_to_the_leading_digit_of_their_standard_error() {
        assert_eq!(to_precision(83.4567, Some(0.73)), "83.5");
        assert_eq!(to_precision(83.4567, Some(2.4)), "83");
        assert_eq!(to_precision(1234.5, Some(37.0)), "1230");
        assert_eq!(to_precision(0.000123456, Some(3.1e-6)), "0.000123");
        assert_eq!(to_precision(-0.04, Some(0.3)), "0.0");
        assert_eq!(to_precision(72.123456, None), "72.12");
        assert_eq!(to_precision(0.0, Some(0.0)), "0");
        assert_eq!(to_precision(f64::NAN, Some(1.0)), "–");
    }

    /// A criterion met exactly when a normal input is at most 1: P(not met) = 1 − Φ(1) = 0.158655.
    /// On a Latin hypercube of 400 the count above Φ⁻¹ … lies within one stratum of 400 × P, so
    /// |p̂ − P| ≤ 1/400; the Wilson interval holds P; Sobol counts 2/(k + 2) of its runs.
    #[test]
    fn the_probability_of_a_monotone_criterion_is_the_exceedance_probability() {
        let exact = 0.5 * libm::erfc(1.0 / std::f64::consts::SQRT_2);
        for (method, samples, share) in [(Method::Lhs, 400, 1.0), (Method::Sobol, 800, 2.0 / 3.0), (Method::Morris, 800, 0.5)] {
            let out = normal_threshold_study(method, samples, 1.0).unwrap();
            let d = study(&["x=normal:0:1"], samples, method).design().unwrap();
            let c = &out.criteria[0];
            let p = c.p_not_met.unwrap();
            let tol = if method == Method::Lhs { 1.0 / 400.0 + 1e-12 } else { 3.0 * c.p_not_met_se.unwrap() };
            assert!((p - exact).abs() <= tol, "{method:?}: {p} vs {exact}");
            let [lo, hi] = c.interval_95.unwrap();
            assert!(lo < exact && exact < hi, "{method:?}: [{lo}, {hi}]");
            assert_eq!((c.runs, c.checks["x ≤ 1"]), (d.runs(), d.runs()));
            assert!((c.independent_runs - share * d.runs() as f64).abs() < 1e-9);
            // The metric's percentiles are those of N(0, 1).
            let m = &out.metrics[0];
            assert_eq!((m.key.as_str(), m.symbol.as_str(), m.unit.as_str()), ("ppv_mm_per_s", "PPV", "mm/s"));
            assert!((m.spread.p95.unwrap() - 1.6448536269514722).abs() < 3.0 * m.spread.p95_se.unwrap());
        }
    }

    /// The values a worker receives ([`Study::drawn`]) give the scenario the CLI runs.
    #[test]
    fn drawn_values_set_on_the_base_give_the_runs_scenario() {
        let st = study(&["speed=uniform:20:24", "wheel.lateral_offset=normal:0:0.002"], 6, Method::Lhs);
        let d = st.design().unwrap();
        let base = Scenario::default();
        for i in 0..6 {
            let drawn = st.drawn(&d, i).unwrap();
            assert_eq!(drawn.iter().map(|x| x.0.as_str()).collect::<Vec<_>>(), ["speed", "wheel.lateral_offset"]);
            let (map, s) = st.scenario(&base, &d, i).unwrap();
            assert_eq!(apply(&base, &drawn).unwrap(), s);
            assert_eq!(map, drawn.into_iter().collect());
        }
        assert!(st.drawn(&d, 6).is_err());
        assert!(apply(&base, &[("speed".into(), Drawn::Number(-1.0))]).unwrap_err().starts_with("speed"));
    }

    /// Bands apart: P5–P95 intervals that do not overlap, only inside the range and the common bands.
    #[test]
    fn separated_bands_are_those_whose_intervals_do_not_overlap() {
        let out = |hz: Vec<f64>, p5: Vec<f64>, p95: Vec<f64>| {
            let mut o = summarise(&Scenario::default(), &study(&["speed=uniform:20:24"], 1, Method::Lhs), vec![Sample { key: Some(KeyNumbers::default()), ..Sample::empty(0) }]).unwrap();
            o.band_hz = hz;
            o.ground_bands.p5 = p5.into_iter().map(Some).collect();
            o.ground_bands.p95 = p95.into_iter().map(Some).collect();
            o
        };
        let a = out(vec![10.0, 12.5, 16.0, 20.0], vec![50.0, 50.0, 50.0, 50.0], vec![60.0, 60.0, 60.0, 60.0]);
        let b = out(vec![10.0, 12.5, 16.0], vec![61.0, 60.0, 40.0], vec![70.0, 65.0, 49.0]);
        assert_eq!(separated_bands(&a, &b, 0.0, 100.0), (vec![10.0, 16.0], 3));
        assert_eq!(separated_bands(&b, &a, 11.0, 100.0), (vec![16.0], 2));
        assert_eq!(separated_bands(&a, &a, 0.0, 100.0), (vec![], 4));
    }

    #[test]
    fn shards_cover_the_runs_once() {
        for (runs, n) in [(10, 3), (7, 7), (3, 5), (0, 2)] {
            let all: Vec<usize> = (0..n).flat_map(|i| shard_range(runs, i, n)).collect();
            assert_eq!(all, (0..runs).collect::<Vec<_>>());
        }
    }

    #[test]
    fn key_numbers_become_named_scalars() {
        let k = KeyNumbers { peak_force_n: Some(2e5), highest_band: Some((63.0, 96.0)), ..Default::default() };
        let m = named_scalars(&k);
        assert_eq!(m["peak_force_n"], Some(2e5));
        assert_eq!(m["highest_band[1]"], Some(96.0));
        assert_eq!(m["overall_level_db"], None);
        assert_eq!(m["loss_of_contact_count"], Some(0.0));
    }

    /// A flat force spectrum |F_N,1| = c: every band lying whole in 2 Hz … 315 Hz has the closed
    /// form E = 2 c² (upper − lower), L_F = 10 log10(E / T); bands reaching past either end are left out.
    #[test]
    fn force_band_levels_of_a_flat_spectrum_match_the_closed_form() {
        let (c, df, t) = (3.0, 0.25, 2.5);
        let n = (315.0 / df) as usize + 1;
        let mut r = Results::new(Scenario::default());
        r.roughness = Some(crate::roughness::RoughnessOutput {
            f_hz: (0..n).map(|k| k as f64 * df).collect(),
            force_spectrum_n_s: vec![num_complex::Complex64::new(0.0, c); n],
            averaging_time_s: t,
            ..Default::default()
        });
        let (hz, db) = force_bands(&r);
        assert_eq!(crate::signal::Band::containing(hz[0]).index, 4, "2.5 Hz first: the 2 Hz band starts below 2 Hz");
        assert_eq!(crate::signal::Band::containing(*hz.last().unwrap()).index, 24, "250 Hz last: 315 Hz reaches past the top");
        for (f, l) in hz.iter().zip(&db) {
            let b = crate::signal::Band::containing(*f);
            let exact = 10.0 * (2.0 * c * c * (b.upper - b.lower) / t).log10();
            assert!((l.unwrap() - exact).abs() < 1e-12, "{f} Hz: {l:?} vs {exact}");
        }
        // No stage 2, or a spectrum without energy: no bands, or bands without a level.
        assert_eq!(force_bands(&Results::new(Scenario::default())), (vec![], vec![]));
        r.roughness.as_mut().unwrap().force_spectrum_n_s.iter_mut().for_each(|v| *v = num_complex::Complex64::new(0.0, 0.0));
        assert!(force_bands(&r).1.iter().all(Option::is_none));
    }

    /// Runs whose wavelength bands differ (another speed): the bands are matched by number, every
    /// band of any run kept in order, each with the percentiles and count of the runs that have it,
    /// and the flags counted per band.
    #[test]
    fn roughness_bands_that_move_with_the_speed_are_matched_by_band_number() {
        let band = |n: i32| crate::signal::Band::new(n).centre;
        let run = |index: usize, numbers: &[i32], levels: &[f64], flagged: Vec<usize>| Sample {
            index,
            key: Some(KeyNumbers::default()),
            roughness_band_m: numbers.iter().map(|&n| band(n)).collect(),
            roughness_band_db: levels.iter().map(|&l| Some(l)).collect(),
            roughness_flagged: flagged,
            ..Sample::default()
        };
        let runs = [run(0, &[10, 9, 8], &[1.0, 2.0, 3.0], vec![0]), run(1, &[9, 8, 7], &[4.0, 5.0, 6.0], vec![0, 2]), run(2, &[9, 8, 7], &[7.0, 8.0, 9.0], vec![])];
        let ok: Vec<&Sample> = runs.iter().collect();
        let (m, spread, flagged) = roughness_spread(&ok);
        assert_eq!(m, [10, 9, 8, 7].map(band));
        assert_eq!(spread.count, [1, 3, 3, 2]);
        assert_eq!(spread.p50, [Some(1.0), Some(4.0), Some(5.0), Some(7.5)]);
        assert!((spread.p5[1].unwrap() - 2.2).abs() < 1e-12 && (spread.p95[3].unwrap() - 8.85).abs() < 1e-12);
        assert_eq!(flagged, [1, 1, 0, 1]);
        assert_eq!(roughness_spread(&[]), (vec![], BandSpread::default(), vec![]));
    }

    /// Summaries from synthetic samples: percentiles per band and per key number, a failed run
    /// counted and left out, and the design's runs required once each.
    #[test]
    fn summaries_take_percentiles_over_the_runs_that_worked() {
        let st = study(&["speed=uniform:20:24"], 5, Method::Lhs);
        let mut rng = Rng::new(3);
        let mut samples: Vec<Sample> = (0..5)
            .map(|i| Sample {
                index: i,
                inputs: BTreeMap::new(),
                key: Some(KeyNumbers { peak_force_n: Some(i as f64), ..Default::default() }),
                band_hz: vec![10.0, 12.5],
                band_db: vec![Some(i as f64 * 10.0), if i == 0 { None } else { Some(rng.uniform()) }],
                level_reference_m_per_s: 1e-9,
                ..Sample::default()
            })
            .collect();
        samples[4].error = Some("speed: too fast".into());
        samples.reverse();
        let out = summarise(&Scenario::default(), &st, samples.clone()).unwrap();
        assert_eq!((out.failed, out.runs), (1, 5));
        // Runs 0–3: 0, 10, 20, 30 → P5 = 1.5, P50 = 15, P95 = 28.5.
        assert!((out.ground_bands.p5[0].unwrap() - 1.5).abs() < 1e-12);
        assert_eq!(out.ground_bands.p50[0], Some(15.0));
        assert!((out.ground_bands.p95[0].unwrap() - 28.5).abs() < 1e-12);
        assert_eq!(out.key_numbers["peak_force_n"].p50, Some(1.5));
        assert_eq!(out.key_numbers["peak_force_n"].count, 4);
        assert_eq!(out.key_numbers["overall_level_db"].count, 0);
        assert_eq!(out.sensitivity.method, "none");
        assert!(summarise(&Scenario::default(), &st, samples[1..].to_vec()).is_err());
        let mut dup = samples.clone();
        dup[0].index = 1;
        assert!(summarise(&Scenario::default(), &st, dup).is_err());
    }
}

/// Studies through the real chain (release only: each full run takes ~0.2 s).
#[cfg(test)]
mod chain_tests {
    use super::*;

    /// A zero-width distribution reproduces the deterministic run bit for bit, whatever the method.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn a_zero_width_distribution_reproduces_the_deterministic_run_exactly() {
        let base = Scenario::default();
        let det = Chain::default().run(&base, &mut |_| {}).unwrap();
        let study = Study {
            inputs: vec![
                Input::parse(&format!("speed=uniform:{0:?}:{0:?}", base.speed)).unwrap(),
                Input::parse(&format!("soil[0].shear_wave_speed=normal:{:?}:0", base.soil[0].shear_wave_speed)).unwrap(),
            ],
            samples: 3,
            seed: 5,
            method: Method::Lhs,
        };
        let design = study.design().unwrap();
        let mut chain = Chain::default();
        for i in 0..design.runs() {
            let s = run_sample(&mut chain, &base, &study, &design, i);
            assert_eq!(s.key.as_ref(), Some(&det.key_numbers()), "run {i}");
            let g = det.ground.as_ref().unwrap();
            let bits = |v: &[Option<f64>]| v.iter().map(|l| l.map(f64::to_bits)).collect::<Vec<_>>();
            assert_eq!(bits(&s.band_db), bits(&g.total_db.iter().map(|l| l.is_finite().then_some(*l)).collect::<Vec<_>>()));
        }
        let out = summarise(&base, &study, (0..3).map(|i| run_sample(&mut chain, &base, &study, &design, i)).collect()).unwrap();
        let level = det.key_numbers().overall_level_db.unwrap();
        let sp = &out.key_numbers["overall_level_db"];
        assert_eq!([sp.p5, sp.p50, sp.p95], [Some(level); 3]);
        // The force and roughness bands of the study are those of the deterministic run, bit for bit.
        let bits = |v: &[Option<f64>]| v.iter().map(|l| l.map(f64::to_bits)).collect::<Vec<_>>();
        let (hz, force) = force_bands(&det);
        let (m, rough, _) = roughness_bands(&det);
        assert!(hz.len() > 15 && m.len() > 15, "{} force bands, {} roughness bands", hz.len(), m.len());
        assert_eq!((&out.force_band_hz, &out.roughness_band_m), (&hz, &m));
        for p in [&out.force_bands.p5, &out.force_bands.p50, &out.force_bands.p95] {
            assert_eq!(bits(p), bits(&force));
        }
        for p in [&out.roughness_bands.p5, &out.roughness_bands.p50, &out.roughness_bands.p95] {
            assert_eq!(bits(p), bits(&rough));
        }
        assert!(out.force_bands.count.iter().chain(&out.roughness_bands.count).all(|&c| c == 3));
    }

    /// DIN 4150-2's day criterion over a uniform number of day passages, 100–1000: KB_FTr grows
    /// with the passages, so it is not met above a threshold N* (found by bisection on the
    /// assessment of the deterministic run's time history), and P(not met) = (1000 − N*)/900
    /// exactly. A Latin hypercube of 20 puts one draw in each twentieth of the range: |p̂ − P| ≤ 1/20.
    /// The study also carries every assessment metric of the run.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn the_probability_that_din_4150_2_is_not_met_is_the_exact_one() {
        let mut base = Scenario::default();
        base.assessment.passages_day = 100.0;
        let det = Chain::default().run(&base, &mut |_| {}).unwrap();
        let h = det.ground.as_ref().and_then(|g| g.time_history.as_ref()).unwrap();
        let place = det.assessment.as_ref().unwrap().criteria.iter().position(|c| c.standard == "DIN 4150-2" && c.check.ends_with("day")).unwrap();
        let met = |n: f64| {
            let mut inputs = base.assessment.clone();
            inputs.passages_day = n;
            crate::assessment::assess(h, &inputs).unwrap().criteria[place].met
        };
        assert!(met(100.0) && !met(1000.0), "the threshold must lie inside the range for this test");
        let threshold = crate::roots::bisect(100.0, 1000.0, 1e-9, met);
        let exact = (1000.0 - threshold) / 900.0;
        let study = Study { inputs: vec![Input::parse("assessment.passages_day=uniform:100:1000").unwrap()], samples: 20, seed: 3, method: Method::Lhs };
        let design = study.design().unwrap();
        let runs = run_parallel(&base, &study, &design, 0..20, 1, &|_| {}).unwrap();
        let out = summarise(&base, &study, runs).unwrap();
        let c = &out.criteria[place];
        assert_eq!((c.standard.as_str(), c.runs), ("DIN 4150-2", 20));
        assert!((c.p_not_met.unwrap() - exact).abs() <= 1.0 / 20.0 + 1e-12, "{c:?} vs {exact}");
        let [a, b] = c.interval_95.unwrap();
        assert!(a < exact && exact < b);
        let keys: Vec<&str> = out.metrics.iter().map(|m| m.key.as_str()).collect();
        assert_eq!(keys, crate::assessment::METRICS.map(|m| m.0));
        // KB_Fmax does not depend on the passages: every percentile is the deterministic value.
        let fmax = out.metrics.iter().find(|m| m.key == "din4150_kb_fmax").unwrap();
        assert_eq!(fmax.spread.p5, det.assessment.as_ref().unwrap().value("din4150_kb_fmax"));
        assert_eq!(out.criteria.len(), det.assessment.as_ref().unwrap().criteria.len());
    }

    /// A study of the wheelset's lateral position changes only the geometry: after the first run
    /// every run serves stage 2's receptances and stage 3's transfer functions from the cache, and
    /// the runs are the same on 1 and 2 threads.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn a_geometry_only_study_never_recomputes_the_ground_transfer() {
        let base = Scenario::default();
        let study = Study { inputs: vec![Input::parse("wheel.lateral_offset=uniform:-0.003:0.003").unwrap()], samples: 4, seed: 1, method: Method::Lhs };
        let design = study.design().unwrap();
        let one = run_parallel(&base, &study, &design, 0..4, 1, &|_| {}).unwrap();
        assert!(one[0].cached.is_empty());
        for s in &one[1..] {
            assert!(s.error.is_none(), "{:?}", s.error);
            for stage in ["receptance", "ground_transfer", "ground_train"] {
                assert!(s.cached.iter().any(|c| c == stage), "run {}: {:?}", s.index, s.cached);
            }
            assert!(!s.cached.iter().any(|c| c == "geometry"), "{:?}", s.cached);
        }
        let uncached = |v: Vec<Sample>| v.into_iter().map(|s| Sample { cached: vec![], ..s }).collect::<Vec<_>>();
        let two = run_parallel(&base, &study, &design, 0..4, 2, &|_| {}).unwrap();
        // Only the first run is a cold chain's: the other thread starts from a copy of the warm one.
        assert_eq!(two.iter().filter(|s| s.cached.is_empty()).count(), 1, "one cold run");
        assert_eq!(uncached(one.clone()), uncached(two));
        let offsets: Vec<&Drawn> = one.iter().map(|s| &s.inputs["wheel.lateral_offset"]).collect();
        assert!(offsets.windows(2).all(|w| w[0] != w[1]));
    }
}
