//! The receiver time history: the vertical ground velocity (and acceleration) over the passage,
//! synthesized from the complex spectra of both parts with their phases (issue 11 item 1).
//!
//! * Time origin: the leading wheelset at the crossing (x = 0); samples t_i = t_0 + iΔt, t_0 a
//!   multiple of Δt (so t = 0 is a sample).
//! * Sampling: f_s ≥ max(1 kHz, 4 f_hi) (f_hi: upper edge of the highest band; rounded up to 100 Hz),
//!   adjusted so that the roughness period 1/Δf_r holds a whole number of samples.
//! * Band limit: the spectrum is the model's within [f_lo, f_hi] (edges of the ground bands) and
//!   zero outside: below f_lo the model has no transfer functions, so nothing is invented there
//!   (no taper, no extrapolation). Bins straddling an edge are weighted by √(overlap), so the
//!   record's energy is the band integral. The price is a ring at the band edges (Gibbs).
//! * Quasi-static part: V(f) = iω ũ_g(ω/c) P0/c Σ_j e^{−iω(x_r + a_j)/c} on the record's own grid
//!   Δf = 1/(NΔt), ũ_g interpolated in magnitude and unwrapped phase (`PolarSeries`); zero in the
//!   bands whose quasi-static value is below the quadrature's noise floor (there the band levels show
//!   an upper bound; the time history carries nothing). One inverse FFT.
//! * Dynamic part: Σ_k v_k(t − τ_k) where v_k is one period (1/Δf_r, at most 8 s) of the inverse
//!   FFT of B_k on the roughness grid k·Δf_r — exact at every roughness frequency, no interpolation
//!   in frequency — placed at the wheelset's delay τ_k (integer samples; the sub-sample rest as a
//!   phase). The period starts 1/8 period before the force record's first sample.
//! * Velocity and acceleration come from one complex inverse FFT (x = v + i a, A = iωV).
//! * The parts add coherently here; the band levels add them in energy (see docs/model.md).
//! * Record: the passage window [(x_r − d)/c, (x_r + L + d)/c] (its length is the default
//!   averaging time) with max(2 s, 2/f_lo) either side, and every wheelset's dynamic period; the
//!   length is rounded up to a 2·3·5-smooth number of samples, at most [`MAX_SAMPLES`].

use super::energy::PolarSeries;
use super::response::{DynamicAmplitudes, GroundTransfer, TrainTransfer};
use super::transfer::QuasiStatic;
use super::TimeHistory;
use crate::scenario::Scenario;
use crate::signal::fft::{fast_length, inverse_dft_in_place};
use crate::signal::Band;
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// Most samples of a time history (≈ 55 s at 1.2 kHz); longer passages are not synthesized.
pub const MAX_SAMPLES: usize = 65_536;
/// Longest kept period of a wheelset's dynamic response [s].
const MAX_DYNAMIC_WINDOW: f64 = 8.0;
/// Lowest sampling rate [Hz].
const MIN_SAMPLING: f64 = 1000.0;

/// The dynamic part's input: its amplitudes and when the leading wheelset is at the crossing in
/// their time base [s].
#[derive(Debug, Clone, Copy)]
pub struct DynamicPart<'a> {
    pub amplitudes: &'a DynamicAmplitudes,
    pub crossing_time_s: f64,
}

/// Sampling and record of a time history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Record {
    pub dt: f64,
    pub t0: f64,
    pub n: usize,
}

/// Energy weights w_n ∈ [0, 1] of the bins f_n = nΔf (n < `len`, each standing for f_n ± Δf/2):
/// the fraction of the bin inside the union of `intervals` (disjoint).
pub fn bin_weights(df: f64, len: usize, intervals: &[(f64, f64)]) -> Vec<f64> {
    let mut w = vec![0.0; len];
    for &(lo, hi) in intervals {
        if !(hi > lo) {
            continue;
        }
        let n0 = ((lo / df - 0.5).floor().max(0.0)) as usize;
        let n1 = (((hi / df) + 0.5).ceil() as usize).min(len.saturating_sub(1));
        for (n, wn) in w.iter_mut().enumerate().take(n1 + 1).skip(n0) {
            let f = n as f64 * df;
            let (a, b) = ((f - 0.5 * df).max(lo).max(0.0), (f + 0.5 * df).min(hi));
            if b > a {
                *wn += (b - a) / df;
            }
        }
    }
    w
}

