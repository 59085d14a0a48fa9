//! Plain-line random roughness through stage 3's linear model (issue 25; docs/model.md "Plain-line
//! roughness"): the combined roughness met by every wheelset, delayed by a_k/c, drives the same
//! [A_V + A_T + A_C] P = r system as the crossing; the forces move with the train along the whole
//! track, and their energy at the receiver over the passage is the incoherent line-source integral
//!
//!   E_band = ∫_band W_r(f) (ω²/c) Σ_rails Σ_{j,k} Σ_{s,t} P_{j,s} P*_{k,t} K_st(a_j − a_k) df,
//!
//! with W_r the roughness's one-sided PSD in frequency [m²/Hz] (the two rails rough alike and
//! independently), P the forces per unit roughness and K_st(Δ) = ∫ H_s(X + Δ) H_t*(X) dX the
//! along-track products of the stationary rail-to-receiver transfers (Parseval over the β kernels,
//! [`super::transfer::FrequencySolution::receiver_line_products`]). Doppler is neglected as for the
//! crossing (each force reaches the receiver at its own frequency); pairs of wheelsets further apart
//! than the track's coupling length are left out of the cross terms.

use super::response::{on_side, ContactForces, GroundTransfer, LEVEL_FLOOR_DB};
use crate::scenario::{ReceiverSide, Roughness};
use crate::signal::Band;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

type C = Complex64;

/// The ISO 3095:2013 rail roughness limit (= the 2007 TSI limit, EN 15610 Annex B), physics-reference
/// §14.3: the one-third-octave band wavelengths [m] (longest first) and their levels [dB re 1 µm].
pub const ISO3095_WAVELENGTHS_M: [f64; 22] = [
    0.4, 0.315, 0.25, 0.2, 0.16, 0.125, 0.1, 0.08, 0.063, 0.05, 0.04, 0.0315, 0.025, 0.02, 0.016, 0.0125, 0.01, 0.008, 0.0063, 0.005, 0.004,
    0.00315,
];
pub const ISO3095_LIMIT_DB: [f64; 22] = [
    17.1, 15.0, 13.0, 11.0, 9.0, 7.0, 4.9, 2.9, 0.9, -1.1, -3.2, -5.0, -5.6, -6.2, -6.8, -7.4, -8.0, -8.6, -9.2, -9.8, -10.4, -11.0,
];

/// Relative width of a base-10 one-third-octave band, 10^0.05 − 10^−0.05.
pub fn third_octave_width() -> f64 {
    10f64.powf(0.05) - 10f64.powf(-0.05)
}

/// Level of the ISO 3095 limit at wavelength `lambda` [m] (linear in log λ between the table's
/// band centres, whose wavelengths are nominal); `None` outside 3.15 mm–0.4 m.
pub fn iso3095_limit_db(lambda: f64) -> Option<f64> {
    table_db(&ISO3095_WAVELENGTHS_M, &ISO3095_LIMIT_DB, lambda)
}

/// A band-level table's level at `lambda` [m]: `wavelengths` longest first, `levels` [dB] linear in
/// log λ between them; `None` outside the table.
pub fn table_db(wavelengths: &[f64], levels: &[f64], lambda: f64) -> Option<f64> {
    let n = wavelengths.len().min(levels.len());
    if n < 2 || !(lambda <= wavelengths[0] && lambda >= wavelengths[n - 1]) {
        return None;
    }
    let i = wavelengths[..n].windows(2).position(|w| lambda >= w[1]).unwrap_or(n - 2);
    let x = (lambda.ln() - wavelengths[i].ln()) / (wavelengths[i + 1].ln() - wavelengths[i].ln());
    Some(levels[i] + x * (levels[i + 1] - levels[i]))
}

