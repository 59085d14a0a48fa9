//! Runs the stages in order, reports progress, and caches each stage's output so that an edit
//! re-runs only what it invalidates (a wheel-wear edit must not recompute the ground).
//!
//! Each stage is a pure function of a part of the scenario plus the outputs of earlier stages. Its
//! cache key is the JSON of exactly that part, so a stage re-runs when, and only when, an input it
//! reads has changed (earlier stages' outputs are covered by their own keys, which are folded in).

use crate::dynamics::{self, ContactOutput};
use crate::error::ChainError;
use crate::geometry::{self, GeometryOutput};
use crate::results::Results;
use crate::roughness::{self, ForceRecord, ReceptanceOutput, RoughnessOutput};
use crate::scenario::{RailReceptanceSource, Scenario};
use std::sync::Arc;

/// Stage 2's receptances for `s` computed from scratch, for callers without a [`Chain`] (the CLI's
/// `receptance` probe, checks): with `rail_receptance = ground_model` the R_R comes from stage 3's
/// track on the ground, handed down as the chain does.
pub fn stage2_receptances(s: &Scenario, plain_hertz_constant: f64) -> Result<ReceptanceOutput, ChainError> {
    match s.numerics.roughness.rail_receptance {
        RailReceptanceSource::MovingTrack => roughness::receptances(s, plain_hertz_constant),
        RailReceptanceSource::GroundModel => roughness::receptances_with_rail(s, plain_hertz_constant, crate::ground::ground_rail_receptance(s)?),
    }
}

/// Progress of a run: the stage now running, the fraction of the whole chain done (0..1) and the
/// fraction of that stage done (0..1). Fractions follow the work: each stage's share is its share of
/// the scenario's estimated work (scenario/cost.rs), and stage 3 reports the frequencies it has
/// solved (transfer functions, then dynamic loads) as it goes.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    pub stage: &'static str,
    pub fraction: f64,
    pub stage_fraction: f64,
}

/// The start of each stage in the chain's progress and its share of the estimated work.
struct Meter {
    shares: Vec<(&'static str, f64, f64)>,
}

impl Meter {
    fn new(s: &Scenario) -> Self {
        let c = crate::scenario::cost::estimate(s);
        let w = |names: &[&str]| c.stages.iter().filter(|x| names.contains(&x.stage)).map(|x| x.work_s).sum::<f64>();
        // The receptances and the roughness share stage 2's estimate.
        let stage2 = w(&["roughness"]);
        let parts = [
            ("geometry", w(&["geometry"])),
            ("dynamics", w(&["dynamics"])),
            ("receptance", 0.5 * stage2),
            ("roughness", 0.5 * stage2),
            ("ground", w(&["ground_transfer", "ground_train", "ground_loads", "plain_line"])),
        ];
        let total = parts.iter().map(|p| p.1).sum::<f64>().max(1e-12);
        let mut start = 0.0;
        let shares = parts
            .iter()
            .map(|&(n, x)| {
                let share = x / total;
                start += share;
                (n, start - share, share)
            })
            .collect();
        Self { shares }
    }

    fn at(&self, stage: &'static str, stage_fraction: f64) -> Progress {
        let f = stage_fraction.clamp(0.0, 1.0);
        let (start, share) = self.shares.iter().find(|s| s.0 == stage).map_or((1.0, 0.0), |s| (s.1, s.2));
        Progress { stage, fraction: (start + share * f).min(1.0), stage_fraction: f }
    }
}

/// A cached stage output with the key of the inputs it was computed from.
#[derive(Clone)]
struct Slot<T> {
    key: String,
    value: T,
}

/// One cache slot per stage (a clone shares the stage 3 and map caches' `Arc`s and copies the rest).
#[derive(Default, Clone)]
struct Cache {
    geometry: Option<Slot<GeometryOutput>>,
    contact: Option<Slot<ContactOutput>>,
    receptance: Option<Slot<ReceptanceOutput>>,
    roughness: Option<Slot<RoughnessOutput>>,
    /// Stage 3 keeps its own sub-stage caches (transfer functions, train geometry).
    ground: crate::ground::GroundCache,
    /// The map's transfer functions for its span of distances.
    map: crate::ground::map::MapCache,
    /// The free field averaged over the building's footprint (physical method).
    footprint: Option<Slot<Arc<crate::ground::footprint::FootprintAverage>>>,
}

/// Runs the chain; keep one per session to benefit from its cache. A clone starts with a copy of
/// the cache (a warm chain for another thread).
#[derive(Clone)]
pub struct Chain {
    cache: Cache,
    clock: fn() -> f64,
}

/// Milliseconds from an arbitrary origin, from the platform's monotonic clock.
#[cfg(not(target_arch = "wasm32"))]
pub fn native_clock_ms() -> f64 {
    use std::sync::OnceLock;
    use std::time::Instant;
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64() * 1e3
}

impl Default for Chain {
    fn default() -> Self {
        #[cfg(not(target_arch = "wasm32"))]
        let clock: fn() -> f64 = native_clock_ms;
        // No monotonic clock without the browser's; the worker passes `performance.now`.
        #[cfg(target_arch = "wasm32")]
        let clock: fn() -> f64 = || 0.0;
        Self::with_clock(clock)
    }
}

impl Chain {
    /// A chain with an empty cache and the given clock [ms].
    pub fn with_clock(clock: fn() -> f64) -> Self {
        Self { cache: Cache::default(), clock }
    }

    /// Validates the scenario and runs every stage that exists; a stage not implemented yet is absent
    /// from the results, never faked.
    pub fn run(&mut self, scenario: &Scenario, progress: &mut dyn FnMut(Progress)) -> Result<Results, ChainError> {
        self.run_with(scenario, progress, &mut |_| {})
    }

