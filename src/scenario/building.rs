//! A building at the receiver (`receiver.building`, issue 22): what the transfer from the free-field
//! ground to a floor and its room needs. Absent: the receiver is the free field.

use crate::error::Issues;
use serde::{Deserialize, Serialize};

/// The most floor natural frequencies one run predicts for (E DIN 45672-3 §5.4.4: once per possible f_e).
pub const MAX_FLOOR_FREQUENCIES: usize = 12;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Building {
    /// The transfer method.
    pub method: BuildingMethod,
    /// How the building meets the ground.
    pub foundation: Foundation,
    /// The floor's construction (E DIN 45672-3 Tables A.1/A.2, A.5/A.6).
    pub floor: FloorKind,
    /// The floor's natural frequency f_e [Hz].
    pub floor_natural_frequency_hz: f64,
    /// Further possible floor natural frequencies [Hz]: each one is predicted on its own and the
    /// verdicts use the worst (E DIN 45672-3 §5.4.4: never the envelope). Empty: only
    /// `floor_natural_frequency_hz`.
    pub floor_natural_frequencies_hz: Vec<f64>,
    /// The floor's damping ratio ζ [-] (physical method).
    pub floor_damping_ratio: f64,
    /// Storey of the floor above grade (0 = ground floor) (FTA's floor-to-floor attenuation).
    pub storey: u32,
    /// E DIN 45672-3 route: via the foundation (Tables A.3/A.4 then A.5/A.6) or directly ground → floor
    /// (Tables A.1/A.2, f_e one of their columns).
    pub din_route: DinRoute,
    /// FTA building type for the coupling loss.
    pub fta_building: FtaBuilding,
    /// FTA general (one coupling number) or detailed (frequency-dependent coupling loss, Nelson 1987).
    pub fta_analysis: FtaAnalysis,
    /// The room above the floor, for ground-borne noise.
    pub room: Room,
    /// The foundation's plan (physical method: kinematic averaging across `width_m`).
    pub footprint: Footprint,
}

