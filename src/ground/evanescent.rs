//! The receiver kernel T1(β, y) = (1/π) ∫_0^∞ G_zz(√(β²+γ²)) sinc(γb) cos(γy) dγ for β beyond every
//! wavenumber of the soil — the quasi-static moving load below the ground's wave speeds, where the
//! field at the receiver is evanescent, ≈ e^{−√(β² − k_R²) y}, and any algebraically converging rule
//! leaves a noise floor far above it (physics-reference §11.5).
//!
//! The 1/k asymptote of G_zz is split off, G = A/k + R(k), A = (1 − ν)/G of the top layer, and its
//! part is transformed in closed form through ∫_0^∞ cos(γx)/√(γ²+β²) dγ = K0(βx):
//!   (1/π) ∫ (A/k) sinc(γb) cos(γy) dγ = (A/(πb)) ∫_0^b ½ [K0(β(y+t)) + K0(β|y−t|)] dt.
//! The rest R decays like k⁻³ and is analytic in a strip |Im γ| < α, α² = β² − k_max²; the trapezoid
//! rule on a uniform grid then converges exponentially (aliasing error ∝ e^{−α(2π/h − y − b)}), so
//! the result keeps its relative accuracy down to the round-off of the largest terms.

use super::layered::LayeredSoil;
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// Step of the trapezoid rules of [`bessel_k0`] and [`x_bessel_k1`], and their largest node index.
const BESSEL_STEP: f64 = 0.05;
const BESSEL_NODES: usize = 4000;

/// cosh(n h) for the nodes of the Bessel trapezoid rules, computed once (the same values the rules
/// computed node by node; it halves their cost, and the strip kernels call them by the hundred).
fn cosh_nodes() -> &'static [f64] {
    static NODES: std::sync::OnceLock<Vec<f64>> = std::sync::OnceLock::new();
    NODES.get_or_init(|| (0..=BESSEL_NODES + 1).map(|n| (n as f64 * BESSEL_STEP).cosh()).collect())
}

/// Above this argument [`bessel_k0`] and [`x_bessel_k1`] use the Gaussian form of their integrals.
const GAUSSIAN_FROM: f64 = 4.5;
/// Its trapezoid step in v, and the nodes' e^{−v²} (to v = 6.4, where e^{−v²} < 1e-17).
const GAUSSIAN_STEP: f64 = 0.4;

fn gaussian_nodes() -> &'static [f64] {
    static NODES: std::sync::OnceLock<Vec<f64>> = std::sync::OnceLock::new();
    NODES.get_or_init(|| (0..=16).map(|n| (-(n as f64 * GAUSSIAN_STEP).powi(2)).exp()).collect())
}

/// ∫_0^∞ e^{−v²} (1 + q v²/x) / √(1 + v²/(2x)) dv by the trapezoid rule (q = 0 for K0, 1 for x K1).
///
/// With u = sinh(t/2) and v = u √(2x), ∫_0^∞ e^{−x cosh t} (cosh t)^q dt = e^{−x} √(2/x) times this:
/// a Gaussian times a factor analytic within |Im v| < √(2x), so the trapezoid rule with step h errs
/// by about e^{−π²/h²} or e^{2x − 2π√(2x)/h}, both below 1e-16 for h = 0.4 and x ≥ 4.5 — with 17
/// square roots and one exponential per call, where the rule in t needs tens of exponentials.
fn gaussian_form(x: f64, q: f64) -> f64 {
    let nodes = gaussian_nodes();
    let mut sum = 0.5;
    for (n, e) in nodes.iter().enumerate().skip(1) {
        let v2 = (n as f64 * GAUSSIAN_STEP).powi(2);
        sum += e * (1.0 + q * v2 / x) / (1.0 + v2 / (2.0 * x)).sqrt();
    }
    GAUSSIAN_STEP * sum
}

