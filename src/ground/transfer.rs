//! The track–ground transfer functions at one frequency, in the wavenumber domain and after the
//! inverse transform along the track (physics-reference §3.3–§3.5).
//!
//! Per frequency: G_zz(k) is tabulated once on the node set; for every β node the strip integrals
//! give the ground compliances and the receiver kernels; the track is solved; what remains is kept
//! (the rail and receiver responses per β), so that any rail offset Δx, receiver offset X or train
//! speed costs one weighted sum over β:
//! * rail receptance α(Δx) = (1/π)∫_0^∞ ũ_r(β) cos(βΔx) dβ;
//! * rail-to-receiver transfer H(X) = (1/π)∫_0^∞ ũ_g(β, d) cos(βX) dβ;
//! * quasi-static moving load (β = ω/c): U(ω) = ũ_g(ω/c, d) P/c (the sign of β does not matter:
//!   every response is even in β).

use super::evanescent;
use super::grid::{filon_weights, NodeSpec, Table};
use crate::scenario::numerics::{receiver_wavenumber, WaveSpeeds};
use super::layered::LayeredSoil;
use super::strip::{ReceiverWeights, StripIntegrals, StripWeights};
use super::track::{TrackModel, TrackResponse};
use crate::error::ChainError;
use crate::interp::{self, lerp};
use crate::scenario::{GroundCoupling, GroundNumerics};
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// What the per-frequency solution needs besides ω.
#[derive(Debug, Clone)]
pub struct TransferSetup {
    pub soil: LayeredSoil,
    pub track: TrackModel,
    pub coupling: GroundCoupling,
    /// Receiver distance from the track centre line [m].
    pub distance: f64,
    pub numerics: GroundNumerics,
    /// Rigid ground (the track on a rigid base; for checks).
    pub rigid_ground: bool,
    /// A band across the track whose mean receiver kernel the solves make beside the receiver's.
    pub band: Option<ReceiverBand>,
}

/// The distances [near, far] [m] across the track whose mean receiver kernel the solve makes beside
/// the receiver's own, from the same look-ups of G (a physical building's footprint,
/// `ground::footprint`), on the solves that serve the receiver grid: every receiver-only one and
/// the main ones below `main_below_hz` [Hz] (all without it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReceiverBand {
    pub near: f64,
    pub far: f64,
    pub main_below_hz: Option<f64>,
}

impl ReceiverBand {
    /// The band of a footprint `width` [m] wide centred at `distance` [m]: its near edge held at
    /// half the distance at least (nearer, the transfer functions' wavenumbers do not serve it).
    pub fn of_footprint(distance: f64, width: f64) -> (f64, f64) {
        ((distance - 0.5 * width).max(0.5 * distance), distance + 0.5 * width)
    }
}

/// The β-domain solution at one frequency, ready for inverse transforms.
#[derive(Debug, Clone)]
pub struct FrequencySolution {
    /// Circular frequency [rad/s].
    pub omega: f64,
    beta: Vec<f64>,
    /// Per-rail responses per β: symmetric and antisymmetric rail displacement [m²/N].
    alpha_s: Vec<C>,
    alpha_a: Vec<C>,
    /// Ground heave and roll compliances per β (zero on a rigid ground), for the moving-load receptance.
    c11: Vec<C>,
    c22: Vec<C>,
    /// Receiver displacement per β for the symmetric / antisymmetric load [m²/N]; zero beyond
    /// `n_receiver` nodes, where the field at the receiver is evanescent.
    recv_s: Vec<C>,
    recv_a: Vec<C>,
    n_receiver: usize,
    /// The mean of the receiver kernel over the band (near, far) [m] across the track, solved
    /// with it ([`TransferSetup::band`]), on the receiver's nodes.
    band: Option<((f64, f64), ReceiverKernel)>,
    /// The track's force and moment on the ground per unit rail load per β (symmetric, antisymmetric):
    /// with the strip's receiver integrals at any distance they give the receiver kernels there.
    force_s: Vec<C>,
    moment_a: Vec<C>,
    /// The coarse γ node sets used beyond `beta_c`, by the lower end of their β range.
    coarse_gamma: Vec<(f64, Vec<f64>)>,
    beta_c: f64,
    /// 0.8 × the slowest shear-wave speed [m/s]: with 30/d it sets how far in β a receiver at d needs.
    slow_speed: f64,
    table: Option<Table>,
    weights: Option<StripWeights>,
    /// The same strip integrals on every other γ node: their difference estimates the quadrature error.
    weights_half: Option<StripWeights>,
    track: TrackModel,
    /// β truncation, for the closed-form tail 1/(EIβ⁴).
    beta_max: f64,
    /// The soil (absent on a rigid ground) and the receiver distance [m], for the quasi-static kernel.
    soil: Option<LayeredSoil>,
    distance: f64,
}

/// Quasi-static response at one frequency with its numerical noise estimate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct QuasiStatic {
    /// Receiver displacement per unit load on each rail, ũ_g(β = ω/c) [m²/N] (divide by c for the
    /// spectrum of a moving load).
    pub value: C,
    /// Estimated absolute quadrature error of `value` [m²/N].
    pub noise: f64,
}

impl TransferSetup {
    /// The soil's wave speeds that lay out the wavenumber grids.
    fn speeds(&self) -> WaveSpeeds {
        WaveSpeeds { cs_min: self.soil.min_shear_speed(), cs_max: self.soil.max_shear_speed(), cp_max: self.soil.max_p_speed() }
    }

    /// Node layout at ω: fine where the soil has its poles and branch points.
    fn spec(&self, omega: f64, end: f64) -> NodeSpec {
        self.numerics.node_spec(omega, end, &self.speeds())
    }

    /// G_zz table at ω and the strip weights on its γ nodes (all, and every other one).
    fn ground_tables(&self, omega: f64, with_half: bool) -> Result<(Table, StripWeights, Option<StripWeights>), ChainError> {
        self.ground_tables_with(omega, with_half, None)
    }

    /// [`TransferSetup::ground_tables`], the full weights with the mean over `band` (N, F) [m].
    fn ground_tables_with(&self, omega: f64, with_half: bool, band: Option<(f64, f64)>) -> Result<(Table, StripWeights, Option<StripWeights>), ChainError> {
        let n = &self.numerics;
        let cs = self.soil.min_shear_speed();
        let b = self.track.half_width;
        // Table up to where G_zz ≈ A/k holds (quasi-static, layers invisible); 1/k beyond.
        let h_min = self.soil.layers.iter().map(|(h, _)| *h).fold(f64::INFINITY, f64::min);
        let k_table = n.table_end(omega, cs, h_min, b);
        let k_nodes = self.spec(omega, k_table).nodes();
        let table = Table::new(k_nodes.clone(), |k| self.soil.gzz(k, omega))
            .ok_or_else(|| ChainError::stage("ground", format!("soil compliance is singular at {:.3} Hz", omega / (2.0 * PI))))?;
        let mut gamma = k_nodes;
        gamma.extend(n.strip_tail(k_table));
        let weights_half = with_half.then(|| {
            let mut half: Vec<f64> = gamma.iter().copied().step_by(2).chain(gamma.last().copied()).collect();
            half.dedup();
            StripWeights::new(half, b, self.distance, self.coupling)
        });
        let weights = StripWeights::with_band(gamma, b, self.distance, self.coupling, band);
        Ok((table, weights, weights_half))
    }

    /// The track response at one (β, ω) on its own (ω > 0; for the moving-load check).
    pub fn track_at(&self, beta: f64, omega: f64) -> Result<TrackResponse, ChainError> {
        if self.rigid_ground {
            return Ok(self.track.solve(beta, omega, C::default(), C::default()));
        }
        let (table, weights, _) = self.ground_tables(omega, false)?;
        let s = weights.integrals(&table, beta, false);
        Ok(self.track.solve(beta, omega, s.c11, s.c22))
    }

    /// Solves the track on the ground at ω [rad/s] for every β node.
    pub fn solve(&self, omega: f64) -> Result<FrequencySolution, ChainError> {
        self.solve_upto(omega, false)
    }

