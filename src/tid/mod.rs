//! Tape initial detachment (TID) in the simulator: the paper's Table I scenarios, trials of
//! repeated attempts (align the nail, scratch), demonstrations recorded from the scripted
//! experts, and the MCAP files they are kept in.
//!
//! A trial is one world (scenario and seed) and one policy; each attempt runs the tree
//! AlignFingertip → ScratchTapeEdge on it again, so a later attempt starts from whatever
//! the earlier ones lifted, as repeated scratching does.

pub mod demos;
pub mod eval;
pub mod mcap_io;
pub mod plot;
pub mod report;
pub mod scenario;
pub mod trial;

pub use scenario::TidScenario;
pub use trial::{AttemptOutcome, TidOutcome, TidSpec, tid_trial};
