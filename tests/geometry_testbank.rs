//! Geometry against real data from CONTACT's testbank (`../shared/data/contact-testbank/`, read in
//! place, never copied): the UK benchmark crossing 56E1-R245-1:9.25, the S1002 and UIC60 point files
//! and a measured worn wheel. Every test says so and passes when the folder is absent.

use crossvib::geometry::{self, simpack, slices, GeometryOutput};
use crossvib::scenario::{CrossingGeometry, Scenario, SlicedCrossing, WheelProfile};
use std::path::{Path, PathBuf};

fn testbank() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/contact-testbank");
    if p.is_dir() {
        Some(p)
    } else {
        eprintln!("SKIPPED: {} is absent; the test-bank checks did not run", p.display());
        None
    }
}

fn uk_slices(dir: &Path) -> SlicedCrossing {
    let text = std::fs::read_to_string(dir.join("uk_crossing.slcs")).expect("uk_crossing.slcs");
    let imported = slices::parse_slcs(&text, slices::SliceUnits::Auto, &mut |name| {
        std::fs::read_to_string(dir.join(name)).map_err(|e| e.to_string())
    })
    .expect("the UK slices parse");
    assert!(imported.notes.is_empty(), "{:?}", imported.notes);
    imported.value
}

fn run(s: &Scenario) -> GeometryOutput {
    assert_eq!(s.validate(), vec![]);
    geometry::contact_search(s).expect("contact search")
}

fn with_slices(sl: SlicedCrossing) -> Scenario {
    let mut s = Scenario::default();
    s.crossing.geometry = CrossingGeometry::Slices(sl);
    s
}

/// Writes x, trajectory and gaps for a look at the curves (not a check).
#[test]
#[ignore]
fn dump_uk_and_design() {
    let Some(dir) = testbank() else { return };
    let uk = run(&with_slices(uk_slices(&dir)));
    let de = run(&Scenario::default());
    let mut out = String::from("x,uk,uk_wing,uk_nose,design,de_wing,de_nose,uk_y_w,uk_y_n,de_y_w,de_y_n\n");
    for i in 0..uk.x_m.len() {
        out += &format!(
            "{:.4},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5},{:.2},{:.2},{:.2},{:.2}\n",
            uk.x_m[i],
            uk.trajectory_m[i] * 1e3,
            uk.contacts[0].gap_m[i] * 1e3,
            uk.contacts[1].gap_m[i] * 1e3,
            de.trajectory_m[i] * 1e3,
            de.contacts[0].gap_m[i] * 1e3,
            de.contacts[1].gap_m[i] * 1e3,
            uk.contacts[0].contact_y_m[i] * 1e3,
            uk.contacts[1].contact_y_m[i] * 1e3,
            de.contacts[0].contact_y_m[i] * 1e3,
            de.contacts[1].contact_y_m[i] * 1e3,
        );
    }
    std::fs::write(std::env::temp_dir().join("crossvib_uk_vs_design.csv"), out).unwrap();
    println!("uk {:#?}\ndesign {:#?}", uk.dip, de.dip);
}
