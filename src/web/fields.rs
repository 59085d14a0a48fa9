//! The catalogue of editable scalar fields: for each, the path that `Scenario::validate()` uses (so
//! its messages land next to the field), a label, the display unit and its factor from SI, a
//! sensible range for the slider and the number box, and how to read and write the value.
//!
//! Choices (enums), the soil table and uploads have their own editors; everything else that the
//! scenario holds is listed here, so that every field of the scenario can be edited.

use crate::scenario::{CrossingDesign, CrossingGeometry, HertzLaw, Scenario, WheelProfile};

/// One editable number.
#[derive(Clone, Copy)]
pub struct Field {
    /// Path of the field as `validate()` names it, e.g. `wheel.profile.depth`.
    pub path: &'static str,
    pub label: &'static str,
    /// Display unit ("" for dimensionless).
    pub unit: &'static str,
    /// display value = SI value × factor.
    pub factor: f64,
    /// Slider / number-box range (validation's, `scenario::bounds`, converted: [`display_range`])
    /// and step, in display units.
    pub min: f64,
    pub max: f64,
    pub step: f64,
    /// Show a slider next to the number box (the main parameters).
    pub slider: bool,
    /// A sentence for the tooltip: what the value means.
    pub help: &'static str,
    /// Whether the field applies to the scenario (variant fields hide otherwise).
    pub visible: fn(&Scenario) -> bool,
    /// The SI value; `None` when "auto" (for fields with `auto`) or not applicable.
    pub get: fn(&Scenario) -> Option<f64>,
    /// Writes an SI value.
    pub set: fn(&mut Scenario, f64),
    /// For optional values: the label of the automatic choice, how to select it, and the SI value
    /// to start from when the user switches it off.
    pub auto: Option<AutoChoice>,
    /// The value is an integer.
    pub integer: bool,
}

