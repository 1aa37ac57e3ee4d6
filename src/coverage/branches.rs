//! Each recovery node's branches, with what a tally of runs did with them.

use super::recovery::{Branch, RecoveryKind, label};
use super::tally::Tally;
use crate::record::trace::TraceNode;

/// The recovery branches of node `id`, of kind `kind`.
pub fn branches(kind: RecoveryKind, id: usize, nodes: &[TraceNode], tally: &Tally) -> Vec<Branch> {
    let children = &nodes[id].children;
    match kind {
        RecoveryKind::Fallback => children
            .iter()
            .enumerate()
            .skip(1)
            .map(|(i, &c)| {
                let n = &tally.counts[c];
                Branch {
                    what: format!(
                        "child {}, {}",
                        i + 1,
                        label(nodes[c].name.as_deref(), &nodes[c].type_name)
                    ),
                    node: c,
                    started: n.ticked,
                    completed: n.succeeded + n.failed,
                    succeeded: n.succeeded,
                }
            })
            .collect(),
        RecoveryKind::Retry => children
            .first()
            .map(|&c| {
                let a = &tally.attempts[id];
                Branch {
                    what: "attempts after the first".into(),
                    node: c,
                    started: a.started,
                    completed: a.completed,
                    succeeded: a.recovered,
                }
            })
            .into_iter()
            .collect(),
    }
}
