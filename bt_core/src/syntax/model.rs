//! The structure of a tree file, read from its RON value with every mistake collected.

use std::collections::HashSet;
use std::ops::Range;
use std::time::Duration;

use super::ast::{Ast, AstKind, Ident};
use super::diagnostic::Diagnostic;
use super::palette::BUILTIN_SYNTAX;
use super::source::FileId;
use super::suggest::did_you_mean;
use crate::duration::parse_duration;
use crate::manifest::NodeKind;

/// A tree file: includes, optional main tree, named trees.
#[derive(Debug, Default)]
pub struct FileModel {
    /// Included paths, relative to this file.
    pub includes: Vec<(String, Range<usize>)>,
    /// The tree `run` starts.
    pub main: Option<(String, Range<usize>)>,
    /// Trees in file order.
    pub trees: Vec<TreeDecl>,
}

/// One named tree.
#[derive(Debug)]
pub struct TreeDecl {
    /// Its name.
    pub name: String,
    /// Span of the name.
    pub name_span: Range<usize>,
    /// File it is in.
    pub file: FileId,
    /// Documentation.
    pub doc: String,
    /// Initial blackboard values of its scope.
    pub blackboard: Vec<(String, Range<usize>, Ast)>,
    /// The root node (None if it was missing or invalid).
    pub root: Option<NodeSpec>,
}

/// A node as written.
#[derive(Debug)]
pub struct NodeSpec {
    /// Span of the whole node.
    pub span: Range<usize>,
    /// Name given with `Named`.
    pub name: Option<String>,
    /// What it is.
    pub kind: SpecKind,
}

/// Controls whose only parameter is their children.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControlKind {
    /// Sequence.
    Sequence,
    /// SequenceWithMemory.
    SequenceWithMemory,
    /// ReactiveSequence.
    ReactiveSequence,
    /// Fallback.
    Fallback,
    /// ReactiveFallback.
    ReactiveFallback,
    /// IfThenElse.
    IfThenElse,
    /// WhileDoElse.
    WhileDoElse,
}

/// Decorators with their parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DecoratorKind {
    /// Inverter.
    Inverter,
    /// ForceSuccess.
    ForceSuccess,
    /// ForceFailure.
    ForceFailure,
    /// Retry(n).
    Retry(u32),
    /// Repeat(n).
    Repeat(u32),
    /// Timeout(d).
    Timeout(Duration),
    /// Delay(d).
    Delay(Duration),
    /// RunOnce.
    RunOnce,
    /// KeepRunningUntilFailure.
    KeepRunningUntilFailure,
}

/// The kinds of node a file can hold.
#[derive(Debug)]
pub enum SpecKind {
    /// Sequence, Fallback, … with children.
    Control(ControlKind, Vec<NodeSpec>),
    /// Parallel with optional thresholds (value, span).
    Parallel {
        success: Option<(u32, Range<usize>)>,
        failure: Option<(u32, Range<usize>)>,
        children: Vec<NodeSpec>,
    },
    /// Switch on a key.
    Switch {
        key: (String, Range<usize>),
        cases: Vec<(Ast, NodeSpec)>,
        default: Option<Box<NodeSpec>>,
    },
    /// A decorator and its child.
    Decorator(DecoratorKind, Box<NodeSpec>),
    /// An action or condition of a registered type.
    Leaf {
        kind: NodeKind,
        type_name: Ident,
        ports: Vec<(Ident, Ast)>,
    },
    /// A reference to another tree.
    SubTree {
        tree: Ident,
        remap: Vec<(Ident, Ast)>,
    },
    /// Something already reported as an error; kept so siblings are still checked.
    Invalid,
}

/// Reads a file's AST into a [`FileModel`], pushing every problem into `diags`.
pub struct ModelReader<'a> {
    /// File being read.
    pub file: FileId,
    /// Collected problems.
    pub diags: &'a mut Vec<Diagnostic>,
    /// Leaf type names, for suggestions when a leaf is written as if it were a control.
    pub leaf_names: &'a [&'a str],
}

