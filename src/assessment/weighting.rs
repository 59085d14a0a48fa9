//! Frequency weightings of the assessment standards, as the analogue transfer functions the
//! standards define, applied to a uniformly sampled velocity record.
//!
//! * ISO 8041-1:2017 Formula (1)–(5) (used by ISO 2631-1/-2 and BS 6472-1): band-limiting
//!   high-pass H_h and low-pass H_l (second-order, Q = 1/√2), the acceleration–velocity
//!   transition H_t = K (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²) and the upward step
//!   H_s = (1 + s/(Q5 ω5) + s²/ω5²) / (1 + s/(Q6 ω6) + s²/ω6²) · (ω5/ω6)². Wm and Wb take their
//!   parameters from ISO 8041-1 Table 3 (the same values as phonometry 3.3's `_WEIGHTINGS`; Wb's
//!   corner frequencies and Q's also as BS 6841:1987).
//! * DIN 45669-1:2010 KB: the band limitation of Formula (3), a second-order Butterworth
//!   high-pass at 0.8·f_u and low-pass at f_o/0.8 for the building working range f_u = 1 Hz,
//!   f_o = 80 Hz (corners 0.8 Hz and 100 Hz, §5.2.3.2), times the weighting of Formula (4),
//!   1/(1 − j f0/f) = (s/ω0)/(1 + s/ω0), f0 = 5.6 Hz (|·| = 1/√(1 + (f0/f)²)). Transcribed by
//!   the phonometry project (`vibration/immission/vibration_meter.py`); checked against the
//!   standard's Table 9 meter indications and E DIN 45672-3 Table 2 (validation report).
//!
//! Application: exactly in the frequency domain, X_w(f) = H(i2πf)·(i2πf)^m·V(f) with m = 1 for an
//! acceleration weighting (acceleration from velocity by the exact spectral derivative, since the
//! record is band-limited and starts and ends at rest) and m = 0 for KB, on a record zero-padded
//! by [`PAD_S`] at its end. Why not a bilinear IIR: the FFT route has no frequency warping and no
//! coefficient-rounding error, so the weighted record carries the analogue magnitude *and* phase
//! at every frequency; and the zero padding makes the circular convolution equal to the linear,
//! causal one (H is causal: it only spreads energy forward in time, into the padding), up to the
//! filter's impulse-response tail beyond the padding, which the slowest pole here (Wb's 0.4 Hz
//! high-pass, decay rate 1.8 s⁻¹) makes e^(−36) after 20 s.

use crate::signal::fft::{inverse, inverse_dft_in_place, spectrum, Spectrum};
use num_complex::Complex64;
use std::f64::consts::{PI, SQRT_2};

/// Zero padding appended before the FFT [s] (see the module comment).
pub const PAD_S: f64 = 20.0;

/// The weightings in use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Weighting {
    /// ISO 2631-2:2003 / ISO 8041-1 Wm: whole-body vibration in buildings, any direction.
    Wm,
    /// BS 6472-1:2008 / BS 6841 / ISO 8041-1 Wb: vertical whole-body vibration.
    Wb,
    /// DIN 45669-1 / DIN 4150-2 KB: the KB weighting of velocity.
    Kb,
}

/// ISO 8041-1 Formula (5) parameters: corner frequencies [Hz] (∞ = stage absent), quality
/// factors, gain K.
#[derive(Debug, Clone, Copy)]
struct Iso8041 {
    f1: f64,
    f2: f64,
    f3: f64,
    f4: f64,
    q4: f64,
    f5: f64,
    q5: f64,
    f6: f64,
    q6: f64,
    k: f64,
}

/// ISO 8041-1 Table 3, Wm (ISO 2631-2): f1 = 10^−0.1 Hz, f3 = f4 = 1/(0.028·2π) Hz, Q4 = 0.5.
const WM: Iso8041 = Iso8041 {
    f1: 0.794_328_234_724_281_2,
    f2: 100.0,
    f3: 1.0 / (0.028 * 2.0 * PI),
    f4: 1.0 / (0.028 * 2.0 * PI),
    q4: 0.5,
    f5: f64::INFINITY,
    q5: 1.0,
    f6: f64::INFINITY,
    q6: 1.0,
    k: 1.0,
};

/// ISO 8041-1 Table 3, Wb (BS 6472-1, ISO 2631-4): K = 1.024.
const WB: Iso8041 = Iso8041 { f1: 0.4, f2: 100.0, f3: 16.0, f4: 16.0, q4: 0.55, f5: 2.5, q5: 0.9, f6: 4.0, q6: 0.95, k: 1.024 };

