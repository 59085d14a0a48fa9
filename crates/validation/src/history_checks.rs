//! Checks of the receiver time history (stage 3, issue 11 item 1): Parseval against the band levels
//! on every preset, coherent against energy addition of the two parts, and convergence in the
//! sampling rate and the record length.

use super::{figure, line, sig, Check, Context, Needs, Outcome, Stage};
use crate::ground::history::{db_ratio, energy, synthesize_with, DynamicPart, Options, Parseval};
use crate::ground::probes::dip_roughness;
use crate::ground::response::{dynamic_amplitudes, quasi_static_energy, vehicle_model, DynamicInput, GroundTransfer, TrainTransfer};
use crate::ground::{GroundOutput, TimeHistory};
use crate::plots::{Axis, LineKind, Scale};
use crate::scenario::{presets, Scenario};
use crate::signal::{band_energy, level_db, spectrum, Band};

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "time-history-parseval",
        stage: Stage::Ground,
        title: "Receiver time history: its energy is the band levels' (Parseval), on every preset",
        reference: "the band energies of stage 3 (Filon and trapezoidal integration of the same spectra in frequency), against ∫v² dt of the synthesized record; issue 11 asks 0.5 dB for the overall level",
        tolerance: "quasi-static part within 0.1 dB, dynamic part within 0.01 dB, total (parts added coherently) against the bands (parts added in energy) within 0.01 dB",
        needs: Needs::Nothing,
        run: parseval,
    },
    Check {
        id: "time-history-convergence",
        stage: Stage::Ground,
        title: "Receiver time history converges in sampling rate and record length",
        reference: "the same synthesis at twice the sampling rate and with twice the record margins (reference scenario, synthetic dip roughness)",
        tolerance: "samples at 2× the rate within 1e-10 of the peak; record margins 4 → 8 s: velocity within 5e-4 of the peak, quasi-static energy within 0.1 dB, dynamic energy within 1e-9 dB",
        needs: Needs::Nothing,
        run: convergence,
    },
];

fn history(g: &GroundOutput) -> Result<&TimeHistory, String> {
    g.time_history.as_ref().ok_or_else(|| "no time history".to_string())
}

/// Band levels [dB] of a record from its spectrum (crate scaling), with the output's T and v_ref.
fn record_levels(x: &[f64], dt: f64, g: &GroundOutput) -> Vec<f64> {
    let s = spectrum(x, dt, x.len());
    g.band_hz.iter().map(|&f| level_db(band_energy(&s, &Band::containing(f)), g.averaging_time_s, g.reference_m_per_s)).collect()
}

