//! Stage 3 assembled: transfer functions over frequency (cached), their inverse transforms for the
//! train's geometry, the dynamic contact forces of every wheelset, and the band levels at the
//! receiver.
//!
//! Geometry: the crossing is at x = 0, wheelset j (offset a_j behind the leading one) is at
//! x = c t − a_j, the receiver at (x_r, d) with x_r = `receiver.along_track`, d = `receiver.distance`
//! on the side of rail 1 (y = +l). The equivalent roughness sits at the crossing, so wheelset k meets
//! it with the delay τ_k = a_k / c: r_k(ω) = u1(ω) e^{−iωτ_k} on rail 1 (u2 = 0).
//!
//! * Dynamic part: the contact forces of all wheelsets solve [A_V + A_T + A_C] P = r (vehicle,
//!   moving-load track receptances between all contacts at the train speed, Hertz springs; the
//!   stationary ones would be off by up to 3 dB in force near P2 at 160 km/h); the force of wheelset j caused
//!   by the roughness at wheelset k acts where wheelset j is when k is at the crossing,
//!   x = a_k − a_j, and reaches the receiver through the stationary rail-to-receiver transfer.
//!   That is an approximation: the exact moving-load field, (1/2π)∫ H̃(β, ω) P(ω + βc) e^{iβX} dβ,
//!   spreads each force component over ω ± βc (a Doppler smearing of ≈ ±c/c_R, ±13 % at
//!   80 km/h on this soil); it is neglected because the impact forces act within a metre or so of
//!   the crossing. The contact forces themselves do use the moving-load receptances.
//! * Quasi-static part: every wheel load P0 moving at c, U(ω) = ũ_g(β = ω/c) P0 Σ_j e^{−iω(x_r+a_j)/c}/c.
//! * Levels: V = iωU; band energies 2∫|V|² df, summed over the two parts (their relative phase
//!   is not defined by the hybrid method); L = 10 log10(E/(T v_ref²)).

use super::banded::BandedLu;
use super::energy::{cosine_sum_energy, delayed_sum_energy, difference_terms, polar, DelayedSumWeights, FreqGrid, PolarSeries};
use super::layered::LayeredSoil;
use super::track::TrackModel;
use super::transfer::{FrequencySolution, MovingGrid, QuasiStatic, TransferSetup};
use super::vehicle::{ContactReceptance, FreeWheelsets};
use super::{GroundOutput, Transfer};
use crate::error::ChainError;
use crate::receptance::{Matrix2, TabulatedReceptance};
use crate::roughness::RoughnessOutput;
use crate::scenario::{GroundNumerics, GroundVehicle, ReceiverSide, Scenario};
use crate::signal::Band;
use nalgebra::DMatrix;
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// Track coupling between wheelsets further apart than this is neglected [m].
pub(crate) const COUPLING_LENGTH: f64 = 60.0;

/// The frequency-domain transfer functions: one β-domain solution per log-spaced frequency. Depends
/// on the soil, the continuous track, the receiver distance and the ground numerics only.
#[derive(Debug, Clone)]
pub struct GroundTransfer {
    pub grid: FreqGrid,
    pub bands: Vec<Band>,
    pub solutions: Vec<FrequencySolution>,
    /// The rail-to-receiver transfer's grid: `grid` below the multi-modal range, denser above; the
    /// solutions there that are not in `solutions` are receiver-only.
    pub receiver_grid: FreqGrid,
    receiver_solutions: Vec<Source>,
}

/// Where a receiver-grid frequency's solution lives.
#[derive(Debug, Clone)]
enum Source {
    Main(usize),
    Own(Box<FrequencySolution>),
}

impl GroundTransfer {
    pub fn compute(s: &Scenario) -> Result<Self, ChainError> {
        Self::compute_with_progress(s, &mut |_| {})
    }

    /// [`GroundTransfer::compute`], reporting the fraction of its frequencies solved (0..1).
    /// With a building by the physical method, the solves also make the mean receiver kernel over
    /// its footprint's band across the track ([`super::footprint::band`]), from the same look-ups.
    pub fn compute_with_progress(s: &Scenario, progress: &mut dyn FnMut(f64)) -> Result<Self, ChainError> {
        let d = s.receiver.distance;
        Self::compute_span_with(s, d, d, super::footprint::band(s), progress)
    }

    /// The transfer functions for receivers from `near` to `far` metres from the centre line (the
    /// map's): the wavenumbers reach as far as the nearest receiver needs, and the denser receiver
    /// grid starts where the farthest needs it. With near = far = the receiver distance this is
    /// [`GroundTransfer::compute`].
    pub fn compute_span(s: &Scenario, near: f64, far: f64, progress: &mut dyn FnMut(f64)) -> Result<Self, ChainError> {
        Self::compute_span_with(s, near, far, None, progress)
    }

