//! The run machinery: a tree ticked against a robot until it ends, and what is known of
//! it afterwards.
//!
//! - [`World`]: the robot (the simulator of a scenario, or real drivers) behind the
//!   safety envelope ([`Watched`]), recording its [`Telemetry`] as it steps; what a
//!   backend may tell beyond its sensors is [`Backend`].
//! - [`load_tree`], [`procedure_tree`]: the tree to run and the files it came from.
//! - [`Run`]: one run — step tracking, live progress, the recording, the tick loop
//!   ([`tick_loop`]) and the [`RunReport`]. `redress run`, every evaluation and the
//!   tests run trees this way; [`run_procedure`] runs a catalog procedure in a simulated
//!   world and says what the simulator knows at the end ([`EndTruth`]).

mod backend;
mod estimate_tracker;
pub mod estimates;
mod execute;
pub mod live;
pub mod operator;
pub mod pace;
mod procedure;
pub mod report;
mod robot;
mod safety_words;
mod skill_scopes;
pub mod step_map;
pub mod steps;
mod stop;
mod telemetry;
pub mod tick_loop;
mod tree_file;
mod world;

pub use backend::{Backend, truth_of_sim};
pub use estimate_tracker::EstimateTracker;
pub use estimates::{EstimateRow, Measured};
pub use execute::{Ran, Recording, Run, TickHook};
pub use procedure::{EndTruth, end_truth, run_procedure};
pub use report::RunReport;
pub use robot::{Robot, SimRobot, Watched};
pub use safety_words::describe;
pub use skill_scopes::SkillScopes;
pub use stop::Stopped;
pub use telemetry::{Telemetry, TelemetryHandle};
pub use tick_loop::{Finish, Outcome, Settings};
pub use tree_file::{LoadedTree, TreeFiles, load_tree, procedure_tree};
pub use world::World;
