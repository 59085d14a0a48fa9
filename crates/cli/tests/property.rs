//! Property-based robustness (issue 14): mutated scenarios through validation and the whole chain,
//! hostile share links through the decoder. Nothing may panic, abort or return a non-finite level;
//! every refusal names a field; a scenario that validates runs to the end.
//!
//! The command line's other entry points (issue 26): `cost`, `assess`, `map`, `uncertainty` and
//! `merge` on mutated files and arguments exit 0 or 2 within their budget, never panic, and every
//! refusal is a `path: reason` line (the `cli_*` tests below; about 40 s together in release).
//!
//! The mutations start from a preset and change one to three leaves of its JSON: scaled by
//! 10^[-3, 3], zeroed, negated, set to ±1e300 or 1e-300, to a huge integer, to null, a string or an
//! empty array, or removed. Release: `cargo test --release -p crossvib-cli --test property` (debug builds run a
//! tenth of the cases).

use crossvib::chain::Chain;
use crossvib::scenario::{cost, presets, share, Scenario};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use serde_json::Value;
use std::sync::Mutex;

const RELEASE: bool = !cfg!(debug_assertions);
const VALIDATION_CASES: u32 = if RELEASE { 10_000 } else { 1_000 };
const CHAIN_RUNS: usize = if RELEASE { 300 } else { 10 };
const LINKS: u32 = if RELEASE { 1_000 } else { 100 };
/// Chain runs take the valid scenarios whose estimated work is at most this [s], so that 300 of
/// them fit in CI's time; the others were refused or accepted by validation like the rest.
const CHAIN_WORK_LIMIT_S: f64 = 1.0;

#[derive(Debug, Clone)]
enum Mutation {
    Scale(f64),
    Zero,
    Negate,
    Huge(f64),
    Tiny,
    BigInt,
    Null,
    Text,
    EmptyArray,
    Remove,
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        8 => (-3.0..3.0f64).prop_map(Mutation::Scale),
        1 => Just(Mutation::Zero),
        1 => Just(Mutation::Negate),
        1 => prop_oneof![Just(1e300), Just(-1e300)].prop_map(Mutation::Huge),
        1 => Just(Mutation::Tiny),
        1 => Just(Mutation::BigInt),
        1 => Just(Mutation::Null),
        1 => Just(Mutation::Text),
        1 => Just(Mutation::EmptyArray),
        1 => Just(Mutation::Remove),
    ]
}

/// JSON pointers of every leaf (and every array) of `v`.
fn leaves(v: &Value, at: String, out: &mut Vec<String>) {
    match v {
        Value::Object(m) => m.iter().for_each(|(k, x)| leaves(x, format!("{at}/{k}"), out)),
        Value::Array(a) => {
            out.push(at.clone());
            a.iter().enumerate().take(4).for_each(|(i, x)| leaves(x, format!("{at}/{i}"), out));
        }
        _ => out.push(at),
    }
}

fn apply(root: &mut Value, pointer: &str, m: &Mutation) {
    if let Mutation::Remove = m {
        let (parent, key) = pointer.rsplit_once('/').unwrap_or(("", pointer));
        if let Some(Value::Object(o)) = root.pointer_mut(parent) {
            o.remove(key);
        }
        return;
    }
    let Some(slot) = root.pointer_mut(pointer) else { return };
    let num = slot.as_f64();
    *slot = match (m, num) {
        (Mutation::Scale(e), Some(x)) => serde_json::json!(if x == 0.0 { 10f64.powf(*e) } else { x * 10f64.powf(*e) }),
        (Mutation::Scale(e), None) => serde_json::json!(10f64.powf(*e)),
        (Mutation::Zero, _) => serde_json::json!(0),
        (Mutation::Negate, Some(x)) => serde_json::json!(-x),
        (Mutation::Negate, None) => serde_json::json!(-1),
        (Mutation::Huge(h), _) => serde_json::json!(h),
        (Mutation::Tiny, _) => serde_json::json!(1e-300),
        (Mutation::BigInt, _) => serde_json::json!(u64::MAX),
        (Mutation::Null, _) => Value::Null,
        (Mutation::Text, _) => serde_json::json!("x"),
        (Mutation::EmptyArray, _) => serde_json::json!([]),
        (Mutation::Remove, _) => unreachable!(),
    };
}

