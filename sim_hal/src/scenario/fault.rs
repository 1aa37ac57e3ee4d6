//! The faults a scenario can inject, and which values of theirs can happen.

use serde::{Deserialize, Serialize};

/// Which arm a fault hits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FaultArm {
    /// The arm carrying the hand, fingertip and F/T sensor.
    Hand,
    /// The arm carrying the gripper.
    Gripper,
}

/// A fault injected into the simulated robot (`crate::faults` says what each does): over a
/// window of simulated time (`from_s` to `until_s`), from an instant on (`at_s`, `from_s`
/// alone), or on an event of the world (the n-th grasp, the peel front reaching a length).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Fault {
    /// The F/T sensor stops delivering data (its last sample grows stale).
    FtDropout {
        /// Start, s.
        from_s: f64,
        /// End, s.
        until_s: f64,
    },
    /// The F/T sensor reads an extra force along world −z (a spike or a push), N.
    FtSpike {
        /// Start, s.
        from_s: f64,
        /// End, s.
        until_s: f64,
        /// Added force, N.
        force_n: f64,
    },
    /// The F/T sensor's zero drifts: from `from_s` its force reads `rate_n_per_s` more
    /// along world −z every second (a strain gauge warming up).
    FtBiasDrift {
        /// Start, s.
        from_s: f64,
        /// Drift, N/s.
        rate_n_per_s: f64,
    },
    /// Both cameras' segmentation finds no tape (glare on the tape, a covered lens).
    CameraNoTape {
        /// Start, s.
        from_s: f64,
        /// End, s.
        until_s: f64,
    },
    /// The segmentation labels as tape what lies `offset_mm` from the tape along world x
    /// (a mis-registered camera or model).
    WrongSegmentation {
        /// Start, s.
        from_s: f64,
        /// End, s.
        until_s: f64,
        /// Shift of the labels, mm.
        offset_mm: f64,
    },
    /// The hand's `grasp`-th grasp of tape (1 the first, of the dressing's flap or the
    /// roll's tape) slips out `after_s` after the fingers closed on it.
    GraspSlip {
        /// Which grasp, from 1.
        grasp: u32,
        /// Delay after the grasp, s.
        #[serde(default = "half_second")]
        after_s: f64,
    },
    /// The old dressing's tape tears across when its peel front reaches `at_mm` from the
    /// end it is peeled from: the flap comes away in the hand, the rest stays stuck.
    TapeTear {
        /// Where it tears, mm from the lifted end.
        at_mm: f64,
    },
    /// An arm faults at `at_s` (a joint reflex, a brake): it stops where it is, reports the
    /// fault, and refuses every command from then on.
    ArmFault {
        /// Which arm.
        arm: FaultArm,
        /// When, s.
        at_s: f64,
    },
    /// An arm's link drops at `at_s`: it stops where it is (the controller's reflex on a
    /// lost connection) and no command reaches it until the link is back at `until_s`
    /// (never, without it). Back, the arm reports healthy and holds until commanded.
    ArmCommLoss {
        /// Which arm.
        arm: FaultArm,
        /// When, s.
        at_s: f64,
        /// When the link is back, s (absent: for good).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        until_s: Option<f64>,
    },
    /// An arm's kinematics finds no joint solution for any target, its current pose
    /// included (a joint locked at its limit), from `from_s` to `until_s`.
    IkInfeasible {
        /// Which arm.
        arm: FaultArm,
        /// Start, s.
        from_s: f64,
        /// End, s.
        until_s: f64,
    },
    /// Scans lack every triangle within `radius_mm` of the wound (occlusion, a glossy
    /// dressing the structured light cannot see).
    ScanHoles {
        /// Start, s.
        from_s: f64,
        /// End, s.
        until_s: f64,
        /// Radius of the hole round the wound, mm.
        radius_mm: f64,
    },
    /// Scans come back with NaN vertices (a failed reconstruction).
    ScanNan {
        /// Start, s.
        from_s: f64,
        /// End, s.
        until_s: f64,
    },
    /// While thumb and index are closed they press `force_n` harder than their force
    /// targets (a fold of skin caught under the flap, a finger jammed), N, and their
    /// sensors read it.
    PinchOverload {
        /// Start, s.
        from_s: f64,
        /// End, s.
        until_s: f64,
        /// Added pinch force, N.
        force_n: f64,
    },
}

