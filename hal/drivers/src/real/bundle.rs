//! The real robot's bundle: the configured drivers behind [`Hal`], and its control step.

use std::sync::Arc;
use std::time::{Duration, Instant};

use hal::{
    Arm, ArmId, Camera, CameraId, Clock, Fixtures, ForceTorque, Gripper, Hal, HalError, Hand, Pose,
    SurfaceScanner,
};

use super::arms::{open_arm, open_gripper};
use super::error::{DriverError, device};
#[cfg(feature = "ros2")]
use super::sensing::Sensing;
#[cfg(not(feature = "ros2"))]
use super::sensing_off::Sensing;
use crate::MonotonicClock;
use crate::ati_netft::{Calibration, NetFt, NetFtConfig};
use crate::config::{Backend, ForceTorqueDriver, HalConfig, HandDriver, socket};
use crate::rh56::{Rh56, Rh56Config};

/// Control period of the real robot (the FCI's 1 kHz).
pub const PERIOD: Duration = Duration::from_millis(1);
/// The F/T sensor sits this far behind the hand's fingertip along the tool z axis, m
/// (the same mounting as the simulator's: sensor, then the RH56 hand to its index tip).
const SENSOR_BEHIND_TIP: f64 = 0.15;

/// How long devices may take to deliver their first data after opening.
const STARTUP: Duration = Duration::from_secs(2);

/// The robot's drivers.
pub struct RealHal {
    clock: Arc<MonotonicClock>,
    hand_arm: Option<Box<dyn Arm>>,
    gripper_arm: Option<Box<dyn Arm>>,
    gripper: Option<Box<dyn Gripper>>,
    hand: Option<Rh56>,
    ft: Option<NetFt>,
    sensing: Sensing,
    fixtures: Fixtures,
    next: Instant,
}

impl RealHal {
    /// Open every configured device, and wait until each has delivered data.
    pub fn open(config: &HalConfig) -> Result<Self, DriverError> {
        if config.backend != Backend::Real {
            return Err(DriverError::NotReal);
        }
        let clock = Arc::new(MonotonicClock::new());
        let ft = open_ft(config, &clock, None)?;
        let hand = open_hand(config, &clock)?;
        let hand_arm = open_arm(
            config.hand_arm.as_ref(),
            "hand_arm",
            ArmId::Hand,
            clock.clone(),
        )?;
        let gripper_arm = open_arm(
            config.gripper_arm.as_ref(),
            "gripper_arm",
            ArmId::Gripper,
            clock.clone(),
        )?;
        let gripper = open_gripper(config.gripper.as_ref(), clock.clone())?;
        let sensing = Sensing::open(config, clock.clone())?;
        let mut real = RealHal {
            clock,
            hand_arm,
            gripper_arm,
            gripper,
            hand,
            ft,
            sensing,
            fixtures: config.fixtures(),
            next: Instant::now(),
        };
        real.wait_until_healthy(config)?;
        real.follow_tools();
        Ok(real)
    }

