//! The input of the chain: one serde type for everything, its defaults (the seed paper's reference
//! case), presets, validation and the share-link codec.
//!
//! A scenario file may give only the fields it changes: every missing field takes the reference
//! case's value. Unknown fields are rejected, so a misspelt name never passes silently.

mod assessment;
pub mod bounds;
pub mod building;
mod contact;
pub mod cost;
pub mod discrete;
mod crossing;
mod edit;
mod json_path;
pub mod excitation;
pub mod numerics;
pub mod presets;
mod receiver;
pub mod share;
mod soil;
pub mod uploads;
mod measures;
mod track;
mod vehicle;
mod wheel;

pub use assessment::{AssessmentInputs, Bs6472Place, DinArea, FtaCategory, FtaEvents, Standards};
pub use excitation::{Excitation, LongWavelength, Roughness};
pub use discrete::{DiscreteSource, FlatShape, RailJoint, WheelFlat};
pub use contact::{Contact, ContactModel, HertzLaw};
pub use crossing::{Crossing, CrossingDesign, CrossingGeometry, RampShape, RunningDirection, SlicedCrossing};
pub use numerics::{CarBody, DynamicsNumerics, GeometryNumerics, GroundNumerics, GroundVehicle, Numerics, RailReceptanceSource, RoughnessNumerics, VehicleDofs};
pub use building::{Building, BuildingMethod, DinRoute, FloorKind, Footprint, Foundation, FtaAnalysis, FtaBuilding, Room};
pub use receiver::{Receiver, ReceiverSide, VelocityReference};
pub use soil::{SoilBase, SoilLayer};
pub use measures::{BaseplateModel, ElementStiffness, FloatingSlab, MeasureStiffnesses, ResilientBaseplate, ResilientElement, ResilientMat, TrackMeasures};
pub use track::{BallastPlacement, ContinuousTrack, GroundCoupling, MovingBaseplate, MovingTrack, Track};
pub use vehicle::Vehicle;
pub use wheel::{Wheel, WheelProfile};

use crate::error::{FieldError, Issues};
use serde::{Deserialize, Serialize};

/// Schema tag of the scenario format written by this build.
pub const SCENARIO_SCHEMA: &str = "crossvib-scenario/1";

/// Highest train speed accepted [m/s] (432 km/h).
pub const MAX_SPEED: f64 = 120.0;

/// Longest time-domain record stage 1 may need [s] (lead-in + crossing region / speed + lead-out).
pub const MAX_RECORD_TIME: f64 = 300.0;

/// A speed above this fraction of the soil's slowest Rayleigh-wave speed gets a warning.
pub const SPEED_WARNING_FRACTION: f64 = 0.5;

/// Most time steps stage 1 may take with a given `numerics.dynamics.time_step`.
pub const MAX_TIME_STEPS: f64 = 4e6;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// Format tag, `crossvib-scenario/1`.
    pub schema: String,
    /// Train speed [m/s].
    pub speed: f64,
    pub vehicle: Vehicle,
    pub wheel: Wheel,
    pub crossing: Crossing,
    pub track: Track,
    pub contact: Contact,
    /// Soil layers from the surface down; see `soil_base` for what the last one is.
    pub soil: Vec<SoilLayer>,
    pub soil_base: SoilBase,
    pub receiver: Receiver,
    pub numerics: Numerics,
    /// A contact-force time history from another simulation, used in place of stage 1.
    pub imported_force: Option<ForceHistory>,
    /// What the receiver's time history is assessed against (standards, area, passages).
    pub assessment: AssessmentInputs,
    /// Sources besides the crossing: the discrete source (crossing, wheel flat, rail joint; omitted
    /// when it is the crossing) and plain-line roughness (absent = none).
    #[serde(skip_serializing_if = "Excitation::is_default")]
    pub excitation: Excitation,
}

impl Default for Scenario {
    /// The seed paper's reference case: benchmark vehicle at 80 km/h in the facing move over a
    /// UK-like 1:9.25 crossing, Table 1 track, 1 m soft layer over a stiffer halfspace, receiver at 16 m.
    fn default() -> Self {
        Self {
            schema: SCENARIO_SCHEMA.to_string(),
            speed: 80.0 / 3.6,
            vehicle: Vehicle::default(),
            wheel: Wheel::default(),
            crossing: Crossing::default(),
            track: Track::default(),
            contact: Contact::default(),
            soil: vec![SoilLayer::seed_top_layer(), SoilLayer::seed_halfspace()],
            soil_base: SoilBase::Halfspace,
            receiver: Receiver::default(),
            numerics: Numerics::default(),
            imported_force: None,
            assessment: AssessmentInputs::default(),
            excitation: Excitation::default(),
        }
    }
}

