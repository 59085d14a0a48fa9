//! Errors that reach users: a bad field (with its path and the reason) or a stage that could not
//! produce a trustworthy answer.

use serde::{Deserialize, Serialize};
use std::fmt;

/// One problem with one input field, e.g. `soil[1].shear_wave_speed: must be positive`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct FieldError {
    /// Path of the field in the scenario, in `a.b[2].c` form.
    pub path: String,
    /// Why the value is not accepted, in words a user can act on.
    pub reason: String,
}

impl FieldError {
    pub fn new(path: impl Into<String>, reason: impl Into<String>) -> Self {
        Self { path: path.into(), reason: reason.into() }
    }
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path, self.reason)
    }
}

/// Why the chain did not produce results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ChainError {
    /// The scenario failed validation; every problem is listed.
    Invalid(Vec<FieldError>),
    /// A stage failed on a valid scenario (a numerical breakdown, never a panic).
    Stage { stage: String, message: String },
}

impl fmt::Display for ChainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ChainError::Invalid(errors) => {
                for (i, e) in errors.iter().enumerate() {
                    if i > 0 {
                        writeln!(f)?;
                    }
                    write!(f, "{e}")?;
                }
                Ok(())
            }
            ChainError::Stage { stage, message } => write!(f, "stage {stage}: {message}"),
        }
    }
}

impl std::error::Error for ChainError {}

/// A JSON parser's message without its position ("at line 1 column 3235"), which means nothing
/// to a user of a link or a form.
pub fn without_position(message: &str) -> String {
    if let Some(i) = message.rfind(" at line ") {
        let rest = &message[i + " at line ".len()..];
        let mut words = rest.split(' ');
        if let (Some(l), Some("column"), Some(c), None) = (words.next(), words.next(), words.next(), words.next()) {
            if l.parse::<u64>().is_ok() && c.parse::<u64>().is_ok() {
                return message[..i].to_string();
            }
        }
    }
    message.to_string()
}

impl ChainError {
    pub fn stage(stage: &str, message: impl Into<String>) -> Self {
        ChainError::Stage { stage: stage.to_string(), message: message.into() }
    }
}

/// A number as a person reads it: plain for ordinary sizes, with an exponent beyond (1e300, not 301 digits).
pub fn num(v: f64) -> String {
    if v == 0.0 || (1e-3..1e7).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Collects field errors while a validator walks the scenario.
#[derive(Debug, Default)]
pub struct Issues {
    pub errors: Vec<FieldError>,
}

impl Issues {
    pub fn push(&mut self, path: impl Into<String>, reason: impl Into<String>) {
        self.errors.push(FieldError::new(path, reason));
    }

    /// A finite value > 0.
    pub fn positive(&mut self, path: &str, value: f64) {
        if !value.is_finite() {
            self.push(path, "must be a finite number");
        } else if value <= 0.0 {
            self.push(path, format!("must be positive (got {value})"));
        }
    }

    /// A finite value ≥ 0.
    pub fn non_negative(&mut self, path: &str, value: f64) {
        if !value.is_finite() {
            self.push(path, "must be a finite number");
        } else if value < 0.0 {
            self.push(path, format!("must not be negative (got {value})"));
        }
    }

    /// Any finite value.
    pub fn finite(&mut self, path: &str, value: f64) {
        if !value.is_finite() {
            self.push(path, "must be a finite number");
        }
    }

    /// A finite value in [lo, hi]; `unit` is appended to the message.
    pub fn within(&mut self, path: &str, value: f64, lo: f64, hi: f64, unit: &str) {
        if !value.is_finite() {
            self.push(path, "must be a finite number");
        } else if value < lo || value > hi {
            self.push(path, format!("must be between {} and {}{unit} (got {}{unit})", num(lo), num(hi), num(value)));
        }
    }
}

#[cfg(test)]
mod position_tests {
    #[test]
    fn json_positions_are_left_out() {
        assert_eq!(super::without_position("unknown field `x`, expected `a` at line 1 column 3235"), "unknown field `x`, expected `a`");
        assert_eq!(super::without_position("EOF while parsing"), "EOF while parsing");
        assert_eq!(super::without_position("a at line one column 2"), "a at line one column 2");
    }
}
