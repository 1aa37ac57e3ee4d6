//! Repeat: its count (a number, or an integer key read when it starts), the key it
//! counts its repetitions in, its parameters for graphs, and its child.

use super::compiler::{Compiler, Place};
use super::literal::key_ref;
use super::scope::Scope;
use crate::blackboard::SlotId;
use crate::manifest::NodeKind;
use crate::syntax::ast::{Ast, AstKind};
use crate::syntax::model::NodeSpec;
use crate::tree::{Op, Times};
use crate::value::PortType;

impl<W: ?Sized> Compiler<'_, W> {
    pub(super) fn repeat(
        &mut self,
        spec: &NodeSpec,
        times: &Ast,
        index: Option<&Ast>,
        child: &NodeSpec,
        at: Place,
        scope: &mut Scope,
    ) -> Option<u32> {
        let (times, shown) = match &times.kind {
            AstKind::Int(n) => (Times::Fixed(u32::try_from(*n).ok()?), n.to_string()),
            _ => {
                let slot = self.repeat_key(times, "count", scope, &at)?;
                self.uses[slot.0 as usize]
                    .reads
                    .push((at.decl.file, times.span.clone()));
                (Times::Key(slot), written(times))
            }
        };
        let index = match index {
            Some(a) => {
                let slot = self.repeat_key(a, "index", scope, &at)?;
                self.uses[slot.0 as usize].written = true;
                Some((slot, written(a)))
            }
            None => None,
        };
        let op = Op::Repeat {
            times,
            index: index.as_ref().map(|(s, _)| *s),
        };
        let id = self.push(op, NodeKind::Decorator, "Repeat", spec, &at);
        let mut params = vec![("times".to_string(), shown)];
        params.extend(index.map(|(_, k)| ("index".to_string(), k)));
        self.info[id as usize].params = params;
        let kids = self.kids(&[child], &at, id, scope)?;
        self.set_children(id, &kids);
        Some(id)
    }

    /// The integer slot a Repeat's `what` names; an error unless it is a key.
    fn repeat_key(&mut self, a: &Ast, what: &str, scope: &mut Scope, at: &Place) -> Option<SlotId> {
        let file = at.decl.file;
        let key = match key_ref(a) {
            Some(Ok(k)) => k,
            Some(Err(e)) => {
                self.error("bad-key", file, a.span.clone(), e);
                return None;
            }
            None => {
                let found = written(a);
                self.error(
                    "bad-key",
                    file,
                    a.span.clone(),
                    format!("Repeat's {what} must be a number or a blackboard key such as \"{{{what}}}\", found the string {found}"),
                );
                return None;
            }
        };
        let slot = self.slot(scope, key);
        self.unify(
            slot,
            PortType::Int,
            file,
            a.span.clone(),
            format!("Repeat's {what}"),
        );
        Some(slot)
    }
}

/// A string argument as the file writes it.
fn written(a: &Ast) -> String {
    match &a.kind {
        AstKind::Str(s) => s.clone(),
        k => k.describe(),
    }
}
