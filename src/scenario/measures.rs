//! Track measures (issue 23; physics-reference §14.2): resilient elements added to, or replacing
//! elements of, both track models. Absent or empty = the track exactly as without them.
//!
//! Every element is given as a product value (per sleeper, per rail seat or per area, as data sheets
//! give it) and converted here, once, to each model's units:
//! * the continuous track of stage 3 per unit length of track: per sleeper or seat ÷ sleeper spacing,
//!   per area × the ballast–ground interaction width;
//! * the moving track of stages 1–2 per wheelset: per unit length × the length of track the moving
//!   sleeper mass stands for, L = vi_rail.sleeper_mass / motiv.sleeper_mass (1 m for Table 1).
//!
//! The stiffness is complex, k(1 + iη) (hysteretic). The moving track is a time-domain model with
//! Kelvin–Voigt elements: there each element is k + iωc matched at the frequency it controls (see
//! `dynamics::track`).

use super::track::{BallastPlacement, MovingBaseplate, MovingTrack, Track};
use crate::error::Issues;
use crate::receptance::series;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// A resilient element: stiffness and loss factor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResilientElement {
    /// Dynamic stiffness [N/m] (per sleeper for an under-sleeper pad, per rail seat for a rail pad).
    pub stiffness_n_per_m: f64,
    /// Loss factor η [-].
    pub loss_factor: f64,
}

/// A resilient mat: stiffness per area (bedding modulus) and loss factor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResilientMat {
    /// Dynamic bedding modulus [N/m³] (1 N/mm³ = 10⁹ N/m³).
    pub stiffness_n_per_m3: f64,
    /// Loss factor η [-].
    pub loss_factor: f64,
}

/// A resilient baseplate per rail seat: rail – upper pad – baseplate – lower pad – sleeper. It
/// replaces the rail pad (the upper pad is the rail pad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResilientBaseplate {
    /// Baseplate mass per rail seat [kg].
    pub mass_kg: f64,
    /// Upper (rail) pad dynamic stiffness per seat [N/m].
    pub upper_pad_stiffness_n_per_m: f64,
    /// Lower (baseplate) pad dynamic stiffness per seat [N/m].
    pub lower_pad_stiffness_n_per_m: f64,
    /// Loss factor η of both pads [-].
    pub loss_factor: f64,
}

/// A floating slab (mass–spring system) per metre of track: the rails on their pads on a continuous
/// slab on bearings, in place of the sleepers and the ballast (stage 3 only: see `Track::moving_with_measures`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FloatingSlab {
    /// Slab mass per metre [kg/m].
    pub mass_kg_per_m: f64,
    /// Slab bending stiffness EI_s [N m²].
    pub bending_stiffness_n_m2: f64,
    /// Bearing stiffness per metre of track k_s [N/m²].
    pub bearing_stiffness_n_per_m2: f64,
    /// Loss factor η of the bearings [-].
    pub loss_factor: f64,
}

/// The track measures of a scenario (`track.measures`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackMeasures {
    /// Under-sleeper pad between sleeper and ballast, per sleeper (both rail seats) [N/m].
    pub under_sleeper_pad: Option<ResilientElement>,
    /// Under-ballast mat between ballast and subgrade, per area [N/m³].
    pub under_ballast_mat: Option<ResilientMat>,
    /// Rail pads replacing the track's own, per rail seat [N/m].
    pub rail_pad: Option<ResilientElement>,
    /// A resilient baseplate per rail seat, replacing the rail pad.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resilient_baseplate: Option<ResilientBaseplate>,
    /// A floating slab replacing the sleepers and the ballast (stage 3's track only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub floating_slab: Option<FloatingSlab>,
    /// Sleeper spacing [m], to turn per-sleeper and per-seat values into per unit length.
    pub sleeper_spacing: f64,
}

impl Default for TrackMeasures {
    fn default() -> Self {
        Self {
            under_sleeper_pad: None,
            under_ballast_mat: None,
            rail_pad: None,
            resilient_baseplate: None,
            floating_slab: None,
            sleeper_spacing: 0.6,
        }
    }
}

/// One element in the units of one track model: k(1 + iη) [N/m per wheelset, or N/m² per length].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementStiffness {
    pub stiffness: f64,
    pub loss_factor: f64,
}

impl ElementStiffness {
    /// k(1 + iη).
    pub fn complex(&self) -> num_complex::Complex64 {
        num_complex::Complex64::new(self.stiffness, self.stiffness * self.loss_factor)
    }
}

