//! The Assessment card's chart: the receiver's velocity with FTA's 1 s running RMS and DIN 4150-2's
//! KB_F(t), each in its own colour, and the limit lines of the current result (FTA's limit as an
//! RMS velocity, DIN's A_u by day; A_o is no verdict for railways, DIN 4150-2 §6.5.3.5, so it is
//! not drawn). The time axis spans the passage and its ring-down; a limit far above the signal is
//! not drawn (it would squash the signal) but named in the legend as above the plot. Draws only
//! what `Results.assessment` and `ground.time_history` hold; with a building, the floor's record
//! (`building.floor_time_history`, which the assessment reads) in its place, labelled indoors, and
//! the free field's beside it for comparison.

use super::charts::labels;
use super::{Axis, Curve, Figure, LineKind, PlotStyle, Scale};
use crate::assessment::criteria::din_table1;
use crate::assessment::VDB_REFERENCE_M_PER_S;
use crate::results::Results;

const MAX_POINTS: usize = 4000;
/// The passage is where |v| exceeds this share of its maximum (−40 dB: the ring-down included).
const PASSAGE_SHARE: f64 = 0.01;
/// Added on each side of the passage [s]: half the 1 s RMS window, so the RMS rises and falls in view.
const PASSAGE_PAD_S: f64 = 0.5;
/// A limit is drawn when it is at most this multiple of the largest value shown.
const LIMIT_IN_RANGE: f64 = 1.5;

fn line(scenario: usize, series: &str, kind: LineKind, points: Vec<(f64, f64)>, reference: bool) -> Curve {
    Curve { scenario, series: series.into(), kind, points, markers: false, reference }
}

/// The time span of the passage in a velocity record: from the first to the last sample with
/// |v| ≥ [`PASSAGE_SHARE`] of the maximum, widened by [`PASSAGE_PAD_S`] and kept inside the record.
pub fn passage_span(t: &[f64], v: &[f64]) -> Option<(f64, f64)> {
    let peak = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if !(peak > 0.0) || t.len() != v.len() {
        return None;
    }
    let loud = |x: &&f64| x.abs() >= PASSAGE_SHARE * peak;
    let first = v.iter().position(|x| loud(&x))?;
    let last = v.iter().rposition(|x| loud(&x))?;
    let (t0, t1) = (t[0], t[t.len() - 1]);
    Some(((t[first] - PASSAGE_PAD_S).max(t0), (t[last] + PASSAGE_PAD_S).min(t1)))
}

/// The time windows the chart offers (its zoom): the passage (the default), 1 s and 0.2 s around
/// the velocity's peak, and the whole record [s]; empty without a time history.
pub fn history_windows(r: &Results) -> Vec<(&'static str, (f64, f64))> {
    let Some(h) = r.ground.as_ref().and_then(|g| g.time_history.as_ref()) else { return vec![] };
    let (Some(&t0), Some(&t1)) = (h.t_s.first(), h.t_s.last()) else { return vec![] };
    let Some(span) = passage_span(&h.t_s, &h.velocity_m_per_s) else { return vec![] };
    let peak = h.velocity_m_per_s.iter().enumerate().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).map_or(0.0, |(i, _)| h.t_s[i]);
    let around = |half: f64| ((peak - half).max(t0), (peak + half).min(t1));
    vec![("passage", span), ("1 s at the peak", around(0.5)), ("0.2 s at the peak", around(0.1)), ("whole record", (t0, t1))]
}

pub fn assessment_figure(data: &[&Results], style: &PlotStyle) -> Figure {
    assessment_figure_in(data, style, None)
}

