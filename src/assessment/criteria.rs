//! Criteria tables as data, each value with its document, table and row, and whether it was
//! confirmed against a located copy of its table (`confirmed`). [`limits`] lists every value the
//! assessment uses under a stable key; the validation check `assessment-criteria` compares them
//! with the located copies recorded once in `crates/validation/src/criteria_sources.json`.

use crate::scenario::{Bs6472Place, DinArea, FtaCategory, FtaEvents};
use std::f64::consts::PI;

/// Where a limit comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Source {
    pub document: &'static str,
    pub table: &'static str,
    pub row: &'static str,
    /// Checked against a located copy (or a faithful transcription) of the table.
    pub confirmed: bool,
}

pub const FTA_2018: &str = "FTA Transit Noise and Vibration Impact Assessment Manual (FTA Report No. 0123, 2018)";
pub const DIN_4150_2: &str = "DIN 4150-2:1999-06 Erschütterungen im Bauwesen – Einwirkungen auf Menschen in Gebäuden";
pub const BS_6472_1: &str = "BS 6472-1:2008 Guide to evaluation of human exposure to vibration in buildings – Part 1";
pub const ISO_2631_2: &str = "ISO 2631-2:1989 / BS 6472:1992 (multiplying factors; withdrawn from ISO 2631-2:2003)";
pub const DIN_4150_3: &str = "DIN 4150-3:1999-02 Erschütterungen im Bauwesen – Einwirkungen auf bauliche Anlagen";
pub const BS_7385_2: &str = "BS 7385-2:1993 Evaluation and measurement for vibration in buildings – Part 2";

/// One limit value the assessment uses: a stable key (`document/table/row/column`), the value
/// in the unit of its table, and its source.
#[derive(Debug, Clone, PartialEq)]
pub struct Limit {
    pub key: String,
    pub value: f64,
    pub source: Source,
}

fn limit(key: String, value: f64, source: Source) -> Limit {
    Limit { key, value, source }
}

/// FTA event class of a number of events per day (2018: frequent > 70, occasional 30–70,
/// infrequent < 30 events per day).
pub fn fta_events(choice: FtaEvents, per_day: f64) -> FtaEvents {
    match choice {
        FtaEvents::FromPassages if per_day > 70.0 => FtaEvents::Frequent,
        FtaEvents::FromPassages if per_day >= 30.0 => FtaEvents::Occasional,
        FtaEvents::FromPassages => FtaEvents::Infrequent,
        c => c,
    }
}

/// A row of an FTA table: ground-borne vibration [VdB re 1 µin/s] and noise [dBA re 20 µPa]
/// per column of event frequency (`None`: the table gives no noise limit).
struct FtaRow<const N: usize> {
    category: FtaCategory,
    key: &'static str,
    row: &'static str,
    vibration: [f64; N],
    noise: Option<[f64; N]>,
}

const fn fta_row<const N: usize>(category: FtaCategory, key: &'static str, row: &'static str, vibration: [f64; N], noise: Option<[f64; N]>) -> FtaRow<N> {
    FtaRow { category, key, row, vibration, noise }
}

/// FTA 2018 Table 6-3, columns frequent / occasional / infrequent events.
const FTA_TABLE_6_3: [FtaRow<3>; 3] = [
    fta_row(FtaCategory::Category1, "category_1", "Category 1: buildings where vibration would interfere with interior operations", [65.0, 65.0, 65.0], None),
    fta_row(FtaCategory::Category2, "category_2", "Category 2: residences and buildings where people normally sleep", [72.0, 75.0, 80.0], Some([35.0, 38.0, 43.0])),
    fta_row(FtaCategory::Category3, "category_3", "Category 3: institutional land uses with primarily daytime use", [75.0, 78.0, 83.0], Some([40.0, 43.0, 48.0])),
];
const FTA_6_3_COLUMNS: [&str; 3] = ["frequent", "occasional", "infrequent"];
/// Table 6-3's frequent and infrequent columns were found reprinted (from the 1995 manual's
/// Table 8-1, same values); no copy of the occasional column was located.
const FTA_6_3_CONFIRMED: [bool; 3] = [true, false, true];

