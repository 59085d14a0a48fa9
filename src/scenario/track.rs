//! The track, with both columns of the seed's Table 1: the VI-Rail-like moving (lumped) subsystem of
//! stage 1 and the continuous MOTIV-like track of stage 3.

use super::measures::TrackMeasures;
use crate::error::Issues;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Track {
    /// Lumped track moving with each wheelset (stage 1 and its linear twin in stage 2).
    pub vi_rail: MovingTrack,
    /// Continuous track on the layered ground (stage 3).
    pub motiv: ContinuousTrack,
    /// Track measures in both models (under-sleeper pads, under-ballast mat, other rail pads);
    /// absent = none.
    #[serde(skip_serializing_if = "TrackMeasures::is_empty")]
    pub measures: TrackMeasures,
}

/// Where the ballast springs of the moving track act (the seed's Table 1 does not say;
/// physics-reference §7.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BallastPlacement {
    /// One vertical ballast spring–damper under each rail seat (interpretation B, recommended).
    UnderEachRail,
    /// A single vertical spring–damper at the sleeper centre (interpretation A).
    SleeperCentre,
}

/// VI-Rail column of Table 1: lumped masses and springs per wheelset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MovingTrack {
    /// Rail mass per rail [kg].
    pub rail_mass: f64,
    /// Rail pad vertical stiffness per rail [N/m].
    pub pad_stiffness: f64,
    /// Rail pad vertical damping per rail [N s/m].
    pub pad_damping: f64,
    /// Rail pad lateral stiffness per rail [N/m] (not used by the vertical model).
    pub pad_lateral_stiffness: f64,
    /// Rail pad lateral damping per rail [N s/m] (not used by the vertical model).
    pub pad_lateral_damping: f64,
    /// Sleeper mass [kg].
    pub sleeper_mass: f64,
    /// Sleeper roll ("pitching" in Table 1) moment of inertia [kg m²].
    pub sleeper_roll_inertia: f64,
    /// Ballast vertical stiffness [N/m] (per spring, see `ballast_placement`).
    pub ballast_stiffness: f64,
    /// Ballast vertical damping [N s/m] (per spring).
    pub ballast_damping: f64,
    /// Ballast lateral stiffness [N/m] (not used by the vertical model).
    pub ballast_lateral_stiffness: f64,
    /// Ballast lateral damping [N s/m] (not used by the vertical model).
    pub ballast_lateral_damping: f64,
    /// Ballast rotational stiffness [N m/rad].
    pub ballast_rotational_stiffness: f64,
    /// Ballast rotational damping [N m s/rad].
    pub ballast_rotational_damping: f64,
    pub ballast_placement: BallastPlacement,
    /// A resilient baseplate under each rail (set only by `Track::moving_with_measures` from
    /// `track.measures.resilient_baseplate`; then `pad_*` is its upper pad).
    #[serde(skip)]
    pub baseplate: Option<MovingBaseplate>,
}

/// A baseplate of the moving track, per rail: its mass [kg] and lower pad [N/m, N s/m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingBaseplate {
    pub mass: f64,
    pub lower_stiffness: f64,
    pub lower_damping: f64,
}

impl Default for MovingTrack {
    fn default() -> Self {
        Self {
            rail_mass: 195.0,
            pad_stiffness: 530e6,
            pad_damping: 350e3,
            pad_lateral_stiffness: 430e6,
            pad_lateral_damping: 240e3,
            sleeper_mass: 1200.0,
            sleeper_roll_inertia: 200.0,
            ballast_stiffness: 390e6,
            ballast_damping: 480e3,
            ballast_lateral_stiffness: 37e6,
            ballast_lateral_damping: 480e3,
            ballast_rotational_stiffness: 10e6,
            ballast_rotational_damping: 10e3,
            ballast_placement: BallastPlacement::UnderEachRail,
            baseplate: None,
        }
    }
}

/// How the track–ground strip couples to the ground (physics-reference §3.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GroundCoupling {
    /// Displacement matched on the track centre line (Sheng et al. 1999).
    Centreline,
    /// Displacement averaged over the strip width (Galerkin, energy-consistent).
    WidthAveraged,
}

