//! A built tree: a flat arena of nodes, ticked without allocation.
//!
//! Controls and decorators are a closed set, so they are a plain `Op` enum matched on the
//! tick path; only leaves are trait objects. Each control and decorator lives in its own
//! file under `control/` and `decorator/`; this module holds the shared machinery:
//! status transitions, failure origin tracking, halting and resetting.

mod control;
mod decorator;
mod leaf_tick;
mod node_id;

pub use node_id::NodeId;

use std::sync::Arc;
use std::time::Duration;

use serde::Serialize;

use crate::blackboard::{Blackboard, SlotId};
use crate::clock::{Clock, ManualClock};
use crate::leaf::Leaf;
use crate::manifest::NodeKind;
use crate::observer::{Observer, Transition};
use crate::operator::{AutoApprove, Operator};
use crate::status::{Failure, NodeStatus, Status};
use crate::value::Value;

/// The closed set of built-in node behaviours; `Leaf` delegates to a registered type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Op {
    Sequence,
    SequenceWithMemory,
    ReactiveSequence,
    Fallback,
    ReactiveFallback,
    Parallel { success: u32, failure: u32 },
    IfThenElse,
    WhileDoElse,
    Switch { key: SlotId, table: u32 },
    Inverter,
    ForceSuccess,
    ForceFailure,
    Retry(u32),
    Repeat { times: Times, index: Option<SlotId> },
    Timeout(Duration),
    Delay(Duration),
    RunOnce,
    KeepRunningUntilFailure,
    SubTree,
    Leaf { index: u32, kind: NodeKind },
}

/// How many times a Repeat runs its child.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Times {
    /// As written in the file (≥ 1).
    Fixed(u32),
    /// The integer in this slot when the Repeat starts (0 skips the child).
    Key(SlotId),
}

/// Per-node run-time state. `idx` and `count` mean what the node's op says they mean.
#[derive(Clone, Debug)]
pub(crate) struct Node {
    pub op: Op,
    pub status: NodeStatus,
    pub first: u32,
    pub len: u32,
    pub idx: u32,
    pub count: u32,
    pub since: Duration,
    /// May return Running (a leaf declared async, or a node with such a descendant).
    pub is_async: bool,
}

/// Static description of a node, for reports, graphs and observers.
#[derive(Clone, Debug, Serialize)]
pub struct NodeInfo {
    /// Full path from the root, e.g. `hip/Sequence/apply_strip#2/BimanualPlace`.
    pub path: String,
    /// Node type name.
    pub type_name: String,
    /// Role.
    pub kind: NodeKind,
    /// The name given with `Named(..)`, if any.
    pub name: Option<String>,
    /// Parent node.
    pub parent: Option<NodeId>,
    /// Children, in order.
    pub children: Vec<NodeId>,
    /// Name of the tree this node was written in.
    pub tree: String,
    /// Where in which file the node is written: `file:line:column`.
    pub location: String,
    /// Parameters shown in graphs (ports, counts, durations), in file order.
    pub params: Vec<(String, String)>,
}

/// A failure of the whole tree: where it started and why.
#[derive(Clone, Copy, Debug)]
pub struct TreeFailure<'a> {
    /// The node where the failure started.
    pub node: NodeId,
    /// Its path.
    pub path: &'a str,
    /// Its reason.
    pub reason: &'a Failure,
}

/// The pieces of a tree as the loader builds them.
pub(crate) struct Parts<W: ?Sized> {
    pub nodes: Vec<Node>,
    pub children: Vec<u32>,
    pub leaves: Vec<Box<dyn Leaf<W>>>,
    pub switch_cases: Vec<Vec<Value>>,
    pub info: Vec<NodeInfo>,
    pub bb: Blackboard,
}

/// A loaded, validated tree ready to tick against a world `W`.
pub struct Tree<W: ?Sized> {
    pub(crate) nodes: Vec<Node>,
    pub(crate) children: Vec<u32>,
    pub(crate) leaves: Vec<Box<dyn Leaf<W>>>,
    pub(crate) switch_cases: Vec<Vec<Value>>,
    pub(crate) info: Vec<NodeInfo>,
    pub(crate) bb: Blackboard,
    pub(crate) name: String,
    pub(crate) doc: String,
    clock: Arc<dyn Clock>,
    observers: Vec<Box<dyn Observer>>,
    pub(crate) operator: Arc<dyn Operator>,
    failure: Option<(u32, Failure)>,
    now: Duration,
}

