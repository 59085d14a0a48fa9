//! Stage 2 with the ground model's rail receptance (seed Fig. 3c): stage 3's table handed down by
//! the chain ([`super::stage2_receptances`]), so these tests live above both stages.

use super::stage2_receptances;
use crate::dynamics::{self, tests::default_hertz};
use crate::roughness::{equivalent_roughness, receptances, ForceRecord, ReceptanceOutput};
use crate::scenario::Scenario;
use std::f64::consts::PI;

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
    let rec = stage2_receptances(&s, default_hertz()).unwrap();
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
    let rd = stage2_receptances(&dense, default_hertz()).unwrap();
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
    let rg = stage2_receptances(&sg, hertz).unwrap();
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
    eprintln!("largest difference {all:.2} dB (printed, not asserted: it is the Fig. 3a gap, not a target)");
    // The seed's claim, where it holds: the wheel's mass dominates eq. (1) at low frequency.
    assert!(low < 1.0, "below 30 Hz: {low:.2} dB");
    assert!((60.0..=75.0).contains(&peak_moving) && (50.0..=60.0).contains(&peak_ground), "P2 peaks {peak_moving} / {peak_ground} Hz");
}
