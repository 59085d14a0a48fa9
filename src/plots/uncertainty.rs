//! Figures of uncertainty studies: percentile bands of the ground levels and the ranking of the
//! inputs. They read what `crate::study::uncertainty` returns only.

use super::csv::{shortest, CsvTable};
use super::figure::{Axis, Curve, Figure, LineKind, Scale};
use crate::ground::GroundOutput;
use crate::study::uncertainty::{BandSpread, UncertaintyOutput};

fn curve(scenario: usize, series: &str, kind: LineKind, points: Vec<(f64, f64)>, markers: bool) -> Curve {
    Curve { scenario, series: series.into(), kind, points, markers, reference: false }
}

/// The per-band percentiles of one study (complete, or the runs so far) on a band figure's x.
#[derive(Debug, Clone, Copy)]
pub struct BandSet<'a> {
    /// Band centres in the figure's x unit: Hz, or m for wavelength bands.
    pub centres: &'a [f64],
    /// dB added to every level of `bands` to give it in the figure's reference.
    pub shift_db: f64,
    pub bands: &'a BandSpread,
    /// Per band, the runs in which the chain flagged it as unreliable (empty: none).
    pub flagged: &'a [usize],
    /// Runs that gave a level.
    pub runs: usize,
}

impl<'a> BandSet<'a> {
    /// Levels in their own reference.
    pub fn new(centres: &'a [f64], bands: &'a BandSpread, runs: usize) -> Self {
        BandSet { centres, shift_db: 0.0, bands, flagged: &[], runs }
    }

    /// Ground velocity levels re `level_reference_m_per_s` [m/s], drawn re 1e-9 m/s.
    pub fn ground(band_hz: &'a [f64], level_reference_m_per_s: f64, bands: &'a BandSpread, runs: usize) -> Self {
        BandSet { shift_db: to_iso(level_reference_m_per_s), ..BandSet::new(band_hz, bands, runs) }
    }

    /// The ground bands of a study's output.
    pub fn of(o: &'a UncertaintyOutput) -> Self {
        BandSet::ground(&o.band_hz, o.level_reference_m_per_s, &o.ground_bands, o.runs - o.failed)
    }

    /// The force bands of a study's output.
    pub fn force_of(o: &'a UncertaintyOutput) -> Self {
        BandSet::new(&o.force_band_hz, &o.force_bands, o.runs - o.failed)
    }

    /// The roughness bands of a study's output, with their flags.
    pub fn roughness_of(o: &'a UncertaintyOutput) -> Self {
        BandSet { flagged: &o.roughness_flagged_runs, ..BandSet::new(&o.roughness_band_m, &o.roughness_bands, o.runs - o.failed) }
    }
}

/// dB to add to a level re `reference` [m/s] to give it re 1e-9 m/s.
fn to_iso(reference: f64) -> f64 {
    if reference > 0.0 { 20.0 * (reference / 1e-9).log10() } else { 0.0 }
}

/// The total ground velocity level per band of each study (colour = study): P5–P95 shaded, P50
/// solid with markers, P5 and P95 dotted, in dB re 1e-9 m/s.
pub fn ground_band_figure(outs: &[&UncertaintyOutput], labels: &[String]) -> Figure {
    let sets: Vec<BandSet> = outs.iter().map(|o| BandSet::of(o)).collect();
    percentile_band_figure(&sets, labels, None)
}

/// [`ground_band_figure`] from band sets, with the deterministic run of the base scenario as a
/// grey reference line when given.
pub fn percentile_band_figure(sets: &[BandSet], labels: &[String], deterministic: Option<&GroundOutput>) -> Figure {
    let one_run = deterministic.map(|g| {
        let shift = to_iso(g.reference_m_per_s);
        g.band_hz.iter().zip(&g.total_db).map(|(&f, &l)| (f, l + shift)).collect::<Vec<_>>()
    });
    let quantity = Quantity {
        title: "Ground vibration: P5–P95 over the sampled inputs",
        x: Axis::new("One-third-octave band centre [Hz]", "band_centre_Hz", Scale::Bands, (0.9, 280.0)),
        y: Axis::new("Velocity level L_v [dB re 1e-9 m/s]", "level_dB_re_1e-9_m_per_s", Scale::Linear, (20.0, 100.0)),
    };
    band_figure(quantity, sets, labels, one_run.as_deref())
}

