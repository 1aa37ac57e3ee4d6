//! Demonstrations for the learned detachment policies: the scripted experts recorded
//! scratching in the simulator ([`record`]) and the MCAP files they are kept in
//! ([`file`]), which `redress train` reads ([`train`]).

pub mod file;
pub mod record;
pub mod train;

pub use file::{DemoFileError, read_episodes, write_episodes};
pub use record::{DemoPlan, record, record_episode};
