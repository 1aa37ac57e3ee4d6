//! What a leaf's ports accept, checked when the tree is loaded: every bad port of a node
//! reported at its value, literals that reach a port through the blackboard checked too,
//! paths resolved against the file that writes them, and one typo reported once.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::common::{World, registry};
use bt_core::syntax::MemoryProvider;
use bt_core::{
    Ctx, Input, Leaf, NodeManifest, NodeResult, Output, PortSpec, PortType, Range, Registry,
    Report, Status, load, validate,
};

/// Action: presses at `speed` with `arm`, and writes the `model` it was given to `used`.
struct Press {
    model: Input<PathBuf>,
    used: Output<Arc<str>>,
}

impl Leaf<World> for Press {
    fn on_start(&mut self, cx: &mut Ctx<'_, World>) -> NodeResult {
        let model = cx.get(&self.model)?;
        cx.set(&self.used, Arc::from(model.to_string_lossy().as_ref()))?;
        Ok(Status::Success)
    }
}

/// The common leaves and `Press`, whose ports declare a range, choices and a path.
fn press_registry() -> Registry<World> {
    let mut r = registry();
    r.register(
        NodeManifest::action("Press", "Presses.")
            .port(
                PortSpec::input("speed", PortType::Float, "Speed.")
                    .default(0.02)
                    .unit("m/s")
                    .range(Range::new(0.0, 0.1).excluding_min()),
            )
            .port(
                PortSpec::input("arm", PortType::Str, "Arm.")
                    .default("hand")
                    .choices(&["hand", "gripper"]),
            )
            .port(PortSpec::input("from", PortType::Float, "Start.").default(0.0))
            .port(PortSpec::input("model", PortType::Path, "Model file.").default("none"))
            .port(PortSpec::output("used", PortType::Str, "The model used.")),
        |p| {
            Ok(Press {
                model: p.input("model")?,
                used: p.output("used")?,
            })
        },
    )
    .unwrap();
    r
}

fn check(files: &[(&str, &str)], root: &str) -> Report {
    let mut p = MemoryProvider::new();
    for (name, text) in files {
        p = p.add(name, *text);
    }
    validate(&press_registry(), &p, Path::new(root))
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

fn one_tree(root: &str) -> String {
    format!("TreeFile(main: \"t\", trees: {{ \"t\": Tree(root: {root}) }})")
}

#[test]
fn every_bad_port_of_a_leaf_is_reported_at_its_value() {
    let text = one_tree(
        r#"Action("Press", { "speed": -5.0, "arm": "foot", "form": 0.2, "model": "m.bin" })"#,
    );
    let r = check(&[("t.ron", &text), ("m.bin", "")], "t.ron");
    assert_eq!(
        located(&r),
        [
            ("port-value", 1, 73),
            ("port-value", 1, 86),
            ("unknown-port", 1, 94),
        ],
        "{}",
        r.render()
    );
    let text = r.render();
    for needle in [
        "port `speed` of `Press`: must be in (0, 0.1] m/s, got -5",
        "port `arm` of `Press`: unknown arm \"foot\": use \"hand\" or \"gripper\"",
        "`Press` has no port `form`",
        "did you mean `from`?",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
    assert!(!text.contains("[build]"), "no build error on top:\n{text}");
}

#[test]
fn a_literal_that_reaches_a_port_through_the_blackboard_is_checked_at_the_literal() {
    let text = r#"TreeFile(main: "m", trees: {
        "m": Tree(blackboard: { "fast": 5.0 }, root: Sequence([
            Action("Press", { "speed": "{fast}", "model": "m.bin" }),
            SubTree("s", { "speed": 7.0, "arm": "elbow" }),
        ])),
        "s": Tree(
            ports: { "speed": In(default: 9.0), "arm": In(default: "hand") },
            root: Action("Press", { "speed": "{speed}", "arm": "{arm}", "model": "m.bin" }),
        ),
    })"#;
    let r = check(&[("t.ron", text), ("m.bin", "")], "t.ron");
    let got = located(&r);
    for e in [
        ("port-value", 2, 41), // "fast": 5.0
        ("port-value", 4, 37), // "speed": 7.0
        ("port-value", 4, 49), // "arm": "elbow"
        ("port-value", 7, 43), // the default 9.0, refused though every caller overrides it
    ] {
        assert!(
            got.contains(&e),
            "expected {e:?} in {got:?}\n{}",
            r.render()
        );
    }
    let text = r.render();
    assert!(
        text.contains(
            "the initial value of `fast` is read by port `speed` of `Press`, which must be in (0, 0.1] m/s, got 5"
        ),
        "{text}"
    );
}

