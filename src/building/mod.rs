//! Inside the building (issue 22): from the free-field ground at the receiver to the floor and the
//! room, by one of three methods (E DIN 45672-3:2023-02 tables, FTA 2018 adjustments, or a physical
//! model), after stage 3 and before the assessment.
//!
//! Per band, ΔL = ΔL_foundation + ΔL_floor and L_floor = L_free field + ΔL. The floor's velocity time
//! history is the ground's with its spectrum multiplied by the transfer: for the table methods the
//! band's gain 10^(ΔL/20) over the band's edges, for the physical one the complex T(f). E DIN
//! 45672-3 §5.4.4: the prediction runs once per possible floor natural frequency, never on their
//! envelope; every case is reported and the floor history (and so the assessment) is the worst
//! case's, by the Clause 7 KB_Fmax from the band levels.

pub mod din45672;
pub mod foundation;
pub mod fta;
pub mod physical;
pub mod presets;

use crate::ground::footprint::FootprintAverage;
use crate::ground::{GroundOutput, TimeHistory};
use crate::scenario::{Building, BuildingMethod, DinRoute, FtaAnalysis, Scenario};
use crate::signal::{fft, Band};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// One floor natural frequency's prediction (Results `building.cases[]`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct FloorCase {
    /// The floor natural frequency f_e of this case [Hz].
    pub floor_natural_frequency_hz: f64,
    /// Ground → foundation step per band [dB].
    pub foundation_step_db: Vec<f64>,
    /// Foundation → floor step per band [dB].
    pub floor_step_db: Vec<f64>,
    /// Foundation velocity level per band [dB re `reference_m_per_s`].
    pub foundation_db: Vec<f64>,
    /// Floor velocity level per band [dB re `reference_m_per_s`].
    pub floor_db: Vec<f64>,
    /// Reverberant sound pressure level in the room per band [dB re 20 µPa].
    pub room_db: Vec<f64>,
    /// The room's A-weighted equivalent level over the averaging time [dB(A) re 20 µPa].
    pub room_la_eq_db: f64,
    /// E DIN 45672-3 Clause 7 from the floor bands.
    pub din_clause_7: din45672::ClauseSeven,
}

/// The room's ground-borne noise (Results `building.ground_borne_noise`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct GroundBorneNoise {
    /// FTA general assessment: L_A = L_V(floor) + adjustment by the peak frequency [dB(A)].
    pub fta_dba: Option<f64>,
    /// A-weighted equivalent level over the averaging time, from the room's bands [dB(A)].
    pub la_eq_db: f64,
    /// Maximum A-weighted level, time weighting Slow (τ = 1 s) and Fast (τ = 0.125 s) [dB(A)],
    /// from the room's A-weighted sound pressure history.
    pub la_max_slow_db: Option<f64>,
    pub la_max_fast_db: Option<f64>,
}

/// Results key `building`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BuildingOutput {
    /// `din45672_3`, `fta` or `physical`.
    pub method: String,
    /// The method and its source, in words.
    pub method_source: String,
    /// Band centres (exact, those of `ground.band_hz`) [Hz].
    pub band_hz: Vec<f64>,
    /// The free-field ground level per band (`ground.total_db`) [dB re `reference_m_per_s`].
    pub free_field_db: Vec<f64>,
    pub reference_m_per_s: f64,
    /// One prediction per floor natural frequency.
    pub cases: Vec<FloorCase>,
    /// The case the floor time history, the noise and the assessment are for (the highest KB_Fmax).
    pub worst_case: usize,
    /// The worst case's floor velocity over the passage (with its phases, as the ground's).
    pub floor_time_history: Option<TimeHistory>,
    pub ground_borne_noise: GroundBorneNoise,
    /// Simplifications the numbers rest on, in words.
    pub notes: Vec<String>,
}

impl BuildingOutput {
    /// The case the verdicts use.
    pub fn worst(&self) -> Option<&FloorCase> {
        self.cases.get(self.worst_case)
    }
}

/// The transfer's result with the room's A-weighted sound pressure history [Pa] (for the chain's
/// L_A,max; not kept in the results).
pub struct BuildingRun {
    pub output: BuildingOutput,
    pub pressure_a_pa: Vec<f64>,
}

/// The surface wave speed for the physical method's wavenumber: the top layer's Rayleigh speed [m/s].
fn surface_wave_speed(s: &Scenario) -> f64 {
    s.soil.first().map_or(f64::NAN, |l| l.rayleigh_wave_speed())
}

/// A gain tabulated on a spectrum's bins: (foundation, floor) at each bin, and the band steps
/// [dB] over a flat spectrum in the bands too narrow for the bins ([`flat_band_steps`]: 64 gain
/// evaluations each, which a map's points would otherwise repeat).
struct BinTable {
    bins: Vec<(Complex64, Complex64)>,
    /// (band's lower edge [Hz], its steps).
    narrow: Vec<(f64, (f64, f64))>,
}

type BinGains = std::sync::Arc<BinTable>;