/// FTA 2018 Table 6-4 (special buildings), columns frequent / occasional-or-infrequent events.
/// No copy was located.
const FTA_TABLE_6_4: [FtaRow<2>; 5] = [
    fta_row(FtaCategory::ConcertHall, "concert_halls", "Concert halls", [65.0, 65.0], Some([25.0, 25.0])),
    fta_row(FtaCategory::TvStudio, "tv_studios", "TV studios", [65.0, 65.0], Some([25.0, 25.0])),
    fta_row(FtaCategory::RecordingStudio, "recording_studios", "Recording studios", [65.0, 65.0], Some([25.0, 25.0])),
    fta_row(FtaCategory::Auditorium, "auditoriums", "Auditoriums", [72.0, 80.0], Some([30.0, 38.0])),
    fta_row(FtaCategory::Theater, "theaters", "Theaters", [72.0, 80.0], Some([35.0, 43.0])),
];
const FTA_6_4_COLUMNS: [&str; 2] = ["frequent", "occasional_or_infrequent"];

fn fta_6_3_source(row: &'static str, column: usize) -> Source {
    Source { document: FTA_2018, table: "Table 6-3", row, confirmed: FTA_6_3_CONFIRMED[column] }
}

fn fta_6_4_source(row: &'static str) -> Source {
    Source { document: FTA_2018, table: "Table 6-4", row, confirmed: false }
}

/// FTA limits: (ground-borne vibration [VdB re 1 µin/s], ground-borne noise [dBA re 20 µPa] or
/// None where the table gives none) for a category and an event class.
pub fn fta_limits(cat: FtaCategory, events: FtaEvents) -> ((f64, Option<f64>), Source) {
    let ev = match events {
        FtaEvents::Frequent | FtaEvents::FromPassages => 0,
        FtaEvents::Occasional => 1,
        FtaEvents::Infrequent => 2,
    };
    if let Some(r) = FTA_TABLE_6_3.iter().find(|r| r.category == cat) {
        return ((r.vibration[ev], r.noise.map(|n| n[ev])), fta_6_3_source(r.row, ev));
    }
    let r = FTA_TABLE_6_4.iter().find(|r| r.category == cat).expect("every FTA category is in Table 6-3 or 6-4");
    let i = usize::from(ev != 0);
    ((r.vibration[i], r.noise.map(|n| n[i])), fta_6_4_source(r.row))
}

/// FTA's conversion of the vibration level to an A-weighted ground-borne noise level by the
/// spectrum's peak frequency: (key, row, L_A − L_V [dB]) for a peak below 30 Hz, at 30–60 Hz
/// and above 60 Hz.
const FTA_NOISE_ADJUSTMENT: [(&str, &str, f64); 3] = [
    ("peak_below_30_hz", "low-frequency character, peak below 30 Hz", -50.0),
    ("peak_30_to_60_hz", "typical, peak 30–60 Hz", -35.0),
    ("peak_above_60_hz", "high-frequency character, peak above 60 Hz", -20.0),
];

fn fta_noise_source(row: &'static str) -> Source {
    Source { document: FTA_2018, table: "§6.4, Step 2 (ground-borne noise adjustment)", row, confirmed: false }
}

/// FTA's general-assessment conversion: L_A = L_V − 50 (peak < 30 Hz), − 35 (30–60 Hz),
/// − 20 (> 60 Hz).
pub fn fta_noise_adjustment_db(peak_hz: f64) -> (f64, Source) {
    let i = if peak_hz < 30.0 {
        0
    } else if peak_hz <= 60.0 {
        1
    } else {
        2
    };
    let (_, row, db) = FTA_NOISE_ADJUSTMENT[i];
    (db, fta_noise_source(row))
}

/// DIN 4150-2 Table 1 guide values A_u, A_o, A_r (KB, dimensionless as mm/s) for day and night.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DinGuide {
    pub au: f64,
    pub ao: f64,
    pub ar: f64,
}

