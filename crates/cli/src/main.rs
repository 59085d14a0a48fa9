//! `crossvib`: the native command line for batch runs and for checking every stage.
//!
//! Exit codes: 0 ok, 2 invalid input (one `path: reason` line per problem on stderr; a bad value
//! of an option is `--option: reason`, other argument errors are clap's, with the usage), 1 internal
//! error. The arguments are declared with clap: each subcommand's doc comment is its `--help`.

use clap::{Args, Parser, Subcommand};
use crossvib::chain::Chain;
use crossvib::error::{ChainError, FieldError};
use crossvib::geometry::{self, simpack, slices, GeometryOutput};
use crossvib::plots::csv::{fixed, CsvTable};
use crossvib::results::Results;
use crossvib::scenario::{presets, share, CrossingGeometry, Scenario};
use crossvib_validation as validation;
use std::io::{Read, Write};
use std::ops::RangeInclusive;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

mod roughness;
mod uncertainty;

mod mitigate;

mod map;

/// crossvib — ground-borne vibration from trains passing railway crossings
#[derive(Parser)]
#[command(name = "crossvib", version, arg_required_else_help = true)]
#[command(after_help = "Scenario files may give only the fields they change; `crossvib help COMMAND` says more.")]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Put a building at the receiver of every scenario read: a building preset (see `presets`) or
    /// a JSON file of `receiver.building`
    #[arg(long, global = true, value_name = "PRESET|FILE")]
    building: Option<String>,
    /// Plain-line roughness for every scenario read: a measured spectrum, CSV rows `wavelength [m],
    /// level [dB re 1 µm]` (EN 15610 style one-third-octave bands)
    #[arg(long, global = true, value_name = "FILE.csv")]
    roughness: Option<String>,
}

/// `--building`, set once in `main`.
static BUILDING: std::sync::OnceLock<Option<String>> = std::sync::OnceLock::new();

/// The help of every optional scenario file.
const FILE: &str = "A scenario file (`-`: standard input) [default: the reference case]";

// The first line of each doc comment is the command's line in `crossvib --help`; the rest is shown
// by `crossvib help COMMAND` as written (no wrapping: clap's `wrap_help` is not enabled).
#[derive(Subcommand)]
enum Command {
    /// The default scenario (the seed paper's reference case) as JSON
    Defaults,
    /// The preset ids, one per line
    Presets,
    /// A preset's scenario as JSON
    Preset { id: String },
    /// Exit 0, or exit 2 with one line per bad field: PATH: reason
    Validate {
        /// A scenario file (`-`: standard input)
        file: String,
    },
    /// The whole chain -> Results JSON
    Run {
        #[arg(help = FILE)]
        file: Option<String>,
        /// Write the Results JSON to OUT
        #[arg(short, long, value_name = "OUT")]
        output: Option<String>,
    },
    /// The assessment at the receiver: metrics, limits, verdicts and margins
    ///
    /// The metrics of FTA 2018, ISO 2631-2, BS 6472-1, DIN 4150-2 and the PPV, each limit, verdict,
    /// margin and source. FILE is a scenario (run first) or a Results JSON from `crossvib run -o`
    /// (its time history).
    #[command(verbatim_doc_comment)]
    Assess(Assess),
    /// One run per value of a field: CSV of key numbers and band levels
    ///
    /// PATH names a field as scenario files do, with values in SI units or a choice's name, e.g.
    /// speed=22.2,44.4 or soil[0].shear_wave_speed=150,190,250; FROM:TO:N stands for N evenly
    /// spaced values, e.g. speed=10:40:7. Every value is checked before anything runs; the runs
    /// share the stage cache (a speed sweep re-runs stages 1-3 only).
    #[command(verbatim_doc_comment)]
    Sweep(Sweep),
    /// Track, crossing and vehicle measures against the scenario: insertion loss per band, metrics
    /// and verdicts before and after, a ranking
    ///
    /// Each --measure is a preset (--list shows them with their typical parameters) or scenario
    /// edits PATH=VALUE[,PATH=VALUE..]. Track measures (track.*) run in the fast mode on the
    /// baseline's equivalent roughness unless --mode full; the others always rerun every stage.
    Mitigate(mitigate::Mitigate),
    /// The same table as `sweep` for several scenarios
    Batch(Batch),
    /// R_R, R_W, R_C and F0 of eq. (1) per frequency, as JSON
    ///
    /// R_R is the one stage 2 uses (numerics.roughness.rail_receptance: moving_track, or
    /// ground_model = the track on the soil).
    #[command(verbatim_doc_comment)]
    Receptance {
        /// A scenario file (`-`: standard input)
        file: String,
    },
    /// The geometry stage alone: gap functions, trajectory, dip
    Trajectory(Trajectory),
    /// The receiver's vertical velocity over the passage (stage 3)
    ///
    /// t = 0 when the leading wheelset is at the crossing. JSON, or CSV columns t, total,
    /// quasi-static, dynamic velocity and the total acceleration (SI units).
    #[command(verbatim_doc_comment)]
    Timehistory {
        #[arg(help = FILE)]
        file: Option<String>,
        /// A CSV table instead of JSON
        #[arg(long)]
        csv: bool,
    },
    /// Run every validation check and write the report and its figures
    ///
    /// The SVG figures go into validation/ next to the report; exit 1 if a check fails.
    Report {
        /// The report
        #[arg(short, long, value_name = "FILE", default_value = "docs/validation.md")]
        output: PathBuf,
        /// Threads [default: the cores, at most 4]
        #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = threads)]
        threads: Option<usize>,
    },
    /// The estimated work and memory of each stage, and the refusals
    ///
    /// As JSON: work [s] and memory [bytes] per stage, the budgets validation holds them against,
    /// and the refusals.
    #[command(verbatim_doc_comment)]
    Cost {
        /// A scenario file (`-`: standard input)
        file: String,
    },
    /// The share-link fragment of a scenario
    Share {
        /// A scenario file (`-`: standard input)
        file: String,
    },
    /// The scenario of a share-link fragment
    Unshare { fragment: String },
    /// The soil's Green's functions at one frequency
    ///
    /// The surface compliance G_zz(k, f) [m^3/N] at the wavenumbers K, and the surface
    /// displacement [m/N] at distances R from a unit vertical harmonic point load.
    #[command(verbatim_doc_comment)]
    Greens(Greens),
    /// The chain on N draws of the inputs: percentiles and rankings
    ///
    /// DIST is uniform:A:B, normal:MEAN:SD, lognormal:MEDIAN:FACTOR or choice:V1,V2,.. (SI units,
    /// as in scenario files). JSON with P5/P50/P95/mean (and their standard errors) per ground
    /// band, force band, roughness band, key number and assessment metric; per criterion the
    /// probability that it is not met with its Wilson 95 % interval; every sample; and the inputs
    /// ranked (Sobol indices with bootstrap intervals, or Morris mu* ± se when the budget is small;
    /// --method auto picks). The plan (runs and why) goes to stderr before the runs; --dry-run
    /// prints it alone; --text prints a summary rounded to each figure's standard error. The
    /// designs are Latin hypercubes from --seed. --shard I/N writes shard I's samples as JSON
    /// lines instead, for `crossvib merge`.
    #[command(verbatim_doc_comment)]
    Uncertainty(uncertainty::Uncertainty),
    /// The shards of one study -> the same JSON as the unsharded run
    Merge(uncertainty::Merge),
    /// Levels on a plan-view grid of receivers and against distance
    ///
    /// JSON with x_m, y_m, levels_db[iy][ix], band_levels_db for --band, the level against
    /// distance on the receiver's line and, with --limit, the distance from which the overall
    /// level is at or below the limit, per side; the scenario's receiver is always on the grid.
    /// A range of positive distances y stands for both sides; y < 0 is the plain-rail side.
    #[command(verbatim_doc_comment)]
    Map(map::Map),
}