/// Per-bin gain of one case at f [Hz]: (foundation, floor) velocity per free-field velocity.
enum Gain {
    /// Table methods: one real gain pair per band of `band_hz`, and the bands' upper edges [Hz].
    Bands(Vec<(f64, f64)>, Vec<f64>),
    /// With the kinematic interaction `kinematic`.
    Physical { c_r: f64, width: f64, f0: f64, zeta: f64, foundation: Option<std::sync::Arc<foundation::FoundationStiffness>>, mass_per_area: f64, kinematic: Kinematic },
    /// A gain at the bins k·df of a spectrum (`tabulated`), and itself between them.
    PerBin(BinGains, f64, Box<Gain>),
    /// A gain without its kinematic interaction ([`Kinematic::Apart`]) times a map point's own
    /// footprint average, with the average at the bins k·df of the spectrum (`df`).
    Averaged(Box<Gain>, std::sync::Arc<FootprintAverage>, std::sync::Arc<Vec<Complex64>>),
}

/// The physical method's kinematic interaction A(ω).
#[derive(Clone)]
enum Kinematic {
    /// The plane wave's sinc(kW/2) at the top layer's Rayleigh speed (no ground field at hand).
    PlaneWave,
    /// The ground's field averaged over the footprint with its phase.
    Average(std::sync::Arc<FootprintAverage>),
    /// A map point's average, left out of the tabulated gain and applied by [`Gain::Averaged`]: the
    /// rest is tabulated once for all of a map's points, whose averages differ.
    Apart(std::sync::Arc<FootprintAverage>),
}

impl Gain {
    fn at(&self, f: f64) -> (Complex64, Complex64) {
        match self {
            Gain::Bands(g, uppers) => band_gain(g, uppers.partition_point(|&u| u <= f).min(uppers.len().saturating_sub(1))),
            Gain::Physical { c_r, width, f0, zeta, foundation, mass_per_area, kinematic } => {
                let a = match kinematic {
                    Kinematic::Average(avg) => avg.at(f),
                    Kinematic::PlaneWave => Complex64::new(physical::kinematic_average(2.0 * std::f64::consts::PI * f / c_r, *width), 0.0),
                    Kinematic::Apart(_) => Complex64::new(1.0, 0.0),
                };
                let h = foundation.as_ref().map_or(Complex64::new(1.0, 0.0), |k| k.response(f, *mass_per_area));
                (h * a, h * a * physical::transmissibility(f, *f0, *zeta))
            }
            Gain::PerBin(table, df, g) => {
                let k = (f / df).round();
                match table.bins.get(k.max(0.0) as usize) {
                    Some(&v) if (k * df - f).abs() <= 1e-9 * f.abs().max(*df) => v,
                    _ => g.at(f),
                }
            }
            Gain::Averaged(g, a, _) => {
                let (h, t) = g.at(f);
                let a = a.at(f);
                (h * a, t * a)
            }
        }
    }
}

/// The table methods' gain pair in band `i` (none beyond the table).
fn band_gain(g: &[(f64, f64)], i: usize) -> (Complex64, Complex64) {
    g.get(i).map_or((Complex64::new(1.0, 0.0), Complex64::new(1.0, 0.0)), |&(a, b)| (Complex64::new(a, 0.0), Complex64::new(a * b, 0.0)))
}

impl Gain {
    /// The floor's gain at the bins k·df, k < n, of the spectrum `df` belongs to: as [`Gain::at_bin`],
    /// the table methods' bands walked along the bins instead of searched at each.
    fn floor_at_bins(&self, n: usize, df: f64) -> Vec<Complex64> {
        match self {
            Gain::Bands(g, uppers) => {
                let mut i = 0;
                (0..n)
                    .map(|k| {
                        let f = k as f64 * df;
                        while i + 1 < uppers.len() && uppers[i] <= f {
                            i += 1;
                        }
                        band_gain(g, i).1
                    })
                    .collect()
            }
            _ => (0..n).map(|k| self.at_bin(k, k as f64 * df).1).collect(),
        }
    }

    /// The gain at bin k (f = k·df) of the spectrum it was tabulated on.
    fn at_bin(&self, k: usize, f: f64) -> (Complex64, Complex64) {
        match self {
            Gain::PerBin(table, ..) if k < table.bins.len() => table.bins[k],
            Gain::Averaged(g, _, bins) if k < bins.len() => {
                let ((h, t), a) = (g.at_bin(k, f), bins[k]);
                (h * a, t * a)
            }
            _ => self.at(f),
        }
    }
}

/// `g` at the bins k·df, k < `bins`, of a spectrum (its band steps and the floor's history read
/// each bin), with its steps in those of `bands` narrower than [`BINS_PER_BAND`] bins: made once
/// per call, and once for all the calls that give the same `key` (a map's points share the
/// building and the soil; their records take a score of lengths, the cache keeps the last
/// `TABLES`). The key must determine `bands`.
fn tabulated(g: Gain, bins: usize, df: f64, key: Option<String>, bands: &[Band]) -> Gain {
    /// The default map's 315 points have 17 record lengths (≈ 4 MB of tables in all).
    const TABLES: usize = 24;
    use std::sync::{Arc, Mutex};
    static CACHE: Mutex<Vec<(String, BinGains)>> = Mutex::new(Vec::new());
    if let Some(hit) = key.as_ref().and_then(|k| CACHE.lock().ok()?.iter().find(|(c, _)| c == k).map(|(_, t)| t.clone())) {
        return Gain::PerBin(hit, df, Box::new(g));
    }
    let narrow = bands.iter().filter(|b| (b.upper - b.lower) / df < BINS_PER_BAND).map(|b| (b.lower, flat_band_steps(&g, b))).collect();
    let table: BinGains = Arc::new(BinTable { bins: (0..bins).map(|k| g.at(k as f64 * df)).collect(), narrow });
    if let (Some(key), Ok(mut cache)) = (key, CACHE.lock()) {
        if cache.len() >= TABLES {
            cache.remove(0);
        }
        cache.push((key, table.clone()));
    }
    Gain::PerBin(table, df, Box::new(g))
}

