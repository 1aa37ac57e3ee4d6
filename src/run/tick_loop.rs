//! Ticking a tree against a robot until it finishes or runs out of time.
//!
//! The tree is ticked every `tick` of the robot's time; between two ticks the robot's
//! control loop is stepped until its clock has moved on by `tick` (ten 1 ms steps for
//! the default 10 ms). The tree reads the robot's clock, so a `Wait("1s")` lasts one
//! second of the robot's time, and a run is as deterministic as its backend.
//!
//! A run can be stopped from outside (Ctrl-C, see [`catch_interrupts`]): the flag is read
//! once per tick, and the tree is then halted like at the time limit, so that leaves stop
//! what they started and a recording is finalised.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

use bt_core::{Status, Tree};
use hal::HalError;

use crate::Robot;
use crate::run::pace::{Pace, RobotTime};
use crate::run::world::World;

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
    /// The stop flag (Ctrl-C) ended the run: the tree was halted while running, and
    /// `finish` is then [`Finish::StillRunning`].
    pub interrupted: bool,
}

/// Set by the Ctrl-C handler of [`catch_interrupts`]; read by [`run_with`].
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Make Ctrl-C (and SIGTERM, SIGHUP) stop runs instead of the process: the first one sets
/// the flag [`run_with`] reads every tick, which halts the tree and returns; a second one
/// exits at once (status 130), leaving a recording readable up to its last chunk.
/// Installing twice is harmless; the error says why the handler could not be installed.
pub fn catch_interrupts() -> Result<(), String> {
    static INSTALLED: OnceLock<Result<(), String>> = OnceLock::new();
    INSTALLED
        .get_or_init(|| {
            ctrlc::set_handler(|| {
                if INTERRUPTED.swap(true, Ordering::SeqCst) {
                    std::process::exit(130);
                }
            })
            .map_err(|e| e.to_string())
        })
        .clone()
}

/// Whether Ctrl-C has been pressed since [`catch_interrupts`].
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::Relaxed)
}

/// Tick `tree` in `world` every `settings.tick` of robot time until the root finishes, a
/// tick at or after `max_time` still returns Running, or the control loop fails (in the
/// last two cases the tree is halted, so leaves stop what they started).
pub fn run(tree: &mut Tree<Robot>, world: &mut World, settings: &Settings) -> Outcome {
    run_with(tree, world, settings, &mut |_, _| {})
}

/// [`run`], calling `on_tick(world, now)` after every tick (the world as it was when the
/// tick read it, at robot time `now`) and once more after a halt; stops early, halting the
/// tree, when Ctrl-C was pressed after [`catch_interrupts`].
pub fn run_with(
    tree: &mut Tree<Robot>,
    world: &mut World,
    settings: &Settings,
    on_tick: &mut dyn FnMut(&mut World, Duration),
) -> Outcome {
    run_until(tree, world, settings, &INTERRUPTED, on_tick)
}

/// [`run_with`], stopped by `stop` instead of Ctrl-C (for tests and embedders).
pub fn run_until(
    tree: &mut Tree<Robot>,
    world: &mut World,
    settings: &Settings,
    stop: &AtomicBool,
    on_tick: &mut dyn FnMut(&mut World, Duration),
) -> Outcome {
    let wall = Instant::now();
    let pace = if settings.realtime {
        Pace::realtime()
    } else {
        Pace::Unpaced
    };
    let time = RobotTime::new(world.robot());
    tree.set_clock(Arc::new(time.clock()));
    let start = world.robot().clock().now();
    let mut next = start;
    let mut ticks = 0u64;
    let end = |finish, ticks, tree: &Tree<Robot>| Outcome {
        finish,
        ticks,
        elapsed: tree.now().saturating_sub(start),
        wall: wall.elapsed(),
        interrupted: false,
    };
    // Halting emits transitions too: the observer sees them, then `on_tick` once more.
    fn halt(
        tree: &mut Tree<Robot>,
        world: &mut World,
        on_tick: &mut dyn FnMut(&mut World, Duration),
        o: Outcome,
    ) -> Outcome {
        tree.halt(world.robot());
        on_tick(world, tree.now());
        o
    }
    loop {
        let status = tree.tick(world.robot());
        ticks += 1;
        on_tick(world, tree.now());
        if status != Status::Running {
            return end(Finish::Done(status), ticks, tree);
        }
        if tree.now().saturating_sub(start) >= settings.max_time {
            let o = end(Finish::StillRunning, ticks, tree);
            return halt(tree, world, on_tick, o);
        }
        if stop.load(Ordering::Relaxed) {
            let o = Outcome {
                interrupted: true,
                ..end(Finish::StillRunning, ticks, tree)
            };
            return halt(tree, world, on_tick, o);
        }
        next = next.saturating_add(settings.tick);
        let robot = world.robot();
        while robot.clock().now() < next {
            if let Err(e) = robot.control_step() {
                time.follow(robot);
                let o = end(Finish::Backend(e), ticks, tree);
                return halt(tree, world, on_tick, o);
            }
        }
        time.follow(robot);
        pace.wait_until(robot.clock().now().saturating_sub(start));
        // A person deciding at a gate decides in their own time: while a question waits,
        // the world goes on no faster than real time, so that a gate's timeout is the
        // operator's time too (the robot holds still; the patient does not freeze).
        if !settings.realtime && tree.operator().waiting() {
            std::thread::sleep(settings.tick);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::registry;
    use sim_hal::{Scenario, Site};

    fn tree(text: &str) -> Tree<Robot> {
        match bt_core::load_str(&registry(), "t.ron", text) {
            Ok(l) => l.tree,
            Err(e) => panic!("{}", e.report.render()),
        }
    }

    fn leg() -> (World, crate::run::TelemetryHandle) {
        let w = World::simulated(Scenario::new(Site::LowerLeg, 0), None).expect("the leg builds");
        let t = w.telemetry.clone();
        (w, t)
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
        assert_eq!(robot.robot().clock().now(), Duration::from_secs(1));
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
    fn on_tick_sees_every_tick_and_the_halt_and_a_stop_flag_ends_the_run() {
        let mut t = tree(WAIT);
        let (mut robot, _) = leg();
        let mut seen = Vec::new();
        let stop = AtomicBool::new(false);
        let o = run_until(
            &mut t,
            &mut robot,
            &Settings::default(),
            &stop,
            &mut |_, now| seen.push(now),
        );
        assert_eq!(o.finish, Finish::Done(Status::Success));
        assert!(!o.interrupted);
        assert_eq!(seen.len() as u64, o.ticks, "once per tick");
        assert_eq!(seen.last(), Some(&Duration::from_secs(1)));

        let mut t = tree(WAIT);
        let (mut robot, _) = leg();
        let mut calls = 0;
        let o = run_until(
            &mut t,
            &mut robot,
            &Settings::default(),
            &stop,
            &mut |_, now| {
                calls += 1;
                if now >= Duration::from_millis(300) {
                    stop.store(true, Ordering::Relaxed);
                }
            },
        );
        assert!(o.interrupted);
        assert_eq!(o.finish, Finish::StillRunning);
        assert_eq!(o.elapsed, Duration::from_millis(300));
        assert_eq!(o.ticks, 31);
        assert_eq!(calls, 32, "every tick, then the halt");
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
