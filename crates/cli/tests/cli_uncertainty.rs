//! `crossvib uncertainty` and `crossvib merge` as users meet them: argument errors as `flag: reason`
//! with exit 2, reproducible output, and shards that merge into the unsharded output.

use std::process::{Command, Output};

fn crossvib(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_crossvib")).args(args).output().expect("run crossvib")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Every argument error is one `flag: reason` line (or a usage message) with exit 2, before any run.
#[test]
fn argument_errors_name_the_flag_and_exit_2() {
    for (args, starts) in [
        (vec!["uncertainty", "--vary", "speed=uniform:20:24"], "--samples: is required"),
        (vec!["uncertainty", "--samples", "4"], "--vary: at least one"),
        (vec!["uncertainty", "--vary", "speed=uniform:24:20", "--samples", "4"], "--vary: speed: uniform:A:B needs"),
        (vec!["uncertainty", "--vary", "speed", "--samples", "4"], "--vary: expected PATH=DIST"),
        (vec!["uncertainty", "--vary", "speed=gamma:1:2", "--samples", "4"], "--vary: speed: unknown distribution"),
        (vec!["uncertainty", "--vary", "speed=uniform:20:24", "--samples", "1000000"], "--samples: 1000000 is outside"),
        (vec!["uncertainty", "--vary", "speed=uniform:20:24", "--samples", "ten"], "--samples: `ten` is not"),
        (vec!["uncertainty", "--vary", "speed=uniform:20:24", "--samples", "4", "--seed", "-1"], "--seed: "),
        (vec!["uncertainty", "--vary", "speed=uniform:20:24", "--samples", "4", "--threads", "0"], "--threads: "),
        (vec!["uncertainty", "--vary", "speed=uniform:20:24", "--samples", "4", "--method", "fast"], "--method: unknown method"),
        (vec!["uncertainty", "--vary", "speed=uniform:20:24", "--samples", "4", "--shard", "3/2"], "--shard: "),
        (vec!["uncertainty", "--vary", "speed=uniform:20:24", "--samples", "4", "--shard", "1/9"], "--shard: 9 shards for 4 runs"),
        (vec!["uncertainty", "--vary", "speed=uniform:20:24", "--samples", "3", "--method", "sobol"], "--samples: sobol with 1 inputs needs"),
        (vec!["uncertainty", "--vary", "speed=uniform:-5:24", "--samples", "4"], "speed: "),
        (vec!["uncertainty", "--vary", "receiver.distanse=uniform:8:16", "--samples", "4"], "receiver.distanse: "),
        (vec!["uncertainty", "--vary", "speed=uniform:20:24", "--samples"], "--samples: needs a value"),
        (vec!["uncertainty", "--vary", "speed=uniform:20:24", "--samples", "4", "--shard", "1/2", "--text"], "--text: not with --shard"),
        (vec!["merge"], "merge needs the shard files"),
        (vec!["merge", "/nonexistent/shard.jsonl"], "/nonexistent/shard.jsonl: cannot read"),
    ] {
        let o = crossvib(&args);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.starts_with(starts), "{args:?}: {err}");
        assert!(o.stdout.is_empty(), "{args:?}");
    }
}

