//! Stage-level tests of stage 2 (the issues' "Must show").

use super::*;
use crate::dynamics::integrate::Profile;
use crate::dynamics::tests::{default_dip, default_hertz};
use crate::dynamics::{self, ContactInput, Excitation};
use crate::scenario::{presets, ContactModel, ForceHistory};
use crate::signal::{fft, levels::interval_energy};

/// Uniform in [0, 1) (SplitMix64; no rand dependency).
fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// Plain rail with a rail-surface height profile `u(x)` on rail 1 (gap = −u) sampled every `dx` from 0.
fn rough_rail(u: &[f64], dx: f64) -> Excitation {
    let c = default_hertz();
    let mut e = Excitation::plain(c, 0.0, dx * (u.len() - 1) as f64);
    e.rail1 = vec![ContactInput {
        name: "rail".into(),
        gap: Profile::uniform(0.0, dx, u.iter().map(|v| -v).collect()).unwrap(),
        hertz_constant: Profile::constant(c),
    }];
    e
}

/// Cosine ramps over `ramp` samples at both ends of a profile.
fn taper(u: &mut [f64], ramp: usize) {
    let n = u.len();
    for i in 0..ramp.min(n / 2) {
        let w = 0.5 * (1.0 - (PI * i as f64 / ramp as f64).cos());
        u[i] *= w;
        u[n - 1 - i] *= w;
    }
}

/// Least-squares amplitude and phase of the component at f in samples y(t) (with an offset).
fn fit_sine(t: &[f64], y: &[f64], f: f64) -> Complex64 {
    let w = 2.0 * PI * f;
    let rows: Vec<[f64; 3]> = t.iter().map(|t| [(w * t).cos(), (w * t).sin(), 1.0]).collect();
    let a = nalgebra::Matrix3::from_fn(|i, j| rows.iter().map(|r| r[i] * r[j]).sum());
    let b = nalgebra::Vector3::from_fn(|i, _| rows.iter().zip(y).map(|(r, y)| r[i] * y).sum());
    let x = a.lu().solve(&b).unwrap();
    // y = Re(X e^{iωt}) = Xr cos − Xi sin.
    Complex64::new(x[0], -x[1])
}

fn db(x: f64) -> f64 {
    20.0 * x.log10()
}

#[test]
fn small_sinusoidal_roughness_gives_the_linear_model_force() {
    // Hertz contact, 2 µm rail-height sine on rail 1: the steady force amplitudes on both rails match
    // |F0| · a of eq. (1) within 0.5 dB (and the phases within 5°).
    let mut s = Scenario::default();
    s.numerics.dynamics.lead_in = 0.0;
    s.numerics.dynamics.lead_out = 0.05;
    let rec = receptances(&s, default_hertz()).unwrap();
    let twin = LinearTwin::new(&s, default_hertz()).unwrap();
    let v = s.speed;
    for f in [12.0, 31.5, 63.0, 100.0, 200.0] {
        let (dx, len) = (0.001, 1.0 * v);
        let n = (len / dx) as usize + 1;
        let a = 2e-6;
        let mut u: Vec<f64> = (0..n).map(|i| a * (2.0 * PI * f * i as f64 * dx / v).sin()).collect();
        taper(&mut u, (0.15 * v / dx) as usize);
        let out = dynamics::simulate(&s, &rough_rail(&u, dx)).unwrap();
        // Steady window: the middle 0.5 s of the roughness, an integer number of periods.
        let periods = (0.5 * f).floor();
        let (t0, t1) = (0.25, 0.25 + periods / f);
        let idx: Vec<usize> = (0..out.t_s.len()).filter(|&k| out.t_s[k] >= t0 && out.t_s[k] < t1).collect();
        let t: Vec<f64> = idx.iter().map(|&k| out.t_s[k]).collect();
        let f0 = twin.at(2.0 * PI * f).unwrap().f0;
        for (rail, (force, f0r)) in out.force_n.iter().zip(f0).enumerate() {
            let y: Vec<f64> = idx.iter().map(|&k| force[k]).collect();
            let got = fit_sine(&t, &y, f);
            // u(t) = a sin(ωt) = Re(−i a e^{iωt}), so F = Re(F0 (−i a) e^{iωt}).
            let want = f0r * Complex64::new(0.0, -a);
            let err_db = db(got.norm() / want.norm());
            let dphi = (got / want).arg().to_degrees();
            assert!(err_db.abs() < 0.5, "{f} Hz rail {}: {:.1} N vs {:.1} N ({err_db:+.2} dB)", rail + 1, got.norm(), want.norm());
            assert!(dphi.abs() < 5.0, "{f} Hz rail {}: phase {dphi:.1}°", rail + 1);
        }
        assert!(rec.f_hz.len() > 1);
    }
}