/// Modified Bessel function K0(x), x > 0: power series below 0.05, the Gaussian form of the integral
/// from 4.5 on (see `gaussian_form`), otherwise the integral
/// ∫_0^∞ e^{−x cosh t} dt by the trapezoid rule (exponentially convergent; relative error ≈ 1e-15
/// even where K0 is e^{-50} small).
pub fn bessel_k0(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        return f64::INFINITY;
    }
    if x < 0.05 {
        let q = x * x / 4.0;
        let (mut term, mut i0, mut s, mut h) = (1.0, 1.0, 0.0, 0.0);
        for k in 1..12 {
            term *= q / ((k * k) as f64);
            h += 1.0 / k as f64;
            i0 += term;
            s += term * h;
        }
        return -((x / 2.0).ln() + 0.577_215_664_901_532_9) * i0 + s;
    }
    if x >= GAUSSIAN_FROM {
        return (-x).exp() * (2.0 / x).sqrt() * gaussian_form(x, 0.0);
    }
    let h = BESSEL_STEP;
    let cosh = cosh_nodes();
    let mut sum = 0.5 * (-x).exp();
    let mut n = 1;
    loop {
        let v = (-x * cosh[n]).exp();
        sum += v;
        if v < 1e-18 * sum || n > BESSEL_NODES {
            break;
        }
        n += 1;
    }
    h * sum
}

/// x K1(x), x > 0: ∫_0^∞ e^{−x cosh t} cosh t dt by the trapezoid rule; its small-x expansion
/// 1 + (x²/2)(ln(x/2) + γ_E − 1/2) below 0.01.
pub fn x_bessel_k1(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        return 1.0;
    }
    if x < 0.01 {
        return 1.0 + 0.5 * x * x * ((x / 2.0).ln() + 0.577_215_664_901_532_9 - 0.5);
    }
    if x >= GAUSSIAN_FROM {
        return x * (-x).exp() * (2.0 / x).sqrt() * gaussian_form(x, 1.0);
    }
    let h = BESSEL_STEP;
    let cosh = cosh_nodes();
    let mut sum = 0.5 * (-x).exp();
    let mut n = 1;
    loop {
        let c = cosh[n];
        let v = (-x * c).exp() * c;
        sum += v;
        if v < 1e-18 * sum || n > BESSEL_NODES {
            break;
        }
        n += 1;
    }
    x * h * sum
}

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton on P_n).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        // P_n and P_n' by the three-term recurrence; Newton from the estimate cos(π(i + 3/4)/(n + 1/2)).
        let legendre = |z: f64| {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 { 1.0 } else if n == 1 { z } else { p1 };
            let pm = if n == 1 { 1.0 } else { p0 };
            (pn, n as f64 * (z * pn - pm) / (z * z - 1.0))
        };
        let root = crate::roots::newton((PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos(), 1e-16, 100, legendre);
        let (z, dp) = (root.x, root.derivative);
        x[i] = -z;
        x[n - 1 - i] = z;
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    (x, w)
}

/// Order of the Gauss–Legendre rules of the strip kernels.
const GAUSS_ORDER: usize = 32;

/// The 32-point Gauss–Legendre rule, computed once (Newton on P_n costs more than the kernels).
fn gauss_rule() -> &'static (Vec<f64>, Vec<f64>) {
    static RULE: std::sync::OnceLock<(Vec<f64>, Vec<f64>)> = std::sync::OnceLock::new();
    RULE.get_or_init(|| gauss_legendre(GAUSS_ORDER))
}

/// ∫_a^b f(t) dt by `n`-point Gauss–Legendre.
fn gauss(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let computed;
    let (x, w) = if n == GAUSS_ORDER {
        let r = gauss_rule();
        (&r.0, &r.1)
    } else {
        computed = gauss_legendre(n);
        (&computed.0, &computed.1)
    };
    let (m, r) = (0.5 * (a + b), 0.5 * (b - a));
    x.iter().zip(w.iter()).map(|(x, w)| w * f(m + r * x)).sum::<f64>() * r
}

/// (1/b) ∫_0^b ½[K0(β(y+t)) + K0(β|y−t|)] dt = ∫_0^∞ sin(γb) cos(γy) / (γ b √(γ²+β²)) dγ.
pub fn strip_k0_kernel(beta: f64, y: f64, b: f64) -> f64 {
    let n = GAUSS_ORDER;
    let plus = gauss(|t| bessel_k0(beta * (y + t)), 0.0, b, n);
    let minus = if y > b {
        gauss(|t| bessel_k0(beta * (y - t)), 0.0, b, n)
    } else {
        // Log singularity at t = y: s = u² on each side.
        let left = gauss(|u| 2.0 * u * bessel_k0(beta * u * u), 0.0, y.max(0.0).sqrt(), n);
        let right = gauss(|u| 2.0 * u * bessel_k0(beta * u * u), 0.0, (b - y).max(0.0).sqrt(), n);
        left + right
    };
    0.5 * (plus + minus) / b
}

