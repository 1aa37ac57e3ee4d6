//! Whether an arm reaches a planned gripper path: IK of its first pose from the ready
//! pose, then the whole path within the joint limits (`skills::placement::check_arm`).
//! `redress plan` and the console's preview both ask this.

use hal::kinematics::{IkConfig, ready_pose, solve};
use hal::{ArmId, Hal, Waypoint};
use sim_hal::Sim;
use skills::placement::{ArmSetup, check_arm};

/// Whether arm `id` follows `path`, starting where it holds the tape (it grasped its
/// tape end at the path's first pose); the reason in words when it does not.
pub fn arm_follows(sim: &mut Sim, id: ArmId, path: &[Waypoint]) -> Result<(), String> {
    let arm = sim.arm(id).map_err(|e| e.to_string())?;
    let chain = arm.kinematics().ok_or("the arm has no kinematic model")?;
    let base = arm.base();
    let first = path.first().ok_or("empty path")?;
    let q0 = solve(
        &chain,
        &ready_pose(),
        &(base.inverse() * first.pose),
        &IkConfig::default(),
    )
    .map_err(|e| format!("cannot reach the grasp pose: {e}"))?
    .q;
    check_arm(
        path,
        &ArmSetup {
            chain: &chain,
            base,
            q0,
        },
    )
    .map_err(|e| e.to_string())
}
