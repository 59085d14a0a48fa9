//! One figure builder per chart. Each reads the `Results` it is given and nothing else.

use super::figure::{short, Axis, Curve, Figure, LineKind, Scale};
use super::PlotStyle;
use crate::interp::{bracket_by, lerp, Bracket};
use crate::results::Results;
use crate::scenario::{RailReceptanceSource, VelocityReference, WheelProfile};

/// The abscissa of the contact-force chart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceAxis {
    Time,
    Position,
}

pub(super) fn labels(data: &[&Results], style: &PlotStyle) -> Vec<String> {
    (0..data.len()).map(|i| style.label(i)).collect()
}

fn curve(scenario: usize, series: &str, kind: LineKind, points: Vec<(f64, f64)>) -> Curve {
    Curve { scenario, series: series.to_string(), kind, points, markers: false, reference: false }
}

/// The x range [m] of the contact search (the crossing region) over all results that have one.
fn crossing_window(data: &[&Results]) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for g in data.iter().filter_map(|r| r.geometry.as_ref()) {
        if let (Some(a), Some(b)) = (g.x_m.first(), g.x_m.last()) {
            lo = lo.min(a.min(*b));
            hi = hi.max(a.max(*b));
        }
    }
    (lo.is_finite() && hi > lo).then_some((lo, hi))
}

fn km_h(speed: f64) -> String {
    format!("{} km/h", short(speed * 3.6))
}

/// Wing-rail and nose heights along x (from the contact search's gap functions) and the kinematic
/// wheel trajectory, in mm, up positive.
pub fn crossing_figure(data: &[&Results], style: &PlotStyle) -> Figure {
    let mut curves = vec![];
    for (i, r) in data.iter().enumerate() {
        let Some(g) = &r.geometry else { continue };
        let n = g.x_m.len();
        for c in &g.contacts {
            let kind = if c.name.contains("nose") { LineKind::Dotted } else { LineKind::Dashed };
            // Where a part is out of reach the search caps its gap: no line there.
            let cap = crate::geometry::search::GAP_CAP * (1.0 - 1e-9);
            let pts = g
                .x_m
                .iter()
                .zip(&c.gap_m)
                .take(n)
                .map(|(&x, &gap)| (x, if gap >= cap { f64::NAN } else { -gap * 1e3 }))
                .collect();
            curves.push(curve(i, &format!("{} (rail top)", c.name), kind, pts));
        }
        let cap = crate::geometry::search::GAP_CAP * (1.0 - 1e-9);
        let pts = g.x_m.iter().zip(&g.trajectory_m).map(|(&x, &z)| (x, if z >= cap { f64::NAN } else { -z * 1e3 })).collect();
        curves.push(curve(i, "kinematic wheel path", LineKind::Solid, pts));
    }
    // The dynamic wheel path from stage 1, where it exists: how far the wheel really dropped.
    for (i, r) in data.iter().enumerate() {
        let Some(c) = &r.contact else { continue };
        if c.wheel_displacement_m.len() == c.x_m.len() && !c.x_m.is_empty() {
            let pts = c.x_m.iter().zip(&c.wheel_displacement_m).map(|(&x, &z)| (x, -z * 1e3)).collect();
            curves.push(curve(i, "dynamic wheel path (stage 1)", LineKind::DashDot, pts));
        }
    }
    // Frame the wheel paths: rail parts far below them (out of reach) would flatten the dip.
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for c in curves.iter().filter(|c| c.series.contains("wheel path")) {
        for &(_, y) in c.points.iter().filter(|p| p.1.is_finite()) {
            lo = lo.min(y);
            hi = hi.max(y);
        }
    }
    let mut y = Axis::new("Height re plain rail [mm], up +", "height_mm_up_positive", Scale::Linear, (-8.0, 4.0));
    if lo.is_finite() && hi.is_finite() {
        let span = (hi - lo).max(1.0);
        y.fixed_range = Some((lo - (0.6 * span).max(1.5), hi + (0.4 * span).max(1.0)));
    }
    let mut x = Axis::new("Position along the track x [m]", "x_m", Scale::Linear, (-1.0, 1.5));
    // Stage 1's record runs far beyond the crossing; frame the region the geometry covers.
    x.fixed_range = crossing_window(data);
    Figure {
        title: "Crossing geometry and wheel trajectory".into(),
        x,
        y,
        curves,
        empty_message: "No geometry yet: the contact search along the crossing has not produced results for this scenario.".into(),
        scenario_labels: labels(data, style),
        subtitle: None,
    }
}

