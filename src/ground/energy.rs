//! Interpolation of the smooth transfer functions in frequency, and band energies of sums of
//! delayed spectra.
//!
//! A train's response is Σ_k B_k(f) e^{−i2πf τ_k}: smooth amplitudes B_k times the delays τ_k of the
//! wheelsets. Its band energy 2∫|Σ_k …|² df is summed over pairs, Σ_{k,m} ∫ B_k B_m* e^{−i2πf(τ_k−τ_m)},
//! with Filon weights (exact for amplitudes linear between grid points), so the comb filtering of the
//! axle pattern is integrated exactly however fine it is.

use super::grid::{e01, e01_with};
use crate::interp::{self, lerp};
use crate::signal::{cis, Band};
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// A log-uniform frequency grid f_i = f_0 r^i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogGrid {
    pub f0: f64,
    pub ln_ratio: f64,
    pub n: usize,
}

impl LogGrid {
    /// From the first and last frequency [Hz] and the number of points (≥ 2).
    pub fn new(f_first: f64, f_last: f64, n: usize) -> Self {
        let n = n.max(2);
        Self { f0: f_first, ln_ratio: (f_last / f_first).ln() / (n - 1) as f64, n }
    }

    pub fn frequencies(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.f0 * (self.ln_ratio * i as f64).exp()).collect()
    }

    /// Interval index i and the fraction t ∈ [0, 1] in ln f of `f` (clamped to the grid).
    pub fn locate(&self, f: f64) -> (usize, f64) {
        let u = ((f / self.f0).ln() / self.ln_ratio).clamp(0.0, (self.n - 1) as f64);
        let i = (u.floor() as usize).min(self.n - 2);
        (i, u - i as f64)
    }
}

/// An ascending frequency grid [Hz] located by bisection in ln f.
#[derive(Debug, Clone, PartialEq)]
pub struct FreqGrid {
    f: Vec<f64>,
    ln_f: Vec<f64>,
}

impl FreqGrid {
    /// From ascending positive frequencies (at least 2).
    pub fn new(f: Vec<f64>) -> Self {
        let ln_f = f.iter().map(|x| x.ln()).collect();
        Self { f, ln_f }
    }

    pub fn frequencies(&self) -> &[f64] {
        &self.f
    }

    /// Interval index and fraction in ln f (clamped to the grid).
    pub fn locate(&self, f: f64) -> (usize, f64) {
        let n = self.f.len();
        if n < 2 {
            return (0, 0.0);
        }
        let l = f.ln();
        let i = interp::interval(&self.ln_f, l);
        let t = interp::fraction(&self.ln_f, i, l).clamp(0.0, 1.0);
        (i, t)
    }
}

/// A complex function of frequency stored as ln|z| and unwrapped phase, interpolated linearly in
/// ln f: right for transfer functions whose magnitude varies by decades and whose phase turns steadily.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarSeries {
    ln_mag: Vec<f64>,
    phase: Vec<f64>,
}

impl PolarSeries {
    pub fn new(values: &[C]) -> Self {
        Self::from_polar(values.iter().map(|&z| polar(z)))
    }

    /// From (ln|z|, arg z) per frequency, the phase in any branch: it is unwrapped here.
    pub fn from_polar(values: impl ExactSizeIterator<Item = (f64, f64)>) -> Self {
        let mut ln_mag = Vec::with_capacity(values.len());
        let mut phase: Vec<f64> = Vec::with_capacity(values.len());
        for (m, p) in values {
            ln_mag.push(m);
            let p = match phase.last() {
                Some(&q) => q + wrap(p - q),
                None => p,
            };
            phase.push(p);
        }
        Self { ln_mag, phase }
    }

    pub fn at(&self, (i, t): (usize, f64)) -> C {
        let m = lerp(self.ln_mag[i], self.ln_mag[i + 1], t);
        let p = lerp(self.phase[i], self.phase[i + 1], t);
        cis(p) * m.exp()
    }

    pub fn magnitude_at(&self, (i, t): (usize, f64)) -> f64 {
        lerp(self.ln_mag[i], self.ln_mag[i + 1], t).exp()
    }
}

/// (ln|z|, arg z) as [`PolarSeries`] stores z (|z| floored at 1e-300).
pub fn polar(z: C) -> (f64, f64) {
    (z.norm().max(1e-300).ln(), z.arg())
}

fn wrap(mut d: f64) -> f64 {
    while d > PI {
        d -= 2.0 * PI;
    }
    while d < -PI {
        d += 2.0 * PI;
    }
    d
}

