//! CutTape: cut the tape on the dispenser's blade.
//!
//! The tape must lie across the blade (the pull and the gripper's grip put it there).
//! Fails with `no_tape` when none does; writes where the blade is.

use std::sync::Arc;

use bt_core::{Ctx, Failure, Leaf, NodeManifest, NodeResult, Registry, RegistryError, Status};

use crate::Robot;
use crate::fail;

/// Node type name in tree files.
pub const NAME: &str = "CutTape";

bt_core::leaf_ports! {
    /// CutTape: its ports are all it holds.
    struct CutTape {
        /// Where the blade is [x, y, z].
        blade: out Arc<[f64]>, unit("m");
    }
}

impl Leaf<Robot> for CutTape {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let cutter = cx.world.cutter().map_err(fail::hal)?;
        let b = cutter.blade();
        let cut = cutter.cut().map_err(fail::hal)?;
        cx.set(&self.blade, Arc::from([b.x, b.y, b.z].as_slice()))?;
        if !cut {
            return Err(Failure::new("no_tape", "no tape lies across the blade"));
        }
        cx.log("tape cut");
        Ok(Status::Success)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.on_start(cx)
    }
}

/// The CutTape manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Cuts the tape on the dispenser's blade; fails with `no_tape` when no tape lies \
         across it.",
    )
    .failure("no_tape", "no tape lies across the blade")
    .failures([fail::HAL])
    .ports(CutTape::specs())
}

/// Register CutTape.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), CutTape::bind)
}
