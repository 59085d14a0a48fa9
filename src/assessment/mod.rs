//! The assessment at the receiver: the metrics the standards use, computed from the receiver's
//! time history exactly as each standard defines them, and verdicts against their criteria.
//! Pure signal processing on [`crate::ground::TimeHistory`] plus the criteria as data; it reads
//! Results and the scenario, never the reverse (DESIGN.md, last section).
//!
//! Entry: [`assess`]. Modules: [`weighting`] (Wm, Wb, KB as analogue transfer functions applied
//! by FFT), [`running`] (linear and exponential running RMS, VDV), [`criteria`] (the tables and
//! their sources), [`fta_general`] (the FTA's general-assessment base curves against distance).

pub mod criteria;
pub mod fta_general;
pub mod map;
pub mod plain_line;
pub mod running;
pub mod weighting;

use crate::ground::TimeHistory;
use crate::scenario::{AssessmentInputs, FtaEvents};
use crate::signal::fft::Spectrum;
use crate::signal::{band_energy, spectrum, third_octave_bands};
use criteria::Source;
use running::{exponential_running_rms, linear_running_rms, max_of, vdv, vdv_of_events};
use serde::{Deserialize, Serialize};
use std::cell::OnceCell;
use weighting::{Responses, Weighting};

/// FTA's velocity level reference, 1 µin/s [m/s].
pub const VDB_REFERENCE_M_PER_S: f64 = 2.54e-8;
/// Day and night periods [s]: 16 h and 8 h (BS 6472-1 and DIN 4150-2 alike).
pub const DAY_S: f64 = 16.0 * 3600.0;
pub const NIGHT_S: f64 = 8.0 * 3600.0;
/// Most samples a record may have (10 min at 10 kHz).
pub const MAX_SAMPLES: usize = 6_000_000;
/// Highest sampling rate [Hz]: the weightings' transforms pad the record by [`weighting::PAD_S`], so
/// their length grows as 1/Δt whatever the record's length (MAX_SAMPLES at this rate is 300 s, the
/// longest record a run accepts; the chain's histories are sampled at a few kHz).
pub const MAX_RATE_HZ: f64 = 20_000.0;
/// Most points kept per curve for plotting.
const CURVE_POINTS: usize = 4000;

/// One metric: its value, unit and the standard that defines it (Results `assessment.metrics`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metric {
    /// Stable key, e.g. `fta_lv_max_vdb`.
    pub key: String,
    /// What it is, in words.
    pub name: String,
    pub value: f64,
    pub unit: String,
    /// Document and clause defining it.
    pub standard: String,
}

/// One criterion: a metric against a limit, with its verdict in words and the margin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Criterion {
    /// Short name of the standard, e.g. `FTA 2018`.
    pub standard: String,
    /// What is checked, e.g. "ground-borne vibration, frequent events".
    pub check: String,
    /// Key of the metric compared.
    pub metric: String,
    pub value: f64,
    pub limit: f64,
    pub unit: String,
    /// Whether the criterion is met (also `true` when it does not apply).
    pub met: bool,
    /// `false` when the criterion does not apply to this scenario (DIN 4150-2 for a period without
    /// passages): neither met nor not met; absent in older results, which read as `true`.
    #[serde(default = "applies")]
    pub applicable: bool,
    /// The verdict as a sentence, in the standard's terms.
    pub verdict: String,
    /// dB: limit − value; ratio: limit / value (> 1 or > 0 dB: below the limit); `null` for a
    /// ratio when the value is 0.
    pub margin: Option<f64>,
    /// `dB` or `ratio`.
    pub margin_unit: String,
    /// Document, table and row of the limit.
    pub source: String,
    /// The limit was checked against a retrieved copy of the document (docs/model.md lists the
    /// others).
    pub source_confirmed: bool,
}

/// The curves the app draws over the time history (decimated to at most 4000 points).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct AssessmentCurves {
    /// Times [s].
    pub t_s: Vec<f64>,
    /// FTA: 1 s linear running RMS of the velocity [m/s].
    pub velocity_rms_1s_m_per_s: Vec<f64>,
    /// ISO 2631-2: 1 s linear running RMS of the Wm-weighted acceleration [m/s²].
    pub wm_rms_1s_m_per_s2: Vec<f64>,
    /// DIN 4150-2: KB_F(t), 0.125 s exponential running RMS of the KB-weighted velocity [mm/s].
    pub kb_f_mm_per_s: Vec<f64>,
}

/// Results key `assessment`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Assessment {
    pub metrics: Vec<Metric>,
    pub criteria: Vec<Criterion>,
    /// Centre of the one-third-octave band (1–250 Hz) with the most velocity energy [Hz] (FTA's
    /// ground-borne noise adjustment).
    pub dominant_frequency_hz: f64,
    /// The frequency of the PPV [Hz], at which DIN 4150-3 and BS 7385-2 read their guide values:
    /// [`peak_frequency`], or the dominant band where the peak has no zero crossing on one side.
    #[serde(default)]
    pub ppv_frequency_hz: f64,
    /// The FTA event class used (`frequent`, `occasional`, `infrequent`).
    pub fta_events: String,
    pub curves: AssessmentCurves,
    /// Approximations the numbers rest on, in words.
    pub notes: Vec<String>,
}

