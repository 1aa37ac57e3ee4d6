//! The failure every skill gives when a device call fails, and the failure codes several
//! skills share, declared once.

use bt_core::{Failure, FailureSpec};
use hal::HalError;

/// A device call that failed, as a node failure (`hal`, with the HAL's text).
pub(crate) fn hal(e: HalError) -> Failure {
    Failure::new("hal", e.to_string())
}

/// `hal`: [`hal`]'s code.
pub(crate) const HAL: FailureSpec =
    FailureSpec::new("hal", "a device call failed (the text is the HAL's error)");
/// `safety`: the envelope stopped a motion, or refuses one.
pub(crate) const SAFETY: FailureSpec = FailureSpec::new(
    "safety",
    "the safety envelope stopped the motion, or refuses motion while a fault is active",
);
/// `stopped`: a motion ended by something other than the skill.
pub(crate) const STOPPED: FailureSpec = FailureSpec::new(
    "stopped",
    "the motion was stopped or replaced by another command",
);
/// `unreachable`: no joint motion follows the path.
pub(crate) const UNREACHABLE: FailureSpec = FailureSpec::new(
    "unreachable",
    "an arm cannot reach or follow the path (names the arm and the waypoint)",
);
/// `trajectory`: the path itself could not be made.
pub(crate) const TRAJECTORY: FailureSpec =
    FailureSpec::new("trajectory", "the path could not be built or timed");
