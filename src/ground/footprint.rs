//! The free-field motion averaged over a building's footprint, with its phase (kinematic
//! interaction, issue 22): for a unit load on the crossing rail at the crossing (x = 0, where the
//! dynamic loads act), the mean of the vertical transfer H(x, y, ω) over the rectangle
//! x_r ± L/2 along the track, d ± W/2 across it, per H at its centre (the receiver):
//!   A(ω) = (1/LW) ∫∫ H(x, y, ω) dx dy / H(x_r, d, ω).
//! The ground computes it from the same β-domain solutions and strip kernels as the map: the mean
//! across the track in closed form (`FrequencySolution::receiver_kernel_band`: the mean of e^{iγy}
//! over the width is a sinc in γ, integrated with the strip's own node rule), and along the track
//! in closed form too (`receiver_field_mean`: the mean of cos(βx) over the length, integrated with
//! the β nodes' Filon rule; Gauss–Legendre points in x of the kernel's field are its check,
//! [`average_by_points`]); the building consumes it. Far from
//! the source, on a homogeneous halfspace, A → sinc(k̃W/2) with k̃ the Rayleigh wavenumber (the
//! plane wave across the footprint), which the validation report checks.

use super::evanescent::gauss_legendre;
use super::response::{on_side, GroundTransfer};
use super::transfer::ReceiverBand;
use crate::interp;
use crate::scenario::{Footprint, Scenario};
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// Gauss–Legendre points per interval at least, and the most per direction.
const MIN_POINTS: usize = 4;
const MAX_POINTS: usize = 128;

/// A(ω) at the receiver-grid frequencies (Results-free: the building's input).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FootprintAverage {
    /// ln f [ln Hz].
    ln_f: Vec<f64>,
    /// A(ω) [-] (the footprint's mean over the centre's transfer).
    pub ratio: Vec<C>,
    /// Frequencies [Hz].
    pub f_hz: Vec<f64>,
    /// The near edge was moved out to half the receiver distance (the footprint reached nearer the
    /// track than the transfer functions' wavenumbers serve).
    pub clipped: bool,
    /// Frequencies computed (the others interpolated).
    pub computed: usize,
}

impl FootprintAverage {
    /// A(ω) given at every one of the frequencies `f_hz` [Hz] (increasing, > 0).
    pub fn at_every(f_hz: Vec<f64>, ratio: Vec<C>, clipped: bool) -> Self {
        let computed = ratio.len();
        Self { ln_f: f_hz.iter().map(|f| f.ln()).collect(), ratio, f_hz, clipped, computed }
    }

    /// A at f [Hz]: cubic in ln f between the receiver-grid frequencies, held beyond.
    pub fn at(&self, f: f64) -> C {
        interp::cubic_held(&self.ln_f, &self.ratio, f.max(1e-6).ln()).unwrap_or(C::new(1.0, 0.0))
    }

    /// A at the bins k·df, k < n [Hz]: [`FootprintAverage::at`] at each, walked along the bins.
    pub fn at_bins(&self, n: usize, df: f64) -> Vec<C> {
        if self.ratio.is_empty() {
            return vec![C::new(1.0, 0.0); n];
        }
        interp::cubic_held_along(&self.ln_f, &self.ratio, (0..n).map(|k| (k as f64 * df).max(1e-6).ln()))
    }

    /// The largest |A − A_other| over the frequencies both have, and where [Hz] (checks).
    pub fn largest_difference(&self, other: &Self) -> (f64, f64) {
        self.ratio.iter().zip(&other.ratio).zip(&self.f_hz).map(|((a, b), &f)| ((a - b).norm(), f)).fold((0.0, 0.0), |x, y| if y.0 > x.0 { y } else { x })
    }
}

/// Gauss–Legendre points needed for e^{iφ} over an interval where φ changes by `phase` [rad]: a
/// polynomial of degree ≈ phase + 10 represents it, which n = (phase + 10)/2 points integrate;
/// `density` scales it.
fn points_for(phase: f64, density: f64) -> usize {
    ((density * 0.5 * (phase + 10.0)).ceil() as usize).clamp(MIN_POINTS, MAX_POINTS)
}

/// Nodes and weights (summing to 1) of an n-point Gauss–Legendre rule on [a, b].
fn rule_on(a: f64, b: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let (x, w) = gauss_legendre(n);
    (x.iter().map(|t| 0.5 * (a + b) + 0.5 * (b - a) * t).collect(), w.iter().map(|w| 0.5 * w).collect())
}

