//! The plain line on a map (issue 25 item 2; docs/model.md "Map" and "Plain-line roughness"): with
//! `excitation.roughness`, every grid point carries the plain line's band levels, the crossing alone,
//! both (= the map's `band_levels_db`, the incoherent sum a single run gives) and the crossing's
//! excess, as a single run with the receiver there gives them ([`super::plain_line`]).
//!
//! What depends on what: the plain line's passage energy is the line integral over the whole track
//! (`LineKernels`), so it depends on the distance |y| and the side only, not on x: its products
//! K_st(Δ) come once per frequency and distance from the map's own distance kernels (the strip
//! integrals the map computes anyway) and its band energies once per distance and side. Only the
//! crossing's part varies with x. With a metric, each point's record gets the plain line's part as
//! a single run's does ([`super::plain_line_history`]), from one along-track power h_b(X) per
//! distance on nodes that reach as far as any record can.

use super::history::{Options, MAX_SAMPLES};
use super::plain_line::{self, band_energies, energy_density, LineKernels, Parts};
use super::plain_line_history::AlongTrackPower;
use super::response::{ContactForces, GroundTransfer, COUPLING_LENGTH};
use super::transfer::{FrequencySolution, ReceiverKernel};
use crate::scenario::{ReceiverSide, Roughness, Scenario};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

type C = Complex64;

/// The plain line on a map's grid (`VibrationMap.plain_line`, present with `excitation.roughness`):
/// levels [dB re the map's `reference_m_per_s`] over the same averaging time as the map's, `[iy][ix]`
/// overall (energy sum of the bands) and `[iy][ix][band]` per band. The combination of both is the
/// map's own `levels_db` / `band_levels_db` (a single run's `ground.total_db`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PlainLineMap {
    /// Plain line only: the quasi-static part and the roughness's dynamic part (a single run's
    /// `plain_line.plain_line_db`).
    pub plain_line_levels_db: Vec<Vec<f64>>,
    /// The crossing without roughness (`plain_line.crossing_only_db`).
    pub crossing_only_levels_db: Vec<Vec<f64>>,
    /// The crossing's excess over plain line, both − plain line [dB], overall.
    pub crossing_excess_db: Vec<Vec<f64>>,
    pub plain_line_band_levels_db: Vec<Vec<Vec<f64>>>,
    pub crossing_only_band_levels_db: Vec<Vec<Vec<f64>>>,
    /// Per band (`plain_line.crossing_excess_db`) [dB].
    pub crossing_excess_band_db: Vec<Vec<Vec<f64>>>,
    /// FTA 2018 Table 6-11's special-trackwork adjustment at each point's distance from the crossing
    /// √(x² + y²) [dB], beside the model's excess.
    pub fta_special_trackwork_db: Vec<Vec<f64>>,
    /// With a metric: the map's metric and its siblings on the crossing alone and the plain line
    /// alone, with the excess (a single run's `plain_line.metrics`), one per `VibrationMap.metric`
    /// grid (the same keys); empty without a metric.
    #[serde(default)]
    pub metrics: Vec<MetricExcessGrid>,
}

/// One metric on the crossing alone and the plain line alone at every point, and the crossing's
/// excess [dB] (both − plain line for a level, 20 log10 of the ratio otherwise); NaN (`null`)
/// where the point has no value.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MetricExcessGrid {
    pub key: String,
    pub unit: String,
    pub crossing_only: Vec<Vec<f64>>,
    pub plain_line: Vec<Vec<f64>>,
    pub excess_db: Vec<Vec<f64>>,
}

/// A metric on the crossing alone and the plain line alone, with the excess (`None` when the plain
/// line's value is 0): what [`super::map::PointMetric::excess`] gives per metric.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointExcess {
    pub crossing_only: f64,
    pub plain_line: f64,
    pub excess_db: Option<f64>,
}

