//! Curves thinned to what a canvas can show: a time history of 9 151 points (the contact force) on
//! a chart 600 pixels wide draws 15 segments per pixel column, each a call from wasm into the
//! canvas, for nothing the eye can see (issue 27: the main thread's time per edit). Per pixel
//! column a solid line keeps its first, lowest, highest and last point, in order: the column shows
//! the same vertical extent, and the segments between columns are the original ones, so the line
//! drawn is the same at the canvas's resolution. The exports (SVG, CSV) and the data table use the
//! figure in full. Plain Rust, tested natively.

use crate::plots::{Figure, LineKind, Scale};

/// A curve is thinned when it has more than this many points per column.
const POINTS_PER_COLUMN: usize = 8;

/// `fig` with each dense solid curve of a linear x axis reduced to at most four points per column
/// of a plot `columns` device pixels wide; `None` when no curve needs it. Curves with markers,
/// dashes, bands or bars, and points out of x order, are left whole.
pub fn for_canvas(fig: &Figure, columns: usize) -> Option<Figure> {
    let columns = columns.max(1);
    if fig.x.scale != Scale::Linear {
        return None;
    }
    let dense = |c: &crate::plots::Curve| c.kind == LineKind::Solid && !c.markers && c.points.len() > POINTS_PER_COLUMN * columns;
    if !fig.curves.iter().any(dense) {
        return None;
    }
    let mut out = fig.clone();
    for c in out.curves.iter_mut().filter(|c| dense(c)) {
        let finite = || c.points.iter().map(|p| p.0).filter(|x| x.is_finite());
        let (lo, hi) = fig.x.fixed_range.unwrap_or_else(|| (finite().fold(f64::INFINITY, f64::min), finite().fold(f64::NEG_INFINITY, f64::max)));
        let (lo, hi) = (lo.min(hi), lo.max(hi));
        let increasing = c.points.windows(2).all(|w| !(w[0].0.is_finite() && w[1].0.is_finite()) || w[1].0 >= w[0].0);
        if !(hi > lo) || !increasing {
            continue;
        }
        c.points = min_max_per_column(&c.points, lo, (hi - lo) / columns as f64);
    }
    Some(out)
}

