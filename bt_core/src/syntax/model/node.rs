//! Nodes written as tuples: controls, decorators, leaves, SubTree and Named.

use std::collections::HashSet;
use std::ops::Range;
use std::time::Duration;

use super::reader::ModelReader;
use super::spec::{ControlKind, DecoratorKind, NodeSpec, SpecKind};
use crate::duration::parse_duration;
use crate::manifest::NodeKind;
use crate::syntax::ast::{Ast, AstKind, Ident};
use crate::syntax::palette::BUILTIN_SYNTAX;
use crate::syntax::suggest::did_you_mean;

impl ModelReader<'_> {
    pub(super) fn invalid(span: Range<usize>) -> NodeSpec {
        Self::invalid_with(span, Vec::new())
    }

    /// An invalid node that holds `inside`, the nodes still to check.
    pub(super) fn invalid_with(span: Range<usize>, inside: Vec<NodeSpec>) -> NodeSpec {
        NodeSpec {
            span,
            name: None,
            kind: SpecKind::Invalid(inside),
        }
    }

    /// The nodes written among `items` of something that is not a valid node (an unknown
    /// type, a wrong number of arguments): each is read, so its own mistakes are reported
    /// and the keys and subtrees it uses are known, instead of one typo hiding a branch.
    pub(super) fn salvage<'x>(
        &mut self,
        items: impl IntoIterator<Item = &'x Ast>,
    ) -> Vec<NodeSpec> {
        let node_like = |a: &Ast| {
            matches!(
                a.kind,
                AstKind::Tuple(Some(_), _) | AstKind::Struct(Some(_), _)
            )
        };
        let mut out = Vec::new();
        for a in items {
            match &a.kind {
                AstKind::List(xs) => {
                    for x in xs.iter().filter(|x| node_like(x)) {
                        out.push(self.node(x));
                    }
                }
                _ if node_like(a) => out.push(self.node(a)),
                _ => {}
            }
        }
        out
    }

    /// Read one node.
    pub fn node(&mut self, ast: &Ast) -> NodeSpec {
        let span = ast.span.clone();
        let (tag, items) = match &ast.kind {
            AstKind::Tuple(Some(tag), items) => (tag, items.as_slice()),
            AstKind::Struct(Some(tag), _) if tag.name == "Parallel" || tag.name == "Switch" => {
                return self.struct_node(ast, tag);
            }
            AstKind::Struct(Some(tag), fields) => {
                if !BUILTIN_SYNTAX.contains(&tag.name.as_str()) {
                    let inside = self.unknown(tag, fields.iter().map(|(_, v)| v));
                    return Self::invalid_with(span, inside);
                }
                self.error(
                    "node-shape",
                    tag.span.clone(),
                    format!(
                        "`{}` takes positional arguments, not named fields",
                        tag.name
                    ),
                );
                let inside = self.salvage(fields.iter().map(|(_, v)| v));
                return Self::invalid_with(span, inside);
            }
            AstKind::Name(tag) => (tag, &[][..]),
            k => {
                self.error("node-shape", span.clone(), format!("expected a node such as `Sequence([..])` or `Action(\"Name\", {{..}})`, found {}", k.describe()));
                return Self::invalid(span);
            }
        };
        self.tuple_node(tag, items, span)
    }

    /// A node written as `Tag(items..)` (or a bare `Tag`), by its tag.
    fn tuple_node(&mut self, tag: &Ident, items: &[Ast], span: Range<usize>) -> NodeSpec {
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
            "Repeat" => self.repeat(tag, items, span),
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
            _ => {
                let inside = self.unknown(tag, items);
                Self::invalid_with(span, inside)
            }
        }
    }

    /// Report an unknown node type (one error), then read what it holds.
    fn unknown<'x>(
        &mut self,
        tag: &Ident,
        items: impl IntoIterator<Item = &'x Ast>,
    ) -> Vec<NodeSpec> {
        let other = tag.name.as_str();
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
        self.salvage(items)
    }

    pub(super) fn children(&mut self, list: &Ast) -> Option<Vec<NodeSpec>> {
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
                    let inside = self.salvage(items);
                    return Self::invalid_with(span, inside);
                }
            },
            _ => {
                self.error("child-count", tag.span.clone(), format!("{name} expects one list of children: {name}([a, b, ..]), found {} arguments", items.len()));
                let inside = self.salvage(items);
                return Self::invalid_with(span, inside);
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
                let inside = self.salvage(items);
                return Self::invalid_with(span, inside);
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
                let inside = self.salvage(items);
                return Self::invalid_with(span, inside);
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
            return Self::invalid_with(span, vec![child]);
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
                    let inside = vec![self.node(node)];
                    Self::invalid_with(span, inside)
                }
            },
            _ => {
                self.error("node-shape", tag.span.clone(), format!("Named expects a name and a node: Named(\"label\", node), found {} arguments", items.len()));
                let inside = self.salvage(items);
                Self::invalid_with(span, inside)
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
}

pub(super) fn count(a: Option<&Ast>) -> Option<u32> {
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
