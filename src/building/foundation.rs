//! The foundation's own response on the layered soil (physical method, inertial interaction).
//!
//! The footprint L × W carries a uniform vertical load; its mean displacement per unit force is the
//! wavenumber integral of the soil's surface compliance G_zz(k, ω) (`ground::layered`) against the
//! footprint's form |F(k)|² (F the Fourier transform of the footprint's indicator):
//!   C(ω) = w̄/P = (1/(4π² A²)) ∫∫ G_zz(|k|, ω) |F(k)|² d²k = (1/2π) ∫_0^∞ k G_zz(k, ω) Φ(k) dk,
//! with Φ(k) = ⟨|F/A|²⟩ over the direction of k, F/A = sinc(k_x L/2) sinc(k_y W/2). The dynamic
//! stiffness is K(ω) = 1/C(ω) (a flexible uniform load's mean, not a rigid slab's: on a halfspace the
//! rigid circle's static stiffness is 8 % higher), and the building's mass M = m″ A on it gives the
//! foundation's velocity per kinematically averaged free-field velocity H = K/(K − ω²M) (e^{+iωt}).
//! K(ω) is tabulated once per soil, footprint and frequency range and kept in a small cache: a map
//! asks for it at every point.

use crate::ground::evanescent::gauss_legendre;
use crate::ground::layered::LayeredSoil;
use crate::interp;
use crate::scenario::{Footprint, Scenario};
use num_complex::Complex64;
use std::f64::consts::PI;
use std::sync::{Arc, Mutex, OnceLock};

type C = Complex64;

/// Frequencies of the K(ω) table per octave (log-spaced; cubic interpolation between; on the seed
/// case the band steps differ from 8 per octave with coarse panels 1.15 by at most 0.23 dB, at 50 Hz).
const PER_OCTAVE: f64 = 4.0;
/// Panels of the form table Φ(k) per unit of ln k (ratio e^{1/100} ≈ 1.01).
const FORM_PER_LN: f64 = 100.0;
/// The form table ends at k·min(L, W) = this; above, Φ ∝ k⁻³ (its asymptote), a part below 1e-5.
const FORM_END: f64 = 400.0;

/// The 8-point Gauss–Legendre rule on [−1, 1].
fn rule() -> &'static (Vec<f64>, Vec<f64>) {
    static RULE: OnceLock<(Vec<f64>, Vec<f64>)> = OnceLock::new();
    RULE.get_or_init(|| gauss_legendre(8))
}

/// The 4-point rule for the fine panels near the soil's poles: each panel is shorter than a pole's
/// width: 8 points there change C(ω) by at most 1.3e-4 of itself on the seed's soil (2–512 Hz),
/// against the coarse panels' 1.5e-3, and take a third more calls of G_zz.
fn fine_rule() -> &'static (Vec<f64>, Vec<f64>) {
    static RULE: OnceLock<(Vec<f64>, Vec<f64>)> = OnceLock::new();
    RULE.get_or_init(|| gauss_legendre(4))
}

fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-8 { 1.0 } else { x.sin() / x }
}

/// Φ(k) = ⟨sinc²(k cosθ L/2) sinc²(k sinθ W/2)⟩ over θ [-], by composite Gauss–Legendre on
/// [0, π/2] (the rectangle's symmetry) with panels short against the oscillations in θ.
pub fn form_direct(k: f64, length_m: f64, width_m: f64) -> f64 {
    let (x, w) = rule();
    let panels = (k * length_m.max(width_m) / 16.0).ceil().max(2.0) as usize;
    let h = 0.5 * PI / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let mid = (p as f64 + 0.5) * h;
        for (xi, wi) in x.iter().zip(w) {
            let t = mid + 0.5 * h * xi;
            let (s, c) = t.sin_cos();
            sum += wi * (sinc(0.5 * k * c * length_m) * sinc(0.5 * k * s * width_m)).powi(2);
        }
    }
    sum * 0.5 * h / (0.5 * PI)
}

