//! SVG snapshot-ish tests of every chart on synthetic results: they must not panic on empty or
//! missing data, must carry their axis labels, and must draw the data when it is there.

use super::*;
use crate::dynamics::ContactOutput;
use crate::geometry::{ContactPath, GeometryOutput};
use crate::ground::GroundOutput;
use crate::roughness::{ReceptanceOutput, RoughnessOutput};
use crate::scenario::{Scenario, VelocityReference, WheelProfile};
use num_complex::Complex64;

/// Results with every stage filled by smooth made-up curves (not physics: shapes only). The
/// struct updates stay although every field is set today: stages add fields.
#[allow(clippy::needless_update)]
pub(crate) fn synthetic(shift: f64) -> Results {
    let mut r = Results::new(Scenario::default());
    let x: Vec<f64> = (0..=250).map(|i| -1.0 + i as f64 * 0.01).collect();
    let dip = |x: f64| 0.002 * (-(x / 0.2).powi(2)).exp();
    r.geometry = Some(GeometryOutput {
        x_m: x.clone(),
        trajectory_m: x.iter().map(|&x| dip(x) * (1.0 + shift)).collect(),
        contacts: vec![
            ContactPath {
                name: "wing".into(),
                gap_m: x.iter().map(|&x| if x < 0.3 { dip(x) } else { f64::NAN }).collect(),
                contact_y_m: vec![0.0; x.len()],
                rail_transverse_radius_m: vec![0.3; x.len()],
                wheel_transverse_radius_m: vec![f64::INFINITY; x.len()],
                ..Default::default()
            },
            ContactPath {
                name: "nose".into(),
                gap_m: x.iter().map(|&x| if x > -0.1 { 0.006 * (1.0 - x).max(0.0) } else { f64::NAN }).collect(),
                contact_y_m: vec![0.0; x.len()],
                rail_transverse_radius_m: vec![0.3; x.len()],
                wheel_transverse_radius_m: vec![f64::INFINITY; x.len()],
                ..Default::default()
            },
        ],
        ..Default::default()
    });
    let t: Vec<f64> = (0..2000).map(|i| i as f64 * 5e-5).collect();
    let p0 = 54_550.0;
    let f1: Vec<f64> = t.iter().map(|&t| p0 * (1.0 + (1.0 + shift) * (-(t - 0.05f64).powi(2) / 1e-5).exp())).collect();
    r.contact = Some(ContactOutput {
        t_s: t.clone(),
        x_m: t.iter().map(|t| t * 22.2 - 1.0).collect(),
        force_n: [f1, vec![p0; t.len()]],
        static_wheel_load_n: p0,
        hertz_constant: 8.7e10,
        linear_stiffness_n_per_m: 1.11e9,
        peak_force_n: 2.0 * p0,
        loss_of_contact: vec![],
        ..Default::default()
    });
    let f: Vec<f64> = (1..=300).map(|i| i as f64).collect();
    let m = |v: f64| crate::linalg::Matrix2::from_real([[v, v / 3.0], [v / 3.0, v]]);
    r.receptance = Some(ReceptanceOutput {
        f_hz: f.clone(),
        rail: f.iter().map(|&f| m(1e-9 / (1.0 + (f / 60.0).powi(2)).sqrt())).collect(),
        wheel: f.iter().map(|&f| m(1e-6 / (f * f))).collect(),
        contact: f.iter().map(|_| m(1.0 / 1.11e9)).collect(),
        unit_roughness_force_n_per_m: f.iter().map(|&f| [Complex64::new(1e9 / (1.0 + f / 60.0), 0.0), Complex64::new(0.0, 0.0)]).collect(),
        ..Default::default()
    });
    r.roughness = Some(RoughnessOutput {
        f_hz: f.clone(),
        u1_m: f.iter().map(|&f| Complex64::new(1e-5 / f, 1e-6)).collect(),
        band_wavelength_m: (-13..=6).rev().map(|n| 10f64.powf(n as f64 / 10.0)).collect(),
        band_level_db_re_1um: (0..20).map(|i| 30.0 - i as f64 + shift * 5.0).collect(),
        ..Default::default()
    });
    let bands: Vec<f64> = (0..=24).map(|n| 10f64.powf(n as f64 / 10.0)).collect();
    r.ground = Some(GroundOutput {
        distance_m: 16.0,
        side: crate::scenario::ReceiverSide::CrossingRail,
        band_hz: bands.clone(),
        total_db: bands.iter().map(|f| 60.0 + 10.0 * (f / 10.0).log10() + shift).collect(),
        quasi_static_db: bands.iter().map(|f| 70.0 - 10.0 * f.log10()).collect(),
        dynamic_db: bands.iter().map(|f| 50.0 + 5.0 * f.log10() + shift).collect(),
        reference_m_per_s: 1e-9,
        averaging_time_s: 2.0,
        transfer: Default::default(),
        ..Default::default()
    });
    // A 4 s tapered 20 Hz receiver velocity of 0.2 mm/s, and its assessment.
    let t_s: Vec<f64> = (0..4000).map(|i| i as f64 * 1e-3).collect();
    let v: Vec<f64> = t_s.iter().map(|&t| (2e-4 + shift * 1e-6) * (std::f64::consts::PI * t / 4.0).sin().powi(2) * (2.0 * std::f64::consts::PI * 20.0 * t).sin()).collect();
    let h = crate::ground::TimeHistory { t_s, velocity_m_per_s: v.clone(), quasi_static_m_per_s: vec![0.0; v.len()], dynamic_m_per_s: v, ..Default::default() };
    r.assessment = crate::assessment::assess(&h, &r.scenario.assessment).ok();
    if let Some(g) = r.ground.as_mut() {
        g.time_history = Some(h);
    }
    r
}