/// β (1/b) ∫_0^b ½[(y+t) K1(β(y+t)) + |y−t| K1(β|y−t|)] dt / β² … precisely:
/// ∫_0^∞ sin(γb) cos(γy) / (γ b (γ²+β²)^{3/2}) dγ, from ∫_0^∞ cos(γx)/(γ²+β²)^{3/2} dγ = (x/β) K1(βx).
pub fn strip_k1_kernel(beta: f64, y: f64, b: f64) -> f64 {
    let n = GAUSS_ORDER;
    let f = |x: f64| x_bessel_k1(beta * x) / (beta * beta);
    let plus = gauss(|t| f(y + t), 0.0, b, n);
    let minus = if y > b { gauss(|t| f(y - t), 0.0, b, n) } else { gauss(|t| f(y - t), 0.0, y, n) + gauss(|t| f(t - y), y, b, n) };
    0.5 * (plus + minus) / b
}

/// T1(β, y) [m²/N] with its estimated absolute error, for β above every soil wavenumber at ω.
/// `None` when β is not far enough above them (then use the general quadrature).
pub fn receiver_kernel(soil: &LayeredSoil, omega: f64, beta: f64, y: f64, b: f64) -> Option<(C, f64)> {
    receiver_kernels(soil, omega, beta, &[y], b).pop().flatten()
}

