//! `redress serve --hal FILE` on the drivers: a console run of a procedure that uses only
//! the F/T sensor and the hand passes its preflight against the loopback fakes, opens the
//! real robot and drives the fake hand.

use std::path::Path;

use crate::console_server::{LEG_FORM, Server, add_patient, csrf, finished, login, request};
use crate::rig::rig;

/// A tree with the catalog's blackboard keys and one `strip_N` step (so that a procedure
/// can name it): no contact, then the hand pinches (and stays so, for the test to see).
/// It moves no arm.
const TREE: &str = r#"TreeFile(main: "check", trees: { "check": Tree(
    blackboard: {
        "strip_mm": 120.0, "pull_mm": 168.0, "next_pull_mm": 142.0, "pattern": "parallel",
        "count": 1, "spacing_mm": 30.0, "gauze_mm": 50.0, "peel_angle_deg": 150.0,
        "skin_load_n": 2.0, "scratch_force_n": 8.0, "place_force_n": 40.0,
    },
    root: Sequence([
        Named("no_contact", Condition("ForceBelow", { "limit": 5.0 })),
        Named("strip_1", Action("MoveHand", {
            "angles": [1000.0, 1000.0, 1000.0, 300.0, 300.0, 500.0],
            "force_limits": [500.0, 500.0, 500.0, 300.0, 300.0, 300.0],
        })),
    ]),
) })"#;

/// A catalog of that tree alone, as procedure `bench` on the lower leg.
fn catalog(dir: &Path) -> String {
    std::fs::write(dir.join("check.ron"), TREE).expect("the tree is written");
    let scenario = format!(
        "{}/trees/scenarios/procedures/leg.ron",
        env!("CARGO_MANIFEST_DIR")
    );
    let path = dir.join("catalog.ron");
    std::fs::write(
        &path,
        format!(
            r#"Catalog(procedures: [(
    id: "bench", title: "Bench check", wound: "none", site: LowerLeg,
    summary: "Pinches with the hand.", tree: "check.ron", scenario: "{scenario}",
    parameters: (pattern: Parallel, strips: 1, strip_length_mm: 120.0, strip_width_mm: 25.0,
        spacing_mm: 30.0, gauze_mm: 50.0, peel_angle_deg: 150.0, skin_load_limit_n: 2.0,
        scratch_force_limit_n: 8.0, placement_force_limit_n: 40.0),
)])"#
        ),
    )
    .expect("the catalog is written");
    path.to_str().expect("utf-8").to_owned()
}

#[test]
fn a_console_run_on_the_drivers_passes_its_preflight_and_moves_the_hand() {
    let _alone = crate::alone();
    let rig = rig(7000.0);
    let catalog = catalog(rig.dir.path());
    let hal = std::fs::read_to_string(&rig.config).expect("the rig's configuration");
    let s = Server::with_hal(&hal, &["--catalog", &catalog]);
    let cookie = login(&s.addr);
    let token = csrf(&request(&s.addr, "GET", "/patients", Some(&cookie), None).body);
    add_patient(&s.addr, &cookie, &token, "P1");
    let bench = LEG_FORM
        .replace("procedure=leg", "procedure=bench")
        .replace("strips=2", "strips=1");
    let form = format!("csrf={token}&{bench}&check_pad=on&check_tape=on&check_patient=on");
    // A stalled fake can fail the preflight's rate check (see `crate::ATTEMPTS`): a
    // refused run lets go of the robot, so the next attempt is a new run.
    let mut outcome = String::new();
    for run in 1..=crate::ATTEMPTS as u32 {
        let r = request(
            &s.addr,
            "POST",
            "/patients/1/runs",
            Some(&cookie),
            Some(&form),
        );
        assert_eq!(r.status, 303, "{}", r.body);
        let last = finished(&s.addr, &cookie, run, 60);
        outcome = last["outcome"].as_str().unwrap_or_default().to_owned();
        if !outcome.contains("not started") {
            assert!(
                last["steps"]
                    .as_array()
                    .is_some_and(|s| s.iter().all(|s| s["status"] == "done")),
                "every step ran: {last}"
            );
            break;
        }
        eprintln!("attempt {run}: {outcome}");
    }
    println!("{outcome}");
    assert!(!outcome.contains("not started"), "{outcome}");
    // The pinch reached the fake hand (it starts open, every target at 1000).
    assert_eq!(rig.hand.angle_targets(), [1000, 1000, 1000, 300, 300, 500]);
    let recordings = std::fs::read_dir(s.data.path().join("recordings"))
        .expect("recordings")
        .filter_map(Result::ok)
        .filter(|e| e.metadata().is_ok_and(|m| m.len() > 0))
        .count();
    assert_eq!(recordings, 1, "the real run is recorded");
}
