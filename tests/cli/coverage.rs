//! `redress coverage`: recorded runs add up per tree into which nodes, children, recovery
//! branches and failure codes they exercised; bad recordings are refused with their file.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::common::{all, code, redress, stderr, stdout};

fn repo(path: &str) -> String {
    format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 temp path")
}

/// The old dressing of `trees/scenarios/leg_dressing.ron`, with the first grasp of its
/// flap slipping out: GraspTape fails with `slip` and its Retry grasps again.
const SLIP: &str = r#"Scenario(
    site: LowerLeg,
    seed: 0,
    tapes: [(length_mm: 120.0, width_mm: 25.0, angle_deg: 0.0)],
    gauze: Some((length_mm: 50.0)),
    faults: [GraspSlip(grasp: 1)],
)
"#;

/// A Fallback whose first child always succeeds: its spare is never ticked.
const SPARE: &str = r#"TreeFile(
    main: "spare",
    trees: {
        "spare": Tree(doc: "Never needs its spare.", root: Sequence([
            Fallback([
                Action("AlwaysSuccess"),
                Named("spare", Action("Log", { "message": "never" })),
            ]),
            Action("Wait", { "duration": "20ms" }),
        ])),
    },
)
"#;

/// Run `redress run ARGS --record OUT`; the recording's path.
fn record(dir: &Path, name: &str, args: &[&str]) -> PathBuf {
    let out = dir.join(name);
    let mut all_args = vec!["run"];
    all_args.extend_from_slice(args);
    all_args.extend(["--record", s(&out), "-q"]);
    let o = redress(&all_args);
    assert_eq!(code(&o), 0, "{}", all(&o));
    out
}

fn tree<'a>(cov: &'a Value, name: &str) -> &'a Value {
    cov["trees"]
        .as_array()
        .and_then(|t| t.iter().find(|t| t["tree"] == name))
        .unwrap_or_else(|| panic!("no tree {name} in {cov}"))
}

fn node(tree: &Value, f: impl Fn(&Value) -> bool) -> &Value {
    tree["nodes"]
        .as_array()
        .and_then(|n| n.iter().find(|n| f(n)))
        .unwrap_or_else(|| panic!("no such node in {}", tree["tree"]))
}

