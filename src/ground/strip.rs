//! The track–ground strip |y| ≤ b: its two traction modes and the γ integrals that turn G_zz into
//! the strip's compliances and the displacement at the receiver (physics-reference §3.2, §3.7).
//!
//! Traction modes (per unit length along the track):
//! * heave, p = F/(2b): Ψ1(γ) = sin(γb)/(γb);
//! * roll, p = 3My/(2b³): Ψ2(γ) = −i ψ2(γ), ψ2 = 3(sin γb − γb cos γb)/(γ²b³) [1/m].
//!
//! Per wavenumber β along the track (all integrals (1/2π)∫_{−∞}^{∞} … dγ, even integrands):
//! * C11 — heave compliance [m²/N]: centre-line displacement per unit F, ∫ G Ψ1 (Sheng et al.), or
//!   width-averaged (Galerkin), ∫ G Ψ1²;
//! * C22 — roll compliance [1/N]: work-conjugate rotation per unit M, ∫ G |Ψ2|². The centre line
//!   does not move in roll, so both coupling options use this one;
//! * T1, T2 — displacement at y = d per unit F [m²/N] and per unit M [m/N]:
//!   ∫ G Ψ1 cos(γd), ∫ G ψ2 sin(γd).
//!
//! Quadrature: for γ < 2/b the Ψ are sampled at the nodes (trapezoid, or Filon for cos γd / sin γd).
//! Beyond, every weight is written as smooth powers of 1/γ times e^{iνγ} with ν ∈ {0, b, 2b, d ± b}
//! and integrated with Filon weights, so the grid need not resolve the strip's sinc or the
//! receiver's oscillation. Beyond the last node G ≈ A/k and the non-oscillating tails are added in
//! closed form.

use super::grid::{filon_weights, filon_weights_by, Table};
use super::sine_integral::q_with_ln;
use crate::scenario::GroundCoupling;
use crate::signal::cis;
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// sin(x)/x.
pub fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// ψ2(γ) = 3(sin γb − γb cos γb)/(γ²b³) [1/m], the roll mode's transform divided by −i.
pub fn psi2(gamma: f64, b: f64) -> f64 {
    let x = gamma * b;
    if x.abs() < 1e-2 {
        gamma * (1.0 - x * x / 10.0 + x.powi(4) / 280.0)
    } else {
        3.0 * (x.sin() - x * x.cos()) / (gamma * gamma * b.powi(3))
    }
}

/// The four strip integrals at one β.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripIntegrals {
    /// Heave compliance [m²/N].
    pub c11: C,
    /// Roll compliance [1/N].
    pub c22: C,
    /// Receiver displacement per unit heave force [m²/N].
    pub t1: C,
    /// Receiver displacement per unit roll moment [m/N].
    pub t2: C,
    /// T1 and T2 of the mean across the track over the weights' band ([`StripWeights::with_band`]);
    /// zero without one.
    pub band_t1: C,
    pub band_t2: C,
}

/// Quadrature weights on the γ nodes of one frequency, so that each integral is Σ_j w_j G_j.
#[derive(Debug, Clone)]
pub struct StripWeights {
    gamma: Vec<f64>,
    w_c11: Vec<f64>,
    w_c22: Vec<f64>,
    w_t1: Vec<f64>,
    w_t2: Vec<f64>,
    b: f64,
    coupling: GroundCoupling,
    /// The receiver weights of the mean over a band of distances across the track (a physical
    /// building's footprint), looked up with the rest.
    band: Option<ReceiverWeights>,
}

/// What the weights of every receiver distance on one γ node set share: the near/far split (the
/// node γ = 2/b belongs to both), the modes Ψ1, ψ2 at the near nodes and e^{iγb} at the far ones.
struct Modes {
    split: usize,
    p1: Vec<f64>,
    p2: Vec<f64>,
    eb: Vec<C>,
}

/// The index of the near/far split of the nodes `gamma` (the first node at or beyond γ = 2/b, or
/// the last) and the two parts, which share it.
fn near_far<'a, T>(gamma: &[f64], b: f64, items: &'a [T]) -> (usize, &'a [T], &'a [T]) {
    let n = gamma.len();
    let split = gamma.iter().position(|&g| g >= 2.0 / b).unwrap_or(n.saturating_sub(1));
    if n == 0 {
        (0, &items[..0], &items[..0])
    } else {
        (split, &items[..=split], &items[split..])
    }
}

