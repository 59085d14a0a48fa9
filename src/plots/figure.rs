//! A backend-independent description of a chart ([`Figure`]) and the one function that draws it.

use super::csv::{shortest, CsvTable};
use super::{nominal_band_label, PlotStyle, PALETTE};
use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::ops::Range;

/// How an axis maps its values (always in physical units) to the page.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    Linear,
    /// Logarithmic, decades labelled.
    Log,
    /// One-third-octave band centres on a log axis, labelled with nominal values (IEC 61260-1).
    Bands,
    /// Like `Bands`, but decreasing to the right (wavelengths: long waves left, short right).
    ReversedBands,
}

/// One axis: its label (with the unit), the CSV column name (with the unit) and its scale.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub label: String,
    pub csv: String,
    pub scale: Scale,
    /// Range used when there is no data [physical units].
    pub default_range: (f64, f64),
    /// Forces this range instead of fitting the data.
    pub fixed_range: Option<(f64, f64)>,
    /// Values at or below this stand for "negligible" (a floor the chain reports): they are not
    /// marked as cut when they fall below the axis.
    pub floor: Option<f64>,
    /// On the y axis: while only one scenario is drawn, each quantity (series) along this axis
    /// gets its own colour (a time history with its running RMS); with pinned scenarios the
    /// colours tell the scenarios apart again and the line styles the quantities.
    pub series_colours: bool,
    /// Names of the whole-number positions 1, 2, … (categories such as a study's inputs): the
    /// tick labels of a linear axis; empty for numbers.
    pub categories: Vec<String>,
}

impl Axis {
    pub fn new(label: impl Into<String>, csv: impl Into<String>, scale: Scale, default_range: (f64, f64)) -> Self {
        Self { label: label.into(), csv: csv.into(), scale, default_range, fixed_range: None, floor: None, series_colours: false, categories: vec![] }
    }

    /// The category drawn at x (the nearest whole position 1, 2, …), if any.
    pub fn category_at(&self, x: f64) -> Option<String> {
        let i = x.round();
        (i >= 1.0 && (x - i).abs() < 0.5).then(|| self.categories.get(i as usize - 1).cloned()).flatten()
    }
}

/// The x and y ranges the figure is drawn with (physical units).
fn ranges(fig: &Figure) -> ((f64, f64), (f64, f64)) {
    let data_curves = || fig.curves.iter().filter(|c| fig.has_data() || c.reference);
    let xs = data_curves().flat_map(|c| c.points.iter().map(|p| p.0));
    let ys = data_curves().flat_map(|c| c.points.iter().map(|p| p.1));
    let x = if fig.has_data() { fit_range(&fig.x, xs, 0.0) } else { fig.x.fixed_range.unwrap_or(fig.x.default_range) };
    let y = if fig.has_data() { fit_range(&fig.y, ys, 0.06) } else { fig.y.fixed_range.unwrap_or(fig.y.default_range) };
    (x, y)
}

/// The values of `fig` that lie below its y axis as drawn, and the note that says so
/// ("▼ 3 values below the axis, lowest −12.5"); `None` when every value is on the chart.
pub fn cut_note(fig: &Figure) -> Option<(Vec<(f64, f64, usize)>, String)> {
    if !fig.has_data() {
        return None;
    }
    let ((x0, x1), (y0, y1)) = ranges(fig);
    let cut = below_axis(fig, y0.min(y1), (x0, x1));
    if cut.is_empty() {
        return None;
    }
    let lowest = cut.iter().map(|c| c.1).fold(f64::INFINITY, f64::min);
    let note = format!("▼ {} value{} below the axis, lowest {}", cut.len(), if cut.len() == 1 { "" } else { "s" }, short(lowest));
    Some((cut, note))
}

/// The data points of `fig` below the bottom of a y axis starting at `bottom` (inside the x
/// range): (x, y, scenario). The chart marks them, so that no value leaves the axis unsaid.
pub fn below_axis(fig: &Figure, bottom: f64, x_range: (f64, f64)) -> Vec<(f64, f64, usize)> {
    let (xa, xb) = (x_range.0.min(x_range.1), x_range.0.max(x_range.1));
    fig.curves
        .iter()
        .filter(|c| !c.reference && c.kind != LineKind::Band)
        .flat_map(|c| c.points.iter().map(move |p| (p.0, p.1, c.scenario)))
        .filter(|&(x, y, _)| x.is_finite() && y.is_finite() && x >= xa && x <= xb && y < bottom && fig.y.floor.is_none_or(|f| y > f))
        .collect()
}

/// Line style, which encodes the quantity (not the scenario).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineKind {
    Solid,
    Dashed,
    Dotted,
    DashDot,
    /// A shaded band (percentiles): the points come in pairs (x, low), (x, high), one pair per x
    /// in increasing order; the area between is filled. Not in the CSV or the table: a band's
    /// edges are curves of their own.
    Band,
    /// A bar from 0 to y at each point, [`BAR_WIDTH`] x units wide (categories at 1, 2, 3, ...).
    Bar,
}

/// Width of a [`LineKind::Bar`] in x units.
pub const BAR_WIDTH: f64 = 0.36;

/// One plotted series.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Index of the scenario in `data` (0 = current); sets colour and marker.
    pub scenario: usize,
    /// What the curve shows, e.g. "rail 1 (crossing)".
    pub series: String,
    pub kind: LineKind,
    /// (x, y) in physical units; non-finite points break the line.
    pub points: Vec<(f64, f64)>,
    /// Draw a marker at every point (band spectra).
    pub markers: bool,
    /// A reference line (e.g. the static load), drawn grey and not counted as data.
    pub reference: bool,
}

/// A chart: title, axes, curves and a message for when there is nothing to show.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub curves: Vec<Curve>,
    /// Shown in the plot area when no data curve exists (e.g. "stage 1 has not run").
    pub empty_message: String,
    /// Legend label per scenario index.
    pub scenario_labels: Vec<String>,
    /// Shown under the title, e.g. the speed that maps wavelength to frequency.
    pub subtitle: Option<String>,
}

