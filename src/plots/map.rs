//! The plan-view vibration map (a heat map of a [`VibrationMap`] with contours, the track, the
//! crossing and the receiver) and the level against distance along the receiver line. Both read the
//! map only: the one arithmetic here is interpolation for the contours and a colour scale.
//!
//! Plan view: x along the track (the crossing at x = 0) horizontal, signed y across the track
//! vertical (> 0 the crossing-rail side). The y axis is a signed log scale,
//! u = sign(y)·ln(1 + |y| / 1 m), so that the near rows (4–10 m) are as readable as the far ones
//! and the rails (y = ±0.75 m) still have their place.

use super::csv::{fixed, shortest, CsvTable};
use super::figure::{Axis, Curve, Figure, LineKind, Scale};
use super::PlotStyle;
use crate::assessment::map::{DistanceCurve, DistanceCurves};
use crate::ground::map::VibrationMap;
use crate::scenario::ReceiverSide;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Half the track gauge used for drawing the rails [m] (standard gauge, rail heads at ±0.75 m).
pub const RAIL_Y_M: f64 = 0.75;

/// The contour intervals a heat map chooses from [dB] ([`contour_step_for`]).
pub const CONTOUR_STEPS_DB: [f64; 6] = [1.0, 2.0, 3.0, 5.0, 10.0, 20.0];

/// The contour interval for a colour range `lo`..`hi` [dB]: the finest of [`CONTOUR_STEPS_DB`] that
/// cuts the range into at most 8 intervals, so that about 4 to 8 contours show (a 0–15 dB excess
/// every 2 dB, a 60 dB deep level map every 10 dB).
pub fn contour_step_for(lo: f64, hi: f64) -> f64 {
    let range = hi - lo;
    CONTOUR_STEPS_DB.into_iter().find(|&step| range / step <= 8.0 + 1e-9).unwrap_or(CONTOUR_STEPS_DB[CONTOUR_STEPS_DB.len() - 1])
}

/// What one heat map shows: a grid of levels with flags.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    pub title: String,
    /// What the colour is, e.g. "overall level" or "63 Hz band".
    pub quantity: String,
    /// Unit label of the values, e.g. "dB re 1e-9 m/s" or "m/s²".
    pub unit: String,
    /// The colour bar's symbol, e.g. "L_v" or "MTVV".
    pub symbol: String,
    pub x_m: Vec<f64>,
    pub y_m: Vec<f64>,
    /// What the colours and contours are drawn from, `[iy][ix]` [dB]: the levels, or 20 log10 of
    /// a metric that is not a level (`log_values`).
    pub levels_db: Vec<Vec<f64>>,
    /// The values in `unit`, `[iy][ix]` (the levels themselves unless `log_values`).
    pub values: Vec<Vec<f64>>,
    /// `levels_db` is 20 log10 of `values`: contours and colour-bar ticks every decade.
    pub log_values: bool,
    /// `[iy][ix]`: the level there is limited by numerical noise (drawn hatched).
    pub flagged: Vec<Vec<bool>>,
    /// The scenario's receiver (x, y) [m].
    pub receiver: (f64, f64),
    /// A criterion level drawn as a highlighted contour [dB].
    pub criterion_db: Option<f64>,
    /// The grid point a keyboard user has selected (x, y) [m], drawn as a square.
    pub cursor: Option<(f64, f64)>,
    /// More columns of the CSV export after the value, `(header, [iy][ix])` (the plain line's
    /// parts, `map_parts`).
    pub columns: Vec<(String, Vec<Vec<f64>>)>,
    /// Where the discrete source is marked on the track, x [m], and its name ([`source_marker`]):
    /// the crossing at 0 unless the scenario says otherwise; none for a wheel flat (it strikes the
    /// rail all along the passage).
    pub source: Option<(f64, String)>,
}

/// The discrete source's mark on the map's track: the crossing at x = 0, a rail joint at its
/// position, none for a wheel flat.
pub fn source_marker(s: &crate::scenario::Scenario) -> Option<(f64, String)> {
    use crate::scenario::DiscreteSource;
    match s.excitation.discrete {
        DiscreteSource::Crossing => Some((0.0, "crossing".into())),
        DiscreteSource::RailJoint => Some((s.excitation.rail_joint.position_m, "rail joint".into())),
        DiscreteSource::WheelFlat => None,
    }
}

/// The plan view's x-axis label: the discrete source where it acts (the track's x is the
/// crossing's), none for a wheel flat.
pub fn x_axis_label(source: Option<&(f64, String)>) -> String {
    match source {
        Some((x, name)) => format!("x along the track [m] ({name} at {}, travel →)", crate::format::sig(*x, 3)),
        None => "x along the track [m] (travel →)".to_string(),
    }
}

/// The signed log coordinate of the plan view's y axis.
pub fn plan_u(y: f64) -> f64 {
    y.signum() * (1.0 + y.abs()).ln()
}

fn plan_y(u: f64) -> f64 {
    u.signum() * (u.abs().exp() - 1.0)
}

/// The heat map of the overall level (`band = None`) or of band `band` (an index into
/// `map.band_hz`), in the map's own reference (`unit` names it).
pub fn heat_map(map: &VibrationMap, band: Option<usize>, unit: &str, criterion_db: Option<f64>) -> HeatMap {
    let band = band.filter(|&b| b < map.band_hz.len());
    let (levels_db, flagged, quantity) = match band {
        None => (map.levels_db.clone(), map.noise_limited.clone(), "overall level".to_string()),
        Some(b) => (
            map.band_levels_db.iter().map(|row| row.iter().map(|p| p.get(b).copied().unwrap_or(f64::NAN)).collect()).collect(),
            map.noisy_bands.iter().map(|row| row.iter().map(|p| p.get(b).copied().unwrap_or(false)).collect()).collect(),
            format!("{} Hz band", super::band_number(map.band_hz[b]).map(super::nominal_band_label).unwrap_or_default()),
        ),
    };
    let (iy, ix) = map.receiver_index;
    let receiver = (map.x_m.get(ix).copied().unwrap_or(0.0), map.y_m.get(iy).copied().unwrap_or(0.0));
    HeatMap {
        title: format!("Vibration map: {quantity} ({} × {} receivers)", map.x_m.len(), map.y_m.len()),
        quantity,
        unit: unit.to_string(),
        symbol: "L_v".into(),
        x_m: map.x_m.clone(),
        y_m: map.y_m.clone(),
        values: levels_db.clone(),
        levels_db,
        log_values: false,
        flagged,
        receiver,
        criterion_db,
        cursor: None,
        columns: Vec::new(),
        source: Some((0.0, "crossing".into())),
    }
}

/// 20 log10 of a metric value that is not a level (its colour coordinate) [dB re 1 unit].
fn log_db(v: f64) -> f64 {
    20.0 * v.max(1e-30).log10()
}

/// The heat map of the map's assessment metric (`None` without one), in its unit, with its
/// criterion's limit as the highlighted contour. A metric that is not a level is coloured by its
/// logarithm (contours every decade).
pub fn metric_heat_map(map: &VibrationMap) -> Option<HeatMap> {
    let m = map.metric.as_ref()?;
    let log_values = !crate::assessment::is_level_unit(&m.unit);
    let to_colour = |v: f64| if log_values { log_db(v) } else { v };
    let mut hm = heat_map(map, None, &m.unit, m.criterion.as_ref().map(|c| to_colour(c.limit)));
    hm.title = format!("Vibration map: {} ({} × {} receivers)", m.name, map.x_m.len(), map.y_m.len());
    hm.quantity = m.name.clone();
    hm.symbol = crate::assessment::metric_symbol(&m.key).unwrap_or("value").to_string();
    hm.values = m.values.clone();
    hm.levels_db = m.values.iter().map(|r| r.iter().map(|&v| to_colour(v)).collect()).collect();
    hm.log_values = log_values;
    // The noise flags are the band levels'; a metric has none of its own.
    hm.flagged = m.values.iter().map(|r| vec![false; r.len()]).collect();
    Some(hm)
}

