//! The plain line's velocity at the receiver over the crossing's record (issue 25 item 1;
//! docs/model.md "Plain-line roughness"): per ground band b, stationary band-limited noise n_b(t)
//! modulated by the passage and scaled to the band's plain-line dynamic energy E_b
//! ([`super::plain_line::band_energies`]):
//!
//!   v_pl(t) = Σ_b g_b n_b(t) √e_b(t),   e_b(t) = Σ_j h_b(c t − a_j − x_r),
//!
//! with h_b(X) = |H_1(X)|² + |H_2(X)|² the power of the stationary rail-to-receiver transfers of a
//! load X metres along the track from the receiver (both rails rough alike and independently),
//! averaged over (at most two of) the receiver grid's frequencies in the band: the local mean square of the
//! wheelsets' forces summed incoherently as they move along the line. n_b has unit amplitude on each
//! bin of the band and phases uniform in [0, 2π) from xoshiro256** seeded by SplitMix64 with
//! [`SEED`] (the same numbers on every run and platform). After the sum the record's spectrum is
//! cleared outside the ground bands and rescaled band by band so that its band energies are E_b
//! (the modulation spreads each band's noise a little into its neighbours); the acceleration is iω
//! times the velocity's spectrum, from the same inverse FFT.
//!
//! Approximations: the envelope weights every wheelset alike and leaves out the cross terms of
//! wheelsets within the coupling length (E_b keeps them); the line's energy from beyond the record
//! (the train far away, long wavelengths with little damping) is folded into the record, whose share
//! of the line integral ∫h_b dX = K_11 + K_22 (Δ = 0) is reported per band.

use super::history::{invert, put};
use super::plain_line::LineKernels;
use super::response::GroundTransfer;
use super::TimeHistory;
use crate::signal::fft::{forward_dft_in_place, inverse_dft_in_place, Spectrum};
use crate::signal::levels::band_energy;
use crate::signal::Band;
use num_complex::Complex64;
use rand_xoshiro::rand_core::{Rng as _, SeedableRng};
use std::f64::consts::PI;

type C = Complex64;

/// The fixed seed of the plain line's phases.
pub const SEED: u64 = 0x2505_1A7E;
/// Node spacing of h_b(X) near the receiver [m] (a quarter of the shortest surface wavelength in
/// the ground bands of the presets, 200 m/s at 80 Hz).
const NEAR_STEP_M: f64 = 0.5;
/// Growth of the node spacing beyond the near range.
const FAR_RATIO: f64 = 1.04;
/// Step of the envelope in distance travelled [m]; linear in time between.
const ENVELOPE_STEP_M: f64 = 0.25;
/// Most receiver-grid frequencies averaged per band in h_b(X).
const BAND_SAMPLES: usize = 2;
/// Rescaling passes of the band energies (the bins straddling an inner band edge count in both).
const RESCALE_PASSES: usize = 4;

/// h_b(X) of every ground band on nodes X ≥ 0 (even in X), and the line integral ∫h_b dX over the
/// whole track from the β kernels.
#[derive(Debug, Clone)]
pub struct AlongTrackPower {
    /// Nodes [m], ascending from 0.
    pub x_m: Vec<f64>,
    /// `power[band][node]` [m²/N²].
    pub power: Vec<Vec<f64>>,
    /// ∫_{−∞}^{∞} h_b dX = K_11(0) + K_22(0) [m³/N²], band-averaged as `power`.
    pub line_integral: Vec<f64>,
}

impl AlongTrackPower {
    /// Nodes from 0 to `x_max` [m]: uniform to max(20 m, 2d), then growing by [`FAR_RATIO`]; the
    /// line integrals from `kernels` (those of `t`, with Δ = 0).
    pub fn compute(t: &GroundTransfer, kernels: &LineKernels, distance_m: f64, x_max: f64) -> Self {
        let x_m = Self::nodes(distance_m, x_max);
        let sols: Vec<_> = t.receiver_solutions().collect();
        let power = |i: usize, xs: &[f64], row: &mut [f64], m: f64| sols[i].receiver_along(xs, |q, (h1, h2)| row[q] += (h1.norm_sqr() + h2.norm_sqr()) / m);
        Self::with_power(t, x_m, power, |i| kernels.line_integral(i))
    }

