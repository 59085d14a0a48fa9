//! Checks of plain-line random roughness (issue 25 items 1, 2, 5): a tone's band energy against the
//! closed path written out independently, and the ISO 3095 preset's plain line, crossing alone and
//! both (energies of incoherent parts add; the crossing alone is the run without roughness).

use super::{figure, line, sig, signed, Check, Context, Needs, Outcome, Stage};
use crate::ground::plain_line::{band_energies, energy_density, LineKernels};
use crate::ground::response::{contact_forces_of, vehicle_model, DynamicInput, GroundTransfer, TrainTransfer};
use crate::ground::transfer::FrequencySolution;
use crate::plots::{Axis, LineKind, Scale};
use crate::roughness::RoughnessOutput;
use crate::scenario::{Roughness, Scenario};
use crate::signal::energy_sum_db;
use num_complex::Complex64 as C;
use std::f64::consts::PI;

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "plain-line-tone-closed-path",
        stage: Stage::Ground,
        title: "Plain line: a pure-tone roughness's band energy is the closed path roughness × forces × transfer over the passage",
        reference: "E = r_rms² (ω²/c) Σ_rails ∫ |Σ_j Σ_s H_s(X + a_j) P_js|² dX, integrated directly over X ∈ [−400, 400] m (Δx = 5 cm) from the receiver's own inverse transforms H(X), with the stage's forces per unit roughness P (reference case, 44.5 Hz tone on both rails)",
        tolerance: "within 0.002 dB (the model uses Parseval over the β kernels instead of the X integral)",
        needs: Needs::Nothing,
        run: tone,
    },
    Check {
        id: "plain-line-iso3095-excess",
        stage: Stage::Ground,
        title: "Plain line with the ISO 3095 limit: the crossing alone is the run without roughness, both add in energy, the excess beside FTA's +10 dB",
        reference: "the reference preset's ground.total_db (the crossing alone); the energy sum of the crossing alone and the roughness's dynamic part (incoherent sources); FTA 2018 Table 6-11 (+10 dB within 100 ft of special trackwork)",
        tolerance: "crossing alone identical to the reference run; both within 1e-9 dB of the energy sum in every band",
        needs: Needs::Nothing,
        run: iso_excess,
    },
    Check {
        id: "plain-line-history-parseval",
        stage: Stage::Ground,
        title: "Plain line's time history: its band energies are the plain line's dynamic band energies (Parseval)",
        reference: "plain_line.plain_line_dynamic_db of the ISO 3095 preset (band energies E = T v_ref² 10^(L/10)) against 2∫_band |V(f)|² df of the FFT of ground.time_history.plain_line_m_per_s; the envelope's along-track power ∫h_b dX against the β kernels' K_11(0) + K_22(0)",
        tolerance: "within 0.05 dB in every band within 60 dB of the highest; the record's share of the line integral reported",
        needs: Needs::Nothing,
        run: history_parseval,
    },
    Check {
        id: "plain-line-both-energy",
        stage: Stage::Ground,
        title: "Crossing and plain line together: the record of both has the energy of the crossing's plus the plain line's (incoherent), in total and per band",
        reference: "∫(v_c + v_p)² dt against ∫v_c² dt + ∫v_p² dt (v_c the crossing alone's record, v_p the plain line's; independent signals), over 32 seeds of the plain line's phases; the band energies of the sum against the sum of the parts' band energies",
        tolerance: "the mean cross term within 3 standard errors of 0; band energies within 0.3 dB in the bands within 40 dB of the highest (seed average)",
        needs: Needs::Nothing,
        run: both_energy,
    },
    Check {
        id: "plain-line-history-determinism",
        stage: Stage::Ground,
        title: "Plain line's time history is deterministic: the same scenario gives the same record bit for bit, another seed other phases with the same band energies",
        reference: "two fresh chains on the ISO 3095 preset; the synthesis with seed + 1 on the same record",
        tolerance: "bit-identical; with the other seed band energies within 0.05 dB and a correlation coefficient below 0.2",
        needs: Needs::Nothing,
        run: determinism,
    },
    Check {
        id: "plain-line-metrics-excess",
        stage: Stage::Assessment,
        title: "Plain line's metrics: the crossing alone is the run without roughness, both is the assessment, and the crossing's excess per metric beside FTA's special-trackwork adjustment",
        reference: "the reference preset's assessment (crossing alone, bit for bit); the ISO 3095 preset's assessment (both); excess = both − plain line for levels, 20 log10(both / plain line) for amplitudes; FTA 2018 Table 6-11",
        tolerance: "identical values",
        needs: Needs::Nothing,
        run: metrics_excess,
    },
];

