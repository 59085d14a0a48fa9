//! Charts of the chain's results, drawn with plotters on any [`DrawingBackend`]: the web app draws
//! them on a canvas, exports and the CLI/validation report draw them to SVG ([`to_svg`]).
//!
//! Every chart reads [`Results`] only, never computes physics; unit conversion for display (mm, kN,
//! dB of a stored magnitude, a change of level reference) is the only arithmetic here. Each chart is
//! built in two steps, so that the drawing, the CSV export and the screen-reader table all show the
//! same numbers:
//!
//! 1. a pure function turns `&[&Results]` (the current result first, then pinned overlays) into a
//!    [`Figure`]: axes with labels and units, and [`Curve`]s tagged with the scenario they belong to;
//! 2. [`draw_figure`] draws a figure on a drawing area; [`Figure::csv`] and [`Figure::table`] export it.
//!
//! [`csv::CsvTable`] writes every CSV table of the crate (these exports and the CLI's tables).
//!
//! Missing data (a stage that has not run, or does not exist yet) gives an empty figure that still
//! has its axes, labels and a message saying what is missing; nothing here panics on empty input.
//!
//! Encoding: the colour (and marker shape) says which scenario a curve belongs to; the line style
//! (solid, dashed, dotted) says which quantity it is, so no information is carried by colour alone.

mod assessment;
mod building;
mod charts;
pub mod csv;
mod study;
mod figure;
mod map;
mod map_parts;
mod mitigation;
mod source;
mod uncertainty;

pub use assessment::{assessment_figure, assessment_figure_in, history_windows};
pub use building::{building_history_figure, building_path_figure, building_room_figure};
pub use charts::*;
pub use mitigation::{insertion_loss_figure, ranking_figure};
pub use source::{crossing_excess_figure, source_words};
pub use study::{study_figure, StudyMetric};
pub use uncertainty::{criteria_csv, force_band_figure, ground_band_figure, method_words, metrics_csv, percentile_band_figure, ranking_csv, roughness_band_figure, sensitivity_figure, BandSet};
pub use map_parts::{part_heat_map, MapPart};
pub use map::{criterion_distances, distance_figure, draw_heat_map, heat_map, heat_map_svg, metric_distance_figure, metric_heat_map, plan_u, source_marker, HeatMap, MapLegend, PlotRect};
pub use figure::{below_axis, cut_note, draw_figure, draw_figure_framed, Axis, Curve, Figure, LineKind, Scale, Table, XFrame};

use crate::results::Results;
use crate::scenario::VelocityReference;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Colours of the current scenario and up to four pinned ones (Okabe–Ito, colour-blind safe).
pub const PALETTE: [(u8, u8, u8); 6] =
    [(0, 114, 178), (213, 94, 0), (0, 158, 115), (204, 121, 167), (230, 159, 0), (86, 180, 233)];

/// The CSS colour of scenario `index` (0 = current), for legends drawn outside the canvas.
pub fn css_colour(index: usize) -> String {
    let (r, g, b) = PALETTE[index % PALETTE.len()];
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// How a chart is drawn: resolution, legend labels and display choices. Nothing here changes the
/// numbers, only how they are shown.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotStyle {
    /// Device pixels per CSS pixel (fonts, line widths and margins scale with it; HiDPI canvases).
    pub scale: f64,
    /// Legend label of each entry of `data` (current first); missing labels become "scenario n".
    pub labels: Vec<String>,
    /// Reference of velocity levels; `None` uses the current scenario's own choice.
    pub velocity_reference: Option<VelocityReference>,
    /// Fewer tick labels, for narrow (phone) canvases.
    pub compact: bool,
    /// Extra factor on font sizes (plotters' SVG backend writes `font-size` = size / 1.24, the
    /// canvas backend the size itself; [`to_svg`] sets 1.24 so both look the same).
    pub font_scale: f64,
}

impl Default for PlotStyle {
    fn default() -> Self {
        Self { scale: 1.0, labels: Vec::new(), velocity_reference: None, compact: false, font_scale: 1.0 }
    }
}

impl PlotStyle {
    /// The legend label of scenario `i`.
    pub fn label(&self, i: usize) -> String {
        self.labels.get(i).cloned().unwrap_or_else(|| if i == 0 { "current".into() } else { format!("pin {i}") })
    }

    pub(crate) fn px(&self, css: f64) -> f64 {
        css * self.scale
    }
}

