//! Tape placement end to end in the simulator: the placement tree, its skills, the tape
//! model and the inspection together.

use bt_core::Status;
use redress::eval::placement::Strategy;
use redress::eval::placement::trial::{placement_scenario, run_placement, site_strip};
use redress::run::{Finish, Run, Settings, World};
use sim_hal::Site;

#[test]
fn impedance_residual_covers_a_leg_strip_with_a_perfect_scan() {
    let mut s = placement_scenario(Site::LowerLeg, 0);
    s.noise.scan_mm = 0.0;
    let (_, dir) = site_strip(Site::LowerLeg);
    let o = run_placement(s, Strategy::ImpedanceResidual, dir).unwrap();
    assert_eq!(o.failure, None);
    assert!(o.coverage >= 0.99, "coverage {}", o.coverage);
    assert_eq!(o.wrinkles, 0);
    // Tensioned around a limb the tape bonds better than it does just touching.
    assert!(o.removal_force_n > 3.0, "{o:?}");
}

#[test]
fn the_robot_measures_the_held_strip_within_2_mm_of_its_length() {
    for site in [Site::LowerLeg, Site::Hip] {
        let s = placement_scenario(site, 3);
        let truth = s.held_tape.unwrap().length_mm;
        let (_, dir) = site_strip(site);
        let o = run_placement(s, Strategy::Position, dir).unwrap();
        let measured = o.length_mm.expect("MeasureTape ran");
        assert!(
            (measured - truth).abs() < 2.0,
            "{site:?}: {measured} mm vs {truth} mm"
        );
    }
}

#[test]
fn one_seed_places_the_same_strip_bit_for_bit() {
    let (_, dir) = site_strip(Site::Hip);
    let a = run_placement(placement_scenario(Site::Hip, 5), Strategy::Impedance, dir).unwrap();
    let b = run_placement(placement_scenario(Site::Hip, 5), Strategy::Impedance, dir).unwrap();
    assert_eq!(a, b);
}

#[test]
fn without_the_residual_slack_folds_into_wrinkles_and_with_it_does_not() {
    // The same scans: plain impedance settles at zero tension, so small tracking and scan
    // errors leave spans slack where they touch; the residual keeps them taut.
    let (_, dir) = site_strip(Site::LowerLeg);
    let mut plain = 0;
    let mut residual = 0;
    for seed in 0..3 {
        let run = |k| run_placement(placement_scenario(Site::LowerLeg, seed), k, dir).unwrap();
        plain += run(Strategy::Impedance).wrinkles;
        residual += run(Strategy::ImpedanceResidual).wrinkles;
    }
    assert!(plain > residual, "{plain} vs {residual}");
    assert_eq!(residual, 0);
}

#[test]
fn pressing_along_the_strip_bonds_it_fully_and_keeps_its_coverage() {
    let registry = redress::registry();
    let mut tree = bt_core::load_file(&registry, "trees/examples/place_and_press.ron")
        .unwrap()
        .tree;
    let mut world = World::simulated(placement_scenario(Site::LowerLeg, 0), None).unwrap();
    let o = Run::new(Settings::default())
        .execute(&mut tree, &mut world)
        .expect("the tree runs")
        .outcome;
    assert_eq!(
        o.finish,
        Finish::Done(Status::Success),
        "{:?}",
        tree.failure().map(|f| f.reason.to_string())
    );
    let bb = tree.blackboard();
    let placed: f64 = bb.get("placed").unwrap();
    let pressed: f64 = bb.get("pressed").unwrap();
    let mrf: f64 = bb.get("mrf").unwrap();
    assert!(pressed >= placed, "{placed} -> {pressed}");
    // Full adhesion at both peel fronts: 2 · b · G_c = 2 · 0.025 m · 120 J/m².
    assert!((mrf - 6.0).abs() < 1e-9, "{mrf}");
}

#[test]
fn a_strip_the_arms_cannot_wrap_fails_before_moving_and_says_which_arm() {
    let mut s = placement_scenario(Site::PosteriorHeel, 0);
    s.held_tape.as_mut().unwrap().length_mm = 150.0;
    let o = run_placement(s, Strategy::ImpedanceResidual, [0.0, 1.0, 0.0]).unwrap();
    let why = o.failure.expect("the placement fails");
    assert!(
        why.contains("[unreachable]") && why.contains("arm") && why.contains("waypoint"),
        "{why}"
    );
    // Nothing was placed, and nothing touched the skin.
    assert_eq!(o.coverage, 0.0);
    assert_eq!(o.peak_force_n, 0.0);
}

#[test]
fn an_unknown_strategy_in_a_tree_is_a_load_error_at_its_place() {
    let text = r#"TreeFile(main: "t", trees: { "t": Tree(root: Action("BimanualPlace", {
        "at": [0.0, 0.0, 0.1], "dir": [0.0, 1.0, 0.0], "length_mm": 100.0, "strategy": "gentle" })) })"#;
    let registry = redress::registry();
    let e = match bt_core::load_str(&registry, "t.ron", text) {
        Err(e) => e,
        Ok(_) => panic!("loads"),
    };
    let d = &e.report.diagnostics[0];
    assert!(
        d.message.contains("unknown strategy \"gentle\""),
        "{}",
        d.message
    );
    assert!(d.message.contains("impedance_residual"), "{}", d.message);
    // The span points at the literal in the file.
    assert_eq!(&text[d.span.clone()], "\"gentle\"");
}

/// A closed-side cylinder of radius `r` along x (axis at height `z0`) as OBJ text.
fn cylinder_obj(r: f64, z0: f64, x0: f64, x1: f64) -> String {
    let (around, along) = (256usize, 80usize);
    let mut s = String::new();
    for i in 0..=along {
        let x = x0 + (x1 - x0) * i as f64 / along as f64;
        for k in 0..around {
            let a = std::f64::consts::TAU * k as f64 / around as f64;
            s += &format!("v {x} {} {}\n", r * a.cos(), z0 + r * a.sin());
        }
    }
    let id = |i: usize, k: usize| i * around + k % around + 1;
    for i in 0..along {
        for k in 0..around {
            // Outward-facing: counter-clockwise seen from outside.
            s += &format!("f {} {} {}\n", id(i, k), id(i, k + 1), id(i + 1, k + 1));
            s += &format!("f {} {} {}\n", id(i, k), id(i + 1, k + 1), id(i + 1, k));
        }
    }
    s
}

#[test]
fn impedance_residual_covers_a_strip_around_a_true_cylinder_with_a_perfect_scan() {
    // The paper's leg is a cylinder: a 50 mm one in place of the procedural leg.
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("cylinder.obj");
    std::fs::write(&mesh, cylinder_obj(0.05, 0.07, 0.24, 0.64)).unwrap();
    let mut s = placement_scenario(Site::LowerLeg, 0);
    s.mesh = Some(mesh);
    s.noise.scan_mm = 0.0;
    let o = run_placement(s, Strategy::ImpedanceResidual, [0.0, 1.0, 0.0]).unwrap();
    assert_eq!(o.failure, None);
    assert!(o.coverage >= 0.99, "coverage {}", o.coverage);
    assert_eq!((o.wrinkles, o.bridged_mm), (0, 0.0));
}
