//! The backend's clock: simulated time in the simulator, monotonic time on a robot.

use std::time::Duration;

/// Time since the backend started.
pub trait Clock: Send + Sync {
    /// Current time.
    fn now(&self) -> Duration;
}
