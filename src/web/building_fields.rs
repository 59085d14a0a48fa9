//! The Building card's editable numbers (`receiver.building`): the same [`Field`] records as the
//! other editors (paths as `validate()` names them, ranges from `scenario::bounds`), visible only
//! when a building is set, and each only for the methods that read it.

use super::fields::{display_range, Field};
use crate::scenario::{Building, BuildingMethod, Scenario};

fn building(s: &Scenario) -> Option<&Building> {
    s.receiver.building.as_ref()
}

fn has_building(s: &Scenario) -> bool {
    building(s).is_some()
}

fn physical(s: &Scenario) -> bool {
    building(s).is_some_and(|b| b.method == BuildingMethod::Physical)
}

/// A number at `s.receiver.building.<path>` (SI, display factor 1).
macro_rules! bnum {
    ($path:literal, $label:literal, $unit:literal, $step:expr, $visible:expr, $help:literal, $($f:ident).+) => {
        Field {
            path: concat!("receiver.building.", $path),
            label: $label,
            unit: $unit,
            factor: 1.0,
            min: display_range(concat!("receiver.building.", $path), 1.0, $step).0,
            max: display_range(concat!("receiver.building.", $path), 1.0, $step).1,
            step: $step,
            slider: false,
            help: $help,
            visible: $visible,
            get: |s: &Scenario| building(s).map(|b| b.$($f).+),
            set: |s: &mut Scenario, v: f64| {
                if let Some(b) = s.receiver.building.as_mut() {
                    b.$($f).+ = v
                }
            },
            auto: None,
            integer: false,
        }
    };
}

/// The building's numbers, in card order.
pub fn building_fields() -> Vec<Field> {
    vec![
        bnum!("floor_natural_frequency_hz", "Floor natural frequency f_e", "Hz", 0.5, has_building,
            "The floor's fundamental natural frequency; the tables and the oscillator amplify the bands around it.", floor_natural_frequency_hz),
        bnum!("floor_damping_ratio", "Floor damping ratio ζ", "", 0.005, physical,
            "The floor oscillator's damping (physical method): its peak transmissibility is about 1/(2ζ).", floor_damping_ratio),
        Field {
            integer: true,
            get: |s| building(s).map(|b| f64::from(b.storey)),
            set: |s, v| {
                if let Some(b) = s.receiver.building.as_mut() {
                    b.storey = super::fields::to_u32(v)
                }
            },
            ..bnum!("storey", "Storey above grade", "", 1.0, has_building,
                "0 = ground floor; FTA takes 2 dB off per floor for the first five floors.", floor_damping_ratio)
        },
        bnum!("room.volume_m3", "Room volume V", "m³", 1.0, has_building, "The room above the floor, for ground-borne noise.", room.volume_m3),
        bnum!("room.reverberation_time_s", "Reverberation time T60", "s", 0.05, has_building,
            "Sets the room's absorption by Sabine, A = 0.161 V / T60, unless an absorption area is given.", room.reverberation_time_s),
        Field {
            get: |s| building(s).and_then(|b| b.room.absorption_m2),
            set: |s, v| {
                if let Some(b) = s.receiver.building.as_mut() {
                    b.room.absorption_m2 = Some(v)
                }
            },
            auto: Some((
                "from the reverberation time",
                |s| {
                    if let Some(b) = s.receiver.building.as_mut() {
                        b.room.absorption_m2 = None
                    }
                },
                10.0,
            )),
            ..bnum!("room.absorption_m2", "Absorption area A", "m²", 0.5, has_building,
                "The room's equivalent absorption area; auto uses Sabine's relation with T60.", room.volume_m3)
        },
        bnum!("room.floor_area_m2", "Radiating floor area S", "m²", 1.0, has_building, "The floor area that radiates sound into the room.", room.floor_area_m2),
        bnum!("room.radiation_efficiency", "Radiation efficiency σ", "", 0.05, has_building,
            "Sound power radiated per unit of ρc S ⟨v²⟩; 1 is the usual assumption for floors.", room.radiation_efficiency),
        bnum!("footprint.length_m", "Footprint along the track", "m", 0.5, physical, "The foundation's length along the track (physical method).", footprint.length_m),
        bnum!("footprint.width_m", "Footprint across the track", "m", 0.5, physical,
            "The foundation's width across the track: the waves are averaged over it (kinematic interaction).", footprint.width_m),
        bnum!("footprint.mass_per_area_kg_m2", "Building mass per footprint area", "kg/m²", 100.0, physical,
            "The building's mass over its footprint (about 1000 kg/m² per concrete storey): it rests on the soil's dynamic stiffness (inertial interaction); 0 leaves the foundation massless.", footprint.mass_per_area_kg_m2),
    ]
}

/// The further floor natural frequencies [Hz] from the card's list ("12.5, 20" or "12.5 20"): a word
/// that is no number becomes NaN, so that validation names its index; at most one more than
/// validation accepts is kept (it then refuses the count), so a long paste allocates nothing more.
pub fn parse_frequency_list(text: &str) -> Vec<f64> {
    text.split(|c: char| c == ',' || c == ';' || c.is_whitespace())
        .filter(|w| !w.is_empty())
        .take(crate::scenario::building::MAX_FLOOR_FREQUENCIES + 1)
        .map(|w| w.parse::<f64>().ok().filter(|f| f.is_finite()).unwrap_or(f64::NAN))
        .collect()
}

