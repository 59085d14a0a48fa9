//! The app's state: the scenario being edited, its version, the latest results, pinned results,
//! run status, and the actions that change them (edit, load, pin, run). Components get it from
//! the Leptos context.

use super::dom;
use super::estimate::{run_estimate, RunEstimate};
use super::protocol::{swap_later_stages, Reply, Request};
use super::worker_client::{Event, WorkerClient};
use crate::error::{ChainError, FieldError};
use crate::plots::PlotStyle;
use crate::results::Results;
use crate::scenario::{presets, share, Scenario};
use crate::study::mitigation_link::MitigationLink;
use leptos::prelude::*;
use std::sync::Arc;
use std::time::Duration;

/// Delay between the last edit and the run it triggers [ms].
pub const DEBOUNCE_MS: u64 = 250;
/// At most this many pinned results are overlaid.
pub const MAX_PINS: usize = 4;
/// Where a stage stands in the current run.
#[derive(Debug, Clone, PartialEq)]
pub enum StageState {
    /// Not started in this run.
    Pending,
    Running,
    /// Finished: its wall time [ms], whether the cache served it, or served a part of it.
    Done { ms: Option<f64>, cached: bool, partly_cached: bool },
    /// The run finished without this stage's output (not in this build, or skipped).
    Absent,
}

/// The chain's stages as the app shows them: key in `Results`, label, and the names a stage may
/// carry in progress messages and timings.
pub const STAGES: [(&str, &str, &[&str]); 4] = [
    ("geometry", "Geometry", &["geometry"]),
    ("contact", "Stage 1 · contact force", &["contact", "dynamics", "stage1"]),
    ("roughness", "Stage 2 · equivalent roughness", &["roughness", "receptance", "stage2"]),
    ("ground", "Stage 3 · ground vibration", &["ground", "stage3"]),
];

/// Whether `results` holds the output of stage `key`.
pub fn has_stage(results: &Results, key: &str) -> bool {
    match key {
        "geometry" => results.geometry.is_some(),
        "contact" => results.contact.is_some() || results.scenario.imported_force.is_some(),
        "roughness" => results.roughness.is_some() || results.receptance.is_some(),
        "ground" => results.ground.is_some(),
        _ => false,
    }
}

/// The app's overall state, shown in the status bar.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// The worker is loading.
    Starting,
    /// Edited; the run starts when the edits pause.
    Pending,
    Running,
    /// The results match the scenario.
    UpToDate,
    /// The scenario has problems; nothing runs until they are fixed.
    Invalid(usize),
    /// The chain refused or failed on a valid scenario.
    Failed(String),
    /// The worker crashed and was restarted.
    Crashed(String),
}

/// A pinned result, overlaid on every plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Pin {
    pub id: u64,
    pub label: String,
    pub results: Arc<Results>,
}

