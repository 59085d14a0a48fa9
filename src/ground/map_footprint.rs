//! A map's points "as if this building stood here" by the physical method (issue 22): each
//! point's own footprint average A(ω) ([`super::footprint`]), from the map's β-domain solutions.
//!
//! What is shared: per frequency, one band kernel per distance (the mean across the footprint's
//! width centred there, [`FrequencySolution::receiver_kernel_bands`]: G looked up once per (β, γ)
//! node for all of them), and per offset |x| along the track one set of mean Filon weights over the
//! footprint's length for every distance ([`FrequencySolution::receiver_field_means`]). A point at
//! (x, y) divides the mean by the map's own field at (|x|, |y|) on its side: a receiver at −x has
//! the same A as one at x (the field is even in x). This is the single run's A
//! (`footprint::average`) with the receiver moved to the point, on the map's span of
//! wavenumbers instead of the single receiver's.

use super::footprint::FootprintAverage;
use super::response::on_side;
use super::transfer::{FrequencySolution, ReceiverBand};
use crate::scenario::{BuildingMethod, ReceiverSide, Scenario};
use num_complex::Complex64;
use std::sync::Arc;

type C = Complex64;

/// The footprints of a map's distances, when its scenario has a building by the physical method.
pub struct Footprints {
    /// Per distance: the band (near, far) [m] across the track ([`ReceiverBand::of_footprint`]).
    bands: Vec<(f64, f64)>,
    /// Per distance: the near edge was moved out to half the distance.
    clipped: Vec<bool>,
    /// The footprint's length along the track [m].
    length: f64,
}

/// Per frequency, `[|x|][distance]`: the footprint's mean of the field from (rail 1, rail 2).
pub type FootprintMeans = Vec<Vec<(C, C)>>;

impl Footprints {
    /// For the map's `distances` (increasing) of `s`; `None` without a building by the physical method.
    pub fn of(s: &Scenario, distances: &[f64]) -> Option<Self> {
        let b = s.receiver.building.as_ref().filter(|b| b.method == BuildingMethod::Physical)?;
        let w = b.footprint.width_m;
        let bands: Vec<(f64, f64)> = distances.iter().map(|&d| ReceiverBand::of_footprint(d, w)).collect();
        let clipped = distances.iter().zip(&bands).map(|(&d, &(near, _))| near > d - 0.5 * w).collect();
        Some(Self { bands, clipped, length: b.footprint.length_m })
    }

    /// The means at one frequency, for the offsets |x| `along` [m].
    pub fn at_frequency(&self, sol: &FrequencySolution, along: &[f64]) -> FootprintMeans {
        let kernels = sol.receiver_kernel_bands(&self.bands);
        let mut out = Vec::new();
        sol.receiver_field_means(&kernels, along, self.length, &mut out);
        out
    }

    /// A(ω) at the point (±x, y) whose offset |x| is `ix` of `along` and distance `id`, at the
    /// receiver-grid frequencies `f_hz`: `means[i]` and `centre(i)` (the map's field at the point
    /// from both rails) per frequency i.
    pub fn average(&self, f_hz: &[f64], means: &[FootprintMeans], ix: usize, id: usize, side: ReceiverSide, centre: impl Fn(usize) -> (C, C)) -> Arc<FootprintAverage> {
        let ratio = means
            .iter()
            .enumerate()
            .map(|(i, m)| {
                let (sum, centre) = (on_side(side, m[ix][id]).0, on_side(side, centre(i)).0);
                if centre.norm() > 0.0 && sum.is_finite() { sum / centre } else { C::new(1.0, 0.0) }
            })
            .collect();
        Arc::new(FootprintAverage::at_every(f_hz.to_vec(), ratio, self.clipped[id]))
    }
}
