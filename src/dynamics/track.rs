//! The VI-Rail-like moving track of one wheelset (seed Table 1, physics-reference §7.1): two rail
//! masses on rail pads, a rigid sleeper with heave and roll, ballast springs–dampers either under each
//! rail seat (interpretation B) or at the sleeper centre (A), and a rotational ballast spring–damper.
//!
//! Track DOFs carry no gravity load: their displacements are measured from the track's own-weight
//! equilibrium, which changes no contact force.

use super::linear::{LinearModel, ModelBuilder, Point};
use crate::scenario::{BallastPlacement, MovingTrack};

/// Indices of one moving track inside a [`ModelBuilder`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TrackLayout {
    /// Rail 1 (crossing rail) and rail 2 masses.
    pub rails: [usize; 2],
    pub sleeper_heave: usize,
    /// Sleeper roll, positive when the rail-1 seat goes down.
    pub sleeper_roll: usize,
}

/// Adds a moving track to `b`, its rail seats at y = ±`semi_spacing` [m]; `prefix` names the DOFs.
pub fn add_track(b: &mut ModelBuilder, t: &MovingTrack, semi_spacing: f64, prefix: &str) -> TrackLayout {
    let r1 = b.dof(format!("{prefix}rail1"), t.rail_mass, 0.0);
    let r2 = b.dof(format!("{prefix}rail2"), t.rail_mass, 0.0);
    let zs = b.dof(format!("{prefix}sleeper.heave"), t.sleeper_mass, 0.0);
    let rs = b.dof(format!("{prefix}sleeper.roll"), t.sleeper_roll_inertia, 0.0);
    let seats = [Point::dof(zs).with(rs, semi_spacing), Point::dof(zs).with(rs, -semi_spacing)];
    for (i, (rail, seat)) in [r1, r2].into_iter().zip(seats.iter()).enumerate() {
        match t.baseplate {
            None => b.spring(Point::dof(rail), Some(seat.clone()), t.pad_stiffness, t.pad_damping),
            Some(p) => {
                // rail – upper pad (pad_*) – baseplate – lower pad – seat.
                let plate = b.dof(format!("{prefix}baseplate{}", i + 1), p.mass, 0.0);
                b.spring(Point::dof(rail), Some(Point::dof(plate)), t.pad_stiffness, t.pad_damping);
                b.spring(Point::dof(plate), Some(seat.clone()), p.lower_stiffness, p.lower_damping);
            }
        }
    }
    match t.ballast_placement {
        BallastPlacement::UnderEachRail => {
            for seat in seats {
                b.spring(seat, None, t.ballast_stiffness, t.ballast_damping);
            }
        }
        BallastPlacement::SleeperCentre => b.spring(Point::dof(zs), None, t.ballast_stiffness, t.ballast_damping),
    }
    b.spring(Point::dof(rs), None, t.ballast_rotational_stiffness, t.ballast_rotational_damping);
    TrackLayout { rails: [r1, r2], sleeper_heave: zs, sleeper_roll: rs }
}

/// One moving track on its own, with its two rail points.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackModel {
    pub model: LinearModel,
    pub layout: TrackLayout,
}

impl TrackModel {
    pub fn new(t: &MovingTrack, semi_spacing: f64) -> Self {
        let mut b = ModelBuilder::default();
        let layout = add_track(&mut b, t, semi_spacing, "");
        Self { model: b.build(), layout }
    }

    /// The rail points [rail 1, rail 2].
    pub fn rail_points(&self) -> [Point; 2] {
        self.layout.rails.map(Point::dof)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn high_frequency_is_the_rail_mass() {
        let t = MovingTrack::default();
        let m = TrackModel::new(&t, 0.75);
        let w = 2.0 * PI * 5000.0;
        let h = m.model.receptance(&m.rail_points(), w).unwrap();
        assert!((h[(0, 0)].re * (-w * w * t.rail_mass) - 1.0).abs() < 0.01);
    }
}