/// A row of DIN 4150-2:1999 Table 1: [A_u, A_o, A_r] by day and by night.
struct DinRow {
    area: DinArea,
    key: &'static str,
    row: &'static str,
    day: [f64; 3],
    night: [f64; 3],
}

const fn din_row(area: DinArea, key: &'static str, row: &'static str, day: [f64; 3], night: [f64; 3]) -> DinRow {
    DinRow { area, key, row, day, night }
}

const DIN_TABLE_1: [DinRow; 5] = [
    din_row(DinArea::Industrial, "row_1_industrial", "row 1: industrial areas", [0.4, 6.0, 0.2], [0.3, 0.6, 0.15]),
    din_row(DinArea::Commercial, "row_2_commercial", "row 2: commercial areas", [0.3, 6.0, 0.15], [0.2, 0.4, 0.1]),
    din_row(DinArea::Mixed, "row_3_mixed", "row 3: core, village and mixed areas", [0.2, 5.0, 0.1], [0.15, 0.3, 0.07]),
    din_row(DinArea::Residential, "row_4_residential", "row 4: general and purely residential areas", [0.15, 3.0, 0.07], [0.1, 0.2, 0.05]),
    din_row(DinArea::Special, "row_5_special", "row 5: specially protected areas", [0.1, 3.0, 0.05], [0.1, 0.15, 0.05]),
];

fn din_source(table: &'static str, row: &'static str) -> Source {
    Source { document: DIN_4150_2, table, row, confirmed: true }
}

/// (day, night) guide values of a Table 1 row.
pub fn din_table1(area: DinArea) -> ((DinGuide, DinGuide), Source) {
    let r = DIN_TABLE_1.iter().find(|r| r.area == area).expect("every DIN area has a Table 1 row");
    let g = |v: [f64; 3]| DinGuide { au: v[0], ao: v[1], ar: v[2] };
    ((g(r.day), g(r.night)), din_source("Table 1", r.row))
}

/// DIN 4150-2 §6.5.3.5, above-ground railways: at night a single cycle maximum KB_FTi above
/// 0.6 is a reason to find and remove its cause (wheel flats, for one); it is not a verdict.
pub const DIN_RAIL_NIGHT_INVESTIGATION_KB: f64 = 0.6;
/// DIN 4150-2 Formula (3): cycle maxima KB_FTi ≤ 0.1 count as zero in KB_FTm.
pub const DIN_KB_FTI_FLOOR: f64 = 0.1;
/// DIN 4150-2 cycle (Takt) length [s].
pub const DIN_CYCLE_S: f64 = 30.0;

pub fn din_rail_rule_source() -> Source {
    din_source("§6.5.3.4, §6.5.3.5 (Schienenverkehr)", "railways: A_u and A_r decide, A_o is not a verdict; at night a KB_FTi above 0.6 asks for its cause")
}

/// BS 6472-1:2008 Table 1, residential buildings: the lower bounds of "low probability of
/// adverse comment", "adverse comment possible", "adverse comment probable" and the upper bound
/// of the last [m/s^1.75], for the 16 h day and the 8 h night.
const BS6472_DAY: [f64; 4] = [0.2, 0.4, 0.8, 1.6];
const BS6472_NIGHT: [f64; 4] = [0.1, 0.2, 0.4, 0.8];
const BS6472_BOUNDS: [&str; 4] = ["low_probability_from", "possible_from", "probable_from", "probable_to"];
/// BS 6472-1 §3.5 / Table 1 note: offices ×2 and workshops ×4 on the 16 h day ranges.
const BS6472_FACTORS: [(Bs6472Place, &str, f64, &str); 2] = [
    (Bs6472Place::Office, "offices", 2.0, "offices: the residential 16 h day ranges × 2 (no night ranges)"),
    (Bs6472Place::Workshop, "workshops", 4.0, "workshops: the residential 16 h day ranges × 4 (no night ranges)"),
];

fn bs6472_source(table: &'static str, row: &'static str) -> Source {
    Source { document: BS_6472_1, table, row, confirmed: false }
}