/// Merges adjacent bands into disjoint intervals [Hz].
fn intervals(bands: &[&Band]) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for b in bands {
        match out.last_mut() {
            Some((_, hi)) if (b.lower - *hi).abs() <= 1e-9 * b.lower => *hi = b.upper,
            _ => out.push((b.lower, b.upper)),
        }
    }
    out
}

/// Sampling and record-length settings of the synthesis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Lowest sampling rate [Hz] (raised to 4 f_hi and to a multiple of 100 Hz).
    pub min_sampling_hz: f64,
    /// Record before and after the passage window [s]: this, or twice its half over f_lo if longer.
    pub margin_s: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self { min_sampling_hz: MIN_SAMPLING, margin_s: 4.0 }
    }
}

/// The receiver time history of both parts (the dynamic one when given), or why it is not made.
pub fn synthesize(
    t: &GroundTransfer,
    tt: &TrainTransfer,
    s: &Scenario,
    quasi_static_below_noise: &[bool],
    dynamic: Option<DynamicPart>,
) -> Result<TimeHistory, String> {
    synthesize_with(t, tt, s, quasi_static_below_noise, dynamic, Options::default())
}

/// [`synthesize`] with other sampling and record settings (for convergence checks).
pub fn synthesize_with(
    t: &GroundTransfer,
    tt: &TrainTransfer,
    s: &Scenario,
    quasi_static_below_noise: &[bool],
    dynamic: Option<DynamicPart>,
    opts: Options,
) -> Result<TimeHistory, String> {
    synthesize_loads(t, MovingLoads { offsets: &tt.offsets, quasi_static: &tt.quasi_static }, s, quasi_static_below_noise, dynamic, opts)
}

/// The wheelsets' offsets a_j [m] and the quasi-static receiver response per unit load at β = ω/c
/// on the transfer functions' grid: what the quasi-static part needs of a [`TrainTransfer`] (a map
/// has one per distance, shared by every x).
#[derive(Debug, Clone, Copy)]
pub struct MovingLoads<'a> {
    pub offsets: &'a [f64],
    pub quasi_static: &'a [QuasiStatic],
}

