//! A six-axis force/torque sensor between arm and hand.

use crate::device::Health;
use crate::error::HalError;
use crate::types::{Pose, Stamped, Wrench};

/// A force/torque sensor (an ATI Axia80 in this project).
pub trait ForceTorque: Send {
    /// Latest wrench in the sensor frame, bias removed, with its measurement time.
    fn wrench(&self) -> Stamped<Wrench>;
    /// Latest wrench as the sensor measures it, without the bias (what the safety
    /// envelope watches, so that re-biasing cannot hide a force already applied).
    fn raw_wrench(&self) -> Stamped<Wrench>;
    /// Take the current reading as zero.
    fn bias(&mut self) -> Result<(), HalError>;
    /// Sensor frame pose, world frame.
    fn pose(&self) -> Pose;
    /// Device health (stale when data is older than its deadline).
    fn health(&self) -> Health;
}
