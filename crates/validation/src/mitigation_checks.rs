//! Checks of the track measures and the mitigation study (issue 23): a mass on a resilient element
//! against the closed form of its insertion loss, the track with a soft under-sleeper pad on a very
//! stiff halfspace against that limit, the sign pattern on the seed's soft soil, fast against full
//! mode on every track-measure preset, and a published measured range as plausibility.

use super::{dots, figure, line, reference_line, sig, signed, Check, Context, Needs, Outcome, Stage};
use crate::chain::Chain;
use crate::ground::track::TrackModel as GroundTrack;
use crate::ground::transfer::TransferSetup;
use crate::ground::layered::LayeredSoil;
use crate::plots::{Axis, LineKind, Scale};
use crate::scenario::{ElementStiffness, ResilientElement, Scenario, SoilLayer};
use crate::study::mitigate::{self as mit, Mode};
use num_complex::Complex64 as C;
use std::f64::consts::PI;

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "mitigation-sdof-insertion-loss",
        stage: Stage::Ground,
        title: "A mass on a resilient element: insertion loss against the closed form",
        reference: "physics-reference §14.2: force-excited mass m on k(1 + iη) on a rigid base against a rigid mount, IL = 20 lg |1 − (f/f0)²/(1 + iη)|, f0 = √(k/m)/2π; here stage 3's track equations at β = 0 on rigid ground, rail pads and ballast 10¹⁵ N/m², m = sleeper + both rails (1590 kg/m), an under-sleeper pad with f0 = 20 Hz and η = 0.1, 0.25",
        tolerance: "|ΔIL| ≤ 10⁻⁴ dB at 41 frequencies 1–250 Hz (the 'rigid' mount's own compliance, m ω²/k ≈ 4·10⁻⁶ at 250 Hz, gives 3.5·10⁻⁵ dB)",
        needs: Needs::Nothing,
        run: sdof,
    },
    Check {
        id: "mitigation-baseplate-two-stage",
        stage: Stage::Ground,
        title: "A resilient baseplate: the two-stage element against its closed form",
        reference: "a force-excited mass M on k₁(1 + iη) – plate m – k₂(1 + iη) on a rigid base against a rigid mount: F_T/F = k₁k₂/((k₁ + k₂ − mω²)(k₁ − Mω²) − k₁²), IL = −20 lg |F_T/F|; here stage 3's track equations at β = 0 on rigid ground, sleeper on ballast 10¹⁵ N/m², M = the rail (195 kg/m, Table 1), the resilient_baseplate preset per metre at 0.6 m: m = 25 kg/m, k₁ = 833 MN/m², k₂ = 33.3 MN/m², η = 0.15; against a rail pad of 10¹⁵ N/m²",
        tolerance: "|ΔIL| ≤ 5·10⁻⁴ dB at 41 frequencies 1–1000 Hz (the 10¹⁵ N/m² supports' own compliance, (M + m_sleeper)ω²/10¹⁵ ≈ 5.5·10⁻⁵ at 1 kHz, bounds the difference by 4.8·10⁻⁴ dB)",
        needs: Needs::Nothing,
        run: baseplate_two_stage,
    },
    Check {
        id: "mitigation-usp-stiff-halfspace",
        stage: Stage::Ground,
        title: "The track with a soft under-sleeper pad on a very stiff halfspace against the mass–spring limit",
        reference: "the closed form above generalised to the track's own mount: m = sleeper + both rails (1590 kg/m) on the ballast k_b + iωc_b (980 MN/m², 480 kN s/m²), without and with the pad k_u(1 + iη) in series, IL = 20 lg |T(k_b)/T(k_b ⊕ k_u)|, T(k) = k/(k − mω²) (→ 20 lg|1 − (f/f0)²/(1 + iη)| for a rigid ballast, drawn dotted); soft_usp preset: 66 kN/mm per sleeper at 0.6 m, η = 0.15, f0 = 41.9 Hz; stage 3's receiver displacement per unit load on both rails, 16 m away, on a halfspace of c_s = 3000 m/s, c_p = 6000 m/s, 2500 kg/m³, η = 0.02",
        tolerance: "per one-third-octave band: |IL − closed form| ≤ 0.6 dB at 4–100 Hz, ≤ 1.5 dB at 125–160 Hz (the rails on their pads, ≈ 260 Hz, stop moving as one mass with the sleeper; the rail bends; the ground is not rigid)",
        needs: Needs::Nothing,
        run: stiff_halfspace,
    },
    Check {
        id: "mitigation-slab-stiff-halfspace",
        stage: Stage::Ground,
        title: "A floating slab on a very stiff halfspace against the mass–spring limit",
        reference: "physics-reference §14.2's closed form with the slab and both rails as the mass: IL = 20 lg |1 − (f/f0)²/(1 + iη)|, f0 = √(k_s/(m_s + 2 m_r))/2π; the floating_slab preset (3400 kg/m + 2 × 195 kg/m on 6.3 MN/m², η = 0.1: f0 = 6.49 Hz) against the same slab on bearings of 10¹⁵ N/m²; stage 3's receiver displacement per unit load on both rails, 16 m away, on a halfspace of c_s = 3000 m/s, c_p = 6000 m/s, 2500 kg/m³, η = 0.02",
        tolerance: "per one-third-octave band 2–100 Hz: |IL − closed form| ≤ 0.4 dB (the rails on their pads and the ground under the rigidly mounted slab are not rigid; 0.25 dB achieved)",
        needs: Needs::Nothing,
        run: slab_stiff_halfspace,
    },
    Check {
        id: "mitigation-sign-pattern",
        stage: Stage::Trends,
        title: "Soft elements on the seed's soft soil: amplification near the new resonance, reduction above √2 times it",
        reference: "the full chain on the reference case with the soft_usp, ubm and floating_slab presets; f_r = the sleeper and rails (1590 kg/m) on the element in series with the ballast (980 MN/m²) on rigid ground: 39.7 Hz (USP), 30.9 Hz (UBM); the slab and rails (3790 kg/m) on their bearings: 6.49 Hz (slab) — upper estimates, the soil softens them",
        tolerance: "some band in [f_r/2, f_r] with IL < 0 (amplification), and IL > 0 in every band from √2 f_r to 250 Hz",
        needs: Needs::Nothing,
        run: sign_pattern,
    },
    Check {
        id: "mitigation-fast-vs-full",
        stage: Stage::Trends,
        title: "Fast mode (the baseline's equivalent roughness) against the full rerun, every track-measure preset (soft_usp, ubm, soft_rail_pads, resilient_baseplate, floating_slab)",
        reference: "crossvib mitigate --mode full on the reference case (stages 1–3 rerun with the measure)",
        tolerance: "per band within 20 dB of the baseline's highest band: |IL_fast − IL_full| ≤ 1.5 dB; overall IL and FTA L_V,max within 0.5 dB (the baseline's wheel loses contact twice at the nose, so its roughness depends somewhat on the track); the fast mode's premise check (stages 1–2 rerun: the equivalent roughness's change per band) within 1 dB of IL_fast − IL_full in those bands, and its warning silent exactly when every such band is within 1.5 dB",
        needs: Needs::Nothing,
        run: fast_vs_full,
    },
    Check {
        id: "mitigation-ubm-plausibility",
        stage: Stage::Trends,
        title: "Plausibility: an under-ballast mat against a measured insertion loss",
        reference: "Sehner et al., ASCE 2023 (as reprinted on a public document site; physics-reference §14.2): under-ballast mats on a 33 t-axle heavy-haul line, IL 15.5 dB at 63 Hz, 19.9 dB at 125 Hz — another track, soil, mat and train: plausibility, not validation",
        tolerance: "the ubm preset on the reference case (full mode): IL at 63 and 125 Hz positive and within 6 dB of the measured values",
        needs: Needs::Nothing,
        run: ubm_plausibility,
    },
];

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// 20 lg |1 − (f/f0)²/(1 + iη)|.
fn closed_form_il(f: f64, f0: f64, eta: f64) -> f64 {
    20.0 * (C::new(1.0, 0.0) - (f / f0).powi(2) / C::new(1.0, eta)).norm().log10()
}

