//! Sliced crossings: CONTACT `.slcs` import and interpolation between slices along x.
//!
//! Between two slices each part (nose, wing rail) is interpolated linearly in x after shifting both
//! slices laterally so that the part's gauge-side edge moves linearly from one slice to the next:
//! z(x, y) = (1 − t)·z_a(y − t·δ) + t·z_b(y + (1 − t)·δ), with δ the edge shift. A rigidly translating
//! profile (the diverging wing rail) and a plane (the machined top) are both reproduced exactly; with
//! δ = 0 this is plain linear interpolation at fixed y.

use super::search::{Part, Sections};
use super::simpack;
use crate::error::FieldError;
use crate::interp::{self, Bracket};
use crate::scenario::uploads::{leading_numbers, read_table};
use crate::scenario::SlicedCrossing;

/// One part of one slice: a polyline strictly increasing in y, with its gauge-side edge.
#[derive(Debug, Clone)]
struct PartLine {
    y: Vec<f64>,
    z: Vec<f64>,
    /// Lateral position where the surface rises above the split depth on the gauge side [m].
    edge: f64,
}

impl PartLine {
    /// z at y by linear interpolation; `INFINITY` outside the part. `cursor` speeds up increasing queries.
    fn at(&self, y: f64, cursor: &mut usize) -> f64 {
        let n = self.y.len();
        if n < 2 || !(y >= self.y[0] && y <= self.y[n - 1]) {
            return f64::INFINITY;
        }
        let mut i = (*cursor).min(n - 2);
        // increasing queries step forward a little; anything else searches
        let mut steps = 0;
        while i + 2 < n && self.y[i + 1] < y && steps < 4 {
            i += 1;
            steps += 1;
        }
        if self.y[i] > y || (i + 2 < n && self.y[i + 1] < y) {
            i = interp::interval(&self.y, y);
        }
        *cursor = i;
        let (y0, y1) = (self.y[i], self.y[i + 1]);
        let t = if y1 > y0 { (y - y0) / (y1 - y0) } else { 0.0 };
        interp::lerp(self.z[i], self.z[i + 1], t)
    }
}

/// The slices of a [`SlicedCrossing`], split into parts, ready to give sections.
#[derive(Debug, Clone)]
pub struct SliceSurface {
    x: Vec<f64>,
    wing: Vec<Option<PartLine>>,
    nose: Vec<Option<PartLine>>,
    reference: PartLine,
    y_offset: f64,
    first_nose: Option<f64>,
}

impl SliceSurface {
    /// Splits the slices into parts; `None` when there are fewer than two usable slices.
    pub fn new(s: &SlicedCrossing) -> Option<Self> {
        let n = s.positions.len().min(s.slices.len());
        if n < 2 {
            return None;
        }
        let split = s.part_split_depth;
        let runs: Vec<Vec<(usize, usize)>> = s.slices.iter().take(n).map(|sl| split_runs(sl, split)).collect();
        let first_two = runs.iter().position(|r| r.len() >= 2);
        let mut wing = Vec::with_capacity(n);
        let mut nose = Vec::with_capacity(n);
        for (i, (sl, r)) in s.slices.iter().zip(&runs).enumerate() {
            let (w, no) = match r.as_slice() {
                [] => (None, None),
                [only] => {
                    let line = part_line(sl, *only, split);
                    if first_two.is_some_and(|f| i > f) {
                        (None, line)
                    } else {
                        (line, None)
                    }
                }
                [first, .., last] => (part_line(sl, (first_of(r, 1), last.1), split), part_line(sl, *first, split)),
            };
            wing.push(w);
            nose.push(no);
        }
        let reference = part_line(s.slices.first()?, (0, s.slices.first()?.len().checked_sub(1)?), f64::INFINITY)?;
        let x: Vec<f64> = s.positions.iter().take(n).map(|p| p + s.x_offset).collect();
        let first_nose = first_two.and_then(|f| x.get(f).copied());
        Some(Self { x, wing, nose, reference, y_offset: s.y_offset, first_nose })
    }

