//! Reading values out of a test file's spanned RON: typed getters and struct fields, each
//! mistake kept as a located finding while the rest of the file is still read.

use std::ops::Range;

use bt_core::Diagnostic;
use bt_core::syntax::FileId;
use bt_core::syntax::ast::{Ast, AstKind, Ident};
use bt_core::syntax::source::SourceFile;
use bt_core::syntax::suggest::did_you_mean;

use crate::treetest::spec::At;

/// A test file being read, and what was wrong in it so far.
pub(crate) struct Reader<'a> {
    /// Its file in the findings' sources.
    pub file: FileId,
    /// Its text and line index.
    pub source: &'a SourceFile,
    /// Errors found so far.
    pub findings: Vec<Diagnostic>,
}

/// The fields of a struct as written, looked up by name.
pub(crate) struct Fields<'b> {
    items: &'b [(Ident, Ast)],
    /// The whole struct.
    pub span: Range<usize>,
}

impl<'b> Fields<'b> {
    /// The field `name`: its name (for its place) and value.
    pub fn get(&self, name: &str) -> Option<&'b (Ident, Ast)> {
        self.items.iter().find(|(k, _)| k.name == name)
    }

    /// Every field, in the file's order.
    pub fn iter(&self) -> impl Iterator<Item = &'b (Ident, Ast)> {
        self.items.iter()
    }
}

impl<'a> Reader<'a> {
    /// Where `span` starts, as `file:line:column`.
    pub fn at(&self, span: &Range<usize>) -> At {
        let (line, column) = self.source.line_col(span.start);
        At {
            file: self.source.path.display().to_string(),
            line,
            column,
        }
    }

    /// Keep an error at `span`.
    pub fn error(&mut self, code: &'static str, span: &Range<usize>, message: String) {
        self.findings
            .push(Diagnostic::error(code, self.file, span.clone(), message));
    }

    /// Keep an error at `span`, with a suggestion.
    pub fn error_help(
        &mut self,
        code: &'static str,
        span: &Range<usize>,
        message: String,
        help: Option<String>,
    ) {
        self.findings
            .push(Diagnostic::error(code, self.file, span.clone(), message).with_help_opt(help));
    }