/// The dynamic contact force on the crossing rail per one-third-octave band of each study
/// (`crate::study::uncertainty::force_bands`), in dB re 1 N, drawn as [`ground_band_figure`];
/// `deterministic` is the base scenario's run, (centre [Hz], level) with NaN for no level.
pub fn force_band_figure(sets: &[BandSet], labels: &[String], deterministic: Option<&[(f64, f64)]>) -> Figure {
    let quantity = Quantity {
        title: "Crossing-rail force: P5–P95 over the sampled inputs",
        x: Axis::new("One-third-octave band centre [Hz]", "band_centre_Hz", Scale::Bands, (2.2, 280.0)),
        y: Axis::new("Dynamic force level L_F [dB re 1 N]", "force_level_dB_re_1_N", Scale::Linear, (0.0, 80.0)),
    };
    band_figure(quantity, sets, labels, deterministic)
}

/// The equivalent roughness per one-third-octave wavelength band of each study, long wavelengths
/// left, in dB re 1 µm, drawn as [`ground_band_figure`]; P50 markers where stage 2 flagged the
/// band in some runs. `deterministic`: the base scenario's run, (centre [m], level).
pub fn roughness_band_figure(sets: &[BandSet], labels: &[String], deterministic: Option<&[(f64, f64)]>) -> Figure {
    let quantity = Quantity {
        title: "Equivalent roughness: P5–P95 over the sampled inputs",
        x: Axis::new("Wavelength λ [m] (one-third-octave bands)", "wavelength_m", Scale::ReversedBands, (4.0, 0.08)),
        y: Axis::new("L_r [dB re 1 µm]", "roughness_dB_re_1um", Scale::Linear, (-10.0, 50.0)),
    };
    band_figure(quantity, sets, labels, deterministic)
}

/// What a percentile-band figure shows.
struct Quantity {
    title: &'static str,
    x: Axis,
    y: Axis,
}

/// Per study (colour): P5–P95 shaded, P50 solid with markers, P5 and P95 dotted; where some runs
/// flag a band, its P50 dotted instead of solid (as the roughness chart draws a flagged band); the
/// one deterministic run as a grey reference.
/// The y axis spans the bands' levels (at most 100 dB below the top, at least 20 dB).
fn band_figure(q: Quantity, sets: &[BandSet], labels: &[String], deterministic: Option<&[(f64, f64)]>) -> Figure {
    let mut curves = Vec::new();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, o) in sets.iter().enumerate() {
        let at = |v: &[Option<f64>], k: usize| v.get(k).copied().flatten().map_or(f64::NAN, |l| l + o.shift_db);
        let mut band = Vec::new();
        for (k, &x) in o.centres.iter().enumerate() {
            band.push((x, at(&o.bands.p5, k)));
            band.push((x, at(&o.bands.p95, k)));
        }
        // Levels far below the rest are floors (negligible parts), not the spread to frame.
        for p in band.iter().filter(|p| p.1.is_finite() && p.1 > -50.0) {
            lo = lo.min(p.1);
            hi = hi.max(p.1);
        }
        if o.centres.is_empty() {
            continue;
        }
        curves.push(curve(i, "P5–P95 (shaded)", LineKind::Band, band, false));
        let flagged = |k: usize| o.flagged.get(k).is_some_and(|&n| n > 0);
        for (name, kind, values, markers) in [("P95", LineKind::Dotted, &o.bands.p95, false), ("P50", LineKind::Solid, &o.bands.p50, true), ("P5", LineKind::Dotted, &o.bands.p5, false)] {
            let pts = o.centres.iter().enumerate().map(|(k, &x)| (x, if name == "P50" && flagged(k) { f64::NAN } else { at(values, k) })).collect();
            curves.push(curve(i, name, kind, pts, markers));
        }
        if (0..o.centres.len()).any(flagged) {
            // The flagged bands and their neighbours, so that the dotted part joins the solid line.
            let near = |k: usize| flagged(k) || flagged(k + 1) || (k > 0 && flagged(k - 1));
            let pts = o.centres.iter().enumerate().map(|(k, &x)| (x, if near(k) { at(&o.bands.p50, k) } else { f64::NAN })).collect();
            curves.push(curve(i, "P50, band flagged in some runs (unreliable)", LineKind::Dotted, pts, true));
        }
    }
    if let Some(pts) = deterministic {
        curves.push(Curve { scenario: 0, series: "base scenario, one run".into(), kind: LineKind::DashDot, points: pts.to_vec(), markers: false, reference: true });
    }
    let mut y = q.y;
    if lo.is_finite() && hi.is_finite() {
        let top = (hi / 10.0).ceil() * 10.0;
        y.fixed_range = Some((((lo / 10.0).floor() * 10.0).max(top - 100.0).min(top - 20.0), top + 2.0));
    }
    let runs: Vec<String> = sets.iter().map(|o| o.runs.to_string()).collect();
    Figure {
        title: q.title.into(),
        x: q.x,
        y,
        curves,
        empty_message: "No samples yet: run the uncertainty study.".into(),
        scenario_labels: labels.to_vec(),
        subtitle: (!sets.is_empty()).then(|| format!("P50 solid, P5–P95 shaded; runs {}", runs.join("/"))),
    }
}