/// An entry of a heat map's legend ([`HeatMap::legend`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapLegend {
    Receiver,
    NoiseLimited,
    Criterion,
    Contours,
}

impl MapLegend {
    /// Its words (the browser tests read them from the canvas's `data-legend`).
    pub fn label(self) -> &'static str {
        match self {
            Self::Receiver => "receiver",
            Self::NoiseLimited => "noise-limited",
            Self::Criterion => "criterion",
            Self::Contours => "contours",
        }
    }
}

/// The plot area of a heat map on a `w` × `h` device-pixel canvas: (left, top, right, bottom).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlotRect {
    pub left: f64,
    pub top: f64,
    pub right: f64,
    pub bottom: f64,
    x: (f64, f64),
    u: (f64, f64),
}

impl PlotRect {
    fn px_x(&self, x: f64) -> f64 {
        self.left + (x - self.x.0) / (self.x.1 - self.x.0) * (self.right - self.left)
    }
    fn px_u(&self, u: f64) -> f64 {
        self.bottom - (u - self.u.0) / (self.u.1 - self.u.0) * (self.bottom - self.top)
    }
    fn pt(&self, x: f64, u: f64) -> (i32, i32) {
        (self.px_x(x).round() as i32, self.px_u(u).round() as i32)
    }
    /// The plan position (x, y) [m] under a device pixel, `None` outside the plot area.
    pub fn position(&self, px: f64, py: f64) -> Option<(f64, f64)> {
        if !(px >= self.left && px <= self.right && py >= self.top && py <= self.bottom) {
            return None;
        }
        let x = self.x.0 + (px - self.left) / (self.right - self.left) * (self.x.1 - self.x.0);
        let u = self.u.0 + (self.bottom - py) / (self.bottom - self.top) * (self.u.1 - self.u.0);
        Some((x, plan_y(u)))
    }
}

/// The colour scale's range [dB]: 5 dB steps around the data, at most 60 dB deep.
pub fn colour_range(hm: &HeatMap) -> (f64, f64) {
    let vals = hm.levels_db.iter().flatten().copied().filter(|v| v.is_finite());
    let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 100.0);
    }
    let hi = (hi / 5.0).ceil() * 5.0;
    let lo = ((lo / 5.0).floor() * 5.0).max(hi - 60.0);
    if hi > lo {
        (lo, hi)
    } else {
        (lo - 5.0, hi + 5.0)
    }
}

/// Viridis (perceptually uniform, colour-blind safe), `t` in 0..1.
pub fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] =
        [(68, 1, 84), (71, 44, 122), (59, 81, 139), (44, 113, 142), (33, 144, 141), (39, 173, 129), (92, 200, 99), (170, 220, 50), (253, 231, 37)];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let s = t * (STOPS.len() - 1) as f64;
    let i = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    RGBColor(mix(STOPS[i].0, STOPS[i + 1].0), mix(STOPS[i].1, STOPS[i + 1].1), mix(STOPS[i].2, STOPS[i + 1].2))
}

impl HeatMap {
    pub fn has_data(&self) -> bool {
        self.levels_db.iter().flatten().any(|v| v.is_finite())
    }

    /// The legend's entries: only marks the map draws (the criterion when its contour lies on the
    /// map, the hatching when a point is noise-limited, the contours when one is drawn).
    pub fn legend(&self) -> Vec<MapLegend> {
        if !self.has_data() {
            return vec![];
        }
        let mut out = vec![MapLegend::Receiver];
        if self.flagged.iter().flatten().any(|&f| f) {
            out.push(MapLegend::NoiseLimited);
        }
        if self.criterion_db.is_some_and(|c| c.is_finite() && !self.contour(c).is_empty()) {
            out.push(MapLegend::Criterion);
        }
        if self.contour_levels().into_iter().any(|l| !self.contour(l).is_empty()) {
            out.push(MapLegend::Contours);
        }
        out
    }

    /// The grid point nearest (x, y) in the plan view's coordinates (x, u): (iy, ix).
    pub fn nearest(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        let near = |v: &[f64], q: f64, f: &dyn Fn(f64) -> f64| {
            v.iter().enumerate().min_by(|a, b| (f(*a.1) - f(q)).abs().total_cmp(&(f(*b.1) - f(q)).abs())).map(|(i, _)| i)
        };
        Some((near(&self.y_m, y, &plan_u)?, near(&self.x_m, x, &|v| v)?))
    }

    /// The plot area on a `w` × `h` device-pixel canvas.
    pub fn layout(&self, w: f64, h: f64, style: &PlotStyle) -> PlotRect {
        let px = |v: f64| style.px(v);
        let bar = if style.compact { px(84.0) } else { px(96.0) };
        let x = match (self.x_m.first(), self.x_m.last()) {
            (Some(&a), Some(&b)) if b > a => {
                let half = if self.x_m.len() > 1 { 0.5 * (self.x_m[1] - self.x_m[0]) } else { 1.0 };
                (a - half, b + half)
            }
            (Some(&a), _) => (a - 5.0, a + 5.0),
            _ => (-40.0, 40.0),
        };
        let umax = self.y_m.iter().map(|y| plan_u(*y).abs()).fold(plan_u(10.0), f64::max) * 1.03;
        PlotRect { left: px(58.0), top: px(44.0), right: (w - bar).max(px(80.0)), bottom: (h - px(46.0)).max(px(60.0)), x, u: (-umax, umax) }
    }

    /// The cells' bounds in u per row: between the midpoints to the neighbours of the same side.
    fn row_bounds(&self) -> Vec<(f64, f64)> {
        let u: Vec<f64> = self.y_m.iter().map(|y| plan_u(*y)).collect();
        let n = u.len();
        let same = |a: usize, b: usize| ReceiverSide::of(self.y_m[a]) == ReceiverSide::of(self.y_m[b]);
        (0..n)
            .map(|i| {
                let below = (i > 0 && same(i - 1, i)).then(|| 0.5 * (u[i - 1] + u[i]));
                let above = (i + 1 < n && same(i, i + 1)).then(|| 0.5 * (u[i] + u[i + 1]));
                let half = match (below, above) {
                    (Some(b), _) => u[i] - b,
                    (None, Some(a)) => a - u[i],
                    _ => 0.1,
                };
                (below.unwrap_or(u[i] - half), above.unwrap_or(u[i] + half))
            })
            .collect()
    }

    fn col_bounds(&self) -> Vec<(f64, f64)> {
        let x = &self.x_m;
        let n = x.len();
        (0..n)
            .map(|i| {
                let below = (i > 0).then(|| 0.5 * (x[i - 1] + x[i]));
                let above = (i + 1 < n).then(|| 0.5 * (x[i] + x[i + 1]));
                let half = match (below, above) {
                    (Some(b), _) => x[i] - b,
                    (None, Some(a)) => a - x[i],
                    _ => 1.0,
                };
                (below.unwrap_or(x[i] - half), above.unwrap_or(x[i] + half))
            })
            .collect()
    }

