//! Which nodes recover from a failure, and their recovery branches: a Fallback's (or a
//! ReactiveFallback's) children after the first, each run only when those before it
//! failed; a Retry's attempts after the first. A branch is covered when a run took it to
//! its end (it returned Success or Failure), not when it was merely started.

use serde::Serialize;

/// How a node recovers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RecoveryKind {
    /// Tries its next child when one fails.
    Fallback,
    /// Runs its child again when it fails.
    Retry,
}

impl RecoveryKind {
    /// How a node of type `type_name` recovers, if it does.
    pub fn of(type_name: &str) -> Option<RecoveryKind> {
        match type_name {
            "Fallback" | "ReactiveFallback" => Some(RecoveryKind::Fallback),
            "Retry" => Some(RecoveryKind::Retry),
            _ => None,
        }
    }
}

/// One recovery branch and what the runs did with it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Branch {
    /// What it is, in words: `child 2 (SafeAbort)`, `attempts after the first`.
    pub what: String,
    /// The node it runs (the Fallback's child, the Retry's child).
    pub node: usize,
    /// Times it started.
    pub started: u64,
    /// Times it ran to its end.
    pub completed: u64,
    /// Times it ended in Success: the recovery worked.
    pub succeeded: u64,
}

impl Branch {
    /// Whether a run took it to its end.
    pub fn covered(&self) -> bool {
        self.completed > 0
    }
}

/// A node as a designer reads it: its `Named` label and type, or its type.
pub fn label(name: Option<&str>, type_name: &str) -> String {
    match name {
        Some(name) if name != type_name => format!("{name} ({type_name})"),
        _ => type_name.to_string(),
    }
}
