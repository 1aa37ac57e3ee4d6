//! Evaluations: batches of independent simulated trials reduced to the paper's tables.
//!
//! `placement` is Table II: every (site, strategy, trial) runs as its own trial
//! ([`run::run_trials`]), the trials of each (site, strategy) cell are summarised
//! ([`summary::cells`]) and reported as text tables ([`table`]), CSV ([`csv`]) and an SVG
//! chart ([`plot`]). [`trial`] is the adapter to the simulated placement itself.

pub mod csv;
pub mod faults;
pub mod plot;
pub mod run;
pub mod site;
pub mod stats;
pub mod stress;
pub mod summary;
pub mod table;
#[cfg(test)]
mod testing;
pub mod trial;

pub use run::{Plan, TrialRecord, run_trials};
pub use trial::{Strategy, TrialError, TrialOutcome, TrialSpec, placement_trial};
