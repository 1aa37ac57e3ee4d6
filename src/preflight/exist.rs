//! Whether the tree uses only devices a real robot has: the cutter and the tape
//! inspection are the simulator's alone.

use super::checklist::{Item, Line};
use super::configured::users;
use super::uses::Use;

/// The item: a node that needs a device only the simulator has fails it; one that uses
/// such a device only when present is noted.
pub fn only_real_devices(uses: &[Use]) -> Item {
    let mut lines: Vec<Line> = uses
        .iter()
        .filter(|u| !u.device.on_real_rig())
        .map(|u| {
            if u.needed {
                Line::fail(format!(
                    "{}: only the simulator has it; needed by {}",
                    u.device,
                    users(u)
                ))
            } else {
                Line::pass(format!(
                    "{}: only the simulator has it; left out on this robot by {}",
                    u.device,
                    users(u)
                ))
            }
        })
        .collect();
    if lines.is_empty() {
        let names: Vec<&str> = uses.iter().map(|u| u.device.name()).collect();
        lines.push(Line::pass(format!(
            "a real robot has every device it uses: {}",
            names.join(", ")
        )));
    }
    Item::new("the tree uses only devices a real robot has", lines)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preflight::uses::User;
    use hal::DeviceKind;

    fn used(device: DeviceKind, needed: bool) -> Use {
        Use {
            device,
            needed,
            by: vec![User {
                type_name: "CutTape".into(),
                path: "t/CutTape".into(),
                location: "t.ron:3:5".into(),
                needs: true,
                note: None,
            }],
        }
    }

    #[test]
    fn a_device_only_the_simulator_has_fails_when_needed_and_not_when_optional() {
        let item =
            only_real_devices(&[used(DeviceKind::Hand, true), used(DeviceKind::Cutter, true)]);
        assert!(!item.passed);
        assert_eq!(
            item.lines[0].text,
            "dispenser cutter: only the simulator has it; needed by CutTape at t/CutTape (t.ron:3:5)"
        );
        assert!(only_real_devices(&[used(DeviceKind::TapeInspector, false)]).passed);
        // Named by the node that needs it, not by one that would report with it.
        let mut inspection = used(DeviceKind::TapeInspector, true);
        inspection.by.insert(
            0,
            User {
                type_name: "PeelDressing".into(),
                needs: false,
                note: Some("only when present".into()),
                ..inspection.by[0].clone()
            },
        );
        let item = only_real_devices(&[inspection]);
        assert!(
            item.lines[0]
                .text
                .ends_with("needed by CutTape at t/CutTape (t.ron:3:5), PeelDressing at t/CutTape (t.ron:3:5, only when present)"),
            "{}",
            item.lines[0].text
        );
        let item = only_real_devices(&[used(DeviceKind::Hand, true)]);
        assert!(item.passed);
        assert_eq!(
            item.lines[0].text,
            "a real robot has every device it uses: hand"
        );
    }
}
