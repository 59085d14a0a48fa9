#![allow(clippy::neg_cmp_op_on_partial_ord)]

//! The evidence behind the model: a registry of checks against closed forms, independent reference
//! values and the seed paper's trends, computed through the public physics API.
//!
//! Each [`Check`] names the stage it tests, the reference it is compared with (and where that comes
//! from), the tolerance, and computes the value obtained and a verdict; many also draw a [`Figure`]
//! where a curve says more than a number. `tests/validation.rs` asserts that every check passes,
//! `tests/checks.rs` runs each one by name with [`expect_pass`], and `crossvib report` writes them all to
//! `docs/validation.md` ([`report`]). Checks that read the CONTACT test bank
//! (`../shared/data/contact-testbank/`) are skipped, never failed, when it is absent.

mod assessment_checks;
mod building_checks;
mod chain_checks;
mod dynamics_checks;
pub mod fixtures;
mod geometry_checks;
mod ground_checks;
mod history_checks;
mod map_building_checks;
mod map_checks;
mod map_flat_checks;
mod map_plain_line_checks;
mod mitigation_checks;
mod plain_line_checks;
pub mod report;
mod roughness_checks;
mod signal_checks;
mod sources_checks;
mod study_checks;
pub use study_checks::FIG4_PRESETS;

// The library's modules at this crate's root under their own names: the checks were written inside
// the library and name them `crate::scenario`, `crate::plots`, … (public API only).
pub(crate) use crossvib::{assessment, chain, dynamics, format, geometry, ground, plots, results, roots, roughness, scenario, signal, study, GRAVITY};

pub use crate::format::{sig, signed};
use crate::chain::Chain;
use crate::plots::{Axis, Curve, Figure, LineKind};
use crate::results::Results;
use crate::scenario::{presets, Scenario};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// The part of the chain a check is about, in the order of the chain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Stage {
    Signal,
    Geometry,
    Contact,
    Dynamics,
    Roughness,
    Ground,
    Assessment,
    Trends,
    Uncertainty,
}

impl Stage {
    pub const ALL: [Stage; 9] =
        [Stage::Signal, Stage::Geometry, Stage::Contact, Stage::Dynamics, Stage::Roughness, Stage::Ground, Stage::Assessment, Stage::Trends, Stage::Uncertainty];

    /// Short name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Signal => "signal",
            Stage::Geometry => "geometry",
            Stage::Contact => "contact",
            Stage::Dynamics => "stage 1",
            Stage::Roughness => "stage 2",
            Stage::Ground => "stage 3",
            Stage::Assessment => "assessment",
            Stage::Trends => "seed trends",
            Stage::Uncertainty => "uncertainty",
        }
    }

    /// Section heading of the report.
    pub fn heading(self) -> &'static str {
        match self {
            Stage::Signal => "Signal processing: bands, spectra, levels",
            Stage::Geometry => "Geometry: wheel profiles, crossing, contact search",
            Stage::Contact => "Contact: Hertz law and its linearisation",
            Stage::Dynamics => "Stage 1: time-domain vehicle–track interaction",
            Stage::Roughness => "Stage 2: receptances and equivalent roughness (eq. 1–3)",
            Stage::Ground => "Stage 3: track on layered ground",
            Stage::Assessment => "Assessment: weightings, running RMS, VDV, the standards' metrics and criteria",
            Stage::Trends => "The seed paper's trends on the presets",
            Stage::Uncertainty => "Uncertainty studies: sampling, percentiles, sensitivity",
        }
    }
}

/// What a check needs besides the crate itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Needs {
    Nothing,
    /// CONTACT's test bank at `../shared/data/contact-testbank/` (not shipped with the crate).
    Testbank,
}

/// One entry of the registry.
pub struct Check {
    /// Stable identifier (report anchors, figure file names, `expect_pass`).
    pub id: &'static str,
    pub stage: Stage,
    pub title: &'static str,
    /// What the value is compared with, and where that comes from.
    pub reference: &'static str,
    /// What counts as agreement.
    pub tolerance: &'static str,
    pub needs: Needs,
    run: fn(&Context) -> Result<Outcome, String>,
}

/// What a check computed.
#[derive(Debug, Clone, Default)]
pub struct Outcome {
    /// The value obtained, formatted for people (deterministic, a few significant digits).
    pub value: String,
    pub pass: bool,
    /// Supporting numbers, one line each (shown under the check in the report).
    pub details: Vec<String>,
    pub figures: Vec<Figure>,
    /// Why a check whose target is not met is still within its regression guard: the verdict is
    /// then "not met" (explained) rather than a failure. A value beyond the guard fails.
    pub not_met: Option<String>,
}

impl Outcome {
    /// The target is not met, for the reason given; the check's own guard (`within_guard`) still
    /// holds, so this is a known, explained gap and not a regression.
    pub fn not_met(mut self, within_guard: bool, why: impl Into<String>) -> Self {
        if !self.pass && within_guard {
            self.not_met = Some(why.into());
        }
        self
    }

