//! Interpolation in tabulated data, for every stage: where a query falls on an ascending abscissa,
//! and linear (or, for the rail receptance, 4-point Lagrange) values there, for `f64`, complex
//! numbers and [`Matrix2`] alike.
//!
//! What happens outside the table is the caller's choice and part of its physics: [`Bracket`] says
//! below / between / above and the caller holds the end value, refuses (`None`) or continues
//! (C ∝ 1/β beyond the wavenumber grid); [`interval`] always gives an interval, for callers that walk
//! from a hint, clamp the fraction or extrapolate.

use crate::linalg::Matrix2;
use num_complex::Complex64;
use std::ops::{Add, Mul, Sub};

/// Values that interpolate linearly: `a + (b − a) t`.
pub trait Linear: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<f64, Output = Self> {}
impl Linear for f64 {}
impl Linear for Complex64 {}
impl Linear for Matrix2 {}

/// a + (b − a) t.
#[inline]
pub fn lerp<T: Linear>(a: T, b: T, t: f64) -> T {
    a + (b - a) * t
}

/// Where x lies on ascending abscissae x_0 … x_{n−1}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bracket {
    /// x < x_0, x is NaN, or there are no abscissae.
    Below,
    /// x_i ≤ x < x_{i+1}, and t = (x − x_i)/(x_{i+1} − x_i) in [0, 1).
    Between(usize, f64),
    /// x ≥ x_{n−1}.
    Above,
}

/// Bisection of x in the ascending `xs`.
#[inline]
pub fn bracket(xs: &[f64], x: f64) -> Bracket {
    bracket_by(xs, x, |v| *v)
}

/// [`bracket`] on points sorted by `key` (e.g. the first column of (x, y) pairs).
#[inline]
pub fn bracket_by<P>(points: &[P], x: f64, key: impl Fn(&P) -> f64) -> Bracket {
    let p = points.partition_point(|q| key(q) <= x);
    if p == 0 {
        Bracket::Below
    } else if p >= points.len() {
        Bracket::Above
    } else {
        let (a, b) = (key(&points[p - 1]), key(&points[p]));
        Bracket::Between(p - 1, (x - a) / (b - a))
    }
}

impl Bracket {
    /// Linear between the values `vs` (one per abscissa), the end values outside; `None` without
    /// values.
    #[inline]
    pub fn held<T: Linear>(self, vs: &[T]) -> Option<T> {
        match self {
            Bracket::Below => vs.first().copied(),
            Bracket::Between(i, t) => Some(lerp(*vs.get(i)?, *vs.get(i + 1)?, t)),
            Bracket::Above => vs.last().copied(),
        }
    }
}

/// The interval i ∈ [0, n − 2] with x_i ≤ x < x_{i+1} by bisection: 0 below the table (and for NaN),
/// n − 2 at and above its last abscissa, 0 with fewer than two.
#[inline]
pub fn interval(xs: &[f64], x: f64) -> usize {
    xs.partition_point(|&v| v <= x).saturating_sub(1).min(xs.len().saturating_sub(2))
}

/// (x − x_i)/(x_{i+1} − x_i): outside [0, 1] beyond the interval (callers clamp or extrapolate).
#[inline]
pub fn fraction(xs: &[f64], i: usize, x: f64) -> f64 {
    (x - xs[i]) / (xs[i + 1] - xs[i])
}

/// 4-point Lagrange (cubic) interpolation on the nodes around x (linear with fewer than 4 nodes,
/// exact for cubics), the end values outside; `None` without values. `values` beyond `xs` are
/// ignored, and so are abscissae beyond `values`.
pub fn cubic_held<T: Linear + Default>(xs: &[f64], values: &[T], x: f64) -> Option<T> {
    let n = xs.len().min(values.len());
    if n == 0 {
        return None;
    }
    match bracket(&xs[..n], x) {
        Bracket::Below => values.first().copied(),
        Bracket::Above => values.get(n - 1).copied(),
        Bracket::Between(i, _) => Some(lagrange_on(&xs[..n], values, i + 1, x)),
    }
}

/// [`cubic_held`] at each of the increasing abscissae `x` (their interval walked, not searched).
pub fn cubic_held_along<T: Linear + Default>(xs: &[f64], values: &[T], x: impl IntoIterator<Item = f64>) -> Vec<T> {
    let n = xs.len().min(values.len());
    let xs = &xs[..n];
    // p: the number of abscissae ≤ x (bracket's partition point), non-decreasing along x.
    let mut p = 0;
    x.into_iter()
        .map(|x| {
            if n == 0 {
                return T::default();
            }
            if p > 0 && !(xs[p - 1] <= x) {
                p = xs.partition_point(|&q| q <= x);
            }
            while p < n && xs[p] <= x {
                p += 1;
            }
            if p == 0 {
                values[0]
            } else if p >= n {
                values[n - 1]
            } else {
                lagrange_on(xs, values, p, x)
            }
        })
        .collect()
}

