//! The dressing itself: grasp the lifted flap, peel the old tape and the gauze under it
//! off the skin, and put a fresh gauze pad on the wound.

pub mod grasp_tape;
pub mod peel_dressing;
pub mod place_gauze;

pub(crate) mod pinch;
