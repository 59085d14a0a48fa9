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
fn the_dip_force_has_a_p2_type_response_near_60_hz() {
    // The dip's force spectrum divided by its kinematic excitation: F_N,1 / U_kin, U_kin the transform
    // of the kinematic trajectory, peaks near the P2 resonance (seed: ≈ 60 Hz).
    let s = Scenario::default();
    let (r, _) = dip_roughness(&s);
    let ratio = |f: f64| {
        let k = (f / 0.25).round() as usize;
        r.force_spectrum_n_s[k].norm() / r.u1_m[k].norm()
    };
    let (mut best, mut fbest) = (0.0, 0.0);
    for k in 80..600 {
        let f = k as f64 * 0.25;
        if ratio(f) > best {
            best = ratio(f);
            fbest = f;
        }
    }
    assert!((50.0..=75.0).contains(&fbest), "{fbest}");
}

#[test]
#[ignore]
fn probe_f0_and_bands() {
    let s = Scenario::default();
    let t = std::time::Instant::now();
    let rec = receptances(&s, default_hertz()).unwrap();
    println!("receptances {:?}", t.elapsed());
    for k in [0usize, 3, 8, 12, 16, 20, 28, 40, 60, 80, 120, 160, 200, 240, 260, 280, 320, 400, 600, 800, 1000, 1259] {
        let f0 = rec.unit_roughness_force_n_per_m[k][0];
        println!("{:6.2} Hz |F0,1| {:.3e} |F0,2| {:.3e} |RR11| {:.3e} |RW11| {:.3e}", rec.f_hz[k], f0.norm(), rec.unit_roughness_force_n_per_m[k][1].norm(), rec.rail[k][0][0].norm(), rec.wheel[k][0][0].norm());
    }
    let out = dynamics::run(&s, &default_dip()).unwrap();
    let t = std::time::Instant::now();
    let r = equivalent_roughness(&s, &ForceRecord::from_contact(&out).unwrap(), &rec).unwrap();
    println!("roughness {:?}", t.elapsed());
    for i in 0..r.band_wavelength_m.len() {
        println!("λ {:.4} m f {:.1} Hz L {:.1} dB {}", r.band_wavelength_m[i], r.band_frequency_hz[i], r.band_level_db_re_1um[i], r.band_flagged[i]);
    }
    println!("{:?}", r.warnings);
    let mut long = s.clone();
    long.numerics.dynamics.lead_out = 2.5;
    let out_l = dynamics::run(&long, &default_dip()).unwrap();
    let rl = equivalent_roughness(&long, &ForceRecord::from_contact(&out_l).unwrap(), &rec).unwrap();
    let mut edge = s.clone();
    edge.numerics.roughness.edge_time = 0.1;
    let re = equivalent_roughness(&edge, &ForceRecord::from_contact(&out).unwrap(), &rec).unwrap();
    let mut fixed = s.clone();
    fixed.numerics.dynamics.car_body = crate::scenario::CarBody::Fixed;
    let recf = receptances(&fixed, default_hertz()).unwrap();
    let out_f = dynamics::run(&fixed, &default_dip()).unwrap();
    let rf = equivalent_roughness(&fixed, &ForceRecord::from_contact(&out_f).unwrap(), &recf).unwrap();
    for i in 0..r.band_wavelength_m.len() {
        println!("f {:6.1} base {:6.2} long-lead-out {:+.2} edge0.1 {:+.2} fixed-body {:+.2}", r.band_frequency_hz[i], r.band_level_db_re_1um[i], rl.band_level_db_re_1um[i] - r.band_level_db_re_1um[i], re.band_level_db_re_1um[i] - r.band_level_db_re_1um[i], rf.band_level_db_re_1um[i] - r.band_level_db_re_1um[i]);
    }
}

#[test]
#[ignore]
fn probe_receptance_cost() {
    let s = Scenario::default();
    let t = LinearTwin::new(&s, default_hertz()).unwrap();
    let n = 1000;
    let c = std::time::Instant::now();
    let mut acc = 0.0;
    for k in 0..n { acc += t.rail(1.0 + k as f64).unwrap()[0][0].re; }
    println!("rail {:?}", c.elapsed() / n);
    let c = std::time::Instant::now();
    for k in 0..n { acc += t.wheel(1.0 + k as f64).unwrap()[0][0].re; }
    println!("wheel {:?}", c.elapsed() / n);
    let m = crate::dynamics::VehicleModel::new(&s.vehicle, crate::scenario::VehicleDofs::Full17);
    let c = std::time::Instant::now();
    for k in 0..n { acc += m.model.dynamic_stiffness(1.0 + k as f64)[(0, 0)].re; }
    println!("dynstiff {:?}", c.elapsed() / n);
    let c = std::time::Instant::now();
    for k in 0..n { let d = m.model.dynamic_stiffness(1.0 + k as f64); acc += d.lu().determinant().re; }
    println!("dynstiff+lu {:?} {acc}", c.elapsed() / n);
}