/// A vertical contact-force history on the crossing rail: samples `force` [N] (total, including the
/// static load) at times `time` [s], strictly increasing.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ForceHistory {
    pub time: Vec<f64>,
    pub force: Vec<f64>,
}

impl ForceHistory {
    /// How stage 2 samples the history: (step [s], samples, uniform). A uniform history keeps its
    /// mean step; any other is resampled linearly to its smallest step. `None` when the times do
    /// not increase or the step is not finite.
    pub fn sampling(&self) -> Option<(f64, usize, bool)> {
        let n = self.time.len();
        if n < 2 {
            return None;
        }
        let (t0, t1) = (self.time[0], self.time[n - 1]);
        let dt_mean = (t1 - t0) / (n - 1) as f64;
        let uniform = self.time.iter().enumerate().all(|(i, t)| (t - (t0 + i as f64 * dt_mean)).abs() <= 1e-6 * dt_mean);
        if uniform && dt_mean > 0.0 && dt_mean.is_finite() {
            return Some((dt_mean, n, true));
        }
        let dt = self.time.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
        let m = ((t1 - t0) / dt).floor() + 1.0;
        (dt > 0.0 && dt.is_finite() && m.is_finite()).then(|| (dt, m.min(usize::MAX as f64) as usize, false))
    }

    /// Reads `t, F` rows (seconds, newtons); the separator and a decimal comma are detected
    /// ([`uploads::read_force_csv`], which also says how the file was read).
    pub fn from_csv(text: &str) -> Result<Self, FieldError> {
        uploads::read_force_csv(text).map(|r| r.history)
    }

    fn validate(&self, path: &str, issues: &mut Issues) {
        if self.time.len() != self.force.len() {
            issues.push(path, format!("has {} times but {} forces", self.time.len(), self.force.len()));
            return;
        }
        if self.time.len() < 16 {
            issues.push(path, format!("needs at least 16 samples (got {})", self.time.len()));
            return;
        }
        if self.time.len() > 2_000_000 {
            issues.push(path, "has more than 2 000 000 samples");
            return;
        }
        if self.time.iter().chain(&self.force).any(|v| !v.is_finite()) {
            issues.push(path, "contains a value that is not a finite number");
            return;
        }
        if let Some(i) = self.time.windows(2).position(|w| w[1] <= w[0]) {
            issues.push(format!("{path}.time[{}]", i + 1), "times must increase strictly");
        }
        if self.force.iter().any(|f| f.abs() > 5e6) {
            issues.push(format!("{path}.force"), "exceeds 5 MN: is it in newtons?");
        }
        let span = self.time[self.time.len() - 1] - self.time[0];
        if span.is_finite() && span > MAX_RECORD_TIME {
            issues.push(format!("{path}.time"), format!("spans {span:.3e} s; at most {MAX_RECORD_TIME} s are accepted"));
        }
        if let Some((dt, n, _)) = self.sampling() {
            if n > 4_000_000 {
                issues.push(format!("{path}.time"), format!("would be resampled to {n} samples at its smallest step {dt:.3e} s (at most 4 000 000): resample it uniformly"));
            }
        }
    }

    /// Stage 2 needs the record to resolve its highest frequency: at least 2 samples per period.
    fn validate_against(&self, path: &str, max_frequency: f64, issues: &mut Issues) {
        if let Some((dt, _, _)) = self.sampling() {
            if max_frequency.is_finite() && dt > 0.5 / max_frequency {
                issues.push(
                    format!("{path}.time"),
                    format!("samples {dt:.3e} s apart cannot resolve numerics.roughness.max_frequency = {max_frequency} Hz (at most {:.3e} s)", 0.5 / max_frequency),
                );
            }
        }
    }
}

impl Scenario {
    /// Every problem with the scenario, as `path: reason`; empty when it is valid.
    pub fn validate(&self) -> Vec<FieldError> {
        let mut issues = Issues { errors: self.field_errors() };
        // The budget needs every field in range: it is checked last, once the rest is valid.
        if issues.errors.is_empty() {
            cost::check_budget(self, &mut issues);
        }
        issues.errors
    }

