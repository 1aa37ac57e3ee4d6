//! The coverage of a set of runs, per tree: what every node did, which children each
//! control reached, whether each recovery branch ran to its end, which failure codes
//! each leaf returned against those it declares, and the figures that sum it up.

use std::collections::BTreeMap;

use bt_core::{NodeKind, NodeManifest};
use serde::Serialize;

use super::places::{Place, least_covered};
use super::recovery::{Branch, RecoveryKind, branches};
use super::tally::{Counts, Tally};
use crate::record::kind_name;
use crate::record::trace::Trace;

/// The coverage of a set of recordings: one entry per tree they ran.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Coverage {
    /// Each tree, in the order its first recording was given.
    pub trees: Vec<TreeCoverage>,
}

/// One of a tree's files, as the recordings hold it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct TreeFile {
    /// Its path as given to the run.
    pub path: String,
    /// Its recorded hash (`fnv1a64:…`).
    pub hash: String,
}

/// The coverage of one tree (one tree of one set of file versions) by its recordings.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TreeCoverage {
    /// The tree's name.
    pub tree: String,
    /// The file its root is written in.
    pub file: String,
    /// The tree file and its includes.
    pub files: Vec<TreeFile>,
    /// The recordings of it, in the order given.
    pub recordings: Vec<String>,
    /// The figures.
    pub summary: Summary,
    /// Every node, by id (the recordings' node ids).
    pub nodes: Vec<NodeCoverage>,
    /// The places that most want a test, most first.
    pub least_covered: Vec<Place>,
}

/// The figures of a tree's coverage.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Nodes in the tree.
    pub nodes: usize,
    /// Nodes ticked at least once.
    pub nodes_reached: usize,
    /// `nodes_reached` in percent of `nodes`.
    pub nodes_percent: f64,
    /// Recovery branches (a Fallback's later children, a Retry's later attempts).
    pub recovery_branches: usize,
    /// Recovery branches that ran to their end.
    pub recovery_completed: usize,
    /// `recovery_completed` in percent of `recovery_branches` (`null` without any).
    pub recovery_percent: Option<f64>,
    /// (leaf, code) pairs the leaves' manifests declare.
    pub failure_codes_declared: usize,
    /// Of those, the pairs seen in a run.
    pub failure_codes_seen: usize,
    /// (leaf, code) pairs seen that the leaf's manifest does not declare.
    pub failure_codes_undeclared: usize,
}

/// One node's coverage.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NodeCoverage {
    /// Its id.
    pub id: usize,
    /// Its path from the root.
    pub path: String,
    /// Its type.
    #[serde(rename = "type")]
    pub type_name: String,
    /// action, condition, control, decorator or subtree.
    pub kind: &'static str,
    /// Its `Named` label, if any.
    pub name: Option<String>,
    /// Where it is written, `file:line:column`.
    pub location: String,
    /// Its parent's id.
    pub parent: Option<usize>,
    /// What it did.
    #[serde(flatten)]
    pub counts: Counts,
    /// Its children, in order, and whether each was reached.
    pub children: Vec<Child>,
    /// How it recovers and whether each recovery branch ran to its end.
    pub recovery: Option<Recovery>,
    /// The failure codes it returned, and for a leaf those it declares.
    pub failure_codes: Vec<CodeCoverage>,
}

/// A child, and whether it was reached.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Child {
    /// Its id.
    pub node: usize,
    /// Whether it was ticked at least once.
    pub reached: bool,
}

/// A recovery node's branches.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Recovery {
    /// Fallback or Retry.
    pub kind: RecoveryKind,
    /// Its branches.
    pub branches: Vec<Branch>,
}

/// One failure code of a node.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct CodeCoverage {
    /// The code.
    pub code: String,
    /// What it means, as the leaf declares it; `None` for a code it does not declare (or
    /// a node that is not a leaf).
    pub declared: Option<String>,
    /// Times a run saw the node fail with it.
    pub seen: u64,
}

fn percent(part: usize, whole: usize) -> f64 {
    if whole == 0 {
        0.0
    } else {
        // One decimal: 81.0, not 80.95238095.
        (1000.0 * part as f64 / whole as f64).round() / 10.0
    }
}