/// Band levels of u1 and of the input roughness u(t) over [4, 250] Hz one-third-octave bands, for a
/// roughness profile run through stage 1 and stage 2.
fn round_trip(s: &Scenario, u: &[f64], dx: f64) -> Vec<(f64, f64, f64)> {
    let rec = receptances(s, default_hertz()).unwrap();
    let out = dynamics::simulate(s, &rough_rail(u, dx)).unwrap();
    assert!(out.loss_of_contact.is_empty());
    let r = equivalent_roughness(s, &ForceRecord::from_contact(&out).unwrap(), &rec).unwrap();
    // The input on the same time grid and FFT length: u(x(t)), x = v (t − lead-in).
    let dt = out.time_step_s;
    let inp = Profile::uniform(0.0, dx, u.to_vec()).unwrap();
    let samples: Vec<f64> = out.x_m.iter().map(|x| inp.at(*x)).collect();
    let n = (1.0 / (s.numerics.roughness.frequency_resolution * dt)).round() as usize;
    let u_in = fft::spectrum(&samples, dt, n);
    assert!((u_in.df - s.numerics.roughness.frequency_resolution).abs() < 1e-9);
    let u_out = Spectrum { df: u_in.df, values: r.u1_m.clone() };
    crate::signal::third_octave_bands(4.0, 250.0)
        .iter()
        .map(|b| {
            let (e_in, e_out) = (interval_energy(&u_in, b.lower, b.upper), interval_energy(&u_out, b.lower, b.upper));
            (b.nominal, 10.0 * e_in.log10(), 10.0 * (e_out / e_in).log10())
        })
        .collect()
}

fn assert_round_trip(name: &str, bands: &[(f64, f64, f64)], tol_db: f64) {
    let worst = bands.iter().map(|b| b.2.abs()).fold(0.0, f64::max);
    let table: Vec<String> = bands.iter().map(|b| format!("{} Hz {:+.3}", b.0, b.2)).collect();
    assert!(worst < tol_db, "{name}: worst {worst:.3} dB; {}", table.join(", "));
}