fn log_frequencies(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64)).collect()
}

fn sdof(_: &Context) -> Result<Outcome, String> {
    let mut t = GroundTrack::from_scenario(&crate::scenario::ContinuousTrack::default());
    (t.pad_k, t.pad_c, t.ballast_k, t.ballast_c, t.ballast_mass) = (1e15, 0.0, 1e15, 0.0, 0.0);
    t.ballast_roll_k = 1e15;
    let m = t.sleeper_mass + 2.0 * t.rail_mass;
    let f0 = 20.0;
    let k = m * (2.0 * PI * f0).powi(2);
    let mut worst = 0.0f64;
    let mut curves = Vec::new();
    let fs = log_frequencies(1.0, 250.0, 41);
    for (i, eta) in [0.1, 0.25].into_iter().enumerate() {
        let with = GroundTrack { under_sleeper_pad: Some(ElementStiffness { stiffness: k, loss_factor: eta }), ..t };
        let mut got = Vec::new();
        let mut want = Vec::new();
        for &f in &fs {
            let w = 2.0 * PI * f;
            let rigid = t.solve(0.0, w, C::default(), C::default()).ground_force_s;
            let soft = with.solve(0.0, w, C::default(), C::default()).ground_force_s;
            let il = 20.0 * (rigid.norm() / soft.norm()).log10();
            let cf = closed_form_il(f, f0, eta);
            worst = worst.max((il - cf).abs());
            got.push((f, il));
            want.push((f, cf));
        }
        curves.push(line(i, &format!("stage 3 track, η = {eta}"), LineKind::Solid, got));
        curves.push(dots(i, &format!("closed form, η = {eta}"), &want.iter().step_by(2).copied().collect::<Vec<_>>()));
    }
    let fig = figure(
        "Mass on a resilient element: insertion loss (f0 = 20 Hz)",
        Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (1.0, 250.0)),
        Axis::new("Insertion loss IL [dB]", "il_dB", Scale::Linear, (-25.0, 45.0)),
        curves,
        &["η = 0.1", "η = 0.25"],
    );
    Ok(Outcome::new(format!("max |ΔIL| {} dB", sig(worst, 2)), worst <= 1e-4).figure(fig))
}

