//! PullTape: pull the tape the hand pinches off its roll, by a length, along a direction.
//!
//! The hand's tool moves `length_mm` along `direction` at `speed_mm_s` under position
//! control (the roll turns on its spindle and the tape unwinds). Given `from` (the tape's
//! end as it lay on the roll), the pull ends `length_mm` beyond it along `direction`
//! instead, however far the grasp's test pull already drew the tape out: a flap's test pull
//! may take up its slack (GraspTape), and counted on top of it the strip
//! came out longer by that slack (up to 14 mm over the tree tests' bound in
//! `redress eval stress`). At the end the F/T
//! sensor must feel the tape pull back with at least `min_tension` N and the pinch must
//! still feel the tape; otherwise `slack` (the tape came out of the pinch, or is not
//! attached). The envelope's limit is `force_limit` for the pull. Writes the length
//! pulled (the tool's travel, mm) and the tension at the end.

use std::sync::Arc;

use bt_core::{Ctx, Failure, Leaf, NodeManifest, NodeResult, Registry, RegistryError, Status};
use hal::{ArmId, Pose, Vec3};

use crate::Robot;
use crate::checks::{FORCE, FORCE_LIMIT, direction, point};
use crate::dressing::pinch::{HELD, pinch_force};
use crate::fail;
use crate::motion::straight::{hold_on_halt, progress, straight};
use crate::sensing::ft::ft_force;

/// Node type name in tree files.
pub const NAME: &str = "PullTape";

bt_core::leaf_ports! {
    /// PullTape's ports.
    struct Ports {
        /// Direction to pull along (world).
        direction: in Arc<[f64]>, required, check(direction -> Vec3);
        /// Length to pull out (from `from`, when given).
        length_mm: in f64, required, unit("mm"), range(1.0..=1000.0);
        /// Where the pull is measured from: the tape's end on the roll [x, y, z].
        from: in Arc<[f64]>, optional, unit("m"), check(point -> Vec3);
        /// Pulling speed.
        speed_mm_s: in f64 = 20.0, unit("mm/s"), range(1.0..=100.0);
        /// Force limit on the hand.
        force_limit: in f64 = 10.0, unit("N"), range(FORCE_LIMIT);
        /// Least pull-back at the end.
        min_tension: in f64 = 0.2, unit("N"), range(FORCE);
        /// How far the hand pulled.
        pulled_mm: out f64, unit("mm");
        /// The tape's pull at the end.
        tension: out f64, unit("N");
    }
}

struct PullTape {
    ports: Ports,
    from: Option<Vec3>,
}

impl Leaf<Robot> for PullTape {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.from = None;
        let d = self.ports.direction(cx)?;
        let length = self.ports.length_mm(cx)? * 1e-3;
        let speed = self.ports.speed_mm_s(cx)? * 1e-3;
        let limit = self.ports.force_limit(cx)?;
        if let Some(why) = cx.world.safety_fault() {
            return Err(Failure::new("safety", format!("motion refused: {why}")));
        }
        cx.world.set_force_limit(limit).map_err(fail::hal)?;
        let tool = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.state().tool;
        let travel = match self.ports.from(cx)? {
            Some(end) => {
                let out = (tool.translation.vector - end).dot(&d);
                if out >= length {
                    return Err(Failure::port(
                        "length_mm",
                        format!(
                            "the hand is already {:.0} mm out from `from`, at least the {:.0} mm \
                             asked",
                            out * 1e3,
                            length * 1e3
                        ),
                    ));
                }
                length - out
            }
            None => length,
        };
        let to = Pose::from_parts((tool.translation.vector + d * travel).into(), tool.rotation);
        straight(cx, ArmId::Hand, to, speed, "pulling the tape out")?;
        self.from = Some(tool.translation.vector);
        Ok(Status::Running)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let Some(from) = self.from else {
            return Err(Failure::new("stopped", "no pull in progress"));
        };
        if progress(cx, ArmId::Hand)?.is_none() {
            return Ok(Status::Running);
        }
        self.from = None;
        let tool = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.state().tool;
        let pulled = (tool.translation.vector - from).norm();
        let tension = ft_force(cx)?;
        cx.set(&self.ports.pulled_mm, pulled * 1e3)?;
        cx.set(&self.ports.tension, tension)?;
        let min = self.ports.min_tension(cx)?;
        if pinch_force(cx)? < HELD || tension < min {
            return Err(Failure::new(
                "slack",
                format!(
                    "after {:.0} mm the tape pulls back with {tension:.2} N (at least {min:.2} N \
                     expected): it is no longer in the pinch or not attached",
                    pulled * 1e3
                ),
            ));
        }
        cx.log(&format!(
            "pulled {:.0} mm of tape out, {tension:.2} N",
            pulled * 1e3
        ));
        Ok(Status::Success)
    }

    fn on_halted(&mut self, cx: &mut Ctx<'_, Robot>) {
        if self.from.take().is_some() {
            hold_on_halt(cx, ArmId::Hand);
        }
    }
}

/// The PullTape manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Pulls the tape the hand pinches off its roll: `length_mm` along `direction` at \
         `speed_mm_s`; fails with `slack` when the tape does not pull back at the end.",
    )
    .failure(
        "slack",
        "the tape does not pull back at the end: nothing held, or it slipped out",
    )
    .failures([fail::SAFETY, fail::UNREACHABLE, fail::STOPPED, fail::HAL])
    .asynchronous()
    .ports(Ports::specs())
}

/// Register PullTape.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), |p| {
        Ok(PullTape {
            ports: Ports::bind(p)?,
            from: None,
        })
    })
}