#[derive(Args)]
struct Assess {
    #[arg(help = FILE)]
    file: Option<String>,
    /// The assessment as JSON
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// One CSV row per criterion
    #[arg(long)]
    csv: bool,
}

#[derive(Args)]
struct Sweep {
    #[arg(help = FILE)]
    file: Option<String>,
    /// The field and its values (V1,V2,.. or FROM:TO:N)
    #[arg(long, value_name = "PATH=V1,V2,..", value_parser = sweep_values)]
    set: SweepValues,
    /// Also write each run's Results JSON into DIR
    #[arg(short, long, value_name = "DIR")]
    output: Option<String>,
}

#[derive(Args)]
struct Batch {
    /// Scenario files, or presets as preset:ID
    #[arg(required = true, value_name = "FILE|preset:ID")]
    scenarios: Vec<String>,
    /// Also write each run's Results JSON into DIR
    #[arg(short, long, value_name = "DIR")]
    output: Option<String>,
}

#[derive(Args)]
struct Trajectory {
    #[arg(help = FILE)]
    file: Option<String>,
    /// A CSV table in mm instead of JSON
    #[arg(long)]
    csv: bool,
    /// The crossing from a CONTACT .slcs file
    #[arg(long, value_name = "SLCS")]
    slices: Option<String>,
    /// The wheel from a SIMPACK .prw file
    #[arg(long, value_name = "PRW")]
    wheel_prw: Option<String>,
    /// The lateral position of the .prw file's taping line [mm] [default: 0]
    #[arg(long, value_name = "Y", requires = "wheel_prw", allow_hyphen_values = true, value_parser = finite)]
    taping_line_mm: Option<f64>,
}

#[derive(Args)]
struct Greens {
    #[arg(help = FILE)]
    file: Option<String>,
    /// The frequency [Hz]
    #[arg(long, value_name = "HZ", allow_hyphen_values = true, value_parser = finite)]
    f: f64,
    /// Wavenumbers [rad/m]
    #[arg(long, value_name = "K1,K2,..", value_delimiter = ',', allow_hyphen_values = true, value_parser = finite)]
    k: Vec<f64>,
    /// Distances [m]
    #[arg(long, value_name = "R1,R2,..", value_delimiter = ',', allow_hyphen_values = true, value_parser = finite)]
    r: Vec<f64>,
}

/// Why a subcommand stopped.
enum Failure {
    /// Bad input (exit 2): one message per problem.
    Invalid(Vec<String>),
    /// Something went wrong that is not the user's input (exit 1).
    Internal(String),
}

/// Text for stdout, or why not.
type Outcome = Result<String, Failure>;

impl From<ChainError> for Failure {
    fn from(e: ChainError) -> Self {
        match e {
            ChainError::Invalid(e) => Failure::Invalid(field_lines(&e)),
            e => Failure::Internal(e.to_string()),
        }
    }
}