const FILE_FIELDS: &[&str] = &["include", "main", "trees"];
const TREE_FIELDS: &[&str] = &["doc", "blackboard", "root"];

impl ModelReader<'_> {
    fn error(&mut self, code: &'static str, span: Range<usize>, msg: impl Into<String>) {
        self.diags
            .push(Diagnostic::error(code, self.file, span, msg));
    }

    fn error_help(
        &mut self,
        code: &'static str,
        span: Range<usize>,
        msg: impl Into<String>,
        help: Option<String>,
    ) {
        self.diags
            .push(Diagnostic::error(code, self.file, span, msg).with_help_opt(help));
    }

    /// Read the top-level `TreeFile(..)`.
    pub fn file(&mut self, ast: &Ast) -> FileModel {
        let mut model = FileModel::default();
        let AstKind::Struct(name, fields) = &ast.kind else {
            self.error(
                "file-shape",
                ast.span.clone(),
                format!(
                    "expected `TreeFile(include: [..], main: \"..\", trees: {{..}})`, found {}",
                    ast.kind.describe()
                ),
            );
            return model;
        };
        if let Some(n) = name.as_ref().filter(|n| n.name != "TreeFile") {
            self.error(
                "file-shape",
                n.span.clone(),
                format!("expected `TreeFile(..)`, found `{}(..)`", n.name),
            );
        }
        let mut seen_trees = false;
        for (field, value) in fields {
            match field.name.as_str() {
                "include" => match &value.kind {
                    AstKind::List(items) => {
                        for it in items {
                            match &it.kind {
                                AstKind::Str(s) => {
                                    model.includes.push((s.clone(), it.span.clone()))
                                }
                                k => self.error(
                                    "file-shape",
                                    it.span.clone(),
                                    format!("expected a file path string, found {}", k.describe()),
                                ),
                            }
                        }
                    }
                    k => self.error(
                        "file-shape",
                        value.span.clone(),
                        format!("`include` expects a list of paths, found {}", k.describe()),
                    ),
                },
                "main" => match &value.kind {
                    AstKind::Str(s) => model.main = Some((s.clone(), value.span.clone())),
                    k => self.error(
                        "file-shape",
                        value.span.clone(),
                        format!("`main` expects a tree name string, found {}", k.describe()),
                    ),
                },
                "trees" => {
                    seen_trees = true;
                    self.trees(value, &mut model);
                }
                other => self.error_help(
                    "file-shape",
                    field.span.clone(),
                    format!(
                        "unknown field `{other}` of TreeFile; expected one of include, main, trees"
                    ),
                    did_you_mean(other, FILE_FIELDS.iter().copied()),
                ),
            }
        }
        if !seen_trees {
            self.error(
                "file-shape",
                ast.span.start..ast.span.start + 8.min(ast.span.len()),
                "TreeFile has no `trees: {..}` field",
            );
        }
        model
    }

    fn trees(&mut self, value: &Ast, model: &mut FileModel) {
        let AstKind::Map(entries) = &value.kind else {
            self.error(
                "file-shape",
                value.span.clone(),
                format!(
                    "`trees` expects a map of name: Tree(..), found {}",
                    value.kind.describe()
                ),
            );
            return;
        };
        for (k, v) in entries {
            let AstKind::Str(name) = &k.kind else {
                self.error(
                    "file-shape",
                    k.span.clone(),
                    format!("a tree name must be a string, found {}", k.kind.describe()),
                );
                continue;
            };
            model.trees.push(self.tree(name, k.span.clone(), v));
        }
    }

    fn tree(&mut self, name: &str, name_span: Range<usize>, v: &Ast) -> TreeDecl {
        let mut decl = TreeDecl {
            name: name.to_string(),
            name_span,
            file: self.file,
            doc: String::new(),
            blackboard: Vec::new(),
            root: None,
        };
        let AstKind::Struct(tag, fields) = &v.kind else {
            self.error(
                "file-shape",
                v.span.clone(),
                format!(
                    "expected `Tree(doc: \"..\", blackboard: {{..}}, root: ..)`, found {}",
                    v.kind.describe()
                ),
            );
            return decl;
        };
        if let Some(t) = tag.as_ref().filter(|t| t.name != "Tree") {
            self.error(
                "file-shape",
                t.span.clone(),
                format!("expected `Tree(..)`, found `{}(..)`", t.name),
            );
        }
        let mut has_root = false;
        for (field, value) in fields {
            match field.name.as_str() {
                "doc" => match &value.kind {
                    AstKind::Str(s) => decl.doc = s.clone(),
                    k => self.error(
                        "file-shape",
                        value.span.clone(),
                        format!("`doc` expects a string, found {}", k.describe()),
                    ),
                },
                "blackboard" => match &value.kind {
                    AstKind::Map(entries) => {
                        // A set, not a scan of the keys so far: 100k keys stay linear.
                        let mut seen = HashSet::new();
                        for (k, v) in entries {
                            match &k.kind {
                                AstKind::Str(key) if !seen.insert(key.as_str()) => self.error(
                                    "duplicate",
                                    k.span.clone(),
                                    format!("blackboard key `{key}` is given twice"),
                                ),
                                AstKind::Str(key) => {
                                    decl.blackboard
                                        .push((key.clone(), k.span.clone(), v.clone()))
                                }
                                kk => self.error(
                                    "file-shape",
                                    k.span.clone(),
                                    format!(
                                        "a blackboard key must be a string, found {}",
                                        kk.describe()
                                    ),
                                ),
                            }
                        }
                    }
                    k => self.error(
                        "file-shape",
                        value.span.clone(),
                        format!(
                            "`blackboard` expects a map of key: value, found {}",
                            k.describe()
                        ),
                    ),
                },
                "root" => {
                    has_root = true;
                    decl.root = Some(self.node(value));
                }
                other => self.error_help(
                    "file-shape",
                    field.span.clone(),
                    format!(
                        "unknown field `{other}` of Tree; expected one of doc, blackboard, root"
                    ),
                    did_you_mean(other, TREE_FIELDS.iter().copied()),
                ),
            }
        }
        if !has_root {
            self.error(
                "file-shape",
                v.span.start..v.span.start + 4.min(v.span.len()),
                format!("tree '{name}' has no `root` node"),
            );
        }
        decl
    }

    fn invalid(span: Range<usize>) -> NodeSpec {
        NodeSpec {
            span,
            name: None,
            kind: SpecKind::Invalid,
        }
    }

    /// Read one node.
    pub fn node(&mut self, ast: &Ast) -> NodeSpec {
        let span = ast.span.clone();
        let (tag, items) = match &ast.kind {
            AstKind::Tuple(Some(tag), items) => (tag, items.as_slice()),
            AstKind::Struct(Some(tag), _) if tag.name == "Parallel" || tag.name == "Switch" => {
                return self.struct_node(ast, tag);
            }
            AstKind::Struct(Some(tag), _) => {
                self.error(
                    "node-shape",
                    tag.span.clone(),
                    format!(
                        "`{}` takes positional arguments, not named fields",
                        tag.name
                    ),
                );
                return Self::invalid(span);
            }
            AstKind::Name(tag) => (tag, &[][..]),
            k => {
                self.error("node-shape", span.clone(), format!("expected a node such as `Sequence([..])` or `Action(\"Name\", {{..}})`, found {}", k.describe()));
                return Self::invalid(span);
            }
        };
        let control = |k| Some(k);
        let ck = match tag.name.as_str() {
            "Sequence" => control(ControlKind::Sequence),
            "SequenceWithMemory" => control(ControlKind::SequenceWithMemory),
            "ReactiveSequence" => control(ControlKind::ReactiveSequence),
            "Fallback" => control(ControlKind::Fallback),
            "ReactiveFallback" => control(ControlKind::ReactiveFallback),
            "IfThenElse" => control(ControlKind::IfThenElse),
            "WhileDoElse" => control(ControlKind::WhileDoElse),
            _ => None,
        };
        if let Some(ck) = ck {
            return self.control(ck, tag, items, span);
        }
        match tag.name.as_str() {
            "Inverter" => self.decorator(tag, items, span, None, |_| Some(DecoratorKind::Inverter)),
            "ForceSuccess" => self.decorator(tag, items, span, None, |_| {
                Some(DecoratorKind::ForceSuccess)
            }),
            "ForceFailure" => self.decorator(tag, items, span, None, |_| {
                Some(DecoratorKind::ForceFailure)
            }),
            "RunOnce" => self.decorator(tag, items, span, None, |_| Some(DecoratorKind::RunOnce)),
            "KeepRunningUntilFailure" => self.decorator(tag, items, span, None, |_| {
                Some(DecoratorKind::KeepRunningUntilFailure)
            }),
            "Retry" => self.decorator(tag, items, span, Some("a number of attempts ≥ 1"), |a| {
                count(a).map(DecoratorKind::Retry)
            }),
            "Repeat" => self.decorator(
                tag,
                items,
                span,
                Some("a number of repetitions ≥ 1"),
                |a| count(a).map(DecoratorKind::Repeat),
            ),
            "Timeout" => {
                self.decorator(tag, items, span, Some("a duration such as \"30s\""), |a| {
                    duration(a).map(DecoratorKind::Timeout)
                })
            }
            "Delay" => self.decorator(
                tag,
                items,
                span,
                Some("a duration such as \"500ms\""),
                |a| duration(a).map(DecoratorKind::Delay),
            ),
            "Action" => self.leaf(NodeKind::Action, tag, items, span),
            "Condition" => self.leaf(NodeKind::Condition, tag, items, span),
            "SubTree" => self.subtree(tag, items, span),
            "Named" => self.named(tag, items, span),
            other => {
                let help = if self.leaf_names.contains(&other) {
                    Some(format!(
                        "`{other}` is a registered leaf: write Action(\"{other}\", {{..}}) or Condition(\"{other}\", {{..}})"
                    ))
                } else {
                    did_you_mean(
                        other,
                        BUILTIN_SYNTAX
                            .iter()
                            .copied()
                            .chain(self.leaf_names.iter().copied()),
                    )
                };
                self.error_help(
                    "unknown-node",
                    tag.span.clone(),
                    format!("unknown node type `{other}`"),
                    help,
                );
                Self::invalid(span)
            }
        }
    }

    fn children(&mut self, list: &Ast) -> Option<Vec<NodeSpec>> {
        match &list.kind {
            AstKind::List(items) => Some(items.iter().map(|a| self.node(a)).collect()),
            _ => None,
        }
    }

    fn control(
        &mut self,
        ck: ControlKind,
        tag: &Ident,
        items: &[Ast],
        span: Range<usize>,
    ) -> NodeSpec {
        let name = &tag.name;
        let (children, list_span) = match items {
            [list] => match self.children(list) {
                Some(c) => (c, list.span.clone()),
                None => {
                    self.error(
                        "node-shape",
                        list.span.clone(),
                        format!(
                            "{name} expects a list of children: {name}([a, b, ..]), found {}",
                            list.kind.describe()
                        ),
                    );
                    return Self::invalid(span);
                }
            },
            _ => {
                self.error("child-count", tag.span.clone(), format!("{name} expects one list of children: {name}([a, b, ..]), found {} arguments", items.len()));
                return Self::invalid(span);
            }
        };
        let n = children.len();
        let bad = match ck {
            ControlKind::IfThenElse => {
                (!(2..=3).contains(&n)).then_some("2 or 3 children (condition, then, else)")
            }
            ControlKind::WhileDoElse => {
                (!(2..=3).contains(&n)).then_some("2 or 3 children (condition, do, else)")
            }
            _ => (n == 0).then_some("at least one child"),
        };
        if let Some(expected) = bad {
            self.error(
                "child-count",
                list_span,
                format!("{name} takes {expected}, found {n}"),
            );
        }
        NodeSpec {
            span,
            name: None,
            kind: SpecKind::Control(ck, children),
        }
    }

    fn decorator(
        &mut self,
        tag: &Ident,
        items: &[Ast],
        span: Range<usize>,
        param: Option<&str>,
        make: impl Fn(Option<&Ast>) -> Option<DecoratorKind>,
    ) -> NodeSpec {
        let name = &tag.name;
        let (arg, child) = match (param, items) {
            (None, [child]) => (None, child),
            (Some(_), [arg, child]) => (Some(arg), child),
            (None, _) => {
                self.error(
                    "child-count",
                    tag.span.clone(),
                    format!(
                        "{name} takes exactly one child: {name}(child), found {} arguments",
                        items.len()
                    ),
                );
                return Self::invalid(span);
            }
            (Some(p), _) => {
                self.error(
                    "child-count",
                    tag.span.clone(),
                    format!(
                        "{name} takes {p} and one child: {name}(arg, child), found {} arguments",
                        items.len()
                    ),
                );
                return Self::invalid(span);
            }
        };
        let child = self.node(child);
        let Some(kind) = make(arg) else {
            let arg = arg
                .map(|a| match a.kind {
                    AstKind::Int(n) => (a.span.clone(), n.to_string()),
                    _ => (a.span.clone(), a.kind.describe()),
                })
                .unwrap_or((tag.span.clone(), "nothing".into()));
            let detail = match (tag.name.as_str(), arg.1.as_str()) {
                ("Timeout" | "Delay", "a string") => " (units: ns, us, ms, s, min, h)".to_string(),
                _ => String::new(),
            };
            self.error(
                "bad-parameter",
                arg.0,
                format!(
                    "{name} expects {}{detail}, found {}",
                    param.unwrap_or("nothing"),
                    arg.1
                ),
            );
            return Self::invalid(span);
        };
        NodeSpec {
            span,
            name: None,
            kind: SpecKind::Decorator(kind, Box::new(child)),
        }
    }

    fn leaf(&mut self, kind: NodeKind, tag: &Ident, items: &[Ast], span: Range<usize>) -> NodeSpec {
        let what = &tag.name;
        let (type_ast, ports_ast) = match items {
            [t] => (t, None),
            [t, p] => (t, Some(p)),
            _ => {
                self.error("node-shape", tag.span.clone(), format!("{what} expects a type name and optional ports: {what}(\"Type\", {{\"port\": value}}), found {} arguments", items.len()));
                return Self::invalid(span);
            }
        };
        let AstKind::Str(type_name) = &type_ast.kind else {
            self.error(
                "node-shape",
                type_ast.span.clone(),
                format!(
                    "{what} expects the node type name as a string, found {}",
                    type_ast.kind.describe()
                ),
            );
            return Self::invalid(span);
        };
        let type_name = Ident {
            name: type_name.clone(),
            span: type_ast.span.clone(),
        };
        let ports = match ports_ast.map(|p| self.string_map(p, "ports")) {
            Some(Some(ports)) => ports,
            Some(None) => return Self::invalid(span),
            None => Vec::new(),
        };
        NodeSpec {
            span,
            name: None,
            kind: SpecKind::Leaf {
                kind,
                type_name,
                ports,
            },
        }
    }

    fn subtree(&mut self, tag: &Ident, items: &[Ast], span: Range<usize>) -> NodeSpec {
        let (name_ast, remap_ast) = match items {
            [t] => (t, None),
            [t, r] => (t, Some(r)),
            _ => {
                self.error("node-shape", tag.span.clone(), format!("SubTree expects a tree name and optional remapping: SubTree(\"name\", {{\"key\": \"{{parent_key}}\"}}), found {} arguments", items.len()));
                return Self::invalid(span);
            }
        };
        let AstKind::Str(tree) = &name_ast.kind else {
            self.error(
                "node-shape",
                name_ast.span.clone(),
                format!(
                    "SubTree expects the tree name as a string, found {}",
                    name_ast.kind.describe()
                ),
            );
            return Self::invalid(span);
        };
        let tree = Ident {
            name: tree.clone(),
            span: name_ast.span.clone(),
        };
        let remap = match remap_ast.map(|r| self.string_map(r, "remapping")) {
            Some(Some(r)) => r,
            Some(None) => return Self::invalid(span),
            None => Vec::new(),
        };
        NodeSpec {
            span,
            name: None,
            kind: SpecKind::SubTree { tree, remap },
        }
    }

    fn named(&mut self, tag: &Ident, items: &[Ast], span: Range<usize>) -> NodeSpec {
        match items {
            [name, node] => match &name.kind {
                AstKind::Str(n) if !n.is_empty() && !n.contains('/') => {
                    let mut inner = self.node(node);
                    inner.name = Some(n.clone());
                    inner.span = span;
                    inner
                }
                _ => {
                    self.error(
                        "node-shape",
                        name.span.clone(),
                        format!(
                            "Named expects a non-empty name without `/` first, found {}",
                            name.kind.describe()
                        ),
                    );
                    Self::invalid(span)
                }
            },
            _ => {
                self.error("node-shape", tag.span.clone(), format!("Named expects a name and a node: Named(\"label\", node), found {} arguments", items.len()));
                Self::invalid(span)
            }
        }
    }

    /// `{"key": value, ..}` with string keys, duplicates reported.
    fn string_map(&mut self, ast: &Ast, what: &str) -> Option<Vec<(Ident, Ast)>> {
        let AstKind::Map(entries) = &ast.kind else {
            self.error(
                "node-shape",
                ast.span.clone(),
                format!(
                    "expected a map of {what} {{\"name\": value}}, found {}",
                    ast.kind.describe()
                ),
            );
            return None;
        };
        let mut out: Vec<(Ident, Ast)> = Vec::new();
        let mut seen = HashSet::new();
        for (k, v) in entries {
            let AstKind::Str(key) = &k.kind else {
                self.error(
                    "node-shape",
                    k.span.clone(),
                    format!("{what} names must be strings, found {}", k.kind.describe()),
                );
                continue;
            };
            if !seen.insert(key.as_str()) {
                self.error(
                    "duplicate",
                    k.span.clone(),
                    format!("`{key}` is given twice"),
                );
                continue;
            }
            out.push((
                Ident {
                    name: key.clone(),
                    span: k.span.clone(),
                },
                v.clone(),
            ));
        }
        Some(out)
    }

    fn struct_node(&mut self, ast: &Ast, tag: &Ident) -> NodeSpec {
        let span = ast.span.clone();
        let AstKind::Struct(_, fields) = &ast.kind else {
            return Self::invalid(span);
        };
        if tag.name == "Parallel" {
            let (mut success, mut failure, mut children) = (None, None, None);
            for (f, v) in fields {
                match f.name.as_str() {
                    "success" | "failure" => match count(Some(v)) {
                        Some(n) if f.name == "success" => success = Some((n, v.span.clone())),
                        Some(n) => failure = Some((n, v.span.clone())),
                        None => self.error("bad-parameter", v.span.clone(), format!("Parallel `{}` expects a count ≥ 1, found {}", f.name, v.kind.describe())),
                    },
                    "children" => match self.children(v) {
                        Some(c) => children = Some((c, v.span.clone())),
                        None => self.error("node-shape", v.span.clone(), format!("Parallel `children` expects a list of nodes, found {}", v.kind.describe())),
                    },
                    other => self.error_help(
                        "node-shape",
                        f.span.clone(),
                        format!("unknown field `{other}` of Parallel; expected success, failure, children"),
                        did_you_mean(other, ["success", "failure", "children"].into_iter()),
                    ),
                }
            }
            let Some((children, list_span)) = children else {
                self.error(
                    "child-count",
                    tag.span.clone(),
                    "Parallel needs `children: [..]`",
                );
                return Self::invalid(span);
            };
            let n = children.len() as u32;
            if n == 0 {
                self.error(
                    "child-count",
                    list_span,
                    "Parallel takes at least one child, found 0",
                );
            }
            for (label, t) in [("success", &success), ("failure", &failure)] {
                if let Some((k, s)) = t
                    && *k > n
                    && n > 0
                {
                    self.error(
                        "bad-parameter",
                        s.clone(),
                        format!("Parallel `{label}` threshold {k} is more than its {n} children"),
                    );
                }
            }
            return NodeSpec {
                span,
                name: None,
                kind: SpecKind::Parallel {
                    success,
                    failure,
                    children,
                },
            };
        }
        let (mut key, mut cases, mut default) = (None, Vec::new(), None);
        let mut saw_cases = false;
        for (f, v) in fields {
            match f.name.as_str() {
                "key" => match &v.kind {
                    AstKind::Str(s) => key = Some((s.clone(), v.span.clone())),
                    k => self.error(
                        "bad-parameter",
                        v.span.clone(),
                        format!(
                            "Switch `key` expects a blackboard key \"{{key}}\", found {}",
                            k.describe()
                        ),
                    ),
                },
                "cases" => {
                    saw_cases = true;
                    match &v.kind {
                        AstKind::Map(entries) => {
                            for (k, node) in entries {
                                if !matches!(
                                    k.kind,
                                    AstKind::Str(_) | AstKind::Int(_) | AstKind::Bool(_)
                                ) {
                                    self.error("bad-parameter", k.span.clone(), format!("a Switch case must be a string, integer or bool, found {}", k.kind.describe()));
                                    continue;
                                }
                                cases.push((k.clone(), self.node(node)));
                            }
                        }
                        k => self.error(
                            "node-shape",
                            v.span.clone(),
                            format!(
                                "Switch `cases` expects a map of value: node, found {}",
                                k.describe()
                            ),
                        ),
                    }
                }
                "default" => default = Some(Box::new(self.node(v))),
                other => self.error_help(
                    "node-shape",
                    f.span.clone(),
                    format!("unknown field `{other}` of Switch; expected key, cases, default"),
                    did_you_mean(other, ["key", "cases", "default"].into_iter()),
                ),
            }
        }
        let Some(key) = key else {
            self.error(
                "bad-parameter",
                tag.span.clone(),
                "Switch needs `key: \"{key}\"`",
            );
            return Self::invalid(span);
        };
        if !saw_cases || (cases.is_empty() && default.is_none()) {
            self.error(
                "child-count",
                tag.span.clone(),
                "Switch needs at least one case or a default",
            );
        }
        NodeSpec {
            span,
            name: None,
            kind: SpecKind::Switch {
                key,
                cases,
                default,
            },
        }
    }
}

fn count(a: Option<&Ast>) -> Option<u32> {
    match a.map(|a| &a.kind) {
        Some(AstKind::Int(n)) if *n >= 1 => u32::try_from(*n).ok(),
        _ => None,
    }
}

fn duration(a: Option<&Ast>) -> Option<Duration> {
    match a.map(|a| &a.kind) {
        Some(AstKind::Str(s)) => parse_duration(s).ok(),
        _ => None,
    }
}