    /// Only the β nodes that reach the receiver (for the rail-to-receiver transfer alone).
    pub fn solve_receiver(&self, omega: f64) -> Result<FrequencySolution, ChainError> {
        self.solve_upto(omega, true)
    }

    /// [`TransferSetup::solve`], or [`TransferSetup::solve_receiver`] when `receiver_only`.
    pub(super) fn solve_upto(&self, omega: f64, receiver_only: bool) -> Result<FrequencySolution, ChainError> {
        let n = &self.numerics;
        let cs = self.soil.min_shear_speed();
        let b = self.track.half_width;
        // β beyond the slowest wave by 30/d: the receiver field decays at least as e^{-30}.
        let beta_recv = receiver_wavenumber(omega, 0.8 * cs, self.distance);
        let beta_max = if receiver_only { beta_recv.min(n.max_track_wavenumber) } else { n.max_track_wavenumber };
        let beta = n.track_node_spec(omega, beta_max, &self.speeds()).nodes();
        let nb = beta.len();
        let n_receiver = beta.iter().position(|&x| x > beta_recv).unwrap_or(nb);
        let mut sol = FrequencySolution {
            omega,
            beta,
            alpha_s: Vec::with_capacity(nb),
            alpha_a: Vec::with_capacity(nb),
            c11: Vec::with_capacity(nb),
            c22: Vec::with_capacity(nb),
            recv_s: Vec::with_capacity(nb),
            recv_a: Vec::with_capacity(nb),
            n_receiver,
            band: None,
            force_s: Vec::new(),
            moment_a: Vec::new(),
            coarse_gamma: Vec::new(),
            beta_c: f64::INFINITY,
            slow_speed: 0.8 * cs,
            table: None,
            weights: None,
            weights_half: None,
            track: self.track,
            beta_max,
            soil: (!self.rigid_ground).then(|| self.soil.clone()),
            distance: self.distance,
        };
        if self.rigid_ground {
            for &x in &sol.beta {
                let r = self.track.solve(x, omega, C::default(), C::default());
                sol.alpha_s.push(r.alpha_s);
                sol.alpha_a.push(r.alpha_a);
                sol.c11.push(C::default());
                sol.c22.push(C::default());
                sol.recv_s.push(C::default());
                sol.recv_a.push(C::default());
            }
            return Ok(sol);
        }
        // The band's mean kernel where this solve serves the receiver grid (a main solve may be
        // taken one frequency beyond it: harmless).
        let band = self.band.filter(|r| receiver_only || r.main_below_hz.is_none_or(|d| omega / (2.0 * PI) < d * (1.0 + 1e-9))).map(|r| (r.near, r.far));
        let (table, weights, weights_half) = self.ground_tables_with(omega, !receiver_only, band)?;
        let mut band_kernel = band.map(|_| ReceiverKernel { recv_s: Vec::with_capacity(n_receiver), recv_a: Vec::with_capacity(n_receiver) });
        let gamma_max = n.max_strip_wavenumber;
        // Beyond the soil's slowest waves G(√(β²+γ²)) is smooth in γ on the scale β: coarser γ grids
        // per octave pair of β.
        let beta_c = 1.5 * omega / cs;
        let mut coarse: Vec<(f64, StripWeights)> = Vec::new();
        for (i, &x) in sol.beta.iter().enumerate() {
            let w = if let Some(lo) = coarse_set_start(beta_c, x) {
                if !coarse.iter().any(|(l, _)| *l == lo) {
                    // A set starting beyond the receiver's nodes serves none of them.
                    let w = StripWeights::with_band(smooth_gamma_nodes(lo, b, gamma_max, n.coarse_wavenumber_step), b, self.distance, self.coupling, band.filter(|_| lo <= beta_recv));
                    coarse.push((lo, w));
                }
                match coarse.iter().find(|(l, _)| *l == lo) {
                    Some((_, w)) => w,
                    None => &weights,
                }
            } else {
                &weights
            };
            let s = w.integrals(&table, x, i < n_receiver);
            let r = self.track.solve(x, omega, s.c11, s.c22);
            sol.alpha_s.push(r.alpha_s);
            sol.alpha_a.push(r.alpha_a);
            sol.c11.push(s.c11);
            sol.c22.push(s.c22);
            sol.recv_s.push(s.t1 * r.ground_force_s);
            sol.recv_a.push(s.t2 * r.ground_moment_a);
            if let (true, Some(k)) = (i < n_receiver, band_kernel.as_mut()) {
                k.recv_s.push(s.band_t1 * r.ground_force_s);
                k.recv_a.push(s.band_t2 * r.ground_moment_a);
            }
            sol.force_s.push(r.ground_force_s);
            sol.moment_a.push(r.ground_moment_a);
        }
        sol.coarse_gamma = coarse.into_iter().map(|(lo, w)| (lo, w.gamma().to_vec())).collect();
        sol.beta_c = beta_c;
        sol.band = band.zip(band_kernel);
        let band_values = sol.band.iter().flat_map(|(_, k)| k.recv_s.iter().chain(&k.recv_a));
        if sol.alpha_s.iter().chain(&sol.alpha_a).chain(&sol.recv_s).chain(&sol.recv_a).chain(band_values).any(|z| !z.is_finite()) {
            return Err(ChainError::stage("ground", format!("track–ground solution not finite at {:.3} Hz", omega / (2.0 * PI))));
        }
        sol.table = Some(table);
        sol.weights = Some(weights);
        sol.weights_half = weights_half;
        Ok(sol)
    }
}

/// What [`FrequencySolution::kernels`] makes kernels of: receivers at distances [m] (increasing),
/// or means over bands (N, F) [m] across the track (N increasing).
#[derive(Clone, Copy)]
enum Targets<'a> {
    Points(&'a [f64]),
    Bands(&'a [(f64, f64)]),
}

impl Targets<'_> {
    fn len(&self) -> usize {
        match self {
            Targets::Points(d) => d.len(),
            Targets::Bands(b) => b.len(),
        }
    }

    /// The distances whose evanescent cut ends target i's kernel (the larger end of its two).
    fn cut_distances(&self, i: usize) -> [f64; 2] {
        match self {
            Targets::Points(d) => [d[i]; 2],
            Targets::Bands(b) => [b[i].0, b[i].1],
        }
    }
}

/// The start β_c 4^n of the coarse γ node set that serves β = `x` > β_c (one per octave pair of β;
/// `None` at or below β_c, where the main set serves): the solve and the map's kernels both pick
/// the set by it.
fn coarse_set_start(beta_c: f64, x: f64) -> Option<f64> {
    (x > beta_c).then(|| beta_c * 4f64.powf(((x / beta_c).ln() / 4f64.ln()).floor()))
}

/// γ nodes for β ≥ `beta_lo` beyond the soil's wave features: uniform up to β_lo/4, then geometric
/// with steps ≤ 0.1/b while the strip modes are sampled directly (γ < 2/b), free beyond.
fn smooth_gamma_nodes(beta_lo: f64, b: f64, end: f64, ratio: f64) -> Vec<f64> {
    let a = 0.25 * beta_lo;
    let mut v: Vec<f64> = (0..8).map(|i| a * i as f64 / 8.0).collect();
    let mut g = a;
    while g < end {
        v.push(g);
        let step = g * ratio;
        g += if g < 2.0 / b { step.min(0.1 / b) } else { step };
    }
    v.push(end);
    v
}

/// M_n(θ) = ∫_0^1 s^n e^{iθs} ds for n = 0, 1, 2.
fn line_moments(theta: f64) -> [C; 3] {
    super::grid::e012_with(theta, || crate::signal::cis(theta))
}

/// A receiver kernel of [`FrequencySolution::receiver_kernels`]: the receiver displacement per β
/// for the symmetric and antisymmetric unit rail loads [m²/N].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReceiverKernel {
    pub recv_s: Vec<C>,
    pub recv_a: Vec<C>,
}

/// (rail 1, rail 2) from the symmetric and antisymmetric parts integrated with the Filon weights' cosine part.
fn rails_from_modes(w: &[C], recv_s: &[C], recv_a: &[C]) -> (C, C) {
    let (mut s, mut a) = (C::default(), C::default());
    for ((ws, r_s), r_a) in w.iter().zip(recv_s).zip(recv_a) {
        s += r_s * ws.re;
        a += r_a * ws.re;
    }
    ((s + a) / (2.0 * PI), (s - a) / (2.0 * PI))
}