impl From<serde_json::Error> for Failure {
    fn from(e: serde_json::Error) -> Self {
        Failure::Internal(e.to_string())
    }
}

fn invalid(line: impl Into<String>) -> Failure {
    Failure::Invalid(vec![line.into()])
}

fn field_lines(errors: &[FieldError]) -> Vec<String> {
    errors.iter().map(ToString::to_string).collect()
}

fn main() -> ExitCode {
    let outcome = match Cli::try_parse() {
        Ok(cli) => {
            BUILDING.get_or_init(|| cli.building.clone());
            roughness::FILE.get_or_init(|| cli.roughness.clone());
            run(cli.command)
        }
        Err(e) => return argument_error(e),
    };
    match outcome {
        Ok(text) => {
            let mut out = std::io::stdout().lock();
            match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(_) => ExitCode::from(1),
            }
        }
        Err(Failure::Invalid(lines)) => {
            lines.iter().for_each(|l| eprintln!("{l}"));
            ExitCode::from(2)
        }
        Err(Failure::Internal(msg)) => {
            eprintln!("internal error: {msg}");
            ExitCode::from(1)
        }
    }
}

/// clap's refusal of the arguments: a bad or missing value as `--option: reason`, like every other
/// refusal; the rest (unknown arguments, missing ones, help) in clap's words and exit code.
fn argument_error(e: clap::Error) -> ExitCode {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    let context = |kind| match e.get(kind) {
        Some(ContextValue::String(s)) => Some(s.as_str()),
        _ => None,
    };
    // "--samples <N>" → "--samples".
    let option = context(ContextKind::InvalidArg).and_then(|a| a.split(' ').next());
    let reason = match e.kind() {
        ErrorKind::ValueValidation => std::error::Error::source(&e).map(ToString::to_string),
        ErrorKind::InvalidValue if context(ContextKind::InvalidValue) == Some("") => Some("needs a value".into()),
        _ => None,
    };
    if let (Some(option), Some(reason)) = (option, reason) {
        eprintln!("{option}: {reason}");
        return ExitCode::from(2);
    }
    let _ = e.print();
    ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2))
}

fn run(command: Command) -> Outcome {
    match command {
        Command::Defaults => json_line(&Scenario::default()),
        Command::Presets => Ok(presets::all()
            .iter()
            .map(|p| format!("{}\n", p.id))
            .chain(crossvib::building::presets::BUILDING_PRESETS.iter().map(|p| format!("building:{}  {}\n", p.key, p.description)))
            .collect()),
        Command::Preset { id } => match presets::find(&id) {
            Some(p) => json_line(&p.scenario()),
            None => Err(invalid(presets::unknown(&id))),
        },
        Command::Validate { file } => load(&file).map(|_| String::new()),
        Command::Run { file, output } => write_or_print(output.as_deref(), serde_json::to_string(&run_file(file.as_deref())?)? + "\n"),
        Command::Assess(a) => assess(a),
        Command::Sweep(s) => sweep(s),
        Command::Mitigate(m) => mitigate::mitigate(m),
        Command::Batch(b) => batch(b),
        Command::Receptance { file } => receptance(&load(&file)?),
        Command::Trajectory(t) => trajectory(t),
        Command::Timehistory { file, csv } => timehistory(file.as_deref(), csv),
        Command::Report { output, threads } => report(&output, threads),
        Command::Cost { file } => cost(&file),
        Command::Share { file } => share::encode(&load(&file)?).map(|link| format!("{link}\n")).map_err(|e| invalid(format!("share: {e}"))),
        Command::Unshare { fragment } => json_line(&share::decode(&fragment).map_err(|e| invalid(format!("fragment: {e}")))?),
        Command::Greens(g) => greens(g),
        Command::Uncertainty(u) => uncertainty::uncertainty(u),
        Command::Merge(m) => uncertainty::merge(m),
        Command::Map(m) => map::map(m),
    }
}

fn json_line<T: serde::Serialize>(value: &T) -> Outcome {
    Ok(serde_json::to_string_pretty(value)? + "\n")
}

/// `text` into the file `out`, or to stdout without one.
fn write_or_print(out: Option<&str>, text: String) -> Outcome {
    match out {
        Some(path) => std::fs::write(path, text).map(|()| String::new()).map_err(|e| invalid(format!("{path}: cannot write: {e}"))),
        None => Ok(text),
    }
}

/// Reads a file (`-` = stdin).
fn read_text(file: &str) -> Result<String, Failure> {
    let read = if file == "-" {
        let mut text = String::new();
        std::io::stdin().read_to_string(&mut text).map(|_| text)
    } else {
        std::fs::read_to_string(file)
    };
    read.map_err(|e| invalid(format!("{file}: cannot read: {e}")))
}

/// Reads a scenario file (`-` = stdin) and validates it.
fn load(file: &str) -> Result<Scenario, Failure> {
    with_building(Scenario::parse_valid(&read_text(file)?).map_err(|e| Failure::Invalid(field_lines(&e)))?)
}

/// The scenario of a file, or the reference case without one.
fn load_or_default(file: Option<&str>) -> Result<Scenario, Failure> {
    file.map_or_else(|| with_building(Scenario::default()), load)
}

