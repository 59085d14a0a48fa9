//! Why FTA's verdict can change the "wrong" way with the speed: between two results at different
//! speeds whose FTA vibration verdicts differ, the numbers that explain it, taken from the results.
//!
//! FTA's L_V is the largest 1 s linear running RMS of the velocity (FTA 2018 §5). A passage's
//! vibration at the receiver lasts well under a second, so that second holds nearly all of the
//! passage's energy ∫v² dt and L_V follows the energy, not the peak force. On the reference case
//! the faster train's impact is shorter: its peak force rises, but the ground velocity's energy
//! falls, mostly in the band that dominated the slower passage. Plain Rust, tested natively.

use crate::assessment::running::linear_running_rms;
use crate::results::Results;

/// FTA's vibration check: the criterion on the maximum 1 s running RMS velocity level.
const FTA_METRIC: &str = "fta_lv_max_vdb";
/// FTA's averaging time [s].
const FTA_WINDOW_S: f64 = 1.0;

/// One result's side of the comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct Side {
    pub label: String,
    pub speed_km_per_h: f64,
    pub peak_force_kn: f64,
    /// FTA L_V,max [VdB re 1 µin/s] and its limit.
    pub lv_vdb: f64,
    pub limit_vdb: f64,
    pub met: bool,
    /// Share of the passage's energy ∫v² dt inside FTA's loudest 1 s window [-].
    pub window_share: f64,
    /// Energy per ground band, 10^(L/10)·T [(reference velocity)² s].
    band_energy: Vec<f64>,
}

/// The comparison of a slower and a faster result whose FTA vibration verdicts differ.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedTrend {
    pub slow: Side,
    pub fast: Side,
    pub band_hz: Vec<f64>,
}

impl Side {
    fn of(label: &str, r: &Results) -> Option<Side> {
        let a = r.assessment.as_ref()?;
        let c = a.criteria.iter().find(|c| c.metric == FTA_METRIC && c.applicable)?;
        let g = r.ground.as_ref()?;
        let th = g.time_history.as_ref()?;
        let dt = th.dt();
        let energy: f64 = th.velocity_m_per_s.iter().map(|v| v * v).sum::<f64>() * dt;
        let rms = linear_running_rms(&th.velocity_m_per_s, dt, FTA_WINDOW_S).into_iter().fold(0.0, f64::max);
        if !(energy > 0.0) || !(g.averaging_time_s > 0.0) {
            return None;
        }
        Some(Side {
            label: label.to_string(),
            speed_km_per_h: r.scenario.speed * 3.6,
            peak_force_kn: r.contact.as_ref()?.peak_force_n / 1e3,
            lv_vdb: c.value,
            limit_vdb: c.limit,
            met: c.met,
            window_share: (rms * rms * FTA_WINDOW_S / energy).min(1.0),
            band_energy: g.total_db.iter().map(|l| 10f64.powf(l / 10.0) * g.averaging_time_s).collect(),
        })
    }

    fn total(&self) -> f64 {
        self.band_energy.iter().sum()
    }

    /// The band with the largest share of the energy, and that share.
    fn main_band(&self) -> (usize, f64) {
        let (i, e) = self.band_energy.iter().enumerate().fold((0, 0.0), |m, (i, &e)| if e > m.1 { (i, e) } else { m });
        (i, e / self.total())
    }
}

/// The trend between `current` and `other`, when both have FTA's vibration check, are evaluated
/// at the same place (both free field or both indoors), their speeds differ and their verdicts do
/// (None otherwise).
pub fn speed_trend(current: (&str, &Results), other: (&str, &Results)) -> Option<SpeedTrend> {
    let a = Side::of(current.0, current.1)?;
    let b = Side::of(other.0, other.1)?;
    let same_bands = current.1.ground.as_ref()?.band_hz == other.1.ground.as_ref()?.band_hz;
    let same_place = super::verdicts::is_indoors(current.1) == super::verdicts::is_indoors(other.1);
    if a.met == b.met || (a.speed_km_per_h - b.speed_km_per_h).abs() < 1e-6 || !same_bands || !same_place {
        return None;
    }
    let band_hz = current.1.ground.as_ref()?.band_hz.clone();
    let (slow, fast) = if a.speed_km_per_h < b.speed_km_per_h { (a, b) } else { (b, a) };
    Some(SpeedTrend { slow, fast, band_hz })
}

/// A band's nominal name from its exact centre [Hz] (IEC 61260-1: 63, 80, …).
fn band_name(hz: f64) -> String {
    crate::plots::nominal_band_label((10.0 * hz.log10()).round() as i32)
}

fn db(ratio: f64) -> f64 {
    10.0 * ratio.log10()
}

impl SpeedTrend {
    /// The faster train's energy at the receiver over the slower's [dB].
    pub fn energy_change_db(&self) -> f64 {
        db(self.fast.total() / self.slow.total())
    }

    /// The band that carried most of the louder passage's energy: (centre [Hz], its share there,
    /// its change from the slower to the faster passage [dB]).
    pub fn deciding_band(&self) -> (f64, f64, f64) {
        let louder = if self.slow.lv_vdb >= self.fast.lv_vdb { &self.slow } else { &self.fast };
        let (i, share) = louder.main_band();
        (self.band_hz[i], share, db(self.fast.band_energy[i] / self.slow.band_energy[i]))
    }