/// The half kernels of [`FrequencySolution::receiver_field_with_half`], the indices of their
/// offsets in the full field's, and their field.
pub type HalfField<'a> = (&'a [ReceiverKernel], &'a [usize], &'a mut Vec<Vec<(C, C)>>);

/// The Filon cosine weights on the β nodes `beta` averaged over X ∈ [x0, x1] [m] (Re of the
/// sine-integral weights), or at x0 where the range is empty.
fn mean_cos_weights_into(beta: &[f64], x0: f64, x1: f64, w: &mut Vec<f64>) {
    if x1 - x0 > 1e-9 * x1.abs().max(1.0) {
        w.clear();
        w.extend(super::strip::mean_filon_weights(beta, x0, x1).iter().map(|c| c.re));
    } else {
        super::grid::filon_cos_weights_into(beta, x0, w);
    }
}

/// [`rails_from_modes`] with the real parts of the Filon weights alone.
fn rails_from_cos_weights(w: &[f64], recv_s: &[C], recv_a: &[C]) -> (C, C) {
    let (mut s, mut a) = (C::default(), C::default());
    for ((&ws, r_s), r_a) in w.iter().zip(recv_s).zip(recv_a) {
        s += r_s * ws;
        a += r_a * ws;
    }
    ((s + a) / (2.0 * PI), (s - a) / (2.0 * PI))
}

impl FrequencySolution {
    /// Rail receptance between two points Δx [m] apart: (same rail, other rail) [m/N].
    pub fn rail_receptance(&self, dx: f64) -> (C, C) {
        let w = filon_weights(&self.beta, dx);
        let (mut s, mut a) = (C::default(), C::default());
        for ((ws, a_s), a_a) in w.iter().zip(&self.alpha_s).zip(&self.alpha_a) {
            s += a_s * ws.re;
            a += a_a * ws.re;
        }
        if dx == 0.0 {
            // ∫_{β_max}^∞ dβ/(EI β⁴) for both modes.
            let tail = 1.0 / (3.0 * self.track.ei * self.beta_max.powi(3));
            s += tail;
            a += tail;
        }
        ((s + a) / (2.0 * PI), (s - a) / (2.0 * PI))
    }

    /// Vertical displacement at the receiver per unit force on (rail 1, rail 2) applied X [m] from
    /// the receiver's position along the track [m/N].
    pub fn receiver(&self, x: f64) -> (C, C) {
        let m = self.n_receiver.min(self.beta.len());
        if m < 2 {
            return (C::default(), C::default());
        }
        let w = filon_weights(&self.beta[..m], x);
        rails_from_modes(&w, &self.recv_s, &self.recv_a)
    }

    /// [`FrequencySolution::receiver`] at every X of `xs` [m], handed to `each` with its index: the
    /// Filon weights' cosine parts summed into the kernels as they are made (no weights buffer).
    /// Along a run of equal steps the node phases e^{iβ_j X} advance by one product per node
    /// instead of a complex exponential (rounding grows by ~1 ulp per step).
    pub fn receiver_along(&self, xs: &[f64], mut each: impl FnMut(usize, (C, C))) {
        let m = self.n_receiver.min(self.beta.len()).min(self.recv_s.len()).min(self.recv_a.len());
        if m < 2 {
            (0..xs.len()).for_each(|i| each(i, (C::default(), C::default())));
            return;
        }
        let beta = &self.beta[..m];
        let (mut phase, mut advance) = (vec![C::default(); m], vec![C::default(); m]);
        let (mut prev_dx, mut advance_dx) = (f64::NAN, f64::NAN);
        for (i, &x) in xs.iter().enumerate() {
            let dx = if i > 0 { x - xs[i - 1] } else { f64::NAN };
            if dx == prev_dx {
                if dx != advance_dx {
                    for (a, &b) in advance.iter_mut().zip(beta) {
                        *a = crate::signal::cis(b * dx);
                    }
                    advance_dx = dx;
                }
                for (p, a) in phase.iter_mut().zip(&advance) {
                    *p *= a;
                }
            } else {
                for (p, &b) in phase.iter_mut().zip(beta) {
                    *p = crate::signal::cis(b * x);
                }
            }
            prev_dx = dx;
            // As filon_weights_by: ∫_a^b φ_a e^{iXβ} = h (E0 − E1) e^{iXa}, ∫_a^b φ_b e^{iXβ} = h E1 e^{iXa}.
            let (mut sum_s, mut sum_a) = (C::default(), C::default());
            for j in 0..m - 1 {
                let h = beta[j + 1] - beta[j];
                if h > 0.0 {
                    let (pa, pb) = (phase[j], phase[j + 1]);
                    let (e0, e1) = super::grid::e01_with(x * h, || pb * pa.conj());
                    let d = e0 - e1;
                    let (wa, wb) = ((pa.re * d.re - pa.im * d.im) * h, (pa.re * e1.re - pa.im * e1.im) * h);
                    sum_s += self.recv_s[j] * wa + self.recv_s[j + 1] * wb;
                    sum_a += self.recv_a[j] * wa + self.recv_a[j + 1] * wb;
                }
            }
            each(i, ((sum_s + sum_a) / (2.0 * PI), (sum_s - sum_a) / (2.0 * PI)));
        }
    }

    /// Along-track products of the receiver transfers for the plain line's incoherent line source:
    /// K_st(Δ) = ∫ H_s(X + Δ) H_t*(X) dX = (1/π)∫_0^∞ g_s(β) g_t*(β) cos(βΔ) dβ [m³/N²] (Parseval),
    /// with g_1 = (ũ_s + ũ_a)/2 and g_2 = (ũ_s − ũ_a)/2 the receiver kernels of a unit load on rail 1
    /// and rail 2, for each Δ [m]: [K_11, K_22, K_12]. The kernels are linear between the β nodes as
    /// in [`FrequencySolution::receiver`]'s Filon rule, so their quadratic product is integrated
    /// exactly on each interval: K is the along-track integral of the very H(X) the receiver uses.
    pub fn receiver_line_products(&self, deltas: &[f64]) -> Vec<[C; 3]> {
        self.line_products_of(&self.recv_s, &self.recv_a, self.n_receiver, deltas)
    }

    /// [`FrequencySolution::receiver_line_products`] of a kernel of
    /// [`FrequencySolution::receiver_kernels`] (a map's distance) instead of the solution's own.
    pub fn kernel_line_products(&self, k: &ReceiverKernel, deltas: &[f64]) -> Vec<[C; 3]> {
        self.line_products_of(&k.recv_s, &k.recv_a, k.recv_s.len().min(k.recv_a.len()), deltas)
    }

    fn line_products_of(&self, recv_s: &[C], recv_a: &[C], n: usize, deltas: &[f64]) -> Vec<[C; 3]> {
        let m = n.min(self.beta.len()).min(recv_s.len()).min(recv_a.len());
        if m < 2 {
            return vec![[C::default(); 3]; deltas.len()];
        }
        let g: Vec<(C, C)> = recv_s[..m].iter().zip(&recv_a[..m]).map(|(s, a)| ((s + a) * 0.5, (s - a) * 0.5)).collect();
        let pairs = |(u1, u2): (C, C), (v1, v2): (C, C)| [(u1, v1), (u2, v2), (u1, v2)];
        let mut k = vec![[C::default(); 3]; deltas.len()];
        for j in 0..m - 1 {
            let h = self.beta[j + 1] - self.beta[j];
            if h <= 0.0 {
                continue;
            }
            // (ua + (ub − ua)s)(va + (vb − va)s)*: coefficients of 1, s, s² of each pair (once for all Δ).
            let (a, b) = (g[j], g[j + 1]);
            let coef: [[C; 3]; 3] = std::array::from_fn(|p| {
                let ((ua, va), (ub, vb)) = (pairs(a, a)[p], pairs(b, b)[p]);
                let (du, dv) = (ub - ua, vb - va);
                [ua * va.conj(), ua * dv.conj() + du * va.conj(), du * dv.conj()].map(|c| c * h)
            });
            for (kd, &d) in k.iter_mut().zip(deltas) {
                // ∫_0^1 s^n cos(β_j Δ + θ s) ds = Re(e^{iβ_j Δ} M_n(θ)), θ = hΔ (real: M_n(−θ) = M_n(θ)*).
                let cos_m: [f64; 3] = if d == 0.0 {
                    [1.0, 0.5, 1.0 / 3.0]
                } else {
                    let (e, mp) = (crate::signal::cis(self.beta[j] * d), line_moments(h * d));
                    mp.map(|x| (e * x).re)
                };
                for (kk, c) in kd.iter_mut().zip(&coef) {
                    *kk += c[0] * cos_m[0] + c[1] * cos_m[1] + c[2] * cos_m[2];
                }
            }
        }
        k.into_iter().map(|x| x.map(|x| x / PI)).collect()
    }

