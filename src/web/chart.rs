//! A chart on screen: a HiDPI canvas (backing store = CSS size × devicePixelRatio) redrawn when the
//! data, the pins or its size change; export buttons (PNG, SVG, CSV); and the data table behind it
//! for screen readers.

use super::dom;
use super::io::export_name;
use super::state::AppState;
use crate::plots::{draw_figure, draw_figure_framed, ChartKind, Figure, PlotStyle, XFrame};
use leptos::html;
use leptos::prelude::*;
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// The canvas backend with its text measurements remembered and taken off the page's layout.
/// Plotters measures a label by adding a span to the page and reading its size, which makes the
/// browser lay out the whole page (just changed by the new results) — for every new tick label, on
/// every redraw: the largest single cost of an edit on the main thread (issue 27's profile). Here
/// the span is measured once per font, for the height (the page's line height, text-independent
/// on one line); the widths come from the canvas's `measureText` in the font the label is drawn in,
/// which needs no layout; and every size is remembered.
struct MeasuredCanvas(CanvasBackend);

/// Text, font family, style and size (bits) → the measured (width, height) [px].
type TextSizes = std::collections::HashMap<(String, String, String, u64), (u32, u32)>;

thread_local! {
    static TEXT_SIZES: std::cell::RefCell<TextSizes> = std::cell::RefCell::new(TextSizes::new());
    /// Font (as the canvas backend sets it) → the height of a line in it [px], measured on the page.
    static LINE_HEIGHTS: std::cell::RefCell<std::collections::HashMap<String, u32>> = std::cell::RefCell::new(Default::default());
    /// A canvas of its own (never on the page) for `measureText`.
    static MEASURE: Option<web_sys::CanvasRenderingContext2d> = dom::document()
        .ok()
        .and_then(|d| d.create_element("canvas").ok())
        .and_then(|c| c.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        .and_then(|c| c.get_context("2d").ok().flatten())
        .and_then(|c| c.dyn_into::<web_sys::CanvasRenderingContext2d>().ok());
}

/// The width of `text` drawn in `font` [px], as the page's layout would give a span of it: the
/// advance in layout units (1/64 px, rounded up) snapped to a whole pixel.
fn text_width(font: &str, text: &str) -> Option<u32> {
    MEASURE.with(|m| {
        let m = m.as_ref()?;
        m.set_font(font);
        // `measureText(text).width`, read without web-sys's TextMetrics binding (one feature less).
        let ctx = m.unchecked_ref::<js_sys::Object>();
        let measure = js_sys::Reflect::get(ctx, &"measureText".into()).ok()?.dyn_into::<js_sys::Function>().ok()?;
        let w = js_sys::Reflect::get(&measure.call1(ctx, &text.into()).ok()?, &"width".into()).ok()?.as_f64()?;
        w.is_finite().then(|| ((w * 64.0).ceil() / 64.0).round().max(0.0) as u32)
    })
}

impl plotters_backend::DrawingBackend for MeasuredCanvas {
    type ErrorType = <CanvasBackend as plotters_backend::DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }
    fn ensure_prepared(&mut self) -> Result<(), plotters_backend::DrawingErrorKind<Self::ErrorType>> {
        self.0.ensure_prepared()
    }
    fn present(&mut self) -> Result<(), plotters_backend::DrawingErrorKind<Self::ErrorType>> {
        self.0.present()
    }
    fn draw_pixel(
        &mut self,
        point: plotters_backend::BackendCoord,
        color: plotters_backend::BackendColor,
    ) -> Result<(), plotters_backend::DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_pixel(point, color)
    }
    fn draw_line<S: plotters_backend::BackendStyle>(
        &mut self,
        from: plotters_backend::BackendCoord,
        to: plotters_backend::BackendCoord,
        style: &S,
    ) -> Result<(), plotters_backend::DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_line(from, to, style)
    }
    fn draw_rect<S: plotters_backend::BackendStyle>(
        &mut self,
        upper_left: plotters_backend::BackendCoord,
        bottom_right: plotters_backend::BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), plotters_backend::DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }
    fn draw_path<S: plotters_backend::BackendStyle, I: IntoIterator<Item = plotters_backend::BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), plotters_backend::DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_path(path, style)
    }
    fn draw_circle<S: plotters_backend::BackendStyle>(
        &mut self,
        center: plotters_backend::BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), plotters_backend::DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_circle(center, radius, style, fill)
    }
    fn fill_polygon<S: plotters_backend::BackendStyle, I: IntoIterator<Item = plotters_backend::BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), plotters_backend::DrawingErrorKind<Self::ErrorType>> {
        self.0.fill_polygon(vert, style)
    }
    fn draw_text<S: plotters_backend::BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: plotters_backend::BackendCoord,
    ) -> Result<(), plotters_backend::DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_text(text, style, pos)
    }
    fn estimate_text_size<S: plotters_backend::BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), plotters_backend::DrawingErrorKind<Self::ErrorType>> {
        let key = (text.to_string(), style.family().as_str().to_string(), style.style().as_str().to_string(), style.size().to_bits());
        if let Some(size) = TEXT_SIZES.with(|m| m.borrow().get(&key).copied()) {
            return Ok(size);
        }
        // The font string exactly as plotters-canvas sets it to draw (`draw_text`).
        let font = format!("{} {}px {}", style.style().as_str(), style.size(), style.family().as_str());
        let size = match (LINE_HEIGHTS.with(|h| h.borrow().get(&font).copied()), text_width(&font, text)) {
            (Some(h), Some(w)) => (w, h),
            _ => {
                let (w, h) = self.0.estimate_text_size(text, style)?;
                let w = text_width(&font, text).unwrap_or(w);
                LINE_HEIGHTS.with(|m| m.borrow_mut().insert(font, h));
                (w, h)
            }
        };
        TEXT_SIZES.with(|m| {
            let mut m = m.borrow_mut();
            // Bounded: tick labels of many different scales could otherwise accumulate.
            if m.len() > 20_000 {
                m.clear();
            }
            m.insert(key, size);
        });
        Ok(size)
    }
}