    /// [`Chain::run`], handing over the results of stages 0–2 (geometry, contact, receptance,
    /// roughness; no ground) to `partial` as soon as they exist, before stage 3 starts — so that a
    /// front end can draw them while the ground is computed. `partial` is not called when the chain
    /// fails before stage 3.
    pub fn run_with(
        &mut self,
        scenario: &Scenario,
        progress: &mut dyn FnMut(Progress),
        partial: &mut dyn FnMut(&Results),
    ) -> Result<Results, ChainError> {
        self.run_stages(scenario, progress, partial, true)
    }

    /// Stages 0–2 only (geometry, contact, receptance, equivalent roughness; no ground), cached as in
    /// [`Chain::run`]: what the mitigation study's fast mode reruns to check its premise.
    pub fn run_to_roughness(&mut self, scenario: &Scenario) -> Result<Results, ChainError> {
        self.run_stages(scenario, &mut |_| {}, &mut |_| {}, false)
    }

    /// [`Chain::run_with`], stopping after stage 2 unless `ground`.
    fn run_stages(
        &mut self,
        scenario: &Scenario,
        progress: &mut dyn FnMut(Progress),
        partial: &mut dyn FnMut(&Results),
        ground: bool,
    ) -> Result<Results, ChainError> {
        let errors = scenario.validate();
        if !errors.is_empty() {
            return Err(ChainError::Invalid(errors));
        }
        let t0 = (self.clock)();
        let mut results = Results::new(scenario.clone());
        for w in scenario.speed_warnings() {
            results.warn("ground", w);
        }
        if scenario.track.measures.floating_slab.is_some() {
            results.warn("dynamics", "track.measures.floating_slab: stage 1's moving track cannot carry a continuous slab, so stages 1–2 run with the sleepers and the ballast; the slab acts in stage 3 only");
        }
        let s = scenario;
        let clock = self.clock;
        let c = &mut self.cache;

        let meter = Meter::new(s);
        // Natively the transfer functions (and a physical building's foundation stiffness) depend
        // on none of stages 0–2: they are computed on the second thread beside those serial
        // stages. Not in the browser's one-thread worker, whose partial results after stage 2
        // paint first, nor when stage 2 takes R_R from the ground model (it needs them itself).
        let prefetch = ground && !cfg!(target_arch = "wasm32") && s.numerics.roughness.rail_receptance == RailReceptanceSource::MovingTrack;
        let Cache { geometry: geometry_cache, contact: contact_cache, receptance: receptance_cache, roughness: roughness_cache, ground: ground_cache, .. } = c;
        let (prefetch_cache, ground_cache) = if prefetch { (Some(ground_cache), None) } else { (None, Some(ground_cache)) };
        let stages_0_2 = || -> Result<(), ChainError> {
            progress(meter.at("geometry", 0.0));
            let geo_key = key_of(&(&s.wheel, s.vehicle.wheel_radius, &s.crossing.geometry, s.crossing.moveable_point, &s.numerics.geometry, s.excitation.geometry_key()));
            let geometry = cached(geometry_cache, geo_key.clone(), "geometry", &mut results, clock, || geometry::stage(s))?;
            let crossing = s.excitation.discrete == crate::scenario::DiscreteSource::Crossing;
            if geometry.dip.is_none() && !s.crossing.moveable_point && crossing {
                results.warn("geometry", "no wing-to-nose transfer inside numerics.geometry's x range: the dip descriptors are absent");
            }

            // Stage 1, or the imported force that replaces it.
            progress(meter.at("dynamics", 0.0));
            let (force, hertz_constant, force_key) = match &s.imported_force {
                None => {
                    let key = key_of(&(
                        &geo_key,
                        s.speed,
                        &s.vehicle,
                        &s.track.vi_rail,
                        &s.track.measures,
                        &s.contact,
                        s.crossing.running_direction,
                        &s.numerics.dynamics,
                    ));
                    let contact = cached(contact_cache, key.clone(), "dynamics", &mut results, clock, || {
                        dynamics::run_with_progress(s, &geometry, &mut |f| progress(meter.at("dynamics", f)))
                    })?;
                    for w in &contact.warnings {
                        results.warn("dynamics", w.clone());
                    }
                    let force = ForceRecord::from_contact(&contact)?;
                    let c_h = contact.hertz_constant;
                    results.contact = Some(contact);
                    (force, c_h, key)
                }
                Some(history) => {
                    let (c_h, warnings) = dynamics::plain_hertz_constant(s, Some(&geometry));
                    for w in warnings {
                        results.warn("dynamics", w);
                    }
                    (ForceRecord::from_history(history)?, c_h, key_of(history))
                }
            };
            results.geometry = Some(geometry);

            // Stage 2: the linear twin, then eq. (3).
            progress(meter.at("receptance", 0.0));
            // R_R from the ground model (seed Fig. 3c) needs stage 3's transfer functions first.
            let ground_rail = match s.numerics.roughness.rail_receptance {
                RailReceptanceSource::MovingTrack => None,
                RailReceptanceSource::GroundModel => {
                    let Some(ground_cache) = ground_cache else {
                        return Err(ChainError::stage("receptance", "the transfer functions are being prefetched beside stage 2, which needs them (ground-model R_R)"));
                    };
                    let (t, computed) = crate::ground::transfer_functions(s, ground_cache, clock)?;
                    if let Some(ms) = computed {
                        results.timing_ms.insert("ground_transfer".into(), ms);
                    }
                    Some(t)
                }
            };
            let rec_key = key_of(&(
                &s.vehicle,
                &s.track.vi_rail,
                &s.track.measures,
                s.numerics.dynamics.vehicle_dofs,
                s.numerics.dynamics.car_body,
                s.numerics.roughness.frequency_resolution,
                s.numerics.roughness.max_frequency,
                hertz_constant.to_bits(),
                s.numerics.roughness.rail_receptance,
                ground_rail.as_ref().map(|_| crate::ground::rail_receptance_key(s)),
            ));
            let receptance = cached(receptance_cache, rec_key.clone(), "receptance", &mut results, clock, || match &ground_rail {
                None => roughness::receptances(s, hertz_constant),
                Some(t) => roughness::receptances_with_rail(s, hertz_constant, crate::ground::stage2_rail_receptance(s, t)?),
            })?;
            progress(meter.at("roughness", 0.0));
            let rough_key = key_of(&(&force_key, &rec_key, s.speed, s.averaging_time().to_bits(), &s.numerics.roughness));
            let rough = cached(roughness_cache, rough_key, "roughness", &mut results, clock, || {
                roughness::equivalent_roughness(s, &force, &receptance)
            })?;
            for w in &rough.warnings {
                results.warn("roughness", w.clone());
            }
            results.receptance = Some(receptance);
            results.roughness = Some(rough);
            Ok(())
        };
        let (prefetched, stages) = crate::parallel::beside(move || prefetch_cache.and_then(|gc| prefetch_ground(s, gc, clock)), stages_0_2);
        stages?;
        if let Some(Some(ms)) = prefetched {
            // Computed in this run: stage 3 counts it as computed, not as a cache hit.
            results.timing_ms.insert("ground_transfer".into(), ms);
        }
        results.timing_ms.insert("total".into(), (self.clock)() - t0);
        partial(&results);
        if !ground {
            return Ok(results);
        }
        self.ground_building_assessment(scenario, &mut results, &mut |f| progress(meter.at("ground", f)))?;
        progress(Progress { stage: "done", fraction: 1.0, stage_fraction: 1.0 });
        results.timing_ms.insert("total".into(), (self.clock)() - t0);
        Ok(results)
    }
}

/// What stage 3 will ask for first, computed ahead into `cache`: the transfer functions of the
/// scenario stage 3 sees and, for a physical building with a mass, the foundation's stiffness over
/// their bands (its own cache). The time of the transfer functions when they were computed here;
/// `None` when they were cached or failed (stage 3 then meets the same error itself).
fn prefetch_ground(scenario: &Scenario, cache: &mut crate::ground::GroundCache, clock: fn() -> f64) -> Option<f64> {
    let at_joint = stage3_at_source(scenario);
    let s = at_joint.as_ref().unwrap_or(scenario);
    let (t, computed) = crate::ground::transfer_functions(s, cache, clock).ok()?;
    if let (Some(lo), Some(hi)) = (t.bands.first(), t.bands.last()) {
        crate::building::foundation::stiffness_over_bands(s, lo.centre, hi.centre);
    }
    computed
}

impl Chain {
    /// Stage 3 and the assessment for `scenario`, driven by the equivalent roughness and contact
    /// stiffness of `baseline`'s stages 0–2 instead of its own (the seed's hybrid premise, §4.2: the
    /// roughness hardly depends on the track): about one stage-3 run. The results carry `baseline`'s
    /// geometry, contact, receptance and roughness.
    pub fn run_ground_from(&mut self, scenario: &Scenario, baseline: &Results) -> Result<Results, ChainError> {
        let errors = scenario.validate();
        if !errors.is_empty() {
            return Err(ChainError::Invalid(errors));
        }
        let t0 = (self.clock)();
        let mut results = Results::new(scenario.clone());
        results.geometry = baseline.geometry.clone();
        results.contact = baseline.contact.clone();
        results.receptance = baseline.receptance.clone();
        results.roughness = baseline.roughness.clone();
        self.ground_building_assessment(scenario, &mut results, &mut |_| {})?;
        results.timing_ms.insert("total".into(), (self.clock)() - t0);
        Ok(results)
    }

