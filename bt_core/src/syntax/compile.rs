//! From file models to a runnable [`Tree`]: expansion of subtrees, scopes, port binding,
//! type inference of blackboard keys, and every semantic check.

use std::cell::Cell;
use std::collections::{HashMap, HashSet};
use std::ops::Range;
use std::time::Duration;

use super::ast::{Ast, AstKind, Ident};
use super::diagnostic::Diagnostic;
use super::model::{ControlKind, DecoratorKind, NodeSpec, SpecKind, TreeDecl};
use super::palette::BUILTIN_SYNTAX;
use super::source::{FileId, Sources};
use super::suggest::{closest, did_you_mean_within};
use crate::blackboard::{Blackboard, SlotId};
use crate::duration::{format_duration, parse_duration};
use crate::leaf::Leaf;
use crate::manifest::{NodeKind, PortSpec};
use crate::ports::{Binding, PortBindings};
use crate::registry::Registry;
use crate::status::NodeStatus;
use crate::tree::{Node, NodeId, NodeInfo, Op, Parts, Tree};
use crate::value::{PortType, Value};

/// Most nodes one tree may expand to (guards against exponential subtree fan-out).
pub const MAX_NODES: usize = 100_000;
/// Deepest nesting of the expanded tree (guards the tick recursion).
pub const MAX_TREE_DEPTH: usize = 256;

/// What is known about how a blackboard slot is used.
#[derive(Default)]
struct SlotUse {
    typed_at: Option<(FileId, Range<usize>, String)>,
    reads: Vec<(FileId, Range<usize>)>,
    written: bool,
}

/// Where a node is being built: its tree, parent, path and depth.
struct Place<'p> {
    decl: &'p TreeDecl,
    parent: Option<u32>,
    path: String,
    depth: usize,
}

/// The keys of one tree instance.
struct Scope {
    keys: HashMap<String, SlotId>,
    /// Keys the SubTree that made this scope maps onto parent slots (or literal values).
    remapped: HashMap<String, SlotId>,
    prefix: String,
}

impl Scope {
    fn new(prefix: String) -> Self {
        Scope {
            keys: HashMap::new(),
            remapped: HashMap::new(),
            prefix,
        }
    }
}

/// Builds one tree (the given root tree and everything it uses).
pub(crate) struct Compiler<'a, W> {
    registry: &'a Registry<W>,
    trees: &'a HashMap<&'a str, &'a TreeDecl>,
    sources: &'a Sources,
    pub diags: Vec<Diagnostic>,
    nodes: Vec<Node>,
    children: Vec<u32>,
    leaves: Vec<Box<dyn Leaf<W>>>,
    switch_cases: Vec<Vec<Value>>,
    info: Vec<NodeInfo>,
    bb: Blackboard,
    uses: Vec<SlotUse>,
    stack: Vec<&'a str>,
    instances: HashMap<&'a str, u32>,
    overflow: bool,
    /// Name comparisons left for suggestions, shared by every tree of the load.
    budget: &'a Cell<usize>,
}

/// `"{key}"` → `Some(Ok(key))`; a malformed reference → `Some(Err(..))`; anything else → `None`.
fn key_ref(ast: &Ast) -> Option<Result<&str, String>> {
    let AstKind::Str(s) = &ast.kind else {
        return None;
    };
    let inner = s.strip_prefix('{')?.strip_suffix('}')?;
    let valid = inner
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && inner
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '-'));
    Some(if valid {
        Ok(inner)
    } else {
        Err(format!(
            "`{s}` is not a valid blackboard key: use letters, digits, `_`, `.` or `-`, starting with a letter"
        ))
    })
}

/// "a duration such as \"500ms\"", "a float", … for messages.
fn expectation(ty: PortType) -> String {
    match ty {
        PortType::Duration => "a duration such as \"500ms\"".into(),
        PortType::Int => "an integer".into(),
        PortType::Any => "a value".into(),
        PortType::FloatList => "a list of numbers such as [0.1, 0.2]".into(),
        t => format!("a {t}"),
    }
}

