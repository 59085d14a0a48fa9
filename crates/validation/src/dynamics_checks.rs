//! Checks of the contact law and of stage 1: Hertz constants against Johnson's elliptical contact,
//! the seed's k_H, the time integration against an energy solution, and the linear parts of the
//! model (track, vehicle) against closed forms and a direct solve.

use super::{dots, figure, line, reference_line, sig, Check, Context, Needs, Outcome, Stage};
use crate::dynamics::hertz::{contact_modulus, elliptic_ke, hertz_constant, linear_stiffness};
use crate::dynamics::integrate::{ContactElement, ContactLaw, Engine, Motion, Profile};
use crate::dynamics::linear::{ModelBuilder, Point};
use crate::dynamics::track::TrackModel;
use crate::dynamics::{self, synthetic, vehicle_receptance, Excitation, VehicleModel};
use crate::plots::{Axis, LineKind, Scale};
use crate::scenario::{BallastPlacement, CarBody, MovingTrack, Scenario, Vehicle, VehicleDofs};
use crate::GRAVITY;
use nalgebra::Matrix4;
use num_complex::Complex64;
use std::f64::consts::PI;

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "hertz-constant-table",
        stage: Stage::Contact,
        title: "Hertz constant C_H of an elliptical contact",
        reference: "Johnson (1985) ch. 4 with elliptic integrals, independent values of physics-reference §5 [C] (E = 210 GPa, ν = 0.3, R_w = 0.46 m, conical tread)",
        tolerance: "within 1 % at R_r = 0.08, 0.15, 0.2, 0.3, 0.5 m",
        needs: Needs::Nothing,
        run: hertz_table,
    },
    Check {
        id: "seed-contact-stiffness",
        stage: Stage::Contact,
        title: "The default contact gives the seed's k_H = 1.11 GN/m",
        reference: "seed §4.2: linearised contact stiffness 1.11 GN/m; physics-reference §5: R_r = 0.2 m gives it at 54.9 kN",
        tolerance: "k_H(P0) within 3 % of 1.11 GN/m; k_H(54.9 kN) within 0.5 %",
        needs: Needs::Nothing,
        run: seed_stiffness,
    },
    Check {
        id: "elliptic-integrals",
        stage: Stage::Contact,
        title: "Complete elliptic integrals K and E (arithmetic–geometric mean)",
        reference: "Abramowitz & Stegun table 17.1: K, E at k² = 0, 0.5, 0.99",
        tolerance: "|Δ| < 1e-11",
        needs: Needs::Nothing,
        run: elliptic,
    },
    Check {
        id: "static-wheel-load",
        stage: Stage::Dynamics,
        title: "Flat rail carries the static wheel load",
        reference: "P0 = g (32000/4 + 2615/2 + 1813) / 2 = 54.55 kN of the Manchester benchmark (physics-reference §2 [C])",
        tolerance: "P0 within 20 N; contact forces on flat rail within 0.1 % of P0 (car body free and fixed), no loss of contact",
        needs: Needs::Nothing,
        run: static_load,
    },
    Check {
        id: "hertz-drop",
        stage: Stage::Dynamics,
        title: "RK4 integration of a wheel dropping onto a Hertz contact",
        reference: "energy balance m g (h + δm) = (2/5) C_H δm^2.5 for the benchmark's unsprung mass (906.5 kg) dropped 2 mm; Hertz impact duration ≈ 2.94 δm/v0 (Johnson §11.4)",
        tolerance: "peak force within 0.2 %; halving the step changes it < 1 %; duration 2.8–3.4 δm/v0",
        needs: Needs::Nothing,
        run: hertz_drop,
    },
    Check {
        id: "track-static-receptance",
        stage: Stage::Dynamics,
        title: "Static receptance of the moving track (seed Table 1, VI-Rail column)",
        reference: "closed form R11 = 1/k_p + 1/(2k_b) + l²/(2k_b l² + k_r); physics-reference §7.1: interpretation B 4.4e-9 / 3e-11 m/N, A 6.1e-8 m/N",
        tolerance: "closed form to 1e-9; B: R11 within 0.05e-9, R12 within 0.3e-11 m/N; A within 0.1e-8 m/N",
        needs: Needs::Nothing,
        run: track_static,
    },
    Check {
        id: "track-direct-solve",
        stage: Stage::Dynamics,
        title: "Track receptance against a direct solve of its equations of motion",
        reference: "the 4×4 equations of rails, sleeper heave and roll written out by hand (e^{iωt})",
        tolerance: "|ΔR| < 1e-9 |R11| at 5, 63, 200, 400 Hz; reciprocal and symmetric to 1e-12",
        needs: Needs::Nothing,
        run: track_direct,
    },
    Check {
        id: "wheelset-free-limit",
        stage: Stage::Dynamics,
        title: "Vehicle receptance tends to the free wheelset above the suspension",
        reference: "R11 = −(1/M + l²/I)/ω², R12 = −(1/M − l²/I)/ω² (physics-reference §2); effective mass 949 kg",
        tolerance: "at 500 Hz: R11 within 1 %, R12 within 2 % at all four wheelsets (17 and 14 DOF); effective mass within 1 kg",
        needs: Needs::Nothing,
        run: wheelset_free,
    },
    Check {
        id: "vehicle-rigid-limit",
        stage: Stage::Dynamics,
        title: "Vehicle receptance tends to the rigid vehicle far below the suspension",
        reference: "five rigid modes (heave, pitch, roll of the whole, pitch of each bogie with its wheelsets): −ω² H → 1/M + X X'/I_Φ + y y'/I_Θ + ξ ξ'/J_β",
        tolerance: "5 zero-frequency modes; every entry at 0.002 Hz within 1e-4 (relative)",
        needs: Needs::Nothing,
        run: vehicle_rigid,
    },
    Check {
        id: "time-step-convergence",
        stage: Stage::Dynamics,
        title: "Halving the time step changes the impact little",
        reference: "the same run at half the automatic step (UK-like dip, 80 km/h)",
        tolerance: "peak force within 1 %",
        needs: Needs::Nothing,
        run: dt_convergence,
    },
    Check {
        id: "impact-magnitude",
        stage: Stage::Dynamics,
        title: "Nose impact on the parametric UK crossing at 80 km/h",
        reference: "measured and simulated peak forces on 1:9–1:15 crossings at 80–160 km/h: 150–300 kN, 2–5 P0 (physics-reference §9.2 [K])",
        tolerance: "peak between 2 and 6 P0, on the nose (0.1 < x < 0.6 m)",
        needs: Needs::Nothing,
        run: impact,
    },
];