/// The ranking of the inputs for the key number `output` (as named in the study's output, with
/// its name in words `output_label` and its unit for the Morris axis): Sobol first-order S_i and
/// total S_Ti as bars side by side, or Morris μ*, at the input's place in the study (1, 2, ...),
/// the axis naming each input by `input_label` (the field's label for its path).
pub fn sensitivity_figure(out: &UncertaintyOutput, output: &str, output_label: &str, unit: &str, input_label: &dyn Fn(&str) -> String) -> Figure {
    let sobol = out.sensitivity.method == "sobol";
    let mut curves = Vec::new();
    if let Some(r) = out.sensitivity.outputs.get(output) {
        let place = |name: &str| out.study.inputs.iter().position(|i| i.path == name).map_or(f64::NAN, |p| p as f64 + 1.0);
        let mut series: Vec<(usize, &str, Vec<(f64, f64)>)> = if sobol {
            vec![
                (0, "first-order S_i", r.inputs.iter().map(|x| (place(&x.input) - 0.19, x.first_order.unwrap_or(f64::NAN))).collect()),
                (0, "total S_Ti", r.inputs.iter().map(|x| (place(&x.input) + 0.19, x.total.unwrap_or(f64::NAN))).collect()),
            ]
        } else {
            vec![(0, "μ* (mean |elementary effect|)", r.inputs.iter().map(|x| (place(&x.input), x.mu_star.unwrap_or(f64::NAN))).collect())]
        };
        for (scenario, name, pts) in series.iter_mut() {
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            curves.push(curve(*scenario, name, LineKind::Bar, std::mem::take(pts), false));
        }
        // Each index's 95 % interval as a grey whisker over its bar: Sobol's bootstrap interval,
        // Morris' μ* ± 1.96 se(μ*). One curve per whisker under one legend name.
        let z = crate::study::uncertainty::Z95;
        for x in &r.inputs {
            let whiskers: Vec<(&str, f64, Option<[f64; 2]>)> = if sobol {
                vec![("95 % interval (bootstrap)", place(&x.input) - 0.19, x.first_order_ci), ("95 % interval (bootstrap)", place(&x.input) + 0.19, x.total_ci)]
            } else {
                let ci = x.mu_star.zip(x.mu_star_se).map(|(m, se)| [m - z * se, m + z * se]);
                vec![("μ* ± 1.96 se(μ*)", place(&x.input), ci)]
            };
            for (name, at, ci) in whiskers {
                if let Some([lo, hi]) = ci.filter(|c| c.iter().all(|v| v.is_finite())) {
                    curves.push(Curve { reference: true, ..curve(0, name, LineKind::Solid, vec![(at, lo), (at, hi)], false) });
                }
            }
        }
    }
    let k = out.study.inputs.len().max(1) as f64;
    let names: Vec<String> = out.study.inputs.iter().map(|x| input_label(&x.path)).collect();
    let y = if sobol {
        Axis { fixed_range: Some((0.0, 1.05)), series_colours: true, ..Axis::new("Sobol index [-] (share of the variance)", "sobol_index", Scale::Linear, (0.0, 1.0)) }
    } else {
        let mut a = Axis::new(format!("Morris μ* [{unit} per unit of probability]"), format!("morris_mu_star [{unit}]"), Scale::Linear, (0.0, 1.0));
        // (Whiskers included: the axis holds the intervals too.)
        let top = curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)).filter(|v| v.is_finite()).fold(0.0, f64::max);
        a.fixed_range = Some((0.0, if top > 0.0 { top * 1.1 } else { 1.0 }));
        a
    };
    Figure {
        title: format!("What moves the {}", output_label.to_lowercase()),
        x: Axis { fixed_range: Some((0.5, k + 0.5)), categories: names, ..Axis::new("Input (its place in the study: 1, 2, …) [-]", "input_number", Scale::Linear, (0.5, k + 0.5)) },
        y,
        curves,
        empty_message: match out.sensitivity.note.as_deref() {
            Some(n) => format!("No ranking: {n}"),
            None if out.sensitivity.method == "none" => "No ranking: a plain Latin hypercube gives percentiles only (method auto with a larger budget, sobol or morris rank the inputs).".into(),
            None => "No ranking for this output.".into(),
        },
        // One scenario: the legend names each index once, in its own colour.
        scenario_labels: vec!["study".into()],
        subtitle: Some(method_words(&out.sensitivity.method).to_string()),
    }
}

