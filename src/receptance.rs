//! Receptance types shared by the stages: stage 2's eq. (1) reads a rail receptance that stage 3's
//! track on the ground can provide (seed Fig. 3c). Both use these types, so neither imports the
//! other's; the chain hands stage 3's table down to stage 2.

pub use crate::linalg::Matrix2;

/// Receptance matrices [m/N] tabulated at ascending frequencies [Hz].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TabulatedReceptance {
    pub f_hz: Vec<f64>,
    pub values: Vec<Matrix2>,
}

/// Two stiffnesses in series, 1/(1/a + 1/b) [same unit]; `None` stands for a rigid element.
pub fn series(a: num_complex::Complex64, b: Option<num_complex::Complex64>) -> num_complex::Complex64 {
    match b {
        Some(b) => a * b / (a + b),
        None => a,
    }
}

#[cfg(test)]
mod series_tests {
    use num_complex::Complex64 as C;

    #[test]
    fn series_springs_add_their_compliances() {
        let (a, b) = (C::new(3e8, 2e7), C::new(1e8, 1.5e7));
        let s = super::series(a, Some(b));
        assert!((1.0 / s - (1.0 / a + 1.0 / b)).norm() < 1e-15 * (1.0 / s).norm());
        assert_eq!(super::series(a, None), a);
    }
}
