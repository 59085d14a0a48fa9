//! Numerical settings, one group per stage. Defaults are converged for the reference case; each
//! stage's tests show what refining them changes.

use crate::error::Issues;
use crate::signal::{third_octave_bands, Band};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Numerics {
    pub geometry: GeometryNumerics,
    pub dynamics: DynamicsNumerics,
    pub roughness: RoughnessNumerics,
    pub ground: GroundNumerics,
}

/// Contact search grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GeometryNumerics {
    /// First position of the wheel centre along x [m].
    pub x_start: f64,
    /// Last position of the wheel centre along x [m].
    pub x_end: f64,
    /// Step of the wheel centre along x [m].
    pub x_step: f64,
    /// Lateral resolution of the contact search [m].
    pub lateral_step: f64,
}

impl Default for GeometryNumerics {
    fn default() -> Self {
        Self { x_start: -1.0, x_end: 1.5, x_step: 0.001, lateral_step: 0.0005 }
    }
}

/// Time integration and model options of stage 1 (and of its linear twin in stage 2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DynamicsNumerics {
    /// Time step [s]; `null` chooses it from the highest natural frequency of the system
    /// (contact springs included) and `steps_per_period`.
    pub time_step: Option<f64>,
    /// Time steps per period of the highest natural frequency when `time_step` is `null` [-].
    pub steps_per_period: f64,
    /// Plain rail simulated before the crossing region, from static equilibrium [s].
    pub lead_in: f64,
    /// Plain rail simulated after the crossing region, for the response to ring down [s].
    pub lead_out: f64,
    /// Rigid-body DOFs of the vehicle.
    pub vehicle_dofs: VehicleDofs,
    /// Whether the car body moves or is held fixed (its weight still acts on the bogies).
    pub car_body: CarBody,
}

impl Default for DynamicsNumerics {
    fn default() -> Self {
        Self {
            time_step: None,
            steps_per_period: 20.0,
            lead_in: 0.05,
            lead_out: 0.6,
            vehicle_dofs: VehicleDofs::Full17,
            car_body: CarBody::Free,
        }
    }
}

/// The vertical rigid-body vehicle model (physics-reference §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VehicleDofs {
    /// Car body and both bogies bounce, pitch and roll; four wheelsets bounce and roll (17 DOF).
    Full17,
    /// As `full17` without car-body and bogie roll (14 DOF, the seed's ground model).
    Bounce14,
}

/// Car body of the time-domain model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CarBody {
    /// The car body is a rigid body on the secondary suspension.
    Free,
    /// The car body does not move (acceptable above ≈10 Hz); the secondary springs act on the ground.
    Fixed,
}

/// Spectra of stage 2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RoughnessNumerics {
    /// Frequency resolution of the force spectrum after zero padding [Hz].
    pub frequency_resolution: f64,
    /// Highest frequency of the receptances and the equivalent roughness [Hz].
    pub max_frequency: f64,
    /// Lowest frequency of the equivalent-roughness wavelength bands [Hz].
    pub min_frequency: f64,
    /// Length of the detrending means and of the cosine taper at each end of the force record [s].
    pub edge_time: f64,
    /// A band is flagged as untrustworthy where |F0,1| falls below this fraction of its peak [-].
    pub min_unit_force_ratio: f64,
    /// A band is also flagged if its level moves by more than this when the record's end is
    /// detrended and tapered over twice `edge_time` [dB].
    pub max_processing_change_db: f64,
    /// Where the rail receptance R_R [m/N] of eq. (1) comes from: `moving_track` (default) or
    /// `ground_model` (seed Fig. 3c).
    pub rail_receptance: RailReceptanceSource,
}

impl Default for RoughnessNumerics {
    fn default() -> Self {
        Self {
            frequency_resolution: 0.25,
            max_frequency: 315.0,
            min_frequency: 2.0,
            edge_time: 0.05,
            min_unit_force_ratio: 1e-3,
            max_processing_change_db: 1.0,
            rail_receptance: RailReceptanceSource::MovingTrack,
        }
    }
}

