//! The kinematic contact search: for every wheel-centre position x and every rail part, the smallest
//! vertical wheel drop that brings the wheel into touch with that part,
//!
//!   g(x) = min over Δs, y of [ z(x + Δs, y) − f(y − dy) + R − √(R² − Δs²) ] − g_plain,
//!
//! with z the rail surface (down positive), f the wheel's radius increase, dy the lateral offset, R
//! the nominal rolling radius and g_plain the same minimum on the plain rail (physics-reference §12).
//!
//! Because the longitudinal lift R − √(R² − Δs²) does not depend on y, the minimum separates: first
//! the sectional gap G(x) = min_y [z(x, y) − f] on an x grid extended by the search window, then a
//! one-dimensional minimum over Δs of G(x + Δs) + lift(Δs). The wheel is sampled once on the lateral
//! grid, and all buffers are allocated before the loops. Each sectional minimum is refined on 1/8 of
//! the lateral step around the best grid point (contacts on kinks, such as the cut nose top, would
//! otherwise step with the grid); local radii come from a parabola fitted over ±2 mm.

use super::wheel::WheelSamples;

/// One part of the crossing rail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    Wing,
    Nose,
}

impl Part {
    pub const ALL: [Part; 2] = [Part::Wing, Part::Nose];

    pub fn name(self) -> &'static str {
        match self {
            Part::Wing => "wing",
            Part::Nose => "nose",
        }
    }
}

/// Anything that gives rail cross-sections: a parametric design or interpolated slices.
pub trait Sections {
    /// Surface heights z (down positive, `f64::INFINITY` where there is no material) of `part` at `x`
    /// on the lateral grid y_j = y0 + j·dy [m].
    fn fill(&self, part: Part, x: f64, y0: f64, dy: f64, z: &mut [f64]);
    /// The plain rail that sets the wheel's reference height, on the same kind of grid.
    fn fill_reference(&self, y0: f64, dy: f64, z: &mut [f64]);
    /// z of `part` (or of the plain rail for `None`) at the lateral positions `ys` (increasing),
    /// for refining a minimum between grid points.
    fn fill_at(&self, part: Option<Part>, x: f64, ys: &[f64], z: &mut [f64]);
    /// Position of the nose tip [m], when known.
    fn nose_tip(&self) -> Option<f64> {
        None
    }
}

/// Gaps larger than this are reported as this value [m]: the part is out of reach (or absent).
pub const GAP_CAP: f64 = 0.05;
/// The Δs window reaches the distance at which the wheel's longitudinal lift is this large [m];
/// rail parts that stand higher than this relative to the point under the wheel centre do not exist
/// on a crossing.
pub const LIFT_REACH: f64 = 0.02;
/// Largest magnitude of a reported transverse radius [m]; flatter surfaces report ±this.
pub const RADIUS_CAP: f64 = 1000.0;
/// Half width of the lateral window over which the local curvature is fitted [m].
pub const CURVATURE_HALF_WIDTH: f64 = 0.002;
/// Sub-steps per lateral step when refining a sectional minimum (contacts on kinks need it).
const REFINE: usize = 8;

/// Numerical settings of one search.
#[derive(Debug, Clone, Copy)]
pub struct Grid {
    /// First wheel-centre position [m].
    pub x_start: f64,
    /// Step of the wheel centre [m].
    pub x_step: f64,
    /// Number of wheel-centre positions.
    pub n_x: usize,
    /// Lateral offset of the wheelset, positive to the field side [m].
    pub lateral_offset: f64,
    /// Nominal rolling radius [m].
    pub wheel_radius: f64,
}

/// Result of the search for one part, on the x grid.
#[derive(Debug, Clone, Default)]
pub struct PartResult {
    pub gap: Vec<f64>,
    pub contact_y: Vec<f64>,
    /// Longitudinal distance of the contact point ahead of the wheel centre [m].
    pub contact_dx: Vec<f64>,
    pub rail_radius: Vec<f64>,
    pub wheel_radius: Vec<f64>,
}