    /// Every device has delivered data before the first tree tick, or the run does not
    /// start: a tree's first guard would otherwise read a sensor that has not spoken yet.
    fn wait_until_healthy(&mut self, config: &HalConfig) -> Result<(), DriverError> {
        let deadline = Instant::now() + STARTUP;
        loop {
            // Cameras on an arm need its pose for nothing but `pose()`; set it anyway,
            // so that the first frame a tree reads is placed where the arm is.
            self.follow_tools();
            let devices = [
                ("force_torque", self.ft.as_ref().map(|f| f.health())),
                ("hand", self.hand.as_ref().map(|h| h.health())),
                ("hand_arm", self.hand_arm.as_ref().map(|a| a.health())),
                ("gripper_arm", self.gripper_arm.as_ref().map(|a| a.health())),
                ("gripper", self.gripper.as_ref().map(|g| g.health())),
            ];
            let sensing = self.sensing.health().into_iter().map(|(n, h)| (n, Some(h)));
            let Some((name, health)) = devices
                .into_iter()
                .chain(sensing)
                .find_map(|(n, h)| h.filter(|h| !h.is_ok()).map(|h| (n, h)))
            else {
                return Ok(());
            };
            if Instant::now() >= deadline {
                return Err(device(
                    name,
                    &config.address_of(name),
                    format!(
                        "not healthy {} s after opening: {health}",
                        STARTUP.as_secs_f64()
                    ),
                ));
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// Pass the arms' tool poses to what rides on them: the hand's fingertips, the F/T
    /// sensor's frame, cameras mounted on a tool.
    fn follow_tools(&mut self) {
        let hand_tool = self.hand_arm.as_ref().map(|a| a.state().tool);
        let gripper_tool = self.gripper_arm.as_ref().map(|a| a.state().tool);
        if let Some(tool) = hand_tool {
            if let Some(hand) = &mut self.hand {
                hand.set_tool_pose(tool);
            }
            if let Some(ft) = &mut self.ft {
                ft.set_pose(tool * Pose::translation(0.0, 0.0, -SENSOR_BEHIND_TIP));
            }
        }
        self.sensing.set_tools(hand_tool, gripper_tool);
    }
}

/// Open the F/T sensor `config` has, if any; its readings are stale after `stale_after`
/// (unset: the driver's default).
pub(super) fn open_ft(
    config: &HalConfig,
    clock: &Arc<MonotonicClock>,
    stale_after: Option<Duration>,
) -> Result<Option<NetFt>, DriverError> {
    let Some(ForceTorqueDriver::NetFt {
        address,
        counts_per_force,
        counts_per_torque,
    }) = &config.force_torque
    else {
        return Ok(None);
    };
    let addr = socket(address, "address").map_err(|(_, m)| device("force_torque", address, m))?;
    let cal = Calibration {
        counts_per_force: *counts_per_force,
        counts_per_torque: *counts_per_torque,
    };
    let mut ft_config = NetFtConfig::new(addr, cal);
    if let Some(d) = stale_after {
        ft_config.stale_after = d;
    }
    NetFt::connect(ft_config, clock.clone())
        .map(Some)
        .map_err(|e| device("force_torque", address, e))
}

/// Open the hand `config` has, if any.
pub(super) fn open_hand(
    config: &HalConfig,
    clock: &Arc<MonotonicClock>,
) -> Result<Option<Rh56>, DriverError> {
    let hand_config = |id| Rh56Config {
        id,
        ..Rh56Config::default()
    };
    match &config.hand {
        None => Ok(None),
        Some(HandDriver::Rh56Serial { port, baud, id }) => {
            Rh56::serial(port, *baud, hand_config(*id), clock.clone())
                .map(Some)
                .map_err(|e| device("hand", port, e))
        }
        Some(HandDriver::Rh56Modbus { address, id }) => {
            let addr = socket(address, "address").map_err(|(_, m)| device("hand", address, m))?;
            Rh56::modbus(addr, hand_config(*id), clock.clone())
                .map(Some)
                .map_err(|e| device("hand", address, e))
        }
    }
}

impl Hal for RealHal {
    fn arm(&mut self, id: ArmId) -> Result<&mut dyn Arm, HalError> {
        let (arm, name) = match id {
            ArmId::Hand => (&mut self.hand_arm, "hand arm"),
            ArmId::Gripper => (&mut self.gripper_arm, "gripper arm"),
        };
        match arm {
            Some(a) => Ok(a.as_mut()),
            None => Err(HalError::MissingDevice(name)),
        }
    }
    fn hand(&mut self) -> Result<&mut dyn Hand, HalError> {
        self.hand
            .as_mut()
            .map(|h| h as &mut dyn Hand)
            .ok_or(HalError::MissingDevice("hand"))
    }
    fn gripper(&mut self) -> Result<&mut dyn Gripper, HalError> {
        match &mut self.gripper {
            Some(g) => Ok(g.as_mut()),
            None => Err(HalError::MissingDevice("gripper")),
        }
    }
    fn fixtures(&self) -> Fixtures {
        self.fixtures
    }
    fn force_torque(&mut self) -> Result<&mut dyn ForceTorque, HalError> {
        self.ft
            .as_mut()
            .map(|f| f as &mut dyn ForceTorque)
            .ok_or(HalError::MissingDevice("force/torque sensor"))
    }
    fn camera(&mut self, id: CameraId) -> Result<&mut dyn Camera, HalError> {
        self.sensing.camera(id)
    }
    fn scanner(&mut self) -> Result<&mut dyn SurfaceScanner, HalError> {
        self.sensing.scanner()
    }
    fn clock(&self) -> &dyn Clock {
        self.clock.as_ref()
    }
    fn control_period(&self) -> Duration {
        PERIOD
    }
    fn control_step(&mut self) -> Result<(), HalError> {
        // The devices run on their own; this paces the caller to the 1 kHz tick without
        // drifting (a late step is not followed by a burst to catch up).
        self.next += PERIOD;
        let now = Instant::now();
        if self.next > now {
            std::thread::sleep(self.next - now);
        } else {
            self.next = now;
        }
        self.follow_tools();
        Ok(())
    }
}
