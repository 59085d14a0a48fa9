//! The force spectrum F_N,1(f) of eq. (3), from stage 1's record or an imported force history.
//!
//! Procedure (physics-reference §7.2), with t_e = `numerics.roughness.edge_time`:
//! 1. ΔF(t) = F(t) − F_s, the dynamic part: F_s is the static contact force at the start (stage 1's
//!    static solution; for an imported history, the mean over the first t_e).
//! 2. Detrend: subtract the straight line from 0 at the first sample to the mean of ΔF over the last
//!    t_e at the last sample, so that ΔF → 0 at both ends (stage 1 ends on plain rail after its
//!    lead-out; the line removes what has not rung down).
//! 3. Window: a cosine (Tukey) taper over t_e at each end, 1 in between. Stage 1's lead-in is at least
//!    t_e long by default, so the start taper only meets the static lead-in.
//! 4. Zero padding to N = 1/(Δf·Δt) samples (a multiple of it if the record is longer), so that the
//!    bins fall on the receptance grid k·Δf; then X = Δt·FFT (crate conventions, [`crate::signal::fft`]).
//!
//! For the band flags of stage 2 the record is also processed with 2 t_e at its end (steps 2–3): a
//! band whose level moves with that is not fixed by the record.

use crate::dynamics::ContactOutput;
use crate::error::ChainError;
use crate::scenario::ForceHistory;
use crate::signal::{spectrum, Spectrum};
use num_complex::Complex64;
use std::f64::consts::PI;

/// A uniformly sampled vertical force on rail 1 [N] (static load included).
#[derive(Debug, Clone, PartialEq)]
pub struct ForceRecord {
    /// Sampling step [s].
    pub dt: f64,
    pub force: Vec<f64>,
    /// The static force at the start [N], if known exactly (stage 1).
    pub static_force: Option<f64>,
}

fn err(m: impl Into<String>) -> ChainError {
    ChainError::stage("roughness", m)
}

impl ForceRecord {
    /// Rail-1 force of stage 1.
    pub fn from_contact(c: &ContactOutput) -> Result<Self, ChainError> {
        if c.force_n[0].len() < 16 || c.time_step_s.is_nan() || c.time_step_s <= 0.0 {
            return Err(err("the contact force record is empty"));
        }
        Ok(Self { dt: c.time_step_s, force: c.force_n[0].clone(), static_force: Some(c.static_contact_force_n[0]) })
    }

    /// An imported history; resampled linearly to its smallest step if its times are not uniform.
    pub fn from_history(h: &ForceHistory) -> Result<Self, ChainError> {
        let n = h.time.len();
        if n < 16 || h.force.len() != n {
            return Err(err("imported_force needs at least 16 (time, force) pairs"));
        }
        let t0 = h.time[0];
        let (dt, m, uniform) = h.sampling().ok_or_else(|| err("imported_force: its times do not increase"))?;
        if uniform {
            return Ok(Self { dt, force: h.force.clone(), static_force: None });
        }
        if m > 4_000_000 {
            return Err(err("imported_force: its times are too finely or unevenly spaced to resample"));
        }
        let mut j = 0;
        let force = (0..m)
            .map(|i| {
                let t = t0 + i as f64 * dt;
                while j + 2 < n && h.time[j + 1] < t {
                    j += 1;
                }
                let s = ((t - h.time[j]) / (h.time[j + 1] - h.time[j])).clamp(0.0, 1.0);
                h.force[j] + s * (h.force[j + 1] - h.force[j])
            })
            .collect();
        Ok(Self { dt, force, static_force: None })
    }
}

/// Steps 1–3: the detrended, tapered dynamic force [N], with the same edge time at both ends.
pub fn dynamic_part(rec: &ForceRecord, edge_time: f64) -> Vec<f64> {
    dynamic_part_with(rec, edge_time, edge_time)
}

