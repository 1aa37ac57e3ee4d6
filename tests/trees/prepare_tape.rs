//! Preparing tape from a roll: lift its end, pinch, pull out, hand the span to the
//! gripper, cut on the blade, measure the strip held between hand and gripper.

use bt_core::{Status, Tree};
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
                    let length_mm: f64 = bb.get("length_mm").unwrap_or(0.0);
                    let strips = world.sim().expect("a simulation").truth().strip_reports();
                    let truth = strips.last().map_or(0.0, |s| s.length);
                    (
                        seed,
                        o.finish,
                        pulled,
                        length_mm,
                        truth,
                        tree.failure().map(|f| f.reason.to_string()),
                    )
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (seed, finish, pulled, length_mm, truth, why) in outcomes {
        assert_eq!(
            finish,
            Finish::Done(Status::Success),
            "seed {seed}: {why:?}"
        );
        // 185 mm asked for.
        assert!(
            (pulled - 185.0).abs() < 2.0,
            "seed {seed}: pulled {pulled} mm"
        );
        // The hand is 185 mm beyond where it started, the gripper 40 mm out: the strip
        // between them is about 150 mm.
        assert!((truth - 0.15).abs() < 0.01, "seed {seed}: strip {truth} m");
        assert!(
            (length_mm / 1e3 - truth).abs() < 0.002,
            "seed {seed}: measured {length_mm} mm of {truth} m"
        );
    }
}
