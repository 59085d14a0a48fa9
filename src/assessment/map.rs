//! The map's metrics (issue 12; arrows of issue 26): what a map of `crate::ground::map` needs of
//! the assessment, here where both are visible. [`MapMetric`] evaluates an assessment metric on each
//! grid point's receiver time history (the ground's map calls it through
//! [`crate::ground::map::PointMetric`]); [`DistanceCurves`] gives the level and metric against
//! distance with the FTA 2018 base curves beside them.

use super::fta_general::{BaseCurve, FtaCurve};
use crate::error::{ChainError, FieldError};
use crate::ground::map::{MapGrid, MetricCriterion, MetricGrid, PointMetric, VibrationMap};
use crate::ground::map_plain_line::PointExcess;
use crate::ground::footprint::FootprintAverage;
use crate::ground::TimeHistory;
use std::sync::Arc;
use crate::scenario::{ReceiverSide, Scenario};
use serde::{Deserialize, Serialize};

/// An assessment metric (a key of [`super::METRICS`]) to map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapMetric {
    key: &'static str,
    name: &'static str,
    unit: &'static str,
    standard: &'static str,
    /// The other metrics of its family ([`FAMILIES`]), evaluated beside it.
    siblings: Vec<MapMetric>,
}

/// Metrics computed from the same signals of a record (the keys of [`super::METRICS`]): L_V and L_A
/// from the 1 s running RMS velocity; MTVV and its base-curve multiple from the Wm-weighted running
/// RMS; the VDVs from the Wb-weighted VDV; KB_Fmax and KB_FTr from KB_F(t). A map of one carries the
/// others of its family (`VibrationMap::metric_siblings`): switching between them needs no new map.
pub const FAMILIES: [&[&str]; 5] = [
    &["fta_lv_max_vdb", "fta_ground_borne_noise_dba"],
    &["iso2631_mtvv_m_per_s2", "iso2631_base_curve_multiple"],
    &["bs6472_vdv_passage_m_per_s175", "bs6472_vdv_day_m_per_s175", "bs6472_vdv_night_m_per_s175"],
    &["din4150_kb_fmax", "din4150_kb_ftr_day", "din4150_kb_ftr_night"],
    &["ppv_mm_per_s"],
];

/// The other metrics of `key`'s family (none for an unknown key).
pub fn siblings(key: &str) -> impl Iterator<Item = &'static str> + '_ {
    FAMILIES.iter().filter(move |f| f.contains(&key)).flat_map(|f| f.iter().copied()).filter(move |k| *k != key)
}

impl MapMetric {
    /// The metric with this key, or the refusal naming the keys a map accepts (`map.metric: …`).
    pub fn new(key: &str) -> Result<Self, FieldError> {
        let one = |key: &str| super::METRICS.iter().find(|m| m.0 == key).map(|&(key, _, name, unit, standard)| Self { key, name, unit, standard, siblings: vec![] });
        match one(key) {
            Some(m) => Ok(Self { siblings: siblings(m.key).filter_map(one).collect(), ..m }),
            None => {
                let keys: Vec<&str> = super::METRICS.iter().map(|m| m.0).collect();
                Err(FieldError::new("map.metric", format!("no metric '{key}'; one of {}", keys.join(", "))))
            }
        }
    }
}

/// A map request's refusals, every one (`map…: reason`): the grid's and an unknown metric's; the
/// metric to map when there are none.
pub fn check_request(grid: &MapGrid, metric: Option<&str>) -> Result<Option<MapMetric>, ChainError> {
    let mut problems = grid.validate();
    let metric = metric.map(MapMetric::new).transpose().unwrap_or_else(|e| {
        problems.push(e);
        None
    });
    if problems.is_empty() {
        Ok(metric)
    } else {
        Err(ChainError::Invalid(problems))
    }
}

impl MapMetric {
    fn one_grid(&self) -> MetricGrid {
        MetricGrid { key: self.key.into(), name: self.name.into(), unit: self.unit.into(), standard: self.standard.into(), ..Default::default() }
    }
}

