//! The wheel-flat and rail-joint presets through `run`, `assess`, `sweep`, `map` and `uncertainty`,
//! each checked for a physical property of its source.

use std::path::PathBuf;
use std::process::{Command, Output};

fn crossvib(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_crossvib")).args(args).output().expect("run crossvib")
}

/// `text` in a scenario file of this test's own.
fn file(name: &str, text: &str) -> String {
    let p: PathBuf = std::env::temp_dir().join(format!("crossvib-cli-sources-{}-{name}.json", std::process::id()));
    std::fs::write(&p, text).expect("write scenario");
    p.to_string_lossy().into_owned()
}

fn json(o: &Output) -> serde_json::Value {
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("JSON")
}

fn preset(id: &str) -> String {
    let p = crossvib(&["preset", id]);
    assert_eq!(p.status.code(), Some(0), "{id}");
    String::from_utf8(p.stdout).unwrap()
}

/// Energy sum of the ground's total band levels from 40 to 160 Hz [dB].
fn p2_level(r: &serde_json::Value) -> f64 {
    let g = &r["ground"];
    let f: Vec<f64> = serde_json::from_value(g["band_hz"].clone()).unwrap();
    let l: Vec<f64> = serde_json::from_value(g["total_db"].clone()).unwrap();
    10.0 * f.iter().zip(&l).filter(|(f, _)| (40.0..=160.0).contains(*f)).map(|(_, l)| 10f64.powf(l / 10.0)).sum::<f64>().log10()
}

/// A 50 mm new flat at 80 km/h: the centre falls by the chord's sagitta, the wheel leaves the rail
/// and strikes it at several times the static load (its map: cli_flat_map.rs).
#[test]
fn a_wheel_flat_runs_end_to_end() {
    let s = file("flat", &preset("wheel-flat-50mm-80kmh"));
    let r = json(&crossvib(&["run", &s]));
    let depth = r["geometry"]["trajectory_m"].as_array().unwrap().iter().filter_map(|v| v.as_f64()).fold(0.0, f64::max);
    assert!((depth - (0.46 - (0.46f64 * 0.46 - 0.025 * 0.025).sqrt())).abs() < 1e-9, "{depth}");
    // `crossvib trajectory` is the chain's geometry stage.
    let t = json(&crossvib(&["trajectory", &s]));
    assert_eq!(t["trajectory_m"], r["geometry"]["trajectory_m"]);
    let c = &r["contact"];
    let ratio = c["peak_force_n"].as_f64().unwrap() / c["static_wheel_load_n"].as_f64().unwrap();
    assert!((4.0..8.0).contains(&ratio) && !c["loss_of_contact"].as_array().unwrap().is_empty(), "{ratio}");
    // The impacts' dynamic part dominates the ground's P2 bands.
    let dynamic: Vec<f64> = serde_json::from_value(r["ground"]["dynamic_db"].clone()).unwrap();
    let quasi: Vec<f64> = serde_json::from_value(r["ground"]["quasi_static_db"].clone()).unwrap();
    assert!(dynamic[18] > quasi[18] + 20.0, "63 Hz: {} vs {}", dynamic[18], quasi[18]);
    let a = json(&crossvib(&["assess", "--json", &s]));
    assert!(!a["metrics"].as_array().map_or(true, |m| m.is_empty()), "{a}");
}

/// A dipped joint: the impact grows with speed (sweep), the receiver hears it less when the joint
/// is 40 m away along the track, the map and an uncertainty study run on it.
#[test]
fn a_dipped_joint_runs_end_to_end() {
    let text = preset("dipped-joint");
    let s = file("joint", &text);
    let near = json(&crossvib(&["run", &s]));
    let mut far: serde_json::Value = serde_json::from_str(&text).unwrap();
    far["excitation"]["rail_joint"]["position_m"] = 40.0.into();
    let far = json(&crossvib(&["run", &file("joint-far", &far.to_string())]));
    let (ln, lf) = (p2_level(&near), p2_level(&far));
    assert!(ln > lf + 6.0, "joint at 0: {ln} dB, at 40 m: {lf} dB");
    let sw = crossvib(&["sweep", "--set", "speed=11.111,22.222,33.333", &s]);
    assert_eq!(sw.status.code(), Some(0), "{}", String::from_utf8_lossy(&sw.stderr));
    let csv = String::from_utf8(sw.stdout).unwrap();
    let peaks: Vec<f64> = csv.lines().skip(1).map(|l| l.split(',').nth(3).unwrap().parse().unwrap()).collect();
    assert!(peaks.windows(2).all(|w| w[1] > w[0] * 1.2), "{peaks:?}");
    let a = json(&crossvib(&["assess", "--json", &s]));
    assert!(!a["metrics"].as_array().map_or(true, |m| m.is_empty()), "{a}");
    // The map's receiver point is the single run's, and the joint is louder at 8 m than at 32 m.
    let m = json(&crossvib(&["map", "--x", "-4:4:3", "--y", "8:32:3", &s]));
    let rcv = &m["receiver"];
    assert!((rcv["map_overall_db"].as_f64().unwrap() - rcv["single_run_overall_db"].as_f64().unwrap()).abs() < 0.1, "{rcv}");
    let y: Vec<f64> = serde_json::from_value(m["y_m"].clone()).unwrap();
    let rows: Vec<Vec<f64>> = serde_json::from_value(m["levels_db"].clone()).unwrap();
    let at = |yy: f64| rows[y.iter().position(|&v| v == yy).unwrap()][1];
    assert!(at(8.0) > at(32.0) + 10.0, "{} vs {}", at(8.0), at(32.0));
    let u = crossvib(&["uncertainty", "--vary", "speed=uniform:20:24", "--samples", "4", &s]);
    assert_eq!(u.status.code(), Some(0), "{}", String::from_utf8_lossy(&u.stderr));
}