impl Assessment {
    /// The metric with this key.
    pub fn metric(&self, key: &str) -> Option<&Metric> {
        self.metrics.iter().find(|m| m.key == key)
    }

    /// The value of the metric with this key.
    pub fn value(&self, key: &str) -> Option<f64> {
        self.metric(key).map(|m| m.value)
    }
}

/// DIN 4150-2 KB_FTr over a period of `t_r` seconds from `n` equal passages, each one 30 s
/// clock interval (Takt) whose maximum is the passage's KB_Fmax `kb_fti`:
/// KB_FTr = √((1/T_r) Σ_j T_e,j KB²_FTm,j) = KB_FTi · √(N_w / N_r), N_r = T_r / 30 s the period's
/// clock intervals and N_w = min(N, N_r) those holding a passage (an interval holds one maximum
/// however many passages fall in it), KB_FTi ≤ 0.1 counting as zero; so KB_FTr ≤ KB_FTi. Railway
/// traffic has no rest-period weighting (§6.5.3.1), so rest-period passages count once.
pub fn kb_ftr(kb_fti: f64, n: f64, t_r: f64) -> f64 {
    if !(kb_fti > criteria::DIN_KB_FTI_FLOOR) || !(t_r > 0.0) {
        return 0.0;
    }
    let all = (t_r / criteria::DIN_CYCLE_S).floor();
    if !(all > 0.0) {
        return 0.0;
    }
    kb_fti * (n.max(0.0).min(all) / all).sqrt()
}

/// The frequency of the peak of `v` [Hz] by DIN 45669-1:2010 Annex D a): the two zero crossings
/// around the largest |v| are half a period apart, f = 1/(2 (t₊ − t₋)). Each crossing is placed
/// inside its sample interval on the cubic through the four samples around it (linear at the
/// record's ends): a straight line between two samples errs by up to 1e-3 of f at 80 Hz sampled
/// at 1 kHz, the cubic by 6e-5. None when the peak has no crossing on one side (or `v` is zero).
pub fn peak_frequency(v: &[f64], dt: f64) -> Option<f64> {
    let (k, peak) = v.iter().enumerate().fold((0, 0.0f64), |best, (i, x)| if x.abs() > best.1 { (i, x.abs()) } else { best });
    if !(peak > 0.0) || !(dt > 0.0) {
        return None;
    }
    let sign = v[k].signum();
    let before = (0..k).rev().find(|&i| v[i] * sign <= 0.0)?;
    let after = (k + 1..v.len()).find(|&i| v[i] * sign <= 0.0)? - 1;
    let samples = (after - before) as f64 + crossing_fraction(v, after) - crossing_fraction(v, before);
    (samples > 0.0).then(|| 0.5 / (samples * dt))
}

/// Where in [i, i+1] (as a fraction) `v` crosses zero, v[i] and v[i+1] of opposite signs (or
/// v[i] = 0): the root of the Lagrange cubic through v[i−1..=i+2], by bisection to the last bit.
fn crossing_fraction(v: &[f64], i: usize) -> f64 {
    if i == 0 || i + 2 >= v.len() {
        return v[i] / (v[i] - v[i + 1]);
    }
    let y = [v[i - 1], v[i], v[i + 1], v[i + 2]];
    // The cubic through (−1, y0), (0, y1), (1, y2), (2, y3).
    let p = |s: f64| {
        -y[0] * s * (s - 1.0) * (s - 2.0) / 6.0 + y[1] * (s + 1.0) * (s - 1.0) * (s - 2.0) / 2.0 - y[2] * (s + 1.0) * s * (s - 2.0) / 2.0 + y[3] * (s + 1.0) * s * (s - 1.0) / 6.0
    };
    let positive_at_a = y[1] > 0.0;
    crate::roots::bisect(0.0, 1.0, 0.0, |m| (p(m) > 0.0) == positive_at_a)
}

fn source_text(s: &Source) -> String {
    format!("{}, {}, {}", s.document, s.table, s.row)
}

fn metric(key: &str, name: &str, value: f64, unit: &str, standard: &str) -> Metric {
    Metric { key: key.into(), name: name.into(), value, unit: unit.into(), standard: standard.into() }
}

fn applies() -> bool {
    true
}

