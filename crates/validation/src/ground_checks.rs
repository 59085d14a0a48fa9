//! Checks of stage 3: the layered-soil Green's function against Boussinesq, stacked identical
//! layers, the Rayleigh pole and disba's dispersion, point-load responses against the far-field law
//! and pyprop8, the track on rigid ground against the beam closed form, seed Fig. 3a, and the
//! convergence of the wavenumber–frequency integration.

use super::{dots, figure, line, reference_line, sig, signed, Check, Context, Needs, Outcome, Stage};
use crate::ground::grid::{trapezoid_weights, NodeSpec};
use crate::ground::layered::{LayeredSoil, Material};
use crate::ground::probes::{dip_roughness, point_load_displacement, HankelSettings};
use crate::ground::track::TrackModel as GroundTrack;
use crate::ground::transfer::{moving_receptances, FrequencySolution, TransferSetup};
use crate::ground::{energy::LogGrid, ground_response, DynamicInput, GroundCache, GroundOutput};
use crate::plots::{Axis, LineKind, Scale};
use crate::scenario::{ContinuousTrack, Scenario, SoilLayer};
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "rayleigh-equation",
        stage: Stage::Ground,
        title: "Rayleigh-wave speed of a homogeneous halfspace",
        reference: "root of the Rayleigh equation: c_R/c_S = 0.919402 for ν = 0.25 (physics-reference §13); Viktorov's approximation (0.87 + 1.12 ν)/(1 + ν) for ν = 0 … 0.45",
        tolerance: "ν = 0.25 within 1e-6; the approximation within 0.5 %",
        needs: Needs::Nothing,
        run: rayleigh,
    },
    Check {
        id: "boussinesq-static-limit",
        stage: Stage::Ground,
        title: "Static surface compliance of a halfspace is Boussinesq's",
        reference: "G_zz(k, 0) = (1 − ν)/(G k), the transform of Boussinesq's surface displacement (physics-reference §4.5)",
        tolerance: "static formula within 1e-12 at k = 1e-3 … 1e3 rad/m; the dynamic formula at ω = 1e-4 k C_s within 1e-6",
        needs: Needs::Nothing,
        run: boussinesq,
    },
    Check {
        id: "stacked-identical-layers",
        stage: Stage::Ground,
        title: "Identical stacked layers reproduce the halfspace",
        reference: "a 1 m + 3 m stack of the halfspace's own material over it (physics-reference §4.5: 12 digits at 30 Hz with η = 0.1)",
        tolerance: "|ΔG_zz|/|G_zz| < 1e-9 for k = 0 … 5e4 rad/m at 30 Hz, and near the wave numbers at 0.5, 5, 100, 400 Hz",
        needs: Needs::Nothing,
        run: stacked,
    },
    Check {
        id: "soil-column-limits",
        stage: Stage::Ground,
        title: "k → 0: plane-wave limits of the layered soil",
        reference: "k = 0: a halfspace is the P-wave dashpot 1/(iωρC_p); a 5 m layer on rigid rock resonates at C_p/(4h) and is statically h/(λ + 2G); small k joins k = 0 continuously",
        tolerance: "dashpot 1e-14; static column 1e-5; resonance 10× above 0.7 and 1.3 of it; G_zz(1e-6 ω/C_p) within 1e-6 of G_zz(0)",
        needs: Needs::Nothing,
        run: column,
    },
    Check {
        id: "rayleigh-pole",
        stage: Stage::Ground,
        title: "The surface compliance peaks at the Rayleigh wave number",
        reference: "Rayleigh equation for C_p = 1350, C_s = 660 m/s (η = 0.001), see `rayleigh-equation`",
        tolerance: "pole speed ω/k within 0.5 % of c_R at 2, 20, 200 Hz",
        needs: Needs::Nothing,
        run: rayleigh_pole,
    },
    Check {
        id: "seed-soil-dispersion",
        stage: Stage::Ground,
        title: "Rayleigh-wave dispersion of the seed soil against disba",
        reference: "disba 0.6 phase velocities (an independent code) of the seed soil: 1 m of C_s 190, C_p 420 m/s over C_s 660, C_p 1350 m/s, modes 0 and 1",
        tolerance: "pole speeds within 0.5 % at nine (mode, frequency) pairs, 5–250 Hz",
        needs: Needs::Nothing,
        run: dispersion,
    },
    Check {
        id: "point-load-far-field",
        stage: Stage::Ground,
        title: "Point-load response: r^−1/2 decay at the Rayleigh speed, and pyprop8",
        reference: "far field of a surface point load on a halfspace: |u| ∝ r^−1/2 e^{−η k_R r/2}, phase speed c_R; pyprop8 1.x (independent propagator-matrix code) at 100, 150, 200 m, 30 Hz",
        tolerance: "decay exponent −0.5 ± 0.02 and phase speed within 0.5 % over 800–1200 m (η = 0.01); pyprop8 within 1 % and 0.01 rad",
        needs: Needs::Nothing,
        run: point_load,
    },
    Check {
        id: "rigid-ground-beam",
        stage: Stage::Ground,
        title: "Track on rigid ground: the beam on its foundation",
        reference: "closed form of (1/2π)∫ dβ/(EIβ⁴ + z) by residues, heave and roll foundations of pads, sleepers and ballast (Table 1 MOTIV column)",
        tolerance: "both rail receptances within 1 % at 1, 10, 31.5, 80, 160, 250 Hz",
        needs: Needs::Nothing,
        run: rigid_beam,
    },
    Check {
        id: "seed-fig3a-receptance",
        stage: Stage::Ground,
        title: "Seed Fig. 3a: track-on-ground rail receptance vs the stage-1 track",
        reference: "seed §4.2: the MOTIV receptance \"is similar to the one from VI-Rail up to 50 Hz\"",
        tolerance: "within 3 dB in every band up to 50 Hz (issue 14); regression guard: 4 dB up to 31.5 Hz, 6 dB up to 50 Hz",
        needs: Needs::Nothing,
        run: fig3a,
    },
    Check {
        id: "seed-fig3a-real-rail",
        stage: Stage::Ground,
        title: "Seed Fig. 3a with a real rail: within 3 dB up to 50 Hz",
        reference: "seed §4.2 (\"similar to the one from VI-Rail up to 50 Hz\"), with the ground model's rail EI of a 60E1 rail (6.4 MN m², preset `real-rail`) instead of Table 1's 1.5 MN m²",
        tolerance: "|R_R,11| of the track on the ground within 3 dB of the stage-1 track in every band 1–50 Hz",
        needs: Needs::Nothing,
        run: fig3a_real_rail,
    },
    Check {
        id: "quasi-static-kernels",
        stage: Stage::Ground,
        title: "Quasi-static moving load: the evanescent kernel against the general quadrature",
        reference: "the general wavenumber quadrature, where it resolves the evanescent field (1–2 Hz, 80 and 160 km/h)",
        tolerance: "difference within 3 × the general rule's error estimate + 1e-4; the evanescent kernel's own noise < 1e-6 of its value",
        needs: Needs::Nothing,
        run: quasi_static,
    },
    Check {
        id: "moving-load-receptance",
        stage: Stage::Ground,
        title: "Moving-load track receptance: interpolated vs brute force",
        reference: "(1/2π)∫ ũ_r(β, Ω − βc) dβ with the ground solved at every Ω − βc (160 km/h)",
        tolerance: "within 0.15 dB and 0.02 rad at 20, 50, 63 Hz; c → 0 gives the stationary receptance within 0.2 %; the moving-load correction itself > 0.5 dB",
        needs: Needs::Nothing,
        run: moving,
    },
    Check {
        id: "moving-load-winkler",
        stage: Stage::Ground,
        title: "Constant load moving on a beam on a Winkler foundation (Frýba)",
        reference: "Frýba, Vibration of solids and structures under moving loads (1972), §2: the steady deflection (1/2π)∫ e^{iβΔ} dβ / (EIβ⁴ − m(Ω − βc)² + k + i(Ω − βc)c) by residues at the roots of the quartic; the track model with rigid sleepers and ballast on rigid ground is that beam (k = the pad stiffness)",
        tolerance: "rail deflection per unit load within 0.3 % of the deflection under the load, at Δ = 0, ±0.25, ±0.5, ±1 m (+: ahead of the load), for c/c_cr = 0.5 and 0.9 undamped and 0.9 with 10 % damping; the damped deflection's peak behind the load; the other rail < 1e-10 of the same rail's",
        needs: Needs::Nothing,
        run: moving_winkler,
    },
    Check {
        id: "ground-convergence",
        stage: Stage::Ground,
        title: "Band levels converge in the wavenumber and frequency sampling",
        reference: "the default ground numerics against half wavenumber steps, double truncations, double frequencies per band (a synthetic 1 mm dip as input)",
        tolerance: "band levels above 20 dB move < 0.2 dB (total, and the quasi-static part where resolved)",
        needs: Needs::Nothing,
        run: convergence,
    },
    Check {
        id: "reference-ground-levels",
        stage: Stage::Ground,
        title: "Ground vibration of the reference case at 16 m",
        reference: "order of magnitude, physics-reference §9.3 [K/C]: peak near the P2/track resonance (50–80 Hz), 60–100 dB re 1e-9 m/s",
        tolerance: "the highest band in 50–80 Hz, its level in 60–100 dB",
        needs: Needs::Nothing,
        run: reference_levels,
    },
];

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

