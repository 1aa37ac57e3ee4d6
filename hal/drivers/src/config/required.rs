//! What a procedure needs of the configuration: each device it uses must be configured,
//! and one left out is refused before anything opens, naming the device and the place in
//! the file where it belongs.

use super::error::ConfigError;
use super::hal_config::HalConfig;
use super::locate::{Step, locate_path};
use hal::DeviceKind;

/// The field that holds `device`, and the field of the configuration that holds that one
/// (the cameras' `wrist` and `scene`, the fixtures' `blade`); none for the devices only
/// the simulator has.
fn fields(device: DeviceKind) -> Option<(Option<&'static str>, &'static str)> {
    Some(match device {
        DeviceKind::ForceTorque => (None, "force_torque"),
        DeviceKind::Hand => (None, "hand"),
        DeviceKind::HandArm => (None, "hand_arm"),
        DeviceKind::GripperArm => (None, "gripper_arm"),
        DeviceKind::Gripper => (None, "gripper"),
        DeviceKind::WristCamera => (Some("cameras"), "wrist"),
        DeviceKind::SceneCamera => (Some("cameras"), "scene"),
        DeviceKind::Scanner => (None, "scanner"),
        DeviceKind::Blade => (Some("fixtures"), "blade"),
        DeviceKind::Cutter | DeviceKind::TapeInspector => return None,
    })
}

/// How the file configures `device`, for the message that asks for it.
fn example(device: DeviceKind) -> &'static str {
    match device {
        DeviceKind::ForceTorque => {
            "force_torque: Some(NetFt(address: …, counts_per_force: …, counts_per_torque: …))"
        }
        DeviceKind::Hand => "hand: Some(Rh56Serial(…)) or Some(Rh56Modbus(…))",
        DeviceKind::HandArm => "hand_arm: Some(Franka(address: …))",
        DeviceKind::GripperArm => "gripper_arm: Some(Franka(address: …))",
        DeviceKind::Gripper => "gripper: Some(FrankaHand(address: …))",
        DeviceKind::WristCamera => "cameras: Some(Cameras(wrist: Some(CameraTopics(…))))",
        DeviceKind::SceneCamera => "cameras: Some(Cameras(scene: Some(CameraTopics(…))))",
        DeviceKind::Scanner => "scanner: Some(ScannerConfig(clouds: [CloudTopic(…), …]))",
        DeviceKind::Blade => "fixtures: Some(FixturesConfig(blade: Some(Placement(…))))",
        DeviceKind::Cutter | DeviceKind::TapeInspector => "",
    }
}

impl HalConfig {
    /// Whether the configuration has `device` (never one only the simulator has).
    pub fn has(&self, device: DeviceKind) -> bool {
        let cams = self.cameras.as_ref();
        match device {
            DeviceKind::ForceTorque => self.force_torque.is_some(),
            DeviceKind::Hand => self.hand.is_some(),
            DeviceKind::HandArm => self.hand_arm.is_some(),
            DeviceKind::GripperArm => self.gripper_arm.is_some(),
            DeviceKind::Gripper => self.gripper.is_some(),
            DeviceKind::WristCamera => cams.is_some_and(|c| c.wrist.is_some()),
            DeviceKind::SceneCamera => cams.is_some_and(|c| c.scene.is_some()),
            DeviceKind::Scanner => self.scanner.is_some(),
            DeviceKind::Blade => self.fixtures().blade.is_some(),
            DeviceKind::Cutter | DeviceKind::TapeInspector => false,
        }
    }

    /// Refuse the first of `devices` the configuration leaves out: `what` (say, "the
    /// procedure leg") needs it. The error is at the field that would hold it (`cameras`
    /// when it has no `wrist`), else at the configuration's start, and says how to add it
    /// (or, for a device only the simulator has, that no configuration can).
    pub fn require(&self, devices: &[DeviceKind], what: &str) -> Result<(), ConfigError> {
        let Some(&missing) = devices.iter().find(|d| !self.has(**d)) else {
            return Ok(());
        };
        let (line, column) = match fields(missing) {
            Some((Some(p), _)) => locate_path(&self.source.text, &[Step::field(p)]),
            _ => (1, 1),
        };
        let message = match fields(missing) {
            Some(_) => format!(
                "{what} needs the {}, which this configuration leaves out: add `{}`",
                missing.name(),
                example(missing)
            ),
            None => format!(
                "{what} needs the {}, which only the simulator has: no configuration of a real robot provides it",
                missing.name()
            ),
        };
        Err(ConfigError {
            path: self.source.path.clone(),
            line,
            column,
            message,
        })
    }

    /// The name of the configuration's field that holds `device` (`force_torque`,
    /// `wrist_camera` for the cameras' `wrist`, …), as [`HalConfig::address_of`] and the
    /// drivers' errors name it; none for the devices only the simulator has.
    pub fn field_of(device: DeviceKind) -> Option<&'static str> {
        Some(match device {
            DeviceKind::WristCamera => "wrist_camera",
            DeviceKind::SceneCamera => "scene_camera",
            DeviceKind::Blade => "blade",
            other => fields(other)?.1,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "HalConfig(\n    backend: Real,\n    hand: Some(Rh56Modbus(address: \"192.168.11.210:6000\", id: 1)),\n    cameras: Some(Cameras(scene: Some(CameraTopics(\n        rgb: \"/s/rgb\", depth: \"/s/depth\", info: \"/s/info\", frame: \"s\",\n        extrinsics: Extrinsics(mount: World, translation: (0.0, 0.0, 1.0),\n                               rotation: Quaternion(1.0, 0.0, 0.0, 0.0)))))),\n)";

    #[test]
    fn a_device_left_out_is_named_at_its_place_with_how_to_add_it() {
        let c = HalConfig::parse("lab.ron", TEXT).unwrap();
        assert!(c.has(DeviceKind::Hand) && c.has(DeviceKind::SceneCamera));
        assert!(!c.has(DeviceKind::WristCamera) && !c.has(DeviceKind::Blade));
        c.require(
            &[DeviceKind::Hand, DeviceKind::SceneCamera],
            "the procedure leg",
        )
        .unwrap();
        let e = c
            .require(
                &[DeviceKind::Hand, DeviceKind::WristCamera],
                "the procedure leg",
            )
            .unwrap_err();
        assert_eq!((e.path.as_str(), e.line, e.column), ("lab.ron", 4, 5));
        assert!(
            e.to_string().starts_with(
                "lab.ron:4:5: the procedure leg needs the wrist camera, which this configuration leaves out: add `cameras: Some(Cameras(wrist:"
            ),
            "{e}"
        );
        let e = c.require(&[DeviceKind::HandArm], "MoveTo").unwrap_err();
        assert_eq!((e.line, e.column), (1, 1));
        assert!(
            e.message.contains("hand arm") && e.message.contains("Franka("),
            "{e}"
        );
        let e = c
            .require(&DeviceKind::ALL, "the procedure leg")
            .unwrap_err();
        assert!(
            e.message.contains("force/torque sensor"),
            "the first missing: {e}"
        );
        let e = c.require(&[DeviceKind::Cutter], "CutTape").unwrap_err();
        assert!(e.message.contains("only the simulator has"), "{e}");
        assert_eq!(
            HalConfig::field_of(DeviceKind::WristCamera),
            Some("wrist_camera")
        );
        assert_eq!(HalConfig::field_of(DeviceKind::TapeInspector), None);
    }
}