/// A literal in the file as a value of the expected type.
fn literal(ast: &Ast, ty: PortType) -> Result<Value, String> {
    if let PortType::Custom(name) = ty {
        return Err(format!(
            "a {name} cannot be written as a literal; connect the port to a blackboard key such as \"{{key}}\""
        ));
    }
    let v = match (&ast.kind, ty) {
        (AstKind::Str(s), PortType::Duration) => Value::Duration(parse_duration(s)?),
        (AstKind::Str(s), _) => Value::Str(s.as_str().into()),
        (AstKind::Int(i), _) => Value::Int(*i),
        (AstKind::Float(f), _) => Value::Float(*f),
        (AstKind::Bool(b), _) => Value::Bool(*b),
        (AstKind::List(items), _) => {
            let nums: Option<Vec<f64>> = items
                .iter()
                .map(|a| match a.kind {
                    AstKind::Int(i) => Some(i as f64),
                    AstKind::Float(f) => Some(f),
                    _ => None,
                })
                .collect();
            Value::FloatList(nums.ok_or("a list literal must hold numbers only")?.into())
        }
        (k, _) => {
            return Err(format!(
                "expected {}, found {}",
                expectation(ty),
                k.describe()
            ));
        }
    };
    let found = v.port_type();
    v.coerce(ty)
        .map_err(|v| format!("expected {}, found {v} ({found})", expectation(ty)))
}