/// One-sided PSD in frequency [m²/Hz] of the combined roughness met at speed `c` [m/s] at
/// frequency `f` [Hz] (λ = c/f); 0 for a tone (its energy is a line, see [`band_energies`]).
pub fn roughness_psd(r: &Roughness, f: f64, c: f64) -> f64 {
    let lambda = c / f;
    if let Roughness::Measured { wavelengths_m, levels_db, long_wavelength } = r {
        return match table_db(wavelengths_m, levels_db, lambda) {
            Some(l) => 1e-12 * 10f64.powf(l / 10.0) / (f * third_octave_width()),
            None if wavelengths_m.first().is_some_and(|&w| lambda > w) => long_wavelength.psd(2.0 * PI * f / c) * 2.0 * PI / c,
            None => 0.0,
        };
    }
    let Roughness::Iso3095Limit { level_offset_db, wheel_offset_db, long_wavelength } = r else { return 0.0 };
    let gain = 10f64.powf(level_offset_db / 10.0);
    let w = match iso3095_limit_db(lambda) {
        // Band mean square r0² 10^(L/10) spread over the band's width in frequency.
        Some(l) => {
            let wheel = wheel_offset_db.map_or(0.0, |w| 10f64.powf(w / 10.0));
            1e-12 * 10f64.powf(l / 10.0) * (1.0 + wheel) / (f * third_octave_width())
        }
        // S(Ω) dΩ/df, Ω = 2πf/c.
        None if lambda > ISO3095_WAVELENGTHS_M[0] => long_wavelength.psd(2.0 * PI * f / c) * 2.0 * PI / c,
        None => 0.0,
    };
    gain * w
}

/// The along-track products K_st(Δ) of the receiver's transfers on the receiver grid, for every
/// distinct wheelset distance |a_j − a_k| within `coupling` [m].
#[derive(Debug, Clone)]
pub struct LineKernels {
    deltas: Vec<f64>,
    /// `k[frequency][delta]` = [K_11, K_22, K_12] on the receiver's side [m³/N²].
    k: Vec<Vec<[C; 3]>>,
}

impl LineKernels {
    pub fn compute(t: &GroundTransfer, offsets: &[f64], side: ReceiverSide, coupling: f64) -> Self {
        let deltas = Self::deltas(offsets, coupling);
        let k = t.receiver_solutions().map(|sol| sol.receiver_line_products(&deltas)).collect();
        Self::on_side(deltas, k, side)
    }

    /// The distinct wheelset distances |a_j − a_k| within `coupling` [m], ascending: the Δ of the
    /// products.
    pub fn deltas(offsets: &[f64], coupling: f64) -> Vec<f64> {
        let mut deltas: Vec<f64> = offsets.iter().flat_map(|a| offsets.iter().map(move |b| (a - b).abs())).filter(|d| *d <= coupling).collect();
        deltas.sort_by(f64::total_cmp);
        deltas.dedup_by(|a, b| (*a - *b).abs() <= 1e-9);
        deltas
    }

    /// From the products on the crossing-rail side, `k[frequency][delta]`, for a receiver on `side`
    /// (on the plain-rail side the rails swap roles).
    pub fn on_side(deltas: Vec<f64>, mut k: Vec<Vec<[C; 3]>>, side: ReceiverSide) -> Self {
        if side == ReceiverSide::PlainRail {
            for [k11, k22, k12] in k.iter_mut().flatten() {
                (*k11, *k22) = on_side(side, (*k11, *k22));
                *k12 = k12.conj();
            }
        }
        Self { deltas, k }
    }

    /// The line integral K_11(0) + K_22(0) [m³/N²] at the receiver grid's frequency `i` (0 without
    /// Δ = 0 among the distances).
    pub fn line_integral(&self, i: usize) -> f64 {
        self.index(0.0).and_then(|d| self.k.get(i)?.get(d)).map_or(0.0, line_integral_of)
    }

    fn index(&self, d: f64) -> Option<usize> {
        self.deltas.iter().position(|x| (x - d.abs()).abs() <= 1e-9)
    }
}

/// The line integral K_11(0) + K_22(0) [m³/N²] from the products [K_11, K_22, K_12] at Δ = 0
/// (both rails rough alike and independently; the K_st are real there).
pub fn line_integral_of([k11, k22, _]: &[C; 3]) -> f64 {
    k11.re + k22.re
}

