//! The built-in nodes of the tree format: their names, syntax and documentation.

use crate::manifest::{NodeKind, NodeManifest};

/// Names that are part of the file format and cannot be registered as leaf types.
pub const BUILTIN_SYNTAX: &[&str] = &[
    "Sequence",
    "SequenceWithMemory",
    "ReactiveSequence",
    "Fallback",
    "ReactiveFallback",
    "Parallel",
    "IfThenElse",
    "WhileDoElse",
    "Switch",
    "Inverter",
    "ForceSuccess",
    "ForceFailure",
    "Retry",
    "Repeat",
    "Timeout",
    "Delay",
    "RunOnce",
    "KeepRunningUntilFailure",
    "SubTree",
    "Action",
    "Condition",
    "Named",
];

const CONTROLS: &[(&str, &str, &str)] = &[
    (
        "Sequence",
        "Sequence([a, b, ..])",
        "Ticks children in order until one fails. A running child is resumed on the next tick; a failure restarts from the first child next time.",
    ),
    (
        "SequenceWithMemory",
        "SequenceWithMemory([a, b, ..])",
        "Like Sequence, but after a failure or a halt it resumes at the child that did not finish instead of restarting.",
    ),
    (
        "ReactiveSequence",
        "ReactiveSequence([a, b, ..])",
        "Re-ticks every child from the first on every tick: earlier children act as guards of later ones. At most one child may be asynchronous.",
    ),
    (
        "Fallback",
        "Fallback([a, b, ..])",
        "Ticks children in order until one succeeds; fails when all fail.",
    ),
    (
        "ReactiveFallback",
        "ReactiveFallback([a, b, ..])",
        "Re-ticks every child from the first on every tick; a child that starts succeeding preempts the running one. At most one child may be asynchronous.",
    ),
    (
        "Parallel",
        "Parallel(success: 2, failure: 1, children: [a, b, c])",
        "Ticks all unfinished children each tick. Succeeds when `success` children succeeded (default all), fails when `failure` failed (default 1) or success became unreachable; running children are then halted.",
    ),
    (
        "IfThenElse",
        "IfThenElse([condition, then, else])",
        "Evaluates the condition once, then runs the then- or else-branch to completion. Without an else-branch a false condition fails.",
    ),
    (
        "WhileDoElse",
        "WhileDoElse([condition, do, else])",
        "Re-evaluates the condition every tick and runs the matching branch; when it flips, the running branch is halted before the other starts.",
    ),
    (
        "Switch",
        "Switch(key: \"{site}\", cases: {\"hip\": a, \"leg\": b}, default: c)",
        "Runs the child whose case equals the key's value (re-read every tick); the default when none matches, or fails without one.",
    ),
];

const DECORATORS: &[(&str, &str, &str, bool)] = &[
    (
        "Inverter",
        "Inverter(child)",
        "Success becomes Failure and Failure becomes Success.",
        false,
    ),
    (
        "ForceSuccess",
        "ForceSuccess(child)",
        "Succeeds whenever the child finishes.",
        false,
    ),
    (
        "ForceFailure",
        "ForceFailure(child)",
        "Fails whenever the child finishes.",
        false,
    ),
    (
        "Retry",
        "Retry(3, child)",
        "Re-runs a failing child up to n attempts in all; fails when all fail.",
        false,
    ),
    (
        "Repeat",
        "Repeat(4, child)",
        "Runs the child to success n times (a number, or an integer key read when it starts: Repeat(\"{count}\", \"{i}\", child) also counts 0, 1, … into i); fails as soon as it fails.",
        false,
    ),
    (
        "Timeout",
        "Timeout(\"30s\", child)",
        "Halts the child and fails if it is still running after the duration.",
        false,
    ),
    (
        "Delay",
        "Delay(\"500ms\", child)",
        "Waits the duration, then runs the child.",
        true,
    ),
    (
        "RunOnce",
        "RunOnce(child)",
        "Runs the child to completion once in the tree's lifetime, then returns that result without ticking it.",
        false,
    ),
    (
        "KeepRunningUntilFailure",
        "KeepRunningUntilFailure(child)",
        "Restarts the child after each success (returning Running); fails when it fails.",
        true,
    ),
];

/// Manifests of the built-in controls, decorators and SubTree, for the node palette.
pub fn builtin_manifests() -> Vec<NodeManifest> {
    let mut out = Vec::new();
    for (name, syntax, doc) in CONTROLS {
        out.push(NodeManifest {
            name,
            kind: NodeKind::Control,
            doc,
            is_async: false,
            ports: Vec::new(),
            syntax: Some(syntax),
            failures: Vec::new(),
        });
    }
    for (name, syntax, doc, is_async) in DECORATORS {
        out.push(NodeManifest {
            name,
            kind: NodeKind::Decorator,
            doc,
            is_async: *is_async,
            ports: Vec::new(),
            syntax: Some(syntax),
            failures: Vec::new(),
        });
    }
    out.push(NodeManifest {
        name: "SubTree",
        kind: NodeKind::SubTree,
        doc: "Runs another tree of the file in its own blackboard scope. Each entry sets one of the ports the tree declares (`ports: {..}`; any key it uses, if it declares none): bound to a parent key (\"{parent_key}\"), or an in-port set to a literal.",
        is_async: false,
        ports: Vec::new(),
        failures: Vec::new(),
        syntax: Some("SubTree(\"apply_strip\", {\"pattern\": \"surround\", \"length\": \"{strip_length}\"})"),
    });
    out
}
