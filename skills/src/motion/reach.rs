//! Whole-path reachability, checked before an arm moves.

use bt_core::Failure;
use hal::kinematics::{IkConfig, Unreachable, check_trajectory};
use hal::{ArmId, Waypoint};

use crate::Robot;
use crate::fail::arm_name;

/// Distance from the joint position limits a checked path must keep, rad. A path that
/// needs a joint right at its limit is at the edge of the workspace: the arm's own
/// controller then tracks it only marginally and may stop short half way.
const LIMIT_MARGIN: f64 = 0.02;

/// Check that arm `id` can follow `path` (world frame) from its joints now: every waypoint
/// has an IK solution within joint position and velocity limits. A backend that does not
/// expose kinematics is trusted. Failing half way would leave the tool wherever the joints
/// gave out, possibly on the skin; the failure (`unreachable`) names the arm, the
/// waypoint and what `what` the path is.
pub(crate) fn check_path(
    robot: &mut Robot,
    id: ArmId,
    path: &[Waypoint],
    what: &str,
) -> Result<(), Failure> {
    reach(robot, id, path).map_err(|e| unreachable(id, what, path.len(), &e))
}

/// The `unreachable` failure of a path `len` waypoints long.
pub(crate) fn unreachable(id: ArmId, what: &str, len: usize, e: &Unreachable) -> Failure {
    Failure::new(
        "unreachable",
        format!("{} arm, {what} of {len} waypoints: {e}", arm_name(id)),
    )
}

/// [`check_path`]'s check, with the kinematics' own reason for a path it rejects.
pub(crate) fn reach(robot: &mut Robot, id: ArmId, path: &[Waypoint]) -> Result<(), Unreachable> {
    let arm = match robot.arm(id) {
        Ok(arm) => arm,
        // A missing arm fails when the path is commanded, with the HAL's own message.
        Err(_) => return Ok(()),
    };
    let Some(chain) = arm.kinematics() else {
        return Ok(());
    };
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
    check_trajectory(&chain, &q0, &local, &cfg).map(|_| ())
}
