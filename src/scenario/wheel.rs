//! The wheel profile and the wheelset's lateral position.

use crate::error::Issues;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Wheel {
    pub profile: WheelProfile,
    /// Lateral offset of the wheelset from its centred position [m], positive towards the field side
    /// of the crossing rail (the contact moves towards the flange).
    pub lateral_offset: f64,
}

impl Default for Wheel {
    fn default() -> Self {
        Self { profile: WheelProfile::S1002, lateral_offset: 0.0 }
    }
}

/// Wheel tread profile. Coordinates follow EN 13715 / physics-reference §6.4: `s` is the lateral
/// coordinate from the taping line [m], negative towards the flange; `f` is the radius increase over
/// the nominal rolling radius [m] (the flange tip of S1002 is at f = 0.028 m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum WheelProfile {
    /// The new S1002 profile from its analytic pieces.
    S1002,
    /// S1002 with hollow wear: a cos² groove of the given depth and width removed around `centre`,
    /// which leaves a false flange at the field side.
    HollowWorn {
        /// Depth of the hollow [m].
        depth: f64,
        /// Width of the worn band [m].
        width: f64,
        /// Lateral position of the deepest point from the taping line [m], positive to the field side.
        centre: f64,
    },
    /// Measured (s, f) points [m], s strictly increasing.
    Measured { points: Vec<[f64; 2]> },
}

impl Wheel {
    pub(crate) fn validate(&self, path: &str, issues: &mut Issues) {
        super::bounds::check(issues, &format!("{path}.lateral_offset"), self.lateral_offset);
        let pp = format!("{path}.profile");
        match &self.profile {
            WheelProfile::S1002 => {}
            WheelProfile::HollowWorn { depth, width, centre } => {
                super::bounds::check(issues, &format!("{pp}.depth"), *depth);
                super::bounds::check(issues, &format!("{pp}.width"), *width);
                super::bounds::check(issues, &format!("{pp}.centre"), *centre);
            }
            WheelProfile::Measured { points } => validate_points(&format!("{pp}.points"), points, issues),
        }
    }
}

/// A profile given as points must be a function of its lateral coordinate.
pub(crate) fn validate_points(path: &str, points: &[[f64; 2]], issues: &mut Issues) {
    if points.len() < 3 {
        issues.push(path, format!("needs at least 3 points (got {})", points.len()));
        return;
    }
    if points.len() > 20_000 {
        issues.push(path, format!("has {} points; at most 20000 are accepted", points.len()));
        return;
    }
    for (i, p) in points.iter().enumerate() {
        if !p[0].is_finite() || !p[1].is_finite() {
            issues.push(format!("{path}[{i}]"), "must be two finite numbers");
            return;
        }
        if p[0].abs() > 1.0 || p[1].abs() > 1.0 {
            issues.push(format!("{path}[{i}]"), "lies more than 1 m from the origin: are the units metres?");
            return;
        }
    }
    if let Some(i) = points.windows(2).position(|w| w[1][0] <= w[0][0]) {
        issues.push(
            format!("{path}[{}]", i + 1),
            "lateral coordinates must increase strictly: the profile must be a function of y",
        );
    }
}
