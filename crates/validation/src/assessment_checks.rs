//! Checks of the assessment (src/assessment/): the weightings against the standards' printed tables,
//! the KB meter against DIN 45669-1's printed indications, running RMS / MTVV / VDV / the PPV
//! frequency / KB_FTr against closed forms, the metrics of one synthetic record against
//! phonometry, and the criteria tables against the documents.

use super::{sig, Check, Context, Needs, Outcome, Stage};
use crate::assessment::criteria;
use crate::assessment::running::{exponential_running_rms, linear_running_rms, max_of, vdv};
use crate::assessment::weighting::{kb_band_limitation, weighted, Weighting};
use crate::assessment::{assess, peak_frequency, DAY_S, NIGHT_S, VDB_REFERENCE_M_PER_S};
use crate::ground::TimeHistory;
use crate::scenario::AssessmentInputs;
use std::f64::consts::PI;

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "assessment-weightings",
        stage: Stage::Assessment,
        title: "Wb, Wm and KB against the standards' tables at the one-third-octave centres",
        reference: "printed tables (src/validation/assessment_reference.json `tables`, each with its source): Wb against ISO 8041-1:2017 Annex B Table B.1 and Wm against Table B.9 (0.1–400 Hz, four significant figures), Wm against ISO 2631-2:2003 Table A.1 (five bands, three figures), the KB weighting factor against E DIN 45672-3:2023-02 Table 2 (4–80 Hz, 0.1 dB); each also through the digital path (velocity → spectral derivative → weighting) on a sine. BS 6472-1:2008 Table C.1 (Wb with band limiting) was located in copies of the standard but its values were not retrieved: Table B.1 tabulates the same Wb",
        tolerance: "half a unit of the last printed digit (the tables' rounding) at every band; digital path: gain within 1e-3 of |H(f)|·(2πf) at 2–100 Hz",
        needs: Needs::Nothing,
        run: weightings,
    },
    Check {
        id: "assessment-kb-meter",
        stage: Stage::Assessment,
        title: "KB_F and KB_Fmax of a 1 mm/s sine against DIN 45669-1 Table 9",
        reference: "DIN 45669-1:2010-09 Table 9 (1, 5.6, 31.5, 80, 315 Hz) and §6.2.3.12 (16 Hz): the time mean of KB_F(t) and its maximum for a steady 1 mm/s sine, printed to three decimals (as transcribed by the phonometry repository; src/validation/assessment_reference.json); KB_FTm of a steady sine is its KB_Fmax. Through crossvib's chain: KB weighting by FFT, 0.125 s exponential running RMS, at 5 kHz after a 4 s sin² ramp",
        tolerance: "|Δ| ≤ 0.0007 (the print's ±0.0005 and the 5.6 Hz KB_Fmax, which the steady-state closed form puts at 0.5274 against the printed 0.528)",
        needs: Needs::Nothing,
        run: kb_meter,
    },
    Check {
        id: "assessment-closed-forms",
        stage: Stage::Assessment,
        title: "Running RMS, MTVV and VDV of sine bursts",
        reference: "closed forms: linear running RMS of a sine a/√2; exponential (τ = 0.125 s) of a switched-on sine √(½(1 − e^{−t/τ}) − ½(cos Ωt + Ωτ sin Ωt − e^{−t/τ})/(1 + Ω²τ²)); VDV of a sine a(3T/8)^¼; MTVV of a Wm-weighted 8 Hz burst |Wm|·2πf·A/√2",
        tolerance: "linear RMS and VDV < 1e-9 relative; exponential < 1e-5 of the amplitude (Δt = 0.1 ms); MTVV < 1e-5 relative",
        needs: Needs::Nothing,
        run: closed_forms,
    },
    Check {
        id: "assessment-din-rules",
        stage: Stage::Assessment,
        title: "PPV frequency and KB_FTr against their definitions",
        reference: "PPV frequency (DIN 45669-1:2010 Annex D a): the zero crossings around the peak are half a period apart): a 12.5 Hz tone burst under a Gaussian envelope (crossings at k/(2f) exactly) and a two-tone sum (8 Hz + 0.4 × 21 Hz) whose crossings around the peak are found by bisection on the analytic signal. KB_FTr (DIN 4150-2:1999 §6.5 with E DIN 4150-2:2023-08 §6.5.3.2's one 30 s clock interval per passage): the synthetic record shifted by 0–29 s of leading quiet, and the issue's 2000 day / 1000 night passages",
        tolerance: "tone burst within 1e-8, two tones within 1e-6 of the exact frequency (the crossings placed on a cubic through four 1024 Hz samples: 1.4e-9 and 5.6e-7); KB_FTr unchanged by the shift within 1e-12 relative; KB_FTr = KB_Fmax·√(N·30 s/T_r) to 1e-14; KB_FTr ≤ KB_Fmax when the passages fill every clock interval they may use (equal to KB_Fmax·√(filled/N_r))",
        needs: Needs::Nothing,
        run: din_rules,
    },
    Check {
        id: "assessment-phonometry",
        stage: Stage::Assessment,
        title: "Metrics of a synthetic record against phonometry",
        reference: "phonometry 3.3.0 (PyPI) on the same record: `running_rms` (FTA 1 s), `apply_weighting` + `mtvv` (Wm), `apply_weighting` + `vibration_dose_value` (Wb), exponential `running_rms` τ = 0.125 s of KB; numbers and inputs in crates/validation/src/assessment_reference.json, from scripts/assessment_reference.py",
        tolerance: "FTA L_V,max within 1e-6 dB, the others within 1e-10 relative (the issue's bounds are 0.5 dB and 5 %; both sides apply the same analogue definitions by FFT to the same samples, so only rounding separates them)",
        needs: Needs::Nothing,
        run: phonometry,
    },
    Check {
        id: "assessment-criteria",
        stage: Stage::Assessment,
        title: "Criteria tables against located copies",
        reference: "every limit of assessment::criteria::limits() against the value found in a located copy of its table, recorded once with document, table, row and where the copy is in crates/validation/src/criteria_sources.json: DIN 4150-2:1999 Table 1, Formula (3), the 30 s cycle and §6.5.3.5 and DIN 4150-3:1999 Tables 1 and 3 as transcribed in the phonometry repository; FTA Table 6-3's frequent and infrequent columns as reprinted (1995 table) in project reports. Limits without a located copy must carry `confirmed: false` and a reason",
        tolerance: "equal (|Δ| ≤ 1e-12 of the value); a confirmed limit without a located value, a located value without a limit, or an unconfirmed limit without a reason fails",
        needs: Needs::Nothing,
        run: criteria_tables,
    },
];

