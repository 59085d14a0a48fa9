//! What a scenario will cost before it runs, from the scenario alone: the samples and state of
//! stage 1, the FFT length of stage 2 (imported forces included: zero padding makes it 1/(Δf·Δt)),
//! and frequencies × wavenumbers × wheelsets of stage 3, turned into memory [bytes] and work [s on
//! the reference machine]. Validation refuses a scenario beyond [`MEMORY_BUDGET_BYTES`] or
//! [`WORK_BUDGET_S`], naming the field that drives the cost.
//!
//! The counts mirror the grids the stages build (ground/transfer.rs `spec`, roughness/spectrum.rs
//! `padded_length`, dynamics `time_step`) closely enough for a budget; they are estimates, not the
//! grids themselves (this module must not import the stages it budgets).
//!
//! Calibration ([`COEFFICIENTS`]): `target/release/crossvib run` on the 2-core CI machine class
//! (shared, so ±30 %), reading `timing_ms` from the results, while one parameter grew at a time:
//! vehicles 1, 2, 4, 8, 12, 20; `numerics.ground` wavenumber_step 0.005, coarse_wavenumber_step
//! 0.01, track_wavenumber_step 0.025, frequencies_per_band 8, receiver_frequencies_per_band 32;
//! three soil layers; `numerics.dynamics.lead_out` 10 s; imported forces of growing length. The
//! coefficients are least-squares fits (through the origin) of each stage's time to its count, see
//! docs/model.md "Limits".

use super::numerics::{receiver_wavenumber, WaveSpeeds};
use super::{CrossingGeometry, DynamicsNumerics, GroundNumerics, HertzLaw, Scenario};

/// Peak memory a run may need [bytes] (the Web Worker's budget).
pub const MEMORY_BUDGET_BYTES: f64 = 512e6;
/// Work a run may take [s on the reference machine, native; the browser is slower].
pub const WORK_BUDGET_S: f64 = 30.0;

/// Seconds (or bytes) per counted unit of each stage. Stage 3's loads are the term long trains
/// grow (wheelsets² per frequency since the banded solve): keep them here when the loads get faster.
#[derive(Debug, Clone, Copy)]
pub struct Coefficients {
    /// Geometry: per wheel position × lateral sample [s].
    pub geometry_per_point: f64,
    /// Stage 1: per time step of the one-vehicle model [s].
    pub dynamics_per_step: f64,
    /// Stage 1: bytes kept per time step (records, outputs, the cache's copy and serialisation).
    pub dynamics_bytes_per_step: f64,
    /// Stage 2: per receptance frequency [s].
    pub receptance_per_frequency: f64,
    /// Stage 2: per FFT point × log2(points) [s].
    pub fft_per_point_log: f64,
    /// Stage 2: bytes per FFT point (complex buffer, scratch, detrended records, Bluestein's inner
    /// power-of-two transform for other lengths).
    pub fft_bytes_per_point: f64,
    /// Stage 3 transfer functions: per β node × γ node of one frequency [s].
    pub transfer_per_beta_gamma: f64,
    /// Stage 3 transfer functions: per γ node × soil layer of one frequency (G_zz) [s].
    pub transfer_per_gamma_layer: f64,
    /// Stage 3 bytes per β node of one frequency (six complex arrays and the weights).
    pub transfer_bytes_per_beta: f64,
    /// Stage 3 train transfer: per (wheelsets + 8) × β node of each transfer frequency [s] (the 8:
    /// the per-frequency work that does not grow with the train).
    pub train_per_wheelset_beta: f64,
    /// Stage 3 dynamic loads: per force frequency × wheelsets² [s] (assembling and clearing the
    /// n × n system; its banded solve grows only linearly once the band is full).
    pub loads_per_frequency_wheelset2: f64,
    /// Stage 3 dynamic loads: per force frequency × wheelset [s] (the banded solve, the amplitudes).
    pub loads_per_frequency_wheelset: f64,
}

/// The calibrated coefficients (see the module comment for how they were measured).
pub const COEFFICIENTS: Coefficients = Coefficients {
    geometry_per_point: 2.0e-8,
    dynamics_per_step: 2.5e-6,
    dynamics_bytes_per_step: 400.0,
    receptance_per_frequency: 3.0e-6,
    fft_per_point_log: 5.0e-9,
    fft_bytes_per_point: 100.0,
    transfer_per_beta_gamma: 2.4e-8,
    transfer_per_gamma_layer: 4.2e-7,
    transfer_bytes_per_beta: 200.0,
    train_per_wheelset_beta: 1.75e-7,
    loads_per_frequency_wheelset2: 2.1e-7,
    loads_per_frequency_wheelset: 1.8e-6,
};