impl Default for Building {
    fn default() -> Self {
        Self {
            method: BuildingMethod::Din45672_3,
            foundation: Foundation::Basement,
            floor: FloorKind::Concrete,
            floor_natural_frequency_hz: 20.0,
            floor_natural_frequencies_hz: Vec::new(),
            floor_damping_ratio: 0.05,
            storey: 0,
            din_route: DinRoute::ViaFoundation,
            fta_building: FtaBuilding::Masonry2To4Storey,
            fta_analysis: FtaAnalysis::General,
            room: Room::default(),
            footprint: Footprint::default(),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BuildingMethod {
    /// E DIN 45672-3:2023-02 Annex A tables.
    #[serde(rename = "din45672_3")]
    Din45672_3,
    /// FTA 2018 building adjustments.
    Fta,
    /// Kinematic footprint averaging, a damped floor oscillator and room acoustics.
    Physical,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Foundation {
    /// A basement (E DIN 45672-3 Table A.3).
    Basement,
    /// A slab or strip footing at ground level (Table A.4).
    GroundFloor,
    /// Piles (no E DIN table: FTA and physical methods only).
    Piles,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FloorKind {
    Concrete,
    Timber,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DinRoute {
    ViaFoundation,
    Direct,
}

/// FTA's building types (general assessment coupling; detailed curves by Nelson 1987).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FtaBuilding {
    WoodFrame,
    Commercial1To2Storey,
    Masonry2To4Storey,
    LargeMasonryOnPiles,
    LargeMasonryOnSpreadFootings,
    FoundationInRock,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FtaAnalysis {
    General,
    Detailed,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Room {
    /// Room volume V [m³].
    pub volume_m3: f64,
    /// Reverberation time T60 [s]; the absorption is Sabine's A = 0.161 V / T60 unless `absorption_m2` is set.
    pub reverberation_time_s: f64,
    /// Equivalent absorption area A [m²]; `null`: from the reverberation time.
    pub absorption_m2: Option<f64>,
    /// Radiating floor area S [m²].
    pub floor_area_m2: f64,
    /// Radiation efficiency σ of the floor [-].
    pub radiation_efficiency: f64,
}

impl Default for Room {
    fn default() -> Self {
        Self { volume_m3: 50.0, reverberation_time_s: 0.5, absorption_m2: None, floor_area_m2: 20.0, radiation_efficiency: 1.0 }
    }
}

impl Room {
    /// Equivalent absorption area A [m²] (Sabine: 0.161 V / T60, V in m³, T60 in s).
    pub fn absorption(&self) -> f64 {
        self.absorption_m2.unwrap_or(0.161 * self.volume_m3 / self.reverberation_time_s)
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Footprint {
    /// Along the track [m].
    pub length_m: f64,
    /// Across the track, the direction the waves arrive from [m].
    pub width_m: f64,
    /// The building's mass per footprint area m″ [kg/m²] (physical method: the foundation's mass on
    /// the soil's dynamic stiffness; 0 = massless, kinematic interaction only). About 1000 kg/m² per
    /// storey of a concrete building.
    pub mass_per_area_kg_m2: f64,
}

impl Default for Footprint {
    fn default() -> Self {
        Self { length_m: 12.0, width_m: 10.0, mass_per_area_kg_m2: 3000.0 }
    }
}

/// The floor natural frequencies E DIN 45672-3 Tables A.1/A.2 have a column for [Hz].
pub const DIN_FLOOR_COLUMNS_HZ: [f64; 11] = [8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0];

/// The column of Tables A.1/A.2 for f_e: within a twelfth of an octave of a tabulated frequency.
pub fn din_floor_column(f: f64) -> Option<usize> {
    let tol = 2f64.powf(1.0 / 12.0);
    DIN_FLOOR_COLUMNS_HZ.iter().position(|&c| f / c < tol && c / f < tol)
}

impl Building {
    /// Every floor natural frequency to predict for [Hz], the main one first, duplicates left out.
    pub fn floor_frequencies(&self) -> Vec<f64> {
        let mut out = vec![self.floor_natural_frequency_hz];
        for &f in &self.floor_natural_frequencies_hz {
            if !out.iter().any(|g| (g - f).abs() < 1e-9) {
                out.push(f);
            }
        }
        out
    }

    pub(crate) fn validate(&self, path: &str, issues: &mut Issues) {
        let b = |issues: &mut Issues, field: &str, v: f64| super::bounds::check(issues, &format!("{path}.{field}"), v);
        b(issues, "floor_natural_frequency_hz", self.floor_natural_frequency_hz);
        if self.floor_natural_frequencies_hz.len() > MAX_FLOOR_FREQUENCIES {
            issues.push(format!("{path}.floor_natural_frequencies_hz"), format!("at most {MAX_FLOOR_FREQUENCIES} frequencies"));
        }
        for (i, &f) in self.floor_natural_frequencies_hz.iter().enumerate().take(MAX_FLOOR_FREQUENCIES) {
            b(issues, &format!("floor_natural_frequencies_hz[{i}]"), f);
        }
        b(issues, "floor_damping_ratio", self.floor_damping_ratio);
        super::bounds::check_count(issues, &format!("{path}.storey"), self.storey);
        b(issues, "room.volume_m3", self.room.volume_m3);
        b(issues, "room.reverberation_time_s", self.room.reverberation_time_s);
        if let Some(a) = self.room.absorption_m2 {
            b(issues, "room.absorption_m2", a);
        }
        b(issues, "room.floor_area_m2", self.room.floor_area_m2);
        b(issues, "room.radiation_efficiency", self.room.radiation_efficiency);
        b(issues, "footprint.length_m", self.footprint.length_m);
        b(issues, "footprint.width_m", self.footprint.width_m);
        b(issues, "footprint.mass_per_area_kg_m2", self.footprint.mass_per_area_kg_m2);
        if self.method == BuildingMethod::Din45672_3 {
            if self.foundation == Foundation::Piles {
                issues.push(format!("{path}.foundation"), "E DIN 45672-3 tabulates a basement (Table A.3) and a ground floor (Table A.4) only; choose one, or the fta or physical method for piles");
            }
            if self.din_route == DinRoute::Direct {
                let named = std::iter::once(("floor_natural_frequency_hz".to_string(), self.floor_natural_frequency_hz))
                    .chain(self.floor_natural_frequencies_hz.iter().enumerate().map(|(i, &f)| (format!("floor_natural_frequencies_hz[{i}]"), f)));
                for (field, f) in named {
                    if din_floor_column(f).is_none() {
                        issues.push(format!("{path}.{field}"), "the direct route (E DIN 45672-3 Tables A.1/A.2) has columns for 8, 10, 12.5, 16, 20, 25, 31.5, 40, 50, 63 and 80 Hz only");
                    }
                }
            }
        }
    }
}