fn svg(kind: ChartKind, data: &[&Results]) -> String {
    to_svg(kind, data, &PlotStyle::default(), 800, 480).unwrap_or_else(|e| panic!("{}: {e}", kind.id()))
}

#[test]
fn every_chart_draws_empty_results_with_axis_labels() {
    let empty = Results::new(Scenario::default());
    for kind in ChartKind::ALL {
        let fig = kind.figure(&[&empty], &PlotStyle::default());
        // The wheel chart draws the scenario's own profile; every other chart needs a stage.
        assert_eq!(fig.has_data(), kind == ChartKind::WheelProfile, "{}", kind.id());
        let s = svg(kind, &[&empty]);
        assert!(s.contains(&fig.x.label.replace('&', "&amp;")), "{}: x label missing", kind.id());
        assert!(s.contains(&fig.y.label.replace('&', "&amp;")), "{}: y label missing", kind.id());
        assert!(s.contains("<svg"), "{}", kind.id());
        // And with no results at all.
        let _ = svg(kind, &[]);
    }
}

/// `synthetic` with a building at the receiver and its transfer (the library's, on the made-up ground).
pub(crate) fn with_building(mut r: Results, key: &str) -> Results {
    let p = crate::building::presets::BUILDING_PRESETS.iter().find(|p| p.key == key).unwrap();
    r.scenario.receiver.building = Some((p.building)());
    r.building = r.ground.as_ref().and_then(|g| crate::building::transfer(&r.scenario, g)).map(|b| b.output);
    r
}

#[test]
fn every_chart_except_the_wheel_draws_synthetic_data() {
    let mut r = with_building(synthetic(0.0), "apartment_block_concrete");
    // A plain line beside the synthetic crossing (shapes only).
    let g = r.ground.clone().unwrap();
    r.plain_line = Some(crate::ground::plain_line::PlainLineOutput {
        plain_line_db: g.total_db.iter().map(|l| l - 8.0).collect(),
        crossing_only_db: g.total_db.iter().map(|l| l - 0.5).collect(),
        crossing_excess_db: vec![8.0; g.band_hz.len()],
        total_db: g.total_db.clone(),
        band_hz: g.band_hz,
        fta_special_trackwork_db: 10.0,
        ..Default::default()
    });
    for kind in ChartKind::ALL {
        let fig = kind.figure(&[&r], &PlotStyle::default());
        assert!(fig.has_data(), "{}", kind.id());
        let s = svg(kind, &[&r]);
        assert!(s.contains(&fig.x.label), "{}", kind.id());
        assert!(s.contains("<polyline") || s.contains("<path"), "{}: no lines", kind.id());
        assert!(!s.contains(&fig.empty_message), "{}", kind.id());
    }
}

