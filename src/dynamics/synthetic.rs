//! A synthetic crossing dip in the geometry stage's output form (physics-reference §6.1, "direct
//! editing of the trajectory"), for tests and benchmarks and whenever a trajectory is given by its
//! slopes rather than by profiles.

use crate::geometry::{ContactPath, GeometryOutput};

/// Wing-rail and nose gap functions on x ∈ [−1, 1.5] m (1 mm step): the wing-rail gap grows at
/// `wing_slope` [rad] after x = 0 (the start rounded over ±0.1 m, as the contact moves out over the
/// curved tread), the nose gap falls from `nose_drop` [m] at `nose_slope` [rad] until the nose
/// reaches the running surface. The kinematic trajectory is their minimum: a V of total angle
/// wing + nose slope. Transverse radii: 0.2 m rail, conical wheel.
pub fn v_dip(wing_slope: f64, nose_drop: f64, nose_slope: f64) -> GeometryOutput {
    let n = 2501;
    let b = 0.1;
    let x: Vec<f64> = (0..n).map(|i| -1.0 + i as f64 * 0.001).collect();
    let wing: Vec<f64> = x
        .iter()
        .map(|&x| match x {
            x if x <= -b => 0.0,
            x if x < b => wing_slope * (x + b).powi(2) / (4.0 * b),
            x => wing_slope * x,
        })
        .collect();
    let nose: Vec<f64> = x.iter().map(|x| (nose_drop - nose_slope * x).max(0.0)).collect();
    let path = |name: &str, gap: Vec<f64>| ContactPath {
        name: name.into(),
        contact_y_m: vec![0.0; n],
        rail_transverse_radius_m: vec![0.2; n],
        wheel_transverse_radius_m: vec![f64::INFINITY; n],
        gap_m: gap,
        ..ContactPath::default()
    };
    let trajectory = wing.iter().zip(&nose).map(|(a, b)| a.min(*b)).collect();
    GeometryOutput { x_m: x, trajectory_m: trajectory, contacts: vec![path("wing", wing), path("nose", nose)], ..GeometryOutput::default() }
}

/// A UK-like dip: the wheel falls at tan γ / N = 7.2 mrad along the wing rail (S1002 on 1:9.25), the
/// nose rises at 6 mrad from 3 mm below the running surface; 1.64 mm deep at x = 0.227 m, total
/// angle 13.2 mrad.
pub fn uk_like_dip() -> GeometryOutput {
    v_dip(0.0072, 0.003, 0.006)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dip_depth_and_transfer_point() {
        let g = uk_like_dip();
        let (i, d) = g.trajectory_m.iter().enumerate().fold((0, 0.0), |a, (i, v)| if *v > a.1 { (i, *v) } else { a });
        assert!((g.x_m[i] - 0.003 / 0.0132).abs() < 0.002 && (d - 0.0072 * 0.003 / 0.0132).abs() < 2e-5, "{} {d}", g.x_m[i]);
        assert_eq!(g.trajectory_m[0], 0.0);
        assert_eq!(*g.trajectory_m.last().unwrap(), 0.0);
    }
}
