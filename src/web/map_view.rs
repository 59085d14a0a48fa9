//! The Map card (below the assessment): a plan-view map of the level around the crossing and the
//! level against distance on both sides, computed in a worker of its own after the main results
//! (so that editing and the results are never held up), a coarse grid first and then the default
//! grid. A click on the map moves the receiver there. The physics is `crate::ground::map`; the
//! drawing is `plots::{draw_heat_map, distance_figure}`.

use super::chart::{follow_width, size_canvas, FigureView};
use super::dom;
use super::explain::MAP_TEXT;
use super::fields::{format_number, parse_number};
use super::io::export_name;
use super::protocol::{Reply, Request};
use super::state::AppState;
use super::worker_client::{Event, WorkerClient};
use crate::assessment::map::DistanceCurves;
use crate::ground::map::{both_sides, linear, logarithmic, MapGrid, VibrationMap};
use crate::plots::{criterion_distances, distance_figure, draw_heat_map, heat_map, heat_map_svg, metric_distance_figure, metric_heat_map, HeatMap, PlotStyle};
use crate::scenario::{ReceiverSide, Scenario};
use leptos::html;
use leptos::prelude::*;
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use std::sync::Arc;

/// The grids computed in turn: a coarse one that appears quickly, then the default grid of issue 12.
fn grids(s: &Scenario) -> Vec<MapGrid> {
    vec![MapGrid::with_receiver(linear(-40.0, 40.0, 11), both_sides(&logarithmic(4.0, 100.0, 7)), s), MapGrid::default_for(s)]
}

#[derive(Debug, Clone, PartialEq)]
enum Progress {
    Idle,
    Running { grid: usize, total: usize, fraction: f64 },
    Done { ms: f64 },
    Failed(String),
}

/// Whether a map computed for `a` is the map of `b`: the assessment inputs (the criterion among
/// them) only change how it is read.
fn same_map(a: &Scenario, b: &Scenario) -> bool {
    let mut a = a.clone();
    a.assessment = b.assessment.clone();
    a == *b
}

/// Style of the heat map on a canvas of `css_w` CSS pixels.
fn canvas_style(css_w: f64) -> PlotStyle {
    PlotStyle { scale: dom::device_pixel_ratio(), compact: css_w < 560.0, ..PlotStyle::default() }
}

fn paint(canvas: &web_sys::HtmlCanvasElement, hm: &HeatMap, css_w: f64, css_h: f64) {
    size_canvas(canvas, css_w, css_h);
    let Some(backend) = CanvasBackend::with_canvas_object(canvas.clone()) else { return };
    let root = backend.into_drawing_area();
    if let Err(e) = draw_heat_map(&root, hm, &canvas_style(css_w)) {
        dom::log_error(&format!("crossvib: drawing the map failed: {e}"));
    }
    let _ = root.present();
}

/// "x = 10 m, y = −20 m (plain-rail side): 72.3 dB re …" (a metric in its unit).
fn describe_point(hm: &HeatMap, iy: usize, ix: usize) -> String {
    let (x, y) = (hm.x_m[ix], hm.y_m[iy]);
    let v = hm.values[iy][ix];
    // No value: a metric whose time history could not be made there (`metric.unavailable`).
    let value = if !v.is_finite() {
        "no value".to_string()
    } else if hm.log_values {
        format!("{} {}", hm.value_text(v), hm.unit)
    } else {
        format!("{} {}", format_number((v * 10.0).round() / 10.0), hm.unit)
    };
    format!(
        "x = {} m, y = {} m ({}, {} m from the centre line): {} {}{}",
        format_number((x * 10.0).round() / 10.0),
        format_number((y * 10.0).round() / 10.0),
        ReceiverSide::of(y).label(),
        format_number((y.abs() * 10.0).round() / 10.0),
        hm.quantity,
        value,
        if hm.flagged[iy][ix] { " (noise-limited)" } else { "" }
    )
}

