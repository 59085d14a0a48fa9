//! A wheel flat on the map (issue 25): the flat strikes the rail at fixed track positions a
//! revolution C apart, and every grid point counts the impacts of its own averaging span.
//!
//! Where the impacts are: the single run centres its impacts on its receiver
//! ([`super::discrete`]); the map fixes them along the track so that they are the single run's
//! at the scenario's receiver: the sites X_m = x_r − ½(n_r − 1) C + m C (x_r the receiver's x,
//! n_r its impact count). A point at (x, y) counts the n(y) impacts its averaging span v T(y) holds
//! (the single run's count at that distance, at most [`MAX_IMPACTS`]): the n consecutive sites whose
//! centre is nearest x. Its receiver offsets from them are x − X_m, each through the map's own
//! fields ([`super::response::ReceiverPath`] of [`super::discrete::flat_path_offsets`]), and the
//! impacts add coherently as the single run's do ([`super::discrete::impacts_amplitudes`]).
//!
//! What follows: a point whose impacts are centred on it (x − x_r a whole number of revolutions,
//! or half a revolution off where n(y) and n_r differ in parity) is a single run with the receiver
//! moved there. Any other point sees the same impacts shifted by r (|r| ≤ C/2) from centred: the
//! level along the track is periodic with C, a physical pattern of one passage (the flat's phase
//! on the track), which the single run, centred by construction, does not show. Where r crosses
//! ±C/2 the counted span moves on by one impact.

use super::discrete::{centred_offsets, flat_path_offsets, impact_count, impacts_amplitudes};
use super::energy::DelayedSumWeights;
use super::response::{ContactForces, DynamicAmplitudes, GroundTransfer, ReceiverPath};
use crate::error::ChainError;
use crate::scenario::{DiscreteSource, Scenario};

pub use super::discrete::MAX_IMPACTS;

/// The flat's impact sites and every distance's count.
pub struct FlatSites {
    /// A site X_0 [m] and the revolution length C [m].
    origin: f64,
    c: f64,
    /// Per map distance: the impacts a point there counts.
    counts: Vec<usize>,
    /// Per distinct count: the delays' energy weights (after [`FlatSites::with_forces`]).
    weights: Vec<(usize, DelayedSumWeights)>,
}

impl FlatSites {
    /// The sites of a wheel-flat scenario at the map's `distances` [m] (`None` for another source).
    pub fn of(s: &Scenario, distances: &[f64]) -> Option<Self> {
        if s.excitation.discrete != DiscreteSource::WheelFlat {
            return None;
        }
        let c = s.excitation.wheel_flat.revolution_length(s.vehicle.wheel_radius);
        let n_r = impact_count(s);
        let origin = s.receiver.along_track - 0.5 * (n_r - 1) as f64 * c;
        let counts = distances.iter().map(|&d| impact_count(&super::map::point_scenario(s, 0.0, d))).collect();
        Some(Self { origin, c, counts, weights: Vec::new() })
    }

    /// Revolution length C [m].
    pub fn revolution_length(&self) -> f64 {
        self.c
    }

    /// The receiver offsets [m] of a point at `x` [m] and distance index `id` from the impacts it
    /// counts, in passage order.
    pub fn offsets_at(&self, x: f64, id: usize) -> Vec<f64> {
        let n = self.counts.get(id).copied().unwrap_or(1);
        let half = 0.5 * (n - 1) as f64;
        // The first of the n consecutive sites whose centre X_0 + (m0 + half) C is nearest x.
        let m0 = ((x - self.origin) / self.c - half).round();
        let r = x - (self.origin + (m0 + half) * self.c);
        centred_offsets(n, self.c).into_iter().map(|o| o + r).collect()
    }

    /// Every receiver offset the map's points need for the flat [m]: |x − X_m + a_j| over the grid's
    /// x, the sites each counts and the wheelsets.
    pub fn field_offsets(&self, a: &[f64], x_m: &[f64]) -> Vec<f64> {
        let mut out = Vec::new();
        for &x in x_m {
            for id in self.distinct_count_rows() {
                for o in self.offsets_at(x, id) {
                    out.extend(flat_path_offsets(a, o));
                }
            }
        }
        out
    }

    /// Per grid x, the offset of the nearest impact of every distance, |r| [m] (for the noise flags).
    pub fn nearest_offsets(&self, x_m: &[f64]) -> Vec<f64> {
        x_m.iter().flat_map(|&x| self.distinct_count_rows().map(move |id| self.nearest_offset(x, id))).collect()
    }

    /// |x − nearest impact| [m] of a point at `x`, distance index `id`.
    pub fn nearest_offset(&self, x: f64, id: usize) -> f64 {
        self.offsets_at(x, id).into_iter().map(f64::abs).fold(f64::INFINITY, f64::min)
    }