/// ∫_a^b [φ_a, φ_b](f) e^{−i2πfτ} df for the linear hat functions of [a, b].
fn panel(a: f64, b: f64, tau: f64) -> (C, C) {
    let h = b - a;
    let y = -2.0 * PI * tau;
    let (e0, e1) = e01(y * h);
    let ph = cis(y * a) * h;
    (ph * (e0 - e1), ph * e1)
}

/// [`panel`] with the phases e^{−i2πaτ} and e^{−i2πbτ} given.
#[inline]
fn panel_with(a: f64, b: f64, tau: f64, phase_a: C, phase_b: C) -> (C, C) {
    let h = b - a;
    let (e0, e1) = e01_with(-2.0 * PI * tau * h, || phase_b * phase_a.conj());
    let ph = phase_a * h;
    (ph * (e0 - e1), ph * e1)
}

/// Linear interpolation of the columns of `b` (b[k][i] at f[i]) at f in [f[i], f[i+1]].
fn lerp_columns(b: &[Vec<C>], i: usize, t: f64, out: &mut Vec<C>) {
    out.clear();
    out.extend(b.iter().map(|v| lerp(v[i], v[i + 1], t)));
}

/// Band energies 2∫_band |Σ_k B_k(f) e^{−i2πf τ_k}|² df for amplitudes `b[k][i]` sampled on the
/// ascending grid `f`, linear between samples; parts of a band outside the grid count as zero.
pub fn delayed_sum_energy(f: &[f64], b: &[Vec<C>], tau: &[f64], bands: &[Band]) -> Vec<f64> {
    DelayedSumWeights::new(f, tau, bands).energies(b)
}

/// What [`delayed_sum_energy`] needs of the grid `f`, the delays τ_k and the bands, apart from the
/// amplitudes: each band's panels (the grid intervals it covers, clipped to it) and each panel's
/// Filon weights of every pair k < m. Made once, it serves every set of amplitudes on the same
/// grid and delays (a map's receivers share the force frequencies and the wheelsets' delays).
#[derive(Debug, Clone, Default)]
pub struct DelayedSumWeights {
    nk: usize,
    bands: usize,
    /// Per band, the range of its panels in `panels`.
    band_panels: Vec<std::ops::Range<usize>>,
    panels: Vec<Panel>,
    /// Per panel, the weights (start, end) of the pairs k < m in order.
    pair_weights: Vec<(C, C)>,
}

/// The part [a, c] of grid interval `i` in a band: the fractions of a and c in it, and c − a.
#[derive(Debug, Clone, Copy)]
struct Panel {
    i: usize,
    ta: f64,
    tc: f64,
    width: f64,
}

impl DelayedSumWeights {
    pub fn new(f: &[f64], tau: &[f64], bands: &[Band]) -> Self {
        let nk = tau.len();
        let mut out = Self { nk, bands: bands.len(), ..Self::default() };
        if f.len() < 2 || nk == 0 {
            return out;
        }
        // The wheelsets' phases e^{−i2πfτ_k} at the ends of the panel: a pair's is a product of two,
        // so a panel costs nk complex exponentials rather than one per pair (the start's are the
        // previous panel's end's inside a band).
        let (mut pa, mut pc) = (vec![C::default(); nk], vec![C::default(); nk]);
        let phases = |f: f64, p: &mut [C]| {
            for (p, t) in p.iter_mut().zip(tau) {
                *p = cis(-2.0 * PI * f * t);
            }
        };
        for band in bands {
            let start = out.panels.len();
            let mut at = f64::NAN;
            // The intervals that can overlap the band.
            let first = f.partition_point(|&x| x <= band.lower).saturating_sub(1);
            for i in first..f.len() - 1 {
                if f[i] >= band.upper {
                    break;
                }
                let (a, c) = (f[i].max(band.lower), f[i + 1].min(band.upper));
                if c <= a || f[i + 1] <= f[i] || c.is_nan() {
                    continue;
                }
                let h = f[i + 1] - f[i];
                if a == at {
                    std::mem::swap(&mut pa, &mut pc);
                } else {
                    phases(a, &mut pa);
                }
                phases(c, &mut pc);
                at = c;
                out.panels.push(Panel { i, ta: (a - f[i]) / h, tc: (c - f[i]) / h, width: c - a });
                for k in 0..nk {
                    for m in k + 1..nk {
                        out.pair_weights.push(panel_with(a, c, tau[k] - tau[m], pa[k] * pa[m].conj(), pc[k] * pc[m].conj()));
                    }
                }
            }
            out.band_panels.push(start..out.panels.len());
        }
        out
    }

