//! Checks of the whole chain on the presets: the seed's trends (Fig. 4a–f, contact forces and ground
//! levels) and the ballast study carried through to the ground.

use super::roughness_checks::force_figure;
use super::{sig, Check, Context, Needs, Outcome, Stage};
use crate::ground::GroundOutput;
use crate::plots::ForceAxis;
use crate::results::Results;
use std::sync::Arc;

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "trend-speed-force",
        stage: Stage::Trends,
        title: "Seed Fig. 4a: the peak contact force rises from 80 to 160 km/h",
        reference: "seed §5: \"an increase in vehicle speed from 80 to 160 km/h corresponds to an increase in the peak contact force\"",
        tolerance: "peak at 160 km/h > 1.2 × peak at 80 km/h (presets `reference`, `speed-160`)",
        needs: Needs::Nothing,
        run: trend_speed,
    },
    Check {
        id: "trend-speed-ground",
        stage: Stage::Trends,
        title: "Seed Fig. 4b: 160 km/h raises the lowest bands, not the P2 band",
        reference: "seed §5: the low-frequency levels rise through the quasi-static response; the levels around the P2 resonance (≈ 60 Hz) fall because the wheel drops less deep",
        tolerance: "bands ≤ 8 Hz: more energy and ≥ 80 % of them higher, every one higher where the quasi-static part dominates; the 63 Hz band not higher",
        needs: Needs::Nothing,
        run: trend_speed_ground,
    },
    Check {
        id: "trend-worn-force",
        stage: Stage::Trends,
        title: "Seed Fig. 4c: the hollow-worn wheel raises the contact force",
        reference: "seed §5: \"wheel wear can increase the contact forces\"",
        tolerance: "peak with the worn wheel > peak with the new S1002 (presets `worn-wheel`, `reference`)",
        needs: Needs::Nothing,
        run: trend_worn,
    },
    Check {
        id: "trend-worn-ground",
        stage: Stage::Trends,
        title: "Seed Fig. 4d: the worn wheel raises the levels over a wide range",
        reference: "seed §5: \"wheel wear can increase … the vibration levels in the free field for a wide range of frequencies\"",
        tolerance: "16–125 Hz: more than half of the bands higher and more energy",
        needs: Needs::Nothing,
        run: trend_worn_ground,
    },
    Check {
        id: "trend-crossing-force",
        stage: Stage::Trends,
        title: "Seed Fig. 4e: the crossing design changes the contact force",
        reference: "seed §5 (crossing type) and physics-reference §6.1: a shallower dip (1:15) lowers the impact, a steeper one raises it",
        tolerance: "peak 1:15 < peak 1:9.25 < peak of the steep dip (presets `crossing-1-15`, `reference`, `crossing-steep`)",
        needs: Needs::Nothing,
        run: trend_crossing,
    },
    Check {
        id: "trend-crossing-ground",
        stage: Stage::Trends,
        title: "Seed Fig. 4f: the crossing design changes the levels at 16–125 Hz",
        reference: "seed §5: the crossing type affects forces and levels, and the two need not move together (there, higher forces but lower levels at 16–125 Hz)",
        tolerance: "the steep dip raises the 16–125 Hz energy by > 1 dB",
        needs: Needs::Nothing,
        run: trend_crossing_ground,
    },
    Check {
        id: "trend-crossing-short-ramp",
        stage: Stage::Trends,
        title: "Seed Fig. 4e–f: a crossing type with a higher contact force and lower levels at 16–125 Hz",
        reference: "seed §5: the second crossing type \"seems to have increased the contact forces, [but] the predicted vibration levels are lower between 16 and 125 Hz, where the dynamic contribution in the total response is significant\"",
        tolerance: "preset `crossing-short-ramp` against `reference`: peak force > 1.1 ×, 16–125 Hz energy lower by > 3 dB, at least 8 of the 10 bands 16–125 Hz not higher, and the 160–250 Hz energy higher (where the sharper impact's energy went)",
        needs: Needs::Nothing,
        run: trend_short_ramp,
    },
    Check {
        id: "trailing-impact",
        stage: Stage::Trends,
        title: "The trailing move also meets an impact",
        reference: "physics-reference §9.2: the trailing move impacts the wing rail after leaving the nose (usually milder than facing)",
        tolerance: "peak > 2 P0 (preset `trailing`)",
        needs: Needs::Nothing,
        run: trailing,
    },
    Check {
        id: "ballast-ground",
        stage: Stage::Trends,
        title: "Ballast ×0.5/×2 of the stage-1 track and the ground levels",
        reference: "seed §4.2: the equivalent roughness hardly depends on the track stiffness, so neither do the predicted levels (while the wheel keeps contact)",
        tolerance: "ballast ×0.5 within 1 dB of ×1 in every band 16–125 Hz; ×2 within 6 dB (the wheel leaves the nose on the stiffer track)",
        needs: Needs::Nothing,
        run: ballast_ground,
    },
];

