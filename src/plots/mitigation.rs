//! The figures of a mitigation study (`study::mitigate`): the insertion loss per band of each measure,
//! and the ranking (each measure's reduction of the ranking metric as a bar, best first).

use super::figure::{Axis, Curve, Figure, LineKind, Scale};
use crate::study::mitigate::MitigationOutput;

/// One curve per measure: IL = L_baseline − L_measure per one-third-octave band [dB] (positive =
/// the measure reduces the level), and a zero line (no change).
pub fn insertion_loss_figure(out: Option<&MitigationOutput>) -> Figure {
    let mut curves: Vec<Curve> = out
        .map(|o| {
            o.measures
                .iter()
                .enumerate()
                .map(|(i, m)| Curve {
                    scenario: i,
                    series: "insertion loss".into(),
                    kind: LineKind::Solid,
                    points: m.band_hz.iter().copied().zip(m.insertion_loss_db.iter().copied()).collect(),
                    markers: true,
                    reference: false,
                })
                .collect()
        })
        .unwrap_or_default();
    let bands = out.map(|o| o.band_hz.as_slice()).unwrap_or_default();
    if let (Some(&lo), Some(&hi)) = (bands.first(), bands.last()) {
        curves.push(Curve { scenario: 0, series: "no change (0 dB)".into(), kind: LineKind::Dashed, points: vec![(lo, 0.0), (hi, 0.0)], markers: false, reference: true });
    }
    Figure {
        title: "Insertion loss at the receiver".into(),
        x: Axis::new("One-third-octave band centre [Hz]", "band_centre_Hz", Scale::Bands, (0.9, 280.0)),
        y: Axis::new("Insertion loss [dB] (positive = reduction)", "insertion_loss_dB", Scale::Linear, (-10.0, 20.0)),
        curves,
        empty_message: "No mitigation study yet: choose measures, then run.".into(),
        scenario_labels: out.map(|o| o.measures.iter().map(|m| m.name.clone()).collect()).unwrap_or_default(),
        subtitle: Some("IL = L(baseline) − L(measure), total level per band".into()),
    }
}

