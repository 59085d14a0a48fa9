//! The figure of a mitigation study (`study::mitigate`): the insertion loss per band of each measure.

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
}