/// A criterion "value ≤ limit".
fn at_most(standard: &str, check: &str, m: &Metric, limit: f64, db: bool, src: Source, words: (&str, &str)) -> Criterion {
    let met = m.value <= limit;
    let margin = if db { Some(limit - m.value) } else { (m.value > 0.0).then(|| limit / m.value) };
    Criterion {
        standard: standard.into(),
        check: check.into(),
        metric: m.key.clone(),
        value: m.value,
        limit,
        unit: m.unit.clone(),
        met,
        applicable: true,
        verdict: if met { words.0 } else { words.1 }.into(),
        margin,
        margin_unit: if db { "dB" } else { "ratio" }.into(),
        source: source_text(&src),
        source_confirmed: src.confirmed,
    }
}

/// The metrics [`assess`] computes, in its order: (key, symbol, name, unit, standard).
pub const METRICS: [(&str, &str, &str, &str, &str); 11] = [
    ("fta_lv_max_vdb", "L_V", "Maximum 1 s running RMS velocity level L_V", "VdB re 1 µin/s", "FTA 2018 §5 (RMS velocity, 1 s averaging)"),
    ("fta_ground_borne_noise_dba", "L_A", "Ground-borne noise estimate L_A = L_V + adjustment", "dBA re 20 µPa", "FTA 2018 §6.4 Step 2"),
    ("iso2631_mtvv_m_per_s2", "MTVV", "MTVV: maximum 1 s running RMS of the Wm-weighted acceleration", "m/s²", "ISO 2631-1:1997 Eq. (2), (4) with Wm of ISO 2631-2:2003 / ISO 8041-1"),
    ("iso2631_base_curve_multiple", "MTVV / base", "MTVV as a multiple of the base curve (3.6 mm/s²)", "×", "ISO 2631-2:1989 base curve, combined directions"),
    ("bs6472_vdv_passage_m_per_s175", "VDV", "VDV of one passage, Wb-weighted", "m/s^1.75", "BS 6472-1:2008 §3 (ISO 2631-1 Eq. (5))"),
    ("bs6472_vdv_day_m_per_s175", "VDV_day", "VDV over the 16 h day, (N_day·VDV⁴)^¼", "m/s^1.75", "BS 6472-1:2008 §3.3"),
    ("bs6472_vdv_night_m_per_s175", "VDV_night", "VDV over the 8 h night, (N_night·VDV⁴)^¼", "m/s^1.75", "BS 6472-1:2008 §3.3"),
    ("din4150_kb_fmax", "KB_Fmax", "KB_Fmax: maximum of KB_F(t) (KB weighting, 0.125 s exponential RMS)", "mm/s", "DIN 4150-2:1999 §3, DIN 45669-1"),
    ("din4150_kb_ftr_day", "KB_FTr day", "KB_FTr over the day (one 30 s cycle per passage)", "mm/s", "DIN 4150-2:1999 §6.5, E DIN 4150-2:2023 §6.5.3.2"),
    ("din4150_kb_ftr_night", "KB_FTr night", "KB_FTr over the night (one 30 s cycle per passage)", "mm/s", "DIN 4150-2:1999 §6.5, E DIN 4150-2:2023 §6.5.3.2"),
    ("ppv_mm_per_s", "PPV", "Peak particle velocity (vertical)", "mm/s", "DIN 4150-3:1999 / BS 7385-2:1993"),
];

/// The name, unit and standard of the metric with this key.
pub fn metric_info(key: &str) -> Option<(&'static str, &'static str, &'static str)> {
    METRICS.iter().find(|m| m.0 == key).map(|m| (m.2, m.3, m.4))
}

/// A metric in this unit is a level (dB, VdB, dB(A)): compared by differences, drawn linearly.
pub fn is_level_unit(unit: &str) -> bool {
    unit.contains("dB")
}

/// How far `got` is from `want` [dB]: the difference of two levels, 20 log10 of the ratio of
/// other values (0 when they are equal, also for two zeros).
pub fn metric_error_db(unit: &str, got: f64, want: f64) -> f64 {
    match (is_level_unit(unit), got == want) {
        (_, true) => 0.0,
        (true, _) => (got - want).abs(),
        (false, _) => (20.0 * (got / want).log10()).abs(),
    }
}

/// The short symbol of the metric with this key (for axis labels), e.g. `L_V`, `MTVV`, `PPV`.
pub fn metric_symbol(key: &str) -> Option<&'static str> {
    METRICS.iter().find(|m| m.0 == key).map(|m| m.1)
}

/// The signals behind the metrics of one record, each computed when first needed: [`assess`]
/// takes them all, [`metric_value`] (a map's grid point) only what its metric needs.
struct Quantities<'a> {
    v: &'a [f64],
    dt: f64,
    inputs: &'a AssessmentInputs,
    /// FTA: 1 s running RMS velocity [m/s].
    velocity_rms: OnceCell<Vec<f64>>,
    /// ISO 2631-2: 1 s running RMS of the Wm-weighted acceleration [m/s²].
    wm_rms: OnceCell<Vec<f64>>,
    /// BS 6472-1: VDV of the Wb-weighted acceleration [m/s^1.75].
    vdv: OnceCell<f64>,
    /// DIN 4150-2: KB_F(t) [mm/s].
    kb_f: OnceCell<Vec<f64>>,
    /// The record's padded spectrum and its Wm- and Wb-weighted accelerations.
    spectrum: OnceCell<Spectrum>,
    wm_wb: OnceCell<[Vec<f64>; 2]>,
    dominant: OnceCell<f64>,
    peak: OnceCell<Option<f64>>,
    /// The weightings' responses, shared with the other records of a run.
    responses: &'a Responses,
}

