//! The compiler's state, the bookkeeping of its walk (nodes, children, paths, limits) and
//! the finished tree.

use std::cell::Cell;
use std::collections::HashMap;
use std::ops::Range;
use std::time::Duration;

use super::scope::{Scope, SlotUse};
use crate::blackboard::Blackboard;
use crate::leaf::Leaf;
use crate::manifest::NodeKind;
use crate::registry::Registry;
use crate::status::NodeStatus;
use crate::syntax::diagnostic::{Diagnostic, Severity};
use crate::syntax::files::SourceProvider;
use crate::syntax::model::{NodeSpec, SpecKind, TreeDecl};
use crate::syntax::source::{FileId, Sources};
use crate::tree::{Node, NodeId, NodeInfo, Op, Parts, Tree};
use crate::value::Value;

/// Most nodes one tree may expand to (guards against exponential subtree fan-out).
pub const MAX_NODES: usize = 100_000;
/// Deepest nesting of the expanded tree (guards the tick recursion).
pub const MAX_TREE_DEPTH: usize = 256;

/// Where a node is being built: its tree, parent, path and depth.
pub(super) struct Place<'p> {
    pub decl: &'p TreeDecl,
    pub parent: Option<u32>,
    pub path: String,
    pub depth: usize,
}

/// Builds one tree (the given root tree and everything it uses).
pub(crate) struct Compiler<'a, W: ?Sized> {
    pub(super) registry: &'a Registry<W>,
    pub(super) trees: &'a HashMap<&'a str, &'a TreeDecl>,
    pub(super) sources: &'a Sources,
    /// Where the files a tree's paths name are looked for.
    pub(super) provider: &'a dyn SourceProvider,
    pub diags: Vec<Diagnostic>,
    pub(super) nodes: Vec<Node>,
    pub(super) children: Vec<u32>,
    pub(super) leaves: Vec<Box<dyn Leaf<W>>>,
    pub(super) switch_cases: Vec<Vec<Value>>,
    pub(super) info: Vec<NodeInfo>,
    pub(super) bb: Blackboard,
    pub(super) uses: Vec<SlotUse>,
    pub(super) stack: Vec<&'a str>,
    pub(super) instances: HashMap<&'a str, u32>,
    pub(super) overflow: bool,
    /// Name comparisons left for suggestions, shared by every tree of the load.
    pub(super) budget: &'a Cell<usize>,
}

impl<'a, W: ?Sized> Compiler<'a, W> {
    pub fn new(
        registry: &'a Registry<W>,
        trees: &'a HashMap<&'a str, &'a TreeDecl>,
        sources: &'a Sources,
        provider: &'a dyn SourceProvider,
        budget: &'a Cell<usize>,
    ) -> Self {
        Compiler {
            budget,
            registry,
            trees,
            sources,
            provider,
            diags: Vec::new(),
            nodes: Vec::new(),
            children: Vec::new(),
            leaves: Vec::new(),
            switch_cases: Vec::new(),
            info: Vec::new(),
            bb: Blackboard::default(),
            uses: Vec::new(),
            stack: Vec::new(),
            instances: HashMap::new(),
            overflow: false,
        }
    }

    pub(super) fn error(
        &mut self,
        code: &'static str,
        file: FileId,
        span: Range<usize>,
        msg: impl Into<String>,
    ) {
        self.diags.push(Diagnostic::error(code, file, span, msg));
    }

    pub(super) fn error_help(
        &mut self,
        code: &'static str,
        file: FileId,
        span: Range<usize>,
        msg: impl Into<String>,
        help: Option<String>,
    ) {
        self.diags
            .push(Diagnostic::error(code, file, span, msg).with_help_opt(help));
    }

