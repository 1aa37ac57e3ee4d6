//! Nodes written with named fields: Parallel and Switch.

use std::ops::Range;

use super::node::count;
use super::reader::ModelReader;
use super::spec::{NodeSpec, SpecKind};
use crate::syntax::ast::{Ast, AstKind, Ident};
use crate::syntax::suggest::did_you_mean;

impl ModelReader<'_> {
    /// Read a node written with named fields: `Parallel(..)` or `Switch(..)`.
    pub(super) fn struct_node(&mut self, ast: &Ast, tag: &Ident) -> NodeSpec {
        let span = ast.span.clone();
        let AstKind::Struct(_, fields) = &ast.kind else {
            return Self::invalid(span);
        };
        if tag.name == "Parallel" {
            self.parallel(tag, fields, span)
        } else {
            self.switch(tag, fields, span)
        }
    }

    /// `Parallel(success: n, failure: m, children: [..])`.
    fn parallel(&mut self, tag: &Ident, fields: &[(Ident, Ast)], span: Range<usize>) -> NodeSpec {
        let (mut success, mut failure, mut children) = (None, None, None);
        let mut inside = Vec::new();
        for (f, v) in fields {
            match f.name.as_str() {
                "success" | "failure" => match count(Some(v)) {
                    Some(n) if f.name == "success" => success = Some((n, v.span.clone())),
                    Some(n) => failure = Some((n, v.span.clone())),
                    None => self.error(
                        "bad-parameter",
                        v.span.clone(),
                        format!(
                            "Parallel `{}` expects a count ≥ 1, found {}",
                            f.name,
                            v.kind.describe()
                        ),
                    ),
                },
                "children" => match self.children(v) {
                    Some(c) => children = Some((c, v.span.clone())),
                    None => {
                        self.error(
                            "node-shape",
                            v.span.clone(),
                            format!(
                                "Parallel `children` expects a list of nodes, found {}",
                                v.kind.describe()
                            ),
                        );
                        inside = self.salvage([v]);
                    }
                },
                other => self.error_help(
                    "node-shape",
                    f.span.clone(),
                    format!(
                        "unknown field `{other}` of Parallel; expected success, failure, children"
                    ),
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
            return Self::invalid_with(span, inside);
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
        NodeSpec {
            span,
            name: None,
            kind: SpecKind::Parallel {
                success,
                failure,
                children,
            },
        }
    }

    /// `Switch(key: "{key}", cases: {value: node, ..}, default: node)`.
    fn switch(&mut self, tag: &Ident, fields: &[(Ident, Ast)], span: Range<usize>) -> NodeSpec {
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
            let mut inside: Vec<NodeSpec> = cases.into_iter().map(|(_, n)| n).collect();
            inside.extend(default.map(|d| *d));
            return Self::invalid_with(span, inside);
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
