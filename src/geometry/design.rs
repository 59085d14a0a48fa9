//! Cross-sections of a parametric crossing ([`CrossingDesign`]) at any x.
//!
//! Construction (heights up positive, y = 0 under the taping line, gauge side negative):
//! * through route: a machined top h = c·y (c the cross slope) with a gauge corner of radius r_g
//!   tangent to the vertical gauge face at y_g = −gauge_face_offset;
//! * nose (from the actual point on): material between the gauge face y_g and the diverging route's
//!   face y_g + (x − x_tp)/N; its top is the lower of the through top, the diverging route's mirrored
//!   top (with its own corner r_g) and the flat cut at −L(x) (tip lowering ramping to 0, plus a
//!   parabolic chamfer at the very front), the cut's edges rounded into the corners by a rolling
//!   circle of `nose_cut_edge_radius`; past the ramp the cut stays at the nominal height, which
//!   only touches a wide nose's ridge (not reached by a centred wheel);
//! * wing rail: a 72 mm head whose gauge face leaves the gauge line at the knuckle
//!   x_k = x_tp − N·flangeway and then diverges at 1/N; its own top is h = raise + c·(y − y_f − r_w)
//!   with a corner r_w at its face y_f, and it is machined down to the through top wherever that is
//!   lower. Before `wing_raise_start` it is the plain 60E1 head, blended in over `wing_raise_length`.

use super::rail::{head_60e1, Prepared, RoundedEdge};
use super::search::{Part, Sections};
use crate::scenario::{CrossingDesign, RampShape};

/// Head width of the wing rail [m] (60E1).
const WING_HEAD_WIDTH: f64 = 0.072;

/// A design with its derived positions, ready to give sections.
#[derive(Debug, Clone)]
pub struct DesignSurface {
    d: CrossingDesign,
    /// Gauge face of the through route [m].
    y_g: f64,
    /// Actual point (nose tip) [m].
    x_ap: f64,
    /// Knuckle: where the wing rail leaves the gauge line [m].
    x_k: f64,
    /// The through route's machined top with its gauge corner.
    through: RoundedEdge,
}

impl DesignSurface {
    pub fn new(d: &CrossingDesign) -> Self {
        let y_g = -d.gauge_face_offset;
        let x_tp = d.theoretical_point;
        Self {
            d: d.clone(),
            y_g,
            x_ap: x_tp + d.angle_n * d.nose_tip_width,
            x_k: x_tp - d.angle_n * d.flangeway_width,
            through: RoundedEdge { face: y_g, side: 1.0, radius: d.gauge_corner_radius, a: 0.0, slope: d.cross_slope },
        }
    }

    /// Position of the nose tip (actual point) [m].
    pub fn actual_point(&self) -> f64 {
        self.x_ap
    }

    /// Lowering L(x) of the flat-cut nose top below the nominal surface [m] (x ≥ actual point).
    pub fn nose_lowering(&self, x: f64) -> f64 {
        let d = &self.d;
        let u = x - self.x_ap;
        let xi = (u / d.nose_ramp_length).clamp(0.0, 1.0);
        let ramp = match d.nose_ramp_shape {
            RampShape::Linear => 1.0 - xi,
            RampShape::Cosine => 0.5 * (1.0 + (std::f64::consts::PI * xi).cos()),
        };
        let c = (1.0 - u / d.nose_chamfer_length).clamp(0.0, 1.0);
        d.nose_tip_lowering * ramp + d.nose_chamfer_depth * c * c
    }

    /// Gauge face of the wing rail at x [m].
    pub fn wing_face(&self, x: f64) -> f64 {
        self.y_g + (x - self.x_k).max(0.0) / self.d.angle_n
    }

    /// Diverging route's face of the nose at x [m].
    pub fn nose_field_face(&self, x: f64) -> f64 {
        self.y_g + (x - self.d.theoretical_point) / self.d.angle_n
    }