/// Band energy [m²/s] of a level [dB] over `tavg` [s] re `vref` [m/s].
fn band_energy_of(level_db: f64, tavg: f64, vref: f64) -> f64 {
    tavg * vref * vref * 10f64.powf(level_db / 10.0)
}

fn history_parseval(ctx: &Context) -> Result<Outcome, String> {
    use crate::signal::{band_energy, spectrum, Band};
    let r = ctx.preset("plain-line-iso3095")?;
    let (p, g) = (r.plain_line.as_ref().ok_or("no plain_line")?, r.ground.as_ref().ok_or("no ground")?);
    let h = g.time_history.as_ref().ok_or("no time history")?;
    let sp = spectrum(&h.plain_line_m_per_s, h.dt(), h.plain_line_m_per_s.len());
    let top = p.plain_line_dynamic_db.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (mut worst, mut at, mut n) = (0.0f64, 0.0, 0);
    let mut lines = Vec::new();
    for (&f, &l) in p.band_hz.iter().zip(&p.plain_line_dynamic_db) {
        if l < top - 60.0 {
            continue;
        }
        let got = band_energy(&sp, &Band::containing(f));
        let d = 10.0 * (got / band_energy_of(l, g.averaging_time_s, g.reference_m_per_s)).log10();
        n += 1;
        if d.abs() > worst {
            (worst, at) = (d.abs(), f);
        }
        lines.push((f, d));
    }
    let s = r.scenario.clone();
    let e = |e: crossvib::error::ChainError| e.to_string();
    let t = GroundTransfer::compute(&s).map_err(e)?;
    let kernels = LineKernels::compute(&t, &[0.0], s.receiver.side, 0.0);
    let power = crate::ground::plain_line_history::AlongTrackPower::compute(&t, &kernels, s.receiver.distance, 3000.0);
    let line_worst = (0..t.bands.len()).map(|b| (power.node_integral(b) / power.line_integral[b] - 1.0).abs()).fold(0.0f64, f64::max);
    let (fmin, imin) = p.in_record_fraction.iter().enumerate().fold((f64::INFINITY, 0), |a, (i, &f)| if f < a.0 { (f, i) } else { a });
    let pts: Vec<(f64, f64)> = lines.clone();
    let fig = figure(
        "Plain line's record against its band energies (ISO 3095 preset)",
        Axis::new("frequency [Hz]", "f_hz", Scale::Bands, (1.0, 250.0)),
        Axis::new("record − band level [dB]", "diff_db", Scale::Linear, (-0.1, 0.1)),
        vec![line(0, "record − bands", LineKind::Solid, pts)],
        &["record − bands"],
    );
    Ok(Outcome::new(format!("{} dB", sig(worst, 2)), worst < 0.05 && n > 10)
        .detail(format!("{n} bands within 60 dB of the highest; largest difference {} dB at {} Hz", sig(worst, 2), sig(at, 3)))
        .detail(format!("along-track power ∫h_b dX to 3 km against K_11(0) + K_22(0) of the β kernels: {} relative at most", sig(line_worst, 2)))
        .detail(format!("record's share of the line integral: {} % at least ({} Hz), the rest folded into the record", sig(100.0 * fmin, 3), sig(p.band_hz.get(imin).copied().unwrap_or(0.0), 3)))
        .figure(fig))
}