/// BS 6472-1 Table 1 VDV ranges [m/s^1.75] for a place and period; `None` for offices and
/// workshops at night, for which the standard gives no ranges (its factors apply to the 16 h
/// day).
pub fn bs6472_ranges(place: Bs6472Place, night: bool) -> Option<([f64; 4], Source)> {
    match (place, night) {
        (Bs6472Place::Residential, false) => Some((BS6472_DAY, bs6472_source("Table 1", "residential buildings, 16 h day"))),
        (Bs6472Place::Residential, true) => Some((BS6472_NIGHT, bs6472_source("Table 1", "residential buildings, 8 h night"))),
        (_, true) => None,
        (p, false) => {
            let (_, _, f, row) = BS6472_FACTORS.iter().find(|r| r.0 == p).expect("office and workshop have factors");
            Some((BS6472_DAY.map(|b| b * f), bs6472_source("Table 1 and its note (offices ×2, workshops ×4, 16 h day)", row)))
        }
    }
}

/// The verdict of a VDV against BS 6472-1 Table 1's ranges, as a sentence in its words.
pub fn bs6472_verdict(vdv: f64, r: [f64; 4]) -> &'static str {
    if vdv < r[0] {
        "Below the ranges: adverse comment is not expected."
    } else if vdv < r[1] {
        "Low probability of adverse comment."
    } else if vdv < r[2] {
        "Adverse comment is possible."
    } else if vdv <= r[3] {
        "Adverse comment is probable."
    } else {
        "Above the ranges: adverse comment is very likely."
    }
}

/// ISO 2631-2:1989 base curve for the combined-direction (Wm-weighted) r.m.s. acceleration
/// [m/s²]: 3.6 mm/s² (the x/y curve's 3.6 mm/s² at 1–2 Hz; the z curve's 5 mm/s²·f/8 above 8 Hz
/// times Wm's 5.684/f gives 3.55 mm/s²). Derived here, not a table value.
pub const ISO2631_BASE_M_PER_S2: f64 = 3.6e-3;

/// Multiplying factors for continuous and intermittent vibration (ISO 2631-2:1989 Annex A /
/// BS 6472:1992 Table 5): (place, night, key, row, factor); residential day 2 to 4 (the lower
/// bound is the limit here), night 1.4, office 4, workshop 8 (day and night alike).
const ISO2631_FACTORS: [(Bs6472Place, bool, &str, &str, f64); 6] = [
    (Bs6472Place::Residential, false, "residential_day", "residential, day (2 to 4)", 2.0),
    (Bs6472Place::Residential, true, "residential_night", "residential, night", 1.4),
    (Bs6472Place::Office, false, "office_day", "office, day", 4.0),
    (Bs6472Place::Office, true, "office_night", "office, night", 4.0),
    (Bs6472Place::Workshop, false, "workshop_day", "workshop, day", 8.0),
    (Bs6472Place::Workshop, true, "workshop_night", "workshop, night", 8.0),
];

fn iso2631_source(row: &'static str) -> Source {
    Source { document: ISO_2631_2, table: "multiplying factors (continuous/intermittent vibration)", row, confirmed: false }
}

pub fn iso2631_factor(place: Bs6472Place, night: bool) -> (f64, Source) {
    let (_, _, _, row, f) = ISO2631_FACTORS.iter().find(|r| r.0 == place && r.1 == night).expect("every place has day and night factors");
    (*f, iso2631_source(row))
}

/// DIN 4150-3:1999 Table 1, line 2 (dwellings), foundation, short-term vibration: (frequency
/// [Hz], PPV guide value [mm/s]), linear between (Bild 1), the 100 Hz value above 100 Hz (§5.1).
const DIN4150_3_LINE_2_FOUNDATION: [(f64, f64); 4] = [(1.0, 5.0), (10.0, 5.0), (50.0, 15.0), (100.0, 20.0)];
/// DIN 4150-3:1999 Table 3, line 2 (dwellings), long-term vibration: PPV guide value in the
/// topmost floor plane, horizontal, all frequencies [mm/s].
pub const DIN4150_3_LINE_2_LONG_TERM_MM_PER_S: f64 = 5.0;

fn din4150_3_source(table: &'static str, row: &'static str) -> Source {
    Source { document: DIN_4150_3, table, row, confirmed: true }
}