    /// Contour segments of `level` in (x, u), per side (no contour crosses the track): marching
    /// squares with linear interpolation between grid points.
    pub fn contour(&self, level: f64) -> Vec<((f64, f64), (f64, f64))> {
        let mut out = Vec::new();
        let (ny, nx) = (self.y_m.len(), self.x_m.len());
        for iy in 0..ny.saturating_sub(1) {
            if ReceiverSide::of(self.y_m[iy]) != ReceiverSide::of(self.y_m[iy + 1]) {
                continue;
            }
            let (u0, u1) = (plan_u(self.y_m[iy]), plan_u(self.y_m[iy + 1]));
            for ix in 0..nx.saturating_sub(1) {
                let (x0, x1) = (self.x_m[ix], self.x_m[ix + 1]);
                // Corners counter-clockwise: (x0,u0), (x1,u0), (x1,u1), (x0,u1).
                let c = [(x0, u0, self.levels_db[iy][ix]), (x1, u0, self.levels_db[iy][ix + 1]), (x1, u1, self.levels_db[iy + 1][ix + 1]), (x0, u1, self.levels_db[iy + 1][ix])];
                if c.iter().any(|p| !p.2.is_finite()) {
                    continue;
                }
                let mut cross = Vec::with_capacity(4);
                for k in 0..4 {
                    let (a, b) = (c[k], c[(k + 1) % 4]);
                    if (a.2 > level) != (b.2 > level) {
                        let t = (level - a.2) / (b.2 - a.2);
                        cross.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
                    }
                }
                match cross.len() {
                    2 => out.push((cross[0], cross[1])),
                    // A saddle: pair by the centre value.
                    4 => {
                        let centre = c.iter().map(|p| p.2).sum::<f64>() / 4.0;
                        if (centre > level) == (c[0].2 > level) {
                            out.push((cross[0], cross[3]));
                            out.push((cross[1], cross[2]));
                        } else {
                            out.push((cross[0], cross[1]));
                            out.push((cross[2], cross[3]));
                        }
                    }
                    _ => {}
                }
            }
        }
        out
    }

    /// The step between contours and colour-bar ticks [dB]: [`contour_step_for`] the colour range,
    /// or a decade (20 dB) for a metric coloured by its logarithm (its ticks are values).
    pub fn contour_step(&self) -> f64 {
        if self.log_values {
            20.0
        } else {
            let (lo, hi) = colour_range(self);
            contour_step_for(lo, hi)
        }
    }

    /// A colour coordinate as text in the map's unit: the level to `decimals`, or the metric's
    /// value to three significant digits.
    pub fn text_of(&self, level: f64, decimals: usize) -> String {
        if self.log_values {
            self.value_text(10f64.powf(level / 20.0))
        } else {
            format!("{level:.decimals$}")
        }
    }

    /// A value (in `unit`) as text: a level to 0.1 dB, a metric to three significant digits, "—"
    /// for none (NaN).
    pub fn value_text(&self, v: f64) -> String {
        if !v.is_finite() {
            "—".into()
        } else if self.log_values {
            crate::format::sig(v, 3)
        } else {
            format!("{v:.1}")
        }
    }

    /// The legend's words for the contours: their step.
    pub fn contours_words(&self) -> String {
        if self.log_values {
            "contours every decade".into()
        } else {
            format!("contours every {} dB", self.contour_step())
        }
    }

    /// The contour levels drawn: every [`HeatMap::contour_step`] inside the colour range.
    pub fn contour_levels(&self) -> Vec<f64> {
        let (lo, hi) = colour_range(self);
        let step = self.contour_step();
        let mut l = (lo / step).ceil() * step;
        let mut out = vec![];
        while l < hi {
            if l > lo {
                out.push(l);
            }
            l += step;
        }
        out
    }

    /// Long CSV: one row per grid point.
    pub fn csv(&self) -> String {
        let level = format!("{} [{}]", self.quantity, self.unit);
        let header = ["x_m", "y_m", "side", level.as_str(), "noise_limited"].map(String::from);
        let mut table = CsvTable::new(header.into_iter().chain(self.columns.iter().map(|c| c.0.clone())));
        for (iy, &y) in self.y_m.iter().enumerate() {
            for (ix, &x) in self.x_m.iter().enumerate() {
                let v = self.values[iy][ix];
                let value = if self.log_values { shortest(v) } else { fixed(v, 3) };
                let cells = [x.to_string(), y.to_string(), ReceiverSide::of(y).label().to_string(), value, self.flagged[iy][ix].to_string()];
                table.row(cells.into_iter().chain(self.columns.iter().map(|c| fixed(c.1[iy][ix], 3))));
            }
        }
        table.finish()
    }

    /// The table for screen readers: rows y, columns x (the levels rounded to 0.1 dB, a metric to
    /// three significant digits).
    pub fn table(&self) -> (Vec<String>, Vec<Vec<String>>) {
        let mut cols = vec!["y [m] \\ x [m]".to_string()];
        cols.extend(self.x_m.iter().map(|x| super::figure::short(*x)));
        let rows = self
            .y_m
            .iter()
            .enumerate()
            .rev()
            .map(|(iy, &y)| {
                let mut r = vec![super::figure::short(y)];
                r.extend(self.values[iy].iter().zip(&self.flagged[iy]).map(|(v, f)| format!("{}{}", self.value_text(*v), if *f { "*" } else { "" })));
                r
            })
            .collect();
        (cols, rows)
    }

    /// A one-sentence description for `aria-label`.
    pub fn description(&self) -> String {
        if !self.has_data() {
            return format!("{}: no map yet", self.title);
        }
        let (lo, hi) = self.values.iter().flatten().filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
        format!("{}: from {} to {} {} over x {} … {} m and y {} … {} m", self.title, self.value_text(lo), self.value_text(hi), self.unit,
            super::figure::short(self.x_m[0]), super::figure::short(self.x_m[self.x_m.len() - 1]),
            super::figure::short(self.y_m[0]), super::figure::short(self.y_m[self.y_m.len() - 1]))
    }
}

/// `title` shortened until it `fits`: without its receiver count "(… receivers)", then without
/// "Vibration map: ", then cut at a word with "…".
pub fn fitted_title(title: &str, fits: impl Fn(&str) -> bool) -> String {
    let mut t = title.to_string();
    if fits(&t) {
        return t;
    }
    if let Some(i) = t.rfind(" (").filter(|_| t.ends_with(" receivers)")) {
        t.truncate(i);
        if fits(&t) {
            return t;
        }
    }
    if let Some(rest) = t.strip_prefix("Vibration map: ") {
        let mut chars = rest.chars();
        t = chars.next().map(|c| c.to_uppercase().chain(chars).collect()).unwrap_or_default();
        if fits(&t) {
            return t;
        }
    }
    let words: Vec<&str> = t.split(' ').collect();
    (1..words.len()).rev().map(|n| format!("{}…", words[..n].join(" ").trim_end_matches([',', ':', '—', ' ']))).find(|c| fits(c)).unwrap_or(t)
}

