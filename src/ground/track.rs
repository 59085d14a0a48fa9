//! The two-rail track on the ground at one (β, ω) (physics-reference §3.1, §3.7).
//!
//! Two Euler–Bernoulli rails at y = ±l on pads, a rigid sleeper layer with heave and roll (mass and
//! roll inertia per unit length), ballast as a consistent-mass bar in heave and in roll, and the
//! ground strip through its heave and roll compliances C11, C22 (see `strip`). The heave and roll
//! problems decouple:
//! * symmetric load (+1 on each rail): per-rail receptance α_s, ground force F_G;
//! * antisymmetric load (+1 on rail 1 at y = +l, −1 on rail 2): rail-1 receptance α_a, ground moment M_G.
//!
//! A unit load on rail 1 alone is half of each: u_r1 = (α_s + α_a)/2, u_r2 = (α_s − α_a)/2.

use crate::receptance::series;
use crate::scenario::{BaseplateModel, ContinuousTrack, ElementStiffness, FloatingSlab, Track};
use num_complex::Complex64;

type C = Complex64;

/// The track parameters the solver uses (SI, per unit length).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackModel {
    /// Bending stiffness per rail [N m²].
    pub ei: f64,
    /// Mass per rail [kg/m].
    pub rail_mass: f64,
    /// Pad stiffness and damping per rail [N/m², N s/m²].
    pub pad_k: f64,
    pub pad_c: f64,
    /// Sleeper mass [kg/m] and roll inertia [kg m²/m].
    pub sleeper_mass: f64,
    pub sleeper_roll_inertia: f64,
    /// Ballast mass [kg/m], stiffness [N/m²], damping [N s/m²].
    pub ballast_mass: f64,
    pub ballast_k: f64,
    pub ballast_c: f64,
    /// Ballast roll stiffness [N m/rad per m]; its damping follows c_b/k_b.
    pub ballast_roll_k: f64,
    /// Strip half-width b [m] and rail semi-spacing l [m].
    pub half_width: f64,
    pub rail_semi_spacing: f64,
    /// Rail pads as k(1 + iη) per rail [N/m²] in place of `pad_k`, `pad_c` (a rail-pad measure).
    pub pad_hysteretic: Option<ElementStiffness>,
    /// Under-sleeper pad between sleeper and ballast, whole sleeper [N/m²] (roll: k b²/3).
    pub under_sleeper_pad: Option<ElementStiffness>,
    /// Under-ballast mat between ballast and ground, whole width [N/m²] (roll: k b²/3).
    pub under_ballast_mat: Option<ElementStiffness>,
    /// Resilient baseplate per rail [kg/m, N/m²] in place of the pad (a baseplate measure).
    pub baseplate: Option<BaseplateModel>,
    /// A floating slab in place of the sleeper layer and the ballast bar.
    pub floating_slab: Option<FloatingSlab>,
}

impl TrackModel {
    pub fn from_scenario(t: &ContinuousTrack) -> Self {
        let b = t.ground_interaction_width / 2.0;
        Self {
            ei: t.rail_bending_stiffness,
            rail_mass: t.rail_mass,
            pad_k: t.pad_stiffness,
            pad_c: t.pad_damping,
            sleeper_mass: t.sleeper_mass,
            sleeper_roll_inertia: t.sleeper_roll_inertia,
            ballast_mass: t.ballast_mass,
            ballast_k: t.ballast_stiffness,
            ballast_c: t.ballast_damping,
            // Uniform ballast over the interaction width: ∫ k_b/(2b) y² dy = k_b b²/3.
            ballast_roll_k: t.ballast_roll_stiffness.unwrap_or(t.ballast_stiffness * b * b / 3.0),
            half_width: b,
            rail_semi_spacing: t.rail_semi_spacing,
            pad_hysteretic: None,
            under_sleeper_pad: None,
            under_ballast_mat: None,
            baseplate: None,
            floating_slab: None,
        }
    }

