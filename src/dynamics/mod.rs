//! Stage 1: the non-linear time-domain vehicle–crossing interaction (seed §2, physics-reference §7.1).
//!
//! The model: the vertical vehicle of [`vehicle`] (17 or 14 DOF, car body free or fixed), one moving
//! track of [`track`] under each wheelset (seed Table 1, VI-Rail column), and a unilateral contact per
//! wheel and rail part ([`integrate`]): wing and nose on rail 1 for the leading wheelset, plain rail
//! elsewhere. It starts in static equilibrium on plain rail, runs a lead-in, the crossing region and a
//! lead-out at constant speed, and records the contact forces of the leading wheelset.
//!
//! The time step is 1/max(steps_per_period · f_max, the damping rate |eig(M⁻¹C)|), f_max the highest natural frequency with the contact
//! springs linearised at 3 P0, rounded so that the sampling rate is a multiple of 500 Hz (stage 2's
//! FFT bins then fall on its receptance grid).
//!
//! Simplifications, each a choice rather than an accident:
//! * Only the leading wheelset meets the crossing; the other three run on plain rail, so eq. (1)'s
//!   single-wheelset relation holds exactly (stage 3 applies u1 under every wheelset).
//! * Every contact of a wheel acts at the nominal lever `contact_semi_spacing` of the wheelset roll;
//!   the geometry's lateral contact positions (`contact_y_m`, ±20 mm on the nose) are not used.
//! * With `HertzLaw::Radii` or `Constant` one C_H serves every contact; `LocalRadii` follows the
//!   geometry's local radii along the crossing (linearised at the plain-rail entry).
//! * When the wheel leaves the rail after the impact (a few ms on the default crossing), the force
//!   is no longer a linear response and the equivalent roughness becomes track-dependent (tests in
//!   `roughness`); `warnings` say so.

pub mod excitation;
pub mod hertz;
pub mod integrate;
pub mod linear;
pub mod synthetic;
pub mod system;
pub mod track;
pub mod vehicle;

#[cfg(test)]
pub(crate) mod tests;

pub use excitation::{excitation_from_geometry, plain_hertz_constant};
pub use system::{ContactInput, Excitation, ModelOptions};
pub use vehicle::{vehicle_receptance, VehicleModel};

use crate::error::ChainError;
use crate::geometry::GeometryOutput;
use crate::scenario::{DynamicsNumerics, RunningDirection, Scenario};
use integrate::Motion;
use serde::{Deserialize, Serialize};

/// Output of stage 1 (Results key `contact`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactOutput {
    /// Time [s].
    pub t_s: Vec<f64>,
    /// Wheel position along x at each time [m].
    pub x_m: Vec<f64>,
    /// Total vertical contact force on rail 1 (crossing) and rail 2 (plain) [N]: 2 × N.
    pub force_n: [Vec<f64>; 2],
    /// Static wheel load P0 [N].
    pub static_wheel_load_n: f64,
    /// Hertz constant C_H used for the linearisation [N/m^1.5].
    pub hertz_constant: f64,
    /// Linearised contact stiffness k_H = 1.5 C_H^(2/3) P0^(1/3) [N/m].
    pub linear_stiffness_n_per_m: f64,
    /// Peak force on rail 1 [N].
    pub peak_force_n: f64,
    /// Intervals [t_start, t_end] [s] where a wheel lost contact with its rail.
    pub loss_of_contact: Vec<[f64; 2]>,
    /// The rail (1 or 2) of each loss-of-contact interval.
    #[serde(default)]
    pub loss_of_contact_rail: Vec<u8>,
    /// Names of the rail-1 contacts of the leading wheelset ("wing", "nose").
    #[serde(default)]
    pub contact_names: Vec<String>,
    /// Force of each rail-1 contact [N], in the order of `contact_names`.
    #[serde(default)]
    pub contact_force_n: Vec<Vec<f64>>,
    /// Displacement of the leading wheel's rail-1 contact point from its static position, down
    /// positive [m] (the dynamic wheel trajectory).
    #[serde(default)]
    pub wheel_displacement_m: Vec<f64>,
    /// Static contact forces of the leading wheelset at the start [N]: [rail 1, rail 2].
    #[serde(default)]
    pub static_contact_force_n: [f64; 2],
    /// Integration time step [s].
    #[serde(default)]
    pub time_step_s: f64,
    /// Highest natural frequency used to choose the step [Hz].
    #[serde(default)]
    pub highest_frequency_hz: f64,
    /// Numerical caveats for Results `warnings`.
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// Most steps a run may take (a very low speed would otherwise run for minutes).
pub const MAX_STEPS: usize = 4_000_000;