/// What the map card's parts share: the shown map and what it is read with.
#[derive(Clone, Copy)]
struct MapState {
    state: AppState,
    map: RwSignal<Option<Arc<VibrationMap>>>,
    /// The scenario the shown map belongs to.
    map_scenario: RwSignal<Option<Scenario>>,
    band: RwSignal<Option<usize>>,
    /// The assessment metric chosen in "show" (its key).
    metric: RwSignal<Option<String>>,
    /// With the plain line: both, either alone or the excess.
    part: RwSignal<crate::plots::MapPart>,
    progress: RwSignal<Progress>,
    hover: RwSignal<Option<String>>,
    /// The grid point (iy, ix) selected with the keyboard while the map has focus.
    cursor: RwSignal<Option<(usize, usize)>>,
    map_id: StoredValue<u64>,
    unit: Memo<String>,
    /// The criterion is the scenario's (`assessment.level_criterion_db`), so the link carries it.
    limit: Memo<Option<f64>>,
    heat: Memo<HeatMap>,
}

impl MapState {
    fn new(state: AppState) -> Self {
        let map: RwSignal<Option<Arc<VibrationMap>>> = RwSignal::new(None);
        let map_scenario: RwSignal<Option<Scenario>> = RwSignal::new(None);
        let band = RwSignal::new(None::<usize>);
        let metric = RwSignal::new(None::<String>);
        let part = RwSignal::new(crate::plots::MapPart::default());
        let cursor = RwSignal::new(None::<(usize, usize)>);
        let unit = Memo::new(move |_| map_scenario.with(|s| s.as_ref().map(|s| s.receiver.velocity_reference).unwrap_or(crate::scenario::VelocityReference::Iso).label().to_string()));
        let limit = Memo::new(move |_| state.scenario.with(|s| s.assessment.level_criterion_db).filter(|v| v.is_finite()));
        let heat = Memo::new(move |_| {
            let u = unit.get();
            let level = |v: &VibrationMap| map_scenario.with(|s| match s {
                Some(s) => crate::plots::part_heat_map(v, part.get(), band.get(), &u, limit.get(), s),
                None => heat_map(v, band.get(), &u, limit.get()),
            });
            let chosen = |v: &VibrationMap| if shows_metric(metric, v) { metric_heat_map(v).unwrap_or_else(|| level(v)) } else { level(v) };
            let mut hm = map.with(|v| v.as_deref().map(chosen).unwrap_or_else(|| heat_map(&VibrationMap::default(), None, &u, None)));
            hm.cursor = cursor.get().and_then(|(iy, ix)| Some((*hm.x_m.get(ix)?, *hm.y_m.get(iy)?)));
            if let Some(s) = map_scenario.get() {
                hm.source = crate::plots::source_marker(&s);
            }
            hm
        });
        MapState {
            state,
            map,
            map_scenario,
            band,
            metric,
            part,
            progress: RwSignal::new(Progress::Idle),
            hover: RwSignal::new(None),
            cursor,
            map_id: StoredValue::new(0u64),
            unit,
            limit,
            heat,
        }
    }

    fn shows_metric(&self, m: &VibrationMap) -> bool {
        shows_metric(self.metric, m)
    }
}

/// The shown map's metric grid when it is the chosen one (until it arrives, the overall level).
fn shows_metric(metric: RwSignal<Option<String>>, m: &VibrationMap) -> bool {
    metric.with(|k| k.is_some() && m.metric.as_ref().map(|g| &g.key) == k.as_ref())
}

/// How long the results of an edit stay on screen before their map starts [ms]: longer than the
/// gap between the steps of a value being typed or dragged, short beside the map's own run.
const MAP_AFTER_EDIT_MS: f64 = 400.0;

