//! Observers receive every status transition and every log line of a tree.

use std::io::Write;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use crate::blackboard::Blackboard;
use crate::status::{Failure, NodeStatus};
use crate::tree::NodeId;
use crate::value::Value;

/// One node changing state.
#[derive(Clone, Copy, Debug)]
pub struct Transition<'a> {
    /// Tree time of the tick in which it happened.
    pub time: Duration,
    /// Node id (index in [`crate::Tree::nodes`]).
    pub node: NodeId,
    /// Full path of the node, e.g. `hip/Sequence/remove_dressing/GraspTape`.
    pub path: &'a str,
    /// Node type name, e.g. `Sequence` or `GraspTape`.
    pub node_type: &'a str,
    /// State before.
    pub from: NodeStatus,
    /// State after.
    pub to: NodeStatus,
}

/// Receives what happens in a tree while it is ticked.
pub trait Observer: Send {
    /// A node changed state.
    fn on_transition(&mut self, t: &Transition<'_>);
    /// A node logged a message.
    fn on_log(&mut self, _time: Duration, _node: NodeId, _path: &str, _message: &str) {}
    /// A failure started at a node (a leaf that failed, or a decorator that gave up): its
    /// reason, which the tree keeps only for the last failure.
    fn on_failure(&mut self, _time: Duration, _node: NodeId, _path: &str, _reason: &Failure) {}
    /// A leaf estimated a quantity of its world (`quantity` names what, with its unit in
    /// the name, e.g. `erl_mm`): what it concluded from its sensors, which whoever knows
    /// the world better (a simulator) can compare with the truth.
    fn on_estimate(
        &mut self,
        _time: Duration,
        _node: NodeId,
        _path: &str,
        _quantity: &str,
        _value: &Value,
    ) {
    }
    /// A tick (or a halt) of the root ended at tree time `time`, leaving the blackboard
    /// as `board` holds it: a recorder compares it with what it last saw.
    fn on_tick_end(&mut self, _time: Duration, _board: &Blackboard) {}
}

/// Prints transitions and log lines, one per line, to a writer (stderr by default).
pub struct ConsoleObserver {
    out: Box<dyn Write + Send>,
    leaves_only: bool,
    is_leaf: Vec<bool>,
}

impl ConsoleObserver {
    /// Print to standard error.
    pub fn stderr() -> Self {
        Self::new(Box::new(std::io::stderr()))
    }
    /// Print to any writer.
    pub fn new(out: Box<dyn Write + Send>) -> Self {
        ConsoleObserver {
            out,
            leaves_only: false,
            is_leaf: Vec::new(),
        }
    }
    /// Only print transitions of leaves (actions and conditions): `is_leaf[node id]`.
    pub fn leaves_only(mut self, is_leaf: Vec<bool>) -> Self {
        self.leaves_only = true;
        self.is_leaf = is_leaf;
        self
    }
}

impl Observer for ConsoleObserver {
    fn on_transition(&mut self, t: &Transition<'_>) {
        if self.leaves_only && !self.is_leaf.get(t.node.index()).copied().unwrap_or(false) {
            return;
        }
        // A console that went away must not stop the robot: write errors are ignored.
        let _ = writeln!(
            self.out,
            "{:>10.3}s  {:<7} -> {:<7}  {}",
            t.time.as_secs_f64(),
            t.from,
            t.to,
            t.path
        );
    }
    fn on_log(&mut self, time: Duration, _node: NodeId, path: &str, message: &str) {
        let _ = writeln!(
            self.out,
            "{:>10.3}s  log: {message}  ({path})",
            time.as_secs_f64()
        );
    }
}

/// A transition with owned strings, as kept by [`TransitionLog`].
#[derive(Clone, Debug, PartialEq)]
pub struct OwnedTransition {
    /// Tree time.
    pub time: Duration,
    /// Node id.
    pub node: NodeId,
    /// Node path.
    pub path: String,
    /// State before.
    pub from: NodeStatus,
    /// State after.
    pub to: NodeStatus,
}

/// Keeps every transition and log line in memory; clones share the same log.
#[derive(Clone, Default)]
pub struct TransitionLog {
    inner: Arc<Mutex<LogData>>,
}

#[derive(Default)]
struct LogData {
    transitions: Vec<OwnedTransition>,
    logs: Vec<(Duration, String, String)>,
}

impl TransitionLog {
    /// An empty log.
    pub fn new() -> Self {
        Self::default()
    }
    /// Transitions so far.
    pub fn transitions(&self) -> Vec<OwnedTransition> {
        self.inner
            .lock()
            .map(|d| d.transitions.clone())
            .unwrap_or_default()
    }
    /// Log lines so far: (time, node path, message).
    pub fn logs(&self) -> Vec<(Duration, String, String)> {
        self.inner
            .lock()
            .map(|d| d.logs.clone())
            .unwrap_or_default()
    }
}

impl Observer for TransitionLog {
    fn on_transition(&mut self, t: &Transition<'_>) {
        if let Ok(mut d) = self.inner.lock() {
            d.transitions.push(OwnedTransition {
                time: t.time,
                node: t.node,
                path: t.path.to_string(),
                from: t.from,
                to: t.to,
            });
        }
    }
    fn on_log(&mut self, time: Duration, _node: NodeId, path: &str, message: &str) {
        if let Ok(mut d) = self.inner.lock() {
            d.logs.push((time, path.to_string(), message.to_string()));
        }
    }
}