    /// The two slices around x and the fraction t between them (clamped at the ends).
    fn bracket(&self, x: f64) -> (usize, usize, f64) {
        // At the first slice exactly (and for NaN), that slice alone: the next may lack the part.
        if !(x > self.x[0]) {
            return (0, 0, 0.0);
        }
        match interp::bracket(&self.x, x) {
            Bracket::Between(a, t) => (a, a + 1, t),
            Bracket::Below => (0, 0, 0.0),
            Bracket::Above => (self.x.len() - 1, self.x.len() - 1, 0.0),
        }
    }

    /// Fills z for one part at x and the lateral positions `y_of(j)` (increasing, crossing frame);
    /// see the module docs.
    fn fill_part(&self, parts: &[Option<PartLine>], x: f64, y_of: impl Fn(usize) -> f64, z: &mut [f64]) {
        let (a, b, t) = self.bracket(x);
        let (pa, pb) = (parts.get(a).and_then(Option::as_ref), parts.get(b).and_then(Option::as_ref));
        let (Some(pa), Some(pb)) = (pa, pb) else {
            z.fill(f64::INFINITY);
            return;
        };
        let delta = pb.edge - pa.edge;
        let (mut ca, mut cb) = (0usize, 0usize);
        for (j, zj) in z.iter_mut().enumerate() {
            let y = y_of(j) - self.y_offset;
            let za = pa.at(y - t * delta, &mut ca);
            let zb = if t > 0.0 { pb.at(y + (1.0 - t) * delta, &mut cb) } else { 0.0 };
            *zj = if za.is_finite() && zb.is_finite() { (1.0 - t) * za + t * zb } else { f64::INFINITY };
        }
    }

    fn parts(&self, part: Part) -> &[Option<PartLine>] {
        match part {
            Part::Wing => &self.wing,
            Part::Nose => &self.nose,
        }
    }
}

impl Sections for SliceSurface {
    fn fill(&self, part: Part, x: f64, y0: f64, dy: f64, z: &mut [f64]) {
        self.fill_part(self.parts(part), x, |j| y0 + j as f64 * dy, z);
    }

    fn fill_reference(&self, y0: f64, dy: f64, z: &mut [f64]) {
        let mut c = 0;
        for (j, zj) in z.iter_mut().enumerate() {
            *zj = self.reference.at(y0 + j as f64 * dy - self.y_offset, &mut c);
        }
    }

    fn fill_at(&self, part: Option<Part>, x: f64, ys: &[f64], z: &mut [f64]) {
        let y_of = |j: usize| ys.get(j).copied().unwrap_or(f64::NAN);
        match part {
            Some(p) => self.fill_part(self.parts(p), x, y_of, z),
            None => {
                let mut c = 0;
                for (j, zj) in z.iter_mut().enumerate() {
                    *zj = self.reference.at(y_of(j) - self.y_offset, &mut c);
                }
            }
        }
    }

    fn nose_tip(&self) -> Option<f64> {
        self.first_nose
    }
}

/// Index ranges (inclusive) of the runs of points lying above the split depth.
fn split_runs(points: &[[f64; 2]], split: f64) -> Vec<(usize, usize)> {
    let mut runs = Vec::new();
    let mut start: Option<usize> = None;
    for (i, p) in points.iter().enumerate() {
        match (p[1] < split, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                if i - s >= 2 {
                    runs.push((s, i - 1));
                }
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        if points.len() - s >= 2 {
            runs.push((s, points.len() - 1));
        }
    }
    runs
}

fn first_of(runs: &[(usize, usize)], k: usize) -> usize {
    runs.get(k).map_or(0, |r| r.0)
}

/// The points from run start to run end (deep points between later runs kept), with the edge where
/// the surface crosses the split depth just before the start.
fn part_line(points: &[[f64; 2]], (s, e): (usize, usize), split: f64) -> Option<PartLine> {
    let pts = points.get(s..=e)?;
    if pts.len() < 2 {
        return None;
    }
    let first = pts[0];
    let edge = match s.checked_sub(1).and_then(|i| points.get(i)) {
        Some(prev) if prev[1] > first[1] && split.is_finite() => {
            let t = ((prev[1] - split) / (prev[1] - first[1])).clamp(0.0, 1.0);
            interp::lerp(prev[0], first[0], t)
        }
        _ => first[0],
    };
    Some(PartLine { y: pts.iter().map(|p| p[0]).collect(), z: pts.iter().map(|p| p[1]).collect(), edge })
}

/// Units of the slice profile files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SliceUnits {
    /// Metres when every coordinate of a file is below 1 in magnitude, else millimetres.
    Auto,
    Metres,
    Millimetres,
}