/// Runs the map's worker: a new map once complete results arrive for the scenario on screen, or
/// another metric is chosen (the worker synthesizes and assesses every point's time history for it).
fn run_worker(m: MapState) {
    let MapState { state, map, map_scenario, metric, progress, hover, cursor, map_id, .. } = m;
    // The metric the shown map carries.
    let map_metric = RwSignal::new(None::<String>);
    let started = StoredValue::new(0.0f64);
    let map_started = StoredValue::new(0u64);
    let client: StoredValue<Option<WorkerClient>, LocalStorage> = StoredValue::new_local(None);

    let on_event = move |ev: Event| match ev {
        Event::Reply(Reply::Progress { id, fraction, stage, .. }) if id == map_id.get_value() => progress.update(|p| {
            if let Progress::Running { fraction: f, grid, .. } = p {
                // When the worker's chain has run and the map itself starts (browser tests time it).
                if stage == "map" && *grid == 0 && map_started.get_value() != id {
                    map_started.set_value(id);
                    state.note("map:start", id);
                }
                *f = fraction;
            }
        }),
        Event::Reply(Reply::Map { id, index, total, map: m }) if id == map_id.get_value() => {
            // A keyboard cursor outside the new grid starts again from the receiver.
            if cursor.get_untracked().is_some_and(|(iy, ix)| iy >= m.y_m.len() || ix >= m.x_m.len()) {
                cursor.set(Some(m.receiver_index));
                hover.set(None);
            }
            // The metric chosen since the request, when it is a sibling of the one asked for.
            let m = map_metric.with_untracked(|k| k.as_deref().and_then(|k| m.showing(k))).unwrap_or(*m);
            map.set(Some(Arc::new(m)));
            let ms = dom::now_ms() - started.get_value();
            state.note(&format!("map:{index}:{total}"), id);
            progress.set(if index + 1 >= total { Progress::Done { ms } } else { Progress::Running { grid: index + 1, total, fraction: 0.0 } });
        }
        Event::Reply(Reply::Failed { id, error }) if id == map_id.get_value() => progress.set(Progress::Failed(error.to_string())),
        Event::Reply(Reply::BadRequest { message }) => progress.set(Progress::Failed(message)),
        Event::Crashed(message) => progress.set(Progress::Failed(format!("the map's worker stopped: {message}"))),
        _ => {}
    };

    // The worker loads with the page (not when the first results arrive), so the map starts at once.
    client.set_value(Some(WorkerClient::new(on_event)));

    // Once the scenario has been edited, the map of new results waits until they have been on
    // screen for a moment without a further edit: while a value is being changed its worker would
    // otherwise take a core from the next edit's run (issue 27: the page's edits ran at a third of
    // their speed beside a map of results already out of date). The first results map at once.
    let edited = StoredValue::new(false);
    // The running map's stop URL (`Request::Map::stop_url`).
    let stop_url = StoredValue::new(None::<String>);
    // A map still running for results that an edit or a study made out of date is stopped: its
    // worker is shut down (which loses that worker's stage cache, one chain run for the next map,
    // against the rest of a stale map's 3.5 runs) so that the edit's run or the study has the
    // second core. The next map starts a new worker, not the edit (whose run that start slowed).
    let stop = move || {
        if progress.with_untracked(|p| matches!(p, Progress::Running { .. })) {
            // First the URL the map's worker checks, so that it leaves the map at once.
            revoke(stop_url);
            client.with_value(|c| {
                if let Some(c) = c {
                    c.shut_down()
                }
            });
            progress.set(Progress::Idle);
            state.note("map:stopped", map_id.get_value());
        }
    };
    Effect::new(move |prev: Option<u64>| {
        let v = state.version.get();
        if prev.is_some_and(|p| p != v) {
            edited.set_value(true);
            // A map still running for the results before this edit is out of date: stop it so
            // that the edit's run has the second core.
            stop();
        }
        v
    });
    // An uncertainty study takes the cores for its pool: a running map stops and the next starts
    // once the study is over (the effect below reads `study_running`).
    Effect::new(move |_| {
        if state.study_running.get() {
            stop();
        }
    });
    // (results version, whether they have been on screen for MAP_AFTER_EDIT_MS)
    let due = StoredValue::new(None::<(u64, bool)>);
    let paused = RwSignal::new(0u64);
    Effect::new(move |_| {
        let _ = state.results_version.get();
        let _ = paused.get();
        let want = metric.get();
        if state.study_running.get() {
            return;
        }
        let Some(r) = state.results.get_untracked() else { return };
        if r.ground.is_none() || state.is_stale() {
            return;
        }
        if edited.get_value() {
            let v = state.results_version.get_untracked();
            match due.get_value() {
                Some((dv, waited)) if dv == v => {
                    if !waited {
                        return;
                    }
                }
                _ => {
                    due.set_value(Some((v, false)));
                    dom::after_ms(MAP_AFTER_EDIT_MS, move || {
                        if due.get_value() == Some((v, false)) {
                            due.set_value(Some((v, true)));
                            paused.update(|n| *n += 1);
                        }
                    });
                    return;
                }
            }
        }
        let s = r.scenario.clone();
        // A map with a metric has the levels too: going back to them needs no new map; a metric of
        // the shown one's family (L_A beside L_V) was computed with it: shown without a new map.
        // (A map stopped by an edit, `Idle` again, is not one: an edit undone maps again.)
        let stopped = progress.with_untracked(|p| matches!(p, Progress::Idle));
        if !stopped && map_scenario.with_untracked(|m| m.as_ref().is_some_and(|m| same_map(m, &s))) {
            if want.is_none() || map_metric.get_untracked() == want {
                return;
            }
            let sibling = want.as_deref().and_then(|k| map.with_untracked(|m| m.as_deref().and_then(|m| m.showing(k))));
            // (A finer grid still to come is shown with the same metric: see `Reply::Map` above.)
            if let Some(m) = sibling {
                map.set(Some(Arc::new(m)));
                map_metric.set(want);
                state.note("map:sibling", map_id.get_value());
                return;
            }
        }
        let id = map_id.get_value() + 1;
        map_id.set_value(id);
        started.set_value(dom::now_ms());
        let g = grids(&s);
        progress.set(Progress::Running { grid: 0, total: g.len(), fraction: 0.0 });
        map_scenario.set(Some(s.clone()));
        map_metric.set(want.clone());
        if client.with_value(|c| c.is_none()) {
            client.set_value(Some(WorkerClient::new(on_event)));
        }
        let request = Request::Map { id, scenario: Box::new(s), grids: g, metric: want, stop_url: new_stop_url(stop_url) };
        client.with_value(|c| {
            if let Some(c) = c {
                c.request(id, &request)
            }
        });
    });
}

