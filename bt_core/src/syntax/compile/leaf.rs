//! Leaves: their registered type, their ports bound to keys and literals, the node built.

use std::ops::Range;

use super::compiler::{Compiler, Place};
use super::literal::{key_ref, literal, source_text};
use super::scope::Scope;
use crate::manifest::{NodeKind, NodeManifest, PortSpec};
use crate::ports::{Binding, PortBindings, accepts_of};
use crate::registry::NodeType;
use crate::syntax::ast::{Ast, Ident};
use crate::syntax::model::NodeSpec;
use crate::syntax::palette::BUILTIN_SYNTAX;
use crate::syntax::source::FileId;
use crate::syntax::suggest::{closest, did_you_mean_within};
use crate::value::Value;

/// A leaf's ports as the file binds them, with what graphs show of each.
struct Bound {
    bindings: Vec<(&'static str, Binding)>,
    params: Vec<(String, String)>,
    /// Ports the file names that the node lacks, but closely resemble one it has.
    misspelt: Vec<&'static str>,
}

impl<'a, W: ?Sized> Compiler<'a, W> {
    pub(super) fn leaf(
        &mut self,
        spec: &NodeSpec,
        kind: NodeKind,
        type_name: &Ident,
        ports: &[(Ident, Ast)],
        at: Place,
        scope: &mut Scope,
    ) -> Option<u32> {
        let file = at.decl.file;
        let Some(nt) = self.leaf_type(kind, type_name, file) else {
            self.keys_of_unknown(ports, scope);
            return None;
        };
        let m = &nt.manifest;
        let before = self.diags.len();
        self.check_kind(m, kind, type_name, file);
        let mut bound = self.bind_given(m, ports, file, scope);
        self.bind_defaults(m, ports, type_name, file, &mut bound);
        let index = self.leaves.len() as u32;
        let op = crate::tree::Op::Leaf {
            index,
            kind: m.kind,
        };
        let id = self.push(op, m.kind, m.name, spec, &at);
        self.nodes[id as usize].is_async = m.is_async;
        self.info[id as usize].params = bound.params;
        if self.diags.len() > before {
            return None;
        }
        self.build_leaf(nt, &bound.bindings, ports, spec, file)
            .then_some(id)
    }

    /// The registered type `type_name`, or an `unknown-node` error.
    fn leaf_type(
        &mut self,
        kind: NodeKind,
        type_name: &Ident,
        file: FileId,
    ) -> Option<&'a NodeType<W>> {
        let registry = self.registry;
        if let Some(nt) = registry.get(&type_name.name) {
            return Some(nt);
        }
        let what = if kind == NodeKind::Condition {
            "condition"
        } else {
            "action"
        };
        let help = if BUILTIN_SYNTAX.contains(&type_name.name.as_str()) {
            Some(format!(
                "`{0}` is built into the file format: write {0}(..) directly, not inside Action/Condition",
                type_name.name
            ))
        } else {
            did_you_mean_within(&type_name.name, registry.names(), self.budget)
        };
        self.error_help(
            "unknown-node",
            file,
            type_name.span.clone(),
            format!("unknown {what} type `{}`", type_name.name),
            help,
        );
        None
    }

    /// A condition written as an action, or the other way round.
    fn check_kind(&mut self, m: &NodeManifest, kind: NodeKind, type_name: &Ident, file: FileId) {
        if m.kind == kind {
            return;
        }
        let right = if m.kind == NodeKind::Condition {
            "Condition"
        } else {
            "Action"
        };
        self.error_help(
            "node-kind",
            file,
            type_name.span.clone(),
            format!(
                "`{}` is registered as a{} {}",
                m.name,
                if right == "Action" { "n" } else { "" },
                right.to_lowercase()
            ),
            Some(format!("write {right}(\"{}\", ..)", m.name)),
        );
    }

