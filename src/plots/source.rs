//! The source in words for every chart's title ("wheel flat 50 mm at 80 km/h", "crossing + ISO
//! 3095 limit roughness at 80 km/h"), and the plain line beside the crossing (Results `plain_line`,
//! issue 25): its curves on the ground chart and the crossing's excess per band.

use super::charts::labels;
use super::figure::{short, Axis, Curve, Figure, LineKind, Scale};
use super::PlotStyle;
use crate::results::Results;
use crate::scenario::{DiscreteSource, FlatShape, Roughness, Scenario};

/// What excites the track in `s`, in words: the discrete source (or the uploaded force that
/// replaces it), the plain-line roughness after a "+", and the speed.
pub fn source_words(s: &Scenario) -> String {
    let e = &s.excitation;
    let discrete = if s.imported_force.is_some() {
        "uploaded contact force".to_string()
    } else {
        match e.discrete {
            DiscreteSource::Crossing => "crossing".to_string(),
            DiscreteSource::WheelFlat => {
                let shape = if e.wheel_flat.shape == FlatShape::Rounded { "rounded wheel flat" } else { "wheel flat" };
                format!("{shape} {} mm", short(e.wheel_flat.length_m * 1e3))
            }
            DiscreteSource::RailJoint if e.rail_joint.dip_angle_mrad > 0.0 => {
                format!("dipped rail joint ({} mrad)", short(e.rail_joint.dip_angle_mrad))
            }
            DiscreteSource::RailJoint => "rail joint".to_string(),
        }
    };
    let plain = e.roughness.as_ref().map(|r| match r {
        Roughness::Iso3095Limit { level_offset_db, .. } if *level_offset_db == 0.0 => "ISO 3095 limit roughness".to_string(),
        Roughness::Iso3095Limit { level_offset_db, .. } => {
            format!("ISO 3095 limit {}{} dB roughness", if *level_offset_db > 0.0 { "+" } else { "−" }, short(level_offset_db.abs()))
        }
        Roughness::Measured { .. } => "measured roughness".to_string(),
        Roughness::Tone { wavelength_m, .. } => format!("roughness tone λ = {} m", short(*wavelength_m)),
    });
    let speed = format!("{} km/h", short(s.speed * 3.6));
    match plain {
        Some(p) => format!("{discrete} + {p} at {speed}"),
        None => format!("{discrete} at {speed}"),
    }
}

/// A chart's title with the source of the current result (`data[0]`) after a colon.
pub(super) fn titled(title: &str, data: &[&Results]) -> String {
    match data.first() {
        Some(r) => format!("{title}: {}", source_words(&r.scenario)),
        None => title.to_string(),
    }
}

/// The ground chart's curves of result `i` when it has a plain line: both (= `ground.total_db`),
/// the crossing alone and the plain line alone, shifted by `shift` dB (a change of reference).
pub(super) fn plain_line_curves(i: usize, r: &Results, shift: f64) -> Option<Vec<Curve>> {
    let p = r.plain_line.as_ref()?;
    let discrete = if r.scenario.excitation.discrete == DiscreteSource::Crossing { "crossing" } else { "discrete source" };
    let both = format!("{discrete} + plain line");
    let alone = format!("{discrete} only");
    let series = [(both.as_str(), LineKind::Solid, &p.total_db, true), (alone.as_str(), LineKind::Dashed, &p.crossing_only_db, false), ("plain line", LineKind::Dotted, &p.plain_line_db, false)];
    Some(
        series
            .into_iter()
            .map(|(name, kind, levels, markers)| Curve {
                scenario: i,
                series: name.to_string(),
                kind,
                points: p.band_hz.iter().zip(levels).map(|(&f, &l)| (f, l + shift)).collect(),
                markers,
                reference: false,
            })
            .collect(),
    )
}

