//! A straight, position-controlled tool move checked for reach first, and the arm's
//! progress as a node sees it: the two things every multi-phase skill does between phases.

use std::time::Duration;

use bt_core::{Ctx, Failure};
use hal::{ArmCommand, ArmId, CartesianTrajectory, ControlMode, Motion, Pose, StopReason, Vec3};

use super::path::{Turn, segment_turning, turning_time};
use super::reach::fit;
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
    follow(cx, arm, what, t.waypoints())
}

/// Command `path` under position control once [`fit`] has checked it and slowed it
/// where the joints need it (near a singularity), as a planner retimes a path rather
/// than give up on it.
fn follow(
    cx: &mut Ctx<'_, Robot>,
    arm: ArmId,
    what: &str,
    path: &[hal::Waypoint],
) -> Result<(), Failure> {
    let path = fit(cx, &[(arm, path)], what)?;
    command(cx, arm, path)
}

/// Command the first of `paths` (as [`fit`] returns them) under position control.
fn command(
    cx: &mut Ctx<'_, Robot>,
    arm: ArmId,
    paths: Vec<Vec<hal::Waypoint>>,
) -> Result<(), Failure> {
    let path = paths.into_iter().next().unwrap_or_default();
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
/// The height travel keeps to when [`TRANSIT_HEIGHT`] is out of reach, m: still 2.5 cm above
/// every site's skin. Found in `redress eval stress`: the hand arm over the far side of the
/// hip, its elbow nearly straight, could not rise to 0.18 m there (stopped 0.1 mm short).
const LOW_TRANSIT_HEIGHT: f64 = 0.155;
/// Travel shorter than this across the table goes straight, m.
const SHORT_HOP: f64 = 0.05;

/// Travel `arm`'s tool to `to` at `speed` as [`straight`] does, but from a start below
/// [`TRANSIT_HEIGHT`] more than [`SHORT_HOP`] away across the table it first rises to that
/// height (or `to`'s, if higher), crosses over, and comes down onto `to`: a tool leaving
/// the patient for the dispenser, or the other way, must not cut across the limb. Out of
/// reach at that height, it keeps to [`LOW_TRANSIT_HEIGHT`] instead.
pub(crate) fn transit(
    cx: &mut Ctx<'_, Robot>,
    arm: ArmId,
    to: Pose,
    speed: f64,
    what: &str,
) -> Result<(), Failure> {
    let from = cx.world.arm(arm).map_err(fail::hal)?.state().tool;
    if let [_] = transit_corners(&from, &to, TRANSIT_HEIGHT)[..] {
        return straight(cx, arm, to, speed, what);
    }
    over(cx, arm, &[from], &to, speed, what)
}

/// How far a tool resting on a surface moves straight off it before travelling, m: past
/// the tissue's give under the pad (a few mm, `sim_hal::tissue`) with room to spare.
const LIFT_OFF: f64 = 0.008;

/// [`transit`] for a tool resting on a surface (a limb, the roll): straight off it along
/// `away` (unit, out of the surface) by [`LIFT_OFF`] first. Over a convex surface the
/// straight line from the contact to a point above another part of it starts into the
/// surface: found in `redress eval stress`, where the nail, moving from its scratch to
/// over the flap on the roll, pushed sideways into the roll up to the force limit.
pub(crate) fn leave(
    cx: &mut Ctx<'_, Robot>,
    arm: ArmId,
    away: Vec3,
    to: Pose,
    speed: f64,
    what: &str,
) -> Result<(), Failure> {
    let from = cx.world.arm(arm).map_err(fail::hal)?.state().tool;
    let mut off = from;
    off.translation.vector += away * LIFT_OFF;
    over(cx, arm, &[from, off], &to, speed, what)
}

/// Move through `start` (the first where the tool is now), then over to `to` at
/// [`TRANSIT_HEIGHT`], or at [`LOW_TRANSIT_HEIGHT`] when the first is out of reach.
fn over(
    cx: &mut Ctx<'_, Robot>,
    arm: ArmId,
    start: &[Pose],
    to: &Pose,
    speed: f64,
    what: &str,
) -> Result<(), Failure> {
    let Some(last) = start.last() else {
        return Ok(());
    };
    let corners = |height: f64| -> Vec<Pose> {
        let mut c = start.to_vec();
        c.extend(transit_corners(last, to, height));
        c
    };
    let high = corners(TRANSIT_HEIGHT);
    match through(cx, arm, &high, speed, what) {
        Err(e) if e.code == "unreachable" => {
            let low = corners(LOW_TRANSIT_HEIGHT);
            if low == high {
                return Err(e);
            }
            through(cx, arm, &low, speed, what).map_err(|_| e)?;
            cx.log(&format!(
                "{what}: keeping {:.0} mm above the table, {:.0} mm is out of reach",
                LOW_TRANSIT_HEIGHT * 1e3,
                TRANSIT_HEIGHT * 1e3
            ));
            Ok(())
        }
        other => other,
    }
}

/// The poses travel passes after `from` on its way to `to`, `to` last, keeping to `height`.
fn transit_corners(from: &Pose, to: &Pose, height: f64) -> Vec<Pose> {
    let (a, b) = (from.translation.vector, to.translation.vector);
    if a.z >= height || (b - a).xy().norm() < SHORT_HOP {
        return vec![*to];
    }
    let z = height.max(b.z);
    let up = Pose::from_parts(nalgebra::Translation3::new(a.x, a.y, z), from.rotation);
    let over = Pose::from_parts(nalgebra::Translation3::new(b.x, b.y, z), to.rotation);
    vec![up, over, *to]
}

/// Move `arm`'s tool through `corners` (the first where it is now) in straight segments
/// at `speed`, checked and retimed as one path. A path out of reach with a turn of more
/// than a quarter is tried once more turning the other way round (a wrist joint at its
/// limit one way may not be the other: the gripper's way back to the dispenser after
/// the hip's second strip).
fn through(
    cx: &mut Ctx<'_, Robot>,
    arm: ArmId,
    corners: &[Pose],
    speed: f64,
    what: &str,
) -> Result<(), Failure> {
    let Some(first) = corners.first() else {
        return Ok(());
    };
    let build = |turn: Turn| -> Result<Vec<hal::Waypoint>, Failure> {
        let mut path = vec![hal::Waypoint {
            time: Duration::ZERO,
            pose: *first,
        }];
        for pair in corners.windows(2) {
            let t0 = path.last().map(|w| w.time).unwrap_or_default();
            let secs = turning_time(&pair[0], &pair[1], speed, turn);
            path.extend(segment_turning(&pair[0], &pair[1], t0, secs, turn)?);
        }
        Ok(path)
    };
    let shortest = build(Turn::Shortest)?;
    let path = match fit(cx, &[(arm, &shortest)], what) {
        Err(e) if e.code == "unreachable" => {
            let other = build(Turn::OtherWay)?;
            if other == shortest {
                return Err(e);
            }
            let path = fit(cx, &[(arm, &other)], what).map_err(|_| e)?;
            cx.log(&format!(
                "{what}: turning the other way round, the shorter turn is out of reach"
            ));
            path
        }
        other => other?,
    };
    command(cx, arm, path)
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
