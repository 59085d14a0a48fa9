//! SIMPACK profile files (`.prw` wheel, `.prr` rail): header, spline options and points.
//!
//! The options are applied in SIMPACK's order (as CONTACT's reader does): minimum point distance,
//! shift y/z, rotation about x, y bounds, z clipping, mirror y, mirror z, inversion of the order,
//! and the length unit factor (`units.len.f` = file units per metre). A wheel file then has y
//! increasing towards the field side and z the radius increase (the flange high); the S1002 file
//! `MBench_S1002_v3.prw` stores y = −s and mirrors it back this way (physics-reference §6.4).

use super::slices::{increasing, Imported};
use crate::error::FieldError;
use crate::scenario::WheelProfile;

/// A parsed SIMPACK profile.
#[derive(Debug, Clone, PartialEq)]
pub struct SimpackProfile {
    /// 0 rail, 1 wheel (header `type`), when given.
    pub kind: Option<i64>,
    /// The spline comment, when given.
    pub comment: Option<String>,
    /// (y, z) points in metres, after all options, in file order.
    pub points: Vec<[f64; 2]>,
}

/// Parses a SIMPACK profile and applies its options.
pub fn parse(text: &str) -> Result<SimpackProfile, String> {
    let mut section: Vec<String> = Vec::new();
    let mut header_type = None;
    let mut comment = None;
    let mut opts = Options::default();
    let mut pts: Vec<[f64; 2]> = Vec::new();
    for (ln, raw) in text.lines().enumerate() {
        let line = raw.split('!').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        if let Some(name) = line.strip_suffix(".begin") {
            section.push(name.trim().to_string());
            continue;
        }
        if line.ends_with(".end") {
            section.pop();
            continue;
        }
        let current = section.last().map(String::as_str);
        if let Some((key, value)) = line.split_once('=') {
            let (key, value) = (key.trim(), value.trim());
            let num = || value.parse::<f64>().map_err(|_| format!("line {}: `{key}` needs a number, got `{value}`", ln + 1));
            match (current, key) {
                (Some("header"), "type") => header_type = Some(num()?.round() as i64),
                (Some("spline"), "comment") => comment = Some(value.trim_matches(['\'', '"']).to_string()),
                (Some("spline"), "point.dist.min") => opts.dist_min = num()?,
                (Some("spline"), "shift.y") => opts.shift_y = num()?,
                (Some("spline"), "shift.z") => opts.shift_z = num()?,
                (Some("spline"), "rotate") => opts.rotate = num()?,
                (Some("spline"), "bound.y.min") => opts.bound_y.0 = num()?,
                (Some("spline"), "bound.y.max") => opts.bound_y.1 = num()?,
                (Some("spline"), "bound.z.min") => opts.bound_z.0 = num()?,
                (Some("spline"), "bound.z.max") => opts.bound_z.1 = num()?,
                (Some("spline"), "mirror.y") => opts.mirror_y = num()? == 1.0,
                (Some("spline"), "mirror.z") => opts.mirror_z = num()? == 1.0,
                (Some("spline"), "inversion") => opts.inversion = num()? == 1.0,
                (Some("spline"), "units.len.f") => opts.len_factor = num()?,
                (Some("spline"), "units.ang.f") => opts.ang_factor = num()?,
                _ => {} // other keywords do not change the geometry
            }
            continue;
        }
        if current == Some("point") {
            // `y z [weight]`: the uploads' one numeric reader (separators, decimal comma).
            match crate::scenario::uploads::table_row(ln + 1, line, 2)? {
                Some(row) => pts.push([row.values[0], row.values[1]]),
                None => return Err(format!("line {}, column 1: expected `y z [weight]`, got `{line}`", ln + 1)),
            }
        }
    }
    if pts.is_empty() {
        return Err("no points between `point.begin` and `point.end`".into());
    }
    opts.apply(&mut pts)?;
    Ok(SimpackProfile { kind: header_type, comment, points: pts })
}

#[derive(Debug, Clone)]
struct Options {
    dist_min: f64,
    shift_y: f64,
    shift_z: f64,
    rotate: f64,
    bound_y: (f64, f64),
    bound_z: (f64, f64),
    mirror_y: bool,
    mirror_z: bool,
    inversion: bool,
    len_factor: f64,
    ang_factor: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            dist_min: 0.0,
            shift_y: 0.0,
            shift_z: 0.0,
            rotate: 0.0,
            bound_y: (1.0, 0.0),
            bound_z: (1.0, 0.0),
            mirror_y: false,
            mirror_z: false,
            inversion: false,
            len_factor: 1000.0,
            ang_factor: 1.0,
        }
    }
}

