//! The Mitigation card (issue 23): measure presets with their typical parameters, a mode, a baseline
//! (the current scenario or a pinned one) and a ranking metric; the study (`study::mitigate`) runs in
//! a worker of its own. Shows the insertion loss per band (chart, table, CSV), the metrics and
//! verdicts before and after per measure, and the ranking. "Apply to the scenario" puts a measure in
//! the scenario, and so in the share link (`track.measures`, `crossing.…`, `speed`, `vehicle.…`).

use super::chart::FigureView;
use super::protocol::{Reply, Request};
use super::state::AppState;
use super::worker_client::{Event, WorkerClient};
use crate::format::{sig, signed};
use crate::plots::{insertion_loss_figure, ranking_figure, PlotStyle};
use crate::study::mitigate::{preset, Measure, MitigationOutput, Mode, PRESETS};
use crate::study::mitigation_link::{LinkedMeasure, MitigationLink};
use leptos::prelude::*;

/// The metric ranked by unless the user picks another (CLI `--rank-by` default).
const DEFAULT_RANK_BY: &str = "fta_lv_max_vdb";

#[derive(Debug, Clone, PartialEq)]
enum Progress {
    Idle,
    Running,
    Done,
    Failed(String),
}

/// A preset's label for a measure name (the name itself when it is no preset).
fn label(name: &str) -> String {
    preset(name).map_or_else(|| name.to_string(), |p| p.label.to_string())
}

/// The measures the card starts with.
const DEFAULT_CHOSEN: [&str; 3] = ["soft_usp", "ubm", "soft_rail_pads"];

/// The card's choice as the share link carries it: the chosen presets in the presets' order.
fn choice_of(chosen: &[String], values: &[Vec<String>], mode: Mode, rank_by: String) -> MitigationLink {
    let measures = PRESETS
        .iter()
        .zip(values)
        .filter(|(p, _)| chosen.iter().any(|k| k == p.key))
        .map(|(p, v)| LinkedMeasure { key: p.key.to_string(), values: v.clone() })
        .collect();
    MitigationLink { measures, mode, rank_by }
}

/// The card's defaults: three measures at their presets' values, fast, ranked by FTA L_V,max.
fn default_choice() -> MitigationLink {
    let measures = PRESETS
        .iter()
        .filter(|p| DEFAULT_CHOSEN.contains(&p.key))
        .map(|p| LinkedMeasure { key: p.key.to_string(), values: p.edits.iter().map(|(_, v)| v.to_string()).collect() })
        .collect();
    MitigationLink { measures, mode: Mode::Fast, rank_by: DEFAULT_RANK_BY.to_string() }
}

/// The card's signals' values (chosen keys, every preset's values, mode, metric) for a choice; a
/// preset not chosen keeps its typical values.
fn card_of(l: &MitigationLink) -> (Vec<String>, Vec<Vec<String>>, Mode, String) {
    let values = PRESETS
        .iter()
        .map(|p| match l.measures.iter().find(|m| m.key == p.key) {
            Some(m) => m.values.clone(),
            None => p.edits.iter().map(|(_, v)| v.to_string()).collect(),
        })
        .collect();
    (l.measures.iter().map(|m| m.key.clone()).collect(), values, l.mode, l.rank_by.clone())
}

/// The measure of preset `key` with the card's edited values.
fn measure_of(key: &str, values: &[String]) -> Option<Measure> {
    let p = preset(key)?;
    let edits = p.edits.iter().zip(values).map(|((path, _), v)| (path.to_string(), v.trim().to_string())).collect();
    Some(Measure { name: p.key.to_string(), edits })
}

fn verdict(met: bool, margin: Option<f64>, unit: &str) -> String {
    let m = match (margin, unit) {
        (Some(m), "dB") => format!(" ({} dB)", signed(m, 3)),
        (Some(m), _) => format!(" (limit ÷ value {})", sig(m, 3)),
        (None, _) => String::new(),
    };
    format!("{}{m}", if met { "met" } else { "exceeded" })
}

const TEACHING: &str = "A resilient element (pad, mat) under a mass makes a new mass–spring resonance f0 = √(k/m)/2π, lower the softer it is. Below f0 the element passes the force unchanged; near f0 it amplifies (only the damping η limits the peak); only above about √2·f0 does it pass less than a rigid mount, falling 12 dB per octave. So a soft pad or mat shows negative insertion loss (an increase) around the track's new resonance and pays off above it. Speed, the crossing and the unsprung mass change the excitation itself instead.";

