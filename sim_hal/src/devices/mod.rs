//! Simulated devices. Each holds what it reports; [`crate::Sim`] updates them every step.

pub mod arm;
pub mod camera;
pub mod cutter;
pub mod force_torque;
pub mod gripper;
pub mod hand;
pub mod inspector;
pub mod scanner;
