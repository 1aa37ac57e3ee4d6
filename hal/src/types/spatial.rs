//! Poses, wrenches and joint states.

use std::time::Duration;

use nalgebra::{Isometry3, SVector, Vector3};

/// A rigid transform (rotation + translation, metres).
pub type Pose = Isometry3<f64>;
/// A 3-vector (metres, newtons, …).
pub type Vec3 = Vector3<f64>;
/// Joints of one Panda arm.
pub const JOINTS: usize = 7;
/// One value per arm joint (radians, rad/s, N·m).
pub type JointVector = SVector<f64, JOINTS>;

/// Force (N) and torque (N·m) in some frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    /// Force, N.
    pub force: Vec3,
    /// Torque, N·m.
    pub torque: Vec3,
}

impl Wrench {
    /// A wrench with this force and no torque.
    pub fn from_force(force: Vec3) -> Self {
        Wrench {
            force,
            torque: Vec3::zeros(),
        }
    }
    /// Express a wrench measured in frame A in frame B, given the pose of A in B
    /// (forces rotate; torques rotate and pick up the lever arm of the origin shift).
    pub fn transformed(&self, a_in_b: &Pose) -> Wrench {
        let f = a_in_b.rotation * self.force;
        let t = a_in_b.rotation * self.torque + a_in_b.translation.vector.cross(&f);
        Wrench {
            force: f,
            torque: t,
        }
    }
}

/// Joint positions (rad) and velocities (rad/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointState {
    /// Positions, rad.
    pub position: JointVector,
    /// Velocities, rad/s.
    pub velocity: JointVector,
}

/// A value with the time it was measured (the backend's clock).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stamped<T> {
    /// When the value was measured.
    pub stamp: Duration,
    /// The value.
    pub value: T,
}