    /// The continuous track with the scenario's track measures (`track.measures`).
    pub fn from_track(t: &Track) -> Self {
        let m = t.measures.per_length(t.motiv.ground_interaction_width);
        let mut model = Self::from_scenario(&t.motiv);
        if let Some(p) = m.rail_pad {
            model.pad_k = p.stiffness;
            model.pad_c = 0.0;
            model.pad_hysteretic = Some(p);
        }
        model.under_sleeper_pad = m.under_sleeper_pad;
        model.under_ballast_mat = m.under_ballast_mat;
        model.baseplate = m.baseplate;
        model.floating_slab = t.measures.floating_slab;
        model
    }

    /// A resilient layer's roll stiffness from its heave stiffness: uniform over the width 2b.
    fn roll(&self, e: Option<ElementStiffness>) -> Option<C> {
        e.map(|e| e.complex() * (self.half_width * self.half_width / 3.0))
    }
}

/// Track response per unit load at one (β, ω).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackResponse {
    /// Rail displacement per unit symmetric load (1 N/m on each rail in the β domain) [m²/N].
    pub alpha_s: C,
    /// Rail-1 displacement per unit antisymmetric load [m²/N].
    pub alpha_a: C,
    /// Total force into the ground per unit symmetric load [-] (N/m per N/m of each rail).
    pub ground_force_s: C,
    /// Moment into the ground per unit antisymmetric load [m].
    pub ground_moment_a: C,
}

impl TrackModel {
    /// Solves heave and roll at wavenumber β [rad/m] and ω [rad/s] on a ground of heave compliance
    /// `c11` [m²/N] and roll compliance `c22` [1/N]; zero compliances mean a rigid ground.
    pub fn solve(&self, beta: f64, omega: f64, c11: C, c22: C) -> TrackResponse {
        match self.floating_slab {
            None => self.solve_on(beta, omega, c11, c22, 0.0),
            Some(f) => self.on_slab(&f, omega).solve_on(beta, omega, c11, c22, f.bending_stiffness_n_m2 * beta.powi(4)),
        }
    }

    /// The floating slab as the sleeper layer and the ballast bar it replaces, at ω: the slab's mass
    /// and roll inertia (uniform over the width 2b: m b²/3) on massless bearings k_s(1 + iη) (the
    /// hysteretic loss as c = η k_s/ω at this ω), their roll stiffness k_s b²/3; the slab's bending
    /// EI_s β⁴ is added to the heave by `solve_on`, its torsion is neglected.
    fn on_slab(&self, f: &FloatingSlab, omega: f64) -> Self {
        let (b2, k) = (self.half_width * self.half_width, f.bearing_stiffness_n_per_m2);
        Self {
            sleeper_mass: f.mass_kg_per_m,
            sleeper_roll_inertia: f.mass_kg_per_m * b2 / 3.0,
            ballast_mass: 0.0,
            ballast_k: k,
            ballast_c: if omega > 0.0 { f.loss_factor * k / omega } else { 0.0 },
            ballast_roll_k: k * b2 / 3.0,
            under_sleeper_pad: None,
            under_ballast_mat: None,
            floating_slab: None,
            ..*self
        }
    }

