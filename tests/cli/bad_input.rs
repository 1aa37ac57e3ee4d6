//! Bad input, end to end: every file of the corpus in `tests/bad_input/` goes through the
//! command that reads it, and each must end with exit code 2, no panic, and a message that
//! names the file and — where the format has lines — the `line:column` of the problem.
//! Huge and deeply nested inputs are generated here into a temporary directory (never
//! committed), and must end with exit code 2 within [`DEADLINE`].
//!
//! Corpus layout: `trees/` (tree files; `trees/lib/` holds helpers they include),
//! `scenarios/` (for `redress run trees/touch_leg.ron --scenario FILE`), `meshes/` (the
//! scenarios' meshes; `accepted_*` ones are valid), `recordings/` (for `redress inspect`),
//! `catalogs/` (for `redress procedures --catalog FILE`).

use std::collections::BTreeSet;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Longest any bad input may take to be refused (the debug binary, on a loaded machine).
const DEADLINE: Duration = Duration::from_secs(20);

const CORPUS: &str = "tests/bad_input";

/// How a corpus file is fed to the binary.
#[derive(Clone, Copy, Debug)]
enum Cmd {
    /// `redress validate FILE`
    Validate,
    /// `redress run FILE --no-record -q`
    Run,
    /// `redress run trees/touch_leg.ron --scenario FILE --no-record -q`
    Scenario,
    /// `redress inspect FILE`
    Inspect,
    /// `redress procedures --catalog FILE`
    Procedures,
    /// `redress run leg --catalog FILE --no-record -q`
    RunLeg,
}

impl Cmd {
    fn args(self, file: &str) -> Vec<String> {
        let v: &[&str] = match self {
            Cmd::Validate => &["validate", file],
            Cmd::Run => &["run", file, "--no-record", "-q"],
            Cmd::Scenario => &[
                "run",
                "trees/touch_leg.ron",
                "--scenario",
                file,
                "--no-record",
                "-q",
            ],
            Cmd::Inspect => &["inspect", file],
            Cmd::Procedures => &["procedures", "--catalog", file],
            Cmd::RunLeg => &["run", "leg", "--catalog", file, "--no-record", "-q"],
        };
        v.iter().map(|s| s.to_string()).collect()
    }
}