    /// The fields of `v`, a struct written `Name(field: ..)` or `(field: ..)` (`what` names
    /// it in messages); `name` is the only name it may have. A field not in `known` or
    /// written twice is an error (and left out), with a "did you mean" when one is close.
    pub fn fields<'b>(
        &mut self,
        v: &'b Ast,
        name: &str,
        what: &str,
        known: &[&str],
    ) -> Option<Fields<'b>> {
        let (ident, items): (&Option<Ident>, &'b [(Ident, Ast)]) = match &v.kind {
            AstKind::Struct(n, items) => (n, items),
            // `Name()` and `()` hold no fields: every field is optional then.
            AstKind::Tuple(n, items) if items.is_empty() => (n, &[]),
            AstKind::Unit => (&None, &[]),
            other => {
                self.error(
                    "test-type",
                    &v.span,
                    format!(
                        "expected {what}, written `{name}(field: value, ..)`, found {}",
                        other.describe()
                    ),
                );
                return None;
            }
        };
        if let Some(n) = ident.as_ref().filter(|n| n.name != name) {
            self.error_help(
                "test-type",
                &n.span,
                format!("expected {what} `{name}(..)`, found `{}(..)`", n.name),
                did_you_mean(&n.name, [name].into_iter()),
            );
            return None;
        }
        for (i, (k, _)) in items.iter().enumerate() {
            if !known.contains(&k.name.as_str()) {
                self.error_help(
                    "test-field",
                    &k.span,
                    format!(
                        "{what} has no field `{}`; its fields: {}",
                        k.name,
                        known.join(", ")
                    ),
                    did_you_mean(&k.name, known.iter().copied()),
                );
            } else if items[..i].iter().any(|(j, _)| j.name == k.name) {
                self.error(
                    "test-field",
                    &k.span,
                    format!("field `{}` is written twice in {what}", k.name),
                );
            }
        }
        Some(Fields {
            items,
            span: v.span.clone(),
        })
    }

    /// A type error: `field` should be `expected`.
    fn wrong(&mut self, v: &Ast, field: &str, expected: &str) {
        self.error(
            "test-type",
            &v.span,
            format!("`{field}` takes {expected}, found {}", v.kind.describe()),
        );
    }

    /// A string.
    pub fn string(&mut self, v: &Ast, field: &str) -> Option<String> {
        match &unwrap_some(v).kind {
            AstKind::Str(s) => Some(s.clone()),
            _ => {
                self.wrong(v, field, "a string (in double quotes)");
                None
            }
        }
    }

    /// A string that is not empty.
    pub fn text(&mut self, v: &Ast, field: &str) -> Option<String> {
        let s = self.string(v, field)?;
        if s.trim().is_empty() {
            self.error(
                "test-value",
                &v.span,
                format!("`{field}` must not be empty"),
            );
            return None;
        }
        Some(s)
    }

    /// A number (an integer is one too).
    pub fn number(&mut self, v: &Ast, field: &str) -> Option<f64> {
        match unwrap_some(v).kind {
            AstKind::Float(x) => Some(x),
            AstKind::Int(i) => Some(i as f64),
            _ => {
                self.wrong(v, field, "a number");
                None
            }
        }
    }

    /// A finite number in `lo..=hi`.
    pub fn number_in(&mut self, v: &Ast, field: &str, lo: f64, hi: f64) -> Option<f64> {
        let x = self.number(v, field)?;
        if x.is_finite() && (lo..=hi).contains(&x) {
            Some(x)
        } else {
            self.error(
                "test-value",
                &v.span,
                format!("`{field}` must be {lo}–{hi}, found {x}"),
            );
            None
        }
    }

    /// A whole number ≥ 0.
    pub fn count(&mut self, v: &Ast, field: &str) -> Option<u64> {
        match unwrap_some(v).kind {
            AstKind::Int(i) if i >= 0 => Some(i as u64),
            AstKind::Int(i) => {
                self.error(
                    "test-value",
                    &v.span,
                    format!("`{field}` must be 0 or more, found {i}"),
                );
                None
            }
            _ => {
                self.wrong(v, field, "a whole number");
                None
            }
        }
    }

    /// `true` or `false`.
    pub fn flag(&mut self, v: &Ast, field: &str) -> Option<bool> {
        match unwrap_some(v).kind {
            AstKind::Bool(b) => Some(b),
            _ => {
                self.wrong(v, field, "`true` or `false`");
                None
            }
        }
    }

    /// A bare name, one of `names`.
    pub fn choice<'n>(&mut self, v: &Ast, field: &str, names: &[&'n str]) -> Option<&'n str> {
        match &unwrap_some(v).kind {
            AstKind::Name(n) => match names.iter().find(|c| **c == n.name) {
                Some(c) => Some(c),
                None => {
                    self.error_help(
                        "test-value",
                        &n.span,
                        format!(
                            "`{field}` is one of {}, found `{}`",
                            names.join(", "),
                            n.name
                        ),
                        did_you_mean(&n.name, names.iter().copied()),
                    );
                    None
                }
            },
            _ => {
                self.wrong(v, field, &format!("one of {}", names.join(", ")));
                None
            }
        }
    }

    /// A list's items.
    pub fn list<'b>(&mut self, v: &'b Ast, field: &str) -> Option<&'b [Ast]> {
        match &unwrap_some(v).kind {
            AstKind::List(items) => Some(items),
            _ => {
                self.wrong(v, field, "a list `[..]`");
                None
            }
        }
    }

    /// A list of strings, or one string.
    pub fn strings(&mut self, v: &Ast, field: &str) -> Option<Vec<String>> {
        if let AstKind::Str(s) = &unwrap_some(v).kind {
            return Some(vec![s.clone()]);
        }
        let items = self.list(v, field)?;
        let mut out = Vec::new();
        let mut ok = true;
        for item in items {
            match self.text(item, field) {
                Some(s) => out.push(s),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// A pair of numbers `(a, b)`.
    pub fn pair(&mut self, v: &Ast, field: &str) -> Option<(f64, f64)> {
        match &unwrap_some(v).kind {
            AstKind::Tuple(None, items) if items.len() == 2 => {
                let a = self.number(&items[0], field);
                let b = self.number(&items[1], field);
                Some((a?, b?))
            }
            _ => {
                self.wrong(v, field, "two numbers `(x, y)`");
                None
            }
        }
    }
}

/// `x` for `Some(x)`, else `v`: optional fields may be written either way.
fn unwrap_some(v: &Ast) -> &Ast {
    match &v.kind {
        AstKind::Tuple(Some(n), items) if n.name == "Some" && items.len() == 1 => &items[0],
        _ => v,
    }
}
