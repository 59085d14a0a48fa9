//! Checks of the map beyond the crossing (issue 25 items 2 and 5): with the plain line's roughness a
//! grid point carries the single run's plain line, crossing alone, both and excess; a rail joint
//! away from x = 0 is mapped where it is.

use super::{sig, Check, Context, Needs, Outcome, Stage};
use crate::chain::Chain;
use crate::ground::map::{point_scenario, MapGrid};
use crate::scenario::presets;
use crate::signal::energy_sum_db;

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "map-plain-line-single-receiver",
        stage: Stage::Ground,
        title: "Receiver map with the plain line: each grid point's plain line, crossing alone, both and excess are the single run's",
        reference: "single runs of the whole chain (the ISO 3095 preset) with the receiver moved to five grid points: both sides, 8 to 40 m, x from −20 to 30 m; their plain_line.plain_line_db, crossing_only_db, total_db (= ground.total_db) and crossing_excess_db",
        tolerance: "overall: the plain line within 0.02 dB, the crossing alone and both within 0.05 dB, the overall excess within 0.05 dB; bands within 30 dB of each part's top: the plain line and both within 0.15 dB, the crossing alone within 0.7 dB (it is the map without roughness, whose agreement at 8 m on the plain-rail side is that; map-single-receiver checks it at the presets' receivers), the excess per band within 0.15 dB",
        needs: Needs::Nothing,
        run: plain_line_points,
    },
    Check {
        id: "map-rail-joint-position",
        stage: Stage::Ground,
        title: "Receiver map of a rail joint away from x = 0: the source is at the joint, the map's x the track's",
        reference: "single runs of the dipped joint moved to x = 12 m with the receiver at grid points on both sides (stage 3 places the receiver relative to the joint); the map of the joint at x = 0 on the grid shifted by −12 m",
        tolerance: "the points within 0.08 dB of the single runs (0.06 achieved 8 m from the joint, the grid's nearest distance; map-single-receiver's 0.05 dB is at the presets' 16 m); the shifted map identical to 1e-6 dB",
        needs: Needs::Nothing,
        run: joint_position,
    },
];