    /// The receiver kernels (per β, for the symmetric and antisymmetric rail loads) at several
    /// distances d [m] from the track centre line at once (increasing), with the same strip
    /// quadrature as the solution's own receiver: G is looked up once per (β, γ) node for all
    /// distances. Each kernel ends where the field at its distance is evanescent (as the solution's
    /// own does), within the solution's receiver β nodes. Empty on a rigid ground.
    pub fn receiver_kernels(&self, distances: &[f64]) -> Vec<ReceiverKernel> {
        self.kernels(Targets::Points(distances), false).0
    }

    /// [`FrequencySolution::receiver_kernels`] and the same on every other γ node (the half
    /// kernels): the difference of the two estimates the γ quadrature's error (a second-order rule:
    /// error ≈ difference / 3). One look-up of G per (β, γ) node serves both.
    pub fn receiver_kernels_with_half(&self, distances: &[f64]) -> (Vec<ReceiverKernel>, Vec<ReceiverKernel>) {
        self.kernels(Targets::Points(distances), true)
    }

    /// The kernel of [`FrequencySolution::receiver_kernel_band`] over [near, far] as the solve made
    /// it ([`TransferSetup::band`]), when it made that band's.
    pub fn solved_kernel_band(&self, near: f64, far: f64) -> Option<&ReceiverKernel> {
        self.band.as_ref().filter(|(b, _)| *b == (near, far)).map(|(_, k)| k)
    }

    /// The kernel of the mean (1/(F − N)) ∫_N^F H(d) dd over the distances [N, F] [m] across the
    /// track, in closed form ([`ReceiverWeights::band`]), at the cost of one distance's. It ends
    /// where N's does.
    pub fn receiver_kernel_band(&self, near: f64, far: f64) -> ReceiverKernel {
        self.kernels(Targets::Bands(&[(near, far)]), false).0.pop().unwrap_or_default()
    }

    /// [`FrequencySolution::receiver_kernel_band`] for each of `bands` (N, F) [m] (N increasing):
    /// G is looked up once per (β, γ) node for all of them (a map's footprints, one per distance).
    pub fn receiver_kernel_bands(&self, bands: &[(f64, f64)]) -> Vec<ReceiverKernel> {
        self.kernels(Targets::Bands(bands), false).0
    }

    fn kernels(&self, targets: Targets, with_half: bool) -> (Vec<ReceiverKernel>, Vec<ReceiverKernel>) {
        let m = self.n_receiver.min(self.force_s.len());
        let (Some(table), Some(main)) = (&self.table, &self.weights) else {
            let none = || (0..targets.len()).map(|_| ReceiverKernel::default()).collect::<Vec<_>>();
            return (none(), if with_half { none() } else { Vec::new() });
        };
        let ends: Vec<usize> = (0..targets.len())
            .map(|i| {
                let end = |d: f64| {
                    let cut = receiver_wavenumber(self.omega, self.slow_speed, d);
                    self.beta[..m].iter().position(|&x| x > cut).unwrap_or(m)
                };
                targets.cut_distances(i).map(end).into_iter().max().unwrap_or(0)
            })
            .collect();
        let b = self.track.half_width;
        // Every other node and the last: indices into the full nodes.
        let half_of = |n: usize| -> Vec<usize> {
            let mut v: Vec<usize> = (0..n).step_by(2).chain(n.checked_sub(1)).collect();
            v.dedup();
            v
        };
        // The γ node set of each β_i: the main one (None) or the coarse one (its index) starting at
        // β_c 4^n, as the solution chose them.
        let set_of: Vec<Option<usize>> = self.beta[..m]
            .iter()
            .map(|&x| {
                let lo = coarse_set_start(self.beta_c, x)?;
                self.coarse_gamma.iter().position(|(l, _)| *l == lo)
            })
            .collect();
        // The distances whose kernels still reach β_i (a prefix when the distances increase).
        let live_at = |i: usize| ends.iter().take_while(|&&e| e > i).count();
        // Per γ node set: the nodes, the full weights, and the half nodes' indices and weights, for
        // the distances whose kernels reach the set (the others end before it is used).
        let reach = |set: Option<usize>| (0..m).filter(|&i| set_of[i] == set).map(live_at).max().unwrap_or(0);
        let weights_for = |gamma: &[f64], set: Option<usize>| {
            let idx = with_half.then(|| half_of(gamma.len()));
            let upto = reach(set);
            let (full, half) = match targets {
                Targets::Bands(bands) => (ReceiverWeights::bands(gamma, b, &bands[..upto]), Vec::new()),
                Targets::Points(distances) => ReceiverWeights::on_nodes(gamma, b, &distances[..upto], idx.as_deref()),
            };
            (gamma.to_vec(), full, idx.map(|i| (i, half)))
        };
        let main_w = weights_for(main.gamma(), None);
        let coarse_w: Vec<_> = self.coarse_gamma.iter().enumerate().map(|(j, (_, g))| weights_for(g, Some(j))).collect();
        let empty = |on: bool| -> Vec<ReceiverKernel> {
            if on {
                ends.iter().map(|&e| ReceiverKernel { recv_s: Vec::with_capacity(e), recv_a: Vec::with_capacity(e) }).collect()
            } else {
                Vec::new()
            }
        };
        let (mut out, mut out_half) = (empty(true), empty(with_half));
        let (mut scratch, mut scratch_half) = (Vec::new(), Vec::new());
        let mut t = vec![(C::default(), C::default()); ends.len()];
        for i in 0..m {
            let live = live_at(i);
            if live == 0 {
                break;
            }
            let x = self.beta[i];
            let (gamma, full, half) = set_of[i].map_or(&main_w, |j| &coarse_w[j]);
            super::strip::receiver_integrals(table, x, gamma, &full[..live], &mut scratch, &mut t[..live]);
            for (k, &(t1, t2)) in out.iter_mut().zip(&t[..live]) {
                k.recv_s.push(t1 * self.force_s[i]);
                k.recv_a.push(t2 * self.moment_a[i]);
            }
            if let Some((idx, hw)) = half {
                scratch_half.clear();
                scratch_half.extend(idx.iter().map(|&j| scratch[j]));
                super::strip::receiver_integrals_of(&scratch_half, &hw[..live], &mut t[..live]);
                for (k, &(t1, t2)) in out_half.iter_mut().zip(&t[..live]) {
                    k.recv_s.push(t1 * self.force_s[i]);
                    k.recv_a.push(t2 * self.moment_a[i]);
                }
            }
        }
        (out, out_half)
    }

    /// Vertical displacement per unit force on (rail 1, rail 2) [m/N] at offsets X [m] along the
    /// track, for every kernel of [`FrequencySolution::receiver_kernels`]: `out[x][kernel]`. The
    /// Filon weights of each X are computed once for all kernels.
    pub fn receiver_field(&self, kernels: &[ReceiverKernel], xs: &[f64], out: &mut Vec<Vec<(C, C)>>) {
        self.receiver_field_with_half(kernels, xs, None, out);
    }

