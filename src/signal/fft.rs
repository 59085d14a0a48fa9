//! One-sided spectra of real signals with the crate's continuous-transform scaling:
//! X(f_k) = Δt · Σ_n x_n e^{−2πi kn/N}, f_k = k/(NΔt), k = 0 … N/2 (N even after padding).

use num_complex::Complex64;
// In the browser the WASM SIMD planner alone (every build enables simd128, .cargo/config.toml):
// rustfft's FftPlanner links its scalar planner and butterflies beside it (issue 27's download).
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
type Planner = rustfft::FftPlannerWasmSimd<f64>;
#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
type Planner = rustfft::FftPlanner<f64>;

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
fn planner() -> Option<Planner> {
    Planner::new().ok()
}
#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
fn planner() -> Option<Planner> {
    Some(Planner::new())
}

thread_local! {
    /// One planner per thread, so that repeated lengths reuse their plans (a map's points), and its
    /// scratch: `Fft::process` allocates and zeroes a fresh one per call (natively a large one comes
    /// back from the system each time, page by page: 17 % of a map with a metric).
    static PLANNER: std::cell::RefCell<(Option<Planner>, Vec<Complex64>)> = std::cell::RefCell::new((planner(), Vec::new()));
}

thread_local! {
    /// The thread's work buffer for a transform whose full-length buffer is not its result: a
    /// record's spectrum keeps half, an inverse only the real parts. Kept, not allocated per call:
    /// natively, large buffers allocated and freed per call came back from the system page by page
    /// (a fifth of a map with a building and a metric).
    static WORK: std::cell::RefCell<Vec<Complex64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// `f` on a zeroed buffer of `n` values: the thread's work buffer, or a fresh one where that is
/// in use already.
pub fn with_work<T>(n: usize, f: impl FnOnce(&mut [Complex64]) -> T) -> T {
    WORK.with(|w| match w.try_borrow_mut() {
        Ok(mut buf) => {
            buf.clear();
            buf.resize(n, Complex64::new(0.0, 0.0));
            f(&mut buf)
        }
        Err(_) => f(&mut vec![Complex64::new(0.0, 0.0); n]),
    })
}

/// The unnormalised DFT of `buf` in place (forward: e^{−2πi kj/N}), with the thread's planner and
/// scratch.
fn transform(buf: &mut [Complex64], forward: bool) {
    if buf.len() < 2 {
        return;
    }
    PLANNER.with(|p| {
        let (planner, scratch) = &mut *p.borrow_mut();
        let direction = if forward { rustfft::FftDirection::Forward } else { rustfft::FftDirection::Inverse };
        // `planner()` is never None for f64 (the SIMD planner refuses only other float types); the
        // direct sum stands in rather than a panic or the generic planner (which would link the
        // scalar butterflies again).
        let fft: std::sync::Arc<dyn rustfft::Fft<f64>> = match planner {
            Some(p) => p.plan_fft(buf.len(), direction),
            None => std::sync::Arc::new(rustfft::algorithm::Dft::new(buf.len(), direction)),
        };
        let need = fft.get_inplace_scratch_len();
        if scratch.len() < need {
            scratch.resize(need, Complex64::new(0.0, 0.0));
        }
        fft.process_with_scratch(buf, &mut scratch[..need]);
    });
}

/// A one-sided spectrum on the uniform grid f_k = k·df.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Frequency step [Hz].
    pub df: f64,
    /// X(f_k) for k = 0 … N/2 [unit · s].
    pub values: Vec<Complex64>,
}

impl Spectrum {
    /// Frequency of bin k [Hz].
    pub fn frequency(&self, k: usize) -> f64 {
        k as f64 * self.df
    }

    /// All bin frequencies [Hz].
    pub fn frequencies(&self) -> Vec<f64> {
        (0..self.values.len()).map(|k| self.frequency(k)).collect()
    }
}

/// The spectrum of `x` sampled at `dt`, zero-padded to at least `min_len` samples (rounded up to an
/// even length). Empty input or a bad step gives an empty spectrum.
pub fn spectrum(x: &[f64], dt: f64, min_len: usize) -> Spectrum {
    let mut n = x.len().max(min_len);
    if n % 2 == 1 {
        n += 1;
    }
    if x.is_empty() || !(dt > 0.0) || !dt.is_finite() {
        return Spectrum { df: 0.0, values: Vec::new() };
    }
    let values = with_work(n, |buf| {
        for (z, &v) in buf.iter_mut().zip(x) {
            z.re = v;
        }
        transform(buf, true);
        buf[..n / 2 + 1].iter().map(|v| v * dt).collect()
    });
    Spectrum { df: 1.0 / (n as f64 * dt), values }
}