#[test]
fn overlays_draw_one_colour_per_scenario() {
    let rs: Vec<Results> = (0..5).map(|i| synthetic(i as f64)).collect();
    let refs: Vec<&Results> = rs.iter().collect();
    let style = PlotStyle { labels: (0..5).map(|i| format!("case {i}")).collect(), ..PlotStyle::default() };
    let s = to_svg(ChartKind::GroundLevels, &refs, &style, 900, 500).unwrap();
    for (i, &(r, g, b)) in PALETTE.iter().enumerate().take(5) {
        assert!(s.contains(&format!("case {i}")), "legend misses case {i}");
        assert!(s.contains(&format!("#{r:02X}{g:02X}{b:02X}")) || s.contains(&format!("rgb({r},{g},{b})")), "colour {i}");
    }
}

#[test]
fn ground_reference_switch_shifts_levels() {
    let r = synthetic(0.0);
    let iso = ground_figure(&[&r], &PlotStyle { velocity_reference: Some(VelocityReference::Iso), ..Default::default() });
    let din = ground_figure(&[&r], &PlotStyle { velocity_reference: Some(VelocityReference::Din), ..Default::default() });
    let vdb = ground_figure(&[&r], &PlotStyle { velocity_reference: Some(VelocityReference::Vdb), ..Default::default() });
    let d = iso.curves[0].points[3].1 - din.curves[0].points[3].1;
    assert!((d - 20.0 * 50f64.log10()).abs() < 1e-9, "{d}");
    let d = iso.curves[0].points[3].1 - vdb.curves[0].points[3].1;
    assert!((d - 28.1).abs() < 0.05, "{d}");
    assert!(din.y.label.contains("5e-8 m/s"));
    assert!(vdb.y.label.contains("VdB"));
}

#[test]
fn band_axes_use_nominal_labels() {
    let r = synthetic(0.0);
    let s = svg(ChartKind::GroundLevels, &[&r]);
    for label in [">\n2\n<", ">\n16\n<", ">\n31.5\n<", ">\n125\n<"] {
        assert!(s.contains(label), "{label} missing");
    }
    assert_eq!(nominal_band_label(-3), "0.5");
    assert_eq!(nominal_band_label(0), "1");
    assert_eq!(nominal_band_label(5), "3.15");
    assert_eq!(nominal_band_label(21), "125");
    assert_eq!(nominal_band_label(30), "1000");
    assert_eq!(nominal_band_label(-12), "0.063");
}

#[test]
fn csv_has_units_in_the_header_and_every_point() {
    let r = synthetic(0.0);
    let fig = ground_figure(&[&r], &PlotStyle::default());
    let csv = fig.csv();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("scenario,series,band_nominal,band_centre_Hz,level_dB_re_1e-9_m_per_s"));
    assert_eq!(csv.lines().count(), 1 + 3 * 25);
    assert!(csv.contains("current,total,3.15,"));
    let fig = contact_force_figure(&[&r], &PlotStyle::default(), ForceAxis::Time);
    assert!(fig.csv().starts_with("scenario,series,t_s,force_kN\n"));
    assert!(fig.csv().contains("reference,static wheel load P0,"));
}