/// Steps 1–3 with separate edge times at the start and at the end of the record [s].
pub fn dynamic_part_with(rec: &ForceRecord, start_edge: f64, end_edge: f64) -> Vec<f64> {
    let n = rec.force.len();
    if n == 0 {
        return Vec::new();
    }
    let samples = |t: f64| ((t / rec.dt).round() as usize).clamp(1, (n / 4).max(1));
    let (ns, ne) = (samples(start_edge), samples(end_edge));
    let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len().max(1) as f64;
    let f_s = rec.static_force.unwrap_or_else(|| mean(&rec.force[..ns]));
    let end = mean(&rec.force[n - ne..]) - f_s;
    let last = (n - 1).max(1) as f64;
    (0..n)
        .map(|i| {
            let trend = end * i as f64 / last;
            let w = if i < ns {
                0.5 * (1.0 - (PI * i as f64 / ns as f64).cos())
            } else if i >= n - ne {
                0.5 * (1.0 - (PI * (n - 1 - i) as f64 / ne as f64).cos())
            } else {
                1.0
            };
            (rec.force[i] - f_s - trend) * w
        })
        .collect()
}

/// The padded FFT length for a record of `len` samples at `dt` and the wanted resolution Δf, and
/// whether f_k = k/(N Δt) is exactly k Δf.
fn padded_length(len: usize, dt: f64, df: f64) -> (usize, bool) {
    let n0 = 1.0 / (df * dt);
    let aligned = (n0 - n0.round()).abs() < 1e-6 * n0 && (n0.round() as usize).is_multiple_of(2);
    if aligned {
        let n0 = n0.round() as usize;
        (n0 * len.div_ceil(n0), true)
    } else {
        let n = len.max(n0.ceil() as usize);
        (n + n % 2, false)
    }
}

/// Step 4: the one-sided spectrum of the dynamic force [N s] on a grid whose step is Δf (or Δf/m for
/// records longer than 1/Δf), up to `max_frequency`. Also returns whether the grid is exactly
/// f_k = k Δf (so the receptances on that grid can be reused).
pub fn force_spectrum(rec: &ForceRecord, df: f64, max_frequency: f64, edge_time: f64) -> Result<(Spectrum, bool), ChainError> {
    let x = dynamic_part(rec, edge_time);
    let (n, aligned) = padded_length(x.len(), rec.dt, df);
    let mut s = spectrum(&x, rec.dt, n);
    if s.values.is_empty() {
        return Err(err("could not transform the force record"));
    }
    let keep = ((max_frequency / s.df).floor() as usize + 1).min(s.values.len());
    s.values.truncate(keep);
    let same = aligned && (s.df / df - 1.0).abs() < 1e-9;
    Ok((s, same))
}

