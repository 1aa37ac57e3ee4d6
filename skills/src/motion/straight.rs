//! A straight, position-controlled tool move checked for reach first, and the arm's
//! progress as a node sees it: the two things every multi-phase skill does between phases.

use std::time::Duration;

use bt_core::{Ctx, Failure};
use hal::{ArmCommand, ArmId, CartesianTrajectory, ControlMode, Motion, Pose, StopReason};

use super::reach::check_path;
use crate::Robot;
use crate::fail;

/// Slowest turn of the tool, rad/s, in these moves.
const TURN_SPEED: f64 = 0.5;
/// Shortest move, s.
const SHORTEST: f64 = 0.2;

/// Move `arm`'s tool in a straight line to `to` at `speed` m/s (turning at most 0.5 rad/s),
/// under position control, after checking the arm can follow the whole path (`what` names
/// the move in the failure).
pub(crate) fn straight(
    cx: &mut Ctx<'_, Robot>,
    arm: ArmId,
    to: Pose,
    speed: f64,
    what: &str,
) -> Result<(), Failure> {
    let from = cx.world.arm(arm).map_err(fail::hal)?.state().tool;
    let d = (to.translation.vector - from.translation.vector).norm();
    let turn = from.rotation.angle_to(&to.rotation);
    let secs = (d / speed).max(turn / TURN_SPEED).max(SHORTEST);
    let t = CartesianTrajectory::straight(
        from,
        to,
        Duration::from_secs_f64(secs),
        Duration::from_millis(10),
    )
    .map_err(|e| Failure::new("stopped", e.to_string()))?;
    check_path(cx.world, arm, t.waypoints(), what)?;
    cx.world
        .arm(arm)
        .and_then(|a| {
            a.command(ArmCommand::Follow {
                trajectory: t,
                mode: ControlMode::Position,
            })
        })
        .map_err(fail::hal)
}

/// Where `arm`'s motion stands: `None` while it moves, the finished motion (`Done`,
/// `NoContact`, …), or the failure of a motion that was stopped (`safety`, `unreachable`,
/// `stopped`).
pub(crate) fn progress(cx: &mut Ctx<'_, Robot>, arm: ArmId) -> Result<Option<Motion>, Failure> {
    let m = cx.world.arm(arm).map_err(fail::hal)?.state().motion;
    match m {
        Motion::Moving { .. } => match cx.world.safety_fault() {
            Some(why) => Err(Failure::new("safety", why)),
            None => Ok(None),
        },
        Motion::Stopped(StopReason::Safety(why)) => Err(Failure::new("safety", why)),
        Motion::Stopped(StopReason::Unreachable(why)) => Err(Failure::new("unreachable", why)),
        Motion::Stopped(StopReason::Commanded) | Motion::Idle => Err(Failure::new(
            "stopped",
            "the arm's motion was replaced or stopped",
        )),
        done => Ok(Some(done)),
    }
}

/// What a halted node that moved `arm` does: hold the arm where it is (a refusal is
/// logged, since a halt cannot fail).
pub(crate) fn hold_on_halt(cx: &mut Ctx<'_, Robot>, arm: ArmId) {
    if let Err(e) = cx.world.arm(arm).and_then(|a| a.command(ArmCommand::Hold)) {
        let name = match arm {
            ArmId::Hand => "hand",
            ArmId::Gripper => "gripper",
        };
        cx.log(&format!("halted, but the {name} arm refused to hold: {e}"));
    }
}