/// What every frequency's share of the plain line needs: the wheelset distances Δ of the products,
/// and with a metric the along-track nodes per distance and which frequencies h_b averages.
pub(super) struct LineSetup {
    deltas: Vec<f64>,
    /// Per distance: the nodes of h_b (empty without a metric).
    nodes: Vec<Vec<f64>>,
    /// Per receiver-grid frequency: does some band's h_b average it?
    member: Vec<bool>,
}

/// One receiver-grid frequency's share: `products[distance][delta]` = [K_11, K_22, K_12] on the
/// crossing-rail side, and at a member frequency |H_1|² + |H_2|² per distance and node.
pub(super) struct FrequencyLine {
    products: Vec<Vec<[C; 3]>>,
    power: Vec<Vec<f64>>,
}

impl LineSetup {
    /// For the map of `s` (with roughness) over `distances`; `metric`: the records need h_b too,
    /// on nodes that reach the farthest wheelset of the longest record a point of `x_m` can have.
    pub(super) fn new(t: &GroundTransfer, s: &Scenario, distances: &[f64], x_m: &[f64], metric: bool) -> Self {
        let offsets = s.vehicle.axle_offsets();
        let deltas = LineKernels::deltas(&offsets, COUPLING_LENGTH);
        let (mut nodes, mut member) = (Vec::new(), vec![false; t.receiver_grid.frequencies().len()]);
        if metric {
            // A record lasts at most MAX_SAMPLES at the lowest sampling rate (history::Options).
            let f_hi = t.bands.last().map_or(0.0, |b| b.upper);
            let longest_s = MAX_SAMPLES as f64 / Options::default().min_sampling_hz.max(4.0 * f_hi);
            let a_max = offsets.iter().copied().fold(0.0, f64::max);
            let x_max = x_m.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let reach = s.speed * longest_s + a_max + x_max + 1.0;
            nodes = distances.iter().map(|&d| AlongTrackPower::nodes(d, reach)).collect();
            for i in AlongTrackPower::band_members(t).into_iter().flatten() {
                member[i] = true;
            }
        }
        Self { deltas, nodes, member }
    }

    /// Frequency `i`'s share from its solution and the map's distance kernels.
    pub(super) fn at_frequency(&self, i: usize, sol: &FrequencySolution, kernels: &[ReceiverKernel]) -> FrequencyLine {
        let products = kernels.iter().map(|k| sol.kernel_line_products(k, &self.deltas)).collect();
        let mut power = Vec::new();
        if self.member.get(i).copied().unwrap_or(false) {
            let mut h = Vec::new();
            for (k, nodes) in kernels.iter().zip(&self.nodes) {
                sol.receiver_field(std::slice::from_ref(k), nodes, &mut h);
                power.push(h.iter().map(|x| x[0].0.norm_sqr() + x[0].1.norm_sqr()).collect());
            }
        }
        FrequencyLine { products, power }
    }
}

/// The plain line's part of a map, per distance: its band energies [m²/s] on each side and, with a
/// metric, its along-track power.
pub(super) struct LineField {
    /// `energies[distance]` = [crossing-rail side, plain-rail side].
    energies: Vec<[Vec<f64>; 2]>,
    power: Vec<AlongTrackPower>,
}

/// The plain line's band energies and powers from the frequencies' shares (`lines`, one per
/// receiver-grid frequency in order) and the contact forces per unit roughness.
pub(super) fn line_field(t: &GroundTransfer, s: &Scenario, r: &Roughness, forces: &ContactForces, setup: &LineSetup, lines: &[FrequencyLine]) -> LineField {
    let n = setup.nodes.len().max(lines.first().map_or(0, |l| l.products.len()));
    let energies = (0..n)
        .map(|id| {
            [ReceiverSide::CrossingRail, ReceiverSide::PlainRail].map(|side| {
                let k = lines.iter().map(|l| l.products[id].clone()).collect();
                let kernels = LineKernels::on_side(setup.deltas.clone(), k, side);
                let e = energy_density(t, forces, &kernels, s.speed);
                band_energies(r, &forces.f_hz, &e, &t.bands, s.speed)
            })
        })
        .collect();
    let power = setup
        .nodes
        .iter()
        .enumerate()
        .map(|(id, nodes)| {
            let power = |i: usize, _: &[f64], row: &mut [f64], m: f64| {
                for (r, h) in row.iter_mut().zip(lines[i].power.get(id).map_or(&[][..], Vec::as_slice)) {
                    *r += h / m;
                }
            };
            AlongTrackPower::with_power(t, nodes.clone(), power, |i| plain_line::line_integral_of(&lines[i].products[id][0]))
        })
        .collect();
    LineField { energies, power }
}