/// The coarsest step (in receiver-grid frequencies) of [`average`]'s refinement, and the
/// largest |A(midpoint) − the cubic through the neighbours| that still lets a gap be interpolated.
const COARSE_STEP: usize = 16;
const REFINE_TOL: f64 = 3e-3;

/// A(ω) of `footprint` centred on `s`'s receiver, from the transfer functions `t` of `s` (its
/// receiver distance): the mean in closed form across the track (the band kernel) and along it
/// ([`FrequencySolution::receiver_field_mean`](super::transfer::FrequencySolution::receiver_field_mean)).
/// Computed at every `COARSE_STEP`th receiver-grid frequency, then at each gap's midpoint: where
/// it differs from the cubic in ln f through the nodes known so far by at most `REFINE_TOL`, the
/// gap's other frequencies are interpolated (cubic in ln f on the nodes, now twice as dense: the
/// error falls ≈ 16-fold), else both halves are refined again ([`average_every`] computes them all).
///
/// When the transfer functions were solved with the footprint's band ([`band`]: a building by the
/// physical method), its mean kernel is already there at every frequency, from the solve's own
/// look-ups of G: then A is computed at every receiver-grid frequency from it (what
/// [`average_every`] gives, up to rounding).
pub fn average(t: &GroundTransfer, s: &Scenario, footprint: &Footprint) -> FootprintAverage {
    let (near, far) = ReceiverBand::of_footprint(s.receiver.distance, footprint.width_m);
    let solved = t.receiver_solutions().all(|sol| sol.solved_kernel_band(near, far).is_some());
    average_with(t, s, footprint, Along::ClosedForm, (!solved).then_some((COARSE_STEP, REFINE_TOL)))
}

/// The band (near, far) [m] across the track of the scenario's building footprint when the building
/// is by the physical method (what the transfer functions solve its mean kernel for), else `None`.
pub fn band(s: &Scenario) -> Option<(f64, f64)> {
    let b = s.receiver.building.as_ref().filter(|b| b.method == crate::scenario::BuildingMethod::Physical)?;
    Some(ReceiverBand::of_footprint(s.receiver.distance, b.footprint.width_m))
}

/// [`average`] computed at every receiver-grid frequency (the reference of its interpolation).
pub fn average_every(t: &GroundTransfer, s: &Scenario, footprint: &Footprint) -> FootprintAverage {
    average_with(t, s, footprint, Along::ClosedForm, None)
}

/// [`average_every`] with the mean along the track by Gauss–Legendre points in x of the band
/// kernel's field instead of the closed form (its independent check): per frequency, from the
/// phase the slowest wave (0.9 × the slowest shear speed) turns along the near edge, times
/// `density`.
pub fn average_by_points(t: &GroundTransfer, s: &Scenario, footprint: &Footprint, density: f64) -> FootprintAverage {
    average_with(t, s, footprint, Along::Points(density), None)
}

#[derive(Clone, Copy)]
enum Along {
    ClosedForm,
    Points(f64),
}

/// Values at `n` abscissae `xs` (increasing) from `eval` on a subset: every `step`th and the last,
/// then gap midpoints where the cubic through the known nodes misses them by more than `tol`
/// (`eval` maps indices to values, in a batch); the rest cubic on the known nodes. With the
/// number evaluated.
fn refined<T: interp::Linear + Default + Copy>(xs: &[f64], step: usize, tol: f64, dist: impl Fn(T, T) -> f64, eval: impl Fn(&[usize]) -> Vec<T>) -> (Vec<T>, usize) {
    let n = xs.len();
    if n == 0 {
        return (Vec::new(), 0);
    }
    let mut known: Vec<Option<T>> = vec![None; n];
    let mut first: Vec<usize> = (0..n).step_by(step.max(1)).collect();
    if first.last() != Some(&(n - 1)) {
        first.push(n - 1);
    }
    for (&i, v) in first.iter().zip(eval(&first)) {
        known[i] = Some(v);
    }
    let mut gaps: Vec<(usize, usize)> = first.windows(2).map(|w| (w[0], w[1])).filter(|(a, b)| b - a >= 2).collect();
    while !gaps.is_empty() {
        let (nodes, values): (Vec<f64>, Vec<T>) = known.iter().enumerate().filter_map(|(i, v)| v.map(|v| (xs[i], v))).unzip();
        let mids: Vec<usize> = gaps.iter().map(|(a, b)| (a + b) / 2).collect();
        let got = eval(&mids);
        let mut next = Vec::new();
        for (&(a, b), (&m, v)) in gaps.iter().zip(mids.iter().zip(got)) {
            let guess = interp::cubic_held(&nodes, &values, xs[m]).unwrap_or_default();
            known[m] = Some(v);
            if dist(guess, v) > tol {
                next.extend([(a, m), (m, b)].into_iter().filter(|(a, b)| b - a >= 2));
            }
        }
        gaps = next;
    }
    let (nodes, values): (Vec<f64>, Vec<T>) = known.iter().enumerate().filter_map(|(i, v)| v.map(|v| (xs[i], v))).unzip();
    let count = nodes.len();
    (known.iter().zip(xs).map(|(v, &x)| v.unwrap_or_else(|| interp::cubic_held(&nodes, &values, x).unwrap_or_default())).collect(), count)
}

