//! Trees against the simulated robot, end to end: the touch procedure succeeds gently,
//! and pressing into the skin is stopped by the HAL's safety envelope, which the tree
//! sees as a failure with its reason and the failing node's path.

use std::path::Path;

use bt_core::syntax::FsProvider;
use bt_core::{Status, Tree};
use hal::Vec3;
use redress::registry;
use redress::run::{Finish, Outcome, Robot, Run, Settings, SimRobot, Telemetry, World};
use sim_hal::{Anatomy, FINGERTIP_RADIUS, Scenario, Site};

/// Everything one run leaves behind.
struct Ran {
    tree: Tree<Robot>,
    outcome: Outcome,
    telemetry: Telemetry,
    anatomy: Anatomy,
}

fn run(mut tree: Tree<Robot>, site: Site, seed: u64) -> Ran {
    let sim = SimRobot::new(Scenario::new(site, seed)).expect("the scenario builds");
    let anatomy = sim.anatomy().clone();
    let mut world = World::of_sim(sim, None);
    let ran = Run::new(Settings::default())
        .execute(&mut tree, &mut world)
        .expect("the tree runs");
    Ran {
        tree,
        outcome: ran.outcome,
        telemetry: ran.telemetry,
        anatomy,
    }
}

fn load_file(path: &Path) -> Tree<Robot> {
    match bt_core::load(&registry(), &FsProvider, path, None) {
        Ok(l) => {
            assert!(
                l.report.diagnostics.is_empty(),
                "{} has findings:\n{}",
                path.display(),
                l.report.render()
            );
            l.tree
        }
        Err(e) => panic!("{}", e.report.render()),
    }
}

fn load_text(text: &str) -> Tree<Robot> {
    match bt_core::load_str(&registry(), "press.ron", text) {
        Ok(l) => l.tree,
        Err(e) => panic!("{}", e.report.render()),
    }
}

fn touch_leg() -> Tree<Robot> {
    load_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("trees/touch_leg.ron"))
}

/// How a failed run failed, for assertion messages.
fn failure(r: &Ran) -> String {
    match r.tree.failure() {
        Some(f) => format!("{} failed: {}", f.path, f.reason),
        None => format!("{:?}", r.outcome.finish),
    }
}

#[test]
fn touch_leg_touches_the_wound_gently_and_comes_back_up() {
    let r = run(touch_leg(), Site::LowerLeg, 0);
    assert_eq!(
        r.outcome.finish,
        Finish::Done(Status::Success),
        "{}",
        failure(&r)
    );
    let t = &r.telemetry;
    assert!(
        t.peak_skin_force < 10.0,
        "peak skin force {:.2} N",
        t.peak_skin_force
    );
    assert!(
        t.peak_skin_force > 1.0,
        "the fingertip did touch: {:.2} N",
        t.peak_skin_force
    );
    assert!(
        t.peak_ft_force < 10.0,
        "peak F/T force {:.2} N",
        t.peak_ft_force
    );
    assert_eq!(t.safety_fault, None);
    // Only the limit was managed: set for the touch, back to the base after it.
    use hal::safety::SafetyEventKind::{LimitRestored, LimitSet};
    let kinds: Vec<_> = t.safety_events.iter().map(|e| &e.kind).collect();
    assert!(
        matches!(kinds[..], [LimitSet(_), LimitRestored(_)]),
        "only the limit was set and given back: {t:?}"
    );

    let touched: Vec<f64> = r.tree.blackboard().get("touched").expect("touched is set");
    let tip = Vec3::from_column_slice(&touched);
    let skin = r.anatomy.mesh.closest(&tip);
    // The tool point is the centre of the fingertip sphere: at contact its surface is at
    // the skin, pressed in by a millimetre or two.
    let gap = skin.distance - FINGERTIP_RADIUS;
    assert!(
        (-0.003..0.001).contains(&gap),
        "fingertip surface {:.2} mm from the skin",
        gap * 1e3
    );
    let off = (skin.point - r.anatomy.wound).norm();
    assert!(off < 0.003, "touched {:.1} mm from the wound", off * 1e3);
}

#[test]
fn touch_leg_succeeds_for_other_seeds_too() {
    for seed in [1, 7] {
        let r = run(touch_leg(), Site::LowerLeg, seed);
        assert_eq!(
            r.outcome.finish,
            Finish::Done(Status::Success),
            "seed {seed}: {}",
            failure(&r)
        );
        assert!(r.telemetry.peak_skin_force < 10.0, "seed {seed}");
    }
}

#[test]
fn pressing_into_the_skin_under_position_control_is_stopped_by_the_envelope() {
    let wound = Site::LowerLeg.anatomy(sim_hal::Resolution::Coarse).wound;
    let deep = wound - Vec3::new(0.0, 0.0, 0.03);
    let text = format!(
        r#"TreeFile(main: "press", trees: {{ "press": Tree(
            doc: "Moves above the wound, then drives the fingertip 3 cm into the skin.",
            root: Sequence([
                Named("above", Action("MoveTo", {{ "position": [{}, {}, {}], "speed_mm_s": 100.0 }})),
                Named("press_in", Action("MoveTo", {{
                    "position": [{}, {}, {}],
                    "mode": "position",
                    "force_limit": 15.0,
                }})),
            ]),
        ) }})"#,
        wound.x,
        wound.y,
        wound.z + 0.08,
        deep.x,
        deep.y,
        deep.z
    );
    let r = run(load_text(&text), Site::LowerLeg, 0);
    assert_eq!(r.outcome.finish, Finish::Done(Status::Failure));
    let f = r.tree.failure().expect("a failure was recorded");
    assert_eq!(f.path, "press/Sequence/press_in");
    assert_eq!(f.reason.code, "safety", "{}", f.reason);
    assert!(
        f.reason.message.contains("above the 15.00 N limit"),
        "the envelope's reason reaches the tree: {}",
        f.reason
    );
    let t = &r.telemetry;
    assert!(t.safety_fault.is_some(), "{t:?}");
    assert!(
        t.safety_events.iter().any(|e| matches!(
            e.kind,
            hal::safety::SafetyEventKind::ForceLimit { limit, .. } if limit == 15.0
        )),
        "{:?}",
        t.safety_events
    );
    // Stopped in the step the limit was crossed: the skin never felt much more.
    assert!(
        t.peak_skin_force < 16.0,
        "peak skin force {:.2} N",
        t.peak_skin_force
    );
}

#[test]
fn the_trees_force_guard_halts_the_touch_before_the_envelope_has_to() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("trees/touch_leg.ron");
    let text = std::fs::read_to_string(&path).expect("touch_leg.ron reads");
    // The same procedure with a guard below the 2 N contact force the touch aims for.
    let strict = text.replace(r#""limit": 10.0"#, r#""limit": 1.0"#);
    assert_ne!(strict, text, "the guard's literal is in the file");
    let r = run(load_text(&strict), Site::LowerLeg, 0);
    assert_eq!(r.outcome.finish, Finish::Done(Status::Failure));
    let f = r.tree.failure().expect("a failure was recorded");
    assert_eq!(f.path, "touch_leg/Sequence/touch/ForceBelow[0]");
    assert_eq!(f.reason.code, "force", "{}", f.reason);
    assert!(f.reason.message.contains("1.00 N limit"), "{}", f.reason);
    // The halted guarded move holds where the guard stopped it, short of 2 N.
    let t = &r.telemetry;
    assert!(
        t.peak_skin_force < 2.0,
        "peak skin force {:.2} N",
        t.peak_skin_force
    );
    assert_eq!(t.safety_fault, None, "the envelope never tripped");
}
