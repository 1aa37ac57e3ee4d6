//! The fault cases of `redress eval faults`: each one injected fault, timed or triggered
//! so that it strikes in every procedure (the procedures share their first minute: the
//! old dressing's removal, then the pad and the tape).

use sim_hal::{Fault, FaultArm};

/// One fault to inject.
#[derive(Clone, Copy, Debug)]
pub struct FaultCase {
    /// Short name (row of the table).
    pub id: &'static str,
    /// What it is, in words.
    pub what: &'static str,
    /// The fault.
    pub fault: Fault,
}

/// The fault cases, in table order.
pub fn cases() -> Vec<FaultCase> {
    let always = 10_000.0;
    let c = |id, what, fault| FaultCase { id, what, fault };
    vec![
        c(
            "ft_spike",
            "F/T reads +30 N for 20 ms while the nail scratches (15 s)",
            Fault::FtSpike {
                from_s: 15.0,
                until_s: 15.02,
                force_n: 30.0,
            },
        ),
        c(
            "ft_dropout",
            "F/T delivers nothing for 200 ms during the peel (40 s)",
            Fault::FtDropout {
                from_s: 40.0,
                until_s: 40.2,
            },
        ),
        c(
            "ft_bias_drift",
            "F/T zero drifts 0.5 N/s from 30 s",
            Fault::FtBiasDrift {
                from_s: 30.0,
                rate_n_per_s: 0.5,
            },
        ),
        c(
            "camera_no_tape",
            "segmentation sees no tape, for good",
            Fault::CameraNoTape {
                from_s: 0.0,
                until_s: always,
            },
        ),
        c(
            "wrong_segmentation",
            "segmentation labels 20 mm beside the tape",
            Fault::WrongSegmentation {
                from_s: 0.0,
                until_s: always,
                offset_mm: 20.0,
            },
        ),
        c(
            "grasp_slip",
            "the first grasp of the dressing's flap slips out 0.5 s after",
            Fault::GraspSlip {
                grasp: 1,
                after_s: 0.5,
            },
        ),
        c(
            "tape_tear",
            "the old dressing tears across 60 mm into the peel",
            Fault::TapeTear { at_mm: 60.0 },
        ),
        c(
            "arm_fault",
            "the gripper arm faults at 70 s (around the pad's placement)",
            Fault::ArmFault {
                arm: FaultArm::Gripper,
                at_s: 70.0,
            },
        ),
        c(
            "comm_loss",
            "the hand arm's link drops at 100 s (taking tape), for good",
            Fault::ArmCommLoss {
                arm: FaultArm::Hand,
                at_s: 100.0,
                until_s: None,
            },
        ),
        c(
            "comm_blip",
            "the hand arm's link drops for 100 ms during the peel (40 s)",
            Fault::ArmCommLoss {
                arm: FaultArm::Hand,
                at_s: 40.0,
                until_s: Some(40.1),
            },
        ),
        c(
            "ik_infeasible",
            "no joint solution for the hand arm, for good",
            Fault::IkInfeasible {
                arm: FaultArm::Hand,
                from_s: 0.0,
                until_s: always,
            },
        ),
        c(
            "scan_holes",
            "scans lack 40 mm round the wound",
            Fault::ScanHoles {
                from_s: 0.0,
                until_s: always,
                radius_mm: 40.0,
            },
        ),
        c(
            "scan_nan",
            "scans come back with NaN vertices",
            Fault::ScanNan {
                from_s: 0.0,
                until_s: always,
            },
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_case_is_a_valid_fault_with_its_own_name() {
        let all = cases();
        let mut ids: Vec<_> = all.iter().map(|c| c.id).collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), all.len());
        let mut s = sim_hal::Scenario::new(sim_hal::Site::LowerLeg, 0);
        s.faults = all.iter().map(|c| c.fault).collect();
        s.validate("cases").expect("the cases are valid faults");
    }
}