/// A new stop URL for the next map request (the last one revoked: its map is over or stopped).
fn new_stop_url(slot: StoredValue<Option<String>>) -> Option<String> {
    revoke(slot);
    let blob = web_sys::Blob::new_with_str_sequence(&js_sys::Array::of1(&"1".into())).ok()?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).ok()?;
    slot.set_value(Some(url.clone()));
    Some(url)
}

/// Revokes the stop URL in `slot`, if any: the map's worker leaves the map at its next check.
fn revoke(slot: StoredValue<Option<String>>) {
    if let Some(url) = slot.try_update_value(|u| u.take()).flatten() {
        let _ = web_sys::Url::revoke_object_url(&url);
    }
}

/// The card's heading names the source the map is of (a flat's impacts are not at a crossing).
fn map_heading(source: crate::scenario::DiscreteSource) -> String {
    match source {
        crate::scenario::DiscreteSource::Crossing => "Map: the level around the crossing".into(),
        other => format!("Map: the level around the track ({})", other.label()),
    }
}

#[component]
pub fn MapCard() -> impl IntoView {
    let m = MapState::new(expect_context::<AppState>());
    run_worker(m);
    view! {
        <section class="stage-card map-card" data-testid="card-map" aria-label="Map">
            // The shown map's source (its track mark's), the scenario's before the first map.
            <header><h2>{move || map_heading(m.map_scenario.with(|s| s.as_ref().map(|s| s.excitation.discrete)).unwrap_or_else(|| m.state.scenario.with(|s| s.excitation.discrete)))}</h2></header>
            <p class="explain">"Every receiver of the map is the single run with the receiver moved there. Click the map to move the receiver (the results and the link follow)."</p>
            <MapControls m=m/>
            <MapStatus m=m/>
            <div class="charts wide">
                <MapFigure m=m/>
                <MapDistance m=m/>
            </div>
            <details class="explain">
                <summary>"Why the level falls with distance, why the two sides differ, and the grey FTA curves"</summary>
                <dl>{MAP_TEXT.iter().map(|(k, v)| view! { <dt>{*k}</dt><dd>{*v}</dd> }).collect_view()}</dl>
            </details>
        </section>
    }
}

