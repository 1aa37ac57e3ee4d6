//! A tape cutter: the blade of the tape dispenser the roll sits on.

use crate::device::Health;
use crate::error::HalError;
use crate::types::Vec3;

/// A blade that cuts tape where it crosses it.
pub trait Cutter: Send {
    /// Where the blade's edge is, world frame (a tape span pulled across this point is cut).
    fn blade(&self) -> Vec3;
    /// Cut: `Ok(true)` when a tape crossed the blade and was cut, `Ok(false)` when none
    /// lay across it.
    fn cut(&mut self) -> Result<bool, HalError>;
    /// Device health.
    fn health(&self) -> Health;
}
