//! The HAL configuration as a whole: reading it, checking it, and naming each device's
//! address for messages.

use std::path::Path;

use hal::Fixtures;
use serde::Deserialize;

use super::calibration::{Mount, Placement};
use super::devices::{ArmDriver, Backend, ForceTorqueDriver, GripperDriver, HandDriver};
use super::error::ConfigError;
use super::locate::{Invalid, Step, locate_path};
use super::ros2::{Cameras, ScannerConfig, ZenohConfig};

/// Calibrated poses of the rig's passive fixtures, world frame.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixturesConfig {
    /// The tape dispenser's blade, in the frame `hal::Fixtures::blade` defines (origin at
    /// the middle of the cutting edge, x along the edge).
    #[serde(default)]
    pub blade: Option<Placement>,
}

/// The file a configuration was read from, for messages about what it leaves out.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Source {
    /// The file's name as given (empty for a configuration made in code).
    pub path: String,
    /// Its text.
    pub text: String,
}

/// A HAL configuration.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HalConfig {
    /// Which backend.
    pub backend: Backend,
    /// The F/T sensor between the hand arm and the hand.
    #[serde(default)]
    pub force_torque: Option<ForceTorqueDriver>,
    /// The dexterous hand.
    #[serde(default)]
    pub hand: Option<HandDriver>,
    /// The arm that carries the hand.
    #[serde(default)]
    pub hand_arm: Option<ArmDriver>,
    /// The arm that carries the gripper.
    #[serde(default)]
    pub gripper_arm: Option<ArmDriver>,
    /// The gripper on the gripper arm.
    #[serde(default)]
    pub gripper: Option<GripperDriver>,
    /// F/T data older than this stops every arm, ms (default 5: five control periods; the
    /// Axia80 streams at 7 kHz). At most 20 ms, for a sensor on a busier network.
    #[serde(default)]
    pub force_deadline_ms: Option<f64>,
    /// The Zenoh session the cameras and the scanner are read through (default: as
    /// rmw_zenoh's sessions, see [`ZenohConfig`]).
    #[serde(default)]
    pub zenoh: Option<ZenohConfig>,
    /// The cameras, from ROS 2 topics.
    #[serde(default)]
    pub cameras: Option<Cameras>,
    /// The surface scanner, from ROS 2 point-cloud topics.
    #[serde(default)]
    pub scanner: Option<ScannerConfig>,
    /// The rig's calibrated fixtures.
    #[serde(default)]
    pub fixtures: Option<FixturesConfig>,
    /// Where it was read from (set by [`HalConfig::parse`], not written in the file).
    #[serde(skip)]
    pub source: Source,
}

/// Longest F/T deadline a configuration may set, ms: 20 control periods.
const MAX_DEADLINE_MS: f64 = 20.0;

