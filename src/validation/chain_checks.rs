//! Checks of the whole chain on the presets (the seed's trends, Fig. 4) and of the soil's wave speeds
//! behind the speed warning.

use super::roughness_checks::force_figure;
use super::{dots, figure, line, sig, Check, Context, Needs, Outcome, Stage};
use crate::plots::{Axis, ForceAxis, LineKind, Scale};
use crate::results::Results;
use crate::scenario::SoilLayer;
use std::sync::Arc;

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "rayleigh-equation",
        stage: Stage::Ground,
        title: "Rayleigh-wave speed of a homogeneous halfspace",
        reference: "root of the Rayleigh equation: c_R/c_S = 0.919402 for ν = 0.25 (physics-reference §13); Viktorov's approximation (0.87 + 1.12 ν)/(1 + ν) for ν = 0 … 0.45",
        tolerance: "ν = 0.25 within 1e-6; the approximation within 0.5 %",
        needs: Needs::Nothing,
        run: rayleigh,
    },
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
        id: "trend-worn-force",
        stage: Stage::Trends,
        title: "Seed Fig. 4c: the hollow-worn wheel raises the contact force",
        reference: "seed §5: \"wheel wear can increase the contact forces\"",
        tolerance: "peak with the worn wheel > peak with the new S1002 (presets `worn-wheel`, `reference`)",
        needs: Needs::Nothing,
        run: trend_worn,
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
        id: "trailing-impact",
        stage: Stage::Trends,
        title: "The trailing move also meets an impact",
        reference: "physics-reference §9.2: the trailing move impacts the wing rail after leaving the nose (usually milder than facing)",
        tolerance: "peak > 2 P0 (preset `trailing`)",
        needs: Needs::Nothing,
        run: trailing,
    },
];

fn rayleigh(_: &Context) -> Result<Outcome, String> {
    let layer = |nu: f64| {
        let cs = 100.0;
        let cp = cs * ((2.0 - 2.0 * nu) / (1.0 - 2.0 * nu)).sqrt();
        SoilLayer { dilatational_wave_speed: cp, shear_wave_speed: cs, ..SoilLayer::default() }
    };
    let quarter = layer(0.25).rayleigh_wave_speed() / 100.0;
    let e = (quarter - 0.919402).abs();
    let mut worst = 0.0f64;
    let (mut exact, mut approx) = (Vec::new(), Vec::new());
    for i in 0..=9 {
        let nu = 0.05 * i as f64;
        let r = layer(nu).rayleigh_wave_speed() / 100.0;
        let v = (0.87 + 1.12 * nu) / (1.0 + nu);
        worst = worst.max((r / v - 1.0).abs());
        exact.push((nu, r));
        approx.push((nu, v));
    }
    let seed: Vec<String> = crate::scenario::Scenario::default().soil.iter().map(|l| format!("{} m/s", sig(l.rayleigh_wave_speed(), 3))).collect();
    let fig = figure(
        "Rayleigh-wave speed over shear-wave speed against Poisson's ratio",
        Axis::new("Poisson's ratio ν", "nu", Scale::Linear, (0.0, 0.45)),
        Axis::new("c_R / c_S", "cr_over_cs", Scale::Linear, (0.85, 0.96)),
        vec![line(0, "Rayleigh equation (crossvib)", LineKind::Solid, exact), dots(1, "Viktorov's approximation", &approx), dots(2, "0.919402 at ν = 0.25", &[(0.25, 0.919402)])],
        &["crossvib", "approximation", "reference"],
    );
    Ok(Outcome::new(format!("c_R/c_S = {} at ν = 0.25 (|Δ| = {}); approximation within {} %", sig(quarter, 7), sig(e, 2), sig(100.0 * worst, 2)), e < 1e-6 && worst < 0.005)
        .detail(format!("seed soil, layer by layer: c_R = {}", seed.join(", ")))
        .figure(fig))
}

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
