//! Property tests of the assessment (issue 26 item 3): for any passage counts (day, night, rest,
//! including 0 and the largest accepted), any record (one to three tones under an envelope, any
//! duration, sampling and leading quiet) and any DIN area, every metric obeys its definition.
//! Bounded case counts so CI stays fast: `cargo test --release --test assessment_property`.

use crossvib::assessment::running::{linear_running_rms, max_of};
use crossvib::assessment::weighting::{weighted, Weighting};
use crossvib::assessment::{assess, criteria, kb_ftr, peak_frequency, Assessment, DAY_S, NIGHT_S, VDB_REFERENCE_M_PER_S};
use crossvib::ground::TimeHistory;
use crossvib::scenario::{AssessmentInputs, DinArea};
use proptest::prelude::*;
use std::f64::consts::PI;

/// Most passages a period accepts (scenario::assessment: one every 3 s for 16 h).
const MAX_PASSAGES: f64 = 19_200.0;
const RECORD_CASES: u32 = if cfg!(debug_assertions) { 6 } else { 48 };
const COUNT_CASES: u32 = if cfg!(debug_assertions) { 200 } else { 2000 };

/// A record: tones (f [Hz], amplitude [m/s], phase) under sin²(π t / T), T = `duration`, after
/// `lead` seconds of quiet, sampled at `dt`.
#[derive(Debug, Clone)]
struct Record {
    tones: Vec<(f64, f64, f64)>,
    duration: f64,
    lead: f64,
    dt: f64,
}

impl Record {
    fn history(&self) -> TimeHistory {
        let (n_lead, n) = ((self.lead / self.dt) as usize, (self.duration / self.dt) as usize);
        let mut v = vec![0.0; n_lead];
        v.extend((0..n).map(|i| {
            let t = i as f64 * self.dt;
            let w = (PI * t / self.duration).sin().powi(2);
            w * self.tones.iter().map(|(f, a, ph)| a * (2.0 * PI * f * t + ph).sin()).sum::<f64>()
        }));
        let m = v.len();
        TimeHistory { t_s: (0..m).map(|i| i as f64 * self.dt).collect(), velocity_m_per_s: v.clone(), quasi_static_m_per_s: vec![0.0; m], dynamic_m_per_s: v, ..Default::default() }
    }
}

fn record() -> impl Strategy<Value = Record> {
    let tone = (2.0..120.0f64, -7.0..-2.0f64, 0.0..(2.0 * PI)).prop_map(|(f, lg, ph)| (f, 10f64.powf(lg), ph));
    (prop::collection::vec(tone, 1..=3), 1.0..12.0f64, prop_oneof![Just(0.0), 0.0..30.0f64], prop_oneof![Just(1.0 / 500.0), Just(1e-3), Just(1.0 / 2048.0)])
        .prop_map(|(tones, duration, lead, dt)| Record { tones, duration, lead, dt })
}

/// A passage count: 0, the largest accepted, a whole number or any fraction in between.
fn passages() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), Just(MAX_PASSAGES), (0u32..20_000).prop_map(f64::from), 0.0..MAX_PASSAGES]
}

fn area() -> impl Strategy<Value = DinArea> {
    prop_oneof![Just(DinArea::Industrial), Just(DinArea::Commercial), Just(DinArea::Mixed), Just(DinArea::Residential), Just(DinArea::Special)]
}

/// (day, night, day in rest periods ≤ day, area).
fn counts() -> impl Strategy<Value = AssessmentInputs> {
    (passages(), passages(), 0.0..=1.0f64, area()).prop_map(|(day, night, rest, din_area)| AssessmentInputs { passages_day: day.min(MAX_PASSAGES), passages_night: night.min(MAX_PASSAGES), passages_day_rest: (rest * day).min(day), din_area, ..Default::default() })
}

