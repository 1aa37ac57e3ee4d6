//! PlaceGauze: put the gauze pad the gripper holds flat on the wound.
//!
//! The skin is scanned for its normal n at `at` (the wound, e.g. ScanWound's `at`); the
//! gripper arm brings the pad, pads facing the skin (tool z = −n), 5 cm above the wound,
//! comes down along −n at 1 cm/s until the pad is `release_mm` above the scanned skin,
//! opens, and backs off 5 cm. Where the robot can inspect the result (the simulator's
//! tape inspection stands for a look by the scene camera), it writes the pad's offset
//! from the wound (mm), its tilt (°) and the share lying flat, and fails with `misplaced`
//! when the offset exceeds `max_offset_mm` or less than 80 % lies flat.

use std::sync::Arc;

use bt_core::{Ctx, Failure, Leaf, NodeManifest, NodeResult, Registry, RegistryError, Status};
use hal::{ArmId, Pose, Vec3};
use nalgebra::{Rotation3, UnitQuaternion};

use crate::Robot;
use crate::checks::point;
use crate::fail;
use crate::motion::straight::{hold_on_halt, progress, straight, transit};

/// Node type name in tree files.
pub const NAME: &str = "PlaceGauze";

const ABOVE: f64 = 0.05;
const TRAVEL: f64 = 0.05;
const DESCENT: f64 = 0.01;
/// Least share of the pad that must lie on the skin.
const MIN_FLAT: f64 = 0.8;

#[derive(Clone, Copy, Debug)]
enum Phase {
    Above { at: Vec3, n: Vec3 },
    Down { n: Vec3 },
    Released,
}

bt_core::leaf_ports! {
    /// PlaceGauze's ports.
    struct Ports {
        /// The wound [x, y, z].
        at: in Arc<[f64]>, required, unit("m"), check(point -> Vec3);
        /// Height above the skin the pad is let go at.
        release_mm: in f64 = 2.0, unit("mm"), range(0.0..=20.0);
        /// Largest accepted offset from the wound.
        max_offset_mm: in f64 = 5.0, unit("mm"), range(0.0..=100.0);
        /// The pad's centre from the wound.
        offset_mm: out f64, unit("mm");
        /// The pad's tilt against the skin.
        tilt_deg: out f64, unit("°");
        /// Share of the pad lying on the skin, 0–1.
        flat: out f64;
    }
}

struct PlaceGauze {
    ports: Ports,
    phase: Option<Phase>,
}

