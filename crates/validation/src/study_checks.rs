//! Checks of the uncertainty studies (`crate::study`): the sensitivity estimators on the Ishigami
//! function, percentiles against closed forms and their convergence, the zero-width study against
//! the deterministic chain, and the seed's Fig. 4 comparisons as P5–P95 bands.

use super::{dots, figure, line, reference_line, sig, Check, Context, Needs, Outcome, Stage};
use crate::chain::Chain;
use crate::plots::{Axis, LineKind, Scale};
use crate::study::sampling::{normal_quantile, Distribution, Drawn};
use crate::study::sensitivity::{ishigami_indices, ishigami_outputs, Design, Method};
use crate::study::uncertainty::{self as unc, Input, Spread, Study, UncertaintyOutput};

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "uncertainty-ishigami-sobol",
        stage: Stage::Uncertainty,
        title: "Sobol indices by Saltelli's scheme on the Ishigami function",
        reference: "closed form (Sobol' & Levitan 1999; Saltelli et al. 2010 §4), a = 7, b = 0.1: S = 0.314, 0.442, 0; S_T = 0.558, 0.442, 0.244",
        tolerance: "every S_i and S_Ti within 0.03 (N = 8192 base rows, 40 960 evaluations; the estimators' standard error there is ≈ 0.01)",
        needs: Needs::Nothing,
        run: ishigami,
    },
    Check {
        id: "uncertainty-linear-percentiles",
        stage: Stage::Uncertainty,
        title: "P5, P50, P95 of a linear stand-in against the normal closed form",
        reference: "y = 2 x1 + 3 x2, x1 ~ N(1, 0.5), x2 ~ N(0, 0.2): y ~ N(2, 1.166), P5/P95 = 2 ∓ 1.645 σ (lognormal too: median · factor^±1.645)",
        tolerance: "each within the standard error of a P95 from N independent draws, σ √(p(1 − p)/N)/φ(z), at N = 2000 Latin-hypercube runs",
        needs: Needs::Nothing,
        run: linear_percentiles,
    },
    Check {
        id: "uncertainty-percentile-convergence",
        stage: Stage::Uncertainty,
        title: "Convergence of the percentiles with the number of runs",
        reference: "the closed form of the linear stand-in above, at N = 10 … 5000 runs",
        tolerance: "every estimate of P5, P50, P95 within 3 standard errors σ √(p(1 − p)/N)/φ(z) of the closed form at every N (the band narrows as 1/√N)",
        needs: Needs::Nothing,
        run: convergence,
    },
    Check {
        id: "uncertainty-zero-width",
        stage: Stage::Uncertainty,
        title: "A zero-width study reproduces the deterministic run",
        reference: "the chain on the reference preset, computed without the study",
        tolerance: "bit for bit: key numbers and every band level (ground, crossing-rail force, equivalent roughness), P5 = P50 = P95 (speed uniform:v:v, top-layer c_s normal:c:0, lateral offset choice:0; a fresh chain)",
        needs: Needs::Nothing,
        run: zero_width,
    },
    Check {
        id: "uncertainty-two-speeds",
        stage: Stage::Uncertainty,
        title: "Percentiles of a known case: the speed drawn from two values",
        reference: "the chain on the reference preset at 80 and 100 km/h, computed without the study; speed choice of the two, Latin hypercube of 4 runs (each value twice)",
        tolerance: "per band of the crossing-rail force, the equivalent roughness and the ground: P5 and P95 bit for bit the lower and the higher of the two runs, P50 their midpoint within 2 units in the last place (type-7 percentiles of {a, a, b, b}: a + (b − a)/2 against (a + b)/2); a wavelength band only one speed has: that run's level",
        needs: Needs::Nothing,
        run: two_speeds,
    },
    Check {
        id: "uncertainty-fig4-bands",
        stage: Stage::Uncertainty,
        title: "Seed Fig. 4 as distributions: speed, wear and crossing type under geometric uncertainty",
        reference: "seed §5 trends (checks trend-*-ground) with the wheelset's lateral offset uniform ±5 mm and the nose-tip lowering ±1 mm about each preset (12 runs each)",
        tolerance: "160 km/h: P5 above the reference's P95 in every band ≤ 4 Hz (the quasi-static part, which the geometry does not touch); P5 ≤ P50 ≤ P95 in every band; no failed run",
        needs: Needs::Nothing,
        run: fig4_bands,
    },
    Check {
        id: "uncertainty-exceedance-probability",
        stage: Stage::Uncertainty,
        title: "The probability that a criterion is not met, and its Wilson interval",
        reference: "a criterion x ≤ 1 with x ~ N(0, 1): P(not met) = 1 − Φ(1) = 0.158655 exactly; the Wilson interval against Newcombe (1998) Table I, 81/263 → 0.2553–0.3662",
        tolerance: "Latin hypercube of 400: |p̂ − P| ≤ 1/400 (one stratum); Sobol and Morris (800 runs): within 3 standard errors, and P inside every 95 % interval; Newcombe's interval to its 4 decimals",
        needs: Needs::Nothing,
        run: exceedance,
    },
    Check {
        id: "uncertainty-sobol-intervals",
        stage: Stage::Uncertainty,
        title: "Bootstrap 95 % intervals of the Sobol indices hold the closed form",
        reference: "Ishigami closed form (as above), 40 seeds × 6 indices at N = 256 base rows; intervals by 300 bootstrap resamples of the base rows",
        tolerance: "coverage of the 240 intervals between 0.88 and 0.99 (nominal 0.95; binomial SD ±0.014)",
        needs: Needs::Nothing,
        run: sobol_intervals,
    },
];

