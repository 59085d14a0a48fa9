//! The time-domain engine of stage 1: a linear model plus unilateral contact springs, started in
//! static equilibrium (Newton) and integrated with the classical fixed-step Runge–Kutta scheme (RK4).
//!
//! Equations (z down positive): M z̈ + C ż + K z = load − Σ_c F_c d_c, with d_c = wheel_c − rail_c the
//! relative-displacement vector of contact c and the penetration δ_c = d_c·z − gap_c(x(t)).
//! F_c = C_H δ^1.5 (Hertz) or k δ (linearised), for δ > 0, else 0 (loss of contact).
//! All buffers are allocated before the loop: a step allocates nothing.

use super::linear::{LinearModel, Point};
use nalgebra::{DMatrix, DVector};

/// A quantity tabulated on a uniform grid along x, held constant beyond its ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    x0: f64,
    inv_dx: f64,
    values: Vec<f64>,
}

impl Profile {
    /// The same value everywhere.
    pub fn constant(v: f64) -> Self {
        Self { x0: 0.0, inv_dx: 1.0, values: vec![v] }
    }

    /// Samples `values` at x0, x0 + dx, …; `None` unless dx > 0 and there is at least one finite value
    /// everywhere.
    pub fn uniform(x0: f64, dx: f64, values: Vec<f64>) -> Option<Self> {
        (dx > 0.0 && x0.is_finite() && !values.is_empty() && values.iter().all(|v| v.is_finite()))
            .then(|| Self { x0, inv_dx: 1.0 / dx, values })
    }

    /// Linear interpolation at x.
    #[inline]
    pub fn at(&self, x: f64) -> f64 {
        let last = self.values.len().saturating_sub(1);
        let s = ((x - self.x0) * self.inv_dx).max(0.0);
        let i = (s as usize).min(last);
        let v0 = self.values.get(i).copied().unwrap_or(0.0);
        if i >= last {
            return v0;
        }
        let v1 = self.values.get(i + 1).copied().unwrap_or(v0);
        v0 + (s - i as f64) * (v1 - v0)
    }

    pub fn values(&self) -> &[f64] {
        &self.values
    }
}

/// Force–penetration law of a contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactLaw {
    /// F = C_H δ^1.5, with C_H from the contact's `hertz_constant` profile.
    Hertz,
    /// F = k δ [N/m] (the linearised contact of the seed's linear model, but still unilateral).
    Linear(f64),
}

/// A unilateral contact between a wheel point and a rail point (or the fixed ground).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactElement {
    pub name: String,
    pub wheel: Point,
    /// `None` for contact with the fixed ground.
    pub rail: Option<Point>,
    /// Drop the wheel needs to touch, along x (down positive) [m].
    pub gap: Profile,
    /// Hertz constant along x [N/m^1.5] (used by `ContactLaw::Hertz`).
    pub hertz_constant: Profile,
    pub law: ContactLaw,
}

impl ContactElement {
    fn relative(&self) -> Vec<(usize, f64)> {
        match &self.rail {
            Some(r) => self.wheel.minus(r).0,
            None => self.wheel.0.clone(),
        }
    }
}

/// Contact force for penetration δ at position x [N].
#[inline]
fn contact_force(law: ContactLaw, c_h: &Profile, delta: f64, x: f64) -> f64 {
    if delta <= 0.0 {
        return 0.0;
    }
    match law {
        ContactLaw::Hertz => c_h.at(x) * delta * delta.sqrt(),
        ContactLaw::Linear(k) => k * delta,
    }
}

/// Tangent stiffness dF/dδ [N/m].
fn contact_stiffness(law: ContactLaw, c_h: &Profile, delta: f64, x: f64) -> f64 {
    if delta <= 0.0 {
        return 0.0;
    }
    match law {
        ContactLaw::Hertz => 1.5 * c_h.at(x) * delta.sqrt(),
        ContactLaw::Linear(k) => k,
    }
}