/// What the map shows (the overall level, a band, an assessment metric) and the level criterion.
#[component]
fn MapControls(m: MapState) -> impl IntoView {
    let MapState { state, map, band, metric, part, unit, limit, map_scenario, .. } = m;
    // With the plain line: which part is drawn (the metric shows the whole excitation).
    let parts = move || {
        let s = map_scenario.get()?;
        map.with(|m| m.as_ref().is_some_and(|m| m.plain_line.is_some())).then(|| crate::plots::MapPart::ALL.map(|p| (p, p.label(&s))))
    };
    // A criterion typed that is not a number (the scenario keeps its criterion meanwhile).
    let criterion_problem = RwSignal::new(None::<String>);
    let set_criterion = move |text: String| {
        let text = text.trim().to_string();
        let value = if text.is_empty() { Some(None) } else { parse_number(&text).map(Some) };
        match value {
            Some(v) => {
                criterion_problem.set(None);
                if state.scenario.with_untracked(|s| s.assessment.level_criterion_db) != v {
                    state.commit(|s| s.assessment.level_criterion_db = v);
                }
            }
            None => criterion_problem.set(Some(format!("“{text}” is not a level in dB; the criterion is unchanged"))),
        }
    };
    let bands = move || map.with(|m| m.as_ref().map(|m| m.band_hz.clone()).unwrap_or_default());
    view! {
        <div class="study-form">
            <label>"show "
                <select data-testid="map-band" on:change=move |ev| {
                    // "overall", a band's index, or "metric:KEY" (recomputes the map with it).
                    let v = event_target_value(&ev);
                    band.set(v.parse::<usize>().ok());
                    metric.set(v.strip_prefix("metric:").map(String::from));
                }>
                    <option value="overall">"overall level"</option>
                    {move || bands().into_iter().enumerate().map(|(i, f)| {
                        let name = crate::plots::band_number(f).map(crate::plots::nominal_band_label).unwrap_or_default();
                        view! { <option value=i.to_string() selected=move || band.get() == Some(i)>{format!("{name} Hz band")}</option> }
                    }).collect_view()}
                    <optgroup label="assessment metric (a time history per point)">
                        {crate::assessment::METRICS.iter().map(|&(key, symbol, name, unit, _)| {
                            let selected = move || metric.with(|m| m.as_deref() == Some(key));
                            view! { <option value=format!("metric:{key}") title=name selected=selected>{format!("{symbol} [{unit}]")}</option> }
                        }).collect_view()}
                    </optgroup>
                </select>
            </label>
            {move || parts().map(|parts| view! {
                <label>"source "
                    <select data-testid="map-part" on:change=move |ev| part.set(crate::plots::MapPart::from_key(&event_target_value(&ev)).unwrap_or_default())>
                        {parts.into_iter().map(|(p, label)| view! { <option value=p.key() selected=move || part.get() == p>{label}</option> }).collect_view()}
                    </select>
                </label>
            })}
            // A metric is judged against its standard's criterion (the line below), not the level one.
            {move || metric.with(|m| m.is_some()).then(|| view! { <span class="note" data-testid="map-metric-criterion">"criterion: the metric's standard, at the receiver (below)"</span> })}
            <label style:display=move || if metric.with(|m| m.is_some()) { "none" } else { "" }>"criterion " <input type="text" inputmode="decimal" size="5" data-testid="map-criterion" placeholder="e.g. 70"
                prop:value=move || limit.get().map(format_number).unwrap_or_default() on:change=move |ev| set_criterion(event_target_value(&ev))/> " " {move || unit.get()}</label>
            {move || criterion_problem.get().map(|p| view! { <p class="errors" role="alert" data-testid="map-criterion-error">{p}</p> })}
        </div>
    }
}

