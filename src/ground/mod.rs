//! Stage 3: track on a layered elastic halfspace, moving vehicle, quasi-static and dynamic loads
//! (MOTIV-like; physics-reference §3, §4, §8).
//!
//! Modules, bottom up: [`layered`] (Kausel stiffness matrices → G_zz(k, ω)), [`grid`] (wavenumber
//! nodes, Filon weights, the G_zz table), [`strip`] (the track–ground strip's heave and roll
//! compliances and receiver kernels), [`track`] (two rails, sleepers, ballast on the strip),
//! [`transfer`] (one frequency: β-domain solution, rail receptance, rail-to-receiver transfer,
//! quasi-static moving load), [`vehicle`] (contact receptance of a vehicle), [`energy`]
//! (interpolation in frequency, band energies of delayed sums), [`response`] (the stage assembled),
//! [`history`] (the receiver time history from the same spectra), [`probes`] (point-load responses
//! for checks).
//!
//! Entry: [`ground_response`]. The transfer functions are cached on exactly the soil, the
//! continuous track, the receiver distance and the ground numerics; the train-geometry step on
//! those plus speed, axle layout and receiver position; a wheel or crossing edit only re-solves the
//! contact forces and levels. With `numerics.roughness.rail_receptance = ground_model` the chain
//! fetches the transfer functions before stage 2 ([`transfer_functions`]) and stage 2 takes its R_R
//! from them ([`stage2_rail_receptance`]).

pub mod banded;
pub mod discrete;
pub mod energy;
pub mod evanescent;
pub mod footprint;
pub mod grid;
pub mod history;
pub mod layered;
pub mod map;
pub mod map_plain_line;
pub mod map_flat;
pub mod map_footprint;
pub mod plain_line;
pub mod plain_line_history;
pub mod probes;
pub mod sine_integral;
pub mod strip;
pub mod track;
pub mod transfer;
pub mod vehicle;

pub mod response;

use crate::error::ChainError;
use crate::scenario::Scenario;
use num_complex::Complex64;
use response::{ReceptanceTable, TrainLayout, TrainTransfer};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

pub use response::{stage2_rail_receptance, DynamicInput, GroundTransfer};

/// Ground vibration at the receiver (Results key `ground`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct GroundOutput {
    /// Receiver distance from the track centre line [m].
    pub distance_m: f64,
    /// The side of the track the receiver is on (`crossing_rail`: y = +distance, `plain_rail`: y = −distance).
    pub side: crate::scenario::ReceiverSide,
    /// One-third-octave band centres (exact) [Hz].
    pub band_hz: Vec<f64>,
    /// Total vertical velocity level per band [dB re `reference_m_per_s`]; every level here is
    /// reported as at least −100 dB (a part below that is negligible).
    pub total_db: Vec<f64>,
    /// Quasi-static part [dB].
    pub quasi_static_db: Vec<f64>,
    /// Dynamic part [dB].
    pub dynamic_db: Vec<f64>,
    /// Level reference [m/s].
    pub reference_m_per_s: f64,
    /// Averaging time of the levels [s].
    pub averaging_time_s: f64,
    /// Rail-to-receiver transfer: frequencies [Hz] and vertical displacement per unit rail force [m/N].
    pub transfer: Transfer,
    /// Bands whose quasi-static value is below the numerical noise floor of the wavenumber
    /// quadrature: `quasi_static_db` shows the floor there (an upper bound).
    #[serde(default)]
    pub quasi_static_below_noise: Vec<bool>,
    /// Frequencies of `rail_receptance_m_per_n` [Hz].
    #[serde(default)]
    pub rail_receptance_f_hz: Vec<f64>,
    /// Stationary rail receptance of the track on the ground: [same rail, other rail] [m/N].
    #[serde(default)]
    pub rail_receptance_m_per_n: Vec<[Complex64; 2]>,
    /// The vehicle model of the dynamic loads.
    #[serde(default)]
    pub vehicle_model: String,
    /// The vertical ground velocity at the receiver over the passage, synthesized from the complex
    /// spectra of both parts (`null` until computed). No `skip_serializing_if`: the worker's
    /// bincode transport needs every field present.
    #[serde(default)]
    pub time_history: Option<TimeHistory>,
}

