//! Uploaded data as the user gave it: how a force-history file was read (separator, decimal comma),
//! its key numbers, and plausibility checks against the scenario it will drive (units, sign, time
//! unit), each with a one-click fix where the intent is obvious. Likewise for uploaded profile
//! points. Plain arithmetic on the input, no physics: the app shows these before anything runs.

use super::{ForceHistory, Scenario};
use crate::error::FieldError;

/// A force history read from text, with how it was read.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceCsv {
    pub history: ForceHistory,
    /// The column separators met, named for a user ("comma", "semicolon", "tab", "spaces").
    pub separators: Vec<&'static str>,
    /// Whether numbers were written with a decimal comma.
    pub decimal_comma: bool,
    /// Header and comment lines skipped.
    pub skipped: usize,
}

impl ForceCsv {
    /// One sentence on how the file was read.
    pub fn note(&self) -> String {
        let n = self.history.time.len();
        let mut s = format!("{n} rows read; columns separated by {}", if self.separators.is_empty() { "—".into() } else { self.separators.join(" and ") });
        if self.decimal_comma {
            s.push_str("; decimal comma");
        }
        if self.skipped > 0 {
            s.push_str(&format!("; {} header or comment line{} skipped", self.skipped, if self.skipped == 1 { "" } else { "s" }));
        }
        s
    }
}

/// How one line of numbers was written, and the numbers read from its start.
#[derive(Debug, Clone, PartialEq)]
pub struct NumberRow {
    /// The leading fields that are numbers, in order.
    pub values: Vec<f64>,
    /// The column separator, named for a user ("comma", "semicolon", "tab", "spaces"; "" for one field).
    pub separator: &'static str,
    /// Whether the comma was the decimal separator.
    pub decimal_comma: bool,
    /// The first field after them that is not a number: (column from 1, the field).
    pub rest: Option<(usize, String)>,
}

fn number(field: &str, decimal_comma: bool) -> Option<f64> {
    let t = field.trim();
    let v = if decimal_comma { t.replace(',', ".").parse::<f64>().ok() } else { t.parse::<f64>().ok() };
    v.filter(|v| v.is_finite())
}

/// Whether a field could be a number written with either decimal separator.
fn numeric_like(w: &str) -> bool {
    w.chars().any(|c| c.is_ascii_digit()) && w.chars().all(|c| c.is_ascii_digit() || matches!(c, '+' | '-' | '.' | ',' | 'e' | 'E'))
}

/// The numbers at the start of one line of an upload: the project's one reader of numeric text
/// (force histories, slice and wheel profiles, the .slcs header). Columns are separated by `;` or a
/// tab (then a comma in a number is decimal), by spaces (likewise: `12,5 3,1` is 12.5 and 3.1), or
/// by commas (`12, 5` and `12,5` are two numbers). Four comma-separated numbers are refused as
/// ambiguous (two decimal-comma numbers, or four columns). The separator is decided on the leading
/// numeric fields, so trailing words (a header's labels) do not change it.
pub fn read_numbers(line: &str) -> Result<NumberRow, String> {
    let line = line.trim();
    let (fields, separator, decimal_comma): (Vec<&str>, &'static str, bool) = if line.contains([';', '\t']) {
        let sep = if line.contains(';') { "semicolon" } else { "tab" };
        let fields: Vec<&str> = line.split([';', '\t']).map(str::trim).filter(|f| !f.is_empty()).collect();
        let dc = fields.iter().take_while(|f| numeric_like(f)).any(|f| f.contains(','));
        (fields, sep, dc)
    } else {
        let words: Vec<&str> = line.split_whitespace().collect();
        let lead = words.iter().take_while(|w| numeric_like(w.trim_matches(','))).count();
        let run = &words[..lead];
        if run.len() >= 2 && !run.iter().any(|w| w.starts_with(',') || w.ends_with(',')) {
            let dc = run.iter().any(|w| w.contains(','));
            (words, "spaces", dc)
        } else if run.iter().any(|w| w.contains(',')) {
            let joined = run.join(" ");
            let fields: Vec<&str> = joined.split(',').map(str::trim).filter(|f| !f.is_empty()).collect();
            if fields.len() == 4 && fields.iter().all(|f| number(f, false).is_some()) {
                return Err(format!(
                    "`{line}` has 4 comma-separated numbers: if the comma is the decimal separator, separate the columns with `;` or a tab"
                ));
            }
            let n = fields.len();
            let values: Vec<f64> = fields.iter().map_while(|f| number(f, false)).collect();
            let rest = if values.len() < n {
                Some((values.len() + 1, fields[values.len()].to_string()))
            } else {
                words.get(lead).map(|w| (n + 1, w.to_string()))
            };
            return Ok(NumberRow { values, separator: "comma", decimal_comma: false, rest });
        } else {
            let sep = if run.len() >= 2 { "spaces" } else { "" };
            (words, sep, false)
        }
    };
    let values: Vec<f64> = fields.iter().map_while(|f| number(f, decimal_comma)).collect();
    let rest = fields.get(values.len()).map(|f| (values.len() + 1, f.to_string()));
    Ok(NumberRow { values, separator, decimal_comma, rest })
}