impl PointMetric for MapMetric {
    /// The metric's grid first, then its siblings'.
    fn grids(&self) -> Vec<MetricGrid> {
        std::iter::once(self).chain(&self.siblings).map(Self::one_grid).collect()
    }

    /// As a single run: [`super::metric_value`] alone where no criterion is asked for (the
    /// siblings' signals are the metric's, computed once), the whole [`super::assess`] where it is
    /// (the strictest criterion is the lowest limit on the metric). With `receiver.building`, the
    /// point's history goes through the building first: the metric "as if this building stood here".
    fn evaluate(&self, h: &TimeHistory, at: &Scenario, criterion: bool, average: Option<&Arc<FootprintAverage>>) -> Result<Vec<(f64, Option<MetricCriterion>)>, String> {
        let floor = crate::building::floor_history_at(at, h, average);
        let h = floor.as_ref().unwrap_or(h);
        let keys = std::iter::once(self).chain(&self.siblings).map(|m| m.key);
        if !criterion {
            let values = super::metric_values(h, &at.assessment, keys)?;
            return Ok(values.into_iter().map(|v| (v, None)).collect());
        }
        let a = super::assess(h, &at.assessment)?;
        keys.map(|key| {
            let value = a.value(key).ok_or("the assessment has no such metric")?;
            let criterion = a
                .criteria
                .iter()
                .filter(|c| c.metric == key)
                .min_by(|a, b| a.limit.total_cmp(&b.limit))
                .map(|c| MetricCriterion { standard: c.standard.clone(), check: c.check.clone(), limit: c.limit, unit: c.unit.clone() });
            Ok((value, criterion))
        })
        .collect()
    }

    /// As a single run's `plain_line.metrics` ([`super::plain_line::excess_table`]): the record's
    /// parts, each metric on each (through the building as in `evaluate`), the excess over `both`.
    fn excess(&self, h: &TimeHistory, at: &Scenario, both: &[f64], average: Option<&Arc<FootprintAverage>>) -> Result<Vec<PointExcess>, String> {
        let (crossing, plain) = super::plain_line::parts(h).ok_or("the record has no plain-line part")?;
        let values = |h: &TimeHistory| -> Result<Vec<f64>, String> { Ok(self.evaluate(h, at, false, average)?.into_iter().map(|v| v.0).collect()) };
        let (c, p) = (values(&crossing)?, values(&plain)?);
        let units = std::iter::once(self).chain(&self.siblings).map(|m| m.unit);
        Ok(units
            .zip(c.into_iter().zip(p))
            .zip(both)
            .map(|((unit, (c, p)), &b)| PointExcess { crossing_only: c, plain_line: p, excess_db: super::plain_line::excess_db(unit, b, p) })
            .collect())
    }
}

/// Level against distance on one side of the track along the receiver line x = x_r.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DistanceCurve {
    /// `crossing_rail` or `plain_rail`.
    pub side: ReceiverSide,
    /// Distances from the track centre line [m], increasing.
    pub distance_m: Vec<f64>,
    /// Overall level [dB] per distance.
    pub overall_db: Vec<f64>,
    /// Band levels [dB], `[distance][band]`.
    pub band_db: Vec<Vec<f64>>,
    /// The map's metric per distance [its unit] (empty without one).
    #[serde(default)]
    pub metric: Vec<f64>,
    /// Where the metric's criterion is first met [m] (`null` when not within the grid or without a
    /// criterion).
    #[serde(default)]
    pub metric_first_met_m: Option<f64>,
    /// The field's reference: the FTA 2018 general-assessment base curves at the train's speed with
    /// the special-trackwork adjustment for the crossing, L_V [VdB] per distance.
    #[serde(default)]
    pub fta_base_curves: Vec<FtaCurve>,
}