fn rel(a: C, b: C) -> f64 {
    (a - b).norm() / b.norm()
}

fn stiff() -> Material {
    Material::new(1350.0, 660.0, 2000.0, 0.1)
}

fn seed_soil(eta: f64) -> LayeredSoil {
    LayeredSoil { layers: vec![(1.0, Material::new(420.0, 190.0, 1800.0, eta))], halfspace: Some(Material::new(1350.0, 660.0, 2000.0, eta)) }
}

fn boussinesq(_: &Context) -> Result<Outcome, String> {
    let m = Material::new(1350.0, 660.0, 2000.0, 0.0);
    let nu = SoilLayer::seed_halfspace().poisson_ratio();
    let g = 2000.0 * 660.0f64.powi(2);
    let soil = LayeredSoil::halfspace(m);
    let (mut e_static, mut e_dyn) = (0.0f64, 0.0f64);
    for k in [1e-3, 0.1, 1.0, 30.0, 1e3] {
        let want = C::new((1.0 - nu) / (g * k), 0.0);
        e_static = e_static.max(rel(soil.gzz(k, 0.0).ok_or("singular")?, want));
        e_dyn = e_dyn.max(rel(soil.gzz(k, 1e-4 * k * 660.0).ok_or("singular")?, want));
    }
    Ok(Outcome::new(format!("static {}, dynamic limit {}", sig(e_static, 2), sig(e_dyn, 2)), e_static < 1e-12 && e_dyn < 1e-6))
}

fn stacked(_: &Context) -> Result<Outcome, String> {
    let m = stiff();
    let hs = LayeredSoil::halfspace(m);
    let st = LayeredSoil { layers: vec![(1.0, m), (3.0, m)], halfspace: Some(m) };
    let omega = 2.0 * PI * 30.0;
    let mut worst = 0.0f64;
    for k in [0.0, 1e-4, 0.05, 0.2, 0.28, 0.3, 0.32, 0.5, 1.0, 5.0, 50.0, 500.0, 5e4] {
        worst = worst.max(rel(st.gzz(k, omega).ok_or("singular")?, hs.gzz(k, omega).ok_or("singular")?));
    }
    for f in [0.5, 5.0, 100.0, 400.0] {
        let omega = 2.0 * PI * f;
        for k in [0.3 * omega / 660.0, omega / 620.0, 3.0 * omega / 660.0] {
            worst = worst.max(rel(st.gzz(k, omega).ok_or("singular")?, hs.gzz(k, omega).ok_or("singular")?));
        }
    }
    // Figure: G_zz(k) at 30 Hz of the halfspace, the stack and the seed soil, with Boussinesq.
    let ks: Vec<f64> = (0..=240).map(|i| 10f64.powf(-2.0 + 4.0 * i as f64 / 240.0)).collect();
    let curve = |s: &LayeredSoil| -> Vec<(f64, f64)> { ks.iter().filter_map(|&k| s.gzz(k, omega).map(|g| (k, g.norm()))).collect() };
    let stacked_pts: Vec<(f64, f64)> = curve(&st).into_iter().step_by(12).collect();
    let nu = SoilLayer::seed_halfspace().poisson_ratio();
    let b: Vec<(f64, f64)> = ks.iter().filter(|k| **k > 1.0).map(|&k| (k, (1.0 - nu) / (2000.0 * 660.0f64.powi(2) * k))).collect();
    let fig = figure(
        "Surface compliance |G_zz(k)| at 30 Hz (Green's function in the wavenumber domain)",
        Axis::new("Wavenumber k [rad/m]", "k_rad_per_m", Scale::Log, (0.01, 100.0)),
        Axis::new("|G_zz| [m³/N]", "gzz_m3_per_N", Scale::Log, (1e-12, 1e-6)),
        vec![
            line(0, "halfspace (C_s 660 m/s, η 0.1)", LineKind::Solid, curve(&hs)),
            dots(1, "1 m + 3 m of the same material over it", &stacked_pts),
            line(2, "seed soil (1 m of C_s 190 m/s over it)", LineKind::Dashed, curve(&seed_soil(0.1))),
            reference_line("Boussinesq (1 − ν)/(G k)", LineKind::Dotted, b),
        ],
        &["halfspace", "stacked", "seed soil"],
    );
    Ok(Outcome::new(format!("max relative difference {}", sig(worst, 2)), worst < 1e-9).figure(fig))
}