/// One stage's estimate.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StageCost {
    pub stage: &'static str,
    /// Estimated work [s on the reference machine].
    pub work_s: f64,
    /// Estimated peak memory [bytes].
    pub memory_bytes: f64,
    /// The scenario field that drives this stage's cost most (a refusal names it).
    pub driver: String,
    /// The counts, in words (e.g. "80 wheelsets × 1260 frequencies").
    pub detail: String,
}

/// The estimate of a whole run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Cost {
    pub stages: Vec<StageCost>,
}

impl Cost {
    /// Total work [s].
    pub fn work_s(&self) -> f64 {
        self.stages.iter().map(|s| s.work_s).sum()
    }
    /// Peak memory [bytes]: stages run one after another, their outputs stay.
    pub fn memory_bytes(&self) -> f64 {
        self.stages.iter().map(|s| s.memory_bytes).sum()
    }
    /// The stage that costs the most work.
    pub fn heaviest(&self) -> Option<&StageCost> {
        self.stages.iter().max_by(|a, b| a.work_s.total_cmp(&b.work_s))
    }
    /// The stage that costs the most memory.
    pub fn largest(&self) -> Option<&StageCost> {
        self.stages.iter().max_by(|a, b| a.memory_bytes.total_cmp(&b.memory_bytes))
    }
}

/// Rates of stage 1's model from the scenario. Contacts are linearised at 3 P0, as stage 1 does
/// for its time step.
#[derive(Debug, Clone, Copy)]
pub struct Stage1Rates {
    /// Estimated highest natural frequency [Hz] (the rail between contact and pad).
    pub f_est: f64,
    /// Upper bound of ω_max from Gershgorin's theorem on M⁻¹K [rad/s].
    pub omega_bound: f64,
    /// Upper bound of |eig(M⁻¹C)| [1/s].
    pub damping_bound: f64,
    /// The damping field of the row that sets `damping_bound`.
    pub damping_field: &'static str,
}

