//! E DIN 45672-3:2023-02 (draft) Annex A building transfer tables and the Clause 7 assessment
//! quantities from band levels (Table 2, Formulas (9)–(12)).
//!
//! Provenance: the draft's tables as transcribed in the phonometry project, repository
//! jmrplens/phonometry, file src/phonometry/vibration/immission/railway_prediction.py, commit
//! 97ae9850d66c75fe56e72fa1600f273f65f09d48 (constants GROUND_TO_FLOOR_DB, GROUND_TO_FOUNDATION_DB,
//! FOUNDATION_TO_FLOOR_RATIOS, FOUNDATION_TO_FLOOR_DB, KB_WEIGHTING_TABLE_DB); transcribed by hand
//! for crossvib, values unchanged, the tables' means only (the deviations are left out).

use crate::interp::bracket;
use crate::scenario::building::{din_floor_column, DIN_FLOOR_COLUMNS_HZ};
use crate::scenario::{FloorKind, Foundation};

/// Nominal one-third-octave centres of the prediction, 4–250 Hz (19 bands).
pub const BANDS_HZ: [f64; 19] = [4.0, 5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0, 100.0, 125.0, 160.0, 200.0, 250.0];

/// Tables A.1 (concrete) and A.2 (timber): ΔL_v,DB ground → floor [dB], one row per floor natural
/// frequency of [`DIN_FLOOR_COLUMNS_HZ`], along [`BANDS_HZ`].
pub const GROUND_TO_FLOOR_CONCRETE: [[f64; 19]; 11] = [
    [-0.51, 1.42, 6.88, 15.0, 5.87, 0.17, -1.26, -0.96, -2.58, -3.5, -3.47, -4.78, -5.0, -5.0, -5.0, -5.0, -5.0, -5.0, -5.0],
    [-1.34, -0.51, 1.42, 6.88, 15.0, 5.87, 0.17, -1.26, -0.96, -2.58, -3.5, -3.47, -4.78, -5.0, -5.0, -5.0, -5.0, -5.0, -5.0],
    [-1.48, -1.34, -0.51, 1.42, 6.88, 15.0, 5.87, 0.17, -1.26, -0.96, -2.58, -3.5, -3.47, -4.78, -5.0, -5.0, -5.0, -5.0, -5.0],
    [-1.38, -1.48, -1.34, -0.51, 1.42, 6.88, 15.0, 5.87, 0.17, -1.26, -0.96, -2.58, -3.5, -3.47, -4.78, -5.0, -5.0, -5.0, -5.0],
    [-1.41, -1.21, -1.3, -1.17, -0.44, 1.24, 6.02, 13.12, 5.13, 0.15, -1.1, -0.84, -2.26, -3.06, -3.47, -4.78, -5.0, -5.0, -5.0],
    [-1.3, -1.21, -1.04, -1.11, -1.0, -0.38, 1.07, 5.17, 11.26, 4.4, 0.13, -0.95, -0.72, -1.94, -2.26, -3.06, -3.47, -4.78, -5.0],
    [-1.25, -1.09, -1.02, -0.87, -0.94, -0.85, -0.32, 0.9, 4.36, 9.5, 3.72, 0.11, -0.8, -0.72, -1.94, -2.26, -3.06, -3.47, -4.78],
    [-1.22, -1.25, -1.09, -1.02, -0.87, -0.94, -0.85, -0.32, 0.9, 4.36, 9.5, 3.72, 0.11, -0.8, -0.72, -1.94, -2.26, -3.06, -3.47],
    [-1.63, -1.22, -1.25, -1.09, -1.02, -0.87, -0.94, -0.85, -0.32, 0.9, 4.36, 9.5, 3.72, 0.11, -0.8, -0.72, -1.94, -2.26, -3.06],
    [-2.0, -1.63, -1.22, -1.25, -1.09, -1.02, -0.87, -0.94, -0.85, -0.32, 0.9, 4.36, 9.5, 3.72, 0.11, -0.8, -0.72, -1.94, -2.26],
    [-2.5, -2.0, -1.63, -1.22, -1.25, -1.09, -1.02, -0.87, -0.94, -0.85, -0.32, 0.9, 4.36, 9.5, 3.72, 0.11, -0.8, -0.72, -1.94],
];

