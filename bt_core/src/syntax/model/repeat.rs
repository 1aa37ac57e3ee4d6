//! `Repeat(times, child)` and `Repeat(times, "{index}", child)`: how many times as a
//! number or a key, read here for its shape; keys are resolved when the tree is built.

use std::ops::Range;

use super::node::count;
use super::reader::ModelReader;
use super::spec::{NodeSpec, SpecKind};
use crate::syntax::ast::{Ast, AstKind, Ident};

/// What `times` may be, for messages.
const TIMES: &str = "a number of repetitions ≥ 1 or a blackboard key such as \"{count}\"";

impl ModelReader<'_> {
    pub(super) fn repeat(&mut self, tag: &Ident, items: &[Ast], span: Range<usize>) -> NodeSpec {
        let (times, index, child) = match items {
            [t, c] => (t, None, c),
            [t, i, c] => (t, Some(i), c),
            _ => {
                self.error(
                    "child-count",
                    tag.span.clone(),
                    format!(
                        "Repeat takes {TIMES}, optionally a key to count in, and one child: Repeat(times, child) or Repeat(times, \"{{index}}\", child), found {} arguments",
                        items.len()
                    ),
                );
                let inside = self.salvage(items);
                return Self::invalid_with(span, inside);
            }
        };
        let child = self.node(child);
        let times_ok = match &times.kind {
            AstKind::Str(_) => true,
            AstKind::Int(_) => count(Some(times)).is_some(),
            _ => false,
        };
        if !times_ok {
            let found = match times.kind {
                AstKind::Int(n) => n.to_string(),
                _ => times.kind.describe(),
            };
            self.error(
                "bad-parameter",
                times.span.clone(),
                format!("Repeat expects {TIMES}, found {found}"),
            );
            return Self::invalid_with(span, vec![child]);
        }
        if let Some(i) = index.filter(|i| !matches!(i.kind, AstKind::Str(_))) {
            self.error(
                "bad-parameter",
                i.span.clone(),
                format!(
                    "Repeat's index must be a blackboard key such as \"{{slot}}\", found {}",
                    i.kind.describe()
                ),
            );
            return Self::invalid_with(span, vec![child]);
        }
        NodeSpec {
            span,
            name: None,
            kind: SpecKind::Repeat {
                times: times.clone(),
                index: index.cloned(),
                child: Box::new(child),
            },
        }
    }
}