fn peak(r: &Results) -> Result<f64, String> {
    r.contact.as_ref().map(|c| c.peak_force_n).ok_or_else(|| "no stage-1 output".to_string())
}

fn presets(ctx: &Context, ids: &[&str]) -> Result<Vec<Arc<Results>>, String> {
    ids.iter().map(|id| ctx.preset(id)).collect()
}

const FORCE_RANGE: (f64, f64) = (-0.2, 0.9);

fn trend_speed(ctx: &Context) -> Result<Outcome, String> {
    let r = presets(ctx, &["reference", "speed-160"])?;
    let (a, b) = (peak(&r[0])?, peak(&r[1])?);
    let data: Vec<&Results> = r.iter().map(|x| x.as_ref()).collect();
    let fig = force_figure(&data, &["80 km/h", "160 km/h"], "Seed Fig. 4a: contact force on the crossing rail, 80 vs 160 km/h", ForceAxis::Position, FORCE_RANGE);
    Ok(Outcome::new(format!("{} kN at 80 km/h, {} kN at 160 km/h (×{})", sig(a / 1e3, 3), sig(b / 1e3, 3), sig(b / a, 3)), b > 1.2 * a).figure(fig))
}

fn trend_worn(ctx: &Context) -> Result<Outcome, String> {
    let r = presets(ctx, &["reference", "worn-wheel"])?;
    let (a, b) = (peak(&r[0])?, peak(&r[1])?);
    let data: Vec<&Results> = r.iter().map(|x| x.as_ref()).collect();
    let fig = force_figure(&data, &["new S1002", "hollow-worn"], "Seed Fig. 4c: contact force on the crossing rail, new vs worn wheel", ForceAxis::Position, FORCE_RANGE);
    Ok(Outcome::new(format!("{} kN new, {} kN worn (×{})", sig(a / 1e3, 3), sig(b / 1e3, 3), sig(b / a, 3)), b > a).figure(fig))
}

fn trend_crossing(ctx: &Context) -> Result<Outcome, String> {
    let r = presets(ctx, &["reference", "crossing-1-15", "crossing-steep"])?;
    let (a, b, c) = (peak(&r[0])?, peak(&r[1])?, peak(&r[2])?);
    let data: Vec<&Results> = r.iter().map(|x| x.as_ref()).collect();
    let fig = force_figure(&data, &["1:9.25 (reference)", "1:15", "steep dip"], "Seed Fig. 4e: contact force on the crossing rail, three crossing designs", ForceAxis::Position, FORCE_RANGE);
    Ok(Outcome::new(format!("1:15 {} kN < 1:9.25 {} kN < steep {} kN", sig(b / 1e3, 3), sig(a / 1e3, 3), sig(c / 1e3, 3)), b < a && a < c).figure(fig))
}

fn trailing(ctx: &Context) -> Result<Outcome, String> {
    let r = ctx.preset("trailing")?;
    let p0 = r.scenario.static_wheel_load();
    let p = peak(&r)?;
    Ok(Outcome::new(format!("{} kN = {} P0", sig(p / 1e3, 3), sig(p / p0, 3)), p > 2.0 * p0))
}

pub(super) fn ground_of(ctx: &Context, id: &str) -> Result<(Arc<crate::results::Results>, GroundOutput), String> {
    let r = ctx.preset(id)?;
    let g = r.ground.clone().ok_or_else(|| format!("{id}: no ground output"))?;
    Ok((r, g))
}

fn totals_figure(data: &[&crate::results::Results], labels: &[&str], title: &str) -> crate::plots::Figure {
    let style = crate::plots::PlotStyle { labels: labels.iter().map(|s| s.to_string()).collect(), ..Default::default() };
    let mut f = crate::plots::ground_figure(data, &style);
    f.curves.retain(|c| c.series == "total");
    f.title = title.into();
    f
}

