//! The receiver map with a building (issue 22): a map point's metric "as if this building stood
//! here" against single runs with the receiver moved to the point, by each transfer method.

use super::{sig, Check, Context, Needs, Outcome, Stage};
use crate::chain::Chain;
use crate::ground::map::MapGrid;
use crate::scenario::{BuildingMethod, Scenario};
use crossvib::building::presets::BUILDING_PRESETS;

pub(super) static CHECKS: &[Check] = &[Check {
    id: "map-building-single-receiver",
    stage: Stage::Assessment,
    title: "Receiver map with a building: a point's indoor metric against a single run with the receiver there, by each method",
    reference: "the apartment block preset by E DIN 45672-3, FTA and the physical method; KB_Fmax and FTA L_V from `map --metric` at 8, 16 and 32 m against the single run's indoor assessment with receiver.distance moved there (by the physical method each with its own footprint average: the map's from its span of wavenumbers, the single run's from its receiver's), and that the map's results carry no warning about the building",
    tolerance: "table methods within 0.1 dB (achieved 0.08 dB at 8 m: a map point's record has no room for the floor's ringing); physical within 0.07 dB (achieved 0.058 dB at 16 m: the map's span of wavenumbers against the single receiver's)",
    needs: Needs::Nothing,
    run: map_building,
}];

fn map_building(_: &Context) -> Result<Outcome, String> {
    let preset = BUILDING_PRESETS.iter().find(|p| p.key == "apartment_block_concrete").ok_or("no apartment block preset")?;
    let distances = [8.0, 16.0, 32.0];
    let keys = ["din4150_kb_fmax", "fta_lv_max_vdb"];
    let mut chain = Chain::default();
    let (mut table, mut physical) = (0.0f64, 0.0f64);
    let mut details = Vec::new();
    let mut quiet = true;
    for method in [BuildingMethod::Din45672_3, BuildingMethod::Fta, BuildingMethod::Physical] {
        let mut s = Scenario::default();
        let mut b = (preset.building)();
        b.method = method;
        s.receiver.building = Some(b);
        let grid = MapGrid::with_receiver(vec![s.receiver.along_track], distances.to_vec(), &s);
        for key in keys {
            let (run, map) = chain.map_only(&s, &grid, Some(key), &mut |_| {}).map_err(|e| e.to_string())?;
            quiet &= !run.warnings.iter().any(|w| w.stage == "map");
            let m = map.metric.as_ref().ok_or("no metric grid")?;
            let mut line = Vec::new();
            for &d in &distances {
                let iy = map.y_m.iter().position(|&y| (y - d).abs() < 1e-9).ok_or("no grid row at the distance")?;
                let got = m.values[iy][0];
                let mut at = s.clone();
                at.receiver.distance = d;
                let r = chain.run(&at, &mut |_| {}).map_err(|e| e.to_string())?;
                let want = r.assessment.as_ref().and_then(|a| a.value(key)).ok_or("the single run has no indoor metric")?;
                let e = crate::assessment::metric_error_db(&m.unit, got, want);
                if method == BuildingMethod::Physical {
                    physical = physical.max(e);
                } else {
                    table = table.max(e);
                }
                line.push(format!("{d} m: map {}, single {} ({} dB)", sig(got, 4), sig(want, 4), sig(e, 2)));
            }
            details.push(format!("{} {key} [{}]: {}", crossvib::building::method_key(method), m.unit, line.join("; ")));
        }
    }
    let pass = table < 0.1 && physical < 0.07 && quiet;
    let mut o = Outcome::new(format!("table methods at most {} dB off the single runs, the physical method {} dB", sig(table, 2), sig(physical, 2)), pass);
    for d in details {
        o = o.detail(d);
    }
    if !quiet {
        o = o.detail("the map's results carry a warning");
    }
    Ok(o.detail("a map point's floor record has no room for the floor's ringing (it wraps onto the quiet lead-in) and its bands come from its own record; the single run pads the record by 1 s"))
}
