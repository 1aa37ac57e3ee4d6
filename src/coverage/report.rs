//! What the coverage of a set of runs says, per tree: what every node did, which children each
//! control reached, whether each recovery branch ran to its end, which failure codes
//! each leaf returned against those it declares, and the figures that sum it up.

use serde::Serialize;

use super::recovery::{Branch, RecoveryKind};
use super::tally::Counts;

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

/// A place that wants a test.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Place {
    /// Where it is written, `file:line:column`.
    pub location: String,
    /// The node written there: its name and type.
    pub node: String,
    /// What no run did there.
    pub why: String,
    /// Nodes it leaves untested, over all its instances.
    pub untested: usize,
    /// The paths of its instances.
    pub instances: Vec<String>,
}