/// The points of each column `[lo + k·width, lo + (k+1)·width)` reduced to its first, lowest,
/// highest and last one (in their order); a point that is not finite breaks the line and is kept.
fn min_max_per_column(points: &[(f64, f64)], lo: f64, width: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(points.len().min(4096));
    // The open column: its index and the indices of its first, lowest, highest and last points.
    let mut open: Option<(i64, [usize; 4])> = None;
    let flush = |open: &mut Option<(i64, [usize; 4])>, out: &mut Vec<(f64, f64)>| {
        if let Some((_, mut k)) = open.take() {
            k.sort_unstable();
            for (j, &i) in k.iter().enumerate() {
                if j == 0 || i != k[j - 1] {
                    out.push(points[i]);
                }
            }
        }
    };
    for (i, &(x, y)) in points.iter().enumerate() {
        if !(x.is_finite() && y.is_finite()) {
            flush(&mut open, &mut out);
            out.push((x, y));
            continue;
        }
        let col = ((x - lo) / width).floor() as i64;
        match &mut open {
            Some((c, k)) if *c == col => {
                if y < points[k[1]].1 {
                    k[1] = i;
                }
                if y > points[k[2]].1 {
                    k[2] = i;
                }
                k[3] = i;
            }
            _ => {
                flush(&mut open, &mut out);
                open = Some((col, [i; 4]));
            }
        }
    }
    flush(&mut open, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plots::{Axis, Curve};

    fn figure(points: Vec<(f64, f64)>, kind: LineKind, scale: Scale) -> Figure {
        Figure {
            title: "t".into(),
            x: Axis::new("x", "x", scale, (0.0, 1.0)),
            y: Axis::new("y", "y", Scale::Linear, (0.0, 1.0)),
            curves: vec![Curve { scenario: 0, series: "s".into(), kind, points, markers: false, reference: false }],
            empty_message: String::new(),
            scenario_labels: vec!["current".into()],
            subtitle: None,
        }
    }

    /// A noisy signal of 9 151 points (the contact force's length) with a gap: per column the
    /// thinned line covers exactly the original's vertical extent, its points are original points
    /// in order, the ends, the gap and the segments across column edges are kept.
    #[test]
    fn a_dense_curve_keeps_every_columns_extent() {
        let n = 9151;
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let t = i as f64 * 1e-4;
                if i == 4000 {
                    (t, f64::NAN)
                } else {
                    (t, (t * 377.0).sin() * 1e5 + ((i * 7919) % 101) as f64 * 300.0)
                }
            })
            .collect();
        let columns = 600;
        let fig = figure(pts.clone(), LineKind::Solid, Scale::Linear);
        let thin = for_canvas(&fig, columns).expect("thinned");
        let got = &thin.curves[0].points;
        assert!(got.len() <= 4 * (columns + 2) + 1 && got.len() > 2 * columns, "{} points", got.len());
        assert_eq!((got[0], got[got.len() - 1]), (pts[0], pts[n - 1]));
        assert_eq!(got.iter().filter(|p| p.1.is_nan()).count(), 1);
        // A subsequence of the original.
        let mut j = 0;
        for p in got {
            while !(pts[j].0 == p.0 && (pts[j].1 == p.1 || (p.1.is_nan() && pts[j].1.is_nan()))) {
                j += 1;
                assert!(j < n, "a point that is not in the original");
            }
        }
        // The vertical extent of each column, from the segments that touch it: equal.
        let (lo, hi) = (pts[0].0, pts[n - 1].0);
        let w = (hi - lo) / columns as f64;
        let extent = |p: &[(f64, f64)]| {
            let mut e = vec![(f64::INFINITY, f64::NEG_INFINITY); columns + 1];
            for s in p.windows(2) {
                if !(s[0].1.is_finite() && s[1].1.is_finite()) {
                    continue;
                }
                let (a, b) = (((s[0].0 - lo) / w).floor() as usize, ((s[1].0 - lo) / w).floor() as usize);
                for col in a.min(columns)..=b.min(columns) {
                    let e = &mut e[col];
                    *e = (e.0.min(s[0].1.min(s[1].1)), e.1.max(s[0].1.max(s[1].1)));
                }
            }
            e
        };
        assert_eq!(extent(got), extent(&pts));
        // The table and the CSV keep every point: only the canvas's copy is thinned.
        assert_eq!(fig.curves[0].points.len(), n);
    }

    /// Short curves, dashed ones, log axes and x out of order are drawn whole.
    #[test]
    fn what_is_not_thinned() {
        let dense: Vec<(f64, f64)> = (0..10_000).map(|i| (i as f64, (i % 7) as f64)).collect();
        assert!(for_canvas(&figure(dense[..4000].to_vec(), LineKind::Solid, Scale::Linear), 600).is_none());
        assert!(for_canvas(&figure(dense.clone(), LineKind::Dashed, Scale::Linear), 600).is_none());
        assert!(for_canvas(&figure(dense.clone(), LineKind::Solid, Scale::Log), 600).is_none());
        let mut shuffled = dense.clone();
        shuffled.swap(10, 5000);
        assert_eq!(for_canvas(&figure(shuffled.clone(), LineKind::Solid, Scale::Linear), 600).unwrap().curves[0].points, shuffled);
        // A zoomed axis: the columns are those of the range shown.
        let mut zoomed = figure(dense, LineKind::Solid, Scale::Linear);
        zoomed.x.fixed_range = Some((0.0, 1000.0));
        let thin = for_canvas(&zoomed, 600).unwrap();
        assert_eq!(thin.curves[0].points.iter().filter(|p| p.0 < 1000.0).count(), 1000, "about 1.7 points per column in view: all kept");
    }
}
