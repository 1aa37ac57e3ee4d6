//! The ports a tree declares: SubTree calls checked against them like a leaf's, their
//! defaults, and no warnings for the keys they bring in or send out.

use std::path::Path;

use crate::common::{World, build, registry};
use bt_core::Status::Success;
use bt_core::syntax::MemoryProvider;
use bt_core::{Report, Severity, validate};

fn check(text: &str) -> Report {
    let p = MemoryProvider::new().add("t.ron", text);
    validate(&registry(), &p, Path::new("t.ron"))
}

/// (code, line, column) of every finding.
fn located(r: &Report) -> Vec<(&'static str, usize, usize)> {
    r.diagnostics
        .iter()
        .map(|d| {
            let (l, c) = d.line_col(&r.sources);
            (d.code, l, c)
        })
        .collect()
}

/// A tree `bump` that sets `x` to `by` (default 1), and writes the result to `sum` too.
const BUMP: &str = r#"
        "bump": Tree(
            doc: "Sets `x` to `by`.",
            ports: {
                "x": InOut(doc: "The value bumped.", type: Float),
                "by": In(doc: "How much.", default: 1.0),
                "sum": Out(doc: "The new value."),
            },
            blackboard: { "scratch": 0.0 },
            root: Sequence([
                Action("WriteFloat", { "value": "{by}", "out": "{scratch}" }),
                Action("WriteFloat", { "value": "{scratch}", "out": "{x}" }),
                Action("WriteFloat", { "value": "{x}", "out": "{sum}" }),
            ]),
        ),"#;

fn with_bump(main_root: &str) -> String {
    format!(
        "TreeFile(main: \"m\", trees: {{\n        \"m\": Tree(blackboard: {{ \"level\": 1.0 }}, root: {main_root}),{BUMP}\n    }})"
    )
}

#[test]
fn a_subtree_call_is_checked_against_the_ports_its_tree_declares() {
    let text = with_bump(
        r#"Sequence([
            SubTree("bump", { "x": "{level}", "bye": 2.0 }),
            SubTree("bump", { "by": 2.0 }),
            SubTree("bump", { "x": "{level}", "sum": 3.0 }),
            SubTree("bump", { "x": "{level}", "by": "fast" }),
            SubTree("bump", { "x": "{name}" }),
            Action("Log", { "message": "{name}" }),
        ])"#,
    );
    let r = check(&text);
    let got = located(&r);
    for e in [
        ("unknown-port", 3, 47),   // "bye"
        ("missing-port", 4, 21),   // no "x"
        ("port-direction", 5, 54), // "sum": 3.0, an output
        ("port-type", 6, 53),      // "by": "fast"
        ("key-type", 8, 40),       // "{name}", a declared float at the call, a string here
    ] {
        assert!(
            got.contains(&e),
            "expected {e:?} in {got:?}\n{}",
            r.render()
        );
    }
    let text = r.render();
    for needle in [
        "tree `bump` has no port `bye`",
        "did you mean `by`?",
        "tree `bump` is missing required port `x` (The value bumped.)",
        "port `sum` of tree `bump` is an output",
        "port `by` of tree `bump`: expected a float, found \"fast\"",
        "blackboard key `name` is used as a string by port `message` of Log, but as a float by port `x` of tree `bump` at t.ron:7:36",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
}

#[test]
fn defaults_apply_when_the_caller_leaves_a_port_out_and_outputs_come_back() {
    let mut t = build(&with_bump(
        r#"Sequence([
            SubTree("bump", { "x": "{level}" }),
            SubTree("bump", { "x": "{other}", "by": 10.0, "sum": "{total}" }),
        ])"#,
    ));
    assert_eq!(t.tick(&mut World::default()), Success);
    let bb = t.blackboard();
    assert_eq!(bb.get::<f64>("level").unwrap(), 1.0, "the default of `by`");
    assert_eq!(bb.get::<f64>("other").unwrap(), 10.0);
    assert_eq!(
        bb.get::<f64>("total").unwrap(),
        10.0,
        "an output brought back"
    );
}

#[test]
fn declared_ports_bring_no_unwritten_key_warnings_and_the_callers_keys_are_checked_at_the_call() {
    // Built on its own, `bump` reads `x`, which only a caller gives: no warning.
    let text = format!("TreeFile(main: \"bump\", trees: {{{BUMP}\n    }})");
    let r = check(&text);
    assert!(r.diagnostics.is_empty(), "{}", r.render());
    // A caller passing a key nobody writes is warned where it passes it.
    let r = check(&with_bump(
        r#"SubTree("bump", { "x": "{level}", "by": "{nowhere}" })"#,
    ));
    assert_eq!(located(&r), [("unwritten-key", 2, 95)], "{}", r.render());
    assert_eq!(r.diagnostics[0].severity, Severity::Warning);
}

#[test]
fn a_declared_port_no_node_uses_is_a_warning() {
    let r = check(
        r#"TreeFile(main: "m", trees: { "m": Tree(
            ports: { "limit": In(default: 1.0), "lmit": In(default: 2.0) },
            root: Condition("Above", { "x": "{limit}" })) })"#,
    );
    assert_eq!(located(&r), [("unused-port", 2, 49)], "{}", r.render());
    assert_eq!(r.diagnostics[0].severity, Severity::Warning);
}

#[test]
fn ports_written_wrong_are_located() {
    let r = check(
        r#"TreeFile(main: "m", trees: { "m": Tree(
            ports: {
                "a": Inn(doc: "x"),
                "b": Out(default: 1.0),
                "c": In(type: Flaot),
                "d": In(docs: "x"),
                "e": 5,
            },
            blackboard: { "a": 1.0 },
            root: Action("AlwaysSuccess")) })"#,
    );
    let got = located(&r);
    for e in [
        ("file-shape", 3, 22), // Inn
        ("file-shape", 4, 26), // default of an output
        ("file-shape", 5, 31), // Flaot
        ("file-shape", 6, 25), // dco
        ("file-shape", 7, 22), // 5
    ] {
        assert!(
            got.contains(&e),
            "expected {e:?} in {got:?}\n{}",
            r.render()
        );
    }
    let text = r.render();
    for needle in [
        "did you mean `In`?",
        "did you mean `Float`?",
        "did you mean `doc`?",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
    // `a` is a port with a wrong shape, so the blackboard may hold it.
    assert!(!got.iter().any(|(c, ..)| *c == "duplicate"), "{got:?}");
    let r = check(
        r#"TreeFile(main: "m", trees: { "m": Tree(
            ports: { "a": In(default: 1.0) },
            blackboard: { "a": 2.0 },
            root: Condition("Above", { "x": "{a}" })) })"#,
    );
    assert_eq!(located(&r), [("duplicate", 3, 27)], "{}", r.render());
}