fn column(_: &Context) -> Result<Outcome, String> {
    let soil = seed_soil(0.1);
    let mut cont = 0.0f64;
    let mut cont2 = 0.0f64;
    for f in [1.0, 30.0, 250.0] {
        let omega = 2.0 * PI * f;
        let g0 = soil.gzz(0.0, omega).ok_or("singular")?;
        cont = cont.max(rel(soil.gzz(1e-6 * omega / 1350.0, omega).ok_or("singular")?, g0));
        cont2 = cont2.max(rel(soil.gzz(1e-3 * omega / 1350.0, omega).ok_or("singular")?, g0));
    }
    let m = stiff();
    let omega = 10.0;
    let dash = rel(LayeredSoil::halfspace(m).gzz(0.0, omega).ok_or("singular")?, C::new(1.0, 0.0) / (C::new(0.0, omega) * m.rho * m.cp));
    let rock = Material::new(400.0, 200.0, 1800.0, 0.02);
    let col = LayeredSoil { layers: vec![(5.0, rock)], halfspace: None };
    let f_res = 400.0 / 20.0;
    let peak = |f: f64| col.gzz(0.0, 2.0 * PI * f).map(|g| g.norm()).unwrap_or(f64::NAN);
    let resonance = peak(f_res) > 10.0 * peak(0.7 * f_res) && peak(f_res) > 10.0 * peak(1.3 * f_res);
    let stat = rel(col.gzz(1e-7, 0.0).ok_or("singular")?, C::new(5.0, 0.0) / (rock.cp * rock.cp * rock.rho));
    let pass = cont < 1e-6 && cont2 < 1e-4 && dash < 1e-14 && resonance && stat < 1e-5;
    Ok(Outcome::new(format!("dashpot {}; static column {}; k → 0 {}; resonance at C_p/4h {}", sig(dash, 2), sig(stat, 2), sig(cont, 2), if resonance { "found" } else { "not found" }), pass))
}

/// Wavenumber of the largest |G_zz| in [k0 (1 − w), k0 (1 + w)], refined by golden section.
fn peak_near(soil: &LayeredSoil, omega: f64, k0: f64, w: f64) -> Result<f64, String> {
    let n = 4000;
    let g = |k: f64| soil.gzz(k, omega).map(|g| g.norm()).unwrap_or(f64::NAN);
    let ks: Vec<f64> = (0..=n).map(|i| k0 * (1.0 - w + 2.0 * w * i as f64 / n as f64)).collect();
    let i = (0..=n).max_by(|&a, &b| g(ks[a]).total_cmp(&g(ks[b]))).ok_or("no peak")?;
    if i == 0 || i == n {
        return Err(format!("the peak near k = {k0} is at the edge of the search window"));
    }
    let (mut a, mut b) = (ks[i - 1], ks[i + 1]);
    let r = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..80 {
        let c = b - r * (b - a);
        let d = a + r * (b - a);
        if g(c) > g(d) {
            b = d;
        } else {
            a = c;
        }
    }
    Ok(0.5 * (a + b))
}

fn rayleigh_speed(cp: f64, cs: f64) -> f64 {
    SoilLayer { dilatational_wave_speed: cp, shear_wave_speed: cs, ..SoilLayer::default() }.rayleigh_wave_speed()
}

fn rayleigh_pole(_: &Context) -> Result<Outcome, String> {
    let (cp, cs) = (1350.0, 660.0);
    let cr = rayleigh_speed(cp, cs);
    let soil = LayeredSoil::halfspace(Material::new(cp, cs, 2000.0, 1e-3));
    let mut worst = 0.0f64;
    for f in [2.0, 20.0, 200.0] {
        let omega = 2.0 * PI * f;
        let k = peak_near(&soil, omega, omega / cr, 0.05)?;
        worst = worst.max((omega / k / cr - 1.0).abs());
    }
    Ok(Outcome::new(format!("c_R = {} m/s; pole speeds within {} %", sig(cr, 5), sig(100.0 * worst, 2)), worst < 0.005))
}

fn dispersion(_: &Context) -> Result<Outcome, String> {
    // Generated once with disba 0.6 (PhaseDispersion, Rayleigh):
    //   PhaseDispersion(*np.array([[0.001,.42,.19,1.8],[10,1.35,.66,2.]]).T)(np.sort(1/f), mode=m)
    let reference = [(0, 5.0, 611.4804), (0, 20.0, 594.4440), (0, 40.0, 558.7851), (0, 60.0, 476.1133), (0, 80.0, 381.8369), (0, 100.0, 220.7788), (0, 250.0, 178.5925), (1, 100.0, 395.9391), (1, 250.0, 243.9634)];
    let soil = seed_soil(1e-3);
    let mut worst = 0.0f64;
    let mut ours = Vec::new();
    for (_, f, c_ref) in reference {
        let omega = 2.0 * PI * f;
        let k = peak_near(&soil, omega, omega / c_ref, 0.03)?;
        let c = omega / k;
        worst = worst.max((c / c_ref - 1.0).abs());
        ours.push((f, c));
    }
    let mode = |m: i32| -> Vec<(f64, f64)> { reference.iter().filter(|r| r.0 == m).map(|r| (r.1, r.2)).collect() };
    let fig = figure(
        "Rayleigh-wave phase velocity of the seed soil: crossvib's poles of G_zz vs disba",
        Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (4.0, 300.0)),
        Axis::new("Phase velocity [m/s]", "c_m_per_s", Scale::Linear, (150.0, 650.0)),
        vec![line(0, "disba, mode 0", LineKind::Solid, mode(0)), line(0, "disba, mode 1", LineKind::Dashed, mode(1)), dots(1, "crossvib (pole of |G_zz|)", &ours)],
        &["disba", "crossvib"],
    );
    Ok(Outcome::new(format!("max deviation {} %", sig(100.0 * worst, 2)), worst < 0.005).figure(fig))
}