impl<'a> Quantities<'a> {
    /// Refuses (with a reason) a record that is too short, too long or not uniformly sampled.
    fn of(h: &'a TimeHistory, inputs: &'a AssessmentInputs, responses: &'a Responses) -> Result<Self, String> {
        let v = &h.velocity_m_per_s;
        let dt = h.dt();
        let n = v.len();
        if n < 16 || h.t_s.len() != n {
            return Err(format!("the time history needs at least 16 samples with matching times (got {n} values, {} times)", h.t_s.len()));
        }
        if n > MAX_SAMPLES {
            return Err(format!("the time history has {n} samples, more than {MAX_SAMPLES}"));
        }
        if !(dt > 0.0) || !dt.is_finite() || h.t_s.windows(2).any(|w| ((w[1] - w[0]) / dt - 1.0).abs() > 1e-6) {
            return Err("the time history is not uniformly sampled".into());
        }
        if v.iter().any(|x| !x.is_finite()) {
            return Err("the time history contains a value that is not a finite number".into());
        }
        if 1.0 / dt > MAX_RATE_HZ {
            return Err(format!(
                "the time history is sampled at {:.3e} Hz; at most {MAX_RATE_HZ} Hz is accepted (the weightings pad the record by {} s)",
                1.0 / dt,
                weighting::PAD_S
            ));
        }
        if 1.0 / (2.0 * dt) < 250.0 {
            return Err(format!("the time history is sampled at {:.0} Hz; the weightings need at least 500 Hz", 1.0 / dt));
        }
        let none = OnceCell::new;
        Ok(Self { v, dt, inputs, velocity_rms: none(), wm_rms: none(), vdv: OnceCell::new(), kb_f: none(), spectrum: OnceCell::new(), wm_wb: OnceCell::new(), dominant: OnceCell::new(), peak: OnceCell::new(), responses })
    }

    fn velocity_rms(&self) -> &[f64] {
        self.velocity_rms.get_or_init(|| linear_running_rms(self.v, self.dt, 1.0))
    }

    /// The padded record's spectrum, one forward FFT for the three weightings.
    fn spectrum(&self) -> &Spectrum {
        self.spectrum.get_or_init(|| weighting::padded_spectrum(self.v, self.dt))
    }

    /// The Wm- and Wb-weighted accelerations [m/s²], through one inverse FFT (either costs as much
    /// as both).
    fn wm_wb(&self) -> &[Vec<f64>; 2] {
        self.wm_wb.get_or_init(|| {
            let (n, r) = (self.v.len(), self.responses);
            weighting::Response::apply_pair(&r.response(Weighting::Wm, n, self.dt), &r.response(Weighting::Wb, n, self.dt), self.spectrum(), n)
        })
    }

    fn wm_rms(&self) -> &[f64] {
        self.wm_rms.get_or_init(|| linear_running_rms(&self.wm_wb()[0], self.dt, 1.0))
    }

    fn vdv(&self) -> f64 {
        *self.vdv.get_or_init(|| vdv(&self.wm_wb()[1], self.dt))
    }

    fn kb_f(&self) -> &[f64] {
        self.kb_f.get_or_init(|| {
            let kb: Vec<f64> = self.responses.response(Weighting::Kb, self.v.len(), self.dt).apply_spectrum(self.spectrum(), self.v.len()).iter().map(|x| x * 1e3).collect();
            exponential_running_rms(&kb, self.dt, 0.125)
        })
    }

    fn dominant(&self) -> f64 {
        *self.dominant.get_or_init(|| dominant_frequency(self.v, self.dt))
    }

    /// The PPV's frequency [Hz] (`ppv_frequency_hz`) and whether it came from the zero crossings.
    fn ppv_frequency(&self) -> (f64, bool) {
        match *self.peak.get_or_init(|| peak_frequency(self.v, self.dt)) {
            Some(f) => (f, true),
            None => (self.dominant(), false),
        }
    }

    /// KB_FTr over the day and over the night [mm/s].
    fn kb_ftr(&self, night: bool) -> f64 {
        let (inp, fti) = (self.inputs, max_of(self.kb_f()));
        if night {
            kb_ftr(fti, inp.passages_night, NIGHT_S)
        } else {
            kb_ftr(fti, inp.passages_day, DAY_S)
        }
    }