/// The synthetic record of scripts/assessment_reference.py: four tones under a sin² envelope plus
/// a Gaussian-modulated 40 Hz burst, 8 s at 1 kHz.
pub fn synthetic_record() -> TimeHistory {
    const TONES: [(f64, f64, f64); 4] = [(4.0, 2e-5, 0.3), (12.5, 1e-4, 1.1), (31.5, 2e-4, 2.0), (63.0, 8e-5, 0.7)];
    let (dt, t_end) = (1e-3, 8.0);
    let n = (t_end / dt) as usize;
    let t_s: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    let v: Vec<f64> = t_s
        .iter()
        .map(|&t| {
            let w = (PI * t / t_end).sin().powi(2);
            let tones: f64 = TONES.iter().map(|(f, a, ph)| a * (2.0 * PI * f * t + ph).sin()).sum();
            let burst = 3e-4 * (-((t - 3.0) / 0.15f64).powi(2)).exp() * (2.0 * PI * 40.0 * t).sin();
            w * tones + burst
        })
        .collect();
    TimeHistory { t_s, velocity_m_per_s: v.clone(), quasi_static_m_per_s: vec![0.0; n], dynamic_m_per_s: v, ..Default::default() }
}

fn reference() -> Result<serde_json::Value, String> {
    serde_json::from_str(include_str!("assessment_reference.json")).map_err(|e| format!("assessment_reference.json: {e}"))
}