fn baseplate_two_stage(_: &Context) -> Result<Outcome, String> {
    let s = with_preset(&Scenario::default(), "resilient_baseplate")?;
    let mut rigid = GroundTrack::from_scenario(&s.track.motiv);
    (rigid.pad_k, rigid.pad_c, rigid.ballast_k, rigid.ballast_c, rigid.ballast_mass, rigid.ballast_roll_k) = (1e15, 0.0, 1e15, 0.0, 0.0, 1e15);
    let plate = GroundTrack::from_track(&s.track).baseplate.ok_or("the preset has no baseplate")?;
    let with = GroundTrack { baseplate: Some(plate), ..rigid };
    let big_m = rigid.rail_mass;
    let (mut worst, mut got, mut want) = (0.0f64, Vec::new(), Vec::new());
    for f in log_frequencies(1.0, 1000.0, 41) {
        let w = 2.0 * PI * f;
        let force = |t: &GroundTrack| t.solve(0.0, w, C::default(), C::default()).ground_force_s;
        let il = 20.0 * (force(&rigid).norm() / force(&with).norm()).log10();
        let (k1, k2) = (plate.upper.complex(), plate.lower.complex());
        let ratio = k1 * k2 / ((k1 + k2 - plate.mass * w * w) * (k1 - big_m * w * w) - k1 * k1);
        let cf = -20.0 * ratio.norm().log10();
        worst = worst.max((il - cf).abs());
        got.push((f, il));
        want.push((f, cf));
    }
    let fig = figure(
        "Resilient baseplate (two-stage element): insertion loss on a rigid base",
        Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (1.0, 1000.0)),
        Axis::new("Insertion loss IL [dB]", "il_dB", Scale::Linear, (-25.0, 45.0)),
        vec![line(0, "stage 3 track, β = 0", LineKind::Solid, got), dots(1, "closed form", &want.iter().step_by(2).copied().collect::<Vec<_>>())],
        &["crossvib", "closed form"],
    );
    Ok(Outcome::new(format!("max |ΔIL| {} dB", sig(worst, 2)), worst <= 5e-4).figure(fig))
}

/// The reference case on a very stiff halfspace.
fn stiff_scenario() -> Scenario {
    let mut s = Scenario::default();
    s.soil = vec![SoilLayer { thickness: None, dilatational_wave_speed: 6000.0, shear_wave_speed: 3000.0, density: 2500.0, loss_factor: 0.02 }];
    s
}

fn setup(s: &Scenario) -> Result<TransferSetup, String> {
    Ok(TransferSetup {
        soil: LayeredSoil::from_scenario(&s.soil, s.soil_base).map_err(err)?,
        track: GroundTrack::from_track(&s.track),
        coupling: s.track.motiv.ground_coupling,
        distance: s.receiver.distance,
        numerics: s.numerics.ground.clone(),
        rigid_ground: false,
        band: None,
    })
}

