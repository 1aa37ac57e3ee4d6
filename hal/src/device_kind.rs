//! The robot's devices by name: what a leaf may ask the [`Hal`](crate::Hal) for, and what a
//! HAL configuration provides. Skills name the devices they use with it (without knowing
//! any driver); the drivers' configuration says which it has.

use serde::Serialize;

use crate::bundle::{ArmId, CameraId};

/// One device of the robot, as [`Hal`](crate::Hal) hands them out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum DeviceKind {
    /// The F/T sensor between the hand arm and the hand ([`Hal::force_torque`](crate::Hal::force_torque)).
    ForceTorque,
    /// The dexterous hand ([`Hal::hand`](crate::Hal::hand)).
    Hand,
    /// The arm that carries the hand ([`ArmId::Hand`]).
    HandArm,
    /// The arm that carries the gripper ([`ArmId::Gripper`]).
    GripperArm,
    /// The gripper on the gripper arm ([`Hal::gripper`](crate::Hal::gripper)).
    Gripper,
    /// The camera under the hand arm's wrist ([`CameraId::Wrist`]).
    WristCamera,
    /// The camera looking at the patient ([`CameraId::Scene`]).
    SceneCamera,
    /// The surface scanner ([`Hal::scanner`](crate::Hal::scanner)).
    Scanner,
    /// The tape dispenser's blade, a calibrated fixture ([`Hal::fixtures`](crate::Hal::fixtures)).
    Blade,
    /// The dispenser's cutter ([`Hal::cutter`](crate::Hal::cutter)): the simulator's alone.
    Cutter,
    /// The inspection of tape and dressing ([`Hal::tape_inspector`](crate::Hal::tape_inspector)):
    /// the simulator's alone.
    TapeInspector,
}

impl DeviceKind {
    /// Every device, the real rig's first.
    pub const ALL: [DeviceKind; 11] = [
        DeviceKind::ForceTorque,
        DeviceKind::Hand,
        DeviceKind::HandArm,
        DeviceKind::GripperArm,
        DeviceKind::Gripper,
        DeviceKind::WristCamera,
        DeviceKind::SceneCamera,
        DeviceKind::Scanner,
        DeviceKind::Blade,
        DeviceKind::Cutter,
        DeviceKind::TapeInspector,
    ];

    /// The device's name in messages.
    pub fn name(self) -> &'static str {
        match self {
            DeviceKind::ForceTorque => "force/torque sensor",
            DeviceKind::Hand => "hand",
            DeviceKind::HandArm => "hand arm",
            DeviceKind::GripperArm => "gripper arm",
            DeviceKind::Gripper => "gripper",
            DeviceKind::WristCamera => "wrist camera",
            DeviceKind::SceneCamera => "scene camera",
            DeviceKind::Scanner => "surface scanner",
            DeviceKind::Blade => "dispenser blade",
            DeviceKind::Cutter => "dispenser cutter",
            DeviceKind::TapeInspector => "tape inspection",
        }
    }

    /// Whether a real rig can have it: the cutter and the tape inspection exist only in
    /// the simulator (a real cut is a motion across the blade; a real inspection would
    /// be perception of its own).
    pub fn on_real_rig(self) -> bool {
        !matches!(self, DeviceKind::Cutter | DeviceKind::TapeInspector)
    }

    /// The arm device of an arm.
    pub fn arm(id: ArmId) -> DeviceKind {
        match id {
            ArmId::Hand => DeviceKind::HandArm,
            ArmId::Gripper => DeviceKind::GripperArm,
        }
    }

    /// The camera device of a camera.
    pub fn camera(id: CameraId) -> DeviceKind {
        match id {
            CameraId::Wrist => DeviceKind::WristCamera,
            CameraId::Scene => DeviceKind::SceneCamera,
        }
    }
}

impl std::fmt::Display for DeviceKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_device_has_its_own_name_and_only_two_are_the_simulators() {
        let mut names: Vec<&str> = DeviceKind::ALL.iter().map(|d| d.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), DeviceKind::ALL.len());
        let sim_only: Vec<DeviceKind> = DeviceKind::ALL
            .into_iter()
            .filter(|d| !d.on_real_rig())
            .collect();
        assert_eq!(sim_only, [DeviceKind::Cutter, DeviceKind::TapeInspector]);
        assert_eq!(DeviceKind::arm(ArmId::Gripper), DeviceKind::GripperArm);
        assert_eq!(DeviceKind::camera(CameraId::Wrist), DeviceKind::WristCamera);
    }
}