/// The scenario with `--roughness`'s spectrum and `--building`'s building at its receiver
/// (validated again), or as it is.
fn with_building(s: Scenario) -> Result<Scenario, Failure> {
    let mut s = roughness::apply(s).map_err(invalid)?;
    let Some(Some(arg)) = BUILDING.get() else {
        let errors = s.validate();
        return if errors.is_empty() { Ok(s) } else { Err(Failure::Invalid(field_lines(&errors))) };
    };
    let building = match crossvib::building::presets::building_preset(arg.strip_prefix("building:").unwrap_or(arg)) {
        Some(b) => b,
        None if std::path::Path::new(arg).is_file() => serde_json::from_str(&read_text(arg)?).map_err(|e| invalid(format!("--building {arg}: {}", crossvib::error::without_position(&e.to_string()))))?,
        None => {
            return Err(invalid(format!("--building: \"{arg}\" is neither a building preset ({}) nor a file", crossvib::building::presets::building_preset_keys().join(", "))));
        }
    };
    s.receiver.building = Some(building);
    let errors = s.validate();
    if errors.is_empty() { Ok(s) } else { Err(Failure::Invalid(field_lines(&errors))) }
}

/// The whole chain on a scenario file (`None`: the reference case).
fn run_file(file: Option<&str>) -> Result<Results, Failure> {
    Ok(Chain::default().run(&load_or_default(file)?, &mut |_| {})?)
}

/// A finite number.
fn finite(text: &str) -> Result<f64, String> {
    text.trim().parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| format!("`{text}` is not a number"))
}

/// The most threads `--threads` accepts.
const MAX_THREADS: usize = 256;

/// `--threads N`, from 1 to [`MAX_THREADS`].
fn threads(text: &str) -> Result<usize, String> {
    text.parse::<usize>().ok().filter(|n| (1..=MAX_THREADS).contains(n)).ok_or_else(|| format!("`{text}` is not a whole number from 1 to {MAX_THREADS}"))
}

/// `FROM:TO:N`: N evenly spaced values (N in `counts`); where `log` is allowed, `FROM:TO:Nlog` is
/// N log-spaced positive values.
fn spaced(text: &str, counts: RangeInclusive<usize>, log: bool) -> Result<Vec<f64>, String> {
    use crossvib::ground::map::{linear, logarithmic};
    let bad = |why: &str| format!("`{text}` {why}");
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    let [a, b, n] = parts[..] else { return Err(bad("is not FROM:TO:N")) };
    let (n, log) = match n.strip_suffix("log") {
        Some(n) if log => (n, true),
        _ => (n, false),
    };
    let (Ok(a), Ok(b), Ok(n)) = (a.parse::<f64>(), b.parse::<f64>(), n.parse::<usize>()) else {
        return Err(bad("is not FROM:TO:N with numbers"));
    };
    if !(a.is_finite() && b.is_finite() && counts.contains(&n)) {
        return Err(bad(&format!("needs finite ends and {} to {} points", counts.start(), counts.end())));
    }
    match log {
        true if !(a > 0.0 && b > 0.0) => Err(bad("needs positive ends for log spacing")),
        true => Ok(logarithmic(a, b, n)),
        false => Ok(linear(a, b, n)),
    }
}

/// `crossvib cost FILE`: the cost estimate of a scenario whose fields are valid, with the budget
/// and any refusal by it. A bad field is refused before anything is counted (its grids may be
/// unbounded, e.g. `numerics.ground.min_band: 0`).
fn cost(file: &str) -> Outcome {
    use crossvib::scenario::cost;
    let s = Scenario::from_json(&read_text(file)?).map_err(|e| invalid(e.to_string()))?;
    let fields = s.field_errors();
    if !fields.is_empty() {
        return Err(Failure::Invalid(field_lines(&fields)));
    }
    let est = cost::estimate(&s);
    let refusals: Vec<String> = field_lines(&s.validate());
    json_line(&serde_json::json!({
        "work_s": est.work_s(),
        "memory_bytes": est.memory_bytes(),
        "work_budget_s": cost::WORK_BUDGET_S,
        "memory_budget_bytes": cost::MEMORY_BUDGET_BYTES,
        "stages": est.stages,
        "refusals": refusals,
    }))
}

fn greens(g: Greens) -> Outcome {
    let scenario = load_or_default(g.file.as_deref())?;
    let probe = crossvib::ground::probes::greens_probe(&scenario, g.f, &g.k, &g.r).map_err(|e| invalid(format!("greens: {e}")))?;
    json_line(&probe)
}

/// Stage 2's receptances (`crossvib receptance FILE`). Local radii need the geometry's plain-rail
/// contact, so only then does the contact search run.
fn receptance(s: &Scenario) -> Outcome {
    let geometry = match s.contact.law {
        crossvib::scenario::HertzLaw::LocalRadii => Some(geometry::stage(s).map_err(|e| Failure::Internal(e.to_string()))?),
        _ => None,
    };
    let (c_h, _) = crossvib::dynamics::plain_hertz_constant(s, geometry.as_ref());
    json_line(&crossvib::chain::stage2_receptances(s, c_h).map_err(|e| Failure::Internal(e.to_string()))?)
}

