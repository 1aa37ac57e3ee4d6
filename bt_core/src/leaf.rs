//! Leaves (actions and conditions) and the context they are ticked with.

use std::time::Duration;

use crate::blackboard::Blackboard;
use crate::observer::Observer;
use crate::operator::Operator;
use crate::ports::{Input, Output, Source};
use crate::status::{Failure, NodeResult};
use crate::tree::NodeId;
use crate::value::{PortValue, Value};

/// A leaf node's behaviour. `W` is the world the tree acts on (e.g. the robot's HAL); it
/// may be a trait object (`dyn Hal`), which its owner lends the tree for each tick.
///
/// Synchronous leaves implement only [`Leaf::on_start`] and return Success or Failure.
/// Asynchronous (stateful) leaves, declared `async` in their manifest, may return Running;
/// they are then ticked with [`Leaf::on_running`] until they finish or are halted.
pub trait Leaf<W: ?Sized>: Send {
    /// First tick after the node was idle.
    fn on_start(&mut self, cx: &mut Ctx<'_, W>) -> NodeResult;
    /// Following ticks while the node is Running; defaults to re-running `on_start`.
    fn on_running(&mut self, cx: &mut Ctx<'_, W>) -> NodeResult {
        self.on_start(cx)
    }
    /// The node was Running and is being halted: stop what it started.
    fn on_halted(&mut self, _cx: &mut Ctx<'_, W>) {}
}

/// What a leaf sees while it is ticked: the world, its ports, the time.
pub struct Ctx<'a, W: ?Sized> {
    /// The world the tree acts on.
    pub world: &'a mut W,
    pub(crate) bb: &'a mut Blackboard,
    pub(crate) now: Duration,
    pub(crate) node: NodeId,
    pub(crate) path: &'a str,
    pub(crate) observers: &'a mut [Box<dyn Observer>],
    pub(crate) operator: &'a dyn Operator,
}

impl<W: ?Sized> Ctx<'_, W> {
    /// Tree time of this tick (from the injected clock).
    #[inline]
    pub fn now(&self) -> Duration {
        self.now
    }

    /// Path of the node being ticked.
    pub fn path(&self) -> &str {
        self.path
    }

    /// Id of the node being ticked.
    pub fn node(&self) -> NodeId {
        self.node
    }

    /// Read an input port. An unset port, an empty or mistyped key, or a value outside the
    /// port's declared range or choices is a failure naming the port.
    #[inline]
    pub fn get<T: PortValue + Clone>(&self, port: &Input<T>) -> Result<T, Failure> {
        match &port.source {
            // Checked against the declaration when the tree was built.
            Source::Literal(v) => Ok(v.clone()),
            Source::Slot(s) => {
                let v = self.bb.read(*s).map_err(|e| port_failure(port.name, e))?;
                let refused = port.accepts.as_ref().and_then(|accepts| {
                    let value = self.bb.slot_value(*s)?;
                    accepts.refusal(port.name, value)
                });
                match refused {
                    Some(why) => Err(Failure::port(port.name, why)),
                    None => Ok(v),
                }
            }
            Source::Unset => Err(Failure::new(
                "port",
                format!("port '{}' is not set", port.name),
            )),
        }
    }

    /// Read an optional input port: `None` when the tree file left it unset.
    pub fn try_get<T: PortValue + Clone>(&self, port: &Input<T>) -> Result<Option<T>, Failure> {
        match port.source {
            Source::Unset => Ok(None),
            _ => self.get(port).map(Some),
        }
    }

    /// Read an optional input port that may name a key nothing has written yet: `None`
    /// when it is unset or its key is empty.
    pub fn try_get_written<T: PortValue + Clone>(
        &self,
        port: &Input<T>,
    ) -> Result<Option<T>, Failure> {
        match port.source {
            Source::Slot(s) if self.bb.slot_value(s).is_none() => Ok(None),
            _ => self.try_get(port),
        }
    }

    /// Read an input port and turn its value into a `U` with `check`; a refusal is a
    /// `port` failure naming the port.
    pub fn read<T: PortValue + Clone, U>(
        &self,
        port: &Input<T>,
        check: impl Fn(&T) -> Result<U, String>,
    ) -> Result<U, Failure> {
        let v = self.get(port)?;
        check(&v).map_err(|why| Failure::port(port.name, why))
    }

    /// [`Ctx::read`] for an optional port: `None` when it is unset.
    pub fn read_opt<T: PortValue + Clone, U>(
        &self,
        port: &Input<T>,
        check: impl Fn(&T) -> Result<U, String>,
    ) -> Result<Option<U>, Failure> {
        match self.try_get(port)? {
            Some(v) => check(&v)
                .map(Some)
                .map_err(|why| Failure::port(port.name, why)),
            None => Ok(None),
        }
    }

    /// [`Ctx::read`] for a port that may name a key nothing has written yet: `None` when
    /// it is unset or its key is empty.
    pub fn read_written<T: PortValue + Clone, U>(
        &self,
        port: &Input<T>,
        check: impl Fn(&T) -> Result<U, String>,
    ) -> Result<Option<U>, Failure> {
        match self.try_get_written(port)? {
            Some(v) => check(&v)
                .map(Some)
                .map_err(|why| Failure::port(port.name, why)),
            None => Ok(None),
        }
    }

    /// Write an output port (no-op when it is not connected).
    #[inline]
    pub fn set<T: PortValue>(&mut self, port: &Output<T>, value: T) -> Result<(), Failure> {
        match port.slot {
            Some(s) => self
                .bb
                .write(s, value.into_value())
                .map_err(|e| port_failure(port.name, e)),
            None => Ok(()),
        }
    }

    /// Who answers this tree's questions (see [`crate::Tree::set_operator`]).
    pub fn operator(&self) -> &dyn Operator {
        self.operator
    }

    /// The whole blackboard, read-only.
    pub fn blackboard(&self) -> &Blackboard {
        self.bb
    }

    /// Send a log line to the tree's observers.
    pub fn log(&mut self, message: &str) {
        for o in self.observers.iter_mut() {
            o.on_log(self.now, self.node, self.path, message);
        }
    }

    /// Tell the tree's observers what the leaf estimated of its world: `quantity` names it
    /// with its unit (`erl_mm`, `pad_offset_mm`, `coverage`), `value` is the estimate (a
    /// number, a flag, or a point as a list of floats).
    pub fn estimate(&mut self, quantity: &str, value: impl Into<Value>) {
        let value = value.into();
        for o in self.observers.iter_mut() {
            o.on_estimate(self.now, self.node, self.path, quantity, &value);
        }
    }
}

fn port_failure(port: &str, e: crate::blackboard::BlackboardError) -> Failure {
    Failure::new("blackboard", format!("port '{port}': {e}"))
}
