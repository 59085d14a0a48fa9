//! `crossvib map` (a module of the `crossvib` binary): a plan-view grid of receivers from one
//! wavenumber–frequency solution (issue 12), as JSON or a long CSV table.

use super::{finite, invalid, load_or_default, spaced, Outcome};
use crossvib::chain::Chain;
use crossvib::ground::map::VibrationMap;
use crossvib::plots::csv::{fixed, shortest, CsvTable};

/// Grid coordinates [m] from one `FROM:TO:N` (a plain `Vec` would be a repeated option to clap).
type Coordinates = Vec<f64>;

#[derive(clap::Args)]
pub struct Map {
    #[arg(help = super::FILE)]
    file: Option<String>,
    /// Receivers along the track [m], the crossing at 0 [default: -40:40:21]
    #[arg(long, value_name = "FROM:TO:N", allow_hyphen_values = true, value_parser = |v: &str| spaced(v, 1..=200, false))]
    x: Option<Coordinates>,
    /// Distances from the track's centre line [m], log-spaced with `log` [default: 4:100:15log]
    #[arg(long, value_name = "FROM:TO:N[log]", allow_hyphen_values = true, value_parser = |v: &str| spaced(v, 1..=200, true))]
    y: Option<Coordinates>,
    /// A one-third-octave band [Hz] to map too
    #[arg(long, value_name = "HZ", allow_hyphen_values = true, value_parser = finite)]
    band: Option<f64>,
    /// A limit [dB]: where the overall level is first at or below it (default: the scenario's
    /// assessment.level_criterion_db)
    #[arg(long, value_name = "DB", allow_hyphen_values = true, value_parser = finite)]
    limit: Option<f64>,
    /// An assessment metric to map too, by its key (e.g. fta_lv_max_vdb, iso2631_mtvv_m_per_s2,
    /// din4150_kb_fmax, ppv_mm_per_s): each point's time history assessed as a single run's
    #[arg(long, value_name = "KEY")]
    metric: Option<String>,
    /// One CSV row per point, with every band
    #[arg(long)]
    csv: bool,
}

pub fn map(args: Map) -> Outcome {
    use crossvib::study::map::{report, MapError, MapRequest};
    let Map { file, x, y, band, limit, metric, csv } = args;
    let scenario = load_or_default(file.as_deref())?;
    let request = MapRequest { x_m: x, y_m: y, band_hz: band, limit_db: limit, metric };
    let (json, map) = report(&mut Chain::default(), &scenario, &request).map_err(|e| match e {
        MapError::Chain(e) => e.into(),
        MapError::Band(why) => invalid(format!("--band: {why}")),
    })?;
    if csv {
        return Ok(map_csv(&map));
    }
    super::json_line(&json)
}

/// One row per point: x, y, side, overall, quasi-static and dynamic overall, every band; with the
/// plain line, its overall level, the crossing alone's and the excess (and the metric's) too.
fn map_csv(map: &VibrationMap) -> String {
    let bands = map.band_hz.iter().map(|f| format!("band_{}_hz_db", crossvib::signal::Band::containing(*f).label()));
    // The metric's column after the overall levels, named by its key.
    let metric = map.metric.as_ref();
    let plain = map.plain_line.as_ref();
    let plain_columns = ["plain_line_db", "crossing_only_db", "crossing_excess_db", "fta_special_trackwork_db"].map(String::from);
    let metric_excess = plain.and_then(|p| p.metrics.first());
    let excess_columns = metric_excess.map(|m| ["crossing_only", "plain_line", "excess_db"].map(|p| format!("{}_{p}", m.key)));
    let columns = ["x_m", "y_m", "side", "overall_db", "quasi_static_db", "dynamic_db", "noise_limited"].map(String::from).into_iter();
    let columns = columns.chain(metric.map(|m| m.key.clone())).chain(plain.map(|_| plain_columns).into_iter().flatten()).chain(excess_columns.into_iter().flatten());
    let mut table = CsvTable::new(columns.chain(bands));
    for (iy, &y) in map.y_m.iter().enumerate() {
        // The side as the Results JSON names it.
        let side = serde_json::to_value(crossvib::scenario::ReceiverSide::of(y)).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default();
        for (ix, &x) in map.x_m.iter().enumerate() {
            let overall = [map.levels_db[iy][ix], map.quasi_static_db[iy][ix], map.dynamic_db[iy][ix]].map(|l| fixed(l, 3));
            let cells = [x.to_string(), y.to_string(), side.clone()].into_iter().chain(overall).chain([map.noise_limited[iy][ix].to_string()]);
            let cells = cells.chain(metric.map(|m| shortest(m.values[iy][ix])));
            let plain_cells = plain.map(|p| [p.plain_line_levels_db[iy][ix], p.crossing_only_levels_db[iy][ix], p.crossing_excess_db[iy][ix], p.fta_special_trackwork_db[iy][ix]].map(|l| fixed(l, 3)));
            let excess_cells = metric_excess.map(|m| [m.crossing_only[iy][ix], m.plain_line[iy][ix], m.excess_db[iy][ix]].map(shortest));
            let cells = cells.chain(plain_cells.into_iter().flatten()).chain(excess_cells.into_iter().flatten());
            table.row(cells.chain(map.band_levels_db[iy][ix].iter().map(|l| fixed(*l, 3))));
        }
    }
    table.finish()
}