/// The steady gain of the digital path at f: weighted tapered sine, RMS over whole periods × √2.
fn digital_gain(w: Weighting, f: f64) -> f64 {
    let (dt, t_end) = (1e-3, 16.0);
    let n = (t_end / dt) as usize;
    let v: Vec<f64> = (0..n).map(|i| i as f64 * dt).map(|t| (PI * t / t_end).sin().powi(2) * (2.0 * PI * f * t).sin()).collect();
    let y = weighted(&v, dt, w);
    // 2 s around the envelope's top; whole periods of f.
    let periods = (2.0 * f).floor().max(1.0);
    let len = (periods / f / dt).round() as usize;
    let start = n / 2 - len / 2;
    let rms = (y[start..start + len].iter().map(|x| x * x).sum::<f64>() / len as f64).sqrt();
    // The envelope sin²(πt/T) averaged over the window: close to 1 (≤ 1.6e-2 low), taken out exactly.
    let env = (start..start + len).map(|i| (PI * i as f64 * dt / t_end).sin().powi(4)).sum::<f64>() / len as f64;
    rms * 2f64.sqrt() / env.sqrt()
}

/// `[[x, value], ...]` of a reference table.
fn pairs(v: &serde_json::Value, key: &str) -> Result<Vec<(f64, f64)>, String> {
    v[key]
        .as_array()
        .ok_or(format!("{key} missing"))?
        .iter()
        .map(|p| match (p[0].as_f64(), p[1].as_f64()) {
            (Some(x), Some(y)) => Ok((x, y)),
            _ => Err(format!("{key}: not a pair of numbers")),
        })
        .collect()
}

/// Deviation of `got` from `printed` in units of the last of `digits` significant figures.
fn last_digit_units(got: f64, printed: f64, digits: i32) -> f64 {
    (got - printed).abs() / 10f64.powi(printed.abs().log10().floor() as i32 - (digits - 1))
}

fn weightings(_: &Context) -> Result<Outcome, String> {
    let r = reference()?;
    let t = &r["tables"];
    let centre = |n: f64| 10f64.powf(n / 10.0);
    let mut out = Outcome::new(String::new(), true);
    let mut parts = Vec::new();
    let mut ok = true;
    // (table, weighting, key, significant figures).
    let iso = [("iso8041_1_annex_b", Weighting::Wb, "Wb", "ISO 8041-1 Table B.1"), ("iso8041_1_annex_b", Weighting::Wm, "Wm", "ISO 8041-1 Table B.9"), ("iso2631_2_table_a1_wm", Weighting::Wm, "Wm", "ISO 2631-2 Table A.1")];
    for (table, w, key, name) in iso {
        let digits = t[table]["digits"].as_i64().ok_or(format!("{table}.digits missing"))? as i32;
        let rows = pairs(&t[table], key)?;
        let (mut worst, mut at, mut worst_rel) = (0.0f64, 0.0, 0.0f64);
        for &(n, printed) in &rows {
            let got = w.magnitude(centre(n));
            let units = last_digit_units(got, printed, digits);
            worst_rel = worst_rel.max((got / printed - 1.0).abs());
            if units > worst {
                (worst, at) = (units, centre(n));
            }
        }
        ok &= worst <= 0.5 + 1e-9;
        parts.push(format!("{key} vs {name}: {} bands, max {} of a last digit ({} relative, at {} Hz)", rows.len(), sig(worst, 2), sig(worst_rel, 2), sig(at, 3)));
        out = out.detail(format!("{key} vs {name}: {}", t[table]["source"].as_str().unwrap_or("?")));
    }
    // KB: the weighting factor alone (H_KB over the band limitation), in dB, against Table 2.
    let table = &t["e_din45672_3_table2_kb_db"];
    let mut kb_worst = 0.0f64;
    for (f, printed) in pairs(table, "bands")? {
        let got = 20.0 * (Weighting::Kb.magnitude(f) / kb_band_limitation(f).norm()).log10();
        kb_worst = kb_worst.max((got - printed).abs());
    }
    ok &= kb_worst <= 0.05 + 1e-9;
    parts.push(format!("KB factor vs E DIN 45672-3 Table 2: max {} dB (printed to 0.1 dB)", sig(kb_worst, 2)));
    out = out.detail(format!("KB vs E DIN 45672-3 Table 2: {}", table["source"].as_str().unwrap_or("?")));
    let centres: Vec<f64> = (0..=20).map(|k| centre(k as f64)).collect();
    let mut worst_digital = 0.0f64;
    for w in [Weighting::Wm, Weighting::Wb, Weighting::Kb] {
        for &f in centres.iter().filter(|f| **f > 1.9) {
            let analogue = w.magnitude(f) * if w.on_acceleration() { 2.0 * PI * f } else { 1.0 };
            worst_digital = worst_digital.max((digital_gain(w, f) / analogue - 1.0).abs());
        }
    }
    ok &= worst_digital < 1e-3;
    parts.push(format!("digital path: max {}", sig(worst_digital, 2)));
    for &f in centres.iter().step_by(2) {
        out = out.detail(format!("{} Hz: |Wm| = {}, |Wb| = {}, |KB| = {}", sig(f, 3), sig(Weighting::Wm.magnitude(f), 4), sig(Weighting::Wb.magnitude(f), 4), sig(Weighting::Kb.magnitude(f), 4)));
    }
    out.value = parts.join("; ");
    out.pass = ok;
    Ok(out)
}