impl Modes {
    fn new(gamma: &[f64], b: f64) -> Self {
        let (split, near, far) = near_far(gamma, b, gamma);
        Self {
            split,
            p1: near.iter().map(|&g| sinc(g * b)).collect(),
            p2: near.iter().map(|&g| psi2(g, b)).collect(),
            eb: far.iter().map(|&g| cis(g * b)).collect(),
        }
    }

    /// The modes on the nodes `sub` = γ[idx[i]] (idx increasing) of this set's nodes `gamma`:
    /// taken from here where this set has them, computed where the split differs.
    fn subset(&self, gamma: &[f64], idx: &[usize], sub: &[f64], b: f64) -> Self {
        let (split, near, far) = near_far(sub, b, idx);
        let s = self.split;
        Self {
            split,
            p1: near.iter().map(|&i| if i <= s { self.p1[i] } else { sinc(gamma[i] * b) }).collect(),
            p2: near.iter().map(|&i| if i <= s { self.p2[i] } else { psi2(gamma[i], b) }).collect(),
            eb: far.iter().map(|&i| if i >= s { self.eb[i - s] } else { cis(gamma[i] * b) }).collect(),
        }
    }
}

/// Buffers of [`StripWeights::add_receiver_weights`], kept between distances.
#[derive(Default)]
struct Scratch {
    ed: Vec<C>,
    fil: Vec<C>,
    kp: Vec<C>,
    km: Vec<C>,
}

impl StripWeights {
    /// Weights for strip half-width `b` [m], receiver distance `d` [m] from the centre line, on the
    /// γ nodes `gamma` (increasing from 0).
    pub fn new(gamma: Vec<f64>, b: f64, d: f64, coupling: GroundCoupling) -> Self {
        Self::with_band(gamma, b, d, coupling, None)
    }

    /// [`StripWeights::new`] with, for `band` = Some((N, F)) [m], the weights of the mean over the
    /// distances [N, F] across the track ([`ReceiverWeights::band`]) on the same modes:
    /// [`StripWeights::integrals`] then gives its T1 and T2 from the same look-ups of G.
    pub fn with_band(gamma: Vec<f64>, b: f64, d: f64, coupling: GroundCoupling, band: Option<(f64, f64)>) -> Self {
        let modes = Modes::new(&gamma, b);
        let mut w = Self::zero(gamma, b, coupling);
        w.add_compliance_weights(&modes);
        let mut sc = Scratch::default();
        phases_at(&w.gamma, d, &mut sc.ed);
        add_receiver_weights(&w.gamma, b, &modes, d, &mut sc, &mut w.w_t1, &mut w.w_t2);
        w.band = band.and_then(|band| ReceiverWeights::bands_on(&w.gamma, b, &modes, &[band]).pop());
        w
    }

    fn zero(gamma: Vec<f64>, b: f64, coupling: GroundCoupling) -> Self {
        let n = gamma.len();
        Self { gamma, w_c11: vec![0.0; n], w_c22: vec![0.0; n], w_t1: vec![0.0; n], w_t2: vec![0.0; n], b, coupling, band: None }
    }

    /// C11 and C22: trapezoid on the sampled modes near, Filon with ν ∈ {0, b, 2b} far.
    fn add_compliance_weights(&mut self, m: &Modes) {
        let (gamma, b, split) = (&self.gamma, self.b, m.split);
        if gamma.is_empty() {
            return;
        }
        let near = &gamma[..=split];
        let trap = filon_weights(near, 0.0);
        for j in 0..near.len() {
            let (p1, p2) = (m.p1[j], m.p2[j]);
            self.w_c11[j] += trap[j].re
                * match self.coupling {
                    GroundCoupling::Centreline => p1,
                    GroundCoupling::WidthAveraged => p1 * p1,
                }
                / PI;
            self.w_c22[j] += trap[j].re * p2 * p2 / PI;
        }
        let far = &gamma[split..];
        if far.len() < 2 {
            return;
        }
        let (k0, kb, k2b) = (filon_weights(far, 0.0), filon_weights(far, b), filon_weights(far, 2.0 * b));
        let (b2, b6) = (b * b, b.powi(6));
        for (j, &g) in far.iter().enumerate() {
            let (g2, g4) = (g * g, g.powi(4));
            self.w_c11[split + j] += match self.coupling {
                // sin(bγ)/(bγ)
                GroundCoupling::Centreline => kb[j].im / (b * g),
                // (1 − cos 2bγ)/(2b²γ²)
                GroundCoupling::WidthAveraged => (k0[j].re - k2b[j].re) / (2.0 * b2 * g2),
            } / PI;
            // ψ2² = 9/(γ⁴b⁶) [(1 + x²)/2 + (x² − 1)/2 cos 2x − x sin 2x], x = bγ
            let x = b * g;
            self.w_c22[split + j] += 9.0 / (g4 * b6) * ((1.0 + x * x) / 2.0 * k0[j].re + (x * x - 1.0) / 2.0 * k2b[j].re - x * k2b[j].im) / PI;
        }
    }

