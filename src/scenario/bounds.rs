//! The scenario's scalar bounds in SI, one table (issue 26): validation refuses a value outside its
//! row (`path: must be between … and …`), and the app's number boxes and sliders take their ranges
//! from the same rows, converted to their display units (`web/fields.rs`). The bounds are physical
//! (light rail to heavy haul, soft to stiff soils, with margins) and numerical (every stage stays
//! finite at their corners; tests/property.rs runs them).

use crate::error::Issues;

/// The range of one scalar of the scenario [SI, `unit`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    /// The value's path as validation names it, list indices as `[]` (`soil[].density`).
    pub path: &'static str,
    pub min: f64,
    pub max: f64,
    /// SI unit of `min` and `max` ("" for dimensionless).
    pub unit: &'static str,
    /// `min` itself is refused (a speed of 0).
    pub open_min: bool,
}

impl Bound {
    /// `value` is inside the bound (NaN is not).
    pub fn holds(&self, value: f64) -> bool {
        (if self.open_min { value > self.min } else { value >= self.min }) && value <= self.max
    }
}

/// Every bounded scalar of the scenario.
pub const BOUNDS: [Bound; 124 + BUILDING_BOUNDS + EXCITATION_BOUNDS + SOURCE_BOUNDS] = [
    // (0, 432 km/h].
    Bound { path: "speed", min: 0.0, max: super::MAX_SPEED, unit: "m/s", open_min: true },
    Bound { path: "vehicle.car_body_mass", min: 1e3, max: 2e5, unit: "kg", open_min: false },
    Bound { path: "vehicle.car_body_pitch_inertia", min: 1e4, max: 1e8, unit: "kg m²", open_min: false },
    Bound { path: "vehicle.car_body_roll_inertia", min: 1e3, max: 1e7, unit: "kg m²", open_min: false },
    Bound { path: "vehicle.bogie_mass", min: 200.0, max: 2e4, unit: "kg", open_min: false },
    Bound { path: "vehicle.bogie_pitch_inertia", min: 50.0, max: 1e5, unit: "kg m²", open_min: false },
    Bound { path: "vehicle.bogie_roll_inertia", min: 50.0, max: 1e5, unit: "kg m²", open_min: false },
    Bound { path: "vehicle.wheelset_mass", min: 200.0, max: 1e4, unit: "kg", open_min: false },
    Bound { path: "vehicle.wheelset_roll_inertia", min: 20.0, max: 1e4, unit: "kg m²", open_min: false },
    Bound { path: "vehicle.bogie_semi_wheelbase", min: 0.5, max: 3.0, unit: "m", open_min: false },
    Bound { path: "vehicle.primary_stiffness", min: 1e4, max: 1e9, unit: "N/m", open_min: false },
    Bound { path: "vehicle.primary_damping", min: 0.0, max: 1e6, unit: "N s/m", open_min: false },
    Bound { path: "vehicle.primary_semi_spacing", min: 0.3, max: 1.5, unit: "m", open_min: false },
    Bound { path: "vehicle.secondary_stiffness", min: 1e3, max: 1e8, unit: "N/m", open_min: false },
    Bound { path: "vehicle.secondary_damping", min: 0.0, max: 1e6, unit: "N s/m", open_min: false },
    Bound { path: "vehicle.secondary_semi_spacing", min: 0.3, max: 1.5, unit: "m", open_min: false },
    Bound { path: "vehicle.contact_semi_spacing", min: 0.5, max: 1.0, unit: "m", open_min: false },
    Bound { path: "vehicle.bogie_semi_spacing", min: 1.0, max: 15.0, unit: "m", open_min: false },
    Bound { path: "vehicle.car_body_overhang", min: 0.0, max: 10.0, unit: "m", open_min: false },
    Bound { path: "vehicle.wheel_radius", min: 0.2, max: 0.7, unit: "m", open_min: false },
    Bound { path: "vehicle.vehicles", min: 1.0, max: 20.0, unit: "", open_min: false },
    Bound { path: "wheel.lateral_offset", min: -0.01, max: 0.01, unit: "m", open_min: false },
    Bound { path: "wheel.profile.depth", min: 0.0, max: 0.006, unit: "m", open_min: false },
    Bound { path: "wheel.profile.width", min: 0.005, max: 0.1, unit: "m", open_min: false },
    Bound { path: "wheel.profile.centre", min: -0.03, max: 0.05, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.angle_n", min: 4.0, max: 40.0, unit: "", open_min: false },
    Bound { path: "crossing.geometry.theoretical_point", min: -2.0, max: 2.0, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.flangeway_width", min: 0.03, max: 0.08, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.gauge_face_offset", min: 0.02, max: 0.05, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.gauge_corner_radius", min: 0.002, max: 0.03, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.cross_slope", min: 0.0, max: 0.1, unit: "", open_min: false },
    Bound { path: "crossing.geometry.wing_rail_raise", min: -0.005, max: 0.01, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.wing_corner_radius", min: 0.001, max: 0.02, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.wing_raise_start", min: -3.0, max: 1.0, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.wing_raise_length", min: 0.01, max: 3.0, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.nose_tip_width", min: 0.002, max: 0.04, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.nose_tip_lowering", min: 0.0, max: 0.03, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.nose_ramp_length", min: 0.02, max: 3.0, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.nose_cut_edge_radius", min: 0.0, max: 0.03, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.nose_chamfer_depth", min: 0.0, max: 0.04, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.nose_chamfer_length", min: 0.001, max: 0.5, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.y_offset", min: -0.1, max: 0.1, unit: "m", open_min: false },
    Bound { path: "crossing.geometry.part_split_depth", min: 0.002, max: 0.2, unit: "m", open_min: false },
    Bound { path: "track.vi_rail.rail_mass", min: 20.0, max: 2000.0, unit: "kg", open_min: false },
    Bound { path: "track.vi_rail.pad_stiffness", min: 1e6, max: 1e10, unit: "N/m", open_min: false },
    Bound { path: "track.vi_rail.pad_damping", min: 0.0, max: 1e7, unit: "N s/m", open_min: false },
    Bound { path: "track.vi_rail.pad_lateral_stiffness", min: 0.0, max: 1e10, unit: "N/m", open_min: false },
    Bound { path: "track.vi_rail.pad_lateral_damping", min: 0.0, max: 1e7, unit: "N s/m", open_min: false },
    Bound { path: "track.vi_rail.sleeper_mass", min: 20.0, max: 1e4, unit: "kg", open_min: false },
    Bound { path: "track.vi_rail.sleeper_roll_inertia", min: 1.0, max: 1e4, unit: "kg m²", open_min: false },
    Bound { path: "track.vi_rail.ballast_stiffness", min: 1e6, max: 1e10, unit: "N/m", open_min: false },
    Bound { path: "track.vi_rail.ballast_damping", min: 0.0, max: 1e7, unit: "N s/m", open_min: false },
    Bound { path: "track.vi_rail.ballast_lateral_stiffness", min: 0.0, max: 1e10, unit: "N/m", open_min: false },
    Bound { path: "track.vi_rail.ballast_lateral_damping", min: 0.0, max: 1e7, unit: "N s/m", open_min: false },
    Bound { path: "track.vi_rail.ballast_rotational_stiffness", min: 0.0, max: 1e10, unit: "N m/rad", open_min: false },
    Bound { path: "track.vi_rail.ballast_rotational_damping", min: 0.0, max: 1e7, unit: "N m s/rad", open_min: false },
    Bound { path: "track.motiv.rail_bending_stiffness", min: 1e5, max: 5e7, unit: "N m²", open_min: false },
    Bound { path: "track.motiv.rail_mass", min: 20.0, max: 1000.0, unit: "kg/m", open_min: false },
    Bound { path: "track.motiv.pad_stiffness", min: 1e6, max: 1e10, unit: "N/m²", open_min: false },
    Bound { path: "track.motiv.pad_damping", min: 0.0, max: 1e7, unit: "N s/m²", open_min: false },
    Bound { path: "track.motiv.sleeper_mass", min: 20.0, max: 1e4, unit: "kg/m", open_min: false },
    Bound { path: "track.motiv.sleeper_roll_inertia", min: 1.0, max: 1e4, unit: "kg m²/m", open_min: false },
    Bound { path: "track.motiv.ballast_mass", min: 0.0, max: 1e4, unit: "kg/m", open_min: false },
    Bound { path: "track.motiv.ballast_stiffness", min: 1e6, max: 1e10, unit: "N/m²", open_min: false },
    Bound { path: "track.motiv.ballast_damping", min: 0.0, max: 1e7, unit: "N s/m²", open_min: false },
    Bound { path: "track.motiv.ballast_roll_stiffness", min: 1e4, max: 1e11, unit: "N m/rad per m", open_min: false },
    Bound { path: "track.motiv.ground_interaction_width", min: 0.5, max: 10.0, unit: "m", open_min: false },
    Bound { path: "track.motiv.rail_semi_spacing", min: 0.3, max: 1.5, unit: "m", open_min: false },
    // Track measures (docs/model.md "Track measures and mitigation"): from very soft products to
    // practically rigid, with margins; loss factors of elastomers and PU foams.
    Bound { path: "track.measures.sleeper_spacing", min: 0.3, max: 1.0, unit: "m", open_min: false },
    Bound { path: "track.measures.under_sleeper_pad.stiffness_n_per_m", min: 1e6, max: 1e10, unit: "N/m", open_min: false },
    Bound { path: "track.measures.under_sleeper_pad.loss_factor", min: 0.0, max: 1.0, unit: "", open_min: false },
    Bound { path: "track.measures.under_ballast_mat.stiffness_n_per_m3", min: 1e6, max: 1e10, unit: "N/m³", open_min: false },
    Bound { path: "track.measures.under_ballast_mat.loss_factor", min: 0.0, max: 1.0, unit: "", open_min: false },
    Bound { path: "track.measures.rail_pad.stiffness_n_per_m", min: 1e6, max: 1e10, unit: "N/m", open_min: false },
    Bound { path: "track.measures.rail_pad.loss_factor", min: 0.0, max: 1.0, unit: "", open_min: false },
    // Resilient baseplates: cast plates of a few kg to heavy plates; the loss factor > 0 keeps the
    // condensed two-stage element finite at the plate's resonance.
    Bound { path: "track.measures.resilient_baseplate.mass_kg", min: 1.0, max: 100.0, unit: "kg", open_min: false },
    Bound { path: "track.measures.resilient_baseplate.upper_pad_stiffness_n_per_m", min: 1e6, max: 1e10, unit: "N/m", open_min: false },
    Bound { path: "track.measures.resilient_baseplate.lower_pad_stiffness_n_per_m", min: 1e6, max: 1e10, unit: "N/m", open_min: false },
    Bound { path: "track.measures.resilient_baseplate.loss_factor", min: 0.01, max: 1.0, unit: "", open_min: false },
    // Floating slabs: light to heavy mass–spring systems (about 1–10 t/m), slab bending from a thin
    // plate to a box; bearings from steel springs to stiff elastomer.
    Bound { path: "track.measures.floating_slab.mass_kg_per_m", min: 300.0, max: 20000.0, unit: "kg/m", open_min: false },
    Bound { path: "track.measures.floating_slab.bending_stiffness_n_m2", min: 1e6, max: 1e11, unit: "N m²", open_min: false },
    Bound { path: "track.measures.floating_slab.bearing_stiffness_n_per_m2", min: 1e6, max: 1e10, unit: "N/m²", open_min: false },
    Bound { path: "track.measures.floating_slab.loss_factor", min: 0.01, max: 1.0, unit: "", open_min: false },
    Bound { path: "contact.youngs_modulus", min: 50e9, max: 400e9, unit: "Pa", open_min: false },
    Bound { path: "contact.poisson_ratio", min: 0.0, max: 0.49, unit: "", open_min: false },
    Bound { path: "contact.law.rail_transverse_radius", min: 0.005, max: 10.0, unit: "m", open_min: false },
    // Convex positive; also at least 5 mm in magnitude (contact.rs).
    Bound { path: "contact.law.wheel_transverse_radius", min: -10.0, max: 10.0, unit: "m", open_min: false },
    Bound { path: "contact.law.hertz_constant", min: 1e9, max: 1e13, unit: "N/m^1.5", open_min: false },
    Bound { path: "soil[].thickness", min: 0.01, max: 200.0, unit: "m", open_min: false },
    Bound { path: "soil[].density", min: 500.0, max: 5000.0, unit: "kg/m³", open_min: false },
    Bound { path: "soil[].loss_factor", min: 0.001, max: 1.0, unit: "", open_min: false },
    Bound { path: "soil[].shear_wave_speed", min: 20.0, max: 5000.0, unit: "m/s", open_min: false },
    Bound { path: "soil[].dilatational_wave_speed", min: 40.0, max: 10000.0, unit: "m/s", open_min: false },
    Bound { path: "receiver.distance", min: 2.0, max: 200.0, unit: "m", open_min: false },
    Bound { path: "receiver.along_track", min: -100.0, max: 100.0, unit: "m", open_min: false },
    Bound { path: "receiver.averaging_time", min: 0.01, max: 600.0, unit: "s", open_min: false },
    Bound { path: "numerics.geometry.x_start", min: -20.0, max: 20.0, unit: "m", open_min: false },
    Bound { path: "numerics.geometry.x_end", min: -20.0, max: 20.0, unit: "m", open_min: false },
    Bound { path: "numerics.geometry.x_step", min: 1e-4, max: 0.05, unit: "m", open_min: false },
    Bound { path: "numerics.geometry.lateral_step", min: 5e-5, max: 0.005, unit: "m", open_min: false },
    Bound { path: "numerics.dynamics.time_step", min: 1e-7, max: 1e-4, unit: "s", open_min: false },
    Bound { path: "numerics.dynamics.steps_per_period", min: 8.0, max: 1000.0, unit: "", open_min: false },
    Bound { path: "numerics.dynamics.lead_in", min: 0.0, max: 2.0, unit: "s", open_min: false },
    Bound { path: "numerics.dynamics.lead_out", min: 0.05, max: 10.0, unit: "s", open_min: false },
    Bound { path: "numerics.roughness.frequency_resolution", min: 0.01, max: 2.0, unit: "Hz", open_min: false },
    Bound { path: "numerics.roughness.max_frequency", min: 50.0, max: 2000.0, unit: "Hz", open_min: false },
    Bound { path: "numerics.roughness.min_frequency", min: 0.1, max: 50.0, unit: "Hz", open_min: false },
    Bound { path: "numerics.roughness.edge_time", min: 0.001, max: 1.0, unit: "s", open_min: false },
    Bound { path: "numerics.roughness.min_unit_force_ratio", min: 0.0, max: 0.9, unit: "", open_min: false },
    Bound { path: "numerics.roughness.max_processing_change_db", min: 0.01, max: 20.0, unit: "dB", open_min: false },
    Bound { path: "numerics.ground.min_band", min: 0.5, max: 100.0, unit: "Hz", open_min: false },
    Bound { path: "numerics.ground.max_band", min: 10.0, max: 1000.0, unit: "Hz", open_min: false },
    Bound { path: "numerics.ground.frequencies_per_band", min: 1.0, max: super::numerics::MAX_FREQUENCIES_PER_BAND as f64, unit: "", open_min: false },
    Bound { path: "numerics.ground.receiver_frequencies_per_band", min: 1.0, max: super::numerics::MAX_RECEIVER_FREQUENCIES_PER_BAND as f64, unit: "", open_min: false },
    Bound { path: "numerics.ground.wavenumber_step", min: 1e-4, max: 0.05, unit: "", open_min: false },
    Bound { path: "numerics.ground.coarse_wavenumber_step", min: 1e-3, max: 0.2, unit: "", open_min: false },
    Bound { path: "numerics.ground.track_wavenumber_step", min: 1e-4, max: 0.1, unit: "", open_min: false },
    Bound { path: "numerics.ground.max_track_wavenumber", min: 10.0, max: 2000.0, unit: "rad/m", open_min: false },
    Bound { path: "numerics.ground.max_strip_wavenumber", min: 50.0, max: 1e4, unit: "rad/m", open_min: false },
    Bound { path: "numerics.ground.quasi_static_resolution", min: 1e-3, max: 0.5, unit: "Hz", open_min: false },
    Bound { path: "assessment.passages_day", min: 0.0, max: super::assessment::MAX_PASSAGES, unit: "", open_min: false },
    Bound { path: "assessment.passages_night", min: 0.0, max: super::assessment::MAX_PASSAGES, unit: "", open_min: false },
    Bound { path: "assessment.passages_day_rest", min: 0.0, max: super::assessment::MAX_PASSAGES, unit: "", open_min: false },
    // Any reference: 1e-9 m/s or 1 µin/s.
    Bound { path: "assessment.level_criterion_db", min: -50.0, max: 200.0, unit: "dB", open_min: false },
    // receiver.building (issue 22).
    Bound { path: "receiver.building.floor_natural_frequency_hz", min: 4.0, max: 100.0, unit: "Hz", open_min: false },
    Bound { path: "receiver.building.floor_natural_frequencies_hz[]", min: 4.0, max: 100.0, unit: "Hz", open_min: false },
    Bound { path: "receiver.building.floor_damping_ratio", min: 0.005, max: 0.5, unit: "", open_min: false },
    Bound { path: "receiver.building.storey", min: 0.0, max: 50.0, unit: "", open_min: false },
    Bound { path: "receiver.building.room.volume_m3", min: 5.0, max: 5000.0, unit: "m³", open_min: false },
    Bound { path: "receiver.building.room.reverberation_time_s", min: 0.1, max: 5.0, unit: "s", open_min: false },
    Bound { path: "receiver.building.room.absorption_m2", min: 0.5, max: 5000.0, unit: "m²", open_min: false },
    Bound { path: "receiver.building.room.floor_area_m2", min: 2.0, max: 2000.0, unit: "m²", open_min: false },
    Bound { path: "receiver.building.room.radiation_efficiency", min: 0.01, max: 2.0, unit: "", open_min: false },
    Bound { path: "receiver.building.footprint.length_m", min: 1.0, max: 200.0, unit: "m", open_min: false },
    Bound { path: "receiver.building.footprint.width_m", min: 1.0, max: 200.0, unit: "m", open_min: false },
    // 0: massless; 5·10⁴ kg/m²: about 50 concrete storeys.
    Bound { path: "receiver.building.footprint.mass_per_area_kg_m2", min: 0.0, max: 5e4, unit: "kg/m²", open_min: false },
    // Plain-line roughness (docs/model.md "Plain-line roughness"): ±40 dB around the ISO 3095 limit;
    // a tone within the wavelengths that reach the ground bands at any accepted speed.
    Bound { path: "excitation.roughness.level_offset_db", min: -40.0, max: 40.0, unit: "dB", open_min: false },
    Bound { path: "excitation.roughness.wheel_offset_db", min: -40.0, max: 40.0, unit: "dB", open_min: false },
    Bound { path: "excitation.roughness.long_wavelength.a_v", min: 0.0, max: 1e-4, unit: "m·rad", open_min: false },
    Bound { path: "excitation.roughness.long_wavelength.omega_c", min: 1e-3, max: 100.0, unit: "rad/m", open_min: false },
    Bound { path: "excitation.roughness.long_wavelength.omega_r", min: 1e-4, max: 10.0, unit: "rad/m", open_min: false },
    Bound { path: "excitation.roughness.wavelength_m", min: 0.003, max: 100.0, unit: "m", open_min: false },
    Bound { path: "excitation.roughness.level_db", min: -40.0, max: 80.0, unit: "dB re 1 µm", open_min: false },
    Bound { path: "excitation.roughness.wavelengths_m[]", min: 0.001, max: 100.0, unit: "m", open_min: false },
    Bound { path: "excitation.roughness.levels_db[]", min: -60.0, max: 80.0, unit: "dB re 1 µm", open_min: false },
    // excitation's discrete sources (issue 25 item 3): flats a detector would still pass, rounded
    // ones up to twice the new depth of the longest; joints from a welded-up dip to a battered one.
    Bound { path: "excitation.wheel_flat.length_m", min: 0.005, max: 0.15, unit: "m", open_min: false },
    Bound { path: "excitation.wheel_flat.depth_m", min: 1e-6, max: 0.005, unit: "m", open_min: false },
    Bound { path: "excitation.rail_joint.dip_angle_mrad", min: 0.0, max: 60.0, unit: "mrad", open_min: false },
    Bound { path: "excitation.rail_joint.dip_length_m", min: 0.1, max: 3.0, unit: "m", open_min: false },
    Bound { path: "excitation.rail_joint.step_mm", min: -5.0, max: 5.0, unit: "mm", open_min: false },
    Bound { path: "excitation.rail_joint.gap_mm", min: 0.0, max: 30.0, unit: "mm", open_min: false },
    Bound { path: "excitation.rail_joint.position_m", min: -100.0, max: 100.0, unit: "m", open_min: false },
];

/// The rows of `receiver.building`.
const BUILDING_BOUNDS: usize = 12;

/// The rows of `excitation.roughness`.
const EXCITATION_BOUNDS: usize = 9;
/// The rows of `excitation`'s discrete sources.
const SOURCE_BOUNDS: usize = 7;

/// The bound of the value at `path` (indices such as `[2]` match `[]`).
pub fn bound(path: &str) -> Option<&'static Bound> {
    let generic = without_indices(path);
    BOUNDS.iter().find(|b| b.path == generic)
}

