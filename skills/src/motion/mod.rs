//! Skills that move an arm or the hand, and the motion every other skill builds on:
//! straight and transit moves checked for reach (`straight`, `reach`) and tool paths
//! composed near skin (`path`), a tool leaning towards its arm's base (`lean`).

pub(crate) mod lean;
pub mod move_hand;
pub mod move_to;
pub(crate) mod path;
pub(crate) mod reach;
pub mod resume_after_stop;
pub mod safe_abort;
pub(crate) mod straight;
