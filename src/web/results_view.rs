//! The results side: run status with a progress bar per stage, the pinned scenarios, a summary
//! of key numbers, and one card per stage with its explanation and charts.

use super::chart::Chart;
use super::explain::{for_stage, Explanation};
use super::fields::format_number;
use super::state::{AppState, StageState, Status, MAX_PINS, STAGES};
use crate::plots::{css_colour, ChartKind};
use leptos::prelude::*;

/// Run status and the per-stage progress bars.
#[component]
fn RunStatus() -> impl IntoView {
    let state = expect_context::<AppState>();
    let text = move || match state.status.get() {
        Status::Starting => "Starting the computation worker…".to_string(),
        Status::Pending => "Edited — recomputing when you pause…".to_string(),
        Status::Running => "Computing…".to_string(),
        Status::UpToDate => match state.last_run_ms.get() {
            Some(ms) => format!("Up to date (computed in {} ms)", format_number(ms.round())),
            None => "Up to date".to_string(),
        },
        Status::Invalid(n) => format!(
            "{n} input problem{} — fix the marked field{} to recompute; the results shown are from the last valid scenario.",
            if n == 1 { "" } else { "s" },
            if n == 1 { "" } else { "s" }
        ),
        // The user's own Cancel is no failure: said as their act, not in red.
        Status::Failed(m) if m.starts_with("cancelled") => "You cancelled this run; the results shown are the last complete ones. Edit a value or press “Run again” to compute.".to_string(),
        Status::Failed(m) => format!("The computation stopped: {m}"),
        Status::Crashed(m) => format!("The computation worker crashed ({m}). Press “Run again” to retry."),
    };
    let kind = move || match state.status.get() {
        Status::UpToDate => "ok",
        Status::Failed(m) if m.starts_with("cancelled") => "user",
        Status::Invalid(_) | Status::Failed(_) | Status::Crashed(_) => "bad",
        _ => "busy",
    };
    let status_id = move || match state.status.get() {
        Status::Starting => "starting",
        Status::Pending => "pending",
        Status::Running => "running",
        Status::UpToDate => "done",
        Status::Invalid(_) => "invalid",
        Status::Failed(_) => "failed",
        Status::Crashed(_) => "crashed",
    };
    let retry_visible = move || matches!(state.status.get(), Status::Crashed(_) | Status::Failed(_));
    let cancel_visible = move || matches!(state.status.get(), Status::Running);
    view! {
        <section class="run-status" aria-live="polite" data-testid="run-status" data-status=status_id>
            <div class=move || format!("status-line {}", kind())>
                <span data-testid="status-text">{text}</span>
                <Show when=retry_visible>
                    <button type="button" class="small" on:click=move |_| state.retry() data-testid="retry">"Run again"</button>
                </Show>
                <Show when=cancel_visible>
                    <button type="button" class="small" on:click=move |_| state.cancel_run() title="Stop this run (restarts the worker; its cache is lost)" data-testid="cancel">"Cancel"</button>
                </Show>
            </div>
            <Show when=move || cancel_visible() && state.estimate.with(|e| e.is_some())>
                <p class="run-estimate" data-testid="run-estimate">{move || state.estimate.get().map(|e| format!(
                    "This run may take {} here (estimated from the scenario; most of it in {}). Cancel stops it and keeps the results shown.",
                    super::estimate::about(e.seconds), e.heaviest
                ))}</p>
            </Show>
            <ol class="stages">
                {STAGES.iter().enumerate().map(|(i, (key, label, _))| {
                    let st = move || state.stages.with(|s| s.get(i).cloned().unwrap_or(StageState::Pending));
                    let cls = move || match st() {
                        StageState::Pending => "pending",
                        StageState::Running => "running",
                        StageState::Done { .. } => "done",
                        StageState::Absent => "absent",
                    };
                    let imported = move || *key == "contact" && state.display.with(|r| r.as_ref().is_some_and(|r| r.scenario.imported_force.is_some()));
                    let detail = move || match st() {
                        StageState::Done { .. } if imported() => "imported force".to_string(),
                        StageState::Pending => "waiting".to_string(),
                        StageState::Running => "running".to_string(),
                        StageState::Done { cached: true, .. } => "cached".to_string(),
                        StageState::Done { ms: Some(ms), partly_cached, .. } => format!(
                            "{} ms{}",
                            format_number((ms * 10.0).round() / 10.0),
                            if partly_cached { ", partly cached" } else { "" }
                        ),
                        StageState::Done { .. } => "done".to_string(),
                        StageState::Absent => "not available yet".to_string(),
                    };
                    // The running stage's bar follows the worker's progress (the work actually done).
                    let percent = move || match st() {
                        StageState::Done { .. } => 100.0,
                        StageState::Running => (100.0 * state.stage_progress.get()).round(),
                        _ => 0.0,
                    };
                    let width = move || format!("{}%", percent());
                    view! {
                        <li class=move || format!("stage-chip {}", cls()) data-testid=format!("stage-{key}") data-state=cls>
                            <span class="stage-name">{*label}</span>
                            <span class="stage-detail">{detail}</span>
                            <span class="bar" role="progressbar" aria-label=format!("{label} progress")
                                aria-valuemin="0" aria-valuemax="100"
                                aria-valuenow=move || format!("{}", percent())>
                                <span class="fill" style:width=width></span>
                            </span>
                        </li>
                    }
                }).collect_view()}
            </ol>
        </section>
    }
}

