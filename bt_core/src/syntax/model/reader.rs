//! The reader of a file's AST: the file and its trees, every mistake collected.

use std::collections::HashSet;
use std::ops::Range;

use super::spec::{FileModel, TreeDecl};
use crate::syntax::ast::{Ast, AstKind};
use crate::syntax::diagnostic::Diagnostic;
use crate::syntax::source::FileId;
use crate::syntax::suggest::did_you_mean;

/// Reads a file's AST into a [`FileModel`], pushing every problem into `diags`.
pub struct ModelReader<'a> {
    /// File being read.
    pub file: FileId,
    /// Collected problems.
    pub diags: &'a mut Vec<Diagnostic>,
    /// Leaf type names, for suggestions when a leaf is written as if it were a control.
    pub leaf_names: &'a [&'a str],
}

const FILE_FIELDS: &[&str] = &["include", "main", "world", "trees"];
const TREE_FIELDS: &[&str] = &["doc", "ports", "blackboard", "root"];

impl ModelReader<'_> {
    pub(super) fn error(&mut self, code: &'static str, span: Range<usize>, msg: impl Into<String>) {
        self.diags
            .push(Diagnostic::error(code, self.file, span, msg));
    }

    pub(super) fn error_help(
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
                "world" => match &value.kind {
                    AstKind::Str(s) if !s.is_empty() => {
                        model.world = Some((s.clone(), value.span.clone()))
                    }
                    k => self.error(
                        "file-shape",
                        value.span.clone(),
                        format!(
                            "`world` expects the path of a scenario file, relative to this file, found {}",
                            k.describe()
                        ),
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
                        "unknown field `{other}` of TreeFile; expected one of include, main, world, trees"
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
            ports: None,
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
                "ports" => decl.ports = Some(self.tree_ports(value)),
                "root" => {
                    has_root = true;
                    decl.root = Some(self.node(value));
                }
                other => self.error_help(
                    "file-shape",
                    field.span.clone(),
                    format!(
                        "unknown field `{other}` of Tree; expected one of doc, ports, blackboard, root"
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
        self.port_keys_not_in_blackboard(&mut decl);
        decl
    }
}