    /// The γ nodes [rad/m].
    pub fn gamma(&self) -> &[f64] {
        &self.gamma
    }

    /// How the strip couples to the ground.
    pub fn coupling(&self) -> GroundCoupling {
        self.coupling
    }

    /// The integrals at wavenumber β along the track; T1 and T2 only when `receiver` (else zero).
    pub fn integrals(&self, table: &Table, beta: f64, receiver: bool) -> StripIntegrals {
        let mut cur = 0usize;
        let (mut c11, mut c22, mut t1, mut t2) = (C::default(), C::default(), C::default(), C::default());
        let (mut band_t1, mut band_t2) = (C::default(), C::default());
        let b2 = beta * beta;
        // One loop per case, written out: a test of the band inside one loop, or one generic loop
        // over both, made the solve 4–6 % more instructions (callgrind) than these.
        if let (true, Some(band)) = (receiver, &self.band) {
            for j in 0..self.gamma.len() {
                let g = self.gamma[j];
                let v = table.at(&mut cur, (b2 + g * g).sqrt());
                c11 += v * self.w_c11[j];
                c22 += v * self.w_c22[j];
                t1 += v * self.w_t1[j];
                t2 += v * self.w_t2[j];
                band_t1 += v * band.w_t1[j];
                band_t2 += v * band.w_t2[j];
            }
        } else if receiver {
            for j in 0..self.gamma.len() {
                let g = self.gamma[j];
                let v = table.at(&mut cur, (b2 + g * g).sqrt());
                c11 += v * self.w_c11[j];
                c22 += v * self.w_c22[j];
                t1 += v * self.w_t1[j];
                t2 += v * self.w_t2[j];
            }
        } else {
            for j in 0..self.gamma.len() {
                let g = self.gamma[j];
                let v = table.at(&mut cur, (b2 + g * g).sqrt());
                c11 += v * self.w_c11[j];
                c22 += v * self.w_c22[j];
            }
        }
        // Closed-form tails beyond the last node, with G ≈ A/k.
        let (_, a) = table.tail_coefficient();
        let gm = *self.gamma.last().unwrap_or(&1.0);
        let b = self.b;
        let q = 1.0 / (gm * ((gm * gm + b2).sqrt() + gm)); // ∫_Γ^∞ dγ/(γ² k)
        c11 += a
            * match self.coupling {
                GroundCoupling::Centreline => (b * gm).cos() / (b * b * gm * gm) / PI,
                GroundCoupling::WidthAveraged => q / (2.0 * b * b) / PI,
            };
        c22 += a * (9.0 * q / (2.0 * b.powi(4)) / PI);
        StripIntegrals { c11, c22, t1, t2, band_t1, band_t2 }
    }
}

/// e^{iγd} at the nodes γ, into `out`.
fn phases_at(gamma: &[f64], d: f64, out: &mut Vec<C>) {
    out.clear();
    out.extend(gamma.iter().map(|&g| cis(g * d)));
}

