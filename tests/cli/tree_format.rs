//! The tree format without traps, end to end: every bad port reported, `--deny-warnings`,
//! every kind of RON file under `trees/` validated by its shape, paths resolved against
//! the file that names them, and a tree file's own world.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use tempfile::TempDir;

use crate::common::{all, code, redress, stderr, stdout};

/// The repository's root (the tests' working directory).
fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `redress ARGS` run in `dir`, without colours or a recording.
fn redress_in(dir: &Path, args: &[&str]) -> Output {
    let mut args = args.to_vec();
    if args.first() == Some(&"run") {
        args.push("--no-record");
    }
    Command::new(env!("CARGO_BIN_EXE_redress"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("the redress binary runs")
}

/// A temporary directory holding these files.
fn files(list: &[(&str, &str)]) -> TempDir {
    let dir = tempfile::tempdir().expect("temp dir");
    for (name, text) in list {
        std::fs::write(dir.path().join(name), text).expect("write");
    }
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// Every `.ron` file under `trees/`, as `trees/*.ron trees/*/*.ron trees/*/*/*.ron` lists them.
fn shipped_ron_files() -> Vec<String> {
    fn walk(dir: &Path, out: &mut Vec<String>) {
        for e in std::fs::read_dir(dir).expect("a directory") {
            let p = e.expect("an entry").path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "ron") {
                out.push(p.display().to_string());
            }
        }
    }
    let mut out = Vec::new();
    walk(Path::new("trees"), &mut out);
    out.sort();
    out
}

#[test]
fn every_bad_port_of_a_node_is_reported_at_its_value() {
    let tree = r#"TreeFile(main: "t", trees: { "t": Tree(root:
    Action("PressAlongTape", { "at": [0.0,0.0,0.0], "dir": [0.0,1.0,0.0], "length_mm": 100.0, "speed_mm_s": -5.0, "arm": "foot", "form": 0.2 })
) })"#;
    let d = files(&[("press.ron", tree)]);
    let p = d.path().join("press.ron");
    let o = redress(&["validate", s(&p)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    let err = stderr(&o);
    for (at, says) in [
        (
            "2:109",
            "port `speed_mm_s` of `PressAlongTape`: must be a speed in (0, 100] mm/s, got -5",
        ),
        (
            "2:122",
            "port `arm` of `PressAlongTape`: unknown arm \"foot\": use \"hand\" or \"gripper\"",
        ),
        ("2:130", "`PressAlongTape` has no port `form`"),
    ] {
        assert!(
            err.contains(&format!("{}:{at}", p.display())) && err.contains(says),
            "{at}: {says}\n{}",
            all(&o)
        );
    }
    assert!(err.contains("did you mean `from`?"), "{}", all(&o));
    assert!(stdout(&o).contains("press.ron: 3 errors"), "{}", all(&o));
}

#[test]
fn a_port_by_its_name_before_the_unit_convention_fails_at_it_with_the_new_name_and_conversion() {
    let tree = r#"TreeFile(main: "t", trees: { "t": Tree(root:
    Action("PressAlongTape", { "at": [0.0,0.0,0.0], "dir": [0.0,1.0,0.0], "length": 0.12, "speed": "{v}" })
) })"#;
    let d = files(&[("old.ron", tree)]);
    let p = d.path().join("old.ron");
    let o = redress(&["validate", s(&p)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    let err = stderr(&o);
    for (at, says) in [
        (
            "2:75",
            "`PressAlongTape` has no port `length`: it was renamed `length_mm`",
        ),
        (
            "2:75",
            "`length` is now `length_mm` (millimetres: 0.12 m is 120 mm)",
        ),
        (
            "2:91",
            "`speed` is now `speed_mm_s` (millimetres per second: 1 m/s is 1000 mm/s)",
        ),
    ] {
        assert!(
            err.contains(&format!("{}:{at}", p.display())) && err.contains(says),
            "{at}: {says}\n{}",
            all(&o)
        );
    }
    assert!(
        !err.contains("missing required port `length_mm`"),
        "the renamed port is one error, not also a missing one: {}",
        all(&o)
    );
    assert!(stdout(&o).contains("old.ron: 2 errors"), "{}", all(&o));
}

#[test]
fn a_misspelt_node_is_one_error_and_the_nodes_inside_it_are_still_checked() {
    let tree = r#"TreeFile(main: "t", include: ["REPO/trees/apply_strip.ron"], trees: { "t": Tree(root: Sequnce([
    Foo([ Action("Wiat", {}) ]),
    SubTree("apply_strip", { "slot": 1, "length_mm": 100.0 }),
    Action("MoveTo", { "position": [0.3, 0.0, 0.3], "speed_mm_s": 1000000.0 }),
])) })"#
        .replace("REPO", s(&repo()));
    let d = files(&[("typo.ron", &tree)]);
    let p = d.path().join("typo.ron");
    let o = redress(&["validate", s(&p)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    let err = stderr(&o);
    for says in [
        "unknown node type `Sequnce`",
        "unknown node type `Foo`",
        "unknown action type `Wiat`",
        "port `speed_mm_s` of `MoveTo`: must be a speed in (0, 500] mm/s, got 1000000",
    ] {
        assert!(err.contains(says), "{says}\n{}", all(&o));
    }
    assert!(!err.contains("[build]"), "{}", all(&o));
    assert!(!err.contains('#'), "no internal names: {}", all(&o));
    assert!(stdout(&o).contains("typo.ron: 4 errors"), "{}", all(&o));
}

#[test]
fn deny_warnings_makes_a_warning_fail_validation() {
    let tree = r#"TreeFile(main: "m", trees: { "m": Tree(
        root: Condition("CheckBlackboard", { "key": "{unset}", "expected": 1 })) })"#;
    let d = files(&[("warn.ron", tree)]);
    let p = d.path().join("warn.ron");
    let o = redress(&["validate", s(&p)]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let o = redress(&["validate", "--deny-warnings", s(&p)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(stderr(&o).contains("unwritten-key"), "{}", all(&o));
    assert!(
        stdout(&o).contains("warn.ron: 1 warning (denied by --deny-warnings)"),
        "{}",
        all(&o)
    );
}

#[test]
fn every_shipped_ron_file_validates_with_warnings_denied() {
    let shipped = shipped_ron_files();
    for must in [
        "trees/procedures.ron",
        "trees/procedures/leg.ron",
        "trees/scenarios/procedures/leg.ron",
        "trees/examples/hello.ron",
    ] {
        assert!(shipped.iter().any(|f| f == must), "{must} in {shipped:?}");
    }
    let mut args = vec!["validate", "--deny-warnings"];
    args.extend(shipped.iter().map(String::as_str));
    let o = redress(&args);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(stderr(&o).is_empty(), "{}", all(&o));
    let out = stdout(&o);
    assert_eq!(out.lines().count(), shipped.len(), "{out}");
    assert!(
        out.contains("ok: trees/procedures.ron (catalog: 4 procedures)"),
        "{out}"
    );
    assert!(
        out.contains("ok: trees/scenarios/procedures/hip.ron (scenario: Hip, seed 0)"),
        "{out}"
    );
    assert!(
        out.contains("ok: trees/procedures/leg.test.ron (tree tests: "),
        "{out}"
    );
}

#[test]
fn validate_checks_a_tree_test_file_as_redress_test_reads_it() {
    let text = std::fs::read_to_string("trees/procedures/leg.test.ron").expect("shipped");
    let catalog = std::fs::canonicalize("trees/procedures.ron").expect("the catalog");
    let bad = text
        .replacen(
            "seeds: [0, 1, 2, 3, 4]",
            "seeds: [0, 1, 2, 3, 4], expct: ()",
            1,
        )
        .replacen(
            "catalog: \"../procedures.ron\"",
            &format!("catalog: {:?}", catalog.display().to_string()),
            1,
        );
    assert!(
        bad.contains("expct") && !bad.contains("../procedures.ron"),
        "{bad}"
    );
    let d = files(&[("broken.test.ron", &bad)]);
    let path = d.path().join("broken.test.ron");
    let o = redress(&["validate", s(&path)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    let line = bad.lines().position(|l| l.contains("expct")).unwrap() + 1;
    assert!(
        all(&o).contains(&format!("broken.test.ron:{line}:"))
            && all(&o).contains("did you mean `expect`?"),
        "{}",
        all(&o)
    );
}

#[test]
fn validate_checks_scenarios_and_catalogs_as_what_they_are() {
    let d = files(&[
        (
            "bad_scenario.ron",
            "// a world\nScenario(\n  site: Elbow,\n)",
        ),
        (
            "no_mesh.ron",
            "Scenario(site: LowerLeg, mesh: Some(\"skin.obj\"))",
        ),
        (
            "catalog.ron",
            "Catalog(procedures: [(id: \"x\", title: \"X\", wound: \"w\", site: LowerLeg, summary: \"s\", tree: \"nope.ron\", scenario: \"nope.ron\", parameters: ())])",
        ),
    ]);
    let bad = d.path().join("bad_scenario.ron");
    let o = redress(&["validate", s(&bad)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        stderr(&o).contains(&format!("{}:3:9", bad.display())) && stderr(&o).contains("Elbow"),
        "{}",
        all(&o)
    );
    let mesh = d.path().join("no_mesh.ron");
    let o = redress(&["validate", s(&mesh)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        stderr(&o).contains(&format!("no file {}", d.path().join("skin.obj").display())),
        "the mesh is looked for beside the scenario: {}",
        all(&o)
    );
    let catalog = d.path().join("catalog.ron");
    let o = redress(&["validate", s(&catalog)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(stderr(&o).contains("[catalog]"), "{}", all(&o));
    assert!(
        stderr(&o).contains(&format!("{}:1:", catalog.display())),
        "{}",
        all(&o)
    );
}

#[test]
fn a_tree_validates_and_runs_the_same_from_any_working_directory() {
    let elsewhere = tempfile::tempdir().expect("temp dir");
    let tree = repo().join("trees/prepare_tape.ron");
    for dir in [repo(), elsewhere.path().to_path_buf()] {
        let o = redress_in(&dir, &["validate", "--deny-warnings", s(&tree)]);
        assert_eq!(code(&o), 0, "in {}: {}", dir.display(), all(&o));
    }
    // The model path (`policies/..`) and the world (`scenarios/..`) are the tree file's.
    let tree = repo().join("trees/lift_tape_end.ron");
    let report = |dir: &Path| {
        let o = redress_in(dir, &["run", s(&tree), "-q"]);
        assert_eq!(code(&o), 0, "in {}: {}", dir.display(), all(&o));
        stdout(&o)
            .lines()
            .filter(|l| !l.starts_with("simulated time"))
            .map(str::to_string)
            .collect::<Vec<_>>()
    };
    assert_eq!(report(&repo()), report(elsewhere.path()));
}

#[test]
fn a_procedures_tree_runs_in_the_world_it_names() {
    let o = redress(&["run", "trees/procedures/leg.ron", "-q"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(
        stdout(&o).contains("simulation: trees/scenarios/procedures/leg.ron (seed 0)"),
        "{}",
        all(&o)
    );
}

#[test]
fn the_world_a_tree_names_is_used_unless_scenario_overrides_it() {
    let tree = r#"TreeFile(main: "t", world: "worlds/mine.ron", trees: { "t": Tree(root: Action("AlwaysSuccess")) })"#;
    let d = files(&[
        ("t.ron", tree),
        ("other.ron", "Scenario(site: Hip, seed: 4)"),
    ]);
    std::fs::create_dir(d.path().join("worlds")).expect("dir");
    std::fs::write(
        d.path().join("worlds/mine.ron"),
        "Scenario(site: LowerLeg, seed: 5)",
    )
    .expect("write");
    let t = d.path().join("t.ron");
    let o = redress(&["run", s(&t), "-q"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let mine = d.path().join("worlds/mine.ron");
    assert!(
        stdout(&o).contains(&format!("simulation: {} (seed 5)", mine.display())),
        "{}",
        all(&o)
    );
    let other = d.path().join("other.ron");
    let o = redress(&["run", s(&t), "--scenario", s(&other), "-q"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(
        stdout(&o).contains(&format!("simulation: {} (seed 4)", other.display())),
        "{}",
        all(&o)
    );
}

#[test]
fn validate_checks_the_world_a_tree_names() {
    let d = files(&[
        (
            "gone.ron",
            r#"TreeFile(main: "t", world: "gone_world.ron", trees: { "t": Tree(root: Action("AlwaysSuccess")) })"#,
        ),
        (
            "bad.ron",
            r#"TreeFile(main: "t", world: "bad_world.ron", trees: { "t": Tree(root: Action("AlwaysSuccess")) })"#,
        ),
        ("bad_world.ron", "Scenario(site: Elbow)"),
    ]);
    let gone = d.path().join("gone.ron");
    let o = redress(&["validate", s(&gone)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        stderr(&o).contains(&format!("{}:1:28", gone.display())),
        "{}",
        all(&o)
    );
    assert!(
        stderr(&o).contains("world: no scenario file"),
        "{}",
        all(&o)
    );
    let bad = d.path().join("bad.ron");
    let o = redress(&["validate", s(&bad)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        stderr(&o).contains(&format!("{}:1:28", bad.display()))
            && stderr(&o).contains("bad_world.ron:1:16"),
        "the scenario's own place, at the world that names it: {}",
        all(&o)
    );
}

#[test]
fn a_failing_tree_in_the_default_world_hints_at_giving_it_one() {
    let tree = r#"TreeFile(main: "t", trees: { "t": Tree(root: Action("AlwaysFailure")) })"#;
    let d = files(&[("t.ron", tree), ("w.ron", "Scenario(site: LowerLeg)")]);
    let t = d.path().join("t.ron");
    let o = redress(&["run", s(&t), "-q"]);
    assert_eq!(code(&o), 1, "{}", all(&o));
    let err = stderr(&o);
    assert!(
        err.contains("hint:") && err.contains("--scenario") && err.contains("world:"),
        "{}",
        all(&o)
    );
    let w = d.path().join("w.ron");
    let o = redress(&["run", s(&t), "--scenario", s(&w), "-q"]);
    assert_eq!(code(&o), 1, "{}", all(&o));
    assert!(!stderr(&o).contains("hint:"), "{}", all(&o));
    let ok = r#"TreeFile(main: "t", trees: { "t": Tree(root: Action("AlwaysSuccess")) })"#;
    std::fs::write(&t, ok).expect("write");
    let o = redress(&["run", s(&t), "-q"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(!stderr(&o).contains("hint:"), "{}", all(&o));
}
