//! Injected faults at the devices: what each does to the sensors, cameras, scanner and arms.

use hal::{ArmCommand, ArmId, CameraId, Hal, Health};
use sim_hal::{Fault, FaultArm, Scenario, Sim, Site};

fn with(faults: Vec<Fault>, tapes: bool) -> Sim {
    let mut s = Scenario::new(Site::LowerLeg, 0);
    s.faults = faults;
    if tapes {
        s.tapes = vec![sim_hal::TapeStrip {
            along_mm: 0.0,
            across_mm: 0.0,
            length_mm: 120.0,
            width_mm: 25.0,
            angle_deg: 0.0,
        }];
    }
    Sim::new(s).expect("builds")
}

fn step_to(sim: &mut Sim, seconds: f64) {
    while sim.clock().now().as_secs_f64() < seconds - 1e-9 {
        sim.control_step().unwrap();
    }
}

#[test]
fn a_bias_drift_grows_the_reading_at_its_rate_and_is_logged_when_it_starts() {
    let mut sim = with(
        vec![Fault::FtBiasDrift {
            from_s: 0.5,
            rate_n_per_s: 2.0,
        }],
        false,
    );
    step_to(&mut sim, 0.4);
    let before = sim.force_torque().unwrap().wrench().value.force.norm();
    assert!(sim.truth().fault_log().is_empty());
    step_to(&mut sim, 1.5);
    let after = sim.force_torque().unwrap().wrench().value.force.norm();
    assert!(
        (after - before - 2.0).abs() < 0.3,
        "{before} → {after}: 2 N more after 1 s"
    );
    assert_eq!(sim.truth().fault_log()[0].name, "FtBiasDrift");
    assert!((sim.truth().fault_log()[0].time - 0.5).abs() < 2e-3);
}

#[test]
fn a_blind_or_misled_segmentation_changes_the_tape_mask() {
    let count = |sim: &mut Sim| {
        let f = sim.camera(CameraId::Scene).unwrap().frame(80).unwrap();
        f.tape.count()
    };
    let mut ok = with(vec![], true);
    let seen = count(&mut ok);
    assert!(seen > 10, "the strip is seen: {seen} px");
    let mut blind = with(
        vec![Fault::CameraNoTape {
            from_s: 0.0,
            until_s: 1.0,
        }],
        true,
    );
    assert_eq!(count(&mut blind), 0);
    step_to(&mut blind, 1.01);
    assert_eq!(count(&mut blind), seen, "it sees again after the window");
    let mut shifted = with(
        vec![Fault::WrongSegmentation {
            from_s: 0.0,
            until_s: 1.0,
            offset_mm: 100.0,
        }],
        true,
    );
    // The labels move along x: their mean column moves by ≈ 100 mm at the camera's scale.
    let centre = |sim: &mut Sim| {
        let m = sim.camera(CameraId::Scene).unwrap().frame(80).unwrap().tape;
        let w = m.width as usize;
        let on: Vec<usize> = (0..m.data.len())
            .filter(|&i| m.data[i])
            .map(|i| i % w)
            .collect();
        on.iter().sum::<usize>() as f64 / on.len().max(1) as f64
    };
    let (a, b) = (centre(&mut ok), centre(&mut shifted));
    assert!(
        (a - b).abs() > 3.0,
        "labels at column {a:.1}, shifted to {b:.1}"
    );
}

#[test]
fn a_faulted_arm_stops_refuses_commands_and_says_so() {
    for (fault, arm) in [
        (
            Fault::ArmFault {
                arm: FaultArm::Gripper,
                at_s: 0.1,
            },
            ArmId::Gripper,
        ),
        (
            Fault::ArmCommLoss {
                arm: FaultArm::Hand,
                at_s: 0.1,
                until_s: None,
            },
            ArmId::Hand,
        ),
    ] {
        let mut sim = with(vec![fault], false);
        step_to(&mut sim, 0.2);
        let a = sim.arm(arm).unwrap();
        assert!(matches!(a.health(), Health::Fault(_)), "{fault:?}");
        assert!(a.command(ArmCommand::Hold).is_err(), "{fault:?}");
        let other = if arm == ArmId::Hand {
            ArmId::Gripper
        } else {
            ArmId::Hand
        };
        assert!(sim.arm(other).unwrap().command(ArmCommand::Hold).is_ok());
    }
}

#[test]
fn a_link_that_comes_back_ends_the_fault_and_the_arm_holds_where_it_stopped() {
    let mut sim = with(
        vec![Fault::ArmCommLoss {
            arm: FaultArm::Hand,
            at_s: 0.1,
            until_s: Some(0.2),
        }],
        false,
    );
    step_to(&mut sim, 0.15);
    let stopped = sim.arm(ArmId::Hand).unwrap().state().tool;
    assert!(matches!(
        sim.arm(ArmId::Hand).unwrap().health(),
        Health::Fault(_)
    ));
    assert!(
        sim.arm(ArmId::Hand)
            .unwrap()
            .command(ArmCommand::Hold)
            .is_err()
    );
    step_to(&mut sim, 0.3);
    let a = sim.arm(ArmId::Hand).unwrap();
    assert!(matches!(a.health(), Health::Ok), "{:?}", a.health());
    let held = a.state().tool;
    assert!((held.translation.vector - stopped.translation.vector).norm() < 1e-6);
    assert!(
        a.command(ArmCommand::Hold).is_ok(),
        "it takes commands again"
    );
}

#[test]
fn an_infeasible_ik_pins_every_joint_while_it_lasts() {
    let mut sim = with(
        vec![Fault::IkInfeasible {
            arm: FaultArm::Hand,
            from_s: 0.0,
            until_s: 0.5,
        }],
        false,
    );
    let span = |sim: &mut Sim| {
        let c = sim.arm(ArmId::Hand).unwrap().kinematics().unwrap();
        (c.upper_limits() - c.lower_limits()).max()
    };
    assert!(span(&mut sim) < 1e-3);
    step_to(&mut sim, 0.6);
    assert!(span(&mut sim) > 1.0, "the limits are back");
}

#[test]
fn scans_lose_the_wound_or_fail_with_nan_vertices() {
    let mut holes = with(
        vec![Fault::ScanHoles {
            from_s: 0.0,
            until_s: 1.0,
            radius_mm: 40.0,
        }],
        false,
    );
    let wound = holes.truth().anatomy().wound;
    let scan = holes.scanner().unwrap().scan().unwrap();
    let near = scan.closest(&wound);
    assert!(
        (near.point - wound).norm() > 0.035,
        "no surface left near the wound"
    );
    let mut nan = with(
        vec![Fault::ScanNan {
            from_s: 0.0,
            until_s: 1.0,
        }],
        false,
    );
    let e = nan.scanner().unwrap().scan().unwrap_err();
    assert!(
        e.to_string().contains("not finite") || e.to_string().contains("finite"),
        "{e}"
    );
}

#[test]
fn faults_that_cannot_happen_are_refused_where_written() {
    for bad in [
        "FtBiasDrift(from_s: -1.0, rate_n_per_s: 1.0)",
        "GraspSlip(grasp: 0)",
        "TapeTear(at_mm: -5.0)",
        "ScanHoles(from_s: 2.0, until_s: 1.0, radius_mm: 10.0)",
        "WrongSegmentation(from_s: 0.0, until_s: 1.0, offset_mm: 1e9)",
    ] {
        let text = format!("Scenario(\n  site: LowerLeg,\n  faults: [{bad}],\n)");
        let e = Scenario::parse("s.ron", &text).unwrap_err();
        assert!(e.to_string().contains("s.ron:3:"), "{bad}: {e}");
    }
}
