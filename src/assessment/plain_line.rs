//! The assessment on the crossing alone, the plain line alone and both (issue 25 item 2): the
//! receiver record's parts recombined — crossing alone v_qs + v_dyn (bit for bit the record of the
//! run without roughness), plain line alone v_qs + v_pl, both the whole record — and each metric of
//! [`super::METRICS`] on each, with the crossing's excess over plain line.

use super::weighting::Responses;
use super::{is_level_unit, metric_values_with, Assessment, METRICS};
use crate::ground::plain_line::MetricExcess;
use crate::ground::TimeHistory;
use crate::scenario::{AssessmentInputs, Scenario};

/// The records of the crossing alone and of the plain line alone from a record with a plain-line
/// part; `None` without one.
pub fn parts(h: &TimeHistory) -> Option<(TimeHistory, TimeHistory)> {
    let (qs, dynamic, pl) = (&h.quasi_static_m_per_s, &h.dynamic_m_per_s, &h.plain_line_m_per_s);
    if pl.len() != qs.len() || qs.is_empty() {
        return None;
    }
    let with = |x: &[f64]| TimeHistory {
        t_s: h.t_s.clone(),
        velocity_m_per_s: if x.is_empty() { qs.clone() } else { qs.iter().zip(x).map(|(a, b)| a + b).collect() },
        band_limits_hz: h.band_limits_hz,
        ..Default::default()
    };
    Some((with(dynamic), with(pl)))
}

/// The crossing's excess over plain line [dB] for a metric in `unit`: a level's difference, else
/// 20 log10 of the ratio (the metrics are amplitudes); `None` when the plain line's value is 0.
pub fn excess_db(unit: &str, both: f64, plain: f64) -> Option<f64> {
    if is_level_unit(unit) {
        Some(both - plain)
    } else {
        (plain > 0.0 && both >= 0.0).then(|| 20.0 * (both / plain).log10())
    }
}

/// Every metric on the crossing alone, the plain line alone and both (`both`: the whole record's
/// free-field assessment), or why not; the parts are weighted with `responses` (those of the
/// whole record's assessment: the parts have its length and step).
pub fn excess_table(h: &TimeHistory, both: &Assessment, inputs: &AssessmentInputs, responses: &Responses) -> Result<Vec<MetricExcess>, String> {
    Ok(excess_rows(both, part_values(h, inputs, responses)?))
}

/// Every metric of [`super::METRICS`] on the crossing alone and on the plain line alone (the two
/// records weighted in parallel where there are threads), or why not.
pub fn part_values(h: &TimeHistory, inputs: &AssessmentInputs, responses: &Responses) -> Result<(Vec<f64>, Vec<f64>), String> {
    let (crossing, plain) = parts(h).ok_or("the record has no plain-line part")?;
    let keys = METRICS.map(|m| m.0);
    let (c, p) = crate::parallel::join(|| metric_values_with(&crossing, inputs, keys, responses), || metric_values_with(&plain, inputs, keys, responses));
    Ok((c?, p?))
}

/// [`excess_table`]'s rows from the parts' values ([`part_values`]) and the whole record's assessment.
pub fn excess_rows(both: &Assessment, (c, p): (Vec<f64>, Vec<f64>)) -> Vec<MetricExcess> {
    rows(METRICS.iter().map(|m| both.value(m.0).unwrap_or(f64::NAN)).collect(), c, p)
}

/// One row per metric of [`super::METRICS`] from its values on both, the crossing alone and the
/// plain line alone, with the excess.
fn rows(b: Vec<f64>, c: Vec<f64>, p: Vec<f64>) -> Vec<MetricExcess> {
    METRICS
        .iter()
        .zip(b.into_iter().zip(c.into_iter().zip(p)))
        .map(|(m, (b, (c, p)))| MetricExcess { key: m.0.into(), unit: m.3.into(), crossing_only: c, plain_line: p, both: b, excess_db: excess_db(m.3, b, p) })
        .collect()
}

/// [`excess_table`] indoors, with `s.receiver.building`: the record and each part through the
/// building as a map's point goes (`building::floor_history_at`), every metric on each floor
/// record, so that a single run's indoor table is the map's at the receiver; `None` without a
/// building. `responses` serve records of the floor's length and step.
pub fn excess_table_indoors(h: &TimeHistory, s: &Scenario, responses: &Responses, average: Option<&std::sync::Arc<crate::ground::footprint::FootprintAverage>>) -> Option<Result<Vec<MetricExcess>, String>> {
    s.receiver.building.as_ref()?;
    let table = || -> Result<Vec<MetricExcess>, String> {
        let (crossing, plain) = parts(h).ok_or("the record has no plain-line part")?;
        let floor = |r: &TimeHistory| crate::building::floor_history_at(s, r, average).ok_or_else(|| "no floor record from the building".to_string());
        let keys = METRICS.map(|m| m.0);
        let b = metric_values_with(&floor(h)?, &s.assessment, keys, responses)?;
        let c = metric_values_with(&floor(&crossing)?, &s.assessment, keys, responses)?;
        let p = metric_values_with(&floor(&plain)?, &s.assessment, keys, responses)?;
        Ok(rows(b, c, p))
    };
    Some(table())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_excess_is_a_difference_of_levels_and_a_ratio_of_amplitudes_in_db() {
        assert_eq!(excess_db("VdB re 1 µin/s", 80.0, 74.5), Some(5.5));
        assert!((excess_db("mm/s", 2.0, 1.0).unwrap() - 6.0206).abs() < 1e-4);
        assert_eq!(excess_db("mm/s", 0.0, 0.0), None);
    }

    /// Parts recombine from the record's own parts; a record without a plain-line part has none.
    #[test]
    fn parts_recombine_the_record() {
        let n = 8;
        let h = TimeHistory {
            t_s: (0..n).map(|i| i as f64).collect(),
            quasi_static_m_per_s: vec![1.0; n],
            dynamic_m_per_s: vec![2.0; n],
            plain_line_m_per_s: vec![4.0; n],
            velocity_m_per_s: vec![7.0; n],
            ..Default::default()
        };
        let (c, p) = parts(&h).unwrap();
        assert_eq!((c.velocity_m_per_s[3], p.velocity_m_per_s[3]), (3.0, 5.0));
        assert!(parts(&TimeHistory { plain_line_m_per_s: Vec::new(), ..h }).is_none());
    }
}