/// Every chart the app shows, in page order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ChartKind {
    /// Wing-rail and nose heights along x with the kinematic wheel trajectory (geometry).
    Crossing,
    /// Wheel tread profile in y–z, new vs. worn (geometry).
    WheelProfile,
    /// Contact force vs time on both rails with the static load (stage 1).
    ContactForceTime,
    /// Contact force vs wheel position along the crossing (stage 1).
    ContactForcePosition,
    /// |R_R|, |R_W|, |R_C| vs frequency, log–log (stage 2).
    Receptance,
    /// Spectrum of the contact force on the crossing rail, dB (stage 2).
    ForceSpectrum,
    /// Equivalent roughness in one-third-octave wavelength bands (stage 2).
    Roughness,
    /// Ground velocity level per one-third-octave band at the receiver (stage 3).
    GroundLevels,
    /// The crossing's excess over plain line per band (with `excitation.roughness`).
    CrossingExcess,
    /// Receiver time history with the running RMS and limit lines (assessment).
    AssessmentHistory,
    /// Band levels free field → foundation → floor (building at the receiver).
    BuildingPath,
    /// The room's sound pressure level per band (building).
    BuildingRoom,
    /// The floor's velocity history beside the free field's (building).
    BuildingHistory,
}

impl ChartKind {
    pub const ALL: [ChartKind; 13] = [
        ChartKind::Crossing,
        ChartKind::WheelProfile,
        ChartKind::ContactForceTime,
        ChartKind::ContactForcePosition,
        ChartKind::Receptance,
        ChartKind::ForceSpectrum,
        ChartKind::Roughness,
        ChartKind::GroundLevels,
        ChartKind::CrossingExcess,
        ChartKind::AssessmentHistory,
        ChartKind::BuildingPath,
        ChartKind::BuildingRoom,
        ChartKind::BuildingHistory,
    ];

    /// Stable identifier (file names, test ids).
    pub fn id(self) -> &'static str {
        match self {
            ChartKind::Crossing => "crossing",
            ChartKind::WheelProfile => "wheel-profile",
            ChartKind::ContactForceTime => "contact-force-time",
            ChartKind::ContactForcePosition => "contact-force-position",
            ChartKind::Receptance => "receptance",
            ChartKind::ForceSpectrum => "force-spectrum",
            ChartKind::Roughness => "roughness",
            ChartKind::GroundLevels => "ground-levels",
            ChartKind::CrossingExcess => "crossing-excess",
            ChartKind::AssessmentHistory => "assessment-history",
            ChartKind::BuildingPath => "building-path",
            ChartKind::BuildingRoom => "building-room",
            ChartKind::BuildingHistory => "building-history",
        }
    }

    /// The chart with this identifier.
    pub fn from_id(id: &str) -> Option<ChartKind> {
        ChartKind::ALL.into_iter().find(|k| k.id() == id)
    }

    /// Builds the figure (axes and curves) of this chart.
    /// Its title names the source of the current result ([`source_words`]).
    pub fn figure(self, data: &[&Results], style: &PlotStyle) -> Figure {
        let mut fig = match self {
            ChartKind::Crossing => crossing_figure(data, style),
            ChartKind::WheelProfile => wheel_profile_figure(data, style),
            ChartKind::ContactForceTime => contact_force_figure(data, style, ForceAxis::Time),
            ChartKind::ContactForcePosition => contact_force_figure(data, style, ForceAxis::Position),
            ChartKind::Receptance => receptance_figure(data, style),
            ChartKind::ForceSpectrum => force_spectrum_figure(data, style),
            ChartKind::Roughness => roughness_figure(data, style),
            ChartKind::GroundLevels => ground_figure(data, style),
            ChartKind::CrossingExcess => crossing_excess_figure(data, style),
            ChartKind::AssessmentHistory => assessment_figure(data, style),
            ChartKind::BuildingPath => building_path_figure(data, style),
            ChartKind::BuildingRoom => building_room_figure(data, style),
            ChartKind::BuildingHistory => building_history_figure(data, style),
        };
        // The time history names it itself (the app draws its zoomed windows directly).
        if self != ChartKind::AssessmentHistory {
            fig.title = source::titled(&fig.title, data);
        }
        fig
    }

    /// Whether the current result (`data[0]`) holds what this chart shows.
    pub fn has_data(self, results: &Results) -> bool {
        !self.figure(&[results], &PlotStyle::default()).curves.iter().all(|c| c.reference)
    }
}

