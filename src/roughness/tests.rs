//! Stage-level tests of stage 2 (the issues' "Must show").

use super::*;
use crate::dynamics::tests::{default_dip, default_hertz};
use crate::dynamics::{self};

#[test]
#[ignore]
fn probe_f0_and_bands() {
    let s = Scenario::default();
    let t = std::time::Instant::now();
    let rec = receptances(&s, default_hertz()).unwrap();
    println!("receptances {:?}", t.elapsed());
    for k in [0usize, 3, 8, 12, 16, 20, 28, 40, 60, 80, 120, 160, 200, 240, 260, 280, 320, 400, 600, 800, 1000, 1259] {
        let f0 = rec.unit_roughness_force_n_per_m[k][0];
        println!("{:6.2} Hz |F0,1| {:.3e} |F0,2| {:.3e} |RR11| {:.3e} |RW11| {:.3e}", rec.f_hz[k], f0.norm(), rec.unit_roughness_force_n_per_m[k][1].norm(), rec.rail[k][0][0].norm(), rec.wheel[k][0][0].norm());
    }
    let out = dynamics::run(&s, &default_dip()).unwrap();
    let t = std::time::Instant::now();
    let r = equivalent_roughness(&s, &ForceRecord::from_contact(&out).unwrap(), &rec).unwrap();
    println!("roughness {:?}", t.elapsed());
    for i in 0..r.band_wavelength_m.len() {
        println!("λ {:.4} m f {:.1} Hz L {:.1} dB {}", r.band_wavelength_m[i], r.band_frequency_hz[i], r.band_level_db_re_1um[i], r.band_flagged[i]);
    }
    println!("{:?}", r.warnings);
    let mut long = s.clone();
    long.numerics.dynamics.lead_out = 2.5;
    let out_l = dynamics::run(&long, &default_dip()).unwrap();
    let rl = equivalent_roughness(&long, &ForceRecord::from_contact(&out_l).unwrap(), &rec).unwrap();
    let mut edge = s.clone();
    edge.numerics.roughness.edge_time = 0.1;
    let re = equivalent_roughness(&edge, &ForceRecord::from_contact(&out).unwrap(), &rec).unwrap();
    let mut fixed = s.clone();
    fixed.numerics.dynamics.car_body = crate::scenario::CarBody::Fixed;
    let recf = receptances(&fixed, default_hertz()).unwrap();
    let out_f = dynamics::run(&fixed, &default_dip()).unwrap();
    let rf = equivalent_roughness(&fixed, &ForceRecord::from_contact(&out_f).unwrap(), &recf).unwrap();
    for i in 0..r.band_wavelength_m.len() {
        println!("f {:6.1} base {:6.2} long-lead-out {:+.2} edge0.1 {:+.2} fixed-body {:+.2}", r.band_frequency_hz[i], r.band_level_db_re_1um[i], rl.band_level_db_re_1um[i] - r.band_level_db_re_1um[i], re.band_level_db_re_1um[i] - r.band_level_db_re_1um[i], rf.band_level_db_re_1um[i] - r.band_level_db_re_1um[i]);
    }
}

#[test]
#[ignore]
fn probe_receptance_cost() {
    let s = Scenario::default();
    let t = LinearTwin::new(&s, default_hertz()).unwrap();
    let n = 1000;
    let c = std::time::Instant::now();
    let mut acc = 0.0;
    for k in 0..n { acc += t.rail(1.0 + k as f64).unwrap()[0][0].re; }
    println!("rail {:?}", c.elapsed() / n);
    let c = std::time::Instant::now();
    for k in 0..n { acc += t.wheel(1.0 + k as f64).unwrap()[0][0].re; }
    println!("wheel {:?}", c.elapsed() / n);
    let m = crate::dynamics::VehicleModel::new(&s.vehicle, crate::scenario::VehicleDofs::Full17);
    let c = std::time::Instant::now();
    for k in 0..n { acc += m.model.dynamic_stiffness(1.0 + k as f64)[(0, 0)].re; }
    println!("dynstiff {:?}", c.elapsed() / n);
    let c = std::time::Instant::now();
    for k in 0..n { let d = m.model.dynamic_stiffness(1.0 + k as f64); acc += d.lu().determinant().re; }
    println!("dynstiff+lu {:?} {acc}", c.elapsed() / n);
}

#[test]
#[ignore]
fn probe_receptance_cost2() {
    use crate::dynamics::linear::receptance_of;
    let s = Scenario::default();
    let m = crate::dynamics::VehicleModel::new(&s.vehicle, crate::scenario::VehicleDofs::Full17);
    let n = 1000;
    let pts = m.layout.contacts[0].clone();
    let mut acc = 0.0;
    let c = std::time::Instant::now();
    for k in 0..n { let d = m.model.dynamic_stiffness(1.0 + k as f64); acc += receptance_of(d, &pts).unwrap()[(0,0)].re; }
    println!("receptance_of {:?}", c.elapsed() / n);
    let c = std::time::Instant::now();
    for k in 0..n { let d = m.model.dynamic_stiffness(1.0 + k as f64); let lu = d.lu(); acc += lu.u()[(0,0)].re; }
    println!("lu {:?}", c.elapsed() / n);
    let c = std::time::Instant::now();
    let rhs = nalgebra::DMatrix::<Complex64>::from_element(17, 2, Complex64::new(1.0, 0.0));
    for k in 0..n { let d = m.model.dynamic_stiffness(1.0 + k as f64); let x = d.lu().solve(&rhs).unwrap(); acc += x[(0,0)].re; }
    println!("lu solve {:?} {acc}", c.elapsed() / n);
}