fn exceedance(_: &Context) -> Result<Outcome, String> {
    let exact = 0.5 * libm::erfc(1.0 / std::f64::consts::SQRT_2);
    let mut pass = true;
    let mut details = vec![];
    for (method, samples) in [(Method::Lhs, 400), (Method::Sobol, 800), (Method::Morris, 800)] {
        let out = unc::normal_threshold_study(method, samples, 1.0)?;
        let c = out.criteria.first().ok_or("no criterion")?;
        let (p, se, [lo, hi]) = (c.p_not_met.ok_or("no p")?, c.p_not_met_se.ok_or("no se")?, c.interval_95.ok_or("no interval")?);
        let tol = if method == Method::Lhs { 1.0 / 400.0 + 1e-12 } else { 3.0 * se };
        pass &= (p - exact).abs() <= tol && lo < exact && exact < hi;
        details.push(format!("{}: {} runs, p̂ = {} (exact {}), 95 % interval {}–{} over {} independent runs", crate::study::sensitivity::name(method), c.runs, sig(p, 4), sig(exact, 6), sig(lo, 3), sig(hi, 3), sig(c.independent_runs, 3)));
    }
    let [a, b] = unc::wilson_interval(81.0, 263.0, unc::Z95).ok_or("no interval")?;
    pass &= format!("{a:.4}–{b:.4}") == "0.2553–0.3662";
    details.push(format!("Wilson 81/263: {a:.4}–{b:.4} (Newcombe 0.2553–0.3662)"));
    let mut o = Outcome::new(details[0].clone(), pass);
    for d in details {
        o = o.detail(d);
    }
    Ok(o)
}

fn sobol_intervals(_: &Context) -> Result<Outcome, String> {
    let (s, st) = ishigami_indices(7.0, 0.1);
    let (mut held, mut all) = (0, 0);
    for seed in 0..40 {
        let d = Design::new(Method::Sobol, 256 * 5, 3, seed)?;
        let idx = d.analyse(&ishigami_outputs(&d, 7.0, 0.1)).ok_or("no Sobol design")??;
        for (i, x) in idx.iter().enumerate() {
            for (ci, truth) in [(x.first_order_ci, s[i]), (x.total_ci, st[i])] {
                let [a, b] = ci.ok_or("no interval")?;
                all += 1;
                held += usize::from(a <= truth && truth <= b);
            }
        }
    }
    let coverage = held as f64 / all as f64;
    Ok(Outcome::new(format!("{held} of {all} intervals hold the closed form (coverage {})", sig(coverage, 3)), (0.88..=0.99).contains(&coverage)))
}