/// `crossvib assess`: the assessment of a scenario (after running the chain) or of a Results file.
fn assess(a: Assess) -> Outcome {
    let text = a.file.as_deref().map(read_text).transpose()?;
    let is_results = |t: &str| {
        let v = serde_json::from_str::<serde_json::Value>(t).unwrap_or_default();
        v.get("schema").and_then(|s| s.as_str()) == Some(crossvib::results::RESULTS_SCHEMA)
    };
    // A Results file carries its own scenario and time history; anything else is a scenario.
    let results = match text.as_deref() {
        Some(t) if is_results(t) => serde_json::from_str::<Results>(t)
            .map_err(|e| invalid(format!("{}: not a readable Results file: {e}", a.file.as_deref().unwrap_or("-"))))?,
        Some(t) => {
            let scenario = with_building(Scenario::parse_valid(t).map_err(|e| Failure::Invalid(field_lines(&e)))?)?;
            Chain::default().run(&scenario, &mut |_| {})?
        }
        None => Chain::default().run(&load_or_default(None)?, &mut |_| {})?,
    };
    // A Results file's scenario holds the assessment inputs: its fields are checked as a scenario
    // file's are (its time history is bounded by `assess` itself, as `ground.time_history: reason`).
    let fields = results.scenario.field_errors();
    if !fields.is_empty() {
        return Err(Failure::Invalid(fields.iter().map(|e| format!("scenario.{e}")).collect()));
    }
    let Some(history) = results.ground.as_ref().and_then(|g| g.time_history.as_ref()) else {
        return Err(invalid("ground.time_history: is null: no receiver time history to assess"));
    };
    let assessment = crossvib::assessment::assess(history, &results.scenario.assessment).map_err(|e| invalid(format!("ground.time_history: {e}")))?;
    // With a building the verdicts are the floor's (indoors), the free field's beside them.
    let indoors = match results.building.as_ref().and_then(|b| b.floor_time_history.as_ref()) {
        Some(h) => {
            let mut i = crossvib::assessment::assess(h, &results.scenario.assessment).map_err(|e| invalid(format!("building.floor_time_history: {e}")))?;
            crossvib::chain::mark_indoors(&mut i, &results.assessment_at);
            Some(i)
        }
        None => None,
    };
    match (a.json, a.csv, indoors) {
        (true, _, i) => json_line(&i.unwrap_or(assessment)),
        (_, true, i) => Ok(assessment_csv(&i.unwrap_or(assessment))),
        (_, _, None) => Ok(format!("assessment at: free field\n\n{}{}", assessment_text(&assessment), plain_line_text(&results, history, &assessment)?)),
        (_, _, Some(i)) => Ok(format!(
            "assessment at: {}\n\n{}\n{}\nassessment at: free field (for comparison)\n\n{}{}",
            results.assessment_at,
            assessment_text(&i),
            results.building.as_ref().map(building_text).unwrap_or_default(),
            assessment_text(&assessment),
            plain_line_text(&results, history, &assessment)?
        )),
    }
}

/// The plain line beside the crossing (with `excitation.roughness`), as aligned text: each metric
/// on the crossing alone, the plain line alone and both (the free field's record; the assessment
/// above is of both), FTA's special-trackwork adjustment beside the excess, then the bands.
fn plain_line_text(results: &Results, history: &crossvib::ground::TimeHistory, both: &crossvib::assessment::Assessment) -> Result<String, Failure> {
    let Some(p) = results.plain_line.as_ref() else { return Ok(String::new()) };
    let mut out = String::from("\nplain line (excitation.roughness): the assessment is of the whole excitation, crossing and plain line\n");
    let rows = |out: &mut String, at: &str, table: &[crossvib::ground::plain_line::MetricExcess]| {
        out.push_str(&format!("{:<30} {:>14} {:>12} {:>12} {:>10}  unit\n", format!("metric ({at})"), "crossing alone", "plain line", "both", "excess dB"));
        for m in table {
            let excess = m.excess_db.map_or("-".to_string(), |e| format!("{e:+.1}"));
            out.push_str(&format!("{:<30} {:>14.5} {:>12.5} {:>12.5} {:>10}  {}\n", m.key, m.crossing_only, m.plain_line, m.both, excess, m.unit));
        }
    };
    // With a building the chain's table is the floor's (`plain_line.metrics`), shown first.
    if results.building.is_some() && !p.metrics_free_field.is_empty() {
        out.push_str(&format!("at: {}\n", results.assessment_at));
        rows(&mut out, "indoors", &p.metrics);
        out.push('\n');
    }
    if !history.plain_line_m_per_s.is_empty() {
        let table = crossvib::assessment::plain_line::excess_table(history, both, &results.scenario.assessment, &Default::default()).map_err(|e| invalid(format!("ground.time_history: {e}")))?;
        rows(&mut out, "free field", &table);
    }
    out.push_str(&format!("FTA 2018 Table 6-11 special-trackwork adjustment at the receiver: +{} dB (beside the excess above)\n", p.fta_special_trackwork_db));
    out.push_str("band Hz   plain line  crossing alone        both  crossing excess dB\n");
    for (i, f) in p.band_hz.iter().enumerate() {
        out.push_str(&format!("{:>7}  {:>10.1}  {:>14.1}  {:>10.1}  {:>15.1}\n", crossvib::signal::Band::containing(*f).label(), p.plain_line_db[i], p.crossing_only_db[i], p.total_db[i], p.crossing_excess_db[i]));
    }
    Ok(out)
}