/// e(f) = (ω²/c) Σ_rails Σ_{j,k} Σ_{s,t} P_{j,s} P*_{k,t} K_st(a_j − a_k) at each force frequency
/// [m²/s per m²/Hz of roughness PSD]: the passage energy per unit roughness PSD.
pub fn energy_density(t: &GroundTransfer, forces: &ContactForces, kernels: &LineKernels, speed: f64) -> Vec<f64> {
    let a = forces.offsets();
    let nw = a.len();
    let pairs: Vec<(usize, usize, usize)> =
        (0..nw).flat_map(|j| (0..nw).map(move |k| (j, k))).filter_map(|(j, k)| kernels.index(a[j] - a[k]).map(|i| (j, k, i))).collect();
    let mut kf = vec![[C::default(); 3]; kernels.deltas.len()];
    forces
        .f_hz
        .iter()
        .zip(&forces.plain_line)
        .map(|(&f, rails)| {
            let (i, x) = t.receiver_grid.locate(f);
            let i1 = (i + 1).min(kernels.k.len() - 1);
            for ((out, lo), hi) in kf.iter_mut().zip(&kernels.k[i]).zip(&kernels.k[i1]) {
                *out = std::array::from_fn(|m| lo[m] * (1.0 - x) + hi[m] * x);
            }
            let mut sum = 0.0;
            for p in rails {
                for &(j, k, d) in &pairs {
                    let [k11, k22, k12] = kf[d];
                    let (pj1, pj2, pk1, pk2) = (p[2 * j], p[2 * j + 1], p[2 * k].conj(), p[2 * k + 1].conj());
                    sum += (pj1 * pk1 * k11 + pj2 * pk2 * k22 + pj1 * pk2 * k12 + pj2 * pk1 * k12.conj()).re;
                }
            }
            let w = 2.0 * PI * f;
            w * w / speed * sum
        })
        .collect()
}

/// Band energies [m²/s] of the plain line: ∫_band W_r(f) e(f) df, with e linear between the force
/// frequencies (each interval in 4 pieces, W_r exact); a tone contributes r²_rms e(f_0) to its band.
pub fn band_energies(r: &Roughness, f: &[f64], e: &[f64], bands: &[Band], speed: f64) -> Vec<f64> {
    let at = |x: f64| -> f64 {
        // The first force frequency ≥ x (f increases).
        match f.partition_point(|&fi| fi < x) {
            0 => e[0],
            i if i < f.len() => {
                let s = (x - f[i - 1]) / (f[i] - f[i - 1]);
                e[i - 1] * (1.0 - s) + e[i] * s
            }
            _ => e.last().copied().unwrap_or(0.0),
        }
    };
    if f.is_empty() {
        return vec![0.0; bands.len()];
    }
    bands
        .iter()
        .map(|b| match r {
            Roughness::Tone { wavelength_m, level_db } => {
                let f0 = speed / wavelength_m;
                if f0 >= b.lower && f0 < b.upper { 1e-12 * 10f64.powf(level_db / 10.0) * at(f0) } else { 0.0 }
            }
            Roughness::Iso3095Limit { .. } | Roughness::Measured { .. } => {
                let mut xs = vec![b.lower];
                xs.extend(f.iter().copied().filter(|&x| x > b.lower && x < b.upper));
                xs.push(b.upper);
                let g = |x: f64| roughness_psd(r, x, speed) * at(x);
                let mut sum = 0.0;
                for w in xs.windows(2) {
                    let h = (w[1] - w[0]) / 4.0;
                    // Trapezoids over four sub-steps, without a buffer per step (a hot loop).
                    let (mut prev, mut part) = (g(w[0]), 0.0);
                    for q in 1..=4 {
                        let y = g(w[0] + h * q as f64);
                        part += 0.5 * (prev + y);
                        prev = y;
                    }
                    sum += h * part;
                }
                sum
            }
        })
        .collect()
}

