//! Rail head shapes: the 60E1 (UIC60) head from its arcs, and the rounded-corner head top the
//! parametric crossing is built from.
//!
//! Heights here are `z` [m] measured **down** from the nominal running surface (CONTACT's rail
//! convention); `None` means no rail material at that lateral position.

/// Half width of the 60E1 head at its vertical tangents [m] (head width 72.0 mm).
pub const HEAD_HALF_WIDTH_60E1: f64 = 0.036017;

/// The 60E1 head, vertical (no cant), symmetric about y = 0, z down from the crown top [m]
/// (physics-reference §6.5): crown R300, shoulders R80, gauge/field corners R13, vertical sides
/// below the corners' vertical tangents.
pub fn head_60e1(y: f64) -> Option<f64> {
    let a = y.abs() * 1e3;
    let arc = |r: f64, yc: f64, zc: f64| zc - (r * r - (a - yc) * (a - yc)).max(0.0).sqrt();
    let z = if a <= 10.50 {
        arc(300.0, 0.0, 300.0)
    } else if a <= 25.99 {
        arc(80.0, 7.700, 80.135)
    } else if a <= HEAD_HALF_WIDTH_60E1 * 1e3 {
        arc(13.0, 23.017, 14.909)
    } else {
        return None;
    };
    Some(z * 1e-3)
}

/// A straight head top with one rounded corner down to a vertical face: the building block of the
/// parametric crossing sections. Heights `h` are **up** positive here (the line is h = a + s·y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoundedEdge {
    /// Lateral position of the vertical face [m].
    pub face: f64,
    /// +1 when the material lies at y > face (a gauge-side face of a rail to its right), −1 when at y < face.
    pub side: f64,
    /// Corner radius [m], tangent to the face and to the top line.
    pub radius: f64,
    /// Top line height at y = 0 [m].
    pub a: f64,
    /// Top line slope dh/dy [-].
    pub slope: f64,
}

impl RoundedEdge {
    /// Height (up) of the top at `y`, or `None` on the side of the face without material.
    pub fn height(&self, y: f64) -> Option<f64> {
        self.prepared().height(y)
    }

    /// The corner circle and tangent point, computed once for many evaluations.
    pub fn prepared(&self) -> Prepared {
        let r = self.radius.max(0.0);
        let k = (1.0 + self.slope * self.slope).sqrt();
        let yc = self.face + self.side * r;
        Prepared { e: *self, yc, hc: self.a + self.slope * yc - r * k, yt: yc - r * self.slope / k, fillet: None }
    }

    /// This top cut flat at height `flat` (up), with the cut's edge rounded by a circle of radius
    /// `rho` rolling between the flat and the corner arc (a fillet); a plain `min(top, flat)` where
    /// the flat does not meet the arc or `rho` is not smaller than the corner radius.
    pub fn cut_flat(&self, flat: f64, rho: f64) -> Prepared {
        let mut p = self.prepared();
        p.fillet = Some(Fillet { flat, yf: f64::NAN, hf: f64::NAN, rho: 0.0, y_arc: f64::NAN });
        let r = self.radius;
        if !(rho > 0.0 && rho < r) {
            return p;
        }
        let hf = flat - rho;
        let d2 = (r - rho) * (r - rho) - (hf - p.hc) * (hf - p.hc);
        if d2 <= 0.0 {
            return p;
        }
        let yf = p.yc - self.side * d2.sqrt();
        // the fillet touches the arc on the line through both centres
        let y_arc = p.yc + (yf - p.yc) * r / (r - rho);
        if self.side * (y_arc - p.yt) > 0.0 || self.side * (y_arc - self.face) < 0.0 {
            return p; // the flat meets the straight top, not the corner
        }
        p.fillet = Some(Fillet { flat, yf, hf, rho, y_arc });
        p
    }
}

/// A flat cut of a [`RoundedEdge`], with its fillet when there is one.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Fillet {
    flat: f64,
    yf: f64,
    hf: f64,
    rho: f64,
    y_arc: f64,
}

/// A [`RoundedEdge`] (optionally cut flat) with its derived geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prepared {
    e: RoundedEdge,
    yc: f64,
    hc: f64,
    yt: f64,
    fillet: Option<Fillet>,
}