fn without_indices(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    let mut inside = false;
    for c in path.chars() {
        match c {
            '[' => {
                inside = true;
                out.push('[');
            }
            ']' => {
                inside = false;
                out.push(']');
            }
            _ if inside => {}
            c => out.push(c),
        }
    }
    out
}

/// Refuses `value` at `path` outside its bound, as `path: must be between … and … unit (got …)`
/// ([`Issues::within`]); a path without a row is a refusal too (a missing row is a defect).
pub(crate) fn check(issues: &mut Issues, path: &str, value: f64) {
    match bound(path) {
        Some(b) => issues.within(path, value, b.min, b.max, &unit_suffix(b.unit)),
        None => issues.push(path, "has no bound in scenario::bounds::BOUNDS"),
    }
}

/// Refuses a count outside its bound, as `path: must be between … and … (got …)`.
pub(crate) fn check_count(issues: &mut Issues, path: &str, value: u32) {
    check(issues, path, f64::from(value));
}

/// " unit" for messages, "" when dimensionless.
pub fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() { String::new() } else { format!(" {unit}") }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_row_is_an_interval_and_paths_are_distinct() {
        for b in &BOUNDS {
            assert!(b.min.is_finite() && b.max.is_finite() && b.min < b.max, "{}: [{}, {}]", b.path, b.min, b.max);
            assert_eq!(BOUNDS.iter().filter(|c| c.path == b.path).count(), 1, "{}", b.path);
        }
        assert_eq!(bound("soil[3].density").map(|b| b.max), Some(5000.0));
        assert!(bound("soil.density").is_none() && bound("nothing").is_none());
    }

    /// Validation refuses a value just outside each row, naming the row's path, in a scenario that
    /// has the value (the default, a worn wheel, a Hertz constant).
    #[test]
    fn validation_refuses_just_outside_each_bound() {
        use crate::scenario::{HertzLaw, Scenario, WheelProfile};
        let mut worn = Scenario::default();
        worn.wheel.profile = WheelProfile::HollowWorn { depth: 0.002, width: 0.06, centre: 0.005 };
        let mut constant = Scenario::default();
        constant.contact.law = HertzLaw::Constant { hertz_constant: 8.7e10 };
        let mut convex = Scenario::default();
        convex.contact.law = HertzLaw::Radii { rail_transverse_radius: 0.2, wheel_transverse_radius: Some(0.5) };
        let mut measured = Scenario::default();
        measured.track.measures = crate::scenario::TrackMeasures {
            under_sleeper_pad: Some(crate::scenario::ResilientElement { stiffness_n_per_m: 6e7, loss_factor: 0.1 }),
            under_ballast_mat: Some(crate::scenario::ResilientMat { stiffness_n_per_m3: 2e7, loss_factor: 0.1 }),
            rail_pad: Some(crate::scenario::ResilientElement { stiffness_n_per_m: 1e8, loss_factor: 0.2 }),
            ..Default::default()
        };
        let mut plated = Scenario::default();
        plated.track.measures.resilient_baseplate = Some(crate::scenario::ResilientBaseplate { mass_kg: 15.0, upper_pad_stiffness_n_per_m: 5e8, lower_pad_stiffness_n_per_m: 2e7, loss_factor: 0.15 });
        let mut housed = Scenario::default();
        housed.receiver.building = Some(crate::scenario::Building { floor_natural_frequencies_hz: vec![25.0], room: crate::scenario::Room { absorption_m2: Some(10.0), ..Default::default() }, ..Default::default() });
        let mut rough = Scenario::default();
        rough.excitation.roughness = Some(crate::scenario::Roughness::Iso3095Limit { level_offset_db: 0.0, wheel_offset_db: Some(0.0), long_wavelength: crate::scenario::LongWavelength { a_v: 1e-6, ..Default::default() } });
        let mut tone = Scenario::default();
        tone.excitation.roughness = Some(crate::scenario::Roughness::Tone { wavelength_m: 1.0, level_db: 20.0 });
        let mut spectrum = Scenario::default();
        spectrum.excitation.roughness = Some(crate::scenario::Roughness::Measured { wavelengths_m: vec![0.5, 0.1], levels_db: vec![10.0, 0.0], long_wavelength: Default::default() });
        let mut sourced = Scenario::default();
        sourced.excitation.discrete = crate::scenario::DiscreteSource::WheelFlat;
        sourced.excitation.wheel_flat = crate::scenario::WheelFlat { shape: crate::scenario::FlatShape::Rounded, depth_m: Some(3e-4), ..Default::default() };
        let mut slab = Scenario::default();
        slab.track.measures.floating_slab = Some(crate::scenario::FloatingSlab { mass_kg_per_m: 3400.0, bending_stiffness_n_m2: 2e8, bearing_stiffness_n_per_m2: 6e6, loss_factor: 0.1 });
        let bases = [Scenario::default(), worn, constant, convex, measured, plated, slab, housed, rough, tone, spectrum, sourced];
        let mut checked = 0;
        for b in &BOUNDS {
            let path = b.path.replace("[]", "[0]");
            let span = b.max - b.min;
            // A scenario that has the value (a refusal of the value itself is not about its place).
            let has = |s: &&Scenario| match s.with_field(&path, &b.max.to_string()) {
                Ok(_) => true,
                Err(e) => !e.iter().any(|e| e.reason.contains("no field") || e.reason.contains("has no fields") || e.reason.contains("not a list")),
            };
            let Some(base) = bases.iter().find(has) else {
                eprintln!("{path}: in no scenario here");
                continue;
            };
            for outside in [b.min - 1e-6 * span, b.max + 1e-6 * span] {
                // Counts step a whole one out.
                let v = if b.path.ends_with("per_band") || b.path.ends_with("vehicles") || b.path.ends_with("storey") { outside.round() + if outside < b.min { -1.0 } else { 1.0 } } else { outside };
                let v = if v < 0.0 && (b.path.ends_with("per_band") || b.path.ends_with("vehicles")) { 0.0 } else { v };
                // A count from 0 has no value below it.
                if v < 0.0 && b.path.ends_with("storey") {
                    continue;
                }
                // `with_field` refuses what validation refuses.
                let e = base.with_field(&path, &v.to_string()).map_or_else(|e| e, |s| s.validate());
                assert!(e.iter().any(|e| e.path == path && e.reason.contains("must be")), "{path} = {v}: {e:?}");
            }
            checked += 1;
        }
        // The slice geometry's two rows have no default scenario.
        assert!(checked >= BOUNDS.len() - 2, "{checked} of {}", BOUNDS.len());
    }
}