/// Sizes `canvas` to `css_w` × `css_h` CSS pixels at the device pixel ratio (the backing store in
/// device pixels, the height in CSS); returns that ratio.
pub(super) fn size_canvas(canvas: &web_sys::HtmlCanvasElement, css_w: f64, css_h: f64) -> f64 {
    let dpr = dom::device_pixel_ratio();
    let (w, h) = ((css_w * dpr).round().max(1.0) as u32, (css_h * dpr).round().max(1.0) as u32);
    if canvas.width() != w {
        canvas.set_width(w);
    }
    if canvas.height() != h {
        canvas.set_height(h);
    }
    let _ = web_sys::HtmlElement::style(canvas).set_property("height", &format!("{css_h}px"));
    dpr
}

/// Draws `fig` on `canvas` at `css_w` × `css_h` CSS pixels; returns its x axis's frame in CSS pixels.
fn paint(canvas: &web_sys::HtmlCanvasElement, fig: &Figure, style: &PlotStyle, css_w: f64, css_h: f64) -> Option<XFrame> {
    let dpr = size_canvas(canvas, css_w, css_h);
    let Some(backend) = CanvasBackend::with_canvas_object(canvas.clone()) else {
        dom::log_error("crossvib: no 2D context for a chart");
        return None;
    };
    let root = MeasuredCanvas(backend).into_drawing_area();
    let style = PlotStyle { scale: dpr, compact: css_w < 460.0, ..style.clone() };
    // Dense curves at the canvas's resolution (the plot area is narrower than the canvas).
    let thin = super::thin::for_canvas(fig, canvas.width() as usize);
    let frame = match draw_figure_framed(&root, thin.as_ref().unwrap_or(fig), &style) {
        Ok(f) => f,
        Err(e) => {
            dom::log_error(&format!("crossvib: drawing failed: {e}"));
            None
        }
    };
    let _ = root.present();
    frame.map(|f| XFrame { px: (f.px.0 / dpr, f.px.1 / dpr), plot_px: (f.plot_px.0 / dpr, f.plot_px.1 / dpr), ..f })
}