impl TreeCoverage {
    /// The coverage of `trace`'s tree by runs whose counts add up to `tally`, recorded in
    /// `recordings`; declared failure codes come from `palette`.
    pub fn new(
        trace: &Trace,
        tally: &Tally,
        recordings: Vec<String>,
        palette: &BTreeMap<&str, &NodeManifest>,
    ) -> TreeCoverage {
        let nodes: Vec<NodeCoverage> = trace
            .nodes
            .iter()
            .enumerate()
            .map(|(id, n)| {
                let leaf = matches!(n.kind, NodeKind::Action | NodeKind::Condition);
                let manifest = palette.get(n.type_name.as_str()).filter(|_| leaf);
                let seen = &tally.codes[id];
                let mut codes: Vec<CodeCoverage> = manifest
                    .map(|m| m.failures.as_slice())
                    .unwrap_or_default()
                    .iter()
                    .map(|f| CodeCoverage {
                        code: f.code.to_string(),
                        declared: Some(f.doc.to_string()),
                        seen: seen.get(f.code).copied().unwrap_or(0),
                    })
                    .collect();
                for (code, &times) in seen {
                    if !codes.iter().any(|c| c.code == *code) {
                        codes.push(CodeCoverage {
                            code: code.clone(),
                            declared: None,
                            seen: times,
                        });
                    }
                }
                NodeCoverage {
                    id,
                    path: n.path.clone(),
                    type_name: n.type_name.clone(),
                    kind: kind_name(n.kind),
                    name: n.name.clone(),
                    location: n.location.clone(),
                    parent: n.parent,
                    counts: tally.counts[id],
                    children: n
                        .children
                        .iter()
                        .map(|&c| Child {
                            node: c,
                            reached: tally.counts[c].reached(),
                        })
                        .collect(),
                    recovery: RecoveryKind::of(&n.type_name).map(|kind| Recovery {
                        kind,
                        branches: branches(kind, id, &trace.nodes, tally),
                    }),
                    failure_codes: codes,
                }
            })
            .collect();
        let summary = summary(&nodes);
        let least_covered = least_covered(&nodes);
        TreeCoverage {
            tree: trace.tree.clone(),
            file: file_of(trace.nodes.first().map_or("", |n| &n.location)).to_string(),
            files: trace
                .files
                .iter()
                .map(|(path, hash)| TreeFile {
                    path: path.clone(),
                    hash: hash.clone(),
                })
                .collect(),
            recordings,
            summary,
            nodes,
            least_covered,
        }
    }
}

/// The file of a `file:line:column` location (a file name may itself hold colons).
pub fn file_of(location: &str) -> &str {
    location.rsplitn(3, ':').nth(2).unwrap_or(location)
}

fn summary(nodes: &[NodeCoverage]) -> Summary {
    let reached = nodes.iter().filter(|n| n.counts.reached()).count();
    let branches: Vec<&Branch> = nodes
        .iter()
        .filter_map(|n| n.recovery.as_ref())
        .flat_map(|r| &r.branches)
        .collect();
    let completed = branches.iter().filter(|b| b.covered()).count();
    let codes = || nodes.iter().flat_map(|n| &n.failure_codes);
    let declared = codes().filter(|c| c.declared.is_some()).count();
    let leaf = |n: &&NodeCoverage| matches!(n.kind, "action" | "condition");
    Summary {
        nodes: nodes.len(),
        nodes_reached: reached,
        nodes_percent: percent(reached, nodes.len()),
        recovery_branches: branches.len(),
        recovery_completed: completed,
        recovery_percent: (!branches.is_empty()).then(|| percent(completed, branches.len())),
        failure_codes_declared: declared,
        failure_codes_seen: codes()
            .filter(|c| c.declared.is_some() && c.seen > 0)
            .count(),
        failure_codes_undeclared: nodes
            .iter()
            .filter(leaf)
            .flat_map(|n| &n.failure_codes)
            .filter(|c| c.declared.is_none())
            .count(),
    }
}