    /// [`GroundTransfer::compute_span`] with the band (near, far) [m] of a mean receiver kernel.
    fn compute_span_with(s: &Scenario, near: f64, far: f64, band: Option<(f64, f64)>, progress: &mut dyn FnMut(f64)) -> Result<Self, ChainError> {
        let n = &s.numerics.ground;
        // Receiver five surface wavelengths away and more: denser transfer grid from there on.
        let cs = s.soil.iter().map(|l| l.shear_wave_speed).fold(f64::INFINITY, f64::min);
        let Some(grids) = n.frequencies(GroundNumerics::dense_from(cs, far)) else {
            return Err(ChainError::stage("ground", "numerics.ground: no one-third-octave band between min_band and max_band"));
        };
        let mut setup = transfer_setup(s)?;
        setup.distance = near;
        setup.band = band.map(|(near, far)| super::transfer::ReceiverBand { near, far, main_below_hz: grids.dense_from });
        let (bands, freqs, own) = (grids.bands.clone(), &grids.main, &grids.receiver_only);
        let total = (freqs.len() + own.len()).max(1) as f64;
        let solutions = solve_each(&setup, freqs, false, &mut |k| progress(k as f64 / total))?;
        let mut rf = Vec::new();
        let mut rs = Vec::new();
        for (i, &f) in freqs.iter().enumerate() {
            if grids.receiver_uses_main(f) {
                rf.push(f);
                rs.push(Source::Main(i));
            }
        }
        let done = freqs.len();
        for (f, sol) in own.iter().zip(solve_each(&setup, own, true, &mut |k| progress((done + k) as f64 / total))?) {
            rf.push(*f);
            rs.push(Source::Own(Box::new(sol)));
        }
        Ok(Self { grid: FreqGrid::new(freqs.clone()), bands, solutions, receiver_grid: FreqGrid::new(rf), receiver_solutions: rs })
    }

    /// The solutions of the receiver grid, in order.
    pub fn receiver_solutions(&self) -> impl Iterator<Item = &FrequencySolution> {
        self.receiver_solutions.iter().map(move |s| match s {
            Source::Main(i) => &self.solutions[*i],
            Source::Own(b) => b.as_ref(),
        })
    }
}

/// The track on the scenario's ground, as the transfer functions solve it.
pub fn transfer_setup(s: &Scenario) -> Result<TransferSetup, ChainError> {
    Ok(TransferSetup {
        soil: LayeredSoil::from_scenario(&s.soil, s.soil_base)?,
        track: TrackModel::from_track(&s.track),
        coupling: s.track.motiv.ground_coupling,
        distance: s.receiver.distance,
        numerics: s.numerics.ground.clone(),
        rigid_ground: false,
        band: None,
    })
}

/// Stage 2's R_R from the track on the ground (seed Fig. 3c; `numerics.roughness.rail_receptance =
/// ground_model`): the stationary receptances [[same, other], [other, same]] [m/N] of a unit load on
/// one rail at the transfer functions' frequencies, continued log-uniformly (same ratio) by extra
/// solutions down to stage 2's first frequency Δf and up to its last, so that nothing is held
/// constant beyond the ground stage's bands. R_R does not depend on the receiver distance.
pub fn stage2_rail_receptance(s: &Scenario, t: &GroundTransfer) -> Result<TabulatedReceptance, ChainError> {
    let r = &s.numerics.roughness;
    let n = (r.max_frequency / r.frequency_resolution).floor();
    let (f_lo, f_hi) = (r.frequency_resolution, n * r.frequency_resolution);
    let grid = t.grid.frequencies();
    let (Some(&g0), Some(&g1)) = (grid.first(), grid.last()) else {
        return Err(ChainError::stage("ground", "no transfer frequencies for the rail receptance"));
    };
    let ratio = grid.get(1).map_or(f64::NAN, |g| g / g0);
    if !(ratio > 1.0 && ratio.is_finite() && f_lo > 0.0 && f_hi >= f_lo) {
        return Err(ChainError::stage("ground", "rail receptance: frequency grids are degenerate"));
    }
    let matrix = |(same, other): (C, C)| Matrix2::new(same, other, other, same);
    let setup = transfer_setup(s)?;
    let extra = |f: f64| setup.solve(2.0 * PI * f).map(|sol| (f, matrix(sol.rail_receptance(0.0))));
    let mut below = Vec::new();
    let mut f = g0;
    while f > f_lo * (1.0 + 1e-9) {
        f = (f / ratio).max(f_lo);
        below.push(f);
    }
    let mut above = Vec::new();
    let mut f = g1;
    while f < f_hi * (1.0 - 1e-9) {
        f = (f * ratio).min(f_hi);
        above.push(f);
    }
    let mut rows: Vec<(f64, Matrix2)> = below.into_iter().rev().map(extra).collect::<Result<_, _>>()?;
    rows.extend(grid.iter().zip(&t.solutions).map(|(&f, sol)| (f, matrix(sol.rail_receptance(0.0)))));
    for f in above {
        rows.push(extra(f)?);
    }
    if rows.iter().any(|(_, m)| !m.is_finite()) {
        return Err(ChainError::stage("ground", "rail receptance of the track on the ground is not finite"));
    }
    let (f_hz, values) = rows.into_iter().unzip();
    Ok(TabulatedReceptance { f_hz, values })
}

/// The rail-to-receiver transfers of one receiver position (x_r along the track, on one side, at the
/// transfer functions' distance or a kernel's): H(X, rail) at every receiver offset
/// X = |x_r − (a_k − a_j)| of the axle layout, stored as ratios to the direct path
/// H_ref = H(x_r, crossing rail) per receiver-grid frequency.
#[derive(Debug, Clone)]
pub struct ReceiverPath {
    xs: Vec<f64>,
    ratio: Vec<(PolarSeries, PolarSeries)>,
    h_ref: PolarSeries,
    h_ref_values: Vec<C>,
}

/// (rail 1, rail 2) transfers as seen from the receiver's side: on the plain-rail side (y = −d) the
/// crossing rail is the far one, so the two swap (the track is symmetric about its centre line).
pub fn on_side(side: ReceiverSide, (h1, h2): (C, C)) -> (C, C) {
    match side {
        ReceiverSide::CrossingRail => (h1, h2),
        ReceiverSide::PlainRail => (h2, h1),
    }
}