fn scenario_text() -> impl Strategy<Value = String> {
    let n = presets::all().len();
    (0..n, prop::collection::vec((any::<usize>(), mutation()), 1..4)).prop_map(|(p, muts)| {
        let mut v = serde_json::to_value(presets::all()[p].scenario()).unwrap();
        let mut ls = Vec::new();
        leaves(&v, String::new(), &mut ls);
        for (i, m) in muts {
            let ptr = ls[i % ls.len()].clone();
            apply(&mut v, &ptr, &m);
        }
        v.to_string()
    })
}

fn runner(cases: u32) -> TestRunner {
    let config = Config { cases, failure_persistence: None, max_shrink_iters: 200, ..Config::default() };
    TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha))
}

/// A refusal names a field of the scenario: a path starting with a top-level key (or `scenario`).
fn names_a_field(path: &str) -> bool {
    const TOP: [&str; 15] = [
        "scenario", "schema", "speed", "vehicle", "wheel", "crossing", "track", "contact", "soil", "soil_base", "receiver",
        "numerics", "imported_force", "assessment", "excitation",
    ];
    TOP.iter().any(|t| path == *t || path.starts_with(&format!("{t}.")) || path.starts_with(&format!("{t}[")))
}

fn all_finite(r: &crossvib::results::Results) -> Result<(), String> {
    let g = r.ground.as_ref().ok_or("no ground result")?;
    for (name, v) in [("total_db", &g.total_db), ("quasi_static_db", &g.quasi_static_db), ("dynamic_db", &g.dynamic_db)] {
        if v.is_empty() || !v.iter().all(|x| x.is_finite()) {
            return Err(format!("ground.{name} has a non-finite value: {v:?}"));
        }
    }
    if let Some(c) = &r.contact {
        if !c.force_n.iter().flatten().all(|x| x.is_finite()) {
            return Err("contact force not finite".into());
        }
    }
    Ok(())
}

/// ≥ 10 000 mutated scenarios through validation, ≥ 300 of the valid ones through the chain.
#[test]
fn mutated_scenarios_validate_with_named_fields_and_valid_ones_run() {
    let t0 = std::time::Instant::now();
    let valid: Mutex<Vec<Scenario>> = Mutex::new(Vec::new());
    let (accepted, refused) = (Mutex::new(0usize), Mutex::new(0usize));
    runner(VALIDATION_CASES)
        .run(&scenario_text(), |text| {
            match Scenario::parse_valid(&text) {
                Ok(s) => {
                    *accepted.lock().unwrap() += 1;
                    // What validates also round-trips through a share link (or is too big for one).
                    if let Ok(link) = share::encode(&s) {
                        let back = share::decode(&link);
                        prop_assert!(back.as_ref() == Ok(&s), "{link} did not round-trip: {back:?}");
                    }
                    let mut v = valid.lock().unwrap();
                    if v.len() < CHAIN_RUNS && cost::estimate(&s).work_s() <= CHAIN_WORK_LIMIT_S {
                        v.push(s);
                    }
                }
                Err(errors) => {
                    *refused.lock().unwrap() += 1;
                    prop_assert!(!errors.is_empty());
                    for e in &errors {
                        prop_assert!(names_a_field(&e.path), "refusal without a field: {e}");
                        prop_assert!(!e.reason.trim().is_empty(), "refusal without a reason: {e}");
                    }
                }
            }
            Ok(())
        })
        .unwrap();
    let t_validate = t0.elapsed().as_secs_f64();
    let mut scenarios = valid.into_inner().unwrap();
    // In the order of the ground's transfer key, then stage 1's inputs: consecutive runs share the
    // chain's cache as an editing session does (a mutation touches one to three fields).
    let key = |s: &Scenario| {
        serde_json::to_string(&(&s.soil, &s.soil_base, &s.track.motiv, s.receiver.distance, &s.numerics.ground, &s.vehicle, s.speed)).unwrap()
    };
    scenarios.sort_by_cached_key(key);
    let (accepted, refused) = (accepted.into_inner().unwrap(), refused.into_inner().unwrap());
    assert!(scenarios.len() >= CHAIN_RUNS, "only {} cheap valid scenarios out of {accepted}", scenarios.len());
    // Two threads, each with its own chain (and cache, as a session has).
    let failures: Mutex<Vec<String>> = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for part in scenarios.chunks(scenarios.len().div_ceil(2)) {
            let failures = &failures;
            scope.spawn(move || {
                let mut chain = Chain::default();
                for s in part {
                    let outcome = chain.run(s, &mut |_| {}).map_err(|e| e.to_string()).and_then(|r| all_finite(&r));
                    if let Err(e) = outcome {
                        failures.lock().unwrap().push(format!("{e}\n  scenario: {}", serde_json::to_string(s).unwrap()));
                    }
                }
            });
        }
    });
    let failures = failures.into_inner().unwrap();
    eprintln!(
        "robustness: {} scenarios ({accepted} valid, {refused} refused) validated in {t_validate:.1} s; {} chain runs in {:.1} s",
        accepted + refused,
        scenarios.len(),
        t0.elapsed().as_secs_f64() - t_validate
    );
    assert!(failures.is_empty(), "{} valid scenarios failed in the chain:\n{}", failures.len(), failures.join("\n"));
}

