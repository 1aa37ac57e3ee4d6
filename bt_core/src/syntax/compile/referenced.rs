//! Which trees a file's declarations use as SubTrees.

use std::collections::HashSet;

use crate::syntax::model::{NodeSpec, SpecKind, TreeDecl};

/// Names of trees used as SubTrees anywhere in these declarations.
pub(crate) fn referenced_trees<'a>(decls: impl Iterator<Item = &'a TreeDecl>) -> HashSet<&'a str> {
    fn walk<'a>(n: &'a NodeSpec, out: &mut HashSet<&'a str>) {
        match &n.kind {
            SpecKind::Control(_, c)
            | SpecKind::Parallel { children: c, .. }
            | SpecKind::Invalid(c) => c.iter().for_each(|c| walk(c, out)),
            SpecKind::Switch { cases, default, .. } => {
                cases.iter().for_each(|(_, c)| walk(c, out));
                if let Some(d) = default {
                    walk(d, out);
                }
            }
            SpecKind::Decorator(_, c) | SpecKind::Repeat { child: c, .. } => walk(c, out),
            SpecKind::SubTree { tree, .. } => {
                out.insert(tree.name.as_str());
            }
            SpecKind::Leaf { .. } => {}
        }
    }
    let mut out = HashSet::new();
    for d in decls {
        if let Some(r) = &d.root {
            walk(r, &mut out);
        }
    }
    out
}