    /// The metric with this key (of [`METRICS`]).
    fn value(&self, key: &str) -> Option<f64> {
        let lv = || 20.0 * (max_of(self.velocity_rms()).max(1e-30) / VDB_REFERENCE_M_PER_S).log10();
        let inp = self.inputs;
        Some(match key {
            "fta_lv_max_vdb" => lv(),
            "fta_ground_borne_noise_dba" => lv() + criteria::fta_noise_adjustment_db(self.dominant()).0,
            "iso2631_mtvv_m_per_s2" => max_of(self.wm_rms()),
            "iso2631_base_curve_multiple" => max_of(self.wm_rms()) / criteria::ISO2631_BASE_M_PER_S2,
            "bs6472_vdv_passage_m_per_s175" => self.vdv(),
            "bs6472_vdv_day_m_per_s175" => vdv_of_events(self.vdv(), inp.passages_day),
            "bs6472_vdv_night_m_per_s175" => vdv_of_events(self.vdv(), inp.passages_night),
            "din4150_kb_fmax" => max_of(self.kb_f()),
            "din4150_kb_ftr_day" => self.kb_ftr(false),
            "din4150_kb_ftr_night" => self.kb_ftr(true),
            "ppv_mm_per_s" => self.v.iter().fold(0.0f64, |m, x| m.max(x.abs())) * 1e3,
            _ => return None,
        })
    }
}

/// The value of one metric of the time history `h` (what [`assess`] gives for `key`), computing
/// only the signals it needs. Refuses what [`assess`] refuses, and an unknown key.
pub fn metric_value(h: &TimeHistory, inputs: &AssessmentInputs, key: &str) -> Result<f64, String> {
    metric_values(h, inputs, [key]).map(|v| v[0])
}

/// [`metric_value`] of several metrics of one record, each signal computed once.
pub fn metric_values<'k>(h: &TimeHistory, inputs: &AssessmentInputs, keys: impl IntoIterator<Item = &'k str>) -> Result<Vec<f64>, String> {
    metric_values_with(h, inputs, keys, &Responses::default())
}

/// [`metric_values`] with the weightings' responses of `responses` (shared between records of one
/// length and step: bit for bit what [`metric_values`] gives).
pub fn metric_values_with<'k>(h: &TimeHistory, inputs: &AssessmentInputs, keys: impl IntoIterator<Item = &'k str>, responses: &Responses) -> Result<Vec<f64>, String> {
    let q = Quantities::of(h, inputs, responses)?;
    keys.into_iter().map(|key| q.value(key).ok_or_else(|| format!("no metric '{key}'"))).collect()
}

/// Every metric of the time history `h` and its verdicts for `inputs`. This is what the chain calls
/// after stage 3 when `ground.time_history` is present. Refuses (with a reason) a record that is
/// too short, too long or not uniformly sampled.
pub fn assess(h: &TimeHistory, inputs: &AssessmentInputs) -> Result<Assessment, String> {
    assess_with(h, inputs, &Responses::default())
}

