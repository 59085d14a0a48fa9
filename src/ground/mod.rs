//! Stage 3: track on a layered elastic halfspace, moving vehicle, quasi-static and dynamic loads.
//!
//! Not implemented yet: the chain leaves `ground` out of the results until it is.

pub mod energy;
pub mod grid;
pub mod layered;
pub mod probes;
pub mod strip;
pub mod track;
pub mod transfer;
pub mod vehicle;

use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// Ground vibration at the receiver (Results key `ground`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct GroundOutput {
    /// Receiver distance from the track centre line [m].
    pub distance_m: f64,
    /// One-third-octave band centres (exact) [Hz].
    pub band_hz: Vec<f64>,
    /// Total vertical velocity level per band [dB re `reference_m_per_s`].
    pub total_db: Vec<f64>,
    /// Quasi-static part [dB].
    pub quasi_static_db: Vec<f64>,
    /// Dynamic part [dB].
    pub dynamic_db: Vec<f64>,
    /// Level reference [m/s].
    pub reference_m_per_s: f64,
    /// Averaging time of the levels [s].
    pub averaging_time_s: f64,
    /// Rail-to-receiver transfer: frequencies [Hz] and vertical displacement per unit rail force [m/N].
    pub transfer: Transfer,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Transfer {
    pub f_hz: Vec<f64>,
    pub displacement_m_per_n: Vec<Complex64>,
}