/// The crossing's excess over plain line per band, `plain_line.crossing_excess_db` [dB], with
/// FTA 2018's special-trackwork adjustment (Table 6-11) at the receiver as a reference line.
pub fn crossing_excess_figure(data: &[&Results], style: &PlotStyle) -> Figure {
    let mut curves = vec![];
    for (i, r) in data.iter().enumerate() {
        let Some(p) = &r.plain_line else { continue };
        let pts: Vec<(f64, f64)> = p.band_hz.iter().copied().zip(p.crossing_excess_db.iter().copied()).collect();
        curves.push(Curve { scenario: i, series: "excess over plain line".into(), kind: LineKind::Solid, points: pts, markers: true, reference: false });
    }
    let first = data.iter().find_map(|r| r.plain_line.as_ref());
    if let Some(p) = first.filter(|p| !p.band_hz.is_empty()) {
        let (lo, hi) = (p.band_hz[0], p.band_hz[p.band_hz.len() - 1]);
        let a = p.fta_special_trackwork_db;
        curves.push(Curve {
            scenario: 0,
            series: format!("FTA 2018 special trackwork: +{} dB (Table 6-11)", short(a)),
            kind: LineKind::DashDot,
            points: vec![(lo, a), (hi, a)],
            markers: false,
            reference: true,
        });
    }
    let top = curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)).filter(|v| v.is_finite()).fold(10.0f64, f64::max);
    let mut y = Axis::new("Excess ΔL over plain line [dB]", "excess_dB", Scale::Linear, (0.0, 20.0));
    y.fixed_range = Some((0.0, (top / 5.0).ceil() * 5.0 + 1.0));
    Figure {
        title: "Excess over plain line".into(),
        x: Axis::new("One-third-octave band centre [Hz]", "band_centre_Hz", Scale::Bands, (0.9, 280.0)),
        y,
        curves,
        empty_message: "No plain line in this scenario: switch on the plain-line roughness (Source) to see the excess over plain line.".into(),
        scenario_labels: labels(data, style),
        subtitle: first.map(|p| format!("FTA's general assessment adds {} dB for special trackwork here", short(p.fta_special_trackwork_db))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::presets;

    #[test]
    fn the_source_reads_as_a_consultant_says_it() {
        let words = |id: &str| source_words(&presets::find(id).unwrap().scenario());
        assert_eq!(words("reference"), "crossing at 80 km/h");
        assert_eq!(words("plain-line-iso3095"), "crossing + ISO 3095 limit roughness at 80 km/h");
        assert_eq!(words("wheel-flat-50mm-80kmh"), "wheel flat 50 mm at 80 km/h");
        assert_eq!(words("rounded-flat-50mm-80kmh"), "rounded wheel flat 50 mm at 80 km/h");
        assert_eq!(words("dipped-joint"), "dipped rail joint (15 mrad) at 80 km/h");
        let mut s = presets::find("plain-line-iso3095").unwrap().scenario();
        s.excitation.roughness = Some(Roughness::Iso3095Limit { level_offset_db: -6.0, wheel_offset_db: None, long_wavelength: Default::default() });
        assert_eq!(source_words(&s), "crossing + ISO 3095 limit −6 dB roughness at 80 km/h");
    }

    /// The excess chart plots `crossing_excess_db` as it is, with the FTA adjustment as a
    /// reference line, and is empty (reference only: no data) without a plain line.
    #[test]
    fn the_excess_chart_shows_the_bands_and_the_fta_line() {
        let mut r = Results::new(Scenario::default());
        assert!(!crossing_excess_figure(&[&r], &PlotStyle::default()).has_data());
        r.plain_line = Some(crate::ground::plain_line::PlainLineOutput {
            band_hz: vec![10.0, 12.5],
            crossing_excess_db: vec![3.0, 12.5],
            fta_special_trackwork_db: 10.0,
            ..Default::default()
        });
        let fig = crossing_excess_figure(&[&r], &PlotStyle::default());
        assert!(fig.has_data());
        assert_eq!(fig.curves[0].points, vec![(10.0, 3.0), (12.5, 12.5)]);
        assert!(fig.curves[1].reference && fig.curves[1].points.iter().all(|p| p.1 == 10.0));
        assert_eq!(fig.y.fixed_range, Some((0.0, 16.0)));
    }
}
