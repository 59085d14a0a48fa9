//! The source choice's numbers (`excitation`, issue 25 item 3): a wheel flat's length and a rounded
//! flat's depth, a rail joint's dip, step, gap and position — the same [`Field`] records as the
//! other editors (paths as `validate()` names them, ranges from `scenario::bounds`), each visible
//! only for its source.

use super::fields::{part_field, Field};
use crate::scenario::{DiscreteSource, Excitation, FlatShape, LongWavelength, Roughness, Scenario};

fn flat(s: &Scenario) -> bool {
    s.excitation.discrete == DiscreteSource::WheelFlat
}

fn rounded(s: &Scenario) -> bool {
    flat(s) && s.excitation.wheel_flat.shape == FlatShape::Rounded
}

fn joint(s: &Scenario) -> bool {
    s.excitation.discrete == DiscreteSource::RailJoint
}

fn excitation(s: &Scenario) -> Option<&Excitation> {
    Some(&s.excitation)
}

fn excitation_mut(s: &mut Scenario) -> Option<&mut Excitation> {
    Some(&mut s.excitation)
}

/// A number at `s.excitation.<path>` shown × `factor` in `unit`.
macro_rules! snum {
    ($path:literal, $label:literal, $unit:literal, $factor:expr, $step:expr, $visible:expr, $help:literal, $($f:ident).+) => {
        part_field!("excitation.", $path, $label, $unit, $factor, $step, false, $visible, $help, excitation, excitation_mut, $($f).+)
    };
}

/// The source's numbers, in panel order.
pub fn source_fields() -> Vec<Field> {
    vec![
        snum!("wheel_flat.length_m", "Flat length l", "mm", 1e3, 1.0, flat,
            "Length of the flat along the tread; a new flat is a chord R − √(R² − l²/4) deep.", wheel_flat.length_m),
        Field {
            get: |s| s.excitation.wheel_flat.depth_m,
            set: |s, v| s.excitation.wheel_flat.depth_m = Some(v),
            auto: Some(("l²/16R", |s| s.excitation.wheel_flat.depth_m = None, 3e-4)),
            ..snum!("wheel_flat.depth_m", "Rounded flat depth d", "mm", 1e3, 0.01, rounded,
                "Depth of the rounded flat's cosine; auto: l²/(16 R) from the wheel radius.", wheel_flat.length_m)
        },
        snum!("rail_joint.dip_angle_mrad", "Total dip angle", "mrad", 1.0, 0.5, joint,
            "Sum of the two slopes meeting at the joint (the dipped rail ends).", rail_joint.dip_angle_mrad),
        snum!("rail_joint.dip_length_m", "Dip length", "m", 1.0, 0.05, joint,
            "Length of the dip, both slopes together, centred on the joint.", rail_joint.dip_length_m),
        snum!("rail_joint.step_mm", "Step", "mm", 1.0, 0.1, joint,
            "Height of the rail end after the joint over the one before it (positive: a step up).", rail_joint.step_mm),
        snum!("rail_joint.gap_mm", "Gap", "mm", 1.0, 0.5, joint,
            "Gap between the rail ends; the wheel bridges it on an arc.", rail_joint.gap_mm),
        snum!("rail_joint.position_m", "Joint position", "m", 1.0, 0.5, joint,
            "Along-track position of the joint (the crossing's theoretical point is at 0).", rail_joint.position_m),
    ]
}

/// The spectrum `excitation.roughness` holds (its `spectrum` tag), `None` without plain line.
pub fn spectrum(s: &Scenario) -> Option<&'static str> {
    s.excitation.roughness.as_ref().map(|r| match r {
        Roughness::Iso3095Limit { .. } => "iso3095_limit",
        Roughness::Measured { .. } => "measured",
        Roughness::Tone { .. } => "tone",
    })
}

/// The plain line switched on (the ISO 3095 limit, as the `plain-line-iso3095` preset) or off.
pub fn set_plain_line(s: &mut Scenario, on: bool) {
    s.excitation.roughness = on.then(|| default_spectrum("iso3095_limit"));
}

/// Another spectrum, from its defaults; a measured one starts empty (its upload fills it).
pub fn set_spectrum(s: &mut Scenario, id: &str) {
    if spectrum(s) != Some(id) {
        s.excitation.roughness = Some(default_spectrum(id));
    }
}