/// Φ(k) tabulated on a log grid in k (it depends on the footprint only).
struct Form {
    /// The table's first k, 10⁻³/max(L, W) [rad/m].
    k0: f64,
    ln_k0: f64,
    dln: f64,
    values: Vec<f64>,
    /// k at the table's end [rad/m]: Φ ∝ k⁻³ beyond.
    k_end: f64,
}

impl Form {
    fn new(length_m: f64, width_m: f64) -> Self {
        let k0 = 1e-3 / length_m.max(width_m);
        let k_end = FORM_END / length_m.min(width_m);
        let n = ((k_end / k0).ln() * FORM_PER_LN).ceil() as usize + 1;
        let dln = (k_end / k0).ln() / (n - 1) as f64;
        let values = (0..n).map(|i| form_direct(k0 * (i as f64 * dln).exp(), length_m, width_m)).collect();
        Self { k0, ln_k0: k0.ln(), dln, values, k_end }
    }

    fn at(&self, k: f64) -> f64 {
        if k >= self.k_end {
            return self.values[self.values.len() - 1] * (self.k_end / k).powi(3);
        }
        let u = ((k.ln() - self.ln_k0) / self.dln).max(0.0);
        let i = (u.floor() as usize).min(self.values.len() - 2);
        interp::lerp(self.values[i], self.values[i + 1], (u - i as f64).min(1.0))
    }
}

/// Mean displacement of the uniformly loaded footprint per unit force C(ω) [m/N] on `soil` at ω
/// [rad/s] (ω = 0 only on a soil with a finite static compliance).
fn compliance(soil: &LayeredSoil, form: &Form, omega: f64) -> C {
    compliance_by(soil, form, omega, fine_rule(), rule(), 1.25)
}

/// [`compliance`] with the rules of the fine and the coarse panels and the coarse panels' ratio.
fn compliance_by(soil: &LayeredSoil, form: &Form, omega: f64, fine_rule: &(Vec<f64>, Vec<f64>), coarse_rule: &(Vec<f64>, Vec<f64>), coarse: f64) -> C {
    let eta = soil.min_loss_factor().clamp(0.0, 1.0);
    // Fine panels where the soil's waves have their poles (widths ≈ η k/2), coarse elsewhere.
    let fine = 1.0 + (eta / 3.0).clamp(0.002, 0.03);
    let (band_lo, band_hi) = (0.5 * omega / soil.max_p_speed(), 1.3 * omega / soil.min_shear_speed());
    let k_first = (10.0 * form.k0).min(if omega > 0.0 { 0.5 * band_lo } else { f64::INFINITY });
    let k_last = (2.0 * band_hi).max(form.k_end);
    let integrand = |k: f64| soil.gzz(k, omega).map_or(C::new(0.0, 0.0), |g| g * (k * form.at(k)));
    let panel = |a: f64, b: f64, (x, w): &(Vec<f64>, Vec<f64>)| -> C {
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        x.iter().zip(w).map(|(xi, wi)| integrand(mid + half * xi) * *wi).sum::<C>() * half
    };
    let mut sum = panel(0.0, k_first, coarse_rule);
    let mut a = k_first;
    while a < k_last {
        let near_poles = omega > 0.0 && a * fine >= band_lo && a <= band_hi;
        let b = (a * if near_poles { fine } else { coarse }).min(k_last);
        sum += panel(a, b, if near_poles { fine_rule } else { coarse_rule });
        a = b;
    }
    // Tail: k G_zz → constant (quasi-static), Φ ∝ k⁻³: ∫_K^∞ = K · (k G Φ)(K) / 2.
    sum += integrand(k_last) * (0.5 * k_last);
    sum / (2.0 * PI)
}

/// C(ω) [m/N] of `footprint` on `soil` at ω [rad/s], without a table (for checks).
pub fn mean_compliance(soil: &LayeredSoil, footprint: &Footprint, omega: f64) -> C {
    compliance(soil, &Form::new(footprint.length_m, footprint.width_m), omega)
}

