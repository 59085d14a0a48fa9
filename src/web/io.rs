//! Reading plain-text profile points that users upload, and naming the files the app writes. Pure
//! text handling, compiled natively so that it is tested with the rest. SIMPACK `.prw` wheels and
//! CONTACT `.slcs` crossings are read by [`crate::geometry::simpack`] and [`crate::geometry::slices`].


/// Length unit of uploaded coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LengthUnit {
    Millimetre,
    Metre,
    /// Metres when every |value| ≤ 1, millimetres otherwise.
    Guess,
}

impl LengthUnit {
    fn factor(self, points: &[[f64; 2]]) -> (f64, &'static str) {
        match self {
            LengthUnit::Millimetre => (1e-3, "mm"),
            LengthUnit::Metre => (1.0, "m"),
            LengthUnit::Guess => {
                if points.iter().all(|p| p[0].abs() <= 1.0 && p[1].abs() <= 1.0) {
                    (1.0, "m")
                } else {
                    (1e-3, "mm")
                }
            }
        }
    }
}

/// Points read from a file, with a note on how they were read.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadPoints {
    /// (lateral, vertical) in metres, lateral increasing.
    pub points: Vec<[f64; 2]>,
    pub note: String,
}

/// Reads (y, z) profile points: every line whose first two fields are numbers is a point; other
/// lines (headers, `#`/`%`/`!` comments, SIMPACK `.prw` keywords) are skipped. Points listed with y
/// decreasing are reversed. `flip_z` changes the sign of z (for files with z positive down).
pub fn read_profile_points(text: &str, unit: LengthUnit, flip_z: bool) -> Result<ReadPoints, String> {
    let mut raw: Vec<[f64; 2]> = vec![];
    let mut skipped = 0usize;
    for line in text.lines() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let mut it = line.split(|c: char| c == ',' || c == ';' || c.is_whitespace()).filter(|t| !t.is_empty());
        match (it.next().and_then(num), it.next().and_then(num)) {
            (Some(a), Some(b)) => raw.push([a, b]),
            _ => skipped += 1,
        }
    }
    if raw.len() < 3 {
        return Err(format!("found {} point{} (lines with two numbers); a profile needs at least 3", raw.len(), if raw.len() == 1 { "" } else { "s" }));
    }
    let (factor, unit_name) = unit.factor(&raw);
    let mut points: Vec<[f64; 2]> = raw.iter().map(|p| [p[0] * factor, if flip_z { -p[1] } else { p[1] } * factor]).collect();
    let reversed = points.len() > 1 && points[0][0] > points[points.len() - 1][0];
    if reversed {
        points.reverse();
    }
    let mut note = format!("{} points read as {unit_name}", points.len());
    if reversed {
        note.push_str(", listed with y decreasing (reversed)");
    }
    if skipped > 0 {
        note.push_str(&format!(", {skipped} other line{} skipped", if skipped == 1 { "" } else { "s" }));
    }
    Ok(ReadPoints { points, note })
}

fn num(t: &str) -> Option<f64> {
    t.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// File name for an export: `crossvib-<what>.<ext>`, safe characters only.
pub fn export_name(what: &str, ext: &str) -> String {
    let clean: String = what
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c.to_ascii_lowercase() } else { '-' })
        .collect();
    format!("crossvib-{}.{ext}", clean.trim_matches('-'))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_points_skip_headers_and_reverse() {
        let text = "# y z\ny_mm,z_mm\n30, 1\n0, 0\n-30, 2\n";
        let r = read_profile_points(text, LengthUnit::Guess, false).unwrap();
        assert_eq!(r.points, vec![[-0.03, 0.002], [0.0, 0.0], [0.03, 0.001]]);
        assert!(r.note.contains("mm") && r.note.contains("reversed") && r.note.contains("2 other lines"), "{}", r.note);
        assert!(read_profile_points("1 2\nfoo\n", LengthUnit::Metre, false).is_err());
        let r = read_profile_points("-0.1 0.01\n0 0\n0.1 0.02", LengthUnit::Guess, true).unwrap();
        assert_eq!(r.points[0], [-0.1, -0.01]);
    }

    #[test]
    fn export_names_are_safe() {
        assert_eq!(export_name("Ground levels (1/3 oct)", "csv"), "crossvib-ground-levels--1-3-oct.csv");
    }
}
