//! `bt_core`: a generic behaviour-tree engine with typed ports and RON tree files.
//!
//! Trees are written as RON files, validated against a [`Registry`] of leaf types (every
//! error of a file at once, located by file, line and column) and built into a [`Tree`]:
//! a flat arena of nodes ticked without heap allocation. A leaf type declares its ports
//! once, with [`leaf_ports!`]: types, units and the values each accepts. Time comes from an injected
//! [`Clock`]; nothing here reads the wall clock. There is no robotics in this crate.

pub mod blackboard;
mod builtins;
pub mod clock;
pub mod duration;
pub mod export;
pub mod leaf;
pub mod manifest;
pub mod observer;
pub mod operator;
pub mod ports;
pub mod registry;
pub mod status;
pub mod syntax;
pub mod tree;
pub mod value;

pub use blackboard::{Blackboard, BlackboardError, SlotId};
pub use clock::{Clock, ManualClock};
pub use leaf::{Ctx, Leaf};
pub use manifest::{
    BLACKBOARD_FAILURE, FailureSpec, NodeKind, NodeManifest, PLAIN_FAILURE, PORT_FAILURE,
    PortDirection, PortSpec,
};
pub use observer::{ConsoleObserver, Observer, OwnedTransition, Transition, TransitionLog};
pub use operator::{Answer, AutoApprove, Operator, Question, Ticket};
pub use ports::{BuildError, InOut, Input, Output, PortBindings, Range, Renamed, unit_name};
pub use registry::{Registry, RegistryError};
pub use status::{Failure, NodeResult, NodeStatus, Status};
pub use syntax::{
    Diagnostic, LoadError, Loaded, Report, Severity, load, load_file, load_str, validate,
};
pub use tree::{NodeId, NodeInfo, Tree, TreeFailure};
pub use value::{PortType, PortValue, Value};
