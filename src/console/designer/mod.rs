//! The designer view: the tree drawn with each node coloured by its status, live during
//! a run and from any recording at any time (replay), with the blackboard's values.
//!
//! A node's state is one letter, the same live and in a replay: `i` never ran, `R`
//! running, `S` succeeded, `F` failed (this tick), `s` / `f` idle after succeeding or
//! failing, `h` halted while running.

pub mod draw;
pub mod replay;

use bt_core::NodeStatus;

/// A node as the drawing needs it.
#[derive(Clone, Debug)]
pub struct DrawNode {
    /// Its `Named` label, else its type.
    pub label: String,
    /// Its type, e.g. `Sequence`, `BimanualPlace`.
    pub type_name: String,
    /// Its parent's id.
    pub parent: Option<usize>,
    /// Its children's ids, in order.
    pub children: Vec<usize>,
}

/// The state letter after a transition from `prev` (a state letter) to `to`.
pub fn next_state(prev: u8, from: NodeStatus, to: NodeStatus) -> u8 {
    match to {
        NodeStatus::Running => b'R',
        NodeStatus::Success => b'S',
        NodeStatus::Failure => b'F',
        NodeStatus::Idle => match (from, prev) {
            (NodeStatus::Running, _) => b'h',
            (NodeStatus::Success, _) => b's',
            (NodeStatus::Failure, _) => b'f',
            (NodeStatus::Idle, p) => p,
        },
    }
}

/// A state letter in words.
pub fn state_words(c: u8) -> &'static str {
    match c {
        b'R' => "running",
        b'S' => "succeeded",
        b'F' => "failed",
        b's' => "succeeded earlier",
        b'f' => "failed earlier",
        b'h' => "halted",
        _ => "not run",
    }
}