impl<'a, W> Compiler<'a, W> {
    pub fn new(
        registry: &'a Registry<W>,
        trees: &'a HashMap<&'a str, &'a TreeDecl>,
        sources: &'a Sources,
        budget: &'a Cell<usize>,
    ) -> Self {
        Compiler {
            budget,
            registry,
            trees,
            sources,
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

    fn error(
        &mut self,
        code: &'static str,
        file: FileId,
        span: Range<usize>,
        msg: impl Into<String>,
    ) {
        self.diags.push(Diagnostic::error(code, file, span, msg));
    }

    fn error_help(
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
        let mut scope = Scope::new(String::new());
        self.stack.push(name);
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
        let ok = root.is_some()
            && !self
                .diags
                .iter()
                .any(|d| d.severity == super::Severity::Error);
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
        for (i, u) in self.uses.iter().enumerate() {
            if u.written {
                continue;
            }
            if let Some((file, span)) = u.reads.first() {
                let key = self.bb.slot_name(SlotId(i as u32)).to_string();
                self.diags.push(
                    Diagnostic::warning("unwritten-key", *file, span.clone(), format!("blackboard key `{key}` is read here but no node writes it and it has no initial value"))
                        .with_help("give it a value in the tree's `blackboard: {..}`, remap it from the caller, or connect an output port to it"),
                );
            }
        }
    }

    fn slot(&mut self, scope: &mut Scope, key: &str) -> SlotId {
        if let Some(s) = scope.keys.get(key) {
            return *s;
        }
        let s = match scope.remapped.get(key) {
            Some(s) => *s,
            None => {
                self.uses.push(SlotUse::default());
                self.bb
                    .add_slot(format!("{}{key}", scope.prefix), PortType::Any)
            }
        };
        scope.keys.insert(key.to_string(), s);
        s
    }

    /// Record a port's use of a slot and unify its type.
    fn use_slot(
        &mut self,
        slot: SlotId,
        spec: &PortSpec,
        file: FileId,
        span: Range<usize>,
        node: &str,
    ) {
        let u = &mut self.uses[slot.0 as usize];
        if spec.direction.reads() {
            u.reads.push((file, span.clone()));
        }
        if spec.direction.writes() {
            u.written = true;
        }
        self.unify(
            slot,
            spec.ty,
            file,
            span,
            format!("port `{}` of {node}", spec.name),
        );
    }

    fn unify(
        &mut self,
        slot: SlotId,
        ty: PortType,
        file: FileId,
        span: Range<usize>,
        user: String,
    ) {
        if ty == PortType::Any {
            return;
        }
        let current = self.bb.slots()[slot.0 as usize].ty;
        if current == PortType::Any {
            self.bb.set_type(slot, ty);
            self.uses[slot.0 as usize].typed_at = Some((file, span, user));
        } else if current != ty {
            let key = self.bb.slot_name(slot).to_string();
            let first = match &self.uses[slot.0 as usize].typed_at {
                Some((f, s, who)) => format!(" by {who} at {}", self.sources.location(*f, s)),
                None => String::new(),
            };
            self.error(
                "key-type",
                file,
                span,
                format!(
                    "blackboard key `{key}` is used as a {ty} by {user}, but as a {current}{first}"
                ),
            );
        }
    }

    fn initials(&mut self, decl: &TreeDecl, scope: &mut Scope) {
        for (key, _key_span, ast) in &decl.blackboard {
            let remapped = scope.remapped.contains_key(key);
            let slot = self.slot(scope, key);
            let ty = self.bb.slots()[slot.0 as usize].ty;
            match literal(ast, ty) {
                // A value the caller passes wins over the subtree's own default.
                Ok(_) if remapped => {}
                Ok(v) => {
                    self.unify(
                        slot,
                        v.port_type(),
                        decl.file,
                        ast.span.clone(),
                        format!("the initial value of `{key}`"),
                    );
                    self.bb.set_initial(slot, v);
                    self.uses[slot.0 as usize].written = true;
                }
                Err(e) => {
                    // The key has a value, just a wrong one: no "never written" warning too.
                    self.uses[slot.0 as usize].written = true;
                    self.error(
                        "port-type",
                        decl.file,
                        ast.span.clone(),
                        format!("initial value of `{key}`: {e}"),
                    )
                }
            }
        }
    }

    fn push(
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

    fn set_children(&mut self, id: u32, kids: &[u32]) {
        let any_async = kids.iter().any(|k| self.nodes[*k as usize].is_async);
        let n = &mut self.nodes[id as usize];
        n.first = self.children.len() as u32;
        n.len = kids.len() as u32;
        n.is_async |= any_async;
        self.children.extend_from_slice(kids);
        self.info[id as usize].children = kids.iter().map(|k| NodeId(*k)).collect();
    }

    fn label(spec: &NodeSpec) -> &str {
        if let Some(n) = &spec.name {
            return n;
        }
        match &spec.kind {
            SpecKind::Control(ck, _) => control_name(*ck),
            SpecKind::Parallel { .. } => "Parallel",
            SpecKind::Switch { .. } => "Switch",
            SpecKind::Decorator(d, _) => decorator_name(d),
            SpecKind::Leaf { type_name, .. } => &type_name.name,
            SpecKind::SubTree { tree, .. } => &tree.name,
            SpecKind::Invalid => "?",
        }
    }

    fn kids(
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

    fn node(&mut self, spec: &NodeSpec, at: Place, scope: &mut Scope) -> Option<u32> {
        let (decl, depth) = (at.decl, at.depth);
        if depth > MAX_TREE_DEPTH || self.nodes.len() >= MAX_NODES {
            if !self.overflow {
                self.overflow = true;
                let what = if depth > MAX_TREE_DEPTH {
                    format!("nests deeper than {MAX_TREE_DEPTH} levels")
                } else {
                    format!("expands to more than {MAX_NODES} nodes")
                };
                self.error(
                    "too-large",
                    decl.file,
                    spec.span.clone(),
                    format!("the tree {what} here (subtrees expanded)"),
                );
            }
            return None;
        }
        let file = decl.file;
        match &spec.kind {
            SpecKind::Invalid => None,
            SpecKind::Control(ck, children) => {
                let op = match ck {
                    ControlKind::Sequence => Op::Sequence,
                    ControlKind::SequenceWithMemory => Op::SequenceWithMemory,
                    ControlKind::ReactiveSequence => Op::ReactiveSequence,
                    ControlKind::Fallback => Op::Fallback,
                    ControlKind::ReactiveFallback => Op::ReactiveFallback,
                    ControlKind::IfThenElse => Op::IfThenElse,
                    ControlKind::WhileDoElse => Op::WhileDoElse,
                };
                let id = self.push(op, NodeKind::Control, control_name(*ck), spec, &at);
                let refs: Vec<&NodeSpec> = children.iter().collect();
                let kids = self.kids(&refs, &at, id, scope)?;
                self.set_children(id, &kids);
                if matches!(
                    ck,
                    ControlKind::ReactiveSequence | ControlKind::ReactiveFallback
                ) {
                    self.check_reactive(&kids, file, spec, control_name(*ck));
                }
                Some(id)
            }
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
            SpecKind::Switch {
                key,
                cases,
                default,
            } => self.switch(spec, key, cases, default.as_deref(), at, scope),
            SpecKind::Decorator(dk, child) => {
                let (op, own_async) = match *dk {
                    DecoratorKind::Inverter => (Op::Inverter, false),
                    DecoratorKind::ForceSuccess => (Op::ForceSuccess, false),
                    DecoratorKind::ForceFailure => (Op::ForceFailure, false),
                    DecoratorKind::Retry(n) => (Op::Retry(n), false),
                    DecoratorKind::Repeat(n) => (Op::Repeat(n), false),
                    DecoratorKind::Timeout(d) => (Op::Timeout(d), false),
                    DecoratorKind::Delay(d) => (Op::Delay(d), !d.is_zero()),
                    DecoratorKind::RunOnce => (Op::RunOnce, false),
                    DecoratorKind::KeepRunningUntilFailure => (Op::KeepRunningUntilFailure, true),
                };
                let id = self.push(op, NodeKind::Decorator, decorator_name(dk), spec, &at);
                self.nodes[id as usize].is_async = own_async;
                self.info[id as usize].params = match *dk {
                    DecoratorKind::Retry(n) => vec![("attempts".into(), n.to_string())],
                    DecoratorKind::Repeat(n) => vec![("times".into(), n.to_string())],
                    DecoratorKind::Timeout(d) | DecoratorKind::Delay(d) => {
                        vec![("duration".into(), format_duration(d))]
                    }
                    _ => Vec::new(),
                };
                let kids = self.kids(&[child.as_ref()], &at, id, scope)?;
                self.set_children(id, &kids);
                Some(id)
            }
            SpecKind::Leaf {
                kind,
                type_name,
                ports,
            } => self.leaf(spec, *kind, type_name, ports, at, scope),
            SpecKind::SubTree { tree, remap } => self.subtree(spec, tree, remap, at, scope),
        }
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

    fn leaf(
        &mut self,
        spec: &NodeSpec,
        kind: NodeKind,
        type_name: &Ident,
        ports: &[(Ident, Ast)],
        at: Place,
        scope: &mut Scope,
    ) -> Option<u32> {
        let file = at.decl.file;
        let registry = self.registry;
        let what = if kind == NodeKind::Condition {
            "condition"
        } else {
            "action"
        };
        let Some(nt) = registry.get(&type_name.name) else {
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
            return None;
        };
        let m = &nt.manifest;
        let before = self.diags.len();
        if m.kind != kind {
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
        let mut bindings: Vec<(&'static str, Binding)> = Vec::with_capacity(m.ports.len());
        let mut params = Vec::new();
        let mut misspelt: Vec<&str> = Vec::new();
        for (pname, ast) in ports {
            let Some(ps) = m.find_port(&pname.name) else {
                let known: Vec<&str> = m.ports.iter().map(|p| p.name).collect();
                let close = closest(&pname.name, known.iter().copied());
                misspelt.extend(close);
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
            params.push((ps.name.to_string(), source_text(ast)));
            match key_ref(ast) {
                Some(Ok(key)) => {
                    let slot = self.slot(scope, key);
                    self.use_slot(slot, ps, file, ast.span.clone(), m.name);
                    bindings.push((ps.name, Binding::Slot(slot)));
                }
                Some(Err(e)) => self.error("bad-key", file, ast.span.clone(), e),
                None if ps.direction.writes() => self.error(
                    "port-direction",
                    file,
                    ast.span.clone(),
                    format!("port `{}` of `{}` is an output: it needs a blackboard key such as \"{{{}}}\", not a literal", ps.name, m.name, ps.name),
                ),
                None => match literal(ast, ps.ty) {
                    Ok(v) => bindings.push((ps.name, Binding::Literal(v))),
                    Err(e) => self.error("port-type", file, ast.span.clone(), format!("port `{}` of `{}`: {e}", ps.name, m.name)),
                },
            }
        }
        for ps in &m.ports {
            if ports.iter().any(|(n, _)| n.name == ps.name) {
                continue;
            }
            match &ps.default {
                Some(d) => bindings.push((ps.name, Binding::Literal(d.clone()))),
                // A misspelt port already has its error, with the right name as help.
                None if ps.required && !misspelt.contains(&ps.name) => self.error(
                    "missing-port",
                    file,
                    type_name.span.clone(),
                    format!(
                        "`{}` is missing required port `{}` ({}: {})",
                        m.name, ps.name, ps.ty, ps.doc
                    ),
                ),
                None => bindings.push((ps.name, Binding::Unset)),
            }
        }
        let index = self.leaves.len() as u32;
        let id = self.push(
            Op::Leaf {
                index,
                kind: m.kind,
            },
            m.kind,
            m.name,
            spec,
            &at,
        );
        self.nodes[id as usize].is_async = m.is_async;
        self.info[id as usize].params = params;
        if self.diags.len() > before {
            return None;
        }
        match (nt.factory)(&PortBindings {
            manifest: m,
            bindings: &bindings,
        }) {
            Ok(leaf) => self.leaves.push(leaf),
            Err(e) => {
                // A refused port value is pointed at where the file writes it.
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
                return None;
            }
        }
        Some(id)
    }

    fn subtree(
        &mut self,
        spec: &NodeSpec,
        tree: &Ident,
        remap: &[(Ident, Ast)],
        at: Place,
        scope: &mut Scope,
    ) -> Option<u32> {
        let file = at.decl.file;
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
        let n = self.instances.entry(sub_name).or_insert(0);
        *n += 1;
        let mut inner = Scope::new(format!("{sub_name}#{n}/"));
        let mut literals = Vec::new();
        for (key, ast) in remap {
            match key_ref(ast) {
                Some(Ok(parent_key)) => {
                    let s = self.slot(scope, parent_key);
                    inner.remapped.insert(key.name.clone(), s);
                }
                Some(Err(e)) => self.error("bad-key", file, ast.span.clone(), e),
                None => literals.push((key, ast)),
            }
        }
        for (key, _) in &literals {
            let s = self.slot(&mut inner, &key.name);
            inner.keys.remove(&key.name);
            inner.remapped.insert(key.name.clone(), s);
        }
        let id = self.push(Op::SubTree, NodeKind::SubTree, "SubTree", spec, &at);
        self.info[id as usize].params = remap
            .iter()
            .map(|(k, a)| (k.name.clone(), source_text(a)))
            .collect();
        self.stack.push(sub_name);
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
                match literal(ast, ty) {
                    Ok(v) => {
                        self.bb.set_initial(slot, v);
                        self.uses[slot.0 as usize].written = true;
                    }
                    Err(e) => self.error(
                        "port-type",
                        file,
                        ast.span.clone(),
                        format!("`{}` of tree `{sub_name}`: {e}", key.name),
                    ),
                }
            }
        }
        let root = root?;
        self.set_children(id, &[root]);
        Some(id)
    }
}

/// How a port value was written, for graphs and reports.
fn source_text(ast: &Ast) -> String {
    match &ast.kind {
        AstKind::Str(s) => s.clone(),
        AstKind::Int(i) => i.to_string(),
        AstKind::Float(f) => format!("{f:?}"),
        AstKind::Bool(b) => b.to_string(),
        AstKind::List(items) => format!(
            "[{}]",
            items.iter().map(source_text).collect::<Vec<_>>().join(", ")
        ),
        k => k.describe(),
    }
}

fn control_name(ck: ControlKind) -> &'static str {
    match ck {
        ControlKind::Sequence => "Sequence",
        ControlKind::SequenceWithMemory => "SequenceWithMemory",
        ControlKind::ReactiveSequence => "ReactiveSequence",
        ControlKind::Fallback => "Fallback",
        ControlKind::ReactiveFallback => "ReactiveFallback",
        ControlKind::IfThenElse => "IfThenElse",
        ControlKind::WhileDoElse => "WhileDoElse",
    }
}

fn decorator_name(d: &DecoratorKind) -> &'static str {
    match d {
        DecoratorKind::Inverter => "Inverter",
        DecoratorKind::ForceSuccess => "ForceSuccess",
        DecoratorKind::ForceFailure => "ForceFailure",
        DecoratorKind::Retry(_) => "Retry",
        DecoratorKind::Repeat(_) => "Repeat",
        DecoratorKind::Timeout(_) => "Timeout",
        DecoratorKind::Delay(_) => "Delay",
        DecoratorKind::RunOnce => "RunOnce",
        DecoratorKind::KeepRunningUntilFailure => "KeepRunningUntilFailure",
    }
}

/// Names of trees used as SubTrees anywhere in these declarations.
pub(crate) fn referenced_trees<'a>(decls: impl Iterator<Item = &'a TreeDecl>) -> HashSet<&'a str> {
    fn walk<'a>(n: &'a NodeSpec, out: &mut HashSet<&'a str>) {
        match &n.kind {
            SpecKind::Control(_, c) | SpecKind::Parallel { children: c, .. } => {
                c.iter().for_each(|c| walk(c, out))
            }
            SpecKind::Switch { cases, default, .. } => {
                cases.iter().for_each(|(_, c)| walk(c, out));
                if let Some(d) = default {
                    walk(d, out);
                }
            }
            SpecKind::Decorator(_, c) => walk(c, out),
            SpecKind::SubTree { tree, .. } => {
                out.insert(tree.name.as_str());
            }
            SpecKind::Leaf { .. } | SpecKind::Invalid => {}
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
