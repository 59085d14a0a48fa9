//! Stage 3 of a wheel flat (issue 25 item 3): the flat sits on the leading wheelset and strikes the
//! rail once per revolution all along the passage, not at one place as a crossing or a joint does.
//!
//! Each impact n is placed at x_n = X_0 + n C (C the revolution length) and drives the ground
//! through the transfer from x_n to the receiver, as the crossing's single impact does from x = 0;
//! only the flat wheelset meets the equivalent roughness (the one impact of stage 1's record), at
//! τ_n = n C / v. The impacts span the averaging length v T centred on the receiver (at most
//! [`MAX_IMPACTS`], the nearest). They add coherently: each impact's amplitude carries the phase of
//! its own rail-to-receiver transfer relative to the nearest impact's. Approximation: every impact
//! is the first one's (stage 1 starts at rest; the record shows whether the previous impact's
//! response has died out within a revolution).

use super::response::{on_side, ContactForces, DynamicAmplitudes, GroundTransfer, PathAtForces, ReceiverPath};
use crate::error::ChainError;
use crate::scenario::Scenario;
use num_complex::Complex64 as C;

/// Most impacts a passage counts (the nearest to the receiver).
pub const MAX_IMPACTS: usize = 64;

/// How many impacts a receiver counts: the revolutions within its averaging span v T, at least
/// one and at most [`MAX_IMPACTS`].
pub fn impact_count(s: &Scenario) -> usize {
    let c = s.excitation.wheel_flat.revolution_length(s.vehicle.wheel_radius);
    ((s.speed * s.averaging_time() / c).floor() as usize).clamp(1, MAX_IMPACTS)
}

/// Receiver offsets along the track from `n` impacts a revolution `c` [m] apart centred on the
/// receiver [m], in passage order (the first impact the earliest, the largest offset).
pub fn centred_offsets(n: usize, c: f64) -> Vec<f64> {
    (0..n).map(|k| 0.5 * (n - 1) as f64 * c - k as f64 * c).collect()
}

/// Receiver offsets along the track from each impact [m] (nearest first is not implied: in passage
/// order, the first impact the earliest). The receiver sits mid-span.
pub fn impact_offsets(s: &Scenario) -> Vec<f64> {
    centred_offsets(impact_count(s), s.excitation.wheel_flat.revolution_length(s.vehicle.wheel_radius))
}

/// The receiver offsets |x_r|, |x_r + a_j| [m] the flat wheelset's impact needs (the flat on the
/// leading wheelset, a_0 = 0): the direct path and every wheelset's force.
pub fn flat_path_offsets(a: &[f64], x_r: f64) -> Vec<f64> {
    let mut x: Vec<f64> = std::iter::once(x_r.abs()).chain(a.iter().map(|aj| (x_r - (a[0] - aj)).abs())).collect();
    x.sort_by(f64::total_cmp);
    x.dedup_by(|p, q| (*p - *q).abs() <= 1e-9);
    x
}

/// The dynamic amplitudes of the flat's impacts (see the module docs): one entry of `b` and `tau`
/// per impact.
pub fn flat_amplitudes(t: &GroundTransfer, s: &Scenario, forces: &ContactForces) -> Result<DynamicAmplitudes, ChainError> {
    let a = s.vehicle.axle_offsets();
    let sols: Vec<_> = t.receiver_solutions().collect();
    impacts_amplitudes(t, s, forces, &impact_offsets(s), |x_r| {
        let xs = flat_path_offsets(&a, x_r);
        ReceiverPath::new(t, xs.clone(), x_r, |i, k| on_side(s.receiver.side, sols[i].receiver(xs[k])))
    })
}

