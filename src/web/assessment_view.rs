//! The Assessment card (below stage 3): the standards' metrics of the receiver's time history, the
//! criteria with their verdicts in words and margins, the inputs, pinned results' metrics beside
//! the current ones, and a short text for students. It only draws `Results.assessment` (and, with
//! the plain line, `plain_line.metrics` through [`super::plain_line_view`]).

use super::chart::FigureView;
use super::fields::format_number;
use super::verdicts::{margin, num, state as verdict_state};
use super::state::AppState;
use crate::assessment::Assessment;
use leptos::prelude::*;

const STUDENT_TEXT: &[(&str, &str)] = &[
    ("FTA L_V,max", "the largest 1 s RMS of the unweighted velocity, in VdB re 1 µin/s. FTA compares one number per event with a limit that depends on the land use and on how many events a day there are: annoyance, not dose. A passage's vibration lasts less than that second, so L_V follows the passage's energy rather than its peak: a faster train can have a higher peak force and a lower L_V (pin a result, change the speed, and the verdicts say why in the two results' numbers when FTA's verdict changes)."),
    ("Ground-borne noise (FTA)", "the rumble radiated by walls and floors, estimated from L_V by FTA's rule by peak frequency (−50, −35 or −20 dB)."),
    ("MTVV (ISO 2631-2)", "the largest 1 s running RMS of the acceleration weighted by Wm, which follows human sensitivity in buildings: flat in acceleration up to 5.7 Hz, then falling as 1/f (so equal in velocity)."),
    ("VDV (BS 6472-1)", "the fourth-power dose ∫ a_w⁴ dt of the Wb-weighted acceleration, added over every passage of the day or night: doubling the magnitude counts as sixteen times the passages, so peaks weigh more than in an RMS."),
    ("KB_F (DIN 4150-2)", "the KB-weighted velocity (high-pass at 5.6 Hz) through a fast 0.125 s exponential RMS. For railways DIN checks KB_Fmax against A_u and, above it, KB_FTr — an energy average of 30 s cycle maxima over the day or night — against A_r; A_o is no verdict for railways (§6.5.3.5), and at night a maximum above 0.6 asks for its cause."),
    ("PPV", "the peak of the unweighted velocity, for building damage (DIN 4150-3, BS 7385-2): damage limits are one to two orders of magnitude above perception."),
];

/// The receiver time history with its running RMS and the limits, zoomable to a time window (the
/// passage by default; 1 s or 0.2 s around the peak, where a phone shows the impacts one by one;
/// or the range a mouse drag across the chart selects, until a button or "reset" is chosen).
#[component]
fn HistoryChart() -> impl IntoView {
    let state = expect_context::<AppState>();
    let chosen = RwSignal::new(0usize);
    let dragged = RwSignal::new(None::<(f64, f64)>);
    let windows = Memo::new(move |_| state.display.with(|r| r.as_deref().map(crate::plots::history_windows).unwrap_or_default()));
    let figure = Memo::new(move |_| {
        let (data, style) = state.plot_data();
        let refs: Vec<&crate::results::Results> = data.iter().map(|r| r.as_ref()).collect();
        let window = dragged.get().or_else(|| windows.with(|w| w.get(chosen.get()).map(|w| w.1)));
        crate::plots::assessment_figure_in(&refs, &style, window)
    });
    let style = Memo::new(move |_| state.plot_data().1);
    let on_select = Callback::new(move |w: (f64, f64)| dragged.set(Some(w)));
    let choose = move |i: usize| {
        dragged.set(None);
        chosen.set(i);
    };
    view! {
        <div class="history-chart">
            <FigureView id="assessment-history" figure=figure style=style aspect=0.45 notify=true on_select=on_select/>
            {move || (!windows.with(|w| w.is_empty())).then(|| view! {
                <div class="chart-zoom" role="group" aria-label="Time window of the chart" data-testid="history-zoom">
                    "show: "
                    {move || windows.get().into_iter().enumerate().map(|(i, (name, (a, b)))| view! {
                        <button type="button" class="small" aria-pressed=move || (dragged.get().is_none() && chosen.get() == i).to_string()
                            title=format!("{} … {} s", crate::format::sig(a, 3), crate::format::sig(b, 3))
                            data-testid=format!("history-zoom-{i}") on:click=move |_| choose(i)>{name}</button>
                    }).collect_view()}
                    {move || match dragged.get() {
                        Some((a, b)) => view! {
                            <span class="drag-range" data-testid="history-drag-range">{format!(" selected: {} … {} s ", crate::format::sig(a, 3), crate::format::sig(b, 3))}</span>
                            <button type="button" class="small" data-testid="history-zoom-reset" on:click=move |_| choose(0)>"reset"</button>
                        }.into_any(),
                        None => view! { <span class="hint drag-hint">" (or drag across the chart with a mouse)"</span> }.into_any(),
                    }}
                </div>
            })}
        </div>
    }
}

