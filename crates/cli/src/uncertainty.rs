//! `crossvib uncertainty` and `crossvib merge` (a module of the `crossvib` binary, kept apart from
//! the other subcommands): argument parsing, threads, shards.

use super::{invalid, load_or_default, threads, write_or_print, Failure, Outcome};
use crossvib::study::sensitivity::Method;
use crossvib::study::uncertainty::{self as unc, to_precision, Input, Sample, ShardHeader, Study, UncertaintyOutput};

#[derive(clap::Args)]
pub struct Uncertainty {
    #[arg(help = super::FILE)]
    file: Option<String>,
    /// A field and its distribution, once per varied input
    #[arg(long, value_name = "PATH=DIST", allow_hyphen_values = true, value_parser = Input::parse)]
    vary: Vec<Input>,
    /// The number of runs
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = samples)]
    samples: Option<usize>,
    /// The seed of the designs
    #[arg(long, value_name = "S", default_value_t = 0, allow_hyphen_values = true, value_parser = seed)]
    seed: u64,
    /// Threads [default: the cores]
    #[arg(long, value_name = "T", allow_hyphen_values = true, value_parser = threads)]
    threads: Option<usize>,
    /// How the inputs are sampled and ranked
    #[arg(long, value_name = "auto|lhs|sobol|morris", default_value = "auto", value_parser = Method::parse)]
    method: Method,
    /// Run shard I of N (I from 1): its samples as JSON lines
    #[arg(long, value_name = "I/N", allow_hyphen_values = true, value_parser = parse_shard)]
    shard: Option<(usize, usize)>,
    /// Print what the study would run (method, runs and why) as JSON, and run nothing
    #[arg(long)]
    dry_run: bool,
    /// A text summary (figures to the precision the sample supports) instead of the JSON
    #[arg(long)]
    text: bool,
    /// Write the JSON to OUT
    #[arg(short, long, value_name = "OUT")]
    output: Option<String>,
}

fn samples(v: &str) -> Result<usize, String> {
    match v.parse::<usize>() {
        Ok(n) if (1..=unc::MAX_SAMPLES).contains(&n) => Ok(n),
        Ok(n) => Err(format!("{n} is outside 1..={} (a full run takes ~0.2 s)", unc::MAX_SAMPLES)),
        Err(_) => Err(format!("`{v}` is not a whole number")),
    }
}

fn seed(v: &str) -> Result<u64, String> {
    v.parse::<u64>().map_err(|_| format!("`{v}` is not a whole number from 0 to {}", u64::MAX))
}

pub fn uncertainty(args: Uncertainty) -> Outcome {
    let bad = |flag: &str, reason: String| invalid(format!("{flag}: {reason}"));
    let Uncertainty { file, vary: inputs, samples, seed, threads, method, shard, dry_run, text: as_text, output } = args;
    let threads = threads.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    if as_text && shard.is_some() {
        return Err(bad("--text", "not with --shard (a shard is JSON lines for `crossvib merge`)".into()));
    }
    let Some(samples) = samples else {
        return Err(bad("--samples", "is required (the number of runs, e.g. --samples 64)".into()));
    };
    if inputs.is_empty() {
        return Err(bad("--vary", "at least one PATH=DIST is required (e.g. --vary wheel.lateral_offset=uniform:-0.005:0.005)".into()));
    }
    let base = load_or_default(file.as_deref())?;
    let study = Study { inputs, samples, seed, method };
    let problems = study.check(&base);
    if !problems.is_empty() {
        return Err(Failure::Invalid(problems));
    }
    let plan = study.plan().map_err(|e| bad("--samples", e))?;
    if dry_run {
        return write_or_print(output.as_deref(), serde_json::to_string(&plan)? + "\n");
    }
    let design = study.design().map_err(|e| bad("--samples", e))?;
    let (shard_index, shards) = shard.unwrap_or((0, 1));
    if shards > design.runs() {
        return Err(bad("--shard", format!("{shards} shards for {} runs: some would be empty", design.runs())));
    }
    // Stated before anything runs: how many runs, and why not the number asked for.
    eprintln!("uncertainty: {}", plan.why);
    if let Some(w) = &plan.warning {
        eprintln!("uncertainty: warning: {w}");
    }
    let range = unc::shard_range(design.runs(), shard_index, shards);
    let total = range.len();
    let step = total.div_ceil(10).max(1);
    let progress = |n: usize| {
        if n.is_multiple_of(step) || n == total {
            eprintln!("uncertainty: {n}/{total} runs");
        }
    };
    let ran = unc::run_parallel(&base, &study, &design, range, threads, &progress).map_err(Failure::Internal)?;
    let text = if shard.is_some() {
        let header = ShardHeader { schema: unc::SHARD_SCHEMA.into(), scenario: base, study, shard: shard_index, shards, runs: design.runs() };
        let mut lines = vec![serde_json::to_string(&header)?];
        for sample in &ran {
            lines.push(serde_json::to_string(sample)?);
        }
        lines.join("\n") + "\n"
    } else {
        let out = unc::summarise(&base, &study, ran).map_err(|e| Failure::Internal(e.to_string()))?;
        if as_text {
            summary_text(&out)
        } else {
            serde_json::to_string(&out)? + "\n"
        }
    };
    write_or_print(output.as_deref(), text)
}