/// The automatic choice of an optional value: its label, how to select it, and the SI value to
/// start from when it is switched off.
pub type AutoChoice = (&'static str, fn(&mut Scenario), f64);

/// A titled group of fields, shown as one collapsible panel.
pub struct Group {
    pub id: &'static str,
    pub title: &'static str,
    /// Open on first load (the main parameters).
    pub open: bool,
    pub fields: Vec<Field>,
}

/// The validation bound of `path` (`crate::scenario::bounds::BOUNDS`) in display units
/// (SI × `factor`): an open minimum (a speed of 0) starts one `step` above it. Rounded to 12
/// significant digits so that the ends read as typed (0.005 m × 1e3 is 5 mm, not 5.000000000000001).
/// (NaN, NaN) for a path without a bound (a defect: the tests list every field's).
pub fn display_range(path: &str, factor: f64, step: f64) -> (f64, f64) {
    match crate::scenario::bounds::bound(path) {
        Some(b) => {
            let min = round_12(b.min * factor) + if b.open_min { step } else { 0.0 };
            (min, round_12(b.max * factor))
        }
        None => (f64::NAN, f64::NAN),
    }
}

fn round_12(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let scale = 10f64.powi(11 - v.abs().log10().floor() as i32);
    (v * scale).round() / scale
}

fn always(_: &Scenario) -> bool {
    true
}

/// A plain f64 field at `s.<path>`.
macro_rules! num {
    ($path:literal, $label:literal, $unit:literal, $factor:expr, $step:expr, $slider:expr, $help:literal, $($f:ident).+) => {
        Field {
            path: $path,
            label: $label,
            unit: $unit,
            factor: $factor,
            min: display_range($path, $factor, $step).0,
            max: display_range($path, $factor, $step).1,
            step: $step,
            slider: $slider,
            help: $help,
            visible: always,
            get: |s: &Scenario| Some(s.$($f).+),
            set: |s: &mut Scenario, v: f64| s.$($f).+ = v,
            auto: None,
            integer: false,
        }
    };
}

fn hollow(s: &Scenario) -> bool {
    matches!(s.wheel.profile, WheelProfile::HollowWorn { .. })
}

fn design(s: &Scenario) -> bool {
    matches!(s.crossing.geometry, CrossingGeometry::Design(_))
}

/// A number at `<$prefix><$path>` inside a part of the scenario that `$at` / `$at_mut` reach
/// (`None` where the scenario has no such part: nothing to read, nothing written), shown when
/// `$visible`. `$($f).+` is the number's place in the part; `@value` when the part is the number.
/// One macro for every editor of a variant's numbers (the crossing design, the source, roughness).
macro_rules! part_field {
    ($prefix:literal, $path:literal, $label:literal, $unit:literal, $factor:expr, $step:expr, $slider:expr, $visible:expr, $help:literal, $at:path, $at_mut:path, @value) => {
        $crate::web::fields::Field {
            get: |s: &Scenario| $at(s).copied(),
            set: |s: &mut Scenario, v: f64| {
                if let Some(p) = $at_mut(s) {
                    *p = v
                }
            },
            ..part_field!(@frame $prefix, $path, $label, $unit, $factor, $step, $slider, $visible, $help)
        }
    };
    ($prefix:literal, $path:literal, $label:literal, $unit:literal, $factor:expr, $step:expr, $slider:expr, $visible:expr, $help:literal, $at:path, $at_mut:path, $($f:ident).+) => {
        $crate::web::fields::Field {
            get: |s: &Scenario| $at(s).map(|p| p.$($f).+),
            set: |s: &mut Scenario, v: f64| {
                if let Some(p) = $at_mut(s) {
                    p.$($f).+ = v
                }
            },
            ..part_field!(@frame $prefix, $path, $label, $unit, $factor, $step, $slider, $visible, $help)
        }
    };
    (@frame $prefix:literal, $path:literal, $label:literal, $unit:literal, $factor:expr, $step:expr, $slider:expr, $visible:expr, $help:literal) => {
        $crate::web::fields::Field {
            path: concat!($prefix, $path),
            label: $label,
            unit: $unit,
            factor: $factor,
            min: $crate::web::fields::display_range(concat!($prefix, $path), $factor, $step).0,
            max: $crate::web::fields::display_range(concat!($prefix, $path), $factor, $step).1,
            step: $step,
            slider: $slider,
            help: $help,
            visible: $visible,
            get: |_: &Scenario| None,
            set: |_: &mut Scenario, _: f64| {},
            auto: None,
            integer: false,
        }
    };
}
pub(super) use part_field;

fn design_part(s: &Scenario) -> Option<&CrossingDesign> {
    match &s.crossing.geometry {
        CrossingGeometry::Design(d) => Some(d),
        _ => None,
    }
}

fn design_part_mut(s: &mut Scenario) -> Option<&mut CrossingDesign> {
    match &mut s.crossing.geometry {
        CrossingGeometry::Design(d) => Some(d),
        _ => None,
    }
}

/// A field of the parametric crossing design.
macro_rules! design {
    ($path:literal, $label:literal, $unit:literal, $factor:expr, $step:expr, $slider:expr, $help:literal, $f:ident) => {
        part_field!("crossing.geometry.", $path, $label, $unit, $factor, $step, $slider, design, $help, design_part, design_part_mut, $f)
    };
}

/// A field of the hollow-wear modification.
macro_rules! hollow {
    ($path:literal, $label:literal, $step:expr, $help:literal, $f:ident) => {
        Field {
            path: concat!("wheel.profile.", $path),
            label: $label,
            unit: "mm",
            factor: 1e3,
            min: display_range(concat!("wheel.profile.", $path), 1e3, $step).0,
            max: display_range(concat!("wheel.profile.", $path), 1e3, $step).1,
            step: $step,
            slider: true,
            help: $help,
            visible: hollow,
            get: |s: &Scenario| match &s.wheel.profile {
                WheelProfile::HollowWorn { $f, .. } => Some(*$f),
                _ => None,
            },
            set: |s: &mut Scenario, v: f64| {
                if let WheelProfile::HollowWorn { $f, .. } = &mut s.wheel.profile {
                    *$f = v
                }
            },
            auto: None,
            integer: false,
        }
    };
}

/// The main parameters, first on the page.
pub fn main_fields() -> Vec<Field> {
    vec![
        num!("speed", "Train speed", "km/h", 3.6, 1.0, true,
            "Speed of the train over the crossing (the seed uses 80 and 160 km/h).", speed),
        num!("receiver.distance", "Receiver distance", "m", 1.0, 0.5, true,
            "Distance of the ground-surface receiver from the track centre line (the seed uses 16 m).", receiver.distance),
    ]
}

/// Every group of scalar fields, in page order (the main fields are not repeated).
pub fn groups() -> Vec<Group> {
    vec![
        Group {
            id: "wheel",
            title: "Wheel",
            open: true,
            fields: vec![
                hollow!("depth", "Wear depth", 0.1,
                    "Depth of the hollow worn into the tread; a false flange remains at the field side.", depth),
                hollow!("width", "Worn band width", 1.0, "Width of the hollow-worn band.", width),
                hollow!("centre", "Hollow centre", 0.5,
                    "Lateral position of the deepest point, from the taping line, positive to the field side.", centre),
                num!("wheel.lateral_offset", "Wheelset lateral offset", "mm", 1e3, 0.5, true,
                    "Sideways shift of the wheelset, positive towards the field side of the crossing rail.", wheel.lateral_offset),
            ],
        },
        Group {
            id: "crossing",
            title: "Crossing",
            open: true,
            fields: vec![
                design!("angle_n", "Crossing angle 1:N", "N", 1.0, 0.25, true,
                    "Crossing angle as 1:N; larger N is a shallower crossing.", angle_n),
                design!("nose_tip_lowering", "Nose-tip lowering (dip)", "mm", 1e3, 0.1, true,
                    "How far the nose top lies below the running surface at its tip.", nose_tip_lowering),
                design!("nose_ramp_length", "Nose ramp length (dip)", "m", 1.0, 0.01, true,
                    "Length over which the nose top rises from the tip to the running surface.", nose_ramp_length),
                design!("wing_rail_raise", "Wing-rail raise", "mm", 1e3, 0.1, true,
                    "Height of the wing rail above the running surface where fully raised.", wing_rail_raise),
                design!("wing_raise_start", "Wing raise starts at x", "m", 1.0, 0.01, false,
                    "Position along x where the wing-rail raise begins (x = 0 is the theoretical point).", wing_raise_start),
                design!("wing_raise_length", "Wing raise length", "m", 1.0, 0.01, false,
                    "Length over which the wing-rail raise develops.", wing_raise_length),
                design!("flangeway_width", "Flangeway width", "mm", 1e3, 0.5, false,
                    "Gap between the wing rail and the nose.", flangeway_width),
                design!("nose_tip_width", "Nose tip width", "mm", 1e3, 0.5, false,
                    "Width of the nose at its tip (the actual point).", nose_tip_width),
                design!("cross_slope", "Cross slope", "", 1.0, 0.005, false,
                    "Cross slope of the running surfaces (1:20 is 0.05).", cross_slope),
                design!("theoretical_point", "Theoretical point at x", "m", 1.0, 0.01, false,
                    "Where the two gauge lines intersect; the nose tip lies N × tip width beyond it.", theoretical_point),
                design!("gauge_face_offset", "Gauge-face offset", "mm", 1e3, 0.1, false,
                    "Lateral distance from the wheel's taping line (zero offset) to the gauge face of nose and closure rail.", gauge_face_offset),
                design!("gauge_corner_radius", "Gauge corner radius", "mm", 1e3, 0.1, false,
                    "Radius of the gauge corners of the nose and the closure rail.", gauge_corner_radius),
                design!("wing_corner_radius", "Wing-rail corner radius", "mm", 1e3, 0.1, false,
                    "Radius of the wing rail's gauge corner.", wing_corner_radius),
                design!("nose_cut_edge_radius", "Nose top edge radius", "mm", 1e3, 0.1, false,
                    "Rounding between the flat-cut nose top and its gauge corners.", nose_cut_edge_radius),
                design!("nose_chamfer_depth", "Nose-front chamfer depth", "mm", 1e3, 0.5, false,
                    "Extra lowering at the very tip (the rounded-off nose front), fading over the chamfer length.", nose_chamfer_depth),
                design!("nose_chamfer_length", "Nose-front chamfer length", "mm", 1e3, 1.0, false,
                    "Length over which the nose-front chamfer fades out.", nose_chamfer_length),
            ],
        },
        Group {
            id: "track",
            title: "Track, moving subsystem (stages 1–2, seed Table 1 VI-Rail)",
            open: false,
            fields: vec![
                num!("track.vi_rail.ballast_stiffness", "Ballast stiffness", "MN/m", 1e-6, 5.0, true,
                    "Vertical ballast stiffness per spring (the seed's sensitivity study halves and doubles 390 MN/m).", track.vi_rail.ballast_stiffness),
                num!("track.vi_rail.ballast_damping", "Ballast damping", "kN s/m", 1e-3, 10.0, false,
                    "Vertical ballast damping per spring.", track.vi_rail.ballast_damping),
                num!("track.vi_rail.rail_mass", "Rail mass", "kg", 1.0, 1.0, false,
                    "Mass of each rail in the moving subsystem.", track.vi_rail.rail_mass),
                num!("track.vi_rail.pad_stiffness", "Rail pad stiffness", "MN/m", 1e-6, 10.0, false,
                    "Vertical stiffness of the rail pad, per rail.", track.vi_rail.pad_stiffness),
                num!("track.vi_rail.pad_damping", "Rail pad damping", "kN s/m", 1e-3, 10.0, false,
                    "Vertical damping of the rail pad, per rail.", track.vi_rail.pad_damping),
                num!("track.vi_rail.sleeper_mass", "Sleeper mass", "kg", 1.0, 10.0, false,
                    "Sleeper mass.", track.vi_rail.sleeper_mass),
                num!("track.vi_rail.sleeper_roll_inertia", "Sleeper roll inertia", "kg m²", 1.0, 1.0, false,
                    "Moment of inertia of the sleeper about the track axis (\"pitching\" in Table 1).", track.vi_rail.sleeper_roll_inertia),
                num!("track.vi_rail.ballast_rotational_stiffness", "Ballast rotational stiffness", "MN m/rad", 1e-6, 0.5, false,
                    "Rotational ballast stiffness under the sleeper.", track.vi_rail.ballast_rotational_stiffness),
                num!("track.vi_rail.ballast_rotational_damping", "Ballast rotational damping", "kN m s/rad", 1e-3, 0.5, false,
                    "Rotational ballast damping under the sleeper.", track.vi_rail.ballast_rotational_damping),
                num!("track.vi_rail.pad_lateral_stiffness", "Pad lateral stiffness", "MN/m", 1e-6, 10.0, false,
                    "Lateral pad stiffness (Table 1; not used by the vertical model).", track.vi_rail.pad_lateral_stiffness),
                num!("track.vi_rail.pad_lateral_damping", "Pad lateral damping", "kN s/m", 1e-3, 10.0, false,
                    "Lateral pad damping (Table 1; not used by the vertical model).", track.vi_rail.pad_lateral_damping),
                num!("track.vi_rail.ballast_lateral_stiffness", "Ballast lateral stiffness", "MN/m", 1e-6, 1.0, false,
                    "Lateral ballast stiffness (Table 1; not used by the vertical model).", track.vi_rail.ballast_lateral_stiffness),
                num!("track.vi_rail.ballast_lateral_damping", "Ballast lateral damping", "kN s/m", 1e-3, 10.0, false,
                    "Lateral ballast damping (Table 1; not used by the vertical model).", track.vi_rail.ballast_lateral_damping),
            ],
        },
        Group {
            id: "motiv",
            title: "Track on the ground (stage 3, seed Table 1 MOTIV)",
            open: false,
            fields: vec![
                num!("track.motiv.rail_bending_stiffness", "Rail bending stiffness EI", "MN m²", 1e-6, 0.1, false,
                    "Bending stiffness of each rail.", track.motiv.rail_bending_stiffness),
                num!("track.motiv.rail_mass", "Rail mass", "kg/m", 1.0, 1.0, false,
                    "Mass per unit length of each rail (Table 1 gives 195 kg/m).", track.motiv.rail_mass),
                num!("track.motiv.pad_stiffness", "Rail pad stiffness", "MN/m²", 1e-6, 10.0, false,
                    "Pad stiffness per rail per unit length.", track.motiv.pad_stiffness),
                num!("track.motiv.pad_damping", "Rail pad damping", "kN s/m²", 1e-3, 10.0, false,
                    "Pad damping per rail per unit length.", track.motiv.pad_damping),
                num!("track.motiv.sleeper_mass", "Sleeper mass", "kg/m", 1.0, 10.0, false,
                    "Sleeper mass per unit length of track.", track.motiv.sleeper_mass),
                num!("track.motiv.sleeper_roll_inertia", "Sleeper roll inertia", "kg m²/m", 1.0, 1.0, false,
                    "Sleeper roll inertia per unit length.", track.motiv.sleeper_roll_inertia),
                num!("track.motiv.ballast_mass", "Ballast mass", "kg/m", 1.0, 10.0, false,
                    "Ballast mass per unit length (Table 1: 0).", track.motiv.ballast_mass),
                num!("track.motiv.ballast_stiffness", "Ballast stiffness", "MN/m²", 1e-6, 10.0, false,
                    "Ballast stiffness per unit length.", track.motiv.ballast_stiffness),
                num!("track.motiv.ballast_damping", "Ballast damping", "kN s/m²", 1e-3, 10.0, false,
                    "Ballast damping per unit length.", track.motiv.ballast_damping),
                Field {
                    get: |s| s.track.motiv.ballast_roll_stiffness,
                    set: |s, v| s.track.motiv.ballast_roll_stiffness = Some(v),
                    auto: Some(("uniform ballast over the width, k_b b²/3", |s| s.track.motiv.ballast_roll_stiffness = None, 8.4e8)),
                    ..num!("track.motiv.ballast_roll_stiffness", "Ballast roll stiffness", "MN m/rad per m", 1e-6, 1.0, false,
                        "Roll stiffness of the ballast under the sleeper per unit length; its damping follows c_b/k_b.", speed)
                },
                num!("track.motiv.ground_interaction_width", "Ballast–ground width", "m", 1.0, 0.1, false,
                    "Width of the ballast–ground interface (3.2 m in the seed).", track.motiv.ground_interaction_width),
                num!("track.motiv.rail_semi_spacing", "Rail semi-spacing", "m", 1.0, 0.01, false,
                    "Half the lateral distance between the rails.", track.motiv.rail_semi_spacing),
            ],
        },
        Group {
            id: "vehicle",
            title: "Vehicle (Manchester benchmark coach)",
            open: false,
            fields: vec![
                num!("vehicle.car_body_mass", "Car body mass", "kg", 1.0, 100.0, false, "Car body mass.", vehicle.car_body_mass),
                num!("vehicle.car_body_pitch_inertia", "Car body pitch inertia", "kg m²", 1.0, 1e4, false, "About the lateral axis.", vehicle.car_body_pitch_inertia),
                num!("vehicle.car_body_roll_inertia", "Car body roll inertia", "kg m²", 1.0, 100.0, false, "About the longitudinal axis.", vehicle.car_body_roll_inertia),
                num!("vehicle.bogie_mass", "Bogie frame mass", "kg", 1.0, 10.0, false, "Bogie frame mass.", vehicle.bogie_mass),
                num!("vehicle.bogie_pitch_inertia", "Bogie pitch inertia", "kg m²", 1.0, 10.0, false, "Bogie frame pitch inertia.", vehicle.bogie_pitch_inertia),
                num!("vehicle.bogie_roll_inertia", "Bogie roll inertia", "kg m²", 1.0, 10.0, false, "Bogie frame roll inertia.", vehicle.bogie_roll_inertia),
                num!("vehicle.wheelset_mass", "Wheelset mass", "kg", 1.0, 10.0, false, "Mass of one wheelset.", vehicle.wheelset_mass),
                num!("vehicle.wheelset_roll_inertia", "Wheelset roll inertia", "kg m²", 1.0, 10.0, false, "Wheelset roll inertia.", vehicle.wheelset_roll_inertia),
                num!("vehicle.wheel_radius", "Wheel radius", "mm", 1e3, 1.0, false, "Nominal rolling radius.", vehicle.wheel_radius),
                num!("vehicle.primary_stiffness", "Primary stiffness", "MN/m", 1e-6, 0.01, false, "Primary vertical stiffness per axlebox.", vehicle.primary_stiffness),
                num!("vehicle.primary_damping", "Primary damping", "kN s/m", 1e-3, 0.5, false, "Primary vertical damping per axlebox.", vehicle.primary_damping),
                num!("vehicle.primary_semi_spacing", "Primary spring semi-spacing", "m", 1.0, 0.01, false, "Lateral semi-spacing of the primary springs.", vehicle.primary_semi_spacing),
                num!("vehicle.secondary_stiffness", "Secondary stiffness", "MN/m", 1e-6, 0.01, false, "Secondary vertical stiffness per bogie side.", vehicle.secondary_stiffness),
                num!("vehicle.secondary_damping", "Secondary damping", "kN s/m", 1e-3, 0.5, false, "Secondary vertical damping per bogie side.", vehicle.secondary_damping),
                num!("vehicle.secondary_semi_spacing", "Secondary spring semi-spacing", "m", 1.0, 0.01, false, "Lateral semi-spacing of the secondary springs.", vehicle.secondary_semi_spacing),
                num!("vehicle.contact_semi_spacing", "Contact semi-spacing", "m", 1.0, 0.01, false, "Half the lateral distance between the two wheel–rail contacts.", vehicle.contact_semi_spacing),
                num!("vehicle.bogie_semi_wheelbase", "Bogie semi-wheelbase", "m", 1.0, 0.01, false, "Axle to bogie centre.", vehicle.bogie_semi_wheelbase),
                num!("vehicle.bogie_semi_spacing", "Bogie semi-spacing", "m", 1.0, 0.1, false, "Half the distance between bogie centres.", vehicle.bogie_semi_spacing),
                num!("vehicle.car_body_overhang", "Car body overhang", "m", 1.0, 0.1, false, "Car body length beyond each bogie centre.", vehicle.car_body_overhang),
                Field {
                    integer: true,
                    get: |s| Some(f64::from(s.vehicle.vehicles)),
                    set: |s, v| s.vehicle.vehicles = to_u32(v),
                    ..num!("vehicle.vehicles", "Vehicles in the train", "", 1.0, 1.0, false, "Number of coaches, each with two bogies.", speed)
                },
            ],
        },
        Group {
            id: "contact",
            title: "Wheel–rail contact (Hertz)",
            open: false,
            fields: vec![
                num!("contact.youngs_modulus", "Young's modulus", "GPa", 1e-9, 1.0, false, "Steel of wheel and rail.", contact.youngs_modulus),
                num!("contact.poisson_ratio", "Poisson's ratio", "", 1.0, 0.01, false, "Steel of wheel and rail.", contact.poisson_ratio),
                Field {
                    visible: |s| matches!(s.contact.law, HertzLaw::Radii { .. }),
                    get: |s| match &s.contact.law {
                        HertzLaw::Radii { rail_transverse_radius, .. } => Some(*rail_transverse_radius),
                        _ => None,
                    },
                    set: |s, v| {
                        if let HertzLaw::Radii { rail_transverse_radius, .. } = &mut s.contact.law {
                            *rail_transverse_radius = v
                        }
                    },
                    ..num!("contact.law.rail_transverse_radius", "Rail transverse radius", "mm", 1e3, 5.0, false,
                        "Rail head radius across the rail at the contact (200 mm reproduces the seed's 1.11 GN/m).", speed)
                },
                Field {
                    visible: |s| matches!(s.contact.law, HertzLaw::Radii { .. }),
                    get: |s| match &s.contact.law {
                        HertzLaw::Radii { wheel_transverse_radius, .. } => *wheel_transverse_radius,
                        _ => None,
                    },
                    set: |s, v| {
                        if let HertzLaw::Radii { wheel_transverse_radius, .. } = &mut s.contact.law {
                            *wheel_transverse_radius = Some(v)
                        }
                    },
                    auto: Some(("conical tread", |s| {
                        if let HertzLaw::Radii { wheel_transverse_radius, .. } = &mut s.contact.law {
                            *wheel_transverse_radius = None
                        }
                    }, 0.5)),
                    ..num!("contact.law.wheel_transverse_radius", "Wheel transverse radius", "mm", 1e3, 5.0, false,
                        "Tread radius across the wheel, convex positive; leave on conical for a straight tread.", speed)
                },
                Field {
                    visible: |s| matches!(s.contact.law, HertzLaw::Constant { .. }),
                    get: |s| match &s.contact.law {
                        HertzLaw::Constant { hertz_constant } => Some(*hertz_constant),
                        _ => None,
                    },
                    set: |s, v| {
                        if let HertzLaw::Constant { hertz_constant } = &mut s.contact.law {
                            *hertz_constant = v
                        }
                    },
                    ..num!("contact.law.hertz_constant", "Hertz constant C_H", "GN/m^1.5", 1e-9, 1.0, false,
                        "F = C_H δ^1.5.", speed)
                },
            ],
        },
        Group {
            id: "receiver",
            title: "Receiver and levels",
            open: false,
            fields: vec![
                num!("receiver.along_track", "Receiver position along the track", "m", 1.0, 0.5, false,
                    "Along-track position relative to the crossing's theoretical point.", receiver.along_track),
                Field {
                    get: |s| s.receiver.averaging_time,
                    set: |s, v| s.receiver.averaging_time = Some(v),
                    auto: Some(("passage time", |s| s.receiver.averaging_time = None, 5.0)),
                    ..num!("receiver.averaging_time", "Averaging time of levels", "s", 1.0, 0.1, false,
                        "Levels are energy averages over this time; auto uses (train length + 2 × distance) / speed.", speed)
                },
            ],
        },
        Group {
            id: "numerics",
            title: "Numerics",
            open: false,
            fields: vec![
                num!("numerics.geometry.x_start", "Contact search from x", "m", 1.0, 0.1, false, "First wheel-centre position.", numerics.geometry.x_start),
                num!("numerics.geometry.x_end", "Contact search to x", "m", 1.0, 0.1, false, "Last wheel-centre position.", numerics.geometry.x_end),
                num!("numerics.geometry.x_step", "Search step along x", "mm", 1e3, 0.1, false, "Step of the wheel centre along x.", numerics.geometry.x_step),
                num!("numerics.geometry.lateral_step", "Lateral resolution", "mm", 1e3, 0.05, false, "Lateral resolution of the contact search.", numerics.geometry.lateral_step),
                Field {
                    get: |s| s.numerics.dynamics.time_step,
                    set: |s, v| s.numerics.dynamics.time_step = Some(v),
                    auto: Some(("from the highest natural frequency", |s| s.numerics.dynamics.time_step = None, 1e-5)),
                    ..num!("numerics.dynamics.time_step", "Time step", "µs", 1e6, 0.1, false, "Time step of stage 1.", speed)
                },
                num!("numerics.dynamics.steps_per_period", "Steps per period", "", 1.0, 1.0, false,
                    "Time steps per period of the highest natural frequency when the time step is automatic.", numerics.dynamics.steps_per_period),
                num!("numerics.dynamics.lead_in", "Lead-in on plain rail", "s", 1.0, 0.01, false,
                    "Plain rail simulated before the crossing region, starting from static equilibrium.", numerics.dynamics.lead_in),
                num!("numerics.dynamics.lead_out", "Lead-out on plain rail", "s", 1.0, 0.05, false,
                    "Plain rail simulated after the crossing region, for the response to ring down.", numerics.dynamics.lead_out),
                num!("numerics.roughness.frequency_resolution", "Spectrum resolution", "Hz", 1.0, 0.01, false, "Frequency resolution of the force spectrum after zero padding.", numerics.roughness.frequency_resolution),
                num!("numerics.roughness.max_frequency", "Highest frequency (stage 2)", "Hz", 1.0, 5.0, false, "Highest frequency of receptances and equivalent roughness.", numerics.roughness.max_frequency),
                num!("numerics.roughness.min_frequency", "Lowest roughness frequency", "Hz", 1.0, 0.1, false,
                    "Lowest frequency of the equivalent-roughness wavelength bands.", numerics.roughness.min_frequency),
                num!("numerics.roughness.edge_time", "Detrend and taper length", "ms", 1e3, 1.0, false,
                    "Length of the detrending means and of the cosine taper at each end of the force record.", numerics.roughness.edge_time),
                num!("numerics.roughness.min_unit_force_ratio", "Flag bands below |F0,1| / peak", "", 1.0, 0.0001, false,
                    "A roughness band is flagged as unreliable where |F0,1| falls below this fraction of its peak.", numerics.roughness.min_unit_force_ratio),
                num!("numerics.roughness.max_processing_change_db", "Flag bands that move by more than", "dB", 1.0, 0.1, false,
                    "A band is also flagged if its level moves by more than this when the record's ends are processed over twice the taper length.", numerics.roughness.max_processing_change_db),
                num!("numerics.ground.min_band", "Lowest band", "Hz", 1.0, 0.5, false, "Lowest one-third-octave band centre of the ground levels.", numerics.ground.min_band),
                num!("numerics.ground.max_band", "Highest band", "Hz", 1.0, 5.0, false, "Highest one-third-octave band centre of the ground levels.", numerics.ground.max_band),
                Field {
                    integer: true,
                    get: |s| Some(f64::from(s.numerics.ground.frequencies_per_band)),
                    set: |s, v| s.numerics.ground.frequencies_per_band = to_u32(v),
                    ..num!("numerics.ground.frequencies_per_band", "Frequencies per band", "", 1.0, 1.0, false, "Frequencies computed per one-third-octave band.", speed)
                },
                Field {
                    integer: true,
                    get: |s| Some(f64::from(s.numerics.ground.receiver_frequencies_per_band)),
                    set: |s, v| s.numerics.ground.receiver_frequencies_per_band = to_u32(v),
                    ..num!("numerics.ground.receiver_frequencies_per_band", "Receiver frequencies per band", "", 1.0, 1.0, false,
                        "Frequencies per band of the rail-to-receiver transfer where the receiver is several surface wavelengths away (surface-wave modes beat there).", speed)
                },
                num!("numerics.ground.wavenumber_step", "Wavenumber step Δk/k (soil features)", "", 1.0, 0.0005, false,
                    "Relative wavenumber step where the soil has its wave features; the Rayleigh poles are about η k/2 wide.", numerics.ground.wavenumber_step),
                num!("numerics.ground.coarse_wavenumber_step", "Wavenumber step Δk/k (elsewhere)", "", 1.0, 0.005, false,
                    "Relative wavenumber step away from the soil's wave features.", numerics.ground.coarse_wavenumber_step),
                num!("numerics.ground.track_wavenumber_step", "Track wavenumber step Δβ/β", "", 1.0, 0.005, false,
                    "Relative step of the wavenumber along the track where the soil has its wave features.", numerics.ground.track_wavenumber_step),
                num!("numerics.ground.max_track_wavenumber", "Track integral truncation", "rad/m", 1.0, 5.0, false,
                    "Largest wavenumber along the track in the integrals over β.", numerics.ground.max_track_wavenumber),
                num!("numerics.ground.max_strip_wavenumber", "Strip integral truncation", "rad/m", 1.0, 10.0, false,
                    "Largest wavenumber across the track in the strip integrals; the 1/k tail beyond it is added in closed form.", numerics.ground.max_strip_wavenumber),
                num!("numerics.ground.quasi_static_resolution", "Quasi-static frequency step", "Hz", 1.0, 0.005, false,
                    "Frequency step of the quasi-static spectrum.", numerics.ground.quasi_static_resolution),
            ],
        },
        Group {
            id: "assessment",
            title: "Assessment (standards and passages)",
            open: false,
            fields: vec![
                num!("assessment.passages_day", "Passages in the day (16 h)", "", 1.0, 1.0, false,
                    "Train passages in the day period; the VDV and KB_FTr of the day add this many equal passages.", assessment.passages_day),
                num!("assessment.passages_night", "Passages in the night (8 h)", "", 1.0, 1.0, false,
                    "Train passages in the night period.", assessment.passages_night),
                num!("assessment.passages_day_rest", "… of the day passages in DIN rest periods", "", 1.0, 1.0, false,
                    "Day passages in DIN 4150-2's rest periods (06–07 h, 19–22 h); for railway traffic they count once, as the other day passages (§6.5.3.1: no rest-period weighting).", assessment.passages_day_rest),
                Field {
                    get: |s| s.assessment.level_criterion_db,
                    set: |s, v| s.assessment.level_criterion_db = Some(v),
                    auto: Some(("none", |s| s.assessment.level_criterion_db = None, 70.0)),
                    ..num!("assessment.level_criterion_db", "Criterion on the overall level", "dB", 1.0, 1.0, false,
                        "A level L_v in the receiver's reference; the map draws its contour and gives the distance from which it is met.", speed)
                },
            ],
        },
    ]
}

/// A display number to a count; non-finite or negative becomes 0 (which validation then names).
pub(super) fn to_u32(v: f64) -> u32 {
    if v.is_finite() && v >= 0.0 {
        v.round().min(f64::from(u32::MAX)) as u32
    } else {
        0
    }
}

/// A number for an input box: up to 6 significant digits, no trailing zeros.
pub fn format_number(v: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-4..1e9).contains(&a) {
        return format!("{v:e}");
    }
    let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Parses a number typed by a user (a comma as the decimal separator is accepted).
pub fn parse_number(text: &str) -> Option<f64> {
    let t = text.trim().replace(',', ".");
    if t.is_empty() {
        return None;
    }
    t.parse::<f64>().ok()
}

/// A validation message (SI units, from `Scenario::validate`) as the editor shows it: named by
/// the field's label, its limits and value in the unit shown. Only the plain range messages
/// ("must be between …", "must be in …", "must be positive …") are converted; others keep their
/// words and get the label.
pub fn field_message(label: &str, unit: &str, factor: f64, reason: &str) -> String {
    let convertible = ["must be between", "must be in ", "must be positive", "must not be negative"].iter().any(|p| reason.starts_with(p));
    if !convertible {
        return format!("{label}: {reason}");
    }
    let mut out = String::new();
    let chars: Vec<char> = reason.chars().collect();
    let mut i = 0;
    let mut after_number = false;
    while i < chars.len() {
        let c = chars[i];
        let starts_number = c.is_ascii_digit() || (c == '-' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()));
        if starts_number && (i == 0 || !chars[i - 1].is_alphanumeric()) {
            let mut j = i + 1;
            while j < chars.len() && (chars[j].is_ascii_digit() || chars[j] == '.' || ((chars[j] == 'e' || chars[j] == 'E') && chars.get(j + 1).is_some_and(|d| d.is_ascii_digit() || *d == '-'))) {
                j += if chars[j] == 'e' || chars[j] == 'E' { 2 } else { 1 };
            }
            let text: String = chars[i..j.min(chars.len())].iter().collect();
            match text.parse::<f64>() {
                Ok(v) => out.push_str(&format_number(v * factor).replacen('-', "−", 1)),
                Err(_) => out.push_str(&text),
            }
            i = j.min(chars.len());
            after_number = true;
            continue;
        }
        if after_number && c == ']' {
            out.push(c);
            i += 1;
            continue;
        }
        if after_number {
            after_number = false;
            if c == ' ' {
                // The SI unit after a number becomes the display unit.
                let mut j = i + 1;
                while j < chars.len() && !matches!(chars[j], ' ' | ')' | ',' | ']') {
                    j += 1;
                }
                let word: String = chars[i + 1..j].iter().collect();
                let is_unit = !word.is_empty() && !["and", "or", "to", "for"].contains(&word.as_str()) && !word.starts_with('(');
                if is_unit {
                    if !unit.is_empty() {
                        out.push(' ');
                        out.push_str(unit);
                    }
                    i = j;
                    continue;
                }
            } else if c == ')' && !unit.is_empty() {
                out.push(' ');
                out.push_str(unit);
            }
        }
        out.push(c);
        i += 1;
    }
    format!("{label}: {out}")
}