/// The building's path per band and its ground-borne noise, as aligned text.
fn building_text(b: &crossvib::building::BuildingOutput) -> String {
    let Some(c) = b.worst() else { return String::new() };
    let mut out = format!("building: {} (f_e = {} Hz of {} case(s))\nband Hz   free field  foundation       floor   room dB re 20 µPa\n", b.method_source, c.floor_natural_frequency_hz, b.cases.len());
    for (i, f) in b.band_hz.iter().enumerate() {
        out.push_str(&format!("{:>7}  {:>10.1}  {:>10.1}  {:>10.1}  {:>10.1}\n", crossvib::signal::Band::containing(*f).label(), b.free_field_db[i], c.foundation_db[i], c.floor_db[i], c.room_db[i]));
    }
    let n = &b.ground_borne_noise;
    let opt = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.1}"));
    out.push_str(&format!(
        "levels dB re {} m/s; ground-borne noise: FTA {} dB(A), L_Aeq {:.1} dB(A), L_AFmax {} dB(A), L_ASmax {} dB(A); E DIN 45672-3 KB_Fmax {:.3}\n",
        b.reference_m_per_s, opt(n.fta_dba), n.la_eq_db, opt(n.la_max_fast_db), opt(n.la_max_slow_db), c.din_clause_7.kb_fmax
    ));
    out
}

fn margin_text(c: &crossvib::assessment::Criterion) -> String {
    match (c.margin, c.margin_unit.as_str()) {
        (Some(m), "dB") => format!("{m:+.1} dB"),
        (Some(m), _) => format!("×{m:.3}"),
        (None, _) => "no vibration".into(),
    }
}

/// Metrics, then criteria with limits, verdicts and margins, as aligned text.
fn assessment_text(a: &crossvib::assessment::Assessment) -> String {
    let mut out = String::from("metric                                                         value  unit            standard\n");
    for m in &a.metrics {
        out.push_str(&format!("{:<58} {:>12.5}  {:<15} {}\n", m.key, m.value, m.unit, m.standard));
    }
    out.push_str(&format!("\ndominant band {:.1} Hz (FTA noise adjustment); PPV frequency {:.1} Hz (damage guide values); FTA events: {}\n\n", a.dominant_frequency_hz, a.ppv_frequency_hz, a.fta_events));
    out.push_str("standard              check                                           value       limit  unit            margin        verdict\n");
    for c in &a.criteria {
        out.push_str(&format!(
            "{:<21} {:<46} {:>10.4} {:>10.4}  {:<15} {:<13} {}{}\n",
            c.standard,
            c.check,
            c.value,
            c.limit,
            c.unit,
            margin_text(c),
            c.verdict,
            if c.source_confirmed { "" } else { " [limit not confirmed against the document]" }
        ));
    }
    out.push_str("\nsources:\n");
    for c in &a.criteria {
        let confirmed = if c.source_confirmed { "confirmed against a located copy" } else { "not confirmed" };
        out.push_str(&format!("  {} — {}: {} ({confirmed})\n", c.standard, c.check, c.source));
    }
    for n in &a.notes {
        out.push_str(&format!("note: {n}\n"));
    }
    out
}

/// One row per criterion.
fn assessment_csv(a: &crossvib::assessment::Assessment) -> String {
    let mut table = CsvTable::new(["standard", "check", "metric", "value", "limit", "unit", "met", "verdict", "margin", "margin unit", "source", "source confirmed"]);
    for c in &a.criteria {
        table.row([
            c.standard.clone(),
            c.check.clone(),
            c.metric.clone(),
            c.value.to_string(),
            c.limit.to_string(),
            c.unit.clone(),
            c.met.to_string(),
            c.verdict.clone(),
            c.margin.map(|m| m.to_string()).unwrap_or_default(),
            c.margin_unit.clone(),
            c.source.clone(),
            c.source_confirmed.to_string(),
        ]);
    }
    table.finish()
}

/// The field and values of `sweep --set PATH=V1,V2,..` (or `PATH=FROM:TO:N`).
#[derive(Clone)]
struct SweepValues {
    path: String,
    values: Vec<String>,
}

fn sweep_values(text: &str) -> Result<SweepValues, String> {
    let (path, values) = text.split_once('=').ok_or("expected PATH=V1,V2,.. (e.g. speed=22.2,44.4)")?;
    let values: Vec<String> = if values.split(':').count() == 3 {
        let spaced = spaced(values, 2..=1000, false).map_err(|e| format!("{path}: {e}"))?;
        spaced.iter().map(|v| format!("{v:?}")).collect()
    } else {
        values.split(',').map(str::trim).filter(|v| !v.is_empty()).map(String::from).collect()
    };
    if values.is_empty() {
        return Err(format!("{path}: no values"));
    }
    Ok(SweepValues { path: path.to_string(), values })
}

fn sweep(s: Sweep) -> Outcome {
    let base = load_or_default(s.file.as_deref())?;
    let SweepValues { path, values } = s.set;
    // Every value is checked before anything runs.
    let runs = crossvib::study::sweep_scenarios(&base, &path, &values).map_err(Failure::Invalid)?;
    run_table(runs, s.output.as_deref())
}

fn batch(b: Batch) -> Outcome {
    let mut runs = Vec::new();
    let mut problems = Vec::new();
    for a in b.scenarios {
        let loaded = match a.strip_prefix("preset:") {
            Some(id) => presets::find(id).map(|p| p.scenario()).ok_or_else(|| invalid(format!("{a}: unknown preset id"))).and_then(with_building),
            None => load(&a),
        };
        match loaded {
            Ok(s) => runs.push((a, s)),
            Err(Failure::Invalid(lines)) => problems.extend(lines.into_iter().map(|l| if l.starts_with(&a) { l } else { format!("{a}: {l}") })),
            Err(other) => return Err(other),
        }
    }
    if !problems.is_empty() {
        return Err(Failure::Invalid(problems));
    }
    run_table(runs, b.output.as_deref())
}