/// Source of stage 2's rail receptance R_R: the 2×2 point and transfer receptances [m/N] of rail 1
/// and rail 2 at the leading wheelset's contacts, per frequency. R_W (the vehicle, its other
/// wheelsets on the moving track) and R_C do not change.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RailReceptanceSource {
    /// The lumped moving track of stage 1 (`track.vi_rail`, seed Fig. 2b): the same linear system
    /// as the time-domain model, as the equivalent-roughness method asks.
    #[default]
    MovingTrack,
    /// Stage 3's continuous two-rail track on the layered ground (`track.motiv`, `soil`), stationary
    /// harmonic load: R_11 = R_22 = (α_s + α_a)/2, R_12 = R_21 = (α_s − α_a)/2, computed on the ground
    /// stage's frequency grid (`numerics.ground`, extended to stage 2's range) and interpolated
    /// cubically in f. The seed's Fig. 3c comparison; stage 1 still runs on the moving track.
    GroundModel,
}

/// Wavenumber–frequency integration of stage 3.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GroundNumerics {
    /// Lowest one-third-octave band centre of the ground levels [Hz].
    pub min_band: f64,
    /// Highest one-third-octave band centre of the ground levels [Hz].
    pub max_band: f64,
    /// Frequencies per one-third-octave band at which the track–ground transfer functions are
    /// computed (log-spaced, then interpolated to the force spectrum's grid).
    pub frequencies_per_band: u32,
    /// Frequencies per band of the rail-to-receiver transfer where the receiver is several surface
    /// wavelengths away (above 5 × 0.9 C_s,min / distance): several surface-wave modes beat there,
    /// so |H(f)| has dips a few hertz apart.
    pub receiver_frequencies_per_band: u32,
    /// Relative wavenumber step Δk/k where the soil has its wave features (between 0.5 ω/C_p,max and
    /// 1.5 ω/C_s,min) [-]; the Rayleigh poles have widths ≈ η k/2.
    pub wavenumber_step: f64,
    /// Relative wavenumber step elsewhere [-].
    pub coarse_wavenumber_step: f64,
    /// Relative step of the track wavenumber β where the soil has its wave features [-] (the track
    /// response varies more slowly in β than G_zz does in γ).
    pub track_wavenumber_step: f64,
    /// Truncation of the track integrals over β (along the track) [rad/m].
    pub max_track_wavenumber: f64,
    /// Truncation of the strip integrals over γ (across the track) [rad/m]; beyond it G_zz ∝ 1/k
    /// tails are added in closed form.
    pub max_strip_wavenumber: f64,
    /// Frequency step of the quasi-static spectrum [Hz].
    pub quasi_static_resolution: f64,
    /// The vehicle whose receptance enters the dynamic loads.
    pub vehicle: GroundVehicle,
}

/// Vehicle model of stage 3's dynamic loads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GroundVehicle {
    /// The linear vertical vehicle without car-body and bogie roll (14 DOF, the seed's ground model).
    Bounce14,
    /// The linear vertical vehicle with car-body and bogie roll (17 DOF).
    Full17,
    /// Wheelsets alone, suspension neglected (valid above ≈ 10 Hz).
    FreeWheelsets,
}

/// Most nodes of one wavenumber grid (a bound for any input; validation keeps real grids far below).
pub const MAX_NODES: usize = 200_000;

