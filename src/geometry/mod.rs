//! Wheel and crossing geometry and the kinematic contact search (chain step "geometry").
//!
//! * [`s1002`], [`wheel`]: the wheel tread f(s) — S1002, hollow-worn, or measured points;
//!   [`simpack`] imports measured wheels from SIMPACK `.prw` files.
//! * [`rail`]: the 60E1 head and the rounded-edge head tops the parametric crossing is made of.
//! * [`design`]: cross-sections of a parametric crossing at any x; [`slices`]: CONTACT `.slcs`
//!   import and interpolation between measured slices.
//! * [`search`]: the contact search (gap functions, contact points, local radii); [`dip`]: the dip
//!   descriptors (transfer point, depth, angles).
//! * [`sources`]: the other discrete sources on plain rail, a wheel flat and a rail joint.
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
pub mod sources;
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

/// The geometry stage: the contact search over the crossing, or the wheel centre's drop over a
/// wheel flat or a rail joint (`excitation.discrete`).
pub fn stage(scenario: &Scenario) -> Result<GeometryOutput, ChainError> {
    match scenario.excitation.discrete {
        crate::scenario::DiscreteSource::Crossing => contact_search(scenario),
        _ => sources::discrete_geometry(scenario),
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
    if scenario.crossing.moveable_point {
        return Ok(continuous_running_surface(x_m, &contacts[active_contact[0]], sections.nose_tip()));
    }
    let dip = match contacts.as_slice() {
        [w, n] => dip::describe(&x_m, &w.gap_m, &n.gap_m, &trajectory_m),
        _ => None,
    };
    Ok(GeometryOutput { x_m, trajectory_m, contacts, active_contact, dip, nose_tip_x_m: sections.nose_tip() })
}

/// A moveable-point crossing's geometry: one continuous rail that keeps the contact the wheel enters
/// on (at the first x: plain rail) at every x, at zero gap, so no transfer and no dip.
fn continuous_running_surface(x_m: Vec<f64>, entry: &ContactPath, nose_tip_x_m: Option<f64>) -> GeometryOutput {
    let n = x_m.len();
    let first = |v: &[f64]| vec![v.first().copied().unwrap_or(0.0); n];
    let rail = ContactPath {
        name: "rail".into(),
        gap_m: vec![0.0; n],
        contact_y_m: first(&entry.contact_y_m),
        rail_transverse_radius_m: first(&entry.rail_transverse_radius_m),
        wheel_transverse_radius_m: first(&entry.wheel_transverse_radius_m),
        contact_dx_m: first(&entry.contact_dx_m),
    };
    GeometryOutput { x_m, trajectory_m: vec![0.0; n], contacts: vec![rail], active_contact: vec![0; n], dip: None, nose_tip_x_m }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{presets, CrossingDesign, SlicedCrossing, WheelProfile};

    /// A moveable-point crossing keeps the wheel on one rail at its plain-rail height with the entry
    /// contact's radii, where the fixed crossing dips.
    #[test]
    fn a_moveable_point_crossing_has_no_transfer_and_no_dip() {
        let fixed = run(&Scenario::default());
        let mut s = Scenario::default();
        s.crossing.moveable_point = true;
        let g = run(&s);
        assert!(fixed.dip.is_some() && g.dip.is_none() && g.contacts.len() == 1);
        assert!(g.trajectory_m.iter().all(|&z| z == 0.0) && fixed.trajectory_m.iter().any(|&z| z > 1e-4));
        let entry = &fixed.contacts[fixed.active_contact[0]];
        assert_eq!(g.contacts[0].rail_transverse_radius_m[g.x_m.len() / 2], entry.rail_transverse_radius_m[0]);
    }

    fn run(s: &Scenario) -> GeometryOutput {
        assert_eq!(s.validate(), vec![]);
        contact_search(s).unwrap()
    }

    fn preset(id: &str) -> GeometryOutput {
        run(&presets::find(id).unwrap().scenario())
    }

    fn index(g: &GeometryOutput, x: f64) -> usize {
        g.x_m.iter().position(|&v| v >= x - 1e-9).unwrap()
    }

    /// The seed's comparisons, in geometry: 1:15 is shallower, the steep design deeper, and the worn
    /// wheel transfers later and falls further than the new one.
    #[test]
    fn presets_order_the_dips() {
        let r = preset("reference");
        let (rd, f15, steep, worn) = (r.dip.clone().unwrap(), preset("crossing-1-15").dip.unwrap(), preset("crossing-steep").dip.unwrap(), preset("worn-wheel").dip.unwrap());
        assert!(f15.dip_depth_m < rd.dip_depth_m && f15.total_dip_angle_rad < rd.total_dip_angle_rad, "{f15:?}");
        assert!(steep.dip_depth_m > rd.dip_depth_m + 0.5e-3 && steep.total_dip_angle_rad > rd.total_dip_angle_rad, "{steep:?}");
        assert!(worn.transfer_x_m > rd.transfer_x_m + 0.015 && worn.dip_depth_m > rd.dip_depth_m + 0.1e-3, "{worn:?}");
        // the worn wheel's false flange holds it higher on the wing rail than the new wheel is held
        assert!(preset("worn-wheel").gap_at(0, 0.0).unwrap() < r.gap_at(0, 0.0).unwrap() - 0.3e-3);
        // facing slopes: tan γ / N with S1002's 1:15 outer tread
        assert!((rd.down_slope_at_transfer_rad - 1.0 / 15.0 / 9.25).abs() < 0.3e-3);
        assert!((f15.down_slope_at_transfer_rad - 1.0 / 15.0 / 15.0).abs() < 0.3e-3);
    }

    /// Closed form of the facing fall: past the nose tip the wing section translates rigidly at 1/N,
    /// so dg/dx = −f'(s_c)/N with s_c the wheel coordinate of the contact.
    #[test]
    fn wing_fall_rate_is_minus_tread_slope_over_n() {
        let g = preset("reference");
        let wing = &g.contacts[0];
        let n = CrossingDesign::default().angle_n;
        for x in [0.17, 0.19, 0.21, 0.23] {
            let i = index(&g, x);
            let slope = (wing.gap_m[i + 5] - wing.gap_m[i - 5]) / (g.x_m[i + 5] - g.x_m[i - 5]);
            let s = wing.contact_y_m[i];
            let df = (s1002::s1002(s + 1e-4).unwrap() - s1002::s1002(s - 1e-4).unwrap()) / 2e-4;
            assert!((slope + df / n).abs() < 0.25e-3, "x {x}: slope {slope}, −f'/N {}", -df / n);
        }
    }

    /// On the machined 1:20 plane the contact sits where the tread slope equals the plane's: a
    /// lateral offset moves it by the offset; on the plain 60E1 head it sits on the R80 shoulder.
    #[test]
    fn contact_points_and_radii() {
        let mut s = Scenario::default();
        let g0 = run(&s);
        let i_plane = index(&g0, -0.1);
        let i_plain = index(&g0, -0.9);
        let y0 = g0.contacts[0].contact_y_m[i_plane];
        for dy in [-0.003, 0.003] {
            s.wheel.lateral_offset = dy;
            let g = run(&s);
            assert!((g.contacts[0].contact_y_m[i_plane] - (y0 + dy)).abs() < 1e-4);
        }
        let (rail, _) = g0.radii_at(0, -0.9).unwrap();
        let y = g0.contacts[0].contact_y_m[i_plain];
        assert!((0.0105..0.026).contains(&y.abs()), "contact on the shoulder: {y}");
        assert!((rail - 0.080).abs() < 0.002, "R80 shoulder: {rail}");
        assert_eq!(g0.radii_at(0, -0.1).unwrap().0, search::RADIUS_CAP);
        assert!(g0.contacts[0].gap_m[i_plain].abs() < 1e-12, "plain rail is the reference");
    }

    /// The interpolating evaluators the dynamics stage uses.
    #[test]
    fn evaluators_interpolate_and_clamp() {
        let g = run(&Scenario::default());
        let i = index(&g, 0.2);
        let mid = 0.5 * (g.x_m[i] + g.x_m[i + 1]);
        let expect = 0.5 * (g.contacts[1].gap_m[i] + g.contacts[1].gap_m[i + 1]);
        assert!((g.gap_at(1, mid).unwrap() - expect).abs() < 1e-15);
        assert_eq!(g.gap_at(0, -50.0), g.contacts[0].gap_m.first().copied());
        assert_eq!(g.trajectory_at(50.0), g.trajectory_m.last().copied());
        assert_eq!(g.gap_at(2, 0.0), None);
        assert_eq!(g.radii_at(1, g.x_m[i] + 1e-5), Some((g.contacts[1].rail_transverse_radius_m[i], g.contacts[1].wheel_transverse_radius_m[i])));
        for (k, &t) in g.trajectory_m.iter().enumerate() {
            assert_eq!(t, g.contacts[g.active_contact[k]].gap_m[k]);
        }
    }

    /// The parametric default sampled into slices every 10 mm and searched as a sliced crossing gives
    /// the design's own gap functions back: the slice splitting and the edge-following interpolation.
    #[test]
    fn sampled_design_searched_as_slices_matches_the_design() {
        let d = CrossingDesign::default();
        let surface = design::DesignSurface::new(&d);
        let floor = 0.045;
        let mut sl = SlicedCrossing::default();
        for k in 0..=280 {
            let x = -1.2 + k as f64 * 0.01;
            let pts: Vec<[f64; 2]> = (0..=560)
                .map(|j| {
                    let y = -0.07 + j as f64 * 0.0005;
                    let h = match (surface.wing_height(x, y), surface.nose_height(x, y)) {
                        (Some(a), Some(b)) => a.max(b),
                        (a, b) => a.or(b).unwrap_or(-floor),
                    };
                    [y, -h]
                })
                .collect();
            sl.positions.push(x);
            sl.slices.push(pts);
        }
        let mut s = Scenario::default();
        let de = run(&s);
        s.crossing.geometry = CrossingGeometry::Slices(sl);
        let sliced = run(&s);
        for (a, b) in de.contacts.iter().zip(&sliced.contacts) {
            for (i, (ga, gb)) in a.gap_m.iter().zip(&b.gap_m).enumerate() {
                // near the trajectory (the nose front's parabolic chamfer is interpolated linearly
                // between slices 10 mm apart and is only approximate higher up)
                if *ga < 0.0015 {
                    assert!((ga - gb).abs() < 0.03e-3, "{} at x {}: design {ga}, slices {gb}", a.name, de.x_m[i]);
                }
            }
        }
        let (a, b) = (de.dip.unwrap(), sliced.dip.unwrap());
        assert!((a.transfer_x_m - b.transfer_x_m).abs() < 0.002 && (a.dip_depth_m - b.dip_depth_m).abs() < 0.02e-3);
    }

    /// Odd but valid inputs end in results or in an error, never a panic.
    #[test]
    fn odd_inputs_do_not_panic() {
        let mut s = Scenario::default();
        s.wheel.profile = WheelProfile::Measured { points: vec![[0.5, 0.0], [0.55, 0.001], [0.6, 0.0]] };
        assert!(matches!(contact_search(&s), Err(ChainError::Stage { .. })));
        let extremes = [
            CrossingDesign { angle_n: 4.0, nose_ramp_length: 0.02, nose_chamfer_length: 0.001, cross_slope: 0.0, ..CrossingDesign::default() },
            CrossingDesign { angle_n: 40.0, gauge_corner_radius: 0.002, wing_corner_radius: 0.001, nose_cut_edge_radius: 0.03, wing_rail_raise: -0.005, ..CrossingDesign::default() },
            CrossingDesign { nose_tip_lowering: 0.03, nose_chamfer_depth: 0.04, theoretical_point: 2.0, wing_raise_start: 1.0, ..CrossingDesign::default() },
        ];
        for d in extremes {
            let mut s = Scenario::default();
            s.crossing.geometry = CrossingGeometry::Design(d);
            s.numerics.geometry.x_step = 0.005;
            s.wheel.lateral_offset = 0.01;
            let g = run(&s);
            assert!(g.trajectory_m.iter().all(|v| v.is_finite()));
        }
        let mut s = Scenario::default();
        s.crossing.geometry = CrossingGeometry::Slices(SlicedCrossing { positions: vec![0.0], slices: vec![vec![[0.0, 0.0]; 3]], ..SlicedCrossing::default() });
        assert!(contact_search(&s).is_err());
    }
}
