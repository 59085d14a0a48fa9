//! Checks of the building transfer (issue 22): the E DIN 45672-3 tables, the floor oscillator, the
//! footprint average, Kurzweil's room relation, and the floor history against its bands.

use super::{sig, Check, Context, Needs, Outcome, Stage};
use crate::scenario::{FloorKind, Foundation, Scenario};
use crate::signal::{band_energy, bands::Band, levels::interval_energy, spectrum};
use crossvib::building::{din45672 as din, physical, presets::BUILDING_PRESETS};
use crossvib::scenario::building::DIN_FLOOR_COLUMNS_HZ;

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "din45672-3-tables",
        stage: Stage::Assessment,
        title: "E DIN 45672-3 Annex A tables and Table 2 as transcribed",
        reference: "jmrplens/phonometry railway_prediction.py @97ae985 (GROUND_TO_FLOOR_DB, GROUND_TO_FOUNDATION_DB, FOUNDATION_TO_FLOOR_DB, KB_WEIGHTING_TABLE_DB): spot values; Tables A.1/A.2 columns 8–16 Hz and 31.5–80 Hz are one row shifted by a band",
        tolerance: "equal (0 dB)",
        needs: Needs::Nothing,
        run: tables,
    },
    Check {
        id: "din45672-annex-c",
        stage: Stage::Assessment,
        title: "E DIN 45672-3 Annex C worked example through crossvib's Clause 7 code",
        reference: "E DIN 45672-3:2023-02 Annex C, Table C.1 (printed page 34: L_v,E, ΔL_v,BB, ΔL_v,DF and L_v per band, 4–250 Hz) and C.3 (78,1 dB → KB_FTm 0,4, KB_Fmax 0,6, peak 1,81 mm/s; 200 trams by day, 20 by night, α = 0,7); as transcribed by jmrplens/phonometry tests/vibration/immission/test_railway_prediction.py @0adfbe9 (TABLE_C1), which also gives Clause 7's own reading (the 14 KB-weighted bands 4–80 Hz: 77,73 dB, KB_FTm 0,385, peak 1,73 mm/s) and Formula (11) from the printed inputs (0,090 day, 0,040 night; the print's 0,11 and 0,05 do not follow from them, phonometry's docs/ERRATA.md)",
        tolerance: "L_v per band within 0,1 dB of the print (the print rounds its terms after summing); the 19-band sum to 0,05 dB, KB values to the print's digits; Clause 7 sum within 0,02 dB, KB_FTm within 0,002, peak within 0,01 mm/s; Formula (11) within 0,0005",
        needs: Needs::Nothing,
        run: annex_c,
    },
    Check {
        id: "floor-oscillator",
        stage: Stage::Assessment,
        title: "Floor on a moving base: transmissibility against its closed form",
        reference: "|T| = √(1 + (2ζr)²)/√((1 − r²)² + (2ζr)²): √(1 + 4ζ²)/(2ζ) at r = 1, → 1 for r → 0, (1/r)² undamped and → 2ζ/r damped for r ≫ 1",
        tolerance: "relative < 1e-12 at r = 1; < 1e-3 at r = 0.01; < 1 % at r = 1000",
        needs: Needs::Nothing,
        run: oscillator,
    },
    Check {
        id: "footprint-average",
        stage: Stage::Assessment,
        title: "Kinematic averaging of a plane wave over the footprint",
        reference: "the mean of e^{−iky} over 2001 points across the width (trapezoidal) against sin(kW/2)/(kW/2), W = 10 m, kW/2 from 0 to 12",
        tolerance: "|Δ| < 1e-6",
        needs: Needs::Nothing,
        run: footprint,
    },
    Check {
        id: "footprint-average-field",
        stage: Stage::Assessment,
        title: "The ground's field averaged over the footprint with its phase: far on a halfspace it is the plane wave's sinc; the closed form along the track against Gauss points",
        reference: "homogeneous halfspace (the seed's lower layer, C_s = 660 m/s, η = 0.1), receivers at 30, 60, 120 m, footprint 1 m along × 10 m across: A(f) against sin(k̃W/2)/(k̃W/2), k̃ = ω/c_R (1 + iη)^{−1/2} (c_R the halfspace's Rayleigh speed); on the default scenario and the presets' footprints: the closed-form mean along the track against Gauss–Legendre points in x of the same kernel's field (four times the points the phase asks for), and the refined A (computed at some frequencies, cubic in ln f between) against A at every frequency; the chain's A by the physical method (from the band kernel the transfer functions' solve makes with the same look-ups of G) against A at every frequency made afterwards",
        tolerance: "|A − sinc| < 0.11 at 10–80 Hz at every distance (what is achieved: the residual, ≈ 0.1 near the sinc's zeros, does not fall further from 60 to 120 m — the track is a line source of finite extent, the field falls as 1/√r across the footprint, and above 80 Hz at 120 m the field is e^{−8} down where the quadrature noise dominates); closed form against points < 5e-6 (achieved 3.5e-6, the office's 40 m at the 128-point cap; 8× the points agree to 5e-14 on the others); refinement < 3e-3 (the transfer functions' own quadrature leaves ≈ 1e-3 of frequency-to-frequency jitter in A); solved with the transfer functions ≤ 1e-14 (the two sum the same products in the same order: achieved 0)",
        needs: Needs::Nothing,
        run: footprint_field,
    },
    Check {
        id: "foundation-impedance",
        stage: Stage::Assessment,
        title: "The foundation's dynamic stiffness on the soil (physical method): static, high-frequency and mass–spring limits",
        reference: "ω = 0 on a halfspace: Boussinesq's (1 − ν)P/(2πGr) averaged twice over the rectangle (closed-form ∫∫∫∫ dA dA′/r); a0 ≫ 1: K → iωρC_p A; a heavy building (a0 = 0.2): peak of K/(K − ω²M) at √(K₀/M)/2π, height against Lysmer's analog ζ = 0.425/√B_z + η/2 (Richart, Hall & Woods 1970)",
        tolerance: "static relative < 5e-5; a0 = 20: < 2.5 %; peak frequency within 2.5 %, height within 16 % (a rigid disc's damping, not a uniform load's)",
        needs: Needs::Nothing,
        run: foundation_impedance,
    },
    Check {
        id: "kurzweil-room",
        stage: Stage::Assessment,
        title: "Radiated sound in a typical room: L_p ≈ L_v re 1 µin/s (Kurzweil 1979)",
        reference: "Kurzweil's L_p ≈ L_v (re 1 µin/s) for a typical room: V = 50 m³, T60 = 0.5 s, S = 20 m², σ = 1 (physics-reference §14.1)",
        tolerance: "|L_p − L_v| < 2 dB",
        needs: Needs::Nothing,
        run: kurzweil,
    },
    Check {
        id: "floor-history-bands",
        stage: Stage::Assessment,
        title: "Floor history on every building preset by each method: its bands are the free field's + ΔL, Parseval",
        reference: "each preset by each of the three methods (E DIN 45672-3 refuses piles by name): band levels of the floor history minus those of the ground history (same spectra) against the transfer ΔL (table values for the table methods, the band's energy ratio through T(f) for the physical one); Σ v² Δt of the floor history against its band energies",
        tolerance: "|Δ| < 0.05 dB in every band ≥ 32 bins wide (the two bins straddling a band edge take one band's gain); Parseval relative < 1e-9",
        needs: Needs::Nothing,
        run: floor_history,
    },
];