impl ReceiverPath {
    /// The distinct receiver offsets |x_r|, |x_r − (a_k − a_j)| [m] of an axle layout.
    pub fn offsets(a: &[f64], x_r: f64) -> Vec<f64> {
        let mut x = vec![x_r.abs()];
        for &aj in a {
            for &ak in a {
                x.push((x_r - (ak - aj)).abs());
            }
        }
        distinct(x)
    }

    /// From the transfers `h(i, k)` = (rail 1, rail 2) [m/N] on the receiver's side at receiver-grid
    /// frequency i and offset `xs[k]` (from [`ReceiverPath::offsets`], which holds |x_r|).
    pub fn new(t: &GroundTransfer, xs: Vec<f64>, x_r: f64, mut h: impl FnMut(usize, usize) -> (C, C)) -> Result<Self, ChainError> {
        Self::with_polar(t, xs, x_r, |i, k| {
            let (h1, h2) = h(i, k);
            (h1, [polar(h1), polar(h2)])
        })
    }

    /// [`ReceiverPath::new`] from each transfer's polar form (ln|h|, arg h) of (rail 1, rail 2), with
    /// rail 1's value: the ratios to H_ref are differences of logarithms and phases, so a caller
    /// whose paths share transfers (a map's) takes the logarithms and phases once for all.
    pub fn with_polar(t: &GroundTransfer, xs: Vec<f64>, x_r: f64, mut h: impl FnMut(usize, usize) -> (C, [(f64, f64); 2])) -> Result<Self, ChainError> {
        let k_ref = index_of(&xs, x_r.abs()).ok_or_else(|| ChainError::stage("ground", "receiver offsets do not hold the receiver"))?;
        let nf = t.receiver_grid.frequencies().len();
        let mut h_ref_values = Vec::with_capacity(nf);
        let mut h_ref_polar = Vec::with_capacity(nf);
        let mut parts = vec![[Vec::with_capacity(nf), Vec::with_capacity(nf)]; xs.len()];
        for (i, f) in t.receiver_grid.frequencies().iter().enumerate() {
            let (href, [r, _]) = h(i, k_ref);
            if href.norm() == 0.0 || !href.is_finite() {
                return Err(ChainError::stage("ground", format!("rail-to-receiver transfer vanishes at {f:.2} Hz")));
            }
            h_ref_values.push(href);
            h_ref_polar.push(r);
            for (k, p) in parts.iter_mut().enumerate() {
                let (_, rails) = h(i, k);
                for (series, (m, a)) in p.iter_mut().zip(rails) {
                    series.push((m - r.0, a - r.1));
                }
            }
        }
        Ok(Self {
            xs,
            ratio: parts.into_iter().map(|[p, q]| (PolarSeries::from_polar(p.into_iter()), PolarSeries::from_polar(q.into_iter()))).collect(),
            h_ref: PolarSeries::from_polar(h_ref_polar.into_iter()),
            h_ref_values,
        })
    }

    /// The scenario's receiver, from the transfer functions' own receiver kernels.
    pub fn of_scenario(t: &GroundTransfer, s: &Scenario) -> Result<Self, ChainError> {
        let x_r = s.receiver.along_track;
        let xs = Self::offsets(&s.vehicle.axle_offsets(), x_r);
        let sols: Vec<&FrequencySolution> = t.receiver_solutions().collect();
        let offsets = xs.clone();
        Self::new(t, xs, x_r, |i, k| on_side(s.receiver.side, sols[i].receiver(offsets[k])))
    }

    /// H_ref at the receiver-grid frequencies [m/N].
    pub fn direct(&self) -> &[C] {
        &self.h_ref_values
    }
}

/// What the train transfer needs that does not depend on the speed: the receiver path of the axle
/// layout, the stationary point receptance, and the β grids and Filon weights of the moving-load
/// receptances. Depends on the transfer functions, the axle layout and the receiver position, so a
/// speed edit (the common one) reuses it.
#[derive(Debug, Clone)]
pub struct TrainLayout {
    offsets: Vec<f64>,
    deltas: Vec<f64>,
    receiver: ReceiverPath,
    point_receptance: Vec<[C; 2]>,
    moving: Vec<MovingGrid>,
}

impl TrainLayout {
    pub fn compute(t: &GroundTransfer, s: &Scenario) -> Result<Self, ChainError> {
        let a = s.vehicle.axle_offsets();
        let mut d = Vec::new();
        for &aj in &a {
            for &ak in &a {
                if (aj - ak).abs() <= COUPLING_LENGTH {
                    d.push(ak - aj);
                }
            }
        }
        let deltas = distinct(d);
        let nf = t.solutions.len();
        let mut point_receptance = Vec::with_capacity(nf);
        let mut moving = Vec::with_capacity(nf);
        for (k, sol) in t.solutions.iter().enumerate() {
            let (same, other) = sol.rail_receptance(0.0);
            point_receptance.push([same, other]);
            moving.push(MovingGrid::new(&t.solutions, k, &deltas));
        }
        Ok(Self { offsets: a, deltas, receiver: ReceiverPath::of_scenario(t, s)?, point_receptance, moving })
    }
}