/// The numbers at the start of a line followed by words (a keyword file's line, e.g. the .slcs
/// header `0.000  1000.0  U_OFFSET [usr], S_SCALE [mm/usr]`): [`read_numbers`] of the leading
/// fields that look like numbers.
pub fn leading_numbers(line: &str) -> Result<Vec<f64>, String> {
    let lead: Vec<&str> = line.split_whitespace().take_while(|w| numeric_like(w.trim_matches(','))).collect();
    Ok(read_numbers(&lead.join(" "))?.values)
}

/// One row of a numeric table: exactly the numbers of the line (at least `columns`), or `Ok(None)`
/// for a line without a leading number (a header, where the caller allows one). A refusal names the
/// line (from 1) and the column.
pub fn table_row(line_number: usize, line: &str, columns: usize) -> Result<Option<NumberRow>, String> {
    let row = read_numbers(line).map_err(|e| format!("line {line_number}: {e}"))?;
    if row.values.is_empty() {
        return Ok(None);
    }
    let shown = |f: &str| f.chars().take(40).collect::<String>();
    match &row.rest {
        Some((col, f)) => Err(format!("line {line_number}, column {col}: `{}` is not a number", shown(f))),
        None if row.values.len() < columns => {
            Err(format!("line {line_number}, column {}: expected {columns} numbers, got {}", row.values.len() + 1, row.values.len()))
        }
        None => Ok(Some(row)),
    }
}

/// A table of numbers read from text, with how it was read.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NumberTable {
    /// The rows, each with at least the columns asked for.
    pub rows: Vec<Vec<f64>>,
    /// The column separators met, named for a user.
    pub separators: Vec<&'static str>,
    /// Whether numbers were written with a decimal comma.
    pub decimal_comma: bool,
    /// Header and comment lines skipped.
    pub skipped: usize,
}

impl NumberTable {
    /// How the table was written, for a note ("columns separated by semicolon; decimal comma").
    pub fn how_read(&self) -> String {
        let mut s = format!("columns separated by {}", if self.separators.is_empty() { "—".into() } else { self.separators.join(" and ") });
        if self.decimal_comma {
            s.push_str("; decimal comma");
        }
        s
    }
}

/// Reads a table of at least `columns` numbers per row with [`read_numbers`]: text from any of
/// `comment` to the end of a line is dropped, header lines before the first row are skipped, and
/// any other line that is not such a row is refused as `line N, column C: reason`.
pub fn read_table(text: &str, columns: usize, comment: &[char]) -> Result<NumberTable, String> {
    let mut out = NumberTable::default();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.split(comment).next().unwrap_or("").trim();
        if line.is_empty() {
            out.skipped += usize::from(!raw.trim().is_empty());
            continue;
        }
        match table_row(n + 1, line, columns)? {
            Some(row) => {
                if !out.separators.contains(&row.separator) && !row.separator.is_empty() {
                    out.separators.push(row.separator);
                }
                out.decimal_comma |= row.decimal_comma;
                out.rows.push(row.values);
            }
            None if out.rows.is_empty() => out.skipped += 1, // a header
            None => {
                let shown: String = line.chars().take(60).collect();
                return Err(format!("line {}, column 1: expected {columns} numbers, got `{shown}`", n + 1));
            }
        }
    }
    Ok(out)
}

/// Reads `t, F` rows (seconds, newtons) with [`read_table`]: the separator (comma, semicolon, tab
/// or spaces) and a decimal comma are detected per line; header lines before the first row and `#`
/// comments are skipped.
pub fn read_force_csv(text: &str) -> Result<ForceCsv, FieldError> {
    let table = read_table(text, 2, &['#']).map_err(|e| FieldError::new("imported_force", e))?;
    let (time, force) = table.rows.iter().map(|r| (r[0], r[1])).unzip();
    Ok(ForceCsv { history: ForceHistory { time, force }, separators: table.separators, decimal_comma: table.decimal_comma, skipped: table.skipped })
}

/// Reads a measured roughness spectrum, `wavelength [m], level [dB re 1 µm]` rows (EN 15610 style,
/// one-third-octave bands, in either order) with [`read_table`], into `excitation.roughness`
/// (longest wavelength first; validation bounds it). A line that is not a row, a file without
/// rows or with more than [`MAX_MEASURED_BANDS`](super::excitation::MAX_MEASURED_BANDS), and a
/// wavelength given twice are refused as `excitation.roughness: reason`.
pub fn read_roughness_csv(text: &str) -> Result<crate::scenario::Roughness, FieldError> {
    let refuse = |e: String| FieldError::new("excitation.roughness", e);
    let table = read_table(text, 2, &['#']).map_err(refuse)?;
    let max = super::excitation::MAX_MEASURED_BANDS;
    match table.rows.len() {
        0 => return Err(refuse("no rows of `wavelength [m], level [dB re 1 µm]`".into())),
        n if n > max => return Err(refuse(format!("{n} rows: at most {max} one-third-octave bands"))),
        _ => {}
    }
    let mut rows: Vec<(f64, f64)> = table.rows.iter().map(|r| (r[0], r[1])).collect();
    rows.sort_by(|a, b| b.0.total_cmp(&a.0));
    if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(refuse(format!("the wavelength {} m is given twice", plain(w[0].0))));
    }
    let (wavelengths_m, levels_db) = rows.into_iter().unzip();
    Ok(crate::scenario::Roughness::Measured { wavelengths_m, levels_db, long_wavelength: Default::default() })
}