fn tables(_: &Context) -> Result<Outcome, String> {
    // (what, got, phonometry's value)
    let spots = [
        ("A.1 concrete f_e 20 Hz, 20 Hz band", din::ground_to_floor_db(FloorKind::Concrete, 20.0, 20.0), 13.12),
        ("A.1 concrete f_e 80 Hz, 250 Hz band", din::ground_to_floor_db(FloorKind::Concrete, 80.0, 250.0), -1.94),
        ("A.2 timber f_e 8 Hz, 8 Hz band", din::ground_to_floor_db(FloorKind::Timber, 8.0, 8.0), 20.0),
        ("A.2 timber f_e 25 Hz, 25 Hz band", din::ground_to_floor_db(FloorKind::Timber, 25.0, 25.0), 12.0),
        ("A.3 basement 31.5 Hz", Some(din::ground_to_foundation_db(Foundation::Basement, 31.5)), -9.3),
        ("A.4 ground floor 4 Hz", Some(din::ground_to_foundation_db(Foundation::GroundFloor, 4.0)), -3.2),
        ("A.5 concrete f/f_e = 1", Some(din::foundation_to_floor_db(FloorKind::Concrete, 1.0)), 17.26),
        ("A.6 timber f/f_e = 0.8", Some(din::foundation_to_floor_db(FloorKind::Timber, 0.8)), 17.4),
        ("Table 2, 4 Hz", Some(din::kb_correction_db(4.0)), -4.7),
        ("Table 2, 12.5 Hz", Some(din::kb_correction_db(12.5)), -0.8),
    ];
    let bad: Vec<String> = spots.iter().filter(|(_, g, w)| *g != Some(*w)).map(|(n, g, w)| format!("{n}: {g:?} against {w}")).collect();
    // Columns 8, 10, 12.5, 16 Hz (and 31.5 … 80 Hz) of Table A.1 are one profile shifted band by band.
    let mut shifts = 0;
    let mut bad_shift = Vec::new();
    for (table, name) in [(&din::GROUND_TO_FLOOR_CONCRETE, "A.1"), (&din::GROUND_TO_FLOOR_TIMBER, "A.2")] {
        let groups: &[std::ops::Range<usize>] = if name == "A.1" { &[0..4, 6..11] } else { &[0..2, 6..11] };
        for g in groups {
            for k in g.start..g.end - 1 {
                for j in 0..18 {
                    shifts += 1;
                    if table[k + 1][j + 1] != table[k][j] {
                        bad_shift.push(format!("{name} f_e {} Hz band {}", DIN_FLOOR_COLUMNS_HZ[k + 1], din::BANDS_HZ[j + 1]));
                    }
                }
            }
        }
    }
    let pass = bad.is_empty() && bad_shift.is_empty();
    let mut o = Outcome::new(format!("{} of {} spot values equal; {} of {} shifted entries equal", spots.len() - bad.len(), spots.len(), shifts - bad_shift.len(), shifts), pass)
        .detail("Annex C's worked example: check din45672-annex-c");
    for b in bad.iter().chain(&bad_shift).take(10) {
        o = o.detail(b.clone());
    }
    Ok(o)
}

