//! Stage 2: receptances of the linear twin of stage 1 and the equivalent roughness (seed eq. 1–3).
//!
//! Not implemented yet: the chain leaves `receptance` and `roughness` out of the results until it is.

use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// A 2×2 complex matrix over the two contacts (rail 1, rail 2).
pub type Matrix2 = [[Complex64; 2]; 2];

/// Receptances at the two contacts of one wheelset (Results key `receptance`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ReceptanceOutput {
    /// Frequency [Hz].
    pub f_hz: Vec<f64>,
    /// Rail receptance R_R [m/N].
    pub rail: Vec<Matrix2>,
    /// Wheel receptance R_W [m/N].
    pub wheel: Vec<Matrix2>,
    /// Contact receptance R_C = diag(1/k_H) [m/N].
    pub contact: Vec<Matrix2>,
    /// F0 = [R_R + R_W + R_C]^-1 u0 for u0 = [1, 0] (eq. 1) [N/m].
    pub unit_roughness_force_n_per_m: Vec<[Complex64; 2]>,
}

/// Equivalent roughness on rail 1 (Results key `roughness`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RoughnessOutput {
    /// Frequency [Hz].
    pub f_hz: Vec<f64>,
    /// u1(f) = F_N,1 / F_0,1 (eq. 3) [m s] (continuous-transform scaling, see the crate docs).
    pub u1_m: Vec<Complex64>,
    /// One-third-octave wavelength band centres [m].
    pub band_wavelength_m: Vec<f64>,
    /// Band levels [dB re 1 µm].
    pub band_level_db_re_1um: Vec<f64>,
}
