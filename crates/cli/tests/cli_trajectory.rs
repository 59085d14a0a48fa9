//! `crossvib trajectory`: the geometry stage alone from the command line.

use std::path::Path;
use std::process::{Command, Output};

fn crossvib(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_crossvib")).args(args).output().expect("run crossvib")
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

#[test]
fn trajectory_of_the_reference_case() {
    let v = json(&crossvib(&["trajectory"]));
    let n = v["x_m"].as_array().unwrap().len();
    assert_eq!(n, 2501);
    assert_eq!(v["trajectory_m"].as_array().unwrap().len(), n);
    assert_eq!(v["contacts"][0]["name"], "wing");
    assert_eq!(v["contacts"][1]["name"], "nose");
    let t = v["dip"]["transfer_x_m"].as_f64().unwrap();
    assert!((0.2..0.3).contains(&t), "{t}");

    let csv = crossvib(&["trajectory", "--csv"]);
    assert!(csv.status.success());
    let text = String::from_utf8_lossy(&csv.stdout);
    assert!(text.starts_with("x_mm,trajectory_mm,wing_gap_mm"));
    assert_eq!(text.lines().count(), n + 1);
}

#[test]
fn bad_arguments_exit_2() {
    for args in [&["trajectory", "--taping-line-mm", "x"][..], &["trajectory", "--slices"], &["trajectory", "a.json", "b.json"], &["trajectory", "/nonexistent.json"]] {
        let o = crossvib(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(!o.stderr.is_empty());
    }
}

#[test]
fn trajectory_over_imported_files() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/contact-testbank");
    if !dir.is_dir() {
        eprintln!("SKIPPED: {} is absent; the import through the CLI was not tried", dir.display());
        return;
    }
    let slcs = dir.join("uk_crossing.slcs");
    let v = json(&crossvib(&["trajectory", "--slices", slcs.to_str().unwrap()]));
    let t = v["dip"]["transfer_x_m"].as_f64().unwrap();
    assert!((t - 0.252).abs() < 0.005, "{t}");
    let prw = dir.join("MBench_S1002_v3.prw");
    let v = json(&crossvib(&["trajectory", "--wheel-prw", prw.to_str().unwrap()]));
    let t2 = v["dip"]["transfer_x_m"].as_f64().unwrap();
    let t0 = json(&crossvib(&["trajectory"]))["dip"]["transfer_x_m"].as_f64().unwrap();
    assert!((t2 - t0).abs() < 0.002, "the S1002 point file behaves as the analytic wheel: {t2} vs {t0}");
}