    pub fn new(value: impl Into<String>, pass: bool) -> Self {
        Self { value: value.into(), pass, ..Self::default() }
    }

    pub fn detail(mut self, line: impl Into<String>) -> Self {
        self.details.push(line.into());
        self
    }

    pub fn figure(mut self, f: Figure) -> Self {
        self.figures.push(f);
        self
    }
}

/// The verdict of one check.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Verdict {
    Pass,
    Fail,
    /// Its target is not met, for a known reason stated in the report, and its regression guard
    /// holds (a value beyond the guard is a `Fail`).
    NotMet(String),
    /// Not run, with the reason (e.g. "data absent").
    Skipped(String),
}

impl Verdict {
    pub fn label(&self) -> String {
        match self {
            Verdict::Pass => "pass".into(),
            Verdict::Fail => "FAIL".into(),
            Verdict::NotMet(_) => "not met (explained)".into(),
            Verdict::Skipped(why) => format!("skipped: {why}"),
        }
    }
}

/// A check and what it gave.
pub struct CheckResult {
    pub check: &'static Check,
    pub verdict: Verdict,
    pub outcome: Outcome,
}

/// Shared inputs of the checks: where the test bank is, and chain results computed once for every
/// check that reads them.
pub struct Context {
    testbank: Option<PathBuf>,
    results: Mutex<HashMap<String, Arc<Results>>>,
    memo: Mutex<HashMap<String, Arc<dyn std::any::Any + Send + Sync>>>,
}

impl Default for Context {
    fn default() -> Self {
        Self::with_testbank(default_testbank())
    }
}

/// `../shared/data/contact-testbank/` next to the repository's root (two levels above this crate),
/// if it is there; the environment variable `CROSSVIB_TESTBANK` overrides it with another folder, or
/// with `none` to run as if the data were absent.
pub fn default_testbank() -> Option<PathBuf> {
    let p = match std::env::var("CROSSVIB_TESTBANK") {
        Ok(v) if v == "none" => return None,
        Ok(v) if !v.is_empty() => PathBuf::from(v),
        _ => Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/contact-testbank"),
    };
    p.is_dir().then_some(p)
}

impl Context {
    /// A context reading the test bank from `testbank` (`None`: the data-dependent checks skip).
    pub fn with_testbank(testbank: Option<PathBuf>) -> Self {
        Self { testbank, results: Mutex::new(HashMap::new()), memo: Mutex::new(HashMap::new()) }
    }

    pub fn has_testbank(&self) -> bool {
        self.testbank.is_some()
    }

    /// A file of the test bank.
    pub(crate) fn testbank_file(&self, name: &str) -> Result<String, String> {
        let dir = self.testbank.as_ref().ok_or("the test bank is absent")?;
        std::fs::read_to_string(dir.join(name)).map_err(|e| format!("{name}: {e}"))
    }

    /// The whole chain on a scenario, computed once per `key`.
    pub(crate) fn results(&self, key: &str, s: &Scenario) -> Result<Arc<Results>, String> {
        if let Some(r) = self.results.lock().map_err(|e| e.to_string())?.get(key) {
            return Ok(r.clone());
        }
        let r = Arc::new(Chain::default().run(s, &mut |_| {}).map_err(|e| format!("{key}: {e}"))?);
        self.results.lock().map_err(|e| e.to_string())?.insert(key.to_string(), r.clone());
        Ok(r)
    }

    /// `compute()`, once per `key` for the whole context (values another check also needs).
    pub(crate) fn memo<T: Send + Sync + 'static>(&self, key: &str, compute: impl FnOnce() -> Result<T, String>) -> Result<Arc<T>, String> {
        if let Some(v) = self.memo.lock().map_err(|e| e.to_string())?.get(key) {
            return v.clone().downcast::<T>().map_err(|_| format!("memo {key}: another type"));
        }
        let v = Arc::new(compute()?);
        self.memo.lock().map_err(|e| e.to_string())?.insert(key.to_string(), v.clone());
        Ok(v)
    }

    /// The whole chain on a preset.
    pub(crate) fn preset(&self, id: &str) -> Result<Arc<Results>, String> {
        let p = presets::find(id).ok_or_else(|| format!("no preset \"{id}\""))?;
        self.results(id, &p.scenario())
    }
}

/// Every check, in report order (by stage, then as listed).
pub fn checks() -> Vec<&'static Check> {
    let mut all: Vec<&'static Check> = signal_checks::CHECKS
        .iter()
        .chain(geometry_checks::CHECKS)
        .chain(dynamics_checks::CHECKS)
        .chain(roughness_checks::CHECKS)
        .chain(ground_checks::CHECKS)
        .chain(history_checks::CHECKS)
        .chain(plain_line_checks::CHECKS)
        .chain(map_checks::CHECKS)
        .chain(map_plain_line_checks::CHECKS)
        .chain(map_building_checks::CHECKS)
        .chain(map_flat_checks::CHECKS)
        .chain(chain_checks::CHECKS)
        .chain(mitigation_checks::CHECKS)
        .chain(study_checks::CHECKS)
        .chain(assessment_checks::CHECKS)
        .chain(building_checks::CHECKS)
        .chain(sources_checks::CHECKS)
        .collect();
    all.sort_by_key(|c| c.stage);
    all
}