/// Everything the components share. `Copy`: it only holds signal handles.
#[derive(Clone, Copy)]
pub struct AppState {
    pub scenario: RwSignal<Scenario>,
    /// Bumped on every change of the scenario; requests carry it.
    pub version: RwSignal<u64>,
    /// Problems of the current scenario (from `Scenario::validate`).
    pub errors: Memo<Vec<FieldError>>,
    /// The level reference chosen in the scenario (a memo, so that other edits do not redraw).
    pub velocity_reference: Memo<crate::scenario::VelocityReference>,
    /// The last complete results (pins and exports take these).
    pub results: RwSignal<Option<Arc<Results>>>,
    /// The version the results were computed for.
    pub results_version: RwSignal<u64>,
    /// An uncertainty study is running on the worker pool: the map waits (its worker would take
    /// a core from the pool's, issue 27 item 4).
    pub study_running: RwSignal<bool>,
    /// What the charts and the summary show: the complete results, or — while stage 3 of a newer
    /// run is computed — that run's stages 0–2 with the last complete ground (marked stale).
    pub display: RwSignal<Option<Arc<Results>>>,
    /// The version of `display`'s stages 0–2 (≥ `results_version`).
    pub display_version: RwSignal<u64>,
    /// Recent worker events and chart paints, for the browser tests: (what, version, ms).
    pub events: StoredValue<Vec<(String, u64, f64)>>,
    pub status: RwSignal<Status>,
    pub stages: RwSignal<Vec<StageState>>,
    /// The fraction (0..1) of the running stage done, from the worker's progress (the bar's width).
    pub stage_progress: RwSignal<f64>,
    /// The estimate of the run in flight, when it is long (shown beside the Cancel button).
    pub estimate: RwSignal<Option<RunEstimate>>,
    pub pins: RwSignal<Vec<Pin>>,
    /// A dismissible message at the top (a bad link, a file that could not be read).
    pub banner: RwSignal<Option<String>>,
    /// Why the scenario has no link (uploaded data too big), if so.
    pub link_problem: RwSignal<Option<String>>,
    /// Scenarios still to run and pin for a one-click comparison: (label, scenario).
    compare_queue: RwSignal<Vec<(String, Scenario)>>,
    /// Legend label of the current result: the preset title while the scenario is a loaded
    /// preset, else "current".
    pub current_label: RwSignal<Option<String>>,
    /// Time from navigation to the first complete results [ms].
    pub first_results_ms: RwSignal<Option<f64>>,
    /// Wall time of the last run, request to reply [ms].
    pub last_run_ms: RwSignal<Option<f64>>,
    run_started: RwSignal<f64>,
    /// When a results chart was last painted [ms since navigation] (for the benchmark).
    pub last_paint_ms: StoredValue<f64>,
    /// Every chart is drawn, also those away from the screen (printing; the browser tests), and
    /// every data table made, also closed ones (the browser tests).
    pub paint_all: RwSignal<bool>,
    next_pin_id: RwSignal<u64>,
    /// Set while a bad link is on screen, so the fragment is not overwritten before an edit.
    keep_fragment: RwSignal<bool>,
    worker: StoredValue<Option<WorkerClient>, LocalStorage>,
    /// The uncertainty study the share link carries after the scenario (`study::link`), set by
    /// the uncertainty panel once a study has run.
    pub study_link: RwSignal<Option<String>>,
    /// The study a link opened with, for the uncertainty panel to take up.
    pub linked_study: RwSignal<Option<crate::study::link::StudyLink>>,
    /// The Mitigation card's choice the share link carries (`study::mitigation_link`), set by the
    /// card when it differs from its defaults.
    pub mitigation_link: RwSignal<Option<String>>,
    /// The choice a link opened with, for the Mitigation card to show.
    pub linked_mitigation: RwSignal<Option<MitigationLink>>,
}

type Linked = (Option<crate::study::link::StudyLink>, Option<MitigationLink>);

/// The scenario, the uncertainty study and the Mitigation card's choice (if any) of a fragment; a
/// damaged study part refuses the whole link, like any other damage.
fn decode_fragment(fragment: &str) -> Result<(Scenario, Linked), String> {
    let (scenario, rest) = crate::study::link::split(fragment.trim().trim_start_matches('#'));
    let s = share::decode(scenario).map_err(|e| e.to_string())?;
    let (study, mitigation) = crate::study::link::parts(rest)?;
    let study = study.map(crate::study::link::decode).transpose()?;
    let mitigation = mitigation.map(crate::study::mitigation_link::decode).transpose()?;
    Ok((s, (study, mitigation)))
}

/// An intact link whose scenario does not validate, opened for repair: the scenario (with the
/// fields `validate()` names marked in the editors, nothing runs until they are fixed) and the
/// message naming each problem by its field's label. `None` for a damaged link, or one whose
/// lists are beyond what the editors draw (more soil layers than validation accepts), which are
/// refused as before.
fn repairable(fragment: &str) -> Option<(Scenario, String)> {
    let (scenario, _) = crate::study::link::split(fragment.trim().trim_start_matches('#'));
    let s = share::decode_unvalidated(scenario).ok()?;
    let problems = s.validate();
    if problems.is_empty() || s.soil.len() > 20 || problems.len() > 20 {
        return None;
    }
    let named: Vec<String> = problems.iter().map(|e| format!("{}: {}", super::words::path_label(&e.path), e.reason)).collect();
    let msg = format!(
        "This link's scenario cannot run as it is — {}. It is opened so that you can fix the marked field{}; nothing is computed until then.",
        named.join("; "),
        if problems.len() == 1 { "" } else { "s" }
    );
    Some((s, msg))
}