#[test]
fn tables_thin_dense_curves_but_keep_every_band() {
    let r = synthetic(0.0);
    let t = contact_force_figure(&[&r], &PlotStyle::default(), ForceAxis::Time).table(20);
    assert!(t.rows.len() <= 2 * 21 + 2 + 2, "{}", t.rows.len());
    assert!(t.omitted_rows > 3000);
    let t = ground_figure(&[&r], &PlotStyle::default()).table(5);
    assert_eq!(t.rows.len(), 75);
    assert_eq!(t.omitted_rows, 0);
}

#[test]
fn force_spectrum_is_u1_times_f0() {
    let r = synthetic(0.0);
    let fig = force_spectrum_figure(&[&r], &PlotStyle::default());
    let (f, db) = fig.curves[0].points[59];
    assert_eq!(f, 60.0);
    let want = 20.0 * (Complex64::new(1e-5 / 60.0, 1e-6).norm() * 1e9 / 2.0).log10();
    assert!((db - want).abs() < 1e-9);
}

#[test]
fn measured_wheel_points_are_drawn() {
    let mut r = Results::new(Scenario::default());
    r.scenario.wheel.profile = WheelProfile::Measured { points: vec![[-0.05, 0.02], [0.0, 0.0], [0.05, 0.001]] };
    let fig = wheel_profile_figure(&[&r], &PlotStyle::default());
    assert!(fig.has_data());
    assert_eq!(fig.curves[0].points[0], (-50.0, -20.0));
}

#[test]
fn worn_wheel_is_drawn_with_the_new_profile() {
    let mut r = Results::new(Scenario::default());
    r.scenario.wheel.profile = WheelProfile::HollowWorn { depth: 0.002, width: 0.06, centre: 0.005 };
    let fig = wheel_profile_figure(&[&r], &PlotStyle::default());
    let names: Vec<&str> = fig.curves.iter().map(|c| c.series.as_str()).collect();
    assert_eq!(names, ["new S1002", "hollow-worn"]);
    // At the groove centre the worn tread lies 2 mm further from the axle line (−f is higher).
    let at = |c: &Curve, s: f64| c.points.iter().find(|p| (p.0 - s).abs() < 1e-9).map(|p| p.1).unwrap();
    assert!((at(&fig.curves[1], 5.0) - at(&fig.curves[0], 5.0) - 2.0).abs() < 1e-6);
}

#[test]
fn hidpi_scale_and_tiny_areas_do_not_panic() {
    let r = synthetic(0.0);
    for kind in ChartKind::ALL {
        let style = PlotStyle { scale: 2.0, compact: true, ..Default::default() };
        to_svg(kind, &[&r], &style, 700, 500).unwrap();
        to_svg(kind, &[&r], &style, 10, 10).unwrap();
        to_svg(kind, &[&r], &PlotStyle::default(), 300, 200).unwrap();
    }
}

#[test]
fn non_finite_values_do_not_break_drawing() {
    let mut r = synthetic(0.0);
    if let Some(g) = r.ground.as_mut() {
        g.total_db[3] = f64::NAN;
        g.dynamic_db = vec![f64::NEG_INFINITY; g.band_hz.len()];
    }
    if let Some(c) = r.contact.as_mut() {
        c.force_n[0][10] = f64::INFINITY;
    }
    for kind in ChartKind::ALL {
        svg(kind, &[&r]);
    }
}

#[test]
fn chart_ids_round_trip() {
    for k in ChartKind::ALL {
        assert_eq!(ChartKind::from_id(k.id()), Some(k));
    }
}

/// Writes a results file with every stage filled by the synthetic shapes above, for the browser
/// tests of pins, overlays and exports (`scripts/e2e.sh` runs this first). Not physics.
#[test]
#[ignore]
fn write_e2e_fixture() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/e2e/fixtures");
    std::fs::create_dir_all(&dir).unwrap();
    let mut r = synthetic(2.0);
    // JSON has no NaN: a file written by the CLI never holds one either.
    if let Some(g) = r.geometry.as_mut() {
        for c in &mut g.contacts {
            for v in &mut c.gap_m {
                if !v.is_finite() {
                    *v = 0.01;
                }
            }
            c.wheel_transverse_radius_m.iter_mut().for_each(|v| *v = 1e3);
        }
    }
    std::fs::write(dir.join("synthetic-results.json"), serde_json::to_string(&r).unwrap()).unwrap();
}