/// Highest band level of a plausible rail or wheel roughness [dB re 1 µm] (100 µm rms in one
/// band): above it the levels are likely re another reference (re 1 nm reads 60 dB higher).
pub const ROUGHNESS_PLAUSIBLE_MAX_DB: f64 = 40.0;

/// A measured roughness's key numbers for a user: bands, wavelength and level ranges.
pub fn describe_roughness(r: &crate::scenario::Roughness) -> Option<String> {
    let crate::scenario::Roughness::Measured { wavelengths_m: w, levels_db: l, .. } = r else { return None };
    let (lo, hi) = l.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    Some(format!(
        "{} bands, λ = {} … {} m, levels {} … {} dB re 1 µm",
        w.len(),
        plain(w.iter().copied().fold(f64::INFINITY, f64::min)),
        plain(w.iter().copied().fold(f64::NEG_INFINITY, f64::max)),
        plain(lo),
        plain(hi)
    ))
}

/// Plausibility of a measured roughness: levels far above any rail's (another reference), and
/// wavelengths that look like millimetres (every band ≥ 1 and the longest ≥ 10: a spectrum of
/// 3.15 … 400 mm read as metres).
pub fn check_roughness(r: &crate::scenario::Roughness) -> Vec<Finding> {
    let mut out = vec![];
    let crate::scenario::Roughness::Measured { wavelengths_m: w, levels_db: l, .. } = r else { return out };
    if let Some((lambda, top)) = w.iter().zip(l).filter(|(_, l)| l.is_finite()).max_by(|a, b| a.1.total_cmp(b.1)) {
        if *top > ROUGHNESS_PLAUSIBLE_MAX_DB {
            out.push(Finding {
                message: format!(
                    "The highest level, {} dB re 1 µm at λ = {} m, is above {} dB (100 µm rms in one band), far above the ISO 3095 limit: are the levels re 1 µm? (re 1 nm they read 60 dB higher.)",
                    plain(*top),
                    plain(*lambda),
                    plain(ROUGHNESS_PLAUSIBLE_MAX_DB)
                ),
                fix: None,
            });
        }
    }
    let (lo, hi) = w.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    if lo >= 1.0 && hi >= 10.0 {
        out.push(Finding {
            message: format!(
                "The wavelengths run from {} to {} m: a rail-roughness survey's bands lie between millimetres and about a metre; are they in mm? Divide them by 1000.",
                plain(lo),
                plain(hi)
            ),
            fix: None,
        });
    }
    out
}

/// The key numbers of a force history.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceStats {
    pub samples: usize,
    pub start_s: f64,
    pub end_s: f64,
    pub duration_s: f64,
    /// Median time step [s] and the sampling rate it means [Hz].
    pub step_s: f64,
    pub sampling_hz: f64,
    /// Largest and smallest force [N].
    pub peak_n: f64,
    pub min_n: f64,
    /// Mean force over the record [N]: about the static wheel load for a passage.
    pub mean_n: f64,
}

/// The key numbers of `h`; `None` for fewer than two finite samples.
pub fn force_stats(h: &ForceHistory) -> Option<ForceStats> {
    let n = h.time.len().min(h.force.len());
    if n < 2 || h.time[..n].iter().chain(&h.force[..n]).any(|v| !v.is_finite()) {
        return None;
    }
    let mut steps: Vec<f64> = h.time[..n].windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let step = steps[steps.len() / 2];
    let f = &h.force[..n];
    Some(ForceStats {
        samples: n,
        start_s: h.time[0],
        end_s: h.time[n - 1],
        duration_s: h.time[n - 1] - h.time[0],
        step_s: step,
        sampling_hz: if step > 0.0 { 1.0 / step } else { f64::INFINITY },
        peak_n: f.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        min_n: f.iter().copied().fold(f64::INFINITY, f64::min),
        mean_n: f.iter().sum::<f64>() / n as f64,
    })
}

/// A one-click correction of an uploaded force history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ForceFix {
    /// Multiply every force by this factor (units, sign).
    ScaleForce(f64),
    /// Multiply every time by this factor (ms → s).
    ScaleTime(f64),
    /// Add this force to every sample [N] (a dynamic increment without the static load).
    AddForce(f64),
}

