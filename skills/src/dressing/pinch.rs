//! The hand's pinch: index (DOF 4) and thumb bend (DOF 5) close on a tape's flap.

use bt_core::{Ctx, Failure};
use hal::device::{HandUnits, PINCH_DOFS};

use crate::Robot;
use crate::fail;

/// A pinch force below this reads as nothing held, hand units (0.1 N).
pub(crate) const HELD: u16 = 10;

/// Set the pinch's two DOFs to `angle` with force limit `force` (hand units), the other
/// fingers left as they are.
pub(crate) fn set_pinch(cx: &mut Ctx<'_, Robot>, angle: u16, force: u16) -> Result<(), Failure> {
    let hand = cx.world.hand().map_err(fail::hal)?;
    let mut angles: HandUnits = hand.angles();
    let mut limits: HandUnits = [1000; hal::device::HAND_DOFS];
    for i in PINCH_DOFS {
        angles[i] = angle;
        limits[i] = force;
    }
    hand.set_force_limits(limits).map_err(fail::hal)?;
    hand.set_angles(angles).map_err(fail::hal)
}

/// The smaller of the two pinching fingers' forces, hand units.
pub(crate) fn pinch_force(cx: &mut Ctx<'_, Robot>) -> Result<u16, Failure> {
    let f = cx.world.hand().map_err(fail::hal)?.forces();
    Ok(PINCH_DOFS.iter().map(|&i| f[i]).min().unwrap_or(0))
}