/// The map's progress, where its criterion is met, and the points without a metric value.
#[component]
fn MapStatus(m: MapState) -> impl IntoView {
    let MapState { state, map, map_scenario, band, progress, unit, limit, .. } = m;
    let status = move || match progress.get() {
        Progress::Idle => "The map is computed after the results, in a worker of its own.".to_string(),
        Progress::Running { grid, total, fraction } => {
            let which = if grid == 0 { "a coarse grid" } else { "the full grid" };
            format!("computing {which} ({} of {total}): {:.0} %…", grid + 1, 100.0 * fraction)
        }
        Progress::Done { ms } => {
            // Counted as the CSV has them: one row per receiver.
            let n = map.with(|m| m.as_ref().map(|m| (m.x_m.len(), m.y_m.len())).unwrap_or_default());
            format!("{} receivers ({} along × {} across the track) in {:.1} s after the results", n.0 * n.1, n.0, n.1, ms / 1e3)
        }
        Progress::Failed(e) => format!("the map failed: {e}"),
    };
    let stale = move || state.scenario.with(|current| map_scenario.with(|m| m.as_ref().is_some_and(|m| !same_map(m, current))));
    let within = |m: &VibrationMap| format_number(m.y_m.iter().map(|y| y.abs()).fold(0.0, f64::max));
    // The distance curves run across the track through the receiver's grid column: name that line.
    let line = |m: &VibrationMap| m.x_m.get(m.receiver_index.1).map(|x| format!(" along x = {} m,", format_number((x * 10.0).round() / 10.0))).unwrap_or_default();
    // The metric's criterion (the assessment's strictest on it at the receiver) and where it is met.
    let metric_met = move |m: &VibrationMap| -> Option<String> {
        let c = m.metric.as_ref()?.criterion.as_ref()?;
        let parts: Vec<String> = m
            .distance_curves()
            .into_iter()
            .map(|d| match d.metric_first_met_m {
                Some(x) => format!("{}: from {} m", d.side.label(), format_number((x * 10.0).round() / 10.0)),
                None => format!("{}: not within {} m", d.side.label(), within(m)),
            })
            .collect();
        Some(format!("{} {}: {} {} met (at or below) —{} {}", c.standard, c.check, crate::format::sig(c.limit, 3), c.unit, line(m), parts.join("; ")))
    };
    let met = move || {
        if let Some(t) = map.with(|v| v.as_deref().filter(|v| m.shows_metric(v)).map(metric_met)) {
            return t;
        }
        let l = limit.get()?;
        map.with(|m| {
            let m = m.as_ref()?;
            let parts: Vec<String> = criterion_distances(m, band.get(), l)
                .into_iter()
                .map(|(side, d)| match d {
                    Some(d) => format!("{}: from {} m", side.label(), format_number((d * 10.0).round() / 10.0)),
                    None => format!("{}: not within {} m", side.label(), within(m)),
                })
                .collect();
            Some(format!("{} {} met (at or below) —{} {}", format_number(l), unit.get(), line(m), parts.join("; ")))
        })
    };
    // With a building a metric is the floor's at every point; the levels and bands stay free-field.
    let indoors = move || {
        let shown = map.with(|v| v.as_deref().is_some_and(|v| m.shows_metric(v)));
        map_scenario.with(|s| {
            let s = s.as_ref().filter(|_| shown)?;
            let b = s.receiver.building.as_ref()?;
            let method = super::building_view::method_label(s)?;
            Some(format!("Indoors: at every point the floor of storey {} as if the building stood there, by {method}; the overall level and the bands stay at the free field.", b.storey))
        })
    };
    view! {
        <p class="note" data-testid="map-status" aria-live="polite">{status}{move || stale().then_some(" — for the previous scenario; a new map follows its results")}</p>
        {move || indoors().map(|t| view! { <p class="note" data-testid="map-indoors">{t}</p> })}
        {move || met().map(|t| view! { <p class="note" data-testid="map-met">{t}</p> })}
        // Far points of a slow or long train may need a longer record than a time history may have.
        {move || map.with(|v| v.as_deref().filter(|v| m.shows_metric(v)).and_then(|v| v.metric.as_ref()?.unavailable.clone()))
            .map(|t| view! { <p class="note" data-testid="map-metric-unavailable">{format!("{t} (grey on the map, gaps in the curve; the criterion distance is not claimed past them)")}</p> })}
    }
}

