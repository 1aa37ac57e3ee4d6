//! Every failure code a built-in leaf returns is one its manifest declares: each leaf is
//! made to fail in each way it can, and the codes its failures carry are looked up.

use std::sync::{Arc, Mutex};
use std::time::Duration;

use crate::observer::{Observer, Transition};
use crate::registry::Registry;
use crate::status::{Failure, Status};
use crate::tree::NodeId;

/// The (node id, code) of every failure that started at a node.
#[derive(Clone, Default)]
struct Codes(Arc<Mutex<Vec<(NodeId, String)>>>);

impl Observer for Codes {
    fn on_transition(&mut self, _t: &Transition<'_>) {}
    fn on_failure(&mut self, _time: Duration, node: NodeId, _path: &str, reason: &Failure) {
        if let Ok(mut v) = self.0.lock() {
            v.push((node, reason.code.to_string()));
        }
    }
}

/// Run `root` (with blackboard `bb`) once; the (node type, code) of each failure.
fn failures(bb: &str, root: &str) -> Vec<(String, String)> {
    let text = format!(
        r#"TreeFile(main: "t", trees: {{ "t": Tree(blackboard: {{ {bb} }}, root: {root}) }})"#
    );
    let registry = Registry::<()>::with_builtins();
    let mut tree = match crate::syntax::load_str(&registry, "t.ron", &text) {
        Ok(l) => l.tree,
        Err(e) => panic!("{text}: {}", e.report.render()),
    };
    let codes = Codes::default();
    tree.add_observer(Box::new(codes.clone()));
    assert_eq!(tree.tick(&mut ()), Status::Failure, "{root} fails");
    let seen = codes.0.lock().map(|v| v.clone()).unwrap_or_default();
    seen.into_iter()
        .map(|(id, code)| (tree.nodes()[id.index()].type_name.clone(), code))
        .collect()
}

#[test]
fn every_failure_of_a_builtin_leaf_carries_a_declared_code() {
    let registry = Registry::<()>::with_builtins();
    let cases = [
        ("", r#"Action("AlwaysFailure", {})"#, "failure"),
        (
            r#""k": 1"#,
            r#"Condition("CheckBlackboard", { "key": "{k}", "expected": 2 })"#,
            "failure",
        ),
        (
            r#""k": 1"#,
            r#"Sequence([Action("SetBlackboard", { "key": "{k}", "value": "{unset}" }), Action("AlwaysSuccess", {})])"#,
            "blackboard",
        ),
        (
            "",
            r#"Action("Log", { "message": "{nothing}" })"#,
            "blackboard",
        ),
        (
            "",
            r#"Action("Wait", { "duration": "{nothing}" })"#,
            "blackboard",
        ),
    ];
    for (bb, root, expected) in cases {
        let seen = failures(bb, root);
        assert!(
            seen.iter().any(|(_, code)| code == expected),
            "{root}: {seen:?}"
        );
        for (ty, code) in seen {
            let m = &registry.get(&ty).expect("a leaf type").manifest;
            assert!(
                m.find_failure(&code).is_some(),
                "{ty} failed with `{code}`, which its manifest does not declare ({:?})",
                m.failures
            );
        }
    }
}