impl ForceFix {
    pub fn apply(self, h: &mut ForceHistory) {
        match self {
            ForceFix::ScaleForce(k) => h.force.iter_mut().for_each(|f| *f *= k),
            ForceFix::ScaleTime(k) => h.time.iter_mut().for_each(|t| *t *= k),
            ForceFix::AddForce(f) => h.force.iter_mut().for_each(|x| *x += f),
        }
    }

    /// The button's text.
    pub fn label(self) -> String {
        match self {
            ForceFix::ScaleForce(-1.0) => "Change the sign".into(),
            ForceFix::ScaleForce(k) => format!("Multiply the forces by {}", plain(k)),
            ForceFix::ScaleTime(k) if k < 1.0 => format!("Divide the times by {}", plain(1.0 / k)),
            ForceFix::ScaleTime(k) => format!("Multiply the times by {}", plain(k)),
            ForceFix::AddForce(f) => format!("Add the static load ({} kN)", plain((f / 100.0).round() / 10.0)),
        }
    }
}

/// A plausibility finding: what looks wrong, and the fix when the intent is obvious.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    pub message: String,
    pub fix: Option<ForceFix>,
}

/// A number as a user writes it: integers with thin grouping, others with four significant digits.
pub fn plain(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    if v.fract() == 0.0 && v.abs() < 1e15 {
        let digits = format!("{}", v.abs() as u64);
        let mut g = String::new();
        for (i, c) in digits.chars().enumerate() {
            if i > 0 && (digits.len() - i).is_multiple_of(3) && digits.len() > 4 {
                g.push('\u{2009}');
            }
            g.push(c);
        }
        return if v < 0.0 { format!("−{g}") } else { g };
    }
    let a = v.abs();
    let s = if !(1e-4..1e9).contains(&a) {
        format!("{v:.3e}")
    } else {
        let d = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.d$}");
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    };
    s.replacen('-', "−", 1)
}

/// How long stage 1's record of this scenario lasts [s] (lead-in, the crossing region at the
/// train's speed, lead-out) and how long the passage over the crossing region alone takes.
pub fn expected_record(s: &Scenario) -> Option<(f64, f64)> {
    let (g, d) = (&s.numerics.geometry, &s.numerics.dynamics);
    let passage = (g.x_end - g.x_start).abs() / s.speed;
    let total = d.record_duration(g.x_end - g.x_start, s.speed);
    (passage.is_finite() && passage > 0.0 && total.is_finite()).then_some((total, passage))
}

/// Where the wheel is at time `t` of a record laid out as stage 1 lays out its own: t = 0 at the
/// start of the lead-in, the wheel moving at the train speed in the running direction [m].
pub fn record_position(s: &Scenario, t: f64) -> f64 {
    let (g, d) = (&s.numerics.geometry, &s.numerics.dynamics);
    let (a, b) = (g.x_start.min(g.x_end), g.x_start.max(g.x_end));
    match s.crossing.running_direction {
        super::RunningDirection::Facing => a - s.speed * d.lead_in + s.speed * t,
        super::RunningDirection::Trailing => b + s.speed * d.lead_in - s.speed * t,
    }
}

/// Whether `ratio` is within a factor 3 of `target`.
fn near(ratio: f64, target: f64) -> bool {
    ratio > target / 3.0 && ratio < target * 3.0
}

