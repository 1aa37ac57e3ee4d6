//! One run, counted from its trace: how often each node was ticked, succeeded, failed and
//! was halted, the failure codes it returned, and what each Retry's later attempts did.
//! Tallies of runs of one tree add up.

use std::collections::BTreeMap;

use bt_core::NodeStatus;
use serde::Serialize;

use super::recovery::RecoveryKind;
use crate::record::trace::{Trace, TraceTransition};

/// How often a node did each thing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Counts {
    /// Times a tick started it (found it not running); a running node's later ticks
    /// change nothing and are not recorded.
    pub ticked: u64,
    /// Times it returned Success.
    pub succeeded: u64,
    /// Times it returned Failure.
    pub failed: u64,
    /// Times it was halted while running.
    pub halted: u64,
}

impl Counts {
    fn count(&mut self, t: &TraceTransition) {
        use NodeStatus::{Failure, Idle, Running, Success};
        if t.from != Running && t.to != Idle {
            self.ticked += 1;
        }
        match (t.from, t.to) {
            (_, Success) => self.succeeded += 1,
            (_, Failure) => self.failed += 1,
            (Running, Idle) => self.halted += 1,
            _ => {}
        }
    }

    /// Whether it was ever ticked.
    pub fn reached(&self) -> bool {
        self.ticked > 0
    }

    fn add(&mut self, o: &Counts) {
        self.ticked += o.ticked;
        self.succeeded += o.succeeded;
        self.failed += o.failed;
        self.halted += o.halted;
    }
}

/// What a Retry's attempts after its first did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Attempts {
    /// Second or later attempts started.
    pub started: u64,
    /// Second or later attempts that returned (Success or Failure).
    pub completed: u64,
    /// Second or later attempts that succeeded: the Retry recovered.
    pub recovered: u64,
    /// The most attempts one run of it took.
    pub most: u64,
}

impl Attempts {
    fn add(&mut self, o: &Attempts) {
        self.started += o.started;
        self.completed += o.completed;
        self.recovered += o.recovered;
        self.most = self.most.max(o.most);
    }
}

/// The counts of one or more runs of one tree, by node id.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tally {
    /// Per node.
    pub counts: Vec<Counts>,
    /// Per node: the failure codes it returned, with how often.
    pub codes: Vec<BTreeMap<String, u64>>,
    /// Per node: a Retry's later attempts (zero for every other node).
    pub attempts: Vec<Attempts>,
}

impl Tally {
    /// Count one run.
    pub fn of(trace: &Trace) -> Tally {
        let n = trace.nodes.len();
        let mut tally = Tally {
            counts: vec![Counts::default(); n],
            codes: vec![BTreeMap::new(); n],
            attempts: vec![Attempts::default(); n],
        };
        let retry: Vec<bool> = trace
            .nodes
            .iter()
            .map(|node| RecoveryKind::of(&node.type_name) == Some(RecoveryKind::Retry))
            .collect();
        // The attempt each Retry is on, since it last started.
        let mut attempt = vec![0u64; n];
        for t in &trace.transitions {
            tally.counts[t.node].count(t);
            let started = t.from != NodeStatus::Running && t.to != NodeStatus::Idle;
            if retry[t.node] && started {
                attempt[t.node] = 0;
            }
            let Some(p) = trace.nodes[t.node].parent.filter(|&p| retry[p]) else {
                continue;
            };
            let a = &mut tally.attempts[p];
            if started {
                attempt[p] += 1;
                a.most = a.most.max(attempt[p]);
                if attempt[p] >= 2 {
                    a.started += 1;
                }
            }
            if attempt[p] >= 2 && matches!(t.to, NodeStatus::Success | NodeStatus::Failure) {
                a.completed += 1;
                if t.to == NodeStatus::Success {
                    a.recovered += 1;
                }
            }
        }
        for (node, code) in &trace.failures {
            *tally.codes[*node].entry(code.clone()).or_insert(0) += 1;
        }
        tally
    }

