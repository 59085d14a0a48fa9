//! Hertz contact (physics-reference §5): Johnson's elliptical contact with complete elliptic
//! integrals, the law F = C_H δ^1.5 and its linearisation k_H = 1.5 C_H^(2/3) P0^(1/3).

use std::f64::consts::PI;
use std::sync::OnceLock;

/// Complete elliptic integrals K(e) and E(e) of the first and second kind, modulus e ∈ [0, 1), by the
/// arithmetic–geometric mean (Abramowitz & Stegun 17.6).
pub fn elliptic_ke(e: f64) -> (f64, f64) {
    let (mut a, mut b, mut c) = (1.0, (1.0 - e * e).max(0.0).sqrt(), e);
    let mut sum = 0.5 * c * c; // Σ 2^(n-1) c_n², n = 0 term
    let mut pow = 0.5;
    for _ in 0..40 {
        if c.abs() < 1e-17 {
            break;
        }
        let an = 0.5 * (a + b);
        let bn = (a * b).sqrt();
        c = 0.5 * (a - b);
        a = an;
        b = bn;
        pow *= 2.0;
        sum += pow * c * c;
    }
    let k = PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

/// Curvature ratio B/A ≥ 1 of an elliptical Hertz contact with eccentricity e (Johnson 1985, §4.2):
/// B/A = [E/(1−e²) − K] / (K − E).
fn curvature_ratio(e: f64) -> f64 {
    let (k, el) = elliptic_ke(e);
    (el / (1.0 - e * e) - k) / (k - el)
}

/// The eccentricity e of the contact ellipse for the curvature ratio `ratio` ≥ 1 (bisection on e).
fn eccentricity(ratio: f64) -> f64 {
    if ratio <= 1.0 + 1e-12 {
        return 0.0;
    }
    // Parametrise by b/a = sqrt(1 − e²) ∈ (0, 1): the ratio grows as b/a falls.
    let ba = crate::roots::bisect(1e-9, 1.0, 0.0, |ba| curvature_ratio((1.0 - ba * ba).sqrt()) > ratio);
    (1.0 - ba * ba).sqrt()
}

/// Dimensionless G(ρ) = C_H √A_min / E* for the curvature ratio ρ = A_max/A_min ≥ 1, from
/// C_H = (2π E*/3) √(K − E) / (e K^1.5 √A_min). The circular limit is 2√2/3 (sphere on plane:
/// F = (4/3) E* √R δ^1.5).
pub fn shape_factor_exact(ratio: f64) -> f64 {
    let e = eccentricity(ratio);
    if e < 1e-6 {
        return 2.0 * 2f64.sqrt() / 3.0;
    }
    let (k, el) = elliptic_ke(e);
    2.0 * PI / 3.0 * (k - el).sqrt() / (e * k.powf(1.5))
}

/// G(ρ) from a table (linear interpolation in ln ρ; accurate to ~1e-5, see tests), for many
/// evaluations such as local radii along a crossing. The table is built in about 0.1 ms by stepping the
/// ellipse's axis ratio b/a, so no root finding is needed.
pub fn shape_factor(ratio: f64) -> f64 {
    const N: usize = 4096;
    static TABLE: OnceLock<(Vec<f64>, Vec<f64>)> = OnceLock::new();
    let (ln_ratio, g) = TABLE.get_or_init(|| {
        let mut ln_ratio = vec![0.0];
        let mut g = vec![2.0 * 2f64.sqrt() / 3.0];
        // b/a from 1 down to 1e-4 geometrically (ρ up to ≈ 1e5).
        for i in 1..N {
            let ba = (-(i as f64) * 9.210_340_371_976_184 / (N - 1) as f64).exp();
            let e = (1.0 - ba * ba).sqrt();
            let (k, el) = elliptic_ke(e);
            let r = curvature_ratio(e);
            if r.is_finite() && r > 1.0 + 1e-9 && r.ln() > ln_ratio.last().copied().unwrap_or(0.0) {
                ln_ratio.push(r.ln());
                g.push(2.0 * PI / 3.0 * (k - el).sqrt() / (e * k.powf(1.5)));
            }
        }
        (ln_ratio, g)
    });
    let x = ratio.max(1.0).ln();
    crate::interp::bracket(ln_ratio, x).held(g).unwrap_or(f64::NAN)
}

/// Contact modulus E* = E / (2(1 − ν²)) for two bodies of the same steel [Pa].
pub fn contact_modulus(youngs_modulus: f64, poisson_ratio: f64) -> f64 {
    youngs_modulus / (2.0 * (1.0 - poisson_ratio * poisson_ratio))
}

/// Smallest combined transverse curvature accepted [1/m] (an effective radius of 10 m): a flatter or
/// conformal (concave) contact is outside Hertz theory and is clamped here.
pub const MIN_TRANSVERSE_CURVATURE: f64 = 0.05;

/// Hertz constant C_H [N/m^1.5] of a wheel of rolling radius `rolling_radius` on a rail, with the
/// rail's and the wheel's transverse radii [m] (convex positive; `None` for a conical tread).
/// Returns the constant and whether the transverse curvature had to be clamped.
pub fn hertz_constant(
    rolling_radius: f64,
    rail_transverse_radius: f64,
    wheel_transverse_radius: Option<f64>,
    e_star: f64,
) -> (f64, bool) {
    hertz_constant_with(rolling_radius, rail_transverse_radius, wheel_transverse_radius, e_star, shape_factor_exact)
}

/// As [`hertz_constant`], from the table of [`shape_factor`] (for many evaluations).
pub fn hertz_constant_tabulated(
    rolling_radius: f64,
    rail_transverse_radius: f64,
    wheel_transverse_radius: Option<f64>,
    e_star: f64,
) -> (f64, bool) {
    hertz_constant_with(rolling_radius, rail_transverse_radius, wheel_transverse_radius, e_star, shape_factor)
}

fn hertz_constant_with(
    rolling_radius: f64,
    rail_transverse_radius: f64,
    wheel_transverse_radius: Option<f64>,
    e_star: f64,
    shape: fn(f64) -> f64,
) -> (f64, bool) {
    // Gap h = A x² + B y² (x along the rail, y across).
    let a_long = 1.0 / (2.0 * rolling_radius);
    let mut curv = 1.0 / rail_transverse_radius + wheel_transverse_radius.map_or(0.0, |r| 1.0 / r);
    let clamped = !(curv.is_finite() && curv >= 2.0 * MIN_TRANSVERSE_CURVATURE);
    if clamped {
        curv = 2.0 * MIN_TRANSVERSE_CURVATURE;
    }
    let b_trans = 0.5 * curv;
    let (a_min, a_max) = if a_long < b_trans { (a_long, b_trans) } else { (b_trans, a_long) };
    (e_star * shape(a_max / a_min) / a_min.sqrt(), clamped)
}

/// Linearised contact stiffness k_H = dF/dδ at the load P0: 1.5 C_H^(2/3) P0^(1/3) [N/m].
pub fn linear_stiffness(hertz_constant: f64, load: f64) -> f64 {
    1.5 * hertz_constant.powf(2.0 / 3.0) * load.max(0.0).cbrt()
}

/// Static compression (P/C_H)^(2/3) [m].
pub fn compression(hertz_constant: f64, load: f64) -> f64 {
    (load.max(0.0) / hertz_constant).powf(2.0 / 3.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circular_limit_is_the_sphere_formula() {
        // Sphere of radius R on a plane: F = (4/3) E* √R δ^1.5, i.e. A = B = 1/(2R).
        let (r, es) = (0.46, contact_modulus(210e9, 0.3));
        let (c, _) = hertz_constant(r, r, None, es);
        let want = 4.0 / 3.0 * es * r.sqrt();
        assert!((c / want - 1.0).abs() < 1e-9, "{c} vs {want}");
        // And slightly elliptical contacts approach it continuously.
        assert!((shape_factor_exact(1.0001) / shape_factor_exact(1.0) - 1.0).abs() < 1e-4);
    }

    #[test]
    fn table_matches_the_exact_solution() {
        for ratio in [1.0, 1.0001, 1.3, 2.3, 7.7, 31.0, 400.0, 9000.0] {
            let (a, b) = (shape_factor(ratio), shape_factor_exact(ratio));
            assert!((a / b - 1.0).abs() < 2e-5, "{ratio}: {a} vs {b}");
        }
    }

    #[test]
    fn linear_stiffness_is_the_derivative() {
        let (c, p) = (8.6e10, 54_550.0);
        let d0 = compression(c, p);
        let h = 1e-9;
        let num = c * ((d0 + h).powf(1.5) - (d0 - h).powf(1.5)) / (2.0 * h);
        assert!((num / linear_stiffness(c, p) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn conformal_contact_is_clamped_not_nan() {
        let es = contact_modulus(210e9, 0.3);
        let (c, clamped) = hertz_constant(0.46, 0.2, Some(-0.2), es);
        assert!(clamped && c.is_finite() && c > 0.0);
    }
}
