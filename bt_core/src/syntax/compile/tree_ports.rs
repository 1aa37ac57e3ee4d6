//! The ports a tree declares, as its callers bind them: each checked like a leaf's port
//! (an unknown one, a required one left out, a literal for an output, a declared type),
//! and the declared ports no node of the tree uses.

use std::collections::HashSet;

use super::compiler::Compiler;
use super::literal::{key_ref, literal};
use super::scope::Scope;
use crate::blackboard::SlotId;
use crate::syntax::ast::{Ast, Ident};
use crate::syntax::diagnostic::Diagnostic;
use crate::syntax::model::{NodeSpec, SpecKind, TreeDecl};
use crate::syntax::source::FileId;
use crate::syntax::suggest::did_you_mean_within;

/// A literal a SubTree passes to an in-port, set once the tree is expanded (and the
/// port's type known).
pub(super) type PortLiteral<'r> = (&'r Ident, &'r Ast, SlotId);

impl<W: ?Sized> Compiler<'_, W> {
    /// Bind a SubTree's entries to the ports `sub` declares: keys are shared with the
    /// caller's scope, literals kept for [`Self::set_port_literals`].
    pub(super) fn bind_ports<'r>(
        &mut self,
        sub: &TreeDecl,
        tree: &Ident,
        remap: &'r [(Ident, Ast)],
        file: FileId,
        scope: &mut Scope,
        inner: &mut Scope,
    ) -> Vec<PortLiteral<'r>> {
        let ports = sub.ports.as_deref().unwrap_or_default();
        let mut literals = Vec::new();
        for (key, ast) in remap {
            let Some(port) = sub.port(&key.name) else {
                let names = || ports.iter().map(|p| p.name.as_str());
                let help = did_you_mean_within(&key.name, names(), self.budget).or_else(|| {
                    Some(if ports.is_empty() {
                        format!("`{}` declares no ports", sub.name)
                    } else {
                        format!("its ports are: {}", names().collect::<Vec<_>>().join(", "))
                    })
                });
                self.error_help(
                    "unknown-port",
                    file,
                    key.span.clone(),
                    format!("tree `{}` has no port `{}`", sub.name, key.name),
                    help,
                );
                continue;
            };
            let what = format!("port `{}` of tree `{}`", port.name, sub.name);
            match key_ref(ast) {
                Some(Ok(parent_key)) => {
                    let s = self.slot(scope, parent_key);
                    inner.remapped.insert(key.name.clone(), s);
                    // The caller's key is read or written here, at the call: a key the
                    // caller never writes is reported where it passes it in.
                    let u = &mut self.uses[s.0 as usize];
                    if port.direction.reads() {
                        u.reads.push((file, ast.span.clone()));
                    }
                    if port.direction.writes() {
                        u.written = true;
                    }
                    if let Some((ty, _)) = port.ty {
                        self.unify(s, ty, file, ast.span.clone(), what);
                    }
                }
                Some(Err(e)) => self.error("bad-key", file, ast.span.clone(), e),
                None if port.direction.writes() => self.error(
                    "port-direction",
                    file,
                    ast.span.clone(),
                    format!(
                        "{what} is an output: it needs a blackboard key such as \"{{{}}}\", not a literal",
                        port.name
                    ),
                ),
                None => {
                    let s = self.slot(inner, &key.name);
                    inner.keys.remove(&key.name);
                    inner.remapped.insert(key.name.clone(), s);
                    literals.push((key, ast, s));
                }
            }
        }
        for port in ports.iter().filter(|p| p.required()) {
            if !remap.iter().any(|(k, _)| k.name == port.name) {
                let doc = if port.doc.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", port.doc)
                };
                self.error(
                    "missing-port",
                    file,
                    tree.span.clone(),
                    format!(
                        "tree `{}` is missing required port `{}`{doc}",
                        sub.name, port.name
                    ),
                );
            }
        }
        literals
    }

    /// Give the declared types to the ports' slots, before the tree's nodes use them.
    pub(super) fn declare_port_types(&mut self, decl: &TreeDecl, scope: &mut Scope) {
        for port in decl.ports.iter().flatten() {
            if let Some((ty, span)) = &port.ty {
                let s = self.slot(scope, &port.name);
                let user = format!("the declared type of port `{}`", port.name);
                self.unify(s, *ty, decl.file, span.clone(), user);
            }
        }
    }

    /// Set the literals a SubTree passes, each checked against its port's type and the
    /// ports that read it inside.
    pub(super) fn set_port_literals(&mut self, literals: &[PortLiteral], sub: &str, file: FileId) {
        for (key, ast, slot) in literals {
            let ty = self.bb.slots()[slot.0 as usize].ty;
            let what = format!("port `{}` of tree `{sub}`", key.name);
            match literal(ast, ty) {
                Ok(v) => {
                    if let Some(v) = self.resolve_path(v, ty, file, &ast.span, &what) {
                        self.set_literal(*slot, v, file, ast.span.clone(), &what);
                    }
                }
                Err(e) => self.error("port-type", file, ast.span.clone(), format!("{what}: {e}")),
            }
        }
    }
}

/// A warning for each port `decl` declares that none of its nodes names.
pub(crate) fn unused_ports(decl: &TreeDecl) -> Vec<Diagnostic> {
    fn keys<'a>(n: &'a NodeSpec, out: &mut HashSet<&'a str>) {
        let values = |entries: &'a [(Ident, Ast)], out: &mut HashSet<&'a str>| {
            for (_, ast) in entries {
                if let Some(Ok(k)) = key_ref(ast) {
                    out.insert(k);
                }
            }
        };
        match &n.kind {
            SpecKind::Control(_, c)
            | SpecKind::Parallel { children: c, .. }
            | SpecKind::Invalid(c) => c.iter().for_each(|c| keys(c, out)),
            SpecKind::Switch {
                key,
                cases,
                default,
            } => {
                if let Some(k) = key.0.strip_prefix('{').and_then(|k| k.strip_suffix('}')) {
                    out.insert(k);
                }
                cases.iter().for_each(|(_, c)| keys(c, out));
                if let Some(d) = default {
                    keys(d, out);
                }
            }
            SpecKind::Decorator(_, c) => keys(c, out),
            SpecKind::Repeat {
                times,
                index,
                child,
            } => {
                for a in std::iter::once(times).chain(index) {
                    if let Some(Ok(k)) = key_ref(a) {
                        out.insert(k);
                    }
                }
                keys(child, out);
            }
            SpecKind::Leaf { ports, .. } => values(ports, out),
            SpecKind::SubTree { remap, .. } => values(remap, out),
        }
    }
    let Some(ports) = &decl.ports else {
        return Vec::new();
    };
    let mut used = HashSet::new();
    if let Some(r) = &decl.root {
        keys(r, &mut used);
    }
    ports
        .iter()
        .filter(|p| !used.contains(p.name.as_str()))
        .map(|p| {
            Diagnostic::warning(
                "unused-port",
                decl.file,
                p.span.clone(),
                format!(
                    "tree `{}` declares port `{}` but none of its nodes uses the key \"{{{}}}\"",
                    decl.name, p.name, p.name
                ),
            )
            .with_help("remove the port, or fix the name of the key a node uses")
        })
        .collect()
}
