//! Checks of the receiver map (issue 12): a grid point is the single run there (every preset, both
//! sides), the far field of a homogeneous halfspace decays as r^-1/2 with the damping term, the two
//! sides and the two directions along the track compared, and the criterion distance on a coarse
//! and a fine grid.

use super::{figure, line, sig, Check, Context, Needs, Outcome, Stage};
use crate::chain::Chain;
use crate::assessment::map::DistanceCurves;
use crate::ground::map::{both_sides, logarithmic, point_scenario, MapGrid};
use crate::ground::response::GroundTransfer;
use crate::plots::{Axis, LineKind, Scale};
use crate::scenario::{presets, Scenario, SoilLayer};
use crate::signal::energy_sum_db;
use num_complex::Complex64;
use std::f64::consts::PI;

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "map-single-receiver",
        stage: Stage::Ground,
        title: "Receiver map: the grid point at the scenario's receiver is the single run, on every preset and on both sides",
        reference: "a single run of the whole chain with the receiver at the grid point (its own transfer functions, frequency and wavenumber grids); the plain-rail side against a single run with receiver.side = plain_rail",
        tolerance: "overall level within 0.05 dB (issue 12 asks 0.1 dB); every band within 30 dB of the top band within 0.1 dB",
        needs: Needs::Nothing,
        run: single_receiver,
    },
    Check {
        id: "map-far-field-decay",
        stage: Stage::Ground,
        title: "Receiver map: the far field on a homogeneous halfspace decays as r^-1/2 with the damping term",
        reference: "the Rayleigh wave of a point load on a damped halfspace, |u| ∝ r^-1/2 e^{Im(k_R) r} with k_R = ω/(c_R √(1 + iη)) (c_R from the Rayleigh equation); the rail-to-receiver transfer at X = 0 for 20–100 m, 10–50 Hz (k_R r from 5 to 135)",
        tolerance: "fitted exponent n of r^-n within 0.5 ± 0.2; every distance within 3 dB of A r^-1/2 e^{Im(k_R) r}",
        needs: Needs::Nothing,
        run: far_field,
    },
    Check {
        id: "map-sides-and-directions",
        stage: Stage::Ground,
        title: "Receiver map: the two sides of the track and the two directions along it (reference case)",
        reference: "the force acts on the crossing rail: its roll adds on one side and subtracts on the other, which matters once the wavelength is not long against the track width (issue 12: several dB above about 50 Hz); before and after the crossing only the forces the impact induces at the other wheelsets differ",
        tolerance: "quasi-static part identical on both sides (1e-9 dB); the sides within 1.5 dB below 10 Hz and at least 3 dB apart in some band from 50 Hz up; the dynamic part at x = ±20 m within 3 dB",
        needs: Needs::Nothing,
        run: sides_and_directions,
    },
    Check {
        id: "map-grid-convergence",
        stage: Stage::Ground,
        title: "Receiver map: a point does not depend on the grid; the criterion distance converges with the grid",
        reference: "the receiver's level from maps of two spans (4–100 m and 8–40 m); the distance beyond which the overall level is at or below 85 dB and 70 dB from 5, 15 and 60 distances per side (log-spaced, 4–100 m)",
        tolerance: "the point within 0.05 dB between spans; the criterion distance of the default density (15) within 3 % of the 60-point one",
        needs: Needs::Nothing,
        run: grid_convergence,
    },
    Check {
        id: "map-metric",
        stage: Stage::Ground,
        title: "Receiver map: an assessment metric on the grid is the single run's assessment; it falls with distance; FTA L_V against the overall level",
        reference: "the assessment of a single run of the whole chain at the scenario's receiver (every metric); FTA L_V (maximum 1 s running RMS) bounded by the overall level over the averaging time T converted to VdB: 0 ≤ L_V − L_overall ≤ 10 log10(T / 1 s) when the record's energy is the band levels' (a 1 s window holds at most all of the passage's energy and at least its mean)",
        tolerance: "every metric at the receiver exactly (0 dB) from a map at the receiver's distance only, within 0.06 dB from the 4–100 m span (its own wavenumber grids; the levels agree to 0.02 dB); L_V, MTVV and PPV falling with distance on both sides of the reference case (x = x_r, 15 distances per side); L_V − L_overall inside [−1, 10 log10(T) + 1] dB at every distance (1 dB for the parts adding coherently in the record and in energy in the levels)",
        needs: Needs::Nothing,
        run: metric_grid,
    },
    Check {
        id: "map-fta-base-curves",
        stage: Stage::Ground,
        title: "Receiver map: the FTA 2018 general-assessment base curves, and the model's L_V against them",
        reference: "an independent implementation of FTA 2018 Table 6-10 and eq. 6-4 (naelolaiz/acoustic-spaces, `acoustic_spaces.vibration.ground_level`): its tabulated ground levels 25 m from the track, S-Bahn (rapid transit) 120 km/h 72.7 VdB, regional and intercity (locomotive-powered) 160 and 200 km/h 86.3 and 88.2 VdB, tram (rapid transit) 50 km/h 65.1 VdB; then the reference case's L_V (maximum 1 s running RMS from each point's time history) along the receiver line against both curves at its speed with Table 6-11's special-trackwork adjustment",
        tolerance: "the four levels within 0.05 dB (they are printed to 0.1 dB); the comparison with the model is reported, not judged: the curves describe well-maintained North American lines in general, the model one crossing on one soil",
        needs: Needs::Nothing,
        run: fta_base_curves,
    },
];