/// The transfer functions evaluated for one train geometry, speed and receiver position.
#[derive(Debug, Clone)]
pub struct TrainTransfer {
    /// Wheelset offsets a_j [m], leading first.
    pub offsets: Vec<f64>,
    /// Distinct signed track offsets a_k − a_j within the coupling length [m] and the moving-load rail
    /// receptances (same rail, other rail) per frequency at the train speed.
    deltas: Vec<f64>,
    rail: Vec<(PolarSeries, PolarSeries)>,
    /// The rail-to-receiver transfers of the receiver position.
    pub receiver: ReceiverPath,
    /// Stationary point receptance of the track on the ground (same rail, other rail) [m/N].
    pub point_receptance: Vec<[C; 2]>,
    /// Quasi-static receiver response per unit wheel load at β = ω/c.
    pub quasi_static: Vec<QuasiStatic>,
}

fn distinct(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-9);
    v
}

fn index_of(v: &[f64], x: f64) -> Option<usize> {
    v.iter().position(|y| (y - x).abs() <= 1e-9)
}

impl TrainTransfer {
    pub fn compute(t: &GroundTransfer, s: &Scenario) -> Result<Self, ChainError> {
        Self::with_layout(t, &TrainLayout::compute(t, s)?, s)
    }

    /// The speed-dependent part on a layout computed for the same transfer functions, axle layout
    /// and receiver position.
    pub fn with_layout(t: &GroundTransfer, layout: &TrainLayout, s: &Scenario) -> Result<Self, ChainError> {
        let nf = t.solutions.len();
        if layout.moving.len() != nf {
            return Err(ChainError::stage("ground", "train layout and transfer functions disagree on the frequencies"));
        }
        let deltas = &layout.deltas;
        let mut rail_vals = vec![(Vec::with_capacity(nf), Vec::with_capacity(nf)); deltas.len()];
        let mut quasi_static = Vec::with_capacity(nf);
        for (sol, grid) in t.solutions.iter().zip(&layout.moving) {
            for (i, (same, other)) in grid.receptances(&t.solutions, s.speed, deltas).into_iter().enumerate() {
                rail_vals[i].0.push(same);
                rail_vals[i].1.push(other);
            }
            quasi_static.push(sol.quasi_static(s.speed));
        }
        Ok(Self {
            offsets: layout.offsets.clone(),
            deltas: deltas.clone(),
            rail: rail_vals.iter().map(|(p, q)| (PolarSeries::new(p), PolarSeries::new(q))).collect(),
            receiver: layout.receiver.clone(),
            point_receptance: layout.point_receptance.clone(),
            quasi_static,
        })
    }
}

/// Band energies [m²/s] of the two parts, and which quasi-static bands are below the noise floor.
#[derive(Debug, Clone, PartialEq)]
pub struct Energies {
    pub quasi_static: Vec<f64>,
    pub quasi_static_below_noise: Vec<bool>,
    pub dynamic: Option<Vec<f64>>,
}

/// Quasi-static band energies of the moving axle loads. A band whose value is within 3× of the
/// estimated quadrature error is replaced by that error's energy (an upper bound) and flagged.
pub fn quasi_static_energy(t: &GroundTransfer, tt: &TrainTransfer, s: &Scenario) -> (Vec<f64>, Vec<bool>) {
    let c = s.speed;
    let p0 = s.static_wheel_load();
    let mags: Vec<C> = tt.quasi_static.iter().map(|q| C::new(q.value.norm(), 0.0)).collect();
    let noise: Vec<C> = tt.quasi_static.iter().map(|q| C::new(q.noise.max(1e-300), 0.0)).collect();
    let (mag, noi) = (PolarSeries::new(&mags), PolarSeries::new(&noise));
    let tau: Vec<f64> = tt.offsets.iter().map(|a| a / c).collect();
    let terms = difference_terms(&tau);
    let nw = tau.len() as f64;
    let res = s.numerics.ground.quasi_static_resolution;
    let mut energy = Vec::with_capacity(t.bands.len());
    let mut flags = Vec::with_capacity(t.bands.len());
    for band in &t.bands {
        let n = (((band.upper - band.lower) / res).ceil() as usize).max(50);
        let f: Vec<f64> = (0..=n).map(|i| band.lower + (band.upper - band.lower) * i as f64 / n as f64).collect();
        let locs: Vec<(usize, f64)> = f.iter().map(|&f| t.grid.locate(f)).collect();
        let amp = |series: &PolarSeries| -> Vec<f64> {
            f.iter()
                .zip(&locs)
                .map(|(&f, &loc)| {
                    let w = 2.0 * PI * f;
                    let u = series.magnitude_at(loc) * p0 / c;
                    w * w * u * u
                })
                .collect()
        };
        let (a, an) = (amp(&mag), amp(&noi));
        let trap = |y: &[f64]| 2.0 * nw * y.windows(2).zip(f.windows(2)).map(|(y, x)| 0.5 * (y[0] + y[1]) * (x[1] - x[0])).sum::<f64>();
        let (e_inc, e_noise) = (trap(&a), trap(&an));
        if e_inc <= 9.0 * e_noise {
            energy.push(e_noise);
            flags.push(true);
        } else {
            energy.push(cosine_sum_energy(&f, &a, &terms, std::slice::from_ref(band))[0].max(0.0));
            flags.push(false);
        }
    }
    (energy, flags)
}

/// Equivalent roughness and the linearised contact stiffness that drive the dynamic loads.
#[derive(Debug, Clone, Copy)]
pub struct DynamicInput<'a> {
    pub roughness: &'a RoughnessOutput,
    /// Linearised Hertz stiffness k_H [N/m] (stage 1's `linear_stiffness_n_per_m`).
    pub contact_stiffness: f64,
    /// When the leading wheelset is at the crossing (x = 0), in the time base of the force record
    /// behind `roughness` (from its first sample) [s]: the time history puts its origin there.
    pub crossing_time_s: f64,
}

