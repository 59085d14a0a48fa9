//! The wheel flat on the map (issue 25): a grid point whose impacts are centred on it is the
//! single run with the receiver moved there (`ground::map_flat`).

use super::{sig, Check, Context, Needs, Outcome, Stage};
use crate::chain::Chain;
use crate::ground::map::{point_scenario, MapGrid};
use crate::scenario::presets;
use crate::signal::energy_sum_db;

pub(super) static CHECKS: &[Check] = &[Check {
    id: "map-wheel-flat-single-receiver",
    stage: Stage::Ground,
    title: "Receiver map of a wheel flat: a grid point whose impacts are centred on it is the single run with the receiver moved there",
    reference: "single runs of the whole chain (the 50 mm flat at 80 km/h) with the receiver moved to seven grid points: both sides, 8 to 64 m (14 to 52 impacts), at x = 0 where the count is odd as the receiver's 19, and x = 2.5 C where it is even; their ground.total_db and assessment L_V,max (fta_lv_max_vdb)",
    tolerance: "from 16 m on: overall within 0.005 dB (0.0025 achieved), bands within 30 dB of the top within 0.1 dB (0.086), L_V,max within 0.005 dB (0.003); at 8 m, the map's near-track field (map-plain-line-single-receiver's crossing alone agrees to 0.7 dB per band there; a grid reaching 4 m changes nothing): overall within 0.1 dB (0.088), bands within 0.6 dB (0.58), L_V,max within 0.1 dB (0.091)",
    needs: Needs::Nothing,
    run: flat_points,
}];

const METRIC: &str = "fta_lv_max_vdb";

fn flat_points(_: &Context) -> Result<Outcome, String> {
    let s = presets::find("wheel-flat-50mm-80kmh").ok_or("no preset wheel-flat-50mm-80kmh")?.scenario();
    let c = s.excitation.wheel_flat.revolution_length(s.vehicle.wheel_radius);
    let x_r = s.receiver.along_track;
    let (odd, even, off) = (x_r, x_r + 2.5 * c, x_r + 0.25 * c);
    let grid = MapGrid::with_receiver(vec![odd, off, even], vec![-64.0, -32.0, -16.0, -8.0, 8.0, 32.0, 64.0], &s);
    let mut chain = Chain::default();
    let (_, map) = chain.run_map_metric(&s, &grid, Some(METRIC), &mut |_| {}).map_err(|e| e.to_string())?;
    let metric = map.metric.as_ref().ok_or("the map has no metric")?;
    // Worst differences [overall, band, L_V,max]: at 8 m, and from 16 m on.
    let (mut near, mut far) = ([0.0f64; 3], [0.0f64; 3]);
    let mut lines = Vec::new();
    let single_at = |chain: &mut Chain, x: f64, y: f64| -> Result<(f64, Vec<f64>, f64), String> {
        let r = chain.run(&point_scenario(&s, x, y), &mut |_| {}).map_err(|e| e.to_string())?;
        let g = r.ground.as_ref().ok_or("no ground output")?;
        let v = r.assessment.as_ref().and_then(|a| a.value(METRIC)).ok_or("no L_V,max in the single run")?;
        Ok((energy_sum_db(&g.total_db), g.total_db.clone(), v))
    };
    for (x, y) in [(odd, 16.0), (odd, -16.0), (even, 8.0), (even, -8.0), (even, 32.0), (even, -32.0), (even, 64.0)] {
        let impacts = crate::ground::discrete::impact_count(&point_scenario(&s, x, y));
        let (o, bands, v) = single_at(&mut chain, x, y)?;
        let (iy, ix) = grid.nearest(x, y);
        let top = bands.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let band = bands.iter().zip(&map.band_levels_db[iy][ix]).filter(|(a, _)| **a > top - 30.0).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let worst = if y.abs() < 10.0 { &mut near } else { &mut far };
        for (w, e) in worst.iter_mut().zip([(map.levels_db[iy][ix] - o).abs(), band, (metric.values[iy][ix] - v).abs()]) {
            *w = w.max(e);
        }
        lines.push(format!(
            "x = {} m, y = {} m ({impacts} impacts): map {} dB (single {}), bands within {} dB, L_V,max {} VdB (single {})",
            sig(x, 3),
            sig(y, 3),
            sig(map.levels_db[iy][ix], 5),
            sig(o, 5),
            sig(band, 2),
            sig(metric.values[iy][ix], 5),
            sig(v, 5)
        ));
    }
    // Off centre the map keeps the track's impact sites, the single run recentres them.
    let (o, _, _) = single_at(&mut chain, off, 16.0)?;
    let (iy, ix) = grid.nearest(off, 16.0);
    let pass = far[0] < 0.005 && far[1] < 0.1 && far[2] < 0.005 && near[0] < 0.1 && near[1] < 0.6 && near[2] < 0.1;
    let parts = |w: &[f64; 3]| format!("overall {} dB, bands {} dB, L_V,max {} dB", sig(w[0], 2), sig(w[1], 2), sig(w[2], 2));
    let mut out = Outcome::new(format!("largest differences from 16 m on: {}; at 8 m: {}", parts(&far), parts(&near)), pass);
    for l in lines {
        out = out.detail(l);
    }
    Ok(out.detail(format!(
        "a quarter revolution off centre (x = {} m, y = 16 m) the map's impacts sit where the track's are, the single run's are centred on its receiver: map {} dB, single run {} dB; the map's level repeats every C = {} m along the track",
        sig(off, 3),
        sig(map.levels_db[iy][ix], 5),
        sig(o, 5),
        sig(c, 4)
    )))
}