/// How the node set of one frequency is laid out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeSpec {
    /// Start of the resolved region [rad/m] (below it the soil response is smooth).
    pub fine_start: f64,
    /// From `fine_start` to here the relative step is `mid_ratio` (body-wave branch points only).
    pub mid_end: f64,
    pub mid_ratio: f64,
    /// End of the fine region [rad/m].
    pub fine_end: f64,
    /// Relative step ρ in the fine region [-].
    pub fine_ratio: f64,
    /// Relative step beyond the fine region [-].
    pub coarse_ratio: f64,
    /// Largest absolute step beyond the fine region [rad/m] (resolves the strip's sinc).
    pub max_step: f64,
    /// Last node [rad/m].
    pub end: f64,
    /// Uniform intervals between 0 and `fine_start`.
    pub low_intervals: usize,
}

impl NodeSpec {
    /// The nodes, increasing from 0 to `end`.
    pub fn nodes(&self) -> Vec<f64> {
        let mut v = Vec::new();
        let n0 = self.low_intervals.max(1);
        let a = self.fine_start.min(self.end);
        for i in 0..n0 {
            v.push(a * i as f64 / n0 as f64);
        }
        let mut k = a;
        while k < self.end {
            v.push(k);
            let step = if k < self.mid_end {
                k * self.mid_ratio
            } else if k < self.fine_end {
                k * self.fine_ratio
            } else {
                (k * self.coarse_ratio).min(self.max_step)
            };
            k += step.max(1e-12);
            if v.len() > MAX_NODES {
                break;
            }
        }
        v.push(self.end);
        v.dedup_by(|b, a| (*b - *a).abs() <= 1e-14 * a.abs().max(1e-300));
        v
    }

    /// The length of [`NodeSpec::nodes`] in closed form, without building them (the cost model's
    /// count): each region's geometric run continues from where the previous one stopped, so the
    /// count is the loop's up to rounding.
    pub fn count(&self) -> usize {
        let a = self.fine_start.min(self.end);
        // Nodes k, k(1+r), … below `hi`; returns their number and the first node at or beyond `hi`.
        let run = |k: f64, hi: f64, ratio: f64| -> (f64, f64) {
            if !(k > 0.0 && hi > k && ratio > 0.0) {
                return (0.0, k);
            }
            let n = ((hi / k).ln() / ratio.ln_1p()).ceil().max(0.0);
            (n, k * ratio.ln_1p().mul_add(n, 0.0).exp())
        };
        let (n_mid, k) = run(a, self.mid_end.min(self.end), self.mid_ratio);
        let (n_fine, k) = run(k, self.fine_end.min(self.end), self.fine_ratio);
        // Beyond the fine region the step grows geometrically up to max_step, then stays.
        let cap = (self.max_step / self.coarse_ratio).min(self.end);
        let (n_coarse, k) = run(k, cap, self.coarse_ratio);
        let uniform = if self.max_step.is_finite() && self.max_step > 0.0 && self.end > k { ((self.end - k) / self.max_step).ceil() } else { 0.0 };
        let n = self.low_intervals.max(1) as f64 + n_mid + n_fine + n_coarse + uniform + 1.0;
        if n.is_finite() { (n as usize).min(MAX_NODES + 2) } else { MAX_NODES + 2 }
    }
}

/// The wave speeds of the soil that lay out stage 3's wavenumber grids [m/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveSpeeds {
    /// The slowest shear-wave speed C_s,min.
    pub cs_min: f64,
    /// The fastest shear-wave speed C_s,max.
    pub cs_max: f64,
    /// The fastest dilatational-wave speed C_p,max.
    pub cp_max: f64,
}

/// Stage 3's frequency grids [Hz]: log-spaced from the lower edge of the lowest band to the upper
/// edge of the highest, IEC 61260-1 base-10 edges ([`third_octave_bands`]).
#[derive(Debug, Clone, PartialEq)]
pub struct GroundFrequencies {
    /// The one-third-octave bands from `min_band` to `max_band`.
    pub bands: Vec<Band>,
    /// The transfer functions' grid: `frequencies_per_band` per band, plus one.
    pub main: Vec<f64>,
    /// The receiver's own frequencies, where it is several surface wavelengths away: the
    /// `receiver_frequencies_per_band` grid from [`GroundNumerics::dense_from`] on (empty unless
    /// it is denser than `main`).
    pub receiver_only: Vec<f64>,
    /// Where the receiver grid turns dense [Hz], when it is denser than `main`.
    pub dense_from: Option<f64>,
}

