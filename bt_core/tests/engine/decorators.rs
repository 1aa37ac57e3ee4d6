//! Every decorator: result mapping, counts, and timing on the manual clock.

use std::sync::Arc;
use std::time::Duration;

use crate::common::*;
use bt_core::ManualClock;
use bt_core::Status::{Failure, Running, Success};

#[test]
fn inverter_and_forced_results() {
    let mut w = World::default();
    let mut t = tree(&format!("Inverter({})", sync("a")));
    assert_eq!(t.tick(&mut w), Failure);
    assert_eq!(&*t.failure().unwrap().reason.code, "inverted");
    w.script("a", &[Failure]);
    assert_eq!(t.tick(&mut w), Success);
    w.script("a", &[Running]);
    let mut t = tree(&format!("Inverter({})", step("a")));
    assert_eq!(t.tick(&mut w), Running, "Running passes through");

    let mut t = tree(&format!("ForceSuccess({})", sync("a")));
    w.script("a", &[Failure]);
    assert_eq!(t.tick(&mut w), Success);
    let mut t = tree(&format!("ForceFailure({})", sync("a")));
    assert_eq!(t.tick(&mut w), Failure);
    assert_eq!(t.failure().unwrap().path, "t/ForceFailure");
}

#[test]
fn retry_makes_exactly_n_attempts() {
    let mut w = World::default();
    let mut t = tree(&format!("Retry(3, {})", sync("a")));
    w.script("a", &[Failure, Failure, Failure, Success]);
    assert_eq!(t.tick(&mut w), Failure);
    assert_eq!(w.take_log(), ["a:start", "a:start", "a:start"]);
    let f = t.failure().unwrap();
    assert_eq!(f.path, "t/Retry/SyncStep");
    assert!(
        f.reason.message.ends_with("(after 3 attempts)"),
        "{}",
        f.reason.message
    );

    w.script("a", &[Failure, Success]);
    assert_eq!(t.tick(&mut w), Success);
    assert_eq!(w.take_log(), ["a:start", "a:start"]);
    w.script("a", &[Failure, Failure, Success]);
    assert_eq!(
        t.tick(&mut w),
        Success,
        "the attempt count starts over each time"
    );
}

#[test]
fn retry_of_an_async_child_spans_ticks() {
    let mut w = World::default();
    let mut t = tree(&format!("Retry(2, {})", step("a")));
    w.script("a", &[Running, Failure, Running, Success]);
    assert_eq!(t.tick(&mut w), Running);
    assert_eq!(
        t.tick(&mut w),
        Running,
        "failed once, restarted and running again"
    );
    assert_eq!(t.tick(&mut w), Success);
    assert_eq!(w.take_log(), ["a:start", "a:tick", "a:start", "a:tick"]);
}

#[test]
fn repeat_runs_n_successes_and_stops_at_a_failure() {
    let mut w = World::default();
    let mut t = tree(&format!("Repeat(4, {})", sync("a")));
    assert_eq!(t.tick(&mut w), Success);
    assert_eq!(w.take_log().len(), 4);
    w.script("a", &[Success, Failure]);
    assert_eq!(t.tick(&mut w), Failure);
    assert_eq!(w.take_log().len(), 2);
}

/// A tree "t" with `blackboard` (RON map entries) and root `root`.
fn with_board(blackboard: &str, root: &str) -> bt_core::Tree<World> {
    build(&format!(
        "TreeFile(main: \"t\", trees: {{ \"t\": Tree(blackboard: {{{blackboard}}}, root: {root}) }})"
    ))
}

#[test]
fn repeat_reads_its_count_from_a_key_when_it_starts_and_counts_into_its_index() {
    let mut w = World::default();
    // The index picks a different action each time: the log shows the order.
    let root = format!(
        "Repeat(\"{{n}}\", \"{{i}}\", Switch(key: \"{{i}}\", cases: {{0: {}, 1: {}, 2: {}}}))",
        sync("a"),
        sync("b"),
        sync("c")
    );
    let mut t = with_board("\"n\": 3, \"i\": 9", &root);
    assert_eq!(t.tick(&mut w), Success);
    assert_eq!(w.take_log(), ["a:start", "b:start", "c:start"]);
    assert_eq!(t.blackboard().get::<i64>("i").unwrap(), 2);

    t.blackboard_mut().set("n", 2i64).unwrap();
    assert_eq!(t.tick(&mut w), Success);
    assert_eq!(
        w.take_log(),
        ["a:start", "b:start"],
        "read again on the next run"
    );

    t.blackboard_mut().set("n", 0i64).unwrap();
    assert_eq!(t.tick(&mut w), Success, "a count of 0 skips the child");
    assert!(w.take_log().is_empty());

    t.blackboard_mut().set("n", -1i64).unwrap();
    assert_eq!(t.tick(&mut w), Failure);
    let f = t.failure().unwrap();
    assert_eq!((f.path, &*f.reason.code), ("t/Repeat", "blackboard"));
    assert!(
        f.reason
            .message
            .contains("'n' must be a whole number ≥ 0, found -1"),
        "{}",
        f.reason.message
    );
    assert!(w.take_log().is_empty());
}