/// Table A.2 (timber floors), as [`GROUND_TO_FLOOR_CONCRETE`].
pub const GROUND_TO_FLOOR_TIMBER: [[f64; 19]; 11] = [
    [5.14, 7.55, 12.59, 20.0, 10.64, 4.36, 0.41, -2.25, -3.78, -4.6, -4.94, -5.0, -5.0, -5.0, -5.0, -5.0, -5.0, -5.0, -5.0],
    [3.77, 5.14, 7.55, 12.59, 20.0, 10.64, 4.36, 0.41, -2.25, -3.78, -4.6, -4.94, -5.0, -5.0, -5.0, -5.0, -5.0, -5.0, -5.0],
    [2.19, 3.39, 4.62, 6.79, 11.33, 18.0, 9.57, 3.92, 0.37, -2.03, -3.4, -4.14, -4.44, -4.51, -4.6, -4.94, -5.0, -5.0, -5.0],
    [0.99, 1.95, 3.01, 4.11, 6.03, 10.07, 16.0, 8.51, 3.49, 0.33, -1.8, -3.02, -3.67, -3.95, -4.14, -4.44, -4.51, -4.6, -4.94],
    [-0.18, 0.87, 1.71, 2.64, 3.6, 5.28, 8.81, 14.0, 7.45, 3.05, 0.29, -1.58, -2.65, -3.22, -3.67, -3.95, -4.14, -4.44, -4.51],
    [-0.49, -0.16, 0.74, 1.46, 2.26, 3.08, 4.53, 7.55, 12.0, 6.38, 2.61, 0.24, -1.35, -2.27, -2.65, -3.22, -3.67, -3.95, -4.14],
    [-0.49, -0.41, -0.13, 0.62, 1.22, 1.88, 2.57, 3.77, 6.29, 10.0, 5.32, 2.18, 0.2, -1.13, -1.35, -2.27, -2.65, -3.22, -3.67],
    [-0.24, -0.49, -0.41, -0.13, 0.62, 1.22, 1.88, 2.57, 3.77, 6.29, 10.0, 5.32, 2.18, 0.2, -1.13, -1.35, -2.27, -2.65, -3.22],
    [-0.26, -0.24, -0.49, -0.41, -0.13, 0.62, 1.22, 1.88, 2.57, 3.77, 6.29, 10.0, 5.32, 2.18, 0.2, -1.13, -1.35, -2.27, -2.65],
    [-0.5, -0.26, -0.24, -0.49, -0.41, -0.13, 0.62, 1.22, 1.88, 2.57, 3.77, 6.29, 10.0, 5.32, 2.18, 0.2, -1.13, -1.35, -2.27],
    [-0.7, -0.5, -0.26, -0.24, -0.49, -0.41, -0.13, 0.62, 1.22, 1.88, 2.57, 3.77, 6.29, 10.0, 5.32, 2.18, 0.2, -1.13, -1.35],
];

/// Tables A.3 (basement) and A.4 (ground floor), means: ΔL_v,FB ground → foundation [dB] along the
/// 14 bands 4–80 Hz of [`BANDS_HZ`]. The tables stop at 80 Hz; above it no foundation step is taken
/// (0 dB), as phonometry's note on padding says.
pub const GROUND_TO_FOUNDATION_BASEMENT: [f64; 14] = [-4.0, -3.5, -3.6, -4.2, -4.2, -3.8, -4.6, -6.0, -8.2, -9.3, -7.4, -5.1, -4.4, -4.2];
pub const GROUND_TO_FOUNDATION_GROUND_FLOOR: [f64; 14] = [-3.2, -3.0, -3.9, -3.0, -2.2, -1.9, -3.1, -4.2, -5.8, -6.4, -5.7, -4.9, -5.3, -4.7];

/// The ratios f/f_e of Tables A.5 and A.6.
pub const FOUNDATION_TO_FLOOR_RATIOS: [f64; 23] =
    [0.05, 0.063, 0.08, 0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0];

/// Tables A.5 (concrete) and A.6 (timber), means: ΔL_v,DF foundation → floor [dB] against
/// [`FOUNDATION_TO_FLOOR_RATIOS`]; NaN where the table prints no value.
pub const FOUNDATION_TO_FLOOR_CONCRETE: [f64; 23] =
    [0.29, 0.93, 0.72, 1.09, 0.98, 1.62, 1.6, 2.06, 2.52, 3.26, 4.19, 6.35, 9.94, 17.26, 9.85, 4.41, 3.27, 3.25, 1.42, 3.89, 2.83, f64::NAN, f64::NAN];
