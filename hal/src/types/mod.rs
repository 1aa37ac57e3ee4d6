//! Plain data shared by skills and backends.

mod image;
mod mesh;
pub mod primitives;
mod spatial;
mod trajectory;

pub use image::{CameraFrame, DepthImage, Intrinsics, Mask};
pub use mesh::{MeshError, SurfaceMesh, SurfacePoint};
pub use spatial::{JOINTS, JointState, JointVector, Pose, Stamped, Vec3, Wrench};
pub use trajectory::{CartesianTrajectory, TrajectoryError, Waypoint};
