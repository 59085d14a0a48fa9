//! Receivers everywhere (issue 12): the band levels on a plan-view grid of receivers x along the
//! track (the crossing at x = 0) and y across it (signed: y > 0 on the crossing-rail side, y < 0 on
//! the plain-rail side), all from one wavenumber–frequency solution.
//!
//! What is shared and what is per receiver:
//! * once: the transfer functions for the span of distances (`GroundTransfer::compute_span`), the
//!   train's moving-load rail receptances and the dynamic contact forces (they do not depend on the
//!   receiver);
//! * per frequency, for every distance |y| at once: the strip's receiver integrals (G looked up
//!   once per (β, γ) node) and the quasi-static kernels at β = ω/c (G evaluated once per node of
//!   the evanescent sum);
//! * per offset X along the track and frequency: one set of Filon weights for the inverse transform
//!   over β, applied to every distance's kernel;
//! * per receiver: the sums over wheelsets and the band energies.
//!
//! Each grid point is what a single run with the receiver moved there gives (same averaging time
//! rule, same side convention): `receiver.distance = |y|`, `receiver.along_track = x`,
//! `receiver.side` from the sign of y. The two sides share every kernel: on the plain-rail side the
//! two rails swap roles ([`on_side`]); the quasi-static part is the same on both.
//!
//! The ground knows no assessment metric: a map's metric comes in as a [`PointMetric`] that
//! evaluates each point's receiver time history (`assessment::map` implements it, with the
//! distance curves and their FTA base curves), so the chain's arrows point one way.

use crate::parallel::{beside, par_map};
use super::energy::{polar, DelayedSumWeights};
use super::history::{self, DynamicPart, MovingLoads};
use super::TimeHistory;
use super::response::{
    self, on_side, BandLevels, ContactForces, DynamicAmplitudes, DynamicInput, Energies,
    GroundTransfer, PathAtForces, ReceiverPath, ReceptanceTable, TrainTransfer,
};
use super::footprint::FootprintAverage;
use super::transfer::{FrequencySolution, QuasiStatic};
use crate::error::{ChainError, FieldError};
use crate::scenario::bounds::bound;
use crate::scenario::{ReceiverSide, Scenario};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

type C = Complex64;

/// The receiver grid of a map: x along the track and signed y across it [m].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapGrid {
    pub x_m: Vec<f64>,
    pub y_m: Vec<f64>,
}

/// Bounds of a map grid: what validation accepts for a single receiver, and at most this many points.
pub const MAX_MAP_POINTS: usize = 4000;

impl MapGrid {
    /// The default grid of issue 12: x from −40 to 40 m (21 points) and |y| from 4 to 100 m on both
    /// sides (15 log-spaced points each), with the scenario's own receiver inserted exactly.
    pub fn default_for(s: &Scenario) -> Self {
        Self::with_receiver(linear(-40.0, 40.0, 21), both_sides(&logarithmic(4.0, 100.0, 15)), s)
    }

    /// `x` and `y` with the scenario's receiver point (x_r, ±d) inserted where missing.
    pub fn with_receiver(x: Vec<f64>, y: Vec<f64>, s: &Scenario) -> Self {
        // A grid value within 1e-9 m of the receiver's is the receiver's, exactly.
        let with = |mut v: Vec<f64>, r: f64| {
            v.retain(|a| (a - r).abs() > 1e-9);
            v.push(r);
            sorted_distinct(v)
        };
        Self { x_m: with(x, s.receiver.along_track), y_m: with(y, s.receiver.side.signed(s.receiver.distance)) }
    }

    /// Refusals as `path: reason` (the same ranges as a single receiver's).
    pub fn validate(&self) -> Vec<FieldError> {
        let mut out = Vec::new();
        if self.x_m.is_empty() || self.y_m.is_empty() {
            out.push(FieldError::new("map", "needs at least one x and one y"));
        }
        if self.x_m.len() * self.y_m.len() > MAX_MAP_POINTS {
            out.push(FieldError::new("map", format!("{} × {} points is more than {MAX_MAP_POINTS}", self.x_m.len(), self.y_m.len())));
        }
        let range = |path| bound(path).map_or((f64::NAN, f64::NAN), |b| (b.min, b.max));
        let (x_min, x_max) = range("receiver.along_track");
        if let Some(x) = self.x_m.iter().find(|&&x| !(x >= x_min && x <= x_max)) {
            let signed = |v: f64| v.to_string().replace('-', "−");
            out.push(FieldError::new("map.x", format!("{x} m is outside {} … {} m", signed(x_min), signed(x_max))));
        }
        let (d_min, d_max) = range("receiver.distance");
        if let Some(y) = self.y_m.iter().find(|y| !(y.abs() >= d_min && y.abs() <= d_max)) {
            out.push(FieldError::new("map.y", format!("|{y}| m is outside {d_min} … {d_max} m from the track centre line")));
        }
        out
    }

    /// Index of the point nearest to (x, y).
    pub fn nearest(&self, x: f64, y: f64) -> (usize, usize) {
        let near = |v: &[f64], q: f64| v.iter().enumerate().min_by(|a, b| (a.1 - q).abs().total_cmp(&(b.1 - q).abs())).map_or(0, |(i, _)| i);
        (near(&self.y_m, y), near(&self.x_m, x))
    }
}

/// `n` points from `a` to `b`.
pub fn linear(a: f64, b: f64, n: usize) -> Vec<f64> {
    match n {
        0 => vec![],
        1 => vec![a],
        _ => (0..n).map(|i| a + (b - a) * i as f64 / (n - 1) as f64).collect(),
    }
}

/// `n` log-spaced points from `a` to `b` (both > 0).
pub fn logarithmic(a: f64, b: f64, n: usize) -> Vec<f64> {
    let mut v: Vec<f64> = linear(a.ln(), b.ln(), n).into_iter().map(f64::exp).collect();
    // The ends exactly as given (exp ∘ ln may miss them by an ulp).
    if let (Some(f), true) = (v.first_mut(), n > 0) {
        *f = a;
    }
    if let (Some(l), true) = (v.last_mut(), n > 1) {
        *l = b;
    }
    v
}