/// T1 and T2 weights at distance `d` added to `w_t1`, `w_t2`, with the node phases e^{iγd} in
/// `sc.ed`: Filon against cos γd / sin γd near, ν = d ± b far, with the phases
/// e^{iγ(d ± b)} = e^{iγd} e^{±iγb}.
fn add_receiver_weights(gamma: &[f64], b: f64, m: &Modes, d: f64, sc: &mut Scratch, w_t1: &mut [f64], w_t2: &mut [f64]) {
    let split = m.split;
    if gamma.is_empty() {
        return;
    }
    let near = &gamma[..=split];
    filon_weights_by(near, d, |j| sc.ed[j], &mut sc.fil);
    for j in 0..near.len() {
        w_t1[j] += sc.fil[j].re * m.p1[j] / PI;
        w_t2[j] += sc.fil[j].im * m.p2[j] / PI;
    }
    let far = &gamma[split..];
    if far.len() < 2 {
        return;
    }
    filon_weights_by(far, d + b, |j| sc.ed[split + j] * m.eb[j], &mut sc.kp);
    filon_weights_by(far, d - b, |j| sc.ed[split + j] * m.eb[j].conj(), &mut sc.km);
    let (b2, b3) = (b * b, b.powi(3));
    for (j, &g) in far.iter().enumerate() {
        let (kp, km, g2) = (sc.kp[j], sc.km[j], g * g);
        // sinc cos(γd) = [sin((d+b)γ) − sin((d−b)γ)]/(2bγ)
        w_t1[split + j] += (kp.im - km.im) / (2.0 * b * g) / PI;
        // ψ2 sin(γd) = 3/(2γ²b³)[cos((d−b)γ) − cos((d+b)γ)] − 3/(2γb²)[sin((d+b)γ) + sin((d−b)γ)]
        w_t2[split + j] += (3.0 / (2.0 * g2 * b3) * (km.re - kp.re) - 3.0 / (2.0 * g * b2) * (kp.im + km.im)) / PI;
    }
}

/// ∫ φ_j(γ) (e^{iγ·hi} − e^{iγ·lo})/(iγ(hi − lo)) dγ for the hat functions φ_j on the nodes `x`
/// (increasing, from γ ≥ 0): the mean over ν ∈ [lo, hi] of the Filon weights of e^{iγν}. On each
/// interval ∫ (e^{iγν} − 1)/γ dγ = Q(νγ_b) − Q(νγ_a) (`sine_integral::q`, entire at γ = 0) and
/// ∫ (e^{iγν} − 1) dγ in closed form; the −1s cancel between hi and lo.
pub(super) fn mean_filon_weights(x: &[f64], lo: f64, hi: f64) -> Vec<C> {
    let ln_x: Vec<f64> = x.iter().map(|g| g.ln()).collect();
    let (e_lo, e_hi): (Vec<C>, Vec<C>) = x.iter().map(|&g| (cis(lo * g), cis(hi * g))).unzip();
    let mut out = vec![C::default(); x.len()];
    mean_filon_weights_by(x, &ln_x, [(lo, &e_lo), (hi, &e_hi)], &mut out);
    out
}

/// [`mean_filon_weights`] into `out` with ln x_j and the phases e^{iν x_j} of ν = lo, hi given
/// (`ends` = [(lo, e^{i·lo·x}), (hi, e^{i·hi·x})]): a band's three calls share them, and
/// Q(ν x_j) takes ln|ν| + ln x_j.
fn mean_filon_weights_by(x: &[f64], ln_x: &[f64], ends: [(f64, &[C]); 2], out: &mut [C]) {
    out.fill(C::default());
    let width = ends[1].0 - ends[0].0;
    for ((nu, e), sign) in [ends[1], ends[0]].into_iter().zip([1.0, -1.0]) {
        if nu == 0.0 || x.is_empty() {
            continue; // e^{iγ·0} − 1 = 0
        }
        let (c, ln_nu) = (sign / width, nu.abs().ln());
        let (mut qa, mut ea) = (q_with_ln(nu * x[0], e[0], ln_nu + ln_x[0]), e[0]);
        for j in 0..x.len() - 1 {
            let (ga, gb) = (x[j], x[j + 1]);
            let eb = e[j + 1];
            let qb = q_with_ln(nu * gb, eb, ln_nu + ln_x[j + 1]);
            let h = gb - ga;
            if h > 0.0 {
                let dq = qb - qa;
                let j1 = (eb - ea) / C::new(0.0, nu) - h;
                // φ_a = (γ_b − γ)/h, φ_b = (γ − γ_a)/h; the 1/i of the mean folded in as −i.
                out[j] += (dq * gb - j1) * C::new(0.0, -c / h);
                out[j + 1] += (j1 - dq * ga) * C::new(0.0, -c / h);
            }
            (qa, ea) = (qb, eb);
        }
    }
}

/// The receiver weights (T1, T2) of one distance on a γ node set, for [`receiver_integrals`]: what
/// the map's kernels need of [`StripWeights`] (no compliance weights, the nodes kept once apart).
#[derive(Debug, Clone, Default)]
pub struct ReceiverWeights {
    w_t1: Vec<f64>,
    w_t2: Vec<f64>,
}