fn oscillator(_: &Context) -> Result<Outcome, String> {
    let (f0, z) = (20.0, 0.05);
    let peak = physical::transmissibility(f0, f0, z).norm();
    let e_peak = (peak / ((1.0 + 4.0 * z * z).sqrt() / (2.0 * z)) - 1.0).abs();
    let e_low = (physical::transmissibility(0.01 * f0, f0, z).norm() - 1.0).abs();
    let r = 1000.0;
    let e_high_damped = (physical::transmissibility(r * f0, f0, z).norm() / (2.0 * z / r) - 1.0).abs();
    let e_high_undamped = (physical::transmissibility(r * f0, f0, 0.0).norm() / (1.0 / (r * r - 1.0)) - 1.0).abs();
    let pass = e_peak < 1e-12 && e_low < 1e-3 && e_high_damped < 0.01 && e_high_undamped < 1e-9;
    Ok(Outcome::new(
        format!("|T(f0)| = {} (1/(2ζ) = {}); errors: peak {}, r = 0.01 {}, r = 1000 damped {}, undamped {}", sig(peak, 5), sig(1.0 / (2.0 * z), 5), sig(e_peak, 2), sig(e_low, 2), sig(e_high_damped, 2), sig(e_high_undamped, 2)),
        pass,
    )
    .detail("f0 = 20 Hz, ζ = 0.05"))
}

