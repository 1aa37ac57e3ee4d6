//! PullTape: pull the tape the hand pinches off its roll, by a length, along a direction.
//!
//! The hand's tool moves `length_mm` along `direction` at `speed_mm_s` under position
//! control (the roll turns on its spindle and the tape unwinds). At the end the F/T sensor
//! must feel the tape pull back with at least `min_tension` N and the pinch must still
//! feel the tape; otherwise `slack` (the tape came out of the pinch, or is not attached).
//! The envelope's limit is `force_limit` for the pull. Writes the length pulled (the
//! tool's travel, mm) and the tension at the end. Failure codes: `slack`, `safety`,
//! `unreachable`, `stopped`, `hal`, `port`.

use std::sync::Arc;

use bt_core::{
    BuildError, Ctx, Failure, Input, Leaf, NodeManifest, NodeResult, Output, PortBindings,
    PortSpec, PortType, Registry, RegistryError, Status,
};
use hal::{ArmId, Pose, Vec3};

use crate::Robot;
use crate::dressing::pinch::{HELD, pinch_force};
use crate::fail::{self, check_literal, in_range, point, positive_force, read};
use crate::motion::straight::{hold_on_halt, progress, straight};
use crate::sensing::ft_force;

/// Node type name in tree files.
pub const NAME: &str = "PullTape";

struct PullTape {
    direction: Input<Arc<[f64]>>,
    length_mm: Input<f64>,
    speed_mm_s: Input<f64>,
    force_limit: Input<f64>,
    min_tension: Input<f64>,
    pulled_mm: Output<f64>,
    tension: Output<f64>,
    from: Option<Vec3>,
}

fn unit(v: &Arc<[f64]>) -> Result<Vec3, String> {
    point(v)?
        .try_normalize(1e-9)
        .ok_or_else(|| "must not be zero".to_string())
}

impl Leaf<Robot> for PullTape {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.from = None;
        let d = read(cx, &self.direction, unit)?;
        let length = read(cx, &self.length_mm, in_range(1.0, 1000.0, "mm"))? * 1e-3;
        let speed = read(cx, &self.speed_mm_s, in_range(1.0, 100.0, "mm/s"))? * 1e-3;
        let limit = read(cx, &self.force_limit, positive_force)?;
        if let Some(why) = cx.world.safety_fault() {
            return Err(Failure::new("safety", format!("motion refused: {why}")));
        }
        cx.world.set_force_limit(limit).map_err(fail::hal)?;
        let tool = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.state().tool;
        let to = Pose::from_parts((tool.translation.vector + d * length).into(), tool.rotation);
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
        cx.set(&self.pulled_mm, pulled * 1e3)?;
        cx.set(&self.tension, tension)?;
        let min = read(cx, &self.min_tension, positive_force)?;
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

fn build(p: &PortBindings<'_>) -> Result<PullTape, BuildError> {
    check_literal(p, "direction", unit)?;
    check_literal(p, "length_mm", in_range(1.0, 1000.0, "mm"))?;
    check_literal(p, "speed_mm_s", in_range(1.0, 100.0, "mm/s"))?;
    check_literal(p, "force_limit", positive_force)?;
    check_literal(p, "min_tension", positive_force)?;
    Ok(PullTape {
        direction: p.input("direction")?,
        length_mm: p.input("length_mm")?,
        speed_mm_s: p.input("speed_mm_s")?,
        force_limit: p.input("force_limit")?,
        min_tension: p.input("min_tension")?,
        pulled_mm: p.output("pulled_mm")?,
        tension: p.output("tension")?,
        from: None,
    })
}

/// The PullTape manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Pulls the tape the hand pinches off its roll: `length_mm` along `direction` at \
         `speed_mm_s`; fails with `slack` when the tape does not pull back at the end.",
    )
    .asynchronous()
    .port(
        PortSpec::input(
            "direction",
            PortType::FloatList,
            "Direction to pull along (world).",
        )
        .required(),
    )
    .port(PortSpec::input("length_mm", PortType::Float, "Length to pull out, mm.").required())
    .port(PortSpec::input("speed_mm_s", PortType::Float, "Pulling speed, mm/s.").default(20.0))
    .port(
        PortSpec::input(
            "force_limit",
            PortType::Float,
            "Force limit on the hand, N.",
        )
        .default(10.0),
    )
    .port(
        PortSpec::input(
            "min_tension",
            PortType::Float,
            "Least pull-back at the end, N.",
        )
        .default(0.2),
    )
    .port(PortSpec::output(
        "pulled_mm",
        PortType::Float,
        "How far the hand pulled, mm.",
    ))
    .port(PortSpec::output(
        "tension",
        PortType::Float,
        "The tape's pull at the end, N.",
    ))
}

/// Register PullTape.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), build)
}
