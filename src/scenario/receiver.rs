//! Where and how the ground vibration is evaluated.

use crate::error::Issues;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Receiver {
    /// Distance of the receiver from the track centre line, on the ground surface [m].
    pub distance: f64,
    /// Position of the receiver along the track relative to the crossing's theoretical point [m].
    pub along_track: f64,
    /// Reference velocity for levels.
    pub velocity_reference: VelocityReference,
    /// Averaging time of band levels [s]; `null` for the passage time (train length + 2 × distance) / speed.
    pub averaging_time: Option<f64>,
    /// Which side of the track the receiver is on: the dynamic force acts on the crossing rail, so
    /// the two sides differ (the track's roll adds on one side and subtracts on the other).
    pub side: ReceiverSide,
    /// A building at the receiver (issue 22); absent or `null`: the free field. Left out of the JSON
    /// when absent, so that scenarios without one read as before.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub building: Option<super::building::Building>,
}

/// The side of the track a receiver is on (rail 1 is the crossing rail, at y = +l).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReceiverSide {
    /// The side of the crossing rail (wing rail and nose), y = +distance.
    #[default]
    CrossingRail,
    /// The side of the plain rail opposite, y = −distance.
    PlainRail,
}

impl ReceiverSide {
    /// Signed distance from the track centre line [m]: positive on the crossing-rail side.
    pub fn signed(self, distance: f64) -> f64 {
        match self {
            ReceiverSide::CrossingRail => distance,
            ReceiverSide::PlainRail => -distance,
        }
    }

    /// The side of a signed distance y (y ≥ 0: the crossing-rail side).
    pub fn of(y: f64) -> Self {
        if y < 0.0 {
            ReceiverSide::PlainRail
        } else {
            ReceiverSide::CrossingRail
        }
    }

    /// In words, for results and plots.
    pub fn label(self) -> &'static str {
        match self {
            ReceiverSide::CrossingRail => "crossing-rail side",
            ReceiverSide::PlainRail => "plain-rail side",
        }
    }
}

impl Default for Receiver {
    fn default() -> Self {
        Self { distance: 16.0, along_track: 0.0, velocity_reference: VelocityReference::Iso, averaging_time: None, side: ReceiverSide::CrossingRail, building: None }
    }
}

/// Velocity level references (physics-reference §8.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VelocityReference {
    /// 1e-9 m/s (ISO 1683), the European research convention.
    Iso,
    /// 5e-8 m/s (DIN 45669 practice).
    Din,
    /// 1 µin/s = 2.54e-8 m/s (US FTA "VdB").
    Vdb,
}

impl VelocityReference {
    /// The reference velocity [m/s].
    pub fn value(self) -> f64 {
        match self {
            VelocityReference::Iso => 1e-9,
            VelocityReference::Din => 5e-8,
            VelocityReference::Vdb => 2.54e-8,
        }
    }

    /// Axis label fragment, e.g. "dB re 1e-9 m/s".
    pub fn label(self) -> &'static str {
        match self {
            VelocityReference::Iso => "dB re 1e-9 m/s",
            VelocityReference::Din => "dB re 5e-8 m/s",
            VelocityReference::Vdb => "VdB re 1 µin/s",
        }
    }
}

impl Receiver {
    pub(crate) fn validate(&self, path: &str, issues: &mut Issues) {
        super::bounds::check(issues, &format!("{path}.distance"), self.distance);
        super::bounds::check(issues, &format!("{path}.along_track"), self.along_track);
        if let Some(t) = self.averaging_time {
            super::bounds::check(issues, &format!("{path}.averaging_time"), t);
        }
        if let Some(b) = &self.building {
            b.validate(&format!("{path}.building"), issues);
        }
    }
}