impl LineField {
    /// The plain line's band energies at distance `id` on the side of `y`.
    pub(super) fn energies(&self, id: usize, y: f64) -> &[f64] {
        &self.energies[id][usize::from(ReceiverSide::of(y) == ReceiverSide::PlainRail)]
    }

    /// The along-track power at distance `id` (`None` without a metric).
    pub(super) fn power(&self, id: usize) -> Option<&AlongTrackPower> {
        self.power.get(id)
    }
}

/// One point's plain line: its levels and, with a metric, each metric's parts.
pub(super) struct PointPlainLine {
    pub(super) out: plain_line::PlainLineOutput,
    pub(super) metrics: Option<Vec<PointExcess>>,
}

/// The point's levels from its band energies (as a single run's [`plain_line::output`]).
pub(super) fn point(t: &GroundTransfer, parts: Parts, x: f64, y: f64, tavg: f64, vref: f64) -> PointPlainLine {
    PointPlainLine { out: plain_line::output(&t.bands, parts, Vec::new(), x.hypot(y), tavg, vref), metrics: None }
}

/// Collects the points row by row (in the map's order) into a [`PlainLineMap`].
#[derive(Default)]
pub(super) struct Rows {
    map: PlainLineMap,
}

impl Rows {
    /// The metrics' keys and units (the map's metric grids), before the first point.
    pub(super) fn with_metrics(keys: impl IntoIterator<Item = (String, String)>) -> Self {
        let metrics = keys.into_iter().map(|(key, unit)| MetricExcessGrid { key, unit, ..Default::default() }).collect();
        Self { map: PlainLineMap { metrics, ..Default::default() } }
    }

    pub(super) fn start_row(&mut self) {
        let m = &mut self.map;
        for v in [&mut m.plain_line_levels_db, &mut m.crossing_only_levels_db, &mut m.crossing_excess_db, &mut m.fta_special_trackwork_db] {
            v.push(Vec::new());
        }
        for v in [&mut m.plain_line_band_levels_db, &mut m.crossing_only_band_levels_db, &mut m.crossing_excess_band_db] {
            v.push(Vec::new());
        }
        for g in &mut m.metrics {
            for v in [&mut g.crossing_only, &mut g.plain_line, &mut g.excess_db] {
                v.push(Vec::new());
            }
        }
    }

    /// The next point of the current row.
    pub(super) fn point(&mut self, p: PointPlainLine) {
        let m = &mut self.map;
        let sum = |v: &[f64]| crate::signal::energy_sum_db(v);
        let (pl, co) = (sum(&p.out.plain_line_db), sum(&p.out.crossing_only_db));
        let push = |v: &mut Vec<Vec<f64>>, x: f64| {
            if let Some(r) = v.last_mut() {
                r.push(x);
            }
        };
        push(&mut m.plain_line_levels_db, pl);
        push(&mut m.crossing_only_levels_db, co);
        push(&mut m.crossing_excess_db, sum(&p.out.total_db) - pl);
        push(&mut m.fta_special_trackwork_db, p.out.fta_special_trackwork_db);
        let push_bands = |v: &mut Vec<Vec<Vec<f64>>>, x: Vec<f64>| {
            if let Some(r) = v.last_mut() {
                r.push(x);
            }
        };
        push_bands(&mut m.plain_line_band_levels_db, p.out.plain_line_db);
        push_bands(&mut m.crossing_only_band_levels_db, p.out.crossing_only_db);
        push_bands(&mut m.crossing_excess_band_db, p.out.crossing_excess_db);
        for (i, g) in m.metrics.iter_mut().enumerate() {
            let e = p.metrics.as_ref().and_then(|v| v.get(i).copied());
            push(&mut g.crossing_only, e.map_or(f64::NAN, |e| e.crossing_only));
            push(&mut g.plain_line, e.map_or(f64::NAN, |e| e.plain_line));
            push(&mut g.excess_db, e.and_then(|e| e.excess_db).unwrap_or(f64::NAN));
        }
    }

