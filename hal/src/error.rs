//! Errors of device calls.

use thiserror::Error;

/// A device call that failed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum HalError {
    /// The backend has no such device.
    #[error("no {0} in this HAL")]
    MissingDevice(&'static str),
    /// The safety envelope holds a fault; motion commands are refused until it is cleared.
    #[error("safety fault active: {0}")]
    SafetyFault(String),
    /// A command that cannot be carried out as given.
    #[error("invalid command: {0}")]
    InvalidCommand(String),
    /// The device reported a fault.
    #[error("device fault: {0}")]
    Device(String),
}
