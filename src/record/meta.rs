//! What a recording says about its run before the first message: the format's names and
//! version, the run's metadata (command, procedure, tree, seed, scenario, every tree
//! file's text and hash, the node table), and where a recording goes by default.

use std::collections::BTreeMap;
use std::path::PathBuf;

use bt_core::{NodeInfo, NodeKind};

/// The MCAP header's profile.
pub const PROFILE: &str = "redress";
/// Version of what a recording holds; `redress.run` says which.
pub const FORMAT: &str = "1";
/// Metadata names.
pub const META_RUN: &str = "redress.run";
/// The text of each tree file, by path.
pub const META_FILES: &str = "redress.files";
/// The hash of each tree file, by path.
pub const META_HASHES: &str = "redress.hashes";
/// Every node of the tree, by zero-padded id.
pub const META_NODES: &str = "redress.nodes";
/// How the recording ended, with wall-clock figures.
pub const META_END: &str = "redress.end";

/// What a recording says about the run, for people and for checking what was run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunMeta {
    /// The command line, for people.
    pub command: String,
    /// The procedure's catalog id, if it was run by id.
    pub procedure: Option<String>,
    /// The tree's name.
    pub tree: String,
    /// (path, text) of the tree file and every include.
    pub files: Vec<(String, String)>,
    /// The scenario as RON text (empty for a real robot).
    pub scenario: String,
    /// The simulation's seed.
    pub seed: Option<u64>,
}

/// FNV-1a, 64 bits: a file's fingerprint in the metadata (not a security hash: it tells
/// which version of a tree ran, not whether someone forged one).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Where a run's recording goes by default: `runs/<tree>-<seed>.mcap` (`runs/<tree>.mcap`
/// without a seed), the name reduced to letters, digits, `-`, `_` and `.`.
pub fn default_path(tree: &str, seed: Option<u64>) -> PathBuf {
    let name: String = tree
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    let name = if name.is_empty() { "run".into() } else { name };
    PathBuf::from("runs").join(match seed {
        Some(s) => format!("{name}-{s}.mcap"),
        None => format!("{name}.mcap"),
    })
}

/// The metadata records of a run, in file order.
pub(crate) fn metadata(
    meta: &RunMeta,
    nodes: &[NodeInfo],
) -> Vec<(&'static str, BTreeMap<String, String>)> {
    let run = BTreeMap::from([
        ("format".to_string(), FORMAT.to_string()),
        ("redress".to_string(), env!("CARGO_PKG_VERSION").to_string()),
        ("command".to_string(), meta.command.clone()),
        (
            "procedure".to_string(),
            meta.procedure.clone().unwrap_or_default(),
        ),
        ("tree".to_string(), meta.tree.clone()),
        (
            "seed".to_string(),
            meta.seed.map(|s| s.to_string()).unwrap_or_default(),
        ),
        ("scenario".to_string(), meta.scenario.clone()),
        ("nodes".to_string(), nodes.len().to_string()),
    ]);
    let files = meta.files.iter().cloned().collect();
    let hashes = meta
        .files
        .iter()
        .map(|(path, text)| {
            (
                path.clone(),
                format!("fnv1a64:{:016x}", fnv1a64(text.as_bytes())),
            )
        })
        .collect();
    let node_table = nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let kind = kind_name(n.kind);
            let v = serde_json::json!({
                "path": n.path,
                "type": n.type_name,
                "kind": kind,
                "name": n.name,
                "location": n.location,
                "parent": n.parent.map(|p| p.index()),
                "children": n.children.iter().map(|c| c.index()).collect::<Vec<_>>(),
            });
            (format!("{i:06}"), v.to_string())
        })
        .collect();
    vec![
        (META_RUN, run),
        (META_FILES, files),
        (META_HASHES, hashes),
        (META_NODES, node_table),
    ]
}

/// A node kind as recordings spell it.
pub(crate) fn kind_name(k: NodeKind) -> &'static str {
    match k {
        NodeKind::Action => "action",
        NodeKind::Condition => "condition",
        NodeKind::Control => "control",
        NodeKind::Decorator => "decorator",
        NodeKind::SubTree => "subtree",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_matches_its_reference_values() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn default_paths_are_under_runs_and_safe_to_use_as_names() {
        assert_eq!(
            default_path("remove_dressing", Some(3)),
            PathBuf::from("runs/remove_dressing-3.mcap")
        );
        assert_eq!(
            default_path("a/b c", None),
            PathBuf::from("runs/a_b_c.mcap")
        );
        assert_eq!(default_path("", None), PathBuf::from("runs/run.mcap"));
    }
}
