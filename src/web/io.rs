//! Reading the files users upload (profile points, CONTACT-style sliced crossings) and naming the
//! files the app writes. Pure text handling, compiled natively so that it is tested with the rest.

use crate::scenario::SlicedCrossing;
use std::collections::HashMap;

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

/// Reads a sliced crossing in the CONTACT format: a `.slcs` file (U_OFFSET and S_SCALE [mm/usr] on
/// the first data line, NSLC, then one `position 'file name'` line per slice) and the slice files
/// it names, given as (file name → text). File names are matched on their last path component.
/// Slice points are read with `unit` (CONTACT test-bank slices are in metres).
pub fn read_slcs(slcs: &str, files: &HashMap<String, String>, unit: LengthUnit) -> Result<(SlicedCrossing, String), String> {
    let by_base: HashMap<&str, &String> = files.iter().map(|(k, v)| (base_name(k), v)).collect();
    let mut lines = slcs.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('%') && !l.starts_with('!'));
    let first = lines.next().ok_or("the .slcs file is empty")?;
    let mut nums = first.split_whitespace().filter_map(num);
    let u_offset = nums.next().ok_or("the .slcs file does not start with U_OFFSET, S_SCALE")?;
    let s_scale = nums.next().ok_or("the .slcs file does not give S_SCALE [mm/usr] after U_OFFSET")?;
    if s_scale <= 0.0 {
        return Err(format!("S_SCALE must be positive (got {s_scale})"));
    }
    let mut positions = vec![];
    let mut slices = vec![];
    let mut missing = vec![];
    for line in lines {
        let Some(q) = line.find(['\'', '"']) else { continue };
        let Some(pos) = line[..q].split_whitespace().next().and_then(num) else { continue };
        let name = line[q + 1..].trim_end().trim_end_matches(['\'', '"']);
        match by_base.get(base_name(name)) {
            Some(text) => {
                let pts = read_profile_points(text, unit, false).map_err(|e| format!("slice file {name}: {e}"))?;
                positions.push((pos + u_offset) * s_scale * 1e-3);
                slices.push(pts.points);
            }
            None => missing.push(base_name(name).to_string()),
        }
    }
    if !missing.is_empty() {
        let shown: Vec<&str> = missing.iter().take(3).map(String::as_str).collect();
        return Err(format!(
            "{} slice file{} named in the .slcs file {} not among the uploaded files ({}{}); select the .slcs file and all its slice files together",
            missing.len(),
            if missing.len() == 1 { "" } else { "s" },
            if missing.len() == 1 { "is" } else { "are" },
            shown.join(", "),
            if missing.len() > 3 { ", …" } else { "" }
        ));
    }
    if positions.len() < 2 {
        return Err(format!("the .slcs file lists {} slice{}; at least 2 are needed", positions.len(), if positions.len() == 1 { "" } else { "s" }));
    }
    let points: usize = slices.iter().map(Vec::len).sum();
    let note = format!("{} slices, {points} points, from x = {:.3} m to {:.3} m", positions.len(), positions[0], positions[positions.len() - 1]);
    Ok((SlicedCrossing { positions, slices, x_offset: 0.0, y_offset: 0.0 }, note))
}

fn base_name(path: &str) -> &str {
    path.rsplit(['/', '\\']).next().unwrap_or(path)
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
    fn slcs_reads_positions_and_slices() {
        let slcs = "% test\n 0.0 1000.0 U_OFFSET, S_SCALE\n 2 NSLC\n 0 0 0 NFEAT\n 1 U_INTPOL\n -0.5 'dir/a.txt'\n 0.25 'dir/b.txt'\n";
        let mut files = HashMap::new();
        files.insert("a.txt".to_string(), "-0.03 0.01\n0 0\n0.03 0.01\n".to_string());
        files.insert("b.txt".to_string(), "-0.03 0.012\n0 0.001\n0.03 0.011\n".to_string());
        let (s, note) = read_slcs(slcs, &files, LengthUnit::Metre).unwrap();
        assert_eq!(s.positions, vec![-0.5, 0.25]);
        assert_eq!(s.slices.len(), 2);
        assert!(note.contains("2 slices"));
        files.remove("b.txt");
        let e = read_slcs(slcs, &files, LengthUnit::Metre).unwrap_err();
        assert!(e.contains("b.txt"), "{e}");
    }

    /// The UK crossing of the shared CONTACT test bank, when it is present on this machine.
    #[test]
    fn shared_uk_crossing_reads_when_present() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/contact-testbank");
        let Ok(slcs) = std::fs::read_to_string(dir.join("uk_crossing.slcs")) else {
            eprintln!("skipped: ../shared/data/contact-testbank is absent");
            return;
        };
        let mut files = HashMap::new();
        for e in std::fs::read_dir(dir.join("uk_crossing")).into_iter().flatten().flatten() {
            if let Ok(t) = std::fs::read_to_string(e.path()) {
                files.insert(e.file_name().to_string_lossy().to_string(), t);
            }
        }
        let (s, _) = read_slcs(&slcs, &files, LengthUnit::Guess).unwrap();
        assert_eq!(s.positions.len(), 148);
        let mut sc = crate::scenario::Scenario::default();
        sc.crossing.geometry = crate::scenario::CrossingGeometry::Slices(s);
        let errors = sc.validate();
        assert!(errors.is_empty(), "{:?}", &errors[..errors.len().min(3)]);
    }

    #[test]
    fn export_names_are_safe() {
        assert_eq!(export_name("Ground levels (1/3 oct)", "csv"), "crossvib-ground-levels--1-3-oct.csv");
    }
}