/// Result of an import: the value and what was changed on the way, for the user to see.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported<T> {
    pub value: T,
    pub notes: Vec<String>,
}

/// Parses a CONTACT slices file (`.slcs`) and its slice profiles into a [`SlicedCrossing`].
///
/// `slice_text(name)` returns the text of the slice file named in the `.slcs` file (relative names as
/// written there). Slice files may be plain two-column `y z` tables or SIMPACK `.prr` files. Slice
/// positions follow CONTACT: x = S_SCALE·(u + U_OFFSET) in mm, returned in m. Points that do not
/// increase in y are dropped (listed in the notes).
pub fn parse_slcs(
    text: &str,
    units: SliceUnits,
    slice_text: &mut dyn FnMut(&str) -> Result<String, String>,
) -> Result<Imported<SlicedCrossing>, FieldError> {
    let err = |line: usize, msg: String| FieldError::new("crossing.geometry", format!("slcs line {line}: {msg}"));
    let mut header: Vec<Vec<f64>> = Vec::new();
    let mut entries: Vec<(f64, String)> = Vec::new();
    let mut nslc = 0usize;
    for (ln, raw) in text.lines().enumerate() {
        let line = raw.split('%').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        if header.len() < 4 {
            let nums = leading_numbers(line).map_err(|e| err(ln + 1, e))?;
            if nums.is_empty() {
                return Err(err(ln + 1, format!("expected numbers in the header, got `{line}`")));
            }
            if header.len() == 1 {
                let v = nums[0];
                if !((2.0..=100_000.0).contains(&v) && v.fract() == 0.0) {
                    return Err(err(ln + 1, format!("NSLC must be a whole number of at least 2, got {v}")));
                }
                nslc = v as usize;
            }
            header.push(nums);
            continue;
        }
        if entries.len() >= nslc {
            break; // kinks, accelerations and feature positions follow; not used here
        }
        let quote = line.find(['\'', '"']).ok_or_else(|| err(ln + 1, format!("expected `U_SLC 'file'`, got `{line}`")))?;
        let q = line[quote..].chars().next().unwrap_or('\'');
        let rest = &line[quote + 1..];
        let close = rest.find(q).ok_or_else(|| err(ln + 1, "unterminated file name".into()))?;
        let u = match leading_numbers(&line[..quote]).as_deref() {
            Ok([u]) => *u,
            _ => return Err(err(ln + 1, format!("bad slice position `{}`", line[..quote].trim()))),
        };
        entries.push((u, rest[..close].to_string()));
    }
    if header.len() < 4 {
        return Err(err(0, "the header (U_OFFSET S_SCALE, NSLC, NFEAT NKINK NACCEL, U_INTPOL) is incomplete".into()));
    }
    if entries.len() != nslc {
        return Err(err(0, format!("NSLC is {nslc} but {} slices are listed", entries.len())));
    }
    let (u_offset, s_scale) = match header[0].as_slice() {
        [o, s, ..] => (*o, *s),
        _ => return Err(err(0, "the first header line needs U_OFFSET and S_SCALE".into())),
    };
    if !(s_scale.is_finite() && s_scale > 0.0 && u_offset.is_finite()) {
        return Err(err(0, format!("S_SCALE must be positive and U_OFFSET finite (got {s_scale}, {u_offset})")));
    }
    let mut notes = Vec::new();
    let mut positions = Vec::with_capacity(nslc);
    let mut slices = Vec::with_capacity(nslc);
    for (u, name) in entries {
        let body = slice_text(&name).map_err(|e| FieldError::new("crossing.geometry", format!("slice file {name}: {e}")))?;
        let (pts, dropped, how) = parse_slice_profile(&body, units).map_err(|e| FieldError::new("crossing.geometry", format!("slice file {name}: {e}")))?;
        if dropped > 0 {
            notes.push(format!("{name}: dropped {dropped} points that did not increase in y"));
        }
        if let Some(how) = how {
            notes.push(format!("{name}: {how}"));
        }
        positions.push(s_scale * (u + u_offset) * 1e-3);
        slices.push(pts);
    }
    Ok(Imported { value: SlicedCrossing { positions, slices, ..SlicedCrossing::default() }, notes })
}