/// KB_F(t) [-] of a 1 mm/s sine at f, ramped in over 4 s (sin²), 5 kHz, 18 s; the time mean and
/// the maximum of KB_F over the steady 10 s from 8 s (whole ripple periods at the test frequencies).
pub fn kb_meter_indications(f: f64) -> (f64, f64) {
    let (dt, n) = (2e-4, 90_000);
    let v: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            1e-3 * (PI * t.min(4.0) / 8.0).sin().powi(2) * (2.0 * PI * f * t).sin()
        })
        .collect();
    let kb: Vec<f64> = weighted(&v, dt, Weighting::Kb).iter().map(|x| x * 1e3).collect();
    let kb_f = exponential_running_rms(&kb, dt, 0.125);
    let steady = &kb_f[40_000..90_000];
    (steady.iter().sum::<f64>() / steady.len() as f64, max_of(steady))
}

fn kb_meter(_: &Context) -> Result<Outcome, String> {
    let r = reference()?;
    let table = &r["tables"]["din45669_1_table9"];
    let rows = table["rows"].as_array().ok_or("din45669_1_table9.rows missing")?;
    let mut out = Outcome::new(String::new(), true).detail(table["source"].as_str().unwrap_or("?").to_string());
    let mut worst = 0.0f64;
    for row in rows {
        let num = |i: usize| row[i].as_f64().ok_or("din45669_1_table9: not a number".to_string());
        let (f, want_f, want_max) = (num(0)?, num(1)?, num(2)?);
        let (got_f, got_max) = kb_meter_indications(f);
        worst = worst.max((got_f - want_f).abs()).max((got_max - want_max).abs());
        out = out.detail(format!("{} Hz: KB_F {} (printed {}), KB_Fmax {} (printed {})", sig(f, 3), sig(got_f, 4), want_f, sig(got_max, 4), want_max));
    }
    out.value = format!("{} frequencies, max |Δ| = {}", rows.len(), sig(worst, 2));
    out.pass = worst <= 7e-4;
    Ok(out)
}

