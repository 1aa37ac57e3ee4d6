//! Device health, reported by every device.

use std::fmt;
use std::time::Duration;

/// Whether a device can be trusted right now.
#[derive(Clone, Debug, PartialEq)]
pub enum Health {
    /// Working and up to date.
    Ok,
    /// Working, but its last data is older than its deadline.
    Stale {
        /// Age of the last data.
        age: Duration,
    },
    /// Not working; the text says why.
    Fault(String),
}

impl Health {
    /// Whether the device is Ok.
    pub fn is_ok(&self) -> bool {
        matches!(self, Health::Ok)
    }
}

impl fmt::Display for Health {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Health::Ok => f.write_str("ok"),
            Health::Stale { age } => write!(f, "stale ({:.1} ms old)", age.as_secs_f64() * 1e3),
            Health::Fault(why) => write!(f, "fault: {why}"),
        }
    }
}