// 3.14 is the table's value, not π.
#[allow(clippy::approx_constant)]
pub const FOUNDATION_TO_FLOOR_TIMBER: [f64; 23] = [
    f64::NAN, f64::NAN, f64::NAN, f64::NAN, 3.14, 3.06, 2.19, 4.87, 6.55, 7.74, 8.29, 10.47, 17.4, 21.93, 14.81, 11.54, 9.54, 5.4, 3.55, 3.24, 3.01, 3.35, 1.85,
];

/// Table 2: the KB weighting as third-octave corrections 10 lg(1/(1 + (5.6 Hz/f)²)) rounded to 0.1 dB,
/// at the nominal centres 4–80 Hz (computed, not transcribed; the check compares it with the table).
pub fn kb_correction_db(nominal_hz: f64) -> f64 {
    let exact = 10.0 * (1.0 / (1.0 + (5.6 / nominal_hz).powi(2))).log10();
    (exact * 10.0).round() / 10.0
}

/// The index in [`BANDS_HZ`] of a band's nominal centre (within a twelfth of an octave).
pub fn band_index(nominal_hz: f64) -> Option<usize> {
    let tol = 2f64.powf(1.0 / 12.0);
    BANDS_HZ.iter().position(|&c| nominal_hz / c < tol && c / nominal_hz < tol)
}

/// ΔL_v,DB ground → floor (Tables A.1/A.2) at a band [dB]; bands outside 4–250 Hz take the nearest
/// end's value; `None` when f_e has no column.
pub fn ground_to_floor_db(floor: FloorKind, fe_hz: f64, nominal_hz: f64) -> Option<f64> {
    let col = din_floor_column(fe_hz)?;
    let row = match floor {
        FloorKind::Concrete => &GROUND_TO_FLOOR_CONCRETE[col],
        FloorKind::Timber => &GROUND_TO_FLOOR_TIMBER[col],
    };
    Some(row[clamped_band(nominal_hz)])
}

/// ΔL_v,FB ground → foundation (Tables A.3/A.4) at a band [dB]: 0 above 80 Hz, the 4 Hz value below
/// 4 Hz. Piles have no table (validation refuses them with this method): 0.
pub fn ground_to_foundation_db(foundation: Foundation, nominal_hz: f64) -> f64 {
    let table = match foundation {
        Foundation::Basement => &GROUND_TO_FOUNDATION_BASEMENT,
        Foundation::GroundFloor => &GROUND_TO_FOUNDATION_GROUND_FLOOR,
        Foundation::Piles => return 0.0,
    };
    table.get(clamped_band(nominal_hz)).copied().unwrap_or(0.0)
}

/// ΔL_v,DF foundation → floor (Tables A.5/A.6) at f/f_e [dB], interpolated linearly in dB over
/// log10 of the ratio (as phonometry reads the tables); a ratio beyond the printed values takes the
/// nearest printed one.
pub fn foundation_to_floor_db(floor: FloorKind, ratio: f64) -> f64 {
    let table = match floor {
        FloorKind::Concrete => &FOUNDATION_TO_FLOOR_CONCRETE,
        FloorKind::Timber => &FOUNDATION_TO_FLOOR_TIMBER,
    };
    let (x, y): (Vec<f64>, Vec<f64>) = FOUNDATION_TO_FLOOR_RATIOS.iter().zip(table).filter(|(_, v)| v.is_finite()).map(|(r, v)| (r.log10(), *v)).unzip();
    bracket(&x, ratio.log10()).held(&y).unwrap_or(0.0)
}

fn clamped_band(nominal_hz: f64) -> usize {
    band_index(nominal_hz).unwrap_or(if nominal_hz < BANDS_HZ[0] { 0 } else { BANDS_HZ.len() - 1 })
}