/// [`assess`] with the weightings' responses of `responses` (see [`metric_values_with`]).
pub fn assess_with(h: &TimeHistory, inputs: &AssessmentInputs, responses: &Responses) -> Result<Assessment, String> {
    let q = Quantities::of(h, inputs, responses)?;
    let (v_rms, wm_rms, kb_f, dominant) = (q.velocity_rms(), q.wm_rms(), q.kb_f(), q.dominant());
    let (_, adj_src) = criteria::fta_noise_adjustment_db(dominant);
    let inp = inputs;
    let values = METRICS.map(|m| q.value(m.0).unwrap_or(f64::NAN));
    let m: Vec<Metric> = METRICS.iter().zip(values).map(|(&(key, _, name, unit, standard), value)| metric(key, name, value, unit, standard)).collect();
    let get = |k: &str| m.iter().find(|x| x.key == k).expect("metric listed above");
    let mut c = Vec::new();
    let s = &inp.standards;
    let events = criteria::fta_events(inp.fta_events, inp.passages_day + inp.passages_night);
    let events_name = match events {
        FtaEvents::Frequent | FtaEvents::FromPassages => "frequent",
        FtaEvents::Occasional => "occasional",
        FtaEvents::Infrequent => "infrequent",
    };
    if s.fta {
        let ((gbv, gbn), src) = criteria::fta_limits(inp.fta_category, events);
        let words = ("Below FTA's impact criterion: no impact is expected.", "Above FTA's impact criterion: FTA counts this as an impact.");
        c.push(at_most("FTA 2018", &format!("ground-borne vibration, {events_name} events"), get("fta_lv_max_vdb"), gbv, true, src, words));
        if let Some(gbn) = gbn {
            let mut src = src;
            src.confirmed &= adj_src.confirmed;
            c.push(at_most("FTA 2018", &format!("ground-borne noise, {events_name} events"), get("fta_ground_borne_noise_dba"), gbn, true, src, words));
        }
    }
    if s.iso_2631_2 {
        for night in [false, true] {
            let (f, src) = criteria::iso2631_factor(inp.bs6472_place, night);
            let period = if night { "night" } else { "day" };
            c.push(at_most(
                "ISO 2631-2 / BS 6472",
                &format!("MTVV against the multiplying factor, {period}"),
                get("iso2631_base_curve_multiple"),
                f,
                false,
                src,
                ("Within the multiplying factor: a satisfactory magnitude.", "Above the multiplying factor: complaints are possible."),
            ));
        }
    }
    if s.bs_6472_1 {
        for (night, key) in [(false, "bs6472_vdv_day_m_per_s175"), (true, "bs6472_vdv_night_m_per_s175")] {
            // Offices and workshops have day ranges only.
            let Some((r, src)) = criteria::bs6472_ranges(inp.bs6472_place, night) else { continue };
            let mtr = get(key);
            let mut cr = at_most("BS 6472-1", if night { "VDV, 8 h night" } else { "VDV, 16 h day" }, mtr, r[1], false, src, ("", ""));
            cr.verdict = criteria::bs6472_verdict(mtr.value, r).into();
            c.push(cr);
        }
    }
    if s.din_4150_2 {
        let ((day, night), src) = criteria::din_table1(inp.din_area);
        for (is_night, g, ftr_key, n_pass) in [(false, day, "din4150_kb_ftr_day", inp.passages_day), (true, night, "din4150_kb_ftr_night", inp.passages_night)] {
            c.push(din_criterion(is_night, g, get("din4150_kb_fmax"), get(ftr_key), n_pass, src));
        }
    }
    let (ppv_f, from_crossings) = q.ppv_frequency();
    if s.damage {
        let pp = get("ppv_mm_per_s");
        let words = ("Below the damage guide value: no damage to the building is expected.", "Above the damage guide value: damage cannot be ruled out; a detailed assessment is needed.");
        // The check names the rule, not the frequency (ppv_frequency_hz carries it), so that a study
        // counts one criterion across its runs.
        let how = if from_crossings { "the PPV's frequency (zero crossings)" } else { "the PPV's frequency (dominant band)" };
        // A passage is short against the building's response, many passages a day are not: DIN
        // 4150-3's definitions leave the class to judgement, so both tables are shown.
        let (l, src) = criteria::din4150_3_dwelling_mm_per_s(ppv_f);
        c.push(at_most("DIN 4150-3", &format!("PPV against the short-term value at {how}"), pp, l, false, src, words));
        let (l, src) = criteria::din4150_3_dwelling_long_term_mm_per_s();
        c.push(at_most("DIN 4150-3", "PPV against the long-term value", pp, l, false, src, words));
        let (l, src) = criteria::bs7385_2_residential_mm_per_s(ppv_f);
        c.push(at_most("BS 7385-2", &format!("PPV against the guide value at {how}"), pp, l, false, src, words));
    }

    let step = h.velocity_m_per_s.len().div_ceil(CURVE_POINTS).max(1);
    let pick = |x: &[f64]| x.iter().step_by(step).copied().collect::<Vec<f64>>();
    let curves = AssessmentCurves {
        t_s: pick(&h.t_s),
        velocity_rms_1s_m_per_s: pick(v_rms),
        wm_rms_1s_m_per_s2: pick(wm_rms),
        kb_f_mm_per_s: pick(kb_f),
    };
    let mut notes = vec![
        "Vertical ground-surface velocity at the receiver, not inside a building: no coupling loss or floor amplification is applied.".to_string(),
        "Every passage is taken as equal to the one computed; day and night periods are 16 h and 8 h for BS 6472-1 and DIN 4150-2 alike.".to_string(),
    ];
    if !from_crossings {
        notes.push("The PPV has no zero crossing on one side, so its frequency is the dominant band's centre (DIN 45669-1 Annex D b), Fourier) instead of Annex D a)'s zero crossings.".into());
    }
    if c.iter().any(|c| !c.source_confirmed) {
        notes.push("Some limits were not confirmed against a located copy of their table (marked not confirmed); the model description lists which and why.".into());
    }
    Ok(Assessment { metrics: m, criteria: c, dominant_frequency_hz: dominant, ppv_frequency_hz: ppv_f, fta_events: events_name.into(), curves, notes })
}

