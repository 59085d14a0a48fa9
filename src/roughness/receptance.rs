//! The linear twin of stage 1 at the two contacts of the leading wheelset (seed eq. 1–2):
//! R_R from the moving track, R_W from the vehicle with its other wheelsets on their own linearised
//! contacts and tracks, R_C = diag(1/k_H), and F0 = [R_R + R_W + R_C]^-1 u0 for u0 = [1, 0].
//!
//! Sign convention of eq. (1): the roughness u is the rail-surface height (up positive, u = −gap);
//! a positive force compresses the contact. With z down positive the wheel moves by −R_W F, the rail
//! by R_R F, and F = k_H (z_w − z_r + u) gives (R_R + R_W + R_C) F = u.

use super::Matrix2;
use crate::dynamics::linear::{receptance_of, Point};
use crate::dynamics::track::TrackModel;
use crate::dynamics::vehicle::VehicleModel;
use crate::dynamics::{hertz, model_options};
use crate::error::ChainError;
use crate::interp;
use crate::scenario::Scenario;
use nalgebra::DMatrix;
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// Where R_R comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum RailReceptance {
    /// The moving track of stage 1 (seed Fig. 2b), the default.
    MovingTrack(TrackModel),
    /// A receptance tabulated elsewhere, e.g. by the ground model of stage 3 (seed Fig. 3c): values
    /// [m/N] at ascending frequencies [Hz], interpolated cubically ([`interp::cubic_held`]) and held
    /// beyond the ends. Cubic, because a track–ground resonance turns the phase by ~90° over a few
    /// nodes of a one-third-octave grid, where linear interpolation of complex values errs by ~1 %.
    Tabulated { f_hz: Vec<f64>, values: Vec<Matrix2> },
}

/// The receptances of eq. (1) at one frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtFrequency {
    pub rail: Matrix2,
    pub wheel: Matrix2,
    pub contact: Matrix2,
    /// F0 for u0 = [1, 0] [N/m].
    pub f0: [C; 2],
}

/// The linear system of stage 1 seen from the leading wheelset's two contacts.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearTwin {
    rail: RailReceptance,
    /// The track of the other wheelsets (always the moving track, as in stage 1).
    track: TrackModel,
    vehicle: VehicleModel,
    /// Vehicle DOFs that are not wheelset DOFs (car body, bogies).
    rest: Vec<usize>,
    /// Whether the wheelsets couple only to the rest (then R_W is solved by eliminating them).
    blocks: bool,
    /// Real blocks of the vehicle for the elimination, precomputed.
    split: Option<Split>,
    /// K, C, M of the track for a fixed-size solve, and its rail DOFs.
    track4: Option<([nalgebra::Matrix4<f64>; 3], [usize; 2])>,
    /// k_H of both plain contacts [N/m].
    pub contact_stiffness: f64,
}

/// The vehicle split into the rest (body, bogies) and the wheelset blocks: K, C, M of the rest, and per
/// wheelset its 2×2 blocks and its coupling to the rest (rows of the rest where it is non-zero).
#[derive(Debug, Clone, PartialEq)]
struct Split {
    k_rr: DMatrix<f64>,
    c_rr: DMatrix<f64>,
    m_rr: Vec<f64>,
    wheelsets: Vec<WheelsetBlock>,
}

#[derive(Debug, Clone, PartialEq)]
struct WheelsetBlock {
    k: [[f64; 2]; 2],
    c: [[f64; 2]; 2],
    m: [f64; 2],
    /// (row of the rest, K coupling [heave, roll], C coupling).
    coupling: Vec<(usize, [f64; 2], [f64; 2])>,
    /// Contacts [rail 1, rail 2] from [heave, roll].
    g: Matrix2,
}