fn ishigami(_: &Context) -> Result<Outcome, String> {
    let d = Design::new(Method::Sobol, 8192 * 5, 3, 1)?;
    let y = ishigami_outputs(&d, 7.0, 0.1);
    let idx = d.analyse(&y).ok_or("no Sobol design")??;
    let (s, st) = ishigami_indices(7.0, 0.1);
    let mut worst: f64 = 0.0;
    let mut details = Vec::new();
    let mut est = Vec::new();
    for i in 0..3 {
        let (a, b) = (idx[i].first_order.ok_or("no S")?, idx[i].total.ok_or("no ST")?);
        worst = worst.max((a - s[i]).abs()).max((b - st[i]).abs());
        details.push(format!("x{}: S = {} (closed form {}), S_T = {} (closed form {})", i + 1, sig(a, 3), sig(s[i], 3), sig(b, 3), sig(st[i], 3)));
        est.push((i as f64 + 1.0, a, b));
    }
    let fig = figure(
        "Ishigami function: Sobol indices, estimated (markers) and closed form (lines)",
        Axis::new("Input x_i [-]", "input", Scale::Linear, (0.5, 3.5)),
        Axis { fixed_range: Some((-0.05, 0.7)), ..Axis::new("Sobol index [-]", "index", Scale::Linear, (0.0, 0.7)) },
        vec![
            dots(0, "first order S (Saltelli 2010)", &est.iter().map(|e| (e.0, e.1)).collect::<Vec<_>>()),
            dots(1, "total S_T (Jansen)", &est.iter().map(|e| (e.0, e.2)).collect::<Vec<_>>()),
            line(0, "first order S, closed form", LineKind::Dashed, (0..3).map(|i| (i as f64 + 1.0, s[i])).collect()),
            line(1, "total S_T, closed form", LineKind::Dotted, (0..3).map(|i| (i as f64 + 1.0, st[i])).collect()),
        ],
        &["first order", "total"],
    );
    let mut o = Outcome::new(format!("largest error {}", sig(worst, 2)), worst < 0.03).figure(fig);
    for d in details {
        o = o.detail(d);
    }
    Ok(o)
}

/// σ √(p(1 − p)/N) / φ(z_p) at p = 0.95 for an output of standard deviation σ.
fn p95_standard_error(sd: f64, n: usize) -> f64 {
    let z = normal_quantile(0.95);
    sd * (0.95 * 0.05 / n as f64).sqrt() / ((-z * z / 2.0).exp() / (2.0 * std::f64::consts::PI).sqrt())
}

/// The linear stand-in's spread over an N-run Latin hypercube, and its closed form (μ, σ).
fn linear_stand_in(n: usize, seed: u64) -> Result<(Spread, f64, f64), String> {
    let inputs = [Distribution::Normal { mean: 1.0, sd: 0.5 }, Distribution::Normal { mean: 0.0, sd: 0.2 }];
    let d = Design::new(Method::Lhs, n, 2, seed)?;
    let num = |i: usize, p: f64| match inputs[i].quantile(p) {
        Drawn::Number(v) => v,
        Drawn::Text(_) => f64::NAN,
    };
    let sp = Spread::of(d.points.iter().map(|u| 2.0 * num(0, u[0]) + 3.0 * num(1, u[1])));
    Ok((sp, 2.0, (1.0f64 + 0.36).sqrt()))
}