/// The table methods' steps (foundation, floor) [dB] at a band of nominal centre `nominal` for f_e.
fn table_steps(b: &Building, fe: f64, nominal: f64) -> (f64, f64) {
    match b.method {
        BuildingMethod::Din45672_3 => match b.din_route {
            DinRoute::ViaFoundation => (din45672::ground_to_foundation_db(b.foundation, nominal), din45672::foundation_to_floor_db(b.floor, nominal / fe)),
            // Validation makes sure f_e has a column.
            DinRoute::Direct => (0.0, din45672::ground_to_floor_db(b.floor, fe, nominal).unwrap_or(0.0)),
        },
        BuildingMethod::Fta => {
            let coupling = match b.fta_analysis {
                FtaAnalysis::General => fta::general_coupling_db(b.fta_building),
                FtaAnalysis::Detailed => fta::detailed_coupling_db(b.fta_building, nominal),
            };
            (coupling, fta::floor_attenuation_db(b.storey) + fta::RESONANCE_AMPLIFICATION_DB)
        }
        BuildingMethod::Physical => (0.0, 0.0),
    }
}

fn db(x: f64) -> f64 {
    10.0 * x.log10()
}

/// The building step for a scenario with `receiver.building`: `None` without one.
/// The physical method takes the plane wave's sinc(kW/2) for its kinematic interaction here; the
/// chain gives the ground's footprint average ([`transfer_averaged`]).
pub fn transfer(s: &Scenario, ground: &GroundOutput) -> Option<BuildingRun> {
    transfer_with(s, ground, ground.time_history.as_ref(), None, true, Kinematic::PlaneWave)
}

/// [`transfer`] with the free-field motion averaged over the footprint with its phase
/// (`ground::footprint`) as the physical method's foundation input.
pub fn transfer_averaged(s: &Scenario, ground: &GroundOutput, average: Option<std::sync::Arc<FootprintAverage>>) -> Option<BuildingRun> {
    transfer_with(s, ground, ground.time_history.as_ref(), None, true, average.map_or(Kinematic::PlaneWave, Kinematic::Average))
}

/// The floor's velocity (and acceleration) history "as if this building stood here" for a map
/// point's free-field history `h` (bands from its own spectrum over its band limits, averaged over
/// the record; no padding for the floor's ringing); `None` without a building or a usable record.
/// The parts, the acceleration and the room's pressure are left out (empty). By the physical
/// method `average` is the point's footprint average (the plane wave's sinc without one); the rest
/// of the gain is tabulated once for the points that share the record's length.
pub fn floor_history_at(s: &Scenario, h: &TimeHistory, average: Option<&std::sync::Arc<FootprintAverage>>) -> Option<TimeHistory> {
    s.receiver.building.as_ref()?;
    let (dt, n) = (h.dt(), h.t_s.len());
    if n < 4 || !(dt > 0.0) {
        return None;
    }
    // No room for the ringing here (it wraps onto the quiet lead-in): a map's metric is a maximum.
    let sp = fft::spectrum(&h.velocity_m_per_s, dt, fft::fast_length(n));
    let bands = crate::signal::third_octave_bands(Band::containing(h.band_limits_hz[0].max(0.5)).nominal, Band::containing(h.band_limits_hz[1].max(1.0)).nominal);
    let reference = s.receiver.velocity_reference.value();
    let t = n as f64 * dt;
    let ground = GroundOutput {
        band_hz: bands.iter().map(|b| b.centre).collect(),
        total_db: bands.iter().map(|b| crate::signal::level_db(crate::signal::band_energy(&sp, b), t, reference).max(-100.0)).collect(),
        reference_m_per_s: reference,
        ..Default::default()
    };
    let kinematic = average.map_or(Kinematic::PlaneWave, |a| Kinematic::Apart(a.clone()));
    transfer_with(s, &ground, Some(h), Some(sp), false, kinematic)?.output.floor_time_history
}

