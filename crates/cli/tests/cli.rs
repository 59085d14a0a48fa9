//! The command line as users meet it: subcommands, exit codes, messages, and a fuzz of malformed
//! input that must never crash it.

use crossvib::study::sampling::Rng;
use std::io::Write;
use std::process::{Command, Output, Stdio};

fn crossvib(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_crossvib"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn crossvib");
    if let Some(text) = stdin {
        child.stdin.take().expect("stdin").write_all(text.as_bytes()).expect("write stdin");
    }
    drop(child.stdin.take());
    child.wait_with_output().expect("wait")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn defaults_validate_and_round_trip_through_share() {
    let d = crossvib(&["defaults"], None);
    assert_eq!(d.status.code(), Some(0));
    let defaults = text(&d.stdout);
    assert!(defaults.contains("\"schema\": \"crossvib-scenario/1\""));
    assert_eq!(crossvib(&["validate", "-"], Some(&defaults)).status.code(), Some(0));
    let s = crossvib(&["share", "-"], Some(&defaults));
    let link = text(&s.stdout).trim().to_string();
    assert!(link.starts_with("s2.reference.") && link.len() == "s2.reference.".len() + 8, "{link}");
    let u = crossvib(&["unshare", &link], None);
    assert_eq!(text(&u.stdout), defaults);
    // A link without a check code (share format 1) still opens.
    let u = crossvib(&["unshare", "s1.reference"], None);
    assert_eq!(text(&u.stdout), defaults);
}

#[test]
fn presets_list_and_show() {
    let p = crossvib(&["presets"], None);
    let ids = text(&p.stdout);
    assert!(ids.lines().any(|l| l == "reference"));
    assert!(ids.lines().any(|l| l == "speed-160"));
    let one = crossvib(&["preset", "speed-160"], None);
    assert_eq!(one.status.code(), Some(0));
    assert!(text(&one.stdout).contains("44.44444444444444"));
    let bad = crossvib(&["preset", "nope"], None);
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad.stderr).contains("unknown id \"nope\""));
}

