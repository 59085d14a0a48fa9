//! The S1002 wheel profile (EN 13715) from its analytic pieces (physics-reference §6.4).
//!
//! `s` is the lateral coordinate from the taping line, negative towards the flange; `f(s)` is the
//! radius increase over the nominal rolling radius (the flange tip at s = −55 mm has f = 28 mm).
//! The pieces are written in millimetres, as published; the public function works in metres.

/// Lateral range of the analytic profile [m]: from the flange back (−70 mm) to the field side (+60 mm).
pub const S_MIN: f64 = -0.070;
/// See [`S_MIN`].
pub const S_MAX: f64 = 0.060;

/// Radius increase of S1002 at lateral position `s` [m] (negative towards the flange) [m].
/// Outside [`S_MIN`, `S_MAX`] the profile is undefined and `None` is returned.
pub fn s1002(s: f64) -> Option<f64> {
    let mm = s * 1e3;
    if !(S_MIN * 1e3 - 1e-9..=S_MAX * 1e3 + 1e-9).contains(&mm) {
        return None;
    }
    Some(s1002_mm(mm.clamp(-70.0, 60.0)) * 1e-3)
}

/// The published pieces, `s` and the result in mm, valid on [−70, 60].
fn s1002_mm(s: f64) -> f64 {
    // Circles are evaluated with the radicand clamped at 0: at the piece ends rounding can make it
    // a few ulp negative.
    let circ = |r: f64, c: f64| (r * r - (s + c) * (s + c)).max(0.0).sqrt();
    if s >= 32.15796 {
        1.364323640 - 0.066666667 * s
    } else if s >= -26.0 {
        const B: [f64; 9] = [
            0.0,
            -3.358537058e-02,
            1.565681624e-03,
            -2.810427944e-05,
            5.844240864e-08,
            -1.562379023e-08,
            5.309217349e-15,
            -5.957839843e-12,
            2.646656573e-13,
        ];
        horner(&B, s)
    } else if s >= -35.0 {
        const C: [f64; 8] = [
            4.320221063e+03,
            1.038384026e+03,
            1.065501873e+02,
            6.051367875,
            2.054332446e-01,
            4.169739389e-03,
            4.687195829e-05,
            2.252755540e-07,
        ];
        -horner(&C, s)
    } else if s >= -38.426669071 {
        16.446 - circ(13.0, 26.210665)
    } else if s >= -39.764473993 {
        -93.576667419 - 2.747477419 * s
    } else if s >= -49.662510381 {
        8.834924130 + circ(20.0, 58.558326413)
    } else if s >= -62.764705882 {
        16.0 + circ(12.0, 55.0)
    } else {
        9.519259302 + circ(20.5, 49.5)
    }
}

/// Σ c_i s^i.
fn horner(c: &[f64], s: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * s + ci)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pieces join: no jump larger than 0.2 µm at any boundary.
    #[test]
    fn pieces_are_continuous() {
        for b in [32.15796, -26.0, -35.0, -38.426669071, -39.764473993, -49.662510381, -62.764705882] {
            let jump = s1002_mm(b + 1e-9) - s1002_mm(b - 1e-9);
            assert!(jump.abs() < 2e-4, "jump {jump} mm at {b}");
        }
    }

    #[test]
    fn outside_range_is_none() {
        assert!(s1002(-0.0701).is_none());
        assert!(s1002(0.0601).is_none());
        assert!(s1002(f64::NAN).is_none());
    }

    /// The outer tread is the 1:15 cone of the standard.
    #[test]
    fn outer_tread_slope_is_1_in_15() {
        let slope = (s1002(0.050).unwrap() - s1002(0.040).unwrap()) / 0.010;
        assert!((slope + 1.0 / 15.0).abs() < 1e-6, "{slope}");
    }
}