/// Distances on both sides: −d (plain-rail side) and +d (crossing-rail side).
pub fn both_sides(d: &[f64]) -> Vec<f64> {
    d.iter().flat_map(|&d| [-d, d]).collect()
}

fn sorted_distinct(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-9);
    v
}

/// Levels at every grid point (Results-like key `map`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct VibrationMap {
    /// Along the track [m] (the crossing at 0, the direction of travel positive).
    pub x_m: Vec<f64>,
    /// Across the track, signed [m]: > 0 on the crossing-rail side, < 0 on the plain-rail side.
    pub y_m: Vec<f64>,
    /// Overall vertical velocity level (energy sum of the bands) [dB re `reference_m_per_s`],
    /// `levels_db[iy][ix]`.
    pub levels_db: Vec<Vec<f64>>,
    /// One-third-octave band centres [Hz].
    pub band_hz: Vec<f64>,
    /// Band levels [dB], `band_levels_db[iy][ix][band]`.
    pub band_levels_db: Vec<Vec<Vec<f64>>>,
    /// Quasi-static and dynamic parts of the overall level [dB], `[iy][ix]`.
    pub quasi_static_db: Vec<Vec<f64>>,
    pub dynamic_db: Vec<Vec<f64>>,
    /// Level reference [m/s].
    pub reference_m_per_s: f64,
    /// Averaging time per row [s] (the passage time depends on the distance unless it is fixed).
    pub averaging_time_s: Vec<f64>,
    /// The scenario's own receiver: (iy, ix).
    pub receiver_index: (usize, usize),
    /// Bands whose level rests on a direct transfer with an estimated quadrature error above
    /// [`NOISE_RATIO`] (far receivers, high bands: the field there is many orders below the
    /// near-track field, and the γ quadrature's error is not), `[iy][ix][band]`.
    pub noisy_bands: Vec<Vec<Vec<bool>>>,
    /// The overall level includes a noisy band within 10 dB of its top band, `[iy][ix]`.
    pub noise_limited: Vec<Vec<bool>>,
    /// An assessment metric at every grid point, when one was asked for (`null` otherwise).
    #[serde(default)]
    pub metric: Option<MetricGrid>,
    /// The metrics computed from the same signals as `metric` (L_A beside L_V, KB_FTr beside
    /// KB_Fmax, …; `assessment::map::FAMILIES`), on the same grid; empty without a metric.
    #[serde(default)]
    pub metric_siblings: Vec<MetricGrid>,
    /// The train's speed [km/h], for the FTA base curves of the distance curves.
    #[serde(default)]
    pub speed_km_per_h: f64,
    /// With `excitation.roughness`: the plain line, the crossing alone and the crossing's excess
    /// ([`super::map_plain_line`]); `levels_db` and `band_levels_db` are then both together.
    #[serde(default)]
    pub plain_line: Option<super::map_plain_line::PlainLineMap>,
}

/// A metric on the grid ([`PointMetric`]): at every point, the metric of the receiver time history
/// a single run with the receiver moved there synthesizes.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MetricGrid {
    /// The metric's key, e.g. `fta_lv_max_vdb`.
    pub key: String,
    pub name: String,
    pub unit: String,
    /// Document and clause defining it.
    pub standard: String,
    /// `values[iy][ix]` [`unit`]; NaN (`null` in JSON) where the point's time history could not
    /// be made (see `unavailable`).
    pub values: Vec<Vec<f64>>,
    /// The strictest criterion of the scenario's assessment on this metric at the scenario's
    /// receiver (`null` when the chosen standards have none).
    pub criterion: Option<MetricCriterion>,
    /// Why some points have no value: how many, and the first point's reason (`null` when every
    /// point has one).
    #[serde(default)]
    pub unavailable: Option<String>,
}

/// A criterion "metric ≤ limit" on a map's metric (an assessment criterion without the value and
/// verdict of one point).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MetricCriterion {
    pub standard: String,
    pub check: String,
    pub limit: f64,
    pub unit: String,
}

/// A metric to map: evaluated at every grid point from the point's receiver time history, by the
/// side of the chain that knows the metrics (`assessment::map::MapMetric`).
pub trait PointMetric: Sync {
    /// The grids the metric fills: its key, name, unit and standard, no values yet; first the metric
    /// asked for, then the siblings computed from the same signals.
    fn grids(&self) -> Vec<MetricGrid>;
    /// The metrics of `h`, the time history at the receiver of `at`, one per grid; with `criterion`,
    /// also the strictest criterion of `at`'s assessment on each (`None` when there is none).
    /// `average` is the point's footprint average for a building by the physical method.
    fn evaluate(&self, h: &TimeHistory, at: &Scenario, criterion: bool, average: Option<&Arc<FootprintAverage>>) -> Result<Vec<(f64, Option<MetricCriterion>)>, String>;
    /// The metrics of the crossing alone and the plain line alone of `h` (a record with a
    /// plain-line part), one per grid, with the excess over `both` ([`PointMetric::evaluate`]'s values).
    fn excess(&self, h: &TimeHistory, at: &Scenario, both: &[f64], average: Option<&Arc<FootprintAverage>>) -> Result<Vec<super::map_plain_line::PointExcess>, String>;
}

/// Relative error of the rail-to-receiver transfer (RMS over a band's frequencies) beyond which a
/// band is flagged: ±0.25 is about ±2 dB.
pub const NOISE_RATIO: f64 = 0.25;

impl VibrationMap {
    /// The map showing the metric `key` when it is `metric` or one of `metric_siblings` (the two
    /// swapped), `None` otherwise.
    pub fn showing(&self, key: &str) -> Option<VibrationMap> {
        if self.metric.as_ref()?.key == key {
            return Some(self.clone());
        }
        let i = self.metric_siblings.iter().position(|g| g.key == key)?;
        let mut m = self.clone();
        if let Some(main) = m.metric.as_mut() {
            std::mem::swap(main, &mut m.metric_siblings[i]);
        }
        Some(m)
    }

    /// The grid of one band [dB], `[iy][ix]` (`None` when no band has that centre within 1 %).
    pub fn band_grid(&self, centre_hz: f64) -> Option<Vec<Vec<f64>>> {
        let b = self.band_index(centre_hz)?;
        Some(self.band_levels_db.iter().map(|row| row.iter().map(|p| p[b]).collect()).collect())
    }

