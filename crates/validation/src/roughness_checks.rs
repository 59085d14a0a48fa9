//! Checks of stage 2: eq. (1) and the linear twin against stage 1, the equivalent-roughness round
//! trip, the seed's ballast study (Fig. 3) and where it stops holding, the convergence of stage 1's
//! defaults for u1, and the band flags of the ill-conditioned low frequencies.

use super::fixtures::{self, default_hertz, round_trip, round_trip_scenario, worst_error_db, RoundTripBand};
use super::{dots, figure, line, reference_line, sig, Check, Context, Needs, Outcome, Stage};
use crate::dynamics::integrate::Profile;
use crate::dynamics::{self, synthetic, ContactOutput};
use crate::geometry::GeometryOutput;
use crate::plots::{self, Axis, Figure, LineKind, PlotStyle, Scale};
use crate::results::Results;
use crate::roughness::{equivalent_roughness, receptances, ForceRecord, LinearTwin, ReceptanceOutput, RoughnessOutput};
use crate::scenario::{presets, ContactModel, ForceHistory, Scenario};
use crate::signal::{self, levels::interval_energy, Spectrum};
use num_complex::Complex64;
use std::f64::consts::PI;
use std::sync::Arc;

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "eq1-solution",
        stage: Stage::Roughness,
        title: "F0 solves eq. (1)",
        reference: "[R_R + R_W + R_C] F0 = u0 = [1, 0] (seed eq. 1)",
        tolerance: "residual < 1e-9 at 2, 63, 250 Hz",
        needs: Needs::Nothing,
        run: eq1,
    },
    Check {
        id: "p2-resonance",
        stage: Stage::Roughness,
        title: "|F0,1| peaks at the P2 resonance",
        reference: "seed §5: P2 resonance at about 60 Hz; Jenkins et al. (1974) f_P2 = √(K_t/(M_u + M_t))/2π (physics-reference §9.1)",
        tolerance: "peak of |F0,1| over 20–150 Hz in 55–75 Hz and within 20 % of Jenkins' f_P2 (a one-mass estimate), > 2 × |F0,1(40 Hz)| and > 1.5 × |F0,1(100 Hz)|",
        needs: Needs::Nothing,
        run: p2,
    },
    Check {
        id: "twin-matches-stage1",
        stage: Stage::Roughness,
        title: "The linear twin of eq. (1) is stage 1 linearised",
        reference: "steady force amplitudes of stage 1 (Hertz contact) on a 2 µm sinusoidal roughness on rail 1, against |F0| × 2 µm of eq. (1)",
        tolerance: "within 0.5 dB and 5° on both rails at 12, 31.5, 63, 100, 200 Hz",
        needs: Needs::Nothing,
        run: twin_vs_stage1,
    },
    Check {
        id: "round-trip-linear",
        stage: Stage::Roughness,
        title: "Equivalent-roughness round trip, linearised contact",
        reference: "a known roughness on plain rail (one sine per band, 1 µm; and a random profile, 5 µm rms) through stage 1 and back through eq. (1)–(3)",
        tolerance: "recovered band levels 4–250 Hz within 0.02 dB of the input (about 6 × the 0.0035 dB obtained; the random profile comes from the project's one generator, study::sampling::Rng)",
        needs: Needs::Nothing,
        run: round_trip_linear,
    },
    Check {
        id: "round-trip-hertz",
        stage: Stage::Roughness,
        title: "Equivalent-roughness round trip, non-linear Hertz contact at small amplitude",
        reference: "as round-trip-linear with F = C_H δ^1.5 (sines 1 µm per band; random 3 µm rms)",
        tolerance: "within 0.2 dB in every band 4–250 Hz (about 9 × the 0.023 dB obtained)",
        needs: Needs::Nothing,
        run: round_trip_hertz,
    },
    Check {
        id: "ballast-insensitivity",
        stage: Stage::Roughness,
        title: "Seed Fig. 3: ballast ×0.5/×1/×2 change the rail receptance, hardly the equivalent roughness",
        reference: "seed §4.2: \"the estimated equivalent roughness spectra are almost identical\" (UK-like dip, 80 km/h)",
        tolerance: "|R_R,11(10 Hz)| rises > 25 % (×0.5) and falls > 15 % (×2); unflagged u1 bands within 2 dB (≥ 15 bands); on a gentle dip that keeps contact, within 0.5 dB",
        needs: Needs::Nothing,
        run: ballast_fig3,
    },
    Check {
        id: "bouncing-wheel",
        stage: Stage::Roughness,
        title: "Where the seed's insensitivity stops: a wheel that leaves the nose",
        reference: "not in the seed: once the wheel loses contact for several ms the force is no longer a linear response, so u1 depends on the track",
        tolerance: "harsh dip: contact lost > 4 ms and ballast spread > 2 dB (the limitation is real and detected)",
        needs: Needs::Nothing,
        run: bouncing,
    },
    Check {
        id: "ballast-parametric",
        stage: Stage::Roughness,
        title: "Ballast study on the parametric UK crossing",
        reference: "seed Fig. 3c on the geometry stage's crossing: the wheel bounces after the impact, longer on stiffer ballast",
        tolerance: "×0.5 within 2 dB of ×1 (unflagged bands); contact lost longer on stiffer ballast; ×2 within 8 dB",
        needs: Needs::Nothing,
        run: ballast_parametric,
    },
    Check {
        id: "stage1-convergence",
        stage: Stage::Roughness,
        title: "Stage 1's defaults are converged for the equivalent roughness",
        reference: "the UK-like dip rerun with a 2 s lead-out (default 0.6 s) and with 40 steps per period (default 20)",
        tolerance: "every unflagged band of u1 moves < 0.2 dB",
        needs: Needs::Nothing,
        run: convergence,
    },
    Check {
        id: "low-band-flags",
        stage: Stage::Roughness,
        title: "Ill-conditioned low bands are flagged and warned about",
        reference: "physics-reference §7.2 (6): F0 is small at low frequency (wheel-mass dominated), so u1 = F_N,1/F0,1 is ill-conditioned there",
        tolerance: "the lowest band flagged, the first unflagged band below 10 Hz, none above it flagged; a warning names the bands; bands ascending in frequency; L = v T",
        needs: Needs::Nothing,
        run: low_bands,
    },
    Check {
        id: "imported-force",
        stage: Stage::Roughness,
        title: "An imported force history gives stage 1's equivalent roughness",
        reference: "stage 1's own rail-1 force fed back as `imported_force` (uniform, and thinned to an uneven grid)",
        tolerance: "uniform: every band within 0.05 dB; uneven: the 56 Hz band within 0.5 dB",
        needs: Needs::Nothing,
        run: imported,
    },
    Check {
        id: "p2-hump",
        stage: Stage::Roughness,
        title: "The dip's force per unit kinematic excitation peaks in the 63 Hz band",
        reference: "seed §5: P2 resonance near 60 Hz; |F_N,1|² / |U_kin|² in the bands 31.5–125 Hz, U_kin the transform of the kinematic wheel path",
        tolerance: "largest in the 63 Hz band on the UK-like dip and on the parametric crossing",
        needs: Needs::Nothing,
        run: p2_hump,
    },
];

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

