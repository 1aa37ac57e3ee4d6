//! `redress`: behaviour-tree tasks for robotic wound redressing.
//!
//! The library behind the `redress` command. Trees are validated, drawn and run with the
//! generic engine `bt_core`; this crate decides which leaves exist ([`registry`]: the
//! built-ins and the [`skills`]), what they act on and how a run goes ([`run`]: the robot
//! behind the safety envelope, the tick loop, steps, the report), what a clinician
//! chooses from ([`catalog`]), how runs are kept ([`record`]), which branches they exercised
//! ([`coverage`]), what a tree must do and whether it does ([`treetest`]), how batches of simulated
//! trials become the paper's tables ([`eval`]) and demonstrations ([`demos`]), whether a
//! real robot can run a tree before it moves ([`preflight`]); [`cli`]
//! parses arguments and prints.

pub mod catalog;
pub mod cli;
pub mod console;
pub mod coverage;
pub mod demos;
pub mod error;
pub mod eval;
pub mod output_file;
pub mod preflight;
pub mod record;
pub mod registry;
pub mod run;
pub mod treetest;

pub use error::Error;
pub use registry::registry;
pub use run::{Robot, SimRobot};
