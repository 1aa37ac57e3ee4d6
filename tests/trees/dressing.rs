//! Removing a dressing in the simulator: lift the tape's end, grasp the flap, peel the tape
//! and the gauze under it; a grasp that misses or slips, and a peel held back by the skin.

use std::sync::Arc;

use bt_core::{Status, Tree};
use redress::run::{Finish, Outcome, Robot, Run, Settings, SimRobot, World};
use sim_hal::Scenario;

fn scenario(seed: u64) -> Scenario {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/trees/scenarios/leg_dressing.ron"
    );
    let mut s = Scenario::load(std::path::Path::new(path)).expect("the scenario loads");
    s.seed = seed;
    s
}

fn load(text: &str) -> Tree<Robot> {
    bt_core::load_str(&redress::registry(), "t.ron", text)
        .unwrap_or_else(|e| panic!("{e}"))
        .tree
}

fn run_outcome(tree: &mut Tree<Robot>, world: &mut World) -> Outcome {
    Run::new(Settings::default())
        .execute(tree, world)
        .expect("the tree runs")
        .outcome
}

fn run(tree: &mut Tree<Robot>, world: &mut World) -> Finish {
    run_outcome(tree, world).finish
}

fn list(tree: &Tree<Robot>, key: &str) -> String {
    let v: Arc<[f64]> = tree.blackboard().get(key).expect("written");
    format!("[{}, {}, {}]", v[0], v[1], v[2])
}

/// Lift the end of the dressing's tape: the tree's first part, with its outputs.
fn lifted(seed: u64) -> (World, Tree<Robot>) {
    let mut robot = World::simulated(scenario(seed), None).unwrap();
    let mut tree = load(
        r#"TreeFile(main: "t", trees: { "t": Tree(root: Sequence([
            Action("AlignFingertip", { "near": [0.504, 0.003, 0.119], "inward": "{inward}",
                "normal": "{normal}", "tape_end": "{tape_end}" }),
            Action("ScratchTapeEdge", { "policy": "expert_ff", "inward": "{inward}",
                "min_erl_mm": 8.0, "erl_mm": "{erl_mm}" }),
        ])) })"#,
    );
    assert_eq!(run(&mut tree, &mut robot), Finish::Done(Status::Success));
    (robot, tree)
}

fn grasp_tree(end: &str, inward: &str, normal: &str, erl: f64, extra: &str) -> String {
    format!(
        r#"TreeFile(main: "g", trees: {{ "g": Tree(root: Action("GraspTape", {{
            "tape_end": {end}, "inward": {inward}, "normal": {normal}, "lifted_mm": {erl}{extra} }})) }})"#
    )
}

fn failure(tree: &Tree<Robot>) -> String {
    tree.failure()
        .map(|f| f.reason.code.to_string())
        .unwrap_or_default()
}

#[test]
fn the_remove_dressing_tree_takes_the_tape_and_the_gauze_off_for_ten_seeds() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/trees/remove_dressing.ron");
    let text = std::fs::read_to_string(path).unwrap();
    let outcomes: Vec<(u64, Finish, f64, f64, f64, bool)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..10u64)
            .map(|seed| {
                let text = text.clone();
                s.spawn(move || {
                    let mut robot = World::simulated(scenario(seed), None).unwrap();
                    let telemetry = robot.telemetry.clone();
                    // Named by its path: the model it names is beside it.
                    let mut tree = bt_core::load_str(&redress::registry(), path, &text)
                        .unwrap_or_else(|e| panic!("{e}"))
                        .tree;
                    let finish = run(&mut tree, &mut robot);
                    let bb = tree.blackboard();
                    (
                        seed,
                        finish,
                        bb.get("removed_mm").unwrap_or(0.0),
                        bb.get("peak_peel_force").unwrap_or(0.0),
                        telemetry.snapshot().peak_skin_force,
                        bb.get("gauze_removed").unwrap_or(false),
                    )
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (seed, finish, removed, peel, skin, gauze) in outcomes {
        assert_eq!(finish, Finish::Done(Status::Success), "seed {seed}");
        assert!((removed - 120.0).abs() < 2.0, "seed {seed}: {removed} mm");
        assert!(gauze, "seed {seed}: gauze left on");
        // Peel forces of surgical tape on skin: ≈ 0.9–3.6 N per 25 mm (see sim_hal peel.rs).
        assert!(peel > 0.5 && peel < 5.0, "seed {seed}: peel force {peel} N");
        assert!(skin < 10.0, "seed {seed}: skin force {skin} N");
    }
}

#[test]
fn a_grasp_beside_the_flap_misses_and_a_light_pinch_slips() {
    let (mut robot, tree) = lifted(3);
    let (end, inward, normal) = (
        list(&tree, "tape_end"),
        list(&tree, "inward"),
        list(&tree, "normal"),
    );
    let erl: f64 = tree.blackboard().get("erl_mm").unwrap();
    // 20 mm to the side of the tape's end, along the skin: past the 25 mm tape's edge by
    // more than the pads' 4 mm reach (10 mm to the side is still on the tape).
    let v: Arc<[f64]> = tree.blackboard().get("tape_end").unwrap();
    let beside = format!("[{}, {}, {}]", v[0], v[1] + 0.02, v[2]);
    let mut miss = load(&grasp_tree(&beside, &inward, &normal, erl, ""));
    assert_eq!(run(&mut miss, &mut robot), Finish::Done(Status::Failure));
    assert_eq!(failure(&miss), "miss");
    // On the flap, pinching with 0.3 N (it holds 2·μ·0.3 = 0.3 N): a test pull that must
    // feel 1 N draws the flap out of it.
    let mut light = load(&grasp_tree(
        &end,
        &inward,
        &normal,
        erl,
        r#", "force": 0.3, "min_pull_force": 1.0"#,
    ));
    assert_eq!(run(&mut light, &mut robot), Finish::Done(Status::Failure));
    assert_eq!(failure(&light), "slip");
    // The same flap with a firm pinch holds.
    let mut firm = load(&grasp_tree(&end, &inward, &normal, erl, ""));
    assert_eq!(run(&mut firm, &mut robot), Finish::Done(Status::Success));
}

fn peel_tree(end: &str, inward: &str, normal: &str, erl: f64, limit: f64) -> String {
    format!(
        r#"TreeFile(main: "p", trees: {{ "p": Tree(root: Action("PeelDressing", {{
            "tape_end": {end}, "inward": {inward}, "normal": {normal}, "length_mm": 120.0,
            "lifted_mm": {erl}, "angle_deg": 90.0, "skin_load_limit": {limit},
            "removed_mm": "{{removed}}", "peak_skin_load": "{{load}}" }})) }})"#
    )
}