/// A table of the figure's numbers: the same values as the CSV export.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<String>>,
    /// Rows left out of the table (still in the CSV), when a dense curve was thinned.
    pub omitted_rows: usize,
}

impl Figure {
    /// True when at least one curve holds data (not only reference lines).
    pub fn has_data(&self) -> bool {
        self.curves.iter().any(|c| !c.reference && c.points.iter().any(|p| p.0.is_finite() && p.1.is_finite()))
    }

    fn label_of(&self, scenario: usize) -> String {
        self.scenario_labels.get(scenario).cloned().unwrap_or_else(|| format!("scenario {scenario}"))
    }

    /// CSV in long format: `scenario,series,<x with unit>,<y with unit>` and one row per point.
    pub fn csv(&self) -> String {
        let bands = matches!(self.x.scale, Scale::Bands | Scale::ReversedBands);
        let band_column = bands.then_some("band_nominal");
        // Categories (a study's inputs, measures) are named in the CSV as on the axis.
        let named = !self.x.categories.is_empty();
        let category_column = named.then_some("category");
        let header = ["scenario", "series"].into_iter().chain(band_column).chain(category_column).chain([self.x.csv.as_str(), self.y.csv.as_str()]);
        let mut table = CsvTable::new(header);
        for c in self.curves.iter().filter(|c| c.kind != LineKind::Band) {
            let who = if c.reference { "reference".to_string() } else { self.label_of(c.scenario) };
            for &(x, y) in &c.points {
                let band = bands.then(|| super::band_number(x).map(nominal_band_label).unwrap_or_default());
                let category = named.then(|| self.x.category_at(x).unwrap_or_default());
                table.row([who.clone(), c.series.clone()].into_iter().chain(band).chain(category).chain([shortest(x), shortest(y)]));
            }
        }
        table.finish()
    }

    /// The figure's numbers for a screen-reader table: every band of band charts; dense curves
    /// thinned to at most `max_rows_per_curve` rows (the CSV has them all).
    pub fn table(&self, max_rows_per_curve: usize) -> Table {
        let bands = matches!(self.x.scale, Scale::Bands | Scale::ReversedBands);
        let mut columns = vec!["scenario".to_string(), "series".to_string(), self.x.label.clone(), self.y.label.clone()];
        if bands {
            columns[2] = format!("{} (nominal band)", self.x.label);
        }
        let mut rows = Vec::new();
        let mut omitted = 0;
        for c in self.curves.iter().filter(|c| c.kind != LineKind::Band) {
            let who = if c.reference { "reference".to_string() } else { self.label_of(c.scenario) };
            let n = c.points.len();
            let step = if bands || n <= max_rows_per_curve.max(1) { 1 } else { n.div_ceil(max_rows_per_curve.max(1)) };
            for (i, &(x, y)) in c.points.iter().enumerate() {
                if i % step != 0 && i != n - 1 {
                    omitted += 1;
                    continue;
                }
                let xs = if bands { super::band_number(x).map(nominal_band_label).unwrap_or_else(|| short(x)) } else { short(x) };
                rows.push(vec![who.clone(), c.series.clone(), xs, short(y)]);
            }
        }
        Table { columns, rows, omitted_rows: omitted }
    }

    /// A one-sentence description for `aria-label`.
    pub fn description(&self) -> String {
        let n = self.curves.iter().filter(|c| !c.reference).count();
        if !self.has_data() {
            return format!("{}: {}", self.title, self.empty_message);
        }
        let scenarios = {
            let mut s: Vec<usize> = self.curves.iter().filter(|c| !c.reference).map(|c| c.scenario).collect();
            s.sort_unstable();
            s.dedup();
            s.len()
        };
        format!(
            "{}: {} curve{} for {} scenario{}; x axis {}, y axis {}. The data table below lists the values.",
            self.title,
            n,
            if n == 1 { "" } else { "s" },
            scenarios,
            if scenarios == 1 { "" } else { "s" },
            self.x.label,
            self.y.label
        )
    }
}

/// Four significant digits for tables and labels.
pub(crate) fn short(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.3e}");
    }
    let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A one-dimensional coordinate in physical units with a linear, log or band mapping and tick
/// positions chosen here (so that log and band axes get honest grids and nominal labels).
#[derive(Clone)]
struct Coord {
    scale: Scale,
    lo: f64,
    hi: f64,
    bold: Vec<f64>,
    light: Vec<f64>,
    /// Decimal places of linear tick labels.
    decimals: usize,
    /// Labels of the positions 1, 2, … ([`Axis::categories`]).
    names: Vec<String>,
}