    /// The index of the band with this centre (nominal or exact, within 6 %).
    pub fn band_index(&self, centre_hz: f64) -> Option<usize> {
        self.band_hz.iter().position(|f| (f / centre_hz - 1.0).abs() < 0.06)
    }
}

/// (ln|h|, arg h) of the transfers from (rail 1, rail 2).
type RailsPolar = [(f64, f64); 2];

/// The wavenumber–frequency data every receiver of a map shares.
struct Shared<'a> {
    t: &'a GroundTransfer,
    forces: Option<&'a ContactForces>,
    /// The band energies' weights of the force frequencies and the wheelsets' delays (every
    /// point's amplitudes share them).
    energy_weights: Option<DelayedSumWeights>,
    /// Distinct |y| [m].
    distances: Vec<f64>,
    /// Distinct receiver offsets X over the grid's x [m].
    offsets: Vec<f64>,
    /// Per receiver-grid frequency: `[X][distance]` = (rail 1, rail 2) on the crossing-rail side.
    field: Vec<Vec<Vec<(C, C)>>>,
    /// `field`'s (ln|h|, arg h) of (rail 1, rail 2), for the paths' ratios to their direct transfer.
    field_polar: Vec<Vec<Vec<RailsPolar>>>,
    /// The same on every other γ node, for the direct offsets |x| of the grid only: `[|x|][distance]`.
    direct_half: Vec<Vec<Vec<(C, C)>>>,
    direct_offsets: Vec<f64>,
    /// Per distance: the quasi-static band energies and their noise flags (the same at every x and
    /// on both sides: the moving loads' field depends on the distance alone).
    quasi_static_energy: Vec<(Vec<f64>, Vec<bool>)>,
    /// Per distance: the averaging time [s].
    averaging_time: Vec<f64>,
    /// The metric asked for, with what its time histories need.
    metric: Option<MetricInputs<'a>>,
    /// The plain line's energies per distance and side (with `excitation.roughness`).
    plain: Option<super::map_plain_line::LineField>,
    /// A wheel flat's impact sites ([`super::map_flat`]).
    flat: Option<super::map_flat::FlatSites>,
    /// A building by the physical method: its footprints and, per receiver-grid frequency, their
    /// means `[|x| of direct_offsets][distance]` ([`super::map_footprint`]).
    footprint: Option<(super::map_footprint::Footprints, Vec<super::map_footprint::FootprintMeans>)>,
}

/// What a grid point's time history needs beyond its levels' inputs.
struct MetricInputs<'a> {
    metric: &'a dyn PointMetric,
    key: String,
    /// Wheelset offsets a_j [m].
    offsets: &'a [f64],
    /// Per distance: the quasi-static response per unit load at β = ω/c.
    quasi_static: &'a [Vec<QuasiStatic>],
    /// When the leading wheelset is at the crossing in the force record's time base [s].
    crossing_time_s: f64,
}

/// The map of a scenario: `dynamic` as for [`super::ground_response`] (the dynamic part only when
/// stages 1–2 produced an equivalent roughness), `metric` a metric to map too. `progress` gets the
/// fraction done (0..1).
pub fn compute(s: &Scenario, dynamic: Option<DynamicInput>, grid: &MapGrid, metric: Option<&dyn PointMetric>, progress: &mut dyn FnMut(f64)) -> Result<VibrationMap, ChainError> {
    compute_cached(s, dynamic, grid, metric, &mut MapCache::default(), progress)
}

/// The transfer functions of the last map's span, kept for the next map of the same soil, track,
/// numerics and span (the app's coarse grid, then its fine one; a click that moves the receiver).
#[derive(Default, Clone)]
pub struct MapCache {
    transfer: Option<(String, Arc<GroundTransfer>)>,
}

/// The span transfer functions of a scenario and grid, with the key they are cached under.
pub struct SpanTransfer(String, Arc<GroundTransfer>);

/// The grid's nearest and farthest distance and the key of its span's transfer functions (what they
/// depend on).
fn span_of(s: &Scenario, grid: &MapGrid) -> (f64, f64, String) {
    let (near, far) = grid.y_m.iter().fold((f64::INFINITY, 0.0f64), |(n, f), y| (n.min(y.abs()), f.max(y.abs())));
    let key = serde_json::to_string(&(&s.soil, &s.soil_base, &s.track.motiv, &s.track.measures, &s.numerics.ground, near.to_bits(), far.to_bits())).unwrap_or_default();
    (near, far, key)
}

/// The span transfer functions of `s` and a valid `grid`, computed apart from a map (beside the
/// chain's run: they depend on neither its results nor the cache).
pub fn span_transfer(s: &Scenario, grid: &MapGrid, progress: &mut dyn FnMut(f64)) -> Result<SpanTransfer, ChainError> {
    let (near, far, key) = span_of(s, grid);
    Ok(SpanTransfer(key, Arc::new(GroundTransfer::compute_span(s, near, far, progress)?)))
}

impl MapCache {
    /// The span transfer functions of `s` and `grid`, when the cache holds them.
    fn get(&self, s: &Scenario, grid: &MapGrid) -> Option<Arc<GroundTransfer>> {
        let key = span_of(s, grid).2;
        self.transfer.as_ref().filter(|(k, _)| *k == key).map(|(_, t)| t.clone())
    }

    /// The cache holds the span transfer functions of `s` and `grid`.
    pub fn holds(&self, s: &Scenario, grid: &MapGrid) -> bool {
        self.get(s, grid).is_some()
    }

    pub fn insert(&mut self, span: SpanTransfer) {
        self.transfer = Some((span.0, span.1));
    }
}

/// [`compute`] with the span's transfer functions from `cache` when they were computed for the
/// same inputs.
pub fn compute_cached(
    s: &Scenario,
    dynamic: Option<DynamicInput>,
    grid: &MapGrid,
    metric: Option<&dyn PointMetric>,
    cache: &mut MapCache,
    progress: &mut dyn FnMut(f64),
) -> Result<VibrationMap, ChainError> {
    compute_at_source(s, dynamic, grid, 0.0, metric, cache, progress)
}

