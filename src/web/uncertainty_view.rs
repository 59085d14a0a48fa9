//! The uncertainty panel: the current scenario's inputs drawn from distributions (the field's
//! defaults pre-filled), the runs spread over a pool of workers ([`super::worker_pool`]), and the
//! spread of the results drawn as the runs come back: P5–P95 bands of the ground levels, the key
//! numbers' percentiles, and (once every run is in) the assessment metrics' percentiles, each
//! criterion's probability of not being met and the ranking of the inputs. Components: the input
//! rows, the form (with the runs Run will make), the progress, the band figures, the tables, the
//! sensitivity card and the exports, sharing one [`Panel`] of signals. The study itself —
//! the design, the draws, the percentiles, the indices — is `crate::study::uncertainty`, the same
//! code as `crossvib uncertainty`; the workers only run scenarios.

use super::chart::FigureView;
use super::dom;
use super::fields::format_number;
use super::uncertainty_form::{default_rows, kind_of, parse_row, rebase, rows_of, shown, value_at, Row};
use super::state::AppState;
use super::worker_pool::{default_workers, Pool, PoolEvent, MAX_WORKERS};
use crate::plots::{force_band_figure, percentile_band_figure, roughness_band_figure, sensitivity_figure, BandSet, Figure, PlotStyle};
use crate::scenario::{presets, Scenario};
use crate::study::link::StudyLink;
use crate::study::sensitivity::Method;
use crate::study::uncertainty::{self as unc, to_precision, BandSpread, Input, Sample, Spread, Study, UncertaintyOutput};
use leptos::prelude::*;
use wasm_bindgen::prelude::*;

/// The most runs the app runs in one study (the CLI takes up to `unc::MAX_SAMPLES`).
pub const MAX_APP_SAMPLES: usize = 2000;

/// How often what shows a running study's samples redraws [ms].
const FIGURES_MS: f64 = 500.0;

/// One study of a run of the panel: the base, the study, its design's runs, and the samples in.
#[derive(Clone)]
struct Part {
    label: String,
    base: Scenario,
    study: Study,
    runs: usize,
    samples: Vec<Sample>,
    output: Option<UncertaintyOutput>,
}

/// One study's percentiles per band over the runs so far, for one band figure.
struct Bands {
    centres: Vec<f64>,
    /// The ground levels' reference [m/s]; 0 for levels drawn in their own reference.
    level_reference_m_per_s: f64,
    spread: BandSpread,
    flagged: Vec<usize>,
    runs: usize,
}

impl Bands {
    fn set(&self) -> BandSet<'_> {
        if self.level_reference_m_per_s > 0.0 {
            return BandSet::ground(&self.centres, self.level_reference_m_per_s, &self.spread, self.runs);
        }
        BandSet { flagged: &self.flagged, ..BandSet::new(&self.centres, &self.spread, self.runs) }
    }
}

/// Which band figure.
#[derive(Clone, Copy, PartialEq)]
enum Quantity {
    Ground,
    Force,
    Roughness,
}

impl Part {
    /// The runs so far that worked.
    fn ok(&self) -> Vec<&Sample> {
        self.samples.iter().filter(|s| s.error.is_none() && s.key.is_some()).collect()
    }