impl Coord {
    fn t(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => v,
            Scale::Log | Scale::Bands => v.max(1e-300).log10(),
            Scale::ReversedBands => -v.max(1e-300).log10(),
        }
    }

    /// Builds the coordinate for [lo, hi] (physical units) with about `max_ticks` labels.
    fn new(scale: Scale, lo: f64, hi: f64, max_ticks: usize) -> Self {
        let max_ticks = max_ticks.max(2);
        let mut c = Coord { scale, lo, hi, bold: vec![], light: vec![], decimals: 0, names: vec![] };
        match scale {
            Scale::Linear => {
                let step = nice_step((hi - lo).abs() / max_ticks as f64);
                c.decimals = (-step.log10().floor()).max(0.0) as usize;
                let mut v = (lo.min(hi) / step).ceil() * step;
                let end = lo.max(hi) + step * 1e-9;
                let mut guard = 0;
                while v <= end && guard < 1000 {
                    c.bold.push(if v.abs() < step * 1e-9 { 0.0 } else { v });
                    v += step;
                    guard += 1;
                }
            }
            Scale::Log => {
                let (a, b) = (lo.min(hi).log10(), lo.max(hi).log10());
                let decades = (b - a).max(1e-9);
                let mantissas: &[f64] = if decades <= 1.2 || (decades <= 2.5 && max_ticks >= 8) {
                    &[1.0, 2.0, 5.0]
                } else {
                    &[1.0]
                };
                let stride = ((decades / max_ticks as f64).ceil() as i32).max(1);
                for k in (a.floor() as i32 - 1)..=(b.ceil() as i32 + 1) {
                    for m in 1..10 {
                        let v = m as f64 * 10f64.powi(k);
                        if v < lo.min(hi) * (1.0 - 1e-9) || v > lo.max(hi) * (1.0 + 1e-9) {
                            continue;
                        }
                        if mantissas.contains(&(m as f64)) && (m != 1 || k.rem_euclid(stride) == 0) {
                            c.bold.push(v);
                        } else {
                            c.light.push(v);
                        }
                    }
                }
            }
            Scale::Bands | Scale::ReversedBands => {
                let n0 = (10.0 * lo.min(hi).log10()).ceil() as i32;
                let n1 = (10.0 * lo.max(hi).log10()).floor() as i32;
                let count = (n1 - n0 + 1).max(1) as usize;
                let stride = count.div_ceil(max_ticks).max(1);
                // Prefer labels at 1, 2, 4, 8 … positions that are round (every 3rd band is a doubling).
                // Every band, else every third (octaves: 1, 2, 4, 8, 16, 31.5 …), else decades.
                let stride = match stride {
                    1 => 1,
                    s if s <= 3 => 3,
                    s if s <= 6 => 6,
                    s if s <= 10 => 10,
                    s => s.div_ceil(10) * 10,
                };
                for n in n0..=n1 {
                    let v = 10f64.powf(n as f64 / 10.0);
                    if n.rem_euclid(stride as i32) == 0 {
                        c.bold.push(v);
                    } else {
                        c.light.push(v);
                    }
                }
            }
        }
        c
    }

    fn label(&self, v: f64) -> String {
        if !self.names.is_empty() {
            let i = v.round();
            return if (v - i).abs() < 1e-9 && i >= 1.0 { self.names.get(i as usize - 1).cloned().unwrap_or_default() } else { String::new() };
        }
        match self.scale {
            Scale::Linear => format!("{:.*}", self.decimals, v),
            Scale::Log => log_label(v),
            Scale::Bands | Scale::ReversedBands => super::band_number(v).map(nominal_band_label).unwrap_or_default(),
        }
    }
}

fn log_label(v: f64) -> String {
    let e = v.log10().floor() as i32;
    let m = (v / 10f64.powi(e)).round() as i32;
    if (-3..=4).contains(&e) {
        short(v)
    } else if m == 1 {
        format!("1e{e}")
    } else {
        format!("{m}e{e}")
    }
}

/// 1, 2 or 5 × 10^k, at least `raw`.
fn nice_step(raw: f64) -> f64 {
    if !raw.is_finite() || raw <= 0.0 {
        return 1.0;
    }
    let e = 10f64.powf(raw.log10().floor());
    let m = raw / e;
    let n = if m <= 1.0 {
        1.0
    } else if m <= 2.0 {
        2.0
    } else if m <= 2.5 {
        2.5
    } else if m <= 5.0 {
        5.0
    } else {
        10.0
    };
    n * e
}

impl Ranged for Coord {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let (t0, t1) = (self.t(self.lo), self.t(self.hi));
        let span = t1 - t0;
        let f = if span.abs() < 1e-300 { 0.5 } else { (self.t(*value) - t0) / span };
        let px = limit.0 as f64 + f * (limit.1 - limit.0) as f64;
        px.clamp(-1e6, 1e6).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        let mut v = self.bold.clone();
        if hint.weight().allow_light_points() {
            v.extend(self.light.iter().copied());
        }
        v
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for Coord {
    fn format_ext(&self, value: &f64) -> String {
        self.label(*value)
    }
}

/// Data range of the figure along one axis, padded; the axis default when there is no data.
fn fit_range(axis: &Axis, values: impl Iterator<Item = f64>, pad_linear: f64) -> (f64, f64) {
    if let Some(r) = axis.fixed_range {
        return r;
    }
    let positive_only = !matches!(axis.scale, Scale::Linear);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        if v.is_finite() && (!positive_only || v > 0.0) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() || !hi.is_finite() {
        return axis.default_range;
    }
    match axis.scale {
        Scale::Linear => {
            if hi - lo < 1e-12 * (1.0 + lo.abs()) {
                let d = if lo.abs() > 0.0 { lo.abs() * 0.1 } else { 1.0 };
                (lo - d, hi + d)
            } else {
                let d = (hi - lo) * pad_linear;
                (lo - d, hi + d)
            }
        }
        Scale::Log => {
            if hi / lo < 1.0 + 1e-9 {
                (lo / 2.0, hi * 2.0)
            } else {
                let f = (hi / lo).powf(0.04);
                (lo / f, hi * f)
            }
        }
        Scale::Bands => (lo * 10f64.powf(-0.06), hi * 10f64.powf(0.06)),
        // Decreasing to the right: the axis starts at the longest wavelength.
        Scale::ReversedBands => (hi * 10f64.powf(0.06), lo * 10f64.powf(-0.06)),
    }
}

/// The colour of a curve: grey for references, else its scenario's, or its quantity's when the
/// figure asks for series colours and draws one scenario only.
fn curve_colour(fig: &Figure, c: &Curve) -> RGBColor {
    if c.reference || !fig.y.series_colours || fig.curves.iter().any(|o| !o.reference && o.scenario != c.scenario) {
        return colour(c.scenario, c.reference);
    }
    let mut names: Vec<&str> = vec![];
    for o in fig.curves.iter().filter(|o| !o.reference) {
        if !names.contains(&o.series.as_str()) {
            names.push(&o.series);
        }
    }
    let i = names.iter().position(|n| *n == c.series).unwrap_or(0);
    colour(i, false)
}

fn colour(scenario: usize, reference: bool) -> RGBColor {
    if reference {
        return RGBColor(110, 110, 110);
    }
    let (r, g, b) = PALETTE[scenario % PALETTE.len()];
    RGBColor(r, g, b)
}

/// Draws a marker of the scenario's shape (circle, triangle, square, diamond, cross, …).
fn marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    at: (i32, i32),
    scenario: usize,
    size: i32,
    style: ShapeStyle,
) -> Result<(), String> {
    let (x, y) = at;
    let s = size;
    let r = match scenario % 5 {
        0 => area.draw(&Circle::new(at, s, style.filled())),
        1 => area.draw(&Polygon::new(vec![(x, y - s - 1), (x - s - 1, y + s), (x + s + 1, y + s)], style.filled())),
        2 => area.draw(&Rectangle::new([(x - s, y - s), (x + s, y + s)], style.filled())),
        3 => area.draw(&Polygon::new(vec![(x, y - s - 1), (x + s + 1, y), (x, y + s + 1), (x - s - 1, y)], style.filled())),
        _ => area
            .draw(&PathElement::new(vec![(x - s, y - s), (x + s, y + s)], style.stroke_width(2)))
            .and_then(|_| area.draw(&PathElement::new(vec![(x - s, y + s), (x + s, y - s)], style.stroke_width(2)))),
    };
    r.map_err(|e| e.to_string())
}