    /// The headline: the paradox when the faster train meets FTA with the higher peak force.
    pub fn title(&self) -> &'static str {
        if self.fast.met && self.fast.peak_force_kn > self.slow.peak_force_kn {
            "Why the faster train meets FTA's vibration limit although its peak force is higher"
        } else {
            "Why FTA's vibration verdict changes with the speed"
        }
    }

    /// The explanation in sentences, every number from the two results.
    pub fn sentences(&self) -> Vec<String> {
        let (s, f) = (&self.slow, &self.fast);
        let kmh = |v: f64| crate::format::sig(v, 3);
        let pct = |x: f64| format!("{:.0} %", 100.0 * x);
        let d1 = |x: f64| format!("{:.1}", x.abs());
        let change = self.energy_change_db();
        let (band, share, band_change) = self.deciding_band();
        let louder = if s.lv_vdb >= f.lv_vdb { s } else { f };
        let (j, main_fast) = f.main_band();
        let moved = if self.band_hz[j] != band && louder.label == s.label {
            format!(", and the largest share ({}) is now in the {} Hz band", pct(main_fast), band_name(self.band_hz[j]))
        } else {
            String::new()
        };
        vec![
            format!(
                "FTA's L_V is the largest 1 s running RMS of the velocity. Most of a passage's vibration falls within that second, which holds {} of the passage's energy at {} km/h and {} at {} km/h: L_V follows the energy of the passage, not the peak force.",
                pct(s.window_share),
                kmh(s.speed_km_per_h),
                pct(f.window_share),
                kmh(f.speed_km_per_h)
            ),
            format!(
                "At {} km/h the peak force is {} kN against {} kN at {} km/h, yet the vibration energy at the receiver is {} dB {}: the {} Hz band, which carried {} of it at {} km/h, is {} dB {}{moved}.",
                kmh(f.speed_km_per_h),
                crate::format::sig(f.peak_force_kn, 3),
                crate::format::sig(s.peak_force_kn, 3),
                kmh(s.speed_km_per_h),
                d1(change),
                if change < 0.0 { "lower" } else { "higher" },
                band_name(band),
                pct(share),
                kmh(louder.speed_km_per_h),
                d1(band_change),
                if band_change < 0.0 { "lower" } else { "higher" },
            ),
            format!(
                "So L_V is {:.1} VdB at {} km/h and {:.1} VdB at {} km/h, against FTA's limit of {} VdB: the vibration check is {} at {} km/h and {} at {} km/h.",
                s.lv_vdb,
                kmh(s.speed_km_per_h),
                f.lv_vdb,
                kmh(f.speed_km_per_h),
                crate::format::sig(s.limit_vdb, 3),
                if s.met { "met" } else { "not met" },
                kmh(s.speed_km_per_h),
                if f.met { "met" } else { "not met" },
                kmh(f.speed_km_per_h)
            ),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::Chain;
    use crate::scenario::presets;

    fn run(id: &str) -> Results {
        Chain::default().run(&presets::find(id).unwrap().scenario(), &mut |_| {}).unwrap()
    }

    /// The seed's speed comparison (80 vs 160 km/h) against the same quantities computed once from
    /// the CLI's Results JSON (`crossvib run`, reference and `preset speed-160`) by an independent
    /// script (Python 3 standard library: Σv²Δt over the record, the loudest 1 s window of v²
    /// by a cumulative sum, band energies 10^(L/10)·T).
    #[test]
    fn the_seed_speed_comparison_reads_as_the_results_show() {
        let (slow, fast) = (run("reference"), run("speed-160"));
        let t = speed_trend(("current", &fast), ("pinned", &slow)).expect("the FTA verdict flips");
        assert_eq!((t.slow.label.as_str(), t.fast.label.as_str()), ("pinned", "current"));
        assert!(!t.slow.met && t.fast.met);
        assert!((t.slow.peak_force_kn - 238.244).abs() < 0.01 && (t.fast.peak_force_kn - 338.840).abs() < 0.01);
        // Window shares 0.9259 and 0.9999 (script); the app's running RMS is the library's.
        assert!((t.slow.window_share - 0.9259).abs() < 5e-4, "{}", t.slow.window_share);
        assert!((t.fast.window_share - 0.9999).abs() < 5e-4, "{}", t.fast.window_share);
        // Energy −4.694 dB; the 63 Hz band carried 65.3 % at 80 km/h and falls 11.2 dB.
        assert!((t.energy_change_db() - -4.694).abs() < 0.005, "{}", t.energy_change_db());
        let (band, share, change) = t.deciding_band();
        assert!((band - 63.1).abs() < 0.1 && (share - 0.653).abs() < 0.001 && (change - -11.2).abs() < 0.05, "{band} {share} {change}");
        assert_eq!(t.title(), "Why the faster train meets FTA's vibration limit although its peak force is higher");
        let text = t.sentences().join(" ");
        for part in ["93 % of the passage's energy at 80 km/h and 100 % at 160 km/h", "339 kN against 238 kN", "4.7 dB lower", "the 63 Hz band, which carried 65 %", "11.2 dB lower", "now in the 80 Hz band", "73.8 VdB at 80 km/h and 69.4 VdB at 160 km/h", "the vibration check is not met at 80 km/h and met at 160 km/h"] {
            assert!(text.contains(part), "{part:?} not in: {text}");
        }
        // No explanation where the verdicts agree or the speeds are the same.
        assert!(speed_trend(("a", &slow), ("b", &slow)).is_none());
        let mut slower = slow.clone();
        slower.scenario.speed = 10.0;
        assert!(speed_trend(("a", &slow), ("b", &slower)).is_none());
        // Nor between an indoor verdict and a free-field one (a pin with a building against one without).
        let mut indoors = fast.clone();
        indoors.assessment_at = "indoors (floor of storey 0, f_e = 20 Hz)".into();
        assert!(speed_trend(("a", &slow), ("b", &indoors)).is_none());
    }
}
