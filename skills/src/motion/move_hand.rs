//! MoveHand: move the dexterous hand's fingers to target angles (open it, close a pinch)
//! and wait until they are there.

use std::sync::Arc;
use std::time::Duration;

use bt_core::{Ctx, Failure, Leaf, NodeManifest, NodeResult, Registry, RegistryError, Status};
use hal::device::{HAND_DOFS, HandUnits};

use crate::Robot;
use crate::fail;

/// Node type name in tree files.
pub const NAME: &str = "MoveHand";

fn units(v: &Arc<[f64]>) -> Result<HandUnits, String> {
    if v.len() != HAND_DOFS {
        return Err(format!(
            "needs {HAND_DOFS} values (little, ring, middle, index, thumb bend, thumb rotation), got {}",
            v.len()
        ));
    }
    let mut out = [0u16; HAND_DOFS];
    for (o, x) in out.iter_mut().zip(v.iter()) {
        if !(x.is_finite() && (0.0..=1000.0).contains(x)) {
            return Err(format!("values are hand units 0–1000, got {x}"));
        }
        *o = x.round() as u16;
    }
    Ok(out)
}

/// The hand open: every finger at 1000.
const OPEN: [f64; HAND_DOFS] = [1000.0; HAND_DOFS];

bt_core::leaf_ports! {
    /// MoveHand's ports.
    struct Ports {
        /// Target angles, 6 values 0–1000.
        angles: in Arc<[f64]> = OPEN, unit("hand units"), check(units -> HandUnits);
        /// Force limits, 6 values 0–1000 (unset: keep).
        force_limits: in Arc<[f64]>, optional, unit("hand units"), check(units -> HandUnits);
        /// Accepted distance from the targets.
        tolerance: in i64 = 20, unit("hand units"), range(0..=200);
        /// Longest the move may take.
        timeout: in Duration = Duration::from_secs(2);
    }
}

struct MoveHand {
    ports: Ports,
    /// Targets, tolerance and deadline of the move in progress.
    active: Option<(HandUnits, u16, Duration)>,
}

impl Leaf<Robot> for MoveHand {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let angles = self.ports.angles(cx)?;
        let forces = self.ports.force_limits(cx)?;
        // In 0–200: the declaration's range.
        let tol = self.ports.tolerance(cx)? as u16;
        let timeout = self.ports.timeout(cx)?;
        let hand = cx.world.hand().map_err(fail::hal)?;
        if let Some(f) = forces {
            hand.set_force_limits(f).map_err(fail::hal)?;
        }
        hand.set_angles(angles).map_err(fail::hal)?;
        self.active = Some((angles, tol, cx.now() + timeout));
        self.on_running(cx)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let Some((target, tol, deadline)) = self.active else {
            return Err(Failure::new("timeout", "no hand move in progress"));
        };
        let now = cx.now();
        let hand = cx.world.hand().map_err(fail::hal)?;
        if let hal::Health::Fault(why) = hand.health() {
            self.active = None;
            return Err(Failure::new("sensor", format!("hand fault: {why}")));
        }
        let at = hand.angles();
        let off = at
            .iter()
            .zip(target)
            .map(|(a, t)| a.abs_diff(t))
            .max()
            .unwrap_or(0);
        if off <= tol {
            self.active = None;
            return Ok(Status::Success);
        }
        if now >= deadline {
            self.active = None;
            return Err(Failure::new(
                "timeout",
                format!("the fingers are at {at:?}, {off} units from {target:?}"),
            ));
        }
        Ok(Status::Running)
    }

    fn on_halted(&mut self, _cx: &mut Ctx<'_, Robot>) {
        // The hand keeps its last targets: opening or closing halfway is harmless, and a
        // pinch must not let go because a sibling branch was halted.
        self.active = None;
    }
}

/// The MoveHand manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Sets the hand's six finger angles (RH56 units: 1000 open, 0 closed; order little, \
         ring, middle, index, thumb bend, thumb rotation), optionally its force limits, and \
         succeeds when every finger is within `tolerance` of its target; fails with \
         `timeout` when they are not there after `timeout` (blocked, or stopped by a force \
         limit), `sensor` on a hand fault. A halt leaves the targets as they are.",
    )
    .failure("timeout", "the fingers are not within `tolerance` of their targets after `timeout` (blocked, or held by a force limit)")
    .failure("sensor", "the hand reports a fault")
    .failures([fail::HAL])
    .asynchronous()
    .ports(Ports::specs())
}

/// Register MoveHand.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), |p| {
        Ok(MoveHand {
            ports: Ports::bind(p)?,
            active: None,
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_are_six_hand_units() {
        assert_eq!(
            units(&Arc::from([0.0, 1000.0, 500.4, 1.0, 2.0, 3.0].as_slice())),
            Ok([0, 1000, 500, 1, 2, 3])
        );
        assert!(
            units(&Arc::from([0.0; 5].as_slice()))
                .unwrap_err()
                .contains("needs 6")
        );
        assert!(
            units(&Arc::from([0.0, 0.0, 0.0, 0.0, 0.0, 1200.0].as_slice()))
                .unwrap_err()
                .contains("0–1000")
        );
    }
}