fn linear_percentiles(_: &Context) -> Result<Outcome, String> {
    let n = 2000;
    let (sp, mu, sd) = linear_stand_in(n, 11)?;
    let z = normal_quantile(0.95);
    let tol = p95_standard_error(sd, n);
    let pairs = [("P5", sp.p5, mu - z * sd), ("P50", sp.p50, mu), ("P95", sp.p95, mu + z * sd), ("mean", sp.mean, mu)];
    let mut worst: f64 = 0.0;
    let mut o = Outcome::default();
    for (name, got, want) in pairs {
        let got = got.ok_or("no percentile")?;
        worst = worst.max((got - want).abs());
        o = o.detail(format!("{name}: {} (closed form {})", sig(got, 5), sig(want, 5)));
    }
    // A lognormal input alone: its P5/P95 are median · factor^∓1.645.
    let ln = Distribution::Lognormal { median: 3.0, factor: 1.5 };
    let d = Design::new(Method::Lhs, n, 1, 12)?;
    let lsp = Spread::of(d.points.iter().map(|u| match ln.quantile(u[0]) {
        Drawn::Number(v) => v,
        Drawn::Text(_) => f64::NAN,
    }));
    let (l5, l95) = (3.0 * 1.5f64.powf(-z), 3.0 * 1.5f64.powf(z));
    // Its standard error at P95: x95 · ln(factor) · √(p(1 − p)/N)/φ(z) (delta method).
    let ltol = p95_standard_error(l95 * 1.5f64.ln(), n);
    let lerr = (lsp.p5.ok_or("no P5")? - l5).abs().max((lsp.p95.ok_or("no P95")? - l95).abs());
    o = o.detail(format!("lognormal(3, 1.5): P5 {} (closed form {}), P95 {} (closed form {}), tolerance {}", sig(lsp.p5.unwrap_or(f64::NAN), 4), sig(l5, 4), sig(lsp.p95.unwrap_or(f64::NAN), 4), sig(l95, 4), sig(ltol, 2)));
    o.value = format!("largest error {} (tolerance {}); lognormal {}", sig(worst, 2), sig(tol, 2), sig(lerr, 2));
    o.pass = worst < tol && lerr < ltol;
    Ok(o)
}

fn convergence(_: &Context) -> Result<Outcome, String> {
    let ns = [10usize, 20, 50, 100, 200, 500, 1000, 2000, 5000];
    let z = normal_quantile(0.95);
    let mut curves: [Vec<(f64, f64)>; 3] = Default::default();
    let mut errors = Vec::new();
    let mut within = true;
    let (mut mu, mut sd) = (0.0, 1.0);
    for &n in &ns {
        let (sp, m, s) = linear_stand_in(n, 1000 + n as u64)?;
        (mu, sd) = (m, s);
        let se = p95_standard_error(s, n);
        let mut worst: f64 = 0.0;
        for (k, (got, want)) in [(sp.p5, m - z * s), (sp.p50, m), (sp.p95, m + z * s)].into_iter().enumerate() {
            let got = got.ok_or("no percentile")?;
            curves[k].push((n as f64, got));
            worst = worst.max((got - want).abs());
        }
        within &= worst <= 3.0 * se;
        errors.push((n, worst, se));
    }
    let first = errors.first().map_or(f64::NAN, |e| e.1);
    let last = errors.last().map_or(f64::NAN, |e| e.1);
    let x = (8.0, 6000.0);
    let fig = figure(
        "Percentiles of the linear stand-in against the number of runs (Latin hypercube)",
        Axis::new("Runs N [-]", "runs", Scale::Log, x),
        Axis::new("Output y [-]", "y", Scale::Linear, (-1.0, 5.0)),
        vec![
            line(0, "P95 estimate", LineKind::Solid, curves[2].clone()),
            line(1, "P50 estimate", LineKind::Solid, curves[1].clone()),
            line(2, "P5 estimate", LineKind::Solid, curves[0].clone()),
            reference_line("closed form", LineKind::Dashed, vec![(x.0, mu + z * sd), (x.1, mu + z * sd), (f64::NAN, f64::NAN), (x.0, mu), (x.1, mu), (f64::NAN, f64::NAN), (x.0, mu - z * sd), (x.1, mu - z * sd)]),
        ],
        &["P95", "P50", "P5"],
    );
    let mut o = Outcome::new(format!("largest error {} at N = 10, {} at N = 5000", sig(first, 2), sig(last, 2)), within).figure(fig);
    for (n, e, se) in errors {
        o = o.detail(format!("N = {n}: largest error {} (standard error {})", sig(e, 2), sig(se, 2)));
    }
    Ok(o)
}

/// Every run of `study` on `base`, in order, through one fresh chain (after the study's checks).
fn run_fresh(base: &crate::scenario::Scenario, study: &Study) -> Result<Vec<unc::Sample>, String> {
    let problems = study.check(base);
    if !problems.is_empty() {
        return Err(problems.join("; "));
    }
    let design = study.design()?;
    let mut chain = Chain::default();
    Ok((0..design.runs()).map(|i| unc::run_sample(&mut chain, base, study, &design, i)).collect())
}