impl<W: ?Sized> Tree<W> {
    pub(crate) fn from_parts(parts: Parts<W>, name: String, doc: String) -> Self {
        let Parts {
            nodes,
            children,
            leaves,
            switch_cases,
            info,
            bb,
        } = parts;
        Tree {
            nodes,
            children,
            leaves,
            switch_cases,
            info,
            bb,
            name,
            doc,
            clock: Arc::new(ManualClock::new()),
            observers: Vec::new(),
            operator: Arc::new(AutoApprove::default()),
            failure: None,
            now: Duration::ZERO,
        }
    }

    /// Use this clock for Timeout, Delay, Wait and transition times (default: a frozen manual clock).
    pub fn set_clock(&mut self, clock: Arc<dyn Clock>) {
        self.clock = clock;
    }

    /// Who answers the tree's questions (`Confirm`); by default nobody is asked and
    /// every question is approved, which `Confirm` logs.
    pub fn set_operator(&mut self, operator: Arc<dyn Operator>) {
        self.operator = operator;
    }

    /// The operator answering the tree's questions.
    pub fn operator(&self) -> &Arc<dyn Operator> {
        &self.operator
    }

    /// Add an observer of transitions and log lines.
    pub fn add_observer(&mut self, o: Box<dyn Observer>) {
        self.observers.push(o);
    }

    /// Name of the main tree.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The main tree's doc string.
    pub fn doc(&self) -> &str {
        &self.doc
    }

    /// Static information on every node, indexed by [`NodeId`].
    pub fn nodes(&self) -> &[NodeInfo] {
        &self.info
    }

    /// Current state of a node.
    pub fn node_status(&self, id: NodeId) -> NodeStatus {
        self.nodes[id.index()].status
    }

    /// State of the root.
    pub fn status(&self) -> NodeStatus {
        self.nodes[0].status
    }

    /// The blackboard.
    pub fn blackboard(&self) -> &Blackboard {
        &self.bb
    }

    /// The blackboard, writable (e.g. to set parameters before the first tick).
    pub fn blackboard_mut(&mut self) -> &mut Blackboard {
        &mut self.bb
    }

    /// Time of the last tick.
    pub fn now(&self) -> Duration {
        self.now
    }