fn hertz_table(_: &Context) -> Result<Outcome, String> {
    let es = contact_modulus(210e9, 0.3);
    let table = [(0.08, 7.16e10), (0.15, 8.09e10), (0.20, 8.60e10), (0.30, 9.41e10), (0.50, 1.07e11)];
    let mut worst = 0.0f64;
    let mut pass = true;
    for (rr, want) in table {
        let (c, clamped) = hertz_constant(0.46, rr, None, es);
        let e = (c / want - 1.0).abs();
        pass &= !clamped && e < 0.01;
        worst = worst.max(e);
    }
    let curve: Vec<(f64, f64)> = (0..=110).map(|i| {
        let rr = 0.05 + i as f64 * 0.005;
        (rr, hertz_constant(0.46, rr, None, es).0)
    }).collect();
    let fig = figure(
        "Hertz constant of a 0.46 m wheel on a rail of transverse radius R_r",
        Axis::new("Rail transverse radius R_r [m]", "rail_radius_m", Scale::Linear, (0.05, 0.6)),
        Axis::new("C_H [N/m^1.5]", "hertz_constant", Scale::Linear, (6e10, 1.2e11)),
        vec![line(0, "crossvib (Johnson, elliptic integrals)", LineKind::Solid, curve), dots(1, "physics-reference §5", &table)],
        &["crossvib", "reference"],
    );
    Ok(Outcome::new(format!("max |ΔC_H|/C_H = {} %", sig(100.0 * worst, 2)), pass).figure(fig))
}

fn seed_stiffness(_: &Context) -> Result<Outcome, String> {
    let es = contact_modulus(210e9, 0.3);
    let (c, _) = hertz_constant(0.46, 0.2, None, es);
    let p0 = Vehicle::default().static_wheel_load();
    let k = linear_stiffness(c, p0);
    let k2 = linear_stiffness(c, 54.9e3);
    let (e1, e2) = (k / 1.11e9 - 1.0, k2 / 1.11e9 - 1.0);
    Ok(Outcome::new(format!("k_H = {} GN/m at P0 = {} kN ({} %)", sig(k / 1e9, 4), sig(p0 / 1e3, 4), super::signed(100.0 * e1, 2)), e1.abs() < 0.03 && e2.abs() < 0.005)
        .detail(format!("C_H = {} N/m^1.5; k_H(54.9 kN) = {} GN/m", sig(c, 4), sig(k2 / 1e9, 4))))
}