/// The receiver displacement per unit load on both rails at ω [rad/s].
fn both_rails(t: &TransferSetup, w: f64) -> Result<C, String> {
    let (r1, r2) = t.solve_receiver(w).map_err(err)?.receiver(0.0);
    Ok(r1 + r2)
}

fn with_preset(base: &Scenario, key: &str) -> Result<Scenario, String> {
    mit::preset(key).ok_or_else(|| format!("no measure preset {key}"))?.measure().apply(base)
}

fn stiff_halfspace(_: &Context) -> Result<Outcome, String> {
    let base = stiff_scenario();
    let usp = with_preset(&base, "soft_usp")?;
    let e: ResilientElement = usp.track.measures.under_sleeper_pad.ok_or("soft_usp has no pad")?;
    let k = e.stiffness_n_per_m / usp.track.measures.sleeper_spacing;
    let m = base.track.motiv.sleeper_mass + 2.0 * base.track.motiv.rail_mass;
    let f0 = (k / m).sqrt() / (2.0 * PI);
    let (a, b) = (setup(&base)?, setup(&usp)?);
    let (mut worst, mut max_db) = (0.0f64, 0.0f64);
    let (mut got, mut want, mut rigid) = (Vec::new(), Vec::new(), Vec::new());
    for band in crate::signal::third_octave_bands(4.0, 160.0) {
        let w = 2.0 * PI * band.centre;
        let il = 20.0 * (both_rails(&a, w)?.norm() / both_rails(&b, w)?.norm()).log10();
        // The mass on the ballast, without and with the pad in series: T = k/(k − mω²).
        let kb = C::new(base.track.motiv.ballast_stiffness, w * base.track.motiv.ballast_damping);
        let ku = C::new(k, k * e.loss_factor);
        let ks = kb * ku / (kb + ku);
        let t = |k: C| k / (k - m * w * w);
        let cf = 20.0 * (t(kb).norm() / t(ks).norm()).log10();
        let tol = if band.centre < 110.0 { 0.6 } else { 1.5 };
        worst = worst.max((il - cf).abs() / tol);
        max_db = max_db.max((il - cf).abs());
        got.push((band.centre, il));
        want.push((band.centre, cf));
        rigid.push((band.centre, closed_form_il(band.centre, f0, e.loss_factor)));
    }
    let fig = figure(
        "Soft under-sleeper pad on a very stiff halfspace: insertion loss at 16 m",
        Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (4.0, 160.0)),
        Axis::new("Insertion loss IL [dB]", "il_dB", Scale::Linear, (-20.0, 30.0)),
        vec![
            line(0, "stage 3, receiver", LineKind::Solid, got),
            dots(1, "mass on ballast + pad (closed form)", &want),
            reference_line("rigid ballast limit 20 lg|1 − (f/f0)²/(1 + iη)|", LineKind::Dotted, rigid),
        ],
        &["crossvib", "closed form"],
    );
    Ok(Outcome::new(format!("max |IL − closed form| {} dB (f0 = {} Hz)", sig(max_db, 2), sig(f0, 3)), worst <= 1.0).figure(fig))
}

fn slab_stiff_halfspace(_: &Context) -> Result<Outcome, String> {
    let s = with_preset(&stiff_scenario(), "floating_slab")?;
    let slab = s.track.measures.floating_slab.ok_or("floating_slab has no slab")?;
    let soft = setup(&s)?;
    let mut rigid = setup(&s)?;
    rigid.track.floating_slab = Some(crate::scenario::FloatingSlab { bearing_stiffness_n_per_m2: 1e15, ..slab });
    let m = slab.mass_kg_per_m + 2.0 * s.track.motiv.rail_mass;
    let f0 = (slab.bearing_stiffness_n_per_m2 / m).sqrt() / (2.0 * PI);
    let (mut worst, mut got, mut want) = (0.0f64, Vec::new(), Vec::new());
    for band in crate::signal::third_octave_bands(2.0, 100.0) {
        let w = 2.0 * PI * band.centre;
        let il = 20.0 * (both_rails(&rigid, w)?.norm() / both_rails(&soft, w)?.norm()).log10();
        let cf = closed_form_il(band.centre, f0, slab.loss_factor);
        worst = worst.max((il - cf).abs());
        got.push((band.centre, il));
        want.push((band.centre, cf));
    }
    let fig = figure(
        "Floating slab on a very stiff halfspace: insertion loss at 16 m",
        Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (2.0, 100.0)),
        Axis::new("Insertion loss IL [dB]", "il_dB", Scale::Linear, (-20.0, 70.0)),
        vec![line(0, "stage 3, receiver", LineKind::Solid, got), dots(1, "20 lg|1 − (f/f0)²/(1 + iη)|", &want)],
        &["crossvib", "closed form"],
    );
    Ok(Outcome::new(format!("max |IL − closed form| {} dB (f0 = {} Hz)", sig(worst, 2), sig(f0, 3)), worst <= 0.4).figure(fig))
}

