//! Stage-level tests of stage 1 (the issues' "Must show").

use super::integrate::Profile;
use super::*;
use crate::geometry::GeometryOutput;
use crate::scenario::{CarBody, ContactModel, RunningDirection, Scenario};

/// C_H of the default contact.
pub(crate) fn default_hertz() -> f64 {
    plain_hertz_constant(&Scenario::default(), None).0
}

pub(crate) use super::synthetic::v_dip;

/// The default dip of these tests: [`super::synthetic::uk_like_dip`].
pub(crate) fn default_dip() -> GeometryOutput {
    super::synthetic::uk_like_dip()
}

fn max_abs_dev(f: &[f64], p: f64) -> f64 {
    f.iter().map(|v| (v - p).abs()).fold(0.0, f64::max)
}

#[test]
fn flat_rail_carries_the_static_wheel_load() {
    let s = Scenario::default();
    let p0 = s.static_wheel_load();
    assert!((p0 - 54_550.0).abs() < 20.0);
    for body in [CarBody::Free, CarBody::Fixed] {
        let mut s = s.clone();
        s.numerics.dynamics.car_body = body;
        let out = simulate(&s, &Excitation::plain(default_hertz(), -1.0, 1.5)).unwrap();
        for f in &out.force_n {
            assert!(max_abs_dev(f, p0) < 1e-3 * p0, "{body:?}: max deviation {} N", max_abs_dev(f, p0));
        }
        assert!(out.loss_of_contact.is_empty());
        assert!((out.static_contact_force_n[0] / p0 - 1.0).abs() < 1e-9);
    }
}

#[test]
fn time_step_follows_the_highest_natural_frequency() {
    let s = Scenario::default();
    let out = simulate(&s, &Excitation::plain(default_hertz(), 0.0, 0.1)).unwrap();
    // The contact–rail mode: rail mass on pad + contact spring at 3 P0 gives ≈ 520 Hz on its own.
    assert!(out.highest_frequency_hz > 450.0 && out.highest_frequency_hz < 900.0, "{}", out.highest_frequency_hz);
    assert!(out.time_step_s <= 1.0 / (20.0 * out.highest_frequency_hz));
    let rate = 1.0 / out.time_step_s;
    assert!((rate / 500.0 - (rate / 500.0).round()).abs() < 1e-9, "rate {rate}");
}

#[test]
fn the_crossing_dip_gives_an_impact_and_reports_it() {
    let s = Scenario::default();
    let out = run(&s, &default_dip()).unwrap();
    let p0 = s.static_wheel_load();
    assert_eq!(out.contact_names, ["wing", "nose"]);
    // The wheel unloads on the wing rail, then lands on the nose.
    let min = out.force_n[0].iter().copied().fold(f64::INFINITY, f64::min);
    assert!(min < 0.8 * p0, "min {min}");
    assert!(out.peak_force_n > 1.5 * p0, "peak {}", out.peak_force_n);
    // Rail 2 is plain but feels the wheelset roll.
    assert!(max_abs_dev(&out.force_n[1], p0) > 0.01 * p0);
    // The nose takes the load after the transfer.
    let last = out.t_s.len() - 1;
    assert!(out.contact_force_n[1][last] > 0.99 * p0 && out.contact_force_n[0][last] == 0.0);
    assert_eq!(out.loss_of_contact.len(), out.loss_of_contact_rail.len());
    // The wheel drops about the dip depth below its start.
    let drop = out.wheel_displacement_m.iter().copied().fold(f64::MIN, f64::max);
    assert!(drop > 0.6e-3 && drop < 2.5e-3, "drop {drop}");
}

#[test]
fn trailing_runs_the_crossing_the_other_way() {
    let mut s = Scenario::default();
    s.crossing.running_direction = RunningDirection::Trailing;
    let out = run(&s, &default_dip()).unwrap();
    assert!(out.x_m[0] > out.x_m[out.x_m.len() - 1]);
    // Starts on the nose, ends on the wing rail.
    assert!(out.contact_force_n[1][0] > 0.99 * s.static_wheel_load());
    let last = out.t_s.len() - 1;
    assert!(out.contact_force_n[0][last] > 0.99 * s.static_wheel_load());
    assert!(out.peak_force_n > 1.1 * s.static_wheel_load());
}

#[test]
fn peak_force_rises_with_speed() {
    let mut peaks = Vec::new();
    for kmh in [80.0, 120.0, 160.0] {
        let s = Scenario { speed: kmh / 3.6, ..Scenario::default() };
        peaks.push(run(&s, &default_dip()).unwrap().peak_force_n);
    }
    assert!(peaks[0] < peaks[1] && peaks[1] < peaks[2], "{peaks:?}");
}

#[test]
fn halving_the_step_changes_the_impact_little() {
    let s = Scenario::default();
    let a = run(&s, &default_dip()).unwrap();
    let mut fine = s.clone();
    fine.numerics.dynamics.time_step = Some(a.time_step_s / 2.0);
    let b = run(&fine, &default_dip()).unwrap();
    assert!((b.peak_force_n / a.peak_force_n - 1.0).abs() < 0.01, "{} vs {}", a.peak_force_n, b.peak_force_n);
}

#[test]
fn linearised_contact_and_hertz_agree_on_plain_rail() {
    let mut s = Scenario::default();
    s.contact.model = ContactModel::Linearised;
    let out = simulate(&s, &Excitation::plain(default_hertz(), 0.0, 0.5)).unwrap();
    assert!(max_abs_dev(&out.force_n[0], s.static_wheel_load()) < 1e-3 * s.static_wheel_load());
}

#[test]
fn a_floating_wheel_is_an_error_not_a_panic() {
    let s = Scenario::default();
    let mut e = Excitation::plain(default_hertz(), 0.0, 0.5);
    e.rail1[0].gap = Profile::constant(f64::MAX / 4.0);
    let r = simulate(&s, &e);
    // Either the Newton fails or it converges with a huge displacement; it must not panic.
    if let Ok(out) = r {
        assert!(out.force_n[0].iter().all(|v| v.is_finite()));
    }
}

#[test]
#[ignore]
fn probe_numbers() {
    for kmh in [80.0, 160.0] {
        let s = Scenario { speed: kmh / 3.6, ..Scenario::default() };
        let t = std::time::Instant::now();
        let out = run(&s, &default_dip()).unwrap();
        let el = t.elapsed();
        let imin = out.force_n[0].iter().enumerate().fold((0, f64::MAX), |a, (i, v)| if *v < a.1 { (i, *v) } else { a });
        let imax = out.force_n[0].iter().enumerate().fold((0, f64::MIN), |a, (i, v)| if *v > a.1 { (i, *v) } else { a });
        println!("{kmh} km/h: dt {:.3e} fmax {:.1} n {} peak {:.1} kN at t {:.4} x {:.4}; min {:.1} kN at x {:.4}; loss {:?}; {:?}",
            out.time_step_s, out.highest_frequency_hz, out.t_s.len(), out.peak_force_n / 1e3, out.t_s[imax.0], out.x_m[imax.0], imin.1/1e3, out.x_m[imin.0], out.loss_of_contact, el);
        // print force around the impact every 0.5 ms
        let step = (0.0005 / out.time_step_s) as usize;
        let mut line = String::new();
        for k in (imax.0.saturating_sub(20 * step)..(imax.0 + 40 * step).min(out.t_s.len())).step_by(step) {
            line += &format!("{:.0} ", out.force_n[0][k] / 1e3);
        }
        println!("{line}");
    }
}