/// [`compute_cached`] with the discrete source at `x_source` [m] along the track instead of at
/// x = 0 (a rail joint): the receiver and the grid's x are taken relative to it, as a single run's
/// stage 3 takes its receiver; the map's x stays the track's.
pub fn compute_at_source(
    s: &Scenario,
    dynamic: Option<DynamicInput>,
    grid: &MapGrid,
    x_source: f64,
    metric: Option<&dyn PointMetric>,
    cache: &mut MapCache,
    progress: &mut dyn FnMut(f64),
) -> Result<VibrationMap, ChainError> {
    let problems = grid.validate();
    if !problems.is_empty() {
        return Err(ChainError::Invalid(problems));
    }
    if x_source == 0.0 {
        return compute_valid(s, dynamic, grid, metric, cache, progress);
    }
    let mut moved = s.clone();
    moved.receiver.along_track -= x_source;
    let relative = MapGrid { x_m: grid.x_m.iter().map(|x| x - x_source).collect(), y_m: grid.y_m.clone() };
    let mut map = compute_valid(&moved, dynamic, &relative, metric, cache, progress)?;
    map.x_m = grid.x_m.clone();
    Ok(map)
}

/// The map of a valid grid.
fn compute_valid(
    s: &Scenario,
    dynamic: Option<DynamicInput>,
    grid: &MapGrid,
    metric: Option<&dyn PointMetric>,
    cache: &mut MapCache,
    progress: &mut dyn FnMut(f64),
) -> Result<VibrationMap, ChainError> {
    let distances = sorted_distinct(grid.y_m.iter().map(|y| y.abs()).collect());
    // Fractions of the work before the per-point sums: with a metric, the points' time histories
    // and assessments are about half of the map.
    let before = if metric.is_some() { 0.5 } else { 0.9 };
    let mark = |f: f64| f * before / 0.9;
    let t = match cache.get(s, grid) {
        Some(t) => t,
        None => {
            let span = span_transfer(s, grid, &mut |f| progress(mark(0.6 * f)))?;
            let t = span.1.clone();
            cache.insert(span);
            t
        }
    };
    let t = t.as_ref();
    // The span is done (or was cached): the per-frequency fields start.
    progress(mark(0.6));
    let a = s.vehicle.axle_offsets();
    let flat = super::map_flat::FlatSites::of(s, &distances);
    let flat_offsets = |f: &super::map_flat::FlatSites| (f.field_offsets(&a, &grid.x_m), f.nearest_offsets(&grid.x_m));
    let (flat_field, flat_direct) = flat.as_ref().map(flat_offsets).unwrap_or_default();
    let offsets = sorted_distinct(grid.x_m.iter().flat_map(|&x| ReceiverPath::offsets(&a, x)).chain(flat_field).collect());
    let direct_offsets = sorted_distinct(grid.x_m.iter().map(|x| x.abs()).chain(flat_direct).collect());
    // Each direct offset |x| is one of `offsets` (ReceiverPath::offsets holds |x|): its index there,
    // when every one is there exactly (the half kernels' field then shares the Filon weights).
    let direct_at: Option<Vec<usize>> = direct_offsets.iter().map(|&d| offsets.iter().position(|&o| o == d)).collect();
    let sols: Vec<_> = t.receiver_solutions().enumerate().collect();
    let line = s.excitation.roughness.as_ref().map(|_| super::map_plain_line::LineSetup::new(t, s, &distances, &grid.x_m, metric.is_some()));
    // Only a metric goes through the building: the levels stay free-field.
    let footprints = metric.and_then(|_| super::map_footprint::Footprints::of(s, &distances));
    // The train's part (its moving-load receptances, then the contact forces) and the ground's (the
    // fields per frequency, the quasi-static kernels) need nothing of each other: the train's beside
    // the ground's, which reports its progress in chunks of frequencies.
    let field_of = |&(i, sol): &(usize, &FrequencySolution)| {
        let (kernels, half) = sol.receiver_kernels_with_half(&distances);
        let (mut out, mut out_half) = (Vec::new(), Vec::new());
        match &direct_at {
            Some(at) => sol.receiver_field_with_half(&kernels, &offsets, Some((&half, at, &mut out_half)), &mut out),
            None => {
                sol.receiver_field(&kernels, &offsets, &mut out);
                sol.receiver_field(&half, &direct_offsets, &mut out_half);
            }
        }
        let means = footprints.as_ref().map(|f| f.at_frequency(sol, &direct_offsets));
        (out, ((out_half, means), line.as_ref().map(|l| l.at_frequency(i, sol, &kernels))))
    };
    let (train, (both, quasi_static)) = beside(
        || -> Result<_, ChainError> {
            let tt = TrainTransfer::compute(t, s)?;
            let forces = match dynamic {
                Some(input) => {
                    let (vehicle, _) = response::vehicle_model(s);
                    let table = ReceptanceTable::new(vehicle, t, &input.roughness.f_hz);
                    Some(response::contact_forces_of(t, &tt, s, input, &table, s.excitation.roughness.is_some(), &mut |_| {})?)
                }
                None => None,
            };
            Ok((tt, forces))
        },
        || {
            let mut both = Vec::with_capacity(sols.len());
            for chunk in sols.chunks(sols.len().div_ceil(4).max(1)) {
                both.extend(par_map(chunk, field_of));
                progress(mark(0.6 + 0.25 * both.len() as f64 / sols.len() as f64));
            }
            (both, par_map(&t.solutions, |sol| sol.quasi_static_at_distances(s.speed, &distances)))
        },
    );
    let (tt, forces) = train.ok_or_else(|| ChainError::stage("map", "the train's transfer was not computed"))??;
    // Per distance, per frequency.
    let quasi_static: Vec<Vec<QuasiStatic>> = (0..distances.len()).map(|id| quasi_static.iter().map(|q| q[id]).collect()).collect();
    let (field, direct_half): (Vec<_>, Vec<_>) = both.into_iter().unzip();
    let (direct_half, lines): (Vec<_>, Vec<_>) = direct_half.into_iter().unzip();
    let (direct_half, means): (Vec<_>, Vec<_>) = direct_half.into_iter().unzip();
    let footprint = footprints.zip(means.into_iter().collect::<Option<Vec<_>>>());
    let lines: Option<Vec<_>> = lines.into_iter().collect();
    let plain = match (&s.excitation.roughness, &forces, &line, &lines) {
        (Some(r), Some(f), Some(setup), Some(lines)) => Some(super::map_plain_line::line_field(t, s, r, f, setup, lines)),
        _ => None,
    };
    let field_polar = par_map(&field, |at_x: &Vec<Vec<(C, C)>>| at_x.iter().map(|ds| ds.iter().map(|&(h1, h2)| [polar(h1), polar(h2)]).collect()).collect());
    progress(mark(0.9));
    let quasi_static_energy = par_map(&(0..distances.len()).collect::<Vec<_>>(), |&id| {
        let mut tt = tt.clone();
        tt.quasi_static = quasi_static[id].clone();
        response::quasi_static_energy(t, &tt, &point_scenario(s, 0.0, distances[id]))
    });
    let averaging_time: Vec<f64> = distances.iter().map(|&d| point_scenario(s, 0.0, d).averaging_time()).collect();
    let metric_inputs = metric.map(|metric| MetricInputs {
        metric,
        key: metric.grids().remove(0).key,
        offsets: &tt.offsets,
        quasi_static: &quasi_static,
        crossing_time_s: dynamic.map_or(0.0, |d| d.crossing_time_s),
    });
    let energy_weights = forces.as_ref().map(|f| f.energy_weights(&t.bands));
    let flat = flat.zip(forces.as_ref()).map(|(sites, f)| sites.with_forces(f, t, s.speed));
    let shared = Shared { t, forces: forces.as_ref(), energy_weights, distances, offsets, field, field_polar, direct_half, direct_offsets, quasi_static_energy, averaging_time, metric: metric_inputs, plain, flat, footprint };
    // A receiver at −x has the same offsets to the axles as one at x (the pairs a_k − a_j come with
    // both signs): one path per |x| and y.
    let nax = shared.direct_offsets.len();
    let receiver_index = grid.nearest(s.receiver.along_track, s.receiver.side.signed(s.receiver.distance));
    let path_keys: Vec<(usize, usize)> = (0..grid.y_m.len()).flat_map(|iy| (0..nax).map(move |iax| (iy, iax))).collect();
    // Per path: its transfers at the force frequencies, then the levels of its (one or two) points.
    let point_sums = |&(iy, iax): &(usize, usize)| -> Result<Vec<(usize, PointLevels)>, ChainError> {
        let (ax, y) = (shared.direct_offsets[iax], grid.y_m[iy]);
        let id = distance_index(&shared, y)?;
        // A flat's points have their own paths, one per impact.
        let path = if shared.flat.is_none() { Some(point_path(&shared, s, ax, y, id)?) } else { None };
        let at_forces = shared.forces.zip(path.as_ref()).map(|(f, path)| PathAtForces::new(shared.t, path, f));
        // The scenario of the path's receivers (moved along the track point by point).
        let mut at = shared.metric.as_ref().map(|_| point_scenario(s, ax, y));
        let on_path: Vec<usize> = (0..grid.x_m.len()).filter(|&ix| (grid.x_m[ix].abs() - ax).abs() <= 1e-9).collect();
        // The footprint's average at the path's grid points (the same at ±x; a wheel flat's own
        // offsets have none).
        let average = match (&shared.footprint, on_path.is_empty()) {
            (Some((f, means)), false) => {
                // `offsets` holds every grid point's |x| (ReceiverPath::offsets).
                let k = shared.offsets.iter().position(|&o| (o - ax).abs() <= 1e-9).ok_or_else(|| ChainError::stage("map", format!("no field at the offset {ax} m")))?;
                Some(f.average(shared.t.receiver_grid.frequencies(), means, iax, id, ReceiverSide::of(y), |i| shared.field[i][k][id]))
            }
            _ => None,
        };
        on_path
            .into_iter()
            .map(|ix| {
                let x = grid.x_m[ix];
                let amplitudes = match (&shared.flat, shared.forces) {
                    (Some(sites), Some(f)) => Some(sites.amplitudes(shared.t, s, f, x, id, |xs, x_r| path_with(&shared, xs, x_r, y, id))?),
                    _ => shared.forces.zip(at_forces.as_ref()).zip(path.as_ref()).map(|((f, p), path)| p.amplitudes(path, x, f)),
                };
                let mut p = point_levels(&shared, s, amplitudes.as_ref(), x, y, id);
                if let (Some(m), Some(at)) = (&shared.metric, at.as_mut()) {
                    at.receiver.along_track = x;
                    let (values, excess) = match point_metric(&shared, m, at, amplitudes.as_ref(), id, (iy, ix) == receiver_index, average.as_ref()) {
                        Ok((v, e)) => (Ok(v), e),
                        Err(e) => (Err(e), None),
                    };
                    if let Some(pl) = p.plain.as_mut() {
                        pl.metrics = excess;
                    }
                    p.metric = Some(values);
                }
                Ok((ix, p))
            })
            .collect()
    };
    // In chunks, to report progress between them (the paths' work is similar).
    let chunk = path_keys.len().div_ceil(16).max(1);
    let mut per_path = Vec::with_capacity(path_keys.len());
    for keys in path_keys.chunks(chunk) {
        per_path.extend(par_map(keys, point_sums));
        progress(before + (1.0 - before) * per_path.len() as f64 / path_keys.len() as f64);
    }
    let nx = grid.x_m.len();
    let mut levels: Vec<Option<PointLevels>> = (0..grid.y_m.len() * nx).map(|_| None).collect();
    for (&(iy, _), points) in path_keys.iter().zip(per_path) {
        for (ix, p) in points? {
            levels[iy * nx + ix] = Some(p);
        }
    }
    let mut map = VibrationMap {
        x_m: grid.x_m.clone(),
        y_m: grid.y_m.clone(),
        band_hz: t.bands.iter().map(|b| b.centre).collect(),
        reference_m_per_s: s.receiver.velocity_reference.value(),
        receiver_index,
        speed_km_per_h: s.speed * 3.6,
        ..Default::default()
    };
    let mut grids = metric.map(|m| m.grids()).unwrap_or_default();
    let mut plain_rows = shared.plain.as_ref().map(|_| super::map_plain_line::Rows::with_metrics(grids.iter().map(|g| (g.key.clone(), g.unit.clone()))));
    for g in grids.iter_mut() {
        g.values = Vec::with_capacity(grid.y_m.len());
    }
    let (riy, rix) = map.receiver_index;
    // A point whose record cannot be made (too long a passage far away) has no value; a map where
    // no point has one is refused.
    let (mut missing, mut first_missing) = (0usize, None);
    let mut it = levels.into_iter();
    for (iy, &y) in grid.y_m.iter().enumerate() {
        for g in grids.iter_mut() {
            g.values.push(Vec::with_capacity(nx));
        }
        plain_rows.iter_mut().for_each(|r| r.start_row());
        let (mut row, mut bands, mut qs, mut dy) = (Vec::with_capacity(nx), Vec::with_capacity(nx), Vec::with_capacity(nx), Vec::with_capacity(nx));
        let (mut noisy, mut limited) = (Vec::with_capacity(nx), Vec::with_capacity(nx));
        for _ in 0..nx {
            let mut p = it.next().flatten().ok_or_else(|| ChainError::stage("map", "a grid point is missing"))?;
            if let (Some(rows), Some(pl)) = (plain_rows.as_mut(), p.plain.take()) {
                rows.point(pl);
            }
            match p.metric {
                Some(Ok(values)) => {
                    let at_receiver = (iy, row.len()) == (riy, rix);
                    for (g, (value, c)) in grids.iter_mut().zip(values) {
                        g.values[iy].push(value);
                        if at_receiver {
                            g.criterion = c;
                        }
                    }
                }
                Some(Err(e)) => {
                    for g in grids.iter_mut() {
                        g.values[iy].push(f64::NAN);
                    }
                    missing += 1;
                    first_missing.get_or_insert(e);
                }
                None => {}
            }
            row.push(p.overall_db);
            qs.push(p.quasi_static_db);
            dy.push(p.dynamic_db);
            let top = p.band_db.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            limited.push(p.noisy.iter().zip(&p.band_db).any(|(n, l)| *n && *l > top - 10.0));
            noisy.push(p.noisy);
            bands.push(p.band_db);
        }
        map.noisy_bands.push(noisy);
        map.noise_limited.push(limited);
        map.levels_db.push(row);
        map.band_levels_db.push(bands);
        map.quasi_static_db.push(qs);
        map.dynamic_db.push(dy);
        map.averaging_time_s.push(shared.averaging_time[distance_index(&shared, y)?]);
    }
    let points = grid.x_m.len() * grid.y_m.len();
    if let (Some(e), true) = (&first_missing, missing == points) {
        return Err(ChainError::Invalid(vec![FieldError::new("map.metric", format!("no point of the map has a time history ({e})"))]));
    }
    let unavailable = first_missing.map(|e| format!("{missing} of {points} points have no value; the first: {e}"));
    for g in grids.iter_mut() {
        g.unavailable = unavailable.clone();
    }
    let mut grids = grids.into_iter();
    map.metric = grids.next();
    map.metric_siblings = grids.collect();
    map.plain_line = plain_rows.map(super::map_plain_line::Rows::finish);
    progress(1.0);
    Ok(map)
}