#[test]
#[ignore]
fn dump_svgs() {
    let r = synthetic(0.0);
    let r2 = synthetic(1.0);
    std::fs::create_dir_all("/tmp/svg").unwrap();
    for kind in ChartKind::ALL {
        std::fs::write(format!("/tmp/svg/{}.svg", kind.id()), to_svg(kind, &[&r, &r2], &PlotStyle::default(), 800, 480).unwrap()).unwrap();
        std::fs::write(format!("/tmp/svg/{}-empty.svg", kind.id()), to_svg(kind, &[], &PlotStyle::default(), 800, 480).unwrap()).unwrap();
    }
}

#[test]
fn flagged_roughness_bands_are_a_separate_dotted_series() {
    let mut r = synthetic(0.0);
    if let Some(g) = r.roughness.as_mut() {
        g.band_flagged = (0..g.band_wavelength_m.len()).map(|k| k < 3).collect();
        g.band_level_db_re_1um[10] = crate::roughness::LEVEL_FLOOR_DB;
    }
    let fig = roughness_figure(&[&r], &PlotStyle::default());
    assert_eq!(fig.curves.len(), 2);
    assert!(fig.curves[0].points[..3].iter().all(|p| p.1.is_nan()));
    assert!(fig.curves[0].points[10].1.is_nan(), "a band at the floor is not drawn");
    assert!(fig.curves[1].points[..4].iter().all(|p| p.1.is_finite()));
    assert_eq!(fig.curves[1].kind, LineKind::Dotted);
}

#[test]
fn force_charts_frame_the_crossing_region() {
    let r = synthetic(0.0);
    let fig = contact_force_figure(&[&r], &PlotStyle::default(), ForceAxis::Position);
    assert_eq!(fig.x.fixed_range, Some((-1.0, 1.5)));
    let fig = contact_force_figure(&[&r], &PlotStyle::default(), ForceAxis::Time);
    let (t0, t1) = fig.x.fixed_range.unwrap();
    assert!(t0 >= 0.0 && t1 <= 0.1 + 1e-9 && t1 > t0);
}

#[test]
fn quasi_static_bands_below_the_noise_floor_are_drawn_as_an_upper_bound() {
    let mut r = synthetic(0.0);
    if let Some(g) = r.ground.as_mut() {
        g.quasi_static_below_noise = (0..g.band_hz.len()).map(|k| k >= 20).collect();
    }
    let fig = ground_figure(&[&r], &PlotStyle::default());
    let qs = fig.curves.iter().find(|c| c.series == "quasi-static").unwrap();
    assert!(qs.points[..20].iter().all(|p| p.1.is_finite()) && qs.points[20..].iter().all(|p| p.1.is_nan()));
    let ub = fig.curves.iter().find(|c| c.series.contains("upper bound")).unwrap();
    assert!(ub.points[19].1.is_finite() && ub.points[18].1.is_nan());
}

#[test]
fn the_rail_receptance_curve_says_where_r_r_came_from_and_the_ground_curve_is_not_repeated() {
    use crate::scenario::RailReceptanceSource;
    let mut r = synthetic(0.0);
    if let Some(g) = r.ground.as_mut() {
        g.rail_receptance_f_hz = vec![1.0, 10.0, 100.0];
        g.rail_receptance_m_per_n = vec![[Complex64::new(1e-9, 0.0); 2]; 3];
    }
    let series = |r: &Results| -> Vec<String> {
        receptance_figure(&[r], &PlotStyle::default()).curves.iter().map(|c| c.series.clone()).collect()
    };
    let moving = series(&r);
    assert!(moving.contains(&"|R_R,11| rail".to_string()), "{moving:?}");
    assert!(moving.iter().any(|s| s.contains("track on the ground")), "{moving:?}");
    if let Some(rc) = r.receptance.as_mut() {
        rc.rail_source = RailReceptanceSource::GroundModel;
    }
    let ground = series(&r);
    assert!(ground.contains(&"|R_R,11| rail (from the ground model)".to_string()), "{ground:?}");
    assert!(!ground.iter().any(|s| s.contains("track on the ground")), "{ground:?}");
}