impl ReceiverWeights {
    /// For each of `distances` on the nodes `gamma` (increasing from 0) of a strip of half-width
    /// `b` [m], and with `half` (indices into `gamma`, increasing) the same on the nodes
    /// γ[half[i]]: the modes, e^{iγb} and e^{iγd} are computed once on the full nodes and taken
    /// from there for the half ones.
    pub fn on_nodes(gamma: &[f64], b: f64, distances: &[f64], half: Option<&[usize]>) -> (Vec<Self>, Vec<Self>) {
        let modes = Modes::new(gamma, b);
        let half = half.map(|idx| {
            let g: Vec<f64> = idx.iter().map(|&i| gamma[i]).collect();
            let m = modes.subset(gamma, idx, &g, b);
            (idx, g, m)
        });
        let mut sc = Scratch::default();
        let (mut full, mut halves) = (Vec::with_capacity(distances.len()), Vec::new());
        let zero = |n: usize| Self { w_t1: vec![0.0; n], w_t2: vec![0.0; n] };
        for &d in distances {
            phases_at(gamma, d, &mut sc.ed);
            let mut w = zero(gamma.len());
            add_receiver_weights(gamma, b, &modes, d, &mut sc, &mut w.w_t1, &mut w.w_t2);
            full.push(w);
            if let Some((idx, g, m)) = &half {
                let ed = std::mem::take(&mut sc.ed);
                sc.ed.extend(idx.iter().map(|&i| ed[i]));
                let mut w = zero(g.len());
                add_receiver_weights(g, b, m, d, &mut sc, &mut w.w_t1, &mut w.w_t2);
                halves.push(w);
                sc.ed = ed;
            }
        }
        (full, halves)
    }

    /// The weights of the mean (1/W) ∫_N^F T(d) dd over the receiver distances d ∈ [N, F] [m], W =
    /// F − N (a footprint's width across the track), in closed form rather than as a rule over
    /// distances: the single distance's weights (`add_receiver_weights`) with each Filon weight
    /// ∫ φ_j(γ) e^{iγν} dγ replaced by its mean over ν ∈ [N, F] + c (c = 0 near, ±b far),
    /// ∫ φ_j(γ) (e^{iγ(F+c)} − e^{iγ(N+c)})/(iγW) dγ ([`mean_filon_weights`]): the mean of the very
    /// rule each distance uses.
    pub fn band(gamma: &[f64], b: f64, near: f64, far: f64) -> Self {
        Self::bands(gamma, b, &[(near, far)]).pop().unwrap_or_default()
    }

    /// [`ReceiverWeights::band`] for each of `bands` (N, F) [m] on one set of nodes: the modes and
    /// ln γ made once for all of them (a map's footprints, one per distance).
    pub fn bands(gamma: &[f64], b: f64, bands: &[(f64, f64)]) -> Vec<Self> {
        Self::bands_on(gamma, b, &Modes::new(gamma, b), bands)
    }

    /// [`ReceiverWeights::bands`] with the nodes' modes given.
    fn bands_on(gamma: &[f64], b: f64, modes: &Modes, bands: &[(f64, f64)]) -> Vec<Self> {
        let ln_g: Vec<f64> = gamma.iter().map(|g| g.ln()).collect();
        bands.iter().map(|&(near, far)| Self::band_on(gamma, &ln_g, b, modes, near, far)).collect()
    }