    /// Height (up) of the wing rail at (x, y) [m]; `None` where there is no wing-rail material.
    pub fn wing_height(&self, x: f64, y: f64) -> Option<f64> {
        self.wing_at(x).height(y)
    }

    /// Height (up) of the nose at (x, y) [m]; `None` where there is no nose material.
    pub fn nose_height(&self, x: f64, y: f64) -> Option<f64> {
        self.nose_at(x)?.height(y)
    }

    /// The wing rail's section at x, prepared for many lateral positions.
    fn wing_at(&self, x: f64) -> WingSection {
        let d = &self.d;
        let y_f = self.wing_face(x);
        let a = d.wing_rail_raise - d.cross_slope * (y_f + d.wing_corner_radius);
        let gauge = RoundedEdge { face: y_f, side: 1.0, radius: d.wing_corner_radius, a, slope: d.cross_slope };
        let field = RoundedEdge { face: y_f + WING_HEAD_WIDTH, side: -1.0, radius: d.gauge_corner_radius, a, slope: d.cross_slope };
        WingSection {
            blend: blend(x, d.wing_raise_start, d.wing_raise_length),
            through: self.through.prepared(),
            gauge: gauge.prepared(),
            field: field.prepared(),
        }
    }

    /// The nose's section at x; `None` before the tip.
    fn nose_at(&self, x: f64) -> Option<NoseSection> {
        if x < self.x_ap {
            return None;
        }
        let d = &self.d;
        let y_nf = self.nose_field_face(x);
        let diverging = RoundedEdge {
            face: y_nf,
            side: -1.0,
            radius: d.gauge_corner_radius,
            a: d.cross_slope * (y_nf - d.gauge_face_offset),
            slope: -d.cross_slope,
        };
        let (flat, rho) = (-self.nose_lowering(x), d.nose_cut_edge_radius);
        Some(NoseSection { through: self.through.cut_flat(flat, rho), diverging: diverging.cut_flat(flat, rho) })
    }
}

/// A wing-rail section at one x.
struct WingSection {
    /// 0: plain 60E1 head, 1: crossing top.
    blend: f64,
    through: Prepared,
    gauge: Prepared,
    field: Prepared,
}

impl WingSection {
    fn height(&self, y: f64) -> Option<f64> {
        let crossing = || Some(self.through.height(y)?.min(self.gauge.height(y)?).min(self.field.height(y)?));
        let plain = || head_60e1(y).map(|z| -z);
        let b = self.blend;
        if b <= 0.0 {
            plain()
        } else if b >= 1.0 {
            crossing()
        } else {
            Some((1.0 - b) * plain()? + b * crossing()?)
        }
    }
}

/// A nose section at one x.
struct NoseSection {
    through: Prepared,
    diverging: Prepared,
}

impl NoseSection {
    fn height(&self, y: f64) -> Option<f64> {
        Some(self.through.height(y)?.min(self.diverging.height(y)?))
    }
}

impl DesignSurface {
    /// z (down; `INFINITY` without material) of a part, or of the plain head for `None`, at x for
    /// the lateral positions `y_of(j)`; the section is prepared once.
    fn fill_with(&self, part: Option<Part>, x: f64, y_of: impl Fn(usize) -> f64, z: &mut [f64]) {
        let put = |z: &mut [f64], h: &dyn Fn(f64) -> Option<f64>| {
            for (j, zj) in z.iter_mut().enumerate() {
                *zj = h(y_of(j)).map_or(f64::INFINITY, |h| -h);
            }
        };
        match part {
            Some(Part::Wing) => {
                let w = self.wing_at(x);
                put(z, &|y| w.height(y));
            }
            Some(Part::Nose) => match self.nose_at(x) {
                Some(n) => put(z, &|y| n.height(y)),
                None => z.fill(f64::INFINITY),
            },
            None => put(z, &|y| head_60e1(y).map(|z| -z)),
        }
    }
}

/// 0 before `start`, 1 after `start + length`, a cosine in between.
fn blend(x: f64, start: f64, length: f64) -> f64 {
    let xi = ((x - start) / length).clamp(0.0, 1.0);
    0.5 * (1.0 - (std::f64::consts::PI * xi).cos())
}

