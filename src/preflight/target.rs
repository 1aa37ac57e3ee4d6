//! What a preflight checks a configuration for: the tree to run, its body region and the
//! operator's ceiling, as `redress check`, `redress run --hal` and the console name them.

use std::path::Path;

use bt_core::NodeInfo;
use hal::safety::BodyRegion;

use super::force_limits::Ceiling;
use crate::catalog::Procedure;

/// What the configuration is checked for.
#[derive(Clone, Debug)]
pub struct Target<'a> {
    /// What is to run, in words ("the procedure leg", "the tree sensors_check").
    pub what: String,
    /// The nodes of its tree (`Tree::nodes`), when a tree is to run.
    pub nodes: Option<&'a [NodeInfo]>,
    /// The body region the safety envelope's limit is for.
    pub region: BodyRegion,
    /// The operator's ceiling, when one is set.
    pub ceiling: Option<Ceiling>,
}

impl<'a> Target<'a> {
    /// The tree `name` (with `nodes`) of `file`, or of `procedure` (its force ceiling;
    /// `fragile` when that ceiling is the fragile-skin one), run in `region`.
    pub fn tree(
        nodes: &'a [NodeInfo],
        procedure: Option<&Procedure>,
        name: &str,
        file: Option<&Path>,
        region: BodyRegion,
        fragile: bool,
    ) -> Self {
        let what = match (procedure, file) {
            (Some(p), _) => format!("the procedure {} (tree {name})", p.id),
            (None, Some(f)) => format!("the tree {name} ({})", f.display()),
            (None, None) => format!("the tree {name}"),
        };
        let ceiling = procedure
            .and_then(|p| p.parameters.force_ceiling_n)
            .map(|newtons| Ceiling {
                newtons,
                source: if fragile {
                    "fragile skin".into()
                } else {
                    "the catalog's force_ceiling_n".into()
                },
            });
        Target {
            what,
            nodes: Some(nodes),
            region,
            ceiling,
        }
    }
}
