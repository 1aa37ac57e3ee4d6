//! `skills`: the behaviour-tree nodes that make a robot do the work.
//!
//! Every node is written against the [`hal`] traits only, never against a backend: the
//! same tree runs in the simulator and on the robot. The world a tree is ticked with is a
//! [`Robot`], and [`register`] adds every skill to a [`bt_core::Registry`]. Each node
//! declares its ports once ([`bt_core::leaf_ports!`]), with their units and the values
//! they accept; the checks several nodes share are in `checks`.
//!
//! Each node declares the failure codes it can return, with what each means, in its
//! manifest ([`bt_core::NodeManifest::failure`]; `redress nodes NAME` lists them); the
//! codes several share (`hal`, `safety`, `stopped`, `unreachable`, `trajectory`) are
//! declared once in `fail`, and the engine adds `port` and `blackboard` for its ports. A
//! test reads the sources and checks that a skill declares exactly the codes it returns.

pub mod detach;
pub mod devices;
pub mod dressing;
pub mod motion;
pub mod perception;
pub mod placement;
pub mod roll;
pub mod sensing;
pub mod tape;

mod checks;
mod fail;
#[cfg(test)]
mod failures_declared;
#[cfg(test)]
mod fake;
mod register;
mod robot;

pub use register::register;
pub use robot::Robot;