/// A study method in words (the output's `sensitivity.method`: sobol, morris, none, or the
/// study's lhs, auto).
pub fn method_words(method: &str) -> &str {
    match method {
        "sobol" => "Sobol indices (share of the variance)",
        "morris" => "Morris screening (elementary effects)",
        "lhs" => "Latin hypercube (percentiles only)",
        "none" => "no ranking (Latin hypercube)",
        "auto" => "automatic (by the number of runs)",
        m => m,
    }
}

/// The assessment metrics of one or more studies as CSV, at full precision with the standard
/// errors: study, key, symbol, unit, P5, its SE, P50, its SE, P95, its SE, mean, its SE, runs.
pub fn metrics_csv(studies: &[(&str, &UncertaintyOutput)]) -> String {
    let mut t = CsvTable::new(["study", "metric", "symbol", "unit", "p5", "p5_se", "p50", "p50_se", "p95", "p95_se", "mean", "mean_se", "runs"]);
    let f = |x: Option<f64>| x.map_or(String::new(), shortest);
    for (label, o) in studies {
        for m in &o.metrics {
            let sp = &m.spread;
            t.row([label.to_string(), m.key.clone(), m.symbol.clone(), m.unit.clone(), f(sp.p5), f(sp.p5_se), f(sp.p50), f(sp.p50_se), f(sp.p95), f(sp.p95_se), f(sp.mean), f(sp.mean_se), sp.count.to_string()]);
        }
    }
    t.finish()
}

/// Each criterion's probability of not being met, as CSV: study, standard, the checks made (with
/// their run counts), runs, runs not met, P(not met), its SE, the Wilson 95 % interval [-] and
/// the runs it counts as independent.
pub fn criteria_csv(studies: &[(&str, &UncertaintyOutput)]) -> String {
    let mut t = CsvTable::new(["study", "standard", "checks", "runs", "not_met", "p_not_met", "p_not_met_se", "ci95_low", "ci95_high", "independent_runs"]);
    let f = |x: Option<f64>| x.map_or(String::new(), shortest);
    for (label, o) in studies {
        for c in &o.criteria {
            let checks: Vec<String> = c.checks.iter().map(|(k, n)| format!("{k} ({n})")).collect();
            let [lo, hi] = c.interval_95.map_or([None, None], |[a, b]| [Some(a), Some(b)]);
            t.row([label.to_string(), c.standard.clone(), checks.join("; "), c.runs.to_string(), c.not_met.to_string(), f(c.p_not_met), f(c.p_not_met_se), f(lo), f(hi), shortest(c.independent_runs)]);
        }
    }
    t.finish()
}