/// Per-band IL of `key` on the reference case in `mode`, and the mitigation output.
fn mitigation(ctx: &Context, mode: Mode) -> Result<std::sync::Arc<mit::MitigationOutput>, String> {
    let name = format!("mitigation-{mode:?}");
    ctx.memo(&name, || {
        let measures: Vec<mit::Measure> = ["soft_usp", "ubm", "soft_rail_pads", "resilient_baseplate", "floating_slab"].iter().map(|k| mit::preset(k).map(|p| p.measure()).ok_or("no preset")).collect::<Result<_, _>>()?;
        let mut chain = Chain::default();
        let baseline = ctx.preset("reference")?;
        mit::run_against(&mut chain, &baseline, &measures, mode, "fta_lv_max_vdb").map_err(err)
    })
}

fn outcome<'a>(o: &'a mit::MitigationOutput, name: &str) -> Result<&'a mit::MeasureOutcome, String> {
    o.measures.iter().find(|m| m.name == name).ok_or_else(|| format!("no outcome for {name}"))
}

fn sign_pattern(ctx: &Context) -> Result<Outcome, String> {
    let full = mitigation(ctx, Mode::Full)?;
    let m = Scenario::default().track.motiv;
    let mass = m.sleeper_mass + 2.0 * m.rail_mass;
    let series = |a: f64, b: f64| a * b / (a + b);
    let cases = [
        ("soft_usp", series(66e6 / 0.6, m.ballast_stiffness)),
        ("ubm", series(2e7 * m.ground_interaction_width, m.ballast_stiffness)),
    ];
    let slab = with_preset(&Scenario::default(), "floating_slab")?.track.measures.floating_slab.ok_or("no slab")?;
    let cases = [cases[0], cases[1], ("floating_slab", slab.bearing_stiffness_n_per_m2 * mass / (slab.mass_kg_per_m + 2.0 * m.rail_mass))];
    let mut pass = true;
    let mut parts = Vec::new();
    let mut curves = Vec::new();
    for (i, (key, k)) in cases.into_iter().enumerate() {
        let fr = (k / mass).sqrt() / (2.0 * PI);
        let o = outcome(&full, key)?;
        let bands: Vec<(f64, f64)> = o.band_hz.iter().copied().zip(o.insertion_loss_db.iter().copied()).collect();
        let amplified = bands.iter().filter(|(f, _)| *f >= fr / 2.0 && *f <= fr).map(|(_, il)| *il).fold(f64::INFINITY, f64::min);
        let above = bands.iter().filter(|(f, _)| *f >= 2f64.sqrt() * fr).map(|(_, il)| *il).fold(f64::INFINITY, f64::min);
        pass &= amplified < 0.0 && above > 0.0;
        parts.push(format!("{key}: f_r {} Hz, lowest IL in [f_r/2, f_r] {} dB, lowest from √2 f_r {} dB", sig(fr, 3), signed(amplified, 2), signed(above, 2)));
        curves.push(line(i, key, LineKind::Solid, bands));
    }
    curves.push(reference_line("IL = 0", LineKind::Dotted, vec![(1.0, 0.0), (250.0, 0.0)]));
    let fig = figure(
        "Insertion loss on the seed's soil at 16 m (full mode)",
        Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (1.0, 250.0)),
        Axis::new("Insertion loss IL [dB]", "il_dB", Scale::Linear, (-15.0, 25.0)),
        curves,
        &["soft_usp", "ubm", "floating_slab"],
    );
    let mut out = Outcome::new(parts.join("; "), pass).figure(fig);
    for m in &full.measures {
        out = out.detail(format!("{}: overall IL {} dB", m.name, signed(m.overall_insertion_loss_db, 2)));
    }
    Ok(out)
}