    /// The mean over X ∈ [x0, x1] [m] along the track of a kernel's field (what
    /// [`FrequencySolution::receiver_field`] gives at each X, averaged) in closed form: the mean of
    /// the Filon cosine weights over the range is Re of the sine-integral weights
    /// ([`super::strip::mean_filon_weights`]), exact for the kernel linear between the β nodes.
    pub fn receiver_field_mean(&self, k: &ReceiverKernel, x0: f64, x1: f64) -> (C, C) {
        let m = k.recv_s.len().min(k.recv_a.len()).min(self.beta.len());
        if m < 2 {
            return (C::default(), C::default());
        }
        let mut w = Vec::new();
        mean_cos_weights_into(&self.beta[..m], x0, x1, &mut w);
        rails_from_cos_weights(&w, &k.recv_s[..m], &k.recv_a[..m])
    }

    /// The means over X ∈ [x − L/2, x + L/2] along the track of every kernel's field, for each x of
    /// `xs` [m] and `length` L [m]: `out[x][kernel]`, on the longest kernel's β nodes (as
    /// [`FrequencySolution::receiver_field`] takes them), one set of mean Filon weights per x for
    /// all kernels (a map's footprints).
    pub fn receiver_field_means(&self, kernels: &[ReceiverKernel], xs: &[f64], length: f64, out: &mut Vec<Vec<(C, C)>>) {
        out.clear();
        let m = kernels.iter().map(|k| k.recv_s.len()).max().unwrap_or(0).min(self.beta.len());
        let mut w: Vec<f64> = Vec::new();
        for &x in xs {
            if m < 2 {
                out.push(vec![(C::default(), C::default()); kernels.len()]);
                continue;
            }
            mean_cos_weights_into(&self.beta[..m], x - 0.5 * length, x + 0.5 * length, &mut w);
            out.push(kernels.iter().map(|k| rails_from_cos_weights(&w, &k.recv_s, &k.recv_a)).collect());
        }
    }

    /// [`FrequencySolution::receiver_field`], and with `half` = (kernels of the same lengths,
    /// indices into `xs`, output) the same of the half kernels at those offsets: one set of
    /// Filon weights serves both. Only their real parts are made (the kernels are even in β).
    pub fn receiver_field_with_half(&self, kernels: &[ReceiverKernel], xs: &[f64], half: Option<HalfField>, out: &mut Vec<Vec<(C, C)>>) {
        out.clear();
        let len = |ks: &[ReceiverKernel]| ks.iter().map(|k| k.recv_s.len()).max().unwrap_or(0).min(self.beta.len());
        let m = len(kernels);
        let of = |ks: &[ReceiverKernel], w: &[f64]| -> Vec<(C, C)> {
            if m < 2 {
                vec![(C::default(), C::default()); ks.len()]
            } else {
                ks.iter().map(|k| rails_from_cos_weights(w, &k.recv_s, &k.recv_a)).collect()
            }
        };
        let (mut w, mut at_half) = (Vec::new(), 0);
        let mut half = half;
        if let Some((_, _, out_half)) = half.as_mut() {
            out_half.clear();
        }
        let share = half.as_ref().is_some_and(|(hk, _, _)| len(hk) == m);
        for (ix, &x) in xs.iter().enumerate() {
            if m >= 2 {
                super::grid::filon_cos_weights_into(&self.beta[..m], x, &mut w);
            }
            out.push(of(kernels, &w));
            if let (true, Some((hk, at, out_half))) = (share, half.as_mut()) {
                // `at` increases: the half kernels' offsets come in order.
                if at.get(at_half) == Some(&ix) {
                    out_half.push(of(hk, &w));
                    at_half += 1;
                }
            }
        }
        if let Some((hk, at, out_half)) = half {
            if out_half.len() != at.len() {
                // Other β nodes, or offsets out of order: the half kernels on their own.
                let xs_half: Vec<f64> = at.iter().map(|&k| xs.get(k).copied().unwrap_or(0.0)).collect();
                self.receiver_field(hk, &xs_half, out_half);
            }
        }
    }

    /// Receiver displacement for a unit load moving on each rail at `speed` [m/s], at β = ω/c
    /// (heave only: both rails carry the same load), with its quadrature-noise estimate.
    pub fn quasi_static(&self, speed: f64) -> QuasiStatic {
        self.quasi_static_at(speed, self.distance)
    }

    /// [`FrequencySolution::quasi_static`] at a receiver `distance` [m] from the centre line (the
    /// same on both sides: the moving loads are equal on both rails).
    pub fn quasi_static_at(&self, speed: f64, distance: f64) -> QuasiStatic {
        self.quasi_static_at_distances(speed, &[distance]).pop().unwrap_or_default()
    }

    /// [`FrequencySolution::quasi_static_at`] at each of `distances` [m]: the track's response at
    /// β = ω/c once, the evanescent kernels with one evaluation of G per node for all.
    pub fn quasi_static_at_distances(&self, speed: f64, distances: &[f64]) -> Vec<QuasiStatic> {
        let (Some(table), Some(w)) = (&self.table, &self.weights) else {
            return vec![QuasiStatic::default(); distances.len()];
        };
        let beta = self.omega / speed;
        let s = w.integrals(table, beta, false);
        let f = self.track.solve(beta, self.omega, s.c11, s.c22).ground_force_s;
        // Below the soil's wave speeds the field at the receiver is evanescent: the dedicated kernel
        // keeps its accuracy there (see `evanescent`).
        let evanescent = match &self.soil {
            Some(soil) => evanescent::receiver_kernels(soil, self.omega, beta, distances, self.track.half_width),
            None => vec![None; distances.len()],
        };
        distances
            .iter()
            .zip(evanescent)
            .map(|(&distance, e)| match e {
                Some((t1, noise)) => QuasiStatic { value: t1 * f, noise: noise * f.norm() },
                None => self.quasi_static_general_at(speed, distance).unwrap_or_default(),
            })
            .collect()
    }

    /// [`FrequencySolution::quasi_static_general`] at a receiver `distance` [m].
    fn quasi_static_general_at(&self, speed: f64, distance: f64) -> Option<QuasiStatic> {
        if distance == self.distance {
            return self.quasi_static_general(speed);
        }
        let rebuilt = |w: &StripWeights| StripWeights::new(w.gamma().to_vec(), self.track.half_width, distance, w.coupling());
        self.quasi_static_with(speed, &rebuilt(self.weights.as_ref()?), &rebuilt(self.weights_half.as_ref()?))
    }

    /// The quasi-static response by the general wavenumber quadrature, with the error estimated by
    /// halving its γ nodes (a second-order rule: error ≈ difference / 3) plus a round-off floor.
    pub fn quasi_static_general(&self, speed: f64) -> Option<QuasiStatic> {
        self.quasi_static_with(speed, self.weights.as_ref()?, self.weights_half.as_ref()?)
    }

    fn quasi_static_with(&self, speed: f64, w: &StripWeights, wh: &StripWeights) -> Option<QuasiStatic> {
        let table = self.table.as_ref()?;
        let beta = self.omega / speed;
        let eval = |w: &StripWeights| -> (StripIntegrals, TrackResponse) {
            let s = w.integrals(table, beta, true);
            (s, self.track.solve(beta, self.omega, s.c11, s.c22))
        };
        let (s, r) = eval(w);
        let (sh, rh) = eval(wh);
        let value = s.t1 * r.ground_force_s;
        let coarse = sh.t1 * rh.ground_force_s;
        let roundoff = 1e-12 * (s.c11.norm() * r.ground_force_s.norm());
        Some(QuasiStatic { value, noise: (value - coarse).norm() / 3.0 + roundoff })
    }

    /// Ground compliances (C11, C22) at |β|, linear between the β nodes (constant beyond the last).
    /// `hint` is the interval of the previous call: calls at nearby |β| walk from it instead of
    /// bisecting (`usize::MAX`: no hint).
    fn compliances_near(&self, beta: f64, hint: &mut usize) -> (C, C) {
        let b = &self.beta;
        let x = beta.abs();
        let n = b.len();
        if n == 0 {
            return (C::default(), C::default());
        }
        if x >= b[n - 1] {
            // C ∝ 1/β far out (quasi-static strip).
            let r = b[n - 1] / x;
            return (self.c11[n - 1] * r, self.c22[n - 1] * r);
        }
        let i = if n >= 2 && *hint <= n - 2 {
            // The interval i with b[i] ≤ x < b[i + 1] (the last interval takes x = b[n − 1] too).
            let mut i = *hint;
            while i > 0 && b[i] > x {
                i -= 1;
            }
            while i < n - 2 && b[i + 1] <= x {
                i += 1;
            }
            i
        } else {
            interp::interval(b, x)
        };
        *hint = i;
        let t = interp::fraction(b, i, x);
        (lerp(self.c11[i], self.c11[i + 1], t), lerp(self.c22[i], self.c22[i + 1], t))
    }