/// [`receiver_kernel`] at each of the distances `ys` [m], the soil's G evaluated once per node for
/// all of them: the nodes are those of the farthest distance that needs a sum (the finest step;
/// a nearer one's sum is as accurate on them).
pub fn receiver_kernels(soil: &LayeredSoil, omega: f64, beta: f64, ys: &[f64], b: f64) -> Vec<Option<(C, f64)>> {
    let none = || ys.iter().map(|_| None).collect();
    let cs = soil.min_shear_speed();
    // Slowest possible wave: Rayleigh speed ≥ 0.85 C_s,min (Poisson ratio ≥ 0).
    let k_max = omega / (0.85 * cs);
    if beta.is_nan() || beta <= 1.05 * k_max {
        return none();
    }
    let alpha = (beta * beta - k_max * k_max).sqrt();
    let Some(top) = soil.layers.first().map(|(_, m)| *m).or(soil.halfspace) else { return none() };
    // A = (1 − ν)/G = (λ + 2G)/(2G(λ + G)) of the top material (complex moduli).
    let (g, m) = (top.cs * top.cs * top.rho, top.cp * top.cp * top.rho);
    let a = m / (g * (m - g) * 2.0);
    // Next term of the top layer's expansion, G ≈ A/k + B/k³ (B ∝ ω²), from one evaluation far out.
    let k1 = 1e3 * omega / cs;
    let x1 = C::new(omega * omega / (k1 * k1), 0.0) / (top.cs * top.cs);
    let Some(g1) = LayeredSoil::halfspace(top).gzz(k1, omega) else { return none() };
    let bcoef = (g1 * k1 - a) / x1 * (C::new(omega * omega, 0.0) / (top.cs * top.cs));
    // Below this bound nothing is computed: the value is at most of its order.
    let bound = |y: f64| a.norm() / b * (-alpha * (y - b).max(0.0)).exp();
    let summed: Vec<usize> = (0..ys.len()).filter(|&i| bound(ys[i]) >= 1e-18 * a.norm() / b).collect();
    let mut out: Vec<Option<(C, f64)>> = ys.iter().map(|&y| Some((C::default(), bound(y)))).collect();
    let Some(y_far) = summed.iter().map(|&i| ys[i]).reduce(f64::max) else { return out };
    // Uniform trapezoid for the remainder: aliasing e^{-α(2π/h − y − b)} ≤ e^{-40} relative to e^{-αy}.
    let h = 2.0 * PI / (40.0 / alpha + 2.0 * y_far + 2.0 * b);
    let h_top = soil.layers.first().map(|(h, _)| *h).unwrap_or(f64::INFINITY);
    let end = (40.0 * omega / cs).max(10.0 * beta).max(if h_top.is_finite() { 40.0 / h_top } else { 0.0 });
    let n = (end / h).ceil() as usize;
    if n > 200_000 {
        // Too fine for the farthest: each distance on its own nodes (the nearer may still do).
        return if ys.len() == 1 { none() } else { ys.iter().map(|&y| receiver_kernel(soil, omega, beta, y, b)).collect() };
    }
    let mut sums = vec![(C::default(), 0.0); summed.len()];
    let mut last = 0.0;
    for j in 0..=n {
        let gm = j as f64 * h;
        let k = (beta * beta + gm * gm).sqrt();
        let Some(gz) = soil.gzz(k, omega) else { return none() };
        let r = gz - a / k - bcoef / (k * k * k);
        let x = gm * b;
        let sinc = if x.abs() < 1e-8 { 1.0 } else { x.sin() / x };
        let w = if j == 0 || j == n { 0.5 * h } else { h };
        for (&i, (sum, abs)) in summed.iter().zip(sums.iter_mut()) {
            let t = r * (sinc * (gm * ys[i]).cos() * w);
            *abs += t.norm();
            *sum += t;
        }
        last = r.norm();
    }
    for (&i, &(sum, abs)) in summed.iter().zip(&sums) {
        let y = ys[i];
        let k0_strip = strip_k0_kernel(beta, y, b);
        let asym = a * (k0_strip / PI) + bcoef * (strip_k1_kernel(beta, y, b) / PI);
        let value = asym + sum / PI;
        // Round-off of the sum and of the K0 part, and the truncated tail: ∫_E^∞ R sinc cos ≈ R(E)/(bE(y−b)).
        let tail = last / (b * end * (y - b).abs().max(1.0)) / PI;
        let noise = 1e-15 * abs / PI + 1e-13 * (a * k0_strip).norm() / PI + tail;
        out[i] = Some((value, noise));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::layered::Material;

    #[test]
    fn k0_reference_values() {
        // mpmath 1.3 `besselk(0, x)`, generated once.
        for (x, want) in [(0.01, 4.721_244_730_161_095), (0.1, 2.427_069_024_702_016), (1.0, 0.421_024_438_240_708_3), (5.0, 3.691_098_334_042_594e-3), (45.0, 5.333_456_122_618_725e-21)] {
            let got = bessel_k0(x);
            assert!((got / want - 1.0).abs() < 1e-12, "K0({x}) = {got}, want {want}");
        }
    }

    /// The Gaussian form (x ≥ 4.5) against the rule in t with a five times finer step than the
    /// functions use below 4.5 (converged to round-off there), across the switch and far beyond.
    #[test]
    fn gaussian_form_of_k0_and_k1_matches_the_fine_trapezoid_rule() {
        let fine = |x: f64, k1: bool| {
            let h = 0.01;
            let mut sum = 0.5 * (-x).exp();
            for n in 1..200_000 {
                let c = (n as f64 * h).cosh();
                let v = (-x * c).exp() * if k1 { c } else { 1.0 };
                sum += v;
                if v < 1e-19 * sum {
                    break;
                }
            }
            h * sum * if k1 { x } else { 1.0 }
        };
        let mut worst: f64 = 0.0;
        let mut x = 4.5;
        while x < 400.0 {
            for (k1, got) in [(false, bessel_k0(x)), (true, x_bessel_k1(x))] {
                let want = fine(x, k1);
                // The rule in t rounds x cosh t, so it carries a relative error of about x ε itself.
                worst = worst.max((got / want - 1.0).abs() / (1.0 + 0.5 * x));
            }
            x *= 1.013;
        }
        assert!(worst < 2e-15, "worst relative error {worst:e} (scaled by 1 + x/2)");
    }

    #[test]
    fn k0_strip_identity_matches_direct_quadrature() {
        // ∫_0^∞ sin(γb) cos(γy)/(γ b √(γ²+β²)) dγ by brute force where it converges well enough
        // (moderate y; the tail beyond γ = 2000 rad/m is left out), against the K0 form.
        let (beta, y, b) = (0.8, 3.0, 1.6);
        let brute = |y: f64| {
            let h = 1e-3;
            let mut s = 0.0;
            for j in 0..=2_000_000 {
                let g = j as f64 * h;
                let x = g * b;
                let sinc = if x < 1e-8 { 1.0 } else { x.sin() / x };
                let w = if j == 0 { 0.5 * h } else { h };
                s += w * sinc * (g * y).cos() / (g * g + beta * beta).sqrt();
            }
            s
        };
        let (want, s) = (strip_k0_kernel(beta, y, b), brute(y));
        assert!((s - want).abs() < 2e-6 * want.abs().max(1e-3), "{s} vs {want}");
        // Receiver inside the strip (log singularity split off).
        let (inside, s) = (strip_k0_kernel(beta, 0.5, b), brute(0.5));
        assert!((s - inside).abs() < 1e-4 * inside.abs(), "{s} vs {inside}");
    }

    #[test]
    fn kernels_of_several_distances_on_shared_nodes_equal_each_on_its_own() {
        // The map's kernels (one sum on the farthest distance's nodes) against one call per
        // distance on its own nodes: both trapezoids are converged, so they differ by the sums'
        // round-off (the values cancel by up to 1e-7 of Σ|terms|), within the noise estimates.
        let soil = LayeredSoil {
            layers: vec![(1.0, Material::new(420.0, 190.0, 1800.0, 0.1))],
            halfspace: Some(Material::new(1350.0, 660.0, 2000.0, 0.1)),
        };
        let ys = [4.0, 10.0, 16.0, 40.0, 100.0];
        let mut compared = 0;
        for f in [2.0, 5.0, 8.0] {
            let omega = 2.0 * PI * f;
            let beta = omega / 44.44;
            let shared = receiver_kernels(&soil, omega, beta, &ys, 1.6);
            for (&y, got) in ys.iter().zip(&shared) {
                let (v, noise) = got.unwrap();
                let (w, own_noise) = receiver_kernel(&soil, omega, beta, y, 1.6).unwrap();
                assert!((v - w).norm() <= own_noise.min(noise), "{f} Hz, y = {y}: {v} vs {w} (noise {own_noise:e}, {noise:e})");
                compared += usize::from(w.norm() > 1e3 * own_noise);
            }
        }
        assert!(compared >= 5, "only {compared} resolved values compared");
        // Below the soil's wavenumbers no distance has one.
        assert!(receiver_kernels(&soil, 2.0 * PI * 10.0, 0.01, &ys, 1.6).iter().all(Option::is_none));
    }

    #[test]
    fn evanescent_kernel_decays_smoothly_far_below_the_quadrature_floor() {
        // Seed soil, a 160 km/h quasi-static load: ln|T1| must fall smoothly and steeply with
        // frequency (≈ e^{-ωy/c}), with noise estimates far below the values.
        let soil = LayeredSoil {
            layers: vec![(1.0, Material::new(420.0, 190.0, 1800.0, 0.1))],
            halfspace: Some(Material::new(1350.0, 660.0, 2000.0, 0.1)),
        };
        let c = 44.44;
        let mut rows = Vec::new();
        for f in [2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 16.0, 20.0] {
            let omega = 2.0 * PI * f;
            let (v, noise) = receiver_kernel(&soil, omega, omega / c, 16.0, 1.6).unwrap();
            rows.push((f, v.norm(), noise));
        }
        // Resolved to 10 Hz at least, where the value is ~1e-8 of its 2 Hz value; beyond, the noise
        // estimate must flag it rather than let a floor pass as physics.
        assert!(rows.iter().filter(|r| r.0 <= 10.0).all(|r| r.1 > 10.0 * r.2), "{rows:?}");
        assert!(rows.iter().any(|r| r.1 < 3.0 * r.2), "the floor is reached by 20 Hz: {rows:?}");
        for w in rows.windows(2) {
            let ((f0, v0, n0), (_, v1, n1)) = (w[0], w[1]);
            if v0 > 10.0 * n0 && v1 > 10.0 * n1 {
                // Per 2 Hz: e^{-2π·2·16/c} = e^{-4.5}, give or take the k_R and layer terms.
                let step = (v0 / v1).ln() * 2.0 / (w[1].0 - f0);
                assert!(step > 3.0 && step < 6.0, "{f0} Hz: step {step} ({rows:?})");
            }
        }
    }
}