/// A resilient baseplate in one track model's units: mass [kg/m or kg] between two pads, per rail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseplateModel {
    pub mass: f64,
    pub upper: ElementStiffness,
    pub lower: ElementStiffness,
}

impl BaseplateModel {
    /// The two-stage element condensed at ω [rad/s] (the plate's equation eliminated): the force on
    /// the rail per rail displacement K_rr, the coupling K_c (force on the rail per sleeper
    /// displacement is −K_c) and K_ss on the sleeper side. With D = k₁ + k₂ − m ω²:
    /// K_rr = k₁ − k₁²/D, K_c = k₁k₂/D, K_ss = k₂ − k₂²/D; a massless plate gives k₁ ⊕ k₂ for all three.
    pub fn condensed(&self, omega: f64) -> (Complex64, Complex64, Complex64) {
        let (k1, k2) = (self.upper.complex(), self.lower.complex());
        let d = k1 + k2 - self.mass * omega * omega;
        (k1 - k1 * k1 / d, k1 * k2 / d, k2 - k2 * k2 / d)
    }
}

/// The measures per unit length of track (continuous model) or per wheelset (moving model).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeasureStiffnesses {
    /// Whole sleeper (both rail seats) [N/m² or N/m].
    pub under_sleeper_pad: Option<ElementStiffness>,
    /// Whole interaction width [N/m² or N/m].
    pub under_ballast_mat: Option<ElementStiffness>,
    /// Per rail [N/m² or N/m].
    pub rail_pad: Option<ElementStiffness>,
    /// Per rail [kg/m and N/m², or kg and N/m].
    pub baseplate: Option<BaseplateModel>,
}

impl TrackMeasures {
    /// No measure at all (the scenario's own track).
    pub fn is_empty(&self) -> bool {
        self.under_sleeper_pad.is_none()
            && self.under_ballast_mat.is_none()
            && self.rail_pad.is_none()
            && self.resilient_baseplate.is_none()
            && self.floating_slab.is_none()
    }

    /// The measures per unit length of track, for a ballast–ground interaction width `width` [m].
    pub fn per_length(&self, width: f64) -> MeasureStiffnesses {
        let a = self.sleeper_spacing;
        let el = |k: f64, eta: f64| ElementStiffness {
            stiffness: k,
            loss_factor: eta,
        };
        MeasureStiffnesses {
            under_sleeper_pad: self
                .under_sleeper_pad
                .map(|e| el(e.stiffness_n_per_m / a, e.loss_factor)),
            under_ballast_mat: self
                .under_ballast_mat
                .map(|e| el(e.stiffness_n_per_m3 * width, e.loss_factor)),
            rail_pad: self
                .rail_pad
                .map(|e| el(e.stiffness_n_per_m / a, e.loss_factor)),
            baseplate: self.resilient_baseplate.map(|b| BaseplateModel {
                mass: b.mass_kg / a,
                upper: el(b.upper_pad_stiffness_n_per_m / a, b.loss_factor),
                lower: el(b.lower_pad_stiffness_n_per_m / a, b.loss_factor),
            }),
        }
    }

    /// The measures per wheelset of the moving track: per length × `length` [m] of track.
    pub fn per_wheelset(&self, width: f64, length: f64) -> MeasureStiffnesses {
        let l = self.per_length(width);
        let scale = |e: Option<ElementStiffness>| {
            e.map(|e| ElementStiffness {
                stiffness: e.stiffness * length,
                ..e
            })
        };
        MeasureStiffnesses {
            under_sleeper_pad: scale(l.under_sleeper_pad),
            under_ballast_mat: scale(l.under_ballast_mat),
            rail_pad: scale(l.rail_pad),
            baseplate: l.baseplate.map(|b| BaseplateModel {
                mass: b.mass * length,
                upper: scale(Some(b.upper)).unwrap_or(b.upper),
                lower: scale(Some(b.lower)).unwrap_or(b.lower),
            }),
        }
    }