/// Searches every part; `Err` with a message when the wheel never meets the plain rail.
pub fn search(sections: &dyn Sections, wheel: &WheelSamples, grid: &Grid) -> Result<Vec<PartResult>, String> {
    let ny = wheel.f.len();
    let dy = wheel.ds;
    // The rail point under wheel coordinate s_j: the wheelset moved by +offset carries it there.
    let y0 = wheel.s0 + grid.lateral_offset;
    let m = ((CURVATURE_HALF_WIDTH / dy).round() as usize).max(1);
    // the wheel surface is z = f − const (down positive): convex towards the rail where f'' < 0
    let wheel_radii: Vec<f64> = (0..ny).map(|j| radius_from(curvature(&wheel.f, j, m, dy).map(|k| -k))).collect();

    let mut z = vec![0.0; ny];
    sections.fill_reference(y0, dy, &mut z);
    let (g_plain, j_plain) = sectional_min(&z, &wheel.f);
    let (g_plain, _) = refine(sections, wheel, None, 0.0, y0, j_plain, g_plain, grid.lateral_offset);
    if !g_plain.is_finite() {
        return Err("the wheel does not touch the plain rail: check the lateral offset and the profiles".into());
    }

    let r = grid.wheel_radius;
    let reach = (2.0 * r * LIFT_REACH).sqrt().min(0.9 * r);
    let k_max = ((reach / grid.x_step).ceil() as usize).min(100_000);
    let lift: Vec<f64> = (0..=k_max)
        .map(|k| {
            let s = k as f64 * grid.x_step;
            r - (r * r - s * s).max(0.0).sqrt()
        })
        .collect();
    let n_ext = grid.n_x + 2 * k_max;
    let x_ext0 = grid.x_start - k_max as f64 * grid.x_step;

    let mut sec_gap = vec![0.0; n_ext];
    let mut sec_j = vec![0usize; n_ext];
    let mut sec_y = vec![0.0; n_ext];
    let mut sec_rail_r = vec![0.0; n_ext];
    let mut out = Vec::with_capacity(Part::ALL.len());
    for part in Part::ALL {
        for i in 0..n_ext {
            let x = x_ext0 + i as f64 * grid.x_step;
            sections.fill(part, x, y0, dy, &mut z);
            let (g, j) = sectional_min(&z, &wheel.f);
            sec_rail_r[i] = if g.is_finite() { radius_from(curvature(&z, j, m, dy)) } else { 0.0 };
            let (g, y) = refine(sections, wheel, Some(part), x, y0, j, g, grid.lateral_offset);
            sec_gap[i] = g;
            sec_j[i] = j;
            sec_y[i] = y;
        }
        let g_lo = sec_gap.iter().copied().fold(f64::INFINITY, f64::min);
        let mut res = PartResult {
            gap: Vec::with_capacity(grid.n_x),
            contact_y: Vec::with_capacity(grid.n_x),
            contact_dx: Vec::with_capacity(grid.n_x),
            rail_radius: Vec::with_capacity(grid.n_x),
            wheel_radius: Vec::with_capacity(grid.n_x),
        };
        for i in 0..grid.n_x {
            let c = i + k_max;
            // ties keep the point nearest to the wheel centre
            let (mut best, mut best_i) = (sec_gap[c], c);
            for (k, l) in lift.iter().enumerate().skip(1) {
                if g_lo + l >= best {
                    break; // no section, however high, can beat `best` from this far away
                }
                for ci in [c + k, c - k] {
                    let v = sec_gap[ci] + l;
                    if v < best {
                        best = v;
                        best_i = ci;
                    }
                }
            }
            let gap = best - g_plain;
            if gap.is_finite() && gap < GAP_CAP {
                let j = sec_j[best_i];
                res.gap.push(gap);
                res.contact_y.push(sec_y[best_i]);
                res.contact_dx.push((best_i as f64 - c as f64) * grid.x_step);
                res.rail_radius.push(sec_rail_r[best_i]);
                res.wheel_radius.push(wheel_radii.get(j).copied().unwrap_or(0.0));
            } else {
                res.gap.push(GAP_CAP);
                res.contact_y.push(0.0);
                res.contact_dx.push(0.0);
                res.rail_radius.push(0.0);
                res.wheel_radius.push(0.0);
            }
        }
        out.push(res);
    }
    Ok(out)
}