    /// Add another run of the same tree (the same node table).
    pub fn add(&mut self, o: &Tally) {
        for (a, b) in self.counts.iter_mut().zip(&o.counts) {
            a.add(b);
        }
        for (a, b) in self.codes.iter_mut().zip(&o.codes) {
            for (code, n) in b {
                *a.entry(code.clone()).or_insert(0) += n;
            }
        }
        for (a, b) in self.attempts.iter_mut().zip(&o.attempts) {
            a.add(b);
        }
    }
}

#[cfg(test)]
mod tests {
    use bt_core::NodeKind;
    use bt_core::NodeStatus::{Failure, Idle, Running, Success};

    use super::*;
    use crate::record::trace::TraceNode;

    /// Retry(3, Sequence([a])): a tree to replay transitions on.
    fn retry() -> Trace {
        let node = |path: &str, ty: &str, kind, parent, children: Vec<usize>| TraceNode {
            path: path.into(),
            type_name: ty.into(),
            kind,
            name: None,
            location: "t.ron:1:1".into(),
            parent,
            children,
        };
        Trace {
            tree: "t".into(),
            files: Vec::new(),
            nodes: vec![
                node("t/Retry", "Retry", NodeKind::Decorator, None, vec![1]),
                node(
                    "t/Retry/Sequence",
                    "Sequence",
                    NodeKind::Control,
                    Some(0),
                    vec![2],
                ),
                node("t/Retry/Sequence/a", "A", NodeKind::Action, Some(1), vec![]),
            ],
            transitions: Vec::new(),
            failures: Vec::new(),
        }
    }

    fn replay(steps: &[(usize, bt_core::NodeStatus, bt_core::NodeStatus)]) -> Tally {
        let mut t = retry();
        t.transitions = steps
            .iter()
            .map(|&(node, from, to)| TraceTransition { node, from, to })
            .collect();
        Tally::of(&t)
    }

    #[test]
    fn a_second_attempt_that_ends_is_a_recovery_and_one_that_is_halted_is_not() {
        // Attempt 1 fails at once; attempt 2 runs over ticks and succeeds.
        let recovered = replay(&[
            (0, Idle, Running),
            (1, Idle, Running),
            (2, Idle, Failure),
            (1, Running, Failure),
            (1, Failure, Idle),
            (2, Failure, Idle),
            (1, Idle, Running),
            (2, Idle, Running),
            (2, Running, Success),
            (1, Running, Success),
            (0, Running, Success),
        ]);
        let a = recovered.attempts[0];
        assert_eq!((a.started, a.completed, a.recovered, a.most), (1, 1, 1, 2));
        assert_eq!(
            recovered.counts[2],
            Counts {
                ticked: 2,
                succeeded: 1,
                failed: 1,
                halted: 0
            }
        );
        // The same second attempt, halted while it ran: started, never completed.
        let halted = replay(&[
            (0, Idle, Running),
            (1, Idle, Running),
            (2, Idle, Failure),
            (1, Running, Failure),
            (1, Failure, Idle),
            (2, Failure, Idle),
            (1, Idle, Running),
            (2, Idle, Running),
            (2, Running, Idle),
            (1, Running, Idle),
            (0, Running, Idle),
        ]);
        let a = halted.attempts[0];
        assert_eq!((a.started, a.completed, a.recovered), (1, 0, 0));
        assert_eq!(halted.counts[2].halted, 1);
        // A first attempt in each of two runs of the Retry is no recovery.
        let twice = replay(&[
            (0, Idle, Running),
            (1, Idle, Running),
            (1, Running, Success),
            (0, Running, Success),
            (1, Success, Idle),
            (0, Success, Idle),
            (0, Idle, Running),
            (1, Idle, Running),
            (1, Running, Success),
            (0, Running, Success),
        ]);
        assert_eq!(
            twice.attempts[0],
            Attempts {
                most: 1,
                ..Attempts::default()
            }
        );
        assert_eq!(twice.counts[0].ticked, 2);
        let mut sum = recovered.clone();
        sum.add(&twice);
        assert_eq!(sum.counts[0].ticked, 3);
        assert_eq!(sum.attempts[0].recovered, 1);
        assert_eq!(sum.attempts[0].most, 2);
    }
}