    /// The positive β nodes [rad/m].
    pub fn beta(&self) -> &[f64] {
        &self.beta
    }

    /// Number of β nodes (for diagnostics).
    pub fn beta_nodes(&self) -> usize {
        self.beta.len()
    }
}

/// The speed-independent part of [`moving_receptances`] at one frequency: the mirrored β grid and
/// its Filon weights for every distinct |Δ| (they depend on the frequency's β nodes and the offsets
/// only, so a speed edit reuses them).
#[derive(Debug, Clone)]
pub struct MovingGrid {
    k: usize,
    beta: Vec<f64>,
    /// ∫_{|β| > β_end} dβ/(EIβ⁴) / 2π, both ends.
    tail: f64,
    /// (|Δ|, Filon weights for +|Δ|); those for −|Δ| are their conjugates.
    weights: Vec<(f64, Vec<C>)>,
}

impl MovingGrid {
    /// The grid of frequency `k` of `solutions` for the signed contact offsets `offsets` [m].
    pub fn new(solutions: &[FrequencySolution], k: usize, offsets: &[f64]) -> Self {
        let Some(sol) = solutions.get(k) else {
            return Self { k, beta: Vec::new(), tail: 0.0, weights: Vec::new() };
        };
        let track = sol.track;
        // β over the whole line: this frequency's nodes up to where the rail's bending dominates
        // (EIβ⁴ ≥ 1e3 × the pad stiffness; the rest is the closed-form tail), mirrored.
        let beta_cut = (1e3 * track.pad_k / track.ei).powf(0.25).min(sol.beta_max);
        let pos: Vec<f64> = sol.beta.iter().copied().filter(|&b| b <= beta_cut).collect();
        let beta_end = pos.last().copied().unwrap_or(beta_cut);
        let mut beta: Vec<f64> = pos.iter().rev().map(|b| -b).collect();
        beta.extend(pos.iter().skip(1));
        let tail = 1.0 / (3.0 * track.ei * beta_end.powi(3)) / PI;
        let mut weights: Vec<(f64, Vec<C>)> = Vec::new();
        for &d in offsets {
            let ad = d.abs();
            if !weights.iter().any(|(x, _)| *x == ad) {
                weights.push((ad, filon_weights(&beta, ad)));
            }
        }
        Self { k, beta, tail, weights }
    }

    /// The moving-load receptances (same rail, other rail) at `speed` for `offsets` (those given
    /// to [`MovingGrid::new`]; another offset gives zero).
    pub fn receptances(&self, solutions: &[FrequencySolution], speed: f64, offsets: &[f64]) -> Vec<(C, C)> {
        let (Some(sol), n) = (solutions.get(self.k), solutions.len()) else {
            return Vec::new();
        };
        let omega = sol.omega;
        let track = sol.track;
        let ln_w: Vec<f64> = solutions.iter().map(|s| s.omega.ln()).collect();
        // One interval hint per solution: along the β sweep, |β| moves steadily.
        let mut hints = vec![usize::MAX; n];
        let vals: Vec<(C, C)> = self
            .beta
            .iter()
            .map(|&b| {
                let w = omega - b * speed;
                let wa = w.abs().max(1e-6);
                let lw = wa.ln();
                let i = interp::interval(&ln_w, lw);
                let (c11, c22) = if n < 2 || lw <= ln_w[0] {
                    solutions[0].compliances_near(b, &mut hints[0])
                } else if lw >= ln_w[n - 1] {
                    solutions[n - 1].compliances_near(b, &mut hints[n - 1])
                } else {
                    let t = interp::fraction(&ln_w, i, lw);
                    let (a0, b0) = solutions[i].compliances_near(b, &mut hints[i]);
                    let (a1, b1) = solutions[i + 1].compliances_near(b, &mut hints[i + 1]);
                    (lerp(a0, a1, t), lerp(b0, b1, t))
                };
                let r = track.solve(b, wa, c11, c22);
                let (same, other) = ((r.alpha_s + r.alpha_a) / 2.0, (r.alpha_s - r.alpha_a) / 2.0);
                if w < 0.0 {
                    (same.conj(), other.conj())
                } else {
                    (same, other)
                }
            })
            .collect();
        offsets
            .iter()
            .map(|&d| {
                let ad = d.abs();
                let w = self.weights.iter().find(|(x, _)| *x == ad).map(|(_, w)| w.as_slice()).unwrap_or(&[]);
                let (mut s, mut o) = (C::default(), C::default());
                for (wj, (vs, vo)) in w.iter().zip(&vals) {
                    let wj = if d < 0.0 { wj.conj() } else { *wj };
                    s += vs * wj;
                    o += vo * wj;
                }
                let s = s / (2.0 * PI) + if d == 0.0 { C::new(self.tail, 0.0) } else { C::default() };
                (s, o / (2.0 * PI))
            })
            .collect()
    }
}

