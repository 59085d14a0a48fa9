//! Checks of the other discrete sources (issue 25 item 3): a wheel flat's depth against its chord's
//! sagitta, a rounded flat's shape against its definition, and the speed trends of the impact
//! forces of a flat and a dipped joint against the published ones (Wu & Thompson, JSV 2002, 2003).

use super::{figure, line, sig, Check, Context, Needs, Outcome, Stage};
use crate::geometry::sources::{flat_centre_drop, flat_radial_depth};
use crate::geometry::{self};
use crate::plots::{Axis, LineKind, Scale};
use crate::scenario::{presets, FlatShape, Scenario, WheelFlat};

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "flat-depth-sagitta",
        stage: Stage::Geometry,
        title: "A new wheel flat: the wheel centre falls by the chord's sagitta",
        reference: "geometry of a chord of length l on a wheel of radius R: d = R − √(R² − l²/4) ≈ l²/(8R) (physics-reference §14.3; Wu & Thompson, JSV 251(1), 2002)",
        tolerance: "|Δd| < 1 nm against the sagitta for l = 20, 50, 100 mm; the l²/8R approximation within 0.35 % (its relative error ≈ l²/16R²: 0.30 % at 100 mm)",
        needs: Needs::Nothing,
        run: flat_depth,
    },
    Check {
        id: "rounded-flat-shape",
        stage: Stage::Geometry,
        title: "A rounded wheel flat has the cosine shape (d/2)(1 − cos 2πx/l), d = l²/(16R)",
        reference: "the rounded flat's definition (physics-reference §14.3; Wu & Thompson, JSV 251(1), 2002)",
        tolerance: "contour within 1e-12 m of the definition at 101 points; the centre's drop no deeper than the contour",
        needs: Needs::Nothing,
        run: rounded_shape,
    },
    Check {
        id: "flat-speed-trend",
        stage: Stage::Dynamics,
        title: "Wheel flats: the impact force grows about as 20 lg V and a new flat's wheel leaves the rail above a speed",
        reference: "Wu & Thompson, JSV 251(1), 2002: the impact force and noise rise about as 20 lg V, the wheel loses contact above a speed",
        tolerance: "a 50 mm rounded flat in contact (10–30 km/h): peak dynamic force (peak − P0) at 15–25 dB per decade of speed; a 50 mm new flat leaves the rail from a speed of 15–30 km/h on, at every speed above it",
        needs: Needs::Nothing,
        run: flat_speed,
    },
    Check {
        id: "joint-speed-trend",
        stage: Stage::Dynamics,
        title: "Dipped joint: the impact force grows about as 20 lg V",
        reference: "Wu & Thompson, JSV 267, 2003: the impact at rail joints rises about as 20 lg V",
        tolerance: "peak dynamic force (peak − P0) at 15–25 dB per decade of speed over 30–120 km/h (a least-squares fit)",
        needs: Needs::Nothing,
        run: joint_speed,
    },
];

fn flat_depth(_: &Context) -> Result<Outcome, String> {
    let r = Scenario::default().vehicle.wheel_radius;
    let mut worst: f64 = 0.0;
    let mut worst_approx: f64 = 0.0;
    let mut o = Outcome::new("", true);
    for l in [0.02, 0.05, 0.1] {
        let flat = WheelFlat { length_m: l, ..WheelFlat::default() };
        let got = flat_centre_drop(&flat, r, &[0.0])[0];
        let sagitta = r - (r * r - 0.25 * l * l).sqrt();
        worst = worst.max((got - sagitta).abs());
        worst_approx = worst_approx.max((l * l / (8.0 * r) / sagitta - 1.0).abs());
        o.details.push(format!("l = {} mm: centre drop {} mm, sagitta {} mm, l²/8R {} mm", l * 1e3, sig(got * 1e3, 5), sig(sagitta * 1e3, 5), sig(l * l / (8.0 * r) * 1e3, 5)));
    }
    o.value = format!("max |Δd| = {} nm; l²/8R within {} %", sig(worst * 1e9, 2), sig(worst_approx * 100.0, 2));
    o.pass = worst < 1e-9 && worst_approx < 3.5e-3;
    Ok(o)
}