/// The list as the card shows it.
pub fn frequency_list_text(fs: &[f64]) -> String {
    fs.iter().map(|f| crate::format::sig(*f, 4)).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::building::presets::BUILDING_PRESETS;
    use crate::scenario::bounds::bound;
    use crate::web::fields::path_matches;

    /// A scenario per preset and one per method, so that every field is visible in one of them.
    fn variants() -> Vec<Scenario> {
        let mut out: Vec<Scenario> = BUILDING_PRESETS
            .iter()
            .map(|p| {
                let mut s = Scenario::default();
                s.receiver.building = Some((p.building)());
                s
            })
            .collect();
        for method in [BuildingMethod::Din45672_3, BuildingMethod::Fta, BuildingMethod::Physical] {
            let mut s = Scenario::default();
            s.receiver.building = Some(Building { method, ..Default::default() });
            out.push(s);
        }
        out
    }

    #[test]
    fn hidden_without_a_building() {
        let s = Scenario::default();
        for f in building_fields() {
            assert!(!(f.visible)(&s), "{}", f.path);
            assert_eq!((f.get)(&s), None, "{}", f.path);
        }
    }

    /// A NaN (or, for the integer, a value past its bound) lands at the field's own path.
    #[test]
    fn every_field_path_is_the_one_validate_reports() {
        for f in building_fields() {
            let mut checked = false;
            for base in variants().into_iter().filter(|s| (f.visible)(s)) {
                let mut s = base.clone();
                (f.set)(&mut s, if f.integer { 1e9 } else { f64::NAN });
                assert!(s.validate().iter().any(|e| path_matches(f.path, &e.path)), "{}: {:?}", f.path, s.validate());
                checked = true;
            }
            assert!(checked, "{} visible in no variant", f.path);
        }
    }

    /// The range is the bound; validation accepts its ends and refuses just beyond them.
    #[test]
    fn every_field_range_is_the_validation_bound() {
        for f in building_fields() {
            let b = bound(f.path).unwrap_or_else(|| panic!("{}: no bound", f.path));
            assert_eq!((f.min, f.max), (b.min, b.max), "{}", f.path);
            let base = variants().into_iter().find(|s| (f.visible)(s)).unwrap();
            let outside = if f.integer { 1.0 } else { 1e-6 * (f.max - f.min) };
            for (v, refused) in [(f.min, false), (f.max, false), (f.min - outside, true), (f.max + outside, true)] {
                if f.integer && v < 0.0 {
                    continue; // a count below 0 cannot be written
                }
                let mut s = base.clone();
                (f.set)(&mut s, v);
                let errs = s.validate();
                assert_eq!(errs.iter().any(|e| path_matches(f.path, &e.path)), refused, "{} = {v}: {errs:?}", f.path);
            }
        }
    }

    #[test]
    fn getters_read_what_setters_write_and_presets_are_in_range() {
        for f in building_fields() {
            for base in variants().into_iter().filter(|s| (f.visible)(s)) {
                if let Some(v) = (f.get)(&base) {
                    assert!(v >= f.min && v <= f.max, "{} = {v} outside [{}, {}]", f.path, f.min, f.max);
                }
                let mut s = base.clone();
                (f.set)(&mut s, 3.0);
                assert_eq!((f.get)(&s), Some(3.0), "{}", f.path);
            }
        }
    }

    #[test]
    fn absorption_auto_switches_to_sabine_and_back() {
        let f = building_fields().into_iter().find(|f| f.path == "receiver.building.room.absorption_m2").unwrap();
        let (_, to_auto, start) = f.auto.unwrap();
        let mut s = variants().remove(0);
        (f.set)(&mut s, start);
        assert_eq!(s.receiver.building.as_ref().unwrap().room.absorption_m2, Some(start));
        assert!(s.validate().is_empty(), "{:?}", s.validate());
        to_auto(&mut s);
        assert_eq!((f.get)(&s), None);
    }

    #[test]
    fn the_frequency_list_parses_and_names_bad_words() {
        assert_eq!(parse_frequency_list(" 12.5, 20 ;31.5  40"), vec![12.5, 20.0, 31.5, 40.0]);
        assert!(parse_frequency_list("").is_empty() && parse_frequency_list(" , ").is_empty());
        let mut s = Scenario::default();
        s.receiver.building = Some(Building { floor_natural_frequencies_hz: parse_frequency_list("20, x, 1e400, 500"), ..Default::default() });
        let e = s.validate();
        for i in 1..=3 {
            assert!(e.iter().any(|e| e.path == format!("receiver.building.floor_natural_frequencies_hz[{i}]")), "{i}: {e:?}");
        }
        assert!(!e.iter().any(|e| e.path.ends_with("[0]")));
        let long = vec!["20"; 10_000].join(",");
        assert_eq!(parse_frequency_list(&long).len(), crate::scenario::building::MAX_FLOOR_FREQUENCIES + 1);
        s.receiver.building.as_mut().unwrap().floor_natural_frequencies_hz = parse_frequency_list(&long);
        assert!(s.validate().iter().any(|e| e.path == "receiver.building.floor_natural_frequencies_hz" && e.reason.contains("at most")));
        assert_eq!(frequency_list_text(&[12.5, 20.0]), "12.5, 20");
    }
}
