//! The ports a tree declares: `ports: {"name": In(doc: "..", default: .., type: ..)}`.

use std::collections::HashSet;

use super::reader::ModelReader;
use super::spec::{TreeDecl, TreePort};
use crate::manifest::PortDirection;
use crate::syntax::ast::{Ast, AstKind, Ident};
use crate::syntax::suggest::did_you_mean;
use crate::value::PortType;

/// How a port's direction is written.
const DIRECTIONS: &[(&str, PortDirection)] = &[
    ("In", PortDirection::In),
    ("Out", PortDirection::Out),
    ("InOut", PortDirection::InOut),
];

/// The fields of a port's declaration.
const FIELDS: &[&str] = &["doc", "default", "type"];

/// How a declared type is written, and the type.
pub const TYPE_NAMES: &[(&str, PortType)] = &[
    ("Bool", PortType::Bool),
    ("Int", PortType::Int),
    ("Float", PortType::Float),
    ("String", PortType::Str),
    ("Duration", PortType::Duration),
    ("FloatList", PortType::FloatList),
    ("Path", PortType::Path),
    ("Any", PortType::Any),
];

impl ModelReader<'_> {
    /// Read a tree's `ports: {..}`; a port written wrong is reported and left out.
    pub(super) fn tree_ports(&mut self, value: &Ast) -> Vec<TreePort> {
        let AstKind::Map(entries) = &value.kind else {
            self.error(
                "file-shape",
                value.span.clone(),
                format!(
                    "`ports` expects a map of name: In(..), Out(..) or InOut(..), found {}",
                    value.kind.describe()
                ),
            );
            return Vec::new();
        };
        let mut out = Vec::new();
        let mut seen = HashSet::new();
        for (k, v) in entries {
            let AstKind::Str(name) = &k.kind else {
                self.error(
                    "file-shape",
                    k.span.clone(),
                    format!("a port name must be a string, found {}", k.kind.describe()),
                );
                continue;
            };
            if !seen.insert(name.as_str()) {
                self.error(
                    "duplicate",
                    k.span.clone(),
                    format!("port `{name}` is given twice"),
                );
                continue;
            }
            let name = Ident {
                name: name.clone(),
                span: k.span.clone(),
            };
            if let Some(p) = self.tree_port(name, v) {
                out.push(p);
            }
        }
        out
    }

    /// One port: `In`, `In()` or `In(doc: .., default: .., type: ..)`.
    fn tree_port(&mut self, name: Ident, v: &Ast) -> Option<TreePort> {
        let (tag, fields) = match &v.kind {
            AstKind::Name(tag) => (tag, &[][..]),
            AstKind::Tuple(Some(tag), items) if items.is_empty() => (tag, &[][..]),
            AstKind::Struct(Some(tag), fields) => (tag, fields.as_slice()),
            k => {
                self.error(
                    "file-shape",
                    v.span.clone(),
                    format!(
                        "port `{}` expects In(..), Out(..) or InOut(..), found {}",
                        name.name,
                        k.describe()
                    ),
                );
                return None;
            }
        };
        let Some(&(_, direction)) = DIRECTIONS.iter().find(|(n, _)| *n == tag.name) else {
            self.error_help(
                "file-shape",
                tag.span.clone(),
                format!(
                    "port `{}` expects In(..), Out(..) or InOut(..), found `{}`",
                    name.name, tag.name
                ),
                did_you_mean(&tag.name, DIRECTIONS.iter().map(|(n, _)| *n)),
            );
            return None;
        };
        let mut port = TreePort {
            name: name.name,
            span: name.span,
            direction,
            doc: String::new(),
            default: None,
            ty: None,
        };
        for (f, value) in fields {
            match f.name.as_str() {
                "doc" => match &value.kind {
                    AstKind::Str(s) => port.doc = s.clone(),
                    k => self.error(
                        "file-shape",
                        value.span.clone(),
                        format!("`doc` expects a string, found {}", k.describe()),
                    ),
                },
                "default" if direction == PortDirection::Out => self.error(
                    "file-shape",
                    f.span.clone(),
                    format!(
                        "`{}` is an output: the tree writes it, so it has no default",
                        port.name
                    ),
                ),
                "default" => port.default = Some(value.clone()),
                "type" => port.ty = self.port_type(value),
                other => self.error_help(
                    "file-shape",
                    f.span.clone(),
                    format!(
                        "unknown field `{other}` of a port; expected one of doc, default, type"
                    ),
                    did_you_mean(other, FIELDS.iter().copied()),
                ),
            }
        }
        Some(port)
    }

    /// A declared type: `Float`, `String`, `Path`, ….
    fn port_type(&mut self, value: &Ast) -> Option<(PortType, std::ops::Range<usize>)> {
        let names = || TYPE_NAMES.iter().map(|(n, _)| *n);
        let found = match &value.kind {
            AstKind::Name(n) => match TYPE_NAMES.iter().find(|(t, _)| *t == n.name) {
                Some((_, ty)) => return Some((*ty, value.span.clone())),
                None => format!("`{}`", n.name),
            },
            k => k.describe(),
        };
        let help = match &value.kind {
            AstKind::Name(n) => did_you_mean(&n.name, names()),
            _ => None,
        };
        self.error_help(
            "file-shape",
            value.span.clone(),
            format!(
                "`type` expects one of {}, found {found}",
                names().collect::<Vec<_>>().join(", ")
            ),
            help,
        );
        None
    }

    /// A port's default is given in `ports`; the same key in `blackboard` would be two
    /// defaults for one key.
    pub(super) fn port_keys_not_in_blackboard(&mut self, decl: &mut TreeDecl) {
        let Some(ports) = &decl.ports else {
            return;
        };
        let names: HashSet<&str> = ports.iter().map(|p| p.name.as_str()).collect();
        let mut twice = Vec::new();
        decl.blackboard.retain(|(key, span, _)| {
            let port = names.contains(key.as_str());
            if port {
                twice.push((key.clone(), span.clone()));
            }
            !port
        });
        for (key, span) in twice {
            self.error_help(
                "duplicate",
                span,
                format!(
                    "`{key}` is a port of tree `{}`: its initial value is the port's default",
                    decl.name
                ),
                Some(format!(
                    "write `\"{key}\": In(default: ..)` in `ports` and leave it out of `blackboard`"
                )),
            );
        }
    }
}