/// Refines the grid minimum `g` at sample `j` over the neighbouring lateral steps; returns the
/// refined minimum and where it lies (rail y).
#[allow(clippy::too_many_arguments)]
fn refine(
    sections: &dyn Sections,
    wheel: &WheelSamples,
    part: Option<Part>,
    x: f64,
    y0: f64,
    j: usize,
    g: f64,
    offset: f64,
) -> (f64, f64) {
    let dy = wheel.ds;
    let yj = y0 + j as f64 * dy;
    if !g.is_finite() {
        return (g, yj);
    }
    let (mut best, mut at) = (g, yj);
    let mut ys = [0.0; 2 * REFINE];
    for (k, y) in ys.iter_mut().enumerate() {
        // yj − dy … yj + dy without yj itself, increasing
        let q = k as f64 - REFINE as f64 + if k >= REFINE { 1.0 } else { 0.0 };
        *y = yj + q * dy / REFINE as f64;
    }
    let mut z = [0.0; 2 * REFINE];
    sections.fill_at(part, x, &ys, &mut z);
    for (y, zk) in ys.iter().zip(&z) {
        if let Some(f) = wheel.f_at(y - offset) {
            let v = zk - f;
            if v < best {
                best = v;
                at = *y;
            }
        }
    }
    (best, at)
}

/// min_j (z_j − f_j) and its index; infinite when no sample has material.
fn sectional_min(z: &[f64], f: &[f64]) -> (f64, usize) {
    let mut best = f64::INFINITY;
    let mut at = 0;
    for (j, (zj, fj)) in z.iter().zip(f).enumerate() {
        let v = zj - fj;
        if v < best {
            best = v;
            at = j;
        }
    }
    (best, at)
}

