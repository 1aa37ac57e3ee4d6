//! HAL configuration files (RON): which backend drives the robot, per device its driver
//! and address, and the rig's calibration.
//!
//! ```ron
//! HalConfig(
//!     backend: Real,
//!     force_torque: Some(NetFt(address: "192.168.1.1:49152",
//!                              counts_per_force: 1000000.0, counts_per_torque: 1000000.0)),
//!     hand: Some(Rh56Serial(port: "/dev/ttyUSB0", baud: 115200, id: 1)),
//!     // or Some(Rh56Modbus(address: "192.168.11.210:6000", id: 1))
//!     hand_arm: Some(Franka(address: "172.16.0.2", base: Some((0.0, -0.35, 0.0, 0.0, 0.0, 0.0)))),
//!     gripper_arm: Some(Franka(address: "172.16.0.3")),
//!     gripper: Some(FrankaHand(address: "172.16.0.3")),
//!     zenoh: Some(ZenohConfig(connect: ["tcp/127.0.0.1:7447"], listen: ["tcp/127.0.0.1:0"])),
//!     cameras: Some(Cameras(
//!         wrist: Some(CameraTopics(
//!             rgb: "/wrist/color/image_raw",
//!             depth: "/wrist/aligned_depth_to_color/image_raw",
//!             info: "/wrist/color/camera_info",
//!             frame: "wrist_color_optical_frame",
//!             extrinsics: Extrinsics(mount: HandTool, translation: (0.0, 0.06, -0.12),
//!                                    rotation: Quaternion(0.0, 0.0, 0.0, 1.0)),
//!         )),
//!         scene: Some(CameraTopics(
//!             rgb: "/scene/rgb/image_raw",
//!             depth: "/scene/depth_to_rgb/image_raw",
//!             info: "/scene/rgb/camera_info",
//!             frame: "scene_rgb_camera_link",
//!             qos: Qos(deadline_ms: 100.0, history: 4),
//!             extrinsics: Extrinsics(mount: World, translation: (0.45, 0.0, 0.9),
//!                                    rotation: Matrix((0.0, -1.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 0.0, -1.0))),
//!         )),
//!     )),
//!     scanner: Some(ScannerConfig(clouds: [
//!         CloudTopic(topic: "/overhead/points2", frame: "overhead_depth_camera_link",
//!                    extrinsics: Extrinsics(mount: World, translation: (0.45, 0.0, 1.1),
//!                                           rotation: Quaternion(1.0, 0.0, 0.0, 0.0))),
//!         CloudTopic(topic: "/side/points2", frame: "side_depth_camera_link",
//!                    extrinsics: Extrinsics(mount: World, translation: (0.45, 0.8, 0.4),
//!                                           rotation: Quaternion(-0.6533, 0.2706, -0.2706, 0.6533))),
//!     ])),
//!     fixtures: Some(FixturesConfig(blade: Some(Placement(translation: (0.3, 0.25, 0.05),
//!                                                      rotation: Quaternion(0.0, 0.0, 0.0, 1.0))))),
//! )
//! ```
//!
//! `HalConfig(backend: Sim)` runs the simulator (with the run's scenario). A device left
//! out is missing: skills that need it fail with `hal: no … in this HAL`.
//!
//! Frames and units: everything is in the world frame of the simulator and the trees
//! (z up), in metres and radians. An arm's `base` is its base in the world; a camera's
//! `extrinsics` place its optical frame (z forward, x right, y down: ROS's
//! `*_optical_frame`, REP 103) in what it is mounted on: the `World` for the scene
//! cameras and the scanner's sensors, the hand arm's tool frame (`HandTool`) for the
//! wrist camera's hand–eye calibration; a fixture's placement is in the world.
//! Rotations are quaternions (x, y, z, w) or matrices by rows; [`calibration`] says how
//! they are checked. A value that parses but cannot work is refused with the file, line
//! and column of the field that holds it; so is a device a procedure needs and the file
//! leaves out ([`HalConfig::require`], with the devices as [`hal::DeviceKind`] names them).

pub mod calibration;
mod devices;
mod error;
mod hal_config;
pub mod locate;
mod required;
mod ros2;

pub use devices::{ArmDriver, Backend, Bad, ForceTorqueDriver, GripperDriver, HandDriver, socket};
pub use error::ConfigError;
pub use hal_config::{FixturesConfig, HalConfig, Source};
pub use ros2::{
    CameraTopics, Cameras, CloudTopic, Qos, ScannerConfig, ZenohConfig, ZenohMode, topic_name,
};

#[cfg(test)]
mod tests;