/// Plausibility of a force history for scenario `s`: its mean against the static wheel load P0
/// (units, sign), its duration and time step against the train's passage (time unit), and its
/// sampling against stage 2's highest frequency.
pub fn check_force(h: &ForceHistory, s: &Scenario) -> Vec<Finding> {
    let mut out = vec![];
    let Some(st) = force_stats(h) else { return out };
    let p0 = s.static_wheel_load();
    if p0 > 0.0 && st.mean_n != 0.0 {
        let sign = if st.mean_n < 0.0 { -1.0 } else { 1.0 };
        let ratio = st.mean_n.abs() / p0;
        let unit = [(1e-3, 1e3, "kN"), (1e-6, 1e6, "MN"), (1e3, 1e-3, "mN")].into_iter().find(|(r, _, _)| near(ratio, *r));
        let mean = format!("mean force {} N", plain(st.mean_n.round()));
        let p0s = format!("the static wheel load P0 = {} N", plain(p0.round()));
        match (sign < 0.0, unit) {
            (false, Some((_, k, name))) => out.push(Finding {
                message: format!("The {mean} is about {} × {p0s}: the forces look like {name}; multiply by {}?", plain(ratio_round(ratio)), plain(k)),
                fix: Some(ForceFix::ScaleForce(k)),
            }),
            (true, Some((_, k, name))) => out.push(Finding {
                message: format!("The {mean} is negative and about {} × {p0s}: the forces look like {name} with compression negative; multiply by −{}?", plain(ratio_round(ratio)), plain(k)),
                fix: Some(ForceFix::ScaleForce(-k)),
            }),
            (true, None) if near(ratio, 1.0) => out.push(Finding {
                message: format!("The {mean} is negative, about −P0 ({p0s}): compression looks negative in this file; change the sign?"),
                fix: Some(ForceFix::ScaleForce(-1.0)),
            }),
            (true, None) => out.push(Finding { message: format!("The {mean} is negative: the chain expects compression positive, about {p0s}."), fix: None }),
            // A peak that in kN would be a wheel force (0.5 to 20 P0: with the static load, or a
            // dynamic increment without it) while the mean is far below P0: kN, without the static load.
            (false, None) if ratio < 0.1 && (0.5..=20.0).contains(&(st.peak_n * 1e3 / p0)) => out.push(Finding {
                message: format!(
                    "The {mean} is {} × {p0s}, but its peak, {}, read as kN is a plausible wheel force: the forces look like kN (perhaps without the static load); multiply by 1000?",
                    plain(ratio_round(ratio)),
                    plain(ratio_round(st.peak_n))
                ),
                fix: Some(ForceFix::ScaleForce(1e3)),
            }),
            // A mean far below P0 with a peak that is a wheel force once P0 is added: the dynamic
            // increment alone (the file without the static load).
            (false, None) if ratio < 0.2 && (1.2..=20.0).contains(&((st.peak_n + p0) / p0)) => out.push(Finding {
                message: format!(
                    "The {mean} is {} × {p0s}: the record looks like the dynamic force without the static load; add P0?",
                    plain(ratio_round(ratio))
                ),
                fix: Some(ForceFix::AddForce(p0)),
            }),
            (false, None) if !near(ratio, 1.0) => out.push(Finding {
                message: format!("The {mean} is {} × {p0s}: is it the force under one wheel of this vehicle?", plain(ratio_round(ratio))),
                fix: None,
            }),
            _ => {}
        }
    }
    if let Some((total, passage)) = expected_record(s) {
        let d = st.duration_s;
        let expect = format!(
            "at {} km/h the wheel crosses the crossing region in {} s (stage 1 simulates {} s)",
            plain((s.speed * 3.6 * 10.0).round() / 10.0),
            plain(passage),
            plain(total)
        );
        let scale = [(1e-3, "ms"), (1e-6, "µs")].into_iter().find(|(k, _)| d > 20.0 * total && d * k > total / 20.0 && d * k < total * 20.0);
        if let Some((k, name)) = scale {
            out.push(Finding {
                message: format!(
                    "The record lasts {} s with a step of {} s; {expect}: the times look like {name}; divide by {}?",
                    plain(d),
                    plain(st.step_s),
                    plain(1.0 / k)
                ),
                fix: Some(ForceFix::ScaleTime(k)),
            });
        } else if d < passage / 2.0 {
            out.push(Finding { message: format!("The record lasts only {} s; {expect}: is it the whole passage?", plain(d)), fix: None });
        } else if d > 50.0 * total {
            out.push(Finding { message: format!("The record lasts {} s; {expect}: are the times in seconds?", plain(d)), fix: None });
        }
    }
    let f_max = s.numerics.roughness.max_frequency;
    if st.step_s > 0.0 && st.sampling_hz < 2.0 * f_max && out.iter().all(|f| !matches!(f.fix, Some(ForceFix::ScaleTime(_)))) {
        out.push(Finding {
            message: format!(
                "Sampled at {} Hz: stage 2 goes up to {} Hz (Numerics › Highest frequency), but this record holds nothing above {} Hz.",
                plain(st.sampling_hz.round()),
                plain(f_max),
                plain((st.sampling_hz / 2.0).round())
            ),
            fix: None,
        });
    }
    out
}

fn ratio_round(r: f64) -> f64 {
    let e = 10f64.powf(r.log10().floor() - 1.0);
    (r / e).round() * e
}