/// A flap pulled straight up (90°) loads the skin with all of its tension: with a 1 N
/// limit the peel slows and turns towards 175° and still finishes, later than its 5 mm/s
/// would take; with 0.05 N it stops with `skin_load` before the tape is off.
#[test]
fn a_peel_that_loads_the_skin_past_its_limit_slows_then_stops() {
    for (limit, finishes) in [(1.0, true), (0.05, false)] {
        let (mut robot, tree) = lifted(4);
        let (end, inward, normal) = (
            list(&tree, "tape_end"),
            list(&tree, "inward"),
            list(&tree, "normal"),
        );
        let erl: f64 = tree.blackboard().get("erl_mm").unwrap();
        let mut grasp = load(&grasp_tree(&end, &inward, &normal, erl, ""));
        assert_eq!(run(&mut grasp, &mut robot), Finish::Done(Status::Success));
        let mut peel = load(&peel_tree(&end, &inward, &normal, erl, limit));
        let o = run_outcome(&mut peel, &mut robot);
        let removed = robot
            .sim()
            .and_then(|s| s.truth().dressing_report())
            .expect("the world has a dressing")
            .detached;
        if finishes {
            assert_eq!(o.finish, Finish::Done(Status::Success), "limit {limit}");
            let nominal = (0.12 - erl * 1e-3) / 0.005;
            assert!(
                o.elapsed.as_secs_f64() > 1.5 * nominal,
                "it did not slow: {:?} for {nominal:.0} s of peel",
                o.elapsed
            );
        } else {
            assert_eq!(o.finish, Finish::Done(Status::Failure), "limit {limit}");
            assert_eq!(failure(&peel), "skin_load");
            assert!(removed < 0.1, "it stopped early: {removed} m off");
        }
    }
}

fn gauze_run(seed: u64, at: Option<[f64; 3]>) -> (Finish, Tree<Robot>) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/trees/scenarios/leg_gauze.ron");
    let mut s = Scenario::load(std::path::Path::new(path)).unwrap();
    s.seed = seed;
    let sim = SimRobot::new(s).unwrap();
    let wound = sim.anatomy().wound;
    let at = at.map_or_else(
        || "\"{wound}\"".to_string(),
        |d| {
            format!(
                "[{}, {}, {}]",
                wound.x + d[0],
                wound.y + d[1],
                wound.z + d[2]
            )
        },
    );
    let mut robot = World::of_sim(sim, None);
    let mut tree = load(&format!(
        r#"TreeFile(main: "g", trees: {{ "g": Tree(root: Sequence([
            Action("ScanWound", {{ "at": "{{wound}}" }}),
            Action("PlaceGauze", {{ "at": {at}, "offset_mm": "{{offset}}", "flat": "{{flat}}" }}),
        ])) }})"#
    ));
    (run(&mut tree, &mut robot), tree)
}

#[test]
fn the_gauze_pad_lands_centred_and_flat_and_a_pad_put_beside_the_wound_is_refused() {
    for seed in 0..5 {
        let (finish, tree) = gauze_run(seed, None);
        assert_eq!(finish, Finish::Done(Status::Success), "seed {seed}");
        let offset: f64 = tree.blackboard().get("offset").unwrap();
        let flat: f64 = tree.blackboard().get("flat").unwrap();
        assert!(
            offset < 2.0 && flat > 0.95,
            "seed {seed}: {offset} mm, {flat}"
        );
    }
    // Put 20 mm along the leg from the wound: the inspection finds it misplaced.
    let (finish, tree) = gauze_run(0, Some([0.02, 0.0, 0.0]));
    assert_eq!(finish, Finish::Done(Status::Failure));
    assert_eq!(failure(&tree), "misplaced");
    let offset: f64 = tree.blackboard().get("offset").unwrap();
    assert!((offset - 20.0).abs() < 2.0, "{offset}");
}