impl GroundFrequencies {
    /// Whether the receiver's transfer at `main[i]` is the main grid's (below the dense range).
    pub fn receiver_uses_main(&self, f: f64) -> bool {
        self.dense_from.is_none_or(|d| f < d)
    }
}

/// The wavenumber beyond which the field at distance d [m] is evanescent enough to neglect: beyond
/// the slowest wave by 30/d, where it decays at least as e^{-30} [rad/m].
pub fn receiver_wavenumber(omega: f64, slow_speed: f64, d: f64) -> f64 {
    omega / slow_speed + 30.0 / d
}

/// `n` ≥ 2 log-spaced values from `first` to `last`: first · e^{i ln(last/first)/(n−1)}.
pub fn log_spaced(first: f64, last: f64, n: usize) -> Vec<f64> {
    let n = n.max(2);
    let ln_ratio = (last / first).ln() / (n - 1) as f64;
    (0..n).map(|i| first * (ln_ratio * i as f64).exp()).collect()
}

impl GroundNumerics {
    /// Per band of the main grid, bounded by what validation accepts (so that an unvalidated
    /// scenario's estimate stays bounded).
    fn per_band(&self) -> usize {
        self.frequencies_per_band.clamp(1, MAX_FREQUENCIES_PER_BAND) as usize
    }

    fn receiver_per_band(&self) -> usize {
        self.receiver_frequencies_per_band.clamp(1, MAX_RECEIVER_FREQUENCIES_PER_BAND) as usize
    }

    /// The receiver grid is dense from here on [Hz]: five surface wavelengths (0.9 C_s,min) within
    /// the receiver distance [m], where several surface-wave modes beat.
    pub fn dense_from(cs_min: f64, distance: f64) -> f64 {
        5.0 * 0.9 * cs_min / distance
    }

    /// Stage 3's frequencies for a receiver dense from `f_dense` [Hz] on; `None` without a band.
    pub fn frequencies(&self, f_dense: f64) -> Option<GroundFrequencies> {
        let bands = third_octave_bands(self.min_band, self.max_band);
        let (lo, hi) = (bands.first()?.lower, bands.last()?.upper);
        let main = log_spaced(lo, hi, bands.len() * self.per_band() + 1);
        let dense_from = (self.receiver_per_band() > self.per_band()).then_some(f_dense);
        let receiver_only = match dense_from {
            Some(d) => log_spaced(lo, hi, bands.len() * self.receiver_per_band() + 1).into_iter().filter(|&f| f >= d).collect(),
            None => Vec::new(),
        };
        Some(GroundFrequencies { bands, main, receiver_only, dense_from })
    }

    /// The node layout of the soil's G_zz table and strip integrals at ω [rad/s] up to `end`
    /// [rad/m]: fine (relative step `wavenumber_step`) between 0.5 ω/C_p,max and 1.5 ω/C_s,min, where
    /// the Rayleigh poles and branch points are; coarser below 0.8 ω/C_s,max and beyond.
    pub fn node_spec(&self, omega: f64, end: f64, c: &WaveSpeeds) -> NodeSpec {
        NodeSpec {
            fine_start: 0.5 * omega / c.cp_max,
            mid_end: 0.8 * omega / c.cs_max,
            mid_ratio: (2.5 * self.wavenumber_step).min(self.coarse_wavenumber_step),
            fine_end: 1.5 * omega / c.cs_min,
            fine_ratio: self.wavenumber_step,
            coarse_ratio: self.coarse_wavenumber_step,
            max_step: f64::INFINITY,
            end,
            low_intervals: 8,
        }
    }