/// Draws a heat map on `area` (the plot area from [`HeatMap::layout`] of the area's size).
pub fn draw_heat_map<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, hm: &HeatMap, style: &PlotStyle) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    area.fill(&WHITE).map_err(e)?;
    let (w, h) = area.dim_in_pixel();
    let r = hm.layout(w as f64, h as f64, style);
    let px = |v: f64| style.px(v);
    let fs = |v: f64| px(v) * style.font_scale;
    let font = |size: f64| ("sans-serif", fs(size)).into_font().color(&BLACK);
    let grey = RGBColor(90, 90, 90);
    // The title within the canvas (the figcaption keeps every word).
    let room = w as f64 - r.left - px(6.0);
    let title = fitted_title(&hm.title, |t| area.estimate_text_size(t, &font(14.0)).map_or(true, |(tw, _)| f64::from(tw) <= room));
    area.draw_text(&title, &font(14.0), (r.left as i32, px(8.0) as i32)).map_err(e)?;
    let (lo, hi) = colour_range(hm);
    let ok = hm.has_data() && !hm.x_m.is_empty() && !hm.y_m.is_empty();
    // Cells.
    if ok {
        let (rows, cols) = (hm.row_bounds(), hm.col_bounds());
        for (iy, (u0, u1)) in rows.iter().enumerate() {
            for (ix, (x0, x1)) in cols.iter().enumerate() {
                let l = hm.levels_db[iy][ix];
                let (a, b) = (r.pt(*x0, *u1), r.pt(*x1, *u0));
                let c = if l.is_finite() { viridis((l - lo) / (hi - lo)) } else { RGBColor(220, 220, 220) };
                area.draw(&Rectangle::new([a, b], c.filled())).map_err(e)?;
                if hm.flagged[iy][ix] {
                    // Greyed and hatched: the level is limited by numerical noise.
                    area.draw(&Rectangle::new([a, b], RGBColor(255, 255, 255).mix(0.45).filled())).map_err(e)?;
                    let step = px(6.0).max(3.0) as i32;
                    let mut k = a.0 - (b.1 - a.1);
                    while k < b.0 {
                        let (mut p0, mut p1) = ((k, b.1), (k + (b.1 - a.1), a.1));
                        if p0.0 < a.0 {
                            p0 = (a.0, b.1 - (a.0 - p0.0));
                        }
                        if p1.0 > b.0 {
                            p1 = (b.0, a.1 + (p1.0 - b.0));
                        }
                        area.draw(&PathElement::new(vec![p0, p1], grey.stroke_width(1))).map_err(e)?;
                        k += step;
                    }
                }
            }
        }
    } else {
        area.draw_text("No map yet: it is computed after the results, in a worker of its own.", &font(13.0), (r.left as i32 + px(10.0) as i32, ((r.top + r.bottom) / 2.0) as i32)).map_err(e)?;
    }
    // Contours with labels (one label per level, on its longest segment's midpoint side).
    if ok {
        let mut levels: Vec<(f64, bool)> = hm.contour_levels().into_iter().map(|l| (l, false)).collect();
        if let Some(c) = hm.criterion_db.filter(|c| c.is_finite()) {
            levels.push((c, true));
        }
        // The side labels' corners and every contour label drawn so far (device pixels).
        let mut placed: Vec<(f64, f64, f64, f64)> = vec![
            (r.right - px(120.0), r.top, r.right, r.top + px(18.0)),
            (r.right - px(110.0), r.bottom - px(18.0), r.right, r.bottom),
        ];
        for (level, criterion) in levels {
            let segs = hm.contour(level);
            let (colour, width) = if criterion { (RGBColor(213, 94, 0), px(3.0) as u32) } else { (RGBColor(255, 255, 255), px(1.2).max(1.0) as u32) };
            for (p, q) in &segs {
                area.draw(&PathElement::new(vec![r.pt(p.0, p.1), r.pt(q.0, q.1)], colour.stroke_width(width.max(1)))).map_err(e)?;
            }
            // One label per side: the segment nearest the plot's right third whose label box
            // overlaps no other label and stays inside the plot.
            for side in [1.0f64, -1.0] {
                let target = r.x.0 + 0.72 * (r.x.1 - r.x.0);
                let text = if criterion { format!("{} (criterion)", hm.text_of(level, 0)) } else { hm.text_of(level, 0) };
                let (tw, th) = (px(3.6) * text.chars().count() as f64 + px(3.0), px(7.5));
                let mut candidates: Vec<&((f64, f64), (f64, f64))> = segs.iter().filter(|(p, _)| p.1.signum() == side).collect();
                candidates.sort_by(|a, b| (a.0 .0 - target).abs().total_cmp(&(b.0 .0 - target).abs()));
                let spot = candidates.into_iter().map(|(p, _)| (r.px_x(p.0), r.px_u(p.1))).find(|&(x, y)| {
                    let b = (x - tw, y - th, x + tw, y + th);
                    b.0 > r.left && b.2 < r.right && b.1 > r.top && b.3 < r.bottom && placed.iter().all(|o: &(f64, f64, f64, f64)| b.2 < o.0 || b.0 > o.2 || b.3 < o.1 || b.1 > o.3)
                });
                if let Some((x, y)) = spot {
                    placed.push((x - tw, y - th, x + tw, y + th));
                    let (x, y) = (x.round() as i32, y.round() as i32);
                    let f = ("sans-serif", fs(11.0)).into_font().color(&BLACK).pos(Pos::new(HPos::Center, VPos::Center));
                    area.draw(&Rectangle::new([(x - tw as i32, y - th as i32), (x + tw as i32, y + th as i32)], WHITE.mix(0.8).filled())).map_err(e)?;
                    area.draw_text(&text, &f, (x, y)).map_err(e)?;
                }
            }
        }
    }
    // The track: two rails at ±0.75 m, the sleepers' band, and the discrete source (the crossing at x = 0).
    let (ul, ur) = (r.px_u(plan_u(2.0)), r.px_u(plan_u(-2.0)));
    area.draw(&Rectangle::new([(r.left as i32, ul as i32), (r.right as i32, ur as i32)], RGBColor(235, 230, 220).filled())).map_err(e)?;
    for (y, name) in [(RAIL_Y_M, "crossing rail"), (-RAIL_Y_M, "plain rail")] {
        let v = r.px_u(plan_u(y)) as i32;
        area.draw(&PathElement::new(vec![(r.left as i32, v), (r.right as i32, v)], BLACK.stroke_width(px(2.0) as u32))).map_err(e)?;
        let f = ("sans-serif", fs(10.0)).into_font().color(&grey).pos(Pos::new(HPos::Left, if y > 0.0 { VPos::Bottom } else { VPos::Top }));
        area.draw_text(name, &f, (r.left as i32 + px(4.0) as i32, v + if y > 0.0 { -(px(2.0) as i32) } else { px(2.0) as i32 })).map_err(e)?;
    }
    if let Some((at, name)) = hm.source.as_ref().filter(|(at, _)| r.x.0 < *at && r.x.1 > *at) {
        let x = r.px_x(*at) as i32;
        area.draw(&PathElement::new(vec![(x, ul as i32), (x, ur as i32)], RGBColor(213, 94, 0).stroke_width(px(4.0) as u32))).map_err(e)?;
        let f = ("sans-serif", fs(10.0)).into_font().color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
        area.draw_text(name, &f, (x + px(4.0) as i32, ((ul + ur) / 2.0) as i32)).map_err(e)?;
    }
    // The receiver.
    if ok {
        let (x, y) = r.pt(hm.receiver.0, plan_u(hm.receiver.1));
        let s = px(7.0) as i32;
        area.draw(&Circle::new((x, y), s, WHITE.stroke_width(px(4.0) as u32))).map_err(e)?;
        area.draw(&Circle::new((x, y), s, BLACK.stroke_width(px(2.0) as u32))).map_err(e)?;
        area.draw(&PathElement::new(vec![(x - s - 3, y), (x + s + 3, y)], BLACK.stroke_width(px(1.5) as u32))).map_err(e)?;
        area.draw(&PathElement::new(vec![(x, y - s - 3), (x, y + s + 3)], BLACK.stroke_width(px(1.5) as u32))).map_err(e)?;
    }
    if let (true, Some((cx, cy))) = (ok, hm.cursor) {
        let (x, y) = r.pt(cx, plan_u(cy));
        let s = px(9.0) as i32;
        area.draw(&Rectangle::new([(x - s, y - s), (x + s, y + s)], WHITE.stroke_width(px(4.0) as u32))).map_err(e)?;
        area.draw(&Rectangle::new([(x - s, y - s), (x + s, y + s)], RGBColor(0, 90, 181).stroke_width(px(2.0) as u32))).map_err(e)?;
    }
    // Frame and axes.
    area.draw(&Rectangle::new([(r.left as i32, r.top as i32), (r.right as i32, r.bottom as i32)], BLACK.stroke_width(1))).map_err(e)?;
    let tick_font = ("sans-serif", fs(11.0)).into_font().color(&BLACK);
    let step = if style.compact { 20.0 } else { 10.0 };
    let mut xt = (r.x.0 / step).ceil() * step;
    while xt <= r.x.1 {
        let x = r.px_x(xt) as i32;
        area.draw(&PathElement::new(vec![(x, r.bottom as i32), (x, r.bottom as i32 + px(4.0) as i32)], BLACK.stroke_width(1))).map_err(e)?;
        area.draw_text(&format!("{xt:.0}"), &tick_font.clone().pos(Pos::new(HPos::Center, VPos::Top)), (x, r.bottom as i32 + px(6.0) as i32)).map_err(e)?;
        xt += step;
    }
    let xl = x_axis_label(hm.source.as_ref());
    area.draw_text(&xl, &font(12.0).pos(Pos::new(HPos::Center, VPos::Top)), (((r.left + r.right) / 2.0) as i32, r.bottom as i32 + px(22.0) as i32)).map_err(e)?;
    let yticks: &[f64] = if style.compact { &[2.0, 10.0, 50.0] } else { &[2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0] };
    for &yt in yticks.iter().flat_map(|y| [*y, -*y]).collect::<Vec<_>>().iter().chain([0.0].iter()) {
        let u = plan_u(yt);
        if u < r.u.0 || u > r.u.1 {
            continue;
        }
        let y = r.px_u(u) as i32;
        area.draw(&PathElement::new(vec![(r.left as i32 - px(4.0) as i32, y), (r.left as i32, y)], BLACK.stroke_width(1))).map_err(e)?;
        area.draw_text(&format!("{yt:.0}"), &tick_font.clone().pos(Pos::new(HPos::Right, VPos::Center)), (r.left as i32 - px(6.0) as i32, y)).map_err(e)?;
    }
    let yl = ("sans-serif", fs(12.0)).into_font().color(&BLACK).transform(FontTransform::Rotate270).pos(Pos::new(HPos::Center, VPos::Top));
    area.draw_text("y across [m] (log)", &yl, (px(4.0) as i32, ((r.top + r.bottom) / 2.0) as i32)).map_err(e)?;
    let side_font = ("sans-serif", fs(10.0)).into_font().color(&grey).pos(Pos::new(HPos::Right, VPos::Top));
    area.draw_text("crossing-rail side", &side_font, (r.right as i32 - px(4.0) as i32, r.top as i32 + px(4.0) as i32)).map_err(e)?;
    let side_font = ("sans-serif", fs(10.0)).into_font().color(&grey).pos(Pos::new(HPos::Right, VPos::Bottom));
    area.draw_text("plain-rail side", &side_font, (r.right as i32 - px(4.0) as i32, r.bottom as i32 - px(4.0) as i32)).map_err(e)?;
    // Colour bar with its unit, and the legend of the marks.
    let (b0, b1) = (r.right + px(14.0), r.right + px(30.0));
    let n = 64;
    for k in 0..n {
        let (t0, t1) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
        let (y0, y1) = (r.bottom - t0 * (r.bottom - r.top), r.bottom - t1 * (r.bottom - r.top));
        area.draw(&Rectangle::new([(b0 as i32, y1 as i32), (b1 as i32, y0 as i32 + 1)], viridis(0.5 * (t0 + t1)).filled())).map_err(e)?;
    }
    area.draw(&Rectangle::new([(b0 as i32, r.top as i32), (b1 as i32, r.bottom as i32)], BLACK.stroke_width(1))).map_err(e)?;
    let step = hm.contour_step();
    let mut l = (lo / step).ceil() * step;
    while l <= hi + 1e-9 {
        let y = (r.bottom - (l - lo) / (hi - lo) * (r.bottom - r.top)) as i32;
        area.draw(&PathElement::new(vec![(b1 as i32, y), (b1 as i32 + px(3.0) as i32, y)], BLACK.stroke_width(1))).map_err(e)?;
        area.draw_text(&hm.text_of(l, 0), &tick_font.clone().pos(Pos::new(HPos::Left, VPos::Center)), (b1 as i32 + px(5.0) as i32, y)).map_err(e)?;
        l += step;
    }
    let unit = ("sans-serif", fs(11.0)).into_font().color(&BLACK).transform(FontTransform::Rotate90).pos(Pos::new(HPos::Center, VPos::Top));
    area.draw_text(&format!("{} [{}]", hm.symbol, hm.unit), &unit, ((w as f64 - px(2.0)) as i32, ((r.top + r.bottom) / 2.0) as i32)).map_err(e)?;
    let legend = ("sans-serif", fs(11.0)).into_font().color(&BLACK);
    let ly = (px(26.0)) as i32;
    let mut lx = r.left as i32;
    let sw = px(14.0) as i32;
    for item in hm.legend() {
        match item {
            MapLegend::Receiver => {
                area.draw(&Circle::new((lx + sw / 2, ly + sw / 2), (sw / 2) as u32, BLACK.stroke_width(px(2.0) as u32))).map_err(e)?;
                area.draw_text("receiver", &legend, (lx + sw + 4, ly)).map_err(e)?;
                lx += sw + px(66.0) as i32;
            }
            MapLegend::NoiseLimited => {
                area.draw(&Rectangle::new([(lx, ly), (lx + sw, ly + sw)], RGBColor(200, 200, 200).filled())).map_err(e)?;
                for k in [0, sw / 2] {
                    area.draw(&PathElement::new(vec![(lx + k, ly + sw), (lx + k + sw / 2, ly)], grey.stroke_width(1))).map_err(e)?;
                }
                area.draw_text(if style.compact { "noise-limited" } else { "hatched: noise-limited (numerical)" }, &legend, (lx + sw + 4, ly)).map_err(e)?;
                lx += sw + if style.compact { px(86.0) } else { px(200.0) } as i32;
            }
            MapLegend::Criterion => {
                area.draw(&PathElement::new(vec![(lx, ly + sw / 2), (lx + sw + 6, ly + sw / 2)], RGBColor(213, 94, 0).stroke_width(px(3.0) as u32))).map_err(e)?;
                area.draw_text("criterion", &legend, (lx + sw + 10, ly)).map_err(e)?;
                lx += sw + px(70.0) as i32;
            }
            MapLegend::Contours if !style.compact => {
                area.draw(&PathElement::new(vec![(lx, ly + sw / 2), (lx + sw + 6, ly + sw / 2)], RGBColor(160, 160, 160).stroke_width(px(1.5) as u32))).map_err(e)?;
                area.draw_text(&hm.contours_words(), &legend, (lx + sw + 10, ly)).map_err(e)?;
            }
            MapLegend::Contours => {}
        }
    }
    Ok(())
}

