//! Which devices each skill leaf may use, read from its code (the HAL calls it makes,
//! directly or through the shared motion, pinch and F/T helpers): what a preflight needs
//! to know whether a robot can run a tree, before anything moves.
//!
//! The safety envelope's own use of the F/T sensor (every backend goes through it) is not
//! a leaf's and is not listed here. The built-in leaves of `bt_core` use no device.

use std::sync::Arc;

use hal::DeviceKind;

use crate::checks::arm_id;
use crate::{detach, dressing, motion, roll, sensing, tape};

/// A device a leaf may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Uses {
    /// This device, which the leaf cannot do without.
    Needs(DeviceKind),
    /// The arm the leaf's string port of this name names (`"hand"` or `"gripper"`; unset,
    /// the port's default).
    ArmNamedBy(&'static str),
    /// This device when the HAL has it; without it the leaf still runs, and leaves out
    /// what the device would have added (a measurement in its log and outputs).
    IfPresent(DeviceKind),
}

use DeviceKind::{
    Cutter, ForceTorque, Gripper, GripperArm, Hand, HandArm, Scanner, SceneCamera, TapeInspector,
    WristCamera,
};
use Uses::{ArmNamedBy, IfPresent, Needs};

/// Every registered skill leaf by node type name, with the devices it may use.
pub const LEAF_DEVICES: &[(&str, &[Uses])] = &[
    (roll::aim_at_blade::NAME, &[Needs(Cutter)]),
    (
        detach::align_fingertip::NAME,
        &[Needs(HandArm), Needs(WristCamera)],
    ),
    (
        tape::bimanual_place::NAME,
        &[
            Needs(HandArm),
            Needs(GripperArm),
            Needs(Hand),
            Needs(Gripper),
            Needs(Scanner),
            Needs(TapeInspector),
        ],
    ),
    (roll::cut_tape::NAME, &[Needs(Cutter)]),
    (sensing::force_below::NAME, &[Needs(ForceTorque)]),
    // GraspTape's sibling: the same leaf aimed at the tape's tail at the blade.
    (
        "GraspTail",
        &[
            Needs(HandArm),
            Needs(Hand),
            Needs(ForceTorque),
            Needs(Cutter),
        ],
    ),
    (
        dressing::grasp_tape::NAME,
        &[Needs(HandArm), Needs(Hand), Needs(ForceTorque)],
    ),
    // It grips on the line to the hand's pinch, so it reads the hand arm's pose.
    (
        roll::grip_span::NAME,
        &[Needs(HandArm), Needs(GripperArm), Needs(Gripper)],
    ),
    (
        tape::measure_tape::NAME,
        &[Needs(HandArm), Needs(GripperArm)],
    ),
    (motion::move_hand::NAME, &[Needs(Hand)]),
    (motion::move_to::NAME, &[ArmNamedBy("arm")]),
    (
        dressing::peel_dressing::NAME,
        &[Needs(HandArm), Needs(ForceTorque), IfPresent(TapeInspector)],
    ),
    (
        dressing::place_gauze::NAME,
        &[
            Needs(GripperArm),
            Needs(Gripper),
            Needs(Scanner),
            IfPresent(TapeInspector),
        ],
    ),
    (
        tape::press_along_tape::NAME,
        &[ArmNamedBy("arm"), Needs(Scanner), Needs(TapeInspector)],
    ),
    (
        roll::pull_tape::NAME,
        &[Needs(HandArm), Needs(Hand), Needs(ForceTorque)],
    ),
    // The resume rule reads the F/T and compares it with the hand arm's own estimate.
    (
        motion::resume_after_stop::NAME,
        &[Needs(ForceTorque), Needs(HandArm)],
    ),
    (
        motion::safe_abort::NAME,
        &[Needs(Hand), Needs(HandArm), Needs(GripperArm)],
    ),
    (
        sensing::scan_wound::NAME,
        &[Needs(SceneCamera), Needs(Scanner)],
    ),
    (
        detach::scratch_tape_edge::NAME,
        &[
            Needs(HandArm),
            Needs(ForceTorque),
            Needs(WristCamera),
            IfPresent(TapeInspector),
        ],
    ),
    (tape::strip_slot::NAME, &[]),
];

/// The devices the leaf `type_name` may use; `None` for a name that is not a skill (a
/// built-in leaf, which uses none, or an unknown one).
pub fn devices_of(type_name: &str) -> Option<&'static [Uses]> {
    LEAF_DEVICES
        .iter()
        .find(|(name, _)| *name == type_name)
        .map(|(_, uses)| *uses)
}

/// The arm device a port value names (`"hand"`, `"gripper"`), as the skills read it.
pub fn arm_named(name: &str) -> Option<DeviceKind> {
    arm_id(&Arc::from(name)).ok().map(DeviceKind::arm)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Robot;
    use bt_core::{NodeKind, Registry, Value};

    #[test]
    fn every_registered_skill_has_an_entry_and_every_entry_is_registered() {
        let builtins = Registry::<Robot>::with_builtins();
        let mut r = Registry::<Robot>::with_builtins();
        crate::register(&mut r).unwrap();
        for name in r.names() {
            let Some(t) = r.get(name) else { continue };
            let leaf = matches!(t.manifest.kind, NodeKind::Action | NodeKind::Condition);
            if builtins.get(name).is_some() {
                assert!(devices_of(name).is_none(), "built-in {name} uses no device");
            } else if leaf {
                assert!(devices_of(name).is_some(), "skill {name} has no entry");
            }
        }
        for (name, uses) in LEAF_DEVICES {
            let t = r
                .get(name)
                .unwrap_or_else(|| panic!("{name} is not registered"));
            assert!(builtins.get(name).is_none(), "{name} is a built-in");
            for u in *uses {
                let ArmNamedBy(port) = u else { continue };
                let spec = t
                    .manifest
                    .find_port(port)
                    .unwrap_or_else(|| panic!("{name} has no port {port}"));
                let Some(Value::Str(default)) = &spec.default else {
                    panic!("{name}.{port} has no string default");
                };
                assert!(arm_named(default).is_some(), "{name}.{port} = {default}");
                for choice in spec.choices {
                    assert!(arm_named(choice).is_some(), "{name}.{port}: {choice}");
                }
            }
        }
        let names: Vec<&str> = LEAF_DEVICES.iter().map(|(n, _)| *n).collect();
        let mut unique = names.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), names.len(), "one entry per leaf");
    }

    #[test]
    fn arms_are_named_as_trees_name_them() {
        assert_eq!(arm_named("hand"), Some(HandArm));
        assert_eq!(arm_named("gripper"), Some(GripperArm));
        assert_eq!(arm_named("left"), None);
        assert_eq!(devices_of("Wait"), None);
        assert_eq!(devices_of("MoveHand"), Some(&[Needs(Hand)][..]));
    }
}
