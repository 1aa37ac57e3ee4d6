//! `hal`: what skills may know about the robot.
//!
//! Shared types (poses, wrenches, joint states, trajectories, skin meshes, camera images),
//! one trait per device (arm, hand, force/torque sensor, camera, surface scanner, clock),
//! the [`Hal`] bundle that a backend (simulator or real drivers) implements, the Panda's
//! [`kinematics`] (URDF chain, FK, Jacobian, QP differential IK, reachability), and the
//! [`safety`] envelope every backend goes through. Commands return at once; skills poll
//! progress every tick, while the 1 kHz control loop lives in the backend. All poses are
//! in the world frame unless a name says otherwise.

pub mod bundle;
pub mod device;
pub mod drivers;
pub mod error;
pub mod kinematics;
pub mod safety;
pub mod text;
pub mod types;

pub use bundle::{ArmId, CameraId, Hal};
pub use device::{
    Arm, ArmCommand, ArmState, Camera, Clock, ControlMode, Cutter, DressingReport, Finger,
    ForceTorque, GauzeReport, Gripper, Hand, Health, Motion, StopReason, StripReport,
    SurfaceScanner, TapeInspector, panda_limits,
};
pub use error::HalError;
pub use kinematics::{
    Chain, ChainError, IkConfig, IkError, IkSolution, IkSolver, Jacobian, Unreachable,
    check_trajectory,
};
pub use types::{
    CameraFrame, CartesianTrajectory, DepthImage, Intrinsics, JointState, JointVector, Mask,
    MeshError, Pose, Stamped, SurfaceMesh, Vec3, Waypoint, Wrench,
};
