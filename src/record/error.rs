//! Why a recording cannot be written or read: the file, and what was expected.

use thiserror::Error;

/// Why a recording cannot be written or read.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
pub enum RecordError {
    /// Creating or writing the file failed.
    #[error("cannot write the recording {path}: {message}")]
    Write {
        /// The file.
        path: String,
        /// What failed.
        message: String,
    },
    /// The file cannot be opened or read.
    #[error("{path}: {message}; expected a run recording (an .mcap file written by `redress run`)")]
    Open {
        /// The file.
        path: String,
        /// What failed.
        message: String,
    },
    /// The file is empty.
    #[error(
        "{path}: the file is empty; expected a run recording (an .mcap file written by `redress run`)"
    )]
    Empty {
        /// The file.
        path: String,
    },
    /// The file is not MCAP at all.
    #[error("{path}: not an MCAP file ({why}); expected a run recording written by `redress run`")]
    NotMcap {
        /// The file.
        path: String,
        /// What gave it away.
        why: String,
    },
    /// A run recording of another format than this build's.
    #[error(
        "{path}: a run recording of format {found}; this build reads format {}: record the run again with this build",
        super::meta::FORMAT
    )]
    Format {
        /// The file.
        path: String,
        /// The format its `redress.run` names.
        found: String,
    },
    /// A run recording whose metadata or messages do not say what they should.
    #[error("{path}: {what}; expected a run recording written by `redress run`")]
    Malformed {
        /// The file.
        path: String,
        /// Which record, and what it lacks.
        what: String,
    },
    /// The file is MCAP, but not a run recording this build can read.
    #[error("{path}: an MCAP file, but not a run recording of `redress run` ({why})")]
    NotRecording {
        /// The file.
        path: String,
        /// What is missing.
        why: String,
    },
}
