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

use crate::scenario::ContinuousTrack;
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
        }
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
        let w2 = omega * omega;
        let kp = C::new(self.pad_k, omega * self.pad_c);
        let kb = C::new(self.ballast_k, omega * self.ballast_c);
        let kbt = C::new(self.ballast_roll_k, omega * self.ballast_c * self.ballast_roll_k / self.ballast_k.max(1e-300));
        let rail = C::new(self.ei * beta.powi(4) - self.rail_mass * w2, 0.0) + kp;
        // Heave: consistent-mass ballast between sleeper (t) and ground (b).
        let mb = self.ballast_mass;
        let k_tt = kb - mb * w2 / 3.0;
        let k_tb = kb + mb * w2 / 6.0;
        let k_bb = k_tt;
        let den_g = C::new(1.0, 0.0) + c11 * k_bb;
        let k_eff = k_tt - k_tb * k_tb * c11 / den_g;
        let d_s = kp * 2.0 + k_eff - self.sleeper_mass * w2;
        let alpha_s = C::new(1.0, 0.0) / (rail - kp * kp * 2.0 / d_s);
        let u_s = kp * 2.0 * alpha_s / d_s;
        let ground_force_s = k_tb * u_s / den_g;
        // Roll: the same with rotations; ballast roll inertia M_b (2b)²/12 per length.
        let l = self.rail_semi_spacing;
        let jb = mb * self.half_width.powi(2) / 3.0;
        let t_tt = kbt - jb * w2 / 3.0;
        let t_tb = kbt + jb * w2 / 6.0;
        let den_r = C::new(1.0, 0.0) + c22 * t_tt;
        let t_eff = t_tt - t_tb * t_tb * c22 / den_r;
        let d_r = kp * (2.0 * l * l) + t_eff - self.sleeper_roll_inertia * w2;
        let alpha_a = C::new(1.0, 0.0) / (rail - kp * kp * (2.0 * l * l) / d_r);
        let theta = kp * (2.0 * l) * alpha_a / d_r;
        let ground_moment_a = t_tb * theta / den_r;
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
