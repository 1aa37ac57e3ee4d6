//! SubTrees: the called tree found, a scope of its own with the caller's keys remapped
//! into it, the tree expanded there, and the remaps checked: against the ports the tree
//! declares (`tree_ports.rs`), or, for a tree that declares none, the keys it uses.

use std::collections::HashSet;

use super::compiler::{Compiler, Place};
use super::literal::{key_ref, literal, source_text};
use super::scope::Scope;
use crate::manifest::NodeKind;
use crate::syntax::ast::{Ast, Ident};
use crate::syntax::model::{NodeSpec, TreeDecl};
use crate::syntax::source::FileId;
use crate::syntax::suggest::did_you_mean_within;
use crate::tree::Op;

impl<'a, W: ?Sized> Compiler<'a, W> {
    pub(super) fn subtree(
        &mut self,
        spec: &NodeSpec,
        tree: &Ident,
        remap: &[(Ident, Ast)],
        at: Place,
        scope: &mut Scope,
    ) -> Option<u32> {
        let file = at.decl.file;
        let Some((sub_name, sub)) = self.called(tree, file) else {
            self.keys_of_unknown(remap, scope);
            return None;
        };
        let n = self.instances.entry(sub_name).or_insert(0);
        *n += 1;
        let mut inner = Scope::new(format!("{sub_name}#{n}/"), Some(sub_name));
        let literals = if sub.ports.is_some() {
            self.bind_ports(sub, tree, remap, file, scope, &mut inner)
        } else {
            self.remap_into(remap, file, scope, &mut inner);
            Vec::new()
        };
        let id = self.push(Op::SubTree, NodeKind::SubTree, "SubTree", spec, &at);
        self.info[id as usize].params = remap
            .iter()
            .map(|(k, a)| (k.name.clone(), source_text(a)))
            .collect();
        self.stack.push(sub_name);
        self.declare_port_types(sub, &mut inner);
        let root = sub.root.as_ref().and_then(|r| {
            let seg = Self::label(r).to_string();
            let place = Place {
                decl: sub,
                parent: Some(id),
                path: format!("{}/{seg}", at.path),
                depth: at.depth + 1,
            };
            self.node(r, place, &mut inner)
        });
        self.initials(sub, &mut inner);
        self.stack.pop();
        if sub.ports.is_some() {
            self.set_port_literals(&literals, sub_name, file);
        } else {
            self.check_remaps(remap, sub_name, file, &inner);
        }
        let root = root?;
        self.set_children(id, &[root]);
        Some(id)
    }

    /// The tree a SubTree calls, or an error: no such tree, or one already being expanded.
    fn called(&mut self, tree: &Ident, file: FileId) -> Option<(&'a str, &'a TreeDecl)> {
        let trees = self.trees;
        let Some((&sub_name, &sub)) = trees.get_key_value(tree.name.as_str()) else {
            let help = did_you_mean_within(&tree.name, trees.keys().copied(), self.budget);
            self.error_help(
                "unknown-tree",
                file,
                tree.span.clone(),
                format!("no tree named `{}` in this file or its includes", tree.name),
                help,
            );
            return None;
        };
        if let Some(i) = self.stack.iter().position(|t| *t == sub_name) {
            let chain: Vec<&str> = self.stack[i..]
                .iter()
                .copied()
                .chain(std::iter::once(sub_name))
                .collect();
            self.error(
                "subtree-cycle",
                file,
                tree.span.clone(),
                format!("subtree cycle: {}", chain.join(" → ")),
            );
            return None;
        }
        Some((sub_name, sub))
    }

    /// Map the called tree's keys onto the caller's (`{"limit": "{force_limit}"}`), or onto
    /// slots of their own that a literal fills (`{"limit": 5.0}`).
    fn remap_into(
        &mut self,
        remap: &[(Ident, Ast)],
        file: FileId,
        scope: &mut Scope,
        inner: &mut Scope,
    ) {
        let mut literals = Vec::new();
        for (key, ast) in remap {
            match key_ref(ast) {
                Some(Ok(parent_key)) => {
                    let s = self.slot(scope, parent_key);
                    inner.remapped.insert(key.name.clone(), s);
                }
                Some(Err(e)) => self.error("bad-key", file, ast.span.clone(), e),
                None => literals.push(key),
            }
        }
        for key in literals {
            let s = self.slot(inner, &key.name);
            inner.keys.remove(&key.name);
            inner.remapped.insert(key.name.clone(), s);
        }
    }

    /// Every remapped key must be one the called tree uses; a literal one sets its slot.
    fn check_remaps(
        &mut self,
        remap: &[(Ident, Ast)],
        sub_name: &str,
        file: FileId,
        inner: &Scope,
    ) {
        let used: HashSet<&str> = inner.keys.keys().map(String::as_str).collect();
        for (key, ast) in remap {
            if !used.contains(key.name.as_str()) {
                let help = did_you_mean_within(&key.name, used.iter().copied(), self.budget);
                self.error_help(
                    "unknown-remap",
                    file,
                    key.span.clone(),
                    format!("tree `{sub_name}` uses no blackboard key `{}`", key.name),
                    help,
                );
                continue;
            }
            if key_ref(ast).is_none() {
                let slot = inner.keys[&key.name];
                let ty = self.bb.slots()[slot.0 as usize].ty;
                let what = format!("`{}` of tree `{sub_name}`", key.name);
                match literal(ast, ty) {
                    Ok(v) => {
                        if let Some(v) = self.resolve_path(v, ty, file, &ast.span, &what) {
                            self.set_literal(slot, v, file, ast.span.clone(), &what);
                        }
                    }
                    Err(e) => {
                        self.error("port-type", file, ast.span.clone(), format!("{what}: {e}"))
                    }
                }
            }
        }
    }
}
