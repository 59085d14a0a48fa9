//! Wheel and crossing geometry and the kinematic contact search (chain step "geometry").
//!
//! * [`s1002`], [`wheel`]: the wheel tread f(s) — S1002, hollow-worn, or measured points;
//!   [`simpack`] imports measured wheels from SIMPACK `.prw` files.
//! * [`rail`]: the 60E1 head and the rounded-edge head tops the parametric crossing is made of.
//! * [`design`]: cross-sections of a parametric crossing at any x; [`slices`]: CONTACT `.slcs`
//!   import and interpolation between measured slices.
//! * [`search`]: the contact search (gap functions, contact points, local radii); [`dip`]: the dip
//!   descriptors (transfer point, depth, angles).
//!
//! Entry point: [`contact_search`]. The geometry does not depend on the running direction: a
//! trailing move reads the same functions with x decreasing.

pub mod design;
pub mod dip;
pub mod rail;
pub mod s1002;
pub mod search;
pub mod simpack;
pub mod slices;
pub mod wheel;

pub use dip::DipDescriptors;

use crate::error::ChainError;
use crate::scenario::{CrossingGeometry, Scenario};
use serde::{Deserialize, Serialize};

/// Output of the contact search along the crossing (Results key `geometry`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct GeometryOutput {
    /// Wheel-centre positions along x [m], equally spaced (`numerics.geometry`).
    pub x_m: Vec<f64>,
    /// Kinematic wheel trajectory: drop of the wheel below its plain-rail height, down positive [m]
    /// (the minimum over the contacts' gap functions).
    pub trajectory_m: Vec<f64>,
    /// One entry per contact candidate on the crossing rail: `wing`, then `nose`.
    pub contacts: Vec<ContactPath>,
    /// Index into `contacts` of the part carrying the wheel at each x (the smaller gap).
    #[serde(default)]
    pub active_contact: Vec<usize>,
    /// Descriptors of the dip around the wing-to-nose transfer; absent when the grid holds no transfer.
    #[serde(default)]
    pub dip: Option<DipDescriptors>,
    /// Position of the nose tip (actual point) when known [m].
    #[serde(default)]
    pub nose_tip_x_m: Option<f64>,
}

/// Gap function and contact point of one rail part along x.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactPath {
    /// "wing" or "nose".
    pub name: String,
    /// Vertical distance the wheel must drop from its plain-rail height to touch this part [m]
    /// (down positive; negative means the part stands higher than the plain rail). Capped at
    /// [`search::GAP_CAP`] where the part is out of reach or absent.
    pub gap_m: Vec<f64>,
    /// Lateral position of the contact point [m], in the crossing's y (0 under the taping line at
    /// zero offset, negative to the gauge side); 0 where the gap is capped.
    pub contact_y_m: Vec<f64>,
    /// Transverse radius of the rail at the contact [m], convex positive, from a parabola fitted over
    /// ±2 mm; ±1000 m for flat, 1 mm for a sharp edge, 0 where the gap is capped.
    pub rail_transverse_radius_m: Vec<f64>,
    /// Transverse radius of the wheel at the contact [m], convex positive (S1002's tread is concave
    /// near the taping line), fitted like the rail's; 0 where the gap is capped.
    pub wheel_transverse_radius_m: Vec<f64>,
    /// Longitudinal position of the contact point ahead of the wheel centre [m] (negative: behind).
    #[serde(default)]
    pub contact_dx_m: Vec<f64>,
}

impl GeometryOutput {
    /// Gap of contact `contact` at wheel position `x` [m], linearly interpolated; the end values
    /// beyond the grid. `None` for an unknown contact or an empty grid.
    pub fn gap_at(&self, contact: usize, x: f64) -> Option<f64> {
        let c = self.contacts.get(contact)?;
        (!c.gap_m.is_empty() && c.gap_m.len() == self.x_m.len()).then(|| dip::interp(&self.x_m, &c.gap_m, x))
    }

    /// Trajectory (wheel drop) at `x` [m], linearly interpolated, end values beyond the grid.
    pub fn trajectory_at(&self, x: f64) -> Option<f64> {
        (!self.x_m.is_empty() && self.trajectory_m.len() == self.x_m.len()).then(|| dip::interp(&self.x_m, &self.trajectory_m, x))
    }

