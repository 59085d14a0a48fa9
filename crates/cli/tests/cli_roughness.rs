//! `--roughness FILE.csv`: a measured spectrum as every scenario's plain-line roughness, through
//! `run` and `assess`; refusals named `--roughness FILE: path: reason`; findings as notes.

use std::path::PathBuf;
use std::process::{Command, Output};

fn crossvib(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_crossvib")).args(args).output().expect("run crossvib")
}

/// `text` in a file of this test's own.
fn file(name: &str, text: &str) -> String {
    let p: PathBuf = std::env::temp_dir().join(format!("crossvib-cli-roughness-{}-{name}", std::process::id()));
    std::fs::write(&p, text).expect("write file");
    p.to_string_lossy().into_owned()
}

fn json(o: &Output) -> serde_json::Value {
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("JSON")
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    serde_json::from_value(v.clone()).unwrap()
}

/// The ISO 3095:2013 limit (physics-reference §14.3; EN 15610 Annex B), wavelength [m] and level
/// [dB re 1 µm], written as a survey's CSV would be (shortest first, semicolons, decimal comma).
const ISO3095: [(f64, f64); 22] = [
    (0.4, 17.1), (0.315, 15.0), (0.25, 13.0), (0.2, 11.0), (0.16, 9.0), (0.125, 7.0), (0.1, 4.9), (0.08, 2.9), (0.063, 0.9), (0.05, -1.1), (0.04, -3.2),
    (0.0315, -5.0), (0.025, -5.6), (0.02, -6.2), (0.016, -6.8), (0.0125, -7.4), (0.01, -8.0), (0.008, -8.6), (0.0063, -9.2), (0.005, -9.8), (0.004, -10.4),
    (0.00315, -11.0),
];

/// The limit uploaded as a measured spectrum gives the `plain-line-iso3095` preset's plain line
/// (both add the same long-wavelength PSD beyond 0.4 m); the run's scenario holds the spectrum.
#[test]
fn a_measured_spectrum_runs_as_the_plain_line_of_the_scenario() {
    let rows: String = ISO3095.iter().rev().map(|(l, d)| format!("{};{}\n", l.to_string().replace('.', ","), d.to_string().replace('.', ","))).collect();
    let csv = file("iso.csv", &format!("wavelength [m];level [dB re 1 um]\n{rows}"));
    let measured = crossvib(&["run", "--roughness", &csv]);
    let note = String::from_utf8_lossy(&measured.stderr).into_owned();
    assert!(note.contains("22 bands, λ = 0.00315 … 0.4 m, levels −11 … 17.1 dB re 1 µm"), "{note}");
    let m = json(&measured);
    let r = &m["scenario"]["excitation"]["roughness"];
    assert_eq!(r["spectrum"], "measured");
    assert_eq!(floats(&r["wavelengths_m"])[0], 0.4);
    let preset = file("preset.json", &String::from_utf8(crossvib(&["preset", "plain-line-iso3095"]).stdout).unwrap());
    let p = json(&crossvib(&["run", &preset]));
    let (a, b) = (floats(&m["plain_line"]["plain_line_db"]), floats(&p["plain_line"]["plain_line_db"]));
    assert_eq!(a.len(), b.len());
    assert!(a.len() > 10);
    let worst = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-9, "plain line: measured vs ISO limit differ by {worst} dB");
    let excess = floats(&m["plain_line"]["crossing_excess_db"]);
    assert!(excess.iter().all(|e| *e >= 0.0) && excess.iter().any(|e| *e > 3.0), "{excess:?}");
    // `assess` reads it too.
    let a = crossvib(&["assess", "--json", "--roughness", &csv]);
    assert_eq!(a.status.code(), Some(0), "{}", String::from_utf8_lossy(&a.stderr));
}

/// What is not a spectrum is refused by the file and the line; a spectrum in mm is noted and
/// refused by its bound.
#[test]
fn a_bad_roughness_file_is_refused_by_name() {
    let refused = |csv: &str| {
        let o = crossvib(&["run", "--roughness", csv]);
        assert_eq!(o.status.code(), Some(2));
        assert!(o.stdout.is_empty());
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let bad = file("bad.csv", "0.1, 2\n0.05, x\n");
    assert!(refused(&bad).contains(&format!("--roughness {bad}: excitation.roughness: line 2, column 2: `x` is not a number")));
    let missing = file("missing.csv", "");
    let _ = std::fs::remove_file(&missing);
    assert!(refused(&missing).contains(&format!("--roughness {missing}: cannot read")));
    let mm = file("mm.csv", "400, 17.1\n100, 4.9\n3.15, -11\n");
    let e = refused(&mm);
    assert!(e.contains("note: --roughness") && e.contains("are they in mm? Divide them by 1000."), "{e}");
    assert!(e.contains("excitation.roughness.wavelengths_m[0]:"), "{e}");
}
