//! Wavenumber grids, quadrature weights and the per-frequency G_zz table.
//!
//! One node set per frequency serves three purposes: the G_zz(k) table, the γ grid of the strip
//! integrals and the β grid of the track integrals. It is fine (geometric, ratio 1 + ρ) where the
//! soil has its Rayleigh and body-wave features, since their widths scale with k (≈ η k / 2), and
//! coarse elsewhere. Oscillating kernels e^{iyx} are integrated with Filon weights (exact for a
//! piecewise-linear rest of the integrand), so the grid need not resolve cos(γ y) at 16 m.

use crate::signal::cis;
use num_complex::Complex64;

type C = Complex64;

/// The node layout of one frequency: defined with the ground numerics (scenario/numerics.rs), where
/// the cost model counts the same nodes.
pub use crate::scenario::numerics::NodeSpec;

/// (∫_0^1 e^{iθs} ds, ∫_0^1 s e^{iθs} ds), accurate for small θ.
pub(crate) fn e01(theta: f64) -> (C, C) {
    e01_with(theta, || cis(theta))
}

/// [`e01`] with e^{iθ} from `phase` (called only when |θ| ≥ 0.5), for callers that have it as a
/// ratio of phases already.
#[inline]
pub(crate) fn e01_with(theta: f64, phase: impl FnOnce() -> C) -> (C, C) {
    if theta.abs() < 0.5 {
        // Σ (iθ)^n / (n! (n + 1)) and Σ (iθ)^n / (n! (n + 2)) to n = 13 in u = θ²: the even terms
        // are real, the odd ones imaginary (error below 0.5^14/14! ≈ 7e-16).
        let u = theta * theta;
        let horner = |c: &[f64; 7]| c.iter().rev().fold(0.0, |acc, &k| acc * u + k);
        let [r0, i0, r1, i1] = &E01_SERIES;
        (C::new(horner(r0), theta * horner(i0)), C::new(horner(r1), theta * horner(i1)))
    } else {
        let e = phase();
        let inv = 1.0 / theta;
        // 1/(iθ) = −i/θ
        let em1 = e - 1.0;
        (C::new(em1.im * inv, -em1.re * inv), C::new(e.im * inv, -e.re * inv) + em1 * (inv * inv))
    }
}

/// M_n(θ) = ∫_0^1 s^n e^{iθs} ds for n = 0, 1, 2: [`e01_with`]'s E0, E1 and, by parts,
/// M_2 = (e^{iθ} − 2 M_1)/(iθ), from its series in θ² below |θ| = 0.5 (where the recursion cancels).
#[inline]
pub(crate) fn e012_with(theta: f64, phase: impl FnOnce() -> C) -> [C; 3] {
    if theta.abs() < 0.5 {
        let u = theta * theta;
        let horner = |c: &[f64; 7]| c.iter().rev().fold(0.0, |acc, &k| acc * u + k);
        let [r0, i0, r1, i1] = &E01_SERIES;
        let [r2, i2] = &E2_SERIES;
        [C::new(horner(r0), theta * horner(i0)), C::new(horner(r1), theta * horner(i1)), C::new(horner(r2), theta * horner(i2))]
    } else {
        let e = phase();
        let inv = 1.0 / theta;
        // z/(iθ) = −i z/θ
        let by_parts = |z: C| C::new(z.im * inv, -z.re * inv);
        // M_0, M_1 as e01_with has them (bit for bit).
        let em1 = e - 1.0;
        let m1 = by_parts(e) + em1 * (inv * inv);
        [by_parts(em1), m1, by_parts(e - 2.0 * m1)]
    }
}