fn parseval(ctx: &Context) -> Result<Outcome, String> {
    let (mut e_qs, mut e_dyn, mut e_tot, mut coh) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut lines = Vec::new();
    let mut per_band = (0.0f64, 0.0f64, String::new());
    for p in presets::all() {
        let r = ctx.preset(&p.id)?;
        let g = r.ground.as_ref().ok_or_else(|| format!("{}: no ground output", p.id))?;
        // With plain-line roughness: the crossing alone's record and bands (the plain line's own
        // record has its checks, plain-line-history-parseval and plain-line-both-energy).
        let crossing_only;
        let g = match (&r.plain_line, g.time_history.as_ref()) {
            (Some(pl), Some(h)) => {
                let v = h.quasi_static_m_per_s.iter().zip(&h.dynamic_m_per_s).map(|(a, b)| a + b).collect();
                let th = TimeHistory { velocity_m_per_s: v, plain_line_m_per_s: Vec::new(), ..h.clone() };
                crossing_only = GroundOutput { total_db: pl.crossing_only_db.clone(), time_history: Some(th), ..g.clone() };
                &crossing_only
            }
            _ => g,
        };
        let h = history(g)?;
        let q = Parseval::of(g).ok_or("no time history")?;
        let (a, b, c) = (db_ratio(q.quasi_static), db_ratio(q.dynamic), db_ratio(q.total));
        e_qs = e_qs.max(a.abs());
        e_dyn = e_dyn.max(b.abs());
        e_tot = e_tot.max(c.abs());
        coh = coh.max(q.coherence_db().abs());
        // Per band: the record's band levels (its FFT, parts coherent) against the bands (in energy).
        let top = g.total_db.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let rl = record_levels(&h.velocity_m_per_s, h.dt(), g);
        let (band_diff, band_at) = g.total_db.iter().zip(&rl).zip(&g.band_hz).filter(|((l, _), _)| **l > top - 40.0).map(|((l, r), f)| ((r - l).abs(), *f)).fold((0.0f64, 0.0), |a, b| if b.0 > a.0 { b } else { a });
        if band_diff > per_band.0 {
            per_band = (band_diff, band_at, p.id.clone());
        }
        lines.push(format!(
            "{}: {} samples at {} Hz from {} s; quasi-static {} dB, dynamic {} dB, total {} dB (coherent vs energy sum of the parts {} dB)",
            p.id,
            h.t_s.len(),
            sig(1.0 / h.dt(), 5),
            sig(h.t_s[0], 4),
            sig(a, 2),
            sig(b, 2),
            sig(c, 2),
            sig(q.coherence_db(), 2)
        ));
    }
    let pass = e_qs < 0.1 && e_dyn < 0.01 && e_tot < 0.01;
    let mut out = Outcome::new(
        format!(
            "largest |ΔL| over the presets: quasi-static {} dB, dynamic {} dB, total {} dB; coherent vs energy addition {} dB",
            sig(e_qs, 2),
            sig(e_dyn, 2),
            sig(e_tot, 2),
            sig(coh, 2)
        ),
        pass,
    );
    out = out.detail(format!(
        "per band (within 40 dB of the top band): the record's FFT band levels against the bands differ by at most {} dB ({} Hz, {})",
        sig(per_band.0, 2),
        Band::containing(per_band.1).label(),
        per_band.2
    ));
    for l in lines {
        out = out.detail(l);
    }
    // The reference: band levels of the record (its FFT) against the bands, and the record itself.
    let r = ctx.preset("reference")?;
    let g = r.ground.as_ref().ok_or("reference: no ground output")?;
    let h = history(g)?;
    let dt = h.dt();
    let pts = |l: &[f64]| g.band_hz.iter().copied().zip(l.iter().copied()).filter(|(_, l)| *l > -20.0).collect::<Vec<_>>();
    let x = Axis::new("frequency [Hz]", "f_hz", Scale::Bands, (1.0, 250.0));
    let y = Axis::new("velocity level [dB re 1e-9 m/s]", "level_db", Scale::Linear, (-20.0, 100.0));
    let bands = figure(
        "Reference: band levels of the time history (FFT) against stage 3's bands",
        x,
        y,
        vec![
            line(0, "bands: total (parts in energy)", LineKind::Solid, pts(&g.total_db)),
            line(0, "record: total (parts coherent)", LineKind::Dashed, pts(&record_levels(&h.velocity_m_per_s, dt, g))),
            line(1, "bands: quasi-static", LineKind::Solid, pts(&g.quasi_static_db)),
            line(1, "record: quasi-static", LineKind::Dashed, pts(&record_levels(&h.quasi_static_m_per_s, dt, g))),
            line(2, "bands: dynamic", LineKind::Solid, pts(&g.dynamic_db)),
            line(2, "record: dynamic", LineKind::Dotted, pts(&record_levels(&h.dynamic_m_per_s, dt, g))),
        ],
        &["total", "quasi-static", "dynamic"],
    );
    let trace = |v: &[f64]| h.t_s.iter().zip(v).step_by(2).map(|(&t, &v)| (t, v * 1e3)).collect::<Vec<_>>();
    let record = figure(
        "Reference: receiver velocity over the passage (t = 0: leading wheelset at the crossing)",
        Axis::new("time [s]", "t_s", Scale::Linear, (-3.0, 5.0)),
        Axis::new("vertical velocity [mm/s]", "velocity_mm_per_s", Scale::Linear, (-1.0, 1.0)),
        vec![line(0, "total", LineKind::Solid, trace(&h.velocity_m_per_s)), line(1, "quasi-static", LineKind::Solid, trace(&h.quasi_static_m_per_s))],
        &["total", "quasi-static"],
    );
    Ok(out.figure(bands).figure(record))
}

