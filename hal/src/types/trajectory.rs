//! Time-stamped Cartesian trajectories.

use std::time::Duration;

use thiserror::Error;

use super::spatial::Pose;

/// One pose to reach at a time from the trajectory's start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Waypoint {
    /// Time from the start of the trajectory.
    pub time: Duration,
    /// Target pose of the tool (world frame).
    pub pose: Pose,
}

/// A trajectory that cannot be followed as given.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TrajectoryError {
    /// No waypoints.
    #[error("the trajectory has no waypoints")]
    Empty,
    /// Times must increase.
    #[error("waypoint {index} is not later than the one before it")]
    NotIncreasing {
        /// Index of the offending waypoint.
        index: usize,
    },
    /// NaN or infinite coordinates.
    #[error("waypoint {index} has a non-finite pose")]
    NotFinite {
        /// Index of the offending waypoint.
        index: usize,
    },
}

/// Poses over time, interpolated linearly in position and spherically in orientation.
#[derive(Clone, Debug, PartialEq)]
pub struct CartesianTrajectory {
    waypoints: Vec<Waypoint>,
}

impl CartesianTrajectory {
    /// Check and wrap waypoints (first at any time ≥ 0, strictly increasing after).
    pub fn new(waypoints: Vec<Waypoint>) -> Result<Self, TrajectoryError> {
        if waypoints.is_empty() {
            return Err(TrajectoryError::Empty);
        }
        for (i, w) in waypoints.iter().enumerate() {
            let v = w.pose.to_homogeneous();
            if v.iter().any(|x| !x.is_finite()) {
                return Err(TrajectoryError::NotFinite { index: i });
            }
            if i > 0 && w.time <= waypoints[i - 1].time {
                return Err(TrajectoryError::NotIncreasing { index: i });
            }
        }
        Ok(CartesianTrajectory { waypoints })
    }

    /// A straight move from `from` to `to` in `duration`, sampled every `step`.
    pub fn straight(
        from: Pose,
        to: Pose,
        duration: Duration,
        step: Duration,
    ) -> Result<Self, TrajectoryError> {
        let n = (duration.as_secs_f64() / step.as_secs_f64().max(1e-6))
            .ceil()
            .max(1.0) as usize;
        let waypoints = (0..=n)
            .map(|i| {
                let s = i as f64 / n as f64;
                Waypoint {
                    time: duration.mul_f64(s),
                    pose: from.lerp_slerp(&to, s),
                }
            })
            .collect();
        Self::new(waypoints)
    }

    /// The waypoints.
    pub fn waypoints(&self) -> &[Waypoint] {
        &self.waypoints
    }

    /// Time of the last waypoint.
    pub fn duration(&self) -> Duration {
        self.waypoints.last().map(|w| w.time).unwrap_or_default()
    }

    /// The target pose at time `t` from the start (held at the ends).
    pub fn sample(&self, t: Duration) -> Pose {
        let w = &self.waypoints;
        let i = w.partition_point(|p| p.time <= t);
        if i == 0 {
            return w[0].pose;
        }
        if i == w.len() {
            return w[w.len() - 1].pose;
        }
        let (a, b) = (&w[i - 1], &w[i]);
        let s = (t - a.time).as_secs_f64() / (b.time - a.time).as_secs_f64();
        a.pose.lerp_slerp(&b.pose, s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    #[test]
    fn samples_between_and_beyond_waypoints() {
        let a = Pose::identity();
        let b = Pose::from_parts(
            Translation3::new(0.1, 0.0, 0.0),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 1.0),
        );
        let t =
            CartesianTrajectory::straight(a, b, Duration::from_secs(1), Duration::from_millis(100))
                .unwrap();
        assert_eq!(t.waypoints().len(), 11);
        let mid = t.sample(Duration::from_millis(500));
        assert!((mid.translation.x - 0.05).abs() < 1e-12);
        assert!((mid.rotation.angle() - 0.5).abs() < 1e-9);
        let end = t.sample(Duration::from_secs(5));
        assert!((end.translation.vector - b.translation.vector).norm() < 1e-12);
        assert!(
            end.rotation.angle_to(&b.rotation) < 1e-12,
            "held at the last waypoint"
        );
    }

    #[test]
    fn rejects_bad_waypoints() {
        let w = |ms| Waypoint {
            time: Duration::from_millis(ms),
            pose: Pose::identity(),
        };
        assert_eq!(
            CartesianTrajectory::new(vec![]),
            Err(TrajectoryError::Empty)
        );
        assert_eq!(
            CartesianTrajectory::new(vec![w(0), w(0)]),
            Err(TrajectoryError::NotIncreasing { index: 1 })
        );
        let mut bad = w(5);
        bad.pose.translation.x = f64::NAN;
        assert_eq!(
            CartesianTrajectory::new(vec![w(0), bad]),
            Err(TrajectoryError::NotFinite { index: 1 })
        );
    }
}