/// The plain line beside the crossing (Results key `plain_line`): levels per ground band
/// [dB re `ground.reference_m_per_s`] over the same averaging time as `ground`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PlainLineOutput {
    /// One-third-octave band centres [Hz] (the ground's).
    pub band_hz: Vec<f64>,
    /// Plain line: the quasi-static part and the roughness's dynamic part, in energy.
    pub plain_line_db: Vec<f64>,
    /// The roughness's dynamic part alone.
    pub plain_line_dynamic_db: Vec<f64>,
    /// The crossing without roughness: the quasi-static and the crossing's dynamic part (the
    /// `ground.total_db` of a run without `excitation.roughness`).
    pub crossing_only_db: Vec<f64>,
    /// Crossing and plain line (= `ground.total_db`): quasi-static + crossing + plain line, in energy
    /// (the crossing's and the roughness's forces are incoherent).
    pub total_db: Vec<f64>,
    /// The crossing's excess over plain line, `total_db − plain_line_db` [dB].
    pub crossing_excess_db: Vec<f64>,
    /// The combined roughness per band at the band centre's wavelength λ = v/f [dB re 1 µm].
    pub roughness_db: Vec<f64>,
    /// FTA 2018 Table 6-11's special-trackwork adjustment at the receiver's distance from the
    /// crossing [dB], for comparison with the model's own excess.
    pub fta_special_trackwork_db: f64,
    /// The share of the plain line's passage energy per band that the receiver record's time span
    /// covers (the rest is folded into the record; see `plain_line_history`); empty without a record.
    #[serde(default)]
    pub in_record_fraction: Vec<f64>,
    /// The assessment's metrics of the crossing alone, the plain line alone and both (the
    /// assessment step fills it; empty without a time history): at the ground surface, or indoors
    /// with `receiver.building` (each record through the building as a map's point,
    /// `building::floor_history_at`).
    #[serde(default)]
    pub metrics: Vec<MetricExcess>,
    /// With `receiver.building`, the same table at the ground surface (free field); empty
    /// otherwise. No `skip_serializing_if`: the worker's bincode transport needs every field.
    #[serde(default)]
    pub metrics_free_field: Vec<MetricExcess>,
}

/// One metric of the assessment on the crossing alone, the plain line alone and both (Results
/// `plain_line.metrics`, and `plain_line.metrics_free_field` with a building).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MetricExcess {
    /// The metric's key (`assessment.metrics[].key`).
    pub key: String,
    pub unit: String,
    /// Quasi-static part and the crossing's dynamic part (the run without roughness).
    pub crossing_only: f64,
    /// Quasi-static part and the plain line's dynamic part.
    pub plain_line: f64,
    /// The whole excitation (= `assessment`'s value at the free field; indoors, the record through
    /// `building::floor_history_at`, which may differ a little from `assessment`'s floor record).
    pub both: f64,
    /// The crossing's excess over plain line [dB]: both − plain line for a level, 20 log10 of
    /// both / plain line for any other metric (an amplitude); `null` when the plain line's value is 0.
    pub excess_db: Option<f64>,
}

/// The band energies [m²/s] behind [`output`]: the quasi-static part, the crossing's dynamic part and
/// the plain line's dynamic part.
#[derive(Debug, Clone, Copy)]
pub struct Parts<'a> {
    pub quasi_static: &'a [f64],
    pub crossing: &'a [f64],
    pub plain: &'a [f64],
}

/// FTA 2018 Table 6-11's special-trackwork adjustment [dB] at `distance_m` from the turnout or
/// crossing: +10 within 100 ft, +5 from 100 to 200 ft, 0 beyond.
pub fn special_trackwork_db(distance_m: f64) -> f64 {
    const FOOT_M: f64 = 0.3048;
    if distance_m <= 100.0 * FOOT_M {
        10.0
    } else if distance_m <= 200.0 * FOOT_M {
        5.0
    } else {
        0.0
    }
}

/// Levels from the band energies, with FTA's adjustment at `distance_m` from the crossing [m].
pub fn output(bands: &[Band], parts: Parts, roughness_db: Vec<f64>, distance_m: f64, tavg: f64, vref: f64) -> PlainLineOutput {
    let level = |e: f64| crate::signal::level_db(e.max(1e-300), tavg, vref).max(LEVEL_FLOOR_DB);
    let n = bands.len();
    let (mut pl, mut pd, mut co, mut tot) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    for i in 0..n {
        let (q, c, p) = (parts.quasi_static[i], parts.crossing.get(i).copied().unwrap_or(0.0), parts.plain[i]);
        pl.push(level(q + p));
        pd.push(level(p));
        co.push(level(q + c));
        tot.push(level(q + c + p));
    }
    let excess = tot.iter().zip(&pl).map(|(t, p)| t - p).collect();
    PlainLineOutput {
        band_hz: bands.iter().map(|b| b.centre).collect(),
        plain_line_db: pl,
        plain_line_dynamic_db: pd,
        crossing_only_db: co,
        total_db: tot,
        crossing_excess_db: excess,
        roughness_db,
        fta_special_trackwork_db: special_trackwork_db(distance_m),
        in_record_fraction: Vec::new(),
        metrics: Vec::new(),
        metrics_free_field: Vec::new(),
    }
}

