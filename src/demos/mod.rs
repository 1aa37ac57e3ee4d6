//! Demonstrations for the learned detachment policies: the scripted experts recorded
//! scratching in the simulator ([`record`]) and the MCAP files they are kept in
//! ([`file`]), which `redress train` reads ([`train`]); with the `lerobot` feature, the
//! same demonstrations as a LeRobot dataset (`lerobot`).

pub mod file;
#[cfg(feature = "lerobot")]
pub mod lerobot;
pub mod record;
pub mod train;

pub use file::{DemoFileError, read_episodes, write_episodes};
pub use record::{DemoPlan, record, record_episode};
