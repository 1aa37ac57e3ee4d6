//! Judging a case: each expectation of its test against what the run measured; what did
//! not hold is a [`Miss`] naming the expectation as written, where, and what was measured.
//! One file per subject: how the run ended (`ending`), its steps, what lies on the skin
//! (`world`), its force and time (`bounds`), and the expectation as written.

mod bounds;
mod ending;
mod miss;
mod steps;
mod world;
mod written;

pub use ending::node_matches;
pub use miss::Miss;
pub use written::written;

use super::case::Measured;
use super::spec::{Check, Expectation};

/// What did not hold of `expect` in `m`, in the file's order.
pub fn check(expect: &[Expectation], m: &Measured) -> Vec<Miss> {
    // `steps_succeeded: All` leaves out the steps the test expects not to run.
    let not_run: Vec<&str> = expect
        .iter()
        .filter_map(|e| match &e.check {
            Check::StepsNotRun(n) => Some(n),
            _ => None,
        })
        .flatten()
        .map(String::as_str)
        .collect();
    expect
        .iter()
        .filter_map(|e| {
            judge(&e.check, m, &not_run).map(|measured| Miss {
                expectation: written(&e.check),
                at: e.at.clone(),
                measured,
            })
        })
        .collect()
}

/// `None` when `c` holds in `m`, else what was measured.
fn judge(c: &Check, m: &Measured, not_run: &[&str]) -> Option<String> {
    match c {
        Check::Outcome(o) => ending::outcome(*o, m),
        Check::SafetyFault(want) => ending::safety_fault(*want, m),
        Check::Failure(want) => ending::failure(want, m),
        Check::Cause(want) => ending::cause(want, m),
        Check::FailureSeen(want) => ending::failure_seen(want, m),
        Check::FaultStruck(want) => ending::fault_struck(*want, m),
        Check::BreachesMax(n) => bounds::breaches(*n, m),
        Check::ArmsStill(want) => ending::arms_still(*want, m),
        Check::StepsRun(names) => steps::run(names, m),
        Check::StepsNotRun(names) => steps::not_run(names, m),
        Check::StepsSucceeded(which) => steps::succeeded(which, m, not_run),
        Check::CoverageMin(min) => world::coverage_min(*min, m),
        Check::WrinklesMax(n) => world::wrinkles_max(*n, m),
        Check::Strips(n) => world::strips(*n, m),
        Check::StripsReleased(want) => world::strips_released(*want, m),
        Check::StripLengthMinMm(min) => world::strip_length_min_mm(*min, m),
        Check::StripLengthMaxMm(max) => world::strip_length_max_mm(*max, m),
        Check::DressingOff(want) => world::dressing_off(*want, m),
        Check::PadOffsetMaxMm(max) => world::pad_offset_max_mm(*max, m),
        Check::PadFlatMin(min) => world::pad_flat_min(*min, m),
        Check::PeakSkinForceMax(bound) => bounds::peak_skin_force(bound, m),
        Check::TimeMaxS(max) => bounds::time(*max, m),
    }
}