/// DIN 4150-2's procedure for one period (§6.2) as §6.5.3.4/§6.5.3.5 apply it to railways:
/// KB_Fmax ≤ A_u: met; otherwise KB_FTr ≤ A_r decides. A_o is not a verdict for railways; at
/// night a cycle maximum above 0.6 (at most KB_Fmax) asks for its cause to be found.
fn din_criterion(night: bool, g: criteria::DinGuide, fmax: &Metric, ftr: &Metric, passages: f64, src: Source) -> Criterion {
    let period = if night { "night" } else { "day" };
    let mk = |m: &Metric, limit: f64, met: bool, verdict: String, check: String| Criterion {
        standard: "DIN 4150-2".into(),
        check,
        metric: m.key.clone(),
        value: m.value,
        limit,
        unit: m.unit.clone(),
        met,
        applicable: true,
        verdict,
        margin: (m.value > 0.0).then(|| limit / m.value),
        margin_unit: "ratio".into(),
        source: format!("{}; {}", source_text(&src), criteria::din_rail_rule_source().table),
        source_confirmed: src.confirmed && criteria::din_rail_rule_source().confirmed,
    };
    if passages <= 0.0 {
        let c = mk(fmax, g.au, true, format!("Not applicable: no train passes in the {period}, so there is nothing to assess."), format!("KB_Fmax against A_u, {period}"));
        return Criterion { applicable: false, margin: None, ..c };
    }
    let c = if fmax.value <= g.au {
        mk(fmax, g.au, true, "The strongest vibration (KB_Fmax) stays below the lower guide value A_u: the requirement is met.".into(), format!("KB_Fmax against A_u, {period}"))
    } else {
        let met = ftr.value <= g.ar;
        let verdict = if met {
            "The strongest vibration exceeds A_u, but its average over the period (KB_FTr) stays below A_r: the requirement is met."
        } else {
            "The strongest vibration exceeds A_u and its average over the period (KB_FTr) exceeds A_r: the requirement is not met."
        };
        mk(ftr, g.ar, met, verdict.into(), format!("KB_FTr against A_r, {period}"))
    };
    if night && fmax.value > criteria::DIN_RAIL_NIGHT_INVESTIGATION_KB {
        let verdict = format!("{} At night a maximum above {} asks for its cause to be found and removed (§6.5.3.5).", c.verdict, criteria::DIN_RAIL_NIGHT_INVESTIGATION_KB);
        return Criterion { verdict, ..c };
    }
    c
}

