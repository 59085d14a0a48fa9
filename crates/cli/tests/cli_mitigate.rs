//! `crossvib mitigate`: measures against the reference case, and measure fields in `sweep`.

use std::io::Write;
use std::process::{Command, Output, Stdio};

fn crossvib(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_crossvib"))
        .args(args)
        .stdin(if stdin.is_some() { Stdio::piped() } else { Stdio::null() })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn crossvib");
    if let Some(s) = stdin {
        child.stdin.take().unwrap().write_all(s.as_bytes()).unwrap();
    }
    child.wait_with_output().unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Three measures on the default case: per-band IL, criteria before and after, a ranking; the
/// track measure runs fast, the others full; the CSV has a column per measure.
#[test]
fn mitigate_ranks_three_measures_on_the_default_case() {
    let o = crossvib(&["mitigate", "--measure", "soft_usp", "--measure", "speed_limit", "--measure", "track.measures.rail_pad.stiffness_n_per_m=1e8,track.measures.rail_pad.loss_factor=0.2"], None);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let ms = v["measures"].as_array().unwrap();
    assert_eq!(ms.len(), 3);
    assert_eq!(ms[0]["mode"], "fast");
    assert_eq!(ms[1]["mode"], "full");
    let bands = v["band_hz"].as_array().unwrap().len();
    assert!(ms.iter().all(|m| m["insertion_loss_db"].as_array().unwrap().len() == bands));
    // IL = baseline − measure, per band.
    let (base, after, il) = (&v["baseline_total_db"], &ms[0]["total_db"], &ms[0]["insertion_loss_db"]);
    for i in 0..bands {
        assert!((base[i].as_f64().unwrap() - after[i].as_f64().unwrap() - il[i].as_f64().unwrap()).abs() < 1e-9);
    }
    // The FTA criterion before and after, and the ranking by its metric, best first.
    let fta = ms[0]["criteria"].as_array().unwrap().iter().find(|c| c["metric"] == "fta_lv_max_vdb").unwrap();
    assert!(fta["value_after"].as_f64().unwrap() < fta["value_before"].as_f64().unwrap());
    let ranking = v["ranking"].as_array().unwrap();
    assert_eq!(ranking.len(), 3);
    let r: Vec<f64> = ranking.iter().map(|e| e["reduction"].as_f64().unwrap()).collect();
    assert!(r.windows(2).all(|w| w[0] >= w[1]), "{r:?}");
    let csv = crossvib(&["mitigate", "--measure", "ubm", "--csv"], None);
    assert_eq!(csv.status.code(), Some(0), "{}", text(&csv.stderr));
    assert!(text(&csv.stdout).starts_with("band [Hz],baseline [dB],IL ubm [dB]\n"), "{}", text(&csv.stdout));
    let list = text(&crossvib(&["mitigate", "--list"], None).stdout);
    assert!(["soft_usp", "ubm", "soft_rail_pads", "resilient_baseplate", "moveable_point", "speed_limit", "lighter_unsprung"].iter().all(|k| list.lines().any(|l| l.starts_with(k))), "{list}");
}

#[test]
fn mitigate_names_bad_measures_and_options() {
    let bad = crossvib(&["mitigate", "--measure", "track.measures.under_sleeper_pad.stiffness_n_per_m=5,track.measures.under_sleeper_pad.loss_factor=0.1"], None);
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad.stderr).contains("track.measures.under_sleeper_pad.stiffness_n_per_m: must be between"), "{}", text(&bad.stderr));
    // A baseplate and a rail pad together: refused by path before anything runs.
    let both = crossvib(&["mitigate", "--measure", "resilient_baseplate,track.measures.rail_pad.stiffness_n_per_m=1e8,track.measures.rail_pad.loss_factor=0.2"], None);
    assert_eq!(both.status.code(), Some(2));
    for args in [&["mitigate"][..], &["mitigate", "--measure", "nonsense"], &["mitigate", "--measure", "ubm", "--mode", "slow"], &["mitigate", "--measure", "ubm", "--rank-by", "nothing"]] {
        let o = crossvib(args, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stderr));
    }
}

/// A measure in the scenario file is a field like any other: `sweep` varies it.
#[test]
fn sweep_varies_a_measure_field() {
    let defaults = crossvib(&["defaults"], None);
    let mut s: serde_json::Value = serde_json::from_slice(&defaults.stdout).unwrap();
    s["track"]["measures"] = serde_json::json!({ "under_ballast_mat": { "stiffness_n_per_m3": 2e7, "loss_factor": 0.15 } });
    let o = crossvib(&["sweep", "-", "--set", "track.measures.under_ballast_mat.stiffness_n_per_m3=1e7,1e8"], Some(&s.to_string()));
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    let rows: Vec<&str> = out.lines().skip(1).collect();
    assert_eq!(rows.len(), 2);
    let header: Vec<&str> = out.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "FTA L_V max [VdB]").unwrap();
    let lv: Vec<f64> = rows.iter().map(|r| r.split(',').nth(col).unwrap().parse().unwrap()).collect();
    // The softer mat isolates more.
    assert!(lv[0] < lv[1] - 3.0, "{lv:?}");
}

/// `uncertainty` draws a measure field too: the mat's bedding modulus spread over 1e7–1e8 N/m³
/// spreads FTA L_V,max, and every run succeeds.
#[test]
fn uncertainty_draws_a_measure_field() {
    let defaults = crossvib(&["defaults"], None);
    let mut s: serde_json::Value = serde_json::from_slice(&defaults.stdout).unwrap();
    s["track"]["measures"] = serde_json::json!({ "under_ballast_mat": { "stiffness_n_per_m3": 2e7, "loss_factor": 0.15 } });
    let o = crossvib(
        &["uncertainty", "-", "--vary", "track.measures.under_ballast_mat.stiffness_n_per_m3=uniform:1e7:1e8", "--samples", "4", "--method", "lhs", "--threads", "1"],
        Some(&s.to_string()),
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["failed"], 0);
    let lv = v["metrics"].as_array().unwrap().iter().find(|m| m["key"] == "fta_lv_max_vdb").unwrap();
    assert!(lv["p95"].as_f64().unwrap() - lv["p5"].as_f64().unwrap() > 3.0, "{lv}");
}