fn eq1(_: &Context) -> Result<Outcome, String> {
    let t = LinearTwin::new(&Scenario::default(), default_hertz()).map_err(err)?;
    let mut worst = 0.0f64;
    for f in [2.0, 63.0, 250.0] {
        let a = t.at(2.0 * PI * f).ok_or("singular")?;
        let m = |r: usize, c: usize| a.rail[r][c] + a.wheel[r][c] + a.contact[r][c];
        let u0 = m(0, 0) * a.f0[0] + m(0, 1) * a.f0[1];
        let u1 = m(1, 0) * a.f0[0] + m(1, 1) * a.f0[1];
        worst = worst.max((u0 - 1.0).norm()).max(u1.norm());
    }
    Ok(Outcome::new(format!("max residual {}", sig(worst, 2)), worst < 1e-9))
}

type Points = Vec<(f64, f64)>;

/// |F0,1| and |F0,2| × `scale` on a log grid [Hz], for figures.
fn f0_curves(t: &LinearTwin, scale: f64) -> (Points, Points) {
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for i in 0..=160 {
        let f = 10f64.powf(i as f64 / 64.0) * 1.0;
        if let Some(x) = t.at(2.0 * PI * f) {
            a.push((f, x.f0[0].norm() * scale));
            b.push((f, x.f0[1].norm() * scale));
        }
    }
    (a, b)
}