fn closed_forms(_: &Context) -> Result<Outcome, String> {
    let sine = |a: f64, f: f64, t: f64, dt: f64| -> Vec<f64> { (0..(t / dt).round() as usize).map(|i| a * (2.0 * PI * f * i as f64 * dt).sin()).collect() };
    // Linear running RMS, τ = 1 s, of an 8 Hz sine of amplitude 2.
    let (a, dt) = (2.0, 1e-3);
    let r = linear_running_rms(&sine(a, 8.0, 3.0, dt), dt, 1.0);
    let lin = r[1000..].iter().map(|v| (v / (a / 2f64.sqrt()) - 1.0).abs()).fold(0.0, f64::max);
    // Exponential, τ = 0.125 s, of a switched-on 5 Hz sine.
    let (a2, f2, tau, dt2) = (1.5, 5.0, 0.125, 1e-4);
    let r = exponential_running_rms(&sine(a2, f2, 1.0, dt2), dt2, tau);
    let om = 4.0 * PI * f2;
    let exp_err = r
        .iter()
        .enumerate()
        .skip(100)
        .map(|(i, v)| {
            let t = (i as f64 + 0.5) * dt2;
            let e = (-t / tau).exp();
            let ms = 0.5 * (1.0 - e) - 0.5 * ((om * t).cos() + om * tau * (om * t).sin() - e) / (1.0 + (om * tau).powi(2));
            (v / a2 - ms.sqrt()).abs()
        })
        .fold(0.0, f64::max);
    // VDV of a 10 Hz sine of 0.3 m/s² over 4 s.
    let (a3, t3) = (0.3, 4.0);
    let vdv_got = vdv(&sine(a3, 10.0, t3, 1e-3), 1e-3);
    let vdv_want = a3 * (3.0 * t3 / 8.0).powf(0.25);
    let vdv_err = (vdv_got / vdv_want - 1.0).abs();
    // MTVV of a Wm-weighted velocity burst: 8 Hz, 1 mm/s, flat for 4 s between 2 s cosine ramps.
    let (f4, a4, dt4) = (8.0, 1e-3, 1e-3);
    let v: Vec<f64> = (0..8000)
        .map(|i| {
            let t = i as f64 * dt4;
            let ramp = if t < 2.0 { (PI * t / 4.0).sin().powi(2) } else if t > 6.0 { (PI * (8.0 - t) / 4.0).sin().powi(2) } else { 1.0 };
            a4 * ramp * (2.0 * PI * f4 * t).sin()
        })
        .collect();
    let mtvv = max_of(&linear_running_rms(&weighted(&v, dt4, Weighting::Wm), dt4, 1.0));
    let mtvv_want = Weighting::Wm.magnitude(f4) * 2.0 * PI * f4 * a4 / 2f64.sqrt();
    let mtvv_err = (mtvv / mtvv_want - 1.0).abs();
    Ok(Outcome::new(
        format!(
            "linear RMS {}, exponential {} (of a), VDV {} ({} vs {} m/s^1.75), MTVV {} ({} vs {} m/s²)",
            sig(lin, 2),
            sig(exp_err, 2),
            sig(vdv_err, 2),
            sig(vdv_got, 6),
            sig(vdv_want, 6),
            sig(mtvv_err, 2),
            sig(mtvv, 5),
            sig(mtvv_want, 5)
        ),
        lin < 1e-9 && exp_err < 1e-5 && vdv_err < 1e-9 && mtvv_err < 1e-5,
    ))
}

/// The zero of `g` between `a` < `b` (opposite signs) by bisection.
fn bisect(g: &dyn Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let positive_at_a = g(a) > 0.0;
    crate::roots::bisect(a, b, 0.0, |m| (g(m) > 0.0) == positive_at_a)
}

/// (crossvib's PPV frequency, the exact one) of envelope · g sampled at `dt` over `t_end`: the
/// exact one from g's zeros around the largest sample, by bisection on g (the envelope is > 0).
fn ppv_frequency_case(g: &dyn Fn(f64) -> f64, envelope: &dyn Fn(f64) -> f64, dt: f64, t_end: f64) -> Result<(f64, f64), String> {
    let n = (t_end / dt) as usize;
    let v: Vec<f64> = (0..n).map(|i| i as f64 * dt).map(|t| envelope(t) * g(t)).collect();
    let got = peak_frequency(&v, dt).ok_or("no zero crossing around the peak")?;
    let k = (0..n).fold(0, |b, i| if v[i].abs() > v[b].abs() { i } else { b });
    let tk = k as f64 * dt;
    let sign = g(tk) > 0.0;
    let step = dt / 8.0;
    let side = |dir: f64| -> Result<f64, String> {
        let mut t = tk;
        for _ in 0..(1.0 / step) as usize {
            let next = t + dir * step;
            if (g(next) > 0.0) != sign {
                return Ok(bisect(g, t.min(next), t.max(next)));
            }
            t = next;
        }
        Err("no zero of g within 1 s of the peak".into())
    };
    Ok((got, 0.5 / (side(1.0)? - side(-1.0)?)))
}

