//! Why an ACT model cannot be built, trained, read or run.

use thiserror::Error;

/// An ACT failure.
#[derive(Debug, Error)]
pub enum ActError {
    /// The configuration names sizes the network cannot have.
    #[error("bad ACT configuration: {0}")]
    Config(String),
    /// The data cannot train a model.
    #[error("cannot train: {0}")]
    Data(String),
    /// The file is not an ACT model this build reads.
    #[error("not an ACT model: {0}")]
    Format(String),
    /// Reading or writing a file failed.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// The tensor library failed.
    #[error("tensor: {0}")]
    Tensor(#[from] candle_core::Error),
}