/// Coefficients in θ² of the series of M_n(θ) = ∫_0^1 s^n e^{iθs} ds: [Re M_n, Im M_n / θ]; term m
/// of the even (k = 2m) and odd (k = 2m + 1) parts is (−1)^m / (k! (k + n + 1)), to k = 13 (error
/// below 0.5^14/14! ≈ 7e-16 for |θ| < 0.5).
const fn moment_series(n: usize) -> [[f64; 7]; 2] {
    let mut c = [[0.0; 7]; 2];
    let mut m = 0;
    while m < 7 {
        let (even, odd) = (2 * m, 2 * m + 1);
        let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
        let (mut fe, mut k) = (1.0, 1);
        while k <= even {
            fe *= k as f64;
            k += 1;
        }
        let fo = fe * odd as f64;
        c[0][m] = sign / (fe * (even + n + 1) as f64);
        c[1][m] = sign / (fo * (odd + n + 1) as f64);
        m += 1;
    }
    c
}

/// M_2's series in [`e012_with`].
const E2_SERIES: [[f64; 7]; 2] = moment_series(2);

/// Coefficients of [`e01`]'s series: Re E0, Im E0 / θ, Re E1, Im E1 / θ ([`moment_series`] 0 and 1).
const E01_SERIES: [[f64; 7]; 4] = {
    let (m0, m1) = (moment_series(0), moment_series(1));
    [m0[0], m0[1], m1[0], m1[1]]
};

/// Weights W_j with Σ f_j W_j = ∫_{x_0}^{x_n} f(x) e^{iyx} dx for f linear between the nodes x_j.
/// For y = 0 these are the trapezoid weights; Re W integrates against cos(yx), Im W against sin(yx).
pub fn filon_weights(x: &[f64], y: f64) -> Vec<C> {
    let mut w = Vec::new();
    filon_weights_into(x, y, &mut w);
    w
}

/// [`filon_weights`] into `out`, with one complex exponential per node: e^{iyh} of each interval is
/// the ratio of its end phases.
pub fn filon_weights_into(x: &[f64], y: f64, out: &mut Vec<C>) {
    filon_weights_by(x, y, |j| cis(y * x[j]), out);
}

/// [`filon_weights_into`] with the node phases e^{iyx_j} from `phase(j)`, for callers that share
/// them between kernels (products of phases computed once).
#[inline]
pub fn filon_weights_by(x: &[f64], y: f64, mut phase: impl FnMut(usize) -> C, out: &mut Vec<C>) {
    out.clear();
    out.resize(x.len(), C::new(0.0, 0.0));
    if x.is_empty() {
        return;
    }
    let mut pa = phase(0);
    for j in 0..x.len() - 1 {
        let h = x[j + 1] - x[j];
        let pb = phase(j + 1);
        if h > 0.0 {
            let theta = y * h;
            let (e0, e1) = e01_with(theta, || pb * pa.conj());
            // ∫_a^b φ_a e^{iyx} = h (E0 − E1) e^{iya};  ∫_a^b φ_b e^{iyx} = h E1 e^{iya}
            out[j] += pa * (e0 - e1) * h;
            out[j + 1] += pa * e1 * h;
        }
        pa = pb;
    }
}

/// Re [`filon_weights_into`]: the weights of ∫ f(x) cos(yx) dx alone (an even kernel's inverse
/// transform), into `out`, bit for bit the real parts without the imaginary ones' work.
pub fn filon_cos_weights_into(x: &[f64], y: f64, out: &mut Vec<f64>) {
    out.clear();
    out.resize(x.len(), 0.0);
    if x.is_empty() {
        return;
    }
    let mut pa = cis(y * x[0]);
    for j in 0..x.len() - 1 {
        let h = x[j + 1] - x[j];
        let pb = cis(y * x[j + 1]);
        if h > 0.0 {
            let (e0, e1) = e01_with(y * h, || pb * pa.conj());
            let d = e0 - e1;
            // Re(z w) = z.re w.re − z.im w.im, as num_complex multiplies.
            out[j] += (pa.re * d.re - pa.im * d.im) * h;
            out[j + 1] += (pa.re * e1.re - pa.im * e1.im) * h;
        }
        pa = pb;
    }
}

