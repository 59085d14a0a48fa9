//! Descriptors of the kinematic dip (physics-reference §6.1): where the wheel transfers from the wing
//! rail to the nose, how deep it falls, and the down and up angles.

use crate::interp::{bracket, lerp};
use serde::{Deserialize, Serialize};

/// The V-shaped dip of the trajectory around the wing-to-nose transfer. Angles are positive for a
/// falling-then-rising wheel, x increasing (the facing direction; a trailing move runs it backwards).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DipDescriptors {
    /// Where the wing and nose gap functions cross (the wheel transfers) [m].
    pub transfer_x_m: f64,
    /// Wheel drop below its plain-rail height at the transfer [m].
    pub transfer_drop_m: f64,
    /// Where the fall towards the transfer begins: the wheel's highest point before it [m].
    pub dip_start_x_m: f64,
    /// Where the rise after the transfer ends: the wheel's highest point after it [m].
    pub dip_end_x_m: f64,
    /// Fall from the dip start to the transfer [m].
    pub dip_depth_m: f64,
    /// Rise from the transfer to the dip end [m].
    pub rise_m: f64,
    /// Mean down angle, dip depth over its length [rad].
    pub down_angle_rad: f64,
    /// Mean up angle, rise over its length [rad].
    pub up_angle_rad: f64,
    /// Slope of the trajectory over the last [`LOCAL_SLOPE_LENGTH`] before the transfer [rad].
    pub down_slope_at_transfer_rad: f64,
    /// Slope (as a rise) over the first [`LOCAL_SLOPE_LENGTH`] after the transfer [rad].
    pub up_slope_at_transfer_rad: f64,
    /// Total dip angle: the sum of the two slopes at the transfer [rad].
    pub total_dip_angle_rad: f64,
}

/// Length over which the slopes at the transfer are measured [m].
pub const LOCAL_SLOPE_LENGTH: f64 = 0.010;
/// A trajectory flatter than this no longer counts as falling into the dip [rad].
const FLAT_SLOPE: f64 = 1e-4;

/// Descriptors of the dip, from equally spaced `x`, the wing and nose gaps and the trajectory (their
/// minimum); `None` when the wing never hands over to the nose inside the grid.
pub fn describe(x: &[f64], wing: &[f64], nose: &[f64], trajectory: &[f64]) -> Option<DipDescriptors> {
    let n = x.len();
    if n < 3 || wing.len() != n || nose.len() != n || trajectory.len() != n {
        return None;
    }
    let h = x[1] - x[0];
    if h.is_nan() || h <= 0.0 {
        return None;
    }
    // Every wing → nose hand-over; the dip is the one where the wheel sits lowest.
    let mut best: Option<(usize, f64, f64)> = None; // (index after, fraction, drop)
    for i in 1..n {
        let (d0, d1) = (wing[i - 1] - nose[i - 1], wing[i] - nose[i]);
        if d0 <= 0.0 && d1 > 0.0 {
            let t = if d1 - d0 > 0.0 { -d0 / (d1 - d0) } else { 0.0 };
            let drop = lerp(wing[i - 1], wing[i], t);
            if best.is_none_or(|(_, _, b)| drop > b) {
                best = Some((i, t, drop));
            }
        }
    }
    let (i_t, t, drop) = best?;
    let x_t = x[i_t - 1] + t * h;

    // Walk away from the transfer while the wheel keeps rising (going outwards).
    let flat = FLAT_SLOPE * h;
    let mut a = i_t - 1;
    while a > 0 && trajectory[a - 1] < trajectory[a] - flat {
        a -= 1;
    }
    let mut b = i_t;
    while b + 1 < n && trajectory[b + 1] < trajectory[b] - flat {
        b += 1;
    }
    let depth = drop - trajectory[a];
    let rise = drop - trajectory[b];
    let (l1, l2) = (x_t - x[a], x[b] - x_t);
    let at = |xq: f64| interp(x, trajectory, xq);
    let down_local = (drop - at(x_t - LOCAL_SLOPE_LENGTH)) / LOCAL_SLOPE_LENGTH;
    let up_local = (drop - at(x_t + LOCAL_SLOPE_LENGTH)) / LOCAL_SLOPE_LENGTH;
    Some(DipDescriptors {
        transfer_x_m: x_t,
        transfer_drop_m: drop,
        dip_start_x_m: x[a],
        dip_end_x_m: x[b],
        dip_depth_m: depth,
        rise_m: rise,
        down_angle_rad: if l1 > 0.0 { depth / l1 } else { 0.0 },
        up_angle_rad: if l2 > 0.0 { rise / l2 } else { 0.0 },
        down_slope_at_transfer_rad: down_local,
        up_slope_at_transfer_rad: up_local,
        total_dip_angle_rad: down_local + up_local,
    })
}

/// Linear interpolation of `v` on ascending `x` at `xq`, clamped to the ends (0 without samples).
pub fn interp(x: &[f64], v: &[f64], xq: f64) -> f64 {
    let n = x.len().min(v.len());
    bracket(&x[..n], xq).held(&v[..n]).unwrap_or(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic V: the wing falls at 7 mrad from 0.1 m, the nose rises at 10 mrad to −0.5 mm.
    #[test]
    fn a_synthetic_v_is_measured_exactly() {
        let x: Vec<f64> = (0..=1000).map(|i| i as f64 * 1e-3).collect();
        let wing: Vec<f64> = x.iter().map(|&x| -0.0005 + 0.007 * (x - 0.1).max(0.0)).collect();
        let nose: Vec<f64> = x.iter().map(|&x| (0.003 - 0.010 * (x - 0.1)).max(-0.0005)).collect();
        let traj: Vec<f64> = wing.iter().zip(&nose).map(|(a, b)| a.min(*b)).collect();
        let d = describe(&x, &wing, &nose, &traj).unwrap();
        // crossing: −0.5e-3 + 7e-3 u = 3e-3 − 10e-3 u → u = 3.5e-3/17e-3
        let u = 3.5e-3 / 17e-3;
        assert!((d.transfer_x_m - (0.1 + u)).abs() < 1e-9);
        assert!((d.dip_depth_m - 0.007 * u).abs() < 1e-9);
        assert!((d.dip_start_x_m - 0.1).abs() < 1.5e-3);
        assert!((d.down_slope_at_transfer_rad - 0.007).abs() < 1e-6);
        assert!((d.up_slope_at_transfer_rad - 0.010).abs() < 1e-6);
        assert!((d.down_angle_rad - 0.007).abs() < 1e-4);
        assert!((d.up_angle_rad - 0.010).abs() < 1e-4);
    }

    #[test]
    fn no_transfer_gives_none() {
        let x = [0.0, 0.1, 0.2];
        assert!(describe(&x, &[0.0; 3], &[1.0; 3], &[0.0; 3]).is_none());
        assert!(describe(&x, &[0.0; 2], &[1.0; 3], &[0.0; 3]).is_none());
    }

    #[test]
    fn interp_clamps_and_interpolates() {
        let x = [0.0, 1.0, 2.0];
        let v = [0.0, 10.0, 0.0];
        assert_eq!(interp(&x, &v, -1.0), 0.0);
        assert_eq!(interp(&x, &v, 0.5), 5.0);
        assert_eq!(interp(&x, &v, 1.5), 5.0);
        assert_eq!(interp(&x, &v, 9.0), 0.0);
        assert_eq!(interp(&x, &v, f64::NAN), 0.0);
    }
}