/// The foundation's dynamic stiffness K(ω) = 1/C(ω) [N/m] tabulated over a frequency range.
#[derive(Debug, Clone)]
pub struct FoundationStiffness {
    /// log f of the table [ln Hz].
    ln_f: Vec<f64>,
    /// Compliance C(ω) [m/N] (interpolated: smoother than K).
    compliance: Vec<C>,
    /// Footprint area A [m²].
    pub area_m2: f64,
}

impl FoundationStiffness {
    /// The table over [f_lo, f_hi] [Hz] for a footprint on `soil`.
    pub fn new(soil: &LayeredSoil, footprint: &Footprint, f_lo: f64, f_hi: f64) -> Self {
        let f_lo = f_lo.max(0.1);
        let f_hi = f_hi.max(f_lo * 1.01);
        let n = ((f_hi / f_lo).log2() * PER_OCTAVE).ceil() as usize + 1;
        let ln_f: Vec<f64> = (0..n).map(|i| f_lo.ln() + (f_hi / f_lo).ln() * i as f64 / (n - 1) as f64).collect();
        let form = Form::new(footprint.length_m, footprint.width_m);
        let each = |lf: &f64| compliance(soil, &form, 2.0 * PI * lf.exp());
        let compliance = crate::parallel::par_map(&ln_f, each);
        Self { ln_f, compliance, area_m2: footprint.length_m * footprint.width_m }
    }

    /// K(ω) [N/m] at f [Hz] (held beyond the table).
    pub fn stiffness(&self, f: f64) -> C {
        let c = interp::cubic_held(&self.ln_f, &self.compliance, f.max(1e-6).ln()).unwrap_or(C::new(f64::NAN, 0.0));
        1.0 / c
    }

    /// Foundation velocity per kinematically averaged free-field velocity, K/(K − ω²M), for a mass per
    /// footprint area m″ [kg/m²]: 1 without mass.
    pub fn response(&self, f: f64, mass_per_area: f64) -> C {
        if !(mass_per_area > 0.0) || !(f > 0.0) {
            return C::new(1.0, 0.0);
        }
        let k = self.stiffness(f);
        let m = mass_per_area * self.area_m2;
        k / (k - (2.0 * PI * f).powi(2) * m)
    }
}

/// The mean static settlement per unit force of a uniform load over a rectangle L × W on a
/// homogeneous halfspace of shear modulus G and Poisson ratio ν [m/N]: Boussinesq's point-load
/// settlement (1 − ν)/(2πG r) averaged over the rectangle twice, with the rectangle's closed-form
/// ∫∫∫∫ dA dA′/|x − x′| = (2/3)(L³ + W³ − D³) + 2L²W asinh(W/L) + 2LW² asinh(L/W), D = √(L² + W²).
pub fn halfspace_static_compliance(shear_modulus: f64, nu: f64, length_m: f64, width_m: f64) -> f64 {
    let (l, w) = (length_m, width_m);
    let d = l.hypot(w);
    let double = (2.0 / 3.0) * (l.powi(3) + w.powi(3) - d.powi(3)) + 2.0 * l * l * w * (w / l).asinh() + 2.0 * l * w * w * (l / w).asinh();
    (1.0 - nu) / (2.0 * PI * shear_modulus) * double / (l * w).powi(2)
}

/// The table the physical method uses for a building with a mass: over the one-third-octave bands
/// whose centres run from `first_hz` to `last_hz` (the ground's bands), from the cache like
/// [`stiffness_for`]; `None` for the table methods, a massless building or no building.
pub fn stiffness_over_bands(s: &Scenario, first_hz: f64, last_hz: f64) -> Option<Arc<FoundationStiffness>> {
    let b = s.receiver.building.as_ref()?;
    if b.method != crate::scenario::BuildingMethod::Physical || !(b.footprint.mass_per_area_kg_m2 > 0.0) {
        return None;
    }
    stiffness_for(s, crate::signal::Band::containing(first_hz).lower, crate::signal::Band::containing(last_hz).upper)
}

