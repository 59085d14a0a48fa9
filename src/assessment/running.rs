//! Running RMS and dose values of a weighted record sampled at Δt (ISO 2631-1:1997 §6.3, §6.3.2;
//! DIN 4150-2:1999 §3 for KB_F(t)).

/// Linear running RMS, ISO 2631-1 Eq. (2): a(t0) = √( (1/τ) ∫_{t0−τ}^{t0} a²(t) dt ), the
/// integral by the rectangle rule on the samples; the record is taken as zero before its start
/// (the meter starts at rest), so the first τ rises from zero. Empty for a bad τ or Δt.
pub fn linear_running_rms(x: &[f64], dt: f64, tau: f64) -> Vec<f64> {
    if !(dt > 0.0) || !(tau > 0.0) || !dt.is_finite() || !tau.is_finite() {
        return Vec::new();
    }
    let window = ((tau / dt).round() as usize).max(1);
    let mut out = Vec::with_capacity(x.len());
    let mut sum = 0.0;
    // A running sum, re-summed every window to keep cancellation error from accumulating.
    for i in 0..x.len() {
        sum += x[i] * x[i];
        if i >= window {
            sum -= x[i - window] * x[i - window];
        }
        if i % window == window - 1 {
            sum = x[(i + 1).saturating_sub(window)..=i].iter().map(|v| v * v).sum();
        }
        out.push((sum.max(0.0) / window as f64).sqrt());
    }
    out
}

/// Exponential running RMS, ISO 2631-1 Eq. (3) and DIN 4150-2's KB_F(t):
/// a(t0) = √( (1/τ) ∫_{−∞}^{t0} a²(t) e^{(t−t0)/τ} dt ), as the exact solution of τ·dm/dt = a² − m
/// for a² held constant over each sample interval: m_i = e^{−Δt/τ} m_{i−1} + (1 − e^{−Δt/τ}) a_i².
pub fn exponential_running_rms(x: &[f64], dt: f64, tau: f64) -> Vec<f64> {
    if !(dt > 0.0) || !(tau > 0.0) || !dt.is_finite() || !tau.is_finite() {
        return Vec::new();
    }
    let decay = (-dt / tau).exp();
    let mut m = 0.0;
    x.iter()
        .map(|v| {
            m = decay * m + (1.0 - decay) * v * v;
            m.sqrt()
        })
        .collect()
}

/// Vibration dose value, ISO 2631-1 Eq. (5) / BS 6472-1 §3: VDV = (∫ a⁴ dt)^{1/4} [m/s^1.75].
pub fn vdv(x: &[f64], dt: f64) -> f64 {
    (x.iter().map(|v| v.powi(4)).sum::<f64>() * dt).powf(0.25)
}

/// The VDV of n equal events, BS 6472-1 §3.3 (VDV⁴ adds): (n · VDV⁴)^{1/4}.
pub fn vdv_of_events(vdv_one: f64, n: f64) -> f64 {
    (n.max(0.0) * vdv_one.powi(4)).powf(0.25)
}

/// Largest value (0 for an empty slice).
pub fn max_of(x: &[f64]) -> f64 {
    x.iter().copied().fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn sine(a: f64, f: f64, t_end: f64, dt: f64) -> Vec<f64> {
        (0..(t_end / dt).round() as usize).map(|i| a * (2.0 * PI * f * i as f64 * dt).sin()).collect()
    }

    #[test]
    fn vdv_of_a_sine_is_a_times_three_t_over_eight_to_the_quarter() {
        let (a, t, dt) = (0.3, 4.0, 1e-3);
        let x = sine(a, 10.0, t, dt);
        let exact = a * (3.0 * t / 8.0).powf(0.25);
        assert!((vdv(&x, dt) / exact - 1.0).abs() < 1e-9);
        assert!((vdv_of_events(exact, 16.0) / (2.0 * exact) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn linear_running_rms_of_a_sine_is_a_over_root_two_after_one_window() {
        let (a, dt) = (2.0, 1e-3);
        let x = sine(a, 8.0, 3.0, dt);
        let r = linear_running_rms(&x, dt, 1.0);
        for &v in &r[1000..] {
            assert!((v - a / 2f64.sqrt()).abs() < 1e-9 * a);
        }
        // Half a window in: half the energy (8 Hz: 0.5 s holds 4 periods).
        assert!((r[499] - a / 2.0).abs() < 1e-9 * a);
    }

    #[test]
    fn exponential_running_rms_of_a_switched_on_sine_follows_its_closed_form() {
        // (1/τ)∫_0^t sin²(ωs) e^{(s−t)/τ} ds = ½(1 − e^{−t/τ}) − ½[cos Ωt + Ωτ sin Ωt − e^{−t/τ}]/(1 + Ω²τ²), Ω = 2ω.
        let (a, f, tau, dt) = (1.5, 5.0, 0.125, 1e-4);
        let x = sine(a, f, 1.0, dt);
        let r = exponential_running_rms(&x, dt, tau);
        let om = 4.0 * PI * f;
        let mut worst = 0.0f64;
        for (i, v) in r.iter().enumerate().skip(100) {
            let t = (i as f64 + 0.5) * dt; // a_i² held over the interval ending at t_i + Δt/2 on average
            let e = (-t / tau).exp();
            let ms = 0.5 * (1.0 - e) - 0.5 * ((om * t).cos() + om * tau * (om * t).sin() - e) / (1.0 + (om * tau).powi(2));
            worst = worst.max((v / a - ms.sqrt()).abs());
        }
        assert!(worst < 1e-5, "{worst}");
    }
}