    /// [`TrackModel::solve`] with the sleeper layer's heave stiffened by `bending` [N/m²] (a slab's EI_s β⁴).
    fn solve_on(&self, beta: f64, omega: f64, c11: C, c22: C, bending: f64) -> TrackResponse {
        let w2 = omega * omega;
        let kp = self.pad_hysteretic.map_or(C::new(self.pad_k, omega * self.pad_c), |p| p.complex());
        let kb = C::new(self.ballast_k, omega * self.ballast_c);
        let kbt = C::new(self.ballast_roll_k, omega * self.ballast_c * self.ballast_roll_k / self.ballast_k.max(1e-300));
        // An under-ballast mat adds its compliance to the ground's (it is massless: the force through
        // it is the ground's); an under-sleeper pad is in series with what the sleeper stands on.
        let mat = |c: C, k: Option<C>| k.map_or(c, |k| c + 1.0 / k);
        let (c11, c22) = (mat(c11, self.under_ballast_mat.map(|e| e.complex())), mat(c22, self.roll(self.under_ballast_mat)));
        // Rail to sleeper: the pad, or the baseplate condensed (K_rr on the rail, −K_c between, K_ss on the sleeper).
        let (k_rr, k_c, k_ss) = self.baseplate.map_or((kp, kp, kp), |b| b.condensed(omega));
        let rail = C::new(self.ei * beta.powi(4) - self.rail_mass * w2, 0.0) + k_rr;
        // Heave: consistent-mass ballast between sleeper (t) and ground (b).
        let mb = self.ballast_mass;
        let k_tt = kb - mb * w2 / 3.0;
        let k_tb = kb + mb * w2 / 6.0;
        let k_bb = k_tt;
        let den_g = C::new(1.0, 0.0) + c11 * k_bb;
        let k_eff = k_tt - k_tb * k_tb * c11 / den_g;
        let usp = self.under_sleeper_pad.map(|e| e.complex());
        let d_s = k_ss * 2.0 + series(k_eff, usp) + bending - self.sleeper_mass * w2;
        let alpha_s = C::new(1.0, 0.0) / (rail - k_c * k_c * 2.0 / d_s);
        let u_s = k_c * 2.0 * alpha_s / d_s;
        // The ballast top moves by the pad's share of the sleeper's displacement.
        let u_top = usp.map_or(u_s, |k| u_s * k / (k + k_eff));
        let ground_force_s = k_tb * u_top / den_g;
        // Roll: the same with rotations; ballast roll inertia M_b (2b)²/12 per length.
        let l = self.rail_semi_spacing;
        let jb = mb * self.half_width.powi(2) / 3.0;
        let t_tt = kbt - jb * w2 / 3.0;
        let t_tb = kbt + jb * w2 / 6.0;
        let den_r = C::new(1.0, 0.0) + c22 * t_tt;
        let t_eff = t_tt - t_tb * t_tb * c22 / den_r;
        let usp_roll = self.roll(self.under_sleeper_pad);
        let d_r = k_ss * (2.0 * l * l) + series(t_eff, usp_roll) - self.sleeper_roll_inertia * w2;
        let alpha_a = C::new(1.0, 0.0) / (rail - k_c * k_c * (2.0 * l * l) / d_r);
        let theta = k_c * (2.0 * l) * alpha_a / d_r;
        let theta_top = usp_roll.map_or(theta, |k| theta * k / (k + t_eff));
        let ground_moment_a = t_tb * theta_top / den_r;
        TrackResponse { alpha_s, alpha_a, ground_force_s, ground_moment_a }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// The full coupled system of physics-reference §3.7 with consistent-mass ballast, assembled
    /// DOF by DOF and solved by LU: [u_r1, u_r2, u_s, θ_s, w_g, φ_g].
    fn full(t: &TrackModel, beta: f64, omega: f64, c11: C, c22: C, f: [f64; 2]) -> DVector<C> {
        let w2 = omega * omega;
        let kp = C::new(t.pad_k, omega * t.pad_c);
        let kb = C::new(t.ballast_k, omega * t.ballast_c);
        let kbt = kb * (t.ballast_roll_k / t.ballast_k);
        let l = t.rail_semi_spacing;
        let mb = t.ballast_mass;
        let jb = mb * t.half_width.powi(2) / 3.0;
        let rail = C::new(t.ei * beta.powi(4) - t.rail_mass * w2, 0.0) + kp;
        let mut a = DMatrix::<C>::zeros(6, 6);
        let s = [1.0, -1.0];
        for i in 0..2 {
            a[(i, i)] = rail;
            a[(i, 2)] = -kp;
            a[(i, 3)] = -kp * s[i] * l;
            a[(2, i)] = -kp;
            a[(3, i)] = -kp * s[i] * l;
        }
        a[(2, 2)] = kp * 2.0 + kb - (t.sleeper_mass + mb / 3.0) * w2;
        a[(2, 4)] = -(kb + mb * w2 / 6.0);
        a[(4, 2)] = a[(2, 4)];
        a[(4, 4)] = kb - mb * w2 / 3.0 + 1.0 / c11;
        a[(3, 3)] = kp * (2.0 * l * l) + kbt - (t.sleeper_roll_inertia + jb / 3.0) * w2;
        a[(3, 5)] = -(kbt + jb * w2 / 6.0);
        a[(5, 3)] = a[(3, 5)];
        a[(5, 5)] = kbt - jb * w2 / 3.0 + 1.0 / c22;
        let mut rhs = DVector::<C>::zeros(6);
        rhs[0] = C::new(f[0], 0.0);
        rhs[1] = C::new(f[1], 0.0);
        a.lu().solve(&rhs).unwrap()
    }

    /// Physics-reference §3.1 (Sheng et al.): one beam carrying both rails, EI, m and k_p doubled, on
    /// the sleeper mass, a consistent-mass ballast bar and the ground K_G = 1/C11, solved as its own
    /// 3×3 system. Its rail displacement per unit total load must be α_s/2 (α_s is per unit load on
    /// each rail) and its ground force F_G = K_G ũ_b half of `ground_force_s`. With a massless ballast
    /// the three springs pad–(ballast + ground in series) give α_s in closed form.
    #[test]
    fn symmetric_part_is_the_single_beam_sheng_model_with_doubled_rail_and_pad() {
        let base = TrackModel::from_scenario(&ContinuousTrack::default());
        let i = C::new(0.0, 1.0);
        for mb in [0.0, 600.0] {
            let t = TrackModel { ballast_mass: mb, ..base };
            for (beta, f, c11) in [(0.0f64, 2.0, C::new(2e-9, -0.3e-9)), (0.8, 40.0, C::new(1.1e-9, -0.6e-9)), (3.0, 63.0, C::new(0.4e-9, -0.2e-9)), (15.0, 250.0, C::new(0.05e-9, -0.04e-9))] {
                let w = 2.0 * std::f64::consts::PI * f;
                let w2 = w * w;
                let kp = (t.pad_k + i * w * t.pad_c) * 2.0;
                let kb = t.ballast_k + i * w * t.ballast_c;
                let kg = 1.0 / c11;
                let a = nalgebra::Matrix3::new(
                    2.0 * t.ei * beta.powi(4) - 2.0 * t.rail_mass * w2 + kp, -kp, C::default(),
                    -kp, kp + kb - (t.sleeper_mass + mb / 3.0) * w2, -(kb + mb * w2 / 6.0),
                    C::default(), -(kb + mb * w2 / 6.0), kb - mb * w2 / 3.0 + kg,
                );
                let u = a.lu().solve(&nalgebra::Vector3::new(C::new(1.0, 0.0), C::default(), C::default())).unwrap();
                let r = t.solve(beta, w, c11, C::new(1e-9, 0.0));
                let rel = |x: C, y: C| (x - y).norm() / y.norm();
                assert!(rel(r.alpha_s / 2.0, u[0]) < 1e-12, "M_b {mb}, β {beta}, {f} Hz: {} vs {}", r.alpha_s / 2.0, u[0]);
                assert!(rel(r.ground_force_s / 2.0, kg * u[2]) < 1e-12, "F_G at M_b {mb}, β {beta}, {f} Hz");
                if mb == 0.0 {
                    // Ballast and ground in series under the sleeper, shared by the two rails.
                    let kbg = 1.0 / (1.0 / kb + c11);
                    let per_rail = kp / 2.0;
                    let sleeper = kbg - t.sleeper_mass * w2;
                    let closed = 1.0 / (t.ei * beta.powi(4) - t.rail_mass * w2 + per_rail - per_rail * per_rail * 2.0 / (kp + sleeper));
                    assert!(rel(r.alpha_s, closed) < 1e-12, "massless ballast, β {beta}, {f} Hz");
                }
            }
        }
    }

    /// Under-sleeper pad and under-ballast mat: the heave problem assembled node by node (single beam,
    /// sleeper, ballast top, ballast bottom, mat bottom on the ground 1/C11) and solved by LU.
    #[test]
    fn resilient_layers_match_the_system_with_their_own_nodes() {
        use crate::scenario::ElementStiffness;
        let mut t = TrackModel::from_scenario(&ContinuousTrack::default());
        t.ballast_mass = 600.0;
        t.under_sleeper_pad = Some(ElementStiffness { stiffness: 100e6, loss_factor: 0.15 });
        t.under_ballast_mat = Some(ElementStiffness { stiffness: 64e6, loss_factor: 0.2 });
        t.pad_hysteretic = Some(ElementStiffness { stiffness: 150e6, loss_factor: 0.25 });
        t.pad_k = 150e6;
        for (beta, f, c11) in [(0.0f64, 4.0, C::new(2e-9, -0.3e-9)), (0.8, 40.0, C::new(1.1e-9, -0.6e-9)), (3.0, 125.0, C::new(0.4e-9, -0.2e-9))] {
            let w = 2.0 * std::f64::consts::PI * f;
            let w2 = w * w;
            let kp = C::new(150e6, 150e6 * 0.25) * 2.0;
            let ku = C::new(100e6, 15e6);
            let km = C::new(64e6, 64e6 * 0.2);
            let kb = C::new(t.ballast_k, w * t.ballast_c);
            let (mb, z) = (t.ballast_mass, C::default());
            let (ktt, ktb) = (kb - mb * w2 / 3.0, -(kb + mb * w2 / 6.0));
            let a = nalgebra::Matrix5::new(
                2.0 * t.ei * beta.powi(4) - 2.0 * t.rail_mass * w2 + kp, -kp, z, z, z,
                -kp, kp + ku - t.sleeper_mass * w2, -ku, z, z,
                z, -ku, ku + ktt, ktb, z,
                z, z, ktb, ktt + km, -km,
                z, z, z, -km, km + 1.0 / c11,
            );
            let mut rhs = nalgebra::Vector5::<C>::zeros();
            rhs[0] = C::new(1.0, 0.0);
            let u = a.lu().solve(&rhs).unwrap();
            let r = t.solve(beta, w, c11, C::new(1e-9, 0.0));
            let rel = |x: C, y: C| (x - y).norm() / y.norm();
            assert!(rel(r.alpha_s / 2.0, u[0]) < 1e-10, "β {beta}, {f} Hz: {} vs {}", r.alpha_s / 2.0, u[0]);
            assert!(rel(r.ground_force_s / 2.0, u[4] / c11) < 1e-10, "F_G at β {beta}, {f} Hz");
        }
    }

    /// A resilient baseplate: the heave problem with its plate as a node of its own (single beam,
    /// plate, sleeper, massless ballast, ground 1/C11) solved by LU; and at zero plate mass the two
    /// pads in series as one rail pad.
    #[test]
    fn baseplate_matches_the_system_with_its_plate_node() {
        use crate::scenario::{BaseplateModel, ElementStiffness};
        let base = TrackModel::from_scenario(&ContinuousTrack::default());
        let el = |k: f64| ElementStiffness { stiffness: k, loss_factor: 0.15 };
        let plate = BaseplateModel { mass: 25.0, upper: el(833e6), lower: el(33e6) };
        let t = TrackModel { baseplate: Some(plate), ..base };
        for (beta, f, c11) in [(0.0f64, 4.0, C::new(2e-9, -0.3e-9)), (0.8, 40.0, C::new(1.1e-9, -0.6e-9)), (3.0, 125.0, C::new(0.4e-9, -0.2e-9)), (1.0, 200.0, C::new(0.2e-9, -0.1e-9))] {
            let w = 2.0 * std::f64::consts::PI * f;
            let w2 = w * w;
            let (k1, k2) = (plate.upper.complex() * 2.0, plate.lower.complex() * 2.0);
            let kb = C::new(t.ballast_k, w * t.ballast_c);
            let z = C::default();
            let a = nalgebra::Matrix4::new(
                2.0 * t.ei * beta.powi(4) - 2.0 * t.rail_mass * w2 + k1, -k1, z, z,
                -k1, k1 + k2 - 2.0 * plate.mass * w2, -k2, z,
                z, -k2, k2 + kb - t.sleeper_mass * w2, -kb,
                z, z, -kb, kb + 1.0 / c11,
            );
            let u = a.lu().solve(&nalgebra::Vector4::new(C::new(1.0, 0.0), z, z, z)).unwrap();
            let r = t.solve(beta, w, c11, C::new(1e-9, 0.0));
            let rel = |x: C, y: C| (x - y).norm() / y.norm();
            assert!(rel(r.alpha_s / 2.0, u[0]) < 1e-10, "β {beta}, {f} Hz: {} vs {}", r.alpha_s / 2.0, u[0]);
            assert!(rel(r.ground_force_s / 2.0, u[3] / c11) < 1e-10, "F_G at β {beta}, {f} Hz");
            // A massless plate is the series pad.
            let massless = TrackModel { baseplate: Some(BaseplateModel { mass: 0.0, ..plate }), ..base };
            let ks = crate::receptance::series(plate.upper.complex(), Some(plate.lower.complex()));
            let padded = TrackModel { pad_hysteretic: Some(ElementStiffness { stiffness: ks.re, loss_factor: ks.im / ks.re }), ..base };
            let (a, b) = (massless.solve(beta, w, c11, C::new(1e-9, 0.0)), padded.solve(beta, w, c11, C::new(1e-9, 0.0)));
            assert!(rel(a.alpha_s, b.alpha_s) < 1e-12 && rel(a.alpha_a, b.alpha_a) < 1e-12 && rel(a.ground_moment_a, b.ground_moment_a) < 1e-12);
        }
    }

    /// A floating slab: the heave problem assembled node by node (single beam, slab beam with EI_s β⁴,
    /// ground 1/C11 under the bearing) and solved by LU; and its roll as the sleeper's with the slab's
    /// roll inertia on the bearings' roll stiffness.
    #[test]
    fn floating_slab_matches_the_system_with_its_slab_node() {
        let base = TrackModel::from_scenario(&ContinuousTrack::default());
        let f = FloatingSlab { mass_kg_per_m: 3400.0, bending_stiffness_n_m2: 2e8, bearing_stiffness_n_per_m2: 6.3e6, loss_factor: 0.1 };
        let t = TrackModel { floating_slab: Some(f), ballast_mass: 600.0, ..base };
        for (beta, fr, c11) in [(0.0f64, 4.0, C::new(2e-9, -0.3e-9)), (0.8, 40.0, C::new(1.1e-9, -0.6e-9)), (3.0, 125.0, C::new(0.4e-9, -0.2e-9))] {
            let w = 2.0 * std::f64::consts::PI * fr;
            let w2 = w * w;
            let kp = C::new(t.pad_k, w * t.pad_c) * 2.0;
            let ks = C::new(f.bearing_stiffness_n_per_m2, f.loss_factor * f.bearing_stiffness_n_per_m2);
            let z = C::default();
            let a = nalgebra::Matrix3::new(
                2.0 * t.ei * beta.powi(4) - 2.0 * t.rail_mass * w2 + kp, -kp, z,
                -kp, kp + ks + f.bending_stiffness_n_m2 * beta.powi(4) - f.mass_kg_per_m * w2, -ks,
                z, -ks, ks + 1.0 / c11,
            );
            let u = a.lu().solve(&nalgebra::Vector3::new(C::new(1.0, 0.0), z, z)).unwrap();
            let r = t.solve(beta, w, c11, C::new(1e-9, 0.0));
            let rel = |x: C, y: C| (x - y).norm() / y.norm();
            assert!(rel(r.alpha_s / 2.0, u[0]) < 1e-10, "β {beta}, {fr} Hz: {} vs {}", r.alpha_s / 2.0, u[0]);
            assert!(rel(r.ground_force_s / 2.0, u[2] / c11) < 1e-10, "F_G at β {beta}, {fr} Hz");
        }
    }

    #[test]
    fn decoupled_heave_and_roll_match_the_full_system() {
        let mut t = TrackModel::from_scenario(&ContinuousTrack::default());
        t.ballast_mass = 600.0; // exercise the consistent-mass terms too
        let (c11, c22) = (C::new(3e-9, -1e-9), C::new(2e-9, -0.5e-9));
        for (beta, f) in [(0.0, 5.0), (0.7, 40.0), (3.0, 120.0), (20.0, 250.0)] {
            let omega = 2.0 * std::f64::consts::PI * f;
            let r = t.solve(beta, omega, c11, c22);
            let x = full(&t, beta, omega, c11, c22, [1.0, 0.0]);
            let rel = |a: C, b: C| (a - b).norm() / b.norm();
            assert!(rel((r.alpha_s + r.alpha_a) / 2.0, x[0]) < 1e-12, "u_r1");
            assert!(rel((r.alpha_s - r.alpha_a) / 2.0, x[1]) < 1e-10, "u_r2");
            // Ground force and moment from the interface displacements: F = w_g/C11, M = φ_g/C22.
            assert!(rel(r.ground_force_s / 2.0, x[4] / c11) < 1e-12, "F_G");
            assert!(rel(r.ground_moment_a / 2.0, x[5] / c22) < 1e-12, "M_G");
        }
    }
}