impl DistanceCurve {
    /// The distance [m] beyond which every level of `levels` (one per distance) is at or below
    /// `limit` [dB], log-linear interpolation between the last grid distance above the limit and
    /// the next; the nearest distance when all are at or below; `None` when the farthest is above.
    /// A level that is not known (NaN) counts as above, and the distance is the next grid one.
    pub fn first_met(&self, levels: &[f64], limit: f64) -> Option<f64> {
        let n = levels.len().min(self.distance_m.len());
        let last_above = (0..n).rev().find(|&i| !(levels[i] <= limit));
        match last_above {
            None => self.distance_m.first().copied(),
            Some(i) if i + 1 >= n => None,
            Some(i) if levels[i].is_nan() => Some(self.distance_m[i + 1]),
            Some(i) => {
                let (d0, d1, l0, l1) = (self.distance_m[i], self.distance_m[i + 1], levels[i], levels[i + 1]);
                let u = ((l0 - limit) / (l0 - l1)).clamp(0.0, 1.0);
                Some((d0.ln() + u * (d1.ln() - d0.ln())).exp())
            }
        }
    }
}

/// The distance curves of a map: level, band levels and metric against distance, with the FTA base
/// curves beside them.
pub trait DistanceCurves {
    /// The distance curves of both sides along the scenario receiver's line x = x_r (crossing-rail
    /// side first).
    fn distance_curves(&self) -> Vec<DistanceCurve>;
}