fn both_energy(ctx: &Context) -> Result<Outcome, String> {
    use crate::ground::history::energy;
    use crate::ground::plain_line_history::{add_to, Passage, SEED};
    use crate::signal::{band_energy, spectrum};
    const SEEDS: u64 = 32;
    let r = ctx.preset("plain-line-iso3095")?;
    let (p, g) = (r.plain_line.as_ref().ok_or("no plain_line")?, r.ground.as_ref().ok_or("no ground")?);
    let h = g.time_history.as_ref().ok_or("no time history")?;
    let (dt, s) = (h.dt(), &r.scenario);
    let crossing: Vec<f64> = h.quasi_static_m_per_s.iter().zip(&h.dynamic_m_per_s).map(|(a, b)| a + b).collect();
    let ec = energy(&crossing, dt);
    let shipped = 10.0 * (energy(&h.velocity_m_per_s, dt) / (ec + energy(&h.plain_line_m_per_s, dt))).log10();
    // The same record with other seeds: the cross term 2∫v_c v_p dt averages out.
    let energies: Vec<f64> = p.plain_line_dynamic_db.iter().map(|&l| if l <= -99.0 { 0.0 } else { band_energy_of(l, g.averaging_time_s, g.reference_m_per_s) }).collect();
    let e = |e: crossvib::error::ChainError| e.to_string();
    let t = GroundTransfer::compute(s).map_err(e)?;
    let tt = TrainTransfer::compute(&t, s).map_err(e)?;
    let passage = Passage { offsets: &tt.offsets, speed: s.speed, along_track: s.receiver.along_track };
    let kernels = LineKernels::compute(&t, &[0.0], s.receiver.side, 0.0);
    let sc = spectrum(&crossing, dt, crossing.len());
    let top = g.total_db.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let bands: Vec<usize> = (0..t.bands.len()).filter(|&i| g.total_db[i] > top - 40.0).collect();
    let (mut cross, mut cross2) = (0.0, 0.0);
    let mut band_ratio = vec![0.0; bands.len()];
    for k in 0..SEEDS {
        let mut other = h.clone();
        add_to(&mut other, &t, &kernels, passage, s.receiver.distance, &energies, SEED + k);
        let v = &other.plain_line_m_per_s;
        let ep = energy(v, dt);
        let c = 2.0 * crossing.iter().zip(v).map(|(a, b)| a * b).sum::<f64>() * dt / (ec + ep);
        (cross, cross2) = (cross + c / SEEDS as f64, cross2 + c * c / SEEDS as f64);
        let both: Vec<f64> = crossing.iter().zip(v).map(|(a, b)| a + b).collect();
        let (sb, sp) = (spectrum(&both, dt, both.len()), spectrum(v, dt, v.len()));
        for (q, &i) in bands.iter().enumerate() {
            let b = &t.bands[i];
            band_ratio[q] += band_energy(&sb, b) / (band_energy(&sc, b) + band_energy(&sp, b)) / SEEDS as f64;
        }
    }
    let sd = (cross2 - cross * cross).max(0.0).sqrt();
    let mean_db = 10.0 * (1.0 + cross).log10();
    let (worst, at) = band_ratio.iter().zip(&bands).map(|(r, &i)| ((10.0 * r.log10()).abs(), t.bands[i].centre)).fold((0.0f64, 0.0), |a, b| if b.0 > a.0 { b } else { a });
    // The mean of the independent cross terms lies within 3 standard errors of 0.
    let pass = cross.abs() < 3.0 * sd / (SEEDS as f64).sqrt() + 1e-6 && worst < 0.3;
    Ok(Outcome::new(format!("{} dB over {SEEDS} seeds, bands {} dB", sig(mean_db, 2), sig(worst, 2)), pass)
        .detail(format!("∫(v_c + v_p)² dt against ∫v_c² dt + ∫v_p² dt: {} dB for the shipped record (one draw), {} dB averaged over {SEEDS} seeds", sig(shipped, 2), sig(mean_db, 2)))
        .detail(format!("cross term 2∫v_c v_p dt / (E_c + E_p): mean {}, standard deviation {} per draw", sig(cross, 2), sig(sd, 2)))
        .detail(format!("band energies of the sum against the sum of the parts' (seed average, {} bands within 40 dB of the highest): {} dB at most, at {} Hz", bands.len(), sig(worst, 2), sig(at, 3))))
}

