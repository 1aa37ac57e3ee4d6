//! Each configured device opened on its own, for a preflight: a device that does not open
//! is reported without keeping the others from being opened and checked, and each opened
//! one says what its stream should look like ([`Expected`]).
//!
//! [`RealHal::open`](super::RealHal::open) stops at the first device that fails; a
//! preflight wants every failing device listed, so here each opens by itself (a camera
//! with its own Zenoh session) and the caller polls them through the HAL traits.

use std::sync::Arc;
use std::time::Duration;

use hal::{Arm, ArmId, Camera, CameraId, Clock, DeviceKind, Gripper, Health};

use super::arms::{gripper_settings, open_arm, open_gripper};
use super::bundle::{open_ft, open_hand};
use super::error::DriverError;
#[cfg(feature = "ros2")]
use super::sensing::Sensing;
#[cfg(not(feature = "ros2"))]
use super::sensing_off::Sensing;
use crate::MonotonicClock;
use crate::ati_netft::NetFt;
use crate::config::{Backend, Cameras, HalConfig};
use crate::rh56::{Rh56, Rh56Config};

/// Records per second the Net F/T streams in real-time mode: one per internal sample of
/// the Axia80, 7000 a second (ATI's manual, see [`crate::ati_netft`]).
pub const NETFT_RATE: f64 = 7000.0;

/// An arm's state older than this is stale: five of the FCI's 1 ms cycles, the margin
/// the safety envelope gives the F/T data by default.
pub const ARM_DEADLINE: Duration = Duration::from_millis(5);

/// What a healthy device's stream looks like.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Expected {
    /// Updates per second the driver should see, when it counts them.
    pub rate: Option<f64>,
    /// What one update is, for messages ("records", "polls", "frames", "states").
    pub unit: &'static str,
    /// Data older than this is stale.
    pub deadline: Duration,
}

/// One configured device, opened or not.
pub struct Probed {
    /// Which device.
    pub kind: DeviceKind,
    /// Its address, serial port or topics, as the configuration gives them.
    pub address: String,
    /// The opened device, or why it did not open.
    pub opened: Result<Opened, DriverError>,
}

/// An opened device, polled through the HAL traits.
pub struct Opened {
    device: Device,
    expected: Expected,
    clock: Arc<MonotonicClock>,
}

enum Device {
    ForceTorque(NetFt),
    Hand(Rh56),
    Arm(Box<dyn Arm>),
    Gripper(Box<dyn Gripper>),
    // The session of a camera or the scanner closes with it.
    Camera(Sensing, CameraId),
    Scanner(Sensing),
}

impl Opened {
    /// The device's health now.
    pub fn health(&mut self) -> Health {
        match &mut self.device {
            Device::ForceTorque(ft) => hal::ForceTorque::health(ft),
            Device::Hand(h) => hal::Hand::health(h),
            Device::Arm(a) => a.health(),
            Device::Gripper(g) => g.health(),
            Device::Camera(s, id) => camera(s, *id).map_or_else(fault, |c| c.health()),
            Device::Scanner(s) => s.scanner().map_or_else(fault, |c| c.health()),
        }
    }

    /// Updates the driver has counted since it opened (F/T records, hand polls), if it
    /// counts them.
    pub fn updates(&self) -> Option<u64> {
        match &self.device {
            Device::ForceTorque(ft) => Some(ft.stats().received),
            Device::Hand(h) => Some(h.stats().polls),
            _ => None,
        }
    }

    /// When the newest data arrived, on [`Opened::now`]'s clock, if the device says.
    pub fn newest(&mut self) -> Option<Duration> {
        match &mut self.device {
            Device::ForceTorque(ft) => ft.latest_record().map(|r| r.stamp),
            Device::Arm(a) => a.external_force().map(|f| f.stamp),
            // The smallest frame there is: only its stamp is wanted.
            Device::Camera(s, id) => camera(s, *id).ok()?.frame(1).map(|f| f.stamp),
            Device::Hand(_) | Device::Gripper(_) | Device::Scanner(_) => None,
        }
    }

    /// The clock the drivers stamp their data with.
    pub fn now(&self) -> Duration {
        self.clock.now()
    }

    /// What its stream should look like.
    pub fn expected(&self) -> Expected {
        self.expected
    }
}

fn fault(e: hal::HalError) -> Health {
    Health::Fault(e.to_string())
}

fn camera(s: &mut Sensing, id: CameraId) -> Result<&mut dyn Camera, hal::HalError> {
    s.camera(id)
}

/// Open every device `config` has, each on its own: the real rig's devices in
/// [`DeviceKind::ALL`]'s order (the blade is a fixture, with nothing to open).
pub fn open_each(config: &HalConfig) -> Result<Vec<Probed>, DriverError> {
    if config.backend != Backend::Real {
        return Err(DriverError::NotReal);
    }
    let clock = Arc::new(MonotonicClock::new());
    let mut out = Vec::new();
    for kind in DeviceKind::ALL {
        if kind == DeviceKind::Blade || !config.has(kind) {
            continue;
        }
        let field = HalConfig::field_of(kind).unwrap_or_default();
        let opened = open_one(config, kind, &clock).map(|(device, expected)| Opened {
            device,
            expected,
            clock: clock.clone(),
        });
        out.push(Probed {
            kind,
            address: config.address_of(field),
            opened,
        });
    }
    Ok(out)
}

