//! Inputs the checks (and the stage tests) share: seeded test roughness profiles, a rough plain rail
//! for stage 1, and the round trip of a known roughness through stages 1 and 2.

use crate::dynamics::integrate::Profile;
use crate::dynamics::{self, plain_hertz_constant, ContactInput, Excitation};
use crate::roughness::{equivalent_roughness, receptances, ForceRecord};
use crate::scenario::{ContactModel, Scenario};
use crate::signal::{self, levels::interval_energy, Spectrum};
use crate::study::sampling::Rng;
use num_complex::Complex64;
use std::f64::consts::PI;

/// C_H of the default contact [N/m^1.5].
pub fn default_hertz() -> f64 {
    plain_hertz_constant(&Scenario::default(), None).0
}

/// Plain rail with a rail-surface height profile `u(x)` on rail 1 (gap = −u) sampled every `dx` from 0.
pub fn rough_rail(u: &[f64], dx: f64) -> Result<Excitation, String> {
    let c = default_hertz();
    let mut e = Excitation::plain(c, 0.0, dx * (u.len().max(1) - 1) as f64);
    e.rail1 = vec![ContactInput {
        name: "rail".into(),
        gap: Profile::uniform(0.0, dx, u.iter().map(|v| -v).collect()).ok_or("bad roughness profile")?,
        hertz_constant: Profile::constant(c),
    }];
    Ok(e)
}

/// Cosine ramps over `ramp` samples at both ends of a profile.
pub fn taper(u: &mut [f64], ramp: usize) {
    let n = u.len();
    for i in 0..ramp.min(n / 2) {
        let w = 0.5 * (1.0 - (PI * i as f64 / ramp as f64).cos());
        u[i] *= w;
        u[n - 1 - i] *= w;
    }
}

/// Least-squares complex amplitude X of the component at f in samples y(t) (with an offset):
/// y ≈ Re(X e^{iωt}) + c.
pub fn fit_sine(t: &[f64], y: &[f64], f: f64) -> Option<Complex64> {
    let w = 2.0 * PI * f;
    let rows: Vec<[f64; 3]> = t.iter().map(|t| [(w * t).cos(), (w * t).sin(), 1.0]).collect();
    let a = nalgebra::Matrix3::from_fn(|i, j| rows.iter().map(|r| r[i] * r[j]).sum());
    let b = nalgebra::Vector3::from_fn(|i, _| rows.iter().zip(y).map(|(r, y)| r[i] * y).sum());
    let x = a.lu().solve(&b)?;
    // y = Re(X e^{iωt}) = Xr cos − Xi sin.
    Some(Complex64::new(x[0], -x[1]))
}

/// One sine per band 4–250 Hz (centre frequencies at speed v), random phases, 1 µm each, tapered.
pub fn sum_of_sines(v: f64, dx: f64, seconds: f64) -> Vec<f64> {
    let n = (seconds * v / dx) as usize + 1;
    let mut rng = Rng::new(11);
    let comps: Vec<(f64, f64)> = signal::third_octave_bands(4.0, 250.0).iter().map(|b| (b.centre, 2.0 * PI * rng.uniform())).collect();
    let mut u: Vec<f64> = (0..n)
        .map(|i| {
            let x = i as f64 * dx;
            comps.iter().map(|(f, p)| 1e-6 * (2.0 * PI * f * x / v + p).sin()).sum()
        })
        .collect();
    taper(&mut u, (0.25 * v / dx) as usize);
    u
}