fn elliptic(_: &Context) -> Result<Outcome, String> {
    let cases = [(0.0f64, PI / 2.0, PI / 2.0), (0.5, 1.854_074_677_301_372, 1.350_643_881_047_675), (0.99, 3.695_637_362_989_875, 1.015_993_545_025_224)];
    let mut worst = 0.0f64;
    for (k2, kk, ee) in cases {
        let (k, e) = elliptic_ke(k2.sqrt());
        worst = worst.max((k - kk).abs()).max((e - ee).abs());
    }
    Ok(Outcome::new(format!("max |Δ| = {}", sig(worst, 2)), worst < 1e-11))
}

fn max_abs_dev(f: &[f64], p: f64) -> f64 {
    f.iter().map(|v| (v - p).abs()).fold(0.0, f64::max)
}

fn static_load(_: &Context) -> Result<Outcome, String> {
    let s = Scenario::default();
    let p0 = s.static_wheel_load();
    let mut pass = (p0 - 54_550.0).abs() < 20.0;
    let mut worst = 0.0f64;
    for body in [CarBody::Free, CarBody::Fixed] {
        let mut s = s.clone();
        s.numerics.dynamics.car_body = body;
        let out = dynamics::simulate(&s, &Excitation::plain(super::fixtures::default_hertz(), -1.0, 1.5)).map_err(|e| e.to_string())?;
        for f in &out.force_n {
            worst = worst.max(max_abs_dev(f, p0) / p0);
        }
        pass &= out.loss_of_contact.is_empty() && (out.static_contact_force_n[0] / p0 - 1.0).abs() < 1e-9;
    }
    pass &= worst < 1e-3;
    Ok(Outcome::new(format!("P0 = {} N; max |F/P0 − 1| = {}", sig(p0, 5), sig(worst, 2)), pass))
}

/// A single mass m on a Hertz spring on the rigid ground.
fn mass_on_hertz(m: f64, c_h: f64, gap: Profile) -> Result<Engine, String> {
    let mut b = ModelBuilder::default();
    let z = b.dof("mass", m, m * GRAVITY);
    let model = b.build();
    let contact = ContactElement { name: "ground".into(), wheel: Point::dof(z), rail: None, gap, hertz_constant: Profile::constant(c_h), law: ContactLaw::Hertz };
    Engine::new(&model, &[contact]).ok_or_else(|| "could not build the engine".to_string())
}

/// Peak force of the drop from the energy balance m g (h + δm) = (2/5) C_H δm^2.5 (Newton).
fn drop_peak(m: f64, c: f64, h: f64) -> f64 {
    let w = m * GRAVITY;
    // From the penetration without the work of the weight over δm; to the last bit.
    let d = crate::roots::newton((2.5 * w * h / c).powf(0.4), 0.0, 50, |d| (0.4 * c * d.powf(2.5) - w * (h + d), c * d.powf(1.5) - w)).x;
    c * d.powf(1.5)
}

/// Simulated peak force (parabola through the largest sample and its neighbours) and duration of
/// the first impact.
fn simulated_drop(m: f64, c: f64, h: f64, dt: f64) -> Result<(f64, f64), String> {
    let e = mass_on_hertz(m, c, Profile::constant(h))?;
    let steps = (0.08 / dt) as usize;
    let r = e.run(&[0.0], Motion { x0: 0.0, velocity: 0.0 }, dt, steps, &[]);
    let f = r.forces.first().ok_or("no contact force")?;
    let (i, _) = f.iter().enumerate().fold((0, f64::MIN), |a, (i, v)| if *v > a.1 { (i, *v) } else { a });
    if i == 0 || i + 1 >= f.len() {
        return Err("the peak is at the end of the record".into());
    }
    let (a, b, cc) = (f[i - 1], f[i], f[i + 1]);
    let peak = b + 0.125 * (a - cc).powi(2) / (2.0 * b - a - cc);
    let on = f.iter().position(|v| *v > 0.0).ok_or("no impact")?;
    let off = on + f[on..].iter().position(|v| *v == 0.0).ok_or("no rebound")?;
    Ok((peak, (off - on) as f64 * dt))
}

