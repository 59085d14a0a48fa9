//! The vehicle: the Manchester benchmark passenger coach ("vehicle 1", Iwnicki 1998) by default
//! (physics-reference §2). Per-axlebox and per-side values, as the benchmark gives them.

use crate::error::Issues;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Vehicle {
    /// Car body mass [kg].
    pub car_body_mass: f64,
    /// Car body pitch moment of inertia about the lateral axis [kg m²].
    pub car_body_pitch_inertia: f64,
    /// Car body roll moment of inertia about the longitudinal axis [kg m²].
    pub car_body_roll_inertia: f64,
    /// Bogie frame mass [kg].
    pub bogie_mass: f64,
    /// Bogie frame pitch inertia [kg m²].
    pub bogie_pitch_inertia: f64,
    /// Bogie frame roll inertia [kg m²].
    pub bogie_roll_inertia: f64,
    /// Wheelset mass [kg].
    pub wheelset_mass: f64,
    /// Wheelset roll inertia [kg m²].
    pub wheelset_roll_inertia: f64,
    /// Nominal wheel rolling radius [m].
    pub wheel_radius: f64,
    /// Half the bogie wheelbase [m] (axle to bogie centre).
    pub bogie_semi_wheelbase: f64,
    /// Half the distance between bogie centres [m].
    pub bogie_semi_spacing: f64,
    /// Length of car body beyond each bogie centre [m] (sets the vehicle length and axle spacing in a train).
    pub car_body_overhang: f64,
    /// Primary vertical stiffness per axlebox [N/m].
    pub primary_stiffness: f64,
    /// Primary vertical damping per axlebox [N s/m].
    pub primary_damping: f64,
    /// Lateral semi-spacing of the primary springs [m].
    pub primary_semi_spacing: f64,
    /// Secondary vertical stiffness per bogie side [N/m].
    pub secondary_stiffness: f64,
    /// Secondary vertical damping per bogie side [N s/m].
    pub secondary_damping: f64,
    /// Lateral semi-spacing of the secondary springs [m].
    pub secondary_semi_spacing: f64,
    /// Lateral semi-spacing of the two wheel–rail contacts of a wheelset [m].
    pub contact_semi_spacing: f64,
    /// Number of vehicles in the train (each with two bogies and four wheelsets).
    pub vehicles: u32,
}

impl Default for Vehicle {
    fn default() -> Self {
        Self {
            car_body_mass: 32_000.0,
            car_body_pitch_inertia: 1.97e6,
            car_body_roll_inertia: 56_800.0,
            bogie_mass: 2_615.0,
            bogie_pitch_inertia: 1_476.0,
            bogie_roll_inertia: 1_722.0,
            wheelset_mass: 1_813.0,
            wheelset_roll_inertia: 1_120.0,
            wheel_radius: 0.46,
            bogie_semi_wheelbase: 1.28,
            bogie_semi_spacing: 9.5,
            car_body_overhang: 3.0,
            primary_stiffness: 1.22e6,
            primary_damping: 4.0e3,
            primary_semi_spacing: 1.0,
            secondary_stiffness: 0.43e6,
            secondary_damping: 20.0e3,
            secondary_semi_spacing: 1.0,
            contact_semi_spacing: 0.75,
            vehicles: 1,
        }
    }
}

impl Vehicle {
    /// Static load of one wheel on the rail [N]: a quarter of the car body, half a bogie and a wheelset,
    /// shared by two wheels.
    pub fn static_wheel_load(&self) -> f64 {
        crate::GRAVITY * (self.car_body_mass / 4.0 + self.bogie_mass / 2.0 + self.wheelset_mass) / 2.0
    }

    /// Length of one vehicle over its body [m].
    pub fn length(&self) -> f64 {
        2.0 * (self.bogie_semi_spacing + self.car_body_overhang)
    }

    /// Positions of every wheelset of the train behind the leading one [m], leading first (0).
    pub fn axle_offsets(&self) -> Vec<f64> {
        let (a, s) = (self.bogie_semi_wheelbase, self.bogie_semi_spacing);
        (0..self.vehicles)
            .flat_map(|v| {
                let front = f64::from(v) * self.length();
                [0.0, 2.0 * a, 2.0 * s, 2.0 * s + 2.0 * a].map(|d| front + d)
            })
            .collect()
    }

    pub(crate) fn validate(&self, path: &str, issues: &mut Issues) {
        let p = |f: &str| format!("{path}.{f}");
        // Bounds: physical (a light metro car to a loaded freight wagon, with margins) and numerical
        // (every stage stays finite at their corners; tests/property.rs runs them).
        for (name, value) in [
            ("car_body_mass", self.car_body_mass),
            ("car_body_pitch_inertia", self.car_body_pitch_inertia),
            ("car_body_roll_inertia", self.car_body_roll_inertia),
            ("bogie_mass", self.bogie_mass),
            ("bogie_pitch_inertia", self.bogie_pitch_inertia),
            ("bogie_roll_inertia", self.bogie_roll_inertia),
            ("wheelset_mass", self.wheelset_mass),
            ("wheelset_roll_inertia", self.wheelset_roll_inertia),
            ("bogie_semi_wheelbase", self.bogie_semi_wheelbase),
            ("primary_stiffness", self.primary_stiffness),
            ("primary_damping", self.primary_damping),
            ("primary_semi_spacing", self.primary_semi_spacing),
            ("secondary_stiffness", self.secondary_stiffness),
            ("secondary_damping", self.secondary_damping),
            ("secondary_semi_spacing", self.secondary_semi_spacing),
            ("contact_semi_spacing", self.contact_semi_spacing),
            ("bogie_semi_spacing", self.bogie_semi_spacing),
            ("car_body_overhang", self.car_body_overhang),
        ] {
            super::bounds::check(issues, &p(name), value);
        }
        super::bounds::check(issues, &p("wheel_radius"), self.wheel_radius);
        if self.bogie_semi_spacing.is_finite()
            && self.bogie_semi_wheelbase.is_finite()
            && self.bogie_semi_spacing <= self.bogie_semi_wheelbase
        {
            issues.push(p("bogie_semi_spacing"), "must exceed bogie_semi_wheelbase, or the bogies overlap");
        }
        super::bounds::check_count(issues, &p("vehicles"), self.vehicles);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn benchmark_static_wheel_load_is_54_55_kn() {
        let p0 = Vehicle::default().static_wheel_load();
        assert!((p0 - 54_550.0).abs() < 20.0, "P0 = {p0}");
    }

    #[test]
    fn axle_offsets_follow_the_benchmark_layout() {
        let v = Vehicle { vehicles: 2, ..Vehicle::default() };
        let a = v.axle_offsets();
        assert_eq!(a.len(), 8);
        let expect = [0.0, 2.56, 19.0, 21.56, 25.0, 27.56, 44.0, 46.56];
        for (got, want) in a.iter().zip(expect) {
            assert!((got - want).abs() < 1e-12, "{a:?}");
        }
    }
}