#[test]
fn the_time_history_chart_spans_the_passage_and_names_limits_above_the_signal() {
    // A 0.2 mm/s burst over 1–2 s in a 10 s record: the axis spans the burst ± 0.5 s, not the record.
    let t: Vec<f64> = (0..10_000).map(|i| i as f64 * 1e-3).collect();
    let v: Vec<f64> = t.iter().map(|&t| if (1.0..2.0).contains(&t) { 2e-4 * (std::f64::consts::PI * (t - 1.0)).sin() * (2.0 * std::f64::consts::PI * 20.0 * t).sin() } else { 0.0 }).collect();
    let (a, b) = super::assessment::passage_span(&t, &v).unwrap();
    // |v| reaches 1 % of the peak within a few ms of 1 s and 2 s (the envelope's sine and the 20 Hz carrier).
    assert!((a - 0.5).abs() < 0.02 && (b - 2.5).abs() < 0.02, "{a} … {b}");
    assert_eq!(super::assessment::passage_span(&t, &vec![0.0; t.len()]), None);
    // The synthetic result: 0.2 mm/s against FTA's 72 VdB (0.1 mm/s RMS, drawn) and DIN's A_u
    // 0.15 (drawn); a record ten times weaker puts both far above it: named, not drawn.
    let r = synthetic(0.0);
    let fig = ChartKind::AssessmentHistory.figure(&[&r], &PlotStyle::default());
    let refs: Vec<&Curve> = fig.curves.iter().filter(|c| c.reference).collect();
    assert_eq!(refs.len(), 2);
    assert!(refs.iter().all(|c| !c.points.is_empty() && !c.series.starts_with('▲')), "{refs:?}");
    let velocity = fig.curves.iter().find(|c| c.series == "velocity v(t)").unwrap();
    assert_eq!(velocity.kind, LineKind::Solid);
    let mut weak = synthetic(0.0);
    if let Some(h) = weak.ground.as_mut().and_then(|g| g.time_history.as_mut()) {
        h.velocity_m_per_s.iter_mut().for_each(|x| *x *= 0.05);
        weak.assessment = crate::assessment::assess(h, &weak.scenario.assessment).ok();
    }
    let fig = ChartKind::AssessmentHistory.figure(&[&weak], &PlotStyle::default());
    let above: Vec<&Curve> = fig.curves.iter().filter(|c| c.reference && c.series.starts_with('▲')).collect();
    assert_eq!(above.len(), 2, "{:?}", fig.curves.iter().map(|c| &c.series).collect::<Vec<_>>());
    assert!(above.iter().all(|c| c.points.is_empty()));
    // Velocity, RMS and KB_F in three palette colours while only the current result is drawn.
    let s = to_svg(ChartKind::AssessmentHistory, &[&r], &PlotStyle::default(), 900, 500).unwrap();
    for &(r, g, b) in PALETTE.iter().take(3) {
        assert!(s.contains(&format!("#{r:02X}{g:02X}{b:02X}")) || s.contains(&format!("rgb({r},{g},{b})")), "colour ({r},{g},{b})");
    }
}

