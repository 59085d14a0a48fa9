//! The verdict summary at the top of the results, in words: one line per chosen standard with its
//! deciding check, the value against its limit and the margin in one unit per standard (dB for
//! the level criteria of FTA, per cent of the limit for the others). Plain Rust, tested natively;
//! the view only draws [`summary`].

use super::fields::format_number;
use crate::assessment::{metric_symbol, Assessment, Criterion};

/// A criterion's state as a resident reads it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    Met,
    NotMet,
    /// BS 6472-1 gives ranges of the probability of adverse comment, not a pass or fail.
    InRange,
    NotApplicable,
}

impl State {
    pub fn label(self) -> &'static str {
        match self {
            State::Met => "met",
            State::NotMet => "not met",
            State::InRange => "in the range",
            State::NotApplicable => "not applicable",
        }
    }

    /// CSS class and test id.
    pub fn key(self) -> &'static str {
        match self {
            State::Met => "met",
            State::NotMet => "not-met",
            State::InRange => "range",
            State::NotApplicable => "na",
        }
    }
}

/// The state of one criterion.
pub fn state(c: &Criterion) -> State {
    match (c.applicable, c.met, c.standard == "BS 6472-1") {
        (false, _, _) => State::NotApplicable,
        (true, _, true) => State::InRange,
        (true, true, false) => State::Met,
        (true, false, false) => State::NotMet,
    }
}

/// Five significant digits, through the app's number format.
pub fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format_number(v);
    }
    let digits = (4 - v.abs().log10().floor() as i32).max(0);
    let p = 10f64.powi(digits);
    format_number((v * p).round() / p)
}

/// Three significant digits, levels (dB) to one decimal: a summary line's numbers.
fn brief(v: f64, unit: &str) -> String {
    if unit.contains("dB") {
        return round(v, 1);
    }
    if v == 0.0 || !v.is_finite() {
        return format_number(v);
    }
    round(v, (2 - v.abs().log10().floor() as i32).max(0))
}

/// A value with its unit; "×" (a multiple) follows the number.
fn with_unit(v: f64, unit: &str) -> String {
    if unit == "×" {
        format!("{}×", brief(v, unit))
    } else {
        format!("{} {unit}", brief(v, unit))
    }
}

/// Rounded to `digits` decimals.
fn round(v: f64, digits: i32) -> String {
    let p = 10f64.powi(digits);
    format_number((v * p).round() / p)
}

/// The margin in words: dB criteria as a level difference, the others as per cent of the limit.
pub fn margin(c: &Criterion) -> String {
    if !c.applicable {
        return "—".into();
    }
    if c.margin_unit == "dB" {
        let d = c.limit - c.value;
        return match d {
            d if d > 0.0 => format!("{} dB below the limit", round(d, 1)),
            d if d < 0.0 => format!("{} dB above the limit", round(-d, 1)),
            _ => "at the limit".into(),
        };
    }
    if !(c.limit > 0.0) {
        return "—".into();
    }
    format!("{} % of the limit", round(100.0 * c.value / c.limit, 0))
}

/// How far below its limit (positive) or above it (negative) a criterion is, in dB whatever its
/// unit, so that the checks of one standard can be ranked; the least margin decides.
fn margin_db(c: &Criterion) -> f64 {
    if c.margin_unit == "dB" {
        c.limit - c.value
    } else if c.value > 0.0 && c.limit > 0.0 {
        20.0 * (c.limit / c.value).log10()
    } else {
        f64::INFINITY
    }
}

/// One line of the summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    pub standard: String,
    pub state: State,
    /// The deciding check, e.g. "ground-borne vibration, frequent events".
    pub check: String,
    /// "L_V 73.8 VdB re 1 µin/s against 72 VdB re 1 µin/s".
    pub value: String,
    pub margin: String,
    /// The deciding check's sentence.
    pub verdict: String,
    /// How many checks of this standard there are ("1 of 2 checks not met").
    pub count: String,
    /// Index in `Assessment.criteria` of the deciding check (the row the line links to).
    pub row: usize,
}

/// One line per standard, in the assessment's order: the deciding check is the first not met,
/// else the one with the least margin among those that apply, else the first.
pub fn summary(a: &Assessment) -> Vec<Line> {
    let mut standards: Vec<&str> = vec![];
    for c in &a.criteria {
        if !standards.contains(&c.standard.as_str()) {
            standards.push(&c.standard);
        }
    }
    standards
        .into_iter()
        .map(|s| {
            let rows: Vec<(usize, &Criterion)> = a.criteria.iter().enumerate().filter(|(_, c)| c.standard == s).collect();
            let applying: Vec<&(usize, &Criterion)> = rows.iter().filter(|(_, c)| c.applicable).collect();
            let failing = applying.iter().filter(|(_, c)| !c.met).count();
            let deciding = applying
                .iter()
                .min_by(|x, y| (x.1.met, margin_db(x.1)).partial_cmp(&(y.1.met, margin_db(y.1))).unwrap_or(std::cmp::Ordering::Equal))
                .map(|x| **x)
                .unwrap_or(rows[0]);
            let (row, c) = deciding;
            let symbol = metric_symbol(&c.metric).unwrap_or(&c.metric);
            let value = if c.applicable {
                format!("{symbol} {} against {}", with_unit(c.value, &c.unit), with_unit(c.limit, &c.unit))
            } else {
                String::new()
            };
            let n = rows.len();
            let count = match (n, failing, applying.len()) {
                (1, _, _) => String::new(),
                (_, 0, k) if k == n => format!("{n} checks, all met"),
                (_, 0, k) => format!("{n} checks, {k} apply"),
                (_, f, _) => format!("{f} of {n} checks not met"),
            };
            let count = if s == "BS 6472-1" && n > 1 { format!("{n} periods; the higher shown") } else { count };
            Line {
                standard: s.to_string(),
                state: state(c),
                check: c.check.clone(),
                value,
                margin: margin(c),
                verdict: c.verdict.clone(),
                count,
                row,
            }
        })
        .collect()
}