/// Runs each labelled scenario through one chain (so that unchanged stages come from the cache)
/// and tabulates the key numbers and the band levels as CSV; with `dir`, writes each Results JSON.
fn run_table(runs: Vec<(String, Scenario)>, dir: Option<&str>) -> Outcome {
    if let Some(d) = dir {
        std::fs::create_dir_all(d).map_err(|e| invalid(format!("{d}: cannot create: {e}")))?;
    }
    let mut chain = Chain::default();
    let mut done = Vec::new();
    for (n, (label, s)) in runs.into_iter().enumerate() {
        let r = match chain.run(&s, &mut |_| {}) {
            Ok(r) => r,
            Err(ChainError::Invalid(e)) => return Err(Failure::Invalid(e.iter().map(|e| format!("{label}: {e}")).collect())),
            Err(e) => return Err(Failure::Internal(format!("{label}: {e}"))),
        };
        if let Some(d) = dir {
            let name: String = label.chars().map(|c| if c.is_ascii_alphanumeric() || c == '.' || c == '-' { c } else { '_' }).collect();
            let path = Path::new(d).join(format!("{:03}-{name}.json", n + 1));
            std::fs::write(&path, serde_json::to_string(&r)? + "\n").map_err(|e| invalid(format!("{}: cannot write: {e}", path.display())))?;
        }
        done.push((label, r));
    }
    Ok(key_number_table(&done))
}

/// CSV of the key numbers and the total ground velocity level per band (the union of every run's
/// bands; empty where a run has no such band).
fn key_number_table(rows: &[(String, Results)]) -> String {
    use crossvib::plots::{band_number, nominal_band_label};
    let mut bands: Vec<i32> = rows.iter().filter_map(|(_, r)| r.ground.as_ref()).flat_map(|g| g.band_hz.iter().filter_map(|&f| band_number(f))).collect();
    bands.sort_unstable();
    bands.dedup();
    let num = |v: Option<f64>, scale: f64, digits: usize| v.map(|v| fixed(v * scale, digits)).unwrap_or_default();
    let header = [
        "run", "speed [km/h]", "dip depth [mm]", "peak force [kN]", "peak / static", "loss of contact [ms]", "overall level [dB]",
        "highest band [Hz]", "highest band level [dB]", "level reference [m/s]", "cached", "time [ms]", "FTA L_V max [VdB]",
        "MTVV Wm [m/s^2]", "VDV day [m/s^1.75]", "KB_Fmax [mm/s]", "plain line L_V [VdB]", "crossing excess L_V [dB]",
    ];
    let mut table = CsvTable::new(header.map(String::from).into_iter().chain(bands.iter().map(|b| format!("L_v {} Hz [dB]", nominal_band_label(*b)))));
    for (label, r) in rows {
        let k = r.key_numbers();
        let g = r.ground.as_ref();
        let cells = [
            label.clone(),
            num(Some(r.scenario.speed), 3.6, 2),
            num(k.dip_depth_m, 1e3, 3),
            num(k.peak_force_n, 1e-3, 2),
            num(k.peak_to_static, 1.0, 3),
            num(Some(k.loss_of_contact_s), 1e3, 2),
            num(k.overall_level_db, 1.0, 2),
            k.highest_band.and_then(|(f, _)| band_number(f)).map(nominal_band_label).unwrap_or_default(),
            num(k.highest_band.map(|b| b.1), 1.0, 2),
            g.map(|g| format!("{:e}", g.reference_m_per_s)).unwrap_or_default(),
            r.cached.join(";"),
            num(r.timing_ms.get("total").copied(), 1.0, 1),
            num(k.fta_lv_max_vdb, 1.0, 2),
            num(k.mtvv_m_per_s2, 1.0, 6),
            num(k.vdv_day_m_per_s175, 1.0, 5),
            num(k.kb_fmax, 1.0, 4),
            num(k.plain_line_lv_vdb, 1.0, 2),
            num(k.crossing_excess_lv_db, 1.0, 2),
        ];
        let levels = bands.iter().map(|b| num(g.and_then(|g| g.band_hz.iter().zip(&g.total_db).find(|(f, _)| band_number(**f) == Some(*b)).map(|(_, l)| *l)), 1.0, 2));
        table.row(cells.into_iter().chain(levels));
    }
    table.finish()
}

/// A file named by an option (`--slices`, `--wheel-prw`), parsed by `parse`; its notes go to stderr.
fn import<T, E: std::fmt::Display>(path: &str, parse: impl FnOnce(&str) -> Result<slices::Imported<T>, E>) -> Result<T, Failure> {
    let text = std::fs::read_to_string(path).map_err(|e| invalid(format!("{path}: cannot read: {e}")))?;
    let imported = parse(&text).map_err(|e| invalid(format!("{path}: {e}")))?;
    imported.notes.iter().for_each(|n| eprintln!("note: {n}"));
    Ok(imported.value)
}

