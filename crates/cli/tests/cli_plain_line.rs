//! The plain line from the command line (issue 25 items 1–4): `assess` prints each metric on the
//! crossing alone, the plain line alone and both with the excess beside FTA's adjustment; `run`,
//! `timehistory`, `sweep` and `uncertainty` carry it (`map`: cli_plain_line_map.rs).

mod common;
use common::{crossvib, text};

fn preset() -> String {
    text(&crossvib(&["preset", "plain-line-iso3095"], None).stdout)
}

/// `assess` prints the per-metric table whose values are `run`'s `plain_line.metrics`, and its
/// "both" column is the assessment above it; `timehistory --csv` has the plain line's column.
#[test]
fn assess_prints_the_metrics_of_each_and_run_carries_them() {
    let sc = preset();
    let a = crossvib(&["assess", "-"], Some(&sc));
    assert_eq!(a.status.code(), Some(0), "{}", text(&a.stderr));
    let out = text(&a.stdout);
    assert!(!out.contains("crossing alone)") && !out.contains("band levels only"), "{out}");
    assert!(out.contains("crossing alone") && out.contains("excess dB") && out.contains("special-trackwork adjustment at the receiver: +10 dB"), "{out}");
    let r = crossvib(&["run", "-"], Some(&sc));
    let v: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    let metrics = v["plain_line"]["metrics"].as_array().unwrap();
    assert_eq!(metrics.len(), 11);
    let lv = metrics.iter().find(|m| m["key"] == "fta_lv_max_vdb").unwrap();
    let both = v["assessment"]["metrics"].as_array().unwrap().iter().find(|m| m["key"] == "fta_lv_max_vdb").unwrap()["value"].as_f64().unwrap();
    assert_eq!(lv["both"].as_f64().unwrap(), both);
    let excess = lv["excess_db"].as_f64().unwrap();
    assert!((excess - (both - lv["plain_line"].as_f64().unwrap())).abs() < 1e-12 && excess > 0.0);
    // The printed row of L_V: crossing alone, plain line, both, excess.
    let row = out.lines().filter(|l| l.starts_with("fta_lv_max_vdb ")).last().unwrap_or_else(|| panic!("{out}"));
    let cells: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(cells[3].parse::<f64>().unwrap(), (both * 1e5).round() / 1e5, "{row}");
    assert_eq!(cells[4], format!("{excess:+.1}"), "{row}");
    let csv = crossvib(&["timehistory", "--csv", "-"], Some(&sc));
    assert_eq!(csv.status.code(), Some(0), "{}", text(&csv.stderr));
    let csv = text(&csv.stdout);
    assert!(csv.lines().next().unwrap().ends_with(",plain_line_m_per_s"), "{}", csv.lines().next().unwrap());
    // The total is the sum of the three parts.
    for l in csv.lines().skip(1).step_by(211) {
        let x: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
        let scale = x[1].abs().max(x[2].abs()).max(x[3].abs()).max(x[5].abs()).max(1e-30);
        assert!((x[1] - x[2] - x[3] - x[5]).abs() <= 1e-5 * scale, "{l}");
    }
}

/// With a building, `assess` prints the plain line's table indoors first (the values of `run`'s
/// `plain_line.metrics`, the floor's) and the free field's after it (`metrics_free_field`).
#[test]
fn assess_with_a_building_prints_the_indoor_table_then_the_free_field_one() {
    let sc = preset();
    let a = crossvib(&["assess", "--building", "apartment_block_concrete", "-"], Some(&sc));
    assert_eq!(a.status.code(), Some(0), "{}", text(&a.stderr));
    let out = text(&a.stdout);
    let r = crossvib(&["run", "--building", "apartment_block_concrete", "-"], Some(&sc));
    let v: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    let at = v["assessment_at"].as_str().unwrap();
    let indoors = out.find(&format!("at: {at}\nmetric (indoors)")).unwrap_or_else(|| panic!("{out}"));
    let free = out.find("metric (free field)").unwrap_or_else(|| panic!("{out}"));
    assert!(indoors < free, "{out}");
    let row = |from: usize| -> Vec<f64> {
        let l = out[from..].lines().find(|l| l.starts_with("fta_lv_max_vdb ")).unwrap();
        l.split_whitespace().skip(1).take(3).map(|c| c.parse().unwrap()).collect()
    };
    let pick = |table: &str| -> Vec<f64> {
        let m = v["plain_line"][table].as_array().unwrap().iter().find(|m| m["key"] == "fta_lv_max_vdb").unwrap().clone();
        ["crossing_only", "plain_line", "both"].map(|k| (m[k].as_f64().unwrap() * 1e5).round() / 1e5).to_vec()
    };
    assert_eq!(row(indoors), pick("metrics"));
    assert_eq!(row(free), pick("metrics_free_field"));
    assert_ne!(pick("metrics"), pick("metrics_free_field"));
}

/// `sweep` reports the plain line's L_V and the crossing's excess per run; `uncertainty` the plain
/// line's metrics and the excess as output keys.
#[test]
fn sweep_and_uncertainty_carry_the_plain_line() {
    let sc = preset();
    let dir = std::env::temp_dir().join(format!("crossvib-plain-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("plain.json");
    std::fs::write(&file, &sc).unwrap();
    let f = file.to_str().unwrap();
    let o = crossvib(&["sweep", f, "--set", "excitation.roughness.level_offset_db=-10,10"], None);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let csv = text(&o.stdout);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let (pl, ex) = (header.iter().position(|h| *h == "plain line L_V [VdB]").unwrap(), header.iter().position(|h| *h == "crossing excess L_V [dB]").unwrap());
    let rows: Vec<Vec<f64>> = csv.lines().skip(1).map(|l| l.split(',').collect::<Vec<_>>()).map(|c| vec![c[pl].parse().unwrap(), c[ex].parse().unwrap()]).collect();
    // 20 dB more roughness: a louder plain line and a smaller excess.
    assert!(rows[1][0] > rows[0][0] + 5.0 && rows[1][1] < rows[0][1], "{rows:?}");
    let u = crossvib(&["uncertainty", f, "--vary", "speed=uniform:21:23", "--samples", "3"], None);
    assert_eq!(u.status.code(), Some(0), "{}", text(&u.stderr));
    let v: serde_json::Value = serde_json::from_slice(&u.stdout).unwrap();
    let keys: Vec<&str> = v["metrics"].as_array().unwrap().iter().map(|m| m["key"].as_str().unwrap()).collect();
    assert!(keys.contains(&"plain_line.fta_lv_max_vdb") && keys.contains(&"crossing_excess_db.fta_lv_max_vdb"), "{keys:?}");
    std::fs::remove_dir_all(&dir).ok();
}