/// Splits a polyline at non-finite points and clips it to the rectangle [0, w] × [0, h], in pixel
/// coordinates (plotters does not clip paths drawn on a drawing area).
fn segments(points: &[(f64, f64)], map: impl Fn(f64, f64) -> (f64, f64), w: f64, h: f64) -> Vec<Vec<(i32, i32)>> {
    let mut out: Vec<Vec<(i32, i32)>> = vec![];
    let mut cur: Vec<(i32, i32)> = vec![];
    let mut prev: Option<(f64, f64)> = None;
    let px = |p: (f64, f64)| (p.0.round() as i32, p.1.round() as i32);
    let flush = |cur: &mut Vec<(i32, i32)>, out: &mut Vec<Vec<(i32, i32)>>| {
        if cur.len() > 1 {
            out.push(std::mem::take(cur));
        } else {
            cur.clear();
        }
    };
    for &(x, y) in points {
        if !(x.is_finite() && y.is_finite()) {
            flush(&mut cur, &mut out);
            prev = None;
            continue;
        }
        let p = map(x, y);
        match prev {
            None => {
                if (0.0..=w).contains(&p.0) && (0.0..=h).contains(&p.1) {
                    cur.push(px(p));
                }
            }
            Some(a) => match clip(a, p, w, h) {
                Some((c0, c1, entered, left)) => {
                    if entered || cur.is_empty() {
                        flush(&mut cur, &mut out);
                        cur.push(px(c0));
                    }
                    let q = px(c1);
                    if cur.last() != Some(&q) {
                        cur.push(q);
                    }
                    if left {
                        flush(&mut cur, &mut out);
                    }
                }
                None => flush(&mut cur, &mut out),
            },
        }
        prev = Some(p);
    }
    flush(&mut cur, &mut out);
    out
}

/// A clipped segment: its ends, whether it enters the box (its start was outside) and whether it
/// leaves it (its end was outside).
type Clipped = ((f64, f64), (f64, f64), bool, bool);

/// Liang–Barsky clipping of the segment a→b to [0, w] × [0, h].
fn clip(a: (f64, f64), b: (f64, f64), w: f64, h: f64) -> Option<Clipped> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0), (dx, w - a.0), (-dy, a.1), (dy, h - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                if r > t1 {
                    return None;
                }
                t0 = t0.max(r);
            } else {
                if r < t0 {
                    return None;
                }
                t1 = t1.min(r);
            }
        }
    }
    let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
    Some((at(t0), at(t1), t0 > 0.0, t1 < 1.0))
}

/// Pieces of a pixel polyline for a dash `pattern` (on, off, on, off, … lengths in pixels); the
/// pattern runs on across vertices.
fn dashes(path: &[(i32, i32)], pattern: &[f64]) -> Vec<Vec<(i32, i32)>> {
    if pattern.is_empty() || pattern.iter().any(|p| p.is_nan() || *p <= 0.0) {
        return vec![path.to_vec()];
    }
    let mut out = vec![];
    let mut k = 0usize; // index into the pattern; even = drawing
    let mut left = pattern[0];
    let mut cur: Vec<(i32, i32)> = vec![];
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (dx, dy) = ((b.0 - a.0) as f64, (b.1 - a.1) as f64);
        let len = (dx * dx + dy * dy).sqrt();
        let mut pos = 0.0;
        if k.is_multiple_of(2) && cur.is_empty() {
            cur.push(a);
        }
        while len - pos > left {
            pos += left;
            let p = ((a.0 as f64 + dx * pos / len).round() as i32, (a.1 as f64 + dy * pos / len).round() as i32);
            if k.is_multiple_of(2) {
                cur.push(p);
                out.push(std::mem::take(&mut cur));
            } else {
                cur = vec![p];
            }
            k = (k + 1) % pattern.len();
            left = pattern[k];
        }
        left -= len - pos;
        if k.is_multiple_of(2) {
            cur.push(b);
        }
    }
    if cur.len() > 1 {
        out.push(cur);
    }
    out
}

/// The pieces of `path` to stroke for a line kind at `style`'s scale.
fn pieces(path: Vec<(i32, i32)>, kind: LineKind, style: &PlotStyle) -> Vec<Vec<(i32, i32)>> {
    let p = |v: f64| style.px(v);
    match kind {
        LineKind::Solid => vec![path],
        LineKind::Dashed => dashes(&path, &[p(7.0), p(4.0)]),
        LineKind::Dotted => dashes(&path, &[p(2.0), p(3.0)]),
        LineKind::DashDot => dashes(&path, &[p(8.0), p(3.0), p(2.0), p(3.0)]),
        // Areas, not lines.
        LineKind::Band | LineKind::Bar => vec![],
    }
}