    /// [`ReceiverWeights::band`] with the nodes' modes and ln γ given.
    fn band_on(gamma: &[f64], ln_g: &[f64], b: f64, modes: &Modes, near: f64, far: f64) -> Self {
        let width = far - near;
        if gamma.len() < 2 || !(width > 1e-9 * far.abs().max(1.0)) {
            return Self::on_nodes(gamma, b, &[near], None).0.pop().unwrap_or_default();
        }
        let split = modes.split;
        let mut w = Self { w_t1: vec![0.0; gamma.len()], w_t2: vec![0.0; gamma.len()] };
        // e^{iγN}, e^{iγF} once for the three rules; e^{iγ(N ± b)} = e^{iγN} e^{±iγb}.
        let (e_n, e_f): (Vec<C>, Vec<C>) = gamma.iter().map(|&g| (cis(near * g), cis(far * g))).unzip();
        let mut fil = vec![C::default(); split + 1];
        let near_nodes = &gamma[..=split];
        mean_filon_weights_by(near_nodes, ln_g, [(near, &e_n), (far, &e_f)], &mut fil);
        for (j, f) in fil.iter().enumerate() {
            w.w_t1[j] += f.re * modes.p1[j] / PI;
            w.w_t2[j] += f.im * modes.p2[j] / PI;
        }
        let far_nodes = &gamma[split..];
        if far_nodes.len() < 2 {
            return w;
        }
        let n = far_nodes.len();
        let shifted = |e: &[C], conj: bool| -> Vec<C> { e[split..].iter().zip(&modes.eb).map(|(e, eb)| e * if conj { eb.conj() } else { *eb }).collect() };
        let (mut kp, mut km) = (vec![C::default(); n], vec![C::default(); n]);
        mean_filon_weights_by(far_nodes, &ln_g[split..], [(near + b, &shifted(&e_n, false)), (far + b, &shifted(&e_f, false))], &mut kp);
        mean_filon_weights_by(far_nodes, &ln_g[split..], [(near - b, &shifted(&e_n, true)), (far - b, &shifted(&e_f, true))], &mut km);
        let (b2, b3) = (b * b, b.powi(3));
        for (j, &g) in far_nodes.iter().enumerate() {
            let (kp, km, g2) = (kp[j], km[j], g * g);
            w.w_t1[split + j] += (kp.im - km.im) / (2.0 * b * g) / PI;
            w.w_t2[split + j] += (3.0 / (2.0 * g2 * b3) * (km.re - kp.re) - 3.0 / (2.0 * g * b2) * (kp.im + km.im)) / PI;
        }
        w
    }

    /// Σ c_i w_i: the weights of Σ c_i T(d_i) (the receiver integrals are linear in the weights).
    #[cfg(test)]
    fn mixed(ws: &[Self], c: &[f64]) -> Self {
        let n = ws.first().map_or(0, |w| w.w_t1.len());
        let mut out = Self { w_t1: vec![0.0; n], w_t2: vec![0.0; n] };
        for (w, &ci) in ws.iter().zip(c) {
            for (o, v) in out.w_t1.iter_mut().zip(&w.w_t1) {
                *o += ci * v;
            }
            for (o, v) in out.w_t2.iter_mut().zip(&w.w_t2) {
                *o += ci * v;
            }
        }
        out
    }
}

/// T1 and T2 at β for several receiver distances at once (`weights` on the nodes `gamma`, one per
/// distance): G is looked up once per γ node. `out[i]` = (T1, T2) of `weights[i]`; `scratch`
/// keeps the looked-up values between calls.
pub fn receiver_integrals(table: &Table, beta: f64, gamma: &[f64], weights: &[ReceiverWeights], scratch: &mut Vec<C>, out: &mut [(C, C)]) {
    let b2 = beta * beta;
    let mut cur = 0usize;
    scratch.clear();
    scratch.extend(gamma.iter().map(|&g| table.at(&mut cur, (b2 + g * g).sqrt())));
    receiver_integrals_of(scratch, weights, out);
}