/// The verdicts are the building's indoor ones (the results' `assessment_at` says "indoors (…)").
pub fn is_indoors(r: &crate::results::Results) -> bool {
    r.assessment_at.starts_with("indoors")
}

/// Where the verdicts are evaluated: the results' `assessment_at` ("indoors (…)" with a building),
/// and the ground surface's time history without one.
pub fn evaluated_at(r: &crate::results::Results) -> String {
    if is_indoors(r) {
        r.assessment_at.clone()
    } else {
        "free field (ground surface)".to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn crit(standard: &str, metric: &str, value: f64, limit: f64, db: bool, applicable: bool) -> Criterion {
        Criterion {
            standard: standard.into(),
            check: format!("{metric} check"),
            metric: metric.into(),
            value,
            limit,
            unit: if db { "VdB re 1 µin/s" } else { "mm/s" }.into(),
            met: value <= limit,
            applicable,
            verdict: "words".into(),
            margin: Some(if db { limit - value } else { limit / value }),
            margin_unit: if db { "dB" } else { "ratio" }.into(),
            source: String::new(),
            source_confirmed: true,
        }
    }

    #[test]
    fn margins_read_in_one_unit_per_standard() {
        assert_eq!(margin(&crit("FTA 2018", "fta_lv_max_vdb", 73.78, 72.0, true, true)), "1.8 dB above the limit");
        assert_eq!(margin(&crit("FTA 2018", "fta_lv_max_vdb", 70.0, 72.0, true, true)), "2 dB below the limit");
        // 0.168 / 0.15 = 112 %; a ratio margin never reads as "limit ÷ value".
        assert_eq!(margin(&crit("DIN 4150-2", "din4150_kb_fmax", 0.168, 0.15, false, true)), "112 % of the limit");
        assert_eq!(margin(&crit("DIN 4150-2", "din4150_kb_fmax", 0.168, 0.1, false, false)), "—");
    }

    #[test]
    fn the_least_margin_decides_and_a_period_without_passages_is_not_applicable() {
        let a = Assessment {
            criteria: vec![
                crit("DIN 4150-2", "din4150_kb_ftr_day", 0.038, 0.07, false, true),
                crit("DIN 4150-2", "din4150_kb_fmax", 0.168, 0.1, false, false),
                crit("FTA 2018", "fta_lv_max_vdb", 73.8, 72.0, true, true),
                crit("FTA 2018", "fta_ground_borne_noise_dba", 30.0, 35.0, true, true),
                crit("DIN 4150-3", "ppv_mm_per_s", 0.5, 7.5, false, true),
                crit("DIN 4150-3", "ppv_mm_per_s", 0.5, 5.0, false, true),
            ],
            ..Default::default()
        };
        let s = summary(&a);
        assert_eq!(s.iter().map(|l| l.standard.as_str()).collect::<Vec<_>>(), ["DIN 4150-2", "FTA 2018", "DIN 4150-3"]);
        // DIN: the day applies and is met; the night (no passages) does not apply.
        assert_eq!((s[0].state, s[0].row, s[0].count.as_str()), (State::Met, 0, "2 checks, 1 apply"));
        assert_eq!(s[0].value, "KB_FTr day 0.038 mm/s against 0.07 mm/s");
        assert_eq!(s[1].value, "L_V 73.8 VdB re 1 µin/s against 72 VdB re 1 µin/s");
        assert_eq!(with_unit(0.0408871, "m/s^1.75"), "0.0409 m/s^1.75");
        assert_eq!(with_unit(1.0968, "×"), "1.1×");
        // FTA: the failing vibration check decides over the met noise check.
        assert_eq!((s[1].state, s[1].row, s[1].count.as_str()), (State::NotMet, 2, "1 of 2 checks not met"));
        // PPV: the long-term value (10 % of the limit) is closer than the short-term one (6.7 %).
        assert_eq!((s[2].state, s[2].row, s[2].margin.as_str()), (State::Met, 5, "10 % of the limit"));
        let only_na = Assessment { criteria: vec![crit("DIN 4150-2", "din4150_kb_fmax", 0.1, 0.1, false, false)], ..Default::default() };
        let l = &summary(&only_na)[0];
        assert_eq!((l.state, l.value.as_str(), l.margin.as_str()), (State::NotApplicable, "", "—"));
        assert_eq!(State::InRange, state(&crit("BS 6472-1", "bs6472_vdv_day_m_per_s175", 0.1, 0.4, false, true)));
    }
}
