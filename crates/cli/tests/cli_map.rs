//! `crossvib map`: a plan-view grid of receivers from the command line (issue 12).

use std::process::{Command, Output};

fn crossvib(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_crossvib")).args(args).output().expect("run crossvib")
}

#[test]
fn map_of_the_reference_case_as_json_and_csv() {
    let o = crossvib(&["map", "--x", "-10:10:3", "--y", "8:32:3log", "--band", "63", "--limit", "85"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON on stdout");
    let xs: Vec<f64> = v["x_m"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let ys: Vec<f64> = v["y_m"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert_eq!(xs, [-10.0, 0.0, 10.0]);
    // 8, 16, 32 m on both sides (16 m is the receiver's distance and on the log grid already).
    assert_eq!(ys.len(), 6, "{ys:?}");
    assert!(ys.iter().any(|&y| y < 0.0) && ys.contains(&16.0));
    let grid = v["levels_db"].as_array().unwrap();
    assert_eq!(grid.len(), ys.len());
    assert!(grid.iter().all(|row| row.as_array().unwrap().len() == xs.len()));
    let band = v["band_levels_db"].as_array().unwrap();
    assert_eq!(band.len(), ys.len());
    assert!((v["band_hz"].as_f64().unwrap() - 63.0957).abs() < 0.01);
    // The grid point at the receiver is the single run there.
    let r = &v["receiver"];
    let (m, s) = (r["map_overall_db"].as_f64().unwrap(), r["single_run_overall_db"].as_f64().unwrap());
    assert!((m - s).abs() < 0.05, "map {m} vs single {s}");
    // Levels fall with distance on each side, and the criterion distance is reported per side.
    let curves = v["distance_curves"].as_array().unwrap();
    assert_eq!(curves.len(), 2);
    for c in curves {
        let l: Vec<f64> = c["overall_db"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        assert!(l.windows(2).all(|w| w[1] < w[0]), "{l:?}");
    }
    assert_eq!(v["first_met"].as_array().unwrap().len(), 2);

    let csv = crossvib(&["map", "--x", "0:0:1", "--y", "8:32:3log", "--csv"]);
    assert!(csv.status.success());
    let text = String::from_utf8_lossy(&csv.stdout);
    let header = text.lines().next().unwrap();
    assert!(header.starts_with("x_m,y_m,side,overall_db,quasi_static_db,dynamic_db,noise_limited,band_1_hz_db"), "{header}");
    assert_eq!(text.lines().count(), 1 + 6);
    assert!(text.lines().any(|l| l.contains(",plain_rail,")) && text.lines().any(|l| l.contains(",crossing_rail,")));
}

#[test]
fn bad_map_arguments_exit_2_with_the_reason() {
    for (args, what) in [
        (vec!["map", "--y", "4:100"], "--y: `4:100` is not FROM:TO:N"),
        (vec!["map", "--y", "-4:100:3log"], "--y: `-4:100:3log` needs positive ends for log spacing"),
        (vec!["map", "--y", "1:5:3"], "map.y: |-1| m is outside 2 … 200 m"),
        (vec!["map", "--x", "-150:0:3"], "map.x: -150 m is outside −100 … 100 m"),
        (vec!["map", "--band", "70", "--x", "0:0:1", "--y", "16:16:1"], "--band: no one-third-octave band at 70 Hz"),
        (vec!["map", "--frobnicate"], "unexpected argument"),
    ] {
        let o = crossvib(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(what), "{args:?}: {err}");
    }
}

#[test]
fn the_scenarios_level_criterion_is_the_default_limit() {
    let mut s = crossvib::scenario::Scenario::default();
    s.assessment.level_criterion_db = Some(80.0);
    let path = std::env::temp_dir().join(format!("crossvib-map-criterion-{}.json", std::process::id()));
    std::fs::write(&path, serde_json::to_string(&s).unwrap()).unwrap();
    let p = path.to_str().unwrap();
    let limit_of = |args: &[&str]| -> Vec<f64> {
        let o = crossvib(args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v["first_met"].as_array().unwrap().iter().map(|m| m["limit_db"].as_f64().unwrap()).collect()
    };
    assert_eq!(limit_of(&["map", p, "--x", "0:0:1", "--y", "8:32:3log"]), [80.0, 80.0]);
    assert_eq!(limit_of(&["map", p, "--x", "0:0:1", "--y", "8:32:3log", "--limit", "70"]), [70.0, 70.0]);
    let _ = std::fs::remove_file(&path);
}

/// `--metric`: the grid of one assessment metric in the JSON (with its distance curves and the
/// criterion distance, and the FTA base curves beside them) and as a CSV column; the grid point at
/// the receiver is the single run's metric; an unknown key is refused naming the valid ones, before anything runs.
#[test]
fn a_metric_grid_as_json_and_csv() {
    let o = crossvib(&["map", "--x", "0:0:1", "--y", "8:64:4log", "--metric", "fta_lv_max_vdb"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let m = &v["metric"];
    assert_eq!(m["key"], "fta_lv_max_vdb");
    assert_eq!(m["unit"], "VdB re 1 µin/s");
    assert_eq!(m["values"].as_array().unwrap().len(), v["y_m"].as_array().unwrap().len());
    assert_eq!(m["criterion"]["standard"], "FTA 2018");
    let r = &v["receiver"];
    let (map, single) = (r["map_metric"].as_f64().unwrap(), r["single_run_metric"].as_f64().unwrap());
    assert!((map - single).abs() < 0.06, "map {map} vs single {single}");
    for c in v["distance_curves"].as_array().unwrap() {
        let l: Vec<f64> = c["metric"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        assert!(l.len() == 4 && l.windows(2).all(|w| w[1] < w[0]), "{l:?}");
        // FTA 72 VdB (frequent events): above it at 8 m, met within 64 m on the reference case.
        let d = c["metric_first_met_m"].as_f64().unwrap();
        assert!(d > 8.0 && d < 64.0, "{d}");
        // The FTA 2018 base curves at 80 km/h, +10 dB special trackwork at 8 m and none at 64 m
        // (210 ft): Table 6-10's cubics in log10(D / 1 ft) evaluated with Python 3.11 `math`.
        let fta = c["fta_base_curves"].as_array().unwrap();
        for (f, curve, at_8, at_64) in [(&fta[0], "locomotive_powered", 99.42595, 70.87123), (&fta[1], "rapid_transit", 87.16705, 59.96316)] {
            assert_eq!(f["curve"], curve);
            let l: Vec<f64> = f["level_vdb"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
            assert!((l[0] - at_8).abs() < 1e-4 && (l[3] - at_64).abs() < 1e-4, "{curve}: {l:?}");
            assert_eq!(f["special_trackwork_db"][0], 10.0);
            assert_eq!(f["special_trackwork_db"][3], 0.0);
        }
    }
    let csv = crossvib(&["map", "--x", "0:0:1", "--y", "8:32:3log", "--metric", "ppv_mm_per_s", "--csv"]);
    assert!(csv.status.success());
    let text = String::from_utf8_lossy(&csv.stdout);
    assert!(text.lines().next().unwrap().starts_with("x_m,y_m,side,overall_db,quasi_static_db,dynamic_db,noise_limited,ppv_mm_per_s,band_1_hz_db"));
    let at_16: Vec<&str> = text.lines().find(|l| l.starts_with("0,16,")).unwrap().split(',').collect();
    assert!(at_16[7].parse::<f64>().unwrap() > 0.0, "{at_16:?}");

    let bad = crossvib(&["map", "--metric", "vdb"]);
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("map.metric: no metric 'vdb'; one of fta_lv_max_vdb,") && err.contains("ppv_mm_per_s"), "{err}");
}

/// A slow train: far points need a longer record than a time history may have. Those points have
/// no metric (`null`, with the reason in `metric.unavailable`), the rest do, and the criterion
/// distance is not claimed past an unknown point; when no point has one the map is refused as
/// `map.metric: …` (exit 2), not failed.
#[test]
fn points_without_a_time_history_are_named_not_fatal() {
    let write = |name: &str, speed: f64, vehicles: u32| {
        let mut s = crossvib::scenario::Scenario::default();
        s.speed = speed;
        s.vehicle.vehicles = vehicles;
        let path = std::env::temp_dir().join(format!("crossvib-map-{name}-{}.json", std::process::id()));
        std::fs::write(&path, serde_json::to_string(&s).unwrap()).unwrap();
        path
    };
    let slow = write("slow", 5.0, 1);
    let o = crossvib(&["map", slow.to_str().unwrap(), "--x", "0:0:1", "--y", "4:200:6log", "--metric", "fta_lv_max_vdb"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let values: Vec<Option<f64>> = v["metric"]["values"].as_array().unwrap().iter().map(|r| r[0].as_f64()).collect();
    let ys: Vec<f64> = v["y_m"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    for (y, l) in ys.iter().zip(&values) {
        assert_eq!(l.is_none(), y.abs() == 200.0, "y = {y}: {l:?}");
    }
    let why = v["metric"]["unavailable"].as_str().unwrap();
    assert!(why.starts_with("2 of 13 points have no value; the first: no fta_lv_max_vdb at x = 0 m, y = -200 m: the passage needs"), "{why}");
    assert!(v["distance_curves"].as_array().unwrap().iter().all(|c| c["metric_first_met_m"].is_null()));
    assert!(v["receiver"]["map_metric"].as_f64().is_some());

    let crawl = write("crawl", 1.0, 1);
    let o = crossvib(&["map", crawl.to_str().unwrap(), "--x", "0:0:1", "--y", "100:200:2", "--metric", "ppv_mm_per_s"]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.starts_with("map.metric: no point of the map has a time history (no ppv_mm_per_s at x = 0 m"), "{err}");
    for p in [slow, crawl] {
        let _ = std::fs::remove_file(p);
    }
}