fn hertz_drop(_: &Context) -> Result<Outcome, String> {
    let (m, c, h) = (906.5, 8.6e10, 2e-3);
    let want = drop_peak(m, c, h);
    // Step from the contact's linearised frequency at the peak force, 20 steps per period.
    let k = 1.5 * c.powf(2.0 / 3.0) * want.cbrt();
    let dt = 1.0 / (20.0 * (k / m).sqrt() / (2.0 * PI));
    let (p1, dur) = simulated_drop(m, c, h, dt)?;
    let (p2, _) = simulated_drop(m, c, h, dt / 2.0)?;
    let v0 = (2.0 * GRAVITY * h).sqrt();
    let dm = (want / c).powf(2.0 / 3.0);
    let ratio = dur / (dm / v0);
    let (e1, e2) = (p1 / want - 1.0, p2 / p1 - 1.0);
    let pass = e1.abs() < 2e-3 && e2.abs() < 0.01 && (2.8..3.4).contains(&ratio);
    Ok(Outcome::new(format!("peak {} kN vs {} kN ({} %); half step {} %; duration {} δm/v0", sig(p1 / 1e3, 5), sig(want / 1e3, 5), super::signed(100.0 * e1, 2), super::signed(100.0 * e2, 2), sig(ratio, 3)), pass))
}

fn track_static(_: &Context) -> Result<Outcome, String> {
    let l = 0.75;
    let t = MovingTrack::default();
    let m = TrackModel::new(&t, l);
    let h = m.model.receptance(&m.rail_points(), 0.0).ok_or("singular track")?;
    let (kb, kp, kr) = (t.ballast_stiffness, t.pad_stiffness, t.ballast_rotational_stiffness);
    let r11 = 1.0 / kp + 1.0 / (2.0 * kb) + l * l / (2.0 * kb * l * l + kr);
    let r12 = 1.0 / (2.0 * kb) - l * l / (2.0 * kb * l * l + kr);
    let a = TrackModel::new(&MovingTrack { ballast_placement: BallastPlacement::SleeperCentre, ..t }, l);
    let ha = a.model.receptance(&a.rail_points(), 0.0).ok_or("singular track")?;
    let (g11, g12, ga) = (h[(0, 0)].re, h[(0, 1)].re, ha[(0, 0)].re);
    let pass = (g11 / r11 - 1.0).abs() < 1e-9
        && (g12 / r12 - 1.0).abs() < 1e-9
        && (g11 - 4.4e-9).abs() < 0.05e-9
        && (g12 - 3e-11).abs() < 0.3e-11
        && (ga - 6.1e-8).abs() < 0.1e-8;
    Ok(Outcome::new(format!("B: R11 = {} m/N, R12 = {} m/N; A: R11 = {} m/N", sig(g11, 3), sig(g12, 2), sig(ga, 2)), pass)
        .detail(format!("closed form B: R11 = {}, R12 = {} m/N", sig(r11, 4), sig(r12, 4))))
}

/// The track's equations written out by hand: receptance at the rails [m/N].
fn track_by_hand(t: &MovingTrack, l: f64, f: f64) -> Option<Matrix4<Complex64>> {
    let w: f64 = 2.0 * PI * f;
    let i = Complex64::i();
    let p = t.pad_stiffness + i * w * t.pad_damping;
    let kb = t.ballast_stiffness + i * w * t.ballast_damping;
    let kr = t.ballast_rotational_stiffness + i * w * t.ballast_rotational_damping;
    let mr = Complex64::from(w * w * t.rail_mass);
    let z = Complex64::from(0.0);
    // Unknowns [z1, z2, zs, θs]; pad force on rail k: p (z_k − zs ∓ l θs).
    #[rustfmt::skip]
    let d = Matrix4::new(
        p - mr, z, -p, -p * l,
        z, p - mr, -p, p * l,
        -p, -p, 2.0 * p + 2.0 * kb - w * w * t.sleeper_mass, z,
        -p * l, p * l, z, 2.0 * (p + kb) * l * l + kr - w * w * t.sleeper_roll_inertia,
    );
    d.try_inverse()
}