fn din_rules(_: &Context) -> Result<Outcome, String> {
    let dt = 1.0 / 1024.0;
    let burst = ppv_frequency_case(&|t| (2.0 * PI * 12.5 * t + 0.3).sin(), &|t| (-((t - 1.0) / 0.3f64).powi(2)).exp(), dt, 2.0)?;
    let two = ppv_frequency_case(&|t| (2.0 * PI * 8.0 * t + 0.2).sin() + 0.4 * (2.0 * PI * 21.0 * t + 1.0).sin(), &|t| (-((t - 2.0) / 0.7f64).powi(2)).exp(), dt, 4.0)?;
    let burst_err = (burst.0 / 12.5 - 1.0).abs().max((burst.1 / 12.5 - 1.0).abs());
    let two_err = (two.0 / two.1 - 1.0).abs();
    // KB_FTr with the record shifted by leading quiet: the cycles no longer start with the record.
    let inputs = AssessmentInputs::default();
    let base = synthetic_record();
    let ftr = |h: &TimeHistory, inp: &AssessmentInputs| -> Result<(f64, f64, f64), String> {
        let a = assess(h, inp)?;
        let get = |k: &str| a.value(k).ok_or(format!("metric {k} missing"));
        Ok((get("din4150_kb_ftr_day")?, get("din4150_kb_ftr_night")?, get("din4150_kb_fmax")?))
    };
    let (day0, night0, fmax0) = ftr(&base, &inputs)?;
    let mut shift_err = 0.0f64;
    for shift_s in [3.7, 11.1, 22.5, 29.4] {
        let lead = (shift_s / 1e-3) as usize;
        let mut v = vec![0.0; lead];
        v.extend_from_slice(&base.velocity_m_per_s);
        let n = v.len();
        let h = TimeHistory { t_s: (0..n).map(|i| i as f64 * 1e-3).collect(), velocity_m_per_s: v.clone(), quasi_static_m_per_s: vec![0.0; n], dynamic_m_per_s: v, ..Default::default() };
        let (day, night, _) = ftr(&h, &inputs)?;
        shift_err = shift_err.max((day / day0 - 1.0).abs()).max((night / night0 - 1.0).abs());
    }
    // The case: 2000 passages by day and 1000 by night fill every clock interval they may
    // use: the night's 960 and the day's 1920 (railways: no rest-period weighting).
    let busy = AssessmentInputs { passages_day: 2000.0, passages_night: 1000.0, ..Default::default() };
    let (day_b, night_b, fmax_b) = ftr(&base, &busy)?;
    let full_ok = day_b <= fmax_b && night_b <= fmax_b && (day_b / fmax_b - 1.0).abs() < 1e-15 && (night_b / fmax_b - 1.0).abs() < 1e-15;
    let closed = (day0 / (fmax0 * (100.0 * 30.0 / DAY_S).sqrt()) - 1.0).abs().max((night0 / (fmax0 * (20.0 * 30.0 / NIGHT_S).sqrt()) - 1.0).abs());
    Ok(Outcome::new(
        format!(
            "PPV frequency: tone burst {} Hz (exact 12.5, {}), two tones {} Hz (bisection {}, {}); KB_FTr shifted by 3.7–29.4 s: max {} relative; 100 / 20 passages against KB_Fmax·√(N·30 s/T_r): {}; 2000 / 1000 passages: KB_FTr day {} and night {} = KB_Fmax {} mm/s",
            sig(burst.0, 7),
            sig(burst_err, 2),
            sig(two.0, 7),
            sig(two.1, 7),
            sig(two_err, 2),
            sig(shift_err, 2),
            sig(closed, 2),
            sig(day_b, 6),
            sig(night_b, 6),
            sig(fmax_b, 6)
        ),
        burst_err < 1e-8 && two_err < 1e-6 && shift_err < 1e-12 && closed < 1e-14 && full_ok,
    ))
}

