//! The Assessment card's table of the crossing's excess over plain line (issue 25 item 6): each
//! metric on the crossing alone, the plain line alone and both (`plain_line.metrics`), with FTA's
//! special-trackwork adjustment beside it; nothing without `excitation.roughness`.

use super::state::AppState;
use super::verdicts::num;
use leptos::prelude::*;

#[component]
pub fn PlainLineExcess() -> impl IntoView {
    let state = expect_context::<AppState>();
    let plain = move || state.display.with(|r| r.as_ref().and_then(|r| r.plain_line.clone()).filter(|p| !p.metrics.is_empty()));
    move || {
        plain().map(|p| {
            let names = |key: &str| metric_name(key);
            view! {
                <div class="table-wrap">
                    <table class="data" data-testid="plain-line-excess">
                        <caption>{format!(
                            "The crossing's excess over plain line {} (the metrics above are of both); FTA 2018 Table 6-11 adds +{} dB for special trackwork here",
                            if p.metrics_free_field.is_empty() { "at the free field" } else { "indoors, through the building" },
                            num(p.fta_special_trackwork_db)
                        )}</caption>
                        <thead><tr>
                            <th scope="col">"metric"</th><th scope="col">"crossing alone"</th><th scope="col">"plain line"</th>
                            <th scope="col">"both"</th><th scope="col">"excess [dB]"</th><th scope="col">"unit"</th>
                        </tr></thead>
                        <tbody>
                            {p.metrics.iter().map(|m| view! { <tr>
                                <th scope="row">{names(&m.key)}</th><td>{num(m.crossing_only)}</td><td>{num(m.plain_line)}</td>
                                <td>{num(m.both)}</td><td>{m.excess_db.map(|e| format!("{e:+.1}")).unwrap_or_else(|| "—".into())}</td><td>{m.unit.clone()}</td>
                            </tr> }).collect_view()}
                        </tbody>
                    </table>
                </div>
            }
        })
    }
}

/// The metric's short symbol, or its key.
fn metric_name(key: &str) -> String {
    crate::assessment::metric_symbol(key).map_or_else(|| key.to_string(), str::to_string)
}