impl Options {
    fn apply(&self, pts: &mut Vec<[f64; 2]>) -> Result<(), String> {
        if self.dist_min > 1e-12 {
            let mut kept: Vec<[f64; 2]> = Vec::with_capacity(pts.len());
            for &p in pts.iter() {
                if kept.last().is_none_or(|l| (l[0] - p[0]).abs() > self.dist_min) {
                    kept.push(p);
                }
            }
            *pts = kept;
        }
        for p in pts.iter_mut() {
            p[0] += self.shift_y;
            p[1] += self.shift_z;
        }
        if self.rotate != 0.0 {
            if !(self.ang_factor.is_finite() && self.ang_factor > 0.0) {
                return Err("units.ang.f must be positive".into());
            }
            let (s, c) = (self.rotate / self.ang_factor).sin_cos();
            for p in pts.iter_mut() {
                *p = [c * p[0] - s * p[1], s * p[0] + c * p[1]];
            }
        }
        if self.bound_y.0 < self.bound_y.1 {
            pts.retain(|p| p[0] >= self.bound_y.0 && p[0] <= self.bound_y.1);
        }
        if self.bound_z.0 < self.bound_z.1 {
            pts.iter_mut().for_each(|p| p[1] = p[1].clamp(self.bound_z.0, self.bound_z.1));
        }
        if self.mirror_y {
            pts.iter_mut().for_each(|p| p[0] = -p[0]);
        }
        if self.mirror_z {
            pts.iter_mut().for_each(|p| p[1] = -p[1]);
        }
        if self.inversion {
            pts.reverse();
        }
        if !(self.len_factor.is_finite() && self.len_factor > 0.0) {
            return Err("units.len.f must be positive".into());
        }
        pts.iter_mut().for_each(|p| *p = [p[0] / self.len_factor, p[1] / self.len_factor]);
        Ok(())
    }
}

/// A measured wheel from a SIMPACK `.prw` file, as [`WheelProfile::Measured`] (s, f) points.
///
/// `taping_line_y` [m] is the file's y (after its options) of the taping line, which becomes s = 0:
/// 0 for files referenced to the taping line (such as `MBench_S1002_v3.prw`), 0.070 for files whose
/// y starts at the flange back (such as CONTACT's `worn_high_mileage.prw`). Points that do not
/// increase in y are dropped and listed in the notes.
pub fn wheel_from_prw(text: &str, taping_line_y: f64) -> Result<Imported<WheelProfile>, FieldError> {
    let path = "wheel.profile";
    let p = parse(text).map_err(|e| FieldError::new(path, format!("prw: {e}")))?;
    let mut notes = Vec::new();
    if p.kind == Some(0) {
        notes.push("the file says it is a rail profile (type = 0); read as a wheel".to_string());
    }
    if !taping_line_y.is_finite() {
        return Err(FieldError::new(path, "taping-line position must be finite"));
    }
    let pts = p.points.iter().map(|q| [q[0] - taping_line_y, q[1]]).collect();
    let (points, dropped) = increasing(pts);
    if dropped > 0 {
        notes.push(format!("dropped {dropped} points that did not increase in y (a folded flange back)"));
    }
    if points.len() < 3 || points.len() > 20_000 {
        return Err(FieldError::new(path, format!("prw: {} usable points; between 3 and 20000 are needed", points.len())));
    }
    if !points.iter().any(|q| q[0] <= 0.0) || !points.iter().any(|q| q[0] >= 0.0) {
        notes.push("the profile does not span its taping line (s = 0): check taping_line_y".to_string());
    }
    Ok(Imported { value: WheelProfile::Measured { points }, notes })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "header.begin\n type = 1\nheader.end\nspline.begin\n  mirror.y = 1 ! flip\n  inversion = 1\n  units.len.f = 1000.\n  point.begin\n   10.0  1.0\n   0.0  0.0  1.0\n  -10.0 -0.5\n  point.end\nspline.end\n";

    #[test]
    fn options_are_applied() {
        let p = parse(SMALL).unwrap();
        assert_eq!(p.kind, Some(1));
        // mirrored y, reversed order, mm → m
        assert_eq!(p.points, vec![[0.01, -0.0005], [0.0, 0.0], [-0.01, 0.001]]);
        let w = wheel_from_prw(SMALL, 0.0).unwrap();
        assert_eq!(w.value, WheelProfile::Measured { points: vec![[-0.01, 0.001], [0.0, 0.0], [0.01, -0.0005]] });
        assert!(w.notes.is_empty());
    }

    /// The points of a wheel-profile upload are read by the uploads' one reader: a decimal comma
    /// (with spaces, `;` or tabs) gives the same profile, and a bad cell is named by line and column.
    #[test]
    fn wheel_points_with_a_decimal_comma() {
        let expected = parse(SMALL).unwrap().points;
        for points in ["   10,0  1,0\n   0,0  0,0  1,0\n  -10,0 -0,5\n", "10,0;1,0\n0;0;1\n-10,0;-0,5\n", "10\t1\n0\t0\t1\n-10\t-0,5\n"] {
            let text = SMALL.replace("   10.0  1.0\n   0.0  0.0  1.0\n  -10.0 -0.5\n", points);
            assert_ne!(text, SMALL);
            assert_eq!(parse(&text).unwrap().points, expected, "{points}");
        }
        let e = parse("spline.begin\n point.begin\n 1 2\n 1 two\n point.end\nspline.end").unwrap_err();
        assert_eq!(e, "line 4, column 2: `two` is not a number");
    }

    #[test]
    fn bad_files_are_rejected() {
        assert!(parse("spline.begin\nspline.end\n").is_err());
        assert!(parse("spline.begin\n shift.y = abc\n point.begin\n 1 2\n point.end\nspline.end").is_err());
        assert!(parse("spline.begin\n point.begin\n 1 two\n point.end\nspline.end").is_err());
        assert!(wheel_from_prw("spline.begin\n point.begin\n 1 2\n 2 2\n point.end\nspline.end", 0.0).is_err());
    }
}