fn db(x: f64) -> f64 {
    20.0 * x.log10()
}

fn single_receiver(ctx: &Context) -> Result<Outcome, String> {
    let (mut worst_overall, mut worst_band, mut where_) = (0.0f64, 0.0f64, String::new());
    let mut lines = Vec::new();
    let mut chain = Chain::default();
    for p in presets::all() {
        let s = p.scenario();
        let (x, d) = (s.receiver.along_track, s.receiver.distance);
        let grid = MapGrid::with_receiver(vec![x - 20.0, x, x + 20.0], both_sides(&[d, 2.0 * d]), &s);
        // With the plain line, the point is both together; a wheel flat's impacts are anchored on
        // the scenario's receiver (ground::map_flat), so its point there is the single run too.
        let (_, map) = chain.run_map(&s, &grid, &mut |_| {}).map_err(|e| format!("{}: {e}", p.id))?;
        let mut sides = vec![(d, ctx.preset(&p.id)?)];
        if p.id == "reference" {
            let plain = point_scenario(&s, x, -d);
            sides.push((-d, std::sync::Arc::new(chain.run(&plain, &mut |_| {}).map_err(|e| e.to_string())?)));
        }
        for (y, single) in sides {
            let g = single.ground.as_ref().ok_or("no ground output")?;
            let (iy, ix) = grid.nearest(x, y);
            let overall = energy_sum_db(&g.total_db);
            let e_o = (map.levels_db[iy][ix] - overall).abs();
            let top = g.total_db.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let e_b = g.total_db.iter().zip(&map.band_levels_db[iy][ix]).filter(|(a, _)| **a > top - 30.0).map(|(a, m)| (a - m).abs()).fold(0.0, f64::max);
            if e_o > worst_overall || e_b > worst_band {
                where_ = format!("{} at y = {} m", p.id, sig(y, 3));
            }
            worst_overall = worst_overall.max(e_o);
            worst_band = worst_band.max(e_b);
            lines.push(format!("{} (x = {} m, y = {} m): map {} dB, single run {} dB; largest band difference {} dB", p.id, sig(x, 3), sig(y, 3), sig(map.levels_db[iy][ix], 5), sig(overall, 5), sig(e_b, 2)));
        }
    }
    let mut out = Outcome::new(format!("largest difference: overall {} dB, band {} dB ({where_})", sig(worst_overall, 2), sig(worst_band, 2)), worst_overall < 0.05 && worst_band < 0.1);
    for l in lines {
        out = out.detail(l);
    }
    Ok(out.detail("the map's transfer functions reach the wavenumbers of its nearest receiver and start the denser receiver frequency grid where its farthest needs it, so its discretisation is finer than the single run's: the differences are the single run's own discretisation error"))
}

/// A homogeneous, damped halfspace under the reference track.
fn halfspace() -> Scenario {
    let mut s = Scenario::default();
    s.soil = vec![SoilLayer { thickness: None, dilatational_wave_speed: 500.0, shear_wave_speed: 250.0, density: 1800.0, loss_factor: 0.05 }];
    s
}