fn default_spectrum(id: &str) -> Roughness {
    match id {
        "measured" => Roughness::Measured { wavelengths_m: vec![], levels_db: vec![], long_wavelength: LongWavelength::default() },
        "tone" => Roughness::Tone { wavelength_m: 1.0, level_db: 20.0 },
        _ => Roughness::Iso3095Limit { level_offset_db: 0.0, wheel_offset_db: None, long_wavelength: LongWavelength::default() },
    }
}

fn iso(s: &Scenario) -> bool {
    spectrum(s) == Some("iso3095_limit")
}

fn tone(s: &Scenario) -> bool {
    spectrum(s) == Some("tone")
}

fn long_part(s: &Scenario) -> bool {
    matches!(spectrum(s), Some("iso3095_limit" | "measured"))
}

/// `$get` / `$get_mut`: the number `$f` of spectrum `$variant` (`None` for another spectrum).
macro_rules! spectrum_value {
    ($get:ident, $get_mut:ident, $variant:ident, $f:ident) => {
        fn $get(s: &Scenario) -> Option<&f64> {
            match &s.excitation.roughness {
                Some(Roughness::$variant { $f, .. }) => Some($f),
                _ => None,
            }
        }

        fn $get_mut(s: &mut Scenario) -> Option<&mut f64> {
            match &mut s.excitation.roughness {
                Some(Roughness::$variant { $f, .. }) => Some($f),
                _ => None,
            }
        }
    };
}

spectrum_value!(level_offset, level_offset_mut, Iso3095Limit, level_offset_db);
spectrum_value!(tone_wavelength, tone_wavelength_mut, Tone, wavelength_m);
spectrum_value!(tone_level, tone_level_mut, Tone, level_db);

fn wheel_offset_mut(s: &mut Scenario) -> Option<&mut Option<f64>> {
    match &mut s.excitation.roughness {
        Some(Roughness::Iso3095Limit { wheel_offset_db, .. }) => Some(wheel_offset_db),
        _ => None,
    }
}

fn long_wavelength(s: &Scenario) -> Option<&LongWavelength> {
    match &s.excitation.roughness {
        Some(Roughness::Iso3095Limit { long_wavelength, .. } | Roughness::Measured { long_wavelength, .. }) => Some(long_wavelength),
        _ => None,
    }
}

fn long_wavelength_mut(s: &mut Scenario) -> Option<&mut LongWavelength> {
    match &mut s.excitation.roughness {
        Some(Roughness::Iso3095Limit { long_wavelength, .. } | Roughness::Measured { long_wavelength, .. }) => Some(long_wavelength),
        _ => None,
    }
}

