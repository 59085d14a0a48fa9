//! The app shell: header with the share link, the message banner, and the two-pane layout
//! (inputs | results) that collapses to one column on narrow screens.

use super::dom;
use super::editors::Editors;
use super::results_view::ResultsView;
use super::state::AppState;
use super::validation_view::ValidationPanel;
use leptos::prelude::*;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// Mounts the app on the page, or one of the documents when the address asks for it (`?doc=model`).
pub fn start() {
    console_error_panic_hook::set_once();
    let search = dom::window().ok().and_then(|w| w.location().search().ok()).unwrap_or_default();
    match super::docs::requested(&search) {
        Some(id) => leptos::mount::mount_to_body(move || view! { <DocPage id=id/> }),
        None => leptos::mount::mount_to_body(App),
    }
}

/// A document of the site (docs/model.md, docs/validation.md) as an HTML page, from the copy
/// served beside the app (fetched, so that it is not part of the wasm download).
#[component]
fn DocPage(id: &'static str) -> impl IntoView {
    let Some(doc) = super::docs::find(id) else { return ().into_any() };
    if let Ok(d) = dom::document() {
        d.set_title(&format!("{} — crossvib", doc.title));
    }
    let html: RwSignal<Option<Result<String, String>>> = RwSignal::new(None);
    leptos::task::spawn_local(async move {
        html.set(Some(dom::fetch_text(doc.file).await.map(|md| super::docs::render(&md))));
        // The section the address names exists once the page is drawn.
        request_animation_frame(|| {
            let h = dom::hash();
            if let (false, Ok(d)) = (h.is_empty(), dom::document()) {
                if let Some(el) = d.get_element_by_id(&h) {
                    el.scroll_into_view();
                }
            }
        });
    });
    let body = move || match html.get() {
        None => view! { <p class="hint doc" data-testid="doc-loading">"Loading the document…"</p> }.into_any(),
        Some(Err(e)) => view! {
            <p class="hint doc" role="alert" data-testid="doc-error">{format!("The document could not be loaded ({e}).")}</p>
        }
        .into_any(),
        Some(Ok(h)) => view! { <main class="doc" data-testid="doc-page" data-doc=id inner_html=h></main> }.into_any(),
    };
    view! {
        <header class="app-header">
            <div class="brand">
                <h1><a class="home" href="./">"crossvib"</a></h1>
                <p class="tagline">{doc.title}</p>
            </div>
            <nav class="doc-nav" aria-label="Documents">
                <a href="./" data-testid="doc-back">"← Back to the app"</a>
                {super::docs::DOCS.iter().map(|d| view! {
                    <a href=super::docs::href(d.id, None) aria-current=(d.id == id).then_some("page")>{d.title}</a>
                }).collect_view()}
            </nav>
        </header>
        {body}
    }
    .into_any()
}

/// Moves the keyboard focus (and the view) to an element by id.
fn focus_id(id: &str) {
    if let Some(el) = dom::document().ok().and_then(|d| d.get_element_by_id(id)) {
        el.scroll_into_view();
        if let Ok(h) = el.dyn_into::<web_sys::HtmlElement>() {
            let _ = h.focus();
        }
    }
}

/// Exposes a tiny test API on `window.crossvibTest` (used by the browser tests and the benchmark):
/// `crashWorker()` makes the worker fail like a bug would; `paintAll()` draws every chart, also
/// those away from the screen (as printing does); `state()` reports the run status
/// (versions of the complete and of the partial results, timings, and the recent events: worker
/// replies `partial` / `done` and chart paints `paint:<chart>`, each with its version and time).
fn install_test_hooks(state: AppState) {
    let Ok(w) = dom::window() else { return };
    let api = js_sys::Object::new();
    let crash = Closure::<dyn Fn()>::new(move || state.crash_worker());
    let paint_all = Closure::<dyn Fn()>::new(move || state.paint_all.set(true));
    let status = Closure::<dyn Fn() -> JsValue>::new(move || {
        let o = js_sys::Object::new();
        let _ = js_sys::Reflect::set(&o, &"version".into(), &JsValue::from_f64(state.version.get_untracked() as f64));
        let _ = js_sys::Reflect::set(&o, &"resultsVersion".into(), &JsValue::from_f64(state.results_version.get_untracked() as f64));
        let first = state.first_results_ms.get_untracked().map(JsValue::from_f64).unwrap_or(JsValue::NULL);
        let _ = js_sys::Reflect::set(&o, &"firstResultsMs".into(), &first);
        let _ = js_sys::Reflect::set(&o, &"workerReady".into(), &JsValue::from_bool(state.worker_ready()));
        let _ = js_sys::Reflect::set(&o, &"lastPaintMs".into(), &JsValue::from_f64(state.last_paint_ms.get_value()));
        let timing = state.results.with_untracked(|r| r.as_ref().and_then(|r| serde_json::to_string(&r.timing_ms).ok())).unwrap_or_default();
        let _ = js_sys::Reflect::set(&o, &"timingJson".into(), &JsValue::from_str(&timing));
        let _ = js_sys::Reflect::set(&o, &"partialVersion".into(), &JsValue::from_f64(state.display_version.get_untracked() as f64));
        let events = js_sys::Array::new();
        state.events.with_value(|ev| {
            for (what, version, ms) in ev {
                events.push(&js_sys::Array::of3(&JsValue::from_str(what), &JsValue::from_f64(*version as f64), &JsValue::from_f64(*ms)));
            }
        });
        let _ = js_sys::Reflect::set(&o, &"events".into(), &events);
        let _ = js_sys::Reflect::set(&o, &"lastRunMs".into(), &state.last_run_ms.get_untracked().map(JsValue::from_f64).unwrap_or(JsValue::NULL));
        o.into()
    });
    let _ = js_sys::Reflect::set(&api, &"crashWorker".into(), crash.as_ref());
    let _ = js_sys::Reflect::set(&api, &"paintAll".into(), paint_all.as_ref());
    // The browser tests draw every chart from the start (their init script sets this), but for
    // the one that tests the drawing near the screen.
    if js_sys::Reflect::get(&w, &"crossvibPaintAll".into()).is_ok_and(|v| v.is_truthy()) {
        state.paint_all.set(true);
    }
    // A printed page shows every chart, also those not drawn yet.
    let _ = w.add_event_listener_with_callback("beforeprint", paint_all.as_ref().unchecked_ref());
    let printed = Closure::<dyn Fn()>::new(move || {
        if !js_sys::Reflect::get(&dom::window().map(JsValue::from).unwrap_or(JsValue::NULL), &"crossvibPaintAll".into()).is_ok_and(|v| v.is_truthy()) {
            state.paint_all.set(false);
        }
    });
    let _ = w.add_event_listener_with_callback("afterprint", printed.as_ref().unchecked_ref());
    printed.forget();
    let _ = js_sys::Reflect::set(&api, &"state".into(), status.as_ref());
    let _ = js_sys::Reflect::set(&w, &"crossvibTest".into(), &api);
    crash.forget();
    paint_all.forget();
    status.forget();
}