fn far_field(_: &Context) -> Result<Outcome, String> {
    let s = halfspace();
    let ds = logarithmic(20.0, 100.0, 9);
    let t = GroundTransfer::compute_span(&s, 20.0, 100.0, &mut |_| {}).map_err(|e| e.to_string())?;
    let eta = s.soil[0].loss_factor;
    let cr = s.soil[0].rayleigh_wave_speed();
    let (mut n_lo, mut n_hi, mut dev_max) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    let mut lines = Vec::new();
    let mut curves = Vec::new();
    let targets = [10.0, 20.0, 31.5, 40.0, 50.0];
    for (c, &f0) in targets.iter().enumerate() {
        let sol = t.receiver_solutions().min_by(|a, b| (a.omega - 2.0 * PI * f0).abs().total_cmp(&(b.omega - 2.0 * PI * f0).abs())).ok_or("no frequencies")?;
        let f = sol.omega / (2.0 * PI);
        let kernels = sol.receiver_kernels(&ds);
        let mut field = Vec::new();
        sol.receiver_field(&kernels, &[0.0], &mut field);
        let kr = Complex64::new(sol.omega / cr, 0.0) / Complex64::new(1.0, eta).sqrt();
        let alpha = -kr.im;
        // ln|u| + α r against ln r: slope −n; and the deviation from the r^-1/2 law with its best constant.
        let pts: Vec<(f64, f64)> = ds.iter().zip(&field[0]).map(|(d, h)| (d.ln(), (h.0 + h.1).norm().ln() + alpha * d)).collect();
        let m = pts.len() as f64;
        let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / m, pts.iter().map(|p| p.1).sum::<f64>() / m);
        let n = -pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
        let c_half = pts.iter().map(|p| p.1 + 0.5 * p.0).sum::<f64>() / m;
        let dev = pts.iter().map(|p| ((p.1 + 0.5 * p.0 - c_half) * 20.0 / 10f64.ln()).abs()).fold(0.0, f64::max);
        n_lo = n_lo.min(n);
        n_hi = n_hi.max(n);
        dev_max = dev_max.max(dev);
        lines.push(format!("{} Hz: n = {}, largest deviation from A r^-1/2 e^(Im k_R r) {} dB (Im k_R = {} 1/m)", sig(f, 3), sig(n, 3), sig(dev, 2), sig(-alpha, 3)));
        let norm = |d: f64, h: (Complex64, Complex64)| db((h.0 + h.1).norm()) - db((-c_half).exp()) + db(d.sqrt() * (alpha * d).exp());
        curves.push(line(c, &format!("{} Hz: computed", sig(f, 3)), LineKind::Solid, ds.iter().zip(&field[0]).map(|(&d, &h)| (d, norm(d, h))).collect()));
    }
    let pass = n_lo >= 0.3 && n_hi <= 0.7 && dev_max <= 3.0;
    let x = Axis::new("distance from the track centre line [m]", "distance_m", Scale::Log, (20.0, 100.0));
    let y = Axis::new("|H| / (A r^-1/2 e^(Im k_R r)) [dB]", "deviation_db", Scale::Linear, (-4.0, 4.0));
    let mut out = Outcome::new(format!("n from {} to {}; largest deviation {} dB", sig(n_lo, 3), sig(n_hi, 3), sig(dev_max, 2)), pass).figure(figure(
        "Homogeneous halfspace: the transfer at X = 0 against the Rayleigh-wave law (0 dB = r^-1/2 with damping)",
        x,
        y,
        curves,
        &["10 Hz", "20 Hz", "31.5 Hz", "40 Hz", "50 Hz"],
    ));
    for l in lines {
        out = out.detail(l);
    }
    Ok(out.detail(
        "the ripple of 1–3 dB about the law is the interference of the Rayleigh wave with the body waves and the waves the track carries; above about 60 Hz at these distances the field falls to the γ quadrature's error (the map flags those bands: noisy_bands)",
    ))
}