#[test]
fn a_repeat_failure_says_which_repetition_failed() {
    let mut w = World::default();
    let mut t = with_board("\"n\": 3", &format!("Repeat(\"{{n}}\", {})", sync("a")));
    w.script("a", &[Success, Failure]);
    assert_eq!(t.tick(&mut w), Failure);
    let f = t.failure().unwrap();
    assert!(
        f.reason.message.ends_with("(repetition 2 of 3)"),
        "{}",
        f.reason.message
    );
}

#[test]
fn a_repeat_count_that_is_not_an_integer_key_is_refused_where_it_is_written() {
    let load = |board: &str, root: &str| {
        let text = format!(
            "TreeFile(main: \"t\", trees: {{ \"t\": Tree(blackboard: {{{board}}}, root: {root}) }})"
        );
        match bt_core::load_str(&registry(), "test.ron", &text) {
            Ok(_) => panic!("loaded: {root}"),
            Err(e) => e.report.render(),
        }
    };
    let a = sync("a");
    let float = load("\"n\": 2.5", &format!("Repeat(\"{{n}}\", {a})"));
    assert!(
        float.contains("`n`: expected an integer, found 2.5"),
        "{float}"
    );
    let text = load("", &format!("Repeat(\"4\", {a})"));
    assert!(
        text.contains("Repeat's count must be a number or a blackboard key"),
        "{text}"
    );
    let zero = load("", &format!("Repeat(0, {a})"));
    assert!(
        zero.contains("Repeat expects a number of repetitions ≥ 1"),
        "{zero}"
    );
    let index = load("", &format!("Repeat(2, 3, {a})"));
    assert!(
        index.contains("Repeat's index must be a blackboard key"),
        "{index}"
    );
    let shape = load("", &format!("Repeat(2, \"{{i}}\", {a}, {a})"));
    assert!(shape.contains("found 4 arguments"), "{shape}");
}

#[test]
fn timeout_halts_the_child_on_the_manual_clock() {
    let clock = ManualClock::new();
    let mut t = tree(&format!("Timeout(\"2s\", {})", step("a")));
    t.set_clock(Arc::new(clock.clone()));
    let mut w = World::default();
    w.script("a", &[Running; 10]);
    assert_eq!(t.tick(&mut w), Running);
    clock.advance(Duration::from_millis(1999));
    assert_eq!(t.tick(&mut w), Running, "1.999 s < 2 s");
    clock.advance(Duration::from_millis(1));
    assert_eq!(t.tick(&mut w), Failure);
    assert_eq!(w.take_log(), ["a:start", "a:tick", "a:halt"]);
    let f = t.failure().unwrap();
    assert_eq!((f.path, &*f.reason.code), ("t/Timeout", "timeout"));
    // A new run measures from its own start.
    w.script("a", &[Running, Success]);
    assert_eq!(t.tick(&mut w), Running);
    clock.advance(Duration::from_millis(1500));
    assert_eq!(t.tick(&mut w), Success);
}

#[test]
fn delay_waits_on_the_manual_clock_then_runs_the_child() {
    let clock = ManualClock::new();
    let mut t = tree(&format!("Delay(\"500ms\", {})", sync("a")));
    t.set_clock(Arc::new(clock.clone()));
    let mut w = World::default();
    assert_eq!(t.tick(&mut w), Running);
    clock.advance(Duration::from_millis(499));
    assert_eq!(t.tick(&mut w), Running);
    assert!(w.log.is_empty());
    clock.advance(Duration::from_millis(1));
    assert_eq!(t.tick(&mut w), Success);
    assert_eq!(w.take_log(), ["a:start"]);
    assert_eq!(t.tick(&mut w), Running, "the next run waits again");
}

#[test]
fn wait_leaf_uses_the_tree_clock() {
    let clock = ManualClock::new();
    let mut t = tree("Action(\"Wait\", {\"duration\": \"1.5s\"})");
    t.set_clock(Arc::new(clock.clone()));
    let mut w = World::default();
    assert_eq!(t.tick(&mut w), Running);
    clock.advance(Duration::from_millis(1400));
    assert_eq!(t.tick(&mut w), Running);
    clock.advance(Duration::from_millis(100));
    assert_eq!(t.tick(&mut w), Success);
}

#[test]
fn run_once_replays_its_first_result_forever() {
    let mut w = World::default();
    let mut t = tree(&format!(
        "Sequence([RunOnce({}), {}])",
        sync("init"),
        sync("work")
    ));
    for _ in 0..3 {
        assert_eq!(t.tick(&mut w), Success);
    }
    assert_eq!(
        w.take_log(),
        ["init:start", "work:start", "work:start", "work:start"]
    );

    let mut t = tree(&format!("RunOnce({})", sync("init")));
    w.script("init", &[Failure, Success]);
    assert_eq!(t.tick(&mut w), Failure);
    assert_eq!(t.tick(&mut w), Failure, "not re-run after failing once");
    assert_eq!(w.take_log(), ["init:start"]);
}

#[test]
fn keep_running_until_failure_loops_one_run_per_tick() {
    let mut w = World::default();
    let mut t = tree(&format!("KeepRunningUntilFailure({})", sync("a")));
    w.script("a", &[Success, Success, Failure]);
    assert_eq!(t.tick(&mut w), Running);
    assert_eq!(t.tick(&mut w), Running);
    assert_eq!(t.tick(&mut w), Failure);
    assert_eq!(w.take_log(), ["a:start", "a:start", "a:start"]);
}