    pub(super) fn finish(self) -> PlainLineMap {
        self.map
    }
}

#[cfg(test)]
mod tests {
    use crate::chain::Chain;
    use crate::ground::map::{point_scenario, MapGrid};
    use crate::scenario::{presets, Scenario};
    use crate::signal::energy_sum_db;

    fn plain_line() -> Scenario {
        presets::find("plain-line-iso3095").unwrap().scenario()
    }

    /// Every grid point's plain line, crossing alone, both and excess (per band and overall) are
    /// what a single run with the receiver there gives: both sides, near and far, x ≠ 0.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn grid_points_carry_the_single_runs_plain_line() {
        let s = plain_line();
        let grid = MapGrid::with_receiver(vec![-20.0, 0.0, 30.0], vec![-40.0, -8.0, 8.0, 40.0], &s);
        let mut chain = Chain::default();
        let (_, map) = chain.run_map(&s, &grid, &mut |_| {}).unwrap();
        let pl = map.plain_line.as_ref().expect("the map's plain line");
        // Worst differences per part (plain line, crossing alone, both): overall and bands within
        // 30 dB of the part's top; the excess overall and per band.
        let (mut overall, mut band, mut excess_worst) = ([0.0f64; 3], [0.0f64; 3], [0.0f64; 2]);
        for (x, y) in [(-20.0, -8.0), (30.0, 8.0), (0.0, -40.0), (30.0, 40.0), (0.0, 16.0)] {
            let single = chain.run(&point_scenario(&s, x, y), &mut |_| {}).unwrap();
            let p = single.plain_line.as_ref().unwrap();
            let (iy, ix) = grid.nearest(x, y);
            assert_eq!((map.x_m[ix], map.y_m[iy]), (x, y));
            let parts = [
                (pl.plain_line_levels_db[iy][ix], &p.plain_line_db, &pl.plain_line_band_levels_db[iy][ix]),
                (pl.crossing_only_levels_db[iy][ix], &p.crossing_only_db, &pl.crossing_only_band_levels_db[iy][ix]),
                (map.levels_db[iy][ix], &p.total_db, &map.band_levels_db[iy][ix]),
            ];
            for (k, (m_overall, single_bands, m_bands)) in parts.into_iter().enumerate() {
                overall[k] = overall[k].max((m_overall - energy_sum_db(single_bands)).abs());
                let top = single_bands.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                for (a, m) in single_bands.iter().zip(m_bands) {
                    if *a > top - 30.0 {
                        band[k] = band[k].max((a - m).abs());
                    }
                }
            }
            let excess = energy_sum_db(&p.total_db) - energy_sum_db(&p.plain_line_db);
            excess_worst[0] = excess_worst[0].max((pl.crossing_excess_db[iy][ix] - excess).abs());
            for (a, m) in p.crossing_excess_db.iter().zip(&pl.crossing_excess_band_db[iy][ix]) {
                excess_worst[1] = excess_worst[1].max((a - m).abs());
            }
            assert_eq!(pl.fta_special_trackwork_db[iy][ix], p.fta_special_trackwork_db);
        }
        eprintln!("plain-line map against single runs: overall {overall:?}, bands {band:?}, excess {excess_worst:?} dB");
        // The crossing alone's part is the map without roughness (below): its agreement with single
        // runs is the map's own; at 8 m on the plain-rail side its bands 10–20 dB under the top
        // differ by up to 0.68 dB.
        assert!(overall[0] < 0.02 && overall[1] < 0.05 && overall[2] < 0.05, "{overall:?}");
        assert!(band[0] < 0.15 && band[1] < 0.7 && band[2] < 0.15, "{band:?}");
        assert!(excess_worst[0] < 0.05 && excess_worst[1] < 0.15, "{excess_worst:?}");
        // The plain line does not depend on x (the line integral covers the whole track), the crossing does.
        let (iy, _) = grid.nearest(0.0, 8.0);
        let row = &pl.plain_line_levels_db[iy];
        assert!(row.iter().all(|l| (l - row[0]).abs() < 1e-9), "{row:?}");
        assert!((pl.crossing_only_levels_db[iy][0] - pl.crossing_only_levels_db[iy][1]).abs() > 0.1);
        // Without roughness there is none, and the crossing alone is that map, at every point.
        let (_, bare) = chain.run_map(&Scenario::default(), &grid, &mut |_| {}).unwrap();
        assert!(bare.plain_line.is_none());
        for (a, b) in bare.band_levels_db.iter().flatten().flatten().zip(pl.crossing_only_band_levels_db.iter().flatten().flatten()) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
    }

    /// A metric on a map with roughness is the single run's assessment of the whole excitation, and
    /// beside it the crossing alone, the plain line alone and the excess (`plain_line.metrics`).
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn a_metric_map_with_roughness_is_the_single_runs_assessment_of_each_part() {
        let s = plain_line();
        let grid = MapGrid::with_receiver(vec![-20.0, 30.0], vec![-32.0, 8.0], &s);
        let mut chain = Chain::default();
        let key = "fta_lv_max_vdb";
        let (_, map) = chain.run_map_metric(&s, &grid, Some(key), &mut |_| {}).unwrap();
        let m = map.metric.as_ref().unwrap();
        let pl = map.plain_line.as_ref().unwrap();
        assert_eq!(pl.metrics.iter().map(|g| g.key.as_str()).collect::<Vec<_>>(), ["fta_lv_max_vdb", "fta_ground_borne_noise_dba"]);
        let e = &pl.metrics[0];
        let mut worst = [0.0f64; 4];
        for (x, y) in [(-20.0, -32.0), (30.0, 8.0), (0.0, 16.0)] {
            let single = chain.run(&point_scenario(&s, x, y), &mut |_| {}).unwrap();
            let row = single.plain_line.as_ref().unwrap().metrics.iter().find(|r| r.key == key).unwrap().clone();
            let (iy, ix) = grid.nearest(x, y);
            let got = [m.values[iy][ix], e.crossing_only[iy][ix], e.plain_line[iy][ix], e.excess_db[iy][ix]];
            let want = [row.both, row.crossing_only, row.plain_line, row.excess_db.unwrap()];
            eprintln!("({x}, {y}): map {got:?} single {want:?}");
            for (w, (a, b)) in worst.iter_mut().zip(got.iter().zip(want)) {
                *w = w.max((a - b).abs());
            }
        }
        eprintln!("worst: both, crossing only, plain line, excess [dB]: {worst:?}");
        assert!(worst.iter().all(|w| *w < 0.1), "{worst:?}");
    }

    /// With `receiver.building` a single run's `plain_line.metrics` are indoors, as the map's at the
    /// receiver (each record through `building::floor_history_at`), and the free field's table is
    /// kept beside them (`metrics_free_field`, that of the run without the building).
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn with_a_building_the_single_runs_excess_is_indoors_as_the_maps() {
        let mut s = plain_line();
        let free = Chain::default().run(&s, &mut |_| {}).unwrap();
        s.receiver.building = Some((crate::building::presets::BUILDING_PRESETS[0].building)());
        let grid = MapGrid::with_receiver(vec![-20.0], vec![-32.0], &s);
        let mut chain = Chain::default();
        let single = chain.run(&s, &mut |_| {}).unwrap();
        let p = single.plain_line.as_ref().unwrap();
        assert_eq!(p.metrics_free_field, free.plain_line.as_ref().unwrap().metrics);
        let indoor = single.assessment.as_ref().unwrap();
        let mut worst = [0.0f64; 5];
        for key in ["fta_lv_max_vdb", "iso2631_mtvv_m_per_s2", "din4150_kb_fmax"] {
            let (_, map) = chain.run_map_metric(&s, &grid, Some(key), &mut |_| {}).unwrap();
            let (m, e) = (map.metric.as_ref().unwrap(), &map.plain_line.as_ref().unwrap().metrics[0]);
            let (iy, ix) = grid.nearest(s.receiver.along_track, s.receiver.side.signed(s.receiver.distance));
            let row = p.metrics.iter().find(|r| r.key == key).unwrap();
            let free_row = p.metrics_free_field.iter().find(|r| r.key == key).unwrap();
            let db = |a: f64, b: f64| crate::assessment::metric_error_db(&row.unit, a, b).abs();
            let got = [m.values[iy][ix], e.crossing_only[iy][ix], e.plain_line[iy][ix]];
            let want = [row.both, row.crossing_only, row.plain_line];
            for (w, (a, b)) in worst.iter_mut().zip(got.iter().zip(want)) {
                *w = w.max(db(*a, b));
            }
            worst[3] = worst[3].max((e.excess_db[iy][ix] - row.excess_db.unwrap()).abs());
            // Indoors is not the free field, and `both` is close to the verdicts' indoor value.
            assert!(db(row.both, free_row.both) > 0.5, "{key}: indoors {} vs free field {}", row.both, free_row.both);
            worst[4] = worst[4].max(db(row.both, indoor.value(key).unwrap()));
        }
        eprintln!("worst [dB]: both, crossing only, plain line, excess against the map; both against the indoor assessment: {worst:?}");
        assert!(worst[..4].iter().all(|w| *w < 0.05) && worst[4] < 0.01, "{worst:?}");
    }

    /// A rail joint away from x = 0 (issue 25 item 5): the map places the source at the joint, its
    /// x the track's; a point equals the single run there, and the map of the joint at 12 m is the
    /// map of the joint at 0 shifted by 12 m.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn a_joint_away_from_zero_is_mapped_where_it_is() {
        let mut s = presets::find("dipped-joint").unwrap().scenario();
        s.excitation.rail_joint.position_m = 12.0;
        let grid = MapGrid::with_receiver(vec![-8.0, 12.0, 32.0], vec![-16.0, 8.0], &s);
        let mut chain = Chain::default();
        let (_, map) = chain.run_map(&s, &grid, &mut |_| {}).unwrap();
        assert_eq!(map.x_m, grid.x_m);
        for (x, y) in [(32.0, 8.0), (-8.0, -16.0)] {
            let single = chain.run(&point_scenario(&s, x, y), &mut |_| {}).unwrap();
            let (iy, ix) = grid.nearest(x, y);
            let overall = energy_sum_db(&single.ground.unwrap().total_db);
            assert!((map.levels_db[iy][ix] - overall).abs() < 0.05, "({x}, {y}): map {} vs single {overall}", map.levels_db[iy][ix]);
        }
        let mut at_zero = s.clone();
        at_zero.excitation.rail_joint.position_m = 0.0;
        let shifted = MapGrid { x_m: grid.x_m.iter().map(|x| x - 12.0).collect(), y_m: grid.y_m.clone() };
        let (_, zero) = chain.run_map(&at_zero, &shifted, &mut |_| {}).unwrap();
        for (a, b) in map.levels_db.iter().flatten().zip(zero.levels_db.iter().flatten()) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
    }
}