#[component]
pub fn MitigationCard() -> impl IntoView {
    let state = expect_context::<AppState>();
    // Per preset: chosen, and the values of its edits (as text, editable); a link's choice if it brought one.
    let chosen: RwSignal<Vec<String>> = RwSignal::new(vec![]);
    let values: RwSignal<Vec<Vec<String>>> = RwSignal::new(vec![]);
    let mode = RwSignal::new(Mode::Fast);
    let rank_by = RwSignal::new(String::new());
    let from_link = RwSignal::new(false);
    let restore = move |l: Option<MitigationLink>| {
        let (c, v, m, r) = card_of(l.as_ref().unwrap_or(&default_choice()));
        chosen.set(c);
        values.set(v);
        mode.set(m);
        rank_by.set(r);
        from_link.set(l.is_some());
    };
    restore(state.linked_mitigation.get_untracked());
    // A link opened on the running page brings its choice here too.
    Effect::new(move |first: Option<()>| {
        let l = state.linked_mitigation.get();
        if first.is_some() && l.is_some() {
            restore(l);
        }
    });
    // The choice travels in the share link once it differs from the card's defaults.
    Effect::new(move |_| {
        let l = chosen.with(|c| values.with(|v| choice_of(c, v, mode.get(), rank_by.get())));
        let part = (l != default_choice()).then(|| crate::study::mitigation_link::encode(&l).ok()).flatten();
        if part != state.mitigation_link.get_untracked() {
            state.mitigation_link.set(part);
            state.sync_link();
        }
    });
    // 0 = the current scenario, i = the i-th pin.
    let baseline = RwSignal::new(0usize);
    let output: RwSignal<Option<MitigationOutput>> = RwSignal::new(None);
    let progress = RwSignal::new(Progress::Idle);
    let problem = RwSignal::new(None::<String>);
    let run_id = StoredValue::new(0u64);
    let client: StoredValue<Option<WorkerClient>, LocalStorage> = StoredValue::new_local(None);

    // The scenario the shown study ran on (the test hook hands it to the CLI).
    let ran_on: RwSignal<Option<crate::scenario::Scenario>> = RwSignal::new(None);
    install_test_hook(output, progress, ran_on);

    let on_event = move |ev: Event| match ev {
        Event::Reply(Reply::Mitigation { id, output: o }) if id == run_id.get_value() => {
            output.set(Some(*o));
            progress.set(Progress::Done);
        }
        Event::Reply(Reply::Failed { id, error }) if id == run_id.get_value() => progress.set(Progress::Failed(error.to_string())),
        Event::Reply(Reply::BadRequest { message }) => progress.set(Progress::Failed(message)),
        Event::Crashed(message) => progress.set(Progress::Failed(format!("the study's worker stopped: {message}"))),
        _ => {}
    };

    let measures = move || -> Vec<Measure> {
        let (c, v) = (chosen.get_untracked(), values.get_untracked());
        PRESETS.iter().enumerate().filter(|(_, p)| c.iter().any(|k| k == p.key)).filter_map(|(i, p)| measure_of(p.key, &v[i])).collect()
    };
    let base_scenario = move || {
        let b = baseline.get_untracked();
        if b == 0 {
            Some(state.scenario.get_untracked())
        } else {
            state.pins.with_untracked(|p| p.get(b - 1).map(|p| p.results.scenario.clone()))
        }
    };

    let run = move |_| {
        let ms = measures();
        if ms.is_empty() {
            problem.set(Some("choose at least one measure".into()));
            return;
        }
        if baseline.get_untracked() == 0 && state.errors.with_untracked(|e| !e.is_empty()) {
            problem.set(Some("the scenario has problems: fix them before a study".into()));
            return;
        }
        let Some(base) = base_scenario() else {
            problem.set(Some("the pinned baseline is gone: choose another".into()));
            return;
        };
        // Every measure is checked before anything runs (as the CLI does).
        let refused: Vec<String> = ms.iter().filter_map(|m| m.apply(&base).err().map(|e| format!("{}: {e}", label(&m.name)))).collect();
        if !refused.is_empty() {
            problem.set(Some(refused.join("; ")));
            return;
        }
        problem.set(None);
        let id = run_id.get_value() + 1;
        run_id.set_value(id);
        progress.set(Progress::Running);
        ran_on.set(Some(base.clone()));
        if client.with_value(|c| c.is_none()) {
            client.set_value(Some(WorkerClient::new(on_event)));
        }
        let request = Request::Mitigate { id, base: Box::new(base), measures: ms, mode: mode.get_untracked(), rank_by: rank_by.get_untracked() };
        client.with_value(|c| {
            if let Some(c) = c {
                c.request(id, &request)
            }
        });
    };

    let apply = move |name: String| {
        let Some(m) = output.with_untracked(|o| o.as_ref().and_then(|o| o.measures.iter().find(|m| m.name == name).map(|m| Measure { name: m.name.clone(), edits: m.edits.clone() })))
        else {
            return;
        };
        match state.scenario.with_untracked(|s| m.apply(s)) {
            Ok(s) => state.commit(|cur| *cur = s),
            Err(e) => problem.set(Some(format!("{}: {e}", label(&name)))),
        }
    };

    let figure = Memo::new(move |_| output.with(|o| insertion_loss_figure(o.as_ref())));
    let style = Memo::new(|_| PlotStyle::default());
    let metric_options = move || -> Vec<(String, String)> {
        let mut v = vec![("overall_insertion_loss".to_string(), "Overall insertion loss".to_string())];
        state.results.with(|r| {
            if let Some(a) = r.as_ref().and_then(|r| r.assessment.as_ref()) {
                v.extend(a.metrics.iter().map(|m| (m.key.clone(), format!("{} [{}]", m.name, m.unit))));
            }
        });
        if !v.iter().any(|(k, _)| k == DEFAULT_RANK_BY) {
            v.push((DEFAULT_RANK_BY.into(), "FTA L_V,max [VdB]".into()));
        }
        // A metric a link names before the results that have it are in.
        let r = rank_by.get();
        if !v.iter().any(|(k, _)| *k == r) {
            v.push((r.clone(), r));
        }
        v
    };
    let rank_figure = Memo::new(move |_| {
        output.with(|o| {
            let key = o.as_ref().map_or(String::new(), |o| o.rank_by.clone());
            let metric = metric_options().into_iter().find(|(k, _)| *k == key).map_or(key, |(_, l)| l);
            ranking_figure(o.as_ref(), &metric, &label)
        })
    });
    let status = move || match progress.get() {
        Progress::Idle => "Runs the baseline and each measure in a worker of its own.".to_string(),
        Progress::Running => "running the baseline and the measures…".to_string(),
        Progress::Done => output.with(|o| o.as_ref().map_or(String::new(), |o| format!("{} measures done ({} mode where it applies)", o.measures.len(), if mode.get() == Mode::Fast { "fast" } else { "full" }))),
        Progress::Failed(e) => format!("the study failed: {e}"),
    };

    let preset_rows = PRESETS
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let key = p.key;
            let on = move || chosen.with(|c| c.iter().any(|k| k == key));
            let toggle = move |ev: leptos::ev::Event| {
                let checked = event_target_checked(&ev);
                chosen.update(|c| {
                    c.retain(|k| k != key);
                    if checked {
                        c.push(key.to_string());
                    }
                });
            };
            let fields = p
                .edits
                .iter()
                .enumerate()
                // A switch (`crossing.moveable_point = true`) is the measure itself: nothing to edit.
                .filter(|(_, (_, v))| v.parse::<f64>().is_ok())
                .map(|(j, (path, _))| {
                    let short = path.rsplit('.').next().unwrap_or(path);
                    view! {
                        <label class="measure-field">{short}" "
                            <input type="text" size="9" data-testid=format!("measure-{key}-{short}") aria-label=path.to_string()
                                prop:value=move || values.with(|v| v[i][j].clone())
                                on:change=move |ev| { let t = event_target_value(&ev); values.update(|v| v[i][j] = t); }/>
                        </label>
                    }
                })
                .collect_view();
            view! {
                <li class="measure">
                    <label><input type="checkbox" data-testid=format!("measure-{key}") prop:checked=on on:change=toggle/>
                        " " <strong>{p.label}</strong></label>
                    <span class="hint">" — " {p.description}</span>
                    <div class="measure-fields">{fields}</div>
                </li>
            }
        })
        .collect_view();

    let ranking = move || {
        output.with(|o| {
            o.as_ref().map(|o| {
                let rows = o
                    .ranking
                    .iter()
                    .enumerate()
                    .map(|(i, r)| {
                        let m = o.measures.iter().find(|m| m.name == r.name);
                        let mode = m.map_or("", |m| if m.mode == Mode::Fast { "fast" } else { "full" });
                        let name = r.name.clone();
                        view! {
                            <tr data-testid=format!("rank-{}", r.name)>
                                <td>{i + 1}</td><td>{label(&r.name)}</td>
                                <td data-value=r.reduction.to_string()>{format!("{} {}", signed(r.reduction, 3), r.unit)}</td>
                                <td>{mode}</td>
                                <td><button type="button" class="small" data-testid=format!("apply-{}", r.name) on:click=move |_| apply(name.clone())
                                    title="Set this measure's fields in the scenario (and so in the share link)">"Apply to the scenario"</button></td>
                            </tr>
                        }
                    })
                    .collect_view();
                view! {
                    <h3>{format!("Ranking by {} (largest reduction first)", o.rank_by)}</h3>
                    <div class="table-wrap"><table class="data" data-testid="mitigation-ranking">
                        <thead><tr><th scope="col">"#"</th><th scope="col">"measure"</th><th scope="col">"reduction"</th><th scope="col">"mode"</th><th scope="col"></th></tr></thead>
                        <tbody>{rows}</tbody>
                    </table></div>
                }
            })
        })
    };

    let metrics_table = move || {
        output.with(|o| {
            o.as_ref().filter(|o| !o.measures.is_empty()).map(|o| {
                let head = o.measures.iter().map(|m| view! { <th scope="col">{label(&m.name)}" (change)"</th> }).collect_view();
                let crit_head = o.measures.iter().map(|m| view! { <th scope="col">{label(&m.name)}</th> }).collect_view();
                let first = &o.measures[0];
                let rows = first
                    .metrics
                    .iter()
                    .map(|x| {
                        let cells = o
                            .measures
                            .iter()
                            .map(|m| {
                                let c = m.metrics.iter().find(|y| y.key == x.key);
                                let text = c.map_or(String::new(), |c| format!("{} ({})", sig(c.after, 4), signed(c.change, 3)));
                                view! { <td data-testid=format!("metric-{}-{}", m.name, x.key) data-value=c.map_or(String::new(), |c| c.after.to_string())>{text}</td> }
                            })
                            .collect_view();
                        view! { <tr><th scope="row">{format!("{} [{}]", x.name, x.unit)}</th><td data-value=x.before.to_string()>{sig(x.before, 4)}</td>{cells}</tr> }
                    })
                    .collect_view();
                let crit_rows = first
                    .criteria
                    .iter()
                    .enumerate()
                    .map(|(i, c)| {
                        let cells = o
                            .measures
                            .iter()
                            .map(|m| {
                                let text = m.criteria.get(i).map_or(String::new(), |d| verdict(d.met_after, d.margin_after, &d.margin_unit));
                                view! { <td data-testid=format!("verdict-{}-{i}", m.name)>{text}</td> }
                            })
                            .collect_view();
                        view! { <tr><th scope="row">{format!("{}: {}", c.standard, c.check)}</th><td>{verdict(c.met_before, c.margin_before, &c.margin_unit)}</td>{cells}</tr> }
                    })
                    .collect_view();
                view! {
                    <h3>"Metrics before and after"</h3>
                    <div class="table-wrap"><table class="data" data-testid="mitigation-metrics">
                        <thead><tr><th scope="col">"metric"</th><th scope="col">"baseline"</th>{head}</tr></thead>
                        <tbody>{rows}</tbody>
                    </table></div>
                    <h3>"Criteria before and after (margin: limit − value)"</h3>
                    <div class="table-wrap"><table class="data" data-testid="mitigation-criteria">
                        <thead><tr><th scope="col">"criterion"</th><th scope="col">"baseline"</th>{crit_head}</tr></thead>
                        <tbody>{crit_rows}</tbody>
                    </table></div>
                }
            })
        })
    };

    let warnings = move || output.with(|o| o.as_ref().map(|o| o.measures.iter().flat_map(|m| m.warnings.iter().map(move |w| format!("{}: {w}", label(&m.name)))).collect::<Vec<_>>()).unwrap_or_default());
    let pins = move || state.pins.with(|p| p.iter().map(|p| p.label.clone()).collect::<Vec<_>>());

    view! {
        <section class="stage-card mitigation" data-testid="card-mitigation" aria-label="Mitigation">
            <header><h2>"Mitigation: what each measure buys at the receiver"</h2></header>
            <p class="explain">{TEACHING}</p>
            <ul class="measures" data-testid="measure-presets">{preset_rows}</ul>
            <div class="study-form">
                <label>"mode "
                    <select data-testid="mitigation-mode" on:change=move |ev| mode.set(if event_target_value(&ev) == "full" { Mode::Full } else { Mode::Fast })>
                        <option value="fast" selected=move || mode.get() == Mode::Fast>"fast"</option>
                        <option value="full" selected=move || mode.get() == Mode::Full>"full"</option>
                    </select>
                </label>
                <label>"baseline "
                    <select data-testid="mitigation-baseline" on:change=move |ev| baseline.set(event_target_value(&ev).parse().unwrap_or(0))>
                        <option value="0">"current scenario"</option>
                        {move || pins().into_iter().enumerate().map(|(i, l)| view! { <option value=(i + 1).to_string()>{format!("pin: {l}")}</option> }).collect_view()}
                    </select>
                </label>
                <label>"rank by "
                    <select data-testid="mitigation-rank-by" on:change=move |ev| rank_by.set(event_target_value(&ev))>
                        {move || metric_options().into_iter().map(|(k, l)| { let sel = k == rank_by.get_untracked(); view! { <option value=k selected=sel>{l}</option> } }).collect_view()}
                    </select>
                </label>
                <button type="button" on:click=run data-testid="mitigation-run" disabled=move || progress.get() == Progress::Running>"Run"</button>
            </div>
            <p class="hint">{move || if mode.get() == Mode::Fast {
                "fast: track measures reuse the baseline's equivalent roughness through the ground (stage 3), the seed's hybrid premise; stages 1–2 are rerun only to check it, with a warning where the roughness would move by more than 1.5 dB. Crossing, speed and vehicle measures always run in full."
            } else {
                "full: every stage is rerun with each measure (the equivalent roughness is the measure's own)."
            }}</p>
            <Show when=move || from_link.get() && progress.get() == Progress::Idle>
                <p class="note" data-testid="mitigation-from-link">"The measures, their values, the mode and the ranking above came with the link; Run to compute them on the linked scenario."</p>
            </Show>
            <p class="note" data-testid="mitigation-status" aria-live="polite">{status}</p>
            {move || problem.get().map(|e| view! { <p class="errors" role="alert" data-testid="mitigation-problem">{e}</p> })}
            <div class="charts wide"><FigureView id="mitigation-il" figure=figure style=style aspect=0.45/></div>
            <Show when=move || output.with(|o| o.is_some())>
                <div class="charts wide"><FigureView id="mitigation-rank" figure=rank_figure style=style aspect=0.45/></div>
            </Show>
            {ranking}
            {metrics_table}
            <Show when=move || !warnings().is_empty()>
                <details class="warnings-box" data-testid="mitigation-warnings">
                    <summary>{move || format!("Warnings of the measures' runs ({})", warnings().len())}</summary>
                    <ul class="warnings">{move || warnings().into_iter().map(|w| view! { <li>{w}</li> }).collect_view()}</ul>
                </details>
            </Show>
        </section>
    }
}