    /// The ports the file gives: each bound to its key or literal, or an error.
    fn bind_given(
        &mut self,
        m: &NodeManifest,
        ports: &[(Ident, Ast)],
        file: FileId,
        scope: &mut Scope,
    ) -> Bound {
        let mut bound = Bound {
            bindings: Vec::with_capacity(m.ports.len()),
            params: Vec::new(),
            misspelt: Vec::new(),
        };
        for (pname, ast) in ports {
            if let Some(now) = m.renamed_port(&pname.name) {
                self.renamed(m, now, pname, ast, file);
                bound.misspelt.push(now.name);
                continue;
            }
            let Some(ps) = m.find_port(&pname.name) else {
                let known: Vec<&'static str> = m.ports.iter().map(|p| p.name).collect();
                let close = closest(&pname.name, known.iter().copied());
                bound.misspelt.extend(close);
                let help = close.map(|c| format!("did you mean `{c}`?")).or_else(|| {
                    Some(if known.is_empty() {
                        format!("`{}` has no ports", m.name)
                    } else {
                        format!("its ports are: {}", known.join(", "))
                    })
                });
                self.error_help(
                    "unknown-port",
                    file,
                    pname.span.clone(),
                    format!("`{}` has no port `{}`", m.name, pname.name),
                    help,
                );
                continue;
            };
            bound.params.push((ps.name.to_string(), source_text(ast)));
            match key_ref(ast) {
                Some(Ok(key)) => {
                    let slot = self.slot(scope, key);
                    self.use_slot(slot, ps, file, ast.span.clone(), m.name);
                    bound.bindings.push((ps.name, Binding::Slot(slot)));
                }
                Some(Err(e)) => self.error("bad-key", file, ast.span.clone(), e),
                None if ps.direction.writes() => self.error(
                    "port-direction",
                    file,
                    ast.span.clone(),
                    format!("port `{}` of `{}` is an output: it needs a blackboard key such as \"{{{}}}\", not a literal", ps.name, m.name, ps.name),
                ),
                None => match literal(ast, ps.ty) {
                    Ok(v) => {
                        let what = format!("port `{}` of `{}`", ps.name, m.name);
                        if let Some(v) = self.accepted(ps, v, file, &ast.span, &what) {
                            bound.bindings.push((ps.name, Binding::Literal(v)));
                        }
                    }
                    Err(e) => self.error("port-type", file, ast.span.clone(), format!("port `{}` of `{}`: {e}", ps.name, m.name)),
                },
            }
        }
        bound
    }

    /// The error at a port the file names by its former name: the new name and how to
    /// convert, on the file's own number when it gives one.
    fn renamed(
        &mut self,
        m: &NodeManifest,
        now: &PortSpec,
        pname: &Ident,
        ast: &Ast,
        file: FileId,
    ) {
        let Some(was) = now.renamed else { return };
        let given = match key_ref(ast) {
            Some(_) => None,
            None => literal(ast, now.ty).ok(),
        };
        self.error_help(
            "unknown-port",
            file,
            pname.span.clone(),
            format!(
                "`{}` has no port `{}`: it was renamed `{}`",
                m.name, pname.name, now.name
            ),
            Some(was.help(now.name, now.unit, given.as_ref())),
        );
    }

    /// A port's literal once its declaration accepts it: in its range, one of its
    /// choices, a path resolved to a file that is there. `None` after an error at it.
    fn accepted(
        &mut self,
        ps: &PortSpec,
        v: Value,
        file: FileId,
        span: &Range<usize>,
        what: &str,
    ) -> Option<Value> {
        if let Some(why) = accepts_of(ps).refusal(ps.name, &v) {
            self.error("port-value", file, span.clone(), format!("{what}: {why}"));
            return None;
        }
        self.resolve_path(v, ps.ty, file, span, what)
    }

    /// The keys an unknown node names are used by something: they are known to the scope
    /// (a SubTree's remap of them is no error) and count as written (whatever reads them
    /// is not warned about a writer that is only misspelt).
    pub(super) fn keys_of_unknown(&mut self, ports: &[(Ident, Ast)], scope: &mut Scope) {
        for (_, ast) in ports {
            if let Some(Ok(key)) = key_ref(ast) {
                let slot = self.slot(scope, key);
                self.uses[slot.0 as usize].written = true;
            }
        }
    }

    /// The ports the file leaves out: their defaults, unset, or a `missing-port` error.
    fn bind_defaults(
        &mut self,
        m: &NodeManifest,
        ports: &[(Ident, Ast)],
        type_name: &Ident,
        file: FileId,
        bound: &mut Bound,
    ) {
        for ps in &m.ports {
            if ports.iter().any(|(n, _)| n.name == ps.name) {
                continue;
            }
            match &ps.default {
                Some(d) => bound.bindings.push((ps.name, Binding::Literal(d.clone()))),
                // A misspelt port already has its error, with the right name as help.
                None if ps.required && !bound.misspelt.contains(&ps.name) => self.error(
                    "missing-port",
                    file,
                    type_name.span.clone(),
                    format!(
                        "`{}` is missing required port `{}` ({}: {})",
                        m.name, ps.name, ps.ty, ps.doc
                    ),
                ),
                None => bound.bindings.push((ps.name, Binding::Unset)),
            }
        }
    }

    /// Build the leaf from its bound ports; a refusal is a `build` error at the refused
    /// port's value in the file (or at the node). Whether it was built.
    fn build_leaf(
        &mut self,
        nt: &NodeType<W>,
        bindings: &[(&'static str, Binding)],
        ports: &[(Ident, Ast)],
        spec: &NodeSpec,
        file: FileId,
    ) -> bool {
        let m = &nt.manifest;
        match (nt.factory)(&PortBindings {
            manifest: m,
            bindings,
        }) {
            Ok(leaf) => {
                self.leaves.push(leaf);
                true
            }
            Err(e) => {
                let span =
                    e.1.as_deref()
                        .and_then(|p| ports.iter().find(|(n, _)| n.name == p))
                        .map(|(_, ast)| ast.span.clone())
                        .unwrap_or_else(|| spec.span.clone());
                self.error(
                    "build",
                    file,
                    span,
                    format!("cannot build `{}`: {e}", m.name),
                );
                false
            }
        }
    }
}
