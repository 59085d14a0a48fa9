//! What a map with the plain line draws (issue 25 item 4): the crossing and the plain line together,
//! each alone, or the crossing's excess over plain line (`VibrationMap.plain_line`), titled with the
//! source in words; the CSV export carries the other parts as columns.

use super::map::{heat_map, HeatMap};
use crate::ground::map::VibrationMap;
use crate::scenario::Scenario;

/// A part of a map with the plain line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MapPart {
    /// The discrete source and the plain line together (the map's own levels).
    #[default]
    Both,
    CrossingOnly,
    PlainLine,
    /// Both − plain line [dB].
    Excess,
}

impl MapPart {
    pub const ALL: [MapPart; 4] = [MapPart::Both, MapPart::CrossingOnly, MapPart::PlainLine, MapPart::Excess];

    /// Its key (a `<select>`'s value).
    pub fn key(self) -> &'static str {
        match self {
            Self::Both => "both",
            Self::CrossingOnly => "crossing_only",
            Self::PlainLine => "plain_line",
            Self::Excess => "excess",
        }
    }

    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.key() == key)
    }

    /// Its words ("crossing only" names the scenario's discrete source).
    pub fn label(self, s: &Scenario) -> String {
        let discrete = discrete_words(s);
        match self {
            Self::Both => format!("both ({discrete} + plain line)"),
            Self::CrossingOnly => format!("{discrete} only"),
            Self::PlainLine => "plain line only".into(),
            Self::Excess => format!("{discrete}'s excess over plain line [dB]"),
        }
    }
}

/// The discrete source in a word or two.
fn discrete_words(s: &Scenario) -> &'static str {
    match s.excitation.discrete {
        crate::scenario::DiscreteSource::Crossing => "crossing",
        crate::scenario::DiscreteSource::WheelFlat => "wheel flat",
        crate::scenario::DiscreteSource::RailJoint => "rail joint",
    }
}