/// The chart's zoom: the passage first (what the chart shows unzoomed), windows around the peak
/// that hold it, the whole record; a zoomed figure has the window as its range and only the samples
/// in it (one beside it on each side).
#[test]
fn the_time_history_zooms_to_its_windows() {
    use super::assessment::{assessment_figure_in, history_windows, passage_span};
    let r = synthetic(0.0);
    let h = r.ground.as_ref().unwrap().time_history.as_ref().unwrap();
    let w = history_windows(&r);
    assert_eq!(w.iter().map(|w| w.0).collect::<Vec<_>>(), ["passage", "1 s at the peak", "0.2 s at the peak", "whole record"]);
    assert_eq!(Some(w[0].1), passage_span(&h.t_s, &h.velocity_m_per_s));
    assert_eq!(w[3].1, (h.t_s[0], *h.t_s.last().unwrap()));
    let (ip, _) = h.velocity_m_per_s.iter().enumerate().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).unwrap();
    // The chart's samples (decimated to at most 4000 points) are this far apart.
    let dt = h.dt() * h.t_s.len().div_ceil(4000).max(1) as f64;
    for &(name, (a, b)) in &w[1..3] {
        assert!(a <= h.t_s[ip] && h.t_s[ip] <= b && b > a, "{name}: ({a}, {b})");
        let f = assessment_figure_in(&[&r], &PlotStyle::default(), Some((a, b)));
        assert_eq!(f.x.fixed_range, Some((a, b)), "{name}");
        let v = f.curves.iter().find(|c| c.series == "velocity v(t)").unwrap();
        assert!(!v.points.is_empty() && v.points.iter().all(|p| p.0 >= a - 1.01 * dt && p.0 <= b + 1.01 * dt), "{name}");
        assert!(v.points.len() < h.t_s.len());
    }
    assert_eq!(assessment_figure_in(&[&r], &PlotStyle::default(), None), ChartKind::AssessmentHistory.figure(&[&r], &PlotStyle::default()));
    assert!(history_windows(&Results::new(r.scenario.clone())).is_empty());
}

/// The path figure plots the results' own bands: free field = ground.total_db, foundation and floor
/// = the worst case's, room = its room_db; the CSV has every floor band; pins add their floor only.
#[test]
fn building_figures_draw_the_results_building_bands() {
    for key in ["detached_house_timber", "apartment_block_concrete", "office_on_piles"] {
        let r = with_building(synthetic(0.0), key);
        let b = r.building.as_ref().unwrap();
        let c = b.worst().unwrap();
        let g = r.ground.as_ref().unwrap();
        assert_eq!(b.free_field_db, g.total_db, "{key}");
        let fig = building_path_figure(&[&r], &PlotStyle::default());
        let series = |name: &str| fig.curves.iter().find(|k| k.series == name).unwrap_or_else(|| panic!("{key}: no {name}")).points.clone();
        let expect = |levels: &[f64]| g.band_hz.iter().copied().zip(levels.iter().copied()).collect::<Vec<_>>();
        assert_eq!(series("free field (ground surface)"), expect(&g.total_db), "{key}");
        assert_eq!(series("foundation"), expect(&c.foundation_db), "{key}");
        assert_eq!(series("floor"), expect(&c.floor_db), "{key}");
        // The step each transfer makes: floor − free field = foundation step + floor step.
        for k in 0..g.band_hz.len() {
            let step = c.floor_db[k] - g.total_db[k];
            assert!((step - (c.foundation_step_db[k] + c.floor_step_db[k])).abs() < 1e-9, "{key} band {k}: {step}");
        }
        assert!(fig.y.label.contains("dB re 1e-9 m/s"), "{}", fig.y.label);
        let csv = fig.csv();
        assert!(csv.lines().count() > g.band_hz.len(), "{csv}");
        let room = building_room_figure(&[&r], &PlotStyle::default());
        assert_eq!(room.curves[0].points, expect(&c.room_db), "{key}");
        let h = building_history_figure(&[&r], &PlotStyle::default());
        let floor = &b.floor_time_history.as_ref().unwrap();
        let drawn = &h.curves.iter().find(|k| k.series == "floor v(t)").unwrap().points;
        assert_eq!(drawn[0], (floor.t_s[0], floor.velocity_m_per_s[0] * 1e3));
        // A pin adds its floor curve only, in its own colour.
        let pin = with_building(synthetic(3.0), key);
        let two = building_path_figure(&[&r, &pin], &PlotStyle::default());
        assert_eq!(two.curves.len(), 4);
        assert_eq!(two.curves[3].scenario, 1);
        assert_eq!(two.curves[3].points, expect(&pin.building.as_ref().unwrap().worst().unwrap().floor_db));
    }
    // Without a building: nothing drawn, the message says why.
    let r = synthetic(0.0);
    assert!(!building_path_figure(&[&r], &PlotStyle::default()).has_data());
    assert!(!building_history_figure(&[&r], &PlotStyle::default()).has_data());
}