/// The check with this id.
pub fn find(id: &str) -> Option<&'static Check> {
    checks().into_iter().find(|c| c.id == id)
}

/// Runs one check in `ctx`.
pub fn run_check(check: &'static Check, ctx: &Context) -> CheckResult {
    if check.needs == Needs::Testbank && !ctx.has_testbank() {
        return CheckResult {
            check,
            verdict: Verdict::Skipped("data absent".into()),
            outcome: Outcome::new("–", false).detail("CONTACT's test bank (../shared/data/contact-testbank/) is not on this machine"),
        };
    }
    match (check.run)(ctx) {
        Ok(o) => {
            let verdict = match (&o.not_met, o.pass) {
                (_, true) => Verdict::Pass,
                (Some(why), false) => Verdict::NotMet(why.clone()),
                (None, false) => Verdict::Fail,
            };
            CheckResult { check, verdict, outcome: o }
        }
        Err(e) => CheckResult { check, verdict: Verdict::Fail, outcome: Outcome::new(format!("error: {e}"), false) },
    }
}

/// Runs every check, on up to `threads` threads; results in registry order.
pub fn run_all(ctx: &Context, threads: usize) -> Vec<CheckResult> {
    let list = checks();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<CheckResult>>> = list.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(check) = list.get(i) else { break };
                let r = run_check(check, ctx);
                if let Ok(mut slot) = slots[i].lock() {
                    *slot = Some(r);
                }
            });
        }
    });
    slots
        .into_iter()
        .zip(list)
        .map(|(slot, check)| {
            slot.into_inner().ok().flatten().unwrap_or(CheckResult {
                check,
                verdict: Verdict::Fail,
                outcome: Outcome::new("error: the check did not finish", false),
            })
        })
        .collect()
}

/// Runs check `id` on a fresh context and panics with its value and details unless it passes
/// (skipped checks pass silently after a note on stderr). For tests.
#[doc(hidden)]
pub fn expect_pass(id: &str) -> CheckResult {
    let Some(check) = find(id) else { panic!("no validation check \"{id}\"") };
    let r = run_check(check, &Context::default());
    match &r.verdict {
        Verdict::Pass => {}
        Verdict::NotMet(why) => eprintln!("NOT MET {id}: {why}"),
        Verdict::Skipped(why) => eprintln!("SKIPPED {id}: {why}"),
        Verdict::Fail => panic!("{id} failed: {}\n{}", r.outcome.value, r.outcome.details.join("\n")),
    }
    r
}

/// A figure of a check: `labels` name the colours (scenario indices) of the curves.
pub(crate) fn figure(title: &str, x: Axis, y: Axis, curves: Vec<Curve>, labels: &[&str]) -> Figure {
    Figure {
        title: title.into(),
        x,
        y,
        curves,
        empty_message: "no data".into(),
        scenario_labels: labels.iter().map(|s| s.to_string()).collect(),
        subtitle: None,
    }
}

/// A line of colour `scenario`.
pub(crate) fn line(scenario: usize, series: &str, kind: LineKind, points: Vec<(f64, f64)>) -> Curve {
    Curve { scenario, series: series.into(), kind, points, markers: false, reference: false }
}

/// Markers without a line (points separated by NaN so that no segment joins them).
pub(crate) fn dots(scenario: usize, series: &str, points: &[(f64, f64)]) -> Curve {
    let mut p = Vec::with_capacity(2 * points.len());
    for &q in points {
        p.push(q);
        p.push((f64::NAN, f64::NAN));
    }
    Curve { scenario, series: series.into(), kind: LineKind::Solid, points: p, markers: true, reference: false }
}

/// A grey reference line (a tolerance, an asymptote).
pub(crate) fn reference_line(series: &str, kind: LineKind, points: Vec<(f64, f64)>) -> Curve {
    Curve { scenario: 0, series: series.into(), kind, points, markers: false, reference: true }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_unique_and_file_safe() {
        let all = checks();
        let mut ids: Vec<&str> = all.iter().map(|c| c.id).collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), all.len());
        assert!(ids.iter().all(|id| id.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')));
    }

    #[test]
    fn a_skipped_check_says_why() {
        let ctx = Context::with_testbank(None);
        let c = checks().into_iter().find(|c| c.needs == Needs::Testbank).unwrap();
        let r = run_check(c, &ctx);
        assert_eq!(r.verdict, Verdict::Skipped("data absent".into()));
    }
}