/// Position of the wheelsets along the crossing: x(t) = x0 + velocity · t [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    pub x0: f64,
    /// Signed: negative in the trailing move [m/s].
    pub velocity: f64,
}

impl Motion {
    #[inline]
    pub fn x(&self, t: f64) -> f64 {
        self.x0 + self.velocity * t
    }
}

/// What a run produced: one sample per step, the first at t = 0.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Record {
    pub dt: f64,
    pub t: Vec<f64>,
    pub x: Vec<f64>,
    /// Force of each contact [N], indexed [contact][sample].
    pub forces: Vec<Vec<f64>>,
    /// Displacement of each tracked point [m], indexed [point][sample].
    pub tracked: Vec<Vec<f64>>,
}

/// One contact in the engine's own form.
#[derive(Debug, Clone)]
struct EngineContact {
    d: Vec<(usize, f64)>,
    gap: Profile,
    c_h: Profile,
    law: ContactLaw,
}

/// The model in the form the integrator needs: 1/M, [K C] by rows (sparse), loads, contacts.
#[derive(Debug, Clone)]
pub struct Engine {
    n: usize,
    inv_mass: Vec<f64>,
    row_start: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
    load: Vec<f64>,
    contacts: Vec<EngineContact>,
    static_stiffness: DMatrix<f64>,
    /// K − K_static: the springs set at equilibrium.
    set_stiffness: DMatrix<f64>,
}

impl Engine {
    /// `None` if a mass is not positive.
    pub fn new(model: &LinearModel, contacts: &[ContactElement]) -> Option<Self> {
        let n = model.len();
        if model.mass.iter().any(|m| !(*m > 0.0 && m.is_finite())) {
            return None;
        }
        let mut row_start = vec![0];
        let (mut cols, mut vals) = (Vec::new(), Vec::new());
        for i in 0..n {
            for j in 0..n {
                let k = model.stiffness[(i, j)];
                if k != 0.0 {
                    cols.push(j);
                    vals.push(k);
                }
            }
            for j in 0..n {
                let c = model.damping[(i, j)];
                if c != 0.0 {
                    cols.push(n + j);
                    vals.push(c);
                }
            }
            row_start.push(cols.len());
        }
        let contacts = contacts
            .iter()
            .map(|c| EngineContact { d: c.relative(), gap: c.gap.clone(), c_h: c.hertz_constant.clone(), law: c.law })
            .collect();
        Some(Self {
            n,
            inv_mass: model.mass.iter().map(|m| 1.0 / m).collect(),
            row_start,
            cols,
            vals,
            load: model.load.clone(),
            contacts,
            static_stiffness: model.static_stiffness.clone(),
            set_stiffness: &model.stiffness - &model.static_stiffness,
        })
    }

    /// Number of DOFs.
    pub fn len(&self) -> usize {
        self.n
    }

    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    fn penetration(c: &EngineContact, z: &[f64], x: f64) -> f64 {
        c.d.iter().map(|&(i, a)| a * z.get(i).copied().unwrap_or(0.0)).sum::<f64>() - c.gap.at(x)
    }

    /// Contact forces [N] for displacements `z` at position x.
    pub fn contact_forces(&self, z: &[f64], x: f64) -> Vec<f64> {
        self.contacts.iter().map(|c| contact_force(c.law, &c.c_h, Self::penetration(c, z, x), x)).collect()
    }