/// The reference scenario's stage 3 with a dip roughness, synthesized with `opts`.
struct Stage3 {
    s: Scenario,
    t: GroundTransfer,
    tt: TrainTransfer,
    below: Vec<bool>,
    amplitudes: crate::ground::response::DynamicAmplitudes,
}

impl Stage3 {
    fn new() -> Result<Self, String> {
        let s = Scenario::default();
        let t = GroundTransfer::compute(&s).map_err(|e| e.to_string())?;
        let tt = TrainTransfer::compute(&t, &s).map_err(|e| e.to_string())?;
        let (_, below) = quasi_static_energy(&t, &tt, &s);
        let r = dip_roughness(1e-3, 0.3, s.speed, 0.25, 315.0);
        let input = DynamicInput { roughness: &r, contact_stiffness: 1.11e9, crossing_time_s: 0.0 };
        let amplitudes = dynamic_amplitudes(&t, &tt, &s, input, vehicle_model(&s).0.as_ref()).map_err(|e| e.to_string())?;
        Ok(Self { s, t, tt, below, amplitudes })
    }

    fn run(&self, opts: Options) -> Result<TimeHistory, String> {
        let part = DynamicPart { amplitudes: &self.amplitudes, crossing_time_s: 0.0 };
        synthesize_with(&self.t, &self.tt, &self.s, &self.below, Some(part), opts)
    }
}

/// Largest |a − b| over the samples both records hold at a's times, relative to a's peak (b's step
/// a whole fraction of a's).
fn difference(a: &TimeHistory, b: &TimeHistory, part: fn(&TimeHistory) -> &Vec<f64>) -> f64 {
    let (da, db) = (a.dt(), b.dt());
    let ratio = (da / db).round() as usize;
    let peak = part(a).iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut worst = 0.0f64;
    for (i, &t) in a.t_s.iter().enumerate() {
        let j = ((t - b.t_s[0]) / db).round();
        if j < 0.0 || (j as usize) >= b.t_s.len() || ratio == 0 {
            continue;
        }
        worst = worst.max((part(a)[i] - part(b)[j as usize]).abs());
    }
    worst / peak
}

fn convergence(_: &Context) -> Result<Outcome, String> {
    let st = Stage3::new()?;
    let base = Options::default();
    let h0 = st.run(base)?;
    let h_fs = st.run(Options { min_sampling_hz: 2.0 * (1.0 / h0.dt()), ..base })?;
    let h_len = st.run(Options { margin_s: 2.0 * base.margin_s, ..base })?;
    let total: fn(&TimeHistory) -> &Vec<f64> = |h| &h.velocity_m_per_s;
    let dynamic: fn(&TimeHistory) -> &Vec<f64> = |h| &h.dynamic_m_per_s;
    let e_fs = difference(&h0, &h_fs, dynamic);
    let e_fs_total = difference(&h0, &h_fs, total);
    let e_len = difference(&h0, &h_len, total);
    let de = |a: &TimeHistory, b: &TimeHistory, f: fn(&TimeHistory) -> &Vec<f64>| db_ratio((energy(f(a), a.dt()), energy(f(b), b.dt())));
    let dq = de(&h0, &h_len, |h| &h.quasi_static_m_per_s).abs();
    let dd = de(&h0, &h_len, |h| &h.dynamic_m_per_s).abs();
    let pass = e_fs < 1e-10 && e_fs_total < 1e-10 && e_len < 5e-4 && dq < 0.1 && dd < 1e-9;
    Ok(Outcome::new(
        format!(
            "2× sampling ({} → {} Hz): dynamic part {} of its peak, total {}; margins {} → {} s ({} → {} samples): {} of the peak, energies quasi-static {} dB, dynamic {} dB",
            sig(1.0 / h0.dt(), 4),
            sig(1.0 / h_fs.dt(), 4),
            sig(e_fs, 2),
            sig(e_fs_total, 2),
            sig(base.margin_s, 2),
            sig(2.0 * base.margin_s, 2),
            h0.t_s.len(),
            h_len.t_s.len(),
            sig(e_len, 2),
            sig(dq, 2),
            sig(dd, 2)
        ),
        pass,
    ))
}