    /// Stage 3, with the dynamic part when stages 1–2 produced an equivalent roughness and a contact
    /// stiffness, and the quasi-static part alone otherwise.
    fn run_ground(&mut self, scenario: &Scenario, results: &mut Results, progress: &mut dyn FnMut(f64)) -> Result<(), ChainError> {
        progress(0.0);
        let at_joint = stage3_at_source(scenario);
        let scenario = at_joint.as_ref().unwrap_or(scenario);
        let dynamic = dynamic_input(scenario, results);
        // The transfer functions may have been computed before stage 2 in this run (ground-model R_R):
        // then they count as computed here, not as a cache hit.
        let early = results.timing_ms.get("ground_transfer").copied();
        let run = crate::ground::ground_response_with_progress(scenario, dynamic, &mut self.cache.ground, self.clock, progress)?;
        let mut total = early.unwrap_or(0.0);
        for (name, ms) in &run.timing_ms {
            if early.is_some() && name == "ground_transfer" {
                continue;
            }
            results.timing_ms.insert(name.clone(), *ms);
            total += ms;
        }
        results.timing_ms.insert("ground".into(), total);
        results.cached.extend(run.cached.into_iter().filter(|n| early.is_none() || n != "ground_transfer"));
        for w in run.warnings {
            results.warn("ground", w);
        }
        if let Some(w) = results.roughness.as_ref().and_then(|r| inherited_roughness_flags(r, &run.output)) {
            results.warn("ground", w);
        }
        results.ground = Some(run.output);
        results.plain_line = run.plain_line;
        Ok(())
    }
}

impl Chain {
    /// Everything after stage 2: stage 3 (with the footprint's average), the building step and the
    /// assessment, in that order (a run and the fast mode of a mitigation alike).
    fn ground_building_assessment(&mut self, scenario: &Scenario, results: &mut Results, progress: &mut dyn FnMut(f64)) -> Result<(), ChainError> {
        let average = self.ground_and_footprint(scenario, results, progress)?;
        run_building(scenario, results, self.clock, average.clone());
        run_assessment(scenario, results, self.clock, average.as_ref());
        Ok(())
    }

