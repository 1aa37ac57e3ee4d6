//! Whether the configuration has every device the tree needs (and the F/T sensor, which
//! the safety envelope reads every control step whatever the tree does).

use hal::DeviceKind;
use hal_drivers::config::HalConfig;

use super::checklist::{Item, Line};
use super::uses::Use;

/// How many of a device's nodes a line names before it counts the rest.
const NAMED: usize = 2;

/// The item: each needed device of the real rig configured, or the located error that
/// says where it goes and how to add it. `uses` is none when no tree is checked.
pub fn configured(config: &HalConfig, uses: Option<&[Use]>, what: &str) -> Item {
    let mut lines = Vec::new();
    let envelope = "the safety envelope, every control step";
    let needed = uses
        .unwrap_or_default()
        .iter()
        .filter(|u| u.needed && u.device.on_real_rig());
    let ft_used = uses
        .unwrap_or_default()
        .iter()
        .any(|u| u.needed && u.device == DeviceKind::ForceTorque);
    if !ft_used {
        lines.push(line(config, DeviceKind::ForceTorque, envelope, what));
    }
    for u in needed {
        let mut by = users(u);
        if u.device == DeviceKind::ForceTorque {
            by = format!("{envelope}; {by}");
        }
        lines.push(line(config, u.device, &by, what));
    }
    let check = match uses {
        Some(_) => "the devices the tree uses are configured",
        None => "the devices every run uses are configured (no tree given)",
    };
    Item::new(check, lines)
}

fn line(config: &HalConfig, device: DeviceKind, by: &str, what: &str) -> Line {
    match config.require(&[device], what) {
        Ok(()) => {
            let field = HalConfig::field_of(device).unwrap_or_default();
            let at = config.address_of(field);
            let at = if at.is_empty() {
                String::new()
            } else {
                format!(" at {at}")
            };
            Line::pass(format!("{device}: configured{at}; used by {by}"))
        }
        Err(e) => Line::fail(format!("{e}; used by {by}")),
    }
}

/// The nodes that use a device, the first few by name: those that cannot do without it
/// first.
pub fn users(u: &Use) -> String {
    let mut by: Vec<&super::uses::User> = u.by.iter().collect();
    // Stable: tree order within each kind.
    by.sort_by_key(|n| !n.needs);
    let mut named: Vec<String> = by.iter().take(NAMED).map(|n| n.describe()).collect();
    if by.len() > NAMED {
        named.push(format!("{} more", by.len() - NAMED));
    }
    named.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preflight::uses::User;

    #[test]
    fn every_missing_device_is_listed_and_the_envelope_always_needs_the_ft() {
        let config = HalConfig::parse(
            "lab.ron",
            "HalConfig(\n  backend: Real,\n  hand: Some(Rh56Modbus(address: \"127.0.0.1:6000\", id: 1)),\n)",
        )
        .unwrap();
        let user = User {
            type_name: "AlignFingertip".into(),
            path: "t/AlignFingertip".into(),
            location: "t.ron:2:5".into(),
            needs: true,
            note: None,
        };
        let uses: Vec<Use> = [
            DeviceKind::Hand,
            DeviceKind::HandArm,
            DeviceKind::WristCamera,
        ]
        .into_iter()
        .map(|device| Use {
            device,
            needed: true,
            by: vec![user.clone()],
        })
        .collect();
        let item = configured(&config, Some(&uses), "the tree t");
        assert!(!item.passed);
        let failed: Vec<&str> = item
            .lines
            .iter()
            .filter(|l| !l.passed)
            .map(|l| l.text.as_str())
            .collect();
        assert_eq!(failed.len(), 3, "{failed:?}");
        assert!(
            failed[0].starts_with("lab.ron:1:1: the tree t needs the force/torque sensor")
                && failed[0].ends_with("used by the safety envelope, every control step"),
            "{}",
            failed[0]
        );
        assert!(
            failed[2].contains("needs the wrist camera")
                && failed[2].ends_with("used by AlignFingertip at t/AlignFingertip (t.ron:2:5)"),
            "{}",
            failed[2]
        );
        let hand = item.lines.iter().find(|l| l.passed).unwrap();
        assert_eq!(
            hand.text,
            "hand: configured at 127.0.0.1:6000; used by AlignFingertip at t/AlignFingertip (t.ron:2:5)"
        );
        let none = configured(&config, None, "any tree");
        assert_eq!(none.lines.len(), 1, "the F/T alone");
        assert!(!none.passed);
    }
}