/// [`synthesize_with`] from the moving loads' parts.
pub fn synthesize_loads(
    t: &GroundTransfer,
    loads: MovingLoads,
    s: &Scenario,
    quasi_static_below_noise: &[bool],
    dynamic: Option<DynamicPart>,
    opts: Options,
) -> Result<TimeHistory, String> {
    let (Some(first), Some(last)) = (t.bands.first(), t.bands.last()) else {
        return Err("no ground bands".into());
    };
    let (f_lo, f_hi) = (first.lower, last.upper);
    let c = s.speed;
    let fs_min = (opts.min_sampling_hz.max(4.0 * f_hi) / 100.0).ceil() * 100.0;
    // The dynamic part's roughness grid: its period sets Δt.
    let grid = match dynamic {
        Some(d) => Some(roughness_grid(d.amplitudes)?),
        None => None,
    };
    let dt = match &grid {
        Some((df_r, _)) => {
            let n_r = (fs_min / *df_r).ceil();
            if n_r > 4.0 * MAX_SAMPLES as f64 {
                return Err(format!("the roughness grid's period 1/Δf = {:.0} s is too long to synthesize", 1.0 / *df_r));
            }
            1.0 / (*df_r * n_r)
        }
        None => 1.0 / fs_min,
    };
    let offsets = loads.offsets;
    let a_last = offsets.iter().copied().fold(0.0, f64::max);
    let (x_r, d) = (s.receiver.along_track, s.receiver.distance);
    let train = f64::from(s.vehicle.vehicles) * s.vehicle.length();
    let margin = opts.margin_s.max(opts.margin_s / 2.0 / f_lo);
    let (mut start, mut end) = ((x_r - d) / c - margin, (x_r + train.max(a_last) + d) / c + margin);
    let (period, window, lead) = match (dynamic, &grid) {
        (Some(dp), Some((df_r, _))) => {
            let p = 1.0 / *df_r;
            let w = p.min(MAX_DYNAMIC_WINDOW);
            let lead = (dp.crossing_time_s + p / 8.0).clamp(0.0, 0.5 * w);
            let tau_max = dp.amplitudes.tau.iter().copied().fold(0.0, f64::max);
            start = start.min(-lead);
            end = end.max(tau_max - lead + w);
            (p, w, lead)
        }
        _ => (0.0, 0.0, 0.0),
    };
    let t0 = (start / dt).floor() * dt;
    let needed = ((end - t0) / dt).ceil() + 1.0;
    if !(needed.is_finite() && needed <= MAX_SAMPLES as f64) {
        return Err(format!(
            "the passage needs {:.0} s of record ({needed:.0} samples at {:.0} Hz; at most {MAX_SAMPLES})",
            end - start,
            1.0 / dt
        ));
    }
    let n = fast_length(needed as usize);
    if n > MAX_SAMPLES {
        return Err(format!("the passage needs more than {MAX_SAMPLES} samples"));
    }
    let rec = Record { dt, t0, n };
    let (mut v_qs, mut a_qs) = (vec![0.0; n], vec![0.0; n]);
    quasi_static(t, loads, s, quasi_static_below_noise, rec, &mut v_qs, &mut a_qs);
    let (mut v_dyn, mut a_dyn) = (vec![0.0; n], vec![0.0; n]);
    if let (Some(dp), Some((df_r, bins))) = (dynamic, grid) {
        dynamic_part(dp, df_r, &bins, period, window, lead, rec, &mut v_dyn, &mut a_dyn);
    }
    let velocity = v_qs.iter().zip(&v_dyn).map(|(a, b)| a + b).collect();
    let acceleration = a_qs.iter().zip(&a_dyn).map(|(a, b)| a + b).collect();
    Ok(TimeHistory {
        t_s: (0..n).map(|i| t0 + i as f64 * dt).collect(),
        velocity_m_per_s: velocity,
        quasi_static_m_per_s: v_qs,
        dynamic_m_per_s: if dynamic.is_some() { v_dyn } else { Vec::new() },
        plain_line_m_per_s: Vec::new(),
        acceleration_m_per_s2: acceleration,
        band_limits_hz: [f_lo, f_hi],
    })
}

/// Δf_r and the bin index of every amplitude frequency (f = n Δf_r, as stage 2's grid).
fn roughness_grid(d: &DynamicAmplitudes) -> Result<(f64, Vec<usize>), String> {
    let f = &d.f_hz;
    if f.len() < 2 {
        return Err("the equivalent roughness has fewer than two frequencies in the ground bands".into());
    }
    let df = f[1] - f[0];
    let bins: Vec<usize> = f.iter().map(|x| (x / df).round().max(0.0) as usize).collect();
    let uniform = df > 0.0 && f.iter().zip(&bins).all(|(x, &n)| (x - n as f64 * df).abs() <= 1e-6 * df);
    if !uniform {
        return Err("the equivalent roughness is not on a uniform grid k·Δf".into());
    }
    Ok((df, bins))
}

/// Fills x_j = v_j + i a_j of the real spectra V and iωV into `buf` (length N) from one-sided values
/// `v[n]` at bins n (0 < n < N/2), inverts and scales by Δf.
pub(super) fn invert(buf: &mut [C], df: f64) {
    inverse_dft_in_place(buf);
    for z in buf.iter_mut() {
        *z *= df;
    }
}

/// Puts the one-sided velocity spectrum value `v` at bin n, with its acceleration iωv, into the
/// two-sided buffer so that the inverse transform is v(t) + i a(t).
pub(super) fn put(buf: &mut [C], n: usize, v: C, omega: f64) {
    let a = C::new(0.0, omega) * v;
    let i = C::new(0.0, 1.0);
    let m = buf.len();
    buf[n] += v + i * a;
    buf[m - n] += v.conj() + i * a.conj();
}