#[test]
#[ignore]
fn probe_receptance_cost2() {
    use crate::dynamics::linear::receptance_of;
    let s = Scenario::default();
    let m = crate::dynamics::VehicleModel::new(&s.vehicle, crate::scenario::VehicleDofs::Full17);
    let n = 1000;
    let pts = m.layout.contacts[0].clone();
    let mut acc = 0.0;
    let c = std::time::Instant::now();
    for k in 0..n { let d = m.model.dynamic_stiffness(1.0 + k as f64); acc += receptance_of(d, &pts).unwrap()[(0,0)].re; }
    println!("receptance_of {:?}", c.elapsed() / n);
    let c = std::time::Instant::now();
    for k in 0..n { let d = m.model.dynamic_stiffness(1.0 + k as f64); let lu = d.lu(); acc += lu.u()[(0,0)].re; }
    println!("lu {:?}", c.elapsed() / n);
    let c = std::time::Instant::now();
    let rhs = nalgebra::DMatrix::<Complex64>::from_element(17, 2, Complex64::new(1.0, 0.0));
    for k in 0..n { let d = m.model.dynamic_stiffness(1.0 + k as f64); let x = d.lu().solve(&rhs).unwrap(); acc += x[(0,0)].re; }
    println!("lu solve {:?} {acc}", c.elapsed() / n);
}

#[test]
#[ignore]
fn probe_ballast_and_round_trip() {
    let cases: Vec<Scenario> = ["ballast-half", "reference", "ballast-double"].iter().map(|id| presets::find(id).map(|p| p.scenario()).unwrap()).collect();
    let runs: Vec<RoughnessOutput> = cases.iter().map(|s| dip_roughness(s).0).collect();
    for i in 0..runs[1].band_wavelength_m.len() {
        println!("{:7.3} m {:6.1} Hz  half {:+.2}  ref {:6.2} {}  double {:+.2}", runs[1].band_wavelength_m[i], runs[1].band_frequency_hz[i],
            runs[0].band_level_db_re_1um[i] - runs[1].band_level_db_re_1um[i], runs[1].band_level_db_re_1um[i], runs[1].band_flagged[i],
            runs[2].band_level_db_re_1um[i] - runs[1].band_level_db_re_1um[i]);
    }
    for c in &cases { let o = dynamics::run(c, &default_dip()).unwrap(); println!("peak {:.1} kN loss {:?}", o.peak_force_n / 1e3, o.loss_of_contact); }
    for (name, model, sines) in [("sines lin", ContactModel::Linearised, true), ("random lin", ContactModel::Linearised, false), ("sines hertz", ContactModel::Hertz, true), ("random hertz", ContactModel::Hertz, false)] {
        let s = round_trip_scenario(model);
        let u = if sines { sum_of_sines(s.speed, 0.001, 2.0) } else if model == ContactModel::Hertz { random_profile(s.speed, 0.001, 2.0, 3e-6, 7) } else { random_profile(s.speed, 0.001, 2.0, 5e-6, 2024) };
        let b = round_trip(&s, &u, 0.001);
        let t: Vec<String> = b.iter().map(|b| format!("{}:{:+.3}", b.0, b.2)).collect();
        println!("{name}: {}", t.join(" "));
    }
}

#[test]
#[ignore]
fn probe_ballast_vs_dip() {
    use crate::dynamics::tests::v_dip;
    let cases: Vec<Scenario> = ["ballast-half", "reference", "ballast-double"].iter().map(|id| presets::find(id).map(|p| p.scenario()).unwrap()).collect();
    for (w, d, n) in [(0.0072, 0.003, 0.006), (0.005, 0.004, 0.010), (0.0072, 0.003, 0.008), (0.005, 0.002, 0.005), (0.004, 0.002, 0.004), (0.003, 0.001, 0.003), (0.0072, 0.004, 0.006)] {
        let g = v_dip(w, d, n);
        let mut runs = Vec::new();
        let mut info = String::new();
        for s in &cases {
            let rec = receptances(s, default_hertz()).unwrap();
            let out = dynamics::run(s, &g).unwrap();
            info += &format!("peak {:.0} kN loss {:.1} ms; ", out.peak_force_n / 1e3, out.loss_of_contact.iter().map(|i| i[1]-i[0]).sum::<f64>() * 1e3);
            runs.push(equivalent_roughness(s, &ForceRecord::from_contact(&out).unwrap(), &rec).unwrap());
        }
        let mut worst: f64 = 0.0; let mut wf = 0.0;
        for i in 0..runs[1].band_level_db_re_1um.len() {
            if runs.iter().any(|r| r.band_flagged[i]) { continue; }
            for j in [0, 2] { let dd = (runs[j].band_level_db_re_1um[i] - runs[1].band_level_db_re_1um[i]).abs(); if dd > worst { worst = dd; wf = runs[1].band_frequency_hz[i]; } }
        }
        println!("dip w {w} d {d} n {n}: worst {worst:.2} dB at {wf:.1} Hz; {info}");
        let line: Vec<String> = (0..runs[1].band_level_db_re_1um.len()).map(|i| format!("{:.0}Hz:{:.1}/{:+.1}/{:+.1}", runs[1].band_frequency_hz[i], runs[1].band_level_db_re_1um[i], runs[0].band_level_db_re_1um[i]-runs[1].band_level_db_re_1um[i], runs[2].band_level_db_re_1um[i]-runs[1].band_level_db_re_1um[i])).collect();
        println!("   {}", line.join(" "));
    }
}