    /// Every problem with the scenario's fields, as `path: reason`, without the cost budget: what
    /// must be empty before [`cost::estimate`] may count the scenario's grids.
    pub fn field_errors(&self) -> Vec<FieldError> {
        let mut issues = Issues::default();
        if self.schema != SCENARIO_SCHEMA {
            issues.push("schema", format!("must be \"{SCENARIO_SCHEMA}\" (got \"{}\")", self.schema));
        }
        let speed_in_range = bounds::bound("speed").is_some_and(|b| b.holds(self.speed));
        if !speed_in_range {
            issues.push("speed", format!("must be in (0, {MAX_SPEED}] m/s (got {})", crate::error::num(self.speed)));
        }
        self.vehicle.validate("vehicle", &mut issues);
        self.wheel.validate("wheel", &mut issues);
        self.crossing.validate("crossing", &mut issues);
        self.track.validate("track", &mut issues);
        self.contact.validate("contact", &mut issues);
        soil::validate("soil", &self.soil, self.soil_base, &mut issues);
        self.receiver.validate("receiver", &mut issues);
        self.numerics.validate("numerics", &mut issues);
        if let Some(f) = &self.imported_force {
            f.validate("imported_force", &mut issues);
            if issues.errors.is_empty() {
                f.validate_against("imported_force", self.numerics.roughness.max_frequency, &mut issues);
            }
        }
        self.assessment.validate("assessment", &mut issues);
        self.excitation.validate("excitation", self.imported_force.is_some(), &mut issues);
        self.validate_record(&mut issues);
        if let Some(cr) = self.lowest_rayleigh_speed_bound() {
            // Out of range is said once, above.
            if speed_in_range && self.speed >= 0.9 * cr {
                issues.push(
                    "speed",
                    format!(
                        "{:.1} m/s is too close to the soil's lowest wave speed ({cr:.0} m/s); the linear ground model is not valid there",
                        self.speed
                    ),
                );
            }
        }
        if issues.errors.is_empty() {
            self.validate_stage1_steps(&mut issues);
        }
        issues.errors
    }

    /// A given `numerics.dynamics.time_step` must keep stage 1's explicit integration (RK4: stable
    /// for |λ Δt| below about 2.8) stable for the stiffest and the most damped motion.
    fn validate_stage1_steps(&self, issues: &mut Issues) {
        if self.imported_force.is_some() {
            return;
        }
        let Some(dt) = self.numerics.dynamics.time_step else { return };
        let cost::Stage1Rates { omega_bound, damping_bound, damping_field, .. } = cost::stage1_rates(self);
        if omega_bound * dt > 2.0 {
            issues.push(
                "numerics.dynamics.time_step",
                format!(
                    "{dt:.3e} s is too long for the stiffest motion of stage 1 (up to {:.0} Hz with these masses and stiffnesses): use at most {:.3e} s, or null",
                    omega_bound / (2.0 * std::f64::consts::PI),
                    2.0 / omega_bound
                ),
            );
        } else if damping_bound * dt > 2.0 {
            issues.push(
                "numerics.dynamics.time_step",
                format!(
                    "{dt:.3e} s is too long for the most damped motion of stage 1 (rate {damping_bound:.3e} 1/s, from {damping_field}): use at most {:.3e} s, or null",
                    2.0 / damping_bound
                ),
            );
        }
    }

    /// Stage 1's record must stay bounded: the crossing region at this speed, plus lead-in and
    /// lead-out, and (with a given time step) the number of steps.
    fn validate_record(&self, issues: &mut Issues) {
        let d = &self.numerics.dynamics;
        let [xa, xb] = self.stage1_x_range();
        let duration = d.record_duration(xb - xa, self.speed);
        if duration.is_nan() || duration <= 0.0 || !self.speed.is_finite() || self.speed <= 0.0 {
            return; // the fields themselves are reported
        }
        if duration > MAX_RECORD_TIME {
            issues.push(
                "speed",
                format!(
                    "at {} m/s the time-domain record over numerics.geometry would last {duration:.0} s (at most {MAX_RECORD_TIME} s)",
                    self.speed
                ),
            );
        } else if let Some(dt) = d.time_step.filter(|dt| *dt > 0.0) {
            if duration / dt > MAX_TIME_STEPS {
                issues.push(
                    "numerics.dynamics.time_step",
                    format!("gives {:.0} steps over the {duration:.2} s record (at most {MAX_TIME_STEPS})", duration / dt),
                );
            }
        }
    }