/// The 4-point Lagrange interpolant at x on the interval [i − 1, i] of `xs` (n ≥ 2 nodes; fewer
/// than 4: all of them).
fn lagrange_on<T: Linear + Default>(xs: &[f64], values: &[T], i: usize, x: f64) -> T {
    let n = xs.len();
    // Interval [i − 1, i]; stencil of up to 4 nodes around it.
    let m = n.min(4);
    let start = (i - 1).saturating_sub(1).min(n - m);
    let nodes = &xs[start..start + m];
    let mut out = T::default();
    for (j, &xj) in nodes.iter().enumerate() {
        let mut w = 1.0;
        for (q, &xq) in nodes.iter().enumerate() {
            if q != j {
                let d = xj - xq;
                if d == 0.0 {
                    return values[i];
                }
                w *= (x - xq) / d;
            }
        }
        out = out + values[start + j] * w;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const XS: [f64; 4] = [0.0, 1.0, 2.0, 4.0];

    /// Walked along increasing abscissae, the interpolant is the searched one, bit for bit
    /// (below, between, on the nodes and above).
    #[test]
    fn cubic_along_is_cubic_held_at_each_abscissa() {
        let values = [1.0, -2.0, 0.5, 3.0];
        let x: Vec<f64> = (0..=60).map(|k| -0.5 + k as f64 * 0.08).chain([4.0, 4.0, 7.0]).collect();
        let along = cubic_held_along(&XS, &values, x.iter().copied());
        for (a, &x) in along.iter().zip(&x) {
            assert_eq!(a.to_bits(), cubic_held(&XS, &values, x).unwrap().to_bits(), "x = {x}");
        }
        assert_eq!(cubic_held_along(&XS[..2], &values, [0.5]), vec![cubic_held(&XS[..2], &values, 0.5).unwrap()]);
    }

    #[test]
    fn bracket_says_below_between_and_above() {
        assert_eq!(bracket(&XS, -0.5), Bracket::Below);
        assert_eq!(bracket(&XS, f64::NAN), Bracket::Below);
        assert_eq!(bracket(&[], 1.0), Bracket::Below);
        assert_eq!(bracket(&XS, 0.0), Bracket::Between(0, 0.0));
        assert_eq!(bracket(&XS, 1.0), Bracket::Between(1, 0.0));
        assert_eq!(bracket(&XS, 3.0), Bracket::Between(2, 0.5));
        assert_eq!(bracket(&XS, 4.0), Bracket::Above, "the last abscissa is the held end value");
        assert_eq!(bracket(&XS, 9.0), Bracket::Above);
        assert_eq!(bracket(&[1.0], 1.0), Bracket::Above);
        // Repeated abscissae: the interval after them, never one of zero width.
        assert_eq!(bracket(&[0.0, 1.0, 1.0, 2.0], 1.0), Bracket::Between(2, 0.0));
        let pairs = [(0.0, 5.0), (2.0, 7.0)];
        assert_eq!(bracket_by(&pairs, 0.5, |p| p.0), Bracket::Between(0, 0.25));
    }

    #[test]
    fn held_values_clamp_to_the_ends() {
        let v = [0.0, 10.0, 0.0, 20.0];
        let at = |x: f64| bracket(&XS, x).held(&v);
        assert_eq!(at(-1.0), Some(0.0));
        assert_eq!(at(0.5), Some(5.0));
        assert_eq!(at(3.0), Some(10.0));
        assert_eq!(at(4.0), Some(20.0));
        assert_eq!(at(1e9), Some(20.0));
        assert_eq!(at(f64::NAN), Some(0.0));
        assert_eq!(bracket(&[], 1.0).held::<f64>(&[]), None);
        // Fewer values than abscissae: None rather than a panic.
        assert_eq!(bracket(&XS, 3.0).held(&v[..2]), None);
        // Complex values and matrices interpolate entry by entry.
        let (a, b) = (Complex64::new(1.0, -2.0), Complex64::new(3.0, 2.0));
        assert_eq!(bracket(&XS, 0.25).held(&[a, b]), Some(Complex64::new(1.5, -1.0)));
        let (ma, mb) = (Matrix2::diag(a, b), Matrix2::diag(b, a));
        let m = bracket(&XS, 0.25).held(&[ma, mb]).unwrap();
        assert_eq!((m[0][0], m[1][1], m[0][1]), (Complex64::new(1.5, -1.0), Complex64::new(2.5, 1.0), Complex64::default()));
    }

    #[test]
    fn interval_is_clamped_for_extrapolating_callers() {
        assert_eq!(interval(&XS, -3.0), 0);
        assert_eq!(interval(&XS, f64::NAN), 0);
        assert_eq!(interval(&XS, 1.5), 1);
        assert_eq!(interval(&XS, 4.0), 2);
        assert_eq!(interval(&XS, 7.0), 2);
        assert_eq!(interval(&[1.0], 7.0), 0);
        assert_eq!(interval(&[], 7.0), 0);
        // The fraction continues the end intervals linearly.
        assert_eq!(fraction(&XS, interval(&XS, -3.0), -3.0), -3.0);
        assert_eq!(fraction(&XS, interval(&XS, 7.0), 7.0), 2.5);
    }

    #[test]
    fn cubic_is_exact_for_cubics_and_holds_the_ends() {
        let xs = [0.5, 1.0, 1.7, 2.0, 3.1, 4.0];
        let p = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x - 0.25 * x * x * x;
        let v: Vec<f64> = xs.iter().map(|&x| p(x)).collect();
        for x in [0.6, 1.0, 1.3, 2.5, 3.9] {
            let got = cubic_held(&xs, &v, x).unwrap();
            assert!((got - p(x)).abs() < 1e-13, "{x}: {got} vs {}", p(x));
        }
        assert_eq!(cubic_held(&xs, &v, 0.1), Some(v[0]));
        assert_eq!(cubic_held(&xs, &v, 4.0), Some(v[5]));
        assert_eq!(cubic_held(&xs, &v, 9.0), Some(v[5]));
        // Two nodes: linear; none: None.
        assert_eq!(cubic_held(&[0.0, 2.0], &[1.0, 3.0], 0.5), Some(1.5));
        assert_eq!(cubic_held::<f64>(&[], &[], 0.5), None);
        assert_eq!(cubic_held(&xs, &v[..0], 0.5), None);
        assert_eq!(cubic_held(&[], &v, 0.5), None);
    }
}