    /// [`delayed_sum_energy`] of the amplitudes `b[k][i]` (one row per delay, on the grid).
    pub fn energies(&self, b: &[Vec<C>]) -> Vec<f64> {
        let mut out = vec![0.0; self.bands];
        let nk = self.nk;
        if self.panels.is_empty() || b.len() != nk {
            return out;
        }
        let pairs = nk * (nk - 1) / 2;
        let (mut ba, mut bb) = (Vec::with_capacity(nk), Vec::with_capacity(nk));
        for (e, range) in out.iter_mut().zip(&self.band_panels) {
            let mut acc = 0.0;
            for (p, panel) in self.panels[range.clone()].iter().enumerate().map(|(j, p)| (range.start + j, p)) {
                lerp_columns(b, panel.i, panel.ta, &mut ba);
                lerp_columns(b, panel.i, panel.tc, &mut bb);
                let mut w = self.pair_weights[p * pairs..(p + 1) * pairs].iter();
                for k in 0..nk {
                    acc += 0.5 * (ba[k].norm_sqr() + bb[k].norm_sqr()) * panel.width;
                    for m in k + 1..nk {
                        let (wa, wb) = w.next().copied().unwrap_or_default();
                        acc += 2.0 * (wa * ba[k] * ba[m].conj() + wb * bb[k] * bb[m].conj()).re;
                    }
                }
            }
            *e = 2.0 * acc;
        }
        out
    }
}

/// Band energies 2∫_band A(f) Σ_d w_d cos(2πf τ_d) df for a real amplitude `a` on the ascending grid
/// `f` (linear between samples) and delays τ_d with weights w_d (the distinct differences of a
/// delayed sum of identical terms, each with its multiplicity).
pub fn cosine_sum_energy(f: &[f64], a: &[f64], terms: &[(f64, f64)], bands: &[Band]) -> Vec<f64> {
    let mut out = vec![0.0; bands.len()];
    if f.len() < 2 {
        return out;
    }
    for (e, band) in out.iter_mut().zip(bands) {
        let mut acc = 0.0;
        for i in 0..f.len() - 1 {
            let (lo, hi) = (f[i].max(band.lower), f[i + 1].min(band.upper));
            if hi <= lo || f[i + 1] <= f[i] || hi.is_nan() {
                continue;
            }
            let h = f[i + 1] - f[i];
            let (va, vb) = (a[i] + (a[i + 1] - a[i]) * (lo - f[i]) / h, a[i] + (a[i + 1] - a[i]) * (hi - f[i]) / h);
            for &(tau, w) in terms {
                let (wa, wb) = panel(lo, hi, tau);
                acc += w * (wa.re * va + wb.re * vb);
            }
        }
        *e = 2.0 * acc;
    }
    out
}

