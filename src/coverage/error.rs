//! Why coverage cannot be measured from a set of recordings: the file, and what is wrong.

use thiserror::Error;

use crate::record::RecordError;

/// Why coverage cannot be measured.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
pub enum CoverageError {
    /// A recording cannot be read, or does not say what its tree did.
    #[error(transparent)]
    Record(#[from] RecordError),
    /// A recording that does not hold its whole run.
    #[error(
        "{path}: {why}; coverage needs whole runs: record the run again (a run that ends, fails or is interrupted with Ctrl-C is finalised)"
    )]
    Incomplete {
        /// The file.
        path: String,
        /// How it ends.
        why: String,
    },
    /// Nothing to measure.
    #[error("no recordings given; expected one or more .mcap files written by `redress run`")]
    NoRecordings,
}