    /// The nodes of [`AlongTrackPower::compute`] (those to a larger `x_max` begin with them).
    pub fn nodes(distance_m: f64, x_max: f64) -> Vec<f64> {
        let near = (2.0 * distance_m).max(20.0);
        let mut x_m = vec![0.0];
        while let Some(&x) = x_m.last().filter(|&&x| x < x_max) {
            x_m.push(if x < near { x + NEAR_STEP_M } else { x * FAR_RATIO });
        }
        x_m
    }

    /// Per ground band, the receiver-grid frequencies h_b averages: up to [`BAND_SAMPLES`] spread
    /// over the band (its nearest to the centre when none lies inside); the cost is theirs times
    /// the nodes.
    pub fn band_members(t: &GroundTransfer) -> Vec<Vec<usize>> {
        let freqs = t.receiver_grid.frequencies();
        t.bands
            .iter()
            .map(|b| {
                let inside: Vec<usize> = (0..freqs.len()).filter(|&i| freqs[i] >= b.lower && freqs[i] < b.upper).collect();
                let mut members: Vec<usize> = (0..BAND_SAMPLES.min(inside.len())).map(|q| inside[(2 * q + 1) * inside.len() / (2 * BAND_SAMPLES.min(inside.len()))]).collect();
                if members.is_empty() && !freqs.is_empty() {
                    let (i, x) = t.receiver_grid.locate(b.centre);
                    members.push(if x < 0.5 { i } else { (i + 1).min(freqs.len() - 1) });
                }
                members
            })
            .collect()
    }

    /// On the nodes `x_m`, from |H_1|² + |H_2|² of receiver-grid frequency i at the nodes, which
    /// `power(i, x_m, row, m)` adds into the band's row divided by its m members, and its line
    /// integral K_11(0) + K_22(0), `line(i)` (a map gives its distance's).
    pub fn with_power(t: &GroundTransfer, x_m: Vec<f64>, mut power: impl FnMut(usize, &[f64], &mut [f64], f64), line: impl Fn(usize) -> f64) -> Self {
        let members = Self::band_members(t);
        let (mut out, mut line_integral) = (Vec::with_capacity(members.len()), Vec::with_capacity(members.len()));
        for members in &members {
            let m = members.len().max(1) as f64;
            let mut p = vec![0.0; x_m.len()];
            let mut k = 0.0;
            for &i in members {
                power(i, &x_m, &mut p, m);
                k += line(i) / m;
            }
            out.push(p);
            line_integral.push(k);
        }
        Self { x_m, power: out, line_integral }
    }

    /// h_b(X), linear between the nodes, 0 beyond the last.
    pub fn at(&self, band: usize, x: f64) -> f64 {
        let x = x.abs();
        let xs = &self.x_m;
        if xs.len() < 2 || x >= xs[xs.len() - 1] {
            return 0.0;
        }
        let i = crate::interp::interval(xs, x);
        crate::interp::lerp(self.power[band][i], self.power[band][i + 1], crate::interp::fraction(xs, i, x))
    }

    /// ∫_{−x_max}^{x_max} h_b dX on the nodes (trapezoids) [m³/N²].
    pub fn node_integral(&self, band: usize) -> f64 {
        let p = &self.power[band];
        2.0 * self.x_m.windows(2).zip(p.windows(2)).map(|(x, y)| 0.5 * (y[0] + y[1]) * (x[1] - x[0])).sum::<f64>()
    }
}

/// The passage: the wheelsets' offsets a_j [m] (leading first, at x = 0 at t = 0), the speed c [m/s]
/// and the receiver's along-track position x_r [m].
#[derive(Debug, Clone, Copy)]
pub struct Passage<'a> {
    pub offsets: &'a [f64],
    pub speed: f64,
    pub along_track: f64,
}

impl Passage<'_> {
    /// The largest |X| = |c t − a_j − x_r| over the record [t_first, t_last].
    pub fn reach(&self, t_first: f64, t_last: f64) -> f64 {
        let a_max = self.offsets.iter().copied().fold(0.0, f64::max);
        (self.speed * t_first - a_max - self.along_track).abs().max((self.speed * t_last - self.along_track).abs())
    }
}