/// A receiver time history, sampled uniformly: `t_s[i] = t_s[0] + i·Δt`. Time origin: the leading
/// wheelset at the crossing (x = 0). Vertical velocity, positive downwards as every ground
/// displacement in stage 3.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TimeHistory {
    /// Sample times [s].
    pub t_s: Vec<f64>,
    /// Total vertical velocity [m/s]: the sum of the two parts below.
    pub velocity_m_per_s: Vec<f64>,
    /// Quasi-static part (the moving axle loads) [m/s].
    pub quasi_static_m_per_s: Vec<f64>,
    /// Dynamic part (the contact forces of the equivalent roughness) [m/s]; empty without one.
    pub dynamic_m_per_s: Vec<f64>,
    /// Plain line's part (`excitation.roughness`, [`plain_line_history`]) [m/s], in
    /// `velocity_m_per_s` too; empty without roughness.
    #[serde(default)]
    pub plain_line_m_per_s: Vec<f64>,
    /// Total vertical acceleration [m/s²] (iω times the velocity's spectrum).
    #[serde(default)]
    pub acceleration_m_per_s2: Vec<f64>,
    /// The band limit of the synthesis [Hz]: the lower edge of the lowest and the upper edge of the
    /// highest ground band; the spectrum is zero outside.
    #[serde(default)]
    pub band_limits_hz: [f64; 2],
}

impl TimeHistory {
    /// The sampling interval Δt [s] (0 for fewer than two samples).
    pub fn dt(&self) -> f64 {
        match self.t_s.as_slice() {
            [a, b, ..] => b - a,
            _ => 0.0,
        }
    }
}

/// Rail-to-receiver transfer for a stationary unit force on rail 1 at the crossing.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Transfer {
    /// Frequencies [Hz].
    pub f_hz: Vec<f64>,
    /// Vertical receiver displacement per unit force [m/N], as [re, im].
    pub displacement_m_per_n: Vec<Complex64>,
}

/// Cached steps of stage 3; keep one per session.
#[derive(Default, Clone)]
pub struct GroundCache {
    transfer: Option<(String, Arc<GroundTransfer>)>,
    /// The speed-independent part of the train step (part of `ground_train` in the timings).
    layout: Option<(String, Arc<TrainLayout>)>,
    train: Option<(String, Arc<TrainTransfer>)>,
    /// The vehicle's contact receptances at the roughness frequencies (part of `ground_loads`):
    /// keyed on the vehicle and the transfer functions' bands; the frequencies are checked.
    vehicle: Option<(String, Arc<ReceptanceTable>)>,
}

/// Stage 3's output with its sub-stage timings, cache hits and warnings.
#[derive(Debug, Clone)]
pub struct GroundRun {
    pub output: GroundOutput,
    /// The plain line beside the crossing (with `excitation.roughness`).
    pub plain_line: Option<plain_line::PlainLineOutput>,
    /// (sub-stage, ms): `ground_transfer`, `ground_train`, `ground_loads`, `ground_history`.
    pub timing_ms: Vec<(String, f64)>,
    /// Sub-stages served from the cache.
    pub cached: Vec<String>,
    pub warnings: Vec<String>,
}

fn key<T: Serialize + ?Sized>(v: &T) -> String {
    serde_json::to_string(v).unwrap_or_default()
}

/// Cache key of the transfer functions: exactly the inputs they read.
fn transfer_key(s: &Scenario) -> String {
    key(&(&s.soil, &s.soil_base, &s.track.motiv, &s.track.measures, s.receiver.distance, &s.numerics.ground, footprint::band(s)))
}

/// Cache key of stage 2's ground-model rail receptance: the transfer functions' inputs without the
/// receiver distance, which the rail receptance does not depend on.
pub fn rail_receptance_key(s: &Scenario) -> String {
    key(&(&s.soil, &s.soil_base, &s.track.motiv, &s.track.measures, &s.numerics.ground))
}

/// The track–ground transfer functions of `s`, from `cache` when computed for the same inputs; with
/// the time [ms] it took when computed now (`None` from the cache). `clock` returns milliseconds.
pub fn transfer_functions(s: &Scenario, cache: &mut GroundCache, clock: fn() -> f64) -> Result<(Arc<GroundTransfer>, Option<f64>), ChainError> {
    transfer_functions_with_progress(s, cache, clock, &mut |_| {})
}

/// [`transfer_functions`], reporting the fraction of its frequencies solved (0..1).
pub fn transfer_functions_with_progress(
    s: &Scenario,
    cache: &mut GroundCache,
    clock: fn() -> f64,
    progress: &mut dyn FnMut(f64),
) -> Result<(Arc<GroundTransfer>, Option<f64>), ChainError> {
    let k1 = transfer_key(s);
    if let Some((k, t)) = &cache.transfer {
        if *k == k1 {
            return Ok((t.clone(), None));
        }
    }
    let t0 = clock();
    let t = Arc::new(GroundTransfer::compute_with_progress(s, progress)?);
    let ms = clock() - t0;
    cache.transfer = Some((k1, t.clone()));
    Ok((t, Some(ms)))
}