/// The pinned scenarios, with colour, editable label and remove button.
#[component]
fn Pins() -> impl IntoView {
    let state = expect_context::<AppState>();
    let can_pin = move || state.results.with(|r| r.is_some()) && !state.is_stale();
    let pins = move || -> Vec<(usize, super::state::Pin)> { state.pins.get().into_iter().enumerate().collect() };
    view! {
        <section class="pins" aria-label="Compare">
            <div class="pins-head">
                <span class="legend-chip" style:background=css_colour(0)></span>
                <span class="current-label">{move || state.current_label.get().unwrap_or_else(|| "current".into())}</span>
                <button type="button" on:click=move |_| state.pin(None) disabled=move || !can_pin() data-testid="pin"
                    title=format!("Keep this result and overlay it on every plot (up to {MAX_PINS}; the oldest goes first)")>
                    "Pin this result"
                </button>
                <Show when=move || state.pins.with(|p| !p.is_empty())>
                    <button type="button" class="small" on:click=move |_| state.pins.set(vec![]) data-testid="unpin-all">"Clear pins"</button>
                </Show>
            </div>
            <ul class="pin-list" data-testid="pin-list">
                <For each=pins key=|(i, p)| (*i, p.id) let:item>
                    {
                        let (i, pin) = item;
                        let id = pin.id;
                        view! {
                            <li data-testid="pin-item">
                                <span class="legend-chip" style:background=css_colour(i + 1)></span>
                                <input type="text" class="pin-label" aria-label="Label of this pinned result" prop:value=pin.label.clone()
                                    on:change=move |ev| state.rename_pin(id, event_target_value(&ev))/>
                                <button type="button" class="icon" aria-label="Remove this pinned result" title="Remove" on:click=move |_| state.unpin(id)>"✕"</button>
                            </li>
                        }
                    }
                </For>
            </ul>
        </section>
    }
}

