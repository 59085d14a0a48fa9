//! `crossvib map` with the plain line (issue 25 items 2 and 4): a roughness scenario or
//! `--roughness FILE.csv` maps the plain line, the crossing alone and the excess beside the
//! combination, as JSON (band grids under `--band`, the metric's parts under `--metric`) and CSV.

mod common;
use common::{crossvib, text};

fn grid(v: &serde_json::Value, key: &str) -> Vec<Vec<f64>> {
    serde_json::from_value(v[key].clone()).unwrap_or_else(|e| panic!("{key}: {e}"))
}

/// The JSON's new grids: the combination is the energy sum of the crossing alone and the plain
/// line's dynamic part, so it is at least each of them; the excess is the combination minus the
/// plain line; the receiver's excess is the single run's; the band grids come with `--band`.
#[test]
fn a_roughness_scenario_maps_the_plain_line_the_crossing_alone_and_the_excess() {
    let sc = text(&crossvib(&["preset", "plain-line-iso3095"], None).stdout);
    let o = crossvib(&["map", "-", "--x", "-10:20:3", "--y", "8:32:2log", "--band", "63"], Some(&sc));
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let (both, plain, crossing, excess) = (grid(&v, "levels_db"), grid(&v, "plain_line_levels_db"), grid(&v, "crossing_only_levels_db"), grid(&v, "crossing_excess_db"));
    for iy in 0..both.len() {
        for ix in 0..both[iy].len() {
            assert!(both[iy][ix] >= plain[iy][ix] - 1e-9 && both[iy][ix] >= crossing[iy][ix] - 1e-9);
            assert!((excess[iy][ix] - (both[iy][ix] - plain[iy][ix])).abs() < 1e-9);
        }
    }
    let r = &v["receiver"];
    let (m, s) = (r["map_crossing_excess_db"].as_f64().unwrap(), r["single_run_crossing_excess_db"].as_f64().unwrap());
    assert!((m - s).abs() < 0.05, "map {m} vs single {s}");
    for key in ["plain_line_band_levels_db", "crossing_only_band_levels_db", "crossing_excess_band_db"] {
        assert_eq!(grid(&v, key).len(), both.len(), "{key}");
    }
    // FTA's special-trackwork adjustment by the distance from the crossing: +10 dB within 100 ft,
    // +5 dB to 200 ft.
    let (xs, ys): (Vec<f64>, Vec<f64>) = (serde_json::from_value(v["x_m"].clone()).unwrap(), serde_json::from_value(v["y_m"].clone()).unwrap());
    let fta = grid(&v, "fta_special_trackwork_db");
    for (iy, y) in ys.iter().enumerate() {
        for (ix, x) in xs.iter().enumerate() {
            let r = x.hypot(*y) / 0.3048;
            assert_eq!(fta[iy][ix], if r <= 100.0 { 10.0 } else if r <= 200.0 { 5.0 } else { 0.0 }, "({x}, {y})");
        }
    }
    // Without roughness the map has none of these keys.
    let bare: serde_json::Value = serde_json::from_slice(&crossvib(&["map", "--x", "0:0:1", "--y", "16:16:1"], None).stdout).unwrap();
    assert!(bare.get("plain_line_levels_db").is_none() && bare.get("crossing_excess_db").is_none(), "{bare}");
}

/// `--roughness FILE.csv` on the reference case maps its plain line; `--csv` has the new columns,
/// and with `--metric` the metric of the crossing alone, the plain line alone and the excess.
#[test]
fn roughness_csv_and_metric_columns() {
    let dir = std::env::temp_dir().join(format!("crossvib-plmap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv_path = dir.join("iso.csv");
    // The ISO 3095 limit (EN 15610 style rows, wavelength [m], level [dB re 1 µm]).
    let rows = [(0.4, 17.1), (0.2, 11.0), (0.1, 4.9), (0.05, -1.1), (0.025, -5.6), (0.0125, -7.4), (0.00315, -11.0)];
    let body: String = rows.iter().map(|(w, l)| format!("{w},{l}\n")).collect();
    std::fs::write(&csv_path, body).unwrap();
    let file = csv_path.to_str().unwrap();
    let o = crossvib(&["map", "--roughness", file, "--x", "0:10:2", "--y", "16:16:1", "--metric", "fta_lv_max_vdb", "--csv"], None);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for c in ["plain_line_db", "crossing_only_db", "crossing_excess_db", "fta_special_trackwork_db", "fta_lv_max_vdb_crossing_only", "fta_lv_max_vdb_plain_line", "fta_lv_max_vdb_excess_db"] {
        assert!(header.contains(&c), "{c} in {header:?}");
    }
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4);
    for r in &rows {
        let num = |c: &str| r[col(c)].parse::<f64>().unwrap();
        assert!((num("crossing_excess_db") - (num("overall_db") - num("plain_line_db"))).abs() < 2e-3, "{r:?}");
        assert!((num("fta_lv_max_vdb_excess_db") - (num("fta_lv_max_vdb") - num("fta_lv_max_vdb_plain_line"))).abs() < 1e-9, "{r:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