/// [`receiver_integrals`] from G already looked up at the weights' γ nodes (`values[j]` at node j).
pub fn receiver_integrals_of(values: &[C], weights: &[ReceiverWeights], out: &mut [(C, C)]) {
    // Two distances per pass over the values: each value is loaded once for both, and the four
    // sums are independent chains (the loop is bound by their latency, not by the arithmetic).
    let mut pairs_w = weights.chunks_exact(2);
    let mut pairs_o = out.chunks_exact_mut(2);
    for (w, o) in (&mut pairs_w).zip(&mut pairs_o) {
        let (mut s1, mut s2, mut u1, mut u2) = (C::default(), C::default(), C::default(), C::default());
        for ((((v, a), b), c), d) in values.iter().zip(&w[0].w_t1).zip(&w[0].w_t2).zip(&w[1].w_t1).zip(&w[1].w_t2) {
            s1 += v * *a;
            s2 += v * *b;
            u1 += v * *c;
            u2 += v * *d;
        }
        o[0] = (s1, s2);
        o[1] = (u1, u2);
    }
    for (w, o) in pairs_w.remainder().iter().zip(pairs_o.into_remainder()) {
        let (mut t1, mut t2) = (C::default(), C::default());
        for ((v, a), b) in values.iter().zip(&w.w_t1).zip(&w.w_t2) {
            t1 += v * *a;
            t2 += v * *b;
        }
        *o = (t1, t2);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::grid::NodeSpec;

    /// The across-track mean's closed-form weights against the exact mean (dense trapezoid of
    /// G Ψ1 (sin γF − sin γN)/(γW) and G ψ2 (cos γN − cos γF)/(γW)) and against a 400-point
    /// Gauss–Legendre rule over the distances with each distance's own weights (converged: γW ≤ 160),
    /// for a peaked G on near and far nodes up to γ = 8/m, for a narrow band, a wide one and one
    /// reaching the strip: the closed form is as accurate as the rule.
    #[test]
    fn the_band_mean_is_the_mean_of_the_distances() {
        let b = 0.75;
        let mut gamma: Vec<f64> = (0..=120).map(|i| i as f64 * 0.02).collect();
        let mut g = 2.4f64;
        while g < 8.0 {
            g *= 1.03;
            gamma.push(g.min(8.0));
        }
        let gf = |g: f64| C::new(1.0, 0.4) / C::new((g - 1.2).powi(2) + 0.05, -0.3) + 0.2 / (1.0 + g);
        let (x, wx) = crate::ground::evanescent::gauss_legendre(400);
        let apply = |w: &ReceiverWeights| -> (C, C) {
            let t1 = gamma.iter().zip(&w.w_t1).map(|(&g, a)| gf(g) * *a).sum();
            let t2 = gamma.iter().zip(&w.w_t2).map(|(&g, a)| gf(g) * *a).sum();
            (t1, t2)
        };
        for (near, far) in [(11.0, 21.0), (15.5, 16.5), (1.0, 20.0), (8.0, 28.0)] {
            let width = far - near;
            let h = 1e-4;
            let n = (8.0 / h) as usize;
            let (mut r1, mut r2) = (C::default(), C::default());
            for i in 0..=n {
                let g = i as f64 * h;
                let w = if i == 0 || i == n { 0.5 * h } else { h } / PI;
                let (mc, ms) = if g == 0.0 { (1.0, 0.0) } else { (((g * far).sin() - (g * near).sin()) / (g * width), ((g * near).cos() - (g * far).cos()) / (g * width)) };
                r1 += gf(g) * (sinc(g * b) * mc * w);
                r2 += gf(g) * (psi2(g, b) * ms * w);
            }
            let ys: Vec<f64> = x.iter().map(|t| 0.5 * (near + far) + 0.5 * width * t).collect();
            let c: Vec<f64> = wx.iter().map(|w| 0.5 * w).collect();
            let (m1, m2) = apply(&ReceiverWeights::mixed(&ReceiverWeights::on_nodes(&gamma, b, &ys, None).0, &c));
            let (b1, b2) = apply(&ReceiverWeights::band(&gamma, b, near, far));
            let e_band = ((b1 - r1).norm() / r1.norm(), (b2 - r2).norm() / r2.norm());
            let e_rule = ((m1 - r1).norm() / r1.norm(), (m2 - r2).norm() / r2.norm());
            eprintln!("[{near}, {far}] m: band {e_band:?}, rule {e_rule:?}, band − rule {:.2e} {:.2e}", (b1 - m1).norm() / r1.norm(), (b2 - m2).norm() / r2.norm());
            // The same rule averaged: the closed form and the rule over distances agree to the
            // Gauss–Legendre rule's own convergence, and both carry the nodes' linear G.
            assert!((b1 - m1).norm() < 1e-9 * r1.norm() && (b2 - m2).norm() < 1e-9 * r2.norm(), "{e_band:?} against {e_rule:?}");
        }
        // A band of no width is the distance's own weights.
        let (one, own) = (ReceiverWeights::band(&gamma, b, 16.0, 16.0), ReceiverWeights::on_nodes(&gamma, b, &[16.0], None).0.remove(0));
        assert_eq!(one.w_t1, own.w_t1);
    }

    /// Brute-force reference: dense uniform trapezoid with the modes sampled directly.
    fn brute(gfun: &dyn Fn(f64) -> C, beta: f64, b: f64, d: f64, coupling: GroundCoupling) -> StripIntegrals {
        let h = 1e-3;
        let n = (400.0 / h) as usize;
        let mut s = StripIntegrals { c11: C::default(), c22: C::default(), t1: C::default(), t2: C::default(), band_t1: C::default(), band_t2: C::default() };
        for j in 0..=n {
            let g = j as f64 * h;
            let w = if j == 0 || j == n { 0.5 * h } else { h } / PI;
            let v = gfun((beta * beta + g * g).sqrt());
            let p1 = sinc(g * b);
            let p2 = psi2(g, b);
            s.c11 += v * w * if coupling == GroundCoupling::Centreline { p1 } else { p1 * p1 };
            s.c22 += v * w * p2 * p2;
            s.t1 += v * w * p1 * (g * d).cos();
            s.t2 += v * w * p2 * (g * d).sin();
        }
        s
    }

    #[test]
    fn roll_mode_transform_matches_its_definition() {
        // Ψ2(γ) = ∫_{−b}^{b} 3y/(2b³) e^{−iγy} dy = −i ψ2(γ): check by quadrature.
        let b = 1.6;
        for g in [1e-3, 0.3, 2.0, 9.0] {
            let n = 20000;
            let mut s = C::default();
            for i in 0..=n {
                let y = -b + 2.0 * b * i as f64 / n as f64;
                let w = if i == 0 || i == n { 0.5 } else { 1.0 } * 2.0 * b / n as f64;
                s += C::new(0.0, -g * y).exp() * (3.0 * y / (2.0 * b.powi(3))) * w;
            }
            assert!((s - C::new(0.0, -psi2(g, b))).norm() < 1e-6 * psi2(g, b).abs().max(1e-3), "{g}: {s}");
        }
    }

    #[test]
    fn receiver_weights_of_the_half_nodes_are_those_made_on_the_half_nodes() {
        // `on_nodes` takes the half set's modes and phases from the full set's; the weights must
        // be the ones `StripWeights::new` makes on the half nodes directly, whichever side of the
        // near/far split γ = 2/b the half set's first far node falls.
        let b = 1.6;
        for offset in [0.0, 0.013] {
            let gamma: Vec<f64> = (0..121).map(|i| offset + 0.025 * i as f64 * (1.0 + 0.01 * i as f64)).collect();
            let idx: Vec<usize> = (0..gamma.len()).step_by(2).chain([gamma.len() - 1]).collect();
            let sub: Vec<f64> = idx.iter().map(|&i| gamma[i]).collect();
            let ds = [4.0, 16.0, 63.0];
            let (full, half) = ReceiverWeights::on_nodes(&gamma, b, &ds, Some(&idx));
            for (k, &d) in ds.iter().enumerate() {
                for (nodes, got) in [(&gamma, &full[k]), (&sub, &half[k])] {
                    let want = StripWeights::new(nodes.clone(), b, d, GroundCoupling::Centreline);
                    for (a, w) in [(&got.w_t1, &want.w_t1), (&got.w_t2, &want.w_t2)] {
                        let scale = w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                        for (x, y) in a.iter().zip(w.iter()) {
                            assert!((x - y).abs() <= 1e-15 * scale, "d = {d}: {x} vs {y}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn strip_integrals_match_brute_force_quadrature() {
        // A smooth, damped model compliance with a pole-like bump and the right 1/k tail.
        let gfun = |k: f64| C::new(1.0, 0.0) / C::new(k, 0.3) + C::new(0.2, 0.0) / C::new(k * k - 1.0, 0.25);
        let nodes = NodeSpec { fine_start: 0.05, mid_end: 0.0, mid_ratio: 0.0, fine_end: 3.0, fine_ratio: 0.004, coarse_ratio: 0.01, max_step: 1e9, end: 50.0, low_intervals: 20 }.nodes();
        let table = Table::new(nodes.clone(), |k| Some(gfun(k))).unwrap();
        let mut gamma = nodes.clone();
        let mut g = 50.0;
        while g < 400.0 {
            g *= 1.01;
            gamma.push(g);
        }
        for coupling in [GroundCoupling::Centreline, GroundCoupling::WidthAveraged] {
            let w = StripWeights::new(gamma.clone(), 1.6, 16.0, coupling);
            for beta in [0.0, 0.4, 2.0, 7.0] {
                let got = w.integrals(&table, beta, true);
                let want = brute(&gfun, beta, 1.6, 16.0, coupling);
                let scale = want.c11.norm();
                for (name, a, b) in [("c11", got.c11, want.c11), ("c22", got.c22, want.c22), ("t1", got.t1, want.t1), ("t2", got.t2, want.t2)] {
                    let tol = if name.starts_with('c') { 2e-4 * b.norm() } else { 2e-4 * scale };
                    assert!((a - b).norm() < tol, "{coupling:?} β={beta} {name}: {a} vs {b}");
                }
            }
        }
    }
}