/// [`assessment_figure`] over the time window `window` [s] (the passage when `None`): the curves cut
/// to it, the limits placed against what is shown in it.
pub fn assessment_figure_in(data: &[&Results], style: &PlotStyle, window: Option<(f64, f64)>) -> Figure {
    let mut curves = vec![];
    let (mut t0, mut t1) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut span: Option<(f64, f64)> = None;
    fn floor_of(r: &Results) -> Option<&crate::ground::TimeHistory> {
        r.building.as_ref().and_then(|b| b.floor_time_history.as_ref())
    }
    let indoors = data.first().is_some_and(|r| floor_of(r).is_some());
    let record = |h: &crate::ground::TimeHistory| -> Vec<(f64, f64)> {
        let step = h.t_s.len().div_ceil(MAX_POINTS).max(1);
        h.t_s.iter().zip(&h.velocity_m_per_s).step_by(step).map(|(t, v)| (*t, v * 1e3)).collect()
    };
    for (i, r) in data.iter().enumerate() {
        let ground = r.ground.as_ref().and_then(|g| g.time_history.as_ref());
        match (i, floor_of(r), ground) {
            (0, Some(f), g) => {
                span = passage_span(&f.t_s, &f.velocity_m_per_s);
                // The free field first, so that the floor's record (the one assessed) is drawn on top.
                if let Some(g) = g {
                    curves.push(line(0, "free-field velocity v(t)", LineKind::Solid, record(g), false));
                }
                curves.push(line(0, "floor velocity v(t), indoors", LineKind::Solid, record(f), false));
            }
            (0, None, Some(h)) => {
                span = passage_span(&h.t_s, &h.velocity_m_per_s);
                curves.push(line(0, "velocity v(t)", LineKind::Solid, record(h), false));
            }
            _ => {}
        }
        let Some(a) = &r.assessment else { continue };
        let c = &a.curves;
        // The assessment's curves come from the record it read: the floor's with a building.
        let at = if floor_of(r).is_some() { ", indoors" } else { "" };
        curves.push(line(i, &format!("1 s running RMS velocity (FTA){at}"), LineKind::Dashed, c.t_s.iter().zip(&c.velocity_rms_1s_m_per_s).map(|(t, v)| (*t, v * 1e3)).collect(), false));
        curves.push(line(i, &format!("KB_F(t), 0.125 s (DIN 4150-2){at}"), LineKind::DashDot, c.t_s.iter().zip(&c.kb_f_mm_per_s).map(|(t, v)| (*t, *v)).collect(), false));
        if let (Some(a), Some(b)) = (c.t_s.first(), c.t_s.last()) {
            t0 = t0.min(*a);
            t1 = t1.max(*b);
        }
    }
    let (v0, v1) = window.filter(|w| w.1 > w.0).or(span).unwrap_or((t0, t1));
    if window.is_some() {
        // The samples in the window and one beside it on each side (the lines reach the frame).
        for c in curves.iter_mut() {
            let first = c.points.iter().position(|p| p.0 >= v0).unwrap_or(c.points.len()).saturating_sub(1);
            let last = c.points.iter().rposition(|p| p.0 <= v1).map_or(0, |i| (i + 2).min(c.points.len()));
            c.points = if first < last { c.points[first..last].to_vec() } else { vec![] };
        }
    }
    // The largest value drawn inside the shown span, against which the limits are placed.
    let top = curves.iter().flat_map(|c| c.points.iter()).filter(|p| p.0 >= v0 && p.0 <= v1 && p.1.is_finite()).fold(0.0f64, |m, p| m.max(p.1.abs()));
    let mut limit = |name: String, value: f64| {
        if top > 0.0 && value > LIMIT_IN_RANGE * top {
            let above = format!("▲ {name}: above the plot ({} × the largest value shown)", super::figure::short(value / top));
            curves.push(line(0, &above, LineKind::Dotted, vec![], true));
        } else {
            curves.push(line(0, &name, LineKind::Dotted, vec![(t0, value), (t1, value)], true));
        }
    };
    if let (Some(r), true) = (data.first(), t1 > t0) {
        if let Some(a) = &r.assessment {
            if let Some(c) = a.criteria.iter().find(|c| c.metric == "fta_lv_max_vdb") {
                let v = VDB_REFERENCE_M_PER_S * 10f64.powf(c.limit / 20.0) * 1e3;
                limit(format!("FTA limit {} VdB as RMS velocity, {} mm/s", c.limit, super::figure::short(v)), v);
            }
            if a.criteria.iter().any(|c| c.standard == "DIN 4150-2") {
                let ((day, _), _) = din_table1(r.scenario.assessment.din_area);
                limit(format!("DIN A_u by day, {} mm/s", day.au), day.au);
            }
        }
    }
    let mut x = Axis::new("Time t [s] (0: leading wheelset at the crossing)", "t_s", Scale::Linear, (0.0, 10.0));
    if v1 > v0 && v0.is_finite() {
        x.fixed_range = Some((v0, v1));
    }
    let mut y = Axis::new("Velocity, KB_F [mm/s]", "mm_per_s", Scale::Linear, (-0.1, 0.1));
    y.series_colours = true;
    Figure {
        title: super::source::titled(if indoors { "Floor time history (indoors) and running RMS" } else { "Receiver time history and running RMS" }, data),
        x,
        y,
        curves,
        empty_message: "No receiver time history in this result: this build's stage 3 gives band levels only, so there is nothing to assess.".into(),
        scenario_labels: labels(data, style),
        subtitle: None,
    }
}
