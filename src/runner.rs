//! Ticking a tree against a robot until it finishes or runs out of time.
//!
//! The tree is ticked every `tick` of the robot's time; between two ticks the robot's
//! control loop is stepped until its clock has moved on by `tick` (ten 1 ms steps for
//! the default 10 ms). The tree reads the robot's clock, so a `Wait("1s")` lasts one
//! second of the robot's time, and a run is as deterministic as its backend.

use std::sync::Arc;
use std::time::{Duration, Instant};

use bt_core::{Status, Tree};
use hal::HalError;

use crate::Robot;
use crate::clock::{Pace, RobotTime};

/// How to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Settings {
    /// Robot time between two ticks (> 0).
    pub tick: Duration,
    /// Halt the tree and give up when it is still running after this much robot time.
    pub max_time: Duration,
    /// Pace the run against the wall clock instead of running as fast as possible.
    pub realtime: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            tick: Duration::from_millis(10),
            max_time: Duration::from_secs(600),
            realtime: false,
        }
    }
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Finish {
    /// The root returned Success or Failure.
    Done(Status),
    /// The root was still Running at the time limit; the tree has been halted.
    StillRunning,
    /// The robot's control loop failed; the tree has been halted.
    Backend(HalError),
}

/// What a run did.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// How it ended.
    pub finish: Finish,
    /// Number of ticks of the root.
    pub ticks: u64,
    /// Robot time from the first tick to the last.
    pub elapsed: Duration,
    /// Wall time the run took.
    pub wall: Duration,
}

/// Tick `tree` against `robot` every `settings.tick` of robot time until the root
/// finishes, a tick at or after `max_time` still returns Running, or the control loop
/// fails (in the last two cases the tree is halted, so leaves stop what they started).
pub fn run(tree: &mut Tree<Robot>, robot: &mut Robot, settings: &Settings) -> Outcome {
    let wall = Instant::now();
    let pace = if settings.realtime {
        Pace::realtime()
    } else {
        Pace::Unpaced
    };
    let time = RobotTime::new(robot.as_ref());
    tree.set_clock(Arc::new(time.clock()));
    let start = robot.clock().now();
    let mut next = start;
    let mut ticks = 0u64;
    let end = |finish, ticks, tree: &Tree<Robot>| Outcome {
        finish,
        ticks,
        elapsed: tree.now().saturating_sub(start),
        wall: wall.elapsed(),
    };
    loop {
        let status = tree.tick(robot);
        ticks += 1;
        if status != Status::Running {
            return end(Finish::Done(status), ticks, tree);
        }
        if tree.now().saturating_sub(start) >= settings.max_time {
            let o = end(Finish::StillRunning, ticks, tree);
            tree.halt(robot);
            return o;
        }
        next = next.saturating_add(settings.tick);
        while robot.clock().now() < next {
            if let Err(e) = robot.control_step() {
                time.follow(robot.as_ref());
                let o = end(Finish::Backend(e), ticks, tree);
                tree.halt(robot);
                return o;
            }
        }
        time.follow(robot.as_ref());
        pace.wait_until(robot.clock().now().saturating_sub(start));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{SimRobot, registry};
    use sim_hal::{Scenario, Site};

    fn tree(text: &str) -> Tree<Robot> {
        match bt_core::load_str(&registry(), "t.ron", text) {
            Ok(l) => l.tree,
            Err(e) => panic!("{}", e.report.render()),
        }
    }

    fn leg() -> (Robot, crate::TelemetryHandle) {
        let r = SimRobot::new(Scenario::new(Site::LowerLeg, 0)).expect("the leg builds");
        let t = r.telemetry();
        (r.into_robot(), t)
    }

    const WAIT: &str = r#"TreeFile(main: "m", trees: { "m": Tree(root: Sequence([Action("Wait", { "duration": "1s" })])) })"#;

    #[test]
    fn a_wait_lasts_its_duration_of_robot_time_with_ten_steps_per_tick() {
        let mut t = tree(WAIT);
        let (mut robot, telemetry) = leg();
        let o = run(&mut t, &mut robot, &Settings::default());
        assert_eq!(o.finish, Finish::Done(Status::Success));
        assert_eq!(o.elapsed, Duration::from_secs(1));
        assert_eq!(o.ticks, 101);
        assert_eq!(telemetry.snapshot().steps, 1000);
        assert_eq!(robot.clock().now(), Duration::from_secs(1));
    }

    #[test]
    fn a_tree_still_running_at_the_limit_is_halted() {
        let mut t = tree(WAIT);
        let (mut robot, _) = leg();
        let settings = Settings {
            tick: Duration::from_millis(100),
            max_time: Duration::from_millis(500),
            realtime: false,
        };
        let o = run(&mut t, &mut robot, &settings);
        assert_eq!(o.finish, Finish::StillRunning);
        assert_eq!(o.elapsed, Duration::from_millis(500));
        assert_eq!(o.ticks, 6);
        assert_eq!(t.status(), bt_core::NodeStatus::Idle);
    }

    #[test]
    fn a_tick_that_is_not_a_whole_number_of_steps_still_keeps_time() {
        let mut t = tree(WAIT);
        let (mut robot, telemetry) = leg();
        let settings = Settings {
            tick: Duration::from_micros(2500),
            ..Settings::default()
        };
        let o = run(&mut t, &mut robot, &settings);
        assert_eq!(o.finish, Finish::Done(Status::Success));
        assert_eq!(o.elapsed, Duration::from_secs(1));
        assert_eq!(telemetry.snapshot().steps, 1000, "steps are never skipped");
    }
}