fn fast_vs_full(ctx: &Context) -> Result<Outcome, String> {
    let (fast, full) = (mitigation(ctx, Mode::Fast)?, mitigation(ctx, Mode::Full)?);
    let top = full.baseline_total_db.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut pass = true;
    let mut parts = Vec::new();
    let mut curves = Vec::new();
    let mut details = Vec::new();
    for (i, m) in full.measures.iter().enumerate() {
        let f = outcome(&fast, &m.name)?;
        if f.mode != Mode::Fast || m.mode != Mode::Full {
            return Err(format!("{}: modes {:?}/{:?}", m.name, f.mode, m.mode));
        }
        let worst_band = full
            .baseline_total_db
            .iter()
            .zip(f.insertion_loss_db.iter().zip(&m.insertion_loss_db))
            .filter(|(l, _)| **l >= top - 20.0)
            .map(|(_, (a, b))| (a - b).abs())
            .fold(0.0, f64::max);
        let metric = |o: &mit::MeasureOutcome| o.metrics.iter().find(|x| x.key == "fta_lv_max_vdb").map(|x| x.after);
        let d_lv = (metric(f).ok_or("no FTA metric")? - metric(m).ok_or("no FTA metric")?).abs();
        let d_overall = (f.overall_insertion_loss_db - m.overall_insertion_loss_db).abs();
        let p = f.premise.as_ref().ok_or("fast mode without a premise check")?;
        let predicted = (0..p.band_hz.len())
            .filter(|&i| p.carries_level[i])
            .map(|i| ((f.insertion_loss_db[i] - m.insertion_loss_db[i]) - p.roughness_change_db[i]).abs())
            .fold(0.0, f64::max);
        let warned = f.warnings.iter().any(|w| w.starts_with("fast mode"));
        pass &= worst_band <= 1.5 && d_lv <= 0.5 && d_overall <= 0.5 && predicted <= 1.0 && warned == (worst_band > mit::PREMISE_TOLERANCE_DB);
        parts.push(format!("{}: bands {} dB, overall {} dB, L_V,max {} dB", m.name, sig(worst_band, 2), sig(d_overall, 2), sig(d_lv, 2)));
        details.push(format!(
            "{}: premise check — equivalent roughness moves by at most {} dB ({} Hz) in the bands that carry the level, predicting IL_fast − IL_full there within {} dB; warning {}",
            m.name,
            signed(p.max_change_db, 2),
            crate::signal::Band::containing(p.max_change_band_hz).label(),
            sig(predicted, 2),
            if warned { "issued" } else { "silent" }
        ));
        curves.push(line(i, &format!("{} full", m.name), LineKind::Solid, m.band_hz.iter().copied().zip(m.insertion_loss_db.iter().copied()).collect()));
        curves.push(dots(i, &format!("{} fast", m.name), &f.band_hz.iter().copied().zip(f.insertion_loss_db.iter().copied()).collect::<Vec<_>>()));
    }
    let fig = figure(
        "Fast (dots) and full (lines) insertion loss on the reference case",
        Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (1.0, 250.0)),
        Axis::new("Insertion loss IL [dB]", "il_dB", Scale::Linear, (-15.0, 25.0)),
        curves,
        &["soft_usp", "ubm", "soft_rail_pads", "resilient_baseplate", "floating_slab"],
    );
    let mut out = Outcome::new(format!("largest differences: {}", parts.join("; ")), pass).figure(fig);
    for d in details {
        out = out.detail(d);
    }
    Ok(out)
}

fn ubm_plausibility(ctx: &Context) -> Result<Outcome, String> {
    let full = mitigation(ctx, Mode::Full)?;
    let o = outcome(&full, "ubm")?;
    let at = |fc: f64| {
        o.band_hz.iter().position(|f| (f / fc - 1.0).abs() < 0.03).map(|i| o.insertion_loss_db[i]).ok_or_else(|| format!("no {fc} Hz band"))
    };
    let (il63, il125) = (at(63.0)?, at(125.0)?);
    let pass = il63 > 0.0 && il125 > 0.0 && (il63 - 15.5).abs() <= 6.0 && (il125 - 19.9).abs() <= 6.0;
    Ok(Outcome::new(format!("IL {} dB at 63 Hz (measured 15.5), {} dB at 125 Hz (measured 19.9)", sig(il63, 3), sig(il125, 3)), pass))
}
