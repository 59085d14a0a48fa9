//! The one 2×2 complex matrix of the crate: stage 2's receptances over the two contacts (seed
//! eq. 1–2), stage 3's rail receptance handed down to stage 2, and the P-SV stiffness blocks of the
//! layered soil (Kausel). Fixed size, `Copy`, no allocation; bigger systems use nalgebra.
//!
//! Serialised as its rows, `[[z00, z01], [z10, z11]]` with z = `[re, im]` (Results JSON and bincode).

use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::ops::{Add, AddAssign, Index, Mul, Sub};

type C = Complex64;

/// A 2×2 complex matrix, row major: `m[row][column]` (for receptances: rail 1, rail 2).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Matrix2(pub [[C; 2]; 2]);

impl Matrix2 {
    /// [[a, b], [c, d]].
    #[inline]
    pub const fn new(a: C, b: C, c: C, d: C) -> Self {
        Self([[a, b], [c, d]])
    }

    /// diag(a, d).
    #[inline]
    pub const fn diag(a: C, d: C) -> Self {
        Self::new(a, C::new(0.0, 0.0), C::new(0.0, 0.0), d)
    }

    /// From real entries (row major).
    #[inline]
    pub fn from_real(m: [[f64; 2]; 2]) -> Self {
        Self(m.map(|row| row.map(|v| C::new(v, 0.0))))
    }

    #[inline]
    pub fn det(&self) -> C {
        let m = &self.0;
        m[0][0] * m[1][1] - m[0][1] * m[1][0]
    }

    /// The inverse; `None` when the determinant is zero or not finite.
    #[inline]
    pub fn inverse(&self) -> Option<Self> {
        let d = self.det();
        if (d.re == 0.0 && d.im == 0.0) || !d.is_finite() {
            return None;
        }
        let m = &self.0;
        let r = C::new(1.0, 0.0) / d;
        Some(Self::new(m[1][1] * r, -m[0][1] * r, -m[1][0] * r, m[0][0] * r))
    }

    #[inline]
    pub fn transpose(&self) -> Self {
        let m = &self.0;
        Self::new(m[0][0], m[1][0], m[0][1], m[1][1])
    }

    /// Every entry finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.0.iter().flatten().all(|z| z.is_finite())
    }

    /// Frobenius norm.
    pub fn norm(&self) -> f64 {
        self.0.iter().flatten().map(|z| z.norm_sqr()).sum::<f64>().sqrt()
    }

    #[inline]
    fn zip(self, o: Self, f: impl Fn(C, C) -> C) -> Self {
        let (a, b) = (self.0, o.0);
        Self::new(f(a[0][0], b[0][0]), f(a[0][1], b[0][1]), f(a[1][0], b[1][0]), f(a[1][1], b[1][1]))
    }

    #[inline]
    fn map(self, f: impl Fn(C) -> C) -> Self {
        Self(self.0.map(|row| row.map(&f)))
    }
}

impl Index<usize> for Matrix2 {
    type Output = [C; 2];
    #[inline]
    fn index(&self, row: usize) -> &[C; 2] {
        &self.0[row]
    }
}

impl Add for Matrix2 {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        self.zip(o, |a, b| a + b)
    }
}

impl AddAssign for Matrix2 {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl Sub for Matrix2 {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        self.zip(o, |a, b| a - b)
    }
}

impl Mul for Matrix2 {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let (a, b) = (&self.0, &o.0);
        Self::new(
            a[0][0] * b[0][0] + a[0][1] * b[1][0],
            a[0][0] * b[0][1] + a[0][1] * b[1][1],
            a[1][0] * b[0][0] + a[1][1] * b[1][0],
            a[1][0] * b[0][1] + a[1][1] * b[1][1],
        )
    }
}

impl Mul<C> for Matrix2 {
    type Output = Self;
    #[inline]
    fn mul(self, s: C) -> Self {
        self.map(|a| a * s)
    }
}

impl Mul<f64> for Matrix2 {
    type Output = Self;
    #[inline]
    fn mul(self, s: f64) -> Self {
        self.map(|a| a * s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> C {
        C::new(re, im)
    }

    fn sample() -> Matrix2 {
        Matrix2::new(c(2.0, 1.0), c(-1.0, 0.5), c(0.25, -3.0), c(4.0, 0.0))
    }

    #[test]
    fn products_inverse_and_determinant_agree_with_the_definitions() {
        let a = sample();
        let b = Matrix2::new(c(0.0, 1.0), c(1.0, 1.0), c(-2.0, 0.0), c(0.5, -0.5));
        // (AB)_{ij} = Σ_k A_ik B_kj entry by entry.
        let ab = a * b;
        for i in 0..2 {
            for j in 0..2 {
                assert_eq!(ab[i][j], a[i][0] * b[0][j] + a[i][1] * b[1][j]);
            }
        }
        // det(AB) = det A det B; A A^-1 = A^-1 A = I.
        assert!((ab.det() - a.det() * b.det()).norm() < 1e-14 * ab.det().norm());
        let inv = a.inverse().unwrap();
        let one = Matrix2::diag(c(1.0, 0.0), c(1.0, 0.0));
        assert!((a * inv - one).norm() < 1e-15 && (inv * a - one).norm() < 1e-15, "{:?}", a * inv);
        assert_eq!(a.transpose().transpose(), a);
        assert_eq!(a.transpose()[0][1], a[1][0]);
        assert_eq!((a + b - b), a);
        assert_eq!(a * c(2.0, 0.0), a * 2.0);
        assert_eq!(a * 0.0 + a, a);
    }

    #[test]
    fn singular_and_non_finite_matrices_have_no_inverse() {
        let s = Matrix2::new(c(1.0, 1.0), c(2.0, 2.0), c(0.5, 0.5), c(1.0, 1.0));
        assert_eq!(s.det(), c(0.0, 0.0));
        assert_eq!(s.inverse(), None);
        assert_eq!(Matrix2::default().inverse(), None);
        let nan = Matrix2::diag(c(f64::NAN, 0.0), c(1.0, 0.0));
        assert_eq!(nan.inverse(), None);
        assert!(!nan.is_finite() && sample().is_finite());
        let huge = Matrix2::diag(c(1e300, 0.0), c(1e300, 0.0));
        assert_eq!(huge.inverse(), None, "det overflows");
    }

    #[test]
    fn json_and_bincode_are_those_of_the_nested_array() {
        let m = Matrix2::from_real([[1.0, 2.0], [3.0, 4.0]]);
        let j = serde_json::to_string(&m).unwrap();
        assert_eq!(j, "[[[1.0,0.0],[2.0,0.0]],[[3.0,0.0],[4.0,0.0]]]");
        let raw: [[C; 2]; 2] = m.0;
        assert_eq!(j, serde_json::to_string(&raw).unwrap());
        assert_eq!(serde_json::from_str::<Matrix2>(&j).unwrap(), m);
        // The worker's bincode (src/web/protocol.rs) sees the same bytes as for the bare array.
        assert_eq!(bincode::serialize(&m).unwrap(), bincode::serialize(&raw).unwrap());
    }
}
