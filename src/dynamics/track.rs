//! The VI-Rail-like moving track of one wheelset (seed Table 1, physics-reference §7.1): two rail
//! masses on rail pads, a rigid sleeper with heave and roll, ballast springs–dampers either under each
//! rail seat (interpretation B) or at the sleeper centre (A), and a rotational ballast spring–damper.
//!
//! Track DOFs carry no gravity load: their displacements are measured from the track's own-weight
//! equilibrium, which changes no contact force.

use super::linear::{LinearModel, ModelBuilder, Point};
use crate::receptance::series;
use crate::scenario::{BallastPlacement, ElementStiffness, MovingTrack, Track};
use num_complex::Complex64;

/// The moving track with the scenario's track measures (`track.measures`) built in, per wheelset.
///
/// Stage 1 is a time-domain model of Kelvin–Voigt elements, so each changed element is the
/// k + iωc that equals the exact complex stiffness at the frequency it controls: rail pads k(1 + iη)
/// at the rail-on-pad resonance √(k/m_rail); the ballast spring in series with its share of the
/// under-sleeper pad and the under-ballast mat at the track's resonance on that series stiffness,
/// √(n k/(m_sleeper + 2 m_rail)) (n springs). The rotational ballast spring takes the layers' roll
/// stiffness k b²/3 (uniform over the interaction width 2b) in series at the same frequency.
pub fn with_measures(track: &Track) -> MovingTrack {
    let mut t = track.vi_rail.clone();
    if track.measures.is_empty() {
        return t;
    }
    let m = track.measures.per_wheelset(track.motiv.ground_interaction_width, track.moving_length());
    if let Some(p) = m.rail_pad {
        let w = (p.stiffness / t.rail_mass).sqrt();
        (t.pad_stiffness, t.pad_damping) = kelvin_voigt(p.complex(), w);
    }
    if m.under_sleeper_pad.is_some() || m.under_ballast_mat.is_some() {
        let n = match t.ballast_placement {
            BallastPlacement::UnderEachRail => 2.0,
            BallastPlacement::SleeperCentre => 1.0,
        };
        // Each ballast spring carries 1/n of each layer.
        let share = |e: Option<ElementStiffness>, f: f64| e.map(|e| e.complex() * f);
        let layers = |z: Complex64, f: f64| series(series(z, share(m.under_sleeper_pad, f)), share(m.under_ballast_mat, f));
        let real = |e: Option<ElementStiffness>| e.map(|e| Complex64::new(e.stiffness / n, 0.0));
        let k_static = series(series(Complex64::new(t.ballast_stiffness, 0.0), real(m.under_sleeper_pad)), real(m.under_ballast_mat)).re;
        let w = (n * k_static / (t.sleeper_mass + 2.0 * t.rail_mass)).sqrt();
        (t.ballast_stiffness, t.ballast_damping) = kelvin_voigt(layers(Complex64::new(t.ballast_stiffness, w * t.ballast_damping), 1.0 / n), w);
        let b = track.motiv.ground_interaction_width / 2.0;
        let z_rot = Complex64::new(t.ballast_rotational_stiffness, w * t.ballast_rotational_damping);
        (t.ballast_rotational_stiffness, t.ballast_rotational_damping) = kelvin_voigt(layers(z_rot, b * b / 3.0), w);
    }
    t
}

/// The spring k [N/m] and damper c [N s/m] whose k + iωc is `z` at ω [rad/s].
fn kelvin_voigt(z: Complex64, omega: f64) -> (f64, f64) {
    (z.re, z.im / omega)
}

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
    for (rail, seat) in [r1, r2].into_iter().zip(seats.iter()) {
        b.spring(Point::dof(rail), Some(seat.clone()), t.pad_stiffness, t.pad_damping);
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

    /// The measures' elements equal the exact complex series stiffness at their matching frequency,
    /// and no measure leaves the track as it is.
    #[test]
    fn measures_become_kelvin_voigt_elements_exact_at_their_frequency() {
        use crate::scenario::{ResilientElement, ResilientMat, TrackMeasures};
        let mut track = Track::default();
        assert_eq!(with_measures(&track), track.vi_rail);
        track.measures = TrackMeasures {
            under_sleeper_pad: Some(ResilientElement { stiffness_n_per_m: 60e6, loss_factor: 0.15 }),
            under_ballast_mat: Some(ResilientMat { stiffness_n_per_m3: 0.05e9, loss_factor: 0.2 }),
            rail_pad: Some(ResilientElement { stiffness_n_per_m: 90e6, loss_factor: 0.25 }),
            sleeper_spacing: 0.6,
        };
        let t = with_measures(&track);
        let v = &track.vi_rail;
        // Per wheelset (L = 1 m): pad 150 MN/m per rail; USP 100, mat 160 MN/m per track, halved per spring.
        let kp = 90e6 / 0.6;
        let wp = (kp / v.rail_mass).sqrt();
        assert!((t.pad_stiffness - kp).abs() < 1e-6 * kp && (t.pad_damping * wp - 0.25 * kp).abs() < 1e-6 * kp);
        let zu = Complex64::new(50e6, 50e6 * 0.15);
        let zm = Complex64::new(80e6, 80e6 * 0.2);
        let ks = 1.0 / (1.0 / v.ballast_stiffness + 1.0 / 50e6 + 1.0 / 80e6);
        let w = (2.0 * ks / (v.sleeper_mass + 2.0 * v.rail_mass)).sqrt();
        let z = 1.0 / (1.0 / Complex64::new(v.ballast_stiffness, w * v.ballast_damping) + 1.0 / zu + 1.0 / zm);
        assert!((Complex64::new(t.ballast_stiffness, w * t.ballast_damping) - z).norm() < 1e-9 * z.norm());
    }

    #[test]
    fn high_frequency_is_the_rail_mass() {
        let t = MovingTrack::default();
        let m = TrackModel::new(&t, 0.75);
        let w = 2.0 * PI * 5000.0;
        let h = m.model.receptance(&m.rail_points(), w).unwrap();
        assert!((h[(0, 0)].re * (-w * w * t.rail_mass) - 1.0).abs() < 0.01);
    }
}