/// The scenario with its receiver moved to (x, y).
pub fn point_scenario(s: &Scenario, x: f64, y: f64) -> Scenario {
    let mut p = s.clone();
    p.receiver.distance = y.abs();
    p.receiver.along_track = x;
    p.receiver.side = ReceiverSide::of(y);
    p
}

/// A point's metrics (the one asked for, then its siblings) and the strictest criterion on each.
type PointValues = Vec<(f64, Option<MetricCriterion>)>;

struct PointLevels {
    overall_db: f64,
    quasi_static_db: f64,
    dynamic_db: f64,
    band_db: Vec<f64>,
    noisy: Vec<bool>,
    /// The metrics asked for (with the siblings) and the strictest criterion on each here, or why
    /// they could not be made.
    metric: Option<Result<PointValues, String>>,
    /// The plain line here (with `excitation.roughness`).
    plain: Option<super::map_plain_line::PointPlainLine>,
}

/// Per band: is the direct transfer's estimated relative error (RMS over the band's receiver-grid
/// frequencies) above [`NOISE_RATIO`]?
fn noisy_bands(sh: &Shared, x: f64, y: f64, id: usize) -> Vec<bool> {
    let side = ReceiverSide::of(y);
    let k = sh.offsets.iter().position(|&o| (o - x.abs()).abs() <= 1e-9);
    let kh = sh.direct_offsets.iter().position(|&o| (o - x.abs()).abs() <= 1e-9);
    let (Some(k), Some(kh)) = (k, kh) else { return vec![false; sh.t.bands.len()] };
    let f = sh.t.receiver_grid.frequencies();
    sh.t.bands
        .iter()
        .map(|b| {
            let (mut sum, mut n) = (0.0, 0usize);
            for (i, &fi) in f.iter().enumerate() {
                if fi >= b.lower && fi < b.upper {
                    let h = on_side(side, sh.field[i][k][id]).0;
                    let hh = on_side(side, sh.direct_half[i][kh][id]).0;
                    let r = (h - hh).norm() / (3.0 * h.norm().max(1e-300));
                    sum += r * r;
                    n += 1;
                }
            }
            n > 0 && (sum / n as f64).sqrt() > NOISE_RATIO
        })
        .collect()
}

