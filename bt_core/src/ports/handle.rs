//! Typed port handles that leaves resolve once, when the tree is built.

use std::marker::PhantomData;

use super::accepts::Accepts;
use crate::blackboard::SlotId;

/// Where an input port's value comes from.
#[derive(Clone, Debug)]
pub(crate) enum Source<T> {
    Literal(T),
    Slot(SlotId),
    Unset,
}

/// An input port of type `T`, read with [`crate::Ctx::get`].
#[derive(Clone, Debug)]
pub struct Input<T> {
    pub(crate) name: &'static str,
    pub(crate) source: Source<T>,
    /// What a value read from the blackboard must be, when the port declares a range or
    /// choices (a literal was checked when bound). Boxed: most ports declare neither,
    /// and leaves hold many handles.
    pub(crate) accepts: Option<Box<Accepts>>,
}

/// An output port of type `T`, written with [`crate::Ctx::set`]; a no-op when not connected.
#[derive(Clone, Debug)]
pub struct Output<T> {
    pub(crate) name: &'static str,
    pub(crate) slot: Option<SlotId>,
    pub(crate) _t: PhantomData<fn(T)>,
}

/// An in/out port: read through `input`, written through `output`.
#[derive(Clone, Debug)]
pub struct InOut<T> {
    /// The reading side.
    pub input: Input<T>,
    /// The writing side.
    pub output: Output<T>,
}

impl<T> Input<T> {
    /// The port's name.
    pub fn name(&self) -> &'static str {
        self.name
    }
    /// Whether the tree file connected or set the port (or it has a default).
    pub fn is_set(&self) -> bool {
        !matches!(self.source, Source::Unset)
    }
    /// The value the tree file wrote (or the port's default), when it is not a key: for
    /// checks across ports a node makes when it is built.
    pub fn literal(&self) -> Option<&T> {
        match &self.source {
            Source::Literal(v) => Some(v),
            _ => None,
        }
    }
}

impl<T> AsRef<Input<T>> for Input<T> {
    fn as_ref(&self) -> &Input<T> {
        self
    }
}

impl<T> AsRef<Input<T>> for InOut<T> {
    fn as_ref(&self) -> &Input<T> {
        &self.input
    }
}

impl<T> Output<T> {
    /// Whether the port is connected to a blackboard key.
    pub fn is_connected(&self) -> bool {
        self.slot.is_some()
    }
}