/// The gripper's tool pose with its pads `lift` above `p` along `n`, facing the skin.
fn facing(p: Vec3, n: Vec3, pad: f64, lift: f64, current: &UnitQuaternion<f64>) -> Pose {
    let z = -n;
    // Keep the tool's x as it was, in the plane square to the normal.
    let x0 = current * Vec3::x();
    let x = (x0 - z * x0.dot(&z))
        .try_normalize(1e-6)
        .unwrap_or_else(|| z.cross(&Vec3::y()).normalize());
    let r = Rotation3::from_basis_unchecked(&[x, z.cross(&x), z]);
    Pose::from_parts(
        (p + n * (pad + lift)).into(),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

impl PlaceGauze {
    fn step(&mut self, cx: &mut Ctx<'_, Robot>, phase: Phase) -> Result<Option<Phase>, Failure> {
        if progress(cx, ArmId::Gripper)?.is_none() {
            return Ok(Some(phase));
        }
        let arm = cx.world.arm(ArmId::Gripper).map_err(fail::hal)?;
        let (pad, tool) = (arm.pad(), arm.state().tool);
        match phase {
            Phase::Above { at, n } => {
                let release = self.ports.release_mm(cx)? * 1e-3;
                let down = facing(at, n, pad, release, &tool.rotation);
                straight(cx, ArmId::Gripper, down, DESCENT, "the pad's descent")?;
                Ok(Some(Phase::Down { n }))
            }
            Phase::Down { n } => {
                cx.world
                    .gripper()
                    .and_then(|g| g.open())
                    .map_err(fail::hal)?;
                let up =
                    Pose::from_parts((tool.translation.vector + n * ABOVE).into(), tool.rotation);
                straight(cx, ArmId::Gripper, up, TRAVEL, "backing off")?;
                Ok(Some(Phase::Released))
            }
            Phase::Released => {
                let report = cx
                    .world
                    .tape_inspector()
                    .and_then(|i| i.gauze())
                    .ok()
                    .flatten();
                let Some(r) = report else {
                    cx.log("gauze released (no inspection to check it)");
                    return Ok(None);
                };
                let max = self.ports.max_offset_mm(cx)?;
                cx.set(&self.ports.offset_mm, r.offset * 1e3)?;
                cx.set(&self.ports.tilt_deg, r.tilt.to_degrees())?;
                cx.set(&self.ports.flat, r.flat)?;
                cx.log(&format!(
                    "gauze {:.1} mm from the wound, tilted {:.1}°, {:.0} % flat",
                    r.offset * 1e3,
                    r.tilt.to_degrees(),
                    r.flat * 100.0
                ));
                if r.offset * 1e3 > max || r.flat < MIN_FLAT {
                    return Err(Failure::new(
                        "misplaced",
                        format!(
                            "the pad lies {:.1} mm from the wound with {:.0} % flat (at most \
                             {max:.1} mm, at least {:.0} %)",
                            r.offset * 1e3,
                            r.flat * 100.0,
                            MIN_FLAT * 100.0
                        ),
                    ));
                }
                Ok(None)
            }
        }
    }
}

impl Leaf<Robot> for PlaceGauze {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.phase = None;
        let at = self.ports.at(cx)?;
        self.ports.release_mm(cx)?;
        if let Some(why) = cx.world.safety_fault() {
            return Err(Failure::new("safety", format!("motion refused: {why}")));
        }
        let skin = cx
            .world
            .scanner()
            .and_then(|s| s.scan())
            .map_err(|e| Failure::new("scan", e.to_string()))?;
        let near = skin.closest(&at);
        let (at, n) = (near.point, near.normal);
        let arm = cx.world.arm(ArmId::Gripper).map_err(fail::hal)?;
        let (pad, tool) = (arm.pad(), arm.state().tool);
        let above = facing(at, n, pad, ABOVE, &tool.rotation);
        transit(cx, ArmId::Gripper, above, TRAVEL, "over the wound")?;
        self.phase = Some(Phase::Above { at, n });
        Ok(Status::Running)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let Some(phase) = self.phase.take() else {
            return Err(Failure::new("stopped", "no placement in progress"));
        };
        match self.step(cx, phase)? {
            Some(next) => {
                self.phase = Some(next);
                Ok(Status::Running)
            }
            None => Ok(Status::Success),
        }
    }

    fn on_halted(&mut self, cx: &mut Ctx<'_, Robot>) {
        if self.phase.take().is_some() {
            hold_on_halt(cx, ArmId::Gripper);
        }
    }
}

/// The PlaceGauze manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Puts the gauze pad the gripper holds flat on the wound at `at`: pads facing the \
         scanned skin, down to `release_mm` above it, opens, backs off. Writes the pad's \
         offset from the wound, its tilt and the share lying flat; fails with `misplaced` \
         beyond `max_offset_mm` or under 80 % flat.",
    )
    .failure(
        "misplaced",
        "the pad lies more than `max_offset_mm` from the wound, or less than 80 % of it lies flat",
    )
    .failure("scan", "the skin scan failed")
    .failures([
        fail::SAFETY,
        fail::UNREACHABLE,
        fail::STOPPED,
        fail::TRAJECTORY,
        fail::HAL,
    ])
    .asynchronous()
    .ports(Ports::specs())
}

/// Register PlaceGauze.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), |p| {
        Ok(PlaceGauze {
            ports: Ports::bind(p)?,
            phase: None,
        })
    })
}