    /// The track wavenumbers β at ω up to `end`: [`GroundNumerics::node_spec`] with the coarser
    /// `track_wavenumber_step` (the track response varies more slowly in β than G_zz in γ).
    pub fn track_node_spec(&self, omega: f64, end: f64, c: &WaveSpeeds) -> NodeSpec {
        let mut s = self.node_spec(omega, end, c);
        s.fine_ratio = self.track_wavenumber_step;
        s.mid_ratio = s.mid_ratio.max(self.track_wavenumber_step);
        s.coarse_ratio = self.coarse_wavenumber_step.max(self.track_wavenumber_step);
        s
    }

    /// Where the G_zz table ends at ω [rad/m]: 20 ω/C_s,min, 20/h_min (the thinnest layer [m]) and
    /// 10/b (the strip's half width [m]), at most `max_strip_wavenumber`; G_zz ≈ A/k beyond.
    pub fn table_end(&self, omega: f64, cs_min: f64, h_min: f64, half_width: f64) -> f64 {
        (20.0 * omega / cs_min).max(if h_min.is_finite() { 20.0 / h_min } else { 0.0 }).max(10.0 / half_width).min(self.max_strip_wavenumber)
    }

    /// The γ nodes from the table's end to `max_strip_wavenumber`: geometric with ratio
    /// 1 + coarse_wavenumber_step, the last one at the truncation.
    pub fn strip_tail(&self, table_end: f64) -> Vec<f64> {
        let mut v = Vec::new();
        let mut g = table_end;
        while g < self.max_strip_wavenumber && v.len() <= MAX_NODES {
            g = (g * (1.0 + self.coarse_wavenumber_step)).min(self.max_strip_wavenumber);
            v.push(g);
        }
        v
    }

    /// The length of [`GroundNumerics::strip_tail`] in closed form.
    pub fn strip_tail_count(&self, table_end: f64) -> usize {
        let n = (self.max_strip_wavenumber / table_end).ln() / self.coarse_wavenumber_step.ln_1p();
        if n.is_finite() && n > 0.0 { (n.ceil() as usize).min(MAX_NODES + 1) } else { 0 }
    }
}

/// Most frequencies per band of the transfer functions and of the receiver.
pub const MAX_FREQUENCIES_PER_BAND: u32 = 64;
pub const MAX_RECEIVER_FREQUENCIES_PER_BAND: u32 = 128;

impl DynamicsNumerics {
    /// Stage 1's record [s]: the lead-in, the crossing region of `region_length` [m] at `speed`
    /// [m/s], the lead-out.
    pub fn record_duration(&self, region_length: f64, speed: f64) -> f64 {
        self.lead_in + region_length.abs() / speed + self.lead_out
    }

    /// Stage 1's sampling rate [Hz]: 1/time_step when given; otherwise steps_per_period × the
    /// highest natural frequency `f_max` [Hz], at least the damping rate [1/s] (RK4 is stable for
    /// real λΔt above −2.8, so a stiff damper needs the shorter step too), rounded up to a multiple
    /// of 500 Hz.
    pub fn sampling_rate(&self, f_max: f64, damping_rate: f64) -> f64 {
        match self.time_step {
            Some(dt) => 1.0 / dt,
            None => ((self.steps_per_period * f_max).max(damping_rate) / 500.0).ceil() * 500.0,
        }
    }

    /// Stage 1's time step [s] at that rate ([`DynamicsNumerics::sampling_rate`]).
    pub fn time_step_s(&self, f_max: f64, damping_rate: f64) -> f64 {
        self.time_step.unwrap_or_else(|| 1.0 / self.sampling_rate(f_max, damping_rate))
    }

    /// The time steps of a record of `duration` [s] at step `dt` [s].
    pub fn steps(duration: f64, dt: f64) -> f64 {
        (duration / dt).ceil()
    }
}