/// The message for text that is not a number, named by the field's label.
pub fn not_a_number(label: &str, text: &str) -> String {
    let shown: String = text.trim().chars().take(24).collect();
    format!("{label}: \"{shown}\" is not a number; the previous value is kept")
}

/// Whether a validation message with `error_path` belongs to the field at `field_path`.
pub fn path_matches(field_path: &str, error_path: &str) -> bool {
    error_path == field_path
        || error_path.strip_prefix(field_path).is_some_and(|rest| rest.starts_with('.') || rest.starts_with('['))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::CrossingDesign;

    fn variants() -> Vec<Scenario> {
        let mut worn = Scenario::default();
        worn.wheel.profile = WheelProfile::HollowWorn { depth: 0.002, width: 0.06, centre: 0.005 };
        let mut constant = Scenario::default();
        constant.contact.law = HertzLaw::Constant { hertz_constant: 8.7e10 };
        vec![Scenario::default(), worn, constant]
    }

    #[test]
    fn every_field_path_is_the_one_validate_reports() {
        let all: Vec<Field> = main_fields().into_iter().chain(groups().into_iter().flat_map(|g| g.fields)).collect();
        for f in &all {
            let mut checked = false;
            for base in variants() {
                if !(f.visible)(&base) {
                    continue;
                }
                let mut s = base.clone();
                (f.set)(&mut s, f64::NAN);
                let errors = s.validate();
                // Integers cannot hold NaN; they become 0, which validation rejects too. Fields that
                // validation does not restrict (none expected) would fail here.
                assert!(
                    errors.iter().any(|e| path_matches(f.path, &e.path)),
                    "{}: no error at this path, got {:?}",
                    f.path,
                    errors
                );
                checked = true;
            }
            assert!(checked, "{} is visible in no variant", f.path);
        }
    }

    /// Every field's range is validation's bound converted to the field's unit, and validation
    /// agrees at its ends: a value just inside either end of the range (as the app writes it, the
    /// display value / factor) raises no range error at the field's path, one just outside does.
    #[test]
    fn every_field_range_is_the_validation_bound_converted() {
        let all: Vec<Field> = main_fields().into_iter().chain(groups().into_iter().flat_map(|g| g.fields)).collect();
        let range_error = |s: &Scenario, path: &str| s.validate().into_iter().any(|e| path_matches(path, &e.path) && (e.reason.contains("must be between") || e.reason.contains("must be in (")));
        for f in &all {
            let b = crate::scenario::bounds::bound(f.path).unwrap_or_else(|| panic!("{}: no row in scenario::bounds", f.path));
            let open = if b.open_min { f.step } else { 0.0 };
            let near = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
            assert!(near(f.min, b.min * f.factor + open) && near(f.max, b.max * f.factor), "{}: [{}, {}] {} vs bound [{}, {}] {}", f.path, f.min, f.max, f.unit, b.min, b.max, b.unit);
            let base = variants().into_iter().find(|s| (f.visible)(s)).unwrap();
            let span = f.max - f.min;
            let probes = if f.integer {
                [(f.min, false), (f.max, false), (f.min - 1.0, true), (f.max + 1.0, true)]
            } else {
                [(f.min + 1e-9 * span, false), (f.max - 1e-9 * span, false), (f.min - open - 1e-6 * span, true), (f.max + 1e-6 * span, true)]
            };
            for (display, refused) in probes {
                let mut s = base.clone();
                (f.set)(&mut s, display / f.factor);
                assert_eq!(range_error(&s, f.path), refused, "{} at {display} {}: {:?}", f.path, f.unit, s.validate());
            }
        }
    }

    #[test]
    fn getters_read_what_setters_write_and_defaults_are_in_range() {
        let all: Vec<Field> = main_fields().into_iter().chain(groups().into_iter().flat_map(|g| g.fields)).collect();
        for f in &all {
            for base in variants() {
                if !(f.visible)(&base) {
                    continue;
                }
                let mut s = base.clone();
                (f.set)(&mut s, 3.0);
                assert_eq!((f.get)(&s), Some(3.0), "{}", f.path);
                if let Some(v) = (f.get)(&base) {
                    let d = v * f.factor;
                    assert!(d >= f.min - 1e-9 && d <= f.max + 1e-9, "{} default {d} outside [{}, {}]", f.path, f.min, f.max);
                }
            }
        }
    }

    #[test]
    fn auto_fields_start_from_a_valid_value() {
        let all: Vec<Field> = groups().into_iter().flat_map(|g| g.fields).collect();
        for f in all.iter().filter(|f| f.auto.is_some()) {
            let (_, to_auto, start) = f.auto.unwrap();
            let mut s = Scenario::default();
            to_auto(&mut s);
            assert_eq!((f.get)(&s), None, "{}", f.path);
            (f.set)(&mut s, start);
            assert!(s.validate().is_empty(), "{}: {:?}", f.path, s.validate());
        }
    }

    /// Every number of the scenario (or `null` for an automatic one) has an editor, in some variant.
    /// Not here: the soil table and the uploads (their own editors) and the choices (strings).
    #[test]
    fn every_number_of_the_scenario_has_a_field() {
        fn leaves(v: &serde_json::Value, path: String, out: &mut Vec<String>) {
            match v {
                serde_json::Value::Object(m) => m.iter().for_each(|(k, v)| leaves(v, if path.is_empty() { k.clone() } else { format!("{path}.{k}") }, out)),
                serde_json::Value::Number(_) | serde_json::Value::Null => out.push(path),
                _ => {}
            }
        }
        let all: Vec<Field> = main_fields().into_iter().chain(groups().into_iter().flat_map(|g| g.fields)).collect();
        let mut missing = Vec::new();
        for s in variants() {
            let mut paths = Vec::new();
            leaves(&serde_json::to_value(&s).unwrap(), String::new(), &mut paths);
            for p in paths.iter().filter(|p| !p.starts_with("soil") && !p.starts_with("imported_force")) {
                if !all.iter().any(|f| f.path == p.as_str() && (f.visible)(&s)) {
                    missing.push(p.clone());
                }
            }
        }
        missing.sort();
        missing.dedup();
        assert!(missing.is_empty(), "no editor for {missing:?}");
    }

    #[test]
    fn design_fields_are_hidden_for_slices() {
        let mut s = Scenario::default();
        s.crossing.geometry = CrossingGeometry::Slices(Default::default());
        let g = groups();
        let crossing = g.iter().find(|g| g.id == "crossing").unwrap();
        assert!(crossing.fields.iter().all(|f| !(f.visible)(&s)));
        s.crossing.geometry = CrossingGeometry::Design(CrossingDesign::default());
        assert!(crossing.fields.iter().all(|f| (f.visible)(&s)));
    }

    #[test]
    fn messages_name_the_label_and_use_the_unit_shown() {
        assert_eq!(
            field_message("Train speed", "km/h", 3.6, "must be in (0, 120] m/s (got 150)"),
            "Train speed: must be in (0, 432] km/h (got 540 km/h)"
        );
        assert_eq!(
            field_message("Wear depth", "mm", 1e3, "must be between 0 and 0.01 m (got 0.02 m)"),
            "Wear depth: must be between 0 and 10 mm (got 20 mm)"
        );
        assert_eq!(field_message("Cs", "m/s", 1.0, "must be positive (got -5)"), "Cs: must be positive (got −5 m/s)");
        assert_eq!(field_message("Loss", "", 1.0, "must be between 0.001 and 1 (got 2)"), "Loss: must be between 0.001 and 1 (got 2)");
        assert_eq!(field_message("Speed", "km/h", 3.6, "at 22 m/s the record lasts 400 s"), "Speed: at 22 m/s the record lasts 400 s");
        assert!(not_a_number("Train speed", " abc ").starts_with("Train speed: \"abc\" is not a number"));
    }

    #[test]
    fn numbers_format_and_parse() {
        assert_eq!(format_number(80.0), "80");
        assert_eq!(format_number(22.2222222222), "22.2222");
        assert_eq!(format_number(0.0034 * 1e3), "3.4");
        assert_eq!(format_number(390.0), "390");
        assert_eq!(parse_number(" 3,5 "), Some(3.5));
        assert_eq!(parse_number("abc"), None);
        assert!(path_matches("soil[1]", "soil[1].shear_wave_speed"));
        assert!(!path_matches("soil[1]", "soil[10].density"));
        assert!(path_matches("imported_force", "imported_force.time[3]"));
    }
}
