//! The vertical geometry the wheel sees over a discrete source other than the crossing
//! (physics-reference §14.3): a wheel flat or a rail joint, on otherwise plain rail.
//!
//! Both become the wheel centre's kinematic drop below its plain-rail height (down positive), the
//! same quantity as the crossing's trajectory, by rolling a rigid circle over a rigid surface:
//! * a flat: the wheel contour ρ(θ) = R − e(Rθ) (e the flat's radial depth at arc s) on a flat
//!   rail; at rotation ψ the centre stands at max_θ ρ(θ) cos(θ − ψ), and it has rolled x = Rψ
//!   (the pivot about a flat's edge moves the centre R sin α instead of Rα: l³/(48R²) = 12 µm for
//!   50 mm on R 0.46 m);
//! * a joint: the rail surface η(x) (dip, step, gap) under a wheel of radius R; the centre stands at
//!   max_ξ η(ξ) + √(R² − (ξ − x)²) − R, the gap's rail ends as exact corners.

use super::{ContactPath, GeometryOutput};
use crate::error::ChainError;
use crate::scenario::{DiscreteSource, FlatShape, RailJoint, Scenario, WheelFlat};

/// Transverse radius of the plain rail head under a discrete source [m]: the 60E1 crown (R300).
/// It serves `contact.law = local_radii` only; the wheel's is the conical tread's (none).
pub const PLAIN_RAIL_CROWN_RADIUS: f64 = 0.3;

/// Radial depth e(s) of the flat at arc length `s` from its centre on a wheel of radius `r` [m]:
/// a new flat's chord, R − R cos φ0 / cos(s/R) with sin φ0 = l/2R; a rounded flat's
/// (d/2)(1 − cos 2πx/l), x = s + l/2 from its start; 0 off the flat.
pub fn flat_radial_depth(flat: &WheelFlat, r: f64, s: f64) -> f64 {
    let l = flat.length_m;
    match flat.shape {
        FlatShape::New => {
            let phi0 = (0.5 * l / r).clamp(-1.0, 1.0).asin();
            let theta = s / r;
            if theta.abs() < phi0 { r - r * phi0.cos() / theta.cos() } else { 0.0 }
        }
        FlatShape::Rounded => {
            let x = s + 0.5 * l;
            if (0.0..=l).contains(&x) { 0.5 * flat.depth(r) * (1.0 - (2.0 * std::f64::consts::PI * x / l).cos()) } else { 0.0 }
        }
    }
}

/// Samples across a flat for the rolling envelope (its edges are taken exactly besides).
const FLAT_SAMPLES: usize = 2000;

/// The wheel centre's drop [m] at rolled distances `x` [m] from the flat's centre (one flat; the
/// wheel is round elsewhere).
pub fn flat_centre_drop(flat: &WheelFlat, r: f64, x: &[f64]) -> Vec<f64> {
    let half = match flat.shape {
        FlatShape::New => r * (0.5 * flat.length_m / r).clamp(-1.0, 1.0).asin(),
        FlatShape::Rounded => 0.5 * flat.length_m,
    };
    let contour: Vec<(f64, f64)> =
        (0..=FLAT_SAMPLES).map(|i| -half + 2.0 * half * i as f64 / FLAT_SAMPLES as f64).map(|s| (s / r, r - flat_radial_depth(flat, r, s))).collect();
    let (lo, hi) = (-half / r, half / r);
    x.iter()
        .map(|&xi| {
            let psi = xi / r;
            // Off the flat the rim's lowest point is under the centre (ρ ≤ R elsewhere); on it the
            // rim's edges (ρ = R) and the flat's own points compete.
            let mut top = if psi <= lo || psi >= hi { r } else { r * (psi - lo).cos().max((hi - psi).cos()) };
            if psi > lo && psi < hi {
                for &(th, rho) in &contour {
                    top = top.max(rho * (th - psi).cos());
                }
            }
            r - top
        })
        .collect()
}

/// Height η of the rail surface at `x` from the joint [m], up positive; `None` inside the gap.
/// The dip's two slopes of α/2 each (α the total angle) fall to the joint over `dip_length_m`.
pub fn joint_rail_height(j: &RailJoint, x: f64) -> Option<f64> {
    let g = 0.5e-3 * j.gap_mm;
    if x.abs() < g {
        return None;
    }
    let slope = 0.5e-3 * j.dip_angle_mrad;
    let dip = -slope * (0.5 * j.dip_length_m - x.abs()).max(0.0);
    Some(dip + if x >= 0.0 { 1e-3 * j.step_mm } else { 0.0 })
}