/// A slice profile as read: (y, z) points [m], the number of points dropped, and how a
/// decimal-comma table was written (for a note).
pub type SliceProfile = (Vec<[f64; 2]>, usize, Option<String>);

/// One slice profile: (y, z) in metres, strictly increasing in y, the number of points dropped,
/// and how a decimal-comma table was written (for a note).
pub fn parse_slice_profile(text: &str, units: SliceUnits) -> Result<SliceProfile, String> {
    let mut how = None;
    let raw: Vec<[f64; 2]> = if text.contains("point.begin") {
        // SIMPACK files carry their own unit factor; they come back in metres
        simpack::parse(text)?.points
    } else {
        // `y z` rows: the uploads' one numeric reader (separators, decimal comma, headers).
        let table = read_table(text, 2, &['%', '!', '#'])?;
        if table.decimal_comma {
            how = Some(table.how_read());
        }
        let mut pts: Vec<[f64; 2]> = table.rows.iter().map(|r| [r[0], r[1]]).collect();
        let metres = match units {
            SliceUnits::Metres => true,
            SliceUnits::Millimetres => false,
            SliceUnits::Auto => pts.iter().all(|p| p[0].abs() < 1.0 && p[1].abs() < 1.0),
        };
        if !metres {
            pts.iter_mut().for_each(|p| *p = [p[0] * 1e-3, p[1] * 1e-3]);
        }
        pts
    };
    let (pts, dropped) = increasing(raw);
    if pts.len() < 3 {
        return Err(format!("has {} usable points; at least 3 are needed", pts.len()));
    }
    Ok((pts, dropped, how))
}