/// Where the message must point.
#[derive(Clone, Copy, Debug)]
enum Loc {
    /// `FILE:line:column`, FILE being the case's own file.
    Here(&'static str),
    /// `FILE:line:column` in another file (relative to the corpus): an include, a mesh.
    In(&'static str, &'static str),
    /// The file's name, for formats without lines (binary files, a file that cannot be read).
    File,
    /// Another file's name (relative to the corpus), without a line: a mesh.
    Names(&'static str),
}

/// One corpus file, the commands it goes through, and what the message must say.
struct Case {
    file: &'static str,
    cmds: &'static [Cmd],
    says: &'static str,
    at: Loc,
}

const TREE: &[Cmd] = &[Cmd::Validate, Cmd::Run];

const fn case(file: &'static str, cmds: &'static [Cmd], says: &'static str, at: Loc) -> Case {
    Case {
        file,
        cmds,
        says,
        at,
    }
}

#[rustfmt::skip]
const CASES: &[Case] = &[
    // ---- tree files: the loader, through `validate` and `run` -------------------------
    // Two list items with no comma between them: the second item's first character.
    case("trees/syntax_missing_comma.ron", TREE, "expected `,` or `]` after a list item", Loc::Here("6:37")),
    // A list never closed: the file ends where another item was expected.
    case("trees/unclosed_bracket.ron", TREE, "found the end of the file", Loc::Here("7:1")),
    // A string never closed: at its opening quote.
    case("trees/unterminated_string.ron", TREE, "unterminated string", Loc::Here("4:51")),
    // A block comment never closed: at its `/*`.
    case("trees/unterminated_comment.ron", TREE, "unterminated block comment", Loc::Here("2:16")),
    // A misspelt control: the closest one is suggested.
    case("trees/unknown_node.ron", TREE, "did you mean `Sequence`?", Loc::Here("4:25")),
    // A misspelt skill.
    case("trees/unknown_action.ron", TREE, "unknown action type `MoveToo`", Loc::Here("5:20")),
    // A port the skill does not have.
    case("trees/unknown_port.ron", TREE, "`Wait` has no port `duraton`", Loc::Here("4:41")),
    // A string where a float is expected.
    case("trees/wrong_port_type_string_for_float.ron", TREE, "port `speed_mm_s` of `MoveTo`: expected a float, found \"fast\"", Loc::Here("7:27")),
    // A number where a list of floats is expected.
    case("trees/wrong_port_type_list_for_float.ron", TREE, "expected a list of numbers", Loc::Here("4:55")),
    // A duration without a unit.
    case("trees/wrong_port_type_duration.ron", TREE, "expected a duration such as \"500ms\"", Loc::Here("5:53")),
    // A required port left out: at the leaf, naming the port and its type.
    case("trees/missing_required_port.ron", TREE, "missing required port `position` (list of floats", Loc::Here("4:32")),
    // A literal given to an output port.
    case("trees/output_given_literal.ron", TREE, "port `at` of `ScanWound` is an output", Loc::Here("5:52")),
    // One blackboard key used as two types.
    case("trees/key_type_conflict.ron", TREE, "blackboard key `x` is used as a float", Loc::Here("7:47")),
    // A condition written as an action.
    case("trees/node_kind.ron", TREE, "`ForceBelow` is registered as a condition", Loc::Here("5:32")),
    // A SubTree of a tree that does not exist.
    case("trees/unknown_subtree.ron", TREE, "did you mean `apply`?", Loc::Here("4:33")),
    // A remap of a key the subtree does not use.
    case("trees/unknown_remap.ron", TREE, "tree `touch` uses no blackboard key `limt`", Loc::Here("4:43")),
    // Trees that call each other.
    case("trees/subtree_cycle.ron", TREE, "subtree cycle", Loc::Here("4:33")),
    // Files that include each other: reported where the cycle closes, in the included file.
    case("trees/include_cycle.ron", TREE, "include cycle", Loc::In("trees/lib/cycle_b.ron", "3:15")),
    // An include of a file that does not exist.
    case("trees/include_missing.ron", TREE, "cannot read included file", Loc::Here("2:15")),
    // An include of a directory.
    case("trees/include_directory.ron", TREE, "not a regular file", Loc::Here("3:29")),
    // An include of a device that never ends: refused without reading it.
    case("trees/include_device.ron", TREE, "/dev/zero: not a regular file", Loc::Here("3:15")),
    // Random bytes: where they stop being UTF-8.
    case("trees/binary_garbage.ron", TREE, "not valid UTF-8", Loc::Here("1:3")),
    // One byte that is not UTF-8, inside a string on line 4.
    case("trees/invalid_utf8.ron", TREE, "not valid UTF-8", Loc::Here("4:55")),
    // A UTF-8 byte-order mark: refused with what to do about it.
    case("trees/bom.ron", TREE, "byte-order mark", Loc::Here("1:1")),
    // An empty file.
    case("trees/empty.ron", TREE, "the file is empty; expected `TreeFile(", Loc::Here("1:1")),
    // Nothing but comments.
    case("trees/comments_only.ron", TREE, "found the end of the file", Loc::Here("3:1")),
    // A NUL and a terminal escape sequence: named by code point, never printed raw.
    case("trees/control_characters.ron", TREE, "found the character U+0000", Loc::Here("2:15")),
    // Another RON file (a scenario) given to `run` as a tree file (`validate` checks it
    // as the scenario it is).
    case("trees/not_a_tree_file.ron", &[Cmd::Run], "expected `TreeFile(..)`, found `Scenario(..)`", Loc::Here("2:1")),
    // Two trees of one name.
    case("trees/duplicate_tree.ron", TREE, "tree `m` is already defined", Loc::Here("5:9")),
    // A field given twice.
    case("trees/duplicate_field.ron", TREE, "field `main` is given twice", Loc::Here("3:5")),
    // A tree without its root.
    case("trees/missing_root.ron", TREE, "has no `root` node", Loc::Here("3:18")),
    // A decorator with two children.
    case("trees/wrong_child_count.ron", TREE, "Inverter takes exactly one child", Loc::Here("4:25")),
    // Retry(0, ..).
    case("trees/bad_count.ron", TREE, "Retry expects a number of attempts ≥ 1, found 0", Loc::Here("3:35")),
    // A Timeout whose duration is not one.
    case("trees/bad_duration.ron", TREE, "Timeout expects a duration", Loc::Here("3:37")),
    // An integer past 64 bits.
    case("trees/huge_integer.ron", TREE, "invalid or too large integer", Loc::Here("3:36")),
    // Two asynchronous children of a reactive sequence.
    case("trees/reactive_two_async.ron", TREE, "ReactiveSequence has 2 asynchronous children", Loc::Here("5:25")),
    // A `main` naming no tree.
    case("trees/main_undefined.ron", TREE, "main tree `mian` is not defined", Loc::Here("2:11")),
    // A valid library has no main: `validate` accepts it, `run` cannot start it.
    case("trees/no_main.ron", &[Cmd::Run], "the file has no `main` tree to run", Loc::Here("1:1")),

    // ---- scenario files: `run trees/touch_leg.ron --scenario FILE` --------------------
    // A field the scenario does not have.
    case("scenarios/unknown_field.ron", &[Cmd::Scenario], "Unexpected field named `sed`", Loc::Here("3:5")),
    // A string where an integer is expected.
    case("scenarios/wrong_type.ron", &[Cmd::Scenario], "Expected integer", Loc::Here("3:10")),
    // A site that does not exist.
    case("scenarios/unknown_site.ron", &[Cmd::Scenario], "Elbow", Loc::Here("2:11")),
    // The one required field left out.
    case("scenarios/missing_site.ron", &[Cmd::Scenario], "missing field named `site`", Loc::Here("1:17")),
    // A missing comma.
    case("scenarios/syntax_error.ron", &[Cmd::Scenario], "comma", Loc::Here("3:5")),
    // A negative seed.
    case("scenarios/negative_seed.ron", &[Cmd::Scenario], "out of bounds", Loc::Here("1:33")),
    // NaN, inf and negative values where positive numbers are needed.
    case("scenarios/nan_modulus.ron", &[Cmd::Scenario], "youngs_modulus_kpa must be a positive number, found NaN", Loc::Here("3:14")),
    case("scenarios/inf_noise.ron", &[Cmd::Scenario], "ft_force_n must be a number ≥ 0, found inf", Loc::Here("3:13")),
    case("scenarios/negative_damping.ron", &[Cmd::Scenario], "tissue.damping must be a number ≥ 0, found -1", Loc::Here("3:55")),
    case("scenarios/poisson_out_of_range.ron", &[Cmd::Scenario], "tissue.poisson must be in [0, 0.5)", Loc::Here("3:40")),
    case("scenarios/tape_negative_length.ron", &[Cmd::Scenario], "length_mm must be 1–2000", Loc::Here("3:5")),
    case("scenarios/held_tape_too_long.ron", &[Cmd::Scenario], "length_mm must be 20–600", Loc::Here("3:5")),
    // Things that cannot go together, or cannot be where they are said to be.
    case("scenarios/gauze_without_tape.ron", &[Cmd::Scenario], "a gauze lies under the first strip", Loc::Here("3:5")),
    case("scenarios/held_gauze_and_tape.ron", &[Cmd::Scenario], "the gripper holds one thing", Loc::Here("4:5")),
    case("scenarios/roll_radius_out_of_range.ron", &[Cmd::Scenario], "roll.radius_mm must be 5–100 mm, found 2", Loc::Here("3:17")),
    case("scenarios/roll_and_mesh.ron", &[Cmd::Scenario], "a roll replaces the skin", Loc::Here("4:5")),
    // A fault that ends before it starts, one before time zero, one that does not exist.
    case("scenarios/fault_reversed.ron", &[Cmd::Scenario], "fault FtDropout", Loc::Here("3:5")),
    case("scenarios/fault_negative_time.ron", &[Cmd::Scenario], "fault FtSpike", Loc::Here("3:5")),
    case("scenarios/fault_unknown.ron", &[Cmd::Scenario], "FtMeltdown", Loc::Here("3:14")),
    // A dispenser standing on the patient: refused at its `at_mm`.
    case("scenarios/dispenser_on_patient.ron", &[Cmd::Scenario], "the roll would stand 0 mm from the skin", Loc::Here("4:22")),
    // A dispenser 5 m away.
    case("scenarios/dispenser_too_far.ron", &[Cmd::Scenario], "dispenser.at_mm must be within 1000 mm", Loc::Here("3:22")),
    // A mesh path to a file that does not exist: the mesh file is named.
    case("scenarios/mesh_missing_file.ron", &[Cmd::Scenario], "no_such_scan.obj: cannot read the mesh", Loc::Names("scenarios/../meshes/no_such_scan.obj")),
    // Broken meshes: each located in the mesh file.
    case("scenarios/mesh_indices_out_of_range.ron", &[Cmd::Scenario], "vertex index 9 is out of range; 3 vertex(s) are defined", Loc::In("scenarios/../meshes/indices_out_of_range.obj", "6:7")),
    case("scenarios/mesh_nan_vertex.ron", &[Cmd::Scenario], "a vertex: `nan` is not a finite number", Loc::In("scenarios/../meshes/nan_vertex.obj", "3:7")),
    case("scenarios/mesh_empty_obj.ron", &[Cmd::Scenario], "empty.obj: the file is empty", Loc::Names("scenarios/../meshes/empty.obj")),
    case("scenarios/mesh_no_faces.ron", &[Cmd::Scenario], "no faces (`f` lines)", Loc::In("scenarios/../meshes/no_faces.obj", "1:1")),
    case("scenarios/mesh_degenerate.ron", &[Cmd::Scenario], "triangle 0 is degenerate", Loc::In("scenarios/../meshes/degenerate.obj", "5:1")),
    // A texture index of 0 overflowed inside tobj (a panic in debug builds) before the check.
    case("scenarios/mesh_zero_index.ron", &[Cmd::Scenario], "texture coordinate index 0 is out of range", Loc::In("scenarios/../meshes/zero_index.obj", "6:3")),
    case("scenarios/mesh_binary_garbage.ron", &[Cmd::Scenario], "not UTF-8 text", Loc::In("scenarios/../meshes/garbage.obj", "1:2")),
    // A binary STL cut short: its header's triangle count says how long it should be.
    case("scenarios/mesh_truncated_stl.ron", &[Cmd::Scenario], "binary STL with 12 triangles should be 684 bytes, the file is 184: the file is truncated", Loc::Names("scenarios/../meshes/truncated.stl")),
    case("scenarios/mesh_broken_ascii_stl.ron", &[Cmd::Scenario], "expected `vertex x y z`, found `endloop`", Loc::In("scenarios/../meshes/broken_ascii.stl", "6:1")),
    case("scenarios/mesh_unknown_format.ron", &[Cmd::Scenario], "unknown mesh format; expected a .obj or .stl file", Loc::Names("scenarios/../meshes/skin.ply")),
    // Random bytes (located at the first byte that is not UTF-8), an empty file, a
    // byte-order mark (refused as tree files refuse it).
    case("scenarios/binary_garbage.ron", &[Cmd::Scenario], "not UTF-8 text here", Loc::Here("1:1")),
    case("scenarios/empty.ron", &[Cmd::Scenario], "Expected opening `(`", Loc::Here("1:1")),
    case("scenarios/bom.ron", &[Cmd::Scenario], "byte-order mark", Loc::Here("1:1")),

    // ---- recordings: `inspect FILE` ---------------------------------------------------
    case("recordings/empty.mcap", &[Cmd::Inspect], "the file is empty", Loc::File),
    case("recordings/random_bytes.mcap", &[Cmd::Inspect], "does not start with the MCAP magic bytes", Loc::File),
    // The magic, then bytes that are no MCAP record.
    case("recordings/magic_then_garbage.mcap", &[Cmd::Inspect], "before its `redress.run` metadata", Loc::File),
    case("recordings/magic_only.mcap", &[Cmd::Inspect], "before its `redress.run` metadata", Loc::File),
    case("recordings/cut_in_magic.mcap", &[Cmd::Inspect], "ends inside the MCAP magic bytes", Loc::File),
    case("recordings/text.mcap", &[Cmd::Inspect], "not an MCAP file", Loc::File),
    // A chunk without a CRC whose record claims more bytes than the chunk holds (the mcap
    // reader subtracted past zero on it: a panic in debug builds).
    case("recordings/chunk_record_past_end.mcap", &[Cmd::Inspect], "the chunk at byte 39 holds a record at byte 0 of it that runs past its end", Loc::File),
    // A header record that says it is 2^62 bytes long.
    case("recordings/header_length_past_end.mcap", &[Cmd::Inspect], "before its `redress.run` metadata", Loc::File),

    // ---- catalogs: `procedures --catalog FILE` ----------------------------------------
    case("catalogs/unknown_field.ron", &[Cmd::Procedures], "Unexpected field named `colour`", Loc::Here("11:9")),
    case("catalogs/unknown_parameter.ron", &[Cmd::Procedures], "`strip_lenght_mm`", Loc::Here("10:76")),
    case("catalogs/duplicate_id.ron", &[Cmd::Procedures], "procedure id `leg` is listed twice", Loc::Here("13:9")),
    case("catalogs/bad_id.ron", &[Cmd::Procedures], "procedure id `leg ulcer`", Loc::Here("3:13")),
    // A Surround pattern of 2 strips: the pattern has 4.
    case("catalogs/strips_mismatch.ron", &[Cmd::Procedures], "a Surround pattern has 4 strip(s), found strips: 2", Loc::Here("10:41")),
    case("catalogs/out_of_range.ron", &[Cmd::Procedures], "peel_angle_deg must be 90–180, found 45", Loc::Here("10:76")),
    case("catalogs/nan_parameter.ron", &[Cmd::Procedures], "strip_length_mm must be 30–400, found NaN", Loc::Here("10:52")),
    // Files the catalog names that are not there: found when the catalog is read.
    case("catalogs/missing_tree_file.ron", &[Cmd::Procedures, Cmd::RunLeg], "its tree file", Loc::Here("8:9")),
    case("catalogs/missing_scenario_file.ron", &[Cmd::Procedures, Cmd::RunLeg], "its scenario file", Loc::Here("9:9")),
    case("catalogs/tree_is_a_directory.ron", &[Cmd::Procedures], "is not a regular file", Loc::Here("8:9")),
    // A valid catalog whose `strips` its tree does not place: seen when it is run,
    // at the catalog's `strips`.
    case("catalogs/tree_strips_mismatch.ron", &[Cmd::RunLeg], "the catalog says 3 strip(s), but the tree", Loc::Here("12:41")),
    case("catalogs/syntax_error.ron", &[Cmd::Procedures], "Expected comma", Loc::Here("2:16")),
    case("catalogs/no_procedures.ron", &[Cmd::Procedures], "the catalog lists no procedures", Loc::Here("1:9")),
    case("catalogs/empty.ron", &[Cmd::Procedures], "Expected opening `(`", Loc::Here("1:1")),
    case("catalogs/binary_garbage.ron", &[Cmd::Procedures], "not UTF-8 text", Loc::Here("1:2")),
    case("catalogs/not_a_catalog.ron", &[Cmd::Procedures], "Expected struct `Catalog` but found `TreeFile`", Loc::Here("1:1")),
];

/// Files of the corpus that are no case of their own: included libraries, meshes (which
/// the scenarios name) and the accepted mesh.
fn helper(file: &str) -> bool {
    file.starts_with("trees/lib/") || file.starts_with("meshes/")
}

/// What a run of the binary left behind.
struct Ran {
    code: Option<i32>,
    stdout: String,
    stderr: String,
    took: Duration,
}

impl Ran {
    fn all(&self) -> String {
        format!(
            "exit {:?} after {:?}\n--- stdout\n{}--- stderr\n{}",
            self.code, self.took, self.stdout, self.stderr
        )
    }
}

/// Run `redress ARGS` and kill it at [`DEADLINE`] (failing the test): output goes to
/// files, so a child writing megabytes never blocks on a full pipe.
fn redress(args: &[String]) -> Ran {
    let dir = tempfile::tempdir().expect("temp dir");
    let (out, err) = (dir.path().join("out"), dir.path().join("err"));
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_redress"))
        .args(args)
        .env("NO_COLOR", "1")
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::null())
        .stdout(File::create(&out).expect("stdout file"))
        .stderr(File::create(&err).expect("stderr file"))
        .spawn()
        .expect("the redress binary starts");
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if start.elapsed() > DEADLINE {
            let _ = child.kill();
            let _ = child.wait();
            panic!("redress {args:?} still running after {DEADLINE:?}: killed");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let read =
        |p: &Path| String::from_utf8_lossy(&std::fs::read(p).unwrap_or_default()).into_owned();
    Ran {
        code: status.code(),
        stdout: read(&out),
        stderr: read(&err),
        took: start.elapsed(),
    }
}

/// Exit code 2, no panic, and the message: `says` and, when given, `place`.
fn refused(args: &[String], says: &str, place: Option<&str>) -> Ran {
    let r = redress(args);
    assert_eq!(r.code, Some(2), "{args:?}: exit code 2\n{}", r.all());
    for panic in ["panicked", "RUST_BACKTRACE"] {
        assert!(!r.stderr.contains(panic), "{args:?}: a panic\n{}", r.all());
    }
    assert!(
        r.stderr.contains(says),
        "{args:?}: says {says:?}\n{}",
        r.all()
    );
    if let Some(place) = place {
        assert!(
            r.stderr.contains(place),
            "{args:?}: names {place:?}\n{}",
            r.all()
        );
    }
    r
}

fn s(p: &Path) -> String {
    p.to_str().expect("utf-8 path").to_string()
}

#[test]
fn every_corpus_file_is_refused_with_exit_2_and_a_located_message() {
    let mut covered = BTreeSet::new();
    for c in CASES {
        let file = format!("{CORPUS}/{}", c.file);
        assert!(
            Path::new(&file).is_file(),
            "{file}: in the table, not in the corpus"
        );
        covered.insert(c.file.to_string());
        let place = match c.at {
            Loc::Here(lc) => Some(format!("{file}:{lc}")),
            Loc::In(other, lc) => Some(format!("{CORPUS}/{other}:{lc}")),
            Loc::File => Some(file.clone()),
            Loc::Names(other) => Some(format!("{CORPUS}/{other}:")),
        };
        for cmd in c.cmds {
            let r = refused(&cmd.args(&file), c.says, place.as_deref());
            assert!(
                r.stdout.len() < 10_000,
                "{file}: {} bytes of stdout",
                r.stdout.len()
            );
        }
    }
    // Every file of the corpus is a case (or a helper of one): none is left untested.
    let mut stack = vec![PathBuf::from(CORPUS)];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).expect("corpus directory") {
            let p = e.expect("entry").path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let rel = p
                .strip_prefix(CORPUS)
                .expect("in the corpus")
                .to_str()
                .expect("utf-8");
            assert!(
                covered.contains(rel) || helper(rel),
                "{rel}: a corpus file without a case"
            );
        }
    }
}

