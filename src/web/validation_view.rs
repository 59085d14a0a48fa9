//! The "Model & validation" panel: the checks of the committed validation report (its manifest,
//! fetched from the site when the panel is first opened) with their verdicts and figures, and links
//! to the model description and the full report. Trunk copies `docs/validation/` (the SVGs and the
//! manifest) and the two documents into the site.

use super::docs::{Manifest, MANIFEST_FILE};
use super::dom;
use leptos::prelude::*;

#[component]
pub fn ValidationPanel() -> impl IntoView {
    // None: not fetched yet; the fetch starts when the panel is first opened.
    let manifest: RwSignal<Option<Result<Manifest, String>>> = RwSignal::new(None);
    let requested = StoredValue::new(false);
    let on_toggle = move |_| {
        if !requested.get_value() {
            requested.set_value(true);
            leptos::task::spawn_local(async move {
                let m = dom::fetch_text(MANIFEST_FILE)
                    .await
                    .and_then(|t| Manifest::parse(&t).ok_or_else(|| format!("{MANIFEST_FILE} does not parse")));
                manifest.set(Some(m));
            });
        }
    };
    let body = move || match manifest.get() {
        None => view! { <p class="hint">"Loading the checks…"</p> }.into_any(),
        Some(Err(e)) => view! { <p class="hint" role="alert">{format!("The validation manifest could not be read ({e}).")}</p> }.into_any(),
        Some(Ok(m)) => {
            let count = |f: &dyn Fn(&str) -> bool| m.checks.iter().filter(|c| f(&c.verdict)).count();
            let skipped = count(&|v| v.starts_with("skipped"));
            let summary = format!(
                "{} checks: {} pass, {} fail, {skipped} skipped{}.",
                m.checks.len(),
                count(&|v| v == "pass"),
                count(&|v| v == "FAIL"),
                if skipped > 0 { " (their data was absent when the report was written)" } else { "" }
            );
            let mut stages: Vec<String> = Vec::new();
            for c in &m.checks {
                if !stages.contains(&c.stage) {
                    stages.push(c.stage.clone());
                }
            }
            let sections = stages
                .into_iter()
                .map(|stage| {
                    let checks: Vec<_> = m.checks.iter().filter(|c| c.stage == stage).cloned().collect();
                    let figures: Vec<(String, String)> =
                        checks.iter().flat_map(|c| c.figures.iter().cloned().zip(c.figure_titles.iter().cloned())).collect();
                    view! {
                        <h3>{stage}</h3>
                        <table class="validation-table">
                            <thead><tr><th>"check"</th><th>"reference"</th><th>"value"</th><th>"verdict"</th></tr></thead>
                            <tbody>
                                {checks.into_iter().map(|c| {
                                    let verdict_class = if c.verdict == "pass" { "ok" } else { "warn" };
                                    view! {
                                        <tr data-testid=format!("check-{}", c.id)>
                                            <td>{c.title}</td>
                                            <td class="muted">{c.reference}</td>
                                            <td>{c.value}</td>
                                            <td class=verdict_class>{c.verdict}</td>
                                        </tr>
                                    }
                                }).collect_view()}
                            </tbody>
                        </table>
                        <div class="validation-figures">
                            {figures.into_iter().map(|(name, title)| view! {
                                <figure data-testid="validation-figure">
                                    <a href=format!("validation/{name}") target="_blank" rel="noopener">
                                        <img src=format!("validation/{name}") alt=title.clone() loading="lazy" width="760" height="430"/>
                                    </a>
                                    <figcaption>{title}</figcaption>
                                </figure>
                            }).collect_view()}
                        </div>
                    }
                })
                .collect_view();
            view! {
                <p data-testid="validation-summary"><strong>{summary}</strong></p>
                {sections}
            }
            .into_any()
        }
    };
    view! {
        <section class="validation-panel" id="model-validation" aria-label="Model and validation" data-testid="validation-panel">
            <details on:toggle=on_toggle>
                <summary><h2>"Model & validation"</h2></summary>
                <p>
                    "What the model assumes, where it is valid and what is approximate is described in "
                    <a href=super::docs::href("model", None) target="_blank" rel="noopener" data-testid="doc-link-model">"the model description"</a>
                    ". Every check below compares crossvib with a closed form, an independent reference value or a trend of the seed paper; it is computed by crossvib itself, the test suite requires it to pass, and the "
                    <a href=super::docs::href("validation", None) target="_blank" rel="noopener" data-testid="doc-link-validation">"full validation report"</a>
                    " gives each reference's source and tolerance."
                </p>
                {body}
            </details>
        </section>
    }
}
