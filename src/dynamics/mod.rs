//! Stage 1: the non-linear time-domain vehicle–crossing interaction.
//!
//! The linear building blocks shared with stage 2 are here: [`linear`] (named-DOF models),
//! [`vehicle`] (the 17/14-DOF vertical vehicle and its contact receptance), [`track`] (the moving
//! track of seed Table 1) and [`hertz`] (the contact law). The time-domain model follows.

pub mod hertz;
pub mod linear;
pub mod track;
pub mod vehicle;

pub use vehicle::{vehicle_receptance, VehicleModel};

use serde::{Deserialize, Serialize};

/// Output of stage 1 (Results key `contact`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactOutput {
    /// Time [s].
    pub t_s: Vec<f64>,
    /// Wheel position along x at each time [m].
    pub x_m: Vec<f64>,
    /// Total vertical contact force on rail 1 (crossing) and rail 2 (plain) [N]: 2 × N.
    pub force_n: [Vec<f64>; 2],
    /// Static wheel load P0 [N].
    pub static_wheel_load_n: f64,
    /// Hertz constant C_H used for the linearisation [N/m^1.5].
    pub hertz_constant: f64,
    /// Linearised contact stiffness k_H = 1.5 C_H^(2/3) P0^(1/3) [N/m].
    pub linear_stiffness_n_per_m: f64,
    /// Peak force on rail 1 [N].
    pub peak_force_n: f64,
    /// Intervals [t_start, t_end] [s] where a wheel lost contact with its rail.
    pub loss_of_contact: Vec<[f64; 2]>,
    /// The rail (1 or 2) of each loss-of-contact interval.
    #[serde(default)]
    pub loss_of_contact_rail: Vec<u8>,
    /// Names of the rail-1 contacts of the leading wheelset ("wing", "nose").
    #[serde(default)]
    pub contact_names: Vec<String>,
    /// Force of each rail-1 contact [N], in the order of `contact_names`.
    #[serde(default)]
    pub contact_force_n: Vec<Vec<f64>>,
    /// Displacement of the leading wheel's rail-1 contact point from its static position, down
    /// positive [m] (the dynamic wheel trajectory).
    #[serde(default)]
    pub wheel_displacement_m: Vec<f64>,
    /// Static contact forces of the leading wheelset at the start [N]: [rail 1, rail 2].
    #[serde(default)]
    pub static_contact_force_n: [f64; 2],
    /// Integration time step [s].
    #[serde(default)]
    pub time_step_s: f64,
    /// Highest natural frequency used to choose the step [Hz].
    #[serde(default)]
    pub highest_frequency_hz: f64,
    /// Numerical caveats for Results `warnings`.
    #[serde(default)]
    pub warnings: Vec<String>,
}