fn zero_width(ctx: &Context) -> Result<Outcome, String> {
    let det = ctx.preset("reference")?;
    let base = det.scenario.clone();
    let study = Study {
        inputs: vec![
            Input::parse(&format!("speed=uniform:{0:?}:{0:?}", base.speed))?,
            Input::parse(&format!("soil[0].shear_wave_speed=normal:{:?}:0", base.soil[0].shear_wave_speed))?,
            Input::parse("wheel.lateral_offset=choice:0")?,
        ],
        samples: 2,
        seed: 1,
        method: Method::Lhs,
    };
    let samples = run_fresh(&base, &study)?;
    let g = det.ground.as_ref().ok_or("no ground output")?;
    let bits = |v: &mut dyn Iterator<Item = Option<f64>>| v.map(|l| l.map(f64::to_bits)).collect::<Vec<_>>();
    let want = bits(&mut g.total_db.iter().map(|l| l.is_finite().then_some(*l)));
    let key = det.key_numbers();
    let (force_hz, force) = unc::force_bands(&det);
    let (rough_m, rough, _) = unc::roughness_bands(&det);
    let (force, rough) = (bits(&mut force.into_iter()), bits(&mut rough.into_iter()));
    let mut same = !force.is_empty() && !rough.is_empty();
    for s in &samples {
        same &= s.key.as_ref() == Some(&key) && bits(&mut s.band_db.iter().copied()) == want;
        same &= bits(&mut s.force_band_db.iter().copied()) == force && bits(&mut s.roughness_band_db.iter().copied()) == rough;
    }
    let out = unc::summarise(&base, &study, samples)?;
    let sp = &out.key_numbers["overall_level_db"];
    let flat = out.ground_bands.p5 == out.ground_bands.p95 && sp.p5 == sp.p95 && sp.p5 == key.overall_level_db;
    let flat_bands = [(&out.force_bands, &force), (&out.roughness_bands, &rough)]
        .iter()
        .all(|(b, want)| [&b.p5, &b.p50, &b.p95].iter().all(|p| bits(&mut p.iter().copied()) == **want));
    let flat = flat && flat_bands && out.force_band_hz == force_hz && out.roughness_band_m == rough_m;
    Ok(Outcome::new(
        if same && flat { "identical (key numbers, every ground, force and roughness band, P5 = P50 = P95)".to_string() } else { "differs".to_string() },
        same && flat,
    )
    .detail(format!("overall level {} dB in both", sig(key.overall_level_db.unwrap_or(f64::NAN), 6)))
    .detail(format!("{} force bands ({}–{} Hz), {} roughness bands", force_hz.len(), sig(force_hz.first().copied().unwrap_or(f64::NAN), 3), sig(force_hz.last().copied().unwrap_or(f64::NAN), 3), rough_m.len())))
}