/// [`Stage1Rates`] of a scenario.
pub fn stage1_rates(s: &Scenario) -> Stage1Rates {
    let v = &s.vehicle;
    // With the track measures: they may stiffen or damp the moving track.
    let t = &s.track.moving_with_measures();
    let e_star = s.contact.youngs_modulus / (2.0 * (1.0 - s.contact.poisson_ratio.powi(2)));
    // Hertz constant: given, or E*·0.8/√(1/(2 R)) (the smaller principal curvature is the rolling
    // one for any rail radius under 0.9 m); stage 1 computes it exactly.
    let c_h = match &s.contact.law {
        HertzLaw::Constant { hertz_constant } => *hertz_constant,
        HertzLaw::Radii { rail_transverse_radius, .. } => {
            let a = (0.5 / v.wheel_radius).min(0.5 / rail_transverse_radius.max(1e-3));
            0.8 * e_star / a.sqrt()
        }
        HertzLaw::LocalRadii => 0.8 * e_star * (2.0 * v.wheel_radius).sqrt(),
    };
    let k_h = 1.5 * c_h.powf(2.0 / 3.0) * (3.0 * s.static_wheel_load()).max(0.0).cbrt();
    let two_pi = 2.0 * std::f64::consts::PI;
    // The highest mode: the rail between the contact and the pad, with the wheel's share.
    let rail = (k_h * (1.0 / t.rail_mass + 2.0 / v.wheelset_mass) + t.pad_stiffness / t.rail_mass).sqrt() / two_pi;
    // A resilient baseplate: the sleeper sees its lower pad, and the plate has a mode of its own.
    let (k_seat, c_seat) = t.baseplate.map_or((t.pad_stiffness, t.pad_damping), |p| (p.lower_stiffness, p.lower_damping));
    let plate_k = t.baseplate.map_or(0.0, |p| (t.pad_stiffness + p.lower_stiffness) / p.mass);
    let plate_c = t.baseplate.map_or(0.0, |p| (t.pad_damping + p.lower_damping) / p.mass);
    let sleeper = ((2.0 * k_seat + 2.0 * t.ballast_stiffness) / t.sleeper_mass).sqrt() / two_pi;
    let f_est = rail.max(sleeper).max(plate_k.sqrt() / two_pi);
    // Gershgorin: each row's |K_ii| + Σ|K_ij| = 2 × the springs on that DOF (levers² for rolls).
    let (a, b) = (v.primary_semi_spacing, v.secondary_semi_spacing);
    let (lc, lr) = (v.contact_semi_spacing, s.track.motiv.rail_semi_spacing.max(v.contact_semi_spacing));
    let rows_k = [
        (k_h + t.pad_stiffness) / t.rail_mass,
        (2.0 * k_seat + 2.0 * t.ballast_stiffness) / t.sleeper_mass,
        (2.0 * k_seat * lr * lr + 2.0 * t.ballast_stiffness * lr * lr + t.ballast_rotational_stiffness) / t.sleeper_roll_inertia,
        plate_k,
        (2.0 * k_h + 2.0 * v.primary_stiffness) / v.wheelset_mass,
        (2.0 * k_h * lc * lc + 2.0 * v.primary_stiffness * a * a) / v.wheelset_roll_inertia,
        (4.0 * v.primary_stiffness + 2.0 * v.secondary_stiffness) / v.bogie_mass,
        (4.0 * v.primary_stiffness * v.bogie_semi_wheelbase.powi(2)) / v.bogie_pitch_inertia,
        (4.0 * v.primary_stiffness * a * a + 2.0 * v.secondary_stiffness * b * b) / v.bogie_roll_inertia,
        (4.0 * v.secondary_stiffness) / v.car_body_mass,
        (4.0 * v.secondary_stiffness * v.bogie_semi_spacing.powi(2)) / v.car_body_pitch_inertia,
        (4.0 * v.secondary_stiffness * b * b) / v.car_body_roll_inertia,
    ];
    // The sleeper's rows name the larger of its dampers.
    let sleeper_damper = if t.pad_damping >= t.ballast_damping { "track.vi_rail.pad_damping" } else { "track.vi_rail.ballast_damping" };
    let roll_damper = if t.ballast_rotational_damping > 2.0 * lr * lr * t.pad_damping.max(t.ballast_damping) {
        "track.vi_rail.ballast_rotational_damping"
    } else {
        sleeper_damper
    };
    let rows_c = [
        (t.pad_damping / t.rail_mass, "track.vi_rail.pad_damping"),
        ((2.0 * c_seat + 2.0 * t.ballast_damping) / t.sleeper_mass, sleeper_damper),
        (
            (2.0 * c_seat * lr * lr + 2.0 * t.ballast_damping * lr * lr + t.ballast_rotational_damping) / t.sleeper_roll_inertia,
            roll_damper,
        ),
        (plate_c, "track.measures.resilient_baseplate.loss_factor"),
        ((2.0 * v.primary_damping) / v.wheelset_mass, "vehicle.primary_damping"),
        ((2.0 * v.primary_damping * a * a) / v.wheelset_roll_inertia, "vehicle.primary_damping"),
        ((4.0 * v.primary_damping + 2.0 * v.secondary_damping) / v.bogie_mass, "vehicle.primary_damping"),
        ((4.0 * v.primary_damping * v.bogie_semi_wheelbase.powi(2)) / v.bogie_pitch_inertia, "vehicle.primary_damping"),
        ((4.0 * v.primary_damping * a * a + 2.0 * v.secondary_damping * b * b) / v.bogie_roll_inertia, "vehicle.secondary_damping"),
        ((4.0 * v.secondary_damping) / v.car_body_mass, "vehicle.secondary_damping"),
        ((4.0 * v.secondary_damping * v.bogie_semi_spacing.powi(2)) / v.car_body_pitch_inertia, "vehicle.secondary_damping"),
        ((4.0 * v.secondary_damping * b * b) / v.car_body_roll_inertia, "vehicle.secondary_damping"),
    ];
    let (c_max, c_field) = rows_c.iter().copied().fold((0.0, "track.vi_rail.pad_damping"), |m, r| if r.0 > m.0 { r } else { m });
    let omega_bound = (2.0 * rows_k.iter().copied().fold(0.0, f64::max)).sqrt();
    Stage1Rates { f_est, omega_bound, damping_bound: 2.0 * c_max, damping_field: c_field }
}

/// Stage 1's sampling rate [Hz]: the rule dynamics `time_step` applies
/// ([`DynamicsNumerics::sampling_rate`]) on the estimated highest frequency.
pub fn stage1_rate(s: &Scenario) -> f64 {
    let r = stage1_rates(s);
    s.numerics.dynamics.sampling_rate(r.f_est, r.damping_bound)
}

/// Duration of stage 1's record [s] ([`DynamicsNumerics::record_duration`] over the geometry's range).
pub fn stage1_duration(s: &Scenario) -> f64 {
    {
        let [xa, xb] = s.stage1_x_range();
        s.numerics.dynamics.record_duration(xb - xa, s.speed)
    }
}