/// The wheel centre's drop [m] at positions `x` [m] from the joint, on a grid of step `h` [m]
/// (the rail surface is sampled at `h` and at the rail ends exactly).
pub fn joint_centre_drop(j: &RailJoint, r: f64, x: &[f64], h: f64) -> Vec<f64> {
    let g = 0.5e-3 * j.gap_mm;
    // The rail ends: the corner of each side (with no gap the higher end's corner stands at 0).
    let left = joint_rail_height(j, -g - 1e-12).unwrap_or(0.0);
    let right = joint_rail_height(j, g).unwrap_or(0.0);
    let relief = 0.5e-3 * j.dip_angle_mrad * j.dip_length_m + 1e-3 * j.step_mm.abs() + 1e-4;
    // Points beyond √(2 R relief) cannot carry the wheel.
    let reach = (2.0 * r * relief).sqrt() + 2.0 * h;
    x.iter()
        .map(|&xi| {
            let mut top = f64::NEG_INFINITY;
            let mut touch = |xs: f64, eta: f64| {
                let u = xs - xi;
                if u.abs() < r {
                    top = top.max(eta + (r * r - u * u).sqrt() - r);
                }
            };
            touch(-g, left);
            touch(g, right);
            let n = (reach / h).ceil() as i64;
            for k in -n..=n {
                let xs = xi + k as f64 * h;
                if let Some(eta) = joint_rail_height(j, xs) {
                    touch(xs, eta);
                }
            }
            -top
        })
        .collect()
}