/// Samples a wheel profile every 0.5 mm with the geometry module's own f(s).
fn profile_points(profile: &WheelProfile) -> Vec<(f64, f64)> {
    let Some((a, b)) = crate::geometry::wheel::extent(profile) else { return vec![] };
    if let WheelProfile::Measured { points } = profile {
        return points.iter().map(|p| (p[0] * 1e3, -p[1] * 1e3)).collect();
    }
    let n = ((b - a) / 0.0005).ceil().clamp(2.0, 2000.0) as usize;
    (0..=n)
        .filter_map(|i| {
            let s = a + (b - a) * i as f64 / n as f64;
            crate::geometry::wheel::radius_increase(profile, s).map(|f| (s * 1e3, -f * 1e3))
        })
        .collect()
}

/// The wheel tread profile (s, f) drawn as y–z with the flange pointing down, as it sits on the
/// rail; a worn wheel is drawn with the new S1002 it was worn from.
pub fn wheel_profile_figure(data: &[&Results], style: &PlotStyle) -> Figure {
    let mut curves = vec![];
    for (i, r) in data.iter().enumerate() {
        let profile = &r.scenario.wheel.profile;
        // One line style per profile name, so that every legend entry has its own sample.
        let (name, kind) = match profile {
            WheelProfile::S1002 => ("new S1002", LineKind::Solid),
            WheelProfile::HollowWorn { .. } => ("hollow-worn", LineKind::Dashed),
            WheelProfile::Measured { .. } => ("measured", LineKind::DashDot),
        };
        if matches!(profile, WheelProfile::HollowWorn { .. }) {
            curves.push(curve(i, "new S1002", LineKind::Solid, profile_points(&WheelProfile::S1002)));
        }
        let pts = profile_points(profile);
        if !pts.is_empty() {
            curves.push(curve(i, name, kind, pts));
        }
    }
    Figure {
        title: "Wheel tread profile".into(),
        x: Axis::new("Lateral coordinate s [mm], flange side −", "s_mm", Scale::Linear, (-70.0, 60.0)),
        y: Axis::new("−f, radius change [mm]", "minus_radius_increase_mm", Scale::Linear, (-30.0, 5.0)),
        curves,
        empty_message: "Upload measured points (two columns y, z) to see this wheel.".into(),
        scenario_labels: labels(data, style),
        subtitle: None,
    }
}

