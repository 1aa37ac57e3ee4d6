//! What a tree asks an operator, and what it is told.

use std::time::Duration;

use crate::tree::NodeId;

/// Names one question put to an [`super::Operator`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Ticket(pub u64);

/// A question a leaf puts to the operator.
#[derive(Clone, Debug, PartialEq)]
pub struct Question {
    /// The asking node.
    pub node: NodeId,
    /// Its path in the tree.
    pub path: String,
    /// What the operator is asked to approve, in plain words.
    pub message: String,
    /// Tree time it was asked.
    pub asked_at: Duration,
    /// How long (tree time) the leaf waits before failing.
    pub timeout: Duration,
}

/// The operator's answer to a question.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Answer {
    /// Not answered yet.
    Pending,
    /// Approved, by whom (a user name, or how it was approved without one).
    Approved {
        /// Who (or what) approved.
        by: String,
    },
    /// Refused, by whom and why.
    Refused {
        /// Who refused.
        by: String,
        /// Why, in their words.
        reason: String,
    },
}