fn phonometry(_: &Context) -> Result<Outcome, String> {
    let r = reference()?;
    let version = r["version"].as_str().unwrap_or("?").to_string();
    let a = assess(&synthetic_record(), &AssessmentInputs::default())?;
    let get = |k: &str| a.value(k).ok_or(format!("metric {k} missing"));
    let want = |k: &str| r[k].as_f64().ok_or(format!("{k} missing in the reference"));
    let fta = get("fta_lv_max_vdb")? - want("fta_lv_max_vdb")?;
    let mut out = Outcome::new(String::new(), true);
    let mut worst = 0.0f64;
    let mut parts = vec![format!("FTA L_V,max {} dB", super::signed(fta, 2))];
    for k in ["iso2631_mtvv_m_per_s2", "bs6472_vdv_passage_m_per_s175", "din4150_kb_fmax", "ppv_mm_per_s"] {
        let (g, w) = (get(k)?, want(k)?);
        let rel = g / w - 1.0;
        worst = worst.max(rel.abs());
        parts.push(format!("{k} {}", super::signed(rel * 100.0, 2) + " %"));
        out = out.detail(format!("{k}: crossvib {} vs phonometry {version} {}", sig(g, 6), sig(w, 6)));
    }
    out = out.detail(format!("fta_lv_max_vdb: crossvib {} vs {} VdB (re {VDB_REFERENCE_M_PER_S} m/s)", sig(get("fta_lv_max_vdb")?, 6), sig(want("fta_lv_max_vdb")?, 6)));
    out.value = parts.join(", ");
    out.pass = fta.abs() < 1e-6 && worst < 1e-10;
    Ok(out)
}

/// One row of a located copy: its document, table and row, where the copy is, and the values
/// found there by limit key.
struct LocatedRow {
    document: String,
    table: String,
    row: String,
    copy: String,
    values: Vec<(String, f64)>,
}

/// crates/validation/src/criteria_sources.json: the located rows and the reasons for what was not located
/// (key patterns: segments of a key, `*` for any one segment).
struct Located {
    rows: Vec<LocatedRow>,
    not_located: Vec<(String, String)>,
}

fn located() -> Result<Located, String> {
    let v: serde_json::Value = serde_json::from_str(include_str!("criteria_sources.json")).map_err(|e| format!("criteria_sources.json: {e}"))?;
    let text = |x: &serde_json::Value, k: &str| x[k].as_str().map(str::to_string).ok_or(format!("criteria_sources.json: `{k}` missing"));
    let copies = &v["copies"];
    let mut rows = Vec::new();
    for g in v["located"].as_array().ok_or("criteria_sources.json: `located` missing")? {
        let id = text(g, "copy")?;
        let c = &copies[&id];
        let place = match (c["repo"].as_str(), c["url"].as_str()) {
            (Some(repo), _) => format!("{repo} {} @ {}", text(c, "path")?, text(c, "commit")?),
            (None, Some(url)) => url.to_string(),
            _ => return Err(format!("criteria_sources.json: copy `{id}` has no repo or url")),
        };
        let values = g["values"].as_object().ok_or("criteria_sources.json: `values` missing")?;
        let values = values.iter().map(|(k, x)| x.as_f64().map(|x| (k.clone(), x)).ok_or(format!("criteria_sources.json: {k} is not a number"))).collect::<Result<_, _>>()?;
        rows.push(LocatedRow { document: text(g, "document")?, table: text(g, "table")?, row: text(g, "row")?, copy: place, values });
    }
    let not_located = v["not_located"].as_array().ok_or("criteria_sources.json: `not_located` missing")?.iter().map(|n| Ok((text(n, "keys")?, text(n, "reason")?))).collect::<Result<_, String>>()?;
    Ok(Located { rows, not_located })
}

/// Whether `key` falls under the pattern (its leading segments, `*` matching any one).
fn key_matches(pattern: &str, key: &str) -> bool {
    let k: Vec<&str> = key.split('/').collect();
    let p: Vec<&str> = pattern.split('/').collect();
    p.len() <= k.len() && p.iter().zip(&k).all(|(p, k)| *p == "*" || p == k)
}

/// The code's limits against the located values: (problems, number equal to a located value).
fn compare_limits(code: &[criteria::Limit], loc: &Located) -> (Vec<String>, usize) {
    let mut problems = Vec::new();
    let mut equal = 0;
    let found = |key: &str| loc.rows.iter().flat_map(|r| r.values.iter()).find(|(k, _)| k == key).map(|(_, v)| *v);
    for l in code {
        match (found(&l.key), l.source.confirmed) {
            (Some(v), true) if (l.value - v).abs() <= 1e-12 * v.abs() => equal += 1,
            (Some(v), _) if (l.value - v).abs() > 1e-12 * v.abs() => problems.push(format!("{}: the code has {}, the located copy {}", l.key, l.value, v)),
            (Some(_), false) => problems.push(format!("{}: equal to its located copy but marked not confirmed", l.key)),
            (None, true) => problems.push(format!("{}: marked confirmed without a located value", l.key)),
            (None, false) if !loc.not_located.iter().any(|(p, _)| key_matches(p, &l.key)) => problems.push(format!("{}: not confirmed and no reason recorded", l.key)),
            _ => {}
        }
    }
    for (k, _) in loc.rows.iter().flat_map(|r| r.values.iter()) {
        if !code.iter().any(|l| &l.key == k) {
            problems.push(format!("{k}: a located value the code does not use"));
        }
    }
    (problems, equal)
}