/// The distinct differences τ_j − τ_m ≥ 0 of a set of delays with their multiplicities in
/// |Σ_j e^{−iωτ_j}|² = Σ_d w_d cos(ωτ_d): w_0 = N, w_d = 2 × (number of pairs with that difference).
pub fn difference_terms(tau: &[f64]) -> Vec<(f64, f64)> {
    let mut d: Vec<f64> = Vec::new();
    for j in 0..tau.len() {
        for m in j + 1..tau.len() {
            d.push((tau[j] - tau[m]).abs());
        }
    }
    d.sort_by(f64::total_cmp);
    let mut out = vec![(0.0, tau.len() as f64)];
    for x in d {
        match out.last_mut() {
            Some((y, w)) if (x - *y).abs() <= 1e-9 * x.max(1.0) && *y > 0.0 => *w += 2.0,
            _ if x <= 1e-12 => out[0].1 += 2.0,
            _ => out.push((x, 2.0)),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 2∫_band |Σ_k B_k(f) e^{−i2πfτ_k}|² df by brute force on a very fine grid, B_k linear between
    /// the samples of `f`.
    fn dense(f: &[f64], b: &[Vec<C>], tau: &[f64], band: &Band) -> f64 {
        let n = 400_000;
        let (lo, hi) = (band.lower, band.upper);
        let h0 = f[1] - f[0];
        let mut want = 0.0;
        for i in 0..=n {
            let x = lo + (hi - lo) * i as f64 / n as f64;
            let j = (((x - f[0]) / h0).floor() as usize).min(f.len() - 2);
            let t = (x - f[j]) / h0;
            let mut s = C::default();
            for k in 0..b.len() {
                let a = b[k][j] + (b[k][j + 1] - b[k][j]) * t;
                s += a * C::new(0.0, -2.0 * PI * x * tau[k]).exp();
            }
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            want += w * s.norm_sqr() * (hi - lo) / n as f64;
        }
        2.0 * want
    }

    #[test]
    fn delayed_sum_energy_matches_a_dense_direct_integration() {
        // Delays of an axle pattern at 22 m/s: the comb (1/Δτ ≈ 1 Hz) is finer than the 0.5 Hz grid,
        // and the pair sum is exact when the amplitudes are constant over each panel.
        let tau = [0.0, 2.56 / 22.0, 19.0 / 22.0];
        let band = Band::new(12);
        let f: Vec<f64> = (0..=40).map(|i| 10.0 + 0.5 * i as f64).collect();
        let cst: Vec<Vec<C>> = (0..3).map(|k| vec![C::new(1.0 + k as f64, 0.5 - k as f64); f.len()]).collect();
        let got = delayed_sum_energy(&f, &cst, &tau, std::slice::from_ref(&band))[0];
        let want = dense(&f, &cst, &tau, &band);
        assert!((got / want - 1.0).abs() < 1e-6, "{got} vs {want}");
        // Smoothly varying amplitudes converge at second order in the grid step.
        let amp = |k: usize, f: f64| C::new(1.0 + 0.1 * f + k as f64, 0.3 * f - 2.0 * k as f64);
        let f: Vec<f64> = (0..=400).map(|i| 10.0 + 0.05 * i as f64).collect();
        let b: Vec<Vec<C>> = (0..3).map(|k| f.iter().map(|&x| amp(k, x)).collect()).collect();
        let got = delayed_sum_energy(&f, &b, &tau, std::slice::from_ref(&band))[0];
        let want = dense(&f, &b, &tau, &band);
        assert!((got / want - 1.0).abs() < 1e-4, "{got} vs {want}");
    }

    /// Weights made once serve several amplitude sets: each band's energy is the dense integral
    /// over the part of the band the grid covers (a band below the grid has none, one across the
    /// grid's end counts up to it).
    #[test]
    fn delayed_sum_weights_serve_many_amplitudes_and_clip_bands_to_the_grid() {
        let tau = [0.0, 2.56 / 22.0, 19.0 / 22.0, 21.56 / 22.0];
        let f: Vec<f64> = (0..=26).map(|i| 10.0 + 0.25 * i as f64).collect();
        let bands = [Band::new(8), Band::new(11), Band::new(12)];
        let w = DelayedSumWeights::new(&f, &tau, &bands);
        for shift in [0.0, 1.7] {
            // Constant amplitudes: the pair sums are exact, so the tolerance is the dense sum's.
            let b: Vec<Vec<C>> = (0..4).map(|k| vec![C::new(1.0 + k as f64 + shift, shift - 0.7 * k as f64); f.len()]).collect();
            let got = w.energies(&b);
            assert_eq!(got[0], 0.0, "band 8 lies below the grid");
            assert!(bands[2].lower < f[26] && f[26] < bands[2].upper);
            for (g, band) in got.iter().zip(&bands).skip(1) {
                let inside = Band { upper: band.upper.min(f[26]), ..band.clone() };
                let want = dense(&f, &b, &tau, &inside);
                assert!((g / want - 1.0).abs() < 1e-6, "band {}: {g} vs {want}", band.index);
            }
        }
    }

    #[test]
    fn cosine_terms_reproduce_the_delayed_sum() {
        let tau = [0.0, 0.1, 0.9, 1.0];
        let terms = difference_terms(&tau);
        for w in [0.3, 7.0, 40.0] {
            let direct: C = tau.iter().map(|t| C::new(0.0, -w * t).exp()).sum();
            let via: f64 = terms.iter().map(|(d, m)| m * (w * d).cos()).sum();
            assert!((direct.norm_sqr() - via).abs() < 1e-12, "{w}");
        }
        // 0.1 appears twice (0.1−0 and 1.0−0.9).
        assert!(terms.iter().any(|&(d, m)| (d - 0.1).abs() < 1e-12 && m == 4.0), "{terms:?}");
    }

    #[test]
    fn polar_interpolation_follows_a_turning_phase() {
        let g = LogGrid::new(10.0, 100.0, 41);
        let fs = g.frequencies();
        let h = |f: f64| C::from_polar(1e-9 / f, -0.3 * f);
        let s = PolarSeries::new(&fs.iter().map(|&f| h(f)).collect::<Vec<_>>());
        for f in [10.0, 13.3, 57.0, 99.9] {
            let z = s.at(g.locate(f));
            assert!((z - h(f)).norm() < 0.02 * h(f).norm(), "{f}: {z} vs {}", h(f));
        }
    }
}