fn footprint(_: &Context) -> Result<Outcome, String> {
    let w = 10.0;
    let n = 2001;
    let mut worst = 0.0f64;
    for i in 0..=48 {
        let k = 0.25 * f64::from(i) * 2.0 / w;
        let mut sum = num_complex::Complex64::new(0.0, 0.0);
        for j in 0..n {
            let y = -0.5 * w + w * j as f64 / (n - 1) as f64;
            let weight = if j == 0 || j == n - 1 { 0.5 } else { 1.0 };
            sum += weight * num_complex::Complex64::from_polar(1.0, -k * y);
        }
        let mean = sum / (n - 1) as f64;
        worst = worst.max((mean - physical::kinematic_average(k, w)).norm());
    }
    Ok(Outcome::new(format!("max |Δ| = {}", sig(worst, 2)), worst < 1e-6).detail("49 wavenumbers, kW/2 = 0 … 12 (past three zeros)"))
}

fn kurzweil(_: &Context) -> Result<Outcome, String> {
    let room = crossvib::scenario::Room::default();
    let p_per_v = physical::pressure_per_velocity(room.floor_area_m2, room.radiation_efficiency, room.absorption());
    // L_p for a floor at L_v = 0 dB re 1 µin/s.
    let d = 20.0 * (2.54e-8 * p_per_v / physical::PRESSURE_REFERENCE).log10();
    Ok(Outcome::new(format!("L_p − L_v(re 1 µin/s) = {} dB", super::signed(d, 3)), d.abs() < 2.0)
        .detail(format!("V = {} m³, T60 = {} s → A = {} m², S = {} m², ρc = {} Pa s/m", room.volume_m3, room.reverberation_time_s, sig(room.absorption(), 4), room.floor_area_m2, sig(physical::AIR_IMPEDANCE, 4))))
}

fn floor_history(ctx: &Context) -> Result<Outcome, String> {
    let mut worst_band = 0.0f64;
    let mut worst_parseval = 0.0f64;
    let mut details = Vec::new();
    use crossvib::scenario::BuildingMethod;
    let mut refused = Vec::new();
    for (p, method) in BUILDING_PRESETS.iter().flat_map(|p| [BuildingMethod::Din45672_3, BuildingMethod::Fta, BuildingMethod::Physical].map(|m| (p, m))) {
        let mut s = Scenario::default();
        let mut b = (p.building)();
        let own = b.method == method;
        b.method = method;
        s.receiver.building = Some(b);
        // E DIN 45672-3 has no table for piles: refused by name.
        let errors = s.validate();
        if !errors.is_empty() {
            if errors.iter().all(|e| e.path == "receiver.building.foundation") {
                refused.push(format!("{} by {}", p.key, crossvib::building::method_key(method)));
                continue;
            }
            return Err(format!("{} by {method:?}: {errors:?}", p.key));
        }
        let key = if own { format!("building:{}", p.key) } else { format!("building:{}:{}", p.key, crossvib::building::method_key(method)) };
        let r = ctx.results(&key, &s)?;
        let b = r.building.as_ref().ok_or("no building output")?;
        let g = r.ground.as_ref().and_then(|g| g.time_history.as_ref()).ok_or("no ground history")?;
        let f = b.floor_time_history.as_ref().ok_or("no floor history")?;
        let c = b.worst().ok_or("no case")?;
        let n = f.t_s.len();
        let (sg, sf) = (spectrum(&g.velocity_m_per_s, g.dt(), n), spectrum(&f.velocity_m_per_s, f.dt(), n));
        let mut worst = 0.0f64;
        for (i, &fc) in b.band_hz.iter().enumerate() {
            let band = Band::containing(fc);
            if (band.upper - band.lower) / sg.df < 32.0 {
                continue;
            }
            let (eg, ef) = (band_energy(&sg, &band), band_energy(&sf, &band));
            if eg > 0.0 {
                let got = 10.0 * (ef / eg).log10();
                worst = worst.max((got - c.foundation_step_db[i] - c.floor_step_db[i]).abs());
            }
        }
        let time: f64 = f.velocity_m_per_s.iter().map(|v| v * v * f.dt()).sum();
        let fmax = (sf.values.len() - 1) as f64 * sf.df;
        let parseval = (interval_energy(&sf, 0.0, fmax) / time - 1.0).abs();
        worst_band = worst_band.max(worst);
        worst_parseval = worst_parseval.max(parseval);
        details.push(format!("{} ({}): max band |Δ| {} dB, Parseval {}", p.key, b.method, sig(worst, 2), sig(parseval, 2)));
    }
    let mut o = Outcome::new(format!("max band |Δ| {} dB; Parseval {}", sig(worst_band, 2), sig(worst_parseval, 2)), worst_band < 0.05 && worst_parseval < 1e-9 && refused.len() <= 1);
    for r in &refused {
        o = o.detail(format!("{r}: refused (receiver.building.foundation: no E DIN 45672-3 table for piles)"));
    }
    for d in details {
        o = o.detail(d);
    }
    Ok(o.detail("the default scenario with each building preset and each method; the floor history is the ground's record plus 1 s of the floor's ringing, both spectra on its length"))
}