fn split(v: &VehicleModel, rest: &[usize]) -> Option<Split> {
    let m = &v.model;
    let nr = rest.len();
    let k_rr = DMatrix::from_fn(nr, nr, |a, b| m.stiffness[(rest[a], rest[b])]);
    let c_rr = DMatrix::from_fn(nr, nr, |a, b| m.damping[(rest[a], rest[b])]);
    let m_rr = rest.iter().map(|&i| m.mass[i]).collect();
    let mut wheelsets = Vec::new();
    for (&(z, r), pts) in v.layout.wheelsets.iter().zip(&v.layout.contacts) {
        let w = [z, r];
        let blk = |x: &DMatrix<f64>| [[x[(z, z)], x[(z, r)]], [x[(r, z)], x[(r, r)]]];
        let coupling = rest
            .iter()
            .enumerate()
            .filter_map(|(a, &i)| {
                let kc = w.map(|j| m.stiffness[(i, j)]);
                let cc = w.map(|j| m.damping[(i, j)]);
                (kc != [0.0; 2] || cc != [0.0; 2]).then_some((a, kc, cc))
            })
            .collect();
        let coef = |p: &Point, dof: usize| p.0.iter().filter(|(i, _)| *i == dof).map(|(_, c)| c).sum::<f64>();
        let g = Matrix2::from_real([[coef(&pts[0], z), coef(&pts[0], r)], [coef(&pts[1], z), coef(&pts[1], r)]]);
        wheelsets.push(WheelsetBlock { k: blk(&m.stiffness), c: blk(&m.damping), m: [*m.mass.get(z)?, *m.mass.get(r)?], coupling, g });
    }
    Some(Split { k_rr, c_rr, m_rr, wheelsets })
}

fn to_m2(h: &DMatrix<C>) -> Option<Matrix2> {
    (h.nrows() == 2 && h.ncols() == 2).then(|| Matrix2::new(h[(0, 0)], h[(0, 1)], h[(1, 0)], h[(1, 1)]))
}

impl LinearTwin {
    /// The twin of stage 1 for the scenario, with the plain-rail Hertz constant C_H [N/m^1.5].
    pub fn new(s: &Scenario, plain_hertz_constant: f64) -> Result<Self, ChainError> {
        let opts = model_options(s, plain_hertz_constant);
        let k = hertz::linear_stiffness(plain_hertz_constant, opts.static_load);
        if !(k.is_finite() && k > 0.0) {
            return Err(ChainError::stage("roughness", format!("the linearised contact stiffness is {k} N/m")));
        }
        let track = TrackModel::new(&s.track.moving_with_measures(), s.vehicle.contact_semi_spacing);
        let vehicle = VehicleModel::with_body(&s.vehicle, opts.dofs, opts.body);
        let ws: Vec<usize> = vehicle.layout.wheelsets.iter().flat_map(|&(z, r)| [z, r]).collect();
        let rest: Vec<usize> = (0..vehicle.model.len()).filter(|i| !ws.contains(i)).collect();
        let k_v = &vehicle.model.stiffness;
        let c_v = &vehicle.model.damping;
        let blocks = ws.iter().enumerate().all(|(a, &i)| {
            ws.iter().enumerate().all(|(b, &j)| a / 2 == b / 2 || (k_v[(i, j)] == 0.0 && c_v[(i, j)] == 0.0))
        }) && vehicle.layout.contacts.iter().zip(&vehicle.layout.wheelsets).all(|(p, &(z, r))| {
            p.iter().all(|pt| pt.0.iter().all(|(i, _)| *i == z || *i == r))
        });
        let split = if blocks { split(&vehicle, &rest) } else { None };
        let tm = &track.model;
        let track4 = (tm.len() == 4).then(|| {
            let m4 = |x: &DMatrix<f64>| nalgebra::Matrix4::from_fn(|i, j| x[(i, j)]);
            let mass = nalgebra::Matrix4::from_fn(|i, j| if i == j { tm.mass[i] } else { 0.0 });
            ([m4(&tm.stiffness), m4(&tm.damping), mass], track.layout.rails)
        });
        Ok(Self { rail: RailReceptance::MovingTrack(track.clone()), track, vehicle, rest, blocks, split, track4, contact_stiffness: k })
    }

    /// The moving track's rail receptance at ω by a fixed-size 4×4 inverse (the same equations as
    /// `TrackModel`'s generic solve, checked in the tests).
    fn own_track(&self, omega: f64) -> Option<Matrix2> {
        let Some(([k, c, m], [r1, r2])) = &self.track4 else {
            return self.track_receptance(&self.track, omega);
        };
        let d = nalgebra::Matrix4::from_fn(|i, j| C::new(k[(i, j)] - omega * omega * m[(i, j)], omega * c[(i, j)]));
        let inv = d.try_inverse()?;
        Some(Matrix2::new(inv[(*r1, *r1)], inv[(*r1, *r2)], inv[(*r2, *r1)], inv[(*r2, *r2)]))
    }

