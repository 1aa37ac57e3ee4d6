//! What injected faults (`Scenario::faults`) do to the simulated robot, step by step.
//!
//! - `FtDropout`: the F/T sensor keeps its last sample, which grows stale (the safety
//!   envelope stops every arm once it is older than its deadline).
//! - `FtSpike`, `FtBiasDrift`: the F/T force reads more along world −z: a constant, or
//!   `rate × (t − from)`.
//! - `CameraNoTape`, `WrongSegmentation`: both cameras' tape masks are empty, or label
//!   the points `offset_mm` along world x from the tape.
//! - `GraspSlip`: the hand's n-th grasp of tape comes out of the pinch `after_s` later (the
//!   fingers stay closed on nothing).
//! - `TapeTear`: the old dressing tears across where its front is once the front has come
//!   `at_mm` from the lifted end: the flap comes away loose, the rest stays stuck.
//! - `ArmFault`, `ArmCommLoss`: the arm stops where it is and refuses every command from
//!   then on (a reflex; a lost link, whose controller stops the arm the same way); its
//!   health reports the fault. A link that comes back (`until_s`) ends it: the arm reports
//!   healthy and takes commands again, still holding where it stopped.
//! - `IkInfeasible`: the arm's kinematics pins every joint where it is, so no target has
//!   a solution (skills check reach before moving, and refuse).
//! - `ScanHoles`, `ScanNan`: scans lack the triangles round the wound, or fail with NaN
//!   vertices.
//! - `PinchOverload`: thumb and index, while closed, press `force_n` more than their
//!   targets and their sensors read it (the hand's force reading is F = target + force_n).
//!
//! Window faults act from their start to their end; event faults when the event happens.
//! Every fault's first effect is logged ([`FaultEvent`]), so an evaluation can tell a
//! fault that struck from one the run never reached.

use crate::scenario::{Fault, FaultArm};

/// What the window faults do at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Effects {
    /// The F/T sensor delivers nothing.
    pub(crate) dropout: bool,
    /// Extra F/T force along world −z, N.
    pub(crate) push: f64,
    /// The segmentation sees no tape.
    pub(crate) no_tape: bool,
    /// The segmentation's shift along world x, m.
    pub(crate) mask_shift: f64,
    /// The arms' kinematics is pinned (hand, gripper).
    pub(crate) ik_locked: [bool; 2],
    /// The arms that are down from now on, and why (hand, gripper).
    pub(crate) down: [Option<&'static str>; 2],
    /// Scans lack the triangles within this radius of the wound, m.
    pub(crate) scan_hole: Option<f64>,
    /// Scans fail with NaN vertices.
    pub(crate) scan_nan: bool,
    /// Extra pinch force of the closed thumb and index, N.
    pub(crate) pinch_extra: f64,
}

/// A fault's first effect.
#[derive(Clone, Debug, PartialEq)]
pub struct FaultEvent {
    /// Simulated time, s.
    pub time: f64,
    /// Its index in the scenario's `faults`.
    pub fault: usize,
    /// Its name.
    pub name: &'static str,
}

fn arm(a: FaultArm) -> usize {
    match a {
        FaultArm::Hand => 0,
        FaultArm::Gripper => 1,
    }
}

/// The effects of the window faults at time `t` (s), and which of them act.
pub(crate) fn effects(faults: &[Fault], t: f64) -> (Effects, Vec<usize>) {
    let mut e = Effects::default();
    let mut acting = Vec::new();
    for (i, f) in faults.iter().enumerate() {
        let Some((from, until)) = f.window() else {
            continue;
        };
        if !(from..until).contains(&t) {
            continue;
        }
        acting.push(i);
        match *f {
            Fault::FtDropout { .. } => e.dropout = true,
            Fault::FtSpike { force_n, .. } => e.push += force_n,
            Fault::FtBiasDrift { rate_n_per_s, .. } => e.push += rate_n_per_s * (t - from),
            Fault::CameraNoTape { .. } => e.no_tape = true,
            Fault::WrongSegmentation { offset_mm, .. } => e.mask_shift += offset_mm * 1e-3,
            Fault::IkInfeasible { arm: a, .. } => e.ik_locked[arm(a)] = true,
            Fault::ArmFault { arm: a, .. } => {
                e.down[arm(a)] = Some("arm fault (injected): the arm stopped and refuses commands")
            }
            Fault::ArmCommLoss { arm: a, .. } => {
                e.down[arm(a)] = Some("communication lost (injected): no command reaches the arm")
            }
            Fault::ScanHoles { radius_mm, .. } => {
                e.scan_hole = Some(e.scan_hole.unwrap_or(0.0).max(radius_mm * 1e-3))
            }
            Fault::ScanNan { .. } => e.scan_nan = true,
            Fault::PinchOverload { force_n, .. } => e.pinch_extra += force_n,
            Fault::GraspSlip { .. } | Fault::TapeTear { .. } => {}
        }
    }
    (e, acting)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_act_from_their_start_to_their_end_and_drift_grows() {
        let faults = [
            Fault::FtBiasDrift {
                from_s: 1.0,
                rate_n_per_s: 2.0,
            },
            Fault::FtSpike {
                from_s: 2.0,
                until_s: 2.5,
                force_n: 10.0,
            },
            Fault::ArmFault {
                arm: FaultArm::Gripper,
                at_s: 3.0,
            },
            Fault::TapeTear { at_mm: 20.0 },
        ];
        let (e, acting) = effects(&faults, 0.5);
        assert_eq!((e, acting.len()), (Effects::default(), 0));
        let (e, acting) = effects(&faults, 2.0);
        assert!((e.push - 12.0).abs() < 1e-12, "{}", e.push);
        assert_eq!(acting, [0, 1]);
        let (e, _) = effects(&faults, 2.5);
        assert!((e.push - 3.0).abs() < 1e-12, "the spike is over");
        let (e, acting) = effects(&faults, 100.0);
        assert!(e.down[1].is_some() && e.down[0].is_none());
        assert_eq!(acting, [0, 2], "events are not windows");
    }
}
