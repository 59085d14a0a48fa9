//! Wheel and crossing geometry and the kinematic contact search (chain step "geometry").
//!
//! Not implemented yet: the chain leaves `geometry` out of the results until it is.

use serde::{Deserialize, Serialize};

/// Output of the contact search along the crossing (Results key `geometry`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct GeometryOutput {
    /// Wheel-centre positions along x [m].
    pub x_m: Vec<f64>,
    /// Kinematic wheel trajectory: drop of the wheel below its plain-rail height, down positive [m]
    /// (the minimum over the contacts' gap functions).
    pub trajectory_m: Vec<f64>,
    /// One entry per contact candidate on the crossing rail (wing rail, nose).
    pub contacts: Vec<ContactPath>,
}

/// Gap function and contact point of one rail part along x.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactPath {
    /// "wing" or "nose".
    pub name: String,
    /// Vertical distance the wheel must drop from its plain-rail height to touch this part [m]
    /// (down positive; negative means the part stands higher than the plain rail).
    pub gap_m: Vec<f64>,
    /// Lateral position of the contact point on the rail [m], in the rail's y (negative to the gauge side).
    pub contact_y_m: Vec<f64>,
    /// Transverse radius of the rail at the contact [m], convex positive.
    pub rail_transverse_radius_m: Vec<f64>,
    /// Transverse radius of the wheel at the contact [m], convex positive.
    pub wheel_transverse_radius_m: Vec<f64>,
}