/// DIN 4150-3 short-term guide value (Table 1, line 2, foundation) at frequency f [mm/s].
pub fn din4150_3_dwelling_mm_per_s(f: f64) -> (f64, Source) {
    (piecewise(f, &DIN4150_3_LINE_2_FOUNDATION), din4150_3_source("Table 1", "line 2: dwellings, foundation, short-term vibration"))
}

/// DIN 4150-3 long-term guide value (Table 3, line 2) [mm/s]: for the topmost floor's
/// horizontal velocity, compared here with the ground's PPV.
pub fn din4150_3_dwelling_long_term_mm_per_s() -> (f64, Source) {
    (DIN4150_3_LINE_2_LONG_TERM_MM_PER_S, din4150_3_source("Table 3", "line 2: dwellings, topmost floor plane, horizontal, long-term vibration"))
}

/// BS 7385-2 Table 1, line 2 (unreinforced or light framed, residential), transient vibration:
/// (frequency [Hz], PPV [mm/s]) 15 mm/s at 4 Hz, 20 at 15 Hz, 50 at 40 Hz and above.
const BS7385_LINE_2: [(f64, f64); 3] = [(4.0, 15.0), (15.0, 20.0), (40.0, 50.0)];
/// BS 7385-2 Table 1 note: below 4 Hz a peak (zero-to-peak) displacement of 0.6 mm is not to
/// be exceeded [mm].
pub const BS7385_DISPLACEMENT_CAP_MM: f64 = 0.6;

fn bs7385_source(row: &'static str) -> Source {
    Source { document: BS_7385_2, table: "Table 1", row, confirmed: false }
}

/// BS 7385-2 guide value at frequency f [mm/s]: below 4 Hz the displacement cap as a velocity,
/// 2π f · 0.6 mm (at most the 15 mm/s of 4 Hz), and Table 1's line above.
pub fn bs7385_2_residential_mm_per_s(f: f64) -> (f64, Source) {
    let (f0, v0) = BS7385_LINE_2[0];
    if f < f0 {
        let cap = 2.0 * PI * f.max(0.0) * BS7385_DISPLACEMENT_CAP_MM;
        return (cap.min(v0), bs7385_source("line 2 and note: below 4 Hz peak displacement ≤ 0.6 mm (2π f · 0.6 mm)"));
    }
    (piecewise(f, &BS7385_LINE_2), bs7385_source("line 2: unreinforced or light framed structures, residential, transient vibration"))
}

/// Linear interpolation in the points, constant outside them.
fn piecewise(f: f64, pts: &[(f64, f64)]) -> f64 {
    let (first, last) = (pts[0], pts[pts.len() - 1]);
    if !(f > first.0) {
        return first.1;
    }
    if f >= last.0 {
        return last.1;
    }
    pts.windows(2)
        .find(|w| f <= w[1].0)
        .map(|w| w[0].1 + (w[1].1 - w[0].1) * (f - w[0].0) / (w[1].0 - w[0].0))
        .unwrap_or(last.1)
}

