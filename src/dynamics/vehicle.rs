//! The linear vertical vehicle (physics-reference §2): car body bounce/pitch/roll, two bogies
//! bounce/pitch/roll and four wheelsets bounce/roll (17 DOF), or the 14-DOF variant without car-body and
//! bogie roll. Primary springs act per axlebox, secondary springs per bogie side.
//!
//! Sign conventions: z down positive; pitch φ positive when the leading end (+x in the vehicle frame)
//! goes down, z(x) = z + x φ; roll θ positive when the rail-1 side goes down, z(side 1) = z + y θ.
//! Wheelsets are numbered from the leading one (0) to the last (3), at x = L + a, L − a, −L + a, −L − a
//! (L bogie semi-spacing, a bogie semi-wheelbase). Contacts are ordered 2j + s, s = 0 on rail 1 and
//! s = 1 on rail 2, at y = ±(contact semi-spacing).

use super::linear::{LinearModel, ModelBuilder, Point};
use crate::error::ChainError;
use crate::scenario::{CarBody, Vehicle, VehicleDofs};
use crate::GRAVITY;
use nalgebra::DMatrix;
use num_complex::Complex64;

/// Indices of the vehicle inside a [`ModelBuilder`].
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleLayout {
    /// (heave, roll) DOF of each wheelset, leading first.
    pub wheelsets: [(usize, usize); 4],
    /// Contact points of each wheelset: [rail 1, rail 2].
    pub contacts: [[Point; 2]; 4],
    /// Longitudinal positions of the wheelsets in the vehicle frame [m].
    pub wheelset_x: [f64; 4],
}

/// Adds the vehicle to `b`; with `CarBody::Fixed` the secondary springs act on the ground and the car
/// body's weight is applied at the secondary spring seats.
pub fn add_vehicle(b: &mut ModelBuilder, v: &Vehicle, dofs: VehicleDofs, body: CarBody) -> VehicleLayout {
    let roll = dofs == VehicleDofs::Full17;
    let (l_b, a, l_c) = (v.bogie_semi_spacing, v.bogie_semi_wheelbase, v.contact_semi_spacing);
    let (d_p, d_s) = (v.primary_semi_spacing, v.secondary_semi_spacing);
    // Car body: (heave, pitch, roll).
    let car = match body {
        CarBody::Free => Some((
            b.dof("body.heave", v.car_body_mass, v.car_body_mass * GRAVITY),
            b.dof("body.pitch", v.car_body_pitch_inertia, 0.0),
            roll.then(|| b.dof("body.roll", v.car_body_roll_inertia, 0.0)),
        )),
        CarBody::Fixed => None,
    };
    let bogie_x = [l_b, -l_b];
    let mut wheelsets = [(0, 0); 4];
    let mut contacts: [[Point; 2]; 4] = Default::default();
    let mut wheelset_x = [0.0; 4];
    for (ib, &xb) in bogie_x.iter().enumerate() {
        let n = ib + 1;
        let zb = b.dof(format!("bogie{n}.heave"), v.bogie_mass, v.bogie_mass * GRAVITY);
        let pb = b.dof(format!("bogie{n}.pitch"), v.bogie_pitch_inertia, 0.0);
        let rb = roll.then(|| b.dof(format!("bogie{n}.roll"), v.bogie_roll_inertia, 0.0));
        // Secondary suspension, one spring–damper per side (y = ±d_s).
        for y in [d_s, -d_s] {
            let mut on_bogie = Point::dof(zb);
            if let Some(r) = rb {
                on_bogie = on_bogie.with(r, y);
            }
            match car {
                Some((zc, pc, rc)) => {
                    let mut on_body = Point::dof(zc).with(pc, xb);
                    if let Some(r) = rc {
                        on_body = on_body.with(r, y);
                    }
                    b.spring(on_bogie, Some(on_body), v.secondary_stiffness, v.secondary_damping);
                }
                None => {
                    b.force(&on_bogie, v.car_body_mass * GRAVITY / 4.0);
                    b.spring_set_at_equilibrium(on_bogie, None, v.secondary_stiffness, v.secondary_damping);
                }
            }
        }
        for (iw, dx) in [a, -a].into_iter().enumerate() {
            let j = 2 * ib + iw;
            let n = j + 1;
            let zw = b.dof(format!("wheelset{n}.heave"), v.wheelset_mass, v.wheelset_mass * GRAVITY);
            let rw = b.dof(format!("wheelset{n}.roll"), v.wheelset_roll_inertia, 0.0);
            // Primary suspension, one spring–damper per axlebox (y = ±d_p).
            for y in [d_p, -d_p] {
                let on_wheelset = Point::dof(zw).with(rw, y);
                let mut on_bogie = Point::dof(zb).with(pb, dx);
                if let Some(r) = rb {
                    on_bogie = on_bogie.with(r, y);
                }
                b.spring(on_wheelset, Some(on_bogie), v.primary_stiffness, v.primary_damping);
            }
            wheelsets[j] = (zw, rw);
            contacts[j] = [Point::dof(zw).with(rw, l_c), Point::dof(zw).with(rw, -l_c)];
            wheelset_x[j] = xb + dx;
        }
    }
    VehicleLayout { wheelsets, contacts, wheelset_x }
}