fn trajectory(t: Trajectory) -> Outcome {
    let mut scenario = load_or_default(t.file.as_deref())?;
    if let Some(path) = &t.slices {
        let dir = Path::new(path).parent().map(Path::to_path_buf).unwrap_or_default();
        let mut read_beside = |name: &str| std::fs::read_to_string(dir.join(name)).map_err(|e| e.to_string());
        let crossing = import(path, |text| slices::parse_slcs(text, slices::SliceUnits::Auto, &mut read_beside))?;
        scenario.crossing.geometry = CrossingGeometry::Slices(crossing);
    }
    if let Some(path) = &t.wheel_prw {
        let taping_m = t.taping_line_mm.unwrap_or(0.0) * 1e-3;
        scenario.wheel.profile = import(path, |text| simpack::wheel_from_prw(text, taping_m))?;
    }
    let errors = scenario.validate();
    if !errors.is_empty() {
        return Err(Failure::Invalid(field_lines(&errors)));
    }
    let g = geometry::stage(&scenario)?;
    if t.csv {
        Ok(trajectory_csv(&g))
    } else {
        json_line(&g)
    }
}

/// The geometry as a table in mm: x, trajectory, then gap and contact y per contact.
fn trajectory_csv(g: &GeometryOutput) -> String {
    let columns = |name: &String| ["gap", "contact_y", "rail_radius", "wheel_radius"].map(|q| format!("{name}_{q}_mm"));
    let mut table = CsvTable::new(["x_mm".to_string(), "trajectory_mm".to_string()].into_iter().chain(g.contacts.iter().flat_map(|c| columns(&c.name))));
    for (i, x) in g.x_m.iter().enumerate() {
        let mm = |v: &[f64]| v.get(i).copied().unwrap_or(f64::NAN) * 1e3;
        let contacts = g.contacts.iter().flat_map(|c| {
            [format!("{:.5}", mm(&c.gap_m)), format!("{:.3}", mm(&c.contact_y_m)), format!("{:.1}", mm(&c.rail_transverse_radius_m)), format!("{:.1}", mm(&c.wheel_transverse_radius_m))]
        });
        table.row([format!("{:.3}", x * 1e3), format!("{:.5}", mm(&g.trajectory_m))].into_iter().chain(contacts));
    }
    table.finish()
}

/// `crossvib timehistory`: the receiver time history of a run (stage 3), as JSON or a CSV table.
fn timehistory(file: Option<&str>, csv: bool) -> Outcome {
    let results = run_file(file)?;
    let Some(h) = results.ground.as_ref().and_then(|g| g.time_history.as_ref()) else {
        let why: Vec<&str> = results.warnings.iter().filter(|w| w.message.contains("time history")).map(|w| w.message.as_str()).collect();
        return Err(Failure::Internal(format!("no receiver time history {}", why.join("; "))));
    };
    if !csv {
        return json_line(h);
    }
    // The plain line's column only with `excitation.roughness` (the total includes it).
    let plain = !h.plain_line_m_per_s.is_empty();
    let columns = ["t_s", "velocity_m_per_s", "quasi_static_m_per_s", "dynamic_m_per_s", "acceleration_m_per_s2", "plain_line_m_per_s"];
    let mut table = CsvTable::new(columns[..if plain { 6 } else { 5 }].iter().map(|c| c.to_string()));
    for (i, t) in h.t_s.iter().enumerate() {
        let v = |x: &[f64]| format!("{:.6e}", x.get(i).copied().unwrap_or(f64::NAN));
        let row = [format!("{t:.6}"), v(&h.velocity_m_per_s), v(&h.quasi_static_m_per_s), v(&h.dynamic_m_per_s), v(&h.acceleration_m_per_s2), v(&h.plain_line_m_per_s)];
        table.row(row.into_iter().take(if plain { 6 } else { 5 }));
    }
    Ok(table.finish())
}

/// `crossvib report`: every validation check, the markdown report and its figures.
fn report(out: &Path, threads: Option<usize>) -> Outcome {
    let threads = threads.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1).min(4));
    let ctx = validation::Context::default();
    if !ctx.has_testbank() {
        eprintln!("note: CONTACT's test bank is absent; the checks that need it are skipped");
    }
    let results = validation::run_all(&ctx, threads);
    let dir_name = "validation";
    let report = validation::report::build(&results, dir_name).map_err(|e| Failure::Internal(format!("drawing the figures: {e}")))?;
    let fig_dir = out.parent().unwrap_or(Path::new(".")).join(dir_name);
    // Only the figures the previous report listed in its manifest go (a foreign file stays).
    validation::report::write(&report, out, &fig_dir).map_err(invalid)?;
    let failed: Vec<&str> = results.iter().filter(|r| r.verdict == validation::Verdict::Fail).map(|r| r.check.id).collect();
    let skipped = results.iter().filter(|r| matches!(r.verdict, validation::Verdict::Skipped(_))).count();
    let not_met = results.iter().filter(|r| matches!(r.verdict, validation::Verdict::NotMet(_))).count();
    eprintln!(
        "{}: {} checks, {} failed, {not_met} not met (see its \"Not met\" section), {skipped} skipped; {} figures in {}",
        out.display(),
        results.len(),
        failed.len(),
        report.figures.len(),
        fig_dir.display()
    );
    if failed.is_empty() {
        Ok(String::new())
    } else {
        Err(Failure::Internal(format!("{} check(s) failed: {}", failed.len(), failed.join(", "))))
    }
}