/// DIN 45669-1 KB corner f0 [Hz].
pub const KB_F0: f64 = 5.6;
/// DIN 45669-1 §5.2.3.1 building working range (f_u, f_o) [Hz].
pub const KB_WORKING_RANGE_HZ: (f64, f64) = (1.0, 80.0);
/// DIN 45669-1 §5.2.3.2: the band-limit corners sit at 0.8·f_u and f_o/0.8.
const KB_CORNER_FACTOR: f64 = 0.8;

/// Second-order band limits of Formula (1), (2) with Q = 1/√2.
fn band_limits(s: Complex64, f1: f64, f2: f64) -> Complex64 {
    let (w1, w2) = (2.0 * PI * f1, 2.0 * PI * f2);
    let hh = 1.0 / (1.0 + SQRT_2 * w1 / s + (w1 / s).powi(2));
    let hl = 1.0 / (1.0 + SQRT_2 * s / w2 + (s / w2).powi(2));
    hh * hl
}

impl Iso8041 {
    fn response(&self, s: Complex64) -> Complex64 {
        let mut h = band_limits(s, self.f1, self.f2);
        let num = if self.f3.is_finite() { 1.0 + s / (2.0 * PI * self.f3) } else { Complex64::new(1.0, 0.0) };
        let w4 = 2.0 * PI * self.f4;
        let den = if self.f4.is_finite() { 1.0 + s / (self.q4 * w4) + (s / w4).powi(2) } else { Complex64::new(1.0, 0.0) };
        h *= self.k * num / den;
        if self.f5.is_finite() && self.f6.is_finite() {
            let (w5, w6) = (2.0 * PI * self.f5, 2.0 * PI * self.f6);
            h *= (1.0 + s / (self.q5 * w5) + (s / w5).powi(2)) / (1.0 + s / (self.q6 * w6) + (s / w6).powi(2)) * (w5 / w6).powi(2);
        }
        h
    }
}

/// DIN 45669-1 Formula (4)'s weighting factor alone, 1/(1 − j f0/f), at s = i2πf.
fn kb_factor(s: Complex64) -> Complex64 {
    let w0 = 2.0 * PI * KB_F0;
    (s / w0) / (1.0 + s / w0)
}

/// DIN 45669-1 Formula (3): the band limitation of the KB meter's building working range at f
/// [Hz] (0 at f ≤ 0).
pub fn kb_band_limitation(f: f64) -> Complex64 {
    if !(f > 0.0) || !f.is_finite() {
        return Complex64::new(0.0, 0.0);
    }
    let (fu, fo) = KB_WORKING_RANGE_HZ;
    band_limits(Complex64::new(0.0, 2.0 * PI * f), KB_CORNER_FACTOR * fu, fo / KB_CORNER_FACTOR)
}

impl Weighting {
    /// The complex analogue response H(i2πf) (0 at f ≤ 0: every weighting blocks DC).
    pub fn response(self, f: f64) -> Complex64 {
        if !(f > 0.0) || !f.is_finite() {
            return Complex64::new(0.0, 0.0);
        }
        let s = Complex64::new(0.0, 2.0 * PI * f);
        match self {
            Weighting::Wm => WM.response(s),
            Weighting::Wb => WB.response(s),
            Weighting::Kb => kb_band_limitation(f) * kb_factor(s),
        }
    }

    /// |H(i2πf)|.
    pub fn magnitude(self, f: f64) -> f64 {
        self.response(f).norm()
    }

    /// Whether the weighting acts on acceleration (Wm, Wb) or on velocity (KB).
    pub fn on_acceleration(self) -> bool {
        !matches!(self, Weighting::Kb)
    }

    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wm => "Wm (ISO 2631-2 / ISO 8041-1)",
            Weighting::Wb => "Wb (BS 6472-1 / ISO 8041-1)",
            Weighting::Kb => "KB (DIN 45669-1)",
        }
    }
}

/// The weighted record of a velocity record `v` [m/s] sampled at `dt` [s]: weighted acceleration
/// [m/s²] for Wm and Wb, KB-weighted velocity [m/s] for KB (module comment: how). Same length as
/// `v`; empty for an empty record or a bad step.
pub fn weighted(v: &[f64], dt: f64, w: Weighting) -> Vec<f64> {
    Response::new(w, v.len(), dt).apply(v)
}