fn criteria_tables(_: &Context) -> Result<Outcome, String> {
    let loc = located()?;
    let code = criteria::limits();
    let (problems, equal) = compare_limits(&code, &loc);
    let flagged = code.iter().filter(|l| !l.source.confirmed).count();
    let mut out = Outcome::new(
        format!("{equal} of {} limits equal to their located copies; {flagged} not confirmed (reasons listed); {} problems", code.len(), problems.len()),
        problems.is_empty(),
    );
    for p in &problems {
        out = out.detail(format!("PROBLEM {p}"));
    }
    for r in &loc.rows {
        // In the code's order, each named by what follows document, table and row in its key.
        let mut values: Vec<&(String, f64)> = r.values.iter().collect();
        values.sort_by_key(|(k, _)| code.iter().position(|l| &l.key == k));
        let values: Vec<String> = values
            .iter()
            .map(|(k, v)| {
                let parts: Vec<&str> = k.split('/').collect();
                format!("{} = {}", if parts.len() > 3 { parts[3..].join("/") } else { parts[parts.len() - 1].to_string() }, sig(*v, 4))
            })
            .collect();
        out = out.detail(format!("confirmed: {}, {}, {}: {} — copy: {}", r.document, r.table, r.row, values.join(", "), r.copy));
    }
    for (p, why) in &loc.not_located {
        let n = code.iter().filter(|l| key_matches(p, &l.key)).count();
        out = out.detail(format!("not confirmed: {p} ({n} values): {why}"));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_criteria_check_fails_for_a_wrong_value_a_false_claim_or_a_missing_reason() {
        let loc = located().unwrap();
        let code = criteria::limits();
        assert_eq!(compare_limits(&code, &loc).0, Vec::<String>::new());
        // Every located value is used, and 48 of them are confirmed.
        assert_eq!(compare_limits(&code, &loc).1, 48);
        let key = "din_4150_2/table_1/row_4_residential/night/a_r";
        let with = |f: &dyn Fn(&mut criteria::Limit)| {
            let mut c = code.clone();
            f(c.iter_mut().find(|l| l.key == key).unwrap());
            compare_limits(&c, &loc).0
        };
        assert!(with(&|l| l.value = 0.06)[0].contains("the code has 0.06"));
        assert!(with(&|l| l.source.confirmed = false)[0].contains("marked not confirmed"));
        assert!(with(&|l| l.key = "din_4150_2/table_1/row_9/night/a_r".into()).iter().any(|p| p.contains("does not use")));
        let mut c = code.clone();
        c.iter_mut().find(|l| l.key.starts_with("bs_7385_2")).unwrap().source.confirmed = true;
        assert!(compare_limits(&c, &loc).0[0].contains("without a located value"));
        let bare = Located { rows: loc.rows, not_located: vec![] };
        assert!(compare_limits(&code, &bare).0.iter().any(|p| p.contains("no reason")));
        assert!(key_matches("fta_2018/table_6_3/*/occasional", "fta_2018/table_6_3/category_2/occasional/noise_dba"));
        assert!(!key_matches("fta_2018/table_6_3/*/occasional", "fta_2018/table_6_3/category_2/frequent/noise_dba"));
    }

    #[test]
    fn the_assessment_checks_pass() {
        for id in ["assessment-weightings", "assessment-kb-meter", "assessment-closed-forms", "assessment-din-rules", "assessment-phonometry", "assessment-criteria"] {
            let r = super::super::expect_pass(id);
            eprintln!("{id}: {}\n  {}", r.outcome.value, r.outcome.details.join("\n  "));
        }
    }
}
