//! `sim_hal`: the simulator behind the HAL.
//!
//! A fixed-step (1 kHz), seeded, deterministic world: procedural anatomy of four wound
//! sites (or a loaded mesh), two Panda arms, a dexterous hand with a nail, an F/T sensor
//! with noise, cameras that render depth and masks by projection, and a scanner that
//! returns the skin with reconstruction noise. Every model documents its equation,
//! parameters and where their values come from, in the module where it lives. What only
//! the simulator knows is read through one view, [`truth`].

pub mod anatomy;
pub mod clock;
pub mod contact;
pub mod device;
pub mod error;
pub mod faults;
pub mod scenario;
mod sim;
pub mod tape;
pub mod truth;

pub use anatomy::{Anatomy, Dispenser, Resolution, Site, TapeRoll};
pub use error::SimError;
pub use scenario::{
    Fault, FaultArm, Gauze, GauzePad, MAX_WOUND_OFFSET_MM, Noise, Scenario, TapeStrip,
};
pub use sim::{FINGERTIP_RADIUS, PERIOD, Sim, ready_pose};
pub use truth::{Truth, TruthView};