/// The receiver path at (|x|, y), distance `id`: the transfers from both rails at its offsets to
/// the axles.
fn point_path(sh: &Shared, s: &Scenario, ax: f64, y: f64, id: usize) -> Result<ReceiverPath, ChainError> {
    path_with(sh, ReceiverPath::offsets(&s.vehicle.axle_offsets(), ax), ax, y, id)
}

/// The receiver path at offsets `xs` (from the map's fields) of a receiver at `x_r`, y, distance `id`.
fn path_with(sh: &Shared, xs: Vec<f64>, x_r: f64, y: f64, id: usize) -> Result<ReceiverPath, ChainError> {
    let side = ReceiverSide::of(y);
    // `offsets` is sorted and distinct (1e-9 m apart).
    let at = |v: f64| sh.offsets.partition_point(|&o| o < v - 1e-9);
    let ix: Vec<usize> = xs.iter().map(|&v| at(v).min(sh.offsets.len().saturating_sub(1))).collect();
    ReceiverPath::with_polar(sh.t, xs, x_r, |i, k| {
        let (h, [p1, p2]) = (sh.field[i][ix[k]][id], sh.field_polar[i][ix[k]][id]);
        match side {
            ReceiverSide::CrossingRail => (h.0, [p1, p2]),
            ReceiverSide::PlainRail => (h.1, [p2, p1]),
        }
    })
}

