//! Preparing tape from a roll: lift its end, pinch, pull out, hand the span to the
//! gripper, cut on the blade, measure the strip held between hand and gripper.

use std::sync::Arc;

use bt_core::{Status, Tree};
use hal::ArmId;
use redress::run::{Finish, Robot, Run, Settings, World};
use sim_hal::Scenario;

fn scenario(seed: u64) -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/trees/scenarios/tape_roll.ron");
    let mut s = Scenario::load(std::path::Path::new(path)).expect("the scenario loads");
    s.seed = seed;
    s
}

fn tree() -> Tree<Robot> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/trees/prepare_tape.ron");
    let text = std::fs::read_to_string(path).unwrap();
    // Named by its path: the model it names is beside it.
    bt_core::load_str(&redress::registry(), path, &text)
        .unwrap_or_else(|e| panic!("{e}"))
        .tree
}

#[test]
fn the_prepare_tape_tree_pulls_cuts_and_measures_a_strip_for_ten_seeds() {
    let outcomes: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..10u64)
            .map(|seed| {
                s.spawn(move || {
                    let mut world = World::simulated(scenario(seed), None).unwrap();
                    let mut tree = tree();
                    let o = Run::new(Settings::default())
                        .execute(&mut tree, &mut world)
                        .expect("the tree runs")
                        .outcome;
                    let bb = tree.blackboard();
                    let pulled: f64 = bb.get("pulled_mm").unwrap_or(0.0);
                    // How far out from the roll's end, along the pull, the hand ended.
                    let end: Arc<[f64]> = bb.get("tape_end").expect("the end was found");
                    let feed: Arc<[f64]> = bb.get("feed").expect("the pull was aimed");
                    let hand = world.robot().arm(ArmId::Hand).unwrap().state().tool;
                    let out = (0..3)
                        .map(|i| (hand.translation.vector[i] - end[i]) * feed[i])
                        .sum::<f64>()
                        * 1e3;
                    let length_mm: f64 = bb.get("length_mm").unwrap_or(0.0);
                    let strips = world.sim().expect("a simulation").truth().strip_reports();
                    let truth = strips.last().map_or(0.0, |s| s.length);
                    (
                        seed,
                        o.finish,
                        pulled,
                        out,
                        length_mm,
                        truth,
                        tree.failure().map(|f| f.reason.to_string()),
                    )
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (seed, finish, pulled, out, length_mm, truth, why) in outcomes {
        assert_eq!(
            finish,
            Finish::Done(Status::Success),
            "seed {seed}: {why:?}"
        );
        // 185 mm out from the roll's end asked for, part of it drawn by the test pull.
        assert!((out - 185.0).abs() < 1.0, "seed {seed}: {out} mm out");
        assert!(
            pulled > 150.0 && pulled < 185.0,
            "seed {seed}: pulled {pulled} mm"
        );
        // The gripper 40 mm out, the tape from the end to the pinch and over the blade:
        // the strip between them is about 185 − 48 mm (`trees/prepare_tape.ron`'s doc).
        assert!(
            (truth - 0.137).abs() < 0.003,
            "seed {seed}: strip {truth} m"
        );
        assert!(
            (length_mm / 1e3 - truth).abs() < 0.002,
            "seed {seed}: measured {length_mm} mm of {truth} m"
        );
    }
}