#[test]
fn validate_names_every_bad_field() {
    let o = crossvib(&["validate", "-"], Some(r#"{"speed": 0, "soil": [{"thickness": 1.0}, {"thickness": null, "shear_wave_speed": 2000}]}"#));
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(err.lines().any(|l| l.starts_with("speed: ")), "{err}");
    assert!(err.lines().any(|l| l.starts_with("soil[1].shear_wave_speed: must be below 955 m/s, the P-wave speed")), "{err}");
    let o = crossvib(&["validate", "-"], Some(r#"{"receiver": {"distanse": 3}}"#));
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).starts_with("receiver.distanse: unknown field"), "{}", text(&o.stderr));
}

#[test]
fn run_writes_results_json() {
    let dir = std::env::temp_dir().join(format!("crossvib-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("r.json");
    let o = crossvib(&["run", "-", "-o", out.to_str().unwrap()], Some(r#"{"speed": 30}"#));
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(r["schema"], "crossvib-results/1");
    assert_eq!(r["scenario"]["speed"], 30.0);
    assert!(r["timing_ms"]["total"].is_number());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn usage_errors_exit_2() {
    for args in [&[][..], &["frobnicate"], &["validate"], &["run", "a", "b"], &["unshare"], &["run", "-o"]] {
        let o = crossvib(args, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(!o.stderr.is_empty());
    }
    let o = crossvib(&["validate", "/nonexistent/file.json"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("cannot read"));
    let o = crossvib(&["unshare", "s1.reference.@@@"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).starts_with("fragment: "));
}

/// A uniform index below `n` (n ≥ 1) from the project's seeded generator, so the fuzz is reproducible.
fn below(rng: &mut Rng, n: usize) -> usize {
    rng.below(n as u64) as usize
}

/// Malformed variants of the default scenario: truncations, byte flips, replaced values.
fn mutants(n: usize) -> Vec<String> {
    let base = text(&crossvib(&["defaults"], None).stdout);
    let mut rng = Rng::new(2026);
    let bad_values = ["-1", "0", "1e308", "-1e308", "\"x\"", "null", "[]", "{}", "true", "1e-320", "NaN", "9999999999"];
    (0..n)
        .map(|_| match below(&mut rng, 4) {
            0 => base[..below(&mut rng, base.len())].to_string(),
            1 => {
                let mut b = base.clone().into_bytes();
                for _ in 0..1 + below(&mut rng, 4) {
                    let i = below(&mut rng, b.len());
                    b[i] = b"{}[]:,\"0-e.x "[below(&mut rng, 13)];
                }
                String::from_utf8_lossy(&b).into_owned()
            }
            _ => {
                // Replace the k-th number with a bad value.
                let nums: Vec<(usize, usize)> = number_spans(&base);
                let (a, z) = nums[below(&mut rng, nums.len())];
                format!("{}{}{}", &base[..a], bad_values[below(&mut rng, bad_values.len())], &base[z..])
            }
        })
        .collect()
}

fn number_spans(s: &str) -> Vec<(usize, usize)> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b':' {
            let mut a = i + 1;
            while a < b.len() && b[a] == b' ' {
                a += 1;
            }
            let mut z = a;
            while z < b.len() && (b[z].is_ascii_digit() || b"-+.eE".contains(&b[z])) {
                z += 1;
            }
            if z > a {
                out.push((a, z));
            }
        }
        i += 1;
    }
    out
}

#[test]
fn fuzzed_input_never_crashes_validate_or_run() {
    for (i, m) in mutants(60).iter().enumerate() {
        let cmd = if i % 6 == 0 { "run" } else { "validate" };
        let o = crossvib(&[cmd, "-"], Some(m));
        let code = o.status.code();
        assert!(matches!(code, Some(0) | Some(2)), "case {i} ({cmd}) exited {code:?}: {}\n{m}", text(&o.stderr));
        if code == Some(2) {
            let err = text(&o.stderr);
            for line in err.lines() {
                assert!(line.contains(": "), "case {i}: message without a field: {line}");
            }
        }
    }
}

#[test]
fn receptance_prints_eq_1_per_frequency() {
    let o = crossvib(&["receptance", "-"], Some("{}"));
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&text(&o.stdout)).expect("JSON");
    let f = v["f_hz"].as_array().expect("f_hz");
    assert_eq!(f.len(), 1260);
    for key in ["rail", "wheel", "contact", "unit_roughness_force_n_per_m"] {
        assert_eq!(v[key].as_array().map(|a| a.len()), Some(1260), "{key}");
    }
    // k_H of the seed within 3 %.
    let k = v["linear_stiffness_n_per_m"].as_f64().expect("k_H");
    assert!((k / 1.11e9 - 1.0).abs() < 0.03, "{k}");
    assert_eq!(crossvib(&["receptance"], None).status.code(), Some(2));
}

#[test]
fn receptance_prints_the_rail_receptance_actually_used() {
    let norm = |v: &serde_json::Value| v[0].as_f64().unwrap_or(f64::NAN).hypot(v[1].as_f64().unwrap_or(f64::NAN));
    let run = |input: &str| -> serde_json::Value {
        let o = crossvib(&["receptance", "-"], Some(input));
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        serde_json::from_str(&text(&o.stdout)).expect("JSON")
    };
    let moving = run("{}");
    let ground = run(r#"{"numerics": {"roughness": {"rail_receptance": "ground_model"}}}"#);
    assert_eq!(moving["rail_source"], "moving_track");
    assert_eq!(ground["rail_source"], "ground_model");
    // 10 Hz (k = 39): the track on the seed ground is softer than the moving track (seed Fig. 3a).
    let (m, g) = (norm(&moving["rail"][39][0][0]), norm(&ground["rail"][39][0][0]));
    assert!((m - 4.44e-9).abs() < 0.05e-9 && (g - 6.43e-9).abs() < 0.05e-9, "moving {m:.3e}, ground {g:.3e} m/N");
    assert_eq!(ground["wheel"], moving["wheel"]);
    let bad = crossvib(&["receptance", "-"], Some(r#"{"numerics": {"roughness": {"rail_receptance": "ground"}}}"#));
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad.stderr).starts_with("numerics.roughness.rail_receptance: "), "{}", text(&bad.stderr));
}

#[test]
fn report_arguments_are_checked() {
    for args in [&["report", "-o"][..], &["report", "--threads", "0"], &["report", "--frobnicate"]] {
        let o = crossvib(args, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
    }
}

/// `crossvib report` writes the markdown, one SVG per figure and the manifest, and removes figures
/// it no longer draws. Without the test bank its checks are skipped, not failed.
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
fn report_writes_the_markdown_figures_and_manifest() {
    let dir = std::env::temp_dir().join(format!("crossvib-report-{}", std::process::id()));
    let figs = dir.join("validation");
    std::fs::create_dir_all(&figs).unwrap();
    // A figure the previous report listed in its manifest goes; a file it did not write stays.
    std::fs::write(figs.join("old-check.svg"), "<svg/>").unwrap();
    std::fs::write(figs.join("foreign.svg"), "<svg/>").unwrap();
    let previous = r#"{"checks": [{"id": "old-check", "stage": "s", "title": "t", "reference": "r", "tolerance": "t", "value": "v", "verdict": "pass", "figures": ["old-check.svg"], "figure_titles": ["t"], "needs_data": false}]}"#;
    std::fs::write(figs.join("index.json"), previous).unwrap();
    let md = dir.join("v.md");
    let o = Command::new(env!("CARGO_BIN_EXE_crossvib"))
        .args(["report", "-o", md.to_str().unwrap(), "--threads", "2"])
        .env("CROSSVIB_TESTBANK", "none")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let report = std::fs::read_to_string(&md).unwrap();
    assert!(report.contains("skipped: data absent") && report.contains("](#round-trip-linear)"));
    assert!(figs.join("round-trip-linear.svg").is_file() && figs.join("index.json").is_file());
    assert!(!figs.join("old-check.svg").exists() && !figs.join("uk-dip-agreement.svg").exists());
    assert!(figs.join("foreign.svg").is_file(), "a file the report did not write was removed");
    assert!(report.contains("## <a id=\"not-met\"></a>Not met") && report.contains("(`seed-fig3a-receptance`)"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The CSV rows of a sweep or batch table, as (header, rows of cells).
fn table(out: &Output) -> (Vec<String>, Vec<Vec<String>>) {
    let t = text(&out.stdout);
    let mut lines = t.lines().map(|l| l.split(',').map(str::to_string).collect::<Vec<_>>());
    let header = lines.next().unwrap_or_default();
    (header, lines.collect())
}

#[test]
fn sweep_runs_one_field_over_its_values_and_reuses_the_unchanged_stages() {
    let o = crossvib(&["sweep", "--set", "receiver.distance=8:32:3"], None);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let (header, rows) = table(&o);
    assert_eq!(rows.len(), 3);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}: {header:?}"));
    assert!(header.iter().any(|h| h == "L_v 63 Hz [dB]"), "{header:?}");
    // 8:32:3 is 8, 20, 32.
    assert_eq!([rows[0][0].as_str(), rows[1][0].as_str(), rows[2][0].as_str()], ["receiver.distance=8.0", "receiver.distance=20.0", "receiver.distance=32.0"]);
    // The receiver does not change the contact force, and stages 0–2 come from the cache.
    assert_eq!(rows[0][col("peak force [kN]")], rows[2][col("peak force [kN]")]);
    assert!(rows[1][col("cached")].contains("dynamics"), "{:?}", rows[1]);
    // Further away is quieter.
    let overall: Vec<f64> = rows.iter().map(|r| r[col("overall level [dB]")].parse().unwrap()).collect();
    assert!(overall[0] > overall[1] && overall[1] > overall[2], "{overall:?}");
}

#[test]
fn sweep_and_batch_name_bad_input_and_run_nothing() {
    let dir = std::env::temp_dir().join(format!("crossvib-sweep-{}", std::process::id()));
    let d = dir.to_string_lossy().into_owned();
    let bad = crossvib(&["sweep", "--set", "speed=20,500,fast", "-o", &d], None);
    assert_eq!(bad.status.code(), Some(2));
    let err = text(&bad.stderr);
    assert!(err.lines().any(|l| l.starts_with("speed=500: speed:")), "{err}");
    assert!(err.lines().any(|l| l.starts_with("speed=fast: speed: `fast` is not a number")), "{err}");
    assert!(!dir.exists(), "nothing is written when a value is bad");
    let unknown = crossvib(&["sweep", "--set", "soil[7].density=1"], None);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(text(&unknown.stderr).contains("soil[7].density"), "{}", text(&unknown.stderr));
    assert_eq!(crossvib(&["sweep"], None).status.code(), Some(2));
    let range = crossvib(&["sweep", "--set", "speed=10:x:3"], None);
    assert_eq!(range.status.code(), Some(2));
    assert!(text(&range.stderr).contains("FROM:TO:N"), "{}", text(&range.stderr));
    assert_eq!(crossvib(&["batch"], None).status.code(), Some(2));
    let b = crossvib(&["batch", "preset:nope", "missing.json"], None);
    assert_eq!(b.status.code(), Some(2));
    let err = text(&b.stderr);
    assert!(err.contains("preset:nope: unknown preset id") && err.contains("missing.json: cannot read"), "{err}");
}

#[test]
fn batch_tabulates_presets_and_writes_their_results() {
    let dir = std::env::temp_dir().join(format!("crossvib-batch-{}", std::process::id()));
    let d = dir.to_string_lossy().into_owned();
    let o = crossvib(&["batch", "preset:reference", "preset:speed-160", "-o", &d], None);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let (header, rows) = table(&o);
    let peak = header.iter().position(|h| h == "peak force [kN]").unwrap();
    assert_eq!(rows.len(), 2);
    // The seed's Fig. 4a: the peak force rises with speed.
    assert!(rows[1][peak].parse::<f64>().unwrap() > rows[0][peak].parse::<f64>().unwrap());
    let written: Vec<_> = std::fs::read_dir(&dir).unwrap().filter_map(|e| e.ok()).map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    assert!(written.iter().any(|n| n == "001-preset_reference.json"), "{written:?}");
    let json = std::fs::read_to_string(dir.join("002-preset_speed-160.json")).unwrap();
    assert!(json.contains("\"schema\":\"crossvib-results/1\""));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A Results file whose ground carries a synthetic receiver time history: a tapered 20 Hz sine
/// of 0.2 mm/s over 6 s at 1 kHz (the chain's own history comes with stage 3's synthesis).
fn results_with_history(passages_day: f64) -> String {
    use crossvib::ground::{GroundOutput, TimeHistory};
    let dt = 1e-3;
    let t_s: Vec<f64> = (0..6000).map(|i| i as f64 * dt).collect();
    let v: Vec<f64> = t_s.iter().map(|&t| 2e-4 * (std::f64::consts::PI * t / 6.0).sin().powi(2) * (2.0 * std::f64::consts::PI * 20.0 * t).sin()).collect();
    let mut scenario = crossvib::scenario::Scenario::default();
    scenario.assessment.passages_day = passages_day;
    let mut r = crossvib::results::Results::new(scenario);
    let n = v.len();
    r.ground = Some(GroundOutput { time_history: Some(TimeHistory { t_s, velocity_m_per_s: v.clone(), quasi_static_m_per_s: vec![0.0; n], dynamic_m_per_s: v, ..Default::default() }), ..Default::default() });
    serde_json::to_string(&r).unwrap()
}

#[test]
fn assess_prints_metrics_limits_verdicts_and_margins_of_a_results_file() {
    let input = results_with_history(100.0);
    let o = crossvib(&["assess", "-"], Some(&input));
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let t = text(&o.stdout);
    for needle in ["fta_lv_max_vdb", "din4150_kb_fmax", "bs6472_vdv_day_m_per_s175", "FTA 2018", "DIN 4150-2", "BS 6472-1", "ground-borne vibration, frequent events", "sources:"] {
        assert!(t.contains(needle), "{needle} missing in\n{t}");
    }
    // JSON: the same assessment; the FTA criterion compares L_V with Table 6-3's 72 VdB.
    let j: serde_json::Value = serde_json::from_slice(&crossvib(&["assess", "-", "--json"], Some(&input)).stdout).unwrap();
    let fta = j["criteria"].as_array().unwrap().iter().find(|c| c["metric"] == "fta_lv_max_vdb").unwrap();
    assert_eq!(fta["limit"], 72.0);
    let lv = fta["value"].as_f64().unwrap();
    assert!((fta["margin"].as_f64().unwrap() - (72.0 - lv)).abs() < 1e-9);
    // 0.2 mm/s peak, RMS ≈ 0.2/√2 mm/s at the envelope's top: ≈ 75 VdB.
    assert!((lv - 20.0 * (2e-4 / 2f64.sqrt() / 2.54e-8).log10()).abs() < 0.3, "{lv}");
    // CSV: one row per criterion, with a header.
    let csv = text(&crossvib(&["assess", "-", "--csv"], Some(&input)).stdout);
    assert!(csv.starts_with("standard,check,metric,value,limit,unit,met,verdict,margin"));
    assert_eq!(csv.lines().count(), 1 + j["criteria"].as_array().unwrap().len());
    // More passages: a larger VDV_day, by (N2/N1)^¼.
    let j2: serde_json::Value = serde_json::from_slice(&crossvib(&["assess", "-", "--json"], Some(&results_with_history(1600.0))).stdout).unwrap();
    let vdv = |j: &serde_json::Value| j["metrics"].as_array().unwrap().iter().find(|m| m["key"] == "bs6472_vdv_day_m_per_s175").unwrap()["value"].as_f64().unwrap();
    assert!((vdv(&j2) / vdv(&j) - 2.0).abs() < 1e-9);
}

#[test]
fn assess_refuses_bad_arguments_and_results_without_a_history() {
    assert_eq!(crossvib(&["assess", "--xml"], None).status.code(), Some(2));
    let bare = serde_json::to_string(&crossvib::results::Results::new(crossvib::scenario::Scenario::default())).unwrap();
    let o = crossvib(&["assess", "-"], Some(&bare));
    // A Results file without a time history is bad input (exit 2, `path: reason`), not an internal error.
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).starts_with("ground.time_history: is null: no receiver time history"), "{}", text(&o.stderr));
    // Its sampling is bounded as a run's: 1e-8 s would pad to 2³¹ bins.
    let mut r: serde_json::Value = serde_json::from_str(&text(&crossvib(&["run"], None).stdout)).unwrap();
    let n = r["ground"]["time_history"]["t_s"].as_array().unwrap().len();
    r["ground"]["time_history"]["t_s"] = (0..n).map(|i| i as f64 * 1e-8).collect();
    let o = crossvib(&["assess", "-"], Some(&r.to_string()));
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).starts_with("ground.time_history: the time history is sampled at 1.000e8 Hz; at most 20000 Hz"), "{}", text(&o.stderr));
    let o = crossvib(&["assess", "-"], Some(r#"{"assessment": {"passages_day": -3}}"#));
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("assessment.passages_day: "), "{}", text(&o.stderr));
}

#[test]
fn a_building_preset_puts_the_assessment_indoors_with_the_free_field_beside_it() {
    let p = text(&crossvib(&["presets"], None).stdout);
    assert!(p.lines().any(|l| l.starts_with("building:office_on_piles")), "{p}");
    let a = crossvib(&["assess", "--building", "apartment_block_concrete"], None);
    assert_eq!(a.status.code(), Some(0), "{}", text(&a.stderr));
    let out = text(&a.stdout);
    assert!(out.starts_with("assessment at: indoors (floor of storey 2"), "{out}");
    assert!(out.contains("assessment at: free field (for comparison)") && out.contains("ground-borne noise: FTA"), "{out}");
    let r = crossvib(&["run", "--building", "office_on_piles"], None);
    let v: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    assert_eq!(v["building"]["method"], "fta");
    assert!(v["assessment_free_field"]["metrics"].is_array() && v["assessment_at"].as_str().unwrap().starts_with("indoors"));
    // The free field's FTA level is the one without a building.
    let plain: serde_json::Value = serde_json::from_slice(&crossvib(&["run"], None).stdout).unwrap();
    assert_eq!(plain["assessment_at"], "free field");
    assert!(plain.get("building").is_none());
    assert_eq!(plain["assessment"]["metrics"][0], v["assessment_free_field"]["metrics"][0]);
    let bad = crossvib(&["assess", "--building", "castle"], None);
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad.stderr).contains("--building: \"castle\" is neither a building preset"), "{}", text(&bad.stderr));
}

#[test]
fn a_map_metric_with_a_building_is_the_floors_at_the_receiver() {
    let m = crossvib(&["map", "--metric", "fta_lv_max_vdb", "--building", "office_on_piles", "--x", "-4:4:3", "--y", "8:32:3"], None);
    assert_eq!(m.status.code(), Some(0), "{}", text(&m.stderr));
    let v: serde_json::Value = serde_json::from_slice(&m.stdout).unwrap();
    let (map, single) = (v["receiver"]["map_metric"].as_f64().unwrap(), v["receiver"]["single_run_metric"].as_f64().unwrap());
    // The single run's indoor L_V (61.6 VdB, 12 dB below the free field's 73.8).
    assert!((map - single).abs() < 0.01 && single < 65.0, "{map} {single}");
}

/// `assess` on a scenario with plain-line roughness shows the plain line, the crossing alone, both
/// and the excess per band beside FTA's special-trackwork adjustment; `run` carries `plain_line`.
#[test]
fn plain_line_roughness_is_shown_beside_the_assessment() {
    let sc = text(&crossvib(&["preset", "plain-line-iso3095"], None).stdout);
    let a = crossvib(&["assess", "-"], Some(&sc));
    assert_eq!(a.status.code(), Some(0), "{}", text(&a.stderr));
    let out = text(&a.stdout);
    assert!(out.contains("crossing excess dB") && out.contains("special-trackwork adjustment at the receiver: +10 dB"), "{out}");
    let r = crossvib(&["run", "-"], Some(&sc));
    let v: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    let p = &v["plain_line"];
    assert_eq!(p["total_db"], v["ground"]["total_db"]);
    assert_eq!(p["crossing_excess_db"].as_array().map(Vec::len), v["ground"]["band_hz"].as_array().map(Vec::len));
    let plain = crossvib(&["run"], None);
    let w: serde_json::Value = serde_json::from_slice(&plain.stdout).unwrap();
    assert!(w.get("plain_line").is_none() && w["scenario"].get("excitation").is_none());
    assert_eq!(p["crossing_only_db"], w["ground"]["total_db"]);
}