/// The SVG of a figure, at a fixed export size.
fn figure_svg(fig: &Figure, style: &PlotStyle) -> Result<String, String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (960, 560)).into_drawing_area();
        let style = PlotStyle { scale: 1.0, compact: false, font_scale: 1.24, ..style.clone() };
        draw_figure(&root, fig, &style)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// Keeps `width` at the CSS width of `wrap` (layout, window resizes, the phone's rotation), from a
/// ResizeObserver only: it reports the first width after the browser's own layout, where reading
/// `clientWidth` at mount forced a layout of the whole page once per chart (issue 27).
pub fn follow_width(wrap: NodeRef<html::Div>, width: RwSignal<f64>) {
    Effect::new(move |prev: Option<bool>| {
        if prev == Some(true) {
            return true;
        }
        let Some(el) = wrap.get() else { return false };
        let cb = Closure::<dyn FnMut(js_sys::Array)>::new(move |entries: js_sys::Array| {
            if let Some(entry) = entries.get(0).dyn_ref::<web_sys::ResizeObserverEntry>() {
                let w = entry.content_rect().width();
                // The observer reports once more when a chart unmounts (a Building card's charts go
                // with the building): its width signal is gone by then.
                if width.try_get_untracked().is_some_and(|old| (w - old).abs() >= 1.0) {
                    width.try_set(w);
                }
            }
        });
        if let Ok(obs) = web_sys::ResizeObserver::new(cb.as_ref().unchecked_ref()) {
            obs.observe(&el);
        }
        cb.forget();
        true
    });
}

/// Keeps `near` true while `wrap` is within a screen's height of the viewport (an
/// IntersectionObserver; true where the browser has none).
pub fn follow_nearness(wrap: NodeRef<html::Div>, near: RwSignal<bool>) {
    Effect::new(move |prev: Option<bool>| {
        if prev == Some(true) {
            return true;
        }
        let Some(el) = wrap.get() else { return false };
        let cb = Closure::<dyn FnMut(js_sys::Array)>::new(move |entries: js_sys::Array| {
            // The last entry is the newest state.
            if let Some(entry) = entries.iter().last().and_then(|e| e.dyn_into::<web_sys::IntersectionObserverEntry>().ok()) {
                near.try_set(entry.is_intersecting());
            }
        });
        let options = web_sys::IntersectionObserverInit::new();
        options.set_root_margin("100% 0px");
        match web_sys::IntersectionObserver::new_with_options(cb.as_ref().unchecked_ref(), &options) {
            Ok(obs) => {
                obs.observe(&el);
                // Held from the wasm side: an observer nothing references may be collected, and
                // then it reports no more.
                std::mem::forget(obs);
            }
            Err(_) => near.set(true),
        }
        cb.forget();
        true
    });
}

/// One chart of the results. `compact` draws it smaller (in the editors).
#[component]
pub fn Chart(
    /// Which chart.
    kind: ChartKind,
    /// Height as a fraction of the width (clamped to a readable range).
    #[prop(default = 0.58)]
    aspect: f64,
    /// A smaller chart without a data table (the shape previews in the editors).
    #[prop(default = false)]
    preview: bool,
    /// Draw the scenario being edited at once (for charts that need only the scenario, such as
    /// the wheel profile), instead of the last results.
    #[prop(default = false)]
    live: bool,
) -> impl IntoView {
    let state = expect_context::<AppState>();
    let figure = Memo::new(move |_| {
        let (mut data, mut style) = state.plot_data();
        if live {
            // Only the scenario part of these results is read (the chart draws the input itself).
            let current = std::sync::Arc::new(crate::results::Results::new(state.scenario.get()));
            if state.display.with(|r| r.is_some()) {
                data[0] = current;
            } else {
                data.insert(0, current);
                style.labels.insert(0, "current".into());
            }
        }
        let refs: Vec<&crate::results::Results> = data.iter().map(|r| r.as_ref()).collect();
        kind.figure(&refs, &style)
    });
    let style = Memo::new(move |_| state.plot_data().1);
    view! { <FigureView id=kind.id() figure=figure style=style aspect=aspect preview=preview notify=!preview/> }
}

