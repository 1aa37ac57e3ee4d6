//! ForceBelow: a guard on the contact force measured by the wrist force/torque sensor.

use bt_core::{Ctx, Failure, Leaf, NodeManifest, NodeResult, Registry, RegistryError, Status};

use crate::Robot;
use crate::checks::FORCE;
use crate::fail;

/// Node type name in tree files.
pub const NAME: &str = "ForceBelow";

bt_core::leaf_ports! {
    /// ForceBelow: its ports are all it holds.
    struct ForceBelow {
        /// Force limit.
        limit: in f64, required, unit("N"), range(FORCE);
    }
}

impl Leaf<Robot> for ForceBelow {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let limit = self.limit(cx)?;
        let ft = cx.world.force_torque().map_err(fail::hal)?;
        let health = ft.health();
        if !health.is_ok() {
            return Err(Failure::new(
                "sensor",
                format!("force/torque sensor {health}"),
            ));
        }
        let force = ft.wrench().value.force.norm();
        // Written so that NaN, which compares false, fails the guard.
        if force < limit {
            Ok(Status::Success)
        } else {
            // The reason allocates, but only when the guard trips, which ends the branch.
            Err(Failure::new(
                "force",
                format!("contact force {force:.2} N is not below the {limit:.2} N limit"),
            ))
        }
    }
}

/// The ForceBelow manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::condition(
        NAME,
        "Succeeds while the force measured by the wrist F/T sensor (magnitude, bias removed) \
         is below `limit`; fails with the measured force otherwise (`force`), and when the \
         sensor is stale or faulty (`sensor`). Put it first in a ReactiveSequence to guard \
         a motion.",
    )
    .failure(
        "force",
        "the measured force is at or above `limit` (the text gives both)",
    )
    .failure(
        "sensor",
        "the F/T sensor is stale or faulty: its reading vouches for nothing",
    )
    .failures([fail::HAL])
    .ports(ForceBelow::specs())
}

/// Register ForceBelow.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), ForceBelow::bind)
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use bt_core::Status;
    use hal::{Health, Vec3};

    use crate::fake::{Fake, one_node, tree};

    fn guard(limit: f64) -> String {
        one_node(&format!(
            "Condition(\"ForceBelow\", {{ \"limit\": {limit:?} }})"
        ))
    }

    #[test]
    fn succeeds_below_the_limit_and_fails_at_or_above_it() {
        let (fake, mut robot) = Fake::robot();
        let mut t = tree(&guard(10.0));
        fake.set_force(Vec3::new(3.0, 0.0, 4.0));
        assert_eq!(t.tick(&mut *robot), Status::Success);
        fake.set_force(Vec3::new(6.0, 0.0, 8.0));
        assert_eq!(
            t.tick(&mut *robot),
            Status::Failure,
            "10 N is not below 10 N"
        );
        let f = t.failure().unwrap();
        assert_eq!(f.reason.code, "force");
        assert!(
            f.reason
                .message
                .contains("10.00 N is not below the 10.00 N limit"),
            "{}",
            f.reason
        );
        fake.set_force(Vec3::new(f64::NAN, 0.0, 0.0));
        assert_eq!(t.tick(&mut *robot), Status::Failure, "NaN never passes");
    }

    #[test]
    fn a_stale_or_faulty_sensor_fails_with_its_health() {
        let (fake, mut robot) = Fake::robot();
        let mut t = tree(&guard(10.0));
        fake.set_ft_health(Health::Stale {
            age: Duration::from_millis(7),
        });
        assert_eq!(t.tick(&mut *robot), Status::Failure);
        let f = t.failure().unwrap();
        assert_eq!(f.reason.code, "sensor");
        assert!(
            f.reason.message.contains("stale (7.0 ms old)"),
            "{}",
            f.reason
        );
        fake.set_ft_health(Health::Fault("cable unplugged".into()));
        assert_eq!(t.tick(&mut *robot), Status::Failure);
        assert!(
            t.failure()
                .unwrap()
                .reason
                .message
                .contains("cable unplugged")
        );
    }

    #[test]
    fn a_limit_that_is_not_a_positive_force_is_refused() {
        let text = guard(0.0);
        let err = match bt_core::load_str(&crate::fake::registry(), "t.ron", &text) {
            Ok(_) => panic!("loaded"),
            Err(e) => e.report.render(),
        };
        assert!(err.contains("port `limit` of `ForceBelow`"), "{err}");
    }
}