impl Prepared {
    /// Height (up) at `y`, or `None` on the side of the face without material.
    pub fn height(&self, y: f64) -> Option<f64> {
        let e = &self.e;
        if e.side * (y - e.face) < 0.0 {
            return None;
        }
        let mut h = if e.radius <= 0.0 || e.side * (y - self.yt) >= 0.0 {
            e.a + e.slope * y
        } else {
            let dy = y - self.yc;
            self.hc + (e.radius * e.radius - dy * dy).max(0.0).sqrt()
        };
        if let Some(f) = &self.fillet {
            h = h.min(f.flat);
            if f.rho > 0.0 {
                let inside = if e.side > 0.0 { y >= f.y_arc && y <= f.yf } else { y <= f.y_arc && y >= f.yf };
                if inside {
                    let dy = y - f.yf;
                    h = h.min(f.hf + (f.rho * f.rho - dy * dy).max(0.0).sqrt());
                }
            }
        }
        Some(h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The arcs meet at the published tangency points (physics-reference §6.5).
    #[test]
    fn arcs_meet_at_their_tangency_points() {
        let z = |y_mm: f64| head_60e1(y_mm * 1e-3).unwrap() * 1e3;
        assert!(z(0.0).abs() < 1e-12);
        assert!((z(10.50) - 0.18).abs() < 0.01);
        assert!((z(25.99) - 2.25).abs() < 0.01);
        assert!((z(-25.99) - 2.25).abs() < 0.01);
        assert!((z(36.0) - 14.909).abs() < 0.8);
        // continuity and equal slopes across the joints
        for b in [10.50, 25.99] {
            let (l, r) = (z(b - 1e-6), z(b + 1e-6));
            assert!((l - r).abs() < 2e-3, "jump at {b}: {l} {r}");
            let sl = (z(b - 1e-3) - z(b - 2e-3)) / 1e-3;
            let sr = (z(b + 2e-3) - z(b + 1e-3)) / 1e-3;
            assert!((sl - sr).abs() < 2e-3, "kink at {b}: {sl} {sr}");
        }
        assert!(head_60e1(0.0361).is_none());
    }

    /// A rounded edge on a flat top: the corner is a quarter circle.
    #[test]
    fn rounded_edge_is_a_circle_on_a_flat_top() {
        let e = RoundedEdge { face: 0.0, side: 1.0, radius: 0.01, a: 0.0, slope: 0.0 };
        assert_eq!(e.height(-0.001), None);
        assert!((e.height(0.0).unwrap() + 0.01).abs() < 1e-12);
        assert!((e.height(0.005).unwrap() - (-0.01 + (1e-4f64 - 0.25e-4).sqrt())).abs() < 1e-12);
        assert_eq!(e.height(0.02), Some(0.0));
        let m = RoundedEdge { side: -1.0, ..e };
        assert_eq!(m.height(0.001), None);
        assert!((m.height(-0.005).unwrap() - e.height(0.005).unwrap()).abs() < 1e-15);
    }

    /// The fillet is tangent to the flat and to the corner arc: the surface is continuous and lies
    /// between the uncut corner and the sharp cut.
    #[test]
    fn fillet_joins_flat_and_corner_smoothly() {
        let e = RoundedEdge { face: -0.0345, side: 1.0, radius: 0.0128, a: 0.0, slope: 0.05 };
        let flat = -0.0035;
        let mut prev: Option<(f64, f64)> = None;
        for i in 0..=2000 {
            let y = -0.0345 + i as f64 * 1e-5;
            let f = e.cut_flat(flat, 0.0065).height(y).unwrap();
            let sharp = e.height(y).unwrap().min(flat);
            assert!(f <= sharp + 1e-15, "y {y}");
            // continuous: no step larger than a slope of 1 allows, away from the near-vertical face
            if let (Some((pf, _)), true) = (prev, y > -0.031) {
                assert!((f - pf).abs() <= 1.01e-5, "jump at {y}: {pf} → {f}");
            }
            prev = Some((f, sharp));
        }
        // rounded: at the sharp kink the surface lies below the flat
        let kink = (0..20000).map(|i| -0.0345 + i as f64 * 1e-6).find(|&y| e.height(y).unwrap() >= flat).unwrap();
        assert!(e.cut_flat(flat, 0.0065).height(kink).unwrap() < flat - 5e-5);
        assert_eq!(e.cut_flat(flat, 0.0065).height(0.0), Some(flat));
    }

    /// On a sloped top the corner is tangent to the line: no jump or kink at the tangent point.
    #[test]
    fn rounded_edge_is_tangent_on_a_sloped_top() {
        let e = RoundedEdge { face: -0.0345, side: 1.0, radius: 0.0128, a: 0.0, slope: 0.05 };
        let k = (1.0f64 + 0.0025).sqrt();
        let yt = e.face + e.radius - e.radius * 0.05 / k;
        let h = |y: f64| e.height(y).unwrap();
        assert!((h(yt - 1e-7) - 0.05 * (yt - 1e-7)).abs() < 1e-12);
        let sl = (h(yt - 1e-7) - h(yt - 2e-7)) / 1e-7;
        assert!((sl - 0.05).abs() < 1e-3, "{sl}");
    }
}