impl Sections for DesignSurface {
    fn fill(&self, part: Part, x: f64, y0: f64, dy: f64, z: &mut [f64]) {
        self.fill_with(Some(part), x, |j| y0 + j as f64 * dy, z);
    }

    fn fill_reference(&self, y0: f64, dy: f64, z: &mut [f64]) {
        self.fill_with(None, 0.0, |j| y0 + j as f64 * dy, z);
    }

    fn fill_at(&self, part: Option<Part>, x: f64, ys: &[f64], z: &mut [f64]) {
        self.fill_with(part, x, |j| ys.get(j).copied().unwrap_or(f64::NAN), z);
    }

    fn nose_tip(&self) -> Option<f64> {
        Some(self.x_ap)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uk() -> DesignSurface {
        DesignSurface::new(&CrossingDesign::default())
    }

    /// Plan geometry: nose width and wing offset grow at 1/N, the flangeway stays constant.
    #[test]
    fn plan_geometry_follows_the_crossing_angle() {
        let s = uk();
        let d = CrossingDesign::default();
        let w = |x: f64| s.nose_field_face(x) - s.y_g;
        assert!((w(0.5) - w(0.3) - 0.2 / d.angle_n).abs() < 1e-12);
        assert!((w(s.actual_point()) - d.nose_tip_width).abs() < 1e-12);
        for x in [0.2, 0.5, 1.0] {
            assert!((s.wing_face(x) - s.nose_field_face(x) - d.flangeway_width).abs() < 1e-12);
        }
        assert_eq!(s.wing_face(-0.5), s.y_g);
    }

    /// Far from the crossing the wing is the plain 60E1 head.
    #[test]
    fn plain_head_before_the_raise() {
        let s = uk();
        for y in [-0.03, -0.01, 0.0, 0.02] {
            assert_eq!(s.wing_height(-0.9, y), head_60e1(y).map(|z| -z));
        }
        assert_eq!(s.nose_height(0.0, -0.02), None);
    }

    /// Between the raise and the nose tip the wing top is the through route's 1:20 plane.
    #[test]
    fn machined_top_is_the_cross_slope_plane() {
        let s = uk();
        for y in [-0.015, 0.0, 0.02, 0.03] {
            let h = s.wing_height(-0.5, y).unwrap();
            assert!((h - 0.05 * y).abs() < 1e-12, "y {y}: {h}");
        }
        // past the nose tip the wing's own top lies below the plane and keeps its height at the edge
        let y_f = s.wing_face(0.3);
        let edge = |x: f64| s.wing_height(x, s.wing_face(x) + 0.005).unwrap();
        assert!((edge(0.3) - 0.0014).abs() < 1e-9);
        assert!((edge(0.4) - edge(0.3)).abs() < 1e-12);
        assert!(s.wing_height(0.3, y_f + 0.01).unwrap() < 0.05 * (y_f + 0.01));
    }

    /// The nose is cut flat at −L(x) and reaches the through plane after the ramp.
    #[test]
    fn nose_top_is_the_flat_cut_then_the_planes() {
        let s = uk();
        let d = CrossingDesign::default();
        let x = s.actual_point() + 0.1;
        let l = s.nose_lowering(x);
        assert!((l - d.nose_tip_lowering * (1.0 - 0.1 / d.nose_ramp_length)).abs() < 1e-12);
        let top = (0..200).filter_map(|k| s.nose_height(x, -0.035 + k as f64 * 1e-4)).fold(f64::MIN, f64::max);
        assert!((top + l).abs() < 1e-12, "{top} {l}");
        let x_end = s.actual_point() + d.nose_ramp_length + 0.1;
        assert!((s.nose_height(x_end, -0.015).unwrap() + 0.05 * 0.015).abs() < 1e-12);
        assert!(s.nose_lowering(s.actual_point()) > d.nose_tip_lowering + d.nose_chamfer_depth - 1e-12);
    }
}