impl AppState {
    /// The state for a fresh page: the scenario of the URL fragment, or the default one (with a
    /// message naming the reason when the fragment cannot be opened).
    pub fn new() -> Self {
        let fragment = dom::hash();
        let (mut linked, mut linked_mitigation) = (None, None);
        let (initial, banner, keep) = if fragment.is_empty() {
            (Scenario::default(), None, false)
        } else {
            match decode_fragment(&fragment) {
                Ok((s, (study, mitigation))) => {
                    linked = study;
                    linked_mitigation = mitigation;
                    (s, None, false)
                }
                Err(e) => match repairable(&fragment) {
                    Some((s, msg)) => (s, Some(msg), false),
                    // The refused fragment leaves the address bar at the first run (the default's link).
                    None => (
                        Scenario::default(),
                        Some(format!("This link could not be opened: {e}. The default scenario is shown instead.")),
                        false,
                    ),
                },
            }
        };
        let scenario = RwSignal::new(initial);
        let errors = Memo::new(move |_| scenario.with(|s| s.validate()));
        let velocity_reference = Memo::new(move |_| scenario.with(|s| s.receiver.velocity_reference));
        let state = AppState {
            scenario,
            version: RwSignal::new(1),
            errors,
            velocity_reference,
            results: RwSignal::new(None),
            results_version: RwSignal::new(0),
            study_running: RwSignal::new(false),
            display: RwSignal::new(None),
            display_version: RwSignal::new(0),
            events: StoredValue::new(vec![]),
            status: RwSignal::new(Status::Starting),
            stages: RwSignal::new(vec![StageState::Pending; STAGES.len()]),
            stage_progress: RwSignal::new(0.0),
            estimate: RwSignal::new(None),
            pins: RwSignal::new(vec![]),
            banner: RwSignal::new(banner),
            link_problem: RwSignal::new(None),
            compare_queue: RwSignal::new(vec![]),
            current_label: RwSignal::new(None),
            first_results_ms: RwSignal::new(None),
            last_run_ms: RwSignal::new(None),
            run_started: RwSignal::new(0.0),
            last_paint_ms: StoredValue::new(0.0),
            paint_all: RwSignal::new(false),
            next_pin_id: RwSignal::new(1),
            keep_fragment: RwSignal::new(keep),
            worker: StoredValue::new_local(None),
            study_link: RwSignal::new(linked.as_ref().and_then(|l| crate::study::link::encode(l).ok())),
            linked_study: RwSignal::new(linked),
            mitigation_link: RwSignal::new(linked_mitigation.as_ref().and_then(|l| crate::study::mitigation_link::encode(l).ok())),
            linked_mitigation: RwSignal::new(linked_mitigation),
        };
        let client = WorkerClient::adopting(move |ev| state.on_worker(ev));
        state.worker.set_value(Some(client));
        // The first run is sent now, before the page is drawn (the worker's loader keeps it until
        // the wasm listens): the first results do not wait for that drawing (issue 27).
        state.run_now();
        state
    }

    /// Changes the scenario continuously (a slider being dragged): the run waits until the edits
    /// pause for [`DEBOUNCE_MS`].
    pub fn edit(&self, f: impl FnOnce(&mut Scenario)) {
        self.scenario.update(f);
        self.current_label.set(None);
        self.changed(DEBOUNCE_MS);
    }

    /// Changes the scenario by a deliberate commit (a number typed and entered, a choice made):
    /// the run starts at once; a newer edit still supersedes it.
    pub fn commit(&self, f: impl FnOnce(&mut Scenario)) {
        // The run is queued before the views hear of the new value, so that the request reaches the
        // worker before they redraw (issue 27: that redraw was most of the time from commit to request).
        self.changed(0);
        self.scenario.update(f);
        self.current_label.set(None);
    }

