//! Branch coverage of behaviour trees: which nodes, branches, recoveries and failure
//! codes a set of runs exercised, measured from their recordings.
//!
//! Each recording holds its tree (the node table, the files and their hashes), every
//! node transition and every failure with its code ([`crate::record::trace`]).
//! Recordings of one tree — the same tree of the same file versions — add up; others are
//! reported each on their own. Per tree the coverage gives:
//! - every node: how often it was ticked, succeeded, failed and was halted;
//! - every control and decorator: which of its children were reached;
//! - every Fallback and Retry: whether each recovery branch ran to its end (a later
//!   child, or a later attempt, that returned Success or Failure; started is not enough);
//! - every leaf: the failure codes it returned, against those its manifest declares;
//! - the figures (nodes reached, recovery branches completed, in percent) and the places
//!   that most want a test ([`places`]).
//!
//! [`text`] and [`html`] draw it for people; it serialises to JSON for tools.

mod branches;
mod build;
mod error;
pub mod html;
pub mod places;
pub mod recovery;
mod report;
pub mod tally;
pub mod text;

use std::collections::BTreeMap;
use std::path::Path;

use bt_core::NodeManifest;

pub use error::CoverageError;
pub use report::{
    Child, CodeCoverage, Coverage, NodeCoverage, Place, Recovery, Summary, TreeCoverage, TreeFile,
};
use tally::Tally;

use crate::record::read::{End, read};
use crate::record::trace::{Trace, trace};

/// The coverage of the runs recorded in `paths`, with the failure codes the leaves of
/// this build's registry declare.
pub fn from_recordings<P: AsRef<Path>>(paths: &[P]) -> Result<Coverage, CoverageError> {
    let registry = crate::registry();
    let palette = registry.palette();
    let mut traces = Vec::with_capacity(paths.len());
    for p in paths {
        let path = p.as_ref();
        let name = path.display().to_string();
        let rec = read(path)?;
        let why = match &rec.end {
            Some(End::Finalised) => None,
            Some(End::Truncated) | None => Some(format!(
                "cut short after {} bytes, before its footer (a run that was killed, or is still being written)",
                rec.size
            )),
            Some(End::Damaged(why)) => Some(format!("damaged or cut short: {why}")),
        };
        if let Some(why) = why {
            return Err(CoverageError::Incomplete { path: name, why });
        }
        traces.push((name.clone(), trace(&name, &rec)?));
    }
    coverage(&traces, &palette)
}

/// The coverage of `traces` (each with the file it was read from).
pub fn coverage(
    traces: &[(String, Trace)],
    palette: &[NodeManifest],
) -> Result<Coverage, CoverageError> {
    if traces.is_empty() {
        return Err(CoverageError::NoRecordings);
    }
    let palette: BTreeMap<&str, &NodeManifest> = palette.iter().map(|m| (m.name, m)).collect();
    // Runs of one tree: same name, same file versions, same nodes.
    let mut groups: Vec<(String, &Trace, Tally, Vec<String>)> = Vec::new();
    for (file, t) in traces {
        let key = key(t);
        let tally = Tally::of(t);
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(g) => {
                g.2.add(&tally);
                g.3.push(file.clone());
            }
            None => groups.push((key, t, tally, vec![file.clone()])),
        }
    }
    Ok(Coverage {
        trees: groups
            .into_iter()
            .map(|(_, t, tally, files)| build::tree_coverage(t, &tally, files, &palette))
            .collect(),
    })
}

/// What makes two runs runs of one tree: its name, its files' hashes (not their paths: a
/// file run by another path is the same file) and its node table.
fn key(t: &Trace) -> String {
    let mut hashes: Vec<&str> = t.files.iter().map(|(_, h)| h.as_str()).collect();
    hashes.sort_unstable();
    let mut key = format!("{}\n{}\n", t.tree, hashes.join(","));
    for n in &t.nodes {
        key.push_str(&n.path);
        key.push('\n');
    }
    key
}