    /// A lower bound of the soil's Rayleigh wave speeds: 0.87 × the lowest shear wave speed [m/s].
    fn lowest_rayleigh_speed_bound(&self) -> Option<f64> {
        self.soil
            .iter()
            .map(|l| l.shear_wave_speed)
            .filter(|c| c.is_finite() && *c > 0.0)
            .reduce(f64::min)
            .map(|c| 0.87 * c)
    }

    /// Speeds at which the train's own speed starts to matter for the ground: a warning, in plain
    /// words, when it exceeds [`SPEED_WARNING_FRACTION`] of the slowest Rayleigh-wave speed of the
    /// soil layers (each computed from the Rayleigh equation as if it were a halfspace). Validation
    /// refuses speeds from 0.9 × 0.87 c_S,min on.
    pub fn speed_warnings(&self) -> Vec<String> {
        let slowest = self
            .soil
            .iter()
            .enumerate()
            .map(|(i, l)| (i, l.rayleigh_wave_speed()))
            .filter(|(_, c)| c.is_finite() && *c > 0.0)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match slowest {
            Some((i, c_r)) if self.speed > SPEED_WARNING_FRACTION * c_r => vec![format!(
                "the train runs at {:.0} km/h, {:.0} % of the Rayleigh-wave speed of soil layer {} ({:.0} m/s = {:.0} km/h): \
                 the ground's response to the moving axle loads grows steeply as the speed approaches it, and the \
                 linear model (small strains, no soil non-linearity) is less reliable there",
                self.speed * 3.6,
                100.0 * self.speed / c_r,
                i + 1,
                c_r,
                c_r * 3.6
            )],
            _ => Vec::new(),
        }
    }

    /// Parses a scenario from JSON; a parse error names the field it stopped at.
    pub fn from_json(text: &str) -> Result<Self, FieldError> {
        // serde would also read a struct from an array (`[]` = every default): only an object is a scenario.
        match text.trim_start().chars().next() {
            Some('{') => {}
            Some(c) => {
                let what = match c {
                    '[' => "an array",
                    '"' => "a string",
                    't' | 'f' => "a boolean",
                    'n' => "null",
                    '-' | '0'..='9' => "a number",
                    _ => "not JSON",
                };
                return Err(FieldError::new("scenario", format!("must be a JSON object {{...}} (got {what})")));
            }
            None => return Err(FieldError::new("scenario", "is empty: expected a JSON object {...}")),
        }
        serde_json::from_str(text).map_err(|e| {
            let reason = crate::error::without_position(&e.to_string());
            let path = json_path::path_of_error(text, e.line(), e.column());
            FieldError::new(if path.is_empty() { "scenario".to_string() } else { path }, reason)
        })
    }

    /// Parses and validates: the scenario, or every problem found.
    pub fn parse_valid(text: &str) -> Result<Self, Vec<FieldError>> {
        let s = Self::from_json(text).map_err(|e| vec![e])?;
        let errors = s.validate();
        if errors.is_empty() {
            Ok(s)
        } else {
            Err(errors)
        }
    }

    /// Pretty JSON of the scenario.
    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Static load of one wheel [N].
    pub fn static_wheel_load(&self) -> f64 {
        self.vehicle.static_wheel_load()
    }

    /// Averaging time T of every band level in the chain [s]: `receiver.averaging_time`, or the
    /// passage time (train length + 2 × receiver distance) / speed. Stage 2 uses the same T for the
    /// averaging length L = v·T of the roughness bands, so T cancels through the linear chain.
    /// Stage 1's x range [m]: numerics.geometry's over a crossing, the source's own otherwise
    /// ([`Excitation::stage1_range`]).
    pub fn stage1_x_range(&self) -> [f64; 2] {
        let g = &self.numerics.geometry;
        self.excitation.stage1_range(self.vehicle.wheel_radius).unwrap_or([g.x_start, g.x_end])
    }

