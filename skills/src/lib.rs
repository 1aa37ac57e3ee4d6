//! `skills`: the behaviour-tree nodes that make a robot do the work.
//!
//! Every node is written against the [`hal`] traits only, never against a backend: the
//! same tree runs in the simulator and on the robot. The world a tree is ticked with is a
//! [`Robot`], and [`register`] adds every skill to a [`bt_core::Registry`]. Each node
//! declares its ports once ([`bt_core::leaf_ports!`]), with their units and the values
//! they accept; the checks several nodes share are in `checks`.
//!
//! Failure codes shared by all skills: `hal` (a device call failed; the text is the HAL
//! error), `port` (a port value a tree gave cannot be used; the text names the port),
//! `safety` (the safety envelope stopped or refuses motion). Each node documents its own.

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
mod fake;
mod register;
mod robot;

pub use register::register;
pub use robot::Robot;