    /// Loads a preset by id.
    pub fn load_preset(&self, id: &str) {
        if let Some(p) = presets::find(id) {
            self.compare_queue.set(vec![]);
            self.current_label.set(Some(p.title.clone()));
            self.load(p.scenario());
        }
    }

    /// Replaces the scenario (a preset, a file) and runs it at once.
    pub fn load(&self, s: Scenario) {
        self.changed(0);
        self.scenario.set(s);
    }

    fn changed(&self, delay: u64) {
        self.keep_fragment.set(false);
        // The user has moved on: a message about an earlier link or file goes.
        if self.banner.with_untracked(|b| b.is_some()) {
            self.banner.set(None);
        }
        self.version.update(|v| *v += 1);
        self.status.set(Status::Pending);
        self.schedule_run(delay);
    }

    fn schedule_run(&self, delay_ms: u64) {
        let v = self.version.get_untracked();
        let me = *self;
        let run = move || {
            if me.version.get_untracked() == v {
                me.run_now();
            }
        };
        if delay_ms == 0 {
            // A task after the current event's code, so several synchronous changes make one run, and
            // ahead of the effects that those changes wake (they queue behind it).
            leptos::task::spawn_local(async move { run() });
        } else {
            set_timeout(run, Duration::from_millis(delay_ms));
        }
    }

    /// Validates, updates the link, and sends the scenario to the worker.
    pub fn run_now(&self) {
        let v = self.version.get_untracked();
        let scenario = self.scenario.get_untracked();
        let errors = scenario.validate();
        if !errors.is_empty() {
            self.status.set(Status::Invalid(errors.len()));
            return;
        }
        self.run_started.set(dom::now_ms());
        self.estimate.set(run_estimate(&scenario));
        self.stage_progress.set(0.0);
        self.note("request", v);
        self.worker.with_value(|w| {
            if let Some(w) = w {
                w.request(v, &Request::Run { id: v, scenario: Box::new(scenario.clone()) });
            }
        });
        // The link is updated once this run's results are drawn (`link_after_frame`).
        self.stages.set(vec![StageState::Pending; STAGES.len()]);
        self.status.set(Status::Running);
    }

    /// Puts the scenario on screen in the address bar once the next frame is drawn, if it is still
    /// the one on screen. `history.replaceState` with a long link took tens of milliseconds of the
    /// main thread per edit (issue 27's profile): done at the request, it ran beside the worker
    /// and delayed the results' drawing.
    fn link_after_frame(&self) {
        let me = *self;
        let v = self.version.get_untracked();
        request_animation_frame(move || {
            dom::after_ms(0.0, move || {
                if me.version.get_untracked() == v {
                    let s = me.scenario.get_untracked();
                    me.sync_fragment(&s);
                }
            })
        });
    }

    fn sync_fragment(&self, scenario: &Scenario) {
        if self.keep_fragment.get_untracked() {
            return;
        }
        match self.fragment_of(scenario) {
            Ok(f) => {
                self.link_problem.set(None);
                if dom::hash() != f {
                    if let Err(e) = dom::replace_hash(Some(&f)) {
                        dom::log_error(&format!("cannot update the link: {e}"));
                    }
                }
            }
            Err(e) => {
                self.link_problem.set(Some(e.to_string()));
                let _ = dom::replace_hash(None);
            }
        }
    }

    /// The fragment for `scenario` with the uncertainty study and the Mitigation card's choice, if set.
    fn fragment_of(&self, scenario: &Scenario) -> Result<String, share::ShareError> {
        let mut f = share::encode(scenario)?;
        for part in [self.study_link.get_untracked(), self.mitigation_link.get_untracked()].into_iter().flatten() {
            f = format!("{f}{}{part}", crate::study::link::SEPARATOR);
        }
        Ok(f)
    }