    /// Stage 3 and, for the physical method, the ground's free field averaged over the building's
    /// footprint (its kinematic interaction), timed as `ground_footprint` and cached; `None` for the
    /// table methods or without them. The average needs only the transfer functions: natively it
    /// runs on a second thread beside the rest of stage 3 (the loads, the train, the record), in
    /// the browser's worker before it.
    fn ground_and_footprint(&mut self, scenario: &Scenario, results: &mut Results, progress: &mut dyn FnMut(f64)) -> Result<Option<Arc<crate::ground::footprint::FootprintAverage>>, ChainError> {
        use crate::ground::footprint;
        let Some(b) = scenario.receiver.building.as_ref().filter(|b| b.method == crate::scenario::BuildingMethod::Physical) else {
            self.run_ground(scenario, results, progress)?;
            return Ok(None);
        };
        let at_joint = stage3_at_source(scenario);
        let s = at_joint.as_ref().unwrap_or(scenario);
        let key = footprint::key(s, &b.footprint);
        if let Some(slot) = self.cache.footprint.as_ref().filter(|slot| slot.key == key) {
            let average = slot.value.clone();
            self.run_ground(scenario, results, progress)?;
            results.timing_ms.insert("ground_footprint".into(), 0.0);
            results.cached.push("ground_footprint".into());
            return Ok(Some(average));
        }
        // The transfer functions first, with the share of stage 3's progress they have there (a
        // transfer computed here counts as stage 3's, as one computed before stage 2 does).
        let clock = self.clock;
        let (m1, _) = crate::ground::ground_milestones(s);
        let (t, computed) = crate::ground::transfer_functions_with_progress(s, &mut self.cache.ground, clock, &mut |f| progress(f * m1))?;
        if let Some(ms) = computed {
            results.timing_ms.insert("ground_transfer".into(), ms);
        }
        let fp = &b.footprint;
        let (average, ground) = crate::parallel::beside(
            || {
                let t0 = clock();
                (Arc::new(footprint::average(&t, s, fp)), clock() - t0)
            },
            || self.run_ground(scenario, results, progress),
        );
        ground?;
        let Some((average, ms)) = average else { return Ok(None) };
        results.timing_ms.insert("ground_footprint".into(), ms);
        self.cache.footprint = Some(Slot { key, value: average.clone() });
        Ok(Some(average))
    }
}

/// The scenario stage 3 sees for a rail joint away from x = 0: every wheelset meets it as it meets
/// the crossing, so the receiver is placed relative to the joint. `None` when nothing moves.
fn stage3_at_source(s: &Scenario) -> Option<Scenario> {
    let p = source_position(s);
    (p != 0.0).then(|| {
        let mut moved = s.clone();
        moved.receiver.along_track -= p;
        moved
    })
}

/// Where along the track the discrete source acts [m]: a rail joint's position, else 0 (as
/// [`stage3_at_source`] places it for the single run). A wheel flat's impacts are placed by the
/// map itself ([`crate::ground::map_flat`]), around the scenario's receiver.
fn source_position(s: &Scenario) -> f64 {
    if s.excitation.discrete == crate::scenario::DiscreteSource::RailJoint {
        s.excitation.rail_joint.position_m
    } else {
        0.0
    }
}

/// What stage 3's dynamic part needs from stages 1–2: the equivalent roughness and k_H from stage 2's
/// contact receptance R_C = 1/k_H (present for stage 1 and imported forces); `None` without them.
fn dynamic_input<'a>(scenario: &Scenario, results: &'a Results) -> Option<crate::ground::DynamicInput<'a>> {
    let kh = results.receptance.as_ref().and_then(|r| r.contact.first()).map(|rc| 1.0 / rc[0][0].re);
    match (&results.roughness, kh) {
        (Some(r), Some(kh)) if kh.is_finite() && kh > 0.0 => {
            let crossing_time_s = crossing_time(results.contact.as_ref(), scenario.imported_force.as_ref());
            Some(crate::ground::DynamicInput { roughness: r, contact_stiffness: kh, crossing_time_s })
        }
        _ => None,
    }
}