/// Speed `choice` of 80 and 100 km/h on the reference preset, 4 runs: per band, P5/P95 against the
/// lower/higher of the two deterministic runs and P50 against their midpoint.
fn two_speeds(ctx: &Context) -> Result<Outcome, String> {
    let slow = ctx.preset("reference")?;
    let base = slow.scenario.clone();
    let fast_speed = 100.0 / 3.6;
    let fast = ctx.results("reference at 100 km/h", &crate::scenario::Scenario { speed: fast_speed, ..base.clone() })?;
    let study = Study { inputs: vec![Input::parse(&format!("speed=choice:{:?},{:?}", base.speed, fast_speed))?], samples: 4, seed: 9, method: Method::Lhs };
    let samples = run_fresh(&base, &study)?;
    let fast_runs = samples.iter().filter(|s| s.inputs.get("speed").is_some_and(|d| d.field_text() == format!("{fast_speed:?}"))).count();
    let out = unc::summarise(&base, &study, samples)?;
    let ground = |r: &crate::results::Results| r.ground.as_ref().map_or((vec![], vec![]), |g| (g.band_hz.clone(), g.total_db.iter().map(|l| l.is_finite().then_some(*l)).collect()));
    let rough = |r: &crate::results::Results| {
        let (m, l, _) = unc::roughness_bands(r);
        (m, l)
    };
    let number = |x: f64| crate::signal::Band::containing(x).index;
    // Per quantity: bands compared, bands with one speed only, the largest P50 error, and whether
    // P5/P95 are the two runs' levels exactly.
    let compare = |centres: &[f64], spread: &unc::BandSpread, runs: [(Vec<f64>, Vec<Option<f64>>); 2]| {
        let (mut single, mut p50_error, mut exact) = (0, 0.0f64, !centres.is_empty());
        for (k, &c) in centres.iter().enumerate() {
            let at = |(cs, ls): &(Vec<f64>, Vec<Option<f64>>)| cs.iter().position(|&x| number(x) == number(c)).and_then(|j| ls[j]);
            let v: Vec<f64> = runs.iter().filter_map(at).collect();
            if v.is_empty() {
                exact = false;
                continue;
            }
            single += usize::from(v.len() == 1);
            let (lo, hi) = (v.iter().copied().fold(f64::INFINITY, f64::min), v.iter().copied().fold(f64::NEG_INFINITY, f64::max));
            exact &= spread.p5[k] == Some(lo) && spread.p95[k] == Some(hi) && spread.count[k] == 2 * v.len();
            // In units in the last place of the midpoint.
            let mid = (lo + hi) / 2.0;
            p50_error = p50_error.max(spread.p50[k].map_or(f64::INFINITY, |m| (m - mid).abs() / (f64::EPSILON * mid.abs().max(1.0))));
        }
        (centres.len(), single, p50_error, exact)
    };
    let rows = [
        ("crossing-rail force", compare(&out.force_band_hz, &out.force_bands, [unc::force_bands(&slow), unc::force_bands(&fast)])),
        ("equivalent roughness", compare(&out.roughness_band_m, &out.roughness_bands, [rough(&slow), rough(&fast)])),
        ("ground", compare(&out.band_hz, &out.ground_bands, [ground(&slow), ground(&fast)])),
    ];
    let worst = rows.iter().map(|r| r.1 .2).fold(0.0, f64::max);
    let pass = fast_runs == 2 && out.failed == 0 && rows.iter().all(|r| r.1 .3) && worst <= 2.0;
    let mut o = Outcome::new(
        if pass { format!("P5 and P95 are the two runs in every band; P50 {}", if worst == 0.0 { "their midpoint exactly".to_string() } else { format!("within {} ulp of their midpoint", sig(worst, 2)) }) } else { "differs".to_string() },
        pass,
    );
    for (what, (bands, single, err, exact)) in rows {
        o = o.detail(format!("{what}: {bands} bands ({single} held by one speed only), P5/P95 {}, largest P50 error {} ulp", if exact { "exact" } else { "differ" }, sig(err, 2)));
    }
    Ok(o.detail(format!("runs at 100 km/h: {fast_runs} of 4")))
}

/// The geometric-uncertainty study on a preset (12 runs).
fn preset_study(ctx: &Context, id: &str) -> Result<std::sync::Arc<UncertaintyOutput>, String> {
    ctx.memo(&format!("uncertainty:{id}"), || {
        let base = crate::scenario::presets::find(id).ok_or_else(|| format!("no preset {id}"))?.scenario();
        let nose = match &base.crossing.geometry {
            crate::scenario::CrossingGeometry::Design(p) => p.nose_tip_lowering,
            _ => return Err(format!("{id}: not a parametric crossing")),
        };
        let study = Study {
            inputs: vec![
                Input::parse("wheel.lateral_offset=uniform:-0.005:0.005")?,
                Input::parse(&format!("crossing.geometry.nose_tip_lowering=uniform:{:?}:{:?}", nose - 1e-3, nose + 1e-3))?,
            ],
            samples: 12,
            seed: 4,
            method: Method::Lhs,
        };
        let problems = study.check(&base);
        if !problems.is_empty() {
            return Err(format!("{id}: {}", problems.join("; ")));
        }
        let design = study.design()?;
        let mut chain = Chain::default();
        let samples = (0..design.runs()).map(|i| unc::run_sample(&mut chain, &base, &study, &design, i)).collect();
        unc::summarise(&base, &study, samples)
    })
}

