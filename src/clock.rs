//! Time for `redress run`: simulated steps or the machine's monotonic clock.
//!
//! This is the only module that reads real time or sleeps, so every other part of the
//! crate stays deterministic and testable with simulated time.

use std::sync::Arc;
use std::time::{Duration, Instant};

use bt_core::{Clock, ManualClock};

/// Real monotonic time since the clock was created.
#[derive(Clone, Copy, Debug)]
pub struct MonotonicClock {
    start: Instant,
}

impl MonotonicClock {
    /// A clock whose epoch is now.
    pub fn new() -> Self {
        MonotonicClock {
            start: Instant::now(),
        }
    }
}

impl Default for MonotonicClock {
    fn default() -> Self {
        Self::new()
    }
}

impl Clock for MonotonicClock {
    fn now(&self) -> Duration {
        self.start.elapsed()
    }
}

/// Moves time on between two ticks of a tree.
pub trait Pacer {
    /// The clock the tree must read, sharing this pacer's notion of time.
    fn clock(&self) -> Arc<dyn Clock>;
    /// Let one tick period pass.
    fn wait(&mut self);
    /// Whether the time is the machine's real time (for the summary's wording).
    fn is_realtime(&self) -> bool;
}

/// Simulated time: each wait advances a manual clock by exactly one period, instantly.
#[derive(Clone, Debug)]
pub struct Simulated {
    clock: ManualClock,
    period: Duration,
}

impl Simulated {
    /// Simulated time starting at zero, advancing by `period` per tick.
    pub fn new(period: Duration) -> Self {
        Simulated {
            clock: ManualClock::new(),
            period,
        }
    }
}

impl Pacer for Simulated {
    fn clock(&self) -> Arc<dyn Clock> {
        Arc::new(self.clock.clone())
    }
    fn wait(&mut self) {
        self.clock.advance(self.period);
    }
    fn is_realtime(&self) -> bool {
        false
    }
}

/// Real time: each wait sleeps until the next multiple of the period.
#[derive(Clone, Debug)]
pub struct Realtime {
    clock: MonotonicClock,
    period: Duration,
    next: Duration,
}

impl Realtime {
    /// Real time starting now, with a tick every `period`.
    pub fn new(period: Duration) -> Self {
        Realtime {
            clock: MonotonicClock::new(),
            period,
            next: Duration::ZERO,
        }
    }
}

impl Pacer for Realtime {
    fn clock(&self) -> Arc<dyn Clock> {
        Arc::new(self.clock)
    }
    fn wait(&mut self) {
        // Deadlines are multiples of the period, so a slow tick does not shift later ones.
        self.next = self.next.saturating_add(self.period);
        let now = self.clock.now();
        match self.next.checked_sub(now) {
            Some(left) if !left.is_zero() => std::thread::sleep(left),
            // Overran: start afresh from now rather than firing a burst of late ticks.
            _ => self.next = now,
        }
    }
    fn is_realtime(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simulated_time_advances_by_the_period() {
        let mut p = Simulated::new(Duration::from_millis(10));
        let c = p.clock();
        assert_eq!(c.now(), Duration::ZERO);
        p.wait();
        p.wait();
        assert_eq!(c.now(), Duration::from_millis(20));
    }

    #[test]
    fn realtime_waits_at_least_one_period() {
        let mut p = Realtime::new(Duration::from_millis(5));
        let c = p.clock();
        p.wait();
        assert!(c.now() >= Duration::from_millis(5));
    }
}