    /// One distance index per distinct count.
    fn distinct_count_rows(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.counts.len()).filter(|&i| !self.counts[..i].contains(&self.counts[i]))
    }

    /// With the energy weights of every distinct count's delays τ_m = m C / v on the force
    /// frequencies (one set per count, shared by its points).
    pub fn with_forces(mut self, forces: &ContactForces, t: &GroundTransfer, speed: f64) -> Self {
        let mut counts: Vec<usize> = self.counts.clone();
        counts.sort_unstable();
        counts.dedup();
        let c = self.c;
        self.weights = crate::parallel::par_map(&counts, |&n| {
            let tau: Vec<f64> = (0..n).map(|m| m as f64 * c / speed).collect();
            (n, DelayedSumWeights::new(&forces.f_hz, &tau, &t.bands))
        });
        self
    }

    /// The energy weights of distance index `id`'s impacts.
    pub fn weights(&self, id: usize) -> Option<&DelayedSumWeights> {
        let n = *self.counts.get(id)?;
        self.weights.iter().find(|(k, _)| *k == n).map(|(_, w)| w)
    }

    /// The dynamic amplitudes of a point at `x` [m], distance index `id`: its impacts through
    /// `path_of(xs, x_r)`, the map's receiver path at offsets `xs` for a receiver at `x_r`.
    pub fn amplitudes(
        &self,
        t: &GroundTransfer,
        s: &Scenario,
        forces: &ContactForces,
        x: f64,
        id: usize,
        mut path_of: impl FnMut(Vec<f64>, f64) -> Result<ReceiverPath, ChainError>,
    ) -> Result<DynamicAmplitudes, ChainError> {
        let a = forces.offsets();
        impacts_amplitudes(t, s, forces, &self.offsets_at(x, id), |x_r| path_of(flat_path_offsets(a, x_r), x_r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::presets;

    fn flat() -> Scenario {
        presets::find("wheel-flat-50mm-80kmh").unwrap().scenario()
    }

    /// At the scenario's receiver the sites are the single run's impacts; a whole revolution on, the
    /// same offsets; at another distance with a count of the other parity, centred half a
    /// revolution off.
    #[test]
    fn sites_reproduce_the_single_run_at_its_receiver_and_repeat_with_the_revolution() {
        let s = flat();
        let d = s.receiver.distance;
        let distances = [4.0, d, 100.0];
        let sites = FlatSites::of(&s, &distances).unwrap();
        let c = sites.revolution_length();
        let single = super::super::discrete::impact_offsets(&s);
        let at = sites.offsets_at(s.receiver.along_track, 1);
        assert_eq!(at.len(), single.len());
        assert!(at.iter().zip(&single).all(|(a, b)| (a - b).abs() < 1e-12), "{at:?} vs {single:?}");
        for m in [-3.0, 2.0, 7.0] {
            let on = sites.offsets_at(s.receiver.along_track + m * c, 1);
            assert!(on.iter().zip(&single).all(|(a, b)| (a - b).abs() < 1e-9));
        }
        // 4 m: 11 impacts, 16 m: 19 (the same parity); 100 m: the cap, 64 (the other parity).
        assert_eq!(sites.counts, [11, single.len(), MAX_IMPACTS]);
        let near = sites.offsets_at(s.receiver.along_track, 0);
        assert!((near[5]).abs() < 1e-9 && near.len() == 11);
        let far = sites.offsets_at(s.receiver.along_track + 0.5 * c, 2);
        assert!(far.iter().zip(centred_offsets(MAX_IMPACTS, c)).all(|(a, b)| (a - b).abs() < 1e-9));
        // Between centred points the impacts shift by r, at most half a revolution.
        let shifted = sites.offsets_at(s.receiver.along_track + 0.3 * c, 1);
        assert!(shifted.iter().zip(&single).all(|(a, b)| (a - b - 0.3 * c).abs() < 1e-9));
        assert!((sites.nearest_offset(s.receiver.along_track + 0.3 * c, 1) - 0.3 * c).abs() < 1e-9);
        // A crossing has no sites.
        assert!(FlatSites::of(&Scenario::default(), &distances).is_none());
    }

    /// Far from the grid's ends or not, a point's level repeats a revolution on (the same impacts
    /// shifted by one site), and differs within the revolution (the flat's phase on the track).
    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test)")]
    fn the_level_along_the_track_is_periodic_with_the_revolution() {
        let s = flat();
        let c = s.excitation.wheel_flat.revolution_length(s.vehicle.wheel_radius);
        let x0 = 0.37 * c;
        let x: Vec<f64> = [0.0, 0.25, 1.0, 2.0, 5.0].iter().map(|m| x0 + m * c).collect();
        let grid = crate::ground::map::MapGrid::with_receiver(x.clone(), vec![-30.0, 16.0], &s);
        let t0 = std::time::Instant::now();
        let (_, map) = crate::chain::Chain::default().run_map(&s, &grid, &mut |_| {}).unwrap();
        eprintln!("flat map {} points: {:?}", grid.x_m.len() * grid.y_m.len(), t0.elapsed());
        let col = |xq: f64| map.x_m.iter().position(|&v| (v - xq).abs() < 1e-9).unwrap();
        for iy in 0..map.y_m.len() {
            let base = &map.band_levels_db[iy][col(x[0])];
            for &xq in &[x[2], x[3], x[4]] {
                let other = &map.band_levels_db[iy][col(xq)];
                let worst = base.iter().zip(other).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                assert!(worst < 1e-6, "y = {}: x = {xq} vs {}: {worst} dB", map.y_m[iy], x[0]);
            }
            let quarter = (map.dynamic_db[iy][col(x[0])] - map.dynamic_db[iy][col(x[1])]).abs();
            eprintln!("y = {}: dynamic {} dB at x0, {} dB a quarter revolution on", map.y_m[iy], map.dynamic_db[iy][col(x[0])], map.dynamic_db[iy][col(x[1])]);
            assert!(quarter > 1e-4, "y = {}: a quarter revolution changes nothing ({quarter} dB)", map.y_m[iy]);
        }
    }
}
