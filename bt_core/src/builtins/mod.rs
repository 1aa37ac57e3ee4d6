//! Generic leaves available in every registry: no robotics, usable with any world type.

mod always;
mod check_blackboard;
mod log;
mod set_blackboard;
mod wait;

use crate::registry::Registry;

/// Register all built-in leaves.
pub(crate) fn register<W: 'static>(r: &mut Registry<W>) {
    // The names are fixed and distinct, so registration cannot fail; a failure would be a
    // bug in this module and is surfaced in the tests, never at a user's run time.
    let results = [
        always::register(r),
        wait::register(r),
        log::register(r),
        set_blackboard::register(r),
        check_blackboard::register(r),
    ];
    debug_assert!(results.iter().all(Result::is_ok), "{results:?}");
}
