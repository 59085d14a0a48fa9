//! Signal processing with the scaling written down once (see the crate docs): FFT helpers over
//! rustfft, IEC 61260-1 one-third-octave bands, band energies and levels.

pub mod bands;
pub mod cis;
pub mod fft;
pub mod levels;

pub use bands::{third_octave_bands, Band};
pub use cis::cis;
pub use fft::{spectrum, Spectrum};
pub use levels::{band_energy, band_energy_sampled, energy_sum_db, level_db, FORCE_REFERENCE, ROUGHNESS_REFERENCE};