/// Contact force on both rails against time or wheel position, with the static wheel load.
pub fn contact_force_figure(data: &[&Results], style: &PlotStyle, axis: ForceAxis) -> Figure {
    let mut curves = vec![];
    let mut statics: Vec<f64> = vec![];
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, r) in data.iter().enumerate() {
        let Some(c) = &r.contact else {
            // An uploaded history in place of stage 1, drawn as uploaded; positions as stage 1
            // lays out its own record (t = 0 at the start of the lead-in).
            if let Some(h) = &r.scenario.imported_force {
                let s = &r.scenario;
                let pts: Vec<(f64, f64)> = h
                    .time
                    .iter()
                    .zip(&h.force)
                    .map(|(&t, &f)| (if axis == ForceAxis::Time { t } else { crate::scenario::uploads::record_position(s, t) }, f * 1e-3))
                    .collect();
                for &(x, _) in pts.iter().filter(|p| p.0.is_finite()) {
                    lo = lo.min(x);
                    hi = hi.max(x);
                }
                if !pts.is_empty() {
                    curves.push(curve(i, "imported force, rail 1 (crossing)", LineKind::Solid, pts));
                }
                let p0 = s.static_wheel_load();
                if p0.is_finite() && !statics.iter().any(|q| (q - p0).abs() < 1e-6 * p0.abs().max(1.0)) {
                    statics.push(p0);
                }
            }
            continue;
        };
        let xs = match axis {
            ForceAxis::Time => &c.t_s,
            ForceAxis::Position => &c.x_m,
        };
        for (rail, name, kind) in [(0, "rail 1 (crossing)", LineKind::Solid), (1, "rail 2 (plain)", LineKind::Dashed)] {
            let pts: Vec<(f64, f64)> = xs.iter().zip(&c.force_n[rail]).map(|(&x, &f)| (x, f * 1e-3)).collect();
            if !pts.is_empty() {
                curves.push(curve(i, name, kind, pts));
            }
        }
        for &x in xs.iter().filter(|x| x.is_finite()) {
            lo = lo.min(x);
            hi = hi.max(x);
        }
        let p0 = c.static_wheel_load_n;
        if p0.is_finite() && !statics.iter().any(|s| (s - p0).abs() < 1e-6 * p0.abs().max(1.0)) {
            statics.push(p0);
        }
    }
    if lo.is_finite() && hi > lo {
        for p0 in statics {
            curves.push(Curve {
                scenario: 0,
                series: "static wheel load P0".into(),
                kind: LineKind::Dotted,
                points: vec![(lo, p0 * 1e-3), (hi, p0 * 1e-3)],
                markers: false,
                reference: true,
            });
        }
    }
    let (title, mut x) = match axis {
        ForceAxis::Time => ("Contact force vs time", Axis::new("Time t [s]", "t_s", Scale::Linear, (0.0, 0.1))),
        ForceAxis::Position => (
            "Contact force vs position",
            Axis::new("Wheel position along the track x [m]", "x_m", Scale::Linear, (-1.0, 1.5)),
        ),
    };
    // Frame the passage over the crossing (the region of the contact search); the CSV and the
    // data table keep the whole record.
    if let Some((a, b)) = crossing_window(data) {
        x.fixed_range = match axis {
            ForceAxis::Position => Some((a, b)),
            ForceAxis::Time => {
                let (mut t0, mut t1) = (f64::INFINITY, f64::NEG_INFINITY);
                for c in data.iter().filter_map(|r| r.contact.as_ref()) {
                    for (&t, &xx) in c.t_s.iter().zip(&c.x_m) {
                        if xx >= a && xx <= b {
                            t0 = t0.min(t);
                            t1 = t1.max(t);
                        }
                    }
                }
                (t0.is_finite() && t1 > t0).then_some((t0, t1))
            }
        };
    }
    Figure {
        title: title.into(),
        x,
        y: Axis::new("Vertical contact force [kN]", "force_kN", Scale::Linear, (0.0, 150.0)),
        curves,
        empty_message: "No contact forces yet: stage 1 (time-domain wheel–crossing interaction) has not produced results for this scenario.".into(),
        scenario_labels: labels(data, style),
        subtitle: None,
    }
}

/// Point receptances of rail, wheel and contact at rail 1, |R_11|, log–log.
pub fn receptance_figure(data: &[&Results], style: &PlotStyle) -> Figure {
    let mut curves = vec![];
    for (i, r) in data.iter().enumerate() {
        let Some(rc) = &r.receptance else { continue };
        let rail_name = match rc.rail_source {
            RailReceptanceSource::MovingTrack => "|R_R,11| rail",
            RailReceptanceSource::GroundModel => "|R_R,11| rail (from the ground model)",
        };
        for (name, kind, m) in [
            (rail_name, LineKind::Solid, &rc.rail),
            ("|R_W,11| wheel", LineKind::Dashed, &rc.wheel),
            ("|R_C,11| contact", LineKind::Dotted, &rc.contact),
        ] {
            let pts: Vec<(f64, f64)> =
                rc.f_hz.iter().zip(m.iter()).filter(|(f, _)| **f > 0.0).map(|(&f, r)| (f, r[0][0].norm())).collect();
            if !pts.is_empty() {
                curves.push(curve(i, name, kind, pts));
            }
        }
    }
    // The seed's Fig. 3(a) also shows the rail receptance of the track on the ground (MOTIV);
    // not again when stage 2 already used it as R_R.
    for (i, r) in data.iter().enumerate() {
        let Some(g) = &r.ground else { continue };
        if r.receptance.as_ref().is_some_and(|rc| rc.rail_source == RailReceptanceSource::GroundModel) {
            continue;
        }
        if g.rail_receptance_f_hz.len() == g.rail_receptance_m_per_n.len() && !g.rail_receptance_f_hz.is_empty() {
            let pts: Vec<(f64, f64)> = g
                .rail_receptance_f_hz
                .iter()
                .zip(&g.rail_receptance_m_per_n)
                .filter(|(f, _)| **f > 0.0)
                .map(|(&f, r)| (f, r[0].norm()))
                .collect();
            curves.push(curve(i, "|R_R,11| track on the ground (stage 3)", LineKind::DashDot, pts));
        }
    }
    Figure {
        title: "Receptances at the crossing-rail contact".into(),
        x: Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (1.0, 300.0)),
        y: Axis::new("Receptance magnitude [m/N]", "receptance_m_per_N", Scale::Log, (1e-11, 1e-7)),
        curves,
        empty_message: "No receptances yet: stage 2 has not produced results for this scenario.".into(),
        scenario_labels: labels(data, style),
        subtitle: None,
    }
}