impl HalConfig {
    /// Read and check a configuration file.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let name = path.display().to_string();
        let text = hal::input_file::read_text(path, "HAL configuration", 1 << 20).map_err(|e| {
            ConfigError {
                path: name.clone(),
                line: e.line,
                column: e.column,
                message: e.message,
            }
        })?;
        Self::parse(&name, &text)
    }

    /// Parse and check configuration text; `name` is used in messages.
    pub fn parse(name: &str, text: &str) -> Result<Self, ConfigError> {
        let mut c: HalConfig = ron::from_str(text).map_err(|e| ConfigError {
            path: name.to_string(),
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
        })?;
        c.check().map_err(|(path, message)| {
            let (line, column) = locate_path(text, &path);
            ConfigError {
                path: name.to_string(),
                line,
                column,
                message,
            }
        })?;
        c.source = Source {
            path: name.to_string(),
            text: text.to_string(),
        };
        Ok(c)
    }

    /// The address (or serial port, or topic) configured for a device field, for
    /// messages: `force_torque`, `hand`, `hand_arm`, `gripper_arm`, `gripper`,
    /// `wrist_camera`, `scene_camera`, `scanner`.
    pub fn address_of(&self, field: &str) -> String {
        let arm = |a: &Option<ArmDriver>| match a {
            Some(ArmDriver::Franka { address, .. }) => address.clone(),
            None => String::new(),
        };
        match field {
            "force_torque" => match &self.force_torque {
                Some(ForceTorqueDriver::NetFt { address, .. }) => address.clone(),
                None => String::new(),
            },
            "hand" => match &self.hand {
                Some(HandDriver::Rh56Serial { port, .. }) => port.clone(),
                Some(HandDriver::Rh56Modbus { address, .. }) => address.clone(),
                None => String::new(),
            },
            "hand_arm" => arm(&self.hand_arm),
            "gripper_arm" => arm(&self.gripper_arm),
            "gripper" => match &self.gripper {
                Some(GripperDriver::FrankaHand { address, .. }) => address.clone(),
                None => String::new(),
            },
            "wrist_camera" | "scene_camera" => {
                let cams = self.cameras.as_ref();
                let cam = if field == "wrist_camera" {
                    cams.and_then(|c| c.wrist.as_ref())
                } else {
                    cams.and_then(|c| c.scene.as_ref())
                };
                cam.map(|c| format!("{}, {}, {}", c.rgb, c.depth, c.info))
                    .unwrap_or_default()
            }
            "scanner" => self
                .scanner
                .as_ref()
                .map(|s| {
                    s.clouds
                        .iter()
                        .map(|c| c.topic.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                })
                .unwrap_or_default(),
            _ => String::new(),
        }
    }

    /// F/T data older than this stops every arm: `force_deadline_ms`, else the safety
    /// envelope's own default.
    pub fn force_deadline(&self) -> std::time::Duration {
        match self.force_deadline_ms {
            Some(ms) => std::time::Duration::from_secs_f64(ms * 1e-3),
            // The default does not depend on the body region.
            None => {
                hal::safety::SafetyConfig::for_region(hal::safety::BodyRegion::LowerLeg).staleness
            }
        }
    }

    /// The calibrated fixtures (checked when the configuration was read).
    pub fn fixtures(&self) -> Fixtures {
        Fixtures {
            blade: self
                .fixtures
                .as_ref()
                .and_then(|f| f.blade.as_ref())
                .and_then(|p| p.to_pose().ok()),
        }
    }

    /// Values that parse but cannot work: (where to point, message).
    fn check(&self) -> Result<(), Invalid> {
        let one = |(field, m): (&'static str, String)| (vec![Step::field(field)], m);
        if self.backend == Backend::Sim {
            let any = self.force_deadline_ms.is_some()
                || self.force_torque.is_some()
                || self.hand.is_some()
                || self.hand_arm.is_some()
                || self.gripper_arm.is_some()
                || self.gripper.is_some()
                || self.zenoh.is_some()
                || self.cameras.is_some()
                || self.scanner.is_some()
                || self.fixtures.is_some();
            if any {
                return Err(one((
                    "backend",
                    "backend Sim takes no devices: the simulator has its own (use backend: Real for drivers)".into(),
                )));
            }
            return Ok(());
        }
        if let Some(ms) = self.force_deadline_ms
            && !(ms.is_finite() && (1.0..=MAX_DEADLINE_MS).contains(&ms))
        {
            return Err(one((
                "force_deadline_ms",
                format!("force_deadline_ms must be 1–{MAX_DEADLINE_MS} ms, found {ms}"),
            )));
        }
        if let Some(ft) = &self.force_torque {
            ft.check().map_err(one)?;
        }
        if let Some(h) = &self.hand {
            h.check().map_err(one)?;
        }
        for (field, arm) in [
            ("hand_arm", &self.hand_arm),
            ("gripper_arm", &self.gripper_arm),
        ] {
            if let Some(a) = arm {
                a.check(field).map_err(one)?;
            }
        }
        if let Some(g) = &self.gripper {
            g.check().map_err(one)?;
        }
        self.check_sensing()
    }

    /// The cameras, the scanner and the fixtures.
    fn check_sensing(&self) -> Result<(), Invalid> {
        if let Some(z) = &self.zenoh {
            z.check()?;
        }
        if let Some(cams) = &self.cameras {
            for (field, cam) in [("wrist", &cams.wrist), ("scene", &cams.scene)] {
                let Some(cam) = cam else { continue };
                cam.check(field)?;
                let needs = match cam.extrinsics.mount {
                    Mount::World => None,
                    Mount::HandTool => self.hand_arm.is_none().then_some("hand_arm"),
                    Mount::GripperTool => self.gripper_arm.is_none().then_some("gripper_arm"),
                };
                if let Some(arm) = needs {
                    return Err((
                        vec![
                            Step::field("cameras"),
                            Step::field(field),
                            Step::field("mount"),
                        ],
                        format!(
                            "the {field} camera is mounted on the {arm}, which this configuration leaves out"
                        ),
                    ));
                }
            }
        }
        if let Some(s) = &self.scanner {
            s.check()?;
            if let Some(i) = s
                .clouds
                .iter()
                .position(|c| c.extrinsics.mount != Mount::World)
            {
                return Err((
                    vec![
                        Step::field("scanner"),
                        Step::field("clouds"),
                        Step::nth("mount", i),
                    ],
                    "the scanner's sensors are fixed: their extrinsics are mounted on the World"
                        .into(),
                ));
            }
        }
        if let Some(blade) = self.fixtures.as_ref().and_then(|f| f.blade.as_ref()) {
            blade.check_at(vec![Step::field("fixtures"), Step::field("blade")])?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_documented_example_parses() {
        let text = r#"HalConfig(
            backend: Real,
            force_torque: Some(NetFt(address: "192.168.1.1:49152", counts_per_force: 1000000.0, counts_per_torque: 1000000.0)),
            hand: Some(Rh56Modbus(address: "192.168.11.210:6000", id: 1)),
            hand_arm: Some(Franka(address: "172.16.0.2", base: Some((0.0, -0.4, 0.1, 0.0, 0.0, 1.57)))),
        )"#;
        let c = HalConfig::parse("hal.ron", text).unwrap();
        assert_eq!(c.backend, Backend::Real);
        assert_eq!(
            c.hand_arm,
            Some(ArmDriver::Franka {
                address: "172.16.0.2".into(),
                base: Some([0.0, -0.4, 0.1, 0.0, 0.0, 1.57])
            })
        );
        assert!(c.gripper_arm.is_none());
        assert_eq!(
            HalConfig::parse("s.ron", "HalConfig(backend: Sim)")
                .unwrap()
                .backend,
            Backend::Sim
        );
    }

    #[test]
    fn bad_values_are_located_and_say_what_was_expected() {
        let text = "HalConfig(\n  backend: Real,\n  hand: Some(Rh56Serial(port: \"/dev/ttyUSB0\", baud: 9600, id: 1)),\n)";
        let e = HalConfig::parse("hal.ron", text).unwrap_err();
        assert_eq!((e.line, e.column), (3, 47), "at `baud`");
        assert!(
            e.message.contains("9600") && e.message.contains("115200"),
            "{e}"
        );
        let e = HalConfig::parse(
            "hal.ron",
            "HalConfig(backend: Real, force_torque: Some(NetFt(address: \"192.168.1.1\", counts_per_force: 1.0, counts_per_torque: 1.0)))",
        )
        .unwrap_err();
        assert!(e.message.contains("add the port"), "{e}");
        let e = HalConfig::parse("hal.ron", "HalConfig(backend: Robot)").unwrap_err();
        assert_eq!(e.line, 1);
        assert!(e.message.contains("Robot"), "{e}");
        let e = HalConfig::parse(
            "hal.ron",
            "HalConfig(backend: Sim, hand: Some(Rh56Modbus(address: \"1.2.3.4:5\", id: 1)))",
        )
        .unwrap_err();
        assert!(e.message.contains("Sim takes no devices"), "{e}");
    }
}