/// Curvature v''/(1 + v'²)^1.5 [1/m] of a least-squares parabola through the finite samples
/// v_{j−m..j+m} (spacing h); `None` with fewer than three of them.
pub fn curvature(v: &[f64], j: usize, m: usize, h: f64) -> Option<f64> {
    let lo = j.saturating_sub(m);
    let hi = (j + m).min(v.len().saturating_sub(1));
    // sums of u^k and u^k v over the window, u in units of h about sample j
    let (mut s0, mut s1, mut s2, mut s3, mut s4, mut t0, mut t1, mut t2) = (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let vj = *v.get(j)?;
    for (i, &vi) in v.iter().enumerate().take(hi + 1).skip(lo) {
        if !vi.is_finite() {
            continue;
        }
        let u = i as f64 - j as f64;
        let w = (vi - if vj.is_finite() { vj } else { 0.0 }) / h;
        let u2 = u * u;
        s0 += 1.0;
        s1 += u;
        s2 += u2;
        s3 += u2 * u;
        s4 += u2 * u2;
        t0 += w;
        t1 += u * w;
        t2 += u2 * w;
    }
    if s0 < 3.0 {
        return None;
    }
    // normal equations for w = a + b u + c u² (w and u in units of h)
    let det = s0 * (s2 * s4 - s3 * s3) - s1 * (s1 * s4 - s2 * s3) + s2 * (s1 * s3 - s2 * s2);
    if det.abs() < 1e-12 {
        return None;
    }
    let b = (s0 * (t1 * s4 - s3 * t2) - t0 * (s1 * s4 - s2 * s3) + s2 * (s1 * t2 - t1 * s2)) / det;
    let c = (s0 * (s2 * t2 - t1 * s3) - s1 * (s1 * t2 - t1 * s2) + t0 * (s1 * s3 - s2 * s2)) / det;
    // back to metres: v'' = 2c/h (w was divided by h once), v' = b
    Some(2.0 * c / h / (1.0 + b * b).powf(1.5))
}

/// Radius 1/κ capped at ±[`RADIUS_CAP`]; a sharp edge (no fit possible) reports 1 mm.
fn radius_from(kappa: Option<f64>) -> f64 {
    match kappa {
        None => 1e-3,
        Some(k) if k.abs() * RADIUS_CAP <= 1.0 => RADIUS_CAP.copysign(if k == 0.0 { 1.0 } else { k }),
        Some(k) => 1.0 / k,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curvature_of_a_circle() {
        let r = 0.3;
        let h = 0.0005;
        let v: Vec<f64> = (0..41).map(|i| {
            let y = (i as f64 - 20.0) * h + 0.01;
            r - (r * r - y * y).sqrt()
        }).collect();
        let k = curvature(&v, 20, 4, h).unwrap();
        assert!((1.0 / k - r).abs() < 1e-3 * r, "{}", 1.0 / k);
        // a straight line has no curvature; a one-sided window still fits
        let line: Vec<f64> = (0..20).map(|i| 0.05 * i as f64 * h).collect();
        assert!(curvature(&line, 0, 4, h).unwrap().abs() < 1e-9);
        assert_eq!(radius_from(Some(0.0)), RADIUS_CAP);
        assert_eq!(radius_from(None), 1e-3);
    }

    /// A flat rail under a wheel: the gap is zero and the contact is straight under the centre.
    struct Flat(f64);
    impl Sections for Flat {
        fn fill(&self, _: Part, _: f64, _: f64, _: f64, z: &mut [f64]) {
            z.fill(self.0);
        }
        fn fill_reference(&self, _: f64, _: f64, z: &mut [f64]) {
            z.fill(0.0);
        }
        fn fill_at(&self, part: Option<Part>, _: f64, _: &[f64], z: &mut [f64]) {
            z.fill(if part.is_some() { self.0 } else { 0.0 });
        }
    }

    fn flat_wheel() -> WheelSamples {
        let profile = crate::scenario::WheelProfile::Measured { points: vec![[-0.01, 0.0], [0.0, 0.0], [0.01, 0.0]] };
        WheelSamples::new(&profile, 0.0005).unwrap()
    }

    #[test]
    fn flat_rail_gives_its_height() {
        let g = Grid { x_start: 0.0, x_step: 0.001, n_x: 11, lateral_offset: 0.0, wheel_radius: 0.46 };
        let r = search(&Flat(0.001), &flat_wheel(), &g).unwrap();
        for p in &r {
            assert!(p.gap.iter().all(|&v| (v - 0.001).abs() < 1e-15));
            assert!(p.contact_dx.iter().all(|&d| d == 0.0));
        }
    }

    /// A step up in the rail ahead: the wheel climbs it along its circle, h = R − √(R² − Δs²) before
    /// the edge, exactly (the closed form of a wheel rolling onto a kerb).
    struct Step {
        at: f64,
        height: f64,
    }
    impl Sections for Step {
        fn fill(&self, _: Part, x: f64, _: f64, _: f64, z: &mut [f64]) {
            z.fill(if x >= self.at { -self.height } else { 0.0 });
        }
        fn fill_reference(&self, _: f64, _: f64, z: &mut [f64]) {
            z.fill(0.0);
        }
        fn fill_at(&self, part: Option<Part>, x: f64, _: &[f64], z: &mut [f64]) {
            z.fill(if part.is_some() && x >= self.at { -self.height } else { 0.0 });
        }
    }

    #[test]
    fn wheel_climbs_a_step_along_its_circle() {
        let (r, h, dx) = (0.46, 0.002, 0.0005);
        let g = Grid { x_start: -0.1, x_step: dx, n_x: 201, lateral_offset: 0.0, wheel_radius: r };
        let res = search(&Step { at: 0.0, height: h }, &flat_wheel(), &g).unwrap();
        for (i, &gap) in res[0].gap.iter().enumerate() {
            let x = -0.1 + i as f64 * dx;
            let d = -x; // distance from the wheel centre to the step edge
            let expected = if d <= 0.0 { -h } else { (r - (r * r - d * d).sqrt() - h).min(0.0) };
            assert!((gap - expected).abs() < 1e-12, "x {x}: {gap} vs {expected}");
        }
    }
}