impl Chain {
    /// The single run of [`Chain::run`] and the map of its scenario on `grid` (issue 12): every grid
    /// point from one wavenumber–frequency solution, with the same stages 1–2. `progress` follows the
    /// run, then the map (stage `map`).
    pub fn run_map(
        &mut self,
        scenario: &Scenario,
        grid: &crate::ground::map::MapGrid,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<(Results, crate::ground::map::VibrationMap), ChainError> {
        self.run_map_metric(scenario, grid, None, progress)
    }

    /// [`Chain::run_map`] with an assessment metric (its key, `crate::assessment::METRICS`) on
    /// every grid point too: each point's time history synthesized and assessed as the single run
    /// does at its receiver.
    pub fn run_map_metric(
        &mut self,
        scenario: &Scenario,
        grid: &crate::ground::map::MapGrid,
        metric: Option<&str>,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<(Results, crate::ground::map::VibrationMap), ChainError> {
        self.map_with(scenario, grid, metric, true, progress)
    }

    /// [`Chain::run_map_metric`] without the single run's stage 3 and assessment: the results hold
    /// stages 0–2 only, what the map needs (the app's map worker, whose results show the single run
    /// already; `crossvib map` runs it to compare).
    pub fn map_only(
        &mut self,
        scenario: &Scenario,
        grid: &crate::ground::map::MapGrid,
        metric: Option<&str>,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<(Results, crate::ground::map::VibrationMap), ChainError> {
        self.map_with(scenario, grid, metric, false, progress)
    }

    /// The map of `grid` after stages 0–2 and, with `whole_run`, the single run's stage 3 and
    /// assessment: progress gives the run the first half (a tenth without stage 3).
    fn map_with(
        &mut self,
        scenario: &Scenario,
        grid: &crate::ground::map::MapGrid,
        metric: Option<&str>,
        whole_run: bool,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<(Results, crate::ground::map::VibrationMap), ChainError> {
        // The metric is the assessment's, evaluated on each point's time history by the ground's map.
        let metric = crate::assessment::map::check_request(grid, metric)?;
        let start = if whole_run { 0.5 } else { 0.1 };
        let results = self.run_beside_span(scenario, grid, whole_run, &mut |p| progress(Progress { fraction: start * p.fraction, ..p }))?;
        let t0 = (self.clock)();
        let map = crate::ground::map::compute_at_source(scenario, dynamic_input(scenario, &results), grid, source_position(scenario), metric.as_ref().map(|m| m as &dyn crate::ground::map::PointMetric), &mut self.cache.map, &mut |f| {
            progress(Progress { stage: "map", fraction: start + (1.0 - start) * f, stage_fraction: f })
        })?;
        let mut results = results;
        results.timing_ms.insert("map".into(), (self.clock)() - t0);
        Ok((results, map))
    }
}

impl Chain {
    /// The single run of a map, with the span's transfer functions computed beside it on another
    /// thread when the map cache does not hold them (they need nothing of the run; natively only).
    #[cfg(not(target_arch = "wasm32"))]
    fn run_beside_span(&mut self, scenario: &Scenario, grid: &crate::ground::map::MapGrid, ground: bool, progress: &mut dyn FnMut(Progress)) -> Result<Results, ChainError> {
        // An invalid scenario is refused before anything starts, the span included.
        if self.cache.map.holds(scenario, grid) || !scenario.validate().is_empty() {
            return self.run_stages(scenario, progress, &mut |_| {}, ground);
        }
        let (span, results) =
            crate::parallel::beside(|| crate::ground::map::span_transfer(scenario, grid, &mut |_| {}), || self.run_stages(scenario, progress, &mut |_| {}, ground));
        if let Some(span) = span {
            self.cache.map.insert(span?);
        }
        results
    }

    #[cfg(target_arch = "wasm32")]
    fn run_beside_span(&mut self, scenario: &Scenario, _: &crate::ground::map::MapGrid, ground: bool, progress: &mut dyn FnMut(Progress)) -> Result<Results, ChainError> {
        self.run_stages(scenario, progress, &mut |_| {}, ground)
    }
}

/// When the leading wheelset is at the crossing (x = 0), from the first sample of the force record
/// [s]: from stage 1's uniform motion x(t), or t = 0 of an imported force history (its time axis
/// puts the crossing at t = 0).
fn crossing_time(contact: Option<&crate::dynamics::ContactOutput>, imported: Option<&crate::scenario::ForceHistory>) -> f64 {
    if let Some(c) = contact {
        let (Some((&t0, &t1)), Some((&x0, &x1))) = (c.t_s.first().zip(c.t_s.last()), c.x_m.first().zip(c.x_m.last())) else { return 0.0 };
        let v = (x1 - x0) / (t1 - t0);
        let t = -x0 / v;
        return if t.is_finite() { t } else { 0.0 };
    }
    imported.and_then(|h| h.time.first()).map_or(0.0, |t0| -t0)
}

/// The building step (after stage 3, before the assessment): the transfer to the floor and the room
/// when the scenario has `receiver.building`, timed as `building`.
pub fn run_building(scenario: &Scenario, results: &mut Results, clock: fn() -> f64, average: Option<Arc<crate::ground::footprint::FootprintAverage>>) {
    let Some(g) = results.ground.as_ref() else { return };
    let t0 = clock();
    let Some(run) = crate::building::transfer_averaged(scenario, g, average) else { return };
    let mut out = run.output;
    if let Some(h) = &out.floor_time_history {
        let max_db = |tau: f64| {
            let m = crate::assessment::running::max_of(&crate::assessment::running::exponential_running_rms(&run.pressure_a_pa, h.dt(), tau));
            (m > 0.0).then(|| 20.0 * (m / crate::building::physical::PRESSURE_REFERENCE).log10())
        };
        out.ground_borne_noise.la_max_slow_db = max_db(1.0);
        out.ground_borne_noise.la_max_fast_db = max_db(0.125);
    }
    results.building = Some(out);
    results.timing_ms.insert("building".into(), clock() - t0);
}

/// An assessment of a floor's time history says so in its notes (in place of the free-field note).
pub fn mark_indoors(a: &mut crate::assessment::Assessment, at: &str) {
    a.notes.retain(|n| !n.starts_with("Vertical ground-surface velocity at the receiver"));
    a.notes.insert(0, format!("Vertical floor velocity {at}, through the building transfer of `building`: the criteria read indoor values."));
}

/// The assessment (after stage 3): the standards' metrics and verdicts from `ground.time_history`,
/// when stage 3 produced one, or, with a building, from the floor's time history (indoors) with the
/// free field's beside it. A record the assessment cannot read gives a warning, not a failure.
/// `average` is the physical method's footprint average (the building's own, for the plain line's
/// indoor table).
pub fn run_assessment(scenario: &Scenario, results: &mut Results, clock: fn() -> f64, average: Option<&Arc<crate::ground::footprint::FootprintAverage>>) {
    let Some(h) = results.ground.as_ref().and_then(|g| g.time_history.as_ref()) else {
        return;
    };
    let t0 = clock();
    // One set of weighting responses for the record, its parts (the plain line's table) and the
    // floor's records (they pad to the ground's FFT length).
    let responses = crate::assessment::weighting::Responses::default();
    // The record is the whole excitation; with the plain line the table has each part alone (at
    // the free field), assessed beside the whole record.
    // With a building the floor's record is assessed beside the free field's too.
    let floor = results.building.as_ref().and_then(|b| Some((b.floor_time_history.as_ref()?, b.worst()?.floor_natural_frequency_hz)));
    let (mut free, (part_values, indoor)) = crate::parallel::join(
        || crate::assessment::assess_with(h, &scenario.assessment, &responses),
        || {
            let parts = results.plain_line.as_ref().map(|_| crate::assessment::plain_line::part_values(h, &scenario.assessment, &responses));
            (parts, floor.map(|(fh, fe)| (crate::assessment::assess_with(fh, &scenario.assessment, &responses), fe)))
        },
    );
    if let (Ok(a), Some(p), Some(values)) = (free.as_mut(), results.plain_line.as_mut(), part_values) {
        match values.map(|v| crate::assessment::plain_line::excess_rows(a, v)) {
            Ok(table) => {
                // With a building, the table the verdicts read is indoors; the free field's stays beside it.
                match crate::assessment::plain_line::excess_table_indoors(h, scenario, &responses, average) {
                    None => p.metrics = table,
                    Some(Ok(indoors)) => (p.metrics, p.metrics_free_field) = (indoors, table),
                    Some(Err(e)) => {
                        p.metrics_free_field = table;
                        results.warnings.push(crate::results::Warning { stage: "assessment".into(), message: format!("no indoor plain-line metrics: {e}") });
                    }
                }
                a.notes.push("The whole excitation: the crossing and the plain line's roughness (excitation.roughness); plain_line.metrics has the crossing alone, the plain line alone and the excess.".into());
            }
            Err(e) => results.warnings.push(crate::results::Warning { stage: "assessment".into(), message: format!("no plain-line metrics: {e}") }),
        }
    }
    match (free, indoor) {
        (Err(e), _) => results.warn("assessment", format!("no assessment: {e}")),
        (Ok(a), None) => results.assessment = Some(a),
        // The floor's record (the ground's and 1 s of ringing) pads to the ground's FFT length:
        // the weightings' tables are shared.
        (Ok(a), Some((indoor, fe))) => match indoor {
            Ok(mut indoor) => {
                let storey = scenario.receiver.building.as_ref().map_or(0, |b| b.storey);
                results.assessment_at = format!("indoors (floor of storey {storey}, f_e = {} Hz)", crate::format::sig(fe, 3));
                mark_indoors(&mut indoor, &results.assessment_at);
                if let Some(b) = results.building.as_mut() {
                    b.ground_borne_noise.fta_dba = indoor.value("fta_ground_borne_noise_dba");
                }
                results.assessment = Some(indoor);
                results.assessment_free_field = Some(a);
            }
            Err(e) => {
                results.warn("assessment", format!("no indoor assessment ({e}): the assessment is the free field's"));
                results.assessment = Some(a);
            }
        },
    }
    results.timing_ms.insert("assessment".into(), clock() - t0);
}

/// The ground bands whose dynamic part rests on equivalent-roughness bands stage 2 flagged, where that
/// part carries a noticeable share of the level (within 10 dB of the total), in plain words.
fn inherited_roughness_flags(r: &crate::roughness::RoughnessOutput, g: &crate::ground::GroundOutput) -> Option<String> {
    let half = 10f64.powf(1.0 / 20.0);
    // Frequency ranges [v/λ_upper, v/λ_lower] of the flagged wavelength bands.
    let flagged: Vec<(f64, f64)> =
        r.band_frequency_hz.iter().zip(&r.band_flagged).filter(|(_, f)| **f).map(|(fc, _)| (fc / half, fc * half)).collect();
    let bands: Vec<String> = g
        .band_hz
        .iter()
        .enumerate()
        .filter(|&(i, &fc)| {
            let (lo, hi) = (fc / half, fc * half);
            let overlaps = flagged.iter().any(|(a, b)| lo < *b && hi > *a);
            let matters = g.dynamic_db.get(i).zip(g.total_db.get(i)).is_some_and(|(d, t)| *d > t - 10.0);
            overlaps && matters
        })
        .map(|(_, &fc)| crate::signal::Band::containing(fc).label())
        .collect();
    (!bands.is_empty()).then(|| {
        format!(
            "ground levels in the {} Hz band(s) are uncertain: their dynamic part comes from equivalent-roughness bands that stage 2 flagged as unreliable (see its warning)",
            bands.join(", ")
        )
    })
}

/// Runs `compute` unless `slot` already holds the output for `key`; records the time under `name`.
fn cached<T: Clone>(
    slot: &mut Option<Slot<T>>,
    key: String,
    name: &str,
    results: &mut Results,
    clock: fn() -> f64,
    compute: impl FnOnce() -> Result<T, ChainError>,
) -> Result<T, ChainError> {
    if let Some(s) = slot.as_ref().filter(|s| s.key == key) {
        results.timing_ms.insert(name.to_string(), 0.0);
        results.cached.push(name.to_string());
        return Ok(s.value.clone());
    }
    let t = clock();
    let value = compute()?;
    results.timing_ms.insert(name.to_string(), clock() - t);
    *slot = Some(Slot { key, value: value.clone() });
    Ok(value)
}

/// The cache key of a set of serialisable inputs.
fn key_of<T: serde::Serialize + ?Sized>(parts: &T) -> String {
    serde_json::to_string(parts).unwrap_or_default()
}

#[cfg(test)]
#[path = "chain_stage2_ground_tests.rs"]
mod stage2_ground_tests;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_crossing_time_follows_the_wheels_motion_or_the_imported_time_axis() {
        // Facing: from x = −2 m at 20 m/s, the crossing (x = 0) is 0.1 s after the first sample; the
        // trailing move comes from +3 m at −20 m/s (0.15 s), whatever the record's own time origin.
        let contact = |t0: f64, x0: f64, v: f64| crate::dynamics::ContactOutput { t_s: vec![t0, t0 + 0.5], x_m: vec![x0, x0 + 0.5 * v], ..Default::default() };
        assert!((crossing_time(Some(&contact(0.0, -2.0, 20.0)), None) - 0.1).abs() < 1e-12);
        assert!((crossing_time(Some(&contact(7.0, 3.0, -20.0)), None) - 0.15).abs() < 1e-12);
        let h = crate::scenario::ForceHistory { time: vec![-0.25, 0.0, 0.25], force: vec![1.0; 3] };
        assert_eq!(crossing_time(None, Some(&h)), 0.25);
        assert_eq!(crossing_time(None, None), 0.0);
    }

    #[test]
    fn invalid_scenario_runs_nothing() {
        let s = Scenario { speed: f64::NAN, ..Scenario::default() };
        let mut chain = Chain::default();
        let mut calls = 0;
        let r = chain.run(&s, &mut |_| calls += 1);
        assert!(matches!(r, Err(ChainError::Invalid(ref e)) if e[0].path == "speed"));
        assert_eq!(calls, 0);
    }

    /// A wheel edit re-runs the geometry; a soil edit serves it (and stages 1–2) from the cache.
    #[test]
    fn geometry_is_cached_by_its_inputs() {
        let mut chain = Chain::default();
        let mut s = Scenario::default();
        let first = chain.run(&s, &mut |_| {}).unwrap();
        assert!(first.geometry.as_ref().is_some_and(|g| g.dip.is_some()));
        assert!(first.cached.is_empty());
        s.soil[0].shear_wave_speed += 10.0;
        let second = chain.run(&s, &mut |_| {}).unwrap();
        assert_eq!(second.cached, ["geometry", "dynamics", "receptance", "roughness"]);
        assert_eq!(second.geometry, first.geometry);
        s.wheel.lateral_offset = 0.002;
        let third = chain.run(&s, &mut |_| {}).unwrap();
        // The ground's transfer functions and train transfer do not depend on the wheel.
        assert_eq!(third.cached, ["receptance", "ground_transfer", "ground_train"]);
        assert!(third.ground.is_some() && third.timing_ms.get("ground_transfer") == Some(&0.0));
        assert_ne!(third.geometry, first.geometry);
    }

    /// Issue 14: the fractions follow the work (not fixed steps): they never decrease, stage 3
    /// reports intermediate values while it solves its frequencies, and they end at 1.
    #[test]
    fn progress_follows_the_work_within_stage_3() {
        let mut seen: Vec<Progress> = Vec::new();
        let mut s = Scenario::default();
        s.vehicle.vehicles = 2;
        Chain::default().run(&s, &mut |p| seen.push(p)).unwrap();
        assert!(seen.windows(2).all(|w| w[1].fraction >= w[0].fraction - 1e-12), "fractions decrease");
        let ground: Vec<f64> = seen.iter().filter(|p| p.stage == "ground").map(|p| p.stage_fraction).collect();
        let inner = ground.iter().filter(|f| **f > 0.05 && **f < 0.95).count();
        assert!(inner >= 20, "{} intermediate stage-3 fractions: {ground:?}", inner);
        assert_eq!(seen.last().map(|p| (p.stage, p.fraction)), Some(("done", 1.0)));
        // The ground's share is its share of the estimated work (most of the run).
        let start = seen.iter().find(|p| p.stage == "ground").unwrap().fraction;
        assert!(start > 0.05 && start < 0.5, "ground starts at {start}");
    }

    /// Stage 1 reports the time steps it has integrated: fractions rising through (0, 1), and the
    /// chain's overall fraction inside stage 1's share.
    #[test]
    fn progress_follows_the_time_steps_within_stage_1() {
        let mut seen: Vec<Progress> = Vec::new();
        Chain::default().run(&Scenario::default(), &mut |p| seen.push(p)).unwrap();
        let dynamics: Vec<&Progress> = seen.iter().filter(|p| p.stage == "dynamics").collect();
        let inner = dynamics.iter().filter(|p| p.stage_fraction > 0.05 && p.stage_fraction < 0.95).count();
        assert!(inner >= 50, "{inner} intermediate stage-1 fractions");
        assert!(dynamics.windows(2).all(|w| w[1].stage_fraction > w[0].stage_fraction || w[0].stage_fraction == 0.0));
        let next = seen.iter().find(|p| p.stage == "receptance").unwrap().fraction;
        assert!(dynamics.iter().all(|p| p.fraction <= next + 1e-12));
        assert!(dynamics.last().unwrap().fraction > dynamics[1].fraction);
    }

    #[test]
    fn valid_scenario_echoes_itself() {
        let mut chain = Chain::default();
        let r = chain.run(&Scenario::default(), &mut |_| {}).unwrap();
        assert_eq!(r.scenario, Scenario::default());
        assert!(r.timing_ms.contains_key("total"));
    }

    #[test]
    fn stages_run_in_order_and_are_cached_on_what_they_read() {
        let mut chain = Chain::default();
        let mut stages = Vec::new();
        let s = Scenario::default();
        let r = chain.run(&s, &mut |p| stages.push(p.stage)).unwrap();
        stages.dedup(); // stage 3 reports its progress many times
        assert_eq!(stages, ["geometry", "dynamics", "receptance", "roughness", "ground", "done"]);
        assert!(r.geometry.is_some() && r.contact.is_some() && r.receptance.is_some() && r.roughness.is_some());
        assert!(r.cached.is_empty());
        assert!(r.warnings.iter().any(|w| w.stage == "roughness"), "low bands are flagged");
        // The same scenario again: everything from the cache.
        let again = chain.run(&s, &mut |_| {}).unwrap();
        assert_eq!(again.cached, ["geometry", "dynamics", "receptance", "roughness", "ground_transfer", "ground_train"]);
        assert_eq!(again.roughness, r.roughness);
        assert_eq!(again.warnings, r.warnings);
        // A new speed re-runs stage 1 and eq. (3), not the geometry or the receptances.
        let faster = Scenario { speed: 30.0, ..s.clone() };
        let f = chain.run(&faster, &mut |_| {}).unwrap();
        assert_eq!(f.cached, ["geometry", "receptance", "ground_transfer"]);
        // A softer ballast re-runs stage 1 and stage 2, not the geometry.
        let mut soft = s.clone();
        soft.track.vi_rail.ballast_stiffness *= 0.5;
        // (The ground's train transfer was last computed for the other speed: one slot per sub-stage.)
        assert_eq!(chain.run(&soft, &mut |_| {}).unwrap().cached, ["geometry", "ground_transfer"]);
        // The ground receiver changes only the averaging time of the roughness levels.
        let mut far = soft.clone();
        far.receiver.distance = 32.0;
        assert_eq!(chain.run(&far, &mut |_| {}).unwrap().cached, ["geometry", "dynamics", "receptance"]);
    }

    /// `numerics.roughness.rail_receptance = ground_model`: stage 3's transfer functions run before
    /// stage 2 (counted once, not as a cache hit), R_R is the ground model's (the same as computed
    /// without the chain's cache), and the option and the ground's inputs are in stage 2's key.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn ground_model_rail_receptance_runs_the_ground_transfer_first_and_is_cached_on_it() {
        let mut chain = Chain::default();
        let mut s = Scenario::default();
        s.numerics.roughness.rail_receptance = RailReceptanceSource::GroundModel;
        let mut stages = Vec::new();
        let r = chain.run(&s, &mut |p| stages.push(p.stage)).unwrap();
        stages.dedup(); // stage 3 reports its progress many times
        assert_eq!(stages, ["geometry", "dynamics", "receptance", "roughness", "ground", "done"]);
        assert!(r.cached.is_empty(), "{:?}", r.cached);
        assert!(r.timing_ms.get("ground_transfer").is_some_and(|&t| t > 0.0));
        let rec = r.receptance.as_ref().unwrap();
        assert_eq!(rec.rail_source, RailReceptanceSource::GroundModel);
        let fresh = stage2_receptances(&s, rec.hertz_constant).unwrap();
        assert_eq!(rec.rail, fresh.rail);
        // R_R does not depend on the receiver: stage 2 stays cached while the transfer re-runs.
        let mut far = s.clone();
        far.receiver.distance = 32.0;
        let f = chain.run(&far, &mut |_| {}).unwrap();
        assert_eq!(f.cached, ["geometry", "dynamics", "receptance"]);
        assert_eq!(f.receptance.as_ref().unwrap().rail, stage2_receptances(&far, rec.hertz_constant).unwrap().rail);
        // A ground edit or the option itself re-runs stage 2.
        let mut soft = far.clone();
        soft.soil[0].shear_wave_speed = 150.0;
        assert_eq!(chain.run(&soft, &mut |_| {}).unwrap().cached, ["geometry", "dynamics"]);
        let moving = Scenario { receiver: soft.receiver.clone(), soil: soft.soil.clone(), ..Scenario::default() };
        let m = chain.run(&moving, &mut |_| {}).unwrap();
        assert_eq!(m.cached, ["geometry", "dynamics", "ground_transfer", "ground_train"]);
        assert_eq!(m.receptance.unwrap().rail_source, RailReceptanceSource::MovingTrack);
    }

    /// The partial results come once, before stage 3, with stages 0–2 as in the final results.
    #[test]
    fn partial_results_hold_stages_0_to_2_before_the_ground() {
        let mut chain = Chain::default();
        let mut events: Vec<String> = Vec::new();
        let mut partials: Vec<Results> = Vec::new();
        let events_cell = std::cell::RefCell::new(&mut events);
        let r = chain
            .run_with(&Scenario::default(), &mut |p| events_cell.borrow_mut().push(p.stage.to_string()), &mut |r| {
                events_cell.borrow_mut().push("partial".into());
                partials.push(r.clone());
            })
            .unwrap();
        events.dedup(); // stage 3 reports its progress many times
        assert_eq!(events, ["geometry", "dynamics", "receptance", "roughness", "partial", "ground", "done"]);
        let p = &partials[0];
        assert!(p.ground.is_none() && r.ground.is_some());
        assert_eq!((&p.geometry, &p.contact, &p.receptance, &p.roughness), (&r.geometry, &r.contact, &r.receptance, &r.roughness));
        assert_eq!(p.scenario, r.scenario);
        assert!(p.warnings.iter().all(|w| w.stage != "ground"));
        // An invalid scenario runs nothing, partial included.
        let bad = Scenario { speed: -1.0, ..Scenario::default() };
        let mut called = false;
        assert!(chain.run_with(&bad, &mut |_| {}, &mut |_| called = true).is_err());
        assert!(!called);
    }

    #[test]
    fn an_imported_force_replaces_stage_1() {
        let mut chain = Chain::default();
        let base = chain.run(&Scenario::default(), &mut |_| {}).unwrap();
        let contact = base.contact.clone().unwrap();
        let history = crate::scenario::ForceHistory { time: contact.t_s.clone(), force: contact.force_n[0].clone() };
        let s = Scenario { imported_force: Some(history), ..Scenario::default() };
        let r = Chain::default().run(&s, &mut |_| {}).unwrap();
        assert!(r.contact.is_none() && r.roughness.is_some());
        let (a, b) = (base.roughness.unwrap(), r.roughness.unwrap());
        for (x, y) in a.band_level_db_re_1um.iter().zip(&b.band_level_db_re_1um) {
            assert!((x - y).abs() < 0.05, "{x} vs {y}");
        }
    }

    #[test]
    fn unresolved_and_inherited_uncertainties_of_the_ground_are_warned_about() {
        let r = Chain::default().run(&Scenario::default(), &mut |_| {}).unwrap();
        let ground: Vec<&str> = r.warnings.iter().filter(|w| w.stage == "ground").map(|w| w.message.as_str()).collect();
        // 80 km/h: the evanescent quasi-static field at 16 m sinks below the quadrature's noise floor.
        assert!(ground.iter().any(|w| w.contains("noise floor")), "{ground:?}");
        // The flagged low roughness bands (2.8–5.6 Hz) reach the ground's 2.5–6.3 Hz bands.
        let inherited = ground.iter().find(|w| w.contains("flagged")).expect("inherited flags");
        assert!(inherited.contains("2.5, 3.15, 4, 5, 6.3 Hz"), "{inherited}");
        assert!(!inherited.contains(" 8,") && !inherited.contains("10"), "{inherited}");
    }

    #[test]
    fn a_speed_near_the_soils_wave_speed_is_warned_about() {
        let mut s = crate::scenario::presets::find("soil-soft").unwrap().scenario();
        s.speed = 70.0;
        let r = Chain::default().run(&s, &mut |_| {}).unwrap();
        assert!(r.warnings.iter().any(|w| w.stage == "ground" && w.message.contains("Rayleigh-wave speed")), "{:?}", r.warnings);
        let r = Chain::default().run(&Scenario::default(), &mut |_| {}).unwrap();
        assert!(!r.warnings.iter().any(|w| w.message.contains("Rayleigh-wave speed")));
    }
}