/// The heat map: its exports, the canvas (pointer and keyboard move the receiver), the read-out
/// and the data table.
#[component]
fn MapFigure(m: MapState) -> impl IntoView {
    let MapState { state, map, hover, cursor, map_id, heat, .. } = m;
    let canvas = NodeRef::<html::Canvas>::new();
    let wrap = NodeRef::<html::Div>::new();
    let width = RwSignal::new(0.0f64);
    follow_width(wrap, width);
    let height = move |w: f64| (w * if w < 560.0 { 0.95 } else { 0.5 }).clamp(300.0, 560.0);
    Effect::new(move |_| {
        let w = width.get();
        let hm = heat.get();
        if w < 10.0 {
            return;
        }
        if let Some(c) = canvas.get() {
            paint(&c, &hm, w, height(w));
            if hm.has_data() {
                state.note("paint:map", map_id.get_value());
            }
        }
    });

    // The grid point under the pointer (CSS pixels within the canvas).
    let point_at = move |ox: f64, oy: f64| -> Option<(usize, usize)> {
        let w = width.get_untracked();
        let dpr = dom::device_pixel_ratio();
        heat.with_untracked(|hm| {
            if !hm.has_data() {
                return None;
            }
            let rect = hm.layout(w * dpr, height(w) * dpr, &canvas_style(w));
            let (x, y) = rect.position(ox * dpr, oy * dpr)?;
            hm.nearest(x, y)
        })
    };
    let on_move = move |ev: web_sys::MouseEvent| {
        let text = point_at(ev.offset_x() as f64, ev.offset_y() as f64).map(|(iy, ix)| heat.with_untracked(|hm| describe_point(hm, iy, ix)));
        hover.set(text);
    };
    let move_receiver = move |(iy, ix): (usize, usize)| {
        let Some((x, y)) = heat.with_untracked(|hm| Some((*hm.x_m.get(ix)?, *hm.y_m.get(iy)?))) else { return };
        state.commit(|s| {
            s.receiver.along_track = x;
            s.receiver.distance = y.abs();
            s.receiver.side = ReceiverSide::of(y);
        });
    };

    // Keyboard: the arrows walk a cursor over the grid (up: towards +y, the crossing-rail side, as
    // drawn), Enter or Space moves the receiver there.
    let show_cursor = move |p: (usize, usize)| {
        cursor.set(Some(p));
        // A finger's tap on the map focuses it too: the hint in its words there.
        let how = if dom::coarse_pointer() { "tap to move the receiver here" } else { "Enter moves the receiver here" };
        hover.set(Some(format!("{} — {how}", heat.with_untracked(|hm| describe_point(hm, p.0, p.1)))));
    };
    let on_click = move |ev: web_sys::MouseEvent| {
        if let Some(p) = point_at(ev.offset_x() as f64, ev.offset_y() as f64) {
            // The click focuses the map too: the keyboard cursor starts from the new receiver.
            show_cursor(p);
            // A click or tap has moved the receiver already: no keyboard hint.
            hover.set(Some(format!("{} — the receiver is here now", heat.with_untracked(|hm| describe_point(hm, p.0, p.1)))));
            move_receiver(p);
        }
    };
    let on_focus = move |_| {
        if let Some(p) = map.with_untracked(|m| m.as_ref().map(|m| m.receiver_index)) {
            show_cursor(p);
        }
    };
    let on_blur = move |_| {
        cursor.set(None);
        hover.set(None);
    };
    let on_key = move |ev: web_sys::KeyboardEvent| {
        let Some((iy, ix)) = cursor.get_untracked() else { return };
        let (ny, nx) = heat.with_untracked(|hm| (hm.y_m.len(), hm.x_m.len()));
        if ny == 0 || nx == 0 {
            return;
        }
        let next = match ev.key().as_str() {
            "ArrowLeft" => (iy, ix.saturating_sub(1)),
            "ArrowRight" => (iy, (ix + 1).min(nx - 1)),
            "ArrowUp" => ((iy + 1).min(ny - 1), ix),
            "ArrowDown" => (iy.saturating_sub(1), ix),
            "Home" => (iy, 0),
            "End" => (iy, nx - 1),
            "Enter" | " " => {
                ev.prevent_default();
                move_receiver((iy, ix));
                return;
            }
            _ => return,
        };
        ev.prevent_default();
        show_cursor(next);
    };
    let has_map = move || heat.with(|h| h.has_data());
    view! {
        <figure class="chart" class:empty=move || !has_map() data-testid="chart-map">
            <div class="chart-bar">
                <figcaption>{move || heat.with(|h| h.title.clone())}</figcaption>
                <MapExports m=m canvas=canvas/>
            </div>
            <div class="canvas-wrap" node_ref=wrap>
                <canvas node_ref=canvas role="img" tabindex="0" style="cursor: crosshair" data-testid="canvas-map"
                    data-legend=move || heat.with(|h| h.legend().iter().map(|l| l.label()).collect::<Vec<_>>().join(","))
                    aria-label=move || format!("{} Arrow keys select a receiver, Enter moves it there.", heat.with(|h| h.description()))
                    on:mousemove=on_move on:mouseleave=move |_| if cursor.get_untracked().is_none() { hover.set(None) } on:click=on_click
                    on:focus=on_focus on:blur=on_blur on:keydown=on_key></canvas>
            </div>
            <MapReadout m=m/>
            <details class="data-table">
                <summary>"Data table"</summary>
                <div class="table-wrap"><MapTable heat=heat/></div>
            </details>
        </figure>
    }
}

