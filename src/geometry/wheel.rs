//! Wheel tread profiles as functions f(s): new S1002, S1002 with hollow wear, or measured points.
//!
//! `s` [m] is the lateral coordinate from the taping line (negative towards the flange) and `f` [m]
//! the radius increase over the nominal rolling radius, as in [`crate::scenario::WheelProfile`].

use super::s1002;
use crate::interp::{bracket_by, lerp, Bracket};
use crate::scenario::WheelProfile;

/// Lateral range [s_min, s_max] [m] over which the profile is defined.
pub fn extent(profile: &WheelProfile) -> Option<(f64, f64)> {
    match profile {
        WheelProfile::S1002 | WheelProfile::HollowWorn { .. } => Some((s1002::S_MIN, s1002::S_MAX)),
        WheelProfile::Measured { points } => {
            let (first, last) = (points.first()?, points.last()?);
            (first[0] < last[0]).then_some((first[0], last[0]))
        }
    }
}

/// Radius increase f(s) [m]; `None` outside the profile.
pub fn radius_increase(profile: &WheelProfile, s: f64) -> Option<f64> {
    match profile {
        WheelProfile::S1002 => s1002::s1002(s),
        WheelProfile::HollowWorn { depth, width, centre } => {
            s1002::s1002(s).map(|f| f - hollow_wear(s, *depth, *width, *centre))
        }
        WheelProfile::Measured { points } => interpolate(points, s),
    }
}

/// Material removed by hollow wear at `s` [m]: a cos² groove of `depth` over `width` around
/// `centre` (physics-reference §6.2). The unworn tread beyond the groove's field-side end stands
/// out as a false flange.
pub fn hollow_wear(s: f64, depth: f64, width: f64, centre: f64) -> f64 {
    let u = (s - centre) / width;
    if width > 0.0 && u.abs() < 0.5 {
        let c = (std::f64::consts::PI * u).cos();
        depth * c * c
    } else {
        0.0
    }
}

/// Linear interpolation in (s, f) points sorted by s; `None` outside them.
fn interpolate(points: &[[f64; 2]], s: f64) -> Option<f64> {
    let (first, last) = (points.first()?, points.last()?);
    if !(s >= first[0] && s <= last[0]) {
        return None;
    }
    Some(match bracket_by(points, s, |p| p[0]) {
        Bracket::Below => first[1],
        Bracket::Between(i, t) => lerp(points[i][1], points[i + 1][1], t),
        Bracket::Above => last[1],
    })
}

/// The profile sampled at s_j = s0 + j·ds, j = 0..n, once per contact search so that the inner loops
/// read an array. Every sample is finite.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelSamples {
    /// First sample position [m].
    pub s0: f64,
    /// Sample spacing [m].
    pub ds: f64,
    /// Radius increase at each sample [m].
    pub f: Vec<f64>,
    /// The profile itself, for values between the samples.
    pub profile: WheelProfile,
}

impl WheelSamples {
    /// Samples `profile` at spacing `ds` [m] over its extent; `None` if the extent is empty or a
    /// sample is not finite.
    pub fn new(profile: &WheelProfile, ds: f64) -> Option<Self> {
        let (lo, hi) = extent(profile)?;
        if ds.is_nan() || ds <= 0.0 || hi.is_nan() || lo.is_nan() || hi <= lo {
            return None;
        }
        let n = ((hi - lo) / ds + 1e-9).floor() as usize + 1;
        if !(3..=1_000_000).contains(&n) {
            return None;
        }
        let f = (0..n)
            .map(|j| radius_increase(profile, (lo + j as f64 * ds).min(hi)).filter(|v| v.is_finite()))
            .collect::<Option<Vec<f64>>>()?;
        Some(Self { s0: lo, ds, f, profile: profile.clone() })
    }

    /// Radius increase at any `s` inside the profile [m].
    pub fn f_at(&self, s: f64) -> Option<f64> {
        radius_increase(&self.profile, s).filter(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hollow_wear_is_a_cos2_groove() {
        let (d, w, c) = (0.002, 0.06, 0.005);
        assert!((hollow_wear(c, d, w, c) - d).abs() < 1e-15);
        assert!((hollow_wear(c + w / 4.0, d, w, c) - d / 2.0).abs() < 1e-12);
        assert!(hollow_wear(c + w / 2.0, d, w, c) < 1e-18);
        assert_eq!(hollow_wear(c - 0.04, d, w, c), 0.0);
        let worn = WheelProfile::HollowWorn { depth: d, width: w, centre: c };
        let new = radius_increase(&WheelProfile::S1002, c).unwrap();
        assert!((radius_increase(&worn, c).unwrap() - (new - d)).abs() < 1e-15);
        // the field side beyond the groove is untouched: the false flange
        assert_eq!(radius_increase(&worn, 0.045), radius_increase(&WheelProfile::S1002, 0.045));
    }

    #[test]
    fn measured_points_interpolate_linearly() {
        let p = WheelProfile::Measured { points: vec![[-0.01, 0.001], [0.0, 0.0], [0.02, -0.001]] };
        assert_eq!(extent(&p), Some((-0.01, 0.02)));
        assert!((radius_increase(&p, 0.01).unwrap() + 0.0005).abs() < 1e-15);
        assert!((radius_increase(&p, -0.005).unwrap() - 0.0005).abs() < 1e-15);
        assert_eq!(radius_increase(&p, 0.0201), None);
        assert_eq!(radius_increase(&p, f64::NAN), None);
    }

    #[test]
    fn samples_cover_the_profile() {
        let w = WheelSamples::new(&WheelProfile::S1002, 0.0005).unwrap();
        assert_eq!(w.f.len(), 261);
        assert!((w.s0 + 0.07).abs() < 1e-15);
        let j0 = 140; // s = 0
        assert!(w.f[j0].abs() < 1e-12);
        assert!(WheelSamples::new(&WheelProfile::Measured { points: vec![] }, 0.0005).is_none());
        assert!(WheelSamples::new(&WheelProfile::S1002, 0.0).is_none());
    }
}
