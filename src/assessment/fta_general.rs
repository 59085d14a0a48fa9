//! The FTA's General Vibration Assessment (FTA 2018, §6.4): the field's reference for level
//! against distance. A base curve gives the overall vertical velocity level L_V (maximum 1 s
//! running RMS, VdB re 1 µin/s) at the ground's surface D ft from the track centre line, for
//! vehicles in good condition on welded track at 50 mph (Table 6-10):
//! L_V = a0 + a1 x + a2 x² + a3 x³ with x = log10(D / 1 ft), fitted for 10 ≤ D ≤ 300 ft only.
//! The level changes with the speed as 20 log10(v / 50 mph) (eq. 6-4), and special trackwork
//! (turnouts, crossovers, crossings) adds 10 dB within 100 ft of it and 5 dB from 100 to 200 ft
//! (Table 6-11).
//!
//! The coefficients are transcribed from the manual by an independent implementation
//! (naelolaiz/acoustic-spaces, `vibration.py`); the manual itself was not reachable here, so the
//! values are unconfirmed against it, and the tests check this code against that implementation's
//! tabulated results.

use serde::{Deserialize, Serialize};

/// One foot [m].
pub const FOOT_M: f64 = 0.3048;
/// The distances the manual fits its curves over [m]: 10 to 300 ft.
pub const RANGE_M: (f64, f64) = (10.0 * FOOT_M, 300.0 * FOOT_M);
/// The curves' speed, 50 mph [km/h].
pub const REFERENCE_SPEED_KM_PER_H: f64 = 50.0 * 1.609_344;

/// A base curve of Table 6-10 (the rubber-tyred one is left out: not a railway's).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BaseCurve {
    /// Trains hauled by diesel or electric locomotives: intercity, commuter and freight.
    LocomotivePowered,
    /// Heavy and light rail vehicles, electric multiple units, streetcars.
    RapidTransit,
}

impl BaseCurve {
    pub const ALL: [BaseCurve; 2] = [BaseCurve::LocomotivePowered, BaseCurve::RapidTransit];

    /// A short name (legends).
    pub fn label(self) -> &'static str {
        match self {
            BaseCurve::LocomotivePowered => "locomotive",
            BaseCurve::RapidTransit => "rapid transit",
        }
    }

    /// (a0, a1, a2, a3) of Table 6-10 [VdB].
    fn coefficients(self) -> [f64; 4] {
        match self {
            BaseCurve::LocomotivePowered => [92.28, 14.81, -14.17, 1.65],
            BaseCurve::RapidTransit => [85.88, -1.06, -2.32, -0.87],
        }
    }

    /// The base curve's L_V [VdB] `distance_m` from the track centre line at `speed_km_per_h`,
    /// without adjustments; `None` outside the fitted 10–300 ft (the cubics turn back up beyond)
    /// or for a speed that is not positive.
    pub fn level_vdb(self, distance_m: f64, speed_km_per_h: f64) -> Option<f64> {
        let (near, far) = RANGE_M;
        let inside = distance_m >= near * (1.0 - 1e-9) && distance_m <= far * (1.0 + 1e-9);
        if !inside || !(speed_km_per_h > 0.0 && speed_km_per_h.is_finite()) {
            return None;
        }
        let x = (distance_m.clamp(near, far) / FOOT_M).log10();
        let [a0, a1, a2, a3] = self.coefficients();
        Some(a0 + x * (a1 + x * (a2 + x * a3)) + 20.0 * (speed_km_per_h / REFERENCE_SPEED_KM_PER_H).log10())
    }
}

/// Table 6-11's special-trackwork adjustment (beside the plain line's levels, where stage 3 sets it).
pub use crate::ground::plain_line::special_trackwork_db;

/// A base curve along a receiver line, with the special-trackwork adjustment for the crossing:
/// Results `map.distance_curves[].fta_base_curves[]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct FtaCurve {
    /// `locomotive_powered` or `rapid_transit`.
    pub curve: String,
    pub name: String,
    /// L_V [VdB re 1 µin/s] per distance of the receiver line, the base curve at the train's
    /// speed plus the special-trackwork adjustment; `null` outside 10–300 ft.
    pub level_vdb: Vec<Option<f64>>,
    /// The special-trackwork adjustment included [dB] per distance.
    pub special_trackwork_db: Vec<f64>,
}

