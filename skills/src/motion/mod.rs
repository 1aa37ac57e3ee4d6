//! Skills that move an arm or the hand.

pub mod move_hand;
pub mod move_to;
pub(crate) mod reach;
pub mod safe_abort;
pub(crate) mod straight;