/// [`transfer`], with the ground record's padded spectrum when the caller has it, and without the
/// parts and the room's pressure unless `full`.
fn transfer_with(s: &Scenario, ground: &GroundOutput, history: Option<&TimeHistory>, spectrum: Option<fft::Spectrum>, full: bool, kinematic: Kinematic) -> Option<BuildingRun> {
    let b = s.receiver.building.as_ref()?;
    let nominal: Vec<f64> = ground.band_hz.iter().map(|&c| Band::containing(c).nominal).collect();
    let history = history.filter(|h| h.t_s.len() >= 4 && h.dt() > 0.0);
    let spectrum = spectrum.or_else(|| history.map(|h| fft::spectrum(&h.velocity_m_per_s, h.dt(), padded_len(h))));
    let c_r = surface_wave_speed(s);
    let p_per_v = physical::pressure_per_velocity(b.room.floor_area_m2, b.room.radiation_efficiency, b.room.absorption());
    let room_offset = 20.0 * (ground.reference_m_per_s * p_per_v / physical::PRESSURE_REFERENCE).log10();
    let to_din = 20.0 * (ground.reference_m_per_s / 5e-8).log10();
    let mut notes = Vec::new();
    // The foundation's dynamic stiffness over the ground's bands (physical method, with a mass).
    let stiffness = match (ground.band_hz.first(), ground.band_hz.last()) {
        (Some(&lo), Some(&hi)) => foundation::stiffness_over_bands(s, lo, hi),
        _ => None,
    };
    let band_list: Vec<Band> = ground.band_hz.iter().map(|&c| Band::containing(c)).collect();
    // A map point's own average at the spectrum's bins (once for all its floor frequencies).
    let point_bins = match (&kinematic, spectrum.as_ref()) {
        (Kinematic::Apart(a), Some(sp)) if b.method == BuildingMethod::Physical => Some(std::sync::Arc::new(a.at_bins(sp.values.len(), sp.df))),
        _ => None,
    };
    let gains: Vec<(f64, Gain)> = b
        .floor_frequencies()
        .into_iter()
        .map(|fe| {
            let g = match b.method {
                BuildingMethod::Physical => {
                    let g = Gain::Physical { c_r, width: b.footprint.width_m, f0: fe, zeta: b.floor_damping_ratio, foundation: stiffness.clone(), mass_per_area: b.footprint.mass_per_area_kg_m2, kinematic: kinematic.clone() };
                    match spectrum.as_ref().filter(|sp| sp.df > 0.0) {
                        // Shared across calls only where the gain is the scenario's alone (the
                        // plane wave, or a map point's average applied apart).
                        Some(sp) => {
                            // df to 12 digits: records of one length differ in their last bits.
                            let apart = matches!(kinematic, Kinematic::Apart(_));
                            let key = (!matches!(kinematic, Kinematic::Average(_))).then(|| serde_json::to_string(&(b, fe, c_r, &s.soil, s.soil_base, ground.band_hz.first(), ground.band_hz.last(), sp.values.len(), format!("{:.12e}", sp.df), apart)).ok()).flatten();
                            let table = tabulated(g, sp.values.len(), sp.df, key, &band_list);
                            match (&kinematic, &point_bins) {
                                (Kinematic::Apart(a), Some(bins)) => Gain::Averaged(Box::new(table), a.clone(), bins.clone()),
                                _ => table,
                            }
                        }
                        None => match &kinematic {
                            Kinematic::Apart(a) => Gain::Averaged(Box::new(g), a.clone(), Default::default()),
                            _ => g,
                        },
                    }
                }
                _ => Gain::Bands(
                    nominal
                        .iter()
                        .map(|&n| {
                            let (a, f) = table_steps(b, fe, n);
                            (10f64.powf(a / 20.0), 10f64.powf(f / 20.0))
                        })
                        .collect(),
                    ground.band_hz.iter().map(|&c| Band::containing(c).upper).collect(),
                ),
            };
            (fe, g)
        })
        .collect();
    // |S_k|² once for every case's band steps.
    let power: Vec<f64> = spectrum.as_ref().map_or_else(Vec::new, |sp| sp.values.iter().map(|v| v.norm_sqr()).collect());
    let cases: Vec<FloorCase> = gains
        .iter()
        .map(|(fe, g)| {
            let (foundation_step_db, floor_step_db): (Vec<f64>, Vec<f64>) = match g {
                Gain::Bands(v, _) => v.iter().map(|&(a, f)| (20.0 * a.log10(), 20.0 * f.log10())).unzip(),
                Gain::Physical { .. } | Gain::PerBin(..) | Gain::Averaged(..) => band_list.iter().map(|band| physical_band_steps(g, band, spectrum.as_ref(), &power)).unzip(),
            };
            let foundation_db: Vec<f64> = ground.total_db.iter().zip(&foundation_step_db).map(|(l, a)| l + a).collect();
            let floor_db: Vec<f64> = foundation_db.iter().zip(&floor_step_db).map(|(l, f)| l + f).collect();
            let room_db: Vec<f64> = floor_db.iter().map(|l| l + room_offset).collect();
            let room_a: Vec<f64> = room_db.iter().zip(&ground.band_hz).map(|(l, &f)| l + physical::a_weighting_db(f)).collect();
            let din_levels: Vec<f64> = floor_db.iter().map(|l| l + to_din).collect();
            FloorCase {
                floor_natural_frequency_hz: *fe,
                foundation_step_db,
                floor_step_db,
                foundation_db,
                room_la_eq_db: crate::signal::energy_sum_db(&room_a),
                room_db,
                din_clause_7: din45672::clause_seven(&nominal, &din_levels),
                floor_db,
            }
        })
        .collect();
    let worst_case = cases.iter().enumerate().max_by(|a, b| a.1.din_clause_7.kb_fmax.total_cmp(&b.1.din_clause_7.kb_fmax)).map_or(0, |(i, _)| i);
    let (floor_time_history, pressure_a_pa) = match (history, spectrum.as_ref(), gains.get(worst_case)) {
        (Some(h), Some(sp), Some((_, g))) => {
            let (th, p) = floor_history(h, sp, g, p_per_v, full);
            (Some(th), p)
        }
        _ => {
            notes.push("no ground time history: the building gives band levels only".to_string());
            (None, Vec::new())
        }
    };
    if cases.len() > 1 {
        notes.push(format!(
            "E DIN 45672-3 §5.4.4: one prediction per possible floor natural frequency ({} Hz); the floor history and the verdicts are the worst case's ({} Hz), never the envelope",
            cases.iter().map(|c| crate::format::sig(c.floor_natural_frequency_hz, 3)).collect::<Vec<_>>().join(", "),
            crate::format::sig(cases[worst_case].floor_natural_frequency_hz, 3)
        ));
    }
    if b.method == BuildingMethod::Physical {
        notes.push(match &kinematic {
            Kinematic::Average(a) | Kinematic::Apart(a) => format!(
                "physical: the free-field transfer of a load at the crossing averaged over the footprint with its phase (in closed form across and along the track, {}{}), applied to the whole free-field spectrum",
                if a.computed == a.f_hz.len() { format!("at each of the {} frequencies", a.computed) } else { format!("at {} of {} frequencies, cubic in ln f between", a.computed, a.f_hz.len()) },
                if a.clipped { "; the footprint's part nearer the track than half the receiver distance left out" } else { "" }
            ),
            Kinematic::PlaneWave => "physical: kinematic interaction by the plane wave's sin(kW/2)/(kW/2) across the footprint at the top layer's Rayleigh speed (no ground field at hand; a run averages the ground's field)".to_string(),
        });
    }
    notes.extend(method_notes(b));
    let la_eq_db = cases.get(worst_case).map_or(f64::NAN, |c| c.room_la_eq_db);
    Some(BuildingRun {
        output: BuildingOutput {
            method: method_key(b.method).to_string(),
            method_source: method_source(b),
            band_hz: ground.band_hz.clone(),
            free_field_db: ground.total_db.clone(),
            reference_m_per_s: ground.reference_m_per_s,
            cases,
            worst_case,
            floor_time_history,
            ground_borne_noise: GroundBorneNoise { la_eq_db, ..Default::default() },
            notes,
        },
        pressure_a_pa,
    })
}

