//! Linear lumped models with named degrees of freedom, shared by stage 1 (time domain) and stage 2
//! (receptances): a diagonal mass matrix, spring–damper elements between points, and gravity loads.
//!
//! Displacements are down positive. A *point* is a linear combination of DOFs, e.g. the contact point
//! of a wheel z_w + l θ_w; an element between points a and b stores k (a − b)(a − b)^T in K.

use nalgebra::DMatrix;
use num_complex::Complex64;

/// A point of a model: Σ coefficient · q[dof] (displacement of that point, down positive) [m].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Point(pub Vec<(usize, f64)>);

impl Point {
    /// The point that moves with one DOF.
    pub fn dof(i: usize) -> Self {
        Point(vec![(i, 1.0)])
    }

    /// Adds `c · q[i]`.
    pub fn with(mut self, i: usize, c: f64) -> Self {
        if c != 0.0 {
            self.0.push((i, c));
        }
        self
    }

    /// The relative displacement self − other.
    pub fn minus(&self, other: &Point) -> Point {
        let mut p = self.clone();
        p.0.extend(other.0.iter().map(|&(i, c)| (i, -c)));
        p
    }

    /// The displacement of the point for DOF values `q`.
    pub fn value(&self, q: &[f64]) -> f64 {
        self.0.iter().map(|&(i, c)| c * q.get(i).copied().unwrap_or(0.0)).sum()
    }
}

/// A spring–damper between two points, or from a point to the fixed ground (`b = None`).
#[derive(Debug, Clone)]
struct Element {
    a: Point,
    b: Option<Point>,
    k: f64,
    c: f64,
    /// Set at the static equilibrium: carries no static force (e.g. a spring to a body held fixed).
    set_at_equilibrium: bool,
}

/// Collects DOFs and elements; [`ModelBuilder::build`] assembles the matrices.
#[derive(Debug, Clone, Default)]
pub struct ModelBuilder {
    names: Vec<String>,
    mass: Vec<f64>,
    load: Vec<f64>,
    elements: Vec<Element>,
}

impl ModelBuilder {
    /// Adds a DOF with its mass or inertia [kg or kg m²] and the constant load on it [N or N m]
    /// (its weight for a heave DOF). Returns its index.
    pub fn dof(&mut self, name: impl Into<String>, mass: f64, load: f64) -> usize {
        self.names.push(name.into());
        self.mass.push(mass);
        self.load.push(load);
        self.names.len() - 1
    }

    /// A spring k [N/m] and damper c [N s/m] between points a and b (or the ground).
    pub fn spring(&mut self, a: Point, b: Option<Point>, k: f64, c: f64) {
        self.elements.push(Element { a, b, k, c, set_at_equilibrium: false });
    }

    /// A spring–damper whose length is set at the static equilibrium, so that it carries no static
    /// force: only displacements from equilibrium load it (a suspension to a body held fixed).
    pub fn spring_set_at_equilibrium(&mut self, a: Point, b: Option<Point>, k: f64, c: f64) {
        self.elements.push(Element { a, b, k, c, set_at_equilibrium: true });
    }

    /// A constant downward force [N] at a point (e.g. the weight of a body held fixed).
    pub fn force(&mut self, p: &Point, f: f64) {
        for &(i, c) in &p.0 {
            if let Some(l) = self.load.get_mut(i) {
                *l += c * f;
            }
        }
    }

    /// Number of DOFs so far.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// True before the first DOF.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    pub fn build(&self) -> LinearModel {
        let n = self.names.len();
        let mut k = DMatrix::zeros(n, n);
        let mut k_static = DMatrix::zeros(n, n);
        let mut c = DMatrix::zeros(n, n);
        for e in &self.elements {
            let d = match &e.b {
                Some(b) => e.a.minus(b),
                None => e.a.clone(),
            };
            for &(i, ci) in &d.0 {
                for &(j, cj) in &d.0 {
                    if i < n && j < n {
                        k[(i, j)] += e.k * ci * cj;
                        c[(i, j)] += e.c * ci * cj;
                        if !e.set_at_equilibrium {
                            k_static[(i, j)] += e.k * ci * cj;
                        }
                    }
                }
            }
        }
        LinearModel {
            names: self.names.clone(),
            mass: self.mass.clone(),
            stiffness: k,
            static_stiffness: k_static,
            damping: c,
            load: self.load.clone(),
        }
    }
}