fn p2(_: &Context) -> Result<Outcome, String> {
    let s = Scenario::default();
    let t = LinearTwin::new(&s, default_hertz()).map_err(err)?;
    let mag = |f: f64| t.at(2.0 * PI * f).map(|a| a.f0[0].norm()).unwrap_or(f64::NAN);
    let (mut best, mut fbest) = (0.0, 0.0);
    for k in 80..=600 {
        let f = k as f64 * 0.25;
        if mag(f) > best {
            best = mag(f);
            fbest = f;
        }
    }
    let pass = (55.0..=75.0).contains(&fbest) && best > 2.0 * mag(40.0) && best > 1.5 * mag(100.0);
    // Jenkins' P2 frequency with the twin's own static track stiffness and mass.
    let k_t = 1.0 / t.rail(0.0).ok_or("singular track")?[0][0].re;
    let m_t = s.track.vi_rail.rail_mass + 0.5 * s.track.vi_rail.sleeper_mass;
    let m_u = 0.5 * s.vehicle.wheelset_mass;
    let f_p2 = (k_t / (m_u + m_t)).sqrt() / (2.0 * PI);
    let (a, b) = f0_curves(&t, 1.0);
    let top = a.iter().map(|p| p.1).fold(0.0, f64::max);
    let fig = figure(
        "Force per unit roughness on rail 1, F0 of eq. (1)",
        Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (1.0, 400.0)),
        Axis::new("|F0| [N/m]", "f0_N_per_m", Scale::Log, (1e5, 1e10)),
        vec![
            line(0, "|F0,1| crossing rail", LineKind::Solid, a),
            line(0, "|F0,2| plain rail", LineKind::Dashed, b),
            reference_line("Jenkins f_P2", LineKind::Dotted, vec![(f_p2, top * 1e-3), (f_p2, top * 2.0)]),
        ],
        &["crossvib"],
    );
    // Jenkins' formula lumps the track into one mass and spring: a 20 % band around it (measured 15 %).
    let pass = pass && (fbest / f_p2 - 1.0).abs() < 0.2;
    Ok(Outcome::new(format!("peak at {} Hz (Jenkins f_P2 = {} Hz, {} % off)", sig(fbest, 3), sig(f_p2, 3), sig(100.0 * (fbest / f_p2 - 1.0), 2)), pass)
        .detail(format!("|F0,1| = {} N/m at the peak, {} at 40 Hz, {} at 100 Hz", sig(best, 3), sig(mag(40.0), 3), sig(mag(100.0), 3)))
        .detail(format!("K_t = 1/R_R,11(0) = {} MN/m, M_t = m_rail + m_sleeper/2 = {} kg, M_u = {} kg", sig(k_t / 1e6, 3), sig(m_t, 4), sig(m_u, 4)))
        .figure(fig))
}

fn twin_vs_stage1(_: &Context) -> Result<Outcome, String> {
    let mut s = Scenario::default();
    s.numerics.dynamics.lead_in = 0.0;
    s.numerics.dynamics.lead_out = 0.05;
    let twin = LinearTwin::new(&s, default_hertz()).map_err(err)?;
    let v = s.speed;
    let a = 2e-6;
    let (mut worst_db, mut worst_deg) = (0.0f64, 0.0f64);
    let mut sim = [Vec::new(), Vec::new()];
    for f in [12.0, 31.5, 63.0, 100.0, 200.0] {
        let (dx, len) = (0.001, 1.0 * v);
        let n = (len / dx) as usize + 1;
        let mut u: Vec<f64> = (0..n).map(|i| a * (2.0 * PI * f * i as f64 * dx / v).sin()).collect();
        fixtures::taper(&mut u, (0.15 * v / dx) as usize);
        let out = dynamics::simulate(&s, &fixtures::rough_rail(&u, dx)?).map_err(err)?;
        // Steady window: the middle 0.5 s of the roughness, an integer number of periods.
        let periods = (0.5 * f).floor();
        let (t0, t1) = (0.25, 0.25 + periods / f);
        let idx: Vec<usize> = (0..out.t_s.len()).filter(|&k| out.t_s[k] >= t0 && out.t_s[k] < t1).collect();
        let t: Vec<f64> = idx.iter().map(|&k| out.t_s[k]).collect();
        let f0 = twin.at(2.0 * PI * f).ok_or("singular")?.f0;
        for (rail, (force, f0r)) in out.force_n.iter().zip(f0).enumerate() {
            let y: Vec<f64> = idx.iter().map(|&k| force[k]).collect();
            let got = fixtures::fit_sine(&t, &y, f).ok_or("fit failed")?;
            // u(t) = a sin(ωt) = Re(−i a e^{iωt}), so F = Re(F0 (−i a) e^{iωt}).
            let want = f0r * Complex64::new(0.0, -a);
            worst_db = worst_db.max((20.0 * (got.norm() / want.norm()).log10()).abs());
            worst_deg = worst_deg.max((got / want).arg().to_degrees().abs());
            sim[rail].push((f, got.norm()));
        }
    }
    let (c1, c2) = f0_curves(&twin, a);
    let fig = figure(
        "Force amplitudes for a 2 µm roughness on rail 1: eq. (1) vs stage 1",
        Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (1.0, 400.0)),
        Axis::new("Force amplitude [N]", "force_N", Scale::Log, (1e-1, 1e4)),
        vec![
            line(0, "rail 1, |F0,1| × 2 µm", LineKind::Solid, c1),
            line(0, "rail 2, |F0,2| × 2 µm", LineKind::Dashed, c2),
            dots(1, "stage 1, rail 1", &sim[0]),
            dots(2, "stage 1, rail 2", &sim[1]),
        ],
        &["eq. (1)", "stage 1 rail 1", "stage 1 rail 2"],
    );
    Ok(Outcome::new(format!("max {} dB, {}°", sig(worst_db, 2), sig(worst_deg, 2)), worst_db < 0.5 && worst_deg < 5.0).figure(fig))
}