/// Trapezoid weights on the nodes (real).
pub fn trapezoid_weights(x: &[f64]) -> Vec<f64> {
    filon_weights(x, 0.0).iter().map(|c| c.re).collect()
}

/// G_zz(k) at the nodes of one frequency, with cubic (4-point Lagrange) interpolation between them
/// and a 1/k continuation beyond the last node (the quasi-static behaviour of the top layer).
#[derive(Debug, Clone)]
pub struct Table {
    k: Vec<f64>,
    g: Vec<C>,
    /// Per interval i: the Lagrange cubic of the stencil starting at i − 1 in powers of u = k − k_i
    /// ([c0, c1, c2, c3], c0 = G_i): a look-up is three Horner steps.
    cubic: Vec<[C; 4]>,
}

impl Table {
    /// Tabulates `f` at the nodes `k` (increasing, at least 4). `None` when `f` fails somewhere.
    pub fn new(k: Vec<f64>, mut f: impl FnMut(f64) -> Option<C>) -> Option<Self> {
        if k.len() < 4 {
            return None;
        }
        let g: Option<Vec<C>> = k.iter().map(|&k| f(k)).collect();
        let g = g?;
        let n = k.len();
        let cubic = (0..n - 1)
            .map(|i| {
                let s = stencil(i, n);
                // Node offsets from k_i; L_m(u) = Π_{q≠m} (u − e_q) / (e_m − e_q).
                let e = [k[s] - k[i], k[s + 1] - k[i], k[s + 2] - k[i], k[s + 3] - k[i]];
                let mut c = [C::default(); 4];
                for m in 0..4 {
                    let [a, b, d] = [(m + 1) % 4, (m + 2) % 4, (m + 3) % 4].map(|q| e[q]);
                    let den = (e[m] - a) * (e[m] - b) * (e[m] - d);
                    let w = g[s + m] / den;
                    c[3] += w;
                    c[2] -= w * (a + b + d);
                    c[1] += w * (a * b + a * d + b * d);
                }
                // At u = 0 the cubic is the node value itself.
                c[0] = g[i];
                c
            })
            .collect();
        Some(Self { k, g, cubic })
    }

    /// Nodes [rad/m].
    pub fn nodes(&self) -> &[f64] {
        &self.k
    }

    /// Values at the nodes.
    pub fn values(&self) -> &[C] {
        &self.g
    }

    /// Last node [rad/m] and k·G there (the 1/k coefficient of the continuation).
    pub fn tail_coefficient(&self) -> (f64, C) {
        let n = self.k.len() - 1;
        (self.k[n], self.g[n] * self.k[n])
    }

    /// Interpolated value at k ≥ 0. `cursor` is an interval index hint: walks of increasing k
    /// cost O(1) per call.
    #[inline(always)]
    pub fn at(&self, cursor: &mut usize, k: f64) -> C {
        let n = self.k.len();
        let last = self.k[n - 1];
        if k >= last {
            return self.g[n - 1] * (last / k);
        }
        let mut i = (*cursor).min(n - 2);
        while i + 1 < n - 1 && self.k[i + 1] <= k {
            i += 1;
        }
        while i > 0 && self.k[i] > k {
            i -= 1;
        }
        *cursor = i;
        let [c0, c1, c2, c3] = &self.cubic[i];
        let u = k - self.k[i];
        c0 + (c1 + (c2 + c3 * u) * u) * u
    }
}