/// The ranking of the inputs for one output as CSV, with the intervals and flags: input, S_i and
/// its 95 % interval, S_Ti and its interval [-], μ*, se(μ*), σ [output unit per unit of
/// probability], σ/μ* [-], flags.
pub fn ranking_csv(o: &UncertaintyOutput, output: &str) -> String {
    let mut t = CsvTable::new(["output", "input", "s_i", "s_i_ci95_low", "s_i_ci95_high", "s_ti", "s_ti_ci95_low", "s_ti_ci95_high", "mu_star", "mu_star_se", "sigma", "sigma_over_mu_star", "flags"]);
    let f = |x: Option<f64>| x.map_or(String::new(), shortest);
    let ci = |c: Option<[f64; 2]>| c.map_or([String::new(), String::new()], |[a, b]| [shortest(a), shortest(b)]);
    for x in o.sensitivity.outputs.get(output).map_or(&[][..], |r| &r.inputs[..]) {
        let ([a, b], [c, d]) = (ci(x.first_order_ci), ci(x.total_ci));
        t.row([output.to_string(), x.input.clone(), f(x.first_order), a, b, f(x.total), c, d, f(x.mu_star), f(x.mu_star_se), f(x.sigma), f(x.sigma_over_mu_star()), x.flags.join("; ")]);
    }
    t.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;
    use crate::study::sensitivity::Method;
    use crate::study::uncertainty::{summarise, Input, Sample, Study};
    use std::collections::BTreeMap;

    /// A study output from synthetic runs: band level = 60 + 10 u0 + u1 dB at both bands,
    /// overall level the same, on a Sobol design (k = 2, budget 64).
    fn output() -> UncertaintyOutput {
        let study = Study { inputs: vec![Input::parse("a=uniform:0:1").unwrap(), Input::parse("b=uniform:0:1").unwrap()], samples: 64, seed: 3, method: Method::Sobol };
        let design = study.design().unwrap();
        let samples = design
            .points
            .iter()
            .enumerate()
            .map(|(i, u)| {
                let l = 60.0 + 10.0 * u[0] + u[1];
                Sample {
                    index: i,
                    inputs: BTreeMap::new(),
                    key: Some(crate::results::KeyNumbers { overall_level_db: Some(l), ..Default::default() }),
                    band_hz: vec![10.0, 12.5],
                    band_db: vec![Some(l), Some(l - 5.0)],
                    level_reference_m_per_s: 1e-9,
                    force_band_hz: vec![10.0, 12.5, 16.0],
                    force_band_db: vec![Some(l + 20.0), Some(l + 25.0), None],
                    roughness_band_m: vec![1.0, 0.8],
                    roughness_band_db: vec![Some(l - 50.0), Some(l - 52.0)],
                    roughness_flagged: if i % 2 == 0 { vec![1] } else { vec![] },
                    metrics: [("fta_lv_max_vdb".to_string(), Some(l + 10.0))].into_iter().collect(),
                    criteria: vec![crate::study::uncertainty::Verdict { standard: "FTA 2018".into(), check: "L_V, frequent".into(), met: l + 10.0 <= 75.0 }],
                    ..Sample::default()
                }
            })
            .collect();
        summarise(&Scenario::default(), &study, samples).unwrap()
    }

    /// The metrics, criteria and ranking tables export every value at full precision (read back
    /// by the csv crate equal to the output's numbers), with the standard errors and intervals.
    #[test]
    fn the_metric_criterion_and_ranking_tables_export_full_precision() {
        let o = output();
        let read = |text: String| ::csv::Reader::from_reader(text.as_bytes()).records().map(|r| r.unwrap()).collect::<Vec<_>>();
        let m = read(metrics_csv(&[("a", &o)]));
        assert_eq!(m.len(), 1);
        let sp = &o.metrics[0].spread;
        assert_eq!((&m[0][1], &m[0][2], &m[0][3]), ("fta_lv_max_vdb", "L_V", "VdB re 1 µin/s"));
        assert_eq!(m[0][4].parse::<f64>().unwrap(), sp.p5.unwrap());
        assert_eq!(m[0][9].parse::<f64>().unwrap(), sp.p95_se.unwrap());
        assert_eq!(m[0][12].parse::<usize>().unwrap(), o.runs);
        let c = read(criteria_csv(&[("a", &o), ("b", &o)]));
        assert_eq!(c.len(), 2);
        let e = &o.criteria[0];
        assert!(e.not_met > 0 && e.not_met < e.runs, "{e:?}");
        assert_eq!(c[0][5].parse::<f64>().unwrap(), e.p_not_met.unwrap());
        assert_eq!([&c[0][7], &c[0][8]].map(|v| v.parse::<f64>().unwrap()), e.interval_95.unwrap());
        assert_eq!(&c[1][0], "b");
        let r = read(ranking_csv(&o, "fta_lv_max_vdb"));
        assert_eq!(r.len(), 2);
        let x = &o.sensitivity.outputs["fta_lv_max_vdb"].inputs[0];
        assert_eq!(r[0][3].parse::<f64>().unwrap(), x.first_order_ci.unwrap()[0]);
        assert!(r[0][12].contains("budget below the rule"), "16 base rows < 32: {:?}", &r[0][12]);
        assert_eq!(read(ranking_csv(&o, "nothing")).len(), 0);
    }

    #[test]
    fn the_band_figure_shades_p5_to_p95_and_exports_the_edges_not_the_shade() {
        let o = output();
        let fig = ground_band_figure(&[&o], &["study".into()]);
        let band = fig.curves.iter().find(|c| c.kind == LineKind::Band).unwrap();
        assert_eq!(band.points.len(), 4, "a (low, high) pair per band");
        assert_eq!(band.points[0], (10.0, o.ground_bands.p5[0].unwrap()));
        assert_eq!(band.points[1], (10.0, o.ground_bands.p95[0].unwrap()));
        let csv = fig.csv();
        assert!(!csv.contains("shaded"), "{csv}");
        assert_eq!(csv.lines().filter(|l| l.contains(",P50,")).count(), 2);
        assert!(fig.table(24).rows.iter().all(|r| r[1] != "P5–P95 (shaded)"));
        // The shade is drawn (a filled polygon in the SVG) and named in the legend.
        let svg = crate::plots::figure_to_svg(&fig, &crate::plots::PlotStyle::default(), 800, 480).unwrap();
        assert!(svg.contains("<polygon") && svg.contains("P5–P95 (shaded)"), "no shade");
        // Levels re 5e-8 m/s are drawn re 1e-9 m/s.
        let mut din = output();
        din.level_reference_m_per_s = 5e-8;
        let p50 = ground_band_figure(&[&din], &[]).curves.iter().find(|c| c.series == "P50").unwrap().points[0].1;
        assert!((p50 - (o.ground_bands.p50[0].unwrap() + 20.0 * 50f64.log10())).abs() < 1e-9);
        assert!(!ground_band_figure(&[], &[]).has_data());
    }

    /// The force and roughness figures: the same drawing as the ground's, in their own units and
    /// x (wavelength reversed), the flagged roughness band marked, every percentile in the CSV.
    #[test]
    fn the_force_and_roughness_figures_draw_the_study_bands_in_their_units() {
        let o = output();
        let force = force_band_figure(&[BandSet::force_of(&o)], &["study".into()], Some(&[(10.0, 1.0), (12.5, f64::NAN)]));
        assert!(force.y.label.contains("dB re 1 N") && force.x.label.contains("[Hz]"));
        let band = force.curves.iter().find(|c| c.kind == LineKind::Band).unwrap();
        assert_eq!(band.points[2..4], [(12.5, o.force_bands.p5[1].unwrap()), (12.5, o.force_bands.p95[1].unwrap())]);
        assert!(band.points[4].1.is_nan() && band.points[5].1.is_nan(), "no level in the 16 Hz band");
        assert!(force.curves.iter().any(|c| c.reference && c.series == "base scenario, one run"));
        let csv = force.csv();
        assert!(csv.starts_with("scenario,series,band_nominal,band_centre_Hz,force_level_dB_re_1_N\n"), "{csv}");
        for p in ["P5", "P50", "P95"] {
            assert_eq!(csv.lines().filter(|l| l.starts_with(&format!("study,{p},"))).count(), 3, "{p}: {csv}");
        }
        let rough = roughness_band_figure(&[BandSet::roughness_of(&o)], &["study".into()], None);
        assert_eq!(rough.x.scale, Scale::ReversedBands);
        assert!(rough.y.label.contains("dB re 1 µm"));
        assert_eq!(o.roughness_flagged_runs, [0, 32]);
        // The flagged band's P50 leaves the solid line for the dotted one, which joins its neighbour.
        let flagged = rough.curves.iter().find(|c| c.series.contains("flagged")).unwrap();
        assert_eq!(flagged.points.iter().map(|p| p.1).collect::<Vec<_>>(), [o.roughness_bands.p50[0].unwrap(), o.roughness_bands.p50[1].unwrap()]);
        let p50 = rough.curves.iter().find(|c| c.series == "P50").unwrap();
        assert!(p50.points[0].1 == o.roughness_bands.p50[0].unwrap() && p50.points[1].1.is_nan());
        let svg = crate::plots::figure_to_svg(&rough, &crate::plots::PlotStyle::default(), 800, 480).unwrap();
        assert!(svg.contains("<polygon") && svg.contains("flagged"));
        assert!(!force_band_figure(&[], &[], None).has_data() && !roughness_band_figure(&[], &[], None).has_data());
    }

    /// y = 60 + 10 u0 + u1 ranks a far above b; the bars carry exactly the indices the output
    /// holds (their accuracy is the estimator's, checked on the Ishigami function), at the
    /// inputs' places.
    #[test]
    fn the_sensitivity_figure_draws_the_indices_as_bars() {
        let o = output();
        assert_eq!(o.sensitivity.method, "sobol");
        let fig = sensitivity_figure(&o, "overall_level_db", "Overall ground level", "dB", &|p| format!("input {p}"));
        // Inputs by name on the axis, the method in words, the title with the output's name.
        assert_eq!(fig.x.categories, ["input a", "input b"]);
        // The CSV names each bar's and whisker's input as the axis does.
        let csv = fig.csv();
        assert!(csv.lines().next().is_some_and(|h| h.contains(",category,")), "{csv}");
        assert!(csv.lines().skip(1).all(|l| l.contains(",input a,") || l.contains(",input b,")), "{csv}");
        assert_eq!((fig.title.as_str(), fig.subtitle.as_deref()), ("What moves the overall ground level", Some("Sobol indices (share of the variance)")));
        assert!(fig.curves[..2].iter().all(|c| c.kind == LineKind::Bar));
        // Then one whisker per index that has an interval, from its lower to its upper end.
        let ranked = &o.sensitivity.outputs["overall_level_db"].inputs;
        let intervals: Vec<[f64; 2]> = ranked.iter().flat_map(|r| [r.first_order_ci, r.total_ci]).flatten().collect();
        assert!(!intervals.is_empty());
        assert_eq!(fig.curves.len(), 2 + intervals.len());
        for (w, ci) in fig.curves[2..].iter().zip(&intervals) {
            assert!(w.reference && w.series == "95 % interval (bootstrap)");
            assert_eq!((w.points[0].1, w.points[1].1), (ci[0], ci[1]));
            assert_eq!(w.points[0].0, w.points[1].0);
        }
        let total = &fig.curves[1].points;
        assert!((total[0].0 - 1.19).abs() < 1e-12 && (total[1].0 - 2.19).abs() < 1e-12);
        let held = |p: &str| ranked.iter().find(|r| r.input == p).and_then(|r| r.total).unwrap();
        assert_eq!((total[0].1, total[1].1), (held("a"), held("b")));
        assert!(total[0].1 > 10.0 * total[1].1, "{total:?}");
        assert!(fig.csv().contains("sobol_index"));
        let svg = crate::plots::figure_to_svg(&fig, &crate::plots::PlotStyle::default(), 800, 480).unwrap();
        assert!(svg.contains("<rect") && svg.contains("total S_Ti") && svg.contains("input a") && svg.contains("input b"));
        // Each index once in the legend (no scenario swatches beside the series).
        assert_eq!(svg.matches("total S_Ti").count(), 1, "legend repeats");
        assert!(!sensitivity_figure(&o, "peak_force_n", "Peak contact force", "N", &|p| p.to_string()).has_data());
    }
}