/// The flat's impacts at receiver offsets `x_rels` [m] (passage order, a revolution apart), each
/// through the receiver path `path_of(x_r)` ([`flat_path_offsets`]): the single run's from its own
/// transfer functions, a map point's from the map's fields.
pub fn impacts_amplitudes(
    t: &GroundTransfer,
    s: &Scenario,
    forces: &ContactForces,
    x_rels: &[f64],
    mut path_of: impl FnMut(f64) -> Result<ReceiverPath, ChainError>,
) -> Result<DynamicAmplitudes, ChainError> {
    let c = s.excitation.wheel_flat.revolution_length(s.vehicle.wheel_radius);
    let nearest = x_rels.iter().enumerate().min_by(|x, y| x.1.abs().total_cmp(&y.1.abs())).map_or(0, |(i, _)| i);
    let mut per_impact = Vec::with_capacity(x_rels.len());
    for &x_r in x_rels {
        let path = path_of(x_r)?;
        let at = PathAtForces::new(t, &path, forces);
        per_impact.push(at.amplitude_of(&path, x_r, forces, 0));
    }
    let reference = per_impact.get(nearest).map(|p| p.1.clone()).unwrap_or_default();
    let b = per_impact
        .into_iter()
        .map(|(b, phase)| b.iter().zip(&phase).zip(&reference).map(|((b, p), r)| b * p / r).collect::<Vec<C>>())
        .collect();
    let tau = (0..x_rels.len()).map(|n| n as f64 * c / s.speed).collect();
    Ok(DynamicAmplitudes { f_hz: forces.f_hz.clone(), b, tau, transfer_phase: reference })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::energy::delayed_sum_energy;
    use crate::ground::response::{contact_forces_with_progress, vehicle_model, DynamicInput, TrainTransfer};
    use crate::scenario::presets;

    #[test]
    fn impacts_are_a_revolution_apart_around_the_receiver() {
        let s = presets::find("wheel-flat-50mm-80kmh").unwrap().scenario();
        let x = impact_offsets(&s);
        let c = s.excitation.wheel_flat.revolution_length(s.vehicle.wheel_radius);
        assert_eq!(x.len(), (s.speed * s.averaging_time() / c).floor() as usize);
        assert!(x.windows(2).all(|w| (w[0] - w[1] - c).abs() < 1e-12));
        assert!((x[0] + x[x.len() - 1]).abs() < 1e-12);
    }

    /// The impacts add coherently; in bands holding several harmonics of the revolution frequency
    /// v/C (7.7 Hz at 80 km/h) that is close to adding their energies, as the comb averages out.
    #[test]
    fn coherent_impacts_carry_about_the_sum_of_their_energies() {
        let s = presets::find("wheel-flat-50mm-80kmh").unwrap().scenario();
        let mut chain = crate::chain::Chain::default();
        let r = chain.run(&s, &mut |_| {}).unwrap();
        let t = GroundTransfer::compute(&s).unwrap();
        let tt = TrainTransfer::compute(&t, &s).unwrap();
        let kh = 1.0 / r.receptance.as_ref().unwrap().contact[0][0][0].re;
        let input = DynamicInput { roughness: r.roughness.as_ref().unwrap(), contact_stiffness: kh, crossing_time_s: 0.0 };
        let (vehicle, _) = vehicle_model(&s);
        let forces = contact_forces_with_progress(&t, &tt, &s, input, vehicle.as_ref(), &mut |_| {}).unwrap();
        let d = flat_amplitudes(&t, &s, &forces).unwrap();
        assert_eq!(d.b.len(), impact_offsets(&s).len());
        let coherent = d.band_energies(&t.bands);
        let mut incoherent = vec![0.0; t.bands.len()];
        for b in &d.b {
            for (sum, e) in incoherent.iter_mut().zip(delayed_sum_energy(&d.f_hz, std::slice::from_ref(b), &[0.0], &t.bands)) {
                *sum += e;
            }
        }
        let mut worst: f64 = 0.0;
        for ((band, c), i) in t.bands.iter().zip(&coherent).zip(&incoherent) {
            if band.centre >= 50.0 && band.centre <= 250.0 {
                worst = worst.max((10.0 * (c / i).log10()).abs());
            }
        }
        assert!(worst < 3.0, "coherent vs energy sum: {worst} dB");
        // The chain's own dynamic part is this one.
        let g = r.ground.as_ref().unwrap();
        let i63 = t.bands.iter().position(|b| (b.centre - 63.0).abs() < 1.0).unwrap();
        let level = crate::signal::level_db(coherent[i63], s.averaging_time(), g.reference_m_per_s);
        assert!((level - g.dynamic_db[i63]).abs() < 1e-9, "{level} vs {}", g.dynamic_db[i63]);
    }
}