fn distance_index(sh: &Shared, y: f64) -> Result<usize, ChainError> {
    sh.distances.iter().position(|&d| (d - y.abs()).abs() <= 1e-9).ok_or_else(|| ChainError::stage("map", format!("no kernel for y = {y} m")))
}

fn point_levels(sh: &Shared, s: &Scenario, amplitudes: Option<&DynamicAmplitudes>, x: f64, y: f64, id: usize) -> PointLevels {
    // A flat's noise flags are those of its nearest impact's transfer.
    let noisy = noisy_bands(sh, sh.flat.as_ref().map_or(x, |f| f.nearest_offset(x, id)), y, id);
    let (qs, below) = sh.quasi_static_energy[id].clone();
    let weights = sh.flat.as_ref().map_or(sh.energy_weights.as_ref(), |f| f.weights(id));
    let dynamic = amplitudes.zip(weights).map(|(a, w)| a.band_energies_with(w));
    let (tavg, vref) = (sh.averaging_time[id], s.receiver.velocity_reference.value());
    let plain = sh.plain.as_ref().map(|pl| {
        let parts = super::plain_line::Parts { quasi_static: &qs, crossing: dynamic.as_deref().unwrap_or_default(), plain: pl.energies(id, y) };
        super::map_plain_line::point(sh.t, parts, x, y, tavg, vref)
    });
    let e = Energies { quasi_static: qs, quasi_static_below_noise: below, dynamic };
    let out = BandLevels::of(&e, tavg, vref);
    let sum = |v: &[f64]| if v.is_empty() { response::LEVEL_FLOOR_DB } else { crate::signal::energy_sum_db(v) };
    // With the plain line, the point's levels are both together.
    let band_db = plain.as_ref().map_or(out.total_db, |p| p.out.total_db.clone());
    PointLevels { overall_db: sum(&band_db), quasi_static_db: sum(&out.quasi_static_db), dynamic_db: sum(&out.dynamic_db), band_db, noisy, metric: None, plain }
}

