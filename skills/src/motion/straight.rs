//! A straight, position-controlled tool move checked for reach first, and the arm's
//! progress as a node sees it: the two things every multi-phase skill does between phases.

use std::time::Duration;

use bt_core::{Ctx, Failure};
use hal::{ArmCommand, ArmId, CartesianTrajectory, ControlMode, Motion, Pose, StopReason};

use super::reach::{reach, unreachable};
use crate::Robot;
use crate::fail;
use crate::tape::path::{segment, straight_time};
use hal::kinematics::UnreachableReason;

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
    follow(cx, arm, what, |slow| {
        let d = (to.translation.vector - from.translation.vector).norm();
        let turn = from.rotation.angle_to(&to.rotation);
        let secs = (d / speed).max(turn / TURN_SPEED).max(SHORTEST) * slow;
        let t = CartesianTrajectory::straight(
            from,
            to,
            Duration::from_secs_f64(secs),
            Duration::from_millis(10),
        )
        .map_err(|e| Failure::new("stopped", e.to_string()))?;
        Ok(t.waypoints().to_vec())
    })
}

/// How many times slower a move may be retimed when a joint would be too fast for it.
const SLOWER: [f64; 3] = [1.0, 2.0, 4.0];

/// Check and command the path `make(slow)` builds, under position control: a path that
/// needs a joint faster than its limit (near a singularity) is built again `slow` times
/// slower, up to four times, as a planner retimes a path rather than give up on it.
fn follow(
    cx: &mut Ctx<'_, Robot>,
    arm: ArmId,
    what: &str,
    make: impl Fn(f64) -> Result<Vec<hal::Waypoint>, Failure>,
) -> Result<(), Failure> {
    let mut path = Vec::new();
    for (i, slow) in SLOWER.iter().enumerate() {
        path = make(*slow)?;
        match reach(cx.world, arm, &path) {
            Ok(()) => break,
            Err(e)
                if matches!(e.reason, UnreachableReason::TooFast { .. })
                    && i + 1 < SLOWER.len() => {}
            Err(e) => return Err(unreachable(arm, what, path.len(), &e)),
        }
    }
    let t = CartesianTrajectory::new(path).map_err(|e| Failure::new("stopped", e.to_string()))?;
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

/// Height above the table that travel from near the patient keeps to, m: every site's
/// skin lies below 0.13 m (`sim_hal::anatomy`; a real cell sets its patient table so), and
/// 5 cm more leave room for the fingertip; higher, the gripper arm reaching the dispenser
/// across the table nears full stretch and its shoulder a singularity (found in testing).
pub(crate) const TRANSIT_HEIGHT: f64 = 0.18;
/// Travel shorter than this across the table goes straight, m.
const SHORT_HOP: f64 = 0.05;

/// Travel `arm`'s tool to `to` at `speed` as [`straight`] does, but from a start below
/// [`TRANSIT_HEIGHT`] more than [`SHORT_HOP`] away across the table it first rises to that
/// height (or `to`'s, if higher), crosses over, and comes down onto `to`: a tool leaving
/// the patient for the dispenser, or the other way, must not cut across the limb.
pub(crate) fn transit(
    cx: &mut Ctx<'_, Robot>,
    arm: ArmId,
    to: Pose,
    speed: f64,
    what: &str,
) -> Result<(), Failure> {
    let from = cx.world.arm(arm).map_err(fail::hal)?.state().tool;
    let (a, b) = (from.translation.vector, to.translation.vector);
    if a.z >= TRANSIT_HEIGHT || (b - a).xy().norm() < SHORT_HOP {
        return straight(cx, arm, to, speed, what);
    }
    let z = TRANSIT_HEIGHT.max(b.z);
    let up = Pose::from_parts(nalgebra::Translation3::new(a.x, a.y, z), from.rotation);
    let over = Pose::from_parts(nalgebra::Translation3::new(b.x, b.y, z), to.rotation);
    follow(cx, arm, what, |slow| {
        let mut path = vec![hal::Waypoint {
            time: Duration::ZERO,
            pose: from,
        }];
        for (p, q) in [(from, up), (up, over), (over, to)] {
            let t0 = path.last().map(|w| w.time).unwrap_or_default();
            path.extend(segment(&p, &q, t0, straight_time(&p, &q, speed) * slow)?);
        }
        Ok(path)
    })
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
