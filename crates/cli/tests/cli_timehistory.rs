//! `crossvib timehistory`: the receiver time history from the command line.

use std::process::{Command, Output};

fn crossvib(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_crossvib")).args(args).output().expect("run crossvib")
}

#[test]
fn time_history_of_the_reference_case_as_json_and_csv() {
    let o = crossvib(&["timehistory"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON on stdout");
    let t = v["t_s"].as_array().unwrap();
    let n = t.len();
    assert!((1000..60_000).contains(&n), "{n} samples");
    for key in ["velocity_m_per_s", "quasi_static_m_per_s", "dynamic_m_per_s", "acceleration_m_per_s2"] {
        assert_eq!(v[key].as_array().unwrap().len(), n, "{key}");
    }
    // The record starts before t = 0 (the leading wheelset at the crossing) and has a sample there.
    let (t0, dt) = (t[0].as_f64().unwrap(), t[1].as_f64().unwrap() - t[0].as_f64().unwrap());
    assert!(t0 < -1.0 && (t0 / dt - (t0 / dt).round()).abs() < 1e-6, "{t0} {dt}");
    assert!(1.0 / dt >= 1000.0);

    let csv = crossvib(&["timehistory", "--csv"]);
    assert!(csv.status.success());
    let text = String::from_utf8_lossy(&csv.stdout);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t_s,velocity_m_per_s,quasi_static_m_per_s,dynamic_m_per_s,acceleration_m_per_s2"));
    assert_eq!(text.lines().count(), n + 1);
    // Columns: the total is the sum of the parts.
    for l in lines.step_by(97) {
        let x: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
        let scale = x[1].abs().max(x[2].abs()).max(x[3].abs()).max(1e-30);
        assert!((x[1] - x[2] - x[3]).abs() <= 1e-6 * scale, "{l}");
    }
}

#[test]
fn bad_arguments_exit_2() {
    for args in [&["timehistory", "a.json", "b.json"][..], &["timehistory", "/nonexistent.json"]] {
        let o = crossvib(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(!o.stderr.is_empty());
    }
}