/// The geometry stage's output for a wheel flat or a rail joint: one contact `rail` whose gap is the
/// wheel centre's drop over the source's stage-1 range (source at x = 0), plain-rail radii.
pub fn discrete_geometry(s: &Scenario) -> Result<GeometryOutput, ChainError> {
    let fail = |m: &str| ChainError::stage("geometry", m);
    let r = s.vehicle.wheel_radius;
    let e = &s.excitation;
    let Some([xa, xb]) = e.stage1_range(r) else { return Err(fail("excitation.discrete: the crossing has no discrete-source geometry")) };
    // Resolve the source: 50 points along a flat, 5 across a gap, 0.1 mm at the finest.
    let feature = match e.discrete {
        DiscreteSource::WheelFlat => e.wheel_flat.length_m / 50.0,
        _ if e.rail_joint.gap_mm > 0.0 => 1e-3 * e.rail_joint.gap_mm / 5.0,
        _ => f64::INFINITY,
    };
    let h = s.numerics.geometry.x_step.min(feature).max(1e-4);
    // Symmetric about the source so that x = 0 (a new flat's cusp) is a grid point.
    let half = 0.5 * (xb - xa);
    let m = (half / h).ceil();
    if !(h > 0.0 && (1.0..=100_000.0).contains(&m)) {
        return Err(fail("excitation: the source's grid must have between 3 and 200 000 points"));
    }
    let m = m as i64;
    let x_m: Vec<f64> = (-m..=m).map(|i| i as f64 * h).collect();
    let n = x_m.len();
    let drop = match e.discrete {
        DiscreteSource::WheelFlat => flat_centre_drop(&e.wheel_flat, r, &x_m),
        _ => joint_centre_drop(&e.rail_joint, r, &x_m, h),
    };
    let rail = ContactPath {
        name: "rail".into(),
        gap_m: drop.clone(),
        contact_y_m: vec![0.0; n],
        rail_transverse_radius_m: vec![PLAIN_RAIL_CROWN_RADIUS; n],
        wheel_transverse_radius_m: vec![f64::NAN; n],
        contact_dx_m: vec![0.0; n],
    };
    Ok(GeometryOutput { x_m, trajectory_m: drop, contacts: vec![rail], active_contact: vec![0; n], dip: None, nose_tip_x_m: None })
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: f64 = 0.46;

    fn grid(a: f64, b: f64, n: usize) -> Vec<f64> {
        (0..=n).map(|i| a + (b - a) * i as f64 / n as f64).collect()
    }

    /// A new flat: the centre pivots about the flat's edges, drop R(1 − cos(φ0 − |ψ|)), deepest
    /// (the chord's sagitta) over the flat's centre, zero off the flat.
    #[test]
    fn a_new_flat_drops_the_centre_on_two_pivot_arcs() {
        let flat = WheelFlat::default();
        let phi0 = (0.025f64 / R).asin();
        let x = grid(-0.04, 0.04, 800);
        let z = flat_centre_drop(&flat, R, &x);
        for (&xi, &zi) in x.iter().zip(&z) {
            let psi = (xi / R).abs();
            let want = if psi < phi0 { R * (1.0 - (phi0 - psi).cos()) } else { 0.0 };
            assert!((zi - want).abs() < 1e-12, "x {xi}: {zi} vs {want}");
        }
        assert!((z[400] - (R - (R * R - 0.025f64 * 0.025).sqrt())).abs() < 1e-12);
    }

    /// A rounded flat's contour is (d/2)(1 − cos 2πx/l) exactly. Its middle is concave (the
    /// cosine's curvature π²/(8R) exceeds the wheel's 1/R) and the rim bridges it; the centre's drop
    /// is checked against the small-slope envelope min_s e(s) + (s − x)²/(2R), evaluated by brute
    /// force on a 5 µm grid (its neglected term e u²/2R² reaches 0.2 µm, 6e-4 of d).
    #[test]
    fn a_rounded_flat_is_the_cosine_and_the_rim_bridges_its_middle() {
        let flat = WheelFlat { shape: FlatShape::Rounded, ..WheelFlat::default() };
        let (l, d) = (0.05, 0.05f64.powi(2) / (16.0 * R));
        for k in 0..=10 {
            let x = l * k as f64 / 10.0;
            let want = 0.5 * d * (1.0 - (2.0 * std::f64::consts::PI * x / l).cos());
            assert!((flat_radial_depth(&flat, R, x - 0.5 * l) - want).abs() < 1e-15);
        }
        let x = grid(-0.03, 0.03, 600);
        let z = flat_centre_drop(&flat, R, &x);
        let s_grid = grid(-0.03, 0.03, 12_000);
        for (&xi, &zi) in x.iter().zip(&z) {
            let env = s_grid.iter().map(|&s| flat_radial_depth(&flat, R, s) + (s - xi).powi(2) / (2.0 * R)).fold(f64::INFINITY, f64::min);
            assert!((zi - env).abs() < 1e-3 * d, "x {xi}: {zi} vs envelope {env}");
            assert!(zi <= flat_radial_depth(&flat, R, xi) + 1e-12);
        }
        let bottom = z.iter().copied().fold(0.0, f64::max);
        assert!(bottom < 0.985 * d && bottom > 0.96 * d, "bridged bottom {bottom} of {d}");
    }

    /// Closed forms of the joint: the gap's sag R − √(R² − g²/4), a step up met on the corner
    /// √(R² − (R − h)²) before it, and a V dip bridged by R(1/cos(α/2) − 1).
    #[test]
    fn joints_match_their_closed_forms() {
        let h = 1e-4;
        let x = grid(-0.5, 0.5, 10_000);
        let gap = RailJoint { dip_angle_mrad: 0.0, gap_mm: 10.0, ..RailJoint::default() };
        let z = joint_centre_drop(&gap, R, &x, h);
        let sag = R - (R * R - 0.005f64 * 0.005).sqrt();
        assert!((z[5000] - sag).abs() < 1e-12, "{} vs {sag}", z[5000]);
        assert!(z.iter().all(|&v| v >= -1e-15 && v <= sag + 1e-15));

        let step = RailJoint { dip_angle_mrad: 0.0, gap_mm: 0.0, step_mm: 1.0, ..RailJoint::default() };
        let z = joint_centre_drop(&step, R, &x, h);
        let u = (R * R - (R - 1e-3f64).powi(2)).sqrt();
        for (&xi, &zi) in x.iter().zip(&z) {
            let want = if xi >= 0.0 { -1e-3 } else if -xi < u { -(1e-3 - (R - (R * R - xi * xi).sqrt())) } else { 0.0 };
            assert!((zi - want).abs() < 1e-12, "x {xi}: {zi} vs {want}");
        }

        let dip = RailJoint { dip_angle_mrad: 20.0, dip_length_m: 0.6, gap_mm: 0.0, ..RailJoint::default() };
        let z = joint_centre_drop(&dip, R, &x, h);
        let want = 0.01 * 0.3 - R * (1.0 / (0.01f64).atan().cos() - 1.0);
        assert!((z[5000] - want).abs() < 2e-7, "{} vs {want}", z[5000]);
    }

    #[test]
    fn the_geometry_of_a_source_covers_a_revolution_or_the_joint() {
        let mut s = Scenario::default();
        s.excitation.discrete = DiscreteSource::WheelFlat;
        let g = discrete_geometry(&s).unwrap();
        let span = g.x_m.last().unwrap() - g.x_m[0];
        assert!(span >= s.excitation.wheel_flat.revolution_length(R) - 1e-3);
        assert!((g.trajectory_m.iter().copied().fold(0.0, f64::max) - s.excitation.wheel_flat.depth(R)).abs() < 1e-12);
        s.excitation.discrete = DiscreteSource::RailJoint;
        let g = discrete_geometry(&s).unwrap();
        assert!(g.x_m[0] <= -0.8 && g.contacts.len() == 1);
        s.excitation.discrete = DiscreteSource::Crossing;
        assert!(discrete_geometry(&s).is_err());
    }
}