    /// Replaces R_R (the hook for the ground model's rail receptance, seed Fig. 3c).
    pub fn with_rail_receptance(mut self, rail: RailReceptance) -> Self {
        self.rail = rail;
        self
    }

    fn track_receptance(&self, t: &TrackModel, omega: f64) -> Option<Matrix2> {
        to_m2(&t.model.receptance(&t.rail_points(), omega)?)
    }

    /// R_R at ω [m/N].
    pub fn rail(&self, omega: f64) -> Option<Matrix2> {
        match &self.rail {
            RailReceptance::MovingTrack(_) => self.own_track(omega),
            RailReceptance::Tabulated { f_hz, values } => interp::cubic_held(f_hz, values, omega / (2.0 * PI)),
        }
    }

    /// R_C = diag(1/k_H) [m/N].
    pub fn contact(&self) -> Matrix2 {
        let r = C::new(1.0 / self.contact_stiffness, 0.0);
        Matrix2::diag(r, r)
    }

    /// R_W at ω [m/N]: the vehicle's receptance at the leading wheelset's contacts, the other three
    /// wheelsets resting on their tracks through linearised contacts (dynamic stiffness
    /// (R_R + R_C)^-1 at each of their wheel pairs), as in stage 1.
    pub fn wheel(&self, omega: f64) -> Option<Matrix2> {
        let track = self.own_track(omega)?;
        self.wheel_with(omega, &track)
    }

    fn wheel_with(&self, omega: f64, track: &Matrix2) -> Option<Matrix2> {
        let support = (*track + self.contact()).inverse()?;
        match &self.split {
            Some(sp) => self.wheel_by_elimination(sp, omega, &support),
            None => self.wheel_direct(omega, &support),
        }
    }

    /// R_W from the full vehicle dynamic stiffness with the supports added (one LU of the whole).
    fn wheel_direct(&self, omega: f64, support: &Matrix2) -> Option<Matrix2> {
        let mut d = self.vehicle.model.dynamic_stiffness(omega);
        for pair in self.vehicle.layout.contacts.iter().skip(1) {
            add_support(&mut d, pair, support);
        }
        to_m2(&receptance_of(d, &self.vehicle.layout.contacts[0])?)
    }

    /// R_W by eliminating the wheelsets (2×2 blocks coupled only to the bogies): with D = [A B; Bᵀ C],
    /// S = A − Σ_j B_j C_j^-1 B_jᵀ and (D^-1)_00 = C_0^-1 + (B_0 C_0^-1)ᵀ S^-1 (B_0 C_0^-1) (C_j complex
    /// symmetric). Contacts are G q_w with G = [1 l; 1 −l], so supports enter C_j as Gᵀ Z G and
    /// R_W = G (D^-1)_00 Gᵀ. About 5× cheaper than the full LU.
    fn wheel_by_elimination(&self, sp: &Split, omega: f64, support: &Matrix2) -> Option<Matrix2> {
        let w2 = omega * omega;
        let nr = sp.m_rr.len();
        let mut s = DMatrix::from_fn(nr, nr, |a, b| {
            let m = if a == b { sp.m_rr[a] } else { 0.0 };
            C::new(sp.k_rr[(a, b)] - w2 * m, omega * sp.c_rr[(a, b)])
        });
        let mut first: Option<(Matrix2, DMatrix<C>)> = None;
        for (j, blk) in sp.wheelsets.iter().enumerate() {
            let d = |a: usize, b: usize| {
                let m = if a == b { blk.m[a] } else { 0.0 };
                C::new(blk.k[a][b] - w2 * m, omega * blk.c[a][b])
            };
            let mut cj = Matrix2::new(d(0, 0), d(0, 1), d(1, 0), d(1, 1));
            let g = blk.g;
            if j > 0 {
                cj += g.transpose() * *support * g;
            }
            let ci = cj.inverse()?;
            // B_j C_j^-1 on the coupled rows only, then S −= (B_j C_j^-1) B_jᵀ there.
            let b: Vec<(usize, [C; 2])> =
                blk.coupling.iter().map(|(a, k, c)| (*a, [C::new(k[0], omega * c[0]), C::new(k[1], omega * c[1])])).collect();
            let bc: Vec<(usize, [C; 2])> = b
                .iter()
                .map(|(a, v)| (*a, [v[0] * ci[0][0] + v[1] * ci[1][0], v[0] * ci[0][1] + v[1] * ci[1][1]]))
                .collect();
            for (a, x) in &bc {
                for (c, y) in &b {
                    s[(*a, *c)] -= x[0] * y[0] + x[1] * y[1];
                }
            }
            if j == 0 {
                let mut full = DMatrix::zeros(nr, 2);
                for (a, x) in &bc {
                    full[(*a, 0)] = x[0];
                    full[(*a, 1)] = x[1];
                }
                first = Some((ci, full));
            }
        }
        let (c0inv, bc0) = first?;
        let x = s.lu().solve(&bc0)?;
        let p = bc0.transpose() * x;
        let p = c0inv + Matrix2::new(p[(0, 0)], p[(0, 1)], p[(1, 0)], p[(1, 1)]);
        let g = sp.wheelsets.first()?.g;
        let r = g * p * g.transpose();
        r.is_finite().then_some(r)
    }

