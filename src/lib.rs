//! # crossvib
//!
//! Ground-borne vibration from a train passing a railway crossing, predicted with the hybrid model of
//! the seed paper ("Prediction of ground-borne vibration generated at railway crossings using a hybrid
//! model"): a non-linear time-domain wheel–crossing interaction gives contact forces, eq. (1)–(3) turn
//! them into an *equivalent roughness*, and a linear wavenumber–frequency track–ground model turns that
//! roughness (and the moving axle loads) into the vertical ground velocity at a receiver.
//!
//! The chain, top to bottom (see `DESIGN.md`): [`scenario`] → [`geometry`] → [`dynamics`] (stage 1) →
//! [`roughness`] (stage 2, eq. 1–3) → [`ground`] (stage 3) → [`results::Results`]. [`chain`] runs the
//! stages in order and caches each stage's output (natively it computes stage 3's transfer
//! functions, which need nothing of stages 0–2, on a second thread beside them); a later stage's product that an earlier one needs
//! (the ground model's rail receptance for stage 2) is handed down by the chain through the neutral
//! [`receptance`] types, so no stage imports a later one (`tests/arrows.rs` enforces the order
//! scenario → geometry → dynamics → roughness → ground → building → assessment → results → chain →
//! study). [`building`] is a pure step after the ground and before the assessment: with a
//! `receiver.building` it turns the free-field receiver history into the floor's (E DIN 45672-3
//! tables, FTA, or a physical model), and the assessment then reads the floor (indoors) with the free
//! field's beside it. Track measures (`track.measures`) are parameters of both track models (stage
//! 1's moving track, stage 3's track on the ground); [`study::mitigate`] compares them with a
//! baseline (insertion loss, verdicts before and after), rerunning stage 3 only on the baseline's
//! equivalent roughness in its fast mode.
//! Every stage shares three neutral numerical helpers: [`linalg::Matrix2`], the one 2×2 complex
//! matrix (receptances over the two contacts, the soil's stiffness blocks), [`interp`], the one
//! table lookup and interpolation (each caller chooses hold, refuse or extrapolate outside its
//! table), and [`roots`], the one bisection and the one Newton iteration. [`ground::map`] evaluates a
//! grid of receivers (both sides of the track, level against distance) from one
//! wavenumber–frequency solution, through the same stage-3 functions as the single receiver; a
//! metric on the map is the assessment's ([`assessment::map`], handed to the map as a
//! [`ground::map::PointMetric`]), as are the distance curves' FTA base curves; with a building by
//! the physical method the map gives each point its own footprint average
//! ([`ground::map_footprint`]), which the metric passes on to the building. [`assessment`] turns
//! the receiver time history into the standards' metrics and verdicts. The scenario's scalar bounds
//! are one table ([`scenario::bounds`]) that validation and the app's fields share. [`study`] runs many scenarios through cached
//! chains (parameter sweeps; uncertainty studies with percentiles and Sobol/Morris rankings) and
//! only reads [`results::Results`]. [`web`] is the app: it draws what the chain and the studies
//! return and never computes physics itself (its uncertainty panel draws a study's samples with
//! [`study::uncertainty`] on the main thread and runs them on a pool of Web Workers); [`plots`] and
//! [`format`] (numbers as text) serve it, the exports and the report.
//!
//! The evidence is not part of the library: the checks behind the validation report are the
//! workspace crate `crossvib-validation` (`crates/validation/`), which uses only this crate's public
//! API, and the command line (`crossvib`, with `crossvib report`) is the crate `crossvib-cli`
//! (`crates/cli/`). Neither is linked into the app.
//!
//! ## Conventions (everything in the crate keeps to these)
//!
//! * **Units.** SI inside: m, s, kg, N, Pa, rad. Conversions (km/h, mm, dB) happen only at the edges:
//!   the web UI, CLI flags and exports.
//! * **Axes.** x along the track (the direction of travel in the facing move), y across it, z vertical.
//!   Wheel drop, rail deflection and contact penetration are **positive downwards**; so are ground
//!   displacements in the layered-halfspace model (Kausel's convention).
//! * **Rails.** Rail 1 is the crossing rail (wing rail and nose); rail 2 is the plain rail opposite.
//! * **Time dependence** e^{+iωt}; hysteretic damping is a complex modulus G(1 + iη).
//! * **Spatial transform** f̃(β) = ∫ f(x) e^{−iβx} dx, inverse f(x) = (1/2π) ∫ f̃(β) e^{+iβx} dβ.
//! * **Temporal transform and FFT scaling.** A sampled signal x_n = x(nΔt) has the continuous-transform
//!   estimate X(f_k) = Δt · Σ_n x_n e^{−2πi kn/N} (the forward FFT times Δt), so X is in
//!   [unit·s]; the inverse is x_n = (1/(NΔt)) Σ_k X_k e^{+2πi kn/N}. Parseval then reads
//!   Σ x_n² Δt = Σ |X_k|² Δf with Δf = 1/(NΔt). See [`signal::fft`].
//! * **Complex values in JSON** are `[re, im]` pairs.
//! * **Levels.** Velocity in dB re 1e-9 m/s by default (5e-8 m/s and VdB re 1 µin/s selectable),
//!   roughness in dB re 1 µm, force in dB re 1 N. Band levels are equivalent levels over a stated
//!   averaging time T: L = 10 log10(E_band / (T · ref²)) with E_band = 2 ∫_band |X(f)|² df.
//!   Every level in the results names its reference.
//! * **Bands.** One-third-octave bands per IEC 61260-1, base 10: exact mid-band 10^(n/10) Hz, edges
//!   ×10^(∓1/20), nominal labels. See [`signal::bands`].
//! * **Errors.** Nothing reachable from user input panics: stages return an error naming the field and
//!   the reason.

// `!(x > 0.0)` rejects NaN in the same test as non-positive values; that is the intent wherever it
// appears, so the lint that asks for `partial_cmp` there is off.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod assessment;
pub mod building;
pub mod chain;
pub mod dynamics;
pub mod error;
pub mod format;
pub mod geometry;
pub mod ground;
pub mod interp;
pub mod linalg;
pub mod parallel;
pub mod plots;
pub mod receptance;
pub mod results;
pub mod roots;
pub mod roughness;
pub mod scenario;
pub mod signal;
pub mod study;
pub mod web;

/// Standard gravity [m/s²], used for static wheel loads.
pub const GRAVITY: f64 = 9.81;
