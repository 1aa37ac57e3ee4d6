//! GripSpan: the gripper takes the tape span between the hand and the roll.
//!
//! The gripper opens, its arm brings the pads from 3 cm above to the point `distance_mm`
//! from `from` (e.g. the tape's end on the roll) on the line from `from` to the hand's
//! pinch, where the span runs, tool z down and x along `along`, and closes with `force`
//! N, giving the fingers half a second: the strip's far end for the cut, and later for
//! placement.

use std::sync::Arc;
use std::time::Duration;

use bt_core::{Ctx, Failure, Leaf, NodeManifest, NodeResult, Registry, RegistryError, Status};
use hal::{ArmId, Pose, Vec3};
use nalgebra::{Rotation3, UnitQuaternion};

use crate::Robot;
use crate::checks::point;
use crate::fail;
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

bt_core::leaf_ports! {
    /// GripSpan's ports.
    struct Ports {
        /// Where the span starts [x, y, z].
        from: in Arc<[f64]>, required, unit("m"), check(point -> Vec3);
        /// The span's direction.
        along: in Arc<[f64]>, required, check(point -> Vec3);
        /// How far from `from` towards the hand's pinch to grip.
        distance_mm: in f64 = 0.0, unit("mm"), range(0.0..=500.0);
        /// Grasp force.
        force: in f64 = 20.0, unit("N"), range(1.0..=70.0);
    }
}

struct GripSpan {
    ports: Ports,
    phase: Option<Phase>,
}

impl Leaf<Robot> for GripSpan {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.phase = None;
        let from = self.ports.from(cx)?;
        let along = self
            .ports
            .along(cx)?
            .try_normalize(1e-9)
            .ok_or_else(|| Failure::port("along", "must not be zero"))?;
        // The span runs straight from `from` to the hand's pinch, whichever way the pull
        // went: a pull a few degrees off `along` would leave a point along `along` off the
        // tape by that angle times the distance (the heel's cuts that found no tape).
        let pinch = crate::tape::measure_tape::grip_point(cx.world, ArmId::Hand)?;
        let span = (pinch - from).try_normalize(1e-6).unwrap_or(along);
        let at = from + span * self.ports.distance_mm(cx)? * 1e-3;
        self.ports.force(cx)?;
        let z = -Vec3::z();
        let x = (along - z * along.dot(&z))
            .try_normalize(1e-9)
            .ok_or_else(|| Failure::port("along", "must not be vertical"))?;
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
                let force = self.ports.force(cx)?;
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

/// The GripSpan manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "The gripper takes the tape span `distance_mm` from `from` on the line to the \
         hand's pinch (pads from above, x along `along`) and closes with `force` N.",
    )
    .failure("not_closed", "the gripper did not close on the span")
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

/// Register GripSpan.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), |p| {
        Ok(GripSpan {
            ports: Ports::bind(p)?,
            phase: None,
        })
    })
}
