//! Building a tree's coverage from the tally of its runs and the palette's manifests.

use std::collections::BTreeMap;

use bt_core::{NodeKind, NodeManifest};

use super::branches::branches;
use super::places::least_covered;
use super::recovery::{Branch, RecoveryKind};
use super::report::{Child, CodeCoverage, NodeCoverage, Recovery, Summary, TreeCoverage, TreeFile};
use super::tally::Tally;
use crate::record::kind_name;
use crate::record::trace::Trace;

fn percent(part: usize, whole: usize) -> f64 {
    if whole == 0 {
        0.0
    } else {
        // One decimal: 81.0, not 80.95238095.
        (1000.0 * part as f64 / whole as f64).round() / 10.0
    }
}

/// The coverage of `trace`'s tree by runs whose counts add up to `tally`, recorded in
/// `recordings`; declared failure codes come from `palette`.
pub fn tree_coverage(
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
