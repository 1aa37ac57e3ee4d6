//! `redress test` end to end, on the shortest tree with a world of its own (lifting a
//! tape's end on the leg): a passing file, a broken expectation, malformed files.

use std::path::{Path, PathBuf};

use crate::common::{all, code, redress, stderr, stdout};

fn root(p: &str) -> String {
    format!("{}/{p}", env!("CARGO_MANIFEST_DIR"))
}

/// A test file in a fresh folder, running `trees/lift_tape_end.ron` with `test`'s fields.
fn test_file(text: &str) -> (tempfile::TempDir, PathBuf) {
    let d = tempfile::tempdir().unwrap();
    let file = d.path().join("lift.test.ron");
    std::fs::write(&file, text).unwrap();
    (d, file)
}

fn lift_test(name: &str, rest: &str) -> String {
    format!(
        "    Test(\n        name: {name:?},\n        tree: {:?},\n        scenario: {:?},\n{rest}    ),\n",
        root("trees/lift_tape_end.ron"),
        root("trees/scenarios/leg_tape.ron"),
    )
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// 1-based line and column of the first `needle` in `text`.
fn place(text: &str, needle: &str) -> (usize, usize) {
    let at = text.find(needle).expect("in the text");
    let line = text[..at].matches('\n').count() + 1;
    let col = at - text[..at].rfind('\n').map_or(0, |k| k + 1) + 1;
    (line, col)
}

#[test]
fn a_passing_file_exits_0_and_writes_junit_and_json_and_never_overwrites_a_recording() {
    let text = format!(
        "TreeTests(tests: [\n{}])\n",
        lift_test(
            "the end lifts",
            "        expect: (outcome: Success, steps_run: [\"lift\"], peak_skin_force_max_n: 10.0, time_max_s: 120.0, safety_fault: false),\n"
        )
    );
    let (d, file) = test_file(&text);
    let rec = d.path().join("recordings");
    let (junit, json) = (d.path().join("t.xml"), d.path().join("t.json"));
    let args = [
        "test",
        s(&file),
        "--recordings",
        s(&rec),
        "--junit",
        s(&junit),
        "--json",
        s(&json),
        "-q",
    ];
    let o = redress(&args);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(
        stdout(&o).contains("1 case(s) in 1 file(s): 1 passed, 0 failed, 0 could not run"),
        "{}",
        all(&o)
    );
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert!(
        xml.contains(r#"<testsuites name="redress test" tests="1" failures="0" errors="0""#),
        "{xml}"
    );
    assert!(
        xml.contains(r#"<testcase name="the end lifts (seed 0)" classname="redress.test."#),
        "{xml}"
    );
    // CI reads it against the Jenkins schema; where xmllint is installed, so does this.
    if let Ok(v) = std::process::Command::new("xmllint")
        .args([
            "--noout",
            "--schema",
            &root("tests/schemas/junit-10.xsd"),
            s(&junit),
        ])
        .output()
    {
        assert!(v.status.success(), "{}", String::from_utf8_lossy(&v.stderr));
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(
        (v["cases"].as_u64(), v["passed"].as_u64()),
        (Some(1), Some(1)),
        "{v}"
    );
    let first = PathBuf::from(v["results"][0]["recording"].as_str().unwrap());
    assert_eq!(first, rec.join("lift").join("the_end_lifts-seed0.mcap"));
    assert!(
        v["results"][0]["robot_time_s"].as_f64().unwrap() > 0.0,
        "{v}"
    );
    let o = redress(&["inspect", s(&first)]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    // Again: the first recording stays, the second is numbered beside it.
    let before = std::fs::metadata(&first).unwrap().modified().unwrap();
    let o = redress(&args);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert_eq!(
        std::fs::metadata(&first).unwrap().modified().unwrap(),
        before
    );
    assert!(
        rec.join("lift")
            .join("the_end_lifts-seed0-2.mcap")
            .is_file()
    );
}

#[test]
fn a_broken_expectation_exits_1_naming_its_place_and_the_recording() {
    let text = format!(
        "TreeTests(tests: [\n{}])\n",
        lift_test(
            "no tape to see",
            "        faults: [CameraNoTape(from_s: 0.0, until_s: 1000.0)],\n        expect: (\n            outcome: Failure,\n            failure: (code: \"not_lifted\", node: \"align\"),\n            steps_not_run: [\"lift\"],\n        ),\n"
        )
    );
    let (d, file) = test_file(&text);
    let rec = d.path().join("recordings");
    let junit = d.path().join("t.xml");
    let o = redress(&[
        "test",
        s(&file),
        "--recordings",
        s(&rec),
        "--junit",
        s(&junit),
        "-q",
    ]);
    assert_eq!(code(&o), 1, "{}", all(&o));
    let out = stdout(&o);
    let (line, col) = place(&text, "failure:");
    let at = format!("{}:{line}:{col}", file.display());
    assert!(
        out.contains(&format!(
            "{at}: expected failure: (code: \"not_lifted\", node: \"align\")"
        )),
        "{out}"
    );
    assert!(
        out.contains("measured: the run failed at [no_tape]"),
        "{out}"
    );
    let (line, col) = place(&text, "steps_not_run:");
    assert!(
        out.contains(&format!(
            "{}:{line}:{col}: expected steps_not_run: [\"lift\"]",
            file.display()
        )),
        "{out}"
    );
    assert!(out.contains("measured: lift ran (failure)"), "{out}");
    // The outcome held, so it is not named.
    assert!(!out.contains("expected outcome"), "{out}");
    let recording = rec.join("lift").join("no_tape_to_see-seed0.mcap");
    assert!(
        out.contains(&format!("recording: {}", recording.display())),
        "{out}"
    );
    assert!(recording.is_file());
    assert!(out.contains("0 passed, 1 failed"), "{out}");
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert!(xml.contains(r#"failures="1""#), "{xml}");
    assert!(
        xml.contains(&format!(r#"<failure message="{at}: expected failure"#)),
        "{xml}"
    );
}

#[test]
fn a_malformed_test_file_exits_2_with_every_mistake_located() {
    let text = format!(
        "TreeTests(tests: [\n{}{}    Test(name: \"p\", procedure: \"lgg\", expect: (outcome: Success)),\n    Test(name: \"q\", tree: \"nowhere.ron\", scenario: \"x.ron\", expect: (outcome: Success)),\n    Test(name: \"r\", procedure: \"leg\", expect: ()),\n])\n",
        lift_test(
            "misspelt",
            "        faults: [CameraNoTap(from_s: 0.0, until_s: 1.0)],\n        expect: (outcome: Sucess, coverag_min: 0.9, coverage_min: 1.01),\n"
        ),
        lift_test("no such step", "        expect: (steps_run: [\"lfit\"]),\n"),
    );
    let (_d, file) = test_file(&text);
    let o = redress(&[
        "test",
        s(&file),
        "--catalog",
        &root("trees/procedures.ron"),
        "-q",
    ]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    let err = stderr(&o);
    for (needle, says) in [
        ("CameraNoTap", "Unexpected variant named `CameraNoTap`"),
        ("Sucess", "did you mean `Success`?"),
        ("coverag_min", "did you mean `coverage_min`?"),
        ("1.01", "`coverage_min` must be 0–1, found 1.01"),
        ("[\"lfit\"]", "the tree has no step `lfit`; its steps: lift"),
        ("\"lgg\"", "no procedure `lgg`"),
        ("\"nowhere.ron\"", "no tree file"),
        ("Test(name: \"r\"", "the test expects nothing"),
    ] {
        let (line, col) = if needle == "[\"lfit\"]" {
            place(&text, "steps_run:")
        } else {
            place(&text, needle)
        };
        let at = format!("{}:{line}:{col}", file.display());
        assert!(err.contains(&at), "{needle}: {at} in\n{err}");
        assert!(err.contains(says), "{says} in\n{err}");
    }
    assert!(err.contains("error: 8 error(s) in the tree tests"), "{err}");
    // A folder with no test files, and a path that is not there.
    let empty = tempfile::tempdir().unwrap();
    let o = redress(&["test", s(empty.path())]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        stderr(&o).contains("no test files (`*.test.ron`)"),
        "{}",
        all(&o)
    );
    let o = redress(&["test", "no/such/dir"]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        stderr(&o).contains("no/such/dir: cannot read it"),
        "{}",
        all(&o)
    );
    // A syntax error.
    let (_d, bad) = test_file("TreeTests(tests: [Test(name: \"x\", tree: ]");
    let o = redress(&["test", s(&bad)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        stderr(&o).contains(&format!("{}:1:", bad.display())),
        "{}",
        all(&o)
    );
}

#[test]
fn the_readmes_example_test_file_loads() {
    let readme = std::fs::read_to_string(root("README.md")).unwrap();
    let section = &readme[readme.find("## Tree tests").expect("the section")..];
    let start = section.find("```ron\n").expect("an example") + "```ron\n".len();
    let text = &section[start..start + section[start..].find("```").unwrap()];
    // As if beside the catalog's trees, where the example is meant to be.
    let text = text.replace(
        "catalog: \"../procedures.ron\"",
        &format!("catalog: {:?}", root("trees/procedures.ron")),
    );
    let (_d, file) = test_file(&text);
    let plan = redress::treetest::load(&[file], Path::new("trees/procedures.ron"))
        .unwrap_or_else(|e| panic!("{}", e.report.render()));
    assert_eq!(plan.cases().len(), 6);
}

/// A tree test that gives no `scenario:` runs in the world its tree file names
/// (`trees/lift_tape_end.ron` names the leg with its tape); with neither, it is refused.
#[test]
fn a_tree_test_without_a_scenario_runs_in_the_world_its_tree_names() {
    let text = format!(
        "TreeTests(tests: [\n    Test(\n        name: \"its own world\",\n        tree: {:?},\n        expect: (outcome: Success),\n    ),\n])\n",
        root("trees/lift_tape_end.ron"),
    );
    let (d, file) = test_file(&text);
    let runs = d.path().join("runs");
    let o = redress(&["test", s(&file), "--recordings", s(&runs), "-q"]);
    assert_eq!(code(&o), 0, "{}", all(&o));

    let worldless = text.replace(
        &root("trees/lift_tape_end.ron"),
        &root("trees/apply_strip.ron"),
    );
    std::fs::write(&file, &worldless).unwrap();
    let o = redress(&["test", s(&file), "--recordings", s(&runs), "-q"]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        all(&o).contains("unless its tree file names one"),
        "{}",
        all(&o)
    );
}
