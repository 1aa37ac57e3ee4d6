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
    #[error("the pose is out of reach{}", limits_note(at_limits))]
    OutOfReach {
        /// Joints (0-based) at a position limit, less the margin kept from it, in the
        /// closest configuration found: what holds the arm back, when it is a limit.
        at_limits: Vec<usize>,
    },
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
    let qs = solve_path(chain, q0, waypoints, cfg)?;
    let limits = chain.velocity_limits();
    let (mut prev_q, mut prev_t) = (*q0, Duration::ZERO);
    for (index, (w, q)) in waypoints.iter().zip(&qs).enumerate() {
        let fail = |reason| {
            let (position_error, orientation_error) = pose_distance(&chain.fk(q), &w.pose);
            Unreachable {
                index,
                position_error,
                orientation_error,
                reason,
            }
        };
        let jump = q - prev_q;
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
        prev_q = *q;
        prev_t = w.time;
    }
    Ok(qs)
}

/// The joint configuration reaching each of `waypoints` in turn from `q0`, each IK
/// starting from the previous solution, with no regard to the waypoints' times: the path
/// the joints take is the same however it is timed.
pub fn solve_path(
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
    let mut out = Vec::with_capacity(waypoints.len());
    let mut prev_q = *q0;
    for (index, w) in waypoints.iter().enumerate() {
        let sol = solver.solve(&prev_q, &w.pose).map_err(|e| {
            let (position_error, orientation_error, reason) = match e {
                IkError::Unreachable {
                    position_error,
                    orientation_error,
                    closest,
                    ..
                } => (
                    position_error,
                    orientation_error,
                    UnreachableReason::OutOfReach {
                        at_limits: at_limits(chain, &closest, cfg.limit_margin),
                    },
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
        out.push(sol.q);
        prev_q = sol.q;
    }
    Ok(out)
}

/// Tolerance on "at the limit (less the margin)", rad.
const AT_LIMIT: f64 = 1e-3;

/// The joints of `q` within [`AT_LIMIT`] of a position limit less `margin`.
fn at_limits(chain: &Chain, q: &JointVector, margin: f64) -> Vec<usize> {
    let (lo, hi) = (chain.lower_limits(), chain.upper_limits());
    (0..q.len())
        .filter(|&i| q[i] <= lo[i] + margin + AT_LIMIT || q[i] >= hi[i] - margin - AT_LIMIT)
        .collect()
}

fn limits_note(joints: &[usize]) -> String {
    match joints {
        [] => String::new(),
        [j] => format!(", joint {j} at its limit"),
        _ => {
            let list: Vec<String> = joints.iter().map(|j| j.to_string()).collect();
            format!(", joints {} at their limits", list.join(", "))
        }
    }
}