fn quasi_static(t: &GroundTransfer, tt: MovingLoads, s: &Scenario, below: &[bool], rec: Record, v: &mut [f64], a: &mut [f64]) {
    let df = 1.0 / (rec.n as f64 * rec.dt);
    let resolved: Vec<&Band> = t.bands.iter().zip(below.iter().chain(std::iter::repeat(&false))).filter(|(_, b)| !**b).map(|(b, _)| b).collect();
    let w = bin_weights(df, rec.n.div_ceil(2), &intervals(&resolved));
    let values: Vec<C> = tt.quasi_static.iter().map(|q| q.value).collect();
    if values.len() < 2 || values.len() != t.grid.frequencies().len() {
        return;
    }
    let u = PolarSeries::new(&values);
    let (c, x_r) = (s.speed, s.receiver.along_track);
    let arrivals: Vec<f64> = tt.offsets.iter().map(|aj| (x_r + aj) / c).collect();
    moving_loads(|f| u.at(t.grid.locate(f)), &arrivals, s.static_wheel_load() / c, &w, rec, v, a);
}

/// Velocity and acceleration of identical moving loads: V(f) = iω K(f) · scale · Σ_j e^{−iω t_j}
/// (K the displacement kernel per unit load at β = ω/c, t_j each load's arrival over the receiver),
/// on the record's grid with energy weights `w` per bin. One inverse FFT.
fn moving_loads(kernel: impl Fn(f64) -> C, arrivals: &[f64], scale: f64, w: &[f64], rec: Record, v: &mut [f64], a: &mut [f64]) {
    let n = rec.n;
    let df = 1.0 / (n as f64 * rec.dt);
    // e^{−iω θ_j}, θ_j = t_j − t_0 (the record's start is the inverse FFT's t = 0), by recurrence.
    let step: Vec<C> = arrivals.iter().map(|tj| C::from_polar(1.0, -2.0 * PI * df * (tj - rec.t0))).collect();
    let mut phasor: Vec<C> = vec![C::new(1.0, 0.0); arrivals.len()];
    let mut buf = vec![C::default(); n];
    for (k, &wk) in w.iter().enumerate().take(n.div_ceil(2)) {
        if k > 0 && wk > 0.0 {
            let f = k as f64 * df;
            let omega = 2.0 * PI * f;
            let comb: C = phasor.iter().sum();
            put(&mut buf, k, C::new(0.0, omega) * kernel(f) * (scale * wk.sqrt()) * comb, omega);
        }
        for (p, st) in phasor.iter_mut().zip(&step) {
            *p *= st;
        }
    }
    invert(&mut buf, df);
    for ((z, v), a) in buf.iter().zip(v.iter_mut()).zip(a.iter_mut()) {
        *v = z.re;
        *a = z.im;
    }
}

#[allow(clippy::too_many_arguments)]
fn dynamic_part(dp: DynamicPart, df_r: f64, bins: &[usize], period: f64, window: f64, lead: f64, rec: Record, v: &mut [f64], a: &mut [f64]) {
    let amp = dp.amplitudes;
    let n_r = (period / rec.dt).round() as usize;
    let n_w = ((window / rec.dt).round() as usize).min(n_r);
    if n_r < 4 || bins.iter().any(|&b| 2 * b >= n_r) {
        return;
    }
    let mut buf = vec![C::default(); n_r];
    let last = bins.len() - 1;
    for (b, &tau) in amp.b.iter().zip(&amp.tau) {
        // Record time of sample 0 for this wheelset: t_rec = t − τ_k + t_c.
        let s0 = rec.t0 - tau + dp.crossing_time_s;
        let j0 = (s0 / rec.dt).floor();
        let phi = s0 - j0 * rec.dt;
        buf.iter_mut().for_each(|z| *z = C::default());
        let unit = std::iter::repeat(C::new(1.0, 0.0));
        let phases = amp.transfer_phase.iter().copied().chain(unit);
        for (m, ((&bin, &bk), ph)) in bins.iter().zip(b).zip(phases).enumerate() {
            if bin == 0 {
                continue;
            }
            // The end samples count half in the trapezoidal band energies: √½ in amplitude.
            let wt = if m == 0 || m == last { std::f64::consts::FRAC_1_SQRT_2 } else { 1.0 };
            let omega = 2.0 * PI * bin as f64 * df_r;
            put(&mut buf, bin, bk * ph * C::from_polar(wt, omega * phi), omega);
        }
        invert(&mut buf, df_r);
        // The kept period: t − τ_k ∈ [−lead, −lead + window).
        let i_lo = ((tau - lead - rec.t0) / rec.dt - 1e-9).ceil().max(0.0) as usize;
        let j0 = j0 as i64;
        for i in i_lo..(i_lo + n_w).min(rec.n) {
            let z = buf[(i as i64 + j0).rem_euclid(n_r as i64) as usize];
            v[i] += z.re;
            a[i] += z.im;
        }
    }
}