/// The grids the cost counts, as the stages build them (the same definitions, scenario/numerics.rs).
#[derive(Debug, Clone, PartialEq)]
pub struct Counts {
    /// Stage 1's time steps at the estimated rate.
    pub time_steps: f64,
    /// Stage 3's transfer frequencies and the receiver's own (the denser grid far from the track).
    pub frequencies: usize,
    pub receiver_frequencies: usize,
    /// Track wavenumbers β over every frequency (counted in closed form).
    pub track_wavenumbers: f64,
    /// Strip wavenumbers γ of the G_zz tables over every frequency (closed form).
    pub strip_wavenumbers: f64,
    /// Σ over frequencies of γ nodes × β nodes (those beyond 1.5 ω/C_s at a quarter: coarser γ).
    pub beta_gamma: f64,
    /// The upper edge of the highest ground band [Hz] (0 without a band).
    pub top_frequency: f64,
}

/// Stage 1's time steps at the estimated rate.
fn counts_steps(s: &Scenario) -> f64 {
    DynamicsNumerics::steps(stage1_duration(s), 1.0 / stage1_rate(s))
}

/// The counts of a scenario's grids (bounded for any input; meaningful once its fields are valid).
pub fn counts(s: &Scenario) -> Counts {
    let gr = &s.numerics.ground;
    let positive = |v: f64| v.is_finite() && v > 0.0;
    let speeds = WaveSpeeds {
        cs_min: s.soil.iter().map(|l| l.shear_wave_speed).filter(|v| positive(*v)).fold(f64::INFINITY, f64::min),
        cs_max: s.soil.iter().map(|l| l.shear_wave_speed).filter(|v| positive(*v)).fold(0.0, f64::max),
        cp_max: s.soil.iter().map(|l| l.dilatational_wave_speed).filter(|v| positive(*v)).fold(0.0, f64::max),
    };
    let h_min = s.soil.iter().filter_map(|l| l.thickness).filter(|h| positive(*h)).fold(f64::INFINITY, f64::min);
    let grids = gr.frequencies(GroundNumerics::dense_from(speeds.cs_min, s.receiver.distance));
    let f_hi = grids.as_ref().and_then(|g| g.main.last().copied()).unwrap_or(0.0);
    let half_width = 0.5 * s.track.motiv.ground_interaction_width;
    let (mut sum_beta_gamma, mut sum_gamma, mut sum_beta, mut n_freq) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut per_frequency = |f: f64, receiver_only: bool| {
        let omega = 2.0 * std::f64::consts::PI * f;
        let k_table = gr.table_end(omega, speeds.cs_min, h_min, half_width);
        let n_gamma = (gr.node_spec(omega, k_table, &speeds).count() + gr.strip_tail_count(k_table)) as f64;
        let beta_recv = receiver_wavenumber(omega, 0.8 * speeds.cs_min, s.receiver.distance);
        let beta_max = if receiver_only { beta_recv.min(gr.max_track_wavenumber) } else { gr.max_track_wavenumber };
        let n_beta = gr.track_node_spec(omega, beta_max, &speeds).count() as f64;
        // β beyond 1.5 ω/C_s use coarser γ grids (≈ a quarter of the nodes).
        let n_beta_fine = gr.track_node_spec(omega, beta_max.min(1.5 * omega / speeds.cs_min), &speeds).count() as f64;
        sum_beta_gamma += n_gamma * (n_beta_fine + 0.25 * (n_beta - n_beta_fine).max(0.0));
        sum_gamma += n_gamma;
        sum_beta += n_beta;
        n_freq += 1.0;
    };
    let (n_main, n_own) = grids.as_ref().map_or((0, 0), |g| (g.main.len(), g.receiver_only.len()));
    if let Some(g) = &grids {
        g.main.iter().for_each(|&f| per_frequency(f, false));
        g.receiver_only.iter().for_each(|&f| per_frequency(f, true));
    }
    Counts {
        time_steps: counts_steps(s),
        frequencies: n_main,
        receiver_frequencies: n_own,
        track_wavenumbers: sum_beta,
        strip_wavenumbers: sum_gamma,
        beta_gamma: sum_beta_gamma,
        top_frequency: f_hi,
    }
}

