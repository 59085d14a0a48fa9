//! Stage 2: receptances of the linear twin of stage 1 and the equivalent roughness (seed eq. 1–3).
//!
//! * [`receptance`]: R_R, R_W, R_C and F0 = [R_R + R_W + R_C]^-1 u0 (eq. 1) at the leading wheelset.
//! * [`spectrum`]: F_N,1(f) from the stage-1 force (dynamic part, detrended, tapered, zero-padded).
//! * [`equivalent_roughness`]: u1 = F_N,1 / F0,1 (eq. 3), u2 = 0, and its one-third-octave wavelength
//!   spectrum over the averaging length L = v T, T = [`Scenario::averaging_time`] (the ground stage uses
//!   the same T, so T cancels through the linear chain).

pub mod receptance;
pub mod spectrum;

#[cfg(test)]
mod tests;

pub use receptance::{AtFrequency, LinearTwin, RailReceptance};
pub use spectrum::{dynamic_part, force_spectra, force_spectrum, ForceRecord};

use crate::error::ChainError;
use crate::scenario::{RailReceptanceSource, Scenario};
use crate::signal::{third_octave_bands, Spectrum, ROUGHNESS_REFERENCE};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

pub use crate::receptance::{Matrix2, TabulatedReceptance};

/// Receptances at the two contacts of one wheelset (Results key `receptance`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ReceptanceOutput {
    /// Frequency [Hz].
    pub f_hz: Vec<f64>,
    /// Rail receptance R_R [m/N].
    pub rail: Vec<Matrix2>,
    /// Wheel receptance R_W [m/N].
    pub wheel: Vec<Matrix2>,
    /// Contact receptance R_C = diag(1/k_H) [m/N].
    pub contact: Vec<Matrix2>,
    /// F0 = [R_R + R_W + R_C]^-1 u0 for u0 = [1, 0] (eq. 1) [N/m].
    pub unit_roughness_force_n_per_m: Vec<[Complex64; 2]>,
    /// Plain-rail Hertz constant C_H behind R_C [N/m^1.5].
    #[serde(default)]
    pub hertz_constant: f64,
    /// Linearised contact stiffness k_H [N/m].
    #[serde(default)]
    pub linear_stiffness_n_per_m: f64,
    /// Where `rail` came from (`numerics.roughness.rail_receptance`).
    #[serde(default)]
    pub rail_source: RailReceptanceSource,
}

/// Equivalent roughness on rail 1 (Results key `roughness`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RoughnessOutput {
    /// Frequency [Hz].
    pub f_hz: Vec<f64>,
    /// u1(f) = F_N,1 / F_0,1 (eq. 3) [m s] (continuous-transform scaling, see the crate docs).
    pub u1_m: Vec<Complex64>,
    /// One-third-octave wavelength band centres [m], in ascending frequency (descending wavelength).
    pub band_wavelength_m: Vec<f64>,
    /// Band levels [dB re 1 µm].
    pub band_level_db_re_1um: Vec<f64>,
    /// Frequency of each band centre at the train speed, v/λ [Hz].
    #[serde(default)]
    pub band_frequency_hz: Vec<f64>,
    /// Bands where |F0,1| is too small for a trustworthy division (also listed in `warnings`).
    #[serde(default)]
    pub band_flagged: Vec<bool>,
    /// Averaging time T of the band levels [s] and length L = v T [m].
    #[serde(default)]
    pub averaging_time_s: f64,
    #[serde(default)]
    pub averaging_length_m: f64,
    /// F_N,1(f), the spectrum of the dynamic rail-1 force [N s].
    #[serde(default)]
    pub force_spectrum_n_s: Vec<Complex64>,
    /// Numerical caveats for Results `warnings`.
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// Level given to a band without energy [dB].
pub const LEVEL_FLOOR_DB: f64 = -200.0;

fn err(m: impl Into<String>) -> ChainError {
    ChainError::stage("roughness", m)
}

/// The receptance grid f_k = k Δf, k = 1 … up to `max_frequency` [Hz]. It starts at Δf because the
/// vehicle is a mechanism when the leading wheelset is unsupported: R_W(0) is infinite.
fn grid(s: &Scenario) -> Vec<f64> {
    let r = &s.numerics.roughness;
    let n = (r.max_frequency / r.frequency_resolution).floor() as usize;
    (1..=n).map(|k| k as f64 * r.frequency_resolution).collect()
}