/// Fewer bins than this in a band, and its steps are over a flat spectrum instead of the record's.
const BINS_PER_BAND: f64 = 4.0;

/// The physical method's band steps (foundation, floor) [dB]: energy ratios of the spectrum's band
/// through the transfer, or of a spectrum flat across the band without one; `power` is |S_k|² of
/// the spectrum (made once for all the cases).
fn physical_band_steps(g: &Gain, band: &Band, spectrum: Option<&fft::Spectrum>, power: &[f64]) -> (f64, f64) {
    let mut e = [0.0; 3];
    if let Some(s) = spectrum.filter(|s| s.df > 0.0 && (band.upper - band.lower) / s.df >= BINS_PER_BAND) {
        for (k, w) in crate::signal::levels::interval_bins(s.values.len(), s.df, band.lower, band.upper) {
            let p = power.get(k).copied().unwrap_or_else(|| s.values[k].norm_sqr());
            let (a, t) = g.at_bin(k, s.frequency(k));
            e[0] += p * w;
            e[1] += p * w * a.norm_sqr();
            e[2] += p * w * t.norm_sqr();
        }
    }
    if !(e[0] > 0.0) {
        let narrow = |g: &Gain| match g {
            Gain::PerBin(table, ..) => table.narrow.iter().find(|(lower, _)| *lower == band.lower).map(|&(_, steps)| steps),
            _ => None,
        };
        match g {
            Gain::Averaged(inner, a, _) => {
                // A map point's own average at the band's centre: too narrow a band for A to change
                // across it (a few bins, at the lowest frequencies, where A is near 1 and smooth).
                if let Some((foundation, floor)) = narrow(inner) {
                    return (foundation + 20.0 * a.at(band.centre).norm().log10(), floor);
                }
            }
            _ => {
                if let Some(steps) = narrow(g) {
                    return steps;
                }
            }
        }
        return flat_band_steps(g, band);
    }
    let [e0, e1, e2] = e;
    (db(e1 / e0), db(e2 / e1))
}

/// The band steps (foundation, floor) [dB] of `g` over a spectrum flat across the band (64 points).
fn flat_band_steps(g: &Gain, band: &Band) -> (f64, f64) {
    let n = 64;
    let (mut e1, mut e2) = (0.0, 0.0);
    for i in 0..n {
        let (a, t) = g.at(band.lower + (band.upper - band.lower) * (i as f64 + 0.5) / n as f64);
        e1 += a.norm_sqr();
        e2 += t.norm_sqr();
    }
    (db(e1 / n as f64), db(e2 / e1))
}

/// Length of the spectrum: the record plus 1 s for the floor's ringing not to wrap round.
fn padded_len(h: &TimeHistory) -> usize {
    fft::fast_length(h.t_s.len() + (1.0 / h.dt()).ceil() as usize)
}

