//! Whole-path reachability, checked before an arm moves, and the path slowed where the
//! joints could not keep up.

use bt_core::{Ctx, Failure};
use hal::kinematics::{
    Chain, IkConfig, SegmentNeed, Unreachable, UnreachableReason, retime, segment_needs, solve_path,
};
use hal::{ArmId, JointVector, Waypoint};

use crate::Robot;
use crate::checks::arm_name;

/// Distance from the joint position limits a checked path must keep, rad. A path that
/// needs a joint right at its limit is at the edge of the workspace: the arm's own
/// controller then tracks it only marginally and may stop short half way.
const LIMIT_MARGIN: f64 = 0.02;

/// Share of each joint's speed limit a retimed path uses at most: the arm's controller
/// tracks a path run right at the limits with a lag.
const HEADROOM: f64 = 0.95;

/// Most a segment of a path is slowed before the path is refused. Near a singularity the
/// measured paths need up to 4.5× (the heel's alignment move, `redress eval stress`); a
/// joint flipping between two waypoints needs tens of times, and no slower motion makes
/// that sensible.
const MAX_STRETCH: f64 = 10.0;

/// `paths` (world frame, one per arm, moving together in step) as the arms can follow
/// them from their joints now: every waypoint has an IK solution within the joint
/// position limits, and where a joint would exceed its speed limit the paths are slowed
/// there, all of them alike. A backend that does not expose kinematics is trusted.
/// Failing half way would leave the tool wherever the joints gave out, possibly on the
/// skin; the failure (`unreachable`) names the arm, the waypoint and what `what` the
/// path is. The slowing, if any, is logged.
pub(crate) fn fit(
    cx: &mut Ctx<'_, Robot>,
    paths: &[(ArmId, &[Waypoint])],
    what: &str,
) -> Result<Vec<Vec<Waypoint>>, Failure> {
    fit_with_room(cx, paths, what).map(|f| f.paths)
}

/// Paths [`fit`] made followable, and the room their joints keep from the limits.
pub(crate) struct Fitted {
    /// The paths, retimed where the joints need it.
    pub paths: Vec<Vec<Waypoint>>,
    /// The closest any joint comes to a position limit along them, rad (infinite when no
    /// arm exposes kinematics).
    pub room: f64,
}

/// [`fit`], also telling how close the joints come to their limits: of two ways to do
/// one motion, the one with more room is the one the arm's controller follows surely.
pub(crate) fn fit_with_room(
    cx: &mut Ctx<'_, Robot>,
    paths: &[(ArmId, &[Waypoint])],
    what: &str,
) -> Result<Fitted, Failure> {
    let mut needs = Vec::with_capacity(paths.len());
    let mut chains = Vec::with_capacity(paths.len());
    let mut room = f64::INFINITY;
    for (id, path) in paths {
        let need = match joint_path(cx.world, *id, path) {
            Some((chain, q0, Ok(qs))) => {
                let need = segment_needs(&chain, &q0, &qs, HEADROOM);
                room = qs
                    .iter()
                    .map(|q| chain.limit_clearance(q))
                    .fold(room, f64::min);
                chains.push(Some(chain));
                need
            }
            Some((_, _, Err(e))) => return Err(unreachable(*id, what, path.len(), &e)),
            None => {
                chains.push(None);
                vec![SegmentNeed::default(); path.len()]
            }
        };
        needs.push(need);
    }
    let given: Vec<&[Waypoint]> = paths.iter().map(|(_, p)| *p).collect();
    let out = retime(&given, &needs, MAX_STRETCH).map_err(|e| {
        let (id, path) = paths[e.path];
        let limit = chains[e.path]
            .as_ref()
            .map_or(f64::NAN, |c| c.velocity_limits()[e.need.joint]);
        let required = if e.given > 0.0 {
            e.need.travel / e.given
        } else {
            f64::INFINITY
        };
        let reason = if e.given > 0.0 {
            UnreachableReason::TooFast {
                joint: e.need.joint,
                required,
                limit,
            }
        } else {
            UnreachableReason::NotLater
        };
        let why = Unreachable {
            index: e.index,
            position_error: 0.0,
            orientation_error: 0.0,
            reason,
        };
        let mut f = unreachable(id, what, path.len(), &why);
        f.message = format!(
            "{}; slowing it {MAX_STRETCH:.0}× would not do: the joints flip there",
            f.message
        )
        .into();
        f
    })?;
    let before = given.iter().filter_map(|p| p.last()).map(|w| w.time).max();
    let after = out.iter().filter_map(|p| p.last()).map(|w| w.time).max();
    if let (Some(before), Some(after)) = (before, after)
        && after > before
    {
        cx.log(&format!(
            "{what}: slowed where the joints need it, {:.2} s → {:.2} s",
            before.as_secs_f64(),
            after.as_secs_f64()
        ));
    }
    Ok(Fitted { paths: out, room })
}

/// The `unreachable` failure of a path `len` waypoints long.
pub(crate) fn unreachable(id: ArmId, what: &str, len: usize, e: &Unreachable) -> Failure {
    Failure::new(
        "unreachable",
        format!("{} arm, {what} of {len} waypoints: {e}", arm_name(id)),
    )
}

/// Arm `id`'s chain, joints now and joints along `path` (world frame), or `None` when the
/// backend exposes no kinematics or (failing when commanded, with the HAL's own message)
/// no such arm.
fn joint_path(
    robot: &mut Robot,
    id: ArmId,
    path: &[Waypoint],
) -> Option<(Chain, JointVector, Result<Vec<JointVector>, Unreachable>)> {
    let arm = robot.arm(id).ok()?;
    let chain = arm.kinematics()?;
    let base_inv = arm.base().inverse();
    let local: Vec<Waypoint> = path
        .iter()
        .map(|w| Waypoint {
            time: w.time,
            pose: base_inv * w.pose,
        })
        .collect();
    let q0 = arm.state().joints.position;
    let cfg = IkConfig {
        limit_margin: LIMIT_MARGIN,
        ..IkConfig::default()
    };
    let qs = solve_path(&chain, &q0, &local, &cfg);
    Some((chain, q0, qs))
}