/// R_R, R_W, R_C and F0 (eq. 1) on the grid k·Δf (k ≥ 1), for the plain-rail Hertz constant C_H
/// [N/m^1.5], with R_R of the moving track. With `numerics.roughness.rail_receptance = ground_model`
/// stage 2 needs stage 3's table: [`receptances_with_rail`] takes it (the chain computes it:
/// `chain::stage2_receptances`).
pub fn receptances(s: &Scenario, plain_hertz_constant: f64) -> Result<ReceptanceOutput, ChainError> {
    match s.numerics.roughness.rail_receptance {
        RailReceptanceSource::MovingTrack => receptances_of(s, plain_hertz_constant, None),
        RailReceptanceSource::GroundModel => {
            Err(err("numerics.roughness.rail_receptance: ground_model needs the ground model's rail receptance, which the chain passes to stage 2"))
        }
    }
}

/// As [`receptances`] with a tabulated R_R (the ground model's, seed Fig. 3c), interpolated cubically.
pub fn receptances_with_rail(s: &Scenario, plain_hertz_constant: f64, rail: TabulatedReceptance) -> Result<ReceptanceOutput, ChainError> {
    receptances_of(s, plain_hertz_constant, Some(RailReceptance::Tabulated { f_hz: rail.f_hz, values: rail.values }))
}

fn receptances_of(s: &Scenario, plain_hertz_constant: f64, rail: Option<RailReceptance>) -> Result<ReceptanceOutput, ChainError> {
    let mut twin = LinearTwin::new(s, plain_hertz_constant)?;
    let mut rail_source = RailReceptanceSource::MovingTrack;
    if let Some(r) = rail {
        twin = twin.with_rail_receptance(r);
        rail_source = RailReceptanceSource::GroundModel;
    }
    let f_hz = grid(s);
    let mut out = ReceptanceOutput {
        hertz_constant: plain_hertz_constant,
        linear_stiffness_n_per_m: twin.contact_stiffness,
        rail_source,
        ..ReceptanceOutput::default()
    };
    for &f in &f_hz {
        let a = twin.at(2.0 * PI * f).ok_or_else(|| err(format!("the receptance matrix of eq. (1) is singular at {f} Hz")))?;
        out.rail.push(a.rail);
        out.wheel.push(a.wheel);
        out.contact.push(a.contact);
        out.unit_roughness_force_n_per_m.push(a.f0);
    }
    out.f_hz = f_hz;
    Ok(out)
}

/// One wavelength band of u1: its centre [m] and frequency edges [Hz].
struct WavelengthBand {
    band: crate::signal::Band,
    f_lo: f64,
    f_hi: f64,
}

/// Wavelength bands λ whose frequency bands [v/λ_upper, v/λ_lower] lie within [f_min, f_top] and
/// above the first bins, in ascending frequency.
fn wavelength_bands(v: f64, f_min: f64, f_top: f64, df: f64) -> Vec<WavelengthBand> {
    let mut out: Vec<WavelengthBand> = third_octave_bands(v / f_top, v / f_min)
        .into_iter()
        .map(|band| WavelengthBand { f_lo: v / band.upper, f_hi: v / band.lower, band })
        .filter(|b| b.f_lo >= f_min * (1.0 - 1e-9) && b.f_lo >= 1.5 * df && b.f_hi <= f_top * (1.0 + 1e-9))
        .collect();
    out.reverse();
    out
}

/// u1 = F_N,1 / F0,1 (eq. 3) on the force grid; 0 where F0,1 = 0 (f = 0).
fn divide(force: &Spectrum, f0: &[Complex64]) -> Spectrum {
    let values = force
        .values
        .iter()
        .zip(f0)
        .map(|(f, g)| if g.norm() > 0.0 { f / g } else { Complex64::new(0.0, 0.0) })
        .collect();
    Spectrum { df: force.df, values }
}

/// F0,1 on the force grid: the receptance stage's values where the grids coincide (k ≥ 1), else the
/// twin evaluated on the force grid. Set to 0 at f = 0, where R_W is infinite and which no band uses.
fn unit_force_on(s: &Scenario, spec: &Spectrum, same_grid: bool, rec: &ReceptanceOutput) -> Result<Vec<Complex64>, ChainError> {
    let nbins = spec.values.len();
    let zero = Complex64::new(0.0, 0.0);
    if same_grid && rec.unit_roughness_force_n_per_m.len() + 1 >= nbins {
        return Ok(std::iter::once(zero).chain(rec.unit_roughness_force_n_per_m.iter().map(|f| f[0])).take(nbins).collect());
    }
    // The same R_R as the receptance stage: its ground-model table, re-interpolated.
    let mut twin = LinearTwin::new(s, rec.hertz_constant)?;
    if rec.rail_source == RailReceptanceSource::GroundModel {
        twin = twin.with_rail_receptance(RailReceptance::Tabulated { f_hz: rec.f_hz.clone(), values: rec.rail.clone() });
    }
    std::iter::once(Some(zero))
        .chain((1..nbins).map(|k| twin.at(2.0 * PI * spec.frequency(k)).map(|a| a.f0[0])))
        .collect::<Option<Vec<_>>>()
        .ok_or_else(|| err("the receptance matrix of eq. (1) is singular on the force grid"))
}