    /// Puts the current scenario and study in the address bar (after a study has run).
    pub fn sync_link(&self) {
        let s = self.scenario.get_untracked();
        self.sync_fragment(&s);
    }

    /// The address that reopens the current scenario, if it fits a link.
    pub fn share_url(&self) -> Result<String, String> {
        let f = self.scenario.with_untracked(|s| self.fragment_of(s)).map_err(|e| e.to_string())?;
        let href = dom::href();
        let base = href.split('#').next().unwrap_or(&href);
        Ok(format!("{base}#{f}"))
    }

    /// Opens a fragment pasted into the address bar of the open page (`hashchange`).
    pub fn open_fragment(&self, fragment: &str) {
        let current = self.scenario.with_untracked(|s| self.fragment_of(s).ok());
        if fragment.is_empty() || current.as_deref() == Some(fragment) {
            return;
        }
        match decode_fragment(fragment) {
            Ok((s, (study, mitigation))) => {
                self.banner.set(None);
                self.study_link.set(study.as_ref().and_then(|l| crate::study::link::encode(l).ok()));
                if study.is_some() {
                    self.linked_study.set(study);
                }
                self.mitigation_link.set(mitigation.as_ref().and_then(|l| crate::study::mitigation_link::encode(l).ok()));
                if mitigation.is_some() {
                    self.linked_mitigation.set(mitigation);
                }
                self.load(s);
            }
            Err(_) if repairable(fragment).is_some() => {
                let Some((s, msg)) = repairable(fragment) else { return };
                self.load(s);
                self.banner.set(Some(msg));
            }
            Err(e) => {
                self.banner.set(Some(format!("This link could not be opened: {e}. The current scenario is kept.")));
                // The address bar goes back to the link of the scenario on screen.
                self.keep_fragment.set(false);
                let current = self.scenario.get_untracked();
                self.sync_fragment(&current);
            }
        }
    }

    /// Notes an event for the browser tests (the last 64 are kept).
    pub fn note(&self, what: &str, version: u64) {
        let now = dom::now_ms();
        self.events.update_value(|e| {
            if e.len() >= 64 {
                e.remove(0);
            }
            e.push((what.to_string(), version, now));
        });
    }

    /// The stage chips for `r`: stages `0..upto` as its results say, the rest `then`.
    fn stage_states(r: &Results, upto: usize, then: StageState) -> Vec<StageState> {
        STAGES
            .iter()
            .enumerate()
            .map(|(i, (key, _, names))| {
                if i >= upto {
                    then.clone()
                } else if has_stage(r, key) {
                    let ms = names.iter().find_map(|n| r.timing_ms.get(*n).copied());
                    let cached = names.iter().any(|n| r.cached.iter().any(|c| c == n));
                    let partly_cached = !cached && names.iter().any(|n| r.cached.iter().any(|c| c.starts_with(n)));
                    StageState::Done { ms, cached, partly_cached }
                } else {
                    StageState::Absent
                }
            })
            .collect()
    }

