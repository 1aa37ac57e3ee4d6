//! Generic leaves available in every registry: no robotics, usable with any world type.

mod always;
mod check_blackboard;
mod confirm;
mod log;
mod set_blackboard;
mod wait;

use crate::registry::Registry;

impl<W: ?Sized + 'static> Registry<W> {
    /// A registry with the generic built-in leaves (AlwaysSuccess, Wait, Log, Confirm, …).
    pub fn with_builtins() -> Self {
        let mut r = Self::new();
        // The names are fixed and distinct, so registration cannot fail; a failure would
        // be a bug in this module and is surfaced in the tests, never at a user's run time.
        let results = [
            always::register(&mut r),
            wait::register(&mut r),
            log::register(&mut r),
            set_blackboard::register(&mut r),
            check_blackboard::register(&mut r),
            confirm::register(&mut r),
        ];
        debug_assert!(results.iter().all(Result::is_ok), "{results:?}");
        r
    }
}

#[cfg(test)]
mod failures_declared;