/// The equivalent roughness u1 (eq. 3) of a rail-1 force record and its wavelength bands.
///
/// A band is flagged (and named in `warnings`) when |F0,1| inside it falls below
/// `min_unit_force_ratio` × its peak, or when its level moves by more than `max_processing_change_db`
/// if the end of the record is detrended and tapered over twice the `edge_time`: either way eq. (3)
/// divides a force that the processing does not fix well by a small number.
pub fn equivalent_roughness(s: &Scenario, force: &ForceRecord, rec: &ReceptanceOutput) -> Result<RoughnessOutput, ChainError> {
    let r = &s.numerics.roughness;
    let ([spec, alt], same_grid) =
        force_spectra(force, r.frequency_resolution, r.max_frequency, r.edge_time, 2.0 * r.edge_time)?;
    let f0 = unit_force_on(s, &spec, same_grid, rec)?;
    // eq. (3): u1 = F_N,1 / F0,1; u2 = 0 (the plain rail is smooth).
    let u1 = divide(&spec, &f0);
    let u1_alt = divide(&alt, &f0);
    let nbins = spec.values.len();
    let (v, t_avg) = (s.speed, s.averaging_time());
    let f_top = nbins.saturating_sub(1) as f64 * spec.df;
    let peak = (0..nbins).filter(|&k| spec.frequency(k) >= r.min_frequency).map(|k| f0[k].norm()).fold(0.0, f64::max);
    let mut out = RoughnessOutput {
        f_hz: spec.frequencies(),
        averaging_time_s: t_avg,
        averaging_length_m: v * t_avg,
        ..RoughnessOutput::default()
    };
    let (mut small, mut unstable) = (Vec::new(), Vec::new());
    // A band without energy gets the floor level (JSON has no −∞) and is flagged below.
    let level = |u: &Spectrum, b: &WavelengthBand| {
        let l = crate::signal::level_db(crate::signal::levels::interval_energy(u, b.f_lo, b.f_hi), t_avg, ROUGHNESS_REFERENCE);
        if l.is_finite() { l } else { LEVEL_FLOOR_DB }
    };
    for b in wavelength_bands(v, r.min_frequency, f_top, spec.df) {
        let l = level(&u1, &b);
        let min_f0 = (0..nbins)
            .filter(|&k| (b.f_lo..=b.f_hi).contains(&spec.frequency(k)))
            .map(|k| f0[k].norm())
            .fold(f64::INFINITY, f64::min);
        let label = format!("{} m ({:.1} Hz)", b.band.label(), v / b.band.centre);
        let too_small = min_f0.is_nan() || min_f0 < r.min_unit_force_ratio * peak || l <= LEVEL_FLOOR_DB;
        let change = (level(&u1_alt, &b) - l).abs();
        let moves = change.is_nan() || change > r.max_processing_change_db;
        if too_small {
            small.push(label);
        } else if moves {
            unstable.push(label);
        }
        out.band_wavelength_m.push(b.band.centre);
        out.band_frequency_hz.push(v / b.band.centre);
        out.band_level_db_re_1um.push(l);
        out.band_flagged.push(too_small || moves);
    }
    if !small.is_empty() {
        out.warnings.push(format!(
            "equivalent roughness is unreliable in the wavelength bands {}: |F0,1| falls below {} of its peak there, so eq. (3) divides by a small number",
            small.join(", "),
            r.min_unit_force_ratio
        ));
    }
    if !unstable.is_empty() {
        out.warnings.push(format!(
            "equivalent roughness is unreliable in the wavelength bands {}: their levels move by more than {} dB when the end of the force record is tapered over {} s instead of {} s",
            unstable.join(", "),
            r.max_processing_change_db,
            2.0 * r.edge_time,
            r.edge_time
        ));
    }
    out.u1_m = u1.values;
    out.force_spectrum_n_s = spec.values;
    Ok(out)
}