/// Band-limited (4–250 Hz at speed v) Gaussian profile, rms ≈ `rms`, from a seeded generator.
pub fn random_profile(v: f64, dx: f64, seconds: f64, rms: f64, seed: u64) -> Vec<f64> {
    let n = (seconds * v / dx) as usize + 1;
    let mut rng = Rng::new(seed);
    let white: Vec<f64> = (0..n)
        .map(|_| {
            let (a, b) = (rng.uniform().max(1e-300), rng.uniform());
            (-2.0 * a.ln()).sqrt() * (2.0 * PI * b).cos()
        })
        .collect();
    let dt = dx / v;
    let mut spec = signal::fft::spectrum(&white, dt, n);
    for k in 0..spec.values.len() {
        let f = spec.frequency(k);
        if !(3.6..=280.0).contains(&f) {
            spec.values[k] = Complex64::new(0.0, 0.0);
        }
    }
    let len = 2 * (spec.values.len().max(1) - 1);
    let mut u = signal::fft::inverse(&spec, len);
    u.truncate(n);
    let now = (u.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
    for x in u.iter_mut() {
        *x *= rms / now;
    }
    taper(&mut u, (0.25 * v / dx) as usize);
    u
}

/// The scenario of the round trips: the reference case with the given contact law and a 1.5 s
/// lead-out.
pub fn round_trip_scenario(model: ContactModel) -> Scenario {
    let mut s = Scenario::default();
    s.contact.model = model;
    s.numerics.dynamics.lead_out = 1.5;
    s
}

/// One band of a round trip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoundTripBand {
    /// Nominal band centre [Hz].
    pub nominal_hz: f64,
    /// Exact band centre [Hz].
    pub centre_hz: f64,
    /// Level of the input roughness, 10 log10 of its band energy [dB re 1 m² s].
    pub input_db: f64,
    /// Recovered minus input band level [dB].
    pub error_db: f64,
}

/// A roughness profile `u` (sampled every `dx`) run through stage 1 on plain rail and back through
/// eq. (1)–(3): recovered u1 against the input, per one-third-octave band 4–250 Hz. An error if the
/// wheel lost contact (then the linear twin is not exact and the round trip means nothing).
pub fn round_trip(s: &Scenario, u: &[f64], dx: f64) -> Result<Vec<RoundTripBand>, String> {
    let c_h = default_hertz();
    let rec = receptances(s, c_h).map_err(|e| e.to_string())?;
    let out = dynamics::simulate(s, &rough_rail(u, dx)?).map_err(|e| e.to_string())?;
    if !out.loss_of_contact.is_empty() {
        return Err("the wheel lost contact on the test roughness".into());
    }
    let r = equivalent_roughness(s, &ForceRecord::from_contact(&out).map_err(|e| e.to_string())?, &rec).map_err(|e| e.to_string())?;
    // The input on the same time grid and FFT length: u(x(t)), x = v (t − lead-in).
    let dt = out.time_step_s;
    let inp = Profile::uniform(0.0, dx, u.to_vec()).ok_or("bad roughness profile")?;
    let samples: Vec<f64> = out.x_m.iter().map(|x| inp.at(*x)).collect();
    let n = (1.0 / (s.numerics.roughness.frequency_resolution * dt)).round() as usize;
    let u_in = signal::fft::spectrum(&samples, dt, n);
    if (u_in.df - s.numerics.roughness.frequency_resolution).abs() > 1e-9 {
        return Err(format!("the input spectrum's grid ({} Hz) is not stage 2's", u_in.df));
    }
    let u_out = Spectrum { df: u_in.df, values: r.u1_m.clone() };
    Ok(signal::third_octave_bands(4.0, 250.0)
        .iter()
        .map(|b| {
            let (e_in, e_out) = (interval_energy(&u_in, b.lower, b.upper), interval_energy(&u_out, b.lower, b.upper));
            RoundTripBand { nominal_hz: b.nominal, centre_hz: b.centre, input_db: 10.0 * e_in.log10(), error_db: 10.0 * (e_out / e_in).log10() }
        })
        .collect())
}

/// Largest |error| of a round trip [dB] (NaN counts as infinitely large).
pub fn worst_error_db(bands: &[RoundTripBand]) -> f64 {
    bands.iter().map(|b| if b.error_db.is_nan() { f64::INFINITY } else { b.error_db.abs() }).fold(0.0, f64::max)
}