/// The energies [m²/s] behind the Parseval comparison of a time history with its band levels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parseval {
    /// ∫ v² dt of the quasi-static part, and the sum of its resolved bands (those not below the
    /// noise floor).
    pub quasi_static: (f64, f64),
    /// ∫ v² dt of the dynamic part and the sum of its bands (0, 0 without one).
    pub dynamic: (f64, f64),
    /// ∫ v² dt of the total (parts added coherently) and the sum of the total bands (parts added in
    /// energy, unresolved quasi-static bands at their noise floor).
    pub total: (f64, f64),
}

/// 10 log10(a/b) [dB].
pub fn db_ratio((a, b): (f64, f64)) -> f64 {
    10.0 * (a / b).log10()
}

/// ∫ x² dt of a uniformly sampled record.
pub fn energy(x: &[f64], dt: f64) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>() * dt
}

impl Parseval {
    /// The comparison for a stage-3 output carrying a time history (band energies from the levels:
    /// E = T v_ref² 10^(L/10)).
    pub fn of(g: &super::GroundOutput) -> Option<Self> {
        let h = g.time_history.as_ref()?;
        let dt = h.dt();
        let e = |l: f64| g.averaging_time_s * g.reference_m_per_s.powi(2) * 10f64.powf(l / 10.0);
        let qs_bands = g.quasi_static_db.iter().zip(g.quasi_static_below_noise.iter().chain(std::iter::repeat(&false))).filter(|(_, b)| !**b).map(|(l, _)| e(*l)).sum();
        Some(Self {
            quasi_static: (energy(&h.quasi_static_m_per_s, dt), qs_bands),
            dynamic: (energy(&h.dynamic_m_per_s, dt), g.dynamic_db.iter().map(|&l| e(l)).sum()),
            total: (energy(&h.velocity_m_per_s, dt), g.total_db.iter().map(|&l| e(l)).sum()),
        })
    }