/// A warning when the record covers less than 80 % of the plain line's energy in a band that
/// carries at least 1 % of it.
pub fn record_share_warning(band_hz: &[f64], fraction: &[f64], energies: &[f64]) -> Option<String> {
    let total: f64 = energies.iter().sum();
    let short: Vec<String> = band_hz
        .iter()
        .zip(fraction)
        .zip(energies)
        .filter(|((_, &f), &e)| f < 0.8 && e > 0.01 * total)
        .map(|((&fc, &f), _)| format!("{} Hz ({:.0} %)", crate::signal::Band::containing(fc).label(), 100.0 * f))
        .collect();
    (!short.is_empty()).then(|| {
        format!(
            "the receiver record covers only part of the plain line's passage in {}: the rest of its energy is folded into the record, so the plain line's metrics are an upper bound there",
            short.join(", ")
        )
    })
}

/// The combined roughness level [dB re 1 µm] per band at its centre's wavelength.
pub fn roughness_levels(r: &Roughness, bands: &[Band], speed: f64) -> Vec<f64> {
    bands
        .iter()
        .map(|b| match r {
            Roughness::Tone { wavelength_m, level_db } => {
                let f0 = speed / wavelength_m;
                if f0 >= b.lower && f0 < b.upper { *level_db } else { LEVEL_FLOOR_DB }
            }
            Roughness::Iso3095Limit { .. } | Roughness::Measured { .. } => {
                let ms = roughness_psd(r, b.centre, speed) * b.centre * third_octave_width();
                (10.0 * (ms / 1e-12).log10()).max(LEVEL_FLOOR_DB)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{LongWavelength, Scenario};

    fn iso() -> Roughness {
        Roughness::Iso3095Limit { level_offset_db: 0.0, wheel_offset_db: None, long_wavelength: LongWavelength::default() }
    }

    /// The spectrum reproduces the ISO table at its wavelengths, and beyond 0.4 m the band mean
    /// square ∫W_r df equals the closed-form integral of S(Ω) over the band's wavenumbers,
    /// A_v Ω_c²/(Ω_c² − Ω_r²) [atan(Ω/Ω_r)/Ω_r − atan(Ω/Ω_c)/Ω_c].
    #[test]
    fn spectrum_follows_the_iso_table_and_the_track_irregularity_psd() {
        for (lambda, l) in ISO3095_WAVELENGTHS_M.into_iter().zip(ISO3095_LIMIT_DB) {
            assert!((iso3095_limit_db(lambda).unwrap() - l).abs() < 1e-12, "{lambda}");
        }
        assert!(iso3095_limit_db(0.5).is_none() && iso3095_limit_db(0.003).is_none());
        // 0.1 m at 10 m/s is 100 Hz: the band mean square over the band's width in frequency.
        let r = iso();
        let band = crate::signal::Band::new(20);
        let ms = roughness_psd(&r, band.centre, band.centre * 0.1) * band.centre * third_octave_width();
        assert!((10.0 * (ms / 1e-12).log10() - 4.9).abs() < 1e-9);
        let lw = LongWavelength::default();
        let prim = |w: f64| {
            let (c, q) = (lw.omega_c, lw.omega_r);
            lw.a_v * c * c / (c * c - q * q) * ((w / q).atan() / q - (w / c).atan() / c)
        };
        let c = 25.0;
        for n in [0, 6, 12] {
            let b = crate::signal::Band::new(n);
            let m = 20000;
            let h = (b.upper - b.lower) / m as f64;
            let num: f64 = (0..m).map(|i| roughness_psd(&r, b.lower + h * (i as f64 + 0.5), c) * h).sum();
            let exact = prim(2.0 * PI * b.upper / c) - prim(2.0 * PI * b.lower / c);
            assert!(c / b.upper > 0.4 && (num / exact - 1.0).abs() < 1e-8, "band {n}: {num} vs {exact}");
        }
    }

    /// K_st(Δ) from the β kernels (Parseval) against ∫ H_s(X + Δ) H_t*(X) dX integrated directly
    /// over the receiver's inverse transforms along the track.
    #[test]
    fn line_products_match_the_along_track_integral_of_the_transfers() {
        let s = Scenario::default();
        let t = GroundTransfer::compute(&s).unwrap();
        let sols: Vec<_> = t.receiver_solutions().collect();
        let freqs = t.receiver_grid.frequencies();
        let mut worst: f64 = 0.0;
        for target in [12.0, 31.5, 63.0] {
            let i = freqs.iter().position(|&f| f >= target).unwrap();
            let sol = sols[i];
            let deltas = [0.0, 2.5, 19.0];
            let k = sol.receiver_line_products(&deltas);
            let (half, dx) = (400.0, 0.05);
            let n = (2.0 * half / dx) as usize;
            let h: Vec<(C, C)> = (0..=n + (19.0 / dx) as usize).map(|q| sol.receiver(-half + q as f64 * dx)).collect();
            for (di, &d) in deltas.iter().enumerate() {
                let shift = (d / dx).round() as usize;
                let mut direct = [C::default(); 3];
                for q in 0..=n {
                    let w = if q == 0 || q == n { 0.5 * dx } else { dx };
                    let (a1, a2) = h[q + shift];
                    let (b1, b2) = h[q];
                    direct[0] += a1 * b1.conj() * w;
                    direct[1] += a2 * b2.conj() * w;
                    direct[2] += a1 * b2.conj() * w;
                }
                let scale = k[0][0].norm();
                for m in 0..3 {
                    let err = (k[di][m] - direct[m]).norm() / scale;
                    worst = worst.max(err);
                    assert!(err < 1e-3, "{:.1} Hz, Δ = {d}, K[{m}]: {} vs {}", freqs[i], k[di][m], direct[m]);
                }
            }
        }
        eprintln!("line products: worst relative error {worst:.2e}");
    }

    /// A wheel as rough as the rail (`wheel_offset_db: 0`) doubles the mean square where the table
    /// applies (+3.01 dB) and leaves the track irregularity beyond 0.4 m alone; `level_offset_db`
    /// shifts everything.
    #[test]
    fn wheel_and_level_offsets_act_where_stated() {
        let rail = iso();
        let wheel = Roughness::Iso3095Limit { level_offset_db: 0.0, wheel_offset_db: Some(0.0), long_wavelength: LongWavelength::default() };
        let up = Roughness::Iso3095Limit { level_offset_db: 5.0, wheel_offset_db: None, long_wavelength: LongWavelength::default() };
        let c = 22.0;
        for f in [10.0, 40.0, 60.0, 100.0, 200.0] {
            let (a, b, u) = (roughness_psd(&rail, f, c), roughness_psd(&wheel, f, c), roughness_psd(&up, f, c));
            let expect = if c / f <= 0.4 { 10.0 * 2f64.log10() } else { 0.0 };
            assert!((10.0 * (b / a).log10() - expect).abs() < 1e-12, "{f} Hz");
            assert!((10.0 * (u / a).log10() - 5.0).abs() < 1e-12);
        }
    }

    /// A measured CSV (header, decimal comma, shortest wavelength first) reads into the spectrum
    /// longest first; the ISO limit written as such a table gives the ISO spectrum; bad rows and
    /// out-of-range or unordered values are refused as `path: reason`.
    #[test]
    fn a_measured_spectrum_reads_from_csv_and_equals_the_iso_limit_written_as_one() {
        let csv: String = std::iter::once("wavelength [m]; level [dB re 1 µm]".to_string())
            .chain(ISO3095_WAVELENGTHS_M.iter().zip(ISO3095_LIMIT_DB).rev().map(|(w, l)| format!("{w};{l}").replace('.', ",")))
            .collect::<Vec<_>>()
            .join("\n");
        let r = crate::scenario::uploads::read_roughness_csv(&csv).unwrap();
        let iso = iso();
        for f in [10.0, 60.0, 100.0, 250.0] {
            let (a, b) = (roughness_psd(&r, f, 22.0), roughness_psd(&iso, f, 22.0));
            assert!((a / b - 1.0).abs() < 1e-12, "{f} Hz: {a} vs {b}");
        }
        let mut s = Scenario::default();
        s.excitation.roughness = Some(r);
        assert!(s.validate().is_empty(), "{:?}", s.validate());
        let bad = crate::scenario::uploads::read_roughness_csv("0.1;2\n0.2;x\n").unwrap_err();
        assert!(bad.path == "excitation.roughness" && bad.reason.contains("line 2"), "{bad:?}");
        s.excitation.roughness = Some(Roughness::Measured { wavelengths_m: vec![0.1, 0.2], levels_db: vec![0.0, 1.0], long_wavelength: LongWavelength::default() });
        assert!(s.validate().iter().any(|e| e.path == "excitation.roughness.wavelengths_m" && e.reason.contains("decrease")));
        s.excitation.roughness = Some(Roughness::Measured { wavelengths_m: vec![0.2, 0.1], levels_db: vec![0.0, 100.0], long_wavelength: LongWavelength::default() });
        assert!(s.validate().iter().any(|e| e.path == "excitation.roughness.levels_db[1]"), "{:?}", s.validate());
        s.excitation.roughness = Some(Roughness::Measured { wavelengths_m: vec![0.2], levels_db: vec![0.0], long_wavelength: LongWavelength::default() });
        assert!(s.validate().iter().any(|e| e.path == "excitation.roughness.wavelengths_m" && e.reason.contains("2 to 200")));
    }

    /// Without roughness nothing changes: no `excitation` in the scenario's JSON, no `plain_line`
    /// in the results. With it, `crossing_only_db` is the run without roughness, the ground total is
    /// the energy sum of the crossing alone and the roughness's dynamic part, and the excess is
    /// total − plain line; the assessment is of both, with each alone in `plain_line.metrics`.
    #[test]
    fn plain_line_adds_to_the_crossing_in_energy_and_leaves_a_run_without_it_unchanged() {
        let mut chain = crate::chain::Chain::default();
        let base = Scenario::default();
        let without = chain.run(&base, &mut |_| {}).unwrap();
        let json = serde_json::to_string(&without).unwrap();
        assert!(!json.contains("excitation") && !json.contains("\"plain_line\""));
        let mut s = base.clone();
        s.excitation.roughness = Some(iso());
        let with = chain.run(&s, &mut |_| {}).unwrap();
        let p = with.plain_line.as_ref().unwrap();
        let g0 = without.ground.as_ref().unwrap();
        let g = with.ground.as_ref().unwrap();
        assert_eq!(p.crossing_only_db, g0.total_db);
        assert_eq!(p.total_db, g.total_db);
        let mut worst: f64 = 0.0;
        for i in 0..p.band_hz.len() {
            let sum = 10.0 * (10f64.powf(p.crossing_only_db[i] / 10.0) + 10f64.powf(p.plain_line_dynamic_db[i] / 10.0)).log10();
            worst = worst.max((sum - g.total_db[i]).abs());
            assert!((p.crossing_excess_db[i] - (p.total_db[i] - p.plain_line_db[i])).abs() < 1e-12);
            assert!(p.plain_line_db[i] >= g.quasi_static_db[i] - 1e-9);
        }
        assert!(worst < 1e-9, "{worst} dB");
        assert_eq!(p.fta_special_trackwork_db, 10.0);
        // The record holds the plain line; the crossing alone's metrics are those of the run without
        // roughness, bit for bit, and `both` those of the assessment (of the whole excitation).
        let h = g.time_history.as_ref().unwrap();
        assert_eq!(h.plain_line_m_per_s.len(), h.t_s.len());
        assert_eq!(h.t_s, g0.time_history.as_ref().unwrap().t_s);
        let (a0, a) = (without.assessment.as_ref().unwrap(), with.assessment.as_ref().unwrap());
        assert_eq!(p.metrics.len(), crate::assessment::METRICS.len());
        for m in &p.metrics {
            assert_eq!(m.crossing_only, a0.value(&m.key).unwrap(), "{}", m.key);
            assert_eq!(m.both, a.value(&m.key).unwrap(), "{}", m.key);
            assert!(m.plain_line > 0.0 || m.key.starts_with("din4150_kb_ftr"), "{}: {}", m.key, m.plain_line);
        }
        assert!(!with.warnings.iter().any(|w| w.message.contains("band levels only")));
    }
}