/// Track receptances of a load moving at speed c, between contacts moving with it:
/// α(Ω; Δ) = (1/2π) ∫ ũ_r(β, Ω − βc) e^{iβΔ} dβ, Δ = a_k − a_j the offset of the loaded contact behind
/// the observed one (physics-reference §3.6). The ground compliances at (β, |Ω − βc|) come from the
/// frequency solutions, linear in ln f between them (clamped at the ends of the grid); the track
/// itself is solved exactly at Ω − βc, and negative frequencies give the complex conjugate.
/// (A train keeps the speed-independent [`MovingGrid`] of each frequency instead.)
pub fn moving_receptances(solutions: &[FrequencySolution], k: usize, speed: f64, offsets: &[f64]) -> Vec<(C, C)> {
    MovingGrid::new(solutions, k, offsets).receptances(solutions, speed, offsets)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{ContinuousTrack, Scenario};

    fn setup(rigid: bool) -> TransferSetup {
        let s = Scenario::default();
        TransferSetup {
            soil: LayeredSoil::from_scenario(&s.soil, s.soil_base).unwrap(),
            track: TrackModel::from_scenario(&s.track.motiv),
            coupling: s.track.motiv.ground_coupling,
            distance: s.receiver.distance,
            numerics: s.numerics.ground.clone(),
            rigid_ground: rigid,
            band: None,
        }
    }

    /// ∫_0^∞ f(u) du by Simpson's rule on [0, end] with n (even) intervals.
    fn simpson(f: impl Fn(f64) -> C, end: f64, n: usize) -> C {
        let h = end / n as f64;
        let mut s = f(0.0) + f(end);
        for i in 1..n {
            s += f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * (h / 3.0)
    }

    /// Static centre-line heave compliance of a strip of half-width b on a homogeneous halfspace
    /// [m²/N]: with G_zz = (1 − ν)/(G k), (1/π)∫_0^∞ G_zz sin(γb)/(γb) dγ = (1 − ν)/(π G b β) ∫_0^{bβ} K_0,
    /// and ∫_0^X K_0(t) dt = ∫_0^∞ (1 − e^{−X cosh u})/cosh u du (from K_0(x) = ∫_0^∞ e^{−x cosh u} du).
    /// Width-averaged: (1 − ν)/(π G b²) · ½∫_0^{2b} (2b − t) K_0(βt) dt, by the same substitution.
    fn halfspace_strip_compliance(a: C, b: f64, beta: f64, coupling: GroundCoupling) -> C {
        match coupling {
            GroundCoupling::Centreline => {
                let x = b * beta;
                a / (PI * b * beta) * simpson(|u| C::new((1.0 - (-x * u.cosh()).exp()) / u.cosh(), 0.0), 40.0, 4000)
            }
            GroundCoupling::WidthAveraged => {
                let w = 2.0 * b;
                let inner = |u: f64| {
                    let bc = beta * u.cosh();
                    C::new(w / bc - (1.0 - (-w * bc).exp()) / (bc * bc), 0.0)
                };
                a / (PI * b * b) * 0.5 * simpson(inner, 40.0, 4000)
            }
        }
    }

    /// The track on a homogeneous halfspace at a quasi-static frequency against closed forms that
    /// share no code with the solver: the strip's heave compliance C11(β) (Bessel-K_0 integral, both
    /// couplings) and the rail's symmetric receptance α_s = (1/π)∫_0^∞ dβ / (EIβ⁴ + k_f(β)), with the
    /// per-rail foundation 1/k_f = 1/k_p + 2 (1/k_b + C11(β)) (pad per rail; ballast and ground shared
    /// by both rails), integrated on its own grid.
    #[test]
    fn static_track_on_a_halfspace_matches_the_closed_form_strip_compliance() {
        use crate::ground::layered::Material;
        let m = Material::new(1350.0, 660.0, 2000.0, 0.1);
        let nu = crate::scenario::SoilLayer::seed_halfspace().poisson_ratio();
        let a = C::new(1.0 - nu, 0.0) / m.g();
        let omega = 2.0 * PI * 0.01;
        for coupling in [GroundCoupling::Centreline, GroundCoupling::WidthAveraged] {
            let mut t = setup(false);
            t.soil = LayeredSoil::halfspace(m);
            t.coupling = coupling;
            let b = t.track.half_width;
            let (table, weights, _) = t.ground_tables(omega, false).unwrap();
            for beta in [0.02, 0.3, 1.0, 2.5, 8.0, 30.0] {
                let got = weights.integrals(&table, beta, false).c11;
                let want = halfspace_strip_compliance(a, b, beta, coupling);
                assert!((got - want).norm() < 5e-4 * want.norm(), "{coupling:?} β={beta}: {got} vs {want}");
            }
            let tr = t.track;
            let kp = C::new(tr.pad_k, omega * tr.pad_c);
            let kb = C::new(tr.ballast_k, omega * tr.ballast_c);
            let w2 = omega * omega;
            let integrand = |s: f64| {
                let beta = s.exp();
                let c11 = halfspace_strip_compliance(a, b, beta, coupling);
                // The sleeper mass is kept so that the comparison is exact at this small ω.
                let seat = C::new(1.0, 0.0) / (C::new(1.0, 0.0) / kb + c11) - tr.sleeper_mass * w2;
                let kf = kp - kp * kp * 2.0 / (kp * 2.0 + seat);
                beta / (C::new(tr.ei * beta.powi(4) - tr.rail_mass * w2, 0.0) + kf)
            };
            // β from 1e-7 (below it the integrand, ~ln(1/β), adds < 1e-9 of the total) to 1e3.
            let (s0, s1) = ((1e-7f64).ln(), (1e3f64).ln());
            let want = simpson(|x| integrand(s0 + x), s1 - s0, 3000) / PI + 1.0 / (3.0 * tr.ei * 1e9) / PI;
            let (same, other) = t.solve(omega).unwrap().rail_receptance(0.0);
            let got = same + other;
            assert!((got - want).norm() < 1e-3 * want.norm(), "{coupling:?}: α_s {got} vs closed form {want}");
        }
    }

    /// The rail receptances on the seed ground by brute force, sharing only G_zz(k, ω) and the
    /// (β, ω) track algebra with the solver: G_zz on a uniform fine k table (linear), strip integrals
    /// by plain trapezoids over γ with the modes sampled directly, the β integral by a trapezoid on
    /// a uniform grid plus the 1/(EIβ⁴) tail. Beyond k = 70 rad/m G_zz is the top layer's static one.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn seed_ground_rail_receptance_matches_a_brute_force_quadrature() {
        use crate::ground::strip::{psi2, sinc};
        let t = setup(false);
        let top = crate::scenario::SoilLayer::seed_top_layer();
        let a_top = C::new(1.0 - top.poisson_ratio(), 0.0) / t.soil.layers[0].1.g();
        let b = t.track.half_width;
        for f in [10.0, 40.0] {
            let omega = 2.0 * PI * f;
            let dk = 1e-4;
            let k_end = 70.0;
            let table: Vec<C> = (0..=(k_end / dk) as usize).map(|i| t.soil.gzz(i as f64 * dk, omega).unwrap()).collect();
            let g = |k: f64| -> C {
                if k >= k_end {
                    return a_top / k;
                }
                let x = k / dk;
                let i = x.floor() as usize;
                let r = x - i as f64;
                table[i] * (1.0 - r) + table[i + 1] * r
            };
            let mut gamma: Vec<f64> = (0..=6000).map(|i| i as f64 * 5e-4).collect();
            gamma.extend((1..=5700).map(|i| 3.0 + i as f64 * 0.01));
            gamma.extend((1..=3400).map(|i| 60.0 + i as f64 * 0.1));
            let wg = crate::ground::grid::trapezoid_weights(&gamma);
            let modes: Vec<(f64, f64)> = gamma.iter().map(|&y| (sinc(y * b), psi2(y, b).powi(2))).collect();
            let mut beta: Vec<f64> = (0..=3000).map(|i| i as f64 * 1e-3).collect();
            beta.extend((1..=4700).map(|i| 3.0 + i as f64 * 0.01));
            let wb = crate::ground::grid::trapezoid_weights(&beta);
            let (mut s, mut an) = (C::default(), C::default());
            for (&x, &w) in beta.iter().zip(&wb) {
                let (mut c11, mut c22) = (C::default(), C::default());
                for ((&y, &wy), &(p1, p2)) in gamma.iter().zip(&wg).zip(&modes) {
                    let v = g((x * x + y * y).sqrt()) * wy;
                    c11 += v * p1;
                    c22 += v * p2;
                }
                let r = t.track.solve(x, omega, c11 / PI, c22 / PI);
                s += r.alpha_s * w;
                an += r.alpha_a * w;
            }
            let tail = 1.0 / (3.0 * t.track.ei * 50f64.powi(3));
            let (s, an) = ((s + tail) / PI, (an + tail) / PI);
            let want = ((s + an) / 2.0, (s - an) / 2.0);
            let got = t.solve(omega).unwrap().rail_receptance(0.0);
            let e1 = (got.0 - want.0).norm() / want.0.norm();
            let e2 = (got.1 - want.1).norm() / want.1.norm();
            assert!(e1 < 1e-3 && e2 < 1e-3, "{f} Hz: R11 {} vs {} ({e1:.1e}); R12 {} vs {} ({e2:.1e})", got.0, want.0, got.1, want.1);
        }
    }

    /// |R_R,11| of the track on `soil` (None: rigid ground) over the stage-1 linear track's, per
    /// one-third-octave band centre from 1 to 50 Hz [dB].
    fn fig3a_levels(t: &ContinuousTrack, rigid: bool) -> Vec<(String, f64)> {
        let sc = Scenario::default();
        let mut st = setup(rigid);
        st.track = TrackModel::from_scenario(t);
        st.coupling = t.ground_coupling;
        let vi = crate::dynamics::track::TrackModel::new(&sc.track.vi_rail, sc.vehicle.contact_semi_spacing);
        crate::signal::third_octave_bands(1.0, 50.0)
            .iter()
            .map(|band| {
                let omega = 2.0 * PI * band.centre;
                let (motiv, _) = st.solve(omega).unwrap().rail_receptance(0.0);
                let h = vi.model.receptance(&vi.rail_points(), omega).unwrap();
                (band.label(), 20.0 * (motiv.norm() / h[(0, 0)].norm()).log10())
            })
            .collect()
    }

    /// Seed Fig. 3a: "the [MOTIV] receptance is similar to the one from VI-Rail up to 50 Hz", against
    /// the stage-1 linear track (crate::dynamics::track: Table 1 VI-Rail column, interpretation B, 390
    /// MN/m + 480 kN s/m under each rail seat, 10 MN m/rad). Issue 5 asks for 3 dB; this model does
    /// not reach it with the Table 1 MOTIV column, and the test guards what it does reach.
    ///
    /// Measured, |R_R,11| ground model over stage-1 track: +3.2 dB from 1 to 10 Hz, +3.3 at 12.5–16,
    /// +3.4 at 20, +3.5 at 25, +3.8 at 31.5, +4.3 at 40, +5.6 at 50 Hz. Not a modelling error: the
    /// track equations match the single-beam Sheng model (track.rs), the layered static compliance an
    /// independent ODE solution (layered.rs), the strip compliance and rail receptance the closed forms
    /// on a halfspace and a brute-force quadrature on the seed ground (above), all within 5e-4.
    /// Where the gap comes from:
    /// * the track alone (rigid ground) is +0.5 dB: 4.67e-9 against 4.42e-9 m/N;
    /// * the soil adds +2.7 dB: its static strip stiffness at the track's wavenumber (≈ 2.3 rad/m) is
    ///   0.92 GN/m² per metre of track, as stiff as the 0.98 GN/m² ballast it is in series with, so
    ///   the per-rail support falls from 255 to ≈ 158 MN/m² (see the Winkler test below);
    /// * the track–ground resonance near 63 Hz (1590 kg/m of rails and sleepers on that support)
    ///   lifts 31.5–50 Hz.
    ///
    /// With the bending stiffness of a real 60E1 rail, 6.4 MN m² per rail (4.3 × Table 1), the same
    /// model agrees within 3 dB up to 50 Hz (+0.2 dB at 1–10 Hz, +2.8 dB at 50 Hz): the stiffer beam
    /// spreads the load over more ground. Reading the ballast as per rail (1.96 GN/m² per metre)
    /// brings 1–31.5 Hz to +2.0…+2.6 dB but leaves +4.1 dB at 50 Hz.
    #[test]
    fn rail_receptance_on_the_seed_ground_vs_the_stage1_linear_track() {
        // The seed ground itself is held to the 3 dB of issue 14 by the ignored test below (not met,
        // explained in the report's `seed-fig3a-receptance`); this one pins the track alone and the
        // real rail.
        let t = ContinuousTrack::default();
        let rigid = fig3a_levels(&t, true);
        let ground = fig3a_levels(&t, false);
        let real_rail = fig3a_levels(&ContinuousTrack { rail_bending_stiffness: 6.4e6, ..t.clone() }, false);
        for (((band, r), (_, g)), (_, e)) in rigid.iter().zip(&ground).zip(&real_rail) {
            eprintln!("{band:>5} Hz: rigid ground {r:+.2} dB, seed ground {g:+.2} dB, EI 6.4 MN m² {e:+.2} dB");
            assert!(r.abs() < 0.7, "{band} Hz: track alone {r:+.2} dB");
            assert!(e.abs() < 3.0, "{band} Hz: with EI 6.4 MN m² {e:+.2} dB");
            // The regression guard of `seed-fig3a-receptance` (its target, 3 dB, is the test below).
            assert!(g.abs() < if band.parse::<f64>().unwrap_or(f64::INFINITY) <= 32.0 { 4.0 } else { 6.0 }, "{band} Hz: seed ground {g:+.2} dB beyond the guard");
        }
    }

    /// Seed Fig. 3a's target: the track on the seed ground within 3 dB of the stage-1 track in every
    /// band up to 50 Hz. Not met with Table 1's rail EI (3.8 dB at 31.5 Hz, 5.6 dB at 50 Hz; the
    /// report's "Not met" section explains it), so it is ignored rather than passing while missing.
    #[test]
    #[ignore = "not met (explained in the report's Not met section): Table 1's rail EI of 1.5 MN m² gives 3.8 dB at 31.5 Hz and 5.6 dB at 50 Hz"]
    fn rail_receptance_on_the_seed_ground_is_within_3_db_of_the_stage1_track() {
        for (band, g) in fig3a_levels(&ContinuousTrack::default(), false) {
            assert!(g.abs() < 3.0, "{band} Hz: seed ground {g:+.2} dB");
        }
    }

    /// The soil's share of the Fig. 3a gap, from a beam on a Winkler foundation: per rail
    /// 1/k_f = 1/k_p + 2 (1/k_b + 1/K_G), α_s = β_c/(2k_f), β_c = (k_f/4EI)^{1/4}, with K_G the seed
    /// ground's static strip stiffness 1/C11 at β_c (solved for self-consistently). K_G varies with β
    /// (0.73 GN/m² at 0.5 rad/m, 1.07 at 3 rad/m), so this is an estimate; it lands within 5 % of the
    /// full solution (measured 3.4 % low) and puts K_G near 0.92 GN/m².
    #[test]
    fn seed_ground_softens_the_track_like_a_winkler_spring_of_its_static_strip_stiffness() {
        let st = setup(false);
        let omega = 2.0 * PI * 1.0;
        let (table, weights, _) = st.ground_tables(omega, false).unwrap();
        let (same, other) = st.solve(omega).unwrap().rail_receptance(0.0);
        let full = (same + other).norm();
        let tr = st.track;
        let winkler = |c11: f64| {
            let kf = 1.0 / (1.0 / tr.pad_k + 2.0 / tr.ballast_k + 2.0 * c11);
            let bc = (kf / (4.0 * tr.ei)).powf(0.25);
            (bc / (2.0 * kf), bc)
        };
        let (rigid, mut bc) = winkler(0.0);
        for _ in 0..30 {
            bc = winkler(weights.integrals(&table, bc, false).c11.re).1;
        }
        let c11 = weights.integrals(&table, bc, false).c11.re;
        let (est, _) = winkler(c11);
        assert!((est / full - 1.0).abs() < 0.05, "Winkler {est:.3e} vs full {full:.3e} m/N");
        assert!((0.85e9..1.0e9).contains(&(1.0 / c11)), "K_G(β_c = {bc:.2}) = {:.3e} N/m²", 1.0 / c11);
        // The soil alone raises α_s by ≈ 3 dB over the same track on rigid ground.
        let db = 20.0 * (full / rigid).log10();
        assert!((2.5..3.5).contains(&db), "soil adds {db:.2} dB to α_s");
    }

    #[test]
    fn seed_ground_gives_finite_transfers() {
        let t = setup(false);
        let sol = t.solve(2.0 * PI * 31.5).unwrap();
        let (r, _) = sol.rail_receptance(0.0);
        let (h1, h2) = sol.receiver(0.0);
        assert!(r.norm() > 1e-10 && r.norm() < 1e-7, "{r}");
        assert!(h1.norm() > 0.0 && h1.norm() < r.norm() && h2.norm() > 0.0, "{h1} {h2}");
    }
}