/// Dynamic band energies: contact forces of every wheelset from the equivalent roughness, then the
/// receiver velocity.
pub fn dynamic_energy(
    t: &GroundTransfer,
    tt: &TrainTransfer,
    s: &Scenario,
    input: DynamicInput,
    vehicle: &dyn ContactReceptance,
) -> Result<Vec<f64>, ChainError> {
    let d = dynamic_amplitudes(t, tt, s, input, vehicle)?;
    Ok(d.band_energies(&t.bands))
}

/// The dynamic receiver velocity V(f) = e^{i arg H_ref(f)} Σ_k B_k(f) e^{−i2πf τ_k}: B_k is the
/// velocity [m] (per unit frequency, continuous-transform scaling) caused by the roughness met by
/// wheelset k with |H_ref| in place of the direct rail-to-receiver transfer H_ref, in the time base
/// of the force record (the roughness's own), at the roughness frequencies within the bands.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicAmplitudes {
    /// Frequencies [Hz] (the roughness grid's within the ground bands).
    pub f_hz: Vec<f64>,
    /// B_k(f) per wheelset k [m/s · s].
    pub b: Vec<Vec<C>>,
    /// Delays τ_k = a_k / c [s].
    pub tau: Vec<f64>,
    /// e^{i arg H_ref(f)}, common to every wheelset (it does not change the energies).
    pub transfer_phase: Vec<C>,
}

impl DynamicAmplitudes {
    /// Band energies 2∫_band |V|² df [m²/s], the amplitudes linear between the frequencies.
    pub fn band_energies(&self, bands: &[Band]) -> Vec<f64> {
        delayed_sum_energy(&self.f_hz, &self.b, &self.tau, bands)
    }

    /// [`DynamicAmplitudes::band_energies`] with the weights of its frequencies, delays and bands
    /// made beforehand (`DelayedSumWeights::new(&self.f_hz, &self.tau, bands)`).
    pub fn band_energies_with(&self, w: &DelayedSumWeights) -> Vec<f64> {
        w.energies(&self.b)
    }
}

/// The amplitudes B_k of [`DynamicAmplitudes`]: contact forces of every wheelset from the
/// equivalent roughness, then the receiver velocity (with the rail-to-receiver transfer's phase).
pub fn dynamic_amplitudes(
    t: &GroundTransfer,
    tt: &TrainTransfer,
    s: &Scenario,
    input: DynamicInput,
    vehicle: &dyn ContactReceptance,
) -> Result<DynamicAmplitudes, ChainError> {
    dynamic_amplitudes_with_progress(t, tt, s, input, vehicle, &mut |_| {})
}

/// [`dynamic_amplitudes`], reporting the fraction of the force frequencies solved (0..1).
pub fn dynamic_amplitudes_with_progress(
    t: &GroundTransfer,
    tt: &TrainTransfer,
    s: &Scenario,
    input: DynamicInput,
    vehicle: &dyn ContactReceptance,
    progress: &mut dyn FnMut(f64),
) -> Result<DynamicAmplitudes, ChainError> {
    let forces = contact_forces_with_progress(t, tt, s, input, vehicle, progress)?;
    Ok(receiver_amplitudes(t, &tt.receiver, s.receiver.along_track, &forces))
}

/// The dynamic contact forces of every wheelset caused by the equivalent roughness met at each
/// wheelset, per roughness frequency within the bands. They do not depend on the receiver, so a map
/// of receivers solves them once.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactForces {
    /// Frequencies [Hz].
    pub f_hz: Vec<f64>,
    /// Per frequency, per roughness wheelset k, the forces on (rail 1, rail 2) of every wheelset j
    /// (`2 nw` values, j-major) for the roughness u1 at k [N·s].
    forces: Vec<Vec<Vec<C>>>,
    /// Wheelset offsets a_j [m] and delays τ_k = a_k / c [s].
    offsets: Vec<f64>,
    tau: Vec<f64>,
    /// With the plain line: per frequency, the forces (`2 nw`, j-major) for a unit roughness on
    /// rail 1 and on rail 2 met by every wheelset k with its delay, r_k = e^{−iωτ_k} [N/m].
    pub plain_line: Vec<[Vec<C>; 2]>,
}

impl ContactForces {
    /// The band energies' weights of these frequencies and delays, for
    /// [`DynamicAmplitudes::band_energies_with`] of every receiver's amplitudes.
    pub fn energy_weights(&self, bands: &[Band]) -> DelayedSumWeights {
        DelayedSumWeights::new(&self.f_hz, &self.tau, bands)
    }

    /// Wheelset offsets a_j [m].
    pub fn offsets(&self) -> &[f64] {
        &self.offsets
    }
}

/// The contact forces of [`ContactForces`]: [A_V + A_T + A_C] P = r for a unit roughness at each
/// wheelset, times the equivalent roughness.
pub fn contact_forces_with_progress(
    t: &GroundTransfer,
    tt: &TrainTransfer,
    s: &Scenario,
    input: DynamicInput,
    vehicle: &dyn ContactReceptance,
    progress: &mut dyn FnMut(f64),
) -> Result<ContactForces, ChainError> {
    contact_forces_of(t, tt, s, input, vehicle, false, progress)
}