/// The ranking as bars, best first: at place k (1 = the largest reduction) the k-th measure's
/// reduction of the ranking metric, before − after [the metric's unit] (the overall insertion loss
/// [dB] when ranked by it), one colour and legend entry per measure, its name under its bar.
/// `metric` names the ranking metric in words, `label` a measure's name.
pub fn ranking_figure(out: Option<&MitigationOutput>, metric: &str, label: &dyn Fn(&str) -> String) -> Figure {
    let ranking = out.map(|o| o.ranking.as_slice()).unwrap_or_default();
    let curves: Vec<Curve> = ranking
        .iter()
        .enumerate()
        .filter(|(_, r)| r.reduction.is_finite())
        .map(|(k, r)| Curve { scenario: k, series: "reduction".into(), kind: LineKind::Bar, points: vec![(k as f64 + 1.0, r.reduction)], markers: false, reference: false })
        .collect();
    let unit = ranking.first().map_or("dB", |r| r.unit.as_str());
    let n = ranking.len().max(1) as f64;
    let (lo, hi) = curves.iter().map(|c| c.points[0].1).fold((0.0f64, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let pad = 0.1 * (hi - lo).max(1.0);
    let names: Vec<String> = ranking.iter().map(|r| label(&r.name)).collect();
    Figure {
        title: "Ranking of the measures (best first)".into(),
        x: Axis {
            fixed_range: Some((0.5, n + 0.5)),
            categories: names.clone(),
            ..Axis::new("Measure (rank: 1 = largest reduction) [-]", "rank", Scale::Linear, (0.5, n + 0.5))
        },
        y: Axis {
            fixed_range: Some((lo - pad, hi + pad)),
            ..Axis::new(format!("Reduction [{unit}] (before − after, positive = better)"), format!("reduction_{unit}"), Scale::Linear, (lo - pad, hi + pad))
        },
        curves,
        empty_message: "No ranking yet: choose measures, then run.".into(),
        scenario_labels: names,
        subtitle: Some(format!("reduction of {metric}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::mitigate::{MeasureOutcome, Mode};

    #[test]
    fn the_insertion_loss_figure_has_one_curve_per_measure_a_zero_line_and_units_in_the_csv() {
        let m = |name: &str, il: [f64; 3]| MeasureOutcome {
            name: name.into(),
            edits: vec![],
            mode: Mode::Fast,
            band_hz: vec![10.0, 12.5, 16.0],
            total_db: vec![60.0 - il[0], 62.0 - il[1], 61.0 - il[2]],
            insertion_loss_db: il.to_vec(),
            overall_insertion_loss_db: 1.0,
            metrics: vec![],
            criteria: vec![],
            premise: None,
            warnings: vec![],
        };
        let out = MitigationOutput {
            band_hz: vec![10.0, 12.5, 16.0],
            baseline_total_db: vec![60.0, 62.0, 61.0],
            reference_m_per_s: 1e-9,
            measures: vec![m("soft_usp", [-3.0, 1.5, 8.0]), m("ubm", [0.5, 2.0, 4.0])],
            rank_by: "overall_insertion_loss".into(),
            ranking: vec![],
        };
        let fig = insertion_loss_figure(Some(&out));
        assert_eq!(fig.curves.len(), 3);
        assert_eq!(fig.curves[1].points, vec![(10.0, 0.5), (12.5, 2.0), (16.0, 4.0)]);
        assert!(fig.curves[2].reference && fig.curves[2].points.iter().all(|p| p.1 == 0.0));
        let csv = fig.csv();
        let header = csv.lines().next().unwrap();
        assert!(header.contains("band_centre_Hz") && header.contains("insertion_loss_dB"), "{header}");
        assert!(csv.lines().any(|l| l.starts_with("soft_usp,") && l.ends_with(",-3")), "{csv}");
        assert!(!insertion_loss_figure(None).has_data());
        assert!(crate::plots::figure_to_svg(&fig, &crate::plots::PlotStyle::default(), 800, 480).is_ok());
    }

    #[test]
    fn the_ranking_figure_has_one_bar_per_measure_best_first_named_on_the_axis_and_in_the_csv() {
        use crate::study::mitigate::RankEntry;
        let r = |name: &str, reduction: f64| RankEntry { name: name.into(), reduction, unit: "VdB".into() };
        let out = MitigationOutput {
            band_hz: vec![10.0],
            baseline_total_db: vec![60.0],
            reference_m_per_s: 1e-9,
            measures: vec![],
            rank_by: "fta_lv_max_vdb".into(),
            ranking: vec![r("ubm", 6.5), r("soft_usp", 2.25), r("speed_limit", -1.5), r("odd", f64::NAN)],
        };
        let fig = ranking_figure(Some(&out), "FTA L_V,max", &|n| format!("<{n}>"));
        assert_eq!(fig.curves.len(), 3, "the measure without a value has no bar");
        assert!(fig.curves.iter().all(|c| c.kind == LineKind::Bar));
        assert_eq!(fig.curves.iter().map(|c| c.points[0]).collect::<Vec<_>>(), vec![(1.0, 6.5), (2.0, 2.25), (3.0, -1.5)]);
        assert_eq!(fig.x.categories, vec!["<ubm>", "<soft_usp>", "<speed_limit>", "<odd>"]);
        assert!(fig.y.label.contains("[VdB]"), "{}", fig.y.label);
        let (lo, hi) = fig.y.fixed_range.unwrap();
        assert!(lo < -1.5 && hi > 6.5 && lo > -3.0 && hi < 8.0, "{lo}..{hi}");
        let csv = fig.csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "scenario,series,category,rank,reduction_VdB");
        assert_eq!(&lines[1..], ["<ubm>,reduction,<ubm>,1,6.5", "<soft_usp>,reduction,<soft_usp>,2,2.25", "<speed_limit>,reduction,<speed_limit>,3,-1.5"]);
        assert_eq!(fig.table(10).rows.len(), 3);
        assert!(!ranking_figure(None, "x", &|n| n.to_string()).has_data());
        assert!(crate::plots::figure_to_svg(&fig, &crate::plots::PlotStyle::default(), 800, 480).is_ok());
    }
}