type RoundTrips = Vec<(&'static str, Vec<RoundTripBand>)>;

/// The four round trips (sines and random, linearised and Hertz), computed once.
fn round_trips(ctx: &Context) -> Result<Arc<RoundTrips>, String> {
    ctx.memo("round-trips", || {
        let mut out = Vec::new();
        for (name, model, sines) in [
            ("sines, linearised", ContactModel::Linearised, true),
            ("random, linearised", ContactModel::Linearised, false),
            ("sines, Hertz", ContactModel::Hertz, true),
            ("random, Hertz", ContactModel::Hertz, false),
        ] {
            let s = round_trip_scenario(model);
            let u = match (sines, model) {
                (true, _) => fixtures::sum_of_sines(s.speed, 0.001, 2.0),
                (false, ContactModel::Hertz) => fixtures::random_profile(s.speed, 0.001, 2.0, 3e-6, 7),
                (false, _) => fixtures::random_profile(s.speed, 0.001, 2.0, 5e-6, 2024),
            };
            out.push((name, round_trip(&s, &u, 0.001)?));
        }
        Ok(out)
    })
}

fn round_trip_outcome(ctx: &Context, model: &str, tol: f64) -> Result<Outcome, String> {
    let all = round_trips(ctx)?;
    let mine: Vec<&(&str, Vec<RoundTripBand>)> = all.iter().filter(|(n, _)| n.ends_with(model)).collect();
    let mut curves = Vec::new();
    let mut parts = Vec::new();
    let mut pass = true;
    for (i, (name, bands)) in mine.iter().enumerate() {
        let w = worst_error_db(bands);
        pass &= w < tol;
        parts.push(format!("{name}: worst {} dB", sig(w, 2)));
        curves.push(line(i, name, if i == 0 { LineKind::Solid } else { LineKind::Dashed }, bands.iter().map(|b| (b.centre_hz, b.error_db)).collect()));
        if let Some(c) = curves.last_mut() {
            c.markers = true;
        }
    }
    for sgn in [1.0, -1.0] {
        curves.push(reference_line("tolerance", LineKind::Dotted, vec![(3.6, sgn * tol), (280.0, sgn * tol)]));
    }
    let mut y = Axis::new("Recovered − input band level [dB]", "error_dB", Scale::Linear, (-1.0, 1.0));
    y.fixed_range = Some((-1.5 * tol, 1.5 * tol));
    let fig = figure(
        &format!("Round trip of a known roughness through stages 1 and 2 ({model} contact)"),
        Axis::new("One-third-octave band centre [Hz] (at 80 km/h)", "band_Hz", Scale::Bands, (4.0, 250.0)),
        y,
        curves,
        &mine.iter().map(|(n, _)| *n).collect::<Vec<_>>(),
    );
    Ok(Outcome::new(parts.join("; "), pass).figure(fig))
}

fn round_trip_linear(ctx: &Context) -> Result<Outcome, String> {
    round_trip_outcome(ctx, "linearised", 0.02)
}

fn round_trip_hertz(ctx: &Context) -> Result<Outcome, String> {
    round_trip_outcome(ctx, "Hertz", 0.2)
}

/// Stage 1 over a dip and stage 2 after it.
pub(crate) struct DipRun {
    pub rough: RoughnessOutput,
    pub rec: ReceptanceOutput,
    pub contact: ContactOutput,
    /// Total time without contact [s].
    pub lost: f64,
}

fn dip_run(s: &Scenario, g: &GeometryOutput) -> Result<DipRun, String> {
    let rec = receptances(s, default_hertz()).map_err(err)?;
    let out = dynamics::run(s, g).map_err(err)?;
    let lost: f64 = out.loss_of_contact.iter().map(|i| i[1] - i[0]).sum();
    let rough = equivalent_roughness(s, &ForceRecord::from_contact(&out).map_err(err)?, &rec).map_err(err)?;
    Ok(DipRun { rough, rec, contact: out, lost })
}

fn ballast_cases() -> Result<Vec<Scenario>, String> {
    ["ballast-half", "reference", "ballast-double"].iter().map(|id| presets::find(id).map(|p| p.scenario()).ok_or_else(|| format!("no preset {id}"))).collect()
}

/// The three ballast cases over a dip, once per dip name.
fn ballast_runs(ctx: &Context, name: &str, g: fn() -> GeometryOutput) -> Result<Arc<Vec<DipRun>>, String> {
    ctx.memo(&format!("ballast-{name}"), || {
        let g = g();
        ballast_cases()?.iter().map(|s| dip_run(s, &g)).collect()
    })
}

/// Largest band-level difference of ×0.5 and ×2 from ×1 over bands no case flags [dB], the number
/// of bands compared, and the longest loss of contact [s].
fn spread(runs: &[DipRun]) -> (f64, usize, f64) {
    let base = &runs[1].rough;
    let (mut worst, mut compared) = (0.0f64, 0);
    for i in 0..base.band_wavelength_m.len() {
        if runs.iter().any(|r| r.rough.band_flagged.get(i).copied().unwrap_or(true)) {
            continue;
        }
        for other in [&runs[0].rough, &runs[2].rough] {
            worst = worst.max((other.band_level_db_re_1um[i] - base.band_level_db_re_1um[i]).abs());
        }
        compared += 1;
    }
    (worst, compared, runs.iter().map(|r| r.lost).fold(0.0, f64::max))
}

const BALLAST_LABELS: [&str; 3] = ["ballast ×0.5", "ballast ×1", "ballast ×2"];

/// Results holding stage 1 and 2 outputs of dip runs, for the app's own chart builders.
fn as_results(runs: &[DipRun], cases: &[Scenario]) -> Vec<Results> {
    runs.iter()
        .zip(cases)
        .map(|(r, s)| {
            let mut res = Results::new(s.clone());
            res.contact = Some(r.contact.clone());
            res.receptance = Some(r.rec.clone());
            res.roughness = Some(r.rough.clone());
            res
        })
        .collect()
}

fn style(labels: &[&str]) -> PlotStyle {
    PlotStyle { labels: labels.iter().map(|s| s.to_string()).collect(), ..PlotStyle::default() }
}

/// The app's contact-force chart for these results, rail 1 only, over the crossing.
pub(crate) fn force_figure(data: &[&Results], labels: &[&str], title: &str, axis: plots::ForceAxis, range: (f64, f64)) -> Figure {
    let mut f = plots::contact_force_figure(data, &style(labels), axis);
    f.curves.retain(|c| !c.series.contains("rail 2"));
    f.x.fixed_range = Some(range);
    f.title = title.into();
    f
}

fn ballast_fig3(ctx: &Context) -> Result<Outcome, String> {
    let cases = ballast_cases()?;
    let runs = ballast_runs(ctx, "uk-like", synthetic::uk_like_dip)?;
    let k = runs[1].rec.f_hz.iter().position(|f| (*f - 10.0).abs() < 1e-9).ok_or("no 10 Hz bin")?;
    let rr: Vec<f64> = runs.iter().map(|r| r.rec.rail[k][0][0].norm()).collect();
    let (worst, compared, _) = spread(&runs);
    let gentle = ballast_runs(ctx, "gentle", || synthetic::v_dip(0.004, 0.002, 0.004))?;
    let (worst_g, _, lost_g) = spread(&gentle);
    let pass = rr[0] > 1.25 * rr[1] && rr[1] > 1.15 * rr[2] && compared >= 15 && worst < 2.0 && lost_g == 0.0 && worst_g < 0.5;
    let res = as_results(&runs, &cases);
    let data: Vec<&Results> = vec![&res[1], &res[0], &res[2]];
    let labels = [BALLAST_LABELS[1], BALLAST_LABELS[0], BALLAST_LABELS[2]];
    let mut fa = plots::receptance_figure(&data, &style(&labels));
    fa.title = "Seed Fig. 3a: receptances for ballast ×0.5, ×1, ×2".into();
    fa.curves.retain(|c| !c.series.contains("contact") || c.scenario == 0);
    let fb = force_figure(&data, &labels, "Seed Fig. 3b: contact force on the crossing rail (UK-like dip)", plots::ForceAxis::Position, (-0.1, 0.8));
    let mut fc = plots::roughness_figure(&data, &style(&labels));
    fc.title = "Seed Fig. 3c: equivalent roughness (UK-like dip)".into();
    Ok(Outcome::new(
        format!("|R_R,11(10 Hz)| ×{} and ×{}; u1 spread {} dB over {compared} bands; gentle dip {} dB", sig(rr[0] / rr[1], 3), sig(rr[2] / rr[1], 3), sig(worst, 2), sig(worst_g, 2)),
        pass,
    )
    .detail(format!("contact lost on the UK-like dip: {} ms at most; on the gentle dip: {} ms", sig(runs.iter().map(|r| r.lost).fold(0.0, f64::max) * 1e3, 2), sig(lost_g * 1e3, 2)))
    .figure(fa)
    .figure(fb)
    .figure(fc))
}

fn bouncing(ctx: &Context) -> Result<Outcome, String> {
    let runs = ballast_runs(ctx, "harsh", || synthetic::v_dip(0.005, 0.004, 0.010))?;
    let (worst, _, lost) = spread(&runs);
    Ok(Outcome::new(format!("contact lost {} ms; ballast spread {} dB", sig(lost * 1e3, 3), sig(worst, 2)), lost > 0.004 && worst > 2.0))
}

fn ballast_parametric(ctx: &Context) -> Result<Outcome, String> {
    let runs: Vec<Arc<Results>> = ["ballast-half", "reference", "ballast-double"].iter().map(|id| ctx.preset(id)).collect::<Result<_, _>>()?;
    let rough: Vec<&RoughnessOutput> = runs.iter().map(|r| r.roughness.as_ref().ok_or("no roughness")).collect::<Result<_, _>>()?;
    let lost: Vec<f64> = runs.iter().map(|r| r.contact.as_ref().map(|c| c.loss_of_contact.iter().map(|i| i[1] - i[0]).sum()).unwrap_or(f64::NAN)).collect();
    let base = rough[1];
    let spread = |other: &RoughnessOutput| {
        (0..base.band_level_db_re_1um.len())
            .filter(|&i| !base.band_flagged[i] && !other.band_flagged[i])
            .map(|i| (other.band_level_db_re_1um[i] - base.band_level_db_re_1um[i]).abs())
            .fold(0.0, f64::max)
    };
    let (half, double) = (spread(rough[0]), spread(rough[2]));
    let pass = half < 2.0 && lost[2] > lost[1] && lost[1] > lost[0] && double < 8.0;
    let data: Vec<&Results> = vec![&runs[1], &runs[0], &runs[2]];
    let labels = [BALLAST_LABELS[1], BALLAST_LABELS[0], BALLAST_LABELS[2]];
    let mut fc = plots::roughness_figure(&data, &style(&labels));
    fc.title = "Equivalent roughness on the parametric UK crossing, ballast ×0.5, ×1, ×2".into();
    Ok(Outcome::new(format!("×0.5: {} dB, ×2: {} dB; contact lost {} / {} / {} ms", sig(half, 2), sig(double, 2), sig(lost[0] * 1e3, 2), sig(lost[1] * 1e3, 2), sig(lost[2] * 1e3, 2)), pass).figure(fc))
}

fn convergence(ctx: &Context) -> Result<Outcome, String> {
    let g = synthetic::uk_like_dip();
    let s = Scenario::default();
    let base = ctx.memo("uk-like-reference", || dip_run(&s, &g))?;
    let mut long = s.clone();
    long.numerics.dynamics.lead_out = 2.0;
    let mut fine = s.clone();
    fine.numerics.dynamics.steps_per_period = 40.0;
    let mut worst = 0.0f64;
    let mut curves = Vec::new();
    for (i, (name, other)) in [("lead-out 2 s", dip_run(&long, &g)?), ("40 steps per period", dip_run(&fine, &g)?)].into_iter().enumerate() {
        let b = &base.rough;
        let mut pts = Vec::new();
        for k in 0..b.band_level_db_re_1um.len() {
            if b.band_flagged[k] {
                continue;
            }
            let d = other.rough.band_level_db_re_1um[k] - b.band_level_db_re_1um[k];
            worst = worst.max(d.abs());
            pts.push((b.band_frequency_hz[k], d));
        }
        let mut c = line(i, name, if i == 0 { LineKind::Solid } else { LineKind::Dashed }, pts);
        c.markers = true;
        curves.push(c);
    }
    for sgn in [1.0, -1.0] {
        curves.push(reference_line("tolerance", LineKind::Dotted, vec![(3.0, sgn * 0.2), (320.0, sgn * 0.2)]));
    }
    let mut y = Axis::new("Change of the u1 band level [dB]", "change_dB", Scale::Linear, (-0.3, 0.3));
    y.fixed_range = Some((-0.3, 0.3));
    let fig = figure(
        "Convergence of stage 1 for the equivalent roughness (UK-like dip, unflagged bands)",
        Axis::new("Band frequency v/λ [Hz]", "band_Hz", Scale::Bands, (3.0, 320.0)),
        y,
        curves,
        &["lead-out 2 s", "40 steps per period"],
    );
    Ok(Outcome::new(format!("largest change {} dB", sig(worst, 2)), worst < 0.2).figure(fig))
}

fn low_bands(ctx: &Context) -> Result<Outcome, String> {
    let s = Scenario::default();
    let run = ctx.memo("uk-like-reference", || dip_run(&s, &synthetic::uk_like_dip()))?;
    let r = &run.rough;
    let first_ok = r.band_flagged.iter().position(|f| !f).ok_or("every band is flagged")?;
    let pass = r.band_flagged.len() == r.band_level_db_re_1um.len()
        && first_ok > 0
        && r.band_frequency_hz[first_ok] < 10.0
        && r.band_flagged[first_ok..].iter().all(|f| !f)
        && r.warnings.first().is_some_and(|w| w.contains("m ("))
        && r.band_frequency_hz.windows(2).all(|w| w[1] > w[0])
        && (r.averaging_length_m - s.speed * s.averaging_time()).abs() < 1e-9;
    let flagged: Vec<String> = (0..first_ok).map(|i| format!("{} Hz", sig(r.band_frequency_hz[i], 2))).collect();
    let rec = &run.rec;
    let peak = rec.unit_roughness_force_n_per_m.iter().zip(&rec.f_hz).filter(|(_, f)| **f >= s.numerics.roughness.min_frequency).map(|(v, _)| v[0].norm()).fold(0.0, f64::max);
    let pts: Vec<(f64, f64)> = rec.f_hz.iter().zip(&rec.unit_roughness_force_n_per_m).map(|(&f, v)| (f, v[0].norm() / peak)).collect();
    let ratio = s.numerics.roughness.min_unit_force_ratio;
    let fig = figure(
        "Why the lowest bands are flagged: |F0,1| relative to its peak",
        Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (0.25, 315.0)),
        Axis::new("|F0,1| / max |F0,1|", "relative", Scale::Log, (1e-6, 2.0)),
        vec![line(0, "|F0,1| / peak", LineKind::Solid, pts), reference_line("flag threshold (numerics.roughness.min_unit_force_ratio)", LineKind::Dotted, vec![(0.25, ratio), (315.0, ratio)])],
        &["crossvib"],
    );
    Ok(Outcome::new(format!("{} flagged band(s) ({}); first unflagged at {} Hz", first_ok, flagged.join(", "), sig(r.band_frequency_hz[first_ok], 3)), pass)
        .detail(format!("warning: \"{}\"", r.warnings.join("\"; \"")))
        .figure(fig))
}

