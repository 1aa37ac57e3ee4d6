//! `redress check`: the preflight of a real robot's configuration against fake devices on
//! loopback (an ATI Net F/T and an RH56 hand over Modbus-TCP), and `redress run --hal`
//! refusing to start when it fails.

use std::path::Path;

use crate::common::{all, code, redress, stderr, stdout};

use crate::rig::{TREE, rig};

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_good_configuration_passes_every_check_with_exit_code_0() {
    let _alone = crate::alone();
    let rig = rig(7000.0);
    let json = rig.dir.path().join("check.json");
    let o = crate::until_it_passes(&[
        "check",
        "--hal",
        path(&rig.config),
        "--tree",
        TREE,
        "--json",
        path(&json),
    ]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let out = stdout(&o);
    for line in [
        "✓ the devices the tree uses are configured",
        "✓ the configured devices open and are healthy",
        "✓ the devices stream at their rate",
        "✓ force limits are set",
        "✓ the tree uses only devices a real robot has",
        "preflight passed: 6 of 6 checks",
    ] {
        assert!(out.contains(line), "{line}\n{out}");
    }
    let ft = format!("force/torque sensor ({})", rig.ft.address());
    assert!(
        out.contains(&format!("{ft}: ")) && out.contains("records/s (expected 7000/s"),
        "{out}"
    );
    assert!(out.contains("ForceBelow at sensors_check/"), "{out}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(report["passed"], true);
    assert_eq!(report["items"].as_array().map(Vec::len), Some(6));
}

#[test]
fn a_camera_the_tree_needs_and_the_configuration_leaves_out_is_named_at_its_place() {
    let _alone = crate::alone();
    let rig = rig(7000.0);
    let tree = rig.dir.path().join("align.ron");
    std::fs::write(
        &tree,
        "TreeFile(main: \"align\", trees: { \"align\": Tree(root: Sequence([\n    Condition(\"ForceBelow\", { \"limit\": 5.0 }),\n    Action(\"AlignFingertip\", { \"near\": [0.0, -0.1, 0.1] }),\n])) })\n",
    )
    .unwrap();
    let o = redress(&["check", "--hal", path(&rig.config), "--tree", path(&tree)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    let out = stdout(&o);
    assert!(
        out.contains("✗ the devices the tree uses are configured"),
        "{out}"
    );
    let missing = out
        .lines()
        .find(|l| l.contains("wrist camera"))
        .unwrap_or_else(|| panic!("no line names the wrist camera:\n{out}"));
    assert!(
        missing.trim_start().starts_with("✗ ")
            && missing.contains("lab.ron:1:1: ")
            && missing.contains("needs the wrist camera, which this configuration leaves out: add `cameras: Some(Cameras(wrist:")
            && missing.contains("AlignFingertip at align/Sequence/AlignFingertip")
            && missing.contains("align.ron:3:5"),
        "{missing}"
    );
    // The devices it has are still opened and measured: a missing one hides nothing else.
    assert!(
        out.contains("✓ the configured devices open and are healthy"),
        "{out}"
    );
    let ft = format!("force/torque sensor ({}): ", rig.ft.address());
    assert!(
        out.lines()
            .any(|l| l.contains(&ft) && l.contains("records/s (expected 7000/s")),
        "{out}"
    );

    // A catalog procedure: its tree's cameras, and what only the simulator has.
    let o = redress(&["check", "--hal", path(&rig.config), "--procedure", "leg"]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    let out = stdout(&o);
    for (device, why) in [
        ("wrist camera", "which this configuration leaves out"),
        ("scene camera", "which this configuration leaves out"),
        ("dispenser cutter", "only the simulator has it; needed by"),
    ] {
        assert!(
            out.lines()
                .any(|l| l.contains(device) && l.contains(why) && l.contains("✗ ")),
            "{device}: {out}"
        );
    }
    assert!(out.contains("for the procedure leg"), "{out}");
}

#[test]
fn a_stale_force_torque_sensor_fails_with_its_rate_and_the_run_does_not_start() {
    let _alone = crate::alone();
    // 20 records/s: a record every 50 ms, past the 20 ms deadline between any two.
    let rig = rig(20.0);
    let o = redress(&["check", "--hal", path(&rig.config), "--tree", TREE]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    let out = stdout(&o);
    let ft = format!("force/torque sensor ({})", rig.ft.address());
    let line = out
        .lines()
        .find(|l| l.contains(&format!("{ft}: ")) && l.contains("records/s"))
        .unwrap_or_else(|| panic!("no rate line for {ft}:\n{out}"));
    assert!(
        line.trim_start().starts_with("✗ ")
            && line.contains("records/s (expected 7000/s, at least 3500/s)")
            && line.contains("stale: no new data for")
            && line.contains("(deadline 20 ms)"),
        "{line}"
    );
    assert!(out.contains("✗ the devices stream at their rate"), "{out}");

    let before = rig.hand.angle_targets();
    let o = redress(&["run", TREE, "-q", "--hal", path(&rig.config)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    let err = stderr(&o);
    assert!(
        err.contains(&ft) && err.contains("preflight failed") && err.contains("not started"),
        "{err}"
    );
    assert!(!stdout(&o).contains("result:"), "no run: {}", all(&o));
    assert_eq!(rig.hand.angle_targets(), before, "the hand was not moved");
}

#[test]
fn a_simulator_configuration_has_nothing_to_check_with_exit_code_2() {
    let _alone = crate::alone();
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("sim.ron");
    std::fs::write(&config, "HalConfig(backend: Sim)").unwrap();
    let o = redress(&["check", "--hal", path(&config)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(stderr(&o).contains("backend is Sim"), "{}", all(&o));
}