/// A figure on a canvas, with its PNG / SVG / CSV exports and (unless `preview`) a data table.
/// `id` names its test ids and export files; `notify` records paints for the browser tests.
#[component]
pub fn FigureView(
    id: &'static str,
    figure: Memo<Figure>,
    style: Memo<PlotStyle>,
    #[prop(default = 0.58)]
    aspect: f64,
    #[prop(default = false)]
    preview: bool,
    #[prop(default = false)]
    notify: bool,
    /// A mouse drag across the plot selects an x range (a chart's zoom): called with it, in the
    /// x axis's units. Touch is left to scroll the page (the chart's buttons zoom there).
    #[prop(optional)]
    on_select: Option<Callback<(f64, f64)>>,
) -> impl IntoView {
    let state = expect_context::<AppState>();
    let canvas = NodeRef::<html::Canvas>::new();
    let wrap = NodeRef::<html::Div>::new();
    let width = RwSignal::new(0.0f64);
    let frame = StoredValue::new(None::<XFrame>);
    // The drag in CSS pixels from the canvas's left edge: (start, now).
    let drag = RwSignal::new(None::<(f64, f64)>);

    follow_width(wrap, width);
    // Drawn only near the screen (issue 27): a chart further away is sized (the page keeps its
    // layout) and marked stale, and drawn when it comes near or the page is printed.
    let near = RwSignal::new(false);
    follow_nearness(wrap, near);
    let stale = StoredValue::new(true);
    let draw = move |c: &web_sys::HtmlCanvasElement, w: f64, h: f64| {
        frame.set_value(figure.with_untracked(|fig| style.with_untracked(|st| paint(c, fig, st, w, h))));
        stale.set_value(false);
        let _ = c.remove_attribute("data-stale");
        if notify {
            state.last_paint_ms.set_value(dom::now_ms());
            state.note(&format!("paint:{id}"), state.display_version.get_untracked());
        }
    };
    let height = move |w: f64| (w * aspect).clamp(if preview { 150.0 } else { 270.0 }, 460.0);
    Effect::new(move |_| {
        let w = width.get();
        figure.track();
        style.track();
        if w < 10.0 {
            return;
        }
        let Some(c) = canvas.get() else { return };
        if near.get_untracked() || state.paint_all.get_untracked() {
            draw(&c, w, height(w));
        } else {
            size_canvas(&c, w, height(w));
            stale.set_value(true);
            let _ = c.set_attribute("data-stale", "true");
        }
    });
    Effect::new(move |_| {
        let show = near.get() || state.paint_all.get();
        let w = width.get_untracked();
        if let (true, true, Some(c)) = (show, stale.get_value(), canvas.get_untracked()) {
            if w >= 10.0 {
                draw(&c, w, height(w));
            }
        }
    });

    let export_png = move |_| {
        if let Some(c) = canvas.get() {
            let w = width.get_untracked();
            if stale.get_value() && w >= 10.0 {
                draw(&c, w, height(w));
            }
            match c.to_data_url() {
                Ok(url) => {
                    if let Err(e) = dom::click_link(&export_name(id, "png"), &url) {
                        state.banner.set(Some(format!("PNG export failed: {e}")));
                    }
                }
                Err(_) => state.banner.set(Some("PNG export failed: the canvas cannot be read".into())),
            }
        }
    };
    let export_svg = move |_| {
        let r = figure_svg(&figure.get_untracked(), &style.get_untracked())
            .and_then(|svg| dom::download_text(&export_name(id, "svg"), "image/svg+xml", &svg));
        if let Err(e) = r {
            state.banner.set(Some(format!("SVG export failed: {e}")));
        }
    };
    let export_csv = move |_| {
        let csv = figure.with_untracked(|f| f.csv());
        if let Err(e) = dom::download_text(&export_name(id, "csv"), "text/csv", &csv) {
            state.banner.set(Some(format!("CSV export failed: {e}")));
        }
    };

    let has_data = move || figure.with(|f| f.has_data());
    let table_open = RwSignal::new(false);
    let table = move || {
        let t = figure.with(|f| f.table(24));
        let caption = figure.with(|f| format!("Data of the chart: {}", f.title));
        view! {
            <table>
                <caption class="sr-only">{caption}</caption>
                <thead><tr>{t.columns.iter().map(|c| view! { <th scope="col">{c.clone()}</th> }).collect_view()}</tr></thead>
                <tbody>
                    {t.rows.iter().map(|r| view! { <tr>{r.iter().map(|v| view! { <td>{v.clone()}</td> }).collect_view()}</tr> }).collect_view()}
                </tbody>
            </table>
            {(t.omitted_rows > 0).then(|| view! {
                <p class="hint">{format!("{} rows of dense curves are left out here; the CSV export has every point.", t.omitted_rows)}</p>
            })}
        }
    };

    view! {
        <figure class="chart" class:preview=preview class:empty=move || !has_data() data-testid=format!("chart-{}", id)>
            <div class="chart-bar">
                <figcaption>{move || figure.with(|f| f.title.clone())}</figcaption>
                <div class="chart-actions" role="group" aria-label="Export this chart">
                    <button type="button" class="small" on:click=export_png disabled=move || !has_data() title="Download the chart as PNG" data-testid=format!("png-{}", id)>"PNG"</button>
                    <button type="button" class="small" on:click=export_svg disabled=move || !has_data() title="Download the chart as SVG" data-testid=format!("svg-{}", id)>"SVG"</button>
                    <button type="button" class="small" on:click=export_csv disabled=move || !has_data() title="Download the plotted data as CSV" data-testid=format!("csv-{}", id)>"CSV"</button>
                </div>
            </div>
            <div class="canvas-wrap" node_ref=wrap>
                <canvas node_ref=canvas role="img" aria-label=move || figure.with(|f| f.description()) data-testid=format!("canvas-{}", id)
                    class:selectable=on_select.is_some()
                    on:mousedown=move |ev: web_sys::MouseEvent| {
                        if on_select.is_some() && ev.button() == 0 && frame.get_value().is_some() {
                            ev.prevent_default();
                            let x = ev.offset_x() as f64;
                            drag.set(Some((x, x)));
                        }
                    }
                    on:mousemove=move |ev: web_sys::MouseEvent| {
                        if let Some((a, _)) = drag.get_untracked() {
                            drag.set(Some((a, ev.offset_x() as f64)));
                        }
                    }
                    on:mouseup=move |ev: web_sys::MouseEvent| {
                        let (Some((a, _)), Some(f), Some(cb)) = (drag.get_untracked(), frame.get_value(), on_select) else { return };
                        drag.set(None);
                        let b = ev.offset_x() as f64;
                        // A click (under 6 px of travel) is no selection.
                        if (b - a).abs() >= 6.0 {
                            let (x0, x1) = (f.x_at(a.min(b)), f.x_at(a.max(b)));
                            if x1 > x0 {
                                cb.run((x0, x1));
                            }
                        }
                    }
                    on:mouseleave=move |_| drag.set(None)></canvas>
                {move || drag.get().filter(|(a, b)| (b - a).abs() >= 1.0).map(|(a, b)| {
                    let (l, r) = frame.get_value().map_or((a.min(b), a.max(b)), |f| (a.min(b).max(f.plot_px.0), a.max(b).min(f.plot_px.1)));
                    view! { <div class="drag-selection" data-testid=format!("selection-{}", id) style=format!("left:{l}px;width:{}px", (r - l).max(0.0))></div> }
                })}
            </div>
            // Values below the axis, in words too (the chart marks them with arrows).
            {move || figure.with(|f| crate::plots::cut_note(f)).map(|(_, note)| view! {
                <p class="hint cut-note" data-testid=format!("cut-{}", id)>{note}" (the data table and the CSV have every value)"</p>
            })}
            // The table is made while it is open only: closed, its rows would be rebuilt on
            // every edit for nobody (issue 27).
            {(!preview).then(|| view! {
                <details class="data-table" on:toggle=move |ev| table_open.set(event_target::<web_sys::Element>(&ev).has_attribute("open"))>
                    <summary>"Data table"</summary>
                    {move || (table_open.get() || state.paint_all.get()).then(table)}
                </details>
            })}
        </figure>
    }
}