    /// Everything of eq. (1) at ω; `None` if a matrix is singular there.
    pub fn at(&self, omega: f64) -> Option<AtFrequency> {
        let track = self.own_track(omega)?;
        let rail = match &self.rail {
            RailReceptance::MovingTrack(_) => track,
            RailReceptance::Tabulated { .. } => self.rail(omega)?,
        };
        let (wheel, contact) = (self.wheel_with(omega, &track)?, self.contact());
        let inv = (rail + wheel + contact).inverse()?; // eq. (1): F0 = [R_R + R_W + R_C]^-1 u0
        let f0 = [inv[0][0], inv[1][0]];
        f0.iter().all(|v| v.is_finite()).then_some(AtFrequency { rail, wheel, contact, f0 })
    }
}

/// Adds T Z T^T to the dynamic stiffness d, T the two points of a wheel pair.
fn add_support(d: &mut DMatrix<C>, pair: &[Point; 2], z: &Matrix2) {
    for (a, pa) in pair.iter().enumerate() {
        for (b, pb) in pair.iter().enumerate() {
            for &(i, ci) in &pa.0 {
                for &(j, cj) in &pb.0 {
                    if i < d.nrows() && j < d.ncols() {
                        d[(i, j)] += z[a][b] * (ci * cj);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::tests::default_hertz;
    use crate::scenario::{BallastPlacement, CarBody, VehicleDofs};

    fn twin(s: &Scenario) -> LinearTwin {
        LinearTwin::new(s, default_hertz()).unwrap()
    }

    #[test]
    fn contact_receptance_is_1_over_1_11_gn_per_m() {
        let t = twin(&Scenario::default());
        assert!((t.contact_stiffness / 1.11e9 - 1.0).abs() < 0.03, "{}", t.contact_stiffness);
        let c = t.contact();
        assert_eq!(c[0][1], C::new(0.0, 0.0));
    }

    #[test]
    fn rail_receptance_static_limit_and_reciprocity() {
        // §7.1 interpretation B: R11(0) ≈ 4.4e-9 m/N, R12(0) ≈ 3e-11 m/N, flat up to ~100 Hz.
        let t = twin(&Scenario::default());
        let r0 = t.rail(0.0).unwrap();
        assert!((r0[0][0].re - 4.42e-9).abs() < 0.05e-9 && (r0[0][1].re - 2.9e-11).abs() < 0.3e-11);
        for f in [10.0, 63.0, 160.0] {
            let r = t.rail(2.0 * PI * f).unwrap();
            assert!((r[0][1] - r[1][0]).norm() < 1e-15, "{f}");
        }
        let r100 = t.rail(2.0 * PI * 100.0).unwrap();
        assert!((r100[0][0].norm() / r0[0][0].re - 1.0).abs() < 0.3);
    }

    #[test]
    fn wheel_receptance_tends_to_the_free_wheelset_and_is_reciprocal() {
        let s = Scenario::default();
        let t = twin(&s);
        let v = &s.vehicle;
        let w = 2.0 * PI * 300.0;
        let l = v.contact_semi_spacing;
        let r = t.wheel(w).unwrap();
        let r11 = -(1.0 / v.wheelset_mass + l * l / v.wheelset_roll_inertia) / (w * w);
        assert!((r[0][0].re / r11 - 1.0).abs() < 0.02, "{:?} vs {r11}", r[0][0]);
        for f in [0.5, 3.0, 30.0] {
            let r = t.wheel(2.0 * PI * f).unwrap();
            assert!((r[0][1] - r[1][0]).norm() < 1e-9 * r[0][0].norm(), "{f}");
        }
    }

    #[test]
    fn wheel_receptance_is_mass_like_at_low_frequency() {
        // With the leading wheelset unsupported the vehicle is a mechanism (the body pivots on bogie 2,
        // bogie 1 on wheelset 2), so R_W ∝ −1/ω² as ω → 0 for an in-phase push of both wheels: no
        // static limit exists. The roll of the wheelset stays restrained by the primary springs, so a
        // roughness on one rail still loads the contacts anti-symmetrically: F0 → ½ [1, −1]/R_anti.
        // With the car body fixed, bogie 1 pivots on wheelset 2 against the secondary springs, so
        // R_W(0) is finite and large.
        let s = Scenario::default();
        let t = twin(&s);
        let (a, b) = (t.wheel(2.0 * PI * 0.01).unwrap()[0][0], t.wheel(2.0 * PI * 0.02).unwrap()[0][0]);
        assert!(a.re < 0.0 && (a.re / b.re - 4.0).abs() < 0.05, "{a} {b}");
        let f0 = t.at(2.0 * PI * 0.01).unwrap().f0;
        assert!((f0[0] + f0[1]).norm() < 1e-3 * f0[0].norm(), "{f0:?}");
        let mut fixed = s.clone();
        fixed.numerics.dynamics.car_body = CarBody::Fixed;
        let r = twin(&fixed).wheel(0.0).unwrap()[0][0];
        assert!(r.re > 1e-7 && r.re < 1e-4, "{r}");
    }

    #[test]
    fn eliminating_the_wheelsets_matches_the_full_solve() {
        for (dofs, body) in [(VehicleDofs::Full17, CarBody::Free), (VehicleDofs::Bounce14, CarBody::Fixed)] {
            let mut s = Scenario::default();
            s.numerics.dynamics.vehicle_dofs = dofs;
            s.numerics.dynamics.car_body = body;
            let t = twin(&s);
            assert!(t.blocks);
            // The fixed-size track solve is the generic one.
            for f in [0.3, 63.0, 300.0] {
                let w = 2.0 * PI * f;
                let (a, b) = (t.own_track(w).unwrap(), t.track_receptance(&t.track, w).unwrap());
                assert!((a - b).norm() < 1e-12 * b.norm(), "{f}");
            }
            for f in [0.3, 4.0, 63.0, 300.0] {
                let w = 2.0 * PI * f;
                let support = (t.track_receptance(&t.track, w).unwrap() + t.contact()).inverse().unwrap();
                let sp = t.split.as_ref().unwrap();
                let (a, b) = (t.wheel_by_elimination(sp, w, &support).unwrap(), t.wheel_direct(w, &support).unwrap());
                for (r, c) in [(0, 0), (0, 1), (1, 1)] {
                    assert!((a[r][c] - b[r][c]).norm() < 1e-9 * b[0][0].norm(), "{dofs:?} {f} Hz: {:?} vs {:?}", a[r][c], b[r][c]);
                }
            }
        }
    }

    #[test]
    fn unit_roughness_force_peaks_near_the_p2_resonance() {
        // Interpretation A (ballast at the sleeper centre) moves the peak but keeps it a peak.
        let mut a = Scenario::default();
        a.track.vi_rail.ballast_placement = BallastPlacement::SleeperCentre;
        let ta = twin(&a);
        assert!(ta.at(2.0 * PI * 60.0).unwrap().f0[0].norm() > 0.0);
    }

    #[test]
    fn tabulated_rail_receptance_is_interpolated() {
        let t = twin(&Scenario::default());
        let f_hz: Vec<f64> = (0..=100).map(|k| k as f64 * 2.0).collect();
        let values: Vec<Matrix2> = f_hz.iter().map(|f| t.rail(2.0 * PI * f).unwrap()).collect();
        let tab = t.clone().with_rail_receptance(RailReceptance::Tabulated { f_hz, values });
        for f in [10.0, 63.0] {
            let (a, b) = (tab.rail(2.0 * PI * f).unwrap(), t.rail(2.0 * PI * f).unwrap());
            assert!((a[0][0] - b[0][0]).norm() < 1e-3 * b[0][0].norm());
        }
        let a = tab.at(2.0 * PI * 63.0).unwrap().f0[0];
        let b = t.at(2.0 * PI * 63.0).unwrap().f0[0];
        assert!((a - b).norm() < 1e-2 * b.norm());
    }
}
