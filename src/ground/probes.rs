//! Stand-alone ground responses for checks against independent solvers (`crossvib greens`):
//! G_zz(k, f) at given wavenumbers, and the surface displacement at distances r from a unit vertical
//! harmonic point load, u_z(r) = (1/2π) ∫_0^∞ G_zz(k) J0(kr) k dk.

use super::grid::{NodeSpec, Table};
use super::layered::LayeredSoil;
use crate::error::ChainError;
use num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::PI;

type C = Complex64;

/// Bessel function J0(x) for x ≥ 0: power series below 12, Hankel's asymptotic expansion above
/// (both accurate to ≈1e-11 absolute).
pub fn bessel_j0(x: f64) -> f64 {
    let x = x.abs();
    if x < 12.0 {
        let q = -x * x / 4.0;
        let (mut term, mut sum) = (1.0, 1.0);
        for m in 1..60 {
            term *= q / ((m * m) as f64);
            sum += term;
            if term.abs() < 1e-17 * sum.abs().max(1e-300) {
                break;
            }
        }
        sum
    } else {
        // P ~ Σ (−1)^m a_{2m}/x^{2m}, Q ~ −Σ (−1)^m a_{2m+1}/x^{2m+1}, a_n = Π_{j=1..n} (2j−1)²/(8 j)
        // (Abramowitz & Stegun 9.2.5, ν = 0)
        let (mut p, mut q) = (0.0, 0.0);
        let mut a = 1.0;
        let mut xn = 1.0;
        for n in 0..30 {
            if n > 0 {
                let j = n as f64;
                a *= (2.0 * j - 1.0).powi(2) / (8.0 * j);
                xn *= x;
            }
            let t = a / xn;
            match n % 4 {
                0 => p += t,
                1 => q -= t,
                2 => p -= t,
                _ => q += t,
            }
            if t < 1e-16 {
                break;
            }
        }
        let chi = x - PI / 4.0;
        (2.0 / (PI * x)).sqrt() * (p * chi.cos() - q * chi.sin())
    }
}

/// G_zz(k) [m³/N] of the soil at frequency `f_hz` for each wavenumber in `ks` [rad/m].
pub fn gzz_at(soil: &LayeredSoil, f_hz: f64, ks: &[f64]) -> Result<Vec<C>, ChainError> {
    let omega = 2.0 * PI * f_hz;
    ks.iter()
        .map(|&k| {
            if !(k.is_finite() && k >= 0.0) {
                return Err(ChainError::stage("ground", format!("wavenumber {k} must be finite and ≥ 0")));
            }
            soil.gzz(k, omega).ok_or_else(|| ChainError::stage("ground", format!("G_zz is singular at k = {k}, f = {f_hz} Hz")))
        })
        .collect()
}

/// Settings of the point-load Hankel transform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HankelSettings {
    /// Relative wavenumber step of the G_zz table where the soil has its poles [-].
    pub relative_step: f64,
    /// Uniform quadrature steps per 2π/r [-].
    pub points_per_period: f64,
}

impl Default for HankelSettings {
    fn default() -> Self {
        Self { relative_step: 0.002, points_per_period: 24.0 }
    }
}

/// Surface vertical displacement [m] at each distance in `rs` [m] from a unit (1 N) vertical
/// harmonic point load at frequency `f_hz` > 0. The static-like 1/k part of G_zz is transformed in
/// closed form (A/(2π r)); the remainder by the trapezoid rule on a uniform k grid that resolves both
/// J0(kr) and the soil's poles.
pub fn point_load_displacement(soil: &LayeredSoil, f_hz: f64, rs: &[f64], s: HankelSettings) -> Result<Vec<C>, ChainError> {
    if !(f_hz.is_finite() && f_hz > 0.0) {
        return Err(ChainError::stage("ground", format!("frequency {f_hz} Hz must be positive")));
    }
    let omega = 2.0 * PI * f_hz;
    let cs = soil.min_shear_speed();
    let h_min = soil.layers.iter().map(|(h, _)| *h).fold(f64::INFINITY, f64::min);
    let k_end = (30.0 * omega / cs).max(if h_min.is_finite() { 30.0 / h_min } else { 0.0 });
    let spec = NodeSpec {
        fine_start: 0.3 * omega / soil.max_p_speed(),
        mid_end: 0.0,
        mid_ratio: 0.0,
        fine_end: 1.5 * omega / cs,
        fine_ratio: s.relative_step,
        coarse_ratio: 0.02,
        max_step: f64::INFINITY,
        end: k_end,
        low_intervals: 16,
    };
    let table = Table::new(spec.nodes(), |k| soil.gzz(k, omega)).ok_or_else(|| ChainError::stage("ground", "G_zz is singular"))?;
    let (_, a) = table.tail_coefficient();
    let loss = soil.min_loss_factor().max(1e-4);
    let mut out = Vec::with_capacity(rs.len());
    for &r in rs {
        if !(r.is_finite() && r > 0.0) {
            return Err(ChainError::stage("ground", format!("distance {r} m must be positive")));
        }
        // Step: resolve J0(kr) and the narrowest pole (width ≈ η k_R / 2 at k_R ≈ ω/(0.87 C_s)).
        let pole = 0.5 * loss * omega / cs;
        let h = (2.0 * PI / (r * s.points_per_period)).min(pole / 2.0);
        let n = (k_end / h).ceil() as usize;
        if n > 5_000_000 {
            return Err(ChainError::stage("ground", format!("distance {r} m needs too many wavenumbers; lower the distance or raise the damping")));
        }
        let h = k_end / n as f64;
        let mut cur = 0usize;
        let mut sum = C::default();
        for i in 0..=n {
            let k = i as f64 * h;
            let w = if i == 0 || i == n { 0.5 * h } else { h };
            let g = table.at(&mut cur, k);
            sum += (g * k - a) * (bessel_j0(k * r) * w);
        }
        out.push((sum + a / r) / (2.0 * PI));
    }
    Ok(out)
}