/// |F_N,1(f)| of the contact force on the crossing rail, in dB re 1 N/Hz. Stage 2 stores
/// u1 = F_N,1 / F_0,1 (eq. 3) and F_0,1 (eq. 1), so the spectrum it divided is |u1| · |F_0,1|;
/// when the two frequency grids differ, |F_0,1| is interpolated linearly onto the roughness grid.
pub fn force_spectrum_figure(data: &[&Results], style: &PlotStyle) -> Figure {
    let mut curves = vec![];
    for (i, r) in data.iter().enumerate() {
        // Stage 2 stores F_N,1 itself; older results only u1 and F0,1, whose product it is.
        if let Some(rough) = r.roughness.as_ref().filter(|g| !g.force_spectrum_n_s.is_empty() && g.force_spectrum_n_s.len() == g.f_hz.len()) {
            let pts: Vec<(f64, f64)> = rough
                .f_hz
                .iter()
                .zip(&rough.force_spectrum_n_s)
                .filter(|(f, v)| **f > 0.0 && v.norm() > 0.0)
                .map(|(&f, v)| (f, 20.0 * v.norm().log10()))
                .collect();
            if !pts.is_empty() {
                curves.push(curve(i, "|F_N,1| dynamic force, crossing rail", LineKind::Solid, pts));
            }
            continue;
        }
        let (Some(rough), Some(rec)) = (&r.roughness, &r.receptance) else { continue };
        let f0: Vec<(f64, f64)> =
            rec.f_hz.iter().zip(&rec.unit_roughness_force_n_per_m).map(|(&f, v)| (f, v[0].norm())).collect();
        let pts: Vec<(f64, f64)> = rough
            .f_hz
            .iter()
            .zip(&rough.u1_m)
            .filter(|(f, _)| **f > 0.0)
            .filter_map(|(&f, u)| {
                let a = interpolate(&f0, f)? * u.norm();
                (a > 0.0).then(|| (f, 20.0 * a.log10()))
            })
            .collect();
        if !pts.is_empty() {
            curves.push(curve(i, "|F_N,1| crossing rail", LineKind::Solid, pts));
        }
    }
    Figure {
        title: "Contact-force spectrum, crossing rail".into(),
        x: Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (1.0, 300.0)),
        y: Axis::new("|F_N,1(f)| [dB re 1 N/Hz]", "force_spectrum_dB_re_1_N_per_Hz", Scale::Linear, (-40.0, 40.0)),
        curves,
        empty_message: "No force spectrum yet: it comes from stage 2 (eq. 3) once stages 1 and 2 have run.".into(),
        scenario_labels: labels(data, style),
        subtitle: None,
    }
}

/// Linear interpolation in a table sorted by x; `None` outside it.
fn interpolate(table: &[(f64, f64)], x: f64) -> Option<f64> {
    let i = table.partition_point(|p| p.0 < x);
    if i < table.len() && (table[i].0 - x).abs() <= 1e-12 * x.abs().max(1.0) {
        return Some(table[i].1);
    }
    match bracket_by(table, x, |p| p.0) {
        Bracket::Between(j, t) => t.is_finite().then(|| lerp(table[j].1, table[j + 1].1, t)),
        Bracket::Below | Bracket::Above => None,
    }
}