    /// Build tree `name` as a root. `warn_unwritten`: report keys read but never written.
    /// Returns the tree (if there were no errors), the findings and the number of nodes made.
    pub fn build(
        mut self,
        name: &'a str,
        warn_unwritten: bool,
    ) -> (Option<Tree<W>>, Vec<Diagnostic>, usize) {
        let Some(decl) = self.trees.get(name).copied() else {
            return (None, self.diags, 0);
        };
        let mut scope = Scope::new(String::new(), None);
        self.stack.push(name);
        self.declare_port_types(decl, &mut scope);
        let root = decl.root.as_ref().and_then(|r| {
            self.node(
                r,
                Place {
                    decl,
                    parent: None,
                    path: format!("{name}/{}", Self::label(r)),
                    depth: 0,
                },
                &mut scope,
            )
        });
        self.initials(decl, &mut scope);
        self.stack.pop();
        for (k, s) in &scope.keys {
            self.bb.set_root_key(k.clone(), *s);
        }
        if warn_unwritten {
            self.unwritten_warnings();
        }
        let ok = root.is_some() && !self.diags.iter().any(|d| d.severity == Severity::Error);
        let made = self.nodes.len();
        let tree = ok.then(|| {
            let parts = Parts {
                nodes: self.nodes,
                children: self.children,
                leaves: self.leaves,
                switch_cases: self.switch_cases,
                info: self.info,
                bb: self.bb,
            };
            Tree::from_parts(parts, name.to_string(), decl.doc.clone())
        });
        (tree, self.diags, made)
    }

    fn unwritten_warnings(&mut self) {
        for u in &self.uses {
            if u.written {
                continue;
            }
            if let Some((file, span)) = u.reads.first() {
                let key = u.describe();
                self.diags.push(
                    Diagnostic::warning("unwritten-key", *file, span.clone(), format!("{key} is read here but no node writes it and it has no initial value"))
                        .with_help("give it a value in the tree's `blackboard: {..}`, declare it as an in-port in its `ports: {..}`, remap it from the caller, or connect an output port to it"),
                );
            }
        }
    }

    pub(super) fn push(
        &mut self,
        op: Op,
        kind: NodeKind,
        type_name: &str,
        spec: &NodeSpec,
        at: &Place,
    ) -> u32 {
        let decl = at.decl;
        let id = self.nodes.len() as u32;
        self.nodes.push(Node {
            op,
            status: NodeStatus::Idle,
            first: 0,
            len: 0,
            idx: 0,
            count: 0,
            since: Duration::ZERO,
            is_async: false,
        });
        self.info.push(NodeInfo {
            path: at.path.clone(),
            type_name: type_name.to_string(),
            kind,
            name: spec.name.clone(),
            parent: at.parent.map(NodeId),
            children: Vec::new(),
            tree: decl.name.clone(),
            location: self.sources.location(decl.file, &spec.span),
            params: Vec::new(),
        });
        id
    }

    pub(super) fn set_children(&mut self, id: u32, kids: &[u32]) {
        let any_async = kids.iter().any(|k| self.nodes[*k as usize].is_async);
        let n = &mut self.nodes[id as usize];
        n.first = self.children.len() as u32;
        n.len = kids.len() as u32;
        n.is_async |= any_async;
        self.children.extend_from_slice(kids);
        self.info[id as usize].children = kids.iter().map(|k| NodeId(*k)).collect();
    }

    pub(super) fn label(spec: &NodeSpec) -> &str {
        if let Some(n) = &spec.name {
            return n;
        }
        match &spec.kind {
            SpecKind::Control(ck, _) => ck.name(),
            SpecKind::Parallel { .. } => "Parallel",
            SpecKind::Switch { .. } => "Switch",
            SpecKind::Decorator(d, _) => d.name(),
            SpecKind::Repeat { .. } => "Repeat",
            SpecKind::Leaf { type_name, .. } => &type_name.name,
            SpecKind::SubTree { tree, .. } => &tree.name,
            SpecKind::Invalid(_) => "?",
        }
    }

    pub(super) fn kids(
        &mut self,
        specs: &[&NodeSpec],
        at: &Place,
        parent: u32,
        scope: &mut Scope,
    ) -> Option<Vec<u32>> {
        let mut out = Vec::with_capacity(specs.len());
        let mut ok = true;
        for (i, s) in specs.iter().enumerate() {
            let seg = if specs.len() > 1 && s.name.is_none() {
                format!("{}[{i}]", Self::label(s))
            } else {
                Self::label(s).to_string()
            };
            let place = Place {
                decl: at.decl,
                parent: Some(parent),
                path: format!("{}/{seg}", at.path),
                depth: at.depth + 1,
            };
            match self.node(s, place, scope) {
                Some(id) => out.push(id),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }
}
