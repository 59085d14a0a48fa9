//! Checks of the geometry stage: S1002 against its published pieces, the facing fall rate against
//! tan γ / N, and (with CONTACT's test bank) the measured UK crossing and profile files.

use super::{dots, figure, line, sig, Check, Context, Needs, Outcome, Stage};
use crate::geometry::{self, rail, s1002, simpack, slices, DipDescriptors, GeometryOutput};
use crate::plots::{Axis, LineKind, Scale};
use crate::scenario::{presets, CrossingGeometry, Scenario, SlicedCrossing, WheelProfile};
use std::sync::Arc;

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "s1002-spot-values",
        stage: Stage::Geometry,
        title: "S1002 wheel profile at its spot values",
        reference: "EN 13715 S1002 pieces, independent spot values of physics-reference §6.4 [C]",
        tolerance: "|Δf| < 0.006 mm at s = 0, 20, 60, −20, −30, −55, −70 mm",
        needs: Needs::Nothing,
        run: s1002_spots,
    },
    Check {
        id: "facing-fall-rate",
        stage: Stage::Geometry,
        title: "Facing move: the wheel falls at tan γ / N along the wing rail",
        reference: "kinematics of the diverging wing rail, physics-reference §6.1: S1002's 1:15 outer tread gives 7.2 mrad on 1:9.25, 4.4 mrad on 1:15",
        tolerance: "|Δ| < 0.3 mrad (slope over the last 10 mm before the transfer)",
        needs: Needs::Nothing,
        run: facing_fall_rate,
    },
    Check {
        id: "new-crossing-dip",
        stage: Stage::Geometry,
        title: "The parametric default has the dip of a new crossing",
        reference: "typical new crossings, physics-reference §6.1 [K]: total dip angle 10–20 mrad, depth 0.5–2 mm",
        tolerance: "inside both ranges",
        needs: Needs::Nothing,
        run: new_crossing_dip,
    },
    Check {
        id: "uk-slices",
        stage: Stage::Geometry,
        title: "The measured UK crossing 56E1-R245-1:9.25 is read as published",
        reference: "CONTACT test bank `uk_crossing.slcs`, physics-reference §6.3: 148 slices from −75 m to +50 m, nose first at ≈ 0.12 m",
        tolerance: "148 slices, ends −75 and 50 m; nose tip within 5 mm of 0.119 m",
        needs: Needs::Testbank,
        run: uk_slices,
    },
    Check {
        id: "uk-dip-agreement",
        stage: Stage::Geometry,
        title: "Measured UK crossing vs the parametric default: the same dip",
        reference: "the kinematic trajectory of a new S1002 over the measured UK slices (CONTACT test bank), from the same contact search",
        tolerance: "dip depth and rise within 0.15 mm; transfer and dip start within 25 mm; both dips 10–20 mrad and 0.5–2 mm deep",
        needs: Needs::Testbank,
        run: uk_dip,
    },
    Check {
        id: "uk-facing-slope",
        stage: Stage::Geometry,
        title: "Measured UK crossing: facing fall rate tan γ / N",
        reference: "1/15 / 9.25 = 7.21 mrad (physics-reference §6.1)",
        tolerance: "within 5 %",
        needs: Needs::Testbank,
        run: uk_slope,
    },
    Check {
        id: "s1002-point-file",
        stage: Stage::Geometry,
        title: "CONTACT's S1002 point file matches the analytic pieces",
        reference: "`MBench_S1002_v3.prw` (CONTACT test bank), stored mirrored y = −s",
        tolerance: "max |Δf| < 0.01 mm",
        needs: Needs::Testbank,
        run: s1002_file,
    },
    Check {
        id: "uic60-point-file",
        stage: Stage::Geometry,
        title: "CONTACT's UIC60 rail matches the 60E1 arcs",
        reference: "`MBench_UIC60_v3.prr` (canted 1:40) against the R300/R80/R13 arcs of physics-reference §6.5",
        tolerance: "max |Δz| < 0.01 mm over |y| < 35 mm after removing the cant",
        needs: Needs::Testbank,
        run: uic60_file,
    },
    Check {
        id: "measured-worn-wheel",
        stage: Stage::Geometry,
        title: "A measured hollow-worn wheel lands later and deeper",
        reference: "`worn_high_mileage.prw` (CONTACT test bank) against the new S1002: the false flange holds the wheel on the wing rail (physics-reference §6.2)",
        tolerance: "transfer > 50 mm later, dip > 0.5 mm deeper",
        needs: Needs::Testbank,
        run: worn_file,
    },
];