fn foundation_impedance(_: &Context) -> Result<Outcome, String> {
    use crossvib::building::foundation::{halfspace_static_compliance, mean_compliance, FoundationStiffness};
    use crossvib::ground::layered::{LayeredSoil, Material};
    use crossvib::scenario::{Footprint, SoilLayer};
    use num_complex::Complex64 as C;
    use std::f64::consts::PI;
    let l = SoilLayer::seed_halfspace();
    let (cs, rho, eta, nu) = (l.shear_wave_speed, l.density, l.loss_factor, l.poisson_ratio());
    let m = Material::new(l.dilatational_wave_speed, cs, rho, eta);
    let soil = LayeredSoil::halfspace(m);
    let g = C::new(cs * cs * rho, cs * cs * rho * eta);
    let mut e_static = 0.0f64;
    for (a, b) in [(10.0, 10.0), (20.0, 10.0), (12.0, 3.0)] {
        let fp = Footprint { length_m: a, width_m: b, ..Default::default() };
        let want = halfspace_static_compliance(1.0, nu, a, b) / g;
        e_static = e_static.max(((mean_compliance(&soil, &fp, 0.0) - want) / want).norm());
    }
    let square = Footprint { length_m: 10.0, width_m: 10.0, ..Default::default() };
    let f_hf = 20.0 * cs / (PI * 10.0);
    let want_hf = C::new(0.0, 2.0 * PI * f_hf) * rho * m.cp * 100.0;
    let e_hf = ((1.0 / mean_compliance(&soil, &square, 2.0 * PI * f_hf) - want_hf) / want_hf).norm();
    // A heavy building: m″ = 10⁶ kg/m² on 20 m × 20 m.
    let big = Footprint { length_m: 20.0, width_m: 20.0, ..Default::default() };
    let k0 = (1.0 / (halfspace_static_compliance(1.0, nu, 20.0, 20.0) / g)).re;
    let m2 = 1e6;
    let f0 = (k0 / (m2 * 400.0)).sqrt() / (2.0 * PI);
    let a = (400.0 / PI).sqrt();
    let zeta = 0.425 / ((1.0 - nu) * m2 * 400.0 / (4.0 * rho * a.powi(3))).sqrt() + eta / 2.0;
    let t = FoundationStiffness::new(&soil, &big, 0.3 * f0, 3.0 * f0);
    let (f_pk, h_pk) = (0..=400).map(|i| 0.3 * f0 * 10f64.powf(f64::from(i) / 400.0)).map(|f| (f, t.response(f, m2).norm())).fold((0.0, 0.0), |x, y| if y.1 > x.1 { y } else { x });
    let (e_f, e_h) = ((f_pk / f0 - 1.0).abs(), (h_pk * 2.0 * zeta - 1.0).abs());
    let pass = e_static < 5e-5 && e_hf < 0.025 && e_f < 0.025 && e_h < 0.16;
    let mut o = Outcome::new(
        format!("static {}; a0 = 20: {}; peak at {} f0 (f0 = {} Hz), |H| {} against 1/(2ζ) = {}", sig(e_static, 2), sig(e_hf, 2), sig(f_pk / f0, 4), sig(f0, 3), sig(h_pk, 3), sig(1.0 / (2.0 * zeta), 3)),
        pass,
    )
    .detail(format!("seed halfspace C_s = {cs} m/s, ρ = {rho} kg/m³, η = {eta}, ν = {}; static footprints 10×10, 20×10, 12×3 m", sig(nu, 3)));
    // The trend on the seed soil: the default footprint and mass, |K/(K − ω²M)| per band.
    let s = Scenario::default();
    let seed = LayeredSoil::from_scenario(&s.soil, s.soil_base).map_err(|e| e.to_string())?;
    let fp = Footprint::default();
    let t = FoundationStiffness::new(&seed, &fp, 3.5, 280.0);
    let row: Vec<String> = [4.0, 8.0, 16.0, 31.5, 63.0, 125.0, 250.0].iter().map(|&f| format!("{f} Hz {}", super::signed(20.0 * t.response(f, fp.mass_per_area_kg_m2).norm().log10(), 3))).collect();
    o = o.detail(format!("seed soil, {} m × {} m, m″ = {} kg/m²: inertial step {} dB", fp.length_m, fp.width_m, fp.mass_per_area_kg_m2, row.join(", ")));
    Ok(o)
}