/// The four presets of the seed's Fig. 4 comparisons and their labels.
pub const FIG4_PRESETS: [(&str, &str); 4] = [("reference", "reference (80 km/h, new wheel, 1:9.25)"), ("speed-160", "160 km/h"), ("worn-wheel", "hollow-worn wheel"), ("crossing-1-15", "crossing 1:15")];

fn fig4_bands(ctx: &Context) -> Result<Outcome, String> {
    let outs: Vec<_> = FIG4_PRESETS.iter().map(|(id, _)| preset_study(ctx, id)).collect::<Result<_, _>>()?;
    let refs: Vec<&UncertaintyOutput> = outs.iter().map(|o| o.as_ref()).collect();
    let labels: Vec<String> = FIG4_PRESETS.iter().map(|p| p.1.to_string()).collect();
    let fig = crate::plots::ground_band_figure(&refs, &labels);
    // 160 km/h above the reference where the quasi-static part rules (≤ 8 Hz).
    let (r, fast) = (&outs[0], &outs[1]);
    let (mut above, mut low) = (0, 0);
    for (k, f) in r.band_hz.iter().enumerate() {
        if *f > 4.5 {
            continue;
        }
        low += 1;
        if let (Some(a), Some(b)) = (fast.ground_bands.p5.get(k).copied().flatten(), r.ground_bands.p95.get(k).copied().flatten()) {
            above += usize::from(a > b);
        }
    }
    let ordered = outs.iter().all(|o| {
        (0..o.band_hz.len()).all(|k| match (o.ground_bands.p5[k], o.ground_bands.p50[k], o.ground_bands.p95[k]) {
            (Some(a), Some(b), Some(c)) => a <= b && b <= c,
            _ => true,
        })
    });
    let failed: usize = outs.iter().map(|o| o.failed).sum();
    let mut o = Outcome::new(format!("160 km/h above the reference's P95 in {above} of {low} bands ≤ 4 Hz"), ordered && failed == 0 && low > 0 && above == low).figure(fig);
    for (k, f) in r.band_hz.iter().enumerate().filter(|(_, f)| **f < 8.5) {
        o = o.detail(format!("{} Hz: reference P5–P95 {}–{} dB, 160 km/h {}–{} dB", sig(*f, 3), sig(r.ground_bands.p5[k].unwrap_or(f64::NAN), 3), sig(r.ground_bands.p95[k].unwrap_or(f64::NAN), 3), sig(fast.ground_bands.p5[k].unwrap_or(f64::NAN), 3), sig(fast.ground_bands.p95[k].unwrap_or(f64::NAN), 3)));
    }
    for (i, name) in [(1, "160 km/h"), (2, "worn wheel"), (3, "crossing 1:15")] {
        let (apart, of) = unc::separated_bands(&outs[i], r, 16.0, 126.0);
        let n = apart.len();
        o = o.detail(format!("{name} vs reference: P5–P95 bands apart in {n} of {of} bands 16–125 Hz (elsewhere the difference is within the geometric uncertainty)"));
    }
    for (out, (_, label)) in outs.iter().zip(FIG4_PRESETS) {
        let s = &out.key_numbers["overall_level_db"];
        o = o.detail(format!(
            "{label}: overall level P5 {} / P50 {} / P95 {} dB, peak force P50 {} kN",
            sig(s.p5.unwrap_or(f64::NAN), 4),
            sig(s.p50.unwrap_or(f64::NAN), 4),
            sig(s.p95.unwrap_or(f64::NAN), 4),
            sig(out.key_numbers["peak_force_n"].p50.unwrap_or(f64::NAN) / 1e3, 3)
        ));
    }
    Ok(o)
}

#[cfg(test)]
mod tests {
    #[test]
    fn sampling_checks_pass() {
        for id in ["uncertainty-ishigami-sobol", "uncertainty-linear-percentiles", "uncertainty-percentile-convergence", "uncertainty-exceedance-probability", "uncertainty-sobol-intervals"] {
            super::super::expect_pass(id);
        }
    }

    #[test]
    #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
    fn chain_checks_pass() {
        for id in ["uncertainty-zero-width", "uncertainty-two-speeds", "uncertainty-fig4-bands"] {
            super::super::expect_pass(id);
        }
    }
}