/// The plain line's part of a record.
#[derive(Debug, Clone, PartialEq)]
pub struct PlainLineSignal {
    /// Velocity [m/s] on the record's samples.
    pub velocity: Vec<f64>,
    /// Acceleration [m/s²] (iω times the velocity's spectrum).
    pub acceleration: Vec<f64>,
    /// Per band: the share of the line integral Σ_j ∫h_b dX that the record's passage covers.
    pub in_record_fraction: Vec<f64>,
}

/// The plain line's velocity and acceleration on the record (t_0, Δt, N) with band energies
/// `energies` [m²/s] in `bands` (those of `power`), phases from `seed`.
pub fn synthesize(power: &AlongTrackPower, bands: &[Band], energies: &[f64], passage: Passage, (t0, dt, n): (f64, f64, usize), seed: u64) -> PlainLineSignal {
    let mut rng = rand_xoshiro::Xoshiro256StarStar::seed_from_u64(seed);
    let df = 1.0 / (n as f64 * dt);
    let step = ((ENVELOPE_STEP_M / (passage.speed * dt)).floor() as usize).max(1);
    let mut buf = vec![C::default(); n];
    let mut sum = vec![C::default(); n];
    let wheelsets = passage.offsets.len().max(1) as f64;
    // Per band, the envelope on every `step`-th sample, and the record's share of the line integral.
    let mut in_record_fraction = vec![0.0; bands.len()];
    let envelopes: Vec<Vec<f64>> = (0..bands.len())
        .map(|b| {
            let envelope: Vec<f64> =
                (0..n / step + 2).map(|q| passage.offsets.iter().map(|a| power.at(b, passage.speed * (t0 + (q * step) as f64 * dt) - a - passage.along_track)).sum()).collect();
            let covered: f64 = envelope.iter().take(n.div_ceil(step)).sum::<f64>() * step as f64 * dt * passage.speed;
            in_record_fraction[b] = if power.line_integral[b] > 0.0 { covered / (wheelsets * power.line_integral[b]) } else { 0.0 };
            envelope
        })
        .collect();
    // The bands with energy, two at a time through one inverse FFT: both noises are real, so they
    // come out as its real and imaginary parts (each band's phases drawn in band order as before).
    let active: Vec<usize> = (0..bands.len()).filter(|&b| energies.get(b).is_some_and(|&e| e > 0.0)).collect();
    for pair in active.chunks(2) {
        buf.fill(C::default());
        for (slot, &b) in pair.iter().enumerate() {
            let unit = if slot == 0 { C::new(1.0, 0.0) } else { C::new(0.0, 1.0) };
            let (k_lo, k_hi) = bin_range(&bands[b], df, n);
            for k in k_lo..=k_hi {
                let w = overlap(&bands[b], k, df);
                // Drawn for every bin of the range, so that a band's phases do not depend on its weights.
                let phase = 2.0 * PI * uniform(&mut rng);
                if w > 0.0 {
                    let z = C::from_polar(w.sqrt(), phase);
                    buf[k] += unit * z;
                    buf[n - k] += unit * z.conj();
                }
            }
        }
        inverse_dft_in_place(&mut buf);
        let envelope = |slot: usize, i: usize| {
            let e = &envelopes[pair[slot.min(pair.len() - 1)]];
            let (q, r) = (i / step, (i % step) as f64 / step as f64);
            (e[q] + (e[q + 1] - e[q]) * r).max(0.0).sqrt()
        };
        let mut e = [0.0; 2];
        for (i, z) in buf.iter_mut().enumerate() {
            z.re *= envelope(0, i);
            z.im = if pair.len() == 2 { z.im * envelope(1, i) } else { 0.0 };
            e[0] += z.re * z.re;
            e[1] += z.im * z.im;
        }
        let g: [f64; 2] = std::array::from_fn(|slot| match pair.get(slot) {
            Some(&b) if e[slot] > 0.0 => (energies[b] / (e[slot] * dt)).sqrt(),
            _ => 0.0,
        });
        for (s, z) in sum.iter_mut().zip(&buf) {
            s.re += z.re * g[0] + z.im * g[1];
        }
    }
    // The record's spectrum, cleared outside the ground bands and rescaled to E_b.
    forward_dft_in_place(&mut sum);
    let mut spec = Spectrum { df, values: sum[..=n / 2].iter().map(|z| z * dt).collect() };
    let band_of: Vec<Option<usize>> = (0..spec.values.len()).map(|k| bands.iter().position(|b| spec.frequency(k) >= b.lower && spec.frequency(k) < b.upper)).collect();
    for (v, b) in spec.values.iter_mut().zip(&band_of) {
        if b.is_none() {
            *v = C::default();
        }
    }
    let mut gain = vec![1.0; bands.len()];
    for _ in 0..RESCALE_PASSES {
        for ((g, band), &target) in gain.iter_mut().zip(bands).zip(energies) {
            let got = band_energy(&spec, band);
            *g = if got > 0.0 { (target / got).sqrt() } else { 0.0 };
        }
        for (v, b) in spec.values.iter_mut().zip(&band_of) {
            if let Some(b) = b {
                *v *= gain[*b];
            }
        }
    }
    buf.fill(C::default());
    for (k, v) in spec.values.iter().enumerate().take(n.div_ceil(2)).skip(1) {
        if band_of[k].is_some() {
            put(&mut buf, k, *v, 2.0 * PI * spec.frequency(k));
        }
    }
    invert(&mut buf, df);
    PlainLineSignal { velocity: buf.iter().map(|z| z.re).collect(), acceleration: buf.iter().map(|z| z.im).collect(), in_record_fraction }
}