/// The heat map as a standalone SVG document.
pub fn heat_map_svg(hm: &HeatMap, style: &PlotStyle, width: u32, height: u32) -> Result<String, String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        let style = PlotStyle { scale: 1.0, compact: false, font_scale: 1.24, ..style.clone() };
        draw_heat_map(&root, hm, &style)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// Level against distance on both sides along the receiver line: overall (solid) and, with
/// `band`, that band (dashed); `criterion_db` as a reference line.
pub fn distance_figure(map: &VibrationMap, band: Option<usize>, unit: &str, criterion_db: Option<f64>) -> Figure {
    let curves_of = map.distance_curves();
    let band = band.filter(|&b| b < map.band_hz.len());
    let band_name = band.map(|b| format!("{} Hz band", super::band_number(map.band_hz[b]).map(super::nominal_band_label).unwrap_or_default()));
    let mut curves = vec![];
    let mut labels = vec![];
    for (i, c) in curves_of.iter().enumerate() {
        labels.push(c.side.label().to_string());
        curves.push(Curve { scenario: i, series: "overall".into(), kind: LineKind::Solid, points: c.distance_m.iter().copied().zip(c.overall_db.iter().copied()).collect(), markers: true, reference: false });
        if let (Some(b), Some(name)) = (band, &band_name) {
            let pts = c.distance_m.iter().copied().zip(c.band_db.iter().map(|r| r.get(b).copied().unwrap_or(f64::NAN))).collect();
            curves.push(Curve { scenario: i, series: name.clone(), kind: LineKind::Dashed, points: pts, markers: false, reference: false });
        }
    }
    if let (Some(l), false) = (criterion_db.filter(|c| c.is_finite()), curves.is_empty()) {
        let (d0, d1) = (map.y_m.iter().map(|y| y.abs()).fold(f64::INFINITY, f64::min), map.y_m.iter().map(|y| y.abs()).fold(0.0, f64::max));
        curves.push(Curve { scenario: 0, series: format!("criterion {l} {unit}"), kind: LineKind::DashDot, points: vec![(d0, l), (d1, l)], markers: false, reference: true });
    }
    // The FTA's curves are overall levels: beside the overall level, in its reference.
    if band.is_none() && !curves.is_empty() {
        curves.extend(fta_reference_curves(&curves_of, 20.0 * (crate::assessment::VDB_REFERENCE_M_PER_S / map.reference_m_per_s).log10()));
    }
    let x_line = map.x_m.get(map.receiver_index.1).copied().unwrap_or(0.0);
    Figure {
        title: format!("Level against distance along x = {} m", super::figure::short(x_line)),
        x: Axis::new("Distance from the track centre line [m]", "distance [m]", Scale::Log, (4.0, 100.0)),
        y: Axis::new(format!("L_v [{unit}]"), format!("level [{unit}]"), Scale::Linear, (40.0, 100.0)),
        curves,
        empty_message: "No map yet: it is computed after the results.".into(),
        scenario_labels: labels,
        subtitle: None,
    }
}