/// The exact centre of the one-third-octave band between 1 and 250 Hz with the most velocity
/// energy.
pub fn dominant_frequency(v: &[f64], dt: f64) -> f64 {
    let s = spectrum(v, dt, v.len());
    third_octave_bands(1.0, 250.0_f64.min(0.45 / dt))
        .into_iter()
        .map(|b| (b.centre, band_energy(&s, &b)))
        .fold((0.0, -1.0), |best, x| if x.1 > best.1 { x } else { best })
        .0
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A tapered sine of velocity amplitude `a` [m/s] at f [Hz] over `t` seconds at 1 kHz.
    fn burst(a: f64, f: f64, t: f64) -> TimeHistory {
        let dt = 1e-3;
        let n = (t / dt) as usize;
        let t_s: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        let v: Vec<f64> = t_s.iter().map(|&t_| a * (PI * t_ / t).sin().powi(2) * (2.0 * PI * f * t_).sin()).collect();
        TimeHistory { t_s, velocity_m_per_s: v.clone(), quasi_static_m_per_s: vec![0.0; n], dynamic_m_per_s: v, ..Default::default() }
    }

    #[test]
    fn a_passage_gets_every_metric_and_a_verdict_for_every_chosen_standard() {
        let a = assess(&burst(1e-4, 20.0, 6.0), &AssessmentInputs::default()).unwrap();
        assert_eq!(a.metrics.len(), 11);
        assert!(a.metrics.iter().all(|m| m.value.is_finite() && m.value >= 0.0));
        // FTA (2) + ISO (2) + BS (2) + DIN (2) + damage (DIN 4150-3 short and long term, BS 7385-2).
        assert_eq!(a.criteria.len(), 11);
        assert_eq!(a.fta_events, "frequent");
        assert!((a.dominant_frequency_hz - 19.95).abs() < 0.1);
        // PPV of the burst: its amplitude.
        assert!((a.value("ppv_mm_per_s").unwrap() - 0.1).abs() < 1e-3);
        // VDV_day = (100 · VDV⁴)^¼.
        let (p, d) = (a.value("bs6472_vdv_passage_m_per_s175").unwrap(), a.value("bs6472_vdv_day_m_per_s175").unwrap());
        assert!((d / (p * 100f64.powf(0.25)) - 1.0).abs() < 1e-12);
        let none = AssessmentInputs { standards: crate::scenario::Standards { fta: false, iso_2631_2: false, bs_6472_1: false, din_4150_2: false, damage: false }, ..Default::default() };
        assert!(assess(&burst(1e-4, 20.0, 6.0), &none).unwrap().criteria.is_empty());
    }

    #[test]
    fn bad_records_are_refused_with_a_reason() {
        let mut h = burst(1e-4, 20.0, 1.0);
        h.velocity_m_per_s[3] = f64::NAN;
        assert!(assess(&h, &AssessmentInputs::default()).unwrap_err().contains("finite"));
        let mut h = burst(1e-4, 20.0, 1.0);
        h.t_s[5] += 1e-4;
        assert!(assess(&h, &AssessmentInputs::default()).unwrap_err().contains("uniformly"));
        assert!(assess(&TimeHistory::default(), &AssessmentInputs::default()).is_err());
    }

    #[test]
    fn din_procedure_for_railways_takes_a_u_then_a_r() {
        let g = criteria::DinGuide { au: 0.15, ao: 3.0, ar: 0.07 };
        let (src, m) = (criteria::din_table1(crate::scenario::DinArea::Residential).1, |k: &str, v| metric(k, "", v, "mm/s", ""));
        assert!(din_criterion(false, g, &m("f", 0.1), &m("r", 1.0), 10.0, src).met);
        let mid = din_criterion(false, g, &m("f", 1.0), &m("r", 0.05), 10.0, src);
        assert!(mid.met && mid.metric == "r" && mid.limit == 0.07);
        assert!(!din_criterion(false, g, &m("f", 1.0), &m("r", 0.08), 10.0, src).met);
        // Above A_o: A_r still decides for a railway (§6.5.3.5), met or not.
        let high = din_criterion(false, g, &m("f", 4.0), &m("r", 0.06), 10.0, src);
        assert!(high.met && high.metric == "r", "{high:?}");
        assert!(!din_criterion(false, g, &m("f", 4.0), &m("r", 0.5), 10.0, src).met);
        // At night a maximum above 0.6 asks for its cause without failing the requirement.
        let gn = criteria::DinGuide { au: 0.1, ao: 0.2, ar: 0.05 };
        let night = din_criterion(true, gn, &m("f", 0.7), &m("r", 0.04), 10.0, src);
        assert!(night.met && night.verdict.contains("cause"), "{night:?}");
        assert!(!din_criterion(true, gn, &m("f", 0.5), &m("r", 0.04), 10.0, src).verdict.contains("cause"));
        // No passages in the period: not applicable, without a margin that would read as a verdict.
        let empty = din_criterion(true, gn, &m("f", 0.15), &m("r", 0.0), 0.0, src);
        assert!(!empty.applicable && empty.margin.is_none() && empty.verdict.starts_with("Not applicable"), "{empty:?}");
        assert!(din_criterion(true, gn, &m("f", 0.15), &m("r", 0.0), 1.0, src).applicable);
    }

    #[test]
    fn offices_and_workshops_get_a_day_vdv_criterion_only_and_damage_shows_both_din_tables() {
        let h = burst(1e-4, 20.0, 6.0);
        for (place, factor) in [(crate::scenario::Bs6472Place::Office, 2.0), (crate::scenario::Bs6472Place::Workshop, 4.0)] {
            let a = assess(&h, &AssessmentInputs { bs6472_place: place, ..Default::default() }).unwrap();
            let bs: Vec<&Criterion> = a.criteria.iter().filter(|c| c.standard == "BS 6472-1").collect();
            assert_eq!(bs.len(), 1);
            // The limit is the top of "low probability" of the residential day, times the factor.
            assert_eq!(bs[0].limit, 0.4 * factor);
            assert!(bs[0].check.contains("16 h day") && bs[0].source.contains("day ranges ×"));
        }
        let a = assess(&h, &AssessmentInputs::default()).unwrap();
        let din3: Vec<&Criterion> = a.criteria.iter().filter(|c| c.standard == "DIN 4150-3").collect();
        assert_eq!(din3.len(), 2);
        // 20 Hz: 5 + (20 − 10)·10/40 = 7.5 mm/s short-term; 5 mm/s long-term.
        assert!((din3[0].limit - (5.0 + (a.ppv_frequency_hz - 10.0) * 0.25)).abs() < 1e-12);
        assert_eq!(din3[1].limit, 5.0);
    }

    #[test]
    fn kb_ftr_adds_one_cycle_per_passage_over_the_period_and_saturates_when_every_cycle_is_full() {
        // 100 passages of KB_FTi = 0.5 in the 1920 cycles of 16 h: 0.5 · √(100/1920).
        let exact = 0.5 * (100.0f64 / 1920.0).sqrt();
        assert!((kb_ftr(0.5, 100.0, DAY_S) - exact).abs() < 1e-15);
        // KB_FTi ≤ 0.1 counts as zero.
        assert_eq!(kb_ftr(0.1, 100.0, DAY_S), 0.0);
        // Issue 26: 2000 passages cannot fill more than the day's 1920 cycles (KB_FTr = KB_FTi),
        // and 1000 not more than the night's 960.
        assert_eq!(kb_ftr(0.5, 2000.0, DAY_S), 0.5);
        assert_eq!(kb_ftr(0.5, 1000.0, NIGHT_S), 0.5);
        assert!((kb_ftr(0.5, 480.0, NIGHT_S) - 0.5 * 0.5f64.sqrt()).abs() < 1e-15);
    }
}
