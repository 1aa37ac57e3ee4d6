//! Removing the old dressing once its tape's end is lifted: grasp the flap, peel the tape
//! and the gauze under it off the skin.

pub mod grasp_tape;
pub mod peel_dressing;

mod pinch;