/// First node of the 4-point stencil around interval i of n nodes.
#[inline]
fn stencil(i: usize, n: usize) -> usize {
    i.saturating_sub(1).min(n - 4)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cosine weights integrate (2 + x) cos(16 x) over [0, 3] exactly (closed form), and are
    /// the real parts of the complex weights bit for bit (small and large θ, a repeated node, y = 0).
    #[test]
    fn cosine_filon_weights_are_the_real_parts() {
        let x: Vec<f64> = (0..=40).map(|i| 3.0 * (i as f64 / 40.0).powf(1.3)).collect();
        let mut w = Vec::new();
        filon_cos_weights_into(&x, 16.0, &mut w);
        let got: f64 = x.iter().zip(&w).map(|(x, w)| (2.0 + x) * w).sum();
        // ∫ (2 + x) cos(yx) dx = (2 + x) sin(yx)/y + cos(yx)/y²
        let f = |x: f64| (2.0 + x) * (16.0 * x).sin() / 16.0 + (16.0 * x).cos() / 256.0;
        let exact = f(3.0) - f(0.0);
        assert!((got - exact).abs() < 1e-13, "{got} vs {exact}");
        let mut nodes = x.clone();
        nodes.insert(10, nodes[10]);
        for y in [0.0, 0.3, 16.0, -7.5, 250.0] {
            filon_cos_weights_into(&nodes, y, &mut w);
            let re: Vec<f64> = filon_weights(&nodes, y).iter().map(|c| c.re).collect();
            assert_eq!(w, re, "y = {y}");
        }
    }

    #[test]
    fn filon_integrates_oscillating_kernels_exactly_for_linear_functions() {
        // ∫_0^3 (2 + x) cos(16 x) dx and ∫_0^3 (2 + x) sin(16 x) dx, in closed form.
        let x: Vec<f64> = vec![0.0, 0.4, 0.45, 1.3, 2.0, 3.0];
        let y = 16.0;
        let w = filon_weights(&x, y);
        let got: C = x.iter().zip(&w).map(|(&xi, wi)| wi * (2.0 + xi)).sum();
        let f = |x: f64| C::new((2.0 + x) * (y * x).sin() / y + (y * x).cos() / (y * y), -(2.0 + x) * (y * x).cos() / y + (y * x).sin() / (y * y));
        let want = f(3.0) - f(0.0);
        assert!((got - want).norm() < 1e-13, "{got} vs {want}");
        // y → 0 gives the trapezoid rule, exact for linear functions.
        let t = trapezoid_weights(&x);
        let s: f64 = x.iter().zip(&t).map(|(xi, ti)| ti * (2.0 + xi)).sum();
        assert!((s - (6.0 + 4.5)).abs() < 1e-13);
        // A smooth non-linear function converges at second order.
        let fine: Vec<f64> = (0..=3000).map(|i| i as f64 * 1e-3).collect();
        let w = filon_weights(&fine, y);
        let got: C = fine.iter().zip(&w).map(|(&xi, wi)| wi * (-xi).exp()).sum();
        let want = (C::new(-1.0, y) * 3.0).exp() / C::new(-1.0, y) - 1.0 / C::new(-1.0, y);
        assert!((got - want).norm() < 1e-7, "{got} vs {want}");
    }

    #[test]
    fn e01_matches_high_precision_values_and_the_closed_form() {
        assert_eq!(e01(0.0), (C::new(1.0, 0.0), C::new(0.5, 0.0)));
        // The series (|θ| < 0.5) against ∫_0^1 e^{iθs} ds and ∫_0^1 s e^{iθs} ds by mpmath 1.3.0
        // `quad` at 40 digits (computed once): (θ, Re E0, Im E0, Re E1, Im E1).
        let reference = [
            (0.05, 0.999_583_385_413_566_575_9, 0.024_994_792_100_675_068_74, 0.499_687_543_400_065_201_1, 0.016_662_500_372_006_586_69),
            (0.3, 0.985_067_355_537_798_583_7, 0.148_878_369_581_313_267_9, 0.488_806_123_600_087_690_8, 0.099_102_888_040_641_880_14),
            (0.45, 0.966_590_075_802_733_800_9, 0.221_228_661_438_495_729_6, 0.474_970_828_161_632_179_6, 0.146_984_385_444_570_842_8),
            (0.499, 0.959_013_459_871_396_902_9, 0.244_365_634_152_648_722_6, 0.469_302_770_186_730_124_1, 0.162_228_279_185_508_247_3),
            (-0.499, 0.959_013_459_871_396_902_9, -0.244_365_634_152_648_722_6, 0.469_302_770_186_730_124_1, -0.162_228_279_185_508_247_3),
        ];
        for (t, r0, i0, r1, i1) in reference {
            let (a0, a1) = e01(t);
            assert!((a0 - C::new(r0, i0)).norm() < 2e-16 && (a1 - C::new(r1, i1)).norm() < 2e-16, "θ = {t}: {a0} {a1}");
        }
        // Above, the closed form with 1/(iθ) = −i/θ against it with complex division.
        for t in [0.5, 0.7, -2.0, 40.0, -1e3] {
            let e = C::new(0.0, t).exp();
            let iz = C::new(0.0, t);
            let (b0, b1) = ((e - 1.0) / iz, e / iz + (e - 1.0) / (t * t));
            let (a0, a1) = e01(t);
            assert!((a0 - b0).norm() < 3e-16 && (a1 - b1).norm() < 3e-16, "θ = {t}: {a0} {a1} vs {b0} {b1}");
        }
    }

    /// M_0 and M_1 are e01's; M_2 against ∫_0^1 s² e^{iθs} ds by mpmath 1.3.0 `quad` at 40 digits
    /// (computed once): (θ, Re M2, Im M2), on both sides of the series' switch at |θ| = 0.5.
    #[test]
    fn e012_matches_e01_and_high_precision_second_moments() {
        let reference = [
            (0.0, 1.0 / 3.0, 0.0),
            (0.05, 0.333_083_370_533_303_108_4, 0.012_496_528_103_283_110_57),
            (0.3, 0.324_381_435_266_852_716_1, 0.074_252_526_915_231_206_67),
            (0.499, 0.308_799_916_041_704_528_8, 0.121_330_644_921_106_133_9),
            (-0.499, 0.308_799_916_041_704_528_8, -0.121_330_644_921_106_133_9),
            (0.7, 0.285_744_473_671_633_544_4, 0.165_645_670_356_690_958_6),
            (-7.5, 0.132_944_660_166_056_225_7, 0.015_964_364_659_980_011_56),
        ];
        for (t, re, im) in reference {
            let [m0, m1, m2] = e012_with(t, || cis(t));
            assert_eq!((m0, m1), e01(t), "θ = {t}");
            // The by-parts M_2 loses ~ε/θ³ just above the switch.
            assert!((m2 - C::new(re, im)).norm() < 2e-15, "θ = {t}: {m2} vs {re} + {im}i");
        }
    }

    #[test]
    fn table_interpolates_cubics_exactly_and_walks_both_ways() {
        let spec = NodeSpec { fine_start: 0.1, mid_end: 0.0, mid_ratio: 0.0, fine_end: 2.0, fine_ratio: 0.05, coarse_ratio: 0.2, max_step: 0.3, end: 10.0, low_intervals: 4 };
        let k = spec.nodes();
        assert!(k.windows(2).all(|w| w[1] > w[0]) && k[0] == 0.0 && *k.last().unwrap() == 10.0);
        assert!(k.windows(2).all(|w| w[1] - w[0] <= 0.3 + 1e-12 || w[0] < 2.0));
        let f = |x: f64| C::new(1.0 + x - 0.3 * x * x + 0.01 * x * x * x, 2.0 * x);
        let t = Table::new(k, |x| Some(f(x))).unwrap();
        let mut cur = 0;
        for q in [0.0, 0.01, 0.37, 1.999, 5.5, 9.99, 0.2, 0.05] {
            let v = t.at(&mut cur, q);
            assert!((v - f(q)).norm() < 1e-10, "{q}: {v} vs {}", f(q));
        }
        // Beyond the last node: 1/k continuation.
        let v = t.at(&mut cur, 20.0);
        assert!((v - f(10.0) * 0.5).norm() < 1e-12);
    }
}