fn track_direct(_: &Context) -> Result<Outcome, String> {
    let l = 0.75;
    let t = MovingTrack::default();
    let m = TrackModel::new(&t, l);
    let mut worst = 0.0f64;
    let mut sym = 0.0f64;
    for f in [5.0, 63.0, 200.0, 400.0] {
        let inv = track_by_hand(&t, l, f).ok_or("singular")?;
        let h = m.model.receptance(&m.rail_points(), 2.0 * PI * f).ok_or("singular track")?;
        for (a, b) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            worst = worst.max((h[(a, b)] - inv[(a, b)]).norm() / inv[(0, 0)].norm());
        }
        sym = sym.max((h[(0, 1)] - h[(1, 0)]).norm() / h[(0, 0)].norm()).max((h[(0, 0)] - h[(1, 1)]).norm() / h[(0, 0)].norm());
    }
    let freqs: Vec<f64> = (0..=120).map(|i| 10f64.powf(i as f64 / 40.0)).collect();
    let model = |a: usize, b: usize| -> Vec<(f64, f64)> {
        freqs.iter().filter_map(|&f| m.model.receptance(&m.rail_points(), 2.0 * PI * f).map(|h| (f, h[(a, b)].norm()))).collect()
    };
    let hand = |a: usize, b: usize| -> Vec<(f64, f64)> {
        freqs.iter().step_by(8).filter_map(|&f| track_by_hand(&t, l, f).map(|h| (f, h[(a, b)].norm()))).collect()
    };
    let fig = figure(
        "Moving-track receptance: model assembly vs the equations solved by hand",
        Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (1.0, 1000.0)),
        Axis::new("Receptance magnitude [m/N]", "receptance_m_per_N", Scale::Log, (1e-12, 1e-7)),
        vec![
            line(0, "|R_R,11| point", LineKind::Solid, model(0, 0)),
            line(0, "|R_R,12| transfer", LineKind::Dashed, model(0, 1)),
            dots(1, "direct solve R11", &hand(0, 0)),
            dots(1, "direct solve R12", &hand(0, 1)),
        ],
        &["crossvib", "direct solve"],
    );
    Ok(Outcome::new(format!("max |ΔR|/|R11| = {}; asymmetry {}", sig(worst, 2), sig(sym, 2)), worst < 1e-9 && sym < 1e-12).figure(fig))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn wheelset_free(_: &Context) -> Result<Outcome, String> {
    let v = Vehicle::default();
    let w = 2.0 * PI * 500.0;
    let l = v.contact_semi_spacing;
    let r11 = -(1.0 / v.wheelset_mass + l * l / v.wheelset_roll_inertia) / (w * w);
    let r12 = -(1.0 / v.wheelset_mass - l * l / v.wheelset_roll_inertia) / (w * w);
    let (mut e11, mut e12, mut other) = (0.0f64, 0.0f64, 0.0f64);
    for dofs in [VehicleDofs::Full17, VehicleDofs::Bounce14] {
        let h = vehicle_receptance(&v, dofs, w).map_err(|e| e.to_string())?;
        for j in 0..4 {
            e11 = e11.max(rel(h[(2 * j, 2 * j)].re, r11));
            e12 = e12.max(rel(h[(2 * j, 2 * j + 1)].re, r12));
        }
        other = other.max(h[(0, 2)].norm() / r11.abs());
    }
    let m_eff = 1.0 / (-r11 * w * w);
    let pass = e11 < 0.01 && e12 < 0.02 && other < 1e-3 && (m_eff - 949.0).abs() < 1.0;
    let freqs: Vec<f64> = (0..=100).map(|i| 0.5 * 10f64.powf(i as f64 * 3.0 / 100.0)).collect();
    let curve = |a: usize, b: usize| -> Vec<(f64, f64)> {
        freqs.iter().filter_map(|&f| vehicle_receptance(&v, VehicleDofs::Full17, 2.0 * PI * f).ok().map(|h| (f, h[(a, b)].norm()))).collect()
    };
    let asym: Vec<(f64, f64)> = freqs.iter().filter(|f| **f >= 5.0).map(|&f| (f, r11.abs() * (w * w) / (2.0 * PI * f).powi(2))).collect();
    let fig = figure(
        "Vehicle receptance at the leading wheelset's rail-1 contact (17 DOF, free vehicle)",
        Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (0.5, 500.0)),
        Axis::new("Receptance magnitude [m/N]", "receptance_m_per_N", Scale::Log, (1e-11, 1e-3)),
        vec![
            line(0, "|R_W,11| point", LineKind::Solid, curve(0, 0)),
            line(0, "|R_W,12| across the wheelset", LineKind::Dashed, curve(0, 1)),
            reference_line("free wheelset (1/M + l²/I)/ω²", LineKind::Dotted, asym),
        ],
        &["crossvib"],
    );
    Ok(Outcome::new(format!("R11 {} %, R12 {} % off the free wheelset; effective mass {} kg", sig(100.0 * e11, 2), sig(100.0 * e12, 2), sig(m_eff, 4)), pass).figure(fig))
}