impl FtaCurve {
    /// `curve` along a receiver line: `distance_m` from the track centre line, `along_track_m`
    /// from the crossing along the track (the adjustment takes the straight distance to it).
    pub fn along(curve: BaseCurve, distance_m: &[f64], along_track_m: f64, speed_km_per_h: f64) -> FtaCurve {
        let adjustment: Vec<f64> = distance_m.iter().map(|d| special_trackwork_db(d.hypot(along_track_m))).collect();
        FtaCurve {
            curve: serde_json::to_value(curve).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default(),
            name: format!("FTA 2018 base curve: {} + trackwork", curve.label()),
            level_vdb: distance_m.iter().zip(&adjustment).map(|(&d, a)| curve.level_vdb(d, speed_km_per_h).map(|l| l + a)).collect(),
            special_trackwork_db: adjustment,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against an independent implementation's tabulated results: naelolaiz/acoustic-spaces
    /// (docs, "Vibration through the ground"; `acoustic_spaces.vibration.ground_level`, FTA 2018
    /// Table 6-10 and eq. 6-4), ground levels 25 m from the track, printed to 0.1 dB: S-Bahn
    /// (rapid transit) 120 km/h 72.7 VdB, regional (locomotive) 160 km/h 86.3, intercity
    /// (locomotive) 200 km/h 88.2, tram (rapid transit) 50 km/h 65.1.
    #[test]
    fn base_curves_match_an_independent_implementation() {
        for (curve, kmh, want) in [
            (BaseCurve::RapidTransit, 120.0, 72.7),
            (BaseCurve::LocomotivePowered, 160.0, 86.3),
            (BaseCurve::LocomotivePowered, 200.0, 88.2),
            (BaseCurve::RapidTransit, 50.0, 65.1),
        ] {
            let got = curve.level_vdb(25.0, kmh).unwrap();
            assert!((got - want).abs() <= 0.05, "{curve:?} at {kmh} km/h: {got} VdB, want {want}");
        }
    }

    /// At 10 ft (x = 1) the cubic is the coefficients' sum; the curves fall with distance over the
    /// fitted range; at 50 ft and 50 mph rapid transit lies in physics-reference.md's 70–80 VdB,
    /// and locomotive-powered trains above rapid transit everywhere.
    #[test]
    fn base_curves_fall_with_distance_inside_their_range() {
        let v = REFERENCE_SPEED_KM_PER_H;
        assert!((BaseCurve::LocomotivePowered.level_vdb(10.0 * FOOT_M, v).unwrap() - 94.57).abs() < 1e-9);
        assert!((BaseCurve::RapidTransit.level_vdb(10.0 * FOOT_M, v).unwrap() - 81.63).abs() < 1e-9);
        for c in BaseCurve::ALL {
            let d: Vec<f64> = (0..=60).map(|i| RANGE_M.0 * (RANGE_M.1 / RANGE_M.0).powf(i as f64 / 60.0)).collect();
            let l: Vec<f64> = d.iter().map(|&d| c.level_vdb(d, v).unwrap()).collect();
            assert!(l.windows(2).all(|w| w[1] < w[0]), "{c:?} not falling: {l:?}");
        }
        let at50 = BaseCurve::RapidTransit.level_vdb(50.0 * FOOT_M, v).unwrap();
        assert!((70.0..80.0).contains(&at50), "rapid transit at 50 ft: {at50}");
        for i in 0..=30 {
            let d = RANGE_M.0 * (RANGE_M.1 / RANGE_M.0).powf(i as f64 / 30.0);
            assert!(BaseCurve::LocomotivePowered.level_vdb(d, v) > BaseCurve::RapidTransit.level_vdb(d, v));
        }
        assert_eq!(BaseCurve::RapidTransit.level_vdb(2.9, v), None);
        assert_eq!(BaseCurve::RapidTransit.level_vdb(92.0, v), None);
        assert_eq!(BaseCurve::RapidTransit.level_vdb(20.0, 0.0), None);
        // Doubling the speed adds 20 log10(2).
        let gain = BaseCurve::RapidTransit.level_vdb(20.0, 2.0 * v).unwrap() - BaseCurve::RapidTransit.level_vdb(20.0, v).unwrap();
        assert!((gain - 6.0206).abs() < 1e-4);
    }

    #[test]
    fn special_trackwork_steps_at_100_and_200_ft() {
        assert_eq!(special_trackwork_db(30.0), 10.0);
        assert_eq!(special_trackwork_db(30.5), 5.0);
        assert_eq!(special_trackwork_db(60.9), 5.0);
        assert_eq!(special_trackwork_db(61.0), 0.0);
        let c = FtaCurve::along(BaseCurve::RapidTransit, &[4.0, 20.0, 40.0, 80.0, 100.0], 0.0, 80.0);
        assert_eq!(c.curve, "rapid_transit");
        assert_eq!(c.special_trackwork_db, vec![10.0, 10.0, 5.0, 0.0, 0.0]);
        assert_eq!(c.level_vdb[4], None);
        assert!((c.level_vdb[1].unwrap() - (BaseCurve::RapidTransit.level_vdb(20.0, 80.0).unwrap() + 10.0)).abs() < 1e-12);
        // Along the track the straight distance to the crossing counts.
        let off = FtaCurve::along(BaseCurve::RapidTransit, &[20.0], 25.0, 80.0);
        assert_eq!(off.special_trackwork_db, vec![5.0]);
    }
}
