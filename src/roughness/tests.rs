//! Stage-level tests of stage 2 (the issues' "Must show"). The comparisons with references live in
//! the validation registry (crates/validation/), so the report and the tests cannot disagree.

use super::*;
use crate::dynamics;
use crate::scenario::presets;

fn ballast_cases() -> Vec<Scenario> {
    ["ballast-half", "reference", "ballast-double"].iter().map(|id| presets::find(id).map(|p| p.scenario()).unwrap()).collect()
}

#[test]
fn ballast_presets_halve_and_double_the_ballast_stiffness() {
    // Seed Fig. 3's cases: ballast ×0.5, ×1, ×2. That they change R_R clearly and u1 hardly is the
    // check `ballast-insensitivity` of the validation crate.
    let cases = ballast_cases();
    assert_eq!(cases[0].track.vi_rail.ballast_stiffness, 195e6);
    assert_eq!(cases[2].track.vi_rail.ballast_stiffness, 780e6);
}

/// Prints per-preset figures of stages 1–2 (peak, loss of contact, flagged bands); the reference
/// comparisons are in `docs/validation.md` (`make report`):
/// `cargo test --release --lib report_numbers -- --ignored --nocapture`.
#[test]
#[ignore]
fn report_numbers() {
    for p in presets::all() {
        let ps = p.scenario();
        let g = crate::geometry::contact_search(&ps).unwrap();
        let out = dynamics::run(&ps, &g).unwrap();
        let rec = receptances(&ps, out.hertz_constant).unwrap();
        let r = equivalent_roughness(&ps, &ForceRecord::from_contact(&out).unwrap(), &rec).unwrap();
        let lost: f64 = out.loss_of_contact.iter().map(|i| i[1] - i[0]).sum();
        let k = out.force_n[0].iter().position(|f| *f == out.peak_force_n).unwrap_or(0);
        let flagged: Vec<String> = (0..r.band_flagged.len()).filter(|&i| r.band_flagged[i]).map(|i| format!("{:.0}", r.band_frequency_hz[i])).collect();
        println!("{:16} peak {:6.1} kN at x {:+.3} m, contact lost {:4.1} ms, flagged bands [Hz] {}", p.id, out.peak_force_n / 1e3, out.x_m[k], lost * 1e3, flagged.join(","));
    }
}