/// The estimate for a scenario whose fields have passed their own checks./// The estimate for a scenario whose fields have passed their own checks.
pub fn estimate(s: &Scenario) -> Cost {
    let c = COEFFICIENTS;
    let mut stages = Vec::new();

    // Geometry: wheel positions × lateral samples (≈ 0.16 m of rail head across).
    let g = &s.numerics.geometry;
    let positions = ((g.x_end - g.x_start) / g.x_step).max(1.0);
    let lateral = 0.1 / g.lateral_step;
    let profile_points = match &s.crossing.geometry {
        CrossingGeometry::Slices(sl) => sl.slices.iter().map(Vec::len).sum::<usize>() as f64,
        CrossingGeometry::Design(_) => 0.0,
    };
    stages.push(StageCost {
        stage: "geometry",
        work_s: c.geometry_per_point * (positions * lateral + 50.0 * profile_points),
        memory_bytes: 200.0 * positions + 64.0 * profile_points,
        driver: "numerics.geometry.x_step".into(),
        detail: format!("{positions:.0} wheel positions × {lateral:.0} lateral samples"),
    });

    // Stage 1 (or the imported force) and the record stage 2 transforms.
    let r = &s.numerics.roughness;
    let (record_dt, record_len, record_driver) = match &s.imported_force {
        None => {
            let rate = stage1_rate(s);
            let steps = counts_steps(s).max(1.0);
            let rates = stage1_rates(s);
            let damped = s.numerics.dynamics.time_step.is_none() && rates.damping_bound > s.numerics.dynamics.steps_per_period * rates.f_est;
            let driver = if s.numerics.dynamics.time_step.is_some() {
                "numerics.dynamics.time_step"
            } else if damped {
                rates.damping_field
            } else {
                "speed"
            };
            stages.push(StageCost {
                stage: "dynamics",
                work_s: c.dynamics_per_step * steps,
                memory_bytes: c.dynamics_bytes_per_step * steps,
                driver: driver.into(),
                detail: format!(
                    "{steps:.0} time steps at {rate:.0} Hz over {:.2} s{}",
                    stage1_duration(s),
                    if damped { format!(" (the rate resolves the damping of {})", rates.damping_field) } else { String::new() }
                ),
            });
            (1.0 / rate, steps, if damped { rates.damping_field } else { "numerics.roughness.frequency_resolution" })
        }
        Some(h) => match h.sampling() {
            Some((dt, n, _)) => (dt, n as f64, "imported_force.time"),
            None => (f64::NAN, 0.0, "imported_force.time"),
        },
    };
    let n0 = 1.0 / (r.frequency_resolution * record_dt);
    let n_fft = if n0.is_finite() { n0.max(record_len).ceil() + 1.0 } else { f64::INFINITY };
    let n_rec = (r.max_frequency / r.frequency_resolution).floor();
    stages.push(StageCost {
        stage: "roughness",
        work_s: c.fft_per_point_log * n_fft * n_fft.max(2.0).log2() + c.receptance_per_frequency * n_rec,
        memory_bytes: c.fft_bytes_per_point * n_fft + 16.0 * record_len,
        driver: record_driver.into(),
        detail: if s.imported_force.is_some() {
            // In the user's terms: the upload's step, and the step from which this stage alone fits the memory budget.
            // 80 % of the budget leaves room for the other stages; 5 % up so the rounding never names a step below it.
            let step_min = 1.05 * c.fft_bytes_per_point / (r.frequency_resolution * 0.8 * MEMORY_BUDGET_BYTES);
            format!(
                "the uploaded force is sampled every {:.3e} s, which with Δf = {} Hz needs an FFT of {n_fft:.0} points (1/(Δf·Δt)); its memory fits from a step of about {:.1e} s",
                record_dt, r.frequency_resolution, step_min
            )
        } else {
            format!(
                "an FFT of {n_fft:.0} points (1/(Δf·Δt) with Δf = {} Hz, Δt = {:.3e} s) and {n_rec:.0} receptance frequencies",
                r.frequency_resolution, record_dt
            )
        },
    });

    // Stage 3, on the grids it builds.
    let k = counts(s);
    let gr = &s.numerics.ground;
    let layers = s.soil.len() as f64;
    let (sum_beta_gamma, sum_beta, n_freq, f_hi) = (k.beta_gamma, k.track_wavenumbers, (k.frequencies + k.receiver_frequencies) as f64, k.top_frequency);
    let sum_gamma_layers = k.strip_wavenumbers * layers;
    let transfer_work = c.transfer_per_beta_gamma * sum_beta_gamma + c.transfer_per_gamma_layer * sum_gamma_layers;
    let wheelsets = 4.0 * f64::from(s.vehicle.vehicles);
    let drivers = [
        (gr.wavenumber_step, 0.01, "numerics.ground.wavenumber_step"),
        (gr.coarse_wavenumber_step, 0.04, "numerics.ground.coarse_wavenumber_step"),
        (gr.track_wavenumber_step, 0.05, "numerics.ground.track_wavenumber_step"),
        (0.5 / f64::from(gr.frequencies_per_band.max(1)), 0.5 / 4.0, "numerics.ground.frequencies_per_band"),
        (0.5 / f64::from(gr.receiver_frequencies_per_band.max(1)), 0.5 / 16.0, "numerics.ground.receiver_frequencies_per_band"),
        (1.0 / gr.max_strip_wavenumber, 1.0 / 500.0, "numerics.ground.max_strip_wavenumber"),
        (1.0 / gr.max_track_wavenumber, 1.0 / 50.0, "numerics.ground.max_track_wavenumber"),
    ];
    // The field furthest on the costly side of its default drives the transfer cost.
    let transfer_driver = drivers
        .iter()
        .map(|(v, d, p)| (d / v, *p))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, p)| p)
        .unwrap_or("numerics.ground");
    stages.push(StageCost {
        stage: "ground_transfer",
        work_s: transfer_work,
        memory_bytes: c.transfer_bytes_per_beta * sum_beta,
        driver: transfer_driver.into(),
        detail: format!(
            "{n_freq:.0} frequencies × on average {:.0} track and {:.0} strip wavenumbers, {layers:.0} soil layers",
            sum_beta / n_freq.max(1.0),
            sum_gamma_layers / layers.max(1.0) / n_freq.max(1.0)
        ),
    });
    stages.push(StageCost {
        stage: "ground_train",
        work_s: c.train_per_wheelset_beta * (wheelsets + 8.0) * sum_beta,
        memory_bytes: 32.0 * sum_beta,
        driver: "vehicle.vehicles".into(),
        detail: format!("{wheelsets:.0} wheelsets × {n_freq:.0} frequencies"),
    });
    let n_force = (r.max_frequency.min(f_hi) / r.frequency_resolution).floor().max(1.0);
    stages.push(StageCost {
        stage: "ground_loads",
        work_s: n_force * (c.loads_per_frequency_wheelset2 * wheelsets.powi(2) + c.loads_per_frequency_wheelset * wheelsets),
        memory_bytes: 16.0 * n_force * wheelsets + 64.0 * wheelsets * wheelsets,
        driver: "vehicle.vehicles".into(),
        detail: format!("{wheelsets:.0} coupled wheelsets at {n_force:.0} force frequencies"),
    });
    if s.excitation.roughness.is_some() {
        // The line source's quadratic form per force frequency and wheelset pair, then its record:
        // one FFT per band of the receiver record and two more assessments (measured on the
        // plain-line-iso3095 preset: ≈ 46 ms and ≈ 46 ms).
        let record_s = (f64::from(s.vehicle.vehicles) * s.vehicle.length() + 2.0 * s.receiver.distance) / s.speed.max(1.0) + 10.0;
        let samples = record_s * (4.0 * f_hi).max(1000.0);
        let bands = (10.0 * (f_hi / 0.9).log10()).max(1.0);
        stages.push(StageCost {
            stage: "plain_line",
            work_s: 2.4e-6 * n_force * wheelsets.powi(2) + 1.4e-7 * bands * samples,
            memory_bytes: 48.0 * samples + 64.0 * wheelsets * wheelsets,
            driver: "excitation.roughness".into(),
            detail: format!("{wheelsets:.0} wheelsets at {n_force:.0} force frequencies, {bands:.0} bands of a {samples:.0}-sample record"),
        });
    }
    Cost { stages }
}

