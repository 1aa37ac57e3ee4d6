//! Ticking and halting leaves: the only place trait objects are called.

use std::borrow::Cow;

use super::{NodeId, Tree};
use crate::leaf::{Ctx, Leaf};
use crate::manifest::NodeKind;
use crate::status::{Failure, NodeStatus, Status};

impl<W: ?Sized> Tree<W> {
    #[inline]
    pub(super) fn tick_leaf(
        &mut self,
        id: usize,
        index: usize,
        kind: NodeKind,
        w: &mut W,
    ) -> Status {
        let running = self.nodes[id].status == NodeStatus::Running;
        let is_async = self.nodes[id].is_async;
        let result = self.with_leaf(id, index, w, |leaf, cx| {
            if running {
                leaf.on_running(cx)
            } else {
                leaf.on_start(cx)
            }
        });
        match result {
            Ok(Status::Running) if !is_async => self.fail_here(
                id,
                Failure::new(
                    "contract",
                    "returned Running but its manifest does not declare it async",
                ),
            ),
            Ok(Status::Failure) => {
                let message = match kind {
                    NodeKind::Condition => "condition not met",
                    _ => "returned Failure",
                };
                self.fail_here(
                    id,
                    Failure {
                        code: Cow::Borrowed("failure"),
                        message: Cow::Borrowed(message),
                    },
                )
            }
            Ok(s) => s,
            Err(f) => self.fail_here(id, f),
        }
    }

    pub(super) fn halt_leaf(&mut self, id: usize, index: usize, w: &mut W) {
        self.with_leaf(id, index, w, |leaf, cx| leaf.on_halted(cx));
    }

    /// Call leaf `index` (node `id`) with a context borrowing the rest of the tree.
    #[inline]
    fn with_leaf<R>(
        &mut self,
        id: usize,
        index: usize,
        w: &mut W,
        f: impl FnOnce(&mut dyn Leaf<W>, &mut Ctx<'_, W>) -> R,
    ) -> R {
        let Tree {
            leaves,
            info,
            bb,
            observers,
            operator,
            now,
            ..
        } = self;
        let mut cx = Ctx {
            world: w,
            bb,
            now: *now,
            node: NodeId(id as u32),
            path: &info[id].path,
            observers,
            operator: operator.as_ref(),
        };
        f(leaves[index].as_mut(), &mut cx)
    }
}
