//! The crossing: a parametric design a user edits in physical terms, or imported slices.
//!
//! Coordinates: x along the track [m] in the facing direction (a design places its theoretical point
//! at `theoretical_point`, 0 by default); y across the track [m], 0 under the wheel's taping line at
//! zero lateral offset, negative towards the gauge side; heights are relative to the nominal running
//! surface, positive *up* for design parameters (a raise) and as stated for slices.

use crate::error::Issues;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Crossing {
    pub running_direction: RunningDirection,
    pub geometry: CrossingGeometry,
    /// A moveable-point (swing-nose) crossing: the nose closes against the wing rail, the running
    /// surface is continuous and the wheel stays on one rail (geometry: no wing→nose transfer, no
    /// dip; `geometry` then only sets the plain-rail contact the wheel enters on).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub moveable_point: bool,
}

impl Default for Crossing {
    fn default() -> Self {
        Self { running_direction: RunningDirection::Facing, geometry: CrossingGeometry::Design(CrossingDesign::default()), moveable_point: false }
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

/// A parametric crossing (physics-reference §6.1), built the way the UK benchmark crossing
/// 56E1-R245-1:9.25 is (its measured slices were the model): the running tops of both routes are
/// machined to a cross slope that passes through the nominal running surface at the taping line;
/// the nose is cut flat at a lowered height that ramps up from its tip; the wing rail, a raised rail
/// with its own cross-sloped top, leaves the gauge line at the knuckle and diverges at the crossing
/// rate, so that past the nose tip its top falls away from the wheel. Defaults reproduce the UK
/// crossing's kinematic dip (see `geometry` tests).
///
/// Frame: x along the track [m] in the facing direction; y across it [m], y = 0 under the wheel's
/// taping line at zero lateral offset, negative towards the gauge (flange) side.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CrossingDesign {
    /// Crossing angle as 1:N [-]: nose width and wing-rail offset grow by 1/N per unit length.
    pub angle_n: f64,
    /// Position of the theoretical (intersection) point of the two gauge lines along x [m].
    pub theoretical_point: f64,
    /// Width of the flangeway between the nose and the wing rail, face to face [m].
    pub flangeway_width: f64,
    /// Lateral distance from the taping line (zero offset) to the gauge face of the nose and of the
    /// closure rail [m]; the same distance is used for the diverging route's face of the nose.
    pub gauge_face_offset: f64,
    /// Radius of the gauge corners of the nose (both routes) and of the closure rail [m].
    pub gauge_corner_radius: f64,
    /// Cross slope of the machined running tops, rising towards each route's field side [-]
    /// (1:20 is 0.05).
    pub cross_slope: f64,
    /// Height of the wing rail's own top above the nominal running surface where its gauge corner
    /// begins [m]. Where this is lower than the machined top of the through route, the wing rail
    /// falls away from the wheel at (cross slope)/N as it diverges.
    pub wing_rail_raise: f64,
    /// Radius of the wing rail's gauge corner [m].
    pub wing_corner_radius: f64,
    /// Position where the raised, machined crossing top starts to replace the plain rail head [m].
    pub wing_raise_start: f64,
    /// Length over which the crossing top develops from the plain head (cosine blend) [m].
    pub wing_raise_length: f64,
    /// Width of the nose at its tip (actual point) [m]; the tip lies N·width past the theoretical point.
    pub nose_tip_width: f64,
    /// Lowering of the flat-cut nose top below the nominal running surface at the tip [m].
    pub nose_tip_lowering: f64,
    /// Length over which the nose top rises from the tip lowering to the nominal surface [m].
    pub nose_ramp_length: f64,
    /// Shape of the nose-top rise.
    pub nose_ramp_shape: RampShape,
    /// Radius of the rounding between the flat-cut nose top and the gauge corners [m].
    pub nose_cut_edge_radius: f64,
    /// Extra lowering at the very tip, fading parabolically over `nose_chamfer_length` [m]: the
    /// rounded-off nose front.
    pub nose_chamfer_depth: f64,
    /// Length of the nose-front chamfer [m].
    pub nose_chamfer_length: f64,
}

impl Default for CrossingDesign {
    fn default() -> Self {
        Self {
            angle_n: 9.25,
            theoretical_point: 0.0,
            flangeway_width: 0.042,
            gauge_face_offset: 0.0345,
            gauge_corner_radius: 0.0128,
            cross_slope: 0.05,
            wing_rail_raise: 0.0014,
            wing_corner_radius: 0.005,
            wing_raise_start: -0.73,
            wing_raise_length: 0.12,
            nose_tip_width: 0.0125,
            nose_tip_lowering: 0.0050,
            nose_ramp_length: 0.325,
            nose_ramp_shape: RampShape::Linear,
            nose_cut_edge_radius: 0.0065,
            nose_chamfer_depth: 0.018,
            nose_chamfer_length: 0.045,
        }
    }
}

/// Cross-sections of the crossing rail at positions along x, as imported from CONTACT's `.slcs`
/// format (see `geometry::slices::parse_slcs`). Each slice is a list of (y, z) points [m] with z
/// positive **down** and y negative towards the gauge (flange) side, as in CONTACT.
///
/// Each slice is split into parts where its surface lies deeper than `part_split_depth` (the
/// flangeway): in a slice with two or more parts the first (gauge-side) part is the nose and the
/// rest the wing rail; a slice with one part is wing rail before the first two-part slice and nose
/// after it. The first slice is taken as the plain rail that sets the wheel's reference height.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SlicedCrossing {
    /// Slice positions along x [m], strictly increasing.
    pub positions: Vec<f64>,
    /// One profile per position.
    pub slices: Vec<Vec<[f64; 2]>>,
    /// Shift added to the slice positions [m], to move the slices in the track's x frame.
    pub x_offset: f64,
    /// Lateral position of the slices' y = 0 relative to the wheel's taping line at zero offset [m].
    pub y_offset: f64,
    /// Depth below the nominal running surface beyond which a slice's surface separates nose and
    /// wing rail [m].
    pub part_split_depth: f64,
}