fn value(a: &Assessment, key: &str) -> f64 {
    a.value(key).unwrap_or_else(|| panic!("metric {key} missing"))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: COUNT_CASES, ..ProptestConfig::default() })]

    /// KB_FTr of any passage counts: ≤ KB_FTi, 0 at or below
    /// the 0.1 floor, non-decreasing in the passages, and exactly KB_FTi·√(N/N_r) while the
    /// passages fit into the clock intervals one each.
    #[test]
    fn kb_ftr_is_bounded_by_the_cycle_maximum_and_grows_with_the_passages(inp in counts(), fti in prop_oneof![Just(0.1), 0.0..5.0f64], more in 0.0..100.0f64) {
        let day = kb_ftr(fti, inp.passages_day, DAY_S);
        let night = kb_ftr(fti, inp.passages_night, NIGHT_S);
        prop_assert!(night <= fti && day <= fti, "{day} {night} {fti}");
        if fti <= criteria::DIN_KB_FTI_FLOOR {
            prop_assert!(day == 0.0 && night == 0.0);
        }
        prop_assert!(kb_ftr(fti, inp.passages_night + more, NIGHT_S) >= night);
        prop_assert!(kb_ftr(fti, inp.passages_day + more, DAY_S) >= day);
        let n_r = NIGHT_S / criteria::DIN_CYCLE_S;
        if fti > criteria::DIN_KB_FTI_FLOOR && inp.passages_night <= n_r {
            prop_assert!((night - fti * (inp.passages_night / n_r).sqrt()).abs() <= 1e-15 * fti);
        }
        if fti > criteria::DIN_KB_FTI_FLOOR && inp.passages_night >= n_r {
            prop_assert_eq!(night, fti);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: RECORD_CASES, ..ProptestConfig::default() })]

    /// Every metric of any record and any passage counts obeys its definition.
    #[test]
    fn every_metric_obeys_its_definition(rec in record(), inp in counts()) {
        let h = rec.history();
        let a = assess(&h, &inp).map_err(TestCaseError::fail)?;
        let (v, dt) = (&h.velocity_m_per_s, h.dt());
        // PPV: ≥ every |v| sample and equal to one of them.
        let ppv = value(&a, "ppv_mm_per_s");
        prop_assert!(v.iter().all(|x| x.abs() * 1e3 <= ppv));
        prop_assert!(v.iter().any(|x| x.abs() * 1e3 == ppv));
        // L_V: the maximum of the 1 s running RMS velocity, above every point of it and below the PPV.
        let lv = value(&a, "fta_lv_max_vdb");
        let v_rms = linear_running_rms(v, dt, 1.0);
        prop_assert!((lv - 20.0 * (max_of(&v_rms) / VDB_REFERENCE_M_PER_S).log10()).abs() < 1e-9);
        prop_assert!(a.curves.velocity_rms_1s_m_per_s.iter().all(|x| 20.0 * (x / VDB_REFERENCE_M_PER_S).log10() <= lv + 1e-9));
        prop_assert!(lv <= 20.0 * (ppv * 1e-3 / VDB_REFERENCE_M_PER_S).log10() + 1e-9);
        // MTVV: the maximum of the Wm-weighted 1 s running RMS, ≥ it everywhere.
        let mtvv = value(&a, "iso2631_mtvv_m_per_s2");
        // (The assessment weights Wm and Wb through one complex inverse FFT, `weighted` through a
        // real one: equal but for rounding, 1e-15 of the peak.)
        let wm_rms = linear_running_rms(&weighted(v, dt, Weighting::Wm), dt, 1.0);
        let tol = 1e-13 * mtvv;
        prop_assert!(wm_rms.iter().all(|x| *x <= mtvv + tol) && (max_of(&wm_rms) - mtvv).abs() <= tol, "{} against {mtvv}", max_of(&wm_rms));
        prop_assert!(a.curves.wm_rms_1s_m_per_s2.iter().all(|x| *x <= mtvv));
        // VDV over a period: (N · VDV⁴)^¼.
        let vdv = value(&a, "bs6472_vdv_passage_m_per_s175");
        for (key, n) in [("bs6472_vdv_day_m_per_s175", inp.passages_day), ("bs6472_vdv_night_m_per_s175", inp.passages_night)] {
            let total = value(&a, key);
            prop_assert!((total - (n * vdv.powi(4)).powf(0.25)).abs() <= 1e-12 * total.max(1e-300), "{key}");
        }
        // KB_Fmax ≥ every KB_F point; KB_FTr ≤ KB_Fmax (× the surcharge's bound by day).
        let fmax = value(&a, "din4150_kb_fmax");
        prop_assert!(a.curves.kb_f_mm_per_s.iter().all(|x| *x <= fmax));
        prop_assert!(value(&a, "din4150_kb_ftr_night") <= fmax);
        prop_assert!(value(&a, "din4150_kb_ftr_day") <= fmax * (1.0 + 1e-15));
        // The PPV frequency is the zero-crossing one where the peak has crossings on both sides.
        if let Some(f) = peak_frequency(v, dt) {
            prop_assert_eq!(a.ppv_frequency_hz, f);
        }
    }

    /// Moving the time origin (leading quiet) changes no metric: KB_FTr counts one clock interval
    /// per passage, not cycles from the record's start.
    #[test]
    fn no_metric_depends_on_the_time_origin(rec in record(), shift in 0.5..30.0f64, inp in counts()) {
        let a = assess(&rec.history(), &inp).map_err(TestCaseError::fail)?;
        let b = assess(&Record { lead: rec.lead + shift, ..rec.clone() }.history(), &inp).map_err(TestCaseError::fail)?;
        // FTA's dominant band comes from a DFT whose grid follows the record's length, so a near
        // tie between two bands may go either way: L_A and the verdicts are compared only when
        // both records name the same band.
        let same_band = a.dominant_frequency_hz == b.dominant_frequency_hz;
        for (m, n) in a.metrics.iter().zip(&b.metrics).filter(|(m, _)| same_band || m.key != "fta_ground_borne_noise_dba") {
            let tolerance = if m.unit.contains("dB") { 1e-9 } else { 1e-9 * m.value.abs() + 1e-300 };
            prop_assert!((m.value - n.value).abs() <= tolerance, "{}: {} vs {}", m.key, m.value, n.value);
        }
        prop_assert!((a.ppv_frequency_hz / b.ppv_frequency_hz - 1.0).abs() < 1e-12, "{} vs {}", a.ppv_frequency_hz, b.ppv_frequency_hz);
        if same_band {
            prop_assert_eq!(a.criteria.iter().map(|c| c.met).collect::<Vec<_>>(), b.criteria.iter().map(|c| c.met).collect::<Vec<_>>());
        }
    }

    /// A single tone burst: the PPV frequency is the tone's, and the L_V and the MTVV of a 4 s flat
    /// top are the same running RMS apart from Wm's gain |Wm(f)|·2πf.
    #[test]
    fn a_tone_burst_has_its_frequency_and_consistent_lv_and_mtvv(f in 2.0..80.0f64, lg in -6.0..-3.0f64, ph in 0.0..(2.0 * PI)) {
        let (dt, amp) = (1e-3, 10f64.powf(lg));
        let n = 8000;
        let v: Vec<f64> = (0..n).map(|i| {
            let t = i as f64 * dt;
            let ramp = if t < 2.0 { (PI * t / 4.0).sin().powi(2) } else if t > 6.0 { (PI * (8.0 - t) / 4.0).sin().powi(2) } else { 1.0 };
            amp * ramp * (2.0 * PI * f * t + ph).sin()
        }).collect();
        let h = TimeHistory { t_s: (0..n).map(|i| i as f64 * dt).collect(), velocity_m_per_s: v.clone(), quasi_static_m_per_s: vec![0.0; n], dynamic_m_per_s: v.clone(), ..Default::default() };
        let a = assess(&h, &AssessmentInputs::default()).map_err(TestCaseError::fail)?;
        // (The cubic placing of the crossings: ≤ 6e-5 up to 80 Hz at 1 kHz.)
        prop_assert!((a.ppv_frequency_hz / f - 1.0).abs() < 1e-4, "{} vs {f}", a.ppv_frequency_hz);
        let v_rms = 10f64.powf(value(&a, "fta_lv_max_vdb") / 20.0) * VDB_REFERENCE_M_PER_S;
        let from_mtvv = value(&a, "iso2631_mtvv_m_per_s2") / (Weighting::Wm.magnitude(f) * 2.0 * PI * f);
        // (2.1e-4 at 2 Hz, where the ramps reach into the 1 s windows.)
        prop_assert!((from_mtvv / v_rms - 1.0).abs() < 5e-4, "{from_mtvv} vs {v_rms}");
    }
}
