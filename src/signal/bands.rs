//! One-third-octave bands per IEC 61260-1:2014, base 10: exact mid-band 10^(n/10) (in Hz, or in m for
//! wavelength bands), edges ×10^(∓1/20), nominal labels from the preferred series.

use serde::{Deserialize, Serialize};

/// One band of the base-10 one-third-octave series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Band {
    /// Band number n: exact mid-band = 10^(n/10) (n = 0 is 1 Hz, n = 30 is 1 kHz).
    pub index: i32,
    /// Exact mid-band value.
    pub centre: f64,
    /// Lower edge, centre × 10^(−1/20).
    pub lower: f64,
    /// Upper edge, centre × 10^(+1/20).
    pub upper: f64,
    /// Nominal mid-band value (1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8 × 10^k).
    pub nominal: f64,
}

const NOMINAL: [f64; 10] = [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0];

impl Band {
    /// The band with number `index`.
    pub fn new(index: i32) -> Self {
        let centre = 10f64.powf(f64::from(index) / 10.0);
        let half = 10f64.powf(1.0 / 20.0);
        let nominal = NOMINAL[index.rem_euclid(10) as usize] * 10f64.powi(index.div_euclid(10));
        Self { index, centre, lower: centre / half, upper: centre * half, nominal }
    }

    /// The band whose edges contain `value` (> 0).
    pub fn containing(value: f64) -> Self {
        Self::new((10.0 * value.log10()).round() as i32)
    }

    /// The nominal value as people write it: "3.15", "31.5", "250", "1.25k".
    pub fn label(&self) -> String {
        format_nominal(self.nominal)
    }
}

/// Formats a nominal band value compactly (no trailing zeros; k above 1000).
pub fn format_nominal(v: f64) -> String {
    let (v, suffix) = if v >= 1000.0 { (v / 1000.0, "k") } else { (v, "") };
    let mut s = format!("{v:.3}");
    while s.ends_with('0') {
        s.pop();
    }
    if s.ends_with('.') {
        s.pop();
    }
    s + suffix
}

/// Every band whose nominal mid-band value lies in [lo, hi], in ascending order.
pub fn third_octave_bands(lo: f64, hi: f64) -> Vec<Band> {
    if !(lo > 0.0 && hi >= lo && lo.is_finite() && hi.is_finite()) {
        return Vec::new();
    }
    let first = Band::containing(lo).index - 1;
    let last = Band::containing(hi).index + 1;
    (first..=last)
        .map(Band::new)
        .filter(|b| b.nominal >= lo * (1.0 - 1e-9) && b.nominal <= hi * (1.0 + 1e-9))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_tile_without_gaps() {
        let bands = third_octave_bands(1.0, 250.0);
        assert_eq!(bands.len(), 25);
        assert_eq!(bands[0].label(), "1");
        assert_eq!(bands[24].label(), "250");
        for w in bands.windows(2) {
            assert!((w[0].upper - w[1].lower).abs() < 1e-12 * w[1].lower);
        }
    }

    #[test]
    fn wavelength_bands_use_the_same_series() {
        let labels: Vec<String> = third_octave_bands(0.25, 0.8).iter().map(Band::label).collect();
        assert_eq!(labels, ["0.25", "0.315", "0.4", "0.5", "0.63", "0.8"]);
        assert_eq!(Band::containing(0.17).label(), "0.16");
    }

    #[test]
    fn bad_ranges_give_no_bands() {
        assert!(third_octave_bands(0.0, 10.0).is_empty());
        assert!(third_octave_bands(10.0, 1.0).is_empty());
        assert!(third_octave_bands(f64::NAN, 10.0).is_empty());
    }
}