    /// Static equilibrium K_static z + Σ F_c(δ_c) d_c = load at position x, by Newton's method with a
    /// line search (the potential energy is convex). `reference_stiffness` [N/m] regularises contacts
    /// that are open during the iteration. Err if it does not converge (e.g. a wheel touches nothing).
    /// Pass the result to [`Engine::set_equilibrium`] before [`Engine::run`].
    pub fn static_equilibrium(&self, x: f64, reference_stiffness: f64) -> Result<Vec<f64>, String> {
        let n = self.n;
        let load = DVector::from_vec(self.load.clone());
        let scale = load.amax().max(1.0);
        let residual = |z: &DVector<f64>| {
            let mut r = &self.static_stiffness * z - &load;
            for c in &self.contacts {
                let f = contact_force(c.law, &c.c_h, Self::penetration(c, z.as_slice(), x), x);
                for &(i, a) in &c.d {
                    r[i] += f * a;
                }
            }
            r
        };
        let mut z = DVector::zeros(n);
        let mut r = residual(&z);
        for _ in 0..200 {
            let mut j = self.static_stiffness.clone();
            for c in &self.contacts {
                let delta = Self::penetration(c, z.as_slice(), x);
                let k = contact_stiffness(c.law, &c.c_h, delta, x).max(1e-3 * reference_stiffness);
                for &(p, a) in &c.d {
                    for &(q, b) in &c.d {
                        j[(p, q)] += k * a * b;
                    }
                }
            }
            let step = j.lu().solve(&r).ok_or("singular static stiffness: a body is not supported")?;
            let norm0 = r.amax();
            let mut lambda = 1.0;
            let mut accepted = false;
            for _ in 0..40 {
                let trial = &z - lambda * &step;
                let rt = residual(&trial);
                if rt.amax() < norm0 || rt.amax() < 1e-12 * scale {
                    z = trial;
                    r = rt;
                    accepted = true;
                    break;
                }
                lambda *= 0.5;
            }
            if r.amax() < 1e-10 * scale && (lambda * step.amax()) < 1e-15 + 1e-12 * z.amax() {
                return Ok(z.as_slice().to_vec());
            }
            if !accepted {
                break;
            }
        }
        if r.amax() < 1e-8 * scale {
            return Ok(z.as_slice().to_vec());
        }
        Err(format!("static equilibrium did not converge (residual {:.3e} N)", r.amax()))
    }

    /// Sets the springs set at equilibrium to their length at `z` (the static solution): adds
    /// (K − K_static) z to the load so that z stays an equilibrium of the full K.
    pub fn set_equilibrium(&mut self, z: &[f64]) {
        let z = DVector::from_column_slice(z);
        if z.len() != self.n {
            return;
        }
        let extra = &self.set_stiffness * z;
        for (l, e) in self.load.iter_mut().zip(extra.iter()) {
            *l += e;
        }
    }

    /// The state derivative: dy = [v, M^-1 (load − [K C] y − Σ F_c d_c)]; writes the contact forces.
    #[inline]
    fn derivative(&self, x: f64, y: &[f64], dy: &mut [f64], forces: &mut [f64]) {
        let n = self.n;
        let (dz, dv) = dy.split_at_mut(n);
        for (i, (acc, w)) in dv.iter_mut().zip(self.row_start.windows(2)).enumerate() {
            let mut s = self.load.get(i).copied().unwrap_or(0.0);
            for (c, a) in self.cols[w[0]..w[1]].iter().zip(&self.vals[w[0]..w[1]]) {
                s -= a * y[*c];
            }
            *acc = s;
        }
        for (c, f) in self.contacts.iter().zip(forces.iter_mut()) {
            let mut delta = -c.gap.at(x);
            for &(i, a) in &c.d {
                delta += a * y[i];
            }
            let force = contact_force(c.law, &c.c_h, delta, x);
            *f = force;
            for &(i, a) in &c.d {
                dv[i] -= force * a;
            }
        }
        for ((acc, im), (d, v)) in dv.iter_mut().zip(&self.inv_mass).zip(dz.iter_mut().zip(&y[n..])) {
            *acc *= im;
            *d = *v;
        }
    }

    /// Integrates `steps` RK4 steps of `dt` from displacements `z0` at rest, recording every step.
    pub fn run(&self, z0: &[f64], motion: Motion, dt: f64, steps: usize, tracked: &[Point]) -> Record {
        self.run_with_progress(z0, motion, dt, steps, tracked, &mut |_| {})
    }

