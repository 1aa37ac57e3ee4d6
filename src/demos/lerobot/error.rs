//! Why a LeRobot dataset cannot be written or read.

use std::path::Path;

use thiserror::Error;

/// Why a LeRobot dataset cannot be written or read: the file (or folder) and what is wrong
/// with it or what was expected there.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{path}: {message}")]
pub struct LerobotError {
    /// The file or folder.
    pub path: String,
    /// What is wrong, or what was expected.
    pub message: String,
}

impl LerobotError {
    /// An error about `path`.
    pub fn at(path: &Path, message: impl Into<String>) -> Self {
        LerobotError {
            path: path.display().to_string(),
            message: message.into(),
        }
    }
}
