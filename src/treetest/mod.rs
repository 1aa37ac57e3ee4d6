//! Tree tests: what a tree must do, written next to it, run and judged — the harness
//! behind `redress test` and the end-to-end tests of the shipped trees.
//!
//! A test file (`*.test.ron`) lists tests; each names a catalog procedure or a tree file,
//! its world (a scenario file, seeds, injected faults) and what must hold afterwards. Paths
//! are relative to the test file.
//!
//! ```ron
//! TreeTests(
//!     catalog: "../procedures.ron",
//!     tests: [
//!         Test(
//!             name: "leg",
//!             procedure: "leg",
//!             seeds: [0, 1, 2, 3, 4],
//!             expect: (
//!                 outcome: Success,
//!                 steps_succeeded: All,
//!                 steps_not_run: ["abort"],
//!                 coverage_min: 0.9,
//!                 peak_skin_force_max_n: RegionLimit,
//!             ),
//!         ),
//!         Test(
//!             name: "the end will not lift",
//!             tree: "../lift_tape_end.ron",
//!             scenario: "../scenarios/leg_tape.ron",
//!             faults: [CameraNoTape(from_s: 0.0, until_s: 1000.0)],
//!             expect: (outcome: Failure, failure: (code: "no_tape", node: "align")),
//!         ),
//!     ],
//! )
//! ```
//!
//! - [`load`] finds the files ([`discover`]), reads them ([`read`]: every mistake a
//!   located finding) into what they say ([`spec`]) and resolves their files into a
//!   [`Plan`] of cases, one per test and seed;
//! - [`run_plan`] runs the cases in parallel ([`case`]: one recorded run) and judges each
//!   ([`check`]);
//! - [`summary`], [`junit`] and [`json`] report the results.

pub mod case;
pub mod check;
pub mod discover;
pub mod json;
pub mod junit;
pub mod load;
mod read;
pub mod runner;
pub mod spec;
pub mod summary;

pub use load::{CaseSpec, Plan, TestsError, load};
pub use runner::{CaseResult, Judged, Options, run_plan};
pub use summary::{Totals, write_summary};