fn average_with(t: &GroundTransfer, s: &Scenario, footprint: &Footprint, along: Along, step: Option<(usize, f64)>) -> FootprintAverage {
    let d = s.receiver.distance;
    let x_r = s.receiver.along_track;
    let (near, far) = ReceiverBand::of_footprint(d, footprint.width_m);
    let (x0, x1) = (x_r - 0.5 * footprint.length_m, x_r + 0.5 * footprint.length_m);
    let f_hz = t.receiver_grid.frequencies().to_vec();
    // For the points' rule: the phase per Hz the slowest wave (0.9 × the slowest shear speed)
    // turns over the near edge's path-length change along the track (from its nearest to its
    // farthest point).
    let c_slow = 0.9 * s.soil.iter().map(|l| l.shear_wave_speed).fold(f64::INFINITY, f64::min);
    let r = |x: f64| x.hypot(near);
    let along_path = if x0 <= 0.0 && x1 >= 0.0 { r(x0).max(r(x1)) - near } else { (r(x0) - r(x1)).abs() };
    let phase_per_hz = 2.0 * PI / c_slow * along_path;
    let one = |(sol, &f): (&super::transfer::FrequencySolution, &f64)| -> C {
        // Across the track: one kernel of the mean over the width; the centre's is the solution's
        // own (the receiver's transfer, at `d`).
        let computed;
        let band = match sol.solved_kernel_band(near, far) {
            Some(k) => k,
            None => {
                computed = sol.receiver_kernel_band(near, far);
                &computed
            }
        };
        let centre = on_side(s.receiver.side, sol.receiver(x_r.abs())).0;
        let sum = match along {
            Along::ClosedForm => on_side(s.receiver.side, sol.receiver_field_mean(band, x0, x1)).0,
            Along::Points(density) => {
                let (xs, wx) = rule_on(x0, x1, points_for(phase_per_hz * f, density));
                let offsets: Vec<f64> = xs.iter().map(|x| x.abs()).collect();
                let mut field = Vec::new();
                sol.receiver_field(std::slice::from_ref(band), &offsets, &mut field);
                wx.iter().zip(&field).map(|(w, row)| on_side(s.receiver.side, row[0]).0 * *w).sum()
            }
        };
        if centre.norm() > 0.0 && sum.is_finite() { sum / centre } else { C::new(1.0, 0.0) }
    };
    let sols: Vec<_> = t.receiver_solutions().zip(&f_hz).collect();
    let eval = |idx: &[usize]| -> Vec<C> { crate::parallel::par_map(idx, |&i| one(sols[i])) };
    let ln_f: Vec<f64> = f_hz.iter().map(|f| f.ln()).collect();
    let (ratio, computed) = match step {
        Some((step, tol)) => refined(&ln_f, step, tol, |a: C, b: C| (a - b).norm(), eval),
        None => (eval(&(0..sols.len()).collect::<Vec<_>>()), sols.len()),
    };
    FootprintAverage { ln_f, ratio, f_hz, clipped: near > d - 0.5 * footprint.width_m, computed }
}

/// The cache key of [`average`]: exactly the inputs it reads (those of the transfer functions, the
/// receiver's position and side, the footprint's extent).
pub fn key(s: &Scenario, footprint: &Footprint) -> String {
    serde_json::to_string(&(
        &s.soil,
        &s.soil_base,
        &s.track.motiv,
        &s.track.measures,
        s.receiver.distance,
        &s.numerics.ground,
        s.receiver.along_track,
        s.receiver.side,
        footprint.length_m,
        footprint.width_m,
    ))
    .unwrap_or_default()
}

