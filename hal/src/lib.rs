//! `hal`: what skills may know about the robot.
//!
//! Shared types (poses, wrenches, joint states, trajectories, skin meshes, camera images),
//! one trait per device (arm, hand, force/torque sensor, camera, surface scanner, clock) and
//! their names ([`DeviceKind`]),
//! the [`Hal`] bundle that a backend implements (the simulator in `sim_hal`, the real
//! robot's drivers in `hal_drivers`, a crate of its own so that nothing here compiles
//! serial, UDP or libfranka code), the Panda's [`kinematics`] (URDF chain, FK, Jacobian,
//! QP differential IK, reachability, retiming), the [`safety`] envelope every backend goes
//! through, and the bounded reader of the text files people write ([`input_file`]).
//! Commands return at once; skills poll progress every tick, while the 1 kHz control loop
//! lives in the backend. All poses are in the world frame unless a name says otherwise.
//!
//! [`Clock`] is bt_core's trait, re-exported: the tree and the robot read time through
//! one trait, so a backend's clock can be handed to the tree as it is and there is no
//! adapter between two identical traits. bt_core is the generic engine with no robotics,
//! the lowest crate both the engine and the HAL can use.

pub mod bundle;
pub mod device;
pub mod device_kind;
pub mod error;
pub mod input_file;
pub mod kinematics;
pub mod safety;
pub mod types;

pub use bundle::{ArmId, CameraId, Hal};
pub use device::{
    Arm, ArmCommand, ArmState, Camera, Clock, ControlMode, Cutter, DressingReport, Finger,
    ForceTorque, GauzeReport, Gripper, Hand, Health, Motion, StopReason, StripReport,
    SurfaceScanner, TapeInspector, panda_limits,
};
pub use device_kind::DeviceKind;
pub use error::HalError;
pub use kinematics::{
    Chain, ChainError, IkConfig, IkError, IkSolution, IkSolver, Jacobian, Unreachable,
    check_trajectory,
};
pub use types::{
    CameraFrame, CartesianTrajectory, DepthImage, Fixtures, Intrinsics, JointState, JointVector,
    Mask, MeshError, PointCloud, Pose, RgbImage, Stamped, SurfaceMesh, Vec3, Waypoint, Wrench,
};