impl Default for SlicedCrossing {
    fn default() -> Self {
        Self { positions: Vec::new(), slices: Vec::new(), x_offset: 0.0, y_offset: 0.0, part_split_depth: 0.025 }
    }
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
        super::bounds::check(issues, &p("angle_n"), self.angle_n);
        super::bounds::check(issues, &p("theoretical_point"), self.theoretical_point);
        super::bounds::check(issues, &p("flangeway_width"), self.flangeway_width);
        super::bounds::check(issues, &p("gauge_face_offset"), self.gauge_face_offset);
        super::bounds::check(issues, &p("gauge_corner_radius"), self.gauge_corner_radius);
        super::bounds::check(issues, &p("cross_slope"), self.cross_slope);
        super::bounds::check(issues, &p("wing_rail_raise"), self.wing_rail_raise);
        super::bounds::check(issues, &p("wing_corner_radius"), self.wing_corner_radius);
        super::bounds::check(issues, &p("wing_raise_start"), self.wing_raise_start);
        super::bounds::check(issues, &p("wing_raise_length"), self.wing_raise_length);
        super::bounds::check(issues, &p("nose_tip_width"), self.nose_tip_width);
        super::bounds::check(issues, &p("nose_tip_lowering"), self.nose_tip_lowering);
        super::bounds::check(issues, &p("nose_ramp_length"), self.nose_ramp_length);
        super::bounds::check(issues, &p("nose_cut_edge_radius"), self.nose_cut_edge_radius);
        super::bounds::check(issues, &p("nose_chamfer_depth"), self.nose_chamfer_depth);
        super::bounds::check(issues, &p("nose_chamfer_length"), self.nose_chamfer_length);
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
        super::bounds::check(issues, &p("y_offset"), self.y_offset);
        super::bounds::check(issues, &p("part_split_depth"), self.part_split_depth);
        for (i, s) in self.slices.iter().enumerate() {
            super::wheel::validate_points(&format!("{path}.slices[{i}]"), s, issues);
        }
    }
}
