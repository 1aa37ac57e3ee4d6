//! Simulator errors: bad scenario files and bad meshes, located for people.

use thiserror::Error;

/// Something the simulator could not set up.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    /// A scenario file that does not parse or holds invalid values.
    #[error("{path}:{line}:{column}: {message}")]
    Scenario {
        /// File.
        path: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong and what was expected.
        message: String,
    },
    /// A mesh file that cannot be read or is not a valid surface.
    #[error("{path}: {message}")]
    Mesh {
        /// File, as `file:line:column` where a text mesh locates the problem.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// The arms' kinematics could not be set up.
    #[error("kinematics: {0}")]
    Kinematics(String),
}