    /// [`Engine::run`], reporting the fraction of the steps integrated (0..1) about 64 times.
    pub fn run_with_progress(
        &self,
        z0: &[f64],
        motion: Motion,
        dt: f64,
        steps: usize,
        tracked: &[Point],
        progress: &mut dyn FnMut(f64),
    ) -> Record {
        let n = self.n;
        let m = 2 * n;
        let nc = self.contacts.len();
        let mut y = vec![0.0; m];
        for (a, b) in y.iter_mut().zip(z0) {
            *a = *b;
        }
        let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m]);
        let mut f = vec![0.0; nc];
        let mut rec = Record {
            dt,
            t: Vec::with_capacity(steps + 1),
            x: Vec::with_capacity(steps + 1),
            forces: vec![Vec::with_capacity(steps + 1); nc],
            tracked: vec![Vec::with_capacity(steps + 1); tracked.len()],
        };
        // A message every 1/64 of the record: more would cost more than the steps they report.
        let every = steps.div_ceil(64).max(1);
        for step in 0..=steps {
            if step % every == 0 {
                progress(step as f64 / steps.max(1) as f64);
            }
            let t = step as f64 * dt;
            let x = motion.x(t);
            self.derivative(x, &y, &mut k1, &mut f);
            rec.t.push(t);
            rec.x.push(x);
            for (r, v) in rec.forces.iter_mut().zip(&f) {
                r.push(*v);
            }
            for (r, p) in rec.tracked.iter_mut().zip(tracked) {
                r.push(p.value(&y[..n]));
            }
            if step == steps {
                break;
            }
            let xh = motion.x(t + 0.5 * dt);
            for ((o, a), b) in tmp.iter_mut().zip(&y).zip(&k1) {
                *o = a + 0.5 * dt * b;
            }
            self.derivative(xh, &tmp, &mut k2, &mut f);
            for ((o, a), b) in tmp.iter_mut().zip(&y).zip(&k2) {
                *o = a + 0.5 * dt * b;
            }
            self.derivative(xh, &tmp, &mut k3, &mut f);
            for ((o, a), b) in tmp.iter_mut().zip(&y).zip(&k3) {
                *o = a + dt * b;
            }
            self.derivative(motion.x(t + dt), &tmp, &mut k4, &mut f);
            for i in 0..m {
                y[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
        }
        rec
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::dynamics::linear::ModelBuilder;
    use crate::GRAVITY;

    /// A single mass m on a Hertz spring on the rigid ground.
    fn mass_on_hertz(m: f64, c_h: f64, gap: Profile) -> Engine {
        let mut b = ModelBuilder::default();
        let z = b.dof("mass", m, m * GRAVITY);
        let model = b.build();
        let contact = ContactElement {
            name: "ground".into(),
            wheel: Point::dof(z),
            rail: None,
            gap,
            hertz_constant: Profile::constant(c_h),
            law: ContactLaw::Hertz,
        };
        Engine::new(&model, &[contact]).unwrap()
    }

    #[test]
    fn profile_interpolates_and_holds_its_ends() {
        let p = Profile::uniform(1.0, 0.5, vec![0.0, 1.0, 3.0]).unwrap();
        assert_eq!(p.at(0.0), 0.0);
        assert_eq!(p.at(1.25), 0.5);
        assert_eq!(p.at(1.75), 2.0);
        assert_eq!(p.at(9.0), 3.0);
        assert!(Profile::uniform(0.0, 0.0, vec![1.0]).is_none());
        assert!(Profile::uniform(0.0, 1.0, vec![f64::NAN]).is_none());
    }

    #[test]
    fn static_equilibrium_of_a_mass_on_hertz() {
        let (m, c) = (906.5, 8.6e10);
        let e = mass_on_hertz(m, c, Profile::constant(0.0));
        let z = e.static_equilibrium(0.0, 1e9).unwrap();
        let want = (m * GRAVITY / c).powf(2.0 / 3.0);
        assert!((z[0] / want - 1.0).abs() < 1e-10, "{} vs {want}", z[0]);
        assert!((e.contact_forces(&z, 0.0)[0] / (m * GRAVITY) - 1.0).abs() < 1e-10);
    }
}
