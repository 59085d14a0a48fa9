//! The discrete geometry source of the excitation (issue 25 item 3): the crossing (default), a wheel
//! flat on the leading wheelset, or a rail joint. Scenario key `excitation` (omitted when default,
//! so older scenarios and share links read and write the same).
//!
//! Units follow the domain's habits and are in the field names: a flat's length in metres, a joint's
//! dip angle in mrad and its step and gap in millimetres.

use crate::error::Issues;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

pub use super::excitation::Excitation;

/// The discrete source: `crossing` (the crossing of `crossing`), `wheel_flat` or `rail_joint`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DiscreteSource {
    #[default]
    Crossing,
    WheelFlat,
    RailJoint,
}

impl DiscreteSource {
    /// The source as the results and plots name it.
    pub fn label(self) -> &'static str {
        match self {
            Self::Crossing => "crossing",
            Self::WheelFlat => "wheel flat",
            Self::RailJoint => "rail joint",
        }
    }
}

/// A new flat is a chord of the wheel circle; a rounded flat has worn to the cosine shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FlatShape {
    #[default]
    New,
    Rounded,
}

/// A wheel flat on the leading wheelset's crossing-rail wheel (Wu & Thompson, JSV 251(1), 2002).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WheelFlat {
    /// Length l of the flat along the tread [m].
    pub length_m: f64,
    pub shape: FlatShape,
    /// Depth d of a rounded flat [m]; `null`: l²/(16 R). A new flat's depth is its chord's
    /// sagitta R − √(R² − l²/4) and may not be given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depth_m: Option<f64>,
}

impl Default for WheelFlat {
    fn default() -> Self {
        Self { length_m: 0.05, shape: FlatShape::New, depth_m: None }
    }
}

impl WheelFlat {
    /// Depth of the flat on a wheel of radius `r` [m].
    pub fn depth(&self, r: f64) -> f64 {
        let l = self.length_m;
        match self.shape {
            FlatShape::New => r - (r * r - 0.25 * l * l).max(0.0).sqrt(),
            FlatShape::Rounded => self.depth_m.unwrap_or(l * l / (16.0 * r)),
        }
    }

    /// Track distance the wheel rolls per revolution [m]: the circumference with the flat's arc
    /// 2R asin(l/2R) replaced by its chord l (a rounded flat keeps the circumference).
    pub fn revolution_length(&self, r: f64) -> f64 {
        match self.shape {
            FlatShape::New => 2.0 * PI * r - 2.0 * r * (0.5 * self.length_m / r).clamp(-1.0, 1.0).asin() + self.length_m,
            FlatShape::Rounded => 2.0 * PI * r,
        }
    }
}

/// A rail joint at `position_m` along the track: a dip (two straight slopes meeting at the joint),
/// a step between the rail ends and a gap between them, in any combination (Wu & Thompson, JSV
/// 267, 2003).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RailJoint {
    /// Total dip angle 2α, the sum of the two slopes at the joint [mrad].
    pub dip_angle_mrad: f64,
    /// Length of the dip, both slopes together, centred on the joint [m].
    pub dip_length_m: f64,
    /// Height of the rail end after the joint over the one before it, x increasing [mm]
    /// (positive: a step up for a facing move).
    pub step_mm: f64,
    /// Gap between the rail ends [mm].
    pub gap_mm: f64,
    /// Position of the joint along the track [m] (the crossing sits at 0).
    pub position_m: f64,
}

impl Default for RailJoint {
    fn default() -> Self {
        Self { dip_angle_mrad: 15.0, dip_length_m: 0.6, step_mm: 0.0, gap_mm: 6.0, position_m: 0.0 }
    }
}

impl Excitation {
    /// What the geometry stage reads of the excitation (not the joint's position, which only
    /// places it in stage 3), for the chain's cache keys.
    pub fn geometry_key(&self) -> (DiscreteSource, &WheelFlat, [f64; 4]) {
        let j = &self.rail_joint;
        (self.discrete, &self.wheel_flat, [j.dip_angle_mrad, j.dip_length_m, j.step_mm, j.gap_mm])
    }

