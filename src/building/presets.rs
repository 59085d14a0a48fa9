//! Building presets the app and the CLI apply to any scenario (`receiver.building`).
//!
//! Masses per footprint area (physical method) are estimates from EN 1991-1-1 (concrete 25 kN/m³,
//! Table A.1; imposed loads of category A/B 1.5–3 kN/m², Table 6.2, quasi-permanent share ψ₂ = 0.3,
//! EN 1990 Table A1.1): a 0.15 m ground slab and two light timber storeys ≈ 6.9 kN/m² (700 kg/m²);
//! a basement and four concrete storeys (0.2 m slabs 5 kN/m², walls ≈ 3 kN/m², 0.6 kN/m² imposed)
//! ≈ 43 kN/m² (4400 kg/m²); six office storeys on piles ≈ 51 kN/m² (5200 kg/m²).

use crate::scenario::{Building, BuildingMethod, DinRoute, FloorKind, Footprint, Foundation, FtaAnalysis, FtaBuilding, Room};

/// A named building.
pub struct BuildingPreset {
    pub key: &'static str,
    pub description: &'static str,
    pub building: fn() -> Building,
}

/// Every building preset.
pub const BUILDING_PRESETS: [BuildingPreset; 3] = [
    BuildingPreset {
        key: "detached_house_timber",
        description: "detached house, ground floor slab, timber floors (f_e 12.5–20 Hz), bedroom upstairs",
        building: || Building {
            method: BuildingMethod::Din45672_3,
            foundation: Foundation::GroundFloor,
            floor: FloorKind::Timber,
            floor_natural_frequency_hz: 16.0,
            floor_natural_frequencies_hz: vec![12.5, 20.0],
            floor_damping_ratio: 0.05,
            storey: 1,
            din_route: DinRoute::ViaFoundation,
            fta_building: FtaBuilding::WoodFrame,
            fta_analysis: FtaAnalysis::General,
            room: Room { volume_m3: 35.0, reverberation_time_s: 0.5, absorption_m2: None, floor_area_m2: 14.0, radiation_efficiency: 1.0 },
            footprint: Footprint { length_m: 10.0, width_m: 8.0, mass_per_area_kg_m2: 700.0 },
        },
    },
    BuildingPreset {
        key: "apartment_block_concrete",
        description: "apartment block with a basement, concrete floors (f_e 25–31.5 Hz), living room on the 2nd floor",
        building: || Building {
            method: BuildingMethod::Din45672_3,
            foundation: Foundation::Basement,
            floor: FloorKind::Concrete,
            floor_natural_frequency_hz: 25.0,
            floor_natural_frequencies_hz: vec![31.5],
            floor_damping_ratio: 0.03,
            storey: 2,
            din_route: DinRoute::ViaFoundation,
            fta_building: FtaBuilding::Masonry2To4Storey,
            fta_analysis: FtaAnalysis::General,
            room: Room { volume_m3: 60.0, reverberation_time_s: 0.6, absorption_m2: None, floor_area_m2: 24.0, radiation_efficiency: 1.0 },
            footprint: Footprint { length_m: 30.0, width_m: 14.0, mass_per_area_kg_m2: 4400.0 },
        },
    },
    BuildingPreset {
        key: "office_on_piles",
        description: "large office on piles, concrete floors (f_e 20 Hz), open-plan office on the 3rd floor",
        building: || Building {
            method: BuildingMethod::Fta,
            foundation: Foundation::Piles,
            floor: FloorKind::Concrete,
            floor_natural_frequency_hz: 20.0,
            floor_natural_frequencies_hz: Vec::new(),
            floor_damping_ratio: 0.03,
            storey: 3,
            din_route: DinRoute::ViaFoundation,
            fta_building: FtaBuilding::LargeMasonryOnPiles,
            fta_analysis: FtaAnalysis::Detailed,
            room: Room { volume_m3: 600.0, reverberation_time_s: 0.7, absorption_m2: None, floor_area_m2: 200.0, radiation_efficiency: 1.0 },
            footprint: Footprint { length_m: 40.0, width_m: 20.0, mass_per_area_kg_m2: 5200.0 },
        },
    },
];

/// The preset with this key.
pub fn building_preset(key: &str) -> Option<Building> {
    BUILDING_PRESETS.iter().find(|p| p.key == key).map(|p| (p.building)())
}

/// The preset keys, for messages.
pub fn building_preset_keys() -> Vec<&'static str> {
    BUILDING_PRESETS.iter().map(|p| p.key).collect()
}