/// The plane wave's average over a width W [m] with complex wavenumber k̃ [rad/m]:
/// (1/W) ∫ e^{−ik̃y} dy = sin(k̃W/2)/(k̃W/2) (the closed form A tends to far from the source).
pub fn plane_wave_average(k: C, width_m: f64) -> C {
    let x = 0.5 * k * width_m;
    if x.norm() < 1e-8 { C::new(1.0, 0.0) } else { x.sin() / x }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form mean kernel across the track is the mean of the distances' own fields (a
    /// Gauss–Legendre rule over 11–21 m with twice the points the phase asks for), on the default
    /// scenario's transfer functions, on the receiver's line and 7 m along it.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release")]
    fn the_band_kernel_is_the_mean_of_the_fields() {
        let s = Scenario::default();
        let t = GroundTransfer::compute(&s).unwrap();
        let c_slow = 0.9 * s.soil.iter().map(|l| l.shear_wave_speed).fold(f64::INFINITY, f64::min);
        let mut worst = 0.0f64;
        for (sol, &f) in t.receiver_solutions().zip(t.receiver_grid.frequencies()).step_by(17) {
            let (ys, wy) = rule_on(11.0, 21.0, points_for(2.0 * PI * f / c_slow * 10.0, 2.0));
            let band = sol.receiver_kernel_band(11.0, 21.0);
            let each = sol.receiver_kernels(&ys);
            let (mut a, mut b) = (Vec::new(), Vec::new());
            sol.receiver_field(&[band], &[0.0, 7.0], &mut a);
            sol.receiver_field(&each, &[0.0, 7.0], &mut b);
            for ix in 0..2 {
                let direct: C = b[ix].iter().zip(&wy).map(|(h, w)| h.0 * *w).sum();
                // Relative to the mean magnitude: the mean itself may cancel.
                let scale: f64 = b[ix].iter().zip(&wy).map(|(h, w)| h.0.norm() * w).sum();
                worst = worst.max((a[ix][0].0 - direct).norm() / scale);
            }
        }
        eprintln!("band kernel against the rule over distances: {worst:.2e}");
        // The distances' own kernels end at their own wavenumber cuts, the band's at the nearest's.
        assert!(worst < 1e-3, "{worst}");
        // No width: the distance's own kernel.
        for sol in t.receiver_solutions().step_by(31) {
            let (one, own) = (sol.receiver_kernel_band(13.0, 13.0), sol.receiver_kernels(&[13.0]).remove(0));
            assert_eq!(one.recv_s.len(), own.recv_s.len());
            assert!(one.recv_s.iter().zip(&own.recv_s).chain(one.recv_a.iter().zip(&own.recv_a)).all(|(a, b)| (a - b).norm() <= 1e-12 * b.norm().max(1e-300)));
        }
    }

    /// The subsampled A (computed a phase step apart, cubic in ln f between) matches the one
    /// computed at every receiver-grid frequency, for each building preset's footprint on the
    /// default scenario.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release")]
    fn the_subsampled_average_matches_the_full_one() {
        let s = Scenario::default();
        let t = GroundTransfer::compute(&s).unwrap();
        for p in &crate::building::presets::BUILDING_PRESETS {
            let fp = (p.building)().footprint;
            let t0 = std::time::Instant::now();
            let full = average_every(&t, &s, &fp);
            let t1 = std::time::Instant::now();
            let sub = average(&t, &s, &fp);
            let t2 = std::time::Instant::now();
            let (worst, at) = full.largest_difference(&sub);
            eprintln!("{}: {} of {} computed, max |ΔA| {worst:.2e} at {at:.1} Hz (|A| {:.3}), {:.0} ms -> {:.0} ms", p.key, sub.computed, full.f_hz.len(), full.at(at).norm(), (t1 - t0).as_secs_f64() * 1e3, (t2 - t1).as_secs_f64() * 1e3);
            // Measured: 132–136 of 188 computed, max |ΔA| ≤ 2.1e-3 (the transfer functions' own
            // quadrature leaves ≈ 1e-3 of jitter in A from one frequency to the next).
            assert!(sub.computed * 4 < full.f_hz.len() * 3, "{}", sub.computed);
            assert!(worst < 3e-3, "{}: {worst} at {at} Hz", p.key);
        }
    }

    /// The closed-form mean along the track is the Gauss–Legendre mean of the band kernel's field
    /// (four times the points the phase asks for), for each building preset's footprint on the
    /// default scenario, at every receiver-grid frequency. Measured: 3.5e-9, 2.2e-10, 3.5e-6 (the
    /// office's 40 m reach the 128-point cap; with 8× the points the others agree to 5e-14).
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release")]
    fn the_closed_form_along_the_track_is_the_rule_over_points() {
        let s = Scenario::default();
        let t = GroundTransfer::compute(&s).unwrap();
        for p in &crate::building::presets::BUILDING_PRESETS {
            let fp = (p.building)().footprint;
            let (closed, points) = (average_every(&t, &s, &fp), average_by_points(&t, &s, &fp, 4.0));
            let (worst, at) = closed.largest_difference(&points);
            eprintln!("{}: max |A(closed) − A(points)| {worst:.2e} at {at:.1} Hz", p.key);
            assert!(worst < 5e-6, "{}: {worst} at {at} Hz", p.key);
        }
    }

    /// With a building by the physical method the transfer functions solve the footprint band's
    /// mean kernel beside the receiver's, from the same look-ups of G: it is the kernel that
    /// `receiver_kernel_band` makes afterwards, and A from it is `average_every`'s on transfer
    /// functions solved without it. Measured: identical to the last bit on every preset's
    /// footprint (the two sum the same products in the same order).
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release")]
    fn the_band_kernel_solved_with_the_transfer_is_the_one_made_after() {
        let plain = GroundTransfer::compute(&Scenario::default()).unwrap();
        for p in &crate::building::presets::BUILDING_PRESETS {
            let mut b = (p.building)();
            b.method = crate::scenario::BuildingMethod::Physical;
            let fp = b.footprint.clone();
            let mut s = Scenario::default();
            s.receiver.building = Some(b);
            let (near, far) = band(&s).unwrap();
            let t = GroundTransfer::compute(&s).unwrap();
            let mut worst = 0.0f64;
            for sol in t.receiver_solutions() {
                let solved = sol.solved_kernel_band(near, far).expect("every receiver solution has the band's kernel");
                let made = sol.receiver_kernel_band(near, far);
                assert_eq!((solved.recv_s.len(), solved.recv_a.len()), (made.recv_s.len(), made.recv_a.len()));
                for (a, b) in solved.recv_s.iter().zip(&made.recv_s).chain(solved.recv_a.iter().zip(&made.recv_a)) {
                    worst = worst.max((a - b).norm() / b.norm().max(1e-300));
                }
            }
            let (solved, every) = (average(&t, &s, &fp), average_every(&plain, &s, &fp));
            assert_eq!(solved.computed, solved.f_hz.len());
            assert!(solved.ratio.iter().chain(&every.ratio).all(|a| a.is_finite()) && solved.ratio.len() == every.ratio.len());
            let (d, at) = solved.largest_difference(&every);
            eprintln!("{}: kernels {worst:.1e} apart (relative), A {d:.1e} at {at:.1} Hz", p.key);
            assert!(worst <= 1e-14 && d <= 1e-14, "{}: {worst}, {d}", p.key);
            // Another band (another footprint width) is not taken for this one's.
            assert!(t.receiver_solutions().all(|sol| sol.solved_kernel_band(near, far + 1.0).is_none()));
        }
        // Without a building (or by a table method) the solve makes no band kernel.
        assert!(plain.receiver_solutions().all(|sol| sol.solved_kernel_band(0.0, 0.0).is_none()) && band(&Scenario::default()).is_none());
    }

    #[test]
    fn the_rule_has_unit_weight_and_the_complex_sinc_its_real_limit() {
        let (x, w) = rule_on(2.0, 5.0, 7);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-14 && x.iter().all(|&x| x > 2.0 && x < 5.0));
        // The rule integrates e^{−iky} over the interval as the closed form does, at its point count.
        for kw in [1.0f64, 10.0, 40.0, 100.0] {
            let n = points_for(kw, 1.0);
            let (y, w) = rule_on(-0.5, 0.5, n);
            let got: C = y.iter().zip(&w).map(|(y, w)| C::new(0.0, -kw * y).exp() * w).sum();
            let want = plane_wave_average(C::new(kw, 0.0), 1.0);
            assert!((got - want).norm() < 1e-6, "kW = {kw}, n = {n}: {got} against {want}");
        }
        assert!((plane_wave_average(C::new(PI, 0.0), 1.0).re - 2.0 / PI).abs() < 1e-15);
    }
}
