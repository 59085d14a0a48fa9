//! The parameter-study panel: one field of the current scenario over a range, run in a worker of
//! its own (so that editing and the main results are never held up), drawn as one key number
//! against the value. The physics is `crate::study`; the figure is `plots::study_figure`.

use super::chart::FigureView;
use super::fields::{format_number, parse_number};
use super::protocol::{Reply, Request};
use super::state::AppState;
use super::worker_client::{Event, WorkerClient};
use crate::plots::{study_figure, PlotStyle, StudyMetric};
use crate::study::{parameter, values, StudyPoint, PARAMETERS};
use leptos::prelude::*;

/// At most this many runs per study.
const MAX_POINTS: usize = 25;

#[derive(Debug, Clone, PartialEq)]
enum Progress {
    Idle,
    Running { done: usize, total: usize },
    Done,
    Failed(String),
}

#[component]
pub fn StudyPanel() -> impl IntoView {
    let state = expect_context::<AppState>();
    let path = RwSignal::new(PARAMETERS[0].path.to_string());
    let from = RwSignal::new(format_number(PARAMETERS[0].from));
    let to = RwSignal::new(format_number(PARAMETERS[0].to));
    let count = RwSignal::new("7".to_string());
    let metric = RwSignal::new(StudyMetric::OverallLevel);
    let points: RwSignal<Vec<StudyPoint>> = RwSignal::new(vec![]);
    // The parameter the shown points belong to (the select may have moved on).
    let shown = RwSignal::new(PARAMETERS[0].path.to_string());
    let progress = RwSignal::new(Progress::Idle);
    let problem = RwSignal::new(None::<String>);
    let study_id = StoredValue::new(0u64);
    let client: StoredValue<Option<WorkerClient>, LocalStorage> = StoredValue::new_local(None);

    let on_event = move |ev: Event| match ev {
        Event::Reply(Reply::StudyPoint { id, index, total, point }) if id == study_id.get_value() => {
            points.update(|p| {
                if index == p.len() {
                    p.push(*point);
                }
            });
            progress.set(Progress::Running { done: index + 1, total });
        }
        Event::Reply(Reply::StudyDone { id }) if id == study_id.get_value() => progress.set(Progress::Done),
        Event::Reply(Reply::BadRequest { message }) => progress.set(Progress::Failed(message)),
        Event::Crashed(message) => progress.set(Progress::Failed(format!("the study's worker stopped: {message}"))),
        _ => {}
    };

    let choose = move |p: &str| {
        if let Some(param) = parameter(p) {
            path.set(param.path.to_string());
            from.set(format_number(param.from));
            to.set(format_number(param.to));
        }
    };

    let run = move |_| {
        let Some(param) = parameter(&path.get_untracked()) else { return };
        let (a, b, n) = (parse_number(&from.get_untracked()), parse_number(&to.get_untracked()), parse_number(&count.get_untracked()));
        let (Some(a), Some(b), Some(n)) = (a, b, n) else {
            problem.set(Some("from, to and runs must be numbers".into()));
            return;
        };
        if !(n >= 2.0 && n <= MAX_POINTS as f64 && n.fract() == 0.0) {
            problem.set(Some(format!("runs: a whole number from 2 to {MAX_POINTS}")));
            return;
        }
        if state.errors.with_untracked(|e| !e.is_empty()) {
            problem.set(Some("the scenario has problems: fix them before a study".into()));
            return;
        }
        problem.set(None);
        let si: Vec<f64> = values(a, b, n as usize).into_iter().map(|v| v / param.factor).collect();
        let id = study_id.get_value() + 1;
        study_id.set_value(id);
        points.set(vec![]);
        shown.set(param.path.to_string());
        progress.set(Progress::Running { done: 0, total: si.len() });
        if client.with_value(|c| c.is_none()) {
            client.set_value(Some(WorkerClient::new(on_event)));
        }
        let request = Request::Study { id, base: Box::new(state.scenario.get_untracked()), path: param.path.to_string(), values: si };
        client.with_value(|c| {
            if let Some(c) = c {
                c.request(id, &request)
            }
        });
    };

    let figure = Memo::new(move |_| {
        let param = parameter(&shown.get()).unwrap_or(PARAMETERS[0]);
        points.with(|p| study_figure(&param, p, metric.get()))
    });
    let style = Memo::new(|_| PlotStyle::default());
    let refused = move || {
        points.with(|p| {
            p.iter()
                .filter_map(|p| p.error.as_ref().map(|e| format!("{}: {e}", format_number(p.value * parameter(&shown.get()).map_or(1.0, |q| q.factor)))))
                .collect::<Vec<_>>()
        })
    };
    let status = move || match progress.get() {
        Progress::Idle => "Runs the current scenario once per value, in a worker of its own.".to_string(),
        Progress::Running { done, total } => format!("running {done} of {total}…"),
        Progress::Done => format!("{} runs done", points.with(Vec::len)),
        Progress::Failed(e) => format!("the study failed: {e}"),
    };
    let unit = move || parameter(&path.get()).map(|p| p.unit).unwrap_or("");

    view! {
        <details class="study" data-testid="study">
            <summary><h2>"Parameter study"</h2></summary>
            <p class="hint">"How one input shapes the result: the seed's Fig. 4 compares speeds, wheels, crossings and track stiffness the same way. The other inputs are those of the current scenario."</p>
            <div class="study-form">
                <label>"Parameter "
                    <select data-testid="study-parameter" on:change=move |ev| choose(&event_target_value(&ev))>
                        {PARAMETERS.iter().map(|p| view! { <option value=p.path selected=move || path.get() == p.path>{p.label}</option> }).collect_view()}
                    </select>
                </label>
                <label>"from " <input type="text" inputmode="decimal" size="6" data-testid="study-from" prop:value=move || from.get() on:change=move |ev| from.set(event_target_value(&ev))/> " " {unit}</label>
                <label>"to " <input type="text" inputmode="decimal" size="6" data-testid="study-to" prop:value=move || to.get() on:change=move |ev| to.set(event_target_value(&ev))/> " " {unit}</label>
                <label>"runs " <input type="text" inputmode="numeric" size="3" data-testid="study-count" prop:value=move || count.get() on:change=move |ev| count.set(event_target_value(&ev))/></label>
                <label>"show "
                    <select data-testid="study-metric" on:change=move |ev| {
                        let v = event_target_value(&ev);
                        if let Some(m) = StudyMetric::ALL.iter().find(|m| m.id() == v) {
                            metric.set(*m);
                        }
                    }>
                        {StudyMetric::ALL.iter().map(|m| view! { <option value=m.id()>{m.short()}</option> }).collect_view()}
                    </select>
                </label>
                <button type="button" on:click=run data-testid="study-run"
                    disabled=move || matches!(progress.get(), Progress::Running { .. })>"Run study"</button>
            </div>
            <p class="note" data-testid="study-status" aria-live="polite">{status}</p>
            {move || problem.get().map(|e| view! { <p class="errors" role="alert">{e}</p> })}
            <Show when=move || !refused().is_empty()>
                <ul class="errors" data-testid="study-refused">{move || refused().into_iter().map(|e| view! { <li>{e}</li> }).collect_view()}</ul>
            </Show>
            <FigureView id="study" figure=figure style=style aspect=0.45/>
        </details>
    }
}