/// M q̈ + C q̇ + K q = load, with M diagonal.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    /// DOF names, e.g. `wheelset1.heave`.
    pub names: Vec<String>,
    /// Diagonal of M [kg or kg m²].
    pub mass: Vec<f64>,
    /// K [N/m, N m/rad, …].
    pub stiffness: DMatrix<f64>,
    /// The part of K that carries static load (K without the springs set at equilibrium).
    pub static_stiffness: DMatrix<f64>,
    /// C [N s/m, …].
    pub damping: DMatrix<f64>,
    /// Constant loads (gravity, weights of fixed bodies) [N or N m].
    pub load: Vec<f64>,
}

impl LinearModel {
    pub fn len(&self) -> usize {
        self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Index of the DOF called `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// D(ω) = K + iωC − ω²M (e^{+iωt}) [N/m].
    pub fn dynamic_stiffness(&self, omega: f64) -> DMatrix<Complex64> {
        let n = self.len();
        DMatrix::from_fn(n, n, |i, j| {
            let m = if i == j { self.mass[i] } else { 0.0 };
            Complex64::new(self.stiffness[(i, j)] - omega * omega * m, omega * self.damping[(i, j)])
        })
    }

    /// Receptance matrix between `points` at ω: H = T^T D(ω)^-1 T [m/N]; `None` if D is singular.
    pub fn receptance(&self, points: &[Point], omega: f64) -> Option<DMatrix<Complex64>> {
        receptance_of(self.dynamic_stiffness(omega), points)
    }

    /// Undamped natural frequencies [Hz], ascending (zero for rigid-body modes).
    pub fn natural_frequencies(&self) -> Vec<f64> {
        let n = self.len();
        if n == 0 || self.mass.iter().any(|m| !m.is_finite() || *m <= 0.0) {
            return Vec::new();
        }
        let s: Vec<f64> = self.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
        let a = DMatrix::from_fn(n, n, |i, j| s[i] * self.stiffness[(i, j)] * s[j]);
        let mut f: Vec<f64> = a
            .symmetric_eigenvalues()
            .iter()
            .map(|l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
            .collect();
        f.sort_by(f64::total_cmp);
        f
    }
}

/// T^T D^-1 T for a dynamic stiffness D and the points T.
pub fn receptance_of(d: DMatrix<Complex64>, points: &[Point]) -> Option<DMatrix<Complex64>> {
    let n = d.nrows();
    let t = DMatrix::from_fn(n, points.len(), |i, j| {
        Complex64::new(points[j].0.iter().filter(|(k, _)| *k == i).map(|(_, c)| c).sum(), 0.0)
    });
    let x = d.lu().solve(&t)?;
    let h = t.transpose() * x;
    h.iter().all(|v| v.is_finite()).then_some(h)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_masses_in_series_match_the_closed_form() {
        // ground –k1– m1 –k2– m2: point receptance of m2 = 1/(k2 − ω²m2 − k2²/(k1 + k2 − ω²m1)).
        let mut b = ModelBuilder::default();
        let (m1, m2, k1, k2) = (3.0, 2.0, 1e4, 5e3);
        let a = b.dof("m1", m1, 0.0);
        let c = b.dof("m2", m2, 0.0);
        b.spring(Point::dof(a), None, k1, 0.0);
        b.spring(Point::dof(c), Some(Point::dof(a)), k2, 0.0);
        let m = b.build();
        for w in [0.0, 10.0, 60.0, 300.0] {
            let h = m.receptance(&[Point::dof(c)], w).unwrap()[(0, 0)];
            let want = 1.0 / (k2 - w * w * m2 - k2 * k2 / (k1 + k2 - w * w * m1));
            assert!((h.re - want).abs() < 1e-12 * want.abs().max(1e-6), "{w}: {h} vs {want}");
        }
        // Natural frequencies from the 2×2 characteristic equation.
        let f = m.natural_frequencies();
        let (p, q) = ((k1 + k2) / m1 + k2 / m2, k1 * k2 / (m1 * m2));
        let w1 = ((p - (p * p - 4.0 * q).sqrt()) / 2.0).sqrt();
        assert!((f[0] - w1 / (2.0 * std::f64::consts::PI)).abs() < 1e-9);
    }

    #[test]
    fn fixed_weight_adds_to_the_load() {
        let mut b = ModelBuilder::default();
        let a = b.dof("z", 1.0, 9.81);
        let r = b.dof("theta", 1.0, 0.0);
        b.force(&Point::dof(a).with(r, 0.5), 100.0);
        let m = b.build();
        assert_eq!(m.load, vec![109.81, 50.0]);
        assert_eq!(m.index("theta"), Some(1));
    }
}
