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

/// CPU time of this process [s] from /proc (Linux), to time on a shared, loaded machine.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// Wall and CPU time of the search on the default grid (print only; run with --release).
#[test]
#[ignore]
fn time_default_search() {
    let time = |label: &str, s: &Scenario| {
        let n = 50;
        let (t, c) = (std::time::Instant::now(), cpu_seconds());
        for _ in 0..n {
            std::hint::black_box(geometry::contact_search(s).unwrap());
        }
        let wall = t.elapsed().as_secs_f64() * 1e3 / n as f64;
        let cpu = c.zip(cpu_seconds()).map(|(a, b)| (b - a) * 1e3 / n as f64);
        println!("{label}: {wall:.2} ms wall, {:.2} ms CPU per search", cpu.unwrap_or(f64::NAN));
    };
    time("design", &Scenario::default());
    let Some(dir) = testbank() else { return };
    time("UK slices", &with_slices(uk_slices(&dir)));
}

/// Dip descriptors of the crossing presets (print only).
#[test]
#[ignore]
fn print_preset_dips() {
    for id in ["reference", "worn-wheel", "crossing-1-15", "crossing-steep"] {
        let s = crossvib::scenario::presets::find(id).unwrap().scenario();
        let g = run(&s);
        match &g.dip {
            Some(d) => println!(
                "{id:16} transfer {:.4} m drop {:.3} mm depth {:.3} mm rise {:.3} mm down {:.2}/{:.2} up {:.2}/{:.2} total {:.2} mrad start {:.3} end {:.3}",
                d.transfer_x_m, d.transfer_drop_m * 1e3, d.dip_depth_m * 1e3, d.rise_m * 1e3,
                d.down_angle_rad * 1e3, d.down_slope_at_transfer_rad * 1e3, d.up_angle_rad * 1e3, d.up_slope_at_transfer_rad * 1e3,
                d.total_dip_angle_rad * 1e3, d.dip_start_x_m, d.dip_end_x_m
            ),
            None => println!("{id}: no transfer"),
        }
    }
}

/// Hollow-wear variants and the measured worn wheel (print only).
#[test]
#[ignore]
fn print_worn_variants() {
    let show = |label: &str, g: &GeometryOutput| match &g.dip {
        Some(d) => println!(
            "{label:28} transfer {:.4} drop {:.3} depth {:.3} rise {:.3} total {:.2} mrad start {:.3} | wing plateau {:.3} at x=0 (y {:.1} mm)",
            d.transfer_x_m, d.transfer_drop_m * 1e3, d.dip_depth_m * 1e3, d.rise_m * 1e3, d.total_dip_angle_rad * 1e3, d.dip_start_x_m,
            g.gap_at(0, 0.0).unwrap() * 1e3, g.contacts[0].contact_y_m[1000] * 1e3
        ),
        None => println!("{label}: no transfer"),
    };
    show("new", &run(&Scenario::default()));
    for (d, w, c) in [(0.002, 0.06, 0.005), (0.002, 0.07, 0.0), (0.002, 0.08, 0.0), (0.002, 0.07, -0.005), (0.0025, 0.075, -0.003), (0.003, 0.08, 0.0), (0.002, 0.06, -0.005), (0.0015, 0.065, 0.0)] {
        let mut s = Scenario::default();
        s.wheel.profile = WheelProfile::HollowWorn { depth: d, width: w, centre: c };
        show(&format!("hollow {:.1}/{:.0}/{:.0} mm", d * 1e3, w * 1e3, c * 1e3), &run(&s));
    }
    let Some(dir) = testbank() else { return };
    let text = std::fs::read_to_string(dir.join("worn_high_mileage.prw")).unwrap();
    let w = simpack::wheel_from_prw(&text, 0.070).unwrap();
    println!("notes {:?}", w.notes);
    let mut s = Scenario::default();
    s.wheel.profile = w.value;
    show("worn_high_mileage", &run(&s));
}

/// Trajectories of wear variants to a CSV for an offline dynamic check (not a check).
#[test]
#[ignore]
fn dump_worn_trajectories() {
    let mut cols: Vec<(String, GeometryOutput)> = vec![("new".into(), run(&Scenario::default()))];
    for (d, w, c) in [(0.002, 0.06, 0.005), (0.002, 0.07, -0.005), (0.0025, 0.075, -0.003), (0.003, 0.08, 0.0), (0.002, 0.08, 0.0)] {
        let mut s = Scenario::default();
        s.wheel.profile = WheelProfile::HollowWorn { depth: d, width: w, centre: c };
        cols.push((format!("h{:.1}_{:.0}_{:.0}", d * 1e3, w * 1e3, c * 1e3), run(&s)));
    }
    for id in ["crossing-1-15", "crossing-steep"] {
        cols.push((id.into(), run(&crossvib::scenario::presets::find(id).unwrap().scenario())));
    }
    let mut out = String::from("x");
    for (n, _) in &cols {
        out += &format!(",{n}");
    }
    out += "\n";
    for i in 0..cols[0].1.x_m.len() {
        out += &format!("{:.4}", cols[0].1.x_m[i]);
        for (_, g) in &cols {
            out += &format!(",{:.6e}", g.trajectory_m[i]);
        }
        out += "\n";
    }
    std::fs::write(std::env::temp_dir().join("crossvib_worn.csv"), out).unwrap();
}