/// Equivalent roughness L_r per one-third-octave wavelength band, long wavelengths left.
pub fn roughness_figure(data: &[&Results], style: &PlotStyle) -> Figure {
    let mut curves = vec![];
    for (i, r) in data.iter().enumerate() {
        let Some(rough) = &r.roughness else { continue };
        let floor = crate::roughness::LEVEL_FLOOR_DB + 1.0;
        let flagged = |k: usize| rough.band_flagged.get(k).copied().unwrap_or(false);
        let level = |db: f64| if db > floor { db } else { f64::NAN };
        let pts: Vec<(f64, f64)> = rough
            .band_wavelength_m
            .iter()
            .zip(&rough.band_level_db_re_1um)
            .enumerate()
            .map(|(k, (&l, &db))| (l, if flagged(k) { f64::NAN } else { level(db) }))
            .collect();
        if !pts.is_empty() {
            curves.push(Curve { markers: true, ..curve(i, "L_r equivalent roughness", LineKind::Solid, pts) });
        }
        // Bands where eq. (3) divides by a small |F0,1|: shown, but marked as unreliable.
        if rough.band_flagged.iter().any(|f| *f) {
            let pts: Vec<(f64, f64)> = rough
                .band_wavelength_m
                .iter()
                .zip(&rough.band_level_db_re_1um)
                .enumerate()
                .map(|(k, (&l, &db))| {
                    let near = flagged(k) || flagged(k + 1) || (k > 0 && flagged(k - 1));
                    (l, if near { level(db) } else { f64::NAN })
                })
                .collect();
            curves.push(Curve { markers: true, ..curve(i, "flagged band (|F0,1| small, unreliable)", LineKind::Dotted, pts) });
        }
    }
    let subtitle = data.first().map(|r| {
        let v = r.scenario.speed;
        format!("f = v/λ; at {} λ = 1 m ↔ {} Hz", km_h(v), short(v))
    });
    Figure {
        title: "Equivalent roughness, crossing rail".into(),
        x: Axis::new("Wavelength λ [m] (one-third-octave bands)", "wavelength_m", Scale::ReversedBands, (4.0, 0.08)),
        y: Axis::new("L_r [dB re 1 µm]", "roughness_dB_re_1um", Scale::Linear, (-10.0, 50.0)),
        curves,
        empty_message: "No equivalent roughness yet: stage 2 (eqs. 1–3) has not produced results for this scenario.".into(),
        scenario_labels: labels(data, style),
        subtitle,
    }
}

