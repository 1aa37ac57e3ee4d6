//! What a scratch policy sees at one step.

use hal::{Mask, Vec3};

/// One step's observation, in the tip frame of the attempt's start (x along the tape into
/// it, z into the surface).
#[derive(Clone, Debug, PartialEq)]
pub struct Observation {
    /// Time since the attempt began, s.
    pub t: f64,
    /// Force of the fingertip on the surface, N (pressing is +z).
    pub force: Vec3,
    /// Fingertip displacement since the attempt began, m.
    pub tip: Vec3,
    /// The wrist camera's tape mask.
    pub tape: Mask,
    /// The wrist camera's fingertip mask.
    pub fingertip: Mask,
}

impl Observation {
    /// The pressing (normal) force, N.
    pub fn pressing(&self) -> f64 {
        self.force.z
    }

    /// The force along the surface, N.
    pub fn tangential(&self) -> f64 {
        self.force.xy().norm()
    }
}
