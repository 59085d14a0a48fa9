//! Assembly of the stage-1 model: the vehicle, one VI-Rail-like moving track under each wheelset, and
//! a contact per wheel (the leading wheelset has one contact per rail part on rail 1: wing and nose).
//!
//! Only the leading wheelset meets the crossing; the others run on plain rail. That keeps the model
//! consistent with eq. (1), which relates the forces of one wheelset to a roughness under that
//! wheelset only, while the bogie and car body still see every wheelset's support.

use super::integrate::{ContactElement, ContactLaw, Engine, Profile};
use super::linear::{LinearModel, ModelBuilder, Point};
use super::track::{add_track, TrackLayout};
use super::vehicle::{add_vehicle, VehicleLayout};
use super::hertz;
use crate::scenario::{CarBody, ContactModel, MovingTrack, Vehicle, VehicleDofs};

/// A rail-1 or rail-2 contact of the leading wheelset: its gap and Hertz constant along x.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactInput {
    /// "wing", "nose", "rail" …
    pub name: String,
    /// Drop needed to touch, down positive [m] (a rail-surface height h enters as −h).
    pub gap: Profile,
    /// C_H along x [N/m^1.5].
    pub hertz_constant: Profile,
}

/// What the leading wheelset runs over.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    /// Contacts on rail 1 (the crossing rail).
    pub rail1: Vec<ContactInput>,
    /// The contact on rail 2 (plain rail).
    pub rail2: ContactInput,
    /// Region along x that the record must cover [m]; lead-in and lead-out are added around it.
    pub x_range: [f64; 2],
}

impl Excitation {
    /// Plain, smooth rail on both sides with a constant Hertz constant, over [x0, x1].
    pub fn plain(hertz_constant: f64, x0: f64, x1: f64) -> Self {
        let plain = |name: &str| ContactInput {
            name: name.into(),
            gap: Profile::constant(0.0),
            hertz_constant: Profile::constant(hertz_constant),
        };
        Self { rail1: vec![plain("rail")], rail2: plain("rail"), x_range: [x0, x1] }
    }
}

/// Model options that stage 1 and its linear twin share.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelOptions {
    pub dofs: VehicleDofs,
    pub body: CarBody,
    pub contact: ContactModel,
    /// C_H of plain-rail contacts [N/m^1.5].
    pub plain_hertz_constant: f64,
    /// Static wheel load P0 [N].
    pub static_load: f64,
}

impl ModelOptions {
    /// k_H = 1.5 C_H^(2/3) P0^(1/3) of a plain-rail contact [N/m].
    pub fn linear_stiffness(&self) -> f64 {
        hertz::linear_stiffness(self.plain_hertz_constant, self.static_load)
    }
}

/// The assembled stage-1 model.
#[derive(Debug, Clone)]
pub struct StageModel {
    pub model: LinearModel,
    pub vehicle: VehicleLayout,
    pub tracks: [TrackLayout; 4],
    pub contacts: Vec<ContactElement>,
    /// Indices in `contacts` of the leading wheelset's rail-1 contacts.
    pub rail1: Vec<usize>,
    /// Index in `contacts` of the leading wheelset's rail-2 contact.
    pub rail2: usize,
    pub engine: Engine,
}

/// Builds the model; `None` if a mass or inertia is not positive.
pub fn assemble(v: &Vehicle, t: &MovingTrack, opts: &ModelOptions, exc: &Excitation) -> Option<StageModel> {
    let mut b = ModelBuilder::default();
    let vehicle = add_vehicle(&mut b, v, opts.dofs, opts.body);
    let tracks: [TrackLayout; 4] =
        std::array::from_fn(|j| add_track(&mut b, t, v.contact_semi_spacing, &format!("track{}.", j + 1)));
    let model = b.build();
    let law = match opts.contact {
        ContactModel::Hertz => ContactLaw::Hertz,
        ContactModel::Linearised => ContactLaw::Linear(opts.linear_stiffness()),
    };
    let mut contacts = Vec::new();
    let mut rail1 = Vec::new();
    let mut rail2 = 0;
    for (j, (wheels, track)) in vehicle.contacts.iter().zip(&tracks).enumerate() {
        for (side, (wheel, rail)) in wheels.iter().zip(track.rails).enumerate() {
            let rail = Some(Point::dof(rail));
            let inputs: Vec<ContactInput> = match (j, side) {
                (0, 0) => exc.rail1.clone(),
                (0, _) => vec![exc.rail2.clone()],
                _ => vec![ContactInput {
                    name: "rail".into(),
                    gap: Profile::constant(0.0),
                    hertz_constant: Profile::constant(opts.plain_hertz_constant),
                }],
            };
            for input in inputs {
                if j == 0 {
                    if side == 0 {
                        rail1.push(contacts.len());
                    } else {
                        rail2 = contacts.len();
                    }
                }
                contacts.push(ContactElement {
                    name: format!("wheelset{}.rail{}.{}", j + 1, side + 1, input.name),
                    wheel: wheel.clone(),
                    rail: rail.clone(),
                    gap: input.gap,
                    hertz_constant: input.hertz_constant,
                    law,
                });
            }
        }
    }
    let engine = Engine::new(&model, &contacts)?;
    Some(StageModel { model, vehicle, tracks, contacts, rail1, rail2, engine })
}

impl StageModel {
    /// An upper bound of |eig(M⁻¹C)| [1/s] (Gershgorin: max over rows of Σ_j |C_ij| / m_i): a heavily
    /// damped motion decays at up to this rate, and the explicit step must resolve it.
    pub fn damping_rate(&self) -> f64 {
        let m = &self.model;
        (0..m.mass.len())
            .map(|i| (0..m.mass.len()).map(|j| m.damping[(i, j)].abs()).sum::<f64>() / m.mass[i])
            .filter(|r| r.is_finite())
            .fold(0.0, f64::max)
    }

    /// Highest undamped natural frequency [Hz] with one contact spring per wheel at the linearised
    /// stiffness of `impact_factor` × P0 (contacts stiffen under impact loads).
    pub fn highest_frequency(&self, opts: &ModelOptions, impact_factor: f64) -> f64 {
        let k = hertz::linear_stiffness(opts.plain_hertz_constant, impact_factor * opts.static_load);
        let k = match opts.contact {
            ContactModel::Hertz => k,
            ContactModel::Linearised => opts.linear_stiffness(),
        };
        let mut m = self.model.clone();
        for (wheels, track) in self.vehicle.contacts.iter().zip(&self.tracks) {
            for (wheel, rail) in wheels.iter().zip(track.rails) {
                let d = wheel.minus(&Point::dof(rail));
                for &(p, a) in &d.0 {
                    for &(q, c) in &d.0 {
                        m.stiffness[(p, q)] += k * a * c;
                    }
                }
            }
        }
        m.natural_frequencies().last().copied().unwrap_or(0.0)
    }
}