/// Contacts are linearised at this multiple of P0 for the choice of the time step.
pub const IMPACT_FACTOR: f64 = 3.0;

/// Stage 1 over a crossing described by the geometry stage.
pub fn run(s: &Scenario, geometry: &GeometryOutput) -> Result<ContactOutput, ChainError> {
    run_with_progress(s, geometry, &mut |_| {})
}

/// [`run`], reporting the fraction of the time steps integrated (0..1).
pub fn run_with_progress(s: &Scenario, geometry: &GeometryOutput, progress: &mut dyn FnMut(f64)) -> Result<ContactOutput, ChainError> {
    let (exc, mut warnings) = excitation_from_geometry(s, geometry)?;
    let mut out = simulate_with_progress(s, &exc, progress)?;
    warnings.append(&mut out.warnings);
    out.warnings = warnings;
    Ok(out)
}

/// The options stage 1 and its linear twin share, for a plain-rail Hertz constant C_H [N/m^1.5].
pub fn model_options(s: &Scenario, plain_hertz_constant: f64) -> ModelOptions {
    ModelOptions {
        dofs: s.numerics.dynamics.vehicle_dofs,
        body: s.numerics.dynamics.car_body,
        contact: s.contact.model,
        plain_hertz_constant,
        static_load: s.static_wheel_load(),
    }
}

/// The sampling of stage 1: (time step [s], highest natural frequency [Hz]).
pub fn time_step(s: &Scenario, model: &system::StageModel, opts: &ModelOptions) -> Result<(f64, f64), ChainError> {
    let f_max = model.highest_frequency(opts, IMPACT_FACTOR);
    if let Some(dt) = s.numerics.dynamics.time_step {
        return Ok((dt, f_max));
    }
    if !(f_max.is_finite() && f_max > 0.0) {
        return Err(ChainError::stage("dynamics", "could not find the highest natural frequency of the model"));
    }
    // The rule is the scenario's (numerics.rs), which the cost model applies to its estimate of f_max.
    Ok((s.numerics.dynamics.time_step_s(f_max, model.damping_rate()), f_max))
}

/// Stage 1 over a given excitation (a crossing, plain rail, or a test roughness).
pub fn simulate(s: &Scenario, exc: &Excitation) -> Result<ContactOutput, ChainError> {
    simulate_with_progress(s, exc, &mut |_| {})
}

