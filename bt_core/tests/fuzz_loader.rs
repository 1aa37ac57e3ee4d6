//! The loader never panics or hangs, whatever bytes it is given.

mod common;

use std::path::Path;

use bt_core::syntax::MemoryProvider;
use bt_core::{load, validate};
use proptest::prelude::*;

const SEED_FILES: &[&str] = &[
    include_str!("data/procedure_like.ron"),
    r#"TreeFile(include: ["lib.ron"], main: "m", trees: {
        "m": Tree(doc: "d", blackboard: {"v": 2.0, "site": "hip"}, root: ReactiveSequence([
            Condition("Above", {"x": "{v}", "threshold": 1}),
            Switch(key: "{site}", cases: {"hip": SubTree("s", {"x": "{v}"}), "leg": Action("AlwaysSuccess")}, default: Action("AlwaysFailure")),
            Parallel(success: 1, failure: 2, children: [Timeout("1s", Action("Wait", {"duration": "10ms"})), Retry(2, Action("AlwaysFailure"))]),
        ])),
        "s": Tree(root: Sequence([Named("write", Action("WriteFloat", {"value": 1.5, "out": "{x}"})), Inverter(Action("AlwaysFailure"))])),
    })"#,
];

fn check(bytes: &[u8]) {
    let p = MemoryProvider::new()
        .add("f.ron", bytes.to_vec())
        .add("lib.ron", SEED_FILES[0].as_bytes().to_vec());
    let reg = common::registry();
    let report = validate(&reg, &p, Path::new("f.ron"));
    let _ = report.render();
    if let Ok(mut l) = load(&reg, &p, Path::new("f.ron"), None) {
        let mut w = common::World::default();
        for _ in 0..5 {
            l.tree.tick(&mut w);
        }
    }
}

/// Edits that keep most of a valid file: delete, duplicate or replace a span, or insert a token.
fn mutate(text: &str, edits: &[(usize, usize, u8)]) -> Vec<u8> {
    const TOKENS: &[&str] = &[
        "(",
        ")",
        "[",
        "]",
        "{",
        "}",
        ",",
        ":",
        "\"",
        "\"{x}\"",
        "-1",
        "1e309",
        "Sequence(",
        "SubTree(\"m\")",
        "Action(",
        "//",
        "/*",
        "'",
        "r#\"",
        "\\u{",
        "é",
    ];
    let mut b = text.as_bytes().to_vec();
    for &(pos, len, op) in edits {
        if b.is_empty() {
            break;
        }
        let at = pos % b.len();
        let end = (at + len % 16).min(b.len());
        match op % 4 {
            0 => {
                b.drain(at..end);
            }
            1 => {
                let dup: Vec<u8> = b[at..end].to_vec();
                b.splice(at..at, dup);
            }
            2 => b[at] = op,
            _ => {
                let t = TOKENS[op as usize % TOKENS.len()].as_bytes();
                b.splice(at..at, t.iter().copied());
            }
        }
    }
    b
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        check(&bytes);
    }

    #[test]
    fn mutated_valid_files_never_panic(
        which in 0..SEED_FILES.len(),
        edits in proptest::collection::vec((any::<usize>(), any::<usize>(), any::<u8>()), 1..6),
    ) {
        check(&mutate(SEED_FILES[which], &edits));
    }
}

/// Documents our reader accepts are RON as the `ron` crate reads it too.
fn ron_doc() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        any::<i32>().prop_map(|i| i.to_string()),
        (-1e6f64..1e6).prop_map(|f| format!("{f:?}")),
        "[a-z ]{0,8}".prop_map(|s| format!("{s:?}")),
        any::<bool>().prop_map(|b| b.to_string()),
    ];
    leaf.prop_recursive(4, 32, 4, |inner| {
        prop_oneof![
            proptest::collection::vec(inner.clone(), 0..4)
                .prop_map(|v| format!("[{}]", v.join(", "))),
            proptest::collection::vec(("[a-z]{1,5}", inner.clone()), 0..4).prop_map(|v| {
                format!(
                    "{{{}}}",
                    v.iter()
                        .map(|(k, x)| format!("{k:?}: {x}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            }),
            proptest::collection::vec(("[a-z]{1,5}", inner.clone()), 1..4).prop_map(|v| {
                format!(
                    "S({})",
                    v.iter()
                        .enumerate()
                        .map(|(i, (k, x))| format!("{k}{i}: {x}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            }),
            proptest::collection::vec(inner, 1..4).prop_map(|v| format!("T({})", v.join(", "))),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

    #[test]
    fn our_reader_agrees_with_the_ron_crate(doc in ron_doc()) {
        let ours = bt_core::syntax::parser::parse(&doc);
        let theirs: Result<ron::Value, _> = ron::from_str(&doc);
        prop_assert!(ours.is_ok(), "we reject {doc}: {:?}", ours.err());
        prop_assert!(theirs.is_ok(), "ron rejects {doc}: {:?}", theirs.err());
    }
}

#[test]
fn deep_nesting_and_huge_files_end_in_errors() {
    let deep = format!(
        "TreeFile(main: \"t\", trees: {{\"t\": Tree(root: {}Action(\"AlwaysSuccess\"){})}})",
        "Inverter(".repeat(5000),
        ")".repeat(5000)
    );
    let r = validate(
        &common::registry(),
        &MemoryProvider::new().add("d.ron", deep),
        Path::new("d.ron"),
    );
    assert!(r.render().contains("nesting deeper than"), "{}", r.render());

    // 2^40 nodes if expanded: stopped at the node limit.
    let mut trees: Vec<String> = (0..40)
        .map(|i| {
            format!(
                "\"t{i}\": Tree(root: Sequence([SubTree(\"t{}\"), SubTree(\"t{}\")]))",
                i + 1,
                i + 1
            )
        })
        .collect();
    trees.push("\"t40\": Tree(root: Action(\"AlwaysSuccess\"))".into());
    let text = format!("TreeFile(main: \"t0\", trees: {{{}}})", trees.join(",\n"));
    let r = validate(
        &common::registry(),
        &MemoryProvider::new().add("x.ron", text),
        Path::new("x.ron"),
    );
    assert!(
        r.render().contains("expands to more than"),
        "{}",
        r.render()
    );

    let wide = format!(
        "TreeFile(main: \"t\", trees: {{\"t\": Tree(root: Sequence([{}]))}})",
        vec!["Action(\"AlwaysSuccess\")"; 120_000].join(",")
    );
    let r = validate(
        &common::registry(),
        &MemoryProvider::new().add("w.ron", wide),
        Path::new("w.ron"),
    );
    assert!(r.has_errors(), "more than the node limit");
}
