//! Whether the arm can follow a Cartesian trajectory: every waypoint reachable, and no
//! joint faster than its limit between consecutive waypoints.

use std::time::Duration;

use thiserror::Error;

use super::chain::Chain;
use super::ik::{IkConfig, IkError, IkSolver, pose_distance};
use crate::types::{JointVector, Waypoint};

/// Slack on the velocity check, so that a joint exactly at its limit passes despite
/// rounding in the IK solution.
const VELOCITY_SLACK: f64 = 1e-9;

/// The first waypoint of a trajectory the arm cannot follow.
#[derive(Debug, Error, Clone, PartialEq)]
#[error(
    "waypoint {index} cannot be followed: {reason} (position error {:.3} mm, orientation error {:.3}°)",
    position_error * 1e3,
    orientation_error.to_degrees()
)]
pub struct Unreachable {
    /// Index of the waypoint, 0-based.
    pub index: usize,
    /// Position error at the best configuration found for it, m (NaN when the IK
    /// configuration itself was rejected and nothing was solved).
    pub position_error: f64,
    /// Orientation error at the best configuration found for it, rad (NaN likewise).
    pub orientation_error: f64,
    /// What went wrong.
    pub reason: UnreachableReason,
}

/// Why a waypoint cannot be followed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum UnreachableReason {
    /// The IK did not reach the pose within tolerance.
    #[error("the pose is out of reach")]
    OutOfReach,
    /// Reaching the pose from the previous waypoint needs a joint faster than its limit.
    #[error("joint {joint} would need {required:.3} rad/s, above its limit of {limit:.3} rad/s")]
    TooFast {
        /// Joint index, 0-based.
        joint: usize,
        /// Velocity needed, rad/s.
        required: f64,
        /// The joint's limit, rad/s.
        limit: f64,
    },
    /// The waypoint moves the arm but is not later than the one before it (or than time
    /// zero, for the first one).
    #[error("the waypoint moves the arm but is not later than the one before it")]
    NotLater,
    /// The IK failed for another reason (bad input, solver failure).
    #[error("{0}")]
    Ik(IkError),
}

/// Joint configurations that follow `waypoints` from `q0`, the arm being at `q0` at time
/// zero; each waypoint's IK starts from the previous solution.
pub fn check_trajectory(
    chain: &Chain,
    q0: &JointVector,
    waypoints: &[Waypoint],
    cfg: &IkConfig,
) -> Result<Vec<JointVector>, Unreachable> {
    let mut solver = IkSolver::new(chain, *cfg).map_err(|e| Unreachable {
        index: 0,
        position_error: f64::NAN,
        orientation_error: f64::NAN,
        reason: UnreachableReason::Ik(e),
    })?;
    let limits = chain.velocity_limits();
    let mut out = Vec::with_capacity(waypoints.len());
    let (mut prev_q, mut prev_t) = (*q0, Duration::ZERO);
    for (index, w) in waypoints.iter().enumerate() {
        let sol = solver.solve(&prev_q, &w.pose).map_err(|e| {
            let (position_error, orientation_error, reason) = match e {
                IkError::Unreachable {
                    position_error,
                    orientation_error,
                    ..
                } => (
                    position_error,
                    orientation_error,
                    UnreachableReason::OutOfReach,
                ),
                other => {
                    let (p, o) = pose_distance(&chain.fk(&prev_q), &w.pose);
                    (p, o, UnreachableReason::Ik(other))
                }
            };
            Unreachable {
                index,
                position_error,
                orientation_error,
                reason,
            }
        })?;
        let fail = |reason| Unreachable {
            index,
            position_error: sol.position_error,
            orientation_error: sol.orientation_error,
            reason,
        };
        let jump = sol.q - prev_q;
        let dt = w.time.checked_sub(prev_t).map(|d| d.as_secs_f64());
        match dt {
            Some(dt) if dt > 0.0 => {
                for (joint, (d, limit)) in jump.iter().zip(limits.iter()).enumerate() {
                    let required = d.abs() / dt;
                    if required > limit * (1.0 + VELOCITY_SLACK) {
                        return Err(fail(UnreachableReason::TooFast {
                            joint,
                            required,
                            limit: *limit,
                        }));
                    }
                }
            }
            // No time between the two: allowed only when the arm does not move.
            Some(_) if jump.amax() <= VELOCITY_SLACK => {}
            _ => return Err(fail(UnreachableReason::NotLater)),
        }
        out.push(sol.q);
        prev_q = sol.q;
        prev_t = w.time;
    }
    Ok(out)
}
