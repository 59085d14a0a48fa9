//! The Building card's charts (issue 22): the path free field → foundation → floor per band, the
//! room's sound pressure per band, and the floor's velocity history beside the free field's. Draws
//! only what `Results.building` and `ground.time_history` hold.

use super::charts::labels;
use super::{Axis, Curve, Figure, LineKind, PlotStyle, Scale};
use crate::results::Results;
use crate::scenario::VelocityReference;

const MAX_POINTS: usize = 4000;

fn line(scenario: usize, series: &str, kind: LineKind, points: Vec<(f64, f64)>, markers: bool) -> Curve {
    Curve { scenario, series: series.into(), kind, points, markers, reference: false }
}

fn bands(band_hz: &[f64], levels: &[f64]) -> Vec<(f64, f64)> {
    band_hz.iter().zip(levels).map(|(&f, &l)| (f, l)).collect()
}

/// The y range of band levels: whole tens around the finite values, at most 80 dB deep.
fn level_range(values: impl Iterator<Item = f64> + Clone) -> Option<(f64, f64)> {
    let top = values.clone().filter(|v| v.is_finite()).fold(f64::NEG_INFINITY, f64::max);
    let bottom = values.filter(|v| v.is_finite()).fold(f64::INFINITY, f64::min);
    (top.is_finite() && bottom.is_finite()).then(|| {
        let hi = (top / 10.0).ceil() * 10.0;
        (((bottom / 10.0).floor() * 10.0).max(hi - 80.0).min(hi - 20.0), hi + 2.0)
    })
}

/// The reference of the building's levels, in words, from its value [m/s].
fn reference_label(reference_m_per_s: f64) -> String {
    [VelocityReference::Iso, VelocityReference::Din, VelocityReference::Vdb]
        .into_iter()
        .find(|r| (r.value() - reference_m_per_s).abs() <= 1e-9 * reference_m_per_s.abs())
        .map_or_else(|| format!("dB re {reference_m_per_s:e} m/s"), |r| r.label().to_string())
}

/// Velocity levels per band: the current result's free field, foundation and floor (the worst
/// case's), and each pinned result's floor. The step a transfer makes is the gap between curves.
pub fn building_path_figure(data: &[&Results], style: &PlotStyle) -> Figure {
    let mut curves = vec![];
    for (i, r) in data.iter().enumerate() {
        let Some(b) = &r.building else { continue };
        let Some(c) = b.worst() else { continue };
        if i == 0 {
            curves.push(line(0, "free field (ground surface)", LineKind::Dotted, bands(&b.band_hz, &b.free_field_db), false));
            curves.push(line(0, "foundation", LineKind::Dashed, bands(&b.band_hz, &c.foundation_db), false));
        }
        curves.push(line(i, "floor", LineKind::Solid, bands(&b.band_hz, &c.floor_db), true));
    }
    let current = data.first().and_then(|r| r.building.as_ref());
    let unit = current.map_or_else(|| "dB".to_string(), |b| reference_label(b.reference_m_per_s));
    let mut y = Axis::new(format!("Velocity level L_v [{unit}]"), "level_dB", Scale::Linear, (20.0, 100.0));
    y.fixed_range = level_range(curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)).collect::<Vec<_>>().into_iter());
    Figure {
        title: "Into the building: free field → foundation → floor".into(),
        x: Axis::new("One-third-octave band centre [Hz]", "band_centre_Hz", Scale::Bands, (0.9, 280.0)),
        y,
        curves,
        empty_message: "No building at the receiver: choose a preset or \"a building\" above to see the path into it.".into(),
        scenario_labels: labels(data, style),
        subtitle: current.and_then(|b| b.worst().map(|c| format!("floor f_e = {} Hz (the worst case)", crate::format::sig(c.floor_natural_frequency_hz, 3)))),
    }
}

/// The room's reverberant sound pressure level per band [dB re 20 µPa] (ground-borne noise).
pub fn building_room_figure(data: &[&Results], style: &PlotStyle) -> Figure {
    let mut curves = vec![];
    for (i, r) in data.iter().enumerate() {
        let Some(b) = &r.building else { continue };
        let Some(c) = b.worst() else { continue };
        curves.push(line(i, "room sound pressure", LineKind::Solid, bands(&b.band_hz, &c.room_db), true));
    }
    let mut y = Axis::new("Sound pressure level L_p [dB re 20 µPa]", "level_dB_re_20uPa", Scale::Linear, (0.0, 60.0));
    y.fixed_range = level_range(curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)).collect::<Vec<_>>().into_iter());
    Figure {
        title: "Ground-borne noise in the room".into(),
        x: Axis::new("One-third-octave band centre [Hz]", "band_centre_Hz", Scale::Bands, (0.9, 280.0)),
        y,
        curves,
        empty_message: "No building at the receiver, so no room.".into(),
        scenario_labels: labels(data, style),
        subtitle: None,
    }
}

/// The floor's velocity over the passage beside the free field's (current result only) [mm/s].
pub fn building_history_figure(data: &[&Results], style: &PlotStyle) -> Figure {
    let mut curves = vec![];
    if let Some(r) = data.first() {
        let thin = |t: &[f64], v: &[f64]| -> Vec<(f64, f64)> {
            let step = t.len().div_ceil(MAX_POINTS).max(1);
            t.iter().zip(v).step_by(step).map(|(t, v)| (*t, v * 1e3)).collect()
        };
        if let (Some(_), Some(g)) = (&r.building, r.ground.as_ref().and_then(|g| g.time_history.as_ref())) {
            curves.push(line(0, "free field v(t)", LineKind::Dotted, thin(&g.t_s, &g.velocity_m_per_s), false));
        }
        if let Some(h) = r.building.as_ref().and_then(|b| b.floor_time_history.as_ref()) {
            curves.push(line(0, "floor v(t)", LineKind::Solid, thin(&h.t_s, &h.velocity_m_per_s), false));
        }
    }
    Figure {
        title: "Floor velocity and free-field velocity".into(),
        x: Axis::new("Time t [s] (0: leading wheelset at the crossing)", "t_s", Scale::Linear, (0.0, 10.0)),
        y: Axis::new("Velocity v [mm/s]", "mm_per_s", Scale::Linear, (-0.1, 0.1)),
        curves,
        empty_message: "No floor time history: no building at the receiver, or no receiver time history in this result.".into(),
        scenario_labels: labels(data, style),
        subtitle: None,
    }
}