    /// The coherent total against the energy sum of the synthesized parts [dB]: 10 log10 of
    /// ∫(v_qs + v_dyn)² / (∫v_qs² + ∫v_dyn²).
    pub fn coherence_db(&self) -> f64 {
        db_ratio((self.total.0, self.quasi_static.0 + self.dynamic.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A Gaussian spectrum K(f) = e^{−(f−f0)²/(2σ²)} (f > 0) has the signal
    /// x(τ) = 2√(2π) σ e^{−2π²σ²τ²} cos(2π f0 τ); its derivative is what the velocity of a
    /// displacement kernel K must be.
    const F0: f64 = 20.0;
    const SIGMA: f64 = 3.0;

    fn gauss(f: f64) -> f64 {
        (-(f - F0).powi(2) / (2.0 * SIGMA * SIGMA)).exp()
    }

    fn burst(tau: f64) -> f64 {
        let g = 2.0 * PI * PI * SIGMA * SIGMA;
        2.0 * (2.0 * PI).sqrt() * SIGMA * (-g * tau * tau).exp() * (2.0 * PI * F0 * tau).cos()
    }

    fn burst_rate(tau: f64) -> f64 {
        let g = 2.0 * PI * PI * SIGMA * SIGMA;
        let w = 2.0 * PI * F0;
        2.0 * (2.0 * PI).sqrt() * SIGMA * (-g * tau * tau).exp() * (-2.0 * g * tau * (w * tau).cos() - w * (w * tau).sin())
    }

    #[test]
    fn moving_loads_over_a_gaussian_kernel_give_the_closed_form_velocity() {
        // Two loads of P0/c = 2 over a kernel K(f) passing at 0.3 s and 0.8 s.
        let rec = Record { dt: 1.0 / 1200.0, t0: -1.5, n: 4800 };
        let w = bin_weights(1.0 / (rec.n as f64 * rec.dt), rec.n.div_ceil(2), &[(1.0, 200.0)]);
        let (mut v, mut a) = (vec![0.0; rec.n], vec![0.0; rec.n]);
        moving_loads(|f| C::new(gauss(f), 0.0), &[0.3, 0.8], 2.0, &w, rec, &mut v, &mut a);
        let peak = burst_rate(0.0).abs().max(2.0 * PI * F0 * burst(0.0));
        let (mut ev, mut ea) = (0.0f64, 0.0f64);
        for i in 1..rec.n - 1 {
            let t = rec.t0 + i as f64 * rec.dt;
            let want = 2.0 * (burst_rate(t - 0.3) + burst_rate(t - 0.8));
            ev = ev.max((v[i] - want).abs() / peak);
            // The acceleration is the velocity's derivative (central difference, O(Δt²)).
            ea = ea.max((a[i] - (v[i + 1] - v[i - 1]) / (2.0 * rec.dt)).abs() / (2.0 * PI * F0 * peak));
        }
        assert!(ev < 1e-9, "velocity off by {ev:e} of its peak");
        assert!(ea < 5e-3, "acceleration off by {ea:e}");
    }

    #[test]
    fn dynamic_part_places_each_wheelsets_response_at_its_delay() {
        // B_k(f) = K(f) e^{−iω t_k}: bursts at t_k in the force record's time base, which starts
        // t_c = 0.1 s before the crossing; wheelsets k at τ_k = 0, 0.46 s.
        let df = 0.25;
        let f_hz: Vec<f64> = (4..=1100).map(|n| n as f64 * df).collect();
        let t_k = [0.15, 0.25];
        let tau = vec![0.0, 0.46];
        let b = (0..2).map(|k| f_hz.iter().map(|&f| C::from_polar(gauss(f), -2.0 * PI * f * t_k[k])).collect()).collect();
        let amp = DynamicAmplitudes { f_hz, b, tau: tau.clone(), transfer_phase: Vec::new() };
        let dp = DynamicPart { amplitudes: &amp, crossing_time_s: 0.1 };
        let (df_r, bins) = roughness_grid(&amp).unwrap();
        let rec = Record { dt: 1.0 / 1200.0, t0: -1.0, n: 7200 };
        let (mut v, mut a) = (vec![0.0; rec.n], vec![0.0; rec.n]);
        dynamic_part(dp, df_r, &bins, 4.0, 4.0, 0.6, rec, &mut v, &mut a);
        let mut err = 0.0f64;
        for (i, vi) in v.iter().enumerate() {
            let t = rec.t0 + i as f64 * rec.dt;
            let want: f64 = (0..2).map(|k| burst(t - (t_k[k] - 0.1 + tau[k]))).sum();
            err = err.max((vi - want).abs() / burst(0.0));
        }
        assert!(err < 1e-9, "off by {err:e} of the peak");
    }

    #[test]
    fn bin_weights_count_the_overlap_of_each_bin() {
        let w = bin_weights(0.5, 10, &[(0.6, 1.6), (2.0, 2.2)]);
        // Bin 1 stands for [0.25, 0.75]: 0.15 of 0.5 inside; bin 3 for [1.25, 1.75]: 0.35; bin 4: 0.2.
        let want = [0.0, 0.3, 1.0, 0.7, 0.4, 0.0];
        for (got, want) in w.iter().zip(want) {
            assert!((got - want).abs() < 1e-12, "{w:?}");
        }
        let total: f64 = w.iter().sum::<f64>() * 0.5;
        assert!((total - 1.2).abs() < 1e-12);
    }
}
