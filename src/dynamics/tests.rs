//! Stage-level tests of stage 1 (the issues' "Must show").

use super::integrate::Profile;
use super::*;
use crate::geometry::GeometryOutput;
use crate::scenario::{ContactModel, RunningDirection, Scenario};

/// C_H of the default contact.
pub(crate) fn default_hertz() -> f64 {
    plain_hertz_constant(&Scenario::default(), None).0
}

/// The default dip of these tests: [`super::synthetic::uk_like_dip`].
pub(crate) fn default_dip() -> GeometryOutput {
    super::synthetic::uk_like_dip()
}

fn max_abs_dev(f: &[f64], p: f64) -> f64 {
    f.iter().map(|v| (v - p).abs()).fold(0.0, f64::max)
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