fn sides_and_directions(_: &Context) -> Result<Outcome, String> {
    let s = Scenario::default();
    let d = s.receiver.distance;
    let grid = MapGrid::with_receiver(vec![-20.0, 0.0, 20.0], both_sides(&[d]), &s);
    let (_, map) = Chain::default().run_map(&s, &grid, &mut |_| {}).map_err(|e| e.to_string())?;
    let (ip, ix) = grid.nearest(0.0, d);
    let (im, _) = grid.nearest(0.0, -d);
    let (_, ia) = grid.nearest(-20.0, d);
    let (_, ib) = grid.nearest(20.0, d);
    let qs = (map.quasi_static_db[ip][ix] - map.quasi_static_db[im][ix]).abs();
    let side: Vec<(f64, f64)> = map.band_hz.iter().enumerate().map(|(b, &f)| (f, map.band_levels_db[ip][ix][b] - map.band_levels_db[im][ix][b])).collect();
    let low = side.iter().filter(|(f, _)| *f < 10.0).map(|(_, v)| v.abs()).fold(0.0, f64::max);
    let high = side.iter().filter(|(f, _)| *f >= 50.0).map(|(_, v)| v.abs()).fold(0.0, f64::max);
    let dir = map.dynamic_db[ip][ia] - map.dynamic_db[ip][ib];
    let pass = qs < 1e-9 && low < 1.5 && high >= 3.0 && dir.abs() < 3.0;
    let x = Axis::new("frequency [Hz]", "f_hz", Scale::Bands, (1.0, 250.0));
    let y = Axis::new("level difference [dB]", "difference_db", Scale::Linear, (-10.0, 10.0));
    let dir_bands: Vec<(f64, f64)> = map.band_hz.iter().enumerate().map(|(b, &f)| (f, map.band_levels_db[ip][ia][b] - map.band_levels_db[ip][ib][b])).collect();
    Ok(Outcome::new(
        format!(
            "sides: up to {} dB apart below 10 Hz, {} dB from 50 Hz up; overall {} dB (crossing-rail) vs {} dB (plain-rail); dynamic part at x = −20 m minus x = +20 m: {} dB",
            sig(low, 2),
            sig(high, 2),
            sig(map.levels_db[ip][ix], 4),
            sig(map.levels_db[im][ix], 4),
            sig(dir, 2)
        ),
        pass,
    )
    .detail(format!("quasi-static part on the two sides differs by {} dB (the moving loads are equal on both rails)", sig(qs, 2)))
    .detail("the side difference changes sign from band to band: whether the roll adds on the near side depends on the phase between the heave and roll fields at the receiver, which turns with frequency and distance")
    .detail("before (x < 0) and after (x > 0) the crossing: the impact forces act at x = 0 when each wheelset passes, the same for both; what differs is the field of the forces the impact induces at the other wheelsets (ahead of the impacting one, x > 0) and the along-track offsets of the axles behind; the Doppler spreading of moving forces is neglected (docs/model.md)")
    .figure(figure(
        "Reference: band level differences, crossing-rail minus plain-rail side at 16 m, and x = −20 m minus x = +20 m",
        x,
        y,
        vec![line(0, "crossing-rail − plain-rail side", LineKind::Solid, side), line(1, "x = −20 m − x = +20 m", LineKind::Dashed, dir_bands)],
        &["sides", "directions"],
    )))
}

