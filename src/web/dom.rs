//! Small wrappers over browser APIs (downloads, files, clipboard, the URL fragment). Every failure
//! comes back as a `Result` with a message; nothing here panics.

use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_futures::JsFuture;

fn js_err(e: JsValue) -> String {
    e.as_string()
        .or_else(|| js_sys::Reflect::get(&e, &"message".into()).ok().and_then(|m| m.as_string()))
        .unwrap_or_else(|| "unknown browser error".into())
}

pub fn window() -> Result<web_sys::Window, String> {
    web_sys::window().ok_or_else(|| "no window".to_string())
}

pub fn document() -> Result<web_sys::Document, String> {
    window()?.document().ok_or_else(|| "no document".to_string())
}

/// Offers `text` as a file download.
pub fn download_text(name: &str, mime: &str, text: &str) -> Result<(), String> {
    let parts = js_sys::Array::of1(&JsValue::from_str(text));
    let opts = web_sys::BlobPropertyBag::new();
    opts.set_type(mime);
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &opts).map_err(js_err)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(js_err)?;
    let r = click_link(name, &url);
    // Revoke later: revoking at once can cancel the download in some browsers.
    let revoke = wasm_bindgen::closure::Closure::once_into_js(move || {
        let _ = web_sys::Url::revoke_object_url(&url);
    });
    let _ = window()?.set_timeout_with_callback_and_timeout_and_arguments_0(revoke.unchecked_ref(), 10_000);
    r
}

/// Offers a `data:` or `blob:` URL as a file download.
pub fn click_link(name: &str, url: &str) -> Result<(), String> {
    let doc = document()?;
    let a: web_sys::HtmlAnchorElement = doc.create_element("a").map_err(js_err)?.dyn_into().map_err(|_| "not an anchor")?;
    a.set_href(url);
    a.set_download(name);
    a.set_attribute("style", "display:none").map_err(js_err)?;
    let body = doc.body().ok_or("no body")?;
    body.append_child(&a).map_err(js_err)?;
    a.click();
    a.remove();
    Ok(())
}

/// The text of an uploaded file.
pub async fn read_file(file: &web_sys::File) -> Result<String, String> {
    let text = JsFuture::from(file.text()).await.map_err(js_err)?;
    text.as_string().ok_or_else(|| "the file is not text".to_string())
}

/// The text at `url` (relative to the page), fetched; a failed request or an HTTP error status is
/// an `Err` naming it.
pub async fn fetch_text(url: &str) -> Result<String, String> {
    let response: web_sys::Response =
        JsFuture::from(window()?.fetch_with_str(url)).await.map_err(js_err)?.dyn_into().map_err(|_| "not a response")?;
    if !response.ok() {
        return Err(format!("{url}: HTTP {} {}", response.status(), response.status_text()));
    }
    let text = JsFuture::from(response.text().map_err(js_err)?).await.map_err(js_err)?;
    text.as_string().ok_or_else(|| format!("{url}: not text"))
}

/// Copies `text` to the clipboard.
pub async fn copy_text(text: &str) -> Result<(), String> {
    let clipboard = window()?.navigator().clipboard();
    JsFuture::from(clipboard.write_text(text)).await.map_err(js_err)?;
    Ok(())
}

/// The URL fragment without `#`.
pub fn hash() -> String {
    window().ok().and_then(|w| w.location().hash().ok()).unwrap_or_default().trim_start_matches('#').to_string()
}

/// Replaces the fragment without adding a history entry or scrolling; `None` removes it.
pub fn replace_hash(fragment: Option<&str>) -> Result<(), String> {
    let w = window()?;
    let history = w.history().map_err(js_err)?;
    let loc = w.location();
    let path = format!("{}{}", loc.pathname().map_err(js_err)?, loc.search().map_err(js_err)?);
    let url = match fragment {
        Some(f) => format!("{path}#{f}"),
        None => path,
    };
    history.replace_state_with_url(&JsValue::NULL, "", Some(&url)).map_err(js_err)
}

/// The page's address (for the share link).
pub fn href() -> String {
    window().ok().and_then(|w| w.location().href().ok()).unwrap_or_default()
}

/// Milliseconds since navigation.
pub fn now_ms() -> f64 {
    window().ok().and_then(|w| w.performance()).map(|p| p.now()).unwrap_or(0.0)
}

/// Device pixels per CSS pixel.
pub fn device_pixel_ratio() -> f64 {
    window().map(|w| w.device_pixel_ratio()).unwrap_or(1.0).clamp(1.0, 4.0)
}

/// The primary pointer is coarse (a finger): `matchMedia("(pointer: coarse)")`, asked each time
/// (a tablet may gain a mouse).
pub fn coarse_pointer() -> bool {
    let Ok(w) = window() else { return false };
    let call = || -> Option<bool> {
        let f: js_sys::Function = js_sys::Reflect::get(&w, &"matchMedia".into()).ok()?.dyn_into().ok()?;
        let list = f.call1(&w, &"(pointer: coarse)".into()).ok()?;
        js_sys::Reflect::get(&list, &"matches".into()).ok()?.as_bool()
    };
    call().unwrap_or(false)
}

pub fn log_error(msg: &str) {
    web_sys::console::error_1(&JsValue::from_str(msg));
}

/// Brings the element with this id into view and marks it (`data-flash`) for a moment; for links
/// inside the page, which cannot use `#id` (the fragment holds the scenario).
pub fn show_id(id: &str) {
    let Some(el) = document().ok().and_then(|d| d.get_element_by_id(id)) else { return };
    el.scroll_into_view();
    let _ = el.set_attribute("data-flash", "1");
    let clear = wasm_bindgen::closure::Closure::once_into_js(move || {
        let _ = el.remove_attribute("data-flash");
    });
    if let Ok(w) = window() {
        let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(clear.unchecked_ref(), 2500);
    }
}

/// Calls `f` once after `ms` milliseconds (nothing when there is no window).
pub fn after_ms(ms: f64, f: impl FnOnce() + 'static) {
    let cb = wasm_bindgen::closure::Closure::once_into_js(f);
    if let Ok(w) = window() {
        let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(cb.unchecked_ref(), ms.clamp(0.0, 60_000.0) as i32);
    }
}