/// [`contact_forces_with_progress`], with the plain line's forces too when `plain_line` (the same
/// factorised system, two more right-hand sides per frequency).
pub fn contact_forces_of(
    t: &GroundTransfer,
    tt: &TrainTransfer,
    s: &Scenario,
    input: DynamicInput,
    vehicle: &dyn ContactReceptance,
    plain_line: bool,
    progress: &mut dyn FnMut(f64),
) -> Result<ContactForces, ChainError> {
    let kh = input.contact_stiffness;
    if !(kh.is_finite() && kh > 0.0) {
        return Err(ChainError::stage("ground", format!("contact stiffness must be positive (got {kh})")));
    }
    let r = input.roughness;
    if r.f_hz.len() != r.u1_m.len() {
        return Err(ChainError::stage("ground", "roughness: f_hz and u1_m differ in length"));
    }
    let a = &tt.offsets;
    let nw = a.len();
    let per_vehicle = vehicle.contacts() / 2;
    if per_vehicle == 0 || !nw.is_multiple_of(per_vehicle) {
        return Err(ChainError::stage("ground", "vehicle model and train layout disagree on the number of wheelsets"));
    }
    let tau: Vec<f64> = a.iter().map(|a| a / s.speed).collect();
    let mut out = ContactForces { f_hz: Vec::new(), forces: Vec::new(), offsets: a.clone(), tau, plain_line: Vec::new() };
    let (f_lo, f_hi) = match (t.bands.first(), t.bands.last()) {
        (Some(b0), Some(b1)) => (b0.lower, b1.upper),
        _ => return Ok(out),
    };
    // Index of every pair's track offset.
    let mut dj = vec![vec![None; nw]; nw];
    for (j, dr) in dj.iter_mut().enumerate() {
        for k in 0..nw {
            let d = a[k] - a[j];
            dr[k] = if d.abs() <= COUPLING_LENGTH { index_of(&tt.deltas, d) } else { None };
        }
    }
    let n = 2 * nw;
    // Contacts couple through the track within the coupling length and through their own vehicle:
    // the system is banded in wheelset order (see `banded`).
    let mut half_band = 0;
    for (j, dr) in dj.iter().enumerate() {
        for (k, dk) in dr.iter().enumerate() {
            if dk.is_some() || j / per_vehicle == k / per_vehicle {
                half_band = half_band.max(j.abs_diff(k));
            }
        }
    }
    let band = 2 * half_band + 1;
    let mut lu = BandedLu::new(n, band, band);
    let n_freq = r.f_hz.len().max(1) as f64;
    for (i_freq, (&fq, &u1)) in r.f_hz.iter().zip(&r.u1_m).enumerate() {
        // Every 16 frequencies: a message per frequency would cost more than the work it reports.
        if i_freq % 16 == 0 {
            progress(i_freq as f64 / n_freq);
        }
        if !(fq >= f_lo && fq <= f_hi) {
            continue;
        }
        if !u1.is_finite() {
            return Err(ChainError::stage("ground", format!("equivalent roughness is not finite at {fq} Hz")));
        }
        let w = 2.0 * PI * fq;
        let loc = t.grid.locate(fq);
        let av = vehicle
            .contact_receptance(w)
            .ok_or_else(|| ChainError::stage("ground", format!("vehicle receptance undefined at {fq} Hz")))?;
        let rail: Vec<(C, C)> = tt.rail.iter().map(|(p, q)| (p.at(loc), q.at(loc))).collect();
        lu.clear();
        for (j, dr) in dj.iter().enumerate() {
            for (k, dk) in dr.iter().enumerate() {
                let vj = j / per_vehicle;
                for (sj, sk) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                    let (p, q) = (2 * j + sj, 2 * k + sk);
                    let mut v = match *dk {
                        Some(i) => {
                            if sj == sk {
                                rail[i].0
                            } else {
                                rail[i].1
                            }
                        }
                        None => C::default(),
                    };
                    if vj == k / per_vehicle {
                        let (lp, lq) = (p - 2 * per_vehicle * vj, q - 2 * per_vehicle * vj);
                        v += av[(lp, lq)];
                    }
                    if p == q {
                        v += 1.0 / kh;
                    }
                    lu.set(p, q, v);
                }
            }
        }
        if !lu.factor() {
            return Err(ChainError::stage("ground", format!("vehicle–track system is singular at {fq} Hz")));
        }
        let mut per_k = Vec::with_capacity(nw);
        for k in 0..nw {
            // The contact forces for a unit roughness at wheelset k.
            let mut column = vec![C::default(); n];
            column[2 * k] = C::new(1.0, 0.0);
            lu.solve(&mut column);
            for c in column.iter_mut() {
                *c *= u1;
            }
            per_k.push(column);
        }
        if plain_line {
            let rails = [0, 1].map(|rail| {
                let mut column = vec![C::default(); n];
                for (k, tk) in out.tau.iter().enumerate() {
                    column[2 * k + rail] = crate::signal::cis(-w * tk);
                }
                lu.solve(&mut column);
                column
            });
            out.plain_line.push(rails);
        }
        out.f_hz.push(fq);
        out.forces.push(per_k);
    }
    Ok(out)
}

/// The receiver velocity amplitudes B_k of [`DynamicAmplitudes`] from the contact forces, through
/// the receiver path of a receiver at `x_r` [m] along the track.
pub fn receiver_amplitudes(t: &GroundTransfer, path: &ReceiverPath, x_r: f64, forces: &ContactForces) -> DynamicAmplitudes {
    PathAtForces::new(t, path, forces).amplitudes(path, x_r, forces)
}