fn open_one(
    config: &HalConfig,
    kind: DeviceKind,
    clock: &Arc<MonotonicClock>,
) -> Result<(Device, Expected), DriverError> {
    let arm = |field, id| -> Result<(Device, Expected), DriverError> {
        let driver = match id {
            ArmId::Hand => config.hand_arm.as_ref(),
            ArmId::Gripper => config.gripper_arm.as_ref(),
        };
        let arm = open_arm(driver, field, id, clock.clone())?;
        Ok((
            Device::Arm(arm.ok_or_else(|| not_configured(field))?),
            Expected {
                rate: None,
                unit: "states",
                deadline: ARM_DEADLINE,
            },
        ))
    };
    match kind {
        DeviceKind::ForceTorque => {
            let deadline = config.force_deadline();
            let ft = open_ft(config, clock, Some(deadline))?;
            Ok((
                Device::ForceTorque(ft.ok_or_else(|| not_configured("force_torque"))?),
                Expected {
                    rate: Some(NETFT_RATE),
                    unit: "records",
                    deadline,
                },
            ))
        }
        DeviceKind::Hand => {
            let hand = open_hand(config, clock)?.ok_or_else(|| not_configured("hand"))?;
            // The driver's own rule: no poll for three periods is stale.
            let period = Rh56Config::default().poll_period;
            Ok((
                Device::Hand(hand),
                Expected {
                    rate: Some(1.0 / period.as_secs_f64()),
                    unit: "polls",
                    deadline: 3 * period,
                },
            ))
        }
        DeviceKind::HandArm => arm("hand_arm", ArmId::Hand),
        DeviceKind::GripperArm => arm("gripper_arm", ArmId::Gripper),
        DeviceKind::Gripper => {
            let driver = config.gripper.as_ref();
            let deadline = driver.map_or(Duration::ZERO, |d| gripper_settings(d).deadline);
            let g =
                open_gripper(driver, clock.clone())?.ok_or_else(|| not_configured("gripper"))?;
            Ok((
                Device::Gripper(g),
                Expected {
                    rate: None,
                    unit: "states",
                    deadline,
                },
            ))
        }
        DeviceKind::WristCamera | DeviceKind::SceneCamera => {
            let (id, field) = match kind {
                DeviceKind::WristCamera => (CameraId::Wrist, "wrist_camera"),
                _ => (CameraId::Scene, "scene_camera"),
            };
            let cams = config.cameras.clone().unwrap_or_default();
            let (wrist, scene) = match id {
                CameraId::Wrist => (cams.wrist, None),
                CameraId::Scene => (None, cams.scene),
            };
            let deadline = wrist
                .as_ref()
                .or(scene.as_ref())
                .map_or(Duration::ZERO, |c| {
                    Duration::from_secs_f64(c.qos.deadline_ms * 1e-3)
                });
            let only = HalConfig {
                cameras: Some(Cameras { wrist, scene }),
                scanner: None,
                ..config.clone()
            };
            let mut sensing = Sensing::open(&only, clock.clone())?;
            if sensing.camera(id).is_err() {
                return Err(not_configured(field));
            }
            Ok((
                Device::Camera(sensing, id),
                Expected {
                    rate: None,
                    unit: "frames",
                    deadline,
                },
            ))
        }
        DeviceKind::Scanner => {
            let deadline = config.scanner.as_ref().map_or(Duration::ZERO, |s| {
                Duration::from_secs_f64(s.qos.deadline_ms * 1e-3)
            });
            let only = HalConfig {
                cameras: None,
                ..config.clone()
            };
            Ok((
                Device::Scanner(Sensing::open(&only, clock.clone())?),
                Expected {
                    rate: None,
                    unit: "clouds",
                    deadline,
                },
            ))
        }
        DeviceKind::Blade | DeviceKind::Cutter | DeviceKind::TapeInspector => {
            Err(not_configured("device"))
        }
    }
}

/// A device the configuration was checked to have and the opener did not find: a bug
/// between the two, reported rather than panicking.
fn not_configured(field: &'static str) -> DriverError {
    super::error::device(field, "", "not in the configuration")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ati_netft::{FakeNetFt, FakeOptions};

    #[test]
    fn each_device_opens_on_its_own_and_one_that_fails_does_not_stop_the_others() {
        let ft = FakeNetFt::start(FakeOptions::default()).unwrap();
        // Nothing listens here: the hand's connection is refused.
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap();
        let text = format!(
            "HalConfig(backend: Real, force_deadline_ms: Some(20.0),\n force_torque: Some(NetFt(address: \"{}\", counts_per_force: 1000000.0, counts_per_torque: 1000000.0)),\n hand: Some(Rh56Modbus(address: \"{port}\", id: 1)))",
            ft.address()
        );
        let config = HalConfig::parse("lab.ron", &text).unwrap();
        let probed = open_each(&config).unwrap();
        let kinds: Vec<DeviceKind> = probed.iter().map(|p| p.kind).collect();
        assert_eq!(kinds, [DeviceKind::ForceTorque, DeviceKind::Hand]);
        let hand = &probed[1];
        assert_eq!(hand.address, port.to_string());
        let e = hand.opened.as_ref().err().expect("refused");
        assert!(e.to_string().contains(&port.to_string()), "{e}");
        let Ok(ft) = &probed[0].opened else {
            panic!("the F/T did not open")
        };
        let x = ft.expected();
        assert_eq!(
            (x.rate, x.unit, x.deadline),
            (Some(NETFT_RATE), "records", Duration::from_millis(20))
        );
        let sim = HalConfig::parse("s.ron", "HalConfig(backend: Sim)").unwrap();
        assert!(matches!(open_each(&sim), Err(DriverError::NotReal)));
    }
}