fn s1002_spots(_: &Context) -> Result<Outcome, String> {
    let cases = [(0.0, 0.0), (20.0, -0.312), (60.0, -2.636), (-20.0, 1.597), (-30.0, 3.92), (-55.0, 28.0), (-70.0, 9.52)];
    let mut worst = 0.0f64;
    let mut pts = Vec::new();
    for (s, f) in cases {
        let got = s1002::s1002(s * 1e-3).ok_or("s outside the profile")? * 1e3;
        worst = worst.max((got - f).abs());
        pts.push((s, -f));
    }
    let curve: Vec<(f64, f64)> = (0..=1300).filter_map(|i| {
        let s = -0.070 + i as f64 * 1e-4;
        s1002::s1002(s).map(|f| (s * 1e3, -f * 1e3))
    }).collect();
    let fig = figure(
        "S1002: crossvib's profile and the reference spot values",
        Axis::new("Lateral coordinate s [mm], flange side −", "s_mm", Scale::Linear, (-70.0, 60.0)),
        Axis::new("−f, radius change [mm]", "minus_f_mm", Scale::Linear, (-30.0, 5.0)),
        vec![line(0, "S1002 (crossvib)", LineKind::Solid, curve), dots(1, "spot values (§6.4)", &pts)],
        &["crossvib", "reference"],
    );
    Ok(Outcome::new(format!("max |Δf| = {} mm", sig(worst, 2)), worst < 6e-3).figure(fig))
}

fn dip_of(id: &str) -> Result<DipDescriptors, String> {
    let s = presets::find(id).ok_or("no preset")?.scenario();
    geometry::contact_search(&s).map_err(|e| e.to_string())?.dip.ok_or_else(|| format!("{id}: no transfer"))
}

fn facing_fall_rate(_: &Context) -> Result<Outcome, String> {
    let mut o = Outcome::new("", true);
    let mut parts = Vec::new();
    for (id, n) in [("reference", 9.25), ("crossing-1-15", 15.0)] {
        let d = dip_of(id)?;
        let want = 1.0 / 15.0 / n;
        let got = d.down_slope_at_transfer_rad;
        o.pass &= (got - want).abs() < 0.3e-3;
        parts.push(format!("1:{}: {} mrad (tan γ/N = {} mrad)", sig(n, 3), sig(got * 1e3, 3), sig(want * 1e3, 3)));
    }
    o.value = parts.join("; ");
    Ok(o)
}

fn new_crossing_dip(_: &Context) -> Result<Outcome, String> {
    let d = dip_of("reference")?;
    let pass = (0.010..0.020).contains(&d.total_dip_angle_rad) && (0.0005..0.002).contains(&d.dip_depth_m);
    Ok(Outcome::new(format!("total dip angle {} mrad, depth {} mm", sig(d.total_dip_angle_rad * 1e3, 3), sig(d.dip_depth_m * 1e3, 3)), pass)
        .detail(format!("transfer at x = {} m, rise onto the nose {} mm", sig(d.transfer_x_m, 3), sig(d.rise_m * 1e3, 3))))
}

/// The UK slices of the test bank, parsed once.
fn uk_sliced(ctx: &Context) -> Result<Arc<SlicedCrossing>, String> {
    ctx.memo("uk-slices", || {
        let text = ctx.testbank_file("uk_crossing.slcs")?;
        let imported = slices::parse_slcs(&text, slices::SliceUnits::Auto, &mut |name| ctx.testbank_file(name)).map_err(|e| e.to_string())?;
        if !imported.notes.is_empty() {
            return Err(format!("notes while reading the slices: {:?}", imported.notes));
        }
        Ok(imported.value)
    })
}