#[test]
fn every_mesh_of_the_corpus_is_named_by_a_scenario_or_accepted() {
    let mut named = String::new();
    for e in std::fs::read_dir(format!("{CORPUS}/scenarios")).expect("scenarios") {
        named.push_str(&std::fs::read_to_string(e.expect("entry").path()).unwrap_or_default());
    }
    for e in std::fs::read_dir(format!("{CORPUS}/meshes")).expect("meshes") {
        let name = e.expect("entry").file_name().into_string().expect("utf-8");
        assert!(
            named.contains(&format!("meshes/{name}")) || name.starts_with("accepted_"),
            "{name}: no scenario uses it"
        );
    }
}

/// What `load_mesh` accepts: an open surface, holes and all (a scan, a patch of skin).
#[test]
fn a_mesh_with_a_hole_is_accepted() {
    let m = sim_hal::anatomy::load_mesh(Path::new(&format!(
        "{CORPUS}/meshes/accepted_patch_with_hole.obj"
    )))
    .expect("an open patch with a hole is a valid skin");
    assert_eq!((m.vertices().len(), m.triangles().len()), (25, 30));
}

/// A tree file in a temporary directory.
fn temp(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> String {
    let p = dir.join(name);
    std::fs::write(&p, bytes).expect("write");
    s(&p)
}

fn validate(file: &str) -> Vec<String> {
    Cmd::Validate.args(file)
}

#[test]
fn deep_nesting_ends_in_an_error_not_a_stack_overflow() {
    let d = tempfile::tempdir().expect("temp dir");
    let n = 100_000;
    let deep = format!(
        "TreeFile(main: \"m\", trees: {{\"m\": Tree(root: {}Action(\"AlwaysSuccess\"){})}})",
        "Sequence([".repeat(n),
        "])".repeat(n)
    );
    let f = temp(d.path(), "deep.ron", &deep);
    for args in [validate(&f), Cmd::Run.args(&f)] {
        let r = refused(
            &args,
            "nesting deeper than 200 levels",
            Some(&format!("{f}:1:")),
        );
        assert!(
            r.stderr.len() < 4_000,
            "a window of the 1 MB line, not all of it: {}",
            r.stderr.len()
        );
    }
    // One `Sequence([` per line after three levels, two levels a line: the 200th level is
    // the `[` of line 100.
    let lines = format!(
        "TreeFile(main: \"m\", trees: {{\"m\": Tree(root:\n{}Action(\"AlwaysSuccess\"){})}})",
        "Sequence([\n".repeat(n),
        "])\n".repeat(n)
    );
    let f = temp(d.path(), "deep_lines.ron", &lines);
    refused(
        &validate(&f),
        "nesting deeper than 200 levels",
        Some(&format!("{f}:100:10")),
    );
    // Deep scenario and catalog text: the RON reader's own limit.
    let f = temp(
        d.path(),
        "deep_scenario.ron",
        format!(
            "Scenario(site: LowerLeg, tapes: {}{})",
            "[".repeat(n),
            "]".repeat(n)
        ),
    );
    refused(
        &Cmd::Scenario.args(&f),
        "Expected",
        Some(&format!("{f}:1:")),
    );
    let f = temp(
        d.path(),
        "deep_catalog.ron",
        format!("Catalog(procedures: {}{})", "[".repeat(n), "]".repeat(n)),
    );
    refused(
        &Cmd::Procedures.args(&f),
        "Expected",
        Some(&format!("{f}:1:")),
    );
}

#[test]
fn huge_files_end_in_errors_quickly() {
    let d = tempfile::tempdir().expect("temp dir");
    // Over the 16 MiB limit: refused before it is read.
    let f = temp(d.path(), "over.ron", vec![b' '; (16 << 20) + 1]);
    refused(&validate(&f), "more than the 16777216-byte limit", Some(&f));
    // 3.6 MB, 100,000 errors: the first 500 are shown, then how many more there were.
    let many = format!(
        "TreeFile(main: \"m\", trees: {{\"m\": Tree(root: Sequence([\n{}]))}})\n",
        vec!["Action(\"Wiat\", {\"duration\": \"1s\"})"; 100_000].join(",\n")
    );
    let f = temp(d.path(), "many.ron", &many);
    let r = refused(
        &validate(&f),
        "99500 more findings from here on are not shown",
        Some(&format!("{f}:2:8")),
    );
    assert!(
        r.stderr.len() < 1_000_000,
        "{} bytes of messages",
        r.stderr.len()
    );
    assert!(r.took < Duration::from_secs(10), "{:?}", r.took);
    // A finding at column 70,000 of one line (miette used to panic drawing it).
    let f = temp(
        d.path(),
        "long.ron",
        format!(
            "TreeFile(main: \"m\", trees: {{\"m\": Tree(root: Sequence([{}Action(\"Wiat\")]))}})",
            " ".repeat(70_000)
        ),
    );
    refused(
        &validate(&f),
        "did you mean `Wait`?",
        Some(&format!("{f}:1:70062")),
    );
    // 150,000 leaves on one line: past the node limit, and every node located in linear time.
    let wide = format!(
        "TreeFile(main: \"m\", trees: {{\"m\": Tree(doc: \"é\", root: Sequence([{}]))}})",
        vec!["Action(\"AlwaysSuccess\")"; 150_000].join(",")
    );
    let f = temp(d.path(), "wide.ron", &wide);
    refused(
        &validate(&f),
        "expands to more than 100000 nodes",
        Some(&format!("{f}:1:")),
    );
    // 8 MB in one string.
    let f = temp(
        d.path(),
        "string.ron",
        format!(
            "TreeFile(main: \"m\", trees: {{\"m\": Tree(doc: \"{}\", root: Wiat)}})",
            "x".repeat(8 << 20)
        ),
    );
    refused(
        &validate(&f),
        "unknown node type `Wiat`",
        Some(&format!("{f}:1:")),
    );
}

/// Shapes that were quadratic (or worse) in the loader: each took minutes or hours.
#[test]
fn many_keys_ports_fields_cases_and_misspelt_names_stay_fast() {
    let d = tempfile::tempdir().expect("temp dir");
    let n = 100_000;
    let list = |f: &dyn Fn(usize) -> String| (0..n).map(f).collect::<Vec<_>>().join(",");
    let cases = [
        // Duplicate blackboard keys were found by scanning the keys so far.
        (
            "keys.ron",
            format!(
                "TreeFile(main: \"m\", trees: {{\"m\": Tree(blackboard: {{{}, \"k0\": 1}}, root: Wiat)}})",
                list(&|i| format!("\"k{i}\": 1"))
            ),
            "blackboard key `k0` is given twice",
        ),
        // … and duplicate ports and remaps likewise.
        (
            "ports.ron",
            format!(
                "TreeFile(main: \"m\", trees: {{\"m\": Tree(root: Action(\"Wait\", {{{}}}))}})",
                list(&|i| format!("\"p{i}\": 1"))
            ),
            "`Wait` has no port `p0`",
        ),
        (
            "remaps.ron",
            format!(
                "TreeFile(main: \"m\", trees: {{\"m\": Tree(root: SubTree(\"s\", {{{}}})), \"s\": Tree(root: Wiat)}})",
                list(&|i| format!("\"p{i}\": 1"))
            ),
            "uses no blackboard key",
        ),
        // … and duplicate fields of a struct, and Switch cases.
        (
            "fields.ron",
            format!(
                "TreeFile(main: \"m\", trees: {{}}, {}, f0: 1)",
                list(&|i| format!("f{i}: 1"))
            ),
            "field `f0` is given twice",
        ),
        (
            "switch.ron",
            format!(
                "TreeFile(main: \"m\", trees: {{\"m\": Tree(blackboard: {{\"k\": \"a\"}}, root: Switch(key: \"{{k}}\", cases: {{{}}}))}})",
                list(&|i| format!("\"c{i}\": AlwaysSuccess"))
            ),
            "unknown node type `AlwaysSuccess`",
        ),
        // 30,000 misspelt subtree names, each compared with 3,000 trees for a suggestion.
        (
            "refs.ron",
            format!(
                "TreeFile(main: \"m\", trees: {{{}, \"m\": Tree(root: Sequence([{}]))}})",
                (0..3_000)
                    .map(|i| format!("\"tree_{i}\": Tree(root: Action(\"AlwaysSuccess\"))"))
                    .collect::<Vec<_>>()
                    .join(","),
                (0..30_000)
                    .map(|i| format!("SubTree(\"treX_{i}\")"))
                    .collect::<Vec<_>>()
                    .join(",")
            ),
            "no tree named `treX_0`",
        ),
        // Two 400,000-character names one letter apart: one comparison was 10^11 steps.
        (
            "names.ron",
            format!(
                "TreeFile(main: \"m\", trees: {{\"{}\": Tree(root: Wiat), \"m\": Tree(root: SubTree(\"{}b\"))}})",
                "a".repeat(400_000),
                "a".repeat(399_999)
            ),
            "no tree named",
        ),
    ];
    for (name, text, says) in cases {
        let f = temp(d.path(), name, &text);
        let r = refused(&validate(&f), says, Some(&format!("{f}:1:")));
        // A guard against the minutes-long shapes above, not a speed figure (those are
        // criterion benchmarks): the same deadline as every other bad input.
        assert!(r.took < DEADLINE, "{name}: {:?}", r.took);
    }
}

#[test]
fn huge_scenarios_meshes_and_catalogs_end_in_errors_quickly() {
    let d = tempfile::tempdir().expect("temp dir");
    // 200,000 vertices, then a face with an index past them, on the last line.
    let mut obj: String = (0..200_000)
        .map(|i| format!("v {} {} 0.1\n", i % 1000, i / 1000))
        .collect();
    obj.push_str("f 1 2 200001\n");
    std::fs::write(d.path().join("big.obj"), &obj).expect("write");
    let f = temp(
        d.path(),
        "big_mesh.ron",
        "Scenario(site: LowerLeg, mesh: Some(\"big.obj\"))",
    );
    refused(
        &Cmd::Scenario.args(&f),
        "vertex index 200001 is out of range",
        Some("big.obj:200001:7"),
    );
    // A material library on a device: it used to be read for ever.
    std::fs::write(
        d.path().join("mtl.obj"),
        "mtllib /dev/zero\nusemtl skin\nv 0 0 0\nv 1 0 0\nf 1 2 3\n",
    )
    .expect("write");
    let f = temp(
        d.path(),
        "mtl_mesh.ron",
        "Scenario(site: LowerLeg, mesh: Some(\"mtl.obj\"))",
    );
    refused(
        &Cmd::Scenario.args(&f),
        "vertex index 3 is out of range",
        Some("mtl.obj:5:7"),
    );
    // 100,000 tapes, then a mistake on the last line: 3 MB, refused by its size (a
    // scenario is a small file: 1 MiB at most) before it is parsed.
    let tapes = vec!["(length_mm: 10.0, width_mm: 5.0)"; 100_000].join(",\n");
    let f = temp(
        d.path(),
        "tapes.ron",
        format!("Scenario(site: LowerLeg, tapes: [\n{tapes}],\n sed: 1)"),
    );
    refused(
        &Cmd::Scenario.args(&f),
        "more than the 1048576-byte limit",
        Some(&format!("{f}:1:1")),
    );
    // 10,000 tapes fit the limit: the mistake on the last line is found where it is.
    let tapes = vec!["(length_mm: 10.0, width_mm: 5.0)"; 10_000].join(",\n");
    let f = temp(
        d.path(),
        "tapes10k.ron",
        format!("Scenario(site: LowerLeg, tapes: [\n{tapes}],\n sed: 1)"),
    );
    refused(
        &Cmd::Scenario.args(&f),
        "sed",
        Some(&format!("{f}:10002:2")),
    );
    // A catalog that is a device, and a multi-megabyte one.
    refused(
        &Cmd::Procedures.args("/dev/zero"),
        "not a regular file",
        Some("/dev/zero:1:1"),
    );
    let f = temp(
        d.path(),
        "big_catalog.ron",
        format!("// {}\nCatalog(procedures: [])", "x".repeat(5 << 20)),
    );
    refused(
        &Cmd::Procedures.args(&f),
        "more than the 4194304-byte limit",
        Some(&format!("{f}:1:1")),
    );
}

#[test]
fn recordings_cut_foreign_and_unreadable_are_refused_or_read_as_far_as_they_go() {
    let d = tempfile::tempdir().expect("temp dir");
    let full = d.path().join("run.mcap");
    let record = [
        "run",
        "trees/touch_leg.ron",
        "-q",
        "--record",
        s(&full).as_str(),
    ]
    .map(String::from);
    let r = redress(&record);
    assert_eq!(r.code, Some(0), "a real recording to cut\n{}", r.all());
    let bytes = std::fs::read(&full).expect("the recording");
    let meta = bytes
        .windows(11)
        .position(|w| w == b"redress.run")
        .expect("the run metadata is written near the start");
    // Cut before the run's metadata: not a recording of a run.
    for (name, len) in [("cut_header.mcap", 40), ("cut_meta.mcap", meta + 4)] {
        let f = temp(d.path(), name, &bytes[..len]);
        refused(
            &Cmd::Inspect.args(&f),
            "ends before its `redress.run` metadata",
            Some(&f),
        );
    }
    // Cut after it: read up to the last complete chunk, and said to be so (exit 1: the
    // file is damaged).
    let f = temp(d.path(), "cut_half.mcap", &bytes[..bytes.len() / 2]);
    let r = redress(&Cmd::Inspect.args(&f));
    assert_eq!(r.code, Some(1), "{}", r.all());
    assert!(
        r.stdout.contains("not finalised (interrupted run)"),
        "{}",
        r.all()
    );
    // A chunk with a flipped byte: read up to it, and the damage named (exit 1).
    let mut flipped = bytes.clone();
    let at = meta + (bytes.len() - meta) / 3;
    flipped[at] ^= 0x55;
    let f = temp(d.path(), "flipped.mcap", &flipped);
    let r = redress(&Cmd::Inspect.args(&f));
    assert_eq!(r.code, Some(1), "{}", r.all());
    assert!(
        r.stdout.contains("messages read before it") && r.stdout.contains("by byte"),
        "{}",
        r.all()
    );
    // A valid MCAP file that is not a redress recording.
    let foreign = d.path().join("foreign.mcap");
    {
        let mut w = mcap::WriteOptions::new()
            .compression(None)
            .profile("ros2")
            .create(std::io::BufWriter::new(
                File::create(&foreign).expect("create"),
            ))
            .expect("writer");
        let schema = w
            .add_schema("std_msgs/String", "ros2msg", b"string data")
            .expect("schema");
        let ch = w
            .add_channel(schema, "/chatter", "cdr", &Default::default())
            .expect("channel");
        let header = mcap::records::MessageHeader {
            channel_id: ch,
            sequence: 1,
            log_time: 1,
            publish_time: 1,
        };
        w.write_to_known_channel(&header, b"hello")
            .expect("message");
        w.finish().expect("finish");
    }
    refused(
        &Cmd::Inspect.args(&s(&foreign)),
        "it has no `redress.run` metadata",
        Some(&s(&foreign)),
    );
    // A directory, a device, a file that does not exist.
    refused(
        &Cmd::Inspect.args(&s(d.path())),
        "a directory, not a file",
        Some(&s(d.path())),
    );
    refused(
        &Cmd::Inspect.args("/dev/zero"),
        "not a regular file",
        Some("/dev/zero"),
    );
    let none = s(&d.path().join("none.mcap"));
    refused(&Cmd::Inspect.args(&none), "no such file", Some(&none));
}