/// PNG (the canvas as drawn), SVG and CSV of the heat map.
#[component]
fn MapExports(m: MapState, canvas: NodeRef<html::Canvas>) -> impl IntoView {
    let MapState { state, heat, .. } = m;
    let export_png = move |_| {
        if let Some(c) = canvas.get() {
            match c.to_data_url() {
                Ok(url) => {
                    if let Err(e) = dom::click_link(&export_name("map", "png"), &url) {
                        state.banner.set(Some(format!("PNG export failed: {e}")));
                    }
                }
                Err(_) => state.banner.set(Some("PNG export failed: the canvas cannot be read".into())),
            }
        }
    };
    let export_svg = move |_| {
        let r = heat_map_svg(&heat.get_untracked(), &PlotStyle::default(), 960, 560).and_then(|svg| dom::download_text(&export_name("map", "svg"), "image/svg+xml", &svg));
        if let Err(e) = r {
            state.banner.set(Some(format!("SVG export failed: {e}")));
        }
    };
    let export_csv = move |_| {
        if let Err(e) = dom::download_text(&export_name("map", "csv"), "text/csv", &heat.with_untracked(|h| h.csv())) {
            state.banner.set(Some(format!("CSV export failed: {e}")));
        }
    };
    let has_map = move || heat.with(|h| h.has_data());
    view! {
        <div class="chart-actions" role="group" aria-label="Export the map">
            <button type="button" class="small" on:click=export_png disabled=move || !has_map() data-testid="png-map">"PNG"</button>
            <button type="button" class="small" on:click=export_svg disabled=move || !has_map() data-testid="svg-map">"SVG"</button>
            <button type="button" class="small" on:click=export_csv disabled=move || !has_map() data-testid="csv-map">"CSV"</button>
        </div>
    }
}

/// The point under the pointer or the keyboard cursor, and the map's value at the receiver.
#[component]
fn MapReadout(m: MapState) -> impl IntoView {
    let MapState { map, hover, cursor, heat, .. } = m;
    // The map's level at the scenario's receiver (the grid contains it exactly).
    let at_receiver = move || {
        heat.with(|hm| {
            map.with(|m| {
                let m = m.as_ref()?;
                let (iy, ix) = m.receiver_index;
                let l = *hm.values.get(iy)?.get(ix)?;
                Some((l, describe_point(hm, iy, ix)))
            })
        })
    };
    view! {
        <p class="note" data-testid="map-hover" aria-live=move || if cursor.get().is_some() { "polite" } else { "off" }>{move || hover.get().unwrap_or_else(|| if dom::coarse_pointer() { "Tap the map to move the receiver there; the level there shows here.".into() } else { "Point at the map (or focus it and use the arrow keys) for the level there; click (or press Enter) to move the receiver.".into() })}</p>
        {move || at_receiver().map(|(l, t)| view! { <p class="note" data-testid="map-at-receiver" data-level=l.to_string()>"At the receiver: "{t}</p> })}
    }
}

/// The heat map's values as a table (rows: y, columns: x).
#[component]
fn MapTable(heat: Memo<HeatMap>) -> impl IntoView {
    move || {
        let (cols, rows) = heat.with(|h| h.table());
        let caption = heat.with(|h| format!("{} [{}] of the map (rows: y, columns: x; * noise-limited)", h.quantity, h.unit));
        view! {
            <table data-testid="map-table">
                <caption class="sr-only">{caption}</caption>
                <thead><tr>{cols.into_iter().map(|c| view! { <th scope="col">{c}</th> }).collect_view()}</tr></thead>
                <tbody>{rows.into_iter().map(|r| view! { <tr>{r.into_iter().map(|v| view! { <td>{v}</td> }).collect_view()}</tr> }).collect_view()}</tbody>
            </table>
        }
    }
}

/// The level (or the metric) against distance on both sides.
#[component]
fn MapDistance(m: MapState) -> impl IntoView {
    let MapState { map, band, unit, limit, .. } = m;
    let curve = Memo::new(move |_| {
        let u = unit.get();
        map.with(|v| {
            let empty = VibrationMap::default();
            let v = v.as_deref().unwrap_or(&empty);
            match m.shows_metric(v).then(|| metric_distance_figure(v)).flatten() {
                Some(f) => f,
                None => distance_figure(v, band.get(), &u, limit.get()),
            }
        })
    });
    let curve_style = Memo::new(|_| PlotStyle::default());
    view! { <FigureView id="map-distance" figure=curve style=curve_style aspect=0.5/> }
}