/// The contact search over the UK slices, once.
fn uk_geometry(ctx: &Context) -> Result<Arc<GeometryOutput>, String> {
    ctx.memo("uk-geometry", || {
        let mut s = Scenario::default();
        s.crossing.geometry = CrossingGeometry::Slices((*uk_sliced(ctx)?).clone());
        geometry::contact_search(&s).map_err(|e| e.to_string())
    })
}

fn design_geometry(ctx: &Context) -> Result<Arc<GeometryOutput>, String> {
    ctx.memo("design-geometry", || geometry::contact_search(&Scenario::default()).map_err(|e| e.to_string()))
}

fn uk_slices(ctx: &Context) -> Result<Outcome, String> {
    let sl = uk_sliced(ctx)?;
    let g = uk_geometry(ctx)?;
    let tip = g.nose_tip_x_m.ok_or("no nose tip found")?;
    let (first, last) = (sl.positions.first().copied().unwrap_or(f64::NAN), sl.positions.last().copied().unwrap_or(f64::NAN));
    let pass = sl.positions.len() == 148 && first == -75.0 && last == 50.0 && (tip - 0.119).abs() < 0.005;
    Ok(Outcome::new(format!("{} slices from {} to {} m; nose first at {} m", sl.positions.len(), sig(first, 3), sig(last, 3), sig(tip, 3)), pass))
}

fn uk_dip(ctx: &Context) -> Result<Outcome, String> {
    let (uk, de) = (uk_geometry(ctx)?, design_geometry(ctx)?);
    let a = uk.dip.as_ref().ok_or("UK: no transfer")?;
    let b = de.dip.as_ref().ok_or("design: no transfer")?;
    let (dd, dt, dr, ds) = (
        (a.dip_depth_m - b.dip_depth_m).abs(),
        (a.transfer_x_m - b.transfer_x_m).abs(),
        (a.rise_m - b.rise_m).abs(),
        (a.dip_start_x_m - b.dip_start_x_m).abs(),
    );
    // Both are realistic dips of a new crossing (physics-reference §6.1: 10–20 mrad, 0.5–2 mm).
    let realistic = |d: &DipDescriptors| (0.010..0.020).contains(&d.total_dip_angle_rad) && (0.0005..0.002).contains(&d.dip_depth_m);
    let pass = dd < 0.15e-3 && dt < 0.025 && dr < 0.15e-3 && ds < 0.025 && realistic(a) && realistic(b);
    let path = |g: &GeometryOutput| -> Vec<(f64, f64)> {
        g.x_m.iter().zip(&g.trajectory_m).filter(|(x, _)| (-0.4..=0.9).contains(*x)).map(|(&x, &z)| (x, -z * 1e3)).collect()
    };
    let fig = figure(
        "Kinematic wheel path of a new S1002: measured UK crossing vs parametric default",
        Axis::new("Position along the track x [m]", "x_m", Scale::Linear, (-0.4, 0.9)),
        Axis::new("Wheel height re plain rail [mm], up +", "height_mm", Scale::Linear, (-2.5, 0.5)),
        vec![line(0, "UK slices (CONTACT test bank)", LineKind::Solid, path(&uk)), line(1, "parametric default", LineKind::Dashed, path(&de))],
        &["measured", "parametric"],
    );
    let row = |d: &DipDescriptors| {
        format!(
            "transfer {} m, depth {} mm, rise {} mm, slopes {}/{} mrad, total dip angle {} mrad",
            sig(d.transfer_x_m, 3),
            sig(d.dip_depth_m * 1e3, 3),
            sig(d.rise_m * 1e3, 3),
            sig(d.down_slope_at_transfer_rad * 1e3, 3),
            sig(d.up_slope_at_transfer_rad * 1e3, 3),
            sig(d.total_dip_angle_rad * 1e3, 3)
        )
    };
    Ok(Outcome::new(
        format!("Δdepth {} mm, Δtransfer {} mm, Δrise {} mm, Δstart {} mm", sig(dd * 1e3, 2), sig(dt * 1e3, 2), sig(dr * 1e3, 2), sig(ds * 1e3, 2)),
        pass,
    )
    .detail(format!("UK slices: {}", row(a)))
    .detail(format!("parametric: {}", row(b)))
    .figure(fig))
}