fn half_second() -> f64 {
    0.5
}

impl Fault {
    /// Its name as written in scenario files.
    pub fn name(&self) -> &'static str {
        match self {
            Fault::FtDropout { .. } => "FtDropout",
            Fault::FtSpike { .. } => "FtSpike",
            Fault::FtBiasDrift { .. } => "FtBiasDrift",
            Fault::CameraNoTape { .. } => "CameraNoTape",
            Fault::WrongSegmentation { .. } => "WrongSegmentation",
            Fault::GraspSlip { .. } => "GraspSlip",
            Fault::TapeTear { .. } => "TapeTear",
            Fault::ArmFault { .. } => "ArmFault",
            Fault::ArmCommLoss { .. } => "ArmCommLoss",
            Fault::IkInfeasible { .. } => "IkInfeasible",
            Fault::ScanHoles { .. } => "ScanHoles",
            Fault::ScanNan { .. } => "ScanNan",
            Fault::PinchOverload { .. } => "PinchOverload",
        }
    }

    /// Its time window (start, end; end infinite for faults that last), if it has one.
    pub fn window(&self) -> Option<(f64, f64)> {
        match *self {
            Fault::FtDropout { from_s, until_s }
            | Fault::FtSpike {
                from_s, until_s, ..
            }
            | Fault::CameraNoTape { from_s, until_s }
            | Fault::WrongSegmentation {
                from_s, until_s, ..
            }
            | Fault::IkInfeasible {
                from_s, until_s, ..
            }
            | Fault::ScanHoles {
                from_s, until_s, ..
            }
            | Fault::ScanNan { from_s, until_s }
            | Fault::PinchOverload {
                from_s, until_s, ..
            } => Some((from_s, until_s)),
            Fault::FtBiasDrift { from_s, .. } => Some((from_s, f64::INFINITY)),
            Fault::ArmFault { at_s, .. } => Some((at_s, f64::INFINITY)),
            Fault::ArmCommLoss { at_s, until_s, .. } => {
                Some((at_s, until_s.unwrap_or(f64::INFINITY)))
            }
            Fault::GraspSlip { .. } | Fault::TapeTear { .. } => None,
        }
    }

    /// Values that parse but cannot happen.
    pub(super) fn check(&self) -> Result<(), String> {
        if let Some((a, b)) = self.window()
            && !(a.is_finite() && 0.0 <= a && a < b && !b.is_nan())
        {
            return Err(format!("fault {self:?}: needs 0 ≤ start < end"));
        }
        let finite = |name: &str, v: f64, lo: f64, hi: f64| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(format!(
                    "fault {}: {name} must be {lo}–{hi}, found {v}",
                    self.name()
                ))
            }
        };
        match *self {
            Fault::FtSpike { force_n, .. } => finite("force_n", force_n, -1000.0, 1000.0),
            Fault::FtBiasDrift { rate_n_per_s, .. } => {
                finite("rate_n_per_s", rate_n_per_s, -100.0, 100.0)
            }
            Fault::WrongSegmentation { offset_mm, .. } => {
                finite("offset_mm", offset_mm, -500.0, 500.0)
            }
            Fault::GraspSlip { grasp, after_s } => {
                if grasp == 0 {
                    return Err("fault GraspSlip: grasp counts from 1".into());
                }
                finite("after_s", after_s, 0.0, 600.0)
            }
            Fault::TapeTear { at_mm } => finite("at_mm", at_mm, 0.0, 1000.0),
            Fault::PinchOverload { force_n, .. } => finite("force_n", force_n, 0.0, 10.0),
            Fault::ScanHoles { radius_mm, .. } => finite("radius_mm", radius_mm, 0.0, 1000.0),
            _ => Ok(()),
        }
    }
}
