//! FTA 2018 building adjustments (FTA Report No. 0123, Transit Noise and Vibration Impact Assessment
//! Manual): the general assessment's coupling to the foundation by building type, floor-to-floor
//! attenuation and the +6 dB of floor, wall and ceiling resonances (§6.4, Table 6-11; values as
//! physics-reference §14.1 gives them; not confirmed against the manual: no copy of Table 6-11 was
//! located, as `criteria_sources.json` of the validation crate records), and for the detailed
//! analysis the frequency-dependent coupling losses of Nelson (1987) that FTA's detailed method uses
//! (values from repository Moosevellous/Trace, Vibration.bas, PutCouplingLoss, via §14.1).

use crate::interp::bracket;
use crate::scenario::FtaBuilding;

/// Amplification by floor, wall and ceiling resonances [dB].
pub const RESONANCE_AMPLIFICATION_DB: f64 = 6.0;

/// General assessment: coupling to the foundation [dB] (negative: a loss).
pub fn general_coupling_db(b: FtaBuilding) -> f64 {
    match b {
        FtaBuilding::WoodFrame => -5.0,
        FtaBuilding::Commercial1To2Storey => -7.0,
        FtaBuilding::Masonry2To4Storey => -10.0,
        FtaBuilding::LargeMasonryOnPiles => -10.0,
        FtaBuilding::LargeMasonryOnSpreadFootings => -13.0,
        FtaBuilding::FoundationInRock => 0.0,
    }
}

/// Floor-to-floor attenuation at storey `storey` above grade [dB]: −2 dB per floor for floors 1–5,
/// −1 dB per floor for 6–10; FTA gives nothing beyond the tenth floor, so it is held there.
pub fn floor_attenuation_db(storey: u32) -> f64 {
    let s = f64::from(storey.min(10));
    -2.0 * s.min(5.0) - (s - 5.0).max(0.0)
}

/// Nominal centres of Nelson's coupling-loss curves, 5–315 Hz.
pub const NELSON_BANDS_HZ: [f64; 19] = [5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0, 100.0, 125.0, 160.0, 200.0, 250.0, 315.0];

/// Nelson (1987) coupling loss [dB of loss] along [`NELSON_BANDS_HZ`]; `None` for a foundation in rock.
pub fn nelson_curve(b: FtaBuilding) -> Option<&'static [f64; 19]> {
    const PILES: [f64; 19] = [6., 6., 6., 6., 7., 7., 7., 8., 9., 10., 11., 12., 13., 13., 14., 14., 15., 15., 15.];
    const SPREAD: [f64; 19] = [11., 11., 11., 11., 12., 13., 14., 14., 15., 15., 15., 15., 14., 14., 14., 14., 13., 12., 11.];
    const MASONRY: [f64; 19] = [5., 6., 6., 7., 9., 11., 11., 12., 13., 13., 13., 13., 13., 12., 12., 11., 10., 9., 8.];
    const COMMERCIAL: [f64; 19] = [4., 5., 5., 6., 7., 8., 8., 9., 9., 9., 9., 9., 9., 8., 8., 8., 7., 6., 5.];
    const RESIDENTIAL: [f64; 19] = [3., 3., 4., 4., 5., 5., 6., 6., 6., 6., 6., 6., 6., 5., 5., 5., 4., 4., 4.];
    match b {
        FtaBuilding::LargeMasonryOnPiles => Some(&PILES),
        FtaBuilding::LargeMasonryOnSpreadFootings => Some(&SPREAD),
        FtaBuilding::Masonry2To4Storey => Some(&MASONRY),
        FtaBuilding::Commercial1To2Storey => Some(&COMMERCIAL),
        FtaBuilding::WoodFrame => Some(&RESIDENTIAL),
        FtaBuilding::FoundationInRock => None,
    }
}

/// Detailed analysis: coupling at a band [dB] (negative), linear in dB over log frequency between
/// Nelson's bands and held beyond 5 and 315 Hz.
pub fn detailed_coupling_db(b: FtaBuilding, nominal_hz: f64) -> f64 {
    let Some(curve) = nelson_curve(b) else { return 0.0 };
    let x = NELSON_BANDS_HZ.map(f64::log10);
    -bracket(&x, nominal_hz.log10()).held(curve).unwrap_or(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_attenuation_is_2_db_per_floor_to_the_fifth_then_1_db() {
        assert_eq!(floor_attenuation_db(0), 0.0);
        assert_eq!(floor_attenuation_db(3), -6.0);
        assert_eq!(floor_attenuation_db(5), -10.0);
        assert_eq!(floor_attenuation_db(8), -13.0);
        assert_eq!(floor_attenuation_db(30), -15.0);
    }

    #[test]
    fn the_detailed_curves_are_read_at_their_bands_and_held_outside() {
        assert_eq!(detailed_coupling_db(FtaBuilding::LargeMasonryOnPiles, 315.0), -15.0);
        assert_eq!(detailed_coupling_db(FtaBuilding::WoodFrame, 31.5), -6.0);
        assert_eq!(detailed_coupling_db(FtaBuilding::LargeMasonryOnSpreadFootings, 2.0), -11.0);
        assert_eq!(detailed_coupling_db(FtaBuilding::FoundationInRock, 31.5), 0.0);
    }
}