/// Vertical ground velocity level per one-third-octave band at the receiver: total, quasi-static
/// and dynamic parts, in the chosen reference.
pub fn ground_figure(data: &[&Results], style: &PlotStyle) -> Figure {
    let reference = style
        .velocity_reference
        .or_else(|| data.first().map(|r| r.scenario.receiver.velocity_reference))
        .unwrap_or(VelocityReference::Iso);
    let mut curves = vec![];
    for (i, r) in data.iter().enumerate() {
        let Some(g) = &r.ground else { continue };
        // A change of reference only: L' = L + 20 log10(ref / ref').
        let shift = if g.reference_m_per_s > 0.0 { 20.0 * (g.reference_m_per_s / reference.value()).log10() } else { 0.0 };
        // With a plain line: both, the crossing alone and the plain line (the parts are in the table
        // of the Results' `ground`).
        if let Some(c) = super::source::plain_line_curves(i, r, shift) {
            curves.extend(c);
            continue;
        }
        let below = |k: usize| g.quasi_static_below_noise.get(k).copied().unwrap_or(false);
        for (name, kind, levels, markers) in [
            ("total", LineKind::Solid, &g.total_db, true),
            ("quasi-static", LineKind::Dashed, &g.quasi_static_db, false),
            ("dynamic", LineKind::Dotted, &g.dynamic_db, false),
        ] {
            let quasi = name == "quasi-static";
            let pts: Vec<(f64, f64)> = g
                .band_hz
                .iter()
                .zip(levels)
                .enumerate()
                .map(|(k, (&f, &l))| (f, if quasi && below(k) { f64::NAN } else { l + shift }))
                .collect();
            if !pts.is_empty() {
                curves.push(Curve { markers, ..curve(i, name, kind, pts) });
            }
        }
        // Where the quasi-static part is below the quadrature's noise floor, stage 3 reports the
        // floor: an upper bound, drawn as such.
        if g.quasi_static_below_noise.iter().any(|b| *b) {
            let pts: Vec<(f64, f64)> = g
                .band_hz
                .iter()
                .zip(&g.quasi_static_db)
                .enumerate()
                .map(|(k, (&f, &l))| (f, if below(k) || below(k + 1) { l + shift } else { f64::NAN }))
                .collect();
            curves.push(curve(i, "quasi-static, upper bound (noise floor)", LineKind::DashDot, pts));
        }
    }
    // Stage 3 reports negligible parts at a floor (−100 dB in its own reference); levels far
    // below the top would flatten the spectrum. Frame at most 100 dB under the top, floors out.
    let floor = crate::ground::response::LEVEL_FLOOR_DB;
    let values = || {
        data.iter().enumerate().filter_map(|(i, r)| r.ground.as_ref().map(|g| (i, g))).flat_map(|(_, g)| {
            let shift = if g.reference_m_per_s > 0.0 { 20.0 * (g.reference_m_per_s / reference.value()).log10() } else { 0.0 };
            [&g.total_db, &g.quasi_static_db, &g.dynamic_db].into_iter().flatten().filter(|l| l.is_finite() && **l > floor + 0.5).map(move |l| l + shift)
        })
        .chain(data.iter().filter_map(|r| Some((r.plain_line.as_ref()?, r.ground.as_ref()?))).flat_map(|(p, g)| {
            let shift = if g.reference_m_per_s > 0.0 { 20.0 * (g.reference_m_per_s / reference.value()).log10() } else { 0.0 };
            p.plain_line_db.iter().chain(&p.crossing_only_db).filter(|l| l.is_finite() && **l > floor + 0.5).map(move |l| l + shift)
        }))
    };
    let top = values().fold(f64::NEG_INFINITY, f64::max);
    let bottom = values().fold(f64::INFINITY, f64::min);
    let mut y = Axis::new(format!("Velocity level L_v [{}]", reference.label()), "", Scale::Linear, (20.0, 100.0));
    if top.is_finite() && bottom.is_finite() {
        let hi = (top / 10.0).ceil() * 10.0;
        let lo = ((bottom / 10.0).floor() * 10.0).max(hi - 100.0).min(hi - 20.0);
        y.fixed_range = Some((lo, hi + 2.0));
    }
    // Parts at the floor are negligible, not cut: only real levels below the axis get marked.
    y.floor = data.first().and_then(|r| r.ground.as_ref()).map(|g| {
        let shift = if g.reference_m_per_s > 0.0 { 20.0 * (g.reference_m_per_s / reference.value()).log10() } else { 0.0 };
        floor + 0.5 + shift
    });
    let subtitle = data.first().and_then(|r| r.ground.as_ref()).map(|g| format!("free field, ground surface, {} m from the track, {}", short(g.distance_m), g.side.label()));
    let unit_csv = match reference {
        VelocityReference::Iso => "level_dB_re_1e-9_m_per_s",
        VelocityReference::Din => "level_dB_re_5e-8_m_per_s",
        VelocityReference::Vdb => "level_VdB_re_1_uin_per_s",
    };
    Figure {
        title: "Ground vibration at the receiver".into(),
        x: Axis::new("One-third-octave band centre [Hz]", "band_centre_Hz", Scale::Bands, (0.9, 280.0)),
        y: Axis { csv: unit_csv.into(), ..y },
        curves,
        empty_message: "No ground vibration yet: stage 3 (track on layered ground) has not produced results for this scenario.".into(),
        scenario_labels: labels(data, style),
        subtitle,
    }
}

#[cfg(test)]
mod tests {
    use super::interpolate;

    #[test]
    fn table_lookup_snaps_to_nodes_interpolates_between_and_refuses_outside() {
        let table = [(1.0, 10.0), (2.0, 20.0), (4.0, 0.0)];
        assert_eq!(interpolate(&table, 2.0 * (1.0 - 1e-13)), Some(20.0), "a node within rounding below it");
        assert_eq!(interpolate(&table, 1.5), Some(15.0));
        assert_eq!(interpolate(&table, 3.0), Some(10.0));
        assert_eq!(interpolate(&table, 4.0), Some(0.0));
        for x in [0.5, 4.5, f64::NAN] {
            assert_eq!(interpolate(&table, x), None, "{x}");
        }
        assert_eq!(interpolate(&[], 1.0), None);
    }
}