impl DistanceCurves for VibrationMap {
    fn distance_curves(&self) -> Vec<DistanceCurve> {
        let ix = self.receiver_index.1;
        [ReceiverSide::CrossingRail, ReceiverSide::PlainRail]
            .into_iter()
            .filter_map(|side| {
                let mut rows: Vec<usize> = (0..self.y_m.len()).filter(|&iy| ReceiverSide::of(self.y_m[iy]) == side).collect();
                rows.sort_by(|&a, &b| self.y_m[a].abs().total_cmp(&self.y_m[b].abs()));
                (!rows.is_empty()).then(|| {
                    let metric: Vec<f64> = self.metric.as_ref().map(|m| rows.iter().map(|&iy| m.values[iy][ix]).collect()).unwrap_or_default();
                    let mut c = DistanceCurve {
                        side,
                        distance_m: rows.iter().map(|&iy| self.y_m[iy].abs()).collect(),
                        overall_db: rows.iter().map(|&iy| self.levels_db[iy][ix]).collect(),
                        band_db: rows.iter().map(|&iy| self.band_levels_db[iy][ix].clone()).collect(),
                        metric,
                        metric_first_met_m: None,
                        fta_base_curves: vec![],
                    };
                    if self.speed_km_per_h > 0.0 {
                        let x_line = self.x_m.get(ix).copied().unwrap_or(0.0);
                        c.fta_base_curves = BaseCurve::ALL.into_iter().map(|b| FtaCurve::along(b, &c.distance_m, x_line, self.speed_km_per_h)).collect();
                    }
                    c.metric_first_met_m = self.metric.as_ref().and_then(|m| c.first_met(&c.metric, m.criterion.as_ref()?.limit));
                    c
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::Chain;
    use crate::ground::map::point_scenario;

    /// The metric grid at a point is the single run's assessment there, for every metric, on both
    /// sides and off the receiver line: exactly on a grid at the receiver's distance only (the single
    /// run's transfer functions: the same synthesis and assessment), within 0.06 dB on the span
    /// 4–100 m (its wavenumber grids; PPV, a peak, differs most: 0.043 dB); an unknown key is
    /// refused naming the valid ones.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn metric_grid_points_equal_single_runs_assessment() {
        let s = Scenario::default();
        let mut chain = Chain::default();
        let points = [(0.0, 16.0), (0.0, -16.0), (-20.0, 16.0), (-20.0, -16.0)];
        let singles: Vec<_> = points.iter().map(|&(x, y)| chain.run(&point_scenario(&s, x, y), &mut |_| {}).unwrap().assessment.unwrap()).collect();
        // The error in dB (20 log10 of the ratio for the metrics that are not levels).
        // (KB_FTr is 0 where every cycle maximum is below DIN's 0.1 mm/s floor.)
        let db = crate::assessment::metric_error_db;
        for (span, tolerance_db) in [(vec![-16.0, 16.0], 1e-9), (vec![-16.0, 4.0, 100.0], 0.06)] {
            let grid = MapGrid::with_receiver(vec![-20.0, 0.0], span, &s);
            let mut worst = (0.0f64, "");
            for &(key, ..) in crate::assessment::METRICS.iter() {
                let (_, map) = chain.run_map_metric(&s, &grid, Some(key), &mut |_| {}).unwrap();
                let m = map.metric.as_ref().unwrap();
                assert_eq!((m.key.as_str(), m.values.len(), m.values[0].len()), (key, grid.y_m.len(), grid.x_m.len()));
                for (&(x, y), a) in points.iter().zip(&singles) {
                    let (iy, ix) = grid.nearest(x, y);
                    let (got, want) = (m.values[iy][ix], a.value(key).unwrap());
                    let e = db(&m.unit, got, want);
                    if e > worst.0 {
                        worst = (e, key);
                    }
                    assert!(e < tolerance_db, "{key} at ({x}, {y}): map {got} vs single {want} ({e} dB)");
                }
                // The criterion at the receiver is the single run's strictest on this metric.
                let strictest = singles[0].criteria.iter().filter(|c| c.metric == key).map(|c| c.limit).fold(f64::INFINITY, f64::min);
                // (PPV's limit follows the frequency of its peak, which moves with the record.)
                let limit = m.criterion.as_ref().map_or(f64::INFINITY, |c| c.limit);
                assert!(limit == strictest || db("", limit, strictest) < tolerance_db, "{key}: criterion {limit} vs {strictest}");
                assert!(map.distance_curves().iter().all(|c| c.metric.len() == c.distance_m.len()));
            }
            eprintln!("span {:?}: worst {} dB ({})", grid.y_m, worst.0, worst.1);
        }
        let grid = MapGrid::with_receiver(vec![0.0], vec![16.0], &s);
        let e = chain.run_map_metric(&s, &grid, Some("vdb"), &mut |_| {}).unwrap_err().to_string();
        assert!(e.contains("map.metric") && e.contains("fta_lv_max_vdb") && e.contains("ppv_mm_per_s"), "{e}");
        // The plain map has none.
        assert!(chain.run_map(&s, &grid, &mut |_| {}).unwrap().1.metric.is_none());
    }

    /// With a building by the physical method every point takes its own footprint average, so the
    /// map's indoor metric is the single run's with the receiver there, on both sides and off the
    /// receiver line (the footprint centred at x = −20 m): within 3e-4 dB on a grid at the receiver's
    /// distance (the single run's transfer functions; achieved 2.3e-4 dB: the map point's record has
    /// no room for the floor's ringing), within 0.16 dB on the span 4–100 m (its wavenumber grids;
    /// achieved 0.149 dB, on the plain-rail side); before, a point took the plane wave's sinc and
    /// lay 7–15 dB below.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn physical_building_points_take_their_own_footprint_average() {
        let mut s = Scenario::default();
        let mut b = crate::building::presets::BUILDING_PRESETS.iter().find(|p| p.key == "apartment_block_concrete").map(|p| (p.building)()).unwrap();
        b.method = crate::scenario::BuildingMethod::Physical;
        s.receiver.building = Some(b);
        let mut chain = Chain::default();
        let points = [(0.0, 16.0), (0.0, -16.0), (-20.0, 16.0), (-20.0, -16.0)];
        let singles: Vec<_> = points.iter().map(|&(x, y)| chain.run(&point_scenario(&s, x, y), &mut |_| {}).unwrap().assessment.unwrap()).collect();
        for (span, tolerance_db) in [(vec![-16.0, 16.0], 3e-4), (vec![-16.0, 4.0, 100.0], 0.16)] {
            let grid = MapGrid::with_receiver(vec![-20.0, 0.0], span, &s);
            let mut worst = 0.0f64;
            for key in ["fta_lv_max_vdb", "din4150_kb_fmax"] {
                let (run, map) = chain.run_map_metric(&s, &grid, Some(key), &mut |_| {}).unwrap();
                assert!(run.warnings.iter().all(|w| w.stage != "map"), "{:?}", run.warnings);
                let m = map.metric.as_ref().unwrap();
                for (&(x, y), a) in points.iter().zip(&singles) {
                    let (iy, ix) = grid.nearest(x, y);
                    let (got, want) = (m.values[iy][ix], a.value(key).unwrap());
                    let e = crate::assessment::metric_error_db(&m.unit, got, want);
                    worst = worst.max(e);
                    assert!(e < tolerance_db, "{key} at ({x}, {y}): map {got} vs single {want} ({e} dB)");
                }
            }
            eprintln!("span {:?}: worst {worst} dB", grid.y_m);
        }
    }

    /// A map of one metric carries its family's others (FAMILIES covers every metric once), equal
    /// bit for bit to the maps asked for them, criterion included; `showing` swaps them in.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn a_metric_map_carries_its_siblings_equal_to_their_own_maps() {
        let mut all: Vec<&str> = FAMILIES.iter().flat_map(|f| f.iter().copied()).collect();
        all.sort_unstable();
        let mut keys: Vec<&str> = crate::assessment::METRICS.iter().map(|m| m.0).collect();
        keys.sort_unstable();
        assert_eq!(all, keys, "every metric in exactly one family");
        let s = Scenario::default();
        let mut chain = Chain::default();
        let grid = MapGrid::with_receiver(vec![-20.0, 0.0], vec![-30.0, 8.0, 16.0], &s);
        for family in [&["fta_lv_max_vdb", "fta_ground_borne_noise_dba"][..], FAMILIES[3]] {
            let (_, map) = chain.run_map_metric(&s, &grid, Some(family[0]), &mut |_| {}).unwrap();
            assert_eq!(map.metric_siblings.iter().map(|g| g.key.as_str()).collect::<Vec<_>>(), family[1..]);
            for &key in &family[1..] {
                let (_, own) = chain.run_map_metric(&s, &grid, Some(key), &mut |_| {}).unwrap();
                let swapped = map.showing(key).unwrap();
                assert_eq!(swapped.metric, own.metric, "{key}");
                assert_eq!(swapped.showing(family[0]).unwrap().metric, map.metric);
            }
            assert!(map.showing("ppv_mm_per_s").is_none());
        }
        assert!(chain.run_map(&s, &grid, &mut |_| {}).unwrap().1.metric_siblings.is_empty());
    }

    #[test]
    fn first_met_interpolates_between_the_grid_distances() {
        let c = DistanceCurve { distance_m: vec![10.0, 20.0, 40.0], overall_db: vec![80.0, 70.0, 60.0], ..Default::default() };
        let d = c.first_met(&c.overall_db, 65.0).unwrap();
        assert!((d - (20.0f64 * 40.0).sqrt()).abs() < 1e-9, "{d}");
        assert_eq!(c.first_met(&c.overall_db, 90.0), Some(10.0));
        assert_eq!(c.first_met(&c.overall_db, 50.0), None);
        // A level that rises again beyond the first crossing: the last crossing counts.
        assert!(c.first_met(&[80.0, 60.0, 70.0], 65.0).is_none());
        // An unknown level is not taken as met.
        assert_eq!(c.first_met(&[80.0, f64::NAN, 60.0], 65.0), Some(40.0));
        assert_eq!(c.first_met(&[60.0, 60.0, f64::NAN], 65.0), None);
    }

    #[test]
    fn a_request_names_every_refusal_and_resolves_a_known_metric() {
        let s = Scenario::default();
        let grid = MapGrid::with_receiver(vec![0.0], vec![16.0], &s);
        assert_eq!(check_request(&grid, None).unwrap(), None);
        let m = check_request(&grid, Some("ppv_mm_per_s")).unwrap().unwrap();
        let g = m.grids().remove(0);
        assert_eq!((g.key.as_str(), g.unit.as_str()), ("ppv_mm_per_s", "mm/s"));
        assert!(g.values.is_empty() && g.criterion.is_none());
        let bad = MapGrid { x_m: vec![500.0], y_m: vec![1.0] };
        let e = check_request(&bad, Some("vdb")).unwrap_err().to_string();
        assert!(e.contains("map.x: 500 m") && e.contains("map.y:") && e.contains("map.metric: no metric 'vdb'"), "{e}");
    }
}