    fn on_worker(&self, ev: Event) {
        let latest = self.version.get_untracked();
        match ev {
            Event::Reply(Reply::Partial { id, results }) => {
                if id != latest {
                    return; // stale
                }
                let mut early = *results;
                // Until stage 3 arrives, the ground card keeps the last complete ground, marked stale,
                // and so do the building and the verdicts that rest on it (the summary at the top
                // keeps its height: the page does not jump while the ground is computed).
                if let Some(prev) = self.results.get_untracked() {
                    swap_later_stages(&mut early, &mut Results::clone(&prev));
                    early.warnings.extend(prev.warnings.iter().filter(|w| w.stage == "ground").cloned());
                }
                let ground = STAGES.iter().position(|s| s.0 == "ground").unwrap_or(STAGES.len());
                self.stages.set(Self::stage_states(&early, ground, StageState::Running));
                self.note("partial", id);
                self.display_version.set(id);
                self.display.set(Some(Arc::new(early)));
            }
            // Studies and maps have their own workers (the study, uncertainty and map panels).
            Event::Reply(Reply::Ready | Reply::StudyPoint { .. } | Reply::StudyDone { .. } | Reply::UncertaintySample { .. } | Reply::UncertaintyRunsDone { .. } | Reply::Map { .. } | Reply::Bench { .. } | Reply::Mitigation { .. }) => {}
            Event::Reply(Reply::Progress { id, stage, stage_fraction, .. }) => {
                if id != latest {
                    return; // a stale run: its progress is not shown
                }
                if stage_fraction.is_finite() {
                    self.stage_progress.set(stage_fraction.clamp(0.0, 1.0));
                }
                let Some(k) = STAGES.iter().position(|s| s.2.contains(&stage.as_str())) else { return };
                self.stages.update(|st| {
                    for (i, s) in st.iter_mut().enumerate() {
                        if i < k && matches!(s, StageState::Pending | StageState::Running) {
                            *s = StageState::Done { ms: None, cached: false, partly_cached: false };
                        } else if i == k {
                            *s = StageState::Running;
                        }
                    }
                });
            }
            Event::Reply(Reply::Done { id, results }) => {
                if id != latest {
                    return; // stale: a newer edit has been sent or is waiting
                }
                let r: Arc<Results> = Arc::from(results);
                self.stages.set(Self::stage_states(&r, STAGES.len(), StageState::Absent));
                self.note("done", id);
                self.results_version.set(id);
                self.display_version.set(id);
                self.results.set(Some(r.clone()));
                self.display.set(Some(r));
                self.status.set(Status::UpToDate);
                self.link_after_frame();
                let now = dom::now_ms();
                self.last_run_ms.set(Some(now - self.run_started.get_untracked()));
                if self.first_results_ms.get_untracked().is_none() {
                    self.first_results_ms.set(Some(now));
                }
                self.advance_comparison();
            }
            Event::Reply(Reply::Failed { id, error }) => {
                if id != latest {
                    return;
                }
                self.compare_queue.set(vec![]);
                self.link_after_frame();
                self.status.set(match error {
                    ChainError::Invalid(e) => Status::Invalid(e.len()),
                    ChainError::Stage { stage, message } => Status::Failed(format!("{stage}: {message}")),
                });
            }
            Event::Reply(Reply::BadRequest { message }) => {
                self.status.set(Status::Failed(format!("the worker could not read the request: {message}")));
            }
            Event::Reply(Reply::Panic { message }) | Event::Crashed(message) => {
                self.compare_queue.set(vec![]);
                self.note(if message == "cancelled" { "restarted" } else { "crashed" }, latest);
                self.link_after_frame();
                if message == "cancelled" {
                    self.status.set(Status::Failed("cancelled; edit a value or press Run to compute again".into()));
                } else {
                    self.status.set(Status::Crashed(message));
                }
                // Stages that finished stay done (their output is still shown); the rest wait.
                self.stages.update(|st| {
                    for s in st.iter_mut().filter(|s| !matches!(s, StageState::Done { .. })) {
                        *s = StageState::Pending;
                    }
                });
            }
        }
    }

    /// Whether the complete results (and so the ground card) lag behind the scenario on screen.
    pub fn is_stale(&self) -> bool {
        self.results.with(|r| r.is_some()) && self.results_version.get() != self.version.get()
    }

    /// Whether even the shown stages 0–2 lag behind the scenario on screen.
    pub fn is_display_stale(&self) -> bool {
        self.display.with(|r| r.is_some()) && self.display_version.get() != self.version.get()
    }

    /// Stages 0–2 of the scenario on screen are shown and stage 3 is still being computed (or failed).
    pub fn ground_pending(&self) -> bool {
        self.display.with(|r| r.is_some()) && self.display_version.get() == self.version.get() && self.results_version.get() != self.version.get()
    }