/// Stage 2's R_R from the track on the ground, computed from scratch (for callers without a
/// [`GroundCache`], such as `crossvib receptance`); the chain uses the cached transfer functions
/// and gives the same values.
pub fn ground_rail_receptance(s: &Scenario) -> Result<crate::receptance::TabulatedReceptance, ChainError> {
    response::stage2_rail_receptance(s, &GroundTransfer::compute(s)?)
}

/// Stage 3: ground vibration at the receiver for a (validated) scenario; the dynamic part only when
/// `dynamic` is given (the equivalent roughness of stage 2 and the contact stiffness), otherwise a
/// quasi-static result with empty `dynamic_db`. The receiver time history is synthesized from the
/// same spectra on every run (a warning instead when the passage is too long). `clock` returns
/// milliseconds.
pub fn ground_response(
    s: &Scenario,
    dynamic: Option<DynamicInput>,
    cache: &mut GroundCache,
    clock: fn() -> f64,
) -> Result<GroundRun, ChainError> {
    ground_response_with_progress(s, dynamic, cache, clock, &mut |_| {})
}

/// The part of stage 3's estimated work done after the transfer functions and after the train
/// transfer (scenario/cost.rs), for a progress fraction that follows the work.
pub(crate) fn ground_milestones(s: &Scenario) -> (f64, f64) {
    let c = crate::scenario::cost::estimate(s);
    let w = |name: &str| c.stages.iter().find(|x| x.stage == name).map_or(0.0, |x| x.work_s);
    let (a, b, l) = (w("ground_transfer"), w("ground_train"), w("ground_loads"));
    let total = (a + b + l).max(1e-12);
    (a / total, (a + b) / total)
}

