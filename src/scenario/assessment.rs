//! What the receiver's time history is assessed against (`scenario.assessment`): the standards,
//! the land-use category or area, and how many passages there are in the day and the night.
//! The defaults give the reference case FTA category 2 (residential) and DIN 4150-2 residential.

use crate::error::Issues;
use serde::{Deserialize, Serialize};

/// Most passages per period accepted (one every 3 s for 16 h).
pub const MAX_PASSAGES: f64 = 20_000.0;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AssessmentInputs {
    /// Which standards give verdicts (every metric is computed regardless).
    pub standards: Standards,
    /// Train passages in the day period (BS 6472-1: 07–23 h, 16 h; DIN 4150-2: 06–22 h) [-].
    pub passages_day: f64,
    /// Train passages in the night period (8 h) [-].
    pub passages_night: f64,
    /// Of the day passages, those in DIN 4150-2's rest periods (06–07 h and 19–22 h) [-]. For
    /// railway traffic DIN 4150-2 §6.5.3.1 applies no rest-period weighting, so they count once.
    pub passages_day_rest: f64,
    /// FTA land use (Table 6-3 categories, Table 6-4 special buildings).
    pub fta_category: FtaCategory,
    /// FTA event frequency; `from_passages` classifies the day + night passages.
    pub fta_events: FtaEvents,
    /// DIN 4150-2 Table 1 area (row).
    pub din_area: DinArea,
    /// BS 6472-1 place (Table 1 is for residential buildings; offices ×2, workshops ×4 on the
    /// 16 h day ranges, with no night ranges).
    pub bs6472_place: Bs6472Place,
    /// A criterion on the overall level L_v at receivers [dB re `receiver.velocity_reference`]:
    /// the map draws its contour and says from which distance it is met (`crossvib map --limit`
    /// defaults to it). `None`: no criterion.
    pub level_criterion_db: Option<f64>,
}

impl Default for AssessmentInputs {
    fn default() -> Self {
        Self {
            standards: Standards::default(),
            passages_day: 100.0,
            passages_night: 20.0,
            passages_day_rest: 0.0,
            fta_category: FtaCategory::Category2,
            fta_events: FtaEvents::FromPassages,
            din_area: DinArea::Residential,
            bs6472_place: Bs6472Place::Residential,
            level_criterion_db: None,
        }
    }
}

/// Standards that give verdicts.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Standards {
    pub fta: bool,
    pub iso_2631_2: bool,
    pub bs_6472_1: bool,
    pub din_4150_2: bool,
    /// DIN 4150-3 / BS 7385-2 building-damage screening by PPV.
    pub damage: bool,
}

impl Default for Standards {
    fn default() -> Self {
        Self { fta: true, iso_2631_2: true, bs_6472_1: true, din_4150_2: true, damage: true }
    }
}

/// FTA land-use categories (Table 6-3) and special buildings (Table 6-4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FtaCategory {
    /// Category 1: buildings where vibration would interfere with interior operations.
    Category1,
    /// Category 2: residences and buildings where people normally sleep.
    Category2,
    /// Category 3: institutional land uses with primarily daytime use.
    Category3,
    ConcertHall,
    TvStudio,
    RecordingStudio,
    Auditorium,
    Theater,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FtaEvents {
    /// From passages_day + passages_night: > 70 frequent, 30–70 occasional, < 30 infrequent.
    FromPassages,
    Frequent,
    Occasional,
    Infrequent,
}

/// DIN 4150-2 Table 1 rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DinArea {
    /// Row 1: industrial areas.
    Industrial,
    /// Row 2: commercial areas.
    Commercial,
    /// Row 3: core, village and mixed areas.
    Mixed,
    /// Row 4: general and purely residential areas.
    Residential,
    /// Row 5: specially protected areas (hospitals, spas).
    Special,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Bs6472Place {
    Residential,
    Office,
    Workshop,
}

impl AssessmentInputs {
    pub(crate) fn validate(&self, path: &str, issues: &mut Issues) {
        for (name, v) in [("passages_day", self.passages_day), ("passages_night", self.passages_night), ("passages_day_rest", self.passages_day_rest)] {
            super::bounds::check(issues, &format!("{path}.{name}"), v);
        }
        if let Some(l) = self.level_criterion_db {
            super::bounds::check(issues, &format!("{path}.level_criterion_db"), l);
        }
        if self.passages_day_rest.is_finite() && self.passages_day >= 0.0 && self.passages_day_rest > self.passages_day {
            issues.push(
                format!("{path}.passages_day_rest"),
                format!("must not exceed passages_day ({} > {})", self.passages_day_rest, self.passages_day),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_counts_are_named() {
        let mut issues = Issues::default();
        AssessmentInputs::default().validate("assessment", &mut issues);
        assert!(issues.errors.is_empty());
        let bad = AssessmentInputs { passages_day: -1.0, passages_night: f64::NAN, ..Default::default() };
        let mut issues = Issues::default();
        bad.validate("assessment", &mut issues);
        let paths: Vec<&str> = issues.errors.iter().map(|e| e.path.as_str()).collect();
        assert_eq!(paths, ["assessment.passages_day", "assessment.passages_night"]);
        let bad = AssessmentInputs { passages_day: 3.0, passages_day_rest: 5.0, ..Default::default() };
        let mut issues = Issues::default();
        bad.validate("assessment", &mut issues);
        assert_eq!(issues.errors[0].path, "assessment.passages_day_rest");
        for (l, ok) in [(Some(72.0), true), (Some(-50.0), true), (Some(200.0), true), (None, true), (Some(200.5), false), (Some(f64::NAN), false), (Some(-1e300), false)] {
            let mut issues = Issues::default();
            AssessmentInputs { level_criterion_db: l, ..Default::default() }.validate("assessment", &mut issues);
            let paths: Vec<&str> = issues.errors.iter().map(|e| e.path.as_str()).collect();
            assert_eq!(paths.is_empty(), ok, "{l:?}: {paths:?}");
            assert!(ok || paths == ["assessment.level_criterion_db"]);
        }
    }

    #[test]
    fn a_partial_file_takes_the_defaults_and_unknown_fields_are_refused() {
        let a: AssessmentInputs = serde_json::from_str(r#"{"din_area": "mixed", "standards": {"fta": false}}"#).unwrap();
        assert_eq!(a.din_area, DinArea::Mixed);
        assert!(!a.standards.fta && a.standards.din_4150_2);
        assert_eq!(a.fta_category, FtaCategory::Category2);
        assert!(serde_json::from_str::<AssessmentInputs>(r#"{"passages": 3}"#).is_err());
    }
}