/// The same seed gives the same JSON, on 1 or 2 threads; shards merged give exactly the unsharded
/// output; a shard set with a gap or from another study is refused.
#[test]
fn shards_merge_into_the_unsharded_output_and_seeds_reproduce() {
    let dir = std::env::temp_dir().join(format!("crossvib-cli-uncertainty-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let study = ["uncertainty", "--vary", "wheel.lateral_offset=uniform:-0.002:0.002", "--vary", "crossing.geometry.nose_tip_lowering=normal:0.005:0.0003", "--samples", "6", "--seed", "3", "--method", "morris"];
    let with = |extra: &[&str]| {
        let mut a: Vec<&str> = study.to_vec();
        a.extend_from_slice(extra);
        let o = crossvib(&a);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        text(&o.stdout)
    };
    let whole = with(&["--threads", "2"]);
    assert_eq!(with(&["--threads", "1"]), whole);
    let json: serde_json::Value = serde_json::from_str(&whole).unwrap();
    assert_eq!(json["schema"], "crossvib-uncertainty/1");
    assert_eq!(json["method"], "morris");
    assert_eq!(json["runs"], 6);
    assert_eq!(json["samples"].as_array().unwrap().len(), 6);
    let bands = json["ground_bands"]["p95"].as_array().unwrap().len();
    assert!(bands > 10 && json["ground_bands"]["p5"].as_array().unwrap().len() == bands);
    // The force and roughness bands too (so the byte-for-byte merge below covers them).
    for (centres, spread) in [("force_band_hz", "force_bands"), ("roughness_band_m", "roughness_bands")] {
        let n = json[centres].as_array().unwrap().len();
        assert!(n > 10, "{centres}: {n}");
        for p in ["p5", "p50", "p95", "mean", "count"] {
            assert_eq!(json[spread][p].as_array().unwrap().len(), n, "{spread}.{p}");
        }
        assert!(json["samples"].as_array().unwrap().iter().all(|s| s[centres].as_array().is_some_and(|a| a.len() == n)));
    }
    assert_eq!(json["roughness_flagged_runs"].as_array().unwrap().len(), json["roughness_band_m"].as_array().unwrap().len());
    let overall = &json["key_numbers"]["overall_level_db"];
    assert!(overall["p5"].as_f64().unwrap() <= overall["p50"].as_f64().unwrap() && overall["p50"].as_f64().unwrap() <= overall["p95"].as_f64().unwrap());
    let ranked = json["sensitivity"]["outputs"]["peak_force_n"]["inputs"].as_array().unwrap();
    assert_eq!(ranked.len(), 2);
    assert!(ranked[0]["mu_star"].as_f64().unwrap() >= ranked[1]["mu_star"].as_f64().unwrap());
    let shard = |i: usize| {
        let path = dir.join(format!("s{i}.jsonl"));
        let spec = format!("{i}/3");
        with(&["--shard", &spec, "-o", path.to_str().unwrap()]);
        path.to_str().unwrap().to_string()
    };
    let files: Vec<String> = (1..=3).map(shard).collect();
    let first = std::fs::read_to_string(&files[0]).unwrap();
    assert_eq!(first.lines().count(), 3, "header and two samples");
    // Merged in any order: the unsharded output, byte for byte.
    let merged = crossvib(&["merge", &files[2], &files[0], &files[1]]);
    assert_eq!(merged.status.code(), Some(0), "{}", text(&merged.stderr));
    assert_eq!(text(&merged.stdout), whole);
    let gap = crossvib(&["merge", &files[0], &files[2]]);
    assert_eq!(gap.status.code(), Some(2));
    assert!(text(&gap.stderr).contains("shards missing: 2/3"), "{}", text(&gap.stderr));
    let twice = crossvib(&["merge", &files[0], &files[0]]);
    assert!(text(&twice.stderr).contains("given twice"), "{}", text(&twice.stderr));
    let other = dir.join("other.jsonl");
    let mut a: Vec<&str> = study.to_vec();
    a[8] = "4"; // another seed
    a.extend_from_slice(&["--shard", "2/3", "-o", other.to_str().unwrap()]);
    assert_eq!(crossvib(&a).status.code(), Some(0));
    let mixed = crossvib(&["merge", &files[0], other.to_str().unwrap(), &files[2]]);
    assert!(text(&mixed.stderr).contains("belongs to another study"), "{}", text(&mixed.stderr));
    let junk = dir.join("junk.jsonl");
    std::fs::write(&junk, "{\"schema\": 3}\n").unwrap();
    let j = crossvib(&["merge", junk.to_str().unwrap()]);
    assert_eq!(j.status.code(), Some(2));
    assert!(text(&j.stderr).contains("not a shard header"), "{}", text(&j.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The runs a study will make are stated before it runs: `--dry-run` prints the plan and runs
/// nothing (16 samples with 4 inputs: Sobol 12 runs, Morris 15, each saying why and warning below
/// the rule); a real run says it on stderr first.
#[test]
fn the_plan_is_stated_before_the_runs() {
    let four = ["--vary", "speed=uniform:20:24", "--vary", "wheel.lateral_offset=uniform:-0.002:0.002", "--vary", "receiver.distance=uniform:8:16", "--vary", "crossing.geometry.nose_tip_lowering=uniform:0.004:0.006"];
    for (method, runs, base, why) in [("sobol", 12, 2, "4 of the 16 asked left unused"), ("morris", 15, 3, "1 of the 16 asked left unused"), ("lhs", 16, 16, "16 runs")] {
        let mut args = vec!["uncertainty", "--samples", "16", "--method", method, "--dry-run"];
        args.extend_from_slice(&four);
        let o = crossvib(&args);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        let plan: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!((plan["method"].as_str(), plan["runs"].as_u64(), plan["base"].as_u64()), (Some(method), Some(runs), Some(base)), "{plan}");
        assert!(plan["why"].as_str().unwrap().contains(why), "{plan}");
        assert_eq!(plan["warning"].is_string(), method != "lhs", "{plan}");
        assert!(o.stderr.is_empty(), "nothing runs: {}", text(&o.stderr));
    }
    let o = crossvib(&["uncertainty", "--vary", "wheel.lateral_offset=uniform:-0.002:0.002", "--vary", "speed=uniform:20:22", "--samples", "7", "--method", "morris", "--threads", "1"]);
    let err = text(&o.stderr);
    let first: Vec<&str> = err.lines().take(2).collect();
    assert!(first[0].starts_with("uncertainty: morris: 6 runs = 2 trajectories × 3") && first[0].contains("1 of the 7 asked left unused"), "{err}");
    assert!(first[1].starts_with("uncertainty: warning: 2 trajectories, fewer than 4"), "{err}");
    let out: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(out["plan"]["runs"], 6);
}

/// `--text` prints every assessment metric and each criterion's P(not met), each figure rounded
/// to its standard error's leading digit, the same figures as the JSON (which keeps full
/// precision and the standard errors).
#[test]
fn the_text_summary_rounds_each_figure_to_its_standard_error() {
    let study = ["uncertainty", "--vary", "speed=uniform:18:26", "--samples", "8", "--seed", "2", "--method", "lhs", "--threads", "1"];
    let json = crossvib(&study);
    assert_eq!(json.status.code(), Some(0), "{}", text(&json.stderr));
    let out: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let mut args = study.to_vec();
    args.push("--text");
    let t = text(&crossvib(&args).stdout);
    let metrics = out["metrics"].as_array().unwrap();
    assert_eq!(metrics.len(), 11, "every metric of the assessment");
    for m in metrics {
        let symbol = m["symbol"].as_str().unwrap();
        let line = t.lines().find(|l| l.starts_with(&format!("{symbol:<14} "))).unwrap_or_else(|| panic!("{symbol} missing:\n{t}"));
        for p in ["p5", "p50", "p95"] {
            let (v, se) = (m[p].as_f64().unwrap(), m[format!("{p}_se")].as_f64());
            let shown = crossvib::study::uncertainty::to_precision(v, se);
            assert!(line.split_whitespace().any(|w| w == shown), "{symbol} {p}: {shown} not in `{line}`");
            // Full precision in the JSON: more digits than the text shows, for a figure that varies.
            if se.is_some_and(|s| s > 0.0) {
                assert!(format!("{v}").len() > shown.len(), "{v} vs {shown}");
            }
        }
    }
    let criteria = out["criteria"].as_array().unwrap();
    assert!(!criteria.is_empty());
    for c in criteria {
        let (n, k) = (c["runs"].as_u64().unwrap(), c["not_met"].as_u64().unwrap());
        assert_eq!(n, 8);
        assert!((c["p_not_met"].as_f64().unwrap() - k as f64 / 8.0).abs() < 1e-15);
        let [lo, hi] = [0, 1].map(|i| c["interval_95"][i].as_f64().unwrap());
        assert!(lo <= k as f64 / 8.0 && k as f64 / 8.0 <= hi);
    }
    assert!(t.contains("P(not met)") && t.contains("Wilson score 95 % interval"), "{t}");
}