fn footprint_field(_: &Context) -> Result<Outcome, String> {
    use crossvib::ground::footprint::{average, average_by_points, average_every, plane_wave_average};
    use crossvib::ground::GroundTransfer;
    use crossvib::scenario::{Footprint, SoilLayer};
    use num_complex::Complex64 as C;
    use std::f64::consts::PI;
    let mut far = Vec::new();
    let mut o_details = Vec::new();
    let eta = 0.1;
    let layer = SoilLayer::seed_halfspace();
    let c_r = layer.rayleigh_wave_speed();
    let fp = Footprint { length_m: 1.0, width_m: 10.0, ..Default::default() };
    for d in [30.0, 60.0, 120.0] {
        let mut s = Scenario::default();
        s.soil = vec![layer.clone()];
        s.receiver.distance = d;
        let t = GroundTransfer::compute(&s).map_err(|e| e.to_string())?;
        let a = average(&t, &s, &fp);
        let sinc = |f: f64| plane_wave_average(C::new(2.0 * PI * f / c_r, 0.0) / C::new(1.0, eta).sqrt(), fp.width_m);
        let worst = a.f_hz.iter().zip(&a.ratio).filter(|(f, _)| (10.0..=80.0).contains(*f)).map(|(&f, &got)| ((got - sinc(f)).norm(), f)).fold((0.0, 0.0), |x, y| if y.0 > x.0 { y } else { x });
        far.push(worst.0);
        let at = |f: f64| format!("{f} Hz: A = {} against {}", fmt_c(a.at(f)), fmt_c(sinc(f)));
        o_details.push(format!("d = {d} m: max |A − sinc| {} at {} Hz; {}; {}; {}", sig(worst.0, 2), sig(worst.1, 3), at(20.0), at(63.0), at(160.0)));
    }
    // The closed form along the track against Gauss–Legendre points in x of the band kernel's field
    // (four times the points the phase asks for; the 128-point cap leaves 3.5e-6 for the office's
    // 40 m), and the refined A against A at every frequency, on the
    // default scenario (two-layer soil, receiver at 16 m) for each preset's footprint.
    let s = Scenario::default();
    let t = GroundTransfer::compute(&s).map_err(|e| e.to_string())?;
    let (mut worst_conv, mut worst_refine, mut worst_solved) = (0.0f64, 0.0f64, 0.0f64);
    let mut solved_details = Vec::new();
    for p in &BUILDING_PRESETS {
        let fp = (p.building)().footprint;
        let (every, points, refined) = (average_every(&t, &s, &fp), average_by_points(&t, &s, &fp, 4.0), average(&t, &s, &fp));
        // The chain's A by the physical method: from the band kernel the transfer functions' solve
        // made with the same look-ups of G, at every frequency, against A at every frequency made
        // afterwards (`every`).
        let mut housed = s.clone();
        housed.receiver.building = Some(crossvib::scenario::Building { method: crossvib::scenario::BuildingMethod::Physical, ..(p.building)() });
        let solved = average(&GroundTransfer::compute(&housed).map_err(|e| e.to_string())?, &housed, &fp);
        let (d, _) = every.largest_difference(&solved);
        let complete = solved.computed == every.f_hz.len() && solved.ratio.iter().all(|a| a.is_finite());
        worst_solved = worst_solved.max(if complete { d } else { f64::INFINITY });
        solved_details.push(format!("{}: A from the band kernel solved with the transfer functions, at {} of {} frequencies, against A at every frequency made afterwards: max |ΔA| {}", p.key, solved.computed, every.f_hz.len(), sig(d, 2)));
        let ((e, f_e), (r, f_r)) = (every.largest_difference(&points), every.largest_difference(&refined));
        worst_conv = worst_conv.max(e);
        worst_refine = worst_refine.max(r);
        o_details.push(format!(
            "{} ({} m × {} m): max |A(closed form) − A(Gauss points)| {} (at {} Hz), refined at {} of {} frequencies: max |ΔA| {} (at {} Hz); |A| at 8, 31.5, 125 Hz: {}, {}, {}",
            p.key,
            fp.length_m,
            fp.width_m,
            sig(e, 2),
            sig(f_e, 3),
            refined.computed,
            every.f_hz.len(),
            sig(r, 2),
            sig(f_r, 3),
            sig(every.at(8.0).norm(), 3),
            sig(every.at(31.5).norm(), 3),
            sig(every.at(125.0).norm(), 3)
        ));
    }
    o_details.extend(solved_details);
    let (near_e, far_e) = (far[0], far[far.len() - 1]);
    let mut o = Outcome::new(
        format!("max |A − sinc| at 10–80 Hz: {} at 30 m → {} at 120 m; closed form against points {}; refinement {}; solved with the transfer functions {}", sig(near_e, 2), sig(far_e, 2), sig(worst_conv, 2), sig(worst_refine, 2), sig(worst_solved, 2)),
        far.iter().all(|&e| e < 0.11) && worst_conv < 5e-6 && worst_refine < 3e-3 && worst_solved <= 1e-14,
    );
    for d in o_details {
        o = o.detail(d);
    }
    Ok(o.detail("A = mean of the crossing-rail transfer H(x, y) over the footprint per H at the receiver: across the track in closed form (the strip kernel of the mean over the width), along it in closed form (the mean of the β nodes' Filon cosine weights over the length); its check: Gauss–Legendre in x with four times the points the phase the slowest wave turns along the near edge asks for"))
}