    /// Where and why the last failure started; meaningful after the root returned Failure.
    pub fn failure(&self) -> Option<TreeFailure<'_>> {
        self.failure.as_ref().map(|(id, reason)| TreeFailure {
            node: NodeId(*id),
            path: &self.info[*id as usize].path,
            reason,
        })
    }

    /// Tick the root once, reading the clock once for the whole tick.
    pub fn tick(&mut self, world: &mut W) -> Status {
        self.now = self.clock.now();
        if self.nodes[0].status != NodeStatus::Running {
            self.failure = None;
        }
        let s = self.tick_node(0, world);
        if s != Status::Running {
            // The root has no parent to reset it; it is ready to run again from scratch.
            self.set_status(0, NodeStatus::Idle);
        }
        self.tick_ended();
        s
    }

    /// Halt everything that is running, depth-first.
    pub fn halt(&mut self, world: &mut W) {
        self.now = self.clock.now();
        self.halt_node(0, world);
        self.tick_ended();
    }

    fn tick_ended(&mut self) {
        for o in &mut self.observers {
            o.on_tick_end(self.now, &self.bb);
        }
    }

    #[inline]
    pub(crate) fn tick_node(&mut self, id: usize, w: &mut W) -> Status {
        let op = self.nodes[id].op;
        if let Op::Leaf { index, kind } = op {
            let s = self.tick_leaf(id, index as usize, kind, w);
            self.set_status(id, s.into());
            return s;
        }
        if self.nodes[id].status != NodeStatus::Running {
            self.set_status(id, NodeStatus::Running);
        }
        let s = match op {
            Op::Sequence => self.tick_sequence(id, w, false),
            Op::SequenceWithMemory => self.tick_sequence(id, w, true),
            Op::ReactiveSequence => self.tick_reactive(id, w, Status::Success),
            Op::Fallback => self.tick_fallback(id, w),
            Op::ReactiveFallback => self.tick_reactive(id, w, Status::Failure),
            Op::Parallel { success, failure } => self.tick_parallel(id, w, success, failure),
            Op::IfThenElse => self.tick_if_then_else(id, w),
            Op::WhileDoElse => self.tick_while_do_else(id, w),
            Op::Switch { key, table } => self.tick_switch(id, w, key, table),
            Op::Inverter | Op::ForceSuccess | Op::ForceFailure => self.tick_map_result(id, w, op),
            Op::Retry(n) => self.tick_retry(id, w, n),
            Op::Repeat { times, index } => self.tick_repeat(id, w, times, index),
            Op::Timeout(d) => self.tick_timeout(id, w, d),
            Op::Delay(d) => self.tick_delay(id, w, d),
            Op::RunOnce => self.tick_run_once(id, w),
            Op::KeepRunningUntilFailure => self.tick_keep_running(id, w),
            Op::SubTree => match self.tick_node(self.child(id, 0), w) {
                Status::Running => Status::Running,
                s => self.finish(id, w, s),
            },
            Op::Leaf { .. } => Status::Failure,
        };
        self.set_status(id, s.into());
        s
    }

    /// The `i`-th child of node `id`.
    #[inline]
    pub(crate) fn child(&self, id: usize, i: u32) -> usize {
        self.children[(self.nodes[id].first + i) as usize] as usize
    }

    #[inline]
    pub(crate) fn set_status(&mut self, id: usize, to: NodeStatus) {
        let from = self.nodes[id].status;
        if from == to {
            return;
        }
        self.nodes[id].status = to;
        if !self.observers.is_empty() {
            let info = &self.info[id];
            let t = Transition {
                time: self.now,
                node: NodeId(id as u32),
                path: &info.path,
                node_type: &info.type_name,
                from,
                to,
            };
            for o in &mut self.observers {
                o.on_transition(&t);
            }
        }
    }

    /// Record that a failure starts at `id` (not propagated from a child).
    pub(crate) fn fail_here(&mut self, id: usize, reason: Failure) -> Status {
        let path = &self.info[id].path;
        for o in &mut self.observers {
            o.on_failure(self.now, NodeId(id as u32), path, &reason);
        }
        self.failure = Some((id as u32, reason));
        Status::Failure
    }

    /// Stop node `id` if it is running (its running descendants first), then make it idle.
    pub(crate) fn halt_node(&mut self, id: usize, w: &mut W) {
        match self.nodes[id].status {
            NodeStatus::Idle => return,
            NodeStatus::Running => {
                if let Op::Leaf { index, .. } = self.nodes[id].op {
                    self.halt_leaf(id, index as usize, w);
                } else {
                    self.reset_children(id, w);
                }
            }
            NodeStatus::Success | NodeStatus::Failure => {}
        }
        self.reset_state(id);
        self.set_status(id, NodeStatus::Idle);
    }

    /// Halt running children and return finished ones to idle, in child order.
    pub(crate) fn reset_children(&mut self, id: usize, w: &mut W) {
        for i in 0..self.nodes[id].len {
            let c = self.child(id, i);
            self.halt_node(c, w);
        }
    }

    /// Halt every running child except `keep`.
    pub(crate) fn halt_running_except(&mut self, id: usize, keep: usize, w: &mut W) {
        for i in 0..self.nodes[id].len {
            let c = self.child(id, i);
            if c != keep && self.nodes[c].status == NodeStatus::Running {
                self.halt_node(c, w);
            }
        }
    }

    /// Forget a node's progress (not RunOnce's memory: that lasts for the tree's lifetime).
    fn reset_state(&mut self, id: usize) {
        let n = &mut self.nodes[id];
        match n.op {
            // SequenceWithMemory keeps its position across halts and failures by design.
            Op::SequenceWithMemory | Op::RunOnce => {}
            _ => {
                n.idx = 0;
                n.count = 0;
            }
        }
    }

    /// Finish a control or decorator: children back to idle, own progress forgotten.
    pub(crate) fn finish(&mut self, id: usize, w: &mut W, s: Status) -> Status {
        self.reset_children(id, w);
        self.reset_state(id);
        s
    }
}
