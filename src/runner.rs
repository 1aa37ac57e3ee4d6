//! Ticking a tree until it finishes or runs out of time.

use std::time::Duration;

use bt_core::{Status, Tree};

use crate::clock::Pacer;

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Finish {
    /// The root returned Success or Failure.
    Done(Status),
    /// The root was still Running at the time limit; the tree has been halted.
    StillRunning,
}

/// What a run did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Outcome {
    /// How it ended.
    pub finish: Finish,
    /// Number of ticks of the root.
    pub ticks: u64,
    /// Tree time of the last tick.
    pub elapsed: Duration,
}

/// Tick `tree` once per period of `pacer` until the root finishes or a tick at or after
/// `max_time` still returns Running (then the tree is halted, so leaves stop what they
/// started).
pub fn run<W>(
    tree: &mut Tree<W>,
    world: &mut W,
    pacer: &mut dyn Pacer,
    max_time: Duration,
) -> Outcome {
    tree.set_clock(pacer.clock());
    let mut ticks = 0u64;
    loop {
        let status = tree.tick(world);
        ticks += 1;
        if status != Status::Running {
            return Outcome {
                finish: Finish::Done(status),
                ticks,
                elapsed: tree.now(),
            };
        }
        if tree.now() >= max_time {
            let elapsed = tree.now();
            tree.halt(world);
            return Outcome {
                finish: Finish::StillRunning,
                ticks,
                elapsed,
            };
        }
        pacer.wait();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clock::Simulated;
    use crate::{World, registry};

    fn tree(text: &str) -> Tree<World> {
        match bt_core::load_str(&registry(), "t.ron", text) {
            Ok(l) => l.tree,
            Err(e) => panic!("{}", e.report.render()),
        }
    }

    const WAIT: &str = r#"TreeFile(main: "m", trees: { "m": Tree(root: Sequence([Action("Wait", { "duration": "1s" })])) })"#;

    #[test]
    fn a_wait_finishes_after_its_duration_of_simulated_time() {
        let mut t = tree(WAIT);
        let mut p = Simulated::new(Duration::from_millis(10));
        let o = run(&mut t, &mut World, &mut p, Duration::from_secs(600));
        assert_eq!(o.finish, Finish::Done(Status::Success));
        assert_eq!(o.elapsed, Duration::from_secs(1));
        assert_eq!(o.ticks, 101);
    }

    #[test]
    fn a_tree_still_running_at_the_limit_is_halted() {
        let mut t = tree(WAIT);
        let mut p = Simulated::new(Duration::from_millis(100));
        let o = run(&mut t, &mut World, &mut p, Duration::from_millis(500));
        assert_eq!(o.finish, Finish::StillRunning);
        assert_eq!(o.elapsed, Duration::from_millis(500));
        assert_eq!(o.ticks, 6);
        assert_eq!(t.status(), bt_core::NodeStatus::Idle);
    }
}