/// A pinned result's columns in the metrics table: its assessed values (the floor's, indoors, when
/// it has a building) and, with a building, its free field's beside them, as for the current result.
struct PinnedColumn {
    label: String,
    indoors: bool,
    assessment: Option<Assessment>,
    free_field: Option<Assessment>,
}

impl PinnedColumn {
    fn of(label: &str, r: &crate::results::Results) -> Self {
        let indoors = super::verdicts::is_indoors(r);
        Self { label: label.to_string(), indoors, assessment: r.assessment.clone(), free_field: if indoors { r.assessment_free_field.clone() } else { None } }
    }

    fn heads(&self) -> impl IntoView {
        let label = if self.indoors { format!("{}, indoors", self.label) } else { self.label.clone() };
        let free = self.free_field.is_some().then(|| view! { <th scope="col" data-testid="pin-head">{format!("{}, free field", self.label)}</th> });
        view! { <th scope="col" data-testid="pin-head">{label}</th>{free} }
    }

    fn cells(&self, key: &str) -> impl IntoView {
        let value = |a: &Option<Assessment>| a.as_ref().and_then(|a| a.value(key)).map(num).unwrap_or_else(|| "—".into());
        let free = self.free_field.is_some().then(|| view! { <td data-testid="pin-free-field-value">{value(&self.free_field)}</td> });
        view! { <td data-testid="pin-value">{value(&self.assessment)}</td>{free} }
    }
}

