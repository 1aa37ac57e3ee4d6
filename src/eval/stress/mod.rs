//! `redress eval stress`: every catalog procedure run whole, many times, each in its own
//! randomized world — the skin's mechanics, sensor noise, where the old dressing, its
//! gauze and the dispenser lie, the fresh pad's size ([`draw`]) — in parallel
//! ([`trial`]), reduced to success rates, failure reasons and the peak skin force per
//! phase ([`summary`]), and reported as text ([`report`]), CSV ([`csv`]) and a chart
//! ([`plot`]).

pub mod csv;
pub mod draw;
pub mod plot;
pub mod report;
pub mod summary;
#[cfg(test)]
mod testing;
pub mod trial;

pub use draw::{Draw, Ranges, draw};
pub use trial::{Phase, StressOutcome, StressRecord, StressSpec, Verdict, run_all, stress_trial};