/// Draws `fig` on `area`: white background, title, axes with labels and units, curves, legend,
/// and the empty-data message when there is nothing to show.
pub fn draw_figure<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, fig: &Figure, style: &PlotStyle) -> Result<(), String> {
    draw_figure_framed(area, fig, style).map(|_| ())
}

/// Where a drawn figure's linear x axis lies on its drawing area: the pixels [px, from the area's
/// left edge] of two x values, so that a pointer's position reads back as an x value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct XFrame {
    pub px: (f64, f64),
    pub x: (f64, f64),
    /// The plot area's horizontal extent [px].
    pub plot_px: (f64, f64),
}

impl XFrame {
    /// The x value at pixel `p` (clamped to the plot area).
    pub fn x_at(&self, p: f64) -> f64 {
        let p = p.clamp(self.plot_px.0, self.plot_px.1);
        self.x.0 + (p - self.px.0) * (self.x.1 - self.x.0) / (self.px.1 - self.px.0)
    }
}

/// [`draw_figure`], returning the x axis's frame (`None` for an axis that is not linear or a figure
/// too small to draw).
pub fn draw_figure_framed<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, fig: &Figure, style: &PlotStyle) -> Result<Option<XFrame>, String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    area.fill(&WHITE).map_err(e)?;
    let (w, h) = area.dim_in_pixel();
    if w < 40 || h < 40 {
        return Ok(None);
    }
    let px = |v: f64| style.px(v).round().max(1.0) as i32;
    let font = |size: f64| ("sans-serif", style.px(size) * style.font_scale).into_font();

    let ((x0, x1), (y0, y1)) = ranges(fig);

    let css_w = w as f64 / style.scale;
    let css_h = h as f64 / style.scale;
    let compact = style.compact || css_w < 460.0;
    let mut x_ticks = ((css_w / if compact { 70.0 } else { 60.0 }) as usize).clamp(3, 24);
    if fig.curves.iter().any(|c| c.kind == LineKind::Bar) {
        // Bars stand at whole numbers (categories): one label each.
        x_ticks = x_ticks.min(((x1 - x0).abs().round() as usize).max(1));
    }
    let y_ticks = ((css_h / 45.0) as usize).clamp(3, 12);
    let mut xc = Coord::new(fig.x.scale, x0, x1, x_ticks);
    let yc = Coord::new(fig.y.scale, y0, y1, y_ticks);
    if matches!(fig.x.scale, Scale::Bands | Scale::ReversedBands) {
        // Band labels are short ("31.5"): about one per 42 px.
        xc = Coord::new(fig.x.scale, x0, x1, ((css_w / 42.0) as usize).clamp(3, 40));
    }
    if !fig.x.categories.is_empty() {
        // One tick per category, its name cut to the room it has (about 6.5 px a character).
        let n = fig.x.categories.len();
        xc = Coord::new(fig.x.scale, x0, x1, n);
        let room = ((css_w - 80.0) / n as f64 / 6.5).floor().max(3.0) as usize;
        xc.names = fig.x.categories.iter().map(|c| if c.chars().count() > room { format!("{}…", c.chars().take(room - 1).collect::<String>().trim_end()) } else { c.clone() }).collect();
    }

    // The legend goes in a strip under the chart.
    let legend_fs = if compact { 10.0 } else { 11.0 };
    let entries = if fig.has_data() { legend_entries(fig) } else { vec![] };
    let show_legend = entries.len() > 1 || entries.iter().any(|e| e.2.is_some());
    let (layout, rows) = if show_legend { legend_layout(area, &entries, style, legend_fs, w as f64) } else { (vec![], 0) };
    let legend_h = if rows > 0 { (style.px(legend_fs * 1.55) * rows as f64 + style.px(4.0)).round() as u32 } else { 0 };
    let (area, legend_area) = if legend_h > 0 && legend_h + 60 < h {
        let (a, b) = area.split_vertically(h - legend_h);
        (a, Some(b))
    } else {
        (area.clone(), None)
    };
    let area = &area;

    // The caption on one line: the subtitle only where it fits, the type smaller (to 9 px) where
    // the title alone is longer than the chart is wide (about 0.52 em a character).
    let caption_fs = if compact { 12.5 } else { 14.5 };
    let width_of = |text: &str, size: f64| text.chars().count() as f64 * 0.52 * size;
    let title = match &fig.subtitle {
        Some(s) if !compact && width_of(&format!("{} — {}", fig.title, s), caption_fs) <= css_w * 0.96 => format!("{} — {}", fig.title, s),
        _ => fig.title.clone(),
    };
    let caption_fs = caption_fs.min((css_w * 0.96 / width_of(&title, 1.0)).max(9.0));
    let y_label_area = if compact { 46.0 } else { 58.0 };
    let mut chart = ChartBuilder::on(area)
        .caption(title, font(caption_fs))
        .margin(px(8.0))
        .margin_right(px(16.0))
        .x_label_area_size(px(if compact { 34.0 } else { 40.0 }))
        .y_label_area_size(px(y_label_area))
        .build_cartesian_2d(xc, yc)
        .map_err(e)?;

    let axis_font = font(if compact { 10.5 } else { 11.5 });
    // The y label runs along the axis: smaller type where it would be longer than the axis.
    let desc_size = {
        let base = if compact { 11.0 } else { 12.5 };
        let room = area.dim_in_pixel().1 as f64 - style.px(80.0);
        let len = area.estimate_text_size(&fig.y.label, &font(base).into()).map(|(w, _)| w as f64).unwrap_or(0.0);
        if len > room && len > 0.0 { (base * room / len).max(8.0) } else { base }
    };
    let desc_font = font(desc_size);
    chart
        .configure_mesh()
        .x_desc(fig.x.label.as_str())
        .y_desc(fig.y.label.as_str())
        .x_label_style(axis_font.clone())
        .y_label_style(axis_font)
        .axis_desc_style(desc_font)
        .bold_line_style(RGBColor(0, 0, 0).mix(0.16).stroke_width(px(1.0) as u32))
        .light_line_style(RGBColor(0, 0, 0).mix(0.06).stroke_width(px(1.0) as u32))
        .axis_style(RGBColor(60, 60, 60).stroke_width(px(1.0) as u32))
        .set_all_tick_mark_size(px(4.0))
        .draw()
        .map_err(e)?;

    let plot = chart.plotting_area().strip_coord_spec();
    let (px0, py0) = chart.plotting_area().get_base_pixel();
    let to_px = |x: f64, y: f64| {
        let (a, b) = chart.backend_coord(&(x, y));
        (a - px0, b - py0)
    };
    let (plot_w, plot_h) = plot.dim_in_pixel();
    let frame = (fig.x.scale == Scale::Linear && x1 > x0).then(|| {
        let (a, b) = (chart.backend_coord(&(x0, y0)).0 as f64, chart.backend_coord(&(x1, y0)).0 as f64);
        XFrame { px: (a, b), x: (x0, x1), plot_px: (px0 as f64, (px0 + plot_w as i32) as f64) }
    });
    // Sub-pixel mapping for clipping: the coordinate maps to whole pixels, so interpolate.
    let to_pxf = |x: f64, y: f64| {
        let (a, b) = to_px(x, y);
        (a as f64, b as f64)
    };

    if !fig.has_data() {
        let (pw, ph) = plot.dim_in_pixel();
        let msg_style = font(13.0).color(&RGBColor(90, 90, 90)).pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Center,
        ));
        for (i, line) in wrap(&fig.empty_message, ((pw as f64 / style.scale) / 7.5) as usize).iter().enumerate() {
            let dy = (i as f64 * 18.0 * style.scale) as i32;
            plot.draw(&Text::new(line.clone(), (pw as i32 / 2, ph as i32 / 2 - px(9.0) + dy), msg_style.clone()))
                .map_err(e)?;
        }
    }

    // Pinned scenarios first, the current one last (on top); reference lines under everything.
    let mut order: Vec<&Curve> = fig.curves.iter().collect();
    order.sort_by_key(|c| (if c.reference { 0 } else { 1 }, std::cmp::Reverse(c.scenario)));
    let lw = |main: bool| px(if main { 2.0 } else { 1.6 }) as u32;
    for c in order {
        if !c.reference && !fig.has_data() {
            continue;
        }
        let col = curve_colour(fig, c);
        let st = col.stroke_width(lw(c.scenario == 0 && !c.reference));
        let clamp = |(a, b): (i32, i32)| (a.clamp(0, plot_w as i32), b.clamp(0, plot_h as i32));
        let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
        if c.kind == LineKind::Band {
            // One quadrilateral per pair of neighbouring x with both edges known.
            for w in c.points.chunks_exact(2).collect::<Vec<_>>().windows(2) {
                let (a, b) = (w[0], w[1]);
                if a.iter().chain(b).all(finite) {
                    let quad = vec![clamp(to_px(a[0].0, a[0].1)), clamp(to_px(b[0].0, b[0].1)), clamp(to_px(b[1].0, b[1].1)), clamp(to_px(a[1].0, a[1].1))];
                    plot.draw(&Polygon::new(quad, col.mix(0.2).filled())).map_err(e)?;
                }
            }
            continue;
        }
        if c.kind == LineKind::Bar {
            let base = y0.min(y1).max(0.0).min(y0.max(y1));
            for p in c.points.iter().filter(|p| finite(p)) {
                let (l, t) = clamp(to_px(p.0 - BAR_WIDTH / 2.0, p.1));
                let (r, b) = clamp(to_px(p.0 + BAR_WIDTH / 2.0, base));
                plot.draw(&Rectangle::new([(l, t.min(b)), (r, t.max(b))], col.mix(0.85).filled())).map_err(e)?;
            }
            continue;
        }
        for seg in segments(&c.points, to_pxf, plot_w as f64, plot_h as f64) {
            for p in pieces(seg, c.kind, style) {
                plot.draw(&PathElement::new(p, st)).map_err(e)?;
            }
        }
        if c.markers && !c.reference {
            for &(x, y) in &c.points {
                let p = to_px(x, y);
                if x.is_finite() && y.is_finite() && p.0 >= 0 && p.1 >= 0 && p.0 <= plot_w as i32 && p.1 <= plot_h as i32 {
                    marker(&plot, p, c.scenario, px(2.6), col.into())?;
                }
            }
        }
    }

    // Values below the axis: a downward arrow at the bottom edge where each one lies, and a note
    // with the lowest value (the data table and the CSV hold them all).
    if let Some((cut, note)) = cut_note(fig) {
        let s = px(4.0);
        let bottom = plot_h as i32 - 1;
        for &(x, _, scenario) in &cut {
            let (cx, _) = to_px(x, y0.min(y1));
            plot.draw(&Polygon::new(vec![(cx - s, bottom - 2 * s), (cx + s, bottom - 2 * s), (cx, bottom)], colour(scenario, false).filled()))
                .map_err(e)?;
        }
        let st = font(if compact { 10.0 } else { 11.0 }).color(&RGBColor(60, 60, 60)).pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Left,
            plotters::style::text_anchor::VPos::Bottom,
        ));
        let at = (px(6.0), bottom - 2 * s - px(3.0));
        // On a light box, so that it stays readable over the curves.
        if let Ok((tw, th)) = plot.estimate_text_size(&note, &font(if compact { 10.0 } else { 11.0 }).into()) {
            let (tw, th) = (tw as i32, th as i32);
            plot.draw(&Rectangle::new([(at.0 - px(3.0), at.1 - th - px(2.0)), (at.0 + tw + px(3.0), at.1 + px(2.0))], WHITE.mix(0.85).filled()))
                .map_err(e)?;
        }
        plot.draw(&Text::new(note, at, st)).map_err(e)?;
    }

    if let Some(la) = legend_area {
        let any_markers = fig.curves.iter().any(|c| c.markers);
        draw_legend(&la, &entries, &layout, style, legend_fs, any_markers)?;
    }
    Ok(frame)
}