#[test]
#[ignore]
fn probe_presets_real_geometry() {
    for p in presets::all() {
        let s = p.scenario();
        let t = std::time::Instant::now();
        let g = crate::geometry::contact_search(&s).unwrap();
        let tg = t.elapsed();
        let t = std::time::Instant::now();
        let out = dynamics::run(&s, &g).unwrap();
        let td = t.elapsed();
        let rec = receptances(&s, out.hertz_constant).unwrap();
        let r = equivalent_roughness(&s, &ForceRecord::from_contact(&out).unwrap(), &rec).unwrap();
        let lost: f64 = out.loss_of_contact.iter().map(|i| i[1] - i[0]).sum();
        let depth = g.trajectory_m.iter().copied().fold(f64::MIN, f64::max);
        let ipk = out.force_n[0].iter().enumerate().fold((0, 0.0), |a, (i, v)| if *v > a.1 { (i, *v) } else { a }).0;
        let i63 = r.band_frequency_hz.iter().position(|f| (*f - 55.8).abs() < 1.0 || (*f - 62.0).abs() < 8.0).unwrap_or(0);
        println!("{:16} geo {:?} dyn {:?}: depth {:.2} mm, peak {:.1} kN at x {:.3}, lost {:.1} ms, u1 band {:.1} Hz {:.1} dB; dip {:?}", p.id, tg, td, depth * 1e3, out.peak_force_n / 1e3, out.x_m[ipk], lost * 1e3, r.band_frequency_hz[i63], r.band_level_db_re_1um[i63], g.dip.as_ref().map(|d| (d.transfer_x_m, d.dip_depth_m * 1e3, d.down_angle_rad * 1e3, d.up_angle_rad * 1e3)));
        if p.id == "reference" {
            println!("warnings {:?} {:?}", out.warnings, r.warnings);
            let line: Vec<String> = (0..r.band_level_db_re_1um.len()).map(|i| format!("{:.3}m/{:.0}Hz:{:.1}{}", r.band_wavelength_m[i], r.band_frequency_hz[i], r.band_level_db_re_1um[i], if r.band_flagged[i] {"*"} else {""})).collect();
            println!("   {}", line.join(" "));
        }
    }
}

#[test]
#[ignore]
fn probe_worn_geometry() {
    let s = presets::find("worn-wheel").unwrap().scenario();
    let g = crate::geometry::contact_search(&s).unwrap();
    let out = dynamics::run(&s, &g).unwrap();
    for i in (0..g.x_m.len()).step_by(10) {
        let x = g.x_m[i];
        if (-0.8..-0.4).contains(&x) || (0.1..0.5).contains(&x) {
            let k = out.x_m.iter().position(|xx| *xx >= x).unwrap_or(0);
            println!("x {:.3} wing {:.3} mm nose {:.3} mm traj {:.3}  Rr {:.3} Rw {:.3}  F {:.1} kN wheel {:.3} mm", x, g.contacts[0].gap_m[i]*1e3, g.contacts[1].gap_m[i]*1e3, g.trajectory_m[i]*1e3, g.contacts[0].rail_transverse_radius_m[i], g.contacts[0].wheel_transverse_radius_m[i], out.force_n[0][k]/1e3, out.wheel_displacement_m[k]*1e3);
        }
    }
}

#[test]
#[ignore]
fn probe_ballast_real_geometry() {
    for law in [crate::scenario::HertzLaw::default(), crate::scenario::HertzLaw::LocalRadii] {
        let mut runs = Vec::new();
        for id in ["ballast-half", "reference", "ballast-double"] {
            let mut s = presets::find(id).unwrap().scenario();
            s.contact.law = law.clone();
            let g = crate::geometry::contact_search(&s).unwrap();
            let out = dynamics::run(&s, &g).unwrap();
            let rec = receptances(&s, out.hertz_constant).unwrap();
            let r = equivalent_roughness(&s, &ForceRecord::from_contact(&out).unwrap(), &rec).unwrap();
            let lost: f64 = out.loss_of_contact.iter().map(|i| i[1] - i[0]).sum();
            println!("{law:?} {id}: peak {:.1} kN lost {:.1} ms C_H {:.3e}", out.peak_force_n / 1e3, lost * 1e3, out.hertz_constant);
            runs.push(r);
        }
        let line: Vec<String> = (0..runs[1].band_level_db_re_1um.len()).map(|i| format!("{:.0}Hz:{:.1}{}/{:+.1}/{:+.1}", runs[1].band_frequency_hz[i], runs[1].band_level_db_re_1um[i], if runs.iter().any(|r| r.band_flagged[i]) {"*"} else {""}, runs[0].band_level_db_re_1um[i]-runs[1].band_level_db_re_1um[i], runs[2].band_level_db_re_1um[i]-runs[1].band_level_db_re_1um[i])).collect();
        println!("   {}", line.join(" "));
    }
}
