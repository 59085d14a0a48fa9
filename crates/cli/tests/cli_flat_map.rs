//! `crossvib map` with a wheel flat (issue 25): the impacts sit at fixed track positions a
//! revolution C apart, centred on the scenario's receiver, so the map there is the single run and
//! the level repeats every C along the track.

mod common;
use common::{crossvib, text};

fn grid(v: &serde_json::Value, key: &str) -> Vec<Vec<f64>> {
    serde_json::from_value(v[key].clone()).unwrap_or_else(|e| panic!("{key}: {e}"))
}

/// The revolution length of the preset's new 50 mm flat on the 0.46 m wheel [m]: the circumference
/// with the flat's arc replaced by its chord.
fn revolution() -> f64 {
    let (r, l) = (0.46f64, 0.05f64);
    2.0 * std::f64::consts::PI * r - 2.0 * r * (0.5 * l / r).asin() + l
}

#[test]
fn a_wheel_flat_maps_its_receiver_as_the_single_run_and_repeats_with_the_revolution() {
    let sc = text(&crossvib(&["preset", "wheel-flat-50mm-80kmh"], None).stdout);
    let c = revolution();
    let xs = format!("{}:{}:3", -c, c);
    let o = crossvib(&["map", "-", "--x", &xs, "--y", "-16:16:2", "--metric", "fta_lv_max_vdb"], Some(&sc));
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let r = &v["receiver"];
    let (m, s) = (r["map_overall_db"].as_f64().unwrap(), r["single_run_overall_db"].as_f64().unwrap());
    assert!((m - s).abs() < 0.02, "map {m} vs single {s}");
    let (m, s) = (r["map_metric"].as_f64().unwrap(), r["single_run_metric"].as_f64().unwrap());
    assert!((m - s).abs() < 0.05, "L_V,max: map {m} vs single {s}");
    // x = −C, 0, C: one level per row, on both sides (the sides differ).
    let levels = grid(&v, "levels_db");
    for row in &levels {
        assert_eq!(row.len(), 3);
        assert!(row.iter().all(|l| (l - row[1]).abs() < 1e-6), "{row:?}");
    }
    assert!((levels[0][1] - levels[1][1]).abs() > 0.1, "{levels:?}");
}