/// The bins k (0 < k < N/2) that overlap the band.
fn bin_range(band: &Band, df: f64, n: usize) -> (usize, usize) {
    let lo = ((band.lower / df - 0.5).floor().max(1.0)) as usize;
    let hi = (((band.upper / df) + 0.5).ceil() as usize).min(n.div_ceil(2) - 1);
    (lo, hi.max(lo))
}

/// The fraction of bin k (f_k ± Δf/2) inside the band.
fn overlap(band: &Band, k: usize, df: f64) -> f64 {
    let f = k as f64 * df;
    (((f + 0.5 * df).min(band.upper) - (f - 0.5 * df).max(band.lower)) / df).max(0.0)
}

/// Uniform on [0, 1) with 53 random bits.
fn uniform(rng: &mut rand_xoshiro::Xoshiro256StarStar) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Adds the plain line to a receiver record: `plain_line_m_per_s`, and into the velocity and the
/// acceleration (the record becomes the whole excitation). Returns the record's share of the line
/// integral per band.
pub fn add_to(h: &mut TimeHistory, t: &GroundTransfer, kernels: &LineKernels, passage: Passage, distance_m: f64, energies: &[f64], seed: u64) -> Vec<f64> {
    let (n, dt) = (h.t_s.len(), h.dt());
    let (Some(&first), Some(&last)) = (h.t_s.first(), h.t_s.last()) else { return Vec::new() };
    if n < 4 || !(dt > 0.0) {
        return Vec::new();
    }
    let power = AlongTrackPower::compute(t, kernels, distance_m, passage.reach(first, last) + 1.0);
    add_with(h, &power, &t.bands, passage, energies, seed)
}

