//! Band energies and levels, Parseval-consistent with the one-sided spectra of [`super::fft`]:
//! ∫ x² dt = 2 ∫_0^∞ |X(f)|² df, E_band = 2 ∫_band |X(f)|² df, L = 10 log10(E_band / (T ref²)).

use super::bands::Band;
use super::fft::Spectrum;
use crate::interp::{fraction, lerp};

/// Roughness level reference [m] (dB re 1 µm).
pub const ROUGHNESS_REFERENCE: f64 = 1e-6;
/// Force level reference [N] (dB re 1 N).
pub const FORCE_REFERENCE: f64 = 1.0;

/// 2 ∫ |X|² df over [band.lower, band.upper] for a uniform one-sided spectrum. Each bin stands for the
/// interval f_k ± df/2 clipped to [0, f_max], and bins straddling an edge count by their overlap, so
/// the energies of bands that tile [0, f_max] add up to the signal energy exactly.
pub fn band_energy(s: &Spectrum, band: &Band) -> f64 {
    interval_energy(s, band.lower, band.upper)
}

/// 2 ∫ |X|² df over [lo, hi] for a uniform one-sided spectrum (see [`band_energy`]).
pub fn interval_energy(s: &Spectrum, lo: f64, hi: f64) -> f64 {
    2.0 * interval_bins(s.values.len(), s.df, lo, hi).map(|(k, w)| s.values[k].norm_sqr() * w).sum::<f64>()
}

/// The bins k of a uniform one-sided spectrum of `n` bins spaced `df` [Hz] that [lo, hi] covers,
/// with the width [Hz] of each bin's cell (k ± ½) inside it: the rule of [`interval_energy`], for
/// sums of |X|² times anything else.
pub fn interval_bins(n: usize, df: f64, lo: f64, hi: f64) -> impl Iterator<Item = (usize, f64)> {
    let ok = n > 0 && df > 0.0 && hi > lo;
    let f_max = n.saturating_sub(1) as f64 * df;
    let (mut k_lo, mut k_hi) = if ok { (((lo / df - 0.5).floor().max(0.0)) as usize, (((hi / df) + 0.5).ceil() as usize).min(n - 1)) } else { (1, 0) };
    let width = move |k: usize| {
        let fk = k as f64 * df;
        (fk + 0.5 * df).min(f_max).min(hi) - (fk - 0.5 * df).max(0.0).max(lo)
    };
    // The cells with a part inside are contiguous: trim the ends, then map without a filter (a
    // filter made the compiler search each bin in lanes of 16, 35 ns a bin).
    while k_lo <= k_hi && !(width(k_lo) > 0.0) {
        k_lo += 1;
    }
    while k_hi > k_lo && !(width(k_hi) > 0.0) {
        k_hi -= 1;
    }
    (k_lo..=k_hi).map(move |k| (k, width(k)))
}

/// 2 ∫ y df over the band for samples y(f) = |X(f)|² on a non-uniform ascending grid `f`, by the
/// trapezoidal rule with linear interpolation at the band edges. Parts of the band outside the grid
/// count as zero.
pub fn band_energy_sampled(f: &[f64], y: &[f64], band: &Band) -> f64 {
    let n = f.len().min(y.len());
    if n < 2 {
        return 0.0;
    }
    let (lo, hi) = (band.lower, band.upper);
    let at = |i: usize, x: f64| {
        lerp(y[i], y[i + 1], fraction(f, i, x))
    };
    let mut e = 0.0;
    for i in 0..n - 1 {
        let (a, b) = (f[i].max(lo), f[i + 1].min(hi));
        if b > a && f[i + 1] > f[i] {
            e += 0.5 * (at(i, a) + at(i, b)) * (b - a);
        }
    }
    2.0 * e
}

/// Equivalent level 10 log10(E / (T ref²)) [dB]; −∞ for zero energy.
pub fn level_db(energy: f64, averaging_time: f64, reference: f64) -> f64 {
    10.0 * (energy / (averaging_time * reference * reference)).log10()
}

/// The energy sum of levels: 10 log10 Σ 10^(L/10) [dB].
pub fn energy_sum_db(levels: &[f64]) -> f64 {
    10.0 * levels.iter().map(|l| 10f64.powf(l / 10.0)).sum::<f64>().log10()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::bands::third_octave_bands;

    /// The bins and widths are every cell's overlap with [lo, hi] ∩ [0, f_max] that is positive,
    /// found by going through all the cells, for intervals inside, across and outside the spectrum.
    #[test]
    fn interval_bins_are_the_cells_that_overlap() {
        use rand_xoshiro::rand_core::{Rng as _, SeedableRng};
        let mut rng = rand_xoshiro::Xoshiro256StarStar::seed_from_u64(27);
        let mut uniform = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        for _ in 0..2000 {
            let n = 1 + (uniform() * 60.0) as usize;
            let df = 0.05 + uniform();
            let lo = (uniform() * 1.2 - 0.1) * n as f64 * df;
            let hi = lo + (uniform() * 0.5 - 0.05) * n as f64 * df;
            let f_max = (n - 1) as f64 * df;
            let all: Vec<(usize, f64)> = (0..n)
                .filter_map(|k| {
                    let fk = k as f64 * df;
                    let w = (fk + 0.5 * df).min(f_max).min(hi) - (fk - 0.5 * df).max(0.0).max(lo);
                    (w > 0.0).then_some((k, w))
                })
                .collect();
            assert_eq!(interval_bins(n, df, lo, hi).collect::<Vec<_>>(), all, "n {n}, df {df}, [{lo}, {hi}]");
        }
    }

    #[test]
    fn white_noise_rises_1_db_per_band() {
        // A flat |X|² gives band energy ∝ bandwidth ∝ centre: +1 dB per one-third octave.
        let s = Spectrum { df: 0.01, values: vec![num_complex::Complex64::new(1.0, 0.0); 40_001] };
        let bands = third_octave_bands(4.0, 250.0);
        let l: Vec<f64> = bands.iter().map(|b| level_db(band_energy(&s, b), 1.0, 1.0)).collect();
        for w in l.windows(2) {
            assert!((w[1] - w[0] - 1.0).abs() < 1e-3, "{w:?}");
        }
    }

    #[test]
    fn sampled_integration_agrees_with_uniform() {
        let s = Spectrum { df: 0.5, values: (0..1001).map(|k| num_complex::Complex64::new((k as f64 * 0.01).cos(), 0.0)).collect() };
        let f = s.frequencies();
        let y: Vec<f64> = s.values.iter().map(|v| v.norm_sqr()).collect();
        for b in third_octave_bands(10.0, 250.0) {
            let a = band_energy(&s, &b);
            let c = band_energy_sampled(&f, &y, &b);
            assert!((a / c - 1.0).abs() < 2e-3, "{}: {a} {c}", b.label());
        }
    }

    #[test]
    fn energy_sum_of_equal_levels() {
        assert!((energy_sum_db(&[60.0, 60.0]) - 63.0103).abs() < 1e-4);
    }
}
