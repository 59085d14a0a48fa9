//! The Web Worker that runs the physics off the main thread (see `crossvib::web::worker_main`).

#[cfg(target_arch = "wasm32")]
fn main() {
    crossvib::web::worker_main::run();
}

#[cfg(not(target_arch = "wasm32"))]
fn main() {}
