//! Banded LU factorisation with partial pivoting, for the vehicle–track systems of long trains.
//!
//! The track couples two contacts only within the coupling length and vehicles are not coupled to
//! each other, so with the wheelsets in order the system [A_V + A_T + A_C] is banded: for 20
//! vehicles (n = 160) the band is about 21 wide on each side, and the factorisation costs
//! n·kl·(kl + ku) instead of n³/3. The scheme is LAPACK's `gbtrf`: row interchanges within the band,
//! the upper band growing to ku + kl, and the multipliers of column j kept as they were when column
//! j was eliminated (the solve applies interchange and elimination column by column). Dense
//! row-major storage keeps the indexing plain; the buffers are reused from one frequency to the next.

use num_complex::Complex64;

type C = Complex64;

/// An n×n complex matrix with `kl` sub- and `ku` super-diagonals, and its LU factors once
/// [`BandedLu::factor`] has run.
#[derive(Debug, Clone)]
pub struct BandedLu {
    n: usize,
    kl: usize,
    ku: usize,
    a: Vec<C>,
    piv: Vec<usize>,
}

impl BandedLu {
    /// A zero matrix of order `n` with the given bandwidths (clamped to n − 1).
    pub fn new(n: usize, kl: usize, ku: usize) -> Self {
        let m = n.saturating_sub(1);
        Self { n, kl: kl.min(m), ku: ku.min(m), a: vec![C::default(); n * n], piv: vec![0; n] }
    }

    /// Sets every entry to zero (before filling the next frequency's matrix).
    pub fn clear(&mut self) {
        self.a.fill(C::default());
    }

    /// Sets entry (i, j); entries outside the band are ignored (they must be zero).
    pub fn set(&mut self, i: usize, j: usize, v: C) {
        if i < self.n && j < self.n && i <= j + self.kl && j <= i + self.ku {
            self.a[i * self.n + j] = v;
        }
    }

    /// Factorises in place; `false` when a pivot vanishes or is not finite (singular matrix).
    pub fn factor(&mut self) -> bool {
        let n = self.n;
        let upper = self.ku + self.kl;
        for j in 0..n {
            let last = (j + self.kl).min(n - 1);
            let mut p = j;
            let mut best = self.a[j * n + j].norm_sqr();
            for i in j + 1..=last {
                let v = self.a[i * n + j].norm_sqr();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                return false;
            }
            self.piv[j] = p;
            let cmax = (j + upper).min(n - 1);
            if p != j {
                for c in j..=cmax {
                    self.a.swap(j * n + c, p * n + c);
                }
            }
            let inv = 1.0 / self.a[j * n + j];
            let (head, tail) = self.a.split_at_mut((j + 1) * n);
            let pivot_row = &head[j * n + j + 1..j * n + cmax + 1];
            for i in j + 1..=last {
                let row = &mut tail[(i - j - 1) * n..(i - j) * n];
                let l = row[j] * inv;
                row[j] = l;
                if l != C::default() {
                    for (x, u) in row[j + 1..=cmax].iter_mut().zip(pivot_row) {
                        *x -= l * u;
                    }
                }
            }
        }
        true
    }

    /// Solves A x = b in place with the factors of [`BandedLu::factor`].
    pub fn solve(&self, b: &mut [C]) {
        let n = self.n;
        if b.len() != n {
            return;
        }
        let upper = self.ku + self.kl;
        for j in 0..n {
            let p = self.piv[j];
            if p != j {
                b.swap(j, p);
            }
            let bj = b[j];
            if bj != C::default() {
                for i in j + 1..=(j + self.kl).min(n - 1) {
                    b[i] -= self.a[i * n + j] * bj;
                }
            }
        }
        for j in (0..n).rev() {
            let row = &self.a[j * n..(j + 1) * n];
            let mut s = b[j];
            for c in j + 1..=(j + upper).min(n - 1) {
                s -= row[c] * b[c];
            }
            b[j] = s / row[j];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// A deterministic pseudo-random banded matrix whose diagonal is NOT dominant, so that the
    /// factorisation has to pivot.
    fn banded(n: usize, kl: usize, ku: usize) -> DMatrix<C> {
        use rand_xoshiro::rand_core::{Rng, SeedableRng};
        let mut rng = rand_xoshiro::Xoshiro256StarStar::seed_from_u64(1);
        let mut next = move || rng.next_u64() as f64 / 2f64.powi(64) - 0.5;
        DMatrix::from_fn(n, n, |i, j| if i <= j + kl && j <= i + ku { C::new(next(), next()) * if i == j { 0.1 } else { 1.0 } } else { C::default() })
    }

    #[test]
    fn banded_solve_matches_the_dense_lu_and_pivots() {
        for (n, kl, ku) in [(1, 0, 0), (7, 2, 1), (40, 5, 5), (64, 9, 3), (30, 29, 29)] {
            let m = banded(n, kl, ku);
            let mut lu = BandedLu::new(n, kl, ku);
            for i in 0..n {
                for j in 0..n {
                    lu.set(i, j, m[(i, j)]);
                }
            }
            assert!(lu.factor());
            if n > 1 {
                assert!(lu.piv.iter().enumerate().any(|(j, &p)| p != j), "the test matrix should need pivoting (n = {n})");
            }
            let dense = m.clone().lu();
            for col in 0..n.min(6) {
                let mut b = vec![C::default(); n];
                b[col] = C::new(1.0, 0.5);
                let want = dense.solve(&DMatrix::from_column_slice(n, 1, &b)).unwrap();
                lu.solve(&mut b);
                let scale = want.iter().map(|z| z.norm()).fold(0.0, f64::max);
                let err = b.iter().zip(want.iter()).map(|(x, y)| (x - y).norm()).fold(0.0, f64::max);
                assert!(err <= 1e-12 * scale, "n {n} kl {kl} ku {ku} col {col}: error {err:e} of {scale:e}");
                // And the residual of the original system.
                let x = DMatrix::from_column_slice(n, 1, &b);
                let r = &m * x;
                let mut e = vec![C::default(); n];
                e[col] = C::new(1.0, 0.5);
                let res = r.iter().zip(&e).map(|(x, y)| (x - y).norm()).fold(0.0, f64::max);
                assert!(res < 1e-12, "residual {res:e}");
            }
        }
    }

    #[test]
    fn a_singular_matrix_is_refused_and_out_of_band_entries_are_ignored() {
        let mut lu = BandedLu::new(3, 1, 1);
        lu.set(0, 2, C::new(5.0, 0.0)); // outside the band: ignored
        assert_eq!(lu.a[2], C::default());
        lu.set(0, 0, C::new(1.0, 0.0));
        lu.set(1, 1, C::new(1.0, 0.0));
        assert!(!lu.factor(), "a zero row is singular");
        let mut lu = BandedLu::new(2, 1, 1);
        lu.set(0, 0, C::new(f64::NAN, 0.0));
        lu.set(1, 1, C::new(1.0, 0.0));
        assert!(!lu.factor(), "a NaN pivot is refused");
    }
}
