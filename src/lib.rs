//! `redress`: behaviour-tree tasks for robotic wound redressing.
//!
//! The library behind the `redress` command. Trees are validated, drawn and run with the
//! generic engine `bt_core`; this crate decides which leaves exist ([`registry`]: the
//! built-ins and the [`skills`]), what they act on ([`Robot`]: the simulator behind the
//! safety envelope, see [`world`]), how time passes ([`runner`]) and how results reach a
//! person (miette reports, summaries).

pub mod catalog;
pub mod cli;
pub mod clock;
pub mod diagnostics;
pub mod error;
pub mod eval;
pub mod execute;
pub mod progress;
pub mod record;
mod registry;
pub mod run_report;
pub mod runner;
pub mod steps;
pub mod tid;
pub mod world;

pub use error::CliError;
pub use registry::registry;
pub use world::{Backend, Robot, SimRobot, Telemetry, TelemetryHandle, Watched};