impl Default for GroundNumerics {
    fn default() -> Self {
        Self {
            min_band: 1.0,
            max_band: 250.0,
            frequencies_per_band: 4,
            receiver_frequencies_per_band: 16,
            wavenumber_step: 0.01,
            coarse_wavenumber_step: 0.04,
            track_wavenumber_step: 0.05,
            max_track_wavenumber: 50.0,
            max_strip_wavenumber: 500.0,
            quasi_static_resolution: 0.02,
            vehicle: GroundVehicle::Bounce14,
        }
    }
}

impl Numerics {
    pub(crate) fn validate(&self, path: &str, issues: &mut Issues) {
        let g = &self.geometry;
        let p = |f: &str| format!("{path}.geometry.{f}");
        super::bounds::check(issues, &p("x_start"), g.x_start);
        super::bounds::check(issues, &p("x_end"), g.x_end);
        if g.x_start.is_finite() && g.x_end.is_finite() && g.x_end <= g.x_start {
            issues.push(p("x_end"), "must be greater than x_start");
        }
        super::bounds::check(issues, &p("x_step"), g.x_step);
        super::bounds::check(issues, &p("lateral_step"), g.lateral_step);
        if g.x_step > 0.0 && (g.x_end - g.x_start) / g.x_step > 200_000.0 {
            issues.push(p("x_step"), "gives more than 200000 positions; use a coarser step or a shorter range");
        }
        let d = &self.dynamics;
        if let Some(dt) = d.time_step {
            super::bounds::check(issues, &format!("{path}.dynamics.time_step"), dt);
        }
        super::bounds::check(issues, &format!("{path}.dynamics.steps_per_period"), d.steps_per_period);
        super::bounds::check(issues, &format!("{path}.dynamics.lead_in"), d.lead_in);
        super::bounds::check(issues, &format!("{path}.dynamics.lead_out"), d.lead_out);
        let r = &self.roughness;
        super::bounds::check(issues, &format!("{path}.roughness.frequency_resolution"), r.frequency_resolution);
        super::bounds::check(issues, &format!("{path}.roughness.max_frequency"), r.max_frequency);
        super::bounds::check(issues, &format!("{path}.roughness.min_frequency"), r.min_frequency);
        super::bounds::check(issues, &format!("{path}.roughness.edge_time"), r.edge_time);
        super::bounds::check(issues, &format!("{path}.roughness.min_unit_force_ratio"), r.min_unit_force_ratio);
        super::bounds::check(issues, &format!("{path}.roughness.max_processing_change_db"), r.max_processing_change_db);
        let gr = &self.ground;
        super::bounds::check(issues, &format!("{path}.ground.min_band"), gr.min_band);
        super::bounds::check(issues, &format!("{path}.ground.max_band"), gr.max_band);
        if gr.min_band.is_finite() && gr.max_band.is_finite() && gr.max_band <= gr.min_band {
            issues.push(format!("{path}.ground.max_band"), "must be above min_band");
        }
        super::bounds::check_count(issues, &format!("{path}.ground.frequencies_per_band"), gr.frequencies_per_band);
        super::bounds::check_count(issues, &format!("{path}.ground.receiver_frequencies_per_band"), gr.receiver_frequencies_per_band);
        let p = |f: &str| format!("{path}.ground.{f}");
        super::bounds::check(issues, &p("wavenumber_step"), gr.wavenumber_step);
        super::bounds::check(issues, &p("coarse_wavenumber_step"), gr.coarse_wavenumber_step);
        super::bounds::check(issues, &p("track_wavenumber_step"), gr.track_wavenumber_step);
        super::bounds::check(issues, &p("max_track_wavenumber"), gr.max_track_wavenumber);
        super::bounds::check(issues, &p("max_strip_wavenumber"), gr.max_strip_wavenumber);
        super::bounds::check(issues, &p("quasi_static_resolution"), gr.quasi_static_resolution);
    }
}
