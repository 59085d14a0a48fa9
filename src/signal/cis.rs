//! e^{iθ} = cos θ + i sin θ for the quadrature's phase factors, without the libm calls: the
//! wavenumber and frequency integrals take tens of millions of them per map, and `Complex::exp` of
//! a pure imaginary number pays for an `exp(0)` and a `sincos` each time.
//!
//! Cody–Waite reduction by π/2 in two parts (fdlibm's `__ieee754_rem_pio2` medium case), then
//! fdlibm's `__kernel_sin` / `__kernel_cos` polynomials on [−π/4, π/4]. Absolute error within
//! 2.3e-16 for |θ| ≤ 2^20 π/2 (tested against libm below); larger or non-finite θ go to libm.

use num_complex::Complex64;

/// 2/π.
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
/// First 33 bits of π/2: n · PIO2_1 is exact for |n| < 2^20.
#[allow(clippy::approx_constant)] // fdlibm's truncated π/2 (its low bits are PIO2_1T), not π/2
const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
/// π/2 − PIO2_1.
const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
/// Above this |θ| the two-part reduction loses digits: libm instead.
const MEDIUM: f64 = 1_647_099.0; // 2^20 · π/2
/// 1.5 · 2^52: adding and subtracting it rounds to the nearest integer (|x| < 2^51).
const ROUND: f64 = 6_755_399_441_055_744.0;

const S: [f64; 6] = [
    -1.666_666_666_666_663_243_48e-1,
    8.333_333_333_322_489_461_24e-3,
    -1.984_126_982_985_794_931_34e-4,
    2.755_731_370_707_006_767_89e-6,
    -2.505_076_025_340_686_341_95e-8,
    1.589_690_995_211_550_102_21e-10,
];
const C: [f64; 6] = [
    4.166_666_666_666_660_190_37e-2,
    -1.388_888_888_887_410_957_49e-3,
    2.480_158_728_947_672_941_78e-5,
    -2.755_731_435_139_066_330_35e-7,
    2.087_572_321_298_174_827_90e-9,
    -1.135_964_755_778_819_482_65e-11,
];

/// e^{iθ}.
#[inline]
pub fn cis(theta: f64) -> Complex64 {
    if !(theta.abs() < MEDIUM) {
        let (s, c) = theta.sin_cos();
        return Complex64::new(c, s);
    }
    let n = (theta * INV_PIO2 + ROUND) - ROUND;
    let r = (theta - n * PIO2_1) - n * PIO2_1T;
    let z = r * r;
    let sin = r + r * z * (S[0] + z * (S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])))));
    let cos = 1.0 - 0.5 * z + z * z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))));
    match (n as i64) & 3 {
        0 => Complex64::new(cos, sin),
        1 => Complex64::new(-sin, cos),
        2 => Complex64::new(-cos, -sin),
        _ => Complex64::new(sin, -cos),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Largest |cis(θ) − libm| over θ = scale · u, u from a fixed pseudo-random sequence in [−1, 1].
    fn worst(scale: f64, n: usize) -> f64 {
        use rand_xoshiro::rand_core::{Rng, SeedableRng};
        let mut rng = rand_xoshiro::Xoshiro256StarStar::seed_from_u64(1);
        let mut worst = 0.0f64;
        for _ in 0..n {
            let u = rng.next_u64() as f64 / 2f64.powi(63) - 1.0;
            let t = scale * u;
            let (s, c) = t.sin_cos();
            let z = cis(t);
            worst = worst.max((z.re - c).abs()).max((z.im - s).abs());
        }
        worst
    }

    #[test]
    fn cis_matches_libm_to_a_few_ulp_over_the_quadratures_range() {
        // The arguments the quadratures meet: γd and βx up to ~1e5 rad, 2πfτ up to ~1e4 rad.
        for scale in [1.0, 10.0, 1e3, 1e5, 1.6e6] {
            let w = worst(scale, 200_000);
            eprintln!("cis against libm, |θ| ≤ {scale}: largest difference {w:e}");
            assert!(w < 2.3e-16, "scale {scale}: {w:e}");
        }
    }

    #[test]
    fn cis_is_exact_at_zero_and_keeps_the_quadrants() {
        assert_eq!(cis(0.0), Complex64::new(1.0, 0.0));
        assert_eq!(cis(-0.0).re, 1.0);
        for k in -8..=8 {
            let t = k as f64 * std::f64::consts::FRAC_PI_2;
            let z = cis(t);
            let (s, c) = t.sin_cos();
            assert!((z.re - c).abs() < 1e-16 && (z.im - s).abs() < 1e-16, "{k}: {z} vs ({c}, {s})");
        }
        // Beyond the medium range and for non-finite θ: libm's values.
        let (s, c) = 1e7f64.sin_cos();
        assert_eq!(cis(1e7), Complex64::new(c, s));
        assert!(cis(f64::NAN).re.is_nan() && cis(f64::INFINITY).im.is_nan());
    }
}