/// The card.
#[component]
pub fn AssessmentCard() -> impl IntoView {
    let state = expect_context::<AppState>();
    let assessment = move || state.display.with(|r| r.as_ref().and_then(|r| r.assessment.clone()));
    // With a building, `assessment` is the floor's and the free field's stands beside it.
    let free_field = move || state.display.with(|r| r.as_ref().and_then(|r| r.assessment_free_field.clone()));
    let evaluated_at = move || state.display.with(|r| r.as_ref().map(|r| (super::verdicts::evaluated_at(r), super::verdicts::is_indoors(r))));
    let has_ground = move || state.display.with(|r| r.as_ref().is_some_and(|r| r.ground.is_some()));
    let pinned = move || -> Vec<PinnedColumn> { state.pins.with(|p| p.iter().map(|p| PinnedColumn::of(&p.label, &p.results)).collect()) };
    let inputs = move || {
        use super::editors::{BS6472_PLACE, DIN_AREA, FTA_CATEGORY, FTA_EVENTS};
        state.scenario.with(|s| {
            let a = &s.assessment;
            format!(
                "Inputs (Assessment group of the editors): {} passages by day, {} by night ({} in DIN rest periods); FTA {}, events: {}; DIN 4150-2 area {}; BS 6472 place: {}.",
                format_number(a.passages_day),
                format_number(a.passages_night),
                format_number(a.passages_day_rest),
                FTA_CATEGORY.current_label(s),
                FTA_EVENTS.current_label(s).to_lowercase(),
                DIN_AREA.current_label(s),
                BS6472_PLACE.current_label(s).to_lowercase()
            )
        })
    };
    view! {
        <section class="stage-card" id="card-assessment" data-testid="card-assessment" aria-label="Assessment">
            <header><h2>"Assessment against the standards"</h2></header>
            <p class="explain">{inputs}</p>
            <super::verdict_view::UploadWarning/>
            {move || evaluated_at().map(|(at, indoors)| view! {
                <p class="evaluated-at" data-testid="assessment-at"><strong>{format!("Evaluated: {at}")}</strong>
                    {if !indoors { " — add a building in the Building card for the indoor values the criteria are written for." } else { " — the floor's values; the free field's stand beside them." }}</p>
            })}
            <div class="charts wide"><HistoryChart/></div>
            {move || match assessment() {
                None => view! {
                    <p class="absent" data-testid="assessment-absent">
                        {if has_ground() {
                            "No receiver time history in this result: this build's stage 3 gives band levels only, and every standard's metric needs the time history. Nothing is assessed."
                        } else {
                            "No result yet."
                        }}
                    </p>
                }.into_any(),
                Some(a) => {
                    let pins = pinned();
                    let ff = free_field();
                    let indoors = evaluated_at().is_some_and(|(_, i)| i);
                    let ff_head = ff.is_some().then(|| view! { <th scope="col">"free field"</th> });
                    let caption = if indoors || pins.iter().any(|p| p.indoors) {
                        "Metrics of the time history assessed: the floor's where a column says indoors, the free field's beside it"
                    } else {
                        "Metrics of the receiver's time history"
                    };
                    view! {
                        <div class="table-wrap">
                            <table class="data assessment-metrics" data-testid="assessment-metrics">
                                <caption>{caption}</caption>
                                <thead><tr>
                                    <th scope="col">"metric"</th><th scope="col">{if indoors { "current, indoors" } else { "current" }}</th>
                                    {ff_head}
                                    {pins.iter().map(PinnedColumn::heads).collect_view()}
                                    <th scope="col">"unit"</th><th scope="col">"standard"</th>
                                </tr></thead>
                                <tbody>
                                    {a.metrics.iter().map(|m| {
                                        let free: Option<String> = ff.as_ref().map(|f| f.value(&m.key).map(num).unwrap_or_else(|| "—".into()));
                                        let others = pins.iter().map(|p| p.cells(&m.key)).collect_view();
                                        view! { <tr>
                                            <th scope="row">{m.name.clone()}</th><td>{num(m.value)}</td>
                                            {free.map(|v| view! { <td data-testid="free-field-value">{v}</td> })}
                                            {others}
                                            <td>{m.unit.clone()}</td><td>{m.standard.clone()}</td>
                                        </tr> }
                                    }).collect_view()}
                                </tbody>
                            </table>
                        </div>
                        <div class="table-wrap">
                            <table class="data stack" data-testid="assessment-criteria">
                                <caption>{format!("Criteria (dominant band {} Hz; PPV frequency {} Hz; FTA: {} events)", num(a.dominant_frequency_hz), num(a.ppv_frequency_hz), a.fta_events)}</caption>
                                <thead><tr>
                                    <th scope="col">"standard"</th><th scope="col">"check"</th><th scope="col">"value"</th><th scope="col">"limit"</th>
                                    <th scope="col">"margin"</th><th scope="col">"verdict"</th><th scope="col">"source of the limit"</th>
                                </tr></thead>
                                <tbody>
                                    {a.criteria.iter().enumerate().map(|(i, c)| {
                                        let st = verdict_state(c);
                                        view! { <tr class:fails=!c.met id=format!("criterion-{i}") data-state=st.key()>
                                        <td data-label="standard">{c.standard.clone()}</td><td data-label="check">{c.check.clone()}</td>
                                        <td data-label="value">{format!("{} {}", num(c.value), c.unit)}</td><td data-label="limit">{format!("{} {}", num(c.limit), c.unit)}</td>
                                        <td data-label="margin">{margin(c)}</td>
                                        <td data-label="verdict"><span class=format!("verdict-chip {}", st.key())>{st.label()}</span>" "{c.verdict.clone()}</td>
                                        <td data-label="source">{c.source.clone()}{if c.source_confirmed { "" } else { " (not confirmed against a copy of the document)" }}</td>
                                    </tr> }
                                    }).collect_view()}
                                </tbody>
                            </table>
                        </div>
                        <super::plain_line_view::PlainLineExcess/>
                        <super::verdict_view::SpeedTrendNote test_id="speed-trend-card"/>
                        <ul class="notes">{a.notes.iter().map(|n| view! { <li>{n.clone()}</li> }).collect_view()}</ul>
                    }.into_any()
                }
            }}
            <details class="explain">
                <summary>"What each metric weighs, and why the standards differ"</summary>
                <dl>{STUDENT_TEXT.iter().map(|(k, v)| view! { <dt>{*k}</dt><dd>{*v}</dd> }).collect_view()}</dl>
            </details>
        </section>
    }
}