fn energy(levels: &[f64]) -> f64 {
    levels.iter().map(|l| 10f64.powf(l / 10.0)).sum()
}

fn band_energy_db(g: &GroundOutput, lo: f64, hi: f64) -> f64 {
    10.0 * energy(&g.band_hz.iter().zip(&g.total_db).filter(|(f, _)| **f > lo && **f < hi).map(|(_, l)| *l).collect::<Vec<_>>()).log10()
}

fn trend_speed_ground(ctx: &Context) -> Result<Outcome, String> {
    let ((r0, slow), (r1, fast)) = (ground_of(ctx, "reference")?, ground_of(ctx, "speed-160")?);
    let low: Vec<usize> = (0..slow.band_hz.len()).filter(|&i| slow.band_hz[i] < 9.0).collect();
    let (es, ef) = (energy(&low.iter().map(|&i| slow.total_db[i]).collect::<Vec<_>>()), energy(&low.iter().map(|&i| fast.total_db[i]).collect::<Vec<_>>()));
    let rising = low.iter().filter(|&&i| fast.total_db[i] > slow.total_db[i]).count();
    let qs_ok = low.iter().all(|&i| fast.quasi_static_below_noise[i] || fast.quasi_static_db[i] <= fast.dynamic_db[i] || fast.total_db[i] > slow.total_db[i]);
    let p2 = (0..slow.band_hz.len()).find(|&i| (slow.band_hz[i] - 63.1).abs() < 1.0).ok_or("no 63 Hz band")?;
    let pass = ef > es && rising * 10 >= low.len() * 8 && qs_ok && fast.total_db[p2] <= slow.total_db[p2];
    let fig = totals_figure(&[&r0, &r1], &["80 km/h", "160 km/h"], "Seed Fig. 4b: ground vibration at 16 m, 80 vs 160 km/h");
    Ok(Outcome::new(
        format!("≤ 8 Hz: {} → {} dB, {rising} of {} bands higher; 63 Hz: {} → {} dB", sig(10.0 * es.log10(), 3), sig(10.0 * ef.log10(), 3), low.len(), sig(slow.total_db[p2], 3), sig(fast.total_db[p2], 3)),
        pass,
    )
    .figure(fig))
}

fn trend_worn_ground(ctx: &Context) -> Result<Outcome, String> {
    let ((r0, new), (r1, worn)) = (ground_of(ctx, "reference")?, ground_of(ctx, "worn-wheel")?);
    let bands: Vec<usize> = (0..new.band_hz.len()).filter(|&i| new.band_hz[i] > 15.0 && new.band_hz[i] < 130.0).collect();
    let higher = bands.iter().filter(|&&i| worn.total_db[i] > new.total_db[i]).count();
    let (en, ew) = (band_energy_db(&new, 15.0, 130.0), band_energy_db(&worn, 15.0, 130.0));
    let fig = totals_figure(&[&r0, &r1], &["new S1002", "hollow-worn"], "Seed Fig. 4d: ground vibration at 16 m, new vs worn wheel");
    Ok(Outcome::new(format!("{higher} of {} bands higher; 16–125 Hz {} → {} dB", bands.len(), sig(en, 3), sig(ew, 3)), 2 * higher > bands.len() && ew > en).figure(fig))
}

fn trend_crossing_ground(ctx: &Context) -> Result<Outcome, String> {
    let ((r0, a), (r1, b), (r2, c)) = (ground_of(ctx, "reference")?, ground_of(ctx, "crossing-1-15")?, ground_of(ctx, "crossing-steep")?);
    let (ea, eb, ec) = (band_energy_db(&a, 15.0, 130.0), band_energy_db(&b, 15.0, 130.0), band_energy_db(&c, 15.0, 130.0));
    let peak = |r: &crate::results::Results| r.contact.as_ref().map(|c| c.peak_force_n).unwrap_or(f64::NAN);
    let fig = totals_figure(&[&r0, &r1, &r2], &["1:9.25 (reference)", "1:15", "steep dip"], "Seed Fig. 4f: ground vibration at 16 m, three crossing designs");
    Ok(Outcome::new(format!("16–125 Hz: 1:9.25 {} dB, 1:15 {} dB, steep {} dB", sig(ea, 3), sig(eb, 3), sig(ec, 3)), ec > ea + 1.0)
        .detail(format!(
            "peak forces 1:9.25 {} kN, 1:15 {} kN, steep {} kN: the 1:15 crossing {} the peak force and {} the 16–125 Hz level — the peak force alone does not rank the ground vibration, as the seed also found",
            sig(peak(&r0) / 1e3, 3),
            sig(peak(&r1) / 1e3, 3),
            sig(peak(&r2) / 1e3, 3),
            if peak(&r1) < peak(&r0) { "lowers" } else { "raises" },
            if eb < ea { "lowers" } else { "raises" }
        ))
        .figure(fig))
}

