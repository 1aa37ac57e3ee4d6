//! Time as the tree sees it. bt_core never reads the wall clock: a clock is injected.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

/// A monotonic source of time since an arbitrary epoch.
pub trait Clock: Send + Sync {
    /// The current time since the clock's epoch.
    fn now(&self) -> Duration;
}

/// A clock that only moves when told to: for tests and for simulated time.
///
/// Clones share the same time, so a test can keep one handle and give the other to a tree.
#[derive(Clone, Debug, Default)]
pub struct ManualClock {
    nanos: Arc<AtomicU64>,
}

impl ManualClock {
    /// A clock at time zero.
    pub fn new() -> Self {
        Self::default()
    }

    /// Move time forward by `d`.
    pub fn advance(&self, d: Duration) {
        self.nanos.fetch_add(duration_nanos(d), Ordering::SeqCst);
    }

    /// Set the absolute time (may not go backwards: later values win).
    pub fn set(&self, t: Duration) {
        self.nanos.fetch_max(duration_nanos(t), Ordering::SeqCst);
    }
}

fn duration_nanos(d: Duration) -> u64 {
    u64::try_from(d.as_nanos()).unwrap_or(u64::MAX)
}

impl Clock for ManualClock {
    fn now(&self) -> Duration {
        Duration::from_nanos(self.nanos.load(Ordering::SeqCst))
    }
}
