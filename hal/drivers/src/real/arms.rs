//! Opening the arms and the gripper: through libfranka-rs with feature `franka`, an error
//! that says how to rebuild without it.

use std::sync::Arc;

use hal::{Arm, ArmId, Gripper, Pose};

use super::error::{DriverError, device};
use crate::MonotonicClock;
use crate::config::{ArmDriver, GripperDriver};
use crate::franka::gripper::GripperSettings;

/// An arm's base in the world frame: the configured one, or where the simulator and the
/// example trees assume it (the hand arm 0.35 m to one side of the patient's midline, the
/// gripper arm to the other).
pub fn base(id: ArmId, configured: Option<[f64; 6]>) -> Pose {
    match configured {
        Some([x, y, z, roll, pitch, yaw]) => Pose::from_parts(
            nalgebra::Translation3::new(x, y, z),
            nalgebra::UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        ),
        None => match id {
            ArmId::Hand => Pose::translation(0.0, -0.35, 0.0),
            ArmId::Gripper => Pose::translation(0.0, 0.35, 0.0),
        },
    }
}

/// The gripper driver's settings from its configuration (unset values: the defaults).
pub fn gripper_settings(driver: &GripperDriver) -> GripperSettings {
    let GripperDriver::FrankaHand {
        speed,
        epsilon_inner,
        epsilon_outer,
        home,
        deadline_ms,
        ..
    } = driver;
    let d = GripperSettings::default();
    GripperSettings {
        speed: speed.unwrap_or(d.speed),
        epsilon_inner: epsilon_inner.unwrap_or(d.epsilon_inner),
        epsilon_outer: epsilon_outer.unwrap_or(d.epsilon_outer),
        home: home.unwrap_or(d.home),
        deadline: deadline_ms.map_or(d.deadline, |ms| {
            std::time::Duration::from_secs_f64(ms * 1e-3)
        }),
    }
}

#[cfg(feature = "franka")]
/// Open the arm `driver` configures as `field`, if any.
pub fn open_arm(
    driver: Option<&ArmDriver>,
    field: &'static str,
    id: ArmId,
    clock: Arc<MonotonicClock>,
) -> Result<Option<Box<dyn Arm>>, DriverError> {
    use crate::franka::{FrankaArm, LibfrankaLink};
    let Some(ArmDriver::Franka { address, base: at }) = driver else {
        return Ok(None);
    };
    let link = LibfrankaLink::connect(address).map_err(|e| device(field, address, e))?;
    let tool = match id {
        ArmId::Hand => 0.18,
        ArmId::Gripper => 0.1034,
    };
    let chain = hal::kinematics::Chain::panda()
        .map_err(|e| device(field, address, e))?
        .with_tool(Pose::translation(0.0, 0.0, tool));
    Ok(Some(Box::new(FrankaArm::start(
        link,
        base(id, *at),
        chain,
        clock,
    ))))
}

#[cfg(feature = "franka")]
/// Open the gripper `driver` configures, if any.
pub fn open_gripper(
    driver: Option<&GripperDriver>,
    clock: Arc<MonotonicClock>,
) -> Result<Option<Box<dyn Gripper>>, DriverError> {
    use crate::franka::gripper::{FrankaGripper, LibfrankaGripper};
    let Some(d @ GripperDriver::FrankaHand { address, .. }) = driver else {
        return Ok(None);
    };
    let link = LibfrankaGripper::connect(address).map_err(|e| device("gripper", address, e))?;
    Ok(Some(Box::new(FrankaGripper::start(
        link,
        gripper_settings(d),
        clock,
    ))))
}

/// Why a Franka device cannot be opened by this build.
#[cfg(not(feature = "franka"))]
const NO_FRANKA: &str =
    "this redress was built without the Franka driver: rebuild with `--features franka`";

#[cfg(not(feature = "franka"))]
/// Open the arm `driver` configures as `field`, if any.
pub fn open_arm(
    driver: Option<&ArmDriver>,
    field: &'static str,
    id: ArmId,
    _clock: Arc<MonotonicClock>,
) -> Result<Option<Box<dyn Arm>>, DriverError> {
    match driver {
        None => Ok(None),
        Some(ArmDriver::Franka { address, base: at }) => Err(device(
            field,
            address,
            format!(
                "{NO_FRANKA} (the arm would stand at {:?})",
                base(id, *at).translation.vector.as_slice()
            ),
        )),
    }
}

#[cfg(not(feature = "franka"))]
/// Open the gripper `driver` configures, if any.
pub fn open_gripper(
    driver: Option<&GripperDriver>,
    _clock: Arc<MonotonicClock>,
) -> Result<Option<Box<dyn Gripper>>, DriverError> {
    match driver {
        None => Ok(None),
        Some(GripperDriver::FrankaHand { address, .. }) => {
            Err(device("gripper", address, NO_FRANKA))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unset_gripper_values_take_the_drivers_defaults() {
        let d = GripperDriver::FrankaHand {
            address: "172.16.0.3".into(),
            speed: Some(0.05),
            epsilon_inner: None,
            epsilon_outer: None,
            home: Some(false),
            deadline_ms: Some(250.0),
        };
        let s = gripper_settings(&d);
        let default = GripperSettings::default();
        assert_eq!(s.speed, 0.05);
        assert_eq!(s.epsilon_inner, default.epsilon_inner);
        assert!(!s.home);
        assert_eq!(s.deadline, std::time::Duration::from_millis(250));
    }
}