/// The floor's time history through `g` (the ground's record with the floor's ringing after it: 1 s
/// longer, see [`padded_len`]), and the room's A-weighted sound pressure history [Pa].
fn floor_history(h: &TimeHistory, sp: &fft::Spectrum, g: &Gain, p_per_v: f64, full: bool) -> (TimeHistory, Vec<f64>) {
    let n_pad = 2 * (sp.values.len() - 1);
    let gains = g.floor_at_bins(sp.values.len(), sp.df);
    let through = |x: &fft::Spectrum, extra: &dyn Fn(f64) -> Complex64| -> Vec<f64> {
        fft::inverse_of(x.values.iter().zip(&gains).enumerate().map(|(k, (v, g))| v * (g * extra(sp.frequency(k)))), x.df, n_pad)
    };
    let one = |_: f64| Complex64::new(1.0, 0.0);
    let velocity = through(sp, &one);
    // The assessment derives its own acceleration: a map's point needs none.
    let acceleration = if full { through(sp, &|f| Complex64::new(0.0, 2.0 * std::f64::consts::PI * f)) } else { Vec::new() };
    // The parts and the room's pressure only where they are kept (not for a map's point metric).
    let part = |x: &[f64]| if full && !x.is_empty() { through(&fft::spectrum(x, h.dt(), n_pad), &one) } else { Vec::new() };
    let (quasi_static, dynamic) = (part(&h.quasi_static_m_per_s), part(&h.dynamic_m_per_s));
    let pressure = if full { through(sp, &|f| physical::a_weighting(f) * p_per_v) } else { Vec::new() };
    (
        TimeHistory {
            // The ground's times, then on at its step: the floor's `dt()` is the ground's, bit
            // for bit, so that the assessment shares the ground's weighting tables.
            t_s: h.t_s.iter().copied().chain((h.t_s.len()..n_pad).map(|i| h.t_s[0] + i as f64 * h.dt())).take(n_pad).collect(),
            velocity_m_per_s: velocity,
            quasi_static_m_per_s: quasi_static,
            dynamic_m_per_s: dynamic,
            plain_line_m_per_s: part(&h.plain_line_m_per_s),
            acceleration_m_per_s2: acceleration,
            band_limits_hz: h.band_limits_hz,
        },
        pressure,
    )
}

pub fn method_key(m: BuildingMethod) -> &'static str {
    match m {
        BuildingMethod::Din45672_3 => "din45672_3",
        BuildingMethod::Fta => "fta",
        BuildingMethod::Physical => "physical",
    }
}

fn method_source(b: &Building) -> String {
    match (b.method, b.din_route, b.fta_analysis) {
        (BuildingMethod::Din45672_3, DinRoute::ViaFoundation, _) => "E DIN 45672-3:2023-02 Annex A: ground → foundation Table A.3/A.4 (mean), foundation → floor Table A.5/A.6 (mean) against f/f_e".into(),
        (BuildingMethod::Din45672_3, DinRoute::Direct, _) => "E DIN 45672-3:2023-02 Annex A: ground → floor Table A.1/A.2 by the floor natural frequency".into(),
        (BuildingMethod::Fta, _, FtaAnalysis::General) => "FTA 2018 §6.4 general assessment: coupling by building type, floor-to-floor attenuation, +6 dB floor/wall/ceiling amplification".into(),
        (BuildingMethod::Fta, _, FtaAnalysis::Detailed) => "FTA 2018 detailed analysis: Nelson (1987) frequency-dependent coupling loss, floor-to-floor attenuation, +6 dB amplification".into(),
        (BuildingMethod::Physical, _, _) => "physical: the free-field motion averaged over the footprint with its phase (kinematic interaction), the building's mass on the footprint's dynamic stiffness K(ω) from the layered soil's G_zz (K/(K − ω²M)), floor as a damped oscillator T = (1 + 2iζr)/(1 − r² + 2iζr)".into(),
    }
}

