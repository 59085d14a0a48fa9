//! Messages between the app (main thread) and the worker, as JSON text. Every run carries the
//! version (edit id) it was asked for, so the app can drop replies that an edit has overtaken.

use crate::error::ChainError;
use crate::results::Results;
use crate::scenario::Scenario;
use serde::{Deserialize, Serialize};

/// App → worker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Request {
    /// Run the chain on `scenario`; `id` is the app's scenario version.
    Run { id: u64, scenario: Box<Scenario> },
    /// Test hook: make the worker fail the way a bug would (a panic), to exercise recovery.
    Crash,
}

/// Worker → app.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Reply {
    /// The worker has loaded and listens.
    Ready,
    /// The stage now running for request `id`, and the fraction of the chain done.
    Progress { id: u64, stage: String, fraction: f64 },
    /// Results of request `id`.
    Done { id: u64, results: Box<Results> },
    /// The chain refused or failed on request `id` (an invalid field, a numerical breakdown).
    Failed { id: u64, error: ChainError },
    /// The worker could not read a request.
    BadRequest { message: String },
    /// The worker hit a bug (a panic); it must be restarted.
    Panic { message: String },
}

impl Request {
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    pub fn from_json(text: &str) -> Result<Self, String> {
        serde_json::from_str(text).map_err(|e| e.to_string())
    }
}

impl Reply {
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| {
            format!(r#"{{"kind":"bad_request","message":"cannot serialise the reply: {}"}}"#, e.to_string().replace('"', "'"))
        })
    }

    pub fn from_json(text: &str) -> Result<Self, String> {
        serde_json::from_str(text).map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_round_trip() {
        let r = Request::Run { id: 7, scenario: Box::new(Scenario::default()) };
        assert_eq!(Request::from_json(&r.to_json()).unwrap(), r);
        let mut res = Results::new(Scenario::default());
        res.timing_ms.insert("total".into(), 1.5);
        for m in [
            Reply::Ready,
            Reply::Progress { id: 3, stage: "geometry".into(), fraction: 0.25 },
            Reply::Done { id: 3, results: Box::new(res) },
            Reply::Failed { id: 4, error: ChainError::stage("ground", "diverged") },
            Reply::Panic { message: "boom".into() },
        ] {
            assert_eq!(Reply::from_json(&m.to_json()).unwrap(), m);
        }
        assert!(Request::from_json("{").is_err());
    }
}