fn grid_convergence(_: &Context) -> Result<Outcome, String> {
    let s = Scenario::default();
    let mut chain = Chain::default();
    let mut point = Vec::new();
    for (a, b) in [(4.0, 100.0), (8.0, 40.0)] {
        let g = MapGrid::with_receiver(vec![0.0], logarithmic(a, b, 5), &s);
        let (_, m) = chain.run_map(&s, &g, &mut |_| {}).map_err(|e| e.to_string())?;
        let (iy, ix) = g.nearest(0.0, 16.0);
        point.push(m.levels_db[iy][ix]);
    }
    let span = (point[0] - point[1]).abs();
    let mut met = Vec::new();
    for n in [5usize, 15, 60] {
        let g = MapGrid::with_receiver(vec![0.0], logarithmic(4.0, 100.0, n), &s);
        let (_, m) = chain.run_map(&s, &g, &mut |_| {}).map_err(|e| e.to_string())?;
        let c = m.distance_curves().into_iter().next().ok_or("no curve")?;
        met.push((n, c.first_met(&c.overall_db, 85.0).unwrap_or(f64::NAN), c.first_met(&c.overall_db, 70.0).unwrap_or(f64::NAN)));
    }
    let rel = |i: usize| ((met[i].1 / met[2].1 - 1.0).abs()).max((met[i].2 / met[2].2 - 1.0).abs());
    let (coarse, default) = (rel(0), rel(1));
    let mut out = Outcome::new(
        format!("point between spans {} dB; criterion distance off the 60-point grid's by {} % (15 per side) and {} % (5 per side)", sig(span, 2), sig(100.0 * default, 2), sig(100.0 * coarse, 2)),
        span < 0.05 && default < 0.03,
    );
    for (n, a, b) in &met {
        out = out.detail(format!("{n} distances per side: 85 dB met from {} m, 70 dB from {} m", sig(*a, 4), sig(*b, 4)));
    }
    Ok(out.detail("each grid point is computed, not interpolated; only the criterion distance interpolates (log-linear) between the grid distances"))
}

fn metric_grid(ctx: &Context) -> Result<Outcome, String> {
    let s = Scenario::default();
    let single = ctx.preset(presets::REFERENCE)?;
    let a = single.assessment.as_ref().ok_or("the reference run has no assessment")?;
    let (x, d) = (s.receiver.along_track, s.receiver.distance);
    let mut chain = Chain::default();
    let exact_grid = MapGrid::with_receiver(vec![x], vec![d], &s);
    let span_grid = MapGrid::with_receiver(vec![x], both_sides(&logarithmic(4.0, 100.0, 15)), &s);
    let (mut exact, mut span, mut worst) = (0.0f64, 0.0f64, String::new());
    let mut curves = Vec::new();
    for &(key, ..) in crate::assessment::METRICS.iter() {
        let want = a.value(key).ok_or("a metric is missing from the single run")?;
        for (g, worst_of) in [(&exact_grid, &mut exact), (&span_grid, &mut span)] {
            let (_, map) = chain.run_map_metric(&s, g, Some(key), &mut |_| {}).map_err(|e| e.to_string())?;
            let m = map.metric.as_ref().ok_or("no metric grid")?;
            let (iy, ix) = map.receiver_index;
            let e = crate::assessment::metric_error_db(&m.unit, m.values[iy][ix], want);
            if e > *worst_of {
                *worst_of = e;
                if std::ptr::eq(g, &span_grid) {
                    worst = key.to_string();
                }
            }
            if std::ptr::eq(g, &span_grid) && ["fta_lv_max_vdb", "iso2631_mtvv_m_per_s2", "ppv_mm_per_s"].contains(&key) {
                curves.push((key, map));
            }
        }
    }
    // Falling with distance, on both sides.
    let mut falls = true;
    let mut out_details = Vec::new();
    for (key, map) in &curves {
        for c in map.distance_curves() {
            let f = c.metric.windows(2).all(|w| w[1] < w[0]);
            falls &= f;
            let (first, last) = (c.metric.first().copied().unwrap_or(f64::NAN), c.metric.last().copied().unwrap_or(f64::NAN));
            out_details.push(format!("{key}, {}: {} at {} m to {} at {} m{}", c.side.label(), sig(first, 4), sig(c.distance_m[0], 2), sig(last, 3), sig(*c.distance_m.last().unwrap_or(&0.0), 3), if f { "" } else { " — not falling everywhere" }));
        }
    }
    // FTA L_V against the overall level in VdB.
    let (_, lv_map) = curves.first().ok_or("no L_V map")?;
    let to_vdb = db(lv_map.reference_m_per_s / crate::assessment::VDB_REFERENCE_M_PER_S);
    let (mut lo, mut hi, mut inside) = (f64::INFINITY, f64::NEG_INFINITY, true);
    let mut series = [Vec::new(), Vec::new(), Vec::new()];
    for c in lv_map.distance_curves() {
        for (i, &dist) in c.distance_m.iter().enumerate() {
            let iy = lv_map.y_m.iter().position(|&y| (y.abs() - dist).abs() < 1e-9 && crate::scenario::ReceiverSide::of(y) == c.side).ok_or("row")?;
            let t = lv_map.averaging_time_s[iy];
            let gap = c.metric[i] - (c.overall_db[i] + to_vdb);
            lo = lo.min(gap);
            hi = hi.max(gap);
            inside &= gap >= -1.0 && gap <= 10.0 * t.log10() + 1.0;
            if c.side == crate::scenario::ReceiverSide::CrossingRail {
                series[0].push((dist, c.metric[i]));
                series[1].push((dist, c.overall_db[i] + to_vdb));
                series[2].push((dist, c.overall_db[i] + to_vdb + 10.0 * t.log10()));
            }
        }
    }
    let pass = exact < 1e-9 && span < 0.06 && falls && inside;
    let mut out = Outcome::new(
        format!(
            "at the receiver: every metric {} dB off the single run (map at its distance), at most {} dB from the 4–100 m span ({worst}); L_V, MTVV, PPV falling with distance: {}; L_V − L_overall from {} to {} dB",
            sig(exact, 2),
            sig(span, 2),
            if falls { "yes" } else { "no" },
            sig(lo, 3),
            sig(hi, 3)
        ),
        pass,
    );
    for d in out_details {
        out = out.detail(d);
    }
    let gap = |i: usize| series[0].get(i).zip(series[1].get(i)).map_or(f64::NAN, |(a, b)| a.1 - b.1);
    let bound = |i: usize| series[2].get(i).zip(series[1].get(i)).map_or(f64::NAN, |(a, b)| a.1 - b.1);
    let last = series[0].len().saturating_sub(1);
    out = out
        .detail(format!(
            "crossing-rail side: L_V − L_overall = {} dB at {} m (bound 10 log10(T) = {} dB), {} dB at {} m (bound {} dB): the loudest second holds more than the mean share of the passage's energy, and more so far away, where T grows with the distance while the impacts at the crossing stay short events",
            sig(gap(0), 3),
            sig(series[0].first().map_or(f64::NAN, |p| p.0), 2),
            sig(bound(0), 3),
            sig(gap(last), 3),
            sig(series[0].get(last).map_or(f64::NAN, |p| p.0), 3),
            sig(bound(last), 3)
        ))
        .detail("each grid point's time history is synthesized with the single run's code (ground::history) from the point's dynamic amplitudes and its distance's quasi-static response, and assessed with the assessment's (only the chosen metric off the receiver)");
    let x_axis = Axis::new("distance from the track centre line [m]", "distance_m", Scale::Log, (4.0, 100.0));
    let y_axis = Axis::new("level [VdB re 1 µin/s]", "level_vdb", Scale::Linear, (40.0, 110.0));
    Ok(out.figure(figure(
        "Reference case, crossing-rail side: FTA L_V from the map's time histories against the overall level (energy over T) in VdB",
        x_axis,
        y_axis,
        vec![
            line(0, "L_V (max 1 s running RMS)", LineKind::Solid, std::mem::take(&mut series[0])),
            line(1, "L_overall in VdB", LineKind::Dashed, std::mem::take(&mut series[1])),
            line(2, "L_overall + 10 log10(T / 1 s)", LineKind::Dotted, std::mem::take(&mut series[2])),
        ],
        &["L_V", "L_overall", "upper bound"],
    )))
}