/// The plain-line roughness's numbers (`excitation.roughness`, docs/model.md "Plain-line
/// roughness"), each shown for the spectra that have it.
pub fn roughness_fields() -> Vec<Field> {
    vec![
        part_field!("excitation.roughness.", "level_offset_db", "Rail roughness offset", "dB", 1.0, 0.5, false, iso,
            "Added to the ISO 3095:2013 limit (and to the long-wavelength part): 0 is the limit itself, −10 a ground rail.",
            level_offset, level_offset_mut, @value),
        Field {
            get: |s| match &s.excitation.roughness {
                Some(Roughness::Iso3095Limit { wheel_offset_db, .. }) => *wheel_offset_db,
                _ => None,
            },
            set: |s, v| {
                if let Some(w) = wheel_offset_mut(s) {
                    *w = Some(v)
                }
            },
            auto: Some(("smooth wheels", |s| {
                if let Some(w) = wheel_offset_mut(s) {
                    *w = None
                }
            }, 0.0)),
            ..part_field!("excitation.roughness.", "wheel_offset_db", "Wheel roughness offset", "dB", 1.0, 0.5, false, iso,
                "Wheel roughness as the same short-wavelength spectrum offset by this, added in energy to the rail's; auto: smooth wheels.",
                level_offset, level_offset_mut, @value)
        },
        part_field!("excitation.roughness.", "long_wavelength.a_v", "Track irregularity A_v", "m·rad", 1.0, 1e-8, false, long_part,
            "A_v of the long-wavelength PSD S(Ω) = A_v Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²)); 4.032e-7 is the German low-disturbance track, 0 switches it off.",
            long_wavelength, long_wavelength_mut, a_v),
        part_field!("excitation.roughness.", "long_wavelength.omega_c", "Track irregularity Ω_c", "rad/m", 1.0, 0.01, false, long_part,
            "Ω_c of the long-wavelength PSD (0.8246 rad/m for the German spectra).",
            long_wavelength, long_wavelength_mut, omega_c),
        part_field!("excitation.roughness.", "long_wavelength.omega_r", "Track irregularity Ω_r", "rad/m", 1.0, 0.001, false, long_part,
            "Ω_r of the long-wavelength PSD (0.0206 rad/m for the German spectra).",
            long_wavelength, long_wavelength_mut, omega_r),
        part_field!("excitation.roughness.", "wavelength_m", "Tone wavelength λ", "m", 1.0, 0.01, false, tone,
            "Wavelength of the single sinusoidal roughness; it excites f = v/λ.",
            tone_wavelength, tone_wavelength_mut, @value),
        part_field!("excitation.roughness.", "level_db", "Tone level", "dB re 1 µm", 1.0, 0.5, false, tone,
            "RMS amplitude of the sinusoid as a level re 1 µm (20 dB = 10 µm rms).",
            tone_level, tone_level_mut, @value),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every field has its bound, shows for its source only, and writes what it reads.
    #[test]
    fn fields_are_bounded_visible_for_their_source_and_round_trip() {
        let mut s = Scenario::default();
        for f in source_fields() {
            assert!(f.min.is_finite() && f.max > f.min, "{}", f.path);
            assert!(!(f.visible)(&s), "{} shows on the crossing", f.path);
        }
        s.excitation.discrete = DiscreteSource::WheelFlat;
        s.excitation.wheel_flat.shape = FlatShape::Rounded;
        let shown: Vec<Field> = source_fields().into_iter().filter(|f| (f.visible)(&s)).collect();
        for f in &shown {
            (f.set)(&mut s, 0.0012);
            assert_eq!((f.get)(&s), Some(0.0012), "{}", f.path);
        }
        assert_eq!(source_fields().iter().filter(|f| (f.visible)(&s)).count(), 2);
        s.excitation.discrete = DiscreteSource::RailJoint;
        assert_eq!(source_fields().iter().filter(|f| (f.visible)(&s)).count(), 5);
    }

    /// Each roughness field has its bound, shows for its spectra only, and writes what it reads;
    /// the wheel's "auto" is smooth wheels (the key left out).
    #[test]
    fn roughness_fields_are_bounded_visible_for_their_spectrum_and_round_trip() {
        let mut s = Scenario::default();
        for f in roughness_fields() {
            assert!(f.min.is_finite() && f.max > f.min, "{}", f.path);
            assert!(!(f.visible)(&s), "{} shows without plain line", f.path);
        }
        let shown = |s: &Scenario| roughness_fields().into_iter().filter(|f| (f.visible)(s)).map(|f| f.path).collect::<Vec<_>>();
        set_plain_line(&mut s, true);
        assert_eq!(s, crate::scenario::presets::find("plain-line-iso3095").unwrap().scenario(), "on = the preset");
        assert_eq!(shown(&s).len(), 5);
        let visible: Vec<Field> = roughness_fields().into_iter().filter(|f| (f.visible)(&s)).collect();
        for f in visible {
            (f.set)(&mut s, 0.125);
            assert_eq!((f.get)(&s), Some(0.125), "{}", f.path);
        }
        let wheel = roughness_fields().into_iter().find(|f| f.path.ends_with("wheel_offset_db")).unwrap();
        (wheel.auto.unwrap().1)(&mut s);
        assert_eq!((wheel.get)(&s), None);
        assert!(!s.to_json_pretty().contains("wheel_offset_db"));
        set_spectrum(&mut s, "tone");
        assert_eq!(shown(&s), ["excitation.roughness.wavelength_m", "excitation.roughness.level_db"]);
        assert!(s.validate().is_empty(), "the tone's defaults are valid");
        set_spectrum(&mut s, "measured");
        assert_eq!(shown(&s).len(), 3);
        assert!(s.validate().iter().any(|e| e.path == "excitation.roughness.wavelengths_m"), "empty until uploaded");
        set_plain_line(&mut s, false);
        assert_eq!(s, Scenario::default());
    }
}
