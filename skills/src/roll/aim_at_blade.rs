//! AimAtBlade: the direction from a point on the roll (the tape's end) through the
//! dispenser's blade, the line to pull the tape along so that it lies across the blade.
//!
//! A tape pulled off a free-turning roll leaves it almost radially (`sim_hal`'s
//! `tape/feed.rs`: ≈ 87°, as in ASTM D3811), and the blade stands on the radial line of
//! the roll's end. Pulling along the end's measured surface normal instead puts the tape
//! past the blade by the normal's error times the blade's distance: 3° at 30 mm is 1.6 mm
//! of a 3 mm reach, and `redress eval stress` found the cut missing in one trial in ten
//! with the dispenser ±1 mm from its drawn place. The blade's position is the cutter's
//! own (calibrated on a real station). The direction is kept in the plane of the tape's
//! normal and its inward direction: a blade is an edge across the tape's whole width, so
//! where along it the end lies is no reason to pull sideways (and a sideways pull turns
//! the gripper that later takes the span about its axis, towards its wrist's limit).
//! Failure codes: `port` (the point is at the blade, or the normal runs along inward),
//! `hal`.

use std::sync::Arc;

use bt_core::{
    BuildError, Ctx, Input, Leaf, NodeManifest, NodeResult, Output, PortBindings, PortSpec,
    PortType, Registry, RegistryError, Status,
};

use crate::Robot;
use crate::fail::{self, check_literal, point, read};

/// Node type name in tree files.
pub const NAME: &str = "AimAtBlade";

struct AimAtBlade {
    from: Input<Arc<[f64]>>,
    normal: Input<Arc<[f64]>>,
    inward: Input<Arc<[f64]>>,
    direction: Output<Arc<[f64]>>,
}

impl Leaf<Robot> for AimAtBlade {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let from = read(cx, &self.from, point)?;
        let normal = read(cx, &self.normal, point)?;
        let inward = read(cx, &self.inward, point)?;
        let across = inward
            .cross(&normal)
            .try_normalize(1e-9)
            .ok_or_else(|| fail::port("normal", "runs along `inward`"))?;
        let blade = cx.world.cutter().map_err(fail::hal)?.blade();
        let to = blade - from;
        let d = (to - across * to.dot(&across))
            .try_normalize(1e-4)
            .ok_or_else(|| fail::port("from", "is at the blade: no direction through it"))?;
        cx.set(&self.direction, Arc::from([d.x, d.y, d.z].as_slice()))?;
        Ok(Status::Success)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.on_start(cx)
    }
}

fn build(p: &PortBindings<'_>) -> Result<AimAtBlade, BuildError> {
    for name in ["from", "normal", "inward"] {
        check_literal(p, name, point)?;
    }
    Ok(AimAtBlade {
        from: p.input("from")?,
        normal: p.input("normal")?,
        inward: p.input("inward")?,
        direction: p.output("direction")?,
    })
}

/// The AimAtBlade manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Writes the unit direction from `from` (the tape's end on the roll) through the \
         dispenser's blade, in the plane of the tape's `normal` and `inward`: the line \
         along which pulled tape lies across the blade.",
    )
    .port(
        PortSpec::input(
            "from",
            PortType::FloatList,
            "The point to aim from [x, y, z], m.",
        )
        .required(),
    )
    .port(
        PortSpec::input(
            "normal",
            PortType::FloatList,
            "The surface normal at the tape's end.",
        )
        .required(),
    )
    .port(
        PortSpec::input(
            "inward",
            PortType::FloatList,
            "The direction from the tape's end into the tape.",
        )
        .required(),
    )
    .port(PortSpec::output(
        "direction",
        PortType::FloatList,
        "Unit direction from `from` through the blade.",
    ))
}

/// Register AimAtBlade.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), build)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_manifest_names_its_ports() {
        let m = manifest();
        assert_eq!(m.name, NAME);
        let names: Vec<_> = m.ports.iter().map(|p| p.name).collect();
        assert_eq!(names, ["from", "normal", "inward", "direction"]);
    }
}
