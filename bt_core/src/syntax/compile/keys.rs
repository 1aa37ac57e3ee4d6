//! Blackboard keys as a tree uses them: slots per scope, one type per slot, initial values
//! (checked against every port that reads them), and paths resolved against their file.

use std::ops::Range;
use std::path::Path;

use super::compiler::Compiler;
use super::literal::literal;
use super::scope::{Reader, Scope, SlotUse};
use crate::blackboard::SlotId;
use crate::manifest::PortSpec;
use crate::ports::accepts_of;
use crate::syntax::ast::Ast;
use crate::syntax::files::normalize;
use crate::syntax::model::TreeDecl;
use crate::syntax::source::FileId;
use crate::value::{PortType, Value};

impl<W: ?Sized> Compiler<'_, W> {
    pub(super) fn slot(&mut self, scope: &mut Scope, key: &str) -> SlotId {
        if let Some(s) = scope.keys.get(key) {
            return *s;
        }
        let s = match scope.remapped.get(key) {
            Some(s) => *s,
            None => {
                self.uses.push(SlotUse::new(key, scope.tree.as_deref()));
                self.bb
                    .add_slot(format!("{}{key}", scope.prefix), PortType::Any)
            }
        };
        scope.keys.insert(key.to_string(), s);
        s
    }

    /// Record a port's use of a slot and unify its type.
    pub(super) fn use_slot(
        &mut self,
        slot: SlotId,
        spec: &PortSpec,
        file: FileId,
        span: Range<usize>,
        node: &'static str,
    ) {
        let u = &mut self.uses[slot.0 as usize];
        if spec.direction.reads() {
            u.reads.push((file, span.clone()));
            let accepts = accepts_of(spec);
            if accepts.restricts() {
                u.readers.push(Reader {
                    port: spec.name,
                    node,
                    accepts,
                });
            }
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

    pub(super) fn unify(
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
        // A path is a string that names a file: a key a path port reads is a path, which a
        // string port may read too.
        let path_and_string = matches!(
            (current, ty),
            (PortType::Path, PortType::Str) | (PortType::Str, PortType::Path)
        );
        if current == PortType::Any || (path_and_string && ty == PortType::Path) {
            self.bb.set_type(slot, ty);
            self.uses[slot.0 as usize].typed_at = Some((file, span, user));
        } else if current != ty && !path_and_string {
            let key = self.uses[slot.0 as usize].describe();
            let first = match &self.uses[slot.0 as usize].typed_at {
                Some((f, s, who)) => format!(" by {who} at {}", self.sources.location(*f, s)),
                None => String::new(),
            };
            self.error(
                "key-type",
                file,
                span,
                format!("{key} is used as a {ty} by {user}, but as a {current}{first}"),
            );
        }
    }

    pub(super) fn initials(&mut self, decl: &TreeDecl, scope: &mut Scope) {
        for (key, _key_span, ast) in &decl.blackboard {
            let remapped = scope.remapped.contains_key(key);
            let slot = self.slot(scope, key);
            self.initial(
                slot,
                ast,
                decl.file,
                remapped,
                format!("the initial value of `{key}`"),
            );
        }
        for port in decl.ports.iter().flatten() {
            let remapped = scope.remapped.contains_key(&port.name);
            match &port.default {
                Some(ast) => {
                    let slot = self.slot(scope, &port.name);
                    let what = format!("the default of port `{}`", port.name);
                    self.initial(slot, ast, decl.file, remapped, what);
                }
                // Whoever runs the tree, or calls it, gives it (a caller that does not is
                // told so at the call).
                None if port.direction.reads() && !remapped => {
                    if let Some(s) = scope.keys.get(&port.name) {
                        self.uses[s.0 as usize].written = true;
                    }
                }
                None => {}
            }
        }
    }

    /// Give `slot` the literal `ast` of `file` as its initial value, unless a caller set it
    /// (`overridden`): the literal is still checked.
    fn initial(&mut self, slot: SlotId, ast: &Ast, file: FileId, overridden: bool, what: String) {
        let ty = self.bb.slots()[slot.0 as usize].ty;
        // The key has a value, right or wrong: no "never written" warning too. (A caller's
        // key is not written by a default it overrides.)
        if !overridden {
            self.uses[slot.0 as usize].written = true;
        }
        match literal(ast, ty) {
            Ok(v) => {
                let Some(v) = self.resolve_path(v, ty, file, &ast.span, &what) else {
                    return;
                };
                if !overridden {
                    self.unify(slot, v.port_type(), file, ast.span.clone(), what.clone());
                    self.set_literal(slot, v, file, ast.span.clone(), &what);
                }
            }
            Err(e) => self.error("port-type", file, ast.span.clone(), format!("{what}: {e}")),
        }
    }

    /// Set a literal of the file as `slot`'s initial value, once every port that reads the
    /// slot accepts it: a value out of a port's range is an error here, at the literal.
    pub(super) fn set_literal(
        &mut self,
        slot: SlotId,
        v: Value,
        file: FileId,
        span: Range<usize>,
        what: &str,
    ) {
        let readers = self.uses[slot.0 as usize].readers.clone();
        for r in readers {
            if let Some(why) = r.accepts.refusal(r.port, &v) {
                self.error(
                    "port-value",
                    file,
                    span.clone(),
                    format!(
                        "{what} is read by port `{}` of `{}`, which {why}",
                        r.port, r.node
                    ),
                );
            }
        }
        self.bb.set_initial(slot, v);
        self.uses[slot.0 as usize].written = true;
    }

    /// A literal of a path type resolved against the directory of the file it is written
    /// in, once that file exists; other values as they are. `None` after an error.
    pub(super) fn resolve_path(
        &mut self,
        v: Value,
        ty: PortType,
        file: FileId,
        span: &Range<usize>,
        what: &str,
    ) -> Option<Value> {
        let (PortType::Path, Value::Str(s)) = (ty, &v) else {
            return Some(v);
        };
        let tree_file = &self.sources.get(file).path;
        let dir = tree_file.parent().unwrap_or(Path::new(""));
        let resolved = normalize(&dir.join(&**s));
        if !self.provider.is_file(&resolved) {
            self.error_help(
                "missing-file",
                file,
                span.clone(),
                format!("{what}: no file {}", resolved.display()),
                Some(format!(
                    "a path in a tree file is relative to the file's directory ({})",
                    if dir.as_os_str().is_empty() {
                        ".".to_string()
                    } else {
                        dir.display().to_string()
                    }
                )),
            );
            return None;
        }
        Some(Value::Str(resolved.to_string_lossy().into()))
    }
}
