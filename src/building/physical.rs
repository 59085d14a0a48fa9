//! The physical transfer: kinematic averaging of the free-field wave over the foundation's width, the
//! floor as a damped oscillator on the foundation, and the room's sound from the floor's velocity.

use num_complex::Complex64;
use std::f64::consts::PI;

/// Characteristic impedance of air ρ0 c at 20 °C [Pa s/m] (1.204 kg/m³ × 343.2 m/s).
pub const AIR_IMPEDANCE: f64 = 1.204 * 343.2;
/// Sound pressure reference [Pa].
pub const PRESSURE_REFERENCE: f64 = 2e-5;

/// Velocity of a floor (a single-degree-of-freedom oscillator, natural frequency f0, damping ratio ζ)
/// per velocity of its base: T = (1 + 2iζr)/(1 − r² + 2iζr), r = f/f0 (base excitation with a
/// viscous damper; e^{+iωt}).
pub fn transmissibility(f: f64, f0: f64, zeta: f64) -> Complex64 {
    let r = f / f0;
    let two_zr = Complex64::new(0.0, 2.0 * zeta * r);
    (1.0 + two_zr) / (1.0 - r * r + two_zr)
}

/// Average over a foundation of width `w` [m] of a wave e^{−iky} arriving across it, relative to its
/// centre: sin(kw/2)/(kw/2) (rigid, massless foundation: kinematic interaction only).
pub fn kinematic_average(k: f64, w: f64) -> f64 {
    let x = 0.5 * k * w;
    if x.abs() < 1e-8 { 1.0 } else { x.sin() / x }
}

/// The foundation and floor velocity per free-field velocity at f [Hz], with the surface wave's speed
/// `c_r` [m/s] for the wavenumber k = 2πf/c_r.
pub fn transfer(f: f64, c_r: f64, width_m: f64, f0: f64, zeta: f64) -> (f64, Complex64) {
    let a = kinematic_average(2.0 * PI * f / c_r, width_m);
    (a, transmissibility(f, f0, zeta) * a)
}

/// Reverberant sound pressure per floor velocity in a room [Pa s/m]: the floor radiates
/// W = ρc S σ ⟨v²⟩; the diffuse field holds ⟨p²⟩ = 4 ρc W / A, so p/v = ρc √(4 S σ / A).
pub fn pressure_per_velocity(floor_area_m2: f64, radiation_efficiency: f64, absorption_m2: f64) -> f64 {
    AIR_IMPEDANCE * (4.0 * floor_area_m2 * radiation_efficiency / absorption_m2).sqrt()
}

/// IEC 61672-1:2013 A-weighting as a complex response (Annex E poles f1 = 20.598997, f2 = 107.65265,
/// f3 = 737.86223, f4 = 12194.217 Hz; normalised to 0 dB at 1 kHz).
pub fn a_weighting(f: f64) -> Complex64 {
    fn raw(f: f64) -> Complex64 {
        let s = Complex64::new(0.0, f);
        let (f1, f2, f3, f4) = (20.598997, 107.65265, 737.86223, 12194.217);
        f4 * f4 * s.powi(4) / ((s + f1).powi(2) * (s + f2) * (s + f3) * (s + f4).powi(2))
    }
    raw(f) / raw(1000.0).norm()
}

/// A-weighting in dB.
pub fn a_weighting_db(f: f64) -> f64 {
    20.0 * a_weighting(f).norm().log10()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transmissibility_has_its_closed_form_limits() {
        let z = 0.05;
        // r = 1: |T| = √(1 + 4ζ²)/(2ζ).
        let peak = transmissibility(20.0, 20.0, z).norm();
        assert!((peak - (1.0 + 4.0 * z * z).sqrt() / (2.0 * z)).abs() < 1e-12);
        assert!((transmissibility(0.2, 20.0, z).norm() - 1.0).abs() < 1e-3);
        // r = 20: |T| ≈ √(1 + (2ζr)²)/r² → 2ζ/r for 2ζr ≫ 1, (1/r)² without damping.
        assert!((transmissibility(400.0, 20.0, 0.0).norm() - 1.0 / 399.0).abs() < 1e-12);
    }

    #[test]
    fn a_weighting_matches_iec_61672_1_table_3() {
        // IEC 61672-1:2013 Table 3, nominal frequencies (exact base-10 frequencies give these to 0.05 dB).
        for (n, want) in [(10.0f64, -70.4), (16.0, -56.7), (20.0, -50.5), (25.0, -44.7), (31.5, -39.4), (63.0, -26.2), (125.0, -16.1), (250.0, -8.6), (1000.0, 0.0)] {
            let exact = 10f64.powf((10.0 * n.log10()).round() / 10.0);
            assert!((a_weighting_db(exact) - want).abs() < 0.06, "{n} Hz: {}", a_weighting_db(exact));
        }
    }

    #[test]
    fn kinematic_averaging_is_a_sinc_with_zeros_at_whole_wavelengths() {
        assert!(kinematic_average(2.0 * PI / 10.0, 10.0).abs() < 1e-15);
        assert!((kinematic_average(PI / 10.0, 10.0) - 2.0 / PI).abs() < 1e-15);
    }
}