/// The budget check: `path: reason` for a scenario beyond either budget.
pub(crate) fn check_budget(s: &Scenario, issues: &mut crate::error::Issues) {
    let cost = estimate(s);
    let work = cost.work_s();
    if !(work <= WORK_BUDGET_S) {
        if let Some(h) = cost.heaviest() {
            issues.push(
                h.driver.clone(),
                format!(
                    "the run would take about {} s (most of it in {}: {}); the limit is {WORK_BUDGET_S} s",
                    fmt_sig(work),
                    h.stage,
                    h.detail
                ),
            );
        }
    }
    let mem = cost.memory_bytes();
    if !(mem <= MEMORY_BUDGET_BYTES) {
        if let Some(h) = cost.largest() {
            issues.push(
                h.driver.clone(),
                format!(
                    "the run would need about {} MB of memory (most of it in {}: {}); the limit is {} MB",
                    fmt_sig(mem / 1e6),
                    h.stage,
                    h.detail,
                    MEMORY_BUDGET_BYTES / 1e6
                ),
            );
        }
    }
}

/// Two significant digits, without exponent noise for ordinary sizes.
fn fmt_sig(v: f64) -> String {
    if !v.is_finite() {
        "∞".into()
    } else if v >= 10.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::ForceHistory;

    fn refusal(s: &Scenario) -> Vec<crate::error::FieldError> {
        s.validate()
    }

    /// Issue 14: 16 samples 10 ns apart zero-pad to 1/(Δf·Δt) = 4e8 FFT points (6.4 GB): refused,
    /// naming the field, before anything runs.
    #[test]
    fn a_ten_nanosecond_imported_force_is_refused_by_the_memory_budget() {
        let time: Vec<f64> = (0..16).map(|i| i as f64 * 1e-8).collect();
        let s = Scenario { imported_force: Some(ForceHistory { force: vec![5e4; 16], time }), ..Scenario::default() };
        let e = refusal(&s);
        let mem = e.iter().find(|e| e.reason.contains("MB of memory")).expect("a memory refusal");
        assert_eq!(mem.path, "imported_force.time");
        assert!(mem.reason.contains("400000001 points") && mem.reason.contains("sampled every 1.000e-8 s"), "{mem}");
        // The step it names fits: a record at that step passes the memory budget.
        let step: f64 = mem.reason.split("from a step of about ").nth(1).and_then(|t| t.split(' ').next()).and_then(|t| t.parse().ok()).expect("a step");
        let time: Vec<f64> = (0..16).map(|i| i as f64 * step * 1.01).collect();
        let ok = Scenario { imported_force: Some(ForceHistory { force: vec![5e4; 16], time }), ..Scenario::default() };
        assert!(!refusal(&ok).iter().any(|e| e.reason.contains("MB of memory")), "{:?}", refusal(&ok));
    }

    /// The estimate's stage-1 rate is the one stage 1 chooses (for the default and for a damping
    /// that sets the step), so its step count is the integration's.
    #[test]
    fn the_stage_1_rate_matches_the_integration() {
        let s = Scenario::default();
        let geometry = crate::geometry::contact_search(&s).unwrap();
        let out = crate::dynamics::run(&s, &geometry).unwrap();
        // Within one 500 Hz rounding step (the estimate's f_max is 2 % low: 567 against 576 Hz).
        assert!((stage1_rate(&s) - 1.0 / out.time_step_s).abs() <= 500.0, "{} vs {}", stage1_rate(&s), 1.0 / out.time_step_s);
        let mut d = Scenario::default();
        d.track.vi_rail.pad_damping = 1e7;
        let out = crate::dynamics::run(&d, &geometry).unwrap();
        let (est, got) = (stage1_rate(&d), 1.0 / out.time_step_s);
        assert!(got > 50_000.0 && (est / got - 1.0).abs() < 0.3, "{est} vs {got}");
        assert!(out.force_n[0].iter().all(|f| f.is_finite()));
    }

    /// Long trains: the loads grow as wheelsets² (the banded solve); 20 vehicles are estimated near
    /// the 2.7 s measured on the reference machine (loads 1.85 s), and the estimate names
    /// vehicle.vehicles.
    #[test]
    fn long_trains_are_estimated_by_their_wheelsets() {
        let mut s = Scenario::default();
        s.vehicle.vehicles = 20;
        let c = estimate(&s);
        let h = c.heaviest().unwrap();
        assert_eq!((h.stage, h.driver.as_str()), ("ground_loads", "vehicle.vehicles"));
        assert!(c.work_s() > 1.8 && c.work_s() < 3.6, "{}", c.work_s());
        assert!((h.work_s - 1.85).abs() < 0.5, "{}", h.work_s);
        assert!(s.validate().is_empty());
    }

    #[test]
    fn a_ground_grid_beyond_the_budget_names_its_finest_step() {
        let mut s = Scenario::default();
        s.numerics.ground.wavenumber_step = 1e-4;
        s.numerics.ground.frequencies_per_band = 64;
        let e = refusal(&s);
        assert_eq!(e.len(), 1, "{e:?}");
        assert_eq!(e[0].path, "numerics.ground.wavenumber_step");
        assert!(e[0].reason.contains("the limit is 30 s"), "{}", e[0]);
    }

    /// One definition of each grid (issue 26): on every preset the cost counts exactly the
    /// frequencies stage 3 builds (base-10 band edges, the receiver's dense grid), the β nodes of its
    /// solutions within 0.1 % (closed form; 2e-4 measured), and stage 1's steps at the chain's
    /// own time step.
    #[test]
    fn the_counts_are_the_chains_grids_on_the_presets() {
        let mut seen: Vec<Scenario> = Vec::new();
        for p in crate::scenario::presets::all() {
            let s = p.scenario();
            let k = counts(&s);
            let same_ground = |o: &Scenario| o.soil == s.soil && o.track.motiv == s.track.motiv && o.receiver == s.receiver && o.numerics.ground == s.numerics.ground;
            if !seen.iter().any(same_ground) {
                let t = crate::ground::GroundTransfer::compute(&s).unwrap();
                assert_eq!(k.frequencies, t.solutions.len(), "{}", p.id);
                assert_eq!(k.top_frequency, *t.grid.frequencies().last().unwrap(), "{}", p.id);
                let own = t.receiver_solutions().filter(|r| !t.solutions.iter().any(|m| std::ptr::eq(m, *r))).count();
                assert_eq!(k.receiver_frequencies, own, "{}", p.id);
                let beta: usize = t.solutions.iter().map(|x| x.beta_nodes()).sum::<usize>()
                    + t.receiver_solutions().filter(|r| !t.solutions.iter().any(|m| std::ptr::eq(m, *r))).map(|x| x.beta_nodes()).sum::<usize>();
                let rel = k.track_wavenumbers / beta as f64 - 1.0;
                eprintln!("{}: {} + {own} frequencies, β nodes {beta} counted {} ({rel:+.4})", p.id, k.frequencies, k.track_wavenumbers);
                assert!(rel.abs() < 1e-3, "{}: β nodes {beta}, counted {}", p.id, k.track_wavenumbers);
                seen.push(s.clone());
            }
            if ["reference", "speed-160", "trailing"].contains(&p.id.as_str()) {
                let geometry = crate::geometry::contact_search(&s).unwrap();
                let out = crate::dynamics::run(&s, &geometry).unwrap();
                let steps = DynamicsNumerics::steps(stage1_duration(&s), out.time_step_s);
                eprintln!("{}: {} samples, {steps} steps at dt = {:.4e} s; estimated {}", p.id, out.t_s.len(), out.time_step_s, k.time_steps);
                assert_eq!(steps as usize + 1, out.t_s.len(), "{}", p.id);
            }
        }
    }

    /// The closed-form count of a node layout against the nodes themselves.
    #[test]
    fn node_counts_match_the_nodes() {
        let s = Scenario::default();
        let speeds = WaveSpeeds { cs_min: 150.0, cs_max: 300.0, cp_max: 600.0 };
        for f in [0.9, 5.0, 40.0, 280.0] {
            let omega = 2.0 * std::f64::consts::PI * f;
            for spec in [s.numerics.ground.node_spec(omega, 500.0, &speeds), s.numerics.ground.track_node_spec(omega, 50.0, &speeds)] {
                let n = spec.nodes().len() as i64;
                assert!((spec.count() as i64 - n).abs() <= 1, "{f} Hz: {} counted, {n} nodes", spec.count());
            }
            let tail = s.numerics.ground.strip_tail(20.0);
            assert_eq!(s.numerics.ground.strip_tail_count(20.0), tail.len());
        }
    }

    /// An unvalidated scenario's estimate stays bounded: min_band 0 has no band, a huge
    /// frequencies_per_band counts at most the validated maximum (the app estimates while editing).
    #[test]
    fn unvalidated_grids_stay_bounded() {
        let mut s = Scenario::default();
        s.numerics.ground.min_band = 0.0;
        assert_eq!(counts(&s).frequencies, 0);
        let mut s = Scenario::default();
        s.numerics.ground.frequencies_per_band = u32::MAX;
        s.numerics.ground.receiver_frequencies_per_band = u32::MAX;
        let k = counts(&s);
        assert_eq!(k.frequencies, 25 * 64 + 1);
        assert!(!s.field_errors().is_empty());
    }

    #[test]
    fn the_defaults_and_presets_fit_the_budgets() {
        for p in crate::scenario::presets::all() {
            let c = estimate(&p.scenario());
            assert!(c.work_s() < 5.0 && c.memory_bytes() < 100e6, "{}: {c:?}", p.id);
        }
    }

    /// The plain line counts only with `excitation.roughness`, and its line source grows with the
    /// square of the wheelsets (the coupled pairs).
    #[test]
    fn the_plain_line_is_counted_with_roughness() {
        let plain = |s: &Scenario| estimate(s).stages.into_iter().find(|x| x.stage == "plain_line");
        let mut s = Scenario::default();
        assert!(plain(&s).is_none());
        s.excitation.roughness = crate::scenario::presets::find("plain-line-iso3095").unwrap().scenario().excitation.roughness;
        let one = plain(&s).unwrap();
        assert_eq!(one.driver, "excitation.roughness");
        s.vehicle.vehicles = 4;
        let four = plain(&s).unwrap();
        assert!(four.work_s > 8.0 * one.work_s && four.work_s < 16.0 * one.work_s, "{} vs {}", four.work_s, one.work_s);
    }
}