/// A receiver path's transfers at the force frequencies: |H_ref|, its phase and the ratios
/// H(X)/H_ref at every offset X of the path, interpolated once for all receivers on the path (a map
/// has one path for x and −x).
pub struct PathAtForces {
    href: Vec<f64>,
    phase: Vec<C>,
    /// `ratios[f · offsets + k]`: (rail 1, rail 2) at offset `path.xs[k]`.
    ratios: Vec<(C, C)>,
}

impl PathAtForces {
    pub fn new(t: &GroundTransfer, path: &ReceiverPath, forces: &ContactForces) -> Self {
        let nf = forces.f_hz.len();
        let mut out = Self { href: Vec::with_capacity(nf), phase: Vec::with_capacity(nf), ratios: Vec::with_capacity(nf * path.ratio.len()) };
        for &fq in &forces.f_hz {
            let rloc = t.receiver_grid.locate(fq);
            // |H_ref| in B_k, its phase apart: the energies interpolate B_k linearly between the
            // frequencies, which the propagation delay's turning phase would spoil.
            let href_c = path.h_ref.at(rloc);
            let href = href_c.norm();
            out.href.push(href);
            out.phase.push(if href > 0.0 { href_c / href } else { C::new(1.0, 0.0) });
            out.ratios.extend(path.ratio.iter().map(|(p, q)| (p.at(rloc), q.at(rloc))));
        }
        out
    }

    /// The amplitudes B_k at a receiver `x_r` [m] on `path` (the path these transfers are of).
    pub fn amplitudes(&self, path: &ReceiverPath, x_r: f64, forces: &ContactForces) -> DynamicAmplitudes {
        let a = &forces.offsets;
        let nw = a.len();
        let nk = path.ratio.len();
        // Index of every pair's receiver offset.
        let xj: Vec<Vec<usize>> =
            (0..nw).map(|j| (0..nw).map(|k| index_of(&path.xs, (x_r - (a[k] - a[j])).abs()).unwrap_or(0)).collect()).collect();
        let mut b: Vec<Vec<C>> = vec![Vec::with_capacity(forces.f_hz.len()); nw];
        for (fi, (&fq, per_k)) in forces.f_hz.iter().zip(&forces.forces).enumerate() {
            let w = 2.0 * PI * fq;
            let ratios = &self.ratios[fi * nk..(fi + 1) * nk];
            for (k, column) in per_k.iter().enumerate() {
                let mut sum = C::default();
                for j in 0..nw {
                    let (h1, h2) = ratios[xj[j][k]];
                    sum += h1 * column[2 * j] + h2 * column[2 * j + 1];
                }
                b[k].push(C::new(0.0, w) * self.href[fi] * sum);
            }
        }
        DynamicAmplitudes { f_hz: forces.f_hz.clone(), b, tau: forces.tau.clone(), transfer_phase: self.phase.clone() }
    }

    /// B_k of [`PathAtForces::amplitudes`] for the roughness met by wheelset `k` alone, with the
    /// transfer's phase e^{i arg H_ref}: a path need hold only the offsets |x_r − (a_k − a_j)| of
    /// that k (a wheel flat's, `discrete::flat_path_offsets`).
    pub fn amplitude_of(&self, path: &ReceiverPath, x_r: f64, forces: &ContactForces, k: usize) -> (Vec<C>, Vec<C>) {
        let a = &forces.offsets;
        let nk = path.ratio.len();
        let xj: Vec<usize> = a.iter().map(|aj| index_of(&path.xs, (x_r - (a[k] - aj)).abs()).unwrap_or(0)).collect();
        let b = forces
            .f_hz
            .iter()
            .zip(&forces.forces)
            .enumerate()
            .map(|(fi, (&fq, per_k))| {
                let ratios = &self.ratios[fi * nk..(fi + 1) * nk];
                let column = &per_k[k];
                let sum: C = xj.iter().enumerate().map(|(j, &x)| ratios[x].0 * column[2 * j] + ratios[x].1 * column[2 * j + 1]).sum();
                C::new(0.0, 2.0 * PI * fq) * self.href[fi] * sum
            })
            .collect();
        (b, self.phase.clone())
    }
}

/// A vehicle's contact receptances tabulated at the frequencies of the dynamic loads. They depend
/// on the vehicle alone, not on the speed or the roughness, and computing them is most of the
/// dynamic loads' time: the stage keeps the table across edits (see `GroundCache`). Frequencies
/// not in the table are computed by the model itself.
pub struct ReceptanceTable {
    model: Box<dyn ContactReceptance + Send + Sync>,
    omega: Vec<f64>,
    values: Vec<Option<DMatrix<C>>>,
}

impl ReceptanceTable {
    /// The receptances of `model` at the roughness frequencies `f_hz` [Hz] within the bands of `t`.
    pub fn new(model: Box<dyn ContactReceptance + Send + Sync>, t: &GroundTransfer, f_hz: &[f64]) -> Self {
        let (f_lo, f_hi) = match (t.bands.first(), t.bands.last()) {
            (Some(b0), Some(b1)) => (b0.lower, b1.upper),
            _ => (f64::INFINITY, f64::NEG_INFINITY),
        };
        let mut omega: Vec<f64> = f_hz.iter().filter(|&&f| f >= f_lo && f <= f_hi).map(|&f| 2.0 * PI * f).collect();
        omega.sort_by(f64::total_cmp);
        omega.dedup();
        let values = omega.iter().map(|&w| model.contact_receptance(w)).collect();
        Self { model, omega, values }
    }