/// One sine per band 4–250 Hz (centre frequencies at speed v), random phases, 1 µm each, tapered.
fn sum_of_sines(v: f64, dx: f64, seconds: f64) -> Vec<f64> {
    let n = (seconds * v / dx) as usize + 1;
    let mut seed = 11;
    let comps: Vec<(f64, f64)> =
        crate::signal::third_octave_bands(4.0, 250.0).iter().map(|b| (b.centre, 2.0 * PI * uniform(&mut seed))).collect();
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
fn random_profile(v: f64, dx: f64, seconds: f64, rms: f64, seed: u64) -> Vec<f64> {
    let n = (seconds * v / dx) as usize + 1;
    let mut state = seed;
    let white: Vec<f64> = (0..n)
        .map(|_| {
            let (a, b) = (uniform(&mut state).max(1e-300), uniform(&mut state));
            (-2.0 * a.ln()).sqrt() * (2.0 * PI * b).cos()
        })
        .collect();
    let dt = dx / v;
    let mut spec = fft::spectrum(&white, dt, n);
    for k in 0..spec.values.len() {
        let f = spec.frequency(k);
        if !(3.6..=280.0).contains(&f) {
            spec.values[k] = Complex64::new(0.0, 0.0);
        }
    }
    let len = 2 * (spec.values.len() - 1);
    let mut u = fft::inverse(&spec, len);
    u.truncate(n);
    let now = (u.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
    for x in u.iter_mut() {
        *x *= rms / now;
    }
    taper(&mut u, (0.25 * v / dx) as usize);
    u
}

fn round_trip_scenario(model: ContactModel) -> Scenario {
    let mut s = Scenario::default();
    s.contact.model = model;
    s.numerics.dynamics.lead_out = 1.5;
    s
}

#[test]
fn round_trip_sum_of_sines_linearised_contact() {
    let s = round_trip_scenario(ContactModel::Linearised);
    let u = sum_of_sines(s.speed, 0.001, 2.0);
    assert_round_trip("sines, linearised", &round_trip(&s, &u, 0.001), 0.5);
}

#[test]
fn round_trip_random_profile_linearised_contact() {
    let s = round_trip_scenario(ContactModel::Linearised);
    let u = random_profile(s.speed, 0.001, 2.0, 5e-6, 2024);
    assert_round_trip("random, linearised", &round_trip(&s, &u, 0.001), 0.5);
}

#[test]
fn round_trip_with_hertz_at_small_amplitude() {
    let s = round_trip_scenario(ContactModel::Hertz);
    let u = sum_of_sines(s.speed, 0.001, 2.0);
    assert_round_trip("sines, Hertz", &round_trip(&s, &u, 0.001), 1.0);
    let u = random_profile(s.speed, 0.001, 2.0, 3e-6, 7);
    assert_round_trip("random, Hertz", &round_trip(&s, &u, 0.001), 1.0);
}

fn dip_roughness_on(s: &Scenario, g: &crate::geometry::GeometryOutput) -> (RoughnessOutput, ReceptanceOutput, f64) {
    let rec = receptances(s, default_hertz()).unwrap();
    let out = dynamics::run(s, g).unwrap();
    let lost: f64 = out.loss_of_contact.iter().map(|i| i[1] - i[0]).sum();
    (equivalent_roughness(s, &ForceRecord::from_contact(&out).unwrap(), &rec).unwrap(), rec, lost)
}

fn dip_roughness(s: &Scenario) -> (RoughnessOutput, ReceptanceOutput) {
    let (r, rec, _) = dip_roughness_on(s, &default_dip());
    (r, rec)
}

fn ballast_cases() -> Vec<Scenario> {
    ["ballast-half", "reference", "ballast-double"].iter().map(|id| presets::find(id).map(|p| p.scenario()).unwrap()).collect()
}

/// Largest band-level difference of the ballast ×0.5 and ×2 cases from ×1 over bands no case flags
/// [dB], the number of bands compared, and the longest loss of contact [s].
fn ballast_spread(g: &crate::geometry::GeometryOutput) -> (f64, usize, f64) {
    let runs: Vec<(RoughnessOutput, ReceptanceOutput, f64)> = ballast_cases().iter().map(|s| dip_roughness_on(s, g)).collect();
    let base = &runs[1].0;
    let (mut worst, mut compared) = (0.0f64, 0);
    for i in 0..base.band_wavelength_m.len() {
        if runs.iter().any(|r| r.0.band_flagged[i]) {
            continue;
        }
        for other in [&runs[0].0, &runs[2].0] {
            worst = worst.max((other.band_level_db_re_1um[i] - base.band_level_db_re_1um[i]).abs());
        }
        compared += 1;
    }
    (worst, compared, runs.iter().map(|r| r.2).fold(0.0, f64::max))
}

#[test]
fn ballast_stiffness_changes_the_rail_but_not_the_equivalent_roughness() {
    // Seed Fig. 3: ballast ×0.5, ×1, ×2 (presets) change R_R clearly, hardly u1.
    let cases = ballast_cases();
    assert_eq!(cases[0].track.vi_rail.ballast_stiffness, 195e6);
    assert_eq!(cases[2].track.vi_rail.ballast_stiffness, 780e6);
    let recs: Vec<ReceptanceOutput> = cases.iter().map(|s| receptances(s, default_hertz()).unwrap()).collect();
    let k = recs[1].f_hz.iter().position(|f| (*f - 10.0).abs() < 1e-9).unwrap();
    let rr: Vec<f64> = recs.iter().map(|r| r.rail[k][0][0].norm()).collect();
    assert!(rr[0] > 1.25 * rr[1] && rr[1] > 1.15 * rr[2], "R_R,11(10 Hz) {rr:?}");
    // The UK-like default dip (a ~2 ms loss of contact after the impact): within 2 dB.
    let (worst, compared, _) = ballast_spread(&default_dip());
    assert!(compared >= 15, "only {compared} unflagged bands");
    assert!(worst < 2.0, "default dip: {worst:.2} dB");
    // A gentler dip on which the contact stays closed: the twin is then exact and u1 is a property
    // of the geometry alone.
    let (worst, _, lost) = ballast_spread(&crate::dynamics::tests::v_dip(0.004, 0.002, 0.004));
    assert!(lost == 0.0 && worst < 0.5, "gentle dip: {worst:.2} dB, contact lost {lost} s");
}

#[test]
fn a_bouncing_wheel_makes_the_equivalent_roughness_track_dependent() {
    // Not in the seed: once the wheel leaves the nose for several ms after the impact, the force is no
    // longer a linear response and u1 depends on the track (here > 2 dB in some bands).
    let (worst, _, lost) = ballast_spread(&crate::dynamics::tests::v_dip(0.005, 0.004, 0.010));
    assert!(lost > 0.004 && worst > 2.0, "harsh dip: {worst:.2} dB, contact lost {lost} s");
}

#[test]
fn stage_1_defaults_are_converged_for_the_equivalent_roughness() {
    // Refining the lead-out (0.6 → 2 s) or the time step (20 → 40 steps per period) moves the
    // unflagged band levels of u1 on the UK-like dip by less than 0.2 dB.
    let s = Scenario::default();
    let (base, _) = dip_roughness(&s);
    let mut long = s.clone();
    long.numerics.dynamics.lead_out = 2.0;
    let mut fine = s.clone();
    fine.numerics.dynamics.steps_per_period = 40.0;
    for (name, other) in [("lead_out 2 s", dip_roughness(&long).0), ("40 steps per period", dip_roughness(&fine).0)] {
        for i in 0..base.band_level_db_re_1um.len() {
            if base.band_flagged[i] {
                continue;
            }
            let d = other.band_level_db_re_1um[i] - base.band_level_db_re_1um[i];
            assert!(d.abs() < 0.2, "{name}: {:.1} Hz band moves {d:+.3} dB", base.band_frequency_hz[i]);
        }
    }
}

#[test]
fn low_bands_are_flagged_and_warned_about() {
    let (r, _) = dip_roughness(&Scenario::default());
    assert_eq!(r.band_flagged.len(), r.band_level_db_re_1um.len());
    let first_ok = r.band_flagged.iter().position(|f| !f).unwrap();
    assert!(first_ok > 0, "the lowest band should be flagged");
    assert!(r.band_frequency_hz[first_ok] < 10.0);
    assert!(r.band_flagged[first_ok..].iter().all(|f| !f));
    assert!(!r.warnings.is_empty() && r.warnings[0].contains("m ("));
    // Averaging length L = v T with the shared T.
    let s = Scenario::default();
    assert!((r.averaging_length_m - s.speed * s.averaging_time()).abs() < 1e-9);
    assert!(r.band_frequency_hz.windows(2).all(|w| w[1] > w[0]));
}

#[test]
fn imported_force_history_replaces_stage_1() {
    let s = Scenario::default();
    let rec = receptances(&s, default_hertz()).unwrap();
    let out = dynamics::run(&s, &default_dip()).unwrap();
    let from_stage1 = equivalent_roughness(&s, &ForceRecord::from_contact(&out).unwrap(), &rec).unwrap();
    let history = ForceHistory { time: out.t_s.clone(), force: out.force_n[0].clone() };
    let imported = equivalent_roughness(&s, &ForceRecord::from_history(&history).unwrap(), &rec).unwrap();
    for (a, b) in from_stage1.band_level_db_re_1um.iter().zip(&imported.band_level_db_re_1um) {
        assert!((a - b).abs() < 0.05, "{a} vs {b}");
    }
    // A coarser, unevenly sampled history still runs (F0 computed on its own grid).
    let keep: Vec<usize> = (0..out.t_s.len()).filter(|k| k % 5 == 0 || k % 7 == 0).collect();
    let uneven = ForceHistory { time: keep.iter().map(|&k| out.t_s[k]).collect(), force: keep.iter().map(|&k| out.force_n[0][k]).collect() };
    let r = equivalent_roughness(&s, &ForceRecord::from_history(&uneven).unwrap(), &rec).unwrap();
    let i = r.band_frequency_hz.iter().position(|f| (*f - 55.8).abs() < 1.0).unwrap();
    let j = from_stage1.band_frequency_hz.iter().position(|f| (*f - 55.8).abs() < 1.0).unwrap();
    assert!((r.band_level_db_re_1um[i] - from_stage1.band_level_db_re_1um[j]).abs() < 0.5);
}

#[test]
fn ballast_on_the_parametric_uk_crossing() {
    // On the parametric UK crossing the wheel leaves the nose for a few ms after the impact (longer
    // on stiffer ballast). Ballast ×0.5 keeps u1 within 2 dB of ×1 in the unflagged bands; ×2 bounces
    // for ≈ 9 ms and differs by more: the seed's insensitivity (Fig. 3c) holds only while the contact
    // stays closed (see `a_bouncing_wheel_makes_the_equivalent_roughness_track_dependent`).
    let run = |id: &str| {
        let s = presets::find(id).map(|p| p.scenario()).unwrap();
        let g = crate::geometry::contact_search(&s).unwrap();
        let out = dynamics::run(&s, &g).unwrap();
        let lost: f64 = out.loss_of_contact.iter().map(|i| i[1] - i[0]).sum();
        let rec = receptances(&s, out.hertz_constant).unwrap();
        (equivalent_roughness(&s, &ForceRecord::from_contact(&out).unwrap(), &rec).unwrap(), lost)
    };
    let (base, lost_ref) = run("reference");
    let spread = |other: &RoughnessOutput| {
        (0..base.band_level_db_re_1um.len())
            .filter(|&i| !base.band_flagged[i] && !other.band_flagged[i])
            .map(|i| (other.band_level_db_re_1um[i] - base.band_level_db_re_1um[i]).abs())
            .fold(0.0, f64::max)
    };
    let (half, lost_half) = run("ballast-half");
    let (double, lost_double) = run("ballast-double");
    assert!(spread(&half) < 2.0, "ballast ×0.5: {:.2} dB", spread(&half));
    assert!(lost_double > lost_ref && lost_ref > lost_half, "{lost_half} {lost_ref} {lost_double}");
    assert!(spread(&double) < 8.0, "ballast ×2: {:.2} dB", spread(&double));
}

/// Band gain [dB] of the simulated dynamic force over the kinematic excitation (the rail-height
/// transform of the geometry's trajectory along the wheel's path), |F_N,1|² / |U_kin|² over [lo, hi].
/// Unlike |F_N,1 / u1| (= |F0,1| by eq. 3) it compares stage 1 with its geometric input.
fn kinematic_gain(s: &Scenario, g: &crate::geometry::GeometryOutput) -> impl Fn(f64, f64) -> f64 {
    let out = dynamics::run(s, g).unwrap();
    let rec = receptances(s, out.hertz_constant).unwrap();
    let r = equivalent_roughness(s, &ForceRecord::from_contact(&out).unwrap(), &rec).unwrap();
    let traj = Profile::uniform(g.x_m[0], g.x_m[1] - g.x_m[0], g.trajectory_m.clone()).unwrap();
    let u: Vec<f64> = out.x_m.iter().map(|x| -traj.at(*x)).collect();
    let n = (1.0 / (s.numerics.roughness.frequency_resolution * out.time_step_s)).round() as usize;
    let us = fft::spectrum(&u, out.time_step_s, n);
    let fs = Spectrum { df: us.df, values: r.force_spectrum_n_s };
    move |lo, hi| 10.0 * (interval_energy(&fs, lo, hi) / interval_energy(&us, lo, hi)).log10()
}

#[test]
fn the_dip_response_has_a_p2_hump_near_60_hz() {
    // Seed: the P2 resonance at ≈ 60 Hz. Of the bands 31.5–125 Hz, the force per unit kinematic dip
    // is largest in the 63 Hz band (56–71 Hz), on the synthetic UK-like dip and on the parametric UK
    // crossing of the geometry stage; above 125 Hz it rises again towards the P1-type resonance.
    let s = Scenario::default();
    for (name, g) in [("synthetic", default_dip()), ("parametric", crate::geometry::contact_search(&s).unwrap())] {
        let gain = kinematic_gain(&s, &g);
        let bands = crate::signal::third_octave_bands(31.5, 125.0);
        let levels: Vec<f64> = bands.iter().map(|b| gain(b.lower, b.upper)).collect();
        let best = levels.iter().enumerate().fold((0, f64::MIN), |a, (i, l)| if *l > a.1 { (i, *l) } else { a }).0;
        let table: Vec<String> = bands.iter().zip(&levels).map(|(b, l)| format!("{}: {l:.1}", b.label())).collect();
        assert_eq!(bands[best].label(), "63", "{name}: {}", table.join(", "));
    }
}

/// Prints the figures quoted in the stage report:
/// `cargo test --release --lib report_numbers -- --ignored --nocapture`.
#[test]
#[ignore]
fn report_numbers() {
    use crate::dynamics::tests::v_dip;
    let s = Scenario::default();
    let c_h = default_hertz();
    let twin = LinearTwin::new(&s, c_h).unwrap();
    println!("C_H {c_h:.4e} N/m^1.5, k_H {:.4e} N/m, P0 {:.1} N", twin.contact_stiffness, s.static_wheel_load());
    let (drop_want, drop_got, drop_half) = crate::dynamics::integrate::tests::drop_figures();
    println!("drop: energy solution {drop_want:.1} N, RK4 {drop_got:.1} N ({:+.4} %), half step {:+.4} %", 100.0 * (drop_got / drop_want - 1.0), 100.0 * (drop_half / drop_got - 1.0));
    let flat = dynamics::simulate(&s, &Excitation::plain(c_h, -1.0, 1.5)).unwrap();
    let dev = flat.force_n[0].iter().map(|f| (f / s.static_wheel_load() - 1.0).abs()).fold(0.0, f64::max);
    println!("flat rail: max |F/P0 − 1| = {dev:.2e}; dt {:.3e} s, f_max {:.1} Hz, {} steps", flat.time_step_s, flat.highest_frequency_hz, flat.t_s.len());
    let (mut best, mut fbest) = (0.0, 0.0);
    for k in 80..=600 {
        let f = k as f64 * 0.25;
        let m = twin.at(2.0 * PI * f).unwrap().f0[0].norm();
        if m > best {
            best = m;
            fbest = f;
        }
    }
    println!("|F0,1| P2 peak {best:.3e} N/m at {fbest} Hz; at 315 Hz {:.3e}", twin.at(2.0 * PI * 315.0).unwrap().f0[0].norm());
    for (name, model, sines) in [("sines, linearised", ContactModel::Linearised, true), ("random, linearised", ContactModel::Linearised, false), ("sines, Hertz", ContactModel::Hertz, true), ("random, Hertz", ContactModel::Hertz, false)] {
        let rs = round_trip_scenario(model);
        let u = match (sines, model) {
            (true, _) => sum_of_sines(rs.speed, 0.001, 2.0),
            (false, ContactModel::Hertz) => random_profile(rs.speed, 0.001, 2.0, 3e-6, 7),
            (false, _) => random_profile(rs.speed, 0.001, 2.0, 5e-6, 2024),
        };
        let b = round_trip(&rs, &u, 0.001);
        let worst = b.iter().map(|b| b.2.abs()).fold(0.0, f64::max);
        let t: Vec<String> = b.iter().map(|b| format!("{}:{:+.3}", b.0, b.2)).collect();
        println!("round trip {name}: worst {worst:.4} dB; {}", t.join(" "));
    }
    let real = |id: &str| {
        let ps = presets::find(id).map(|p| p.scenario()).unwrap();
        let g = crate::geometry::contact_search(&ps).unwrap();
        let out = dynamics::run(&ps, &g).unwrap();
        let rec = receptances(&ps, out.hertz_constant).unwrap();
        equivalent_roughness(&ps, &ForceRecord::from_contact(&out).unwrap(), &rec).unwrap()
    };
    let base = real("reference");
    for id in ["ballast-half", "ballast-double"] {
        let o = real(id);
        let d: Vec<String> = (0..base.band_level_db_re_1um.len())
            .filter(|&i| !base.band_flagged[i] && !o.band_flagged[i])
            .map(|i| format!("{:.0}:{:+.1}", base.band_frequency_hz[i], o.band_level_db_re_1um[i] - base.band_level_db_re_1um[i]))
            .collect();
        println!("parametric crossing, {id} − reference [dB] per unflagged band [Hz]: {}", d.join(" "));
    }
    for (name, g) in [("UK-like synthetic", default_dip()), ("gentle synthetic", v_dip(0.004, 0.002, 0.004)), ("harsh synthetic", v_dip(0.005, 0.004, 0.010))] {
        let (w, n, lost) = ballast_spread(&g);
        println!("ballast spread, {name} dip: {w:.2} dB over {n} unflagged bands (longest loss of contact {:.1} ms)", lost * 1e3);
    }
    for p in presets::all() {
        let ps = p.scenario();
        let g = crate::geometry::contact_search(&ps).unwrap();
        let out = dynamics::run(&ps, &g).unwrap();
        let rec = receptances(&ps, out.hertz_constant).unwrap();
        let r = equivalent_roughness(&ps, &ForceRecord::from_contact(&out).unwrap(), &rec).unwrap();
        let lost: f64 = out.loss_of_contact.iter().map(|i| i[1] - i[0]).sum();
        let k = out.force_n[0].iter().position(|f| *f == out.peak_force_n).unwrap_or(0);
        let flagged: Vec<String> = (0..r.band_flagged.len()).filter(|&i| r.band_flagged[i]).map(|i| format!("{:.0}", r.band_frequency_hz[i])).collect();
        println!("{:16} peak {:6.1} kN at x {:+.3} m, contact lost {:4.1} ms, flagged bands [Hz] {}", p.id, out.peak_force_n / 1e3, out.x_m[k], lost * 1e3, flagged.join(","));
    }
}

fn ground_model(s: &Scenario) -> Scenario {
    let mut g = s.clone();
    g.numerics.roughness.rail_receptance = crate::scenario::RailReceptanceSource::GroundModel;
    g
}

/// With `rail_receptance = ground_model` the R_R of eq. (1) is the stationary receptance of stage 3's
/// track on the ground, solved directly at the sample frequency (inside the ground stage's grid, below
/// its first band and above its last), R_11 = R_22 and R_12 = R_21; R_W and R_C are unchanged.
/// Between the ground stage's frequencies (4 per band) the cubic interpolation errs by at most
/// 0.4 % (measured at 125 Hz; 2.6e-3 at 80 Hz, ≤ 2e-5 at and below 50 Hz).
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
fn ground_model_rail_receptance_is_the_ground_models_at_sample_frequencies() {
    let s = ground_model(&Scenario::default());
    let rec = receptances(&s, default_hertz()).unwrap();
    let moving = receptances(&Scenario::default(), default_hertz()).unwrap();
    assert_eq!(rec.rail_source, crate::scenario::RailReceptanceSource::GroundModel);
    assert_eq!(moving.rail_source, crate::scenario::RailReceptanceSource::MovingTrack);
    let setup = crate::ground::response::transfer_setup(&s).unwrap();
    let df = s.numerics.roughness.frequency_resolution;
    let mut worst: f64 = 0.0;
    for f in [0.25, 0.5, 2.0, 10.0, 31.5, 50.0, 63.0, 80.0, 125.0, 250.0, 300.0, 315.0] {
        let k = (f / df).round() as usize - 1;
        assert!((rec.f_hz[k] - f).abs() < 1e-9);
        let (same, other) = setup.solve(2.0 * PI * f).unwrap().rail_receptance(0.0);
        let r = rec.rail[k];
        let e11 = (r[0][0] - same).norm() / same.norm();
        let e12 = (r[0][1] - other).norm() / same.norm();
        worst = worst.max(e11).max(e12);
        eprintln!("{f:6.2} Hz: R11 {:.4e} vs {:.4e} ({e11:.1e}), R12 {:.4e} vs {:.4e} ({e12:.1e})", r[0][0].norm(), same.norm(), r[0][1].norm(), other.norm());
        assert!(e11 < 5e-3 && e12 < 5e-3, "{f} Hz: R_R {:?} vs ground model ({same}, {other})", r[0]);
        assert!(r[1][1] == r[0][0] && r[1][0] == r[0][1]);
        assert!(rec.wheel[k] == moving.wheel[k] && rec.contact[k] == moving.contact[k]);
    }
    eprintln!("largest interpolation error {worst:.2e}");
    // It is the interpolation between the ground stage's frequencies: twice as many shrink it.
    let mut dense = s.clone();
    dense.numerics.ground.frequencies_per_band *= 2;
    let rd = receptances(&dense, default_hertz()).unwrap();
    for f in [80.0, 125.0] {
        let k = (f / df).round() as usize - 1;
        let (same, _) = setup.solve(2.0 * PI * f).unwrap().rail_receptance(0.0);
        let (e4, e8) = ((rec.rail[k][0][0] - same).norm() / same.norm(), (rd.rail[k][0][0] - same).norm() / same.norm());
        eprintln!("{f} Hz: 4 per band {e4:.1e}, 8 per band {e8:.1e}");
        assert!(e8 < 0.25 * e4.max(4e-4), "{f} Hz: {e4:.1e} → {e8:.1e}");
    }
}

/// Band-level differences [dB] of the equivalent roughness with R_R from the ground model minus
/// the moving track's, for one stage-1 force: (band frequency [Hz], difference) over the bands
/// neither run flags, and the frequencies [Hz] where |F0,1| peaks between 20 and 150 Hz (moving,
/// ground).
fn fig3c(s: &Scenario, force: &ForceRecord, hertz: f64) -> (Vec<(f64, f64)>, f64, f64) {
    let rm = receptances(s, hertz).unwrap();
    let sg = ground_model(s);
    let rg = receptances(&sg, hertz).unwrap();
    let um = equivalent_roughness(s, force, &rm).unwrap();
    let ug = equivalent_roughness(&sg, force, &rg).unwrap();
    let diffs = (0..um.band_level_db_re_1um.len())
        .filter(|&i| !um.band_flagged[i] && !ug.band_flagged[i])
        .map(|i| (um.band_frequency_hz[i], ug.band_level_db_re_1um[i] - um.band_level_db_re_1um[i]))
        .collect();
    let peak = |r: &ReceptanceOutput| {
        let k = (0..r.f_hz.len())
            .filter(|&k| (20.0..=150.0).contains(&r.f_hz[k]))
            .max_by(|&a, &b| r.unit_roughness_force_n_per_m[a][0].norm().total_cmp(&r.unit_roughness_force_n_per_m[b][0].norm()))
            .unwrap();
        r.f_hz[k]
    };
    (diffs, peak(&rm), peak(&rg))
}

/// Seed Fig. 3c: "almost identical" equivalent roughness whichever track gives R_R. Here, for the
/// same stage-1 force (reference case, parametric UK crossing), R_R from the ground model instead of
/// the moving track changes the unflagged band levels by at most 0.6 dB up to the 28 Hz band
/// (wavelengths ≥ 0.79 m at 80 km/h), but by −1.9 and −3.7 dB at 35 and 44 Hz, −0.0 at 56 Hz,
/// +8.3 and +3.3 dB at 70 and 88 Hz, −1.2 dB at 111 Hz and +1.5 … +6.1 dB from 140 to 280 Hz: the
/// softer ground-model track (Fig. 3a, +3…+6 dB) moves the P2 peak of |F0,1| from 66.5 to 57 Hz,
/// and u1 = F_N,1/F0,1 follows. The seed's agreement holds only where the wheel's mass dominates
/// eq. (1). With EI = 6.4 MN m² (the reading that reproduces Fig. 3a) the differences stay within
/// 1.4 dB up to 56 Hz but reach +4.1 dB at 70 Hz and −5.0 dB at 111 Hz (printed, not asserted).
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
fn equivalent_roughness_with_the_ground_model_rail_receptance() {
    let s = Scenario::default();
    let g = crate::geometry::contact_search(&s).unwrap();
    let out = dynamics::run(&s, &g).unwrap();
    let force = ForceRecord::from_contact(&out).unwrap();
    let (diffs, peak_moving, peak_ground) = fig3c(&s, &force, out.hertz_constant);
    let mut stiff = s.clone();
    stiff.track.motiv.rail_bending_stiffness = 6.4e6;
    let (diffs_stiff, _, peak_stiff) = fig3c(&stiff, &force, out.hertz_constant);
    for (f, d) in &diffs {
        let e = diffs_stiff.iter().find(|(g, _)| g == f).map_or(f64::NAN, |x| x.1);
        eprintln!("{f:7.2} Hz: ground model − moving track {d:+.2} dB (with EI 6.4 MN m²: {e:+.2} dB)");
    }
    eprintln!("|F0,1| peaks at {peak_moving} Hz (moving track), {peak_ground} Hz (ground model), {peak_stiff} Hz (EI 6.4 MN m²)");
    assert!(diffs.len() >= 15, "{} unflagged bands", diffs.len());
    let low = diffs.iter().filter(|(f, _)| *f < 30.0).map(|(_, d)| d.abs()).fold(0.0, f64::max);
    let all = diffs.iter().map(|(_, d)| d.abs()).fold(0.0, f64::max);
    assert!(low < 1.0, "below 30 Hz: {low:.2} dB");
    assert!(all > 6.0 && all < 10.0, "largest difference {all:.2} dB");
    assert!((60.0..=75.0).contains(&peak_moving) && (50.0..=60.0).contains(&peak_ground), "P2 peaks {peak_moving} / {peak_ground} Hz");
}