/// [`add_to`] with the along-track power given (a map's, one per distance); an empty share when
/// the power's nodes do not reach the record's farthest wheelset.
pub fn add_with(h: &mut TimeHistory, power: &AlongTrackPower, bands: &[Band], passage: Passage, energies: &[f64], seed: u64) -> Vec<f64> {
    let (n, dt) = (h.t_s.len(), h.dt());
    let (Some(&first), Some(&last)) = (h.t_s.first(), h.t_s.last()) else { return Vec::new() };
    if n < 4 || !(dt > 0.0) || power.x_m.last().is_none_or(|&x| x < passage.reach(first, last)) {
        return Vec::new();
    }
    let pl = synthesize(power, bands, energies, passage, (first, dt, n), seed);
    for (v, p) in h.velocity_m_per_s.iter_mut().zip(&pl.velocity) {
        *v += p;
    }
    for (a, p) in h.acceleration_m_per_s2.iter_mut().zip(&pl.acceleration) {
        *a += p;
    }
    h.plain_line_m_per_s = pl.velocity;
    pl.in_record_fraction
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A flat h(X) = 1 inside |X| < 10 m over a 3-band record: the band energies of the result are
    /// the targets, the envelope confines the signal to when a wheelset is within 10 m, the same seed
    /// gives the same record bit for bit and another seed other phases with the same band energies.
    #[test]
    fn band_energies_are_the_targets_and_the_envelope_follows_the_passage() {
        let x_m: Vec<f64> = (0..=40).map(|i| i as f64 * 0.5).collect();
        let bands: Vec<Band> = (14..17).map(Band::new).collect();
        let mut power = AlongTrackPower {
            power: bands.iter().map(|_| x_m.iter().map(|&x| if x <= 10.0 { 1.0 } else { 0.0 }).collect()).collect(),
            x_m,
            line_integral: Vec::new(),
        };
        // 20.5 m: linear to 0 at the next node.
        power.line_integral = (0..3).map(|b| power.node_integral(b)).collect();
        let passage = Passage { offsets: &[0.0, 2.5], speed: 20.0, along_track: 0.0 };
        let (t0, dt, n) = (-4.0, 1.0 / 1000.0, 8000);
        let energies = [1e-8, 4e-8, 2e-8];
        let a = synthesize(&power, &bands, &energies, passage, (t0, dt, n), SEED);
        let sp = crate::signal::fft::spectrum(&a.velocity, dt, n);
        for (b, &e) in bands.iter().zip(&energies) {
            let got = band_energy(&sp, b);
            assert!((10.0 * (got / e).log10()).abs() < 0.01, "band {}: {got} vs {e}", b.label());
        }
        // The passage: wheelsets within 10 m of the receiver for t in (−0.5, 0.625) s.
        let energy = |lo: f64, hi: f64| a.velocity.iter().enumerate().filter(|(i, _)| (lo..hi).contains(&(t0 + *i as f64 * dt))).map(|(_, v)| v * v).sum::<f64>();
        let inside = energy(-0.5, 0.625);
        let outside = energy(-4.0, -1.0) + energy(1.2, 4.0);
        // (A rectangular envelope rings a little once band-limited.)
        assert!(outside < 5e-3 * inside, "outside {outside} vs inside {inside}");
        assert!(a.in_record_fraction.iter().all(|f| (f - 1.0).abs() < 0.02), "{:?}", a.in_record_fraction);
        let again = synthesize(&power, &bands, &energies, passage, (t0, dt, n), SEED);
        assert!(a.velocity.iter().zip(&again.velocity).all(|(x, y)| x.to_bits() == y.to_bits()));
        let other = synthesize(&power, &bands, &energies, passage, (t0, dt, n), SEED + 1);
        assert!(a.velocity != other.velocity);
        let so = crate::signal::fft::spectrum(&other.velocity, dt, n);
        for b in &bands {
            assert!((10.0 * (band_energy(&so, b) / band_energy(&sp, b)).log10()).abs() < 0.01);
        }
        // The acceleration is the velocity's derivative (central differences, O(Δt²) at ≤ 63 Hz).
        let peak = a.acceleration.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let worst = (1..n - 1).map(|i| (a.acceleration[i] - (a.velocity[i + 1] - a.velocity[i - 1]) / (2.0 * dt)).abs()).fold(0.0, f64::max);
        assert!(worst < 0.02 * peak, "{worst} vs {peak}");
    }

    /// h_b(X) from the receiver's inverse transforms is even in X, and its integral along the track
    /// on the nodes (to 3 km) is the line integral K_11(0) + K_22(0) of the β kernels.
    #[test]
    fn along_track_power_integrates_to_the_line_products() {
        let s = crate::scenario::Scenario::default();
        let t = GroundTransfer::compute(&s).unwrap();
        let sol = t.receiver_solutions().nth(10).unwrap();
        let (a, b) = (sol.receiver(7.3), sol.receiver(-7.3));
        assert!((a.0 - b.0).norm() < 1e-9 * a.0.norm() && (a.1 - b.1).norm() < 1e-9 * a.1.norm());
        let kernels = LineKernels::compute(&t, &[0.0], s.receiver.side, 0.0);
        let p = AlongTrackPower::compute(&t, &kernels, s.receiver.distance, 3000.0);
        let mut worst: f64 = 0.0;
        for i in 0..t.bands.len() {
            worst = worst.max((p.node_integral(i) / p.line_integral[i] - 1.0).abs());
        }
        eprintln!("node integral against the line products: worst {worst:.2e}");
        assert!(worst < 1e-3, "{worst}");
    }
}