    /// Whether the table holds exactly the frequencies that [`ReceptanceTable::new`] would take
    /// from `f_hz` for `t`.
    pub fn covers(&self, t: &GroundTransfer, f_hz: &[f64]) -> bool {
        let (f_lo, f_hi) = match (t.bands.first(), t.bands.last()) {
            (Some(b0), Some(b1)) => (b0.lower, b1.upper),
            _ => (f64::INFINITY, f64::NEG_INFINITY),
        };
        let mut it = f_hz.iter().filter(|&&f| f >= f_lo && f <= f_hi).map(|&f| 2.0 * PI * f);
        self.omega.iter().all(|&w| it.next().is_some_and(|x| x.to_bits() == w.to_bits())) && it.next().is_none()
    }
}

impl ContactReceptance for ReceptanceTable {
    fn contacts(&self) -> usize {
        self.model.contacts()
    }

    fn contact_receptance(&self, omega: f64) -> Option<DMatrix<C>> {
        match self.omega.binary_search_by(|w| w.total_cmp(&omega)) {
            Ok(i) => self.values[i].clone(),
            Err(_) => self.model.contact_receptance(omega),
        }
    }
}

/// Lowest level reported [dB]: below it a part is negligible whatever the reference.
pub const LEVEL_FLOOR_DB: f64 = -100.0;

/// Band levels [dB re `vref` m/s] of band energies over the averaging time `tavg` [s], floored
/// at [`LEVEL_FLOOR_DB`]; `dynamic_db` is empty without a dynamic part.
pub struct BandLevels {
    pub total_db: Vec<f64>,
    pub quasi_static_db: Vec<f64>,
    pub dynamic_db: Vec<f64>,
}

impl BandLevels {
    pub fn of(e: &Energies, tavg: f64, vref: f64) -> Self {
        let level = |e: f64| crate::signal::level_db(e.max(1e-300), tavg, vref).max(LEVEL_FLOOR_DB);
        let total_db = match &e.dynamic {
            Some(d) => e.quasi_static.iter().zip(d).map(|(q, d)| level(q + d)).collect(),
            None => e.quasi_static.iter().map(|&q| level(q)).collect(),
        };
        Self {
            total_db,
            quasi_static_db: e.quasi_static.iter().map(|&q| level(q)).collect(),
            dynamic_db: e.dynamic.as_ref().map(|d| d.iter().map(|&x| level(x)).collect()).unwrap_or_default(),
        }
    }
}

/// Levels from band energies.
pub fn output(t: &GroundTransfer, tt: &TrainTransfer, s: &Scenario, e: &Energies) -> GroundOutput {
    let tavg = s.averaging_time();
    let vref = s.receiver.velocity_reference.value();
    let l = BandLevels::of(e, tavg, vref);
    GroundOutput {
        distance_m: s.receiver.distance,
        side: s.receiver.side,
        band_hz: t.bands.iter().map(|b| b.centre).collect(),
        total_db: l.total_db,
        quasi_static_db: l.quasi_static_db,
        dynamic_db: l.dynamic_db,
        reference_m_per_s: vref,
        averaging_time_s: tavg,
        transfer: Transfer { f_hz: t.receiver_grid.frequencies().to_vec(), displacement_m_per_n: tt.receiver.h_ref_values.clone() },
        rail_receptance_f_hz: t.grid.frequencies().to_vec(),
        quasi_static_below_noise: e.quasi_static_below_noise.clone(),
        rail_receptance_m_per_n: tt.point_receptance.clone(),
        vehicle_model: String::new(),
        time_history: None,
    }
}

/// The vehicle model used for the dynamic loads.
pub fn vehicle_model(s: &Scenario) -> (Box<dyn ContactReceptance + Send + Sync>, &'static str) {
    use crate::scenario::VehicleDofs;
    match s.numerics.ground.vehicle {
        GroundVehicle::Bounce14 => (Box::new(crate::dynamics::VehicleModel::new(&s.vehicle, VehicleDofs::Bounce14)), "14-DOF vertical vehicle"),
        GroundVehicle::Full17 => (Box::new(crate::dynamics::VehicleModel::new(&s.vehicle, VehicleDofs::Full17)), "17-DOF vertical vehicle"),
        GroundVehicle::FreeWheelsets => (Box::new(FreeWheelsets::new(&s.vehicle)), "free wheelsets (suspension neglected)"),
    }
}

/// `setup` solved at every frequency [Hz] (`receiver_only`: `solve_receiver`, else `solve`), in
/// order; `progress` gets how many are done. Natively on rayon threads (a single run's transfer and
/// a map's span alike), progress at the end; in the browser's worker in turn.
#[cfg(not(target_arch = "wasm32"))]
fn solve_each(setup: &TransferSetup, freqs: &[f64], receiver_only: bool, progress: &mut dyn FnMut(usize)) -> Result<Vec<FrequencySolution>, ChainError> {
    use rayon::prelude::*;
    let out = freqs.par_iter().map(|&f| setup.solve_upto(2.0 * PI * f, receiver_only)).collect::<Result<Vec<_>, _>>()?;
    progress(freqs.len());
    Ok(out)
}

#[cfg(target_arch = "wasm32")]
fn solve_each(setup: &TransferSetup, freqs: &[f64], receiver_only: bool, progress: &mut dyn FnMut(usize)) -> Result<Vec<FrequencySolution>, ChainError> {
    let mut out = Vec::with_capacity(freqs.len());
    for &f in freqs {
        out.push(setup.solve_upto(2.0 * PI * f, receiver_only)?);
        progress(out.len());
    }
    Ok(out)
}
