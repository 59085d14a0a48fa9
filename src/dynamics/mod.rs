//! Stage 1: the non-linear time-domain vehicle–crossing interaction.
//!
//! Not implemented yet: the chain leaves `contact` out of the results until it is.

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
}