fn fmt_c(z: num_complex::Complex64) -> String {
    format!("{} {} {}i", sig(z.re, 3), if z.im < 0.0 { "−" } else { "+" }, sig(z.im.abs(), 3))
}

/// E DIN 45672-3 Table C.1 (printed page 34): f_Tn [Hz], L_v,E, ΔL_v,BB, ΔL_v,DF, printed L_v [dB re 5·10⁻⁸ m/s].
const TABLE_C1: [(f64, f64, f64, f64, f64); 19] = [
    (4.0, 26.0, 0.9, 1.9, 28.9),
    (5.0, 27.0, 0.9, 2.3, 30.2),
    (6.3, 37.0, 0.9, 3.1, 41.0),
    (8.0, 54.0, 1.1, 3.5, 58.6),
    (10.0, 56.0, 1.1, 5.0, 62.1),
    (12.5, 57.0, 1.2, 6.9, 65.1),
    (16.0, 56.0, 1.3, 11.5, 68.8),
    (20.0, 57.0, 1.3, 17.3, 75.6),
    (25.0, 58.0, 1.4, 10.0, 69.4),
    (31.5, 58.0, 1.6, 5.4, 65.0),
    (40.0, 52.0, 1.7, 1.9, 55.7),
    (50.0, 52.0, 2.0, 1.5, 55.5),
    (63.0, 60.0, 2.2, -0.8, 61.4),
    (80.0, 58.0, 2.6, -2.3, 58.3),
    (100.0, 49.0, 3.0, -3.8, 48.1),
    (125.0, 45.0, 3.5, -5.4, 43.1),
    (160.0, 45.0, 3.1, -6.5, 41.6),
    (200.0, 33.0, 2.8, -8.1, 27.7),
    (250.0, 28.0, 2.4, -9.6, 20.8),
];

