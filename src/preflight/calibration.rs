//! Whether the rig is calibrated: each camera's extrinsics, each scanner sensor's, each
//! arm's base and the blade's placement come from the configuration, and an arm whose
//! base is left out would stand where the simulator puts it, which no lab measured.

use hal::ArmId;
use hal_drivers::config::calibration::{Mount, Placement};
use hal_drivers::config::locate::{Step, locate_path};
use hal_drivers::config::{ArmDriver, HalConfig};

use super::checklist::{Item, Line};

/// The item: one line per calibrated pose the configuration has, or should have.
pub fn calibration(config: &HalConfig) -> Item {
    let mut lines = Vec::new();
    if let Some(cams) = &config.cameras {
        for (name, cam) in [("wrist camera", &cams.wrist), ("scene camera", &cams.scene)] {
            if let Some(c) = cam {
                lines.push(Line::pass(format!(
                    "{name}: extrinsics set, {} {}",
                    mounted(c.extrinsics.mount),
                    at(&c.extrinsics.placement())
                )));
            }
        }
    }
    if let Some(s) = &config.scanner {
        for c in &s.clouds {
            lines.push(Line::pass(format!(
                "surface scanner {}: extrinsics set, {} {}",
                c.topic,
                mounted(c.extrinsics.mount),
                at(&c.extrinsics.placement())
            )));
        }
    }
    for (field, id, arm) in [
        ("hand_arm", ArmId::Hand, &config.hand_arm),
        ("gripper_arm", ArmId::Gripper, &config.gripper_arm),
    ] {
        let name = hal::DeviceKind::arm(id).name();
        match arm {
            Some(ArmDriver::Franka {
                base: Some([x, y, z, r, p, w]),
                ..
            }) => lines.push(Line::pass(format!(
                "{name}: base set, at ({x:.3}, {y:.3}, {z:.3}) m, roll/pitch/yaw ({r:.3}, {p:.3}, {w:.3}) rad"
            ))),
            Some(ArmDriver::Franka { base: None, .. }) => {
                let d = hal_drivers::real::arm_base(id, None).translation.vector;
                let (line, column) = locate_path(&config.source.text, &[Step::field(field)]);
                lines.push(Line::fail(format!(
                    "{name}: base not set ({}:{line}:{column}): defaulted to where the simulator puts it, ({:.2}, {:.2}, {:.2}) m; measure it and set `base: Some((x, y, z, roll, pitch, yaw))`",
                    config.source.path, d.x, d.y, d.z
                )));
            }
            None => {}
        }
    }
    if let Some(blade) = config.fixtures.as_ref().and_then(|f| f.blade.as_ref()) {
        lines.push(Line::pass(format!(
            "dispenser blade: placement set, in the world {}",
            at(blade)
        )));
    }
    if lines.is_empty() {
        lines.push(Line::pass(
            "nothing to calibrate: no camera, scanner, arm or fixture configured",
        ));
    }
    Item::new("cameras, scanner, arms and fixtures are calibrated", lines)
}

fn mounted(m: Mount) -> &'static str {
    match m {
        Mount::World => "in the world",
        Mount::HandTool => "on the hand arm's tool",
        Mount::GripperTool => "on the gripper arm's tool",
    }
}

fn at(p: &Placement) -> String {
    let [x, y, z] = p.translation;
    format!("at ({x:.3}, {y:.3}, {z:.3}) m")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_arm_without_its_base_fails_at_its_place_and_set_poses_are_printed() {
        let text = "HalConfig(\n  backend: Real,\n  hand_arm: Some(Franka(address: \"172.16.0.2\")),\n  gripper_arm: Some(Franka(address: \"172.16.0.3\", base: Some((0.0, 0.4, 0.0, 0.0, 0.0, 0.0)))),\n  cameras: Some(Cameras(wrist: Some(CameraTopics(rgb: \"/w/rgb\", depth: \"/w/depth\", info: \"/w/info\", frame: \"w\",\n    extrinsics: Extrinsics(mount: HandTool, translation: (0.0, 0.06, -0.12), rotation: Quaternion(0.0, 0.0, 0.0, 1.0)))))),\n)";
        let config = HalConfig::parse("lab.ron", text).unwrap();
        let item = calibration(&config);
        assert!(!item.passed);
        let texts: Vec<&str> = item.lines.iter().map(|l| l.text.as_str()).collect();
        assert_eq!(
            texts[0],
            "wrist camera: extrinsics set, on the hand arm's tool at (0.000, 0.060, -0.120) m"
        );
        let hand = &item.lines[1];
        assert!(!hand.passed);
        assert!(
            hand.text.starts_with("hand arm: base not set (lab.ron:3:3): defaulted to where the simulator puts it, (0.00, -0.35, 0.00) m"),
            "{}",
            hand.text
        );
        assert!(
            item.lines[2].passed
                && texts[2].starts_with("gripper arm: base set, at (0.000, 0.400, 0.000) m")
        );
        let bare = HalConfig::parse("lab.ron", "HalConfig(backend: Real)").unwrap();
        assert!(calibration(&bare).passed);
    }
}
