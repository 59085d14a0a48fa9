//! The web app (Leptos, client-side rendered, built by Trunk) and the glue of its Web Worker.
//!
//! The UI lives in the wasm32-only submodules; [`fields`], [`io`], [`protocol`], [`docs`], [`math`], [`estimate`],
//! [`explain`], [`speed_trend`], [`thin`], [`uncertainty_form`], [`verdicts`] and [`words`] are
//! plain Rust and compile natively too, so that they are tested with `cargo test`. The UI never
//! computes physics: it edits a [`Scenario`](crate::scenario::Scenario), sends it to the worker,
//! and draws the [`Results`](crate::results::Results) it gets back with [`crate::plots`].

pub mod building_fields;
pub mod docs;
pub mod estimate;
pub mod explain;
pub mod fields;
pub mod io;
pub mod math;
pub mod protocol;
pub mod source_fields;
pub mod speed_trend;
pub mod thin;
pub mod uncertainty_form;
pub mod verdicts;
pub mod words;

#[cfg(target_arch = "wasm32")]
mod app;
#[cfg(target_arch = "wasm32")]
mod assessment_view;
#[cfg(target_arch = "wasm32")]
mod building_view;
#[cfg(target_arch = "wasm32")]
mod chart;
#[cfg(target_arch = "wasm32")]
mod dom;
#[cfg(target_arch = "wasm32")]
mod editors;
#[cfg(target_arch = "wasm32")]
mod map_view;
#[cfg(target_arch = "wasm32")]
mod mitigation_view;
#[cfg(target_arch = "wasm32")]
mod plain_line_view;
#[cfg(target_arch = "wasm32")]
mod results_view;
#[cfg(target_arch = "wasm32")]
mod source_view;
#[cfg(target_arch = "wasm32")]
mod state;
#[cfg(target_arch = "wasm32")]
mod study_view;
#[cfg(target_arch = "wasm32")]
mod uncertainty_view;
#[cfg(target_arch = "wasm32")]
mod validation_view;
#[cfg(target_arch = "wasm32")]
mod verdict_view;
#[cfg(target_arch = "wasm32")]
mod worker_client;
#[cfg(target_arch = "wasm32")]
pub mod worker_main;
#[cfg(target_arch = "wasm32")]
mod worker_pool;

#[cfg(target_arch = "wasm32")]
pub use app::start;
