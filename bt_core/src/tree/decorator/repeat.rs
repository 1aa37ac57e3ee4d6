//! Repeat(n): run the child to success n times; a failure ends it. n is written in the
//! file or read from a key when the Repeat starts, and an index key may count the runs.

use crate::blackboard::SlotId;
use crate::status::{Failure, NodeStatus, Status};
use crate::tree::{NodeId, Op, Times, Tree};
use crate::value::Value;

impl<W: ?Sized> Tree<W> {
    /// `count` is the number of successes so far and `idx` the number of repetitions this
    /// run makes (0 before it starts: a key is read once, so a child that changes it does
    /// not change the run it is in). Repetitions that finish within one tick continue in
    /// the same tick, bounded by n.
    pub(crate) fn tick_repeat(
        &mut self,
        id: usize,
        w: &mut W,
        times: Times,
        index: Option<SlotId>,
    ) -> Status {
        if self.nodes[id].idx == 0 {
            match self.repetitions(times) {
                Ok(0) => return self.finish(id, w, Status::Success),
                Ok(n) => self.nodes[id].idx = n,
                Err(f) => {
                    self.finish(id, w, Status::Failure);
                    return self.fail_here(id, f);
                }
            }
        }
        let total = self.nodes[id].idx;
        let c = self.child(id, 0);
        loop {
            if let Some(slot) = index.filter(|_| self.nodes[c].status == NodeStatus::Idle) {
                let done = Value::Int(i64::from(self.nodes[id].count));
                if let Err(e) = self.bb.write(slot, done) {
                    self.finish(id, w, Status::Failure);
                    return self.fail_here(id, Failure::new("blackboard", e.to_string()));
                }
            }
            match self.tick_node(c, w) {
                Status::Running => return Status::Running,
                Status::Failure => {
                    // Which repetition failed is what a reader needs (strip 2 of 3, say).
                    let nth = self.nodes[id].count + 1;
                    if let Some((_, f)) = &mut self.failure {
                        f.message = format!("{} (repetition {nth} of {total})", f.message).into();
                    }
                    return self.finish(id, w, Status::Failure);
                }
                Status::Success => {
                    self.nodes[id].count += 1;
                    if self.nodes[id].count >= total {
                        return self.finish(id, w, Status::Success);
                    }
                    self.halt_node(c, w);
                }
            }
        }
    }

    /// How many times the Repeat `id` would run its child if it started now (its count's
    /// key as it holds now); `None` for another node, or a key without a count.
    pub fn planned_repetitions(&self, id: NodeId) -> Option<u32> {
        match self.nodes.get(id.index())?.op {
            Op::Repeat { times, .. } => self.repetitions(times).ok(),
            _ => None,
        }
    }

    /// The number of repetitions `times` asks for now.
    fn repetitions(&self, times: Times) -> Result<u32, Failure> {
        let slot = match times {
            Times::Fixed(n) => return Ok(n),
            Times::Key(slot) => slot,
        };
        let name = self.bb.slot_name(slot);
        match self.bb.slot_value(slot) {
            Some(Value::Int(n)) => u32::try_from(*n).map_err(|_| {
                Failure::new(
                    "blackboard",
                    format!("Repeat count '{name}' must be a whole number ≥ 0, found {n}"),
                )
            }),
            Some(v) => Err(Failure::new(
                "blackboard",
                format!("Repeat count '{name}' must be a whole number ≥ 0, found {v}"),
            )),
            None => Err(Failure::new(
                "blackboard",
                format!("Repeat count '{name}' is empty"),
            )),
        }
    }
}