fn method_notes(b: &Building) -> Vec<String> {
    let mut n = vec!["room sound: the floor radiates W = ρc S σ v², the diffuse field p² = 4ρcW/A (Sabine A = 0.161 V/T60 unless given)".to_string()];
    match b.method {
        BuildingMethod::Din45672_3 => {
            n.push("E DIN 45672-3 tables cover 4–250 Hz (ground → foundation to 80 Hz, 0 dB above); bands outside take the nearest tabulated value; the tables' means, not their deviations".into());
        }
        BuildingMethod::Fta => n.push("FTA: the same storey attenuation and +6 dB in every band; the detailed curves are held beyond 5 and 315 Hz".into()),
        BuildingMethod::Physical if b.foundation == crate::scenario::Foundation::Piles => {
            n.push("physical: foundation `piles` is not modelled: the footprint is taken as a surface foundation on the top soil layer (no pile-group stiffness, no load transfer to depth)".into());
            n.push("physical: the footprint's K(ω) is that of a uniform load's mean displacement (not a rigid slab's), the mass rigid on it; one floor mode".into());
        }
        BuildingMethod::Physical => n.push(
            "physical: the footprint's K(ω) is that of a uniform load's mean displacement (not a rigid slab's), the mass rigid on it; a surface foundation (no embedment, no piles, no rocking); one floor mode".into(),
        ),
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{Foundation, FloorKind};

    fn housed(b: Building) -> Scenario {
        let mut s = Scenario::default();
        s.receiver.building = Some(b);
        s
    }

    /// A ground output with a tone of 1 mm/s at `f` Hz over 4 s.
    fn tone_ground(f: f64) -> GroundOutput {
        let dt = 1e-3;
        let t: Vec<f64> = (0..4000).map(|i| i as f64 * dt).collect();
        let v: Vec<f64> = t.iter().map(|t| 1e-3 * (2.0 * std::f64::consts::PI * f * t).sin()).collect();
        let bands = crate::signal::third_octave_bands(4.0, 250.0);
        GroundOutput {
            band_hz: bands.iter().map(|b| b.centre).collect(),
            total_db: vec![80.0; bands.len()],
            reference_m_per_s: 1e-9,
            time_history: Some(TimeHistory { t_s: t, velocity_m_per_s: v.clone(), quasi_static_m_per_s: v, dynamic_m_per_s: Vec::new(), acceleration_m_per_s2: Vec::new(), band_limits_hz: [3.5, 280.0], ..Default::default() }),
            ..Default::default()
        }
    }

    /// The tabulated gain is the gain, bit for bit, at the bins and between them, and a second
    /// table with the same key is the cached one.
    #[test]
    fn the_tabulated_gain_is_the_gain() {
        let s = housed(Building { method: BuildingMethod::Physical, ..Default::default() });
        let b = s.receiver.building.as_ref().unwrap();
        let make = || Gain::Physical { c_r: 180.0, width: b.footprint.width_m, f0: 20.0, zeta: 0.05, foundation: foundation::stiffness_for(&s, 3.5, 280.0), mass_per_area: b.footprint.mass_per_area_kg_m2, kinematic: Kinematic::PlaneWave };
        let df = 0.125;
        let key = Some("the_tabulated_gain_is_the_gain".to_string());
        let bands = crate::signal::third_octave_bands(1.0, 250.0);
        let (t, direct) = (tabulated(make(), 4000, df, key.clone(), &bands), make());
        for f in [0.0, 0.125, 3.5, 19.875, 20.0, 123.375, 499.875, 0.3, 20.01, 600.0] {
            assert_eq!(t.at(f), direct.at(f), "{f} Hz");
        }
        // The bands narrower than 4 bins (0.5 Hz at df = 0.125 Hz: 1 … 2 Hz) carry their flat
        // steps, the same as made afresh.
        let Gain::PerBin(table, ..) = &t else { panic!("not tabulated") };
        let narrow: Vec<f64> = table.narrow.iter().map(|(lower, _)| Band::containing(*lower * 1.05).nominal).collect();
        assert_eq!(narrow, [1.0, 1.25, 1.6, 2.0]);
        for (lower, steps) in &table.narrow {
            let band = bands.iter().find(|b| b.lower == *lower).unwrap();
            assert_eq!(*steps, flat_band_steps(&direct, band));
            assert_eq!(physical_band_steps(&t, band, None, &[]), *steps);
        }
        let (Gain::PerBin(a, ..), Gain::PerBin(b, ..)) = (&t, &tabulated(make(), 4000, df, key, &bands)) else { panic!("not tabulated") };
        assert!(std::sync::Arc::ptr_eq(a, b));
    }

    /// The table methods' floor gain walked along the bins is the gain searched at each bin.
    #[test]
    fn the_walked_band_gains_are_the_searched_ones() {
        let s = housed(Building { foundation: Foundation::Basement, floor: FloorKind::Concrete, floor_natural_frequency_hz: 20.0, ..Default::default() });
        let bands = crate::signal::third_octave_bands(4.0, 250.0);
        let b = s.receiver.building.as_ref().unwrap();
        let g = Gain::Bands(bands.iter().map(|band| table_steps(b, 20.0, band.nominal)).map(|(a, f)| (10f64.powf(a / 20.0), 10f64.powf(f / 20.0))).collect(), bands.iter().map(|band| band.upper).collect());
        for df in [0.0937, 0.5, 1.0, 3.3] {
            let walked = g.floor_at_bins(400, df);
            for (k, w) in walked.iter().enumerate() {
                assert_eq!(*w, g.at_bin(k, k as f64 * df).1, "bin {k}, df {df}");
            }
        }
        assert!(g.floor_at_bins(400, 1.0).windows(2).any(|w| w[0] != w[1]), "the gain changes between bands");
    }

    #[test]
    fn a_table_method_adds_its_steps_to_the_free_field_bands() {
        let s = housed(Building { foundation: Foundation::Basement, floor: FloorKind::Concrete, floor_natural_frequency_hz: 20.0, ..Default::default() });
        let g = tone_ground(40.0);
        let out = transfer(&s, &g).unwrap().output;
        let c = &out.cases[0];
        let i40 = g.band_hz.iter().position(|&f| Band::containing(f).nominal == 40.0).unwrap();
        // Table A.3 at 40 Hz: −7.4 dB; Table A.5 at f/f_e = 2: 3.27 dB.
        assert!((c.foundation_step_db[i40] + 7.4).abs() < 1e-12 && (c.floor_step_db[i40] - 3.27).abs() < 1e-12);
        assert!((c.floor_db[i40] - (80.0 - 7.4 + 3.27)).abs() < 1e-12);
        // The tone's amplitude in the middle of the floor record: 1 mm/s × 10^((−7.4 + 3.27)/20), to
        // the 1.4 % that the switched tone's spectral tails, given the neighbouring bands' gains, add.
        let h = out.floor_time_history.unwrap();
        let peak = h.velocity_m_per_s[1000..3000].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!((peak / (1e-3 * 10f64.powf((-7.4 + 3.27) / 20.0)) - 1.0).abs() < 0.02, "{peak}");
    }

    #[test]
    fn the_physical_method_passes_a_tone_through_the_closed_form_transfer() {
        let b = Building { method: BuildingMethod::Physical, floor_natural_frequency_hz: 25.0, floor_damping_ratio: 0.05, ..Default::default() };
        let s = housed(b.clone());
        let out = transfer(&s, &tone_ground(25.0)).unwrap().output;
        let c_r = s.soil[0].rayleigh_wave_speed();
        let (_, t) = physical::transfer(25.0, c_r, b.footprint.width_m, 25.0, 0.05);
        let bands = crate::signal::third_octave_bands(4.0, 250.0);
        let k = foundation::stiffness_for(&s, bands[0].lower, bands[bands.len() - 1].upper).unwrap();
        let t = t * k.response(25.0, b.footprint.mass_per_area_kg_m2);
        let h = out.floor_time_history.unwrap();
        // After the ringing in (≈ 5/(ζω) = 0.6 s), the steady amplitude is |T·sinc·K/(K − ω²M)|.
        let peak = h.velocity_m_per_s[2000..3500].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!((peak / (1e-3 * t.norm()) - 1.0).abs() < 0.01, "{peak} against {}", 1e-3 * t.norm());
    }

    #[test]
    fn every_floor_frequency_is_a_case_and_the_worst_is_kept() {
        let s = housed(Building { floor: FloorKind::Timber, foundation: Foundation::GroundFloor, floor_natural_frequency_hz: 12.5, floor_natural_frequencies_hz: vec![40.0, 12.5], ..Default::default() });
        let mut g = tone_ground(40.0);
        // Free-field energy in the 40 Hz band only.
        g.total_db = g.band_hz.iter().map(|&f| if Band::containing(f).nominal == 40.0 { 80.0 } else { -100.0 }).collect();
        let out = transfer(&s, &g).unwrap().output;
        assert_eq!(out.cases.len(), 2);
        // The floor resonance on the tone gives the higher KB_Fmax.
        assert_eq!(out.cases[out.worst_case].floor_natural_frequency_hz, 40.0);
        assert!(out.notes.iter().any(|n| n.contains("never the envelope")));
    }

    #[test]
    fn validation_names_the_building_fields() {
        let s = housed(Building { foundation: Foundation::Piles, floor_damping_ratio: 2.0, ..Default::default() });
        let e = s.validate();
        assert!(e.iter().any(|e| e.path == "receiver.building.foundation"), "{e:?}");
        assert!(e.iter().any(|e| e.path == "receiver.building.floor_damping_ratio" && e.reason.contains("must be between")), "{e:?}");
        let direct = housed(Building { din_route: DinRoute::Direct, floor_natural_frequency_hz: 18.0, ..Default::default() });
        assert!(direct.validate().iter().any(|e| e.path == "receiver.building.floor_natural_frequency_hz" && e.reason.contains("columns")));
        let bad = r#"{"receiver": {"building": {"method": "fta", "colour": 1}}}"#;
        assert!(Scenario::parse_valid(bad).is_err());
    }

    #[test]
    fn a_building_travels_in_the_share_link() {
        for p in &presets::BUILDING_PRESETS {
            let s = housed((p.building)());
            assert!(s.validate().is_empty(), "{}", p.key);
            let link = crate::scenario::share::encode(&s).unwrap();
            assert_eq!(crate::scenario::share::decode(&link).unwrap(), s, "{}", p.key);
        }
    }

    /// Every method at the corners of the building's bounds gives finite steps and a finite floor
    /// record (no panic, no NaN from a bound the validation accepts).
    #[test]
    fn the_bounds_corners_give_finite_floors() {
        use crate::scenario::{FtaBuilding, Room};
        let g = tone_ground(31.5);
        for method in [BuildingMethod::Din45672_3, BuildingMethod::Fta, BuildingMethod::Physical] {
            for (fe, zeta, storey, lo) in [(4.0, 0.005, 0, true), (100.0, 0.5, 50, false)] {
                let b = Building {
                    method,
                    floor_natural_frequency_hz: fe,
                    floor_damping_ratio: zeta,
                    storey,
                    fta_building: FtaBuilding::FoundationInRock,
                    fta_analysis: if lo { FtaAnalysis::General } else { FtaAnalysis::Detailed },
                    room: if lo {
                        Room { volume_m3: 5.0, reverberation_time_s: 5.0, absorption_m2: Some(0.5), floor_area_m2: 2000.0, radiation_efficiency: 2.0 }
                    } else {
                        Room { volume_m3: 5000.0, reverberation_time_s: 0.1, absorption_m2: None, floor_area_m2: 2.0, radiation_efficiency: 0.01 }
                    },
                    footprint: crate::scenario::Footprint { length_m: if lo { 1.0 } else { 200.0 }, width_m: if lo { 1.0 } else { 200.0 }, mass_per_area_kg_m2: if lo { 0.0 } else { 5e4 } },
                    ..Default::default()
                };
                let s = housed(b);
                assert!(s.validate().is_empty(), "{method:?} {fe}: {:?}", s.validate());
                let out = transfer(&s, &g).unwrap().output;
                let c = &out.cases[0];
                assert!(c.floor_db.iter().chain(&c.room_db).all(|v| v.is_finite()), "{method:?} {fe}");
                assert!(out.floor_time_history.unwrap().velocity_m_per_s.iter().all(|v| v.is_finite()), "{method:?} {fe}");
                assert!(floor_history_at(&s, g.time_history.as_ref().unwrap(), None).is_some());
            }
        }
    }
}
