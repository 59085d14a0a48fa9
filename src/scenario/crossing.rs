//! The crossing: a parametric design a user edits in physical terms, or imported slices.
//!
//! Coordinates: x along the track [m] in the facing direction with x = 0 at the theoretical
//! (intersection) point of the crossing; heights are relative to the nominal running surface, positive
//! *up* for design parameters (a raise) and as stated for slices.

use crate::error::Issues;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Crossing {
    pub running_direction: RunningDirection,
    pub geometry: CrossingGeometry,
}

impl Default for Crossing {
    fn default() -> Self {
        Self { running_direction: RunningDirection::Facing, geometry: CrossingGeometry::Design(CrossingDesign::default()) }
    }
}

/// Facing: from the switch panel towards the crossing, wing rail first, impact on the nose.
/// Trailing: the reverse, from the nose onto the wing rail.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunningDirection {
    Facing,
    Trailing,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum CrossingGeometry {
    /// A parametric design.
    Design(CrossingDesign),
    /// Measured or designed cross-sections along x (CONTACT `.slcs` + slice files).
    Slices(SlicedCrossing),
}

/// Shape of a height transition along x.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RampShape {
    Linear,
    Cosine,
}

/// A parametric crossing (physics-reference §6.1). Defaults are close to the UK benchmark crossing
/// 56E1-R245-1:9.25.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CrossingDesign {
    /// Crossing angle as 1:N [-].
    pub angle_n: f64,
    /// Width of the flangeway between wing rail and nose [m].
    pub flangeway_width: f64,
    /// Height of the wing rail above the nominal running surface where fully raised [m].
    pub wing_rail_raise: f64,
    /// Position where the wing-rail raise starts to develop [m].
    pub wing_raise_start: f64,
    /// Length over which the wing-rail raise develops [m].
    pub wing_raise_length: f64,
    /// Width of the nose at its tip (actual point) [m]; the tip sits where the nose reaches this width.
    pub nose_tip_width: f64,
    /// Lowering of the nose top below the running surface at the tip [m].
    pub nose_tip_lowering: f64,
    /// Length over which the nose top rises from the tip to the running surface [m].
    pub nose_ramp_length: f64,
    /// Shape of the nose-top rise.
    pub nose_ramp_shape: RampShape,
    /// Cross slope of the running surfaces in the crossing (1:20 is 0.05) [-].
    pub cross_slope: f64,
}

impl Default for CrossingDesign {
    fn default() -> Self {
        Self {
            angle_n: 9.25,
            flangeway_width: 0.042,
            wing_rail_raise: 0.0034,
            wing_raise_start: -0.3,
            wing_raise_length: 0.4,
            nose_tip_width: 0.012,
            nose_tip_lowering: 0.006,
            nose_ramp_length: 0.45,
            nose_ramp_shape: RampShape::Linear,
            cross_slope: 0.05,
        }
    }
}

/// Cross-sections of the crossing rail at positions along x, as imported from CONTACT's `.slcs`
/// format. Each slice is a list of (y, z) points [m] with z positive **down** and y negative towards
/// the gauge (flange) side, as in CONTACT.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SlicedCrossing {
    /// Slice positions along x [m], strictly increasing.
    pub positions: Vec<f64>,
    /// One profile per position.
    pub slices: Vec<Vec<[f64; 2]>>,
    /// Shift added to the slice positions so that x = 0 is the theoretical point [m].
    pub x_offset: f64,
    /// Lateral position of the rail's y = 0 relative to the wheel's taping line at zero offset [m].
    pub y_offset: f64,
}

impl Crossing {
    pub(crate) fn validate(&self, path: &str, issues: &mut Issues) {
        let g = format!("{path}.geometry");
        match &self.geometry {
            CrossingGeometry::Design(d) => d.validate(&g, issues),
            CrossingGeometry::Slices(s) => s.validate(&g, issues),
        }
    }
}

impl CrossingDesign {
    fn validate(&self, path: &str, issues: &mut Issues) {
        let p = |f: &str| format!("{path}.{f}");
        issues.within(&p("angle_n"), self.angle_n, 4.0, 40.0, "");
        issues.within(&p("flangeway_width"), self.flangeway_width, 0.03, 0.08, " m");
        issues.within(&p("wing_rail_raise"), self.wing_rail_raise, 0.0, 0.01, " m");
        issues.within(&p("wing_raise_start"), self.wing_raise_start, -3.0, 1.0, " m");
        issues.within(&p("wing_raise_length"), self.wing_raise_length, 0.01, 3.0, " m");
        issues.within(&p("nose_tip_width"), self.nose_tip_width, 0.002, 0.04, " m");
        issues.within(&p("nose_tip_lowering"), self.nose_tip_lowering, 0.0, 0.03, " m");
        issues.within(&p("nose_ramp_length"), self.nose_ramp_length, 0.02, 3.0, " m");
        issues.within(&p("cross_slope"), self.cross_slope, 0.0, 0.1, "");
    }
}

impl SlicedCrossing {
    fn validate(&self, path: &str, issues: &mut Issues) {
        let p = |f: &str| format!("{path}.{f}");
        if self.positions.len() < 2 {
            issues.push(p("positions"), "needs at least 2 slices");
            return;
        }
        if self.positions.len() != self.slices.len() {
            issues.push(
                p("slices"),
                format!("has {} profiles for {} positions", self.slices.len(), self.positions.len()),
            );
            return;
        }
        if self.positions.iter().any(|x| !x.is_finite()) {
            issues.push(p("positions"), "must be finite numbers");
        } else if let Some(i) = self.positions.windows(2).position(|w| w[1] <= w[0]) {
            issues.push(format!("{path}.positions[{}]", i + 1), "slice positions must increase strictly");
        }
        issues.finite(&p("x_offset"), self.x_offset);
        issues.within(&p("y_offset"), self.y_offset, -0.1, 0.1, " m");
        for (i, s) in self.slices.iter().enumerate() {
            super::wheel::validate_points(&format!("{path}.slices[{i}]"), s, issues);
        }
    }
}