fn point_load(_: &Context) -> Result<Outcome, String> {
    let (cp, cs, eta) = (1350.0, 660.0, 0.01);
    let soil = LayeredSoil::halfspace(Material::new(cp, cs, 2000.0, eta));
    let f = 30.0;
    let omega = 2.0 * PI * f;
    let cr = rayleigh_speed(cp, cs);
    let kr = omega / cr;
    let rs: Vec<f64> = (0..=50).map(|i| 800.0 + 8.0 * i as f64).collect();
    let u = point_load_displacement(&soil, f, &rs, HankelSettings::default()).map_err(err)?;
    let xs: Vec<f64> = rs.iter().map(|r| r.ln()).collect();
    let ys: Vec<f64> = u.iter().zip(&rs).map(|(u, r)| (u.norm() * (0.5 * eta * kr * r).exp()).ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let slope = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum::<f64>() / xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>();
    // Phase: unwrap along r; e^{+iωt} makes an outgoing wave e^{−ikr}.
    let mut ph = vec![u[0].arg()];
    for w in u.windows(2) {
        let d = (w[1].arg() - w[0].arg() + PI).rem_euclid(2.0 * PI) - PI;
        ph.push(ph[ph.len() - 1] + d);
    }
    let k_phase = -(ph[ph.len() - 1] - ph[0]) / (rs[rs.len() - 1] - rs[0]);
    let c = omega / k_phase;
    // pyprop8 1.x, generated once (km and e^{−iωt}: its vertical output is 1e12 × conj(u_z [m/N])):
    //   m = LayeredStructureModel([(np.inf, 1.35, 0.66, 2.0)]); m.sigma *= 1 - 0.01j; m.mu *= 1 - 0.01j
    //   compute_spectra(m, PointSource(0, 0, 1e-6, zeros((3, 3)), [[0], [0], [1]], 0),
    //                   ListOfReceivers(r/1000, 0*r, depth=0), [2π·30],
    //                   stencil_kwargs={"kmin": 0, "kmax": 12000, "nk": 240000})[:, 2]
    let pr = [100.0, 150.0, 200.0];
    let reference = [(3.283_327_53e-12, -0.050_363_6), (2.461_778_64e-12, 2.686_141_96), (2.027_632_85e-12, -0.864_678_54)];
    let up = point_load_displacement(&soil, f, &pr, HankelSettings::default()).map_err(err)?;
    let (mut e_mag, mut e_ph) = (0.0f64, 0.0f64);
    for (z, (mag, phase)) in up.iter().zip(reference) {
        let z = z.conj();
        e_mag = e_mag.max((z.norm() / mag - 1.0).abs());
        e_ph = e_ph.max(((z.arg() - phase + PI).rem_euclid(2.0 * PI) - PI).abs());
    }
    let pass = (slope + 0.5).abs() < 0.02 && (c / cr - 1.0).abs() < 0.005 && e_mag < 0.01 && e_ph < 0.01;
    // Figure: |u(r)| from 20 to 1200 m, the far-field law through the last point, and pyprop8.
    let rf: Vec<f64> = (0..=60).map(|i| 20.0 * 60f64.powf(i as f64 / 60.0)).collect();
    let uf = point_load_displacement(&soil, f, &rf, HankelSettings::default()).map_err(err)?;
    let (r_end, u_end) = (rs[rs.len() - 1], u[u.len() - 1].norm());
    let far: Vec<(f64, f64)> = rf.iter().filter(|r| **r >= 50.0).map(|&r| (r, u_end * (r_end / r).sqrt() * (-0.5 * eta * kr * (r - r_end)).exp())).collect();
    let fig = figure(
        "Surface displacement of a 1 N vertical point load at 30 Hz on a halfspace (η = 0.01)",
        Axis::new("Distance r [m]", "r_m", Scale::Log, (20.0, 1200.0)),
        Axis::new("|u_z| [m/N]", "u_m_per_N", Scale::Log, (1e-14, 1e-10)),
        vec![
            line(0, "crossvib (Hankel transform of G_zz)", LineKind::Solid, uf.iter().zip(&rf).map(|(u, r)| (*r, u.norm())).collect()),
            reference_line("far field ∝ r^−1/2 e^{−η k_R r/2}", LineKind::Dotted, far),
            dots(1, "pyprop8", &pr.iter().zip(reference).map(|(r, (m, _))| (*r, m)).collect::<Vec<_>>()),
        ],
        &["crossvib", "pyprop8"],
    );
    Ok(Outcome::new(format!("decay exponent {}; phase speed {} %; pyprop8 {} %, {} rad", sig(slope, 3), signed(100.0 * (c / cr - 1.0), 2), sig(100.0 * e_mag, 2), sig(e_ph, 2)), pass).figure(fig))
}

fn setup(rigid: bool) -> Result<TransferSetup, String> {
    setup_for(&Scenario::default(), rigid)
}

fn setup_for(s: &Scenario, rigid: bool) -> Result<TransferSetup, String> {
    Ok(TransferSetup {
        soil: LayeredSoil::from_scenario(&s.soil, s.soil_base).map_err(err)?,
        track: GroundTrack::from_scenario(&s.track.motiv),
        coupling: s.track.motiv.ground_coupling,
        distance: s.receiver.distance,
        numerics: s.numerics.ground.clone(),
        rigid_ground: rigid,
        band: None,
    })
}

/// Closed form of (1/2π)∫ dβ/(EIβ⁴ + z) by residues: −(i/4z) Σ_{Im β_m > 0} β_m, β_m⁴ = −z/EI.
fn beam_receptance(ei: f64, z: C) -> C {
    let r = (-z / ei).powf(0.25);
    let mut sum = C::default();
    for m in 0..4 {
        let root = r * C::new(0.0, std::f64::consts::FRAC_PI_2 * m as f64).exp();
        if root.im > 0.0 {
            sum += root;
        }
    }
    -C::new(0.0, 1.0) / (z * 4.0) * sum
}

/// (same rail, other rail) of the beam closed form on rigid ground at f [Hz].
fn beam_closed_form(m: &GroundTrack, f: f64) -> (C, C) {
    let c = ContinuousTrack::default();
    let omega = 2.0 * PI * f;
    let w2 = omega * omega;
    let kp = C::new(c.pad_stiffness, omega * c.pad_damping);
    let kb = C::new(c.ballast_stiffness, omega * c.ballast_damping);
    let l = c.rail_semi_spacing;
    // Per-rail foundations: pad in series with the sleeper (half of it per rail in heave).
    let ks = kp * (kb - m.sleeper_mass * w2) / (kp * 2.0 + kb - m.sleeper_mass * w2);
    let kbt = kb * (m.ballast_roll_k / m.ballast_k);
    let jr = C::new(m.sleeper_roll_inertia * w2, 0.0);
    let ka = kp * (kbt - jr) / (kp * (2.0 * l * l) + kbt - jr);
    let a_s = beam_receptance(m.ei, ks - m.rail_mass * w2);
    let a_a = beam_receptance(m.ei, ka - m.rail_mass * w2);
    ((a_s + a_a) / 2.0, (a_s - a_a) / 2.0)
}

fn rigid_beam(_: &Context) -> Result<Outcome, String> {
    let t = setup(true)?;
    let mut worst = 0.0f64;
    for f in [1.0, 10.0, 31.5, 80.0, 160.0, 250.0] {
        let (same, other) = t.solve(2.0 * PI * f).map_err(err)?.rail_receptance(0.0);
        let (ws, wo) = beam_closed_form(&t.track, f);
        worst = worst.max((same - ws).norm() / ws.norm()).max((other - wo).norm() / ws.norm());
    }
    let fs: Vec<f64> = (0..=40).map(|i| 10f64.powf(i as f64 * 2.4 / 40.0)).collect();
    let (mut a, mut b, mut ca, mut cb) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (i, &f) in fs.iter().enumerate() {
        let (s, o) = t.solve(2.0 * PI * f).map_err(err)?.rail_receptance(0.0);
        a.push((f, s.norm()));
        b.push((f, o.norm()));
        if i % 4 == 0 {
            let (ws, wo) = beam_closed_form(&t.track, f);
            ca.push((f, ws.norm()));
            cb.push((f, wo.norm()));
        }
    }
    let fig = figure(
        "Continuous track on rigid ground: rail receptances vs the beam closed form",
        Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (1.0, 250.0)),
        Axis::new("Receptance magnitude [m/N]", "receptance_m_per_N", Scale::Log, (1e-11, 1e-7)),
        vec![
            line(0, "same rail (wavenumber integral)", LineKind::Solid, a),
            line(0, "other rail (wavenumber integral)", LineKind::Dashed, b),
            dots(1, "closed form, same rail", &ca),
            dots(1, "closed form, other rail", &cb),
        ],
        &["crossvib", "closed form"],
    );
    Ok(Outcome::new(format!("max relative difference {}", sig(worst, 2)), worst < 0.01).figure(fig))
}

/// |R_R,11| of the track on the ground over that of the stage-1 track [dB], per band 1–50 Hz.
fn fig3a_differences(sc: &Scenario) -> Result<Vec<(crate::signal::Band, f64)>, String> {
    let t = setup_for(sc, false)?;
    let vi = crate::dynamics::track::TrackModel::new(&sc.track.vi_rail, sc.vehicle.contact_semi_spacing);
    crate::signal::third_octave_bands(1.0, 50.0)
        .into_iter()
        .map(|band| {
            let omega = 2.0 * PI * band.centre;
            let (motiv, _) = t.solve(omega).map_err(err)?.rail_receptance(0.0);
            let h = vi.model.receptance(&vi.rail_points(), omega).ok_or("singular track")?;
            Ok((band, 20.0 * (motiv.norm() / h[(0, 0)].norm()).log10()))
        })
        .collect()
}

