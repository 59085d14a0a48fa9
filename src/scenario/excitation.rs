//! What excites the track besides the train's weight (`excitation`, issue 25): the discrete source
//! through stages 1–2 (the crossing, or a wheel flat or rail joint: `discrete.rs`) and plain-line random roughness (`roughness`, entered
//! directly into stage 3's linear model, the MOTIV way). Absent = the crossing only.

use crate::error::Issues;
use super::discrete::{DiscreteSource, RailJoint, WheelFlat};
use serde::{Deserialize, Serialize};

/// Most bands a measured roughness spectrum may hold.
pub const MAX_MEASURED_BANDS: usize = 200;

/// The scenario's `excitation`; the default (crossing only) is omitted from the JSON.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Excitation {
    /// Which discrete geometry the wheel meets (`crossing`: the crossing of `crossing`).
    pub discrete: DiscreteSource,
    /// The flat when `discrete = wheel_flat`.
    pub wheel_flat: WheelFlat,
    /// The joint when `discrete = rail_joint`.
    pub rail_joint: RailJoint,
    /// Plain-line random roughness along the whole track (combined wheel + rail); absent = none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roughness: Option<Roughness>,
}

impl Excitation {
    /// Crossing only, as before issue 25 (what `Scenario` leaves out of its JSON).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    pub(crate) fn validate(&self, path: &str, imported_force: bool, issues: &mut Issues) {
        self.validate_discrete(path, imported_force, issues);
        if let Some(r) = &self.roughness {
            r.validate(&format!("{path}.roughness"), issues);
        }
    }
}

/// A plain-line roughness spectrum, per one-third-octave wavelength band (dB re 1 µm).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "spectrum", rename_all = "snake_case", deny_unknown_fields)]
pub enum Roughness {
    /// The ISO 3095:2013 limit (rail) for wavelengths 3.15 mm–0.4 m and, beyond 0.4 m, the
    /// long-wavelength track-irregularity PSD (`long_wavelength`), so that the ground bands are covered.
    Iso3095Limit {
        /// Added to the rail's whole spectrum [dB] (0 = the limit itself).
        #[serde(default)]
        level_offset_db: f64,
        /// Wheel roughness as the same short-wavelength (≤ 0.4 m) spectrum offset by this [dB],
        /// added in energy to the rail's; absent = smooth wheels.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        wheel_offset_db: Option<f64>,
        /// Vertical track irregularity beyond 0.4 m; absent = the German low-disturbance PSD.
        #[serde(default, skip_serializing_if = "LongWavelength::is_default")]
        long_wavelength: LongWavelength,
    },
    /// A measured spectrum (EN 15610 style; `scenario::uploads::read_roughness_csv` reads a CSV):
    /// one-third-octave band levels `levels_db` [dB re 1 µm] at `wavelengths_m` [m], longest first,
    /// linear in log λ between them; beyond the longest, `long_wavelength` as for the ISO limit.
    Measured {
        wavelengths_m: Vec<f64>,
        levels_db: Vec<f64>,
        #[serde(default, skip_serializing_if = "LongWavelength::is_default")]
        long_wavelength: LongWavelength,
    },
    /// A single sinusoidal roughness (for checks): `level_db` re 1 µm rms at `wavelength_m`.
    Tone { wavelength_m: f64, level_db: f64 },
}

/// The vertical track-irregularity PSD S(Ω) = A_v Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²)) [m²/(rad/m)],
/// one-sided in the spatial circular frequency Ω [rad/m] (physics-reference §14.3: the German
/// low-disturbance spectrum). `a_v = 0` switches it off.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LongWavelength {
    /// A_v [m·rad].
    pub a_v: f64,
    /// Ω_c [rad/m].
    pub omega_c: f64,
    /// Ω_r [rad/m].
    pub omega_r: f64,
}

impl Default for LongWavelength {
    /// The German low-disturbance spectrum (physics-reference §14.3).
    fn default() -> Self {
        Self { a_v: 4.032e-7, omega_c: 0.8246, omega_r: 0.0206 }
    }
}

impl LongWavelength {
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// S(Ω) [m²/(rad/m)].
    pub fn psd(&self, omega: f64) -> f64 {
        let (c2, r2, w2) = (self.omega_c * self.omega_c, self.omega_r * self.omega_r, omega * omega);
        self.a_v * c2 / ((w2 + r2) * (w2 + c2))
    }
}

impl Roughness {
    fn validate(&self, path: &str, issues: &mut Issues) {
        let check = |issues: &mut Issues, f: &str, v: f64| super::bounds::check(issues, &format!("{path}.{f}"), v);
        match self {
            Roughness::Iso3095Limit { level_offset_db, wheel_offset_db, long_wavelength } => {
                check(issues, "level_offset_db", *level_offset_db);
                if let Some(w) = wheel_offset_db {
                    check(issues, "wheel_offset_db", *w);
                }
                check(issues, "long_wavelength.a_v", long_wavelength.a_v);
                check(issues, "long_wavelength.omega_c", long_wavelength.omega_c);
                check(issues, "long_wavelength.omega_r", long_wavelength.omega_r);
            }
            Roughness::Measured { wavelengths_m, levels_db, long_wavelength } => {
                let n = wavelengths_m.len();
                if !(2..=MAX_MEASURED_BANDS).contains(&n) {
                    issues.push(&format!("{path}.wavelengths_m"), format!("must hold 2 to {MAX_MEASURED_BANDS} bands (got {n})"));
                } else if levels_db.len() != n {
                    issues.push(&format!("{path}.levels_db"), format!("must hold one level per wavelength ({n}, got {})", levels_db.len()));
                } else {
                    for (i, (l, d)) in wavelengths_m.iter().zip(levels_db).enumerate() {
                        check(issues, &format!("wavelengths_m[{i}]"), *l);
                        check(issues, &format!("levels_db[{i}]"), *d);
                    }
                    if !wavelengths_m.windows(2).all(|w| w[1] < w[0]) {
                        issues.push(&format!("{path}.wavelengths_m"), "must decrease strictly (longest wavelength first)");
                    }
                }
                check(issues, "long_wavelength.a_v", long_wavelength.a_v);
                check(issues, "long_wavelength.omega_c", long_wavelength.omega_c);
                check(issues, "long_wavelength.omega_r", long_wavelength.omega_r);
            }
            Roughness::Tone { wavelength_m, level_db } => {
                check(issues, "wavelength_m", *wavelength_m);
                check(issues, "level_db", *level_db);
            }
        }
    }
}