    /// Percentiles of the ground, force or roughness bands over the runs so far (the study's own
    /// functions, as its output has them once every run is in).
    fn bands(&self, q: Quantity) -> Option<Bands> {
        let ok = self.ok();
        let runs = ok.len();
        Some(match q {
            Quantity::Ground => {
                let (centres, level_reference_m_per_s, spread) = unc::ground_spread(&ok).ok()?;
                Bands { centres, level_reference_m_per_s, spread, flagged: vec![], runs }
            }
            Quantity::Force => {
                let (centres, spread) = unc::force_spread(&ok);
                Bands { centres, level_reference_m_per_s: 0.0, spread, flagged: vec![], runs }
            }
            Quantity::Roughness => {
                let (centres, spread, flagged) = unc::roughness_spread(&ok);
                Bands { centres, level_reference_m_per_s: 0.0, spread, flagged, runs }
            }
        })
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Progress {
    Idle,
    Running { done: usize, total: usize },
    Done { ms: f64 },
    Cancelled { done: usize, total: usize },
}

/// Key numbers shown in the panel's table: (name in the output, label, unit, factor).
const KEY_ROWS: [(&str, &str, &str, f64); 4] = [
    ("overall_level_db", "Overall ground level", "dB", 1.0),
    ("highest_band[1]", "Highest band level", "dB", 1.0),
    ("peak_force_n", "Peak contact force", "kN", 1e-3),
    ("dip_depth_m", "Trajectory dip depth", "mm", 1e3),
];

/// Outputs the sensitivity chart can rank: (name, label, unit of the Morris axis).
const RANKED: [(&str, &str, &str); 7] = [
    ("overall_level_db", "Overall ground level", "dB"),
    ("peak_force_n", "Peak contact force", "N"),
    ("highest_band[1]", "Highest band level", "dB"),
    ("fta_lv_max_vdb", "FTA L_V", "VdB"),
    ("din4150_kb_fmax", "DIN 4150-2 KB_Fmax", "mm/s"),
    ("bs6472_vdv_day_m_per_s175", "BS 6472-1 VDV day", "m/s^1.75"),
    ("ppv_mm_per_s", "PPV", "mm/s"),
];

/// Per run, for the browser tests: (part, index, worker, cached stages, ms).
type RunLog = Vec<(usize, usize, usize, Vec<String>, f64)>;

/// Every signal of the panel, shared by its components (`Copy`: handles only).
#[derive(Clone, Copy)]
struct Panel {
    state: AppState,
    rows: RwSignal<Vec<Row>>,
    /// The texts being edited, per row: (kind, a, b).
    texts: RwSignal<Vec<(String, String, String)>>,
    samples: RwSignal<String>,
    seed: RwSignal<String>,
    method: RwSignal<Method>,
    compare: RwSignal<String>,
    workers: RwSignal<String>,
    ranked: RwSignal<String>,
    parts: RwSignal<Vec<Part>>,
    /// A redraw of what shows the samples is due ([`FIGURES_MS`]).
    figures_due: StoredValue<bool>,
    progress: RwSignal<Progress>,
    problems: RwSignal<Vec<String>>,
    job_id: StoredValue<u64>,
    started: StoredValue<f64>,
    /// Per run, for the browser tests: (part, index, worker, cached stages, ms).
    log: StoredValue<RunLog>,
    /// Bumped when the rows are replaced (defaults, a link): the row editors are built anew.
    layout: RwSignal<u32>,
    from_link: RwSignal<bool>,
    open: RwSignal<bool>,
    pool: StoredValue<Option<Pool>, LocalStorage>,
}

impl Panel {
    fn new(state: AppState) -> Panel {
        let linked = state.linked_study.get_untracked();
        let initial_rows = state.scenario.with_untracked(|s| match &linked {
            Some(l) => rows_of(&l.study, s),
            None => default_rows(s),
        });
        let p = Panel {
            state,
            rows: RwSignal::new(vec![]),
            texts: RwSignal::new(vec![]),
            samples: RwSignal::new(linked.as_ref().map_or("64".to_string(), |l| l.study.samples.to_string())),
            seed: RwSignal::new(linked.as_ref().map_or("1".to_string(), |l| l.study.seed.to_string())),
            method: RwSignal::new(linked.as_ref().map_or(Method::Auto, |l| l.study.method)),
            compare: RwSignal::new(linked.as_ref().and_then(|l| l.compare.clone()).unwrap_or_default()),
            workers: RwSignal::new(default_workers().to_string()),
            ranked: RwSignal::new(RANKED[0].0.to_string()),
            parts: RwSignal::new(vec![]),
            figures_due: StoredValue::new(false),
            progress: RwSignal::new(Progress::Idle),
            problems: RwSignal::new(vec![]),
            job_id: StoredValue::new(0),
            started: StoredValue::new(0.0),
            log: StoredValue::new(vec![]),
            layout: RwSignal::new(0),
            from_link: RwSignal::new(linked.is_some()),
            open: RwSignal::new(linked.is_some()),
            pool: StoredValue::new_local(None),
        };
        p.set_rows(initial_rows);
        p
    }

    /// Replaces the rows and the texts their editors show.
    fn set_rows(self, r: Vec<Row>) {
        self.texts.set(r.iter().map(|r| { let (_, a, _, b) = shown(&r.distribution, r.factor); (kind_of(&r.distribution).to_string(), a, b) }).collect());
        self.rows.set(r);
        self.layout.update(|v| *v += 1);
    }

    /// A link opened on the running page brings its study here.
    fn follow_link(self, l: StudyLink) {
        self.set_rows(self.state.scenario.with_untracked(|s| rows_of(&l.study, s)));
        self.samples.set(l.study.samples.to_string());
        self.seed.set(l.study.seed.to_string());
        self.method.set(l.study.method);
        self.compare.set(l.compare.clone().unwrap_or_default());
        self.open.set(true);
        self.from_link.set(true);
    }

    fn reset(self) {
        self.set_rows(self.state.scenario.with_untracked(default_rows));
        self.from_link.set(false);
    }

    fn running(self) -> bool {
        matches!(self.progress.get(), Progress::Running { .. })
    }

    /// Runs done and runs in all, for the progress bar.
    fn fraction(self) -> (usize, usize) {
        match self.progress.get() {
            Progress::Running { done, total } | Progress::Cancelled { done, total } if total > 0 => (done, total),
            Progress::Done { .. } => self.parts.with(|ps| {
                let n = ps.iter().map(|p| p.runs).sum();
                (n, n)
            }),
            _ => (0, 0),
        }
    }

    /// What Run would run, as the form stands: the chains, why that many, and the budget's warning.
    fn plan_text(self) -> String {
        let k = self.rows.with(|rs| rs.iter().filter(|r| r.on && r.unavailable.is_none()).count());
        let studies = if presets::find(&self.compare.get()).is_some() { 2 } else { 1 };
        let Some(n) = self.samples.with(|t| t.trim().parse::<usize>().ok()).filter(|n| (1..=MAX_APP_SAMPLES).contains(n)) else {
            return format!("samples: a whole number from 1 to {MAX_APP_SAMPLES}");
        };
        match crate::study::sensitivity::plan(self.method.get(), n, k) {
            Ok(p) => {
                let each = if studies > 1 { format!(" ({} per study, 2 studies)", p.runs) } else { String::new() };
                let warning = p.warning.map_or(String::new(), |w| format!(" Warning: {w}."));
                format!("This will run {} chains{each}: {}.{warning}", p.runs * studies, p.why)
            }
            Err(e) => format!("samples: {e}"),
        }
    }

    fn on_sample(self, ev: PoolEvent) {
        let PoolEvent::Sample { id, part, worker, sample, cached, ms } = ev;
        if id != self.job_id.get_value() {
            return;
        }
        self.log.update_value(|l| l.push((part, sample.index, worker, cached, ms)));
        let mut finished = false;
        let problems = self.problems;
        // The samples go in without a redraw: what shows them (the live figures, the tables)
        // redraws at most every FIGURES_MS while the study runs (each redraw takes the page's
        // thread from the pool's cores: 40 ms of main-thread CPU per sample, issue 27), at once at
        // its end; the progress bar counts every run.
        self.parts.update_untracked(|ps| {
            if let Some(p) = ps.get_mut(part) {
                if !p.samples.iter().any(|s| s.index == sample.index) {
                    p.samples.push(sample);
                }
                if p.samples.len() == p.runs && p.output.is_none() {
                    p.output = Some(unc::summarise(&p.base, &p.study, p.samples.clone()).unwrap_or_else(|e| {
                        problems.update(|v| v.push(format!("{}: {e}", p.label)));
                        empty_output(p)
                    }));
                }
            }
            finished = ps.iter().all(|p| p.output.is_some());
        });
        let (done, total) = self.parts.with_untracked(|ps| (ps.iter().map(|p| p.samples.len()).sum(), ps.iter().map(|p| p.runs).sum()));
        self.progress.set(if finished { Progress::Done { ms: dom::now_ms() - self.started.get_value() } } else { Progress::Running { done, total } });
        if finished {
            self.state.study_running.set(false);
            self.parts.notify();
        } else if !self.figures_due.get_value() {
            self.figures_due.set_value(true);
            dom::after_ms(FIGURES_MS, move || {
                self.figures_due.set_value(false);
                self.parts.notify();
            });
        }
    }

    /// The study as the form says, checked; or the problems, shown.
    fn run(self) {
        let (state, problems) = (self.state, self.problems);
        problems.set(vec![]);
        if state.errors.with_untracked(|e| !e.is_empty()) {
            problems.set(vec!["the scenario has problems: fix them before a study".into()]);
            return;
        }
        // The rows as the texts say.
        let mut errs = vec![];
        let mut current = self.rows.get_untracked();
        self.texts.with_untracked(|t| {
            for (r, (k, a, b)) in current.iter_mut().zip(t) {
                if r.on {
                    match parse_row(k, a, b, r) {
                        Ok(d) => r.distribution = d,
                        Err(e) => errs.push(e),
                    }
                }
            }
        });
        let n = self.samples.get_untracked().trim().parse::<usize>().ok().filter(|n| (1..=MAX_APP_SAMPLES).contains(n));
        let Some(n) = n else {
            errs.push(format!("samples: a whole number from 1 to {MAX_APP_SAMPLES}"));
            problems.set(errs);
            return;
        };
        let Ok(seed_v) = self.seed.get_untracked().trim().parse::<u64>() else {
            errs.push(format!("seed: a whole number from 0 to {}", u64::MAX));
            problems.set(errs);
            return;
        };
        let w = self.workers.get_untracked().trim().parse::<usize>().ok().filter(|w| (1..=MAX_WORKERS).contains(w));
        let Some(w) = w else {
            errs.push(format!("workers: a whole number from 1 to {MAX_WORKERS}"));
            problems.set(errs);
            return;
        };
        if !errs.is_empty() {
            problems.set(errs);
            return;
        }
        self.rows.set(current.clone());
        let base = state.scenario.get_untracked();
        let active: Vec<&Row> = current.iter().filter(|r| r.on && r.unavailable.is_none()).collect();
        let study = Study { inputs: active.iter().map(|r| Input { path: r.path.clone(), distribution: r.distribution.clone() }).collect(), samples: n, seed: seed_v, method: self.method.get_untracked() };
        let mut new_parts = vec![(state.current_label.get_untracked().unwrap_or_else(|| "current scenario".into()), base.clone(), study.clone())];
        let cmp = self.compare.get_untracked();
        if let Some(p) = presets::find(&cmp) {
            let other = p.scenario();
            let moved = Study {
                inputs: active.iter().map(|r| Input { path: r.path.clone(), distribution: rebase(&r.distribution, r.follow, value_at(&base, &r.path), value_at(&other, &r.path)) }).collect(),
                ..study.clone()
            };
            new_parts.push((p.title.clone(), other, moved));
        }
        let mut built = vec![];
        let mut runs = vec![];
        for (k, (label, b, st)) in new_parts.into_iter().enumerate() {
            let pr = st.check(&b);
            if !pr.is_empty() {
                problems.set(pr.into_iter().map(|e| format!("{label}: {e}")).collect());
                return;
            }
            let design = match st.design() {
                Ok(d) => d,
                Err(e) => {
                    problems.set(vec![format!("{label}: samples: {e}")]);
                    return;
                }
            };
            for i in 0..design.runs() {
                match st.drawn(&design, i) {
                    Ok(d) => runs.push((k, i, d)),
                    Err(e) => {
                        problems.set(vec![format!("{label}: {e}")]);
                        return;
                    }
                }
            }
            built.push(Part { label, base: b, runs: design.runs(), study: st, samples: vec![], output: None });
        }
        let total = runs.len();
        let id = self.job_id.get_value() + 1;
        self.job_id.set_value(id);
        self.log.set_value(vec![]);
        self.parts.set(built);
        self.started.set_value(dom::now_ms());
        self.progress.set(Progress::Running { done: 0, total });
        self.state.study_running.set(true);
        self.ensure_pool();
        let bases = self.parts.with_untracked(|ps| ps.iter().map(|p| p.base.clone()).collect());
        self.pool.with_value(|p| {
            if let Some(p) = p {
                p.start(id, bases, runs, w);
            }
        });
        // The study travels in the link from now on.
        let link = StudyLink { study, compare: presets::find(&cmp).map(|p| p.id.clone()) };
        state.study_link.set(crate::study::link::encode(&link).ok());
        state.sync_link();
        self.from_link.set(false);
    }

    /// The pool, started (with its workers warmed on the current scenario) when there is none.
    fn ensure_pool(self) {
        if self.pool.with_value(|p| p.is_some()) {
            return;
        }
        let pool = Pool::new(move |ev| self.on_sample(ev));
        let workers = self.workers.get_untracked().trim().parse::<usize>().unwrap_or_else(|_| default_workers());
        if self.state.errors.with_untracked(|e| e.is_empty()) {
            pool.warm(&self.state.scenario.get_untracked(), workers);
        }
        self.pool.set_value(Some(pool));
    }

    fn cancel(self) {
        self.state.study_running.set(false);
        self.pool.with_value(|p| {
            if let Some(p) = p {
                p.cancel();
            }
        });
        if let Progress::Running { done, total } = self.progress.get_untracked() {
            self.progress.set(Progress::Cancelled { done, total });
        }
        self.job_id.update_value(|i| *i += 1);
    }

    /// The complete outputs with their studies' labels.
    fn outputs<R>(self, f: impl FnOnce(&[(&str, &UncertaintyOutput)]) -> R) -> R {
        self.parts.with(|ps| f(&ps.iter().filter_map(|p| Some((p.label.as_str(), p.output.as_ref()?))).collect::<Vec<_>>()))
    }

    fn download(self, name: &str, ext: &str, mime: &str, text: Result<String, String>) {
        if let Err(e) = text.and_then(|t| dom::download_text(&super::io::export_name(name, ext), mime, &t)) {
            self.state.banner.set(Some(format!("{} export failed: {e}", ext.to_uppercase())));
        }
    }
}

#[component]
pub fn UncertaintyPanel() -> impl IntoView {
    let p = Panel::new(expect_context::<AppState>());
    // A link opened on the running page brings its study here too.
    Effect::new(move |first: Option<()>| {
        let l = p.state.linked_study.get();
        if first.is_some() {
            if let Some(l) = l {
                p.follow_link(l);
            }
        }
    });
    install_test_hook(p.parts, p.progress, p.log);
    let open = p.open;
    // Opening the panel starts the pool and warms its workers while the study is being set up
    // (once the page's first results are in: not beside the first run).
    let state = p.state;
    Effect::new(move |_| {
        if open.get() && state.results.with(|r| r.is_some()) {
            p.ensure_pool();
        }
    });
    view! {
        <details class="study uncertainty" data-testid="uncertainty" prop:open=move || open.get() on:toggle=move |ev| {
            use wasm_bindgen::JsCast;
            if let Some(d) = ev.target().and_then(|t| t.dyn_into::<web_sys::HtmlDetailsElement>().ok()) { open.set(d.open()); }
        }>
            <summary><h2>"Uncertainty"</h2></summary>
            <p class="hint">"How sure is this prediction? The inputs below are not known exactly on a real crossing; the study draws them from the distributions you give (Latin hypercube), runs the current scenario once per draw, and shows the spread of the results. The other inputs are those of the current scenario."</p>
            <InputRows p=p/>
            <StudyForm p=p/>
            <RunProgress p=p/>
            <BandFigures p=p/>
            <ResultTables p=p/>
            <SensitivityCard p=p/>
            {explanation()}
        </details>
    }
}

/// One editor per input: on/off, the distribution's kind and its two numbers (display units).
#[component]
fn InputRows(p: Panel) -> impl IntoView {
    let Panel { rows, texts, layout, .. } = p;
    let row_views = move || {
        layout.track();
        rows.with_untracked(|rs| {
            rs.iter()
                .enumerate()
                .map(|(i, r)| {
                    let r = r.clone();
                    let disabled = r.unavailable.is_some();
                    let kind = move || texts.with(|t| t.get(i).map(|t| t.0.clone()).unwrap_or_default());
                    let names = move || {
                        let k = kind();
                        match k.as_str() {
                            "normal" => ("mean", "SD"),
                            "lognormal" => ("median", "factor"),
                            "choice" => ("values", ""),
                            _ => ("from", "to"),
                        }
                    };
                    let set = move |j: usize, v: String| {
                        texts.update(|t| {
                            if let Some(t) = t.get_mut(i) {
                                match j {
                                    0 => t.0 = v,
                                    1 => t.1 = v,
                                    _ => t.2 = v,
                                }
                            }
                        })
                    };
                    let unit = r.unit;
                    let tid = r.path.replace(['.', '[', ']'], "-");
                    let tid_b = format!("unc-b-{tid}");
                    view! {
                        <div class="unc-row" class:off=move || !rows.with(|rs| rs.get(i).is_some_and(|r| r.on)) data-testid=format!("unc-row-{tid}")>
                            <label class="unc-name" title=r.path.clone()>
                                <input type="checkbox" prop:checked=r.on && !disabled disabled=disabled data-testid=format!("unc-on-{tid}")
                                    on:change=move |ev| { let on = event_target_checked(&ev); rows.update(|rs| if let Some(r) = rs.get_mut(i) { r.on = on; }); }/>
                                " " {r.label.clone()}
                            </label>
                            <select aria-label=format!("{} distribution", r.label) disabled=disabled on:change=move |ev| set(0, event_target_value(&ev)) data-testid=format!("unc-kind-{tid}")>
                                {["uniform", "normal", "lognormal", "choice"].map(|k| view! { <option value=k selected=move || kind() == k>{k}</option> }).collect_view()}
                            </select>
                            <label>{move || names().0} " " <input type="text" size="7" disabled=disabled prop:value=move || texts.with(|t| t.get(i).map(|t| t.1.clone()).unwrap_or_default()) on:change=move |ev| set(1, event_target_value(&ev)) data-testid=format!("unc-a-{tid}")/></label>
                            <Show when=move || kind() != "choice">
                                <label>{move || names().1} " " <input type="text" size="7" disabled=disabled prop:value=move || texts.with(|t| t.get(i).map(|t| t.2.clone()).unwrap_or_default()) on:change=move |ev| set(2, event_target_value(&ev)) data-testid=tid_b.clone()/></label>
                            </Show>
                            <span class="unit">{move || if kind() == "lognormal" { format!("{unit} (factor: –)") } else { unit.to_string() }}</span>
                            {r.unavailable.clone().map(|why| view! { <span class="hint">{why}</span> })}
                        </div>
                    }
                })
                .collect_view()
        })
    };
    view! { <div class="unc-rows">{row_views}</div> }
}

/// Budget, seed, method, workers, the preset to compare with, the buttons, and what Run will run.
#[component]
fn StudyForm(p: Panel) -> impl IntoView {
    let Panel { samples, seed, method, workers, compare, .. } = p;
    let running = move || p.running();
    view! {
        <div class="study-form">
            <label>"samples " <input type="text" inputmode="numeric" size="5" data-testid="unc-samples" prop:value=move || samples.get() on:input=move |ev| samples.set(event_target_value(&ev))/></label>
            <label>"seed " <input type="text" inputmode="numeric" size="8" data-testid="unc-seed" prop:value=move || seed.get() on:change=move |ev| seed.set(event_target_value(&ev))/></label>
            <label>"method "
                <select data-testid="unc-method" on:change=move |ev| if let Ok(m) = Method::parse(&event_target_value(&ev)) { method.set(m); }>
                    {[(Method::Auto, "automatic (by the number of runs)"), (Method::Lhs, "Latin hypercube (percentiles only)"), (Method::Sobol, "Sobol indices"), (Method::Morris, "Morris screening")].map(|(m, l)| view! {
                        <option value=crate::study::sensitivity::name(m) selected=move || method.get() == m>{l}</option>
                    }).collect_view()}
                </select>
            </label>
            <label>"workers " <input type="text" inputmode="numeric" size="2" data-testid="unc-workers" prop:value=move || workers.get() on:change=move |ev| workers.set(event_target_value(&ev))/></label>
            <label>"compare as distributions with "
                <select data-testid="unc-compare" on:change=move |ev| compare.set(event_target_value(&ev))>
                    <option value="" selected=move || compare.get().is_empty()>"(nothing)"</option>
                    {presets::all().iter().map(|pr| { let id = pr.id.clone(); let id2 = id.clone(); view! { <option value=id selected=move || compare.get() == id2>{format!("{} ({})", pr.title, pr.group)}</option> } }).collect_view()}
                </select>
            </label>
            <button type="button" on:click=move |_| p.reset() disabled=running data-testid="unc-defaults">"Defaults for this scenario"</button>
            <button type="button" on:click=move |_| p.run() disabled=running data-testid="unc-run">"Run"</button>
            <button type="button" on:click=move |_| p.cancel() disabled=move || !running() data-testid="unc-cancel">"Cancel"</button>
            <Exports p=p/>
        </div>
        <p class="note" data-testid="unc-plan" aria-live="polite">{move || p.plan_text()}</p>
    }
}

/// The progress bar, the status line and the problems.
#[component]
fn RunProgress(p: Panel) -> impl IntoView {
    let Panel { progress, parts, problems, from_link, workers, .. } = p;
    let fraction = move || p.fraction();
    let status = move || match progress.get() {
        Progress::Idle if from_link.get() => "This link holds an uncertainty study: press Run to compute it.".to_string(),
        Progress::Idle => "Runs the current scenario once per draw of the inputs, on a pool of workers.".to_string(),
        Progress::Running { done, total } => format!("{done} of {total} runs…"),
        Progress::Done { ms } => {
            let runs: usize = parts.with(|ps| ps.iter().map(|p| p.runs).sum());
            let failed: usize = parts.with(|ps| ps.iter().filter_map(|p| p.output.as_ref()).map(|o| o.failed).sum());
            format!("{runs} runs in {:.1} s on {} worker(s){}", ms / 1e3, workers.get_untracked(), if failed > 0 { format!("; {failed} failed (left out)") } else { String::new() })
        }
        Progress::Cancelled { done, total } => format!("cancelled after {done} of {total} runs"),
    };
    view! {
        <div class="progress" role="progressbar" aria-label="Runs of the uncertainty study" aria-valuemin="0"
            aria-valuemax=move || fraction().1.to_string() aria-valuenow=move || fraction().0.to_string() data-testid="unc-progress">
            <span class="fill" style:width=move || { let (d, t) = fraction(); format!("{}%", (100 * d).checked_div(t).unwrap_or(0)) }></span>
        </div>
        <p class="note" data-testid="unc-status" aria-live="polite">{status}</p>
        <Show when=move || !problems.with(Vec::is_empty)>
            <ul class="errors" role="alert" data-testid="unc-problems">{move || problems.get().into_iter().map(|e| view! { <li>{e}</li> }).collect_view()}</ul>
        </Show>
    }
}

/// The P5–P95 band figures (ground, force, roughness), redrawn as the runs come in, and whether
/// two compared studies can be told apart.
#[component]
fn BandFigures(p: Panel) -> impl IntoView {
    let Panel { state, parts, .. } = p;
    let style = Memo::new(|_| PlotStyle::default());
    // The current scenario's own run as a grey reference when the study is of the current
    // scenario only.
    let band_figure = move |q: Quantity| {
        Memo::new(move |_| {
            parts.with(|ps| {
                let only_current = ps.len() <= 1 && ps.first().is_some_and(|p| state.results.with(|r| r.as_ref().is_some_and(|r| r.scenario == p.base)));
                let data: Vec<Bands> = ps.iter().filter_map(|p| p.bands(q)).collect();
                let sets: Vec<BandSet> = data.iter().map(Bands::set).collect();
                let labels: Vec<String> = ps.iter().map(|p| p.label.clone()).collect();
                let points = |(c, l): (Vec<f64>, Vec<Option<f64>>)| c.into_iter().zip(l).map(|(x, v)| (x, v.unwrap_or(f64::NAN))).collect::<Vec<_>>();
                state.results.with(|r| {
                    let r = r.as_ref().filter(|_| only_current);
                    match q {
                        Quantity::Ground => percentile_band_figure(&sets, &labels, r.and_then(|r| r.ground.as_ref())),
                        Quantity::Force => force_band_figure(&sets, &labels, r.map(|r| points(unc::force_bands(r))).as_deref()),
                        Quantity::Roughness => roughness_band_figure(&sets, &labels, r.map(|r| { let (m, l, _) = unc::roughness_bands(r); points((m, l)) }).as_deref()),
                    }
                })
            })
        })
    };
    let (bands_figure, force_figure, roughness_figure) = (band_figure(Quantity::Ground), band_figure(Quantity::Force), band_figure(Quantity::Roughness));
    let separation = move || {
        parts.with(|ps| match (ps.first().and_then(|p| p.output.as_ref()), ps.get(1).and_then(|p| p.output.as_ref())) {
            (Some(a), Some(b)) => {
                let (apart, of) = unc::separated_bands(a, b, 0.0, 1e6);
                let list: Vec<String> = apart.iter().map(|f| crate::plots::band_number(*f).map_or_else(|| format_number(*f), crate::plots::nominal_band_label)).collect();
                Some(if apart.is_empty() {
                    format!("The P5–P95 bands overlap in all {of} bands: under this uncertainty the two cannot be told apart by band level.")
                } else {
                    format!("The P5–P95 bands are apart in {} of {of} bands ({} Hz): there the difference is larger than the sampled uncertainty; elsewhere it is not.", apart.len(), list.join(", "))
                })
            }
            _ => None,
        })
    };
    view! {
        <FigureView id="uncertainty-bands" figure=bands_figure style=style aspect=0.5/>
        {move || separation().map(|s| view! { <p class="note" data-testid="unc-separation">{s}</p> })}
        <p class="hint">"Stage 1 and 2 under the same draws: the dynamic contact force on the crossing rail per one-third-octave band, and the equivalent roughness per wavelength band (bands in stage 2's frequency range move with the speed, so at the ends a band may hold fewer runs)."</p>
        <FigureView id="uncertainty-force" figure=force_figure style=style aspect=0.5/>
        <FigureView id="uncertainty-roughness" figure=roughness_figure style=style aspect=0.5/>
    }
}

/// A figure with its standard error, to the precision that supports ([`unc::to_precision`]),
/// scaled to the display unit by `f`.
fn shown_at(x: Option<f64>, se: Option<f64>, f: f64) -> String {
    x.map_or("–".to_string(), |x| to_precision(x * f, se.map(|s| s * f.abs())))
}

/// The key numbers (live), the assessment metrics and each criterion's probability of not being
/// met (once every run is in), each figure to the precision the sample supports.
#[component]
fn ResultTables(p: Panel) -> impl IntoView {
    let Panel { parts, .. } = p;
    let key_table = move || {
        parts.with(|ps| {
            ps.iter()
                .flat_map(|p| {
                    let spreads: Vec<(&str, &str, f64, Spread)> = KEY_ROWS
                        .iter()
                        .map(|(name, label, unit, f)| {
                            let sp = match &p.output {
                                Some(o) => o.key_numbers.get(*name).cloned().unwrap_or_else(|| Spread::of(vec![])),
                                None => Spread::of(p.samples.iter().filter(|s| s.error.is_none()).filter_map(|s| s.key.as_ref().map(unc::named_scalars)).filter_map(|m| m.get(*name).copied().flatten())),
                            };
                            (*label, *unit, *f, sp)
                        })
                        .collect();
                    let label = p.label.clone();
                    spreads.into_iter().map(move |(what, unit, f, sp)| {
                        view! { <tr><td>{label.clone()}</td><td>{format!("{what} [{unit}]")}</td><td>{shown_at(sp.p5, sp.p5_se, f)}</td><td>{shown_at(sp.p50, sp.p50_se, f)}</td><td>{shown_at(sp.p95, sp.p95_se, f)}</td><td>{shown_at(sp.mean, sp.mean_se, f)}</td><td>{sp.count}</td></tr> }
                    })
                })
                .collect_view()
        })
    };
    let metric_table = move || {
        p.outputs(|outs| {
            outs.iter()
                .flat_map(|(label, o)| {
                    let label = label.to_string();
                    o.metrics.iter().map(move |m| {
                        let sp = &m.spread;
                        view! { <tr><td>{label.clone()}</td><td title=m.name.clone()>{m.symbol.clone()}</td><td>{m.unit.clone()}</td><td>{shown_at(sp.p5, sp.p5_se, 1.0)}</td><td>{shown_at(sp.p50, sp.p50_se, 1.0)}</td><td>{shown_at(sp.p95, sp.p95_se, 1.0)}</td><td>{sp.count}</td></tr> }
                    })
                })
                .collect_view()
        })
    };
    let criteria_table = move || {
        p.outputs(|outs| {
            outs.iter()
                .flat_map(|(label, o)| {
                    let label = label.to_string();
                    o.criteria.iter().map(move |c| {
                        let se = c.p_not_met_se.filter(|s| *s > 0.0).or(Some(0.01));
                        let ci = c.interval_95.map_or("–".to_string(), |[a, b]| format!("{}–{}", to_precision(a, se), to_precision(b, se)));
                        let checks: Vec<String> = c.checks.iter().map(|(k, n)| if c.checks.len() > 1 { format!("{k} ({n} runs)") } else { k.clone() }).collect();
                        view! { <tr><td>{label.clone()}</td><td>{c.standard.clone()}</td><td class="words">{checks.join("; ")}</td><td>{shown_at(c.p_not_met, se, 1.0)}</td><td>{ci}</td><td>{c.runs}</td></tr> }
                    })
                })
                .collect_view()
        })
    };
    let assumes = move || p.outputs(|outs| outs.first().map(|(_, o)| o.exceedance_interval.clone()).unwrap_or_default());
    let done = move || p.outputs(|outs| !outs.is_empty());
    view! {
        <details class="data-table" open>
            <summary>"Key numbers over the runs"</summary>
            <table data-testid="unc-keys">
                <thead><tr><th scope="col">"study"</th><th scope="col">"key number"</th><th scope="col">"P5"</th><th scope="col">"P50"</th><th scope="col">"P95"</th><th scope="col">"mean"</th><th scope="col">"runs"</th></tr></thead>
                <tbody>{key_table}</tbody>
            </table>
            <p class="hint">"Each figure is rounded to the leading digit of its standard error (the precision the runs support); the JSON export keeps every digit and the standard errors."</p>
        </details>
        <Show when=done>
            <details class="data-table" open>
                <summary>"Assessment metrics over the runs"</summary>
                <table data-testid="unc-metrics">
                    <thead><tr><th scope="col">"study"</th><th scope="col">"metric"</th><th scope="col">"unit"</th><th scope="col">"P5"</th><th scope="col">"P50"</th><th scope="col">"P95"</th><th scope="col">"runs"</th></tr></thead>
                    <tbody>{metric_table}</tbody>
                </table>
            </details>
            <details class="data-table" open>
                <summary>"How sure is each verdict: probability that a criterion is not met"</summary>
                <table data-testid="unc-criteria">
                    <thead><tr><th scope="col">"study"</th><th scope="col">"standard"</th><th scope="col" class="words">"check"</th><th scope="col">"P(not met) [-]"</th><th scope="col">"95 % interval [-]"</th><th scope="col">"runs"</th></tr></thead>
                    <tbody>{criteria_table}</tbody>
                </table>
                <p class="hint">{assumes}</p>
            </details>
        </Show>
    }
}

/// Which input matters most, for the output chosen: the chart and the table with the intervals
/// and flags.
#[component]
fn SensitivityCard(p: Panel) -> impl IntoView {
    let Panel { parts, ranked, .. } = p;
    let style = Memo::new(|_| PlotStyle::default());
    let unit_of = |name: &str| RANKED.iter().find(|r| r.0 == name).map_or("", |r| r.2);
    let sens_figure = Memo::new(move |_| {
        let name = ranked.get();
        let unit = unit_of(&name);
        let label = RANKED.iter().find(|r| r.0 == name).map_or(name.as_str(), |r| r.1);
        let words = |p: &str| super::words::path_label(p);
        parts.with(|ps| match ps.first().and_then(|p| p.output.as_ref()) {
            Some(o) => sensitivity_figure(o, &name, label, unit, &words),
            None => Figure { empty_message: "The ranking follows once every run is in.".into(), ..sensitivity_figure(&empty_of(ps.first()), &name, label, unit, &words) },
        })
    });
    let ranking_table = move || {
        parts.with(|ps| {
            let o = ps.first().and_then(|p| p.output.as_ref())?;
            let r = o.sensitivity.outputs.get(&ranked.get())?;
            let place = |n: &str| o.study.inputs.iter().position(|i| i.path == n).map_or(0, |p| p + 1);
            // An index to the precision of its interval (half-width / 1.96 as its standard error).
            let with_ci = |x: Option<f64>, ci: Option<[f64; 2]>| match (x, ci) {
                (Some(x), Some([a, b])) => {
                    let se = Some((b - a) / (2.0 * unc::Z95));
                    format!("{} [{}, {}]", to_precision(x, se), to_precision(a, se), to_precision(b, se))
                }
                (x, _) => shown_at(x, None, 1.0),
            };
            Some(view! {
                <table class="ranking" data-testid="uncertainty-ranking">
                    <caption>{format!("Ranking by {}: {}", crate::plots::method_words(&o.sensitivity.method), o.sensitivity.estimators)}</caption>
                    <thead><tr><th scope="col">"input"</th><th scope="col">"field"</th><th scope="col">"S_i [95 % interval]"</th><th scope="col">"S_Ti [95 % interval]"</th><th scope="col">{format!("μ* ± se [{} per unit of probability]", unit_of(&ranked.get()))}</th><th scope="col">{format!("σ [{}]", unit_of(&ranked.get()))}</th><th scope="col">"σ/μ* [-]"</th><th scope="col">"flags"</th></tr></thead>
                    <tbody>{r.inputs.iter().map(|x| {
                        let mu = x.mu_star.map(|m| format!("{} ± {}", to_precision(m, x.mu_star_se), x.mu_star_se.map_or("–".into(), |s| to_precision(s, Some(s))))).unwrap_or_else(|| "–".into());
                        view! { <tr><td>{place(&x.input)}</td><td title=x.input.clone()>{super::words::path_label(&x.input)}</td><td>{with_ci(x.first_order, x.first_order_ci)}</td><td>{with_ci(x.total, x.total_ci)}</td><td>{mu}</td><td>{shown_at(x.sigma, None, 1.0)}</td><td>{x.sigma_over_mu_star().map_or("–".to_string(), |r| format!("{r:.2}"))}</td><td class="flags">{x.flags.join("; ")}</td></tr> }
                    }).collect_view()}</tbody>
                </table>
                {o.sensitivity.note.clone().map(|n| view! { <p class="note" data-testid="unc-ranking-note">{n}</p> })}
            })
        })
    };
    let export_csv = move |_| {
        let name = ranked.get_untracked();
        let text = parts.with_untracked(|ps| ps.first().and_then(|p| p.output.as_ref()).map(|o| crate::plots::ranking_csv(o, &name)).ok_or_else(|| "no study yet".to_string()));
        p.download("uncertainty-ranking", "csv", "text/csv", text);
    };
    view! {
        <label class="study-form">"rank the inputs for "
            <select data-testid="unc-ranked" on:change=move |ev| ranked.set(event_target_value(&ev))>
                {RANKED.map(|(n, l, _)| view! { <option value=n>{l}</option> }).collect_view()}
            </select>
            <button type="button" class="small" on:click=export_csv disabled=move || p.outputs(|o| o.is_empty()) data-testid="unc-ranking-csv" title="The ranking with its intervals and flags as CSV">"CSV"</button>
        </label>
        <FigureView id="uncertainty-sensitivity" figure=sens_figure style=style aspect=0.42/>
        {ranking_table}
    }
}

/// The study's output as JSON (the CLI's schema) and its metric and criterion tables as CSV.
#[component]
fn Exports(p: Panel) -> impl IntoView {
    let has_output = move || p.parts.with(|ps| !ps.is_empty() && ps.iter().all(|p| p.output.is_some()));
    let export_json = move |_| {
        let text = p.parts.with_untracked(|ps| {
            let outs: Vec<&UncertaintyOutput> = ps.iter().filter_map(|p| p.output.as_ref()).collect();
            match outs.as_slice() {
                [one] => serde_json::to_string_pretty(one),
                many => serde_json::to_string_pretty(many),
            }
        });
        p.download("uncertainty", "json", "application/json", text.map_err(|e| e.to_string()));
    };
    let export_metrics = move |_| p.download("uncertainty-metrics", "csv", "text/csv", Ok(p.outputs(crate::plots::metrics_csv)));
    let export_criteria = move |_| p.download("uncertainty-criteria", "csv", "text/csv", Ok(p.outputs(crate::plots::criteria_csv)));
    view! {
        <button type="button" on:click=export_json disabled=move || !has_output() data-testid="unc-json" title="The study's output, crossvib-uncertainty/1 as the CLI writes it">"JSON"</button>
        <button type="button" on:click=export_metrics disabled=move || !has_output() data-testid="unc-metrics-csv" title="P5/P50/P95 of every assessment metric with their standard errors">"Metrics CSV"</button>
        <button type="button" on:click=export_criteria disabled=move || !has_output() data-testid="unc-criteria-csv" title="P(not met) of every criterion with its Wilson interval">"Criteria CSV"</button>
    }
}

/// An output with no runs, for the figures before a study is complete.
fn empty_of(p: Option<&Part>) -> UncertaintyOutput {
    let study = p.map_or(Study { inputs: vec![], samples: 1, seed: 0, method: Method::Lhs }, |p| p.study.clone());
    UncertaintyOutput {
        schema: unc::SCHEMA.into(),
        scenario: Scenario::default(),
        method: study.method,
        study,
        base: 0,
        runs: 0,
        failed: 0,
        percentile_estimator: unc::PERCENTILE_ESTIMATOR.into(),
        band_hz: vec![],
        level_reference_m_per_s: 0.0,
        ground_bands: BandSpread::default(),
        force_band_hz: vec![],
        force_bands: BandSpread::default(),
        roughness_band_m: vec![],
        roughness_bands: BandSpread::default(),
        roughness_flagged_runs: vec![],
        key_numbers: Default::default(),
        plan: Default::default(),
        metrics: vec![],
        criteria: vec![],
        exceedance_interval: String::new(),
        sensitivity: unc::SensitivityOutput { method: "none".into(), estimators: String::new(), note: None, outputs: Default::default() },
        samples: vec![],
    }
}

fn empty_output(p: &Part) -> UncertaintyOutput {
    empty_of(Some(p))
}

/// What a P5–P95 band means and what it does not ([`super::explain::UNCERTAINTY`]).
fn explanation() -> impl IntoView {
    let e = &super::explain::UNCERTAINTY;
    view! {
        <details class="explain" data-testid="unc-explain">
            <summary>{e.title}</summary>
            {e.computes.iter().map(|p| view! { <p>{*p}</p> }).collect_view()}
            <p class="look-for-title"><strong>"What it does not mean"</strong></p>
            <ul>{e.look_for.iter().map(|p| view! { <li>{*p}</li> }).collect_view()}</ul>
            <p class="doc-links">"More: "
                <a href=super::docs::href("model", Some(e.section)) target="_blank" rel="noopener">"uncertainty studies in the model description"</a>
            </p>
        </details>
    }
}

/// `window.crossvibTest.uncertainty()`: the panel's progress, every run's worker, cache hits and
/// time, and the outputs (JSON, as the CLI writes them), for the browser tests and the benchmark.
fn install_test_hook(parts: RwSignal<Vec<Part>>, progress: RwSignal<Progress>, log: StoredValue<RunLog>) {
    let Ok(w) = dom::window() else { return };
    let Ok(api) = js_sys::Reflect::get(&w, &"crossvibTest".into()) else { return };
    if !api.is_object() {
        return;
    }
    let f = Closure::<dyn Fn() -> JsValue>::new(move || {
        let (state, ms) = match progress.get_untracked() {
            Progress::Idle => ("idle", None),
            Progress::Running { .. } => ("running", None),
            Progress::Done { ms } => ("done", Some(ms)),
            Progress::Cancelled { .. } => ("cancelled", None),
        };
        let runs: Vec<serde_json::Value> = log.with_value(|l| l.iter().map(|(p, i, w, c, ms)| serde_json::json!({"part": p, "index": i, "worker": w, "cached": c, "ms": ms})).collect());
        let json = parts.with_untracked(|ps| {
            serde_json::json!({
                "state": state,
                "ms": ms,
                "done": ps.iter().map(|p| p.samples.len()).sum::<usize>(),
                "total": ps.iter().map(|p| p.runs).sum::<usize>(),
                "runs": runs,
                "outputs": ps.iter().map(|p| p.output.as_ref().and_then(|o| serde_json::to_value(o).ok())).collect::<Vec<_>>(),
            })
            .to_string()
        });
        JsValue::from_str(&json)
    });
    let _ = js_sys::Reflect::set(&api, &"uncertainty".into(), f.as_ref());
    f.forget();
}
