//! The `redress` binary end to end: exit codes and what it prints.

use crate::common::{all, code, redress, stderr, stdout};

use std::path::{Path, PathBuf};

use tempfile::TempDir;

/// A temporary directory holding one tree file.
fn tree_file(name: &str, text: &str) -> (TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join(name);
    std::fs::write(&path, text).expect("write tree file");
    (dir, path)
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 temp path")
}

fn example(name: &str) -> String {
    format!("{}/trees/examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

const GOOD: &str = r#"TreeFile(
    main: "m",
    trees: {
        "m": Tree(doc: "Waits a second.", root: Sequence([Action("Wait", { "duration": "1s" })])),
    },
)
"#;

const BAD: &str = r#"TreeFile(
    main: "m",
    trees: {
        "m": Tree(
            doc: "Misspelt.",
            root: Sequence([Action("Wiat", { "duration": "1s" })]),
        ),
    },
)
"#;

const FAILS: &str = r#"TreeFile(
    main: "m",
    trees: {
        "m": Tree(doc: "Fails on its second step.", root: Sequence([
            Action("AlwaysSuccess"),
            Named("give_up", Action("AlwaysFailure")),
        ])),
    },
)
"#;

#[test]
fn validate_accepts_a_good_file() {
    let (_d, p) = tree_file("good.ron", GOOD);
    let o = redress(&["validate", s(&p)]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(
        stdout(&o).contains("ok: ") && stdout(&o).contains("(1 tree, main: m)"),
        "{}",
        all(&o)
    );
    assert!(stderr(&o).is_empty(), "{}", all(&o));
}

#[test]
fn validate_reports_a_bad_file_with_its_location() {
    let (_d, p) = tree_file("bad.ron", BAD);
    let o = redress(&["validate", s(&p)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    let err = stderr(&o);
    assert!(
        err.contains(&format!("{}:6:36", p.display())),
        "{}",
        all(&o)
    );
    assert!(
        err.contains("unknown-node") && err.contains("Wiat"),
        "{}",
        all(&o)
    );
    assert!(err.contains("did you mean `Wait`?"), "{}", all(&o));
    assert!(
        err.contains(r#"root: Sequence([Action("Wiat""#),
        "the snippet is shown: {}",
        all(&o)
    );
    assert!(stdout(&o).contains("bad.ron: 1 error"), "{}", all(&o));
}

#[test]
fn validate_checks_every_file_and_fails_if_any_has_errors() {
    let (_d, good) = tree_file("good.ron", GOOD);
    let (_e, bad) = tree_file("bad.ron", BAD);
    let o = redress(&["validate", s(&good), s(&bad)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    let out = stdout(&o);
    assert!(
        out.contains("ok: ") && out.contains("bad.ron: 1 error"),
        "{}",
        all(&o)
    );
}

#[test]
fn validate_allows_warnings() {
    let text = r#"TreeFile(main: "m", trees: { "m": Tree(doc: "Reads an unset key.",
        root: Condition("CheckBlackboard", { "key": "{unset}", "expected": 1 })) })"#;
    let (_d, p) = tree_file("warn.ron", text);
    let o = redress(&["validate", s(&p)]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(stderr(&o).contains("unwritten-key"), "{}", all(&o));
    assert!(stdout(&o).contains(", 1 warning"), "{}", all(&o));
}

#[test]
fn validate_json_lists_findings_for_editors() {
    let (_d, p) = tree_file("bad.ron", BAD);
    let o = redress(&["validate", "--format", "json", s(&p)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON on stdout");
    let first = &v.as_array().expect("an array")[0];
    assert_eq!(first["file"], s(&p));
    assert_eq!(
        (first["line"].as_u64(), first["column"].as_u64()),
        (Some(6), Some(36))
    );
    assert_eq!(first["severity"], "error");
    assert_eq!(first["code"], "unknown-node");
    assert!(
        first["message"]
            .as_str()
            .is_some_and(|m| m.contains("Wiat"))
    );
    assert_eq!(first["help"], "did you mean `Wait`?");
}

#[test]
fn validate_reports_a_missing_file() {
    let o = redress(&["validate", "/nonexistent/tree.ron"]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        stderr(&o).contains("cannot read /nonexistent/tree.ron"),
        "{}",
        all(&o)
    );
}

#[test]
fn nodes_lists_the_palette() {
    let o = redress(&["nodes"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let out = stdout(&o);
    for expected in [
        "Controls",
        "Decorators",
        "Actions",
        "Conditions",
        "Sequence",
        "Wait  (async)",
    ] {
        assert!(out.contains(expected), "{expected} missing:\n{out}");
    }
    assert!(out.contains("syntax: Sequence([a, b, ..])"), "{out}");
    assert!(
        out.contains("duration  in  duration  required  How long to wait"),
        "{out}"
    );
    assert!(out.find("Controls") < out.find("Actions"), "{out}");
    assert!(
        out.starts_with("Units: lengths in millimetres (names end _mm), speeds in mm/s (_mm_s)"),
        "the convention heads the listing:\n{out}"
    );
    let press = &out[out.find("  PressAlongTape").expect("PressAlongTape listed")..];
    assert!(
        press.contains("The strip's length. (in [20, 1000] mm; formerly `length`, m)"),
        "{press}"
    );
}

#[test]
fn nodes_json_parses() {
    let o = redress(&["nodes", "--format", "json"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON on stdout");
    let nodes = v.as_array().expect("an array");
    let wait = nodes
        .iter()
        .find(|n| n["name"] == "Wait")
        .expect("Wait listed");
    assert_eq!(wait["async"], true);
    assert_eq!(wait["ports"][0]["name"], "duration");
    assert!(
        nodes
            .iter()
            .any(|n| n["name"] == "Sequence" && n["kind"] == "Control")
    );
}

#[test]
fn graph_draws_dot_and_mermaid() {
    let (_d, p) = tree_file("good.ron", GOOD);
    let dot = redress(&["graph", s(&p), "--format", "dot"]);
    assert_eq!(code(&dot), 0, "{}", all(&dot));
    assert!(stdout(&dot).starts_with("digraph"), "{}", all(&dot));
    let mermaid = redress(&["graph", s(&p), "--format", "mermaid"]);
    assert_eq!(code(&mermaid), 0, "{}", all(&mermaid));
    assert!(
        stdout(&mermaid).starts_with("flowchart"),
        "{}",
        all(&mermaid)
    );
}

#[test]
fn graph_of_another_tree_and_of_a_bad_file() {
    let text = r#"TreeFile(main: "m", trees: {
        "m": Tree(doc: "Calls s.", root: SubTree("s")),
        "s": Tree(doc: "Succeeds.", root: Action("AlwaysSuccess")),
    })"#;
    let (_d, p) = tree_file("two.ron", text);
    let o = redress(&["graph", s(&p), "--format", "mermaid", "--tree", "s"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(
        stdout(&o).contains("AlwaysSuccess") && !stdout(&o).contains("SubTree"),
        "{}",
        all(&o)
    );
    let (_e, bad) = tree_file("bad.ron", BAD);
    let o = redress(&["graph", s(&bad), "--format", "dot"]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(stdout(&o).is_empty(), "{}", all(&o));
    assert!(
        stderr(&o).contains(&format!("{}:6:36", bad.display())),
        "{}",
        all(&o)
    );
}

/// The number after `simulated time:` in a run summary, in seconds.
fn simulated_seconds(out: &str) -> f64 {
    out.lines()
        .find_map(|l| l.strip_prefix("simulated time: "))
        .and_then(|t| t.split_whitespace().next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no simulated time in:\n{out}"))
}

#[test]
fn run_of_a_wait_succeeds_after_a_second_of_simulated_time() {
    let (_d, p) = tree_file("good.ron", GOOD);
    let o = redress(&["run", s(&p)]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let out = stdout(&o);
    assert!(out.contains("result: Success"), "{}", all(&o));
    assert!(simulated_seconds(&out) >= 1.0, "{}", all(&o));
    assert!(
        stderr(&o).contains("Idle -> Running") && stderr(&o).contains("m/Sequence/Wait"),
        "{}",
        all(&o)
    );
}

#[test]
fn run_quiet_prints_only_the_summary() {
    let (_d, p) = tree_file("good.ron", GOOD);
    let o = redress(&["run", s(&p), "--quiet", "--tick", "250ms"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(stderr(&o).is_empty(), "{}", all(&o));
    assert!(stdout(&o).contains("(5 ticks)"), "{}", all(&o));
}

#[test]
fn run_of_a_failing_tree_names_the_failing_node() {
    let (_d, p) = tree_file("fails.ron", FAILS);
    let o = redress(&["run", s(&p), "-q"]);
    assert_eq!(code(&o), 1, "{}", all(&o));
    let out = stdout(&o);
    assert!(out.contains("result: Failure"), "{}", all(&o));
    assert!(
        out.contains("failed node: m/Sequence/give_up"),
        "{}",
        all(&o)
    );
    assert!(
        out.contains("reason: [failure] returned Failure"),
        "{}",
        all(&o)
    );
    assert!(
        out.contains(&format!("{}:6:13", p.display())),
        "{}",
        all(&o)
    );
}

#[test]
fn run_still_running_at_the_time_limit_fails() {
    let (_d, p) = tree_file("good.ron", GOOD);
    let o = redress(&["run", s(&p), "-q", "--max-time", "500ms"]);
    assert_eq!(code(&o), 1, "{}", all(&o));
    assert!(
        stdout(&o).contains("still running after 500ms"),
        "{}",
        all(&o)
    );
}

#[test]
fn run_in_real_time_paces_the_simulation_by_the_wall_clock() {
    let text = r#"TreeFile(main: "m", trees: { "m": Tree(doc: "Short wait.",
        root: Action("Wait", { "duration": "50ms" })) })"#;
    let (_d, p) = tree_file("short.ron", text);
    let o = redress(&["run", s(&p), "-q", "--realtime", "--tick", "10ms"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let out = stdout(&o);
    assert!((simulated_seconds(&out) - 0.05).abs() < 1e-9, "{}", all(&o));
    assert!(wall_seconds(&out) >= 0.05, "{}", all(&o));
}

/// The number after `wall time:` in a run summary, in seconds.
fn wall_seconds(out: &str) -> f64 {
    out.lines()
        .find_map(|l| l.split_once("wall time ").map(|(_, t)| t))
        .and_then(|t| t.split_whitespace().next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no wall time in:\n{out}"))
}

#[test]
fn run_reports_the_simulation_and_what_the_skin_felt() {
    let (_d, p) = tree_file("good.ron", GOOD);
    let o = redress(&["run", s(&p), "-q"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let out = stdout(&o);
    for expected in [
        "simulation: LowerLeg (seed 0)",
        "peak skin force: 0.00 N",
        "peak F/T force: ",
        "safety events: none",
    ] {
        assert!(out.contains(expected), "{expected} missing:\n{}", all(&o));
    }
    assert!(!out.contains("safety fault"), "{}", all(&o));
}

#[test]
fn run_picks_the_site_and_seed_or_a_scenario_file() {
    let (_d, p) = tree_file("good.ron", GOOD);
    for (site, name) in [
        ("hip", "Hip"),
        ("sole", "PlantarSole"),
        ("heel", "PosteriorHeel"),
    ] {
        let o = redress(&["run", s(&p), "-q", "--site", site, "--seed", "4"]);
        assert_eq!(code(&o), 0, "{site}: {}", all(&o));
        assert!(
            stdout(&o).contains(&format!("simulation: {name} (seed 4)")),
            "{}",
            all(&o)
        );
    }
    let (_e, scenario) = tree_file("hip.ron", "Scenario(site: Hip, seed: 9)\n");
    let o = redress(&["run", s(&p), "-q", "--scenario", s(&scenario)]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(
        stdout(&o).contains(&format!("simulation: {} (seed 9)", scenario.display())),
        "{}",
        all(&o)
    );
    let o = redress(&[
        "run",
        s(&p),
        "-q",
        "--scenario",
        s(&scenario),
        "--seed",
        "2",
    ]);
    assert!(stdout(&o).contains("(seed 2)"), "--seed wins: {}", all(&o));
}

#[test]
fn run_rejects_a_bad_scenario_with_its_location() {
    let (_d, p) = tree_file("good.ron", GOOD);
    let (_e, scenario) = tree_file("bad_scenario.ron", "Scenario(\n  site: Elbow,\n)\n");
    let o = redress(&["run", s(&p), "--scenario", s(&scenario)]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        stderr(&o).contains(&format!("error: {}:2:9", scenario.display())),
        "{}",
        all(&o)
    );
    assert!(stderr(&o).contains("Elbow"), "{}", all(&o));
    assert!(stdout(&o).is_empty(), "{}", all(&o));
    let o = redress(&["run", s(&p), "--scenario", "/nonexistent/scenario.ron"]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        stderr(&o).contains("cannot read the scenario"),
        "{}",
        all(&o)
    );
    let o = redress(&["run", s(&p), "--scenario", s(&scenario), "--site", "hip"]);
    assert_eq!(code(&o), 2, "--scenario and --site conflict: {}", all(&o));
    let o = redress(&["run", s(&p), "--site", "elbow"]);
    assert_eq!(code(&o), 2, "{}", all(&o));
}

#[test]
fn a_force_limit_above_every_regions_is_refused_where_the_tree_asks_for_it() {
    let touch = format!("{}/trees/touch_leg.ron", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&touch).unwrap();
    let (_d, path) = tree_file(
        "t.ron",
        &text.replace("\"force_limit\": 15.0,", "\"force_limit\": 500.0,"),
    );
    for cmd in ["validate", "run"] {
        let o = redress(&[cmd, s(&path)]);
        assert_eq!(code(&o), 2, "{cmd}: {}", all(&o));
        let err = stderr(&o);
        assert!(
            err.contains("must be a force limit in (0, 220] N, got 500"),
            "{cmd}: {err}"
        );
        assert!(err.contains("t.ron:"), "located: {err}");
    }
}

#[test]
fn a_force_the_nodes_own_limit_would_stop_is_refused_where_the_tree_asks_for_it() {
    let touch = format!("{}/trees/touch_leg.ron", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&touch).unwrap();
    let line = text
        .lines()
        .position(|l| l.contains("\"until_force\""))
        .unwrap()
        + 1;
    // The guarded lower's ports as given, and what `validate` says of them.
    let validate = |ports: &str| {
        let (_d, path) = tree_file("t.ron", &text.replace("\"until_force\": 2.0,", ports));
        redress(&["validate", s(&path)])
    };
    // It sets no limit of its own: it runs under the envelope's base 10 N.
    let o = validate("\"until_force\": 12.0,");
    assert_eq!(code(&o), 2, "{}", all(&o));
    let err = stderr(&o);
    assert!(
        err.contains("12 N would never be reached: the envelope stops the arm at 10 N (the envelope's base limit: `force_limit` is not set)"),
        "{err}"
    );
    assert!(
        err.contains(&format!("t.ron:{line}:")),
        "at the value: {err}"
    );
    // Its own limit, when given, is the one the force must stay under.
    let o = validate("\"until_force\": 12.0, \"force_limit\": 15.0,");
    assert_eq!(code(&o), 0, "under its own 15 N: {}", all(&o));
    let o = validate("\"until_force\": 15.0, \"force_limit\": 15.0,");
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        stderr(&o).contains("stops the arm at 15 N (the node's `force_limit`)"),
        "{}",
        all(&o)
    );
}

#[test]
fn fragile_skin_caps_the_procedures_force_limits_at_its_ceiling() {
    let o = redress(&["run", "leg", "--fragile-skin", "--no-record", "-q"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let out = stdout(&o);
    assert!(
        out.contains("force limits capped at 20 N (operator's ceiling)"),
        "{out}"
    );
    let limits: Vec<f64> = out
        .lines()
        .filter_map(|l| l.split("force limit set to ").nth(1))
        .map(|v| v.trim_end_matches(" N").parse().unwrap())
        .collect();
    assert!(limits.contains(&20.0), "placement at the ceiling: {out}");
    assert!(limits.iter().all(|&l| l <= 20.0), "{limits:?}");
    let touch = format!("{}/trees/touch_leg.ron", env!("CARGO_MANIFEST_DIR"));
    let o = redress(&["run", &touch, "--fragile-skin"]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(stderr(&o).contains("--fragile-skin is for catalog procedures"));
}

#[test]
fn the_touch_leg_procedure_runs_to_success_in_the_simulator() {
    let touch = format!("{}/trees/touch_leg.ron", env!("CARGO_MANIFEST_DIR"));
    let o = redress(&["validate", &touch]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(stderr(&o).is_empty(), "no findings: {}", all(&o));
    let o = redress(&["run", &touch]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let out = stdout(&o);
    assert!(out.contains("result: Success"), "{}", all(&o));
    assert!(out.contains("force limit set to 15.0 N"), "{}", all(&o));
    assert!(
        stderr(&o).contains("log: touched the skin at"),
        "{}",
        all(&o)
    );
}

#[test]
fn run_rejects_bad_input_with_exit_2() {
    let o = redress(&["run", "/nonexistent/tree.ron"]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(stderr(&o).contains("cannot read"), "{}", all(&o));
    let (_d, p) = tree_file("good.ron", GOOD);
    for args in [
        &["run", s(&p), "--tick", "5 parsecs"][..],
        &["run", s(&p), "--tick", "0ms"],
        &["run", s(&p), "--max-time", "soon"],
        &["run", s(&p), "--tree", "nope"],
        &["run"],
    ] {
        let o = redress(args);
        assert_eq!(code(&o), 2, "{args:?}\n{}", all(&o));
    }
    let (_e, bad) = tree_file("bad.ron", BAD);
    assert_eq!(code(&redress(&["run", s(&bad)])), 2);
}

#[test]
fn unknown_subcommands_are_usage_errors() {
    let o = redress(&["frobnicate"]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert_eq!(code(&redress(&[])), 2);
    assert_eq!(code(&redress(&["--help"])), 0);
}

#[test]
fn the_hello_example_validates_cleanly_and_runs_to_success() {
    let hello = example("hello.ron");
    let o = redress(&["validate", &hello]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(
        stderr(&o).is_empty(),
        "hello.ron must have no findings: {}",
        all(&o)
    );
    let json = redress(&["validate", "--format", "json", &hello]);
    assert_eq!(stdout(&json).trim(), "[]", "{}", all(&json));
    let o = redress(&["run", &hello]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(stdout(&o).contains("result: Success"), "{}", all(&o));
    assert!(
        stderr(&o).contains("log: procedure complete"),
        "{}",
        all(&o)
    );
    for format in ["dot", "mermaid"] {
        assert_eq!(code(&redress(&["graph", &hello, "--format", format])), 0);
    }
}

#[test]
fn the_press_too_hard_example_is_stopped_by_the_safety_envelope() {
    let press = example("press_too_hard.ron");
    let o = redress(&["validate", &press]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let o = redress(&["run", &press, "-q"]);
    assert_eq!(code(&o), 1, "{}", all(&o));
    let out = stdout(&o);
    assert!(
        out.contains("failed node: press/Sequence/press_in"),
        "{}",
        all(&o)
    );
    assert!(
        out.contains("reason: [safety] contact force"),
        "{}",
        all(&o)
    );
    assert!(out.contains("safety fault: "), "{}", all(&o));
}

#[test]
fn run_refuses_ticks_shorter_than_a_control_step() {
    let (_d, p) = tree_file("good.ron", GOOD);
    let o = redress(&["run", s(&p), "-q", "--tick", "100us"]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        stderr(&o).contains("shorter than the robot's 1ms control step"),
        "{}",
        all(&o)
    );
}

#[test]
fn a_tree_that_forces_success_past_a_safety_stop_does_not_exit_0() {
    let text = std::fs::read_to_string(example("press_too_hard.ron")).unwrap();
    let forced = text.replacen("Named(\"press_in\"", "ForceSuccess(Named(\"press_in\"", 1);
    assert_ne!(forced, text, "the example still names its press `press_in`");
    let forced = close_force_success(&forced);
    let (_d, p) = tree_file("forced.ron", &forced);
    let o = redress(&["run", s(&p), "-q"]);
    assert_eq!(code(&o), 1, "{}", all(&o));
    assert!(
        stdout(&o).contains("result: Success") && stdout(&o).contains("(still active)"),
        "{}",
        all(&o)
    );
}

/// Close the `ForceSuccess(` opened before `Named("press_in"`: after that node's `)),`.
fn close_force_success(text: &str) -> String {
    let start = text.find("ForceSuccess(Named(\"press_in\"").unwrap();
    let mut depth = 0;
    for (i, c) in text[start..].char_indices() {
        match c {
            '(' => depth += 1,
            ')' => {
                depth -= 1;
                if depth == 1 {
                    let at = start + i + 1;
                    return format!("{})", &text[..at]) + &text[at..];
                }
            }
            _ => {}
        }
    }
    text.to_string()
}

#[test]
fn plan_previews_a_strip_and_writes_it_as_json() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("plan.json");
    let o = redress(&[
        "plan",
        "--site",
        "leg",
        "--length",
        "80",
        "--json",
        s(&json),
    ]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let out = stdout(&o);
    assert!(
        out.contains("strip: 80 elements") && out.contains("C_wrinkle"),
        "{out}"
    );
    assert!(out.contains("start side (hand arm): reachable"), "{out}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["elements"].as_array().unwrap().len(), 80);
    let path = doc["end_gripper"].as_array().unwrap();
    let t: Vec<f64> = path.iter().map(|w| w["t"].as_f64().unwrap()).collect();
    assert!(t.windows(2).all(|p| p[1] > p[0]), "timed, increasing");
}

#[test]
fn plan_rejects_bad_input_with_exit_2() {
    for args in [
        &["plan", "--at", "1,1"][..],
        &["plan", "--dir", "x,y,z"],
        &["plan", "--mesh", "/nonexistent.obj"],
    ] {
        let o = redress(args);
        assert_eq!(code(&o), 2, "{args:?}\n{}", all(&o));
    }
    let o = redress(&["plan", "--site", "hip", "--dir", "0,0,1"]);
    assert_eq!(code(&o), 1, "along the normal: no plan\n{}", all(&o));
    assert!(stdout(&o).contains("no plan:"), "{}", all(&o));
}

#[test]
fn the_catalog_is_found_from_any_working_directory_and_a_named_missing_one_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let exe = env!("CARGO_BIN_EXE_redress");
    let o = std::process::Command::new(exe)
        .arg("procedures")
        .current_dir(d.path())
        .env_remove("REDRESS_CATALOG")
        .output()
        .expect("runs");
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(stdout(&o).contains("redress run leg"), "{}", all(&o));

    let missing = d.path().join("elsewhere.ron");
    let o = std::process::Command::new(exe)
        .args(["run", "leg"])
        .current_dir(d.path())
        .env("REDRESS_CATALOG", &missing)
        .output()
        .expect("runs");
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        all(&o).contains(&format!(
            "REDRESS_CATALOG names the procedure catalog {}, which does not exist",
            missing.display()
        )),
        "{}",
        all(&o)
    );
}

/// The shipped Foxglove layout plots and lists only what a recording holds: every topic
/// (and every plotted field of `/forces`) it names is written by `redress run`.
#[test]
fn the_foxglove_layout_names_only_topics_and_fields_a_recording_holds() {
    let layout: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string("trees/foxglove/redress_layout.json").expect("shipped"),
    )
    .expect("the layout is JSON");
    let d = tempfile::tempdir().unwrap();
    let file = d.path().join("hello.mcap");
    let o = redress(&[
        "run",
        "trees/examples/hello.ron",
        "--record",
        file.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let rec = redress::record::read::read(&file).expect("the recording reads");
    let topics: Vec<&str> = rec.channels.values().map(String::as_str).collect();
    let forces = rec.on("/forces").next().expect("forces are sampled").json();
    let mut named = Vec::new();
    for (id, panel) in layout["configById"].as_object().expect("panels") {
        for t in panel["topics"]
            .as_object()
            .into_iter()
            .flat_map(|m| m.keys())
        {
            named.push((id.clone(), t.clone(), None));
        }
        if let Some(t) = panel["topicPath"].as_str() {
            named.push((id.clone(), t.to_string(), None));
        }
        for p in panel["paths"].as_array().into_iter().flatten() {
            let v = p["value"].as_str().expect("a message path");
            let (t, field) = v.split_once('.').expect("topic.field");
            named.push((id.clone(), t.to_string(), Some(field.to_string())));
        }
    }
    assert!(named.len() >= 10, "{named:?}");
    for (panel, topic, field) in named {
        assert!(
            topics.contains(&topic.as_str()),
            "{panel}: {topic} not in {topics:?}"
        );
        if let (Some(f), "/forces") = (&field, topic.as_str()) {
            assert!(
                forces.get(f).is_some(),
                "{panel}: /forces has no `{f}`: {forces}"
            );
        }
    }
}

#[test]
fn nodes_name_shows_one_node_with_its_failure_codes_and_choices() {
    let o = redress(&["nodes", "MoveTo"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let out = stdout(&o);
    assert!(out.contains("  MoveTo  (async)"), "{out}");
    assert!(!out.contains("PullTape"), "one node only: {out}");
    assert!(out.contains("\"hand\" or \"gripper\""), "{out}");
    let codes = out
        .split("failure codes:")
        .nth(1)
        .expect("a failure code table");
    for line in [
        "no_contact   a guarded move reached the target without feeling `until_force`",
        "unreachable  an arm cannot reach or follow the path",
        "port         an input cannot be used",
        "blackboard   a port's key holds nothing yet",
    ] {
        assert!(codes.contains(line), "{line:?} missing:\n{out}");
    }

    let o = redress(&["nodes", "MoveTo", "--format", "json"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON on stdout");
    let m = &v[0];
    let codes: Vec<&str> = m["failures"]
        .as_array()
        .expect("failures")
        .iter()
        .filter_map(|f| f["code"].as_str())
        .collect();
    assert_eq!(
        codes,
        [
            "no_contact",
            "safety",
            "unreachable",
            "stopped",
            "trajectory",
            "hal",
            "port",
            "blackboard"
        ]
    );
    assert!(m["failures"][0]["doc"].is_string());
    let arm = m["ports"]
        .as_array()
        .and_then(|p| p.iter().find(|p| p["name"] == "arm"))
        .expect("the arm port");
    assert_eq!(arm["choices"], serde_json::json!(["hand", "gripper"]));
}

/// The README's table of skills lists each skill's failure codes as its manifest
/// declares them (the engine's `blackboard` aside, which every skill with ports has).
#[test]
fn the_readme_lists_each_skills_declared_failure_codes() {
    let readme = std::fs::read_to_string(format!("{}/README.md", env!("CARGO_MANIFEST_DIR")))
        .expect("the README reads");
    let table = readme
        .split("\n## Skills\n")
        .nth(1)
        .and_then(|s| s.split("\n\n").find(|p| p.starts_with("| skill |")))
        .expect("the skills table");
    let registry = redress::registry();
    let mut rows = 0;
    for row in table.lines().skip(2) {
        let cells: Vec<&str> = row.split(" | ").collect();
        let name = cells[0]
            .trim_start_matches("| `")
            .split('`')
            .next()
            .expect("a name");
        // The codes, without what the parentheses say about them.
        let mut cell = String::new();
        let mut depth = 0;
        for c in cells.last().expect("a codes cell").chars() {
            match c {
                '(' => depth += 1,
                ')' => depth -= 1,
                c if depth == 0 => cell.push(c),
                _ => {}
            }
        }
        let listed: Vec<&str> = cell.split('`').skip(1).step_by(2).collect();
        let declared: Vec<&str> = registry
            .get(name)
            .unwrap_or_else(|| panic!("{name} is not a skill"))
            .manifest
            .failures
            .iter()
            .map(|f| f.code)
            .filter(|c| *c != "blackboard")
            .collect();
        let (mut a, mut b) = (listed.clone(), declared.clone());
        a.sort_unstable();
        b.sort_unstable();
        assert_eq!(
            a, b,
            "{name}: the README lists {listed:?}, the manifest {declared:?}"
        );
        rows += 1;
    }
    assert_eq!(rows, 20, "every skill has its row");
}
