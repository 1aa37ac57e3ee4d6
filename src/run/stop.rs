//! A run stopped by its operator: after the tree is halted, a `SafeAbort` of its own runs
//! in the same world (fingers open if they pinch, both arms back off), and what it says of
//! the state it left the robot in is kept for the report.

use std::sync::atomic::AtomicBool;
use std::time::Duration;

use serde::Serialize;

use crate::error::Error;
use crate::run::tick_loop::{self, Finish, Settings};
use crate::run::world::World;

/// The one-leaf tree run after a stop.
const ABORT: &str = r#"TreeFile(main: "stop", trees: { "stop": Tree(root: Action("SafeAbort", { "reason": "stopped by the operator" })) })"#;

/// What the safe abort after a stop did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stopped {
    /// Robot time the abort started, s from the run's start of the robot clock.
    pub at_s: f64,
    /// Robot time the abort took, s.
    pub took_s: f64,
    /// What the abort says of the state it left (its failure's message, or why it could
    /// not finish).
    pub state: String,
    /// Whether the abort backed the arms off as it meant to (false: they hold where they
    /// are, e.g. after a safety stop).
    pub backed_off: bool,
}

/// Run `SafeAbort` in `world` until it ends (at most a minute of robot time).
pub(super) fn safe_abort(
    world: &mut World,
    settings: &Settings,
    on_tick: &mut dyn FnMut(&mut World, Duration),
) -> Result<Stopped, Error> {
    let registry = crate::registry();
    let mut tree = bt_core::load_str(&registry, "stop.ron", ABORT)?.tree;
    let at = world.robot().clock().now();
    let abort_settings = Settings {
        max_time: Duration::from_secs(60),
        ..*settings
    };
    let never = AtomicBool::new(false);
    let outcome = tick_loop::run_until(&mut tree, world, &abort_settings, &never, on_tick);
    let state = match (&outcome.finish, tree.failure()) {
        (_, Some(f)) => f.reason.message.to_string(),
        (Finish::Done(_), None) => "the arms backed off".to_owned(),
        (Finish::StillRunning, None) => "the abort did not finish within a minute".to_owned(),
        (Finish::Backend(e), None) => format!("the robot's control loop failed: {e}"),
    };
    Ok(Stopped {
        at_s: at.as_secs_f64(),
        took_s: outcome.elapsed.as_secs_f64(),
        backed_off: state.contains("stopped and backed off"),
        state,
    })
}