/// The multipliers [`weighted`] applies to the bins of the padded record's spectrum: H(i2πf), times
/// i2πf for an acceleration weighting, 0 at the Nyquist bin, for records of `len` samples at `dt`.
/// Evaluating H on every bin costs several times the FFTs, so records of one length and step
/// (the assessment's parts of one run) share a table ([`Responses`]).
#[derive(Debug, Clone)]
pub struct Response {
    len: usize,
    dt: f64,
    h: Vec<Complex64>,
}

impl Response {
    /// Empty (it weights nothing) for an empty record or a bad step.
    pub fn new(w: Weighting, len: usize, dt: f64) -> Self {
        if len == 0 || !(dt > 0.0) || !dt.is_finite() {
            return Self { len, dt, h: Vec::new() };
        }
        let n = padded_length(len, dt);
        let df = 1.0 / (n as f64 * dt);
        let last = n / 2;
        let h = (0..=last)
            .map(|k| {
                if k == last {
                    return Complex64::new(0.0, 0.0);
                }
                let f = k as f64 * df;
                let h = w.response(f);
                if w.on_acceleration() {
                    h * Complex64::new(0.0, 2.0 * PI * f)
                } else {
                    h
                }
            })
            .collect();
        Self { len, dt, h }
    }

    /// Whether the table is the one of a record of `len` samples at `dt`: the table depends on the
    /// padded length alone, so records of different lengths that pad to one FFT length share it
    /// (a floor's record, its ringing after it, and the ground's of a run).
    pub fn fits(&self, len: usize, dt: f64) -> bool {
        self.dt == dt && !self.h.is_empty() && len > 0 && padded_length(len, dt) == padded_length(self.len, self.dt)
    }

    /// The weighted record of `x` (of a length that [`Response::fits`] the table; empty otherwise).
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        if self.h.is_empty() || !self.fits(x.len(), self.dt) {
            return Vec::new();
        }
        self.apply_spectrum(&spectrum(x, self.dt, self.padded()), x.len())
    }

    /// The padded FFT length (0 for an empty table).
    fn padded(&self) -> usize {
        2 * self.h.len().saturating_sub(1)
    }

    /// Whether `s` is the spectrum of a record this table weights (its padded length and step).
    fn takes(&self, s: &Spectrum) -> bool {
        !self.h.is_empty() && s.values.len() == self.h.len() && s.df == 1.0 / (self.padded() as f64 * self.dt)
    }

    /// The weighted record (its first `len` samples: the record's own length, which may differ from
    /// the one the table was made for) from the padded record's spectrum `s` ([`padded_spectrum`]);
    /// empty when `s` is not of the table's padded length and step.
    pub fn apply_spectrum(&self, s: &Spectrum, len: usize) -> Vec<f64> {
        if !self.takes(s) {
            return Vec::new();
        }
        let n = self.padded();
        let mut y = crate::signal::fft::inverse_of(s.values.iter().zip(&self.h).map(|(v, h)| v * h), s.df, n);
        y.truncate(len);
        y
    }

    /// [`Response::apply_spectrum`] of two tables of one length and step through one complex
    /// inverse FFT: the two weighted records are real, so they come out as the real and the
    /// imaginary part of IFFT(S·H_a + i S·H_b) (equal to two real inverses but for rounding).
    pub fn apply_pair(a: &Self, b: &Self, s: &Spectrum, len: usize) -> [Vec<f64>; 2] {
        if !a.takes(s) || !b.takes(s) || a.dt != b.dt {
            return [a.apply_spectrum(s, len), b.apply_spectrum(s, len)];
        }
        let n = a.padded();
        let i = Complex64::new(0.0, 1.0);
        crate::signal::fft::with_work(n, |buf| {
            for (k, ((v, ha), hb)) in s.values.iter().zip(&a.h).zip(&b.h).enumerate() {
                let (ya, yb) = (v * ha, v * hb);
                if k == 0 || k == n / 2 {
                    // A real signal's DC and Nyquist bins are real ([`inverse`] keeps only the real part).
                    buf[k] = Complex64::new(ya.re, yb.re);
                } else {
                    buf[k] = ya + i * yb;
                    buf[n - k] = ya.conj() + i * yb.conj();
                }
            }
            inverse_dft_in_place(buf);
            let scale = s.df;
            let (ya, yb) = buf[..len.min(n)].iter().map(|z| (z.re * scale, z.im * scale)).unzip();
            [ya, yb]
        })
    }
}