/// MOTIV column of Table 1: a longitudinally invariant track, per unit length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ContinuousTrack {
    /// Rail bending stiffness per rail [N m²].
    pub rail_bending_stiffness: f64,
    /// Rail mass per unit length per rail [kg/m].
    pub rail_mass: f64,
    /// Rail pad stiffness per rail per unit length [N/m²].
    pub pad_stiffness: f64,
    /// Rail pad damping per rail per unit length [N s/m²].
    pub pad_damping: f64,
    /// Sleeper mass per unit length of track (the whole sleeper, both rails) [kg/m].
    pub sleeper_mass: f64,
    /// Sleeper roll inertia per unit length of track (Table 1's "pitching", kg m) [kg m²/m].
    pub sleeper_roll_inertia: f64,
    /// Ballast mass per unit length of track [kg/m] (a consistent-mass bar; 0 makes it a spring).
    pub ballast_mass: f64,
    /// Ballast vertical stiffness per unit length of track, shared by both rails (Sheng's k_b;
    /// 490 MN/m² per rail for Table 1's 980) [N/m²].
    pub ballast_stiffness: f64,
    /// Ballast vertical damping per unit length of track [N s/m²].
    pub ballast_damping: f64,
    /// Ballast roll stiffness per unit length [N m/rad per m]; `null` for a uniform ballast over the
    /// ground interaction width, k_b b²/3 with b = width/2. Its damping follows c_b/k_b.
    pub ballast_roll_stiffness: Option<f64>,
    /// Width of the ballast–ground interface [m].
    pub ground_interaction_width: f64,
    /// Lateral semi-spacing of the rails [m].
    pub rail_semi_spacing: f64,
    pub ground_coupling: GroundCoupling,
}

impl Default for ContinuousTrack {
    fn default() -> Self {
        Self {
            rail_bending_stiffness: 1.5e6,
            rail_mass: 195.0,
            pad_stiffness: 530e6,
            pad_damping: 350e3,
            sleeper_mass: 1200.0,
            sleeper_roll_inertia: 200.0,
            ballast_mass: 0.0,
            ballast_stiffness: 980e6,
            ballast_damping: 480e3,
            ballast_roll_stiffness: None,
            ground_interaction_width: 3.2,
            rail_semi_spacing: 0.75,
            ground_coupling: GroundCoupling::Centreline,
        }
    }
}

impl Track {
    pub(crate) fn validate(&self, path: &str, issues: &mut Issues) {
        // Bounds: physical (light rail to heavy haul, soft to stiff pads and ballast, with margins)
        // and numerical (every stage stays finite at their corners; tests/property.rs runs them).
        let v = &self.vi_rail;
        let p = |f: &str| format!("{path}.vi_rail.{f}");
        for (name, value) in [
            ("rail_mass", v.rail_mass),
            ("pad_stiffness", v.pad_stiffness),
            ("pad_damping", v.pad_damping),
            ("pad_lateral_stiffness", v.pad_lateral_stiffness),
            ("pad_lateral_damping", v.pad_lateral_damping),
            ("sleeper_mass", v.sleeper_mass),
            ("sleeper_roll_inertia", v.sleeper_roll_inertia),
            ("ballast_stiffness", v.ballast_stiffness),
            ("ballast_damping", v.ballast_damping),
            ("ballast_lateral_stiffness", v.ballast_lateral_stiffness),
            ("ballast_lateral_damping", v.ballast_lateral_damping),
            ("ballast_rotational_stiffness", v.ballast_rotational_stiffness),
            ("ballast_rotational_damping", v.ballast_rotational_damping),
        ] {
            super::bounds::check(issues, &p(name), value);
        }
        let m = &self.motiv;
        let p = |f: &str| format!("{path}.motiv.{f}");
        for (name, value) in [
            ("rail_bending_stiffness", m.rail_bending_stiffness),
            ("rail_mass", m.rail_mass),
            ("pad_stiffness", m.pad_stiffness),
            ("pad_damping", m.pad_damping),
            ("sleeper_mass", m.sleeper_mass),
            ("sleeper_roll_inertia", m.sleeper_roll_inertia),
            ("ballast_mass", m.ballast_mass),
            ("ballast_stiffness", m.ballast_stiffness),
            ("ballast_damping", m.ballast_damping),
        ] {
            super::bounds::check(issues, &p(name), value);
        }
        if let Some(k) = m.ballast_roll_stiffness {
            super::bounds::check(issues, &p("ballast_roll_stiffness"), k);
        }
        super::bounds::check(issues, &p("ground_interaction_width"), m.ground_interaction_width);
        super::bounds::check(issues, &p("rail_semi_spacing"), m.rail_semi_spacing);
        self.measures.validate(&format!("{path}.measures"), issues);
    }

    /// The length of track [m] the moving track's sleeper mass stands for (per-length measures ×
    /// this = per wheelset): vi_rail.sleeper_mass / motiv.sleeper_mass.
    pub fn moving_length(&self) -> f64 {
        self.vi_rail.sleeper_mass / self.motiv.sleeper_mass
    }
}