/// The map's assessment metric against distance on both sides along the receiver line, with its
/// criterion's limit as a reference line (`None` without a metric). A metric that is not a level is
/// drawn on a log axis.
pub fn metric_distance_figure(map: &VibrationMap) -> Option<Figure> {
    let m = map.metric.as_ref()?;
    let symbol = crate::assessment::metric_symbol(&m.key).unwrap_or("value");
    let curves_of = map.distance_curves();
    let mut curves: Vec<Curve> = curves_of
        .iter()
        .enumerate()
        .map(|(i, c)| Curve { scenario: i, series: symbol.to_string(), kind: LineKind::Solid, points: c.distance_m.iter().copied().zip(c.metric.iter().copied()).collect(), markers: true, reference: false })
        .collect();
    if let (Some(c), false) = (&m.criterion, curves.is_empty()) {
        let (d0, d1) = (map.y_m.iter().map(|y| y.abs()).fold(f64::INFINITY, f64::min), map.y_m.iter().map(|y| y.abs()).fold(0.0, f64::max));
        let series = format!("{} {}: {} {}", c.standard, c.check, crate::format::sig(c.limit, 3), c.unit);
        curves.push(Curve { scenario: 0, series, kind: LineKind::DashDot, points: vec![(d0, c.limit), (d1, c.limit)], markers: false, reference: true });
    }
    if m.key == FTA_LV_KEY && !curves.is_empty() {
        curves.extend(fta_reference_curves(&curves_of, 0.0));
    }
    let scale = if crate::assessment::is_level_unit(&m.unit) { Scale::Linear } else { Scale::Log };
    let x_line = map.x_m.get(map.receiver_index.1).copied().unwrap_or(0.0);
    Some(Figure {
        title: format!("{symbol} against distance along x = {} m", super::figure::short(x_line)),
        x: Axis::new("Distance from the track centre line [m]", "distance [m]", Scale::Log, (4.0, 100.0)),
        y: Axis::new(format!("{symbol} [{}]", m.unit), format!("{} [{}]", m.key, m.unit), scale, (1e-3, 1.0)),
        curves,
        empty_message: "No map yet: it is computed after the results.".into(),
        scenario_labels: curves_of.iter().map(|c| c.side.label().to_string()).collect(),
        subtitle: Some(m.standard.clone()),
    })
}

/// The assessment metric the FTA's base curves are drawn beside.
const FTA_LV_KEY: &str = "fta_lv_max_vdb";

/// The FTA 2018 base curves of the distance curves (grey reference lines: locomotive-powered
/// dashed, rapid transit dotted), `shift_db` added to their VdB; where the curves are fitted only.
fn fta_reference_curves(curves_of: &[DistanceCurve], shift_db: f64) -> Vec<Curve> {
    let Some(c) = curves_of.first() else { return vec![] };
    c.fta_base_curves
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let points = c.distance_m.iter().zip(&f.level_vdb).filter_map(|(&d, l)| l.map(|l| (d, l + shift_db))).collect();
            let kind = if i == 0 { LineKind::Dashed } else { LineKind::Dotted };
            Curve { scenario: 0, series: f.name.clone(), kind, points, markers: false, reference: true }
        })
        .collect()
}

