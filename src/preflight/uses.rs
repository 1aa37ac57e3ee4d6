//! Which devices a loaded tree uses: each leaf's entry in `skills::devices`, with the
//! arm a port names resolved from the tree's literal (or the port's default).

use bt_core::{NodeInfo, NodeKind, Registry, Value};
use hal::DeviceKind;
use skills::devices::{Uses, arm_named, devices_of};

use crate::Robot;

/// A node that uses a device.
#[derive(Clone, Debug, PartialEq)]
pub struct User {
    /// Its node type (`MoveTo`).
    pub type_name: String,
    /// Its path in the tree.
    pub path: String,
    /// Where it is written, `file:line:column`.
    pub location: String,
    /// Whether it cannot do without the device (else it uses it only when present).
    pub needs: bool,
    /// Why this device, when a port decides it (`arm: "{arm}"`).
    pub note: Option<String>,
}

impl User {
    /// The node in words: `MoveTo at hip/Sequence/MoveTo (trees/hip.ron:12:9)`.
    pub fn describe(&self) -> String {
        let note = self
            .note
            .as_ref()
            .map(|n| format!(", {n}"))
            .unwrap_or_default();
        format!(
            "{} at {} ({}{note})",
            self.type_name, self.path, self.location
        )
    }
}

/// A device a tree uses, and the nodes that use it.
#[derive(Clone, Debug, PartialEq)]
pub struct Use {
    /// The device.
    pub device: DeviceKind,
    /// Whether some node cannot do without it (else every node uses it only if present).
    pub needed: bool,
    /// The nodes, in tree order.
    pub by: Vec<User>,
}

/// The devices the leaves among `nodes` use, in [`DeviceKind::ALL`]'s order.
pub fn devices_used(nodes: &[NodeInfo], registry: &Registry<Robot>) -> Vec<Use> {
    let mut uses: Vec<Use> = Vec::new();
    for node in nodes {
        if !matches!(node.kind, NodeKind::Action | NodeKind::Condition) {
            continue;
        }
        for u in devices_of(&node.type_name).unwrap_or_default() {
            let (devices, needed, note) = resolve(*u, node, registry);
            for device in devices {
                let user = User {
                    type_name: node.type_name.clone(),
                    path: node.path.clone(),
                    location: node.location.clone(),
                    needs: needed,
                    note: note.clone(),
                };
                match uses.iter_mut().find(|x| x.device == device) {
                    Some(x) => {
                        x.needed |= needed;
                        x.by.push(user);
                    }
                    None => uses.push(Use {
                        device,
                        needed,
                        by: vec![user],
                    }),
                }
            }
        }
    }
    uses.sort_by_key(|u| u.device);
    uses
}

/// The devices one entry means for `node`, whether they are needed, and why when a port
/// decides.
fn resolve(
    u: Uses,
    node: &NodeInfo,
    registry: &Registry<Robot>,
) -> (Vec<DeviceKind>, bool, Option<String>) {
    match u {
        Uses::Needs(d) => (vec![d], true, None),
        Uses::IfPresent(d) => (vec![d], false, Some("only when present".into())),
        Uses::ArmNamedBy(port) => {
            let given = node.params.iter().find(|(p, _)| p == port).map(|(_, v)| v);
            let default = || {
                let spec = registry.get(&node.type_name)?.manifest.find_port(port)?;
                match &spec.default {
                    Some(Value::Str(s)) => Some(s.to_string()),
                    _ => None,
                }
            };
            let both = vec![DeviceKind::HandArm, DeviceKind::GripperArm];
            match given {
                // A blackboard key is only read when the node runs: either arm.
                Some(v) if v.starts_with('{') => (
                    both,
                    true,
                    Some(format!("`{port}: \"{v}\"` may name either arm")),
                ),
                Some(v) => match arm_named(v) {
                    Some(d) => (vec![d], true, None),
                    None => (both, true, Some(format!("`{port}: \"{v}\"`"))),
                },
                None => match default().as_deref().and_then(arm_named) {
                    Some(d) => (vec![d], true, None),
                    None => (both, true, None),
                },
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bt_core::syntax::MemoryProvider;

    fn nodes(text: &str) -> Vec<NodeInfo> {
        let files = MemoryProvider::new().add("t.ron", text);
        let loaded = bt_core::load(&crate::registry(), &files, "t.ron".as_ref(), None)
            .unwrap_or_else(|e| panic!("{e:?}"));
        loaded.tree.nodes().to_vec()
    }

    #[test]
    fn arm_ports_are_resolved_from_literals_defaults_and_keys() {
        let text = r#"TreeFile(main: "t", trees: { "t": Tree(root: Sequence([
            Action("MoveTo", { "position": [0.0, 0.0, 0.3] }),
            Action("MoveTo", { "arm": "gripper", "position": [0.0, 0.0, 0.3] }),
            Condition("ForceBelow", { "limit": 5.0 }),
            Action("MoveHand", {}),
            Action("Wait", { "duration": "1s" }),
        ])) })"#;
        let uses = devices_used(&nodes(text), &crate::registry());
        let devices: Vec<DeviceKind> = uses.iter().map(|u| u.device).collect();
        assert_eq!(
            devices,
            [
                DeviceKind::ForceTorque,
                DeviceKind::Hand,
                DeviceKind::HandArm,
                DeviceKind::GripperArm
            ]
        );
        assert!(uses.iter().all(|u| u.needed && u.by.len() == 1));
        assert!(
            uses[2].by[0].location.starts_with("t.ron:2:"),
            "{:?}",
            uses[2]
        );
        let keyed = r#"TreeFile(main: "t", trees: { "t": Tree(
            blackboard: { "which": "hand" },
            root: Sequence([
                Action("MoveTo", { "arm": "{which}", "position": [0.0, 0.0, 0.3] }),
                Action("ScratchTapeEdge", { "policy": "mp" }),
            ])) })"#;
        let uses = devices_used(&nodes(keyed), &crate::registry());
        let arms: Vec<&Use> = uses
            .iter()
            .filter(|u| matches!(u.device, DeviceKind::HandArm | DeviceKind::GripperArm))
            .collect();
        assert_eq!(arms.len(), 2, "a key may name either arm");
        assert!(
            arms[1].by[0]
                .describe()
                .contains("`arm: \"{which}\"` may name either arm"),
            "{:?}",
            arms[1]
        );
        let inspection = uses
            .iter()
            .find(|u| u.device == DeviceKind::TapeInspector)
            .unwrap();
        assert!(!inspection.needed, "ScratchTapeEdge runs without it");
    }
}