/// The spectrum of the record `v` zero-padded as the weightings need it: one forward FFT that
/// every weighting of the record multiplies ([`Response::apply_spectrum`]).
pub fn padded_spectrum(v: &[f64], dt: f64) -> Spectrum {
    spectrum(v, dt, padded_length(v.len(), dt))
}

/// The three weightings' [`Response`]s, each made on first use for the record it weights and kept
/// for the next records of the same step and padded length (another record gets its own, uncached).
#[derive(Debug, Default)]
pub struct Responses {
    // `OnceLock`: the parts of a plain-line record are weighted in parallel with the same tables.
    cells: [std::sync::OnceLock<Response>; 3],
}

impl Responses {
    /// [`weighted`], from the kept table when it fits.
    pub fn weighted(&self, v: &[f64], dt: f64, w: Weighting) -> Vec<f64> {
        self.response(w, v.len(), dt).apply(v)
    }

    /// The table of `w` for records of `len` samples at `dt`: the kept one when it fits, else
    /// a new one (not kept).
    pub fn response(&self, w: Weighting, len: usize, dt: f64) -> std::borrow::Cow<'_, Response> {
        let i = match w {
            Weighting::Wm => 0,
            Weighting::Wb => 1,
            Weighting::Kb => 2,
        };
        let r = self.cells[i].get_or_init(|| Response::new(w, len, dt));
        if r.fits(len, dt) {
            std::borrow::Cow::Borrowed(r)
        } else {
            std::borrow::Cow::Owned(Response::new(w, len, dt))
        }
    }
}

/// The FFT length of a record of `len` samples at `dt` padded by [`PAD_S`].
fn padded_length(len: usize, dt: f64) -> usize {
    (len + (PAD_S / dt).ceil() as usize).next_power_of_two()
}

/// Acceleration [m/s²] of a velocity record [m/s], by the spectral derivative on the padded record.
pub fn acceleration(v: &[f64], dt: f64) -> Vec<f64> {
    filter_spectrum(v, dt, |f| Complex64::new(0.0, 2.0 * PI * f))
}