fn plain_line_points(_: &Context) -> Result<Outcome, String> {
    let s = presets::find("plain-line-iso3095").ok_or("no preset plain-line-iso3095")?.scenario();
    let grid = MapGrid::with_receiver(vec![-20.0, 0.0, 30.0], vec![-40.0, -8.0, 8.0, 40.0], &s);
    let mut chain = Chain::default();
    let (_, map) = chain.run_map(&s, &grid, &mut |_| {}).map_err(|e| e.to_string())?;
    let pl = map.plain_line.as_ref().ok_or("the map has no plain line")?;
    // Worst overall per part (plain line, crossing alone, both, excess), worst band, worst band excess.
    let (mut overall, mut band, mut band_excess) = ([0.0f64; 4], [0.0f64; 3], 0.0f64);
    let mut out_lines = Vec::new();
    for (x, y) in [(-20.0, -8.0), (30.0, 8.0), (0.0, -40.0), (30.0, 40.0), (0.0, 16.0)] {
        let single = chain.run(&point_scenario(&s, x, y), &mut |_| {}).map_err(|e| e.to_string())?;
        let p = single.plain_line.as_ref().ok_or("the single run has no plain line")?;
        let (iy, ix) = grid.nearest(x, y);
        let parts = [
            (pl.plain_line_levels_db[iy][ix], &p.plain_line_db, &pl.plain_line_band_levels_db[iy][ix]),
            (pl.crossing_only_levels_db[iy][ix], &p.crossing_only_db, &pl.crossing_only_band_levels_db[iy][ix]),
            (map.levels_db[iy][ix], &p.total_db, &map.band_levels_db[iy][ix]),
        ];
        for (k, (m, single_bands, m_bands)) in parts.into_iter().enumerate() {
            overall[k] = overall[k].max((m - energy_sum_db(single_bands)).abs());
            let top = single_bands.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let e = single_bands.iter().zip(m_bands).filter(|(a, _)| **a > top - 30.0).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            band[k] = band[k].max(e);
        }
        let excess = energy_sum_db(&p.total_db) - energy_sum_db(&p.plain_line_db);
        overall[3] = overall[3].max((pl.crossing_excess_db[iy][ix] - excess).abs());
        band_excess = p.crossing_excess_db.iter().zip(&pl.crossing_excess_band_db[iy][ix]).map(|(a, b)| (a - b).abs()).fold(band_excess, f64::max);
        out_lines.push(format!(
            "x = {} m, y = {} m: plain line {} dB (single {}), crossing alone {} dB (single {}), both {} dB (single {}), excess {} dB (single {}); FTA's adjustment +{} dB",
            sig(x, 3),
            sig(y, 3),
            sig(pl.plain_line_levels_db[iy][ix], 5),
            sig(energy_sum_db(&p.plain_line_db), 5),
            sig(pl.crossing_only_levels_db[iy][ix], 5),
            sig(energy_sum_db(&p.crossing_only_db), 5),
            sig(map.levels_db[iy][ix], 5),
            sig(energy_sum_db(&p.total_db), 5),
            sig(pl.crossing_excess_db[iy][ix], 3),
            sig(excess, 3),
            pl.fta_special_trackwork_db[iy][ix]
        ));
    }
    let pass = overall[0] < 0.02 && overall[1] < 0.05 && overall[2] < 0.05 && overall[3] < 0.05 && band[0] < 0.15 && band[1] < 0.7 && band[2] < 0.15 && band_excess < 0.15;
    let value = format!(
        "largest differences: overall plain line {} dB, crossing alone {} dB, both {} dB, excess {} dB; bands: plain line {} dB, crossing alone {} dB, both {} dB; band excess {} dB",
        sig(overall[0], 2),
        sig(overall[1], 2),
        sig(overall[2], 2),
        sig(overall[3], 2),
        sig(band[0], 2),
        sig(band[1], 2),
        sig(band[2], 2),
        sig(band_excess, 2)
    );
    let mut out = Outcome::new(value, pass);
    for l in out_lines {
        out = out.detail(l);
    }
    Ok(out.detail("the plain line's level is the same at every x of a row (its passage energy is the line integral over the whole track); the map computes its along-track products once per distance from its own distance kernels, and its band energies once per distance and side"))
}

fn joint_position(_: &Context) -> Result<Outcome, String> {
    let mut s = presets::find("dipped-joint").ok_or("no preset dipped-joint")?.scenario();
    s.excitation.rail_joint.position_m = 12.0;
    let grid = MapGrid::with_receiver(vec![-8.0, 12.0, 32.0], vec![-16.0, 8.0], &s);
    let mut chain = Chain::default();
    let (_, map) = chain.run_map(&s, &grid, &mut |_| {}).map_err(|e| e.to_string())?;
    let (mut worst, mut lines) = (0.0f64, Vec::new());
    for (x, y) in [(32.0, 8.0), (-8.0, -16.0), (12.0, 8.0)] {
        let single = chain.run(&point_scenario(&s, x, y), &mut |_| {}).map_err(|e| e.to_string())?;
        let overall = energy_sum_db(&single.ground.ok_or("no ground output")?.total_db);
        let (iy, ix) = grid.nearest(x, y);
        worst = worst.max((map.levels_db[iy][ix] - overall).abs());
        lines.push(format!("x = {} m, y = {} m ({} m from the joint): map {} dB, single run {} dB", sig(x, 3), sig(y, 3), sig(x - 12.0, 3), sig(map.levels_db[iy][ix], 5), sig(overall, 5)));
    }
    let mut at_zero = s.clone();
    at_zero.excitation.rail_joint.position_m = 0.0;
    let shifted = MapGrid { x_m: grid.x_m.iter().map(|x| x - 12.0).collect(), y_m: grid.y_m.clone() };
    let (_, zero) = chain.run_map(&at_zero, &shifted, &mut |_| {}).map_err(|e| e.to_string())?;
    let shift = map.levels_db.iter().flatten().zip(zero.levels_db.iter().flatten()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let mut out = Outcome::new(format!("largest difference from the single runs {} dB; from the shifted map of the joint at 0 {} dB", sig(worst, 2), sig(shift, 2)), worst < 0.08 && shift < 1e-6);
    for l in lines {
        out = out.detail(l);
    }
    Ok(out)
}