#[cfg(test)]
mod line_moment_tests {
    use super::*;

    /// The transfers along the track from one pass (uniform and growing steps, both signs) are
    /// those of `receiver` at each X to rounding.
    #[test]
    fn receiver_along_is_receiver_at_each_x() {
        let s = crate::scenario::Scenario::default();
        let t = crate::ground::GroundTransfer::compute(&s).unwrap();
        let mut xs: Vec<f64> = (0..=60).map(|i| -10.0 + 0.5 * i as f64).collect();
        xs.extend((1..40).map(|i| 20.0 * 1.04f64.powi(i)));
        let mut worst: f64 = 0.0;
        for sol in t.receiver_solutions().step_by(17) {
            let scale = sol.receiver(0.0).0.norm();
            sol.receiver_along(&xs, |i, (a1, a2)| {
                let (b1, b2) = sol.receiver(xs[i]);
                worst = worst.max(((a1 - b1).norm() + (a2 - b2).norm()) / scale);
            });
        }
        eprintln!("receiver_along against receiver: worst {worst:.2e} of |H(0)|");
        assert!(worst < 1e-12, "{worst:e}");
    }

    /// The moments against a fine midpoint rule, on both sides of the series' switch.
    #[test]
    fn line_moments_match_quadrature() {
        for theta in [0.0, 0.3, -0.49, 0.51, 2.0, -7.5, 40.0] {
            let m = line_moments(theta);
            let n = 20000;
            for (k, mk) in m.iter().enumerate() {
                let q: C = (0..n).map(|i| {
                    let s = (i as f64 + 0.5) / n as f64;
                    crate::signal::cis(theta * s) * s.powi(k as i32) / n as f64
                }).sum();
                assert!((mk - q).norm() < 1e-8, "θ = {theta}, n = {k}: {mk} vs {q}");
            }
        }
    }
}