/// Keeps the points whose y increases strictly (in the order given, reversed first if the profile
/// runs from high to low y).
pub fn increasing(mut pts: Vec<[f64; 2]>) -> (Vec<[f64; 2]>, usize) {
    if let (Some(a), Some(b)) = (pts.first(), pts.last()) {
        if b[0] < a[0] {
            pts.reverse();
        }
    }
    let n = pts.len();
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(n);
    for p in pts {
        if out.last().is_none_or(|l| p[0] > l[0]) {
            out.push(p);
        }
    }
    let dropped = n - out.len();
    (out, dropped)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A translating step-shaped profile is interpolated as a moving edge, not a smeared ramp.
    #[test]
    fn a_translating_edge_moves_linearly() {
        let slice = |e: f64| vec![[e - 0.02, 0.04], [e - 0.0001, 0.04], [e, 0.0], [e + 0.05, 0.0025]];
        let s = SlicedCrossing { positions: vec![0.0, 0.1], slices: vec![slice(0.0), slice(0.01)], ..SlicedCrossing::default() };
        let surf = SliceSurface::new(&s).unwrap();
        let mut z = vec![0.0; 41];
        surf.fill(Part::Wing, 0.05, -0.01, 0.0005, &mut z);
        // edge now at 0.005: no material left of it, the sloped top (1:20) right of it
        for (j, &zj) in z.iter().enumerate() {
            let y = -0.01 + j as f64 * 0.0005;
            if y < 0.0049 {
                assert!(zj.is_infinite() || zj > 0.03, "y {y}: {zj}");
            } else if y > 0.0051 {
                assert!((zj - 0.05 * (y - 0.005)).abs() < 1e-12, "y {y}: {zj}");
            }
        }
    }

    #[test]
    fn parts_are_split_at_the_flangeway() {
        let pts = vec![[-0.04, 0.0], [-0.02, 0.0], [-0.019, 0.04], [0.0, 0.04], [0.001, 0.0], [0.03, 0.0]];
        let runs = split_runs(&pts, 0.025);
        assert_eq!(runs, vec![(0, 1), (4, 5)]);
        let s = SlicedCrossing {
            positions: vec![0.0, 1.0, 2.0],
            slices: vec![vec![[-0.03, 0.0], [0.0, 0.0], [0.03, 0.0]], pts.clone(), vec![[-0.03, 0.0], [0.0, 0.0], [0.03, 0.0]]],
            ..SlicedCrossing::default()
        };
        let surf = SliceSurface::new(&s).unwrap();
        assert!(surf.wing[0].is_some() && surf.nose[0].is_none());
        assert!(surf.wing[1].is_some() && surf.nose[1].is_some());
        assert!(surf.wing[2].is_none() && surf.nose[2].is_some());
        assert_eq!(surf.nose_tip(), Some(1.0));
    }

    /// Slice uploads read with the uploads' one reader: `12,5;3,1` is (12.5, 3.1) mm, in every
    /// separator style, and a bad cell is refused with its line and column.
    #[test]
    fn slice_profiles_in_every_separator_style() {
        let expected = [[-0.0305, 0.0101], [0.0, 0.0], [0.0305, 0.0101]];
        for (text, decimal_comma) in [
            ("y;z\n-30,5;10,1\n0;0\n30,5;10,1\n", true),
            ("y\tz\n-30,5\t10,1\n0\t0\n30,5\t10,1\n", true),
            ("-30,5 10,1\n0 0\n30,5 10,1\n", true),
            ("y, z\n-30.5, 10.1\n0, 0\n30.5, 10.1\n", false),
            ("% mm\n-30.5 10.1\n0 0\n30.5 10.1\n", false),
        ] {
            let (pts, dropped, how) = parse_slice_profile(text, SliceUnits::Auto).unwrap();
            assert_eq!(dropped, 0);
            for (p, e) in pts.iter().zip(&expected) {
                assert!((p[0] - e[0]).abs() < 1e-15 && (p[1] - e[1]).abs() < 1e-15, "{text}: {pts:?}");
            }
            assert_eq!(how.is_some(), decimal_comma, "{text}: {how:?}");
        }
        assert_eq!(parse_slice_profile("1 2\n3 4\n5 y\n", SliceUnits::Auto).unwrap_err(), "line 3, column 2: `y` is not a number");
        let r = parse_slcs("0,0 1000 U_OFFSET\n2\n0 0 0\n1\n0 'a'\n1 'b'\n", SliceUnits::Auto, &mut |_| Ok("-30,5;10,1\n0;0\n30,5;10,1\n".into())).unwrap();
        assert_eq!(r.value.positions, vec![0.0, 1.0]);
        assert!(r.notes.iter().all(|n| n.contains("decimal comma")) && r.notes.len() == 2, "{:?}", r.notes);
    }

    #[test]
    fn slcs_header_and_names_are_read() {
        let slcs = "% test\n 0.0  1000.0  U_OFFSET, S_SCALE\n 2  NSLC\n 0 0 0\n 1\n -1.0 'a.txt'\n 2.5 \"b.txt\"\n% tail\n";
        let mut asked = Vec::new();
        let r = parse_slcs(slcs, SliceUnits::Auto, &mut |n| {
            asked.push(n.to_string());
            Ok("-0.03 0.01\n0.0 0.0\n0.03 0.01\n0.02 0.5\n".to_string())
        })
        .unwrap();
        assert_eq!(asked, vec!["a.txt", "b.txt"]);
        assert_eq!(r.value.positions, vec![-1.0, 2.5]);
        assert_eq!(r.value.slices[0].len(), 3);
        assert_eq!(r.notes.len(), 2);
        // millimetre slices are converted
        let (mm, _, _) = parse_slice_profile("-30 10\n0 0\n30 10\n", SliceUnits::Auto).unwrap();
        assert!((mm[0][0] + 0.03).abs() < 1e-15);
        assert!(parse_slcs("0 1000\n2\n0 0 0\n1\n-1.0 'a.txt'\n", SliceUnits::Auto, &mut |_| Ok(String::new())).is_err());
        assert!(parse_slcs("0 1000\n2\n0 0 0\n1\n-1.0 'a.txt'\n0 'b'\n", SliceUnits::Auto, &mut |_| Err("missing".into())).is_err());
    }
}