    pub(crate) fn validate(&self, path: &str, issues: &mut Issues) {
        let check = |issues: &mut Issues, f: &str, v: f64| {
            super::bounds::check(issues, &format!("{path}.{f}"), v)
        };
        check(issues, "sleeper_spacing", self.sleeper_spacing);
        for (name, e) in [
            ("under_sleeper_pad", self.under_sleeper_pad),
            ("rail_pad", self.rail_pad),
        ] {
            if let Some(e) = e {
                check(
                    issues,
                    &format!("{name}.stiffness_n_per_m"),
                    e.stiffness_n_per_m,
                );
                check(issues, &format!("{name}.loss_factor"), e.loss_factor);
            }
        }
        if let Some(m) = self.under_ballast_mat {
            check(
                issues,
                "under_ballast_mat.stiffness_n_per_m3",
                m.stiffness_n_per_m3,
            );
            check(issues, "under_ballast_mat.loss_factor", m.loss_factor);
        }
        if let Some(b) = self.resilient_baseplate {
            check(issues, "resilient_baseplate.mass_kg", b.mass_kg);
            check(issues, "resilient_baseplate.upper_pad_stiffness_n_per_m", b.upper_pad_stiffness_n_per_m);
            check(issues, "resilient_baseplate.lower_pad_stiffness_n_per_m", b.lower_pad_stiffness_n_per_m);
            check(issues, "resilient_baseplate.loss_factor", b.loss_factor);
            if self.rail_pad.is_some() {
                issues.push(format!("{path}.resilient_baseplate"), "replaces the rail pad (its upper pad is the rail pad): give either rail_pad or resilient_baseplate");
            }
        }
        if let Some(f) = self.floating_slab {
            check(issues, "floating_slab.mass_kg_per_m", f.mass_kg_per_m);
            check(issues, "floating_slab.bending_stiffness_n_m2", f.bending_stiffness_n_m2);
            check(issues, "floating_slab.bearing_stiffness_n_per_m2", f.bearing_stiffness_n_per_m2);
            check(issues, "floating_slab.loss_factor", f.loss_factor);
            if self.under_sleeper_pad.is_some() || self.under_ballast_mat.is_some() {
                issues.push(format!("{path}.floating_slab"), "replaces the sleepers and the ballast: an under-sleeper pad or an under-ballast mat has nothing to sit on");
            }
        }
    }
}

impl Track {
    /// The moving track of stages 1–2 with the track measures built in, per wheelset (what
    /// `dynamics::track` builds and `cost` rates).
    ///
    /// Stage 1 is a time-domain model of Kelvin–Voigt elements, so each changed element is the
    /// k + iωc that equals the exact complex stiffness at the frequency it controls: rail pads k(1 + iη)
    /// at the rail-on-pad resonance √(k/m_rail); the ballast spring in series with its share of the
    /// under-sleeper pad and the under-ballast mat at the track's resonance on that series stiffness,
    /// √(n k/(m_sleeper + 2 m_rail)) (n springs); a resilient baseplate becomes a plate mass per rail
    /// between its upper pad (matched at √(k₁(1/m_rail + 1/m_plate))) and its lower pad (at
    /// √(k₂/(m_rail + m_plate))).
    /// The rotational ballast spring takes the layers' roll
    /// stiffness k b²/3 (uniform over the interaction width 2b) in series at the same frequency.
    pub fn moving_with_measures(&self) -> MovingTrack {
        let track = self;
        let mut t = track.vi_rail.clone();
        if track.measures.is_empty() {
            return t;
        }
        let m = track
            .measures
            .per_wheelset(track.motiv.ground_interaction_width, track.moving_length());
        if let Some(p) = m.rail_pad {
            let w = (p.stiffness / t.rail_mass).sqrt();
            (t.pad_stiffness, t.pad_damping) = kelvin_voigt(p.complex(), w);
        }
        if let Some(b) = m.baseplate {
            // The upper pad at the rail-against-plate mode, the lower at the rail and plate on it.
            let w_upper = (b.upper.stiffness * (1.0 / t.rail_mass + 1.0 / b.mass)).sqrt();
            let w_lower = (b.lower.stiffness / (t.rail_mass + b.mass)).sqrt();
            (t.pad_stiffness, t.pad_damping) = kelvin_voigt(b.upper.complex(), w_upper);
            let (k, c) = kelvin_voigt(b.lower.complex(), w_lower);
            t.baseplate = Some(MovingBaseplate { mass: b.mass, lower_stiffness: k, lower_damping: c });
        }
        if m.under_sleeper_pad.is_some() || m.under_ballast_mat.is_some() {
            let n = match t.ballast_placement {
                BallastPlacement::UnderEachRail => 2.0,
                BallastPlacement::SleeperCentre => 1.0,
            };
            // Each ballast spring carries 1/n of each layer.
            let share = |e: Option<ElementStiffness>, f: f64| e.map(|e| e.complex() * f);
            let layers = |z: Complex64, f: f64| {
                series(
                    series(z, share(m.under_sleeper_pad, f)),
                    share(m.under_ballast_mat, f),
                )
            };
            let real =
                |e: Option<ElementStiffness>| e.map(|e| Complex64::new(e.stiffness / n, 0.0));
            let k_static = series(
                series(
                    Complex64::new(t.ballast_stiffness, 0.0),
                    real(m.under_sleeper_pad),
                ),
                real(m.under_ballast_mat),
            )
            .re;
            let w = (n * k_static / (t.sleeper_mass + 2.0 * t.rail_mass)).sqrt();
            (t.ballast_stiffness, t.ballast_damping) = kelvin_voigt(
                layers(
                    Complex64::new(t.ballast_stiffness, w * t.ballast_damping),
                    1.0 / n,
                ),
                w,
            );
            let b = track.motiv.ground_interaction_width / 2.0;
            let z_rot = Complex64::new(
                t.ballast_rotational_stiffness,
                w * t.ballast_rotational_damping,
            );
            (t.ballast_rotational_stiffness, t.ballast_rotational_damping) =
                kelvin_voigt(layers(z_rot, b * b / 3.0), w);
        }
        t
    }
}