fn determinism(_: &Context) -> Result<Outcome, String> {
    use crate::ground::plain_line_history::{add_to, Passage, SEED};
    use crate::signal::{band_energy, spectrum};
    let s = crate::scenario::presets::find("plain-line-iso3095").ok_or("no preset plain-line-iso3095")?.scenario();
    let run = || crate::chain::Chain::default().run(&s, &mut |_| {}).map_err(|e| e.to_string());
    let (a, b) = (run()?, run()?);
    let history = |r: &crate::results::Results| r.ground.as_ref().and_then(|g| g.time_history.clone()).ok_or("no time history".to_string());
    let (ha, hb) = (history(&a)?, history(&b)?);
    let same = ha.plain_line_m_per_s.len() == hb.plain_line_m_per_s.len()
        && ha.plain_line_m_per_s.iter().zip(&hb.plain_line_m_per_s).all(|(x, y)| x.to_bits() == y.to_bits())
        && ha.velocity_m_per_s.iter().zip(&hb.velocity_m_per_s).all(|(x, y)| x.to_bits() == y.to_bits());
    // The same record with the next seed.
    let p = a.plain_line.as_ref().ok_or("no plain_line")?;
    let g = a.ground.as_ref().ok_or("no ground")?;
    let energies: Vec<f64> = p.plain_line_dynamic_db.iter().map(|&l| if l <= -99.0 { 0.0 } else { band_energy_of(l, g.averaging_time_s, g.reference_m_per_s) }).collect();
    let t = GroundTransfer::compute(&s).map_err(|e| e.to_string())?;
    let tt = TrainTransfer::compute(&t, &s).map_err(|e| e.to_string())?;
    let mut other = ha.clone();
    let kernels = LineKernels::compute(&t, &[0.0], s.receiver.side, 0.0);
    let passage = Passage { offsets: &tt.offsets, speed: s.speed, along_track: s.receiver.along_track };
    add_to(&mut other, &t, &kernels, passage, s.receiver.distance, &energies, SEED + 1);
    let (x, y) = (&ha.plain_line_m_per_s, &other.plain_line_m_per_s);
    let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
    let rho = dot(x, y) / (dot(x, x) * dot(y, y)).sqrt();
    let (sx, sy) = (spectrum(x, ha.dt(), x.len()), spectrum(y, ha.dt(), y.len()));
    let top = p.plain_line_dynamic_db.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let worst = t
        .bands
        .iter()
        .zip(&p.plain_line_dynamic_db)
        .filter(|(_, l)| **l > top - 60.0)
        .map(|(b, _)| (10.0 * (band_energy(&sy, b) / band_energy(&sx, b)).log10()).abs())
        .fold(0.0f64, f64::max);
    Ok(Outcome::new(format!("identical: {same}; other seed ρ = {}", sig(rho, 2)), same && rho.abs() < 0.2 && worst < 0.05)
        .detail(format!("two fresh chains: plain line and whole record bit for bit identical: {same} ({} samples)", x.len()))
        .detail(format!("seed {SEED} + 1: correlation with seed {SEED} {}; band energies within {} dB of each other", sig(rho, 2), sig(worst, 2))))
}