/// As [`force_spectrum`] for two processings at once: edge time t_e at both ends, and t_e at the
/// start with `end_edge_alt` at the end (the end is where a record is cut before it has rung down).
/// Both real records go through one complex FFT (z = x1 + i x2, X1 = (Z_k + Z*_{N−k})/2,
/// X2 = (Z_k − Z*_{N−k})/(2i)), with the same scaling as [`crate::signal::fft::spectrum`] (tested).
pub fn force_spectra(
    rec: &ForceRecord,
    df: f64,
    max_frequency: f64,
    edge_time: f64,
    end_edge_alt: f64,
) -> Result<([Spectrum; 2], bool), ChainError> {
    let (x1, x2) = (dynamic_part(rec, edge_time), dynamic_part_with(rec, edge_time, end_edge_alt));
    let (n, aligned) = padded_length(x1.len(), rec.dt, df);
    if x1.is_empty() || n < 2 {
        return Err(err("could not transform the force record"));
    }
    let mut buf = vec![Complex64::new(0.0, 0.0); n];
    for ((z, a), b) in buf.iter_mut().zip(&x1).zip(&x2) {
        *z = Complex64::new(*a, *b);
    }
    crate::signal::fft::forward_dft_in_place(&mut buf);
    let sdf = 1.0 / (n as f64 * rec.dt);
    let keep = ((max_frequency / sdf).floor() as usize + 1).min(n / 2 + 1);
    let (mut v1, mut v2) = (Vec::with_capacity(keep), Vec::with_capacity(keep));
    for k in 0..keep {
        let (zk, zm) = (buf[k], buf[(n - k) % n].conj());
        v1.push((zk + zm) * (0.5 * rec.dt));
        v2.push((zk - zm) * Complex64::new(0.0, -0.5 * rec.dt));
    }
    let same = aligned && (sdf / df - 1.0).abs() < 1e-9;
    Ok(([Spectrum { df: sdf, values: v1 }, Spectrum { df: sdf, values: v2 }], same))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_static_record_has_no_dynamic_part() {
        let rec = ForceRecord { dt: 1e-4, force: vec![54_550.0; 1000], static_force: None };
        assert!(dynamic_part(&rec, 0.01).iter().all(|v| v.abs() < 1e-9));
    }

    #[test]
    fn a_step_offset_at_the_end_is_detrended_to_zero() {
        // A residual offset of 100 N at the end becomes a ramp that is removed; ΔF → 0 at both ends.
        let mut f = vec![1000.0; 2000];
        for v in f.iter_mut().skip(1500) {
            *v = 1100.0;
        }
        let rec = ForceRecord { dt: 1e-3, force: f, static_force: Some(1000.0) };
        let d = dynamic_part(&rec, 0.05);
        assert!(d[0].abs() < 1e-9 && d[1999].abs() < 1e-9);
        assert!(d[1000] < 0.0 && d[1000] > -100.0);
    }

    #[test]
    fn a_pulse_transforms_to_its_impulse() {
        // A 2 ms, 10 kN rectangular pulse in the middle of a static record: X(0) = 20 N s, and the grid
        // is the requested 0.25 Hz one.
        let dt = 1.0 / 12_000.0;
        let mut f = vec![50_000.0; 6000];
        for v in f.iter_mut().skip(3000).take(24) {
            *v += 10_000.0;
        }
        let rec = ForceRecord { dt, force: f, static_force: Some(50_000.0) };
        let (s, same) = force_spectrum(&rec, 0.25, 315.0, 0.05).unwrap();
        assert!(same);
        assert!((s.df - 0.25).abs() < 1e-12);
        assert!((s.values[0].re - 20.0).abs() < 1e-9, "{}", s.values[0]);
        assert_eq!(s.values.len(), 1261);
        // The magnitude of a 2 ms pulse falls as |sinc(f τ)|: at 250 Hz, sin(π/2)/(π/2).
        let k = (250.0 / s.df) as usize;
        assert!((s.values[k].norm() / 20.0 - 2.0 / PI).abs() < 2e-3, "{}", s.values[k].norm());
    }

    #[test]
    fn two_spectra_in_one_fft_match_the_signal_module() {
        let dt = 1.0 / 12_000.0;
        let force: Vec<f64> = (0..7000).map(|i| 50_000.0 + 3_000.0 * ((i as f64 * 0.37).sin() + (i as f64 * 0.011).cos())).collect();
        let rec = ForceRecord { dt, force, static_force: Some(50_000.0) };
        let ([a, b], same) = force_spectra(&rec, 0.25, 315.0, 0.05, 0.1).unwrap();
        let (a0, same0) = force_spectrum(&rec, 0.25, 315.0, 0.05).unwrap();
        let b0 = spectrum(&dynamic_part_with(&rec, 0.05, 0.1), dt, 48_000);
        let b0 = Spectrum { df: b0.df, values: b0.values[..a0.values.len()].to_vec() };
        assert!(same && same0 && a.df == a0.df && a.values.len() == a0.values.len());
        let scale = a0.values.iter().map(|v| v.norm()).fold(0.0, f64::max);
        for k in 0..a.values.len() {
            assert!((a.values[k] - a0.values[k]).norm() < 1e-9 * scale && (b.values[k] - b0.values[k]).norm() < 1e-9 * scale, "{k}");
        }
    }

    #[test]
    fn uneven_history_is_resampled() {
        let time: Vec<f64> = (0..100).map(|i| i as f64 * 0.001 + if i == 50 { 0.0005 } else { 0.0 }).collect();
        let force: Vec<f64> = time.iter().map(|t| 1000.0 + t).collect();
        let r = ForceRecord::from_history(&ForceHistory { time, force }).unwrap();
        assert!((r.dt - 0.0005).abs() < 1e-12);
        assert!((r.force[10] - (1000.0 + 0.005)).abs() < 1e-9);
        let uniform = ForceHistory { time: (0..20).map(|i| i as f64 * 0.01).collect(), force: vec![1.0; 20] };
        assert!((ForceRecord::from_history(&uniform).unwrap().dt - 0.01).abs() < 1e-12);
    }
}