/// The spring k [N/m] and damper c [N s/m] whose k + iωc is `z` at ω [rad/s].
fn kelvin_voigt(z: Complex64, omega: f64) -> (f64, f64) {
    (z.re, z.im / omega)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Stage 1's stability rates read the track with its measures: stiff rail pads raise the
    /// highest frequency that a given time step must resolve.
    #[test]
    fn stage1_rates_see_the_measures() {
        let mut s = crate::scenario::Scenario::default();
        let bare = crate::scenario::cost::stage1_rates(&s).omega_bound;
        s.track.measures.rail_pad = Some(ResilientElement { stiffness_n_per_m: 1e10, loss_factor: 0.2 });
        assert!(crate::scenario::cost::stage1_rates(&s).omega_bound > 2.0 * bare);
    }

    /// The measures' elements equal the exact complex series stiffness at their matching frequency,
    /// and no measure leaves the track as it is.
    #[test]
    fn measures_become_kelvin_voigt_elements_exact_at_their_frequency() {
        use crate::scenario::{ResilientElement, ResilientMat, TrackMeasures};
        use num_complex::Complex64;
        let mut track = Track::default();
        assert_eq!(track.moving_with_measures(), track.vi_rail);
        track.measures = TrackMeasures {
            under_sleeper_pad: Some(ResilientElement {
                stiffness_n_per_m: 60e6,
                loss_factor: 0.15,
            }),
            under_ballast_mat: Some(ResilientMat {
                stiffness_n_per_m3: 0.05e9,
                loss_factor: 0.2,
            }),
            rail_pad: Some(ResilientElement {
                stiffness_n_per_m: 90e6,
                loss_factor: 0.25,
            }),
            resilient_baseplate: None,
            floating_slab: None,
            sleeper_spacing: 0.6,
        };
        let t = track.moving_with_measures();
        let v = &track.vi_rail;
        // Per wheelset (L = 1 m): pad 150 MN/m per rail; USP 100, mat 160 MN/m per track, halved per spring.
        let kp = 90e6 / 0.6;
        let wp = (kp / v.rail_mass).sqrt();
        assert!(
            (t.pad_stiffness - kp).abs() < 1e-6 * kp
                && (t.pad_damping * wp - 0.25 * kp).abs() < 1e-6 * kp
        );
        let zu = Complex64::new(50e6, 50e6 * 0.15);
        let zm = Complex64::new(80e6, 80e6 * 0.2);
        let ks = 1.0 / (1.0 / v.ballast_stiffness + 1.0 / 50e6 + 1.0 / 80e6);
        let w = (2.0 * ks / (v.sleeper_mass + 2.0 * v.rail_mass)).sqrt();
        let z = 1.0
            / (1.0 / Complex64::new(v.ballast_stiffness, w * v.ballast_damping)
                + 1.0 / zu
                + 1.0 / zm);
        assert!(
            (Complex64::new(t.ballast_stiffness, w * t.ballast_damping) - z).norm()
                < 1e-9 * z.norm()
        );
    }

    /// A resilient baseplate in the moving track: a plate DOF per rail whose pads equal the exact
    /// k(1 + iη) at their matching frequencies, and the symmetric rail receptance (both rails loaded)
    /// of the assembled model against the chain rail – upper pad – plate – lower pad – half sleeper –
    /// ballast spring, solved by hand; the stage-1 rates see the plate's own mode.
    #[test]
    fn baseplate_becomes_a_plate_between_two_kelvin_voigt_pads() {
        use crate::scenario::ResilientBaseplate;
        use num_complex::Complex64 as C;
        let mut s = crate::scenario::Scenario::default();
        let bare = crate::scenario::cost::stage1_rates(&s).f_est;
        s.track.measures.resilient_baseplate = Some(ResilientBaseplate { mass_kg: 15.0, upper_pad_stiffness_n_per_m: 500e6, lower_pad_stiffness_n_per_m: 20e6, loss_factor: 0.15 });
        let t = s.track.moving_with_measures();
        let p = t.baseplate.expect("a plate");
        let (m_p, k1, k2) = (25.0, 500e6 / 0.6, 20e6 / 0.6);
        assert!((p.mass - m_p).abs() < 1e-9);
        let w1 = (k1 * (1.0 / t.rail_mass + 1.0 / m_p)).sqrt();
        let w2 = (k2 / (t.rail_mass + m_p)).sqrt();
        assert!((t.pad_stiffness - k1).abs() < 1e-6 * k1 && (t.pad_damping * w1 - 0.15 * k1).abs() < 1e-6 * k1);
        assert!((p.lower_stiffness - k2).abs() < 1e-6 * k2 && (p.lower_damping * w2 - 0.15 * k2).abs() < 1e-6 * k2);
        let m = crate::dynamics::track::TrackModel::new(&t, 0.75);
        assert_eq!(m.model.len(), 6);
        for f in [5.0, 63.0, 160.0, 400.0] {
            let w = 2.0 * std::f64::consts::PI * f;
            let h = m.model.receptance(&m.rail_points(), w).unwrap();
            let sym = h[(0, 0)] + h[(0, 1)];
            let kv = |k: f64, c: f64| C::new(k, w * c);
            let (ku, kl, kb) = (kv(t.pad_stiffness, t.pad_damping), kv(p.lower_stiffness, p.lower_damping), kv(t.ballast_stiffness, t.ballast_damping));
            let z = C::default();
            let a = nalgebra::Matrix3::new(
                ku - t.rail_mass * w * w, -ku, z,
                -ku, ku + kl - m_p * w * w, -kl,
                z, -kl, kl + kb - t.sleeper_mass / 2.0 * w * w,
            );
            let u = a.lu().solve(&nalgebra::Vector3::new(C::new(1.0, 0.0), z, z)).unwrap();
            assert!((sym - u[0]).norm() < 1e-9 * u[0].norm(), "{f} Hz: {sym} vs {}", u[0]);
        }
        let plate_hz = ((k1 + k2) / m_p).sqrt() / (2.0 * std::f64::consts::PI);
        assert!(crate::scenario::cost::stage1_rates(&s).f_est >= plate_hz.max(bare) * 0.999);
        // Together with a rail pad it is refused, by path.
        s.track.measures.rail_pad = Some(ResilientElement { stiffness_n_per_m: 1e8, loss_factor: 0.2 });
        assert!(s.validate().iter().any(|e| e.path == "track.measures.resilient_baseplate"));
    }

    #[test]
    fn per_sleeper_and_per_area_values_become_per_length_and_per_wheelset() {
        let m = TrackMeasures {
            under_sleeper_pad: Some(ResilientElement {
                stiffness_n_per_m: 60e6,
                loss_factor: 0.15,
            }),
            under_ballast_mat: Some(ResilientMat {
                stiffness_n_per_m3: 0.02e9,
                loss_factor: 0.2,
            }),
            rail_pad: Some(ResilientElement {
                stiffness_n_per_m: 90e6,
                loss_factor: 0.25,
            }),
            resilient_baseplate: None,
            floating_slab: None,
            sleeper_spacing: 0.6,
        };
        let l = m.per_length(3.2);
        assert!((l.under_sleeper_pad.unwrap().stiffness - 100e6).abs() < 1.0);
        assert!((l.under_ballast_mat.unwrap().stiffness - 64e6).abs() < 1.0);
        assert!((l.rail_pad.unwrap().stiffness - 150e6).abs() < 1.0);
        let w = m.per_wheelset(3.2, 2.0);
        assert!((w.under_ballast_mat.unwrap().stiffness - 128e6).abs() < 1.0);
        assert_eq!(w.rail_pad.unwrap().loss_factor, 0.25);
        assert!(!m.is_empty() && TrackMeasures::default().is_empty());
    }
}