fn metrics_excess(ctx: &Context) -> Result<Outcome, String> {
    let with = ctx.preset("plain-line-iso3095")?;
    let without = ctx.preset("reference")?;
    let p = with.plain_line.as_ref().ok_or("no plain_line")?;
    let (a, a0) = (with.assessment.as_ref().ok_or("no assessment")?, without.assessment.as_ref().ok_or("no assessment")?);
    let mut ok = p.metrics.len() == crate::assessment::METRICS.len();
    let mut details = Vec::new();
    for m in &p.metrics {
        let want = crate::assessment::plain_line::excess_db(&m.unit, m.both, m.plain_line);
        ok &= a0.value(&m.key) == Some(m.crossing_only) && a.value(&m.key) == Some(m.both) && want == m.excess_db;
        let excess = m.excess_db.map_or("–".to_string(), |e| format!("{} dB", signed(e, 2)));
        details.push(format!("{}: crossing alone {}, plain line {}, both {} {} → excess {excess}", m.key, sig(m.crossing_only, 4), sig(m.plain_line, 4), sig(m.both, 4), m.unit));
    }
    let lv = p.metrics.iter().find(|m| m.key == "fta_lv_max_vdb").and_then(|m| m.excess_db).unwrap_or(f64::NAN);
    let mut out = Outcome::new(format!("L_V excess {} dB, FTA +{} dB", sig(lv, 3), sig(p.fta_special_trackwork_db, 2)), ok)
        .detail(format!("FTA 2018 Table 6-11 special-trackwork adjustment at {} m: +{} dB, beside the model's L_V excess {} dB", sig(with.scenario.receiver.distance, 3), sig(p.fta_special_trackwork_db, 2), sig(lv, 3)));
    for d in details {
        out = out.detail(d);
    }
    Ok(out)
}

fn tone(_: &Context) -> Result<Outcome, String> {
    let mut s = Scenario::default();
    let (f0, level) = (44.5, 20.0);
    let r = Roughness::Tone { wavelength_m: s.speed / f0, level_db: level };
    s.excitation.roughness = Some(r.clone());
    let e = |e: crossvib::error::ChainError| e.to_string();
    let t = GroundTransfer::compute(&s).map_err(e)?;
    let tt = TrainTransfer::compute(&t, &s).map_err(e)?;
    // Forces on a 0.25 Hz grid; the equivalent roughness does not enter the plain line.
    let f_hz: Vec<f64> = (1..=1200).map(|i| i as f64 * 0.25).collect();
    let rough = RoughnessOutput { u1_m: vec![C::new(1.0, 0.0); f_hz.len()], f_hz, ..Default::default() };
    let input = DynamicInput { roughness: &rough, contact_stiffness: 1.4e9, crossing_time_s: 0.0 };
    let (vehicle, _) = vehicle_model(&s);
    let forces = contact_forces_of(&t, &tt, &s, input, vehicle.as_ref(), true, &mut |_| {}).map_err(e)?;
    let kernels = LineKernels::compute(&t, &tt.offsets, s.receiver.side, 60.0);
    let density = energy_density(&t, &forces, &kernels, s.speed);
    let all = band_energies(&r, &forces.f_hz, &density, &t.bands, s.speed);
    let band = t.bands.iter().position(|b| f0 >= b.lower && f0 < b.upper).ok_or("tone outside the bands")?;
    let model = all[band];
    // The direct path at the two receiver-grid frequencies around f0, interpolated as the model
    // interpolates its along-track products.
    let fi = forces.f_hz.iter().position(|&f| (f - f0).abs() < 1e-9).ok_or("tone not on the force grid")?;
    let p = &forces.plain_line[fi];
    let (i, x) = t.receiver_grid.locate(f0);
    let sols: Vec<&FrequencySolution> = t.receiver_solutions().collect();
    let direct_at = |sol: &FrequencySolution| -> f64 {
        let (half, dx) = (400.0, 0.05);
        let n = (2.0 * half / dx) as usize;
        let mut sum = 0.0;
        for q in 0..=n {
            let xq = -half + q as f64 * dx;
            let w = if q == 0 || q == n { 0.5 * dx } else { dx };
            let h: Vec<(C, C)> = tt.offsets.iter().map(|aj| sol.receiver(xq + aj)).collect();
            for rail in p {
                let v: C = h.iter().enumerate().map(|(j, (h1, h2))| h1 * rail[2 * j] + h2 * rail[2 * j + 1]).sum();
                sum += v.norm_sqr() * w;
            }
        }
        sum
    };
    let integral = direct_at(sols[i]) * (1.0 - x) + direct_at(sols[i + 1]) * x;
    let w = 2.0 * PI * f0;
    let closed = 1e-12 * 10f64.powf(level / 10.0) * w * w / s.speed * integral;
    let db = 10.0 * (model / closed).log10();
    let others = all.iter().enumerate().filter(|(k, e)| *k != band && **e > 0.0).count();
    Ok(Outcome::new(format!("{} dB", sig(db, 2)), db.abs() < 0.002 && others == 0)
        .detail(format!("tone {f0} Hz (λ = {} m), {level} dB re 1 µm on both rails: model {} m²/s, closed path {} m²/s", sig(s.speed / f0, 4), sig(model, 6), sig(closed, 6)))
        .detail(format!("bands other than the tone's with energy: {others}")))
}

