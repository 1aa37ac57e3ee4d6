//! MeasureTape: the length of a strip held between the two grippers, measured as the paper
//! does — pull the grips apart until the tape is lightly taut, then take their distance.
//!
//! The gripper arm moves away from the hand arm along the line between their grip points
//! with a guarded move that ends when the tape's pull along that line reaches `tension`
//! (the arm's external-force estimate sees the tape); the hand arm holds still.

use bt_core::{
    Ctx, Failure, Leaf, NodeManifest, NodeResult, Range, Registry, RegistryError, Status,
};
use hal::{ArmCommand, ArmId, Motion, StopReason, Vec3};

use crate::Robot;
use crate::checks::{FORCE, MM_PER_M, SLOW_SPEED, metres, millimetres};
use crate::fail;

/// Node type name in tree files.
pub const NAME: &str = "MeasureTape";

/// Where an arm's pad holds a tape end, world frame.
pub(crate) fn grip_point(robot: &mut Robot, id: ArmId) -> Result<Vec3, Failure> {
    let arm = robot.arm(id).map_err(fail::hal)?;
    let tool = arm.state().tool;
    Ok(tool.translation.vector + tool.rotation * Vec3::z() * arm.pad())
}

bt_core::leaf_ports! {
    /// MeasureTape's ports.
    struct Ports {
        /// Pull that counts as taut.
        tension: in f64 = 0.5, unit("N"), range(FORCE);
        /// Gripper speed.
        speed_mm_s: in f64 = 10.0, unit("mm/s"), range(SLOW_SPEED),
            renamed_from("speed", "m/s", MM_PER_M);
        /// Give up when the grips are this far apart.
        max_length_mm: in f64 = 600.0, unit("mm"),
            range(Range::new(0.0, 1000.0).excluding_min().named("a length")),
            renamed_from("max_length", "m", MM_PER_M);
        /// Distance between the grips with the tape taut.
        length_mm: out f64, unit("mm"), renamed_from("length", "m", MM_PER_M);
    }
}

struct MeasureTape {
    ports: Ports,
    moving: bool,
}

impl Leaf<Robot> for MeasureTape {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.moving = false;
        let tension = self.ports.tension(cx)?;
        let speed = metres(self.ports.speed_mm_s(cx)?);
        let max_length = metres(self.ports.max_length_mm(cx)?);
        if let Some(why) = cx.world.safety_fault() {
            return Err(Failure::new("safety", format!("motion refused: {why}")));
        }
        let a = grip_point(cx.world, ArmId::Hand)?;
        let b = grip_point(cx.world, ArmId::Gripper)?;
        let apart = b - a;
        let Some(direction) = apart.try_normalize(1e-6) else {
            return Err(Failure::port(
                "max_length_mm",
                "the two grips are at the same point",
            ));
        };
        let distance = apart.norm();
        if distance >= max_length {
            return Err(Failure::new(
                "no_tension",
                format!(
                    "the grips are already {:.0} mm apart, beyond max_length_mm {:.0} mm",
                    distance * 1e3,
                    max_length * 1e3
                ),
            ));
        }
        cx.world
            .arm(ArmId::Gripper)
            .and_then(|arm| {
                arm.command(ArmCommand::GuardedMove {
                    direction,
                    speed,
                    force_threshold: tension,
                    max_distance: max_length - distance,
                })
            })
            .map_err(fail::hal)?;
        self.moving = true;
        Ok(Status::Running)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let motion = cx
            .world
            .arm(ArmId::Gripper)
            .map_err(fail::hal)?
            .state()
            .motion;
        let result = match motion {
            Motion::Moving { .. } => return Ok(Status::Running),
            Motion::Done => {
                let a = grip_point(cx.world, ArmId::Hand)?;
                let b = grip_point(cx.world, ArmId::Gripper)?;
                let l = (b - a).norm();
                cx.log(&format!("tape length {:.1} mm", l * 1e3));
                cx.set(&self.ports.length_mm, millimetres(l))?;
                Ok(Status::Success)
            }
            Motion::NoContact => Err(Failure::new(
                "no_tension",
                "the grips reached max_length_mm without the tape pulling: is a strip held?",
            )),
            Motion::Stopped(StopReason::Safety(why)) => Err(Failure::new("safety", why)),
            other => Err(Failure::new("stopped", format!("gripper arm: {other:?}"))),
        };
        self.moving = false;
        result
    }

    fn on_halted(&mut self, cx: &mut Ctx<'_, Robot>) {
        if std::mem::take(&mut self.moving)
            && let Err(e) = cx
                .world
                .arm(ArmId::Gripper)
                .and_then(|a| a.command(ArmCommand::Hold))
        {
            cx.log(&format!("halted, but the gripper arm refused to hold: {e}"));
        }
    }
}

/// The MeasureTape manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Measures the strip held between the hand and the gripper: the gripper arm moves \
         away from the hand along the line between the grips until the tape pulls with \
         `tension`, and `length_mm` is then the distance between the grip points (the paper's \
         method). Fails with `no_tension` when nothing pulls within `max_length_mm`.",
    )
    .failure(
        "no_tension",
        "the grips got `max_length_mm` apart without feeling the tape: nothing held, or it slipped",
    )
    .failures([fail::SAFETY, fail::STOPPED, fail::HAL])
    .asynchronous()
    .ports(Ports::specs())
}

/// Register MeasureTape.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), |p| {
        Ok(MeasureTape {
            ports: Ports::bind(p)?,
            moving: false,
        })
    })
}