/// A few headline numbers of the current result.
#[component]
fn Summary() -> impl IntoView {
    let state = expect_context::<AppState>();
    let items = move || {
        let mut out: Vec<(String, String, &'static str)> = vec![];
        let Some(r) = state.display.get() else { return out };
        // While stage 3 runs, the ground numbers are the last complete run's.
        let later = match (state.is_stale() && !state.is_display_stale(), state.status.get()) {
            (false, _) => "",
            (true, Status::Running | Status::Pending) => " (updating…)",
            // A cancelled or failed stage 3: the ground numbers are the last complete run's.
            (true, _) => " (not updated)",
        };
        out.push(("Speed".into(), format!("{} km/h", format_number((r.scenario.speed * 3.6 * 10.0).round() / 10.0)), "summary-speed"));
        let k = r.key_numbers();
        let round = |v: f64, digits: i32| format_number((v * 10f64.powi(digits)).round() / 10f64.powi(digits));
        if let (Some(depth), Some(x), Some(angle)) = (k.dip_depth_m, k.transfer_x_m, k.total_dip_angle_rad) {
            out.push(("Dip depth (kinematic)".into(), format!("{} mm", round(depth * 1e3, 1)), "summary-dip"));
            out.push(("Wing → nose transfer at".into(), format!("x = {} mm", round(x * 1e3, 0)), "summary-transfer"));
            out.push(("Total dip angle".into(), format!("{} mrad", round(angle * 1e3, 1)), "summary-angle"));
        }
        if let Some(st) = r.scenario.imported_force.as_ref().and_then(crate::scenario::uploads::force_stats) {
            // The uploaded history in place of stage 1: its own numbers, labelled as imported.
            out.push(("Peak force (imported)".into(), format!("{} kN", round(st.peak_n / 1e3, 1)), "summary-imported-peak"));
            out.push(("Mean force (imported)".into(), format!("{} kN", round(st.mean_n / 1e3, 1)), "summary-imported-mean"));
            out.push(("Duration (imported)".into(), format!("{} s", round(st.duration_s, 3)), "summary-imported-duration"));
            out.push(("Sampling (imported)".into(), format!("{} Hz", round(st.sampling_hz, 0)), "summary-imported-sampling"));
        }
        if let Some(peak) = k.peak_force_n {
            out.push(("Peak force, crossing rail".into(), format!("{} kN", round(peak / 1e3, 1)), "summary-peak"));
            if let Some(ratio) = k.peak_to_static {
                out.push(("Peak / static load".into(), round(ratio, 2), "summary-ratio"));
            }
            if k.loss_of_contact_count > 0 {
                out.push(("Loss of contact".into(), format!("{}× ({} ms)", k.loss_of_contact_count, round(k.loss_of_contact_s * 1e3, 1)), "summary-loss"));
            }
        }
        if let Some(g) = &r.ground {
            let vref = r.scenario.receiver.velocity_reference;
            let shift = if g.reference_m_per_s > 0.0 { 20.0 * (g.reference_m_per_s / vref.value()).log10() } else { 0.0 };
            if let Some(l) = k.overall_level_db {
                out.push((format!("Overall level at {} m ({})", format_number(g.distance_m), g.side.label()), format!("{} {}{later}", round(l + shift, 1), vref.label()), "summary-overall"));
            }
            if let Some((f, l)) = k.highest_band {
                out.push(("Highest band".into(), format!("{} Hz: {} {}", crate::plots::band_number(f).map(crate::plots::nominal_band_label).unwrap_or_default(), round(l + shift, 1), vref.label()) + later, "summary-max-band"));
            }
        }
        out
    };
    let warnings = move || state.display.with(|r| r.as_ref().map(|r| r.warnings.clone()).unwrap_or_default());
    view! {
        <section class="summary" aria-label="Key numbers">
            <dl>
                {move || items().into_iter().map(|(k, v, id)| view! { <div class="kv"><dt>{k}</dt><dd data-testid=id>{v}</dd></div> }).collect_view()}
            </dl>
            <Show when=move || !warnings().is_empty()>
                <details class="warnings-box" data-testid="warnings">
                    <summary>{move || {
                        let w = warnings();
                        let mut stages: Vec<String> = w.iter().map(|w| w.stage.clone()).collect();
                        stages.dedup();
                        format!("⚠ {} numerical caveat{} ({}) — read them before trusting every band", w.len(), if w.len() == 1 { "" } else { "s" }, stages.join(", "))
                    }}</summary>
                    <ul class="warnings">
                        {move || warnings().into_iter().map(|w| view! { <li><strong>{w.stage.clone()}": "</strong>{w.message.clone()}</li> }).collect_view()}
                    </ul>
                </details>
            </Show>
        </section>
    }
}

fn explanation_view(e: &'static Explanation) -> impl IntoView {
    view! {
        <details class="explain">
            <summary>"What this stage computes, and what to look for"</summary>
            {e.computes.iter().map(|p| view! { <p>{*p}</p> }).collect_view()}
            {(!e.equations.is_empty()).then(|| view! {
                <div class="equations">
                    {e.equations.iter().map(|(label, eq)| view! { <div class="eq"><span class="eq-label">{*label}</span><code>{*eq}</code></div> }).collect_view()}
                </div>
            })}
            <p class="look-for-title"><strong>"What to look for"</strong></p>
            <ul>{e.look_for.iter().map(|p| view! { <li>{*p}</li> }).collect_view()}</ul>
            <p class="doc-links">"More: "
                <a href=super::docs::href("model", Some(e.section)) target="_blank" rel="noopener" data-testid=format!("doc-link-{}", e.stage)>"the model description of this stage"</a>
                " · "
                <a href=super::docs::href("validation", None) target="_blank" rel="noopener">"the validation report"</a>
            </p>
        </details>
    }
}

/// The reference of velocity levels, switchable on the ground card (it is part of the scenario,
/// so the link keeps it; the plot converts at once, before the rerun).
#[component]
fn ReferenceSwitch() -> impl IntoView {
    use crate::scenario::VelocityReference;
    let state = expect_context::<AppState>();
    let current = move || state.scenario.with(|s| s.receiver.velocity_reference);
    let options = [
        (VelocityReference::Iso, "iso", "dB re 1e-9 m/s"),
        (VelocityReference::Din, "din", "dB re 5e-8 m/s"),
        (VelocityReference::Vdb, "vdb", "VdB re 1 µin/s"),
    ];
    view! {
        <label class="ref-switch">"Level reference "
            <select data-testid="ground-reference" on:change=move |ev| {
                let v = match event_target_value(&ev).as_str() {
                    "din" => VelocityReference::Din,
                    "vdb" => VelocityReference::Vdb,
                    _ => VelocityReference::Iso,
                };
                state.commit(|s| s.receiver.velocity_reference = v);
            }>
                {options.into_iter().map(|(v, id, label)| view! { <option value=id selected=move || current() == v>{label}</option> }).collect_view()}
            </select>
        </label>
    }
}

/// One stage: title, state, explanation, charts.
#[component]
fn StageCard(index: usize, charts: Vec<ChartKind>) -> impl IntoView {
    let state = expect_context::<AppState>();
    let (key, label, _) = STAGES[index];
    let e = for_stage(key);
    let absent = move || state.stages.with(|s| matches!(s.get(index), Some(StageState::Absent)));
    // Stages 0–2 of a new run are drawn before stage 3 ends: the ground card says it lags behind.
    let is_ground = key == "ground";
    let lagging = move || is_ground && state.ground_pending();
    view! {
        <section class="stage-card" class:stale=lagging data-testid=format!("card-{key}") aria-label=label>
            <header>
                <h2>{e.map(|e| e.title).unwrap_or(label)}</h2>
                <Show when=move || key == "contact" && state.display.with(|r| r.as_ref().is_some_and(|r| r.scenario.imported_force.is_some()))>
                    <span class="badge" data-testid="contact-imported" title="An uploaded force history replaces stage 1: the charts show it as it was uploaded">"imported force history"</span>
                </Show>
                <Show when=absent>
                    <span class="badge" title="The chain finished without this stage's output: it is not part of this build yet.">"not available in this build yet"</span>
                </Show>
                <Show when=lagging>
                    <span class="badge busy" data-testid="ground-pending"
                        title="Stages 0–2 of the new scenario are shown; the ground chart is the previous result until stage 3 finishes.">
                        {move || if matches!(state.status.get(), Status::Running) { "computing…" } else { "not updated" }}
                    </span>
                </Show>
            </header>
            {(key == "ground").then(|| view! { <ReferenceSwitch/> })}
            {e.map(explanation_view)}
            <div class="charts" class:wide={ key == "ground" }>
                {charts.into_iter().map(|k| {
                    let aspect = match k { ChartKind::GroundLevels => 0.4, ChartKind::CrossingExcess => 0.36, _ => 0.66 };
                    // The excess over plain line only where the result has a plain line.
                    let shown = move || k != ChartKind::CrossingExcess || state.display.with(|r| r.as_ref().is_some_and(|r| r.plain_line.is_some()));
                    view! { <Show when=shown><Chart kind=k aspect=aspect/></Show> }
                }).collect_view()}
            </div>
        </section>
    }
}

/// The whole results column.
#[component]
pub fn ResultsView() -> impl IntoView {
    let state = expect_context::<AppState>();
    view! {
        <div class="results" class:stale=move || state.is_display_stale() data-testid="results"
            data-version=move || state.results_version.get().to_string()>
            <RunStatus/>
            <Pins/>
            <super::verdict_view::VerdictSummary/>
            <Summary/>
            <div class="stale-note" aria-hidden="true">"updating…"</div>
            <StageCard index=3 charts=vec![ChartKind::GroundLevels, ChartKind::CrossingExcess]/>
            <super::assessment_view::AssessmentCard/>
            <super::building_view::BuildingCard/>
            <super::mitigation_view::MitigationCard/>
            <super::map_view::MapCard/>
            <StageCard index=0 charts=vec![ChartKind::Crossing, ChartKind::WheelProfile]/>
            <StageCard index=1 charts=vec![ChartKind::ContactForceTime, ChartKind::ContactForcePosition]/>
            <StageCard index=2 charts=vec![ChartKind::Receptance, ChartKind::ForceSpectrum, ChartKind::Roughness]/>
            <super::study_view::StudyPanel/>
            <super::uncertainty_view::UncertaintyPanel/>
        </div>
    }
}