/// Opens links pasted into the address bar of the open page: the fragment the event navigated to,
/// not the address when it is handled (the app may have written its own link in between, after a
/// run's results: the pasted link was then lost).
fn listen_for_hash_changes(state: AppState) {
    let Ok(w) = dom::window() else { return };
    let cb = Closure::<dyn Fn(web_sys::HashChangeEvent)>::new(move |ev: web_sys::HashChangeEvent| {
        let url = ev.new_url();
        state.open_fragment(url.split_once('#').map_or("", |(_, f)| f));
    });
    let _ = w.add_event_listener_with_callback("hashchange", cb.as_ref().unchecked_ref());
    cb.forget();
}

/// The share-link controls: copy the link, or say why there is none.
#[component]
fn ShareLink() -> impl IntoView {
    let state = expect_context::<AppState>();
    let feedback = RwSignal::new(None::<String>);
    let copy = move |_| {
        match state.share_url() {
            Ok(url) => {
                leptos::task::spawn_local(async move {
                    match dom::copy_text(&url).await {
                        Ok(()) => feedback.set(Some("Link copied".into())),
                        Err(_) => feedback.set(Some(format!("Copy this link: {url}"))),
                    }
                });
            }
            Err(e) => feedback.set(Some(e)),
        }
    };
    view! {
        <div class="share">
            <button type="button" on:click=copy data-testid="copy-link" disabled=move || state.link_problem.with(|p| p.is_some())
                title="Copy a link that reopens exactly this scenario">"Copy link"</button>
            {move || feedback.get().map(|f| view! { <span class="note" data-testid="copy-feedback">{f}</span> })}
            {move || state.link_problem.get().map(|p| view! { <span class="note warn" data-testid="link-problem">{p}</span> })}
        </div>
    }
}

#[component]
fn App() -> impl IntoView {
    let state = AppState::new();
    provide_context(state);
    install_test_hooks(state);
    listen_for_hash_changes(state);
    view! {
        // Past the editors' tab stops to the results (keyboard users; visible when focused).
        <a class="skip-link" href="#results-top" data-testid="skip-results"
            on:click=move |ev| { ev.prevent_default(); focus_id("results-top"); }>"Skip to results"</a>
        <header class="app-header">
            <div class="brand">
                <h1>"crossvib"</h1>
                <p class="tagline">"Ground vibration from a train passing a railway crossing — the hybrid model, computed in your browser"</p>
            </div>
            <div class="header-actions">
                // On a phone the results come first; this jumps to the editors below them.
                <button type="button" class="jump" data-testid="jump-inputs"
                    on:click=move |_| focus_id("scenario-top")>"Edit the scenario ↓"</button>
                <ShareLink/>
            </div>
        </header>
        <Show when=move || state.banner.with(|b| b.is_some())>
            <div class="banner" role="alert" data-testid="banner">
                <span data-testid="banner-text">{move || state.banner.get().unwrap_or_default()}</span>
                <button type="button" class="icon" aria-label="Dismiss this message" data-testid="banner-dismiss" on:click=move |_| state.banner.set(None)>"✕"</button>
            </div>
        </Show>
        <div class="layout">
            <aside class="inputs" aria-label="Scenario" id="scenario-top" tabindex="-1">
                <Editors/>
            </aside>
            <main class="outputs" id="results-top" tabindex="-1">
                <ResultsView/>
            </main>
        </div>
        <ValidationPanel/>
        <footer class="app-footer">
            <p>"crossvib — hybrid model after the seed paper \"Prediction of ground-borne vibration generated at railway crossings using a hybrid model\". Levels are free-field ground-surface values. All computation runs on your machine, in Web Workers."</p>
        </footer>
    }
}