/// Draws chart `kind` for `data` (current first, then pinned overlays) on `area`.
pub fn draw<DB: DrawingBackend>(
    kind: ChartKind,
    area: &DrawingArea<DB, Shift>,
    data: &[&Results],
    style: &PlotStyle,
) -> Result<(), String> {
    draw_figure(area, &kind.figure(data, style), style)
}

/// The chart as a standalone SVG document of `width` × `height` pixels.
pub fn to_svg(kind: ChartKind, data: &[&Results], style: &PlotStyle, width: u32, height: u32) -> Result<String, String> {
    figure_to_svg(&kind.figure(data, style), style, width, height)
}

/// Any figure (a chart's, or one built elsewhere such as the validation report's) as a standalone
/// SVG document of `width` × `height` pixels.
pub fn figure_to_svg(fig: &Figure, style: &PlotStyle, width: u32, height: u32) -> Result<String, String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        let style = PlotStyle { font_scale: 1.24, ..style.clone() };
        draw_figure(&root, fig, &style)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// Draws the contact force against time.
pub fn draw_contact_force_time<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, data: &[&Results], style: &PlotStyle) -> Result<(), String> {
    draw(ChartKind::ContactForceTime, area, data, style)
}

/// Draws the contact force against the wheel position along the crossing.
pub fn draw_contact_force_position<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, data: &[&Results], style: &PlotStyle) -> Result<(), String> {
    draw(ChartKind::ContactForcePosition, area, data, style)
}

/// Draws the receptance magnitudes |R_R|, |R_W|, |R_C| (log–log).
pub fn draw_receptance<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, data: &[&Results], style: &PlotStyle) -> Result<(), String> {
    draw(ChartKind::Receptance, area, data, style)
}

/// Draws the contact-force spectrum on the crossing rail.
pub fn draw_force_spectrum<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, data: &[&Results], style: &PlotStyle) -> Result<(), String> {
    draw(ChartKind::ForceSpectrum, area, data, style)
}

/// Draws the equivalent roughness in one-third-octave wavelength bands.
pub fn draw_roughness<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, data: &[&Results], style: &PlotStyle) -> Result<(), String> {
    draw(ChartKind::Roughness, area, data, style)
}

/// Draws the ground velocity levels per one-third-octave band.
pub fn draw_ground_levels<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, data: &[&Results], style: &PlotStyle) -> Result<(), String> {
    draw(ChartKind::GroundLevels, area, data, style)
}

/// Draws the wheel tread profile in y–z.
pub fn draw_wheel_profile<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, data: &[&Results], style: &PlotStyle) -> Result<(), String> {
    draw(ChartKind::WheelProfile, area, data, style)
}

/// Draws the crossing heights and the wheel trajectory along x.
pub fn draw_crossing<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, data: &[&Results], style: &PlotStyle) -> Result<(), String> {
    draw(ChartKind::Crossing, area, data, style)
}

/// Nominal label of one-third-octave band `n` (exact centre 10^(n/10)), per IEC 61260-1:
/// 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8, 10, 12.5, …
pub fn nominal_band_label(n: i32) -> String {
    const MANTISSA: [&str; 10] = ["1", "1.25", "1.6", "2", "2.5", "3.15", "4", "5", "6.3", "8"];
    let decade = n.div_euclid(10);
    let m = MANTISSA[n.rem_euclid(10) as usize];
    shift_decimal(m, decade)
}

/// Moves the decimal point of a short decimal string by `decade` places ("3.15", 2 → "315").
fn shift_decimal(m: &str, decade: i32) -> String {
    let (int, frac) = m.split_once('.').unwrap_or((m, ""));
    let digits: String = format!("{int}{frac}");
    let point = int.len() as i32 + decade; // position of the decimal point in `digits`
    let s = if point <= 0 {
        format!("0.{}{}", "0".repeat((-point) as usize), digits)
    } else if point as usize >= digits.len() {
        format!("{}{}", digits, "0".repeat(point as usize - digits.len()))
    } else {
        format!("{}.{}", &digits[..point as usize], &digits[point as usize..])
    };
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The one-third-octave band number of a centre value (frequency or wavelength), n = round(10 log10 x).
pub fn band_number(centre: f64) -> Option<i32> {
    (centre.is_finite() && centre > 0.0).then(|| (10.0 * centre.log10()).round() as i32)
}

#[cfg(test)]
pub(crate) mod tests;
