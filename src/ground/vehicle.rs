//! The vehicle as seen by the ground model: its receptance between the 8 wheel–rail contacts of one
//! vehicle, ordered 2j + s (wheelset j, leading first; s = 0 rail 1, s = 1 rail 2), displacement down
//! per downward force [m/N]. Vehicles of a train are not coupled to each other.

use crate::scenario::Vehicle;
use nalgebra::DMatrix;
use num_complex::Complex64;

type C = Complex64;

/// Anything that gives the contact receptance of one vehicle.
pub trait ContactReceptance {
    /// Number of contacts (2 per wheelset).
    fn contacts(&self) -> usize;
    /// Receptance matrix at ω > 0 [rad/s]; `None` where it does not exist.
    fn contact_receptance(&self, omega: f64) -> Option<DMatrix<C>>;
}

/// The linear vertical vehicle of stage 1 (car body, bogies, wheelsets; 14 or 17 DOF).
impl ContactReceptance for crate::dynamics::VehicleModel {
    fn contacts(&self) -> usize {
        self.layout.contacts.len() * 2
    }

    fn contact_receptance(&self, omega: f64) -> Option<DMatrix<C>> {
        crate::dynamics::VehicleModel::contact_receptance(self, omega)
    }
}

/// Free wheelsets (suspension neglected; physics-reference §2): valid above ≈ 10 Hz, where the
/// primary suspension isolates the bogie. Each wheelset is a rigid body with heave and roll.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeWheelsets {
    pub wheelsets: usize,
    pub mass: f64,
    pub roll_inertia: f64,
    pub contact_semi_spacing: f64,
}

impl FreeWheelsets {
    pub fn new(v: &Vehicle) -> Self {
        Self { wheelsets: 4, mass: v.wheelset_mass, roll_inertia: v.wheelset_roll_inertia, contact_semi_spacing: v.contact_semi_spacing }
    }
}

impl ContactReceptance for FreeWheelsets {
    fn contacts(&self) -> usize {
        2 * self.wheelsets
    }

    fn contact_receptance(&self, omega: f64) -> Option<DMatrix<C>> {
        if omega.is_nan() || omega <= 0.0 {
            return None;
        }
        let w2 = omega * omega;
        let (m, i, l) = (self.mass, self.roll_inertia, self.contact_semi_spacing);
        let r11 = -(1.0 / m + l * l / i) / w2;
        let r12 = -(1.0 / m - l * l / i) / w2;
        let n = self.contacts();
        let mut a = DMatrix::<C>::zeros(n, n);
        for j in 0..self.wheelsets {
            a[(2 * j, 2 * j)] = C::new(r11, 0.0);
            a[(2 * j + 1, 2 * j + 1)] = C::new(r11, 0.0);
            a[(2 * j, 2 * j + 1)] = C::new(r12, 0.0);
            a[(2 * j + 1, 2 * j)] = C::new(r12, 0.0);
        }
        Some(a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_vehicle_tends_to_free_wheelsets_at_high_frequency() {
        use crate::dynamics::VehicleModel;
        use crate::scenario::VehicleDofs;
        let v = Vehicle::default();
        let full = VehicleModel::new(&v, VehicleDofs::Bounce14);
        let free = FreeWheelsets::new(&v);
        assert_eq!(ContactReceptance::contacts(&full), 8);
        let omega = 2.0 * std::f64::consts::PI * 200.0;
        let a = ContactReceptance::contact_receptance(&full, omega).unwrap();
        let b = free.contact_receptance(omega).unwrap();
        assert!((a[(0, 0)] - b[(0, 0)]).norm() < 0.02 * b[(0, 0)].norm(), "{} vs {}", a[(0, 0)], b[(0, 0)]);
    }

    #[test]
    fn free_wheelset_seen_from_one_wheel_is_949_kg() {
        // physics-reference §2: 1/(1/M + l²/I) ≈ 949 kg for the benchmark wheelset.
        let w = FreeWheelsets::new(&Vehicle::default());
        let omega = 100.0;
        let a = w.contact_receptance(omega).unwrap();
        let m_eff = -1.0 / (a[(0, 0)].re * omega * omega);
        assert!((m_eff - 949.0).abs() < 1.0, "{m_eff}");
        assert_eq!(a[(0, 2)], C::default());
    }
}