/// Clause 7 from floor band levels: the KB-weighted energy sum over 4–80 Hz (Formula (8) with
/// Table 2), KB_FTm = c_T1 · v0 · 10^(L/20) with c_T1 = 1, v0 = 5·10⁻⁵ mm/s (Formula (9)),
/// KB_Fmax = 1.5 KB_FTm (Formula (10)), peak velocity = 3 KB_Fmax [mm/s] (Formula (12)).
/// `levels_re_5e8` are band levels in dB re 5·10⁻⁸ m/s at the nominal centres `nominal_hz`.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ClauseSeven {
    /// KB-weighted sum level over 4–80 Hz [dB re 5·10⁻⁸ m/s].
    pub kb_sum_level_db: f64,
    /// KB_FTm (Formula (9)) [-, as mm/s].
    pub kb_ftm: f64,
    /// KB_Fmax (Formula (10)).
    pub kb_fmax: f64,
    /// Peak velocity (Formula (12)) [mm/s].
    pub peak_velocity_mm_per_s: f64,
}

pub fn clause_seven(nominal_hz: &[f64], levels_re_5e8: &[f64]) -> ClauseSeven {
    let weighted: Vec<f64> = nominal_hz
        .iter()
        .zip(levels_re_5e8)
        .filter(|(f, l)| **f > 4.0 / 1.06 && **f < 80.0 * 1.06 && l.is_finite())
        .map(|(f, l)| l + kb_correction_db(*f))
        .collect();
    let l = if weighted.is_empty() { f64::NEG_INFINITY } else { crate::signal::energy_sum_db(&weighted) };
    let kb_ftm = 5e-5 * 10f64.powf(l / 20.0);
    ClauseSeven { kb_sum_level_db: l, kb_ftm, kb_fmax: 1.5 * kb_ftm, peak_velocity_mm_per_s: 4.5 * kb_ftm }
}

/// The table frequencies, for docs and checks.
pub fn floor_columns() -> &'static [f64; 11] {
    &DIN_FLOOR_COLUMNS_HZ
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kb_corrections_reproduce_table_2_as_transcribed() {
        // E DIN 45672-3 Table 2 via phonometry KB_WEIGHTING_TABLE_DB (commit 97ae985).
        let table = [-4.7, -3.5, -2.5, -1.7, -1.2, -0.8, -0.5, -0.3, -0.2, -0.1, -0.1, -0.1, 0.0, 0.0];
        for (f, want) in BANDS_HZ.iter().zip(table) {
            assert_eq!(kb_correction_db(*f), want, "{f} Hz");
        }
    }

    #[test]
    fn the_foundation_to_floor_tables_are_read_at_and_between_their_ratios() {
        assert_eq!(foundation_to_floor_db(FloorKind::Concrete, 1.0), 17.26);
        assert_eq!(foundation_to_floor_db(FloorKind::Timber, 1.0), 21.93);
        // Halfway in log10 between 1 and 1.25: the mean of 17.26 and 9.85.
        let mid = (1.0f64 * 1.25).sqrt();
        assert!((foundation_to_floor_db(FloorKind::Concrete, mid) - 0.5 * (17.26 + 9.85)).abs() < 1e-12);
        // Beyond the printed values: the nearest printed one.
        assert_eq!(foundation_to_floor_db(FloorKind::Concrete, 20.0), 2.83);
        assert_eq!(foundation_to_floor_db(FloorKind::Timber, 0.01), FOUNDATION_TO_FLOOR_TIMBER[4]);
    }

    #[test]
    fn the_ground_to_floor_peak_sits_in_the_band_of_the_floor_frequency() {
        for (k, &fe) in DIN_FLOOR_COLUMNS_HZ.iter().enumerate() {
            for floor in [FloorKind::Concrete, FloorKind::Timber] {
                let row: Vec<f64> = BANDS_HZ.iter().map(|&f| ground_to_floor_db(floor, fe, f).unwrap()).collect();
                let peak = row.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap().0;
                assert_eq!(BANDS_HZ[peak], fe, "{floor:?} column {k}");
            }
        }
        assert!(ground_to_floor_db(FloorKind::Concrete, 18.0, 20.0).is_none());
    }

    #[test]
    fn clause_seven_sums_the_kb_weighted_bands_4_to_80_hz() {
        // One band at 63 Hz (correction 0) at 20 dB re 5e-8 m/s: KB_FTm = 5e-5 · 10 = 5e-4.
        let c = clause_seven(&[63.0, 125.0], &[20.0, 60.0]);
        assert!((c.kb_ftm - 5e-4).abs() < 1e-15 && (c.kb_fmax - 7.5e-4).abs() < 1e-15 && (c.peak_velocity_mm_per_s - 2.25e-3).abs() < 1e-15);
    }
}
