//! Errors of the CLI's commands; rendered for people in [`crate::cli`].

use thiserror::Error;

/// Why a command could not do its job.
#[derive(Debug, Error)]
pub enum CliError {
    /// The tree file cannot be loaded; the report holds every finding.
    #[error(transparent)]
    Load(#[from] bt_core::LoadError),
    /// Writing the command's output failed.
    #[error("cannot write output: {0}")]
    Output(#[from] std::io::Error),
    /// Encoding JSON output failed.
    #[error("cannot write JSON output: {0}")]
    Json(#[from] serde_json::Error),
}