/// The table for a scenario's soil and building footprint over [f_lo, f_hi] [Hz], from the cache
/// when the same soil, footprint and range were asked for before; `None` when the soil has no
/// layered model.
pub fn stiffness_for(s: &Scenario, f_lo: f64, f_hi: f64) -> Option<Arc<FoundationStiffness>> {
    let b = s.receiver.building.as_ref()?;
    static CACHE: Mutex<Vec<(String, Arc<FoundationStiffness>)>> = Mutex::new(Vec::new());
    let key = serde_json::to_string(&(&s.soil, s.soil_base, &b.footprint.length_m, &b.footprint.width_m, f_lo, f_hi)).ok()?;
    if let Some(hit) = CACHE.lock().ok()?.iter().find(|(k, _)| *k == key) {
        return Some(hit.1.clone());
    }
    let soil = LayeredSoil::from_scenario(&s.soil, s.soil_base).ok()?;
    let table = Arc::new(FoundationStiffness::new(&soil, &b.footprint, f_lo, f_hi));
    let mut cache = CACHE.lock().ok()?;
    if cache.len() >= 4 {
        cache.remove(0);
    }
    cache.push((key, table.clone()));
    Some(table)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::layered::Material;
    use crate::scenario::SoilLayer;

    fn seed_halfspace() -> (LayeredSoil, f64, f64, f64) {
        let l = SoilLayer::seed_halfspace();
        let m = Material::new(l.dilatational_wave_speed, l.shear_wave_speed, l.density, l.loss_factor);
        (LayeredSoil::halfspace(m), l.shear_wave_speed, l.density, l.poisson_ratio())
    }

    #[test]
    fn the_form_is_one_at_zero_and_falls_as_its_asymptote() {
        assert!((form_direct(1e-9, 12.0, 10.0) - 1.0).abs() < 1e-15);
        let f = Form::new(12.0, 10.0);
        // The table against the direct angular average between nodes.
        // The table against the direct angular average between nodes: 1e-4 up to kL ≈ 20, 5e-3 at
        // kL ≈ 110 (where Φ ≈ 1e-5 of its start and its part of the integral is as small).
        for (k, tol) in [(0.013, 1e-6), (0.4, 1e-4), (1.7, 1e-4), (9.3, 6e-3)] {
            assert!((f.at(k) / form_direct(k, 12.0, 10.0) - 1.0).abs() < tol, "{k}");
        }
    }

    /// Convergence: C(ω) by the table's panels and rules against the same integral with 16 points
    /// in every panel and the coarse panels a fifth as wide (ratio 1.05), from 2 to 512 Hz on the
    /// seed's soil for the apartment block's footprint. Measured: 1.54e-3 (the coarse panels' ratio
    /// 1.25 is what it is made of; 8 points in the fine panels too: 1.52e-3).
    #[test]
    fn the_compliance_converges_in_its_panels() {
        let s = Scenario::default();
        let soil = LayeredSoil::from_scenario(&s.soil, s.soil_base).unwrap();
        let fp = (crate::building::presets::BUILDING_PRESETS[1].building)().footprint;
        let form = Form::new(fp.length_m, fp.width_m);
        let g16 = gauss_legendre(16);
        let mut worst: f64 = 0.0;
        for i in 0..40 {
            let omega = 2.0 * PI * 2.0 * 2f64.powf(i as f64 / 5.0);
            let fine = compliance_by(&soil, &form, omega, &g16, &g16, 1.05);
            worst = worst.max(((compliance(&soil, &form, omega) - fine) / fine).norm());
        }
        assert!(worst < 1.6e-3, "{worst}");
    }

    /// ω = 0 on a halfspace: the wavenumber integral gives the closed-form mean settlement.
    #[test]
    fn the_static_compliance_is_the_mean_boussinesq_settlement() {
        let (soil, cs, rho, nu) = seed_halfspace();
        let eta = SoilLayer::seed_halfspace().loss_factor;
        for (l, w) in [(10.0, 10.0), (20.0, 10.0), (12.0, 3.0)] {
            let got = compliance(&soil, &Form::new(l, w), 0.0);
            let g = C::new(cs * cs * rho, cs * cs * rho * eta);
            let want = halfspace_static_compliance(1.0, nu, l, w) / g;
            assert!(((got - want) / want).norm() < 5e-5, "{l}×{w}: {got} against {want}");
        }
        // The square's influence factor (1 − ν²) p B/E × 0.946 (Timoshenko & Goodier's average).
        let c = halfspace_static_compliance(1.0, 0.3, 1.0, 1.0);
        let e = 2.0 * 1.3;
        assert!((c * e / (1.0 - 0.09) - 0.9464).abs() < 1e-4);
    }

    /// High frequency (a0 = ωW/(2C_s) ≫ 1): each part of the footprint radiates a plane P wave
    /// downwards, K → iωρC_p A (the column's impedance), up to edge terms O(1/a0).
    #[test]
    fn at_high_frequency_the_stiffness_is_the_p_wave_impedance() {
        let (soil, cs, rho, _) = seed_halfspace();
        let l = SoilLayer::seed_halfspace();
        let cp = Material::new(l.dilatational_wave_speed, cs, rho, l.loss_factor).cp;
        let fp = Footprint { length_m: 10.0, width_m: 10.0, ..Default::default() };
        for a0 in [5.0, 10.0, 20.0, 40.0] {
            let f = a0 * cs / (PI * fp.width_m);
            let t = FoundationStiffness::new(&soil, &fp, f, f * 1.02);
            let want = C::new(0.0, 2.0 * PI * f) * rho * cp * 100.0;
            let e = ((t.stiffness(f) - want) / want).norm();
            // Measured: 3.6 %, 4.3 %, 1.4 %, 0.9 %.
            assert!(e < 0.5 / a0, "a0 = {a0}: {e}");
        }
    }

    /// A heavy building on a halfspace: the foundation's resonance at √(K₀/M)/2π (a0 = ω₀a/C_s ≪ 1,
    /// where K is near its static value), its peak bounded by the soil's radiation damping: Lysmer's
    /// analog ζ = 0.425/√B_z, B_z = (1 − ν)M/(4ρa³) (Richart, Hall & Woods 1970, a rigid disc of
    /// the same area), plus η/2 of the soil's hysteresis.
    #[test]
    fn a_heavy_building_resonates_at_the_static_mass_spring_frequency() {
        let (soil, cs, rho, nu) = seed_halfspace();
        let eta = SoilLayer::seed_halfspace().loss_factor;
        let fp = Footprint { length_m: 20.0, width_m: 20.0, ..Default::default() };
        let k0 = (1.0 / (halfspace_static_compliance(1.0, nu, 20.0, 20.0) / C::new(cs * cs * rho, cs * cs * rho * eta))).re;
        let a = (400.0 / PI).sqrt();
        // (m″ [kg/m²], peak frequency within, |H| peak within): a0 = 0.45 and 0.20. Measured: peaks at
        // 0.943 f0 and 0.982 f0; |H| 2.49 against 2.01 and 4.12 against 3.60.
        for (m2, df, dh) in [(2e5, 0.07, 0.3), (1e6, 0.025, 0.16)] {
            let f0 = (k0 / (m2 * 400.0)).sqrt() / (2.0 * PI);
            let bz = (1.0 - nu) * m2 * 400.0 / (4.0 * rho * a.powi(3));
            let zeta = 0.425 / bz.sqrt() + eta / 2.0;
            let t = FoundationStiffness::new(&soil, &fp, 0.3 * f0, 3.0 * f0);
            let n = 400;
            let (fpk, peak) = (0..=n).map(|i| 0.3 * f0 * 10f64.powf(i as f64 / n as f64)).map(|f| (f, t.response(f, m2).norm())).fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
            assert!((fpk / f0 - 1.0).abs() < df, "{m2}: peak at {fpk} Hz, f0 {f0} Hz");
            assert!((peak * 2.0 * zeta - 1.0).abs() < dh, "{m2}: |H| {peak} against {}", 1.0 / (2.0 * zeta));
            // The massless foundation follows the kinematic average.
            assert_eq!(t.response(f0, 0.0), C::new(1.0, 0.0));
        }
    }
}