    /// Pins the current results under `label` (or a generated one); the oldest pin goes when
    /// there are already [`MAX_PINS`].
    pub fn pin(&self, label: Option<String>) {
        let Some(r) = self.results.get_untracked() else { return };
        let id = self.next_pin_id.get_untracked();
        self.next_pin_id.set(id + 1);
        let label = label.or_else(|| self.current_label.get_untracked()).unwrap_or_else(|| describe(&r.scenario, id));
        self.pins.update(|p| {
            if p.len() >= MAX_PINS {
                p.remove(0);
            }
            p.push(Pin { id, label, results: r });
        });
    }

    /// Pins results that were computed elsewhere (an exported results file, the CLI's output).
    pub fn pin_results(&self, label: String, results: Results) {
        let id = self.next_pin_id.get_untracked();
        self.next_pin_id.set(id + 1);
        self.pins.update(|p| {
            if p.len() >= MAX_PINS {
                p.remove(0);
            }
            p.push(Pin { id, label, results: Arc::new(results) });
        });
    }

    pub fn unpin(&self, id: u64) {
        self.pins.update(|p| p.retain(|p| p.id != id));
    }

    pub fn rename_pin(&self, id: u64, label: String) {
        self.pins.update(|p| {
            if let Some(p) = p.iter_mut().find(|p| p.id == id) {
                p.label = label;
            }
        });
    }

    /// Runs the presets one after the other, pinning each but the last, which stays current.
    pub fn compare(&self, preset_ids: &[&str]) {
        let mut queue: Vec<(String, Scenario)> =
            preset_ids.iter().filter_map(|id| presets::find(id)).map(|p| (p.title.clone(), p.scenario())).collect();
        if queue.is_empty() {
            return;
        }
        self.pins.set(vec![]);
        let (label, first) = queue.remove(0);
        self.current_label.set(Some(label));
        self.compare_queue.set(queue);
        self.load(first);
    }

    fn advance_comparison(&self) {
        let mut queue = self.compare_queue.get_untracked();
        if queue.is_empty() {
            return;
        }
        self.pin(self.current_label.get_untracked());
        let (label, next) = queue.remove(0);
        self.current_label.set(Some(label));
        self.compare_queue.set(queue);
        self.load(next);
    }

    /// Current result and pins, in overlay order, with their legend labels.
    pub fn plot_data(&self) -> (Vec<Arc<Results>>, PlotStyle) {
        let mut data = vec![];
        let mut labels = vec![];
        if let Some(r) = self.display.get() {
            let label = self.current_label.get().unwrap_or_else(|| "current".into());
            data.push(r);
            labels.push(label);
        }
        for p in self.pins.get() {
            data.push(p.results.clone());
            labels.push(p.label.clone());
        }
        let vref = self.velocity_reference.get();
        (data, PlotStyle { labels, velocity_reference: Some(vref), ..PlotStyle::default() })
    }

    /// Test hook / recovery: crash the worker on purpose.
    pub fn crash_worker(&self) {
        self.worker.with_value(|w| {
            if let Some(w) = w {
                w.send_crash()
            }
        });
    }

    /// Whether the worker has loaded and listens (for the tests).
    pub fn worker_ready(&self) -> bool {
        self.worker.with_value(|w| w.as_ref().is_some_and(|w| w.is_ready()))
    }

    /// Stops the run in flight (the worker restarts, losing its cache). What is on screen stays:
    /// the last complete results, and the stages 0–2 the cancelled run had already drawn (the ground
    /// card then says it is not updated).
    pub fn cancel_run(&self) {
        self.worker.with_value(|w| {
            if let Some(w) = w {
                w.cancel()
            }
        });
        self.note("cancelled", self.version.get_untracked());
    }

    /// Runs the current scenario again (after a crash or a cancel).
    pub fn retry(&self) {
        self.version.update(|v| *v += 1);
        self.run_now();
    }
}

/// A short label for a pinned scenario: the preset title when it is one, else a summary.
pub fn describe(s: &Scenario, n: u64) -> String {
    if let Some(p) = presets::matching(s) {
        return p.title.clone();
    }
    format!("pin {n}: {} km/h, {} m", crate::web::fields::format_number(s.speed * 3.6), crate::web::fields::format_number(s.receiver.distance))
}