#[test]
fn coverage_reports_a_recovered_retry_a_node_never_ticked_and_a_failure_code_seen() {
    let d = tempfile::tempdir().expect("a temporary directory");
    let hello = record(d.path(), "hello.mcap", &[&repo("trees/examples/hello.ron")]);
    let scenario = d.path().join("slip.ron");
    std::fs::write(&scenario, SLIP).expect("writes");
    let slip = record(
        d.path(),
        "slip.mcap",
        &[
            &repo("trees/remove_dressing.ron"),
            "--scenario",
            s(&scenario),
        ],
    );
    let spare_tree = d.path().join("spare.ron");
    std::fs::write(&spare_tree, SPARE).expect("writes");
    let spare = record(d.path(), "spare.mcap", &[s(&spare_tree)]);
    let json = d.path().join("coverage.json");
    let html = d.path().join("coverage.html");
    let o = redress(&[
        "coverage",
        s(&hello),
        s(&slip),
        s(&spare),
        "--json",
        s(&json),
        "--html",
        s(&html),
    ]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let text = stdout(&o);
    assert!(
        text.starts_with("coverage of 3 recordings by 3 trees"),
        "{text}"
    );
    let cov: Value =
        serde_json::from_slice(&std::fs::read(&json).expect("the JSON is written")).expect("JSON");
    assert_eq!(cov["trees"].as_array().map(Vec::len), Some(3), "{cov}");

    // The slipped grasp: GraspTape failed with `slip`, a code it declares, and the
    // grasp's second attempt ran to its end and succeeded.
    let removal = tree(&cov, "remove_dressing");
    let grasp = node(removal, |n| n["name"] == "grasp");
    assert_eq!(grasp["type"], "Retry");
    let again = &grasp["recovery"]["branches"][0];
    assert_eq!(again["what"], "attempts after the first", "{grasp}");
    assert!(again["completed"].as_u64() >= Some(1), "{grasp}");
    assert!(again["succeeded"].as_u64() >= Some(1), "{grasp}");
    let pinch = node(removal, |n| n["type"] == "GraspTape");
    let codes = pinch["failure_codes"].as_array().expect("codes");
    let slipped = codes
        .iter()
        .find(|c| c["code"] == "slip")
        .unwrap_or_else(|| panic!("{pinch}"));
    assert!(slipped["seen"].as_u64() >= Some(1), "{pinch}");
    assert!(slipped["declared"].is_string(), "{pinch}");
    assert!(
        codes.iter().any(|c| c["code"] == "miss" && c["seen"] == 0),
        "a declared code no run returned: {pinch}"
    );
    assert_eq!(pinch["failed"].as_u64(), Some(1), "{pinch}");
    assert_eq!(pinch["succeeded"].as_u64(), Some(1), "{pinch}");
    assert!(removal["summary"]["failure_codes_seen"].as_u64() >= Some(1));
    assert_eq!(removal["summary"]["failure_codes_undeclared"], 0);

    // The spare never ran: 0 ticks, and the place most wanting a test.
    let spare_tree = tree(&cov, "spare");
    let never = node(spare_tree, |n| n["name"] == "spare");
    assert_eq!(never["ticked"], 0, "{never}");
    assert_eq!(never["succeeded"], 0, "{never}");
    let fallback = node(spare_tree, |n| n["type"] == "Fallback");
    assert_eq!(fallback["children"][1]["reached"], false, "{fallback}");
    assert_eq!(fallback["children"][0]["reached"], true, "{fallback}");
    let first = &spare_tree["least_covered"][0];
    assert_eq!(first["node"], "spare (Log)", "{spare_tree}");
    assert!(
        first["why"]
            .as_str()
            .is_some_and(|w| w.starts_with("never ticked: the recovery of Fallback")),
        "{first}"
    );
    assert!(
        first["location"]
            .as_str()
            .is_some_and(|l| l.ends_with("spare.ron:7:17")),
        "{first}"
    );
    let summary = &spare_tree["summary"];
    assert_eq!(
        (summary["nodes"].as_u64(), summary["nodes_reached"].as_u64()),
        (Some(5), Some(4)),
        "{summary}"
    );
    assert_eq!(summary["recovery_percent"], 0.0, "{summary}");
    assert!(
        text.contains("spare.ron:7:17  spare (Log): never ticked"),
        "{text}"
    );

    // hello's Retry never needed a second attempt: its recovery never ran.
    let hello_tree = tree(&cov, "hello");
    let retry = node(hello_tree, |n| n["type"] == "Retry");
    assert_eq!(retry["recovery"]["branches"][0]["started"], 0, "{retry}");
    assert_eq!(hello_tree["summary"]["nodes_percent"], 100.0);
    assert!(
        text.contains("Retry: recovery never ran: attempts after the first"),
        "{text}"
    );

    let page = std::fs::read_to_string(&html).expect("the page is written");
    assert!(page.starts_with("<!DOCTYPE html>"), "{page}");
    assert!(page.contains("class=\"node none\""), "the spare is red");
    assert!(page.contains("class=\"code seen\""), "slip is seen");
    assert!(!page.contains("<script"), "no script");

    // An output that exists is never overwritten.
    let before = std::fs::read(&json).expect("reads");
    let o = redress(&["coverage", s(&hello), "--json", s(&json)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(stderr(&o).contains("already exists"), "{}", all(&o));
    assert_eq!(std::fs::read(&json).expect("reads"), before);
}

#[test]
fn coverage_adds_up_runs_of_one_tree() {
    let d = tempfile::tempdir().expect("a temporary directory");
    let hello = repo("trees/examples/hello.ron");
    let a = record(d.path(), "a.mcap", &[&hello]);
    let b = record(d.path(), "b.mcap", &[&hello, "--seed", "1"]);
    let json = d.path().join("c.json");
    let o = redress(&["coverage", s(&a), s(&b), "--json", s(&json)]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(
        stdout(&o).starts_with("coverage of 2 recordings by 1 tree\n"),
        "{}",
        all(&o)
    );
    let cov: Value = serde_json::from_slice(&std::fs::read(&json).expect("written")).expect("JSON");
    let t = tree(&cov, "hello");
    assert_eq!(t["recordings"].as_array().map(Vec::len), Some(2));
    let root = &t["nodes"][0];
    assert_eq!(
        (root["ticked"].as_u64(), root["succeeded"].as_u64()),
        (Some(2), Some(2))
    );
    let wait = node(t, |n| n["type"] == "Wait");
    assert_eq!(wait["ticked"], 2, "{wait}");
}

#[test]
fn coverage_refuses_what_is_not_a_whole_recording_with_its_file() {
    let d = tempfile::tempdir().expect("a temporary directory");
    let text = d.path().join("tree.mcap");
    std::fs::write(&text, "TreeFile()").expect("writes");
    let o = redress(&["coverage", s(&text)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        stderr(&o).contains(&format!("{}: not an MCAP file", s(&text))),
        "{}",
        all(&o)
    );

    let whole = record(d.path(), "whole.mcap", &[&repo("trees/examples/hello.ron")]);
    let bytes = std::fs::read(&whole).expect("reads");
    // Cut in its summary, after the last message; cut inside a chunk.
    for (name, keep, expected) in [
        ("end.mcap", bytes.len() - 50, "cut short after"),
        ("chunk.mcap", bytes.len() * 2 / 3, "damaged or cut short"),
    ] {
        let cut = d.path().join(name);
        std::fs::write(&cut, &bytes[..keep]).expect("writes");
        let o = redress(&["coverage", s(&whole), s(&cut)]);
        assert_eq!(code(&o), 2, "{}", all(&o));
        assert!(
            stderr(&o).contains(&format!("{}: {expected}", s(&cut))),
            "{}",
            all(&o)
        );
        assert!(stdout(&o).is_empty(), "no report from part of the input");
    }

    // A recording of another format, and one without its node table.
    for (name, run) in [
        ("old.mcap", vec![("format", "0"), ("tree", "t")]),
        ("bare.mcap", vec![("format", "1"), ("tree", "t")]),
    ] {
        let path = d.path().join(name);
        let file = std::fs::File::create(&path).expect("creates");
        let mut w = mcap::WriteOptions::new()
            .profile("redress")
            .create(std::io::BufWriter::new(file))
            .expect("an MCAP writer");
        let metadata = mcap::records::Metadata {
            name: "redress.run".into(),
            metadata: run
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect(),
        };
        w.write_metadata(&metadata).expect("writes");
        w.finish().expect("finishes");
        drop(w);
        let o = redress(&["coverage", s(&path)]);
        assert_eq!(code(&o), 2, "{}", all(&o));
        let expected = match name {
            "old.mcap" => "a run recording of format 0; this build reads format 1",
            _ => "it has no `redress.nodes` metadata",
        };
        assert!(
            stderr(&o).contains(&format!("{}: {expected}", s(&path))),
            "{}",
            all(&o)
        );
    }

    let o = redress(&["coverage"]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(stderr(&o).contains("RECORDINGS"), "{}", all(&o));
}