/// [`simulate`], reporting the fraction of the time steps integrated (0..1).
pub fn simulate_with_progress(s: &Scenario, exc: &Excitation, progress: &mut dyn FnMut(f64)) -> Result<ContactOutput, ChainError> {
    let err = |m: String| ChainError::stage("dynamics", m);
    let c_h = exc.rail2.hertz_constant.at(exc.x_range[0]);
    let opts = model_options(s, c_h);
    let mut model = system::assemble(&s.vehicle, &s.track.moving_with_measures(), &opts, exc)
        .ok_or_else(|| err("every mass and inertia of the vehicle and track must be positive".into()))?;
    let (dt, f_max) = time_step(s, &model, &opts)?;
    let d = &s.numerics.dynamics;
    let [xa, xb] = exc.x_range;
    let (x0, velocity) = match s.crossing.running_direction {
        RunningDirection::Facing => (xa - s.speed * d.lead_in, s.speed),
        RunningDirection::Trailing => (xb + s.speed * d.lead_in, -s.speed),
    };
    let duration = d.record_duration(xb - xa, s.speed);
    let steps = DynamicsNumerics::steps(duration, dt);
    if !(steps.is_finite() && steps >= 1.0 && steps <= MAX_STEPS as f64) {
        return Err(err(format!(
            "the record would need {steps:.0} time steps (at most {MAX_STEPS}); raise the speed or shorten the crossing region"
        )));
    }
    let z0 = model.engine.static_equilibrium(x0, opts.linear_stiffness()).map_err(err)?;
    model.engine.set_equilibrium(&z0);
    let wheel = model.vehicle.contacts[0][0].clone();
    let rec = model.engine.run_with_progress(&z0, Motion { x0, velocity }, dt, steps as usize, std::slice::from_ref(&wheel), progress);

    let rail1: Vec<&Vec<f64>> = model.rail1.iter().filter_map(|&i| rec.forces.get(i)).collect();
    let n = rec.t.len();
    let f1: Vec<f64> = (0..n).map(|k| rail1.iter().map(|f| f.get(k).copied().unwrap_or(0.0)).sum()).collect();
    let f2 = rec.forces.get(model.rail2).cloned().unwrap_or_default();
    let w0 = rec.tracked.first().and_then(|w| w.first()).copied().unwrap_or(0.0);
    let wheel_displacement_m = rec.tracked.first().map(|w| w.iter().map(|z| z - w0).collect()).unwrap_or_default();
    let mut loss_of_contact = Vec::new();
    let mut loss_of_contact_rail = Vec::new();
    for (rail, f) in [(1u8, &f1), (2u8, &f2)] {
        for iv in zero_intervals(&rec.t, f) {
            loss_of_contact.push(iv);
            loss_of_contact_rail.push(rail);
        }
    }
    let mut warnings = Vec::new();
    if !f1.iter().chain(&f2).all(|v| v.is_finite()) {
        return Err(err(format!("the integration diverged (time step {dt:.3e} s); set numerics.dynamics.time_step smaller")));
    }
    if !loss_of_contact.is_empty() {
        let lost: f64 = loss_of_contact.iter().map(|iv| iv[1] - iv[0]).sum();
        warnings.push(format!(
            "the leading wheelset lost contact {} time(s), {:.1} ms in all: while the wheel is in the air the force is not a linear response, so the equivalent roughness (and the ground levels from it) depends somewhat on the track",
            loss_of_contact.len(),
            lost * 1e3
        ));
    }
    let static_contact_force_n = [f1.first().copied().unwrap_or(0.0), f2.first().copied().unwrap_or(0.0)];
    Ok(ContactOutput {
        peak_force_n: f1.iter().copied().fold(0.0, f64::max),
        t_s: rec.t,
        x_m: rec.x,
        force_n: [f1, f2],
        static_wheel_load_n: opts.static_load,
        hertz_constant: c_h,
        linear_stiffness_n_per_m: opts.linear_stiffness(),
        loss_of_contact,
        loss_of_contact_rail,
        contact_names: exc.rail1.iter().map(|c| c.name.clone()).collect(),
        contact_force_n: rail1.into_iter().cloned().collect(),
        wheel_displacement_m,
        static_contact_force_n,
        time_step_s: dt,
        highest_frequency_hz: f_max,
        warnings,
    })
}

/// Intervals [t_a, t_b] where f is zero (contact lost), between the last loaded and the first
/// reloaded sample.
fn zero_intervals(t: &[f64], f: &[f64]) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    let mut start: Option<f64> = None;
    for (tk, fk) in t.iter().zip(f) {
        match (start, *fk <= 0.0) {
            (None, true) => start = Some(*tk),
            (Some(a), false) => {
                out.push([a, *tk]);
                start = None;
            }
            _ => {}
        }
    }
    if let (Some(a), Some(b)) = (start, t.last()) {
        out.push([a, *b]);
    }
    out
}