/// `I/N` with I from 1 to N → (I − 1, N).
fn parse_shard(v: &str) -> Result<(usize, usize), String> {
    let (i, n) = v.split_once('/').ok_or("expected I/N, e.g. 2/8")?;
    match (i.trim().parse::<usize>(), n.trim().parse::<usize>()) {
        (Ok(i), Ok(n)) if (1..=unc::MAX_SAMPLES).contains(&n) && (1..=n).contains(&i) => Ok((i - 1, n)),
        _ => Err(format!("`{v}`: I and N whole numbers with 1 ≤ I ≤ N ≤ {}", unc::MAX_SAMPLES)),
    }
}

/// A shard header is checked as `uncertainty` checks its arguments before any of its numbers sizes
/// a loop: the scenario's fields, the study, the shard count (as `--shard` bounds it) and the run
/// count of the study's design.
fn check_header(f: &str, h: &ShardHeader) -> Result<(), Failure> {
    let mut problems: Vec<String> = h.scenario.validate().iter().map(|e| format!("{f}:1: scenario.{e}")).collect();
    if problems.is_empty() {
        problems.extend(h.study.check(&h.scenario).into_iter().map(|p| format!("{f}:1: study: {p}")));
    }
    if !(1..=unc::MAX_SAMPLES).contains(&h.shards) || h.shard >= h.shards {
        problems.push(format!("{f}:1: shard: {} of {} shards is not a shard I/N with 1 ≤ I ≤ N ≤ {}", h.shard.saturating_add(1), h.shards, unc::MAX_SAMPLES));
    }
    if problems.is_empty() {
        match h.study.design() {
            Ok(d) if d.runs() == h.runs => {}
            Ok(d) => problems.push(format!("{f}:1: runs: {} runs, the study's design has {}", h.runs, d.runs())),
            Err(e) => problems.push(format!("{f}:1: study: {e}")),
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(Failure::Invalid(problems))
    }
}

/// The most bytes one shard file may have (a sample line is ~2 kB).
const MAX_SHARD_BYTES: u64 = 1 << 30;

#[derive(clap::Args)]
pub struct Merge {
    /// The shard files of one study, in any order
    files: Vec<String>,
    /// Write the JSON to OUT
    #[arg(short, long, value_name = "OUT")]
    output: Option<String>,
}

pub fn merge(args: Merge) -> Outcome {
    if args.files.is_empty() {
        return Err(invalid("merge needs the shard files of one study (crossvib merge FILE...)"));
    }
    let mut header: Option<(&str, ShardHeader)> = None;
    let mut seen_shards = Vec::new();
    let mut samples: Vec<Sample> = Vec::new();
    for f in &args.files {
        let too_big = std::fs::metadata(f).map(|m| m.len() > MAX_SHARD_BYTES).unwrap_or(false);
        if too_big {
            return Err(invalid(format!("{f}: larger than {MAX_SHARD_BYTES} bytes")));
        }
        let text = std::fs::read_to_string(f).map_err(|e| invalid(format!("{f}: cannot read: {e}")))?;
        let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
        let (_, first_line) = lines.next().ok_or_else(|| invalid(format!("{f}: empty")))?;
        let h: ShardHeader = serde_json::from_str(first_line).map_err(|e| invalid(format!("{f}:1: not a shard header ({e})")))?;
        if h.schema != unc::SHARD_SCHEMA {
            return Err(invalid(format!("{f}:1: schema `{}`, expected `{}`", h.schema, unc::SHARD_SCHEMA)));
        }
        check_header(f, &h)?;
        match &header {
            None => header = Some((f, h.clone())),
            Some((first, h0)) => {
                if (&h0.scenario, &h0.study, h0.shards, h0.runs) != (&h.scenario, &h.study, h.shards, h.runs) {
                    return Err(invalid(format!("{f}: belongs to another study than {first} (scenario, inputs, samples, seed, method and shard count must agree)")));
                }
            }
        }
        if seen_shards.contains(&h.shard) {
            return Err(invalid(format!("{f}: shard {}/{} given twice", h.shard + 1, h.shards)));
        }
        seen_shards.push(h.shard);
        let expected = unc::shard_range(h.runs, h.shard, h.shards);
        let mut count = 0;
        for (n, line) in lines {
            match serde_json::from_str::<Sample>(line) {
                Ok(s) if expected.contains(&s.index) => samples.push(s),
                Ok(s) => return Err(invalid(format!("{f}:{}: run {} is not in shard {}/{}", n + 1, s.index, h.shard + 1, h.shards))),
                Err(e) => return Err(invalid(format!("{f}:{}: not a sample ({e})", n + 1))),
            }
            count += 1;
        }
        if count != expected.len() {
            return Err(invalid(format!("{f}: {count} samples, shard {}/{} has {}", h.shard + 1, h.shards, expected.len())));
        }
    }
    let Some((_, h)) = header else {
        return Err(invalid("merge needs the shard files of one study"));
    };
    if seen_shards.len() != h.shards {
        let missing: Vec<String> = (0..h.shards).filter(|s| !seen_shards.contains(s)).take(10).map(|s| format!("{}/{}", s + 1, h.shards)).collect();
        return Err(invalid(format!("merge: shards missing: {}", missing.join(", "))));
    }
    let summary = unc::summarise(&h.scenario, &h.study, samples).map_err(|e| invalid(format!("merge: {e}")))?;
    write_or_print(args.output.as_deref(), serde_json::to_string(&summary)? + "\n")
}

/// The study as aligned text: the plan, every assessment metric's P5/P50/P95, each criterion's
/// P(not met) with its 95 % interval, and the ranking of the inputs for the metrics, each figure
/// rounded to its standard error's leading digit ([`to_precision`]); the JSON keeps full precision.
pub fn summary_text(o: &UncertaintyOutput) -> String {
    let mut t = format!("{}\n{} runs, {} failed\n", o.plan.why, o.runs, o.failed);
    if let Some(w) = &o.plan.warning {
        t += &format!("warning: {w}\n");
    }
    t += "\nmetric         unit              P5          P50         P95         runs  (to the precision of each figure's standard error)\n";
    for m in &o.metrics {
        let sp = &m.spread;
        let f = |x: Option<f64>, se: Option<f64>| x.map_or("–".into(), |x| to_precision(x, se));
        t += &format!("{:<14} {:<17} {:<11} {:<11} {:<11} {}\n", m.symbol, m.unit, f(sp.p5, sp.p5_se), f(sp.p50, sp.p50_se), f(sp.p95, sp.p95_se), sp.count);
    }
    t += "\nstandard               P(not met)  95 % interval    runs  checks\n";
    for c in &o.criteria {
        let se = c.p_not_met_se.filter(|s| *s > 0.0).or(Some(0.01));
        let p = c.p_not_met.map_or("–".into(), |p| to_precision(p, se));
        let ci = c.interval_95.map_or("–".into(), |[a, b]| format!("{}–{}", to_precision(a, se), to_precision(b, se)));
        let checks: Vec<String> = c.checks.iter().map(|(k, n)| if c.checks.len() > 1 { format!("{k} ({n})") } else { k.clone() }).collect();
        t += &format!("{:<22} {:<11} {:<16} {:<5} {}\n", c.standard, p, ci, c.runs, checks.join("; "));
    }
    t += &format!("intervals: {}\n", o.exceedance_interval);
    if o.sensitivity.method != "none" {
        t += &format!("\nranking ({}): {}\n", o.sensitivity.method, o.sensitivity.estimators);
        if let Some(n) = &o.sensitivity.note {
            t += &format!("note: {n}\n");
        }
        for m in &o.metrics {
            let Some(r) = o.sensitivity.outputs.get(&m.key) else { continue };
            for x in &r.inputs {
                let ci = |v: Option<f64>, ci: Option<[f64; 2]>| match (v, ci) {
                    (Some(v), Some([a, b])) => {
                        let se = Some((b - a) / (2.0 * unc::Z95));
                        format!("{} [{}, {}]", to_precision(v, se), to_precision(a, se), to_precision(b, se))
                    }
                    (Some(v), None) => to_precision(v, None),
                    _ => "–".into(),
                };
                let figures = if o.sensitivity.method == "sobol" {
                    format!("S_i {}  S_Ti {}", ci(x.first_order, x.first_order_ci), ci(x.total, x.total_ci))
                } else {
                    let mu = x.mu_star.map_or("–".into(), |v| to_precision(v, x.mu_star_se));
                    let ratio = x.sigma_over_mu_star().map_or("–".into(), |r| format!("{r:.2}"));
                    format!("μ* {mu} ± {} {} per unit of probability, σ/μ* {ratio}", x.mu_star_se.map_or("–".into(), |s| to_precision(s, Some(s))), m.unit)
                };
                // The flags in short (the JSON has them in full).
                let short: Vec<&str> = [("budget", "budget below the rule"), ("outside", "outside [0, 1] beyond its interval"), ("unstable", "unstable")]
                    .into_iter()
                    .filter(|(k, _)| x.flags.iter().any(|f| f.contains(k)))
                    .map(|(_, v)| v)
                    .collect();
                let flags = if short.is_empty() { String::new() } else { format!("  [{}]", short.join("; ")) };
                t += &format!("{:<14} {:<40} {figures}{flags}\n", m.symbol, x.input);
            }
        }
    }
    t
}