/// The free vehicle (no track) and its eight wheel–rail contact points.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleModel {
    pub model: LinearModel,
    pub layout: VehicleLayout,
}

impl VehicleModel {
    /// The vehicle with its car body free.
    pub fn new(v: &Vehicle, dofs: VehicleDofs) -> Self {
        Self::with_body(v, dofs, CarBody::Free)
    }

    pub fn with_body(v: &Vehicle, dofs: VehicleDofs, body: CarBody) -> Self {
        let mut b = ModelBuilder::default();
        let layout = add_vehicle(&mut b, v, dofs, body);
        Self { model: b.build(), layout }
    }

    /// The eight contact points in the order 2j + s.
    pub fn contact_points(&self) -> Vec<Point> {
        self.layout.contacts.iter().flat_map(|c| c.iter().cloned()).collect()
    }

    /// 8×8 receptance of the free vehicle between its wheel–rail contact points at ω [rad/s] [m/N]:
    /// displacement (down) of contact p per downward force at contact q. Entry (2j + s, 2k + r).
    /// `None` at ω = 0 (rigid-body modes) or if the solve fails.
    pub fn contact_receptance(&self, omega: f64) -> Option<DMatrix<Complex64>> {
        self.model.receptance(&self.contact_points(), omega)
    }
}

/// The 8×8 contact receptance matrix of the benchmark-type vehicle at ω [rad/s] [m/N]
/// (see [`VehicleModel::contact_receptance`] for the ordering and signs).
pub fn vehicle_receptance(v: &Vehicle, dofs: VehicleDofs, omega: f64) -> Result<DMatrix<Complex64>, ChainError> {
    if !(omega.is_finite() && omega > 0.0) {
        return Err(ChainError::stage("dynamics", format!("vehicle receptance needs ω > 0 (got {omega})")));
    }
    VehicleModel::new(v, dofs)
        .contact_receptance(omega)
        .ok_or_else(|| ChainError::stage("dynamics", format!("vehicle dynamic stiffness is singular at ω = {omega} rad/s")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn dof_counts() {
        let v = Vehicle::default();
        assert_eq!(VehicleModel::new(&v, VehicleDofs::Full17).model.len(), 17);
        assert_eq!(VehicleModel::new(&v, VehicleDofs::Bounce14).model.len(), 14);
        assert_eq!(VehicleModel::with_body(&v, VehicleDofs::Full17, CarBody::Fixed).model.len(), 14);
    }

    #[test]
    fn receptance_is_reciprocal() {
        let v = Vehicle::default();
        for dofs in [VehicleDofs::Full17, VehicleDofs::Bounce14] {
            for f in [0.7, 6.0, 60.0] {
                let h = vehicle_receptance(&v, dofs, 2.0 * PI * f).unwrap();
                for p in 0..8 {
                    for q in 0..8 {
                        let d = (h[(p, q)] - h[(q, p)]).norm();
                        assert!(d <= 1e-9 * h[(p, p)].norm(), "{dofs:?} {f} Hz ({p},{q})");
                    }
                }
            }
        }
    }

    #[test]
    fn static_limit_through_the_primary_springs() {
        // Bogies and car body made immovable: a wheelset on its two primary springs (±d_p) has static
        // receptances 1/(2k_p) ± l²/(2 k_p d_p²) at its contacts.
        let v = Vehicle {
            car_body_mass: 1e12,
            car_body_pitch_inertia: 1e14,
            car_body_roll_inertia: 1e14,
            bogie_mass: 1e12,
            bogie_pitch_inertia: 1e12,
            bogie_roll_inertia: 1e12,
            primary_damping: 0.0,
            ..Vehicle::default()
        };
        let h = vehicle_receptance(&v, VehicleDofs::Full17, 2.0 * PI * 0.05).unwrap();
        let (kp, dp, l) = (v.primary_stiffness, v.primary_semi_spacing, v.contact_semi_spacing);
        let r11 = 1.0 / (2.0 * kp) + l * l / (2.0 * kp * dp * dp);
        let r12 = 1.0 / (2.0 * kp) - l * l / (2.0 * kp * dp * dp);
        assert!(rel(h[(0, 0)].re, r11) < 1e-3, "{} vs {r11}", h[(0, 0)]);
        assert!(rel(h[(0, 1)].re, r12) < 2e-3, "{} vs {r12}", h[(0, 1)]);
    }

    #[test]
    fn fixed_body_carries_its_weight() {
        let v = Vehicle::default();
        for body in [CarBody::Free, CarBody::Fixed] {
            let m = VehicleModel::with_body(&v, VehicleDofs::Full17, body).model;
            let total: f64 = m
                .names
                .iter()
                .zip(&m.load)
                .filter(|(n, _)| n.ends_with("heave"))
                .map(|(_, l)| l)
                .sum();
            assert!(rel(total, 8.0 * v.static_wheel_load()) < 1e-12, "{body:?}");
        }
    }

    #[test]
    fn zero_frequency_is_an_error_not_a_panic() {
        assert!(vehicle_receptance(&Vehicle::default(), VehicleDofs::Full17, 0.0).is_err());
        assert!(vehicle_receptance(&Vehicle::default(), VehicleDofs::Full17, f64::NAN).is_err());
    }
}