fn vehicle_rigid(_: &Context) -> Result<Outcome, String> {
    let v = Vehicle::default();
    let model = VehicleModel::new(&v, VehicleDofs::Full17);
    let zero_modes = model.model.natural_frequencies().iter().filter(|f| **f < 1e-3).count();
    let (lb, a, l) = (v.bogie_semi_spacing, v.bogie_semi_wheelbase, v.contact_semi_spacing);
    let m = v.car_body_mass + 2.0 * v.bogie_mass + 4.0 * v.wheelset_mass;
    let i_phi = v.car_body_pitch_inertia + 2.0 * (v.bogie_mass + 2.0 * v.wheelset_mass) * lb * lb;
    let i_theta = v.car_body_roll_inertia + 2.0 * v.bogie_roll_inertia + 4.0 * v.wheelset_roll_inertia;
    let j_beta = v.bogie_pitch_inertia + 2.0 * v.wheelset_mass * a * a;
    let w = 2.0 * PI * 0.002;
    let h = model.contact_receptance(w).ok_or("singular vehicle")?;
    let big_x = |p: usize| if p < 4 { lb } else { -lb };
    let xi = |p: usize| if (p / 2).is_multiple_of(2) { a } else { -a };
    let y = |p: usize| if p.is_multiple_of(2) { l } else { -l };
    let mut worst = 0.0f64;
    for p in 0..8 {
        for q in 0..8 {
            let same = (p < 4) == (q < 4);
            let want = 1.0 / m + big_x(p) * big_x(q) / i_phi + y(p) * y(q) / i_theta + if same { xi(p) * xi(q) / j_beta } else { 0.0 };
            let got = -w * w * h[(p, q)].re;
            worst = worst.max((got - want).abs() / want.abs().max(1e-4));
        }
    }
    Ok(Outcome::new(format!("{zero_modes} rigid modes; max relative error {}", sig(worst, 2)), zero_modes == 5 && worst < 1e-4))
}

fn dt_convergence(_: &Context) -> Result<Outcome, String> {
    let s = Scenario::default();
    let dip = synthetic::uk_like_dip();
    let a = dynamics::run(&s, &dip).map_err(|e| e.to_string())?;
    let mut fine = s.clone();
    fine.numerics.dynamics.time_step = Some(a.time_step_s / 2.0);
    let b = dynamics::run(&fine, &dip).map_err(|e| e.to_string())?;
    let e = b.peak_force_n / a.peak_force_n - 1.0;
    Ok(Outcome::new(format!("peak {} kN at Δt = {} µs, {} kN at half ({} %)", sig(a.peak_force_n / 1e3, 5), sig(a.time_step_s * 1e6, 3), sig(b.peak_force_n / 1e3, 5), super::signed(100.0 * e, 2)), e.abs() < 0.01))
}

fn impact(ctx: &Context) -> Result<Outcome, String> {
    let r = ctx.preset("reference")?;
    let c = r.contact.as_ref().ok_or("no stage-1 output")?;
    let p0 = r.scenario.static_wheel_load();
    let k = c.force_n[0].iter().position(|f| *f == c.peak_force_n).ok_or("no peak")?;
    let x = c.x_m[k];
    let ratio = c.peak_force_n / p0;
    let lost: f64 = c.loss_of_contact.iter().map(|i| i[1] - i[0]).sum();
    Ok(Outcome::new(format!("{} kN = {} P0 at x = {} m", sig(c.peak_force_n / 1e3, 3), sig(ratio, 3), sig(x, 3)), (2.0..6.0).contains(&ratio) && x > 0.1 && x < 0.6)
        .detail(format!("loss of contact after the impact: {} ms in total", sig(lost * 1e3, 2))))
}