fn annex_c(_: &Context) -> Result<Outcome, String> {
    use crossvib::assessment::{kb_ftr, DAY_S, NIGHT_S};
    // Formula (1): the building's terms added to the emission, as the building step adds its steps.
    let nominal: Vec<f64> = TABLE_C1.iter().map(|r| r.0).collect();
    let levels: Vec<f64> = TABLE_C1.iter().map(|r| r.1 + r.2 + r.3).collect();
    let band_worst = TABLE_C1.iter().zip(&levels).map(|(r, l)| (l - r.4).abs()).fold(0.0, f64::max);
    // C.3 as printed: the unweighted sum of all 19 bands, then Formulas (9), (10), (12) on the rounded 78,1 dB.
    let printed: Vec<f64> = TABLE_C1.iter().map(|r| r.4).collect();
    let total = crossvib::signal::energy_sum_db(&printed);
    let c7_printed = din::clause_seven(&[63.0], &[(total * 10.0).round() / 10.0]);
    // Clause 7 itself: the 14 KB-weighted bands 4–80 Hz of the printed L_v.
    let c7 = din::clause_seven(&nominal, &printed);
    let (day, night) = (0.7 * kb_ftr(0.4, 200.0, DAY_S), 0.7 * kb_ftr(0.4, 20.0, NIGHT_S));
    let checks = [
        ("L_v per band", band_worst, 0.1 + 1e-9),
        ("19-band sum 78,1 dB", (total - 78.1).abs(), 0.05),
        ("KB_FTm 0,4 (printed chain)", (c7_printed.kb_ftm - 0.4018).abs(), 1e-4),
        ("KB_Fmax 0,6", (c7_printed.kb_fmax - 0.6).abs(), 0.005),
        ("peak 1,81 mm/s", (c7_printed.peak_velocity_mm_per_s - 1.81).abs(), 0.005),
        ("Clause 7 sum 77,73 dB", (c7.kb_sum_level_db - 77.73).abs(), 0.02),
        ("Clause 7 KB_FTm 0,385", (c7.kb_ftm - 0.385).abs(), 0.002),
        ("Clause 7 peak 1,73 mm/s", (c7.peak_velocity_mm_per_s - 1.73).abs(), 0.01),
        ("Formula (11) day 0,090", (day - 0.090).abs(), 5e-4),
        ("Formula (11) night 0,040", (night - 0.040).abs(), 5e-4),
    ];
    let pass = checks.iter().all(|(_, e, tol)| *e <= *tol);
    let mut o = Outcome::new(
        format!(
            "19-band sum {} dB → KB_FTm {}, KB_Fmax {}, peak {} mm/s; Clause 7 (4–80 Hz, KB-weighted) {} dB → {}, {} mm/s; KB_FTr day {}, night {}",
            sig(total, 4),
            sig(c7_printed.kb_ftm, 3),
            sig(c7_printed.kb_fmax, 2),
            sig(c7_printed.peak_velocity_mm_per_s, 3),
            sig(c7.kb_sum_level_db, 4),
            sig(c7.kb_ftm, 3),
            sig(c7.peak_velocity_mm_per_s, 3),
            sig(day, 2),
            sig(night, 2)
        ),
        pass,
    );
    for (what, e, tol) in checks {
        o = o.detail(format!("{what}: |Δ| {} (tolerance {})", sig(e, 2), sig(tol, 2)));
    }
    Ok(o.detail("Table C.1 prints ΔL_v,BB and ΔL_v,DF as inputs (no table lookup of Annex A is exercised by the example); the printed chain sums all 19 bands unweighted, Clause 7.1 weights the 14 bands 4–80 Hz (crossvib's clause_seven); Formula (11) with crossvib's KB_FTr (assessment::kb_ftr, 30 s cycles) times α = 0,7"))
}
