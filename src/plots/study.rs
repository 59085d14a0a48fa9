//! The figure of a parameter study: one key number against the studied value.

use super::figure::{Axis, Curve, Figure, LineKind, Scale};
use crate::study::{StudyParameter, StudyPoint};

/// What a study figure shows on its y axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StudyMetric {
    /// Energy sum of the total ground velocity levels [dB re the results' reference].
    OverallLevel,
    /// Level of the highest band [dB].
    HighestBand,
    /// Peak contact force on the crossing rail [kN].
    PeakForce,
}

impl StudyMetric {
    pub const ALL: [StudyMetric; 3] = [StudyMetric::OverallLevel, StudyMetric::HighestBand, StudyMetric::PeakForce];

    pub fn id(self) -> &'static str {
        match self {
            StudyMetric::OverallLevel => "overall",
            StudyMetric::HighestBand => "highest-band",
            StudyMetric::PeakForce => "peak-force",
        }
    }

    /// A short name for menus and titles.
    pub fn short(self) -> &'static str {
        match self {
            StudyMetric::OverallLevel => "Overall ground level",
            StudyMetric::HighestBand => "Highest band level",
            StudyMetric::PeakForce => "Peak contact force",
        }
    }

    /// Column header of the metric in the CSV export.
    pub fn csv(self) -> &'static str {
        match self {
            StudyMetric::OverallLevel => "overall level [dB re 1e-9 m/s]",
            StudyMetric::HighestBand => "highest band level [dB re 1e-9 m/s]",
            StudyMetric::PeakForce => "peak force [kN]",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            StudyMetric::OverallLevel => "Overall ground velocity level [dB re 1e-9 m/s]",
            StudyMetric::HighestBand => "Highest one-third-octave band level [dB re 1e-9 m/s]",
            StudyMetric::PeakForce => "Peak contact force, crossing rail [kN]",
        }
    }

    /// The metric of a run; levels re 1e-9 m/s whatever the run's own reference.
    fn value(self, p: &StudyPoint) -> Option<f64> {
        let k = p.key.as_ref()?;
        let to_iso = |l: f64| (p.level_reference_m_per_s > 0.0).then(|| l + 20.0 * (p.level_reference_m_per_s / 1e-9).log10());
        match self {
            StudyMetric::OverallLevel => k.overall_level_db.and_then(to_iso),
            StudyMetric::HighestBand => k.highest_band.and_then(|b| to_iso(b.1)),
            StudyMetric::PeakForce => k.peak_force_n.map(|f| f * 1e-3),
        }
    }
}

/// `metric` against the studied value (display units of `param`), one marker per run.
pub fn study_figure(param: &StudyParameter, points: &[StudyPoint], metric: StudyMetric) -> Figure {
    let pts: Vec<(f64, f64)> = points.iter().filter_map(|p| Some((p.value * param.factor, metric.value(p)?))).collect();
    let (lo, hi) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let x_range = if lo.is_finite() && hi > lo { (lo, hi) } else { (param.from, param.to) };
    let x_label = if param.unit.is_empty() { param.label.to_string() } else { format!("{} [{}]", param.label, param.unit) };
    let curves = if pts.is_empty() {
        vec![]
    } else {
        vec![Curve { scenario: 0, series: metric.label().to_string(), kind: LineKind::Solid, points: pts, markers: true, reference: false }]
    };
    Figure {
        title: format!("{} vs {}", metric.short(), param.label.to_lowercase()),
        x: Axis::new(x_label, format!("{} [{}]", param.path, param.unit), Scale::Linear, x_range),
        y: Axis::new(metric.label(), metric.csv(), Scale::Linear, (0.0, 100.0)),
        curves,
        empty_message: "No study yet: choose a parameter and a range, then run the study.".into(),
        scenario_labels: vec!["study".into()],
        subtitle: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::results::KeyNumbers;
    use crate::study::PARAMETERS;

    fn point(v: f64, level: f64) -> StudyPoint {
        StudyPoint {
            value: v,
            key: Some(KeyNumbers { overall_level_db: Some(level), peak_force_n: Some(2e5 + v), ..Default::default() }),
            level_reference_m_per_s: 1e-9,
            error: None,
        }
    }

    #[test]
    fn the_study_figure_plots_each_run_in_display_units_and_skips_refused_runs() {
        let speed = PARAMETERS[0];
        let mut refused = point(30.0, 0.0);
        refused.key = None;
        let pts = [point(10.0, 90.0), point(20.0, 95.0), refused];
        let fig = study_figure(&speed, &pts, StudyMetric::OverallLevel);
        assert_eq!(fig.curves.len(), 1);
        assert_eq!(fig.curves[0].points, vec![(36.0, 90.0), (72.0, 95.0)]);
        assert!(fig.x.label.contains("km/h"));
        assert!(fig.csv().lines().next().is_some_and(|h| h.contains("speed [km/h]") && h.contains("overall level [dB re 1e-9 m/s]")), "{}", fig.csv());
        let force = study_figure(&speed, &pts, StudyMetric::PeakForce);
        assert!((force.curves[0].points[0].1 - 200.01).abs() < 1e-9);
        // Levels re 5e-8 m/s are shown re 1e-9 m/s (+34 dB).
        let din = StudyPoint { level_reference_m_per_s: 5e-8, ..point(10.0, 50.0) };
        let l = study_figure(&speed, &[din], StudyMetric::OverallLevel).curves[0].points[0].1;
        assert!((l - (50.0 + 20.0 * 50f64.log10())).abs() < 1e-9);
        let empty = study_figure(&speed, &[], StudyMetric::OverallLevel);
        assert!(!empty.has_data());
        let svg = crate::plots::figure_to_svg(&fig, &crate::plots::PlotStyle::default(), 800, 480).unwrap();
        assert!(svg.contains("km/h"));
    }
}