/// The heat map of `part` of `map` (overall, or `band`'s grid) for the scenario `s`: [`heat_map`]
/// of the levels without a plain line; the excess in dB without the level criterion; the title
/// names the part and the source ([`super::source_words`]); the CSV has every part's column.
pub fn part_heat_map(map: &VibrationMap, part: MapPart, band: Option<usize>, unit: &str, criterion_db: Option<f64>, s: &Scenario) -> HeatMap {
    let Some(pl) = map.plain_line.as_ref() else { return heat_map(map, band, unit, criterion_db) };
    let band = band.filter(|&b| b < map.band_hz.len());
    let of_band = |g: &Vec<Vec<Vec<f64>>>, b: usize| -> Vec<Vec<f64>> { g.iter().map(|r| r.iter().map(|p| p.get(b).copied().unwrap_or(f64::NAN)).collect()).collect() };
    let grid = |part: MapPart| -> Vec<Vec<f64>> {
        match (part, band) {
            (MapPart::Both, None) => map.levels_db.clone(),
            (MapPart::Both, Some(b)) => of_band(&map.band_levels_db, b),
            (MapPart::CrossingOnly, None) => pl.crossing_only_levels_db.clone(),
            (MapPart::CrossingOnly, Some(b)) => of_band(&pl.crossing_only_band_levels_db, b),
            (MapPart::PlainLine, None) => pl.plain_line_levels_db.clone(),
            (MapPart::PlainLine, Some(b)) => of_band(&pl.plain_line_band_levels_db, b),
            (MapPart::Excess, None) => pl.crossing_excess_db.clone(),
            (MapPart::Excess, Some(b)) => of_band(&pl.crossing_excess_band_db, b),
        }
    };
    let excess = part == MapPart::Excess;
    let mut hm = heat_map(map, band, if excess { "dB" } else { unit }, if excess { None } else { criterion_db });
    let values = grid(part);
    hm.quantity = format!("{}, {}", hm.quantity, part.label(s).trim_end_matches(" [dB]"));
    hm.title = format!("Vibration map: {} — {} ({} × {} receivers)", hm.quantity, super::source_words(s), map.x_m.len(), map.y_m.len());
    if excess {
        hm.symbol = "ΔL_v".into();
    }
    hm.levels_db = values.clone();
    hm.values = values;
    let unit_of = |p: MapPart| if p == MapPart::Excess { "dB".to_string() } else { unit.to_string() };
    hm.columns = MapPart::ALL.into_iter().filter(|&p| p != part).map(|p| (format!("{} [{}]", p.label(s).trim_end_matches(" [dB]"), unit_of(p)), grid(p))).collect();
    hm.columns.push(("FTA special-trackwork adjustment [dB]".into(), pl.fta_special_trackwork_db.clone()));
    hm
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::map_plain_line::PlainLineMap;

    fn synthetic() -> (VibrationMap, Scenario) {
        let g = |v: f64| vec![vec![v, v + 1.0]];
        let b = |v: f64| vec![vec![vec![v, v - 3.0], vec![v + 1.0, v - 2.0]]];
        let map = VibrationMap {
            x_m: vec![0.0, 10.0],
            y_m: vec![16.0],
            levels_db: g(80.0),
            band_hz: vec![31.6, 63.1],
            band_levels_db: b(79.0),
            noise_limited: vec![vec![false, false]],
            noisy_bands: vec![vec![vec![false; 2]; 2]],
            plain_line: Some(PlainLineMap {
                plain_line_levels_db: g(74.0),
                crossing_only_levels_db: g(78.0),
                crossing_excess_db: g(6.0),
                plain_line_band_levels_db: b(73.0),
                crossing_only_band_levels_db: b(77.0),
                crossing_excess_band_db: b(6.0),
                fta_special_trackwork_db: g(10.0),
                metrics: Vec::new(),
            }),
            ..Default::default()
        };
        let mut s = Scenario::default();
        s.excitation.roughness = Some(crate::scenario::Roughness::Iso3095Limit { level_offset_db: 0.0, wheel_offset_db: None, long_wavelength: Default::default() });
        (map, s)
    }

    /// Each part draws its own grid (overall or a band's), the excess in dB without the criterion,
    /// titled with the source in words; the CSV carries the other parts.
    #[test]
    fn each_part_draws_its_grid_titled_in_words() {
        let (map, s) = synthetic();
        let hm = part_heat_map(&map, MapPart::PlainLine, None, "dB re 1e-9 m/s", Some(70.0), &s);
        assert_eq!(hm.values, vec![vec![74.0, 75.0]]);
        assert_eq!(hm.criterion_db, Some(70.0));
        assert!(hm.title.contains("plain line only") && hm.title.contains("crossing + ISO 3095 limit roughness at 80 km/h"), "{}", hm.title);
        let ex = part_heat_map(&map, MapPart::Excess, Some(1), "dB re 1e-9 m/s", Some(70.0), &s);
        assert_eq!((ex.values[0][1], ex.unit.as_str(), ex.criterion_db), (4.0, "dB", None));
        assert!(ex.quantity.starts_with("63 Hz band, crossing's excess"), "{}", ex.quantity);
        let csv = part_heat_map(&map, MapPart::Both, None, "dB", None, &s).csv();
        let header = csv.lines().next().unwrap();
        assert!(header.contains("crossing only [dB]") && header.contains("plain line only [dB]") && header.contains("excess over plain line [dB]") && header.contains("FTA"), "{header}");
        assert!(csv.lines().nth(2).unwrap().contains("81.000,false,79.000,75.000,7.000,11.000"), "{csv}");
        for p in MapPart::ALL {
            assert_eq!(MapPart::from_key(p.key()), Some(p));
        }
        // Without the plain line: the levels as before.
        let bare = VibrationMap { plain_line: None, ..map };
        assert_eq!(part_heat_map(&bare, MapPart::Excess, None, "dB", None, &s).values, bare.levels_db);
    }
}
