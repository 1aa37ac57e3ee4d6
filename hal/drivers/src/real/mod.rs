//! The real robot: the configured drivers behind the `hal::Hal` bundle ([`RealHal`]).
//!
//! Every device runs its own I/O thread (the cameras' and the scanner's on Zenoh's);
//! `Hal::control_step` waits for the next 1 ms tick of the machine's monotonic clock and
//! passes the arms' tool poses to what rides on them (the hand's fingertips, the F/T
//! sensor's frame, a camera mounted on a tool). A device the configuration leaves out is
//! missing; skills that need it fail with the HAL's `no … in this HAL`. A device that
//! does not answer, or has not delivered data 2 s after opening, stops the opening with
//! an error naming it and its address (or topics). `Hal::fixtures` gives the calibrated
//! fixtures of the configuration. [`probe`] opens each device on its own, for a
//! preflight that lists every device that fails.

mod arms;
mod bundle;
mod error;
pub mod probe;
#[cfg(feature = "ros2")]
mod sensing;
#[cfg(not(feature = "ros2"))]
mod sensing_off;

pub use arms::base as arm_base;
pub use bundle::{PERIOD, RealHal};
pub use error::DriverError;