/// The distance per side beyond which `levels` (overall or a band) stay at or below `limit` [dB]:
/// (side, distance) with `None` when the farthest receiver is still above.
pub fn criterion_distances(map: &VibrationMap, band: Option<usize>, limit: f64) -> Vec<(ReceiverSide, Option<f64>)> {
    map.distance_curves()
        .iter()
        .map(|c: &DistanceCurve| {
            let levels: Vec<f64> = match band {
                None => c.overall_db.clone(),
                Some(b) => c.band_db.iter().map(|r| r.get(b).copied().unwrap_or(f64::NAN)).collect(),
            };
            (c.side, c.first_met(&levels, limit))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic map: L = 100 − 20 log10(|y|) − 0.1 |x| (+3 dB on the crossing-rail side).
    fn synthetic() -> VibrationMap {
        let x = vec![-20.0, -10.0, 0.0, 10.0, 20.0];
        let y = vec![-50.0, -20.0, -8.0, -4.0, 4.0, 8.0, 20.0, 50.0];
        let l = |x: f64, y: f64| 100.0 - 20.0 * y.abs().log10() - 0.1 * x.abs() + if y > 0.0 { 3.0 } else { 0.0 };
        let levels: Vec<Vec<f64>> = y.iter().map(|&y| x.iter().map(|&x| l(x, y)).collect()).collect();
        VibrationMap {
            band_levels_db: levels.iter().map(|r| r.iter().map(|v| vec![v - 5.0, v - 10.0]).collect()).collect(),
            noisy_bands: y.iter().map(|&y| x.iter().map(|_| vec![false, y.abs() > 30.0]).collect()).collect(),
            noise_limited: y.iter().map(|&y| x.iter().map(|_| y.abs() > 30.0).collect()).collect(),
            levels_db: levels,
            x_m: x,
            y_m: y,
            band_hz: vec![63.0, 80.0],
            reference_m_per_s: 1e-9,
            receiver_index: (5, 2),
            ..Default::default()
        }
    }

    /// The track's mark: the crossing at 0, a rail joint at its position, none for a wheel flat
    /// (its impacts are all along the passage); the x axis names it too.
    #[test]
    fn the_source_is_marked_where_it_acts() {
        let preset = |k: &str| crate::scenario::presets::find(k).unwrap().scenario();
        assert_eq!(source_marker(&preset("reference")), Some((0.0, "crossing".to_string())));
        let mut joint = preset("dipped-joint");
        joint.excitation.rail_joint.position_m = 12.0;
        assert_eq!(source_marker(&joint), Some((12.0, "rail joint".to_string())));
        assert_eq!(source_marker(&preset("wheel-flat-50mm-80kmh")), None);
        assert_eq!(x_axis_label(source_marker(&preset("reference")).as_ref()), "x along the track [m] (crossing at 0, travel →)");
        assert_eq!(x_axis_label(source_marker(&joint).as_ref()), "x along the track [m] (rail joint at 12, travel →)");
        assert_eq!(x_axis_label(None), "x along the track [m] (travel →)");
    }

    /// The legend names only what is drawn: a criterion beyond the map's range (PPV's guide value
    /// far above the ground's) has no contour and no entry; the hatching only where a point is
    /// noise-limited; nothing before a map.
    #[test]
    fn the_legend_names_only_what_the_map_draws() {
        use MapLegend::*;
        let m = synthetic();
        assert_eq!(heat_map(&m, None, "dB", Some(80.0)).legend(), [Receiver, NoiseLimited, Criterion, Contours]);
        assert_eq!(heat_map(&m, None, "dB", Some(200.0)).legend(), [Receiver, NoiseLimited, Contours]);
        assert!(heat_map(&m, None, "dB", Some(200.0)).contour(200.0).is_empty());
        // Band 0 has no noisy point.
        assert_eq!(heat_map(&m, Some(0), "dB", None).legend(), [Receiver, Contours]);
        assert!(heat_map(&VibrationMap::default(), None, "dB", Some(80.0)).legend().is_empty());
    }

    /// A metric that is not a level: coloured by its logarithm, shown in its unit (hover text,
    /// table, CSV and the colour bar's ticks), its criterion as a contour and a line.
    #[test]
    fn a_metric_map_is_shown_in_its_unit() {
        let mut m = synthetic();
        // MTVV ∝ 1/|y|: 0.1 m/s² at 1 m.
        let values: Vec<Vec<f64>> = m.y_m.iter().map(|&y| m.x_m.iter().map(|_| 0.1 / y.abs()).collect()).collect();
        let criterion = crate::ground::map::MetricCriterion { standard: "ISO".into(), check: "night".into(), limit: 0.005, unit: "m/s²".into() };
        m.metric = Some(crate::ground::map::MetricGrid { key: "iso2631_mtvv_m_per_s2".into(), name: "MTVV".into(), unit: "m/s²".into(), standard: "ISO 2631".into(), values, criterion: Some(criterion), unavailable: None });
        let hm = metric_heat_map(&m).unwrap();
        assert!(hm.log_values && hm.symbol == "MTVV" && hm.unit == "m/s²");
        assert!((hm.levels_db[5][2] - 20.0 * (0.1f64 / 8.0).log10()).abs() < 1e-12);
        assert_eq!(hm.contour_step(), 20.0);
        assert!((hm.criterion_db.unwrap() - 20.0 * 0.005f64.log10()).abs() < 1e-12);
        assert_eq!(hm.text_of(-40.0, 0), "0.01");
        assert_eq!(hm.table().1[2][1], "0.0125");
        assert!(hm.csv().lines().next().unwrap().ends_with("MTVV [m/s²],noise_limited"));
        assert!(hm.csv().contains("0,8,crossing-rail side,0.0125,false"), "{}", hm.csv());
        assert!(hm.description().contains("from 0.002 to 0.025 m/s²"), "{}", hm.description());
        // 0.1/|y| ≤ 0.005 from 20 m.
        let f = metric_distance_figure(&m).unwrap();
        assert_eq!(f.curves.len(), 3);
        assert!(f.y.label.contains("MTVV [m/s²]") && f.y.scale == Scale::Log);
        let d = m.distance_curves();
        assert!(d.iter().all(|c| (c.metric_first_met_m.unwrap() - 20.0).abs() < 1e-9));
        // A level metric is coloured as it is.
        m.metric.as_mut().unwrap().unit = "VdB re 1 µin/s".into();
        assert!(!metric_heat_map(&m).unwrap().log_values);
        assert!(metric_heat_map(&synthetic()).is_none());
        // A point without a value: "—" in the table, an empty CSV cell.
        m.metric.as_mut().unwrap().values[5][2] = f64::NAN;
        let hm = metric_heat_map(&m).unwrap();
        assert_eq!(hm.table().1[2][3], "—");
        assert!(hm.csv().contains("0,8,crossing-rail side,,false"), "{}", hm.csv());
    }

    /// The FTA base curves: grey reference lines beside the overall level (in its reference) and
    /// beside FTA L_V (in VdB), only where they are fitted (3.05–91.4 m), not beside a band or
    /// another metric.
    #[test]
    fn the_fta_base_curves_stand_beside_the_overall_level_and_fta_lv() {
        let mut m = synthetic();
        m.speed_km_per_h = 80.0;
        let fta = |f: &Figure| f.curves.iter().filter(|c| c.reference && c.series.starts_with("FTA 2018")).cloned().collect::<Vec<_>>();
        let overall = fta(&distance_figure(&m, None, "dB re 1e-9 m/s", None));
        assert_eq!(overall.len(), 2);
        // Distances 4, 8, 20, 50 m on the crossing-rail side; +28.1 dB from VdB to re 1e-9 m/s.
        let want = crate::assessment::fta_general::BaseCurve::RapidTransit.level_vdb(8.0, 80.0).unwrap() + 10.0 + 20.0 * 25.4f64.log10();
        assert_eq!(overall[1].points.len(), 4);
        assert!((overall[1].points[1].1 - want).abs() < 1e-9, "{:?}", overall[1].points);
        assert!(fta(&distance_figure(&m, Some(0), "dB re 1e-9 m/s", None)).is_empty());
        let values: Vec<Vec<f64>> = m.y_m.iter().map(|&y| m.x_m.iter().map(|_| 90.0 - 20.0 * y.abs().log10()).collect()).collect();
        m.metric = Some(crate::ground::map::MetricGrid { key: "fta_lv_max_vdb".into(), name: "FTA L_V".into(), unit: "VdB re 1 µin/s".into(), standard: "FTA 2018".into(), values, criterion: None, unavailable: None });
        let lv = fta(&metric_distance_figure(&m).unwrap());
        assert!((lv[1].points[1].1 - (want - 20.0 * 25.4f64.log10())).abs() < 1e-9);
        m.metric.as_mut().unwrap().key = "ppv_mm_per_s".into();
        assert!(fta(&metric_distance_figure(&m).unwrap()).is_empty());
    }

    #[test]
    fn the_heat_map_shows_the_chosen_quantity_with_its_flags() {
        let m = synthetic();
        let hm = heat_map(&m, None, "dB re 1e-9 m/s", Some(70.0));
        assert_eq!(hm.levels_db, m.levels_db);
        assert_eq!(hm.receiver, (0.0, 8.0));
        assert!(hm.flagged[0][0] && !hm.flagged[4][0]);
        let b = heat_map(&m, Some(1), "dB re 1e-9 m/s", None);
        assert_eq!(b.quantity, "80 Hz band");
        assert!((b.levels_db[5][2] - (m.levels_db[5][2] - 10.0)).abs() < 1e-12);
        assert_eq!(heat_map(&m, Some(9), "u", None).quantity, "overall level");
        let csv = hm.csv();
        assert_eq!(csv.lines().count(), 1 + 5 * 8);
        assert!(csv.lines().next().unwrap().starts_with("x_m,y_m,side,overall level [dB re 1e-9 m/s]"));
        assert!(csv.contains("0,8,crossing-rail side,"), "{csv}");
        let (cols, rows) = hm.table();
        assert_eq!((cols.len(), rows.len()), (6, 8));
        assert!(rows[0][1].ends_with('*'), "the farthest row is flagged");
    }

    /// Contours lie where the interpolated level equals the contour level, on one side only.
    #[test]
    fn contours_interpolate_between_grid_points_and_never_cross_the_track() {
        let m = synthetic();
        let hm = heat_map(&m, None, "dB", None);
        // At x = 0, crossing-rail side: L = 103 − 20 log10 y; the 80 dB contour between y = 8 and 20.
        let segs = hm.contour(80.0);
        assert!(!segs.is_empty());
        for (p, q) in &segs {
            assert_eq!(p.1.signum(), q.1.signum(), "a contour crosses the track");
        }
        // The level interpolated linearly in u at each end point equals 80 dB.
        for (p, _) in &segs {
            let iy = hm.y_m.iter().position(|&y| plan_u(y) > p.1).unwrap();
            let (ua, ub) = (plan_u(hm.y_m[iy - 1]), plan_u(hm.y_m[iy]));
            let ix = hm.x_m.iter().position(|&x| x >= p.0).unwrap().max(1);
            let (xa, xb) = (hm.x_m[ix - 1], hm.x_m[ix]);
            let (s, t) = ((p.0 - xa) / (xb - xa), (p.1 - ua) / (ub - ua));
            let l = |iy: usize, ix: usize| hm.levels_db[iy][ix];
            let bil = (1.0 - s) * (1.0 - t) * l(iy - 1, ix - 1) + s * (1.0 - t) * l(iy - 1, ix) + (1.0 - s) * t * l(iy, ix - 1) + s * t * l(iy, ix);
            // On a cell edge (where marching squares puts the points) bilinear is linear.
            assert!((bil - 80.0).abs() < 1e-9, "{bil} at {p:?}");
        }
        assert!(hm.contour(200.0).is_empty());
        // Colour range 60 … 95 dB (data 64.0 … 91.0): every 5 dB inside it, not on its ends.
        assert_eq!(hm.contour_step(), 5.0);
        assert_eq!(hm.contour_levels(), vec![65.0, 70.0, 75.0, 80.0, 85.0, 90.0]);
    }

    /// The step cuts the colour range into at most 8 intervals with the finest of 1, 2, 3, 5, 10,
    /// 20 dB: 3 to 7 contours inside every range the colour scale makes (5 to 60 dB, 5 dB steps).
    #[test]
    fn the_contour_step_follows_the_range() {
        for (range, step) in [(5.0, 1.0), (10.0, 2.0), (15.0, 2.0), (20.0, 3.0), (25.0, 5.0), (40.0, 5.0), (45.0, 10.0), (60.0, 10.0), (200.0, 20.0)] {
            assert_eq!(contour_step_for(70.0, 70.0 + range), step, "{range} dB");
        }
        for lo in [-5.0, 0.0, 35.0, 60.0] {
            for k in 1..=12 {
                let hi = lo + 5.0 * k as f64;
                let step = contour_step_for(lo, hi);
                let inside = (((hi - 1e-9) / step).floor() - (lo / step).floor()) as usize;
                assert!((4..=8).contains(&inside), "{lo} … {hi} dB every {step}: {inside} contours");
            }
        }
        // A 0 … 15 dB excess map: every 2 dB, and the legend says so.
        let mut m = synthetic();
        let n = (m.x_m.len() * m.y_m.len() - 1) as f64;
        let nx = m.x_m.len();
        m.levels_db = (0..m.y_m.len()).map(|iy| (0..nx).map(|ix| 0.5 + 14.0 * (iy * nx + ix) as f64 / n).collect()).collect();
        let hm = heat_map(&m, None, "dB", None);
        assert_eq!(colour_range(&hm), (0.0, 15.0));
        assert_eq!(hm.contour_levels(), vec![2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0]);
        assert_eq!(hm.contours_words(), "contours every 2 dB");
    }

    /// A title too wide for the canvas loses its receiver count, then "Vibration map: ", then words.
    #[test]
    fn a_long_title_is_shortened_to_fit() {
        let t = "Vibration map: overall level, crossing's excess over plain line — 50 mm wheel flat (21 × 31 receivers)";
        let within = |n: usize| move |s: &str| s.chars().count() <= n;
        assert_eq!(fitted_title(t, within(200)), t);
        assert_eq!(fitted_title(t, within(90)), "Vibration map: overall level, crossing's excess over plain line — 50 mm wheel flat");
        assert_eq!(fitted_title(t, within(70)), "Overall level, crossing's excess over plain line — 50 mm wheel flat");
        let cut = fitted_title(t, within(40));
        assert_eq!(cut, "Overall level, crossing's excess over…");
        assert!(within(40)(&cut));
    }

    #[test]
    fn plot_coordinates_round_trip_and_snap_to_the_grid() {
        let hm = heat_map(&synthetic(), None, "dB", None);
        let r = hm.layout(900.0, 500.0, &PlotStyle::default());
        let (x, y) = (10.0, -20.0);
        let (px, py) = r.pt(x, plan_u(y));
        let (bx, by) = r.position(px as f64, py as f64).unwrap();
        assert!((bx - x).abs() < 0.2 && (by - y).abs() < 0.3, "{bx} {by}");
        assert_eq!(hm.nearest(bx, by), Some((1, 3)));
        assert_eq!(hm.nearest(11.0, 6.5), Some((5, 3)));
        assert!(r.position(1.0, 1.0).is_none());
        assert!((plan_y(plan_u(-37.0)) + 37.0).abs() < 1e-12);
    }

    #[test]
    fn distance_curves_per_side_with_the_criterion_distance() {
        let m = synthetic();
        let fig = distance_figure(&m, Some(0), "dB re 1e-9 m/s", Some(80.0));
        let sides: Vec<_> = fig.curves.iter().filter(|c| !c.reference).map(|c| (c.scenario, c.series.clone())).collect();
        assert_eq!(sides.len(), 4);
        assert_eq!(fig.scenario_labels, vec!["crossing-rail side", "plain-rail side"]);
        assert!(fig.curves.iter().any(|c| c.reference && c.points[0].1 == 80.0));
        // L = 103 − 20 log10 d on the crossing-rail side: 80 dB at d = 10^(23/20) = 14.1 m, log-linear
        // interpolation between 8 and 20 m is exact for a level linear in log d.
        let d = criterion_distances(&m, None, 80.0);
        assert_eq!(d[0].0, ReceiverSide::CrossingRail);
        assert!((d[0].1.unwrap() - 10f64.powf(23.0 / 20.0)).abs() < 1e-9, "{d:?}");
        assert!((d[1].1.unwrap() - 10.0).abs() < 1e-9, "{d:?}");
        assert_eq!(criterion_distances(&m, None, 40.0)[0].1, None);
        let svg = crate::plots::figure_to_svg(&fig, &PlotStyle::default(), 800, 480).unwrap();
        assert!(svg.contains("Distance from the track"));
        let svg = heat_map_svg(&heat_map(&m, None, "dB re 1e-9 m/s", Some(80.0)), &PlotStyle::default(), 960, 560).unwrap();
        assert!(svg.contains("L_v [dB re 1e-9 m/s]") && svg.contains("crossing rail") && svg.contains("receiver"));
        let empty = heat_map_svg(&heat_map(&VibrationMap::default(), None, "dB", None), &PlotStyle::default(), 400, 300).unwrap();
        assert!(empty.contains("No map yet"));
    }
}