/// The metric at the receiver of `at` (distance `id`): its time history synthesized as a single run
/// does it ([`history::synthesize`]), with the point's dynamic amplitudes and the distance's
/// quasi-static response, then evaluated by the [`PointMetric`]; with `criterion`, the strictest
/// criterion on the metric there too. With the plain line, the record has its part (as a single
/// run's), and the metrics of the crossing alone and the plain line alone come beside.
fn point_metric(
    sh: &Shared,
    m: &MetricInputs,
    at: &Scenario,
    amplitudes: Option<&DynamicAmplitudes>,
    id: usize,
    criterion: bool,
    average: Option<&Arc<FootprintAverage>>,
) -> Result<(PointValues, Option<Vec<super::map_plain_line::PointExcess>>), String> {
    let (x, y) = (at.receiver.along_track, at.receiver.side.signed(at.receiver.distance));
    let why = |e: String| format!("no {} at x = {x} m, y = {y} m: {e}", m.key);
    let loads = MovingLoads { offsets: m.offsets, quasi_static: &m.quasi_static[id] };
    let dynamic = amplitudes.map(|amplitudes| DynamicPart { amplitudes, crossing_time_s: m.crossing_time_s });
    let mut h = history::synthesize_loads(sh.t, loads, at, &sh.quasi_static_energy[id].1, dynamic, history::Options::default()).map_err(why)?;
    let Some((plain, power)) = sh.plain.as_ref().and_then(|p| Some((p, p.power(id)?))) else {
        return Ok((m.metric.evaluate(&h, at, criterion, average).map_err(why)?, None));
    };
    let passage = super::plain_line_history::Passage { offsets: m.offsets, speed: at.speed, along_track: x };
    super::plain_line_history::add_with(&mut h, power, &sh.t.bands, passage, plain.energies(id, y), super::plain_line_history::SEED);
    if h.plain_line_m_per_s.len() != h.t_s.len() {
        return Err(why("the plain line's along-track power does not reach the record's farthest wheelset".into()));
    }
    let values = m.metric.evaluate(&h, at, criterion, average).map_err(why)?;
    let both: Vec<f64> = values.iter().map(|v| v.0).collect();
    let excess = m.metric.excess(&h, at, &both, average).ok();
    Ok((values, excess))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::Chain;

    /// The map at the scenario's receiver is the single run there, on both sides (the plain-rail
    /// side against a single run with `receiver.side = plain_rail`).
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn grid_points_equal_single_runs_on_both_sides() {
        let s = Scenario::default();
        let grid = MapGrid::with_receiver(vec![-20.0, 0.0, 20.0], vec![-16.0, 8.0, 40.0], &s);
        let mut chain = Chain::default();
        let (_, map) = chain.run_map(&s, &grid, &mut |_| {}).unwrap();
        for (x, y) in [(0.0, 16.0), (0.0, -16.0), (20.0, 8.0), (-20.0, -16.0)] {
            let p = point_scenario(&s, x, y);
            let single = chain.run(&p, &mut |_| {}).unwrap();
            let g = single.ground.unwrap();
            let (iy, ix) = grid.nearest(x, y);
            assert_eq!((map.x_m[ix], map.y_m[iy]), (x, y));
            let top = g.total_db.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let overall = crate::signal::energy_sum_db(&g.total_db);
            assert!((map.levels_db[iy][ix] - overall).abs() < 0.02, "({x}, {y}): map {} vs single {overall}", map.levels_db[iy][ix]);
            for (b, (a, m)) in g.total_db.iter().zip(&map.band_levels_db[iy][ix]).enumerate() {
                if *a > top - 30.0 {
                    assert!((a - m).abs() < 0.1, "({x}, {y}) band {}: map {m} vs single {a}", g.band_hz[b]);
                }
            }
        }
        // The two sides differ (the roll of the track), and the quasi-static part does not.
        let (ip, ix) = grid.nearest(0.0, 16.0);
        let (im, _) = grid.nearest(0.0, -16.0);
        assert!((map.quasi_static_db[ip][ix] - map.quasi_static_db[im][ix]).abs() < 1e-9);
        assert!((map.levels_db[ip][ix] - map.levels_db[im][ix]).abs() > 0.1);
    }

    /// The map without the single run's stage 3 is the same map (the app's map worker uses it),
    /// its results stop after stage 2, and it refuses what the full one refuses.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test)")]
    fn the_map_alone_is_the_map_of_the_whole_run() {
        let s = Scenario::default();
        let grid = MapGrid::with_receiver(vec![-20.0, 0.0], vec![-32.0, 8.0, 32.0], &s);
        let (whole, map) = Chain::default().run_map_metric(&s, &grid, Some("ppv_mm_per_s"), &mut |_| {}).unwrap();
        let (alone, only) = Chain::default().map_only(&s, &grid, Some("ppv_mm_per_s"), &mut |_| {}).unwrap();
        assert_eq!(map, only);
        assert!(whole.ground.is_some() && whole.assessment.is_some());
        assert!(alone.ground.is_none() && alone.assessment.is_none() && alone.roughness.is_some());
        let bad = MapGrid { x_m: vec![500.0], y_m: vec![1.0] };
        let e = Chain::default().map_only(&s, &bad, Some("vdb"), &mut |_| {}).unwrap_err().to_string();
        assert!(e.contains("map.x: 500 m") && e.contains("map.y:") && e.contains("map.metric: no metric 'vdb'"), "{e}");
        // An invalid scenario is refused before the span's transfer functions start beside the run.
        let mut bad_soil = s.clone();
        bad_soil.soil[0].shear_wave_speed = f64::NAN;
        for e in [Chain::default().map_only(&bad_soil, &grid, None, &mut |_| {}).unwrap_err(), Chain::default().run_map(&bad_soil, &grid, &mut |_| {}).unwrap_err()] {
            assert!(matches!(&e, ChainError::Invalid(p) if p.iter().any(|p| p.path.starts_with("soil[0]"))), "{e}");
        }
    }

    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test)")]
    fn progress_rises_through_the_per_point_work_and_ends_at_one() {
        let s = Scenario::default();
        let grid = MapGrid::with_receiver(vec![-20.0, 0.0, 20.0], vec![-32.0, -8.0, 8.0, 32.0], &s);
        let mut chain = Chain::default();
        for metric in [None, Some("fta_lv_max_vdb")] {
            let mut map = Vec::new();
            chain.run_map_metric(&s, &grid, metric, &mut |p| if p.stage == "map" { map.push(p.stage_fraction) }).unwrap();
            assert!(map.windows(2).all(|w| w[1] >= w[0]), "{metric:?}: the map's progress fell: {map:?}");
            assert_eq!(map.last().copied(), Some(1.0), "{metric:?}");
            // The per-point sums report as they go: 5 distances (the receiver's 16 m added) × 2
            // offsets |x| (0 and 20 m) = 10 paths, one chunk each.
            let start = if metric.is_some() { 0.5 } else { 0.9 };
            let late: std::collections::BTreeSet<u64> = map.iter().filter(|&&f| f > start).map(|f| f.to_bits()).collect();
            assert!(late.len() >= 9, "{metric:?}: {} distinct fractions above {start}: {map:?}", late.len());
            // The fields report in four chunks of frequencies between the span and the per-point work.
            let (lo, hi) = (0.6 * start / 0.9, start);
            let fields: std::collections::BTreeSet<u64> = map.iter().filter(|&&f| f > lo && f < hi).map(|f| f.to_bits()).collect();
            assert_eq!(fields.len(), 4, "{metric:?}: fractions between {lo} and {hi}: {map:?}");
        }
    }

    /// A second map on the same span reuses the transfer functions and gives what a fresh chain gives.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn a_map_on_the_same_span_reuses_the_transfer_functions() {
        let s = Scenario::default();
        let coarse = MapGrid::with_receiver(vec![0.0], both_sides(&[8.0, 32.0]), &s);
        let fine = MapGrid::with_receiver(vec![-10.0, 0.0, 10.0], both_sides(&[8.0, 12.0, 32.0]), &s);
        let mut warm = Chain::default();
        warm.run_map(&s, &coarse, &mut |_| {}).unwrap();
        let (_, again) = warm.run_map(&s, &fine, &mut |_| {}).unwrap();
        let (_, fresh) = Chain::default().run_map(&s, &fine, &mut |_| {}).unwrap();
        assert_eq!(again, fresh);
    }

    #[test]
    fn grids_hold_the_receiver_and_refuse_what_a_receiver_would_not_accept() {
        let s = Scenario::default();
        let g = MapGrid::default_for(&s);
        assert!(g.x_m.len() >= 21 && g.y_m.len() >= 30);
        assert!(g.x_m.contains(&0.0) && g.y_m.contains(&16.0));
        assert!(g.y_m.iter().any(|&y| y < 0.0) && g.y_m.first() == Some(&-100.0));
        assert!(g.validate().is_empty());
        let bad = MapGrid { x_m: vec![0.0, 150.0], y_m: vec![1.0] };
        let e: Vec<String> = bad.validate().iter().map(|e| e.path.clone()).collect();
        assert_eq!(e, ["map.x", "map.y"]);
        let big = MapGrid { x_m: linear(-40.0, 40.0, 100), y_m: linear(4.0, 100.0, 100) };
        assert_eq!(big.validate()[0].path, "map");
        assert!(logarithmic(4.0, 100.0, 15).windows(2).all(|w| (w[1] / w[0] - 25f64.powf(1.0 / 14.0)).abs() < 1e-12));
    }

}
