//! The verdict summary at the top of the results: one line per chosen standard (see
//! [`super::verdicts`]), each linking to its row of the Assessment card, and the findings of an
//! uploaded force history that look implausible, beside the verdicts they would change.

use super::state::AppState;
use super::verdicts::{evaluated_at, summary};
use crate::scenario::uploads;
use leptos::prelude::*;

/// Findings of the displayed result's uploaded force history (empty without one).
pub fn upload_findings(state: &AppState) -> Vec<uploads::Finding> {
    state.display.with(|r| r.as_ref().and_then(|r| r.scenario.imported_force.as_ref().map(|h| uploads::check_force(h, &r.scenario))).unwrap_or_default())
}

/// The findings of an uploaded force history as list items, each with its one-click fix (it edits
/// the scenario, which reruns); for the upload's editor and the warning beside the verdicts.
#[component]
pub fn FindingItems(findings: Memo<Vec<uploads::Finding>>, item_id: &'static str, fix_id: &'static str) -> impl IntoView {
    let state = expect_context::<AppState>();
    move || {
        findings
            .get()
            .into_iter()
            .map(|f| {
                view! {
                    <li data-testid=item_id>{f.message.clone()}" "
                        {f.fix.map(|fix| view! {
                            <button type="button" class="small" data-testid=fix_id
                                on:click=move |_| state.commit(|s| if let Some(h) = &mut s.imported_force { fix.apply(h) })>{fix.label()}</button>
                        })}
                    </li>
                }
            })
            .collect_view()
    }
}

/// A visible warning that the uploaded force looks implausible, with its fixes (they edit the
/// scenario, which reruns).
#[component]
pub fn UploadWarning() -> impl IntoView {
    let state = expect_context::<AppState>();
    let findings = Memo::new(move |_| upload_findings(&state));
    view! {
        <Show when=move || findings.with(|f| !f.is_empty())>
            <div class="upload-warning" role="alert" data-testid="upload-warning">
                <p><strong>"⚠ The uploaded force history looks implausible"</strong>" — the verdicts below rest on it:"</p>
                <ul><FindingItems findings=findings item_id="upload-warning-item" fix_id="upload-warning-fix"/></ul>
            </div>
        </Show>
    }
}

/// Why FTA's verdict differs between the displayed result and a pinned one at another speed, in
/// the results' numbers ([`super::speed_trend`]); nothing when no pin differs so.
#[component]
pub fn SpeedTrendNote(test_id: &'static str) -> impl IntoView {
    let state = expect_context::<AppState>();
    let trend = Memo::new(move |_| {
        let current = state.display.get()?;
        state.pins.with(|pins| pins.iter().find_map(|p| super::speed_trend::speed_trend(("current", &current), (&p.label, &p.results))))
    });
    move || {
        trend.get().map(|t| {
            view! {
                <div class="speed-trend" data-testid=test_id>
                    <p><strong>{t.title()}</strong></p>
                    {t.sentences().into_iter().map(|s| view! { <p>{s}</p> }).collect_view()}
                </div>
            }
        })
    }
}

/// The summary.
#[component]
pub fn VerdictSummary() -> impl IntoView {
    let state = expect_context::<AppState>();
    let lines = move || state.display.with(|r| r.as_ref().and_then(|r| r.assessment.as_ref().map(|a| (summary(a), evaluated_at(r)))));
    view! {
        <Show when=move || lines().is_some_and(|(l, _)| !l.is_empty())>
            <section class="verdicts" aria-label="Verdicts" data-testid="verdict-summary">
                <h2>"Verdicts"
                    <span class="where" data-testid="verdict-where">{move || lines().map(|(_, w)| format!(" at the receiver, {w}"))}</span>
                </h2>
                <UploadWarning/>
                <ul>
                    {move || lines().map(|(l, _)| l).unwrap_or_default().into_iter().map(|l| view! {
                        <li data-testid="verdict-line" data-state=l.state.key()>
                            {
                                let id = format!("criterion-{}", l.row);
                                view! { <a class="standard" href="" data-testid="verdict-link" title="The check in the Assessment card"
                                    on:click=move |ev| { ev.prevent_default(); super::dom::show_id(&id); }>{l.standard.clone()}</a> }
                            }
                            <span class=format!("verdict-chip {}", l.state.key())>{l.state.label()}</span>
                            <span class="what">
                                {(!l.value.is_empty()).then(|| view! { <span class="value">{l.value.clone()}</span> })}
                                {(!l.value.is_empty()).then(|| view! { <span class="margin">{format!(" ({})", l.margin)}</span> })}
                                " "<span class="sentence">{l.verdict.clone()}</span>
                                {(!l.count.is_empty()).then(|| view! { <span class="count">{format!(" {} · {}.", l.check, l.count)}</span> })}
                            </span>
                        </li>
                    }).collect_view()}
                </ul>
                <SpeedTrendNote test_id="speed-trend"/>
                <p class="more"><a href="" data-testid="verdict-card-link" on:click=move |ev| { ev.prevent_default(); super::dom::show_id("card-assessment"); }>"The metrics, limits and their sources: Assessment card"</a></p>
            </section>
        </Show>
    }
}
