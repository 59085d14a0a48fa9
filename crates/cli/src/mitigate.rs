//! `crossvib mitigate`: measures against a baseline (study::mitigate) as JSON, CSV or text.

use super::{invalid, load_or_default, write_or_print, Failure, Outcome};
use crossvib::chain::Chain;
use crossvib::plots::csv::{fixed, CsvTable};
use crossvib::signal::Band;
use crossvib::study::mitigate::{self as mit, Measure, MitigationOutput, Mode};

#[derive(clap::Args)]
pub struct Mitigate {
    #[arg(help = super::FILE)]
    file: Option<String>,
    /// A measure: a preset (`--list`) or PATH=VALUE[,PATH=VALUE..], once per measure
    #[arg(long, value_name = "PRESET|PATH=V,..", value_parser = mit::parse_measure)]
    measure: Vec<Measure>,
    /// fast: the baseline's equivalent roughness through the measure's track (track measures);
    /// full: every stage rerun
    #[arg(long, value_name = "fast|full", default_value = "fast", value_parser = mode)]
    mode: Mode,
    /// The metric to rank by: overall_insertion_loss or an assessment metric key
    #[arg(long, value_name = "METRIC", default_value = "fta_lv_max_vdb")]
    rank_by: String,
    /// The measure presets, one per line (key, label, parameters), and nothing else
    #[arg(long)]
    list: bool,
    /// Insertion loss per band as CSV
    #[arg(long, conflicts_with = "text")]
    csv: bool,
    /// A text summary: ranking, criteria before and after
    #[arg(long)]
    text: bool,
    /// Write the output to OUT
    #[arg(short, long, value_name = "OUT")]
    output: Option<String>,
}

fn mode(text: &str) -> Result<Mode, String> {
    match text {
        "fast" => Ok(Mode::Fast),
        "full" => Ok(Mode::Full),
        _ => Err(format!("`{text}` is neither fast nor full")),
    }
}

pub fn mitigate(m: Mitigate) -> Outcome {
    if m.list {
        return Ok(mit::PRESETS.iter().map(|p| format!("{}\t{}\t{}\n", p.key, p.label, p.description)).collect());
    }
    if m.measure.is_empty() {
        return Err(invalid("--measure: name at least one measure (crossvib mitigate --list shows the presets)"));
    }
    let base = load_or_default(m.file.as_deref())?;
    // Every measure is checked before anything runs.
    let problems: Vec<String> = m.measure.iter().filter_map(|x| x.apply(&base).err().map(|e| format!("--measure {}: {e}", x.name))).collect();
    if !problems.is_empty() {
        return Err(Failure::Invalid(problems));
    }
    let out = mit::run(&mut Chain::default(), &base, &m.measure, m.mode, &m.rank_by).map_err(|e| match e {
        crossvib::error::ChainError::Stage { stage, message } if stage == "mitigation" && message.starts_with("rank_by") => invalid(format!("--rank-by: {}", message.trim_start_matches("rank_by: "))),
        e => Failure::from(e),
    })?;
    let text = if m.csv {
        csv(&out)
    } else if m.text {
        text(&out)
    } else {
        serde_json::to_string(&out)? + "\n"
    };
    write_or_print(m.output.as_deref(), text)
}

/// Band, baseline level, then each measure's IL [dB].
fn csv(o: &MitigationOutput) -> String {
    let mut header = vec!["band [Hz]".to_string(), "baseline [dB]".to_string()];
    header.extend(o.measures.iter().map(|m| format!("IL {} [dB]", m.name)));
    let mut t = CsvTable::new(header);
    for (i, f) in o.band_hz.iter().enumerate() {
        let mut row = vec![Band::containing(*f).label(), fixed(o.baseline_total_db[i], 2)];
        row.extend(o.measures.iter().map(|m| m.insertion_loss_db.get(i).map_or(String::new(), |v| fixed(*v, 2))));
        t.row(row);
    }
    t.finish()
}

fn text(o: &MitigationOutput) -> String {
    let mut s = format!("Ranking by {} (reduction, best first):\n", o.rank_by);
    for (i, r) in o.ranking.iter().enumerate() {
        s += &format!("  {}. {}: {} {}\n", i + 1, r.name, fixed(r.reduction, 1), r.unit);
    }
    for m in &o.measures {
        s += &format!("\n{} ({:?} mode): overall IL {} dB\n", m.name, m.mode, fixed(m.overall_insertion_loss_db, 1));
        for c in &m.criteria {
            let verdict = |met: bool| if met { "met" } else { "NOT met" };
            let after = if c.check_after == c.check { String::new() } else { format!(" (after: {})", c.check_after) };
            s += &format!(
                "  {} {}{after}: {} -> {} {} (limit {} -> {}), {} -> {}\n",
                c.standard,
                c.check,
                fixed(c.value_before, 2),
                fixed(c.value_after, 2),
                c.unit,
                fixed(c.limit, 2),
                fixed(c.limit_after, 2),
                verdict(c.met_before),
                verdict(c.met_after)
            );
        }
        for w in &m.warnings {
            s += &format!("  warning: {w}\n");
        }
    }
    s
}
