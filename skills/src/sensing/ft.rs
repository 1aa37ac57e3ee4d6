//! The wrist force/torque sensor's reading as skills use it: now, or averaged.

use bt_core::{Ctx, Failure};
use hal::Vec3;

use crate::Robot;
use crate::fail;

/// The magnitude of the force the F/T sensor reads (bias removed), N.
pub(crate) fn ft_force(cx: &mut Ctx<'_, Robot>) -> Result<f64, Failure> {
    let ft = cx.world.force_torque().map_err(fail::hal)?;
    Ok(ft.wrench().value.force.norm())
}

/// The force the F/T sensor reads (bias removed), world frame (through the sensor's
/// pose, as the arm's kinematics give it), N.
pub(crate) fn ft_world(cx: &mut Ctx<'_, Robot>) -> Result<Vec3, Failure> {
    let ft = cx.world.force_torque().map_err(fail::hal)?;
    Ok(ft.pose().rotation * ft.wrench().value.force)
}

/// Weight of each new sample in [`Averaged`]: a 20-sample (20 ms at 1 kHz) time constant.
const ALPHA: f64 = 1.0 / 20.0;

/// An exponential average of a force over ≈ 20 ms. A single reading carries the sensor's
/// noise on all three axes (0.05 N each on the rig's F/T: a peak over a second of readings
/// reaches 0.2 N by chance); the average divides it by ≈ 6 while a pull that rises over
/// tens of milliseconds passes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Averaged(Option<Vec3>);

impl Averaged {
    /// Add a sample; returns the average's magnitude, N.
    pub(crate) fn push(&mut self, f: Vec3) -> f64 {
        let v = match self.0 {
            Some(v) => v + (f - v) * ALPHA,
            None => f,
        };
        self.0 = Some(v);
        v.norm()
    }

    /// The average, N (zero before any sample).
    pub(crate) fn vector(&self) -> Vec3 {
        self.0.unwrap_or_else(Vec3::zeros)
    }
}