/// One legend entry: its label, a line sample (kind, colour) and/or a scenario swatch.
type LegendEntry = (String, Option<(LineKind, RGBColor)>, Option<usize>);

/// Legend entries: the line styles (which quantity) and, when the figure shows a scenario other
/// than the current one alone or several scenarios, the colours and markers (which scenario).
fn legend_entries(fig: &Figure) -> Vec<LegendEntry> {
    let mut kinds: Vec<(String, LineKind, bool, RGBColor)> = vec![];
    for c in &fig.curves {
        if !kinds.iter().any(|k| k.0 == c.series) {
            kinds.push((c.series.clone(), c.kind, c.reference, curve_colour(fig, c)));
        }
    }
    let mut scenarios: Vec<usize> = fig.curves.iter().filter(|c| !c.reference).map(|c| c.scenario).collect();
    scenarios.sort_unstable();
    scenarios.dedup();
    let single = scenarios.len() <= 1;
    // Several scenarios that each draw one quantity of their own (a model beside two base curves):
    // one entry per scenario, its line in its colour, instead of the style and the colour apart.
    let own_series = |s: usize| {
        let mut names: Vec<&str> = fig.curves.iter().filter(|c| !c.reference && c.scenario == s).map(|c| c.series.as_str()).collect();
        names.dedup();
        names
    };
    let one_each = !single
        && scenarios.iter().all(|&s| own_series(s).len() == 1)
        && {
            let mut firsts: Vec<&str> = scenarios.iter().map(|&s| own_series(s)[0]).collect();
            firsts.sort_unstable();
            firsts.dedup();
            firsts.len() == scenarios.len()
        };
    let mut entries = vec![];
    if one_each {
        for (name, kind, _, _) in kinds.iter().filter(|k| k.2) {
            entries.push((name.clone(), Some((*kind, colour(0, true))), None));
        }
        for &s in &scenarios {
            if let Some(c) = fig.curves.iter().find(|c| !c.reference && c.scenario == s) {
                let who = fig.label_of(s);
                let label = if c.series == who { who } else { format!("{who}: {}", c.series) };
                entries.push((label, Some((c.kind, curve_colour(fig, c))), None));
            }
        }
        return entries;
    }
    for (name, kind, reference, own) in &kinds {
        let col = if *reference {
            colour(0, true)
        } else if single {
            *own
        } else {
            RGBColor(40, 40, 40)
        };
        entries.push((name.clone(), Some((*kind, col)), None));
    }
    if !single || scenarios.first().is_some_and(|s| *s != 0) {
        for &s in &scenarios {
            entries.push((fig.label_of(s), None, Some(s)));
        }
    }
    entries
}

