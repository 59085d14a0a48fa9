//! The command line's argument parsing (clap) and CSV writing (the csv crate) at their edges: every
//! bad argument exits 2 before anything runs, with a message that names the option; CSV cells
//! with commas and quotes read back as written.

use std::process::{Command, Output};

fn crossvib(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_crossvib")).args(args).output().expect("run crossvib")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit 2, nothing on stdout, and `needle` on stderr.
fn refused(args: &[&str], needle: &str) {
    let o = crossvib(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(o.stdout.is_empty(), "{args:?} printed to stdout");
    assert!(err.contains(needle), "{args:?}: `{needle}` not in\n{err}");
}

#[test]
fn unknown_options_and_commands_are_named() {
    refused(&["run", "--frobnicate"], "unexpected argument '--frobnicate'");
    refused(&["uncertainty", "--sample", "4"], "unexpected argument '--sample'");
    refused(&["map", "--z", "0:1:2"], "unexpected argument '--z'");
    refused(&["frobnicate"], "unrecognized subcommand 'frobnicate'");
    // A second FILE is as unexpected as an unknown option.
    refused(&["timehistory", "a.json", "b.json"], "unexpected argument 'b.json'");
    // Two forms that exclude each other, an option that needs another, one field per sweep.
    refused(&["assess", "--json", "--csv"], "'--json' cannot be used with '--csv'");
    refused(&["trajectory", "--taping-line-mm", "3"], "--wheel-prw");
    refused(&["sweep", "--set", "speed=20", "--set", "speed=30"], "'--set <PATH=V1,V2,..>' cannot be used multiple times");
}

#[test]
fn missing_values_and_arguments_are_named() {
    for (args, line) in [
        (&["map", "--x"][..], "--x: needs a value"),
        (&["run", "-o"], "--output: needs a value"),
        (&["sweep", "--set"], "--set: needs a value"),
        (&["greens", "--f"], "--f: needs a value"),
        (&["uncertainty", "--vary"], "--vary: needs a value"),
    ] {
        let o = crossvib(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert_eq!(stderr(&o), format!("{line}\n"), "{args:?}");
    }
    refused(&["greens"], "--f <HZ>");
    refused(&["sweep"], "--set <PATH=V1,V2,..>");
    refused(&["batch"], "<FILE|preset:ID>");
    refused(&["validate"], "<FILE>");
}

/// A bad value is one `--option: reason` line, as every other refusal of the CLI.
#[test]
fn malformed_values_name_the_option() {
    for (args, line) in [
        (&["map", "--x", "1:2:x"][..], "--x: `1:2:x` is not FROM:TO:N with numbers"),
        (&["map", "--x", "0:10:0"], "--x: `0:10:0` needs finite ends and 1 to 200 points"),
        (&["map", "--x", "0:10:3log"], "--x: `0:10:3log` is not FROM:TO:N with numbers"),
        (&["map", "--y", "4:inf:3"], "--y: `4:inf:3` needs finite ends and 1 to 200 points"),
        (&["map", "--band", "NaN"], "--band: `NaN` is not a number"),
        (&["sweep", "--set", "speed=10:40:1"], "--set: speed: `10:40:1` needs finite ends and 2 to 1000 points"),
        (&["sweep", "--set", "speed=,"], "--set: speed: no values"),
        (&["greens", "--f", "10", "--k", "1,,2"], "--k: `` is not a number"),
        (&["report", "--threads", "0"], "--threads: `0` is not a whole number from 1 to 256"),
        (&["uncertainty", "--shard", "0/2"], "--shard: `0/2`: I and N whole numbers with 1 ≤ I ≤ N ≤ "),
        (&["trajectory", "--wheel-prw", "w.prw", "--taping-line-mm", "-x"], "--taping-line-mm: `-x` is not a number"),
    ] {
        let o = crossvib(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = stderr(&o);
        assert!(err.starts_with(line) && err.lines().count() == 1, "{args:?}: {err}");
    }
}

#[test]
fn help_lists_every_command_and_exits_0() {
    let commands = [
        "defaults", "presets", "preset", "validate", "run", "assess", "sweep", "batch", "receptance", "trajectory", "timehistory",
        "report", "cost", "share", "unshare", "greens", "uncertainty", "merge", "map",
    ];
    for args in [&["help"][..], &["--help"], &["-h"]] {
        let o = crossvib(args);
        assert_eq!(o.status.code(), Some(0), "{args:?}");
        let out = String::from_utf8_lossy(&o.stdout);
        for c in commands {
            assert!(out.lines().any(|l| l.trim_start().starts_with(&format!("{c} "))), "{args:?}: {c} missing in\n{out}");
        }
    }
    let map = crossvib(&["help", "map"]);
    assert_eq!(map.status.code(), Some(0));
    let out = String::from_utf8_lossy(&map.stdout);
    for option in ["--x <FROM:TO:N>", "--y <FROM:TO:N[log]>", "--band <HZ>", "--limit <DB>", "--csv"] {
        assert!(out.contains(option), "{option} missing in\n{out}");
    }
    // Without a command: the help, on stderr, and exit 2.
    let none = crossvib(&[]);
    assert_eq!(none.status.code(), Some(2));
    assert!(stderr(&none).contains("Commands:"), "{}", stderr(&none));
}

/// A run label with a comma and quotes (here a file name) is one quoted cell of the batch table,
/// and reads back unchanged.
#[test]
fn csv_cells_with_commas_and_quotes_read_back() {
    let dir = std::env::temp_dir().join(format!("crossvib-cli-args-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("soft, \"wet\" soil.json");
    std::fs::write(&file, r#"{"speed": 30}"#).unwrap();
    let label = file.to_str().unwrap();
    let o = crossvib(&["batch", label, "preset:reference"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let second = text.lines().nth(1).unwrap();
    assert!(second.starts_with(&format!("\"{}\",", label.replace('"', "\"\""))), "{second}");
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 2);
    assert_eq!(&rows[0][0], label);
    assert_eq!(&rows[1][0], "preset:reference");
    assert!(rows.iter().all(|r| r.len() == header.len()), "every row has the header's width");
    let _ = std::fs::remove_dir_all(&dir);
}
