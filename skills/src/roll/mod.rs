//! Preparing fresh tape from a roll: pull the lifted end out, hand the span to the gripper,
//! cut it on the dispenser's blade. Lifting the end is ScratchTapeEdge's and grasping it
//! GraspTape's; measuring the cut strip is MeasureTape's.

pub mod aim_at_blade;
pub mod cut_tape;
pub mod grip_span;
pub mod pull_tape;