/// `window.crossvibTest.mitigation()`: the card's state, the study's output (JSON, as the CLI writes
/// it) and the baseline scenario it ran on, for the browser tests.
fn install_test_hook(output: RwSignal<Option<MitigationOutput>>, progress: RwSignal<Progress>, ran_on: RwSignal<Option<crate::scenario::Scenario>>) {
    use wasm_bindgen::prelude::*;
    let Ok(w) = super::dom::window() else { return };
    let Ok(api) = js_sys::Reflect::get(&w, &"crossvibTest".into()) else { return };
    if !api.is_object() {
        return;
    }
    let f = Closure::<dyn Fn() -> JsValue>::new(move || {
        let state = match progress.get_untracked() {
            Progress::Idle => "idle".to_string(),
            Progress::Running => "running".to_string(),
            Progress::Done => "done".to_string(),
            Progress::Failed(e) => format!("failed: {e}"),
        };
        let json = serde_json::json!({
            "state": state,
            "output": output.with_untracked(|o| o.as_ref().and_then(|o| serde_json::to_value(o).ok())),
            "scenario": ran_on.with_untracked(|s| s.as_ref().and_then(|s| serde_json::to_value(s).ok())),
        });
        JsValue::from_str(&json.to_string())
    });
    let _ = js_sys::Reflect::set(&api, &"mitigation".into(), f.as_ref());
    f.forget();
}