/// The differences of [`fig3a_differences`] at 1, 8, 31.5 and 50 Hz, for a check's details.
fn fig3a_spot_values(diffs: &[(crate::signal::Band, f64)]) -> String {
    diffs
        .iter()
        .filter(|(b, _)| ["1", "8", "31.5", "50"].contains(&b.label().as_str()))
        .map(|(b, d)| format!("{} Hz {} dB", b.label(), signed(*d, 2)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// |R_R,11| [m/N] of the track on the ground of `t` at the frequencies `fs` [Hz].
fn ground_rail_curve(t: &TransferSetup, fs: &[f64]) -> Result<Vec<(f64, f64)>, String> {
    fs.iter().map(|&f| Ok((f, t.solve(2.0 * PI * f).map_err(err)?.rail_receptance(0.0).0.norm()))).collect()
}

/// |R_R,11| [m/N] of the stage-1 moving track of `sc` at the frequencies `fs` [Hz] (where it is not
/// singular).
fn stage1_rail_curve(sc: &Scenario, fs: &[f64]) -> Vec<(f64, f64)> {
    let vi = crate::dynamics::track::TrackModel::new(&sc.track.vi_rail, sc.vehicle.contact_semi_spacing);
    fs.iter().filter_map(|&f| vi.model.receptance(&vi.rail_points(), 2.0 * PI * f).map(|h| (f, h[(0, 0)].norm()))).collect()
}

/// The `real-rail` preset: Table 1 with a 60E1 rail's bending stiffness in the ground model.
fn real_rail() -> Result<Scenario, String> {
    crate::scenario::presets::find("real-rail").map(|p| p.scenario()).ok_or_else(|| "no preset real-rail".to_string())
}

fn fig3a_real_rail(_: &Context) -> Result<Outcome, String> {
    let sc = real_rail()?;
    let diffs = fig3a_differences(&sc)?;
    let worst = diffs.iter().map(|(_, d)| d.abs()).fold(0.0, f64::max);
    let table1 = fig3a_differences(&Scenario::default())?;
    let worst_table1 = table1.iter().map(|(_, d)| d.abs()).fold(0.0, f64::max);
    let fs: Vec<f64> = (0..=40).map(|i| 10f64.powf(i as f64 * 2.0 / 40.0)).collect();
    let (v, a, b) = (stage1_rail_curve(&sc, &fs), ground_rail_curve(&setup(false)?, &fs)?, ground_rail_curve(&setup_for(&sc, false)?, &fs)?);
    let fig = figure(
        "Seed Fig. 3a: the ground model's rail EI, Table 1 vs a real 60E1 rail",
        Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (1.0, 100.0)),
        Axis::new("|R_R,11| [m/N]", "receptance_m_per_N", Scale::Log, (1e-10, 1e-7)),
        vec![
            line(0, "stage 1 (VI-Rail column, lumped)", LineKind::Solid, v),
            line(1, "stage 3, Table 1 (EI 1.5 MN m²)", LineKind::Dashed, a),
            line(2, "stage 3, 60E1 rail (EI 6.4 MN m²)", LineKind::DashDot, b),
        ],
        &["VI-Rail-like", "MOTIV-like, Table 1", "MOTIV-like, real rail"],
    );
    Ok(Outcome::new(format!("max {} dB over 1–50 Hz (Table 1's EI: {} dB)", sig(worst, 2), sig(worst_table1, 2)), worst < 3.0)
        .figure(fig)
        .detail(format!("EI = {} MN m² per rail: {}", sig(sc.track.motiv.rail_bending_stiffness * 1e-6, 3), fig3a_spot_values(&diffs)))
        .detail(format!("Table 1's EI = 1.5 MN m²: {}", fig3a_spot_values(&table1)))
        .detail("only the ground model's rail bending stiffness changes; everything else is Table 1 and the seed soil"))
}

fn fig3a(_: &Context) -> Result<Outcome, String> {
    let sc = Scenario::default();
    let (mut pass, mut guard, mut worst_31, mut worst_50) = (true, true, 0.0f64, 0.0f64);
    let diffs = fig3a_differences(&sc)?;
    for (band, db) in &diffs {
        pass &= db.abs() < 3.0;
        guard &= db.abs() < if band.centre <= 32.0 { 4.0 } else { 6.0 };
        if band.centre <= 32.0 {
            worst_31 = worst_31.max(db.abs());
        } else {
            worst_50 = worst_50.max(db.abs());
        }
    }
    let fs: Vec<f64> = (0..=48).map(|i| 10f64.powf(i as f64 * 2.4 / 48.0)).collect();
    let (m, r, v) = (ground_rail_curve(&setup(false)?, &fs)?, ground_rail_curve(&setup(true)?, &fs)?, stage1_rail_curve(&sc, &fs));
    let fig = figure(
        "Seed Fig. 3a: rail receptance, stage-1 moving track vs the continuous track on the seed ground",
        Axis::new("Frequency f [Hz]", "f_Hz", Scale::Log, (1.0, 250.0)),
        Axis::new("|R_R,11| [m/N]", "receptance_m_per_N", Scale::Log, (1e-10, 1e-7)),
        vec![
            line(0, "stage 1 (VI-Rail column, lumped)", LineKind::Solid, v),
            line(1, "stage 3 on the seed ground (MOTIV column)", LineKind::Dashed, m),
            line(2, "stage 3 on rigid ground", LineKind::Dotted, r),
        ],
        &["VI-Rail-like", "MOTIV-like", "MOTIV-like, rigid ground"],
    );
    let mut o = Outcome::new(format!("≤ 31.5 Hz: {} dB; 40–50 Hz: {} dB", sig(worst_31, 2), sig(worst_50, 2)), pass)
        .detail(format!("ground model − stage-1 track: {}", fig3a_spot_values(&diffs)))
        .detail("not a modelling error: the two-rail track reduces exactly to Sheng's single-beam model and the soil compliance, strip coupling and receptance quadrature each agree with independent closed forms or brute force within 5e-4 (unit tests of src/ground). The gap comes from Table 1's inputs: on rigid ground the continuous track is only 0.5 dB softer than the lumped one; the seed soil adds 2.7 dB, because its static strip stiffness at the track's wavenumber (≈ 2.3 rad/m, ≈ 0.92 GN/m² per metre) is as stiff as the 0.98 GN/m² ballast in series with it; the track–ground resonance near 63 Hz lifts 31.5–50 Hz further")
        .detail("a rail bending stiffness of 6.4 MN m² per rail (a real 60E1 rail, 4.3 × the 1.5 MN m² printed in Table 1) would reproduce the seed's agreement (+0.2 dB at 1–10 Hz, +2.8 dB at 50 Hz); reading the ballast as per rail, wider strip averaging or denser soils do not. The Table 1 values stay the defaults");
    // Fig. 3a with each rail bending stiffness, computed: Table 1's and a 60E1 rail's (EN 13674-1:
    // I_y = 3038 cm⁴, E = 210 GPa: EI = 6.38 MN m² per rail).
    let real = real_rail()?;
    let with_real = fig3a_differences(&real)?;
    let worst_real = with_real.iter().map(|(_, d)| d.abs()).fold(0.0, f64::max);
    let why = format!(
        "The seed's Table 1 gives the ground model's rail EI = 1.5 MN m² per rail, where a 60E1 rail is about 6.4 MN m² (EN 13674-1: I_y = 3038 cm⁴, E = 210 GPa). \
         With Table 1's EI, Fig. 3a (ground model − stage-1 track) is {}: the soft beam concentrates the load on a soil whose static strip stiffness is as stiff as the ballast in series with it, and the track–ground resonance lifts 31.5–50 Hz. \
         With EI = {} MN m² it is {} (at most {} dB over 1–50 Hz, seed-fig3a-real-rail): the seed's \"similar up to 50 Hz\". Table 1's value stays the default",
        fig3a_spot_values(&diffs),
        sig(real.track.motiv.rail_bending_stiffness * 1e-6, 3),
        fig3a_spot_values(&with_real),
        sig(worst_real, 2)
    );
    o = o.figure(fig).not_met(guard, why);
    Ok(o)
}

fn quasi_static(_: &Context) -> Result<Outcome, String> {
    let t = setup(false)?;
    let (mut worst, mut noise) = (0.0f64, 0.0f64);
    let mut pass = true;
    for (f, c) in [(1.0, 22.22), (1.26, 22.22), (1.0, 44.44), (2.0, 44.44)] {
        let sol = t.solve(2.0 * PI * f).map_err(err)?;
        let q = sol.quasi_static(c);
        let g = sol.quasi_static_general(c).ok_or("no general quadrature")?;
        let e = (q.value - g.value).norm();
        pass &= e < 3.0 * g.noise + 1e-4 * q.value.norm() && q.noise < 1e-6 * q.value.norm();
        worst = worst.max(e / q.value.norm());
        noise = noise.max(q.noise / q.value.norm());
    }
    Ok(Outcome::new(format!("max relative difference {}; evanescent noise {}", sig(worst, 2), sig(noise, 2)), pass))
}

fn moving(_: &Context) -> Result<Outcome, String> {
    let t = setup(false)?;
    let grid = LogGrid::new(0.8, 320.0, 105);
    let sols: Vec<FrequencySolution> = grid.frequencies().iter().map(|f| t.solve(2.0 * PI * f)).collect::<Result<_, _>>().map_err(err)?;
    let nodes = NodeSpec { fine_start: 0.05, mid_end: 0.0, mid_ratio: 0.0, fine_end: 6.0, fine_ratio: 0.03, coarse_ratio: 0.06, max_step: f64::INFINITY, end: 200.0, low_intervals: 6 }.nodes();
    let (mut correction, mut e_db, mut e_arg, mut e_slow) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for f in [20.0, 50.0, 63.0] {
        let (k, _) = grid.locate(f);
        let sol = &sols[k];
        let (stat, _) = sol.rail_receptance(0.0);
        let (slow, _) = moving_receptances(&sols, k, 1e-3, &[0.0])[0];
        e_slow = e_slow.max((slow - stat).norm() / stat.norm());
        let c = 160.0 / 3.6;
        let mut x: Vec<f64> = nodes.iter().rev().map(|b| -b).collect();
        x.extend(nodes.iter().skip(1));
        let mut vals = Vec::with_capacity(x.len());
        for &b in &x {
            let w = sol.omega - b * c;
            let r = t.track_at(b, w.abs().max(1e-3)).map_err(err)?;
            let u = (r.alpha_s + r.alpha_a) / 2.0;
            vals.push(if w < 0.0 { u.conj() } else { u });
        }
        let w = trapezoid_weights(&x);
        let brute: C = vals.iter().zip(&w).map(|(v, w)| v * w).sum::<C>() / (2.0 * PI);
        let (interp, _) = moving_receptances(&sols, k, c, &[0.0])[0];
        e_db = e_db.max((20.0 * (interp.norm() / brute.norm()).log10()).abs());
        e_arg = e_arg.max((interp / brute).arg().abs());
        correction = correction.max((20.0 * (brute.norm() / stat.norm()).log10()).abs());
    }
    let pass = e_db < 0.15 && e_arg < 0.02 && e_slow < 2e-3 && correction > 0.5;
    Ok(Outcome::new(format!("interpolated vs brute force {} dB, {} rad; c → 0: {}; correction up to {} dB", sig(e_db, 2), sig(e_arg, 2), sig(e_slow, 2), sig(correction, 2)), pass))
}

/// The four roots of the monic quartic x⁴ + a[0]x³ + a[1]x² + a[2]x + a[3] (Durand–Kerner, then
/// Newton on the polynomial itself).
fn quartic_roots(a: [C; 4]) -> [C; 4] {
    let p = |x: C| (((x + a[0]) * x + a[1]) * x + a[2]) * x + a[3];
    let dp = |x: C| ((x * 4.0 + a[0] * 3.0) * x + a[1] * 2.0) * x + a[2];
    let scale = 1.0 + a.iter().map(|c| c.norm()).fold(0.0, f64::max);
    let mut z: [C; 4] = std::array::from_fn(|k| C::from_polar(scale, 0.4 + 1.3 * k as f64));
    for _ in 0..500 {
        let mut moved = 0.0f64;
        for i in 0..4 {
            let mut den = C::new(1.0, 0.0);
            for j in 0..4 {
                if j != i {
                    den *= z[i] - z[j];
                }
            }
            let step = p(z[i]) / den;
            z[i] -= step;
            moved = moved.max(step.norm() / z[i].norm().max(1e-300));
        }
        if moved < 1e-15 {
            break;
        }
    }
    for r in z.iter_mut() {
        for _ in 0..3 {
            let d = dp(*r);
            if d.norm() > 0.0 {
                *r -= p(*r) / d;
            }
        }
    }
    z
}

/// Frýba's steady deflection of an Euler–Bernoulli beam (EI [N m²], m [kg/m]) on a viscous Winkler
/// foundation (k [N/m²], c [N s/m²]) under a unit load of frequency Ω [rad/s] moving at `speed`
/// [m/s], at Δ [m] from the load (the same convention as `moving_receptances`) [m/N]:
/// (1/2π)∫ e^{iβΔ}/D(β) dβ, D = EIβ⁴ − m(Ω − βc)² + k + i(Ω − βc)c, closed in the half plane where
/// e^{iβΔ} decays.
fn winkler_moving_deflection(ei: f64, m: f64, k: f64, c: f64, omega: f64, speed: f64, delta: f64) -> C {
    let i = C::new(0.0, 1.0);
    // D(β)/EI = β⁴ + a1 β² + a2 β + a3.
    let a1 = C::new(-m * speed * speed / ei, 0.0);
    let a2 = (C::new(2.0 * m * omega * speed, 0.0) - i * (speed * c)) / ei;
    let a3 = (C::new(k - m * omega * omega, 0.0) + i * (omega * c)) / ei;
    let roots = quartic_roots([C::default(), a1, a2, a3]);
    let dd = |b: C| (b * b * b * 4.0 + a1 * b * 2.0 + a2) * ei;
    let upper = delta >= 0.0;
    let sum: C = roots.iter().filter(|r| (r.im > 0.0) == upper).map(|&r| (i * r * delta).exp() / dd(r)).sum();
    if upper {
        i * sum
    } else {
        -i * sum
    }
}

fn moving_winkler(_: &Context) -> Result<Outcome, String> {
    let mut t = setup(true)?;
    let d = ContinuousTrack::default();
    // The track model reduced to the beam on its pads: massless, rigid sleepers and ballast.
    t.track = GroundTrack {
        sleeper_mass: 0.0,
        sleeper_roll_inertia: 0.0,
        ballast_mass: 0.0,
        ballast_k: 1e20,
        ballast_c: 0.0,
        ballast_roll_k: 1e20,
        pad_c: 0.0,
        ..GroundTrack::from_scenario(&d)
    };
    let (ei, m, k) = (t.track.ei, t.track.rail_mass, t.track.pad_k);
    let c_cr = (4.0 * k * ei / (m * m)).powf(0.25);
    let lambda = (k / (4.0 * ei)).powf(0.25);
    // The load's own frequency in the moving frame: small, but kept exactly in the closed form.
    let omega = 2.0 * PI * 0.01;
    let offsets = [0.0, 0.25, -0.25, 0.5, -0.5, 1.0, -1.0];
    let shape: Vec<f64> = (0..=96).map(|j| -3.0 + 6.0 * j as f64 / 96.0).collect();
    let cases = [(0.5, 0.0), (0.9, 0.0), (0.9, 0.1)];
    let (mut worst, mut other_max, mut lag_ok) = (0.0f64, 0.0f64, true);
    let mut details = Vec::new();
    let mut curves = Vec::new();
    for (n, &(ratio, zeta)) in cases.iter().enumerate() {
        let mut track = t.track;
        track.pad_c = 2.0 * zeta * (k * m).sqrt();
        let setup = TransferSetup { track, ..t.clone() };
        let sol = setup.solve(omega).map_err(err)?;
        let speed = ratio * c_cr;
        let got = moving_receptances(std::slice::from_ref(&sol), 0, speed, &offsets);
        let exact: Vec<C> = offsets.iter().map(|&x| winkler_moving_deflection(ei, m, k, track.pad_c, omega, speed, x)).collect();
        let under = exact[0].norm();
        let e = got.iter().zip(&exact).map(|((s, _), w)| (s - w).norm() / under).fold(0.0, f64::max);
        worst = worst.max(e);
        other_max = other_max.max(got.iter().map(|(_, o)| o.norm() / under).fold(0.0, f64::max));
        // Closed form under the load for zero damping: (1/(8EIλ³))/√(1 − α²).
        details.push(format!(
            "c/c_cr = {ratio}, ζ = {zeta}: under the load {} mm per 100 kN (crossvib {}), at Δ = ±0.5 m {} / {} mm; largest difference {} of the deflection under the load",
            sig(exact[0].re * 1e8, 4),
            sig(got[0].0.re * 1e8, 4),
            sig(exact[3].re * 1e8, 3),
            sig(exact[4].re * 1e8, 3),
            sig(e, 2)
        ));
        let model = moving_receptances(std::slice::from_ref(&sol), 0, speed, &shape);
        if zeta > 0.0 {
            // Damping makes the beam lag: the deepest point is behind the load (Δ < 0).
            let peak = shape.iter().zip(&model).max_by(|a, b| a.1 .0.re.total_cmp(&b.1 .0.re)).map_or(0.0, |(x, _)| *x);
            lag_ok &= peak < 0.0;
            details.push(format!("c/c_cr = {ratio}, ζ = {zeta}: the deepest point lags {} m behind the load", sig(-peak, 2)));
        }
        curves.push(line(n, "crossvib (moving-load receptance)", LineKind::Solid, shape.iter().zip(&model).map(|(&x, (s, _))| (x, -s.re * 1e8)).collect()));
        let pts: Vec<(f64, f64)> = offsets.iter().zip(&exact).map(|(&x, w)| (x, -w.re * 1e8)).collect();
        curves.push(dots(n, "Frýba's closed form", &pts));
    }
    let static_under = 1.0 / (8.0 * ei * lambda.powi(3));
    let fig = figure(
        "Constant 100 kN moving load: the track on rigid ground vs Frýba's Winkler beam",
        Axis::new("Position relative to the load Δ [m] (+: ahead of the load)", "delta_m", Scale::Linear, (-3.0, 3.0)),
        Axis::new("Rail deflection per 100 kN [mm], down −", "deflection_mm_up_positive", Scale::Linear, (-0.8, 0.2)),
        curves,
        &["c/c_cr = 0.5, undamped", "c/c_cr = 0.9, undamped", "c/c_cr = 0.9, ζ = 0.1"],
    );
    // The other rail is not exactly zero: the 1e20 N/m² ballast leaves k/k_b ≈ 5e-12.
    let pass = worst < 3e-3 && other_max < 1e-10 && lag_ok;
    let mut out = Outcome::new(format!("max difference {} of the deflection under the load; other rail {}", sig(worst, 2), sig(other_max, 2)), pass)
        .detail(format!(
            "beam: EI = {} N m², m = {} kg/m, k = {} N/m² (Table 1 MOTIV rail and pad); c_cr = {} m/s, λ = {} 1/m; static deflection under the load 1/(8EIλ³) = {} mm per 100 kN",
            sig(ei, 3),
            sig(m, 3),
            sig(k, 3),
            sig(c_cr, 4),
            sig(lambda, 3),
            sig(static_under * 1e8, 4)
        ))
        .figure(fig);
    for d in details {
        out = out.detail(d);
    }
    Ok(out)
}

fn ground_run(s: &Scenario) -> Result<GroundOutput, String> {
    let r = dip_roughness(1e-3, 0.3, s.speed, 0.25, 315.0);
    let mut cache = GroundCache::default();
    Ok(ground_response(s, Some(DynamicInput { roughness: &r, contact_stiffness: 1.11e9, crossing_time_s: 0.0 }), &mut cache, || 0.0).map_err(err)?.output)
}

/// Per band above 20 dB: the largest change of the total and of the resolved quasi-static part [dB].
fn band_changes(a: &GroundOutput, b: &GroundOutput) -> Vec<(f64, f64)> {
    (0..a.band_hz.len())
        .filter_map(|i| {
            let mut d: Option<f64> = None;
            if a.total_db[i] > 20.0 {
                d = Some(b.total_db[i] - a.total_db[i]);
            }
            if !a.quasi_static_below_noise[i] && a.quasi_static_db[i] > 20.0 {
                let q = b.quasi_static_db[i] - a.quasi_static_db[i];
                d = Some(match d {
                    Some(t) if t.abs() >= q.abs() => t,
                    _ => q,
                });
            }
            d.map(|d| (a.band_hz[i], d))
        })
        .collect()
}

fn convergence(_: &Context) -> Result<Outcome, String> {
    let base = Scenario::default();
    let a = ground_run(&base)?;
    let mut fine = base.clone();
    let g = &mut fine.numerics.ground;
    g.wavenumber_step /= 2.0;
    g.coarse_wavenumber_step /= 2.0;
    g.track_wavenumber_step /= 2.0;
    let mut wide = base.clone();
    wide.numerics.ground.max_track_wavenumber *= 2.0;
    wide.numerics.ground.max_strip_wavenumber *= 2.0;
    let mut dense = base.clone();
    dense.numerics.ground.frequencies_per_band *= 2;
    let mut dense_r = base.clone();
    dense_r.numerics.ground.receiver_frequencies_per_band *= 2;
    let mut worst = 0.0f64;
    let mut curves = Vec::new();
    let mut parts = Vec::new();
    let kinds = [LineKind::Solid, LineKind::Dashed, LineKind::Dotted, LineKind::DashDot];
    for (i, (name, s)) in [("half wavenumber steps", fine), ("double truncation", wide), ("double frequencies per band", dense), ("double receiver frequencies per band", dense_r)].into_iter().enumerate() {
        let ch = band_changes(&a, &ground_run(&s)?);
        let w = ch.iter().map(|c| c.1.abs()).fold(0.0, f64::max);
        worst = worst.max(w);
        parts.push(format!("{name}: {} dB", sig(w, 2)));
        let mut c = line(i, name, kinds[i], ch);
        c.markers = true;
        curves.push(c);
    }
    for sgn in [1.0, -1.0] {
        curves.push(reference_line("tolerance", LineKind::Dotted, vec![(0.9, sgn * 0.2), (280.0, sgn * 0.2)]));
    }
    let mut y = Axis::new("Change of the band level [dB]", "change_dB", Scale::Linear, (-0.3, 0.3));
    y.fixed_range = Some((-0.3, 0.3));
    let fig = figure(
        "Convergence of stage 3: band levels at 16 m when the sampling is refined",
        Axis::new("One-third-octave band centre [Hz]", "band_Hz", Scale::Bands, (0.9, 280.0)),
        y,
        curves,
        &["half wavenumber steps", "double truncation", "double frequencies per band", "double receiver frequencies per band"],
    );
    Ok(Outcome::new(format!("largest change {} dB", sig(worst, 2)), worst < 0.2).detail(parts.join("; ")).figure(fig))
}

/// The app's ground chart for these presets, total levels only (the seed's Fig. 4b/d/f layout).
fn reference_levels(ctx: &Context) -> Result<Outcome, String> {
    let (r, g) = super::chain_checks::ground_of(ctx, "reference")?;
    let (i, top) = g.total_db.iter().enumerate().fold((0, f64::MIN), |a, (i, l)| if *l > a.1 { (i, *l) } else { a });
    let f = g.band_hz[i];
    let pass = (50.0..=80.0).contains(&f) && (60.0..=100.0).contains(&top);
    let style = crate::plots::PlotStyle { labels: vec!["reference case".into()], ..Default::default() };
    let mut fig = crate::plots::ground_figure(&[&r], &style);
    fig.title = "Ground vibration of the reference case at 16 m".into();
    let low: Vec<String> = g
        .band_hz
        .iter()
        .zip(&g.total_db)
        .filter(|(f, _)| (3.9..13.0).contains(*f))
        .map(|(f, l)| format!("{} Hz {}", crate::signal::Band::containing(*f).label(), sig(*l, 2)))
        .collect();
    Ok(Outcome::new(format!("highest band {} Hz at {} dB", crate::signal::Band::containing(f).label(), sig(top, 3)), pass)
        .detail(format!(
            "below 16 Hz the levels are far under §9.3's 60 dB ({} dB): at 80 km/h the quasi-static field is evanescent at 16 m, and the crossing's dynamic force carries little energy there (below about 6 Hz it also rests on flagged roughness bands). §9.3's range describes train passages in general (FTA curves), not one crossing impact",
            low.join(", ")
        ))
        .figure(fig))
}

fn rayleigh(_: &Context) -> Result<Outcome, String> {
    let layer = |nu: f64| {
        let cs = 100.0;
        let cp = cs * ((2.0 - 2.0 * nu) / (1.0 - 2.0 * nu)).sqrt();
        SoilLayer { dilatational_wave_speed: cp, shear_wave_speed: cs, ..SoilLayer::default() }
    };
    let quarter = layer(0.25).rayleigh_wave_speed() / 100.0;
    let e = (quarter - 0.919402).abs();
    let mut worst = 0.0f64;
    let (mut exact, mut approx) = (Vec::new(), Vec::new());
    for i in 0..=9 {
        let nu = 0.05 * i as f64;
        let r = layer(nu).rayleigh_wave_speed() / 100.0;
        let v = (0.87 + 1.12 * nu) / (1.0 + nu);
        worst = worst.max((r / v - 1.0).abs());
        exact.push((nu, r));
        approx.push((nu, v));
    }
    let seed: Vec<String> = crate::scenario::Scenario::default().soil.iter().map(|l| format!("{} m/s", sig(l.rayleigh_wave_speed(), 3))).collect();
    let fig = figure(
        "Rayleigh-wave speed over shear-wave speed against Poisson's ratio",
        Axis::new("Poisson's ratio ν", "nu", Scale::Linear, (0.0, 0.45)),
        Axis::new("c_R / c_S", "cr_over_cs", Scale::Linear, (0.85, 0.96)),
        vec![line(0, "Rayleigh equation (crossvib)", LineKind::Solid, exact), dots(1, "Viktorov's approximation", &approx), dots(2, "0.919402 at ν = 0.25", &[(0.25, 0.919402)])],
        &["crossvib", "approximation", "reference"],
    );
    Ok(Outcome::new(format!("c_R/c_S = {} at ν = 0.25 (|Δ| = {}); approximation within {} %", sig(quarter, 7), sig(e, 2), sig(100.0 * worst, 2)), e < 1e-6 && worst < 0.005)
        .detail(format!("seed soil, layer by layer: c_R = {}", seed.join(", ")))
        .figure(fig))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The residue formula itself: at rest it is Hetényi's static beam, w = e^{−λ|x|}(cos λx + sin λ|x|)/(8EIλ³);
    /// moving undamped, the deflection under the load grows as 1/√(1 − α²) (Frýba).
    #[test]
    fn the_winkler_closed_form_reduces_to_hetenyi_and_frybas_amplification() {
        let (ei, m, k): (f64, f64, f64) = (1.5e6, 195.0, 530e6);
        let lambda = (k / (4.0 * ei)).powf(0.25);
        let w0 = 1.0 / (8.0 * ei * lambda.powi(3));
        for x in [0.0, 0.3, -0.3, 1.0, -2.0] {
            let s = lambda * f64::abs(x);
            let hetenyi = w0 * (-s).exp() * (s.cos() + s.sin());
            let w = winkler_moving_deflection(ei, m, k, 0.0, 0.0, 1e-9, x);
            assert!((w - hetenyi).norm() < 1e-9 * w0, "{x}: {w} vs {hetenyi}");
        }
        let c_cr = (4.0 * k * ei / (m * m)).powf(0.25);
        for alpha in [0.3, 0.7, 0.95] {
            let w = winkler_moving_deflection(ei, m, k, 0.0, 0.0, alpha * c_cr, 0.0);
            assert!((w.re / (w0 / (1.0 - alpha * alpha).sqrt()) - 1.0).abs() < 1e-9 && w.im.abs() < 1e-9 * w0, "{alpha}: {w}");
        }
        // Damped: the deflection is no longer symmetric about the load.
        let w = |x: f64| winkler_moving_deflection(ei, m, k, 2.0 * 0.1 * (k * m).sqrt(), 0.0, 0.9 * c_cr, x);
        assert!((w(0.5) - w(-0.5)).norm() > 0.05 * w(0.0).norm());
    }
}