/// With a building the Assessment chart draws the floor's record (what the assessment reads),
/// labelled indoors, and the free field's beside it.
#[test]
fn the_assessment_chart_shows_the_floor_record_indoors() {
    let r = with_building(synthetic(0.0), "apartment_block_concrete");
    let fig = crate::plots::assessment::assessment_figure(&[&r], &PlotStyle::default());
    let floor = r.building.as_ref().and_then(|b| b.floor_time_history.as_ref()).unwrap();
    let ground = r.ground.as_ref().and_then(|g| g.time_history.as_ref()).unwrap();
    let by = |name: &str| fig.curves.iter().find(|c| c.series == name).unwrap_or_else(|| panic!("no {name}"));
    let (f, g) = (by("floor velocity v(t), indoors"), by("free-field velocity v(t)"));
    let at = |c: &crate::plots::Curve, h: &crate::ground::TimeHistory| c.points.iter().zip(h.velocity_m_per_s.iter().step_by(h.t_s.len().div_ceil(4000).max(1))).all(|(p, v)| p.1 == v * 1e3);
    assert!(at(f, floor) && at(g, ground));
    assert!(fig.title.contains("indoors"));
    // Without the building: the free field's record alone, as before.
    let free = crate::plots::assessment::assessment_figure(&[&synthetic(0.0)], &PlotStyle::default());
    assert!(free.curves.iter().any(|c| c.series == "velocity v(t)") && !free.curves.iter().any(|c| c.series.contains("indoors")));
}

/// The drawn time-history chart's x frame reads a pointer's pixel back as a time: the window's ends
/// at the plot's edges, linear between them, clamped outside; none for a band axis.
#[test]
fn the_time_history_frame_maps_pixels_to_times() {
    use super::assessment::{assessment_figure_in, history_windows};
    let r = synthetic(0.0);
    let (a, b) = history_windows(&r)[2].1;
    let fig = assessment_figure_in(&[&r], &PlotStyle::default(), Some((a, b)));
    let (w, h) = (960u32, 560u32);
    let mut out = String::new();
    let frame = {
        let root = SVGBackend::with_string(&mut out, (w, h)).into_drawing_area();
        draw_figure_framed(&root, &fig, &PlotStyle::default()).unwrap().expect("a linear time axis")
    };
    assert_eq!(frame.x, (a, b));
    // The y axis's labels sit left of the plot, the right margin is 16 px.
    assert!(frame.px.0 > 40.0 && frame.px.1 < w as f64 - 10.0 && frame.px.1 > frame.px.0 + 500.0, "{frame:?}");
    assert!((frame.plot_px.0 - frame.px.0).abs() <= 1.0 && (frame.plot_px.1 - frame.px.1).abs() <= 1.0, "{frame:?}");
    assert_eq!(frame.x_at(frame.px.0), a);
    assert!((frame.x_at(frame.px.1) - b).abs() < 1e-12 * b.abs().max(1.0));
    let mid = 0.5 * (frame.px.0 + frame.px.1);
    assert!((frame.x_at(mid) - 0.5 * (a + b)).abs() < 1e-9);
    assert_eq!(frame.x_at(-100.0), a);
    // A band axis has no linear frame.
    let mut out2 = String::new();
    let root = SVGBackend::with_string(&mut out2, (w, h)).into_drawing_area();
    assert_eq!(draw_figure_framed(&root, &ChartKind::GroundLevels.figure(&[&r], &PlotStyle::default()), &PlotStyle::default()).unwrap(), None);
}