/// The real signal of length `n` whose one-sided spectrum is `s` (the inverse of [`spectrum`] for
/// n = 2·(len − 1)).
pub fn inverse(s: &Spectrum, n: usize) -> Vec<f64> {
    inverse_of(s.values.iter().copied(), s.df, n)
}

/// [`inverse`] of the one-sided spectrum whose values (bins 0, 1, … at step `df`) `values` gives:
/// a product of spectra without making it first.
pub fn inverse_of(values: impl ExactSizeIterator<Item = Complex64>, df: f64, n: usize) -> Vec<f64> {
    if n == 0 || values.len() == 0 || !(df > 0.0) {
        return Vec::new();
    }
    let dt = 1.0 / (n as f64 * df);
    with_work(n, |buf| {
        for (k, v) in values.enumerate().take(n / 2 + 1) {
            buf[k] = v;
            if k > 0 && k < n - k {
                buf[n - k] = v.conj();
            }
        }
        transform(buf, false);
        buf.iter().map(|c| c.re / (n as f64 * dt)).collect()
    })
}

/// The unnormalised inverse DFT in place, x_j = Σ_k X_k e^{+2πi kj/N}, with a planner kept per thread
/// so that repeated lengths reuse their plans (scale by Δf for the crate's convention).
pub fn inverse_dft_in_place(buf: &mut [Complex64]) {
    transform(buf, false);
}

/// The unnormalised forward DFT in place, X_k = Σ_j x_j e^{−2πi kj/N} (scale by Δt for the crate's
/// convention), with the thread's planner.
pub fn forward_dft_in_place(buf: &mut [Complex64]) {
    transform(buf, true);
}

/// The smallest length ≥ n (and ≥ 2) whose prime factors are 2, 3 and 5 (fast for the FFT).
pub fn fast_length(n: usize) -> usize {
    let mut m = n.max(2);
    loop {
        let mut r = m;
        for p in [2, 3, 5] {
            while r.is_multiple_of(p) {
                r /= p;
            }
        }
        if r == 1 {
            return m;
        }
        m += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_a_direct_dft() {
        let dt = 0.01;
        let x: Vec<f64> = (0..37).map(|i| ((i * 7919) % 23) as f64 - 11.0).collect();
        let s = spectrum(&x, dt, 64);
        assert_eq!(s.values.len(), 33);
        for k in [0usize, 1, 5, 32] {
            let direct: Complex64 = x
                .iter()
                .enumerate()
                .map(|(n, &v)| v * Complex64::from_polar(1.0, -2.0 * std::f64::consts::PI * (k * n) as f64 / 64.0))
                .sum::<Complex64>()
                * dt;
            assert!((s.values[k] - direct).norm() < 1e-10, "{k}");
        }
    }

    #[test]
    fn a_rectangle_pulse_transforms_to_its_integral_at_dc() {
        // ∫ x dt = 2 V·s for a 1 s pulse of 2 V.
        let dt = 1e-3;
        let x = vec![2.0; 1000];
        let s = spectrum(&x, dt, 4096);
        assert!((s.values[0].re - 2.0).abs() < 1e-12);
        assert!((s.df - 1.0 / 4.096).abs() < 1e-12);
    }

    #[test]
    fn fast_lengths_have_small_factors() {
        assert_eq!(fast_length(0), 2);
        assert_eq!(fast_length(7), 8);
        assert_eq!(fast_length(8761), 9000);
        assert_eq!(fast_length(1025), 1080);
    }

    #[test]
    fn inverse_recovers_the_signal() {
        let x: Vec<f64> = (0..100).map(|i| (i as f64 * 0.3).sin() + 0.1 * i as f64).collect();
        let s = spectrum(&x, 0.002, 128);
        let back = inverse(&s, 128);
        for i in 0..100 {
            assert!((back[i] - x[i]).abs() < 1e-10);
        }
        assert!(back[100..].iter().all(|v| v.abs() < 1e-10));
    }
}