fn trend_short_ramp(ctx: &Context) -> Result<Outcome, String> {
    let ((r0, a), (r1, b)) = (ground_of(ctx, "reference")?, ground_of(ctx, "crossing-short-ramp")?);
    let (p0, p1) = (peak(&r0)?, peak(&r1)?);
    let (ea, eb) = (band_energy_db(&a, 15.0, 130.0), band_energy_db(&b, 15.0, 130.0));
    let (ha, hb) = (band_energy_db(&a, 150.0, 260.0), band_energy_db(&b, 150.0, 260.0));
    let bands: Vec<usize> = (0..a.band_hz.len()).filter(|&i| a.band_hz[i] > 15.0 && a.band_hz[i] < 130.0).collect();
    let not_higher = bands.iter().filter(|&&i| b.total_db[i] <= a.total_db[i] + 0.05).count();
    let dip = |r: &Results| r.geometry.as_ref().and_then(|g| g.dip.as_ref()).map(|d| d.dip_depth_m * 1e3).unwrap_or(f64::NAN);
    let pass = p1 > 1.1 * p0 && eb < ea - 3.0 && not_higher >= 8 && bands.len() == 10 && hb > ha;
    let data = [r0.as_ref(), r1.as_ref()];
    let labels = ["reference (nose ramp 0.325 m)", "short nose ramp (0.20 m)"];
    let forces = force_figure(&data, &labels, "Seed Fig. 4e: contact force, reference vs short nose ramp", ForceAxis::Position, FORCE_RANGE);
    let levels = totals_figure(&data, &labels, "Seed Fig. 4f: ground vibration at 16 m, reference vs short nose ramp");
    Ok(Outcome::new(
        format!(
            "peak {} → {} kN (×{}); 16–125 Hz {} → {} dB, {not_higher} of {} bands not higher; 160–250 Hz {} → {} dB",
            sig(p0 / 1e3, 3),
            sig(p1 / 1e3, 3),
            sig(p1 / p0, 3),
            sig(ea, 3),
            sig(eb, 3),
            bands.len(),
            sig(ha, 3),
            sig(hb, 3)
        ),
        pass,
    )
    .detail(format!(
        "dip depth {} → {} mm: the nose takes the wheel sooner, so the wheel falls less deep (less P2 excitation near 60 Hz) but lands more steeply (a sharper, higher P1 peak whose energy lies above 125 Hz)",
        sig(dip(&r0), 3),
        sig(dip(&r1), 3)
    ))
    .figure(forces)
    .figure(levels))
}

fn ballast_ground(ctx: &Context) -> Result<Outcome, String> {
    let ((r0, a), (r1, h), (r2, d)) = (ground_of(ctx, "reference")?, ground_of(ctx, "ballast-half")?, ground_of(ctx, "ballast-double")?);
    let spread = |o: &GroundOutput| (0..a.band_hz.len()).filter(|&i| a.band_hz[i] > 15.0 && a.band_hz[i] < 130.0).map(|i| (o.total_db[i] - a.total_db[i]).abs()).fold(0.0, f64::max);
    let (sh, sd) = (spread(&h), spread(&d));
    let fig = totals_figure(&[&r0, &r1, &r2], &["ballast ×1", "ballast ×0.5", "ballast ×2"], "Ground vibration at 16 m for ballast ×0.5, ×1, ×2 of the stage-1 track");
    Ok(Outcome::new(format!("16–125 Hz: ×0.5 within {} dB, ×2 within {} dB", sig(sh, 2), sig(sd, 2)), sh < 1.0 && sd < 6.0)
        .detail("×2 differs more because the wheel leaves the nose for about 9 ms on the stiffer track (see `ballast-parametric`): the seed's insensitivity holds while contact is kept")
        .figure(fig))
}
