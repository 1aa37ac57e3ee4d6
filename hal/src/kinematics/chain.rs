//! A serial chain of seven revolute joints: forward kinematics and the geometric Jacobian.

use nalgebra::{SMatrix, Unit, UnitQuaternion, Vector3};

use super::chain_error::ChainError;
use crate::types::{JOINTS, JointVector, Pose, Vec3};

/// Geometric Jacobian of the tool frame: linear velocity rows first, then angular, both in
/// the base frame, one column per joint.
pub type Jacobian = SMatrix<f64, 6, JOINTS>;

/// One revolute joint of a chain.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Joint name (from the URDF).
    pub name: String,
    /// Pose of the joint frame in the previous link's frame at zero joint angle.
    pub origin: Pose,
    /// Rotation axis in the joint frame.
    pub axis: Unit<Vec3>,
    /// Lower position limit, rad (−∞ for a continuous joint).
    pub lower: f64,
    /// Upper position limit, rad (+∞ for a continuous joint).
    pub upper: f64,
    /// Velocity limit, rad/s.
    pub max_velocity: f64,
}

/// Every frame of a chain at one configuration, in the base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frames {
    /// Frame of the link each joint moves (after the joint's rotation), joint 1 first.
    pub links: [Pose; JOINTS],
    /// The mounting flange.
    pub flange: Pose,
    /// The tool centre point (the flange when no tool is set).
    pub tool: Pose,
}

/// A serial arm: seven revolute joints, the fixed transform to the flange, and an optional
/// tool offset from the flange.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    joints: [Joint; JOINTS],
    flange: Pose,
    tool: Pose,
    base_link: String,
    flange_link: String,
}

impl Chain {
    /// A chain from its joints and the fixed flange transform (last joint frame → flange),
    /// rejecting non-finite geometry and empty or inverted limits.
    pub fn new(
        joints: [Joint; JOINTS],
        flange: Pose,
        base_link: impl Into<String>,
        flange_link: impl Into<String>,
    ) -> Result<Self, ChainError> {
        for j in &joints {
            let bad = |reason: String| ChainError::BadJoint {
                joint: j.name.clone(),
                reason,
            };
            if !pose_is_finite(&j.origin) {
                return Err(bad("its origin is not finite".into()));
            }
            if !j.axis.iter().all(|c| c.is_finite()) {
                return Err(bad("its axis is not finite".into()));
            }
            if j.lower.is_nan() || j.upper.is_nan() || j.lower >= j.upper {
                return Err(bad(format!(
                    "its limits [{}, {}] are empty",
                    j.lower, j.upper
                )));
            }
            // The IK bounds every step by velocity × time; an unbounded joint would leave
            // the step unbounded too.
            if !(j.max_velocity.is_finite() && j.max_velocity > 0.0) {
                return Err(bad(format!(
                    "its velocity limit {} is not a positive number",
                    j.max_velocity
                )));
            }
        }
        if !pose_is_finite(&flange) {
            return Err(ChainError::BadFlange);
        }
        Ok(Chain {
            joints,
            flange,
            tool: Pose::identity(),
            base_link: base_link.into(),
            flange_link: flange_link.into(),
        })
    }

    /// The same chain with a tool centre point at `tool` in the flange frame.
    pub fn with_tool(mut self, tool: Pose) -> Self {
        self.tool = tool;
        self
    }

    /// The tool offset from the flange.
    pub fn tool(&self) -> &Pose {
        &self.tool
    }

    /// The fixed transform from the last joint's frame to the flange.
    pub fn flange_offset(&self) -> &Pose {
        &self.flange
    }

    /// The joints, base first.
    pub fn joints(&self) -> &[Joint; JOINTS] {
        &self.joints
    }

    /// Name of the base link.
    pub fn base_link(&self) -> &str {
        &self.base_link
    }

    /// Name of the flange link.
    pub fn flange_link(&self) -> &str {
        &self.flange_link
    }

    /// Lower position limits, rad.
    pub fn lower_limits(&self) -> JointVector {
        JointVector::from_fn(|i, _| self.joints[i].lower)
    }

    /// Upper position limits, rad.
    pub fn upper_limits(&self) -> JointVector {
        JointVector::from_fn(|i, _| self.joints[i].upper)
    }

    /// Velocity limits, rad/s.
    pub fn velocity_limits(&self) -> JointVector {
        JointVector::from_fn(|i, _| self.joints[i].max_velocity)
    }

    /// Whether every joint is within its position limits.
    pub fn within_limits(&self, q: &JointVector) -> bool {
        q.iter()
            .zip(&self.joints)
            .all(|(v, j)| *v >= j.lower && *v <= j.upper)
    }

    /// `q` with every joint clamped into its position limits.
    pub fn clamp(&self, q: &JointVector) -> JointVector {
        JointVector::from_fn(|i, _| q[i].clamp(self.joints[i].lower, self.joints[i].upper))
    }

    /// How far `q` is from the nearest joint position limit, rad (negative outside).
    pub fn limit_clearance(&self, q: &JointVector) -> f64 {
        self.joints
            .iter()
            .zip(q.iter())
            .map(|(j, q)| (q - j.lower).min(j.upper - q))
            .fold(f64::INFINITY, f64::min)
    }

    /// Pose of the tool centre point in the base frame.
    pub fn fk(&self, q: &JointVector) -> Pose {
        self.frames(q).tool
    }

    /// Pose of the flange in the base frame.
    pub fn fk_flange(&self, q: &JointVector) -> Pose {
        self.frames(q).flange
    }

    /// All link frames, the flange and the tool at `q`.
    pub fn frames(&self, q: &JointVector) -> Frames {
        let mut links = [Pose::identity(); JOINTS];
        let mut t = Pose::identity();
        for (i, j) in self.joints.iter().enumerate() {
            t = t * j.origin * Pose::from_parts(Default::default(), rotation(j, q[i]));
            links[i] = t;
        }
        let flange = t * self.flange;
        Frames {
            links,
            flange,
            tool: flange * self.tool,
        }
    }

    /// Geometric Jacobian of the tool frame at `q`.
    pub fn jacobian(&self, q: &JointVector) -> Jacobian {
        self.fk_jacobian(q).1
    }

    /// Tool pose and Jacobian together, sharing one pass over the chain.
    pub fn fk_jacobian(&self, q: &JointVector) -> (Pose, Jacobian) {
        let frames = self.frames(q);
        let tip = frames.tool.translation.vector;
        let mut jac = Jacobian::zeros();
        for (i, (frame, joint)) in frames.links.iter().zip(&self.joints).enumerate() {
            // A rotation about the joint's own axis leaves that axis fixed, so the frame
            // after the joint gives the axis in the base frame.
            let z: Vector3<f64> = frame.rotation * joint.axis.into_inner();
            let linear = z.cross(&(tip - frame.translation.vector));
            jac.fixed_view_mut::<3, 1>(0, i).copy_from(&linear);
            jac.fixed_view_mut::<3, 1>(3, i).copy_from(&z);
        }
        (frames.tool, jac)
    }
}

fn rotation(joint: &Joint, angle: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&joint.axis, angle)
}

pub(crate) fn pose_is_finite(p: &Pose) -> bool {
    p.translation.vector.iter().all(|c| c.is_finite())
        && p.rotation.coords.iter().all(|c| c.is_finite())
}
