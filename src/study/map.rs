//! `crossvib map`'s output, shared by the CLI and the Python package: the levels on a plan-view
//! grid of receivers (one wavenumber–frequency solution, [`Chain::run_map_metric`]), the single
//! run at the scenario's receiver beside them, the level against distance and where a limit is
//! first met.

use crate::assessment::map::DistanceCurves;
use crate::chain::Chain;
use crate::error::ChainError;
use crate::ground::map::{both_sides, MapGrid, VibrationMap};

/// What to map: grid coordinates [m] (`None`: [`MapGrid::default_for`]; distances `y` all
/// positive stand for both sides), a one-third-octave band [Hz] to map too, a limit [dB] (default:
/// `assessment.level_criterion_db`) and an assessment metric's key.
#[derive(Debug, Clone, Default)]
pub struct MapRequest {
    pub x_m: Option<Vec<f64>>,
    pub y_m: Option<Vec<f64>>,
    pub band_hz: Option<f64>,
    pub limit_db: Option<f64>,
    pub metric: Option<String>,
}

/// Why a map was not made.
#[derive(Debug)]
pub enum MapError {
    /// The scenario or the grid was refused, or a stage failed.
    Chain(ChainError),
    /// The band asked for is not among the map's bands (the reason, for `--band: reason`).
    Band(String),
}

impl From<ChainError> for MapError {
    fn from(e: ChainError) -> Self {
        MapError::Chain(e)
    }
}

/// The map of `request` on `scenario` as `crossvib map` writes it (JSON), and the map itself.
pub fn report(chain: &mut Chain, scenario: &crate::scenario::Scenario, request: &MapRequest) -> Result<(serde_json::Value, VibrationMap), MapError> {
    let limit = request.limit_db.or(scenario.assessment.level_criterion_db);
    let default = MapGrid::default_for(scenario);
    let x = request.x_m.clone().unwrap_or_else(|| default.x_m.clone());
    let y = match &request.y_m {
        // A range of distances on one side only stands for both sides.
        Some(y) if y.iter().all(|&v| v > 0.0) => both_sides(y),
        Some(y) => y.clone(),
        None => default.y_m.clone(),
    };
    let grid = MapGrid::with_receiver(x, y, scenario);
    let (results, map) = chain.run_map_metric(scenario, &grid, request.metric.as_deref(), &mut |_| {})?;
    let band_grid = match request.band_hz {
        Some(b) => Some(map.band_grid(b).ok_or_else(|| MapError::Band(format!("no one-third-octave band at {b} Hz in {:?}", map.band_hz)))?),
        None => None,
    };
    let band_index = request.band_hz.and_then(|b| map.band_index(b));
    let single = results.ground.as_ref().map(|g| crate::signal::energy_sum_db(&g.total_db));
    let single_metric = map.metric.as_ref().and_then(|m| results.assessment.as_ref()?.value(&m.key));
    let (iy, ix) = map.receiver_index;
    let curves = map.distance_curves();
    let first_met: Vec<serde_json::Value> = match limit {
        Some(l) => curves.iter().map(|c| serde_json::json!({ "side": c.side, "limit_db": l, "distance_m": c.first_met(&c.overall_db, l) })).collect(),
        None => vec![],
    };
    let json = serde_json::json!({
        "x_m": map.x_m,
        "y_m": map.y_m,
        "levels_db": map.levels_db,
        "quasi_static_db": map.quasi_static_db,
        "dynamic_db": map.dynamic_db,
        "band_hz": band_index.map(|ib| map.band_hz[ib]),
        "band_levels_db": band_grid,
        "noise_limited": map.noise_limited,
        "band_noisy": band_index.map(|ib| map.noisy_bands.iter().map(|r| r.iter().map(|p| p[ib]).collect::<Vec<_>>()).collect::<Vec<_>>()),
        "reference_m_per_s": map.reference_m_per_s,
        "averaging_time_s": map.averaging_time_s,
        "receiver": {
            "x_m": map.x_m[ix], "y_m": map.y_m[iy], "index": [iy, ix],
            "map_overall_db": map.levels_db[iy][ix], "single_run_overall_db": single,
            "map_metric": map.metric.as_ref().map(|m| m.values[iy][ix]), "single_run_metric": single_metric,
        },
        "metric": map.metric,
        "distance_curves": curves,
        "first_met": first_met,
        "timing_ms": results.timing_ms,
    });
    let mut json = json;
    if let (Some(pl), Some(o)) = (&map.plain_line, json.as_object_mut()) {
        plain_line_fields(o, pl, band_index, &results, (iy, ix));
    }
    Ok((json, map))
}

/// With `excitation.roughness`: the plain line, the crossing alone and the excess beside the
/// combination (`levels_db`), their grids of the band asked for, the metrics' parts, and the single
/// run's overall excess beside the map's at the receiver.
fn plain_line_fields(o: &mut serde_json::Map<String, serde_json::Value>, pl: &crate::ground::map_plain_line::PlainLineMap, band: Option<usize>, results: &crate::results::Results, (iy, ix): (usize, usize)) {
    use serde_json::json;
    let of_band = |g: &Vec<Vec<Vec<f64>>>| band.map(|b| g.iter().map(|r| r.iter().map(|p| p[b]).collect::<Vec<_>>()).collect::<Vec<_>>());
    o.insert("plain_line_levels_db".into(), json!(pl.plain_line_levels_db));
    o.insert("crossing_only_levels_db".into(), json!(pl.crossing_only_levels_db));
    o.insert("crossing_excess_db".into(), json!(pl.crossing_excess_db));
    o.insert("fta_special_trackwork_db".into(), json!(pl.fta_special_trackwork_db));
    o.insert("plain_line_band_levels_db".into(), json!(of_band(&pl.plain_line_band_levels_db)));
    o.insert("crossing_only_band_levels_db".into(), json!(of_band(&pl.crossing_only_band_levels_db)));
    o.insert("crossing_excess_band_db".into(), json!(of_band(&pl.crossing_excess_band_db)));
    o.insert("plain_line_metrics".into(), json!(pl.metrics));
    let single = results.plain_line.as_ref().map(|p| crate::signal::energy_sum_db(&p.total_db) - crate::signal::energy_sum_db(&p.plain_line_db));
    if let Some(r) = o.get_mut("receiver").and_then(|r| r.as_object_mut()) {
        r.insert("map_crossing_excess_db".into(), json!(pl.crossing_excess_db[iy][ix]));
        r.insert("single_run_crossing_excess_db".into(), json!(single));
    }
}
