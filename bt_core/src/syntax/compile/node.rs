//! Controls, decorators and Switch: each one's op, its parameters for graphs, its children.

use std::collections::HashSet;
use std::ops::Range;

use super::compiler::{Compiler, MAX_NODES, MAX_TREE_DEPTH, Place};
use super::literal::key_ref;
use super::scope::Scope;
use crate::duration::format_duration;
use crate::manifest::NodeKind;
use crate::syntax::ast::{Ast, AstKind};
use crate::syntax::diagnostic::Diagnostic;
use crate::syntax::model::{ControlKind, DecoratorKind, NodeSpec, SpecKind};
use crate::syntax::source::FileId;
use crate::tree::Op;
use crate::value::Value;

impl<W: ?Sized> Compiler<'_, W> {
    /// Build the node `spec` at `at` and everything under it; `None` after an error.
    pub(super) fn node(&mut self, spec: &NodeSpec, at: Place, scope: &mut Scope) -> Option<u32> {
        if self.too_large(spec, &at) {
            return None;
        }
        match &spec.kind {
            SpecKind::Invalid(inside) => {
                // Already an error: what it holds is still checked, under a stand-in.
                let id = self.push(Op::Sequence, NodeKind::Control, "?", spec, &at);
                let refs: Vec<&NodeSpec> = inside.iter().collect();
                self.kids(&refs, &at, id, scope);
                None
            }
            SpecKind::Control(ck, children) => self.control(spec, *ck, children, at, scope),
            SpecKind::Parallel {
                success,
                failure,
                children,
            } => {
                let n = children.len() as u32;
                let op = Op::Parallel {
                    success: success.as_ref().map_or(n, |s| s.0),
                    failure: failure.as_ref().map_or(1, |f| f.0),
                };
                self.parallel(spec, op, children, at, scope)
            }
            SpecKind::Switch {
                key,
                cases,
                default,
            } => self.switch(spec, key, cases, default.as_deref(), at, scope),
            SpecKind::Decorator(dk, child) => self.decorator(spec, dk, child, at, scope),
            SpecKind::Repeat {
                times,
                index,
                child,
            } => self.repeat(spec, times, index.as_ref(), child, at, scope),
            SpecKind::Leaf {
                kind,
                type_name,
                ports,
            } => self.leaf(spec, *kind, type_name, ports, at, scope),
            SpecKind::SubTree { tree, remap } => self.subtree(spec, tree, remap, at, scope),
        }
    }

    /// Whether the tree has grown past its limits here (reported once per tree).
    fn too_large(&mut self, spec: &NodeSpec, at: &Place) -> bool {
        let depth = at.depth;
        if depth <= MAX_TREE_DEPTH && self.nodes.len() < MAX_NODES {
            return false;
        }
        if !self.overflow {
            self.overflow = true;
            let what = if depth > MAX_TREE_DEPTH {
                format!("nests deeper than {MAX_TREE_DEPTH} levels")
            } else {
                format!("expands to more than {MAX_NODES} nodes")
            };
            self.error(
                "too-large",
                at.decl.file,
                spec.span.clone(),
                format!("the tree {what} here (subtrees expanded)"),
            );
        }
        true
    }

    fn control(
        &mut self,
        spec: &NodeSpec,
        ck: ControlKind,
        children: &[NodeSpec],
        at: Place,
        scope: &mut Scope,
    ) -> Option<u32> {
        let op = match ck {
            ControlKind::Sequence => Op::Sequence,
            ControlKind::SequenceWithMemory => Op::SequenceWithMemory,
            ControlKind::ReactiveSequence => Op::ReactiveSequence,
            ControlKind::Fallback => Op::Fallback,
            ControlKind::ReactiveFallback => Op::ReactiveFallback,
            ControlKind::IfThenElse => Op::IfThenElse,
            ControlKind::WhileDoElse => Op::WhileDoElse,
        };
        let id = self.push(op, NodeKind::Control, ck.name(), spec, &at);
        let refs: Vec<&NodeSpec> = children.iter().collect();
        let kids = self.kids(&refs, &at, id, scope)?;
        self.set_children(id, &kids);
        if matches!(
            ck,
            ControlKind::ReactiveSequence | ControlKind::ReactiveFallback
        ) {
            self.check_reactive(&kids, at.decl.file, spec, ck.name());
        }
        Some(id)
    }

    fn parallel(
        &mut self,
        spec: &NodeSpec,
        op: Op,
        children: &[NodeSpec],
        at: Place,
        scope: &mut Scope,
    ) -> Option<u32> {
        let id = self.push(op, NodeKind::Control, "Parallel", spec, &at);
        if let Op::Parallel { success, failure } = op {
            self.info[id as usize].params = vec![
                ("success".into(), success.to_string()),
                ("failure".into(), failure.to_string()),
            ];
        }
        let refs: Vec<&NodeSpec> = children.iter().collect();
        let kids = self.kids(&refs, &at, id, scope)?;
        self.set_children(id, &kids);
        Some(id)
    }

    fn decorator(
        &mut self,
        spec: &NodeSpec,
        dk: &DecoratorKind,
        child: &NodeSpec,
        at: Place,
        scope: &mut Scope,
    ) -> Option<u32> {
        let (op, own_async) = match *dk {
            DecoratorKind::Inverter => (Op::Inverter, false),
            DecoratorKind::ForceSuccess => (Op::ForceSuccess, false),
            DecoratorKind::ForceFailure => (Op::ForceFailure, false),
            DecoratorKind::Retry(n) => (Op::Retry(n), false),
            DecoratorKind::Timeout(d) => (Op::Timeout(d), false),
            DecoratorKind::Delay(d) => (Op::Delay(d), !d.is_zero()),
            DecoratorKind::RunOnce => (Op::RunOnce, false),
            DecoratorKind::KeepRunningUntilFailure => (Op::KeepRunningUntilFailure, true),
        };
        let id = self.push(op, NodeKind::Decorator, dk.name(), spec, &at);
        self.nodes[id as usize].is_async = own_async;
        self.info[id as usize].params = match *dk {
            DecoratorKind::Retry(n) => vec![("attempts".into(), n.to_string())],
            DecoratorKind::Timeout(d) | DecoratorKind::Delay(d) => {
                vec![("duration".into(), format_duration(d))]
            }
            _ => Vec::new(),
        };
        let kids = self.kids(&[child], &at, id, scope)?;
        self.set_children(id, &kids);
        Some(id)
    }

    fn check_reactive(&mut self, kids: &[u32], file: FileId, spec: &NodeSpec, name: &str) {
        let asyncs: Vec<String> = kids
            .iter()
            .filter(|k| self.nodes[**k as usize].is_async)
            .map(|k| {
                let i = &self.info[*k as usize];
                format!("{} at {}", i.type_name, i.location)
            })
            .collect();
        if asyncs.len() > 1 {
            self.diags.push(
                Diagnostic::error(
                    "reactive-async",
                    file,
                    spec.span.start..spec.span.start + name.len(),
                    format!("{name} has {} asynchronous children ({}); a reactive control may have at most one", asyncs.len(), asyncs.join(", ")),
                )
                .with_help("every tick re-runs the children before the running one, so two asynchronous children would restart each other; use a Sequence, or move the guard conditions first"),
            );
        }
    }

    fn switch(
        &mut self,
        spec: &NodeSpec,
        key: &(String, Range<usize>),
        cases: &[(Ast, NodeSpec)],
        default: Option<&NodeSpec>,
        at: Place,
        scope: &mut Scope,
    ) -> Option<u32> {
        let file = at.decl.file;
        let key_ast = Ast {
            kind: AstKind::Str(key.0.clone()),
            span: key.1.clone(),
        };
        let slot = match key_ref(&key_ast) {
            Some(Ok(k)) => self.slot(scope, k),
            Some(Err(e)) => {
                self.error("bad-key", file, key.1.clone(), e);
                return None;
            }
            None => {
                self.error("bad-key", file, key.1.clone(), format!("Switch `key` must be a blackboard key such as \"{{site}}\", found the literal {:?}", key.0));
                return None;
            }
        };
        self.uses[slot.0 as usize].reads.push((file, key.1.clone()));
        let mut values = Vec::new();
        // Cases are strings, integers or bools, each equal only to its own kind: a set of
        // them finds a repeated case without comparing every pair.
        let mut seen: HashSet<(u8, &str, i64)> = HashSet::new();
        for (case, _) in cases {
            let (v, k) = match &case.kind {
                AstKind::Str(s) => (Value::Str(s.as_str().into()), (0, s.as_str(), 0)),
                AstKind::Int(i) => (Value::Int(*i), (1, "", *i)),
                AstKind::Bool(b) => (Value::Bool(*b), (2, "", i64::from(*b))),
                _ => continue,
            };
            if !seen.insert(k) {
                self.error(
                    "duplicate",
                    file,
                    case.span.clone(),
                    format!("Switch case {v} is given twice"),
                );
            }
            self.unify(
                slot,
                v.port_type(),
                file,
                case.span.clone(),
                format!("Switch case {v}"),
            );
            values.push(v);
        }
        let table = self.switch_cases.len() as u32;
        self.switch_cases.push(values);
        let id = self.push(
            Op::Switch { key: slot, table },
            NodeKind::Control,
            "Switch",
            spec,
            &at,
        );
        self.info[id as usize].params = vec![("key".into(), key.0.clone())];
        let mut refs: Vec<&NodeSpec> = cases.iter().map(|(_, n)| n).collect();
        refs.extend(default);
        let kids = self.kids(&refs, &at, id, scope)?;
        self.set_children(id, &kids);
        Some(id)
    }
}