    /// Stage 1's x range [m] for a discrete source other than the crossing, in the source's own
    /// coordinates (the flat's first impact or the joint at 0): one revolution of the flat wheel
    /// centred on an impact, or the joint's dip with 0.5 m of plain rail each side. `None` for the
    /// crossing (numerics.geometry gives its range).
    pub fn stage1_range(&self, wheel_radius: f64) -> Option<[f64; 2]> {
        match self.discrete {
            DiscreteSource::Crossing => None,
            DiscreteSource::WheelFlat => {
                let c = self.wheel_flat.revolution_length(wheel_radius);
                Some([-0.5 * c, 0.5 * c])
            }
            DiscreteSource::RailJoint => {
                let j = &self.rail_joint;
                let half = 0.5 * j.dip_length_m.max(1e-3 * j.gap_mm) + 0.5;
                Some([-half, half])
            }
        }
    }

    pub(crate) fn validate_discrete(&self, path: &str, imported_force: bool, issues: &mut Issues) {
        let f = &self.wheel_flat;
        let p = |block: &str, name: &str| format!("{path}.{block}.{name}");
        super::bounds::check(issues, &p("wheel_flat", "length_m"), f.length_m);
        if let Some(d) = f.depth_m {
            if f.shape == FlatShape::New {
                issues.push(p("wheel_flat", "depth_m"), "a new flat's depth is its chord's sagitta R − √(R² − l²/4): give none, or set shape to rounded");
            } else {
                super::bounds::check(issues, &p("wheel_flat", "depth_m"), d);
            }
        }
        let j = &self.rail_joint;
        for (name, v) in [("dip_angle_mrad", j.dip_angle_mrad), ("dip_length_m", j.dip_length_m), ("step_mm", j.step_mm), ("gap_mm", j.gap_mm), ("position_m", j.position_m)] {
            super::bounds::check(issues, &p("rail_joint", name), v);
        }
        if imported_force && self.discrete != DiscreteSource::Crossing {
            issues.push(format!("{path}.discrete"), "an imported force replaces stage 1 and with it the source's geometry: use crossing");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_omitted_and_blocks_read_back() {
        let s = crate::scenario::Scenario::default();
        assert!(!serde_json::to_string(&s).unwrap().contains("excitation"));
        let text = r#"{"discrete":"wheel_flat","wheel_flat":{"length_m":0.03,"shape":"rounded","depth_m":0.0002}}"#;
        let e: Excitation = serde_json::from_str(text).unwrap();
        assert_eq!((e.discrete, e.wheel_flat.shape, e.wheel_flat.depth_m), (DiscreteSource::WheelFlat, FlatShape::Rounded, Some(0.0002)));
        assert_eq!(serde_json::from_str::<Excitation>(&serde_json::to_string(&e).unwrap()).unwrap(), e);
        assert!(serde_json::from_str::<Excitation>(r#"{"discrete":"flat"}"#).is_err());
    }

    #[test]
    fn depths_and_revolution_lengths() {
        let r = 0.46;
        let new = WheelFlat::default();
        // 50 mm on R 0.46 m: sagitta 0.6795 mm, ≈ l²/8R = 0.6793 mm
        assert!((new.depth(r) - 0.05f64.powi(2) / (8.0 * r)).abs() < 1e-6);
        let rounded = WheelFlat { shape: FlatShape::Rounded, ..WheelFlat::default() };
        assert!((rounded.depth(r) - 0.05f64.powi(2) / (16.0 * r)).abs() < 1e-15);
        // the chord is shorter than its arc by l³/(24 R²)
        assert!((2.0 * PI * r - new.revolution_length(r) - 0.05f64.powi(3) / (24.0 * r * r)).abs() < 1e-7);
    }

    #[test]
    fn bad_blocks_are_named() {
        let mut e = Excitation { discrete: DiscreteSource::WheelFlat, ..Excitation::default() };
        e.wheel_flat.length_m = 1.0;
        e.wheel_flat.depth_m = Some(1e-4);
        e.rail_joint.gap_mm = f64::NAN;
        let mut issues = Issues::default();
        e.validate("excitation", true, &mut issues);
        let paths: Vec<&str> = issues.errors.iter().map(|e| e.path.as_str()).collect();
        assert_eq!(paths, ["excitation.wheel_flat.length_m", "excitation.wheel_flat.depth_m", "excitation.rail_joint.gap_mm", "excitation.discrete"]);
    }
}