/// x ↦ IFFT(H(f) · FFT(x)) on the record padded by [`PAD_S`], truncated to the record. The Nyquist
/// bin is dropped (its derivative is not real).
fn filter_spectrum(x: &[f64], dt: f64, h: impl Fn(f64) -> Complex64) -> Vec<f64> {
    if x.is_empty() || !(dt > 0.0) || !dt.is_finite() {
        return Vec::new();
    }
    let n = padded_length(x.len(), dt);
    let mut s = spectrum(x, dt, n);
    let last = s.values.len() - 1;
    for (k, v) in s.values.iter_mut().enumerate() {
        *v *= if k == last { Complex64::new(0.0, 0.0) } else { h(k as f64 * s.df) };
    }
    let mut y = inverse(&s, n);
    y.truncate(x.len());
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table kept in `Responses` weights a second record of the same step and padded length
    /// (3000 and 2000 samples both pad to 32768) bit for bit as `weighted` does; a record of
    /// another padded length (12000 samples: 65536) gets its own.
    #[test]
    fn shared_responses_weight_as_weighted_does() {
        let dt = 1.0 / 1200.0;
        let rec = |n: usize, f: f64| -> Vec<f64> { (0..n).map(|i| (2.0 * PI * f * i as f64 * dt).sin() * (i as f64 / n as f64)).collect() };
        let shared = Responses::default();
        let table = Response::new(Weighting::Wm, 3000, dt);
        assert!(table.fits(2000, dt) && !table.fits(12000, dt) && !table.fits(2000, 2.0 * dt) && table.apply(&rec(12000, 8.0)).is_empty());
        for w in [Weighting::Wm, Weighting::Wb, Weighting::Kb] {
            for x in [rec(3000, 8.0), rec(3000, 31.5), rec(2000, 12.0), rec(12000, 5.0)] {
                let (a, b) = (shared.weighted(&x, dt, w), weighted(&x, dt, w));
                assert!(a.len() == x.len() && a.iter().zip(&b).all(|(p, q)| p.to_bits() == q.to_bits()), "{w:?}, {} samples", x.len());
            }
        }
        assert!(Response::new(Weighting::Wm, 10, 0.0).apply(&[1.0; 10]).is_empty());
    }

    /// One padded spectrum for all weightings: KB from it is bit for bit `weighted`; Wm and Wb
    /// through one complex inverse FFT equal their separate real inverses to rounding.
    #[test]
    fn one_spectrum_and_a_paired_inverse_weight_as_weighted_does() {
        let dt = 1.0 / 1200.0;
        let x: Vec<f64> = (0..3000).map(|i| (2.0 * PI * 9.0 * i as f64 * dt).sin() * (i as f64 / 3000.0) + 0.3 * (2.0 * PI * 40.0 * i as f64 * dt).cos()).collect();
        let r = Responses::default();
        let s = padded_spectrum(&x, dt);
        let kb = r.response(Weighting::Kb, x.len(), dt).apply_spectrum(&s, x.len());
        assert!(kb.iter().zip(weighted(&x, dt, Weighting::Kb)).all(|(p, q)| p.to_bits() == q.to_bits()));
        let [wm, wb] = Response::apply_pair(&r.response(Weighting::Wm, x.len(), dt), &r.response(Weighting::Wb, x.len(), dt), &s, x.len());
        let mut worst: f64 = 0.0;
        for (got, w) in [(wm, Weighting::Wm), (wb, Weighting::Wb)] {
            let want = weighted(&x, dt, w);
            let peak = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert_eq!(got.len(), x.len());
            worst = worst.max(got.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / peak);
        }
        eprintln!("paired inverse against separate ones: worst {worst:.2e} of the peak");
        assert!(worst < 1e-14, "{worst}");
        // A spectrum of another padded length is not weighted.
        assert!(r.response(Weighting::Kb, x.len(), dt).apply_spectrum(&padded_spectrum(&[0.0; 9000], dt), 9000).is_empty());
    }

    #[test]
    fn wm_is_flat_below_its_transition_and_falls_as_one_over_f_above() {
        // Between the band limits Wm ≈ 1/(1 + s/ω3) (Q4 = 0.5 makes the transition's pole double).
        let f3 = 1.0 / (0.028 * 2.0 * PI);
        for f in [3.0, 10.0, 20.0] {
            let plain = 1.0 / (1.0 + (f / f3).powi(2)).sqrt();
            assert!((Weighting::Wm.magnitude(f) / plain - 1.0).abs() < 0.02, "{f}");
        }
        assert!(Weighting::Wm.magnitude(0.0) == 0.0);
    }

    #[test]
    fn kb_is_din_45669_1s_butterworth_band_limits_times_its_weighting_factor() {
        // Formula (3)'s second-order Butterworth pairs at 0.8 Hz and 100 Hz have
        // |H|² = (f/0.8)⁴/(1 + (f/0.8)⁴) · 1/(1 + (f/100)⁴); Formula (4) adds 1/(1 + (f0/f)²).
        for f in [0.5, 1.0, 4.0, 8.0, 16.0, 31.5, 80.0, 315.0] {
            let hp = (f / 0.8f64).powi(4) / (1.0 + (f / 0.8f64).powi(4));
            let lp = 1.0 / (1.0 + (f / 100.0f64).powi(4));
            let want = (hp * lp / (1.0 + (KB_F0 / f).powi(2))).sqrt();
            assert!((Weighting::Kb.magnitude(f) / want - 1.0).abs() < 1e-13, "{f}");
            assert!((kb_band_limitation(f).norm() / (hp * lp).sqrt() - 1.0).abs() < 1e-13, "{f}");
        }
        assert_eq!(kb_band_limitation(0.0).norm(), 0.0);
    }

    #[test]
    fn a_sine_through_the_digital_path_gets_the_analogue_gain() {
        // v = sin(2πft) tapered in and out; the weighted acceleration's steady amplitude is
        // |H(f)|·2πf. Tested in the middle of the record.
        let dt = 1e-3;
        let f = 12.5;
        let n = 8000;
        let v: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                let taper = (PI * t / 8.0).sin().powi(2).min(1.0);
                taper * (2.0 * PI * f * t).sin()
            })
            .collect();
        for w in [Weighting::Wm, Weighting::Wb, Weighting::Kb] {
            let y = weighted(&v, dt, w);
            // RMS over exactly one period (80 samples) at the taper's flat top, × √2.
            let peak = (y[3960..4040].iter().map(|x| x * x).sum::<f64>() / 80.0).sqrt() * SQRT_2;
            let gain = w.magnitude(f) * if w.on_acceleration() { 2.0 * PI * f } else { 1.0 };
            assert!((peak / gain - 1.0).abs() < 2e-3, "{w:?}: {}", peak / gain);
        }
    }
}