fn rounded_shape(_: &Context) -> Result<Outcome, String> {
    let r = Scenario::default().vehicle.wheel_radius;
    let flat = WheelFlat { shape: FlatShape::Rounded, ..WheelFlat::default() };
    let (l, d) = (flat.length_m, flat.depth(r));
    let mut worst: f64 = 0.0;
    let mut contour = Vec::new();
    for k in 0..=100 {
        let x = l * k as f64 / 100.0;
        let want = 0.5 * d * (1.0 - (2.0 * std::f64::consts::PI * x / l).cos());
        let got = flat_radial_depth(&flat, r, x - 0.5 * l);
        worst = worst.max((got - want).abs());
        contour.push((x * 1e3, -got * 1e3));
    }
    let xs: Vec<f64> = (0..=100).map(|k| l * k as f64 / 100.0 - 0.5 * l).collect();
    let drop = flat_centre_drop(&flat, r, &xs);
    let above = xs.iter().zip(&drop).all(|(&x, &z)| z <= flat_radial_depth(&flat, r, x) + 1e-12);
    let centre: Vec<(f64, f64)> = xs.iter().zip(&drop).map(|(x, z)| ((x + 0.5 * l) * 1e3, -z * 1e3)).collect();
    let bottom = drop.iter().copied().fold(0.0, f64::max);
    let fig = figure(
        "Rounded 50 mm flat: contour and the wheel centre's drop",
        Axis::new("Position along the flat [mm]", "x_mm", Scale::Linear, (0.0, l * 1e3)),
        Axis::new("Height [mm]", "z_mm", Scale::Linear, (-1.1 * d * 1e3, 0.0)),
        vec![line(0, "contour (d/2)(1 − cos 2πx/l)", LineKind::Solid, contour), line(1, "wheel centre", LineKind::Dashed, centre)],
        &["crossvib", "crossvib"],
    );
    let mut o = Outcome::new(format!("max |Δ| = {} m; centre reaches {} % of d (the rim bridges the concave middle)", sig(worst, 2), sig(100.0 * bottom / d, 3)), worst < 1e-12 && above);
    o.details.push(format!("d = l²/16R = {} mm for l = 50 mm, R = {r} m", sig(d * 1e3, 4)));
    Ok(o.figure(fig))
}

/// (speed [km/h], peak force [N], P0 [N], lost contact) of stage 1 over `preset` at each speed.
fn scan(preset: &str, speeds_kmh: &[f64]) -> Result<Vec<(f64, f64, f64, bool)>, String> {
    let base = presets::find(preset).ok_or("no preset")?.scenario();
    let g = geometry::stage(&base).map_err(|e| e.to_string())?;
    speeds_kmh
        .iter()
        .map(|&v| {
            let s = Scenario { speed: v / 3.6, ..base.clone() };
            let c = crate::dynamics::run(&s, &g).map_err(|e| e.to_string())?;
            Ok((v, c.peak_force_n, c.static_wheel_load_n, !c.loss_of_contact.is_empty()))
        })
        .collect()
}

/// Least-squares slope of 20 lg(peak − P0) against lg V [dB per decade].
fn slope_db_per_decade(rows: &[(f64, f64, f64, bool)]) -> f64 {
    let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.0.log10(), 20.0 * (r.1 - r.2).max(1.0).log10())).collect();
    let n = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

fn trend_figure(what: &str, rows: &[(f64, f64, f64, bool)]) -> crate::plots::Figure {
    let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.0, (r.1 - r.2) / 1e3)).collect();
    figure(
        &format!("{what}: peak dynamic force against speed"),
        Axis::new("Speed [km/h]", "speed_kmh", Scale::Log, (8.0, 130.0)),
        Axis::new("Peak force − P0 [kN]", "force_kn", Scale::Log, (10.0, 1000.0)),
        vec![line(0, "stage 1", LineKind::Solid, pts)],
        &["crossvib"],
    )
}

fn detail(o: &mut Outcome, what: &str, rows: &[(f64, f64, f64, bool)]) {
    for r in rows {
        o.details.push(format!("{what}, {} km/h: peak {} kN ({} P0){}", r.0, sig(r.1 / 1e3, 3), sig(r.1 / r.2, 3), if r.3 { ", loses contact" } else { "" }));
    }
}

fn flat_speed(_: &Context) -> Result<Outcome, String> {
    let rounded = scan("rounded-flat-50mm-80kmh", &[10.0, 15.0, 20.0, 30.0])?;
    let new = scan("wheel-flat-50mm-80kmh", &[10.0, 15.0, 20.0, 30.0, 45.0, 60.0, 80.0, 100.0, 120.0])?;
    let slope = slope_db_per_decade(&rounded);
    let in_contact = rounded.iter().all(|r| !r.3);
    let onset = new.iter().find(|r| r.3).map_or(f64::NAN, |r| r.0);
    let stays_off = new.iter().filter(|r| r.0 >= onset).all(|r| r.3);
    let mut o = Outcome::new(
        format!("rounded flat in contact: {} dB/decade; new flat leaves the rail from {onset} km/h", sig(slope, 3)),
        (15.0..=25.0).contains(&slope) && in_contact && (15.0..=30.0).contains(&onset) && stays_off,
    );
    detail(&mut o, "rounded", &rounded);
    detail(&mut o, "new", &new);
    Ok(o.figure(trend_figure("50 mm new flat", &new)).figure(trend_figure("50 mm rounded flat", &rounded)))
}

fn joint_speed(_: &Context) -> Result<Outcome, String> {
    let rows = scan("dipped-joint", &[30.0, 45.0, 60.0, 80.0, 100.0, 120.0])?;
    let slope = slope_db_per_decade(&rows);
    let mut o = Outcome::new(format!("slope {} dB/decade", sig(slope, 3)), (15.0..=25.0).contains(&slope));
    detail(&mut o, "dipped joint", &rows);
    Ok(o.figure(trend_figure("Dipped joint", &rows)))
}
