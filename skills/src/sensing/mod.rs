//! Skills that read sensors: conditions on force, and where the wound is.

pub mod force_below;
pub mod scan_wound;

use bt_core::{Ctx, Failure};

/// The magnitude of the force the F/T sensor reads (bias removed), N.
pub(crate) fn ft_force(cx: &mut Ctx<'_, crate::Robot>) -> Result<f64, Failure> {
    let ft = cx.world.force_torque().map_err(crate::fail::hal)?;
    Ok(ft.wrench().value.force.norm())
}
