//! Studies over many runs of the chain, each run through a cached [`Chain`](crate::chain::Chain) so
//! that the stages a run does not change come from the cache:
//!
//! * [`sweep`]: one field over a list of values (the app's parameter study, `crossvib sweep`);
//! * [`uncertainty`]: several fields drawn from distributions ([`sampling`]: a seeded generator and
//!   Latin-hypercube designs), percentile bands of the results and a ranking of the inputs
//!   ([`sensitivity`]: Sobol indices by Saltelli's scheme, or Morris μ*) — `crossvib uncertainty`
//!   and the app's uncertainty panel; [`link`]: such a study in a share link;
//! * [`mitigate`]: track, crossing and vehicle measures against a baseline: insertion loss, metrics
//!   and verdicts before and after, a ranking (`crossvib mitigate`); [`mitigation_link`]: the app's
//!   chosen measures in a share link.
//! * [`map`]: `crossvib map`'s output (a plan-view grid of receivers beside the single run).

pub mod link;
pub mod map;
pub mod mitigate;
pub mod mitigation_link;
pub mod sampling;
pub mod sensitivity;
pub mod sweep;
pub mod uncertainty;

pub use sweep::*;