fn uk_slope(ctx: &Context) -> Result<Outcome, String> {
    let g = uk_geometry(ctx)?;
    let slope = g.dip.as_ref().ok_or("UK: no transfer")?.down_slope_at_transfer_rad;
    let want = 1.0 / 15.0 / 9.25;
    let e = slope / want - 1.0;
    Ok(Outcome::new(format!("{} mrad ({} %)", sig(slope * 1e3, 3), super::signed(100.0 * e, 2)), e.abs() < 0.05))
}

fn s1002_file(ctx: &Context) -> Result<Outcome, String> {
    let w = simpack::wheel_from_prw(&ctx.testbank_file("MBench_S1002_v3.prw")?, 0.0).map_err(|e| e.to_string())?;
    let WheelProfile::Measured { points } = &w.value else { return Err("not a measured profile".into()) };
    let mut worst = 0.0f64;
    let mut n = 0;
    for p in points {
        if let Some(f) = s1002::s1002(p[0]) {
            worst = worst.max((f - p[1]).abs());
            n += 1;
        }
    }
    Ok(Outcome::new(format!("max |Δf| = {} mm over {n} points", sig(worst * 1e3, 2)), n > 300 && worst < 0.01e-3))
}

fn uic60_file(ctx: &Context) -> Result<Outcome, String> {
    let p = simpack::parse(&ctx.testbank_file("MBench_UIC60_v3.prr")?)?;
    let th = (1.0f64 / 40.0).atan();
    let (s, c) = th.sin_cos();
    let rot: Vec<[f64; 2]> = p.points.iter().map(|q| [c * q[0] - s * q[1], s * q[0] + c * q[1]]).collect();
    let z0 = rot.iter().map(|q| q[1]).fold(f64::INFINITY, f64::min);
    // The head's centre: best lateral shift in 0.01 mm steps.
    let err = |dy: f64| {
        rot.iter()
            .filter_map(|q| {
                let y = q[0] - dy;
                (y.abs() < 0.035).then(|| rail::head_60e1(y).map(|z| (q[1] - z0 - z).abs())).flatten()
            })
            .fold(0.0f64, f64::max)
    };
    let (dy, worst) = (-1500..1500).map(|i| i as f64 * 1e-5).map(|dy| (dy, err(dy))).fold((0.0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
    Ok(Outcome::new(format!("max |Δz| = {} mm (head centre at {} mm)", sig(worst * 1e3, 2), sig(dy * 1e3, 3)), worst < 0.01e-3))
}

fn worn_file(ctx: &Context) -> Result<Outcome, String> {
    let w = simpack::wheel_from_prw(&ctx.testbank_file("worn_high_mileage.prw")?, 0.070).map_err(|e| e.to_string())?;
    let mut s = Scenario::default();
    s.wheel.profile = w.value;
    let worn = geometry::contact_search(&s).map_err(|e| e.to_string())?;
    let new = design_geometry(ctx)?;
    let (a, b) = (new.dip.as_ref().ok_or("new: no transfer")?, worn.dip.as_ref().ok_or("worn: no transfer")?);
    let (dt, dd) = (b.transfer_x_m - a.transfer_x_m, b.dip_depth_m - a.dip_depth_m);
    Ok(Outcome::new(format!("transfer {} mm later, dip {} mm deeper", sig(dt * 1e3, 3), sig(dd * 1e3, 2)), dt > 0.05 && dd > 0.5e-3)
        .detail(format!("new: transfer {} m, depth {} mm; measured worn: transfer {} m, depth {} mm", sig(a.transfer_x_m, 3), sig(a.dip_depth_m * 1e3, 3), sig(b.transfer_x_m, 3), sig(b.dip_depth_m * 1e3, 3))))
}
