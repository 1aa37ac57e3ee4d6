//! What can go wrong in the library: one typed error that names the input at fault.
//! The command line renders it for people (`crate::cli`).

use thiserror::Error;

/// Why a run, an evaluation or a file could not be made or read.
#[derive(Debug, Error)]
pub enum Error {
    /// The tree file cannot be loaded; the report holds every finding.
    #[error(transparent)]
    Load(#[from] bt_core::LoadError),
    /// The simulated world cannot be set up: a bad scenario or mesh file, located.
    #[error("{0}")]
    Sim(#[from] sim_hal::SimError),
    /// The HAL configuration file is invalid, located.
    #[error("{0}")]
    HalConfig(#[from] hal_drivers::config::ConfigError),
    /// A configured device could not be opened.
    #[error("{0}")]
    Driver(#[from] hal_drivers::real::DriverError),
    /// The procedure catalog is invalid, located.
    #[error("{0}")]
    Catalog(#[from] crate::catalog::CatalogError),
    /// No catalog was given and none was found where one is looked for.
    #[error("{0}")]
    CatalogNotFound(#[from] crate::catalog::CatalogNotFound),
    /// A procedure's parameters do not fit its tree.
    #[error("{0}")]
    Procedure(#[from] crate::catalog::ApplyError),
    /// A run recording cannot be written or read: the file, and what was expected.
    #[error("{0}")]
    Record(#[from] crate::record::RecordError),
    /// Coverage cannot be measured from the recordings given: which file, and why.
    #[error("{0}")]
    Coverage(#[from] crate::coverage::CoverageError),
    /// The robot refused a setting (a non-positive force ceiling, say).
    #[error("the robot refused: {0}")]
    Hal(#[from] hal::HalError),
    /// Encoding a report as JSON failed.
    #[error("cannot encode JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// Writing a file failed.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file.
        path: String,
        /// What failed.
        source: std::io::Error,
    },
}