fn fta_base_curves(_: &Context) -> Result<Outcome, String> {
    use crate::assessment::fta_general::{BaseCurve, RANGE_M};
    let tabulated = [(BaseCurve::RapidTransit, 120.0, 72.7), (BaseCurve::LocomotivePowered, 160.0, 86.3), (BaseCurve::LocomotivePowered, 200.0, 88.2), (BaseCurve::RapidTransit, 50.0, 65.1)];
    let mut worst = 0.0f64;
    for (c, kmh, want) in tabulated {
        worst = worst.max((c.level_vdb(25.0, kmh).ok_or("no level at 25 m")? - want).abs());
    }
    let s = Scenario::default();
    let grid = MapGrid::with_receiver(vec![s.receiver.along_track], both_sides(&logarithmic(4.0, 100.0, 15)), &s);
    let (_, map) = Chain::default().run_map_metric(&s, &grid, Some("fta_lv_max_vdb"), &mut |_| {}).map_err(|e| e.to_string())?;
    let c = map.distance_curves().into_iter().next().ok_or("no distance curve")?;
    let [loco, rt] = [0, 1].map(|i| c.fta_base_curves.get(i).cloned().unwrap_or_default());
    let inside: Vec<usize> = (0..c.distance_m.len()).filter(|&i| loco.level_vdb.get(i).copied().flatten().is_some()).collect();
    let gap = |f: &crate::assessment::fta_general::FtaCurve, i: usize| f.level_vdb[i].map_or(f64::NAN, |l| c.metric[i] - l);
    let (first, last) = (*inside.first().ok_or("no distance inside the curves' range")?, *inside.last().ok_or("none")?);
    // Decay over the fitted range without the trackwork steps: the slopes compare.
    let fall = |v: &[Option<f64>], adj: &[f64]| v[first].zip(v[last]).map_or(f64::NAN, |(a, b)| (a - adj[first]) - (b - adj[last]));
    let model_fall = c.metric[first] - c.metric[last];
    let at_receiver = |f: &crate::assessment::fta_general::FtaCurve| c.distance_m.iter().position(|d| (d - s.receiver.distance).abs() < 1e-9).map_or(f64::NAN, |i| gap(f, i));
    let pass = worst <= 0.05;
    let mut out = Outcome::new(
        format!(
            "the four tabulated levels within {} dB; the model's L_V from {} to {} m falls {} dB, the locomotive-powered curve {} dB and the rapid-transit curve {} dB; at {} m the model is {} dB from the locomotive-powered curve and {} dB from the rapid-transit one (both with +{} dB for special trackwork)",
            sig(worst, 2),
            sig(c.distance_m[first], 2),
            sig(c.distance_m[last], 3),
            sig(model_fall, 3),
            sig(fall(&loco.level_vdb, &loco.special_trackwork_db), 3),
            sig(fall(&rt.level_vdb, &rt.special_trackwork_db), 3),
            sig(s.receiver.distance, 3),
            super::signed(at_receiver(&loco), 3),
            super::signed(at_receiver(&rt), 3),
            sig(loco.special_trackwork_db.get(first).copied().unwrap_or(f64::NAN), 2),
        ),
        pass,
    );
    for &i in &inside {
        out = out.detail(format!(
            "{} m: model L_V {} VdB; locomotive-powered {} VdB ({}), rapid transit {} VdB ({}), special trackwork +{} dB",
            sig(c.distance_m[i], 3),
            sig(c.metric[i], 4),
            sig(loco.level_vdb[i].unwrap_or(f64::NAN), 4),
            super::signed(gap(&loco, i), 3),
            sig(rt.level_vdb[i].unwrap_or(f64::NAN), 4),
            super::signed(gap(&rt, i), 3),
            sig(loco.special_trackwork_db[i], 2)
        ));
    }
    out = out.detail(format!(
        "the curves are fitted from {} to {} m (10–300 ft) and not drawn beyond; the speed is the scenario's, {} km/h (the curves' own is 50 mph, eq. 6-4 adds 20 log10 of the ratio)",
        sig(RANGE_M.0, 3),
        sig(RANGE_M.1, 3),
        sig(map.speed_km_per_h, 3)
    ));
    let pts = |v: &[Option<f64>]| inside.iter().filter_map(|&i| v[i].map(|l| (c.distance_m[i], l))).collect::<Vec<_>>();
    let x_axis = Axis::new("distance from the track centre line [m]", "distance_m", Scale::Log, (3.0, 100.0));
    let y_axis = Axis::new("L_V [VdB re 1 µin/s]", "level_vdb", Scale::Linear, (40.0, 110.0));
    Ok(out.figure(figure(
        "Reference case, crossing-rail side: the model's L_V against the FTA 2018 base curves (with special trackwork)",
        x_axis,
        y_axis,
        vec![
            line(0, "L_V (max 1 s running RMS)", LineKind::Solid, c.distance_m.iter().copied().zip(c.metric.iter().copied()).collect()),
            line(1, "FTA locomotive-powered", LineKind::Dashed, pts(&loco.level_vdb)),
            line(2, "FTA rapid transit", LineKind::Dotted, pts(&rt.level_vdb)),
        ],
        &["model", "FTA locomotive-powered", "FTA rapid transit"],
    )))
}
