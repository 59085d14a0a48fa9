//! The crossvib web app (Leptos, client-side rendered; built by Trunk, see `index.html`).

#[cfg(target_arch = "wasm32")]
fn main() {
    crossvib::web::start();
}

#[cfg(not(target_arch = "wasm32"))]
fn main() {}
