//! A recorded run replayed: its node table, every transition with its time, and the
//! blackboard's changes, read once; the tree's state and board at any time from them.

use std::collections::BTreeMap;
use std::path::Path;

use super::{DrawNode, next_state};
use crate::console::error::ConsoleError;
use crate::record::read::read;
use crate::record::trace::{TraceTransition, trace};
use crate::record::{BoardChange, Topic, board_changes};

/// What a recording says the tree did, ready to replay.
#[derive(Clone, Debug)]
pub struct Replay {
    /// The nodes, by id.
    pub nodes: Vec<DrawNode>,
    /// Every transition with its robot time (ns), in order.
    pub transitions: Vec<(u64, TraceTransition)>,
    /// The blackboard channel's messages, in order.
    pub board: Vec<BoardChange>,
    /// Robot time of the first tick, ns (the slider's 0).
    pub start_ns: u64,
    /// Robot time of the last message, ns.
    pub end_ns: u64,
}

/// The tree and its board at one time of a replay.
#[derive(Clone, Debug, PartialEq)]
pub struct Moment {
    /// A state letter per node ([`super`]).
    pub states: Vec<u8>,
    /// Key → (its value, s after the start it was written).
    pub board: BTreeMap<String, (serde_json::Value, f64)>,
}

impl Replay {
    /// Read the recording at `path`.
    pub fn open(path: &Path) -> Result<Replay, ConsoleError> {
        let name = path.display().to_string();
        let rec = read(path)?;
        let t = trace(&name, &rec)?;
        let times = rec.on(Topic::Transitions.name()).map(|m| m.log_time);
        let transitions: Vec<(u64, TraceTransition)> = times.zip(t.transitions).collect();
        let board = board_changes(&name, &rec)?;
        let start_ns = transitions
            .first()
            .map(|(t, _)| *t)
            .into_iter()
            .chain(board.first().map(|b| b.time_ns))
            .min()
            .unwrap_or(0);
        let nodes = t
            .nodes
            .into_iter()
            .map(|n| DrawNode {
                label: n.name.unwrap_or_else(|| n.type_name.clone()),
                type_name: n.type_name,
                parent: n.parent,
                children: n.children,
            })
            .collect();
        Ok(Replay {
            nodes,
            transitions,
            board,
            start_ns,
            end_ns: rec.last_time().max(start_ns),
        })
    }

    /// Its length, s.
    pub fn duration_s(&self) -> f64 {
        (self.end_ns - self.start_ns) as f64 * 1e-9
    }

    /// Robot time (ns) of `t_s` seconds after the start.
    fn at_ns(&self, t_s: f64) -> u64 {
        self.start_ns + (t_s.max(0.0) * 1e9).round() as u64
    }

    /// The tree and its board `t_s` seconds after the start (everything up to then).
    pub fn at(&self, t_s: f64) -> Moment {
        let until = self.at_ns(t_s);
        let mut states = vec![b'i'; self.nodes.len()];
        for (_, tr) in self.transitions.iter().take_while(|(t, _)| *t <= until) {
            if let Some(s) = states.get_mut(tr.node) {
                *s = next_state(*s, tr.from, tr.to);
            }
        }
        let mut board = BTreeMap::new();
        for change in self.board.iter().take_while(|c| c.time_ns <= until) {
            let at = (change.time_ns - self.start_ns) as f64 * 1e-9;
            for (k, v) in &change.changes {
                board.insert(k.clone(), (v.clone(), at));
            }
        }
        Moment { states, board }
    }

    /// Times (s after the start) of the transitions just before and just after `t_s`.
    pub fn neighbours(&self, t_s: f64) -> (Option<f64>, Option<f64>) {
        let at = self.at_ns(t_s);
        let s = |ns: u64| (ns - self.start_ns) as f64 * 1e-9;
        let before = self
            .transitions
            .iter()
            .rev()
            .map(|(t, _)| *t)
            .find(|t| *t < at)
            .map(s);
        let after = self
            .transitions
            .iter()
            .map(|(t, _)| *t)
            .find(|t| *t > at)
            .map(s);
        (before, after)
    }
}
