//! GripSpan: the gripper takes the tape span between the hand and the roll.
//!
//! The gripper opens, its arm brings the pads from 3 cm above to the point
//! `from + along·distance_mm` on the span (e.g. from the tape's end on the roll, out along
//! the span), tool z down and x along the span, and closes with `force` N, giving the
//! fingers half a second: the strip's far end for the cut, and later for placement. Failure codes: `not_closed`,
//! `unreachable`, `safety`, `stopped`, `hal`, `port`.

use std::sync::Arc;
use std::time::Duration;

use bt_core::{
    BuildError, Ctx, Failure, Input, Leaf, NodeManifest, NodeResult, PortBindings, PortSpec,
    PortType, Registry, RegistryError, Status,
};
use hal::{ArmId, Pose, Vec3};
use nalgebra::{Rotation3, UnitQuaternion};

use crate::Robot;
use crate::fail::{self, check_literal, in_range, point, read};
use crate::motion::straight::{hold_on_halt, progress, straight, transit};

/// Node type name in tree files.
pub const NAME: &str = "GripSpan";

const ABOVE: f64 = 0.03;
const TRAVEL: f64 = 0.05;
const DESCENT: f64 = 0.01;
/// A Franka Hand takes about half a second to close on a thin object.
const CLOSING: Duration = Duration::from_millis(500);

#[derive(Clone, Copy, Debug)]
enum Phase {
    Above { down: Pose },
    Down,
    Closing { since: Duration },
}

struct GripSpan {
    from: Input<Arc<[f64]>>,
    along: Input<Arc<[f64]>>,
    distance_mm: Input<f64>,
    force: Input<f64>,
    phase: Option<Phase>,
}

fn grip_force(v: &f64) -> Result<f64, String> {
    in_range(1.0, 70.0, "N")(v)
}

impl Leaf<Robot> for GripSpan {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.phase = None;
        let from = read(cx, &self.from, point)?;
        let along = read(cx, &self.along, point)?
            .try_normalize(1e-9)
            .ok_or_else(|| fail::port("along", "must not be zero"))?;
        let at = from + along * read(cx, &self.distance_mm, in_range(0.0, 500.0, "mm"))? * 1e-3;
        read(cx, &self.force, grip_force)?;
        let z = -Vec3::z();
        let x = (along - z * along.dot(&z))
            .try_normalize(1e-9)
            .ok_or_else(|| fail::port("along", "must not be vertical"))?;
        if let Some(why) = cx.world.safety_fault() {
            return Err(Failure::new("safety", format!("motion refused: {why}")));
        }
        cx.world
            .gripper()
            .and_then(|g| g.open())
            .map_err(fail::hal)?;
        let pad = cx.world.arm(ArmId::Gripper).map_err(fail::hal)?.pad();
        let r = UnitQuaternion::from_rotation_matrix(&Rotation3::from_basis_unchecked(&[
            x,
            z.cross(&x),
            z,
        ]));
        let down = Pose::from_parts((at - z * pad).into(), r);
        let above = Pose::from_parts((at - z * (pad + ABOVE)).into(), r);
        transit(cx, ArmId::Gripper, above, TRAVEL, "over the span")?;
        self.phase = Some(Phase::Above { down });
        Ok(Status::Running)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let Some(phase) = self.phase.take() else {
            return Err(Failure::new("stopped", "no grip in progress"));
        };
        if progress(cx, ArmId::Gripper)?.is_none() {
            self.phase = Some(phase);
            return Ok(Status::Running);
        }
        match phase {
            Phase::Above { down } => {
                straight(cx, ArmId::Gripper, down, DESCENT, "onto the span")?;
                self.phase = Some(Phase::Down);
                Ok(Status::Running)
            }
            Phase::Down => {
                let force = read(cx, &self.force, grip_force)?;
                cx.world
                    .gripper()
                    .and_then(|g| g.close(force))
                    .map_err(fail::hal)?;
                self.phase = Some(Phase::Closing { since: cx.now() });
                Ok(Status::Running)
            }
            Phase::Closing { since } => {
                if cx.now().saturating_sub(since) < CLOSING {
                    self.phase = Some(phase);
                    return Ok(Status::Running);
                }
                let g = cx.world.gripper().map_err(fail::hal)?;
                if !g.is_closed() {
                    return Err(Failure::new("not_closed", "the gripper did not close"));
                }
                cx.log("the gripper holds the span");
                Ok(Status::Success)
            }
        }
    }

    fn on_halted(&mut self, cx: &mut Ctx<'_, Robot>) {
        if self.phase.take().is_some() {
            hold_on_halt(cx, ArmId::Gripper);
        }
    }
}

fn build(p: &PortBindings<'_>) -> Result<GripSpan, BuildError> {
    check_literal(p, "from", point)?;
    check_literal(p, "along", point)?;
    check_literal(p, "distance_mm", in_range(0.0, 500.0, "mm"))?;
    check_literal(p, "force", grip_force)?;
    Ok(GripSpan {
        from: p.input("from")?,
        along: p.input("along")?,
        distance_mm: p.input("distance_mm")?,
        force: p.input("force")?,
        phase: None,
    })
}

/// The GripSpan manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "The gripper takes the tape span at `from` + `along`·`distance_mm` (pads from \
         above, x along the span) and closes with `force` N.",
    )
    .asynchronous()
    .port(
        PortSpec::input(
            "from",
            PortType::FloatList,
            "Where the span starts [x, y, z], m.",
        )
        .required(),
    )
    .port(PortSpec::input("along", PortType::FloatList, "The span's direction.").required())
    .port(
        PortSpec::input(
            "distance_mm",
            PortType::Float,
            "How far along the span to grip, mm.",
        )
        .default(0.0),
    )
    .port(PortSpec::input("force", PortType::Float, "Grasp force, N.").default(20.0))
}

/// Register GripSpan.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), build)
}