fn imported(ctx: &Context) -> Result<Outcome, String> {
    let s = Scenario::default();
    let run = ctx.memo("uk-like-reference", || dip_run(&s, &synthetic::uk_like_dip()))?;
    let out = &run.contact;
    let history = ForceHistory { time: out.t_s.clone(), force: out.force_n[0].clone() };
    let imp = equivalent_roughness(&s, &ForceRecord::from_history(&history).map_err(err)?, &run.rec).map_err(err)?;
    let worst = run.rough.band_level_db_re_1um.iter().zip(&imp.band_level_db_re_1um).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let keep: Vec<usize> = (0..out.t_s.len()).filter(|k| k % 5 == 0 || k % 7 == 0).collect();
    let uneven = ForceHistory { time: keep.iter().map(|&k| out.t_s[k]).collect(), force: keep.iter().map(|&k| out.force_n[0][k]).collect() };
    let r = equivalent_roughness(&s, &ForceRecord::from_history(&uneven).map_err(err)?, &run.rec).map_err(err)?;
    let i = r.band_frequency_hz.iter().position(|f| (*f - 55.8).abs() < 1.0).ok_or("no 56 Hz band")?;
    let j = run.rough.band_frequency_hz.iter().position(|f| (*f - 55.8).abs() < 1.0).ok_or("no 56 Hz band")?;
    let d = (r.band_level_db_re_1um[i] - run.rough.band_level_db_re_1um[j]).abs();
    let equal_bands = imp.band_level_db_re_1um.len() == run.rough.band_level_db_re_1um.len();
    Ok(Outcome::new(format!("uniform: {} dB; uneven: {} dB", sig(worst, 2), sig(d, 2)), equal_bands && worst < 0.05 && d < 0.5))
}