fn iso_excess(ctx: &Context) -> Result<Outcome, String> {
    let with = ctx.preset("plain-line-iso3095")?;
    let without = ctx.preset("reference")?;
    let p = with.plain_line.as_ref().ok_or("no plain_line in the results")?;
    let g = with.ground.as_ref().ok_or("no ground")?;
    let g0 = without.ground.as_ref().ok_or("no ground")?;
    let same = p.crossing_only_db == g0.total_db;
    let worst = (0..p.band_hz.len())
        .map(|i| (10.0 * (10f64.powf(p.crossing_only_db[i] / 10.0) + 10f64.powf(p.plain_line_dynamic_db[i] / 10.0)).log10() - g.total_db[i]).abs())
        .fold(0.0f64, f64::max);
    let overall = |l: &[f64]| energy_sum_db(l);
    let in_range = |l: &[f64]| -> Vec<f64> { p.band_hz.iter().zip(l).filter(|(f, _)| **f > 3.5 && **f < 90.0).map(|(_, l)| *l).collect() };
    let excess = overall(&in_range(&g.total_db)) - overall(&in_range(&p.plain_line_db));
    let (imax, emax) = p.crossing_excess_db.iter().enumerate().fold((0, f64::NEG_INFINITY), |a, (i, &e)| if e > a.1 { (i, e) } else { a });
    let pts = |l: &[f64]| p.band_hz.iter().zip(l).map(|(f, l)| (*f, *l)).collect::<Vec<_>>();
    let fig = figure(
        "Plain line (ISO 3095 limit), crossing alone and both at 16 m, 80 km/h",
        Axis::new("frequency [Hz]", "f_hz", Scale::Bands, (1.0, 250.0)),
        Axis::new("velocity level [dB re 1e-9 m/s]", "level_db", Scale::Linear, (-20.0, 100.0)),
        vec![
            line(0, "both", LineKind::Solid, pts(&p.total_db)),
            line(1, "crossing alone", LineKind::Dashed, pts(&p.crossing_only_db)),
            line(2, "plain line", LineKind::Dotted, pts(&p.plain_line_db)),
        ],
        &["both", "crossing alone", "plain line"],
    );
    Ok(Outcome::new(format!("excess {} dB (4–80 Hz), FTA +{} dB", sig(excess, 3), sig(p.fta_special_trackwork_db, 2)), same && worst < 1e-9)
        .detail(format!("crossing alone identical to the reference run: {same}; both against the energy sum: {} dB at most", sig(worst, 2)))
        .detail(format!("overall 4–80 Hz: both {} dB, plain line {} dB, crossing alone {} dB", sig(overall(&in_range(&g.total_db)), 4), sig(overall(&in_range(&p.plain_line_db)), 4), sig(overall(&in_range(&p.crossing_only_db)), 4)))
        .detail(format!("largest band excess {} dB at {} Hz; FTA 2018 Table 6-11: +{} dB at {} m", sig(emax, 3), sig(p.band_hz[imax], 3), sig(p.fta_special_trackwork_db, 2), sig(with.scenario.receiver.distance, 3)))
        .figure(fig))
}