/// Pixel layout of the legend strip for `width`: (entry, x, row) and the number of rows.
fn legend_layout<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    style: &PlotStyle,
    fs: f64,
    width: f64,
) -> (Vec<(usize, f64, usize)>, usize) {
    let font = ("sans-serif", style.px(fs) * style.font_scale).into_font();
    let sample_w = style.px(26.0);
    let gap = style.px(16.0);
    let left = style.px(10.0);
    let mut x = left;
    let mut row = 0;
    let mut out = vec![];
    for (i, (label, _, _)) in entries.iter().enumerate() {
        let tw = area
            .estimate_text_size(label, &font.clone().into())
            .map(|(w, _)| w as f64)
            .unwrap_or(style.px(fs * 0.6) * label.chars().count() as f64);
        let w = sample_w + style.px(6.0) + tw;
        if x > left && x + w > width - left {
            row += 1;
            x = left;
        }
        out.push((i, x, row));
        x += w + gap;
    }
    (out, if entries.is_empty() { 0 } else { row + 1 })
}

/// Draws the legend strip (under the chart, never over the data).
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    layout: &[(usize, f64, usize)],
    style: &PlotStyle,
    fs: f64,
    any_markers: bool,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let line_h = style.px(fs * 1.55);
    let sample_w = style.px(26.0);
    let text = ("sans-serif", style.px(fs) * style.font_scale).into_font().color(&RGBColor(30, 30, 30)).pos(
        plotters::style::text_anchor::Pos::new(plotters::style::text_anchor::HPos::Left, plotters::style::text_anchor::VPos::Center),
    );
    for &(i, x, row) in layout {
        let (label, line, scen) = &entries[i];
        let cy = line_h * (row as f64 + 0.5);
        if let Some((kind @ (LineKind::Band | LineKind::Bar), col)) = line {
            let alpha = if *kind == LineKind::Band { 0.2 } else { 0.85 };
            area.draw(&Rectangle::new(
                [(x as i32, (cy - style.px(5.0)) as i32), ((x + sample_w) as i32, (cy + style.px(5.0)) as i32)],
                col.mix(alpha).filled(),
            ))
            .map_err(e)?;
        } else if let Some((kind, col)) = line {
            let path = vec![(x as i32, cy as i32), ((x + sample_w) as i32, cy as i32)];
            let st = col.stroke_width(style.px(2.0).max(1.0) as u32);
            for p in pieces(path, *kind, style) {
                area.draw(&PathElement::new(p, st)).map_err(e)?;
            }
        }
        if let Some(s) = scen {
            let col = colour(*s, false);
            area.draw(&Rectangle::new(
                [(x as i32, (cy - style.px(5.0)) as i32), ((x + sample_w) as i32, (cy + style.px(5.0)) as i32)],
                col.mix(0.9).filled(),
            ))
            .map_err(e)?;
            if any_markers {
                marker(area, ((x + sample_w / 2.0) as i32, cy as i32), *s, style.px(2.8).round() as i32, WHITE.into())?;
            }
        }
        area.draw(&Text::new(label.clone(), ((x + sample_w + style.px(6.0)) as i32, cy as i32), text.clone())).map_err(e)?;
    }
    Ok(())
}