    pub fn averaging_time(&self) -> f64 {
        self.receiver.averaging_time.unwrap_or_else(|| {
            (f64::from(self.vehicle.vehicles) * self.vehicle.length() + 2.0 * self.receiver.distance) / self.speed
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid() {
        assert_eq!(Scenario::default().validate(), vec![]);
    }

    #[test]
    fn a_crawling_speed_or_a_tiny_step_is_a_field_error() {
        for speed in [1e-3, 1e-320] {
            let s = Scenario { speed, ..Scenario::default() };
            assert!(s.validate().iter().any(|e| e.path == "speed"), "{:?}", s.validate());
        }
        let mut t = Scenario { speed: 1.0, ..Scenario::default() };
        t.numerics.dynamics.time_step = Some(1e-7);
        assert!(t.validate().iter().any(|e| e.path == "numerics.dynamics.time_step"));
    }

    /// A speed out of range is said once, with a readable number; one in range but near the soil's
    /// Rayleigh speed is refused for that reason.
    #[test]
    fn speed_refusals_name_one_reason_with_a_readable_number() {
        let s = Scenario { speed: 1e300, ..Scenario::default() };
        let e: Vec<String> = s.validate().iter().filter(|e| e.path == "speed").map(ToString::to_string).collect();
        assert_eq!(e, vec!["speed: must be in (0, 120] m/s (got 1e300)".to_string()]);
        let mut near = Scenario::default();
        near.soil[0].shear_wave_speed = 80.0;
        near.speed = 0.95 * near.lowest_rayleigh_speed_bound().unwrap();
        let e: Vec<String> = near.validate().iter().filter(|e| e.path == "speed").map(ToString::to_string).collect();
        assert_eq!(e.len(), 1, "{e:?}");
        assert!(e[0].contains("too close to the soil's lowest wave speed"), "{e:?}");
    }

    /// Issue 14: only a JSON object is a scenario (serde would read `[]` as every default).
    #[test]
    fn only_an_object_is_a_scenario() {
        for text in ["[]", "3", "\"x\"", "null", "true", "", "  [1]"] {
            let e = Scenario::from_json(text).unwrap_err();
            assert_eq!(e.path, "scenario", "{text}: {e}");
            assert!(e.reason.contains("JSON object"), "{text}: {e}");
        }
        assert!(Scenario::from_json(" {} ").is_ok());
    }

    /// Issue 14: dampings of 1e300 passed validation and ended in "not finite" / "diverged".
    #[test]
    fn huge_dampings_masses_and_stiffnesses_are_refused_by_name() {
        let cases: [(&str, fn(&mut Scenario)); 6] = [
            ("track.motiv.pad_damping", |s| s.track.motiv.pad_damping = 1e300),
            ("vehicle.primary_damping", |s| s.vehicle.primary_damping = 1e300),
            ("track.vi_rail.ballast_stiffness", |s| s.track.vi_rail.ballast_stiffness = 1e30),
            ("vehicle.wheelset_mass", |s| s.vehicle.wheelset_mass = 1e-30),
            ("track.motiv.rail_bending_stiffness", |s| s.track.motiv.rail_bending_stiffness = 1e20),
            ("vehicle.car_body_mass", |s| s.vehicle.car_body_mass = 1e12),
        ];
        for (path, set) in cases {
            let mut s = Scenario::default();
            set(&mut s);
            let e = s.validate();
            assert_eq!(e.len(), 1, "{path}: {e:?}");
            assert_eq!(e[0].path, path);
            assert!(e[0].reason.len() < 120 && e[0].reason.contains("e"), "{}", e[0]);
        }
    }

    /// A given time step must keep the explicit integration stable for the stiffest and the most
    /// damped motion (a stiff pad at 1e-4 s diverged before).
    #[test]
    fn a_given_time_step_too_long_for_the_model_is_refused() {
        let mut s = Scenario::default();
        s.numerics.dynamics.time_step = Some(1e-4);
        s.track.vi_rail.pad_stiffness = 1e10;
        s.track.vi_rail.rail_mass = 20.0;
        let e = s.validate();
        assert!(e.iter().any(|e| e.path == "numerics.dynamics.time_step" && e.reason.contains("stiffest")), "{e:?}");
        let mut d = Scenario::default();
        d.numerics.dynamics.time_step = Some(1e-4);
        d.track.vi_rail.pad_damping = 1e7;
        let e = d.validate();
        assert!(e.iter().any(|e| e.path == "numerics.dynamics.time_step" && e.reason.contains("track.vi_rail.pad_damping")), "{e:?}");
    }

    #[test]
    fn partial_json_fills_from_defaults() {
        let s = Scenario::from_json(r#"{"speed": 44.4}"#).unwrap();
        assert_eq!(s.speed, 44.4);
        assert_eq!(s.vehicle, Vehicle::default());
    }

    #[test]
    fn unknown_field_is_named() {
        let e = Scenario::from_json(r#"{"vehicle": {"car_mass": 1}}"#).unwrap_err();
        assert_eq!(e.path, "vehicle.car_mass");
    }

    #[test]
    fn wrong_type_is_named() {
        let e = Scenario::from_json(r#"{"soil": [{"thickness": 1, "shear_wave_speed": "fast"}]}"#).unwrap_err();
        assert_eq!(e.path, "soil[0].shear_wave_speed");
    }

    #[test]
    fn every_problem_is_reported_at_once() {
        let mut s = Scenario { speed: -1.0, ..Scenario::default() };
        s.soil[1].shear_wave_speed = 1000.0; // above Cp/sqrt(2)
        s.soil[0].thickness = None;
        s.soil[0].loss_factor = f64::NAN;
        let paths: Vec<String> = s.validate().into_iter().map(|e| e.path).collect();
        for want in ["speed", "soil[1].shear_wave_speed", "soil[0].thickness", "soil[0].loss_factor"] {
            assert!(paths.iter().any(|p| p == want), "{want} missing from {paths:?}");
        }
    }

    #[test]
    fn shear_speed_message_names_the_poisson_bound() {
        let mut s = Scenario::default();
        s.soil[1].shear_wave_speed = 1000.0;
        let e = s.validate();
        assert!(e.iter().any(|e| e.to_string()
            == "soil[1].shear_wave_speed: must be below 955 m/s, the P-wave speed / √2, for a Poisson ratio in [0, 0.5)"));
    }

    #[test]
    fn wheel_points_must_be_a_function_of_y() {
        let mut s = Scenario::default();
        s.wheel.profile = WheelProfile::Measured { points: vec![[0.0, 0.0], [0.01, 0.0], [0.005, 0.001]] };
        let e = s.validate();
        assert_eq!(e.len(), 1, "{e:?}");
        assert_eq!(e[0].path, "wheel.profile.points[2]");
    }

    #[test]
    fn tagged_enums_reject_unknown_fields() {
        let e = Scenario::from_json(r#"{"wheel": {"profile": {"kind": "hollow_worn", "depth": 0.001, "width": 0.06, "centre": 0.0, "colour": 1}}}"#);
        assert!(e.is_err());
        let ok = Scenario::from_json(r#"{"wheel": {"profile": {"kind": "hollow_worn", "depth": 0.001, "width": 0.06, "centre": 0.0}}}"#);
        assert!(ok.is_ok(), "{ok:?}");
        let ok = Scenario::from_json(r#"{"crossing": {"geometry": {"kind": "design", "angle_n": 15}}}"#).unwrap();
        match ok.crossing.geometry {
            CrossingGeometry::Design(d) => assert_eq!(d.angle_n, 15.0),
            _ => panic!(),
        }
    }

    #[test]
    fn passage_time_is_the_default_averaging_time() {
        let s = Scenario::default();
        assert!((s.averaging_time() - (25.0 + 32.0) / (80.0 / 3.6)).abs() < 1e-12);
        let mut t = s.clone();
        t.receiver.averaging_time = Some(1.0);
        assert_eq!(t.averaging_time(), 1.0);
    }

    #[test]
    fn a_speed_near_the_soils_rayleigh_speed_is_warned_about() {
        let s = Scenario::default();
        assert!(s.speed_warnings().is_empty());
        // The soft-soil preset's 120 m/s top layer: c_R ≈ 110 m/s, so 70 m/s is above half of it.
        let mut soft = presets::find("soil-soft").unwrap().scenario();
        soft.speed = 70.0;
        assert!(soft.validate().is_empty());
        let w = soft.speed_warnings();
        assert_eq!(w.len(), 1);
        assert!(w[0].contains("252 km/h") && w[0].contains("layer 1"), "{}", w[0]);
        soft.speed = 40.0;
        assert!(soft.speed_warnings().is_empty());
    }

    #[test]
    fn force_csv_reads_header_and_rows() {
        let f = ForceHistory::from_csv("t_s,F_N\n0,1\n0.001, 2\n# c\n0.002;3\n").unwrap();
        assert_eq!(f.time, vec![0.0, 0.001, 0.002]);
        assert_eq!(f.force, vec![1.0, 2.0, 3.0]);
        let e = ForceHistory::from_csv("0,1\nx,y\n").unwrap_err();
        assert!(e.reason.contains("line 2"));
    }
}
