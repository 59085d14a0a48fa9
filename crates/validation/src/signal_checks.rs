//! Checks of the signal module: IEC 61260-1 bands, FFT scaling (Parseval), band levels.

use super::{sig, Check, Context, Needs, Outcome, Stage};
use crate::signal::{band_energy, bands::Band, level_db, levels::interval_energy, spectrum, third_octave_bands};

pub(super) static CHECKS: &[Check] = &[
    Check {
        id: "iec-61260-bands",
        stage: Stage::Signal,
        title: "One-third-octave band centres, edges and labels",
        reference: "IEC 61260-1:2014 base-10 table, physics-reference §8.1 (1 Hz – 315 Hz) and 1 kHz",
        tolerance: "|Δ| < 5e-5 × centre for centre and edges; nominal labels equal",
        needs: Needs::Nothing,
        run: bands,
    },
    Check {
        id: "parseval",
        stage: Stage::Signal,
        title: "Parseval: band energies of a random record add up to its energy",
        reference: "Σ x² Δt of the record (time domain)",
        tolerance: "relative error < 1e-9, for the whole spectrum and for bands tiling it",
        needs: Needs::Nothing,
        run: parseval,
    },
    Check {
        id: "tone-band-level",
        stage: Stage::Signal,
        title: "A pure tone lands in its band at its rms level",
        reference: "20 log10(a / √2 / 1e-9) for a 63 Hz sine of amplitude 2 mm/s over 2 s",
        tolerance: "< 0.05 dB in the 63 Hz band; bands two or more away at least 20 dB lower",
        needs: Needs::Nothing,
        run: tone,
    },
];

/// Rows of physics-reference §8.1 as (n re 1 Hz, nominal label, exact centre, lower, upper), plus
/// the 1 kHz band.
const TABLE: &[(i32, &str, f64, f64, f64)] = &[
    (0, "1", 1.0000, 0.8913, 1.1220),
    (1, "1.25", 1.2589, 1.1220, 1.4125),
    (2, "1.6", 1.5849, 1.4125, 1.7783),
    (3, "2", 1.9953, 1.7783, 2.2387),
    (4, "2.5", 2.5119, 2.2387, 2.8184),
    (5, "3.15", 3.1623, 2.8184, 3.5481),
    (6, "4", 3.9811, 3.5481, 4.4668),
    (7, "5", 5.0119, 4.4668, 5.6234),
    (8, "6.3", 6.3096, 5.6234, 7.0795),
    (9, "8", 7.9433, 7.0795, 8.9125),
    (10, "10", 10.0000, 8.9125, 11.2202),
    (11, "12.5", 12.5893, 11.2202, 14.1254),
    (12, "16", 15.8489, 14.1254, 17.7828),
    (13, "20", 19.9526, 17.7828, 22.3872),
    (14, "25", 25.1189, 22.3872, 28.1838),
    (15, "31.5", 31.6228, 28.1838, 35.4813),
    (16, "40", 39.8107, 35.4813, 44.6684),
    (17, "50", 50.1187, 44.6684, 56.2341),
    (18, "63", 63.0957, 56.2341, 70.7946),
    (19, "80", 79.4328, 70.7946, 89.1251),
    (20, "100", 100.0000, 89.1251, 112.2018),
    (21, "125", 125.8925, 112.2018, 141.2538),
    (22, "160", 158.4893, 141.2538, 177.8279),
    (23, "200", 199.5262, 177.8279, 223.8721),
    (24, "250", 251.1886, 223.8721, 281.8383),
    (25, "315", 316.2278, 281.8383, 354.8134),
    (30, "1k", 1000.0, 891.2509, 1122.0185),
];

fn bands(_: &Context) -> Result<Outcome, String> {
    let mut worst = 0.0f64;
    let mut bad_labels = Vec::new();
    for &(n, label, c, lo, hi) in TABLE {
        let b = Band::new(n);
        for (got, want) in [(b.centre, c), (b.lower, lo), (b.upper, hi)] {
            worst = worst.max((got - want).abs() / c);
        }
        if b.label() != label {
            bad_labels.push(format!("{label} → {}", b.label()));
        }
    }
    let pass = worst < 5e-5 && bad_labels.is_empty();
    let mut o = Outcome::new(format!("max |Δ|/centre = {}; {} of {} labels equal", sig(worst, 2), TABLE.len() - bad_labels.len(), TABLE.len()), pass)
        .detail(format!("{} bands compared (the table gives 4–5 significant digits)", TABLE.len()));
    if !bad_labels.is_empty() {
        o = o.detail(format!("labels that differ: {}", bad_labels.join(", ")));
    }
    Ok(o)
}

fn parseval(_: &Context) -> Result<Outcome, String> {
    let dt = 1e-3;
    let mut rng = crate::study::sampling::Rng::new(7);
    let x: Vec<f64> = (0..3000).map(|_| 2.0 * rng.uniform() - 1.0).collect();
    let time_energy: f64 = x.iter().map(|v| v * v * dt).sum();
    let s = spectrum(&x, dt, 4096);
    let f_max = (s.values.len() - 1) as f64 * s.df;
    let total = interval_energy(&s, 0.0, f_max);
    let mut edges = vec![0.0];
    edges.extend(third_octave_bands(1.0, 400.0).iter().map(|b| b.upper));
    edges.push(f_max);
    let sum: f64 = edges.windows(2).map(|w| interval_energy(&s, w[0], w[1])).sum();
    let (e1, e2) = ((total / time_energy - 1.0).abs(), (sum / time_energy - 1.0).abs());
    Ok(Outcome::new(format!("whole spectrum {}, band sum {}", sig(e1, 2), sig(e2, 2)), e1 < 1e-9 && e2 < 1e-9)
        .detail("3000 samples of a seeded uniform noise, Δt = 1 ms, zero-padded to 4096; bands 1–400 Hz plus the rest"))
}

fn tone(_: &Context) -> Result<Outcome, String> {
    let (dt, t, a, f0) = (1e-3, 2.0, 2e-3, 63.0);
    let x: Vec<f64> = (0..(t / dt) as usize).map(|i| a * (2.0 * std::f64::consts::PI * f0 * i as f64 * dt).sin()).collect();
    let s = spectrum(&x, dt, 1 << 15);
    let bands = third_octave_bands(10.0, 250.0);
    let levels: Vec<f64> = bands.iter().map(|b| level_db(band_energy(&s, b), t, 1e-9)).collect();
    let k = bands.iter().position(|b| b.label() == "63").ok_or("no 63 Hz band")?;
    let want = 20.0 * (a / 2f64.sqrt() / 1e-9).log10();
    let err = levels[k] - want;
    let leak = levels.iter().enumerate().filter(|(i, _)| (*i as i32 - k as i32).abs() > 1).map(|(_, l)| *l).fold(f64::NEG_INFINITY, f64::max);
    Ok(Outcome::new(format!("63 Hz band {} dB (closed form {} dB, {} dB); highest band two away {} dB", sig(levels[k], 5), sig(want, 5), super::signed(err, 2), sig(leak, 3)), err.abs() < 0.05 && leak < want - 20.0))
}