/// A synthetic equivalent roughness for checks and benchmarks (not a model of a crossing): a
/// symmetric V-shaped dip of depth `depth` [m] and total length 2L [m] met at `speed` [m/s], on the
/// grid 0, df, … f_max [Hz]: u1(f) = (1/c) R̃(2πf/c), R̃(β) = −depth L sinc²(βL/2) [m s].
pub fn dip_roughness(depth: f64, half_length: f64, speed: f64, df: f64, f_max: f64) -> crate::roughness::RoughnessOutput {
    let n = (f_max / df).max(1.0) as usize;
    let f_hz: Vec<f64> = (0..=n).map(|i| i as f64 * df).collect();
    let u1_m = f_hz
        .iter()
        .map(|&f| {
            let x = PI * f / speed * half_length;
            let s = if x.abs() < 1e-8 { 1.0 } else { x.sin() / x };
            C::new(-depth * half_length * s * s / speed, 0.0)
        })
        .collect();
    crate::roughness::RoughnessOutput { f_hz, u1_m, ..Default::default() }
}

/// JSON of `crossvib greens`.
#[derive(Debug, Clone, Serialize)]
pub struct GreensProbe {
    pub f_hz: f64,
    /// Wavenumbers [rad/m] and G_zz [m³/N] as [re, im].
    pub k_rad_per_m: Vec<f64>,
    pub gzz_m3_per_n: Vec<C>,
    /// Distances [m] and the surface vertical displacement per unit point load [m/N] as [re, im].
    pub r_m: Vec<f64>,
    pub displacement_m_per_n: Vec<C>,
}

/// `crossvib greens`: G_zz(k) at `ks` and the point-load surface displacement at `rs` for the soil
/// of scenario `s` at `f_hz`.
pub fn greens_probe(s: &crate::scenario::Scenario, f_hz: f64, ks: &[f64], rs: &[f64]) -> Result<GreensProbe, ChainError> {
    let soil = LayeredSoil::from_scenario(&s.soil, s.soil_base)?;
    if !(f_hz.is_finite() && f_hz > 0.0 && f_hz <= 2000.0) {
        return Err(ChainError::stage("ground", format!("frequency must be in (0, 2000] Hz (got {f_hz})")));
    }
    Ok(GreensProbe {
        f_hz,
        k_rad_per_m: ks.to_vec(),
        gzz_m3_per_n: gzz_at(&soil, f_hz, ks)?,
        r_m: rs.to_vec(),
        displacement_m_per_n: point_load_displacement(&soil, f_hz, rs, HankelSettings::default())?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bessel_j0_reference_values() {
        // Reference values from mpmath 1.3 (`mpmath.besselj(0, x)`, 17 digits), generated once.
        for (x, want) in [(0.0, 1.0), (1.0, 0.765_197_686_557_966_6), (2.404_825_557_695_773, 0.0), (5.0, -0.177_596_771_314_338_3), (10.0, -0.245_935_764_451_348_3), (11.9, 0.025_049_441_699_589_64), (12.0, 0.047_689_310_796_833_54), (12.1, 0.069_666_773_606_807_31), (20.0, 0.167_024_664_340_583_1), (100.0, 0.019_985_850_304_223_12)] {
            let got = bessel_j0(x);
            let tol = 1e-11;
            assert!((got - want).abs() < tol, "J0({x}) = {got}, want {want}");
        }
        // Continuity across the switch at 12.
        assert!((bessel_j0(12.0 - 1e-9) - bessel_j0(12.0 + 1e-9)).abs() < 1e-9); // slope J1(12) ≈ 0.22
    }
}