/// Band gain [dB] of the dynamic force over the kinematic excitation (the rail-height transform of
/// the trajectory along the wheel's path), |F_N,1|² / |U_kin|² over [lo, hi], per band.
fn kinematic_gain(s: &Scenario, g: &GeometryOutput, bands: &[signal::Band]) -> Result<Vec<f64>, String> {
    let out = dynamics::run(s, g).map_err(err)?;
    let rec = receptances(s, out.hertz_constant).map_err(err)?;
    let r = equivalent_roughness(s, &ForceRecord::from_contact(&out).map_err(err)?, &rec).map_err(err)?;
    let step = g.x_m.get(1).zip(g.x_m.first()).map(|(b, a)| b - a).ok_or("empty geometry")?;
    let traj = Profile::uniform(g.x_m[0], step, g.trajectory_m.clone()).ok_or("bad trajectory")?;
    let u: Vec<f64> = out.x_m.iter().map(|x| -traj.at(*x)).collect();
    let n = (1.0 / (s.numerics.roughness.frequency_resolution * out.time_step_s)).round() as usize;
    let us = signal::fft::spectrum(&u, out.time_step_s, n);
    let fs = Spectrum { df: us.df, values: r.force_spectrum_n_s };
    Ok(bands.iter().map(|b| 10.0 * (interval_energy(&fs, b.lower, b.upper) / interval_energy(&us, b.lower, b.upper)).log10()).collect())
}

