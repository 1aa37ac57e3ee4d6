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

use std::sync::Arc;

use bt_core::{Ctx, Failure, Leaf, NodeManifest, NodeResult, Registry, RegistryError, Status};
use hal::Vec3;

use crate::Robot;
use crate::checks::point;
use crate::fail;

/// Node type name in tree files.
pub const NAME: &str = "AimAtBlade";

bt_core::leaf_ports! {
    /// AimAtBlade: its ports are all it holds.
    struct AimAtBlade {
        /// The point to aim from [x, y, z].
        from: in Arc<[f64]>, required, unit("m"), check(point -> Vec3);
        /// The surface normal at the tape's end.
        normal: in Arc<[f64]>, required, check(point -> Vec3);
        /// The direction from the tape's end into the tape.
        inward: in Arc<[f64]>, required, check(point -> Vec3);
        /// Unit direction from `from` through the blade.
        direction: out Arc<[f64]>;
    }
}

impl Leaf<Robot> for AimAtBlade {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let from = self.from(cx)?;
        let normal = self.normal(cx)?;
        let inward = self.inward(cx)?;
        let across = inward
            .cross(&normal)
            .try_normalize(1e-9)
            .ok_or_else(|| Failure::port("normal", "runs along `inward`"))?;
        let blade = cx.world.cutter().map_err(fail::hal)?.blade();
        let to = blade - from;
        let d = (to - across * to.dot(&across))
            .try_normalize(1e-4)
            .ok_or_else(|| Failure::port("from", "is at the blade: no direction through it"))?;
        cx.set(&self.direction, Arc::from([d.x, d.y, d.z].as_slice()))?;
        Ok(Status::Success)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.on_start(cx)
    }
}

/// The AimAtBlade manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Writes the unit direction from `from` (the tape's end on the roll) through the \
         dispenser's blade, in the plane of the tape's `normal` and `inward`: the line \
         along which pulled tape lies across the blade.",
    )
    .failure(
        "port",
        "the point is at the blade, or `normal` runs along `inward`",
    )
    .failures([fail::HAL])
    .ports(AimAtBlade::specs())
}

/// Register AimAtBlade.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), AimAtBlade::bind)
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
