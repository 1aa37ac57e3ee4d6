//! `sim_hal`: the simulator behind the HAL.
//!
//! A fixed-step (1 kHz), seeded, deterministic world: procedural anatomy of four wound
//! sites (or a loaded mesh), two Panda arms, a dexterous hand with a nail, an F/T sensor
//! with noise, cameras that render depth and masks by projection, and a scanner that
//! returns the skin with reconstruction noise. Every model documents its equation,
//! parameters and where their values come from, in the module where it lives.

pub mod anatomy;
pub mod clock;
pub mod contact;
pub mod devices;
pub mod error;
pub mod faults;
pub mod scenario;
mod sim;
pub mod tape;

pub use anatomy::{Anatomy, Resolution, Site, TapeRoll};
pub use error::SimError;
pub use scenario::{Dispenser, Fault, FaultArm, Gauze, GauzePad, Noise, Scenario, TapeStrip};
pub use sim::{FINGERTIP_RADIUS, PERIOD, Sim, ready_pose};