fn p2_hump(_: &Context) -> Result<Outcome, String> {
    let s = Scenario::default();
    let bands = signal::third_octave_bands(31.5, 125.0);
    let parametric = crate::geometry::contact_search(&s).map_err(err)?;
    let mut parts = Vec::new();
    let mut pass = true;
    let mut curves = Vec::new();
    for (i, (name, g)) in [("UK-like dip", synthetic::uk_like_dip()), ("parametric crossing", parametric)].iter().enumerate() {
        let gain = kinematic_gain(&s, g, &bands)?;
        let best = gain.iter().enumerate().fold((0, f64::MIN), |a, (i, l)| if *l > a.1 { (i, *l) } else { a }).0;
        pass &= bands[best].label() == "63";
        parts.push(format!("{name}: largest in the {} Hz band", bands[best].label()));
        let mut c = line(i, name, if i == 0 { LineKind::Solid } else { LineKind::Dashed }, bands.iter().zip(&gain).map(|(b, g)| (b.centre, *g)).collect());
        c.markers = true;
        curves.push(c);
    }
    let fig = figure(
        "Contact force per unit kinematic excitation, crossing rail",
        Axis::new("One-third-octave band centre [Hz]", "band_Hz", Scale::Bands, (31.5, 125.0)),
        Axis::new("|F_N,1|² / |U_kin|² [dB re 1 (N/m)²]", "gain_dB", Scale::Linear, (150.0, 200.0)),
        curves,
        &["UK-like dip", "parametric crossing"],
    );
    Ok(Outcome::new(parts.join("; "), pass).figure(fig))
}