/// Every limit value above under its key, read from the same tables the functions use.
pub fn limits() -> Vec<Limit> {
    let mut out = Vec::new();
    for r in FTA_TABLE_6_3 {
        for (c, col) in FTA_6_3_COLUMNS.iter().enumerate() {
            out.push(limit(format!("fta_2018/table_6_3/{}/{col}/vibration_vdb", r.key), r.vibration[c], fta_6_3_source(r.row, c)));
            if let Some(n) = r.noise {
                out.push(limit(format!("fta_2018/table_6_3/{}/{col}/noise_dba", r.key), n[c], fta_6_3_source(r.row, c)));
            }
        }
    }
    for r in FTA_TABLE_6_4 {
        for (c, col) in FTA_6_4_COLUMNS.iter().enumerate() {
            out.push(limit(format!("fta_2018/table_6_4/{}/{col}/vibration_vdb", r.key), r.vibration[c], fta_6_4_source(r.row)));
            if let Some(n) = r.noise {
                out.push(limit(format!("fta_2018/table_6_4/{}/{col}/noise_dba", r.key), n[c], fta_6_4_source(r.row)));
            }
        }
    }
    for (key, row, db) in FTA_NOISE_ADJUSTMENT {
        out.push(limit(format!("fta_2018/noise_adjustment/{key}/db"), db, fta_noise_source(row)));
    }
    for r in DIN_TABLE_1 {
        for (period, v) in [("day", r.day), ("night", r.night)] {
            for (name, x) in ["a_u", "a_o", "a_r"].iter().zip(v) {
                out.push(limit(format!("din_4150_2/table_1/{}/{period}/{name}", r.key), x, din_source("Table 1", r.row)));
            }
        }
    }
    out.push(limit("din_4150_2/formula_3/kb_fti_floor".into(), DIN_KB_FTI_FLOOR, din_source("Formula (3)", "cycle maxima ≤ 0.1 count as zero")));
    out.push(limit("din_4150_2/clause_3/cycle_s".into(), DIN_CYCLE_S, din_source("§3 (Takt)", "cycle length 30 s")));
    out.push(limit("din_4150_2/clause_6_5_3_5/surface_railway_night_kb".into(), DIN_RAIL_NIGHT_INVESTIGATION_KB, din_rail_rule_source()));
    for (period, base) in [("day", BS6472_DAY), ("night", BS6472_NIGHT)] {
        let row = if period == "day" { "residential buildings, 16 h day" } else { "residential buildings, 8 h night" };
        for (name, x) in BS6472_BOUNDS.iter().zip(base) {
            out.push(limit(format!("bs_6472_1/table_1/residential/{period}/{name}"), x, bs6472_source("Table 1", row)));
        }
    }
    for (_, key, f, _) in BS6472_FACTORS {
        out.push(limit(format!("bs_6472_1/table_1_note/{key}/day_factor"), f, bs6472_source("Table 1 note", "offices ×2, workshops ×4 (16 h day)")));
    }
    out.push(limit("iso_2631_2/base_curve/combined_m_per_s2".into(), ISO2631_BASE_M_PER_S2, Source { document: ISO_2631_2, table: "base curves (derived combined value)", row: "3.6 mm/s²", confirmed: false }));
    for (_, _, key, row, f) in ISO2631_FACTORS {
        out.push(limit(format!("iso_2631_2/multiplying_factors/{key}"), f, iso2631_source(row)));
    }
    for (f, v) in DIN4150_3_LINE_2_FOUNDATION {
        out.push(limit(format!("din_4150_3/table_1/line_2/foundation/{f}_hz_mm_per_s"), v, din4150_3_dwelling_mm_per_s(f).1));
    }
    out.push(limit("din_4150_3/table_3/line_2/top_floor_mm_per_s".into(), DIN4150_3_LINE_2_LONG_TERM_MM_PER_S, din4150_3_dwelling_long_term_mm_per_s().1));
    for (f, v) in BS7385_LINE_2 {
        out.push(limit(format!("bs_7385_2/table_1/line_2/{f}_hz_mm_per_s"), v, bs7385_2_residential_mm_per_s(f).1));
    }
    out.push(limit("bs_7385_2/table_1_note/below_4_hz_displacement_mm".into(), BS7385_DISPLACEMENT_CAP_MM, bs7385_2_residential_mm_per_s(2.0).1));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fta_event_classes_follow_the_2018_counts() {
        assert_eq!(fta_events(FtaEvents::FromPassages, 120.0), FtaEvents::Frequent);
        assert_eq!(fta_events(FtaEvents::FromPassages, 70.0), FtaEvents::Occasional);
        assert_eq!(fta_events(FtaEvents::FromPassages, 29.0), FtaEvents::Infrequent);
        assert_eq!(fta_events(FtaEvents::Infrequent, 500.0), FtaEvents::Infrequent);
        assert_eq!(fta_limits(FtaCategory::Category2, FtaEvents::Frequent).0, (72.0, Some(35.0)));
        assert_eq!(fta_limits(FtaCategory::Auditorium, FtaEvents::Infrequent).0, (80.0, Some(38.0)));
        assert_eq!(fta_limits(FtaCategory::Category1, FtaEvents::Occasional).0, (65.0, None));
    }

    #[test]
    fn the_noise_adjustment_bands_meet_at_30_and_60_hz() {
        assert_eq!(fta_noise_adjustment_db(29.9).0, -50.0);
        assert_eq!(fta_noise_adjustment_db(30.0).0, -35.0);
        assert_eq!(fta_noise_adjustment_db(60.0).0, -35.0);
        assert_eq!(fta_noise_adjustment_db(60.1).0, -20.0);
    }

    #[test]
    fn damage_guide_values_interpolate_between_the_table_points() {
        assert_eq!(din4150_3_dwelling_mm_per_s(30.0).0, 10.0);
        assert_eq!(din4150_3_dwelling_mm_per_s(200.0).0, 20.0);
        assert!((bs7385_2_residential_mm_per_s(27.5).0 - 35.0).abs() < 1e-12);
        assert_eq!(bs7385_2_residential_mm_per_s(4.0).0, 15.0);
    }

    #[test]
    fn bs7385_below_4_hz_is_the_displacement_cap_as_a_velocity() {
        // 0.6 mm peak displacement of a sine at f is a peak velocity of 2π f · 0.6 mm/s:
        // 2 Hz → 7.539822368615504 mm/s, 1 Hz → 3.769911184307752 mm/s (closed form).
        assert!((bs7385_2_residential_mm_per_s(2.0).0 - 7.539822368615504).abs() < 1e-12);
        assert!((bs7385_2_residential_mm_per_s(1.0).0 - 3.769911184307752).abs() < 1e-12);
        // 15 mm/s is 0.6 mm at 25/(2π) = 3.9789 Hz; between there and 4 Hz the 4 Hz value holds.
        assert_eq!(bs7385_2_residential_mm_per_s(3.99).0, 15.0);
        assert!(bs7385_2_residential_mm_per_s(3.97).0 < 15.0);
        assert_eq!(bs7385_2_residential_mm_per_s(0.0).0, 0.0);
        assert!(!bs7385_2_residential_mm_per_s(2.0).1.row.contains("transient"));
    }

    #[test]
    fn bs6472_factors_apply_to_the_day_ranges_only() {
        let (day, _) = bs6472_ranges(Bs6472Place::Residential, false).unwrap();
        let (night, _) = bs6472_ranges(Bs6472Place::Residential, true).unwrap();
        assert_eq!((day, night), ([0.2, 0.4, 0.8, 1.6], [0.1, 0.2, 0.4, 0.8]));
        let (office, s) = bs6472_ranges(Bs6472Place::Office, false).unwrap();
        assert_eq!(office, [0.4, 0.8, 1.6, 3.2]);
        assert!(s.row.contains("day ranges × 2"));
        assert_eq!(bs6472_ranges(Bs6472Place::Workshop, false).unwrap().0, [0.8, 1.6, 3.2, 6.4]);
        assert!(bs6472_ranges(Bs6472Place::Office, true).is_none() && bs6472_ranges(Bs6472Place::Workshop, true).is_none());
    }

    #[test]
    fn every_limit_has_one_key_and_the_functions_give_the_listed_values() {
        let all = limits();
        let mut keys: Vec<&str> = all.iter().map(|l| l.key.as_str()).collect();
        keys.sort();
        let n = keys.len();
        keys.dedup();
        assert_eq!(keys.len(), n, "duplicate keys");
        let get = |k: &str| all.iter().find(|l| l.key == k).unwrap_or_else(|| panic!("{k}")).value;
        assert_eq!(get("din_4150_2/table_1/row_3_mixed/night/a_u"), din_table1(DinArea::Mixed).0 .1.au);
        assert_eq!(get("fta_2018/table_6_3/category_3/occasional/noise_dba"), fta_limits(FtaCategory::Category3, FtaEvents::Occasional).0 .1.unwrap());
        assert_eq!(get("iso_2631_2/multiplying_factors/residential_night"), iso2631_factor(Bs6472Place::Residential, true).0);
    }
}
