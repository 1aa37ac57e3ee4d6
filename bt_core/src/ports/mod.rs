//! Ports: what a leaf reads and writes, declared once with [`crate::leaf_ports!`], and the typed
//! handles it reads and writes them through.
//!
//! A port's declaration states its type, its unit and the values it accepts (a [`Range`]
//! or a list of choices). The loader checks literals against it when a tree is loaded,
//! with the file's location; a value a port reads from the blackboard is checked when the
//! leaf reads it, and a refused one is a `port` failure naming the port.

mod accepts;
mod bindings;
mod declare;
mod declared;
mod handle;
mod range;
mod renamed;

pub(crate) use accepts::{Accepts, either};
pub(crate) use bindings::Binding;
pub use bindings::{BuildError, PortBindings};
#[doc(hidden)]
pub use declare::default_value;
pub(crate) use declared::accepts_of;
pub(crate) use handle::Source;
pub use handle::{InOut, Input, Output};
pub use range::Range;
pub use renamed::{Renamed, unit_name};