/// A hostile link: a corrupted real link, a link with a hostile patch and a correct check code, or
/// arbitrary text.
fn hostile_link() -> impl Strategy<Value = String> {
    let patch = prop_oneof![
        scenario_text(),
        Just(r#"{"soil": "x"}"#.to_string()),
        Just(r#"{"vehicle": {"vehicles": 4000000000}}"#.to_string()),
        Just("[]".to_string()),
        Just(format!(r#"{{"imported_force": {{"time": [{}], "force": [{}]}}}}"#,
            (0..16).map(|i| format!("{:e}", i as f64 * 1e-8)).collect::<Vec<_>>().join(","),
            vec!["50000"; 16].join(","))),
    ];
    let checked = (0..presets::all().len(), patch).prop_map(|(p, json)| {
        let packed = miniz_oxide::deflate::compress_to_vec(json.as_bytes(), 6);
        use base64::Engine as _;
        let body = format!("s2.{}.{}", presets::all()[p].id, base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(packed));
        format!("{body}.{:08x}", share::crc32(body.as_bytes()))
    });
    let corrupted = (scenario_text(), any::<usize>(), any::<char>(), 0..3u8).prop_filter_map("valid base", |(text, i, c, how)| {
        let s = Scenario::parse_valid(&text).ok()?;
        let link: Vec<char> = share::encode(&s).ok()?.chars().collect();
        let i = i % link.len();
        let mut bad = link.clone();
        match how {
            0 => bad[i] = c,
            1 => {
                bad.remove(i);
            }
            _ => bad.insert(i, c),
        }
        Some(bad.into_iter().collect::<String>())
    });
    prop_oneof![3 => corrupted, 2 => checked, 1 => ".*", 1 => "s[0-9]\\.[a-z-]{0,12}(\\.[A-Za-z0-9_-]{0,80}){0,3}"]
}

#[test]
fn hostile_share_links_are_refused_or_open_a_valid_scenario() {
    runner(LINKS)
        .run(&hostile_link(), |link| {
            match share::decode(&link) {
                Ok(s) => prop_assert!(s.validate().is_empty(), "{link} opened an invalid scenario"),
                Err(e) => prop_assert!(e.0.len() > 10, "{link}: refusal without a reason: {e}"),
            }
            Ok(())
        })
        .unwrap();
}

/// A hostile mitigation part (`~m1…`, the Mitigation card's choice): a corrupted real part, a
/// hostile JSON with a correct check code, or arbitrary text. Refused with a reason, or opened as a
/// choice the card can show (known presets, each once, with their number of values).
#[test]
fn hostile_mitigation_parts_are_refused_or_open_a_possible_choice() {
    use crossvib::study::mitigate::{preset, PRESETS};
    use crossvib::study::mitigation_link::{self as ml, LinkedMeasure, MitigationLink};
    let real = (proptest::sample::subsequence((0..PRESETS.len()).collect::<Vec<_>>(), 0..=PRESETS.len()), "[-0-9.e]{0,12}", any::<bool>()).prop_map(|(keys, v, full)| {
        let measures = keys.iter().map(|&i| LinkedMeasure { key: PRESETS[i].key.into(), values: PRESETS[i].edits.iter().map(|(_, d)| if d.parse::<f64>().is_ok() { v.clone() } else { d.to_string() }).collect() }).collect();
        ml::encode(&MitigationLink { measures, mode: if full { crossvib::study::mitigate::Mode::Full } else { crossvib::study::mitigate::Mode::Fast }, rank_by: "overall_insertion_loss".into() }).unwrap()
    });
    let corrupted = (real.clone(), any::<usize>(), any::<char>(), 0..3u8).prop_map(|(part, i, c, how)| {
        let mut bad: Vec<char> = part.chars().collect();
        let i = i % bad.len();
        match how {
            0 => bad[i] = c,
            1 => {
                bad.remove(i);
            }
            _ => bad.insert(i, c),
        }
        bad.into_iter().collect::<String>()
    });
    let json = prop_oneof![
        Just(r#"{"measures":[{"key":"ubm","values":["1"]}],"rank_by":"x"}"#.to_string()),
        Just(format!(r#"{{"measures":[{}],"rank_by":"x"}}"#, vec![r#"{"key":"ubm","values":["1","2"]}"#; 4000].join(","))),
        Just(r#"{"measures":[{"key":"moveable_point","values":["1e999"]}],"rank_by":"x"}"#.to_string()),
        Just(r#"{"measures":null,"rank_by":7}"#.to_string()),
        "\\{\"measures\":\\[\\{\"key\":\"[a-z_]{0,16}\",\"values\":\\[(\"[^\"]{0,50}\",?){0,3}\\]\\}\\],\"mode\":\"(fast|full|x)\",\"rank_by\":\"[a-z_]{0,8}\"\\}",
    ];
    let checked = json.prop_map(|json| {
        use base64::Engine as _;
        let body = format!("m1.{}", base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(miniz_oxide::deflate::compress_to_vec(json.as_bytes(), 6)));
        format!("{body}.{:08x}", share::crc32(body.as_bytes()))
    });
    runner(LINKS)
        .run(&prop_oneof![3 => corrupted, 3 => checked, 1 => real, 1 => ".*"], |part| {
            match ml::decode(&part) {
                Ok(l) => {
                    for (i, m) in l.measures.iter().enumerate() {
                        let p = preset(&m.key);
                        prop_assert!(p.is_some_and(|p| p.edits.len() == m.values.len()), "{part} opened an impossible measure {m:?}");
                        prop_assert!(!l.measures[..i].iter().any(|o| o.key == m.key), "{part} opened {} twice", m.key);
                    }
                    prop_assert_eq!(ml::decode(&ml::encode(&l).unwrap()), Ok(l));
                }
                Err(e) => prop_assert!(e.len() > 20 && e.contains("mitigation"), "{part}: refusal without a reason: {e}"),
            }
            Ok(())
        })
        .unwrap();
}

// ---- The command line's entry points ----------------------------------------------------------

use std::io::Write as _;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const CLI_COST_CASES: u32 = if RELEASE { 200 } else { 20 };
const CLI_ASSESS_CASES: u32 = if RELEASE { 40 } else { 6 };
const CLI_MERGE_CASES: u32 = if RELEASE { 80 } else { 10 };
const CLI_RUN_CASES: u32 = if RELEASE { 16 } else { 3 };

/// What one command did: exit code (None: killed at its budget or by a signal), stderr, the time.
struct Ran {
    code: Option<i32>,
    stderr: String,
    seconds: f64,
}

/// Runs `crossvib ARGS` with `stdin`, killed after `budget_s`.
fn crossvib(args: &[String], stdin: Option<&str>, budget_s: f64) -> Ran {
    let t0 = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_crossvib"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run crossvib");
    if let Some(mut pipe) = child.stdin.take() {
        let _ = pipe.write_all(stdin.unwrap_or("").as_bytes());
    }
    let code = loop {
        match child.try_wait().expect("wait") {
            Some(status) => break status.code(),
            None if t0.elapsed().as_secs_f64() > budget_s => {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            None => std::thread::sleep(Duration::from_millis(5)),
        }
    };
    let mut stderr = String::new();
    if let Some(mut e) = child.stderr.take() {
        use std::io::Read as _;
        let _ = e.read_to_string(&mut stderr);
    }
    Ran { code, stderr, seconds: t0.elapsed().as_secs_f64() }
}

/// How many runs of a test were accepted (exit 0) and refused (exit 2): each test must see both.
#[derive(Default)]
struct Tally(Mutex<[usize; 2]>);

impl Tally {
    fn add(&self, r: &Ran) {
        let mut t = self.0.lock().unwrap();
        match r.code {
            Some(0) => t[0] += 1,
            Some(2) => t[1] += 1,
            _ => {}
        }
    }

    fn assert_both(&self, what: &str) {
        let [ok, refused] = *self.0.lock().unwrap();
        eprintln!("{what}: {ok} accepted, {refused} refused");
        assert!(ok > 0 && refused > 0, "{what}: {ok} accepted, {refused} refused: the cases must reach both");
    }
}

/// Exit 0, or exit 2 with every line of stderr (notes and progress aside) a `path: reason`.
fn check_ran(what: &str, r: &Ran, budget_s: f64) -> Result<(), TestCaseError> {
    prop_assert!(r.code.is_some(), "{what}: killed after {:.1} s (budget {budget_s} s) or by a signal; stderr: {}", r.seconds, r.stderr);
    let code = r.code.unwrap_or(-1);
    prop_assert!(code == 0 || code == 2, "{what}: exit {code}: {}", r.stderr);
    if code == 2 {
        let lines: Vec<&str> = r.stderr.lines().filter(|l| !l.trim().is_empty() && !l.starts_with("note:") && !l.starts_with("uncertainty:")).collect();
        prop_assert!(!lines.is_empty(), "{what}: exit 2 without a reason");
        for l in lines {
            let ok = l.split_once(": ").is_some_and(|(path, reason)| !path.is_empty() && !path.starts_with(' ') && !reason.trim().is_empty());
            prop_assert!(ok, "{what}: refusal not `path: reason`: {l}");
        }
    }
    Ok(())
}

/// Runs `cases` cases of `strategy` through crossvib within `budget_s` each: `command` gives a
/// case's arguments and stdin (`None`: the case is skipped); every run must pass [`check_ran`], each
/// refusal's path must satisfy `path_ok`, and the cases must reach both exits ([`Tally`]).
fn cli_cases<S: Strategy>(what: &str, cases: u32, budget_s: f64, strategy: S, path_ok: fn(&str) -> bool, command: impl Fn(S::Value) -> Option<(Vec<String>, Option<String>)>)
where
    S::Value: std::fmt::Debug,
{
    let tally = Tally::default();
    runner(cases)
        .run(&strategy, |case| {
            let Some((args, stdin)) = command(case) else { return Ok(()) };
            let r = crossvib(&args, stdin.as_deref(), budget_s);
            tally.add(&r);
            check_ran(&format!("{args:?}"), &r, budget_s)?;
            if r.code == Some(2) {
                for l in r.stderr.lines().filter(|l| !l.starts_with("note:") && !l.starts_with("uncertainty:")) {
                    prop_assert!(path_ok(l.split(": ").next().unwrap_or("")), "{what}: {l}");
                }
            }
            Ok(())
        })
        .unwrap();
    tally.assert_both(what);
}

fn strings(args: &[&str]) -> Vec<String> {
    args.iter().map(|s| s.to_string()).collect()
}

/// A scratch directory for this test binary's files.
fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("crossvib-property-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `crossvib cost -` on mutated scenarios (and the two of issue 26) refuses a bad field before it
/// counts anything, within 5 s.
#[test]
fn cli_cost_on_mutated_scenarios() {
    const BUDGET: f64 = 5.0;
    for text in [r#"{"numerics":{"ground":{"min_band":0}}}"#, r#"{"numerics":{"ground":{"frequencies_per_band":4000000000}}}"#] {
        let r = crossvib(&strings(&["cost", "-"]), Some(text), BUDGET);
        assert_eq!(r.code, Some(2), "{text}: {}", r.stderr);
        assert!(r.stderr.starts_with("numerics.ground."), "{}", r.stderr);
    }
    cli_cases("cost", CLI_COST_CASES, BUDGET, scenario_text(), names_a_field, |text| Some((strings(&["cost", "-"]), Some(text))));
}

/// A mutation of a Results file: a leaf of its scenario or time history, its sampling, or its length.
#[derive(Debug, Clone)]
enum ResultsMutation {
    Leaf(usize, Mutation),
    Sampling(f64),
    Length(usize),
}

fn results_mutation() -> impl Strategy<Value = ResultsMutation> {
    prop_oneof![
        3 => (any::<usize>(), mutation()).prop_map(|(i, m)| ResultsMutation::Leaf(i, m)),
        2 => prop_oneof![Just(1e-8), Just(1e-6), Just(4e-5), Just(1e-3), Just(0.01), Just(0.0), Just(-1e-3), Just(1e300)].prop_map(ResultsMutation::Sampling),
        1 => prop_oneof![Just(0usize), Just(1), Just(15), Just(16), Just(100)].prop_map(ResultsMutation::Length),
    ]
}

/// `crossvib assess RESULTS` on mutated Results files: bounded as `run` bounds a scenario (a
/// sampling of 1e-8 s is refused, not padded to 2³¹ bins), within 20 s.
#[test]
fn cli_assess_on_mutated_results() {
    const BUDGET: f64 = 20.0;
    let dir = scratch("assess");
    let base = dir.join("base.json");
    let r = crossvib(&strings(&["run", "-o", base.to_str().unwrap()]), None, 120.0);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let base: Value = serde_json::from_str(&std::fs::read_to_string(&base).unwrap()).unwrap();
    let mut ls = Vec::new();
    leaves(&base, String::new(), &mut ls);
    ls.retain(|p| p.starts_with("/ground/time_history") || p.starts_with("/scenario/assessment") || p.starts_with("/scenario/speed") || p == "/schema");
    let file = dir.join("mutated.json");
    cli_cases("assess", CLI_ASSESS_CASES, BUDGET, prop::collection::vec(results_mutation(), 1..3), |_| true, |muts| {
            let mut v = base.clone();
            for m in &muts {
                match m {
                    ResultsMutation::Leaf(i, m) => apply(&mut v, &ls[i % ls.len()], m),
                    ResultsMutation::Sampling(dt) => {
                        if let Some(Value::Array(t)) = v.pointer_mut("/ground/time_history/t_s") {
                            t.iter_mut().enumerate().for_each(|(i, x)| *x = serde_json::json!(i as f64 * dt));
                        }
                    }
                    ResultsMutation::Length(n) => {
                        if let Some(Value::Object(h)) = v.pointer_mut("/ground/time_history") {
                            h.values_mut().for_each(|a| if let Value::Array(a) = a { a.truncate(*n) });
                        }
                    }
                }
            }
            std::fs::write(&file, v.to_string()).unwrap();
            Some((strings(&["assess", file.to_str().unwrap()]), None))
        });
    let _ = std::fs::remove_dir_all(&dir);
}

/// `crossvib merge` on mutated shard files (header leaves such as the shard count and the run
/// count, sample lines dropped, repeated or mutated): refused as `path: reason` or merged, within
/// 10 s; a header's shard count never sizes a loop before it is checked.
#[test]
fn cli_merge_on_mutated_shards() {
    const BUDGET: f64 = 10.0;
    let dir = scratch("merge");
    let study = ["uncertainty", "--vary", "speed=uniform:20:24", "--samples", "2", "--seed", "3"];
    let mut shards = Vec::new();
    for i in 1..=2 {
        let path = dir.join(format!("shard{i}.jsonl"));
        let mut args = strings(&study);
        args.extend(strings(&["--shard", &format!("{i}/2"), "-o", path.to_str().unwrap()]));
        let r = crossvib(&args, None, 120.0);
        assert_eq!(r.code, Some(0), "{}", r.stderr);
        shards.push(std::fs::read_to_string(&path).unwrap());
    }
    let header: Value = serde_json::from_str(shards[0].lines().next().unwrap()).unwrap();
    let mut ls = Vec::new();
    leaves(&header, String::new(), &mut ls);
    ls.extend(["/shard", "/shards", "/runs"].map(String::from));
    let hostile = (any::<usize>(), prop::option::weighted(0.6, mutation()), 0..6u8, prop::bool::weighted(0.7));
    cli_cases("merge", CLI_MERGE_CASES, BUDGET, hostile, |_| true, |(i, m, lines, both)| {
            let mut h = header.clone();
            if let Some(m) = &m {
                apply(&mut h, &ls[i % ls.len()], m);
            }
            let mut first: Vec<String> = shards[0].lines().map(String::from).collect();
            first[0] = h.to_string();
            match lines {
                0 => first.truncate(1),
                1 => first.push(first.last().unwrap().clone()),
                2 => first.push("{\"index\": 18446744073709551615}".into()),
                _ => {}
            }
            let a = dir.join("a.jsonl");
            std::fs::write(&a, first.join("\n") + "\n").unwrap();
            let mut args = strings(&["merge", a.to_str().unwrap()]);
            if both {
                let b = dir.join("b.jsonl");
                std::fs::write(&b, &shards[1]).unwrap();
                args.push(b.to_str().unwrap().to_string());
            }
            Some((args, None))
        });
    for (field, value) in [("shards", serde_json::json!(u64::MAX)), ("shard", serde_json::json!(u64::MAX)), ("runs", serde_json::json!(u64::MAX))] {
        let mut h = header.clone();
        h[field] = value;
        let a = dir.join("big.jsonl");
        std::fs::write(&a, h.to_string() + "\n").unwrap();
        let r = crossvib(&strings(&["merge", a.to_str().unwrap()]), None, BUDGET);
        assert_eq!(r.code, Some(2), "{field}: {}", r.stderr);
        assert!(r.stderr.contains(&format!("{}:1: ", a.display())), "{field}: {}", r.stderr);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A grid `FROM:TO:N`: mostly a small valid one, else hostile ends or counts.
fn grid_spec() -> impl Strategy<Value = String> {
    let end = prop_oneof![Just("-1e300"), Just("-20"), Just("0"), Just("3"), Just("12"), Just("nan"), Just("inf"), Just("x")];
    let count = prop_oneof![Just("0"), Just("1"), Just("1000"), Just("4000000000"), Just("3log"), Just("-3")];
    prop_oneof![
        3 => (prop::sample::select(vec![-12.0, -4.0, 6.0]), 1.0..10.0f64, 2..4usize).prop_map(|(a, w, n)| format!("{a}:{}:{n}", a + w)),
        2 => (end.clone(), end, count).prop_map(|(a, b, n)| format!("{a}:{b}:{n}")),
    ]
}

/// `crossvib map` with mutated grids, bands, limits and metrics on the reference case or on a
/// mutated scenario: exit 0 or 2 with `path: reason`, within 60 s.
#[test]
fn cli_map_on_mutated_arguments() {
    const BUDGET: f64 = 60.0;
    let dir = scratch("map");
    let file = dir.join("s.json");
    let option = |name: &'static str, values: Vec<&'static str>| {
        prop::option::weighted(0.4, prop::sample::select(values)).prop_map(move |v| v.map(|v| vec![name.to_string(), v.to_string()]))
    };
    let args = (
        prop::option::of(grid_spec()),
        prop::option::of(grid_spec()),
        option("--band", vec!["31.5", "10", "0", "-1", "nan", "1e300", "x"]),
        option("--limit", vec!["70", "nan", "-1e300", "1e300"]),
        option("--metric", vec!["fta_lv_max_vdb", "kb_fmax", "bogus", ""]),
        prop::option::weighted(0.2, scenario_text()),
    );
    cli_cases("map", CLI_RUN_CASES, BUDGET, args, |_| true, |(x, y, band, limit, metric, scenario)| {
            let mut a = strings(&["map"]);
            if let Some(text) = &scenario {
                // A mutated scenario only where it is refused or cheap (the budget is the map's).
                if Scenario::parse_valid(text).is_ok_and(|s| cost::estimate(&s).work_s() > 0.5) {
                    return None;
                }
                std::fs::write(&file, text).unwrap();
                a.push(file.to_str().unwrap().to_string());
            }
            // Small grids by default: the map's work grows with its receivers.
            a.push(format!("--x={}", x.unwrap_or_else(|| "-5:5:2".into())));
            a.push(format!("--y={}", y.unwrap_or_else(|| "8:16:2".into())));
            a.extend(band.into_iter().chain(limit).chain(metric).flatten());
            Some((a, None))
        });
    let _ = std::fs::remove_dir_all(&dir);
}

/// `crossvib uncertainty` with mutated inputs, budgets, methods, seeds and shards: exit 0 or 2
/// with `path: reason`, within 60 s.
#[test]
fn cli_uncertainty_on_mutated_arguments() {
    const BUDGET: f64 = 60.0;
    let valid = prop::sample::select(vec!["speed=uniform:20:24", "speed=normal:22:1", "soil[0].shear_wave_speed=lognormal:190:1.2"]);
    let vary = prop::sample::select(vec![
        "speed=uniform:20:24",
        "speed=uniform:24:20",
        "speed=normal:22:1e300",
        "speed=lognormal:22:0.5",
        "soil[0].shear_wave_speed=lognormal:190:1.2",
        "vehicle.vehicles=choice:1,2",
        "vehicle.vehicles=choice:1,4000000000",
        "numerics.ground.min_band=uniform:0:1",
        "bogus=uniform:0:1",
        "speed=uniform:nan:1",
        "speed=",
        "=uniform:1:2",
        "speed=choice:",
    ]);
    let args = (
        prop_oneof![2 => valid.prop_map(|v| vec![v]), 1 => prop::collection::vec(vary, 0..3)],
        prop_oneof![3 => prop::sample::select(vec!["1", "2", "3"]), 1 => prop::sample::select(vec!["0", "-1", "20001", "x", "18446744073709551616"])],
        prop_oneof![3 => Just("auto"), 1 => prop::sample::select(vec!["lhs", "sobol", "morris", "bogus"])],
        prop::option::weighted(0.3, prop::sample::select(vec!["1/2", "0/2", "3/2", "1/0", "2/2", "1/99999999999", "x"])),
        prop_oneof![3 => Just("0"), 1 => prop::sample::select(vec!["-1", "18446744073709551615", "x"])],
    );
    let dir = scratch("uncertainty");
    let out = dir.join("out.json");
    cli_cases("uncertainty", CLI_RUN_CASES, BUDGET, args, |_| true, |(vary, samples, method, shard, seed)| {
            let mut a = strings(&["uncertainty", "--samples", samples, "--method", method, "--seed", seed, "-o", out.to_str().unwrap()]);
            for v in vary {
                a.push(format!("--vary={v}"));
            }
            if let Some(s) = shard {
                a.push(format!("--shard={s}"));
            }
            Some((a, None))
        });
    let _ = std::fs::remove_dir_all(&dir);
}