/// [`ground_response`], reporting the fraction of stage 3 done (0..1): frequencies solved in the
/// transfer functions, then the train transfer, then force frequencies in the dynamic loads.
pub fn ground_response_with_progress(
    s: &Scenario,
    dynamic: Option<DynamicInput>,
    cache: &mut GroundCache,
    clock: fn() -> f64,
    progress: &mut dyn FnMut(f64),
) -> Result<GroundRun, ChainError> {
    let (m1, m2) = ground_milestones(s);
    let mut timing = Vec::new();
    let mut cached = Vec::new();
    let mut warnings = Vec::new();
    let k1 = transfer_key(s);
    let (transfer, computed) = transfer_functions_with_progress(s, cache, clock, &mut |f| progress(f * m1))?;
    progress(m1);
    match computed {
        Some(ms) => timing.push(("ground_transfer".to_string(), ms)),
        None => {
            cached.push("ground_transfer".to_string());
            timing.push(("ground_transfer".to_string(), 0.0));
        }
    }
    let k_layout = key(&(&k1, s.vehicle.axle_offsets(), s.receiver.along_track, s.receiver.side));
    let k2 = key(&(&k_layout, s.speed));
    let train = match &cache.train {
        Some((k, t)) if *k == k2 => {
            cached.push("ground_train".to_string());
            timing.push(("ground_train".to_string(), 0.0));
            t.clone()
        }
        _ => {
            let t0 = clock();
            let layout = match &cache.layout {
                Some((k, l)) if *k == k_layout => l.clone(),
                _ => {
                    let l = Arc::new(TrainLayout::compute(&transfer, s)?);
                    cache.layout = Some((k_layout, l.clone()));
                    l
                }
            };
            let t = Arc::new(TrainTransfer::with_layout(&transfer, &layout, s)?);
            timing.push(("ground_train".to_string(), clock() - t0));
            cache.train = Some((k2, t.clone()));
            t
        }
    };
    let t0 = clock();
    let (qs, below) = response::quasi_static_energy(&transfer, &train, s);
    let (vehicle, vehicle_name) = response::vehicle_model(s);
    let dyn_amplitudes = match dynamic {
        Some(input) => {
            let kv = key(&(&s.vehicle, &s.numerics.ground.vehicle, &k1));
            let f = &input.roughness.f_hz;
            let table = match &cache.vehicle {
                Some((k, t)) if *k == kv && t.covers(&transfer, f) => t.clone(),
                _ => {
                    let t = Arc::new(ReceptanceTable::new(vehicle, &transfer, f));
                    cache.vehicle = Some((kv, t.clone()));
                    t
                }
            };
            progress(m2);
            let plain = s.excitation.roughness.is_some();
            let forces = response::contact_forces_of(&transfer, &train, s, input, table.as_ref(), plain, &mut |f| progress(m2 + f * (1.0 - m2)))?;
            let amplitudes = match s.excitation.discrete {
                crate::scenario::DiscreteSource::WheelFlat => discrete::flat_amplitudes(&transfer, s, &forces)?,
                _ => response::receiver_amplitudes(&transfer, &train.receiver, s.receiver.along_track, &forces),
            };
            Some((amplitudes, forces))
        }
        None => None,
    };
    let (dyn_amplitudes, forces) = match dyn_amplitudes {
        Some((a, f)) => (Some(a), Some(f)),
        None => (None, None),
    };
    let dyn_energy = dyn_amplitudes.as_ref().map(|d| d.band_energies(&transfer.bands));
    let energies = response::Energies { quasi_static: qs, quasi_static_below_noise: below, dynamic: dyn_energy };
    let mut output = response::output(&transfer, &train, s, &energies);
    output.vehicle_model = if dynamic.is_some() { vehicle_name.to_string() } else { String::new() };
    let mut plain_line = match (&s.excitation.roughness, &forces) {
        (Some(r), Some(forces)) => {
            let kernels = plain_line::LineKernels::compute(&transfer, &train.offsets, s.receiver.side, response::COUPLING_LENGTH);
            let e = plain_line::energy_density(&transfer, forces, &kernels, s.speed);
            let plain = plain_line::band_energies(r, &forces.f_hz, &e, &transfer.bands, s.speed);
            let crossing = energies.dynamic.clone().unwrap_or_default();
            let levels = plain_line::roughness_levels(r, &transfer.bands, s.speed);
            let parts = plain_line::Parts { quasi_static: &energies.quasi_static, crossing: &crossing, plain: &plain };
            let out = plain_line::output(&transfer.bands, parts, levels, s.receiver.distance.hypot(s.receiver.along_track), output.averaging_time_s, output.reference_m_per_s);
            output.total_db = out.total_db.clone();
            Some((out, plain, kernels))
        }
        (Some(_), None) => {
            warnings.push("plain-line roughness needs the dynamic loads (stage 2's equivalent roughness); none without them".to_string());
            None
        }
        _ => None,
    };
    timing.push(("ground_loads".to_string(), clock() - t0));
    let t0 = clock();
    let part = dyn_amplitudes.as_ref().zip(dynamic).map(|(amplitudes, d)| history::DynamicPart { amplitudes, crossing_time_s: d.crossing_time_s });
    match history::synthesize(&transfer, &train, s, &output.quasi_static_below_noise, part) {
        Ok(mut h) => {
            if let Some((out, plain, kernels)) = plain_line.as_mut() {
                let passage = plain_line_history::Passage { offsets: &train.offsets, speed: s.speed, along_track: s.receiver.along_track };
                out.in_record_fraction = plain_line_history::add_to(&mut h, &transfer, kernels, passage, s.receiver.distance, plain, plain_line_history::SEED);
                if let Some(w) = plain_line::record_share_warning(&out.band_hz, &out.in_record_fraction, plain) {
                    warnings.push(w);
                }
            }
            output.time_history = Some(h);
        }
        Err(why) => warnings.push(format!("no receiver time history: {why}")),
    }
    timing.push(("ground_history".to_string(), clock() - t0));
    let flagged: Vec<String> = output.band_hz.iter().zip(&output.quasi_static_below_noise).filter(|(_, b)| **b).map(|(f, _)| format!("{f:.3}")).collect();
    if !flagged.is_empty() {
        warnings.push(format!(
            "quasi-static part below the numerical noise floor of the wavenumber quadrature in {} band(s) ({} … {} Hz): shown at the floor level, an upper bound",
            flagged.len(),
            flagged.first().map(String::as_str).unwrap_or(""),
            flagged.last().map(String::as_str).unwrap_or("")
        ));
    }
    if dynamic.is_some() && matches!(s.numerics.ground.vehicle, crate::scenario::GroundVehicle::FreeWheelsets) {
        warnings.push(format!("dynamic loads use the vehicle model '{vehicle_name}'; below about 10 Hz the suspension would matter"));
    }
    Ok(GroundRun { output, plain_line: plain_line.map(|p| p.0), timing_ms: timing, cached, warnings })
}