#[test]
fn an_unknown_node_is_one_error_and_what_it_holds_is_still_checked() {
    let text = r#"TreeFile(main: "m", trees: {
        "m": Tree(root: Sequence([
            Foo([ Action("Wiat", {}), Action("Press", { "speed": 2.0, "model": "m.bin" }) ]),
            Sequnce([ SubTree("s", { "slot": 1, "out": "{result}" }) ]),
            Retry(Inverter(Action("AlwaysSucces"))),
            Paralel(children: [Action("AlwaysFailur")]),
            Condition("CheckBlackboard", { "key": "{result}", "expected": 1 }),
        ])),
        "s": Tree(root: Sequence([
            Condition("Above", { "x": "{slot}" }),
            Action("SetBlackboard", { "key": "{out}", "value": 1 }),
        ])),
    })"#;
    let r = check(&[("t.ron", text), ("m.bin", "")], "t.ron");
    assert_eq!(
        located(&r),
        [
            ("unknown-node", 3, 13), // Foo
            ("unknown-node", 3, 26), // "Wiat", inside it
            ("port-value", 3, 66),   // speed 2.0, inside it
            ("unknown-node", 4, 13), // Sequnce
            ("child-count", 5, 13),  // Retry without its count
            ("unknown-node", 5, 35), // "AlwaysSucces", inside it
            ("unknown-node", 6, 13), // Paralel
            ("unknown-node", 6, 39), // "AlwaysFailur", inside it
        ],
        "{}",
        r.render()
    );
    assert!(
        !r.render().contains('#'),
        "no internal names in messages:\n{}",
        r.render()
    );
}

#[test]
fn messages_name_a_subtrees_keys_as_the_file_writes_them() {
    let text = r#"TreeFile(main: "m", trees: {
        "m": Tree(root: SubTree("s")),
        "s": Tree(root: Sequence([
            Condition("Above", { "x": "{level}" }),
            Action("Log", { "message": "{level}" }),
            Condition("Above", { "x": "{unset}" }),
        ])),
    })"#;
    let r = check(&[("t.ron", text)], "t.ron");
    let text = r.render();
    assert!(
        text.contains(
            "blackboard key `level` of tree `s` is used as a string by port `message` of Log"
        ),
        "{text}"
    );
    assert!(!text.contains("s#1/"), "{text}");
}

#[test]
fn path_literals_resolve_against_the_file_that_writes_them() {
    let main = r#"TreeFile(include: ["lib/inner.ron"], main: "m", trees: {
        "m": Tree(root: Sequence([
            Action("Press", { "model": "models/a.bin", "used": "{a}" }),
            SubTree("inner", { "b": "{b}" }),
        ])),
    })"#;
    let inner = r#"TreeFile(trees: {
        "inner": Tree(ports: { "b": Out }, root: Action("Press", { "model": "../models/b.bin", "used": "{b}" })),
    })"#;
    let p = MemoryProvider::new()
        .add("dir/main.ron", main)
        .add("dir/lib/inner.ron", inner)
        .add("dir/models/a.bin", "")
        .add("dir/models/b.bin", "");
    let mut t = match load(&press_registry(), &p, Path::new("dir/main.ron"), None) {
        Ok(l) => l.tree,
        Err(e) => panic!("{}", e.report.render()),
    };
    assert_eq!(t.tick(&mut World::default()), Status::Success);
    let bb = t.blackboard();
    assert_eq!(&*bb.get::<Arc<str>>("a").unwrap(), "dir/models/a.bin");
    assert_eq!(&*bb.get::<Arc<str>>("b").unwrap(), "dir/models/b.bin");

    let missing = one_tree(r#"Action("Press", { "model": "nope.bin" })"#);
    let r = check(&[("dir/t.ron", &missing)], "dir/t.ron");
    assert_eq!(located(&r), [("missing-file", 1, 73)], "{}", r.render());
    let d = &r.diagnostics[0];
    assert!(
        d.message
            .contains("port `model` of `Press`: no file dir/nope.bin"),
        "{}",
        d.message
    );
    assert!(
        d.help.as_deref().unwrap_or("").contains("(dir)"),
        "{:?}",
        d.help
    );
}

#[test]
fn a_tree_file_names_its_world_relative_to_itself() {
    let text = r#"TreeFile(main: "t", world: "../worlds/leg.ron", trees: { "t": Tree(root: Action("AlwaysSuccess")) })"#;
    let r = check(
        &[("trees/t.ron", text), ("worlds/leg.ron", "Scenario()")],
        "trees/t.ron",
    );
    assert!(r.diagnostics.is_empty(), "{}", r.render());
    let world = r.world.expect("the world");
    assert_eq!(world.path, Path::new("worlds/leg.ron"));
    let r = check(&[("trees/t.ron", text)], "trees/t.ron");
    assert_eq!(located(&r), [("missing-file", 1, 28)], "{}", r.render());
    assert!(
        r.render()
            .contains("world: no scenario file worlds/leg.ron")
    );
    let p = MemoryProvider::new().add("trees/t.ron", text);
    assert!(
        load(&press_registry(), &p, Path::new("trees/t.ron"), None).is_ok(),
        "a tree runs in whatever world it is given; only validate asks for its own"
    );
    let r = check(&[("t.ron", r#"TreeFile(world: 3, trees: {})"#)], "t.ron");
    assert_eq!(located(&r), [("file-shape", 1, 17)], "{}", r.render());
}