/// What uploaded profile points hold: count and ranges [mm], and what looks implausible for a
/// wheel tread or a rail slice (a span that fits the other length unit).
/// `ordered`: the points should run one way across (a wheel tread); slices may hold several rails.
pub fn describe_points(points: &[[f64; 2]], what: &str, ordered: bool) -> (String, Vec<String>) {
    if points.is_empty() {
        return ("no points".into(), vec![]);
    }
    let range = |k: usize| {
        let lo = points.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min);
        let hi = points.iter().map(|p| p[k]).fold(f64::NEG_INFINITY, f64::max);
        (lo * 1e3, hi * 1e3)
    };
    let (y0, y1) = range(0);
    let (z0, z1) = range(1);
    let summary = format!(
        "{} points, y = {} … {} mm, z = {} … {} mm",
        points.len(),
        plain((y0 * 10.0).round() / 10.0),
        plain((y1 * 10.0).round() / 10.0),
        plain((z0 * 10.0).round() / 10.0),
        plain((z1 * 10.0).round() / 10.0)
    );
    let mut notes = vec![];
    let span = y1 - y0;
    if span < 1.0 {
        notes.push(format!("The {what} spans only {} mm across: were millimetres read as metres? Choose \"mm\" as the unit.", plain(span)));
    } else if span > 1000.0 {
        notes.push(format!("The {what} spans {} mm across: were metres read as millimetres? Choose \"m\" as the unit.", plain(span.round())));
    }
    if ordered && points.windows(2).any(|w| w[1][0] < w[0][0]) {
        notes.push(format!("The lateral coordinate y of the {what} goes back and forth: the profile may fold over itself."));
    }
    (summary, notes)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A passage-like record: P0 with an impact of 2.5 P0 for 4 ms, sampled at `step` over `duration`.
    fn passage(p0: f64, duration: f64, step: f64) -> ForceHistory {
        let n = (duration / step) as usize + 1;
        let time: Vec<f64> = (0..n).map(|i| i as f64 * step).collect();
        let force = time.iter().map(|t| p0 * if (t - duration / 2.0).abs() < 0.002 { 2.5 } else { 1.0 }).collect();
        ForceHistory { time, force }
    }

    fn fixes(h: &ForceHistory, s: &Scenario) -> Vec<Option<ForceFix>> {
        check_force(h, s).into_iter().map(|f| f.fix).collect()
    }

    #[test]
    fn separators_and_decimal_commas_are_detected_and_named() {
        let r = read_force_csv("t;F\n0,000;54546,5\n0,001;54600\n").unwrap();
        assert_eq!(r.history.time, vec![0.0, 0.001]);
        assert_eq!(r.history.force, vec![54546.5, 54600.0]);
        assert!(r.decimal_comma && r.separators == ["semicolon"] && r.skipped == 1, "{r:?}");
        assert!(r.note().contains("semicolon") && r.note().contains("decimal comma"), "{}", r.note());
        let r = read_force_csv("0,5 10,25\n1,5\t3\n").unwrap();
        assert_eq!((r.history.time.clone(), r.history.force.clone()), (vec![0.5, 1.5], vec![10.25, 3.0]));
        assert_eq!(r.separators, ["spaces", "tab"]);
        let r = read_force_csv("# c\n0, 1\n2,3\n").unwrap();
        assert!(!r.decimal_comma && r.separators == ["comma"], "{r:?}");
        let e = read_force_csv("0,001,54500,5\n").unwrap_err();
        assert!(e.reason.contains("line 1") && e.reason.contains("decimal separator"), "{}", e.reason);
        let e = read_force_csv("0,1\nx,y\n").unwrap_err();
        assert!(e.reason.contains("line 2"), "{}", e.reason);
    }

    /// Issue 26: one reader of numeric text for every upload. A comma next to `;`, a tab or between
    /// space-separated numbers is decimal; alone it separates columns.
    #[test]
    fn one_reader_decides_separator_and_decimal_comma() {
        let row = |l: &str| read_numbers(l).unwrap();
        for (line, values, separator, dc) in [
            ("12,5;3,1", vec![12.5, 3.1], "semicolon", true),
            ("12,5\t3,1", vec![12.5, 3.1], "tab", true),
            ("12,5 3,1", vec![12.5, 3.1], "spaces", true),
            ("  12.5   3.1  ", vec![12.5, 3.1], "spaces", false),
            ("12.5, 3.1", vec![12.5, 3.1], "comma", false),
            ("12,5", vec![12.0, 5.0], "comma", false),
            ("1.5,-2e3,7", vec![1.5, -2000.0, 7.0], "comma", false),
            ("1.5;2", vec![1.5, 2.0], "semicolon", false),
        ] {
            let r = row(line);
            assert_eq!((r.values.clone(), r.separator, r.decimal_comma, r.rest.clone()), (values, separator, dc, None), "{line}");
        }
        assert!(read_numbers("1,5,2,5").unwrap_err().contains("decimal separator"));
        assert_eq!(row("y;z [mm]").values, Vec::<f64>::new());
        assert_eq!(row("1 2 three").rest, Some((3, "three".to_string())));
        assert_eq!(leading_numbers("0.000  1000.0  U_OFFSET [usr], S_SCALE [mm/usr]").unwrap(), [0.0, 1000.0]);
        assert_eq!(leading_numbers(" 148   NSLC").unwrap(), [148.0]);
    }

    /// Headers before the first row are skipped; any other line that is not a row is refused with
    /// its line and column.
    #[test]
    fn tables_skip_headers_and_refuse_naming_line_and_column() {
        let t = read_table("y [mm]; z [mm]\n-30,0;10,0\n0;0 % centre\n", 2, &['%']).unwrap();
        assert_eq!((t.rows, t.skipped, t.decimal_comma), (vec![vec![-30.0, 10.0], vec![0.0, 0.0]], 1, true));
        let e = |text: &str| read_table(text, 2, &['#']).unwrap_err();
        assert_eq!(e("y z\n1 2\n3 x\n"), "line 3, column 2: `x` is not a number");
        assert_eq!(e("1 2\n3\n"), "line 2, column 2: expected 2 numbers, got 1");
        assert_eq!(e("1;2\nfoo;bar\n"), "line 2, column 1: expected 2 numbers, got `foo;bar`");
        assert!(e("1 2\n1,5,2,5\n").starts_with("line 2: "));
        let f = read_force_csv("t\tF\n0\t1\n0,1\t2 N\n").unwrap_err();
        assert_eq!((f.path.as_str(), f.reason.as_str()), ("imported_force", "line 3, column 2: `2 N` is not a number"));
    }

    #[test]
    fn key_numbers_of_a_record() {
        let h = passage(50e3, 1.0, 1e-4);
        let st = force_stats(&h).unwrap();
        assert_eq!(st.samples, 10001);
        assert!((st.duration_s - 1.0).abs() < 1e-9 && (st.sampling_hz - 1e4).abs() < 1e-3);
        assert_eq!(st.peak_n, 125e3);
        // The impact samples add 75 kN each: mean = 50 kN + 75 kN × impact / 10001.
        let impact = h.force.iter().filter(|f| **f > 60e3).count() as f64;
        assert!((39.0..=41.0).contains(&impact), "{impact}");
        assert!((st.mean_n - (50e3 + 75e3 * impact / 10001.0)).abs() < 1e-6, "{}", st.mean_n);
        assert!(force_stats(&ForceHistory { time: vec![0.0], force: vec![1.0] }).is_none());
    }

    #[test]
    fn a_plausible_record_has_no_findings() {
        let s = Scenario::default();
        let (total, _) = expected_record(&s).unwrap();
        assert!(check_force(&passage(s.static_wheel_load(), total, 1e-4), &s).is_empty());
    }

    #[test]
    fn units_sign_and_time_unit_are_named_with_their_fix() {
        let s = Scenario::default();
        let p0 = s.static_wheel_load();
        let (total, _) = expected_record(&s).unwrap();
        let kn = passage(p0 * 1e-3, total, 1e-4);
        let f = check_force(&kn, &s);
        assert_eq!(f.len(), 1, "{f:?}");
        assert!(f[0].message.contains("look like kN") && f[0].message.contains("multiply by 1000"), "{}", f[0].message);
        assert_eq!(f[0].fix, Some(ForceFix::ScaleForce(1000.0)));
        let mut fixed = kn.clone();
        ForceFix::ScaleForce(1000.0).apply(&mut fixed);
        assert!(check_force(&fixed, &s).is_empty());

        let negative = ForceHistory { time: (0..200).map(|i| i as f64 * total / 199.0).collect(), force: vec![-54546.0; 200] };
        let f = check_force(&negative, &s);
        assert!(f[0].message.contains("negative") && f[0].fix == Some(ForceFix::ScaleForce(-1.0)), "{f:?}");
        assert_eq!(fixes(&passage(-p0 * 1e-3, total, 1e-4), &s), vec![Some(ForceFix::ScaleForce(-1000.0))]);

        let ms = ForceHistory { time: kn.time.iter().map(|t| t * 1e3).collect(), force: vec![p0; kn.time.len()] };
        let f = check_force(&ms, &s);
        assert_eq!(f.len(), 1, "{f:?}");
        assert!(f[0].message.contains("look like ms") && f[0].message.contains("divide by 1000"), "{}", f[0].message);
        let mut fixed = ms.clone();
        f[0].fix.unwrap().apply(&mut fixed);
        assert!(check_force(&fixed, &s).is_empty(), "{:?}", check_force(&fixed, &s));

        // Issue 28: a 300 kN half-sine over 5 ms written in kN (no static load): the mean is far
        // below P0, but the peak ×1000 is a wheel force, so ×1000 is offered.
        let t: Vec<f64> = (0..=(total / 1e-4) as usize).map(|i| i as f64 * 1e-4).collect();
        let impact = ForceHistory { force: t.iter().map(|&t| if (0.1..0.105).contains(&t) { 300.0 * (std::f64::consts::PI * (t - 0.1) / 0.005).sin() } else { 0.0 }).collect(), time: t };
        let f = check_force(&impact, &s);
        assert!(f[0].message.contains("look like kN") && f[0].fix == Some(ForceFix::ScaleForce(1000.0)), "{f:?}");
        // Multiplied: the 300 kN impact without the static load; adding P0 makes it plausible.
        let mut kn_fixed = impact.clone();
        ForceFix::ScaleForce(1000.0).apply(&mut kn_fixed);
        let f = check_force(&kn_fixed, &s);
        assert!(f[0].message.contains("without the static load") && f[0].fix == Some(ForceFix::AddForce(p0)), "{f:?}");
        ForceFix::AddForce(p0).apply(&mut kn_fixed);
        assert!(check_force(&kn_fixed, &s).iter().all(|f| !f.message.contains("static wheel load")), "{:?}", check_force(&kn_fixed, &s));
        // A plausible small mean without a plausible peak keeps the question without a fix.
        let light = passage(0.5 * p0, total, 1e-4);
        assert!(check_force(&light, &s).iter().all(|f| f.fix.is_none()), "{:?}", check_force(&light, &s));

        // 1 kHz sampling cannot hold stage 2's 500 Hz and above.
        let coarse = passage(p0, total, 2e-3);
        let f = check_force(&coarse, &s);
        assert!(f.len() == 1 && f[0].message.contains("Sampled at 500 Hz") && f[0].fix.is_none(), "{f:?}");
    }

    #[test]
    fn positions_follow_stage_1_layout() {
        let s = Scenario::default();
        let g = &s.numerics.geometry;
        let t = s.numerics.dynamics.lead_in;
        assert!((record_position(&s, t) - g.x_start.min(g.x_end)).abs() < 1e-12);
        assert!((record_position(&s, t + 1.0) - record_position(&s, t) - s.speed).abs() < 1e-9);
    }

    #[test]
    fn points_say_their_ranges_and_a_suspicious_unit() {
        let pts = [[-0.06, 0.0], [0.0, 0.001], [0.05, 0.002]];
        let (summary, notes) = describe_points(&pts, "wheel", true);
        assert_eq!(summary, "3 points, y = −60 … 50 mm, z = 0 … 2 mm");
        assert!(notes.is_empty());
        let tiny: Vec<[f64; 2]> = pts.iter().map(|p| [p[0] * 1e-3, p[1] * 1e-3]).collect();
        assert!(describe_points(&tiny, "wheel", true).1[0].contains("\"mm\""));
        assert_eq!(plain(54546.0), "54\u{2009}546");
        assert_eq!(plain(-1000.0), "−1000");
        assert_eq!(plain(0.00125), "0.00125");
    }

    /// A measured roughness is read in either order and kept longest first; what is not a spectrum
    /// is refused under `excitation.roughness` with the reason.
    #[test]
    fn roughness_csv_is_read_longest_first_and_refusals_say_why() {
        let r = read_roughness_csv("wavelength [m]; level [dB re 1 um]\n0,01; -5\n0,1; 4,5\n# comment\n0,04; 1\n").unwrap();
        assert_eq!(r, crate::scenario::Roughness::Measured { wavelengths_m: vec![0.1, 0.04, 0.01], levels_db: vec![4.5, 1.0, -5.0], long_wavelength: Default::default() });
        let refused = |text: &str| read_roughness_csv(text).unwrap_err();
        let e = refused("");
        assert_eq!((e.path.as_str(), e.reason.as_str()), ("excitation.roughness", "no rows of `wavelength [m], level [dB re 1 µm]`"));
        assert_eq!(refused("0.1, 2\n0.05, x\n").reason, "line 2, column 2: `x` is not a number");
        assert_eq!(refused("0.1, 2\n0.1, 3\n").reason, "the wavelength 0.1 m is given twice");
        assert_eq!(refused("0.1\n").reason, "line 1, column 2: expected 2 numbers, got 1");
        let many: String = (0..201).map(|i| format!("{}, 0\n", 1.0 / (i + 1) as f64)).collect();
        assert_eq!(refused(&many).reason, "201 rows: at most 200 one-third-octave bands");
        let mut s = Scenario::default();
        s.excitation.roughness = Some(read_roughness_csv("0.1, 2\n0.05, 0\n").unwrap());
        assert!(s.validate().is_empty());
    }

    /// Findings: levels above 40 dB re 1 µm, wavelengths in millimetres; a survey-like spectrum
    /// (bands of the ISO 3095 limit) has none.
    #[test]
    fn implausible_roughness_is_found_and_a_plausible_one_is_not() {
        let measured = |w: Vec<f64>, l: Vec<f64>| crate::scenario::Roughness::Measured { wavelengths_m: w, levels_db: l, long_wavelength: Default::default() };
        // Three bands of the ISO 3095:2013 limit (physics-reference §14.3).
        let survey = measured(vec![0.4, 0.1, 0.00315], vec![17.1, 4.9, -11.0]);
        assert!(check_roughness(&survey).is_empty());
        assert_eq!(describe_roughness(&survey).unwrap(), "3 bands, λ = 0.00315 … 0.4 m, levels −11 … 17.1 dB re 1 µm");
        let nm = measured(vec![0.4, 0.1], vec![75.0, 60.0]);
        let f = check_roughness(&nm);
        assert_eq!(f.len(), 1);
        assert!(f[0].message.starts_with("The highest level, 75 dB re 1 µm at λ = 0.4 m, is above 40 dB"), "{}", f[0].message);
        let mm = measured(vec![400.0, 100.0, 3.15], vec![10.0, 0.0, -10.0]);
        let f = check_roughness(&mm);
        assert_eq!(f.len(), 1);
        assert!(f[0].message.starts_with("The wavelengths run from 3.15 to 400 m"), "{}", f[0].message);
        // At the edge: 40 dB is plausible, and a 1 … 5 m long-wavelength survey is metres.
        assert!(check_roughness(&measured(vec![5.0, 1.0], vec![40.0, 20.0])).is_empty());
        assert!(check_roughness(&crate::scenario::Roughness::Tone { wavelength_m: 400.0, level_db: 70.0 }).is_empty());
    }
}