/// Greedy word wrap to lines of at most `width` characters.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let width = width.max(12);
    let mut lines = vec![];
    let mut cur = String::new();
    for word in text.split_whitespace() {
        if !cur.is_empty() && cur.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut cur));
        }
        if !cur.is_empty() {
            cur.push(' ');
        }
        cur.push_str(word);
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_the_inside_part() {
        let s = segments(&[(-10.0, 5.0), (10.0, 5.0), (20.0, 5.0), (30.0, 50.0), (34.0, 5.0)], |x, y| (x, y), 35.0, 10.0);
        assert_eq!(s.len(), 2, "{s:?}");
        assert_eq!(s[0].first(), Some(&(0, 5)));
        assert_eq!(s[1].last(), Some(&(34, 5)));
        assert!(segments(&[(0.0, 20.0), (5.0, 30.0)], |x, y| (x, y), 10.0, 10.0).is_empty());
    }

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(0.7), 1.0);
        assert_eq!(nice_step(1.3), 2.0);
        assert_eq!(nice_step(33.0), 50.0);
    }

    #[test]
    fn dashes_cover_about_the_on_fraction() {
        let d = dashes(&[(0, 0), (100, 0)], &[6.0, 4.0]);
        assert_eq!(d.len(), 10);
        assert!(d.iter().all(|p| p.len() >= 2));
    }

    #[test]
    fn band_ticks_are_band_centres() {
        let c = Coord::new(Scale::Bands, 1.0, 250.0, 30);
        assert!(c.bold.iter().any(|v| (v - 10.0).abs() < 1e-9));
        assert_eq!(c.label(10f64.powf(0.5)), "3.15");
        assert_eq!(c.bold.len() + c.light.len(), 24);
    }

    fn figure(points: Vec<(f64, f64)>, floor: Option<f64>, fixed: Option<(f64, f64)>) -> Figure {
        let mut y = Axis::new("L [dB]", "l", Scale::Linear, (0.0, 1.0));
        y.floor = floor;
        y.fixed_range = fixed;
        Figure {
            title: "t".into(),
            x: Axis::new("f [Hz]", "f", Scale::Linear, (0.0, 10.0)),
            y,
            curves: vec![Curve { scenario: 0, series: "total".into(), kind: LineKind::Solid, points, markers: false, reference: false }],
            empty_message: String::new(),
            scenario_labels: vec!["current".into()],
            subtitle: None,
        }
    }

    #[test]
    fn values_below_the_axis_are_counted_with_the_lowest_but_floors_are_not() {
        let pts = vec![(1.0, 50.0), (2.0, 5.0), (3.0, -12.5), (4.0, -100.0), (5.0, 60.0)];
        let (cut, note) = cut_note(&figure(pts.clone(), Some(-99.5), Some((10.0, 70.0)))).unwrap();
        assert_eq!(cut.iter().map(|c| c.0).collect::<Vec<_>>(), vec![2.0, 3.0]);
        assert_eq!(note, "▼ 2 values below the axis, lowest −12.5".replace('−', "-"));
        // A fitted axis holds every value: nothing is cut.
        assert!(cut_note(&figure(pts, None, None)).is_none());
    }

    #[test]
    fn scenarios_that_each_draw_their_own_quantity_are_named_once_in_the_legend() {
        let curve = |scenario: usize, series: &str, kind: LineKind| Curve { scenario, series: series.into(), kind, points: vec![(1.0, 1.0), (2.0, 2.0)], markers: false, reference: false };
        let mut fig = figure(vec![], None, None);
        fig.scenario_labels = vec!["model".into(), "FTA rapid transit".into()];
        fig.curves = vec![curve(0, "L_V", LineKind::Solid), curve(1, "FTA rapid transit", LineKind::Dotted)];
        let labels: Vec<String> = legend_entries(&fig).into_iter().map(|e| e.0).collect();
        assert_eq!(labels, ["model: L_V", "FTA rapid transit"]);
        assert!(legend_entries(&fig).iter().all(|e| e.1.is_some() && e.2.is_none()));
        // Two scenarios drawing the same quantities keep the style and the colour apart.
        fig.curves = vec![curve(0, "total", LineKind::Solid), curve(1, "total", LineKind::Solid), curve(0, "dynamic", LineKind::Dashed), curve(1, "dynamic", LineKind::Dashed)];
        let labels: Vec<String> = legend_entries(&fig).into_iter().map(|e| e.0).collect();
        assert_eq!(labels, ["total", "dynamic", "model", "FTA rapid transit"]);
    }

    #[test]
    fn wheel_legend_samples_differ_for_each_profile() {
        use crate::results::Results;
        use crate::scenario::{Scenario, WheelProfile};
        let new = Results::new(Scenario::default());
        let mut worn = Scenario::default();
        worn.wheel.profile = WheelProfile::HollowWorn { depth: 0.002, width: 0.06, centre: 0.005 };
        let worn = Results::new(worn);
        for data in [vec![&worn, &new], vec![&new, &worn]] {
            let fig = crate::plots::wheel_profile_figure(&data, &crate::plots::PlotStyle::default());
            let kinds: Vec<LineKind> = legend_entries(&fig).iter().filter_map(|e| e.1.map(|l| l.0)).collect();
            let mut unique = kinds.clone();
            unique.dedup();
            assert!(kinds.len() >= 2 && unique.len() == kinds.len(), "{kinds:?}");
        }
    }

    #[test]
    fn short_numbers() {
        assert_eq!(short(54_550.0), "54550");
        assert_eq!(short(1.23456), "1.235");
        assert_eq!(short(1e-9), "1.000e-9");
        assert_eq!(short(f64::NAN), "–");
    }
}