    /// (rail, wheel) transverse radii of contact `contact` at the grid point nearest to `x` [m].
    pub fn radii_at(&self, contact: usize, x: f64) -> Option<(f64, f64)> {
        let c = self.contacts.get(contact)?;
        let i = self.nearest(x)?;
        Some((*c.rail_transverse_radius_m.get(i)?, *c.wheel_transverse_radius_m.get(i)?))
    }

    /// Index of the grid point nearest to `x`.
    fn nearest(&self, x: f64) -> Option<usize> {
        let n = self.x_m.len();
        let (first, last) = (*self.x_m.first()?, *self.x_m.last()?);
        if n == 1 || x.is_nan() || x <= first {
            return Some(0);
        }
        if x >= last {
            return Some(n - 1);
        }
        let p = (x - first) / (last - first) * (n - 1) as f64;
        Some((p.round() as usize).min(n - 1))
    }
}

/// The contact search over `numerics.geometry` for the scenario's wheel and crossing.
pub fn contact_search(scenario: &Scenario) -> Result<GeometryOutput, ChainError> {
    let fail = |m: &str| ChainError::stage("geometry", m);
    let g = &scenario.numerics.geometry;
    if !(g.x_step > 0.0 && g.x_step.is_finite() && g.x_start.is_finite() && g.x_end.is_finite() && g.x_end > g.x_start) {
        return Err(fail("numerics.geometry: the x grid needs x_end > x_start and a positive x_step"));
    }
    let n_steps = ((g.x_end - g.x_start) / g.x_step + 1e-9).floor();
    if !(2.0..=1e6).contains(&n_steps) {
        return Err(fail("numerics.geometry: the x grid must have between 3 and 1e6 points"));
    }
    let n_x = n_steps as usize + 1;
    let wheel = wheel::WheelSamples::new(&scenario.wheel.profile, g.lateral_step)
        .ok_or_else(|| fail("wheel.profile: cannot sample the profile on the lateral grid (empty or non-finite profile, or a bad lateral_step)"))?;
    let r = scenario.vehicle.wheel_radius;
    if !(r > 0.05 && r.is_finite()) {
        return Err(fail("vehicle.wheel_radius must be a positive radius"));
    }
    let grid = search::Grid { x_start: g.x_start, x_step: g.x_step, n_x, lateral_offset: scenario.wheel.lateral_offset, wheel_radius: r };
    let design_surface;
    let slice_surface;
    let sections: &dyn search::Sections = match &scenario.crossing.geometry {
        CrossingGeometry::Design(d) => {
            design_surface = design::DesignSurface::new(d);
            &design_surface
        }
        CrossingGeometry::Slices(s) => {
            slice_surface = slices::SliceSurface::new(s).ok_or_else(|| fail("crossing.geometry: needs at least two slices with points"))?;
            &slice_surface
        }
    };
    let parts = search::search(sections, &wheel, &grid).map_err(|m| fail(&m))?;
    let x_m: Vec<f64> = (0..n_x).map(|i| g.x_start + i as f64 * g.x_step).collect();
    let contacts: Vec<ContactPath> = search::Part::ALL
        .iter()
        .zip(parts)
        .map(|(p, r)| ContactPath {
            name: p.name().to_string(),
            gap_m: r.gap,
            contact_y_m: r.contact_y,
            rail_transverse_radius_m: r.rail_radius,
            wheel_transverse_radius_m: r.wheel_radius,
            contact_dx_m: r.contact_dx,
        })
        .collect();
    let mut trajectory_m = vec![search::GAP_CAP; n_x];
    let mut active_contact = vec![0usize; n_x];
    for (ci, c) in contacts.iter().enumerate() {
        for (i, &g) in c.gap_m.iter().enumerate().take(n_x) {
            if g < trajectory_m[i] {
                trajectory_m[i] = g;
                active_contact[i] = ci;
            }
        }
    }
    let dip = match contacts.as_slice() {
        [w, n] => dip::describe(&x_m, &w.gap_m, &n.gap_m, &trajectory_m),
        _ => None,
    };
    Ok(GeometryOutput { x_m, trajectory_m, contacts, active_contact, dip, nose_tip_x_m: sections.nose_tip() })
}
